"""Anisotropic and cross-coupled supports: the doubled state against independent checks.

References (docs/theory.md section 8): the isotropic 4-unknown path (the doubled
path must reproduce it to round-off), the decoupling of the y and z planes of a
rotor without gyroscopic coupling (two isotropic rotors), a brute-force maximum
over one revolution for the stresses, skew-symmetric cross-coupling at zero spin
(pairs with log decrements +-delta), and Friswell et al. (2010) example 5.9.2.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.anisotropic import mode_directions
from rotorbeam.analysis.characteristic import prepared
from rotorbeam.solvers import compiled, solve

#: The example models (examples/study_*.toml are design-study files).
EXAMPLES = sorted(
    p
    for p in (Path(__file__).parents[2] / "examples").glob("*.toml")
    if not p.name.startswith("study_")
)
#: Friswell et al. example 5.9.1's spin speed, 4000 rpm, rad/s.
SPIN_4000_RPM = 4000 * 2 * math.pi / 60


def _friswell(**bearing) -> rb.Rotor:
    rotor = rb.load_model(Path(__file__).parents[2] / "examples" / "friswell_5_9_1.toml")
    return dataclasses.replace(
        rotor, bearings=tuple(rb.Bearing(b.x, **bearing) for b in rotor.bearings)
    )


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_doubled_path_reproduces_the_isotropic_path_on_every_example(path):
    # On isotropic supports the doubled system is block-diagonal: its forward half is
    # the 4-unknown solution, its backward half zero, and its determinant the product
    # Delta(omega, Omega) Delta(omega, -Omega). Round-off of the banded sweep and the
    # dense LU over up to 25 segments: 1e-11 relative (measured <= 4e-13).
    rotor = rb.load_model(path)
    if not rotor.isotropic:
        pytest.skip("anisotropic example")
    lay = rb.layout(rotor)
    speeds = np.linspace(5.0, 3000.0, 9)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    single = solve(lay, speeds, speeds, force, determinant=False)
    double = solve(lay, speeds, speeds, force, determinant=False, doubled=True)
    scale = np.abs(single.coefficients).max()
    assert np.abs(double.coefficients[..., :4] - single.coefficients).max() <= 1e-11 * scale
    assert np.abs(double.coefficients[..., 4:]).max() <= 1e-11 * scale
    omega = speeds * (1 + 0.02j)
    both = solve(lay, omega, speeds, coefficients=False, doubled=True)
    plus = solve(lay, omega, speeds, coefficients=False)
    minus = solve(lay, omega, -speeds, coefficients=False)
    log_si = both.log_abs_delta + both.log_delta_scale
    expected = plus.log_abs_delta + plus.log_delta_scale + minus.log_abs_delta
    expected = expected + minus.log_delta_scale
    np.testing.assert_allclose(log_si, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(both.delta_phase, plus.delta_phase * minus.delta_phase, atol=1e-9)


def _planar_rotor(bearings) -> rb.Rotor:
    # No gyroscopic coupling (no shaft gyroscopic moment, disks without J_p): the y
    # and z planes are independent beams.
    steel = rb.Material.from_constants(E=211e9, G=81.2e9, rho=7810)
    return rb.Rotor(
        segments=[rb.Segment(0.9, 0.05, steel), rb.Segment(0.6, 0.06, steel)],
        disks=[rb.Disk(0.5, 32.6, 0.178, 0.0, 1e-5, 0.3), rb.Disk(1.2, 51.5, 0.42, 0.0, 2e-5, 1.0)],
        bearings=bearings,
        shaft_gyroscopic=False,
    )


def test_forced_orbit_is_two_planar_rotors_without_gyroscopic_coupling():
    # y: the isotropic rotor with k = kyy, c = cyy under the force F (phasor of
    # Re(F exp(j Omega t))); z: with kzz, czz under -j F. So Y = A + B = W(kyy) and
    # Z = -j (A - B) = -j W(kzz). Round-off: 1e-12 relative.
    anisotropic = _planar_rotor(
        [
            rb.Bearing(0.0, kyy=1e6, kzz=0.7e6, cyy=150.0, czz=400.0),
            rb.Bearing(1.5, kyy=2e6, kzz=0.9e6, cyy=100.0, czz=300.0),
        ]
    )
    plane_y = _planar_rotor([rb.Bearing(0.0, 1e6, 150.0), rb.Bearing(1.5, 2e6, 100.0)])
    plane_z = _planar_rotor([rb.Bearing(0.0, 0.7e6, 400.0), rb.Bearing(1.5, 0.9e6, 300.0)])
    speeds = np.linspace(10.0, 900.0, 60)
    both = rb.unbalance_response(anisotropic, speeds)
    y = rb.unbalance_response(plane_y, speeds, at=both.x)
    z = rb.unbalance_response(plane_z, speeds, at=both.x)
    assert np.abs(both.backward_amplitude).max() > 0.05 * np.abs(both.forward_amplitude).max()
    assert np.abs(both.y - y.W).max() <= 1e-12 * np.abs(y.W).max()
    assert np.abs(both.z + 1j * z.W).max() <= 1e-12 * np.abs(z.W).max()
    # The orbit's axes from the two components against the y, z phasors: the largest
    # and smallest |w(t)| over a revolution, sampled at 3600 angles (the maximum is
    # flat: error ~ (pi/3600)^2 / 2 relative; the minimum of a thin ellipse is
    # sharp: error up to major * pi / 3600).
    theta = np.linspace(0, 2 * np.pi, 3600, endpoint=False)
    w = both.y[..., None] * np.exp(1j * theta)
    orbit = np.abs(w.real + 1j * (both.z[..., None] * np.exp(1j * theta)).real)
    np.testing.assert_allclose(orbit.max(axis=-1), both.major, rtol=1e-6)
    assert np.all(np.abs(orbit.min(axis=-1) - both.minor) <= both.major * np.pi / 3600)


def test_largest_reduced_stress_over_a_revolution():
    # Brute force: M(t) and Q(t) from both components at 7200 angles; the closed
    # form a + |c| must be the maximum (sampling error <= (pi/7200)^2 relative).
    rotor = _planar_rotor(
        [rb.Bearing(0.0, kyy=1e6, kzz=0.5e6, cyy=50.0), rb.Bearing(1.5, kyy=2e6, kzz=0.4e6)]
    )
    speed = 260.0
    stresses = rb.shaft_stresses(rotor, speed, resolution=80)
    response = rb.shaft_response(rotor, speed, resolution=80)
    lay = rb.layout(rotor)
    from rotorbeam.analysis.response import locate

    fields, _ = locate(lay, response.x, response.side)
    theta = np.linspace(0, 2 * np.pi, 7200, endpoint=False)[:, None]
    m = response.M[0] * np.exp(1j * theta) + np.conj(response.M_backward[0] * np.exp(1j * theta))
    q = response.Q[0] * np.exp(1j * theta) + np.conj(response.Q_backward[0] * np.exp(1j * theta))
    sigma = np.abs(m) / lay.section_modulus[fields]
    tau = np.abs(q) / lay.area[fields]
    brute = np.sqrt(sigma**2 + 3 * tau**2).max(axis=0)
    np.testing.assert_allclose(stresses.reduced, brute, rtol=1e-6)
    np.testing.assert_allclose(stresses.sigma, sigma.max(axis=0), rtol=1e-6)
    assert (
        stresses.reduced.max()
        > 1.01
        * np.sqrt(
            (np.abs(response.M[0]) / lay.section_modulus[fields]) ** 2
            + 3 * (np.abs(response.Q[0]) / lay.area[fields]) ** 2
        ).max()
    )


def test_skew_symmetric_cross_coupling_at_zero_spin_gives_plus_minus_pairs():
    # k_yz = -k_zy = q keeps the support isotropic (K_c = 0, K_d = k - j q): at zero
    # spin every mode splits into a forward and a backward root with log decrements
    # +-delta (the destabilising forward one negative). Round-off: 1e-9.
    rotor = _friswell(kyy=1e6, kzz=1e6, kyz=2e5, kzy=-2e5)
    assert rotor.isotropic
    with pytest.warns(rb.RotorbeamWarning, match="UNSTABLE"):
        whirl = rb.whirl_frequencies(rotor, 0.0, count=3)
    np.testing.assert_allclose(whirl.forward.frequency, whirl.backward.frequency, rtol=1e-9)
    np.testing.assert_allclose(whirl.forward.log_dec, -whirl.backward.log_dec, rtol=1e-9)
    assert np.all(whirl.forward.log_dec < -0.1)


def test_friswell_5_9_2_whirl_at_4000_rpm():
    # kyy = 1 MN/m, kzz = 0.8 MN/m. The book prints six-element FE values; ROSS with
    # 48 elements (shared/validation) is within ~1e-5 of the exact answer. Tolerances:
    # 2e-5 against ROSS-48 (its h^2 mesh error at 48 elements plus 3 printed digits:
    # 6e-7 to 6e-6), 7e-4 against the book (its six-element mesh error, up to 4.9e-4 on
    # the sixth mode, and the 4-5 printed digits).
    whirl = rb.whirl_frequencies(_friswell(kyy=1e6, kzz=0.8e6), SPIN_4000_RPM, count=3)
    found = np.sort(
        np.concatenate([whirl.forward.frequency, whirl.backward.frequency, whirl.mixed.frequency])
    )[:6]
    ross_48 = np.array([82.325, 86.864, 239.639, 287.243, 583.396, 806.501])
    book = np.array([82.33, 86.86, 239.64, 287.25, 583.49, 806.89])
    np.testing.assert_allclose(found, ross_48, rtol=2e-5)
    np.testing.assert_allclose(found, book, rtol=7e-4)


def test_anisotropic_critical_speeds_split_and_are_roots_of_the_doubled_delta():
    # Each forward critical speed of the isotropic rotor (k = 1 MN/m) splits in two
    # when kzz drops to 0.8 MN/m, and the synchronous roots lie between those of the
    # isotropic rotors with k = 0.8 and 1 MN/m. Each is a root of Delta(Omega, Omega)
    # to the refinement's tolerance (a sign change within 1e-9 relative).
    rotor = _friswell(kyy=1e6, kzz=0.8e6)
    critical = rb.critical_speeds(rotor, count=2)
    soft = rb.critical_speeds(_friswell(k=0.8e6), count=2)
    stiff = rb.critical_speeds(_friswell(k=1e6), count=2)
    every = np.sort(np.concatenate([critical.forward, critical.backward]))
    assert every[0] >= min(soft.forward[0], soft.backward[0]) * (1 - 1e-9)
    assert every[1] <= max(stiff.forward[0], stiff.backward[0]) * (1 + 1e-9)
    lay = rb.layout(rotor)
    for speed in every:
        values = rb.characteristic(lay, [speed * (1 - 1e-9), speed * (1 + 1e-9)], speed).value
        assert values[0].real * values[1].real <= 0


def _all_modes(whirl) -> np.ndarray:
    """Every mode's damped natural frequency (rad/s), ascending."""
    sets = (whirl.forward, whirl.backward, whirl.mixed, whirl.planar)
    return np.sort(np.concatenate([s.frequency for s in sets]))


def test_friswell_5_9_3_whirl_at_4000_rpm():
    # kyy = 1 MN/m, kzz = 0.2 MN/m; the book's six-element values (Hz). Our finite-
    # element model on the book's mesh reproduces them to the printed rounding
    # (tests/fem), so the difference to the exact answer here is the book's mesh
    # error: 6e-4 relative allows the mesh error of these modes (at most 5e-4 on the
    # 5.9.1 rotor's sixth) and the 4-digit rounding (6e-4 on 8.545).
    whirl = rb.whirl_frequencies(_friswell(kyy=1e6, kzz=0.2e6), SPIN_4000_RPM, count=4)
    found = _all_modes(whirl)[:6] / (2 * math.pi)
    book = np.array([8.545, 13.77, 22.35, 44.06, 78.76, 120.4])
    np.testing.assert_allclose(found, book, rtol=6e-4)
    assert whirl.root_count[0] == whirl.root_count[1]


@pytest.mark.parametrize(
    ("rpm", "book"),
    [
        (0.0, [11.663, 14.801, 33.970, 49.192, 97.944, 126.568]),
        (4000.0, [11.652, 14.788, 33.155, 49.686, 89.401, 133.721]),
    ],
)
def test_friswell_5_9_4_cross_coupled_supports(rpm, book):
    # kyy = kzz = 1 MN/m, kyz = kzy = 0.5 MN/m; the book's values come from 48
    # elements: mesh error below 1e-5, so 3e-5 covers it and the 5-digit rounding
    # (4e-5 on 11.663 is half a unit: use 5e-5).
    whirl = rb.whirl_frequencies(
        _friswell(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6), rpm * math.pi / 30, count=6
    )
    found = _all_modes(whirl)[:6] / (2 * math.pi)
    np.testing.assert_allclose(found, book, rtol=5e-5)


def test_zero_spin_decouples_into_two_isotropic_rotors_and_principal_axes_do_not_matter():
    # At zero spin with kyz = kzy = 0 the y and z planes are independent: the modes are
    # those of the isotropic rotors with k = kyy and k = kzz (round-off of two root
    # searches: 1e-9). Rotating the supports' principal axes by 45 degrees
    # (kyy = kzz = 1 MN/m, kyz = kzy = 0.5 MN/m, principal 1.5 and 0.5 MN/m) changes
    # nothing either.
    split = rb.whirl_frequencies(_friswell(kyy=1.5e6, kzz=0.5e6), 0.0, count=6)
    rotated = rb.whirl_frequencies(_friswell(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6), 0.0, count=6)
    stiff = rb.whirl_frequencies(_friswell(k=1.5e6), 0.0, count=3).forward.frequency
    soft = rb.whirl_frequencies(_friswell(k=0.5e6), 0.0, count=3).forward.frequency
    union = np.sort(np.concatenate([stiff, soft]))
    assert split.planar.eigenvalue.size == 6  # at zero spin every orbit is a line
    np.testing.assert_allclose(_all_modes(split)[:6], union, rtol=1e-9)
    np.testing.assert_allclose(_all_modes(rotated)[:6], union, rtol=1e-9)


def test_whirl_modes_are_each_found_once_and_counted():
    # The doubled Delta has every mode twice (omega and -conj(omega)); the argument
    # principle counts both, the search reports each mode once.
    rotor = _friswell(kyy=1e6, kzz=0.6e6, kyz=1e5, kzy=1e5, cyy=400.0, czz=900.0)
    whirl = rb.whirl_frequencies(rotor, 300.0, count=3)
    found, counted = whirl.root_count
    assert found == counted > 0
    modes = _all_modes(whirl)
    assert np.all(np.diff(modes) > 1e-6 * modes[1:])
    # Each reported root is a root of the doubled Delta (|Delta| falls by 1e6 from a
    # point 1 % away).
    lay = rb.layout(rotor)
    for ws in (whirl.forward, whirl.backward, whirl.mixed, whirl.planar):
        for w in ws.eigenvalue:
            near = rb.characteristic(lay, [w, w * 1.01], 300.0).log_si.real
            assert near[0] < near[1] - math.log(1e6)


@pytest.mark.skipif(not compiled.available(), reason="numba not installed")
def test_mode_directions_from_the_compiled_response_are_the_null_vectors():
    # Reference: the numpy path (the assembled system's null vector by inverse iteration
    # or the SVD, and its orbits). The compiled path takes each mode as its response to
    # forces at every station, solved at the root: one step of inverse iteration, exact
    # to about 1 / condition (2e14 and more at these roots: 5e-15 and less),
    # so the directions are the same and the shares agree to 1e-9. A point that is no
    # root (a whirl frequency 1 % off) is not singular: it takes the numpy path, and
    # gives exactly the numpy path's numbers.
    rotor = _friswell(kyy=1e6, kzz=0.6e6, kyz=0.15e6, kzy=0.14e6, cyy=3000.0, czz=3900.0)
    lay = rb.layout(rotor)
    target = prepared(lay, "assembled")
    diagram = rb.campbell(rotor, np.linspace(0.0, 1000.0, 12), count=4)
    roots = diagram.eigenvalue.ravel()
    roots = np.where(roots.real < 0, -np.conj(roots), roots)
    spins = np.repeat(diagram.speed, diagram.eigenvalue.shape[1])
    reference = mode_directions(lay, roots, spins)
    compiled = mode_directions(lay, roots, spins, delta=target)
    assert set(reference[0]) >= {"forward", "backward"}
    assert np.array_equal(compiled[0], reference[0])
    np.testing.assert_allclose(compiled[1], reference[1], rtol=0, atol=1e-9)
    off = 1.01 * roots[:5]
    np.testing.assert_array_equal(
        mode_directions(lay, off, spins[:5], delta=target)[1],
        mode_directions(lay, off, spins[:5])[1],
    )
