"""What the report's collection step returns: one frozen value, and its parts.

:func:`rotorbeam.report.collect` fills a :class:`ReportData`; the tables, figures,
data files and the page only read it. :class:`Options` are the
:class:`~rotorbeam.report_options.ReportOptions` the report ran with, completed (the
speed range chosen when the model file gave none).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rotorbeam.analysis import Campbell, CriticalSpeeds, ModeShape
from rotorbeam.analysis.forced import ForcedResponse
from rotorbeam.analysis.frf import FrequencyResponse
from rotorbeam.analysis.magnetic import Sensitivity
from rotorbeam.analysis.pedestals import PedestalResponse
from rotorbeam.analysis.static_line import StaticLine
from rotorbeam.api684 import Assessment
from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.layout import Layout
from rotorbeam.model import Rotor
from rotorbeam.report_options import ReportOptions
from rotorbeam.results import ShaftResponse, StressDistribution
from rotorbeam.torsion import InterferenceDiagram, NaturalFrequencies

__all__ = [
    "Options",
    "Position",
    "Peak",
    "NearCritical",
    "OperatingStress",
    "ReportData",
    "Progress",
    "is_magnetic",
]

#: ``progress(label, fraction)``: what is being done and how much of the work is done.
Progress = Callable[[str, float], None]


@dataclass(frozen=True)
class Options:
    """The options the report used: its :class:`~rotorbeam.report_options.ReportOptions`
    (a model file's ``[analysis]`` table), the speed range completed.

    Attributes
    ----------
    speed_range : (float, float)
        Spin-speed range of the sweeps, rad/s.
    speed_range_given : bool
        Whether the model file gave it (otherwise chosen from the critical speeds).
    speed_points : int
        Speeds of the uniform part of the sweep.
    modes : int
        Critical speeds and modes of each direction.
    operating_range : (float, float) or None
        Operating spin-speed range, rad/s.
    allowable_stress : float or None
        Allowable reduced stress amplitude, Pa.
    units : DisplayUnits
        Units of the tables, figures and notes for people (:mod:`rotorbeam.display`).
    frf : tuple of FrfRequest
        The frequency responses asked for (``[[frf]]``).
    """

    speed_range: tuple[float, float]
    speed_range_given: bool
    speed_points: int
    modes: int
    operating_range: tuple[float, float] | None
    allowable_stress: float | None
    units: DisplayUnits = field(default_factory=DisplayUnits)
    frf: tuple[FrfRequest, ...] = ()

    def as_given(self) -> ReportOptions:
        """The :class:`~rotorbeam.report_options.ReportOptions` these were completed
        from (the speed range only if it was given): what ``data/model.toml`` writes."""
        return ReportOptions(
            speed_range=self.speed_range if self.speed_range_given else None,
            speed_points=self.speed_points,
            modes=self.modes,
            operating_range=self.operating_range,
            allowable_stress=self.allowable_stress,
            units=self.units,
            frf=self.frf,
        )

    def __post_init__(self) -> None:
        object.__setattr__(self, "units", parse_units(self.units, field="units"))


@dataclass(frozen=True)
class Position:
    """A place where the report shows the unbalance response: a disk or a bearing.

    Attributes
    ----------
    kind : str
        ``"disk"`` or ``"bearing"``.
    index : int
        Index in ``rotor.disks`` or ``rotor.bearings`` (0-based).
    x : float
        Axial position, m.
    """

    kind: str
    index: int
    x: float

    @property
    def label(self) -> str:
        """``"disk 1"``, ``"bearing 2"``: numbered from 1, like the paper's disk (1)."""
        return f"{self.kind} {self.index + 1}"


@dataclass(frozen=True)
class Peak:
    """A resonance peak of the response at one position, next to one critical speed.

    Attributes
    ----------
    position : int
        Index into :attr:`ReportData.positions`.
    direction : str
        ``"forward"`` (the unbalance response) or ``"backward"``.
    mode : int
        Which critical speed of that direction, from 1.
    critical_speed : float
        That critical speed, rad/s.
    speed : float
        Spin speed of the peak, rad/s (``NaN`` if the response has no peak there:
        a node of the mode, or too much damping).
    amplitude : float
        ``|W|`` at the peak, m (``inf`` for an undamped rotor, ``NaN`` if no peak).
    """

    position: int
    direction: str
    mode: int
    critical_speed: float
    speed: float
    amplitude: float

    @property
    def found(self) -> bool:
        """Whether the response has a peak there."""
        return bool(np.isfinite(self.speed))


@dataclass(frozen=True)
class NearCritical:
    """The response and stresses along the shaft near one forward critical speed.

    Attributes
    ----------
    mode : int
        Which forward critical speed, from 1.
    critical_speed : float
        The critical speed, rad/s.
    speed : float
        Where the response was evaluated, rad/s: the critical speed itself for a
        damped rotor, :data:`~rotorbeam.report.sweep.UNDAMPED_NEAR` times it for an
        undamped one.
    response : ShaftResponse
        :func:`rotorbeam.shaft_response` at ``speed``.
    stress : StressDistribution
        :func:`rotorbeam.shaft_stresses` at ``speed``.
    """

    mode: int
    critical_speed: float
    speed: float
    response: ShaftResponse
    stress: StressDistribution


@dataclass(frozen=True)
class OperatingStress:
    """The response and stresses along the shaft at the top of the operating range
    (the maximum continuous speed, where the unbalance force of the operating range is
    largest): what a machine sees in service, beside the stresses near its critical
    speeds (which, when those are critically damped, are not where it is loaded).

    Attributes
    ----------
    speed : float
        The top of the operating range, rad/s.
    response : ShaftResponse
        :func:`rotorbeam.shaft_response` at ``speed``.
    stress : StressDistribution
        Its stresses, :func:`rotorbeam.shaft_stresses` at ``speed``.
    """

    speed: float
    response: ShaftResponse
    stress: StressDistribution


@dataclass(frozen=True)
class ReportData:
    """Everything the report shows, as the analyses returned it.

    Attributes
    ----------
    rotor : Rotor
        The rotor analysed.
    source : str
        Where it came from (the model file), for the report's title.
    options : Options
        The analysis options used.
    layout : Layout
        Stations and fields.
    critical : CriticalSpeeds
        :func:`rotorbeam.critical_speeds` of the rotor as given (``method="auto"``:
        damped with log decrements for damped bearings).
    critical_no_gyroscopic : CriticalSpeeds
        The same with the shaft's gyroscopic moment neglected (the paper's "GM
        neglected" rows).
    campbell : Campbell
        Whirl branches over the speed range.
    positions : tuple of Position
        Disks, then bearings.
    forward, backward : ShaftResponse
        Unbalance response at the positions over the sweep grid, forward (the
        physical response) and backward whirl (the paper's Figs. 5-6 a).
    peaks : tuple of Peak
        Resonance peaks of both responses at every position, near every critical
        speed inside the speed range.
    near : tuple of NearCritical
        Response and stresses along the shaft near each forward critical speed.
    modes : tuple of ModeShape
        The mode shape at each critical speed of :attr:`critical`
        (:func:`rotorbeam.analysis.modes.shapes_at`, as
        :func:`rotorbeam.critical_mode_shapes` gives them), forward first.
    warnings : tuple of str
        Numerical trouble the analyses reported, each once.
    notes : tuple of str
        Findings about the results the reader should not miss (critical speeds in
        the operating range, stresses over the allowable, ...).
    timings : tuple of (str, float)
        Seconds spent on each step.
    operating : ShaftResponse or None
        The unbalance response at the positions at the two ends of the operating
        range (the orbits there), None without an operating range.
    operating_stress : OperatingStress or None
        The stresses along the shaft at the top of the operating range, None without
        an operating range or an unbalance.
    assessment : Assessment or None
        The API 684 / 617 checks (:func:`rotorbeam.api684.api684_checks`) when
        the model has a ``[machine]`` table, else None.
    static : StaticLine or None
        The static line under gravity on the supports (:func:`rotorbeam.static_line`,
        tabulated bearings read at :func:`static_speed`); None if the supports cannot
        hold the rotor statically.
    forced : ForcedResponse or None
        The response to the unbalance and the model's ``[[forces]]`` at the positions
        over the sweep grid (:func:`rotorbeam.forced_response`); None without forces.
    frfs : tuple of FrequencyResponse
        The frequency responses the model's ``[[frf]]`` entries ask for
        (:func:`frf_frequencies`), in their order.
    pedestals : PedestalResponse or None
        The pedestals' unbalance response over the sweep grid
        (:func:`rotorbeam.analysis.pedestals.pedestal_response`) when a bearing stands on
        a pedestal, else None.
    magnetic : tuple of Sensitivity
        The sensitivity function of every magnetic bearing's loop
        (:func:`rotorbeam.analysis.magnetic.sensitivity`), at rest and at the top of the
        operating range, bearing by bearing; empty without magnetic bearings.
    torsional, axial : NaturalFrequencies or None
        The lowest elastic torsional and axial natural frequencies of the rotor as one
        shaft (:func:`rotorbeam.torsional`, :func:`rotorbeam.axial`); None if they
        could not be computed (the notes say why).
    interference : InterferenceDiagram or None
        The torsional interference diagram over the speed range with the 1x and 2x
        orders (:func:`rotorbeam.torsion.interference_diagram`).
    """

    rotor: Rotor
    source: str
    options: Options
    layout: Layout
    critical: CriticalSpeeds
    critical_no_gyroscopic: CriticalSpeeds
    campbell: Campbell
    positions: tuple[Position, ...]
    forward: ShaftResponse
    backward: ShaftResponse
    peaks: tuple[Peak, ...]
    near: tuple[NearCritical, ...]
    modes: tuple[ModeShape, ...]
    warnings: tuple[str, ...]
    notes: tuple[str, ...]
    timings: tuple[tuple[str, float], ...]
    operating: ShaftResponse | None = None
    operating_stress: OperatingStress | None = None
    assessment: Assessment | None = None
    static: StaticLine | None = None
    forced: ForcedResponse | None = None
    frfs: tuple[FrequencyResponse, ...] = ()
    pedestals: PedestalResponse | None = None
    magnetic: tuple[Sensitivity, ...] = ()
    torsional: NaturalFrequencies | None = None
    axial: NaturalFrequencies | None = None
    interference: InterferenceDiagram | None = None

    @property
    def on_magnetic_bearings(self) -> bool:
        """Whether a bearing is magnetic (its critical speeds are the Campbell crossings:
        a controller has no undamped limit)."""
        return is_magnetic(self.rotor)

    @property
    def damped(self) -> bool:
        """Whether the bearings have damping (the critical speeds carry log decrements)."""
        return self.critical.forward_log_dec is not None

    @property
    def has_unbalance(self) -> bool:
        """Whether any disk is unbalanced (otherwise the response is zero)."""
        return bool(np.any(self.layout.unbalance != 0))

    def response(self, direction: str) -> ShaftResponse:
        """The sweep of one direction."""
        return self.forward if direction == "forward" else self.backward

    def peaks_at(self, position: int, direction: str = "forward") -> tuple[Peak, ...]:
        """The peaks of one position and direction, by mode."""
        return tuple(p for p in self.peaks if p.position == position and p.direction == direction)


def is_magnetic(rotor: Rotor) -> bool:
    """Whether any bearing of ``rotor`` is a magnetic bearing."""
    return any(b.amb is not None for b in rotor.bearings)
