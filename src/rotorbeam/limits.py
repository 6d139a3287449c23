"""The validity ranges of a model's inputs, and the checks that hold values to them.

SI units throughout. A value outside its range is refused with a
:class:`~rotorbeam.errors.RotorbeamError` naming the field, the value and the range
(:func:`bounded`); a legal value that is almost certainly a unit slip is warned about
(the ``PLAUSIBLE_*`` thresholds, :func:`rotorbeam.model.implausible`).
"""

from __future__ import annotations

import math

from rotorbeam.errors import field_error

__all__ = [
    "POSITION_TOLERANCE",
    "LENGTH_RANGE",
    "MODULUS_RANGE",
    "DENSITY_RANGE",
    "SHEAR_COEFFICIENT_RANGE",
    "MAX_MASS",
    "MAX_INERTIA",
    "MAX_ECCENTRICITY",
    "MAX_STIFFNESS",
    "MAX_DAMPING",
    "MAX_SPEED",
    "STRESS_RANGE",
    "PLAUSIBLE_LENGTH",
    "PLAUSIBLE_DIAMETER",
    "PLAUSIBLE_MASS",
    "as_number",
    "bounded",
    "finite",
]

#: Two axial positions closer than this fraction of the shaft length are one station.
POSITION_TOLERANCE = 1e-9

# The validity range of the inputs, SI units: wide enough for any real machine from a
# dental drill to a turbine-generator set, narrow enough that no product the solvers
# form (d^4, rho S L, k L^3 / (E I), ...) can overflow or underflow. Values outside are
# refused, naming the field, the value and the range (README: "Valid inputs and warnings").

#: Segment lengths and diameters and the wall (d - d_in) / 2 of a hollow one, m.
LENGTH_RANGE = (1e-6, 1e4)
#: Young's and shear moduli, Pa (up to 1e18: a shaft made "rigid" on purpose).
MODULUS_RANGE = (1e3, 1e18)
#: Densities, kg/m^3 (down to 1e-12: a shaft made "massless" on purpose).
DENSITY_RANGE = (1e-12, 1e6)
#: Timoshenko shear coefficients (the given one; Cowper's lies in [0.5, 0.9]).
SHEAR_COEFFICIENT_RANGE = (1e-3, 1.0)
#: Disk masses, kg.
MAX_MASS = 1e9
#: Disk moments of inertia, kg m^2.
MAX_INERTIA = 1e9
#: Disk eccentricities, m (a large one on a tiny mass is a point force ``m e Omega^2``).
MAX_ECCENTRICITY = 1e12
#: Bearing stiffnesses, N/m (``inf`` beyond: a rigid support).
MAX_STIFFNESS = 1e15
#: Bearing damping, N s/m.
MAX_DAMPING = 1e12
#: Spin speeds, rad/s (the analyses' and the report options').
MAX_SPEED = 1e7
#: Allowable stresses, Pa.
STRESS_RANGE = (1e3, 1e15)

# Legal, but almost certainly a unit slip (mm for m, g/cm^3 for kg/m^3): warned about.

#: Whole shafts longer than this, m.
PLAUSIBLE_LENGTH = 100.0
#: Segment diameters larger than this, m.
PLAUSIBLE_DIAMETER = 10.0
#: Rotors (shaft and disks) heavier than this, kg.
PLAUSIBLE_MASS = 1e6


def as_number(name: str, value: object, *, unit: str = "") -> float:
    """``value`` as a float (an int or float, not a bool, not NaN), else the error of the
    field ``name`` (in ``unit``, if given)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(name, f"must be a number{_in(unit)}", value=value)
    try:
        number = float(value)
    except OverflowError:  # an integer beyond any float
        raise field_error(name, f"too large to be a number{_in(unit)}", value=value) from None
    if math.isnan(number):
        raise field_error(name, f"must be a number{_in(unit)}, not NaN", value=value)
    return number


def _in(unit: str) -> str:
    return f" (in {unit})" if unit else ""


def bounded(
    name: str,
    value: object,
    unit: str,
    low: float,
    high: float,
    *,
    allow_inf: bool = False,
) -> float:
    """``value`` as a float in ``[low, high]`` (or ``inf`` if ``allow_inf``), else an error.

    The error names the field, the value and the range: ``k = -1.0: must lie in
    [0, 1e+15] (in N/m) or be inf (rigid)``.
    """
    number = as_number(name, value, unit=unit)
    if allow_inf and number == math.inf:
        return number
    if not low <= number <= high:
        rigid = " or be inf (rigid)" if allow_inf else ""
        raise field_error(name, f"must lie in [{low:g}, {high:g}]{_in(unit)}{rigid}", value=value)
    return number


def finite(name: str, value: object, unit: str) -> float:
    """``value`` as a finite float (in ``unit``), else the error of the field ``name``."""
    number = as_number(name, value, unit=unit)
    if not math.isfinite(number):
        raise field_error(name, f"must be finite{_in(unit)}", value=value)
    return number
