"""Segments with layers (sleeves): stiffness and mass summed over the layers.

References: the Euler-Bernoulli pinned-pinned shaft's closed form
``omega_n = (n pi / L)^2 sqrt(E I / (rho S))`` with ``rho S`` summed over the core and
a mass-only sleeve; the identity of a hollow Rayleigh shaft plus a full layer of the same
material filling its bore with the solid shaft (no shear coefficient enters a Rayleigh
beam, so the sums are exactly the solid section's); the finite-element reference
(:mod:`rotorbeam.fem`, which reads the same layout arrays but assembles element
matrices) on a converged mesh.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.model import Layer

STEEL = rb.Material(E=2.1e11, G=8.1e10, rho=7800.0, name="steel")
LEAD = rb.Material(E=1.6e10, G=5.6e9, rho=11340.0, name="lead")
LENGTH, DIAMETER = 1.0, 0.05


def pinned(segment: rb.Segment, **options) -> rb.Rotor:
    length = segment.length
    bearings = (rb.Bearing(0.0, math.inf), rb.Bearing(length, math.inf))
    return rb.Rotor(segments=(segment,), bearings=bearings, **options)


def test_mass_only_sleeve_scales_euler_bernoulli_frequencies():
    """A mass-only sleeve: omega_n * sqrt(rho S_total / rho S) = the bare shaft's.

    Tolerance 1e-9 relative: the closed form is exact and the roots are refined on the
    exact characteristic function to ~1e-13 (as in test_closed_forms)."""
    sleeve = Layer(diameter=0.07, inner_diameter=DIAMETER, material=LEAD, mass_only=True)
    bare = rb.Segment(LENGTH, DIAMETER, STEEL)
    sleeved = rb.Segment(LENGTH, DIAMETER, STEEL, layers=(sleeve,))
    options = dict(beam="euler-bernoulli", shaft_gyroscopic=False)
    area = math.pi * DIAMETER**2 / 4
    inertia = math.pi * DIAMETER**4 / 64
    sleeve_area = math.pi * (0.07**2 - DIAMETER**2) / 4
    total = STEEL.rho * area + LEAD.rho * sleeve_area
    closed = np.array(
        [(n * math.pi / LENGTH) ** 2 * math.sqrt(STEEL.E * inertia / total) for n in (1, 2, 3)]
    )
    found = rb.whirl_frequencies(pinned(sleeved, **options), 0.0, count=3).forward.frequency
    np.testing.assert_allclose(found, closed, rtol=1e-9)
    plain = rb.whirl_frequencies(pinned(bare, **options), 0.0, count=3).forward.frequency
    np.testing.assert_allclose(found / plain, math.sqrt(STEEL.rho * area / total), rtol=1e-9)


def test_full_layer_in_the_bore_is_the_solid_rayleigh_shaft():
    """Hollow shaft + a stiff layer of the same material filling the bore = the solid
    shaft (Rayleigh, spinning, gyroscopic): E I, rho S, rho I and rho I_p are the solid
    section's sums exactly. Tolerance 1e-10: both are roots of exact characteristic
    functions refined to ~1e-13; the summed properties differ by round-off only."""
    core = Layer(diameter=0.03, material=STEEL)
    layered = rb.Segment(LENGTH, DIAMETER, STEEL, inner_diameter=0.03, layers=(core,))
    solid = rb.Segment(LENGTH, DIAMETER, STEEL)
    a = rb.whirl_frequencies(pinned(layered, beam="rayleigh"), 800.0, count=3)
    b = rb.whirl_frequencies(pinned(solid, beam="rayleigh"), 800.0, count=3)
    np.testing.assert_allclose(a.forward.frequency, b.forward.frequency, rtol=1e-10)
    np.testing.assert_allclose(a.backward.frequency, b.backward.frequency, rtol=1e-10)
    assert layered.mass == pytest.approx(solid.mass, rel=1e-14)


def test_layered_timoshenko_rotor_agrees_with_the_finite_element_reference():
    """A stepped Timoshenko rotor with a stiff and a mass-only layer, a disk and
    flexible damped bearings, spinning: exact roots vs the FE reference.

    The FE roots converge as h^2 here (measured: the error falls by 4.0 from 30 to 60
    to 120 elements a field, 1.3e-6 -> 3.1e-7 on the third mode), so the two meshes'
    Richardson extrapolation ``(4 f_120 - f_60) / 3`` is compared, to 3e-8 relative
    (its remainder, measured below 1e-8); the error at 120 elements must also be 4
    times smaller than at 60 (+-20 %), so the FE roots do converge to the exact ones.
    A layer left out or summed wrong moves the roots by percents."""
    stiff = Layer(diameter=0.06, inner_diameter=0.05, material=STEEL)
    sleeve = Layer(diameter=0.09, inner_diameter=0.06, material=LEAD, mass_only=True)
    segments = (
        rb.Segment(0.3, 0.04, STEEL),
        rb.Segment(0.5, 0.05, STEEL, layers=(stiff, sleeve)),
        rb.Segment(0.3, 0.04, STEEL),
    )
    rotor = rb.Rotor(
        segments=segments,
        disks=(rb.Disk(0.55, 12.0, 0.05, 0.09),),
        bearings=(rb.Bearing(0.05, 2e7, 300.0), rb.Bearing(1.05, 3e7, 400.0)),
    )
    whirl = rb.whirl_frequencies(rotor, 600.0, count=3)
    exact = np.concatenate([whirl.forward.eigenvalue, whirl.backward.eigenvalue])
    meshes = [
        whirl_eigenvalues(fe_model(rotor, elements_per_field=n), 600.0, count=12).omega
        for n in (60, 120)
    ]
    for root in exact:
        coarse, fine = (m[np.argmin(np.abs(m - root))] for m in meshes)
        assert abs((4 * fine - coarse) / 3 - root) <= 3e-8 * abs(root), (root, coarse, fine)
        if abs(coarse - root) > 1e-8 * abs(root):
            assert 3.2 <= abs(coarse - root) / abs(fine - root) <= 4.8


def test_layers_read_from_a_model_file_with_units_and_written_back():
    text = """
    [materials.steel]
    E = 2.1e11
    G = 8.1e10
    rho = 7800
    [materials.lead]
    E = 1.6e10
    G = 5.6e9
    rho = 11340
    [[segments]]
    length = 1.0
    diameter = 0.05
    material = "steel"
    layers = [{ diameter = "70 mm", inner_diameter = "50 mm", material = "lead", mass_only = true }]
    [[bearings]]
    x = 0.0
    k = inf
    [[bearings]]
    x = 1.0
    k = inf
    """
    import tomllib

    rotor = rb.parse_model(tomllib.loads(text))
    (layer,) = rotor.segments[0].layers
    assert layer.diameter == pytest.approx(0.07, rel=1e-15)
    assert layer.mass_only and layer.material.name == "lead"
    again = rb.parse_model(tomllib.loads(rb.dump_model(rotor)))
    assert again.segments == rotor.segments


@pytest.mark.parametrize(
    ("layer", "path"),
    [
        ('{ diameter = 0.07, material = "tin" }', "segments[1].layers[1].material"),
        ('{ diameter = 0.07, material = "steel", colour = 1 }', "segments[1].layers[1].colour"),
        ('{ material = "steel" }', "segments[1].layers[1].diameter"),
        (
            '{ diameter = 0.07, inner_diameter = 0.08, material = "steel" }',
            "segments[1].layers[1].inner_diameter",
        ),
    ],
)
def test_bad_layers_are_refused_by_name(layer, path):
    import tomllib

    text = f"""
    [materials.steel]
    E = 2.1e11
    G = 8.1e10
    rho = 7800
    [[segments]]
    length = 1.0
    diameter = 0.05
    material = "steel"
    layers = [{layer}]
    [[bearings]]
    x = 0.0
    k = inf
    [[bearings]]
    x = 1.0
    k = inf
    """
    with pytest.raises(RotorbeamError) as error:
        rb.parse_model(tomllib.loads(text))
    assert error.value.path == path


def test_show_lists_the_layers_and_their_sums(tmp_path, capsys):
    from rotorbeam.cli import main

    sleeve = Layer(diameter=0.07, inner_diameter=DIAMETER, material=LEAD, mass_only=True)
    rotor = pinned(rb.Segment(LENGTH, DIAMETER, STEEL, layers=(sleeve,)))
    path = tmp_path / "sleeved.toml"
    path.write_text(rb.dump_model(rotor), encoding="utf-8")
    assert main(["show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "segments[1].layers[1]: d 70 mm, d_in 50 mm, lead, mass only" in out
    # rho S of the core and the sleeve, by hand:
    total = STEEL.rho * math.pi * DIAMETER**2 / 4 + LEAD.rho * math.pi * (0.07**2 - DIAMETER**2) / 4
    assert f"rho S {total:.6g} kg/m" in out
