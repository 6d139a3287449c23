"""The numbers behind the curves of a figure, computed from results (no drawing).

The static figures (:mod:`rotorbeam.plotting`), the interactive report
(:mod:`rotorbeam.report.interactive`) and the data files draw or write the same
curves: a sweep's phase unwrapped along speed, a mode shape turned so that its real
part shows it, the points of an orbit over one revolution, the runs of one whirl
direction along a Campbell branch. Each is computed here once, with numpy only.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

__all__ = [
    "yz_phasors",
    "PHASE_FLOOR",
    "aligned_shape",
    "branch_runs",
    "orbit_points",
    "unwrapped_phase",
]

#: Below this fraction of the largest amplitude of a sweep a phase is round-off, not a
#: phase (a rigid support's |W| ~ 1e-22 m): :func:`unwrapped_phase` leaves it out.
PHASE_FLOOR = 1e-10


def unwrapped_phase(
    phase: np.ndarray, amplitude: np.ndarray | None = None, *, floor: float = PHASE_FLOOR
) -> np.ndarray:
    """The phase of a sweep in degrees, unwrapped along the speed axis (axis 0).

    ``np.unwrap`` adds to each phase the multiple of 2 pi that makes its step from the
    previous speed at most pi, then the result is converted to degrees: the curve has
    no jumps of 360 deg at +-180 deg (its steps are the sweep's own, which the report's
    dense clusters keep small through each resonance: docs/figures.md), it
    starts at the first speed's wrapped phase and equals the wrapped phase modulo 360.

    Parameters
    ----------
    phase : ndarray
        Wrapped phase, rad, shape (N,) or (N, P), speeds along axis 0 (e.g.
        :attr:`ShaftResponse.phase`).
    amplitude : ndarray, optional
        The amplitudes of the same points, m. Where an amplitude is below ``floor``
        times the largest finite one, or not finite, the phase is undefined (round-off)
        and NaN; the unwrapping steps over it.
    floor : float
        Relative amplitude below which a phase is undefined.

    Returns
    -------
    ndarray
        Unwrapped phase, deg, the shape of ``phase``; NaN where it is undefined.
    """
    phase = np.asarray(phase, dtype=float)
    shape = phase.shape
    values = phase.reshape(shape[0], -1) if phase.ndim else phase.reshape(1, 1)
    defined = np.isfinite(values)
    if amplitude is not None:
        size = np.abs(np.asarray(amplitude, dtype=float)).reshape(values.shape)
        finite = np.isfinite(size)
        top = float(size[finite].max(initial=0.0))
        defined &= finite & (size > floor * top)
    # Each undefined point takes the last defined phase before it (0 before the first),
    # so that unwrapping steps over it.
    rows = np.where(defined, np.arange(values.shape[0])[:, None], 0)
    np.maximum.accumulate(rows, axis=0, out=rows)
    filled = np.take_along_axis(values, rows, axis=0)
    filled[~np.take_along_axis(defined, rows, axis=0)] = 0.0
    unwrapped = np.degrees(np.unwrap(filled, axis=0))
    unwrapped[~defined] = np.nan
    return unwrapped.reshape(shape)


def aligned_shape(W: np.ndarray) -> np.ndarray:
    """A mode shape turned so that its largest point is real and positive:
    ``W exp(-j phase(W_max))``. Its real part then draws the shape (a backward mode's
    ``Re W`` may be near 0 everywhere without the turn, and look flat)."""
    W = np.asarray(W, dtype=complex)
    if W.size == 0:
        return W
    k = int(np.argmax(np.abs(W)))
    top = W[k]
    return W if top == 0 else W * (abs(top) / top)


def orbit_points(y: complex, z: complex, turns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The orbit of complex amplitudes ``(Y, Z)``: ``w_y(t) = Re(Y exp(j Omega t))``,
    ``w_z(t) = Re(Z exp(j Omega t))`` at ``Omega t = 2 pi turns``."""
    phase = np.exp(2j * np.pi * np.asarray(turns, dtype=float))
    return (y * phase).real, (z * phase).real


def branch_runs(
    whirl: np.ndarray | None, directions: Sequence[str]
) -> Iterator[tuple[int, str, slice]]:
    """Runs of equal direction along each branch: ``(branch, direction, slice)``.

    A run ends on the first speed of the next one, so the line stays unbroken.
    ``whirl`` is ``Campbell.whirl`` (or None: each branch's own direction)."""
    for b, first in enumerate(directions):
        if whirl is None:
            yield b, first, slice(None)
            continue
        names = [str(w) or first for w in whirl[:, b]]
        start = 0
        for k in range(1, len(names) + 1):
            if k == len(names) or names[k] != names[start]:
                yield b, names[start], slice(start, min(k + 1, len(names)))
                start = k


def yz_phasors(forward: np.ndarray, backward: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The phasors ``Y = A + B`` and ``Z = -j (A - B)`` of the two lateral directions
    from the forward and backward circular components ``A``, ``B`` (docs/theory.md
    section 8: ``w = y + j z``, ``u_y(t) = Re(Y exp(j Omega t))``)."""
    return forward + backward, -1j * (forward - backward)
