"""``rotorbeam torsional`` and ``rotorbeam axial``: natural frequencies and mode shapes of a
shaft (a model file, bearings optional) or of a train (a train file, torsion only)."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from rotorbeam.cli.common import emit, floats, render_table
from rotorbeam.cli.options import Subcommands, add_command, add_outputs, add_units
from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.torsion.api import as_train, axial, torsional
from rotorbeam.torsion.natural import QUANTITIES, NaturalFrequencies


def _units(args: argparse.Namespace, result: NaturalFrequencies) -> DisplayUnits:
    text = getattr(args, "units", None)
    return result.units if text is None else parse_units(text, field="--units")


def _frequency_headers(units: DisplayUnits) -> list[str]:
    headers = [units.speed_label("frequency")]
    return headers + ["frequency [Hz]"] if units.speed == "rad/s" else headers


def _frequency_cells(units: DisplayUnits, value: float) -> list[float]:
    cells = [float(units.speed_value(value))]
    return cells + [float(value / (2 * math.pi))] if units.speed == "rad/s" else cells


def _nodes(shape: np.ndarray, shaft: np.ndarray) -> int:
    """Sign changes of a mode shape along each shaft (its nodes), summed."""
    total = 0
    for s in np.unique(shaft):
        values = shape[shaft == s]
        values = values[np.abs(values) > 1e-9]
        total += int(np.sum(np.diff(np.sign(values)) != 0))
    return total


def document(result: NaturalFrequencies) -> dict[str, Any]:
    """The JSON document of a natural-frequency result (SI, with its units)."""
    shape, load, load_unit, *_ = QUANTITIES[result.kind]
    modes = [
        {
            "number": i + 1,
            "frequency": float(result.frequency[i]),
            shape: floats(result.shape[i]),
            load: floats(result.load[i]),
        }
        for i in range(result.frequency.size)
    ]
    out: dict[str, Any] = {
        "kind": result.kind,
        "frequency": floats(result.frequency),
        "rigid_body_modes": result.rigid_modes,
        "shafts": list(result.names),
        "x": floats(result.x),
        "shaft": [int(s) for s in result.shaft],
        "modes": modes,
        "root_count": {"found": result.root_count.found, "expected": result.root_count.expected},
    }
    if result.rigid_shape is not None:
        out["rigid_body_mode"] = {"frequency": 0.0, shape: floats(result.rigid_shape)}
    out["units"] = {
        "frequency": "rad/s",
        "x": "m (on each shaft, from its own x = 0)",
        "shaft": "1 (numbered from 1)",
        shape: "1 (largest |value| = 1 per mode)",
        load: f"{load_unit} (internal {load} per unit of the shape's largest value)",
    }
    out["warnings"] = list(result.warnings)
    return out


def _run(args: argparse.Namespace, kind: str) -> None:
    model = as_train(args.model)
    analyse = torsional if kind == "torsional" else axial
    result = analyse(model, count=args.count)
    units = _units(args, result)
    shape, load, _, shape_si, load_si = QUANTITIES[kind]

    def table() -> str:
        rows = []
        for i, value in enumerate(result.frequency):
            peak = int(np.argmax(np.abs(result.load[i])))
            where = f"{result.x[peak]:.4g}"
            if len(result.names) > 1:
                where = f"shaft {result.shaft[peak]}, {where}"
            rows.append(
                [
                    i + 1,
                    *_frequency_cells(units, value),
                    _nodes(result.shape[i], result.shaft),
                    where,
                ]
            )
        headers = ["mode", *_frequency_headers(units), "nodes [-]", f"max |{load}| at x [m]"]
        name = f" of {model.name}" if model.name else ""
        lines = [f"{kind} natural frequencies{name}", render_table(headers, rows)]
        if result.rigid_modes:
            lines.append("rigid-body mode at 0 (no support to ground): not in the list")
        count = result.root_count
        lines.append(
            f"completeness: {count.expected} elastic roots up to mode {count.found} by the "
            f"Wittrick-Williams count, {count.found} found"
        )
        for text in result.warnings:
            lines.append(f"warning: {text}")
        return "\n".join(lines)

    emit(args, document(result), table)


def _cmd_torsional(args: argparse.Namespace) -> None:
    _run(args, "torsional")


def _cmd_axial(args: argparse.Namespace) -> None:
    _run(args, "axial")


def register(sub: Subcommands) -> None:
    """``torsional`` and ``axial``."""
    positional = (
        "model",
        "model file (bearings optional) or train file ([train]: torsional only)",
    )
    for name, run, what in (
        ("torsional", _cmd_torsional, "torsional natural frequencies and mode shapes"),
        ("axial", _cmd_axial, "axial natural frequencies and mode shapes"),
    ):
        p = add_command(sub, name, run, what, positional=positional)
        p.add_argument("--count", type=int, default=4, help="how many elastic frequencies")
        add_units(p)
        add_outputs(p)
