"""Write a model file: the TOML text of a rotor and its report options.

:func:`dump_model` writes what :func:`rotorbeam.io.read_model` reads back equal (the
schema is in :mod:`rotorbeam.io`): SI numbers, every material, segment, disk, bearing
(with its pedestal, magnetic bearing, whirl table or foundation inline), force,
``[analysis]`` option that differs from the defaults, ``[[frf]]`` entry and the
``[machine]`` table. (It is not in :mod:`rotorbeam.writers`, whose package imports the
ROSS writer, which imports the ROSS reader, which writes its model file with this.)
"""

from __future__ import annotations

import math
from typing import Any, cast

from rotorbeam.amb import AMB_KEYS
from rotorbeam.bearing import COEFFICIENT_KEYS, TORSIONAL_AXIAL_KEYS, Bearing
from rotorbeam.bearing_table import DIRECT_COLUMNS
from rotorbeam.foundation import RECEPTANCE_KEYS
from rotorbeam.frf_requests import FRF_KEYS
from rotorbeam.machine import machine_table
from rotorbeam.model import Rotor
from rotorbeam.model_file import ModelFile
from rotorbeam.pedestal import PEDESTAL_KEYS
from rotorbeam.report_options import ReportOptions
from rotorbeam.shaft import Material
from rotorbeam.whirl_table import WHIRL_TABLE_KEYS

__all__ = ["dump_model"]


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
        values["offset"] = list(cast(tuple[float, float], bearing.offset))  # a pair once built
    if bearing.amb is not None or bearing.whirl_table is not None:
        coefficients = {"k", "c", "speeds", *COEFFICIENT_KEYS}
        values = {key: value for key, value in values.items() if key not in coefficients}
    lines = [f"{key} = {_toml_value(value)}" for key, value in values.items()]
    if bearing.amb is not None:
        inline = ", ".join(f"{key} = {_toml_value(getattr(bearing.amb, key))}" for key in AMB_KEYS)
        lines.append(f"amb = {{ {inline} }}")
    if bearing.whirl_table is not None:
        table = bearing.whirl_table
        entries: dict[str, Any] = {"frequencies": table.frequencies}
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
        for key in sorted(FRF_KEYS):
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
