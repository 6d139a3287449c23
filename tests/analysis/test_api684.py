"""API 684 / 617 checks: hand-worked margins, unbalance and q_A; the critical speed map's
limits against closed forms; Q_0 of the Level I stability against a finite-element model."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

import rotorbeam as rb
from rotorbeam.analysis.stability import level1_stability, with_cross_coupling
from rotorbeam.analysis.ucs import critical_speed_map
from rotorbeam.api684 import api684_checks
from rotorbeam.api684.criteria import (
    RPM,
    required_separation_margin,
    separation_margins,
    unbalance_amount,
    unbalance_scale_factor,
    vibration_limit,
)
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.machine import Stage, anticipated_cross_coupling, machine_from_table

from conftest import EXAMPLES, uniform_shaft

# --- separation margins, unbalance, q_A: hand-worked cases ----------------------------


def test_separation_margin_hand_worked():
    # Peak 1: N_c = 3000 rpm, AF = 5, below N_min = 3500 rpm:
    #   required = min(16, 17 (1 - 1/(5 - 1.5))) = 17 * 2.5/3.5 = 12.142857 %,
    #   actual = 100 (3500 - 3000)/3000 = 16.6667 %  -> pass.
    # Peak 2: N_c = 11000 rpm, AF = 10, above MCS = 10000 rpm:
    #   required = min(26, 10 + 17 (1 - 1/8.5)) = 10 + 17 * 7.5/8.5 = 25.0 %,
    #   actual = 100 (11000 - 10000)/10000 = 10 %  -> fail.
    # Peak 3: N_c = 2000 rpm, AF = 20, below: 17 (1 - 1/18.5) = 16.08 -> capped at 16 %;
    #   actual = 100 * 1500/2000 = 75 % -> pass.
    # Peak 4: N_c = 5000 rpm inside [3500, 10000] rpm, AF = 8 -> fail; actual =
    #   max(100 (3500 - 5000)/5000, 100 (5000 - 10000)/10000) = max(-30, -50) = -30 %;
    #   the nearer side (below) gives the unmet requirement 17 (1 - 1/6.5) = 14.3846 %.
    # Peak 5: N_c = 6000 rpm inside, AF = 2 < 2.5: critically damped, no margin -> pass;
    #   actual = max(100 (3500 - 6000)/6000, 100 (6000 - 10000)/10000) = max(-41.7, -40) = -40 %.
    # Peak 6: no AF (a half-power speed missing) -> not checked.
    speed = np.array([3000.0, 11000.0, 2000.0, 5000.0, 6000.0, 4000.0]) * RPM
    af = np.array([5.0, 10.0, 20.0, 8.0, 2.0, np.nan])
    m = separation_margins(speed, af, min_speed=3500 * RPM, mcs=10000 * RPM)
    # 1e-12: the arithmetic above, exact to round-off.
    np.testing.assert_allclose(
        m.required[:4], [17 * 2.5 / 3.5, 25.0, 16.0, 17 * 5.5 / 6.5], rtol=1e-12
    )
    assert m.required[4] == 0.0 and np.isnan(m.required[5])
    np.testing.assert_allclose(m.actual[:5], [50 / 3, 10.0, 75.0, -30.0, -40.0], rtol=1e-12)
    assert m.location == ("below", "above", "below", "inside", "inside", "inside")
    assert m.status == ("pass", "fail", "pass", "fail", "pass", "not checked")
    # The limits are parameters: a looser cap passes peak 2 (10 + 17 * 7.5/8.5 = 25 > 9).
    loose = separation_margins(speed[1], 10.0, min_speed=3500 * RPM, mcs=10000 * RPM, above_cap=9.0)
    assert loose.required[0] == 9.0 and loose.status == ("pass",)
    # At AF = 2.5 exactly: 0 % below, 10 % above.
    np.testing.assert_allclose(
        required_separation_margin([2.5, 2.5], above=[False, True]), [0.0, 10.0]
    )


def test_unbalance_and_vibration_limit_hand_worked():
    # U = 6350 W / N g mm: W = 500 kg, N = 10000 rpm -> 317.5 g mm = 3.175e-4 kg m.
    assert unbalance_amount(500.0, 10000 * RPM) == pytest.approx(3.175e-4, rel=1e-12)
    # N above 25000 rpm is held there: W = 100 kg, 30000 rpm -> 6350 * 100/25000 = 25.4 g mm.
    assert unbalance_amount(100.0, 30000 * RPM) == pytest.approx(25.4e-6, rel=1e-12)
    # A_vl = min(25.4, 25.4 sqrt(12000/N)) um: N = 15000 -> 25.4 sqrt(0.8) = 22.7184 um;
    # N = 10000 -> 25.4 sqrt(1.2) = 27.8 um, capped at 25.4 um.
    assert vibration_limit(15000 * RPM) == pytest.approx(25.4e-6 * math.sqrt(0.8), rel=1e-12)
    assert vibration_limit(10000 * RPM) == pytest.approx(25.4e-6, rel=1e-12)
    # S_cc = A_vl / A_max in [0.5, 6]: 25.4/10 = 2.54; 25.4/2 = 12.7 -> 6; 25.4/100 -> 0.5.
    assert unbalance_scale_factor(25.4e-6, 10e-6) == pytest.approx(2.54)
    assert unbalance_scale_factor(25.4e-6, 2e-6) == 6.0
    assert unbalance_scale_factor(25.4e-6, 100e-6) == 0.5


def test_anticipated_cross_coupling_hand_worked():
    # One centrifugal stage: P = 1 MW, D_c = 0.3 m, H_c = 0.02 m, rho_d/rho_s = 1.5,
    # N = 10000 rpm, B_c = 3, C = 9.55 (SI form, N/m):
    #   q_A = 1e6 * 3 * 9.55 * 1.5 / (0.3 * 0.02 * 10000) = 42 975 000 / 60 = 716 250 N/m.
    # The US form on the same stage: P = 1341.02 hp, D_c = 11.811 in, H_c = 0.7874 in,
    #   q_A = 1341.02 * 3 * 63 * 1.5 / (11.811 * 0.7874 * 10000) = 4.0880 klbf/in
    #   = 4.0880 * 175 126.8 N/m = 715 920 N/m: the two agree to 0.05 % (the rounding of
    # C = 9.55 against 63, i.e. 60/(2 pi) = 9.5493 against 63.025/6.6).
    stage = Stage(x=0.5, power=1e6, diameter=0.3, height=0.02, density_ratio=1.5)
    q = anticipated_cross_coupling([stage], 10000 * RPM)
    assert q[0] == pytest.approx(716250.0, rel=1e-12)
    us = 1341.02 * 3 * 63 * 1.5 / (11.811 * 0.7874 * 10000) * 1e3 * 175.1268
    assert q[0] == pytest.approx(us, rel=1e-3)
    # A turbine stage drops the density ratio and has B_c = 1.5: half of 716250 / 1.5.
    turbine = Stage(x=0.5, power=1e6, diameter=0.3, height=0.02, density_ratio=1.5, kind="turbine")
    assert anticipated_cross_coupling([turbine], 10000 * RPM)[0] == pytest.approx(716250.0 / 3)


def test_machine_table_validation():
    machine = machine_from_table(
        {
            "min_speed": 900.0,
            "mcs": 1200.0,
            "trip": 1260.0,
            "kind": "centrifugal-compressor",
            "probes": [0.1, 1.1],
            "clearances": [{"x": 0.6, "diametral": 3e-4, "name": "eye seal"}],
            "stages": [{"x": 0.6, "power": 1e6, "diameter": 0.3, "height": 0.02}],
        }
    )
    assert machine.mcs == 1200.0 and machine.stages[0].density_ratio == 1.0
    assert machine.clearances[0].name == "eye seal"
    with pytest.raises(rb.RotorbeamError, match=r"machine\.mcs.*>= min_speed") as error:
        machine_from_table({"min_speed": 900.0, "mcs": 800.0})
    assert error.value.path == "machine.mcs"
    with pytest.raises(rb.RotorbeamError, match=r"machine\.stages\[1\]\.power"):
        machine_from_table(
            {
                "min_speed": 1.0,
                "mcs": 2.0,
                "stages": [{"x": 0, "power": -1, "diameter": 1, "height": 1}],
            }
        )
    with pytest.raises(rb.RotorbeamError, match=r"machine\.speed.*unknown key"):
        machine_from_table({"min_speed": 1.0, "mcs": 2.0, "speed": 3.0})
    with pytest.raises(rb.RotorbeamError, match=r"machine\.kind"):
        machine_from_table({"min_speed": 1.0, "mcs": 2.0, "kind": "fan"})
    with pytest.raises(rb.RotorbeamError, match=r"machine\.min_speed.*missing"):
        machine_from_table({"mcs": 2.0})


# --- undamped critical speed map: closed-form limits --------------------------------


def test_critical_speed_map_limits():
    # 1 m, 50 mm Euler-Bernoulli steel shaft without gyroscopic moment, supports at its
    # ends. Closed forms (closed_forms.md): free-free bending omega = (beta L)^2
    # sqrt(E I / (rho S)) / L^2 with beta L = 4.7300407; pinned-pinned beta L = n pi.
    rotor = uniform_shaft(
        beam="euler-bernoulli",
        shaft_gyroscopic=False,
        bearings=(rb.Bearing(0.0, k=1e7), rb.Bearing(1.0, k=1e7)),
    )
    s = rotor.segments[0]
    c = math.sqrt(s.material.E * s.inertia / (s.material.rho * s.area))
    free_free = 4.730040744862704**2 * c
    pinned = np.array([(n * np.pi) ** 2 * c for n in (1, 2, 3)])
    result = critical_speed_map(rotor, [1e3, 1e12, math.inf], count=4)
    # k = 1e3 N/m: two rigid-body modes (bounce sqrt(2k/m) = 11.4 rad/s), then the
    # free-free first bending mode, raised by the springs by about
    # sum(k phi_end^2)/(m_modal omega^2) = 2 * 4 * 1e3 / (15.3 kg * 1454^2 rad^2/s^2) / 2
    # = 1.2e-4 (measured 1.24e-4): tolerance 5e-4.
    assert result.forward[0, 0] == pytest.approx(math.sqrt(2e3 / rotor.mass), rel=1e-3)
    assert result.forward[0, 2] == pytest.approx(free_free, rel=5e-4)
    # k = 1e12 N/m: pinned-pinned, lowered by the support compliance by about
    # 2 (n pi)^2 E I / (k L^3) relative (1.3e-6, 5.1e-6, 1.15e-5 for n = 1, 2, 3, as
    # measured): tolerance twice that; k = inf: exact to the root refinement (1e-10).
    compliance = 2 * (np.arange(1, 4) * np.pi) ** 2 * s.material.E * s.inertia / 1e12
    assert np.all(np.abs(result.forward[1, :3] / pinned - 1) <= 2 * compliance)
    np.testing.assert_allclose(result.forward[2, :3], pinned, rtol=1e-10)


def test_critical_speed_map_intersections_with_tabulated_bearings():
    # Bearings whose stiffness rises with speed (1e6, 1e7, 1e8 N/m at 0, 1000, 3000 rad/s):
    # at each intersection the critical speed of the rotor on supports of that stiffness
    # is the speed at which the bearing has that stiffness (1e-8: Brent's method in
    # log k to 1e-10, through a critical-speed curve of slope below 1 in log-log).
    speeds = [0.0, 1000.0, 3000.0]
    table = dict(kyy=[1e6, 1e7, 1e8], kzz=[1e6, 1e7, 1e8], speeds=speeds)
    rotor = uniform_shaft(
        beam="euler-bernoulli",
        shaft_gyroscopic=False,
        bearings=(rb.Bearing(0.0, **table), rb.Bearing(1.0, **table)),
    )
    result = critical_speed_map(rotor, np.logspace(5, 10, 11), count=2)
    from rotorbeam.supports import bearing_matrices

    assert {(c.mode, c.bearing, c.axis) for c in result.intersections} == {
        (m, b, a) for m in (1, 2) for b in ("B1", "B2") for a in ("kyy", "kzz")
    }
    for crossing in result.intersections:
        k_bearing = bearing_matrices(rotor.bearings[0], np.array([crossing.speed]))[0, 0, 0, 0]
        assert crossing.stiffness == pytest.approx(k_bearing, rel=1e-8)
        on_k = critical_speed_map(rotor, [crossing.stiffness], count=2).forward[
            0, crossing.mode - 1
        ]
        assert crossing.speed == pytest.approx(on_k, rel=1e-10)
        assert not crossing.extrapolated


@pytest.mark.parametrize("model", ["shaft", "journal_bearing_compressor.toml"])
def test_intersections_on_the_exact_determinant_equal_those_on_the_map(model, monkeypatch):
    # The crossings are found on the exact synchronous Delta of the rotor on supports
    # k_b(N) (EXACT_CROSSINGS, one critical-speed search each to check the mode) and,
    # as before, by Brent's method in log k on the map's curve N_c(k), whole searches at
    # every step. The same crossings, to the latter's tolerance INTERSECTION_TOLERANCE
    # in stiffness (the former's is far smaller, 1e-13 in speed) and half of it in speed
    # (N_c(k) rises at most as sqrt(k)); measured at most 1.5e-11 on the steam turbine,
    # 1.3e-12 on the compressor, 1.1e-13 on the shaft.
    import rotorbeam.analysis.ucs as ucs

    if model == "shaft":  # Timoshenko, gyroscopic: 3 modes over the speed-rising tables
        table = dict(kyy=[1e6, 1e7, 1e8], kzz=[1e6, 3e7, 2e8], speeds=[0.0, 1000.0, 3000.0])
        rotor = uniform_shaft(bearings=(rb.Bearing(0.0, **table), rb.Bearing(1.0, **table)))
    else:
        rotor = rb.load_model(EXAMPLES / model)
    stiffness = np.append(np.logspace(5, 10, 11), np.inf)
    exact = critical_speed_map(rotor, stiffness, count=3)
    monkeypatch.setattr(ucs, "EXACT_CROSSINGS", False)
    on_map = critical_speed_map(rotor, stiffness, count=3)
    assert len(exact.intersections) == len(on_map.intersections) >= 8
    for ours, theirs in zip(exact.intersections, on_map.intersections, strict=True):
        assert (ours.mode, ours.bearing, ours.axis, ours.extrapolated) == (
            theirs.mode,
            theirs.bearing,
            theirs.axis,
            theirs.extrapolated,
        )
        tolerance = ucs.INTERSECTION_TOLERANCE
        assert ours.stiffness == pytest.approx(theirs.stiffness, rel=tolerance)
        assert ours.speed == pytest.approx(theirs.speed, rel=tolerance / 2)
    np.testing.assert_array_equal(exact.forward, on_map.forward)


# --- Level I stability: Q_0 against a finite-element model --------------------------


def _fe_log_dec(rotor: rb.Rotor, x: float, spin: float, q: float) -> float:
    """Log decrement of the lowest forward finite-element whirl root with the Level I
    cross-coupling ``k_yz = +q, k_zy = -q`` at ``x`` (the FE model takes the complex
    ``K_d = k - j q`` of such a support on its own, from the same Bearing)."""
    model = fe_model(with_cross_coupling(rotor, q, [x], [1.0]), elements_per_field=10)
    roots = whirl_eigenvalues(model, spin).omega
    forward = roots[(roots.real > 1.0) & (roots.imag < 0.99 * np.abs(roots))]
    root = forward[np.argmin(forward.real)]
    return 2 * np.pi * root.imag / abs(root.real)


def test_q0_matches_finite_element_model():
    # A 1 m, 50 mm shaft with a 20 kg disk (J_p = 0.1 kg m^2) at midspan on bearings
    # k = 2e7 N/m, c = 2000 N s/m, spinning at 800 rad/s; Q at the disk.
    # FE: 20 Hermite elements (error ~ h^4 on the first mode, ~1e-7), whose Q_0 is found
    # by Brent's method on its own log decrement. Tolerance 1e-4 relative: Q_0 is the
    # ratio of the modal damping to the cross-coupling's modal effect, both converged
    # far below that on this mesh; measured difference 1.3e-7 (Q_0 = 7731.81 N/m).
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-5)
    bearings = (rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    spin = 800.0
    result = level1_stability(rotor, speed=spin, at=0.5, q_max=2e6, points=11)
    assert result.log_dec[0] > 0 and np.all(np.diff(result.log_dec) < 0)
    assert 0 < result.q_0 < 2e6
    assert _fe_log_dec(rotor, 0.5, spin, 0.0) == pytest.approx(result.log_dec[0], rel=1e-4)
    k = int(np.flatnonzero(result.log_dec <= 0)[0])
    fe_q0 = scipy.optimize.brentq(
        lambda q: _fe_log_dec(rotor, 0.5, spin, q),
        result.q[k - 1],
        result.q[k],
        xtol=1e-6,
    )
    assert result.q_0 == pytest.approx(fe_q0, rel=1e-4)
    # At Q_0 the exact log decrement is 0 (to the whirl roots' precision, 1e-9 of a
    # cycle) and the frequency is that of the first forward mode there.
    check = rb.whirl_frequencies(
        with_cross_coupling(rotor, result.q_0, [0.5], [1.0]), spin, count=2
    )
    assert abs(check.forward.log_dec[0]) < 1e-8
    assert check.forward.frequency[0] == pytest.approx(result.frequency_at_q_0, rel=1e-12)


def _fe_log_dec_mesh(rotor: rb.Rotor, spin: float, q: float, elements: int) -> float:
    model = fe_model(with_cross_coupling(rotor, q, [0.5], [1.0]), elements_per_field=elements)
    roots = whirl_eigenvalues(model, spin).omega
    forward = roots[(roots.real > 1.0) & (roots.imag < 0.99 * np.abs(roots))]
    root = forward[np.argmin(forward.real)]
    return 2 * np.pi * root.imag / abs(root.real)


def test_q0_finite_element_convergence_at_h2():
    # The same rotor as above; the FE Q_0 (Brent on its own log decrement) with 2, 4 and
    # 8 elements per field against the exact Q_0 = 7731.81 N/m: relative differences
    # 2.27e-6, 6.56e-7, 1.51e-7 (measured), observed order 1.79 and 2.12: h^2. The exact
    # Q_0 is the limit the FE values converge to. Tolerances: order in [1.5, 2.6], the
    # 8-element difference below 3e-7.
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-5)
    bearings = (rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    exact = level1_stability(rotor, speed=800.0, at=0.5, q_max=2e4, points=3).q_0
    errors = []
    for n in (2, 4, 8):
        q0 = scipy.optimize.brentq(
            lambda q, n=n: _fe_log_dec_mesh(rotor, 800.0, q, n),
            0.5 * exact,
            1.5 * exact,
            xtol=1e-10 * exact,
        )
        errors.append(abs(q0 / exact - 1))
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((order > 1.5) & (order < 2.6)), order
    assert errors[-1] < 3e-7


def test_level1_criteria_with_q_a():
    # Q_A = Q_0 / 3 passes the ratio (3 >= 2); delta(Q_A) is the exact log decrement
    # there, checked against 0.1.
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-5)
    bearings = (rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    first = level1_stability(rotor, speed=800.0, at=0.5, q_max=2e6, points=6)
    result = level1_stability(rotor, speed=800.0, at=0.5, q_a=first.q_0 / 3, points=6)
    assert result.q.max() == pytest.approx(10 * first.q_0 / 3)
    # 1e-6: two Brent searches in different brackets, each limited by the whirl roots'
    # precision (Newton to 1e-11 of |omega| on Im omega: about 1e-8 of Q_0 here).
    assert result.q_0 == pytest.approx(first.q_0, rel=1e-6)
    assert result.ratio == pytest.approx(3.0, rel=1e-6)
    assert result.status["Q_0/Q_A"] == "pass"
    assert result.status["delta_A"] == ("pass" if result.log_dec_at_q_a >= 0.1 else "fail")
    # Q_0 needs neither q_a nor q_max: the sweep's end is found by stepping out.
    alone = level1_stability(rotor, speed=800.0, at=0.5, points=6)
    assert alone.q_0 == pytest.approx(first.q_0, rel=1e-6)  # the same two Brent searches
    assert alone.status == {"Q_0/Q_A": "not checked", "delta_A": "not checked"}
    with pytest.raises(rb.RotorbeamError, match="speed: give the spin speed"):
        level1_stability(rotor, at=0.5)  # no [machine] to take the MCS from
    with pytest.raises(rb.RotorbeamError, match="at ="):
        level1_stability(rotor, speed=800.0, at=2.0, q_max=1e5)


def test_level1_stability_reads_the_machine_table():
    # Without speed and at: the [machine]'s MCS and its stages, q_A their sum. One
    # stage: q_A = 2000 W * 3 * 9.55 * 1.3 / (0.2 m * 0.01 m * N), N = 900 rad/s in rpm
    # = 8594.37 -> 4333.65 N/m (hand-worked, as the command line's test).
    from dataclasses import replace

    from rotorbeam.machine import Machine, Stage

    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    stage = Stage(x=0.6, power=2000.0, diameter=0.2, height=0.01, density_ratio=1.3)
    machine = Machine(min_speed=600.0, mcs=900.0, trip=945.0, stages=(stage,))
    result = rb.level1_stability(replace(rotor, machine=machine), points=4)
    assert result.speed == 900.0 and list(result.x) == [0.6]
    assert abs(result.q_a - 4333.65) < 0.01
    assert result.status["Q_0/Q_A"] in ("pass", "fail")


def test_a_critically_damped_mode_without_a_response_peak_needs_no_margin():
    # The steam turbine's two journal modes near 390 rpm (log decrement 7.8) have no
    # peak in the response at the probes. API 684 2.8.1: AF < 2.5 is critically damped
    # and needs no separation margin; with no peak to read, AF ~ pi / log dec (the
    # light-damping relation, an upper estimate here) stands for it.
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        assessment = api684_checks(turbine)
        critical = rb.critical_speeds(turbine, count=4)
    damped = [m for m in assessment.modes if not m.peaked]
    assert len(damped) == 2
    for mode in damped:
        af, margin = mode.checks[0], mode.checks[1]
        assert af.name == "amplification factor" and margin.name.startswith("separation margin")
        k = int(np.argmin(np.abs(critical.forward - mode.critical_speed)))
        assert af.value == pytest.approx(math.pi / critical.forward_log_dec[k], rel=1e-12)
        assert af.value < 2.5 and margin.limit == 0.0 and margin.status == "pass"
        assert "no response peak" in mode.heading
