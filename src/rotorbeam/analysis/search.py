"""The rotor-aware root search shared by critical speeds, whirl and Campbell diagrams.

:mod:`rotorbeam.analysis.roots` holds the numerics (brackets, Newton's method on
``ln f``, winding numbers), which know nothing of rotors; this module builds the
searches of the analyses on them: the real ``Delta`` on the synchronous lines
``omega = +-Omega``, the sampling grid around finite-element seeds, the sign-change
search with its dips and its densification until the finite-element count closes,
Newton's method on ``(Omega, eta)`` for damped synchronous roots and the damping
homotopy, and the largest wavenumber that sizes a seeding finite-element model.
:mod:`~rotorbeam.analysis.critical` (isotropic and anisotropic supports),
:mod:`~rotorbeam.analysis.whirl` and :mod:`~rotorbeam.analysis.campbell` use these,
none another analysis' internals.
"""

from __future__ import annotations

from typing import Literal, TypeVar

import numpy as np

from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.roots import (
    refine_brackets,
    sign_change_brackets,
    step_converged,
    zoom_maximum,
)
from rotorbeam.field import field_wavenumbers as _wavenumbers
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.solvers import SolverName
from rotorbeam.solvers.delta import Delta
from rotorbeam.supports import TERM_NAMES, SupportTerms

__all__ = [
    "DIRECTIONS",
    "SIGN",
    "damping_homotopy",
    "gap_top",
    "peak_windows",
    "seed_grid",
    "sign_roots",
    "roots_until_counted",
    "synchronous_newton",
    "synchronous_values",
    "field_wavenumbers",
    "wavenumber",
]

DIRECTIONS: tuple[Literal["forward"], Literal["backward"]] = ("forward", "backward")

#: A counted interval never ends within this share of a seed (an end next to a root
#: would make the count hang on the last digits of either) ...
GAP_CLEARANCE = 0.03
#: ... and ends this far past the highest seed when no seed lies above it.
GAP_BEYOND = 1.05

#: A resonance peak is searched within this many times ``zeta Omega`` of its damped
#: critical speed (two half-power widths: the peak lies well inside) ...
PEAK_WINDOW_ZETAS = 4.0
#: ... at least this share of the speed (a nearly undamped mode) ...
PEAK_WINDOW_FLOOR = 1e-4
#: ... and never past this share of the way to the neighbouring critical speed.
PEAK_WINDOW_NEIGHBOUR = 0.45


def gap_top(found: np.ndarray, top: float, count: int | None = None) -> float:
    """The end of a counted interval near ``top`` (rad/s), moved into a gap of the seeds
    ``found`` (ascending): at least half-way past the ``count``-th seed (if given),
    and never within :data:`GAP_CLEARANCE` of a seed."""
    if count is not None and found.size > count:
        top = max(top, 0.5 * (found[count - 1] + found[count]))
    near = found[np.abs(found - top) < GAP_CLEARANCE * top]
    if near.size:
        above = found[found > near.max()]
        top = 0.5 * (near.max() + above[0]) if above.size else GAP_BEYOND * near.max()
    return top


def peak_windows(speed: np.ndarray, log_dec: np.ndarray) -> np.ndarray:
    """Half-widths, rad/s, of the windows in which the resonance peak of each damped
    critical speed ``speed`` (rad/s, any order) of log decrement ``log_dec`` is
    searched: :data:`PEAK_WINDOW_ZETAS` times ``|zeta| Omega`` (``zeta = delta / 2
    pi``), at least :data:`PEAK_WINDOW_FLOOR` ``Omega``, at most
    :data:`PEAK_WINDOW_NEIGHBOUR` of the distance to the nearest other one."""
    speed = np.asarray(speed, dtype=float)
    zeta = np.abs(np.asarray(log_dec, dtype=float)) / (2 * np.pi)
    widths = np.maximum(PEAK_WINDOW_ZETAS * zeta, PEAK_WINDOW_FLOOR) * speed
    if speed.size > 1:
        order = np.argsort(speed)
        spacing = np.diff(speed[order])
        gaps = np.empty(speed.size)
        gaps[order] = np.minimum(
            np.concatenate([[np.inf], spacing]), np.concatenate([spacing, [np.inf]])
        )
        widths = np.minimum(widths, PEAK_WINDOW_NEIGHBOUR * gaps)
    return widths


#: The key of a line of roots searched together: a whirl direction's name, or the index
#: of a support stiffness (:mod:`rotorbeam.analysis.map_search`).
Line = TypeVar("Line")

#: The synchronous line of each direction: ``omega = SIGN[d] Omega``.
SIGN = {"forward": 1.0, "backward": -1.0}
#: Relative offsets around each finite-element seed where Delta is sampled: they
#: bracket a root the seed is within 3e-3 of (the seeding model's error is about 1e-3:
#: :data:`rotorbeam.analysis.critical.SEED_ELEMENT_WAVENUMBER`; at most 1.5e-3 on the
#: example rotors), and separate two close roots. A root further from its seed is
#: bracketed by the uniform samples, and one that no sample brackets is missing from
#: the finite-element count, which brings a dense search near the seed.
SEED_OFFSETS = np.array([3e-4, 3e-3])
#: Largest move of a root in one step of the damping homotopy (relative).
MAX_MOVE = 0.1
#: Largest and smallest steps of the damping homotopy (fractions of the damping).
LARGEST_DAMPING_STEP = 0.5
SMALLEST_DAMPING_STEP = 1 / 1024
#: Largest difference between a homotopy step's chord and the mean of the tangents at
#: its ends, as a fraction of the chord: a jump to another root's path gave 0.47 (on
#: friswell_5_9_5), the steps along one path at most 0.21.
PREDICTOR_TRUST = 0.25


def synchronous_values(lay: Layout | Delta, solver: SolverName):
    """``f(speeds, signs)``: the real ``Delta(sign Omega, Omega)`` of an undamped rotor."""

    target = prepared(lay, solver)

    def f(speeds: np.ndarray, signs: np.ndarray) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        return characteristic(target, signs * speeds, speeds, solver=solver).value.real

    return f


def wavenumber(rotor: Rotor | Layout, top: float) -> float:
    """Largest wavenumber (1/m) of any field for whirl up to ``top`` rad/s."""
    lay = rotor if isinstance(rotor, Layout) else layout(rotor)
    return float(field_wavenumbers(lay, top).max())


def field_wavenumbers(lay: Layout, top: float) -> np.ndarray:
    """Largest wavenumber (1/m) of each field for synchronous whirl at ``top`` rad/s,
    forward or backward, shape (n,)."""
    return _wavenumbers(lay, np.array([top, -top]), np.array([top, top])).max(axis=0)


def seed_grid(top: float, seeds: np.ndarray, *, points: int = 32) -> np.ndarray:
    """Speeds where ``Delta`` is sampled in ``(0, top]``, rad/s: ``points`` uniform ones
    and each seed with :data:`SEED_OFFSETS` either side."""
    near = np.asarray(seeds, dtype=float)
    samples = [np.linspace(0.0, top, points)[1:], near]
    for offset in SEED_OFFSETS:
        samples += [near * (1 - offset), near * (1 + offset)]
    return np.unique(np.clip(np.concatenate(samples), top * 1e-6, top))


def sign_roots(
    f, grids: dict[Line, np.ndarray], signs: dict[Line, float]
) -> dict[Line, np.ndarray]:
    """Real roots of ``f(speeds, sign)`` on several lines at once, rad/s, ascending.

    One evaluation of ``f`` on every line's grid, then every sign change refined at
    once (:func:`rotorbeam.analysis.roots.refine_brackets`). Two close roots between
    neighbouring samples leave no sign change, only a dip of ``|f|``: the opposite
    sign is looked for inside every such dip.

    Parameters
    ----------
    f : callable
        ``f(speeds, signs)``: real values (:func:`synchronous_values`).
    grids : dict
        Sorted sample speeds of each line, rad/s.
    signs : dict
        The sign passed to ``f`` for each line.
    """
    names = list(grids)
    x = np.concatenate([grids[d] for d in names])
    line = np.concatenate([np.full(grids[d].size, signs[d]) for d in names])
    values = f(x, line)
    lower, upper, which, f_lower, f_upper = [], [], [], [], []
    dips_lower, dips_upper, dips_sign, dips_side, dips_values = [], [], [], [], []
    start = 0
    for d in names:
        xs, fs = x[start : start + grids[d].size], values[start : start + grids[d].size]
        start += grids[d].size
        lo, hi, f_lo, f_hi = sign_change_brackets(xs, fs)
        lower.append(lo)
        upper.append(hi)
        f_lower.append(f_lo)
        f_upper.append(f_hi)
        which.append(np.full(lo.size, signs[d]))
        a = np.abs(fs)
        dip = np.flatnonzero((a[1:-1] < a[:-2]) & (a[1:-1] < a[2:])) + 1
        dip = dip[
            (np.sign(fs[dip - 1]) == np.sign(fs[dip])) & (np.sign(fs[dip]) == np.sign(fs[dip + 1]))
        ]
        dips_lower.append(xs[dip - 1])
        dips_upper.append(xs[dip + 1])
        dips_sign.append(np.full(dip.size, signs[d]))
        dips_side.append(np.sign(fs[dip]))
        dips_values.append((fs[dip - 1], fs[dip + 1]))
    dip_sign = np.concatenate(dips_sign)
    if dip_sign.size:
        dip_side = np.concatenate(dips_side)
        a, b = np.concatenate(dips_lower), np.concatenate(dips_upper)
        count_dips = dip_sign.size

        def opposite(points: np.ndarray) -> np.ndarray:
            k = np.repeat(np.arange(count_dips), points.size // count_dips)
            return -dip_side[k] * f(points, dip_sign[k])

        middle, _ = zoom_maximum(opposite, a, b, tolerance=1e-13)
        f_middle = f(middle, dip_sign)
        flipped = np.sign(f_middle) == -dip_side
        f_a = np.concatenate([v[0] for v in dips_values])
        f_b = np.concatenate([v[1] for v in dips_values])
        lower += [a[flipped], middle[flipped]]
        upper += [middle[flipped], b[flipped]]
        f_lower += [f_a[flipped], f_middle[flipped]]
        f_upper += [f_middle[flipped], f_b[flipped]]
        which += [dip_sign[flipped], dip_sign[flipped]]
    bracket_signs = np.concatenate(which)
    roots = refine_brackets(
        lambda points, index: f(points, bracket_signs[index]),
        np.concatenate(lower),
        np.concatenate(upper),
        values=(np.concatenate(f_lower), np.concatenate(f_upper)),
    )
    return {d: np.unique(roots[bracket_signs == signs[d]]) for d in names}


def roots_until_counted(
    f,
    grids: dict[Line, np.ndarray],
    signs: dict[Line, float],
    seeds: dict[Line, np.ndarray],
    tops: dict[Line, float],
    *,
    rounds: int = 3,
) -> dict[Line, np.ndarray]:
    """:func:`sign_roots`, searched densely near the seeds no root is close to while a
    line has fewer roots than seeds (two close roots can hide between samples).

    ``seeds[d]`` are the finite-element roots of line ``d`` up to ``tops[d]`` (rad/s),
    whose number is the count the search must reach.
    """
    grids = dict(grids)
    roots = sign_roots(f, grids, signs)
    for _ in range(rounds):
        short = [d for d in grids if roots[d].size < seeds[d].size]
        if not short:
            break
        for d in short:
            found, near = roots[d], seeds[d]
            distance = np.array(
                [np.min(np.abs(found - s)) / s if found.size else np.inf for s in near]
            )
            lonely = near[np.argsort(-distance)[: near.size - found.size]]
            extra = [np.linspace(0.9 * s, min(1.1 * s, tops[d]), 400) for s in lonely]
            grids[d] = np.unique(np.concatenate([grids[d]] + extra))
        roots = sign_roots(f, grids, signs)
    return roots


def damping_homotopy(
    lay: Layout | Delta,
    signs: np.ndarray,
    start: np.ndarray,
    *,
    solver: SolverName,
    tolerance: float,
    neighbours: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Follow roots as the damping of the rotor ``lay`` (its layout, or its prepared
    ``Delta``) is scaled from 0 to 1.

    Each step predicts the roots at the next damping along the tangent of each root's
    path (:func:`_damping_tangent`: Euler-Newton continuation) and corrects them by
    Newton's method there (to a loose tolerance on the way, to ``tolerance`` at the
    full damping); the step halves where that fails, moves a root's speed by more
    than :data:`MAX_MOVE` from the last damping's root, or is not a step along one
    smooth path: its chord must be the mean of the tangents at its two ends (exact for
    a path quadratic in the damping) to :data:`PREDICTOR_TRUST` of its length, which a
    root of another path does not give. A root that cannot be followed
    even in steps of :data:`SMALLEST_DAMPING_STEP` of the damping (two roots of the
    synchronous problem meet and leave it as the damping grows) is marked not
    converged. ``neighbours`` (signs, speeds, own) are all the roots, which no root
    may wander to, and each root's own place among them (see
    :func:`synchronous_newton`); the followed ones are kept where they have got to.

    (Extrapolating from the last two dampings' roots was tried as the predictor: on
    strongly damped modes, whose path in speed turns back, it jumped to other roots.
    The tangent is the path's own slope at the last root.)

    Returns
    -------
    speed, eta : ndarray
        The roots at the full damping, rad/s (``Omega`` and ``Im omega``).
    converged : ndarray of bool
        False for the roots that could not be followed.
    """
    speed, eta = start.copy(), np.zeros_like(start)
    converged = np.ones(start.shape, dtype=bool)
    other_signs, others, own = neighbours[0], neighbours[1].copy(), neighbours[2]
    scaled = _scaled_supports(lay, solver)
    t, step = 0.0, LARGEST_DAMPING_STEP
    rate = _damping_tangent(scaled, 0.0, signs, speed, eta, solver)
    while t < 1.0 and converged.any():
        target = min(1.0, t + step)
        live = np.flatnonzero(converged)
        at_target = scaled(target)
        # The tangent of each root's path predicts its start (Euler-Newton continuation).
        guess_speed = speed[live] + (target - t) * rate[0][live]
        guess_eta = eta[live] + (target - t) * rate[1][live]
        # On the way, a root is only a start for the next step: a loose tolerance will do.
        new_speed, new_eta, ok, last = synchronous_newton(
            at_target,
            signs[live],
            guess_speed,
            guess_eta,
            solver=solver,
            tolerance=tolerance if target == 1.0 else 1e-6,
            neighbours=(other_signs, others, own[live]),
            jacobian=True,
        )
        ok &= np.abs(new_speed - speed[live]) <= MAX_MOVE * speed[live]
        # The step must be one of a smooth path: its chord the mean of the tangents at
        # its two ends (exact for a path quadratic in t), which a root of another path
        # does not give.
        new_rate = _damping_tangent(
            scaled, target, signs[live], new_speed, new_eta, solver, jacobian=last
        )
        span = target - t
        chord = ((new_speed - speed[live]) / span, (new_eta - eta[live]) / span)
        miss = np.hypot(
            chord[0] - 0.5 * (rate[0][live] + new_rate[0]),
            chord[1] - 0.5 * (rate[1][live] + new_rate[1]),
        )
        ok &= miss <= PREDICTOR_TRUST * np.hypot(*chord) + 1e-4 * speed[live] / span
        same = np.abs(new_speed[:, None] - new_speed[None, :]) < 1e-8 * new_speed[:, None]
        same &= signs[live][:, None] == signs[live][None, :]
        ok &= same.sum(axis=1) == 1
        if ok.all() or step <= SMALLEST_DAMPING_STEP:
            speed[live], eta[live] = new_speed, new_eta
            others[own[live]] = new_speed  # where the followed roots are now
            converged[live[~ok]] = False
            rate[0][live], rate[1][live] = new_rate
            t = target
            step = min(LARGEST_DAMPING_STEP, 2 * step)
        else:
            step *= 0.5
    return speed, eta, converged


def _damping_tangent(scaled, t, signs, speed, eta, solver, *, jacobian=None):
    """``(dOmega/dt, deta/dt)`` of the roots ``(speed, eta)`` of the rotor scaled by
    ``t``: ``-J^-1 dG/dt`` (implicit function theorem), every derivative a forward
    difference made relative to ``G`` (as in :func:`synchronous_newton`). Zero where
    it is not finite. ``jacobian``: the
    last point of Newton's method that found the roots and ``ln G`` and the relative
    Jacobian there (:func:`synchronous_newton`'s ``jacobian=True``), if the caller has
    them: the tangent is then taken there, a step of at most Newton's tolerance from
    the root, and only ``dG/dt`` is evaluated."""
    if jacobian is None:
        base, d_speed, d_eta = _relative_jacobian(
            prepared(scaled(t), solver), signs, speed, eta, solver
        )
    else:
        speed, eta, base, d_speed, d_eta = jacobian
    dt = 1e-6
    z = signs * speed + 1j * eta
    later = characteristic(prepared(scaled(t + dt), solver), z, speed, solver=solver).log_si
    with np.errstate(over="ignore", invalid="ignore"):
        d_t = np.expm1(later - base) / dt
    rate_speed, rate_eta = _solve_real(d_speed, d_eta, -d_t)
    good = np.isfinite(rate_speed) & np.isfinite(rate_eta)
    return np.where(good, rate_speed, 0.0), np.where(good, rate_eta, 0.0)


def _relative_jacobian(target, sign, speed, eta, solver):
    """``ln G`` and ``[dG/dOmega, dG/deta] / G`` of ``G = Delta(sign Omega + j eta,
    Omega)`` at the points ``(speed, eta)``, from one call with three points each.

    ``Delta`` is analytic in ``omega``, so ``dG/deta = j dDelta/domega`` and ``dG/dOmega
    = sign dDelta/domega + dDelta/dOmega``: two forward differences, in ``omega`` and in
    the spin, made relative to ``G`` itself (see
    :func:`rotorbeam.analysis.roots.newton_log`), accurate even across the root.
    """
    h = 1e-7 * speed
    z = sign * speed + 1j * eta
    logs = characteristic(
        target,
        np.concatenate([z, z + h, z]),
        np.concatenate([speed, speed, speed + h]),
        solver=solver,
    ).log_si
    m = speed.size
    base, w_plus, s_plus = logs[:m], logs[m : 2 * m], logs[2 * m :]
    with np.errstate(over="ignore", invalid="ignore"):
        d_omega = np.expm1(w_plus - base) / h  # (dDelta/domega) / Delta
        d_spin = np.expm1(s_plus - base) / h  # (dDelta/dOmega) / Delta
    return base, sign * d_omega + d_spin, 1j * d_omega


def _solve_real(d_speed, d_eta, rhs):
    """``(x, y)`` with ``d_speed x + d_eta y = rhs``: complex coefficients, real
    unknowns (two real equations, by Cramer's rule; inf or NaN where singular)."""
    rhs = np.asarray(rhs, dtype=complex)
    a11, a12 = d_speed.real, d_eta.real
    a21, a22 = d_speed.imag, d_eta.imag
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        det = a11 * a22 - a12 * a21
        return (a22 * rhs.real - a12 * rhs.imag) / det, (a11 * rhs.imag - a21 * rhs.real) / det


def _scaled_supports(lay: Layout | Delta, solver: SolverName):
    """``t -> `` the prepared ``Delta`` of the rotor ``lay`` (its layout, or its
    prepared ``Delta``) with its nonconservative support terms scaled by ``t``
    (:meth:`Delta.with_nonconservative <rotorbeam.solvers.delta.Delta.with_nonconservative>`),
    what :func:`synchronous_newton` takes.

    The support terms are linear in ``t`` (damping times ``t``, the skew-symmetric
    stiffness and added mass times ``t``), so where they do not depend on the spin
    speed only the terms are interpolated between ``t = 0`` and ``t = 1``, the rotor's
    constants kept; tabulated supports get the PCHIP of the scaled table at each ``t``
    (PCHIP is not linear in its data), the fields' constants kept.
    """
    full = prepared(lay, solver)
    fixed = full.fixed_supports
    if not full.fused or fixed is None:
        return full.with_nonconservative
    conservative = full.layout.with_nonconservative(0.0).support_terms(np.zeros(1))
    names = TERM_NAMES  # (the arrays; no bearing of a fused Delta moves)

    def at(t: float) -> Delta:
        terms = {
            name: (1.0 - t) * getattr(conservative, name) + t * getattr(fixed, name)
            for name in names
        }
        return full.with_supports(SupportTerms(**terms))

    return at


def _newton_step(base, d_speed, d_eta):
    """Newton's step ``(dOmega, deta)`` from ``ln G`` and the relative Jacobian:
    ``G + J d = 0`` divided by ``G``, ``[dG/dOmega, dG/deta] / G . d = -1`` (two real
    equations); zero where it is not finite (``bad``) or ``Delta`` is exactly 0 there
    (``exact``: a zero pivot, the point is a root)."""
    step_speed, step_eta = _solve_real(d_speed, d_eta, -1.0)
    bad = ~np.isfinite(step_speed) | ~np.isfinite(step_eta)
    exact = np.isneginf(base.real)
    bad &= ~exact
    step_speed = np.where(bad | exact, 0.0, step_speed)
    step_eta = np.where(bad | exact, 0.0, step_eta)
    return step_speed, step_eta, bad, exact


def _reach(sign: np.ndarray, speed: np.ndarray, neighbours) -> np.ndarray:
    """Each start's largest Newton step, rad/s: a third of the distance to the nearest
    other root of its direction among ``neighbours`` (signs, speeds, own place; by
    default the other starts), at most 5 % of its speed."""
    if neighbours is None:
        neighbours = (sign, speed, np.arange(speed.size))
    other_sign, other, own = neighbours
    apart = np.abs(speed[:, None] - other[None, :]) + np.where(
        sign[:, None] == other_sign[None, :], 0.0, np.inf
    )
    apart[np.arange(speed.size), own] = np.inf
    reach = np.maximum(apart.min(axis=1, initial=np.inf) / 3, 1e-9 * speed)
    return np.minimum(reach, 0.05 * speed)


def synchronous_newton(
    lay: Layout | Delta,
    sign: np.ndarray | float,
    speed: np.ndarray,
    eta: np.ndarray,
    *,
    solver: SolverName,
    tolerance: float,
    max_iterations: int = 50,
    neighbours: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    jacobian: bool = False,
    reach: np.ndarray | None = None,
) -> tuple:
    """Newton's method on (Omega, eta) for G = Delta(sign Omega + j eta, Omega) = 0.

    ``sign`` is +1 (forward) or -1 (backward) for each root. The Jacobian comes from
    two forward differences, in ``omega`` and in the spin, made relative to ``G``
    (:func:`_relative_jacobian`). ``neighbours`` (signs, speeds, own), if given, are
    the roots that each start must keep away from, ``own[i]`` being start ``i``'s own
    place among them (by default, the other starts).

    Parameters
    ----------
    lay : Layout
    sign : float or ndarray
        +1 (forward) or -1 (backward), for all starts or each.
    speed, eta : ndarray
        Starts: spin speed ``Omega`` and ``Im omega``, rad/s.
    solver : {"assembled", "chain"}
    tolerance : float
        Relative step that ends the iteration (:func:`rotorbeam.analysis.roots.step_converged`).
    max_iterations : int
    neighbours : (ndarray, ndarray, ndarray), optional
    jacobian : bool
        Also return, for each start, the last point where the Jacobian was evaluated
        (the one the last step was taken from) with ``ln G`` and the relative Jacobian
        there (:func:`_relative_jacobian`).
    reach : ndarray, optional
        Each start's largest step, rad/s, in place of the one from ``neighbours``
        (a start that wanders three times as far is not converged).

    Returns
    -------
    speed, eta : ndarray
        The roots, rad/s.
    converged : ndarray of bool
        False where a start did not converge or left its basin (wandered further than
        three times its reach from its start).
    last : tuple of ndarray
        With ``jacobian=True``: ``(speed, eta, ln G, dG/dOmega / G, dG/deta / G)`` at
        that last point.
    """
    speed = speed.copy()
    eta = eta.copy()
    sign = np.broadcast_to(np.asarray(sign, dtype=float), speed.shape)
    # Keep each start in its basin: steps below a third of the distance to the
    # nearest other root of the same direction.
    if reach is None:
        reach = _reach(sign, speed, neighbours)
    origin, origin_eta = speed.copy(), eta.copy()
    failed = np.zeros(speed.shape, dtype=bool)
    done = np.zeros(speed.shape, dtype=bool)
    previous = np.full(speed.shape, np.inf)
    last = (
        (speed.copy(), eta.copy(), *(np.zeros(speed.shape, dtype=complex) for _ in range(3)))
        if jacobian
        else None
    )
    target = prepared(lay, solver)
    for _ in range(max_iterations):
        active = np.flatnonzero(~done)
        if active.size == 0:
            break
        om, et, sg = speed[active], eta[active], sign[active]
        base, d_speed, d_eta = _relative_jacobian(target, sg, om, et, solver)
        if last is not None:
            for kept, value in zip(last, (om, et, base, d_speed, d_eta), strict=True):
                kept[active] = value
        step_speed, step_eta, bad, exact = _newton_step(base, d_speed, d_eta)
        limit = reach[active]
        size = np.hypot(step_speed, step_eta)
        shrink = np.where(size > limit, limit / np.maximum(size, 1e-300), 1.0)
        speed[active] = om + shrink * step_speed
        eta[active] = et + shrink * step_eta
        # A root that wanders further than the reach from its start has left its
        # basin: stop it there (not converged) rather than let it find a neighbour.
        lost = np.hypot(speed[active] - origin[active], eta[active] - origin_eta[active])
        lost = lost > 3 * reach[active]
        failed[active[lost]] = True
        finished = (step_converged(shrink * size, previous[active], om, tolerance) & ~bad) | lost
        finished |= exact
        previous[active] = shrink * size
        done[active[finished]] = True
    if last is not None:
        return speed, eta, done & ~failed, last
    return speed, eta, done & ~failed
