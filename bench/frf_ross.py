"""One FRF of the paper rotor against ROSS 3.1 (issue 29's speed row), on its own.

``python bench/frf_ross.py``: rotorbeam's ``rb.frf`` at 1000 excitation frequencies (the
spin, input and outputs of ``bench/run.py``'s ``frf`` row: half the top speed, a y force
at the middle disk, y and z at every disk), repeated for at least 3 s; then ROSS 3.1's
``Rotor.run_freq_response`` on the same model meshed as ``bench/run.py`` meshes it (8
elements per segment), on the first 100 of the frequencies, its time scaled to 1000.
ROSS runs in its own environment (``tools/ross_bridge.py``; built on first use).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "bench"), str(ROOT / "tools")]

import run as bench  # noqa: E402

import rotorbeam as rb  # noqa: E402

from ross_bridge import ensure_ross, rotor_request  # noqa: E402

ROSS_FREQUENCIES = 100


def main() -> int:
    rotor = bench.models()["kandouci2024"]
    spec = bench.frf_workload(rotor, bench.top_speed(rotor, "kandouci2024"))
    frequencies = np.asarray(spec["frequencies"])

    def ours():
        return rb.frf(
            rotor,
            speed=spec["speed"],
            inputs=(spec["input"], "y"),
            outputs=spec["outputs"],
            frequencies=frequencies,
        )

    ours()  # compiled code loaded
    times: list[float] = []
    end = time.perf_counter() + 3.0
    while time.perf_counter() < end or len(times) < 7:
        start = time.perf_counter()
        ours()
        times.append(time.perf_counter() - start)
    request = [
        {
            "label": "kandouci2024",
            "rotor": rotor_request(rotor, elements_per_segment=bench.ELEMENTS_PER_SEGMENT)["rotor"],
            "elements_per_segment": bench.ELEMENTS_PER_SEGMENT,
            "workloads": {"frf": {**spec, "limit": ROSS_FREQUENCIES, "repeat": 1}},
        }
    ]
    python, message = ensure_ross()
    if python is None:
        print(f"no ROSS: {message}", file=sys.stderr)
        return 1
    data, _, _ = bench.run_ross(python, request)
    if data is None:
        print("ROSS finished nothing", file=sys.stderr)
        return 1
    theirs = data["models"][0]["workloads"]["frf"]
    ross_1000 = min(theirs["times_s"]) * frequencies.size / theirs["points"]
    median = float(np.median(times))
    print(
        json.dumps(
            {
                "rotorbeam_median_s": median,
                "rotorbeam_least_s": min(times),
                "rotorbeam_calls": len(times),
                "ross_version": data["ross_version"],
                "ross_s_per_100": min(theirs["times_s"]),
                "ross_s_for_1000": ross_1000,
                "speed_up_median": ross_1000 / median,
            },
            indent=1,
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
