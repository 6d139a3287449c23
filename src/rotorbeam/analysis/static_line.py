"""The static line: deflection of the rotor on its flexible supports under its weight.

Gravity (in any lateral direction, by default ``-z``) acts on the shaft (``rho S g``
per unit length) and the disks (``m g``); given static point forces add to it; each
support pushes back with ``-K (w - e)``, ``K`` its 2x2 stiffness matrix (read at a
spin speed for tabulated bearings) and ``e`` its ``offset`` (alignment), or holds
``w = e`` if rigid. The static beam equations of each uniform field are solved in
closed form, in both lateral planes at once (the supports' cross-coupling joins
them), by the same polynomials as :func:`rotorbeam.analysis.static.journal_loads`
(:func:`rotorbeam.analysis.static.field_matrix`): with the shear force ``V`` (the
sum of the forces left of ``x`` in the plane's positive direction) and the bending
moment ``M``,

    V' = f,  M' = V,  theta' = M / (E I),  w' = theta - V / (kappa G S)

for a load ``f`` per unit length (no shear term for the Rayleigh and
Euler-Bernoulli shafts): the exact static solution of the dynamic model's beam
theory. The unknowns are the displacements and slopes at ``x = 0`` (both planes) and
the reactions of the rigid supports; the conditions are ``w = e`` at every rigid
support and ``V = M = 0`` past the right end. (This ``V`` and ``M`` are statics'
usual ones; the dynamic solvers' shear ``Q`` and moment of docs/theory.md differ by
sign conventions, not in magnitude.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rotorbeam.analysis.harmonic import check_position, split_at
from rotorbeam.analysis.response import shaft_positions
from rotorbeam.analysis.static import STANDARD_GRAVITY, field_matrix
from rotorbeam.errors import RotorbeamError, plain
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.static_plots import static_line_figure
from rotorbeam.supports import static_stiffness

__all__ = ["StaticLine", "gravity_vector", "reading_speed", "static_line"]

_AXES = {"y": 0, "z": 1}


def reading_speed(operating_range: tuple[float, float] | None) -> float:
    """The spin speed, rad/s, at which the static line reads tabulated bearings unless
    told otherwise: the middle of the operating range (where the machine runs), else 0.
    The report and ``rotorbeam static`` both use it, so that they agree."""
    if operating_range is None:
        return 0.0
    return 0.5 * (operating_range[0] + operating_range[1])


def gravity_vector(gravity: float, direction: object) -> np.ndarray:
    """Gravity as ``(g_y, g_z)``, m/s^2, from its magnitude and a direction: ``"-z"``,
    ``"+z"``, ``"-y"``, ``"+y"`` or a pair ``(y, z)`` (normalized)."""
    if isinstance(gravity, bool) or not isinstance(gravity, int | float | np.integer | np.floating):
        raise RotorbeamError(f"gravity = {plain(gravity)!r}: must be a number in m/s^2")
    if not (np.isfinite(gravity) and gravity >= 0):
        raise RotorbeamError(f"gravity = {plain(gravity)!r}: must be finite and >= 0 m/s^2")
    if isinstance(direction, str):
        text = direction.strip()
        sign = -1.0 if text.startswith("-") else 1.0
        axis = text.lstrip("+-")
        if axis not in _AXES:
            raise RotorbeamError(
                f"gravity_direction = {direction!r}: must be '-z', '+z', '-y', '+y' or a "
                "pair (y, z)"
            )
        vector = np.zeros(2)
        vector[_AXES[axis]] = sign
    else:
        try:
            vector = np.asarray(direction, dtype=float).reshape(2)
        except (TypeError, ValueError):
            raise RotorbeamError(
                f"gravity_direction = {plain(direction)!r}: must be '-z', '+z', '-y', '+y' "
                "or a pair (y, z)"
            ) from None
        norm = float(np.hypot(*vector))
        if not (np.isfinite(norm) and norm > 0):
            raise RotorbeamError(
                f"gravity_direction = {plain(direction)!r}: needs a non-zero finite pair (y, z)"
            )
        vector = vector / norm
    return float(gravity) * vector


@dataclass(frozen=True, repr=False)
class StaticLine(Tabular):
    """The static deflection line, its slopes, moments and stresses, and the reactions.

    Attributes
    ----------
    x, side : ndarray, shape (P,)
        Positions along the shaft (m); both sides (-1, +1) of a station where the
        shear force jumps, 0 elsewhere.
    deflection : ndarray, shape (P, 2)
        ``(w_y, w_z)``, m.
    slope : ndarray, shape (P, 2)
        Bending rotations ``(theta_y, theta_z)`` (``dw/dx`` of each plane for a beam
        without shear deformation), rad.
    shear : ndarray, shape (P, 2)
        Shear force ``V`` of each plane, N.
    moment : ndarray, shape (P, 2)
        Bending moment ``M`` of each plane (in the ``x``-``y`` and ``x``-``z`` planes), N m.
    stress : ndarray, shape (P,)
        Largest bending stress of the section, ``|M| / W_b``, Pa.
    bearing_x : ndarray, shape (B,)
        Bearing positions, m, in the model's order.
    reaction : ndarray, shape (B, 2)
        Force of each bearing on the shaft ``(R_y, R_z)``, N (rigid bearings sharing a
        position share its reaction equally).
    bearing_deflection : ndarray, shape (B, 2)
        The journal's static displacement at each bearing, m.
    load : ndarray, shape (3,)
        The applied loads' resultant ``(F_y, F_z)`` (weight and forces), N, and its
        magnitude.
    gravity : ndarray, shape (2,)
        ``(g_y, g_z)``, m/s^2.
    speed : float
        Spin speed at which tabulated bearings were read, rad/s.
    """

    x: np.ndarray
    side: np.ndarray
    deflection: np.ndarray
    slope: np.ndarray
    shear: np.ndarray
    moment: np.ndarray
    stress: np.ndarray
    bearing_x: np.ndarray
    reaction: np.ndarray
    bearing_deflection: np.ndarray
    load: np.ndarray
    gravity: np.ndarray
    speed: float

    @property
    def bearing_load(self) -> np.ndarray:
        """Magnitude of each bearing's static load, N (what its coefficients need)."""
        return np.hypot(self.reaction[:, 0], self.reaction[:, 1])

    @property
    def max_deflection(self) -> float:
        """Largest deflection magnitude along the shaft, m."""
        return float(np.hypot(self.deflection[:, 0], self.deflection[:, 1]).max())

    @property
    def max_stress(self) -> float:
        """Largest bending stress, Pa."""
        return float(self.stress.max())

    def plot(self, *, title: str = ""):
        """The line drawn (:func:`rotorbeam.static_plots.static_line_figure`)."""

        return static_line_figure(self, title=title)

    def _data(self) -> DataSpec:
        along = ("position",)
        coords = {
            "position": Variable(along, np.arange(1, self.x.size + 1), "1", "position number"),
            "x": Variable(along, self.x, "m", "axial position"),
            "side": Variable(along, self.side, "1", "-1 left of a station, +1 right, 0 inside"),
        }
        data = {}
        for name, unit, what in (
            ("deflection", "m", "static deflection"),
            ("slope", "rad", "slope"),
            ("shear", "N", "shear force"),
            ("moment", "N m", "bending moment"),
        ):
            for i, axis in enumerate("yz"):
                data[f"{name}_{axis}"] = Variable(along, getattr(self, name)[:, i], unit, what)
        data["stress"] = Variable(along, self.stress, "Pa", "bending stress |M| / W_b")
        bearings = ("bearing",)
        coords["bearing"] = Variable(
            bearings, np.arange(1, self.bearing_x.size + 1), "1", "bearing number"
        )
        coords["bearing_x"] = Variable(bearings, self.bearing_x, "m", "bearing position")
        for i, axis in enumerate("yz"):
            data[f"reaction_{axis}"] = Variable(
                bearings, self.reaction[:, i], "N", "force of the bearing on the shaft"
            )
        data["bearing_load"] = Variable(bearings, self.bearing_load, "N", "static load")
        for i, axis in enumerate("yz"):
            data[f"bearing_deflection_{axis}"] = Variable(
                bearings, self.bearing_deflection[:, i], "m", "journal's static displacement"
            )
        return DataSpec(
            title="static line",
            dims=along,
            coords=coords,
            data=data,
            attrs={
                "speed": self.speed,
                "gravity_y": self.gravity[0],
                "gravity_z": self.gravity[1],
                "max_deflection": self.max_deflection,
                "max_stress": self.max_stress,
            },
            attr_units={
                "speed": "rad/s",
                "gravity_y": "m/s^2",
                "gravity_z": "m/s^2",
                "max_deflection": "m",
                "max_stress": "Pa",
            },
            headline=(
                f"largest deflection {self.max_deflection:.4g} m, largest bending stress "
                f"{self.max_stress / 1e6:.4g} MPa, bearing loads "
                + ", ".join(f"{v:.4g}" for v in self.bearing_load)
                + " N"
            ),
        )


def _forces(rotor: Rotor, forces: object) -> list[tuple[float, float, float]]:
    if forces is None:
        return []
    if isinstance(forces, str) or not hasattr(forces, "__iter__"):
        raise RotorbeamError(f"forces = {plain(forces)!r}: give a list of (x, F_y, F_z) in m and N")
    out = []
    for number, item in enumerate(forces, start=1):
        try:
            x, fy, fz = item
            fy, fz = float(fy), float(fz)
        except (TypeError, ValueError):
            raise RotorbeamError(
                f"forces[{number}] = {plain(item)!r}: give (x, F_y, F_z) in m and N"
            ) from None
        if not (np.isfinite(fy) and np.isfinite(fz)):
            raise RotorbeamError(f"forces[{number}] = {plain(item)!r}: forces must be finite")
        out.append((check_position(rotor, x, f"forces[{number}].x"), fy, fz))
    return out


def _checked_speed(speed: object) -> float:
    """The spin speed the tabulated bearings are read at, rad/s, checked."""
    if isinstance(speed, bool) or not isinstance(speed, int | float | np.integer | np.floating):
        raise RotorbeamError(f"speed = {plain(speed)!r}: must be a spin speed in rad/s")
    if not (np.isfinite(speed) and speed >= 0):
        raise RotorbeamError(f"speed = {plain(speed)!r}: must be a finite spin speed >= 0 rad/s")
    return float(speed)


def _point_loads(lay: Layout, g: np.ndarray, loads) -> np.ndarray:
    """Point forces per station, N, shape (n_stations, 2): disk weights and given forces."""
    point = lay.mass[:, None] * g[None, :]
    for x_load, fy, fz in loads:
        point[int(np.argmin(np.abs(lay.x - x_load)))] += (fy, fz)
    return point


def _station_supports(lay: Layout, speed: float):
    """Supports per station: the summed stiffness ``K`` and ``K e`` of the flexible ones,
    and the rigid positions (station: offset; one unknown reaction pair each)."""
    stiffness = np.zeros((lay.n_stations, 2, 2))
    preload = np.zeros((lay.n_stations, 2))  # K e
    rigid: dict[int, np.ndarray] = {}
    for j, index, bearing in lay.supports:
        offset = np.array(bearing.offset)
        if bearing.rigid:
            if j in rigid and not np.allclose(rigid[j], offset, rtol=0, atol=1e-12):
                raise RotorbeamError(
                    f"bearings[{index + 1}].offset = {[float(v) for v in offset]!r}: rigid "
                    "bearings at one position must have the same offset"
                )
            rigid[j] = offset
        else:
            K = static_stiffness(bearing, speed, label=f"B{index + 1}")
            stiffness[j] += K
            preload[j] += K @ offset
    return stiffness, preload, rigid


def _transfer(lay: Layout, g, point, stiffness, preload, rigid: dict[int, np.ndarray]):
    """Carry the state along the shaft as an affine map of the unknowns.

    The state ``[w, theta, V, M]`` of each plane is an affine map of the unknowns
    ``[w_y0, theta_y0, w_z0, theta_z0, R_1y, R_1z, ...]``: an array (2, 4,
    n_unknowns + 1). Returns the conditions on the unknowns (rows and right-hand
    sides: the rigid supports' positions, ``V = M = 0`` past the right end), the
    state at each field's start (after the station's loads) and at the right end.
    """
    rigid_stations = sorted(rigid)
    n_unknowns = 4 + 2 * len(rigid_stations)
    state = np.zeros((2, 4, n_unknowns + 1))
    state[0, 0, 0] = state[0, 1, 1] = state[1, 0, 2] = state[1, 1, 3] = 1.0
    rows, rhs_rows = [], []
    starts = []
    for j in range(lay.n_stations):
        state[:, 2, -1] += point[j]
        # Flexible supports: V += -K w + K e (w continuous across the station).
        w = state[:, 0, :].copy()
        state[:, 2, :] -= np.einsum("pq,qu->pu", stiffness[j], w)
        state[:, 2, -1] += preload[j]
        if j in rigid:
            r = 4 + 2 * rigid_stations.index(j)
            for p in range(2):
                rows.append(state[p, 0, :-1].copy())
                rhs_rows.append(rigid[j][p] - state[p, 0, -1])
                state[p, 2, r + p] += 1.0
        if j == lay.n_stations - 1:
            break
        starts.append(state.copy())
        f = j  # field j runs from station j to j + 1
        q = -lay.rho[f] * lay.area[f] * g  # field_matrix's q is the load against +w
        new = np.empty_like(state)
        for p in range(2):
            t = field_matrix(lay.length[f], lay.E[f] * lay.inertia[f], lay.shear_stiffness[f], q[p])
            new[p] = t[:4, :4] @ state[p]
            new[p, :, -1] += t[:4, 4]
        state = new
    for p in range(2):
        for quantity in (2, 3):  # V = M = 0 past the right end
            rows.append(state[p, quantity, :-1].copy())
            rhs_rows.append(-state[p, quantity, -1])
    return np.array(rows), np.array(rhs_rows), starts, state


def _solve_unknowns(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """The unknowns from the conditions (columns scaled), or an error if singular."""
    scale = np.maximum(np.abs(matrix).max(axis=0), np.finfo(float).tiny)
    scaled = matrix / scale
    condition = np.linalg.cond(scaled)
    if not np.isfinite(condition) or condition > 1e13:
        raise RotorbeamError(
            "static line: the supports cannot hold the rotor (the static system is "
            f"singular, condition {condition:.2g}): every lateral direction needs "
            "stiffness at two positions or more"
        )
    return np.linalg.solve(scaled, vector) / scale


def _line_positions(rotor: Rotor, lay: Layout, at, resolution: int):
    """Axial positions of the line, m, and their side of a station (-1, 0, 1)."""
    if at is None:
        return shaft_positions(lay, resolution=resolution)
    x = np.array([check_position(rotor, v, f"at[{i}]") for i, v in enumerate(np.atleast_1d(at), 1)])
    return x, np.zeros(x.size, dtype=int)


def _line_values(lay: Layout, g, x, fields, start_states) -> np.ndarray:
    """``[w, theta, V, M]`` of each plane at ``x`` from each field's start state (exact
    polynomials), shape (x.size, 2, 4)."""
    values = np.empty((x.size, 2, 4))
    for i, (position, f) in enumerate(zip(x, fields, strict=True)):
        span = min(max(position - lay.x[f], 0.0), lay.length[f])
        q = -lay.rho[f] * lay.area[f] * g
        for p in range(2):
            t = field_matrix(span, lay.E[f] * lay.inertia[f], lay.shear_stiffness[f], q[p])
            values[i, p] = t[:4, :4] @ start_states[f, p] + t[:4, 4]
    return values


def _reactions(rotor: Rotor, lay: Layout, speed: float, rigid, unknowns, journal) -> np.ndarray:
    """Reactions of each bearing, N: rigid ones from the unknowns, flexible ``-K (w - e)``."""
    rigid_stations = sorted(rigid)
    reaction = np.zeros((len(rotor.bearings), 2))
    for j, index, bearing in lay.supports:
        if bearing.rigid:
            r = 4 + 2 * rigid_stations.index(j)
            sharing = sum(1 for k, _, b in lay.supports if k == j and b.rigid)
            reaction[index] = unknowns[r : r + 2] / sharing
        else:
            K = static_stiffness(bearing, speed, label=f"B{index + 1}")
            reaction[index] = -K @ (journal[j] - np.array(bearing.offset))
    return reaction


def static_line(
    rotor: Rotor,
    *,
    gravity: float = STANDARD_GRAVITY,
    gravity_direction: object = "-z",
    forces: object = None,
    speed: float = 0.0,
    at: ArrayLike | None = None,
    resolution: int = 400,
) -> StaticLine:
    """The static deflection of the rotor on its supports.

    Parameters
    ----------
    rotor : Rotor
        The rotor; each bearing's ``offset`` is its alignment.
    gravity : float
        Acceleration of gravity, m/s^2 (0 for offsets and forces alone).
    gravity_direction : str or (float, float)
        ``"-z"`` (default), ``"+z"``, ``"-y"``, ``"+y"`` or a pair ``(y, z)``.
    forces : sequence of (x, F_y, F_z), optional
        Static point forces on the shaft, m and N.
    speed : float
        Spin speed at which tabulated bearings' stiffness is read, rad/s.
    at : array_like, optional
        Axial positions, m, where to give the line (exact there); by default about
        ``resolution`` positions along the whole shaft, both sides of every station
        where the shear force jumps.
    resolution : int
        About how many positions along the shaft.

    Returns
    -------
    StaticLine

    Raises
    ------
    RotorbeamError
        For bad input, or if the supports cannot hold the rotor (the system is singular).
    """
    g = gravity_vector(gravity, gravity_direction)
    loads = _forces(rotor, forces)
    spin = _checked_speed(speed)
    lay = layout(split_at(rotor, [x for x, _, _ in loads]) if loads else rotor)
    point = _point_loads(lay, g, loads)
    stiffness, preload, rigid = _station_supports(lay, spin)
    matrix, vector, starts, state = _transfer(lay, g, point, stiffness, preload, rigid)
    unknowns = _solve_unknowns(matrix, vector)
    u = np.append(unknowns, 1.0)
    x, side = _line_positions(rotor, lay, at, resolution)
    fields = lay.field_at(x, side=np.where(side < 0, -1, 1))
    start_states = np.array([s @ u for s in starts])  # (n, 2, 4)
    values = _line_values(lay, g, x, fields, start_states)
    moment = values[:, :, 3]
    stress = np.hypot(moment[:, 0], moment[:, 1]) / lay.section_modulus[fields]
    journal = np.concatenate([start_states[:, :, 0], [state[:, 0] @ u]])  # (n + 1, 2)
    reaction = _reactions(rotor, lay, spin, rigid, unknowns, journal)
    total = point.sum(axis=0) + (lay.rho * lay.area * lay.length).sum() * g
    return StaticLine(
        x=x,
        side=side,
        deflection=values[:, :, 0],
        slope=values[:, :, 1],
        shear=values[:, :, 2],
        moment=moment,
        stress=stress,
        bearing_x=np.array([b.x for b in rotor.bearings]),
        reaction=reaction,
        bearing_deflection=np.array(
            [journal[j] for j, _, _ in sorted(lay.supports, key=lambda s: s[1])]
        ),
        load=np.array([total[0], total[1], float(np.hypot(*total))]),
        gravity=g,
        speed=float(speed),
    )
