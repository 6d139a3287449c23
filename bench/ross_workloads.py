"""The benchmark's workloads in ROSS: ``python ross_workloads.py IN.json OUT.json``.

Runs INSIDE the ROSS virtual environment (see tools/ross_bridge.py), in
one process for all models, and must not import rotorbeam. The models are built by
tools/ross_runner.py's ``build_mesh``/``build_rotor`` (the same mapping as
the validation suite, bearings isotropic or full 2x2 matrices, possibly over speed);
each workload calls ROSS's own public analysis the way a user would:

- ``unbalance``: ``Rotor.run_unbalance_response`` for all unbalanced disks over the
  speeds (chunked so that ROSS's per-speed full inverses fit in memory), at every
  disk: the forward and backward whirl amplitudes ``|A|``, ``|B|``, the orbit's major
  semi-axis ``|A| + |B|`` and the amplitudes of our ``y`` and ``z`` (ROSS's x, y);
- ``campbell``: ``Rotor.run_campbell(speeds, frequencies=N)`` (damped frequencies);
- ``critical``: ``Rotor.run_critical_speed(num_modes=..., rtol=...)``;
- ``frf``: ``Rotor.run_freq_response`` over the frequencies (its keyword for them and
  for the spin found from its signature: not run against ROSS 3.1 when written), the
  receptances from the input disk's x to every disk's x and y.

Each workload is called once (the first call: numba compilation and caches) and then
``repeat`` times (0: the first call is the only one), clearing ROSS's per-instance
caches before each call so that every repeat does the work. When ``limit`` is given
for a workload, only that many speeds are computed and the time is reported for them
(the caller scales it). The output is rewritten after every workload, so that a run
cut short keeps what it finished.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

import ross_runner  # noqa: E402  (the validation suite's model mapping, in tools/)


def _timed(call, repeat, model):
    ross_runner.clear_caches(model)
    start = time.perf_counter()
    result = call()
    first = time.perf_counter() - start
    times = []
    for _ in range(repeat):
        ross_runner.clear_caches(model)
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return result, first, times


def unbalance(model, mesh, rotor, speeds):
    import numpy as np

    dof = model.number_dof
    disks = [
        (n, float(d["mass"]) * float(d.get("eccentricity", 0.0)), float(d.get("phase", 0.0)))
        for n, d in zip(mesh["disk_nodes"], rotor["disks"], strict=True)
    ]
    unbalanced = [u for u in disks if u[1] != 0.0]
    X = np.zeros((len(speeds), len(disks)), dtype=complex)
    Y = np.zeros_like(X)
    chunk = max(1, int(2e8 // (48 * model.ndof**2)))
    for start in range(0, len(speeds), chunk):
        part = np.asarray(speeds[start : start + chunk])
        ross_runner.clear_caches(model)
        response = model.run_unbalance_response(
            node=[u[0] for u in unbalanced],
            unbalance_magnitude=[u[1] for u in unbalanced],
            unbalance_phase=[u[2] for u in unbalanced],
            speed_range=part,
        )
        resp = response.forced_resp
        for j, (n, _, _) in enumerate(disks):
            X[start : start + len(part), j] = resp[dof * n + 0, :]
            Y[start : start + len(part), j] = resp[dof * n + 1, :]
    # Our y, z are ROSS's x, y: w_y + j w_z = A e^{j Omega t} + B e^{-j Omega t}.
    forward = np.abs((X + 1j * Y) / 2.0)
    backward = np.abs((np.conj(X) + 1j * np.conj(Y)) / 2.0)
    return {
        "forward": forward.tolist(),
        "backward": backward.tolist(),
        "major": (forward + backward).tolist(),
        "y": np.abs(X).tolist(),
        "z": np.abs(Y).tolist(),
    }


def campbell(model, speeds, frequencies):
    import numpy as np

    result = model.run_campbell(np.asarray(speeds), frequencies=frequencies)
    wd = np.asarray(result.wd)  # (speeds, frequencies)
    whirl = np.asarray(result.whirl_values)
    return {"wd": wd.tolist(), "whirl": whirl.tolist()}


def critical(model, count, rtol):
    result = model.run_critical_speed(num_modes=4 * count + 8, rtol=rtol)
    wd = [float(v) for v in result.wd()]
    whirl = [str(w) for w in result.whirl_direction]
    return {"wd": wd, "whirl": whirl}


def frf(model, mesh, task, frequencies):
    import inspect

    import numpy as np

    omega = np.asarray(frequencies)
    parameters = inspect.signature(model.run_freq_response).parameters
    for name in ("frequency", "frequency_range", "speed_range"):
        if name in parameters:
            options = {name: omega}
            break
    else:
        raise TypeError("run_freq_response takes none of frequency, frequency_range, speed_range")
    if "speed" in parameters:
        options["speed"] = task["speed"]
    response = model.run_freq_response(**options)
    H = np.asarray(response.freq_resp)  # (dof, dof, frequencies)
    dof = model.number_dof
    source = dof * mesh["disk_nodes"][task["input_disk"]]
    nodes = mesh["disk_nodes"]
    return {
        "y": [np.abs(H[dof * n + 0, source, :]).tolist() for n in nodes],
        "z": [np.abs(H[dof * n + 1, source, :]).tolist() for n in nodes],
    }


def _workload(name, task, model, mesh, rotor):
    """The call that runs one workload, and how many speeds it covers."""
    if name == "unbalance":
        speeds = task["speeds"][: task.get("limit") or None]
        return (lambda: unbalance(model, mesh, rotor, speeds)), len(speeds)
    if name == "campbell":
        speeds = task["speeds"][: task.get("limit") or None]
        return (lambda: campbell(model, speeds, task["frequencies"])), len(speeds)
    if name == "critical":
        return (lambda: critical(model, task["count"], task.get("rtol", 1e-6))), None
    if name == "frf":
        frequencies = task["frequencies"][: task.get("limit") or None]
        return (lambda: frf(model, mesh, task, frequencies)), len(frequencies)
    raise ValueError(f"unknown workload {name!r}")


def main(argv):
    request = json.loads(Path(argv[1]).read_text())
    start = time.perf_counter()
    import numpy  # noqa: F401
    import ross as rs

    import_s = time.perf_counter() - start
    out = {"ross_version": rs.__version__, "import_s": import_s, "models": []}
    for spec in request["models"]:
        rotor = spec["rotor"]
        nodes, elements, tol = ross_runner.build_mesh(rotor, int(spec["elements_per_segment"]))
        start = time.perf_counter()
        model, mesh = ross_runner.build_rotor(rs, rotor, nodes, elements, tol)
        entry = {
            "label": spec["label"],
            "build_s": time.perf_counter() - start,
            "ndof": mesh["ndof"],
            "n_elements": mesh["n_elements"],
            "workloads": {},
        }
        out["models"].append(entry)
        for name, task in spec["workloads"].items():
            try:
                call, done = _workload(name, task, model, mesh, rotor)
                result, first, times = _timed(call, int(task.get("repeat", 2)), model)
                entry["workloads"][name] = {
                    "result": result,
                    "first_s": first,
                    "times_s": times,
                    "points": done,
                }
            except Exception as error:  # report, keep going
                entry["workloads"][name] = {"error": f"{type(error).__name__}: {error}"}
            _write(out, Path(argv[2]))  # after every workload: a timeout keeps what is done


def _write(out, path):
    partial = path.with_suffix(".part")
    partial.write_text(json.dumps(out, allow_nan=True))
    partial.replace(path)


if __name__ == "__main__":
    main(sys.argv)
