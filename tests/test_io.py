"""The model-file loader: every rule rejects bad input with a message that names the
field, the value and what is allowed; good files round-trip."""

from __future__ import annotations

import codecs
import importlib.util
import math
import tomllib
import warnings

import numpy as np
import pytest

import rotorbeam as rb

from conftest import EXAMPLES

#: The example model files (examples/study_*.toml are design-study files).
MODELS = sorted(p for p in EXAMPLES.glob("*.toml") if not p.name.startswith("study_"))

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
            "segments[1].lenght: unknown key; allowed here: diameter, inner_diameter, layers, "
            "length, material, shear_coefficient",
        ),
        ("Jp = 0.02\n", "", "disks[1].Jp: missing; this key is required"),
        (
            "k = 1e7\nc = 100",
            "",
            "bearings[1]: a bearing needs coefficients: k (and c), matrix entries",
        ),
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


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_examples_round_trip(path):
    rotor = rb.load_model(path)
    again = rb.parse_model(tomllib.loads(rb.dump_model(rotor)))
    assert again == rotor


def test_round_trip_keeps_everything():
    rotor = load(BASE.replace("k = 1e7\nc = 100", "k = inf"))
    again = rb.parse_model(tomllib.loads(rb.dump_model(rotor)))
    assert again == rotor


# --- bearings: matrices, speed tables, CSV tables --------------------------------

HEAD = BASE.rsplit("[[bearings]]", 1)[0]  # the model with only the first bearing


def with_bearing(text: str) -> str:
    """The base model whose second bearing (at x = 1) is ``text``."""
    return HEAD + "[[bearings]]\nx = 1.0\n" + text


INLINE_TABLE = """name = "NDE journal"
speeds = [100.0, 200.0, 400.0]
kyy = [1e7, 2e7, 3e7]
kyz = [4e6, 5e6, 6e6]
kzy = [-4e6, -5e6, -7e6]
kzz = [2e7, 3e7, 4e7]
cyy = 1e4
czz = [2e4, 1.5e4, 1e4]
myy = 0.5
mzz = 0.0
"""


def test_matrix_bearing_loads():
    rotor = load(
        with_bearing(
            "kyy = 2e7\nkyz = 1e6\nkzy = -1e6\nkzz = 3e7\ncyy = 100\nczz = 0\nmyy = 2\nmzz = 0"
        )
    )
    bearing = rotor.bearings[1]
    assert (bearing.kyy, bearing.kyz, bearing.kzy, bearing.kzz) == (2e7, 1e6, -1e6, 3e7)
    assert (bearing.cyy, bearing.czz, bearing.myy) == (100.0, 0.0, 2.0)
    assert bearing.k is None and not bearing.isotropic
    assert not rotor.isotropic


def test_inline_speed_table_loads():
    bearing = load(with_bearing(INLINE_TABLE)).bearings[1]
    assert bearing.tabulated and bearing.name == "NDE journal"
    speeds, matrices = bearing.table()
    assert speeds.tolist() == [100.0, 200.0, 400.0]
    assert matrices[2, 0].tolist() == [[3e7, 6e6], [-7e6, 4e7]]
    assert matrices[:, 1, 0, 0].tolist() == [1e4, 1e4, 1e4]  # a constant entry of a table
    assert matrices[0, 2].tolist() == [[0.5, 0.0], [0.0, 0.0]]


def test_allow_negative_loads():
    rotor = load(with_bearing("kyy = 2e7\nkzz = 3e7\ncyy = -100\nczz = 0\nallow_negative = true"))
    assert rotor.bearings[1].cyy == -100.0 and rotor.bearings[1].allow_negative


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "kzz = 2e7\nkyy = 2e7\nk = 1e7\n",
            "bearings[2].k = 10000000.0: the isotropic k cannot be combined with the matrix "
            "entries kyy, kzz: give one form",
        ),
        (
            "kyy = 2e7\ncyy = -1.0\n",
            "bearings[2].cyy = -1.0: a direct coefficient must be zero or positive (in N s/m); "
            "set allow_negative = true",
        ),
        (
            "kyy = 2e7\nkxx = 1.0\n",
            "bearings[2].kxx: unknown key; allowed here: allow_negative, amb, c,",
        ),
        ("name = 'NDE'\n", "bearings[2]: a bearing needs coefficients"),
        (
            "speeds = [1.0, 2.0]\nkyy = [1e7, 2e7, 3e7]\n",
            "bearings[2].kyy = [10000000.0, 20000000.0, 30000000.0]: has 3 values but speeds has 2",
        ),
        (
            "speeds = [2.0, 1.0]\nkyy = [1e7, 2e7]\n",
            "bearings[2].speeds = [2.0, 1.0]: must be strictly increasing",
        ),
        (
            "kyy = 2e7\nallow_negative = 1\n",
            "bearings[2].allow_negative = 1: must be true or false",
        ),
        (
            'table = "t.csv"\nspeeds = [1.0, 2.0]\n',
            "bearings[2].table = 't.csv': cannot be combined with speeds: give the coefficients "
            "either in the CSV table or in the model file",
        ),
        (
            'table = "t.csv"\nkyy = 1e7\nk = 1e7\n',
            "bearings[2].table = 't.csv': cannot be combined with kyy, k:",
        ),
        (
            "table = 3\n",
            "bearings[2].table = 3: must be the name of a CSV file, relative to the model file's "
            "folder",
        ),
    ],
)
def test_bearing_rule_rejects_bad_input(text, message):
    # The second bearing is bearings[2]: numbered from 1, as everywhere a person reads them.
    with pytest.raises(rb.RotorbeamError) as caught:
        load(with_bearing(text))
    assert str(caught.value).startswith(message), str(caught.value)


CSV = """# short-bearing coefficients (a comment line)
speed [rpm], kyy [N/m], kyz [N/m], kzy [N/m], kzz [N/m], cyy [N s/m], czz [N s/m]

3000,  1.0e7, 2.0e6, -3.0e6, 1.5e7, 1.0e4, 1.2e4
 6000, 1.2e7, 3.0e6, -4.0e6, 1.6e7, 0.8e4, 1.0e4
"""


def csv_model(tmp_path, csv: str, extra: str = "") -> rb.Rotor:
    (tmp_path / "journal.csv").write_text(csv)
    path = tmp_path / "model.toml"
    path.write_text(with_bearing('table = "journal.csv"\n' + extra))
    return rb.load_model(path)


def csv_error(tmp_path, csv: str) -> str:
    with pytest.raises(rb.RotorbeamError) as caught:
        csv_model(tmp_path, csv)
    return str(caught.value)


def test_csv_table_loads_relative_to_the_model_file(tmp_path):
    bearing = csv_model(tmp_path, CSV, 'name = "NDE"\n').bearings[1]
    speeds, matrices = bearing.table()
    # 3000 rpm = 3000 * 2 pi / 60 rad/s = 100 pi rad/s.
    assert speeds == pytest.approx([100 * math.pi, 200 * math.pi], rel=1e-15)
    assert matrices[1, 0].tolist() == [[1.2e7, 3.0e6], [-4.0e6, 1.6e7]]
    assert matrices[:, 1].tolist() == [[[1e4, 0], [0, 1.2e4]], [[0.8e4, 0], [0, 1e4]]]
    assert not matrices[:, 2].any()  # missing columns (cyz, czy, all masses) are 0
    assert bearing.name == "NDE" and bearing.myy == 0.0


def test_csv_table_with_parse_model_base(tmp_path):
    (tmp_path / "journal.csv").write_text(CSV)
    data = tomllib.loads(with_bearing('table = "journal.csv"\n'))
    rotor = rb.parse_model(data, base=tmp_path)
    assert rotor.bearings[1].tabulated
    assert data["bearings"][1] == {"x": 1.0, "table": "journal.csv"}  # input not modified


@pytest.mark.parametrize(
    ("header", "cell", "si"),
    [
        # 1 lbf/in = 4.4482216152605 N / 0.0254 m = 175.1268352464763779... N/m.
        ("kyy [lbf/in]", "1", 175.12683524647638),
        ("kyy (lbf/in)", "2", 2 * 175.12683524647638),
        ("kyy [N/mm]", "3.5", 3500.0),
        ("kyy [MN/m]", "120", 1.2e8),
        ("kyy [N/m]", "7", 7.0),
        ("cyy [N s/m]", "10", 10.0),
        ("cyy [N*s/m]", "10", 10.0),
        ("cyy [Ns/m]", "10", 10.0),
        ("cyy [N s/mm]", "2.5", 2500.0),
        # 1 lbf s/in = 4.4482216152605 N s / 0.0254 m = 175.1268352464763779... N s/m.
        ("cyy [lbf s/in]", "1", 175.12683524647638),
        ("myy [kg]", "1.5", 1.5),
        ("myy [lb]", "1", 0.45359237),  # 1 lb = 0.45359237 kg exactly
        # Beyond the short list, any unit pint knows of the column's dimension (exact:
        # decimal prefixes, 1 kN/mm = 1e6 N/m, 1 kN s/mm = 1e6 N s/m, 1 g = 1e-3 kg).
        ("kyy [kN/mm]", "2", 2e6),
        ("kyy [kN/m]", "2.5", 2500.0),
        ("cyy [kN s/mm]", "1.5", 1.5e6),
        ("cyy [kN*s/m]", "3", 3000.0),
        ("myy [g]", "500", 0.5),
    ],
)
def test_csv_units_are_converted_to_si(tmp_path, header, cell, si):
    key = header.split()[0]
    # The other direct columns the table needs (a missing one is refused, not 0).
    others = {
        "kyy": "kzz [N/m]",
        "cyy": "kyy [N/m], kzz [N/m], czz [N s/m]",
        "myy": "kyy [N/m], kzz [N/m], mzz [kg]",
    }[key]
    zeros = ", 1e7" * others.count("[")
    csv = f"speed [rad/s], {others}, {header}\n10{zeros}, {cell}\n20{zeros}, {cell}\n"
    bearing = csv_model(tmp_path, csv).bearings[1]
    assert getattr(bearing, key) == pytest.approx((si, si), rel=1e-15, abs=0)


@pytest.mark.parametrize(
    ("unit", "factor"),
    [("rad/s", 1.0), ("rpm", math.pi / 30), ("Hz", 2 * math.pi)],
)
def test_csv_speed_units(tmp_path, unit, factor):
    csv = f"speed ({unit}), kyy [N/m], kzz [N/m]\n 1 , 1e7, 1e7\n\n# a comment\n 2 , 2e7, 2e7 \n"
    bearing = csv_model(tmp_path, csv).bearings[1]
    assert bearing.speeds == pytest.approx((factor, 2 * factor), rel=1e-15)


def test_csv_bad_unit(tmp_path):
    message = csv_error(tmp_path, "speed [rpm], kyy [lbf/s]\n1, 1\n2, 2\n")
    path = tmp_path / "journal.csv"
    assert message == (
        f"bearings[2].table = 'journal.csv': {path}, line 1, column 2 ('kyy [lbf/s]'): unit "
        "'lbf/s' is not accepted for stiffness (the unit 'lbf/s' is [length] [mass] / "
        "[time]^3); allowed: any stiffness unit, e.g. N/m, N/mm, MN/m, lbf/in, kN/mm"
    )


@pytest.mark.parametrize(
    ("csv", "where", "what"),
    [
        ("speed [rpm], kyy\n1, 1\n2, 2\n", "line 1, column 2 ('kyy')", "missing unit;"),
        ("speed [rpm], kyy []\n1, 1\n2, 2\n", "line 1, column 2 ('kyy []')", "missing unit;"),
        ("speed, kyy [N/m]\n1, 1\n2, 2\n", "line 1, column 1 ('speed')", "missing unit;"),
        (
            "speed [rpm], cyy [N/m]\n1, 1\n2, 2\n",
            "line 1, column 2 ('cyy [N/m]')",
            "unit 'N/m' is not accepted for damping (the unit 'N/m' is a stiffness); allowed: "
            "any damping unit, e.g. N s/m (also N*s/m, Ns/m), N s/mm, lbf s/in, kN s/mm",
        ),
        (
            "speed [rpm/s], kyy [N/m]\n1, 1\n2, 2\n",
            "line 1, column 1 ('speed [rpm/s]')",
            "unit 'rpm/s' is not accepted for speed (the unit 'rpm/s' is 1 / [time]^2); "
            "allowed: any speed unit, e.g. rad/s, rpm, Hz, rev/min",
        ),
        (
            "speed [rpm], myy [gal]\n1, 1\n2, 2\n",
            "line 1, column 2 ('myy [gal]')",
            "unit 'gal' is not accepted for mass (the unit 'gal' is [length]^3)",
        ),
        (
            "speed [rpm], kxx [N/m]\n1, 1\n2, 2\n",
            "line 1, column 2 ('kxx [N/m]')",
            "unknown column; kxx is ROSS's naming (x horizontal, y vertical). rotorbeam's axes "
            "are y horizontal, z vertical, spin from y to z: rename the columns kxx -> kyy, "
            "kxy -> kyz, kyx -> kzy, kyy -> kzz (ROSS's kyy is rotorbeam's kzz",
        ),
        (
            "speed [rpm], kyy [N/m], kyy [N/mm]\n1, 1, 1\n2, 2, 2\n",
            "line 1, column 3 ('kyy [N/mm]')",
            "column kyy is given twice",
        ),
        ("kyy [N/m], kzz [N/m]\n1, 1\n2, 2\n", "line 1", "no speed column"),
        ("speed [rpm]\n1\n2\n", "line 1", "no coefficient column"),
        (
            "speed [rpm], kyy [N/m]\n1, 1\n2, 1e7x\n",
            "line 3, column 2 (kyy [N/m])",
            "'1e7x' is not a number; give a finite number",
        ),
        (
            "speed [rpm], kyy [N/m]\n1, 1\n2, \n",
            "line 3, column 2 (kyy [N/m])",
            "empty cell; give a finite number (0 for none)",
        ),
        (
            "speed [rpm], kyy [N/m]\n1, 1\n2\n",
            "line 3",
            "has 1 cells but the header has 2 columns",
        ),
        (
            "speed [rpm], kyy [N/m]\n1, nan\n2, 1\n",
            "line 2, column 2 (kyy [N/m])",
            "'nan' is not finite",
        ),
        (
            "speed [rpm], kyy [N/m]\n1, 1\n2, -inf\n",
            "line 3, column 2 (kyy [N/m])",
            "'-inf' is not finite",
        ),
        (
            "speed [rpm], kyy [N/m]\n1, 1\n2, 1, 3\n",
            "line 3",
            "has 3 cells but the header has 2 columns (speed [rpm], kyy [N/m]); give one value "
            "per column",
        ),
        ("# only one row\nspeed [rpm], kyy [N/m]\n1, 1\n", "", "has 1 data row(s); a coefficient"),
        ("", "", "empty; a bearing table needs a header row"),
        (
            "speed [rad/s], kyy [N/m]\n1, 1\n\n2, 1\n2, 1\n",
            "line 5, column 1 (speed [rad/s])",
            "speeds must be strictly increasing (2 rad/s follows 2 rad/s on line 4)",
        ),
        (
            "speed [rad/s], kyy [N/m]\n-1, 1\n2, 1\n",
            "line 2, column 1 (speed [rad/s])",
            "speed -1 rad/s must be zero or positive",
        ),
        (
            "speed [rad/s], kyy [N/mm]\n1, 1\n2, -1\n",
            "line 3, column 2 (kyy [N/mm])",
            "a direct coefficient must be zero or positive (in N/m); set allow_negative = true "
            "for a support that really has negative ones (the value is written '-1', -1000.0 "
            "in SI)",
        ),
    ],
)
def test_csv_errors_name_file_line_and_column(tmp_path, csv, where, what):
    message = csv_error(tmp_path, csv)
    path = tmp_path / "journal.csv"
    prefix = f"bearings[2].table = 'journal.csv': {path}"
    expected = f"{prefix}, {where}: {what}" if where else f"{prefix}: {what}"
    assert message.startswith(expected), message


def test_csv_negative_direct_coefficient_with_allow_negative(tmp_path):
    csv = (
        "speed [rad/s], kyy [N/m], kzz [N/m], cyy [N s/m], czz [N s/m]\n"
        "1, 1e7, 1e7, -1, 0\n2, 1e7, 1e7, -2, 0\n"
    )
    bearing = csv_model(tmp_path, csv, "allow_negative = true\n").bearings[1]
    assert bearing.cyy == (-1.0, -2.0)


# --- incomplete data is refused, never read as zero ------------------------------------


@pytest.mark.parametrize(
    ("header", "missing"),
    [
        ("kyy [N/m], kyz [N/m], kzy [N/m], cyy [N s/m], czz [N s/m]", "kzz"),
        ("kyy [N/m], kzz [N/m], cyy [N s/m], cyz [N s/m], czy [N s/m]", "czz"),
        ("kyy [N/m], kzz [N/m], czz [N s/m]", "cyy"),
        ("kzz [N/m], cyy [N s/m], czz [N s/m]", "kyy"),
        ("kyy [N/m], kzz [N/m], myy [kg]", "mzz"),
        ("cyy [N s/m], czz [N s/m]", "kyy and no kzz"),
    ],
)
def test_a_csv_table_without_a_direct_column_is_refused(tmp_path, header, missing):
    cells = ", ".join(["1e7"] * (header.count(",") + 1))
    csv = f"speed [rpm], {header}\n1000, {cells}\n2000, {cells}\n"
    (tmp_path / "journal.csv").write_text(csv)
    path = tmp_path / "model.toml"
    path.write_text(with_bearing('table = "journal.csv"\nname = "NDE journal"\n'))
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    message = str(caught.value)
    # The bearing (number and name) and the missing column are named.
    assert message.startswith("bearings[2].table = 'journal.csv': "), message
    assert f"bearings[2] ('NDE journal')'s table has no {missing} column" in message
    assert "not read as zero" in message


def test_a_csv_column_of_zeros_written_out_is_zero(tmp_path):
    csv = (
        "speed [rpm], kyy [N/m], kzz [N/m], cyy [N s/m], czz [N s/m]\n"
        "1000, 1e7, 1e7, 1e3, 0\n2000, 1e7, 1e7, 1e3, 0\n"
    )
    bearing = csv_model(tmp_path, csv).bearings[1]
    assert bearing.czz == (0.0, 0.0) and bearing.cyy == (1e3, 1e3)


@pytest.mark.parametrize(
    ("text", "field", "what"),
    [
        ("c = 1e3\n", "bearings[2].k", "gives the damping c but no stiffness k"),
        ('c = 1e3\nname = "damper"\n', "bearings[2].k", "bearings[2] ('damper') gives the"),
        ("kyy = 1e7\n", "bearings[2].kzz", "gives kyy but not kzz"),
        ("kyy = 1e7\nkzz = 1e7\ncyy = 1e3\n", "bearings[2].czz", "not czz"),
        ("cyy = 1e3\nczz = 1e3\n", "bearings[2].kyy", "not kyy, kzz"),
        ("kyy = 1e7\nkzz = 1e7\nmzz = 1.0\n", "bearings[2].myy", "not myy"),
    ],
)
def test_a_bearing_without_its_stiffness_or_a_direct_entry_is_refused(text, field, what):
    with pytest.raises(rb.RotorbeamError) as caught:
        load(with_bearing(text))
    assert caught.value.path == field
    assert what in str(caught.value) and "not read as zero" in str(caught.value)


@pytest.mark.parametrize(
    ("text", "k", "c"),
    [
        ("k = 0\nc = 1e3\n", 0.0, 1e3),  # a damper only, k = 0 written out
        ("kyy = 0\nkzz = 0\ncyy = 1e3\nczz = 1e3\n", 0.0, 1e3),
        ("k = 1e7\n", 1e7, 0.0),  # a spring: damping is not required
    ],
)
def test_a_zero_written_out_is_zero(text, k, c):
    held = "\n[[bearings]]\nx = 0.5\nk = 1e8\n"  # two springs hold the rotor
    _, matrices = load(with_bearing(text + held)).bearings[1].table()
    assert matrices[0, 0].tolist() == [[k, 0.0], [0.0, k]]
    assert matrices[0, 1].tolist() == [[c, 0.0], [0.0, c]]


def test_csv_option_error_names_the_bearing(tmp_path):
    with pytest.raises(rb.RotorbeamError) as caught:
        csv_model(tmp_path, CSV, "name = 3\n")
    assert str(caught.value) == "bearings[2].name = 3: must be a string"


def test_csv_missing_file(tmp_path):
    path = tmp_path / "model.toml"
    path.write_text(with_bearing('table = "nowhere.csv"\n'))
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.load_model(path)
    assert str(caught.value).startswith(
        f"bearings[2].table = 'nowhere.csv': {tmp_path / 'nowhere.csv'}: cannot read the "
        "bearing table"
    )


def test_errors_leave_the_input_alone(tmp_path):
    (tmp_path / "journal.csv").write_text("speed [rpm], kyy [N/m]\n1, 1\n2, oops\n")
    data = tomllib.loads(with_bearing('table = "journal.csv"\nname = "NDE"\n'))
    before = repr(data)
    with pytest.raises(rb.RotorbeamError):
        rb.parse_model(data, base=tmp_path)
    assert repr(data) == before
    # and the same document with a good table then loads
    (tmp_path / "journal.csv").write_text(CSV)
    assert rb.parse_model(data, base=tmp_path).bearings[1].name == "NDE"


def round_trip(rotor: rb.Rotor) -> rb.Rotor:
    return rb.parse_model(tomllib.loads(rb.dump_model(rotor)))


@pytest.mark.parametrize(
    "text",
    [
        "k = 2e7\nc = 50\n",  # isotropic
        "kyy = 2e7\nkzz = 3e7\ncyy = 10\nczz = 20\n",  # anisotropic
        "kyy = 2e7\nkyz = 1e6\nkzy = -1e6\nkzz = 2e7\ncyy = 0\nczz = 0\ncyz = 5.0\nczy = -5.0\n",
        "kyy = 2e7\nkzz = 2e7\nmyy = 1.5\nmzz = 1.5\nmyz = 0.1\nmzy = 0.1\n",  # added mass
        INLINE_TABLE,  # tabulated
        "speeds = [1.0, 2.0]\nkyy = [0.0, 0.0]\nkzz = 1e7\n",  # a given list of zeros
        'kyy = 2e7\nkzz = 0\ncyy = -3.0\nczz = 0\nallow_negative = true\nname = "magnetic"\n',
    ],
)
def test_bearing_round_trip(text):
    rotor = load(with_bearing(text))
    assert round_trip(rotor) == rotor


def test_round_trip_writes_only_given_entries():
    rotor = load(with_bearing("kyy = 2e7\nkzz = 3e7\nkyz = 0.0\n"))
    bearing_text = rb.dump_model(rotor).rsplit("[[bearings]]", 1)[1]
    assert bearing_text.split() == ["x", "=", "1.0", "kyy", "=", "20000000.0"] + [
        "kzz",
        "=",
        "30000000.0",
    ]


def test_bearing_without_coefficients_round_trips():
    rotor = rb.Rotor(
        segments=load(BASE).segments,
        bearings=(rb.Bearing(x=0.0, k=1e7), rb.Bearing(x=1.0, k=1e7), rb.Bearing(x=0.5)),
    )
    assert round_trip(rotor) == rotor


def test_csv_bearing_dumps_inline(tmp_path):
    rotor = csv_model(tmp_path, CSV)
    text = rb.dump_model(rotor)
    assert "table" not in text and "speeds = [314.159" in text
    assert round_trip(rotor) == rotor


def _short_bearing_tool():
    spec = importlib.util.spec_from_file_location(
        "short_bearing_table", EXAMPLES.parent / "tools" / "short_bearing_table.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_journal_bearing_example_loads():
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    assert not rotor.isotropic
    inline, from_csv = rotor.bearings
    assert inline.tabulated and from_csv.tabulated
    assert (inline.name, from_csv.name) == ("DE journal", "NDE journal")
    for bearing in rotor.bearings:
        speeds, matrices = bearing.table()
        assert speeds[0] == pytest.approx(2000 * math.pi / 30, rel=1e-8)
        k = matrices[:, 0]
        assert np.all((1e7 < k[:, 0, 0]) & (k[:, 0, 0] < 1e8))  # kyy
        assert np.all((1e7 < k[:, 1, 1]) & (k[:, 1, 1] < 1e8))  # kzz
        assert np.all(k[:, 0, 1] > 0) and np.all(k[:, 1, 0] < 0)  # kyz > 0, kzy < 0
        assert np.all((1e4 < matrices[:, 1, 0, 0]) & (matrices[:, 1, 0, 0] < 1e6))


def test_journal_bearing_example_is_reproducible():
    """The CSV and the inline table are what tools/short_bearing_table.py computes."""
    tool = _short_bearing_tool()
    drive_end, non_drive_end = tool.bearing_loads(rb.load_model(tool.MODEL))
    assert tool.CSV.read_text() == tool.csv_text(non_drive_end)
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    for key in tool.KEYS:
        expected = [row[key] for row in tool.rows(drive_end)]
        assert getattr(rotor.bearings[0], key) == pytest.approx(expected, rel=1e-4)
    # Short-bearing theory at a fixed load: the journal lifts towards the centre.
    eccentricity = [row["eccentricity"] for row in tool.rows(drive_end)]
    assert 0.1 < eccentricity[-1] < eccentricity[0] < 0.6


# --- plausibility: legal values that are almost certainly a unit slip --------------------


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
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
