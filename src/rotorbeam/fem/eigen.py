"""Whirl eigenvalues, synchronous critical speeds and their counts (finite elements).

Isotropic models (``K_c = C_c = M_c = 0`` at every support) are solved with their
``ndof`` complex unknowns: a root ``omega`` is forward for ``Re omega > 0`` and
backward for ``Re omega < 0``. Anisotropic models are solved in the doubled form
over ``[u_A, u_B]`` (docs/theory.md section 8, :mod:`rotorbeam.fem`), whose roots
come in pairs ``omega`` and ``-conj(omega)`` that describe the same motion: each
is reported once, with ``Re omega > 0``, and classified forward, backward or
mixed from its eigenvector (:func:`classify`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.fem.assembly import DIRECTIONS, Direction, FEModel, checked_direction
from rotorbeam.fem.banded import negative_eigenvalues

__all__ = [
    "CriticalSpeeds",
    "WhirlEigenvalues",
    "classified_critical_speeds",
    "classify",
    "count_critical_speeds_below",
    "synchronous_critical_speeds",
    "whirl_eigenvalues",
]

#: A classification of a root by its eigenvector: see :func:`classify`.
WhirlClass = Literal["forward", "backward", "mixed", "planar"]

#: Eigenvalues ``nu = 1 / Omega^2`` of the critical-speed pencil below this
#: fraction of the largest ``|nu|`` are round-off, not critical speeds.
NU_TOLERANCE = 64.0 * np.finfo(float).eps
#: A ``nu`` of a non-Hermitian pencil with ``|Im nu| <= NU_REAL_TOLERANCE |nu|`` is real.
NU_REAL_TOLERANCE = 1e-9
#: A whirl eigenvalue with ``|Im s| <= OVERDAMPED_TOLERANCE |s|`` is real (overdamped).
OVERDAMPED_TOLERANCE = 1e-9
#: Nodes whose whirl amplitude ``max(|A|, |B|)`` is below this fraction of the
#: mode's largest take no part in its classification (near a node of the mode the
#: sense of the orbit is round-off).
AMPLITUDE_FLOOR = 1e-3
#: An orbit with ``||A| - |B|| <= PLANAR_TOLERANCE (|A| + |B|)`` is a straight line
#: (no whirl sense): eigenvectors are accurate to ~1e-12 here, and a genuinely
#: elliptic orbit of axis ratio below 1e-6 is a straight line for any purpose.
PLANAR_TOLERANCE = 1e-6
#: Models with more free unknowns than this use sparse eigen-solvers for the lowest
#: whirl eigenvalues when only those are asked for (dense complex ones cost (2n)^3:
#: measured 32 ms dense against 10 ms sparse at 122 unknowns, even near 80).
SPARSE_DOF = 80
#: Likewise for the synchronous critical speeds (a real symmetric pencil, whose dense
#: solution is cheap up to here; ARPACK on the indefinite pencil can fail to converge
#: and is then replaced by the dense solution).
SPARSE_SYMMETRIC_DOF = 1500
#: Counts of critical speeds below a speed of models with more unknowns than this
#: come from the banded ``L D L^H`` of :func:`rotorbeam.fem.banded.negative_eigenvalues`
#: (linear in the size; the dense ``ldl`` is cubic), the dense one where that refuses.
SPARSE_COUNT_DOF = 400


def classify(model: FEModel, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Whirl direction and forward share of modes of the doubled form.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    u : array_like of complex, shape (m, 2 ndof)
        Mode shapes over ``[u_A, u_B]``: the motion is
        ``A exp(j omega t) + conj(B exp(j omega t))``.

    Returns
    -------
    direction : ndarray of str, shape (m,)
        ``"forward"`` if ``|A| > |B|`` at every node with non-negligible amplitude
        (above :data:`AMPLITUDE_FLOOR` of the largest), ``"backward"`` if
        ``|A| < |B|`` there, ``"mixed"`` if the sense of the orbit changes along the
        shaft, ``"planar"`` if every orbit is a straight line (``|A| = |B|`` within
        :data:`PLANAR_TOLERANCE`; all modes at zero spin on anisotropic supports).
    forward_share : ndarray, shape (m,)
        Share of the forward component in the shaft's kinetic energy,
        ``u_A^H M u_A / (u_A^H M u_A + u_B^H M u_B)`` (1 forward, 0 backward circular
        whirl, 0.5 a straight-line orbit).
    """
    u = np.atleast_2d(np.asarray(u, dtype=complex))
    n = model.n_dof
    if u.shape[-1] != 2 * n:
        raise RotorbeamError(f"a doubled mode shape needs {2 * n} entries, not {u.shape[-1]}")
    uA, uB = u[:, :n], u[:, n:]
    eA = np.einsum("mi,ij,mj->m", uA.conj(), model.M, uA).real
    eB = np.einsum("mi,ij,mj->m", uB.conj(), model.M, uB).real
    total = eA + eB
    share = np.where(total > 0.0, eA / np.where(total > 0.0, total, 1.0), 0.5)
    w = model.w_dof[model.w_dof >= 0]
    a, b = np.abs(uA[:, w]), np.abs(uB[:, w])
    big = np.maximum(a, b)
    counted = big > AMPLITUDE_FLOOR * big.max(axis=1, keepdims=True)
    gap = PLANAR_TOLERANCE * (a + b)
    forward = np.any(counted & (a - b > gap), axis=1)
    backward = np.any(counted & (b - a > gap), axis=1)
    direction = np.where(
        forward & backward,
        "mixed",
        np.where(forward, "forward", np.where(backward, "backward", "planar")),
    )
    return direction.astype(object).astype(str), share


@dataclass(frozen=True)
class WhirlEigenvalues:
    """Complex whirl eigenvalues of a rotor at one spin speed.

    ``s`` solves ``det(K + s (C - j Omega G) + s^2 M) = 0`` (single or doubled form,
    supports at the spin speed); the whirl frequency is ``omega = -j s`` (motion
    ``exp(s t) = exp(j omega t)``). Isotropic model: forward for ``Re omega > 0``,
    backward for ``Re omega < 0``. Doubled form (anisotropic model): only the roots
    with ``Re omega > 0`` (and the overdamped ones), each a motion
    ``A exp(j omega t) + conj(B exp(j omega t))`` classified by its eigenvector
    (:attr:`direction`). Sorted with the oscillating eigenvalues first, by ascending
    damped natural frequency ``|Re omega|`` (for a tie backward before forward), then
    the overdamped (real ``s``) ones by ``|s|``.

    Attributes
    ----------
    speed : float
        Spin speed ``Omega``, rad/s.
    s : ndarray of complex, shape (n,)
        Eigenvalues, rad/s.
    direction : ndarray of str, shape (n,)
        ``"forward"``, ``"backward"``, ``"mixed"`` or ``"planar"`` (see
        :func:`classify`); for an isotropic model from the sign of ``Re omega``
        (``"planar"`` for the overdamped roots). Computed when not given.
    forward_share : ndarray, shape (n,)
        Share of the forward component in the shaft's kinetic energy (1 or 0 for an
        isotropic model, 0.5 for its overdamped roots).
    doubled : bool
        True if the roots are those of the doubled form.
    """

    speed: float
    s: np.ndarray
    direction: np.ndarray = field(default=None)  # type: ignore[assignment]
    forward_share: np.ndarray = field(default=None)  # type: ignore[assignment]
    doubled: bool = False

    def __post_init__(self) -> None:
        s = np.asarray(self.s, dtype=complex)
        object.__setattr__(self, "s", s)
        if self.direction is None or self.forward_share is None:
            over = np.abs(s.imag) <= OVERDAMPED_TOLERANCE * np.abs(s)
            positive = s.imag > 0.0  # Re omega > 0
            direction = np.where(over, "planar", np.where(positive, "forward", "backward"))
            share = np.where(over, 0.5, np.where(positive, 1.0, 0.0))
            object.__setattr__(self, "direction", direction.astype(str))
            object.__setattr__(self, "forward_share", share)
        else:
            object.__setattr__(self, "direction", np.asarray(self.direction, dtype=str))
            object.__setattr__(self, "forward_share", np.asarray(self.forward_share, dtype=float))

    @property
    def omega(self) -> np.ndarray:
        """Complex whirl frequency ``omega = -j s``, rad/s."""
        return -1j * self.s

    @property
    def overdamped(self) -> np.ndarray:
        """True for a (numerically) real ``s``: an overdamped, non-oscillating motion."""
        return np.abs(self.s.imag) <= OVERDAMPED_TOLERANCE * np.abs(self.s)

    @property
    def frequency(self) -> np.ndarray:
        """Damped natural frequency ``|Re omega| = |Im s|``, rad/s (0 when overdamped)."""
        return np.where(self.overdamped, 0.0, np.abs(self.s.imag))

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratio ``-Re(s) / |s|`` (negative: unstable)."""
        size = np.abs(self.s)
        safe = np.where(size > 0.0, size, 1.0)
        return np.where(size > 0.0, -self.s.real / safe, 0.0)

    @property
    def log_dec(self) -> np.ndarray:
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
        """True for forward whirl (not overdamped): ``Re omega > 0`` for an isotropic
        model, :attr:`direction` ``"forward"`` in the doubled form."""
        return (self.direction == "forward") & ~self.overdamped

    @property
    def is_backward(self) -> np.ndarray:
        """True for backward whirl (not overdamped): ``Re omega < 0`` for an isotropic
        model, :attr:`direction` ``"backward"`` in the doubled form."""
        return (self.direction == "backward") & ~self.overdamped

    def select(self, keep: np.ndarray) -> WhirlEigenvalues:
        """The eigenvalues where ``keep`` (bool or index array), in that order."""
        return WhirlEigenvalues(
            speed=self.speed,
            s=self.s[keep],
            direction=self.direction[keep],
            forward_share=self.forward_share[keep],
            doubled=self.doubled,
        )

    def forward(self) -> WhirlEigenvalues:
        """The forward-whirl eigenvalues only, in the same order."""
        return self.select(self.is_forward)

    def backward(self) -> WhirlEigenvalues:
        """The backward-whirl eigenvalues only, in the same order."""
        return self.select(self.is_backward)


@dataclass(frozen=True)
class CriticalSpeeds:
    """Synchronous critical speeds with their whirl directions.

    Attributes
    ----------
    speed : ndarray, shape (n,)
        Critical speeds ``Omega``, rad/s, ascending.
    direction : ndarray of str, shape (n,)
        ``"forward"``, ``"backward"``, ``"mixed"`` or ``"planar"`` (:func:`classify`).
    forward_share : ndarray, shape (n,)
        Share of the forward component in the shaft's kinetic energy.
    """

    speed: np.ndarray
    direction: np.ndarray
    forward_share: np.ndarray

    def of(self, direction: str) -> np.ndarray:
        """The critical speeds of one direction, rad/s, ascending."""
        return self.speed[self.direction == direction]


def _sparse(matrix):
    from scipy.sparse import csc_matrix, issparse

    return matrix.tocsc() if issparse(matrix) else csc_matrix(matrix)


def _is_hermitian(matrix: np.ndarray) -> bool:
    return bool(np.array_equal(matrix, matrix.conj().T))


def _support_spin(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise field_error("support_spin", "must be a spin speed in rad/s", value=value)
    value = float(value)
    if not math.isfinite(value):
        raise field_error("support_spin", "must be a finite number (in rad/s)", value=value)
    return value


def _synchronous_pencil(
    model: FEModel, direction: str | None, support_spin: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(M_eff, K)`` of ``det(K - Omega^2 M_eff) = 0`` (undamped, ``omega = +-Omega``).

    Single form (``direction`` given): ``M_eff = M -+ Gp`` with the supports' direct
    parts. Doubled form (``direction=None``), at ``omega = +Omega``: the A block
    ``M - Gp``, the B block ``M + Gp``, coupled by ``K_c`` and ``M_c``.
    """
    sign = -1.0 if direction in (None, "forward") else 1.0
    if model.amb_dofs:
        raise RotorbeamError(
            "undamped critical speeds of a rotor on magnetic bearings are not defined (its "
            "supports are controllers, with no undamped limit): use the whirl roots "
            "(closed loop) or the unbalance response"
        )
    if direction is not None and model.pedestal_shaft_dof.size:
        # Bearings on pedestals: from the full matrices (real for real supports).
        K, _, M, G = model.matrices(support_spin, doubled=False)
        K, m_eff = K[0], M[0] + sign * G[0]
        if not K.imag.any() and not m_eff.imag.any():
            return m_eff.real, K.real
        return m_eff, K
    if direction is not None:
        # The single form straight from the support terms (what ``model.matrices``
        # gives, without its damping matrix and complex copies): real for real
        # supports.
        terms = model.support_terms(support_spin)
        kd, md = terms.kd[0], terms.md[0]
        d = model.support_dof
        if not kd.imag.any() and not md.imag.any():
            kd, md = kd.real, md.real
        K = model.K.astype(kd.dtype)
        m_eff = (model.M + sign * model.Gp).astype(md.dtype)
        K[d, d] += kd
        m_eff[d, d] += md
        if np.iscomplexobj(K) != np.iscomplexobj(m_eff):
            K, m_eff = K.astype(complex), m_eff.astype(complex)
        return m_eff, K
    K, _, M, G = model.matrices(support_spin, doubled=True)
    K, m_eff = K[0], M[0] + sign * G[0]
    if not K.imag.any() and not m_eff.imag.any():
        return m_eff.real, K.real
    return m_eff, K


def _sparse_synchronous_pencil(model: FEModel, direction: str, support_spin: float):
    """``(M_eff, K)`` of :func:`_synchronous_pencil` (single form) as sparse CSC
    matrices built from the model's sparse ones, without a dense copy; None unless
    the supports are real and act on the shaft alone (no pedestals, no magnetic
    bearings: those take the dense path)."""
    from scipy.sparse import coo_matrix  # (imported on use, as scipy.linalg)

    if model.amb_dofs or model.pedestal_shaft_dof.size:
        return None
    terms = model.support_terms(support_spin)
    kd, md = terms.kd[0], terms.md[0]
    if kd.imag.any() or md.imag.any():
        return None
    sign = -1.0 if direction == "forward" else 1.0
    n, d = model.n_dof, model.support_dof
    K_s, M_s, G_s = model.sparse()
    K = (K_s + coo_matrix((kd.real, (d, d)), shape=(n, n))).tocsc()
    m_eff = (M_s + sign * G_s + coo_matrix((md.real, (d, d)), shape=(n, n))).tocsc()
    for matrix in (K, m_eff):
        # The structure of the dense matrix's CSC copy (no stored zeros, sorted): the
        # sparse LU inside ARPACK orders its pivots by the structure, and so rounds
        # exactly as it does on the dense path's matrices.
        matrix.eliminate_zeros()
        matrix.sort_indices()
    return m_eff, K


def _pencil_speeds(m_eff: np.ndarray, K: np.ndarray, *, vectors: bool):
    """Critical speeds (ascending) of ``(M_eff - nu K) v = 0``, and the vectors."""
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    hermitian = _is_hermitian(K) and _is_hermitian(m_eff)
    nu = v = None
    if hermitian:
        try:
            if vectors:
                nu, v = scipy.linalg.eigh(m_eff, K)
            else:
                nu = scipy.linalg.eigh(m_eff, K, eigvals_only=True)
        except np.linalg.LinAlgError:
            nu = None
    if nu is None:
        # Not Hermitian (skew-symmetric cross-coupling, complex added mass) or K not
        # positive definite: the general pencil; only real nu give critical speeds.
        try:
            lu = scipy.linalg.lu_factor(K)
        except (np.linalg.LinAlgError, ValueError):
            raise RotorbeamError("the stiffness matrix is singular") from None
        nu, v = scipy.linalg.eig(scipy.linalg.lu_solve(lu, m_eff))
        real = np.abs(nu.imag) <= NU_REAL_TOLERANCE * np.abs(nu)
        nu, v = nu[real].real, v[:, real]
    if nu.size == 0:
        return nu, (v if vectors else None)
    keep = nu > NU_TOLERANCE * np.max(np.abs(nu))
    order = np.argsort(-nu[keep])
    speeds = 1.0 / np.sqrt(nu[keep][order])
    return speeds, (v[:, keep][:, order] if vectors else None)


@single_blas_thread
def classified_critical_speeds(model: FEModel, *, support_spin: float = 0.0) -> CriticalSpeeds:
    """All synchronous critical speeds of the undamped model, with their directions.

    Isotropic model: the forward (``det(K - Omega^2 (M - Gp)) = 0``) and backward
    (``det(K - Omega^2 (M + Gp)) = 0``) critical speeds together. Anisotropic model:
    the doubled synchronous problem at ``omega = +Omega``,
    ``det(K2 - Omega^2 (M2 - G2)) = 0`` (A block ``K_A - Omega^2 (M - Gp)``, B block
    ``K_B - Omega^2 (M + Gp)``, coupled by ``K_c``), solved as the generalized
    eigenproblem ``((M2 - G2) - nu K2) v = 0`` in ``nu = 1 / Omega^2``; each forward
    critical of the isotropic rotor splits in two and backward ones appear, each
    classified by its eigenvector (:func:`classify`). Damping is ignored.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    support_spin : float, keyword-only
        Spin speed at which the supports are evaluated, rad/s (matters only for
        tabulated bearings, whose critical speeds then are those of the bearings
        frozen at this speed).

    Returns
    -------
    CriticalSpeeds
        Eigenvalues ``nu`` below :data:`NU_TOLERANCE` times the largest ``|nu|`` are
        round-off and dropped; for a non-Hermitian pencil (skew-symmetric
        cross-coupling) only the real ``nu`` are critical speeds.
    """
    spin = _support_spin(support_spin)
    if model.isotropic:
        parts = [
            _pencil_speeds(*_synchronous_pencil(model, d, spin), vectors=False)[0]
            for d in DIRECTIONS
        ]
        speed = np.concatenate(parts)
        direction = np.repeat(np.array(DIRECTIONS), [p.size for p in parts])
        share = np.where(direction == "forward", 1.0, 0.0)
        order = np.argsort(speed, kind="stable")
        return CriticalSpeeds(speed[order], direction[order], share[order])
    speed, v = _pencil_speeds(*_synchronous_pencil(model, None, spin), vectors=True)
    direction, share = classify(model, v.T)
    return CriticalSpeeds(speed, direction, share)


@single_blas_thread
def all_critical_speeds(model: FEModel, *, support_spin: float = 0.0) -> np.ndarray:
    """Every synchronous critical speed of the undamped model, ascending, rad/s,
    without their directions (cheaper than :func:`classified_critical_speeds`: no
    eigenvectors; for seeds and counts)."""
    spin = _support_spin(support_spin)
    if model.isotropic:
        parts = [
            _pencil_speeds(*_synchronous_pencil(model, d, spin), vectors=False)[0]
            for d in DIRECTIONS
        ]
        return np.sort(np.concatenate(parts))
    return np.sort(_pencil_speeds(*_synchronous_pencil(model, None, spin), vectors=False)[0])


@single_blas_thread
def synchronous_critical_speeds(
    model: FEModel,
    *,
    direction: Direction = "forward",
    up_to: float | None = None,
    count: int | None = None,
    support_spin: float = 0.0,
) -> np.ndarray:
    """Synchronous critical speeds of the undamped model, of one whirl direction.

    Forward (``omega = +Omega``): ``det(K - Omega^2 (M - Gp)) = 0``; backward
    (``omega = -Omega``): ``det(K - Omega^2 (M + Gp)) = 0``. Damping is ignored.
    Solved as the symmetric pencil ``(M_eff - nu K) v = 0`` with ``K`` positive
    definite and ``nu = 1 / Omega^2``; ``M - Gp`` may be indefinite (a disk with
    ``J_p > J_d`` has no forward critical speed of its conical mode): only
    ``nu > 0`` gives a critical speed. For an anisotropic model these are the
    critical speeds of :func:`classified_critical_speeds` classified ``direction``
    (the ``"mixed"`` and ``"planar"`` ones are in neither list: take them from there).

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    direction : {"forward", "backward"}
        Synchronous whirl direction.
    up_to : float, optional
        Only the critical speeds up to this one are needed, rad/s: an isotropic
        model of more than :data:`SPARSE_SYMMETRIC_DOF` unknowns with real symmetric
        supports then uses a sparse (ARPACK) solver for the lowest eigenvalues.
    count : int, optional
        Likewise, only the lowest ``count`` are needed.
    support_spin : float, keyword-only
        Spin speed at which the supports are evaluated, rad/s (tabulated bearings).

    Returns
    -------
    ndarray, shape (n,)
        Critical speeds ``Omega``, rad/s, ascending (all of them, or at least all
        up to ``up_to`` or the lowest ``count``). Eigenvalues ``nu`` below
        :data:`NU_TOLERANCE` times the largest ``|nu|`` are round-off and dropped.
    """
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    direction = checked_direction(direction)
    spin = _support_spin(support_spin)
    if not model.isotropic:
        return classified_critical_speeds(model, support_spin=spin).of(direction)
    wanted = up_to is not None or count is not None
    pencil = None
    if wanted and model.n_dof > SPARSE_SYMMETRIC_DOF:
        pencil = _sparse_synchronous_pencil(model, direction, spin)
        if pencil is not None:
            speeds = _sparse_critical_speeds(model, *pencil, up_to, count)
            if speeds is not None:
                return speeds
    m_eff, K = _synchronous_pencil(model, direction, spin)
    real = not np.iscomplexobj(K)
    # (ARPACK once: on the same matrices a second call would fail the same way.)
    if real and wanted and model.n_dof > SPARSE_SYMMETRIC_DOF and pencil is None:
        speeds = _sparse_critical_speeds(model, m_eff, K, up_to, count)
        if speeds is not None:
            return speeds
    if real:
        try:
            nu = scipy.linalg.eigh(m_eff, K, eigvals_only=True)
        except np.linalg.LinAlgError:
            raise RotorbeamError("the stiffness matrix is not positive definite") from None
        if nu.size == 0:
            return nu
        keep = nu > NU_TOLERANCE * np.max(np.abs(nu))
        return np.sort(1.0 / np.sqrt(nu[keep]))
    return np.sort(_pencil_speeds(m_eff, K, vectors=False)[0])


@single_blas_thread
def count_critical_speeds_below(
    model: FEModel,
    speed: float,
    *,
    direction: Literal["forward", "backward", "all"] = "forward",
    support_spin: float = 0.0,
) -> int:
    """Number of synchronous critical speeds below ``speed``, by Sylvester's law of inertia.

    The count is the number of negative eigenvalues of the Hermitian
    ``K - speed^2 M_eff`` (isotropic: ``M_eff = M - Gp`` forward, ``M + Gp``
    backward; doubled, anisotropic: ``D2(speed, speed)`` of the undamped model, the
    critical speeds of both directions), read from the block-diagonal factor of its
    ``L D L^H`` factorisation. With ``K`` positive definite, ``K - speed^2 M_eff``
    is congruent to ``I - speed^2 diag(nu)``, negative exactly for the critical
    speeds ``1 / sqrt(nu) < speed``.

    Parameters
    ----------
    model : FEModel
        The finite-element model; its support stiffness and added mass must be real
        symmetric (no skew-symmetric cross-coupling: the matrix is then not Hermitian).
    speed : float
        Spin speed, rad/s (not itself a critical speed).
    direction : {"forward", "backward", "all"}
        Synchronous whirl direction; an anisotropic model only has ``"all"`` (its
        forward and backward whirl are coupled).
    support_spin : float, keyword-only
        Spin speed at which the supports are evaluated, rad/s (as for
        :func:`synchronous_critical_speeds`).

    Returns
    -------
    int

    Raises
    ------
    RotorbeamError
        For a non-Hermitian matrix, or a single direction of an anisotropic model.
    """
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    if direction not in (*DIRECTIONS, "all"):
        raise field_error("direction", "must be 'forward', 'backward' or 'all'", value=direction)
    speed = float(speed)
    if not math.isfinite(speed):
        raise field_error("speed", "must be a finite number (in rad/s)", value=speed)
    spin = _support_spin(support_spin)
    if not model.isotropic and direction != "all":
        raise RotorbeamError(
            "an anisotropic model couples forward and backward whirl: only "
            "direction='all' can be counted"
        )
    if direction == "all" and model.isotropic:
        return sum(
            count_critical_speeds_below(model, speed, direction=d, support_spin=spin)
            for d in DIRECTIONS
        )
    if model.isotropic and model.n_dof > SPARSE_COUNT_DOF:
        pencil = _sparse_synchronous_pencil(model, direction, spin)
        if pencil is not None:
            m_eff, K = pencil
            counted = negative_eigenvalues(K - speed**2 * m_eff)
            if counted is not None:
                return counted
    m_eff, K = _synchronous_pencil(model, None if direction == "all" else direction, spin)
    matrix = K - speed**2 * m_eff
    if not _is_hermitian(matrix):
        raise RotorbeamError(
            "the synchronous matrix is not Hermitian (skew-symmetric cross-coupled "
            "stiffness or added mass): Sylvester's count does not apply"
        )
    if matrix.shape[0] > SPARSE_COUNT_DOF:
        counted = negative_eigenvalues(_sparse(matrix))
        if counted is not None:
            return counted
    _, d, _ = scipy.linalg.ldl(matrix, lower=True, hermitian=True)
    return int(np.sum(np.linalg.eigvalsh(d) < 0.0))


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
    if _is_hermitian(K):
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

    if np.iscomplexobj(K) or np.iscomplexobj(M) or not (_is_hermitian(K) and _is_hermitian(M)):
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
        return _doubled_result(model, spin, s, u)
    return _sorted(WhirlEigenvalues(speed=spin, s=s))


def _start_vector(size: int) -> np.ndarray:
    """A fixed start for ARPACK (its default is random): the same model always gives
    the same eigenvalues, to the last digit."""
    return np.random.default_rng(2024).standard_normal(size) + 0.5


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
    A = bmat([[None, eye], [-_sparse(K), -_sparse(damping)]], format="csc")
    B = bmat([[eye, None], [None, _sparse(M)]], format="csc")
    k = 24 if up_to is not None else 4 * count + 8
    while True:
        k = min(k, 2 * n - 2)
        try:
            found = eigs(
                A, k=k, M=B, sigma=0.0, v0=_start_vector(2 * n), return_eigenvectors=doubled
            )
        except (ArpackNoConvergence, ArpackError):
            return None
        s, z = found if doubled else (found, None)
        if not np.all(np.isfinite(s)):
            return None
        if doubled:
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
                enough = oscillating.size > 2 * count
            else:
                sides = (oscillating.real > 0).sum(), (oscillating.real <= 0).sum()
                enough = min(sides) > count
            if enough:
                break
        k *= 2
    return _sorted(result)


#: Most ARPACK iterations on the indefinite critical-speed pencil (then: dense).
MAX_ARPACK_ITERATIONS = 3000
#: Most eigenvalues asked of ARPACK before the dense solution is used instead.
MAX_SPARSE_EIGENVALUES = 128


def _sparse_critical_speeds(model, m_eff, K, up_to, count):
    """The lowest synchronous critical speeds by ARPACK, or None where it is not sure.

    ``eigsh(M_eff, M=K, which="LA")`` (the largest ``nu = 1 / Omega^2``). Its answer is
    only taken when it converged and every eigenvalue asked for came back: otherwise
    the caller falls back to the dense solution.
    """
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigsh

    a, b = _sparse(m_eff), _sparse(K)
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
                maxiter=MAX_ARPACK_ITERATIONS,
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
        if k >= model.n_dof - 2 or k >= MAX_SPARSE_EIGENVALUES:
            # Many eigenvalues of an indefinite pencil: ARPACK's cost grows without
            # bound there (issue 12: minutes); the dense solution is bounded.
            return None
        k *= 2
