"""The one pint unit registry of rotorbeam, configured when this module is imported.

Only :mod:`rotorbeam.units` imports it, and only when a model file writes a number with
its unit: building pint's registry takes about a second, which a file in bare SI
numbers (and ``import rotorbeam``) should not pay.

Three choices differ from pint's defaults:

- magnitudes and conversion factors are exact fractions (``non_int_type=Fraction``),
  so ``"25 um"`` is the double nearest to 2.5e-5 m and a file written in mm gives the
  same numbers as one written in m;
- ``Hz`` is a cycle per second, ``2 pi rad/s``: rotorbeam's speeds and frequencies are
  angular (rad/s), as in the bearing tables (:mod:`rotorbeam.bearing_table`);
- ``mil`` is a thousandth of an inch (the vibration engineer's mil), not pint's
  angular mil.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pint

__all__ = ["UREG"]


def _registry() -> pint.UnitRegistry:
    # Load pint's definitions into an empty registry, then the two redefinitions,
    # before any unit is looked up (pint resolves units on first use; a registry built
    # from its default file would already hold the old meaning of ``mil``).
    registry: pint.UnitRegistry = pint.UnitRegistry(
        None, non_int_type=Fraction, on_redefinition="ignore"
    )
    registry.load_definitions(Path(pint.__file__).parent / "default_en.txt")
    registry.define("hertz = revolution / second = Hz")
    registry.define("mil = 1e-3 * inch")
    return registry


#: The registry every unit in a model file is read with.
UREG = _registry()
