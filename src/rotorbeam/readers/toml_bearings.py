"""The ``[[bearings]]`` tables of a TOML model file (schema: :mod:`rotorbeam.io`).

A bearing's coefficients come from the file (``k``/``c`` or matrix entries, possibly
over a speed table, a magnetic bearing, a whirl table, ...) or from a CSV table
(:mod:`rotorbeam.bearing_table`); incomplete data are refused, never read as zero.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from rotorbeam.bearing import COEFFICIENT_KEYS, Bearing
from rotorbeam.bearing_table import DIRECT_COLUMNS, BearingTable, read_bearing_table
from rotorbeam.errors import RotorbeamError, field_error, field_path
from rotorbeam.readers.toml_schema import (
    BEARING_COEFFICIENTS,
    BEARING_KEYS,
    BEARING_REQUIRED,
    BEARING_TORSIONAL_AXIAL,
    check_keys,
)

__all__ = ["read_bearing"]


def read_bearing(entry: dict[str, Any], path: str, base: str | Path | None) -> Bearing:
    """One ``[[bearings]]`` table: ``k``/``c``, matrix entries, or a CSV ``table``."""
    check_keys(entry, path, BEARING_KEYS, BEARING_REQUIRED)
    if not (BEARING_COEFFICIENTS | BEARING_TORSIONAL_AXIAL | {"amb", "whirl_table"}) & entry.keys():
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
    clash = [key for key in entry if key in (BEARING_COEFFICIENTS | {"speeds"}) - {"table"}]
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
    columns: dict[str, Any] = table.columns
    try:
        bearing = Bearing(speeds=table.speeds, **columns, **options)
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
