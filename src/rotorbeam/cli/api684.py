"""``rotorbeam api684``: the API 684 / 617 lateral checks from the ``[machine]`` table."""

from __future__ import annotations

import argparse

from rotorbeam.api684 import api684_checks
from rotorbeam.cli.common import (
    display_units,
    emit,
    load_machine,
    render_table,
    warning_texts,
)
from rotorbeam.cli.options import Subcommands, add_command, add_gyro, add_outputs
from rotorbeam.errors import RotorbeamError
from rotorbeam.report.tables import check_cells
from rotorbeam.results import document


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
    machine_speeds = {"min_speed": machine.min_speed, "mcs": machine.mcs, "trip": machine.trip}
    context = {"machine": {**machine_speeds, "kind": machine.kind, "standard": machine.standard}}
    units = display_units(args, model.options)

    def table() -> str:
        parts = [
            f"{machine.kind}: the standard that applies is {machine.standard}; checked "
            "against API 684's methods with API 617 8th ed.'s criteria (the project's spec; "
            "the user's edition wins where it differs)"
        ]
        for m in modes:
            head = m.heading.format(units.speed_text(m.speed))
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

    emit(args, document(assessment, context, dict.fromkeys(machine_speeds, "rad/s")), table)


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
