"""Cross-check a ROSS rotor file: rotorbeam's exact whirl roots beside ROSS 3.1's.

Opt-in (it runs ROSS, installed on first use in its own environment by
``tools/ross_bridge.py``, ~1 GB; never part of the test suite)::

    PYTHONPATH=src python tools/ross_crosscheck.py FILE [--speed 1000] [--modes 4]
        [--subdivisions 1 2 4 8] [--json OUT.json]

``FILE`` is a ROSS rotor file (``Rotor.save`` TOML) or a rotorbeam model file, which
is first written as a ROSS file (:mod:`rotorbeam.writers.ross`, mesh chosen for an FE
error below 1e-4). rotorbeam reads the ROSS file (:mod:`rotorbeam.readers.ross`) and
finds its lowest ``--modes`` forward and backward whirl roots at ``--speed``; ROSS
loads the same file (``Rotor.load``), cuts each of its shaft intervals into
``s`` equal elements for each ``--subdivisions`` value (``Rotor.refine``) and runs
``run_modal`` there. The table shows, per mode, rotorbeam's damped frequency and
log decrement and ROSS's on each mesh with the relative difference of the
frequency: ROSS's finite-element error, which falls towards rotorbeam's value as
the mesh is refined (by ~4 per halving: the error of its Timoshenko element is
``C2 h^2``). Both codes list both whirl directions; each of rotorbeam's roots is
shown with ROSS's lateral mode nearest in damped frequency.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
import tomllib
import warnings
from pathlib import Path

import rotorbeam as rb
from rotorbeam.readers.ross import read_ross
from rotorbeam.writers.ross import write_ross

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ross_bridge import run_ross  # noqa: E402  (tools/, beside this file)


def rotorbeam_roots(rotor: rb.Rotor, speed: float, modes: int) -> list[dict]:
    """The lowest ``modes`` roots of each direction, as one list by damped frequency."""
    whirl = rb.whirl_frequencies(rotor, speed, count=modes)
    rows = []
    for name in ("forward", "backward", "mixed", "planar"):
        found = getattr(whirl, name)
        if found is None:
            continue
        for omega, frequency, log_dec in zip(
            found.eigenvalue, found.frequency, found.log_dec, strict=True
        ):
            rows.append(
                {
                    "direction": name,
                    "omega": [float(omega.real), float(omega.imag)],
                    "frequency": float(frequency),
                    "log_dec": float(log_dec),
                }
            )
    return sorted(rows, key=lambda row: row["frequency"])


def crosscheck(path: Path, *, speed: float, modes: int, subdivisions: list[int]) -> dict:
    """Both codes' roots of the ROSS file (or rotorbeam model) ``path``."""
    with tempfile.TemporaryDirectory(prefix="rotorbeam-ross-check-") as work:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        exported = None
        if "ross_version" not in data:  # a rotorbeam model: write it as a ROSS file
            exported = Path(work) / f"{path.stem}.ross.toml"
            export = write_ross(rb.load_model(path), exported, source=path.name)
            ross_file = exported
            mesh_note = f"exported: {export.elements_per_field.sum()} elements"
        else:
            ross_file = path
            mesh_note = "the file's own mesh"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            imported = read_ross(ross_file)
            start = time.perf_counter()
            ours = rotorbeam_roots(imported.rotor, speed, modes)
            seconds = time.perf_counter() - start
        ross = run_ross(
            {
                "file": str(ross_file),
                "speed": speed,
                "modes": 2 * modes,
                "subdivisions": subdivisions,
            },
            timeout=3600.0,
        )
    return {
        "file": str(path),
        "speed": speed,
        "mesh": mesh_note,
        "ross_version": ross["ross_version"],
        "rotorbeam": {
            "roots": ours,
            "seconds": seconds,
            "mass": imported.rotor.mass,
            "warnings": sorted({str(w.message) for w in caught}),
        },
        "ross": ross,
    }


def table(result: dict) -> str:
    """The side-by-side table of :func:`crosscheck`'s result."""
    ours = result["rotorbeam"]["roots"]
    meshes = result["ross"]["meshes"]
    lines = [
        f"{result['file']} at {result['speed']:g} rad/s; ROSS {result['ross_version']} "
        f"({result['mesh']}); masses: rotorbeam {result['rotorbeam']['mass']:.10g} kg, "
        f"ROSS {result['ross']['mass']:.10g} kg",
        "ROSS meshes: "
        + ", ".join(f"x{m['subdivisions']} ({m['elements']} elements)" for m in meshes),
        "",
    ]
    head = f"{'mode':>4} {'dir':>8} {'rotorbeam wd':>14} {'log dec':>9}"
    for m in meshes:
        head += (
            f" | {'ROSS x' + str(m['subdivisions']) + ' wd':>14} {'log dec':>9} {'rel. diff':>9}"
        )
    lines.append(head)
    for i, root in enumerate(ours):
        row = f"{i + 1:>4} {root['direction'][:8]:>8} {root['frequency']:>14.6f}"
        row += f" {root['log_dec']:>9.5f}"
        for m in meshes:
            modes = m["modal"]["modes"]
            if modes:
                near = min(modes, key=lambda mode: abs(mode["wd"] - root["frequency"]))
                wd, log_dec = near["wd"], near["log_dec"]
                diff = (wd - root["frequency"]) / root["frequency"]
                row += f" | {wd:>14.6f} {log_dec:>9.5f} {diff:>9.2e}"
            else:
                row += f" | {'-':>14} {'-':>9} {'-':>9}"
        lines.append(row)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", type=Path, help="a ROSS rotor file or a rotorbeam model")
    parser.add_argument("--speed", type=float, default=1000.0, help="spin speed, rad/s")
    parser.add_argument("--modes", type=int, default=4, help="roots of each direction")
    parser.add_argument(
        "--subdivisions", type=int, nargs="+", default=[1, 2, 4], help="ROSS's refinements"
    )
    parser.add_argument("--json", type=Path, help="write the numbers (SI) to this file")
    args = parser.parse_args(argv)
    result = crosscheck(
        args.file, speed=args.speed, modes=args.modes, subdivisions=args.subdivisions
    )
    print(table(result))
    if args.json:
        result["units"] = {"speed": "rad/s", "frequency": "rad/s", "omega": "rad/s", "mass": "kg"}
        args.json.write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
