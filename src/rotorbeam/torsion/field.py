"""The exact solution of one uniform segment: the wave equation of torsion or axial motion.

A uniform segment of rigidity ``s`` (``G J`` in torsion, N m^2; ``E A`` axially, N)
and inertia per length ``mu`` (``rho J``, kg m; ``rho A``, kg/m) obeys
``s u'' = mu u_tt``. At the frequency ``omega`` (``u(x, t) = u(x) exp(j omega t)``)
the wavenumber is ``k = omega sqrt(mu / s)`` and across the length ``L``

    u(L) = c u(0) + h T(0),        T(L) = -g u(0) + c T(0),

with the internal torque (force) ``T = s u'`` and

    c = cos kL,    g = s k sin kL,    h = sin(kL) / (s k)   (= L / s at k = 0).

The matrix ``[[c, h], [-g, c]]`` has determinant ``c^2 + g h = 1``, and is bounded for
every ``omega``: the segment has no pole. Its dynamic stiffness (end torques against end
angles) ``D = s k / sin kL [[cos kL, -1], [-1, cos kL]]`` has poles where ``sin kL = 0``:
the frequencies ``omega_m = m pi sqrt(s / mu) / L`` of the segment clamped at both ends,
counted by :func:`clamped_count` for the Wittrick-Williams count (docs/torsion.md).

Every function takes arrays of frequencies and of segments and broadcasts: the
frequency axis first, the segments last; ``omega`` may be complex (a loss factor).
"""

from __future__ import annotations

import numpy as np

__all__ = ["wavenumber", "coefficients", "clamped_count", "dynamic_stiffness"]


def wavenumber(omega: np.ndarray, rigidity: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """``k = omega sqrt(mu / s)``, 1/m, shape (F, M) for ``omega`` (F,) and segments (M,)."""
    omega = np.asarray(omega)[..., None]
    return omega * np.sqrt(np.asarray(inertia) / np.asarray(rigidity))


def coefficients(
    omega: np.ndarray, rigidity: np.ndarray, inertia: np.ndarray, length: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The transfer coefficients ``c``, ``g`` (N m / rad), ``h`` (rad / N m) of segments.

    Parameters
    ----------
    omega : ndarray, shape (F,)
        Frequencies, rad/s (complex for a complex rigidity).
    rigidity : ndarray, shape (M,)
        ``G J`` (N m^2) or ``E A`` (N); complex for a loss factor.
    inertia : ndarray, shape (M,)
        ``rho J`` (kg m) or ``rho A`` (kg/m).
    length : ndarray, shape (M,)
        Segment lengths, m.

    Returns
    -------
    c, g, h : ndarray, shape (F, M)
        ``cos kL``, ``s k sin kL`` and ``sin(kL) / (s k)`` (``L / s`` at ``k = 0``).
    """
    rigidity = np.asarray(rigidity)
    length = np.asarray(length, dtype=float)
    k = wavenumber(omega, rigidity, inertia)
    kl = k * length
    c = np.cos(kl)
    s = np.sin(kl)
    g = rigidity * k * s
    small = np.abs(kl) < 1e-4
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(small, 1.0 - kl * kl / 6.0, s / np.where(small, 1.0, kl))
    h = ratio * length / rigidity
    return c, g, h


def clamped_count(
    omega: np.ndarray, rigidity: np.ndarray, inertia: np.ndarray, length: np.ndarray
) -> np.ndarray:
    """How many clamped-clamped frequencies of each segment lie strictly below ``omega``.

    The number of integers ``m >= 1`` with ``m pi < kL`` (real ``omega >= 0``): the
    ``J_0`` of the Wittrick-Williams count. Shape (F, M).
    """
    kl = np.real(wavenumber(omega, rigidity, inertia)) * np.asarray(length, dtype=float)
    return np.maximum(np.ceil(kl / np.pi) - 1.0, 0.0).astype(np.int64)


def dynamic_stiffness(
    omega: np.ndarray, rigidity: np.ndarray, inertia: np.ndarray, length: np.ndarray
) -> np.ndarray:
    """The exact 2x2 dynamic stiffness of segments, end torques (forces) from end angles.

    ``D = s k / sin kL [[cos kL, -1], [-1, cos kL]]``, shape (F, M, 2, 2), N m/rad
    (N/m); infinite at the clamped frequencies (:func:`clamped_count`). For checks and
    for people: the analyses use the bounded form :func:`coefficients`.
    """
    c, g, h = coefficients(omega, rigidity, inertia, length)
    with np.errstate(divide="ignore", invalid="ignore"):
        diagonal = c / h
        off = -1.0 / h
    return np.stack([np.stack([diagonal, off], -1), np.stack([off, diagonal], -1)], -2)
