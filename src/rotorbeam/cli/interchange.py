"""``rotorbeam import FORMAT FILE`` and ``rotorbeam export FORMAT MODEL``: other
programs' rotor files (format ``ross``: ROSS 3.1.0's ``Rotor.save`` TOML)."""

from __future__ import annotations

import argparse
from pathlib import Path

from rotorbeam.cli.common import emit, load
from rotorbeam.cli.options import Subcommands, add_debug, add_outputs
from rotorbeam.errors import RotorbeamError
from rotorbeam.readers.ross import ROSS_FORMAT, read_ross
from rotorbeam.writers.ross import write_ross

#: The formats of ``import`` and ``export``.
FORMATS = ("ross",)


def _write_whole(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` whole or not at all."""
    temporary = path.with_name(path.name + ".part")
    try:
        temporary.write_text(text, encoding="utf-8")
        temporary.replace(path)
    except OSError as error:
        temporary.unlink(missing_ok=True)
        raise RotorbeamError(f"{path}: cannot write ({error.strerror})") from None


def _cmd_import(args: argparse.Namespace) -> None:
    imported = read_ross(args.file, taper_steps=args.taper_steps, allow_version=args.any_version)
    rotor = imported.rotor
    _write_whole(Path(args.output), imported.model_toml())
    document = {
        "source": str(args.file),
        "format": "ross",
        "ross_version": imported.ross_version,
        "output": str(args.output),
        "segments": len(rotor.segments),
        "layered_segments": sum(1 for s in rotor.segments if s.layers),
        "disks": len(rotor.disks),
        "bearings": len(rotor.bearings),
        "length": rotor.length,
        "mass": rotor.mass,
        "notes": list(imported.notes),
        # "warnings": the ones read_ross warned of (file name first), added by emit
        "units": {"length": "m", "mass": "kg"},
    }

    def table() -> str:
        return "\n".join(
            [
                f"{args.file} (ROSS {imported.ross_version}) -> {args.output}",
                *imported.notes,
                f"length {rotor.length:.6g} m, mass {rotor.mass:.6g} kg",
            ]
        )

    emit(args, document, table)


def _cmd_export(args: argparse.Namespace) -> None:
    rotor = load(args).rotor
    export = write_ross(
        rotor,
        args.output,
        elements_per_segment=args.elements_per_segment,
        tolerance=args.tolerance,
        modes=args.modes,
        source=Path(args.model).name,
    )
    document = {
        "model": str(args.model),
        "format": "ross",
        "ross_version": ROSS_FORMAT,
        "output": str(args.output),
        "nodes": len(export.nodes),
        "elements_per_field": [int(c) for c in export.elements_per_field],
        "fe_error": export.fe_error,
        "warnings": list(export.warnings),
        "units": {"fe_error": "1 (relative, lowest roots)"},
    }

    def table() -> str:
        error = "" if export.fe_error is None else f"; FE error {export.fe_error:.2g}"
        return (
            f"{args.model} -> {args.output} (ROSS {ROSS_FORMAT}): {len(export.nodes) - 1} "
            f"node intervals{error}"
        )

    emit(args, document, table)


def register(sub: Subcommands) -> None:
    """``import`` and ``export``, each with its format argument."""
    help_ = "read another program's rotor file (ross: ROSS 3.1 Rotor.save TOML) as a model"
    p = sub.add_parser("import", help=help_, description=help_)
    p.add_argument("format", choices=FORMATS, help="the file's format")
    p.add_argument("file", help="the rotor file to read")
    add_debug(p, argparse.SUPPRESS)
    p.set_defaults(run=_cmd_import)
    p.add_argument("-o", "--output", required=True, help="the model file to write (TOML)")
    p.add_argument(
        "--taper-steps", type=int, default=8, help="uniform segments per tapered element (8)"
    )
    p.add_argument(
        "--any-version",
        action="store_true",
        help=f"read a file of a ROSS version other than {ROSS_FORMAT}'s format (warned)",
    )
    add_outputs(p)

    help_ = "write a model as another program's rotor file (ross: ROSS 3.1.0 Rotor.load reads it)"
    p = sub.add_parser("export", help=help_, description=help_)
    p.add_argument("format", choices=FORMATS, help="the file's format")
    p.add_argument("model", help="model file (TOML; SI numbers, or with units: '120 mm')")
    add_debug(p, argparse.SUPPRESS)
    p.set_defaults(run=_cmd_export)
    p.add_argument("-o", "--output", required=True, help="the ROSS file to write (TOML)")
    p.add_argument(
        "--elements-per-segment",
        type=int,
        default=None,
        help="elements of each segment (default: refined to the FE --tolerance)",
    )
    p.add_argument(
        "--tolerance", type=float, default=1e-4, help="FE error allowed on the lowest roots"
    )
    p.add_argument("--modes", type=int, default=4, help="roots of each direction checked (4)")
    add_outputs(p)
