"""``rotorbeam frf``, ``rotorbeam forced`` and ``rotorbeam static``: the frequency
response between two points at one spin speed, the response to the unbalance and the
model's ``[[forces]]`` over speed, and the static line on the supports."""

from __future__ import annotations

import argparse
import re

import numpy as np

from rotorbeam.analysis.forced import forced_response
from rotorbeam.analysis.frf import check_frequencies, frf
from rotorbeam.analysis.static import STANDARD_GRAVITY
from rotorbeam.analysis.static_line import reading_speed, static_line
from rotorbeam.cli.common import (
    ACCELERATION,
    display_units,
    emit,
    length_text,
    length_value,
    load,
    model_speeds,
    parse_length,
    parse_quantity,
    parse_speed,
    parse_speeds,
    render_table,
)
from rotorbeam.cli.options import Subcommands, add_command, add_outputs, add_rpm, add_units
from rotorbeam.display import AMPLITUDE_UNITS, DisplayUnits
from rotorbeam.errors import RotorbeamError
from rotorbeam.results import document


def _shown_unit(units: DisplayUnits, si_unit: str) -> tuple[str, float]:
    """An FRF entry's unit for people and the factor from SI to it: a displacement
    output in the display length unit (``um/N``; a transfer ratio, no 0-pk/pk-pk),
    a slope output in rad as SI."""
    if re.match(r"m(?![a-z])", si_unit) and units.amplitude != "m":
        return units.amplitude + si_unit[1:], 1.0 / AMPLITUDE_UNITS[units.amplitude]
    return si_unit, 1.0


def _frequencies(args: argparse.Namespace, model) -> np.ndarray:
    """``--frequencies`` (rad/s; bare numbers in Hz with ``--hz``; unit strings)."""
    values = parse_speeds(args.frequencies, False, model, option="--frequencies", hz=args.hz)
    try:
        return check_frequencies(values, "--frequencies")
    except RotorbeamError:
        raise RotorbeamError(
            f"--frequencies {args.frequencies!r}: excitation frequencies must be finite and "
            ">= 0 (START:STOP:N or a,b,c; bare rad/s, Hz with --hz, or with a unit: "
            "'0:200:101 Hz')"
        ) from None


def _frequency_headers(units: DisplayUnits) -> list[str]:
    """Excitation frequency columns: the chosen unit, and Hz beside rad/s."""
    headers = [units.speed_label("frequency")]
    return headers + ["frequency [Hz]"] if units.speed == "rad/s" else headers


def _frequency_cells(units: DisplayUnits, value: float) -> list[float]:
    cells = [float(units.speed_value(value))]
    return cells + [float(value / (2 * np.pi))] if units.speed == "rad/s" else cells


def _phase(units: DisplayUnits, value: complex) -> float:
    """The phase of a phasor in the display unit; 0 for a real one (no round-off
    noise such as 3.9e-14 deg on a static receptance)."""
    if abs(value.imag) <= 1e-12 * abs(value):
        return 0.0 if value.real >= 0 else float(units.phase_value(np.pi))
    return float(units.phase_value(np.angle(value)))


def _cmd_frf(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speed = parse_speed(args.speed, args.rpm, model)
    frequencies = _frequencies(args, model)
    x_in = parse_length(args.input, "--input", rotor)
    outputs = [(parse_length(x, "--output", rotor), args.output_kind) for x in args.output]
    result = frf(
        rotor,
        speed=speed,
        inputs=[(x_in, args.input_direction, args.input_kind)],
        outputs=outputs,
        frequencies=frequencies,
        quantity=args.quantity,
    )
    values = result.values[..., 0]  # (F, P, 2): the one input
    units = display_units(args, model.options)

    def table() -> str:
        head = (
            f"{args.quantity} for a unit {args.input_kind} in {args.input_direction} at x = "
            f"{x_in:g} m, spin {units.speed_text(speed)}\n"
        )
        headers = _frequency_headers(units)
        shown = [_shown_unit(units, result.unit(i + 1, 1)) for i in range(len(result.outputs))]
        for i, p in enumerate(result.outputs):
            label = f"x={p.x:g}" + (" slope" if p.kind == "slope" else "")
            headers += [f"|{axis}| {label} [{shown[i][0]}]" for axis in "yz"]
            headers += [units.phase_label(f"{axis} {label}") for axis in "yz"]
        rows = []
        for f, omega in enumerate(result.frequency):
            row = _frequency_cells(units, omega)
            for j in range(len(result.outputs)):
                row += [float(abs(values[f, j, d]) * shown[j][1]) for d in range(2)]
                row += [_phase(units, values[f, j, d]) for d in range(2)]
            rows.append(row)
        return head + render_table(headers, rows)

    emit(args, document(result, select={"input": 0}), table)


def _cmd_forced(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speeds = model_speeds(args.speeds, args.rpm, model)
    at = parse_length(args.at, "--at", rotor)
    result = forced_response(rotor, speeds, at=[at], unbalance=not args.no_unbalance)
    units = display_units(args, model.options)

    def table() -> str:
        head = (
            f"response to the unbalance and [[forces]] at x = {at:g} m (each component's "
            f"orbit: its {units.major_name}; sum: their sum)\n"
        )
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

    emit(args, document(result, select={"position": 0}), table)


def _bearing_name(rotor, index: int) -> str:
    """The name of bearing ``index + 1`` (the static line's are the model's, in order)."""
    return rotor.bearings[index].name or "-"


def _clean(value: float, scale: float) -> float:
    """A reaction, with round-off (below 1e-12 of the bearing's load) shown as 0."""
    return 0.0 if abs(value) <= 1e-12 * abs(scale) else float(value)


def _cmd_static(args: argparse.Namespace) -> None:
    model = load(args)
    rotor = model.rotor
    speed = (
        reading_speed(model.options.operating_range)
        if args.speed is None
        else parse_speed(args.speed, args.rpm, model)
    )
    gravity = parse_quantity(args.gravity, "--gravity", ACCELERATION, minimum=0.0)
    result = static_line(
        rotor, gravity=gravity, gravity_direction=args.gravity_direction, speed=speed
    )
    units = display_units(args, model.options)

    def table() -> str:
        g = result.gravity
        head = (
            f"static line under gravity ({g[0]:.6g}, {g[1]:.6g}) m/s^2 (y, z); bearings at "
            f"spin {units.speed_text(speed)}\n"
        )
        # A static deflection is a displacement, not a vibration amplitude: no 0-pk/pk-pk.
        length = units.amplitude
        headers = ["bearing", "name", "x [m]", "R_y [N]", "R_z [N]", "load [N]"]
        headers += [f"w_y [{length}]", f"w_z [{length}]"]
        rows = [
            [
                i + 1,
                _bearing_name(rotor, i),
                float(result.bearing_x[i]),
                _clean(result.reaction[i, 0], result.bearing_load[i]),
                _clean(result.reaction[i, 1], result.bearing_load[i]),
                float(result.bearing_load[i]),
                *(float(v) for v in length_value(units, result.bearing_deflection[i])),
            ]
            for i in range(result.bearing_x.size)
        ]
        tail = (
            f"\nlargest deflection {length_text(units, result.max_deflection)}, largest "
            f"bending stress {result.max_stress / 1e6:.6g} MPa; load resultant "
            f"{result.load[2]:.6g} N"
        )
        return head + render_table(headers, rows) + tail

    emit(args, document(result), table)


def register(sub: Subcommands) -> None:
    """``frf``, ``forced`` and ``static``."""
    p = add_command(sub, "frf", _cmd_frf, "frequency response between two points at one spin speed")
    p.add_argument(
        "--speed", default="0", help="spin speed: rad/s, or with a unit: '9000 rpm' (default 0)"
    )
    p.add_argument("--input", required=True, help="input position: m, or with a unit: '505 mm'")
    p.add_argument("--input-direction", choices=["y", "z"], default="y")
    p.add_argument("--input-kind", choices=["force", "moment"], default="force")
    p.add_argument(
        "--output",
        required=True,
        action="append",
        help="output position: m, or with a unit: '200 mm' (repeat for several)",
    )
    p.add_argument("--output-kind", choices=["displacement", "slope"], default="displacement")
    p.add_argument(
        "--frequencies",
        required=True,
        help="excitation frequencies: F1,F2,... or START:STOP:N, rad/s (--hz: Hz), or with "
        "a unit: '0:200:101 Hz', '0:12000:61 rpm'",
    )
    p.add_argument("--hz", action="store_true", help="bare --frequencies are in Hz")
    p.add_argument(
        "--quantity", choices=["receptance", "mobility", "accelerance"], default="receptance"
    )
    add_rpm(p)
    add_units(p)
    add_outputs(p)

    p = add_command(
        sub, "forced", _cmd_forced, "response to the unbalance and the [[forces]] over speed"
    )
    p.add_argument(
        "--speeds",
        default=None,
        help="START:STOP:N or a,b,c: rad/s, or with a unit: '0:13000:14 rpm' (default: "
        "the model's [analysis] speed_range, its speed_points speeds)",
    )
    p.add_argument("--at", required=True, help="axial position: m, or with a unit: '505 mm'")
    p.add_argument("--no-unbalance", action="store_true", help="the [[forces]] alone")
    add_rpm(p)
    add_units(p)
    add_outputs(p)

    p = add_command(sub, "static", _cmd_static, "static line and bearing reactions under gravity")
    p.add_argument(
        "--gravity",
        default=repr(STANDARD_GRAVITY),
        help="m/s^2, or with a unit: '9.81 m/s^2', '1 g0' (default 9.80665)",
    )
    p.add_argument(
        "--gravity-direction",
        default="-z",
        choices=["-z", "+z", "-y", "+y"],
        help="default -z (write --gravity-direction=-y for a minus sign)",
    )
    p.add_argument(
        "--speed",
        default=None,
        help="spin speed for tabulated bearings: rad/s, or with a unit: '9000 rpm' (default: "
        "the middle of the model's operating range, as the report; without one, 0)",
    )
    add_rpm(p)
    add_units(p)
    add_outputs(p)
