"""Forced torsional (or axial) response to harmonic torques (forces), exact.

A torque ``T_0 exp(j omega t)`` at a station of a shaft (several may act at once,
each with its complex amplitude) drives the network; the bounded system matrix
(:mod:`rotorbeam.torsion.system`) is solved at every frequency at once, and the
angle and the internal torque are carried along the segments exactly. Damping is
that of the model (supports' ``ct``/``cx``, couplings' ``damping``, viscous) and, if
given, a ``damping_ratio`` ``zeta`` applied as a uniform loss factor ``eta = 2 zeta`` on
every stiffness (shafts, couplings, meshes, supports): each undamped mode then
keeps its shape and has the damping ratio ``zeta`` at its resonance (the exact,
mesh-free counterpart of uniform modal damping).

The shear stress on the shaft's outer surface is ``tau = T r / J`` (axially the
normal stress ``N / A``); the torque in each coupling is ``k (1 + j eta) (u_b - u_a) +
j omega c (u_b - u_a)``, and a mesh's torque is the one on the first shaft's wheel.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.errors import RotorbeamError
from rotorbeam.model import POSITION_TOLERANCE
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.torsion.api import Model, as_network
from rotorbeam.torsion.network import Network
from rotorbeam.torsion.plotting import response_figure
from rotorbeam.torsion.solve import tree_solve
from rotorbeam.torsion.system import along, reference_stiffness

__all__ = ["Excitation", "ForcedResponse", "forced_response"]

#: Names and units of the motion, the load and the stress, by kind.
_NAMES = {
    "torsional": ("angle", "rad", "torque", "N m", "shear stress", "Pa"),
    "axial": ("displacement", "m", "force", "N", "normal stress", "Pa"),
}


@dataclass(frozen=True)
class Excitation:
    """A harmonic torque (axially: force) on a station.

    Parameters
    ----------
    x : float
        Position on the shaft, m (the nearest station; a disk's or a segment end).
    amplitude : complex
        ``T_0`` in N m (N), complex for a phase: the torque is ``Re T_0 exp(j omega t)``.
    shaft : int
        The shaft, numbered from 1.
    """

    x: float
    amplitude: complex = 1.0
    shaft: int = 1


@dataclass(frozen=True, repr=False)
class ForcedResponse(Tabular):
    """Harmonic response along the shafts over frequencies.

    Attributes
    ----------
    kind : str
        ``"torsional"`` or ``"axial"``.
    frequency : ndarray, shape (F,)
        Excitation frequencies, rad/s.
    x, shaft : ndarray, shape (P,)
        Positions (m, each on its shaft) and shafts (from 1).
    angle : ndarray of complex, shape (F, P)
        Angle, rad (axially: displacement, m): ``Re angle exp(j omega t)``.
    torque : ndarray of complex, shape (F, P)
        Internal torque ``G J u'``, N m (axially: force, N).
    stress : ndarray of complex, shape (F, P)
        Shear stress at the outer surface ``T r / J``, Pa (axially ``N / A``).
    link_torque : ndarray of complex, shape (F, K)
        Torque in each coupling and gear mesh, N m.
    links : tuple of str
        Their names (``couplings[1]``, ``gears[1]``).
    names : tuple of str
        The shafts' names.
    damping_ratio : float
        The uniform modal damping ratio applied.
    units : DisplayUnits
    """

    kind: str
    frequency: np.ndarray
    x: np.ndarray
    shaft: np.ndarray
    angle: np.ndarray
    torque: np.ndarray
    stress: np.ndarray
    link_torque: np.ndarray
    links: tuple[str, ...]
    names: tuple[str, ...]
    damping_ratio: float = 0.0
    units: DisplayUnits = field(default_factory=DisplayUnits)
    warnings: tuple[str, ...] = ()

    @property
    def max_stress(self) -> np.ndarray:
        """Largest stress amplitude along the shafts at each frequency, Pa, shape (F,)."""
        return np.max(np.abs(self.stress), axis=1)

    def _data(self) -> DataSpec:
        motion, motion_unit, load, load_unit, stress, _ = _NAMES[self.kind]
        coords = {
            "frequency": Variable(("frequency",), self.frequency, "rad/s", "frequency"),
            "position": Variable(
                ("position",), np.arange(1, self.x.size + 1), "1", "position number"
            ),
            "x": Variable(("position",), self.x, "m", "position on its shaft"),
            "shaft": Variable(("position",), self.shaft, "1", "shaft number"),
            "link": Variable(("link",), np.arange(1, len(self.links) + 1), "1", "link number"),
            "link_name": Variable(("link",), np.array(self.links, dtype=object), "", "link"),
        }
        grid = ("frequency", "position")
        data = {
            motion: Variable(grid, self.angle, motion_unit, motion),
            load: Variable(grid, self.torque, load_unit, f"internal {load}"),
            stress.replace(" ", "_"): Variable(grid, self.stress, "Pa", stress),
            "link_torque": Variable(
                ("frequency", "link"), self.link_torque, load_unit, f"{load} in each link"
            ),
        }
        return DataSpec(
            title=f"forced {self.kind} response",
            dims=grid,
            coords=coords,
            data=data,
            attrs={"kind": self.kind, "damping_ratio": self.damping_ratio},
            attr_units={"damping_ratio": "1"},
            headline=f"largest {stress} {float(np.max(self.max_stress, initial=0.0)):.6g} Pa",
        )

    def plot(self, *, units: DisplayUnits | None = None):
        """Amplitudes along the shafts (:func:`rotorbeam.torsion.plotting.response_figure`)."""

        return response_figure(self, units=units)


def _station(net: Network, excitation: Excitation, number: int) -> int:
    shaft = excitation.shaft
    if isinstance(shaft, bool) or not isinstance(shaft, int) or not 1 <= shaft <= len(net.names):
        raise RotorbeamError(
            f"torques[{number}].shaft = {shaft!r}: must be a shaft number from 1 to "
            f"{len(net.names)}"
        )
    mine = np.flatnonzero(net.node_shaft == shaft - 1)
    xs = net.node_x[mine]
    length = float(xs.max())
    x = float(excitation.x)
    tolerance = POSITION_TOLERANCE * length
    if not -tolerance <= x <= length + tolerance:
        raise RotorbeamError(
            f"torques[{number}].x = {x!r}: is off shaft {shaft}, which runs from 0 to {length:g} m"
        )
    best = int(np.argmin(np.abs(xs - x)))
    if abs(xs[best] - x) > tolerance:
        raise RotorbeamError(
            f"torques[{number}].x = {x!r}: is not a station of shaft {shaft}; a torque acts at "
            f"a segment end, a disk or a support (stations: "
            f"{', '.join(f'{v:g}' for v in xs)} m)"
        )
    return int(mine[best])


def forced_response(
    model: Model,
    frequencies: Sequence[float] | np.ndarray,
    torques: Sequence[Excitation],
    *,
    damping_ratio: float = 0.0,
    kind: str = "torsional",
    resolution: int = 400,
) -> ForcedResponse:
    """The response to harmonic torques (forces) at each frequency.

    Parameters
    ----------
    model : Rotor, Shaft, Train, str or Path
        The shaft or train (:func:`rotorbeam.torsion.api.as_train`).
    frequencies : array_like, shape (F,)
        Excitation frequencies, rad/s (e.g. 2 x line frequency, or n x speed).
    torques : sequence of Excitation
        The harmonic torques, all at each frequency.
    damping_ratio : float
        Uniform modal damping ratio ``zeta`` in [0, 1) (module doc); 0: the model's
        damping only.
    kind : {"torsional", "axial"}
    resolution : int
        About how many positions per shaft.

    Returns
    -------
    ForcedResponse

    Raises
    ------
    RotorbeamError
        For a torque off a station, a bad damping ratio, or an undamped system driven
        at a natural frequency (a singular system: give damping).
    """
    train, net = as_network(model, kind)
    omega = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if omega.ndim != 1 or omega.size == 0 or not np.all(np.isfinite(omega)) or np.any(omega < 0):
        raise RotorbeamError("frequencies: must be finite numbers >= 0 in rad/s, at least one")
    if not (isinstance(damping_ratio, int | float) and 0.0 <= damping_ratio < 1.0):
        raise RotorbeamError(f"damping_ratio = {damping_ratio!r}: must lie in [0, 1)")
    if not torques:
        raise RotorbeamError("torques: give at least one Excitation")
    loss = 2.0 * float(damping_ratio)
    loads = np.zeros((omega.size, net.n_nodes), dtype=complex)
    for number, excitation in enumerate(torques, start=1):
        node = _station(net, excitation, number)
        if np.isinf(net.ground_stiffness[node]):
            raise RotorbeamError(
                f"torques[{number}]: acts on a clamped station (kt = inf), which does not move"
            )
        loads[:, node] += complex(excitation.amplitude)
    state = tree_solve(net, omega, loads, loss=loss)
    scale = reference_stiffness(net)
    x, shaft, segment, u, load = along(net, omega, state, resolution, loss=loss)
    if kind == "torsional":
        stress = load * net.radius[segment] / net.section[segment]
    else:
        stress = load / net.section[segment]
    n = net.n_nodes
    links = net.link_members
    link_torque = state[:, n + links] * scale
    return ForcedResponse(
        kind=kind,
        frequency=omega,
        x=x,
        shaft=shaft + 1,
        angle=u,
        torque=load,
        stress=stress,
        link_torque=link_torque,
        links=tuple(link.name for link in train.links()),
        names=tuple(s.name or f"shaft {i}" for i, s in enumerate(train.shafts, start=1)),
        damping_ratio=float(damping_ratio),
        units=train.display_units,
    )
