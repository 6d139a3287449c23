"""The model's validity range: extreme magnitudes are refused up front, naming the field,
the value and the range; everything inside gives finite section properties."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import model

from conftest import steel

STEEL = steel()


def segment(**changes) -> rb.Segment:
    given = {"length": 0.5, "diameter": 0.04, "material": STEEL} | changes
    return rb.Segment(**given)


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (
            lambda: rb.Disk(x=0.1, mass=1.0, Jd=1e308),
            "Jd = 1e+308: must lie in [0, 1e+09] (in kg m^2)",
        ),
        (
            lambda: rb.Disk(x=0.1, mass=1.0, Jp=1e308),
            "Jp = 1e+308: must lie in [0, 1e+09] (in kg m^2)",
        ),
        (lambda: rb.Disk(x=0.1, mass=1e308), "mass = 1e+308: must lie in [0, 1e+09] (in kg)"),
        (
            lambda: rb.Disk(x=0.1, mass=1.0, eccentricity=1e308),
            "eccentricity = 1e+308: must lie in [0, 1e+12] (in m)",
        ),
        (
            lambda: rb.Bearing(x=0.0, k=1e308),
            "k = 1e+308: must lie in [0, 1e+15] (in N/m) or be inf (rigid)",
        ),
        (
            lambda: rb.Bearing(x=0.0, k=1e7, c=1e308),
            "c = 1e+308: must lie in [0, 1e+12] (in N s/m)",
        ),
        (lambda: segment(diameter=1e-300), "diameter = 1e-300: must lie in [1e-06, 10000] (in m)"),
        (lambda: segment(diameter=1e308), "diameter = 1e+308: must lie in [1e-06, 10000] (in m)"),
        (lambda: segment(length=1e308), "length = 1e+308: must lie in [1e-06, 10000] (in m)"),
        (
            lambda: segment(shear_coefficient=1e-300),
            "shear_coefficient = 1e-300: must lie in [0.001, 1]",
        ),
        (
            lambda: segment(diameter=0.04, inner_diameter=0.04 - 1e-9),
            "inner_diameter = 0.039999999: leaves a wall thinner than 1e-06 m in the outer "
            "diameter 0.04 m",
        ),
        (
            lambda: rb.Material(E=1e308, G=80e9, rho=7900.0),
            "E = 1e+308: must lie in [1000, 1e+18] (in Pa)",
        ),
        (
            lambda: rb.Material(E=210e9, G=80e9, rho=1e308),
            "rho = 1e+308: must lie in [1e-12, 1e+06] (in kg/m^3)",
        ),
        (
            lambda: rb.Material.from_constants(E=1e3, nu=0.3, rho=7900.0),
            "G = 384.6153846153846: E / (2 (1 + nu)) from the given constants must lie in "
            "[1000, 1e+18] (in Pa)",
        ),
        (
            lambda: rb.ReportOptions(speed_range=(0.0, 1e308)),
            "speed_range[2] = 1e+308: must lie in [0, 1e+07] (in rad/s)",
        ),
        (
            lambda: rb.ReportOptions(modes=10**9),
            "modes = 1000000000: must be an integer from 1 to 100",
        ),
        (
            lambda: rb.ReportOptions(speed_points=10**12),
            "speed_points = 1000000000000: must be an integer from 10 to 1000000",
        ),
        (
            lambda: rb.ReportOptions(allowable_stress=1e308),
            "allowable_stress = 1e+308: must lie in [1000, 1e+15] (in Pa)",
        ),
    ],
)
def test_extreme_magnitudes_are_refused(build, message):
    with pytest.raises(rb.RotorbeamError) as caught:
        build()
    assert str(caught.value) == message


def test_rigid_support_is_still_inf():
    assert rb.Bearing(x=0.0, k=math.inf).rigid
    assert rb.Bearing(x=0.0, k=model.MAX_STIFFNESS).k == 1e15


@pytest.mark.parametrize("diameter", model.LENGTH_RANGE)
@pytest.mark.parametrize("length", model.LENGTH_RANGE)
@pytest.mark.parametrize("rho", model.DENSITY_RANGE)
def test_section_properties_finite_at_the_bounds(diameter, length, rho):
    material = rb.Material.from_constants(E=model.MODULUS_RANGE[1], nu=0.3, rho=rho)
    piece = rb.Segment(length=length, diameter=diameter, material=material)
    values = [piece.area, piece.inertia, piece.section_modulus, piece.kappa, piece.mass]
    assert all(math.isfinite(v) and v > 0.0 for v in values)


def test_bounds_are_documented_in_the_model_page():
    from rotorbeam import report_options  # the report options' bounds (MAX_MODES, ...)

    from conftest import ROOT

    page = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    section = page.split("## Valid inputs and warnings", 1)[1].split("\n## ", 1)[0]
    for name in (
        "LENGTH_RANGE",
        "MODULUS_RANGE",
        "DENSITY_RANGE",
        "SHEAR_COEFFICIENT_RANGE",
        "MAX_MASS",
        "MAX_INERTIA",
        "MAX_ECCENTRICITY",
        "MAX_STIFFNESS",
        "MAX_DAMPING",
        "MAX_SPEED",
        "STRESS_RANGE",
        "MAX_SPEED_POINTS",
        "MAX_MODES",
        "PLAUSIBLE_LENGTH",
        "PLAUSIBLE_DIAMETER",
        "PLAUSIBLE_MASS",
    ):
        value = getattr(model if hasattr(model, name) else report_options, name)
        shown = [f"{v:g}" for v in value] if isinstance(value, tuple) else [f"{value:g}"]
        for text in shown:
            assert text in section, (name, text)


def test_long_field_gives_finite_characteristic():
    # One field with lambda L > ~745 (1000 m of 40 mm shaft at 100 rad/s) underflowed the
    # basis determinant (a non-finite Delta inside the validity range). The bounded
    # column is now taken at the field's end, exp(-lambda) added to the logarithm.
    shaft = rb.Segment(length=1000.0, diameter=0.04, material=STEEL)
    rotor = rb.Rotor(segments=(shaft,), bearings=(rb.Bearing(0.0, 1e7), rb.Bearing(1000.0, 1e7)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        delta = rb.characteristic(rotor, [100.0, 100.0 + 1j], [0.0, 0.0])
    assert np.isfinite(delta.value).all() and np.isfinite(delta.log_si).all()


def test_rotor_repr_is_one_short_line_with_what_is_on_the_shaft():
    import rotorbeam as rb

    from conftest import EXAMPLES

    rotor = rb.load_model(EXAMPLES / "compressor_6stage.toml")
    text = repr(rotor)
    assert "\n" not in text and len(text) < 250
    assert text.startswith(f"Rotor({rotor.name!r}: {len(rotor.segments)} segments")
    assert f"L = {rotor.length:.6g} m" in text and f"{rotor.mass:.6g} kg" in text
    assert f"{len(rotor.disks)} disks" in text and "2 bearings (isotropic, damped)" in text
    assert "[machine] centrifugal-compressor" in text
    bare = rotor.with_options(shaft_gyroscopic=False)
    assert "shaft gyroscopic moment off" in repr(bare)


def test_the_readme_model_loads_and_says_what_it_shows():
    """The README's model file at a glance is a model the loader accepts, as written."""
    import tomllib

    from conftest import ROOT

    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme.split("## The model file", 1)[1].split("```toml\n", 1)[1].split("```", 1)[0]
    model = rb.parse_model_file(tomllib.loads(block))
    rotor = model.rotor
    assert rotor.length == pytest.approx(1.0, rel=1e-15)  # "1000 mm"
    assert rotor.bearings[1].tabulated and not rotor.bearings[1].isotropic
    assert rotor.machine is not None and model.options.units.speed == "rpm"
