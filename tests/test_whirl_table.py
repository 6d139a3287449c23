"""Support coefficients against the whirl frequency (rotorbeam.whirl_table).

The defining property, checked without the table code: a root ``omega_r`` of the rotor
on a whirl table is a root of the same rotor on plain bearings with the table's
coefficients at ``f = |Re omega_r|`` (the assumption of docs/theory.md section 13),
and its unbalance response at ``Omega`` is that of plain bearings with the
coefficients at ``f = Omega``. The tables are linear in frequency (and speed), which
PCHIP reproduces exactly, so the plain bearings' coefficients are written here.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.response import unbalance_response
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.io import dump_model, load_model, parse_model
from rotorbeam.model import Bearing
from rotorbeam.whirl_table import WhirlTable

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FREQUENCIES = (0.0, 300.0, 600.0, 900.0, 1200.0, 1500.0)
SPEEDS = (0.0, 500.0, 1000.0)


def stiffness(f, spin=0.0):
    return 1e6 + 800.0 * f + 300.0 * spin  # N/m, linear


def damping(f, spin=0.0):
    return 400.0 + 0.5 * f  # N s/m


def table(*, with_speeds=False, anisotropic=False):
    if with_speeds:
        k = [[stiffness(f, s) for f in FREQUENCIES] for s in SPEEDS]
        c = [[damping(f, s) for f in FREQUENCIES] for s in SPEEDS]
        extra = {"speeds": SPEEDS}
    else:
        k = [stiffness(f) for f in FREQUENCIES]
        c = [damping(f) for f in FREQUENCIES]
        extra = {}
    kzz = [[0.5 * v for v in row] for row in k] if with_speeds else [0.5 * v for v in k]
    return WhirlTable(
        frequencies=FREQUENCIES, kyy=k, kzz=kzz if anisotropic else k, cyy=c, czz=c, **extra
    )


def plain(f, spin=0.0, *, anisotropic=False):
    k, c = stiffness(f, spin), damping(f, spin)
    if anisotropic:
        return dict(kyy=k, kzz=0.5 * k, cyy=c, czz=c)
    return dict(k=k, c=c)


@pytest.fixture(scope="module")
def friswell():
    return load_model(EXAMPLES / "friswell_5_9_1.toml")


def on(rotor, **bearing):
    return dataclasses.replace(
        rotor, bearings=tuple(Bearing(b.x, **bearing) for b in rotor.bearings)
    )


def all_roots(whirl):
    return np.concatenate(
        [whirl.forward.eigenvalue, whirl.backward.eigenvalue, whirl.mixed.eigenvalue,
         whirl.planar.eigenvalue]
    )  # fmt: skip


@pytest.mark.parametrize(
    ("with_speeds", "anisotropic", "spin"),
    [(False, False, 0.0), (False, False, 400.0), (True, False, 400.0), (False, True, 300.0)],
)
def test_roots_are_those_of_the_coefficients_at_their_own_frequency(
    friswell, with_speeds, anisotropic, spin
):
    rotor = on(friswell, whirl_table=table(with_speeds=with_speeds, anisotropic=anisotropic))
    whirl = whirl_frequencies(rotor, spin, count=3)
    roots = all_roots(whirl)
    assert roots.size >= 5
    assert whirl.root_count.found == whirl.root_count.expected
    table_spin = spin if with_speeds else 0.0  # (a table without speeds ignores the spin)
    for root in roots:
        frozen = on(friswell, **plain(abs(root.real), table_spin, anisotropic=anisotropic))
        again = all_roots(whirl_frequencies(frozen, spin, count=4))
        # The root of the table is a root of its own frequency's coefficients: both
        # searches converge to 1e-13; the table's Newton iteration works on a function
        # that is not analytic (its coefficients follow Re omega), 1e-9 relative.
        assert np.min(np.abs(again - root)) <= 1e-9 * abs(root), (root, again)


def test_a_constant_table_is_the_plain_bearing(friswell):
    constant = WhirlTable(frequencies=(0.0, 2000.0), kyy=1e6, kzz=1e6, cyy=400.0, czz=400.0)
    a = whirl_frequencies(on(friswell, whirl_table=constant), 300.0, count=3)
    b = whirl_frequencies(on(friswell, k=1e6, c=400.0), 300.0, count=3)
    assert np.allclose(a.forward.eigenvalue, b.forward.eigenvalue, rtol=1e-12, atol=0)
    assert np.allclose(a.backward.eigenvalue, b.backward.eigenvalue, rtol=1e-12, atol=0)


def test_unbalance_response_takes_the_running_speed(friswell):
    rotor = on(friswell, whirl_table=table(with_speeds=True))
    speeds = np.array([120.0, 450.0, 800.0])
    response = unbalance_response(rotor, speeds)
    for i, spin in enumerate(speeds):
        frozen = unbalance_response(on(friswell, **plain(spin, spin)), [spin])
        assert np.allclose(response.W[i], frozen.W[0], rtol=1e-10, atol=1e-12 * abs(frozen.W).max())


def test_undamped_critical_speeds_are_fixed_points(friswell):
    """``omega = Omega`` and ``f = Omega``: a critical speed of the table is one of the
    plain bearing with the (undamped) coefficients at that speed."""
    rotor = on(friswell, whirl_table=table())
    found = critical_speeds(rotor, count=2, method="undamped")
    for speed in found.forward[:2]:
        frozen = critical_speeds(on(friswell, k=stiffness(speed)), count=3, method="undamped")
        assert np.min(np.abs(frozen.forward - speed)) <= 1e-9 * speed


def test_a_table_that_does_not_cover_the_roots_is_warned_about_by_name(friswell):
    short = WhirlTable(frequencies=(0.0, 150.0), kyy=[1e6, 1.1e6], kzz=[1e6, 1.1e6])
    rotor = dataclasses.replace(
        friswell,
        bearings=tuple(
            Bearing(b.x, whirl_table=short, name=f"TP{i + 1}")
            for i, b in enumerate(friswell.bearings)
        ),
    )
    with pytest.warns(RotorbeamWarning, match="whirl table") as caught:
        whirl_frequencies(rotor, 0.0, count=3)
    messages = " ".join(str(w.message) for w in caught)
    assert "TP1's whirl table" in messages and "TP2's whirl table" in messages
    assert "does not cover the root(s) at" in messages


def test_bad_tables_are_refused_by_name():
    with pytest.raises(RotorbeamError, match=r"whirl_table\.kyy.*frequencies has 2"):
        Bearing(0.0, whirl_table={"frequencies": [0.0, 10.0], "kyy": [1.0, 2.0, 3.0]})
    with pytest.raises(RotorbeamError, match=r"whirl_table\.kyy.*2 lists"):
        Bearing(0.0, whirl_table={"frequencies": [0.0, 10.0], "speeds": [0, 1], "kyy": [1.0, 2.0]})
    with pytest.raises(RotorbeamError, match=r"whirl_table.*cannot be combined with k"):
        Bearing(0.0, k=1e6, whirl_table={"frequencies": [0.0, 10.0], "kyy": 1e6})
    with pytest.raises(RotorbeamError, match="strictly increasing"):
        Bearing(0.0, whirl_table={"frequencies": [10.0, 0.0], "kyy": 1e6})


def test_the_model_file_round_trip(friswell):
    rotor = on(friswell, whirl_table=table(with_speeds=True))
    again = parse_model(tomllib.loads(dump_model(rotor)))
    assert again.bearings == rotor.bearings


def test_the_model_file_reads_units(friswell):
    data = tomllib.loads((EXAMPLES / "friswell_5_9_1.toml").read_text())
    for entry in data["bearings"]:
        del entry["k"]
        entry["whirl_table"] = {
            "frequencies": ["0 rpm", "3000 rpm"],
            "speeds": [0.0, "1000 rpm"],
            "kyy": [["1 MN/m", 1.2e6], [1.1e6, "1.3 MN/m"]],
            "kzz": 1e6,
            "cyy": ["400 N s/m", 500.0],
        }
    with pytest.raises(RotorbeamError, match=r"whirl_table\.cyy.*2 lists"):
        parse_model(data)  # (with speeds, one list a speed)
    for entry in data["bearings"]:
        entry["whirl_table"]["cyy"] = [["400 N s/m", 500.0]] * 2
    rotor = parse_model(data)
    table = rotor.bearings[0].whirl_table
    assert table.frequencies == pytest.approx((0.0, 3000 * np.pi / 30))
    assert table.speeds == pytest.approx((0.0, 1000 * np.pi / 30))
    assert table.kyy == ((1e6, 1.2e6), (1.1e6, 1.3e6))
