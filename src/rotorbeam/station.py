"""The station rule (docs/theory.md section 4): one rule for disks, bearings and joints.

Across station ``j`` the displacement ``W`` and slope ``Psi`` are continuous and

    Q+ = Q- + (K_d + j omega C_d - omega^2 M_d - m omega^2) W - F
    M+ = M- - (J_d omega^2 - J_p Omega omega) Psi

with the unbalance force ``F = m e Omega^2 exp(j phase)``. In the solvers'
dimensionless state (see :func:`rotorbeam.field.state_scale`) the rule is written
as four equations

    R S+ - J S- = f,      R = diag(1, 1, alpha, 1),
                          J = [[1, 0, 0, 0], [0, 1, 0, 0],
                               [alpha kd, 0, alpha, 0], [0, -jd, 0, 1]],
                          f = [0, 0, -alpha F, 0],

where ``kd`` and ``jd`` are the dimensionless bracketed terms above and the shear
row is divided by ``1 + |k|`` (``alpha = 1 / (1 + |k|)``), so that an infinitely stiff
support (``alpha = 0``) becomes the condition ``W = 0`` with its reaction free.
At the left end ``S- = [W+, Psi+, 0, 0]`` and at the right end ``S+ = [W-, Psi-, 0, 0]``:
the free-end conditions. A bare joint between two different segments is the
identity rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam.layout import Layout
from rotorbeam.supports import SupportTerms

__all__ = ["StationRule", "station_rule"]


@dataclass(frozen=True)
class StationRule:
    """The station rule at every station and frequency point.

    Attributes
    ----------
    right : ndarray, shape (N, n + 1, 4)
        Diagonal of ``R`` (acts on the state right of the station).
    jump : ndarray of complex, shape (N, n + 1, 4, 4)
        ``J`` (acts on the state left of the station).
    force_row : ndarray, shape (N, n + 1)
        ``-alpha``: the shear row's right-hand side per unit of dimensionless force.
    log_row_scale : ndarray, shape (N, n + 1)
        ``ln`` of the factor by which the station's rows (4 inside, 2 at the ends)
        were scaled from the physical equations (state jumps in SI units, ``-W = 0``
        for a rigid support): the solvers use it to give ``Delta`` in physical units.
    clearing : ndarray of complex, shape (N,), or None
        ``ln`` of the factor that clears ``Delta`` of the supports' poles (pedestals,
        magnetic bearings)
        (:meth:`rotorbeam.supports.SupportTerms.clearing`), made dimensionless by
        ``(EI0 / l0^3)^count``; None without pedestals (:func:`cleared`).
    clearing_scale : float
        ``count ln(EI0 / l0^3)``: what turns it back into SI.
    """

    right: np.ndarray
    jump: np.ndarray
    force_row: np.ndarray
    log_row_scale: np.ndarray
    clearing: np.ndarray | None = None
    clearing_scale: float = 0.0

    def jump_times(self, states: np.ndarray, stations: slice) -> np.ndarray:
        """``J @ X`` for the stations ``stations`` and states ``X`` (N, k, 4, m).

        ``J`` is the identity but for two rows, so the product is written out:
        ``[X_W, X_Psi, alpha kd X_W + alpha X_Q, -jd X_Psi + X_M]``.
        """
        jump = self.jump[:, stations]
        out = states.copy()
        out[..., 2, :] = (
            jump[..., 2, 0, None] * states[..., 0, :] + jump[..., 2, 2, None] * states[..., 2, :]
        )
        out[..., 3, :] = jump[..., 3, 1, None] * states[..., 1, :] + states[..., 3, :]
        return out

    def rhs(self, force: np.ndarray | None, n_points: int) -> np.ndarray:
        """Right-hand sides ``f``, shape (N, n + 1, 4), for dimensionless forces (N, n + 1)."""
        f = np.zeros((n_points, self.right.shape[1], 4), dtype=complex)
        if force is not None:
            f[..., 2] = self.force_row * force
        return f

    def left_end_rows(self) -> np.ndarray:
        """Rows ``(R - J E)[2:4]`` of the left end, on the state right of it: (N, 2, 4).

        ``E = diag(1, 1, 0, 0)`` (the free end's state beyond it).
        """
        # R has (0, 0, alpha, 0) and (0, 0, 0, 1) there; J END keeps J's first two columns.
        rows = self.jump[:, 0, 2:4].copy()
        rows[..., :2] *= -1.0
        return rows

    def right_end_rows(self) -> np.ndarray:
        """Rows ``(R E - J)[2:4]`` of the right end, on the state left of it: (N, 2, 4)."""
        # R END has zero rows there.
        return -self.jump[:, -1, 2:4]


def dimensionless_force(layout: Layout, force: np.ndarray, length_scale: np.ndarray) -> np.ndarray:
    """Forces (N, n + 1) in N at the stations in the solvers' dimensionless unit."""
    return np.asarray(force) * (np.asarray(length_scale)[:, None] ** 2 / layout.stiffness_scale)


def station_rule(
    layout: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    length_scale: np.ndarray,
    *,
    supports: SupportTerms | None = None,
    clear: bool = True,
) -> StationRule:
    """Build the station rule of every station.

    Parameters
    ----------
    layout : Layout
        Stations and fields.
    omega, spin : ndarray, shape (N,)
        Whirl frequency and spin speed, rad/s.
    length_scale : ndarray, shape (N,)
        The solvers' length scale at each point (see :mod:`rotorbeam.field`), m.
    supports : SupportTerms, optional
        The support coefficients at the points' spin speeds (default: the layout's
        at ``spin``). Only their direct parts enter: the conjugate parts couple the
        doubled state (:func:`coupling_rows`).
    clear : bool
        Give the rule the clearing factor of the supports' poles (the doubled rule,
        which builds its halves with this function, gives its own).
    """
    omega = np.asarray(omega, dtype=complex).reshape(-1, 1)
    spin = np.asarray(spin, dtype=float).reshape(-1, 1)
    ell = np.asarray(length_scale, dtype=float).reshape(-1, 1)
    ei0 = layout.stiffness_scale
    rigid = layout.rigid
    if supports is None:
        supports = layout.support_terms(spin[:, 0])
    k = supports.kd * ell**3 / ei0
    # The row scale 1 / (1 + |k|) keeps the shear row of a stiff support O(1); any
    # positive scale would do (a negative or complex k must not make it vanish).
    alpha = np.where(rigid, 0.0, 1.0 / (1.0 + np.abs(k)))
    dynamic = (supports.direct(omega) - supports.kd - omega**2 * layout.mass) * ell**3 / ei0
    alpha_kd = np.where(rigid, 1.0, alpha * (k + dynamic))
    jd = (layout.Jd * omega**2 - layout.Jp * spin * omega) * ell / ei0
    alpha = np.broadcast_to(alpha, alpha_kd.shape)
    n_points, n_stations = alpha_kd.shape
    jump = np.zeros((n_points, n_stations, 4, 4), dtype=complex)
    jump[..., 0, 0] = 1.0
    jump[..., 1, 1] = 1.0
    jump[..., 2, 0] = alpha_kd
    jump[..., 2, 2] = alpha
    jump[..., 3, 1] = -jd
    jump[..., 3, 3] = 1.0
    right = np.ones((n_points, n_stations, 4))
    right[..., 2] = alpha
    clearing, clearing_scale = (None, 0.0)
    if clear:  # (the doubled rule clears its own, by the determinant)
        clearing, clearing_scale = _clearing(layout, supports, omega, doubled=False)
    # Rows are diag(1, 1, alpha, 1) D^-1 times the physical jump equations, with
    # D = diag(l, 1, EI0 / l^2, EI0 / l); a rigid support's shear row is -W / l.
    with np.errstate(divide="ignore"):
        log_alpha = np.log(alpha)
    inner = np.where(rigid, -np.log(ell * ei0), log_alpha + np.log(ell**2 / ei0**2))
    ends = np.where(rigid, -np.log(ei0), log_alpha + np.log(ell**3 / ei0**2))
    log_row_scale = inner.copy()
    log_row_scale[:, [0, -1]] = ends[:, [0, -1]]
    return StationRule(
        right=right,
        jump=jump,
        force_row=-alpha,
        log_row_scale=log_row_scale,
        clearing=clearing,
        clearing_scale=clearing_scale,
    )


def _clearing(
    layout: Layout, supports: SupportTerms, omega: np.ndarray, *, doubled: bool
) -> tuple[np.ndarray | None, float]:
    """The pedestals' clearing factor (:class:`StationRule`), dimensionless, and its scale."""
    if not supports.moving:
        return None, 0.0
    log, count = supports.clearing(omega, doubled=doubled)
    scale = count * float(np.log(layout.stiffness_scale / layout.length_scale**3))
    return log - scale, scale


def cleared(rule, log_abs: np.ndarray, phase: np.ndarray, log_scale: np.ndarray):
    """``Delta`` times the rule's clearing factor (docs/theory.md section 13): the
    scaled ``ln |Delta|``, its phase and ``ln |Delta_SI| - ln |Delta|``, unchanged
    without pedestals."""
    if rule.clearing is None:
        return log_abs, phase, log_scale
    factor = rule.clearing
    return (
        log_abs + factor.real,
        phase * np.exp(1j * factor.imag),
        log_scale + rule.clearing_scale,
    )


#: Rows of the station equations that remain at a free end (shear and moment), for
#: the single (4 unknowns) and the doubled (8 unknowns) state.
END_ROWS = {4: np.array([2, 3]), 8: np.array([2, 3, 6, 7])}


@dataclass(frozen=True)
class DoubledRule:
    """The station rule of the doubled state (docs/theory.md section 8).

    The state is ``[S_A, S_B]``: the forward circular component ``A`` at
    ``(omega, +Omega)`` and the backward one ``B`` at ``(omega, -Omega)``, each in
    the dimensionless variables of its own field solution. The rule is
    ``R S+ - J S- = f`` with ``R = diag(R_A, R_B)`` and ``J`` the two halves' jumps
    plus the conjugate support terms coupling the shear rows::

        J[2, 4] = alpha_A (K_c + j omega C_c - omega^2 M_c) l_A^2 l_B / EI0
        J[6, 0] = alpha_B (conj K_c + j omega conj C_c - omega^2 conj M_c) l_B^2 l_A / EI0

    Attributes are those of :class:`StationRule`, with 8 in place of 4.
    """

    right: np.ndarray
    jump: np.ndarray
    force_row: np.ndarray
    log_row_scale: np.ndarray
    clearing: np.ndarray | None = None
    clearing_scale: float = 0.0

    def jump_times(self, states: np.ndarray, stations: slice) -> np.ndarray:
        """``J @ X`` for the stations ``stations`` and states ``X`` (N, k, 8, m)."""
        return self.jump[:, stations] @ states

    def rhs(self, force: np.ndarray | None, n_points: int) -> np.ndarray:
        """Right-hand sides ``f``, shape (N, n + 1, 8); the unbalance drives ``A`` alone."""
        f = np.zeros((n_points, self.right.shape[1], 8), dtype=complex)
        if force is not None:
            f[..., 2] = self.force_row * force
        return f

    def left_end_rows(self) -> np.ndarray:
        """Rows ``(R - J E)[END_ROWS]`` of the left end, on the state right of it: (N, 4, 8)."""
        keep = END_ROWS[8]
        ends = np.zeros(8)
        ends[[0, 1, 4, 5]] = 1.0
        rows = -self.jump[:, 0][:, keep] * ends
        rows[:, np.arange(4), keep] += self.right[:, 0][:, keep]
        return rows

    def right_end_rows(self) -> np.ndarray:
        """Rows ``(R E - J)[END_ROWS]`` of the right end, on the state left of it: (N, 4, 8)."""
        return -self.jump[:, -1][:, END_ROWS[8]]


def doubled_station_rule(
    layout: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    length_scale: tuple[np.ndarray, np.ndarray],
) -> DoubledRule:
    """Build the doubled station rule of every station (anisotropic supports).

    Parameters
    ----------
    layout : Layout
        Stations and fields.
    omega, spin : ndarray, shape (N,)
        Whirl frequency and spin speed, rad/s.
    length_scale : (ndarray, ndarray), each shape (N,)
        The length scales of the forward (``+Omega``) and backward (``-Omega``)
        field solutions, m.
    """
    ell_a, ell_b = (np.asarray(e, dtype=float) for e in length_scale)
    spin = np.asarray(spin, dtype=float)
    terms = layout.support_terms(spin)
    mirrored = terms.mirror()
    forward = station_rule(layout, omega, spin, ell_a, supports=terms, clear=False)
    backward = station_rule(layout, omega, -spin, ell_b, supports=mirrored, clear=False)
    n_points, n_stations = forward.right.shape[:2]
    w = np.asarray(omega, dtype=complex).reshape(-1, 1)
    ei0 = layout.stiffness_scale
    free = ~layout.rigid
    a, b = ell_a.reshape(-1, 1), ell_b.reshape(-1, 1)
    jump = np.zeros((n_points, n_stations, 8, 8), dtype=complex)
    jump[..., :4, :4] = forward.jump
    jump[..., 4:, 4:] = backward.jump
    jump[..., 2, 4] = np.where(free, forward.right[..., 2] * terms.conjugate(w) * a**2 * b / ei0, 0)
    jump[..., 6, 0] = np.where(
        free, backward.right[..., 2] * mirrored.conjugate(w) * b**2 * a / ei0, 0
    )
    right = np.concatenate([forward.right, backward.right], axis=-1)
    clearing, clearing_scale = _clearing(layout, terms, w, doubled=True)
    return DoubledRule(
        right=right,
        jump=jump,
        force_row=forward.force_row,
        log_row_scale=forward.log_row_scale + backward.log_row_scale,
        clearing=clearing,
        clearing_scale=clearing_scale,
    )
