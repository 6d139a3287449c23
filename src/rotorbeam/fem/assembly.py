"""Assembly of the finite-element model: mesh, matrices, dynamic matrix.

See :mod:`rotorbeam.fem` for the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.fem.elements import element_matrices
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor

__all__ = ["Direction", "FEModel", "dynamic_matrix", "fe_model"]

Direction = Literal["forward", "backward"]
DIRECTIONS: tuple[str, ...] = get_args(Direction)

#: Kind of each degree of freedom, as stored in :attr:`FEModel.dof_kind`.
W_DOF = "W"
PSI_DOF = "Psi"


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
