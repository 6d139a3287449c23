"""``rotorbeam api684``: the API 684 / 617 lateral checks from the ``[machine]`` table."""

from __future__ import annotations

import argparse
from typing import Any

from rotorbeam.analysis.api684 import api684_checks
from rotorbeam.cli.common import RPM, emit, float_or_none, floats, load_machine, render_table
from rotorbeam.cli.options import Subcommands, add_command, add_gyro, add_outputs
from rotorbeam.errors import RotorbeamError


def _unbalance_document(run) -> dict[str, Any] | None:
    """The standard unbalance run of one mode, for ``api684 --json`` (SI)."""
    if run is None:
        return None
    p = run.placement
    return {
        "placement": p.kind,
        "antinodes": list(p.antinodes),
        "disks": list(p.disks),
        "x": list(p.x),
        "amount": list(p.amount),
        "phase": list(p.phase),
        "weight": list(p.weight),
        "probes": floats(run.probes),
        "probe_amplitude": floats(run.probe_amplitude),
        "probe_speed": floats(run.probe_speed),
        "a_max": run.a_max,
        "a_vl": run.a_vl,
        "scale_factor": run.scale_factor,
        "clearances": [
            {
                "name": c.name,
                "x": c.x,
                "clearance_amplitude": float(run.clearance_amplitude[j]),
                "clearance_speed": float(run.clearance_speed[j]),
                "scaled_amplitude": float_or_none(run.scaled_amplitude[j]),
                "clearance_limit": float(run.clearance_limit[j]),
                "status": run.clearance_status[j],
            }
            for j, c in enumerate(run.clearances)
        ],
    }


def _cmd_api684(args: argparse.Namespace) -> None:
    rotor, machine = load_machine(args)
    if machine is None:
        raise RotorbeamError(
            "machine: the model file has no [machine] table (min_speed, mcs in rad/s, ...): "
            "the API checks need the operating range"
        )
    assessment = api684_checks(
        rotor, machine, count=args.count, stability_points=args.stability_points
    )
    modes, notes = assessment.modes, assessment.notes
    loads = assessment.loads
    document = {
        "machine": {
            "min_speed": machine.min_speed,
            "mcs": machine.mcs,
            "trip": machine.trip,
            "kind": machine.kind,
        },
        "journal_loads": None
        if loads is None
        else {"x": floats(loads.x), "load": floats(loads.load), "source": loads.source},
        "rigid_first_critical": assessment.rigid_first_critical,
        "modes": [
            {
                "mode": m.mode,
                "speed": m.speed,
                "probe": m.probe,
                "unbalance": _unbalance_document(m.unbalance),
                "checks": [
                    {
                        "number": c.number,
                        "name": c.name,
                        "value": float_or_none(c.value),
                        "limit": float_or_none(c.limit),
                        "unit": c.unit,
                        "clause": c.clause,
                        "status": c.status,
                        "note": c.note,
                    }
                    for c in m.checks
                ],
            }
            for m in modes
        ],
        "not_checked": list(notes),
        "defaults": dict(assessment.defaults),
        "units": {
            "speed": "rad/s",
            "probe": "m",
            "min_speed": "rad/s",
            "mcs": "rad/s",
            "trip": "rad/s",
            "rigid_first_critical": "rad/s",
            "load": "N",
            "x": "m",
            "amount": "kg m",
            "phase": "rad",
            "weight": "kg",
            "probe_amplitude": "m peak-to-peak (major axis)",
            "clearance_amplitude": "m peak-to-peak (major axis, unscaled)",
            "a_max": "m peak-to-peak",
            "a_vl": "m peak-to-peak",
            "scaled_amplitude": "m peak-to-peak",
            "clearance_limit": "m",
            "probe_speed": "rad/s",
            "clearance_speed": "rad/s",
            "value": "the check's unit",
        },
    }

    def table() -> str:
        parts = []
        for m in modes:
            head = (
                f"mode {m.mode}: peak at {m.speed:.6g} rad/s ({m.speed / RPM:.6g} rpm), "
                f"read at x = {m.probe:g} m"
            )
            body = [
                [
                    c.number,
                    c.name,
                    "-" if c.value is None else float(c.value),
                    "-" if c.limit is None else float(c.limit),
                    c.unit,
                    c.clause,
                    c.status,
                ]
                for c in m.checks
            ]
            parts.append(
                head
                + "\n"
                + render_table(["#", "check", "value", "limit", "unit", "clause", "result"], body)
            )
        parts += [f"note: {n}" for n in notes]
        return "\n\n".join(parts)

    emit(args, document, table)


def register(sub: Subcommands) -> None:
    """``api684``."""
    p = add_command(
        sub, "api684", _cmd_api684, "API 684 / 617 lateral checks from the [machine] table"
    )
    p.add_argument("--count", type=int, default=4, help="damped critical speeds seeding peaks")
    p.add_argument(
        "--stability-points", type=int, default=21, help="values of Q in the Level I sweep"
    )
    add_gyro(p)
    add_outputs(p)
