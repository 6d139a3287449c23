"""Assembly of the finite-element model: mesh, matrices, dynamic matrix.

The shaft and disk matrices do not depend on the spin speed and are kept in
:class:`FEModel`; the supports are added at each call, at its spin speed (a
tabulated bearing changes with spin), from
:meth:`~rotorbeam.layout.Layout.support_terms`. An isotropic model (every
``K_c = C_c = M_c = 0``, possibly with skew-symmetric cross-coupling, a complex
``K_d``) has ``ndof`` complex unknowns; an anisotropic one the doubled
``[u_A, u_B]`` of ``2 ndof`` (docs/theory.md section 8; see :mod:`rotorbeam.fem`).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Literal, cast, get_args

import numpy as np

from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error
from rotorbeam.fem.banded import is_positive_definite
from rotorbeam.fem.elements import element_matrices
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.supports import PedestalTerm, SupportTerms, split

__all__ = ["Direction", "FEModel", "dynamic_matrix", "fe_model"]

Direction = Literal["forward", "backward"]
DIRECTIONS: tuple[str, ...] = get_args(Direction)

#: Kind of each degree of freedom, as stored in :attr:`FEModel.dof_kind`.
W_DOF = "W"
PSI_DOF = "Psi"
#: A pedestal's displacement (m) under a bearing (docs/theory.md section 13).
PEDESTAL_DOF = "P"
#: A state of a magnetic bearing's controller (integral, derivative filter, lag).
CONTROLLER_DOF = "C"
_TERM_NAMES = ("kd", "kc", "cd", "cc", "md", "mc")


@dataclass(frozen=True)
class FEModel:
    """Finite-element matrices of a rotor over its free degrees of freedom.

    The shaft and disk matrices are stored; the supports are evaluated at the
    spin speed of each call (:meth:`support_terms`, :meth:`matrices`).

    Attributes
    ----------
    x : ndarray, shape (n_nodes,)
        Node positions, m, ascending from the left end.
    K : ndarray, shape (ndof, ndof)
        Stiffness matrix of the shaft alone (real symmetric), N/m on ``W``,
        N m/rad on ``Psi``; the supports come from :meth:`matrices`. (``K``,
        ``M``, ``Gp`` are properties: dense copies of :attr:`K_sparse`...)
    M : ndarray, shape (ndof, ndof)
        Mass matrix: shaft translational and rotary inertia, disk mass on ``W``
        (kg) and diametral inertia ``J_d`` on ``Psi`` (kg m^2); no support added mass.
    Gp : ndarray, shape (ndof, ndof)
        Polar ("gyroscopic") matrix: the rotary-inertia matrix of the shaft with
        ``rho I_p`` in place of ``rho I``, plus the disks' ``J_p`` on ``Psi``;
        it enters as ``Omega omega Gp``.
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
    layout : Layout
        The rotor's layout, whose supports are evaluated at each spin speed.
    support_station : ndarray of int, shape (n_supports,)
        Stations with a finite support and a free ``W``.
    support_dof : ndarray of int, shape (n_supports,)
        The free degree of freedom (``W``) of each of them.
    pedestal_shaft_dof, pedestal_dof : ndarray of int, shape (n_pedestals,)
        For each bearing on a pedestal (in the order of the layout's supports), the
        shaft's ``W`` under it and the pedestal's own degree of freedom (kind
        ``"P"``, appended after the shaft's; ``-1`` for a massless pedestal, whose
        stiffness is condensed into the bearing's, in series).
    amb_dofs : tuple of (int, int, int, int)
        For each magnetic bearing (in the order of the layout's supports): the shaft's
        ``W`` and its controller's states (kind ``"C"``, after the pedestals'): the
        integral ``q`` (``s q = W``), the filtered derivative ``v`` (``(1 + tau s) v =
        k_d s W``) and the lagged current ``i`` (``(1 + lag s) i = k_p W + k_ic q +
        v``); ``-1`` for a state the controller does not have.
    K_sparse, M_sparse, Gp_sparse : scipy.sparse.csr_matrix, shape (ndof, ndof)
        ``K``, ``M``, ``Gp`` in sparse (CSR) storage (the model's matrices are
        banded: ``O(ndof)`` entries), what the solvers of large models use; the
        dense :attr:`K`, :attr:`M`, :attr:`Gp` are made from them on first use.
    """

    x: np.ndarray
    K_sparse: Any
    M_sparse: Any
    Gp_sparse: Any
    dof_node: np.ndarray
    dof_kind: np.ndarray
    station_node: np.ndarray
    w_dof: np.ndarray
    psi_dof: np.ndarray
    layout: Layout
    support_station: np.ndarray
    support_dof: np.ndarray
    pedestal_shaft_dof: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    pedestal_dof: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    amb_dofs: tuple[tuple[int, int, int, int], ...] = ()

    @functools.cached_property
    def K(self) -> np.ndarray:
        """:attr:`K_sparse` as a dense read-only array (made on first use and kept)."""
        return _dense(self.K_sparse)

    @functools.cached_property
    def M(self) -> np.ndarray:
        """:attr:`M_sparse` as a dense read-only array (made on first use and kept)."""
        return _dense(self.M_sparse)

    @functools.cached_property
    def Gp(self) -> np.ndarray:
        """:attr:`Gp_sparse` as a dense read-only array (made on first use and kept)."""
        return _dense(self.Gp_sparse)

    def sparse(self) -> tuple[Any, Any, Any]:
        """``K``, ``M``, ``Gp`` as scipy.sparse CSR matrices (:attr:`K_sparse`...)."""
        return self.K_sparse, self.M_sparse, self.Gp_sparse

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.x)

    @property
    def n_dof(self) -> int:
        """Number of free (complex) degrees of freedom of one whirl component."""
        return len(self.dof_node)

    @property
    def n_elements(self) -> int:
        """Number of beam elements."""
        return len(self.x) - 1

    @property
    def field_element_length(self) -> np.ndarray:
        """Length of the (equal) elements of each field of the layout, m, shape (n,)."""
        return self.layout.length / np.diff(self.station_node)

    @property
    def isotropic(self) -> bool:
        """True if every support is isotropic (``K_c = C_c = M_c = 0``): ``ndof``
        unknowns suffice; otherwise the doubled form of ``2 ndof`` is used."""
        return self.layout.isotropic

    @property
    def tabulated(self) -> bool:
        """True if some support's coefficients depend on the spin speed."""
        return self.layout.tabulated

    @property
    def n_unknowns(self) -> int:
        """Size of the dynamic matrix: ``ndof`` (isotropic) or ``2 ndof`` (doubled)."""
        return self.n_dof if self.isotropic else 2 * self.n_dof

    @property
    def C(self) -> np.ndarray:
        """Damping matrix of the shaft: zero, N s/m (the bearings' damping comes with
        the supports, :meth:`matrices`)."""
        out = np.zeros_like(self.K)
        out.setflags(write=False)
        return out

    @property
    def damped(self) -> bool:
        """True if any damping acts on a free degree of freedom (at any spin speed)."""
        free = set(self.support_station.tolist())
        return any(
            b.damped for station, _, b in self.layout.supports if station in free and not b.rigid
        )

    def support_terms(self, spin: np.ndarray | float) -> SupportTerms:
        """Summed support coefficients at the supported free ``W`` (:attr:`support_dof`).

        Parameters
        ----------
        spin : float or array_like, shape (N,)
            Spin speeds, rad/s.

        Returns
        -------
        SupportTerms
            Arrays of shape (P, n_supports), ``P = N`` for tabulated supports, else 1:
            ``kd, kc`` (N/m), ``cd, cc`` (N s/m), ``md, mc`` (kg).
        """
        if not self.tabulated:
            return self._fixed_support_terms
        spins = np.atleast_1d(np.asarray(spin, dtype=float))
        # (A whirl table at the whirl frequency Omega: synchronous, docs/theory.md 12.)
        return self._picked(self.layout.support_terms(spins, synchronous=True))

    @functools.cached_property
    def _fixed_support_terms(self) -> SupportTerms:
        # (Supports that do not depend on the spin speed: worked out on first use and
        # kept, read-only, as the layout's.)
        terms = self._picked(self.layout.support_terms(np.zeros(1)))
        for name in _TERM_NAMES:
            getattr(terms, name).setflags(write=False)
        return terms

    def _picked(self, terms: SupportTerms) -> SupportTerms:
        pick = self.support_station
        return SupportTerms(**{name: getattr(terms, name)[:, pick] for name in _TERM_NAMES})

    def matrices(
        self, spin: np.ndarray | float, *, doubled: bool | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Stiffness, damping, mass and polar matrices with the supports at ``spin``.

        ``D(omega, Omega) = K + j omega C - omega^2 M + Omega omega G``.

        Parameters
        ----------
        spin : float or array_like, shape (N,)
            Spin speeds at which the supports are evaluated, rad/s.
        doubled : bool or None
            The doubled form over ``[u_A, u_B]`` (``2 ndof`` unknowns); ``None`` for
            the doubled form exactly when the model is anisotropic.

        Returns
        -------
        K, C, M, G : ndarray, shape (P, n, n)
            ``P = N`` for tabulated supports, else 1; ``n = ndof`` or ``2 ndof``.
            Isotropic: ``K = K_shaft + K_d``, ``C = C_d``, ``M = M + M_d`` on the
            supported ``W``, ``G = Gp``. Doubled: ``K = [[K_shaft + K_d, K_c],
            [conj(K_c), K_shaft + conj(K_d)]]`` (likewise ``C``, ``M``) and
            ``G = [[Gp, 0], [0, -Gp]]``. Units N/m, N s/m, kg, kg (per DOF products).
        """
        doubled = (not self.isotropic) if doubled is None else bool(doubled)
        terms = self.support_terms(spin)
        P = terms.kd.shape[0]
        n, d = self.n_dof, self.support_dof
        size = 2 * n if doubled else n
        out = []
        for base, direct, conjugate, sign in (
            (self.K, terms.kd, terms.kc, 1.0),
            (self.C, terms.cd, terms.cc, 1.0),
            (self.M, terms.md, terms.mc, 1.0),
            (self.Gp, None, None, -1.0),
        ):
            A = np.zeros((P, size, size), dtype=complex)
            A[:, :n, :n] = base
            if doubled:
                A[:, n:, n:] = sign * base
            if direct is not None:
                A[:, d, d] += direct
                if doubled:
                    assert conjugate is not None  # (given with every direct term)
                    A[:, n + d, n + d] += direct.conj()
                    A[:, d, n + d] += conjugate
                    A[:, n + d, d] += conjugate.conj()
            out.append(A)
        if self.pedestal_shaft_dof.size:
            out = self._with_pedestals(out, spin, doubled)
        if self.amb_dofs:
            out = self._with_ambs(out, doubled)
        K, C, M, G = out
        return K, C, M, G

    def _with_ambs(self, out: list, doubled: bool) -> list:
        """Add the magnetic bearings and their controllers' states (:attr:`amb_dofs`) to
        ``K, C``: the force ``-(-k_s W + k_i i)`` on the shaft with the current ``i``
        of the controller (rows of the states scaled by ``k_i`` for balance)."""
        terms = [b.amb for _, _, b in self.layout.supports if b.amb is not None]
        out = [A.copy() for A in out[:3]] + [out[3]]
        K, C = out[0], out[1]
        n = self.n_dof
        halves = (0, n) if doubled else (0,)
        for (a, q, v, i), amb in zip(self.amb_dofs, terms, strict=True):
            ki = amb.ki
            entries = []  # (matrix, row, column, value)
            if i >= 0:
                entries += [(K, a, a, -amb.ks), (K, a, i, ki)]
                entries += [(K, i, i, ki), (C, i, i, ki * amb.lag), (K, i, a, -ki * amb.kp)]
                current = i
            else:
                entries += [(K, a, a, -amb.ks + ki * amb.kp)]
                current = a
            if q >= 0:
                entries += [(C, q, q, ki * amb.ki_ctrl), (K, q, a, -ki * amb.ki_ctrl)]
                entries += [(K, current, q, (-1 if i >= 0 else 1) * ki * amb.ki_ctrl)]
            if v >= 0:
                entries += [(K, v, v, ki), (C, v, v, ki * amb.tau), (C, v, a, -ki * amb.kd)]
                entries += [(K, current, v, -ki if i >= 0 else ki)]
            elif amb.kd:
                entries += [(C, current, a, (-1 if i >= 0 else 1) * ki * amb.kd)]
            for matrix, row, column, value in entries:
                for h in halves:
                    matrix[:, h + row, h + column] += value
        return out

    def _with_pedestals(self, out: list, spin, doubled: bool) -> list:
        """Add the bearings on pedestals (docs/theory.md section 13) to ``K, C, M``: the
        bearing's matrices between the shaft's ``W`` and the pedestal's coordinate,
        the pedestal's between it and ground (a massless pedestal: the two stiffnesses
        in series on ``W``)."""
        terms = self.layout.support_terms(np.atleast_1d(np.asarray(spin, dtype=float)))
        pedestals = [t for t in terms.moving if isinstance(t, PedestalTerm)]
        n = self.n_dof
        P = max([out[0].shape[0]] + [t.bearing.shape[0] for t in pedestals])
        out = [np.array(np.broadcast_to(A, (P,) + A.shape[1:])) for A in out[:3]] + [out[3]]
        for a, p, term in zip(self.pedestal_shaft_dof, self.pedestal_dof, pedestals, strict=True):
            bearing = np.broadcast_to(term.bearing, (P, 3, 2, 2))
            pedestal = np.broadcast_to(term.pedestal, (P, 3, 2, 2))
            if p < 0:  # massless and undamped (rotorbeam.model): the springs in series
                kb, kp = bearing[:, 0], pedestal[:, 0]
                entries = [(0, a, a, kb @ np.linalg.solve(kb + kp, kp))]
            else:
                entries = []
                for kind in range(3):
                    b = bearing[:, kind]
                    entries += [
                        (kind, a, a, b),
                        (kind, p, p, b + pedestal[:, kind]),
                        (kind, a, p, -b),
                        (kind, p, a, -b),
                    ]
            for kind, i, j, matrix in entries:
                A = out[kind]
                direct, conjugate = split(matrix)
                A[:, i, j] += direct
                if doubled:
                    A[:, n + i, n + j] += direct.conj()
                    A[:, i, n + j] += conjugate
                    A[:, n + i, j] += conjugate.conj()
        return out

    def nodal(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nodal ``W`` and ``Psi`` from vectors over the free degrees of freedom.

        Parameters
        ----------
        u : array_like, shape (..., ndof)
            Values of the free degrees of freedom (m and rad) of one whirl component
            (for the doubled form, ``u[..., :ndof]`` and ``u[..., ndof:]`` separately).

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
        lengths: Any = (
            max_element_length
            if isinstance(max_element_length, np.ndarray)
            else [max_element_length]
        )
        for value in np.ravel(lengths):
            if isinstance(value, bool | np.bool_) or not isinstance(
                value, int | float | np.floating | np.integer
            ):
                raise field_error(
                    "max_element_length",
                    "must be a positive length in m, an array of them (one a field) or None",
                    value=max_element_length,
                )
            if not 0.0 < float(value) < math.inf:
                raise field_error(
                    "max_element_length",
                    "must be positive and finite (in m)",
                    value=max_element_length,
                )


def _fe_layout(rotor: Rotor | Layout) -> Layout:
    """The layout a model is built on; a foundation given by receptances is refused."""
    if isinstance(rotor, Rotor):
        lay = layout(rotor)
    elif isinstance(rotor, Layout):
        lay = rotor
    else:
        raise RotorbeamError(f"fe_model needs a Rotor or a Layout, not {type(rotor).__name__}")
    for _, i, b in lay.supports:
        if b.foundation is not None:
            raise field_error(
                f"bearings[{i + 1}].foundation",
                "a foundation given by measured receptances has values at real frequencies "
                "only: the finite-element model (the seeds and counts of every root search) "
                "needs a modal fit of it (give it as the bearing's pedestal: mass, stiffness "
                "and damping); the unbalance response uses the table",
            )
    return lay


def _element_counts(
    lay: Layout, elements_per_field: int, max_element_length: float | np.ndarray | None
) -> np.ndarray:
    """Elements in each field: at least ``elements_per_field``, none longer than allowed."""
    counts = np.full(lay.n_fields, int(elements_per_field))
    if max_element_length is not None:
        longest = np.asarray(max_element_length, dtype=float)
        if longest.ndim and longest.shape != (lay.n_fields,):
            raise field_error(
                "max_element_length",
                f"must be one length or one a field ({lay.n_fields}), not {longest.size}",
                value=max_element_length,
            )
        needed = np.ceil(lay.length / longest * (1.0 - 1e-12)).astype(int)
        counts = np.maximum(counts, needed)
    return counts


def _mesh(lay: Layout, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes: the stations, and equally spaced points inside each field.

    Returns the node positions (m), the node of each station and the field of each
    element.
    """
    pieces = [
        lay.x[i] + lay.length[i] * np.arange(counts[i]) / counts[i] for i in range(lay.n_fields)
    ]
    x = np.concatenate(pieces + [lay.x[-1:]])
    station_node = np.concatenate([[0], np.cumsum(counts)]).astype(int)
    x[station_node] = lay.x  # exact station positions
    field = np.repeat(np.arange(lay.n_fields), counts)
    return x, station_node, field


def _assembled(
    blocks: np.ndarray,
    diagonal: list[tuple[np.ndarray, np.ndarray]],
    rows: np.ndarray,
    columns: np.ndarray,
    dofs: np.ndarray,
):
    """The global matrix over the free ``dofs`` of the element ``blocks`` and ``diagonal``.

    Entry (i, j) of every element matrix is summed into (i, j) of the global one (a
    sparse matrix: the shaft's is banded, ``O(n)`` entries; an entry gets at most two
    elements' terms, whose sum does not depend on their order); ``diagonal`` holds the
    disks' terms, ``(indices, values)`` on the full nodal unknowns.
    """
    from scipy.sparse import coo_matrix, csr_matrix, diags  # (imported on use)

    n_full = 2 * (blocks.shape[0] + 1)  # two unknowns a node, one more node than elements
    if n_full <= DENSE_ASSEMBLY_DOF:
        # Small: the dense scatter is cheaper than scipy.sparse's overheads.
        flat = rows * n_full + columns
        dense = np.bincount(flat, weights=blocks.reshape(-1), minlength=n_full * n_full)
        dense = dense.reshape(n_full, n_full)
        for where, value in diagonal:
            dense[where, where] += value
        dense = dense if dofs.size == n_full else dense[np.ix_(dofs, dofs)]
        return csr_matrix(0.5 * (dense + dense.T))
    total = coo_matrix(
        (blocks.reshape(-1), (rows, columns)), shape=(n_full, n_full)
    ).tocsr()  # (duplicates summed)
    total.sum_duplicates()
    if diagonal:
        # The disks' terms after the shaft's, as the dense assembly adds them.
        extra = np.zeros(n_full)
        for where, value in diagonal:
            np.add.at(extra, where, value)
        total = (total + diags(extra, format="csr")).tocsr()
    out = total if dofs.size == n_full else total[dofs][:, dofs]
    out = (0.5 * (out + out.T)).tocsr()  # the shaft and disks only: real symmetric
    out.sort_indices()
    return out


def _shaft_and_disks(lay: Layout, x: np.ndarray, station_node: np.ndarray, field: np.ndarray):
    """Stiffness, mass and gyroscopic matrices of the shaft and disks (sparse).

    Returns ``K``, ``M``, ``G`` over the free unknowns, the free nodal unknowns
    (``dofs``) and the index of each nodal unknown among them (-1 if held rigidly).
    """
    element_length = np.diff(x)
    # The rotary-inertia matrix is linear in rho I: the one of unit density gives both
    # the rotary inertia (rho I) and the gyroscopic matrix (rho I_p).
    Ke, Mt, unit = element_matrices(
        element_length,
        lay.bending_stiffness[field],
        lay.shear_stiffness[field],
        (lay.rho * lay.area)[field],
        np.ones(len(field)),
    )
    Mr = (lay.rho * lay.rotary)[field][:, None, None] * unit
    Gr = (lay.rho * lay.polar)[field][:, None, None] * unit
    n_full = 2 * len(x)
    index = 2 * np.arange(len(field))[:, None] + np.arange(4)[None, :]
    rows = np.broadcast_to(index[:, :, None], (len(field), 4, 4)).reshape(-1)
    columns = np.broadcast_to(index[:, None, :], (len(field), 4, 4)).reshape(-1)
    w = 2 * station_node
    psi = w + 1
    free = np.ones(n_full, dtype=bool)
    free[w[lay.rigid]] = False
    dofs = np.flatnonzero(free)
    new_index = np.full(n_full, -1)
    new_index[dofs] = np.arange(len(dofs))
    K_s = _assembled(Ke, [], rows, columns, dofs)
    M_s = _assembled(Mt + Mr, [(w, lay.mass), (psi, lay.Jd)], rows, columns, dofs)
    G_s = _assembled(Gr, [(psi, lay.Jp)], rows, columns, dofs)
    return K_s, M_s, G_s, dofs, new_index


def _pedestal_dofs(lay: Layout, station_node: np.ndarray, new_index: np.ndarray, size: int):
    """The bearings on pedestals (docs/theory.md section 13).

    One more unknown per pedestal with mass, numbered from ``size`` (after the
    shaft's; its matrices come with the supports). Returns the shaft unknown under
    each pedestal, each pedestal's own unknown (-1 if massless) and the node of each
    added unknown.
    """
    on_pedestal = [(j, b) for j, _, b in lay.supports if b.pedestal is not None and not b.rigid]
    pedestal_shaft_dof = np.array(
        [new_index[2 * station_node[j]] for j, _ in on_pedestal], dtype=int
    )
    massive = np.array(
        [b.pedestal is not None and not b.pedestal.massless for _, b in on_pedestal],
        dtype=np.bool_,
    )
    pedestal_dof = np.full(len(on_pedestal), -1, dtype=int)
    pedestal_dof[massive] = size + np.arange(int(massive.sum()))
    nodes = station_node[[j for j, _ in on_pedestal]][massive]
    return pedestal_shaft_dof, pedestal_dof, nodes


def _controller_dofs(lay: Layout, station_node: np.ndarray, new_index: np.ndarray, size: int):
    """The magnetic bearings' controller states, numbered from ``size``.

    Returns, per magnetic bearing, ``(shaft unknown, integral, derivative filter,
    lag)`` (-1 for a state it has not) and the node of each added unknown.
    """
    amb_dofs = []
    nodes = []
    for j, _, b in lay.supports:
        if b.amb is None:
            continue
        states = [b.amb.ki_ctrl != 0, b.amb.kd != 0 and b.amb.tau != 0, b.amb.lag != 0]
        index = []
        for present in states:
            index.append(size if present else -1)
            size += int(present)
        amb_dofs.append((int(new_index[2 * station_node[j]]), *index))
        nodes.append(np.full(sum(i >= 0 for i in index), station_node[j]))
    return amb_dofs, nodes


def fe_model(
    rotor: Rotor | Layout,
    *,
    elements_per_field: int = 4,
    max_element_length: float | np.ndarray | None = None,
) -> FEModel:
    """Build the finite-element model of a rotor.

    Every field of the rotor's layout (the uniform piece between two neighbouring
    stations) is cut into equal elements: ``elements_per_field`` of them, or more
    if that is needed to keep every element no longer than ``max_element_length``.
    Every station is a node. The supports are kept as the layout's bearings and
    evaluated at the spin speed of each later call.

    Parameters
    ----------
    rotor : Rotor or Layout
        The rotor, or its :func:`~rotorbeam.layout.layout`.
    elements_per_field : int
        Least number of elements in each field (>= 1).
    max_element_length : float, ndarray or None
        Longest element allowed, m, on the whole shaft or in each field (an array of
        the layout's ``n_fields``); ``None`` for no limit.

    Returns
    -------
    FEModel

    Raises
    ------
    RotorbeamError
        For bad options, or a rotor that its supports do not hold: the stiffness
        with the symmetric part of every support's stiffness matrix at zero spin
        (the first row of a table) is not positive definite.
    """
    _check_options(elements_per_field, max_element_length)
    lay = _fe_layout(rotor)
    counts = _element_counts(lay, elements_per_field, max_element_length)
    x, station_node, field = _mesh(lay, counts)
    K_s, M_s, G_s, dofs, new_index = _shaft_and_disks(lay, x, station_node, field)
    finite = sorted({station for station, _, b in lay.supports if not b.rigid})
    support_station = np.array([s for s in finite if not lay.rigid[s]], dtype=int)
    support_dof = new_index[2 * station_node[support_station]]
    pedestal_shaft_dof, pedestal_dof, pedestal_nodes = _pedestal_dofs(
        lay, station_node, new_index, len(dofs)
    )
    extra = len(pedestal_nodes)
    if extra:
        K_s, M_s, G_s = (_padded(m, extra) for m in (K_s, M_s, G_s))
    dof_node = np.concatenate([dofs // 2, pedestal_nodes])
    dof_kind = np.concatenate(
        [np.where(dofs % 2 == 0, W_DOF, PSI_DOF), np.full(extra, PEDESTAL_DOF)]
    )
    # Magnetic bearings: their controllers' states after the pedestals'.
    amb_dofs, controller_nodes = _controller_dofs(lay, station_node, new_index, len(dof_node))
    added = sum(len(n) for n in controller_nodes)
    if added:
        K_s, M_s, G_s = (_padded(m, added) for m in (K_s, M_s, G_s))
        dof_node = np.concatenate([dof_node] + controller_nodes)
        dof_kind = np.concatenate([dof_kind, np.full(added, CONTROLLER_DOF)])
    arrays = dict(
        x=x,
        dof_node=dof_node.astype(int),
        dof_kind=dof_kind,
        pedestal_shaft_dof=pedestal_shaft_dof,
        pedestal_dof=pedestal_dof,
        station_node=station_node,
        w_dof=new_index[0::2],
        psi_dof=new_index[1::2],
        support_station=support_station,
        support_dof=support_dof,
    )
    for array in arrays.values():
        array.setflags(write=False)
    model = FEModel(
        layout=lay,
        amb_dofs=tuple(amb_dofs),
        K_sparse=K_s,
        M_sparse=M_s,
        Gp_sparse=G_s,
        **arrays,
    )
    if not amb_dofs:  # (magnetic bearings hold the rotor by their controllers' action)
        _check_held(model)
    return model


def _padded(matrix, extra: int):
    """``matrix`` (sparse) with ``extra`` zero rows and columns appended."""
    out = matrix.copy()
    out.resize((matrix.shape[0] + extra, matrix.shape[1] + extra))
    return out.tocsr()


def _dense(matrix) -> np.ndarray:
    """The dense (read-only) copy of a sparse matrix of the model."""
    out = matrix.toarray()
    out.setflags(write=False)
    return out


#: Models of at most this many nodal DOFs (two a node) are assembled dense, then
#: stored sparse (measured: 0.6 against 2.7 ms for the 50 unknowns of the paper
#: rotor; 49 against 8 ms at 810).
DENSE_ASSEMBLY_DOF = 400
#: Models with more free unknowns than this are checked by a banded (sparse)
#: Cholesky factorisation, whose cost is linear in their size (dense: cubic, 12 s
#: at 8000 unknowns).
SPARSE_HELD_DOF = 400


def _check_held(model: FEModel) -> None:
    """Raise unless the shaft with the symmetric part of the support stiffness (at
    zero spin, the first row of a table) is positive definite."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)
        terms = model.support_terms(0.0)
        if model.pedestal_shaft_dof.size:
            # With the pedestals: the Hermitian part of the (doubled) stiffness.
            K = model.matrices(0.0, doubled=not model.isotropic)[0][0]
            _cholesky_or_raise(0.5 * (K + K.conj().T))
            return
    n, d = model.n_dof, model.support_dof
    if model.n_unknowns > SPARSE_HELD_DOF:
        _sparse_check_held(model, terms)
        return
    if model.isotropic:
        K = model.K.copy()
        K[d, d] += terms.kd[0].real
        _cholesky_or_raise(K)
        return
    # The symmetric part of [[kyy, kyz], [kzy, kzz]] has the direct part Re K_d and
    # the conjugate part K_c: the doubled Hermitian stiffness.
    K = np.zeros((2 * n, 2 * n), dtype=complex)
    K[:n, :n] = K[n:, n:] = model.K
    K[d, d] += terms.kd[0].real
    K[n + d, n + d] += terms.kd[0].real
    K[d, n + d] += terms.kc[0]
    K[n + d, d] += terms.kc[0].conj()
    _cholesky_or_raise(K)


def _sparse_check_held(model: FEModel, terms: SupportTerms) -> None:
    """:func:`_check_held` on the sparse matrices (no pedestals): the same matrix, by
    a banded Cholesky factorisation."""
    from scipy.sparse import block_diag, coo_matrix  # (imported on use)

    n, d = model.n_dof, model.support_dof
    K = model.sparse()[0]
    kd = terms.kd[0].real
    if model.isotropic:
        K = K + coo_matrix((kd, (d, d)), shape=(n, n))
    else:
        kc = terms.kc[0]
        rows = np.concatenate([d, n + d, d, n + d])
        columns = np.concatenate([d, n + d, n + d, d])
        values = np.concatenate([kd, kd, kc, kc.conj()]).astype(complex)
        K = block_diag([K, K]).astype(complex) + coo_matrix(
            (values, (rows, columns)), shape=(2 * n, 2 * n)
        )
    if not is_positive_definite(K):
        _cholesky_or_raise(None)


def _cholesky_or_raise(K: np.ndarray | None) -> None:
    """Raise the "not held" error unless ``K`` is positive definite (``None``: raise)."""
    try:
        if K is None:
            raise np.linalg.LinAlgError
        np.linalg.cholesky(K)
    except np.linalg.LinAlgError:
        raise RotorbeamError(
            "the stiffness matrix is not positive definite: the rotor is not held by its "
            "supports (it needs support stiffness k > 0 at two or more positions, in both "
            "lateral directions)"
        ) from None


def dynamic_matrix(
    model: FEModel,
    omega: np.ndarray | complex,
    spin: np.ndarray | float,
    *,
    doubled: bool | None = None,
) -> np.ndarray:
    """Dynamic matrix ``D = K + j omega C - omega^2 M + Omega omega G`` for a batch.

    The supports are evaluated at each spin speed. For an isotropic model
    ``D`` acts on the ``ndof`` amplitudes ``u``; for an anisotropic one (or with
    ``doubled=True``) it is the doubled matrix over ``[u_A, u_B]`` (docs/theory.md
    section 8)::

        D2 = [[D(omega, +Omega) + S_d,  S_c],
              [conj(S_c),  D(omega, -Omega) + conj(S_d)]]

    with the shaft's ``D``, the direct supports ``S_d = K_d + j omega C_d - omega^2 M_d``
    and the coupling ``S_c = K_c + j omega C_c - omega^2 M_c`` on the supported ``W``
    (``conj`` of the coefficients only, not of ``omega``).

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    omega : array_like, shape (N,)
        Signed whirl frequency, rad/s (``> 0`` forward, ``< 0`` backward); may be complex.
    spin : array_like, shape (N,)
        Spin speed ``Omega``, rad/s; broadcast against ``omega``.
    doubled : bool or None, keyword-only
        Force the doubled form (``True``) or the single form (``False``: only for an
        isotropic model); ``None`` picks the doubled form exactly for anisotropic models.

    Returns
    -------
    ndarray of complex, shape (N, n, n)
        ``n = ndof`` (single form) or ``2 ndof`` (doubled, unknowns ``[u_A, u_B]``).
        ``D u = F`` with the nodal forces ``F`` (N on ``W``, N m on ``Psi``) and
        amplitudes ``u`` (m, rad); in the doubled form an excitation
        ``F exp(j omega t)`` acts on the ``A`` half only.

    Raises
    ------
    RotorbeamError
        For non-finite input, or ``doubled=False`` on an anisotropic model.
    """
    omega, spin = np.broadcast_arrays(
        np.atleast_1d(np.asarray(omega, dtype=complex)),
        np.atleast_1d(np.asarray(spin, dtype=float)),
    )
    if omega.ndim != 1:
        raise RotorbeamError("omega and spin must be scalars or one-dimensional arrays")
    if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(spin))):
        raise RotorbeamError("whirl frequencies and spin speeds must be finite numbers")
    if doubled is None:
        doubled = not model.isotropic
    elif not doubled and not model.isotropic:
        raise RotorbeamError(
            "an anisotropic model couples forward and backward whirl: it has only the "
            "doubled dynamic matrix (doubled=True or None)"
        )
    w = omega[:, None, None]
    W = omega[:, None]
    if model.pedestal_shaft_dof.size:
        # Bearings on pedestals: the full matrices (their blocks are not diagonal).
        K, C, M, G = model.matrices(spin, doubled=doubled)
        return K + 1j * w * C - w**2 * M + (spin[:, None, None] * w) * G
    n, d = model.n_dof, model.support_dof
    shaft = model.K - w**2 * model.M
    gyro = (spin[:, None, None] * w) * model.Gp
    terms = model.support_terms(spin)
    direct = terms.kd + 1j * W * terms.cd - W**2 * terms.md
    if not doubled:
        D = shaft + gyro
        D[:, d, d] += direct
        return D
    direct_b = terms.kd.conj() + 1j * W * terms.cd.conj() - W**2 * terms.md.conj()
    coupling = terms.kc + 1j * W * terms.cc - W**2 * terms.mc
    coupling_b = terms.kc.conj() + 1j * W * terms.cc.conj() - W**2 * terms.mc.conj()
    D = np.zeros((len(omega), 2 * n, 2 * n), dtype=complex)
    D[:, :n, :n] = shaft + gyro
    D[:, n:, n:] = shaft - gyro
    D[:, d, d] += direct
    D[:, n + d, n + d] += direct_b
    D[:, d, n + d] += coupling
    D[:, n + d, d] += coupling_b
    return D


def checked_direction(direction: object) -> Direction:
    """``direction`` if it is one of :data:`DIRECTIONS`, else an error naming it."""
    if direction not in DIRECTIONS:
        allowed = ", ".join(repr(d) for d in DIRECTIONS)
        raise field_error("direction", f"must be one of {allowed}", value=direction)
    return cast(Direction, str(direction))
