"""``rotorbeam api684``: the API 684 / 617 lateral checks from the ``[machine]`` table."""

from __future__ import annotations

import argparse
from typing import Any

from rotorbeam.analysis.static import JournalLoads
from rotorbeam.api684 import api684_checks
from rotorbeam.cli.common import (
    display_units,
    emit,
    float_or_none,
    floats,
    load_machine,
    render_table,
    warning_texts,
)
from rotorbeam.cli.options import Subcommands, add_command, add_gyro, add_outputs
from rotorbeam.errors import RotorbeamError
from rotorbeam.report.tables import check_cells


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
    model, machine = load_machine(args)
    rotor = model.rotor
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
    if loads is not None and not isinstance(loads, JournalLoads):
        raise TypeError(f"api684_checks: loads must be JournalLoads or None, got {loads!r}")
    document = {
        "machine": {
            "min_speed": machine.min_speed,
            "mcs": machine.mcs,
            "trip": machine.trip,
            "kind": machine.kind,
            "standard": machine.standard,
        },
        "verdict": assessment.verdict,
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

    units = display_units(args, model.options)

    def table() -> str:
        parts = [
            f"{machine.kind}: the standard that applies is {machine.standard}; checked "
            "against API 684's methods with API 617 8th ed.'s criteria (the project's spec; "
            "the user's edition wins where it differs)"
        ]
        for m in modes:
            head = f"mode {m.mode}: peak at {units.speed_text(m.speed)}, read at x = {m.probe:g} m"
            body = []
            for c in m.checks:
                value, limit, unit, _ = check_cells(c, units)
                body.append(
                    [
                        c.number,
                        c.name,
                        "-" if value is None else value,
                        "-" if limit is None else limit,
                        unit,
                        c.clause,
                        c.status,
                    ]
                )
            parts.append(
                head
                + "\n"
                + render_table(["#", "check", "value", "limit", "unit", "clause", "result"], body)
            )
        # A note that is also a warning is on stderr already (once, in these units).
        warned = set(warning_texts(args))
        parts += [f"note: {units.in_text(n)}" for n in notes if " ".join(n.split()) not in warned]
        parts.append(f"verdict: {assessment.verdict}")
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
