"""The engineering report: one call from a rotor to a folder an engineer reads.

Stages, one module each: :mod:`~rotorbeam.report.analyses` runs the analyses
(:mod:`~rotorbeam.report.steps`, one function a step) and returns a frozen
:class:`ReportData` (:mod:`~rotorbeam.report.records`); :mod:`~rotorbeam.report.tables`
turns it into tables; :mod:`~rotorbeam.report.figures` draws it (with
:mod:`rotorbeam.plotting`); :mod:`~rotorbeam.report.data` writes the numbers as CSV and
JSON; :mod:`~rotorbeam.report.interactive` embeds the figures' numbers in the page for
its own script (zoom, pan, readout); :mod:`~rotorbeam.report.html` writes the page;
:mod:`~rotorbeam.report.build` puts the folder together. The options (what to analyse,
the units to show) are a :class:`~rotorbeam.report_options.ReportOptions`, given
beside the rotor.

>>> import rotorbeam as rb
>>> from rotorbeam.report import build_report
>>> model = rb.read_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> data, index = build_report(
...     model.rotor, "report", options=model.options
... )  # report/index.html  # doctest: +SKIP
"""

from rotorbeam.report.analyses import collect
from rotorbeam.report.build import build_report, write_report
from rotorbeam.report.html import highlights
from rotorbeam.report.records import NearCritical, Options, Peak, Position, ReportData
from rotorbeam.report.sweep import sweep_speeds
from rotorbeam.report.tables import Table, tables

__all__ = [
    "NearCritical",
    "Options",
    "Peak",
    "Position",
    "ReportData",
    "Table",
    "build_report",
    "collect",
    "highlights",
    "sweep_speeds",
    "tables",
    "write_report",
]
