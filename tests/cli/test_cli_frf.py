"""``rotorbeam frf`` and ``rotorbeam static``: JSON contracts and tables."""

from __future__ import annotations

import json
import math

import numpy as np

import rotorbeam as rb
from rotorbeam.cli import main

from conftest import EXAMPLES

MODEL = str(EXAMPLES / "kandouci2024.toml")


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_frf_json_contract(capsys, paper_rotor):
    status, out, _ = run(
        capsys, "frf", MODEL, "--speed", "500", "--input", "0.6", "--input-direction", "z",
        "--output", "0.1", "--output", "1.0", "--frequencies", "0:3000:31", "--json",
    )  # fmt: skip
    assert status == 0
    document = json.loads(out)
    assert {"frequency", "receptance_real", "receptance_imag", "units", "warnings"} <= set(document)
    assert document["dims"]["receptance_real"] == ["frequency", "output", "direction"]
    np.testing.assert_allclose(document["frequency"], np.linspace(0, 3000, 31))
    expected = rb.frf(
        paper_rotor, speed=500.0, inputs=(0.6, "z"), outputs=[0.1, 1.0],
        frequencies=np.linspace(0, 3000, 31),
    )  # fmt: skip
    value = np.array(document["receptance_real"]) + 1j * np.array(document["receptance_imag"])
    np.testing.assert_array_equal(value, expected.receptance[..., 0])  # exact: the same doubles
    assert document["output_x"] == [0.1, 1.0] and document["direction"] == ["y", "z"]
    assert document["input_x"] == 0.6 and document["input_direction"] == "z"
    assert document["unit"] == ["m/N", "m/N"]
    assert document["units"]["receptance_real"] == "m/N"
    assert document["units"]["frequency"] == "rad/s"


def test_frf_hz_mobility_and_table(capsys, paper_rotor):
    status, out, _ = run(
        capsys, "frf", MODEL, "--input", "0.1", "--output", "0.6", "--output-kind", "slope",
        "--frequencies", "10,20", "--hz", "--quantity", "mobility", "--json",
    )  # fmt: skip
    assert status == 0
    document = json.loads(out)
    np.testing.assert_allclose(document["frequency"], [20 * math.pi, 40 * math.pi])
    assert document["units"]["mobility_real"] == "rad/s/N"
    status, out, _ = run(
        capsys, "frf", MODEL, "--input", "0.1", "--output", "0.6", "--frequencies", "0:100:3"
    )
    assert status == 0 and "|y| x=0.6 [m/N]" in out and len(out.strip().splitlines()) == 3 + 3


def test_frf_refuses_bad_input_by_name(capsys):
    status, _, err = run(
        capsys, "frf", MODEL, "--input", "2", "--output", "0.6", "--frequencies", "10"
    )
    assert status != 0 and "--input '2': is off the shaft" in err
    status, _, err = run(
        capsys, "frf", MODEL, "--input", "0.1", "--output", "0.6", "--frequencies", "10,-5"
    )
    assert status != 0 and "--frequencies '10,-5': excitation frequencies must be finite" in err


def test_static_json_contract(capsys, paper_rotor):
    status, out, _ = run(capsys, "static", MODEL, "--json")
    assert status == 0
    document = json.loads(out)
    expected = rb.static_line(paper_rotor)
    np.testing.assert_array_equal(document["deflection_z"], expected.deflection[:, 1])
    reactions = document["reaction_z"]
    np.testing.assert_array_equal(reactions, expected.reaction[:, 1])
    # The reactions carry the weight (statics), to the round-off of the static solve
    # (three supports, condition ~1e8 after column scaling: 1e-10).
    assert math.isclose(sum(reactions), -expected.load[1], rel_tol=1e-10)
    status, out, _ = run(capsys, "static", MODEL, "--gravity-direction", "+y")
    assert status == 0 and "R_y [N]" in out and "largest deflection" in out


def test_static_reads_tabulated_bearings_where_the_report_does(capsys):
    # The turbine's journals are speed tables: without --speed, `static` reads them at
    # the middle of the operating range (6615-9450 rpm: 8032.5 rpm), as the report's
    # static line does (it said 0 rpm: the table's held first row, another answer).
    path = EXAMPLES / "steam_turbine.toml"
    model = rb.read_model(path)
    status, out, _ = run(capsys, "static", str(path), "--json")
    assert status == 0
    middle = 0.5 * (6615 + 9450) * math.pi / 30
    expected = rb.static_line(model.rotor, speed=middle)
    np.testing.assert_array_equal(json.loads(out)["deflection_z"], expected.deflection[:, 1])
    status, out, _ = run(capsys, "static", str(path))
    assert "bearings at spin 8032.5 rpm" in out.splitlines()[0]


def test_forced_json_contract(capsys, tmp_path):
    text = (
        "[materials.steel]\nE = 210e9\nnu = 0.3\nrho = 7800\n"
        '[[segments]]\nlength = 1.0\ndiameter = 0.05\nmaterial = "steel"\n'
        '[[disks]]\nx = 0.5\nmass = 10\nJd = 0.02\nJp = 0.04\neccentricity = "10 um"\n'
        "[[bearings]]\nx = 0.0\nk = 1e7\nc = 300\n[[bearings]]\nx = 1.0\nk = 1e7\nc = 300\n"
        '[[forces]]\nx = 0.3\namplitude = "20 N"\nharmonic = 2\n'
    )
    path = tmp_path / "forced.toml"
    path.write_text(text)
    status, out, _ = run(
        capsys, "forced", str(path), "--speeds", "0:1000:5", "--at", "0.5", "--json"
    )
    assert status == 0
    document = json.loads(out)
    expected = rb.forced_response(rb.load_model(path), np.linspace(0, 1000, 5), at=[0.5])
    # At the one position asked for: y, z and major over (speed, component).
    assert document["component"] == ["1x", "2x"] and document["x"] == 0.5
    assert document["dims"]["y_real"] == ["speed", "component"]
    np.testing.assert_array_equal(document["y_real"], expected.y[:, :, 0].real)
    np.testing.assert_array_equal(document["major"], expected.major[:, :, 0])
    np.testing.assert_array_equal(document["amplitude"], expected.amplitude[:, 0])
    status, out, _ = run(
        capsys, "forced", str(path), "--speeds", "100", "--at", "0.5", "--no-unbalance"
    )
    assert status == 0 and "2x axis" in out and "1x axis" not in out
