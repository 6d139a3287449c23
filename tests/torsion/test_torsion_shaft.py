"""Reading shafts for torsion: no bearings needed, the kt/ct/kx/cx keys, bad input refused."""

from __future__ import annotations

import math
import tomllib

import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.io import dump_model, parse_model
from rotorbeam.torsion import Shaft, load_shaft, parse_shaft

MODEL = {
    "materials": {"steel": {"E": 211e9, "G": 81.2e9, "rho": 7810.0}},
    "segments": [{"length": "1500 mm", "diameter": 0.05, "material": "steel"}],
    "disks": [{"x": 0.5, "mass": 32.0, "Jd": 0.1, "Jp": 0.3}],
}


def test_a_model_without_bearings_is_a_shaft_but_not_a_rotor(tmp_path):
    shaft = parse_shaft(MODEL)
    assert isinstance(shaft, Shaft) and shaft.bearings == () and shaft.length == 1.5
    with pytest.raises(RotorbeamError, match="bearings"):
        parse_model(MODEL)
    path = tmp_path / "m.toml"
    path.write_text(
        "[materials.steel]\nE = 211e9\nG = 81.2e9\nrho = 7810\n"
        '[[segments]]\nlength = 1.5\ndiameter = 0.05\nmaterial = "steel"\n'
        '[[bearings]]\nx = 0.0\nkt = "5e5 N m/rad"\nct = 20.0\n'
    )
    shaft = load_shaft(path)
    assert shaft.bearings[0].kt == 5e5 and shaft.bearings[0].ct == 20.0
    assert rb.torsional(path, 2).rigid_modes == 0


def test_torsional_and_axial_keys_are_read_checked_and_written_back():
    data = dict(MODEL) | {
        "bearings": [
            {"x": 0.0, "k": 1e7, "kt": math.inf, "kx": 2e8, "cx": 100.0},
            {"x": 1.5, "k": 1e7, "ct": 3.0},
        ]
    }
    rotor = parse_model(data)
    assert rotor.bearings[0].kt == math.inf and rotor.bearings[0].kx == 2e8
    assert rotor.bearings[1].ct == 3.0 and rotor.bearings[1].kt == 0.0
    text = dump_model(rotor)
    assert "kt = inf" in text and "kx = 200000000.0" in text and "ct = 3.0" in text
    assert parse_model(tomllib.loads(text)).bearings == rotor.bearings


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("kt", -1.0, "bearings[1].kt = -1.0: must lie in [0, 1e+15] (in N m/rad) or be inf"),
        ("ct", math.inf, "bearings[1].ct = inf: must lie in [0, 1e+12] (in N m s/rad)"),
        ("kx", "yes", "bearings[1].kx = 'yes'"),
        ("cx", -2.0, "bearings[1].cx = -2.0: must lie in [0, 1e+12] (in N s/m)"),
        ("kt", "3 N/m", "bearings[1].kt = '3 N/m': the unit 'N/m' is a stiffness"),
    ],
)
def test_bad_torsional_or_axial_terms_are_refused_naming_the_field(key, value, message):
    data = dict(MODEL) | {"bearings": [{"x": 0.0, key: value}]}
    with pytest.raises(RotorbeamError) as caught:
        parse_shaft(data)
    assert message in str(caught.value)


def test_a_bearing_needs_some_coefficient():
    with pytest.raises(RotorbeamError, match="torsional kt, ct / axial kx, cx"):
        parse_shaft(dict(MODEL) | {"bearings": [{"x": 0.0}]})


def test_a_shaft_from_a_rotor_keeps_its_supports():
    rotor = rb.Rotor(
        segments=[rb.Segment(1.0, 0.05, rb.Material(E=2e11, G=8e10, rho=7800))],
        bearings=[rb.Bearing(0.0, k=1e8, kt=1e5), rb.Bearing(1.0, k=1e8)],
    )
    shaft = Shaft.from_rotor(rotor)
    assert shaft.bearings[0].kt == 1e5
    with pytest.raises(RotorbeamError, match=r"disks\[1\].x = 2.0: is off the shaft"):
        Shaft(segments=rotor.segments, disks=[rb.Disk(2.0, 1.0)])
