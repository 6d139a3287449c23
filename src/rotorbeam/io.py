"""Model files: TOML, read into a :class:`~rotorbeam.model.Rotor` in SI units.

A bare number is SI, as below; any number may instead be a string with its unit
(``length = "120 mm"``, ``speeds = ["3000 rpm", "100 Hz"]``, ``kyy = "1.2e5 lbf/in"``),
converted to SI on load by :mod:`rotorbeam.units`, whose table ``FIELDS`` gives each
field's dimension. The schema (a contract: extend it, don't change it)::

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
    layers = [                    # optional: concentric layers moving with it, e.g. a
      { diameter = 0.03, inner_diameter = 0.02, material = "lead", mass_only = true },
    ]                             # sleeve (mass_only: no stiffness; shear_coefficient too)

    [[disks]]                     # rigid disks, any number
    x = 0.1                       # m, anywhere on the shaft
    mass = 4.91                   # kg
    Jd = 0.0124                   # kg m^2
    Jp = 0.0248                   # kg m^2
    eccentricity = 1e-6           # optional, m
    phase = 0.785398              # optional, rad

    [[disks]]                     # or from its geometry (module disks): a hollow cylinder
    x = 0.6
    outer_diameter = 0.2          # m
    inner_diameter = 0.04         # optional, m; default: the shaft's diameter at x
    width = 0.02                  # m
    material = "steel"            # a name from [materials], or rho = 7850 (kg/m^3)
    unbalance = 5e-6              # kg m ("5 g mm"), instead of eccentricity; or
    # grade = "G2.5"              # ISO 21940-11 balance grade, with
    # grade_speed = 314.16        # its speed, rad/s ("3000 rpm"): e = G / grade_speed

    [[bearings]]                  # isotropic supports, any number
    x = 0.0                       # m
    k = 1e8                       # N/m (inf: rigid)
    c = 2000                      # optional, N s/m

    [[bearings]]                  # or 2x2 matrices (both direct entries of each family)
    x = 1.0                       # m
    name = "NDE journal"          # optional label
    kyy = 2e8                     # N/m: kyy, kyz, kzy, kzz
    kyz = 5e7
    kzy = -5e7
    kzz = 3e8
    cyy = 2e4                     # N s/m: cyy, cyz, czy, czz
    czz = 3e4
    myy = 1.5                     # kg, added mass: myy, myz, mzy, mzz
    mzz = 1.5
    allow_negative = false        # optional: accept negative direct coefficients

    [[bearings]]                  # speed-dependent: one value per speed
    x = 1.0
    speeds = [300.0, 600.0, 900.0]    # rad/s, strictly increasing, >= 2
    kyy = [1.0e8, 1.2e8, 1.3e8]       # a single number is constant over the table
    kzz = [1.5e8, 1.6e8, 1.7e8]
    cyy = 2e4
    czz = 2e4

    [[bearings]]                  # torsional / axial supports (module torsion), optional
    x = 0.0                       # on any bearing, or alone
    kt = 1e6                      # N m/rad to ground (inf: clamped); ct: N m s/rad
    kx = 1e8                      # N/m, thrust bearing (inf: fixed); cx: N s/m

    [[bearings]]                  # or the table from a CSV file (module bearing_table)
    x = 1.0
    table = "journal.csv"         # relative to the model file's folder

A disk has ``x`` and either ``mass, Jd, Jp`` or ``outer_diameter, width`` and one of
``material``, ``rho`` (``inner_diameter`` optional; at a step of the shaft it is
required), and at most one of ``eccentricity``, ``unbalance`` and ``grade`` (which
needs ``grade_speed``); the loader turns each form into the disk's mass, ``Jd``, ``Jp``
and eccentricity (:func:`read_model` keeps what it derived).

A bearing needs ``x`` and coefficients: ``k``/``c``, matrix entries or a ``table``
(one of these forms only). Incomplete data is refused, never read as zero: ``c``
without ``k`` (``k = 0`` for a damper only); matrix entries or CSV columns without both
direct entries of their family (``kyy``, ``kzz`` always; ``cyy``, ``czz`` with any
damping; ``myy``, ``mzz`` with any added mass). A missing cross-coupled entry is 0.
Between the speeds of a table the coefficients are
interpolated by PCHIP; outside they are held at the end rows, with a warning.

    [analysis]                    # optional: what the report analyses
    speed_range = [0.0, 4000.0]   # rad/s
    speed_points = 2000
    modes = 4
    operating_range = [300.0, 350.0]  # rad/s
    allowable_stress = 410e6      # Pa
    units = "rpm,um,pk-pk"        # tables for people: see rotorbeam.display

    [machine]                     # optional: the API 684 / 617 checks (module machine)
    min_speed = 942.5             # rad/s, minimum operating speed (required)
    mcs = 1204.3                  # rad/s, maximum continuous speed (required)
    trip = 1264.5                 # rad/s, trip speed
    kind = "centrifugal-compressor"  # | "axial-compressor" | "turbine" | "pump" | "other"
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

from rotorbeam.amb import AMB_KEYS
from rotorbeam.bearing_table import DIRECT_COLUMNS, BearingTable, read_bearing_table
from rotorbeam.disks import (
    grade_eccentricity,
    hollow_cylinder,
    parse_grade,
    unbalance_eccentricity,
)
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error, field_path
from rotorbeam.errors import toml_key as _key
from rotorbeam.forces import Force
from rotorbeam.foundation import RECEPTANCE_KEYS
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.machine import machine_from_table, machine_table
from rotorbeam.model import (
    COEFFICIENT_KEYS,
    POSITION_TOLERANCE,
    TORSIONAL_AXIAL_KEYS,
    Bearing,
    Disk,
    Layer,
    Material,
    Rotor,
    Segment,
    implausible,
)
from rotorbeam.model_file import Derived, ModelFile
from rotorbeam.pedestal import PEDESTAL_KEYS
from rotorbeam.report_options import ReportOptions
from rotorbeam.units import to_si
from rotorbeam.whirl_table import WHIRL_TABLE_KEYS

__all__ = [
    "load_model",
    "parse_model",
    "parse_model_file",
    "dump_model",
    "read_model",
    "ModelFile",
    "Derived",
]

_TOP = {"model", "materials", "segments", "disks", "bearings", "analysis", "machine"}
_TOP |= {"forces", "frf"}  # harmonic forces (rotorbeam.forces), the report's FRFs
_FORCE = {"x", "amplitude", "direction", "phase", "harmonic", "frequency", "name"}
_FRF = {"input", "outputs", "speed", "input_direction", "input_kind", "output_kind"}
_FRF |= {"frequencies", "frequency_range", "frequency_points", "quantity", "name"}
_MODEL = {"name", "beam", "shaft_gyroscopic"}
_MATERIAL = {"E", "G", "nu", "rho"}
_SEGMENT_REQUIRED = {"length", "diameter", "material"}
_SEGMENT = _SEGMENT_REQUIRED | {"inner_diameter", "shear_coefficient", "layers"}
_LAYER_REQUIRED = {"diameter", "material"}
_LAYER = _LAYER_REQUIRED | {"inner_diameter", "mass_only", "shear_coefficient"}
#: A disk: its position, then mass and inertias or the geometry (module disks), then
#: at most one unbalance form and its phase.
_DISK_INERTIA = {"mass", "Jd", "Jp"}
_DISK_GEOMETRY = {"outer_diameter", "inner_diameter", "width", "material", "rho"}
_DISK_UNBALANCE = {"eccentricity", "unbalance", "grade"}
_DISK = {"x", "phase", "grade_speed"} | _DISK_INERTIA | _DISK_GEOMETRY | _DISK_UNBALANCE
_BEARING_REQUIRED = {"x"}
#: The keys that give a bearing's coefficients; ``table`` excludes the others.
_BEARING_COEFFICIENTS = {"k", "c", "table", *COEFFICIENT_KEYS}
#: A support's torsional (kt, ct) and axial (kx, cx) terms, read by rotorbeam.torsion only.
_BEARING_TORSIONAL_AXIAL = {key for key, *_ in TORSIONAL_AXIAL_KEYS}
_BEARING = _BEARING_REQUIRED | _BEARING_COEFFICIENTS | {"speeds", "allow_negative", "name"}
_BEARING |= _BEARING_TORSIONAL_AXIAL
_BEARING |= {"offset"}  # alignment, m (rotorbeam.analysis.static_line)
_BEARING |= {"pedestal", "amb", "foundation", "whirl_table"}  # their own modules
_ANALYSIS = {"speed_range", "speed_points", "modes", "operating_range", "allowable_stress"}
_ANALYSIS |= {"units"}  # output units for people (rotorbeam.display)


def load_model(path: str | Path) -> Rotor:
    """Read a model file.

    Parameters
    ----------
    path : str or Path
        A TOML model file (schema in this module's docstring): bare numbers in SI units,
        or strings with their units (:mod:`rotorbeam.units`).

    Returns
    -------
    Rotor

    Raises
    ------
    RotorbeamError
        If the file cannot be read, is not valid TOML, or breaks a rule of the schema.
    """
    return read_model(path).rotor


def read_model(path: str | Path) -> ModelFile:
    """Read a model file: the rotor, the report's options, how its numbers were written.

    Parameters
    ----------
    path : str or Path
        A TOML model file (see :func:`load_model`).

    Returns
    -------
    ModelFile
        The rotor, the report options (``[analysis]``, ``[[frf]]``), the fields
        written with units and the disk values derived.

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
    return _parse(_parse_toml(_decode(raw, path), path), base=path.parent)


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
    return _parse(data, base=base).rotor


def parse_model_file(data: dict[str, Any], *, base: str | Path | None = None) -> ModelFile:
    """:func:`parse_model`, with the report's options and how the numbers were written.

    Returns
    -------
    ModelFile
        As :func:`read_model` returns it.
    """
    return _parse(data, base=base)


#: One step of a field path: a key (bare or quoted) or a 1-based index.
_PATH_STEP = re.compile(r'\.?(?:"((?:[^"\\]|\\.)*)"|([^.\[\]"]+))|\[(\d+)\]')


def _written_value(document: Any, path: str) -> Any:
    """The value at field ``path`` (``segments[7].length``) of the document as written,
    or ``_MISSING``."""
    value = document
    position = 0
    while position < len(path):
        step = _PATH_STEP.match(path, position)
        if step is None:
            return _MISSING
        position = step.end()
        quoted, bare, index = step.groups()
        if index is not None:
            if not isinstance(value, list) or not 1 <= int(index) <= len(value):
                return _MISSING
            value = value[int(index) - 1]
        else:
            key = json.loads(f'"{quoted}"') if quoted is not None else bare
            if not isinstance(value, dict) or key not in value:
                return _MISSING
            value = value[key]
    return value


_MISSING = object()


def _as_written(error: RotorbeamError, document: dict[str, Any]) -> RotorbeamError:
    """The error with the value as the user wrote it (``'-50 mm'``, not ``-0.05``)."""
    if error.path is None or error.allowed is None:
        return error
    written = _written_value(document, error.path)
    if written is _MISSING or not _has_text(written) or written == error.value:
        return error
    return field_error(error.path, error.allowed, value=written)


def _has_text(value: Any) -> bool:
    """Whether a value holds a string (a number written with its unit)."""
    if isinstance(value, list):
        return any(_has_text(v) for v in value)
    return isinstance(value, str)


def _parse(data: dict[str, Any], *, base: str | Path | None) -> ModelFile:
    """:func:`parse_model`, keeping what was written with units and what was derived.

    An error about a field written with a unit shows the value as written."""
    data = _table(data, "model file")
    try:
        return _parse_si(data, base=base)
    except RotorbeamError as error:
        raise _as_written(error, data) from None


def _parse_si(data: dict[str, Any], *, base: str | Path | None) -> ModelFile:
    data, written = to_si(data)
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
        material = _material(entry["material"], f"{path}.material", materials)
        layers = _layers(entry.get("layers", []), f"{path}.layers", materials)
        with field_path(path):
            segments.append(
                Segment(
                    length=entry["length"],
                    diameter=entry["diameter"],
                    material=material,
                    inner_diameter=entry.get("inner_diameter", 0.0),
                    shear_coefficient=entry.get("shear_coefficient"),
                    layers=layers,
                )
            )
    if not segments:
        raise field_error("segments", "the shaft needs at least one [[segments]] table")

    disks = []
    derived: list[Derived] = []
    for number, entry in enumerate(_array_of_tables(data, "disks"), start=1):
        disk, notes = _disk(entry, f"disks[{number}]", segments, materials)
        disks.append(disk)
        derived += notes

    bearings = [
        _bearing(entry, f"bearings[{number}]", base)
        for number, entry in enumerate(_array_of_tables(data, "bearings"), start=1)
    ]

    forces = []
    for number, entry in enumerate(_array_of_tables(data, "forces"), start=1):
        _check_keys(entry, f"forces[{number}]", _FORCE, {"x", "amplitude"})
        with field_path(f"forces[{number}]"):
            forces.append(Force(**entry))

    requests = []
    for number, entry in enumerate(_array_of_tables(data, "frf"), start=1):
        _check_keys(entry, f"frf[{number}]", _FRF, {"input", "outputs"})
        with field_path(f"frf[{number}]"):
            requests.append(FrfRequest(**entry))

    analysis_table = _table(data.get("analysis", {}), "analysis")
    _check_keys(analysis_table, "analysis", _ANALYSIS, set())
    with field_path("analysis"):
        options = ReportOptions(**analysis_table, frf=tuple(requests))

    machine = machine_from_table(data["machine"]) if "machine" in data else None

    theory: dict[str, Any] = {}
    if "beam" in model:
        theory["beam"] = model["beam"]
    if "shaft_gyroscopic" in model:
        theory["shaft_gyroscopic"] = model["shaft_gyroscopic"]
    try:
        rotor = Rotor(
            segments=segments,
            disks=disks,
            bearings=bearings,
            name=name,
            machine=machine,
            forces=forces,
            **theory,
        )
    except RotorbeamError as error:
        # beam and shaft_gyroscopic live in [model]; the other rules (positions,
        # supports) already name their own tables.
        if error.path in ("beam", "shaft_gyroscopic"):
            raise error.with_prefix("model") from None
        raise
    for note in implausible(rotor):
        warnings.warn(note, RotorbeamWarning, stacklevel=3)
    return ModelFile(rotor=rotor, options=options, written=written, derived=tuple(derived))


def _material(name: object, path: str, materials: dict[str, Material]) -> Material:
    if not isinstance(name, str) or name not in materials:
        defined = ", ".join(repr(m) for m in materials)
        raise field_error(path, f"unknown material; defined: {defined}", value=name)
    return materials[name]


def _layers(items: object, path: str, materials: dict[str, Material]) -> tuple[Layer, ...]:
    """A segment's ``layers``: an array of inline tables (:class:`~rotorbeam.model.Layer`)."""
    if not isinstance(items, list):
        raise field_error(path, "must be an array of tables ({ diameter, material, ... })")
    layers = []
    for number, item in enumerate(items, start=1):
        where = f"{path}[{number}]"
        item = _table(item, where)
        _check_keys(item, where, _LAYER, _LAYER_REQUIRED)
        material = _material(item["material"], f"{where}.material", materials)
        with field_path(where):
            layers.append(Layer(**(item | {"material": material})))
    return tuple(layers)


def _disk(
    entry: dict[str, Any],
    path: str,
    segments: list[Segment],
    materials: dict[str, Material],
) -> tuple[Disk, list[Derived]]:
    """One ``[[disks]]`` table: mass and inertias or a geometry; at most one unbalance."""
    _check_keys(entry, path, _DISK, {"x"})
    inertia = sorted(_DISK_INERTIA & entry.keys())
    geometry = sorted(_DISK_GEOMETRY & entry.keys())
    if inertia and geometry:
        raise field_error(
            path,
            f"give either mass, Jd, Jp or the geometry outer_diameter, width, material "
            f"(or rho), not both (got {', '.join(inertia + geometry)})",
        )
    values = {key: entry[key] for key in ("x", "phase") if key in entry}
    derived: list[Derived] = []
    if geometry:
        with field_path(path):
            values |= _disk_geometry(entry, path, segments, materials, derived)
    elif not inertia:
        raise field_error(
            path,
            "a disk needs mass, Jd and Jp, or its geometry: outer_diameter, width and "
            "material (or rho), inner_diameter optional",
        )
    else:
        _check_keys(entry, path, _DISK, {"x"} | _DISK_INERTIA)
        values |= {key: entry[key] for key in _DISK_INERTIA}
    with field_path(path):
        values |= _disk_unbalance(entry, path, values["mass"], derived)
        return Disk(**values), derived


def _disk_geometry(
    entry: dict[str, Any],
    path: str,
    segments: list[Segment],
    materials: dict[str, Material],
    derived: list[Derived],
) -> dict[str, Any]:
    """Mass, Jd, Jp of a disk given as a hollow cylinder (module disks)."""
    missing = [key for key in ("outer_diameter", "width") if key not in entry]
    if "material" not in entry and "rho" not in entry:
        missing.append("material (or rho)")
    if missing:
        also = f" (and {', '.join(missing[1:])})" if len(missing) > 1 else ""
        raise field_error(
            missing[0].split()[0],
            f"missing{also}; a disk from its geometry needs outer_diameter, width and material "
            "(a name from [materials]) or rho (kg/m^3); inner_diameter is optional (default: "
            "the shaft's diameter at x)",
        )
    if "material" in entry and "rho" in entry:
        raise field_error("rho", "give material or rho, not both", value=entry["rho"])
    if "material" in entry:
        name = entry["material"]
        if not isinstance(name, str) or name not in materials:
            defined = ", ".join(repr(m) for m in materials)
            raise field_error("material", f"unknown material; defined: {defined}", value=name)
        rho, density = materials[name].rho, f"material {name} (rho = {materials[name].rho:g} "
        density += "kg/m^3)"
    else:
        rho = entry["rho"]
        density = f"rho = {rho!r} kg/m^3"
    if "inner_diameter" in entry:
        inner, bore = entry["inner_diameter"], f"Di = {entry['inner_diameter']!r} m"
    else:
        inner = _shaft_diameter(segments, entry["x"])
        bore = f"Di = {inner:g} m (the shaft's diameter at x)"
    disk = hollow_cylinder(
        outer_diameter=entry["outer_diameter"], inner_diameter=inner, width=entry["width"], rho=rho
    )
    source = (
        f"hollow cylinder Do = {entry['outer_diameter']!r} m, {bore}, "
        f"w = {entry['width']!r} m, {density}"
    )
    formulas = {
        "mass": ("kg", "m = rho pi (Do^2 - Di^2) w / 4"),
        "Jd": ("kg m^2", "Jd = Jp / 2 + m w^2 / 12"),
        "Jp": ("kg m^2", "Jp = m (Do^2 + Di^2) / 8"),
    }
    for key, (unit, formula) in formulas.items():
        value = getattr(disk, key)
        derived.append(Derived(f"{path}.{key}", value, unit, formula, source))
    return {"mass": disk.mass, "Jd": disk.Jd, "Jp": disk.Jp}


def _shaft_diameter(segments: list[Segment], x: object) -> float:
    """The shaft's outer diameter at ``x``, m; an error for ``x`` at a step or off the shaft."""
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        raise field_error("x", "must be a finite number (in m)", value=x)
    ends = [0.0]
    for segment in segments:
        ends.append(ends[-1] + segment.length)
    tolerance = POSITION_TOLERANCE * ends[-1]
    under = [
        s
        for s, a, b in zip(segments, ends, ends[1:], strict=False)
        if a - tolerance <= x <= b + tolerance
    ]
    if not under:
        raise field_error("x", f"is off the shaft, which runs from 0 to {ends[-1]:g} m", value=x)
    diameters = sorted({s.diameter for s in under})
    if len(diameters) > 1:
        raise field_error(
            "inner_diameter",
            f"missing; x = {x!r} m is at a step of the shaft (diameters "
            f"{', '.join(f'{d:g}' for d in diameters)} m): give the disk's bore",
        )
    return diameters[0]


def _disk_unbalance(
    entry: dict[str, Any], path: str, mass: object, derived: list[Derived]
) -> dict[str, Any]:
    """The eccentricity of at most one of ``eccentricity``, ``unbalance`` or ``grade``."""
    forms = [key for key in ("eccentricity", "unbalance", "grade") if key in entry]
    if len(forms) > 1:
        raise field_error(
            forms[1],
            f"give one unbalance form: eccentricity (m), unbalance (kg m, e.g. '12 g mm') or "
            f"grade (e.g. 'G2.5', with grade_speed), not {' and '.join(forms)}",
            value=entry[forms[1]],
        )
    if "grade_speed" in entry and forms != ["grade"]:
        raise field_error(
            "grade_speed",
            "is the speed of a balance grade: give it with grade (e.g. 'G2.5')",
            value=entry["grade_speed"],
        )
    if forms == ["unbalance"]:
        unbalance = entry["unbalance"]
        e = unbalance_eccentricity(unbalance, mass)
        formula, source = "e = U / m", f"unbalance U = {unbalance!r} kg m, mass m = {mass!r} kg"
    elif forms == ["grade"]:
        if "grade_speed" not in entry:
            raise field_error("grade_speed", "missing; a balance grade needs its speed (rad/s)")
        grade = parse_grade(entry["grade"])
        e = grade_eccentricity(grade, entry["grade_speed"])
        formula = "e = G / Omega (ISO 21940-11)"
        source = f"grade G{grade:g} (G = {grade:g} mm/s), Omega = {entry['grade_speed']!r} rad/s"
    else:
        return {key: entry[key] for key in forms}
    derived.append(Derived(f"{path}.eccentricity", e, "m", formula, source))
    return {"eccentricity": e}


def _bearing(entry: dict[str, Any], path: str, base: str | Path | None) -> Bearing:
    """One ``[[bearings]]`` table: ``k``/``c``, matrix entries, or a CSV ``table``."""
    _check_keys(entry, path, _BEARING, _BEARING_REQUIRED)
    if (
        not (_BEARING_COEFFICIENTS | _BEARING_TORSIONAL_AXIAL | {"amb", "whirl_table"})
        & entry.keys()
    ):
        raise field_error(
            path,
            "a bearing needs coefficients: k (and c), matrix entries (kyy, kyz, kzy, kzz, "
            'cyy, ..., mzz), table = "file.csv", or torsional kt, ct / axial kx, cx',
        )
    if "table" in entry:
        return _table_bearing(entry, path, base)
    with field_path(path):
        bearing = Bearing(**entry)
    _complete(path, entry)  # after the values' own checks, which name a cell
    return bearing


def _named(path: str, entry: dict[str, Any]) -> str:
    """``bearings[2]`` and its name, if it has one: ``bearings[2] ('NDE journal')``."""
    name = entry.get("name")
    return f"{path} ({name!r})" if isinstance(name, str) and name else path


def _complete(path: str, entry: dict[str, Any]) -> None:
    """Refuse a bearing whose data are incomplete (never read as zero): damping ``c``
    without the stiffness ``k``; matrix entries without both direct entries of their
    family (``kyy`` and ``kzz``, required with any damping or mass entry too; ``cyy``
    and ``czz`` with any damping entry; ``myy`` and ``mzz`` with any mass entry). What
    is written as 0 is 0; a missing cross-coupled entry is 0."""
    where = _named(path, entry)
    if "c" in entry and "k" not in entry:
        raise field_error(
            f"{path}.k",
            f"missing: {where} gives the damping c but no stiffness k; write k (k = 0 for "
            "a damper only): a forgotten line is not read as zero",
        )
    given = [key for key in COEFFICIENT_KEYS if key in entry]
    if not given:
        return
    missing = []
    for family, direct in DIRECT_COLUMNS.items():
        if family == "k" or any(key.startswith(family) for key in given):
            missing += [key for key in direct if key not in entry]
    if missing:
        raise field_error(
            f"{path}.{missing[0]}",
            f"missing: {where} gives {', '.join(given)} but not {', '.join(missing)}; write "
            "every direct coefficient of what the bearing has (0 where it is zero): a "
            "missing one is not read as zero",
        )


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
        bearing = Bearing(speeds=table.speeds, **table.columns, **options)
    except RotorbeamError as error:
        raise _cell_error(error, table, f"{path}.table", name) from None
    missing = table.missing()
    if missing:
        present = ", ".join(table.columns)
        raise field_error(
            f"{path}.table",
            f"{table.path}: {_named(path, entry)}'s table has no {' and no '.join(missing)} "
            f"column (it has {present}); add the column ({missing[0]} [unit], a column of 0 "
            "where it is zero): a missing column is not read as zero",
            value=name,
        )
    return bearing


def _cell_error(error: RotorbeamError, table: BearingTable, path: str, name: str) -> RotorbeamError:
    """Point an error about one table entry (``kyy[3]``) at its line and column."""
    match = re.fullmatch(r"(\w+)\[(\d+)\]", error.path or "")
    if match is None or match.group(1) not in table.columns:
        return error.with_prefix(path.removesuffix(".table"))
    key, row = match.group(1), int(match.group(2)) - 1
    texts = table.texts.get(key)
    shown = f"written {texts[row]!r}" if texts else "as written"
    return field_error(
        path,
        f"{table.where(key, row)}: {error.allowed} (the value is {shown}, {error.value!r} in SI)",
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


def _nonzero(value: object) -> bool:
    return isinstance(value, tuple) or value != 0.0


def _bearing_lines(bearing: Bearing) -> list[str]:
    """The keys of one ``[[bearings]]`` table: matrix entries where given and non-zero,
    and the direct entries of each family the bearing has (``kyy``, ``kzz`` always).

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
        given = {key for key in COEFFICIENT_KEYS if _nonzero(getattr(bearing, key))}
        # The direct entries of each family it has are written, 0 too (a model file
        # refuses a missing one): kyy and kzz always.
        for family, direct in DIRECT_COLUMNS.items():
            if family == "k" or any(key.startswith(family) for key in given):
                given |= set(direct)
        for key in COEFFICIENT_KEYS:
            if key in given:
                values[key] = getattr(bearing, key)
    if bearing.allow_negative:
        values["allow_negative"] = True
    for key, *_ in TORSIONAL_AXIAL_KEYS:
        if getattr(bearing, key) != 0.0:
            values[key] = getattr(bearing, key)
    if bearing.offset != (0.0, 0.0):
        values["offset"] = list(bearing.offset)
    if bearing.amb is not None or bearing.whirl_table is not None:
        coefficients = {"k", "c", "speeds", *COEFFICIENT_KEYS}
        values = {key: value for key, value in values.items() if key not in coefficients}
    lines = [f"{key} = {_toml_value(value)}" for key, value in values.items()]
    if bearing.amb is not None:
        inline = ", ".join(f"{key} = {_toml_value(getattr(bearing.amb, key))}" for key in AMB_KEYS)
        lines.append(f"amb = {{ {inline} }}")
    if bearing.whirl_table is not None:
        table = bearing.whirl_table
        entries = {"frequencies": table.frequencies}
        if table.speeds is not None:
            entries["speeds"] = table.speeds
        for key in WHIRL_TABLE_KEYS:
            rows = getattr(table, key)
            entries[key] = list(rows[0]) if table.speeds is None else [list(r) for r in rows]
        inline = ", ".join(f"{key} = {_toml_value(value)}" for key, value in entries.items())
        lines.append(f"whirl_table = {{ {inline} }}")
    if bearing.foundation is not None:
        found = bearing.foundation
        entries = {"frequencies": found.frequencies} | {
            key: [[v.real, v.imag] for v in getattr(found, key)] for key in RECEPTANCE_KEYS
        }
        inline = ", ".join(f"{key} = {_toml_value(value)}" for key, value in entries.items())
        lines.append(f"foundation = {{ {inline} }}")
    if bearing.pedestal is not None:
        entries = {"mass": bearing.pedestal.mass} | {
            key: getattr(bearing.pedestal, key) for key in PEDESTAL_KEYS
        }
        inline = ", ".join(f"{key} = {_toml_value(value)}" for key, value in entries.items())
        lines.append(f"pedestal = {{ {inline} }}")
    return lines


def dump_model(model: Rotor | ModelFile, options: ReportOptions | None = None) -> str:
    """Write a model file (TOML text) that :func:`read_model` reads back.

    Parameters
    ----------
    model : Rotor or ModelFile
        The rotor, or a model file's rotor and options.
    options : ReportOptions, optional
        The ``[analysis]`` table and ``[[frf]]`` entries to write (those that differ
        from the defaults); by default a ModelFile's, else none.
    """
    if isinstance(model, ModelFile):
        rotor = model.rotor
        analysis = model.options if options is None else options
    else:
        rotor = model
        analysis = ReportOptions() if options is None else options
    lines = ["[model]"]
    if rotor.name:
        lines.append(f"name = {_toml_value(rotor.name)}")
    lines.append(f"beam = {_toml_value(rotor.beam)}")
    lines.append(f"shaft_gyroscopic = {_toml_value(rotor.shaft_gyroscopic)}")
    names: dict[Material, str] = {}
    used = [m for s in rotor.segments for m in (s.material, *(a.material for a in s.layers))]
    for material in used:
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
        if segment.layers:
            lines.append("layers = [")
            for layer in segment.layers:
                keys = [
                    f"diameter = {layer.diameter!r}",
                    f"inner_diameter = {layer.inner_diameter!r}",
                    f"material = {_toml_value(names[layer.material])}",
                ]
                if layer.mass_only:
                    keys.append("mass_only = true")
                if layer.shear_coefficient is not None:
                    keys.append(f"shear_coefficient = {layer.shear_coefficient!r}")
                lines.append(f"  {{ {', '.join(keys)} }},")
            lines.append("]")
    for disk in rotor.disks:
        lines += ["", "[[disks]]"]
        for key in ("x", "mass", "Jd", "Jp", "eccentricity", "phase"):
            lines.append(f"{key} = {_toml_value(getattr(disk, key))}")
    for bearing in rotor.bearings:
        lines += ["", "[[bearings]]"] + _bearing_lines(bearing)
    for force in rotor.forces:
        lines += ["", "[[forces]]"]
        for key in ("x", "amplitude", "direction", "phase", "harmonic", "frequency", "name"):
            if getattr(force, key) not in (None, ""):
                lines.append(f"{key} = {_toml_value(getattr(force, key))}")
    defaults = ReportOptions()
    extra = [
        f"{key} = {_toml_value(getattr(analysis, key))}"
        for key in ("speed_range", "speed_points", "modes", "operating_range", "allowable_stress")
        if getattr(analysis, key) is not None and getattr(analysis, key) != getattr(defaults, key)
    ]
    if analysis.units != defaults.units:
        extra.append(f"units = {_toml_value(analysis.units.spec)}")
    if extra:
        lines += ["", "[analysis]"] + extra
    for request in analysis.frf:
        lines += ["", "[[frf]]"]
        for key in sorted(_FRF):
            value = getattr(request, key)
            if value is not None and value != "":
                lines.append(f"{key} = {_toml_value(value)}")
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
