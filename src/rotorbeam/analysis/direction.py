"""Whirl direction of a mode from its orbits: forward, backward or mixed.

With anisotropic supports the sign of the whirl frequency no longer says which way
a mode whirls: every free motion is an ellipse at each position,
``w(t) = A exp(j omega t) + conj(B) exp(-j conj(omega) t)``, turning forward where
``|A| > |B|`` and backward where ``|B| > |A|`` (docs/theory.md section 8). A mode
is

* ``"forward"`` or ``"backward"`` when every position that moves turns that way,
* ``"mixed"`` when its orbits change direction along the shaft,
* ``"planar"`` when every orbit that moves is (all but) a straight line: the mode
  is a vibration in a plane, e.g. every mode of a rotor on anisotropic supports at
  zero spin, whose forward and backward components are equal.

Positions whose orbit is smaller than :data:`MOVING` of the largest, or within
:data:`STRAIGHT` of a straight line (``||A| - |B|| <= STRAIGHT (|A| + |B|)``), do
not vote. The forward share of the shaft's kinetic energy,
``int rho S |A|^2 dx / int rho S (|A|^2 + |B|^2) dx``, is returned with it: 1 for a
purely forward mode, 0 for a purely backward one.
"""

from __future__ import annotations

import numpy as np

__all__ = ["listed_backward", "shaft_weights", "whirl_direction"]

#: Orbits smaller than this fraction of the largest one do not vote (near a node the
#: direction of a tiny orbit says nothing about the mode).
MOVING = 0.1
#: Orbits with ``||A| - |B|| <= STRAIGHT (|A| + |B|)`` are all but straight lines: no vote.
STRAIGHT = 0.05


def shaft_weights(layout, x: np.ndarray) -> np.ndarray:
    """Trapezoid weights ``rho S dx`` (kg) of positions ``x`` (sorted, m) along the shaft."""
    x = np.asarray(x, dtype=float)
    fields = layout.field_at(x)
    mass = (layout.rho * layout.area)[fields]
    dx = np.zeros_like(x)
    gaps = np.diff(x)
    dx[:-1] += 0.5 * gaps
    dx[1:] += 0.5 * gaps
    return mass * dx


def whirl_direction(
    forward: np.ndarray, backward: np.ndarray, weights: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Direction and forward energy share of modes from their two components.

    Parameters
    ----------
    forward, backward : ndarray of complex, shape (K, P)
        ``W`` of the forward (``A``) and backward (``B``) components of K modes at
        P positions, m (any common scale per mode).
    weights : ndarray, shape (P,)
        Kinetic-energy weights of the positions (:func:`shaft_weights`), kg.

    Returns
    -------
    direction : ndarray of str, shape (K,)
        ``"forward"``, ``"backward"``, ``"mixed"`` or ``"planar"``.
    forward_share : ndarray, shape (K,)
        Forward share of the shaft's kinetic energy, in [0, 1].
    """
    a, b = np.abs(forward), np.abs(backward)
    energy_a = (weights * a**2).sum(axis=-1)
    energy_b = (weights * b**2).sum(axis=-1)
    total = energy_a + energy_b
    share = np.where(total > 0, energy_a / np.where(total > 0, total, 1.0), 1.0)
    major = a + b
    votes = (major > MOVING * major.max(axis=-1, keepdims=True)) & (
        np.abs(a - b) > STRAIGHT * major
    )
    turns_forward = np.any(votes & (a > b), axis=-1)
    turns_backward = np.any(votes & (b > a), axis=-1)
    direction = np.where(
        turns_forward & turns_backward,
        "mixed",
        np.where(turns_backward, "backward", np.where(turns_forward, "forward", "planar")),
    )
    return direction, share


def listed_backward(direction: np.ndarray, forward_share: np.ndarray) -> np.ndarray:
    """Which modes a forward/backward list (critical speeds, 1X crossings) files as
    backward: backward ones, and mixed ones whose kinetic energy is mostly backward;
    planar ones go with the forward (the unbalance excites them)."""
    return (direction == "backward") | ((direction == "mixed") & (forward_share < 0.5))
