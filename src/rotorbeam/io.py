"""Model files: TOML in SI units, read into a :class:`~rotorbeam.model.Rotor`.

The schema (a contract: extend it, don't change it)::

    [model]                       # optional
    name = "..."                  # optional
    beam = "timoshenko"           # "timoshenko" | "rayleigh" | "euler-bernoulli"
    shaft_gyroscopic = true       # the paper's "GM of shaft" switch

    [materials.steel]             # any number of named materials
    E = 210e9                     # Pa; give exactly two of E, G (Pa), nu
    nu = 0.3
    rho = 7900                    # kg/m^3

    [[segments]]                  # left to right, uniform each
    length = 0.1                  # m
    diameter = 0.02               # m
    inner_diameter = 0.0          # optional, m
    material = "steel"
    shear_coefficient = 0.75      # optional; default: Cowper's formula

    [[disks]]                     # rigid disks, any number
    x = 0.1                       # m, anywhere on the shaft
    mass = 4.91                   # kg
    Jd = 0.0124                   # kg m^2
    Jp = 0.0248                   # kg m^2
    eccentricity = 1e-6           # optional, m
    phase = 0.785398              # optional, rad

    [[bearings]]                  # isotropic supports, any number
    x = 0.0                       # m
    k = 1e8                       # N/m (inf: rigid)
    c = 2000                      # optional, N s/m

    [analysis]                    # optional: what the report analyses
    speed_range = [0.0, 4000.0]   # rad/s
    speed_points = 2000
    modes = 4
    operating_range = [300.0, 350.0]  # rad/s
    allowable_stress = 410e6      # Pa

Every error names the field the way the file does (``segments[3].diameter``),
the value and what is allowed. Tables and array items are numbered from 1, as a person
counts them: ``segments[1]`` is the first ``[[segments]]`` table.
"""

from __future__ import annotations

import codecs
import json
import math
import re
import tomllib
import warnings
from pathlib import Path
from typing import Any

from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error, field_path
from rotorbeam.model import Analysis, Bearing, Disk, Material, Rotor, Segment, implausible

__all__ = ["load_model", "parse_model", "dump_model"]

_TOP = {"model", "materials", "segments", "disks", "bearings", "analysis"}
_MODEL = {"name", "beam", "shaft_gyroscopic"}
_MATERIAL = {"E", "G", "nu", "rho"}
_SEGMENT_REQUIRED = {"length", "diameter", "material"}
_SEGMENT = _SEGMENT_REQUIRED | {"inner_diameter", "shear_coefficient"}
_DISK_REQUIRED = {"x", "mass", "Jd", "Jp"}
_DISK = _DISK_REQUIRED | {"eccentricity", "phase"}
_BEARING_REQUIRED = {"x", "k"}
_BEARING = _BEARING_REQUIRED | {"c"}
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]{1,60}")
_ANALYSIS = {"speed_range", "speed_points", "modes", "operating_range", "allowable_stress"}


def load_model(path: str | Path) -> Rotor:
    """Read a model file.

    Parameters
    ----------
    path : str or Path
        A TOML model file in SI units (schema in this module's docstring).

    Returns
    -------
    Rotor

    Raises
    ------
    RotorbeamError
        If the file cannot be read, is not valid TOML, or breaks a rule of the schema.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise RotorbeamError(f"{path}: cannot read the model file ({error.strerror})") from None
    return parse_model(_parse_toml(_decode(raw, path), path))


def _decode(raw: bytes, path: Path) -> str:
    """The text of a model file: UTF-8, with or without a byte-order mark."""
    start = len(codecs.BOM_UTF8) if raw.startswith(codecs.BOM_UTF8) else 0
    try:
        return raw[start:].decode("utf-8")
    except UnicodeDecodeError as error:
        raise RotorbeamError(
            f"{path}: not UTF-8 text at byte {start + error.start} "
            f"({raw[start + error.start : start + error.end]!r}); save the model file as UTF-8"
        ) from None


def _parse_toml(text: str, path: Path) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise RotorbeamError(f"{path}: not valid TOML: {error}") from None
    except RecursionError:
        raise RotorbeamError(f"{path}: arrays or inline tables nested too deeply") from None
    except ValueError as error:  # an integer beyond Python's limit of digits
        raise RotorbeamError(f"{path}: not a usable TOML file: {error}") from None


def _table(data: Any, path: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise field_error(path, "must be a table", value=data)
    return data


def _key(key: str) -> str:
    """A key as a path shows it: bare if TOML allows it bare, else quoted (one line)."""
    return key if _BARE_KEY.fullmatch(key) else json.dumps(key)


def _check_keys(table: dict[str, Any], path: str, allowed: set[str], required: set[str]) -> None:
    prefix = f"{path}." if path else ""
    for key in table:
        if key not in allowed:
            raise field_error(
                f"{prefix}{_key(key)}", f"unknown key; allowed here: {', '.join(sorted(allowed))}"
            )
    for key in sorted(required):
        if key not in table:
            raise field_error(f"{prefix}{key}", "missing; this key is required")


def _array_of_tables(data: dict[str, Any], name: str) -> list[dict[str, Any]]:
    items = data.get(name, [])
    if not isinstance(items, list):
        raise field_error(name, f"must be an array of tables ([[{name}]])", value=items)
    for number, item in enumerate(items, start=1):
        _table(item, f"{name}[{number}]")
    return items


def parse_model(data: dict[str, Any]) -> Rotor:
    """Build a :class:`Rotor` from the parsed contents of a model file.

    Parameters
    ----------
    data : dict
        The TOML document as a dictionary (see :func:`load_model`).

    Returns
    -------
    Rotor

    Warns
    -----
    RotorbeamWarning
        For a legal value that is almost certainly a unit slip
        (:func:`rotorbeam.model.implausible`).
    """
    data = _table(data, "model file")
    _check_keys(data, "", _TOP, {"materials", "segments"})

    model = _table(data.get("model", {}), "model")
    _check_keys(model, "model", _MODEL, set())
    name = model.get("name", "")
    if not isinstance(name, str):
        raise field_error("model.name", "must be a string", value=name)

    materials_table = _table(data["materials"], "materials")
    if not materials_table:
        raise field_error("materials", "define at least one material")
    materials: dict[str, Material] = {}
    for key, entry in materials_table.items():
        path = f"materials.{_key(key)}"
        entry = _table(entry, path)
        _check_keys(entry, path, _MATERIAL, {"rho"})
        with field_path(path):
            materials[key] = Material.from_constants(
                name=key, **{k: v for k, v in entry.items() if k in _MATERIAL}
            )

    segments = []
    for number, entry in enumerate(_array_of_tables(data, "segments"), start=1):
        path = f"segments[{number}]"
        _check_keys(entry, path, _SEGMENT, _SEGMENT_REQUIRED)
        material = entry["material"]
        if not isinstance(material, str) or material not in materials:
            defined = ", ".join(repr(m) for m in materials)
            raise field_error(
                f"{path}.material", f"unknown material; defined: {defined}", value=material
            )
        with field_path(path):
            segments.append(
                Segment(
                    length=entry["length"],
                    diameter=entry["diameter"],
                    material=materials[material],
                    inner_diameter=entry.get("inner_diameter", 0.0),
                    shear_coefficient=entry.get("shear_coefficient"),
                )
            )
    if not segments:
        raise field_error("segments", "the shaft needs at least one [[segments]] table")

    disks = []
    for number, entry in enumerate(_array_of_tables(data, "disks"), start=1):
        path = f"disks[{number}]"
        _check_keys(entry, path, _DISK, _DISK_REQUIRED)
        with field_path(path):
            disks.append(Disk(**entry))

    bearings = []
    for number, entry in enumerate(_array_of_tables(data, "bearings"), start=1):
        path = f"bearings[{number}]"
        _check_keys(entry, path, _BEARING, _BEARING_REQUIRED)
        with field_path(path):
            bearings.append(Bearing(**entry))

    analysis_table = _table(data.get("analysis", {}), "analysis")
    _check_keys(analysis_table, "analysis", _ANALYSIS, set())
    with field_path("analysis"):
        analysis = Analysis(**analysis_table)

    options: dict[str, Any] = {}
    if "beam" in model:
        options["beam"] = model["beam"]
    if "shaft_gyroscopic" in model:
        options["shaft_gyroscopic"] = model["shaft_gyroscopic"]
    try:
        rotor = Rotor(
            segments=segments,
            disks=disks,
            bearings=bearings,
            name=name,
            analysis=analysis,
            **options,
        )
    except RotorbeamError as error:
        # beam and shaft_gyroscopic live in [model]; the other rules (positions,
        # supports) already name their own tables.
        if error.path in ("beam", "shaft_gyroscopic"):
            raise error.with_prefix("model") from None
        raise
    for note in implausible(rotor):
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return rotor


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, tuple | list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} to TOML")


def dump_model(rotor: Rotor) -> str:
    """Write ``rotor`` as a model file (TOML text) that :func:`load_model` reads back."""
    lines = ["[model]"]
    if rotor.name:
        lines.append(f"name = {_toml_value(rotor.name)}")
    lines.append(f"beam = {_toml_value(rotor.beam)}")
    lines.append(f"shaft_gyroscopic = {_toml_value(rotor.shaft_gyroscopic)}")
    names: dict[Material, str] = {}
    for segment in rotor.segments:
        material = segment.material
        if material not in names:
            base = material.name or "material"
            label = base if base not in names.values() else f"{base}_{len(names)}"
            names[material] = label
            lines += [
                "",
                f"[materials.{label}]",
                f"E = {material.E!r}",
                f"G = {material.G!r}",
                f"rho = {material.rho!r}",
            ]
    for segment in rotor.segments:
        lines += [
            "",
            "[[segments]]",
            f"length = {segment.length!r}",
            f"diameter = {segment.diameter!r}",
            f"inner_diameter = {segment.inner_diameter!r}",
            f"material = {_toml_value(names[segment.material])}",
        ]
        if segment.shear_coefficient is not None:
            lines.append(f"shear_coefficient = {segment.shear_coefficient!r}")
    for disk in rotor.disks:
        lines += ["", "[[disks]]"]
        for key in ("x", "mass", "Jd", "Jp", "eccentricity", "phase"):
            lines.append(f"{key} = {_toml_value(getattr(disk, key))}")
    for bearing in rotor.bearings:
        lines += ["", "[[bearings]]"]
        for key in ("x", "k", "c"):
            lines.append(f"{key} = {_toml_value(getattr(bearing, key))}")
    analysis = rotor.analysis
    defaults = Analysis()
    extra = [
        f"{key} = {_toml_value(getattr(analysis, key))}"
        for key in ("speed_range", "speed_points", "modes", "operating_range", "allowable_stress")
        if getattr(analysis, key) is not None and getattr(analysis, key) != getattr(defaults, key)
    ]
    if extra:
        lines += ["", "[analysis]"] + extra
    return "\n".join(lines) + "\n"
