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

import numpy as np

from rotorbeam.torsion.count import member_coefficients
from rotorbeam.torsion.field import coefficients
from rotorbeam.torsion.network import MESH, SEGMENT, Network

__all__ = [
    "reference_stiffness",
    "system_matrix",
    "null_vectors",
    "solve",
    "sample_points",
    "along",
]


def reference_stiffness(net: Network) -> float:
    """A typical stiffness of the network (the median ``s / L`` of its segments)."""
    seg = net.member == SEGMENT
    return float(np.median(net.rigidity[seg] / net.length[seg]))


def system_matrix(
    net: Network, omega: np.ndarray, *, damped: bool = False, loss: float = 0.0
) -> np.ndarray:
    """The system matrix at each ``omega`` (F,): shape (F, n + m, n + m) (module doc).

    ``damped`` adds the supports' and springs' viscous damping (complex matrix);
    ``loss`` is a loss factor ``eta`` on every stiffness (``k (1 + j eta)``).
    """
    omega = np.atleast_1d(omega)
    n, m = net.n_nodes, net.n_members
    scale = reference_stiffness(net)
    if loss:
        net = _lossy(net, loss)
    complex_ = damped or bool(loss)
    c, g, h = member_coefficients(net, omega.astype(complex) if complex_ else omega, damped=damped)
    dtype = complex if complex_ else float
    matrix = np.zeros((omega.size, m + n, n + m), dtype=dtype)
    rows = np.arange(m)
    mesh = net.member == MESH
    other = ~mesh
    e = rows[other]
    matrix[:, e, net.a[other]] += c[:, other]
    matrix[:, e, net.b[other]] -= 1.0
    matrix[:, e, n + e] += h[:, other] * scale
    e = rows[mesh]
    matrix[:, e, net.a[mesh]] += 1.0
    matrix[:, e, net.b[mesh]] += 1.0 / net.ratio[mesh]
    matrix[:, e, n + e] -= h[:, mesh] * scale
    # Station equations (divided by the reference stiffness).
    e = rows[other]
    np.add.at(matrix, (slice(None), m + net.a[other], n + e), 1.0)
    np.add.at(matrix, (slice(None), m + net.b[other], net.a[other]), g[:, other] / scale)
    np.add.at(matrix, (slice(None), m + net.b[other], n + e), -c[:, other])
    e = rows[mesh]
    np.add.at(matrix, (slice(None), m + net.a[mesh], n + e), -1.0)
    np.add.at(matrix, (slice(None), m + net.b[mesh], n + e), -1.0 / net.ratio[mesh])
    clamped = np.isinf(net.ground_stiffness)
    k = np.where(clamped, 0.0, net.ground_stiffness) * (1.0 + 1j * loss if loss else 1.0)
    diagonal = omega[:, None] ** 2 * net.inertia - k
    if damped:
        diagonal = diagonal - 1j * omega[:, None] * net.ground_damping
    nodes = np.arange(n)
    matrix[:, m + nodes, nodes] += diagonal / scale
    held = np.flatnonzero(clamped)
    matrix[:, m + held, :] = 0.0
    matrix[:, m + held, held] = 1.0
    return matrix


def _lossy(net: Network, loss: float) -> Network:
    """The network with every stiffness times ``1 + j loss`` (supports apart)."""
    factor = 1.0 + 1j * loss
    return replace(net, rigidity=net.rigidity * factor, stiffness=net.stiffness * factor)


def null_vectors(matrix: np.ndarray, count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ``count[i]`` right singular vectors of smallest singular value of each matrix.

    Returns the vectors (F, N, max count) (padded with zeros) and the smallest
    singular value over the largest of each matrix (F,).
    """
    _, sigma, vh = np.linalg.svd(matrix)
    vectors = np.conj(np.swapaxes(vh, -1, -2))[..., ::-1]  # smallest singular value first
    top = int(np.max(count)) if np.size(count) else 0
    out = np.zeros(vectors.shape[:-1] + (top,), dtype=vectors.dtype)
    for j in range(top):
        keep = np.asarray(count) > j
        out[keep, :, j] = vectors[keep, :, j]
    return out, sigma[..., -1] / sigma[..., 0]


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """The solution of ``matrix x = rhs`` at every frequency: shapes (F, N, N), (F, N)."""
    return np.linalg.solve(matrix, rhs[..., None])[..., 0]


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
