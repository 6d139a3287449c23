"""Stations and members of a shaft or a train, for one kind of motion.

The shafts are cut at their segment ends, disks, supports and connection points into
*stations* (nodes) joined by *members*:

- a **segment**: a uniform length of shaft, exact (:mod:`rotorbeam.torsion.field`);
- a **spring**: a coupling between two stations, stiffness ``k`` and damping ``c``
  (``k = inf``: rigid), massless;
- a **mesh**: a gear mesh between a station ``a`` of one shaft and ``b`` of another,
  ``ratio n`` = speed of ``b`` / speed of ``a``; the wheels turn in opposite senses,
  ``u_b = -n u_a`` when rigid; a finite mesh stiffness ``k`` (N m/rad referred to the
  shaft of ``a``) acts on ``u_a + u_b / n``.

Every station has the inertia of the disks on it (``Jp`` or ``mass``) and the
supports to ground (``kt``, ``ct`` or ``kx``, ``cx``; ``inf``: clamped). The members
form a tree (no loop: a train whose connections close a loop is refused); it is
walked leaves first by the count (:mod:`rotorbeam.torsion.count`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.model import POSITION_TOLERANCE
from rotorbeam.torsion.shaft import Shaft

__all__ = ["Kind", "KINDS", "SEGMENT", "SPRING", "MESH", "Link", "Network", "network"]

Kind = Literal["torsional", "axial"]
KINDS: tuple[str, ...] = ("torsional", "axial")

#: Member types.
SEGMENT, SPRING, MESH = 0, 1, 2


@dataclass(frozen=True)
class Link:
    """A connection between stations of two shafts (a coupling or a gear mesh).

    Attributes
    ----------
    shafts : (int, int)
        The two shafts, numbered from 0.
    at : (float, float)
        Positions on each, m.
    kind : int
        :data:`SPRING` or :data:`MESH`.
    stiffness : float
        N m/rad (N/m axially); ``inf``: rigid. A mesh's is referred to the first shaft.
    damping : float
        N m s/rad (N s/m).
    ratio : float
        A mesh's speed ratio (second over first); 1 for a coupling.
    name : str
        How messages name it: ``couplings[1]``.
    """

    shafts: tuple[int, int]
    at: tuple[float, float]
    kind: int
    stiffness: float
    damping: float = 0.0
    ratio: float = 1.0
    name: str = ""


@dataclass(frozen=True, repr=False)
class Network:
    """Stations and members of a shaft or train (module doc). SI units; node and
    member indices from 0.

    Attributes
    ----------
    kind : str
        ``"torsional"`` or ``"axial"``.
    node_shaft, node_x : ndarray, shape (n,)
        Each station's shaft (from 0) and position on it, m.
    inertia : ndarray, shape (n,)
        kg m^2 (torsional) or kg (axial).
    ground_stiffness, ground_damping : ndarray, shape (n,)
        Supports to ground (``inf``: clamped).
    a, b : ndarray of int, shape (m,)
        The members' end stations (a segment's ``a`` is its left end).
    member : ndarray of int, shape (m,)
        :data:`SEGMENT`, :data:`SPRING` or :data:`MESH`.
    rigidity, line_inertia, length : ndarray, shape (m,)
        Of segments: ``G J`` or ``E A``, ``rho J`` or ``rho A``, m (others: 1, 0, 0).
    radius, section : ndarray, shape (m,)
        Of segments: outer radius (m) and ``J`` (m^4) or ``A`` (m^2), for stresses.
    stiffness, damping, ratio : ndarray, shape (m,)
        Of springs and meshes (segments: inf, 0, 1).
    parent, parent_member : ndarray of int, shape (n,)
        The tree from station 0: each station's parent and the member to it (-1 at the root).
    order : ndarray of int, shape (n - 1,)
        The stations other than the root, leaves first (children before parents).
    names : tuple of str
        The shafts' names.
    """

    kind: str
    node_shaft: np.ndarray
    node_x: np.ndarray
    inertia: np.ndarray
    ground_stiffness: np.ndarray
    ground_damping: np.ndarray
    a: np.ndarray
    b: np.ndarray
    member: np.ndarray
    rigidity: np.ndarray
    line_inertia: np.ndarray
    length: np.ndarray
    radius: np.ndarray
    section: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    ratio: np.ndarray
    parent: np.ndarray
    parent_member: np.ndarray
    order: np.ndarray
    names: tuple[str, ...]
    link_members: np.ndarray

    @property
    def n_nodes(self) -> int:
        """Number of stations."""
        return int(self.node_x.size)

    @property
    def n_members(self) -> int:
        """Number of members."""
        return int(self.a.size)

    @property
    def grounded(self) -> bool:
        """True if a support to ground has stiffness (no rigid-body mode)."""
        return bool(np.any(self.ground_stiffness > 0))

    @property
    def segments(self) -> np.ndarray:
        """Indices of the segment members."""
        return np.flatnonzero(self.member == SEGMENT)

    def speed_factor(self) -> np.ndarray:
        """Each shaft's speed over the first shaft's, signed (a mesh reverses), shape (S,)."""
        factor = np.full(len(self.names), np.nan)
        node_factor = np.full(self.n_nodes, np.nan)
        node_factor[0] = 1.0
        for v in self.order[::-1]:  # parents before children
            e, u = self.parent_member[v], self.parent[v]
            if self.member[e] == MESH:
                n = self.ratio[e]
                node_factor[v] = node_factor[u] * (-n if v == self.b[e] else -1.0 / n)
            else:
                node_factor[v] = node_factor[u]
        for shaft in range(len(self.names)):
            factor[shaft] = node_factor[np.flatnonzero(self.node_shaft == shaft)[0]]
        return factor


def _stations(shaft: Shaft, kind: str, extra: Sequence[float]) -> np.ndarray:
    """Positions of the stations of one shaft, sorted, merged within the tolerance."""
    length = shaft.length
    points = list(shaft.segment_ends) + [d.x for d in shaft.disks] + list(extra)
    for bearing in shaft.bearings:
        terms = (bearing.kt, bearing.ct) if kind == "torsional" else (bearing.kx, bearing.cx)
        if any(t != 0.0 for t in terms):
            points.append(bearing.x)
    ordered = np.sort(np.clip(np.asarray(points, dtype=float), 0.0, length))
    tolerance = POSITION_TOLERANCE * length
    keep = np.concatenate([[True], np.diff(ordered) > tolerance])
    stations = ordered[keep]
    stations[-1] = length
    return stations


def _nearest(stations: np.ndarray, x: float) -> int:
    return int(np.argmin(np.abs(stations - x)))


@dataclass(frozen=True)
class _Member:
    """One member of the network between stations ``a`` and ``b`` (see :class:`Network`)."""

    a: int
    b: int
    member: int
    rigidity: float
    line_inertia: float
    length: float
    radius: float
    section: float
    stiffness: float
    damping: float
    ratio: float


def _link_positions(shafts: Sequence[Shaft], links: Sequence[Link]) -> list[list[float]]:
    """The positions on each shaft where a link attaches, m (checked on the shaft)."""
    extra: list[list[float]] = [[] for _ in shafts]
    for link in links:
        for side in range(2):
            shaft = shafts[link.shafts[side]]
            x = link.at[side]
            tolerance = POSITION_TOLERANCE * shaft.length
            if not -tolerance <= x <= shaft.length + tolerance:
                raise RotorbeamError(
                    f"{link.name}.at[{side + 1}] = {x!r}: is off shaft {link.shafts[side] + 1}, "
                    f"which runs from 0 to {shaft.length:g} m"
                )
            extra[link.shafts[side]].append(x)
    return extra


def _station_terms(
    shaft: Shaft, stations: np.ndarray, torsional: bool
) -> list[tuple[float, float, float]]:
    """Each station's inertia (``J_p`` or mass) and its ground stiffness and damping."""
    tolerance = POSITION_TOLERANCE * shaft.length
    out = []
    for x in stations:
        near = [d for d in shaft.disks if abs(d.x - x) <= tolerance]
        supports = [bb for bb in shaft.bearings if abs(bb.x - x) <= tolerance]
        ks = [bb.kt if torsional else bb.kx for bb in supports]
        cs = [bb.ct if torsional else bb.cx for bb in supports]
        out.append(
            (
                math.fsum(d.Jp if torsional else d.mass for d in near),
                math.inf if math.inf in ks else math.fsum(ks),
                math.fsum(cs),
            )
        )
    return out


def _segment_members(
    shaft: Shaft, stations: np.ndarray, offset: int, torsional: bool
) -> list[_Member]:
    """The shaft's pieces between neighbouring stations, as members (numbered from
    station ``offset``)."""
    ends = np.asarray(shaft.segment_ends)
    out = []
    for i in range(stations.size - 1):
        middle = 0.5 * (stations[i] + stations[i + 1])
        index = min(int(np.searchsorted(ends, middle)) - 1, len(shaft.segments) - 1)
        segment = shaft.segments[max(index, 0)]
        material = segment.material
        prop = segment.polar_inertia if torsional else segment.area
        modulus = material.G if torsional else material.E
        out.append(
            _Member(
                a=offset + i,
                b=offset + i + 1,
                member=SEGMENT,
                rigidity=modulus * prop,
                line_inertia=material.rho * prop,
                length=float(stations[i + 1] - stations[i]),
                radius=segment.diameter / 2.0,
                section=prop,
                stiffness=math.inf,
                damping=0.0,
                ratio=1.0,
            )
        )
    return out


def _link_member(link: Link, offsets: list[int], station_sets: list[np.ndarray]) -> _Member:
    """A link as a member between the stations nearest its two positions."""
    ends = [
        offsets[link.shafts[s]] + _nearest(station_sets[link.shafts[s]], link.at[s])
        for s in range(2)
    ]
    return _Member(
        a=ends[0],
        b=ends[1],
        member=link.kind,
        rigidity=1.0,
        line_inertia=0.0,
        length=0.0,
        radius=0.0,
        section=0.0,
        stiffness=float(link.stiffness),
        damping=float(link.damping),
        ratio=float(link.ratio),
    )


def network(shafts: Sequence[Shaft], links: Sequence[Link] = (), *, kind: str) -> Network:
    """The stations and members of ``shafts`` joined by ``links`` (module doc).

    Raises
    ------
    RotorbeamError
        For an unknown ``kind``, a position off a shaft, or connections that leave a
        shaft unconnected or close a loop.
    """
    if kind not in KINDS:
        raise RotorbeamError(f"kind = {kind!r}: must be 'torsional' or 'axial'")
    torsional = kind == "torsional"
    extra = _link_positions(shafts, links)
    node_shaft: list[int] = []
    node_x: list[float] = []
    terms: list[tuple[float, float, float]] = []
    members: list[_Member] = []
    offsets, station_sets = [], []
    for number, shaft in enumerate(shafts):
        stations = _stations(shaft, kind, extra[number])
        offset = len(node_x)
        offsets.append(offset)
        station_sets.append(stations)
        terms += _station_terms(shaft, stations, torsional)
        node_shaft += [number] * stations.size
        node_x += [float(x) for x in stations]
        members += _segment_members(shaft, stations, offset, torsional)
    link_members = []
    for link in links:
        link_members.append(len(members))
        members.append(_link_member(link, offsets, station_sets))
    n = len(node_x)
    a_ = np.asarray([m.a for m in members], dtype=np.int64)
    b_ = np.asarray([m.b for m in members], dtype=np.int64)
    parent, parent_member, order = _tree(n, a_, b_, np.asarray(node_shaft), links)
    return Network(
        kind=kind,
        node_shaft=np.asarray(node_shaft, dtype=np.int64),
        node_x=np.asarray(node_x),
        inertia=np.asarray([t[0] for t in terms]),
        ground_stiffness=np.asarray([t[1] for t in terms]),
        ground_damping=np.asarray([t[2] for t in terms]),
        a=a_,
        b=b_,
        member=np.asarray([m.member for m in members], dtype=np.int64),
        rigidity=np.asarray([m.rigidity for m in members]),
        line_inertia=np.asarray([m.line_inertia for m in members]),
        length=np.asarray([m.length for m in members]),
        radius=np.asarray([m.radius for m in members]),
        section=np.asarray([m.section for m in members]),
        stiffness=np.asarray([m.stiffness for m in members]),
        damping=np.asarray([m.damping for m in members]),
        ratio=np.asarray([m.ratio for m in members]),
        parent=parent,
        parent_member=parent_member,
        order=order,
        names=tuple(s.name for s in shafts),
        link_members=np.asarray(link_members, dtype=np.int64),
    )


def _tree(
    n: int, a: np.ndarray, b: np.ndarray, node_shaft: np.ndarray, links: Sequence[Link]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Breadth-first tree from station 0: parents, parent members, stations leaves first."""
    neighbours: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for e, (u, v) in enumerate(zip(a.tolist(), b.tolist(), strict=True)):
        if u == v:
            raise RotorbeamError("a connection joins a station to itself")
        neighbours[u].append((v, e))
        neighbours[v].append((u, e))
    parent = np.full(n, -1, dtype=np.int64)
    parent_member = np.full(n, -1, dtype=np.int64)
    seen = np.zeros(n, dtype=bool)
    seen[0] = True
    queue = [0]
    used = 0
    for u in queue:
        for v, e in neighbours[u]:
            if e == parent_member[u]:
                continue
            if seen[v]:
                continue
            seen[v] = True
            parent[v], parent_member[v] = u, e
            used += 1
            queue.append(v)
    if not seen.all():
        shaft = int(node_shaft[np.flatnonzero(~seen)[0]]) + 1
        raise RotorbeamError(
            f"shaft {shaft} of the train is connected to nothing: join it by a coupling "
            "([[train.couplings]]) or a gear mesh ([[train.gears]])"
        )
    if used != a.size:
        names = ", ".join(link.name for link in links) or "the connections"
        raise RotorbeamError(
            f"the train's connections ({names}) close a loop; a train must be a tree of "
            "shafts (a locked or parallel gear path is not supported)"
        )
    return parent, parent_member, np.asarray(queue[1:][::-1], dtype=np.int64)
