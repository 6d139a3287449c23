"""Unbalance (forced synchronous) response, at stations and along the whole shaft.

The unbalance of the disks drives the rotor at its spin speed: the force at each
station is ``F = Omega^2 sum m e exp(j phase)`` and the whirl is synchronous
forward, ``omega = +Omega``. With anisotropic supports the motion is an ellipse,
``w(t) = A exp(j Omega t) + conj(B) exp(-j Omega t)``: the forward circular
component ``A`` and the backward one ``B`` (docs/theory.md section 8). The paper
also plots the response of the backward whirl ``omega = -Omega`` to the same load
pattern (its Figs. 5-7), available with ``direction="backward"`` (isotropic
supports only). All speeds are solved in one batch.
"""

from __future__ import annotations

import warnings
from typing import Literal

import numpy as np

from rotorbeam._parallel import CACHE_FIELD_POINTS, over_points
from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.field import basis_displacements, basis_states, state_scale
from rotorbeam.layout import Layout, layout
from rotorbeam.model import MAX_SPEED, POSITION_TOLERANCE, Rotor
from rotorbeam.results import ShaftResponse
from rotorbeam.solvers import Solution, SolverName, compiled, solve
from rotorbeam.solvers.delta import prepare_delta
from rotorbeam.solvers.kernel import DeltaKernel

__all__ = [
    "Direction",
    "unbalance_response",
    "shaft_response",
    "shaft_positions",
    "station_positions",
]

Direction = Literal["forward", "backward"]

#: Condition number of the chain's 4x4 system above which its answer has fewer
#: than about 8 correct digits: reported to the user.
CHAIN_CONDITION_LIMIT = 1e8
#: Condition number of the banded sweep's final 4x4 system (the numpy path) beyond
#: which a forced solve is at an undamped resonance to within round-off (the response
#: there is bounded only by rounding): measured on the paper's rotor, undamped, the
#: response's error is then 1e-3 or more (docs/theory.md section 6).
RESONANCE_CONDITION_LIMIT = 1e13
#: The same trouble for the 1-norm condition number of the whole system (the compiled
#: path, :func:`rotorbeam.solvers.compiled.compiled_response`). That number is 13 to 23
#: times the sweep's 4x4 one near the paper rotor's first two critical speeds (70 and
#: 1300 times on the 35-field compressor): 1e14 flags the speeds the sweep's 1e13 flagged,
#: to within a factor 2.3 in the distance to the resonance on the paper's rotor (docs/
#: theory.md section 6); ``eps * 1e14 = 1e-2`` bounds the error of the response there.
SYSTEM_CONDITION_LIMIT = 1e14


def _speeds(speeds: object, name: str = "speeds") -> np.ndarray:
    array = np.atleast_1d(np.asarray(speeds, dtype=float))
    if array.ndim != 1 or array.size == 0:
        raise RotorbeamError(f"{name}: give a non-empty 1-D array of spin speeds in rad/s")
    bad = ~np.isfinite(array) | (array < 0.0)
    too_fast = array > MAX_SPEED
    if too_fast.any() and not bad.any():
        raise RotorbeamError(
            f"{name}: spin speeds up to {MAX_SPEED:g} rad/s are analysed; got "
            f"{array[too_fast][0]:g} rad/s (were rpm meant? then give --rpm)"
        )
    if bad.any():
        raise RotorbeamError(
            f"{name}: spin speeds must be finite and >= 0 rad/s; got {float(array[bad][0])!r}"
        )
    return array


def _direction_sign(direction: str) -> float:
    if direction == "forward":
        return 1.0
    if direction == "backward":
        return -1.0
    raise RotorbeamError(f"direction = {direction!r}: must be 'forward' or 'backward'")


def station_positions(layout: Layout) -> tuple[np.ndarray, np.ndarray]:
    """Every station, twice (left and right side) where a quantity may jump.

    Returns
    -------
    x : ndarray
        Positions, m.
    side : ndarray of int
        -1 (left side), +1 (right side); 0 where the station is a bare joint or an end.
    """
    x, side = [], []
    bare = layout.bare
    last = layout.n_stations - 1
    for j, position in enumerate(layout.x):
        if j in (0, last) or bare[j]:
            x.append(position)
            side.append(0)
        else:
            x += [position, position]
            side += [-1, 1]
    return np.array(x), np.array(side)


def shaft_positions(layout: Layout, *, resolution: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Positions along the whole shaft, both sides of every station where a quantity jumps.

    Parameters
    ----------
    layout : Layout
        Stations and fields.
    resolution : int
        About how many points along the whole shaft (each field gets at least 3).

    Returns
    -------
    x, side : ndarray
        As in :func:`station_positions`; points inside fields have side 0.
    """
    total = layout.x[-1] - layout.x[0]
    bare = layout.bare
    x, side = [], []
    for i, length in enumerate(layout.length):
        count = max(3, int(np.ceil(resolution * length / total)) + 1)
        points = np.linspace(layout.x[i], layout.x[i + 1], count)
        sides = np.zeros(count, dtype=int)
        if i > 0 and bare[i]:
            points, sides = points[1:], sides[1:]  # the previous field has it
        elif i > 0:
            sides[0] = 1
        if i < layout.n_fields - 1 and not bare[i + 1]:
            sides[-1] = -1
        x.append(points)
        side.append(sides)
    return np.concatenate(x), np.concatenate(side)


def locate(layout: Layout, x: np.ndarray, side: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Field index and local coordinate ``x / L`` of each position."""
    tolerance = POSITION_TOLERANCE * (layout.x[-1] - layout.x[0])
    if np.any(x < layout.x[0] - tolerance) or np.any(x > layout.x[-1] + tolerance):
        bad = x[(x < layout.x[0] - tolerance) | (x > layout.x[-1] + tolerance)][0]
        raise RotorbeamError(
            f"position x = {float(bad)!r} m is off the shaft, which runs from 0 to "
            f"{layout.x[-1]:g} m"
        )
    x = np.clip(x, layout.x[0], layout.x[-1])
    # Snap positions within the tolerance of a station onto it.
    nearest = np.abs(x[:, None] - layout.x[None, :]).argmin(axis=1)
    x = np.where(np.abs(x - layout.x[nearest]) <= tolerance, layout.x[nearest], x)
    fields = layout.field_at(x, side=np.where(side < 0, -1, 1))
    xi = (x - layout.x[fields]) / layout.length[fields]
    return fields, np.clip(xi, 0.0, 1.0)


def states_at(
    solution: Solution, x: np.ndarray, side: np.ndarray, *, displacement: bool = False
) -> np.ndarray:
    """Physical states ``[W, Psi, Q, M]`` of a solution at positions: (N, P, 4);
    with ``displacement``, ``W`` alone: (N, P, 1), a quarter of the work.

    For the doubled state (anisotropic supports) the states of the forward
    component ``A``; :func:`backward_states_at` gives those of ``B``.
    """
    return _states(solution, solution.field, slice(0, 4), x, side, displacement)


def backward_states_at(
    solution: Solution, x: np.ndarray, side: np.ndarray, *, displacement: bool = False
) -> np.ndarray:
    """States ``[W, Psi, Q, M]`` of the backward component ``B``: (N, P, 4) (with
    ``displacement``, (N, P, 1)); zero for isotropic supports (docs/theory.md
    section 8)."""
    if not solution.doubled:
        n_points = _coefficients(solution).shape[0]
        return np.zeros((n_points, np.size(x), 1 if displacement else 4), dtype=complex)
    return _states(solution, solution.backward_field, slice(4, 8), x, side, displacement)


def _coefficients(solution: Solution) -> np.ndarray:
    """The solution's coefficient vectors, or a clear error for one solved for ``Delta``
    alone (``coefficients=False``)."""
    if solution.coefficients is None:
        raise RotorbeamError(
            "states: the solution has no coefficient vectors (it was solved for Delta only)"
        )
    return solution.coefficients


def _states(solution, field, part, x, side, displacement: bool) -> np.ndarray:
    fields, xi = locate(solution.layout, np.asarray(x, float), np.asarray(side))
    # Station positions are field ends, where the solver's basis states are at hand.
    at_start, at_end = xi == 0.0, xi == 1.0
    inside = ~(at_start | at_end)
    rows = slice(0, 1) if displacement else slice(0, 4)
    X = np.empty((field.omega.size, xi.size, rows.stop, 4), dtype=complex)
    X[:, at_start] = field.start[:, fields[at_start], rows]
    X[:, at_end] = field.end[:, fields[at_end], rows]
    if inside.any() and displacement:
        X[:, inside, 0] = basis_displacements(field, xi[inside], fields[inside])
    elif inside.any():
        X[:, inside] = basis_states(field, xi[inside], fields[inside])
    a = _coefficients(solution)[:, fields, part]
    with np.errstate(all="ignore"):
        dimensionless = np.einsum("npij,npj->npi", X, a)
        scale = state_scale(solution.layout, field.length_scale)[:, None, rows]
        states = dimensionless * scale
    if not np.all(np.isfinite(states)):
        bad = np.flatnonzero(~np.all(np.isfinite(states), axis=(1, 2)))
        raise RotorbeamError(
            f"the response at {bad.size} frequency point(s), first at whirl "
            f"{field.omega[bad[0]].real:.6g} rad/s, is not a finite number: the field "
            "solutions overflow there (a speed far beyond the rotor's modes?); use "
            "lower speeds"
        )
    return states


def diagnose(
    condition: np.ndarray,
    speeds: np.ndarray,
    solver: SolverName,
    what: str,
    *,
    limit: float = RESONANCE_CONDITION_LIMIT,
) -> tuple[str, ...]:
    """Plain-words warnings about a forced solution's numerics (its condition numbers
    at the spin speeds, rad/s); also issued as RotorbeamWarning. ``limit`` is the
    assembled solver's condition number at an undamped resonance to within round-off:
    :data:`RESONANCE_CONDITION_LIMIT` for the sweep's 4x4 number,
    :data:`SYSTEM_CONDITION_LIMIT` for the whole system's."""
    notes = []
    if solver == "chain":
        bad = ~np.isfinite(condition) | (condition > CHAIN_CONDITION_LIMIT)
        if bad.any():
            worst = int(np.argmax(np.where(np.isfinite(condition), condition, np.inf)))
            digits = (
                max(0.0, 16.0 - np.log10(condition[worst]))
                if np.isfinite(condition[worst])
                else 0.0
            )
            notes.append(
                f"{what}: the chain (transfer-matrix) method is ill-conditioned at "
                f"{int(bad.sum())} of {bad.size} speeds (worst at {speeds[worst]:.6g} rad/s, "
                f"condition {condition[worst]:.2g}, about {digits:.0f} correct digits); "
                "use the assembled solver"
            )
    else:
        bad = condition > limit
        if bad.any():
            worst = int(np.argmax(condition))
            notes.append(
                f"{what}: {int(bad.sum())} speed(s) lie within round-off of an undamped "
                f"resonance (worst at {speeds[worst]:.9g} rad/s): the response there is "
                "limited only by rounding"
            )
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=3)
    return tuple(notes)


def _whirl_sign(lay: Layout, direction: str) -> float:
    """``omega / Omega``: +1 forward, -1 the paper's backward curve (isotropic only)."""
    sign = _direction_sign(direction)
    if sign < 0 and not lay.isotropic:
        raise RotorbeamError(
            "direction = 'backward': the paper's backward response (omega = -Omega under "
            "the unbalance loads) is defined for isotropic supports only; with anisotropic "
            "ones the forward response already carries the backward whirl component"
        )
    return sign


def _forced(lay: Layout, speeds: np.ndarray, direction: str, solver: SolverName) -> Solution:
    sign = _whirl_sign(lay, direction)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    solution = solve(lay, sign * speeds, speeds, force, solver=solver, determinant=False)
    coefficients = _coefficients(solution)
    if not np.all(np.isfinite(coefficients)):
        bad = speeds[~np.all(np.isfinite(coefficients), axis=(1, 2))]
        raise RotorbeamError(
            f"the {solver} solver overflowed at {bad.size} speed(s), first {bad[0]:.6g} rad/s "
            "(the chain method's exponentials exceed floating point there); use the "
            "assembled solver"
        )
    return solution


def unbalance_response(
    rotor: Rotor,
    speeds: object,
    *,
    at: object = None,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> ShaftResponse:
    """Unbalance response over an array of spin speeds.

    Warns (:class:`~rotorbeam.errors.RotorbeamWarning`) when no disk carries an
    unbalance: the response is then zero everywhere, and where a speed lies within
    round-off of an undamped resonance (its condition number past the limit).

    With the assembled solver and numba installed (:func:`rotorbeam.solvers.compiled.
    available`) the response is computed by one compiled loop over the speeds
    (:func:`rotorbeam.solvers.compiled.compiled_response`), and the condition number it
    reports is the whole system's 1-norm condition number (estimated), warned on past
    :data:`SYSTEM_CONDITION_LIMIT`; otherwise by the numpy path, whose condition number
    is that of the QR sweep's final 4x4 system, warned on past
    :data:`RESONANCE_CONDITION_LIMIT` (the two flag about the same speeds: docs/theory.md
    section 6).

    Parameters
    ----------
    rotor : Rotor
        The rotor; its disks' eccentricities and phases are the unbalance.
    speeds : array_like, shape (N,)
        Spin speeds, rad/s.
    at : array_like, optional
        Axial positions, m, where to give the response; by default every station
        (both sides where the shear force or moment jumps). A position on a
        station gives its right side.
    direction : {"forward", "backward"}
        Synchronous forward whirl ``omega = +Omega`` (the physical unbalance
        response) or the paper's backward ``omega = -Omega`` under the same loads.
    solver : {"assembled", "chain"}
        The stable assembly (default) or the paper's chain.

    Returns
    -------
    ShaftResponse
    """
    if not any(disk.unbalance != 0 for disk in rotor.disks):
        warnings.warn(
            "no disk has an eccentricity: the response is zero everywhere",
            RotorbeamWarning,
            stacklevel=2,
        )
    return response_to_unbalance(rotor, speeds, at=at, direction=direction, solver=solver)


@single_blas_thread
def response_to_unbalance(
    rotor: Rotor,
    speeds: object,
    *,
    at: object = None,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> ShaftResponse:
    """:func:`unbalance_response` without its warning, for the package's own sweeps."""
    speeds = _speeds(speeds)
    _direction_sign(direction)
    lay = layout(rotor)
    if at is None:
        x, side = station_positions(lay)
    else:
        x = np.atleast_1d(np.asarray(at, dtype=float))
        side = np.zeros(x.shape, dtype=int)

    return _result(
        speeds,
        x,
        side,
        direction,
        solver,
        *_forced_states(lay, speeds, x, side, direction, solver),
        "unbalance response",
    )


def _forced_states(
    lay: Layout,
    speeds: np.ndarray,
    x: np.ndarray,
    side: np.ndarray,
    direction: Direction,
    solver: SolverName,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The forced response's states at the positions, forward and backward (N, P, 4),
    its condition number per speed and the limit it is warned past: by the compiled
    loop where it runs (the whole system's condition number), else by the solver's
    coefficients (the sweep's). The speeds are split over the cores."""
    delta = prepare_delta(lay, solver)  # the back-end chosen there
    if delta.backend == "compiled":
        sign = _whirl_sign(lay, direction)
        kernel = delta.kernel
        if kernel is None:  # (a guard: the compiled back-end always has its kernel)
            raise RotorbeamError("unbalance response: the compiled back-end has no kernel")
        fields, xi = locate(lay, x, side)
        limit = SYSTEM_CONDITION_LIMIT

        def chunk(part: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            return _compiled_states(kernel, speeds[part], sign, fields, xi)

    else:
        limit = RESONANCE_CONDITION_LIMIT

        def chunk(part: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            solution = _forced(lay, speeds[part], direction, solver)
            forward = states_at(solution, x, side)
            if solution.condition is None:  # (a guard: a forced solve gives it)
                raise RotorbeamError(f"the {solver} solver gave no condition number")
            return forward, backward_states_at(solution, x, side), solution.condition

    # In chunks small enough for the cache.
    size = CACHE_FIELD_POINTS // (lay.n_fields * (1 if lay.isotropic else 4))
    parts = over_points(chunk, speeds.size, max_chunk=max(size, 1))
    states, backward, condition = (np.concatenate(p) for p in zip(*parts, strict=True))
    return states, backward, condition, limit


def _compiled_states(
    kernel: DeltaKernel, speeds: np.ndarray, sign: float, fields: np.ndarray, xi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unbalance response at the positions (``fields``, ``xi``) by the compiled loop
    (:func:`rotorbeam.solvers.compiled.compiled_response`): the states of ``A`` and
    ``B`` (N, P, 4) and the whole system's 1-norm condition number (N,)."""
    lay = kernel.layout
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    forward, backward, condition = compiled.compiled_response(
        kernel, sign * speeds.astype(complex), speeds, force, fields, xi
    )
    singular = ~np.isfinite(condition)
    if singular.any():
        raise RotorbeamError(
            f"the assembled system is singular to working precision at "
            f"{int(singular.sum())} speed(s), first {speeds[singular][0]:.9g} rad/s (an "
            "undamped resonance to the last bits): move the speed off it"
        )
    bad = ~(np.all(np.isfinite(forward), axis=(1, 2)) & np.all(np.isfinite(backward), axis=(1, 2)))
    if bad.any():
        raise RotorbeamError(
            f"the response at {int(bad.sum())} speed(s), first at {speeds[bad][0]:.6g} "
            "rad/s, is not a finite number: the solution overflows there (a speed far "
            "beyond the rotor's modes?); use lower speeds"
        )
    return forward, backward, condition


def _result(
    speeds: np.ndarray,
    x: np.ndarray,
    side: np.ndarray,
    direction: Direction,
    solver: SolverName,
    states: np.ndarray,
    backward: np.ndarray,
    condition: np.ndarray,
    limit: float,
    what: str,
) -> ShaftResponse:
    """The :class:`ShaftResponse` of the states (N, P, 4) of ``A`` and ``B`` at the
    positions, with the warnings on its condition numbers past ``limit``."""
    return ShaftResponse(
        speed=speeds,
        x=x,
        side=side,
        W=states[..., 0],
        Psi=states[..., 1],
        Q=states[..., 2],
        M=states[..., 3],
        W_backward=backward[..., 0],
        Psi_backward=backward[..., 1],
        Q_backward=backward[..., 2],
        M_backward=backward[..., 3],
        direction=direction,
        solver=solver,
        condition=condition,
        warnings=diagnose(condition, speeds, solver, what, limit=limit),
    )


@single_blas_thread
def shaft_response(
    rotor: Rotor,
    speed: float,
    *,
    resolution: int = 400,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> ShaftResponse:
    """The global response along the whole shaft at one spin speed (the paper's Figs. 8-11).

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speed : float
        Spin speed, rad/s.
    resolution : int
        About how many positions along the shaft.
    direction, solver
        As in :func:`unbalance_response`.

    Returns
    -------
    ShaftResponse
        With one speed; positions from :func:`shaft_positions`.
    """
    speeds = _speeds(speed, "speed")
    if speeds.size != 1:
        raise RotorbeamError("speed: give one spin speed in rad/s")
    return shaft_responses(rotor, speeds, resolution=resolution, direction=direction, solver=solver)


def shaft_responses(
    rotor: Rotor,
    speeds: object,
    *,
    resolution: int = 400,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> ShaftResponse:
    """:func:`shaft_response` at several spin speeds in one batched solve.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speeds : array_like, shape (S,)
        Spin speeds, rad/s.
    resolution, direction, solver
        As in :func:`shaft_response`.

    Returns
    -------
    ShaftResponse
        With the S speeds, on the positions of :func:`shaft_positions`.
    """
    speeds = _speeds(speeds, "speeds")
    lay = layout(rotor)
    x, side = shaft_positions(lay, resolution=resolution)
    return _result(
        speeds,
        x,
        side,
        direction,
        solver,
        *_forced_states(lay, speeds, x, side, direction, solver),
        "shaft response",
    )
