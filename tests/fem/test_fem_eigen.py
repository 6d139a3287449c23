"""Tests of rotorbeam.fem: whirl eigenvalues, critical speeds and their counts.

The convergence theory and the closed forms are in fem_cases.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import (
    count_critical_speeds_below,
    dynamic_matrix,
    fe_model,
    synchronous_critical_speeds,
    unbalance_response,
    whirl_eigenvalues,
)
from rotorbeam.model import Bearing, Rotor

from fem_cases import (
    J_KB,
    J_LENGTH,
    J_WN,
    J_ZETA,
    L_SHAFT,
    _jeffcott_ratios,
    _leading_h2_error,
    _slope,
    euler_bernoulli_frequency,
    jeffcott_rotor,
    paper_rotor,
    rayleigh_critical,
    rayleigh_whirl,
    simply_supported,
    timoshenko_critical,
    timoshenko_whirl,
)

SPINS = (0.0, 1000.0, 5000.0)


def _whirl_errors(beam: str, meshes: tuple[int, ...]):
    """Relative errors of modes 1, 2, forward and backward, at each spin and mesh."""
    reference = rayleigh_whirl if beam == "rayleigh" else timoshenko_whirl
    errors = {}
    for n_elements in meshes:
        model = fe_model(simply_supported(beam), elements_per_field=n_elements)
        for spin in SPINS:
            whirl = whirl_eigenvalues(model, spin)
            forward = whirl.forward().frequency
            backward = whirl.backward().frequency
            for n in (1, 2):
                exact_f, exact_b = reference(n, spin)
                errors.setdefault((spin, n, +1), []).append(forward[n - 1] / exact_f - 1.0)
                errors.setdefault((spin, n, -1), []).append(backward[n - 1] / exact_b - 1.0)
    return {key: np.array(value) for key, value in errors.items()}


def test_rayleigh_whirl_converges_like_h4():
    """Rayleigh whirl frequencies (modes 1, 2, both directions, 3 spins): slope 4.

    Meshes of 4 to 32 elements. The FE frequencies lie above the exact ones
    (the element is conforming: Rayleigh-Ritz upper bounds at zero spin, and the
    errors stay positive with spin). Slope tolerance 0.15: the fit over four
    meshes still sees a little of the h^6 term on the coarsest one (the slopes
    measured are 3.968-3.992). Error on 32 elements below 2e-6 (measured up to 1.03e-6).
    """
    meshes = (4, 8, 16, 32)
    h = L_SHAFT / np.array(meshes)
    for key, error in _whirl_errors("rayleigh", meshes).items():
        assert np.all(error > 0.0), key
        assert _slope(h, error) == pytest.approx(4.0, abs=0.15), (key, error)
        assert error[-1] < 2e-6, key


def test_timoshenko_whirl_converges_like_h2_plus_derived_h4():
    """Timoshenko whirl frequencies (modes 1, 2, both directions, 3 spins).

    Error = C2 h^2 + O(h^4) with C2 derived in the module docstring. Checks:
    the raw error's slope between 32 and 64 elements is 2 within 0.1 (the
    h^4 part still adds up to 0.03 there: measured 2.015-2.032); the error minus
    C2 h^2, fitted over 8 to 64 elements, has slope 4 within 0.4 (measured
    3.99-4.28: at 5000 rad/s the h^4 and h^6 parts of mode 1 partly cancel on
    coarse meshes); and C2 h^2 is within 2 % of the whole error on 64 elements
    (measured 0.3-0.75 %).
    """
    meshes = (8, 16, 32, 64)
    h = L_SHAFT / np.array(meshes)
    for (spin, n, sign), error in _whirl_errors("timoshenko", meshes).items():
        omega = sign * timoshenko_whirl(n, spin)[0 if sign > 0 else 1]
        leading = _leading_h2_error(n, omega, spin) * h**2
        key = (spin, n, sign)
        assert _slope(h[-2:], error[-2:]) == pytest.approx(2.0, abs=0.1), (key, error)
        assert _slope(h, error - leading) == pytest.approx(4.0, abs=0.4), (key, error)
        assert error[-1] == pytest.approx(leading[-1], rel=0.02), key
        assert 0.0 < error[-1] < 1e-5, key


@pytest.mark.parametrize("direction", ["forward", "backward"])
def test_critical_speeds_converge(direction):
    """Synchronous critical speeds, modes 1, 2: Rayleigh slope 4, Timoshenko C2 h^2 + O(h^4).

    Meshes of 8 to 128 elements (the pencil solve is cheap). Rayleigh: slope 4
    within 0.15 over 4-32 elements (beyond, the errors reach 1e-11 where the
    eigh round-off, ~1e-13, starts to show; measured 3.968-3.992). Timoshenko: raw
    slope 2 within 0.05 between 64 and 128 elements (measured 2.008), remainder
    after C2 h^2 slope 4 within 0.15 over 8-64 elements (measured 4.000-4.007),
    C2 h^2 within 1 % of the error on 128 elements (measured 0.17-0.19 %).
    """
    sign = +1 if direction == "forward" else -1
    meshes = np.array([8, 16, 32, 64, 128])
    h = L_SHAFT / meshes
    rayleigh = [
        synchronous_critical_speeds(
            fe_model(simply_supported("rayleigh"), elements_per_field=m), direction=direction
        )[:2]
        for m in (4, 8, 16, 32)
    ]
    timo = [
        synchronous_critical_speeds(
            fe_model(simply_supported(), elements_per_field=m), direction=direction
        )[:2]
        for m in meshes
    ]
    h_r = L_SHAFT / np.array([4, 8, 16, 32])
    for n in (1, 2):
        error_r = np.array([c[n - 1] for c in rayleigh]) / rayleigh_critical(n, sign) - 1.0
        assert _slope(h_r, error_r) == pytest.approx(4.0, abs=0.15), (n, error_r)
        exact = timoshenko_critical(n, sign)
        error_t = np.array([c[n - 1] for c in timo]) / exact - 1.0
        leading = _leading_h2_error(n, exact, sign * exact, sync=sign) * h**2
        assert _slope(h[-2:], error_t[-2:]) == pytest.approx(2.0, abs=0.05), (n, error_t)
        assert _slope(h[:-1], (error_t - leading)[:-1]) == pytest.approx(4.0, abs=0.15)
        assert error_t[-1] == pytest.approx(leading[-1], rel=0.01), n


def test_euler_bernoulli_without_gyroscopic_moment_matches_closed_form():
    """Euler-Bernoulli with the shaft gyroscopic moment off: spin-independent omega_n.

    The Hermite-cubic element's frequency error is (kn h)^4 / 1440 to leading
    order (1.03e-6 for mode 1 on 16 elements); checked within 5 %: the next
    term is about (kn h)^2 = 0.04 times the leading one.
    """
    n_elements = 16
    model = fe_model(
        simply_supported("euler-bernoulli", shaft_gyroscopic=False), elements_per_field=n_elements
    )
    predicted = (math.pi / n_elements) ** 4 / 1440.0
    for spin in SPINS:
        whirl = whirl_eigenvalues(model, spin)
        for part in (whirl.forward(), whirl.backward()):
            error = part.frequency[0] / euler_bernoulli_frequency(1) - 1.0
            assert error == pytest.approx(predicted, rel=0.05)


def test_forward_and_backward_whirl_coincide_at_zero_spin():
    """At zero spin the spectrum is symmetric: forward = backward, also with damping.

    K + s C + s^2 M is real at zero spin, so its eigenvalues come in conjugate
    pairs: omega and -conj(omega). Tolerance 1e-9 relative to the largest
    frequency kept, the eig round-off (~1e-13) with margin.
    """
    for model in (
        fe_model(simply_supported(), elements_per_field=8),
        fe_model(paper_rotor(), elements_per_field=2),
    ):
        whirl = whirl_eigenvalues(model, 0.0)
        forward, backward = whirl.forward(), whirl.backward()
        assert len(forward.s) == len(backward.s)
        scale = forward.frequency.max()
        np.testing.assert_allclose(forward.frequency, backward.frequency, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(forward.damping_ratio, backward.damping_ratio, rtol=0, atol=1e-9)
        # Spinning splits them: the gyroscopic moment stiffens forward whirl.
        spinning = whirl_eigenvalues(model, 3000.0)
        assert spinning.forward().frequency[0] > spinning.backward().frequency[0]


def test_sylvester_count_matches_critical_speeds():
    """count_critical_speeds_below equals the number of critical speeds below each speed.

    Paper rotor (disks with J_p = 2 J_d, so M - Gp is indefinite and some forward
    modes have no critical speed). Exact integer equality; speeds closer than
    1e-6 relative to a critical speed are skipped (the count is ambiguous there).
    The number of forward critical speeds equals the number of positive
    eigenvalues of M - Gp (Sylvester's law for the pencil with K > 0).
    """
    model = fe_model(paper_rotor(), elements_per_field=2)
    speeds = np.geomspace(10.0, 1e6, 60)
    for direction, m_eff in (("forward", model.M - model.Gp), ("backward", model.M + model.Gp)):
        critical = synchronous_critical_speeds(model, direction=direction)
        assert np.all(np.diff(critical) > 0.0)
        assert len(critical) == int(np.sum(np.linalg.eigvalsh(m_eff) > 0.0))
        for speed in speeds:
            if np.min(np.abs(critical / speed - 1.0)) < 1e-6:
                continue
            expected = int(np.sum(critical < speed))
            assert count_critical_speeds_below(model, speed, direction=direction) == expected
    forward = synchronous_critical_speeds(model, direction="forward")
    backward = synchronous_critical_speeds(model, direction="backward")
    assert len(forward) < len(backward) == model.n_dof


def test_critical_speeds_and_whirl_roots_make_D_singular():
    """D(+-Omega_c, Omega_c) of the undamped model and D(omega_i, Omega) are singular.

    Smallest over largest singular value below 1e-10: an eigenvalue accurate to
    ~1e-13 relative leaves sigma_min / sigma_max ~ 1e-13 * (omega^2 |M| / |D|).
    """
    model = fe_model(paper_rotor().without_damping(), elements_per_field=2)
    for direction, sign in (("forward", 1.0), ("backward", -1.0)):
        critical = synchronous_critical_speeds(model, direction=direction)[:4]
        D = dynamic_matrix(model, sign * critical, critical)
        sigma = np.linalg.svd(D, compute_uv=False)
        assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10), direction
        # A critical speed is a whirl frequency at spin equal to it.
        for speed in critical:
            whirl = whirl_eigenvalues(model, speed)
            part = whirl.forward() if sign > 0 else whirl.backward()
            assert np.min(np.abs(part.frequency / speed - 1.0)) < 1e-9
    damped = fe_model(paper_rotor(), elements_per_field=2)
    whirl = whirl_eigenvalues(damped, 2000.0)
    D = dynamic_matrix(damped, whirl.omega[:8], 2000.0)
    sigma = np.linalg.svd(D, compute_uv=False)
    assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10)


def test_jeffcott_peak_and_damped_whirl():
    """Peak speed and complex whirl eigenvalue of the Jeffcott rotor.

    The amplitude peaks at r = 1 / sqrt(1 - 2 zeta^2); the lowest whirl
    eigenvalue is s = omega_n (-zeta +- j sqrt(1 - zeta^2)): damping ratio zeta,
    log decrement 2 pi zeta / sqrt(1 - zeta^2), at any spin (the disk does not
    tilt). Tolerances, twice the first-order deviations (see
    :func:`_jeffcott_tolerance`): omega_n moves by (m_s/m + k/k_s)/2, so the
    frequency and the peak position within m_s/m + k/k_s (~7e-6; the peak also
    within the 1e-5 grid spacing in r); zeta moves by (m_s/m + k/k_s)/2 through
    omega_n and by 2 k/k_s through the damper working in series with the shaft,
    so the damping ratio and log decrement within m_s/m + 5 k/k_s.
    """
    rotor = jeffcott_rotor()
    model = fe_model(rotor, elements_per_field=2)
    mass_ratio, stiffness_ratio = _jeffcott_ratios(rotor)
    tol_frequency = mass_ratio + stiffness_ratio
    tol_damping = mass_ratio + 5.0 * stiffness_ratio
    r = np.linspace(0.99, 1.01, 2001)
    W = unbalance_response(model, rotor, r * J_WN).W[:, model.station_node[1]]
    peak = r[np.argmax(np.abs(W))]
    assert peak == pytest.approx(1.0 / math.sqrt(1.0 - 2.0 * J_ZETA**2), abs=1e-5 + tol_frequency)
    for spin in (0.0, 30.0):
        whirl = whirl_eigenvalues(model, spin)
        for part in (whirl.forward(), whirl.backward()):
            assert part.frequency[0] == pytest.approx(
                J_WN * math.sqrt(1.0 - J_ZETA**2), rel=tol_frequency
            )
            assert part.damping_ratio[0] == pytest.approx(J_ZETA, rel=tol_damping)
            assert part.log_dec[0] == pytest.approx(
                2.0 * math.pi * J_ZETA / math.sqrt(1.0 - J_ZETA**2), rel=tol_damping
            )


def test_overdamped_roots_are_flagged():
    """A heavily damped support gives real eigenvalues, flagged and kept apart.

    One bearing with a huge damper: its node's mode turns overdamped. Checked
    exactly: flags are booleans, the split drops them, the log decrement is inf.
    """
    base = jeffcott_rotor()
    rotor = Rotor(
        segments=base.segments,
        disks=base.disks,
        bearings=(Bearing(0.0, J_KB, 1e6), Bearing(J_LENGTH, J_KB, 1e6)),
    )
    whirl = whirl_eigenvalues(fe_model(rotor, elements_per_field=2), 0.0)
    over = whirl.overdamped
    assert over.any()
    assert np.all(whirl.s[over].real < 0.0)
    assert np.all(np.isinf(whirl.log_dec[over]))
    assert len(whirl.forward().s) + len(whirl.backward().s) + over.sum() == len(whirl.s)
    # Oscillating eigenvalues first, ascending in frequency; overdamped ones last.
    assert not over[: len(whirl.s) - over.sum()].any()
    assert np.all(np.diff(whirl.frequency[~over]) >= 0.0)


def _matched(full: np.ndarray, approximate: np.ndarray, reach: float) -> float:
    """Largest relative distance from a root of ``full`` in the region ``|Re| <= reach``,
    ``Im <= reach`` to the nearest of ``approximate``."""
    full = full[np.isfinite(full) & (np.abs(full.real) <= reach) & (full.imag <= reach)]
    assert full.size >= 8
    return max(float(np.min(np.abs(approximate - w)) / abs(w)) for w in full)


@pytest.mark.parametrize("spin", [0.0, 4000.0, 12000.0])
def test_pseudo_modal_whirl_roots_keep_the_lowest_roots(spin):
    # The paper rotor's damped bearings make C a full matrix in the modal basis. 24
    # modes keep every root up to twice the 4th of each direction within 1e-4
    # (measured 5e-6 .. 7e-5); 1e-3 leaves a margin, and is still far below the 1 %
    # a seed may be off (Newton's method on the exact Delta does the rest).
    model = fe_model(paper_rotor(), elements_per_field=1, max_element_length=0.06)
    full = whirl_eigenvalues(model, spin)
    reduced = whirl_eigenvalues(model, spin, count=4, modes=24)
    assert reduced.omega.size == 48 < full.omega.size
    reach = 2.0 * max(full.forward().frequency[3], full.backward().frequency[3])
    assert _matched(full.omega, reduced.omega, reach) < 1e-3


def test_pseudo_modal_reduction_on_every_mode_is_exact():
    # On all n modes the projection is a congruence: the same 2 n roots.
    from rotorbeam.fem.whirl import _companion_roots, _pseudo_modal_roots

    model = fe_model(paper_rotor(), elements_per_field=1, max_element_length=0.06)
    K, C, M, G = (a[0].real for a in model.matrices(4000.0, doubled=False))
    damping = C - 4000j * G
    every = _pseudo_modal_roots(K, damping, M, K.shape[0])
    dense, _ = _companion_roots(K, damping, M, vectors=False)
    every, dense = np.sort_complex(every), np.sort_complex(dense)
    finite = np.abs(dense) < 1e6  # the stiffest modes' roots carry round-off of K's scale
    assert np.allclose(every[finite], dense[finite], rtol=1e-8, atol=0)


def test_pseudo_modal_modes_are_checked_and_ignored_where_they_do_not_apply():
    model = fe_model(paper_rotor(), elements_per_field=1, max_element_length=0.06)
    with pytest.raises(RotorbeamError, match="modes"):
        whirl_eigenvalues(model, 0.0, modes=0)
    # As many modes as unknowns: the full problem.
    full = whirl_eigenvalues(model, 100.0)
    same = whirl_eigenvalues(model, 100.0, modes=model.n_dof)
    assert np.array_equal(full.omega, same.omega)
    # Cross-coupled (k_yz = -k_zy) isotropic supports: K is not symmetric, no
    # undamped modes to project on, so the full problem is solved.
    import dataclasses

    rotor = paper_rotor()
    coupled = dataclasses.replace(
        rotor,
        bearings=tuple(
            Bearing(b.x, kyy=1e7, kyz=2e6, kzy=-2e6, kzz=1e7, cyy=2000.0, czz=2000.0)
            for b in rotor.bearings
        ),
    )
    model = fe_model(coupled, elements_per_field=1, max_element_length=0.06)
    assert model.isotropic
    full = whirl_eigenvalues(model, 100.0)
    same = whirl_eigenvalues(model, 100.0, count=4, modes=24)
    assert np.array_equal(full.omega, same.omega)
