"""Real machines: the steam turbine's analyses and critical speeds of long rotors (issue 25).

    PYTHONPATH=src python bench/machines.py                 # every row, a few repeats
    PYTHONPATH=src python bench/machines.py turbine_critical_4 long_2000
    PYTHONPATH=<other tree>/src python bench/machines.py    # the other side of an A/B

rotorbeam alone (no ROSS). Rows:

* ``turbine_critical_4``: ``critical_speeds(count=4)`` of examples/steam_turbine.toml
  (two tabulated, strongly cross-coupled plain journals);
* ``turbine_constant_4``: the same rotor on constant bearings, each the row of its
  table at the MCS (9450 rpm is between the 9000 and 10000 rpm rows: the 9000 one);
* ``turbine_api684``: ``api684_checks(count=4)``, what ``rotorbeam api684`` runs;
* ``turbine_report`` and ``paper_report``: the report's collection step
  (:func:`rotorbeam.report.analyses.collect`) of the turbine and of the paper's rotor
  (examples/kandouci2024.toml), drawing and writing aside;
* ``long_N``: 4 + 4 critical speeds of :func:`run.long_rotor` with ``N`` stepped
  segments (N / 10 disks, 4 bearings), N = 20, 200, 2000.

Each row: the first call (numba compiled beforehand on the paper rotor), then
``repeats`` more (fewer for the long ones); the least and the median of all the runs,
wall time, the least process CPU time (all threads: the steadier measure on a loaded
host) and the 1-minute load average before and after (the host is shared: the least
is the one to compare). Results to ``bench/results_machines.json`` (merged:
rows not run are kept).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

from run import long_rotor  # noqa: E402

import rotorbeam as rb  # noqa: E402
from rotorbeam.api684 import api684_checks  # noqa: E402
from rotorbeam.report.analyses import collect  # noqa: E402

OUTPUT = ROOT / "bench" / "results_machines.json"
TURBINE = ROOT / "examples" / "steam_turbine.toml"
PAPER = ROOT / "examples" / "kandouci2024.toml"
RPM = math.pi / 30.0


def constant_bearings(rotor: rb.Rotor, rpm: float) -> rb.Rotor:
    """``rotor`` with each tabulated bearing replaced by its table's row nearest ``rpm``
    below it (constant, anisotropic, cross-coupled)."""
    bearings = []
    for b in rotor.bearings:
        speeds, table = b.table()
        row = table[max(0, int(np.searchsorted(speeds, rpm * RPM, side="right")) - 1)]
        (k, c, m) = row
        values = {
            f"{kind}{a}{b_}": float(matrix[i, j])
            for kind, matrix in (("k", k), ("c", c), ("m", m))
            for i, a in enumerate("yz")
            for j, b_ in enumerate("yz")
        }
        bearings.append(rb.Bearing(b.x, name=b.name, **values))
    return dataclasses.replace(rotor, bearings=tuple(bearings))


def workloads() -> dict:
    turbine = rb.load_model(TURBINE)
    constant = constant_bearings(turbine, 9450.0)
    paper = rb.load_model(PAPER)
    rows = {
        "turbine_critical_4": (lambda: rb.critical_speeds(turbine, count=4), 1),
        "turbine_constant_4": (lambda: rb.critical_speeds(constant, count=4), 2),
        "turbine_api684": (lambda: api684_checks(turbine, count=4), 0),
        "turbine_report": (lambda: collect(turbine), 0),
        "paper_report": (lambda: collect(paper), 2),
    }
    for n in (20, 200, 2000):
        rotor = long_rotor(n, disks=max(1, n // 10))
        repeats = 0 if n >= 2000 else 2
        rows[f"long_{n}"] = (lambda rotor=rotor: rb.critical_speeds(rotor, count=4), repeats)
    return rows


def timed(call, repeats: int) -> dict:
    load = os.getloadavg()[0]
    times, cpu = [], []
    for _ in range(repeats + 1):
        start, start_cpu = time.perf_counter(), time.process_time()
        call()
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return {
        "least_s": min(times),
        "median_s": statistics.median(times),
        "least_cpu_s": min(cpu),
        "runs": len(times),
        "load_before": load,
        "load_after": os.getloadavg()[0],
    }


def main(names: list[str]) -> None:
    rows = workloads()
    unknown = set(names) - set(rows)
    if unknown:
        raise SystemExit(f"unknown rows: {sorted(unknown)}; rows: {', '.join(rows)}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        rb.critical_speeds(rb.load_model(PAPER), count=2)  # numba compiled, imports paid
        results = json.loads(OUTPUT.read_text()) if OUTPUT.exists() else {}
        side = results.setdefault(str(Path(rb.__file__).resolve().parents[1]), {})
        for name in names or list(rows):
            call, repeats = rows[name]
            side[name] = timed(call, repeats)
            row = side[name]
            print(
                f"{name:22s} least {row['least_s']:8.3f} s  median {row['median_s']:8.3f} s"
                f"  cpu {row['least_cpu_s']:8.3f} s"
                f"  ({row['runs']} runs, load {row['load_before']:.1f} -> "
                f"{row['load_after']:.1f})",
                flush=True,
            )
    OUTPUT.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main(sys.argv[1:])
