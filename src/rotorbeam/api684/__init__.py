"""API 684 / API 617 lateral checks (docs/theory.md section 11).

- :mod:`~rotorbeam.api684.criteria`: the standards' formulas (separation margin,
  unbalance, vibration limit, scale factor) and the separation margins of a result;
- :mod:`~rotorbeam.api684.standard_unbalance`: the standard unbalance of a mode, placed
  at its antinodes, and its response at the probes and close clearances;
- :mod:`~rotorbeam.api684.assessment`: every check the data allow, one table per mode
  (:func:`api684_checks`).

The machine data (``[machine]``: speeds, probes, clearances, stages and their
anticipated cross-coupling) are :mod:`rotorbeam.machine`'s.
"""

from rotorbeam.api684.assessment import DEFAULTS, Assessment, Check, ModeChecks, api684_checks
from rotorbeam.api684.criteria import (
    CLAUSES,
    SeparationMargins,
    required_separation_margin,
    separation_margins,
    unbalance_amount,
    unbalance_scale_factor,
    vibration_limit,
)

__all__ = [
    "CLAUSES",
    "DEFAULTS",
    "Assessment",
    "Check",
    "ModeChecks",
    "SeparationMargins",
    "api684_checks",
    "required_separation_margin",
    "separation_margins",
    "unbalance_amount",
    "unbalance_scale_factor",
    "vibration_limit",
]
