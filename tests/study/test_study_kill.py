"""A real ``rotorbeam study`` process killed with SIGKILL mid-run resumes from its parts.

The command runs as a subprocess (``python -m rotorbeam.cli``), in a session of its own
so that the kill reaches it and its worker processes, and nothing else. Once some
samples' parts are on disk it is killed; the same command run again must compute only
the samples that are missing (the parts written before the kill are left byte for byte,
and every sample is in exactly one part) and give the results of a clean run.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from studies import write_study

import rotorbeam
from rotorbeam.study import load_study, run_in_process

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL (POSIX)")

#: Samples of the killed study: one a part, each a few hundredths of a second, so that
#: many are still to run when the first parts appear.
SAMPLES = 20
#: The run is killed once this many parts are on disk.
KILL_AFTER = 3

BODY = f"""
[[parameters]]
name = "k"
set = ["bearings[*].k"]
values = {[float(k) for k in np.geomspace(5e7, 2e8, SAMPLES)]}
[sampling]
method = "grid"
batch = 1
[outputs]
critical_speeds = 2
peak_response = false
max_stress = false
"""


def _command(study: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "rotorbeam.cli", "study", str(study), "-o", str(out), *extra]


def _environment() -> dict[str, str]:
    # The subprocess imports the same rotorbeam as this test (the tree under test).
    source = str(Path(rotorbeam.__file__).resolve().parents[1])
    path = os.environ.get("PYTHONPATH", "")
    return {**os.environ, "PYTHONPATH": source + (os.pathsep + path if path else "")}


def _parts(out: Path) -> dict[str, bytes]:
    folder = out / "parts"
    if not folder.is_dir():
        return {}
    return {p.name: p.read_bytes() for p in sorted(folder.glob("part-*.json"))}


def test_a_killed_study_command_resumes_and_equals_a_clean_run(tmp_path):
    study = write_study(tmp_path, BODY)
    out = tmp_path / "out"
    environment = _environment()
    process = subprocess.Popen(
        _command(study, out, "--workers", "1"),
        env=environment,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: the CLI and its workers
    )
    try:
        deadline = time.monotonic() + 120.0
        while len(_parts(out)) < KILL_AFTER:
            assert process.poll() is None, process.stderr.read().decode()
            assert time.monotonic() < deadline, "no parts appeared within 120 s"
            time.sleep(0.005)
        os.killpg(process.pid, signal.SIGKILL)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
        process.stderr.close()
    assert process.returncode == -signal.SIGKILL
    before = _parts(out)
    done_before = {r["sample"] for b in before.values() for r in json.loads(b)}
    assert KILL_AFTER <= len(done_before) < SAMPLES  # killed mid-run

    again = subprocess.run(
        _command(study, out, "--workers", "1", "--json"),
        env=environment,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert again.returncode == 0, again.stderr
    after = _parts(out)
    # The parts from before the kill are untouched, and the resumed run added one part
    # for each missing sample only: no sample was computed twice.
    assert all(after[name] == data for name, data in before.items())
    samples = [r["sample"] for data in after.values() for r in json.loads(data)]
    assert sorted(samples) == list(range(SAMPLES))
    # The results equal a clean run's (every sample evaluated here, nothing stored),
    # to the bit: the same calls on the same variants.
    document = json.loads(again.stdout)
    clean = run_in_process(load_study(study)).document()
    assert document["results"] == clean["results"]
    assert document["parameters"] == clean["parameters"]
    assert all(status == "ok" for status in document["results"]["status"])
