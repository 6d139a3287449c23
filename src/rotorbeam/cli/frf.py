"""``rotorbeam frf``, ``rotorbeam forced`` and ``rotorbeam static``: the frequency
response between two points at one spin speed, the response to the unbalance and the
model's ``[[forces]]`` over speed, and the static line on the supports."""

from __future__ import annotations

import argparse
import math

import numpy as np

from rotorbeam.analysis.forced import forced_response
from rotorbeam.analysis.frf import frequencies_from_text, frf
from rotorbeam.analysis.static import STANDARD_GRAVITY
from rotorbeam.analysis.static_line import static_line
from rotorbeam.cli.common import (
    display_units,
    emit,
    floats,
    load,
    parse_speed,
    parse_speeds,
    render_table,
)
from rotorbeam.cli.options import Subcommands, add_command, add_outputs, add_rpm, add_units


def _cmd_frf(args: argparse.Namespace) -> None:
    rotor = load(args)
    speed = parse_speed(args.speed, args.rpm)
    frequencies = frequencies_from_text(args.frequencies)
    if args.hz:
        frequencies = frequencies * 2.0 * math.pi
    outputs = [(x, args.output_kind) for x in args.output]
    result = frf(
        rotor,
        speed=speed,
        inputs=[(args.input, args.input_direction, args.input_kind)],
        outputs=outputs,
        frequencies=frequencies,
        quantity=args.quantity,
    )
    values = result.values[..., 0]  # (F, P, 2): the one input
    unit = result.unit(1, 1)

    def parts(p: int) -> dict[str, dict[str, list[float]]]:
        return {
            axis: {"real": floats(values[:, p, d].real), "imag": floats(values[:, p, d].imag)}
            for d, axis in enumerate("yz")
        }

    document = {
        "frequency": floats(result.frequency),
        "speed": speed,
        "input": {"x": args.input, "direction": args.input_direction, "kind": args.input_kind},
        args.quantity: parts(0),
        "outputs": [
            {"x": p.x, "kind": p.kind, args.quantity: parts(i)}
            for i, p in enumerate(result.outputs)
        ],
        "quantity": args.quantity,
        "units": {
            "frequency": "rad/s",
            "speed": "rad/s",
            "x": "m",
            args.quantity: unit,
        },
        "warnings": list(result.warnings),
    }
    for i, entry in enumerate(document["outputs"]):
        entry["unit"] = result.unit(i + 1, 1)

    units = display_units(args, rotor)

    def table() -> str:
        head = (
            f"{args.quantity} for a unit {args.input_kind} in {args.input_direction} at x = "
            f"{args.input:g} m, spin {units.speed_text(speed)}\n"
        )
        headers = [units.speed_label("frequency")]
        for i, p in enumerate(result.outputs):
            label = f"x={p.x:g}" + (" slope" if p.kind == "slope" else "")
            u = result.unit(i + 1, 1)
            headers += [f"|{axis}| {label} [{u}]" for axis in "yz"]
            headers += [units.phase_label(f"{axis} {label}") for axis in "yz"]
        rows = []
        for f, omega in enumerate(result.frequency):
            row = [float(units.speed_value(omega))]
            for p in range(len(result.outputs)):
                row += [float(abs(values[f, p, d])) for d in range(2)]
                row += [float(units.phase_value(np.angle(values[f, p, d]))) for d in range(2)]
            rows.append(row)
        return head + render_table(headers, rows)

    emit(args, document, table)


def _cmd_forced(args: argparse.Namespace) -> None:
    rotor = load(args)
    speeds = parse_speeds(args.speeds, args.rpm)
    result = forced_response(rotor, speeds, at=[args.at], unbalance=not args.no_unbalance)
    document = {
        "speed": floats(result.speed),
        "x": float(args.at),
        "components": [
            {
                "label": label,
                "frequency": floats(result.frequency[:, c]),
                "y": {
                    "real": floats(result.y[:, c, 0].real),
                    "imag": floats(result.y[:, c, 0].imag),
                },
                "z": {
                    "real": floats(result.z[:, c, 0].real),
                    "imag": floats(result.z[:, c, 0].imag),
                },
                "major": floats(result.major[:, c, 0]),
            }
            for c, label in enumerate(result.components)
        ],
        "amplitude": floats(result.amplitude[:, 0]),
        "units": {
            "speed": "rad/s",
            "x": "m",
            "frequency": "rad/s",
            "y": "m (phasor: w_y = Re(Y exp(j omega t)))",
            "z": "m",
            "major": "m (semi-major axis of the component's orbit, 0-peak)",
            "amplitude": "m (sum of the components' semi-major axes)",
        },
        "warnings": list(result.warnings),
    }
    units = display_units(args, rotor)

    def table() -> str:
        head = f"response to the unbalance and [[forces]] at x = {args.at:g} m\n"
        headers = units.speed_columns("speed")
        headers += [units.amplitude_label(f"{label} axis") for label in result.components]
        headers.append(units.amplitude_label("sum"))
        rows = [
            [
                *units.speed_cells(speed),
                *(float(units.amplitude_value(v)) for v in result.major[k, :, 0]),
                float(units.amplitude_value(result.amplitude[k, 0])),
            ]
            for k, speed in enumerate(result.speed)
        ]
        return head + render_table(headers, rows)

    emit(args, document, table)


def _cmd_static(args: argparse.Namespace) -> None:
    rotor = load(args)
    speed = parse_speed(args.speed, args.rpm)
    result = static_line(
        rotor, gravity=args.gravity, gravity_direction=args.gravity_direction, speed=speed
    )
    document = {
        "x": floats(result.x),
        "side": [int(v) for v in result.side],
        "deflection": {a: floats(result.deflection[:, i]) for i, a in enumerate("yz")},
        "slope": {a: floats(result.slope[:, i]) for i, a in enumerate("yz")},
        "shear": {a: floats(result.shear[:, i]) for i, a in enumerate("yz")},
        "moment": {a: floats(result.moment[:, i]) for i, a in enumerate("yz")},
        "stress": floats(result.stress),
        "bearings": [
            {
                "number": i + 1,
                "x": float(result.bearing_x[i]),
                "reaction": {a: float(result.reaction[i, k]) for k, a in enumerate("yz")},
                "load": float(result.bearing_load[i]),
                "deflection": {
                    a: float(result.bearing_deflection[i, k]) for k, a in enumerate("yz")
                },
            }
            for i in range(result.bearing_x.size)
        ],
        "max_deflection": result.max_deflection,
        "max_stress": result.max_stress,
        "gravity": {a: float(result.gravity[i]) for i, a in enumerate("yz")},
        "units": {
            "x": "m",
            "deflection": "m",
            "slope": "rad",
            "shear": "N",
            "moment": "N m",
            "stress": "Pa",
            "reaction": "N (force of the bearing on the shaft)",
            "load": "N",
            "max_deflection": "m",
            "max_stress": "Pa",
            "gravity": "m/s^2",
        },
        "warnings": [],
    }

    def table() -> str:
        g = result.gravity
        head = (
            f"static line under gravity ({g[0]:.6g}, {g[1]:.6g}) m/s^2 (y, z); bearings at "
            f"spin {speed:.6g} rad/s\n"
        )
        headers = ["bearing", "x [m]", "R_y [N]", "R_z [N]", "load [N]", "w_y [m]", "w_z [m]"]
        rows = [
            [
                i + 1,
                float(result.bearing_x[i]),
                float(result.reaction[i, 0]),
                float(result.reaction[i, 1]),
                float(result.bearing_load[i]),
                float(result.bearing_deflection[i, 0]),
                float(result.bearing_deflection[i, 1]),
            ]
            for i in range(result.bearing_x.size)
        ]
        tail = (
            f"\nlargest deflection {result.max_deflection:.6g} m, largest bending stress "
            f"{result.max_stress / 1e6:.6g} MPa; load resultant {result.load[2]:.6g} N"
        )
        return head + render_table(headers, rows) + tail

    emit(args, document, table)


def register(sub: Subcommands) -> None:
    """``frf``, ``forced`` and ``static``."""
    p = add_command(sub, "frf", _cmd_frf, "frequency response between two points at one spin speed")
    p.add_argument("--speed", default="0", help="spin speed (rad/s; default 0)")
    p.add_argument("--input", required=True, type=float, help="input position, m")
    p.add_argument("--input-direction", choices=["y", "z"], default="y")
    p.add_argument("--input-kind", choices=["force", "moment"], default="force")
    p.add_argument(
        "--output",
        required=True,
        type=float,
        action="append",
        help="output position, m (repeat for several)",
    )
    p.add_argument("--output-kind", choices=["displacement", "slope"], default="displacement")
    p.add_argument(
        "--frequencies",
        required=True,
        help="excitation frequencies: F1,F2,... or START:STOP:N (rad/s; --hz for Hz)",
    )
    p.add_argument("--hz", action="store_true", help="--frequencies are in Hz")
    p.add_argument(
        "--quantity", choices=["receptance", "mobility", "accelerance"], default="receptance"
    )
    add_rpm(p)
    add_units(p)
    add_outputs(p)

    p = add_command(
        sub, "forced", _cmd_forced, "response to the unbalance and the [[forces]] over speed"
    )
    p.add_argument("--speeds", required=True, help="START:STOP:N or a,b,c (rad/s)")
    p.add_argument("--at", required=True, type=float, help="axial position, m")
    p.add_argument("--no-unbalance", action="store_true", help="the [[forces]] alone")
    add_rpm(p)
    add_units(p)
    add_outputs(p)

    p = add_command(sub, "static", _cmd_static, "static line and bearing reactions under gravity")
    p.add_argument(
        "--gravity", type=float, default=STANDARD_GRAVITY, help="m/s^2 (default 9.80665)"
    )
    p.add_argument(
        "--gravity-direction",
        default="-z",
        choices=["-z", "+z", "-y", "+y"],
        help="default -z (write --gravity-direction=-y for a minus sign)",
    )
    p.add_argument("--speed", default="0", help="spin speed for tabulated bearings (rad/s)")
    add_rpm(p)
    add_outputs(p)
