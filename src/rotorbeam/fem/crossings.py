"""Where the finite-element whirl branches cross the 1X line: seeds for the damped
critical speeds on anisotropic supports.

A damped critical speed is a spin speed ``Omega`` at which a whirl root has
``Re omega = Omega`` (the 1X line of the damped Campbell diagram, as API 684 reads
it): ``Delta(Omega + j eta, Omega) = 0``, two real unknowns. This module finds those
crossings on the finite-element model, cheaply and over the whole speed range at
once, for the exact search to refine (:mod:`rotorbeam.analysis.critical`):

1. A reduced basis (Rayleigh-Ritz): the model's lowest undamped, non-rotating modes
   with the supports' direct stiffness, plus the static deflection under a unit load
   at each support (so that the basis follows the supports as their stiffness
   changes with speed: the deflections span what a stiffer or softer support does
   to the shaft), made mass-orthonormal.
2. The doubled form (``[u_A, u_B]``, docs/theory.md section 8) projected on that
   basis at every spin speed of a grid, the supports evaluated at each (their tables
   once, vectorised), and solved as a companion eigenproblem: ``4 m`` roots per
   speed for ``m`` basis vectors, against ``4 ndof`` for the full model.
3. The roots of neighbouring speeds paired (least total distance), and each pair
   whose ``Re omega - Omega`` changes sign holds a crossing: its interval is cut
   finer and searched again (:data:`NARROWING` times), then interpolated linearly.
   Branches of close roots (two journals' nearly equal modes) stay apart because
   all roots are paired together, never each on its own.

The seeds are approximate (the mesh, the reduction, the grid); the exact
characteristic function decides. Models with pedestals or magnetic bearings (extra
unknowns) are not reduced here: :func:`synchronous_crossings` returns ``None``.
"""

from __future__ import annotations

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.fem.assembly import FEModel

__all__ = [
    "CROSSING_GRID",
    "real_form",
    "reduced_basis",
    "reduced_whirl_roots",
    "synchronous_crossings",
    "whirl_roots",
]

#: Spin speeds of the grid on which the branches are followed (0 to the top).
CROSSING_GRID = 49

#: Modes kept beyond those below the top speed (the reduction's margin).
EXTRA_MODES = 8

#: Times an interval holding a crossing is cut into :data:`SUBDIVISION` and searched
#: again before the crossing is interpolated linearly.
NARROWING = 2
SUBDIVISION = 8

#: A root with ``|Re omega|`` below this share of ``|omega|`` is overdamped (no whirl).
OVERDAMPED = 1e-6


def reduced_basis(
    model: FEModel,
    top: float,
    reference_spin: float,
    *,
    reach: float = 2.0,
    extra: int = EXTRA_MODES,
) -> np.ndarray:
    """Mass-orthonormal basis ``Phi`` (``ndof x m``, real) for the reduced model.

    The lowest undamped, non-rotating modes of the single form with the supports'
    direct stiffness and mass at ``reference_spin`` (their real parts), as many as
    lie below three times ``top`` (rad/s) plus :data:`EXTRA_MODES`, and the static
    deflection under a unit force at every supported degree of freedom, together
    orthonormalised with respect to the mass (``Phi^T M Phi = I``).
    """
    import scipy.linalg  # (imported on use, as in fem.eigen: half of importing rotorbeam)

    terms = model.support_terms(np.array([reference_spin]))
    d = model.support_dof
    K = np.array(model.K, dtype=float)
    M = np.array(model.M, dtype=float)
    K[d, d] += terms.kd[0].real
    M[d, d] += terms.md[0].real
    n = K.shape[0]
    squares, phi = scipy.linalg.eigh(K, M, check_finite=False)
    keep = int(np.sum(squares <= (reach * top) ** 2)) + extra
    phi = phi[:, : min(n, max(keep, 1))]
    if d.size:
        unit = np.zeros((n, d.size))
        unit[d, np.arange(d.size)] = 1.0
        # (Adding the next Krylov vectors K^-1 M v was tried: it brought spurious
        # crossings, not accuracy.)
        static = scipy.linalg.solve(K, unit, assume_a="sym", check_finite=False)
        phi = np.column_stack([phi, static])
    # Rayleigh-Ritz on the span: an orthonormal basis of it (each column scaled to one
    # first: a deflection per newton is some 1e-9 m), then the modes there.
    q, r = np.linalg.qr(phi / np.linalg.norm(phi, axis=0))
    q = q[:, np.abs(np.diag(r)) > 1e-10 * np.abs(np.diag(r)).max()]
    _, vectors = scipy.linalg.eigh(q.T @ K @ q, q.T @ M @ q, check_finite=False)
    return q @ vectors


def _projected(basis: np.ndarray, diagonal: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``Phi_d^T diag(values) Phi_d`` for every row of ``diagonal`` (``P x n_d``)."""
    part = basis[rows]
    return np.einsum("dm,pd,dn->pmn", part, diagonal, part)


def _doubled_reduced(model: FEModel, basis: np.ndarray, spins: np.ndarray):
    """``K, C, M, G`` of the doubled form on ``basis`` at each spin speed: arrays of
    shape ``(P, 2m, 2m)`` (``P = 1`` for supports that do not depend on speed)."""
    terms = model.support_terms(spins)
    d = model.support_dof
    m = basis.shape[1]
    out = []
    parts: tuple[tuple[np.ndarray | None, np.ndarray | None, np.ndarray | None, float], ...]
    parts = (
        (model.K, terms.kd, terms.kc, 1.0),
        (None, terms.cd, terms.cc, 1.0),
        (model.M, terms.md, terms.mc, 1.0),
        (model.Gp, None, None, -1.0),
    )
    for base, direct, conjugate, sign in parts:
        P = 1 if direct is None else direct.shape[0]
        A = np.zeros((P, 2 * m, 2 * m), dtype=complex)
        if base is not None:
            shaft = basis.T @ base @ basis
            A[:, :m, :m] = shaft
            A[:, m:, m:] = sign * shaft
        if direct is not None and conjugate is not None:
            A[:, :m, :m] += _projected(basis, direct, d)
            A[:, m:, m:] += _projected(basis, direct.conj(), d)
            A[:, :m, m:] += _projected(basis, conjugate, d)
            A[:, m:, :m] += _projected(basis, conjugate.conj(), d)
        out.append(A)
    return out


def real_form(matrices: np.ndarray) -> np.ndarray:
    """The doubled form's matrices (``[u_A, u_B]``) in the real coordinates ``[Y, Z]``
    of ``w = y + j z`` (``A = Y + j Z``, ``B = Y - j Z``): ``T^-1 X T`` with
    ``T = [[I, j I], [I, -j I]]``, real for the stiffness, damping (gyroscopic moment
    included) and mass of a real rotor."""
    m = matrices.shape[-1] // 2
    a, b = matrices[..., :m, :m], matrices[..., :m, m:]
    c, d = matrices[..., m:, :m], matrices[..., m:, m:]
    top = np.concatenate([a + b + c + d, 1j * (a - b + c - d)], axis=-1)
    bottom = np.concatenate([-1j * (a + b - c - d), a - b - c + d], axis=-1)
    return 0.5 * np.concatenate([top, bottom], axis=-2).real


def whirl_roots(model: FEModel, basis: np.ndarray, spins: np.ndarray) -> np.ndarray:
    """Whirl roots ``omega`` of the reduced doubled model at each spin speed, shape
    ``(N, 4m)``: from ``(K + s (C - j Omega G) + s^2 M) u = 0``, ``omega = -j s``,
    solved in real coordinates (:func:`real_form`: a real eigenproblem, three
    times faster than the complex one)."""
    K, C, M, G = _doubled_reduced(model, basis, spins)
    K, M = (np.broadcast_to(real_form(a), (spins.size, *a.shape[1:])) for a in (K, M))
    damping = real_form(C - 1j * spins[:, None, None] * G)
    size = K.shape[1]
    # Scaled by s0 (the top of the range) so that both halves are of one size.
    s0 = max(float(spins.max()), 1.0)
    inverse_m = np.linalg.inv(M)
    companion = np.zeros((spins.size, 2 * size, 2 * size))
    companion[:, :size, size:] = np.eye(size)
    companion[:, size:, :size] = -(inverse_m @ K) / s0**2
    companion[:, size:, size:] = -(inverse_m @ damping) / s0
    s = s0 * np.linalg.eigvals(companion)
    return -1j * s


@single_blas_thread
def reduced_whirl_roots(model: FEModel, spin: float, top: float) -> np.ndarray | None:
    """Whirl roots ``omega`` of ``model`` at one spin speed (rad/s) from the reduced
    doubled model (:func:`reduced_basis` with its supports at ``spin``, the modes up to
    twice ``top``): both mirrors ``omega`` and ``-conj(omega)``, the overdamped ones
    too; ``None`` for a model with pedestals or magnetic bearings. Seeds for the exact
    search, far cheaper than the dense doubled eigen-solve (accurate to about 1e-4
    relative below ``top``: tests/fem/test_fem_crossings.py)."""
    if model.pedestal_shaft_dof.size or model.amb_dofs:
        return None
    basis = reduced_basis(model, top, float(spin))
    roots = whirl_roots(model, basis, np.array([float(spin)]))[0]
    return roots[np.isfinite(roots)]


@single_blas_thread
def synchronous_crossings(
    model: FEModel,
    top: float,
    *,
    points: int = CROSSING_GRID,
    reach: float = 2.0,
    extra: int = EXTRA_MODES,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Approximate damped critical speeds of ``model`` from 0 to ``top`` (rad/s).

    Parameters
    ----------
    model : FEModel
        The finite-element model (anisotropic or isotropic supports; the doubled form
        is used either way).
    top : float
        Highest spin speed, rad/s.
    points : int
        Spin speeds of the grid (equally spaced from 0 to ``top``).

    Returns
    -------
    (speed, eta) or None
        Spin speeds ``Omega`` of the crossings, rad/s, and ``Im omega`` there (the
        decay rate, rad/s: negative is growth), sorted by speed; ``None`` for a model
        with pedestals or magnetic bearings.
    """
    if model.pedestal_shaft_dof.size or model.amb_dofs:
        return None
    basis = reduced_basis(model, top, 0.5 * float(top), reach=reach, extra=extra)
    grids = [np.linspace(0.0, float(top), int(points))]
    for _ in range(NARROWING):
        found = _scan(model, basis, grids, top)
        # Each interval that holds a crossing, again on a finer grid of its own.
        grids = [np.linspace(grid[k], grid[k + 1], SUBDIVISION + 1) for grid, k, _, _ in found]
        grids = list({(g[0], g[-1]): g for g in grids}.values())
    found = _scan(model, basis, grids, top)
    speed, eta = [], []
    for grid, k, before, after in found:
        g0, g1 = before.real - grid[k], after.real - grid[k + 1]
        t = g0 / (g0 - g1)
        speed.append(grid[k] + t * (grid[k + 1] - grid[k]))
        eta.append(before.imag + t * (after.imag - before.imag))
    order = np.argsort(speed)
    return np.asarray(speed, dtype=float)[order], np.asarray(eta, dtype=float)[order]


def _branches(row: np.ndarray, top: float) -> np.ndarray:
    """The whirling roots (``Re omega > 0``, not overdamped) below three times ``top``."""
    whirl = np.isfinite(row) & (row.real > OVERDAMPED * np.abs(row))
    return row[whirl & (row.real < 3.0 * top)]


def _scan(model, basis, grids: list[np.ndarray], top: float) -> list:
    """The crossings of the 1X line on each grid of spin speeds: ``(grid, k, before,
    after)`` for a branch whose ``Re omega - Omega`` changes sign between ``grid[k]``
    and ``grid[k + 1]`` (its roots there), the branches followed from speed to speed
    by the pairing of least total distance. All grids' speeds are solved at once."""
    from scipy.optimize import linear_sum_assignment  # (imported on use, as scipy.linalg)

    if not grids:
        return []
    omega = whirl_roots(model, basis, np.concatenate(grids))
    out, offset = [], 0
    for grid in grids:
        rows = [_branches(row, top) for row in omega[offset : offset + grid.size]]
        offset += grid.size
        for k in range(grid.size - 1):
            last, row = rows[k], rows[k + 1]
            if not (last.size and row.size):
                continue
            i, j = linear_sum_assignment(np.abs(last[:, None] - row[None, :]))
            cross = np.sign(last[i].real - grid[k]) != np.sign(row[j].real - grid[k + 1])
            out += [(grid, k, a, b) for a, b in zip(last[i][cross], row[j][cross], strict=True)]
    return out
