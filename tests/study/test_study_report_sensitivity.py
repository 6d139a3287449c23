"""The study report's and sensitivity.json's Sobol' indices on a real (small) study."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from studies import write_study

from rotorbeam.study import Engine, StudyRun, load_study, run_in_process, write_study_report
from rotorbeam.study.sensitivity import sensitivity, sobol_standard_error

BODY = """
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


def test_sobol_study_indices_in_the_document_and_the_report(tmp_path):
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
    study = load_study(write_study(tmp_path, BODY))
    results = run_in_process(study)
    document = sensitivity(results, study.sampling.method)
    assert document["samples"] == 64 and document["sobol_bins"] == 8
    first = document["first_order_sobol"]["forward_critical_speed_1"]
    assert 1 - 4 / 8**2 <= first["k"] <= 1 + 1e-12
    assert abs(first["e1"]) <= 4 * float(sobol_standard_error(0.0, 64))
    rank = document["rank_correlation"]["forward_critical_speed_1"]
    assert rank["k"] == pytest.approx(1.0, rel=1e-14)
    # The report shows them and writes the same numbers to sensitivity.json.
    out = Path(tmp_path / "out")
    run = StudyRun(results, Engine("local", 1), out, resumed=0, seconds=0.0)
    page = write_study_report(study, run, out).read_text()
    assert json.loads((out / "sensitivity.json").read_text()) == document
    assert "First-order Sobol" in page and f"{first['k']:.3f} \u00b1" in page


def test_the_study_report_shows_the_models_units():
    from types import SimpleNamespace

    from rotorbeam.study.report import shown_columns, study_units

    study = SimpleNamespace(model_data={"analysis": {"units": "rpm,um,pk-pk"}})
    units = study_units(study)
    rpm = 2 * np.pi / 60  # rad/s per rpm, by hand
    columns = [
        ("peak speed", "rad/s", np.array([1000.0])),
        ("peak response", "m", np.array([1e-6])),  # 0-peak: 2 um pk-pk
        ("max stress", "Pa", np.array([8e7])),
        ("separation margin surplus", "%", np.array([3.0])),
    ]
    shown = shown_columns(columns, units)
    assert [(label, unit) for label, unit, _ in shown] == [
        ("peak speed", "rpm"),
        ("peak response", "um pk-pk"),
        ("max stress", "MPa"),
        ("separation margin surplus", "%"),
    ]
    np.testing.assert_allclose([v[0] for *_, v in shown], [1000 / rpm, 2.0, 80.0, 3.0])
    assert study_units(SimpleNamespace(model_data={})).speed == "rad/s"
