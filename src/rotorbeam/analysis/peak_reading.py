"""The one peak reader: the largest exact response amplitude in windows of speed.

The critical speeds' ``peak`` reading (:mod:`rotorbeam.analysis.critical`), the
resonance peaks (:mod:`rotorbeam.analysis.peaks`), the API 684 standard unbalance
runs and the report's peaks all read a peak here, the same way.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from rotorbeam.analysis.response import Direction, response_to_unbalance
from rotorbeam.analysis.roots import zoom_maximum
from rotorbeam.model import Rotor
from rotorbeam.solvers import SolverName

__all__ = ["PEAK_FLATNESS", "amplitude_function", "peak_maximum", "peak_speeds"]

#: The peak amplitude is read to this relative tolerance (see :func:`peak_maximum`).
PEAK_FLATNESS = 1e-12


def peak_maximum(
    amplitude: Callable[[np.ndarray], np.ndarray], lower: np.ndarray, upper: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The one peak reader: the largest response amplitude in each window, all at once.

    :func:`rotorbeam.analysis.roots.zoom_maximum` by Brent's method (the amplitude is
    smooth near a peak), stopped where the amplitude is flat to :data:`PEAK_FLATNESS`
    over the bracket: the amplitude at the returned speed is then the peak amplitude to
    1e-12 (relative), about twice the scatter of the computed response itself (4e-13
    relative on the paper's rotor near its first peak, from a parabola fitted over
    +-1e-9 relative in speed), so a tighter tolerance would chase rounding. The speed
    is found to what that amplitude tolerance allows: near a peak of half-power
    half-width ``zeta N_c`` the amplitude falls by ``(dN / (zeta N_c))^2 / 2``
    (relative), so ``dN / N_c ~ zeta sqrt(2e-12) = 1.4e-6 zeta`` (5e-10 at the paper's
    rotor's ``zeta = 3.7e-4``); finer than that the peak speed is not defined by the
    computed amplitude anyway.

    Parameters
    ----------
    amplitude : callable
        Amplitude at an array of speeds, window after window (as
        :func:`~rotorbeam.analysis.roots.zoom_maximum` calls it), m.
    lower, upper : ndarray
        The windows, rad/s.

    Returns
    -------
    speed : ndarray
        Peak speeds, rad/s.
    interior : ndarray of bool
        False where the window's largest sample is on its edge (no peak inside).
    """
    return zoom_maximum(amplitude, lower, upper, method="brent", flatness=PEAK_FLATNESS)


def amplitude_function(
    rotor: Rotor, at: float, direction: Direction, solver: SolverName
) -> Callable[[np.ndarray], np.ndarray]:
    """The response amplitude at ``at`` as a function of the speeds, m (the variant
    without the "no unbalance" warning: the caller's sweep gave it)."""

    def amplitude(speeds: np.ndarray) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        return response_to_unbalance(
            rotor, speeds, at=[at], direction=direction, solver=solver
        ).amplitude[:, 0]

    return amplitude


def peak_speeds(
    rotor: Rotor,
    centres: np.ndarray,
    widths: np.ndarray,
    *,
    at: float,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> tuple[np.ndarray, np.ndarray]:
    """Speeds of the largest exact response in windows ``centre +- width``, all at once.

    Parameters
    ----------
    rotor : Rotor
    centres, widths : ndarray
        Window centres and half-widths, rad/s (kept above ``1e-3 centre``).
    at : float
        Axial position of the response, m.
    direction : {"forward", "backward"}
    solver : {"assembled", "chain"}

    Returns
    -------
    speed : ndarray
        Where the amplitude is largest in each window, rad/s.
    interior : ndarray of bool
        False where the largest sample stayed on the window's edge (no peak inside).
    """
    centres = np.asarray(centres, dtype=float)
    widths = np.asarray(widths, dtype=float)
    amplitude = amplitude_function(rotor, at, direction, solver)
    # Heavy damping (zeta > 0.25) widens the window past zero speed: keep it above.
    return peak_maximum(amplitude, np.maximum(centres - widths, 1e-3 * centres), centres + widths)
