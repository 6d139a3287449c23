"""Journal static loads: the rotor's own weight carried by its bearings.

The shaft's weight (``rho S g`` per unit length, uniform on each segment) and the
disks' weights (``m g`` at their positions) are carried by rigid supports at the
bearing positions. The static beam equations of each uniform field are solved in
closed form (docs/theory.md section 10): with the shear force ``V`` and the
bending moment ``M`` of the forces to the left of ``x`` and the load ``q`` per
unit length,

    V' = -q,  M' = V,  theta' = M / (E I),  w' = theta - V / (kappa G S)

(no shear term for the Rayleigh and Euler-Bernoulli shafts), so that over a field
of length ``l`` the state ``[w, theta, V, M]`` moves by polynomials in ``l`` of
degree up to 4: the exact solution of the same beam theory as the dynamic model.
The unknowns are the displacement and slope at ``x = 0`` and the reaction of
each support position; the conditions are ``w = 0`` at every support and
``V = M = 0`` past the right end. On two support positions the reactions are
statics alone (they do not depend on the shaft's stiffness); on more, the
continuous beam's compatibility decides them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.model import POSITION_TOLERANCE, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable

__all__ = ["STANDARD_GRAVITY", "JournalLoads", "field_matrix", "journal_loads"]

#: Standard gravity, m/s^2.
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True, repr=False)
class JournalLoads(Tabular):
    """The static load of each bearing under the rotor's weight.

    Attributes
    ----------
    x : ndarray, shape (B,)
        Bearing positions, m, in the order of ``rotor.bearings``.
    load : ndarray, shape (B,)
        Static load of each bearing, N (upward reaction; bearings sharing one position
        share its reaction equally).
    weight : float
        The rotor's weight, N (the sum of the loads).
    gravity : float
        m/s^2.
    source : str
        ``"weight"`` (computed here) or ``"machine"`` (given by the model file).
    """

    x: np.ndarray
    load: np.ndarray
    weight: float
    gravity: float
    source: str = "weight"

    @property
    def mass(self) -> np.ndarray:
        """The loads as masses, ``load / gravity``, kg (the ``W`` of API 617's ``6350 W / N``)."""
        return self.load / self.gravity

    def _data(self) -> DataSpec:
        along = ("bearing",)
        return DataSpec(
            title=f"journal static loads ({self.source})",
            dims=along,
            coords={
                "bearing": Variable(along, np.arange(1, self.x.size + 1), "1", "bearing number"),
                "x": Variable(along, self.x, "m", "bearing position"),
            },
            data={
                "load": Variable(along, self.load, "N", "static load (upward reaction)"),
                "mass": Variable(along, self.mass, "kg", "the load as a mass"),
            },
            attrs={"weight": self.weight, "gravity": self.gravity, "source": self.source},
            attr_units={"weight": "N", "gravity": "m/s^2"},
            headline=f"weight {self.weight:.6g} N on {self.x.size} bearing(s)",
        )


def field_matrix(length: float, ei: float, shear: float, q: float) -> np.ndarray:
    """The affine map of ``[w, theta, V, M, 1]`` across a uniform field under load ``q``.

    ``shear`` is ``kappa G S`` (``inf`` for no shear deformation).
    """
    s = length
    flex = 0.0 if np.isinf(shear) else 1.0 / shear
    t = np.eye(5)
    # w(s) = w0 + theta0 s + (M0 s^2/2 + V0 s^3/6 - q s^4/24)/EI - (V0 s - q s^2/2)/(k G S)
    # (the shear strain follows the load: upward forces on the left tilt the section down)
    t[0, 1] = s
    t[0, 2] = s**3 / (6 * ei) - flex * s
    t[0, 3] = s**2 / (2 * ei)
    t[0, 4] = -q * s**4 / (24 * ei) + flex * q * s**2 / 2
    # theta(s) = theta0 + (M0 s + V0 s^2/2 - q s^3/6)/EI
    t[1, 2] = s**2 / (2 * ei)
    t[1, 3] = s / ei
    t[1, 4] = -q * s**3 / (6 * ei)
    # V(s) = V0 - q s;  M(s) = M0 + V0 s - q s^2/2
    t[2, 4] = -q * s
    t[3, 2] = s
    t[3, 4] = -q * s**2 / 2
    return t


def _merged(positions: list[float], tolerance: float) -> list[float]:
    """Sorted ``positions`` with those closer than ``tolerance`` merged (the first kept)."""
    merged: list[float] = []
    for x in positions:
        if not merged or x - merged[-1] > tolerance:
            merged.append(x)
    return merged


def _solve_static(rows: list[np.ndarray]) -> np.ndarray:
    """The unknowns of the static conditions ``rows`` (columns scaled), or an error."""
    system = np.array(rows)
    matrix, rhs = system[:, :-1], -system[:, -1]
    # Scale the columns (displacements, slopes and forces differ by many decades).
    scale = np.maximum(np.abs(matrix).max(axis=0), np.finfo(float).tiny)
    try:
        solution = np.linalg.solve(matrix / scale, rhs) / scale
    except np.linalg.LinAlgError:
        raise RotorbeamError(
            "journal loads: the supports cannot carry the rotor's weight (the static "
            "system is singular); give machine.journal_loads"
        ) from None
    if np.linalg.cond(matrix / scale) > 1e12:
        raise RotorbeamError(
            "journal loads: the static system is ill-conditioned (condition "
            f"{np.linalg.cond(matrix / scale):.2g}); give machine.journal_loads"
        )
    return solution


def _bearing_loads(
    rotor: Rotor, supports: list[float], reactions: np.ndarray, tolerance: float
) -> np.ndarray:
    """Each bearing's load, N: a support's reaction shared by the bearings that hold there."""
    loads = np.zeros(len(rotor.bearings))
    for i, s in enumerate(supports):
        sharing = [
            b
            for b, bearing in enumerate(rotor.bearings)
            if bearing.holds and abs(bearing.x - s) <= tolerance
        ]
        loads[sharing] = reactions[i] / len(sharing)
    return loads


def journal_loads(rotor: Rotor, *, gravity: float = STANDARD_GRAVITY) -> JournalLoads:
    """Static bearing loads under gravity on the shaft and disks (rigid supports), N.

    Parameters
    ----------
    rotor : Rotor
        The rotor; bearings that hold (``k > 0``) carry load, the others none.
    gravity : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    JournalLoads

    Raises
    ------
    RotorbeamError
        If the supports cannot carry the weight (the static system is singular).
    """
    if not (np.isfinite(gravity) and gravity > 0):
        raise RotorbeamError(f"gravity = {gravity!r}: must be a finite number > 0 m/s^2")
    length = rotor.length
    tolerance = POSITION_TOLERANCE * length
    supports = _merged(sorted(b.x for b in rotor.bearings if b.holds), tolerance)
    n = len(supports)
    # Points where the state is updated: segment ends, disks and supports.
    ends = np.array(rotor.segment_ends)
    points = sorted(
        {float(e) for e in ends} | {d.x for d in rotor.disks} | set(supports),
    )
    merged = _merged(points, tolerance)
    # The state as an affine function of the unknowns u = [w0, theta0, R_1..R_n]:
    # rows [w, theta, V, M], columns [u..., 1].
    state = np.zeros((4, n + 3))
    state[0, 0] = 1.0
    state[1, 1] = 1.0
    rows = []
    weight = 0.0
    for j, x in enumerate(merged):
        # Point loads at x: disk weights (down), support reactions (up, unknown).
        for disk in rotor.disks:
            if abs(disk.x - x) <= tolerance:
                state[2, -1] -= disk.mass * gravity
                weight += disk.mass * gravity
        for i, s in enumerate(supports):
            if abs(s - x) <= tolerance:
                rows.append(state[0].copy())  # w = 0 at the support
                state[2, 2 + i] += 1.0
        if j + 1 == len(merged):
            break
        # The field to the next point lies in one segment.
        middle = 0.5 * (x + merged[j + 1])
        k = min(int(np.searchsorted(ends, middle, side="right")) - 1, len(rotor.segments) - 1)
        segment = rotor.segments[k]
        ei = segment.bending_stiffness  # with its layers, if any
        shear = segment.shear_stiffness if rotor.beam == "timoshenko" else np.inf
        q = segment.mass_per_length * gravity
        span = merged[j + 1] - x
        weight += q * span
        t = field_matrix(span, ei, shear, q)
        extended = np.vstack([state, np.eye(n + 3)[-1]])
        state = (t @ extended)[:4]
    rows += [state[2], state[3]]  # V = M = 0 past the right end
    reactions = _solve_static(rows)[2:]
    loads = _bearing_loads(rotor, supports, reactions, tolerance)
    return JournalLoads(
        x=np.array([b.x for b in rotor.bearings]),
        load=loads,
        weight=float(weight),
        gravity=float(gravity),
    )
