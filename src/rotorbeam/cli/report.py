"""``rotorbeam report``: every analysis in one engineering report, and its summary."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rotorbeam._gc import few_collections
from rotorbeam.cli.common import ProgressLine, display_units, load, render_table
from rotorbeam.cli.options import Subcommands, add_command, add_quiet, add_units
from rotorbeam.errors import RotorbeamError
from rotorbeam.report import build_report, highlights


def report_summary(data, index) -> str:
    """One screen: critical speeds, peak responses, largest stress, where the report is."""

    rotor = data.rotor
    units = data.options.units
    lines = [
        f"{rotor.name or data.source}: {len(rotor.segments)} segments, {len(rotor.disks)} "
        f"disks, {len(rotor.bearings)} bearings, {rotor.mass:.4g} kg, {rotor.length:.4g} m",
        "",
    ]
    critical = data.critical
    rows = []
    for k in range(max(critical.forward.size, critical.backward.size)):
        row: list[Any] = [k + 1]
        for name in ("forward", "backward"):
            speeds, decs = critical.direction(name), critical.log_dec(name)
            row.append(float(units.speed_value(speeds[k])) if k < speeds.size else "-")
            if decs is not None:
                row.append(float(decs[k]) if k < decs.size else "-")
        rows.append(row)
    headers = ["mode", units.speed_label("forward")]
    if data.damped:
        headers.append("log dec")
    headers.append(units.speed_label("backward"))
    if data.damped:
        headers.append("log dec")
    lines += ["critical speeds", render_table(headers, rows), ""]
    if data.has_unbalance and not data.damped:
        lines += ["resonance peaks: unbounded at every critical speed (undamped bearings)", ""]
    elif data.has_unbalance:
        rows = []
        for p, position in enumerate(data.positions):
            peaks = [q for q in data.peaks_at(p) if q.found]
            if peaks:
                top = max(peaks, key=lambda q: q.amplitude)
                rows.append(
                    [
                        position.label,
                        float(position.x),
                        float(units.amplitude_value(top.amplitude)),
                        float(units.speed_value(top.speed)),
                    ]
                )
            else:  # said, not left out
                rows.append([position.label, float(position.x), "no peak in range", "-"])
        if rows:
            lines += [
                "largest resonance peak at each disk and bearing (forward whirl)",
                render_table(
                    [
                        "position",
                        "x [m]",
                        units.amplitude_label("|W|"),
                        units.speed_label("at"),
                    ],
                    rows,
                ),
                "",
            ]
    for what, value, _ in highlights(data):
        if what in ("largest reduced stress", "operating range", "warnings"):
            lines.append(f"{what}: {value}")
    lines.append(f"report: {index}")
    return "\n".join(lines)


def _check_folder(output: str) -> None:
    """Refuse an output folder that cannot be one, before any work is done."""

    path = Path(output)
    for place in (path, *path.parents):
        if place.exists() and not place.is_dir():
            what = "is a file" if place == path else f"{place} is a file"
            raise RotorbeamError(f"-o {output}: {what}, not a folder; give a folder for the report")
        if place.exists():
            return


def _cmd_report(args: argparse.Namespace) -> None:
    _check_folder(args.output)
    model = load(args)
    options = model.options.updated(
        speed_points=args.speed_points, modes=args.modes, units=display_units(args, model.options)
    )
    # While the report runs, fewer garbage collections (rotorbeam._gc: with the default
    # thresholds the collector took a tenth of the analyses' time). Restored after.
    with few_collections(), ProgressLine(args, "report") as line:
        data, index = build_report(
            model.rotor,
            args.output,
            options=options,
            source=args.model,
            progress=line,
            parallel=True,
        )
    print(report_summary(data, index))


def register(sub: Subcommands) -> None:
    """``report``."""
    p = add_command(
        sub,
        "report",
        _cmd_report,
        "all analyses in one engineering report: OUTDIR/index.html, figures/ and data/",
    )
    p.add_argument("-o", "--output", default="report", help="report folder (default: report)")
    p.add_argument(
        "--speed-points",
        type=int,
        default=None,
        help="uniform speeds of the sweeps (default: the model's [analysis], else 2000)",
    )
    p.add_argument(
        "--modes",
        type=int,
        default=None,
        help="critical speeds of each direction (default: the model's [analysis], else 4)",
    )
    add_units(p)
    add_quiet(p)
