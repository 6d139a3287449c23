"""Natural frequencies and mode shapes, torsional or axial, with a complete root list.

The ``i``-th natural frequency is where the Wittrick-Williams count
(:func:`rotorbeam.torsion.count.sturm_count`) steps from ``i - 1`` to ``i``: every
root is bracketed by the count and narrowed down to a few units in the last place by
multisection, all roots at once (the loop is over the steps, each one count over an
array of frequencies: 15 points in every bracket). No root can be missed or found
twice: a double root is two equal entries, and the count at a bound above the last
root equals the number of roots found (:attr:`NaturalFrequencies.root_count`). The
rigid-body mode (a shaft or train with no support to ground) is at 0 and reported
apart.

The mode shapes are the null vectors of the bounded system matrix
(:mod:`rotorbeam.torsion.system`) at each root, as many as the root's multiplicity,
carried along the segments exactly; each is scaled so that its largest ``|u|`` is 1
(positive there). Angles are in each shaft's own sense of rotation: across a gear
mesh the sign flips.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.errors import RotorbeamError
from rotorbeam.results import RootCount
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing
from rotorbeam.torsion.count import sturm_count
from rotorbeam.torsion.network import Network
from rotorbeam.torsion.plotting import mode_shapes_figure
from rotorbeam.torsion.system import along, null_vectors

__all__ = ["NaturalFrequencies", "natural_frequencies", "find_roots", "MAX_COUNT"]

#: Most natural frequencies asked for at once.
MAX_COUNT = 1000
#: Multisection steps at most (each divides every bracket by _SECTIONS; 200 reach any
#: double from 0).
_MAX_STEPS = 200
#: Sections of a bracket per step.
_SECTIONS = 16

#: Names and units of the shape and the load, by kind.
QUANTITIES = {
    "torsional": ("angle", "torque", "N m/rad", "rad", "N m"),
    "axial": ("displacement", "force", "N/m", "m", "N"),
}


@dataclass(frozen=True, repr=False)
class NaturalFrequencies(Tabular):
    """The lowest elastic natural frequencies of a shaft or train and their mode shapes.

    Attributes
    ----------
    kind : str
        ``"torsional"`` or ``"axial"``.
    frequency : ndarray, shape (N,)
        The elastic (non-zero) natural frequencies, rad/s, ascending.
    rigid_modes : int
        Rigid-body modes at 0 rad/s (1 for a shaft or train with no support to ground).
    x : ndarray, shape (P,)
        Positions along the shafts, m (each on its own shaft; both ends of every segment).
    shaft : ndarray of int, shape (P,)
        Each position's shaft, numbered from 1.
    shape : ndarray, shape (N, P)
        Mode shapes: angle (torsional) or axial displacement, largest ``|u|`` = 1.
    load : ndarray, shape (N, P)
        The internal torque (N m/rad) or axial force (N/m) of each shape, per unit of
        its largest angle (displacement): ``s u'``.
    rigid_shape : ndarray, shape (P,) or None
        The rigid-body mode (1 on the first shaft, ``-n`` across a mesh of ratio n).
    root_count : RootCount
        Roots found against the count at a bound just above the last one.
    residual : ndarray, shape (N,)
        ``max |H q| / max |H|`` of the system matrix ``H`` at each root and its null
        vector ``q`` (largest entry 1): round-off at an exact root.
    names : tuple of str
        The shafts' names.
    units : DisplayUnits
        The model's display units.
    warnings : tuple of str
        Numerical trouble met, in plain words.
    """

    kind: str
    frequency: np.ndarray
    rigid_modes: int
    x: np.ndarray
    shaft: np.ndarray
    shape: np.ndarray
    load: np.ndarray
    rigid_shape: np.ndarray | None
    root_count: RootCount
    residual: np.ndarray
    names: tuple[str, ...] = ()
    units: DisplayUnits = field(default_factory=DisplayUnits)
    warnings: tuple[str, ...] = ()

    @property
    def hz(self) -> np.ndarray:
        """The natural frequencies in Hz."""
        return self.frequency / (2.0 * np.pi)

    @property
    def quantity(self) -> tuple[str, str]:
        """The names of the shape and the load: ``("angle", "torque")``."""
        shape, load, *_ = QUANTITIES[self.kind]
        return shape, load

    def _data(self) -> DataSpec:
        shape, load, load_unit, *_ = QUANTITIES[self.kind]
        count = self.frequency.size
        coords = {
            "mode": Variable(("mode",), np.arange(1, count + 1), "1", "elastic mode number"),
            "position": Variable(
                ("position",), np.arange(1, self.x.size + 1), "1", "position number"
            ),
            "x": Variable(("position",), self.x, "m", "position on its shaft"),
            "shaft": Variable(("position",), self.shaft, "1", "shaft number"),
        }
        data = {
            "frequency": Variable(("mode",), self.frequency, "rad/s", "natural frequency"),
            shape: Variable(("mode", "position"), self.shape, "1", f"{shape}, largest 1"),
            load: Variable(("mode", "position"), self.load, load_unit, f"internal {load}"),
        }
        if self.rigid_shape is not None:
            data[f"rigid_{shape}"] = Variable(
                ("position",), self.rigid_shape, "1", "rigid-body mode"
            )
        return DataSpec(
            title=f"{self.kind} natural frequencies",
            dims=("mode",),
            coords=coords,
            data=data,
            attrs={
                "kind": self.kind,
                "rigid_modes": self.rigid_modes,
                "roots_found": self.root_count.found,
                "roots_expected": self.root_count.expected,
                "shafts": list(self.names),
            },
            headline=(f"{listing(self.frequency, 'rad/s')}; {self.rigid_modes} rigid-body mode(s)"),
        )

    def plot(self, *, modes: Any = None, units: DisplayUnits | None = None):
        """The mode shapes (:func:`rotorbeam.torsion.plotting.mode_shapes_figure`)."""

        return mode_shapes_figure(self, modes=modes, units=units)


def _bracket(net: Network, target: int) -> float:
    """A frequency with at least ``target`` natural frequencies below it, rad/s."""
    high = 1.0
    for _ in range(200):
        if sturm_count(net, np.array([high]))[0] >= target:
            return high
        high *= 4.0
    raise RotorbeamError(
        f"fewer than {target} natural frequencies below {high:g} rad/s: ask for fewer"
    )


def find_roots(net: Network, first: int, last: int) -> np.ndarray:
    """The ``first``-th to ``last``-th (from 1, inclusive) natural frequencies, rad/s.

    The rigid-body mode, if any, is the first. Every root bracketed by
    :func:`~rotorbeam.torsion.count.sturm_count` and narrowed to a few ulps (multisection).
    """
    index = np.arange(first, last + 1)
    high = _bracket(net, last)
    grid = np.linspace(0.0, high, 257)
    counts = sturm_count(net, grid)
    upper = np.searchsorted(counts, index, side="left")  # first grid point with J >= i
    hi = grid[upper]
    lo = grid[np.maximum(upper - 1, 0)]
    fractions = np.arange(1, _SECTIONS) / _SECTIONS
    for _ in range(_MAX_STEPS):
        active = np.flatnonzero(hi - lo > 2.0 * np.spacing(hi))
        if not active.size:
            break
        # Multisection: _SECTIONS - 1 points in every bracket, one count for them all
        # (a count costs a loop over the stations, whatever the number of points).
        width = hi[active] - lo[active]
        points = lo[active, None] + width[:, None] * fractions[None, :]
        below = sturm_count(net, points.ravel()).reshape(points.shape) < index[active, None]
        steps = np.sum(below, axis=1)  # J < i holds on a prefix of the points
        new_lo = np.where(
            steps > 0, points[np.arange(active.size), np.maximum(steps - 1, 0)], lo[active]
        )
        new_hi = np.where(
            steps < fractions.size,
            points[np.arange(active.size), np.minimum(steps, fractions.size - 1)],
            hi[active],
        )
        lo[active], hi[active] = new_lo, new_hi
    return 0.5 * (lo + hi)


def _groups(roots: np.ndarray) -> np.ndarray:
    """Each root's rank among the roots equal to it (0, 1, ...): multiple roots."""
    rank = np.zeros(roots.size, dtype=np.int64)
    for i in range(1, roots.size):
        if abs(roots[i] - roots[i - 1]) <= 1e-10 * max(abs(roots[i]), 1e-300):
            rank[i] = rank[i - 1] + 1
    return rank


def _scaled(u: np.ndarray, load: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shapes scaled so that the largest ``|u|`` is 1 and positive (real parts)."""
    peak = np.argmax(np.abs(u), axis=1)
    value = u[np.arange(u.shape[0]), peak]
    value = np.where(value == 0, 1.0, value)
    return np.real(u / value[:, None]), np.real(load / value[:, None])


def natural_frequencies(
    net: Network,
    count: int = 4,
    *,
    resolution: int = 400,
    names: tuple[str, ...] = (),
    units: DisplayUnits | None = None,
) -> NaturalFrequencies:
    """The ``count`` lowest elastic natural frequencies of ``net`` and their mode shapes.

    Parameters
    ----------
    net : Network
        A shaft or train for one kind of motion (:func:`rotorbeam.torsion.network.network`).
    count : int
        How many elastic natural frequencies (1 to :data:`MAX_COUNT`).
    resolution : int
        About how many positions per shaft for the shapes.

    Returns
    -------
    NaturalFrequencies
    """
    if isinstance(count, bool) or not isinstance(count, int | np.integer):
        raise RotorbeamError(f"count = {count!r}: must be an integer from 1 to {MAX_COUNT}")
    if not 1 <= count <= MAX_COUNT:
        raise RotorbeamError(f"count = {count!r}: must be an integer from 1 to {MAX_COUNT}")
    rigid = 0 if net.grounded else 1
    roots = find_roots(net, rigid + 1, rigid + count + 1)
    following = roots[-1]
    elastic = roots[:-1]
    warnings = []
    if following == elastic[-1]:
        warnings.append(
            f"natural frequency {count} is a multiple root: the next one, {count + 1}, is "
            "equal to it and left out"
        )
    low = int(sturm_count(net, np.array([1e-6 * elastic[0]]))[0])
    if low != rigid:
        warnings.append(
            f"the count just above 0 is {low}, not the {rigid} rigid-body mode(s) expected: "
            "round-off in a badly scaled model"
        )
    rank = _groups(elastic)
    multiplicity = np.zeros_like(rank)
    for i in range(elastic.size):
        multiplicity[i - rank[i]] = rank[i] + 1
    lead = np.flatnonzero(rank == 0)
    vectors, residual_lead = null_vectors(net, elastic[lead], multiplicity[lead])
    leader = np.searchsorted(lead, np.arange(elastic.size) - rank)
    states = vectors[leader, :, rank]
    residual = residual_lead[leader]
    x, shaft, _, u, load = along(net, elastic, states, resolution)
    u, load = _scaled(u, load)
    rigid_shape = None
    if rigid:
        # The rigid-body mode: every shaft turns as a whole, -n times across a mesh.
        zero = np.zeros((1, net.n_nodes + net.n_members))
        zero[0, : net.n_nodes] = net.speed_factor()[net.node_shaft]
        _, _, _, u0, _ = along(net, np.zeros(1), zero, resolution)
        first = np.flatnonzero(shaft == 0)[0]
        rigid_shape = np.real(u0[0] / u0[0, first])
    bound = 0.5 * (elastic[-1] + following) if following > elastic[-1] else following
    expected = int(sturm_count(net, np.array([bound]))[0]) - rigid
    return NaturalFrequencies(
        kind=net.kind,
        frequency=elastic,
        rigid_modes=rigid,
        x=x,
        shaft=shaft + 1,
        shape=u,
        load=load,
        rigid_shape=rigid_shape,
        root_count=RootCount(found=int(elastic.size), expected=expected),
        residual=residual,
        names=names or net.names,
        units=units or DisplayUnits(),
        warnings=tuple(warnings),
    )
