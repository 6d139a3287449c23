"""Time ``rotorbeam report`` end to end: the target is under 5 s on the paper's rotor.

Runs the real command (a new interpreter each time, imports included) a few times
into a temporary folder and prints the wall times, the machine's load, the processor
time of the command and every process it started (on Linux: this script reaps them,
the drawing pool's fork server included; on a shared machine that total moves less
than the wall time, though it too grows when other jobs share the cores) and the time
of each analysis step (from the report's data/report.json). Exits with status 1 if
the best run misses the target.

    python bench/report.py [MODEL] [--repeat N] [--target SECONDS]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _subreaper() -> bool:
    """Adopt the command's orphaned processes (Linux), so that their time is counted."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(36, 1, 0, 0, 0) == 0  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        return False


def _reap() -> None:
    """Wait for every process left (the pool's fork server exits with the command)."""
    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", default=str(ROOT / "examples" / "kandouci2024.toml"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--target", type=float, default=5.0, help="seconds (issue 13: 5)")
    args = parser.parse_args()
    command = [sys.executable, "-m", "rotorbeam.cli", "report", args.model, "-o"]
    times = []
    counted = _subreaper()
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.repeat):
            folder = Path(tmp) / f"run{run}"
            load = os.getloadavg()[0]
            cpu = _cpu()
            start = time.perf_counter()
            subprocess.run(command + [str(folder)], check=True, stdout=subprocess.DEVNULL)
            seconds = time.perf_counter() - start
            if counted:
                _reap()
            times.append(seconds)
            used = f", processor time {_cpu() - cpu:5.2f} s" if counted else ""
            print(f"run {run + 1}: {seconds:6.2f} s   (load average before: {load:.2f}{used})")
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
