"""Benchmarks: rotorbeam against ROSS 3.1 on the same models, side by side.

    python bench/run.py              # everything (ROSS included: ~10-20 minutes)
    python bench/run.py --no-ross    # rotorbeam only
    python bench/run.py --quick      # fewer repeats, smaller scaling sweep
    python bench/run.py --only anisotropic   # the anisotropic workloads alone, merged
                                             # into the existing results.json
    python bench/run.py --machines   # then the real machines' rows (bench/machines.py:
                                     # the steam turbine, long rotors to 2000 segments)

Each tool runs in one process on this machine: rotorbeam in this one (its import
time measured apart in a fresh interpreter), ROSS in its own Python 3.13 virtual
environment (tools/ross_bridge.py creates it) through
``bench/ross_workloads.py``, with a mesh of 8 elements per segment. Times are the
median of several warm repeats (rotorbeam's: at least 7, and at least a second of
them, :data:`MIN_TIME`; their least is reported beside), after a first call that pays
for imports, caches and numba compilation (reported apart). Beside each time: the largest relative
difference between the two tools on that workload. Results go to
``bench/results.json`` and the scaling plot to ``bench/scaling.png``.

Workloads (the issue's): unbalance response at 1000 speeds (amplitudes at every
disk); Campbell diagram at 50 speeds with 8 whirl frequencies each (4 forward and 4
backward for rotorbeam, ROSS's 8 lowest); the lowest 8 forward and 8 backward
critical speeds (and, for rotorbeam alone, the 4 + 4 of the paper's tables:
``critical_4``). Models: the paper's rotor (examples/kandouci2024.toml), Friswell
5.9.1 (examples/friswell_5_9_1.toml) and a long rotor of 100 segments, 10 disks and
4 bearings (built below). Where ROSS would take many minutes on the long rotor, it
runs a stated subset of the speeds once and its time is scaled up linearly (its cost
per speed is constant); the table says so. ROSS's critical speeds of the long rotor
are not run (one modal analysis of its 4806 unknowns takes about 110 s here, and
``run_critical_speed`` needs many). A ROSS run longer than ``ROSS_TIMEOUT`` is cut
short and keeps the workloads it finished.

Anisotropic workloads (``c2000_*`` and ``friswell_anisotropic``): the paper's rotor
with c = 2000 N s/m (examples/kandouci2024_c2000.toml) on its isotropic bearings and
on anisotropic cross-coupled ones (:data:`ANISOTROPIC`), and Friswell 5.9.1 on such
bearings (the speed issue's row), unbalance response at 1000 speeds (the
orbit's major semi-axis |A| + |B| at every disk, compared with ROSS's from its x, y
phasors) and Campbell 50 speeds x 8 roots, both tools; ``results["anisotropic"]``
has the doubled (8-unknown) path's cost per speed point against the isotropic one
and the anisotropic rotor's least log decrement at the top speed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import rotorbeam as rb  # noqa: E402

ELEMENTS_PER_SEGMENT = 8
#: Longest ROSS run, s (what it finished by then is kept).
ROSS_TIMEOUT = 3600


# --------------------------------------------------------------------- models


def long_rotor(segments: int = 100, *, disks: int = 10, seed: int = 7) -> rb.Rotor:
    """A long shafting line: ``segments`` stepped segments, ``disks`` disks, 4 bearings."""
    rng = np.random.default_rng(seed)
    steel = rb.Material.from_constants(E=210e9, nu=0.3, rho=7850.0, name="steel")
    pieces = [
        rb.Segment(
            float(rng.uniform(0.08, 0.14)),
            float(rng.choice([0.06, 0.07, 0.08, 0.09])),
            steel,
            inner_diameter=float(rng.choice([0.0, 0.0, 0.02])),
        )
        for _ in range(segments)
    ]
    ends = np.cumsum([0.0] + [p.length for p in pieces])
    length = float(ends[-1])
    every = max(1, segments // disks)
    items = [
        rb.Disk(
            float(ends[every * i + every // 2]),
            20.0 + 5 * (i % 3),
            0.15,
            0.28,
            eccentricity=2e-5,
            phase=0.7 * i,
        )
        for i in range(disks)
    ]
    bearings = [rb.Bearing(length * f, 2e8, 800.0) for f in (0.0, 1 / 3, 2 / 3, 1.0)]
    return rb.Rotor(segments=pieces, disks=items, bearings=bearings, name=f"long {segments}")


#: The anisotropic cross-coupled bearings of the anisotropic workloads, as multiples
#: of the isotropic k, c of examples/kandouci2024_c2000.toml. The skew-symmetric
#: (circulatory) part of the stiffness, (kyz - kzy) / 2 = 0.005 k, is small: with
#: kzy = -0.1 k (0.125 k) this lightly damped rotor (c = 2000 N s/m) has unstable
#: forward modes at every speed above about 80 rad/s (log decrement down to -0.06
#: at 4000 rad/s), and an unstable rotor has no meaningful unbalance response.
ANISOTROPIC = {"kyy": 1.0, "kzz": 0.6, "kyz": 0.15, "kzy": 0.14, "cyy": 1.0, "czz": 1.3}


def anisotropic(rotor: rb.Rotor) -> rb.Rotor:
    """``rotor`` with every isotropic bearing (k, c) made :data:`ANISOTROPIC`."""
    bearings = tuple(
        rb.Bearing(
            b.x,
            **{key: f * (b.k if key.startswith("k") else b.c) for key, f in ANISOTROPIC.items()},
        )
        for b in rotor.bearings
    )
    return dataclasses.replace(rotor, bearings=bearings, name=f"{rotor.name}, anisotropic")


def models() -> dict[str, rb.Rotor]:
    return {
        "kandouci2024": rb.load_model(ROOT / "examples" / "kandouci2024.toml"),
        "friswell_5_9_1": rb.load_model(ROOT / "examples" / "friswell_5_9_1.toml"),
        "long_100": long_rotor(),
        **anisotropic_models(),
    }


def anisotropic_models() -> dict[str, rb.Rotor]:
    """The paper's rotor (c = 2000 N s/m) on its isotropic bearings and on
    :data:`ANISOTROPIC` ones: the doubled (8-unknown) path against the isotropic one;
    and the speed issue's own anisotropic row, Friswell's example 5.9.1 on
    cross-coupled bearings (:data:`ANISOTROPIC` times its k = 1 MN/m and the
    c = 3000 N s/m of its damped variant, example 5.9.5)."""
    base = rb.load_model(ROOT / "examples" / "kandouci2024_c2000.toml")
    friswell = rb.load_model(ROOT / "examples" / "friswell_5_9_5.toml")
    return {
        "c2000_isotropic": base,
        "c2000_anisotropic": anisotropic(base),
        "friswell_anisotropic": anisotropic(friswell),
    }


def anisotropic_label(label: str) -> bool:
    """Whether ``label`` is one of the anisotropic workloads' models (unbalance and
    Campbell only, both tools)."""
    return label.startswith("c2000") or label == "friswell_anisotropic"


def stability(rotor: rb.Rotor, top: float) -> dict:
    """The least log decrement of the rotor's whirl roots at ``top`` (all directions)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        whirl = rb.whirl_frequencies(rotor, top, count=8)
    sets = [getattr(whirl, name) for name in ("forward", "backward", "mixed", "planar")]
    log_dec = np.concatenate([ws.log_dec for ws in sets])
    frequency = np.concatenate([ws.frequency for ws in sets])
    return {
        "speed": top,
        "min_log_dec": float(log_dec.min()),
        "at_frequency": float(frequency[np.argmin(log_dec)]),
        "unstable": int((log_dec < 0).sum()),
    }


#: The model file each benchmark model comes from (its [analysis] speed range).
FILES = {
    "kandouci2024": "kandouci2024",
    "friswell_5_9_1": "friswell_5_9_1",
    "c2000_isotropic": "kandouci2024_c2000",
    "c2000_anisotropic": "kandouci2024_c2000",
    "friswell_anisotropic": "friswell_5_9_5",
}


def top_speed(rotor: rb.Rotor, label: str = "") -> float:
    """The top of the model file's speed range, else 1.2 x its 4th undamped critical speed."""
    if label in FILES:
        speed_range = rb.read_model(ROOT / "examples" / f"{FILES[label]}.toml").options.speed_range
        if speed_range is not None:
            return speed_range[1]
    return 1.2 * float(rb.critical_speeds(rotor.without_damping(), count=4).forward[-1])


# ----------------------------------------------------------------- rotorbeam


#: A workload is repeated at least ``repeat`` times and for at least this long, s (at
#: most :data:`MAX_REPEAT` times): the host's speed moves by up to 2x within minutes,
#: and a median of seven calls of a few ms each (a twentieth of a second) falls into
#: whatever burst of other work is on the machine; a median over a second is steadier.
MIN_TIME = 1.0
MAX_REPEAT = 200


def _timed(call, repeat: int) -> tuple[dict, object]:
    """``call``'s times, s: its first call (imports, caches, numba), the median and least
    of the repeats after it, and how many there were; and its result."""
    start = time.perf_counter()
    result = call()
    first = time.perf_counter() - start
    times: list[float] = []
    while len(times) < repeat or (sum(times) < MIN_TIME and len(times) < MAX_REPEAT):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    timing = {
        "first_s": first,
        "median_s": statistics.median(times),
        "least_s": min(times),
        "repeats": len(times),
    }
    return timing, result


def ours(rotor: rb.Rotor, top: float, repeat: int, *, critical: bool = True) -> dict:
    speeds = np.linspace(0.0, top, 1000)
    disks = [d.x for d in rotor.disks]
    campbell_speeds = np.linspace(0.0, top, 50)
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        timing, result = _timed(lambda: rb.unbalance_response(rotor, speeds, at=disks), repeat)
        out["unbalance"] = {
            **timing,
            "result": result.forward_amplitude.tolist(),
            "major": result.major.tolist(),
            "speeds": speeds.tolist(),
        }
        # 8 branches, as ROSS's 8 frequencies: 4 forward + 4 backward on isotropic
        # supports, the lowest 2 x 4 modes at the first speed on anisotropic ones.
        timing, result = _timed(lambda: rb.campbell(rotor, campbell_speeds, count=4), repeat)
        out["campbell"] = {
            **timing,
            "result": result.frequency.tolist(),
            "direction": list(result.direction),
            "speeds": campbell_speeds.tolist(),
        }
        if not isotropic(rotor):
            # The same diagram on 100 speeds: its cost per speed beyond the first
            # speed's whole search ((t_100 - t_50) / 50; ROSS's is its time / speeds).
            longer = np.linspace(0.0, top, 100)
            timing, _ = _timed(lambda: rb.campbell(rotor, longer, count=4), repeat)
            out["campbell_100"] = timing
        if critical:
            # Issue 15's rows: 8 whirl roots (4 + 4) with log decs at the top speed, and
            # the undamped critical speed map, 100 stiffnesses x 4 modes.
            timing, result = _timed(lambda: rb.whirl_frequencies(rotor, top, count=4), repeat)
            out["whirl"] = {
                **timing,
                "forward": result.forward.eigenvalue.real.tolist(),
                "backward": result.backward.eigenvalue.real.tolist(),
            }
        if critical and rotor.name.startswith("Kandouci"):
            # Issue 29's row: one FRF at 1000 excitation frequencies, a force in y at the
            # middle disk, the response in y and z at every disk, spinning at half the
            # top speed.
            spec = frf_workload(rotor, top)
            timing, result = _timed(
                lambda: rb.frf(
                    rotor,
                    speed=spec["speed"],
                    inputs=(spec["input"], "y"),
                    outputs=spec["outputs"],
                    frequencies=spec["frequencies"],
                ),
                repeat,
            )
            out["frf"] = {**timing, "result_abs_yy": np.abs(result.y[:, :, 0]).tolist()}
            timing, result = _timed(
                lambda: rb.critical_speed_map(rotor, np.logspace(5, 10, 100), count=4),
                max(1, repeat // 3),
            )
            out["critical_map"] = timing
        for work, count in (("critical", 8), ("critical_4", 4)) if critical else ():
            timing, result = _timed(
                lambda count=count: rb.critical_speeds(rotor, count=count), repeat
            )
            out[work] = {
                **timing,
                "forward": result.forward.tolist(),
                "backward": result.backward.tolist(),
            }
    return out


def frf_workload(rotor: rb.Rotor, top: float) -> dict:
    """The FRF row's inputs: spin, input position (the middle disk), outputs (every
    disk) and 1000 excitation frequencies from 0 to the top speed, rad/s."""
    disks = [d.x for d in rotor.disks]
    return {
        "speed": 0.5 * top,
        "input": disks[len(disks) // 2],
        "input_disk": len(disks) // 2,
        "outputs": disks,
        "frequencies": np.linspace(0.0, top, 1000).tolist(),
    }


def isotropic(rotor: rb.Rotor) -> bool:
    return all(b.isotropic for b in rotor.bearings)


def import_time() -> float:
    code = "import time; t = time.perf_counter(); import rotorbeam; print(time.perf_counter() - t)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(done.stdout.strip())


# ---------------------------------------------------------------------- ROSS


def ross(models_: dict[str, rb.Rotor], tops: dict[str, float], repeat: int, quick: bool):
    from ross_bridge import ensure_ross, rotor_request

    python, reason = ensure_ross(install=True)
    if python is None:
        return None, reason
    specs = []
    for label, rotor in models_.items():
        top = tops[label]
        long = label.startswith("long")
        specs.append(
            {
                "label": label,
                "rotor": rotor_request(rotor, elements_per_segment=ELEMENTS_PER_SEGMENT)["rotor"],
                "elements_per_segment": ELEMENTS_PER_SEGMENT,
                "workloads": {
                    "unbalance": {
                        "speeds": np.linspace(0.0, top, 1000).tolist(),
                        "limit": 20 if long else (200 if quick else None),
                        "repeat": 1 if long else repeat,
                    },
                    "campbell": {
                        "speeds": np.linspace(0.0, top, 50).tolist(),
                        "frequencies": 8,
                        "limit": 5 if long else None,
                        "repeat": 0 if long else repeat,
                    },
                },
            }
        )
        if not long and not anisotropic_label(label):
            # The anisotropic workloads are unbalance and Campbell only.
            # On the long rotor (4806 unknowns in ROSS) one ROSS modal analysis takes
            # about 110 s here, and run_critical_speed needs many: not run.
            specs[-1]["workloads"]["critical"] = {"count": 8, "rtol": 1e-6, "repeat": 1}
        if label == "kandouci2024":
            # Issue 29: ROSS's run_freq_response on the same frequencies (its time; the
            # values are not compared: how ROSS 3.1 sets the spin of an FRF was not
            # checked here, no ROSS being installed when this row was added).
            specs[-1]["workloads"]["frf"] = {
                **frf_workload(rotor, top),
                "limit": 100 if quick else None,
                "repeat": 1,
            }
    data, cut, wall = run_ross(python, specs)
    if data is None:
        return None, f"ROSS finished no workload in {ROSS_TIMEOUT} s"
    data["wall_s"] = wall
    if cut:
        data["cut_short"] = f"stopped after {ROSS_TIMEOUT} s; later workloads missing"
    return data, ""


def run_ross(python: Path, specs: list[dict]) -> tuple[dict | None, bool, float]:
    """Run ``bench/ross_workloads.py`` on ``specs`` in ROSS's environment.

    Returns its output (None if it finished nothing), whether it was cut short at
    :data:`ROSS_TIMEOUT` (it keeps what it finished), and the wall time, s.
    """
    with tempfile.TemporaryDirectory() as tmp:
        request, result = Path(tmp) / "in.json", Path(tmp) / "out.json"
        request.write_text(json.dumps({"models": specs}))
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        start = time.perf_counter()
        try:
            subprocess.run(
                [str(python), str(ROOT / "bench" / "ross_workloads.py"), str(request), str(result)],
                env=env,
                capture_output=True,
                text=True,
                check=True,
                timeout=ROSS_TIMEOUT,
            )
            cut = False
        except subprocess.TimeoutExpired:
            cut = True
        wall = time.perf_counter() - start
        data = json.loads(result.read_text()) if result.exists() else None
    return data, cut, wall


# ------------------------------------------------------------------ accuracy


def unbalance_difference(
    ours_: dict, theirs: dict | list, limit: int | None, key: str = "forward"
) -> float:
    """Largest |A_ross - A_ours| over speeds and disks, relative to each disk's peak.

    ``key``: ``"forward"`` compares the forward whirl amplitudes |A|, ``"major"`` the
    orbits' major semi-axes |A| + |B| (anisotropic supports)."""
    mine = ours_["result"] if key == "forward" else ours_[key]
    a = np.array(mine)[: limit or None]
    b = np.array(theirs[key] if isinstance(theirs, dict) else theirs)
    peak = np.abs(np.array(mine)).max(axis=0)
    return float((np.abs(a - b) / peak).max())


def nearest_difference(values: list[float], reference: list[float]) -> float:
    """Largest relative distance from each of ``values`` to the nearest of ``reference``.

    Only the values within the reference's range are compared: the two tools' sets of
    "lowest" frequencies differ at the top (ours are the lowest 4 of each direction,
    ROSS's the lowest 8 of both together), and a value above all of ROSS's has no
    counterpart to compare with.
    """
    reference = np.asarray([r for r in reference if r and np.isfinite(r)])
    if reference.size == 0 or not values:
        return float("nan")
    top = reference.max() * (1 + 1e-3)
    common = [v for v in values if 0 < v <= top]
    if not common:
        return float("nan")
    return float(max(np.min(np.abs(reference - v)) / v for v in common))


def campbell_difference(ours_: dict, theirs: dict, limit: int | None) -> float:
    ours_f = np.array(ours_["result"])[: limit or None]
    wd = np.array(theirs["wd"])
    worst = 0.0
    for k in range(ours_f.shape[0]):
        values = [v for v in ours_f[k] if np.isfinite(v) and v > 1e-6]
        worst = max(worst, nearest_difference(values, list(wd[k])))
    return worst


# ------------------------------------------------------------------- scaling


def scaling(quick: bool) -> dict:
    counts = [10, 20, 50, 100, 200] if quick else [10, 20, 50, 100, 200, 400]
    speeds = np.linspace(1.0, 2000.0, 200)
    per_point = []
    for n in counts:
        rotor = long_rotor(n, disks=max(1, n // 10))
        rb.unbalance_response(rotor, speeds[:10])
        times = []
        for _ in range(3):
            start = time.perf_counter()
            rb.unbalance_response(rotor, speeds, at=[d.x for d in rotor.disks])
            times.append(time.perf_counter() - start)
        per_point.append(statistics.median(times) / speeds.size)
    slope, intercept = np.polyfit(counts, per_point, 1)
    fitted = slope * np.array(counts) + intercept
    r2 = 1 - np.sum((np.array(per_point) - fitted) ** 2) / np.sum(
        (np.array(per_point) - np.mean(per_point)) ** 2
    )
    log_slope = float(np.polyfit(np.log(counts[2:]), np.log(per_point[2:]), 1)[0])
    memory = []
    for n in (50, 200):
        rotor = long_rotor(n, disks=max(1, n // 10))
        for size in (200, 1000):
            grid = np.linspace(1.0, 2000.0, size)
            tracemalloc.start()
            rb.unbalance_response(rotor, grid, at=[d.x for d in rotor.disks])
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            memory.append(
                {
                    "segments": n,
                    "speeds": size,
                    "peak_bytes": peak,
                    "bytes_per_segment_speed": peak / (n * size),
                }
            )
    return {
        "segments": counts,
        "time_per_point_s": per_point,
        "fit_slope_s": slope,
        "fit_intercept_s": intercept,
        "r2": float(r2),
        "log_log_slope": log_slope,
        "memory": memory,
    }


def ross_scaling(quick: bool) -> dict | None:
    from ross_bridge import ensure_ross, rotor_request

    python, _ = ensure_ross(install=False)
    if python is None:
        return None
    counts = [10, 20, 50] if quick else [10, 20, 50, 100]
    speeds = np.linspace(1.0, 2000.0, 10).tolist()
    specs = [
        {
            "label": f"long_{n}",
            "rotor": rotor_request(
                long_rotor(n, disks=max(1, n // 10)), elements_per_segment=ELEMENTS_PER_SEGMENT
            )["rotor"],
            "elements_per_segment": ELEMENTS_PER_SEGMENT,
            # The first call of the first model pays for numba's compilation: repeat those.
            "workloads": {"unbalance": {"speeds": speeds, "repeat": 1 if n < 100 else 0}},
        }
        for n in counts
    ]
    data, _, _ = run_ross(python, specs)  # cut short: keep the sizes it finished
    if data is None:
        return None
    per_point, counts = [], []
    for entry in data["models"]:
        work = entry["workloads"].get("unbalance")
        if not work or "error" in work:
            continue
        counts.append(int(entry["label"].split("_")[1]))
        per_point.append(statistics.median(work["times_s"] or [work["first_s"]]) / len(speeds))
    return {"segments": counts, "time_per_point_s": per_point}


def plot(scale: dict, ross_scale: dict | None, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    ax.loglog(
        scale["segments"],
        np.array(scale["time_per_point_s"]) * 1e6,
        "o-",
        label="rotorbeam (exact, no mesh)",
    )
    if ross_scale:
        ax.loglog(
            ross_scale["segments"],
            np.array(ross_scale["time_per_point_s"]) * 1e6,
            "s-",
            label=f"ROSS 3.1 ({ELEMENTS_PER_SEGMENT} elements per segment)",
        )
    n = np.array(scale["segments"], dtype=float)
    ax.loglog(
        n,
        (scale["fit_slope_s"] * n + scale["fit_intercept_s"]) * 1e6,
        "k:",
        lw=1,
        label=f"linear fit (R$^2$ = {scale['r2']:.4f})",
    )
    ax.set_xlabel("segments [-]")
    ax.set_ylabel("time per speed point [µs]")
    ax.set_title("Unbalance response: cost per speed point")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=150)
    plt.close(fig)


# ---------------------------------------------------------------------- main


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-ross", action="store_true", help="rotorbeam only")
    parser.add_argument("--quick", action="store_true", help="fewer repeats and sizes")
    parser.add_argument(
        "--only",
        choices=["anisotropic"],
        help="run only these workloads and merge them into the existing --output "
        "(the other models' rows and the scaling study are kept from it)",
    )
    parser.add_argument("--output", default=str(ROOT / "bench" / "results.json"))
    parser.add_argument(
        "--machines",
        action="store_true",
        help="also the real machines' rows (bench/machines.py, rotorbeam only)",
    )
    args = parser.parse_args(argv)
    repeat = 3 if args.quick else 7
    models_ = anisotropic_models() if args.only else models()
    tops = {label: top_speed(rotor, label) for label, rotor in models_.items()}
    results: dict = {
        "machine": {
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
            "load_average_before": os.getloadavg()[0],
        },
        "rotorbeam": {"version": rb.__version__, "import_s": import_time(), "models": {}},
    }
    for label, rotor in models_.items():
        results["rotorbeam"]["models"][label] = ours(
            rotor, tops[label], repeat, critical=not anisotropic_label(label)
        )
        results["rotorbeam"]["models"][label]["top_speed"] = tops[label]
    if not args.no_ross:
        data, reason = ross(models_, tops, max(1, repeat // 2), args.quick)
        results["ross"] = data if data is not None else {"unavailable": reason}
    results["machine"]["load_average_after"] = os.getloadavg()[0]
    results["anisotropic"] = anisotropic_summary(results, models_, tops)
    rows = table(results)
    if args.only:
        results, rows = merge(Path(args.output), results, rows)
    else:
        results["scaling"] = {"rotorbeam": scaling(args.quick)}
        if not args.no_ross and "unavailable" not in results.get("ross", {}):
            results["scaling"]["ross"] = ross_scaling(args.quick)
        plot(
            results["scaling"]["rotorbeam"],
            results["scaling"].get("ross"),
            ROOT / "bench" / "scaling.png",
        )
    results["table"] = rows
    Path(args.output).write_text(json.dumps(compact(results), indent=1, default=float))
    print(render(rows, results))
    if args.machines:
        # Its own process (it imports this module for the long rotors).
        subprocess.run([sys.executable, str(ROOT / "bench" / "machines.py")], check=True)
    return 0


def anisotropic_summary(results: dict, models_: dict[str, rb.Rotor], tops: dict) -> dict | None:
    """The doubled path against the isotropic one on the same rotor, per speed point;
    the anisotropic rotor's stability at the top speed; and each anisotropic Campbell
    diagram against ROSS's, whole and per speed (the speed issue's targets)."""
    mine = results["rotorbeam"]["models"]
    if "c2000_anisotropic" not in mine or "c2000_isotropic" not in mine:
        return None
    out: dict = {
        "bearings": {"multiples_of_k_c": ANISOTROPIC},
        "stability_at_top": stability(models_["c2000_anisotropic"], tops["c2000_anisotropic"]),
        "per_point": {},
        "campbell_vs_ross": {},
    }
    for work, points in (("unbalance", 1000), ("campbell", 50)):
        iso = mine["c2000_isotropic"][work]["median_s"] / points
        aniso = mine["c2000_anisotropic"][work]["median_s"] / points
        out["per_point"][work] = {
            "isotropic_s": iso,
            "anisotropic_s": aniso,
            "ratio": aniso / iso,
            "target_ratio": 3.0,
        }
    ross_models = {m["label"]: m for m in results.get("ross", {}).get("models", [])}
    for label, entry in mine.items():
        if "campbell_100" not in entry:
            continue
        whole = entry["campbell"]["median_s"]
        per_speed = (entry["campbell_100"]["median_s"] - whole) / 50
        row = {"whole_s": whole, "per_speed_s": per_speed}
        theirs = ross_models.get(label, {}).get("workloads", {}).get("campbell")
        if theirs and "error" not in theirs:
            ross_per_speed = (
                statistics.median(theirs["times_s"] or [theirs["first_s"]]) / (theirs["points"])
            )
            row.update(
                ross_whole_s=50 * ross_per_speed,
                ross_per_speed_s=ross_per_speed,
                whole_speedup=50 * ross_per_speed / whole,
                per_speed_speedup=ross_per_speed / per_speed,
                targets={"whole_speedup": 50, "per_speed_speedup": 100},
            )
        out["campbell_vs_ross"][label] = row
    return out


def merge(path: Path, new: dict, rows: list[dict]) -> tuple[dict, list[dict]]:
    """``new`` (a partial run) merged into the results in ``path``: its models replace
    theirs, everything else (other models, rows, the scaling study) is kept."""
    if not path.exists():
        return new, rows
    old = json.loads(path.read_text())
    labels = set(new["rotorbeam"]["models"])
    merged = dict(old)
    merged["rotorbeam"] = dict(old.get("rotorbeam", {}))
    merged["rotorbeam"]["models"] = {
        **{k: v for k, v in old.get("rotorbeam", {}).get("models", {}).items() if k not in labels},
        **new["rotorbeam"]["models"],
    }
    if "ross" in new:
        merged_ross = dict(old.get("ross", {}))
        kept = [m for m in merged_ross.get("models", []) if m["label"] not in labels]
        merged_ross["models"] = kept + new["ross"].get("models", [])
        merged_ross["partial_runs"] = merged_ross.get("partial_runs", []) + [
            {k: v for k, v in new["ross"].items() if k != "models"}
        ]
        merged["ross"] = merged_ross
    merged["anisotropic"] = new["anisotropic"]
    merged.setdefault("partial_machine", []).append(new["machine"])
    kept_rows = [r for r in old.get("table", []) if r["model"] not in labels]
    return merged, kept_rows + rows


def compact(results: dict) -> dict:
    """``results`` without the raw result arrays (they served the comparison only)."""

    def strip(node):
        if isinstance(node, dict):
            return {k: strip(v) for k, v in node.items() if k not in ("result", "speeds", "major")}
        if isinstance(node, list):
            return [strip(v) for v in node]
        return node

    return strip(results)


def table(results: dict) -> list[dict]:
    rows = []
    ross_models = {m["label"]: m for m in results.get("ross", {}).get("models", [])}
    for label, mine in results["rotorbeam"]["models"].items():
        # critical_4: the 4 + 4 of the paper's tables, timed for rotorbeam only.
        works = ("unbalance", "campbell", "critical", "critical_4", "whirl", "critical_map", "frf")
        for work in works:
            if work not in mine:
                continue
            row = {
                "model": label,
                "workload": work,
                "rotorbeam_s": mine[work]["median_s"],
                "rotorbeam_first_s": mine[work]["first_s"],
                "rotorbeam_least_s": mine[work].get("least_s"),
                "rotorbeam_repeats": mine[work].get("repeats"),
            }
            theirs = ross_models.get(label, {}).get("workloads", {}).get(work)
            if theirs and "error" not in theirs:
                measured = statistics.median(theirs["times_s"] or [theirs["first_s"]])
                full = {"unbalance": 1000, "campbell": 50, "frf": 1000}.get(work)
                scale = full / theirs["points"] if full and theirs["points"] else 1.0
                row.update(
                    ross_s=measured * scale,
                    ross_first_s=theirs["first_s"],
                    ross_extrapolated=scale != 1.0,
                    ross_points=theirs["points"],
                )
                row["speedup"] = row["ross_s"] / row["rotorbeam_s"]
                if work == "unbalance":
                    key = "major" if label.endswith("anisotropic") else "forward"
                    row["difference"] = unbalance_difference(
                        mine[work], theirs["result"], theirs["points"], key
                    )
                    row["compared"] = key
                elif work == "frf":
                    pass  # time only (see ross())
                elif work == "campbell":
                    row["difference"] = campbell_difference(
                        mine[work], theirs["result"], theirs["points"]
                    )
                else:
                    ours_all = mine[work]["forward"] + mine[work]["backward"]
                    row["difference"] = nearest_difference(ours_all, theirs["result"]["wd"])
            elif theirs:
                row["ross_error"] = theirs["error"]
            rows.append(row)
    return rows


#: Issue 15's targets (rotorbeam time, s) for (model, workload); the paper rotor is
#: kandouci2024, the 100-segment rotor long_100.
TARGETS = {
    ("kandouci2024", "critical_4"): 5e-3,
    ("kandouci2024", "critical"): 12e-3,
    ("kandouci2024", "whirl"): 5e-3,
    ("kandouci2024", "campbell"): 50e-3,
    ("kandouci2024", "unbalance"): 15e-3,
    ("kandouci2024", "critical_map"): 0.3,
    ("long_100", "campbell"): 0.4,
}
#: Issue 29's target: the FRF row at least this many times faster than ROSS's.
FRF_SPEEDUP = 1000


def render(rows: list[dict], results: dict) -> str:
    lines = [
        f"{'model':<16} {'workload':<12} {'rotorbeam':>11} {'least':>11} {'ROSS':>12} "
        f"{'speed-up':>9} {'max rel diff':>13} {'target':>10}",
        "-" * 101,
    ]
    for row in rows:
        ross_time = row.get("ross_s")
        mark = "*" if row.get("ross_extrapolated") else " "
        target = TARGETS.get((row["model"], row["workload"]))
        lines.append(
            f"{row['model']:<16} {row['workload']:<12} {row['rotorbeam_s'] * 1e3:>8.2f} ms "
            + (
                f"{row['rotorbeam_least_s'] * 1e3:>8.2f} ms "
                if row.get("rotorbeam_least_s") is not None
                else f"{'-':>11} "
            )
            + (f"{ross_time:>10.3f} s{mark}" if ross_time is not None else f"{'-':>12}")
            + (f" {row['speedup']:>8.0f}x" if "speedup" in row else f" {'-':>9}")
            + (f" {row['difference']:>13.2e}" if "difference" in row else f" {'':>13}")
            + (
                f" {'<' + format(target * 1e3, 'g') + ' ms':>9}"
                + (" met" if row["rotorbeam_s"] < target else " MISSED")
                if target is not None
                else ""
            )
        )
    lines.append(
        f"rotorbeam: median and least of at least {MIN_TIME:g} s of repeats (at most "
        f"{MAX_REPEAT}), wall time; targets are on the median"
    )
    lines.append("* ROSS ran a subset of the speeds; its time is scaled to the full workload.")
    lines.append(
        "frf: 1000 excitation frequencies, a y force at the middle disk, y and z at every "
        f"disk, spin half the top speed (target: >= {FRF_SPEEDUP}x ROSS's run_freq_response)"
    )
    lines.append(
        "whirl: 4 + 4 roots with log decs at the top speed; critical_map: 100 stiffnesses x "
        "4 modes (kandouci2024); ROSS has neither workload in this bench"
    )
    mine = results["rotorbeam"]
    lines.append(
        f"rotorbeam import: {mine['import_s']:.2f} s; first calls (caches, imports) in results.json"
    )
    if results.get("ross", {}).get("cut_short"):
        lines.append(f"ROSS run {results['ross']['cut_short']}")
    lines.append(
        "rotorbeam runs on one BLAS thread; ROSS on its default (all cores), as a user runs it"
    )
    if "ross" in results and "import_s" in results["ross"]:
        lines.append(
            f"ROSS import: {results['ross']['import_s']:.1f} s; first calls include "
            "numba compilation"
        )
    aniso = results.get("anisotropic")
    if aniso:
        for work, entry in aniso["per_point"].items():
            lines.append(
                f"doubled (anisotropic) vs isotropic path, {work}, per speed point: "
                f"{entry['anisotropic_s'] * 1e6:.0f} us vs {entry['isotropic_s'] * 1e6:.0f} us "
                f"= {entry['ratio']:.2f}x (target <= 3x)"
            )
        for label, entry in aniso.get("campbell_vs_ross", {}).items():
            line = (
                f"{label} Campbell 50 x 8: {entry['whole_s'] * 1e3:.0f} ms, per speed beyond "
                f"the first {entry['per_speed_s'] * 1e3:.2f} ms"
            )
            if "ross_whole_s" in entry:
                line += (
                    f"; ROSS {entry['ross_whole_s']:.2f} s, {entry['ross_per_speed_s'] * 1e3:.0f}"
                    f" ms per speed: {entry['whole_speedup']:.0f}x whole (target >= 50x), "
                    f"{entry['per_speed_speedup']:.0f}x per speed (target >= 100x)"
                )
            lines.append(line)
        st = aniso["stability_at_top"]
        lines.append(
            f"anisotropic rotor at {st['speed']:g} rad/s: least log decrement "
            f"{st['min_log_dec']:.3g} ({st['unstable']} unstable roots)"
        )
    scale = results["scaling"]["rotorbeam"]
    lines.append(
        f"rotorbeam cost per speed point vs segments {scale['segments']}: linear fit "
        f"R^2 = {scale['r2']:.4f}, log-log slope {scale['log_log_slope']:.2f} (50+ segments)"
    )
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
