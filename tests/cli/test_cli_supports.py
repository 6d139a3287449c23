"""``rotorbeam pedestals`` and ``rotorbeam sensitivity``: their JSON is the library's
result in SI (the physics is tested in tests/test_pedestal.py and
tests/analysis/test_magnetic.py), and their tables print."""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from rotorbeam.amb import MagneticBearing
from rotorbeam.analysis.magnetic import sensitivity
from rotorbeam.analysis.pedestals import pedestal_response
from rotorbeam.cli import main
from rotorbeam.io import dump_model, load_model
from rotorbeam.model import Bearing

from conftest import EXAMPLES


def run(capsys, *args) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_pedestals_json_and_table(capsys):
    model = EXAMPLES / "friswell_pedestals.toml"
    code, out, _ = run(capsys, "pedestals", str(model), "--speeds", "100,400", "--json")
    assert code == 0
    data = json.loads(out)
    wanted = pedestal_response(load_model(model), [100.0, 400.0])
    assert data["dims"]["major"] == ["speed", "bearing"]
    assert np.allclose(data["major"], wanted.major, rtol=1e-12)
    assert np.allclose(data["y_amplitude"], np.abs(wanted.y), rtol=1e-12)
    assert data["bearing"] == [1, 2]
    code, out, _ = run(capsys, "pedestals", str(model), "--speeds", "100,400")
    assert code == 0 and "pedestal of bearing 2" in out


def test_sensitivity_json_and_table(capsys, tmp_path):
    rotor = load_model(EXAMPLES / "friswell_5_9_1.toml")
    amb = MagneticBearing(ks=2e5, ki=50.0, kp=2.4e4, ki_ctrl=2e4, kd=20.0, tau=1e-4)
    rotor = dataclasses.replace(
        rotor, bearings=tuple(Bearing(b.x, amb=amb) for b in rotor.bearings)
    )
    path = tmp_path / "amb.toml"
    path.write_text(dump_model(rotor))
    args = ("sensitivity", str(path), "--bearing", "1", "--frequencies", "10:2000:50")
    code, out, _ = run(capsys, *args, "--json")
    assert code == 0
    data = json.loads(out)
    wanted = sensitivity(rotor, 1, np.linspace(10.0, 2000.0, 50))
    assert data["peak"] == wanted.peak and data["zone"] == wanted.zone
    code, out, _ = run(capsys, *args)
    assert code == 0 and f"zone {wanted.zone}" in out
    code, _, err = run(capsys, "sensitivity", str(path), "--bearing", "3", "--frequencies", "10")
    assert code != 0 and "bearing number from 1 to 2" in err


def test_show_lists_the_pedestals(capsys):
    code, out, _ = run(capsys, "show", str(EXAMPLES / "friswell_pedestals.toml"))
    assert code == 0
    assert out.count("on a pedestal (in series): mass 30, 30 kg") == 2
    assert "5e+06" in out and "2e+06" in out
