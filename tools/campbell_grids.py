"""Campbell diagrams on 50 and on 197 speeds (every 4th speed shared): the same branches?

An exact answer does not depend on the grid, so a branch that differs between the two
has, on one of them, stepped onto another mode. Runs the examples, the bench's
anisotropic and 100-segment rotors, over their range and twice it, with 4 and 6
branches of each direction, and prints OK (the same to 1e-8) or DIFF per diagram.

    PYTHONPATH=src python tools/campbell_grids.py
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

import run as bench  # noqa: E402

import rotorbeam as rb  # noqa: E402

EXAMPLES = (
    "kandouci2024",
    "kandouci2024_c2000",
    "friswell_5_9_1",
    "friswell_5_9_9",
    "compressor_6stage",
    "journal_bearing_compressor",
    "kandouci2024_k1e6",
    "kandouci2024_k1e7",
    "friswell_5_9_5",
)


def main() -> int:
    warnings.simplefilter("ignore")
    rotors = {name: rb.load_model(ROOT / "examples" / f"{name}.toml") for name in EXAMPLES}
    rotors["anisotropic"] = bench.anisotropic_models()["c2000_anisotropic"]
    rotors["long_100"] = bench.long_rotor()
    ranged = {"kandouci2024", "anisotropic", "long_100"}
    different = 0
    for count in (4, 6):
        for name, rotor in rotors.items():
            if name == "long_100" and count == 6:
                continue
            if name in ranged:
                label = {"anisotropic": "c2000_anisotropic"}.get(name, name)
                top = bench.top_speed(rotor, label)
            else:
                top = 1.2 * rb.critical_speeds(rotor, count=4).forward.max()
            for factor in (1.0, 2.0):
                coarse = rb.campbell(rotor, np.linspace(0, factor * top, 50), count=count)
                fine = rb.campbell(rotor, np.linspace(0, factor * top, 197), count=count)
                a, b = coarse.eigenvalue, fine.eigenvalue[::4]
                same = np.array_equal(np.isnan(a), np.isnan(b))
                gap = np.nanmax(np.abs(a - b) / np.abs(b)) if same else np.inf
                ok = same and gap < 1e-8
                different += not ok
                print(f"{count} {name:28s} {factor:3.1f}x  {'OK  ' if ok else 'DIFF'} {gap:.1e}")
    print(f"{different} diagram(s) differ")
    return 1 if different else 0


if __name__ == "__main__":
    raise SystemExit(main())
