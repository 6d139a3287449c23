"""``rotorbeam critical-speeds``, ``peaks`` and ``ucs``: the critical speeds, the
resonance peaks of the unbalance response, and the undamped critical speed map."""

from __future__ import annotations

import argparse

import numpy as np

from rotorbeam.analysis.campbell import CRITICALLY_DAMPED_LOG_DEC
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.peaks import resonance_peaks
from rotorbeam.analysis.ucs import critical_speed_map
from rotorbeam.cli.common import (
    ProgressLine,
    display_units,
    emit,
    length_option,
    load,
    load_machine,
    parse_log_range,
    parse_speed,
    parse_speeds,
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


def _cmd_critical_speeds(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    limit = None if args.max is None else parse_speed(args.max, args.rpm, model, option="--max")
    count = None if limit is not None else args.count
    result = critical_speeds(
        rotor, count=count, max_speed=limit, method=args.method, at=args.at, solver=args.solver
    )
    units = display_units(args, model.options)

    # Beyond the model's speed range a critical speed is listed, marked (as in the
    # report's table): its supports there may be a table's held end row.
    top = None if model.options.speed_range is None else model.options.speed_range[1]

    def table() -> str:
        rows = []
        beyond = False
        for name in ("forward", "backward"):
            speeds = result.direction(name)
            decs = result.log_dec(name)
            for k, speed in enumerate(speeds):
                row = [name, k + 1, *units.speed_cells(speed)]
                if decs is not None:
                    # API 684: AF ~ pi / log dec < 2.5 needs no separation margin.
                    damped = decs[k] > CRITICALLY_DAMPED_LOG_DEC
                    row += [float(decs[k]), "critically damped" if damped else ""]
                outside = top is not None and speed > top
                beyond |= outside
                rows.append(row + ["beyond" if outside else ""])
        headers = ["direction", "mode", *units.speed_columns("speed")]
        if result.forward_log_dec is not None:
            headers += ["log dec [-]", "API 684"]
        gyro = "included" if result.shaft_gyroscopic else "neglected"
        head = f"critical speeds ({result.method}; shaft gyroscopic moment {gyro})\n"
        if top is None or not beyond:
            return head + render_table(headers, [row[:-1] for row in rows])
        foot = f"\nbeyond: above the model's [analysis] speed range (to {units.speed_text(top)})"
        return head + render_table([*headers, "speed range"], rows) + foot

    emit(args, document(result), table)


def _cmd_peaks(args: argparse.Namespace) -> None:
    model, _ = load_machine(args)
    rotor = model.rotor
    speeds = None if args.speeds is None else parse_speeds(args.speeds, args.rpm, model)
    result = resonance_peaks(
        rotor,
        at=args.at,
        speeds=speeds,
        count=args.count,
        solver=args.solver,
        speed_range=model.options.speed_range,
    )
    units = display_units(args, model.options)

    def table() -> str:
        body = [
            [
                k + 1,
                *units.speed_cells(float(speed)),
                float(units.amplitude_value(float(amplitude))),
                *(
                    ["-", "-"]
                    if not np.all(np.isfinite(half))
                    else [float(units.speed_value(float(h))) for h in half]
                ),
                "-" if not np.isfinite(af) else float(af),
            ]
            for k, (speed, amplitude, half, af) in enumerate(
                zip(
                    result.speed,
                    result.amplitude,
                    np.asarray(result.half_power, dtype=float).reshape(-1, 2),
                    result.amplification_factor,
                    strict=True,
                )
            )
        ]
        head = f"resonance peaks of the unbalance response at x = {result.x:g} m\n"
        if not body:
            # (The warnings say why: too damped, a node there, the sweep's edge.)
            return head + "none: the response has no resonance peak there (see the warnings)"
        return head + render_table(
            [
                "peak",
                *units.speed_columns("speed"),
                units.amplitude_label("amplitude"),
                units.speed_label("N1"),
                units.speed_label("N2"),
                "AF [-]",
            ],
            body,
        )

    emit(args, document(result), table)


def _cmd_ucs(args: argparse.Namespace) -> None:
    model, _ = load_machine(args)
    rotor = model.rotor
    stiffness = parse_log_range(args.stiffness, "--stiffness", STIFFNESS)
    with ProgressLine(args, "critical speed map") as line:
        result = critical_speed_map(
            rotor, stiffness, count=args.count, solver=args.solver, progress=line
        )
    units = display_units(args, model.options)

    def table() -> str:
        headers = ["k [N/m]"] + [units.speed_label(f"mode {i + 1}") for i in range(args.count)]
        body = [
            [float(k), *map(float, units.speed_value(row))]
            for k, row in zip(result.stiffness, result.forward, strict=True)
        ]
        text = "undamped critical speed map (forward)\n" + render_table(headers, body)
        if result.intersections:
            text += "\n\nintersections with the bearings' stiffness\n" + render_table(
                ["mode", "bearing", "axis", *units.speed_columns("speed"), "k [N/m]"],
                [
                    [c.mode, c.bearing, c.axis, *units.speed_cells(c.speed), c.stiffness]
                    for c in result.intersections
                ],
            )
        return text

    emit(args, document(result), table)


def register(sub: Subcommands) -> None:
    """``critical-speeds``, ``peaks`` and ``ucs``."""
    p = add_command(
        sub, "critical-speeds", _cmd_critical_speeds, "forward and backward critical speeds"
    )
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    p.add_argument(
        "--max", default=None, help="all up to this speed instead ('12000 rpm', or rad/s)"
    )
    p.add_argument(
        "--method",
        choices=["auto", "undamped", "damped", "peak", "min-delta"],
        default="auto",
        help="damped rotors: rigorous (damped), response peak, or min |Delta|",
    )
    p.add_argument(
        "--at", type=length_option("--at"), default=None, help="position of the peak reading, m"
    )
    add_gyro(p)
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_outputs(p)

    p = add_command(
        sub, "peaks", _cmd_peaks, "resonance peaks, half-power speeds and amplification factors"
    )
    p.add_argument(
        "--at", required=True, type=length_option("--at"), help="axial position, m ('505 mm')"
    )
    p.add_argument(
        "--speeds",
        default=None,
        help="sweep START:STOP:N or a,b,c: rad/s, or with a unit: '0:13000:14 rpm'",
    )
    p.add_argument("--count", type=int, default=4, help="damped critical speeds seeding it")
    add_gyro(p)
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_outputs(p)

    p = add_command(sub, "ucs", _cmd_ucs, "undamped critical speed map against support stiffness")
    p.add_argument(
        "--stiffness",
        default="1e5:1e10:11",
        help="START:STOP:N log-spaced or a,b,c: N/m, or with a unit: '1e5:1e10:11 N/m', "
        "'0.1:1e4:11 kN/mm'",
    )
    p.add_argument("--count", type=int, default=4, help="forward critical speeds per stiffness")
    add_gyro(p)
    add_solver(p)
    add_units(p)
    add_quiet(p)
    add_outputs(p)
