"""Exact solution of the field equations in one uniform field (docs/theory.md section 3).

In a uniform field the state ``S = [W, Psi, Q, M]`` obeys ``dS/dx = A S`` with

    A = [[0,   1,  1/kGS, 0   ],
         [0,   0,  0,     1/EI],
         [-c,  0,  0,     0   ],
         [0,  -d, -1,     0   ]],   c = rho S omega^2,
                                    d = rho (I omega^2 - I_p Omega omega),

which is docs/theory.md's pair of equations written as a first-order system. ``A^2``
splits into two 2x2 blocks, on ``(W, M)`` and on ``(Psi, Q)``, whose common
eigenvalues ``p`` solve ``p^2 + (r1 + r2) p + (r1 r2 - r3) = 0``; the four
characteristic roots are ``+-sqrt(p)`` for the two roots ``p``.

Everything here is written in the field's own dimensionless variables: local
coordinate ``xi = x / L`` and state ``[W / L, Psi, Q L^2 / EI, M L / EI]``, in which

    L A = [[0,      1,  phi, 0],         phi   = EI / (k G S L^2)
           [0,      0,  0,   1],         gamma = rho S omega^2 L^4 / EI
           [-gamma, 0,  0,   0],         delta = rho (I omega^2 - I_p Omega omega) L^2 / EI
           [0, -delta, -1,   0]],

and ``P = p L^2`` solves ``P^2 + (gamma phi + delta) P + gamma (phi delta - 1) = 0``.

Four solutions span the field; three forms of them are used, each exact:

* **series**: the columns of ``expm(xi L A)``, from the power series of ``cosh``
  and ``sinh`` of the 2x2 blocks. Used when both root pairs are small
  (``|sqrt(P)| <= 1``) and close to each other (``|P_a - P_b| < 0.05``), which
  covers the static limit ``omega -> 0`` and double roots, where the other forms
  degenerate;
* **cosh/sinh pair** of a small root pair, regular at ``P = 0`` (the Timoshenko
  cut-off frequency) and bounded because the pair is small; these are the
  paper's ``sin, cos, sinh, cosh`` functions up to a constant factor;
* **bounded exponentials** ``exp(-lambda xi)`` and ``exp(lambda (xi - 1))`` of a
  large root pair (``Re lambda >= 0``), which never exceed 1 on the field.

The ``"bounded"`` basis (for the assembled solver) uses the bounded exponentials
for every large pair. The ``"paper"`` basis (for the chain solver) uses the
cosh/sinh pair for every pair, like the paper, so that it grows like
``cosh(eps2 L)`` exactly as the paper's coefficient vectors do.

The basis states are returned in the solvers' global dimensionless state
``[W / l, Psi, Q l^2 / EI0, M l / EI0]``, each column scaled to unit size. ``EI0`` is the
layout's ``stiffness_scale``; the length ``l`` is the layout's ``length_scale`` at low
frequency and shrinks to the shortest wavelength ``1 / max |lambda / L|`` when the waves
get shorter than that, so that ``W``, ``Psi``, ``Q`` and ``M`` keep comparable sizes
in every wave (otherwise the shear force dominates every column at high frequency
and the basis looks nearly dependent although it is not).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from rotorbeam.layout import Layout

__all__ = [
    "BasisKind",
    "FieldSolution",
    "basis_displacements",
    "basis_states",
    "field_solution",
    "state_scale",
]

BasisKind = Literal["bounded", "paper"]

#: A root pair with |sqrt(P)| up to this is "small": its cosh/sinh pair stays bounded.
SMALL_ROOT = 1.0
#: Two small root pairs closer than this (|P_a - P_b|) are solved by the power series.
SEPARATION = 0.05
#: Most terms of the power series (the number used is chosen for 1e-17 accuracy).
SERIES_TERMS = 40


@dataclass(frozen=True)
class FieldSolution:
    """Exact solution of every field at every frequency point.

    Arrays have shape ``(N, n)`` (frequency points first, then fields) unless
    stated. Produced by :func:`field_solution`; evaluated by :func:`basis_states`.

    Attributes
    ----------
    omega, spin : ndarray, shape (N,)
        Whirl frequency (signed, possibly complex) and spin speed, rad/s.
    kind : {"bounded", "paper"}
        Which basis.
    phi : ndarray, shape (n,)
        Shear flexibility ``EI / (k G S L^2)``.
    gamma, delta : ndarray of complex
        Dimensionless ``rho S omega^2 L^4 / EI`` and ``rho (I omega^2 - I_p Omega omega) L^2 / EI``.
    P : ndarray of complex, shape (N, n, 2)
        The two roots ``p L^2``.
    lam : ndarray of complex, shape (N, n, 2)
        ``sqrt(P)`` with ``Re >= 0``.
    series : ndarray of bool
        Fields solved by the power series.
    exponential : ndarray of bool, shape (N, n, 2)
        Root pairs in bounded-exponential form (else cosh/sinh form).
    length_scale : ndarray, shape (N,)
        The global length scale ``l`` at each frequency point, m.
    to_global : ndarray, shape (N, n, 4)
        Diagonal that takes a field's local dimensionless state to the global one.
    column_scale : ndarray of complex, shape (N, n, 4)
        Factor that makes each basis column of unit size.
    start, end : ndarray of complex, shape (N, n, 4, 4)
        The basis states at both ends of every field (``basis_states`` at
        ``xi = 0`` and ``xi = 1``), which is all the solvers need.
    """

    omega: np.ndarray
    spin: np.ndarray
    kind: BasisKind
    phi: np.ndarray
    gamma: np.ndarray
    delta: np.ndarray
    P: np.ndarray
    lam: np.ndarray
    series: np.ndarray
    exponential: np.ndarray
    length_scale: np.ndarray
    to_global: np.ndarray
    column_scale: np.ndarray
    start: np.ndarray
    end: np.ndarray

    @property
    def growth(self) -> np.ndarray:
        """``sum over pairs of Re(lambda)``: the natural log of the largest growth
        of a solution over each field, shape (N, n)."""
        return np.abs(self.lam.real).sum(axis=-1)


def state_scale(layout: Layout, length_scale: np.ndarray) -> np.ndarray:
    """Diagonal ``D`` with physical state ``S = D * s`` for the global dimensionless ``s``.

    Parameters
    ----------
    layout : Layout
        Gives the stiffness scale ``EI0``.
    length_scale : ndarray, shape (N,)
        The length scale ``l`` of each frequency point (:attr:`FieldSolution.length_scale`).

    Returns
    -------
    ndarray, shape (N, 4)
        ``[l, 1, EI0 / l^2, EI0 / l]`` for ``[W, Psi, Q, M]``.
    """
    ell = np.asarray(length_scale, dtype=float)
    ei = layout.stiffness_scale
    return np.stack([ell, np.ones_like(ell), ei / ell**2, ei / ell], axis=-1)


def _roots(gamma: np.ndarray, phi: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Roots of ``P^2 + (gamma phi + delta) P + gamma (phi delta - 1) = 0``, stably."""
    b = gamma * phi + delta
    c = gamma * (phi * delta - 1.0)
    root = np.sqrt((gamma * phi - delta) ** 2 + 4.0 * gamma)  # = sqrt(b^2 - 4 c)
    root = np.where((np.conj(b) * root).real < 0.0, -root, root)
    q = -0.5 * (b + root)
    safe = np.where(q == 0.0, 1.0, q)
    other = np.where(q == 0.0, 0.0, c / safe)
    return np.stack([q, other], axis=-1)


def _field_roots(layout: Layout, omega: np.ndarray, spin: np.ndarray):
    """``phi`` (n,), ``gamma``, ``delta`` (N, n), the roots ``P`` and ``lambda = sqrt(P)``
    (N, n, 2) of every field at every point."""
    L = layout.length
    ei = layout.bending_stiffness
    with np.errstate(divide="ignore"):
        phi = ei / (layout.shear_stiffness * L**2)  # 0 for Rayleigh / Euler-Bernoulli
    w = omega[:, None]
    gamma = layout.rho * layout.area * w**2 * L**4 / ei
    delta = layout.rho * (layout.rotary * w**2 - layout.polar * spin[:, None] * w) * L**2 / ei
    P = _roots(gamma, phi, delta)
    return phi, gamma, delta, P, np.sqrt(P)


def field_wavenumbers(layout: Layout, omega: np.ndarray, spin: np.ndarray) -> np.ndarray:
    """The largest wavenumber ``|lambda| / L`` of each field at each point, 1/m, shape
    (N, n)."""
    omega = np.asarray(omega, dtype=complex).reshape(-1)
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    lam = _field_roots(layout, omega, spin)[4]
    return (np.abs(lam) / layout.length[:, None]).max(axis=2)


def largest_wavenumber(layout: Layout, omega: np.ndarray, spin: np.ndarray) -> np.ndarray:
    """The largest wavenumber ``|lambda| / L`` of any field at each point, 1/m, shape (N,)
    (what :func:`field_solution` scales its length by, without the solution)."""
    return field_wavenumbers(layout, omega, spin).max(axis=1)


def field_solution(
    layout: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    *,
    kind: BasisKind = "bounded",
) -> FieldSolution:
    """Solve the field equations of every field of ``layout`` at every frequency.

    Parameters
    ----------
    layout : Layout
        The rotor's stations and fields.
    omega : array_like, shape (N,)
        Signed whirl frequency, rad/s (``> 0`` forward, ``< 0`` backward); complex
        for damped free whirl.
    spin : array_like, shape (N,)
        Spin speed ``Omega``, rad/s.
    kind : {"bounded", "paper"}
        Basis: bounded exponentials (assembled solver) or the paper's
        cosh/sinh functions (chain solver).

    Returns
    -------
    FieldSolution
    """
    omega = np.asarray(omega, dtype=complex).reshape(-1)
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    L = layout.length
    ei = layout.bending_stiffness
    phi, gamma, delta, P, lam = _field_roots(layout, omega, spin)
    small = np.abs(lam) <= SMALL_ROOT
    # Two small pairs in cosh/sinh form differ by P_a - P_b: when that is small too
    # (the static limit, a double root) the form degenerates and the series takes over.
    series = small.all(axis=-1) & (np.abs(P[..., 0] - P[..., 1]) < SEPARATION)
    exponential = ~small if kind == "bounded" else np.zeros_like(small)

    wavenumber = (np.abs(lam) / L[:, None]).max(axis=(1, 2))  # 1/m, shape (N,)
    ell = layout.length_scale / np.maximum(1.0, layout.length_scale * wavenumber)
    ei0 = layout.stiffness_scale
    e = ell[:, None]
    to_global = np.stack(
        np.broadcast_arrays(L / e, 1.0, (ei / L**2) / (ei0 / e**2), (ei / L) / (ei0 / e)),
        axis=-1,
    )
    n_points, n = P.shape[:2]
    ones = np.ones((n_points, n, 4), dtype=complex)
    solution = FieldSolution(
        omega=omega,
        spin=np.asarray(spin, dtype=float),
        kind=kind,
        phi=phi,
        gamma=gamma,
        delta=delta,
        P=P,
        lam=lam,
        series=series,
        exponential=exponential,
        length_scale=ell,
        to_global=to_global,
        column_scale=ones,
        start=np.empty((0,)),
        end=np.empty((0,)),
    )
    # Each column is scaled to unit size where its form peaks: at xi = 0 for the
    # cosh/sinh and series forms and for exp(-lambda xi), at xi = 1 for
    # exp(lambda (xi - 1)).
    start, end = _end_states(solution)  # (row, column, point, field)
    size_start = np.sqrt((start.real**2 + start.imag**2).sum(axis=0))  # (column, N, n)
    size_end = np.sqrt((end.real**2 + end.imag**2).sum(axis=0))
    at_end = np.zeros((4, n_points, n), dtype=bool)
    at_end[1] = exponential[..., 0]
    at_end[3] = exponential[..., 1]
    size = np.where(at_end, size_end, size_start)
    scale = 1.0 / np.where(size > 0.0, size, 1.0)
    start *= scale[None]
    end *= scale[None]
    return replace(
        solution,
        column_scale=np.moveaxis(scale, 0, -1),
        start=np.ascontiguousarray(start.transpose(2, 3, 0, 1)),
        end=np.ascontiguousarray(end.transpose(2, 3, 0, 1)),
    )


def _end_states(solution: FieldSolution) -> tuple[np.ndarray, np.ndarray]:
    """Basis states at ``xi = 0`` and ``xi = 1`` of every field, before column scaling.

    The same functions as :func:`_local_states`, written out at the two ends where
    they simplify (``cosh 0 = 1``, ``exp(-lambda) `` shared by both exponentials), since
    the solvers need nothing else: this is the hot path of every analysis. The
    exponential forms are written everywhere and the cosh/sinh forms over them only
    where they are used (small ``|lambda|``), into arrays laid out (row, column,
    point, field) so that every write is contiguous.

    Returns
    -------
    start, end : ndarray of complex, shape (4, 4, N, n)
        Row, column, frequency point, field.
    """
    gamma = solution.gamma
    shape = gamma.shape
    start = np.empty((4, 4) + shape, dtype=complex)
    end = np.empty((4, 4) + shape, dtype=complex)
    phi = np.broadcast_to(solution.phi, shape)
    with np.errstate(over="ignore", invalid="ignore"):
        for q in range(2):
            lam = solution.lam[..., q]
            P = solution.P[..., q]
            g = P + gamma * phi
            # Bounded exponentials with v(lambda) = [lambda, g, -gamma, lambda g]:
            # exp(-lambda xi) v(-lambda) and exp(lambda (xi - 1)) v(lambda).
            e = np.exp(-lam)
            lg = lam * g
            minus = np.stack((-lam, g, -gamma, -lg))
            plus = np.stack((lam, g, -gamma, lg))
            start[:, 2 * q] = minus
            np.multiply(plus, e, out=start[:, 2 * q + 1])
            np.multiply(minus, e, out=end[:, 2 * q])
            end[:, 2 * q + 1] = plus
            trig = ~solution.exponential[..., q]
            if trig.any():
                # cosh/sinh pair: "c" has W = cosh(lam xi), "s" has W = lam sinh(lam xi).
                at = np.nonzero(trig)
                lam_, P_, g_, gamma_ = lam[at], P[at], g[at], gamma[at]
                cosh, shc = np.cosh(lam_), _shc(lam_)
                one, zero = np.ones_like(lam_), np.zeros_like(lam_)
                forms = (
                    (start, 2 * q, (one, zero, zero, g_)),
                    (start, 2 * q + 1, (zero, g_, -gamma_, zero)),
                    (end, 2 * q, (cosh, g_ * shc, -gamma_ * shc, g_ * cosh)),
                    (end, 2 * q + 1, (P_ * shc, g_ * cosh, -gamma_ * cosh, g_ * P_ * shc)),
                )
                for target, column, rows in forms:
                    target[(slice(None), column) + at] = np.stack(rows)
    to_global = np.moveaxis(solution.to_global, -1, 0)[:, None]  # on the rows
    start *= to_global
    end *= to_global
    series = solution.series
    if series.any():
        # Series columns are the local state at xi = 0 made global: the identity at
        # xi = 0, D S D^-1 at xi = 1 with D the local-to-global diagonal.
        srow, scol = np.nonzero(series)  # the entries in series form
        scale = solution.to_global[srow, scol]
        start[(slice(None), slice(None), srow, scol)] = np.eye(4)[..., None]
        states = series_states(
            gamma[srow, scol], phi[srow, scol], solution.delta[srow, scol], np.ones(srow.size)
        )
        states = states * scale[:, :, None] / scale[:, None, :]
        end[(slice(None), slice(None), srow, scol)] = np.moveaxis(states, 0, -1)
    return start, end


def _shc(z: np.ndarray) -> np.ndarray:
    """``sinh(z) / z``, accurate near ``z = 0``."""
    z2 = z * z
    tiny = np.abs(z) < 0.1
    safe = np.where(tiny, 1.0, z)
    series = 1.0 + z2 / 6.0 * (1.0 + z2 / 20.0 * (1.0 + z2 / 42.0 * (1.0 + z2 / 72.0)))
    with np.errstate(over="ignore", invalid="ignore"):
        direct = np.sinh(safe) / safe
    return np.where(tiny, series, direct)


def _pair_columns(
    lam: np.ndarray,
    P: np.ndarray,
    gamma: np.ndarray,
    shear: np.ndarray,
    xi: np.ndarray,
    exponential: np.ndarray,
) -> np.ndarray:
    """The two local states of one root pair at ``xi``: shape (..., 4, 2).

    ``shear`` is ``gamma * phi``.
    """
    g = P + shear
    # cosh/sinh form: "c" has W = cosh(lam xi), "s" has W = lam sinh(lam xi).
    with np.errstate(over="ignore", invalid="ignore"):
        ch = np.cosh(lam * xi)
    # (Where the bounded exponentials are used, this form may overflow: it is not taken.)
    with np.errstate(over="ignore", invalid="ignore"):
        sh = xi * _shc(lam * xi)
        c_type = np.stack([ch, g * sh, -gamma * sh, g * ch], axis=-1)
        s_type = np.stack([P * sh, g * ch, -gamma * ch, g * P * sh], axis=-1)
    # Bounded exponentials: v(lambda) = [lambda, g, -gamma, lambda g].
    minus = np.stack([-lam, g, -gamma, -lam * g], axis=-1)
    plus = np.stack([lam, g, -gamma, lam * g], axis=-1)
    with np.errstate(over="ignore", invalid="ignore"):
        minus = minus * np.exp(-lam * xi)[..., None]
        plus = plus * np.exp(lam * (xi - 1.0))[..., None]
    use = exponential[..., None]
    first = np.where(use, minus, c_type)
    second = np.where(use, plus, s_type)
    return np.stack([first, second], axis=-1)


def series_states(
    gamma: np.ndarray, phi: np.ndarray, delta: np.ndarray, xi: np.ndarray
) -> np.ndarray:
    """``expm(xi L A)`` in local variables from the series of its 2x2 blocks: (..., 4, 4).

    ``(xi L A)^2`` is block diagonal, ``[[-gamma phi, 1], [gamma, -delta]]`` on ``(W, M)``
    and ``[[-delta, -1], [-gamma, -gamma phi]]`` on ``(Psi, Q)`` (times ``xi^2``), so
    ``expm(xi L A) = cosh_series(Z) + xi L A sinh_series(Z)`` with
    ``cosh_series(Z) = sum Z^k / (2k)!`` and ``sinh_series(Z) = sum Z^k / (2k + 1)!``.
    The 2x2 products are written out so that they run on whole arrays.
    """
    shear = gamma * phi
    x2 = xi * xi
    one = np.ones_like(gamma)
    # Both blocks side by side on a new last axis: entries z11, z12, z21, z22.
    z11 = np.stack([-shear, -delta], axis=-1) * x2[..., None]
    z12 = np.stack([one, -one], axis=-1) * x2[..., None]
    z21 = np.stack([gamma, -gamma], axis=-1) * x2[..., None]
    z22 = np.stack([-delta, -shear], axis=-1) * x2[..., None]

    # Enough terms for the largest block in this batch: |Z|^K / (2K)! < 1e-17.
    size = 2.0 * max(float(np.abs(z).max()) for z in (z11, z12, z21, z22)) if z11.size else 0.0
    terms, bound = 1, size / 2.0
    while bound > 1e-17 and terms < SERIES_TERMS:
        terms += 1
        bound *= size / ((2 * terms - 1) * (2 * terms))
    # Horner for both series at once, on a leading axis (cosh, sinh):
    # T = I + Z T / ((2k + first - 1)(2k + first)), first = 0 (cosh) or 1 (sinh).
    shape = (2,) + z11.shape
    t11, t12 = np.ones(shape, dtype=complex), np.zeros(shape, dtype=complex)
    t21, t22 = np.zeros(shape, dtype=complex), np.ones(shape, dtype=complex)
    extra = (1,) * z11.ndim
    for k in range(terms, 0, -1):
        f = np.array([1.0 / ((2 * k - 1) * (2 * k)), 1.0 / ((2 * k) * (2 * k + 1))])
        f = f.reshape((2,) + extra)
        t11, t12, t21, t22 = (
            1.0 + f * (z11 * t11 + z12 * t21),
            f * (z11 * t12 + z12 * t22),
            f * (z21 * t11 + z22 * t21),
            1.0 + f * (z21 * t12 + z22 * t22),
        )
    c11, c12, c21, c22 = t11[0], t12[0], t21[0], t22[0]
    s11, s12, s21, s22 = t11[1], t12[1], t21[1], t22[1]
    out = np.zeros(gamma.shape + (4, 4), dtype=complex)
    # cosh part: (W, M) block on indices (0, 3), (Psi, Q) block on (1, 2).
    out[..., 0, 0], out[..., 0, 3] = c11[..., 0], c12[..., 0]
    out[..., 3, 0], out[..., 3, 3] = c21[..., 0], c22[..., 0]
    out[..., 1, 1], out[..., 1, 2] = c11[..., 1], c12[..., 1]
    out[..., 2, 1], out[..., 2, 2] = c21[..., 1], c22[..., 1]
    # xi L A times the sinh part. (W, M) -> (Psi, Q) is [[0, 1], [-gamma, 0]]:
    out[..., 1, 0] = xi * s21[..., 0]
    out[..., 1, 3] = xi * s22[..., 0]
    out[..., 2, 0] = -xi * gamma * s11[..., 0]
    out[..., 2, 3] = -xi * gamma * s12[..., 0]
    # (Psi, Q) -> (W, M) is [[1, phi], [-delta, -1]]:
    out[..., 0, 1] = xi * (s11[..., 1] + phi * s21[..., 1])
    out[..., 0, 2] = xi * (s12[..., 1] + phi * s22[..., 1])
    out[..., 3, 1] = xi * (-delta * s11[..., 1] - s21[..., 1])
    out[..., 3, 2] = xi * (-delta * s12[..., 1] - s22[..., 1])
    return out


def _local_states(solution: FieldSolution, xi: np.ndarray, fields: np.ndarray) -> np.ndarray:
    """Basis states in each field's local variables: shape (N, len(fields), 4, 4)."""
    lam = solution.lam[:, fields]
    P = solution.P[:, fields]
    gamma = solution.gamma[:, fields]
    delta = solution.delta[:, fields]
    phi = np.broadcast_to(solution.phi[fields], gamma.shape)
    xi_b = np.broadcast_to(xi, gamma.shape)
    exponential = solution.exponential[:, fields]
    shear = gamma * phi
    columns = [
        _pair_columns(
            lam[..., q],
            P[..., q],
            gamma,
            shear,
            xi_b,
            exponential[..., q],
        )
        for q in range(2)
    ]
    states = np.concatenate(columns, axis=-1)
    series = solution.series[:, fields]
    if series.any():
        rows, cols = np.nonzero(series)
        states = states.copy()
        states[rows, cols] = series_states(
            gamma[rows, cols], phi[rows, cols], delta[rows, cols], xi_b[rows, cols]
        )
    return states


def _global_states(solution: FieldSolution, xi: np.ndarray, fields: np.ndarray) -> np.ndarray:
    """Basis states in the global dimensionless variables, before column scaling."""
    local = _local_states(solution, xi, fields)
    to_global = solution.to_global[:, fields]
    scaled = local * to_global[..., None]
    # Series columns are the local state at xi = 0: make them the global one.
    series = solution.series[:, fields]
    back = np.where(series[..., None], 1.0 / to_global, 1.0)
    return scaled * back[..., None, :]


def basis_displacements(solution: FieldSolution, xi: np.ndarray, fields: np.ndarray) -> np.ndarray:
    """The displacement row ``W`` of :func:`basis_states`: shape (N, K, 4).

    The same numbers as ``basis_states(solution, xi, fields)[..., 0, :]`` for a
    quarter of the work (the mode directions need the orbits alone).
    """
    fields = np.asarray(fields, dtype=int)
    xi = np.asarray(xi, dtype=float)[:, None]  # (K, 1): against the root pairs
    lam = solution.lam[:, fields]
    z = lam * xi
    use = solution.exponential[:, fields]
    cosh_form = ~use
    # W of the two columns of each root pair (:func:`_pair_columns`), each form
    # computed only where it is taken: cosh(lam xi) and P xi shc(lam xi) = lam
    # sinh(lam xi); the bounded exponentials -lam exp(-lam xi), lam exp(lam (xi - 1)).
    first = np.empty(z.shape, dtype=complex)
    second = np.empty(z.shape, dtype=complex)
    with np.errstate(over="ignore", invalid="ignore"):
        np.cosh(z, out=first, where=cosh_form)
        np.sinh(z, out=second, where=cosh_form)
        np.exp(-z, out=first, where=use)
        np.exp(lam * (xi - 1.0), out=second, where=use)
    np.multiply(first, -lam, out=first, where=use)
    np.multiply(second, lam, out=second)
    local = np.stack([first, second], axis=-1).reshape(z.shape[:-1] + (4,))
    series = solution.series[:, fields]
    if series.any():
        rows, cols = np.nonzero(series)
        gamma = solution.gamma[:, fields]
        phi = np.broadcast_to(solution.phi[fields], gamma.shape)
        xi_b = np.broadcast_to(xi[:, 0], gamma.shape)
        delta = solution.delta[:, fields]
        local[rows, cols] = series_states(
            gamma[rows, cols], phi[rows, cols], delta[rows, cols], xi_b[rows, cols]
        )[..., 0, :]
    to_global = solution.to_global[:, fields]
    back = np.where(series[..., None], 1.0 / to_global, 1.0)
    return local * to_global[..., :1] * back * solution.column_scale[:, fields]


def basis_states(solution: FieldSolution, xi: np.ndarray, fields: np.ndarray) -> np.ndarray:
    """Global dimensionless states of the four basis solutions.

    Parameters
    ----------
    solution : FieldSolution
        From :func:`field_solution`.
    xi : array_like, shape (K,)
        Local positions ``x / L`` in ``[0, 1]`` within each field.
    fields : array_like of int, shape (K,)
        Which field each position is in.

    Returns
    -------
    ndarray of complex, shape (N, K, 4, 4)
        ``X[i, k, :, m]`` is the state of basis solution ``m`` of field
        ``fields[k]`` at ``xi[k]``, frequency point ``i``.
    """
    fields = np.asarray(fields, dtype=int)
    xi = np.asarray(xi, dtype=float)
    states = _global_states(solution, xi, fields)
    return states * solution.column_scale[:, fields][..., None, :]
