"""Trains of shafts: couplings and gear meshes, read from a train file.

A train file ties model files together (paths relative to the train file)::

    [train]
    name = "motor, gearbox and compressor"
    operating_range = ["1480 rpm", "1500 rpm"]   # optional: speeds of shaft 1
    units = "rpm"                                # optional: display units
    [[train.shafts]]
    model = "motor.toml"
    name = "motor"                # optional (default: the model's name)
    [[train.shafts]]
    model = "pinion.toml"
    [[train.couplings]]
    shafts = [1, 2]
    stiffness = "5e5 N m/rad"     # inf: rigid
    damping = 20.0                # optional, N m s/rad
    at = [1.2, 0.0]               # optional: default last station of 1, first of 2
    [[train.gears]]
    shafts = [2, 3]
    at = [0.5, 0.0]               # position of the mesh on each shaft, m
    ratio = 3.0                   # speed of shaft 3 / speed of shaft 2
    teeth = [87, 29]              # optional: teeth of the two wheels (or of the first)
    mesh_stiffness = 1e9          # optional, N m/rad referred to the first shaft

A gear mesh is rigid unless ``mesh_stiffness`` is given; the wheels' inertias are
the disks of the models at the mesh positions; the mesh reverses the sense of
rotation (``u_b = -n u_a``). Shafts are numbered from 1 as written.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.limits import MAX_DAMPING, MAX_STIFFNESS
from rotorbeam.torsion.network import MESH, SPRING, Link
from rotorbeam.torsion.shaft import Shaft, load_shaft, read_toml
from rotorbeam.units import LENGTH, SPEED, TORQUE_DAMPING, TORQUE_STIFFNESS, Written, convert

__all__ = ["Coupling", "Gear", "Train", "load_train", "parse_train"]

_TRAIN = {"name", "shafts", "couplings", "gears", "operating_range", "units"}
_SHAFT = {"model", "name"}
_COUPLING = {"shafts", "stiffness", "damping", "at", "name"}
_GEAR = {"shafts", "at", "ratio", "teeth", "mesh_stiffness", "name"}
#: Gear ratios accepted.
RATIO_RANGE = (1e-3, 1e3)


def _number(path: str, value: object, unit: str, low: float, high: float, rigid: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(path, f"must be a number (in {unit})", value=value)
    number = float(value)
    if rigid and number == math.inf:
        return number
    if not low <= number <= high:
        also = " or be inf (rigid)" if rigid else ""
        raise field_error(path, f"must lie in [{low:g}, {high:g}] (in {unit}){also}", value=value)
    return number


def _pair(path: str, value: object, what: str) -> tuple[Any, Any]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise field_error(path, f"must be two {what}", value=value)
    return value[0], value[1]


@dataclass(frozen=True)
class Coupling:
    """A torsionally flexible coupling between two shafts.

    Parameters
    ----------
    shafts : (int, int)
        The shafts joined, numbered from 1.
    stiffness : float
        N m/rad, > 0; ``inf``: rigid.
    damping : float
        N m s/rad.
    at : (float, float) or None
        Positions on each shaft, m; ``None``: the last station of the first shaft and
        the first station of the second.
    name : str
        Label (default ``couplings[<number>]``).
    """

    shafts: tuple[int, int]
    stiffness: float
    damping: float = 0.0
    at: tuple[float, float] | None = None
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "shafts", _shafts(self.shafts))
        k = _number("stiffness", self.stiffness, "N m/rad", 0.0, MAX_STIFFNESS, True)
        if k == 0.0:
            raise field_error("stiffness", "must be > 0 (in N m/rad) or inf", value=self.stiffness)
        object.__setattr__(self, "stiffness", k)
        c = _number("damping", self.damping, "N m s/rad", 0.0, MAX_DAMPING, False)
        object.__setattr__(self, "damping", c)
        if self.at is not None:
            pair = _pair("at", self.at, "positions in m, one on each shaft")
            at = tuple(
                _number(f"at[{i + 1}]", v, "m", -1e4, 1e4, False) for i, v in enumerate(pair)
            )
            object.__setattr__(self, "at", at)


@dataclass(frozen=True)
class Gear:
    """A gear mesh between two shafts.

    Parameters
    ----------
    shafts : (int, int)
        The shafts, numbered from 1.
    at : (float, float)
        Position of the mesh (the wheels) on each shaft, m.
    ratio : float
        Speed of the second shaft over the speed of the first (> 0; the mesh reverses
        the sense of rotation).
    teeth : (int, int) or None
        Teeth of the wheels on the first and second shafts (mesh frequency = teeth x
        speed); one may be ``None``. If both, ``ratio`` must be their ratio.
    mesh_stiffness : float
        N m/rad referred to the first shaft; ``inf`` (default): rigid.
    name : str
        Label (default ``gears[<number>]``).
    """

    shafts: tuple[int, int]
    at: tuple[float, float]
    ratio: float
    teeth: tuple[int | None, int | None] | None = None
    mesh_stiffness: float = math.inf
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "shafts", _shafts(self.shafts))
        pair = _pair("at", self.at, "positions in m, one on each shaft")
        at = tuple(_number(f"at[{i + 1}]", v, "m", -1e4, 1e4, False) for i, v in enumerate(pair))
        object.__setattr__(self, "at", at)
        ratio = _number("ratio", self.ratio, "1", *RATIO_RANGE, False)
        object.__setattr__(self, "ratio", ratio)
        k = _number("mesh_stiffness", self.mesh_stiffness, "N m/rad", 0.0, MAX_STIFFNESS, True)
        if k == 0.0:
            raise field_error("mesh_stiffness", "must be > 0 (N m/rad) or inf", value=k)
        object.__setattr__(self, "mesh_stiffness", k)
        if self.teeth is not None:
            teeth = self.teeth
            if isinstance(teeth, int) and not isinstance(teeth, bool):
                teeth = (teeth, None)
            first, second = _pair("teeth", teeth, "numbers of teeth (or one)")
            for i, z in enumerate((first, second)):
                if z is not None and (isinstance(z, bool) or not isinstance(z, int) or z < 1):
                    raise field_error(f"teeth[{i + 1}]", "must be a whole number >= 1", value=z)
            if first is None and second is None:
                raise field_error(
                    "teeth", "must give the teeth of one wheel at least", value=self.teeth
                )
            if first is not None and second is not None:
                if abs(first / second - ratio) > 1e-9 * ratio:
                    raise field_error(
                        "ratio",
                        f"must be teeth[1] / teeth[2] = {first}/{second} = "
                        f"{first / second:.10g} when both teeth are given",
                        value=self.ratio,
                    )
            object.__setattr__(self, "teeth", (first, second))

    @property
    def mesh_order(self) -> float | None:
        """The mesh frequency over the first shaft's speed (its wheel's teeth), or None."""
        if self.teeth is None:
            return None
        first, second = self.teeth
        if first is not None:
            return float(first)
        if second is None:  # refused in __post_init__
            raise AssertionError("a gear's teeth hold one number at least")
        return float(second) * self.ratio


def _shafts(value: object) -> tuple[int, int]:
    first, second = _pair("shafts", value, "shaft numbers (from 1)")
    for i, v in enumerate((first, second)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise field_error(f"shafts[{i + 1}]", "must be a shaft number from 1", value=v)
    if first == second:
        raise field_error("shafts", "must be two different shafts", value=[first, second])
    return int(first), int(second)


@dataclass(frozen=True, repr=False)
class Train:
    """Shafts joined by couplings and gear meshes.

    Parameters
    ----------
    shafts : sequence of Shaft
        Numbered from 1 in this order.
    couplings : sequence of Coupling
    gears : sequence of Gear
    name : str
    units : DisplayUnits
        Display units (default: the first shaft's).
    operating_range : (float, float) or None
        Operating speed range of shaft 1, rad/s (default: shaft 1's).
    """

    shafts: tuple[Shaft, ...]
    couplings: tuple[Coupling, ...] = ()
    gears: tuple[Gear, ...] = ()
    name: str = ""
    units: DisplayUnits | None = None
    operating_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name, kind in (("shafts", Shaft), ("couplings", Coupling), ("gears", Gear)):
            value = tuple(getattr(self, name))
            for number, item in enumerate(value, start=1):
                if not isinstance(item, kind):
                    raise field_error(f"{name}[{number}]", f"must be a {kind.__name__}", value=item)
            object.__setattr__(self, name, value)
        if not self.shafts:
            raise field_error("shafts", "a train needs at least one shaft")
        count = len(self.shafts)
        for name in ("couplings", "gears"):
            for number, item in enumerate(getattr(self, name), start=1):
                for side, shaft in enumerate(item.shafts, start=1):
                    if shaft > count:
                        raise field_error(
                            f"{name}[{number}].shafts[{side}]",
                            f"there are {count} shafts (numbered from 1)",
                            value=shaft,
                        )
        units = self.shafts[0].units if self.units is None else parse_units(self.units)
        object.__setattr__(self, "units", units)
        if self.operating_range is None:
            object.__setattr__(self, "operating_range", self.shafts[0].operating_range)

    @property
    def display_units(self) -> DisplayUnits:
        """The display units: ``units`` as given, else the first shaft's."""
        if not isinstance(self.units, DisplayUnits):  # __post_init__ resolves them
            raise AssertionError("a train's display units are resolved in __post_init__")
        return self.units

    def links(self) -> list[Link]:
        """The couplings and meshes as :class:`~rotorbeam.torsion.network.Link` s."""
        out = []
        for number, c in enumerate(self.couplings, start=1):
            first, second = c.shafts[0] - 1, c.shafts[1] - 1
            at = c.at if c.at is not None else (self.shafts[first].length, 0.0)
            out.append(
                Link(
                    shafts=(first, second),
                    at=at,
                    kind=SPRING,
                    stiffness=c.stiffness,
                    damping=c.damping,
                    name=c.name or f"couplings[{number}]",
                )
            )
        for number, g in enumerate(self.gears, start=1):
            out.append(
                Link(
                    shafts=(g.shafts[0] - 1, g.shafts[1] - 1),
                    at=g.at,
                    kind=MESH,
                    stiffness=g.mesh_stiffness,
                    ratio=g.ratio,
                    name=g.name or f"gears[{number}]",
                )
            )
        return out

    def __repr__(self) -> str:
        name = f"{self.name!r}: " if self.name else ""
        return (
            f"Train({name}{len(self.shafts)} shafts, {len(self.couplings)} couplings, "
            f"{len(self.gears)} gear meshes)"
        )


def load_train(path: str | Path) -> Train:
    """Read a train file (schema in this module's doc).

    Raises
    ------
    RotorbeamError
        Naming the field (``train.gears[1].ratio``) or the model file that is wrong.
    """
    path = Path(path)
    return parse_train(read_toml(path, "train file"), base=path.parent)


def parse_train(data: dict[str, Any], *, base: str | Path | None = None) -> Train:
    """A :class:`Train` from a parsed train file; model paths relative to ``base``."""
    if not isinstance(data, dict) or set(data) != {"train"} or not isinstance(data["train"], dict):
        raise RotorbeamError("a train file has one table, [train] (see rotorbeam.torsion.train)")
    table = data["train"]
    for key in table:
        if key not in _TRAIN:
            raise field_error(f"train.{key}", f"unknown key; allowed: {', '.join(sorted(_TRAIN))}")
    written: list[Written] = []
    shafts = []
    entries = _entries(table, "shafts")
    if not entries:
        raise field_error("train.shafts", 'missing; give [[train.shafts]] model = "file.toml"')
    folder = Path(".") if base is None else Path(base)
    for number, entry in enumerate(entries, start=1):
        where = f"train.shafts[{number}]"
        _keys(entry, where, _SHAFT, {"model"})
        model = entry["model"]
        if not isinstance(model, str) or not model.strip():
            raise field_error(f"{where}.model", "must be the path of a model file", value=model)
        try:
            shaft = load_shaft(folder / model)
        except RotorbeamError as error:
            raise RotorbeamError(f"{where}.model = {model!r}: {error}") from None
        name = entry.get("name", shaft.name or f"shaft {number}")
        if not isinstance(name, str):
            raise field_error(f"{where}.name", "must be a string", value=name)
        shafts.append(replace(shaft, name=name))
    couplings = []
    for number, entry in enumerate(_entries(table, "couplings"), start=1):
        where = f"train.couplings[{number}]"
        _keys(entry, where, _COUPLING, {"shafts", "stiffness"})
        values = dict(entry)
        values["stiffness"] = convert(
            entry["stiffness"], TORQUE_STIFFNESS, f"{where}.stiffness", written
        )
        if "damping" in entry:
            values["damping"] = convert(
                entry["damping"], TORQUE_DAMPING, f"{where}.damping", written
            )
        if "at" in entry:
            values["at"] = convert(entry["at"], LENGTH, f"{where}.at", written)
        couplings.append(_build(Coupling, values, where))
    gears = []
    for number, entry in enumerate(_entries(table, "gears"), start=1):
        where = f"train.gears[{number}]"
        _keys(entry, where, _GEAR, {"shafts", "at", "ratio"})
        values = dict(entry)
        values["at"] = convert(entry["at"], LENGTH, f"{where}.at", written)
        if "mesh_stiffness" in entry:
            values["mesh_stiffness"] = convert(
                entry["mesh_stiffness"], TORQUE_STIFFNESS, f"{where}.mesh_stiffness", written
            )
        if isinstance(values.get("teeth"), list):
            values["teeth"] = tuple(values["teeth"])
        gears.append(_build(Gear, values, where))
    name = table.get("name", "")
    if not isinstance(name, str):
        raise field_error("train.name", "must be a string", value=name)
    operating = None
    if "operating_range" in table:
        value = convert(table["operating_range"], SPEED, "train.operating_range", written)
        low, high = _pair("train.operating_range", value, "speeds [min, max] of shaft 1 (rad/s)")
        low = _number("train.operating_range[1]", low, "rad/s", 0.0, 1e7, False)
        high = _number("train.operating_range[2]", high, "rad/s", 0.0, 1e7, False)
        if not low < high:
            raise field_error("train.operating_range", "needs min < max (rad/s)", value=value)
        operating = (low, high)
    units = parse_units(table["units"], field="train.units") if "units" in table else None
    try:
        train = Train(
            shafts=tuple(shafts),
            couplings=tuple(couplings),
            gears=tuple(gears),
            name=name,
            units=units,
            operating_range=operating,
        )
    except RotorbeamError as error:
        raise error.with_prefix("train") from None
    _check_positions(train)
    return train


def _entries(table: dict[str, Any], name: str) -> list[dict[str, Any]]:
    items = table.get(name, [])
    if not isinstance(items, list):
        raise field_error(f"train.{name}", f"must be an array of tables ([[train.{name}]])")
    for number, item in enumerate(items, start=1):
        if not isinstance(item, dict):
            raise field_error(f"train.{name}[{number}]", "must be a table", value=item)
    return items


def _keys(entry: dict[str, Any], where: str, allowed: set[str], required: set[str]) -> None:
    for key in entry:
        if key not in allowed:
            raise field_error(
                f"{where}.{key}", f"unknown key; allowed here: {', '.join(sorted(allowed))}"
            )
    for key in sorted(required):
        if key not in entry:
            raise field_error(f"{where}.{key}", "missing; this key is required")


def _build(kind: type, values: dict[str, Any], where: str) -> Any:
    if isinstance(values.get("shafts"), list):
        values["shafts"] = tuple(values["shafts"])
    if isinstance(values.get("at"), list):
        values["at"] = tuple(values["at"])
    try:
        return kind(**values)
    except RotorbeamError as error:
        raise error.with_prefix(where) from None


def _check_positions(train: Train) -> None:
    """Every connection's positions on its shafts (the network names the link)."""
    for link in train.links():
        for side in range(2):
            shaft = train.shafts[link.shafts[side]]
            x = link.at[side]
            if not -1e-9 * shaft.length <= x <= shaft.length * (1 + 1e-9):
                raise field_error(
                    f"train.{link.name}.at[{side + 1}]",
                    f"is off shaft {link.shafts[side] + 1}, which runs from 0 to "
                    f"{shaft.length:g} m",
                    value=x,
                )


def shafts_of(model: Train | Sequence[Shaft]) -> tuple[Shaft, ...]:
    """The shafts of a train (or the sequence itself)."""
    return model.shafts if isinstance(model, Train) else tuple(model)
