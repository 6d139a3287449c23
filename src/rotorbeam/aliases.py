"""Old attribute names of the result types, kept working while branches merge.

The result types share one vocabulary (``speed`` for the spin speed, ``log_dec``,
``frequency`` for the damped natural frequency ``|Re omega|``, ``overdamped`` only
as "is overdamped", ``root_count`` for every ``(found, expected)`` record). The
names they replaced read the new attributes through the read-only properties
listed here, in one place; :func:`install` adds them (``rotorbeam/__init__.py``
calls it once).
"""

from __future__ import annotations

import importlib

__all__ = ["ALIASES", "install"]

# alias kept for merging; to be removed
#: (module, class, old name, new name).
ALIASES: tuple[tuple[str, str, str, str], ...] = (
    ("rotorbeam.analysis.whirl", "Whirl", "spin", "speed"),
    ("rotorbeam.analysis.whirl", "Whirl", "overdamped", "overdamped_decay_rate"),
    ("rotorbeam.analysis.whirl", "Whirl", "counted", "root_count"),
    ("rotorbeam.analysis.critical", "CriticalSpeeds", "checked", "root_count"),
    ("rotorbeam.analysis.characteristic", "Characteristic", "spin", "speed"),
    ("rotorbeam.fem.eigen", "WhirlEigenvalues", "spin", "speed"),
    ("rotorbeam.fem.eigen", "WhirlEigenvalues", "log_decrement", "log_dec"),
    ("rotorbeam.fem.eigen", "WhirlEigenvalues", "natural_frequency", "frequency"),
)


def _alias(new: str) -> property:
    def read(self):
        return getattr(self, new)

    return property(read, doc=f"Old name of :attr:`{new}` (alias kept for merging).")


def install() -> None:
    """Add every alias of :data:`ALIASES` to its class (again is harmless)."""
    for module, cls, old, new in ALIASES:
        kind = getattr(importlib.import_module(module), cls)
        setattr(kind, old, _alias(new))
