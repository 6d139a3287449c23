"""``Delta`` of an isotropic rotor of a few fields in a few large array operations.

The general path (:func:`rotorbeam.field.field_solution`, :func:`rotorbeam.station.station_rule`
and the dense assembly of :mod:`rotorbeam.solvers.assembled`) builds the same
determinant from a few hundred small numpy operations, which cost about half a
millisecond per call whatever the number of points: root searches call ``Delta``
hundreds of times with a few points each. This module computes the same ``Delta``
(docs/theory.md sections 3 to 5) from the rotor's constants prepared once per
search (:class:`DeltaKernel`, an explicit object the search passes down) with about
sixty array operations a call:

* the bounded basis at both ends of every field (docs/theory.md section 3) written
  as one ``(N, n, 4, 2, 2)`` array (row, root pair, column of the pair), the
  cosh/sinh forms laid over the exponential ones where ``|lambda| <= 1``;
* the columns are not scaled to unit size: a column's scale multiplies both the
  dense determinant and the basis determinant ``det X_i(0)`` and cancels exactly in
  ``Delta`` (docs/theory.md section 5), and partial pivoting does not depend on it;
* the basis determinant in closed form: the cosh/sinh columns of a field at
  ``xi = 0`` are ``(1, 0, 0, g_q)`` and ``(0, g_q, -gamma, 0)`` (times the
  local-to-global diagonal ``D``), whose determinant is ``-gamma (P_2 - P_1)^2 det D``;
  a bounded-exponential pair is the cosh/sinh pair times ``[[-lambda, lambda],
  [1, 1]]`` (its plus column taken at ``xi = 1``, the factor ``exp(-lambda)`` apart,
  as :func:`rotorbeam.solvers.assembled.basis_determinant` does), which multiplies
  the determinant by ``-2 lambda``;
* the station rule's rows written into one block array and scattered into the dense
  ``4n x 4n`` matrix with one precomputed index;
* the row scales of ``Delta_SI`` summed in closed form.

Fields that need the power series (the static limit or a double root,
:data:`rotorbeam.field.SEPARATION`) take it as the general path does: the identity at
``xi = 0`` and ``D expm(L A) D^-1`` at ``xi = 1`` in global variables (basis determinant 1).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.field import SEPARATION, SMALL_ROOT, series_states
from rotorbeam.layout import Layout
from rotorbeam.solvers import compiled
from rotorbeam.supports import SupportTerms

__all__ = ["DeltaKernel", "delta_kernel", "numpy_delta"]

#: Most fields solved by the fused dense path (as the general path's dense limit).
KERNEL_FIELDS = 10
#: Points factored in one batched ``slogdet`` call (keeps its copies in cache).
KERNEL_CHUNK = 64


@dataclass(frozen=True)
class DeltaKernel:
    """The constants of one rotor that every evaluation of ``Delta`` uses.

    Built by :func:`delta_kernel` once per search, held by its
    :class:`rotorbeam.solvers.delta.Delta` (or passed to
    :func:`rotorbeam.solvers.delta.kernel_delta`). Arrays are per field (shape
    ``(n,)``) or per station (``(n + 1,)``).

    Attributes
    ----------
    layout : Layout
        The rotor's stations and fields.
    phi : ndarray
        Shear flexibility ``EI / (k G S L^2)`` per field.
    mass_term, rotary_term, polar_term : ndarray
        ``rho S L^4 / EI``, ``rho I L^2 / EI`` and ``rho I_p L^2 / EI`` per field (s^2):
        ``gamma = mass_term omega^2``, ``delta = rotary_term omega^2 - polar_term Omega omega``.
    inverse_length : ndarray
        ``1 / L`` per field, 1/m.
    w_scale, q_scale, m_scale : ndarray
        The local-to-global diagonal ``[L / l, 1, EI l^2 / (L^2 EI0), EI l / (L EI0)]``
        without its powers of ``l`` per field.
    log_basis_scale : ndarray
        ``ln(L EI^2 / (L^3 EI0^2))`` per field: ``ln det D`` without ``l``.
    log_basis_constant : float
        Its sum over the fields.
    supports : SupportTerms or None
        The support terms when they do not depend on the spin speed (else None and
        each call interpolates them).
    station_mass, station_jd, station_jp : ndarray
        Disk mass (kg) and moments of inertia (kg m^2) per station.
    free : ndarray of bool
        Stations without a rigid support.
    row_log_ell, row_log_constant : float
        ``sum ln(row scales) = sum over free stations of ln alpha + row_log_ell ln l +
        row_log_constant`` (docs/theory.md section 4, :class:`rotorbeam.station.StationRule`).
    destination, source : ndarray of int
        Where each entry of the block array goes in the flattened dense matrix (for
        the numpy path; empty where the compiled loop was to be used).
    packed : tuple
        These constants as the compiled loops take them, and ``packed_supports``
        the support terms stacked for them (None when they depend on the spin
        speed): packed when the kernel is made (also by :func:`dataclasses.replace`,
        so they always follow the other fields), not at every call; empty and None
        where the compiled loop does not run.
    """

    layout: Layout
    phi: np.ndarray
    mass_term: np.ndarray
    rotary_term: np.ndarray
    polar_term: np.ndarray
    inverse_length: np.ndarray
    w_scale: np.ndarray
    q_scale: np.ndarray
    m_scale: np.ndarray
    log_basis_scale: np.ndarray
    log_basis_constant: float
    supports: SupportTerms | None
    station_mass: np.ndarray
    station_jd: np.ndarray
    station_jp: np.ndarray
    free: np.ndarray
    row_log_ell: float
    row_log_constant: float
    destination: np.ndarray
    source: np.ndarray
    packed: tuple = field(init=False, repr=False, compare=False)
    packed_supports: np.ndarray | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        packed, stacked = (), None
        if compiled.available():
            packed = compiled.packed_rotor(self)
            if self.supports is not None:
                stacked = compiled.stacked_supports(self.supports)
        object.__setattr__(self, "packed", packed)
        object.__setattr__(self, "packed_supports", stacked)

    def with_nonconservative(self, factor: float) -> DeltaKernel:
        """The kernel of ``layout.with_nonconservative(factor)``
        (:meth:`rotorbeam.layout.Layout.with_nonconservative`): only the support terms
        change (the stations, the fields and which supports are rigid stay)."""
        lay = self.layout.with_nonconservative(factor)
        return self.with_supports(None if lay.tabulated else lay.support_terms(np.zeros(1)), lay)

    def with_supports(
        self, supports: SupportTerms | None, lay: Layout | None = None
    ) -> DeltaKernel:
        """This kernel with other support terms (and ``lay``, the layout they belong
        to, if given): the rotor's constants and their packing kept, the supports
        packed anew. (A copy with those fields set: ``dataclasses.replace`` would
        build all twenty anew, 57 us, and a homotopy makes one a step.)"""
        out = copy.copy(self)
        object.__setattr__(out, "layout", self.layout if lay is None else lay)
        object.__setattr__(out, "supports", supports)
        stacked = bool(self.packed) and supports is not None
        packed = compiled.stacked_supports(supports) if stacked else None
        object.__setattr__(out, "packed_supports", packed)
        return out


def delta_kernel(lay: Layout) -> DeltaKernel:
    """Prepare the constants of ``lay`` for the fused back-ends (see :class:`DeltaKernel`)."""
    n = lay.n_fields
    L = lay.length
    ei = lay.bending_stiffness
    ei0 = lay.stiffness_scale
    with np.errstate(divide="ignore"):
        phi = ei / (lay.shear_stiffness * L**2)
    w_scale = L
    q_scale = ei / L**2 / ei0
    m_scale = ei / L / ei0
    rigid = lay.rigid
    ends = np.zeros(n + 1, dtype=bool)
    ends[[0, -1]] = True
    # StationRule.log_row_scale: inner free ln alpha + 2 ln l - 2 ln EI0, inner rigid
    # -ln l - ln EI0, end free ln alpha + 3 ln l - 2 ln EI0, end rigid -ln EI0.
    log_ei0 = np.log(ei0)
    per_ell = np.where(rigid, np.where(ends, 0.0, -1.0), np.where(ends, 3.0, 2.0))
    per_constant = np.where(rigid, -log_ei0, -2.0 * log_ei0)
    # (The dense scatter only where the numpy path will factor the whole system: the
    # compiled loop needs none, and it is a third of the cost of this function.)
    numpy_path = n <= KERNEL_FIELDS and not compiled.available()
    destination, source = _scatter(n) if numpy_path else (np.zeros(0, int),) * 2
    return DeltaKernel(
        layout=lay,
        phi=phi,
        mass_term=lay.rho * lay.area * L**4 / ei,
        rotary_term=lay.rho * lay.rotary * L**2 / ei,
        polar_term=lay.rho * lay.polar * L**2 / ei,
        inverse_length=1.0 / L,
        w_scale=w_scale,
        q_scale=q_scale,
        m_scale=m_scale,
        log_basis_scale=np.log(w_scale * q_scale * m_scale),
        log_basis_constant=float(np.log(w_scale * q_scale * m_scale).sum()),
        supports=None if lay.tabulated else lay.support_terms(np.zeros(1)),
        station_mass=lay.mass,
        station_jd=lay.Jd,
        station_jp=lay.Jp,
        free=~rigid,
        row_log_ell=float(per_ell.sum()),
        row_log_constant=float(per_constant.sum()),
        destination=destination,
        source=source,
    )


def _scatter(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices from the block array (row, column, block) into the flat 4n x 4n matrix.

    Block ``f`` (``f < n``) is ``R X_f(0)`` of field ``f`` (rows 2, 3 of block 0 are the
    left end's rows), block ``n + f`` is ``-J X_f(1)`` of the station at the field's end
    (rows 2, 3 of block ``2n - 1`` are the right end's rows).
    """
    size = 4 * n
    dst: list[np.ndarray] = []
    src: list[np.ndarray] = []
    r4, c4 = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
    r2, c2 = np.meshgrid(np.arange(2, 4), np.arange(4), indexing="ij")

    def put(block: int, rows, cols, row0: int, col0: int) -> None:
        dst.append(((row0 + rows - rows.min()) * size + col0 + cols).ravel())
        src.append(((rows * 4 + cols) * (2 * n) + block).ravel())

    put(0, r2, c2, 0, 0)
    for j in range(1, n):
        row0 = 2 + 4 * (j - 1)
        put(n + j - 1, r4, c4, row0, 4 * (j - 1))
        put(j, r4, c4, row0, 4 * j)
    put(2 * n - 1, r2, c2, size - 2, size - 4)
    return np.concatenate(dst), np.concatenate(src)


@dataclass(frozen=True)
class _Roots:
    """The characteristic roots of every field at every point, arrays ``(n, N)``."""

    gamma: np.ndarray
    delta: np.ndarray
    shear: np.ndarray
    #: ``P`` and ``lambda = sqrt(P)``, shape ``(pair, n, N)``; ``size = |lambda|``.
    P: np.ndarray
    lam: np.ndarray
    size: np.ndarray
    #: Pairs written as cosh/sinh (``|lambda| <= SMALL_ROOT``); the rest bounded exponentials.
    trig: np.ndarray
    #: ``P_2 - P_1`` and the fields that take the power series.
    dP: np.ndarray
    series: np.ndarray


def _field_roots(kernel: DeltaKernel, w2: np.ndarray, spin_w: np.ndarray) -> _Roots:
    """``P^2 + (gamma phi + delta) P + gamma (phi delta - 1) = 0``, stably (field._roots)."""
    gamma = kernel.mass_term[:, None] * w2  # (n, N)
    delta = kernel.rotary_term[:, None] * w2 - kernel.polar_term[:, None] * spin_w
    shear = gamma * kernel.phi[:, None]
    b = shear + delta
    root = np.sqrt((shear - delta) ** 2 + 4.0 * gamma)
    root = np.where((np.conj(b) * root).real < 0.0, -root, root)
    P = np.empty((2,) + gamma.shape, dtype=complex)  # (pair, n, N)
    q = P[0]
    np.multiply(b + root, -0.5, out=q)
    zero_q = q == 0.0
    c = shear * delta - gamma  # gamma (phi delta - 1)
    P[1] = np.where(zero_q, 0.0, c / np.where(zero_q, 1.0, q))
    lam = np.sqrt(P)
    size = np.abs(lam)
    trig = size <= SMALL_ROOT  # cosh/sinh pairs; the rest bounded exponentials
    dP = P[1] - P[0]
    series = trig.all(axis=0) & (np.abs(dP) < SEPARATION)  # (n, N)
    return _Roots(gamma, delta, shear, P, lam, size, trig, dP, series)


def _basis_columns(roots: _Roots) -> tuple[np.ndarray, np.ndarray]:
    """The bounded basis at both ends of every field, in local variables.

    Returns the columns at ``xi = 0`` and ``xi = 1``, each of shape (row, pair,
    column of the pair, field, point), the cosh/sinh forms laid over the
    exponential ones where ``|lambda| <= SMALL_ROOT``.
    """
    P, lam, trig, gamma = roots.P, roots.lam, roots.trig, roots.gamma
    g = P + roots.shear
    vp = np.empty((4,) + P.shape, dtype=complex)  # v(lambda) = [lam, g, -gamma, lam g]
    vp[0] = lam
    vp[1] = g
    vp[2] = -gamma
    np.multiply(lam, g, out=vp[3])
    with np.errstate(under="ignore"):
        decay = np.exp(-np.where(trig, 0.0, lam))  # exp(-lambda)
    start = np.empty((4, 2, 2) + gamma.shape, dtype=complex)
    end = np.empty_like(start)
    np.multiply(vp, _MINUS, out=start[:, :, 0])
    np.multiply(vp, decay, out=start[:, :, 1])
    np.multiply(start[:, :, 0], decay, out=end[:, :, 0])
    end[:, :, 1] = vp
    if trig.any():
        small = np.where(trig, lam, 0.0)
        cosh = np.cosh(small)
        shc = _shc(small)
        t_start = np.zeros_like(start)
        t_start[0, :, 0] = 1.0
        t_start[3, :, 0] = g
        t_start[1, :, 1] = g
        t_start[2, :, 1] = vp[2]
        # end: (1, g, -gamma, g) (cosh, shc, shc, cosh) and (P, g, -gamma, g P) (shc,
        # cosh, cosh, shc): cosh(lam xi) and lam sinh(lam xi) at xi = 1.
        t_end = np.empty_like(start)
        t_end[:, :, 0] = vp
        t_end[0, :, 0] = 1.0
        t_end[3, :, 0] = g
        t_end[:, :, 1] = vp
        t_end[0, :, 1] = P
        t_end[3, :, 1] *= lam
        t_end[_CH_ROWS, :, 0] *= cosh
        t_end[_SH_ROWS, :, 0] *= shc
        t_end[_CH_ROWS, :, 1] *= shc
        t_end[_SH_ROWS, :, 1] *= cosh
        mask = trig[:, None]
        np.copyto(start, t_start, where=mask)
        np.copyto(end, t_end, where=mask)
    return start, end


def _row_scale(kernel: DeltaKernel, ell: np.ndarray, n: int) -> np.ndarray:
    """Local-to-global row scale ``D = [L / l, 1, EI l^2 / (L^2 EI0), EI l / (L EI0)]``."""
    d = np.empty((4, n, ell.shape[0]))
    np.divide(kernel.w_scale[:, None], ell, out=d[0])
    d[1] = 1.0
    np.multiply(kernel.q_scale[:, None], ell * ell, out=d[2])
    np.multiply(kernel.m_scale[:, None], ell, out=d[3])
    return d


def _lay_series(
    kernel: DeltaKernel, roots: _Roots, d: np.ndarray, start: np.ndarray, end: np.ndarray
) -> None:
    """Write the power-series fields' columns into ``start`` and ``end`` (in place).

    Global identity at ``xi = 0`` and ``D expm(L A) D^-1`` at ``xi = 1``: locally
    ``D^-1`` and ``expm(L A) D^-1`` (the rows are scaled by ``D`` afterwards).
    """
    n, n_points = roots.series.shape
    f, i = np.nonzero(roots.series)
    inverse = 1.0 / d[:, f, i].T  # (m, 4)
    states = series_states(roots.gamma[f, i], kernel.phi[f], roots.delta[f, i], np.ones(f.size))
    diagonal = np.zeros_like(states)
    diagonal[:, _FOUR, _FOUR] = inverse
    start.reshape(4, 4, n, n_points)[:, :, f, i] = np.moveaxis(diagonal, 0, -1)
    end.reshape(4, 4, n, n_points)[:, :, f, i] = np.moveaxis(states * inverse[:, None, :], 0, -1)


def _station_terms(
    kernel: DeltaKernel,
    supports: SupportTerms,
    w: np.ndarray,
    w2: np.ndarray,
    spin_w: np.ndarray,
    ell: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Station rule (station.station_rule): ``alpha``, ``alpha kd`` and ``jd``, ``(n + 1, N)``."""
    lay = kernel.layout
    ei0 = lay.stiffness_scale
    ell3 = ell**3 / ei0
    kd = supports.kd.T  # (n + 1, 1 or N)
    free = kernel.free[:, None]
    alpha = np.where(free, 1.0 / (1.0 + np.abs(kd * ell3)), 0.0)  # (n + 1, N)
    load = kd + 1j * w * supports.cd.T - w2 * (supports.md.T + kernel.station_mass[:, None])
    alpha_kd = np.where(free, alpha * (load * ell3), 1.0)
    jd = (kernel.station_jd[:, None] * w2 - kernel.station_jp[:, None] * spin_w) * (ell / ei0)
    return alpha, alpha_kd, jd


def _blocks(
    start: np.ndarray,
    end: np.ndarray,
    d: np.ndarray,
    alpha: np.ndarray,
    alpha_kd: np.ndarray,
    jd: np.ndarray,
) -> np.ndarray:
    """Blocks (row, column, block, point): ``R X_f(0)`` for ``f < n``, then ``-J X_f(1)``."""
    n, n_points = d.shape[1:]
    blocks = np.empty((4, 4, 2 * n, n_points), dtype=complex)
    row_start = d.copy()
    row_start[2] *= alpha[:n]
    np.multiply(start.reshape(4, 4, n, n_points), row_start[:, None], out=blocks[:, :, :n])
    row_end = -d
    row_end[2] *= alpha[1:]
    after = blocks[:, :, n:]
    np.multiply(end.reshape(4, 4, n, n_points), row_end[:, None], out=after)
    after[2] += alpha_kd[1:] * after[0]
    after[3] -= jd[1:] * after[1]
    # The left end's rows (R - J E) X_0(0): -alpha kd W + alpha Q and jd Psi + M.
    first = blocks[:, :, 0]
    first[2] -= alpha_kd[0] * first[0]
    first[3] += jd[0] * first[1]
    return blocks


def _dense_log_det(kernel: DeltaKernel, blocks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sign and ``ln |det|`` of the dense ``4n x 4n`` matrix the blocks scatter into."""
    n, n_points = blocks.shape[2] // 2, blocks.shape[3]
    size4 = 4 * n
    matrix = np.zeros((size4 * size4, n_points), dtype=complex)
    destination, source = kernel.destination, kernel.source
    if destination.size == 0:  # prepared where the compiled loop ran
        destination, source = _scatter(n)
    matrix[destination] = blocks.reshape(-1, n_points)[source]
    matrices = matrix.reshape(size4, size4, n_points).transpose(2, 0, 1)
    log_det = np.empty(n_points)
    sign = np.empty(n_points, dtype=complex)
    for begin in range(0, n_points, KERNEL_CHUNK):
        part = slice(begin, min(begin + KERNEL_CHUNK, n_points))
        # (A contiguous copy first: LAPACK's own copy of a strided matrix is slower.)
        sign[part], log_det[part] = np.linalg.slogdet(np.ascontiguousarray(matrices[part]))
    return sign, log_det


def _log_basis(
    kernel: DeltaKernel, roots: _Roots, log_ell: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Basis determinants ``det X_f(0)`` in closed form (module docstring), summed.

    Returns their log of modulus and their angle per point.
    """
    gamma, lam, dP, series = roots.gamma, roots.lam, roots.dP, roots.series
    n = gamma.shape[0]
    expo = ~roots.trig
    with np.errstate(divide="ignore", invalid="ignore"):
        field_log = np.log(np.abs(gamma)) + 2.0 * np.log(np.abs(dP))  # (n, N)
        field_angle = np.angle(-gamma) + 2.0 * np.angle(dP)
        if series.any():
            # det X_f(0) = 1 for a series field: cancel its ln det D too.
            field_log = np.where(
                series, -(kernel.log_basis_scale[:, None] + 2.0 * log_ell), field_log
            )
            field_angle = np.where(series, 0.0, field_angle)
        log_basis = (
            kernel.log_basis_constant
            + 2.0 * n * log_ell
            + field_log.sum(axis=0)
            + np.where(expo, np.log(2.0 * roots.size) - lam.real, 0.0).sum(axis=(0, 1))
        )
        angle = field_angle.sum(axis=0) + np.where(expo, np.angle(-lam) - lam.imag, 0.0).sum(
            axis=(0, 1)
        )
    return log_basis, angle


def numpy_delta(
    kernel: DeltaKernel,
    omega: np.ndarray,
    spin: np.ndarray,
    *,
    supports: SupportTerms | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Delta`` at a batch of points by fused numpy operations (a rotor of at most
    :data:`KERNEL_FIELDS` fields), as :func:`rotorbeam.solvers.delta.kernel_delta`
    returns it.

    Every array is laid out with the points last, so that each operation runs over
    contiguous memory.

    Parameters
    ----------
    kernel : DeltaKernel
        The rotor's constants (:func:`delta_kernel`).
    omega : ndarray of complex, shape (N,)
        Whirl frequencies, rad/s.
    spin : ndarray, shape (N,)
        Spin speeds, rad/s.
    supports : SupportTerms, optional
        Support terms per point, arrays (N, n + 1) (or (1, n + 1)), in place of the
        layout's at ``spin``: e.g. a different support stiffness at each point (the
        critical speed map). Only ``kd``, ``cd`` and ``md`` enter (isotropic).

    Returns
    -------
    log_abs, phase, log_scale : ndarray, shape (N,)
        As :class:`rotorbeam.solvers.common.Solution`'s ``log_abs_delta``,
        ``delta_phase`` and ``log_delta_scale``.
    """
    if kernel.layout.n_fields > KERNEL_FIELDS:
        raise RotorbeamError(
            f"the numpy kernel solves at most {KERNEL_FIELDS} fields, not {kernel.layout.n_fields}"
        )
    lay = kernel.layout
    n = lay.n_fields
    w = omega
    w2 = w * w
    spin_w = spin * w
    roots = _field_roots(kernel, w2, spin_w)
    wavenumber = (roots.size * kernel.inverse_length[:, None]).max(axis=(0, 1))
    ell = lay.length_scale / np.maximum(1.0, lay.length_scale * wavenumber)  # (N,)
    start, end = _basis_columns(roots)
    d = _row_scale(kernel, ell, n)
    if roots.series.any():
        _lay_series(kernel, roots, d, start, end)
    if supports is None:
        supports = kernel.supports
    if supports is None:
        supports = lay.support_terms(spin)
    alpha, alpha_kd, jd = _station_terms(kernel, supports, w, w2, spin_w, ell)
    sign, log_det = _dense_log_det(kernel, _blocks(start, end, d, alpha, alpha_kd, jd))
    log_ell = np.log(ell)
    log_basis, angle = _log_basis(kernel, roots, log_ell)
    growth = np.abs(roots.lam.real).sum(axis=(0, 1))
    log_abs = log_det - log_basis - growth
    # ln |Delta_SI| - ln |Delta| (solvers.common.delta_scale) with the rows summed.
    with np.errstate(divide="ignore", invalid="ignore"):
        log_alpha = np.where(kernel.free[:, None], np.log(alpha), 0.0).sum(axis=0)
    phase = sign * np.exp(-1j * angle)
    rows = log_alpha + kernel.row_log_ell * log_ell + kernel.row_log_constant
    log_scale = growth - rows - n * (2.0 * np.log(lay.stiffness_scale) - 2.0 * log_ell)
    return log_abs, phase, log_scale


#: v(-lambda) = v(lambda) times this on the rows (W and M change sign).
_MINUS = np.array([-1.0, 1.0, 1.0, -1.0])[:, None, None, None]
#: The rows of the cosh/sinh columns at xi = 1 that carry cosh (W, M) and shc (Psi, Q)
#: for the "c" column; the "s" column has them the other way round.
_CH_ROWS = np.array([0, 3])
_FOUR = np.arange(4)
_SH_ROWS = np.array([1, 2])


def _shc(z: np.ndarray) -> np.ndarray:
    """``sinh(z) / z`` for ``|z| <= 1``, accurate near 0 (as ``rotorbeam.field._shc``)."""
    z2 = z * z
    tiny = np.abs(z) < 0.1
    series = 1.0 + z2 / 6.0 * (1.0 + z2 / 20.0 * (1.0 + z2 / 42.0 * (1.0 + z2 / 72.0)))
    direct = np.sinh(z) / np.where(tiny, 1.0, z)
    return np.where(tiny, series, direct)
