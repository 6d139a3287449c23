"""Running studies locally: the samples are the single-model analyses, to the bit; stored
batches survive a stopped run, which resumes; failing samples are recorded."""

from __future__ import annotations

import json

import numpy as np
import pytest
from studies import PAPER, ROOT, stiffness_grid, write_study

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.study import load_study, run_in_process, run_study

UNDAMPED = ROOT / "examples" / "kandouci2024_k1e7.toml"


class Stop(Exception):
    pass


def single_model(k: float, tmp_path):
    """The paper's rotor with every bearing's k changed in the model file's text, analysed
    with the public calls directly (not through the study code)."""
    text = PAPER.read_text().replace("\nk = 1e8\n", f"\nk = {k!r}\n")
    assert text.count(f"\nk = {k!r}\n") == 3
    path = tmp_path / f"k_{k:g}.toml"
    path.write_text(text)
    rotor = rb.load_model(path)
    critical = rb.critical_speeds(rotor, count=2)
    top = 1.25 * float(np.max(critical.forward))
    peaks = rb.resonance_peaks(
        rotor, at=rotor.disks[0].x, speeds=np.linspace(0.0, top, 51), count=2
    )
    best = int(np.argmax(peaks.amplitude))
    stresses = [rb.shaft_stresses(rotor, float(s)).max_reduced for s in peaks.speed]
    return critical, peaks.amplitude[best], peaks.speed[best], max(stresses)


def test_grid_samples_equal_the_single_model_analyses_exactly(tmp_path):
    ks = [5e7, 1e8]
    study = load_study(write_study(tmp_path, stiffness_grid(str(ks))))
    run = run_study(study, tmp_path / "out", workers=2)
    r = run.results
    assert r.text["status"] == ("ok", "ok")
    for i, k in enumerate(ks):
        critical, peak, speed, stress = single_model(k, tmp_path)
        # Exact: the same calls on the same data in another process give the same bits.
        assert np.array_equal(r.arrays["forward_critical_speeds"][i], critical.forward)
        assert np.array_equal(r.arrays["backward_critical_speeds"][i], critical.backward)
        assert np.array_equal(r.arrays["forward_log_decs"][i], critical.forward_log_dec)
        assert np.array_equal(r.arrays["backward_log_decs"][i], critical.backward_log_dec)
        assert r.arrays["peak_response"][i] == peak
        assert r.arrays["peak_speed"][i] == speed
        assert r.arrays["max_stress"][i] == stress
    # The files hold the same numbers: the CSV's repr round-trips floats exactly.
    rows = (tmp_path / "out" / "results.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert "forward_critical_speed_1 [rad/s]" in header and "k [N/m]" in header
    column = header.index("forward_critical_speed_1 [rad/s]")
    assert [float(row.split(",")[column]) for row in rows[1:]] == list(
        r.arrays["forward_critical_speeds"][:, 0]
    )
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(tmp_path / "out" / "results.nc") as data:
        assert data["critical_speed"].attrs["units"] == "rad/s"
        assert data["k"].attrs["units"] == "N/m"
        assert np.array_equal(
            data["critical_speed"].sel(direction="backward").values,
            r.arrays["backward_critical_speeds"],
        )


def test_a_stopped_run_resumes_equals_an_uninterrupted_one_and_mixes_nothing(tmp_path):
    study = load_study(write_study(tmp_path, stiffness_grid("[6e7, 1e8, 2e8]", batch=1)))
    out = tmp_path / "out"

    def stop_after_one(done, total):
        if done >= 1:
            raise Stop

    with pytest.raises(Stop):
        run_study(study, out, workers=1, on_batch=stop_after_one)
    parts = sorted((out / "parts").glob("part-*.json"))
    assert len(parts) == 1  # the finished batch is on disk, whole
    assert len(json.loads(parts[0].read_text())) == 1
    lines = (out / "results.csv").read_text().splitlines()
    column = lines[0].split(",").index("status")
    status = [line.split(",")[column] for line in lines[1:]]
    assert status.count("ok") == 1 and status.count("pending") == 2

    resumed = run_study(study, out, workers=1)
    assert resumed.resumed == 1
    whole = run_in_process(study)  # every sample, here, nothing stored
    for key, array in whole.arrays.items():
        assert np.array_equal(resumed.results.arrays[key], array, equal_nan=True), key
    assert resumed.results.text == whole.text

    # Another study (here: other values) into the same folder is refused, nothing mixed.
    other = load_study(write_study(tmp_path, stiffness_grid("[3e8]"), name="other.toml"))
    with pytest.raises(RotorbeamError, match="different study"):
        run_study(other, out, workers=1)
    assert len(list((out / "parts").glob("part-*.json"))) == 3


def test_a_failing_sample_is_recorded_and_the_rest_go_on(tmp_path):
    # Each value alone is legal (two bearings keep k > 0), both zero leave one support:
    # the loader refuses that variant only. (The undamped case: fast critical speeds.)
    body = """
[[parameters]]
name = "k1"
set = ["bearings[1].k"]
values = [1e7, 0.0]
[[parameters]]
name = "k2"
set = ["bearings[2].k"]
values = [1e7, 0.0]
[outputs]
critical_speeds = 1
peak_response = false
"""
    study = load_study(write_study(tmp_path, body, model=UNDAMPED))
    run = run_study(study, tmp_path / "out", workers=1)
    status = run.results.text["status"]
    assert status == ("ok", "ok", "ok", "failed")
    assert "two or more axial positions" in run.results.text["message"][3]
    assert np.isnan(run.results.arrays["forward_critical_speeds"][3, 0])
    assert np.isfinite(run.results.arrays["forward_critical_speeds"][0, 0])
    page = (tmp_path / "out").joinpath("index.html")
    assert not page.exists()  # run_study writes data only; the report is separate
