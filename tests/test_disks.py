"""Disks from geometry and unbalance from a balance grade: the hollow-cylinder formulas
against hand arithmetic, an independent numerical integration and the classical solid
cylinder; the grade against ISO 21940-11 worked by hand; the loader's input forms."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from scipy import integrate

import rotorbeam as rb
from rotorbeam.disks import GRADES, grade_eccentricity, hollow_cylinder, parse_grade
from rotorbeam.io import read_model

from conftest import EXAMPLES


def test_hollow_cylinder_by_hand():
    # Do = 0.2 m, Di = 0.02 m, w = 0.02 m, rho = 7900 kg/m^3 (the paper's disk 1):
    # m  = 7900 pi (0.04 - 0.0004) / 4 * 0.02 = 7900 * 0.0099 * 0.02 pi = 1.5642 pi kg
    # Jp = m (0.04 + 0.0004) / 8 = 1.5642 pi * 0.00505 = 0.00789921 pi kg m^2
    # Jd = Jp / 2 + m 0.0004 / 12 = (0.003949605 + 0.00005214) pi = 0.004001745 pi kg m^2
    disk = hollow_cylinder(outer_diameter=0.2, inner_diameter=0.02, width=0.02, rho=7900.0)
    # A handful of roundings on each side: 1e-14.
    assert disk.mass == pytest.approx(1.5642 * math.pi, rel=1e-14)
    assert disk.Jp == pytest.approx(0.00789921 * math.pi, rel=1e-14)
    assert disk.Jd == pytest.approx(0.004001745 * math.pi, rel=1e-14)


def integrated(do: float, di: float, w: float, rho: float) -> tuple[float, float, float]:
    """Mass, Jd, Jp of the hollow cylinder by quadrature over r, theta, x (dV = r dr
    dtheta dx): m = int rho, Jp = int rho r^2, Jd = int rho (r^2 sin^2 theta + x^2) about a
    diameter through the centre."""
    bounds = (-w / 2, w / 2, 0.0, 2 * math.pi, di / 2, do / 2)  # x, theta, r (inner first)

    def quad(f):
        value, _ = integrate.tplquad(
            lambda r, t, x: rho * f(r, t, x) * r, *bounds, epsabs=0, epsrel=1e-12
        )
        return value

    return (
        quad(lambda r, t, x: 1.0),
        quad(lambda r, t, x: (r * math.sin(t)) ** 2 + x**2),
        quad(lambda r, t, x: r**2),
    )


@pytest.mark.parametrize(
    ("do", "di", "w", "rho"),
    [(0.2, 0.02, 0.02, 7900.0), (0.5, 0.0, 0.3, 2700.0), (0.08, 0.06, 0.12, 7850.0)],
    ids=["paper-disk", "solid-thick", "sleeve-longer-than-wide"],
)
def test_hollow_cylinder_against_numerical_integration(do, di, w, rho):
    disk = hollow_cylinder(outer_diameter=do, inner_diameter=di, width=w, rho=rho)
    mass, jd, jp = integrated(do, di, w, rho)
    # Smooth polynomial integrands, epsrel = 1e-12 asked of the quadrature: 1e-10.
    assert disk.mass == pytest.approx(mass, rel=1e-10)
    assert disk.Jd == pytest.approx(jd, rel=1e-10)
    assert disk.Jp == pytest.approx(jp, rel=1e-10)


def test_solid_cylinder_and_thin_disk_limits():
    # Solid cylinder, radius R, length w: Jp = m R^2 / 2, Jd = m (3 R^2 + w^2) / 12.
    disk = hollow_cylinder(outer_diameter=0.3, inner_diameter=0.0, width=0.8, rho=7800.0)
    assert disk.Jp == pytest.approx(disk.mass * 0.15**2 / 2, rel=1e-15)
    assert disk.Jd == pytest.approx(disk.mass * (3 * 0.15**2 + 0.8**2) / 12, rel=1e-15)
    # The thin disk: Jd -> Jp / 2 as w -> 0; the gap is m w^2 / 12 = (2/3) w^2 / (Do^2 +
    # Di^2) of Jp, 1.6e-12 here.
    thin = hollow_cylinder(outer_diameter=0.2, inner_diameter=0.02, width=1e-6, rho=7800.0)
    assert thin.Jd / thin.Jp - 0.5 == pytest.approx(2 / 3 * 1e-12 / 0.0404, rel=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"inner_diameter": 0.2}, "inner_diameter = 0.2: must be smaller than the outer_diameter"),
        ({"width": 0.0}, "width = 0.0: must lie in [1e-06, 10000] (in m)"),
        ({"rho": -1.0}, "rho = -1.0: must lie in [1e-12, 1e+06] (in kg/m^3)"),
    ],
)
def test_hollow_cylinder_rejects_bad_geometry(kwargs, message):
    values = {"outer_diameter": 0.2, "inner_diameter": 0.02, "width": 0.02, "rho": 7900.0}
    with pytest.raises(rb.RotorbeamError) as caught:
        hollow_cylinder(**(values | kwargs))
    assert str(caught.value).startswith(message)


def test_grade_by_hand():
    # ISO 21940-11, e_per = G / Omega. G2.5 at 3000 rpm (Omega = 100 pi rad/s):
    # e = 2.5 mm/s / 314.159 rad/s = 7.9577e-3 mm = 7.96 um, the value read off the
    # standard's chart; a 100 kg rotor may keep U = m e = 795.77 g mm.
    e = grade_eccentricity(2.5, 3000 * 2 * math.pi / 60)
    assert e == pytest.approx(2.5e-3 / (100 * math.pi), rel=1e-15)
    assert e == pytest.approx(7.96e-6, abs=0.005e-6)  # the chart's three digits
    assert 100 * e * 1e6 == pytest.approx(795.77, abs=0.005)  # g mm
    # G6.3 at 50 Hz (the same speed): e = 6.3 / (100 pi) mm = 20.05 um.
    assert grade_eccentricity(6.3, 100 * math.pi) == pytest.approx(20.0535e-6, rel=1e-5)


def test_grades_parse_and_refuse():
    assert [parse_grade(f"G{g:g}") for g in GRADES] == list(GRADES)
    assert parse_grade(" G 2.5 ") == 2.5
    for bad in ("G3", "2.5", 2.5, "G-1", "g2.5"):
        with pytest.raises(rb.RotorbeamError, match=r"^grade = .*: must be a balance quality"):
            parse_grade(bad)


# --- the loader ---------------------------------------------------------------

HEAD = """
[materials.steel]
E = 210e9
nu = 0.3
rho = 7900

[[segments]]
length = 0.4
diameter = 0.04
material = "steel"

[[segments]]
length = 0.4
diameter = 0.03
material = "steel"

[[bearings]]
x = 0.0
k = 1e7

[[bearings]]
x = 0.8
k = 1e7

[[disks]]
"""


def disk(text: str) -> rb.Disk:
    return rb.parse_model(tomllib.loads(HEAD + text)).disks[0]


def error(text: str) -> str:
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.parse_model(tomllib.loads(HEAD + text))
    return str(caught.value)


def test_disk_from_geometry_with_the_shaft_as_bore():
    got = disk('x = 0.2\nouter_diameter = "200 mm"\nwidth = "20 mm"\nmaterial = "steel"\n')
    want = hollow_cylinder(outer_diameter=0.2, inner_diameter=0.04, width=0.02, rho=7900.0)
    assert (got.mass, got.Jd, got.Jp) == (want.mass, want.Jd, want.Jp)
    on_the_thinner = disk("x = 0.6\nouter_diameter = 0.2\nwidth = 0.02\nrho = 7800\n")
    want = hollow_cylinder(outer_diameter=0.2, inner_diameter=0.03, width=0.02, rho=7800.0)
    assert on_the_thinner.mass == want.mass
    given = disk("x = 0.6\nouter_diameter = 0.2\ninner_diameter = 0.05\nwidth = 0.02\nrho = 7800\n")
    assert (
        given.Jp
        == hollow_cylinder(outer_diameter=0.2, inner_diameter=0.05, width=0.02, rho=7800.0).Jp
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "x = 0.2\nmass = 1\nJd = 0.1\nJp = 0.2\nouter_diameter = 0.2\n",
            "disks[1]: give either mass, Jd, Jp or the geometry outer_diameter, width, material "
            "(or rho), not both (got Jd, Jp, mass, outer_diameter)",
        ),
        (
            "x = 0.2\nouter_diameter = 0.2\n",
            "disks[1].width: missing (and material (or rho)); a disk from its geometry needs",
        ),
        ('x = 0.2\nwidth = 0.02\nmaterial = "steel"\n', "disks[1].outer_diameter: missing;"),
        (
            'x = 0.2\nouter_diameter = 0.2\nwidth = 0.02\nmaterial = "steel"\nrho = 7900\n',
            "disks[1].rho = 7900: give material or rho, not both",
        ),
        (
            'x = 0.2\nouter_diameter = 0.2\nwidth = 0.02\nmaterial = "brass"\n',
            "disks[1].material = 'brass': unknown material; defined: 'steel'",
        ),
        (
            "x = 0.4\nouter_diameter = 0.2\nwidth = 0.02\nrho = 7900\n",
            "disks[1].inner_diameter: missing; x = 0.4 m is at a step of the shaft (diameters "
            "0.03, 0.04 m): give the disk's bore",
        ),
        (
            "x = 0.9\nouter_diameter = 0.2\nwidth = 0.02\nrho = 7900\n",
            "disks[1].x = 0.9: is off the shaft, which runs from 0 to 0.8 m",
        ),
        (
            "x = 0.2\nouter_diameter = 0.03\nwidth = 0.02\nrho = 7900\n",
            "disks[1].inner_diameter = 0.04: must be smaller than the outer_diameter 0.03 m",
        ),
        ("x = 0.2\n", "disks[1]: a disk needs mass, Jd and Jp, or its geometry"),
        ("x = 0.2\nmass = 1\nJd = 0.1\n", "disks[1].Jp: missing; this key is required"),
    ],
)
def test_disk_forms_are_refused_naming_the_fields(text, message):
    assert error(text).startswith(message)


INERTIA = "x = 0.2\nmass = 4.0\nJd = 0.01\nJp = 0.02\n"


def test_unbalance_forms():
    assert disk(INERTIA + 'unbalance = "12 g mm"\n').eccentricity == 3e-6  # 1.2e-5 / 4
    assert disk(INERTIA + "unbalance = 1.2e-5\n").eccentricity == 3e-6
    graded = disk(INERTIA + 'grade = "G2.5"\ngrade_speed = "3000 rpm"\nphase = "90 deg"\n')
    assert graded.eccentricity == pytest.approx(2.5e-3 / (100 * math.pi), rel=1e-15)
    assert graded.phase == math.pi / 2
    assert disk(INERTIA + 'eccentricity = "25 um"\n').eccentricity == 2.5e-5
    assert disk(INERTIA).eccentricity == 0.0
    from_geometry = disk(
        'x = 0.2\nouter_diameter = 0.2\nwidth = 0.02\nrho = 7900\nunbalance = "5 g mm"\n'
    )
    assert from_geometry.mass * from_geometry.eccentricity == pytest.approx(5e-6, rel=1e-15)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            'eccentricity = 1e-6\nunbalance = "12 g mm"\n',
            "disks[1].unbalance = '12 g mm': give one unbalance form: eccentricity (m), unbalance "
            "(kg m, e.g. '12 g mm') or grade (e.g. 'G2.5', with grade_speed), not eccentricity "
            "and unbalance",
        ),
        ('grade = "G2.5"\n', "disks[1].grade_speed: missing; a balance grade needs its speed"),
        ("grade_speed = 300\n", "disks[1].grade_speed = 300: is the speed of a balance grade"),
        ('grade = "G3"\ngrade_speed = 300\n', "disks[1].grade = 'G3': must be a balance quality"),
        ('grade = "G2.5"\ngrade_speed = 0\n', "disks[1].grade_speed = 0: must be positive"),
        (
            'unbalance = "12 g"\n',
            "disks[1].unbalance = '12 g': the unit 'g' is a mass, but an unbalance",
        ),
        ("unbalance = -1e-5\n", "disks[1].unbalance = -1e-05: must lie in [0, 1e+21] (in kg m)"),
        ("unbalance = 1" + "0" * 400 + "\n", "disks[1].unbalance = an integer of 401 digits: too"),
    ],
)
def test_unbalance_forms_are_refused_naming_the_fields(text, message):
    assert error(INERTIA + text).startswith(message)


def test_unbalance_needs_a_mass():
    text = 'x = 0.2\nmass = 0\nJd = 0\nJp = 0\nunbalance = "1 g mm"\n'
    assert error(text).startswith("disks[1].unbalance = '1 g mm': needs a disk mass > 0")
    text = 'x = 0.2\nmass = -1\nJd = 0\nJp = 0\nunbalance = "1 g mm"\n'
    assert error(text).startswith("disks[1].mass = -1: must lie in [0, 1e+09] (in kg)")


def test_show_records_what_was_derived(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(
        HEAD + 'x = 0.2\nouter_diameter = 0.2\nwidth = 0.02\nmaterial = "steel"\n'
        'grade = "G6.3"\ngrade_speed = "3000 rpm"\n',
        encoding="utf-8",
    )
    model = read_model(path)
    derived = {d.path: d for d in model.derived}
    assert sorted(derived) == [
        "disks[1].Jd",
        "disks[1].Jp",
        "disks[1].eccentricity",
        "disks[1].mass",
    ]
    assert derived["disks[1].mass"].value == model.rotor.disks[0].mass
    assert "the shaft's diameter at x" in derived["disks[1].mass"].source
    assert derived["disks[1].eccentricity"].unit == "m"


# --- the paper's rotor written in engineering units ----------------------------


def test_the_paper_rotor_in_engineering_units():
    """examples/kandouci2024_units.toml against examples/kandouci2024.toml."""
    si = rb.load_model(EXAMPLES / "kandouci2024.toml")
    units = rb.load_model(EXAMPLES / "kandouci2024_units.toml")
    # Exact where the numbers are exact: mm, GPa, MN/m, N s/mm, deg.
    assert units.segments == si.segments and units.bearings == si.bearings
    assert [d.x for d in units.disks] == [d.x for d in si.disks]
    assert [d.phase for d in units.disks] == [d.phase for d in si.disks]
    # The unbalance m e is the paper's, g mm: U / m * m, two roundings.
    np.testing.assert_allclose(
        [d.unbalance for d in units.disks], [d.unbalance for d in si.disks], rtol=1e-15
    )
    # The disks from geometry: the paper prints 3 digits of m and Jp, so they agree to
    # half a unit of the last digit (4.765 kg is printed 4.77); Jd is the thick disk's,
    # Jp / 2 + m w^2 / 12, 1.2-1.4 % above the paper's thin-disk Jp / 2.
    masses = [d.mass for d in units.disks]
    np.testing.assert_allclose(masses, [d.mass for d in si.disks], rtol=0, atol=0.005)
    np.testing.assert_allclose([d.Jp for d in units.disks], [0.0248] * 3, rtol=0, atol=5e-5)
    np.testing.assert_allclose([d.Jd for d in units.disks], [d.Jd for d in si.disks], rtol=1.5e-2)
    # Critical speeds: disk inertias at most 1.5 % apart move a frequency by at most
    # about half that (omega^2 ~ stiffness / inertia): 0.75 % (measured: 0.19 % at most).
    a = rb.critical_speeds(si, count=4)
    b = rb.critical_speeds(units, count=4)
    np.testing.assert_allclose(b.forward, a.forward, rtol=7.5e-3)
    np.testing.assert_allclose(b.backward, a.backward, rtol=7.5e-3)
