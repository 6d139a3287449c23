"""Times of the torsional analyses (rotorbeam.torsion): ``python bench/torsion.py``.

Workloads: the natural frequencies of Friswell's example 5.9.1 (6 roots), of the example
train (examples/torsion/train.toml, 6 roots) and of a seeded random 300-segment shaft
with 30 disks (20 roots); the forced response of the train at 1000 frequencies. Each is
repeated for at least a second; the median and the least of the repeats are printed.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

import rotorbeam as rb
from rotorbeam.model import Disk, Material, Segment
from rotorbeam.torsion import Excitation, Shaft, forced_response

ROOT = Path(__file__).resolve().parents[1]


def _long_shaft() -> Shaft:
    steel = Material(E=211e9, G=81.2e9, rho=7810.0)
    rng = np.random.default_rng(1)
    segments = [
        Segment(float(rng.uniform(0.05, 0.2)), float(rng.uniform(0.03, 0.1)), steel)
        for _ in range(300)
    ]
    length = sum(s.length for s in segments)
    disks = [
        Disk(float(x), 1.0, 0.0, float(j))
        for x, j in zip(rng.uniform(0, length, 30), rng.uniform(0.01, 1.0, 30), strict=True)
    ]
    return Shaft(segments=segments, disks=disks)


def _time(call) -> tuple[float, float, int]:
    call()  # warm
    times: list[float] = []
    start = time.perf_counter()
    while time.perf_counter() - start < 1.0 or len(times) < 3:
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), len(times)


def main() -> None:
    friswell = rb.torsion.load_shaft(ROOT / "examples" / "friswell_5_9_1.toml")
    train = rb.load_train(ROOT / "examples" / "torsion" / "train.toml")
    shaft = _long_shaft()
    frequencies = np.linspace(1.0, 5000.0, 1000)
    workloads = {
        "Friswell 5.9.1, 6 torsional roots": lambda: rb.torsional(friswell, 6),
        "example train, 6 torsional roots": lambda: rb.torsional(train, 6),
        "300 segments + 30 disks, 20 roots": lambda: rb.torsional(shaft, 20),
        "example train, response at 1000 frequencies": lambda: forced_response(
            train, frequencies, [Excitation(0.5, 1e3)], damping_ratio=0.02
        ),
    }
    for name, call in workloads.items():
        median, least, count = _time(call)
        print(f"{name:48s} {1e3 * median:9.2f} ms (least {1e3 * least:.2f} ms, {count} calls)")


if __name__ == "__main__":
    main()
