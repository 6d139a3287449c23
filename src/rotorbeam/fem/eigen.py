"""Synchronous critical speeds and their counts (finite elements), and the whirl roots' type.

The whirl eigenvalues themselves are solved in :mod:`rotorbeam.fem.whirl`
(:class:`WhirlEigenvalues`, their result, and :func:`classify` are here).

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
from typing import Any, Literal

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
    direction: np.ndarray = field(default=None)  # type: ignore[arg-type]
    forward_share: np.ndarray = field(default=None)  # type: ignore[arg-type]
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


def as_csc(matrix):
    """``matrix`` (dense or sparse) as a SciPy CSC matrix."""
    from scipy.sparse import csc_matrix, issparse

    return matrix.tocsc() if issparse(matrix) else csc_matrix(matrix)


def is_hermitian(matrix: np.ndarray) -> bool:
    """Whether ``matrix`` equals its conjugate transpose exactly."""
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

    hermitian = is_hermitian(K) and is_hermitian(m_eff)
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
    if not vectors:
        return speeds, None
    assert v is not None  # (computed when asked for)
    return speeds, v[:, keep][:, order]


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
    pencil: tuple[Any, Any] | None = None
    if wanted and model.n_dof > SPARSE_SYMMETRIC_DOF:
        pencil = _sparse_synchronous_pencil(model, direction, spin)
        if pencil is not None:
            sparse_m_eff, sparse_K = pencil
            speeds = _sparse_critical_speeds(model, sparse_m_eff, sparse_K, up_to, count)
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
        forward = count_critical_speeds_below(model, speed, direction="forward", support_spin=spin)
        backward = count_critical_speeds_below(
            model, speed, direction="backward", support_spin=spin
        )
        return forward + backward
    if model.isotropic and model.n_dof > SPARSE_COUNT_DOF:
        pencil = _sparse_synchronous_pencil(model, direction, spin)
        if pencil is not None:
            m_eff, K = pencil
            counted = negative_eigenvalues(K - speed**2 * m_eff)
            if counted is not None:
                return counted
    m_eff, K = _synchronous_pencil(model, None if direction == "all" else direction, spin)
    matrix = K - speed**2 * m_eff
    if not is_hermitian(matrix):
        raise RotorbeamError(
            "the synchronous matrix is not Hermitian (skew-symmetric cross-coupled "
            "stiffness or added mass): Sylvester's count does not apply"
        )
    if matrix.shape[0] > SPARSE_COUNT_DOF:
        counted = negative_eigenvalues(as_csc(matrix))
        if counted is not None:
            return counted
    _, d, _ = scipy.linalg.ldl(matrix, lower=True, hermitian=True)
    return int(np.sum(np.linalg.eigvalsh(d) < 0.0))


def start_vector(size: int) -> np.ndarray:
    """A fixed start for ARPACK (its default is random): the same model always gives
    the same eigenvalues, to the last digit."""
    return np.random.default_rng(2024).standard_normal(size) + 0.5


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

    a, b = as_csc(m_eff), as_csc(K)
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
                v0=start_vector(model.n_dof),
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
