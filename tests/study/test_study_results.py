"""A study's JSON and CSV follow the one serialiser's rules (rotorbeam.results):
NaN is null (an empty cell), an unbounded number "inf" (``inf`` in the CSV), every
finite number exact."""

from __future__ import annotations

import csv
import json
import math

import numpy as np

from rotorbeam.study.results import StudyResults


def _results() -> StudyResults:
    # Two samples, one parameter, one mode each way; the numbers are chosen, not
    # computed: what the document holds is compared with them exactly.
    speed = np.array([[0.1 + 0.2], [math.inf]])  # 0.30000000000000004: full precision kept
    return StudyResults(
        names=("k",),
        parameter_units=("N/m",),
        values=np.array([[1e7], [math.nan]]),
        modes=1,
        arrays={
            "forward_critical_speeds": speed,
            "backward_critical_speeds": np.array([[math.nan], [-math.inf]]),
            "forward_log_decs": np.array([[0.5], [math.nan]]),
            "backward_log_decs": np.array([[0.25], [math.nan]]),
            "peak_response": np.array([math.inf, 1e-5]),
        },
        text={
            k: ("ok", "failed") if k == "status" else ("", "")
            for k in ("status", "message", "notes", "method", "api684_status", "api684_failures")
        },
    )


def test_study_document_writes_nan_as_null_and_inf_as_the_string():
    document = _results().document()
    text = json.dumps(document, allow_nan=False)  # no NaN or Infinity tokens
    back = json.loads(text)
    assert back["parameters"] == {"k": [1e7, None]}
    assert back["results"]["forward_critical_speeds"] == [[0.30000000000000004], ["inf"]]
    assert back["results"]["backward_critical_speeds"] == [[None], ["-inf"]]
    assert back["results"]["peak_response"] == ["inf", 1e-5]
    assert back["results"]["status"] == ["ok", "failed"]
    assert back["units"]["parameters.k"] == "N/m"
    assert back["units"]["peak_response"] == "m"


def test_study_csv_writes_nan_empty_and_inf_as_inf(tmp_path):
    path = tmp_path / "results.csv"
    _results().write_csv(path)
    rows = list(csv.DictReader(path.read_text(encoding="utf-8").splitlines()))
    assert rows[0]["forward_critical_speed_1 [rad/s]"] == "0.30000000000000004"
    assert rows[1]["forward_critical_speed_1 [rad/s]"] == "inf"
    assert rows[1]["backward_critical_speed_1 [rad/s]"] == "-inf"
    assert rows[0]["backward_critical_speed_1 [rad/s]"] == ""
    assert rows[1]["k [N/m]"] == ""
    assert [float(r["peak_response [m]"]) for r in rows] == [math.inf, 1e-5]
