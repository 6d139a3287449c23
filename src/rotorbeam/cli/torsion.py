"""``rotorbeam torsional`` and ``rotorbeam axial``: natural frequencies and mode shapes of a
shaft (a model file, bearings optional) or of a train (a train file, torsion only)."""

from __future__ import annotations

import argparse
import math
import re

import numpy as np

from rotorbeam.cli.common import (
    TORQUE,
    emit,
    parse_lengths,
    parse_quantity,
    parse_speeds,
    render_table,
)
from rotorbeam.cli.options import Subcommands, add_command, add_outputs, add_rpm, add_units
from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError
from rotorbeam.results import document
from rotorbeam.torsion.api import as_train, axial, torsional
from rotorbeam.torsion.interference import (
    REQUIRED_MARGIN,
    InterferenceDiagram,
    interference_diagram,
)
from rotorbeam.torsion.natural import QUANTITIES, NaturalFrequencies
from rotorbeam.torsion.response import Excitation, ForcedResponse, forced_response
from rotorbeam.torsion.train import Train
from rotorbeam.units import FORCE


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


def _orders(text: str | None) -> list[float | tuple[int, float]]:
    """``--orders 3,6,2:4``: orders of shaft 1's speed, or SHAFT:ORDER."""
    if not text:
        return []
    out: list[float | tuple[int, float]] = []
    for word in (w.strip() for w in text.split(",") if w.strip()):
        try:
            if ":" in word:
                shaft, order = word.split(":")
                out.append((int(shaft), float(order)))
            else:
                out.append(float(word))
        except ValueError:
            raise RotorbeamError(
                f"--orders {text!r}: give orders of shaft 1's speed or SHAFT:ORDER, "
                "comma-separated (e.g. 3,6,2:4)"
            ) from None
    return out


def _torques(texts: list[str] | None, kind: str) -> list[Excitation]:
    """``--torque X[:AMPLITUDE[:SHAFT]]``: x bare (m) or with a unit (``505 mm``), the
    amplitude bare (N m; N for ``axial``) or with a unit (``1.5 kN m``), the shaft
    number from 1."""
    load = TORQUE if kind == "torsional" else FORCE
    out = []
    for text in texts or []:
        parts = text.split(":")
        try:
            if not 1 <= len(parts) <= 3:
                raise ValueError
            xs = parse_lengths(parts[0], "--torque")
            if len(xs) != 1:
                raise ValueError
            amplitude = parse_quantity(parts[1], "--torque", load) if len(parts) > 1 else 1.0
            shaft = int(parts[2]) if len(parts) > 2 else 1
        except RotorbeamError as error:  # a unit of the wrong dimension, say
            detail = str(error).split(": ", 1)[-1]  # without the part's own "--torque '...'"
            raise RotorbeamError(f"--torque {text!r}: {detail}") from None
        except ValueError:
            raise RotorbeamError(
                f"--torque {text!r}: give X[:AMPLITUDE[:SHAFT]] (x in m, amplitude in "
                f"{load.si}, shaft from 1), each bare or with a unit, e.g. "
                f"'505 mm:{load.example}:1' or 0.5:1000:1"
            ) from None
        out.append(Excitation(x=xs[0], amplitude=amplitude, shaft=shaft))
    return out


def _echo_torque(error: RotorbeamError, texts: list[str]) -> RotorbeamError:
    """The library's ``torques[i]...`` error with the ``--torque`` as written."""
    match = re.match(r"torques\[(\d+)\][^:]*: (.*)", str(error), re.DOTALL)
    if match is None or not 1 <= int(match.group(1)) <= len(texts):
        return error
    return RotorbeamError(f"--torque {texts[int(match.group(1)) - 1]!r}: {match.group(2)}")


def _interference_table(diagram: InterferenceDiagram, units: DisplayUnits) -> str:
    lines = ["interference diagram (speeds of shaft 1)"]
    rows = [
        [int(m), diagram.labels[int(e) - 1], float(units.speed_value(s))]
        for m, e, s in zip(
            diagram.intersection_mode,
            diagram.intersection_excitation,
            diagram.intersection_speed,
            strict=True,
        )
    ]
    if rows:
        lines.append(render_table(["mode", "excitation", units.speed_label("speed")], rows))
    else:
        lines.append("no intersection in the speed span")
    if diagram.margin is None or diagram.operating_range is None:
        lines.append("no operating range ([train] operating_range or [machine]): no margins")
        return "\n".join(lines)
    low, high = (units.speed_text(v) for v in diagram.operating_range)
    lines.append(f"separation margins over the operating range {low} to {high}:")
    rows = []
    for e, label in enumerate(diagram.labels):
        for m in range(diagram.frequency.size):
            margin = float(diagram.margin[e, m])
            verdict = "ok" if margin >= REQUIRED_MARGIN else "FAILS 10 %"
            rows.append([label, m + 1, f"{100 * margin:.1f}", verdict])
    lines.append(render_table(["excitation", "mode", "margin [%]", "API"], rows))
    return "\n".join(lines)


def _response_table(response: ForcedResponse, units: DisplayUnits) -> str:
    torsional_ = response.kind == "torsional"
    motion, load, load_unit = (
        ("angle", "torque", "N m") if torsional_ else ("displacement", "force", "N")
    )
    # The axial displacement is a vibration amplitude: the display unit and measure.
    motion_header = (
        f"max |{motion}| [rad 0-pk]" if torsional_ else units.amplitude_label(f"max |{motion}|")
    )
    rows = []
    for i, w in enumerate(response.frequency):
        peak = int(np.argmax(np.abs(response.stress[i])))
        where = f"{response.x[peak]:.4g}"
        if len(response.names) > 1:
            where = f"shaft {response.shaft[peak]}, {where}"
        motion_value = float(np.max(np.abs(response.angle[i])))
        rows.append(
            [
                *_frequency_cells(units, w),
                motion_value if torsional_ else float(units.amplitude_value(motion_value)),
                float(np.max(np.abs(response.torque[i]))),
                float(np.abs(response.stress[i, peak])) / 1e6,
                where,
            ]
            + [float(abs(response.link_torque[i, k])) for k in range(len(response.links))]
        )
    headers = [
        *_frequency_headers(units),
        motion_header,
        f"max |{load}| [{load_unit} 0-pk]",
        "max |stress| [MPa 0-pk]",
        "at x [m]",
    ] + [f"|{name}| [{load_unit} 0-pk]" for name in response.links]
    head = f"forced {response.kind} response (amplitudes; damping ratio {response.damping_ratio:g})"
    return head + "\n" + render_table(headers, rows)


def _run(args: argparse.Namespace, kind: str) -> None:
    model = as_train(args.model)
    analyse = torsional if kind == "torsional" else axial
    result = analyse(model, count=args.count)
    units = _units(args, result)
    args.shown_units = units  # the entry point's warnings in the tables' speed unit
    parts: dict[str, object] = {}  # the runs asked for besides, each its own document
    extra: list[str] = []
    if getattr(args, "interference", False):
        span = None
        if args.speeds:
            values = parse_speeds(args.speeds, args.rpm, model, option="--speeds")
            span = (float(values.min()), float(values.max()))
        diagram = interference_diagram(
            model, count=args.count, speeds=span, orders=_orders(args.orders)
        )
        parts["interference"] = diagram
        extra.append(_interference_table(diagram, units))
    if args.response:
        frequencies = parse_speeds(args.response, args.rpm, model, option="--response")
        torques = _torques(args.torque, kind)
        if not torques:
            raise RotorbeamError("--response needs at least one --torque X[:AMPLITUDE[:SHAFT]]")
        try:
            response = forced_response(
                model, frequencies, torques, damping_ratio=args.damping_ratio, kind=kind
            )
        except RotorbeamError as error:  # its speeds in the tables' unit, as the warnings
            raise RotorbeamError(units.in_text(str(_echo_torque(error, args.torque)))) from None
        parts["response"] = response
        extra.append(_response_table(response, units))

    def table() -> str:
        return "\n\n".join([_natural_table(result, model, units, kind), *extra])

    emit(args, document(result, parts), table)


def _natural_table(result: NaturalFrequencies, model: Train, units: DisplayUnits, kind: str) -> str:
    _, load, *_ = QUANTITIES[kind]
    rows = []
    for i, value in enumerate(result.frequency):
        peak = int(np.argmax(np.abs(result.load[i])))
        where = f"{result.x[peak]:.4g}"
        if len(result.names) > 1:
            where = f"shaft {result.shaft[peak]}, {where}"
        rows.append(
            [i + 1, *_frequency_cells(units, value), _nodes(result.shape[i], result.shaft), where]
        )
    headers = ["mode", *_frequency_headers(units), "nodes on shafts", f"max |{load}| at x [m]"]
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
        p.add_argument(
            "--response",
            metavar="FREQUENCIES",
            help="forced response at START:STOP:N or a,b,c excitation frequencies: rad/s "
            "(rpm with --rpm), or with a unit: '0:3000:31 rpm', '10:200:20 Hz'; to the "
            "--torque loads",
        )
        p.add_argument(
            "--torque",
            action="append",
            metavar="X[:AMPLITUDE[:SHAFT]]",
            help="a harmonic torque (force) at a station: x in m, amplitude in N m (N), "
            "each bare or with a unit ('505 mm:1.5 kN m:1'), shaft from 1; repeat for several",
        )
        p.add_argument(
            "--damping-ratio",
            type=float,
            default=0.0,
            help="uniform modal damping ratio of the response (a loss factor 2 zeta)",
        )
        if name == "torsional":
            p.add_argument(
                "--interference",
                action="store_true",
                help="the interference diagram: intersections and API 10 %% margins",
            )
            p.add_argument("--orders", help="more excitation orders: 3,6 or SHAFT:ORDER")
            p.add_argument(
                "--speeds",
                help="speed span of shaft 1, MIN:MAX:N: rad/s (--rpm: rpm), or with a unit: "
                "'0:1800:10 rpm'",
            )
        add_rpm(p)
        add_units(p)
        add_outputs(p)
