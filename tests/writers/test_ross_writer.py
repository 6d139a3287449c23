"""The ROSS rotor-file writer: export then import gives the same model's roots.

References: the invariant that splitting a segment changes no exact root (the exported
file is the model cut into finite elements, read back as one segment per element), the
file's own structure (the layout ROSS 3.1.0's ``Rotor.load`` reads, see
tests/data/ross/README.md), and the FE error the writer reports, checked here to
fall with the tolerance asked. That ROSS itself loads the files and agrees to its mesh
error is the opt-in cross-check (tools/ross_crosscheck.py; numbers in
tests/validation/data/ross_compressor.md). No ROSS here.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.model import Layer
from rotorbeam.readers.ross import parse_ross
from rotorbeam.writers.ross import MASS_ONLY_MODULUS, ross_text, write_ross

STEEL = rb.Material(E=2.1e11, G=8.1e10, rho=7850.0, name="steel")
BRONZE = rb.Material(E=1.1e11, G=4.1e10, rho=8800.0, name="bronze")


def model(*, mass_only: bool = False, **bearing) -> rb.Rotor:
    sleeve = Layer(diameter=0.08, inner_diameter=0.06, material=BRONZE, mass_only=mass_only)
    table = rb.Bearing(
        1.1,
        speeds=(200.0, 400.0, 600.0, 800.0),
        kyy=(2e7, 2.4e7, 2.7e7, 2.9e7),
        kyz=(1e6, 2e6, 2.5e6, 3e6),
        kzy=(-2e6, -3e6, -3.5e6, -4e6),
        kzz=(3e7, 3.2e7, 3.4e7, 3.5e7),
        cyy=(3000.0, 2900.0, 2800.0, 2700.0),
        czz=3500.0,
        name="NDE journal",
    )
    return rb.Rotor(
        segments=(
            rb.Segment(0.2, 0.05, STEEL),
            rb.Segment(0.5, 0.06, STEEL, inner_diameter=0.02, layers=(sleeve,)),
            rb.Segment(0.4, 0.05, STEEL),
        ),
        disks=(rb.Disk(0.45, 9.0, 0.03, 0.055),),
        bearings=(rb.Bearing(0.05, **(bearing or {"k": 1.5e7, "c": 600.0})), table),
        name="two-bearing test rotor",
    )


def roots(rotor: rb.Rotor, spin: float = 500.0) -> np.ndarray:
    whirl = rb.whirl_frequencies(rotor, spin, count=3)
    sets = (whirl.forward, whirl.backward, whirl.mixed, whirl.planar)
    return np.sort_complex(np.concatenate([s.eigenvalue for s in sets]))


def test_export_then_import_gives_the_same_roots():
    """Same roots to 1e-10 relative: the exported file holds the same shaft cut at 3
    elements a segment, and cuts change no exact root (only round-off in the sums of
    positions and in the refined roots, ~1e-13)."""
    rotor = model()
    export = ross_text(rotor, elements_per_segment=3)
    back = parse_ross(tomllib.loads(export.text)).rotor
    assert len(back.segments) == 3 * 3  # 3 elements a segment, read as one segment each
    assert back.bearings[1].speeds == rotor.bearings[1].speeds
    np.testing.assert_allclose(roots(back), roots(rotor), rtol=1e-10)
    assert back.mass == pytest.approx(rotor.mass, rel=1e-13)


def test_mass_only_layer_is_written_soft_and_reads_back_within_its_stiffness():
    """A mass-only layer becomes an element of E = G = 1000 Pa: its bending stiffness is
    1000 I_layer / (E I_core) = 2e-8 of the core's here, which moves the roots by at
    most half that: 1e-7 relative allows for it, and nothing else may differ."""
    rotor = model(mass_only=True)
    export = ross_text(rotor, elements_per_segment=2)
    assert any("segments[2].layers[1] is mass-only" in w for w in export.warnings)
    document = tomllib.loads(export.text)
    moduli = {
        (v["material"]["E"], v["material"]["G_s"])
        for k, v in document.items()
        if k.startswith("ShaftElement_")
    }
    assert moduli == {(STEEL.E, STEEL.G), (MASS_ONLY_MODULUS, MASS_ONLY_MODULUS)}
    back = parse_ross(document).rotor
    np.testing.assert_allclose(roots(back), roots(rotor), rtol=1e-7)


def test_default_mesh_meets_its_tolerance_and_refines_with_it():
    rotor = model()
    coarse = ross_text(rotor, tolerance=1e-3)
    fine = ross_text(rotor, tolerance=1e-5)
    assert coarse.fe_error <= 1e-3 and fine.fe_error <= 1e-5
    assert fine.elements_per_field.sum() > coarse.elements_per_field.sum()
    assert "refined until" in fine.text.splitlines()[2]


def test_file_has_the_layout_ross_reads():
    export = ross_text(model(), elements_per_segment=2)
    document = tomllib.loads(export.text)
    assert document["ross_version"] == "3.1.0" and document["parameters"] == {}
    shafts = {k: v for k, v in document.items() if k.startswith("ShaftElement_")}
    first = shafts["ShaftElement_ShaftElement 0"]
    assert set(first) >= {"L", "idl", "odl", "idr", "odr", "n", "material", "shear_effects"}
    assert set(first["material"]) == {"name", "rho", "E", "G_s", "color"}
    # Two elements (core and sleeve) on each of the 2 nodes of segment 2, and 2
    # elements a segment (each segment's shared out among its fields).
    nodes = [v["n"] for v in shafts.values()]
    assert len(nodes) == len(set(nodes)) + 2 and len(set(nodes)) == 3 * 2
    bearing = document["BearingElement_NDE journal"]
    # rotorbeam kyy, kyz, kzy, kzz -> ROSS kxx, kxy, kyx, kyy
    assert bearing["kxx"] == [2e7, 2.4e7, 2.7e7, 2.9e7]
    assert bearing["kxy"] == [1e6, 2e6, 2.5e6, 3e6]
    assert bearing["kyx"] == [-2e6, -3e6, -3.5e6, -4e6]
    assert bearing["kyy"] == [3e7, 3.2e7, 3.4e7, 3.5e7]
    assert bearing["cyy"] == [3500.0] * 4 and bearing["speed"] == [200.0, 400.0, 600.0, 800.0]
    assert document["DiskElement_Disk 0"]["m"] == 9.0


def test_what_ross_cannot_hold_is_refused_or_warned_by_name(tmp_path):
    target = tmp_path / "rigid.toml"
    with pytest.raises(RotorbeamError, match=r"bearings\[1\].*rigid"):
        write_ross(model(k=math.inf), target, elements_per_segment=2)
    assert not target.exists() and not (tmp_path / "rigid.toml.part").exists()
    unbalanced = model()
    unbalanced = rb.Rotor(
        segments=(
            rb.Segment(0.2, 0.05, STEEL, shear_coefficient=0.8),
            *unbalanced.segments[1:],
        ),
        disks=(rb.Disk(0.45, 9.0, 0.03, 0.055, eccentricity=1e-5),),
        bearings=unbalanced.bearings,
    )
    with pytest.warns(RotorbeamWarning) as caught:
        write_ross(unbalanced, tmp_path / "out.toml", elements_per_segment=2)
    messages = " ".join(str(w.message) for w in caught)
    assert "disks[1].eccentricity" in messages
    assert "segments[1].shear_coefficient = 0.8" in messages


def test_cli_export(tmp_path, capsys):
    from rotorbeam.cli import main

    source = tmp_path / "model.toml"
    source.write_text(rb.dump_model(model()), encoding="utf-8")
    out = tmp_path / "rotor.ross.toml"
    code = main(["export", "ross", str(source), "-o", str(out), "--elements-per-segment", "2"])
    assert code == 0
    assert "ROSS 3.1.0" in capsys.readouterr().out
    back = parse_ross(tomllib.loads(out.read_text(encoding="utf-8"))).rotor
    np.testing.assert_allclose(roots(back), roots(model()), rtol=1e-10)


def test_thrust_terms_are_ross_axial_and_torsional_ones_warned():
    rotor = model(kyy=1.5e7, kzz=1.5e7, cyy=600.0, czz=600.0, kx=2e8, cx=50.0, kt=1e5)
    export = ross_text(rotor, elements_per_segment=2)
    document = tomllib.loads(export.text)
    bearing = document["BearingElement_Bearing 0"]
    assert (bearing["kzz"], bearing["czz"]) == (2e8, 50.0)
    assert any("bearings[1].kt (torsional support) is not carried" in w for w in export.warnings)
    back = parse_ross(document).rotor.bearings[0]
    assert (back.kx, back.cx, back.kt) == (2e8, 50.0, 0.0)
