"""Run every analysis the report shows, once, and keep the results in one frozen value.

:func:`collect` is a short sequence of named steps (:mod:`rotorbeam.report.steps`, one
function a step); what they return is a :class:`~rotorbeam.report.records.ReportData`
(:mod:`rotorbeam.report.records`). The sweep grid and its peaks are in
:mod:`rotorbeam.report.sweep`, the notes in :mod:`rotorbeam.report.notes`. It computes
no physics of its own: it calls the public analyses of :mod:`rotorbeam`.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from typing import TypeVar

from rotorbeam._threads import once_each
from rotorbeam.analysis.forced import forced_response
from rotorbeam.analysis.modes import shapes_at
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.model_file import check_on_shaft
from rotorbeam.report.notes import notes, unstable_branches
from rotorbeam.report.records import (
    NearCritical,
    Options,
    Peak,
    Position,
    Progress,
    ReportData,
)
from rotorbeam.report.steps import (
    CAMPBELL_POINTS,
    assessment_of,
    critical_step,
    frequency_responses,
    labelled,
    near_critical,
    operating_response,
    operating_stress,
    positions_of,
    sensitivities,
    static_of,
    sweep_step,
    torsion_of,
    within,
)
from rotorbeam.report.sweep import sweep_speeds
from rotorbeam.report_options import ReportOptions

__all__ = [
    "Options",
    "Position",
    "Peak",
    "NearCritical",
    "ReportData",
    "collect",
    "labelled",
    "within",
    "sweep_speeds",
    "unstable_branches",
    "Progress",
]

T = TypeVar("T")
#: The report's options when none are given: every default.
DEFAULT_OPTIONS = ReportOptions()


class _Steps:
    """Timings of the steps and the progress callback, in one place."""

    # Rough relative cost of each step, for the progress fraction.
    WEIGHTS = {
        "critical speeds": 3.0,
        "critical speeds, shaft gyroscopic moment neglected": 3.0,
        "Campbell diagram": 8.0,
        "unbalance response": 2.0,
        "response along the shaft": 1.0,
        "stresses at the operating speed": 0.2,
        "mode shapes": 2.0,
        "API 684 / 617 assessment": 6.0,
        "static line": 0.2,
        "harmonic forces": 1.0,
        "frequency responses": 0.5,
        "magnetic bearings": 0.5,
        "torsional and axial vibration": 0.5,
    }

    def __init__(self, progress: Progress | None, end: float) -> None:
        self.progress = progress
        self.total = sum(self.WEIGHTS.values()) / end
        self.done = 0.0
        self.timings: list[tuple[str, float]] = []

    def run(self, label: str, function: Callable[[], T]) -> T:
        if self.progress is not None:
            self.progress(label, self.done / self.total)
        start = time.perf_counter()
        value = function()
        self.timings.append((label, time.perf_counter() - start))
        self.done += self.WEIGHTS[label]
        if self.progress is not None:
            self.progress(label, self.done / self.total)
        return value


def collect(
    rotor: Rotor,
    options: ReportOptions = DEFAULT_OPTIONS,
    *,
    source: str = "",
    progress: Progress | None = None,
    campbell_points: int = CAMPBELL_POINTS,
    progress_end: float = 1.0,
) -> ReportData:
    """Run the report's analyses on ``rotor``, each once.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    options : ReportOptions
        What to analyse and the units to show (a model file's ``[analysis]`` table
        and ``[[frf]]`` entries: :attr:`rotorbeam.io.ModelFile.options`).
    source : str
        Where the model came from, for the title.
    progress : callable, optional
        Called as ``progress(label, fraction)`` before and after each step.
    campbell_points : int
        Spin speeds on which the Campbell branches are followed.
    progress_end : float
        The fraction reported when the analyses are done (the rest is left for
        drawing and writing the report).

    Returns
    -------
    ReportData

    Raises
    ------
    RotorbeamError
        If an ``[[frf]]`` position of ``options`` lies off the shaft.

    Warns
    -----
    RotorbeamWarning
        Each numerical warning of the analyses, once, after all of them ran.
    """
    check_on_shaft(options, rotor)
    steps = _Steps(progress, progress_end)
    run = steps.run
    lay = layout(rotor)
    positions = positions_of(rotor)
    at = [p.x for p in positions]
    torsion_notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        found = critical_step(rotor, options, run, campbell_points)
        chosen, critical = found.options, found.critical
        sweep = sweep_step(rotor, found, at, run)
        near = run("response along the shaft", lambda: near_critical(rotor, chosen, critical))
        operating = operating_response(rotor, chosen, at)
        in_service = run("stresses at the operating speed", lambda: operating_stress(rotor, chosen))
        in_range = within(critical, *chosen.speed_range)
        shapes = run("mode shapes", lambda: shapes_at(rotor, in_range))
        static = run("static line", lambda: static_of(rotor, chosen))
        forced = None
        if rotor.forces:
            forced = run("harmonic forces", lambda: forced_response(rotor, sweep.speeds, at=at))
        frfs = run("frequency responses", lambda: frequency_responses(rotor, chosen))
        assessment = assessment_of(rotor, chosen, critical, run)
        magnetic = run("magnetic bearings", lambda: sensitivities(rotor, chosen))
        twisting, stretching, interference = run(
            "torsional and axial vibration", lambda: torsion_of(rotor, chosen, torsion_notes)
        )
    found_notes = notes(rotor, chosen, critical, near, lay, found.campbell) + torsion_notes
    return ReportData(
        rotor=rotor,
        source=source,
        options=chosen,
        layout=lay,
        critical=critical,
        critical_no_gyroscopic=found.no_gyroscopic,
        campbell=found.campbell,
        positions=positions,
        forward=sweep.forward,
        backward=sweep.backward,
        peaks=sweep.peaks,
        near=near,
        modes=shapes,
        warnings=numerical_warnings(caught),
        notes=tuple(found_notes),
        timings=tuple(steps.timings),
        operating=operating,
        operating_stress=in_service,
        assessment=assessment,
        static=static,
        forced=forced,
        frfs=frfs,
        pedestals=sweep.pedestals,
        magnetic=magnetic,
        torsional=twisting,
        axial=stretching,
        interference=interference,
    )


def numerical_warnings(caught: Sequence[warnings.WarningMessage]) -> tuple[str, ...]:
    """The analyses' numerical warnings, each once (a bearing's table-range warnings of
    every analysis merged), warned again here; other warnings pass through as they are."""
    for warning in caught:
        if not issubclass(warning.category, RotorbeamWarning):
            warnings.warn_explicit(
                warning.message, warning.category, warning.filename, warning.lineno
            )
    ours = [w for w in caught if issubclass(w.category, RotorbeamWarning)]
    numerical = tuple(str(warning.message) for warning in once_each(ours))
    for message in numerical:
        warnings.warn(message, RotorbeamWarning, stacklevel=3)
    return numerical
