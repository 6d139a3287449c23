"""Timoshenko beam element matrices of the finite-element reference model.

See :mod:`rotorbeam.fem` for the element and its convergence.
"""

from __future__ import annotations

import numpy as np

__all__ = ["element_matrices"]


def _timoshenko_factors(
    length: np.ndarray, bending: np.ndarray, shear: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Element lengths as an array and ``Phi = 12 EI / (kGS L^2)`` (0 for ``kGS = inf``)."""
    length = np.asarray(length, dtype=float)
    shear = np.asarray(shear, dtype=float)
    bending = np.asarray(bending, dtype=float)
    phi = np.where(np.isinf(shear), 0.0, 12.0 * bending / (shear * length**2))
    return length, phi


def element_matrices(
    length: np.ndarray,
    bending_stiffness: np.ndarray,
    shear_stiffness: np.ndarray,
    mass_per_length: np.ndarray,
    rotary_per_length: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness, translational-mass and rotary-inertia matrices of Timoshenko elements.

    Parameters
    ----------
    length : array_like, shape (n,)
        Element length ``L``, m.
    bending_stiffness : array_like, shape (n,)
        ``E I``, N m^2.
    shear_stiffness : array_like, shape (n,)
        ``k G S``, N; ``inf`` for no shear deformation.
    mass_per_length : array_like, shape (n,)
        ``rho S``, kg/m.
    rotary_per_length : array_like, shape (n,)
        ``rho I`` of the rotary inertia, kg m (``rho I_p`` gives the polar matrix).

    Returns
    -------
    K, M_t, M_r : ndarray, shape (n, 4, 4)
        On the element DOFs ``[W1, Psi1, W2, Psi2]`` (m, rad, m, rad), in N/m,
        kg and kg (per unit DOF products).
    """
    L, phi = _timoshenko_factors(length, bending_stiffness, shear_stiffness)
    ei = np.asarray(bending_stiffness, dtype=float)
    rho_s = np.asarray(mass_per_length, dtype=float)
    rho_i = np.asarray(rotary_per_length, dtype=float)
    p, p2 = phi, phi * phi

    def matrix(rows: list[list[np.ndarray | float]]) -> np.ndarray:
        out = np.empty((L.size, 4, 4))
        for i, row in enumerate(rows):
            for j, entry in enumerate(row):
                out[:, i, j] = entry
        return out

    k_scale = ei / ((1.0 + p) * L**3)
    K = k_scale[:, None, None] * matrix(
        [
            [12.0, 6.0 * L, -12.0, 6.0 * L],
            [6.0 * L, (4.0 + p) * L**2, -6.0 * L, (2.0 - p) * L**2],
            [-12.0, -6.0 * L, 12.0, -6.0 * L],
            [6.0 * L, (2.0 - p) * L**2, -6.0 * L, (4.0 + p) * L**2],
        ]
    )
    m1 = 312.0 + 588.0 * p + 280.0 * p2
    m2 = (44.0 + 77.0 * p + 35.0 * p2) * L
    m3 = 108.0 + 252.0 * p + 140.0 * p2
    m4 = (26.0 + 63.0 * p + 35.0 * p2) * L
    m5 = (8.0 + 14.0 * p + 7.0 * p2) * L**2
    m6 = (6.0 + 14.0 * p + 7.0 * p2) * L**2
    t_scale = rho_s * L / (840.0 * (1.0 + p) ** 2)
    Mt = t_scale[:, None, None] * matrix(
        [
            [m1, m2, m3, -m4],
            [m2, m5, m4, -m6],
            [m3, m4, m1, -m2],
            [-m4, -m6, -m2, m5],
        ]
    )
    m7 = (3.0 - 15.0 * p) * L
    m8 = (4.0 + 5.0 * p + 10.0 * p2) * L**2
    m9 = (-1.0 - 5.0 * p + 5.0 * p2) * L**2
    r_scale = rho_i / (30.0 * L * (1.0 + p) ** 2)
    Mr = r_scale[:, None, None] * matrix(
        [
            [36.0, m7, -36.0, m7],
            [m7, m8, -m7, m9],
            [-36.0, -m7, 36.0, -m7],
            [m7, m9, -m7, m8],
        ]
    )
    return K, Mt, Mr
