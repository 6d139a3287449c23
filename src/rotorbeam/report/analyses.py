"""Run every analysis the report shows and keep the results in one frozen value.

:func:`collect` only calls the public analyses of :mod:`rotorbeam` and arranges
what they return; it computes no physics of its own. The one thing it adds is
the sweep grid: lightly damped resonances are far narrower than any uniform grid
resolves (a half-power width ``2 zeta Omega`` of about 1 rad/s at 440 rad/s on the
paper's rotor), so the grid is the uniform one plus dense clusters around each
critical speed, and the resonance peaks are read off the clusters.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TypeVar

import numpy as np

from rotorbeam._threads import once_each
from rotorbeam.analysis import (
    Campbell,
    CriticalSpeeds,
    ModeShape,
    campbell,
    critical_speeds,
    shaft_response,
    shaft_stresses,
)
from rotorbeam.analysis.forced import ForcedResponse, forced_response
from rotorbeam.analysis.frf import FrequencyResponse, frf
from rotorbeam.analysis.magnetic import Sensitivity, sensitivity
from rotorbeam.analysis.modes import shapes_at
from rotorbeam.analysis.peak_reading import peak_maximum
from rotorbeam.analysis.pedestals import PedestalResponse, pedestal_response

# Without the public function's "no unbalance" warning: a report says so in its own words.
from rotorbeam.analysis.response import response_to_unbalance as unbalance_response
from rotorbeam.analysis.static_line import StaticLine, static_line
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.api684 import Assessment, api684_checks
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.results import ShaftResponse, StressDistribution
from rotorbeam.torsion import (
    InterferenceDiagram,
    NaturalFrequencies,
    axial,
    interference_diagram,
    torsional,
)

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

#: ``progress(label, fraction)``: what is being done and how much of the work is done.
Progress = Callable[[str, float], None]
T = TypeVar("T")

#: Default top of the speed range: this much above the highest critical speed found.
RANGE_MARGIN = 1.25
#: Cluster of the sweep around each critical speed: points within +-CLUSTER_SPAN
#: half-power widths, and a sparser skirt out to +-SKIRT_SPAN widths, or to
#: +-SKIRT_RELATIVE of the critical speed if that is wider.
CLUSTER_POINTS = 201
CLUSTER_SPAN = 4.0
SKIRT_POINTS = 40
SKIRT_SPAN = 40.0
SKIRT_RELATIVE = 0.02
#: Smallest relative half-power width used for a cluster (a mode all but undamped).
MIN_RELATIVE_WIDTH = 1e-7
#: Undamped rotors: closest approach of the sweep to a critical speed (relative);
#: the response at the critical speed itself is unbounded.
UNDAMPED_CLOSEST = 1e-4
#: Undamped rotors: the global response and stresses "near" a critical speed are
#: evaluated at this fraction of it.
UNDAMPED_NEAR = 0.99
#: Branches drawn in the Campbell diagram are followed on this many spin speeds.
#: Not 41: with the default range (1.25 times the highest critical speed), 41
#: speeds put one exactly on that critical speed, where campbell() misses the
#: crossing (it looks for a strict sign change of |Re omega| - Omega).
CAMPBELL_POINTS = 42
#: Values of Q in the report's Level I sweep (Q_0 is root-found on the exact log
#: decrement, not read off the sweep: fewer points cost only the figure's resolution).
ASSESSMENT_STABILITY_POINTS = 11
#: Two critical speeds of one direction closer than this (relative) are "close".
CLOSE_MODES = 0.01
#: Magnetic bearings: frequencies of the sensitivity function, geometric from
#: SENSITIVITY_LOW rad/s to SENSITIVITY_SPAN times the top speed (and past the
#: controller's filters' corners 1 / tau, 1 / lag), then refined around the peak.
SENSITIVITY_LOW = 1.0
SENSITIVITY_SPAN = 20.0
SENSITIVITY_POINTS = 600
SENSITIVITY_REFINE = 201
#: Torsional and axial natural frequencies listed (elastic ones; the rigid-body mode
#: apart).
TORSION_MODES = 4


@dataclass(frozen=True)
class Options:
    """The analysis options the report used (the model's ``[analysis]`` table, completed).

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
    """

    speed_range: tuple[float, float]
    speed_range_given: bool
    speed_points: int
    modes: int
    operating_range: tuple[float, float] | None
    allowable_stress: float | None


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
        damped rotor, :data:`UNDAMPED_NEAR` times it for an undamped one.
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


def _widths(critical: CriticalSpeeds, direction: str) -> np.ndarray:
    """Half-power widths ``2 zeta Omega`` of the critical speeds (rad/s), with a floor."""
    speeds = critical.direction(direction)
    log_dec = critical.log_dec(direction)
    zeta = np.zeros(speeds.shape) if log_dec is None else np.asarray(log_dec) / (2 * np.pi)
    return np.maximum(2 * zeta, MIN_RELATIVE_WIDTH) * speeds


def sweep_speeds(
    speed_range: tuple[float, float],
    points: int,
    centres: np.ndarray,
    widths: np.ndarray,
    *,
    damped: bool,
) -> np.ndarray:
    """The sweep grid: ``points`` uniform speeds plus a dense cluster at each centre.

    Parameters
    ----------
    speed_range : (float, float)
        Lowest and highest spin speed, rad/s (0 itself is left out: the response
        at rest is zero).
    points : int
        Uniform speeds.
    centres, widths : ndarray
        Critical speeds and their half-power widths ``2 zeta Omega``, rad/s.
    damped : bool
        For an undamped rotor the clusters approach each centre geometrically, to
        :data:`UNDAMPED_CLOSEST` of it, and never reach it.

    Returns
    -------
    ndarray
        Sorted distinct speeds, rad/s.
    """
    low, high = speed_range
    grid = [np.linspace(low, high, points)]
    for centre, width in zip(centres, widths, strict=True):
        reach = max(SKIRT_SPAN * width, SKIRT_RELATIVE * centre)
        if damped:
            core = np.linspace(-CLUSTER_SPAN, CLUSTER_SPAN, CLUSTER_POINTS) * width
            skirt = np.geomspace(
                CLUSTER_SPAN * width, max(reach, 1.01 * CLUSTER_SPAN * width), SKIRT_POINTS
            )
            offsets = np.concatenate([-skirt[::-1], core, skirt])
        else:
            near = np.geomspace(UNDAMPED_CLOSEST * centre, reach, CLUSTER_POINTS)
            offsets = np.concatenate([-near[::-1], near])
        grid.append(centre + offsets)
    speeds = np.unique(np.concatenate(grid))
    keep = (speeds >= low) & (speeds <= high) & (speeds > 0)
    if not damped and centres.size:
        # Never at (or within rounding of) an undamped critical speed.
        distance = np.abs(speeds[:, None] - centres[None, :]) / centres[None, :]
        keep &= distance.min(axis=1) >= UNDAMPED_CLOSEST * (1 - 1e-9)
    return speeds[keep]


def _peak_windows(centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Half-width of the window searched for each peak: two half-power widths, and
    never past half-way to a neighbouring critical speed."""
    half = 2.0 * widths
    if centres.size > 1:
        order = np.argsort(centres)
        spacing = np.diff(centres[order])
        gaps = np.minimum(np.r_[np.inf, spacing], np.r_[spacing, np.inf])
        half[order] = np.minimum(half[order], 0.45 * gaps)
    return half


def _peaks(
    rotor: Rotor,
    response: ShaftResponse,
    centres: np.ndarray,
    widths: np.ndarray,
    damped: bool,
) -> list[Peak]:
    """Resonance peaks of ``response`` near each centre, at every position.

    The sweep's best sample in each window brackets the peak (no peak where it is on
    the window's edge); the peak is then the maximum of the exact response in that
    bracket (:func:`rotorbeam.analysis.peak_reading.peak_maximum`, the maximiser of
    :func:`rotorbeam.resonance_peaks` and of the critical speeds' peak reading), all
    windows of all positions at once.
    """
    direction = response.direction
    positions = response.x.size
    if not damped:
        return [
            Peak(p, direction, mode, float(c), float(c), math.inf)
            for mode, c in enumerate(centres, start=1)
            for p in range(positions)
        ]
    half = _peak_windows(centres, widths)
    speed = response.speed
    amplitude = response.amplitude
    found: list[tuple[int, int, float]] = []  # (mode, position, centre)
    lower: list[float] = []
    upper: list[float] = []
    for mode, (centre, window) in enumerate(zip(centres, half, strict=True), start=1):
        inside = np.flatnonzero(np.abs(speed - centre) <= window)
        for p in range(positions):
            found.append((mode, p, float(centre)))
            k = inside[int(np.argmax(amplitude[inside, p]))] if inside.size else -1
            if inside.size < 3 or k in (inside[0], inside[-1]):
                lower.append(math.nan)  # the sweep shows no peak in the window
                upper.append(math.nan)
            else:
                lower.append(float(speed[k - 1]))
                upper.append(float(speed[k + 1]))
    low, high = np.array(lower), np.array(upper)
    good = np.isfinite(low)
    at = np.full(low.size, math.nan)
    exact = np.full(low.size, math.nan)
    if good.any():
        columns = np.array([f[1] for f in found])[good]

        def height(speeds: np.ndarray) -> np.ndarray:
            grid = speeds.reshape(columns.size, -1)
            values = unbalance_response(rotor, speeds, at=response.x, direction=direction)
            picked = values.amplitude.reshape(columns.size, grid.shape[1], positions)
            return picked[np.arange(columns.size), :, columns].ravel()

        at[good], _ = peak_maximum(height, low[good], high[good])
        refined = unbalance_response(rotor, at[good], at=response.x, direction=direction)
        exact[good] = refined.amplitude[np.arange(columns.size), columns]
    return [
        Peak(p, direction, mode, centre, float(s), float(a))
        for (mode, p, centre), s, a in zip(found, at, exact, strict=True)
    ]


class _Steps:
    """Timings of the steps and the progress callback, in one place."""

    # Rough relative cost of each step, for the progress fraction.
    WEIGHTS = {
        "critical speeds": 3.0,
        "critical speeds, shaft gyroscopic moment neglected": 3.0,
        "Campbell diagram": 8.0,
        "unbalance response": 2.0,
        "response along the shaft": 1.0,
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

    def run(self, label: str, function: Callable[[], object]):
        if self.progress is not None:
            self.progress(label, self.done / self.total)
        start = time.perf_counter()
        value = function()
        self.timings.append((label, time.perf_counter() - start))
        self.done += self.WEIGHTS[label]
        if self.progress is not None:
            self.progress(label, self.done / self.total)
        return value


def _options(rotor: Rotor, critical: CriticalSpeeds) -> Options:
    analysis = rotor.analysis
    given = analysis.speed_range is not None
    if given:
        speed_range = analysis.speed_range
    elif rotor.machine is not None:
        # A machine's speeds: to 1.25 x its trip speed (its MCS without one), as API 684's
        # checks; not chased up to modes far beyond what the machine ever runs at.
        top = rotor.machine.trip if rotor.machine.trip is not None else rotor.machine.mcs
        speed_range = (0.0, RANGE_MARGIN * top)
    else:
        speeds = np.concatenate([critical.forward, critical.backward])
        top = float(np.nanmax(speeds)) if speeds.size else 0.0
        if analysis.operating_range is not None:
            top = max(top, analysis.operating_range[1])
        speed_range = (0.0, RANGE_MARGIN * top)
    return Options(
        speed_range=speed_range,
        speed_range_given=given,
        speed_points=analysis.speed_points,
        modes=analysis.modes,
        operating_range=analysis.operating_range,
        allowable_stress=analysis.allowable_stress,
    )


def _positions(rotor: Rotor) -> tuple[Position, ...]:
    disks = [Position("disk", i, d.x) for i, d in enumerate(rotor.disks)]
    bearings = [Position("bearing", i, b.x) for i, b in enumerate(rotor.bearings)]
    return tuple(disks + bearings)


def unstable_branches(diagram: Campbell) -> list[tuple[str, float, float, float, float]]:
    """The Campbell branches that are unstable somewhere: ``(label, from, to, least log
    decrement, at speed)``, speeds in rad/s, in branch order."""
    from rotorbeam.labels import branch_labels

    labels = branch_labels(diagram.direction)
    unstable = diagram.unstable
    found = []
    for b in np.flatnonzero(unstable.any(axis=0)):
        where = diagram.speed[unstable[:, b]]
        decrement = np.where(unstable[:, b], diagram.log_dec[:, b], np.inf)
        k = int(np.argmin(decrement))
        found.append(
            (
                labels[b],
                float(where.min()),
                float(where.max()),
                float(decrement[k]),
                float(diagram.speed[k]),
            )
        )
    return found


def _notes(
    rotor: Rotor,
    options: Options,
    critical: CriticalSpeeds,
    near: tuple[NearCritical, ...],
    diagram: Campbell | None = None,
) -> list[str]:
    """Findings the reader should not miss, in plain words."""
    notes = []
    if diagram is not None:
        for label, start, stop, least, at in unstable_branches(diagram):
            notes.append(
                f"UNSTABLE: the whirl branch {label} of the Campbell diagram has a negative "
                f"logarithmic decrement from {start:.6g} to {stop:.6g} rad/s (down to "
                f"{least:.3g} at {at:.6g} rad/s): a vibration in that mode grows instead of "
                "dying out, and the rotor must not run there. Cross-coupled support "
                "stiffness (kyz != kzy) usually drives it; more damping or less "
                "cross-coupling is the cure."
            )
    low, high = options.speed_range
    for direction in ("forward", "backward"):
        speeds = critical.direction(direction)
        outside = speeds[(speeds < low) | (speeds > high)]
        if outside.size:
            listed = ", ".join(f"{s:.6g}" for s in outside)
            notes.append(
                f"{direction} critical speed(s) {listed} rad/s lie outside the speed range "
                f"{low:.6g}-{high:.6g} rad/s: they are listed in the critical speeds table "
                "only (marked there), not in the headlines, sweeps, orbits, mode shapes or "
                "stresses."
            )
        ordered = np.sort(speeds)
        for a, b in zip(ordered[:-1], ordered[1:], strict=True):
            if b - a < CLOSE_MODES * b:
                notes.append(
                    f"two {direction} critical speeds lie close together ({a:.6g} and "
                    f"{b:.6g} rad/s): their response peaks merge, and each reading of them "
                    "is less certain than usual."
                )
    if options.operating_range is not None:
        op_low, op_high = options.operating_range
        for direction in ("forward", "backward"):
            for k, speed in enumerate(critical.direction(direction), start=1):
                if op_low <= speed <= op_high:
                    notes.append(
                        f"the {direction} critical speed {k} ({speed:.6g} rad/s) lies inside "
                        f"the operating range {op_low:.6g}-{op_high:.6g} rad/s."
                    )
    if not rotor.isotropic:
        names = ", ".join(f"B{i}" for i, b in enumerate(rotor.bearings, start=1) if not b.isotropic)
        notes.append(
            f"anisotropic supports ({names}): the orbits are ellipses, forward and backward "
            "whirl couple, and the unbalance excites the backward modes too. The response "
            "shown is the orbit's semi-major axis; the 'backward' response plots show the "
            "same (physical) response, read at the backward critical speeds."
        )
    if not rotor.damped:
        notes.append(
            "the bearings have no damping: the response at a critical speed is unbounded. "
            "The sweep stops short of each critical speed, and the response and stresses "
            f"'near' a critical speed are shown at {UNDAMPED_NEAR:g} times it; their size "
            "depends on that choice. Give the bearings damping (c) for realistic amplitudes."
        )
    if not np.any(layout(rotor).unbalance != 0):
        notes.append(
            "no disk has an eccentricity: the unbalance response and the stresses are zero. "
            "Give a disk an eccentricity (and phase) to see them."
        )
    allowable = options.allowable_stress
    if allowable is not None:
        for item in near:
            if item.stress.max_reduced > allowable:
                notes.append(
                    f"near the forward critical speed {item.mode} ({item.speed:.6g} rad/s) the "
                    f"reduced stress reaches {item.stress.max_reduced / 1e6:.4g} MPa at x = "
                    f"{item.stress.x_max:.4g} m, above the allowable "
                    f"{allowable / 1e6:.4g} MPa."
                )
    return notes


def collect(
    rotor: Rotor,
    *,
    source: str = "",
    progress: Progress | None = None,
    campbell_points: int = CAMPBELL_POINTS,
    progress_end: float = 1.0,
) -> ReportData:
    """Run the report's analyses on ``rotor``.

    Parameters
    ----------
    rotor : Rotor
        The rotor; ``rotor.analysis`` holds the options (speed range, points,
        modes, operating range, allowable stress).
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

    Warns
    -----
    RotorbeamWarning
        Each numerical warning of the analyses, once, after all of them ran.
    """
    steps = _Steps(progress, progress_end)
    modes = rotor.analysis.modes
    lay = layout(rotor)
    positions = _positions(rotor)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if is_magnetic(rotor):
            # A controller has no undamped limit (critical_speeds refuses it): the
            # critical speeds are the Campbell diagram's crossings of the 1X line,
            # closed-loop roots with their log decrements.
            options = _magnetic_options(rotor)
            low, high = options.speed_range
            grid = np.linspace(low, high, campbell_points)
            diagram = steps.run("Campbell diagram", lambda: campbell(rotor, grid, count=modes))
            critical = crossing_speeds(diagram, rotor.shaft_gyroscopic)
            no_gyro = steps.run(
                "critical speeds, shaft gyroscopic moment neglected",
                lambda: labelled(
                    "shaft gyroscopic moment neglected",
                    lambda: crossing_speeds(
                        campbell(rotor.with_options(shaft_gyroscopic=False), grid, count=modes),
                        False,
                    ),
                ),
            )
        else:
            critical = steps.run("critical speeds", lambda: critical_speeds(rotor, count=modes))
            options = _options(rotor, critical)
            no_gyro = steps.run(
                "critical speeds, shaft gyroscopic moment neglected",
                lambda: labelled(
                    "shaft gyroscopic moment neglected",
                    lambda: critical_speeds(
                        rotor.with_options(shaft_gyroscopic=False), count=modes
                    ),
                ),
            )
            low, high = options.speed_range
            diagram = steps.run(
                "Campbell diagram",
                lambda: campbell(rotor, np.linspace(low, high, campbell_points), count=modes),
            )

        damped = critical.forward_log_dec is not None
        centres = {d: critical.direction(d) for d in ("forward", "backward")}
        widths = {d: _widths(critical, d) for d in ("forward", "backward")}
        in_range = {d: (centres[d] >= low) & (centres[d] <= high) for d in centres}
        speeds = sweep_speeds(
            options.speed_range,
            options.speed_points,
            np.concatenate([centres[d][in_range[d]] for d in centres]),
            np.concatenate([widths[d][in_range[d]] for d in centres]),
            damped=damped,
        )
        at = [p.x for p in positions]

        def sweeps():
            if not rotor.isotropic:
                # One response: its orbits carry both whirl components, and the
                # unbalance excites the backward modes too (docs/theory.md section 8).
                response = unbalance_response(rotor, speeds, at=at)
                return response, response
            return tuple(
                unbalance_response(rotor, speeds, at=at, direction=d)
                for d in ("forward", "backward")
            )

        forward, backward = steps.run("unbalance response", sweeps)
        pedestals = None
        if any(b.pedestal is not None for b in rotor.bearings):
            pedestals = pedestal_response(rotor, speeds)  # (with the response's step)
        peaks: list[Peak] = []
        for direction, response in (("forward", forward), ("backward", backward)):
            keep = in_range[direction]
            peaks += _peaks(
                rotor, response, centres[direction][keep], widths[direction][keep], damped
            )

        def along():
            items = []
            for k, speed in enumerate(critical.forward, start=1):
                if not (np.isfinite(speed) and low <= speed <= high):
                    continue  # beyond the speed range: in the tables only
                at_speed = float(speed if damped else UNDAMPED_NEAR * speed)
                items.append(
                    NearCritical(
                        mode=k,
                        critical_speed=float(speed),
                        speed=at_speed,
                        response=shaft_response(rotor, at_speed),
                        stress=shaft_stresses(rotor, at_speed),
                    )
                )
            return tuple(items)

        near = steps.run("response along the shaft", along)
        operating = None
        if options.operating_range is not None:
            ends = sorted({s for s in options.operating_range if s > 0})
            if ends:
                operating = unbalance_response(rotor, ends, at=at)
        shapes = steps.run("mode shapes", lambda: shapes_at(rotor, within(critical, low, high)))
        static = steps.run("static line", lambda: _static(rotor, options))
        forced = None
        if rotor.forces:
            forced = steps.run("harmonic forces", lambda: forced_response(rotor, speeds, at=at))
        frfs = steps.run(
            "frequency responses",
            lambda: tuple(_frf(rotor, r, options) for r in rotor.analysis.frf),
        )
        assessment = None
        # (Not on magnetic bearings: API 684's undamped map has no controller in it.)
        if rotor.machine is not None and rotor.damped and not is_magnetic(rotor):
            assessment = steps.run(
                "API 684 / 617 assessment",
                lambda: api684_checks(
                    rotor,
                    count=modes,
                    stability_points=ASSESSMENT_STABILITY_POINTS,
                    # The report's own critical speeds (damped: the rotor is), once.
                    critical=critical if critical.method == "damped" else None,
                ),
            )

        magnetic = steps.run("magnetic bearings", lambda: _sensitivities(rotor, options))
        torsion_notes: list[str] = []
        twisting, stretching, interference = steps.run(
            "torsional and axial vibration", lambda: _torsion(rotor, options, torsion_notes)
        )

    numerical: list[str] = []
    for warning in caught:
        if not issubclass(warning.category, RotorbeamWarning):
            warnings.warn_explicit(
                warning.message, warning.category, warning.filename, warning.lineno
            )
    # One per message (a bearing's table-range warnings of every analysis merged).
    for warning in once_each([w for w in caught if issubclass(w.category, RotorbeamWarning)]):
        numerical.append(str(warning.message))
    for message in numerical:
        warnings.warn(message, RotorbeamWarning, stacklevel=2)
    return ReportData(
        rotor=rotor,
        source=source,
        options=options,
        layout=lay,
        critical=critical,
        critical_no_gyroscopic=no_gyro,
        campbell=diagram,
        positions=positions,
        forward=forward,
        backward=backward,
        peaks=tuple(peaks),
        near=near,
        modes=shapes,
        warnings=tuple(numerical),
        notes=tuple(_notes(rotor, options, critical, near, diagram) + torsion_notes),
        timings=tuple(steps.timings),
        operating=operating,
        assessment=assessment,
        static=static,
        forced=forced,
        frfs=frfs,
        pedestals=pedestals,
        magnetic=magnetic,
        torsional=twisting,
        axial=stretching,
        interference=interference,
    )


def labelled(label: str, run: Callable[[], T]) -> T:
    """``run()``, its numerical warnings said to come from ``label`` (the rotor without
    the shaft's gyroscopic moment: the same trouble, told apart from the main run's)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = run()
    for warning in caught:
        message = warning.message
        mergeable = getattr(message, "merge_key", None) is not None  # a table's range: as is
        if issubclass(warning.category, RotorbeamWarning) and not mergeable:
            message = RotorbeamWarning(f"{label}: {message}")
        warnings.warn_explicit(message, warning.category, warning.filename, warning.lineno)
    return result


def within(critical: CriticalSpeeds, low: float, high: float) -> CriticalSpeeds:
    """The critical speeds in ``[low, high]`` (rad/s); those beyond are NaN (skipped by
    the mode shapes): a report draws nothing beyond its speed range."""

    def keep(values, speeds):
        if values is None:
            return None
        inside = (speeds >= low) & (speeds <= high)
        return np.where(inside, values, np.nan)

    return replace(
        critical,
        forward=keep(critical.forward, critical.forward),
        backward=keep(critical.backward, critical.backward),
        forward_log_dec=keep(critical.forward_log_dec, critical.forward),
        backward_log_dec=keep(critical.backward_log_dec, critical.backward),
    )


def frf_frequencies(request, options: Options) -> np.ndarray:
    """The excitation frequencies of an ``[[frf]]`` entry, rad/s: its list, its range,
    else 0 to the report's top speed, ``frequency_points`` of them."""
    if request.frequencies is not None:
        return np.array(request.frequencies)
    low, high = request.frequency_range or (0.0, options.speed_range[1])
    return np.linspace(low, high, request.frequency_points)


def _frf(rotor: Rotor, request, options: Options) -> FrequencyResponse:
    return frf(
        rotor,
        speed=request.speed,
        inputs=(request.input, request.input_direction, request.input_kind),
        outputs=[(x, request.output_kind) for x in request.outputs],
        frequencies=frf_frequencies(request, options),
        quantity=request.quantity,
    )


def static_speed(options: Options) -> float:
    """The spin speed at which the report reads tabulated bearings for the static line:
    the middle of the operating range, else 0 rad/s."""
    if options.operating_range is None:
        return 0.0
    return 0.5 * (options.operating_range[0] + options.operating_range[1])


def _static(rotor: Rotor, options: Options) -> StaticLine | None:
    """The static line under standard gravity, or None if the supports cannot hold it."""
    try:
        return static_line(rotor, speed=static_speed(options))
    except RotorbeamError:
        return None


def with_analysis(rotor: Rotor, **changes: object) -> Rotor:
    """A copy of ``rotor`` with some analysis options changed (``None`` values ignored)."""
    changes = {k: v for k, v in changes.items() if v is not None}
    if not changes:
        return rotor
    return replace(rotor, analysis=replace(rotor.analysis, **changes))


def is_magnetic(rotor: Rotor) -> bool:
    """Whether any bearing of ``rotor`` is a magnetic bearing."""
    return any(b.amb is not None for b in rotor.bearings)


def crossing_speeds(diagram: Campbell, shaft_gyroscopic: bool) -> CriticalSpeeds:
    """The critical speeds of a Campbell diagram: its crossings of the 1X line (damped,
    with their log decrements), ascending in each direction; ``method="damped"``."""
    found: dict[str, list[tuple[float, float]]] = {"forward": [], "backward": []}
    for crossing in diagram.crossings:
        found[crossing.direction].append((crossing.speed, crossing.log_dec))
    arrays = {}
    for direction, pairs in found.items():
        pairs.sort()
        arrays[direction] = np.array([p[0] for p in pairs], dtype=float)
        arrays[direction + "_log_dec"] = np.array([p[1] for p in pairs], dtype=float)
    return CriticalSpeeds(
        forward=arrays["forward"],
        backward=arrays["backward"],
        forward_log_dec=arrays["forward_log_dec"],
        backward_log_dec=arrays["backward_log_dec"],
        method="damped",
        shaft_gyroscopic=shaft_gyroscopic,
        root_count={},
    )


def _magnetic_options(rotor: Rotor) -> Options:
    """The options of a rotor on magnetic bearings: without a speed range in the model
    (or a machine's), up to :data:`RANGE_MARGIN` times its highest whirl frequency at
    rest (the crossings of the 1X line are near them)."""
    if rotor.analysis.speed_range is not None or rotor.machine is not None:
        return _options(rotor, crossing_speeds_empty())
    rest = whirl_frequencies(rotor, 0.0, count=rotor.analysis.modes)
    values = np.abs(np.concatenate([rest.forward.eigenvalue.real, rest.backward.eigenvalue.real]))
    top = float(values.max()) if values.size else 0.0
    return _options(rotor, replace(crossing_speeds_empty(), forward=np.array([top])))


def crossing_speeds_empty() -> CriticalSpeeds:
    """No critical speeds (damped): where a range is chosen without them."""
    none = np.zeros(0)
    return CriticalSpeeds(none, none, none, none, "damped", True, {})


def sensitivity_frequencies(rotor: Rotor, bearing: int, options: Options) -> np.ndarray:
    """The frequencies (rad/s) the report evaluates the sensitivity function of magnetic
    bearing ``bearing`` (from 1) on: geometric from :data:`SENSITIVITY_LOW` to
    :data:`SENSITIVITY_SPAN` times the top speed and past the controller's corners."""
    amb = rotor.bearings[bearing - 1].amb
    assert amb is not None
    top = SENSITIVITY_SPAN * max(options.speed_range[1], SENSITIVITY_LOW * 10)
    for constant in (amb.tau, amb.lag):
        if constant > 0:
            top = max(top, 2.0 / constant)
    return np.geomspace(SENSITIVITY_LOW, top, SENSITIVITY_POINTS)


def sensitivity_speeds(options: Options) -> tuple[float, ...]:
    """The spin speeds of the sensitivity functions: at rest, and at the top of the
    operating range when there is one (rad/s)."""
    if options.operating_range is None or options.operating_range[1] <= 0:
        return (0.0,)
    return (0.0, float(options.operating_range[1]))


def _sensitivities(rotor: Rotor, options: Options) -> tuple[Sensitivity, ...]:
    """Every magnetic bearing's sensitivity function at :func:`sensitivity_speeds`, the
    grid refined around its peak (the peak is then read off the refined grid)."""
    if not is_magnetic(rotor) or not rotor.isotropic:
        return ()
    found = []
    for number, bearing in enumerate(rotor.bearings, start=1):
        if bearing.amb is None:
            continue
        grid = sensitivity_frequencies(rotor, number, options)
        for speed in sensitivity_speeds(options):
            rough = sensitivity(rotor, number, grid, speed=speed)
            k = int(np.argmin(np.abs(grid - rough.peak_frequency)))
            fine = np.linspace(
                grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)], SENSITIVITY_REFINE
            )
            found.append(sensitivity(rotor, number, np.union1d(grid, fine), speed=speed))
    return tuple(found)


def _torsion(
    rotor: Rotor, options: Options, notes: list[str]
) -> tuple[NaturalFrequencies | None, NaturalFrequencies | None, InterferenceDiagram | None]:
    """Torsional and axial natural frequencies of the rotor as one shaft and its
    torsional interference diagram over the speed range (1x and 2x, the operating
    range's API margins); what cannot be computed is None, with a note."""
    results: list[object] = []
    for name, run in (
        ("torsional", lambda: torsional(rotor, count=TORSION_MODES)),
        ("axial", lambda: axial(rotor, count=TORSION_MODES)),
        (
            "torsional interference diagram",
            lambda: interference_diagram(
                rotor,
                count=TORSION_MODES,
                speeds=(0.0, options.speed_range[1]),
                operating_range=options.operating_range,
            ),
        ),
    ):
        try:
            results.append(run())
        except RotorbeamError as error:
            notes.append(f"{name} vibration: not computed ({error}).")
            results.append(None)
    twisting, stretching, diagram = results
    return twisting, stretching, diagram  # type: ignore[return-value]
