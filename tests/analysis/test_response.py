"""Unbalance response against closed forms and invariants."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb

from conftest import compiled_or_numpy, uniform_shaft
from reference import simply_supported_fourier

MATERIAL = rb.Material.from_constants(E=211e9, nu=0.3, rho=7810.0)


@pytest.fixture(autouse=True, params=["compiled", "numpy"])
def response_path(request, monkeypatch):
    """Every test on both paths of the assembled response: the compiled loop
    (rotorbeam.solvers.compiled.compiled_response) and the numpy one (the QR sweep)."""
    return compiled_or_numpy(request, monkeypatch)


def point_force_disk(x: float, force_per_speed2: float) -> rb.Disk:
    """A disk of negligible mass whose unbalance is a point force ``U Omega^2``.

    With m = 1e-12 kg its inertia force is 1e-12 omega^2 W, some 1e-14 of the shaft's
    own at these speeds: far below the tolerances used.
    """
    mass = 1e-12
    return rb.Disk(x=x, mass=mass, eccentricity=force_per_speed2 / mass)


@pytest.mark.parametrize(
    ("beam", "gyroscopic"),
    [("timoshenko", True), ("timoshenko", False), ("rayleigh", True), ("euler-bernoulli", False)],
)
def test_simply_supported_shaft_against_fourier_series(beam, gyroscopic):
    # Pinned-pinned uniform spinning shaft (rigid supports at both ends) under the
    # synchronous point force of an unbalance at x = 0.37 m, below, between and above
    # its first two critical speeds. Reference: the exact Fourier-sine series (see
    # reference.py) with 200 000 terms. Shear makes W kink under the load, so there the
    # series converges only like 1/N (about 1e-8 here); away from it the truncation
    # error is below 1e-11, under the tolerance of 1e-9 relative to the largest value.
    length, diameter, unbalance, at = 1.0, 0.05, 1e-4, 0.37
    rotor = uniform_shaft(
        length=length,
        diameter=diameter,
        material=MATERIAL,
        disks=(point_force_disk(at, unbalance),),
        beam=beam,
        shaft_gyroscopic=gyroscopic,
    )
    segment = rotor.segments[0]
    x = np.array([0.05, 0.2, 0.33, 0.5, 0.81, 0.99])
    speeds = np.array([300.0, 900.0, 1800.0, 4000.0])
    response = rb.unbalance_response(rotor, speeds, at=x)
    for i, speed in enumerate(speeds):
        W, Psi = simply_supported_fourier(
            length=length,
            E=MATERIAL.E,
            G=MATERIAL.G,
            rho=MATERIAL.rho,
            area=segment.area,
            inertia=segment.inertia,
            shear_coefficient=segment.kappa if beam == "timoshenko" else None,
            rotary=beam != "euler-bernoulli",
            gyroscopic=gyroscopic,
            omega=speed,
            spin=speed,
            force=unbalance * speed**2,
            at=at,
            x=x,
        )
        np.testing.assert_allclose(response.W[i], W, rtol=0, atol=1e-9 * np.abs(W).max())
        np.testing.assert_allclose(response.Psi[i], Psi, rtol=0, atol=1e-9 * np.abs(Psi).max())


def test_jeffcott_rotor():
    # A stiff light shaft with a heavy disk at mid-span on soft damped bearings is a
    # Jeffcott rotor: omega_n = sqrt(2 k / m), zeta = 2 c / (2 sqrt(2 k m)). The shaft
    # (rho = 1e-3 kg/m^3, E = 2e16 Pa) weighs 8e-8 of the disk and is 2e7 times stiffer
    # than the bearings, which shifts omega_n by about 1e-7 relative; near resonance the
    # amplitude magnifies that by 2 r^2 / |1 - r^2| < 10. Tolerance 2e-5 relative on the
    # amplitude and 2e-5 rad on the phase lag.
    material = rb.Material.from_constants(E=2e16, nu=0.3, rho=1e-3)
    mass, k, c, e = 100.0, 1e6, 400.0, 1e-5
    disk = rb.Disk(x=0.5, mass=mass, eccentricity=e)
    rotor = rb.Rotor(
        segments=(rb.Segment(1.0, 0.1, material),),
        disks=(disk,),
        bearings=(rb.Bearing(0.0, k, c), rb.Bearing(1.0, k, c)),
    )
    omega_n = math.sqrt(2 * k / mass)
    zeta = 2 * c / (2 * math.sqrt(2 * k * mass))
    speeds = omega_n * np.array([0.2, 0.9, 1.0, 1.1, 3.0])
    response = rb.unbalance_response(rotor, speeds, at=[0.5])
    r = speeds / omega_n
    amplitude = e * r**2 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    lag = np.arctan2(2 * zeta * r, 1 - r**2)
    np.testing.assert_allclose(response.amplitude[:, 0], amplitude, rtol=2e-5)
    np.testing.assert_allclose(-response.phase[:, 0], lag, atol=2e-5)
    # The peak of the closed form, r = 1 / sqrt(1 - 2 zeta^2), found on a fine sweep.
    fine = omega_n * np.linspace(0.98, 1.02, 4001)
    peak = fine[np.argmax(rb.unbalance_response(rotor, fine, at=[0.5]).amplitude[:, 0])]
    assert peak == pytest.approx(omega_n / math.sqrt(1 - 2 * zeta**2), abs=2 * (fine[1] - fine[0]))


def test_zero_unbalance_gives_zero_response(paper_rotor):
    balanced = replace(
        paper_rotor, disks=tuple(replace(d, eccentricity=0.0) for d in paper_rotor.disks)
    )
    with pytest.warns(rb.RotorbeamWarning) as caught:
        response = rb.unbalance_response(balanced, np.linspace(0, 4000, 50))
    assert [str(w.message) for w in caught] == [
        "no disk has an eccentricity: the response is zero everywhere"
    ]
    for name in ("W", "Psi", "Q", "M"):
        assert np.all(getattr(response, name) == 0.0)


def test_response_is_linear_in_the_unbalance(paper_rotor):
    doubled = replace(
        paper_rotor,
        disks=tuple(replace(d, eccentricity=2 * d.eccentricity) for d in paper_rotor.disks),
    )
    speeds = np.linspace(10, 4000, 100)
    one = rb.unbalance_response(paper_rotor, speeds)
    two = rb.unbalance_response(doubled, speeds)
    for name in ("W", "Psi", "Q", "M"):
        a, b = getattr(one, name), getattr(two, name)
        assert np.abs(b - 2 * a).max() <= 1e-13 * np.abs(b).max()


@pytest.mark.parametrize("solver", ["assembled", "chain"])
@pytest.mark.parametrize("direction", ["forward", "backward"])
def test_continuity_and_jumps_at_stations(paper_rotor, solver, direction):
    # W and Psi are continuous at every station; Q and M jump exactly by the station rule
    # Q+ - Q- = (k + j omega c - m omega^2) W - F and M+ - M- = -(Jd omega^2 - Jp Omega omega) Psi.
    # Tolerance 1e-10 relative to each quantity's largest value (round-off of the solve;
    # the chain's conditioning on this rotor allows a few 1e-10).
    lay = rb.layout(paper_rotor)
    speeds = np.array([100.0, 437.0, 1000.0, 2000.0, 3352.0])
    response = rb.unbalance_response(paper_rotor, speeds, direction=direction, solver=solver)
    omega = speeds * (1.0 if direction == "forward" else -1.0)
    for j in range(1, lay.n_stations - 1):
        left = response.index(lay.x[j], side=-1)
        right = response.index(lay.x[j], side=1)
        for name in ("W", "Psi"):
            values = getattr(response, name)
            assert np.abs(values[:, right] - values[:, left]).max() <= 1e-10 * np.abs(values).max()
        W, Psi = response.W[:, left], response.Psi[:, left]
        force = lay.unbalance[j] * speeds**2
        bearings = [paper_rotor.bearings[i] for i in lay.bearings[j]]
        k = sum(b.k for b in bearings)
        c = sum(b.c for b in bearings)
        kd = k + 1j * omega * c - omega**2 * lay.mass[j]
        jd = lay.Jd[j] * omega**2 - lay.Jp[j] * speeds * omega
        dQ = response.Q[:, right] - response.Q[:, left]
        dM = response.M[:, right] - response.M[:, left]
        assert np.abs(dQ - (kd * W - force)).max() <= 1e-10 * np.abs(response.Q).max()
        assert np.abs(dM + jd * Psi).max() <= 1e-10 * np.abs(response.M).max()
    # The free ends carry no shear force and no moment.
    for end in (0, -1):
        assert np.abs(response.M[:, end]).max() <= 1e-10 * np.abs(response.M).max()


def test_backward_and_forward_coincide_at_zero_spin_limit(paper_rotor):
    # At a vanishing spin the gyroscopic terms vanish: the two whirl directions give the
    # same response (both tiny, the force goes like Omega^2). Tolerance: relative 1e-6,
    # the size of the gyroscopic terms at 1e-3 rad/s against the inertia ones.
    forward = rb.unbalance_response(paper_rotor, [1e-3])
    backward = rb.unbalance_response(paper_rotor, [1e-3], direction="backward")
    np.testing.assert_allclose(backward.W, forward.W, rtol=1e-6)


def test_amplitude_db_is_relative_to_the_peak(paper_rotor):
    response = rb.unbalance_response(paper_rotor, np.linspace(300, 500, 201), at=[0.1])
    db = response.amplitude_db[:, 0]
    assert db.max() == 0.0
    np.testing.assert_allclose(10 ** (db / 20) * response.amplitude.max(), response.amplitude[:, 0])


def test_bad_speeds_are_rejected(paper_rotor):
    with pytest.raises(rb.RotorbeamError, match="spin speeds must be finite and >= 0 rad/s"):
        rb.unbalance_response(paper_rotor, [100.0, -5.0])
    with pytest.raises(rb.RotorbeamError, match="spin speeds must be finite"):
        rb.unbalance_response(paper_rotor, [np.nan])
    with pytest.raises(rb.RotorbeamError, match="off the shaft"):
        rb.unbalance_response(paper_rotor, [100.0], at=[1.5])
    with pytest.raises(rb.RotorbeamError, match="direction = 'sideways'"):
        rb.unbalance_response(paper_rotor, [100.0], direction="sideways")


def test_analysis_does_not_change_the_model(paper_rotor):
    before = rb.dump_model(paper_rotor)
    first = rb.unbalance_response(paper_rotor, [437.0, 1067.0])
    rb.shaft_stresses(paper_rotor, 437.0)
    second = rb.unbalance_response(paper_rotor, [437.0, 1067.0])
    assert rb.dump_model(paper_rotor) == before
    np.testing.assert_array_equal(first.W, second.W)


def test_finite_element_response_converges_to_the_exact_one(paper_rotor):
    # The project's FE model (Timoshenko elements, rotorbeam.fem) of the paper's rotor,
    # meshed 2, 4, 8, 16 elements per field: its unbalance response at the disks,
    # at speeds between the resonances, approaches ours with the FE's h^2 rate (each
    # doubling cuts the error by about 4; asserted > 3) and is within 1e-4 on the
    # finest mesh.
    from rotorbeam.fem import fe_model
    from rotorbeam.fem import unbalance_response as fe_response

    speeds = np.array([300.0, 800.0, 2000.0])
    exact = rb.unbalance_response(paper_rotor, speeds, at=[d.x for d in paper_rotor.disks])
    errors = []
    for elements in (2, 4, 8, 16):
        model = fe_model(paper_rotor, elements_per_field=elements)
        fe = fe_response(model, paper_rotor, speeds)
        nodes = [int(np.argmin(np.abs(model.x - d.x))) for d in paper_rotor.disks]
        errors.append(np.abs(fe.W[:, nodes] - exact.W).max() / np.abs(exact.W).max())
    errors = np.array(errors)
    assert np.all(errors[1:] < errors[:-1] / 3)
    assert errors[-1] < 1e-4


def test_speeds_beyond_the_analysed_range_are_refused_and_high_ones_give_no_numpy_noise(
    paper_rotor,
):
    # Issue 12: `stress --speed 1e9` printed numpy's "invalid value" warnings and a
    # 418742 MPa stress. Speeds above MAX_SPEED are refused naming the limit; up to it the
    # unused cosh/sinh form may overflow unseen (it is not taken) and nothing warns.
    with pytest.raises(rb.RotorbeamError, match="up to 1e\\+07 rad/s"):
        rb.shaft_stresses(paper_rotor, 1e9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        stress = rb.shaft_stresses(paper_rotor, 9e6)
    assert np.all(np.isfinite(stress.reduced))


def test_a_speed_within_round_off_of_an_undamped_resonance_warns(paper_rotor, response_path):
    # The paper's rotor without damping, at relative distances 1e-8, 1e-11, 1e-13 and
    # 1e-14 from its first critical speed (found to the last bits: Delta's root).
    # The numpy path reports the sweep's 4x4 condition number (4.4e8, 4.4e11, 4.4e13,
    # 4.7e14 measured) against RESONANCE_CONDITION_LIMIT = 1e13, the compiled path the
    # whole system's (5.9e9, 5.9e12, 5.9e14, 6.3e15) against SYSTEM_CONDITION_LIMIT =
    # 1e14: both flag the same two speeds, each past its limit by a factor 4 or more
    # and the others below it by 17 or more. (At 1e-13 the response has about 3
    # correct digits left: measured error 7e-4 to 6e-3 against an extended-precision
    # solve of the same system.)
    from rotorbeam.analysis.response import RESONANCE_CONDITION_LIMIT, SYSTEM_CONDITION_LIMIT

    undamped = paper_rotor.without_damping()
    critical = float(rb.critical_speeds(undamped, count=1).forward[0])
    speeds = critical * (1.0 + np.array([1e-8, 1e-11, 1e-13, 1e-14]))
    with pytest.warns(rb.RotorbeamWarning, match="2 speed\\(s\\) lie within round-off"):
        response = rb.unbalance_response(undamped, speeds, at=[0.1])
    limit = SYSTEM_CONDITION_LIMIT if response_path == "compiled" else RESONANCE_CONDITION_LIMIT
    assert list(response.condition > limit) == [False, False, True, True]
    assert response.warnings[0].startswith("unbalance response: 2 speed(s)")
    # The amplitude grows like 1 / distance up to there, 1e3 and 1e5 times from 1e-8:
    # to 1e-3 and 5e-2, what an error of 1e-14 relative in the critical speed (a few
    # ulps; measured 1.3e-15) makes of distances of 1e-11 and 1e-13.
    amplitude = response.amplitude[:, 0]
    assert amplitude[1] / amplitude[0] == pytest.approx(1e3, rel=1e-3)
    assert amplitude[2] / amplitude[0] == pytest.approx(1e5, rel=5e-2)
