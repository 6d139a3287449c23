"""Bearing coefficient tables in CSV files, read into SI units.

A table is one header row naming the columns with their units, then one row per
spin speed::

    # tilting-pad journal bearing, 3 kN load on pad (a comment line)
    speed [rpm], kyy [N/m], kyz [N/m], kzy [N/m], kzz [N/m], cyy [N s/m], czz [N s/m]
    3000,        4.1e7,     0,         0,         5.2e7,     3.1e4,       3.6e4
    6000,        5.0e7,     0,         0,         6.3e7,     2.4e4,       2.8e4

The ``speed`` column and any of the 12 coefficient columns ``kyy kyz kzy kzz``
(stiffness), ``cyy cyz czy czz`` (damping), ``myy myz mzy mzz`` (added mass) may
appear, in any order. Incomplete data is refused, never read as zero: the direct
stiffness columns ``kyy`` and ``kzz`` are required, and a table with any damping (added
mass) column needs both direct ones, ``cyy`` and ``czz`` (``myy`` and ``mzz``); a column
of zeros written out is zero. A missing cross-coupled column (``kyz``, ...) is 0.
The axes are rotorbeam's: ``y`` horizontal, ``z`` vertical, spin from ``y`` to ``z``;
ROSS's ``kxx, kxy, kyx, kyy`` are ``kyy, kyz, kzy, kzz`` here, and a header in ROSS's
names is refused with that mapping (its ``kyy`` is rotorbeam's ``kzz``).

Units go in ``[...]`` or ``(...)`` and are converted to SI exactly (1 lbf =
4.4482216152605 N, 1 in = 0.0254 m, 1 lb = 0.45359237 kg). The short list
:data:`UNITS` is read without pint (and ``Ns/m``, which pint does not read as N s/m);
any other unit pint knows of the column's dimension (``kN/mm``, ``kN s/mm``,
``klbf/in``, ``g``) is converted by :func:`rotorbeam.units.si_factor`, as in a model
file. Lines starting with ``#`` and blank lines are skipped; spaces around cells are
ignored. Every error names the file, the line, the column and what is allowed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from rotorbeam import units as quantities
from rotorbeam.bearing import COEFFICIENT_KEYS, DAMPING_KEYS, MASS_KEYS, STIFFNESS_KEYS
from rotorbeam.display import RPM
from rotorbeam.errors import RotorbeamError

__all__ = ["BearingTable", "read_bearing_table", "unit_factor", "LBF", "INCH", "POUND"]

#: One pound-force, N (exact by definition).
LBF = 4.4482216152605
#: One inch, m (exact by definition).
INCH = 0.0254
#: One pound (avoirdupois), kg (exact by definition).
POUND = 0.45359237

#: Accepted units of each kind: spelling shown in messages -> factor to SI.
UNITS: dict[str, dict[str, float]] = {
    "speed": {"rad/s": 1.0, "rpm": RPM, "Hz": 2.0 * math.pi},
    "stiffness": {"N/m": 1.0, "N/mm": 1e3, "MN/m": 1e6, "lbf/in": LBF / INCH},
    "damping": {"N s/m": 1.0, "N s/mm": 1e3, "lbf s/in": LBF / INCH},
    "mass": {"kg": 1.0, "lb": POUND},
}
_KIND = {"speed": "speed"} | dict.fromkeys(STIFFNESS_KEYS, "stiffness")
_KIND |= dict.fromkeys(DAMPING_KEYS, "damping") | dict.fromkeys(MASS_KEYS, "mass")
_COLUMNS = ("speed",) + COEFFICIENT_KEYS
#: The dimension of each kind, for units beyond :data:`UNITS` (read by pint).
_KINDS = {
    "speed": quantities.SPEED,
    "stiffness": quantities.STIFFNESS,
    "damping": quantities.DAMPING,
    "mass": quantities.MASS,
}
#: Examples of units read by pint, for messages.
_MORE = {"speed": "rev/min", "stiffness": "kN/mm", "damping": "kN s/mm", "mass": "g"}
#: ROSS's axis names (x horizontal, y vertical) and rotorbeam's (y horizontal, z vertical).
ROSS_AXES = {"xx": "yy", "xy": "yz", "yx": "zy", "yy": "zz"}
#: The direct columns of each family: required (stiffness), or both once one of the
#: family's columns is given (damping, added mass).
DIRECT_COLUMNS = {"k": ("kyy", "kzz"), "c": ("cyy", "czz"), "m": ("myy", "mzz")}
_HEADER_CELL = re.compile(r"^(?P<name>[A-Za-z_]\w*)\s*(?:\[(?P<b>[^\]]*)\]|\((?P<p>[^)]*)\))?$")


def _spelling(unit: str) -> str:
    """A unit with spaces, ``*`` and ``·`` removed: ``N*s/m``, ``N s/m``, ``Ns/m`` agree."""
    return re.sub(r"[\s*·]", "", unit)


def _allowed_units(kind: str) -> str:
    names = list(UNITS[kind])
    if kind == "damping":
        names[0] = "N s/m (also N*s/m, Ns/m)"
    return ", ".join(names)


def unit_factor(kind: str, unit: str) -> float | None:
    """The factor from ``unit`` to SI for a quantity of ``kind`` from the short list
    :data:`UNITS`, or None if it is not on it.

    Parameters
    ----------
    kind : {"speed", "stiffness", "damping", "mass"}
    unit : str
        As written in a header cell, e.g. ``"lbf/in"`` or ``"N*s/m"``.

    Returns
    -------
    float or None
        SI value per unit value (rad/s, N/m, N s/m or kg per one ``unit``).
    """
    wanted = _spelling(unit)
    for name, factor in UNITS[kind].items():
        if _spelling(name) == wanted:
            return factor
    return None


@dataclass(frozen=True)
class BearingTable:
    """A coefficient table read from a CSV file, in SI units.

    Attributes
    ----------
    path : Path
        The file.
    speeds : tuple of float
        Spin speeds, rad/s, strictly increasing, at least two.
    columns : dict of str to tuple of float
        The coefficient columns present in the file (N/m, N s/m, kg), one value per speed.
    headers : dict of str to (int, str)
        Each column's number in the file (1-based) and its header cell.
    lines : tuple of int
        The file's line number (1-based) of each row.
    texts : dict of str to tuple of str
        Each column's cells as written in the file (for messages).
    """

    path: Path
    speeds: tuple[float, ...]
    columns: dict[str, tuple[float, ...]]
    headers: dict[str, tuple[int, str]]
    lines: tuple[int, ...]
    texts: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def missing(self) -> list[str]:
        """The direct columns the table lacks (:data:`DIRECT_COLUMNS`): ``kyy`` and
        ``kzz`` always, ``cyy``/``czz`` and ``myy``/``mzz`` once their family has a
        column."""
        out = []
        for family, direct in DIRECT_COLUMNS.items():
            given = any(key.startswith(family) for key in self.columns)
            if family == "k" or given:
                out += [key for key in direct if key not in self.columns]
        return out

    def where(self, key: str, row: int) -> str:
        """``file, line L, column C (header)`` of a cell; ``row`` counts from 0."""
        number, header = self.headers[key]
        return f"{self.path}, line {self.lines[row]}, column {number} ({header})"


def _content_lines(text: str) -> list[tuple[int, str]]:
    """The lines that are not blank or ``#`` comments, with their 1-based numbers."""
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            out.append((number, stripped))
    return out


def _header(path: Path, number: int, line: str) -> tuple[list[str], list[float], list[str]]:
    """Column keys, SI factors and the header cells of the header row."""
    keys: list[str] = []
    factors: list[float] = []
    cells = [cell.strip() for cell in line.split(",")]
    for column, cell in enumerate(cells, start=1):
        where = f"{path}, line {number}, column {column} ({cell!r})"
        match = _HEADER_CELL.match(cell)
        key = match.group("name").lower() if match else ""
        if key[1:] in ("xx", "xy", "yx") and key[0] in "kcm":
            mapping = ", ".join(f"{key[0]}{a} -> {key[0]}{b}" for a, b in ROSS_AXES.items())
            raise RotorbeamError(
                f"{where}: unknown column; {key} is ROSS's naming (x horizontal, y "
                "vertical). rotorbeam's axes are y horizontal, z vertical, spin from y to z: "
                f"rename the columns {mapping} (ROSS's {key[0]}yy is rotorbeam's {key[0]}zz; a "
                "sign or axis slip flips cross-coupling and a stability verdict)"
            )
        if match is None or key not in _COLUMNS:
            raise RotorbeamError(
                f"{where}: unknown column; allowed: {', '.join(_COLUMNS)}, each with its "
                "unit, e.g. 'speed [rpm]', 'kyy [N/m]'"
            )
        if key in keys:
            raise RotorbeamError(f"{where}: column {key} is given twice; give each column once")
        kind = _KIND[key]
        unit = match.group("b") if match.group("b") is not None else match.group("p")
        if unit is None or not unit.strip():
            raise RotorbeamError(
                f"{where}: missing unit; write it in [...] or (...), e.g. '{key} "
                f"[{next(iter(UNITS[kind]))}]'; allowed for {kind}: {_allowed_units(kind)}"
            )
        factor = unit_factor(kind, unit)
        if factor is None:
            try:
                factor = float(quantities.si_factor(unit.strip(), _KINDS[kind], path=where))
            except RotorbeamError as error:
                reason = (error.allowed or "").split("; give")[0].split(", but")[0]
                raise RotorbeamError(
                    f"{where}: unit {unit.strip()!r} is not accepted for {kind} ({reason}); "
                    f"allowed: any {kind} unit, e.g. {_allowed_units(kind)}, "
                    f"{_MORE[kind]}"
                ) from None
        keys.append(key)
        factors.append(factor)
    if "speed" not in keys:
        raise RotorbeamError(
            f"{path}, line {number}: no speed column; the header needs 'speed [rad/s]' "
            "(or [rpm], [Hz]) and coefficient columns"
        )
    if len(keys) < 2:
        raise RotorbeamError(
            f"{path}, line {number}: no coefficient column; give one or more of "
            f"{', '.join(COEFFICIENT_KEYS)} with units"
        )
    return keys, factors, cells


def _cell(where: str, text: str) -> float:
    if not text:
        raise RotorbeamError(f"{where}: empty cell; give a finite number (0 for none)")
    try:
        value = float(text)
    except ValueError:
        raise RotorbeamError(f"{where}: {text!r} is not a number; give a finite number") from None
    if not math.isfinite(value):
        raise RotorbeamError(f"{where}: {text!r} is not finite; give a finite number")
    return value


def _rows(
    path: Path, body: list[tuple[int, str]], keys: list[str], factors: list[float], cells: list[str]
) -> list[list[float]]:
    rows = []
    for number, line in body:
        texts = [cell.strip() for cell in line.split(",")]
        if len(texts) != len(keys):
            raise RotorbeamError(
                f"{path}, line {number}: has {len(texts)} cells but the header has "
                f"{len(keys)} columns ({', '.join(cells)}); give one value per column"
            )
        rows.append(
            [
                _cell(f"{path}, line {number}, column {c + 1} ({cells[c]})", text) * factors[c]
                for c, text in enumerate(texts)
            ]
        )
    return rows


def _check_speeds(path: Path, body: list[tuple[int, str]], speeds: list[float], where) -> None:
    if len(speeds) < 2:
        raise RotorbeamError(
            f"{path}: has {len(speeds)} data row(s); a coefficient table needs at least 2 "
            "(one per spin speed)"
        )
    for row, speed in enumerate(speeds):
        if speed < 0.0:
            raise RotorbeamError(f"{where(row)}: speed {speed:g} rad/s must be zero or positive")
        if row and not speed > speeds[row - 1]:
            raise RotorbeamError(
                f"{where(row)}: speeds must be strictly increasing ({speed:.6g} rad/s follows "
                f"{speeds[row - 1]:.6g} rad/s on line {body[row - 1][0]})"
            )


def read_bearing_table(path: str | Path) -> BearingTable:
    """Read a bearing coefficient table (module docstring) into SI units.

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    BearingTable
        Speeds in rad/s; stiffness N/m, damping N s/m, added mass kg.

    Raises
    ------
    RotorbeamError
        Naming the file, the line and the column: the file cannot be read; no header;
        an unknown or repeated column; a missing or unknown unit; a cell that is not a
        finite number; a row with the wrong number of cells; fewer than 2 rows; speeds
        negative or not strictly increasing.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as error:
        raise RotorbeamError(f"{path}: cannot read the bearing table ({error.strerror})") from None
    except UnicodeDecodeError:
        raise RotorbeamError(f"{path}: not a UTF-8 text file (a CSV table is expected)") from None
    content = _content_lines(text)
    if not content:
        raise RotorbeamError(
            f"{path}: empty; a bearing table needs a header row such as "
            "'speed [rpm], kyy [N/m], kzz [N/m]' and at least 2 rows"
        )
    (header_line, header), body = content[0], content[1:]
    keys, factors, cells = _header(path, header_line, header)
    rows = _rows(path, body, keys, factors, cells)
    written = [[cell.strip() for cell in line.split(",")] for _, line in body]
    headers = {key: (c + 1, cells[c]) for c, key in enumerate(keys)}
    lines = tuple(number for number, _ in body)
    speed_column = keys.index("speed")
    speeds = [row[speed_column] for row in rows]

    def where(row: int) -> str:
        return f"{path}, line {lines[row]}, column {speed_column + 1} ({cells[speed_column]})"

    _check_speeds(path, body, speeds, where)
    columns = {key: tuple(row[c] for row in rows) for c, key in enumerate(keys) if key != "speed"}
    ordered = {key: columns[key] for key in COEFFICIENT_KEYS if key in columns}
    texts = {key: tuple(row[c] for row in written) for c, key in enumerate(keys)}
    return BearingTable(
        path=path, speeds=tuple(speeds), columns=ordered, headers=headers, lines=lines, texts=texts
    )
