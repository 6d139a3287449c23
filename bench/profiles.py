"""Profile issue 15's workloads: time, calls of Delta and the hottest functions.

    PYTHONPATH=src python bench/profiles.py                 # every workload
    PYTHONPATH=src python bench/profiles.py campbell whirl  # some of them

For each workload: the least wall time of a few runs (the machine is shared: the
minimum is the least disturbed run), the number of calls of the characteristic
function ``Delta`` and of points evaluated in them (these do not depend on the load),
and the functions with the most own time under cProfile (one run). Run it on two trees
(``PYTHONPATH=<tree>/src``) to compare before and after under the same conditions.
"""

from __future__ import annotations

import cProfile
import io
import pstats
import sys
import time
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import run as bench  # noqa: E402

import rotorbeam as rb  # noqa: E402

ROOT = HERE.parent


def workloads() -> dict:
    paper = rb.load_model(ROOT / "examples" / "kandouci2024.toml")
    long100 = bench.long_rotor()
    top, top_long = bench.top_speed(paper, "kandouci2024"), bench.top_speed(long100)
    pair = bench.anisotropic_models()
    iso, aniso = pair["c2000_isotropic"], pair["c2000_anisotropic"]
    top_a = bench.top_speed(aniso, "c2000_anisotropic")
    disks = [d.x for d in paper.disks]
    return {
        "critical_4": lambda: rb.critical_speeds(paper, count=4),
        "critical_8": lambda: rb.critical_speeds(paper, count=8),
        "whirl": lambda: rb.whirl_frequencies(paper, top, count=4),
        "campbell": lambda: rb.campbell(paper, np.linspace(0, top, 50), count=4),
        "unbalance": lambda: rb.unbalance_response(paper, np.linspace(0, top, 1000), at=disks),
        "critical_map": lambda: rb.critical_speed_map(paper, np.logspace(5, 10, 100), count=4),
        "long_100_campbell": lambda: rb.campbell(long100, np.linspace(0, top_long, 50), count=4),
        "c2000_isotropic_campbell": lambda: rb.campbell(iso, np.linspace(0, top_a, 50), count=4),
        "c2000_anisotropic_campbell": lambda: rb.campbell(
            aniso, np.linspace(0, top_a, 50), count=8
        ),
    }


def _count_calls():
    """Wrap every analysis module's ``characteristic`` to count calls and points."""
    module = sys.modules["rotorbeam.analysis.characteristic"]
    original = module.characteristic
    calls: list[int] = []

    def counted(lay, omega, spin, **options):
        calls.append(int(np.size(omega)))
        return original(lay, omega, spin, **options)

    for name, mod in list(sys.modules.items()):
        if (
            name.startswith("rotorbeam.analysis")
            and getattr(mod, "characteristic", None) is original
        ):
            mod.characteristic = counted
    return calls


def main(names: list[str]) -> None:
    work = workloads()
    calls = _count_calls()
    for name in names or list(work):
        call = work[name]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rb.RotorbeamWarning)
            call()  # imports, first-call work
            repeat = 2 if name in ("critical_map", "long_100_campbell") else 5
            times = []
            for _ in range(repeat):
                start = time.perf_counter()
                call()
                times.append(time.perf_counter() - start)
            calls.clear()
            profile = cProfile.Profile()
            profile.enable()
            call()
            profile.disable()
        stream = io.StringIO()
        stats = pstats.Stats(profile, stream=stream)
        stats.sort_stats("tottime").print_stats(8)
        rows = [
            line
            for line in stream.getvalue().splitlines()
            if line.strip() and line.lstrip()[:1].isdigit() and "/" in line or "{" in line
        ]
        print(
            f"## {name}: {min(times) * 1e3:.1f} ms (least of {repeat}), "
            f"{len(calls)} calls of Delta, {sum(calls)} points"
        )
        print("   ncalls  tottime  cumtime  function")
        for line in rows[:8]:
            parts = line.split(None, 5)
            if len(parts) == 6:
                where = parts[5].replace(str(ROOT) + "/src/", "").replace(str(ROOT) + "/", "")
                where = where.split("site-packages/")[-1]
                print(f"   {parts[0]:>6} {parts[1]:>8} {parts[3]:>8}  {where}")
        print(flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
