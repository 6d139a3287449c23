"""Critical speeds and mode directions of rotors on anisotropic supports.

With a conjugate support part ``K_c != 0`` the doubled characteristic function
``Delta(omega, Omega)`` (docs/theory.md section 8) holds forward and backward whirl
together: on the synchronous line ``omega = +Omega`` its real roots are all the
undamped critical speeds, those whose mode whirls forward and those whose mode
whirls backward (the line ``omega = -Omega`` holds the same roots again, their
mirror images). Each forward critical speed of the isotropic rotor splits in two
(one per principal direction of the supports), and the unbalance, which drives
the forward component, also excites the backward modes through the supports.

The roots are found by sign changes of the real ``Delta(Omega, Omega)`` of the
undamped rotor on a grid refined around finite-element seeds, counted against
the finite-element model's count of synchronous critical speeds below the end of
the search, and classified by their mode shapes
(:func:`rotorbeam.analysis.direction.whirl_direction`): a mode whose orbits change
direction along the shaft is "mixed" and is listed with the direction that holds
most of its kinetic energy, with a note.
"""

from __future__ import annotations

import warnings

import numpy as np

from rotorbeam._parallel import over_points
from rotorbeam.analysis.direction import shaft_weights, whirl_direction
from rotorbeam.analysis.response import (
    backward_states_at,
    locate,
    shaft_positions,
    states_at,
)
from rotorbeam.analysis.search import (
    roots_until_counted,
    seed_grid,
    synchronous_newton,
    synchronous_values,
)
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.fem import all_critical_speeds, fe_model
from rotorbeam.fem.crossings import synchronous_crossings
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.solvers import SolverName, solve
from rotorbeam.solvers.compiled import compiled_response
from rotorbeam.solvers.delta import Delta
from rotorbeam.supports import TABLE_RANGE_WARNING

__all__ = [
    "crossing_roots",
    "crossing_seeds",
    "mode_directions",
    "seed_speeds",
    "synchronous_roots",
]

#: Uniform samples of the search interval besides the seeds.
GRID_POINTS = 64
#: Modes whose shapes are sampled together (measured fastest between 8 and 64).
MODE_CHUNK = 32


#: A root whose whole system's condition number (the compiled loop's 1-norm estimate)
#: is below this is not singular enough for its response to a force to be its mode
#: shape: its null vector comes from the numpy path. Measured on the Campbell roots of
#: the c2000 and Friswell cross-coupled rotors, the turbine and the journal-bearing
#: compressor: 2e14 and more at the roots, at most 5e8 a tenth of a percent off them.
ROOT_CONDITION = 1e12


def mode_directions(
    lay: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    *,
    resolution: int = 200,
    delta: Delta | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Direction (``"forward"``, ``"backward"``, ``"mixed"``) and forward kinetic-energy
    share of the modes at whirl roots ``omega`` (rad/s) and spins ``spin`` (rad/s).

    With ``delta`` (the rotor's prepared characteristic function) on the compiled
    back-end, each mode's orbits are its response to forces at every station, solved
    at the root by the compiled loop of the unbalance response
    (:func:`rotorbeam.solvers.compiled.compiled_response`): at a root of ``Delta`` the
    system is singular to round-off, so that one solve is a step of inverse iteration
    and the response is the null vector to about ``1 / condition``; roots whose system
    is not that singular (:data:`ROOT_CONDITION`), and every root without ``delta``,
    take the numpy path (the null vector and the orbits of
    :mod:`rotorbeam.solvers.assembled`)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=complex))
    if omega.size == 0:
        return np.zeros(0, dtype="<U8"), np.zeros(0)
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    x, side = shaft_positions(lay, resolution=resolution)
    inside = side == 0  # one sample per position for the weights
    x = x[inside]
    side = side[inside]
    if delta is not None and delta.backend == "compiled":
        forward, backward, trusted = _compiled_orbits(delta, omega, spin, x, side)
    else:
        forward = np.empty((omega.size, x.size), dtype=complex)
        backward = np.empty_like(forward)
        trusted = np.zeros(omega.size, dtype=bool)
    if not trusted.all():
        rest = np.flatnonzero(~trusted)
        forward[rest], backward[rest] = _numpy_orbits(lay, omega[rest], spin[rest], x, side)
    return whirl_direction(forward, backward, shaft_weights(lay, x))


def _numpy_orbits(lay: Layout, omega, spin, x, side) -> tuple[np.ndarray, np.ndarray]:
    """``W`` of the forward and backward components (K, P) of the modes at the roots,
    from the assembled solver's null vectors."""

    def chunk(part: slice) -> tuple[np.ndarray, np.ndarray]:
        solution = solve(lay, omega[part], spin[part], null=True, determinant=False)
        forward = states_at(solution, x, side, displacement=True)[..., 0]
        return forward, backward_states_at(solution, x, side, displacement=True)[..., 0]

    # The modes in chunks whose states at every position stay in cache (all 400 roots
    # of a Campbell diagram at once spilled to memory: 3.7x slower).
    parts = over_points(chunk, omega.size, max_chunk=MODE_CHUNK)
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def _compiled_orbits(delta: Delta, omega, spin, x, side):
    """``W`` of the forward and backward components (K, P) of the modes at the roots as
    their responses to forces at every station (the compiled loop), and which roots
    are singular enough for that response to be the mode (:data:`ROOT_CONDITION`)."""
    lay = delta.layout
    kernel = delta.kernel
    if kernel is None:  # (a guard: the compiled back-end always has its kernel)
        raise RotorbeamError("mode directions: the compiled back-end has no kernel")
    fields, xi = locate(lay, x, side)
    # A force at every station, of unequal phases and sizes (no station and no mode
    # shape is special to it), N.
    stations = np.arange(lay.n_fields + 1)
    force = np.exp(1j * (stations + 1.0)) * (1.0 + stations / stations.size)

    def chunk(part: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        supports = delta.support_terms(spin[part]) if kernel.supports is None else None
        loads = np.broadcast_to(force, (part.stop - part.start, force.size))
        forward, backward, condition = compiled_response(
            kernel, omega[part], spin[part], loads, fields, xi, supports
        )
        return forward[..., 0], backward[..., 0], condition

    parts = over_points(chunk, omega.size, max_chunk=MODE_CHUNK)
    forward, backward, condition = (np.concatenate(p) for p in zip(*parts, strict=True))
    with np.errstate(invalid="ignore"):
        trusted = (condition > ROOT_CONDITION) & np.isfinite(condition)
    trusted &= np.all(np.isfinite(forward), axis=1) & np.all(np.isfinite(backward), axis=1)
    return forward, backward, trusted


def _seed_model(rotor: Rotor):
    """The finite-element model that seeds the searches of ``rotor``."""
    lay = layout(rotor)
    # (As for the isotropic seeds: one element per field is enough on long rotors.)
    per_field = 4 if lay.n_fields < 12 else 2 if lay.n_fields < 30 else 1
    return fe_model(lay, elements_per_field=per_field, max_element_length=rotor.length / 60)


def crossing_seeds(rotor: Rotor, top: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Where the damped whirl branches of ``rotor``'s finite-element model (the seeding
    mesh) cross the 1X line from 0 to ``top`` (rad/s): ``(Omega, eta)`` arrays, rad/s,
    for the exact search to refine; ``None`` for a model with pedestals or magnetic
    bearings (:func:`rotorbeam.fem.crossings.synchronous_crossings`)."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", TABLE_RANGE_WARNING, RotorbeamWarning)
        return synchronous_crossings(_seed_model(rotor), top)


def crossing_roots(
    rotor: Rotor, full: Delta, top: float, solver: SolverName = "assembled"
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Damped critical speeds of ``rotor`` from 0 to ``top`` (rad/s) as the crossings
    of its finite-element whirl branches with the 1X line (:func:`crossing_seeds`),
    each refined by Newton's method on the exact ``full`` (the rotor's prepared
    ``Delta``): ``(speed, eta, converged)``, rad/s, sorted by speed; ``None`` for a
    model with pedestals or magnetic bearings."""
    seeds = crossing_seeds(rotor, top)
    if seeds is None:
        return None
    return _refined(full, *seeds, solver)


def _refined(full: Delta, speed: np.ndarray, eta: np.ndarray, solver: SolverName):
    """The finite-element crossings ``(speed, eta)`` refined on the exact ``full``:
    Newton's method kept within a third of the distance to the nearest other crossing
    (in the ``Omega, eta`` plane); a crossing that needs to go further (two nearly
    double roots, the finite-element error larger than their distance) is tried again
    with a step of up to 5 % of ``|omega|``. Returns ``(speed, eta, converged)``."""
    size = np.hypot(speed, eta)
    apart = np.hypot(speed[:, None] - speed[None, :], eta[:, None] - eta[None, :])
    np.fill_diagonal(apart, np.inf)
    wide = 0.05 * size
    reach = np.minimum(np.maximum(apart.min(axis=1, initial=np.inf) / 3, 1e-9 * size), wide)
    signs = np.ones(speed.size)
    out_speed, out_eta, ok = synchronous_newton(
        full, signs, speed, eta, solver=solver, tolerance=1e-12, reach=reach
    )
    again = ~ok & (reach < wide)
    if again.any():
        out_speed[again], out_eta[again], ok[again] = synchronous_newton(
            full,
            signs[again],
            speed[again],
            eta[again],
            solver=solver,
            tolerance=1e-12,
            reach=wide[again],
        )
    return out_speed, out_eta, ok


def seed_speeds(rotor: Rotor, top: float | None, *, count: int | None = None) -> np.ndarray:
    """Finite-element synchronous critical speeds of the undamped rotor, every
    direction (the doubled form, :func:`rotorbeam.fem.all_critical_speeds`): those up
    to ``top`` (rad/s), or the lowest ``count``."""

    model = _seed_model(rotor)
    with warnings.catch_warnings():
        # Seeds only: the supports are probed beyond their tables on purpose; the exact
        # analysis warns where the user's speeds leave a table.
        warnings.filterwarnings("ignore", TABLE_RANGE_WARNING, RotorbeamWarning)
        if model.tabulated:
            speeds = _fixed_points(model, all_critical_speeds)
        else:
            speeds = all_critical_speeds(model)
    if top is not None:
        speeds = speeds[speeds <= top]
    return speeds if count is None else speeds[:count]


#: Support speeds inside the tables at which a model with speed tables is solved.
TABLE_SPEEDS = 12


def _fixed_points(model, solve_at) -> np.ndarray:
    """Critical speeds of a model whose supports depend on speed: the speeds ``N``
    where the ``k``-th critical speed with the supports frozen at ``s``, ``N_k(s)``,
    equals ``s``.

    The supports change only inside their tables' range ``[s_0, s_1]`` and are held
    outside it, so ``N_k(s)`` is solved on a grid of that range only: a fixed point
    inside is a sign change of ``N_k(s) - s`` (interpolated), one below the range is
    ``N_k(s_0) < s_0`` and one above it ``N_k(s_1) > s_1``."""
    tables = [b.speeds for _, _, b in model.layout.supports if b.tabulated]
    low, high = min(t[0] for t in tables), max(t[-1] for t in tables)
    grid = np.linspace(low, high, TABLE_SPEEDS)

    def solved(part: slice) -> list[np.ndarray]:
        return [solve_at(model, support_spin=float(s)) for s in grid[part]]

    # (Each frozen model on its own, in threads: LAPACK releases the GIL.)
    curves = [c for part in over_points(solved, grid.size, max_chunk=1) for c in part]
    size = min(c.size for c in curves)
    table = np.array([c[:size] for c in curves])  # (speeds, branch)
    gap = table - grid[:, None]
    found = list(table[0][table[0] < low]) + list(table[-1][table[-1] > high])
    for k in range(size):
        change = np.flatnonzero(np.sign(gap[:-1, k]) != np.sign(gap[1:, k]))
        for i in change:
            t = gap[i, k] / (gap[i, k] - gap[i + 1, k])
            found.append(grid[i] + t * (grid[i + 1] - grid[i]))
    # The frozen solutions beyond the last branch that all grid speeds share.
    longest = max(curves, key=lambda c: c.size)
    found += list(longest[size:][longest[size:] > high])
    return np.sort(np.array(found))


def synchronous_roots(
    rotor: Rotor, top: float, seeds: np.ndarray, *, solver: str = "assembled"
) -> np.ndarray:
    """Real roots of ``Delta(Omega, Omega)`` of the undamped rotor in ``(0, top]``, rad/s.

    Parameters
    ----------
    rotor : Rotor
        The rotor (its damping is dropped).
    top : float
        End of the search, rad/s.
    seeds : ndarray
        Approximate roots (finite-element critical speeds), rad/s.
    """
    lay = layout(rotor.scaled_nonconservative(0.0))
    if solver != "assembled":
        raise RotorbeamError(
            "anisotropic supports need solver='assembled' (the paper's chain handles "
            "isotropic supports only)"
        )

    near = seeds[(seeds > 0) & (seeds <= top)]
    # The isotropic search on the one line omega = +Omega (the doubled Delta holds
    # every mode there): sign changes and dips on a grid around the seeds, searched
    # densely near any seed no root is close to while the count is short.
    f = synchronous_values(lay, "assembled")
    grid = {"all": seed_grid(top, near, points=GRID_POINTS)}
    return roots_until_counted(f, grid, {"all": 1.0}, {"all": near}, {"all": top})["all"]
