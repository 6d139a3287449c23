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

from rotorbeam.analysis.characteristic import characteristic
from rotorbeam.analysis.direction import shaft_weights, whirl_direction
from rotorbeam.analysis.response import backward_states_at, shaft_positions, states_at
from rotorbeam.analysis.roots import refine_brackets, sign_change_brackets
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.solvers import solve
from rotorbeam.supports import TABLE_RANGE_WARNING

__all__ = ["mode_directions", "synchronous_roots"]

#: Relative offsets around each seed where Delta is sampled (as for isotropic rotors).
SEED_OFFSETS = np.array([3e-4, 3e-3, 3e-2])
#: Uniform samples of the search interval besides the seeds.
GRID_POINTS = 64


def mode_directions(
    lay: Layout, omega: np.ndarray, spin: np.ndarray, *, resolution: int = 200
) -> tuple[np.ndarray, np.ndarray]:
    """Direction (``"forward"``, ``"backward"``, ``"mixed"``) and forward kinetic-energy
    share of the modes at whirl roots ``omega`` (rad/s) and spins ``spin`` (rad/s)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=complex))
    if omega.size == 0:
        return np.zeros(0, dtype="<U8"), np.zeros(0)
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    solution = solve(lay, omega, spin, null=True)
    x, side = shaft_positions(lay, resolution=resolution)
    inside = side == 0  # one sample per position for the weights
    forward = states_at(solution, x[inside], side[inside])[..., 0]
    backward = backward_states_at(solution, x[inside], side[inside])[..., 0]
    return whirl_direction(forward, backward, shaft_weights(lay, x[inside]))


def _seed_speeds(rotor: Rotor, top: float | None, *, count: int | None = None) -> np.ndarray:
    """Finite-element synchronous critical speeds of the undamped rotor, every
    direction (the doubled form, :func:`rotorbeam.fem.classified_critical_speeds`):
    those up to ``top`` (rad/s), or the lowest ``count``."""
    from rotorbeam.fem import classified_critical_speeds, fe_model

    model = fe_model(rotor, elements_per_field=4, max_element_length=rotor.length / 60)
    with warnings.catch_warnings():
        # Seeds only: the supports are probed beyond their tables on purpose; the exact
        # analysis warns where the user's speeds leave a table.
        warnings.filterwarnings("ignore", TABLE_RANGE_WARNING, RotorbeamWarning)
        if model.tabulated:
            speeds = _fixed_points(model, classified_critical_speeds, top, count)
        else:
            speeds = np.sort(classified_critical_speeds(model).speed)
    if top is not None:
        speeds = speeds[speeds <= top]
    return speeds if count is None else speeds[:count]


#: Support speeds at which a model with speed tables is solved for its seeds.
TABLE_SPEEDS = 24


def _fixed_points(model, solve_at, top: float | None, count: int | None = None) -> np.ndarray:
    """Critical speeds of a model whose supports depend on speed: the speeds ``N``
    where the ``k``-th critical speed with the supports frozen at ``s``, ``N_k(s)``,
    equals ``s`` (sign changes of ``N_k(s) - s`` on a grid of ``s``, interpolated).

    Without ``top``, the grid ends a little above the ``count``-th critical speed
    with the supports frozen at either end of their tables."""
    if top is not None:
        end = top
    else:
        ends = [b.speeds[i] for _, _, b in model.layout.supports if b.tabulated for i in (0, -1)]
        frozen = [np.sort(solve_at(model, support_spin=float(s)).speed) for s in ends]
        k = (count or 1) - 1
        end = 1.3 * max(f[min(k, f.size - 1)] for f in frozen if f.size)
    grid = np.linspace(0.0, 1.2 * end, TABLE_SPEEDS)
    curves = [np.sort(solve_at(model, support_spin=float(s)).speed) for s in grid]
    size = min(c.size for c in curves)
    table = np.array([c[:size] for c in curves])  # (speeds, branch)
    gap = table - grid[:, None]
    found = []
    for k in range(size):
        change = np.flatnonzero(np.sign(gap[:-1, k]) != np.sign(gap[1:, k]))
        for i in change:
            t = gap[i, k] / (gap[i, k] - gap[i + 1, k])
            found.append(grid[i] + t * (grid[i + 1] - grid[i]))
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

    def f(points: np.ndarray, index: np.ndarray | None = None) -> np.ndarray:
        points = np.asarray(points, dtype=float)
        return characteristic(lay, points, points).value.real

    near = seeds[(seeds > 0) & (seeds <= top)]
    points = [np.linspace(0.0, top, GRID_POINTS)[1:], near]
    for offset in SEED_OFFSETS:
        points += [near * (1 - offset), near * (1 + offset)]
    grid = np.unique(np.clip(np.concatenate(points), top * 1e-6, top))
    for _ in range(3):
        values = f(grid)
        lower, upper, f_lower, f_upper = sign_change_brackets(grid, values)
        roots = refine_brackets(f, lower, upper, values=(f_lower, f_upper))
        roots = np.unique(roots)
        if roots.size >= near.size:
            return roots
        # Fewer roots than seeds: two close roots may hide between samples.
        extra = [np.linspace(0.97 * s, min(1.03 * s, top), 200) for s in near]
        grid = np.unique(np.concatenate([grid] + extra))
    return roots
