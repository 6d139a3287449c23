"""One shaft for the torsional and axial analyses: segments, disks and supports.

A :class:`Shaft` is the part of a :class:`~rotorbeam.model.Rotor` that torsion and
axial vibration see: the segments (``G J`` and ``rho J``, ``E A`` and ``rho A``), the
rigid disks (``Jp`` is the torsional inertia, ``mass`` the axial one) and the
supports' torsional (``kt``, ``ct``) and axial (``kx``, ``cx``) terms. A lateral
bearing gives no torsional or axial restraint, so a shaft needs no bearing at all:
:func:`load_shaft` reads a model file that has none (the lateral analyses refuse it).
"""

from __future__ import annotations

import codecs
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.io import parse_model_file
from rotorbeam.machine import machine_from_table
from rotorbeam.model import POSITION_TOLERANCE, Bearing, Disk, Rotor, Segment
from rotorbeam.units import to_si

__all__ = ["Shaft", "load_shaft", "parse_shaft", "read_toml"]


@dataclass(frozen=True, repr=False)
class Shaft:
    """A shaft as the torsional and axial analyses see it.

    Parameters
    ----------
    segments : sequence of Segment
        The shaft from ``x = 0`` to the right, uniform each.
    disks : sequence of Disk
        Rigid disks: ``Jp`` (kg m^2) is the torsional inertia, ``mass`` (kg) the axial one.
    bearings : sequence of Bearing
        Supports: only their ``kt``, ``ct`` (torsional) and ``kx``, ``cx`` (axial) count.
    name : str
        Label.
    units : DisplayUnits
        Units of frequencies and speeds for people (the model's ``[analysis] units``).
    operating_range : (float, float) or None
        Operating speed range, rad/s, for the interference diagram's margins (the
        model's ``[machine]`` min_speed and mcs, else ``[analysis] operating_range``).
    """

    segments: tuple[Segment, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    name: str = ""
    units: DisplayUnits = field(default_factory=DisplayUnits)
    operating_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for name, kind in (("segments", Segment), ("disks", Disk), ("bearings", Bearing)):
            value = getattr(self, name)
            if isinstance(value, str) or not hasattr(value, "__iter__"):
                raise field_error(name, "must be a sequence", value=value)
            value = tuple(value)
            for number, item in enumerate(value, start=1):
                if not isinstance(item, kind):
                    raise field_error(f"{name}[{number}]", f"must be a {kind.__name__}", value=item)
            object.__setattr__(self, name, value)
        if not self.segments:
            raise field_error("segments", "the shaft needs at least one segment")
        object.__setattr__(self, "units", parse_units(self.units, field="units"))
        length = self.length
        tolerance = POSITION_TOLERANCE * length
        for name in ("disks", "bearings"):
            for number, item in enumerate(getattr(self, name), start=1):
                if not -tolerance <= item.x <= length + tolerance:
                    raise field_error(
                        f"{name}[{number}].x",
                        f"is off the shaft, which runs from 0 to {length:g} m",
                        value=item.x,
                    )
        if self.operating_range is not None:
            low, high = (float(v) for v in self.operating_range)
            if not 0.0 <= low < high < math.inf:
                raise field_error(
                    "operating_range",
                    "needs 0 <= min < max (rad/s)",
                    value=list(self.operating_range),
                )
            object.__setattr__(self, "operating_range", (low, high))

    @classmethod
    def from_rotor(
        cls,
        rotor: Rotor,
        *,
        units: DisplayUnits | None = None,
        operating_range: tuple[float, float] | None = None,
    ) -> Shaft:
        """The shaft of ``rotor``: its segments, disks and bearings.

        ``units`` are the tables' units (default rad/s, m); the operating range is the
        rotor's ``[machine]`` min_speed to mcs when it has one, else ``operating_range``
        (rad/s; a model file's ``[analysis] operating_range``)."""
        if not isinstance(rotor, Rotor):
            raise RotorbeamError(f"expected a Rotor, got {type(rotor).__name__}")
        return cls(
            segments=rotor.segments,
            disks=rotor.disks,
            bearings=rotor.bearings,
            name=rotor.name,
            units=DisplayUnits() if units is None else units,
            operating_range=_operating_range(rotor.machine, operating_range),
        )

    @property
    def length(self) -> float:
        """Total length, m."""
        return math.fsum(s.length for s in self.segments)

    @property
    def segment_ends(self) -> tuple[float, ...]:
        """Axial positions of the segment ends, m, from 0 to :attr:`length`."""
        ends = [0.0]
        for segment in self.segments:
            ends.append(ends[-1] + segment.length)
        return tuple(ends)

    def __repr__(self) -> str:
        name = f"{self.name!r}: " if self.name else ""
        return (
            f"Shaft({name}{len(self.segments)} segments, L = {self.length:.6g} m, "
            f"{len(self.disks)} disks, {len(self.bearings)} bearings)"
        )


def _operating_range(machine: Any, analysis_range: Any) -> tuple[float, float] | None:
    if machine is not None:
        return (machine.min_speed, machine.mcs)
    return analysis_range


def read_toml(path: str | Path, what: str = "model file") -> dict[str, Any]:
    """The parsed TOML document at ``path`` (UTF-8, with or without a byte-order mark).

    Raises
    ------
    RotorbeamError
        If the file cannot be read or is not valid TOML.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise RotorbeamError(f"{path}: cannot read the {what} ({error.strerror})") from None
    start = len(codecs.BOM_UTF8) if raw.startswith(codecs.BOM_UTF8) else 0
    try:
        text = raw[start:].decode("utf-8")
    except UnicodeDecodeError as error:
        raise RotorbeamError(
            f"{path}: not UTF-8 text at byte {start + error.start}; save the {what} as UTF-8"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise RotorbeamError(f"{path}: not valid TOML: {error}") from None
    except (RecursionError, ValueError) as error:
        raise RotorbeamError(f"{path}: not a usable TOML file: {error}") from None


def load_shaft(path: str | Path) -> Shaft:
    """Read a model file as a :class:`Shaft` (bearings optional).

    Parameters
    ----------
    path : str or Path
        A model file (schema in :mod:`rotorbeam.io`); its bearings may be missing.

    Returns
    -------
    Shaft

    Raises
    ------
    RotorbeamError
        If the file cannot be read or breaks a rule of the schema (naming the field).
    """
    path = Path(path)
    return parse_shaft(read_toml(path), base=path.parent)


def parse_shaft(data: dict[str, Any], *, base: str | Path | None = None) -> Shaft:
    """A :class:`Shaft` from the parsed contents of a model file (bearings optional).

    The file is read by :func:`rotorbeam.io.parse_model` with every rule of the
    schema, except the lateral one that the shaft be held at two positions: two
    rigid lateral supports at its ends are added for that reading only (they carry
    no torsional or axial term) and left out of the shaft. The ``[machine]`` table
    gives the operating range only.
    """
    if not isinstance(data, dict):
        raise field_error("model file", "must be a table", value=data)
    si, _ = to_si(data)
    length = _length(si)
    machine = None
    if "machine" in si:
        machine = machine_from_table(si["machine"])
    reading = {key: value for key, value in si.items() if key != "machine"}
    bearings = reading.get("bearings", [])
    given = len(bearings) if isinstance(bearings, list) else 0
    if length is not None and isinstance(bearings, list):
        ends = [{"x": 0.0, "k": math.inf}, {"x": length, "k": math.inf}]
        reading["bearings"] = [*bearings, *ends]
    model = parse_model_file(reading, base=base)
    rotor, options = model.rotor, model.options  # the file's [analysis] table
    return Shaft(
        segments=rotor.segments,
        disks=rotor.disks,
        bearings=rotor.bearings[:given],
        name=rotor.name,
        units=options.units,
        operating_range=_operating_range(machine, options.operating_range),
    )


def _length(data: dict[str, Any]) -> float | None:
    """The shaft's length from valid segment lengths, else None (the reader names the error)."""
    segments = data.get("segments")
    if not isinstance(segments, list) or not segments:
        return None
    total = []
    for entry in segments:
        value = entry.get("length") if isinstance(entry, dict) else None
        if isinstance(value, bool) or not isinstance(value, int | float):
            return None
        if not (0.0 < value < math.inf):
            return None
        total.append(float(value))
    return math.fsum(total)
