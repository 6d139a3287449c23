"""What every command does the same way: read the model, parse speeds, print.

Tables for people are in the model's units (:mod:`rotorbeam.display`); ``--json``
prints one SI document with its ``"units"`` object.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError
from rotorbeam.io import load_model
from rotorbeam.machine import Machine
from rotorbeam.model import Rotor
from rotorbeam.progress import Progress

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


def parse_speeds(text: str, rpm: bool) -> np.ndarray:
    """``START:STOP:N`` (N equally spaced, both ends included) or ``a,b,c``."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise ValueError
            values = np.linspace(start, stop, count)
        else:
            values = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise RotorbeamError(
            f"--speeds {text!r}: give START:STOP:N (N >= 1 equally spaced speeds) or a "
            "comma-separated list"
        ) from None
    return values * RPM if rpm else values


def parse_speed(text: str, rpm: bool) -> float:
    """One spin speed, rad/s (rpm with ``--rpm``)."""
    try:
        value = float(text)
    except ValueError:
        raise RotorbeamError(f"--speed {text!r}: give one spin speed") from None
    return value * RPM if rpm else value


def load(args: argparse.Namespace) -> Rotor:
    """The model file of ``args.model``, without the shaft's gyroscopic moment if asked."""

    rotor = load_model(args.model)
    if getattr(args, "no_shaft_gyroscopic", False):
        rotor = rotor.with_options(shaft_gyroscopic=False)
    # The entry point shows the warnings (stderr) in the units of the tables.
    args.shown_units = display_units(args, rotor)
    return rotor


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
    library wrote them). The entry point records them in ``args.caught_warnings``."""
    out: list[str] = []
    for warning in getattr(args, "caught_warnings", None) or ():
        text = " ".join(str(warning.message).split())
        if text not in out:
            out.append(text)
    return out


def emit(args: argparse.Namespace, document: dict[str, Any], table: Callable[[], str]) -> None:
    """Print ``document`` as JSON with ``--json``, else the text ``table()``.

    Every JSON document carries a ``"units"`` object (the SI unit of its quantities)
    and a ``"warnings"`` list (what the command warned about, each once; also on
    stderr, there in the model's units)."""
    if args.json:
        units = document.get("units")
        if not isinstance(units, dict):
            raise TypeError(f"{args.command}: the JSON document needs a units object")
        document = {**document, "warnings": warning_texts(args)}
        json.dump(document, sys.stdout, indent=None if args.compact else 1, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(table())


def floats(values: np.ndarray) -> list[float]:
    """An array as a flat list of floats (JSON)."""
    return [float(v) for v in np.asarray(values).ravel()]


def display_units(args: argparse.Namespace, rotor: Rotor) -> DisplayUnits:
    """The tables' units: ``--units``, else the model's ``[analysis] units``."""

    text = getattr(args, "units", None)
    return rotor.analysis.units if text is None else parse_units(text, field="--units")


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


def finite_or_none(values: Any) -> list[float | None]:
    """A list of floats for JSON, ``None`` where a value is not finite."""
    return [None if not np.isfinite(v) else float(v) for v in np.asarray(values, float)]


def float_or_none(value: Any) -> float | None:
    """A float for JSON, ``None`` for ``None`` or a value that is not finite."""
    return None if value is None or not np.isfinite(value) else float(value)


def load_machine(args: argparse.Namespace) -> tuple[Rotor, Machine | None]:
    """The rotor and its ``[machine]`` table's Machine (``rotor.machine``, None if absent)."""
    rotor = load(args)
    return rotor, rotor.machine
