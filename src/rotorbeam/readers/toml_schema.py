"""The tables of a TOML model file: the keys each allows, and the checks of a table.

The schema is written out in :mod:`rotorbeam.io`; the readers of its sections
(:mod:`rotorbeam.readers.toml_model`, :mod:`~rotorbeam.readers.toml_disks`,
:mod:`~rotorbeam.readers.toml_bearings`) check each table here before building its
values, so an unknown or missing key is named the way the file writes it.
"""

from __future__ import annotations

from typing import Any

from rotorbeam.bearing import COEFFICIENT_KEYS, TORSIONAL_AXIAL_KEYS
from rotorbeam.errors import field_error
from rotorbeam.errors import toml_key as _key
from rotorbeam.frf_requests import FRF_KEYS as FRF_FIELDS

__all__ = [
    "TOP_KEYS",
    "FORCE_KEYS",
    "FRF_KEYS",
    "MODEL_KEYS",
    "MATERIAL_KEYS",
    "SEGMENT_REQUIRED",
    "SEGMENT_KEYS",
    "LAYER_REQUIRED",
    "LAYER_KEYS",
    "DISK_INERTIA",
    "DISK_GEOMETRY",
    "DISK_UNBALANCE",
    "DISK_KEYS",
    "BEARING_REQUIRED",
    "BEARING_COEFFICIENTS",
    "BEARING_TORSIONAL_AXIAL",
    "BEARING_KEYS",
    "ANALYSIS_KEYS",
    "table",
    "check_keys",
    "array_of_tables",
]

TOP_KEYS = {"model", "materials", "segments", "disks", "bearings", "analysis", "machine"}
TOP_KEYS |= {"forces", "frf"}  # harmonic forces (rotorbeam.forces), the report's FRFs
FORCE_KEYS = {"x", "amplitude", "direction", "phase", "harmonic", "frequency", "name"}
FRF_KEYS = set(FRF_FIELDS)
MODEL_KEYS = {"name", "beam", "shaft_gyroscopic"}
MATERIAL_KEYS = {"E", "G", "nu", "rho"}
SEGMENT_REQUIRED = {"length", "diameter", "material"}
SEGMENT_KEYS = SEGMENT_REQUIRED | {"inner_diameter", "shear_coefficient", "layers"}
LAYER_REQUIRED = {"diameter", "material"}
LAYER_KEYS = LAYER_REQUIRED | {"inner_diameter", "mass_only", "shear_coefficient"}
#: A disk: its position, then mass and inertias or the geometry (module disks), then
#: at most one unbalance form and its phase.
DISK_INERTIA = {"mass", "Jd", "Jp"}
DISK_GEOMETRY = {"outer_diameter", "inner_diameter", "width", "material", "rho"}
DISK_UNBALANCE = {"eccentricity", "unbalance", "grade"}
DISK_KEYS = {"x", "phase", "grade_speed"} | DISK_INERTIA | DISK_GEOMETRY | DISK_UNBALANCE
BEARING_REQUIRED = {"x"}
#: The keys that give a bearing's coefficients; ``table`` excludes the others.
BEARING_COEFFICIENTS = {"k", "c", "table", *COEFFICIENT_KEYS}
#: A support's torsional (kt, ct) and axial (kx, cx) terms, read by rotorbeam.torsion only.
BEARING_TORSIONAL_AXIAL = {key for key, *_ in TORSIONAL_AXIAL_KEYS}
BEARING_KEYS = BEARING_REQUIRED | BEARING_COEFFICIENTS | {"speeds", "allow_negative", "name"}
BEARING_KEYS |= BEARING_TORSIONAL_AXIAL
BEARING_KEYS |= {"offset"}  # alignment, m (rotorbeam.analysis.static_line)
BEARING_KEYS |= {"pedestal", "amb", "foundation", "whirl_table"}  # their own modules
ANALYSIS_KEYS = {"speed_range", "speed_points", "modes", "operating_range", "allowable_stress"}
ANALYSIS_KEYS |= {"units"}  # output units for people (rotorbeam.display)


def table(data: Any, path: str) -> dict[str, Any]:
    """``data`` if it is a table (a dict), else the error of the field ``path``."""
    if not isinstance(data, dict):
        raise field_error(path, "must be a table", value=data)
    return data


def check_keys(table: dict[str, Any], path: str, allowed: set[str], required: set[str]) -> None:
    """Refuse a key of ``table`` (at ``path``) not in ``allowed``, or a missing ``required`` one."""
    prefix = f"{path}." if path else ""
    for key in table:
        if key not in allowed:
            raise field_error(
                f"{prefix}{_key(key)}", f"unknown key; allowed here: {', '.join(sorted(allowed))}"
            )
    for key in sorted(required):
        if key not in table:
            raise field_error(f"{prefix}{key}", "missing; this key is required")


def array_of_tables(data: dict[str, Any], name: str) -> list[dict[str, Any]]:
    """The array of tables ``[[name]]`` of ``data`` (empty if absent), each checked a table."""
    items = data.get(name, [])
    if not isinstance(items, list):
        raise field_error(name, f"must be an array of tables ([[{name}]])", value=items)
    for number, item in enumerate(items, start=1):
        table(item, f"{name}[{number}]")
    return items
