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
    "TableRangeWarning",
    "SupportTerms",
    "bearing_matrices",
    "split",
    "support_terms",
]

#: The start of the warning given where spin speeds leave a bearing's table (a
#: regular expression for :func:`warnings.filterwarnings`).
TABLE_RANGE_WARNING = ".*spin speeds outside its coefficient table"


class TableRangeWarning(RotorbeamWarning):
    """Spin speeds left a bearing's coefficient table: which bearing, its table's
    range and the speeds used below and above it (rad/s; ``None``: none there).

    The warnings of one analysis call are merged per bearing and table
    (:attr:`merge_key`, :meth:`merged`): one message says every speed that left it."""

    def __init__(
        self,
        name: str,
        table: tuple[float, float],
        below: tuple[float, float] | None,
        above: tuple[float, float] | None,
    ) -> None:
        self.name, self.table, self.below, self.above = name, table, below, above
        where = []
        if below is not None:
            where.append(f"{_span(below)} rad/s below it")
        if above is not None:
            where.append(f"{_span(above)} rad/s above it")
        super().__init__(
            f"{name}: spin speeds outside its coefficient table ({table[0]:.6g} to "
            f"{table[1]:.6g} rad/s) were used ({' and '.join(where)}); the end rows are "
            "held there"
        )

    @property
    def merge_key(self) -> tuple[str, tuple[float, float]]:
        return self.name, self.table

    @classmethod
    def merged(cls, warnings_: list[TableRangeWarning]) -> TableRangeWarning:
        """One warning for all of ``warnings_`` (one bearing's table): the widest spans."""

        def widest(spans):
            spans = [s for s in spans if s is not None]
            return (min(s[0] for s in spans), max(s[1] for s in spans)) if spans else None

        first = warnings_[0]
        return cls(
            first.name,
            first.table,
            widest(w.below for w in warnings_),
            widest(w.above for w in warnings_),
        )


def _span(span: tuple[float, float]) -> str:
    low, high = span
    return f"{low:.6g}" if low == high else f"{low:.6g} to {high:.6g}"


def bearing_matrices(bearing: Bearing, spin: np.ndarray, *, label: str = "") -> np.ndarray:
    """The coefficient matrices of one bearing at each spin speed.

    Parameters
    ----------
    bearing : Bearing
    spin : ndarray, shape (N,)
        Spin speeds, rad/s.
    label : str
        How the warnings name the bearing (``B2``).

    Returns
    -------
    ndarray, shape (N, 3, 2, 2)
        Stiffness (N/m), damping (N s/m) and added mass (kg) matrices; for a rigid
        support the stiffness is 0 (the solvers impose ``W = 0`` instead).
    """
    speeds, table = bearing.table()
    spin = np.abs(np.asarray(spin, dtype=float))
    if speeds.size == 1:
        return np.broadcast_to(table, (spin.size, 3, 2, 2))
    low, high = speeds[0], speeds[-1]
    outside = (spin < low) | (spin > high)
    if np.any(outside):
        name = bearing.name or label or "a bearing"
        below, above = spin[spin < low], spin[spin > high]
        # The analysis' call merges these into one per bearing (TableRangeWarning).
        warnings.warn(
            TableRangeWarning(
                name,
                (float(low), float(high)),
                (float(below.min()), float(below.max())) if below.size else None,
                (float(above.min()), float(above.max())) if above.size else None,
            ),
            stacklevel=4,
        )
    held = np.clip(spin, low, high)
    # (imported here: scipy.interpolate costs 0.6 s to import, and only tables need it)
    from scipy.interpolate import PchipInterpolator

    out = PchipInterpolator(speeds, table.reshape(len(speeds), -1), axis=0)(held)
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
    bearings: tuple[tuple[int, int, Bearing], ...], n_stations: int, spin: np.ndarray
) -> SupportTerms:
    """Sum the supports at each station, at the spin speeds ``spin`` (rad/s).

    ``bearings`` holds ``(station, index in the model, bearing)`` for every bearing.
    """
    spin = np.atleast_1d(np.asarray(spin, dtype=float))
    tabulated = any(b.tabulated for _, _, b in bearings)
    points = spin.size if tabulated else 1
    total = np.zeros((points, n_stations, 3, 2, 2))
    for station, index, bearing in bearings:
        if bearing.rigid:
            continue
        total[:, station] += bearing_matrices(
            bearing, spin if tabulated else spin[:1], label=f"B{index + 1}"
        )
    kd, kc = split(total[:, :, 0])
    cd, cc = split(total[:, :, 1])
    md, mc = split(total[:, :, 2])
    return SupportTerms(kd=kd, kc=kc, cd=cd, cc=cc, md=md, mc=mc)
