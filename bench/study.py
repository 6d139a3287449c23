"""Design-study throughput: samples per second on the paper's rotor, 1 and 2 workers, Dask.

The study: the paper's rotor (examples/kandouci2024.toml, k = 1e8 N/m, c = 1e4 N s/m),
every bearing's stiffness lognormal (median 1e8 N/m, sigma 0.1) and the middle disk's
mass a truncated normal (4.77 +- 0.1 kg, within +-5 %), Latin hypercube; per sample 3
forward + 3 backward damped critical speeds with their log decrements and the peak
unbalance response (rotorbeam.resonance_peaks on the default 201-point sweep); no
stress, no API checks. Each engine runs the same samples into a fresh folder; the
times include starting the worker processes (the Dask cluster is started before the
clock starts: its workers are the user's existing cluster).

    python bench/study.py [--samples N] [--one-worker N] [--no-dask]

Prints and writes bench/study.json: samples per second on 1 and 2 local workers, the
scaling ratio, the Dask path's overhead per sample against the local one at 2
workers, the projected time of 1000 samples on 2 workers (target: under 60 s), and
the machine's load average (other engineers share these 2 cores: say so with the
numbers). The CPU seconds of each local run (this process and its workers, from
``getrusage``) are counted too: spread over 2 cores they estimate the run's time on an
idle 2-core machine. Also the CPU time of one sample in this process
(``time.process_time`` over ``--cpu-samples`` samples, after one to warm up). Other
work on the machine slows the wall clock far more than the CPU time (which it still
inflates, through shared caches and cores), so the CPU numbers are the better guide
to a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDY = """
model = "{model}"
[[parameters]]
name = "k"
set = ["bearings[*].k"]
distribution = {{ kind = "lognormal", median = 1e8, sigma = 0.1 }}
[[parameters]]
name = "m2"
set = ["disks[2].mass"]
distribution = {{ kind = "truncnormal", mean = 4.77, std = 0.1, low = 4.53, high = 5.01 }}
[sampling]
method = "lhs"
samples = {samples}
seed = 1
[outputs]
critical_speeds = 3
peak_response = true
max_stress = false
"""


def _study(folder: Path, samples: int):
    from rotorbeam.study import load_study

    path = folder / f"bench_{samples}.toml"
    model = (ROOT / "examples" / "kandouci2024.toml").as_posix()
    path.write_text(STUDY.format(model=model, samples=samples))
    return load_study(path)


def _cpu() -> float:
    """CPU seconds (user + system) of this process and its reaped children so far."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(study, out: Path, **options) -> tuple[float, object, float]:
    """Wall seconds, the run, and the CPU seconds of this process and of the local
    workers (reaped when the run ends; a Dask cluster's workers are not counted)."""
    from rotorbeam.study import run_study

    cpu = _cpu()
    start = time.perf_counter()
    run = run_study(study, out, progress=True, **options)
    seconds = time.perf_counter() - start
    cpu = _cpu() - cpu
    failed = run.results.text["status"].count("failed")
    print(
        f"  {run.engine.kind} x{run.engine.workers}: {seconds:.1f} s ({cpu:.1f} CPU s), "
        f"{failed} failed",
        flush=True,
    )
    return seconds, run, cpu


def _cpu_per_sample(study, count: int) -> float:
    """CPU seconds of one sample evaluated in this process, set up as a worker (one
    thread); the first sample, to warm up, is not counted."""
    from rotorbeam.study.evaluate import evaluate_sample
    from rotorbeam.study.run import _configure_worker
    from rotorbeam.study.sampling import samples

    _configure_worker()
    values = samples(study)
    count = min(count, len(values) - 1)
    evaluate_sample(study, 0, values[0])
    start = time.process_time()
    for i in range(1, count + 1):
        evaluate_sample(study, i, values[i])
    return (time.process_time() - start) / count


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200, help="samples on 2 workers")
    parser.add_argument("--one-worker", type=int, default=100, help="samples on 1 worker")
    parser.add_argument("--no-dask", action="store_true")
    parser.add_argument("--cpu-samples", type=int, default=20, help="samples timed in-process")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT / "src"))
    import numpy as np

    load_before = os.getloadavg()
    result: dict[str, object] = {"load_average_before": load_before}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        one = _study(folder, args.one_worker)
        two = _study(folder, args.samples)
        print(f"1 worker, {args.one_worker} samples", flush=True)
        t1, _, cpu1 = _timed(one, folder / "one", workers=1)
        print(f"2 workers, {args.samples} samples", flush=True)
        t2, local, cpu2 = _timed(two, folder / "two", workers=2)
        rate1, rate2 = args.one_worker / t1, args.samples / t2
        result.update(
            samples_one_worker=args.one_worker,
            seconds_one_worker=t1,
            samples_per_second_1=rate1,
            samples_two_workers=args.samples,
            seconds_two_workers=t2,
            samples_per_second_2=rate2,
            scaling_ratio=rate2 / rate1,
            projected_1000_samples_2_workers_s=1000.0 / rate2,
            cpu_seconds_one_worker=cpu1,
            cpu_seconds_two_workers=cpu2,
            # The run's CPU (workers, start-up and storage) spread over 2 idle cores.
            projected_1000_samples_2_idle_cores_s=1000.0 / args.samples * cpu2 / 2,
        )
        if not args.no_dask:
            import distributed

            with distributed.LocalCluster(
                n_workers=2,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=50,
            ) as cluster:
                print(f"dask, 2 workers, {args.samples} samples", flush=True)
                td, dask, _ = _timed(two, folder / "dask", scheduler=cluster.scheduler_address)
            same = all(
                np.array_equal(dask.results.arrays[k], v, equal_nan=True)
                for k, v in local.results.arrays.items()
            )
            result.update(
                seconds_dask_2_workers=td,
                dask_overhead_per_sample_s=(td - t2) / args.samples,
                dask_equals_local=same,
            )
        # Last: it sets this process up as a worker is (one thread).
        cpu = _cpu_per_sample(two, args.cpu_samples)
        print(f"CPU time of one sample, in-process: {cpu:.4f} s", flush=True)
        result.update(
            cpu_seconds_per_sample=cpu,
            projected_1000_samples_2_workers_from_cpu_s=1000.0 * cpu / 2,
        )
    result["load_average_after"] = os.getloadavg()
    result["cores"] = os.cpu_count()
    for key, value in result.items():
        print(f"{key}: {value}")
    (ROOT / "bench" / "study.json").write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
