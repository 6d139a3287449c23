"""The API 617 standard unbalance response: placement and amounts worked by hand, the
response against the finite-element model, its maxima against a dense sweep, linearity."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.api684.criteria import RPM
from rotorbeam.api684.standard_unbalance import (
    largest_amplitudes,
    standard_unbalance_response,
    with_placement,
)
from rotorbeam.fem import fe_model, unbalance_response
from rotorbeam.machine import Clearance, Machine

from conftest import uniform_shaft

G = 9.80665


def three_disk_rotor() -> rb.Rotor:
    """A 1.2 m, 50 mm shaft (rho = 7810 kg/m^3: 18.402 kg) with three 10 kg disks at 0.2,
    0.6 and 1.0 m, on bearings k = 2e7 N/m, c = 3000 N s/m at 0.1 and 1.1 m: symmetric,
    first mode translatory (bending) with its antinode at the middle disk, second conical."""
    disks = tuple(
        rb.Disk(x, mass=10.0, Jd=0.02, Jp=0.04, eccentricity=1e-4) for x in (0.2, 0.6, 1.0)
    )
    bearings = (rb.Bearing(0.1, k=2e7, c=3000.0), rb.Bearing(1.1, k=2e7, c=3000.0))
    return uniform_shaft(length=1.2, disks=disks, bearings=bearings)


@pytest.fixture(scope="module")
def case():
    rotor = three_disk_rotor()
    critical = critical_speeds(rotor, count=2, method="damped")
    # MCS = 9000 rpm = 942.478 rad/s, between the modes (376.5 and 1154.8 rad/s).
    machine = Machine(
        min_speed=7000 * RPM,
        mcs=9000 * RPM,
        trip=9450 * RPM,
        probes=(0.1, 1.1),
        clearances=(Clearance(0.6, 3e-4, "middle seal"), Clearance(0.2, 3e-4, "seal 1")),
    )
    return rotor, critical, machine


def test_placement_and_amounts_hand_worked(case):
    rotor, critical, machine = case
    # Mass: shaft 7810 * pi/4 * 0.05^2 * 1.2 = 18.4019 kg, disks 30 kg: 48.4019 kg; on two
    # symmetric bearings each journal carries half: 24.2009 kg (237.33 N).
    assert rotor.mass == pytest.approx(7810 * math.pi / 4 * 0.05**2 * 1.2 + 30, rel=1e-12)
    first = standard_unbalance_response(
        rotor, critical.forward[0], log_dec=critical.log_dec("forward")[0], machine=machine
    )
    p = first.placement
    # Mode 1, one antinode (at midspan, 0.6 m, on disk 2): W = sum of the journal loads =
    # 48.4019 kg, U = 6350 * 48.4019 / 9000 = 34.1503 g mm, applied as 2 U = 68.3007 g mm
    # = 6.83007e-5 kg m. Exact arithmetic: 1e-12.
    assert p.kind == "one antinode" and p.disks == (2,) and p.x == (0.6,)
    assert p.antinodes[0] == pytest.approx(0.6, abs=1e-2)  # the shape's grid, 400 points
    assert p.weight[0] == pytest.approx(rotor.mass, rel=1e-12)
    assert p.amount[0] == pytest.approx(2 * 6350 * rotor.mass / 9000 * 1e-6, rel=1e-12)
    assert p.amount[0] == pytest.approx(6.83007e-5, rel=1e-5)
    assert first.unbalance == pytest.approx(p.amount[0] / 2)
    np.testing.assert_allclose(first.loads.load, [rotor.mass * G / 2] * 2, rtol=1e-12)
    # Mode 2, conical: two antinodes of opposite sign near the outer disks: U at each,
    # W = the nearest journal load = 24.2009 kg, U = 6350 * 24.2009 / 9000 = 17.0752 g mm,
    # 180 degrees apart.
    second = standard_unbalance_response(
        rotor, critical.forward[1], log_dec=critical.log_dec("forward")[1], machine=machine
    )
    q = second.placement
    assert q.kind == "two antinodes" and set(q.disks) == {1, 3}
    assert q.phase == (0.0, math.pi)
    np.testing.assert_allclose(q.amount, 6350 * rotor.mass / 2 / 9000 * 1e-6, rtol=1e-12)
    # The vibration limit at 9000 rpm: 25.4 sqrt(12000/9000) = 29.3 um > 25.4: 25.4 um.
    assert first.a_vl == pytest.approx(25.4e-6, rel=1e-12)


def test_checks_arithmetic(case):
    rotor, critical, machine = case
    result = standard_unbalance_response(
        rotor, critical.forward[0], log_dec=critical.log_dec("forward")[0], machine=machine
    )
    # A_max: the larger probe amplitude; S_cc = A_vl / A_max limited to [0.5, 6]; the
    # clearance check S_cc A < 0.75 * 0.3 mm = 0.225 mm (exact arithmetic, 1e-12).
    assert result.a_max == pytest.approx(result.probe_amplitude.max(), rel=1e-15)
    expected = min(6.0, max(0.5, result.a_vl / result.a_max))
    assert result.scale_factor == pytest.approx(expected, rel=1e-12)
    assert result.vibration_status == ("pass" if result.a_max <= result.a_vl else "fail")
    np.testing.assert_allclose(result.clearance_limit, [0.225e-3, 0.225e-3], rtol=1e-12)
    np.testing.assert_allclose(
        result.scaled_amplitude, result.scale_factor * result.clearance_amplitude, rtol=1e-12
    )
    for s, lim, status in zip(
        result.scaled_amplitude, result.clearance_limit, result.clearance_status, strict=True
    ):
        assert status == ("pass" if s < lim else "fail")
    # The clearance range runs through the first critical speed (0 to trip): the largest
    # amplitude at midspan is at the resonance peak, within its half-power band
    # (log dec 0.023: zeta = 3.6e-3, band +-0.4 %).
    assert result.clearance_speed[0] == pytest.approx(critical.forward[0], rel=4e-3)
    assert result.top == machine.trip


def test_response_against_finite_element_model(case):
    # The unbalanced rotor's amplitudes at the probes (bearing nodes) at the speeds of
    # A_max against the FE model's forced response with the same unbalance, 5, 10 and
    # 20 Timoshenko elements per field: the FE difference falls at h^2 (measured 1.4e-5,
    # 3.0e-6, 7.3e-7: observed order 2.2, 2.05), so the exact response is its limit.
    # Tolerances: order in [1.8, 2.5]; 2e-6 with 20 elements.
    rotor, critical, machine = case
    result = standard_unbalance_response(
        rotor, critical.forward[0], log_dec=critical.log_dec("forward")[0], machine=machine
    )
    unbalanced = with_placement(rotor, result.placement)
    for x, amplitude, speed in zip(
        result.probes, result.probe_amplitude, result.probe_speed, strict=True
    ):
        errors = []
        for n in (5, 10, 20):
            model = fe_model(unbalanced, elements_per_field=n)
            nodal = unbalance_response(model, unbalanced, [speed])
            node = int(np.argmin(np.abs(model.x - x)))
            errors.append(abs(2 * nodal.orbit[0][0, node] / amplitude - 1))
        order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
        assert np.all((order > 1.8) & (order < 2.5)), order
        assert errors[-1] < 2e-6


def test_largest_amplitude_against_dense_sweep_and_linearity(case):
    rotor, critical, _ = case
    # Over [300, 450] rad/s (through the first resonance) at x = 0.6 m: a dense sweep of
    # 20001 speeds never exceeds the refined maximum (1e-12: the exact value, to
    # round-off), and comes within its own spacing's error of it: the peak is quadratic,
    # A ~ A_max (1 - (dOmega/band)^2), spacing 7.5e-3 rad/s against a band of 2.7 rad/s
    # (measured 8e-7): 1e-5.
    x = np.array([0.6])
    amplitude, speed = largest_amplitudes(rotor, x, 300.0, 450.0)
    dense = np.linspace(300.0, 450.0, 20001)
    sampled = 2 * rb.unbalance_response(rotor, dense, at=x).amplitude[:, 0]
    assert sampled.max() <= amplitude[0] * (1 + 1e-12)
    assert sampled.max() == pytest.approx(amplitude[0], rel=1e-5)
    assert abs(dense[sampled.argmax()] - speed[0]) <= 2 * (dense[1] - dense[0])
    # Linearity: ten times the unbalance, ten times the amplitude, at the same speed.
    heavier = rb.Rotor(
        segments=rotor.segments,
        disks=tuple(
            rb.Disk(d.x, d.mass, d.Jd, d.Jp, eccentricity=10 * d.eccentricity) for d in rotor.disks
        ),
        bearings=rotor.bearings,
    )
    amplitude10, speed10 = largest_amplitudes(heavier, x, 300.0, 450.0)
    assert amplitude10[0] == pytest.approx(10 * amplitude[0], rel=1e-9)
    assert speed10[0] == pytest.approx(speed[0], rel=1e-9)


def test_without_probes_and_trip_things_are_listed_not_checked(case):
    rotor, critical, _ = case
    machine = Machine(min_speed=700.0, mcs=900.0, clearances=(Clearance(0.6, 3e-4),))
    result = standard_unbalance_response(
        rotor, critical.forward[0], log_dec=critical.log_dec("forward")[0], machine=machine
    )
    assert result.a_max is None and result.scale_factor is None
    assert result.vibration_status == "not checked"
    assert result.clearance_status == ("not checked",)
    assert result.top == 900.0
    assert any("machine.trip" in w for w in result.warnings)
    assert any("machine.probes" in w for w in result.warnings)
    with pytest.raises(rb.RotorbeamError, match="critical_speed"):
        standard_unbalance_response(rotor, -1.0, machine=machine)


def test_api684_checks_run_each_mode_and_list_what_is_missing(case):
    from rotorbeam.api684 import api684_checks

    rotor, critical, machine = case
    # No stages: Level I is listed as not checked, never guessed.
    assessment = api684_checks(rotor, machine, count=2, map_stiffness=[1e6, 1e8])
    # Both modes (376.5, 1154.8 rad/s) lie below 1.25 trip = 1.25 * 9450 rpm = 1237.0 rad/s.
    assert [m.mode for m in assessment.modes] == [1, 2]
    assert assessment.modes[1].unbalance.placement.kind == "two antinodes"
    first = assessment.modes[0]
    run = first.unbalance
    assert run is not None and run.placement.kind == "one antinode"
    # The mode's peak, read on its own run, lies within its half-power band of the damped
    # critical speed (zeta = log dec / 2 pi = 3.6e-3).
    zeta = critical.log_dec("forward")[0] / (2 * np.pi)
    assert first.speed == pytest.approx(critical.forward[0], rel=2 * zeta)
    names = {c.name: c for c in first.checks}
    assert names["A_max at the probes"].value == run.a_max
    seal = names["clearance: middle seal (x = 0.6 m)"]
    assert seal.limit == pytest.approx(0.225e-3)
    # 0.225 mm is 75 % of the 0.3 mm diametral clearance, said in um as the row's values.
    assert seal.note.endswith("< 75 % of 300 µm diametral")
    assert names["Level I stability"].status == "not checked"
    assert any("Level I stability" in n and "not checked" in n for n in assessment.notes)
    assert any("no intersections" in n for n in assessment.notes)  # constant bearings
    # The map's rigid row gives N_c1 and the critical speed ratio MCS / N_c1.
    ratio = names["critical speed ratio MCS / N_c1 (rigid supports)"]
    assert ratio.value == pytest.approx(machine.mcs / assessment.rigid_first_critical)


def test_api684_checks_take_the_callers_critical_speeds(case, monkeypatch):
    # Given the damped critical speeds the checks would compute, the assessment is the
    # same (the same numbers: nothing else differs), and none are computed again.
    import rotorbeam.analysis.critical as critical_module
    from rotorbeam.api684 import api684_checks

    rotor, critical, machine = case
    own = api684_checks(rotor, machine, count=2, map_stiffness=[1e6, 1e8])
    given = critical_speeds(rotor, count=2, method="damped")
    calls = []
    real = critical_module.critical_speeds

    def counted(*args, **kwargs):
        calls.append(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(critical_module, "critical_speeds", counted)
    passed = api684_checks(rotor, machine, count=2, map_stiffness=[1e6, 1e8], critical=given)
    assert all(kwargs.get("method") != "damped" for kwargs in calls)

    def summary(assessment):
        return [(m.mode, m.speed, m.checks) for m in assessment.modes], assessment.notes

    assert passed.modes and summary(passed) == summary(own)
    with pytest.raises(rb.RotorbeamError, match="damped critical speeds"):
        api684_checks(
            rotor, machine, count=2, critical=critical_speeds(rotor, count=2, method="undamped")
        )
