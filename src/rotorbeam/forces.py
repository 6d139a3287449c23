"""Harmonic forces on the shaft: a model file's ``[[forces]]`` entries.

A force acts at one axial position, in a fixed lateral direction (``y`` or ``z``:
``f(t) = A cos(omega t + phase)``) or rotating (``forward``: ``f_y + j f_z = A
exp(j (omega t + phase))``; ``backward``: ``A exp(j (phase - omega t))``), at a
frequency that is a multiple of the spin speed (``harmonic = n``: ``omega = n
Omega``, any real ``n >= 0``: 1 is unbalance-like, 2 misalignment, a blade-passing
or electrical order) or fixed (``frequency``, rad/s: a foundation or a
neighbouring machine). A force at harmonic (or frequency) 0 is static and must act
in ``y`` or ``z``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

from rotorbeam.errors import field_error

__all__ = ["FORCE_DIRECTIONS", "Force", "ForceDirection"]

ForceDirection = Literal["y", "z", "forward", "backward"]
FORCE_DIRECTIONS: tuple[str, ...] = get_args(ForceDirection)
#: Largest force amplitude, N, and harmonic order / frequency (rad/s) accepted.
MAX_FORCE = 1e12
MAX_HARMONIC = 1e4
MAX_FREQUENCY = 1e7


def _real(name: str, value: object, unit: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(name, f"must be a number (in {unit})", value=value)
    number = float(value)
    if not (math.isfinite(number) and low <= number <= high):
        raise field_error(name, f"must lie in [{low:g}, {high:g}] (in {unit})", value=value)
    return number


@dataclass(frozen=True)
class Force:
    """A harmonic force on the shaft.

    Parameters
    ----------
    x : float
        Axial position, m.
    amplitude : float
        Amplitude ``A``, N (0-peak).
    direction : {"y", "z", "forward", "backward"}
        Fixed direction, or rotating with or against the spin.
    phase : float
        Phase, rad.
    harmonic : float or None
        ``omega = harmonic * Omega`` (give this or ``frequency``).
    frequency : float or None
        A fixed excitation frequency, rad/s.
    name : str
        Label in tables (default ``F<number>``).
    """

    x: float
    amplitude: float
    direction: ForceDirection = "y"
    phase: float = 0.0
    harmonic: float | None = None
    frequency: float | None = None
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", _real("x", self.x, "m", -math.inf, math.inf))
        object.__setattr__(
            self, "amplitude", _real("amplitude", self.amplitude, "N", 0.0, MAX_FORCE)
        )
        object.__setattr__(self, "phase", _real("phase", self.phase, "rad", -1e3, 1e3))
        if self.direction not in FORCE_DIRECTIONS:
            allowed = ", ".join(repr(d) for d in FORCE_DIRECTIONS)
            raise field_error("direction", f"must be one of {allowed}", value=self.direction)
        if not isinstance(self.name, str):
            raise field_error("name", "must be a string", value=self.name)
        if (self.harmonic is None) == (self.frequency is None):
            raise field_error(
                "harmonic",
                "give either harmonic (a multiple of the spin speed) or frequency (rad/s), "
                "not both nor neither",
                value=self.harmonic,
            )
        raw = self.harmonic if self.harmonic is not None else self.frequency
        if self.harmonic is not None:
            n = _real("harmonic", self.harmonic, "multiples of the spin speed", 0.0, MAX_HARMONIC)
            object.__setattr__(self, "harmonic", n)
            key, value = "harmonic", n
        else:
            f = _real("frequency", self.frequency, "rad/s", 0.0, MAX_FREQUENCY)
            object.__setattr__(self, "frequency", f)
            key, value = "frequency", f
        if value == 0.0 and self.rotating:
            raise field_error(
                key,
                f"a static force (at {key} 0) cannot rotate: give direction 'y' or 'z', or "
                f"a {key} > 0 for the {self.direction} rotating force",
                value=raw,
            )

    @property
    def rotating(self) -> bool:
        """True for a forward or backward rotating force."""
        return self.direction in ("forward", "backward")

    def omega(self, spin: float) -> float:
        """The excitation frequency at the spin speed ``spin``, rad/s."""
        return self.harmonic * spin if self.harmonic is not None else self.frequency

    @property
    def key(self) -> tuple[str, float]:
        """``("harmonic", n)`` or ``("frequency", f)``: forces with the same key act at
        the same frequency and their responses add as phasors."""
        if self.harmonic is not None:
            return ("harmonic", self.harmonic)
        return ("frequency", self.frequency)
