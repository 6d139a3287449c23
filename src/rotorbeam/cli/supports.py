"""``rotorbeam pedestals`` and ``rotorbeam sensitivity``: supports that move
(docs/supports.md): the pedestals' unbalance response over speed, and a magnetic
bearing's sensitivity function with its ISO 14839-3 zone."""

from __future__ import annotations

import argparse

import numpy as np

from rotorbeam.analysis.magnetic import sensitivity
from rotorbeam.analysis.pedestals import pedestal_response
from rotorbeam.cli.common import (
    display_units,
    emit,
    load,
    model_speeds,
    parse_speed,
    parse_speeds,
    render_table,
)
from rotorbeam.cli.options import Subcommands, add_command, add_outputs, add_rpm, add_units
from rotorbeam.results import document


def _cmd_pedestals(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speeds = model_speeds(args.speeds, args.rpm, model)
    result = pedestal_response(rotor, speeds)
    units = display_units(args, model.options)

    def table() -> str:
        a_ = units.amplitude_value
        parts = []
        for column, number in enumerate(result.bearing):
            rows = [
                [
                    *units.speed_cells(s),
                    float(a_(result.major[i, column])),
                    float(a_(result.minor[i, column])),
                    float(a_(abs(result.y[i, column]))),
                    float(a_(abs(result.z[i, column]))),
                    float(
                        a_(
                            abs(result.shaft_forward[i, column])
                            + abs(result.shaft_backward[i, column])
                        )
                    ),
                ]
                for i, s in enumerate(result.speed)
            ]
            headers = units.speed_columns("speed") + [
                units.amplitude_label(name)
                for name in ("major", "minor", "|Y|", "|Z|", "shaft major")
            ]
            axes = (
                "semi-major and semi-minor axes"
                if units.measure == "0-pk"
                else "major and minor axes"
            )
            name = rotor.bearings[int(number) - 1].name
            named = f" ({name})" if name else ""
            head = (
                f"pedestal of bearing {number}{named} at x = {result.x[column]:g} m: unbalance "
                f"response (orbit {axes}; Y horizontal, Z vertical)\n"
            )
            parts.append(head + render_table(headers, rows))
        return "\n\n".join(parts)

    emit(args, document(result), table)


def _cmd_sensitivity(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    frequencies = parse_speeds(
        args.frequencies, args.rpm, model, option="--frequencies", hz=args.hz
    )
    speed = parse_speed(args.speed, args.rpm, model) if args.speed is not None else 0.0
    result = sensitivity(rotor, args.bearing, frequencies, speed=speed)
    units = display_units(args, model.options)

    def table() -> str:
        step = max(1, result.frequency.size // 30)
        keep = sorted(
            set(range(0, result.frequency.size, step)) | {int(np.argmax(np.abs(result.S)))}
        )
        hz = units.speed == "rad/s"  # Hz beside rad/s, as the whirl frequencies
        rows = [
            [
                float(units.speed_value(result.frequency[i])),
                *([float(result.frequency[i] / (2 * np.pi))] if hz else []),
                float(abs(result.S[i])),
                float(20 * np.log10(abs(result.S[i]))),
            ]
            for i in keep
        ]
        head = (
            f"sensitivity function of magnetic bearing {result.bearing} at spin "
            f"{units.speed_text(result.speed)}\n"
        )
        peak = f"{float(units.speed_value(result.peak_frequency)):.6g} {units.speed}"
        tail = (
            f"\npeak |S| = {result.peak:.4g} ({result.peak_db:.3g} dB) at {peak}: "
            f"ISO 14839-3 zone {result.zone}"
        )
        headers = [units.speed_label("frequency"), *(["frequency [Hz]"] if hz else [])]
        return head + render_table([*headers, "|S| [-]", "|S| [dB]"], rows) + tail

    emit(args, document(result), table)


def register(sub: Subcommands) -> None:
    """``pedestals`` and ``sensitivity``."""
    p = add_command(
        sub, "pedestals", _cmd_pedestals, "unbalance response of the pedestals under the bearings"
    )
    p.add_argument(
        "--speeds",
        default=None,
        help="START:STOP:N or a,b,c: rad/s, or with a unit: '0:13000:14 rpm' (default: "
        "the model's [analysis] speed_range, its speed_points speeds)",
    )
    add_rpm(p)
    add_units(p)
    add_outputs(p)

    p = add_command(
        sub,
        "sensitivity",
        _cmd_sensitivity,
        "a magnetic bearing's sensitivity function and its ISO 14839-3 zone",
    )
    p.add_argument("--bearing", required=True, type=int, help="the magnetic bearing's number")
    p.add_argument(
        "--frequencies",
        required=True,
        help="START:STOP:N or a,b,c: rad/s (--hz: Hz), or with a unit: '10:2000:50 Hz'",
    )
    p.add_argument("--hz", action="store_true", help="bare --frequencies are in Hz")
    p.add_argument(
        "--speed", default=None, help="spin speed: rad/s, or with a unit: '9000 rpm' (default 0)"
    )
    add_rpm(p)
    add_units(p)
    add_outputs(p)
