"""Forced torsional response and the interference diagram against closed forms and
equivalences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.errors import RotorbeamError
from rotorbeam.model import Bearing, Disk, Material, Segment
from rotorbeam.torsion import (
    Coupling,
    Excitation,
    Gear,
    Shaft,
    Train,
    forced_response,
    interference_diagram,
    torsional,
)
from rotorbeam.torsion.interference import margins

STEEL = Material(E=211e9, G=81.2e9, rho=7810.0)
SEGMENT = Segment(1.5, 0.05, STEEL)


@pytest.mark.parametrize("eta", [0.0, 0.04])
def test_clamped_shaft_driven_at_its_free_end(eta):
    # u = T0 sin kx / (G J k cos kL), T = T0 cos kx / cos kL, with G (1 + j eta) and the
    # complex k: the closed form, to round-off (1e-12).
    shaft = Shaft(segments=[SEGMENT], bearings=[Bearing(0.0, kt=math.inf)])
    omega = np.array([50.0, 2500.0, 9000.0, 30000.0])
    result = forced_response(shaft, omega, [Excitation(1.5, 10.0)], damping_ratio=eta / 2)
    g = STEEL.G * (1 + 1j * eta)
    k = omega[:, None] * np.sqrt(STEEL.rho / g)
    angle = 10.0 * np.sin(k * result.x) / (g * SEGMENT.polar_inertia * k * np.cos(k * 1.5))
    torque = 10.0 * np.cos(k * result.x) / np.cos(k * 1.5)
    np.testing.assert_allclose(result.angle, angle, rtol=0, atol=1e-12 * np.abs(angle).max())
    np.testing.assert_allclose(result.torque, torque, rtol=0, atol=1e-12 * np.abs(torque).max())
    radius = SEGMENT.diameter / 2
    stress = torque * radius / SEGMENT.polar_inertia
    np.testing.assert_allclose(result.stress, stress, rtol=0, atol=1e-13 * np.abs(stress).max())


def _motor():
    return Shaft(
        segments=[Segment(1.0, 0.08, STEEL)],
        disks=[Disk(0.0, 200.0, 0.0, 2.0), Disk(1.0, 40.0, 0.0, 0.5)],
        name="motor",
    )


def _pinion(scale=1.0, inertia=1.0):
    return Shaft(
        segments=[Segment(0.6, 0.05 * scale, STEEL)],
        disks=[Disk(0.0, 3.0, 0.0, 0.02 * inertia), Disk(0.6, 20.0, 0.0, 0.3 * inertia)],
        name="pinion",
    )


def test_coupling_torque_is_the_shaft_torque_beside_it():
    # The coupling's stations carry no inertia here (the motor's end disk is moved), so
    # its torque equals the shafts' internal torques on both sides (equilibrium).
    motor = Shaft(segments=[Segment(1.0, 0.08, STEEL)], disks=[Disk(0.0, 200.0, 0.0, 2.0)])
    pinion = Shaft(segments=[Segment(0.6, 0.05, STEEL)], disks=[Disk(0.6, 20.0, 0.0, 0.3)])
    train = Train(shafts=(motor, pinion), couplings=(Coupling((1, 2), 4e5, damping=30.0),))
    omega = np.array([80.0, 400.0, 1500.0])
    result = forced_response(train, omega, [Excitation(0.0, 100.0)], damping_ratio=0.02)
    end = np.flatnonzero(result.shaft == 1)[-1]
    start = np.flatnonzero(result.shaft == 2)[0]
    coupling = result.link_torque[:, 0]
    np.testing.assert_allclose(coupling, result.torque[:, end], rtol=1e-10)
    np.testing.assert_allclose(coupling, result.torque[:, start], rtol=1e-10)
    k = 4e5 * (1 + 0.04j) + 1j * omega * 30.0
    twist = result.angle[:, start] - result.angle[:, end]
    np.testing.assert_allclose(coupling, k * twist, rtol=1e-10)


def test_geared_response_equals_its_single_speed_equivalent():
    # Referred to the motor: pinion angle = -(1/n) referred angle... i.e. u_p = -n u',
    # torque T_p = -T' / n (the power T u is the same); the mesh torque on the motor's
    # wheel is the equivalent's torque across the joint.
    n = 3.0
    train = Train(shafts=(_motor(), _pinion()), gears=(Gear((1, 2), (1.0, 0.0), n),))
    pinion = _pinion(math.sqrt(n), n**2)
    equivalent = Shaft(
        segments=_motor().segments + pinion.segments,
        disks=_motor().disks + tuple(Disk(d.x + 1.0, d.mass, 0.0, d.Jp) for d in pinion.disks),
    )
    omega = np.array([300.0, 2000.0])
    drive = [Excitation(0.0, 50.0)]
    geared = forced_response(train, omega, drive, damping_ratio=0.01)
    single = forced_response(equivalent, omega, drive, damping_ratio=0.01)
    far = np.flatnonzero(geared.shaft == 2)[-1]
    np.testing.assert_allclose(geared.angle[:, far], -n * single.angle[:, -1], rtol=1e-10)
    mid = np.flatnonzero(geared.shaft == 2)
    pick = mid[np.argmin(np.abs(geared.x[mid] - 0.3))]
    where = np.argmin(np.abs(single.x - 1.3))
    assert abs(geared.x[pick] - (single.x[where] - 1.0)) < 1e-12
    np.testing.assert_allclose(geared.torque[:, pick], -single.torque[:, where] / n, rtol=1e-10)


def test_bad_excitations_are_refused():
    shaft = Shaft(segments=[SEGMENT], disks=[Disk(0.5, 1.0, 0.0, 0.2)])
    with pytest.raises(RotorbeamError, match=r"torques\[1\].x = 0.7: is not a station"):
        forced_response(shaft, [100.0], [Excitation(0.7, 1.0)], damping_ratio=0.01)
    with pytest.raises(RotorbeamError, match=r"torques\[1\].shaft = 2"):
        forced_response(shaft, [100.0], [Excitation(0.5, 1.0, shaft=2)], damping_ratio=0.01)
    natural = torsional(shaft, 1).frequency[0]
    with pytest.raises(RotorbeamError, match="singular"):
        forced_response(shaft, [natural], [Excitation(0.5, 1.0)])
    with pytest.raises(RotorbeamError, match="damping_ratio"):
        forced_response(shaft, [100.0], [Excitation(0.5, 1.0)], damping_ratio=-0.1)


def test_interference_intersections_and_margins():
    n = 3.0
    train = Train(
        shafts=(_motor(), _pinion()),
        gears=(Gear((1, 2), (1.0, 0.0), n, teeth=(87, 29)),),
        operating_range=(150.0, 160.0),
    )
    diagram = interference_diagram(train, count=3, orders=[(2, 4.0)], speeds=(0.0, 2000.0))
    assert diagram.labels == (
        "1x motor",
        "2x motor",
        "1x pinion",
        "2x pinion",
        "mesh gears[1] (87x motor)",
        "4x pinion",
    )
    np.testing.assert_allclose(diagram.factor, [1, 2, n, 2 * n, 87, 4 * n])
    frequency = torsional(train, 3).frequency
    np.testing.assert_array_equal(diagram.frequency, frequency)
    # Every intersection is omega_n / factor, within the span.
    expected = sorted(
        (w / f, i + 1, e + 1)
        for e, f in enumerate(diagram.factor)
        for i, w in enumerate(frequency)
        if w / f <= 2000.0
    )
    got = sorted(
        zip(
            diagram.intersection_speed,
            diagram.intersection_mode,
            diagram.intersection_excitation,
            strict=True,
        )
    )
    assert [(m, e) for _, m, e in got] == [(m, e) for _, m, e in expected]
    np.testing.assert_allclose([s for s, *_ in got], [s for s, *_ in expected], rtol=1e-15)
    # Margins by hand: above the band, below it, inside it.
    values = margins(np.array([200.0, 100.0, 155.0]), np.array([1.0]), (150.0, 160.0))
    np.testing.assert_allclose(values[0], [200 / 160 - 1, 1 - 100 / 150, -5 / 155])
    assert diagram.margin.shape == (6, 3)
    assert diagram.passes is not None
