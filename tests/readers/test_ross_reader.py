"""The ROSS rotor-file reader on small hand-written files (tests/data/ross/README.md).

Each file follows ROSS 3.1.0's ``Rotor.save`` layout (ROSS 3.1.0 loads every valid one:
checked once by hand with ``Rotor.load`` in ROSS's own environment, see the README).
References: the file's own numbers (what is read must be what is written, mapped to
rotorbeam's axes as docs/theory.md section 8 states), a rotor built by hand from the
same numbers, the physics of cross-coupling (a ROSS ``kxy = +Q, kyx = -Q`` pair is
API 684's destabilising one: it lowers the forward log decrement, so the axis mapping
cannot be the mirror image), and the taper's stepped approximation converging as
``1 / steps^2``. No ROSS here: the default suite runs offline.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.readers.ross import parse_ross, read_ross, ross_shear_coefficient

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"
STEEL = rb.Material(E=211e9, G=81.2e9, rho=7810.0, name="Steel")


def data(name: str) -> dict:
    return tomllib.loads((DATA / name).read_text(encoding="utf-8"))


def test_simple_file_is_the_rotor_built_by_hand():
    imported = read_ross(DATA / "simple.toml")
    expected = rb.Rotor(
        segments=(
            rb.Segment(0.25, 0.05, STEEL),
            rb.Segment(0.5, 0.06, STEEL, inner_diameter=0.01),
            rb.Segment(0.25, 0.05, STEEL),
        ),
        disks=(rb.Disk(0.75, 32.59, 0.178, 0.329),),
        bearings=(
            rb.Bearing(0.0, kyy=1e6, kzz=8e5, name="Bearing 0"),
            # ROSS kxx, kxy, kyx, kyy -> kyy, kyz, kzy, kzz (and c, m alike)
            rb.Bearing(
                1.0,
                kyy=1e6,
                kyz=2e5,
                kzy=-3e5,
                kzz=1.2e6,
                cyy=2000.0,
                cyz=10.0,
                czy=-20.0,
                czz=2500.0,
                myy=0.5,
                mzz=0.7,
                name="Bearing 1",
            ),
        ),
        name="simple",
    )
    rotor = imported.rotor
    assert rotor.segments == expected.segments
    assert rotor.disks == expected.disks
    assert rotor.bearings == expected.bearings
    assert (rotor.beam, rotor.shaft_gyroscopic) == ("timoshenko", True)
    assert imported.nodes == (0.0, 0.25, 0.75, 1.0)
    assert imported.ross_version == "3.1.0" and imported.warnings == ()
    # The same roots as the hand-built rotor (the same model: round-off only).
    a = rb.whirl_frequencies(rotor, 300.0, count=2)
    b = rb.whirl_frequencies(expected, 300.0, count=2)
    np.testing.assert_allclose(a.forward.eigenvalue, b.forward.eigenvalue, rtol=1e-12)


def test_model_file_has_the_header_and_reads_back():
    imported = read_ross(DATA / "simple.toml")
    text = imported.model_toml()
    header = [line for line in text.splitlines() if line.startswith("#")]
    assert any("simple.toml" in line for line in header)
    assert any("ross_version = '3.1.0'" in line and "ROSS 3.1.0" in line for line in header)
    assert any("kxx, kxy, kyx, kyy -> kyy, kyz, kzy, kzz" in line for line in header)
    again = rb.parse_model(tomllib.loads(text))
    assert again.segments == imported.rotor.segments
    assert again.bearings == imported.rotor.bearings


def test_cross_coupling_sign_is_the_destabilising_one():
    """ROSS's Level I pair kxy = +Q, kyx = -Q lowers the forward log dec (API 684;
    ROSS's run_level1 adds exactly this bearing). Read through the axis mapping it must
    lower rotorbeam's first forward log decrement too, and the mirror pair raise it."""
    base = data("simple.toml")
    decs = {}
    for q in (0.0, 5e4, -5e4):
        document = dict(base)
        for key in ("BearingElement_Bearing 0", "BearingElement_Bearing 1"):
            bearing = dict(document[key])  # isotropic, damped: forward and backward apart
            bearing.update(kxx=[1e6], kyy=[1e6], cxx=[800.0], cyy=[800.0], cxy=[0.0], cyx=[0.0])
            bearing.update(kxy=[0.0], kyx=[0.0], mxx=[0.0], myy=[0.0])
            document[key] = bearing
        document["BearingElement_Bearing 1"].update(kxy=[q], kyx=[-q])
        rotor = parse_ross(document).rotor
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RotorbeamWarning)  # an unstable mode is the point
            decs[q] = rb.whirl_frequencies(rotor, 300.0, count=1).forward.log_dec[0]
    assert decs[5e4] < decs[0.0] < decs[-5e4]


def test_layer_is_a_second_element_on_the_same_node():
    imported = read_ross(DATA / "layer.toml")
    segment = imported.rotor.segments[1]
    (layer,) = segment.layers
    assert (layer.diameter, layer.inner_diameter) == (0.09, 0.06)
    assert (layer.material.E, layer.material.G, layer.material.rho) == (6894.75, 6894.75, 7833.412)
    assert not layer.mass_only
    sleeve = 7833.412 * math.pi * (0.09**2 - 0.06**2) / 4 * 0.5
    simple = read_ross(DATA / "simple.toml").rotor
    # ROSS's own mass of each file (Rotor.m: 64.834661 and 50.991879 kg, both without
    # the disk's 32.59 kg) differ by exactly the sleeve's rho S L.
    assert imported.rotor.shaft_mass - simple.shaft_mass == pytest.approx(sleeve, rel=1e-12)
    assert imported.rotor.shaft_mass == pytest.approx(64.834661 - 32.59, abs=1e-6)
    assert simple.shaft_mass == pytest.approx(50.991879 - 32.59, abs=1e-6)
    assert "1 with layers" in " ".join(imported.notes)


def test_taper_becomes_stated_steps_that_converge():
    with pytest.warns(RotorbeamWarning, match=r"tapered element 'ShaftElement_ShaftElement 1'"):
        imported = read_ross(DATA / "taper.toml")
    rotor = imported.rotor
    assert len(rotor.segments) == 1 + 8 + 1
    steps = rotor.segments[1:9]
    # Mid-length diameters of a linear taper from (0.05, 0.01) to (0.07, 0.02).
    for k, segment in enumerate(steps):
        t = (k + 0.5) / 8
        assert segment.diameter == pytest.approx(0.05 + 0.02 * t, rel=1e-15)
        assert segment.inner_diameter == pytest.approx(0.01 + 0.01 * t, rel=1e-15)
        assert segment.length == pytest.approx(0.5 / 8, rel=1e-15)
        # ROSS's shear coefficient: Cowper's from the element's mean diameter ratio.
        assert segment.shear_coefficient == pytest.approx(
            ross_shear_coefficient(STEEL.nu, 0.015 / 0.06), rel=1e-15
        )
    # The conical frustum's volume (ROSS's element mass) is the steps' to 1/steps^2:
    frustum = (
        math.pi * 0.5 / 12 * ((0.05**2 + 0.05 * 0.07 + 0.07**2) - (0.01**2 + 0.01 * 0.02 + 0.02**2))
    )
    stepped = sum(s.area * s.length for s in steps)
    assert abs(stepped - frustum) / frustum < 0.5 / 8**2
    assert any("tapered element" in line for line in imported.header().splitlines())
    # The stepped roots converge like 1/steps^2: differences fall by ~4 a doubling
    # (3 to 5 allows for the next term of the expansion).
    roots = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)
        for steps_count in (4, 8, 16):
            r = read_ross(DATA / "taper.toml", taper_steps=steps_count).rotor
            roots.append(rb.whirl_frequencies(r, 300.0, count=2).forward.frequency)
    first, second = np.abs(roots[1] - roots[0]), np.abs(roots[2] - roots[1])
    assert np.all((3.0 < first / second) & (first / second < 5.0))


def test_bearing_table_keeps_speeds_and_maps_axes():
    rotor = read_ross(DATA / "bearing_table.toml").rotor
    table = next(b for b in rotor.bearings if b.name == "Bearing 1")
    assert table.speeds == (100.0, 300.0, 500.0, 700.0, 900.0)
    assert table.kyy == (1.0e7, 1.2e7, 1.5e7, 1.6e7, 1.65e7)  # ROSS kxx
    assert table.kzz == (2.0e7, 2.1e7, 2.4e7, 2.5e7, 2.55e7)  # ROSS kyy
    assert table.kyz == (1.0e6, 2.0e6, 3.0e6, 3.5e6, 3.6e6)  # ROSS kxy
    assert table.kzy == (-1.5e6, -2.5e6, -3.0e6, -3.2e6, -3.3e6)  # ROSS kyx
    assert table.czz == (3500.0, 3300.0, 3000.0, 2900.0, 2850.0)
    assert table.cyz == 0.0 and table.myy == 0.0  # all-zero columns read as 0
    seal = next(b for b in rotor.bearings if b.name == "Seal 0")
    assert seal.speeds == (100.0, 900.0) and seal.x == 0.25
    assert seal.kyz == (5e4, 9e4) and seal.kzy == (-5e4, -9e4)


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("unknown_class.toml", ["MagneticBearingElement_Magnetic Bearing 0", "magnetic bearings"]),
        ("mystery_class.toml", ["FluxCapacitorElement_Flux 0", "does not know"]),
        ("newer_version.toml", ["'3.2.0'", "ROSS 3.1.0", "--any-version"]),
        ("axial_force.toml", ["ShaftElement_ShaftElement 1", "axial_force", "5000.0"]),
        ("point_mass.toml", ["PointMass_Point Mass 0", "pedestal"]),
        ("pedestal.toml", ["PointMass_Point Mass 0", "n_link", "pedestal"]),
    ],
)
def test_what_cannot_be_carried_is_refused_by_name(name, words):
    with pytest.raises(RotorbeamError) as error:
        read_ross(DATA / name)
    message = str(error.value)
    assert name in message
    for word in words:
        assert word in message


def test_newer_version_read_with_a_warning_when_allowed():
    with pytest.warns(RotorbeamWarning, match=r"'3\.2\.0'.*read anyway"):
        imported = read_ross(DATA / "newer_version.toml", allow_version=True)
    assert imported.ross_version == "3.2.0"
    assert imported.rotor.segments == read_ross(DATA / "simple.toml").rotor.segments


def test_other_refusals_name_the_field():
    base = data("simple.toml")

    def refused(change) -> str:
        document = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
        change(document)
        with pytest.raises(RotorbeamError) as error:
            parse_ross(document)
        return str(error.value)

    def mixed(d):
        d["ShaftElement_ShaftElement 2"]["shear_effects"] = False

    def frequency(d):
        d["BearingElement_Bearing 0"]["frequency"] = [10.0, 20.0]

    def rotor_damping(d):
        d["parameters"] = {"alpha": 0.5}

    def no_version(d):
        del d["ross_version"]

    def gap(d):
        d["ShaftElement_ShaftElement 2"]["n"] = 5

    assert "shear_effects" in refused(mixed) and "ShaftElement_ShaftElement 2" in refused(mixed)
    assert "frequency" in refused(frequency) and "Bearing 0" in refused(frequency)
    assert "parameters.alpha" in refused(rotor_damping)
    assert "ross_version" in refused(no_version)
    assert "consecutive" in refused(gap)


def test_hutchinson_and_flags_map_to_the_model():
    base = data("simple.toml")
    document = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for key in (
        "ShaftElement_ShaftElement 0",
        "ShaftElement_ShaftElement 1",
        "ShaftElement_ShaftElement 2",
    ):
        document[key]["shear_method_calc"] = "hutchinson"
    rotor = parse_ross(document).rotor
    nu = STEEL.nu
    # Hutchinson (2001) for a hollow circle, as ROSS 3.1 writes it, by hand here:
    r2 = (0.01 / 0.06) ** 2
    r12 = (1 + r2) ** 2
    expected = (
        6 * r12 * (1 + nu) / (r12 * (7 + 12 * nu + 4 * nu**2) + 4 * r2 * (5 + 6 * nu + 2 * nu**2))
    )
    assert rotor.segments[1].shear_coefficient == pytest.approx(expected, rel=1e-15)
    for key in (
        "ShaftElement_ShaftElement 0",
        "ShaftElement_ShaftElement 1",
        "ShaftElement_ShaftElement 2",
    ):
        document[key].update(shear_effects=False, rotary_inertia=False, gyroscopic=False)
    rotor = parse_ross(document).rotor
    assert (rotor.beam, rotor.shaft_gyroscopic) == ("euler-bernoulli", False)


def test_cli_import_writes_the_model(tmp_path, capsys):
    from rotorbeam.cli import main

    out = tmp_path / "model.toml"
    assert main(["import", "ross", str(DATA / "layer.toml"), "-o", str(out)]) == 0
    assert "ROSS 3.1.0" in capsys.readouterr().out
    rotor = rb.load_model(out)
    assert rotor.segments == read_ross(DATA / "layer.toml").rotor.segments
    assert (
        main(["import", "ross", str(DATA / "newer_version.toml"), "-o", str(tmp_path / "x.toml")])
        != 0
    )
    assert "3.2.0" in capsys.readouterr().err
    assert not (tmp_path / "x.toml").exists()


def test_axial_coefficients_become_the_thrust_terms():
    """ROSS's axial kzz, czz (its z is the shaft axis) are rotorbeam's kx, cx when
    constant; a table of them or an axial added mass is warned by name, not carried."""
    document = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data("simple.toml").items()}
    document["BearingElement_Bearing 1"].update(kzz=[3e8], czz=[120.0], mzz=[0.4])
    imported = parse_ross(document)
    bearing = imported.rotor.bearings[1]
    assert (bearing.kx, bearing.cx) == (3e8, 120.0)
    assert any('"BearingElement_Bearing 1".mzz' in w for w in imported.warnings)
