"""The report's analyses, one function a step: each runs its analysis once.

:func:`rotorbeam.report.collect` calls these in order and keeps what they return in a
:class:`~rotorbeam.report.records.ReportData`. They only call the public analyses of
:mod:`rotorbeam` and arrange what they return; the one thing added is the sweep grid
(:mod:`rotorbeam.report.sweep`). Every analysis runs once per rotor: the critical
speeds of the rotor as given and of the rotor without the shaft's gyroscopic moment
(another rotor), the Campbell diagram, the sweep; the API 684 checks reuse the
report's own damped critical speeds.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any, TypeVar, cast

import numpy as np

from rotorbeam.analysis import (
    Campbell,
    CriticalSpeeds,
    campbell,
    critical_speeds,
    shaft_response,
)
from rotorbeam.analysis.frf import FrequencyResponse, Quantity, frf
from rotorbeam.analysis.magnetic import Sensitivity, sensitivity
from rotorbeam.analysis.pedestals import PedestalResponse, pedestal_response

# Without the public function's "no unbalance" warning: a report says so in its own words.
from rotorbeam.analysis.response import Direction
from rotorbeam.analysis.response import response_to_unbalance as unbalance_response
from rotorbeam.analysis.static_line import StaticLine, reading_speed, static_line
from rotorbeam.analysis.stress import stresses_along
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.api684 import Assessment, api684_checks
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.model import Rotor
from rotorbeam.report.records import (
    NearCritical,
    OperatingStress,
    Options,
    Peak,
    Position,
    is_magnetic,
)
from rotorbeam.report.sweep import UNDAMPED_NEAR, half_power_widths, sweep_peaks, sweep_speeds
from rotorbeam.report_options import ReportOptions
from rotorbeam.results import ShaftResponse
from rotorbeam.torsion import (
    InterferenceDiagram,
    NaturalFrequencies,
    axial,
    interference_diagram,
    torsional,
)

__all__ = [
    "Run",
    "Criticals",
    "Sweep",
    "resolve_options",
    "critical_step",
    "sweep_step",
    "near_critical",
    "operating_response",
    "operating_stress",
    "frequency_responses",
    "frf_frequencies",
    "static_speed",
    "static_of",
    "assessment_of",
    "sensitivities",
    "sensitivity_frequencies",
    "sensitivity_speeds",
    "torsion_of",
    "positions_of",
    "labelled",
    "within",
    "crossing_speeds",
    "crossing_speeds_empty",
]

T = TypeVar("T")
DIRECTIONS: tuple[Direction, Direction] = ("forward", "backward")
#: ``run(label, function)``: one timed step of the collection (its progress reported).
Run = Callable[[str, Callable[[], Any]], Any]

#: Default top of the speed range: this much above the highest critical speed found.
RANGE_MARGIN = 1.25
#: Branches drawn in the Campbell diagram are followed on this many spin speeds.
#: Not 41: with the default range (1.25 times the highest critical speed), 41
#: speeds put one exactly on that critical speed, where campbell() misses the
#: crossing (it looks for a strict sign change of |Re omega| - Omega).
CAMPBELL_POINTS = 42
#: Values of Q in the report's Level I sweep (Q_0 is root-found on the exact log
#: decrement, not read off the sweep: fewer points cost only the figure's resolution).
ASSESSMENT_STABILITY_POINTS = 11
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
#: The shaft's gyroscopic moment neglected: the label of that rotor's warnings.
NO_GYROSCOPIC = "shaft gyroscopic moment neglected"


def resolve_options(rotor: Rotor, options: ReportOptions, critical: CriticalSpeeds) -> Options:
    """The report's options completed: the speed range given, else to
    :data:`RANGE_MARGIN` times the machine's trip (its MCS), else times the highest
    critical speed found (and the top of the operating range)."""
    given = options.speed_range is not None
    if options.speed_range is not None:
        speed_range = options.speed_range
    elif rotor.machine is not None:
        # A machine's speeds: to 1.25 x its trip speed (its MCS without one), as API 684's
        # checks; not chased up to modes far beyond what the machine ever runs at.
        top = rotor.machine.trip if rotor.machine.trip is not None else rotor.machine.mcs
        speed_range = (0.0, RANGE_MARGIN * top)
    else:
        speeds = np.concatenate([critical.forward, critical.backward])
        top = float(np.nanmax(speeds)) if speeds.size else 0.0
        if options.operating_range is not None:
            top = max(top, options.operating_range[1])
        speed_range = (0.0, RANGE_MARGIN * top)
    return Options(
        speed_range=speed_range,
        speed_range_given=given,
        speed_points=options.speed_points,
        modes=options.modes,
        operating_range=options.operating_range,
        allowable_stress=options.allowable_stress,
        units=options.units,
        frf=options.frf,
    )


def magnetic_options(rotor: Rotor, options: ReportOptions) -> Options:
    """The options of a rotor on magnetic bearings: without a speed range in the model
    (or a machine's), up to :data:`RANGE_MARGIN` times its highest whirl frequency at
    rest (the crossings of the 1X line are near them)."""
    if options.speed_range is not None or rotor.machine is not None:
        return resolve_options(rotor, options, crossing_speeds_empty())
    rest = whirl_frequencies(rotor, 0.0, count=options.modes)
    values = np.abs(np.concatenate([rest.forward.eigenvalue.real, rest.backward.eigenvalue.real]))
    top = float(values.max()) if values.size else 0.0
    return resolve_options(
        rotor, options, replace(crossing_speeds_empty(), forward=np.array([top]))
    )


@dataclass(frozen=True)
class Criticals:
    """The first steps' results: the options completed, the critical speeds of the rotor
    and of the rotor without the shaft's gyroscopic moment, and the Campbell diagram."""

    options: Options
    critical: CriticalSpeeds
    no_gyroscopic: CriticalSpeeds
    campbell: Campbell


def critical_step(
    rotor: Rotor, options: ReportOptions, run: Run, campbell_points: int = CAMPBELL_POINTS
) -> Criticals:
    """The critical speeds (with and without the shaft's gyroscopic moment), the
    options completed from them, and the Campbell diagram over the speed range.

    On magnetic bearings the critical speeds are the Campbell diagram's crossings of
    the 1X line (closed-loop roots with their log decrements): a controller has no
    undamped limit, which :func:`rotorbeam.critical_speeds` refuses."""
    modes = options.modes
    no_gyro_rotor = rotor.with_options(shaft_gyroscopic=False)
    if is_magnetic(rotor):
        chosen = magnetic_options(rotor, options)
        grid = np.linspace(*chosen.speed_range, campbell_points)
        diagram = run("Campbell diagram", lambda: campbell(rotor, grid, count=modes))
        critical = crossing_speeds(diagram, rotor.shaft_gyroscopic)
        no_gyro = run(
            "critical speeds, shaft gyroscopic moment neglected",
            lambda: labelled(
                NO_GYROSCOPIC,
                lambda: crossing_speeds(campbell(no_gyro_rotor, grid, count=modes), False),
            ),
        )
        return Criticals(chosen, critical, no_gyro, diagram)
    critical = run("critical speeds", lambda: critical_speeds(rotor, count=modes))
    chosen = resolve_options(rotor, options, critical)
    no_gyro = run(
        "critical speeds, shaft gyroscopic moment neglected",
        lambda: labelled(NO_GYROSCOPIC, lambda: critical_speeds(no_gyro_rotor, count=modes)),
    )
    grid = np.linspace(*chosen.speed_range, campbell_points)
    diagram = run("Campbell diagram", lambda: campbell(rotor, grid, count=modes))
    return Criticals(chosen, critical, no_gyro, diagram)


@dataclass(frozen=True)
class Sweep:
    """The unbalance response over the sweep grid and its resonance peaks."""

    speeds: np.ndarray
    forward: ShaftResponse
    backward: ShaftResponse
    pedestals: PedestalResponse | None
    peaks: tuple[Peak, ...]


def sweep_step(rotor: Rotor, found: Criticals, at: Sequence[float], run: Run) -> Sweep:
    """The sweep grid (:func:`~rotorbeam.report.sweep.sweep_speeds`: clusters at the
    critical speeds in range), the unbalance response on it at ``at`` (m), forward and
    backward, the pedestals' response and the resonance peaks."""
    critical = found.critical
    low, high = found.options.speed_range
    damped = critical.forward_log_dec is not None
    centres = {d: critical.direction(d) for d in ("forward", "backward")}
    widths = {d: half_power_widths(critical, d) for d in centres}
    inside = {d: (centres[d] >= low) & (centres[d] <= high) for d in centres}
    speeds = sweep_speeds(
        found.options.speed_range,
        found.options.speed_points,
        np.concatenate([centres[d][inside[d]] for d in centres]),
        np.concatenate([widths[d][inside[d]] for d in centres]),
        damped=damped,
    )

    def sweeps() -> tuple[ShaftResponse, ShaftResponse]:
        if not rotor.isotropic:
            # One response: its orbits carry both whirl components, and the
            # unbalance excites the backward modes too (docs/theory.md section 8).
            response = unbalance_response(rotor, speeds, at=at)
            return response, response
        forward, backward = (
            unbalance_response(rotor, speeds, at=at, direction=d) for d in DIRECTIONS
        )
        return forward, backward

    forward, backward = run("unbalance response", sweeps)
    pedestals = None
    if any(b.pedestal is not None for b in rotor.bearings):
        pedestals = pedestal_response(rotor, speeds)  # (with the response's step)
    peaks: list[Peak] = []
    for direction, response in (("forward", forward), ("backward", backward)):
        keep = inside[direction]
        peaks += sweep_peaks(
            rotor, response, centres[direction][keep], widths[direction][keep], damped
        )
    return Sweep(speeds, forward, backward, pedestals, tuple(peaks))


def near_critical(
    rotor: Rotor, options: Options, critical: CriticalSpeeds
) -> tuple[NearCritical, ...]:
    """The response and stresses along the shaft at each forward critical speed in the
    speed range (undamped: at :data:`~rotorbeam.report.sweep.UNDAMPED_NEAR` times it)."""
    low, high = options.speed_range
    damped = critical.forward_log_dec is not None
    items = []
    for k, speed in enumerate(critical.forward, start=1):
        if not (np.isfinite(speed) and low <= speed <= high):
            continue  # beyond the speed range: in the tables only
        at_speed = float(speed if damped else UNDAMPED_NEAR * speed)
        response = shaft_response(rotor, at_speed)
        # Its stresses from that response: rotorbeam.shaft_stresses(rotor, at_speed) to
        # the bit, without solving the same response a second time.
        stress = stresses_along(rotor, response)
        items.append(NearCritical(k, float(speed), at_speed, response, stress))
    return tuple(items)


def operating_response(rotor: Rotor, options: Options, at: Sequence[float]) -> ShaftResponse | None:
    """The unbalance response at ``at`` (m) at the ends of the operating range (the
    orbits there); None without one."""
    if options.operating_range is None:
        return None
    ends = sorted({s for s in options.operating_range if s > 0})
    return unbalance_response(rotor, ends, at=at) if ends else None


def operating_stress(rotor: Rotor, options: Options) -> OperatingStress | None:
    """The response and stresses along the shaft at the top of the operating range
    (None without one, or without an unbalance: the stresses would be zero)."""
    if options.operating_range is None or not any(d.unbalance != 0 for d in rotor.disks):
        return None
    top = float(max(options.operating_range))
    if not top > 0:
        return None
    response = shaft_response(rotor, top)
    return OperatingStress(top, response, stresses_along(rotor, response))


def assessment_of(
    rotor: Rotor, options: Options, critical: CriticalSpeeds, run: Run
) -> Assessment | None:
    """The API 684 / 617 checks of a damped rotor with a ``[machine]`` table (not on
    magnetic bearings: API 684's undamped map has no controller in it), else None."""
    if rotor.machine is None or not rotor.damped or is_magnetic(rotor):
        return None
    return run(
        "API 684 / 617 assessment",
        lambda: api684_checks(
            rotor,
            count=options.modes,
            stability_points=ASSESSMENT_STABILITY_POINTS,
            # The report's own critical speeds (damped: the rotor is), once.
            critical=critical if critical.method == "damped" else None,
        ),
    )


def positions_of(rotor: Rotor) -> tuple[Position, ...]:
    """Where the report shows the response: the disks, then the bearings."""
    disks = [Position("disk", i, d.x) for i, d in enumerate(rotor.disks)]
    bearings = [Position("bearing", i, b.x) for i, b in enumerate(rotor.bearings)]
    return tuple(disks + bearings)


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


def frf_frequencies(request: FrfRequest, options: Options) -> np.ndarray:
    """The excitation frequencies of an ``[[frf]]`` entry, rad/s: its list, its range,
    else 0 to the report's top speed, ``frequency_points`` of them."""
    if request.frequencies is not None:
        return np.array(request.frequencies)
    low, high = request.frequency_range or (0.0, options.speed_range[1])
    return np.linspace(low, high, request.frequency_points)


def _frf(rotor: Rotor, request: FrfRequest, options: Options) -> FrequencyResponse:
    return frf(
        rotor,
        speed=request.speed,
        inputs=(request.input, request.input_direction, request.input_kind),
        outputs=[(x, request.output_kind) for x in request.outputs],
        frequencies=frf_frequencies(request, options),
        quantity=cast(Quantity, request.quantity),  # one of them: FrfRequest checks it
    )


def frequency_responses(rotor: Rotor, options: Options) -> tuple[FrequencyResponse, ...]:
    """The frequency responses the ``[[frf]]`` entries ask for, in their order."""
    return tuple(_frf(rotor, request, options) for request in options.frf)


def static_speed(options: Options) -> float:
    """The spin speed at which the report reads tabulated bearings for the static line
    (:func:`rotorbeam.analysis.static_line.reading_speed`: the middle of the operating
    range, else 0 rad/s)."""
    return reading_speed(options.operating_range)


def static_of(rotor: Rotor, options: Options) -> StaticLine | None:
    """The static line under standard gravity, or None if the supports cannot hold it."""
    try:
        return static_line(rotor, speed=static_speed(options))
    except RotorbeamError:
        return None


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


def sensitivities(rotor: Rotor, options: Options) -> tuple[Sensitivity, ...]:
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


def torsion_of(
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
