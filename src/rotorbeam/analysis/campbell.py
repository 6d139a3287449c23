"""Campbell diagram: whirl frequencies over spin speed, each branch followed.

The branches found at the first speed (by :func:`whirl_frequencies`, with its
root count) are followed over the speeds: a polynomial in speed through the last
(up to :data:`HISTORY`) accepted roots of each branch predicts a block of speeds
ahead, and Newton's method on the exact ``Delta`` corrects all branches at all
speeds of the block at once. A root that does not converge, or lands nearer
another branch than a quarter of their spacing (the highest branch of each
direction: or moves further from its prediction than the prediction's step),
shortens the block; a single speed step that fails is crossed in halving sub-steps.
Branches are labelled forward or backward by the sign of ``Re omega``. The
crossings of each branch with the synchronous line (``Re omega = +Omega`` forward,
``-Omega`` backward) are the critical speeds; they are refined on ``Delta`` as in
:func:`rotorbeam.analysis.critical.critical_speeds` (``method="damped"``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.anisotropic import mode_directions
from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.direction import listed_backward
from rotorbeam.analysis.roots import newton_log
from rotorbeam.analysis.search import SIGN, synchronous_newton
from rotorbeam.analysis.whirl import NEWTON_TOLERANCE, whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.plotting import campbell_figure
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing
from rotorbeam.solvers import SolverName
from rotorbeam.solvers.delta import Delta

__all__ = [
    "CRITICALLY_DAMPED_AF",
    "CRITICALLY_DAMPED_LOG_DEC",
    "Campbell",
    "Crossing",
    "branch_counts_note",
    "campbell",
    "critically_damped_text",
]

#: Deepest halving of a speed step before a branch is given up.
MAX_HALVINGS = 8
#: Most sub-steps of a halved speed step corrected together.
SUBSTEPS = 4
#: Most speeds predicted and corrected together. A block that fails at its k-th speed
#: has paid Newton's method on all the speeds after it, from guesses extrapolated
#: furthest: with 64, Friswell 5.9.1 on cross-coupled bearings over 100 speeds took
#: 13 856 evaluations of ``Delta``, with 8 it takes 4 233 (and 2 959 against 3 615
#: over 50 speeds; the c2000 rotor's 4 150 against 4 684).
MAX_BLOCK = 8
#: A corrected root that moved less than this (relative) is on its branch.
SMALL_MOVE = 2e-3
#: Accepted speeds the prediction goes through (a quadratic at most).
HISTORY = 3
#: API 684's amplification factor below which a mode is critically damped (no
#: separation margin is required), and the log decrement it means when no peak is
#: read: ``AF ~ pi / delta`` for light damping (shared/spec/API684.md), so
#: ``delta > pi / 2.5 = 1.257``.
CRITICALLY_DAMPED_AF = 2.5
CRITICALLY_DAMPED_LOG_DEC = math.pi / CRITICALLY_DAMPED_AF


def critically_damped_text(log_dec: float) -> str:
    """What a critical speed of log decrement ``log_dec`` is, for API 684, in words."""
    return (
        f"critically damped (AF ~ pi / log dec = {math.pi / log_dec:.2g} < "
        f"{CRITICALLY_DAMPED_AF:g}): no separation margin required"
    )


@dataclass(frozen=True)
class Crossing:
    """A crossing of a branch with the synchronous line: a critical speed.

    Attributes
    ----------
    branch : int
        Column of the branch in :attr:`Campbell.eigenvalue`.
    direction : str
        ``"forward"`` or ``"backward"``.
    speed : float
        The critical speed, rad/s (``Re omega = +-Omega`` there).
    log_dec : float
        Logarithmic decrement of the whirl there.
    """

    branch: int
    direction: str
    speed: float
    log_dec: float

    @property
    def critically_damped(self) -> bool:
        """API 684's reading: amplification factor (``~ pi / log_dec``) below 2.5, so
        no separation margin is required."""
        return bool(self.log_dec > CRITICALLY_DAMPED_LOG_DEC)


@dataclass(frozen=True, repr=False)
class Campbell(Tabular):
    """Whirl roots over spin speed.

    Attributes
    ----------
    speed : ndarray, shape (S,)
        Spin speeds, rad/s.
    eigenvalue : ndarray of complex, shape (S, B)
        Root ``omega`` of each branch at each speed, rad/s (``NaN`` where a branch
        could not be followed; a warning says so).
    direction : tuple of str, length B
        ``"forward"``, ``"backward"``, ``"mixed"`` or ``"planar"`` for each branch:
        for anisotropic supports the direction it whirls in at most speeds (planar
        orbits aside), else its sign at the first speed.
    whirl : ndarray of str, shape (S, B)
        The direction of each branch at each speed: for anisotropic supports from
        its orbits (:mod:`rotorbeam.analysis.direction`; a branch may change
        direction with speed), else from the sign of ``Re omega``; ``""`` where the
        branch was lost.
    forward_share : ndarray, shape (S, B)
        The forward component's share of the shaft's kinetic energy (1 or 0 for
        isotropic supports; NaN where the branch was lost).
    crossings : tuple of Crossing
        Critical speeds where branches cross the synchronous line, ascending.
    warnings : tuple of str
        Numerical trouble, in plain words.
    """

    speed: np.ndarray
    eigenvalue: np.ndarray
    direction: tuple[str, ...]
    crossings: tuple[Crossing, ...]
    warnings: tuple[str, ...] = ()
    whirl: np.ndarray | None = None
    forward_share: np.ndarray | None = None

    @property
    def unstable(self) -> np.ndarray:
        """Where a branch has a negative log decrement (it grows), shape (S, B)."""
        with np.errstate(invalid="ignore"):
            return self.eigenvalue.imag < -1e-9 * np.abs(self.eigenvalue)

    @property
    def frequency(self) -> np.ndarray:
        """Damped natural frequency ``|Re omega|``, rad/s, shape (S, B)."""
        return np.abs(self.eigenvalue.real)

    @property
    def log_dec(self) -> np.ndarray:
        """Logarithmic decrement ``2 pi Im omega / |Re omega|``, shape (S, B)."""
        return 2 * np.pi * self.eigenvalue.imag / np.abs(self.eigenvalue.real)

    @property
    def damping_ratio(self) -> np.ndarray:
        """``Im omega / |omega|``, shape (S, B)."""
        return self.eigenvalue.imag / np.abs(self.eigenvalue)

    def _data(self) -> DataSpec:
        grid = ("speed", "branch")
        branches = len(self.direction)
        data = {
            "eigenvalue": Variable(grid, self.eigenvalue, "rad/s", "whirl root omega"),
            "frequency": Variable(grid, self.frequency, "rad/s", "damped natural frequency"),
            "log_dec": Variable(grid, self.log_dec, "1", "logarithmic decrement"),
            "damping_ratio": Variable(grid, self.damping_ratio, "1", "damping ratio"),
            "unstable": Variable(grid, self.unstable, "1", "negative log decrement"),
        }
        if self.whirl is not None:
            data["whirl"] = Variable(grid, np.asarray(self.whirl, dtype=str), "", "whirl there")
        if self.forward_share is not None:
            data["forward_share"] = Variable(
                grid, self.forward_share, "1", "forward share of the shaft's kinetic energy"
            )
        along = ("crossing",)
        c = self.crossings
        data["crossing_branch"] = Variable(
            along, np.array([x.branch + 1 for x in c], dtype=int), "1", "branch number"
        )
        data["crossing_direction"] = Variable(
            along, np.array([x.direction for x in c], dtype=str), "", "whirl direction"
        )
        data["crossing_speed"] = Variable(
            along, np.array([x.speed for x in c], dtype=float), "rad/s", "critical speed"
        )
        data["crossing_log_dec"] = Variable(
            along, np.array([x.log_dec for x in c], dtype=float), "1", "log decrement there"
        )
        data["crossing_critically_damped"] = Variable(
            along,
            np.array([x.critically_damped for x in c], dtype=bool),
            "1",
            "critically damped (API 684: AF ~ pi / log dec < 2.5)",
        )
        # F1, F2, ..., B1, ...: by direction and order, numbered from 1
        labels = [
            f"{d[0].upper()}{list(self.direction[: b + 1]).count(d)}"
            for b, d in enumerate(self.direction)
        ]
        unstable = int(np.count_nonzero(self.unstable))
        return DataSpec(
            title="Campbell diagram",
            dims=grid,
            coords={
                "speed": Variable(("speed",), self.speed, "rad/s", "spin speed"),
                "branch": Variable(("branch",), np.arange(1, branches + 1), "1", "branch number"),
                "direction": Variable(
                    ("branch",), np.array(self.direction, dtype=str), "", "branch direction"
                ),
                "label": Variable(("branch",), np.array(labels, dtype=str), "", "branch name"),
                "crossing": Variable(along, np.arange(1, len(c) + 1), "1", "crossing number"),
            },
            data=data,
            headline=(
                f"{branches} branches; 1X crossings at {listing([x.speed for x in c], 'rad/s')}"
                + (f"; {unstable} unstable point(s)" if unstable else "")
            ),
        )

    def plot(self, **options: object):
        """The Campbell diagram (:func:`rotorbeam.plotting.campbell_figure`)."""

        return campbell_figure(self, **options)


def _speeds(speeds: object) -> np.ndarray:
    array = np.atleast_1d(np.asarray(speeds, dtype=float))
    if array.ndim != 1 or array.size < 2:
        raise RotorbeamError("speeds: give at least two spin speeds in rad/s")
    if np.any(~np.isfinite(array)) or np.any(array < 0) or np.any(np.diff(array) <= 0):
        raise RotorbeamError("speeds: spin speeds must be finite, >= 0 rad/s and increasing")
    return array


def _track(lay, solver, spins, guess, max_step, tolerance=NEWTON_TOLERANCE):
    """Newton's method on whirl roots at their spins, all at once
    (:func:`rotorbeam.analysis.roots.newton_log`; the tolerance of
    :data:`rotorbeam.analysis.whirl.NEWTON_TOLERANCE`)."""
    spins = np.asarray(spins, dtype=float)
    target = prepared(lay, solver)

    def log_function(points: np.ndarray, index: np.ndarray) -> np.ndarray:
        return characteristic(target, points, spins[index], solver=solver).log_si

    return newton_log(log_function, guess, tolerance=tolerance, max_step=max_step)


def _predict(history, speeds: np.ndarray) -> np.ndarray:
    """Roots at ``speeds`` from the last accepted ones: the polynomial in speed through
    them (Lagrange's form; a constant through one)."""
    known = np.array([entry[0] for entry in history])
    roots = np.array([entry[1] for entry in history])  # (H, B)
    guess = np.zeros((speeds.size, roots.shape[1]), dtype=complex)
    for i, node in enumerate(known):
        others = np.delete(known, i)
        weight = np.prod((speeds[:, None] - others[None, :]) / (node - others[None, :]), axis=1)
        guess += weight[:, None] * roots[i][None, :]
    return guess


def _correct(lay, solver, speeds: np.ndarray, guess: np.ndarray, alive: np.ndarray, history):
    """Newton on all branches at all ``speeds`` at once; ok where each stays near its guess.

    ``history`` (the accepted speeds and roots the guess extrapolates) also bounds the
    highest branch of each direction, which no branch bounds from above: it must stay
    as near its guess as the step predicted, or as near the line through its two
    previous roots as a quarter of that line's step; else it may have stepped onto
    the next root up, which no branch follows.

    Returns the roots and whether each is accepted.
    """
    m, b = guess.shape
    # On anisotropic supports every mode is a mirror pair (omega, -conj(omega)) of the
    # doubled Delta and one of each is followed: the other branches' mirrors are roots
    # too, which no branch may step to.
    mirrored = _mirrored(lay)
    spacing = _distances(guess, guess, mirrored)
    nearest = spacing.min(axis=2)
    max_step = np.maximum(nearest / 3, 1e-9 * np.abs(guess)).reshape(-1)
    roots, converged = _track(lay, solver, np.repeat(speeds, b), guess.reshape(-1), max_step)
    roots = roots.reshape(m, b)
    converged = converged.reshape(m, b)
    # A root stays on its branch if it moved little against the spacing of the branches,
    # or little against its own size (a nearly degenerate pair, e.g. the two planar
    # modes of anisotropic supports at zero spin, splits faster than its spacing), and
    # no two branches reached the same root.
    moved = np.abs(roots - guess)
    near = (moved < 0.25 * nearest) | (moved < SMALL_MOVE * np.abs(guess))
    gaps = _distances(roots, roots, mirrored)
    distinct = ~np.any(gaps <= 1e-8 * np.abs(roots)[:, :, None], axis=2)
    if len(history) >= 2:
        top = _highest(guess[0], mirrored)
        (s0, r0), (s1, r1) = history[-2], history[-1]
        before = np.vstack([r1[None, :], guess[:-1]])
        predicted = np.abs(guess - before)
        # The line through the two roots before each one (accepted, then corrected).
        at = np.concatenate([[s0, s1], speeds])
        chain = np.vstack([r0[None, :], r1[None, :], roots])
        slope = (chain[1:-1] - chain[:-2]) / np.diff(at)[:-1, None]
        line_step = slope * np.diff(at)[1:, None]
        off_line = np.abs(roots - chain[1:-1] - line_step)
        size = SMALL_MOVE * np.abs(guess[:, top])
        near[:, top] &= (moved[:, top] < np.maximum(predicted[:, top], size)) | (
            off_line[:, top] < 0.25 * np.abs(line_step[:, top]) + size
        )
    ok = converged & near & distinct & np.isfinite(roots)
    return roots, ok | ~alive[None, :]


def _mirrored(lay) -> bool:
    """Whether every root has a mirror ``-conj(omega)`` (anisotropic supports; ``lay``
    a layout or a prepared ``Delta``)."""
    return not lay.isotropic


def _highest(roots: np.ndarray, mirrored: bool) -> np.ndarray:
    """The branches with no branch above them: the highest ``Re omega > 0`` and the
    lowest ``Re omega < 0`` (with ``mirrored``, the highest ``|Re omega|``)."""
    if mirrored:
        return np.array([int(np.argmax(np.abs(roots.real)))])
    picks = []
    for side in (roots.real > 0, roots.real < 0):
        if side.any():
            index = np.flatnonzero(side)
            picks.append(int(index[np.argmax(np.abs(roots.real[index]))]))
    return np.array(picks, dtype=int)


def _distances(a: np.ndarray, others: np.ndarray, mirrored: bool) -> np.ndarray:
    """``|a[:, i] - others[:, j]|`` for every pair of branches (inf for ``i = j``), shape
    (m, b, b); with ``mirrored`` the nearer of ``others[:, j]`` and its mirror
    ``-conj(others[:, j])``."""
    b = a.shape[1]
    distance = np.abs(a[:, :, None] - others[:, None, :])
    if mirrored:
        distance = np.minimum(distance, np.abs(a[:, :, None] + np.conj(others)[:, None, :]))
    distance[:, np.arange(b), np.arange(b)] = np.inf
    return distance


def _substeps(lay, solver, history, target, alive, notes):
    """Reach ``target`` from the last accepted speed in sub-steps; ``alive`` is updated
    in place for branches that cannot be followed. Returns the history with the new
    entries.

    The sub-step is the rest of the step over ``2^h``; up to :data:`SUBSTEPS` of them
    are corrected together (one Newton run for all), and those before the first that
    fails are kept. ``h`` grows by one while the first sub-step fails, up to
    :data:`MAX_HALVINGS`, and falls by one after a run that keeps some.
    """
    speed, roots = history[-1]
    local = list(history)
    halvings = 1
    while speed < target:
        pieces = 2**halvings
        spins = speed + (target - speed) * np.arange(1, min(pieces, SUBSTEPS) + 1) / pieces
        if spins.size == pieces:
            spins[-1] = target
        # Through the history so far, a quadratic: the branches that need sub-steps
        # (two that veer) bend too sharply for a line.
        guess = _predict(local, spins)
        guess[:, ~alive] = roots[~alive]
        new, ok = _correct(lay, solver, spins, guess, alive, local[-2:])
        good = ok.all(axis=1)
        kept = spins.size if good.all() else int(np.argmin(good))
        if kept == 0 and halvings < MAX_HALVINGS:
            halvings += 1
            continue
        if kept == 0:
            lost = np.flatnonzero(~ok[0])
            notes.append(
                f"campbell: branch(es) {[int(b) + 1 for b in lost]} could not be followed past "
                f"{speed:.6g} rad/s"
            )
            alive &= ok[0]
            kept = 1
        for i in range(kept):
            roots = np.where(alive, new[i], roots)
            local = (local + [(spins[i], roots.copy())])[-HISTORY:]
        speed = spins[kept - 1]
        halvings = max(1, halvings - 1)
    return local


@single_blas_thread
def campbell(
    rotor: Rotor,
    speeds: object,
    *,
    count: int = 4,
    solver: SolverName = "assembled",
    progress: Callable[[str, float], None] | None = None,
    delta: Delta | None = None,
) -> Campbell:
    """Campbell diagram data: the lowest ``count`` forward and backward branches.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speeds : array_like, shape (S,)
        Increasing spin speeds, rad/s.
    count : int
        Branches of each direction, the lowest at the first speed. On anisotropic
        supports the branches are the lowest ``2 count`` modes at the first speed, each
        named by the direction it whirls in at most speeds, so not always ``count`` of
        each (:func:`branch_counts_note` says so in words).
    solver : {"assembled", "chain"}
        Which solver evaluates ``Delta``.
    progress : callable, optional
        Called as ``progress(label, fraction)`` as the work goes on (fraction from
        0 to 1), e.g. to draw a progress line; it never changes the result.
    delta : Delta, optional
        ``rotor``'s prepared characteristic function, if the caller has it (else built
        here): one for the start, every speed and the crossings.

    Returns
    -------
    Campbell
    """
    speeds = _speeds(speeds)
    notes: list[str] = []
    # Delta prepared once, for the start, every speed and the crossings.
    prepared_lay = prepared(layout(rotor) if delta is None else delta, solver)
    lay = prepared_lay.layout
    roots, direction, mergeable = _start(rotor, speeds[0], count, solver, prepared_lay, notes)
    table = _followed_branches(prepared_lay, solver, speeds, roots, progress, notes)
    whirl, share = _directions(prepared_lay, speeds, table)
    if not lay.isotropic:
        # A branch is named by the direction it whirls in at most speeds (planar
        # orbits, e.g. at zero spin, do not vote): at zero spin every mode on
        # anisotropic supports is planar, which says nothing of its branch.
        direction = tuple(_prevailing(whirl[:, b], direction[b]) for b in range(table.shape[1]))
    crossings = _crossings(prepared_lay, speeds, table, direction, solver, notes)
    with np.errstate(invalid="ignore"):
        unstable = table.imag < -1e-9 * np.abs(table)
    for b in np.flatnonzero(unstable.any(axis=0)):
        where = speeds[unstable[:, b]]
        notes.append(
            f"campbell: branch {b + 1} ({direction[b]}) is UNSTABLE (negative log decrement) "
            f"from {where.min():.6g} to {where.max():.6g} rad/s"
        )
    # Once each (a note of the supports comes from every evaluation that raised it).
    notes = list(dict.fromkeys(notes))
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    for message in mergeable:
        warnings.warn(message, stacklevel=2)
    return Campbell(
        speed=speeds,
        eigenvalue=table,
        direction=direction,
        crossings=crossings,
        warnings=tuple(notes + [str(m) for m in mergeable]),
        whirl=whirl,
        forward_share=share,
    )


def _start(rotor, spin: float, count: int, solver, target, notes: list[str]):
    """The branches' roots at the first speed (a whole whirl search) and their
    directions; ``notes`` gets its warnings but those that merge with their kind (a
    bearing table's range), returned as warnings to pass on as themselves."""
    lay = target.layout
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RotorbeamWarning)
        # (Anisotropic supports: each mode once, planar ones counting for both
        # directions; 2 count modes give the branches of count of each.)
        wanted = count if lay.isotropic else 2 * count
        start = whirl_frequencies(rotor, spin, count=wanted, solver=solver, delta=target)
    groups: dict[object, list] = {}
    for w in caught:
        key = getattr(w.message, "merge_key", None)
        if key is not None:
            groups.setdefault(key, []).append(w.message)
    mergeable = [type(g[0]).merged(g) if len(g) > 1 else g[0] for g in groups.values()]
    notes += [str(w.message) for w in caught if getattr(w.message, "merge_key", None) is None]
    sets = [(name, getattr(start, name)) for name in ("forward", "backward", "mixed", "planar")]
    roots = np.concatenate([ws.eigenvalue for _, ws in sets])
    direction = tuple(name for name, ws in sets for _ in range(ws.eigenvalue.size))
    if not lay.isotropic:
        lowest = np.argsort(np.abs(roots.real), kind="stable")[: 2 * count]
        roots = roots[lowest]
        direction = tuple(direction[i] for i in lowest)
    return roots, direction, mergeable


def _followed_branches(target, solver, speeds, roots, progress, notes) -> np.ndarray:
    """Every branch followed from ``roots`` (at ``speeds[0]``) over ``speeds``: the
    roots, shape ``(S, B)``, NaN where a branch was lost.

    Blocks of speeds are predicted ahead and corrected in one go; on a failure the
    speeds before it are kept and the block shrinks; a single step too long for some
    branch is crossed in sub-steps (:func:`_substeps`).
    """
    table = np.full((speeds.size, roots.size), np.nan + 0j)
    alive = np.ones(roots.size, dtype=bool)
    table[0] = roots
    history = [(speeds[0], roots.copy())]
    k, block = 0, 4
    while k < speeds.size - 1:
        stop = min(speeds.size - 1, k + block)
        targets = speeds[k + 1 : stop + 1]
        guess = _predict(history, targets)
        guess[:, ~alive] = history[-1][1][~alive]
        new, ok = _correct(target, solver, targets, guess, alive, history)
        good = ok.all(axis=1)
        accepted = targets.size if good.all() else int(np.argmin(good))
        for i in range(accepted):
            entry = (targets[i], np.where(alive, new[i], history[-1][1]))
            table[k + 1 + i] = np.where(alive, new[i], np.nan)
            history = (history + [entry])[-HISTORY:]
        k += accepted
        if accepted == targets.size:
            block = min(2 * block, MAX_BLOCK)
        else:
            block = max(1, block // 2)
        if accepted == 0:
            # One speed step is too long for some branch: cross it in smaller steps.
            # (A smaller block would retry the same first speed from the same
            # prediction, and fail the same way.)
            local = _substeps(target, solver, history, speeds[k + 1], alive, notes)
            k += 1
            table[k] = np.where(alive, local[-1][1], np.nan)
            # Keep the history on the grid's spacing, for the next block's prediction.
            history = (history + [local[-1]])[-HISTORY:]
        if progress is not None:
            progress("Campbell diagram", k / (speeds.size - 1))
    return table


def branch_counts_note(diagram: Campbell, count: int) -> str | None:
    """Why a diagram asked for ``count`` branches of each direction has not that many
    of each (anisotropic supports), in words; None when it has."""
    named = {d: diagram.direction.count(d) for d in dict.fromkeys(diagram.direction)}
    if all(n == count for n in named.values()):
        return None
    told = ", ".join(f"{n} {d}" for d, n in named.items())
    return (
        f"campbell: {told} branches, not {count} of each direction: on anisotropic "
        f"supports the branches are the lowest {2 * count} modes at the first speed, each "
        "named by the direction it whirls in at most speeds"
    )


def _prevailing(whirl: np.ndarray, start: str) -> str:
    """The direction a branch whirls in at most of its speeds, planar ones aside."""
    names, counts = np.unique(whirl[(whirl != "") & (whirl != "planar")], return_counts=True)
    return str(names[np.argmax(counts)]) if names.size else start


def _directions(target, speeds: np.ndarray, table: np.ndarray):
    """Direction and forward energy share of every branch at every speed (``target``:
    the rotor's prepared ``Delta``)."""
    lay = target.layout
    found = np.isfinite(table)
    whirl = np.full(table.shape, "", dtype="<U8")
    share = np.full(table.shape, np.nan)
    if lay.isotropic:
        whirl[found] = np.where(table[found].real > 0, "forward", "backward")
        share[found] = (table[found].real > 0).astype(float)
        return whirl, share

    # Classify the representative with Re omega > 0 of each mirror pair.
    spins = np.broadcast_to(speeds[:, None], table.shape)[found]
    roots = table[found]
    positive = np.where(roots.real < 0, -np.conj(roots), roots)
    names, parts = mode_directions(lay, positive, spins, delta=target)
    whirl[found], share[found] = names, parts
    return whirl, share


def _crossings(target, speeds, table, direction, solver, notes) -> tuple[Crossing, ...]:
    """Refine every sign change of ``|Re omega| - Omega`` along each branch (``target``:
    the rotor's prepared ``Delta``)."""
    lay = target.layout
    if not lay.isotropic:
        # The doubled Delta holds every mode on the line omega = +Omega (its mirror on
        # -Omega): follow each branch's representative with Re omega > 0 there.
        table = np.where(table.real < 0, -np.conj(table), table)
        direction = ("forward",) * len(direction)
    seeds: dict[str, list[tuple[int, float, float]]] = {"forward": [], "backward": []}
    for b, name in enumerate(direction):
        gap = np.abs(table[:, b].real) - speeds
        for k in np.flatnonzero(np.sign(gap[:-1]) * np.sign(gap[1:]) < 0):
            t = gap[k] / (gap[k] - gap[k + 1])
            speed = speeds[k] + t * (speeds[k + 1] - speeds[k])
            eta = table[k, b].imag + t * (table[k + 1, b].imag - table[k, b].imag)
            seeds[name].append((b, speed, eta))
        # A speed of the grid that is a crossing to round-off (a gap of exactly 0).
        for k in np.flatnonzero(gap == 0.0):
            seeds[name].append((b, speeds[k], table[k, b].imag))
    # Both directions' crossings refined together: one Newton iteration is one call.
    items = [(name, *item) for name, entries in seeds.items() for item in entries]
    found = []
    if not items:
        return ()
    names = np.array([i[0] for i in items])
    branch = np.array([i[1] for i in items])
    speed = np.array([i[2] for i in items])
    eta = np.array([i[3] for i in items])
    signs = np.array([SIGN[name] for name in names])
    speed, eta, ok = synchronous_newton(target, signs, speed, eta, solver=solver, tolerance=1e-12)
    labels = list(names)
    if not lay.isotropic:
        # Named as the critical speeds name them (planar ones forward, mixed ones by
        # where most of their kinetic energy whirls).
        kinds, shares = mode_directions(lay, speed + 1j * eta, speed, delta=target)
        labels = list(np.where(listed_backward(kinds, shares), "backward", "forward"))
    for name, b, s, e, good, label in zip(names, branch, speed, eta, ok, labels, strict=True):
        if good:
            found.append(Crossing(int(b), str(label), float(s), float(2 * np.pi * e / s)))
        elif 2 * np.pi * e / s > CRITICALLY_DAMPED_LOG_DEC:
            # So damped that the 1X line only grazes the branch: no resonance to refine.
            notes.append(
                f"campbell: the {name} crossing near {s:.6g} rad/s is "
                f"{critically_damped_text(float(2 * np.pi * e / s))}; not refined"
            )
        else:
            notes.append(f"campbell: the {name} crossing near {s:.6g} rad/s did not converge")
    return tuple(sorted(found, key=lambda c: (c.direction != "forward", c.speed)))
