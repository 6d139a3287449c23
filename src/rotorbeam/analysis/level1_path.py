"""Level I stability by continuation: the first forward whirl root followed from Q to Q.

A whole whirl search (:func:`rotorbeam.analysis.whirl.whirl_frequencies`: its
finite-element seeds, Newton's method, the argument principle's count and the modes'
directions) at each ``Q`` of the Level I sweep finds the same root again and again: the
first forward one moves little from one ``Q`` to the next. Here one whole search at the
sweep's start gives the roots to follow: the first forward root and its neighbours
(the other roots the search reported, which keep each start in its own basin:
:func:`rotorbeam.analysis.whirl.refine_whirl` limits each step to a third of the
distance to the nearest other start). At each next ``Q`` they are predicted from the
last two (linear extrapolation) and refined together by Newton's method on the exact
``Delta`` of the rotor with that ``Q``. A step is kept only if every root converged,
each stayed in its basin (it moved less than :data:`BASIN` of the distance from its
prediction to the nearest other one), and the followed root is still a forward,
oscillating root below every other forward root followed; otherwise a whole search at
that ``Q`` takes over, and if its first forward root is not the one followed (a mode
switch) the path is abandoned. A whole search at the sweep's end must find the
followed root as its first forward root (to :data:`SAME_MODE`), or the path is
abandoned too: the caller then makes a whole search at every ``Q``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.whirl import OVERDAMPED, Whirl

__all__ = [
    "BASIN",
    "SAME_MODE",
    "FirstForwardPath",
    "follow_first_forward",
    "followed_roots",
    "same_root",
    "trusted_step",
]

#: The followed root and a whole search's first forward root are the same root when
#: they agree to this (relative): both are Newton's roots on the same exact ``Delta``,
#: to its tolerance of 1e-13, and distinct roots of a search are at least 1e-8 apart.
SAME_MODE = 1e-8
#: A refined root stayed in its basin when it lies nearer its prediction than this
#: fraction of the distance from the prediction to the nearest other prediction (the
#: midpoint to that neighbour: past it the root may be the neighbour's).
BASIN = 0.5

#: ``refine(q, seeds, forward)``: the followed roots at ``q`` from ``seeds``, or None
#: where the step cannot be trusted (see :func:`trusted_step`).
Refine = Callable[[float, np.ndarray, np.ndarray], "np.ndarray | None"]


def followed_roots(whirl: Whirl, isotropic: bool) -> tuple[np.ndarray, np.ndarray]:
    """The roots to follow from a whole search: its first forward root first, then the
    other roots it reported.

    With anisotropic supports a backward mode is reported as its mirror root
    (``Re omega < 0``): the mode's root near the forward ones is ``-conj`` of it, and
    that is followed. Returns the roots and which of them are forward modes.
    """
    backward = whirl.backward.eigenvalue
    if not isotropic:
        backward = -np.conj(backward)
    groups = (
        (whirl.forward.eigenvalue, True),
        (backward, False),
        (whirl.mixed.eigenvalue, False),
        (whirl.planar.eigenvalue, False),
    )
    roots = np.concatenate([np.asarray(g, dtype=complex) for g, _ in groups])
    forward = np.concatenate([np.full(np.size(g), f) for g, f in groups])
    return roots, forward


def trusted_step(seeds: np.ndarray, roots: np.ndarray, forward: np.ndarray) -> bool:
    """Whether refined ``roots`` are the followed roots at their new ``Q``.

    Each stayed in its basin (nearer its seed than :data:`BASIN` of the distance to the
    nearest other seed), and the first is a forward, oscillating root with ``Re omega``
    below every other forward root's.
    """
    if seeds.size > 1:
        distance = np.abs(seeds[:, None] - seeds[None, :])
        np.fill_diagonal(distance, np.inf)
        if np.any(np.abs(roots - seeds) >= BASIN * distance.min(axis=1)):
            return False
    first = roots[0]
    if not (first.real > 0 and first.imag < OVERDAMPED * abs(first)):
        return False
    others = roots[1:][forward[1:]]
    return bool(np.all(others.real > first.real))


@dataclass(frozen=True)
class FirstForwardPath:
    """The first forward root followed along a Level I sweep.

    Attributes
    ----------
    q : ndarray
        The sweep's cross-coupled stiffnesses, N/m.
    roots : tuple of ndarray
        The roots followed at each ``q`` (the first forward one first), rad/s.
    forward : tuple of ndarray of bool
        Which of them are forward modes.
    """

    q: np.ndarray
    roots: tuple[np.ndarray, ...]
    forward: tuple[np.ndarray, ...]

    @property
    def first(self) -> np.ndarray:
        """The first forward root at each ``q``, rad/s."""
        return np.array([r[0] for r in self.roots])

    def seeds(self, value: float) -> tuple[np.ndarray, np.ndarray]:
        """Starts for the roots at ``Q = value``: linear interpolation between the two
        nearest ``q`` of the sweep (extrapolation past its ends), and which are forward."""
        k = int(np.clip(np.searchsorted(self.q, value) - 1, 0, self.q.size - 2))
        low, high = self.roots[k], self.roots[k + 1]
        if low.size != high.size:  # (a whole search restarted the path between them)
            near = k if abs(value - self.q[k]) <= abs(value - self.q[k + 1]) else k + 1
            return self.roots[near], self.forward[near]
        t = (value - self.q[k]) / (self.q[k + 1] - self.q[k])
        return low + t * (high - low), self.forward[k]


def same_root(a: complex, b: complex) -> bool:
    """Whether two roots are one, to :data:`SAME_MODE`."""
    return abs(a - b) <= SAME_MODE * max(abs(a), abs(b))


def follow_first_forward(
    q: np.ndarray,
    search: Callable[[float], Whirl],
    refine: Refine,
    isotropic: bool,
    progress: Callable[[float], None] | None = None,
) -> FirstForwardPath | None:
    """The first forward root followed over the sweep ``q`` (see the module's text).

    Parameters
    ----------
    q : ndarray
        The sweep, ascending, N/m (at least 2 values).
    search : callable
        ``search(q) -> Whirl``: a whole whirl search with ``Q = q``.
    refine : callable
        ``refine(q, seeds, forward)``: the roots refined at ``Q = q`` from ``seeds``, or
        None where the step cannot be trusted (:func:`trusted_step`).
    isotropic : bool
        Whether the rotor's supports (with ``Q``) are isotropic.
    progress : callable, optional
        Called with the fraction of the sweep done, after each ``q``.

    Returns
    -------
    FirstForwardPath or None
        None on a mode switch: the caller searches every ``q`` whole.
    """
    roots, forward = followed_roots(search(float(q[0])), isotropic)
    path, flags = [roots], [forward]
    if progress is not None:
        progress(1 / q.size)
    for i in range(1, q.size):
        value, seeds = float(q[i]), path[-1]
        if i >= 2 and path[-2].size == seeds.size:  # the last two extrapolated
            seeds = seeds + (seeds - path[-2]) * (value - q[i - 1]) / (q[i - 1] - q[i - 2])
        refined, forward = refine(value, seeds, flags[-1]), flags[-1]
        if refined is None or i == q.size - 1:
            # A whole search where the step cannot be trusted, and at the sweep's end
            # to verify the path: its first forward root must be the one followed.
            found, found_forward = followed_roots(search(value), isotropic)
            if refined is not None:
                if not same_root(refined[0], found[0]):
                    return None
            elif not _continues(seeds, found[0]):
                return None
            else:
                refined, forward = found, found_forward
        path.append(refined)
        flags.append(forward)
        if progress is not None:
            progress((i + 1) / q.size)
    return FirstForwardPath(q=np.asarray(q, dtype=float), roots=tuple(path), forward=tuple(flags))


def _continues(seeds: np.ndarray, root: complex) -> bool:
    """Whether ``root`` lies in the basin of the first seed (the followed root's
    prediction): nearer it than :data:`BASIN` of its distance to the others."""
    if seeds.size < 2:
        return True
    return bool(abs(root - seeds[0]) < BASIN * np.abs(seeds[1:] - seeds[0]).min())
