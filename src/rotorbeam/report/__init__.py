"""The engineering report: one call from a rotor to a folder an engineer reads.

Stages, one module each: :mod:`~rotorbeam.report.analyses` runs the analyses and
returns a frozen :class:`ReportData`; :mod:`~rotorbeam.report.tables` turns it
into tables; :mod:`~rotorbeam.report.figures` draws it (with
:mod:`rotorbeam.plotting`); :mod:`~rotorbeam.report.data` writes the numbers as
CSV and JSON; :mod:`~rotorbeam.report.interactive` embeds the figures' numbers in
the page for its own script (zoom, pan, readout); :mod:`~rotorbeam.report.html`
writes the page;
:mod:`~rotorbeam.report.build` puts the folder together.

>>> import rotorbeam as rb
>>> from rotorbeam.report import build_report
>>> rotor = rb.load_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> data, index = build_report(rotor, "report")  # report/index.html  # doctest: +SKIP
"""

from rotorbeam.report.analyses import (
    NearCritical,
    Options,
    Peak,
    Position,
    ReportData,
    collect,
    sweep_speeds,
)
from rotorbeam.report.build import build_report, write_report
from rotorbeam.report.html import highlights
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
