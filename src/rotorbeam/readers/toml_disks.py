"""The ``[[disks]]`` tables of a TOML model file (schema: :mod:`rotorbeam.io`).

A disk is given by its mass and inertias or by its geometry (a hollow cylinder,
:mod:`rotorbeam.disks`), with at most one unbalance form (eccentricity, unbalance or a
balance grade); what the reader derives is kept as :class:`~rotorbeam.model_file.Derived`.
"""

from __future__ import annotations

import math
from typing import Any

from rotorbeam.disks import (
    grade_eccentricity,
    hollow_cylinder,
    parse_grade,
    unbalance_eccentricity,
)
from rotorbeam.errors import field_error, field_path
from rotorbeam.limits import POSITION_TOLERANCE
from rotorbeam.model import Disk
from rotorbeam.model_file import Derived
from rotorbeam.readers.toml_schema import DISK_GEOMETRY, DISK_INERTIA, DISK_KEYS, check_keys
from rotorbeam.shaft import Material, Segment

__all__ = ["read_disk"]


def read_disk(
    entry: dict[str, Any],
    path: str,
    segments: list[Segment],
    materials: dict[str, Material],
) -> tuple[Disk, list[Derived]]:
    """One ``[[disks]]`` table: mass and inertias or a geometry; at most one unbalance."""
    check_keys(entry, path, DISK_KEYS, {"x"})
    inertia = sorted(DISK_INERTIA & entry.keys())
    geometry = sorted(DISK_GEOMETRY & entry.keys())
    if inertia and geometry:
        raise field_error(
            path,
            f"give either mass, Jd, Jp or the geometry outer_diameter, width, material "
            f"(or rho), not both (got {', '.join(inertia + geometry)})",
        )
    values: dict[str, Any] = {key: entry[key] for key in ("x", "phase") if key in entry}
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
        check_keys(entry, path, DISK_KEYS, {"x"} | DISK_INERTIA)
        values |= {key: entry[key] for key in DISK_INERTIA}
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
    entry: dict[str, Any], path: str, mass: Any, derived: list[Derived]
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
