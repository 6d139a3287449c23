"""Whirl eigenvalues, synchronous critical speeds and their counts (finite elements).

See :mod:`rotorbeam.fem` for the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.fem.assembly import Direction, FEModel, _direction

__all__ = [
    "WhirlEigenvalues",
    "count_critical_speeds_below",
    "synchronous_critical_speeds",
    "whirl_eigenvalues",
]

#: Eigenvalues ``nu = 1 / Omega^2`` of the critical-speed pencil below this
#: fraction of the largest ``|nu|`` are round-off, not critical speeds.
NU_TOLERANCE = 64.0 * np.finfo(float).eps
#: A whirl eigenvalue with ``|Im s| <= OVERDAMPED_TOLERANCE |s|`` is real (overdamped).
OVERDAMPED_TOLERANCE = 1e-9
#: Models with more free unknowns than this use sparse eigen-solvers for the lowest
#: whirl eigenvalues when only those are asked for (dense complex ones cost (2n)^3:
#: measured 32 ms dense against 10 ms sparse at 122 unknowns, even near 80).
SPARSE_DOF = 80
#: Likewise for the synchronous critical speeds (a real symmetric pencil, whose dense
#: solution is cheap up to here; ARPACK on the indefinite pencil can fail to converge
#: and is then replaced by the dense solution).
SPARSE_SYMMETRIC_DOF = 1500


@dataclass(frozen=True)
class WhirlEigenvalues:
    """Complex whirl eigenvalues of a rotor at one spin speed.

    ``s`` solves ``det(K + s (C - j Omega Gp) + s^2 M) = 0``; the whirl frequency is
    ``omega = -j s`` (motion ``exp(s t) = exp(j omega t)``), forward for
    ``Re omega > 0`` and backward for ``Re omega < 0``. Sorted with the oscillating
    eigenvalues first, by ascending damped natural frequency ``|Re omega|`` (for a
    tie backward before forward), then the overdamped (real ``s``) ones by ``|s|``.

    Attributes
    ----------
    spin : float
        Spin speed ``Omega``, rad/s.
    s : ndarray of complex, shape (n,)
        Eigenvalues, rad/s.
    """

    spin: float
    s: np.ndarray

    @property
    def omega(self) -> np.ndarray:
        """Complex whirl frequency ``omega = -j s``, rad/s."""
        return -1j * self.s

    @property
    def overdamped(self) -> np.ndarray:
        """True for a (numerically) real ``s``: an overdamped, non-oscillating motion."""
        return np.abs(self.s.imag) <= OVERDAMPED_TOLERANCE * np.abs(self.s)

    @property
    def natural_frequency(self) -> np.ndarray:
        """Damped natural frequency ``|Re omega| = |Im s|``, rad/s (0 when overdamped)."""
        return np.where(self.overdamped, 0.0, np.abs(self.s.imag))

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratio ``-Re(s) / |s|`` (negative: unstable)."""
        size = np.abs(self.s)
        safe = np.where(size > 0.0, size, 1.0)
        return np.where(size > 0.0, -self.s.real / safe, 0.0)

    @property
    def log_decrement(self) -> np.ndarray:
        """Logarithmic decrement ``-2 pi Re(s) / |Im(s)|`` (``+-inf`` when overdamped)."""
        over = self.overdamped
        out = np.empty(self.s.shape)
        s = self.s[~over]
        out[~over] = -2.0 * np.pi * s.real / np.abs(s.imag)
        decaying = self.s[over].real < 0
        out[over] = np.where(decaying, np.inf, np.where(self.s[over].real > 0, -np.inf, 0.0))
        return out

    @property
    def is_forward(self) -> np.ndarray:
        """True for forward whirl (``Re omega > 0``, not overdamped)."""
        return (self.omega.real > 0.0) & ~self.overdamped

    @property
    def is_backward(self) -> np.ndarray:
        """True for backward whirl (``Re omega < 0``, not overdamped)."""
        return (self.omega.real < 0.0) & ~self.overdamped

    def forward(self) -> WhirlEigenvalues:
        """The forward-whirl eigenvalues only, in the same order."""
        return WhirlEigenvalues(spin=self.spin, s=self.s[self.is_forward])

    def backward(self) -> WhirlEigenvalues:
        """The backward-whirl eigenvalues only, in the same order."""
        return WhirlEigenvalues(spin=self.spin, s=self.s[self.is_backward])


def _effective_mass(model: FEModel, direction: str) -> np.ndarray:
    return model.M - model.Gp if direction == "forward" else model.M + model.Gp


def _sparse(matrix: np.ndarray):
    from scipy.sparse import csc_matrix

    return csc_matrix(matrix)


@single_blas_thread
def synchronous_critical_speeds(
    model: FEModel,
    *,
    direction: Direction = "forward",
    up_to: float | None = None,
    count: int | None = None,
) -> np.ndarray:
    """Synchronous critical speeds of the undamped model.

    Forward (``omega = +Omega``): ``det(K - Omega^2 (M - Gp)) = 0``; backward
    (``omega = -Omega``): ``det(K - Omega^2 (M + Gp)) = 0``. Damping is ignored.
    Solved as the symmetric pencil ``(M_eff - nu K) v = 0`` with ``K`` positive
    definite and ``nu = 1 / Omega^2``; ``M - Gp`` may be indefinite (a disk with
    ``J_p > J_d`` has no forward critical speed of its conical mode): only
    ``nu > 0`` gives a critical speed.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    direction : {"forward", "backward"}
        Synchronous whirl direction.
    up_to : float, optional
        Only the critical speeds up to this one are needed, rad/s: a model of more
        than :data:`SPARSE_DOF` unknowns then uses a sparse (ARPACK) solver for the
        lowest eigenvalues, whose cost grows linearly with the model's size.
    count : int, optional
        Likewise, only the lowest ``count`` are needed.

    Returns
    -------
    ndarray, shape (n,)
        Critical speeds ``Omega``, rad/s, ascending (all of them, or at least all
        up to ``up_to`` or the lowest ``count``). Eigenvalues ``nu`` below
        :data:`NU_TOLERANCE` times the largest ``|nu|`` are round-off and dropped.
    """
    m_eff = _effective_mass(model, _direction(direction))
    if (up_to is not None or count is not None) and model.n_dof > SPARSE_SYMMETRIC_DOF:
        speeds = _sparse_critical_speeds(model, m_eff, up_to, count)
        if speeds is not None:
            return speeds
    try:
        nu = scipy.linalg.eigh(m_eff, model.K, eigvals_only=True)
    except np.linalg.LinAlgError:
        raise RotorbeamError("the stiffness matrix is not positive definite") from None
    if nu.size == 0:
        return nu
    keep = nu > NU_TOLERANCE * np.max(np.abs(nu))
    return np.sort(1.0 / np.sqrt(nu[keep]))


@single_blas_thread
def count_critical_speeds_below(
    model: FEModel, speed: float, *, direction: Direction = "forward"
) -> int:
    """Number of synchronous critical speeds below ``speed``, by Sylvester's law of inertia.

    The count is the number of negative eigenvalues of ``K - speed^2 M_eff``
    (``M_eff = M - Gp`` forward, ``M + Gp`` backward), read from the block-diagonal
    factor of its ``L D L^T`` factorisation.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    speed : float
        Spin speed, rad/s (not itself a critical speed).
    direction : {"forward", "backward"}
        Synchronous whirl direction.

    Returns
    -------
    int
    """
    m_eff = _effective_mass(model, _direction(direction))
    speed = float(speed)
    if not math.isfinite(speed):
        raise field_error("speed", "must be a finite number (in rad/s)", value=speed)
    _, d, _ = scipy.linalg.ldl(model.K - speed**2 * m_eff, lower=True, hermitian=True)
    return int(np.sum(np.linalg.eigvalsh(d) < 0.0))


@single_blas_thread
def whirl_eigenvalues(
    model: FEModel, spin: float, *, up_to: float | None = None, count: int | None = None
) -> WhirlEigenvalues:
    """Complex whirl eigenvalues at one spin speed, from a companion linearization.

    Solves ``(K + s (C - j Omega Gp) + s^2 M) u = 0`` (``D(omega, Omega)`` with
    ``omega = -j s``) as the ``2 ndof`` generalized eigenproblem

        [[0, I], [-K, -(C - j Omega Gp)]] z = s [[I, 0], [0, M]] z,   z = [u, s u].

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    spin : float
        Spin speed ``Omega``, rad/s.
    up_to : float, optional
        Only the eigenvalues with ``|s|`` up to this are needed, 1/s: a model of more
        than :data:`SPARSE_DOF` unknowns then uses a sparse shift-invert (ARPACK)
        solver around ``s = 0``, whose cost grows linearly with the model's size.
    count : int, optional
        Likewise, only about the ``count`` lowest of each direction are needed.

    Returns
    -------
    WhirlEigenvalues
        All ``2 ndof`` eigenvalues (or at least all with ``|s| <= up_to``), sorted
        (see :class:`WhirlEigenvalues`).
    """
    spin = float(spin)
    if not math.isfinite(spin):
        raise field_error("spin", "must be a finite number (in rad/s)", value=spin)
    n = model.n_dof
    if (up_to is not None or count is not None) and n > SPARSE_DOF:
        sparse = _sparse_whirl(model, spin, up_to, count)
        if sparse is not None:
            return sparse
    # K = R^T R; with u = R^-1 q and mu = 1 / s the problem becomes
    # (mu^2 I + mu Ct + Mt) q = 0, Ct = R^-T (C - j Omega Gp) R^-1, Mt = R^-T M R^-1,
    # whose largest |mu| (the lowest modes) come out to full relative accuracy.
    R = scipy.linalg.cholesky(model.K, lower=False)

    def congruent(matrix: np.ndarray) -> np.ndarray:
        left = scipy.linalg.solve_triangular(R, matrix, trans="T", lower=False)
        return scipy.linalg.solve_triangular(R, left.conj().T, trans="T", lower=False).conj().T

    m_t = congruent(model.M)
    c_t = congruent(model.C - 1j * spin * model.Gp)
    mu0 = math.sqrt(max(np.linalg.norm(m_t, 2), np.finfo(float).tiny))
    A = np.block([[np.zeros((n, n)), mu0 * np.eye(n)], [-m_t / mu0, -c_t]])
    mu = scipy.linalg.eigvals(A)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1.0 / mu
    result = WhirlEigenvalues(spin=spin, s=s)
    over = result.overdamped
    order = np.lexsort(
        (result.omega.real, np.where(over, np.abs(s), result.natural_frequency), over)
    )
    return WhirlEigenvalues(spin=spin, s=s[order])


def _start_vector(size: int) -> np.ndarray:
    """A fixed start for ARPACK (its default is random): the same model always gives
    the same eigenvalues, to the last digit."""
    return np.random.default_rng(2024).standard_normal(size) + 0.5


def _sparse_whirl(
    model: FEModel, spin: float, up_to: float | None, count: int | None
) -> WhirlEigenvalues | None:
    """The whirl eigenvalues nearest ``s = 0`` by shift-invert ARPACK: all up to
    ``|s| = up_to``, or enough for ``count`` oscillating roots of each direction.
    None where ARPACK fails (the caller then takes the dense solution)."""
    from scipy.sparse import bmat, identity
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigs

    n = model.n_dof
    eye = identity(n, format="csc")
    damping = _sparse(model.C - 1j * spin * model.Gp)
    A = bmat([[None, eye], [-_sparse(model.K), -damping]], format="csc")
    B = bmat([[eye, None], [None, _sparse(model.M)]], format="csc")
    k = 24 if up_to is not None else 4 * count + 8
    while True:
        k = min(k, 2 * n - 2)
        try:
            s = eigs(A, k=k, M=B, sigma=0.0, v0=_start_vector(2 * n), return_eigenvectors=False)
        except (ArpackNoConvergence, ArpackError):
            return None
        if not np.all(np.isfinite(s)):
            return None
        result = WhirlEigenvalues(spin=spin, s=s)
        if k >= 2 * n - 2:
            break
        if up_to is not None:
            if np.abs(s).max() > up_to:
                break
        else:
            oscillating = result.omega[~result.overdamped]
            sides = (oscillating.real > 0).sum(), (oscillating.real <= 0).sum()
            if min(sides) > count:
                break
        k *= 2
    over = result.overdamped
    order = np.lexsort(
        (result.omega.real, np.where(over, np.abs(s), result.natural_frequency), over)
    )
    return WhirlEigenvalues(spin=spin, s=s[order])


def _sparse_critical_speeds(model, m_eff, up_to, count):
    """The lowest synchronous critical speeds by ARPACK, or None where it is not sure.

    ``eigsh(M_eff, M=K, which="LA")`` (the largest ``nu = 1 / Omega^2``). Its answer is
    only taken when it converged and every eigenvalue asked for came back: otherwise
    the caller falls back to the dense solution.
    """
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigsh

    a, b = _sparse(m_eff), _sparse(model.K)
    k = 16 if count is None else 2 * count + 8
    while True:
        k = min(k, model.n_dof - 2)
        try:
            nu = eigsh(
                a,
                k=k,
                M=b,
                which="LA",
                ncv=min(model.n_dof - 1, 2 * k + 1),
                tol=1e-13,
                v0=_start_vector(model.n_dof),
                return_eigenvectors=False,
            )
        except (ArpackNoConvergence, ArpackError):
            return None
        if nu.size < k or not np.all(np.isfinite(nu)):
            return None
        speeds = np.sort(1.0 / np.sqrt(nu[nu > 0]))
        enough = speeds.size < k and speeds.size > 0  # past the last positive nu
        if up_to is not None:
            enough |= bool(speeds.size) and speeds[-1] > up_to
        elif count is not None:
            enough |= speeds.size > count
        if enough:
            return speeds
        if k >= model.n_dof - 2:
            return None
        k *= 2
