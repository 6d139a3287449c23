"""The model-file loader: every rule rejects bad input with a message that names the
field, the value and what is allowed; good files round-trip."""

from __future__ import annotations

import codecs
import math
import tomllib
import warnings

import pytest

import rotorbeam as rb

from conftest import EXAMPLES

BASE = """
[model]
name = "test rotor"
beam = "timoshenko"
shaft_gyroscopic = true

[materials.steel]
E = 210e9
nu = 0.3
rho = 7900

[[segments]]
length = 0.5
diameter = 0.04
material = "steel"

[[segments]]
length = 0.5
diameter = 0.03
inner_diameter = 0.01
material = "steel"
shear_coefficient = 0.75

[[disks]]
x = 0.5
mass = 5.0
Jd = 0.01
Jp = 0.02
eccentricity = 1e-5
phase = 0.5

[[bearings]]
x = 0.0
k = 1e7
c = 100

[[bearings]]
x = 1.0
k = 1e7
"""


def load(text: str) -> rb.Rotor:
    return rb.parse_model(tomllib.loads(text))


def test_base_model_loads():
    rotor = load(BASE)
    assert rotor.name == "test rotor"
    assert rotor.length == pytest.approx(1.0)
    assert rotor.segments[1].inner_diameter == 0.01
    assert rotor.segments[0].shear_coefficient is None
    # Cowper's formula for a solid circle with nu = 0.3: 6 (1.3) / (7 + 1.8).
    assert rotor.segments[0].kappa == pytest.approx(7.8 / 8.8, rel=1e-15)
    assert rotor.bearings[1].c == 0.0
    assert rotor.disks[0].unbalance == pytest.approx(5e-5 * complex(math.cos(0.5), math.sin(0.5)))


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        # missing and unknown keys
        (
            "length = 0.5\ndiameter = 0.04\n",
            "diameter = 0.04\n",
            "segments[1].length: missing; this key is required",
        ),
        (
            "length = 0.5\ndiameter = 0.04\n",
            "lenght = 0.5\ndiameter = 0.04\n",
            "segments[1].lenght: unknown key; allowed here: diameter, inner_diameter, length, "
            "material, shear_coefficient",
        ),
        ("Jp = 0.02\n", "", "disks[1].Jp: missing; this key is required"),
        ("k = 1e7\nc = 100", "c = 100", "bearings[1].k: missing; this key is required"),
        ('beam = "timoshenko"', 'beam = "timoshenko"\nsolver = 1', "model.solver: unknown key"),
        ("[materials.steel]", "[material.steel]", "material: unknown key"),
        # non-positive lengths, diameters, densities, moduli
        (
            "length = 0.5\ndiameter = 0.04",
            "length = 0.0\ndiameter = 0.04",
            "segments[1].length = 0.0: must lie in [1e-06, 10000] (in m)",
        ),
        (
            "diameter = 0.04",
            "diameter = -0.04",
            "segments[1].diameter = -0.04: must lie in [1e-06, 10000] (in m)",
        ),
        (
            "rho = 7900",
            "rho = 0",
            "materials.steel.rho = 0: must lie in [1e-12, 1e+06] (in kg/m^3)",
        ),
        (
            "E = 210e9",
            "E = -210e9",
            "materials.steel.E = -210000000000.0: must lie in [1000, 1e+18] (in Pa)",
        ),
        (
            "rho = 7900",
            'rho = "7900"',
            "materials.steel.rho = '7900': must be a number (in kg/m^3)",
        ),
        (
            "rho = 7900",
            "rho = nan",
            "materials.steel.rho = nan: must be a number (in kg/m^3), not NaN",
        ),
        # inner >= outer diameter
        (
            "inner_diameter = 0.01",
            "inner_diameter = 0.03",
            "segments[2].inner_diameter = 0.03: must be smaller than the outer diameter 0.03 m",
        ),
        (
            "inner_diameter = 0.01",
            "inner_diameter = -0.01",
            "segments[2].inner_diameter = -0.01: must lie in [0, 10000] (in m)",
        ),
        # items off the shaft
        ("x = 0.5\n", "x = 1.2\n", "disks[1].x = 1.2: is off the shaft, which runs from 0 to 1 m"),
        (
            "x = 0.0\n",
            "x = -0.1\n",
            "bearings[1].x = -0.1: is off the shaft, which runs from 0 to 1 m",
        ),
        # unknown material
        (
            'material = "steel"\nshear',
            'material = "titanium"\nshear',
            "segments[2].material = 'titanium': unknown material; defined: 'steel'",
        ),
        # materials need exactly two of E, G, nu, and a Poisson ratio in (-1, 0.5)
        ("nu = 0.3\n", "", "materials.steel: give exactly two of E, G, nu (got E)"),
        (
            "nu = 0.3\n",
            "nu = 0.3\nG = 80e9\n",
            "materials.steel: give exactly two of E, G, nu (got E, G, nu)",
        ),
        ("nu = 0.3", "nu = 0.5", "materials.steel.nu = 0.5: Poisson's ratio must lie in (-1, 0.5)"),
        (
            "nu = 0.3",
            "nu = -1.0",
            "materials.steel.nu = -1.0: Poisson's ratio must lie in (-1, 0.5)",
        ),
        (
            "E = 210e9\nnu = 0.3",
            "E = 210e9\nG = 50e9",
            "materials.steel.nu = 1.1: Poisson's ratio E/(2G) - 1 with E = 2.1e+11 Pa and "
            "G = 5e+10 Pa must lie in (-1, 0.5)",
        ),
        # negative stiffness, damping, mass, inertia
        (
            "k = 1e7\nc = 100",
            "k = -1e7\nc = 100",
            "bearings[1].k = -10000000.0: must lie in [0, 1e+15] (in N/m) or be inf (rigid)",
        ),
        (
            "c = 100",
            "c = -100",
            "bearings[1].c = -100: must lie in [0, 1e+12] (in N s/m)",
        ),
        (
            "mass = 5.0",
            "mass = -5.0",
            "disks[1].mass = -5.0: must lie in [0, 1e+09] (in kg)",
        ),
        (
            "Jd = 0.01",
            "Jd = -0.01",
            "disks[1].Jd = -0.01: must lie in [0, 1e+09] (in kg m^2)",
        ),
        (
            "Jp = 0.02",
            "Jp = -0.02",
            "disks[1].Jp = -0.02: must lie in [0, 1e+09] (in kg m^2)",
        ),
        (
            "eccentricity = 1e-5",
            "eccentricity = -1e-5",
            "disks[1].eccentricity = -1e-05: must lie in [0, 1e+12] (in m)",
        ),
        # the shear coefficient
        (
            "shear_coefficient = 0.75",
            "shear_coefficient = 1.5",
            "segments[2].shear_coefficient = 1.5: must lie in [0.001, 1]",
        ),
        # model options
        ('beam = "timoshenko"', 'beam = "bernoulli"', "model.beam = 'bernoulli': must be one of"),
        (
            "shaft_gyroscopic = true",
            'shaft_gyroscopic = "yes"',
            "model.shaft_gyroscopic = 'yes': must be true or false",
        ),
        # analysis options
        (
            "[[bearings]]\nx = 0.0",
            "[analysis]\nmodes = 0\n\n[[bearings]]\nx = 0.0",
            "analysis.modes = 0: must be an integer from 1 to 100",
        ),
        (
            "[[bearings]]\nx = 0.0",
            "[analysis]\nspeed_range = [100.0, 50.0]\n\n[[bearings]]\nx = 0.0",
            "analysis.speed_range = [100.0, 50.0]: needs min < max (rad/s)",
        ),
        (
            "[[bearings]]\nx = 0.0",
            "[analysis]\nallowable_stress = -1.0\n\n[[bearings]]\nx = 0.0",
            "analysis.allowable_stress = -1.0: must lie in [1000, 1e+15] (in Pa)",
        ),
        # booleans are not numbers
        ("mass = 5.0", "mass = true", "disks[1].mass = True: must be a number (in kg)"),
    ],
)
def test_rule_rejects_bad_input(old, new, message):
    assert old in BASE, old
    with pytest.raises(rb.RotorbeamError) as caught:
        load(BASE.replace(old, new, 1))
    assert str(caught.value).startswith(message)


def test_rotor_without_supports():
    text = BASE.split("[[bearings]]")[0]
    with pytest.raises(rb.RotorbeamError) as caught:
        load(text)
    assert str(caught.value) == (
        "bearings: the rotor needs supports (k > 0) at two or more axial positions to be "
        "held; found no bearing"
    )


def test_rotor_with_one_support_position():
    text = BASE.replace("x = 1.0\nk = 1e7", "x = 0.0\nk = 1e7")
    with pytest.raises(rb.RotorbeamError) as caught:
        load(text)
    assert "found 1 position(s) with k > 0" in str(caught.value)


def test_rotor_without_segments():
    text = BASE.replace("[[segments]]", "[[unused]]")
    with pytest.raises(rb.RotorbeamError) as caught:
        load(text)
    assert str(caught.value).startswith("unused: unknown key")


def test_missing_materials_table():
    text = BASE.replace("[materials.steel]\nE = 210e9\nnu = 0.3\nrho = 7900\n", "")
    with pytest.raises(rb.RotorbeamError) as caught:
        load(text)
    assert str(caught.value) == "materials: missing; this key is required"


def test_error_carries_path_value_and_allowed():
    with pytest.raises(rb.RotorbeamError) as caught:
        load(BASE.replace("diameter = 0.04", "diameter = -0.04", 1))
    error = caught.value
    assert error.path == "segments[1].diameter"
    assert error.value == -0.04
    assert error.allowed == "must lie in [1e-06, 10000] (in m)"
    assert isinstance(error, ValueError)


def test_invalid_toml_names_file_and_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(BASE + "\n[[[\n")
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    assert str(caught.value).startswith(f"{path}: not valid TOML:")
    assert "line" in str(caught.value)


def test_missing_file(tmp_path):
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(tmp_path / "nowhere.toml")
    assert "cannot read the model file" in str(caught.value)


@pytest.mark.parametrize(
    ("raw", "offset"),
    [
        (BASE.replace("test rotor", "caf\u00e9").encode("latin-1"), BASE.index("test rotor") + 3),
        (BASE.encode("utf-16"), 0),
        (b"\xff" + BASE.encode(), 0),
        (BASE.encode()[:40] + b"\xff" + BASE.encode()[40:], 40),
        (codecs.BOM_UTF8 + b"[model]\nname = 'a\xe9'\n", 3 + 17),
    ],
    ids=["latin-1", "utf-16", "leading-ff", "stray-ff", "bom-then-latin-1"],
)
def test_not_utf8_names_file_and_byte(tmp_path, raw, offset):
    path = tmp_path / "model.toml"
    path.write_bytes(raw)
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: not UTF-8 text at byte {offset} (")
    assert message.endswith("save the model file as UTF-8")


def test_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "model.toml"
    path.write_bytes(codecs.BOM_UTF8 + BASE.encode())
    assert rb.load_model(path).name == "test rotor"


@pytest.mark.parametrize("nested", ["[" * 5000 + "]" * 5000, "{a = " * 5000 + "1" + "}" * 5000])
def test_nested_too_deeply(tmp_path, nested):
    path = tmp_path / "deep.toml"
    path.write_text(BASE + f"\n[extra]\nvalue = {nested}\n")
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    assert str(caught.value) == f"{path}: arrays or inline tables nested too deeply"


def test_integer_with_too_many_digits(tmp_path):
    path = tmp_path / "digits.toml"
    path.write_text(BASE.replace("length = 0.5", "length = 1" + "0" * 5000, 1))
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    assert str(caught.value).startswith(f"{path}: not a usable TOML file:")


def test_integer_too_large_for_a_float():
    with pytest.raises(rb.RotorbeamError) as caught:
        load(BASE.replace("length = 0.5", "length = 1" + "0" * 400, 1))
    assert str(caught.value) == (
        "segments[1].length = an integer of 401 digits: too large to be a number (in m)"
    )
    assert caught.value.path == "segments[1].length"


def test_odd_keys_are_quoted_on_one_line():
    with pytest.raises(rb.RotorbeamError) as caught:
        load(BASE.replace("[model]\n", '[model]\n"a\\nb" = 1\n'))
    assert str(caught.value).startswith('model."a\\nb": unknown key;')
    assert "\n" not in str(caught.value)


def test_rigid_bearing_written_as_inf():
    rotor = load(BASE.replace("k = 1e7\nc = 100", "k = inf"))
    assert rotor.bearings[0].rigid


def test_items_anywhere_and_adding_up():
    text = BASE + "\n[[disks]]\nx = 0.5\nmass = 1.0\nJd = 0.0\nJp = 0.0\n"
    lay = rb.layout(load(text))
    station = int(abs(lay.x - 0.5).argmin())
    assert lay.mass[station] == pytest.approx(6.0)
    assert lay.disks[station] == (0, 1)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_examples_round_trip(path):
    rotor = rb.load_model(path)
    again = rb.parse_model(tomllib.loads(rb.dump_model(rotor)))
    assert again == rotor


def test_round_trip_keeps_everything():
    rotor = load(BASE.replace("k = 1e7\nc = 100", "k = inf"))
    again = rb.parse_model(tomllib.loads(rb.dump_model(rotor)))
    assert again == rotor


# --- plausibility: legal values that are almost certainly a unit slip --------------------


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_examples_load_without_warnings(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rb.load_model(path)


def millimetres(text: str) -> str:
    """BASE with every length written in mm by mistake."""
    for key in ("length", "diameter", "inner_diameter", "x"):
        for value in ("0.5", "0.04", "0.03", "0.01", "0.0", "1.0"):
            text = text.replace(f"\n{key} = {value}\n", f"\n{key} = {float(value) * 1000:g}\n")
    return text


def test_a_model_in_millimetres_warns_of_each_slip():
    with pytest.warns(rb.RotorbeamWarning) as caught:
        rotor = load(millimetres(BASE))
    assert rotor.length == 1000.0
    messages = [str(w.message) for w in caught]
    assert messages == [
        "the shaft is 1000 m long (over 100 m): lengths are in m; were they given in mm?",
        "segments[1].diameter = 40 m (and 1 more segments) is over 10 m: diameters are in m; "
        "were they given in mm?",
        f"the rotor's mass is {rotor.mass:g} kg (over 1e+06 kg): masses are in kg, densities "
        "in kg/m^3 and lengths in m; was one given in other units?",
    ]


def test_a_heavy_disk_warns_of_the_mass():
    with pytest.warns(
        rb.RotorbeamWarning, match=r"^the rotor's mass is 2.00001e\+06 kg \(over 1e\+06 kg\)"
    ):
        load(BASE.replace("mass = 5.0", "mass = 2e6"))
