"""Support coefficients at a spin speed, and their complex direct and conjugate parts.

A support's 2x2 stiffness, damping and added-mass matrices (``y``, ``z`` axes,
see :class:`~rotorbeam.model.Bearing`) act in complex coordinates
``w = w_y + j w_z`` as a direct part on ``w`` and a conjugate part on
``conj(w)`` (docs/theory.md section 8)::

    K_d = (k_yy + k_zz) / 2 + j (k_zy - k_yz) / 2
    K_c = (k_yy - k_zz) / 2 + j (k_yz + k_zy) / 2

and the same for ``C`` and ``M``. ``K_c = C_c = M_c = 0`` at every support is the
isotropic case, solved with four unknowns per field; otherwise the solvers carry
the doubled state (eight unknowns per field).

Tabulated supports are interpolated in spin speed by monotone piecewise-cubic
Hermite interpolation (PCHIP, :class:`scipy.interpolate.PchipInterpolator`): it
passes through every row of the table exactly, never overshoots between two rows
(a stiffness that rises monotonically in the table rises monotonically between its
rows) and is smooth enough for Newton's method on the whirl roots. Outside the
table the end rows are held, with one warning naming the bearing and the range.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import RotorbeamWarning
from rotorbeam.model import Bearing

__all__ = [
    "TABLE_RANGE_WARNING",
    "SupportTerms",
    "TableInterpolant",
    "bearing_matrices",
    "split",
    "support_terms",
    "table_interpolant",
]

#: The start of the warning given where spin speeds leave a bearing's table (a
#: regular expression for :func:`warnings.filterwarnings`).
TABLE_RANGE_WARNING = ".*spin speeds outside its coefficient table"


@dataclass(frozen=True)
class TableInterpolant:
    """A tabulated bearing's table and its PCHIP interpolant, built once
    (:func:`table_interpolant`) for whatever evaluates the bearing many times.

    Attributes
    ----------
    speeds : ndarray, shape (P,)
        The table's spin speeds, rad/s.
    table : ndarray, shape (P, 3, 2, 2)
        Its rows (:meth:`rotorbeam.model.Bearing.table`).
    pchip : scipy.interpolate.PchipInterpolator
        Over the speeds, values (P, 12).
    """

    speeds: np.ndarray
    table: np.ndarray
    pchip: object


def table_interpolant(bearing: Bearing) -> TableInterpolant:
    """The table of a tabulated bearing and the PCHIP interpolant of its 12
    coefficients over its speeds, passed to :func:`bearing_matrices`."""
    speeds, table = bearing.table()
    # (imported here: scipy.interpolate costs 0.6 s to import, and only tables need it)
    from scipy.interpolate import PchipInterpolator

    pchip = PchipInterpolator(speeds, table.reshape(len(speeds), -1), axis=0)
    return TableInterpolant(speeds=speeds, table=table, pchip=pchip)


def bearing_matrices(
    bearing: Bearing, spin: np.ndarray, *, label: str = "", interpolant=None
) -> np.ndarray:
    """The coefficient matrices of one bearing at each spin speed.

    Parameters
    ----------
    bearing : Bearing
    spin : ndarray, shape (N,)
        Spin speeds, rad/s.
    label : str
        How the warnings name the bearing (``B2``).
    interpolant : TableInterpolant, optional
        The bearing's :func:`table_interpolant`, if the caller built it (else built here).

    Returns
    -------
    ndarray, shape (N, 3, 2, 2)
        Stiffness (N/m), damping (N s/m) and added mass (kg) matrices; for a rigid
        support the stiffness is 0 (the solvers impose ``W = 0`` instead).
    """
    if interpolant is None:
        speeds, table = bearing.table()
    else:
        speeds, table = interpolant.speeds, interpolant.table
    spin = np.abs(np.asarray(spin, dtype=float))
    if speeds.size == 1:
        return np.broadcast_to(table, (spin.size, 3, 2, 2))
    low, high = speeds[0], speeds[-1]
    outside = (spin < low) | (spin > high)
    if np.any(outside):
        name = bearing.name or label or "a bearing"
        # One message per bearing and table (Python shows it once): the speeds that
        # left the table vary from call to call, so they are not in it.
        warnings.warn(
            f"{name}: spin speeds outside its coefficient table ({low:.6g} to {high:.6g} "
            "rad/s) were used; the end rows are held there",
            RotorbeamWarning,
            stacklevel=4,
        )
    held = np.clip(spin, low, high)
    if interpolant is None:
        interpolant = table_interpolant(bearing)
    out = interpolant.pchip(held)
    # PCHIP reproduces the rows to round-off; at a table speed use the row exactly.
    index = np.searchsorted(speeds, held)
    exact = (index < speeds.size) & (speeds[np.minimum(index, speeds.size - 1)] == held)
    out = out.reshape(-1, 3, 2, 2)
    out[exact] = table[index[exact]]
    return out


def split(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Direct and conjugate parts ``(X_d, X_c)`` of real 2x2 matrices (..., 2, 2)."""
    yy, yz = matrix[..., 0, 0], matrix[..., 0, 1]
    zy, zz = matrix[..., 1, 0], matrix[..., 1, 1]
    direct = 0.5 * (yy + zz) + 0.5j * (zy - yz)
    conjugate = 0.5 * (yy - zz) + 0.5j * (yz + zy)
    return direct, conjugate


@dataclass(frozen=True)
class SupportTerms:
    """Summed support coefficients at every station, direct and conjugate parts.

    Every array has shape (P, n + 1), ``P`` the number of spin speeds, or 1 when
    no support depends on speed (it then broadcasts over any batch).

    Attributes
    ----------
    kd, kc : ndarray of complex
        Stiffness, N/m.
    cd, cc : ndarray of complex
        Damping, N s/m.
    md, mc : ndarray of complex
        Added mass, kg.
    """

    kd: np.ndarray
    kc: np.ndarray
    cd: np.ndarray
    cc: np.ndarray
    md: np.ndarray
    mc: np.ndarray

    def direct(self, omega: np.ndarray) -> np.ndarray:
        """``K_d + j omega C_d - omega^2 M_d`` for whirl frequencies (N, 1), N/m."""
        return self.kd + 1j * omega * self.cd - omega**2 * self.md

    def conjugate(self, omega: np.ndarray) -> np.ndarray:
        """``K_c + j omega C_c - omega^2 M_c`` for whirl frequencies (N, 1), N/m."""
        return self.kc + 1j * omega * self.cc - omega**2 * self.mc


def support_terms(
    bearings: tuple[tuple[int, int, Bearing], ...],
    n_stations: int,
    spin: np.ndarray,
    *,
    interpolants: tuple | None = None,
) -> SupportTerms:
    """Sum the supports at each station, at the spin speeds ``spin`` (rad/s).

    ``bearings`` holds ``(station, index in the model, bearing)`` for every bearing;
    ``interpolants``, if given, each one's :func:`table_interpolant` (None for a
    constant bearing), built once by the caller.
    """
    spin = np.atleast_1d(np.asarray(spin, dtype=float))
    tabulated = any(b.tabulated for _, _, b in bearings)
    points = spin.size if tabulated else 1
    total = np.zeros((points, n_stations, 3, 2, 2))
    if interpolants is None:
        interpolants = (None,) * len(bearings)
    for (station, index, bearing), interpolant in zip(bearings, interpolants, strict=True):
        if bearing.rigid:
            continue
        total[:, station] += bearing_matrices(
            bearing,
            spin if tabulated else spin[:1],
            label=f"B{index + 1}",
            interpolant=interpolant,
        )
    kd, kc = split(total[:, :, 0])
    cd, cc = split(total[:, :, 1])
    md, mc = split(total[:, :, 2])
    return SupportTerms(kd=kd, kc=kc, cd=cd, cc=cc, md=md, mc=mc)
