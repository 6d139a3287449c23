"""The report's sweep grid and the resonance peaks read off it.

Lightly damped resonances are far narrower than any uniform grid resolves (a
half-power width ``2 zeta Omega`` of about 1 rad/s at 440 rad/s on the paper's
rotor), so the grid is the uniform one plus dense clusters around each critical
speed, and the resonance peaks are read off the clusters, then refined on the exact
response (:func:`rotorbeam.analysis.peak_reading.peak_maximum`).
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np

from rotorbeam.analysis import CriticalSpeeds
from rotorbeam.analysis.peak_reading import peak_maximum

# Without the public function's "no unbalance" warning: a report says so in its own words.
from rotorbeam.analysis.response import Direction
from rotorbeam.analysis.response import response_to_unbalance as unbalance_response
from rotorbeam.model import Rotor
from rotorbeam.report.records import Peak
from rotorbeam.results import ShaftResponse

__all__ = ["half_power_widths", "sweep_speeds", "peak_windows", "sweep_peaks"]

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


def half_power_widths(critical: CriticalSpeeds, direction: str) -> np.ndarray:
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


def peak_windows(centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Half-width of the window searched for each peak: two half-power widths, and
    never past half-way to a neighbouring critical speed."""
    half = 2.0 * widths
    if centres.size > 1:
        order = np.argsort(centres)
        spacing = np.diff(centres[order])
        gaps = np.minimum(np.r_[np.inf, spacing], np.r_[spacing, np.inf])
        half[order] = np.minimum(half[order], 0.45 * gaps)
    return half


def sweep_peaks(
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
    direction = cast(Direction, response.direction)  # "forward" or "backward"
    positions = response.x.size
    if not damped:
        return [
            Peak(p, direction, mode, float(c), float(c), math.inf)
            for mode, c in enumerate(centres, start=1)
            for p in range(positions)
        ]
    half = peak_windows(centres, widths)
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
