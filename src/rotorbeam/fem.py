"""Finite-element reference model of a rotor: Timoshenko beam elements on a mesh.

The exact solvers of rotorbeam need no mesh; this module is the independent,
classical check on them. Each uniform field of the rotor's
:func:`~rotorbeam.layout.layout` is cut into equal Timoshenko beam elements with
interdependent (shear-locking-free) cubic interpolation (Przemieniecki 1968;
Friswell et al. 2010, *Dynamics of Rotating Machines*, section 5.4). Two complex
degrees of freedom per node, in the complex coordinates and sign convention of
METHOD.md: the lateral displacement ``W`` (m) and the rotation ``Psi`` (rad,
``Psi = dW/dx`` for Euler-Bernoulli), with harmonic motion ``exp(j omega t)`` at
the signed whirl frequency ``omega`` (``> 0`` forward, ``< 0`` backward) and spin
speed ``Omega``. The dynamic matrix is

    D(omega, Omega) = K + j omega C - omega^2 M + Omega omega Gp

with the stiffness ``K`` (shaft and finite bearing stiffness on ``W``), the mass
``M`` (translational and rotary inertia of the shaft, disk mass on ``W`` and
diametral inertia ``J_d`` on ``Psi``), the polar matrix ``Gp`` (the rotary-inertia
element matrix with ``rho I_p`` in place of ``rho I``, plus the disks' ``J_p`` on
``Psi``) and the damping ``C`` (bearing damping on ``W``). A rigid support
(``k = inf``) removes the ``W`` of its node. This discretises the field
equations

    k G S (W'' - Psi') + rho S omega^2 W = 0
    E I Psi'' + k G S (W' - Psi) + rho (I omega^2 - I_p Omega omega) Psi = 0

and the station rule of METHOD.md section 4; ``D u = F`` with the unbalance
force ``F = m e Omega^2 exp(j phase)`` on the ``W`` of the disk's node.

Element matrices, DOFs ``[W1, Psi1, W2, Psi2]``, ``Phi = 12 E I / (k G S L^2)``
(0 for the Rayleigh and Euler-Bernoulli beams)::

    K   = EI / ((1 + Phi) L^3) [[12, 6L, -12, 6L], [6L, (4 + Phi) L^2, -6L, (2 - Phi) L^2],
                                [-12, -6L, 12, -6L], [6L, (2 - Phi) L^2, -6L, (4 + Phi) L^2]]
    M_t = rho S L / (840 (1 + Phi)^2) [[m1, m2 L, m3, -m4 L], [m2 L, m5 L^2, m4 L, -m6 L^2],
                                       [m3, m4 L, m1, -m2 L], [-m4 L, -m6 L^2, -m2 L, m5 L^2]]
    M_r = rho I / (30 L (1 + Phi)^2) [[36, m7 L, -36, m7 L], [m7 L, m8 L^2, -m7 L, m9 L^2],
                                      [-36, -m7 L, 36, -m7 L], [m7 L, m9 L^2, -m7 L, m8 L^2]]

    m1 = 312 + 588 Phi + 280 Phi^2    m2 = 44 + 77 Phi + 35 Phi^2
    m3 = 108 + 252 Phi + 140 Phi^2    m4 = 26 + 63 Phi + 35 Phi^2
    m5 = 8 + 14 Phi + 7 Phi^2         m6 = 6 + 14 Phi + 7 Phi^2
    m7 = 3 - 15 Phi                   m8 = 4 + 5 Phi + 10 Phi^2     m9 = -1 - 5 Phi + 5 Phi^2

The element is exact for static nodal loads. Frequencies converge like ``h^4``
for the Rayleigh and Euler-Bernoulli beams (``Phi = 0``: the Hermite cubic
element). For the Timoshenko beam the static shape functions make the shear
strain constant in each element, so the frequency error is
``C2 h^2 + O(h^4)`` with a small ``C2`` (``rho omega^2 / (24 k G)`` relative, at zero
spin): at mode 1 of a 1 m, 50 mm steel shaft 5e-7 on 64 elements.
``tests/test_fem.py`` checks all three statements and derives ``C2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
import scipy.linalg

from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor

__all__ = [
    "Direction",
    "FEModel",
    "NodalResponse",
    "WhirlEigenvalues",
    "count_critical_speeds_below",
    "dynamic_matrix",
    "element_matrices",
    "fe_model",
    "synchronous_critical_speeds",
    "unbalance_response",
    "whirl_eigenvalues",
]

Direction = Literal["forward", "backward"]
DIRECTIONS: tuple[str, ...] = get_args(Direction)

#: Kind of each degree of freedom, as stored in :attr:`FEModel.dof_kind`.
W_DOF = "W"
PSI_DOF = "Psi"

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
#: Entries of the dynamic matrices built at once by :func:`unbalance_response`.
SOLVE_CHUNK = 2**22


@dataclass(frozen=True)
class FEModel:
    """Finite-element matrices of a rotor over its free degrees of freedom.

    Attributes
    ----------
    x : ndarray, shape (n_nodes,)
        Node positions, m, ascending from the left end.
    K : ndarray, shape (ndof, ndof)
        Stiffness matrix (shaft and finite bearing stiffness), N/m on ``W``,
        N m/rad on ``Psi``.
    M : ndarray, shape (ndof, ndof)
        Mass matrix: shaft translational and rotary inertia, disk mass on ``W``
        (kg) and diametral inertia ``J_d`` on ``Psi`` (kg m^2).
    Gp : ndarray, shape (ndof, ndof)
        Polar ("gyroscopic") matrix: the rotary-inertia matrix of the shaft with
        ``rho I_p`` in place of ``rho I``, plus the disks' ``J_p`` on ``Psi``;
        it enters as ``Omega omega Gp``.
    C : ndarray, shape (ndof, ndof)
        Damping matrix: bearing damping on ``W``, N s/m.
    dof_node : ndarray of int, shape (ndof,)
        Node of each free degree of freedom.
    dof_kind : ndarray of str, shape (ndof,)
        ``"W"`` (displacement, m) or ``"Psi"`` (rotation, rad) for each free
        degree of freedom.
    station_node : ndarray of int, shape (n_stations,)
        Node of each station of the rotor's layout.
    w_dof, psi_dof : ndarray of int, shape (n_nodes,)
        Index of each node's ``W`` and ``Psi`` among the free degrees of freedom;
        ``-1`` for the ``W`` of a node on a rigid support.
    """

    x: np.ndarray
    K: np.ndarray
    M: np.ndarray
    Gp: np.ndarray
    C: np.ndarray
    dof_node: np.ndarray
    dof_kind: np.ndarray
    station_node: np.ndarray
    w_dof: np.ndarray
    psi_dof: np.ndarray

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.x)

    @property
    def n_dof(self) -> int:
        """Number of free degrees of freedom."""
        return len(self.dof_node)

    @property
    def n_elements(self) -> int:
        """Number of beam elements."""
        return len(self.x) - 1

    @property
    def damped(self) -> bool:
        """True if any damping acts on a free degree of freedom."""
        return bool(np.any(self.C != 0.0))

    def nodal(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nodal ``W`` and ``Psi`` from vectors over the free degrees of freedom.

        Parameters
        ----------
        u : array_like, shape (..., ndof)
            Values of the free degrees of freedom (m and rad).

        Returns
        -------
        W, Psi : ndarray, shape (..., n_nodes)
            Displacement (m, zero on rigid supports) and rotation (rad) at every node.
        """
        u = np.asarray(u)
        if u.shape[-1] != self.n_dof:
            raise RotorbeamError(
                f"a vector over the free DOFs needs {self.n_dof} entries, not {u.shape[-1]}"
            )
        W = np.zeros(u.shape[:-1] + (self.n_nodes,), dtype=u.dtype)
        free = self.w_dof >= 0
        W[..., free] = u[..., self.w_dof[free]]
        Psi = u[..., self.psi_dof]
        return W, Psi


@dataclass(frozen=True)
class NodalResponse:
    """Forced response at the nodes, one row per spin speed.

    Attributes
    ----------
    spin : ndarray, shape (N,)
        Spin speed ``Omega``, rad/s.
    omega : ndarray, shape (N,)
        Whirl frequency solved for, rad/s: ``+Omega`` (forward) or ``-Omega`` (backward).
    x : ndarray, shape (n_nodes,)
        Node positions, m.
    W : ndarray of complex, shape (N, n_nodes)
        Lateral displacement amplitude, m (zero on rigid supports).
    Psi : ndarray of complex, shape (N, n_nodes)
        Rotation amplitude, rad.
    """

    spin: np.ndarray
    omega: np.ndarray
    x: np.ndarray
    W: np.ndarray
    Psi: np.ndarray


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


def _timoshenko_factors(
    length: np.ndarray, bending: np.ndarray, shear: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Element lengths as an array and ``Phi = 12 EI / (kGS L^2)`` (0 for ``kGS = inf``)."""
    length = np.asarray(length, dtype=float)
    shear = np.asarray(shear, dtype=float)
    bending = np.asarray(bending, dtype=float)
    phi = np.where(np.isinf(shear), 0.0, 12.0 * bending / (shear * length**2))
    return length, phi


def element_matrices(
    length: np.ndarray,
    bending_stiffness: np.ndarray,
    shear_stiffness: np.ndarray,
    mass_per_length: np.ndarray,
    rotary_per_length: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness, translational-mass and rotary-inertia matrices of Timoshenko elements.

    Parameters
    ----------
    length : array_like, shape (n,)
        Element length ``L``, m.
    bending_stiffness : array_like, shape (n,)
        ``E I``, N m^2.
    shear_stiffness : array_like, shape (n,)
        ``k G S``, N; ``inf`` for no shear deformation.
    mass_per_length : array_like, shape (n,)
        ``rho S``, kg/m.
    rotary_per_length : array_like, shape (n,)
        ``rho I`` of the rotary inertia, kg m (``rho I_p`` gives the polar matrix).

    Returns
    -------
    K, M_t, M_r : ndarray, shape (n, 4, 4)
        On the element DOFs ``[W1, Psi1, W2, Psi2]`` (m, rad, m, rad), in N/m,
        kg and kg (per unit DOF products).
    """
    L, phi = _timoshenko_factors(length, bending_stiffness, shear_stiffness)
    ei = np.asarray(bending_stiffness, dtype=float)
    rho_s = np.asarray(mass_per_length, dtype=float)
    rho_i = np.asarray(rotary_per_length, dtype=float)
    p, p2 = phi, phi * phi
    one = np.ones_like(L)

    def matrix(rows: list[list[np.ndarray]]) -> np.ndarray:
        return np.moveaxis(np.array([[one * entry for entry in row] for row in rows]), -1, 0)

    k_scale = ei / ((1.0 + p) * L**3)
    K = k_scale[:, None, None] * matrix(
        [
            [12.0, 6.0 * L, -12.0, 6.0 * L],
            [6.0 * L, (4.0 + p) * L**2, -6.0 * L, (2.0 - p) * L**2],
            [-12.0, -6.0 * L, 12.0, -6.0 * L],
            [6.0 * L, (2.0 - p) * L**2, -6.0 * L, (4.0 + p) * L**2],
        ]
    )
    m1 = 312.0 + 588.0 * p + 280.0 * p2
    m2 = (44.0 + 77.0 * p + 35.0 * p2) * L
    m3 = 108.0 + 252.0 * p + 140.0 * p2
    m4 = (26.0 + 63.0 * p + 35.0 * p2) * L
    m5 = (8.0 + 14.0 * p + 7.0 * p2) * L**2
    m6 = (6.0 + 14.0 * p + 7.0 * p2) * L**2
    t_scale = rho_s * L / (840.0 * (1.0 + p) ** 2)
    Mt = t_scale[:, None, None] * matrix(
        [
            [m1, m2, m3, -m4],
            [m2, m5, m4, -m6],
            [m3, m4, m1, -m2],
            [-m4, -m6, -m2, m5],
        ]
    )
    m7 = (3.0 - 15.0 * p) * L
    m8 = (4.0 + 5.0 * p + 10.0 * p2) * L**2
    m9 = (-1.0 - 5.0 * p + 5.0 * p2) * L**2
    r_scale = rho_i / (30.0 * L * (1.0 + p) ** 2)
    Mr = r_scale[:, None, None] * matrix(
        [
            [36.0, m7, -36.0, m7],
            [m7, m8, -m7, m9],
            [-36.0, -m7, 36.0, -m7],
            [m7, m9, -m7, m8],
        ]
    )
    return K, Mt, Mr


def _check_options(elements_per_field: object, max_element_length: object) -> None:
    if (
        isinstance(elements_per_field, bool)
        or not isinstance(elements_per_field, int | np.integer)
        or elements_per_field < 1
    ):
        raise field_error("elements_per_field", "must be an integer >= 1", value=elements_per_field)
    if max_element_length is not None:
        if isinstance(max_element_length, bool) or not isinstance(
            max_element_length, int | float | np.floating
        ):
            raise field_error(
                "max_element_length",
                "must be a positive length in m or None",
                value=max_element_length,
            )
        if not 0.0 < float(max_element_length) < math.inf:
            raise field_error(
                "max_element_length",
                "must be positive and finite (in m)",
                value=max_element_length,
            )


def fe_model(
    rotor: Rotor | Layout,
    *,
    elements_per_field: int = 4,
    max_element_length: float | None = None,
) -> FEModel:
    """Build the finite-element model of a rotor.

    Every field of the rotor's layout (the uniform piece between two neighbouring
    stations) is cut into equal elements: ``elements_per_field`` of them, or more
    if that is needed to keep every element no longer than ``max_element_length``.
    Every station is a node.

    Parameters
    ----------
    rotor : Rotor or Layout
        The rotor, or its :func:`~rotorbeam.layout.layout`.
    elements_per_field : int
        Least number of elements in each field (>= 1).
    max_element_length : float or None
        Longest element allowed, m; ``None`` for no limit.

    Returns
    -------
    FEModel

    Raises
    ------
    RotorbeamError
        For bad options, or a rotor whose stiffness matrix is not positive
        definite (not held by its supports).
    """
    _check_options(elements_per_field, max_element_length)
    if isinstance(rotor, Rotor):
        lay = layout(rotor)
    elif isinstance(rotor, Layout):
        lay = rotor
    else:
        raise RotorbeamError(f"fe_model needs a Rotor or a Layout, not {type(rotor).__name__}")

    counts = np.full(lay.n_fields, int(elements_per_field))
    if max_element_length is not None:
        needed = np.ceil(lay.length / float(max_element_length) * (1.0 - 1e-12)).astype(int)
        counts = np.maximum(counts, needed)
    # Nodes: the stations, and equally spaced points inside each field.
    pieces = [
        lay.x[i] + lay.length[i] * np.arange(counts[i]) / counts[i] for i in range(lay.n_fields)
    ]
    x = np.concatenate(pieces + [lay.x[-1:]])
    station_node = np.concatenate([[0], np.cumsum(counts)]).astype(int)
    x[station_node] = lay.x  # exact station positions
    field = np.repeat(np.arange(lay.n_fields), counts)

    element_length = np.diff(x)
    Ke, Mt, Mr = element_matrices(
        element_length,
        lay.bending_stiffness[field],
        lay.shear_stiffness[field],
        (lay.rho * lay.area)[field],
        (lay.rho * lay.rotary)[field],
    )
    _, _, Gr = element_matrices(
        element_length,
        lay.bending_stiffness[field],
        lay.shear_stiffness[field],
        np.zeros(len(field)),
        (lay.rho * lay.polar)[field],
    )
    n_nodes = len(x)
    n_full = 2 * n_nodes
    index = 2 * np.arange(len(field))[:, None] + np.arange(4)[None, :]
    rows = np.broadcast_to(index[:, :, None], Ke.shape)
    cols = np.broadcast_to(index[:, None, :], Ke.shape)
    K, M, Gp, C = (np.zeros((n_full, n_full)) for _ in range(4))
    np.add.at(K, (rows, cols), Ke)
    np.add.at(M, (rows, cols), Mt + Mr)
    np.add.at(Gp, (rows, cols), Gr)

    w = 2 * station_node
    psi = w + 1
    rigid = lay.rigid
    terms = lay.support_terms(np.zeros(1))
    K[w, w] += terms.kd[0].real
    C[w, w] += terms.cd[0].real
    M[w, w] += lay.mass
    M[psi, psi] += lay.Jd
    Gp[psi, psi] += lay.Jp

    free = np.ones(n_full, dtype=bool)
    free[w[rigid]] = False
    dofs = np.flatnonzero(free)
    new_index = np.full(n_full, -1)
    new_index[dofs] = np.arange(len(dofs))

    def reduce(matrix: np.ndarray) -> np.ndarray:
        out = matrix[np.ix_(dofs, dofs)]
        out = 0.5 * (out + out.T)
        out.setflags(write=False)
        return out

    K, M, Gp, C = (reduce(m) for m in (K, M, Gp, C))
    try:
        np.linalg.cholesky(K)
    except np.linalg.LinAlgError:
        raise RotorbeamError(
            "the stiffness matrix is not positive definite: the rotor is not held by its "
            "supports (it needs support stiffness k > 0 at two or more positions)"
        ) from None
    arrays = dict(
        x=x,
        dof_node=dofs // 2,
        dof_kind=np.where(dofs % 2 == 0, W_DOF, PSI_DOF),
        station_node=station_node,
        w_dof=new_index[0::2],
        psi_dof=new_index[1::2],
    )
    for array in arrays.values():
        array.setflags(write=False)
    return FEModel(K=K, M=M, Gp=Gp, C=C, **arrays)


def dynamic_matrix(model: FEModel, omega: np.ndarray, spin: np.ndarray) -> np.ndarray:
    """Dynamic matrix ``D = K + j omega C - omega^2 M + Omega omega Gp`` for a batch.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    omega : array_like, shape (N,)
        Signed whirl frequency, rad/s (``> 0`` forward, ``< 0`` backward); may be complex.
    spin : array_like, shape (N,)
        Spin speed ``Omega``, rad/s; broadcast against ``omega``.

    Returns
    -------
    ndarray of complex, shape (N, ndof, ndof)
        ``D`` at each ``(omega, Omega)`` pair; ``D u = F`` with the nodal forces ``F``
        (N on ``W``, N m on ``Psi``) and amplitudes ``u`` (m, rad).
    """
    omega, spin = np.broadcast_arrays(
        np.atleast_1d(np.asarray(omega, dtype=complex)),
        np.atleast_1d(np.asarray(spin, dtype=float)),
    )
    if omega.ndim != 1:
        raise RotorbeamError("omega and spin must be scalars or one-dimensional arrays")
    if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(spin))):
        raise RotorbeamError("whirl frequencies and spin speeds must be finite numbers")
    w = omega[:, None, None]
    return model.K + 1j * w * model.C - w**2 * model.M + (spin[:, None, None] * w) * model.Gp


def _direction(direction: object) -> str:
    if direction not in DIRECTIONS:
        allowed = ", ".join(repr(d) for d in DIRECTIONS)
        raise field_error("direction", f"must be one of {allowed}", value=direction)
    return str(direction)


def _station_unbalance(model: FEModel, unbalance: Rotor | Layout | np.ndarray) -> np.ndarray:
    if isinstance(unbalance, Rotor):
        unbalance = layout(unbalance)
    if isinstance(unbalance, Layout):
        stations = model.x[model.station_node]
        scale = max(abs(stations[-1] - stations[0]), 1.0)
        if unbalance.n_stations != len(stations) or not np.allclose(
            unbalance.x, stations, rtol=0.0, atol=1e-9 * scale
        ):
            raise RotorbeamError(
                "the rotor's stations do not match the finite-element model's: build the "
                "model from the same rotor"
            )
        return np.asarray(unbalance.unbalance, dtype=complex)
    values = np.asarray(unbalance, dtype=complex)
    if values.shape != model.station_node.shape:
        raise RotorbeamError(
            f"the unbalance needs one complex value (kg m) per station, "
            f"{len(model.station_node)} in all, not shape {values.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise RotorbeamError("the unbalance (kg m) must be finite")
    return values


@single_blas_thread
def unbalance_response(
    model: FEModel,
    unbalance: Rotor | Layout | np.ndarray,
    spin: np.ndarray,
    *,
    direction: Direction = "forward",
) -> NodalResponse:
    """Synchronous unbalance response at the nodes.

    Solves ``D(omega, Omega) u = F`` with ``F = U Omega^2`` on the ``W`` of each
    station's node (``U = m e exp(j phase)``), at ``omega = +Omega`` (forward) or
    ``omega = -Omega`` (backward, same ``F``). A force on a rigid support goes
    into its reaction.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    unbalance : Rotor, Layout or array_like of complex, shape (n_stations,)
        The rotor (or its layout) whose disks carry the unbalance, or the complex
        unbalance ``m e exp(j phase)`` at each station, kg m.
    spin : array_like, shape (N,)
        Spin speeds ``Omega``, rad/s.
    direction : {"forward", "backward"}
        Synchronous whirl direction solved for.

    Returns
    -------
    NodalResponse

    Raises
    ------
    RotorbeamError
        If the unbalance does not fit the model, or ``D`` is singular at a speed
        (an undamped critical speed).
    """
    sign = 1.0 if _direction(direction) == "forward" else -1.0
    spin = np.atleast_1d(np.asarray(spin, dtype=float))
    if spin.ndim != 1:
        raise RotorbeamError("spin must be a scalar or a one-dimensional array (rad/s)")
    station_u = _station_unbalance(model, unbalance)
    omega = sign * spin
    per_dof = np.zeros(model.n_dof, dtype=complex)
    dof = model.w_dof[model.station_node]
    held = dof >= 0
    np.add.at(per_dof, dof[held], station_u[held])
    F = per_dof[None, :] * (spin**2)[:, None]
    u = np.empty((len(spin), model.n_dof), dtype=complex)
    chunk = max(1, SOLVE_CHUNK // max(model.n_dof**2, 1))
    for start in range(0, len(spin), chunk):
        part = slice(start, start + chunk)
        D = dynamic_matrix(model, omega[part], spin[part])
        try:
            u[part] = np.linalg.solve(D, F[part, :, None])[..., 0]
        except np.linalg.LinAlgError:
            raise RotorbeamError(
                "the dynamic matrix is singular at one of the spin speeds (an undamped "
                "critical speed): move the speed or add damping"
            ) from None
    W, Psi = model.nodal(u)
    return NodalResponse(spin=spin, omega=omega, x=model.x, W=W, Psi=Psi)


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
