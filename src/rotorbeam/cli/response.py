"""``rotorbeam response`` and ``rotorbeam stress``: the unbalance response at one
position over speed, and the stresses along the shaft at one speed."""

from __future__ import annotations

import argparse

import numpy as np

from rotorbeam.analysis.response import unbalance_response
from rotorbeam.analysis.stress import shaft_stresses
from rotorbeam.cli.common import (
    display_units,
    emit,
    length_option,
    load,
    model_speeds,
    parse_speed,
    render_table,
)
from rotorbeam.cli.options import (
    Subcommands,
    add_command,
    add_outputs,
    add_rpm,
    add_solver,
    add_units,
)
from rotorbeam.results import document
from rotorbeam.results.shaft import WHIRL_NAMES


def _cmd_response(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speeds = model_speeds(args.speeds, args.rpm, model)
    result = unbalance_response(
        rotor, speeds, at=[args.at], direction=args.direction, solver=args.solver
    )
    amplitude, phase = result.amplitude[:, 0], result.phase[:, 0]
    units = display_units(args, model.options)

    def table() -> str:
        head = f"unbalance response ({args.direction} whirl) at x = {args.at:g} m\n"
        a_ = units.amplitude_value
        if rotor.isotropic:
            rows = [
                [*units.speed_cells(s), float(a_(a)), float(units.phase_value(p))]
                for s, a, p in zip(result.speed, amplitude, phase, strict=True)
            ]
            headers = units.speed_columns("speed") + [
                units.amplitude_label("|W|"),
                units.phase_label("phase"),
            ]
            return head + render_table(headers, rows)
        # Anisotropic supports: the orbit is an ellipse (semi-axes; pk-pk: the axes).
        ellipse_rows = [
            [*units.speed_cells(s), *(float(a_(v)) for v in (a, b, f, k)), str(w)]
            for s, a, b, f, k, w in zip(
                result.speed,
                result.major[:, 0],
                result.minor[:, 0],
                result.forward_amplitude[:, 0],
                result.backward_amplitude[:, 0],
                WHIRL_NAMES[result.whirl[:, 0]],
                strict=True,
            )
        ]
        headers = units.speed_columns("speed") + [
            units.amplitude_label(name) for name in ("major", "minor", "|A|", "|B|")
        ]
        head += "orbit axes; |A|, |B|: forward and backward circular components\n"
        return head + render_table(headers + ["whirl"], ellipse_rows)

    emit(args, document(result, select={"position": 0}), table)


def _cmd_stress(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speed = parse_speed(args.speed, args.rpm, model)
    result = shaft_stresses(rotor, speed, direction=args.direction, solver=args.solver)
    units = display_units(args, model.options)

    def table() -> str:
        step = max(1, len(result.x) // 40)
        keep = sorted(set(range(0, len(result.x), step)) | {int(np.argmax(result.reduced))})
        rows = [
            [
                float(result.x[i]),
                float(units.amplitude_value(result.deflection[i])),
                float(result.moment[i]),
                float(result.shear[i]),
                float(result.sigma[i] / 1e6),
                float(result.tau[i] / 1e6),
                float(result.reduced[i] / 1e6),
            ]
            for i in keep
        ]
        head = (
            f"stress amplitudes along the shaft at {units.speed_text(result.speed)}, "
            f"{args.direction} whirl\n"
        )
        tail = (
            f"\nmaximum reduced stress {result.max_reduced / 1e6:.6g} MPa at x = "
            f"{result.x_max:.6g} m"
        )
        headers = ["x [m]", units.amplitude_label("|W|"), "|M| [N m]", "|Q| [N]"]
        headers += ["sigma [MPa]", "tau [MPa]"]
        return head + render_table(headers + ["reduced [MPa]"], rows) + tail

    emit(args, document(result), table)


def register(sub: Subcommands) -> None:
    """``response`` and ``stress``."""
    p = add_command(
        sub, "response", _cmd_response, "synchronous unbalance response at one position"
    )
    p.add_argument(
        "--speeds",
        default=None,
        help="START:STOP:N or a,b,c: rad/s, or with a unit: '0:13000:14 rpm' (default: "
        "the model's [analysis] speed_range, its speed_points speeds)",
    )
    p.add_argument(
        "--at", required=True, type=length_option("--at"), help="axial position, m ('505 mm')"
    )
    p.add_argument("--direction", choices=["forward", "backward"], default="forward")
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_outputs(p)

    p = add_command(sub, "stress", _cmd_stress, "stress amplitudes along the shaft at one speed")
    p.add_argument("--speed", required=True, help="spin speed: rad/s, or with a unit: '9000 rpm'")
    p.add_argument("--direction", choices=["forward", "backward"], default="forward")
    add_rpm(p)
    add_solver(p)
    add_units(p)
    add_outputs(p)
