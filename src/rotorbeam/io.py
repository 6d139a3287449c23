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

    [[bearings]]                  # or 2x2 matrices (a missing entry is 0)
    x = 1.0                       # m
    name = "NDE journal"          # optional label
    kyy = 2e8                     # N/m: kyy, kyz, kzy, kzz
    kyz = 5e7
    kzy = -5e7
    kzz = 3e8
    cyy = 2e4                     # N s/m: cyy, cyz, czy, czz
    czz = 3e4
    myy = 1.5                     # kg, added mass: myy, myz, mzy, mzz
    allow_negative = false        # optional: accept negative direct coefficients

    [[bearings]]                  # speed-dependent: one value per speed
    x = 1.0
    speeds = [300.0, 600.0, 900.0]    # rad/s, strictly increasing, >= 2
    kyy = [1.0e8, 1.2e8, 1.3e8]       # a single number is constant over the table
    kzz = [1.5e8, 1.6e8, 1.7e8]
    cyy = 2e4

    [[bearings]]                  # or the table from a CSV file (module bearing_table)
    x = 1.0
    table = "journal.csv"         # relative to the model file's folder

A bearing needs ``x`` and coefficients: ``k``/``c``, matrix entries or a ``table``
(one of these forms only). Between the speeds of a table the coefficients are
interpolated by PCHIP; outside they are held at the end rows, with a warning.

    [analysis]                    # optional: what the report analyses
    speed_range = [0.0, 4000.0]   # rad/s
    speed_points = 2000
    modes = 4
    operating_range = [300.0, 350.0]  # rad/s
    allowable_stress = 410e6      # Pa

    [machine]                     # optional: the API 684 / 617 checks (module machine)
    min_speed = 942.5             # rad/s, minimum operating speed (required)
    mcs = 1204.3                  # rad/s, maximum continuous speed (required)
    trip = 1264.5                 # rad/s, trip speed
    kind = "centrifugal"          # "centrifugal" | "axial" | "turbine" | "pump"
    probes = [0.2, 1.9]           # m, vibration probe positions
    journal_loads = [1200.0, 1300.0]  # N, one per bearing (default: from the weight)

    [[machine.clearances]]        # close clearances, any number
    x = 0.8                       # m
    diametral = 4e-4              # m, minimum diametral clearance
    name = "impeller 3 eye seal"  # optional label

    [[machine.stages]]            # stages for the Level I q_A, any number
    x = 0.8                       # m
    power = 1.2e6                 # W, rated power of the stage
    diameter = 0.38               # m, impeller diameter D_c
    height = 0.012                # m, smallest flow-path height H_c
    density_ratio = 1.3           # discharge over suction gas density (>= 1)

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

from rotorbeam.bearing_table import BearingTable, read_bearing_table
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error, field_path
from rotorbeam.machine import machine_from_table, machine_table
from rotorbeam.model import (
    COEFFICIENT_KEYS,
    Analysis,
    Bearing,
    Disk,
    Material,
    Rotor,
    Segment,
    implausible,
)

__all__ = ["load_model", "parse_model", "dump_model"]

_TOP = {"model", "materials", "segments", "disks", "bearings", "analysis", "machine"}
_MODEL = {"name", "beam", "shaft_gyroscopic"}
_MATERIAL = {"E", "G", "nu", "rho"}
_SEGMENT_REQUIRED = {"length", "diameter", "material"}
_SEGMENT = _SEGMENT_REQUIRED | {"inner_diameter", "shear_coefficient"}
_DISK_REQUIRED = {"x", "mass", "Jd", "Jp"}
_DISK = _DISK_REQUIRED | {"eccentricity", "phase"}
_BEARING_REQUIRED = {"x"}
#: The keys that give a bearing's coefficients; ``table`` excludes the others.
_BEARING_COEFFICIENTS = {"k", "c", "table", *COEFFICIENT_KEYS}
_BEARING = _BEARING_REQUIRED | _BEARING_COEFFICIENTS | {"speeds", "allow_negative", "name"}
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
    return parse_model(_parse_toml(_decode(raw, path), path), base=path.parent)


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


def parse_model(data: dict[str, Any], *, base: str | Path | None = None) -> Rotor:
    """Build a :class:`Rotor` from the parsed contents of a model file.

    Parameters
    ----------
    data : dict
        The TOML document as a dictionary (see :func:`load_model`); it is not modified.
    base : str or Path or None
        The folder that relative bearing ``table`` files are read from (the model
        file's folder in :func:`load_model`); ``None`` is the current directory.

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

    bearings = [
        _bearing(entry, f"bearings[{number}]", base)
        for number, entry in enumerate(_array_of_tables(data, "bearings"), start=1)
    ]

    analysis_table = _table(data.get("analysis", {}), "analysis")
    _check_keys(analysis_table, "analysis", _ANALYSIS, set())
    with field_path("analysis"):
        analysis = Analysis(**analysis_table)

    machine = machine_from_table(data["machine"]) if "machine" in data else None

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
            machine=machine,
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


def _bearing(entry: dict[str, Any], path: str, base: str | Path | None) -> Bearing:
    """One ``[[bearings]]`` table: ``k``/``c``, matrix entries, or a CSV ``table``."""
    _check_keys(entry, path, _BEARING, _BEARING_REQUIRED)
    if not _BEARING_COEFFICIENTS & entry.keys():
        raise field_error(
            path,
            "a bearing needs coefficients: k (and c), matrix entries (kyy, kyz, kzy, kzz, "
            'cyy, ..., mzz) or table = "file.csv"',
        )
    if "table" in entry:
        return _table_bearing(entry, path, base)
    with field_path(path):
        return Bearing(**entry)


def _table_bearing(entry: dict[str, Any], path: str, base: str | Path | None) -> Bearing:
    """A bearing whose coefficients come from a CSV file (:mod:`rotorbeam.bearing_table`)."""
    name = entry["table"]
    clash = [key for key in entry if key in (_BEARING_COEFFICIENTS | {"speeds"}) - {"table"}]
    if clash:
        raise field_error(
            f"{path}.table",
            f"cannot be combined with {', '.join(clash)}: give the coefficients either in "
            "the CSV table or in the model file",
            value=name,
        )
    if not isinstance(name, str) or not name.strip():
        raise field_error(
            f"{path}.table",
            "must be the name of a CSV file, relative to the model file's folder",
            value=name,
        )
    file = Path(name) if base is None else Path(base) / name
    try:
        table = read_bearing_table(file)
    except RotorbeamError as error:
        raise field_error(f"{path}.table", str(error), value=name) from None
    options = {key: value for key, value in entry.items() if key != "table"}
    try:
        return Bearing(speeds=table.speeds, **table.columns, **options)
    except RotorbeamError as error:
        raise _cell_error(error, table, f"{path}.table", name) from None


def _cell_error(error: RotorbeamError, table: BearingTable, path: str, name: str) -> RotorbeamError:
    """Point an error about one table entry (``kyy[3]``) at its line and column."""
    match = re.fullmatch(r"(\w+)\[(\d+)\]", error.path or "")
    if match is None or match.group(1) not in table.columns:
        return error.with_prefix(path.removesuffix(".table"))
    key, row = match.group(1), int(match.group(2)) - 1
    return field_error(
        path,
        f"{table.where(key, row)}: {error.allowed} (the value is {error.value!r} in SI)",
        value=name,
    )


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


def _bearing_lines(bearing: Bearing) -> list[str]:
    """The keys of one ``[[bearings]]`` table: matrix entries only where given and non-zero.

    A list (a table entry, from the model file or a CSV table) is always written, so
    the bearing reads back equal; a CSV table is written inline with its ``speeds``.
    """
    values: dict[str, Any] = {"x": bearing.x}
    if bearing.name:
        values["name"] = bearing.name
    if bearing.k is not None:
        values |= {"k": bearing.k, "c": bearing.c}
    else:
        if bearing.speeds is not None:
            values["speeds"] = bearing.speeds
        for key in COEFFICIENT_KEYS:
            value = getattr(bearing, key)
            if isinstance(value, tuple) or value != 0.0:
                values[key] = value
        if len(values) == 1 + bool(bearing.name):
            values["kyy"] = 0.0  # a support with no coefficients at all
    if bearing.allow_negative:
        values["allow_negative"] = True
    return [f"{key} = {_toml_value(value)}" for key, value in values.items()]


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
        lines += ["", "[[bearings]]"] + _bearing_lines(bearing)
    analysis = rotor.analysis
    defaults = Analysis()
    extra = [
        f"{key} = {_toml_value(getattr(analysis, key))}"
        for key in ("speed_range", "speed_points", "modes", "operating_range", "allowable_stress")
        if getattr(analysis, key) is not None and getattr(analysis, key) != getattr(defaults, key)
    ]
    if extra:
        lines += ["", "[analysis]"] + extra
    if rotor.machine is not None:
        lines += _machine_lines(machine_table(rotor.machine))
    return "\n".join(lines) + "\n"


def _machine_lines(table: dict[str, Any]) -> list[str]:
    """The ``[machine]`` table and its arrays of tables, as TOML lines."""
    lines = ["", "[machine]"]
    arrays = {k: v for k, v in table.items() if k in ("clearances", "stages")}
    lines += [f"{k} = {_toml_value(v)}" for k, v in table.items() if k not in arrays]
    for name, entries in arrays.items():
        for entry in entries:
            lines += ["", f"[[machine.{name}]]"]
            lines += [f"{k} = {_toml_value(v)}" for k, v in entry.items()]
    return lines
