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
from dataclasses import dataclass, replace

import numpy as np

from rotorbeam.amb import MagneticBearing
from rotorbeam.bearing import Bearing
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.foundation import Foundation
from rotorbeam.limits import MAX_STIFFNESS
from rotorbeam.pedestal import impedance, series, whirl_parts
from rotorbeam.whirl_table import WhirlTable

__all__ = [
    "TABLE_RANGE_WARNING",
    "TERM_NAMES",
    "TableRangeWarning",
    "FoundationTerm",
    "MagneticTerm",
    "PedestalTerm",
    "SupportTerms",
    "TableInterpolant",
    "WhirlTableTerm",
    "bearing_matrices",
    "split",
    "static_stiffness",
    "support_terms",
    "table_interpolant",
]

#: The coefficient arrays of :class:`SupportTerms` (its other fields are the supports
#: that move and the mirror flag).
TERM_NAMES = ("kd", "kc", "cd", "cc", "md", "mc")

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
    if interpolant is None:
        interpolant = table_interpolant(bearing)
    out = interpolant.pchip(held)
    # PCHIP reproduces the rows to round-off; at a table speed use the row exactly.
    index = np.searchsorted(speeds, held)
    exact = (index < speeds.size) & (speeds[np.minimum(index, speeds.size - 1)] == held)
    out = out.reshape(-1, 3, 2, 2)
    out[exact] = table[index[exact]]
    return out


def static_stiffness(bearing: Bearing, speed: float, *, label: str = "") -> np.ndarray:
    """A support's static stiffness matrix (2, 2), N/m, at the spin speed ``speed``
    (rad/s): its ``Z(0)``, the supports that move included (docs/theory.md section 13):
    a bearing on a pedestal in series with the pedestal's springs, ``K_b (K_b +
    K_p)^-1 K_p`` (0 for a pedestal of mass alone); a magnetic bearing's
    ``-k_s + k_i k_p``, or, with integral action (which holds the shaft at its set
    point), the largest stiffness a bearing may have, 1e15 N/m; a whirl table at
    ``f = 0``; a receptance foundation in series as ``H(0)^-1`` (its lowest row)."""
    speeds = np.array([float(speed)])
    if bearing.amb is not None:
        amb = bearing.amb
        value = MAX_STATIC if amb.ki_ctrl else amb.static_stiffness
        return value * np.eye(2)
    if bearing.whirl_table is not None:
        return bearing.whirl_table.at(speeds, np.zeros(1))[0, 0]
    K = bearing_matrices(bearing, speeds, label=label)[0, 0]
    if bearing.pedestal is not None:
        K_p = bearing.pedestal.matrices()[0]
        total = K + K_p
        if np.linalg.det(total) == 0.0:
            return np.zeros((2, 2))
        return K @ np.linalg.solve(total, K_p)
    if bearing.foundation is not None:
        H = bearing.foundation.receptance(np.zeros(1), label=label or "a bearing")[0]
        return (K @ np.linalg.inv(np.eye(2) + H @ K)).real
    return K


#: The static stiffness of a magnetic bearing with integral action, N/m (the largest
#: stiffness a bearing may have).
MAX_STATIC = MAX_STIFFNESS


def split(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Direct and conjugate parts ``(X_d, X_c)`` of real 2x2 matrices (..., 2, 2)."""
    yy, yz = matrix[..., 0, 0], matrix[..., 0, 1]
    zy, zz = matrix[..., 1, 0], matrix[..., 1, 1]
    direct = 0.5 * (yy + zz) + 0.5j * (zy - yz)
    conjugate = 0.5 * (yy - zz) + 0.5j * (yz + zy)
    return direct, conjugate


@dataclass(frozen=True)
class PedestalTerm:
    """A bearing on a pedestal at one station (docs/theory.md section 13).

    Attributes
    ----------
    station : int
        The station.
    bearing : ndarray, shape (P, 3, 2, 2)
        The bearing's stiffness, damping and added mass matrices at the spin speeds
        (``P = 1`` when they do not depend on it).
    pedestal : ndarray, shape (3, 2, 2)
        The pedestal's stiffness, damping and mass matrices to ground.
    """

    station: int
    bearing: np.ndarray
    pedestal: np.ndarray

    def impedances(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``Z_b`` and ``Z_p`` at whirl frequencies ``omega`` (N,): (N, 2, 2) each, N/m."""
        s = 1j * np.asarray(omega, dtype=complex).reshape(-1)
        return impedance(self.bearing, s), impedance(self.pedestal, s)

    def effective(self, omega: np.ndarray) -> np.ndarray:
        """``Z_eff = Z_b (Z_b + Z_p)^-1 Z_p``, (N, 2, 2), N/m."""
        return series(*self.impedances(omega))

    def denominator(self, omega: np.ndarray) -> np.ndarray:
        """``Z_b + Z_p`` (N, 2, 2): its determinant clears ``Z_eff``'s poles."""
        bearing, pedestal = self.impedances(omega)
        return bearing + pedestal


@dataclass(frozen=True)
class FoundationTerm:
    """A bearing on a foundation given by measured receptances
    (:mod:`rotorbeam.foundation`): ``Z_eff = Z_b (I + H Z_b)^-1`` at real frequencies."""

    station: int
    bearing: np.ndarray
    foundation: Foundation
    label: str

    def effective(self, omega: np.ndarray) -> np.ndarray:
        """``Z_eff``, (N, 2, 2), N/m; refused at complex frequencies."""
        omega = np.asarray(omega).reshape(-1)
        h = self.foundation.receptance(omega, label=self.label)
        z_b = impedance(self.bearing, 1j * omega)
        return z_b @ np.linalg.inv(np.eye(2) + h @ z_b)

    def denominator(self, omega: np.ndarray) -> np.ndarray:
        """The identity: no ``Delta`` is asked of a receptance table (roots refused)."""
        size = np.asarray(omega).reshape(-1).size
        return np.broadcast_to(np.eye(2, dtype=complex), (size, 2, 2))


@dataclass(frozen=True)
class WhirlTableTerm:
    """A bearing whose coefficients depend on the whirl frequency
    (:mod:`rotorbeam.whirl_table`), at the spin speeds of the points."""

    station: int
    table: WhirlTable
    spin: np.ndarray

    def effective(self, omega: np.ndarray) -> np.ndarray:
        """``K(f) + s C(f) + s^2 M(f)``, ``f = |Re omega|``, ``s = j omega``: (N, 2, 2)."""
        omega = np.asarray(omega, dtype=complex).reshape(-1)
        return impedance(self.table.at(self.spin, omega.real), 1j * omega)

    def denominator(self, omega: np.ndarray) -> np.ndarray:
        """The identity: a table's impedance has no poles."""
        size = np.asarray(omega).reshape(-1).size
        return np.broadcast_to(np.eye(2, dtype=complex), (size, 2, 2))


@dataclass(frozen=True)
class MagneticTerm:
    """A magnetic bearing at one station (:mod:`rotorbeam.amb`): ``Z(s) I`` with the
    controller's denominator ``D(s) I``."""

    station: int
    amb: MagneticBearing

    def effective(self, omega: np.ndarray) -> np.ndarray:
        """``Z(j omega) I``, (N, 2, 2), N/m."""
        s = 1j * np.asarray(omega, dtype=complex).reshape(-1)
        return self.amb.impedance(s)[:, None, None] * np.eye(2)

    def denominator(self, omega: np.ndarray) -> np.ndarray:
        """``D(j omega) I``, (N, 2, 2)."""
        s = 1j * np.asarray(omega, dtype=complex).reshape(-1)
        return self.amb.denominator(s)[:, None, None] * np.eye(2)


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
    moving : tuple
        The supports whose impedance depends on the whirl frequency, kept apart from
        the sums (docs/theory.md section 13): bearings on pedestals
        (:class:`PedestalTerm`), magnetic bearings (:class:`MagneticTerm`), whirl
        tables (:class:`WhirlTableTerm`) and receptance foundations
        (:class:`FoundationTerm`); each gives its ``effective`` impedance and the
        ``denominator`` whose determinant clears its poles.
    mirrored : bool
        True for the terms as the backward half ``B`` of the doubled state sees them
        (:meth:`mirror`).
    """

    kd: np.ndarray
    kc: np.ndarray
    cd: np.ndarray
    cc: np.ndarray
    md: np.ndarray
    mc: np.ndarray
    moving: tuple[PedestalTerm | MagneticTerm | FoundationTerm | WhirlTableTerm, ...] = ()
    mirrored: bool = False

    def direct(self, omega: np.ndarray) -> np.ndarray:
        """``K_d + j omega C_d - omega^2 M_d`` for whirl frequencies (N, 1), N/m; with
        the direct part of every bearing-on-pedestal's ``Z_eff`` added at its station."""
        out = self.kd + 1j * omega * self.cd - omega**2 * self.md
        return self._with_moving(out, omega, 0)

    def conjugate(self, omega: np.ndarray) -> np.ndarray:
        """``K_c + j omega C_c - omega^2 M_c`` for whirl frequencies (N, 1), N/m (and the
        pedestals' conjugate parts)."""
        out = self.kc + 1j * omega * self.cc - omega**2 * self.mc
        return self._with_moving(out, omega, 1)

    def _with_moving(self, out: np.ndarray, omega: np.ndarray, part: int) -> np.ndarray:
        if not self.moving:
            return out
        omega = np.asarray(omega).reshape(-1, 1)
        out = np.array(np.broadcast_to(out, np.broadcast_shapes(out.shape, omega.shape)))
        out = out.astype(complex)
        for term in self.moving:
            parts = whirl_parts(term.effective(omega))
            # (d, c) for the forward half A; its mirror (the B half) takes (d_m, c_m).
            out[:, term.station] += parts[part + 2 * self.mirrored]
        return out

    def mirror(self) -> SupportTerms:
        """The supports as the backward half ``B`` of the doubled state sees them: every
        coefficient conjugated (docs/theory.md section 8)."""
        conjugated = {name: np.conj(getattr(self, name)) for name in TERM_NAMES}
        return replace(self, **conjugated, mirrored=not self.mirrored)

    def clearing(self, omega: np.ndarray, *, doubled: bool) -> tuple[np.ndarray, int]:
        """The factor that clears ``Delta`` of the pedestals' and magnetic bearings' poles,
        as ``ln`` (N,).

        ``Z_eff`` has poles where ``det(Z_b + Z_p) = 0``; ``Delta`` times
        ``det(Z_b + Z_p)`` of every pedestal is the determinant of the equations with
        the pedestals' coordinates as unknowns (docs/theory.md section 13): entire,
        its zeros the whirl roots, the pedestals' own modes among them. For the
        doubled state the factor is ``det(Z_b + Z_p)`` (N^2/m^2); for the single
        (isotropic) form the direct part of ``Z_b + Z_p`` (N/m) of the half solved.

        Returns
        -------
        log : ndarray of complex, shape (N,)
            ``ln`` of the product of the factors, SI.
        count : int
            How many N/m factors it holds (for the solvers' dimensionless scaling).
        """
        omega = np.asarray(omega, dtype=complex).reshape(-1)
        log = np.zeros(omega.shape, dtype=complex)
        count = 0
        for term in self.moving:
            total = term.denominator(omega)
            if doubled:
                factor = np.linalg.det(total)
                count += 2
            else:
                factor = whirl_parts(total)[2 if self.mirrored else 0]
                count += 1
            with np.errstate(divide="ignore"):
                log = log + np.log(factor)
        return log, count


def support_terms(
    bearings: tuple[tuple[int, int, Bearing], ...],
    n_stations: int,
    spin: np.ndarray,
    *,
    synchronous: bool = False,
    interpolants: tuple | None = None,
) -> SupportTerms:
    """Sum the supports at each station, at the spin speeds ``spin`` (rad/s).

    ``bearings`` holds ``(station, index in the model, bearing)`` for every bearing;
    ``interpolants``, if given, each one's :func:`table_interpolant` (None for a
    constant bearing), built once by the caller. ``synchronous``: a whirl table is
    taken at the whirl frequency ``Omega`` and summed with the rest (the
    finite-element model's use), instead of kept apart to be evaluated at each whirl
    frequency.
    """
    spin = np.atleast_1d(np.asarray(spin, dtype=float))
    tabulated = any(b.tabulated for _, _, b in bearings)
    points = spin.size if tabulated else 1
    total = np.zeros((points, n_stations, 3, 2, 2))
    moving: list[PedestalTerm | MagneticTerm | FoundationTerm | WhirlTableTerm] = []
    if interpolants is None:
        interpolants = (None,) * len(bearings)
    for (station, index, bearing), interpolant in zip(bearings, interpolants, strict=True):
        if bearing.rigid:
            continue
        if bearing.amb is not None:
            moving.append(MagneticTerm(station, bearing.amb))
            continue
        if bearing.whirl_table is not None:
            at = spin if tabulated else spin[:1]
            if synchronous:
                total[:, station] += bearing.whirl_table.at(at, at)
            else:
                moving.append(WhirlTableTerm(station, bearing.whirl_table, at))
            continue
        matrices = bearing_matrices(
            bearing,
            spin if tabulated else spin[:1],
            label=f"B{index + 1}",
            interpolant=interpolant,
        )
        if bearing.pedestal is not None:
            moving.append(PedestalTerm(station, matrices, bearing.pedestal.matrices()))
            continue
        if bearing.foundation is not None:
            name = bearing.name or f"B{index + 1}"
            moving.append(FoundationTerm(station, matrices, bearing.foundation, name))
            continue
        total[:, station] += matrices
    kd, kc = split(total[:, :, 0])
    cd, cc = split(total[:, :, 1])
    md, mc = split(total[:, :, 2])
    return SupportTerms(kd=kd, kc=kc, cd=cd, cc=cc, md=md, mc=mc, moving=tuple(moving))
