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


def test_sobol_study_json_and_report_carry_the_first_order_indices(tmp_path, capsys):
    # Two parameters, one of which the output cannot feel: the first critical speed
    # depends on the bearings' stiffness, not on disk 1's eccentricity (it only scales
    # the unbalance response, which is off). So S_k ~ 1 and S_e ~ 0, invariants of the
    # variance decomposition. 64 Sobol' points, 8 bins: S_k is below 1 only by the bins'
    # smoothing of a smooth monotone curve: 1 / M^2 = 1.6 % for a straight line, more
    # where the slope varies (2.6 % measured: the critical speed's slope in k falls by
    # about sqrt(3) over the range); allowed 4 / M^2 = 6.3 %. S_e is within 4 standard
    # errors of 0 (sobol_standard_error: 0.058 for independent draws; Sobol' points
    # scatter less; 0.017 measured). Spearman's rho of a strictly monotone function is
    # exactly 1.
    body = """
[[parameters]]
name = "k"
set = ["bearings[*].k"]
distribution = { kind = "uniform", low = 5e7, high = 1.5e8 }
[[parameters]]
name = "e1"
set = ["disks[1].eccentricity"]
distribution = { kind = "uniform", low = 1e-6, high = 2e-6 }
[sampling]
method = "sobol"
samples = 64
seed = 4
[outputs]
critical_speeds = 1
peak_response = false
max_stress = false
"""
    out = tmp_path / "out"
    status = main(["study", str(write_study(tmp_path, body)), "-o", str(out), "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    document = json.loads(captured.out)
    sensitivity = document["sensitivity"]
    assert sensitivity["samples"] == 64 and sensitivity["sobol_bins"] == 8
    first = sensitivity["first_order_sobol"]["forward_critical_speed_1"]
    assert 1 - 4 / 8**2 <= first["k"] <= 1 + 1e-12
    assert abs(first["e1"]) <= 4 * 0.058
    assert sensitivity["rank_correlation"]["forward_critical_speed_1"]["k"] == pytest.approx(
        1.0, rel=1e-14
    )
    assert document["files"]["sensitivity"] == "sensitivity.json"
    assert json.loads((out / "sensitivity.json").read_text()) == sensitivity
    page = (out / "index.html").read_text()
    assert "First-order Sobol" in page and "sensitivity.json" in page
