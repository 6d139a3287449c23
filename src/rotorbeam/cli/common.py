"""What every command does the same way: read the model, parse speeds, print.

Tables for people are in the model's units (:mod:`rotorbeam.display`); ``--json``
prints one SI document with its ``"units"`` object.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from rotorbeam._threads import once_each
from rotorbeam.display import AMPLITUDE_UNITS, RPM, SPEED_UNITS, DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.io import read_model
from rotorbeam.machine import Machine
from rotorbeam.model import Rotor
from rotorbeam.model_file import ModelFile
from rotorbeam.progress import Progress
from rotorbeam.report_options import ReportOptions
from rotorbeam.units import LENGTH, SPEED, Kind, si_factor

#: A number and what follows it (a unit, or nothing): one piece of an option's value.
_PIECE = re.compile(
    r"\s*(?P<number>[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(?P<unit>.*?)\s*"
)
#: A bare speed beyond this many times the top of the model's speed range is
#: probably a speed in the model's unit written without it: a warning says so.
FAR_BEYOND = 3.0


def _piece(text: str, option: str, whole: str) -> tuple[float, str]:
    """``(number, unit)`` of ``"9000 rpm"`` or ``"9000"`` (unit ``""``)."""
    match = _PIECE.fullmatch(text)
    if match is None:
        raise ValueError(text)
    return float(match.group("number")), match.group("unit")


def _with_unit(
    number: float, unit: str, kind: Kind, option: str, whole: str, rpm: bool
) -> tuple[float, bool]:
    """The SI value of one piece and whether it was bare (no unit, no ``--rpm``)."""
    if not unit:
        return (number * RPM, False) if rpm else (number, True)
    try:
        return float(number * si_factor(unit, kind, path=option, text=whole)), False
    except RotorbeamError as error:
        raise RotorbeamError(f"{option} {whole!r}: {error.allowed}") from None


def _speed_top(model: Any) -> tuple[float | None, DisplayUnits]:
    """The top of a model's speed range (rad/s; None: none) and its display units: a
    model file's ``[analysis] speed_range``, else its ``[machine]`` trip (or MCS); a
    torsional train's operating range (:class:`rotorbeam.torsion.train.Train`)."""
    if isinstance(model, ModelFile):
        options, machine = model.options, model.rotor.machine
        if options.speed_range is not None:
            return options.speed_range[1], options.units
        if machine is not None:
            top = machine.trip if machine.trip is not None else machine.mcs
            return top, options.units
        return None, options.units
    span = getattr(model, "operating_range", None)
    units = getattr(model, "units", None) or DisplayUnits()
    return (None if span is None else float(span[1])), units


def _far_beyond(values: np.ndarray, option: str, whole: str, rotor: Any) -> None:
    """Warn when bare speeds (SI, rad/s) lie far beyond the model's speed range."""
    if rotor is None or not values.size:
        return
    top, shown = _speed_top(rotor)
    if top is None or not top > 0 or not float(np.max(np.abs(values))) > FAR_BEYOND * top:
        return
    unit = shown.speed if shown.speed != "rad/s" else "rpm"
    factor = SPEED_UNITS[unit]
    largest = float(np.max(np.abs(values)))
    # No number right before "rad/s": the entry point converts those to the tables' unit.
    warnings.warn(
        f"{option} {whole!r}: a bare number is rad/s; {largest:.6g} of them is "
        f"{largest / factor:.6g} {unit}, far beyond the model's speed range (to "
        f"{top / factor:.6g} {unit}); write the unit if another was meant, e.g. "
        f"'{whole.strip()} {unit}' (or --rpm)",
        RotorbeamWarning,
        stacklevel=3,
    )


def parse_speeds(
    text: str,
    rpm: bool,
    rotor: Any = None,
    *,
    option: str = "--speeds",
    hz: bool = False,
) -> np.ndarray:
    """Spin speeds, rad/s: ``START:STOP:N`` (N equally spaced, both ends included) or
    ``a,b,c``, each number bare (rad/s, or rpm with ``--rpm``, Hz with ``hz``) or with
    its unit (``"9000 rpm"``, ``"150 Hz"``); a unit at the end applies to the bare
    numbers before it (``0:13000:14 rpm``, ``100,200,300 rpm``). With ``rotor`` (a model
    file or a train), bare speeds far beyond its speed range give a warning (a unit
    forgotten, probably)."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError(text)
            count_text, _, tail = parts[2].strip().partition(" ")
            count = int(count_text)
            if count < 1:
                raise ValueError(text)
            pieces = [_piece(parts[0], option, text), _piece(parts[1], option, text)]
            tail = tail.strip()
        else:
            pieces = [_piece(v, option, text) for v in text.split(",") if v.strip()]
            if not pieces:
                raise ValueError(text)
            tail = pieces[-1][1] if all(not u for _, u in pieces[:-1]) else ""
        pieces = [(n, u or tail) for n, u in pieces]
    except ValueError:
        raise RotorbeamError(
            f"{option} {text!r}: give START:STOP:N (N >= 1 equally spaced speeds) or a "
            "comma-separated list, bare (rad/s) or with a unit: '0:13000:14 rpm', "
            "'9000 rpm, 150 Hz'"
        ) from None
    if hz:  # bare numbers in Hz (``--hz``)
        pieces = [(n, u or "Hz") for n, u in pieces]
    converted = [_with_unit(n, u, SPEED, option, text, rpm) for n, u in pieces]
    bare = np.array([v for v, b in converted if b])
    values = np.array([v for v, _ in converted])
    if ":" in text:
        values = np.linspace(values[0], values[1], count)
    _far_beyond(bare, option, text, rotor)
    return values


#: Speeds of a Campbell diagram (or a whirl table) over the model's speed range when
#: ``--speeds`` is not given: each speed is a whole set of exact roots, and 50 show
#: every branch's course and crossing (they are refined exactly, not read off the grid).
DIAGRAM_SPEEDS = 50


def model_speeds(
    text: str | None, rpm: bool, model: ModelFile, *, points: int | None = None
) -> np.ndarray:
    """``--speeds`` as :func:`parse_speeds` reads it; when not given, ``points``
    equally spaced speeds over the model file's ``[analysis] speed_range`` (rad/s;
    ``points`` None: its ``speed_points``). A model without a speed range needs
    ``--speeds``: a clear error says so."""
    if text is not None:
        return parse_speeds(text, rpm, model)
    options = model.options
    if options.speed_range is None:
        raise RotorbeamError(
            "--speeds: not given, and the model file has no [analysis] speed_range to "
            "take them from; give --speeds START:STOP:N (e.g. '0:13000:50 rpm') or a "
            "speed_range in [analysis]"
        )
    low, high = options.speed_range
    return np.linspace(low, high, options.speed_points if points is None else points)


def parse_speed(text: str, rpm: bool, rotor: Any = None, *, option: str = "--speed") -> float:
    """One spin speed, rad/s: bare (rad/s, rpm with ``--rpm``) or with its unit
    (``"9000 rpm"``); with ``rotor`` (a model file or a train), a bare one far beyond
    its speed range warns."""
    try:
        number, unit = _piece(text, option, text)
    except ValueError:
        raise RotorbeamError(
            f"{option} {text!r}: give one spin speed, bare (rad/s) or with a unit: '9000 rpm'"
        ) from None
    value, bare = _with_unit(number, unit, SPEED, option, text, rpm)
    if bare:
        _far_beyond(np.array([value]), option, text, rotor)
    return value


def parse_lengths(text: str, option: str = "--at") -> list[float]:
    """Positions along the shaft, m: ``a`` or ``a,b,c``, bare (m) or with a unit
    (``"505 mm"``; a unit at the end applies to the bare numbers before it)."""
    try:
        pieces = [_piece(v, option, text) for v in str(text).split(",") if v.strip()]
        if not pieces:
            raise ValueError(text)
    except ValueError:
        raise RotorbeamError(
            f"{option} {text!r}: give positions along the shaft, bare (m) or with a unit: "
            "'0.505', '505 mm', '100, 250 mm'"
        ) from None
    tail = pieces[-1][1] if all(not u for _, u in pieces[:-1]) else ""
    return [_with_unit(n, u or tail, LENGTH, option, text, False)[0] for n, u in pieces]


def parse_length(text: str, option: str, rotor: Rotor | None = None) -> float:
    """One position along the shaft, m (bare, or with a unit: ``"505 mm"``); with
    ``rotor``, one off the shaft is refused, echoing ``text``."""
    values = parse_lengths(text, option)
    if len(values) != 1:
        raise RotorbeamError(f"{option} {text!r}: give one position")
    value = values[0]
    if rotor is not None and not 0.0 <= value <= rotor.length:
        raise RotorbeamError(
            f"{option} {text!r}: is off the shaft (x = {value:.6g} m; the shaft runs from 0 "
            f"to {rotor.length:.6g} m)"
        )
    return value


def parse_quantity(text: str, option: str, kind: Kind, *, minimum: float | None = None) -> float:
    """One number of ``kind``, SI: bare (SI) or with a unit; errors echo ``text``."""
    try:
        number, unit = _piece(str(text), option, str(text))
    except ValueError:
        raise RotorbeamError(
            f"{option} {text!r}: give {_a(kind.name)} in {kind.si}, or with a unit: "
            f"'{kind.example}'"
        ) from None
    value = _with_unit(number, unit, kind, option, str(text), False)[0]
    if not math.isfinite(value) or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" and >= {minimum:g} {kind.si}"
        raise RotorbeamError(f"{option} {text!r}: must be finite{bound}")
    return value


def _a(name: str) -> str:
    return ("an " if name[:1] in "aeiou" else "a ") + name


def parse_log_range(text: str, option: str, kind: Kind) -> np.ndarray:
    """``START:STOP:N`` (N log-spaced, ends included, 0 < START < STOP) or ``a,b,c``,
    each bare (SI) or with a unit; a unit at the end applies to the bare numbers
    (``1e5:1e10:11 N/m``, ``0.1:1e4:11 kN/mm``). SI values; errors echo ``text``."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError(text)
            count_text, _, tail = parts[2].strip().partition(" ")
            count = int(count_text)
            pieces = [_piece(parts[0], option, text), _piece(parts[1], option, text)]
            tail = tail.strip()
        else:
            count = 0
            pieces = [_piece(v, option, text) for v in text.split(",") if v.strip()]
            if not pieces:
                raise ValueError(text)
            tail = pieces[-1][1] if all(not u for _, u in pieces[:-1]) else ""
    except ValueError:
        raise RotorbeamError(
            f"{option} {text!r}: give START:STOP:N (N log-spaced values, 0 < START < STOP) "
            f"or a comma-separated list, bare ({kind.si}) or with a unit: "
            f"'1e5:1e10:11 {kind.si}'"
        ) from None
    values = [_with_unit(n, u or tail, kind, option, text, False)[0] for n, u in pieces]
    if ":" in text:
        start, stop = values
        if not (0 < start < stop and count >= 1 and math.isfinite(stop)):
            raise RotorbeamError(
                f"{option} {text!r}: give 0 < START < STOP and N >= 1 (N log-spaced values)"
            )
        return np.logspace(np.log10(start), np.log10(stop), count)
    array = np.array(values)
    if not (np.all(np.isfinite(array)) and np.all(array > 0)):
        raise RotorbeamError(f"{option} {text!r}: every value must be finite and > 0")
    return array


#: Accelerations (``--gravity``) and torques (``--torque``) on the command line.
ACCELERATION = Kind("acceleration", "m/s^2", "9.81 m/s^2", {"[length]": 1, "[time]": -2})
TORQUE = Kind("torque", "N m", "1.5 kN m", {"[mass]": 1, "[length]": 2, "[time]": -2})


def length_text(units: DisplayUnits, value: float) -> str:
    """A static length or deflection (m) in the display length unit, no measure:
    ``-7.46817 um`` (a static deflection is not an amplitude: no 0-pk/pk-pk)."""
    return f"{value / AMPLITUDE_UNITS[units.amplitude]:.6g} {units.amplitude}"


def length_value(units: DisplayUnits, values: object) -> np.ndarray:
    """Static lengths or deflections, m, in the display length unit (no measure)."""
    return np.asarray(values, dtype=float) / AMPLITUDE_UNITS[units.amplitude]


def length_option(option: str) -> Callable[[str], float]:
    """An argparse ``type`` for one position (m, or with a unit: ``"505 mm"``)."""

    def parse(text: str) -> float:
        try:
            values = parse_lengths(text, option)
            if len(values) != 1:
                raise RotorbeamError(f"{option} {text!r}: give one position")
        except RotorbeamError as error:
            raise argparse.ArgumentTypeError(str(error)) from None
        return values[0]

    return parse


def quantity_option(option: str, kind: Kind) -> Callable[[str], float]:
    """An argparse ``type`` for one number of ``kind``: bare (SI) or with a unit."""

    def parse(text: str) -> float:
        try:
            number, unit = _piece(text, option, text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{option} {text!r}: give {kind.name} in {kind.si}, or with a unit: "
                f"'{kind.example}'"
            ) from None
        try:
            return _with_unit(number, unit, kind, option, text, False)[0]
        except RotorbeamError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return parse


def load(args: argparse.Namespace) -> ModelFile:
    """The model file of ``args.model`` (its rotor and report options), the rotor
    without the shaft's gyroscopic moment if asked."""

    model = read_model(args.model)
    if getattr(args, "no_shaft_gyroscopic", False):
        model = replace(model, rotor=model.rotor.with_options(shaft_gyroscopic=False))
    # The entry point shows the warnings (stderr) in the units of the tables.
    args.shown_units = display_units(args, model.options)
    return model


def render_table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A right-aligned text table; floats to six significant digits."""

    def cell(value: Any) -> str:
        if isinstance(value, float):
            return f"{value:.6g}"
        return str(value)

    cells = [[cell(v) for v in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def warning_texts(args: argparse.Namespace) -> list[str]:
    """The warnings the command has raised so far, each once, on one line (SI: as the
    library wrote them; a bearing table's range ones merged, as on stderr). The entry
    point records them in ``args.caught_warnings``."""
    out: list[str] = []
    for warning in once_each(list(getattr(args, "caught_warnings", None) or ())):
        text = " ".join(str(warning.message).split())
        if text not in out:
            out.append(text)
    return out


def _gist(warning: str) -> str:
    """A warning's words before its first number in parentheses: the same warning with
    other numbers (the library merges them over a call) has the same gist."""
    return warning.split("(", 1)[0]


def emit(args: argparse.Namespace, document: dict[str, Any], table: Callable[[], str]) -> None:
    """Print ``document`` as JSON with ``--json``, else the text ``table()``.

    Every JSON document carries a ``"units"`` object (the SI unit of its quantities)
    and a ``"warnings"`` list (what the command warned about, each once; also on
    stderr, there in the model's units)."""
    if args.json:
        units = document.get("units")
        if not isinstance(units, dict):
            raise TypeError(f"{args.command}: the JSON document needs a units object")
        caught = warning_texts(args)
        # The result's own warnings that the command did not warn about; one the library
        # merged over a call (a table's range, said once a bearing) is there already.
        said = {_gist(w) for w in caught}
        own = [" ".join(str(w).split()) for w in document.get("warnings", ())]
        own = [w for w in dict.fromkeys(own) if _gist(w) not in said]
        document = {**document, "warnings": own + caught}
        json.dump(document, sys.stdout, indent=None if args.compact else 1, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(table())


def display_units(args: argparse.Namespace, options: ReportOptions) -> DisplayUnits:
    """The tables' units: ``--units``, else the model file's ``[analysis] units``."""

    text = getattr(args, "units", None)
    return options.units if text is None else parse_units(text, field="--units")


class ProgressLine:
    """``progress(label, fraction)`` drawn by :class:`rotorbeam.progress.Progress`
    on stderr (only when it is a terminal; never with ``--quiet``), in percent."""

    def __init__(self, args: argparse.Namespace, label: str, *, stream=None) -> None:
        enabled = False if getattr(args, "quiet", False) else None
        self.label = label
        self.line = Progress(100, label, stream=stream, enabled=enabled)

    def __enter__(self) -> ProgressLine:
        self.line.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.line.close()

    def __call__(self, label: str, fraction: float) -> None:
        done = round(100 * min(max(fraction, 0.0), 1.0))
        self.line.advance(max(0, done - self.line.done), label=f"{self.label}: {label}")


def load_machine(args: argparse.Namespace) -> tuple[ModelFile, Machine | None]:
    """The model file and its ``[machine]`` table's Machine (``rotor.machine``, None if
    absent)."""
    model = load(args)
    return model, model.rotor.machine
