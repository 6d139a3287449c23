"""``rotorbeam study``: the JSON contract, the files and the report, and refusals before
anything runs."""

from __future__ import annotations

import json

import numpy as np
import pytest
from studies import write_study

from rotorbeam.cli import main


def test_study_command_json_files_and_report(tmp_path, capsys):
    body = """
[[parameters]]
name = "m2"
set = ["disks[2].mass"]
values = [4.6, 4.9]
[outputs]
critical_speeds = 1
peak_response = true
max_stress = false
peak_points = 31
"""
    study = write_study(tmp_path, body)
    out = tmp_path / "out"
    status = main(["study", str(study), "-o", str(out), "--workers", "1", "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    document = json.loads(captured.out)
    assert document["parameters"] == {"m2": [4.6, 4.9]}
    assert document["engine"] == {"kind": "local", "workers": 1, "scheduler": None}
    results = document["results"]
    assert results["status"] == ["ok", "ok"]
    assert len(results["forward_critical_speeds"]) == 2
    assert len(results["forward_critical_speeds"][0]) == 1
    units = document["units"]
    assert units["forward_critical_speeds"] == "rad/s" and units["peak_response"] == "m"
    assert units["parameters.m2"] == "kg"
    # A heavier middle disk lowers the first critical speed (Rayleigh's quotient: more
    # kinetic energy for the same strain energy): an invariant, not a stored number.
    first = [row[0] for row in results["forward_critical_speeds"]]
    assert first[1] < first[0]
    for name in ("index.html", "results.csv", "study.json"):
        assert (out / name).is_file()
    assert list((out / "figures").glob("*.png"))
    page = (out / "index.html").read_text()
    assert "Sensitivity" in page and "Spearman" in page and "figures/against_m2.png" in page
    # The sensitivity key: no rank correlation from 2 samples (3 at least), and no
    # Sobol' indices for a grid, said on the page too.
    sensitivity = document["sensitivity"]
    assert sensitivity["samples"] == 2
    assert sensitivity["rank_correlation"]["forward_critical_speed_1"] == {"m2": None}
    assert sensitivity["first_order_sobol"] is None and sensitivity["sobol_bins"] is None
    assert json.loads((out / "sensitivity.json").read_text()) == sensitivity
    assert document["files"]["sensitivity"] == "sensitivity.json"
    assert "No Sobol" in page
    xr = pytest.importorskip("xarray")
    with xr.open_dataset(out / "results.nc") as data:
        assert np.array_equal(data["critical_speed"].sel(direction="forward", mode=1).values, first)


def test_a_refused_study_runs_nothing_and_writes_nothing(tmp_path, capsys):
    body = '[[parameters]]\nname = "k"\nset = ["bearings[9].k"]\nvalues = [1e7]\n'
    out = tmp_path / "out"
    status = main(["study", str(write_study(tmp_path, body)), "-o", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith("error: ") and "parameters[1] ('k')" in err and "bearings[9]" in err
    assert not out.exists()


def test_scheduler_without_a_cluster_is_a_clear_error(tmp_path, capsys, monkeypatch):
    from rotorbeam.study import run

    monkeypatch.setattr(run, "CONNECT_TIMEOUT", 1.0)
    body = '[[parameters]]\nname = "k"\nset = ["bearings[*].k"]\nvalues = [1e8]\n'
    study = write_study(tmp_path, body + "[outputs]\ncritical_speeds = 1\npeak_response = false\n")
    status = main(
        ["study", str(study), "-o", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:9"]
    )
    err = capsys.readouterr().err
    assert status == 2 and "--scheduler tcp://127.0.0.1:9" in err


def test_without_dask_the_error_names_the_extra_and_nothing_is_written(
    tmp_path, capsys, monkeypatch
):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    body = '[[parameters]]\nname = "k"\nset = ["bearings[*].k"]\nvalues = [1e8]\n'
    out = tmp_path / "o"
    status = main(["study", str(write_study(tmp_path, body)), "-o", str(out), "--scheduler", "x"])
    err = capsys.readouterr().err
    assert status == 2 and "rotorbeam[distributed]" in err
    assert not out.exists()
