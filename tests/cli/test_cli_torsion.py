"""``rotorbeam torsional`` and ``rotorbeam axial``: tables, JSON (SI, units, warnings)."""

from __future__ import annotations

import json

import numpy as np

import rotorbeam as rb
from rotorbeam.cli import main

from conftest import EXAMPLES

FRISWELL = EXAMPLES / "friswell_5_9_1.toml"

NO_BEARINGS = """
[analysis]
units = "rpm"
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810
[[segments]]
length = 1.5
diameter = 0.05
material = "steel"
"""


def test_torsional_json_is_si_with_units_and_warnings(capsys):
    assert main(["torsional", str(FRISWELL), "--count", "3", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    api = rb.torsional(FRISWELL, count=3)
    np.testing.assert_array_equal(document["frequency"], api.frequency)
    assert document["units"]["frequency"] == "rad/s"
    assert document["warnings"] == []
    assert document["rigid_modes"] == 1
    assert document["mode"] == [1, 2, 3]
    assert document["dims"]["angle"] == ["mode", "position"]
    assert len(document["angle"][0]) == len(document["x"])
    assert document["roots_found"] == document["roots_expected"] == 3


def test_a_model_without_bearings_in_its_units(tmp_path, capsys):
    path = tmp_path / "free.toml"
    path.write_text(NO_BEARINGS)
    assert main(["axial", str(path), "--count", "2"]) == 0
    out = capsys.readouterr().out
    assert "frequency [rpm]" in out and "rigid-body mode" in out
    first = rb.axial(path, 1).frequency[0] * 30 / np.pi
    assert f"{first:.6g}" in out
    # The lateral analyses still refuse it.
    assert main(["critical-speeds", str(path)]) != 0
    assert "bearings" in capsys.readouterr().err


def test_a_train_file_and_a_bad_count(tmp_path, capsys):
    train = tmp_path / "train.toml"
    train.write_text(
        f'[train]\n[[train.shafts]]\nmodel = "{FRISWELL.as_posix()}"\n[[train.shafts]]\n'
        f'model = "{FRISWELL.as_posix()}"\n[[train.couplings]]\nshafts = [1, 2]\n'
        "stiffness = 1e5\n"
    )
    assert main(["torsional", str(train), "--count", "2", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["shaft"][0] == 1 and document["shaft"][-1] == 2
    assert main(["torsional", str(FRISWELL), "--count", "0"]) != 0
    assert "count = 0" in capsys.readouterr().err


def test_interference_and_response_options(tmp_path, capsys):
    train = tmp_path / "train.toml"
    train.write_text(
        f'[train]\noperating_range = ["1400 rpm", "1500 rpm"]\n'
        f'[[train.shafts]]\nmodel = "{FRISWELL.as_posix()}"\n[[train.shafts]]\n'
        f'model = "{FRISWELL.as_posix()}"\n[[train.gears]]\nshafts = [1, 2]\n'
        "at = [1.5, 0.0]\nratio = 3.0\nteeth = [87, 29]\n"
    )
    argv = ["torsional", str(train), "--count", "2", "--interference", "--orders", "6"]
    argv += ["--response", "100,200", "--torque", "0.5:100:1", "--damping-ratio", "0.02"]
    assert main([*argv, "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    diagram = rb.torsion.interference_diagram(train, count=2, orders=[6.0])
    interference = document["interference"]  # the diagram's own document
    assert interference["label"] == list(diagram.labels)
    np.testing.assert_array_equal(interference["margin"], diagram.margin)
    assert interference["units"]["margin"] == "1"
    response = rb.torsion.forced_response(
        train, [100.0, 200.0], [rb.torsion.Excitation(0.5, 100.0, 1)], damping_ratio=0.02
    )
    np.testing.assert_array_equal(document["response"]["torque_real"], response.torque.real)
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "separation margins" in out and "forced torsional response" in out
    assert main(["torsional", str(train), "--response", "100", "--torque", "x"]) != 0
    assert "--torque 'x'" in capsys.readouterr().err
