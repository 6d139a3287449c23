"""Whirl frequencies, Campbell diagram and mode shapes."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.campbell import campbell
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.modes import critical_mode_shapes, mode_shape
from rotorbeam.analysis.response import station_positions
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.fem import fe_model, whirl_eigenvalues

from conftest import EXAMPLES, uniform_shaft
from reference import simply_supported_whirl

MATERIAL = rb.Material.from_constants(E=211e9, nu=0.3, rho=7810.0)
RPM = math.pi / 30


@pytest.mark.parametrize("beam", ["timoshenko", "rayleigh"])
@pytest.mark.parametrize("spin", [0.0, 1000.0, 5000.0])
def test_simply_supported_whirl_matches_closed_form(beam, spin):
    # closed_forms.md: the worked instance (L = 1 m, d = 50 mm), modes 1-3, forward
    # and backward. Tolerance 1e-9 relative (roots refined to ~1e-13 on Delta).
    rotor = uniform_shaft(material=MATERIAL, beam=beam)
    segment = rotor.segments[0]
    whirl = whirl_frequencies(rotor, spin, count=3)
    expected = [
        simply_supported_whirl(
            n,
            spin,
            length=1.0,
            E=MATERIAL.E,
            G=MATERIAL.G,
            rho=MATERIAL.rho,
            area=segment.area,
            inertia=segment.inertia,
            shear_coefficient=segment.kappa if beam == "timoshenko" else None,
        )
        for n in (1, 2, 3)
    ]
    np.testing.assert_allclose(whirl.forward.frequency, [e[0] for e in expected], rtol=1e-9)
    np.testing.assert_allclose(whirl.backward.frequency, [e[1] for e in expected], rtol=1e-9)
    np.testing.assert_allclose(whirl.forward.log_dec, 0.0, atol=1e-9)
    assert whirl.root_count[0] == whirl.root_count[1]


FRISWELL = {
    "friswell_5_9_1": {
        0: [86.66, 86.66, 274.31, 274.31, 716.79, 716.79],
        4000: [85.39, 87.80, 251.78, 294.71, 600.18, 827.08],
    },
    "friswell_5_9_9": {
        0: [90.14, 90.14, 630.73, 630.73, 830.43, 830.43],
        4000: [76.19, 103.91, 565.99, 634.23, 647.75, 1174.2],
    },
}


@pytest.mark.parametrize("name", sorted(FRISWELL))
@pytest.mark.parametrize("rpm", [0, 4000])
def test_friswell_examples_converged_fe_approaches_exact(name, rpm):
    # Friswell et al. 2010, examples 5.9.1 and 5.9.9 (friswell_examples.md). The book's
    # six-element values differ from the exact answer by up to 0.05 %: asserted to
    # 6e-4 relative. A converged FE model approaches ours as 1/h^2 (Timoshenko): the
    # error shrinks by about 4 per mesh doubling and is below 1e-5 on 32 elements/field.
    rotor = rb.load_model(EXAMPLES / f"{name}.toml")
    spin = rpm * RPM
    whirl = whirl_frequencies(rotor, spin, count=3)
    ours = np.sort(np.concatenate([whirl.forward.frequency, whirl.backward.frequency]))
    np.testing.assert_allclose(ours, FRISWELL[name][rpm], rtol=6e-4)
    errors = []
    for elements in (4, 8, 16, 32):
        fe = whirl_eigenvalues(fe_model(rotor, elements_per_field=elements), spin)
        frequencies = np.sort(fe.frequency[~fe.overdamped])[:6]
        errors.append(np.abs(frequencies - ours) / ours)
    errors = np.array(errors)
    assert np.all(errors[1:] < errors[:-1] / 2.5)
    assert errors[-1].max() < 1e-5


def test_friswell_damped_example_against_fe():
    # 5.9.5: damped frequencies and log decrements. ROSS 3.1 (six elements) gives log
    # decrements 0.298, 0.337, 1.765, 1.556, 3.862, 6.315 at 4000 rpm; a 32-element
    # FE model converges to ours to 1e-4 (log dec) and 1e-5 (frequency).
    rotor = rb.load_model(EXAMPLES / "friswell_5_9_5.toml")
    spin = 4000 * RPM
    whirl = whirl_frequencies(rotor, spin, count=3)
    fe = whirl_eigenvalues(fe_model(rotor, elements_per_field=32), spin)
    fe_forward = fe.forward()
    fe_backward = fe.backward()
    np.testing.assert_allclose(whirl.forward.frequency, fe_forward.frequency[:3], rtol=1e-5)
    np.testing.assert_allclose(whirl.backward.frequency, fe_backward.frequency[:3], rtol=1e-5)
    np.testing.assert_allclose(whirl.forward.log_dec, fe_forward.log_dec[:3], rtol=1e-4)
    np.testing.assert_allclose(whirl.backward.log_dec, fe_backward.log_dec[:3], rtol=1e-4)
    ross = {"backward": [0.298, 1.765, 3.862], "forward": [0.337, 1.556, 6.315]}
    np.testing.assert_allclose(whirl.backward.log_dec, ross["backward"], rtol=0.02)
    np.testing.assert_allclose(whirl.forward.log_dec, ross["forward"], rtol=0.02)


def test_forward_and_backward_coincide_at_zero_spin(paper_rotor):
    whirl = whirl_frequencies(paper_rotor, 0.0, count=4)
    np.testing.assert_allclose(
        whirl.forward.eigenvalue.real, -whirl.backward.eigenvalue.real, rtol=1e-11
    )
    np.testing.assert_allclose(
        whirl.forward.eigenvalue.imag, whirl.backward.eigenvalue.imag, rtol=1e-9
    )


def test_overdamped_roots_are_reported_as_such(paper_rotor):
    # The k = 1e8, c = 1e4 bearings give two non-oscillating roots near s = -k/c.
    whirl = whirl_frequencies(paper_rotor, 0.0, count=4)
    assert np.all(whirl.overdamped_decay_rate < 0)
    assert np.all(whirl.forward.damping_ratio < 0.99)


def test_campbell_branches_and_crossings():
    # The two lower forward branches rise and backward ones fall with spin (gyroscopic
    # stiffening; the third pair is heavily damped, zeta ~ 0.6, and need not); the
    # branches' crossings with the 1X line are the critical speeds (1e-10).
    rotor = rb.load_model(EXAMPLES / "friswell_5_9_5.toml")
    speeds = np.linspace(0.0, 800.0, 17)
    diagram = campbell(rotor, speeds, count=3)
    assert diagram.direction == ("forward",) * 3 + ("backward",) * 3
    frequency = diagram.frequency
    assert np.all(np.diff(frequency[:, :2], axis=0) > 0)
    assert np.all(np.diff(frequency[:, 3:5], axis=0) < 0)
    np.testing.assert_allclose(frequency[0, :3], frequency[0, 3:], rtol=1e-10)
    # Each branch stays the same whirl root: compare with whirl_frequencies at each speed.
    for k in (4, 12, 16):
        whirl = whirl_frequencies(rotor, speeds[k], count=3, check=False)
        np.testing.assert_allclose(frequency[k, :3], whirl.forward.frequency, rtol=1e-10)
        np.testing.assert_allclose(frequency[k, 3:], whirl.backward.frequency, rtol=1e-10)
    critical = critical_speeds(rotor, max_speed=800.0)
    forward = sorted(c.speed for c in diagram.crossings if c.direction == "forward")
    backward = sorted(c.speed for c in diagram.crossings if c.direction == "backward")
    np.testing.assert_allclose(forward, critical.forward, rtol=1e-10)
    np.testing.assert_allclose(backward, critical.backward, rtol=1e-10)
    decs = [c.log_dec for c in diagram.crossings if c.direction == "forward"]
    np.testing.assert_allclose(decs, critical.forward_log_dec, rtol=1e-8)


def test_mode_shape_satisfies_every_station_rule(paper_rotor):
    # At a damped critical speed the mode shape is a free solution: W and Psi are
    # continuous, Q and M jump by the station rule without any force, and the ends are
    # free. Tolerance 1e-10 relative to the largest Q and M of the shape.
    lay = rb.layout(paper_rotor)
    terms = lay.support_terms(np.zeros(1))
    for shape in critical_mode_shapes(paper_rotor, count=2):
        omega, spin = shape.eigenvalue, shape.speed
        for j in range(1, lay.n_stations - 1):
            left = np.flatnonzero(np.isclose(shape.x, lay.x[j]) & (shape.side == -1))[0]
            right = np.flatnonzero(np.isclose(shape.x, lay.x[j]) & (shape.side == 1))[0]
            kd = complex(terms.direct(omega)[0, j]) - omega**2 * lay.mass[j]
            jd = lay.Jd[j] * omega**2 - lay.Jp[j] * spin * omega
            for name in ("W", "Psi"):
                values = getattr(shape, name)
                assert abs(values[right] - values[left]) <= 1e-10 * np.abs(values).max()
            dq = shape.Q[right] - shape.Q[left] - kd * shape.W[left]
            dm = shape.M[right] - shape.M[left] + jd * shape.Psi[left]
            assert abs(dq) <= 1e-10 * np.abs(shape.Q).max()
            assert abs(dm) <= 1e-10 * np.abs(shape.M).max()
        # Left end: Q+ = kd W, M+ = -jd Psi; right end: Q- = -kd W, M- = jd Psi.
        for j, index, sign in ((0, 0, 1), (lay.n_stations - 1, -1, -1)):
            kd = complex(terms.direct(omega)[0, j]) - omega**2 * lay.mass[j]
            jd = lay.Jd[j] * omega**2 - lay.Jp[j] * spin * omega
            assert abs(shape.Q[index] - sign * kd * shape.W[index]) <= 1e-10 * np.abs(shape.Q).max()
            assert (
                abs(shape.M[index] + sign * jd * shape.Psi[index]) <= 1e-10 * np.abs(shape.M).max()
            )
        assert shape.residual < 1e-12
        assert np.abs(shape.W).max() == pytest.approx(1.0)


def test_natanson_and_svd_give_the_same_shape(paper_rotor):
    # The paper's algebraic complements and the SVD null vector: the same shape to the
    # chain's accuracy on this rotor (its condition number reaches ~1e7): 1e-7.
    svd = critical_mode_shapes(paper_rotor, count=3)
    natanson = critical_mode_shapes(paper_rotor, count=3, method="natanson")
    for a, b in zip(svd, natanson, strict=True):
        assert np.abs(a.W - b.W).max() < 1e-7


def test_first_forward_and_backward_modes_look_alike(paper_rotor):
    # The paper (section 4): the first backward mode closely resembles the first
    # forward one; higher ones separate.
    shapes = critical_mode_shapes(paper_rotor, count=2)
    forward = [s for s in shapes if s.direction == "forward"]
    backward = [s for s in shapes if s.direction == "backward"]
    first = np.abs(np.abs(forward[0].W) - np.abs(backward[0].W)).max()
    second = np.abs(np.abs(forward[1].W) - np.abs(backward[1].W)).max()
    assert first < 0.1 and first < second


def test_mode_shape_positions_include_station_sides(paper_rotor):
    shape = mode_shape(paper_rotor, 440.3 + 0.16j, 440.3)
    x, _ = station_positions(rb.layout(paper_rotor))
    assert set(np.round(x, 12)) <= set(np.round(shape.x, 12))


def test_campbell_on_anisotropic_supports_never_follows_another_branch_s_mirror():
    # The doubled Delta has every mode as a mirror pair (omega, -conj(omega)) and the
    # diagram follows one of each: a branch that stepped onto another's mirror would
    # show that mode twice and lose its own (it did, at 2 speeds of this grid, before
    # the mirrors counted as neighbours). Distinct modes differ by 4 % here at the
    # least; a branch on a mirror differs by round-off: 1e-6 separates the two.
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # outside the bearing tables
        roots = campbell(rotor, np.linspace(0.0, 6000.0, 50), count=4).eigenvalue
    mirror_gap = np.abs(roots[:, :, None] + np.conj(roots)[:, None, :])
    same_gap = np.abs(roots[:, :, None] - roots[:, None, :])
    branches = np.arange(roots.shape[1])
    for gap in (mirror_gap, same_gap):
        gap[:, branches, branches] = np.inf
        assert np.nanmin(gap / np.abs(roots)[:, :, None]) > 1e-6


def test_campbell_crossing_on_a_grid_speed_is_kept():
    # A grid speed that is a critical speed to round-off gives a gap |Re omega| - Omega of
    # exactly 0 there, with no sign change between neighbours: it is still a crossing.
    rotor = rb.load_model(EXAMPLES / "friswell_5_9_9.toml")
    critical = critical_speeds(rotor, count=3)
    top = 1.25 * critical.forward[-1]
    diagram = campbell(rotor, np.linspace(0.0, top, 41), count=3)  # 0.8 top is F3
    forward = sorted(c.speed for c in diagram.crossings if c.direction == "forward")
    np.testing.assert_allclose(forward, critical.forward, rtol=1e-10)


def test_a_root_no_seed_leads_to_is_found_where_the_count_says_it_is():
    # Issue 12's case: a uniform pinned-pinned Timoshenko steel shaft (1.5 m, d = 0.15 m)
    # at 20000 rad/s. Two finite-element seeds fail and the 13th backward bending root,
    # 66882.85 rad/s (the closed-form quartic of a pinned-pinned shaft and a sign scan of
    # Delta agree; 7 printed digits: 1e-7), was missed while the count agreed. The
    # count now samples its boundary finer than the nearest root, and a part of the
    # rectangle whose count exceeds its known roots is searched until the count closes.
    steel = rb.Material.from_constants(E=210e9, nu=0.3, rho=7850)
    rotor = rb.Rotor(
        segments=[rb.Segment(1.5, 0.15, steel)],
        bearings=[rb.Bearing(0.0, math.inf), rb.Bearing(1.5, math.inf)],
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        whirl = rb.whirl_frequencies(rotor, 20000.0, count=16)
    assert any("found by searching" in str(w.message) for w in caught)
    assert not any("may be missing" in str(w.message) for w in caught)
    found, counted = whirl.root_count
    assert found == counted
    assert np.min(np.abs(whirl.backward.frequency - 66882.85)) < 1e-7 * 66882.85


def test_whirl_count_sees_two_roots_near_the_bottom_edge(paper_rotor):
    # Issue 12: at 242848 rad/s the paper rotor's backward roots at -52.6 and -40.5
    # rad/s lie 4.6 rad/s above the counting rectangle's bottom edge and 12 rad/s
    # apart; the count's samples there were 55 rad/s apart and it counted 10 of the 11
    # verified roots. The counts are integers: found must equal counted, exactly.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        whirl = rb.whirl_frequencies(paper_rotor, 242848.0, count=4)
    assert not any("argument principle" in str(w.message) for w in caught)
    assert whirl.root_count == (11, 11)


def test_whirl_count_sees_a_dropped_root_next_to_a_known_one(paper_rotor, monkeypatch):
    # The count divides the roots found out of Delta for its sampling; a root the
    # search missed must still be counted. At 242848 rad/s the two backward roots at
    # -52.6 and -40.5 rad/s (12 rad/s apart, 4.6 rad/s above the bottom edge) are the
    # hardest place: the search is made to lose the one at -40.5, and the count alone
    # must say one root is missing and the search of its part of the rectangle must
    # bring it back (found equals counted, exactly: the counts are integers).
    import rotorbeam.analysis.whirl as whirl_module

    real = whirl_module.refine_whirl
    dropped = []

    def loses_one(lay, spin, seeds, *, solver="assembled"):
        roots, converged = real(lay, spin, seeds, solver=solver)
        if not dropped:
            lost = np.flatnonzero(np.abs(roots - (-40.5)) < 1.0)
            assert lost.size == 1
            dropped.append(roots[lost[0]])
            roots, converged = np.delete(roots, lost), np.delete(converged, lost)
        return roots, converged

    counts = []
    real_count = whirl_module._count

    def recording(lay, spin, roots, sets, solver):
        out = real_count(lay, spin, roots, sets, solver)
        counts.append(out[1])
        return out

    monkeypatch.setattr(whirl_module, "refine_whirl", loses_one)
    monkeypatch.setattr(whirl_module, "_count", recording)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        whirl = whirl_module.whirl_frequencies(paper_rotor, 242848.0, count=4)
    assert counts == [1, 0]
    assert any("found by searching" in str(w.message) for w in caught)
    assert whirl.root_count == (11, 11)
    assert np.min(np.abs(whirl.backward.eigenvalue - dropped[0])) < 1e-8 * abs(dropped[0])


def test_a_seed_that_does_not_converge_is_named_with_the_range(paper_rotor, monkeypatch):
    # Issue 12: a root search that cannot converge says which root and which range.
    # Newton's method is made to fail from the first seed (the real refinement
    # converges from every seed of this rotor): the note names that seed's omega and
    # the range searched, and the count still closes (the seed's root is recovered
    # by searching where the argument principle counts it).
    import rotorbeam.analysis.whirl as whirl_module

    real = whirl_module.refine_whirl
    failed = []

    def first_seed_fails(lay, spin, seeds, *, solver="assembled"):
        roots, converged = real(lay, spin, seeds, solver=solver)
        if not failed:
            failed.append(seeds[0])
            converged = converged.copy()
            converged[0] = False
        return roots, converged

    monkeypatch.setattr(whirl_module, "refine_whirl", first_seed_fails)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        whirl = whirl_module.whirl_frequencies(paper_rotor, 1000.0, count=4)
    notes = [str(w.message) for w in caught if "did not converge" in str(w.message)]
    assert len(notes) == 1
    seed = failed[0]
    assert f"seed(s) omega = {seed.real:.6g}{seed.imag:+.4g}j" in notes[0]
    assert "|Re omega| <= " in notes[0]
    assert whirl.root_count[0] == whirl.root_count[1]


def test_the_highest_anisotropic_branch_does_not_step_onto_the_next_mode_up():
    # The paper rotor (c = 2000 N s/m) on anisotropic cross-coupled bearings, 8 branches:
    # no branch bounds the highest one from above, and on the grid of step 4000/49 rad/s
    # it stepped, for one speed (1551 rad/s), from its mode (3050+32j rad/s) onto the
    # next one up (3124+7j), which no branch follows. An exact answer does not depend on
    # the grid: the same speeds on a grid four times finer give the same roots (1e-8:
    # Newton's tolerance is 1e-11; another mode differs by a few per cent).
    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    factors = {"kyy": 1.0, "kzz": 0.6, "kyz": 0.15, "kzy": 0.14, "cyy": 1.0, "czz": 1.3}
    bearings = tuple(
        rb.Bearing(b.x, **{k: f * (b.k if k[0] == "k" else b.c) for k, f in factors.items()})
        for b in rotor.bearings
    )
    rotor = dataclasses.replace(rotor, bearings=bearings)
    step = 4000.0 / 49
    coarse = campbell(rotor, step * np.arange(14, 25), count=4).eigenvalue
    fine = campbell(rotor, step * np.arange(14, 24.01, 0.25), count=4).eigenvalue[::4]
    np.testing.assert_allclose(coarse, fine, rtol=1e-8)


def test_campbell_follows_the_paper_rotor_s_veering_branches_on_a_coarse_grid(paper_rotor):
    # The paper rotor's third and fourth backward branches veer near 2080 rad/s (they
    # pass 10 rad/s apart and trade their damping: Im omega 11 -> 7 and 6 -> 10 rad/s),
    # which a step of 4000/49 rad/s crosses in sub-steps, and the highest forward one
    # bends (its step falls from 57 to 10 rad/s per step), which a long block predicts
    # badly. An exact answer does not depend on the grid: every root on the 50-speed
    # grid is the one on a grid four times finer (1e-10; Newton's tolerance is 1e-11,
    # and a swapped branch differs by 1e-2).
    coarse = campbell(paper_rotor, np.linspace(0.0, 4000.0, 50), count=4).eigenvalue
    fine = campbell(paper_rotor, np.linspace(0.0, 4000.0, 197), count=4).eigenvalue[::4]
    np.testing.assert_allclose(coarse, fine, rtol=1e-10)
    assert abs(coarse[26, 6].imag - coarse[24, 6].imag) > 4  # the veering is in the range


def test_campbell_notes_each_warning_once():
    # The journal-bearing compressor's tabulated bearings are used past their table at
    # both ends of the speed range: every evaluation of Delta there raises the same
    # note, which the diagram must list once (it listed 54 notes, 4 of them distinct).
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        diagram = campbell(rotor, np.linspace(0.0, 3000.0, 12), count=2)
    assert any("coefficient table" in note for note in diagram.warnings)
    assert len(diagram.warnings) == len(set(diagram.warnings))


def test_a_double_root_is_listed_once_with_its_multiplicity():
    # At zero spin, supports K = [[k, 0.1 k], [0, k]] (cross-coupling that makes the two
    # stiffness eigenvalues coincide, with one eigenvector) give each natural frequency
    # of the rotor in y and in z: a double root of Delta, an exceptional point. Its
    # frequencies are those of the same rotor on isotropic k (the z equations do not
    # see the coupling): the independent reference. At a double root Newton converges
    # only linearly and stops where Delta's round-off hides the root: about the square
    # root of its 1e-11 tolerance at worst (3e-6); measured 1.9e-9. Tolerance 1e-6.
    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")

    def on(factor):
        bearings = tuple(
            rb.Bearing(b.x, kyy=b.k, kzz=b.k, kyz=factor * b.k, kzy=0.0, cyy=0.0, czz=0.0)
            for b in rotor.bearings
        )
        return dataclasses.replace(rotor, bearings=bearings)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        coupled = whirl_frequencies(on(0.1), 0.0, count=2)
    texts = [str(w.message) for w in caught]
    assert not any("a root may be missing" in t for t in texts), texts
    (note,) = [t for t in texts if "double root" in t]
    assert note.count("(multiplicity 2)") == 2
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plain = whirl_frequencies(on(0.0), 0.0, count=2)

    def frequencies(result):
        sets = (result.forward, result.backward, result.mixed, result.planar)
        return np.unique(np.round(np.concatenate([s.frequency for s in sets]), 6))

    # The isotropic rotor lists each frequency forward and backward; the coupled one
    # once (planar, a double root): the same frequencies.
    np.testing.assert_allclose(frequencies(coupled), frequencies(plain), rtol=1e-6)
