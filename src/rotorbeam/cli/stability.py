"""``rotorbeam stability``: API 617 Level I stability, the log dec against the
cross-coupling Q."""

from __future__ import annotations

import argparse

from rotorbeam.analysis.stability import level1_stability
from rotorbeam.cli.common import (
    ProgressLine,
    display_units,
    emit,
    load_machine,
    parse_lengths,
    parse_speed,
    quantity_option,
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
from rotorbeam.results import document
from rotorbeam.units import STIFFNESS


def _cmd_stability(args: argparse.Namespace) -> None:
    model, _ = load_machine(args)
    rotor = model.rotor
    # Without --speed and --at: the [machine] table's MCS and stages (the library's
    # defaults, as rb.level1_stability(rotor) reads them); Q_0 needs no --q-max.
    speed = None if args.speed is None else parse_speed(args.speed, args.rpm, model)
    at = None if args.at is None else parse_lengths(args.at, "--at")
    with ProgressLine(args, "Level I stability") as line:
        result = level1_stability(
            rotor,
            speed=speed,
            at=at,
            q_max=args.q_max,
            points=args.points,
            solver=args.solver,
            progress=line,
        )
    units = display_units(args, model.options)

    def table() -> str:
        body = [
            [float(q), float(d), float(units.speed_value(f))]
            for q, d, f in zip(result.q, result.log_dec, result.frequency, strict=True)
        ]
        head = (
            f"Level I stability at {units.speed_text(result.speed)}, cross-coupling at x = "
            f"{', '.join(f'{v:g}' for v in result.x)} m\n"
        )
        there = float(units.speed_value(result.frequency_at_q_0))
        tail = f"\nQ_0 = {result.q_0:.6g} N/m, frequency there {there:.6g} {units.speed}"
        if result.q_a is not None:
            tail += (
                f"\nQ_A = {result.q_a:.6g} N/m: Q_0/Q_A = {result.ratio:.4g} "
                f"({result.status['Q_0/Q_A']}), log dec at Q_A = {result.log_dec_at_q_a:.4g} "
                f"({result.status['delta_A']})"
            )
        headers = ["Q [N/m]", "log dec [-]", units.speed_label("frequency")]
        return head + render_table(headers, body) + tail

    emit(args, document(result), table)


def register(sub: Subcommands) -> None:
    """``stability``."""
    p = add_command(
        sub, "stability", _cmd_stability, "API 617 Level I stability: log dec against Q"
    )
    p.add_argument(
        "--speed",
        default=None,
        help="spin speed (rad/s, or '9000 rpm'); default: the [machine] mcs",
    )
    p.add_argument(
        "--at",
        default=None,
        help="position(s) of the cross-coupling, m (a,b,..); default: the [machine] stages",
    )
    p.add_argument(
        "--q-max",
        type=quantity_option("--q-max", STIFFNESS),
        default=None,
        help="end of the sweep, N/m ('50 kN/mm'); default 10 Q_A, or where Q_0 is found",
    )
    p.add_argument("--points", type=int, default=21, help="values of Q in the sweep")
    add_gyro(p)
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_quiet(p)
    add_outputs(p)
