"""One sample's outputs: the API 684 numbers from the existing checks, and missing values
that say why."""

from __future__ import annotations

import tomllib

import pytest
from studies import ROOT, write_study

import rotorbeam as rb
from rotorbeam.api684 import api684_checks
from rotorbeam.errors import RotorbeamError
from rotorbeam.study import evaluate_sample, load_study

C2000 = ROOT / "examples" / "kandouci2024_c2000.toml"
MACHINE = """

[machine]
min_speed = 600.0
mcs = 900.0
trip = 945.0
kind = "centrifugal-compressor"
probes = [0.1]
"""


def test_api684_outputs_are_those_of_the_checks(tmp_path):
    model = tmp_path / "machine.toml"
    model.write_text(C2000.read_text() + MACHINE)
    body = """
[[parameters]]
name = "mcs"
set = ["machine.mcs"]
values = [900.0]
[outputs]
critical_speeds = 1
peak_response = false
api684 = true
"""
    study = load_study(write_study(tmp_path, body, model=model))
    record = evaluate_sample(study, 0, [900.0])
    assert record["status"] == "ok", record["message"]
    # The reference: the checks called directly on the model file's rotor and machine.
    rotor = rb.parse_model(tomllib.loads(model.read_text()))
    modes = api684_checks(rotor, rotor.machine, count=1).modes
    failures = [f"mode {m.mode}: {c.name}" for m in modes for c in m.checks if c.status == "fail"]
    surplus = min(
        c.value - c.limit
        for m in modes
        for c in m.checks
        if c.name.startswith("separation margin") and c.limit is not None
    )
    assert record["api684_status"] == ("fail" if failures else "pass")
    assert record["api684_failures"] == "; ".join(failures)
    assert record["margin_surplus"] == surplus


def test_no_machine_table_and_an_undamped_variant_say_why(tmp_path):
    body = """
[[parameters]]
name = "k"
set = ["bearings[*].k"]
values = [1e7]
[outputs]
critical_speeds = 1
peak_response = true
api684 = true
"""
    study = load_study(
        write_study(tmp_path, body, model=ROOT / "examples" / "kandouci2024_k1e7.toml")
    )
    record = evaluate_sample(study, 0, [1e7])
    assert record["status"] == "ok"
    assert record["api684_status"] == "not available"
    assert "no [machine] table" in record["api684_failures"]
    assert record["peak_response"] is None and "undamped" in record["notes"]
    assert record["forward_log_dec"] == [None]  # undamped: no log decrement
    assert record["method"] == "undamped"


def test_reserved_parameter_names_are_refused(tmp_path):
    body = '[[parameters]]\nname = "mode"\nset = ["bearings[*].k"]\nvalues = [1e7]\n'
    with pytest.raises(RotorbeamError, match=r"parameters\[1\]\.name"):
        load_study(write_study(tmp_path, body))
