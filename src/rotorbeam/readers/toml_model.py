"""Read a TOML model file into a :class:`~rotorbeam.model_file.ModelFile` (SI units).

The schema, and the rules every error follows, are in :mod:`rotorbeam.io`, which names
these functions. This module reads the file (UTF-8 TOML), converts the units
(:mod:`rotorbeam.units`), reads ``[model]``, ``[materials]``, ``[[segments]]``,
``[[forces]]``, ``[[frf]]``, ``[analysis]`` and ``[machine]`` and builds the rotor;
the disks and the bearings have their own readers (:mod:`rotorbeam.readers.toml_disks`,
:mod:`rotorbeam.readers.toml_bearings`). An error about a field written with a unit
shows the value as written.
"""

from __future__ import annotations

import codecs
import json
import re
import tomllib
import warnings
from pathlib import Path
from typing import Any

from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error, field_path
from rotorbeam.errors import toml_key as _key
from rotorbeam.forces import Force
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.machine import machine_from_table
from rotorbeam.model import Rotor, implausible
from rotorbeam.model_file import Derived, ModelFile
from rotorbeam.readers.toml_bearings import read_bearing
from rotorbeam.readers.toml_disks import read_disk
from rotorbeam.readers.toml_schema import (
    ANALYSIS_KEYS,
    FORCE_KEYS,
    FRF_KEYS,
    LAYER_KEYS,
    LAYER_REQUIRED,
    MATERIAL_KEYS,
    MODEL_KEYS,
    SEGMENT_KEYS,
    SEGMENT_REQUIRED,
    TOP_KEYS,
    array_of_tables,
    check_keys,
    table,
)
from rotorbeam.report_options import ReportOptions
from rotorbeam.shaft import Layer, Material, Segment
from rotorbeam.units import to_si

__all__ = ["load_model", "read_model", "parse_model", "parse_model_file"]


def load_model(path: str | Path) -> Rotor:
    """Read a model file.

    Parameters
    ----------
    path : str or Path
        A TOML model file (schema: :mod:`rotorbeam.io`): bare numbers in SI units,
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
    data = table(data, "model file")
    try:
        return _parse_si(data, base=base)
    except RotorbeamError as error:
        raise _as_written(error, data) from None


def _parse_si(data: dict[str, Any], *, base: str | Path | None) -> ModelFile:
    data, written = to_si(data)
    check_keys(data, "", TOP_KEYS, {"materials", "segments"})

    model = table(data.get("model", {}), "model")
    check_keys(model, "model", MODEL_KEYS, set())
    name = model.get("name", "")
    if not isinstance(name, str):
        raise field_error("model.name", "must be a string", value=name)

    materials_table = table(data["materials"], "materials")
    if not materials_table:
        raise field_error("materials", "define at least one material")
    materials: dict[str, Material] = {}
    for key, entry in materials_table.items():
        path = f"materials.{_key(key)}"
        entry = table(entry, path)
        check_keys(entry, path, MATERIAL_KEYS, {"rho"})
        with field_path(path):
            materials[key] = Material.from_constants(
                name=key, **{k: v for k, v in entry.items() if k in MATERIAL_KEYS}
            )

    segments = []
    for number, entry in enumerate(array_of_tables(data, "segments"), start=1):
        path = f"segments[{number}]"
        check_keys(entry, path, SEGMENT_KEYS, SEGMENT_REQUIRED)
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
    for number, entry in enumerate(array_of_tables(data, "disks"), start=1):
        disk, notes = read_disk(entry, f"disks[{number}]", segments, materials)
        disks.append(disk)
        derived += notes

    bearings = [
        read_bearing(entry, f"bearings[{number}]", base)
        for number, entry in enumerate(array_of_tables(data, "bearings"), start=1)
    ]

    forces = []
    for number, entry in enumerate(array_of_tables(data, "forces"), start=1):
        check_keys(entry, f"forces[{number}]", FORCE_KEYS, {"x", "amplitude"})
        with field_path(f"forces[{number}]"):
            forces.append(Force(**entry))

    requests = []
    for number, entry in enumerate(array_of_tables(data, "frf"), start=1):
        check_keys(entry, f"frf[{number}]", FRF_KEYS, {"input", "outputs"})
        with field_path(f"frf[{number}]"):
            requests.append(FrfRequest(**entry))

    analysis_table = table(data.get("analysis", {}), "analysis")
    check_keys(analysis_table, "analysis", ANALYSIS_KEYS, set())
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
            segments=tuple(segments),
            disks=tuple(disks),
            bearings=tuple(bearings),
            name=name,
            machine=machine,
            forces=tuple(forces),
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
        item = table(item, where)
        check_keys(item, where, LAYER_KEYS, LAYER_REQUIRED)
        material = _material(item["material"], f"{where}.material", materials)
        fields: dict[str, Any] = item | {"material": material}
        with field_path(where):
            layers.append(Layer(**fields))
    return tuple(layers)
