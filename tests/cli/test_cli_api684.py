"""The API 684 / 617 commands: peaks, stability, ucs, api684 (JSON contracts, tables, errors)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.peaks import resonance_peaks
from rotorbeam.cli import main

from conftest import EXAMPLES

MODEL = str(EXAMPLES / "kandouci2024_c2000.toml")
MACHINE = """

[machine]
min_speed = 600.0
mcs = 900.0
trip = 945.0
kind = "centrifugal-compressor"
probes = [0.1, 0.6]

[[machine.stages]]
x = 0.6
power = 2000.0
diameter = 0.2
height = 0.01
density_ratio = 1.3
"""


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def machine_model(tmp_path) -> str:
    path = tmp_path / "machine.toml"
    path.write_text((EXAMPLES / "kandouci2024_c2000.toml").read_text() + MACHINE)
    return str(path)


def test_peaks_json_contract(capsys):
    status, out, _ = run(capsys, "peaks", MODEL, "--at", "0.6", "--speeds", "0:2000:401", "--json")
    assert status == 0
    document = json.loads(out)
    assert document["units"]["speed"] == "rad/s" and document["units"]["amplitude"] == "m"
    expected = resonance_peaks(rb.load_model(MODEL), at=0.6, speeds=np.linspace(0, 2000, 401))
    # One array a quantity over the peaks (numbered from 1), the result's own numbers.
    assert document["peak"] == [1, 2, 3] and len(expected) == 3
    assert document["speed"] == list(expected.speed)
    assert document["amplitude"] == list(expected.amplitude)
    half = np.asarray(expected.half_power, dtype=float)
    assert document["half_power_low"] == list(half[:, 0])
    assert document["half_power_high"] == list(half[:, 1])
    assert document["amplification_factor"] == list(expected.amplification_factor)
    assert document["x"] == 0.6 and document["units"]["x"] == "m"
    status, out, _ = run(capsys, "peaks", MODEL, "--at", "0.6", "--speeds", "0:2000:401")
    assert status == 0 and "AF [-]" in out and "speed [rpm]" in out


def test_stability_json_contract(capsys):
    status, out, _ = run(
        capsys,
        "stability",
        MODEL,
        "--speed",
        "2000",
        "--at",
        "0.6",
        "--q-max",
        "2e4",
        "--points",
        "5",
        "--json",
    )
    assert status == 0
    document = json.loads(out)
    assert {"q", "log_dec", "q_0", "frequency_at_q_0", "units"} <= document.keys()
    assert document["units"]["q"] == "N/m" and document["units"]["frequency_at_q_0"] == "rad/s"
    np.testing.assert_allclose(document["q"], np.linspace(0, 2e4, 5))
    # The paper rotor at 2000 rad/s, Q at the middle disk: Q_0 = 2031.26 N/m (between
    # the sweep's 0 and 5000 N/m, where the log decrement changes sign).
    assert document["log_dec"][0] > 0 > document["log_dec"][1]
    assert abs(document["q_0"] - 2031.2566) < 1e-2
    assert document["q_a"] is None


def test_ucs_json_contract(capsys):
    status, out, _ = run(
        capsys, "ucs", MODEL, "--stiffness", "1e5:1e10:3", "--count", "2", "--json"
    )
    assert status == 0
    document = json.loads(out)
    np.testing.assert_allclose(document["stiffness"], [1e5, 10**7.5, 1e10])
    assert len(document["forward"]) == 3 and all(len(row) == 2 for row in document["forward"])
    assert document["intersection"] == []  # constant bearings: nothing to intersect
    assert document["dims"]["forward"] == ["stiffness", "mode"]
    assert document["units"]["forward"] == "rad/s"


def test_api684_tables_and_json(capsys, tmp_path):
    path = machine_model(tmp_path)
    options = ("--count", "2", "--stability-points", "4")
    status, out, _ = run(capsys, "api684", path, *options, "--json")
    assert status == 0
    document = json.loads(out)
    assert document["machine"]["mcs"] == 900.0
    assert document["units"]["mcs"] == "rad/s"
    # Each mode is its ModeChecks' own document: one array a column of its checks.
    first = document["modes"][0]
    names = first["name"]
    assert names[:5] == [
        "amplification factor",
        "separation margin (below the operating range)",
        "unbalance U",
        "A_max at the probes",
        "scale factor S_cc",
    ]
    assert "Q_0 / Q_A" in names and "log decrement at Q_A" in names
    # The first mode's own standard unbalance run: 2U at one antinode, U = 6350 W / N
    # with W the rotor's weight in kg (two bearings: statics) and N = 900 rad/s in rpm.
    unbalance = first["unbalance"]
    rotor = rb.load_model(path)
    n = 900.0 * 60 / (2 * np.pi)
    assert unbalance["placement"] == "one antinode"
    assert abs(unbalance["amount"][0] / (2 * 6350 * rotor.mass / n * 1e-6) - 1) < 1e-12
    assert abs(sum(document["journal_loads"]["load"]) / (rotor.mass * 9.80665) - 1) < 1e-12
    assert unbalance["units"]["a_vl"].startswith("m peak-to-peak")
    assert document["journal_loads"]["units"]["load"] == "N"
    assert all(clause.startswith("API") for clause in first["clause"])
    assert all(s in ("pass", "fail", "info", "not checked") for s in first["status"])
    # ... and the assessment's own arrays run over every check of every mode.
    assert document["status"] == [s for m in document["modes"] for s in m["status"]]
    assert any("clearance" in note for note in document["not_checked"])
    status, out, _ = run(capsys, "api684", path, *options)
    assert status == 0 and "mode 1" in out and "API 684 2.8.2" in out


def test_api684_errors(capsys, tmp_path):
    status, _, err = run(capsys, "api684", MODEL)
    assert status == 2 and "[machine]" in err
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (EXAMPLES / "kandouci2024_c2000.toml").read_text()
        + "\n[machine]\nmin_speed = 900.0\nmcs = 600.0\n"
    )
    status, _, err = run(capsys, "api684", str(bad))
    assert status == 2 and "machine.mcs" in err
    status, _, err = run(capsys, "ucs", MODEL, "--stiffness", "1e5:1e3:3")
    assert status == 2 and "--stiffness" in err


def test_stability_defaults_from_the_machine_table(capsys, tmp_path):
    # Without --speed and --at: the MCS (900 rad/s) and the one stage at x = 0.6 m, and
    # q_A of that stage: 2000 W * 3 * 9.55 * 1.3 / (0.2 m * 0.01 m * N), N = 900 rad/s
    # in rpm = 8594.37 -> 74 490 / 17.1887 = 4333.65 N/m (hand-worked, to 0.01 N/m).
    path = machine_model(tmp_path)
    status, out, _ = run(capsys, "stability", path, "--points", "5", "--json")
    assert status == 0
    document = json.loads(out)
    assert document["speed"] == 900.0 and document["x"] == [0.6]
    n = 900.0 * 60 / (2 * np.pi)
    assert abs(document["q_a"] / (2000 * 3 * 9.55 * 1.3 / (0.2 * 0.01 * n)) - 1) < 1e-12
    assert abs(document["q_a"] - 4333.65) < 0.01
    np.testing.assert_allclose(document["q"][-1], 10 * document["q_a"])
    assert document["verdict"] in ("pass", "fail")
    statuses = {document["status_ratio"], document["status_log_dec_at_q_a"]}
    assert document["verdict"] == ("pass" if statuses == {"pass"} else "fail")
    status, _, err = run(capsys, "stability", MODEL)
    assert status == 2 and "[machine] table whose mcs is used" in err
    # Q_0 needs no --q-max (nor q_A): the sweep steps out until the log dec is <= 0.
    status, out, _ = run(capsys, "stability", MODEL, "--speed", "900", "--at", "0.6", "--json")
    assert status == 0
    alone = json.loads(out)
    assert alone["q_a"] is None and alone["q_0"] == pytest.approx(document["q_0"], rel=1e-6)


def test_api684_says_the_standard_the_verdict_and_each_note_once(capsys, tmp_path):
    path = machine_model(tmp_path)
    options = ("--count", "2", "--stability-points", "4")
    status, out, err = run(capsys, "api684", path, *options, "--json")
    document = json.loads(out)
    statuses = [s for m in document["modes"] for s in m["status"]]
    judged = [s for s in statuses if s in ("pass", "fail")]
    failed = sum(s == "fail" for s in judged)
    expected = (
        f"{failed} of {len(judged)} checks fail" if failed else f"all {len(judged)} checks pass"
    )
    assert document["verdict"].startswith(expected)
    assert document["machine"]["standard"] == "API 617"
    clauses = [c for m in document["modes"] for c in m["clause"]]
    assert not any("3.x" in c for c in clauses)  # exact clauses or section names
    status, out, err = run(capsys, "api684", path, *options)
    assert status == 0
    assert f"verdict: {document['verdict']}" in out
    assert "the standard that applies is API 617" in out
    # A note that is also a warning is said once (on stderr), not twice.
    warned = {line.removeprefix("warning: ") for line in err.splitlines()}
    notes = {line.removeprefix("note: ") for line in out.splitlines() if line.startswith("note: ")}
    assert not warned & notes
    # A steam turbine: API 612 applies.
    turbine = tmp_path / "turbine.toml"
    turbine.write_text(
        (EXAMPLES / "kandouci2024_c2000.toml").read_text()
        + MACHINE.replace('"centrifugal-compressor"', '"turbine"')
    )
    status, out, _ = run(capsys, "api684", str(turbine), *options, "--json")
    assert json.loads(out)["machine"]["standard"].startswith("API 612")
