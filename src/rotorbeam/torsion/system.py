"""The bounded system matrix of a network, its null vectors and its solution.

The unknowns are the angle (axial displacement) ``u_j`` of every station and one
load per member: a segment's or spring's internal torque (force) ``T_e`` at its
end ``a``, a mesh's torque ``lambda_e`` (referred to the shaft of ``a``). The
equations are one per member and one per station:

- segment or spring ``a -> b``: ``c u_a + h T_e - u_b = 0`` (:mod:`rotorbeam.torsion.field`;
  a spring has ``c = 1``, ``h = 1 / k``);
- mesh: ``u_a + u_b / n - lambda_e / k = 0`` (rigid: ``u_b = -n u_a``);
- station ``j``: ``sum_{a_e = j} T_e - sum_{b_e = j} (-g u_a + c T_e) - sum_{mesh a = j}
  lambda_e - sum_{mesh b = j} lambda_e / n + (omega^2 I_j - k_j - j omega c_j) u_j =
  -F_j`` (``F_j``: the external torque on the station); a clamped station's equation
  is ``u_j = 0``.

Every entry is bounded at every frequency (no pole: the clamped frequencies of the
members are ordinary points), so the null vectors at a natural frequency (an SVD)
give the mode shapes even where a mode is clamped at every station, and the same
matrix with a right-hand side gives the forced response. The loads are scaled by a
reference stiffness so that the columns are of one size.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from rotorbeam.torsion.count import member_coefficients
from rotorbeam.torsion.field import coefficients
from rotorbeam.torsion.network import MESH, SEGMENT, Network

__all__ = [
    "reference_stiffness",
    "with_loss",
    "triplets",
    "system_matrix",
    "null_vectors",
    "sample_points",
    "along",
]


def reference_stiffness(net: Network) -> float:
    """A typical stiffness of the network (the median ``s / L`` of its segments)."""
    seg = net.member == SEGMENT
    return float(np.median(net.rigidity[seg] / net.length[seg]))


def triplets(
    net: Network, omega: np.ndarray, *, damped: bool = False, loss: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The non-zero entries of the system matrix (module doc) at each ``omega`` (F,).

    Returns rows (K,), columns (K,) and values (F, K), duplicates to be summed.
    ``damped`` adds the supports' and springs' viscous damping (complex values);
    ``loss`` is a loss factor ``eta`` on every stiffness (``k (1 + j eta)``).
    """
    omega = np.atleast_1d(omega)
    n, m = net.n_nodes, net.n_members
    scale = reference_stiffness(net)
    if loss:
        net = with_loss(net, loss)
    complex_ = damped or bool(loss)
    c, g, h = member_coefficients(net, omega.astype(complex) if complex_ else omega, damped=damped)
    size = omega.size
    ones = np.ones((size, 1))
    rows, cols, values = [], [], []

    def put(r, cl, v):
        rows.append(np.asarray(r))
        cols.append(np.asarray(cl))
        values.append(np.broadcast_to(v, (size, np.size(r))))

    e_all = np.arange(m)
    mesh = net.member == MESH
    e, o = e_all[~mesh], ~mesh
    put(e, net.a[o], c[:, o])
    put(e, net.b[o], -ones)
    put(e, n + e, h[:, o] * scale)
    put(m + net.a[o], n + e, ones)
    put(m + net.b[o], net.a[o], g[:, o] / scale)
    put(m + net.b[o], n + e, -c[:, o])
    e = e_all[mesh]
    put(e, net.a[mesh], ones)
    put(e, net.b[mesh], 1.0 / net.ratio[mesh] * ones)
    put(e, n + e, -h[:, mesh] * scale)
    put(m + net.a[mesh], n + e, -ones)
    put(m + net.b[mesh], n + e, -1.0 / net.ratio[mesh] * ones)
    clamped = np.isinf(net.ground_stiffness)
    k = np.where(clamped, 0.0, net.ground_stiffness) * (1.0 + 1j * loss if loss else 1.0)
    diagonal = omega[:, None] ** 2 * net.inertia - k
    if damped:
        diagonal = diagonal - 1j * omega[:, None] * net.ground_damping
    nodes = np.arange(n)
    put(m + nodes, nodes, diagonal / scale)
    rows_, cols_ = np.concatenate(rows), np.concatenate(cols)
    values_ = np.concatenate(values, axis=1)
    # A clamped station's equation is u_j = 0.
    held = np.isin(rows_, m + np.flatnonzero(clamped))
    fixed = np.flatnonzero(clamped)
    rows_ = np.concatenate([rows_[~held], m + fixed])
    cols_ = np.concatenate([cols_[~held], fixed])
    values_ = np.concatenate([values_[:, ~held], np.ones((size, fixed.size))], axis=1)
    if not complex_:
        values_ = np.real(values_)
    return rows_, cols_, values_


def system_matrix(
    net: Network, omega: np.ndarray, *, damped: bool = False, loss: float = 0.0
) -> np.ndarray:
    """The dense system matrix at each ``omega`` (F,): shape (F, n + m, n + m)."""
    rows, cols, values = triplets(net, omega, damped=damped, loss=loss)
    size = net.n_nodes + net.n_members
    matrix = np.zeros((values.shape[0], size, size), dtype=values.dtype)
    np.add.at(matrix, (slice(None), rows, cols), values)
    return matrix


def with_loss(net: Network, loss: float) -> Network:
    """The network with every member's stiffness times ``1 + j loss`` (rigid ones stay
    inf; the supports to ground are the caller's)."""
    factor = 1.0 + 1j * loss
    rigid = np.isinf(net.stiffness)
    stiffness = np.where(rigid, np.inf, np.where(rigid, 0.0, net.stiffness) * factor)
    return replace(net, rigidity=net.rigidity * factor, stiffness=stiffness)


def null_vectors(
    net: Network, omega: np.ndarray, count: np.ndarray, *, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """``count[i]`` orthonormal null vectors of the system matrix at each ``omega[i]``.

    One step of inverse iteration on the sparse LU factors of the matrix at the root
    (a block of ``count[i]`` seeded random vectors, solved, then orthonormalized): at a
    root to a few ulps ``H^-1 ~ x y^T / sigma`` amplifies the null space by ``1 / eps``,
    so one step leaves the vectors exact to round-off. (A second step would multiply
    by ``y^T x``, which the system matrix, not symmetric, may have near 0.) One sparse
    LU per root, each O(n).

    Returns
    -------
    vectors : ndarray, shape (F, n + m, max count)
        Padded with zeros past ``count[i]``.
    residual : ndarray, shape (F,)
        ``max |H q| / max |H|`` over the vectors ``q`` (largest entry 1) of each root.
    """
    # SciPy's sparse LU is imported when a mode shape is asked for: ``import rotorbeam``
    # loads no SciPy (as rotorbeam.fem.eigen does for ARPACK).
    from scipy.sparse import csc_matrix

    omega = np.atleast_1d(omega)
    rows, cols, values = triplets(net, omega)
    size = net.n_nodes + net.n_members
    top = int(np.max(count)) if np.size(count) else 0
    out = np.zeros((omega.size, size, top))
    residual = np.zeros(omega.size)
    rng = np.random.default_rng(seed)
    for i in range(omega.size):  # one sparse factorization per root
        matrix = csc_matrix((values[i], (rows, cols)), shape=(size, size))
        matrix.sum_duplicates()
        lu = _factor(matrix, net, omega[i])
        block = rng.standard_normal((size, int(count[i])))
        block = np.linalg.qr(lu.solve(block))[0]
        peak = np.max(np.abs(block), axis=0)
        out[i, :, : block.shape[1]] = block
        scaled = block / peak
        residual[i] = float(np.max(np.abs(matrix @ scaled)) / np.max(np.abs(matrix.data)))
    return out, residual


def _factor(matrix: Any, net: Network, omega: float) -> Any:
    """The sparse LU of ``matrix``; an exactly singular one is refactored a few ulps off."""
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu

    try:
        return splu(matrix)
    except RuntimeError:  # "Factor is exactly singular": move the root by 8 ulps
        rows, cols, values = triplets(net, np.array([omega + 8 * np.spacing(omega)]))
        return splu(csc_matrix((values[0], (rows, cols)), shape=matrix.shape))


def sample_points(net: Network, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Where :func:`along` evaluates: each segment's member index and the distance from its
    end ``a`` (m), about ``resolution`` points per shaft, both ends of every segment."""
    seg = net.segments
    members, offsets = [], []
    for shaft in np.unique(net.node_shaft[net.a[seg]]):
        mine = seg[net.node_shaft[net.a[seg]] == shaft]
        total = float(np.sum(net.length[mine]))
        for e in mine:
            points = max(2, int(np.ceil(resolution * net.length[e] / total)) + 1)
            members.append(np.full(points, e))
            offsets.append(np.linspace(0.0, net.length[e], points))
    return np.concatenate(members), np.concatenate(offsets)


def along(
    net: Network,
    omega: np.ndarray,
    state: np.ndarray,
    resolution: int = 400,
    *,
    loss: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The angle and internal torque along every segment from a state of the unknowns.

    Parameters
    ----------
    net : Network
    omega : ndarray, shape (F,)
    state : ndarray, shape (F, n + m)
        Station angles, then member loads divided by :func:`reference_stiffness`.
    resolution : int
        About how many points per shaft (both ends of every segment included).
    loss : float
        The loss factor the state was solved with.

    Returns
    -------
    x : ndarray, shape (P,)
        Positions on their shafts, m.
    shaft : ndarray of int, shape (P,)
        Each position's shaft, from 0.
    segment : ndarray of int, shape (P,)
        Each position's member.
    u, load : ndarray, shape (F, P)
        Angle (displacement) and internal torque (force) there.
    """
    omega = np.atleast_1d(omega)
    n = net.n_nodes
    scale = reference_stiffness(net)
    segment, offset = sample_points(net, resolution)
    rigidity = net.rigidity[segment] * (1.0 + 1j * loss if loss else 1.0)
    c, g, h = coefficients(
        omega.astype(complex) if np.iscomplexobj(state) else omega,
        rigidity,
        net.line_inertia[segment],
        offset,
    )
    ua = state[:, net.a[segment]]  # (F, P)
    ta = state[:, n + segment] * scale
    u = c * ua + h * ta
    load = -g * ua + c * ta
    x = net.node_x[net.a[segment]] + offset
    return x, net.node_shaft[net.a[segment]], segment, u, load
