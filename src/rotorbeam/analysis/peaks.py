"""Resonance peaks of the unbalance response: peak speed, half-power speeds, amplification.

The one peak reader of rotorbeam (API 684 2.8, API 617 6.8.2.10). At one axial
position the amplitude ``A(Omega)`` is the orbit's semi-major axis
(:attr:`rotorbeam.results.ShaftResponse.amplitude`). Candidate peaks come from a
sampled sweep (its interior local maxima) and from the damped critical speeds
(:func:`rotorbeam.analysis.critical.critical_speeds`), so that a peak narrower than
the sweep's spacing is not missed. Each peak is then found by maximising the exact
response (:func:`peak_maximum`), and its half-power speeds
``N1 < N2``, where ``A = A_peak / sqrt(2)``, by root-finding on the exact response
(:func:`rotorbeam.analysis.roots.refine_brackets`), bracketed by the sweep's samples and
a cluster of samples around each peak (:data:`HALF_POWER_CLUSTER`), the innermost
crossing on each side.
The amplification factor is ``AF = N_c / (N2 - N1)``; for light damping
``AF ~ pi / delta`` (``delta`` the log decrement of the mode).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from rotorbeam.analysis.critical import CriticalSpeeds, critical_speeds
from rotorbeam.analysis.peak_reading import peak_maximum
from rotorbeam.analysis.response import Direction, response_to_unbalance
from rotorbeam.analysis.roots import refine_brackets
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.model import Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing
from rotorbeam.solvers import SolverName

__all__ = ["ResonancePeaks", "resonance_peaks", "resonance_peaks_at"]

#: ``(speeds, which) -> amplitude``: the response amplitude at position ``which`` of
#: each speed, m.
Amplitude = Callable[[np.ndarray, np.ndarray], np.ndarray]

#: Two refined peaks closer than this (relative) are one peak.
SAME_PEAK = 1e-6
#: Relative offsets of the samples around each peak that bracket its half-power speeds
#: (``N1, N2 ~ N_c (1 -+ zeta)``: these cover ``zeta`` from 1e-5 to 0.3, 3 a decade).
HALF_POWER_CLUSTER = np.concatenate([-np.geomspace(0.3, 1e-5, 14), np.geomspace(1e-5, 0.3, 14)])
#: Samples of the default sweep.
DEFAULT_POINTS = 2001
#: The default sweep runs from 0 to this multiple of the highest critical speed found.
DEFAULT_REACH = 1.25


@dataclass(frozen=True, repr=False)
class ResonancePeaks(Tabular):
    """Resonance peaks of the unbalance response at one position, ascending in speed.

    Attributes
    ----------
    x : float
        Axial position of the response, m.
    speed : ndarray, shape (n,)
        Peak speeds ``N_c``, rad/s.
    amplitude : ndarray, shape (n,)
        Peak amplitudes (semi-major axis of the orbit, 0-peak), m.
    half_power : ndarray, shape (n, 2)
        Half-power speeds ``N1 < N2``, rad/s, where the amplitude is
        ``peak / sqrt(2)``; ``NaN`` where the response does not fall that low
        before the sweep ends or a neighbouring peak rises.
    amplification_factor : ndarray, shape (n,)
        ``AF = N_c / (N2 - N1)``, dimensionless; ``NaN`` where a half-power speed
        is missing.
    critical_speed : ndarray, shape (n,)
        The damped critical speed each peak belongs to, rad/s (``NaN`` for a peak
        found only on the sweep).
    log_dec : ndarray, shape (n,)
        The log decrement of that damped critical speed (``NaN`` likewise).
    speed_range : (float, float)
        The swept speed range, rad/s.
    direction : str
        ``"forward"`` (the physical response) or ``"backward"``.
    warnings : tuple of str
        Anything that needs attention, in plain words.
    """

    x: float
    speed: np.ndarray
    amplitude: np.ndarray
    half_power: np.ndarray
    amplification_factor: np.ndarray
    critical_speed: np.ndarray
    log_dec: np.ndarray
    speed_range: tuple[float, float]
    direction: str = "forward"
    warnings: tuple[str, ...] = ()

    def __len__(self) -> int:
        return int(self.speed.size)

    def _data(self) -> DataSpec:
        along = ("peak",)
        half = np.asarray(self.half_power, dtype=float).reshape(-1, 2)
        return DataSpec(
            title=f"resonance peaks at x = {self.x:.6g} m ({self.direction} whirl)",
            dims=along,
            coords={"peak": Variable(along, np.arange(1, len(self) + 1), "1", "peak number")},
            data={
                "speed": Variable(along, self.speed, "rad/s", "peak speed N_c"),
                "amplitude": Variable(along, self.amplitude, "m", "peak amplitude, 0-pk"),
                "half_power_low": Variable(along, half[:, 0], "rad/s", "half-power speed N1"),
                "half_power_high": Variable(along, half[:, 1], "rad/s", "half-power speed N2"),
                "amplification_factor": Variable(
                    along, self.amplification_factor, "1", "AF = N_c / (N2 - N1)"
                ),
                "critical_speed": Variable(
                    along, self.critical_speed, "rad/s", "damped critical speed"
                ),
                "log_dec": Variable(along, self.log_dec, "1", "its log decrement"),
            },
            attrs={
                "x": self.x,
                "speed_range": np.asarray(self.speed_range, dtype=float),
                "direction": self.direction,
            },
            attr_units={"x": "m", "speed_range": "rad/s"},
            headline=(
                f"peaks at {listing(self.speed, 'rad/s')}; "
                f"AF {listing(self.amplification_factor, '')}"
            ),
        )


def _sweep(
    speeds: object,
    rotor: Rotor,
    count: int,
    critical: CriticalSpeeds | None = None,
    speed_range: tuple[float, float] | None = None,
) -> tuple[np.ndarray, CriticalSpeeds]:
    if critical is None:
        critical = critical_speeds(rotor, count=count, method="damped")
    if speeds is None and speed_range is not None:
        low, high = speed_range  # the range asked for, never beyond it
        return np.linspace(low, high, DEFAULT_POINTS), critical
    if speeds is None and rotor.machine is not None:
        machine = rotor.machine
        top = machine.trip if machine.trip is not None else machine.mcs
        return np.linspace(0.0, DEFAULT_REACH * top, DEFAULT_POINTS), critical
    if speeds is None:
        found = np.concatenate([critical.forward, critical.backward])
        found = found[np.isfinite(found)]
        if found.size == 0:
            raise RotorbeamError("speeds: no critical speed found to set a default sweep; give one")
        top = DEFAULT_REACH * float(found.max() if not rotor.isotropic else critical.forward.max())
        return np.linspace(0.0, top, DEFAULT_POINTS), critical
    array = np.atleast_1d(np.asarray(speeds, dtype=float))
    if array.ndim != 1 or array.size < 3:
        raise RotorbeamError(
            f"speeds: give at least 3 spin speeds in rad/s for the sweep; got {array.size}"
        )
    if not np.all(np.isfinite(array)) or np.any(array < 0):
        raise RotorbeamError("speeds: spin speeds must be finite and >= 0 rad/s")
    return np.unique(array), critical


def _windows(
    critical: CriticalSpeeds, isotropic: bool, direction: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Windows around the damped critical speeds that can show in the response."""
    names = ("forward",) if isotropic else ("forward", "backward")
    if direction == "backward":
        names = ("backward",)
    speed = np.concatenate([critical.direction(n) for n in names])
    decs = [critical.log_dec(n) for n in names]
    log_dec = np.concatenate(
        [
            d if d is not None else np.zeros(critical.direction(n).size)
            for d, n in zip(decs, names, strict=True)
        ]
    )
    good = np.isfinite(speed) & (speed > 0)
    speed, log_dec = speed[good], log_dec[good]
    order = np.argsort(speed)
    speed, log_dec = speed[order], log_dec[order]
    zeta = np.abs(log_dec) / (2 * np.pi)
    widths = np.maximum(4 * zeta, 1e-4) * speed
    if speed.size > 1:
        spacing = np.diff(speed)
        gaps = np.minimum(np.concatenate([[np.inf], spacing]), np.concatenate([spacing, [np.inf]]))
        widths = np.minimum(widths, 0.45 * gaps)
    return speed, log_dec, widths


def _half_power_brackets(
    grid: np.ndarray, values: np.ndarray, peak: float, threshold: float, side: int
) -> tuple[float, float] | None:
    """The sweep's bracket of the crossing of ``threshold`` on one side of a peak.

    Walks from the peak outward over the samples (those up to the neighbouring
    peaks); no bracket if none falls below ``threshold``.
    """
    if side < 0:
        index = np.flatnonzero(grid < peak)[::-1]
    else:
        index = np.flatnonzero(grid > peak)
    inner = peak
    for k in index:
        if values[k] < threshold:
            return (grid[k], inner) if side < 0 else (inner, grid[k])
        inner = grid[k]
    return None


def _amplitudes(
    rotor: Rotor, positions: np.ndarray, direction: Direction, solver: SolverName
) -> Amplitude:
    """``(speeds, which) -> amplitude``: the response amplitude at ``positions[which]``
    for each speed, m (one forced response serves every position)."""

    def amplitude(speeds: np.ndarray, which: np.ndarray) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        if speeds.size == 0:
            return np.zeros(0)
        response = response_to_unbalance(
            rotor, speeds, at=positions, direction=direction, solver=solver
        )
        return response.amplitude[np.arange(speeds.size), which]

    return amplitude


def _windows_function(
    amplitude: Amplitude, owner: np.ndarray
) -> Callable[[np.ndarray], np.ndarray]:
    """The amplitude over windows, as :func:`peak_maximum` calls it: the same number of
    points for each window, window after window; ``owner`` the position of each."""

    def function(speeds: np.ndarray) -> np.ndarray:
        per = speeds.size // max(owner.size, 1)
        return amplitude(speeds, np.repeat(owner, per))

    return function


def _candidates(
    grid: np.ndarray,
    values: np.ndarray,
    c_speed: np.ndarray,
    c_width: np.ndarray,
    low: float,
    high: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The windows a peak is sought in at one position: one around each damped critical
    speed in range, one around each of the sweep's interior local maxima.

    Returns the windows' ends and how many come from the critical speeds (first).
    """
    k = np.flatnonzero((values[1:-1] > values[:-2]) & (values[1:-1] >= values[2:])) + 1
    lower = np.concatenate([np.maximum(c_speed - c_width, 1e-3 * c_speed), grid[k - 1]])
    upper = np.concatenate([c_speed + c_width, grid[k + 1]])
    return np.maximum(lower, low), np.minimum(upper, high)


def _distinct_peaks(
    found: np.ndarray, interior: np.ndarray, seeded: np.ndarray, low: float, high: float
) -> tuple[np.ndarray, np.ndarray]:
    """The refined maxima inside the sweep, ascending, each once (of one peak found
    twice, the one seeded from a critical speed). Returns the peaks and the window
    each came from."""
    good = interior & (found > low) & (found < high)
    found, seeded_from = found[good], np.flatnonzero(good)
    order = np.argsort(found)
    found, seeded_from = found[order], seeded_from[order]
    distinct: list[int] = []
    for i, value in enumerate(found):
        if distinct and abs(value - found[distinct[-1]]) <= SAME_PEAK * value:
            # One peak twice: keep the one seeded from a critical speed, if any.
            if seeded[seeded_from[i]] and not seeded[seeded_from[distinct[-1]]]:
                distinct[-1] = i
            continue
        distinct.append(i)
    return found[distinct], seeded_from[distinct]


def _critical_of_peaks(
    peak: np.ndarray,
    source: np.ndarray,
    seeded: np.ndarray,
    c_speed: np.ndarray,
    c_dec: np.ndarray,
    c_width: np.ndarray,
    at: float,
    notes: list[str],
) -> tuple[np.ndarray, np.ndarray]:
    """The damped critical speed and log decrement each peak belongs to (NaN for none),
    and a note on the critical speeds no peak belongs to."""
    crit = np.full(peak.size, np.nan)
    dec = np.full(peak.size, np.nan)
    from_critical = seeded[source]
    crit[from_critical] = c_speed[source[from_critical]]
    dec[from_critical] = c_dec[source[from_critical]]
    # A sweep maximum at a critical speed's peak: name that critical speed too.
    for i in np.flatnonzero(~np.isfinite(crit)):
        near = np.flatnonzero(np.abs(c_speed - peak[i]) <= c_width)
        if near.size:
            j = near[np.argmin(np.abs(c_speed[near] - peak[i]))]
            crit[i], dec[i] = c_speed[j], c_dec[j]
    missed = [s for s in c_speed if np.all(np.abs(peak - s) > np.interp(s, c_speed, c_width))]
    if missed:
        notes.append(
            f"resonance peaks at x = {at:g} m: no peak of the response near the damped "
            f"critical speed(s) {', '.join(f'{s:.6g}' for s in missed)} rad/s (the mode "
            "has a node there, is too damped, or lies at the edge of the sweep)"
        )
    return crit, dec


def _clusters(peaks: list[np.ndarray], low: float, high: float) -> list[np.ndarray]:
    """Samples around each peak (:data:`HALF_POWER_CLUSTER`) inside the sweep, per
    position: the half-power brackets then come from samples near the crossings, not
    from the sweep's spacing (which can be many half-power widths)."""
    out = []
    for peak in peaks:
        cluster = (peak[:, None] * (1.0 + HALF_POWER_CLUSTER[None, :])).ravel()
        out.append(cluster[(cluster > low) & (cluster < high)])
    return out


def _brackets(
    samples: np.ndarray, sample_values: np.ndarray, peak: np.ndarray, threshold: np.ndarray
) -> tuple[list[float], list[float], list[int], list[int]]:
    """The half-power brackets of one position's peaks: ``(a, b, peak index, column)``
    lists, column 0 below the peak and 1 above, from the samples between the
    neighbouring peaks."""
    a, b, which, column = [], [], [], []
    for i in range(peak.size):
        # Stop at a neighbouring peak: only the samples between the neighbours count.
        left = peak[i - 1] if i > 0 else -np.inf
        right = peak[i + 1] if i + 1 < peak.size else np.inf
        inside = (samples >= left) & (samples <= right)
        for c, side in ((0, -1), (1, 1)):
            bracket = _half_power_brackets(
                samples[inside], sample_values[inside], peak[i], threshold[i], side
            )
            if bracket is not None:
                a.append(bracket[0])
                b.append(bracket[1])
                which.append(i)
                column.append(c)
    return a, b, which, column


def _half_powers(
    amplitude: Amplitude,
    grid: np.ndarray,
    values: np.ndarray,
    peaks: list[np.ndarray],
    clusters: list[np.ndarray],
    cluster_values: list[np.ndarray],
    heights: list[np.ndarray],
) -> list[np.ndarray]:
    """Half-power speeds ``N1 < N2`` of each position's peaks (NaN where the response
    does not fall to ``peak / sqrt(2)``): brackets from the sweep, the peaks and the
    clusters, roots on the exact response, every position's in one search."""
    halves = [np.full((peak.size, 2), np.nan) for peak in peaks]
    a, b, owner, row, column, level = [], [], [], [], [], []
    for p, peak in enumerate(peaks):
        samples = np.concatenate([grid, peak, clusters[p]])
        sample_values = np.concatenate([values[:, p], heights[p], cluster_values[p]])
        order = np.argsort(samples)
        threshold = heights[p] / np.sqrt(2.0)
        found = _brackets(samples[order], sample_values[order], peak, threshold)
        a += found[0]
        b += found[1]
        owner += [p] * len(found[0])
        row += found[2]
        column += found[3]
        level += [threshold[i] for i in found[2]]
    if a:
        owner_, level_ = np.array(owner), np.array(level)

        def excess(x: np.ndarray, index: np.ndarray) -> np.ndarray:
            return amplitude(x, owner_[index]) - level_[index]

        roots = refine_brackets(excess, np.array(a), np.array(b))
        for k, root in enumerate(roots):
            halves[owner[k]][row[k], column[k]] = root
    return halves


def _checked(rotor: Rotor, count: object, direction: object) -> None:
    if not rotor.damped:
        raise RotorbeamError(
            "resonance peaks: the rotor has no damping, so its response peaks are infinite "
            "(use critical_speeds(..., method='undamped') instead)"
        )
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 1:
        raise RotorbeamError(f"count = {count!r}: must be an integer >= 1")
    if direction not in ("forward", "backward"):
        raise RotorbeamError(f"direction = {direction!r}: must be 'forward' or 'backward'")


def _peaks_at(
    rotor: Rotor,
    positions: np.ndarray,
    speeds: object,
    count: int,
    direction: Direction,
    solver: SolverName,
    critical: CriticalSpeeds | None,
    speed_range: tuple[float, float] | None,
) -> tuple[tuple[ResonancePeaks, ...], list[list[str]]]:
    """:func:`resonance_peaks_at` without its warnings: the peaks at each position and
    the notes each position adds to the critical speeds' own."""
    grid, critical = _sweep(speeds, rotor, count, critical, speed_range)
    amplitude = _amplitudes(rotor, positions, direction, solver)
    every = np.arange(positions.size)
    values = response_to_unbalance(
        rotor, grid, at=positions, direction=direction, solver=solver
    ).amplitude  # (speed, position): the sweep at every position at once
    low, high = float(grid[0]), float(grid[-1])
    c_speed, c_dec, c_width = _windows(critical, rotor.isotropic, direction)
    keep = (c_speed + c_width > low) & (c_speed - c_width < high)
    c_speed, c_dec, c_width = c_speed[keep], c_dec[keep], c_width[keep]
    # Candidates at every position, refined in one search.
    windows = [_candidates(grid, values[:, p], c_speed, c_width, low, high) for p in every]
    owner = np.concatenate([np.full(w[0].size, p) for p, w in zip(every, windows, strict=True)])
    found, interior = peak_maximum(
        _windows_function(amplitude, owner),
        np.concatenate([w[0] for w in windows]),
        np.concatenate([w[1] for w in windows]),
    )
    notes: list[list[str]] = [[] for _ in every]
    peaks, crits, decs = [], [], []
    for p in every:
        mine = owner == p
        seeded = np.arange(int(mine.sum())) < c_speed.size
        peak, source = _distinct_peaks(found[mine], interior[mine], seeded, low, high)
        crit, dec = _critical_of_peaks(
            peak, source, seeded, c_speed, c_dec, c_width, float(positions[p]), notes[p]
        )
        peaks.append(peak)
        crits.append(crit)
        decs.append(dec)
    # The peaks' amplitudes and the clusters of samples around them, in one call.
    clusters = _clusters(peaks, low, high)
    points = [np.concatenate([peak, c]) for peak, c in zip(peaks, clusters, strict=True)]
    both = amplitude(
        np.concatenate(points), np.concatenate([np.full(x.size, p) for p, x in enumerate(points)])
    )
    split = np.split(both, np.cumsum([x.size for x in points])[:-1])
    heights = [v[: peak.size] for v, peak in zip(split, peaks, strict=True)]
    cluster_values = [v[peak.size :] for v, peak in zip(split, peaks, strict=True)]
    halves = _half_powers(amplitude, grid, values, peaks, clusters, cluster_values, heights)
    results = []
    for p in every:
        peak, half = peaks[p], halves[p]
        with np.errstate(invalid="ignore"):
            factor = peak / (half[:, 1] - half[:, 0])
        lacking = ~np.isfinite(factor)
        if lacking.any():
            notes[p].append(
                f"resonance peaks at x = {positions[p]:g} m: the response does not fall to "
                f"peak/sqrt(2) on both sides of the peak(s) at "
                f"{', '.join(f'{s:.6g}' for s in peak[lacking])} rad/s within the sweep or "
                "before a neighbouring peak: no amplification factor (NaN)"
            )
        results.append(
            ResonancePeaks(
                x=float(positions[p]),
                speed=peak,
                amplitude=heights[p],
                half_power=half,
                amplification_factor=factor,
                critical_speed=crits[p],
                log_dec=decs[p],
                speed_range=(low, high),
                direction=direction,
                warnings=tuple(critical.warnings) + tuple(notes[p]),
            )
        )
    return tuple(results), notes


def resonance_peaks_at(
    rotor: Rotor,
    *,
    at: Sequence[float] | np.ndarray,
    speeds: object = None,
    count: int = 4,
    direction: str = "forward",
    solver: SolverName = "assembled",
    critical=None,
    speed_range: tuple[float, float] | None = None,
) -> tuple[ResonancePeaks, ...]:
    """:func:`resonance_peaks` at several positions from one sweep: the same peaks as
    one call per position, at about the cost of one (the forced response at several
    positions costs about what it costs at one).

    Parameters
    ----------
    at : sequence of float
        Axial positions of the response, m (at least one).
    rotor, speeds, count, direction, solver, critical, speed_range
        As :func:`resonance_peaks`.

    Returns
    -------
    tuple of ResonancePeaks
        One per position of ``at``, in its order.

    Raises
    ------
    RotorbeamError
        For an undamped rotor, or a bad option.
    """
    _checked(rotor, count, direction)
    positions = np.atleast_1d(np.asarray(at, dtype=float))
    if positions.ndim != 1 or positions.size == 0:
        raise RotorbeamError(f"at = {at!r}: give one or more axial positions in m")
    way = cast(Direction, direction)  # (checked)
    results, notes = _peaks_at(rotor, positions, speeds, count, way, solver, critical, speed_range)
    for note in dict.fromkeys(n for mine in notes for n in mine):
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return results


def resonance_peaks(
    rotor: Rotor,
    *,
    at: float,
    speeds: object = None,
    count: int = 4,
    direction: str = "forward",
    solver: SolverName = "assembled",
    critical=None,
    speed_range: tuple[float, float] | None = None,
) -> ResonancePeaks:
    """Every resonance peak of the unbalance response at one position in a speed range.

    Parameters
    ----------
    rotor : Rotor
        A damped rotor (an undamped one has infinite peaks); its disks'
        eccentricities are the unbalance.
    at : float
        Axial position of the response, m (:func:`resonance_peaks_at` reads several
        from one sweep).
    speeds : array_like, optional
        The sampled sweep, rad/s (at least 3 speeds; its range is the range
        searched). By default 2001 speeds over ``speed_range``, else from 0 to 1.25
        times the trip speed of the rotor's ``[machine]`` (the MCS without a trip),
        else from 0 to 1.25 times the highest of the ``count`` damped critical speeds.
    count : int
        How many damped critical speeds of each direction seed the search.
    direction : {"forward", "backward"}
        The physical forward response (default) or the paper's backward one.
    solver : {"assembled", "chain"}
    critical : CriticalSpeeds, optional
        The rotor's damped critical speeds, if already at hand (they do not depend
        on the unbalance: the API checks reuse them for every mode's own run).
    speed_range : (float, float), optional
        The default sweep's range, rad/s, when ``speeds`` is not given (``rotorbeam
        peaks`` passes the model file's ``[analysis] speed_range``).

    Returns
    -------
    ResonancePeaks

    Raises
    ------
    RotorbeamError
        For an undamped rotor, or a bad option.
    """
    _checked(rotor, count, direction)
    positions = np.array([float(at)])
    way = cast(Direction, direction)  # (checked)
    (result,), (notes,) = _peaks_at(
        rotor, positions, speeds, count, way, solver, critical, speed_range
    )
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return result
