"""The journal-bearing tables of ``examples/steam_turbine.toml``, from short-bearing theory.

Writes ``examples/steam_turbine_nde.csv`` (the non-drive-end bearing, in US units: rpm,
lbf/in, lbf s/in) and prints the drive-end bearing as the inline ``[[bearings]]`` lists of
the model file (rpm, N/m, N s/m), so that the example's numbers can be reproduced::

    python tools/steam_turbine_tables.py            # write the CSV, print the TOML
    python tools/steam_turbine_tables.py --check    # exit 1 if the CSV is stale

The formulas are those of ``tools/short_bearing_table.py`` (the short-bearing, Ocvirk,
closed forms of Lund's linearised coefficients, Friswell et al. 2010 section 5.5), for
both bearings: plain 360-degree journals, D = 110 mm, L = 50 mm (L/D = 0.45), radial
clearance C = 100 um, ISO VG 46 oil at about 55 degC (eta = 0.025 Pa s), each loaded by
its static reaction under gravity (computed from the model's shaft and disks).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from short_bearing_table import KEYS, Journal, bearing_loads, coefficients

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import rotorbeam as rb  # noqa: E402
from rotorbeam.bearing_table import INCH, LBF  # noqa: E402

MODEL = ROOT / "examples" / "steam_turbine.toml"
CSV = ROOT / "examples" / "steam_turbine_nde.csv"
JOURNAL = Journal(radius=0.055, length=0.05, clearance=100e-6, viscosity=0.025)
SPEEDS_RPM = (500, 1000, 1500, 2000, *range(3000, 14001, 1000))
#: lbf/in and lbf s/in in SI.
LBF_PER_INCH = LBF / INCH


def rows(load: float) -> list[dict[str, float]]:
    """The table at every speed of :data:`SPEEDS_RPM`."""
    return [coefficients(load, rpm * math.pi / 30.0, JOURNAL) for rpm in SPEEDS_RPM]


def csv_text(load: float) -> str:
    """The CSV file: speed in rpm, stiffness in lbf/in, damping in lbf s/in."""
    lines = [
        "# Non-drive-end bearing of examples/steam_turbine.toml: plain journal, D = 110 mm,",
        f"# L = 50 mm, C = 100 um radial, eta = 0.025 Pa s, static load W = {load:.1f} N"
        f" ({load / LBF:.1f} lbf).",
        "# Short-bearing (Ocvirk) closed forms, written by tools/steam_turbine_tables.py:",
        "# do not edit by hand. y horizontal, z vertical (the load direction).",
        "speed [rpm], kyy [lbf/in], kyz [lbf/in], kzy [lbf/in], kzz [lbf/in], "
        "cyy [lbf s/in], cyz [lbf s/in], czy [lbf s/in], czz [lbf s/in]",
    ]
    for rpm, row in zip(SPEEDS_RPM, rows(load), strict=True):
        cells = [f"{row[key] / LBF_PER_INCH:.6g}" for key in KEYS]
        lines.append(", ".join([str(rpm), *cells]))
    return "\n".join(lines) + "\n"


def toml_text(load: float) -> str:
    """The drive-end bearing as inline ``[[bearings]]`` lists (rpm, N/m, N s/m)."""
    table = rows(load)
    speeds = ", ".join(f'"{rpm} rpm"' for rpm in SPEEDS_RPM)
    lines = [f"# static load W = {load:.1f} N", f"speeds = [{speeds}]"]
    for key in KEYS:
        lines.append(f"{key} = [{', '.join(f'{row[key]:.6g}' for row in table)}]")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the CSV is stale")
    parser.add_argument("--model", type=Path, default=MODEL, help=argparse.SUPPRESS)
    args = parser.parse_args()
    rotor = rb.load_model(args.model)
    drive_end, non_drive_end = bearing_loads(rotor)
    text = csv_text(non_drive_end)
    if args.check:
        return 0 if CSV.read_text() == text else 1
    CSV.write_text(text)
    print(toml_text(drive_end), end="")
    eps = [row["eccentricity"] for row in rows(drive_end)]
    print(f"# eccentricity ratio {eps[0]:.3f} to {eps[-1]:.3f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
