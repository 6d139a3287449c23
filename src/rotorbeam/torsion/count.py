"""How many natural frequencies lie below ``omega``: the Wittrick-Williams count.

For an undamped network (:mod:`rotorbeam.torsion.network`) the number of natural
frequencies strictly below ``omega`` is

    J(omega) = J_0(omega) + s{D(omega)},

the number ``J_0`` of frequencies of the members with every station clamped
(:func:`rotorbeam.torsion.field.clamped_count`) plus the number ``s`` of negative
eigenvalues of the assembled exact dynamic stiffness ``D``. ``s`` is counted here by
eliminating the stations leaves first (a Gauss elimination of ``D`` in tree order,
whose pivots have the signs of the eigenvalues' count by Sylvester's law of
inertia), and each elimination is written with the members' bounded coefficients
``c, g, h`` so that nothing cancels near a pole of ``D``:

- the subtree hanging from a station ``v`` is held by its condensed dynamic stiffness
  ``Z_v = P_v / Q_v`` (a projective pair, so a clamped subtree is ``Q = 0``, not inf);
- through the member to its parent it becomes ``Z' = (c P - g Q) / (c Q + h P)``;
- the parent's own ``k - omega^2 I`` and the children's ``Z'`` add;
- eliminating ``v`` with its parent clamped adds the pivot's sign
  ``[Z_v + D_vv < 0] = [h (c Q + h P) < 0]`` and the member's ``J_0``; the root's pivot
  ``[Z_root < 0]`` ends the count.

A mesh refers the child's stiffness to the parent's shaft (``n^2`` or ``1 / n^2``)
before its mesh spring. Everything is vectorized over the frequencies; the loop is
over the stations, once.
"""

from __future__ import annotations

import numpy as np

from rotorbeam.torsion.field import clamped_count, coefficients
from rotorbeam.torsion.network import MESH, SEGMENT, Network

__all__ = ["member_coefficients", "sturm_count"]


def member_coefficients(
    net: Network, omega: np.ndarray, *, damped: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``c``, ``g``, ``h`` of every member at ``omega`` (F,), each (F, m).

    A spring (or mesh spring) is ``c = 1, g = 0, h = 1 / k`` (0 when rigid); with
    ``damped`` its ``k`` is ``k + j omega c_damping`` (complex).
    """
    omega = np.atleast_1d(omega)
    shape = (omega.size, net.n_members)
    dtype = complex if (damped or np.iscomplexobj(omega)) else float
    c = np.ones(shape, dtype=dtype)
    g = np.zeros(shape, dtype=dtype)
    h = np.zeros(shape, dtype=dtype)
    seg = net.member == SEGMENT
    if np.any(seg):
        cs, gs, hs = coefficients(omega, net.rigidity[seg], net.line_inertia[seg], net.length[seg])
        c[:, seg], g[:, seg], h[:, seg] = cs, gs, hs
    spring = ~seg
    if np.any(spring):
        k = net.stiffness[spring] + (
            1j * omega[:, None] * net.damping[spring] if damped else 0.0 * omega[:, None]
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            h[:, spring] = np.where(np.isinf(net.stiffness[spring]), 0.0, 1.0 / k)
    return c, g, h


def _normalize(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(p, q) / |(p, q)|`` with ``q >= 0`` (and ``p = 1`` where ``q = 0``)."""
    r = np.hypot(p, q)
    flip = (q < 0) | ((q == 0) & (p < 0))
    r = np.where(flip, -r, r)
    return p / r, q / r


def sturm_count(net: Network, omega: np.ndarray) -> np.ndarray:
    """The number of undamped natural frequencies strictly below each ``omega``.

    Parameters
    ----------
    net : Network
        The stations and members.
    omega : ndarray, shape (F,)
        Frequencies, rad/s, >= 0.

    Returns
    -------
    ndarray of int, shape (F,)
        ``J(omega)`` (module doc); the rigid-body mode at 0 counts for every
        ``omega > 0``.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    c, g, h = member_coefficients(net, omega)
    seg = np.flatnonzero(net.member == SEGMENT)
    j0 = np.zeros((omega.size, net.n_members), dtype=np.int64)
    if seg.size:
        j0[:, seg] = clamped_count(omega, net.rigidity[seg], net.line_inertia[seg], net.length[seg])
    clamped = np.isinf(net.ground_stiffness)
    stiffness = np.where(clamped, 0.0, net.ground_stiffness)
    p = stiffness[:, None] - omega[None, :] ** 2 * net.inertia[:, None]  # (n, F)
    q = np.ones_like(p)
    p[clamped] = 1.0
    q[clamped] = 0.0
    count = np.zeros(p.shape, dtype=np.int64)
    for v in net.order:
        e, u = net.parent_member[v], net.parent[v]
        pv, qv = _normalize(p[v], q[v])
        if net.member[e] == MESH:
            n2 = net.ratio[e] ** 2
            if v == net.b[e]:
                pv = pv * n2
            else:
                qv = qv * n2
            pv, qv = _normalize(pv, qv)
        ce, ge, he = c[:, e], g[:, e], h[:, e]
        if net.member[e] == MESH and v != net.b[e]:
            he = he * net.ratio[e] ** 2  # the mesh spring referred to the parent's shaft
        pn = ce * pv - ge * qv
        qn = ce * qv + he * pv
        count[u] += count[v] + j0[:, e] + ((qv > 0) & (he * qn < 0))
        infinite = q[u] == 0
        p[u] = np.where(infinite, p[u], p[u] * qn + pn * q[u])
        q[u] = np.where(infinite, 0.0, q[u] * qn)
        p[u], q[u] = _normalize(p[u], q[u])
    pr, qr = _normalize(p[0], q[0])
    return count[0] + ((qr > 0) & (pr < 0))
