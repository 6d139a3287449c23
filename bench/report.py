"""Time ``rotorbeam report`` end to end: the target is under 10 s on the paper's rotor.

Runs the real command (a new interpreter each time, imports included) a few times
into a temporary folder and prints the wall times, the machine's load and the time
of each analysis step (from the report's data/report.json). Exits with status 1 if
the best run misses the target.

    python bench/report.py [MODEL] [--repeat N] [--target SECONDS]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", default=str(ROOT / "examples" / "kandouci2024.toml"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--target", type=float, default=10.0, help="seconds")
    args = parser.parse_args()
    command = [sys.executable, "-m", "rotorbeam.cli", "report", args.model, "-o"]
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.repeat):
            folder = Path(tmp) / f"run{run}"
            load = os.getloadavg()[0]
            start = time.perf_counter()
            subprocess.run(command + [str(folder)], check=True, stdout=subprocess.DEVNULL)
            seconds = time.perf_counter() - start
            times.append(seconds)
            print(f"run {run + 1}: {seconds:6.2f} s   (load average before: {load:.2f})")
        steps = json.loads((folder / "data" / "report.json").read_text())["timings"]
    print(f"{os.cpu_count()} cores; model {args.model}")
    best, median = min(times), statistics.median(times)
    print(f"best {best:.2f} s, median {median:.2f} s; target {args.target:g} s")
    print("analysis steps of the last run:")
    for label, seconds in steps.items():
        print(f"  {label:<52} {seconds:6.2f} s")
    return 0 if min(times) < args.target else 1


if __name__ == "__main__":
    sys.exit(main())
