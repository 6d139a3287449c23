"""Whirl eigenvalues of the finite-element model (the quadratic eigenproblem).

``D(omega, Omega) u = 0`` with ``D = K + j omega C - omega^2 M + Omega omega Gp``
(:mod:`rotorbeam.fem`) is solved in first order (the companion form), on the lowest
undamped modes of the model (pseudo-modal, when only the lowest roots are asked for)
or by ARPACK for large models; the doubled form of anisotropic supports is always
solved dense, its roots classified from their eigenvectors
(:func:`rotorbeam.fem.eigen.classify`). The synchronous critical speeds and their
counts are in :mod:`rotorbeam.fem.eigen`.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.fem.assembly import FEModel
from rotorbeam.fem.eigen import (
    OVERDAMPED_TOLERANCE,
    WhirlEigenvalues,
    as_csc,
    classify,
    is_hermitian,
    start_vector,
)

__all__ = ["whirl_eigenvalues"]

#: Models with more free unknowns than this use sparse eigen-solvers for the lowest
#: whirl eigenvalues when only those are asked for (dense complex ones cost (2n)^3:
#: measured 32 ms dense against 10 ms sparse at 122 unknowns, even near 80).
SPARSE_DOF = 80


def _companion(m_t: np.ndarray, c_t: np.ndarray, mu0: float) -> np.ndarray:
    """``[[0, mu0 I], [-m_t / mu0, -c_t]]``: ``(mu^2 I + mu c_t + m_t) q = 0`` in first
    order, its second half scaled by ``mu0`` (about the largest ``|mu|``) so that both
    halves are of one size."""
    n = m_t.shape[0]
    return np.block([[np.zeros((n, n)), mu0 * np.eye(n)], [-m_t / mu0, -c_t]])


def _companion_roots(
    K: np.ndarray, damping: np.ndarray, M: np.ndarray, *, vectors: bool
) -> tuple[np.ndarray, np.ndarray | None]:
    """Roots ``s`` of ``(K + s damping + s^2 M) u = 0``, and the vectors ``u`` (columns).

    With ``mu = 1 / s`` the lowest modes are the largest ``|mu|`` and come out to full
    relative accuracy. For a Hermitian positive definite ``K = R^H R`` the problem is
    made congruent (``u = R^-1 q``): ``(mu^2 I + mu Ct + Mt) q = 0``,
    ``Ct = R^-H damping R^-1``, ``Mt = R^-H M R^-1``; otherwise (cross-coupled
    supports: ``K`` not Hermitian) ``(mu^2 I + mu K^-1 damping + K^-1 M) u = 0``.
    """
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    n = K.shape[0]
    R = None
    if is_hermitian(K):
        try:
            R = scipy.linalg.cholesky(K, lower=False)
        except np.linalg.LinAlgError:
            R = None
    if R is not None:

        def congruent(matrix: np.ndarray) -> np.ndarray:
            left = scipy.linalg.solve_triangular(R, matrix, trans="C", lower=False)
            return scipy.linalg.solve_triangular(R, left.conj().T, trans="C", lower=False).conj().T

        m_t = congruent(M)
        c_t = congruent(damping)
    else:
        try:
            lu = scipy.linalg.lu_factor(K)
        except (np.linalg.LinAlgError, ValueError):
            raise RotorbeamError("the stiffness matrix is singular") from None
        m_t = scipy.linalg.lu_solve(lu, M)
        c_t = scipy.linalg.lu_solve(lu, damping)
    mu0 = math.sqrt(max(np.linalg.norm(m_t, 2), np.finfo(float).tiny))
    A = _companion(m_t, c_t, mu0)
    if vectors:
        mu, z = scipy.linalg.eig(A)
        u = z[:n]
        if R is not None:
            u = scipy.linalg.solve_triangular(R, u, lower=False)
    else:
        mu, u = scipy.linalg.eigvals(A), None
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1.0 / mu
    return s, u


#: Largest model whose undamped modes are all computed for a pseudo-modal reduction.
DENSE_MODES = 80


def _pseudo_modal_roots(
    K: np.ndarray, damping: np.ndarray, M: np.ndarray, modes: int
) -> np.ndarray | None:
    """Roots ``s`` of ``(K + s damping + s^2 M) u = 0`` projected on the ``modes``
    lowest undamped modes (``Phi^T M Phi = I``, ``Phi^T K Phi = diag(w^2)``); None
    unless ``K`` and ``M`` are real symmetric and positive definite."""
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    if np.iscomplexobj(K) or np.iscomplexobj(M) or not (is_hermitian(K) and is_hermitian(M)):
        return None
    try:
        # (All modes of a small model: LAPACK's divide and conquer is faster than its
        # subset solver up to about 100 unknowns, measured 0.23 against 0.34 ms for 16
        # modes of 48 unknowns, 1.0 against 0.9 ms at 100.)
        subset = None if K.shape[0] <= DENSE_MODES else [0, modes - 1]
        squares, phi = scipy.linalg.eigh(K, M, subset_by_index=subset, check_finite=False)
    except np.linalg.LinAlgError:
        return None
    squares, phi = squares[:modes], phi[:, :modes]
    if squares[0] <= 0.0:
        return None
    # The companion form of _companion_roots with K = diag(w^2) and M = I, whose
    # Cholesky factor is diag(w): Ct = W^-1 (Phi^T damping Phi) W^-1, Mt = W^-2.
    w = np.sqrt(squares)
    c_t = (phi.T @ damping @ phi) / np.outer(w, w)
    A = _companion(np.diag(1.0 / squares), c_t, 1.0 / w[0])  # (|Mt| = 1 / w_1^2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 / scipy.linalg.eigvals(A, check_finite=False)


def _sorted(result: WhirlEigenvalues) -> WhirlEigenvalues:
    over = result.overdamped
    order = np.lexsort(
        (result.omega.real, np.where(over, np.abs(result.s), result.frequency), over)
    )
    return result.select(order)


def _doubled_result(model: FEModel, spin: float, s: np.ndarray, u: np.ndarray) -> WhirlEigenvalues:
    """Keep each pair ``omega, -conj(omega)`` once (``Re omega = Im s > 0``, and the
    overdamped roots) and classify it by its eigenvector."""
    over = np.abs(s.imag) <= OVERDAMPED_TOLERANCE * np.abs(s)
    keep = np.isfinite(s) & ((s.imag > 0.0) | over)
    s, u = s[keep], u[:, keep]
    direction, share = classify(model, u.T)
    return _sorted(
        WhirlEigenvalues(speed=spin, s=s, direction=direction, forward_share=share, doubled=True)
    )


@single_blas_thread
def whirl_eigenvalues(
    model: FEModel,
    spin: float,
    *,
    up_to: float | None = None,
    count: int | None = None,
    doubled: bool | None = None,
    modes: int | None = None,
) -> WhirlEigenvalues:
    """Complex whirl eigenvalues at one spin speed, from a companion linearization.

    Solves ``(K + s (C - j Omega G) + s^2 M) u = 0`` (``D(omega, Omega)`` with
    ``omega = -j s``, the supports at ``Omega``) as the ``2 n`` generalized
    eigenproblem

        [[0, I], [-K, -(C - j Omega G)]] z = s [[I, 0], [0, M]] z,   z = [u, s u],

    ``n = ndof`` for an isotropic model, ``2 ndof`` (the doubled form over
    ``[u_A, u_B]``) for an anisotropic one.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    spin : float
        Spin speed ``Omega``, rad/s.
    up_to : float, optional
        Only the eigenvalues with ``|s|`` up to this are needed, 1/s: a model of more
        than :data:`SPARSE_DOF` unknowns then uses a sparse shift-invert (ARPACK)
        solver around ``s = 0``, whose cost grows linearly with the model's size
        (single form only: the doubled form is always solved dense).
    count : int, optional
        Likewise, only about the ``count`` lowest of each direction are needed.
    doubled : bool or None
        Solve the doubled form (``True``, also for an isotropic model: the same
        roots, each once, classified by eigenvector) or the single form (``False``,
        isotropic models only); ``None`` for the doubled form exactly when the model
        is anisotropic.
    modes : int, optional
        Pseudo-modal reduction (single form with real symmetric ``K`` and ``M``
        only; otherwise ignored): the problem is projected on the ``modes`` lowest
        undamped, non-rotating modes ``K phi = w^2 M phi`` (supports at ``spin``;
        ``C - j Omega G`` becomes a full ``modes x modes`` matrix) and solved dense,
        giving ``2 modes`` eigenvalues that approximate the model's lowest ones (on
        the paper rotor's 48-unknown model, 24 modes keep the 4 + 4 lowest roots and
        all up to 2 times higher within 1e-4, relative). For seeds: far cheaper than
        the full ``2 ndof`` problem (docs/theory.md section 9).

    Returns
    -------
    WhirlEigenvalues
        Isotropic model: all ``2 ndof`` eigenvalues (or at least all with
        ``|s| <= up_to``), forward and backward by the sign of ``Re omega``.
        Anisotropic model: the ``2 ndof`` roots with ``Re omega > 0`` (one of each
        pair ``omega``, ``-conj(omega)``, plus the overdamped ones), with
        :attr:`~WhirlEigenvalues.direction` and
        :attr:`~WhirlEigenvalues.forward_share` from the eigenvectors. Sorted (see
        :class:`WhirlEigenvalues`).
    """
    spin = float(spin)
    if not math.isfinite(spin):
        raise field_error("spin", "must be a finite number (in rad/s)", value=spin)
    if doubled is None:
        doubled = not model.isotropic
    elif not doubled and not model.isotropic:
        raise RotorbeamError("an anisotropic model has only the doubled form (doubled=True)")
    doubled = bool(doubled)
    K, C, M, G = (a[0] for a in model.matrices(spin, doubled=doubled))
    if not doubled:
        # Exactly real for real supports: the same arithmetic as a real model.
        K, C, M = (a.real if not a.imag.any() else a for a in (K, C, M))
        G = G.real
    damping = C - 1j * spin * G
    n = K.shape[0]
    if modes is not None:
        if isinstance(modes, bool) or not isinstance(modes, int | np.integer) or modes < 1:
            raise field_error("modes", "must be an integer >= 1 or None", value=modes)
        if not doubled and modes < n:
            s = _pseudo_modal_roots(K, damping, M, int(modes))
            if s is not None:
                return _sorted(WhirlEigenvalues(speed=spin, s=s))
    # The sparse path is for the single form only: on the doubled form it was seen
    # to return wrong roots (not investigated yet), so that is always dense.
    if (up_to is not None or count is not None) and n > SPARSE_DOF and not doubled:
        sparse = _sparse_whirl(model, spin, K, damping, M, up_to, count, doubled)
        if sparse is not None:
            return sparse
    s, u = _companion_roots(K, damping, M, vectors=doubled)
    if doubled:
        assert u is not None  # (asked for with the doubled form)
        return _doubled_result(model, spin, s, u)
    return _sorted(WhirlEigenvalues(speed=spin, s=s))


def _sparse_whirl(
    model: FEModel,
    spin: float,
    K: np.ndarray,
    damping: np.ndarray,
    M: np.ndarray,
    up_to: float | None,
    count: int | None,
    doubled: bool,
) -> WhirlEigenvalues | None:
    """The whirl eigenvalues nearest ``s = 0`` by shift-invert ARPACK: all up to
    ``|s| = up_to``, or enough for ``count`` oscillating roots of each direction.
    None where ARPACK fails (the caller then takes the dense solution)."""
    from scipy.sparse import bmat, identity
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigs

    n = K.shape[0]
    eye = identity(n, format="csc")
    A = bmat([[None, eye], [-as_csc(K), -as_csc(damping)]], format="csc")
    B = bmat([[eye, None], [None, as_csc(M)]], format="csc")
    wanted = 0 if count is None else count  # (count is given when up_to is not)
    k = 24 if up_to is not None else 4 * wanted + 8
    while True:
        k = min(k, 2 * n - 2)
        try:
            found = eigs(
                A, k=k, M=B, sigma=0.0, v0=start_vector(2 * n), return_eigenvectors=doubled
            )
        except (ArpackNoConvergence, ArpackError):
            return None
        s, z = found if doubled else (found, None)
        if not np.all(np.isfinite(s)):
            return None
        if doubled:
            assert z is not None  # (asked for with the doubled form)
            result = _doubled_result(model, spin, s, z[:n])
        else:
            result = WhirlEigenvalues(speed=spin, s=s)
        if k >= 2 * n - 2:
            break
        if up_to is not None:
            if np.abs(s).max() > up_to:
                break
        else:
            oscillating = result.omega[~result.overdamped]
            if doubled:
                # Each pair once: count roots of either direction, two per mode.
                enough = oscillating.size > 2 * wanted
            else:
                sides = (oscillating.real > 0).sum(), (oscillating.real <= 0).sum()
                enough = min(sides) > wanted
            if enough:
                break
        k *= 2
    return _sorted(result)
