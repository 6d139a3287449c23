"""Numbers with units in model files, converted to SI on load.

Any number of a model file may be written as a string with its unit::

    length = "120 mm"
    speed_range = ["0 rpm", "12000 rpm"]
    kyy = "1.2e5 lbf/in"
    phase = "90 deg"

A bare number stays what it always was, SI (m, kg, rad, rad/s, N/m, ...), so every file
written without units reads unchanged. :data:`FIELDS` is the one table of which
dimension each field has; :func:`to_si` applies it to a parsed model file and
:mod:`rotorbeam.io` calls that first. Units are read by pint (the library ROSS users
know), with exact fractions, so ``"100 mm"`` is exactly the double ``0.1`` and a file
rewritten in engineering units gives the same rotor bit for bit. Speeds are angular:
``rpm`` is ``2 pi / 60 rad/s`` and ``Hz`` is ``2 pi rad/s`` (a cycle per second);
``mil`` is a thousandth of an inch.

A unit of the wrong dimension, an unknown unit or a string that is not a number with a
unit is an error naming the field (``segments[3].length``), what was written and the
dimension expected.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from rotorbeam.bearing import COEFFICIENT_KEYS, DAMPING_KEYS, MASS_KEYS, STIFFNESS_KEYS
from rotorbeam.errors import RotorbeamError, field_error, toml_key

__all__ = ["Kind", "Written", "FIELDS", "KINDS", "convert", "si_factor", "to_si"]


@dataclass(frozen=True)
class Kind:
    """A physical dimension a model-file field has.

    Attributes
    ----------
    name : str
        As messages say it: ``"length"``.
    si : str
        The SI unit a bare number is in, as people write it: ``"N s/m"``.
    example : str
        A value with a unit, for messages: ``"120 mm"``.
    dimension : tuple of (str, int)
        Exponents of pint's base dimensions, given as a dict or pairs and kept as sorted
        pairs (a value, hashable): ``(("[mass]", 1), ("[time]", -2))``.
    """

    name: str
    si: str
    example: str
    dimension: tuple[tuple[str, int], ...] | dict[str, int]

    def __post_init__(self) -> None:
        object.__setattr__(self, "dimension", tuple(sorted(dict(self.dimension).items())))


LENGTH = Kind("length", "m", "120 mm", {"[length]": 1})
MASS = Kind("mass", "kg", "4.9 kg", {"[mass]": 1})
INERTIA = Kind("moment of inertia", "kg m^2", "12400 kg mm^2", {"[mass]": 1, "[length]": 2})
ANGLE = Kind("angle", "rad", "90 deg", ())
SPEED = Kind("speed", "rad/s", "12000 rpm", {"[time]": -1})
STIFFNESS = Kind("stiffness", "N/m", "1.2e5 lbf/in", {"[mass]": 1, "[time]": -2})
DAMPING = Kind("damping", "N s/m", "500 lbf s/in", {"[mass]": 1, "[time]": -1})
PRESSURE = Kind("modulus or stress", "Pa", "210 GPa", {"[mass]": 1, "[length]": -1, "[time]": -2})
DENSITY = Kind("density", "kg/m^3", "7850 kg/m^3", {"[mass]": 1, "[length]": -3})
POWER = Kind("power", "W", "2.5 MW", {"[mass]": 1, "[length]": 2, "[time]": -3})
TORQUE_STIFFNESS = Kind(
    "torsional stiffness", "N m/rad", "5e5 N m/rad", {"[mass]": 1, "[length]": 2, "[time]": -2}
)
TORQUE_DAMPING = Kind(
    "torsional damping", "N m s/rad", "20 N m s/rad", {"[mass]": 1, "[length]": 2, "[time]": -1}
)
UNBALANCE = Kind("unbalance (mass times radius)", "kg m", "12 g mm", {"[mass]": 1, "[length]": 1})
FORCE = Kind("force", "N", "120 N", {"[mass]": 1, "[length]": 1, "[time]": -2})

#: Every kind, for naming the dimension of a unit given where another was expected.
KINDS = (
    LENGTH,
    MASS,
    INERTIA,
    ANGLE,
    SPEED,
    STIFFNESS,
    DAMPING,
    PRESSURE,
    DENSITY,
    POWER,
    UNBALANCE,
    TORQUE_STIFFNESS,
    TORQUE_DAMPING,
    FORCE,
)

#: The dimension of every field that may carry a unit, by table of the model file. A
#: list value (``speeds``, a coefficient of a speed table, ``speed_range``) has it in
#: each entry.
FIELDS: dict[str, dict[str, Kind]] = {
    "materials": {"E": PRESSURE, "G": PRESSURE, "rho": DENSITY},
    "segments": {"length": LENGTH, "diameter": LENGTH, "inner_diameter": LENGTH},
    "disks": {
        "x": LENGTH,
        "mass": MASS,
        "Jd": INERTIA,
        "Jp": INERTIA,
        "outer_diameter": LENGTH,
        "inner_diameter": LENGTH,
        "width": LENGTH,
        "rho": DENSITY,
        "eccentricity": LENGTH,
        "unbalance": UNBALANCE,
        "grade_speed": SPEED,
        "phase": ANGLE,
    },
    "bearings": {
        "x": LENGTH,
        "k": STIFFNESS,
        "c": DAMPING,
        "speeds": SPEED,
        "offset": LENGTH,
        **dict.fromkeys(STIFFNESS_KEYS, STIFFNESS),
        **dict.fromkeys(DAMPING_KEYS, DAMPING),
        **dict.fromkeys(MASS_KEYS, MASS),
        "kt": TORQUE_STIFFNESS,
        "ct": TORQUE_DAMPING,
        "kx": STIFFNESS,
        "cx": DAMPING,
    },
    "forces": {"x": LENGTH, "amplitude": FORCE, "phase": ANGLE, "frequency": SPEED},
    "frf": {
        "input": LENGTH,
        "outputs": LENGTH,
        "speed": SPEED,
        "frequencies": SPEED,
        "frequency_range": SPEED,
    },
    # A bearing's pedestal table (rotorbeam.pedestal), bearings[i].pedestal.
    "bearings.pedestal": {
        "mass": MASS,
        **dict.fromkeys(("kyy", "kyz", "kzy", "kzz"), STIFFNESS),
        **dict.fromkeys(("cyy", "cyz", "czy", "czz"), DAMPING),
    },
    # A bearing's whirl table (rotorbeam.whirl_table), bearings[i].whirl_table; its
    # entries may be lists of lists (one a speed).
    "bearings.whirl_table": {
        "frequencies": SPEED,
        "speeds": SPEED,
        **dict.fromkeys(STIFFNESS_KEYS, STIFFNESS),
        **dict.fromkeys(DAMPING_KEYS, DAMPING),
        **dict.fromkeys(MASS_KEYS, MASS),
    },
    # A foundation's receptance table (rotorbeam.foundation): its frequencies.
    "bearings.foundation": {"frequencies": SPEED},
    "analysis": {"speed_range": SPEED, "operating_range": SPEED, "allowable_stress": PRESSURE},
    # API 684 / 617 data (rotorbeam.api684.machine_from_table), with its arrays
    # of tables machine.stages and machine.clearances.
    "machine": {"min_speed": SPEED, "mcs": SPEED, "trip": SPEED, "probes": LENGTH},
    "machine.stages": {"x": LENGTH, "power": POWER, "diameter": LENGTH, "height": LENGTH},
    "machine.clearances": {"x": LENGTH, "diametral": LENGTH},
}
assert set(COEFFICIENT_KEYS) <= FIELDS["bearings"].keys()

#: A number (a decimal literal, exponent of at most 3 digits) and what follows it.
_QUANTITY = re.compile(
    r"\s*(?P<number>[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d{1,3})?)\s*(?P<unit>.*?)\s*"
)
#: A unit: names joined by spaces, ``*``, ``·`` or ``/``, each with a one-digit power.
_NAME = r"[A-Za-zµμΩ°]+(?:(?:\^|\*\*)-?\d)?"
_UNIT = re.compile(rf"{_NAME}(?:(?:\s*[*/·]\s*|\s+){_NAME})*")
#: Longer unit strings are refused before pint sees them (``"lbf s/in"`` has 8 characters).
_LONGEST_UNIT = 60


@dataclass(frozen=True)
class Written:
    """A field written with its unit, and what it became.

    Attributes
    ----------
    path : str
        The field, numbered from 1: ``segments[3].length``, ``bearings[1].speeds[2]``.
    text : str
        As written: ``"120 mm"``.
    value : float
        In SI.
    unit : str
        The SI unit of ``value``: ``"m"``.
    """

    path: str
    text: str
    value: float
    unit: str


def _power(value: object) -> int:
    """A dimension's exponent from pint (a Fraction, an int or a float) as an int."""
    if isinstance(value, bool) or not isinstance(value, int | float | Fraction):
        raise TypeError(f"a dimension's exponent is a rational number, got {value!r}")
    return int(value)


def _wrong(path: str, text: str, kind: Kind, what: str) -> RotorbeamError:
    return field_error(
        path,
        f"{what}; give {_a(kind.name)} with its unit, e.g. '{kind.example}', or a bare "
        f"number in {kind.si}",
        value=text,
    )


def _a(name: str) -> str:
    """``name`` with its indefinite article."""
    return f"{'an' if name[0] in 'aeiou' else 'a'} {name}"


def _dimension_name(dimension: tuple[tuple[str, int], ...]) -> str:
    """What a unit measures: a kind's name, else its base dimensions."""
    for kind in KINDS:
        if kind.dimension == dimension:
            return _a(kind.name)
    if not dimension:
        return "dimensionless"
    up = [f"{d}^{p}" if p != 1 else d for d, p in dimension if p > 0]
    down = [f"{d}^{-p}" if p != -1 else d for d, p in dimension if p < 0]
    text = " ".join(up) or "1"
    return f"{text} / {' '.join(down)}" if down else text


def si_factor(unit: str, kind: Kind, *, path: str, text: str | None = None) -> Fraction:
    """The exact factor from ``unit`` to the SI unit of ``kind``.

    Parameters
    ----------
    unit : str
        A unit as written, e.g. ``"lbf s/in"``.
    kind : Kind
        The dimension expected.
    path : str
        The field, for the error.
    text : str or None
        The whole value as written, for the error (default: ``unit``).

    Returns
    -------
    Fraction
        SI value per one ``unit`` (exact for decimal and inch-pound units; through
        pint's 50-digit pi for angles and rpm).

    Raises
    ------
    RotorbeamError
        Naming the field, the unit and the dimension expected, if the unit is unknown
        or of another dimension.
    """
    from rotorbeam._registry import UREG  # pint costs ~1 s: only when a unit is written

    shown = unit if text is None else text
    if len(unit) > _LONGEST_UNIT or not _UNIT.fullmatch(unit):
        short = unit if len(unit) <= _LONGEST_UNIT else unit[: _LONGEST_UNIT - 3] + "..."
        raise _wrong(path, shown, kind, f"{short!r} is not a unit")
    # "Ns/m" (the CSV tables take it) is not N s/m to pint: say how to write it.
    hint = " (write N s with a space, or N*s)" if re.search(r"(?<![A-Za-z])Ns", unit) else ""
    try:
        units = UREG.parse_units(unit.replace("·", "*").replace("^", "**"))
        quantity = UREG.Quantity(Fraction(1), units)
        dimension = tuple(sorted((d, _power(p)) for d, p in quantity.dimensionality.items()))
    except Exception:  # pint's parser raises several types; each means "not a unit"
        raise _wrong(path, shown, kind, f"unknown unit {unit!r}{hint}") from None
    if dimension != kind.dimension:
        raise field_error(
            path,
            f"the unit {unit!r} is {_dimension_name(dimension)}, but {_a(kind.name)} is "
            f"expected (in {kind.si}, e.g. '{kind.example}'){hint}",
            value=shown,
        )
    si = UREG.parse_units(kind.si.replace(" ", "*").replace("^", "**"))
    return Fraction(quantity.to(si).magnitude)


def convert(value: Any, kind: Kind, path: str, written: list[Written]) -> Any:
    """``value`` in SI if it is a string with a unit; anything else unchanged.

    A list is converted entry by entry (paths ``speeds[1]``, ``speeds[2]``, ...). Each
    conversion is appended to ``written``. Values that are neither strings nor lists
    are left for the model's own checks (numbers, and the errors for wrong types).
    """
    if isinstance(value, list):
        return [
            convert(item, kind, f"{path}[{number}]", written)
            for number, item in enumerate(value, start=1)
        ]
    if not isinstance(value, str):
        return value
    match = _QUANTITY.fullmatch(value)
    if match is None:
        raise _wrong(path, value, kind, "not a number with a unit")
    unit = match.group("unit")
    if not unit:
        raise field_error(
            path,
            f"must be a number (in {kind.si}) or a string with its unit, e.g. '{kind.example}'",
            value=value,
        )
    factor = si_factor(unit, kind, path=path, text=value)
    try:
        si = float(Fraction(match.group("number")) * factor)
    except OverflowError:
        raise field_error(path, f"too large to be a number (in {kind.si})", value=value) from None
    written.append(Written(path=path, text=value, value=si, unit=kind.si))
    return si


def _convert_table(table: Any, fields: dict[str, Kind], path: str, written: list[Written]) -> Any:
    if not isinstance(table, dict):
        return table  # the loader says what is wrong with it
    prefix = f"{path}." if path else ""
    return {
        key: convert(value, fields[key], f"{prefix}{key}", written) if key in fields else value
        for key, value in table.items()
    }


def to_si(document: dict[str, Any]) -> tuple[dict[str, Any], tuple[Written, ...]]:
    """A parsed model file with every number written with a unit converted to SI.

    Parameters
    ----------
    document : dict
        The TOML document as a dictionary; it is not modified.

    Returns
    -------
    document : dict
        A copy with SI floats where strings with units were (the rest shared).
    written : tuple of Written
        Each field that was written with a unit, in the order of the file's tables.

    Raises
    ------
    RotorbeamError
        For a string that is not a number with a unit of the field's dimension.
    """
    written: list[Written] = []
    out = dict(document)
    materials = document.get("materials")
    if isinstance(materials, dict):
        out["materials"] = {
            name: _convert_table(entry, FIELDS["materials"], f"materials.{toml_key(name)}", written)
            for name, entry in materials.items()
        }
    for name in ("segments", "disks", "bearings", "forces", "frf"):
        items = document.get(name)
        if isinstance(items, list):
            out[name] = [
                _convert_table(item, FIELDS[name], f"{name}[{number}]", written)
                for number, item in enumerate(items, start=1)
            ]
    for number, segment in enumerate(out.get("segments", []), start=1):
        layers = segment.get("layers") if isinstance(segment, dict) else None
        if isinstance(layers, list):  # a segment's layers (rotorbeam.model.Layer)
            segment["layers"] = [
                _convert_table(item, FIELDS["segments"], f"segments[{number}].layers[{i}]", written)
                for i, item in enumerate(layers, start=1)
            ]
    for number, item in enumerate(out.get("bearings") or [], start=1):
        for name in ("pedestal", "whirl_table", "foundation"):
            if isinstance(item, dict) and isinstance(item.get(name), dict):
                path = f"bearings[{number}].{name}"
                fields = FIELDS[f"bearings.{name}"]
                item[name] = _convert_table(item[name], fields, path, written)
    if "analysis" in document:
        out["analysis"] = _convert_table(
            document["analysis"], FIELDS["analysis"], "analysis", written
        )
    machine = document.get("machine")
    if isinstance(machine, dict):
        machine = _convert_table(machine, FIELDS["machine"], "machine", written)
        for name in ("stages", "clearances"):
            items = machine.get(name)
            if isinstance(items, list):
                fields = FIELDS[f"machine.{name}"]
                machine[name] = [
                    _convert_table(item, fields, f"machine.{name}[{number}]", written)
                    for number, item in enumerate(items, start=1)
                ]
        out["machine"] = machine
    return out, tuple(written)
