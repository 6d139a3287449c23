"""The static line on flexible supports (rotorbeam.analysis.static_line) against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.static import journal_loads
from rotorbeam.analysis.static_line import static_line

E, RHO, D = 2.1e11, 7800.0, 0.05
AREA, INERTIA = math.pi * D**2 / 4, math.pi * D**4 / 64
EI = E * INERTIA
STEEL = rb.Material(E=E, G=E / 2.6, rho=RHO)
G = 9.81


def beam(
    length: float, bearings, *, pieces: int = 3, beam: str = "euler-bernoulli", disks=()
) -> rb.Rotor:
    segment = rb.Segment(length / pieces, D, STEEL)
    return rb.Rotor(segments=(segment,) * pieces, bearings=bearings, disks=disks, beam=beam)


def test_self_weight_on_two_rigid_supports_is_5wL4_over_384EI():
    L = 1.5
    rotor = beam(L, [rb.Bearing(0.0, k=math.inf), rb.Bearing(L, k=math.inf)])
    line = static_line(rotor, gravity=G)
    w = RHO * AREA * G
    # Exact polynomials on both sides: round-off (1e-12).
    middle = static_line(rotor, gravity=G, at=[L / 2]).deflection[0]
    assert middle[1] == pytest.approx(-5 * w * L**4 / (384 * EI), rel=1e-12)
    assert middle[0] == 0.0
    np.testing.assert_allclose(line.reaction[:, 1], [w * L / 2] * 2, rtol=1e-12)
    assert line.reaction[:, 1].sum() == pytest.approx(-line.load[1], rel=1e-12)
    # Mid-span moment w L^2 / 8 and the stress it gives, M / (pi d^3 / 32).
    middle = int(np.argmin(np.abs(line.x - L / 2)))
    assert abs(line.moment[middle, 1]) == pytest.approx(w * L**2 / 8, rel=1e-12)
    assert line.stress[middle] == pytest.approx(w * L**2 / 8 / (math.pi * D**3 / 32), rel=1e-12)
    # Slopes at the ends: w L^3 / (24 E I).
    assert abs(line.slope[0, 1]) == pytest.approx(w * L**3 / (24 * EI), rel=1e-12)


def test_timoshenko_shear_adds_its_deflection():
    # A simply supported Timoshenko beam under a uniform load: the bending deflection
    # plus the shear one, 5 w L^4 / (384 E I) + w L^2 / (8 kappa G S), at mid-span.
    L, kappa = 0.8, 0.75
    segment = rb.Segment(L / 2, D, STEEL, shear_coefficient=kappa)
    rotor = rb.Rotor(
        segments=(segment, segment),
        bearings=[rb.Bearing(0.0, k=math.inf), rb.Bearing(L, k=math.inf)],
        beam="timoshenko",
    )
    w = RHO * AREA * G
    middle = static_line(rotor, gravity=G, at=[L / 2]).deflection[0, 1]
    expected = 5 * w * L**4 / (384 * EI) + w * L**2 / (8 * kappa * STEEL.G * AREA)
    assert middle == pytest.approx(-expected, rel=1e-12)


def test_flexible_supports_add_their_compression():
    L, k = 1.2, 3e6
    disk = rb.Disk(0.4, 12.0)
    bearings = [rb.Bearing(0.0, kyy=k, kzz=2 * k, kyz=0.5 * k, kzy=0.5 * k), rb.Bearing(L, k=k)]
    rotor = beam(L, bearings, disks=[disk])
    line = static_line(rotor, gravity=G)
    rigid = static_line(
        beam(L, [rb.Bearing(0.0, k=math.inf), rb.Bearing(L, k=math.inf)], disks=[disk]), gravity=G
    )
    # Two supports: the reactions are statics alone.
    np.testing.assert_allclose(line.reaction, rigid.reaction, rtol=1e-12, atol=1e-9)
    # Each journal sits at K^-1 R (R the reaction, y and z coupled by kyz = kzy).
    K1 = np.array([[k, 0.5 * k], [0.5 * k, 2 * k]])
    w1 = -np.linalg.solve(K1, line.reaction[0])
    w2 = -line.reaction[1] / k
    np.testing.assert_allclose(line.bearing_deflection[0], w1, rtol=1e-10)
    np.testing.assert_allclose(line.bearing_deflection[1], w2, rtol=1e-10)
    # The line is the rigid one plus the chord between the journals (a rigid-body motion).
    chord = w1[None, :] + (w2 - w1)[None, :] * (line.x / L)[:, None]
    np.testing.assert_allclose(
        line.deflection, rigid.deflection + chord, rtol=0, atol=1e-12 * abs(line.deflection).max()
    )


def test_raised_middle_bearing_of_three():
    # Two equal spans l on rigid supports at 0, l, 2 l; the middle one raised by delta.
    # Without gravity: a simply supported beam of span 2 l with a central force
    # R = 48 E I delta / (2 l)^3 = 6 E I delta / l^3, deflection P x (3 L^2 - 4 x^2) / (48 E I).
    span, delta = 0.6, 1e-4
    bearings = [
        rb.Bearing(0.0, k=math.inf),
        rb.Bearing(span, k=math.inf, offset=delta),
        rb.Bearing(2 * span, k=math.inf),
    ]
    rotor = beam(2 * span, bearings, pieces=2)
    line = static_line(rotor, gravity=0.0)
    R = 6 * EI * delta / span**3
    np.testing.assert_allclose(line.reaction[:, 1], [-R / 2, R, -R / 2], rtol=1e-10)
    x = span / 2
    assert static_line(rotor, gravity=0.0, at=x).deflection[0, 1] == pytest.approx(
        R * x * (3 * (2 * span) ** 2 - 4 * x**2) / (48 * EI), rel=1e-10
    )
    # With gravity the two add (linear statics): the continuous beam's 3 w l / 8, 5 w l / 4.
    weighted = static_line(rotor, gravity=G)
    w = RHO * AREA * G
    np.testing.assert_allclose(
        weighted.reaction[:, 1],
        [3 * w * span / 8 - R / 2, 5 * w * span / 4 + R, 3 * w * span / 8 - R / 2],
        rtol=1e-10,
    )


@pytest.mark.parametrize(
    "offsets", [((0.0, 0.0), (0.0, 0.0), (0.0, 0.0)), ((2e-5, 1e-4), (-3e-5, -5e-5), (1e-5, 2e-5))]
)
def test_indeterminate_reactions_follow_the_offsets(offsets):
    # Three supports at 0, a, L (unequal spans): only the middle offset relative to the
    # chord of the outer two matters, delta = e_2 - (e_1 (L - a) + e_3 a) / L, and it adds
    # R_2 = 3 E I L delta / (a^2 (L - a)^2) (a simply supported beam's stiffness at a),
    # balanced by the outer ones in proportion (statics). Both planes.
    L, a = 1.5, 0.55
    bearings = [
        rb.Bearing(x, k=math.inf, offset=list(e)) for x, e in zip((0.0, a, L), offsets, strict=True)
    ]
    rotor = beam(L, bearings, pieces=3)
    line = static_line(rotor, gravity=G)
    plain = static_line(
        beam(L, [rb.Bearing(x, k=math.inf) for x in (0.0, a, L)], pieces=3), gravity=G
    )
    e = np.array(offsets)
    delta = e[1] - (e[0] * (L - a) + e[2] * a) / L
    R2 = 3 * EI * L * delta / (a**2 * (L - a) ** 2)
    expected = plain.reaction + np.array([-R2 * (L - a) / L, R2, -R2 * a / L])
    np.testing.assert_allclose(
        line.reaction, expected, rtol=1e-9, atol=1e-9 * abs(plain.reaction).max()
    )


def test_agrees_with_journal_loads_on_rigid_supports(paper_rotor):
    rigid = rb.Rotor(
        segments=paper_rotor.segments,
        disks=paper_rotor.disks,
        bearings=[rb.Bearing(b.x, k=math.inf) for b in paper_rotor.bearings],
        beam=paper_rotor.beam,
    )
    line = static_line(rigid)
    loads = journal_loads(rigid)
    # Two implementations of the same continuous-beam statics: round-off.
    np.testing.assert_allclose(line.reaction[:, 1], loads.load, rtol=1e-9)
    assert -line.load[1] == pytest.approx(loads.weight, rel=1e-12)


def test_gravity_direction_and_forces():
    L = 1.0
    rotor = beam(L, [rb.Bearing(0.0, k=math.inf), rb.Bearing(L, k=math.inf)])
    down = static_line(rotor, gravity=G)
    side = static_line(rotor, gravity=G, gravity_direction="+y")
    np.testing.assert_allclose(side.deflection[:, 0], -down.deflection[:, 1], rtol=1e-14, atol=0)
    # A point force F at a: deflection at x <= a is F b x (L^2 - b^2 - x^2) / (6 E I L).
    F, a = 100.0, 0.7
    x, b = 0.3, L - a
    pushed = static_line(rotor, gravity=0.0, forces=[(a, F, 0.0)], at=[x])
    assert pushed.deflection[0, 0] == pytest.approx(
        F * b * x * (L**2 - b**2 - x**2) / (6 * EI * L), rel=1e-10
    )


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (dict(gravity_direction="down"), "gravity_direction = 'down'"),
        (dict(gravity=-1.0), "gravity = -1.0"),
        (dict(forces=[(2.0, 1.0, 0.0)]), "forces[1].x = 2.0: is off the shaft"),
        (dict(forces=[(0.5, 1.0)]), "forces[1] = (0.5, 1.0)"),
        (dict(speed="fast"), "speed = 'fast'"),
        (dict(at=[0.5, -1.0]), "at[2] = -1.0: is off the shaft"),
    ],
)
def test_bad_input(options, message):
    rotor = beam(1.0, [rb.Bearing(0.0, k=math.inf), rb.Bearing(1.0, k=math.inf)])
    with pytest.raises(rb.RotorbeamError) as error:
        static_line(rotor, **options)
    assert message in str(error.value)


def test_a_support_without_stiffness_in_one_direction_is_refused():
    rotor = beam(1.0, [rb.Bearing(0.0, kzz=1e6), rb.Bearing(1.0, kzz=1e6)])
    with pytest.raises(rb.RotorbeamError, match="cannot hold the rotor"):
        static_line(rotor)


def test_offset_is_read_from_a_model_file(tmp_path):
    text = (
        "[materials.steel]\nE = 210e9\nnu = 0.3\nrho = 7800\n"
        '[[segments]]\nlength = 1.0\ndiameter = 0.05\nmaterial = "steel"\n'
        '[[bearings]]\nx = 0.0\nk = inf\n[[bearings]]\nx = 0.5\nk = inf\noffset = "0.1 mm"\n'
        '[[bearings]]\nx = 1.0\nk = inf\noffset = ["0.02 mm", "-0.03 mm"]\n'
    )
    path = tmp_path / "aligned.toml"
    path.write_text(text)
    rotor = rb.load_model(path)
    assert rotor.bearings[1].offset == pytest.approx((0.0, 1e-4))
    assert rotor.bearings[2].offset == pytest.approx((2e-5, -3e-5))
    path.write_text(rb.dump_model(rotor))
    assert rb.load_model(path).bearings[2].offset == rotor.bearings[2].offset
    path.write_text(text.replace('"0.1 mm"', "[1, 2, 3]"))
    with pytest.raises(rb.RotorbeamError, match=r"bearings\[2\]\.offset"):
        rb.load_model(path)
