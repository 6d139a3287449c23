"""Units in model files: each unit against hand arithmetic with its conversion factor,
errors that name the field, the unit and the dimension expected, and files rewritten in
engineering units that give the same rotor as the SI ones."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
import tomllib
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rotorbeam as rb
from rotorbeam import units
from rotorbeam.io import read_model

from conftest import EXAMPLES, ROOT

# Exact definitions the hand arithmetic uses (not pint's): 1 in = 0.0254 m,
# 1 lbf = 0.45359237 kg * 9.80665 m/s^2 = 4.4482216152605 N, 1 lb = 0.45359237 kg.
INCH = 0.0254
LBF = 4.4482216152605
POUND = 0.45359237


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [
        ("120 mm", units.LENGTH, 120 / 1000),
        ("25 um", units.LENGTH, 25 / 1e6),
        ("25 µm", units.LENGTH, 25 / 1e6),  # U+00B5 micro sign
        ("25 μm", units.LENGTH, 25 / 1e6),  # U+03BC Greek mu
        ("2 mil", units.LENGTH, 2 * INCH / 1000),  # a thousandth of an inch, not an angle
        ("3 in", units.LENGTH, 3 * INCH),
        ("1.5 m", units.LENGTH, 1.5),
        ("4910 g", units.MASS, 4.91),
        ("2 lb", units.MASS, 2 * POUND),
        ("12400 kg mm^2", units.INERTIA, 12400 / 1e6),
        ("12400 kg*mm**2", units.INERTIA, 12400 / 1e6),
        ("90 deg", units.ANGLE, math.pi / 2),
        ("45 deg", units.ANGLE, math.pi / 4),
        ("0.5 rad", units.ANGLE, 0.5),
        ("12000 rpm", units.SPEED, 12000 * 2 * math.pi / 60),
        ("50 Hz", units.SPEED, 50 * 2 * math.pi),  # a cycle per second is 2 pi rad/s
        ("1.2 kHz", units.SPEED, 1200 * 2 * math.pi),
        ("300 rad/s", units.SPEED, 300.0),
        ("1.2e5 lbf/in", units.STIFFNESS, 1.2e5 * LBF / INCH),
        ("100 MN/m", units.STIFFNESS, 1e8),
        ("2.5 N/mm", units.STIFFNESS, 2500.0),
        ("40 lbf s/in", units.DAMPING, 40 * LBF / INCH),
        ("10 N s/mm", units.DAMPING, 1e4),
        ("10 N*s/mm", units.DAMPING, 1e4),
        ("10 N·s/mm", units.DAMPING, 1e4),
        ("210 GPa", units.PRESSURE, 210e9),
        ("410 MPa", units.PRESSURE, 410e6),
        ("30e3 psi", units.PRESSURE, 30e3 * LBF / INCH**2),
        ("7900 kg/m^3", units.DENSITY, 7900.0),
        ("7.9 g/cm^3", units.DENSITY, 7900.0),
        ("12 g mm", units.UNBALANCE, 12 / 1e6),
        ("0.5 oz in", units.UNBALANCE, 0.5 * POUND / 16 * INCH),  # 1 oz = 1/16 lb
        ("-3e7 N/m", units.STIFFNESS, -3e7),  # signs are the model's business
    ],
)
def test_each_unit_converts_to_si(text, kind, si):
    written = []
    value = units.convert(text, kind, "field", written)
    # The conversion is exact up to one final rounding (fractions), and the hand
    # product above rounds at most three times: they agree to a few ulp.
    assert value == pytest.approx(si, rel=1e-15, abs=0)
    assert written == [units.Written(path="field", text=text, value=value, unit=kind.si)]


@pytest.mark.parametrize(
    ("text", "si"),
    [("100 mm", 0.1), ("20 mm", 0.02), ("25 um", 2.5e-5), ("12400 kg mm^2", 0.0124)],
)
def test_decimal_units_are_exact(text, si):
    """Correctly rounded: a file in mm gives bit for bit the numbers of a file in m
    (pint's floats give 2.4999999999999998e-05 for 25 um)."""
    kind = units.INERTIA if "kg" in text else units.LENGTH
    assert units.convert(text, kind, "f", []) == si


@settings(max_examples=100, deadline=None, derandomize=True, database=None)
@given(st.decimals(min_value=-1e7, max_value=1e7, allow_nan=False, allow_infinity=False, places=7))
def test_decimal_units_are_correctly_rounded(number):
    """Any decimal written in m is the bare number's double, and in mm (um) the double
    nearest to it / 1e3 (/ 1e6): exact fractions, one rounding (Python's Fraction)."""
    text = str(number)
    assert units.convert(f"{text} m", units.LENGTH, "f", []) == float(text)
    assert units.convert(f"{text} mm", units.LENGTH, "f", []) == float(Fraction(text) / 1000)
    assert units.convert(f"{text} um", units.LENGTH, "f", []) == float(Fraction(text) / 10**6)


def test_bare_numbers_and_other_values_pass_unchanged():
    for value in (0.1, 7, True, None, {"a": 1}, math.inf):
        assert units.convert(value, units.LENGTH, "f", []) is value
    assert units.convert([1.0, "1 km"], units.LENGTH, "f", []) == [1.0, 1000.0]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "12 kg",
            "segments[3].length = '12 kg': the unit 'kg' is a mass, but a length is "
            "expected (in m, e.g. '120 mm')",
        ),
        (
            "3000 rpm",
            "segments[3].length = '3000 rpm': the unit 'rpm' is a speed, but a length is "
            "expected (in m, e.g. '120 mm')",
        ),
        (
            "12 m/s",
            "segments[3].length = '12 m/s': the unit 'm/s' is [length] / [time], but a length "
            "is expected (in m, e.g. '120 mm')",
        ),
        (
            "12 furlongz",
            "segments[3].length = '12 furlongz': unknown unit 'furlongz'; give a length with "
            "its unit, e.g. '120 mm', or a bare number in m",
        ),
        (
            "twelve mm",
            "segments[3].length = 'twelve mm': not a number with a unit; give a length with "
            "its unit, e.g. '120 mm', or a bare number in m",
        ),
        (
            "12 m**99",
            "segments[3].length = '12 m**99': 'm**99' is not a unit; give a length with its "
            "unit, e.g. '120 mm', or a bare number in m",
        ),
        (
            "12",
            "segments[3].length = '12': must be a number (in m) or a string with its unit, "
            "e.g. '120 mm'",
        ),
        ("1e999 m", "segments[3].length = '1e999 m': too large to be a number (in m)"),
    ],
)
def test_bad_units_name_field_unit_and_dimension(text, message):
    with pytest.raises(rb.RotorbeamError) as caught:
        units.convert(text, units.LENGTH, "segments[3].length", [])
    assert str(caught.value) == message
    assert caught.value.path == "segments[3].length"


MODEL = """
[materials.steel]
E = "210 GPa"
nu = 0.3
rho = "7.9 g/cm^3"

[[segments]]
length = "500 mm"
diameter = "40 mm"
material = "steel"

[[segments]]
length = "0.5 m"
diameter = "30 mm"
inner_diameter = "10 mm"
material = "steel"

[[disks]]
x = "500 mm"
mass = "5000 g"
Jd = "10000 kg mm^2"
Jp = 0.02
eccentricity = "10 um"
phase = "90 deg"

[[bearings]]
x = "0 mm"
k = "1e4 N/mm"
c = "0.1 N s/mm"

[[bearings]]
x = "1000 mm"
speeds = ["3000 rpm", "100 Hz"]
kyy = ["1e5 lbf/in", 2e7]
kzz = "20 MN/m"
cyy = "1 lbf s/in"
czz = 0                   # written out: a missing direct entry is refused
myy = "1 lb"
mzz = 0

[analysis]
speed_range = ["0 rpm", "6000 rpm"]
operating_range = ["50 Hz", "60 Hz"]
allowable_stress = "120 MPa"
"""


def test_every_table_of_a_model_file_converts():
    model = rb.parse_model_file(tomllib.loads(MODEL))
    rotor, options = model.rotor, model.options
    steel = rotor.segments[0].material
    assert (steel.E, steel.rho) == (210e9, 7900.0)
    assert [s.length for s in rotor.segments] == [0.5, 0.5]
    assert rotor.segments[1].inner_diameter == 0.01
    disk = rotor.disks[0]
    assert (disk.x, disk.mass, disk.Jd, disk.Jp, disk.eccentricity) == (0.5, 5.0, 0.01, 0.02, 1e-5)
    assert disk.phase == math.pi / 2
    first, second = rotor.bearings
    assert (first.k, first.c) == (1e7, 100.0)
    assert second.speeds == pytest.approx((100 * math.pi, 200 * math.pi), rel=1e-15)
    assert second.kyy == pytest.approx((1e5 * LBF / INCH, 2e7), rel=1e-15)
    assert (second.kzz, second.myy) == (2e7, POUND)
    assert second.cyy == pytest.approx(LBF / INCH, rel=1e-15)
    assert options.speed_range == pytest.approx((0.0, 200 * math.pi), rel=1e-15)
    assert options.operating_range == pytest.approx((100 * math.pi, 120 * math.pi))
    assert options.allowable_stress == 120e6


def test_errors_in_a_file_name_the_path_from_1():
    bad = MODEL.replace('speeds = ["3000 rpm", "100 Hz"]', 'speeds = ["3000 rpm", "100 mm"]')
    with pytest.raises(rb.RotorbeamError, match=r"^bearings\[2\]\.speeds\[2\] = '100 mm': the "):
        rb.parse_model(tomllib.loads(bad))
    bad = MODEL.replace('E = "210 GPa"', 'E = "210 GHz"')
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.parse_model(tomllib.loads(bad))
    assert str(caught.value).startswith(
        "materials.steel.E = '210 GHz': the unit 'GHz' is a speed, but a modulus or stress "
        "is expected (in Pa"
    )


@pytest.mark.parametrize(
    ("old", "new", "start"),
    [
        # Rules checked after the conversion echo what was written, not the SI number.
        ('length = "500 mm"', 'length = "-50 mm"', "segments[1].length = '-50 mm': must lie"),
        ('mass = "5000 g"', 'mass = "-5 kg"', "disks[1].mass = '-5 kg': "),
        (
            'speed_range = ["0 rpm", "6000 rpm"]',
            'speed_range = ["6000 rpm", "0 rpm"]',
            "analysis.speed_range = ['6000 rpm', '0 rpm']: ",
        ),
        (
            'kyy = ["1e5 lbf/in", 2e7]',
            'kyy = ["-1e5 lbf/in", 2e7]',
            "bearings[2].kyy[1] = '-1e5 lbf/in': a direct coefficient must be zero or positive",
        ),
        (
            'speeds = ["3000 rpm", "100 Hz"]',
            'speeds = ["3000 rpm", "10 Hz"]',
            "bearings[2].speeds = ['3000 rpm', '10 Hz']: must be strictly increasing",
        ),
    ],
)
def test_errors_echo_the_value_as_written(old, new, start):
    assert old in MODEL
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.parse_model(tomllib.loads(MODEL.replace(old, new)))
    assert str(caught.value).startswith(start), str(caught.value)
    assert "-0.05" not in str(caught.value)


def test_the_input_document_is_not_modified():
    data = tomllib.loads(MODEL)
    before = repr(data)
    rb.parse_model(data)
    assert repr(data) == before


def test_read_model_records_what_was_written(tmp_path):
    path = tmp_path / "model.toml"
    path.write_text(MODEL, encoding="utf-8")
    model = read_model(path)
    assert model.rotor == rb.load_model(path)
    by_path = {w.path: w for w in model.written}
    assert by_path["segments[1].length"] == units.Written("segments[1].length", "500 mm", 0.5, "m")
    assert by_path["bearings[2].speeds[2]"].text == "100 Hz"
    assert by_path["analysis.operating_range[1]"].unit == "rad/s"
    assert "disks[1].Jp" not in by_path  # a bare number: SI, nothing to record
    assert len(model.written) == 27  # counted by hand in MODEL


#: kandouci2024.toml with every number written with a unit where it is exact.
REWRITES = [
    ("E = 210e9", 'E = "210 GPa"'),
    ("rho = 7900", 'rho = "7900 kg/m^3"'),
    ("length = 0.10\n", 'length = "100 mm"\n'),
    ("length = 0.40\n", 'length = "400 mm"\n'),
    ("length = 0.20\n", 'length = "200 mm"\n'),
    ("diameter = 0.020", 'diameter = "20 mm"'),
    ("diameter = 0.040", 'diameter = "40 mm"'),
    ("diameter = 0.030", 'diameter = "30 mm"'),
    ("x = 0.1\n", 'x = "100 mm"\n'),
    ("x = 0.6\n", 'x = "600 mm"\n'),
    ("x = 1.0\n", 'x = "1000 mm"\n'),
    ("x = 0.8\n", 'x = "800 mm"\n'),
    ("x = 1.2\n", 'x = "1.2 m"\n'),
    ("mass = 4.91", 'mass = "4910 g"'),
    ("Jd = 0.0124", 'Jd = "12400 kg mm^2"'),
    ("Jp = 0.0248", 'Jp = "24800 kg mm^2"'),
    ("eccentricity = 1e-6", 'eccentricity = "1 um"'),
    ("phase = 0.7853981633974483", 'phase = "45 deg"'),
    ("phase = 1.5707963267948966", 'phase = "90 deg"'),
    ("k = 1e8\n", 'k = "100 MN/m"\n'),
    ("c = 10000.0\n", 'c = "10 N s/mm"\n'),
    ("speed_range = [0.0, 4000.0]", 'speed_range = ["0 rpm", "4000 rad/s"]'),
    ("allowable_stress = 410e6", 'allowable_stress = "410 MPa"'),
]


def test_an_example_rewritten_with_units_is_the_same_rotor():
    text = (EXAMPLES / "kandouci2024.toml").read_text(encoding="utf-8")
    for old, new in REWRITES:
        assert old in text, old
        text = text.replace(old, new)
    assert "length = 0" not in text and "diameter = 0" not in text  # all rewritten
    assert rb.parse_model(tomllib.loads(text)) == rb.load_model(EXAMPLES / "kandouci2024.toml")


def list_of(value):
    return value if isinstance(value, list) else []


def test_dump_of_a_model_with_units_writes_si():
    model = rb.parse_model_file(tomllib.loads(MODEL))
    text = rb.dump_model(model)  # the rotor and its [analysis] options
    data = tomllib.loads(text)
    strings = [
        (table, key, value)
        for table in ("segments", "disks", "bearings")
        for item in data[table]
        for key, value in item.items()
        if key != "material" and any(isinstance(v, str) for v in [value, *list_of(value)])
    ]
    assert strings == []  # only numbers: SI
    assert data["segments"][1]["inner_diameter"] == 0.01
    assert data["analysis"]["allowable_stress"] == 120e6
    again = rb.parse_model_file(data)
    assert again.rotor == model.rotor and again.options == model.options


def test_a_file_without_units_does_not_load_pint():
    """pint's registry costs about a second: SI files and ``import rotorbeam`` skip it."""
    code = (
        "import sys, rotorbeam as rb\n"
        f"rb.load_model({str(EXAMPLES / 'kandouci2024.toml')!r})\n"
        "assert 'pint' not in sys.modules, 'pint imported'\n"
        f"rb.load_model({str(EXAMPLES / 'kandouci2024_units.toml')!r})\n"
        "assert 'pint' in sys.modules\n"
    )
    env = {"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_the_model_page_example_with_units_loads():
    page = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    block = page.split("## Units and disks from geometry", 1)[1]
    block = block.split("```toml\n", 1)[1].split("```", 1)[0]
    head = (
        '[materials.steel]\nE = "210 GPa"\nnu = 0.3\nrho = 7850\n\n[[bearings]]\nx = 0\nk = 1e8\n'
    )
    rotor = rb.parse_model(tomllib.loads(head + block))
    assert rotor.segments[0].diameter == pytest.approx(0.75 * INCH, rel=1e-15)
    disk = rotor.disks[0]
    assert disk.mass * disk.eccentricity == pytest.approx(12e-6, rel=1e-15)  # 12 g mm
    assert rotor.bearings[1].cyy == pytest.approx(50 * LBF / INCH, rel=1e-15)


def test_ns_per_m_is_refused_with_a_hint():
    """pint reads "Ns" as a nanosecond; the CSV tables accept "Ns/m" (their own list)."""
    with pytest.raises(rb.RotorbeamError) as caught:
        units.convert("500 Ns/m", units.DAMPING, "bearings[1].c", [])
    assert str(caught.value) == (
        "bearings[1].c = '500 Ns/m': unknown unit 'Ns/m' (write N s with a space, or N*s); "
        "give a damping with its unit, e.g. '500 lbf s/in', or a bare number in N s/m"
    )


def test_a_long_unit_is_refused_before_pint_reads_it():
    with pytest.raises(rb.RotorbeamError) as caught:
        units.convert("1 " + "m " * 5000, units.LENGTH, "segments[3].length", [])
    assert caught.value.path == "segments[3].length"
    assert len(str(caught.value)) < 300 and "...' is not a unit; give a length" in str(caught.value)


def test_the_bearing_tables_units_mean_the_same_in_model_files():
    """bearing_table keeps its own short list of header units (exact constants, no pint
    at import); each means in a model file what it means in a CSV header."""
    from rotorbeam.bearing_table import UNITS

    kinds = {"speed": units.SPEED, "stiffness": units.STIFFNESS}
    kinds |= {"damping": units.DAMPING, "mass": units.MASS}
    for kind, spellings in UNITS.items():
        for spelling, factor in spellings.items():
            value = units.convert(f"1 {spelling}", kinds[kind], "f", [])
            assert value == pytest.approx(factor, rel=1e-15), spelling


MACHINE_SI = """
[machine]
min_speed = 600.0
mcs = 900.0
trip = 945.0
probes = [0.1, 0.6]

[[machine.stages]]
x = 0.6
power = 2000.0
diameter = 0.2
height = 0.01
density_ratio = 1.3

[[machine.clearances]]
x = 0.6
diametral = 0.0005
"""

MACHINE_UNITS = """
[machine]
min_speed = "600 rad/s"
mcs = "9000 rpm"
trip = "945 rad/s"
probes = ["100 mm", "600 mm"]

[[machine.stages]]
x = "600 mm"
power = "2 kW"
diameter = "200 mm"
height = "10 mm"
density_ratio = 1.3

[[machine.clearances]]
x = "0.6 m"
diametral = "0.5 mm"
"""


def test_machine_table_with_units():
    from rotorbeam.machine import machine_from_table

    converted, written = units.to_si(tomllib.loads(MACHINE_UNITS))
    machine = machine_from_table(converted["machine"])
    assert machine.mcs == pytest.approx(9000 * 2 * math.pi / 60, rel=1e-15)
    # The rest exact (mm, kW): the SI table's Machine once mcs is put back.
    want = machine_from_table(tomllib.loads(MACHINE_SI)["machine"])
    assert dataclasses.replace(machine, mcs=900.0) == want
    assert [w.path for w in written][-3:] == [
        "machine.stages[1].height",
        "machine.clearances[1].x",
        "machine.clearances[1].diametral",
    ]
    bad = MACHINE_UNITS.replace('power = "2 kW"', 'power = "2 kN"')
    with pytest.raises(rb.RotorbeamError, match=r"^machine\.stages\[1\]\.power = '2 kN': the unit"):
        units.to_si(tomllib.loads(bad))


def test_machine_table_with_units_through_the_command_line(capsys, tmp_path):
    from rotorbeam.cli import main

    path = tmp_path / "machine.toml"
    model = (EXAMPLES / "kandouci2024_c2000.toml").read_text(encoding="utf-8")
    path.write_text(model + MACHINE_UNITS.replace('mcs = "9000 rpm"', 'mcs = "900 rad/s"'))
    path_si = tmp_path / "machine_si.toml"
    path_si.write_text(model + MACHINE_SI)
    outputs = []
    for file in (path, path_si):
        assert main(["ucs", str(file), "--json"]) == 0
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1]
