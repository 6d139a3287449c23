"""``rotorbeam whirl``, ``campbell`` and ``modes``: the whirl roots at one speed, the
Campbell diagram over a speed range, and the mode shapes at the critical speeds."""

from __future__ import annotations

import argparse
import math

import numpy as np

from rotorbeam.analysis.campbell import branch_counts_note, campbell, critically_damped_text
from rotorbeam.analysis.modes import critical_mode_shapes
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.cli.common import (
    DIAGRAM_SPEEDS,
    ProgressLine,
    display_units,
    emit,
    load,
    model_speeds,
    parse_speed,
    render_table,
)
from rotorbeam.cli.options import (
    Subcommands,
    add_command,
    add_gyro,
    add_outputs,
    add_quiet,
    add_rpm,
    add_solver,
    add_units,
)
from rotorbeam.display import DisplayUnits
from rotorbeam.results import document, documents


def _frequency_headers(units: DisplayUnits) -> list[str]:
    """Whirl frequency columns: the chosen unit, and Hz beside rad/s as before."""
    headers = [units.speed_label("frequency")]
    return headers + ["frequency [Hz]"] if units.speed == "rad/s" else headers


def _frequency_cells(units: DisplayUnits, value: float) -> list[float]:
    cells = [float(units.speed_value(value))]
    return cells + [float(value / (2 * math.pi))] if units.speed == "rad/s" else cells


def _cmd_whirl(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speed = parse_speed(args.speed, args.rpm, model)
    whirl = whirl_frequencies(rotor, speed, count=args.count, solver=args.solver)
    units = display_units(args, model.options)

    def table() -> str:
        rows = []
        for name in ("forward", "backward", "mixed", "planar"):
            roots = getattr(whirl, name)
            for k in range(roots.eigenvalue.size):
                rows.append(
                    [
                        name,
                        k + 1,
                        *_frequency_cells(units, roots.frequency[k]),
                        float(roots.log_dec[k]),
                        float(roots.damping_ratio[k]),
                    ]
                )
        head = f"whirl at spin {units.speed_text(speed)}\n"
        headers = ["direction", "mode", *_frequency_headers(units), "log dec [-]"]
        body = render_table(headers + ["damping ratio [-]"], rows)
        if whirl.overdamped_decay_rate.size:
            rates = ", ".join(f"{v:.6g}" for v in whirl.overdamped_decay_rate)
            body += f"\noverdamped (non-oscillating) roots, Re s [1/s] (< 0: they decay): {rates}"
        return head + body

    emit(args, document(whirl), table)


def _cmd_campbell(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speeds = model_speeds(args.speeds, args.rpm, model, points=DIAGRAM_SPEEDS)
    with ProgressLine(args, "Campbell diagram") as line:
        result = campbell(rotor, speeds, count=args.count, solver=args.solver, progress=line)
    units = display_units(args, model.options)
    note = branch_counts_note(result, args.count)

    def table() -> str:
        labels = list(result.data_spec().coords["label"].values)
        headers = [units.speed_label("speed")] + [units.speed_label(label) for label in labels]
        rows = [
            [float(units.speed_value(result.speed[k]))]
            + [float(v) for v in units.speed_value(result.frequency[k])]
            for k in range(result.speed.size)
        ]
        crossings = "\n".join(
            f"  branch {labels[c.branch]}: critical speed {units.speed_text(c.speed)}, "
            f"log dec {c.log_dec:.4g}"
            + (f"; {critically_damped_text(c.log_dec)}" if c.critically_damped else "")
            for c in result.crossings
        )
        return (
            "Campbell diagram: damped natural frequencies (F forward, B backward)\n"
            + render_table(headers, rows)
            + "\ncrossings with the 1X line:\n"
            + (crossings or "  none in this speed range")
            + ("" if note is None else f"\nnote: {note}")
        )

    emit(args, document(result, {"notes": [] if note is None else [note]}), table)


def _cmd_modes(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    shapes = critical_mode_shapes(rotor, count=args.count, method=args.method)
    units = display_units(args, model.options)

    def table() -> str:
        rows = []
        for m in shapes:
            nodes = np.flatnonzero(np.diff(np.sign(m.W.real)) != 0)
            rows.append(
                [
                    m.direction,
                    *units.speed_cells(m.speed),
                    m.log_dec,
                    len(nodes),
                    float(m.x[int(np.argmax(np.abs(m.W)))]),
                ]
            )
        headers = ["direction", *units.speed_columns("speed"), "log dec [-]", "nodes [-]"]
        return "mode shapes at the critical speeds\n" + render_table(
            headers + ["max |W| at [m]"], rows
        )

    emit(args, documents("modes", shapes, {"method": args.method}), table)


def register(sub: Subcommands) -> None:
    """``whirl``, ``campbell`` and ``modes``."""
    p = add_command(
        sub, "whirl", _cmd_whirl, "whirl frequencies and log decrements at one spin speed"
    )
    p.add_argument("--speed", required=True, help="spin speed: rad/s, or with a unit: '9000 rpm'")
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    add_gyro(p)
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_outputs(p)

    p = add_command(sub, "campbell", _cmd_campbell, "Campbell diagram data over a speed range")
    p.add_argument(
        "--speeds",
        default=None,
        help="START:STOP:N or a,b,c: rad/s, or with a unit: '0:13000:14 rpm' (default: "
        "the model's [analysis] speed_range, 50 speeds)",
    )
    p.add_argument("--count", type=int, default=4, help="branches of each direction")
    add_gyro(p)
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_quiet(p)
    add_outputs(p)

    p = add_command(sub, "modes", _cmd_modes, "mode shapes at the critical speeds")
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    p.add_argument("--method", choices=["svd", "natanson"], default="svd")
    add_gyro(p)
    add_units(p)
    add_outputs(p)
