"""The forced response of a network by elimination along its tree, all frequencies at once.

The stations are eliminated leaves first, as in the count
(:mod:`rotorbeam.torsion.count`), now with loads and complex coefficients: the
subtree hanging from a station ``v`` is held by ``Z_v u_v = L_v + M_v`` (its condensed
dynamic stiffness ``Z_v``, its condensed load ``L_v`` and the torque ``M_v`` its parent
member applies). Through a member (``c, g, h`` of :mod:`rotorbeam.torsion.field`; a mesh
first refers ``Z`` by ``n^2`` and ``L`` by ``-n``) the branch adds to its parent ``u``

    Z' = (c Z - g) / (c + h Z),     L' = L / (c + h Z),

and once the root's ``u = L / Z`` is known, each child follows:
``u_v = (h L + u_u) / (c + h Z)``. Every division is by the pivot ``c + h Z`` (the
branch with ``u`` clamped); it is zero only at a resonance of an undamped branch, where
the response is reported singular. A clamped station is ``Z = inf``. The member loads
come from the branch relations at the parent's side (``M = L' - Z' u_u``), so the state
is the one the system matrix (:mod:`rotorbeam.torsion.system`) solves for, at O(n)
per frequency and with no loop over the frequencies.
"""

from __future__ import annotations

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.torsion.count import member_coefficients
from rotorbeam.torsion.network import MESH, Network
from rotorbeam.torsion.system import reference_stiffness, with_loss

__all__ = ["tree_solve"]


def _station_impedance(net: Network, omega: np.ndarray, factor: complex) -> np.ndarray:
    """Each station's own impedance to ground, ``k (1 + j eta) + j omega c - omega^2 J``,
    shape (n, F) (0 stiffness where the station is held: it is fixed instead)."""
    stiffness = np.where(np.isinf(net.ground_stiffness), 0.0, net.ground_stiffness)
    return (
        stiffness[:, None] * factor
        + 1j * omega[None, :] * net.ground_damping[:, None]
        - omega[None, :] ** 2 * net.inertia[:, None]
    ).astype(complex)


def _condense(net: Network, c, g, h, z, load, fixed):
    """Eliminate the stations leaves first into their parents (``z``, ``load``,
    ``fixed`` updated in place).

    Returns what each station keeps for the way back and the worst relative pivot
    met at each frequency.
    """
    keep = {}
    worst = np.full(z.shape[1], np.inf)
    for v in net.order:
        e, u = net.parent_member[v], net.parent[v]
        zr, lr = z[v], load[v]
        ce, ge, he = c[:, e], g[:, e], h[:, e]
        if net.member[e] == MESH:
            ratio = net.ratio[e]
            if v == net.b[e]:
                zr, lr = zr * ratio**2, -ratio * lr
            else:
                zr, lr = zr / ratio**2, -lr / ratio
                he = he * ratio**2
        fv = fixed[v]
        zr_safe = np.where(fv, 0.0, zr)
        den = ce + he * zr_safe
        worst = np.minimum(
            worst, np.where(fv, np.inf, np.abs(den) / (np.abs(ce) + np.abs(he * zr_safe)))
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            zc = np.where(fv, ce / he, (ce * zr_safe - ge) / den)
            lc = np.where(fv, 0.0, lr / den)
        rigid_to_fixed = fv & (he == 0)
        zc = np.where(rigid_to_fixed, 0.0, zc)
        keep[v] = (zr_safe, lr, den, ce, he, zc, lc)
        z[u] = z[u] + np.where(fixed[u], 0.0, zc)
        load[u] = load[u] + np.where(fixed[u], 0.0, lc)
        fixed[u] = fixed[u] | rigid_to_fixed
    return keep, worst


def _back_substitute(net: Network, g, keep, fixed, angle) -> np.ndarray:
    """From the root's angle, parents first: each station's angle (``angle`` filled in
    place) and each member's load, shape (m, F)."""
    member_load = np.zeros((net.n_members, angle.shape[1]), dtype=complex)
    for v in net.order[::-1]:  # parents first
        e, u = net.parent_member[v], net.parent[v]
        zr, lr, den, ce, he, zc, lc = keep[v]
        with np.errstate(divide="ignore", invalid="ignore"):
            referred = np.where(fixed[v], 0.0, (he * lr + angle[u]) / den)
        branch = zc * angle[u] - lc  # the torque the branch takes from u (u's coordinates)
        if net.member[e] == MESH:
            ratio = net.ratio[e]
            angle[v] = -ratio * referred if v == net.b[e] else -referred / ratio
            member_load[e] = branch if u == net.a[e] else ratio * branch
        else:
            angle[v] = referred
            if u == net.a[e]:
                member_load[e] = -branch
            else:  # T_b = branch; T_a = g u_b + c T_b
                member_load[e] = g[:, e] * angle[u] + ce * branch
    return member_load


def tree_solve(
    net: Network, omega: np.ndarray, loads: np.ndarray, *, loss: float = 0.0
) -> np.ndarray:
    """The damped response to station loads at every frequency.

    Parameters
    ----------
    net : Network
    omega : ndarray, shape (F,)
        Frequencies, rad/s.
    loads : ndarray of complex, shape (F, n)
        External torque (force) amplitude on each station, N m (N).
    loss : float
        Loss factor on every stiffness (``k (1 + j eta)``).

    Returns
    -------
    ndarray of complex, shape (F, n + m)
        Station angles, then the member loads over
        :func:`~rotorbeam.torsion.system.reference_stiffness` (the state of the system
        matrix).

    Raises
    ------
    RotorbeamError
        At a frequency where the (undamped) system is singular.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    n = net.n_nodes
    lossy = with_loss(net, loss)
    c, g, h = member_coefficients(lossy, omega.astype(complex), damped=True)
    fixed = np.broadcast_to(np.isinf(net.ground_stiffness)[:, None], (n, omega.size)).copy()
    z = _station_impedance(net, omega, 1.0 + 1j * loss)
    load = np.array(loads, dtype=complex).T.copy()  # (n, F)
    z_own = z.copy()
    keep, worst = _condense(net, c, g, h, z, load, fixed)
    root = np.where(fixed[0], 0.0, z[0])
    worst = np.minimum(
        worst, np.where(fixed[0], np.inf, np.abs(root) / np.max(np.abs(z_own) + 1e-300, axis=0))
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        angle = np.zeros((n, omega.size), dtype=complex)
        angle[0] = np.where(fixed[0], 0.0, load[0] / root)
    scale = reference_stiffness(net)
    member_load = _back_substitute(net, g, keep, fixed, angle)
    state = np.concatenate([angle, member_load / scale]).T
    if not np.all(np.isfinite(state)) or np.any(worst < 1e-13):
        bad = omega[int(np.argmin(np.where(np.isfinite(worst), worst, 0.0)))]
        raise RotorbeamError(
            f"the system is singular at {bad:g} rad/s (a natural frequency of an undamped "
            "model): give damping (damping_ratio, couplings' damping, ct) or move the frequency"
        )
    return state
