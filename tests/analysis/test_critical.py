"""Critical speeds: closed forms, completeness on close roots and long rotors, damping."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.characteristic import characteristic
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.fem import fe_model, synchronous_critical_speeds
from rotorbeam.solvers import solve

from conftest import steel, uniform_shaft
from reference import simply_supported_whirl

MATERIAL = rb.Material.from_constants(E=211e9, nu=0.3, rho=7810.0)


@pytest.mark.parametrize("beam", ["timoshenko", "rayleigh"])
@pytest.mark.parametrize("gyroscopic", [True, False])
def test_simply_supported_critical_speeds_match_closed_form(beam, gyroscopic):
    # Pinned-pinned uniform shaft: the closed forms with Omega = +-omega, modes 1-4.
    # Tolerance 1e-10 relative: the roots are refined to a few ulps on Delta, and the
    # closed-form quartic's own roots are good to ~1e-14.
    rotor = uniform_shaft(material=MATERIAL, beam=beam, shaft_gyroscopic=gyroscopic)
    segment = rotor.segments[0]
    result = critical_speeds(rotor, count=4)
    assert result.method == "undamped"
    for direction in ("forward", "backward"):
        expected = [
            simply_supported_whirl(
                n,
                0.0,
                length=1.0,
                E=MATERIAL.E,
                G=MATERIAL.G,
                rho=MATERIAL.rho,
                area=segment.area,
                inertia=segment.inertia,
                shear_coefficient=segment.kappa if beam == "timoshenko" else None,
                gyroscopic=gyroscopic,
                synchronous=direction,
            )[0 if direction == "forward" else 1]
            for n in range(1, 5)
        ]
        np.testing.assert_allclose(result.direction(direction), expected, rtol=1e-10)
    assert result.root_count == {"forward": (4, 4), "backward": (4, 4)} or all(
        found == expected for found, expected in result.root_count.values()
    )


def test_closed_form_worked_instance():
    # closed_forms.md's worked instance, to check the test's closed form itself.
    segment = rb.Segment(1.0, 0.05, MATERIAL, shear_coefficient=0.75)
    args = dict(
        length=1.0, E=211e9, G=MATERIAL.G, rho=7810.0, area=segment.area, inertia=segment.inertia
    )
    assert simply_supported_whirl(1, 0.0, shear_coefficient=None, **args)[0] == pytest.approx(
        640.753, abs=5e-4
    )
    f, b = simply_supported_whirl(1, 5000.0, shear_coefficient=0.75, **args)
    assert (f, b) == pytest.approx((646.714, 631.480), abs=5e-4)
    f, b = simply_supported_whirl(2, 1000.0, shear_coefficient=0.75, **args)
    assert (f, b) == pytest.approx((2536.410, 2524.651), abs=5e-4)


def two_span_rotor(mismatch: float) -> rb.Rotor:
    """Two spans on three rigid supports; the second longer by ``mismatch`` (relative).

    Identical spans have pairs of equal critical speeds (one span's mode with the
    other at rest cannot happen because the slope is continuous over the middle
    support, so the pair splits by a tiny amount): nearly coincident roots.
    """
    material = steel()
    length = 0.6
    segments = (
        rb.Segment(length, 0.04, material, shear_coefficient=0.8),
        rb.Segment(length * (1 + mismatch), 0.04, material, shear_coefficient=0.8),
    )
    total = length * (2 + mismatch)
    disks = (rb.Disk(0.3, 5.0, 0.01, 0.02), rb.Disk(length + 0.3 * (1 + mismatch), 5.0, 0.01, 0.02))
    bearings = (
        rb.Bearing(0.0, math.inf),
        rb.Bearing(length, math.inf),
        rb.Bearing(total, math.inf),
    )
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)


@pytest.mark.parametrize("mismatch", [1e-2, 1e-3, 1e-5])
def test_nearly_coincident_roots_are_all_found(mismatch):
    # Every root of the lowest six must be found, however close its partner. The
    # pairs split by about the mismatch; each root must be a sign change of Delta
    # (checked on both sides at 1e-12 relative) and match a converged FE model.
    rotor = two_span_rotor(mismatch)
    result = critical_speeds(rotor, count=6)
    fine = synchronous_critical_speeds(fe_model(rotor, elements_per_field=64), direction="forward")
    np.testing.assert_allclose(result.forward, fine[:6], rtol=2e-4)
    lay = rb.layout(rotor)
    for root in result.forward:
        side = characteristic(
            lay, [root * (1 - 1e-12), root * (1 + 1e-12)], [root * (1 - 1e-12), root * (1 + 1e-12)]
        ).value.real
        assert side[0] * side[1] < 0
    gaps = np.diff(result.forward)
    assert gaps.min() > 0
    assert result.root_count["forward"][0] == result.root_count["forward"][1]


def long_rotor() -> rb.Rotor:
    """36 segments over 9 m, 5 disks, 4 bearings: a long shafting line."""
    material = steel()
    segments = [
        rb.Segment(0.25, 0.06 + 0.01 * (i % 4 == 0), material, shear_coefficient=0.85)
        for i in range(36)
    ]
    disks = [rb.Disk(x, 30.0, 0.2, 0.35, 1e-5) for x in (0.75, 2.5, 4.5, 6.25, 8.0)]
    bearings = [rb.Bearing(x, 2e8, 0.0) for x in (0.0, 3.0, 6.0, 9.0)]
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)


def test_long_rotor_assembled_finds_all_roots_chain_does_not():
    # The lowest 12 forward critical speeds of a 9 m rotor reach ~30 krad/s, where
    # exp(eps2 * 9 m) ~ 1e40: the chain's Delta is noise there and its sign changes
    # miss or invent roots; the assembled Delta finds all of them, and they agree
    # with finite-element models converging towards them (FE error falls ~4x per
    # mesh doubling, Timoshenko h^2).
    rotor = long_rotor()
    result = critical_speeds(rotor, count=12)
    exact = result.forward
    assert exact.size == 12
    coarse = synchronous_critical_speeds(fe_model(rotor, elements_per_field=4))[:12]
    fine = synchronous_critical_speeds(fe_model(rotor, elements_per_field=16))[:12]
    coarse_error = np.abs(coarse - exact) / exact
    fine_error = np.abs(fine - exact) / exact
    assert np.all(fine_error < coarse_error / 4)
    assert fine_error.max() < 1e-4
    # The chain's Delta on a grid fine enough to resolve every root (8 samples per gap).
    lay = rb.layout(rotor)
    grid = np.linspace(0.5 * exact[0], 1.02 * exact[-1], 8 * 12 * 10)
    with np.errstate(all="ignore"):
        chain = characteristic(lay, grid, grid, solver="chain")
    assembled = characteristic(lay, grid, grid)
    changes = np.count_nonzero(np.diff(np.sign(assembled.value.real)) != 0)
    chain_values = chain.value.real
    chain_changes = np.count_nonzero(np.diff(np.sign(chain_values)) != 0)
    assert changes == 12
    assert chain_changes != 12 or not np.all(np.isfinite(chain_values))
    with np.errstate(all="ignore"):
        condition = solve(lay, grid, grid, solver="chain").condition
    assert condition.max() > 1e20


def test_damping_switched_off_continuously(paper_rotor):
    # As the damping goes to zero the damped critical speeds tend to the undamped ones
    # (the shift is second order in the damping: a decade less damping, about 100x
    # less shift, asserted as > 30x) and the log decrements to zero (first order: 10x
    # per decade, to 5 %).
    undamped = critical_speeds(paper_rotor, count=3, method="undamped")
    previous_shift, previous_dec = None, None
    for factor in (1.0, 0.1, 0.01):
        damped = critical_speeds(paper_rotor.scaled_damping(factor), count=3)
        shift = np.abs(damped.forward - undamped.forward) / undamped.forward
        dec = damped.forward_log_dec
        if previous_shift is not None:
            assert np.all(shift < previous_shift / 30)  # ~100x per decade
            np.testing.assert_allclose(dec, previous_dec / 10, rtol=0.05)
        previous_shift, previous_dec = shift, dec
    assert previous_shift.max() < 1e-6


def test_damped_critical_speed_is_a_synchronous_whirl_root(paper_rotor):
    # At the damped critical speed Omega, omega = Omega + j eta is a root of
    # Delta(omega, Omega): |Delta| drops by many orders from nearby points.
    result = critical_speeds(paper_rotor, count=2)
    lay = rb.layout(paper_rotor)
    for speed, dec in zip(result.forward, result.forward_log_dec, strict=True):
        eta = dec * speed / (2 * np.pi)
        at = characteristic(lay, [speed + 1j * eta], [speed]).log_abs[0]
        near = characteristic(lay, [speed * (1 + 1e-6) + 1j * eta], [speed]).log_abs[0]
        assert at < near - np.log(1e4)


def test_paper_readings_are_close_to_each_other(paper_rotor):
    # The peak of the response at disk 1 and the minimum of |Delta| sit within a few
    # damping widths (2 zeta Omega) of the rigorous damped critical speed.
    rigorous = critical_speeds(paper_rotor, count=3)
    peak = critical_speeds(paper_rotor, count=3, method="peak")
    minimum = critical_speeds(paper_rotor, count=3, method="min-delta")
    width = rigorous.forward_log_dec / np.pi * rigorous.forward
    assert np.all(np.abs(peak.forward - rigorous.forward) < 3 * width)
    assert np.all(np.abs(minimum.forward - rigorous.forward) < 3 * width)


def test_max_speed_bounds_the_range(paper_rotor):
    undamped = paper_rotor.without_damping()
    result = critical_speeds(undamped, max_speed=1500.0)
    all_four = critical_speeds(undamped, count=4)
    np.testing.assert_allclose(result.forward, all_four.forward[all_four.forward <= 1500.0])
    np.testing.assert_allclose(result.backward, all_four.backward[all_four.backward <= 1500.0])


def test_chain_and_assembled_give_the_same_roots(paper_rotor):
    undamped = paper_rotor.without_damping()
    a = critical_speeds(undamped, count=4)
    c = critical_speeds(undamped, count=4, solver="chain")
    np.testing.assert_allclose(c.forward, a.forward, rtol=1e-9)
    np.testing.assert_allclose(c.backward, a.backward, rtol=1e-9)


def test_bad_options_are_rejected(paper_rotor):
    with pytest.raises(rb.RotorbeamError, match="count = 0"):
        critical_speeds(paper_rotor, count=0)
    with pytest.raises(rb.RotorbeamError, match="either count or max_speed"):
        critical_speeds(paper_rotor, count=2, max_speed=100.0)
    with pytest.raises(rb.RotorbeamError, match="method = 'exact'"):
        critical_speeds(paper_rotor, method="exact")


def test_roots_far_up_the_spectrum_are_searched_at_bounded_cost():
    # Issue 12: an Euler-Bernoulli shaft keeping its gyroscopic moment has a 9th forward
    # critical speed near 2.6e6 rad/s; its finite-element check grew to a model whose
    # eigen-solution took 88 s. The check is now capped (MAX_SEED_ELEMENTS) and says so.
    steel = rb.Material.from_constants(E=210e9, nu=0.3, rho=7850)
    rotor = rb.Rotor(
        segments=[rb.Segment(1.5, 0.15, steel)],
        bearings=[rb.Bearing(0.0, math.inf), rb.Bearing(1.5, math.inf)],
        beam="euler-bernoulli",
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        critical = rb.critical_speeds(rotor, count=9)
    assert any("limited to" in str(w.message) for w in caught)
    assert critical.backward.size == 9 and np.all(np.diff(critical.backward) > 0)


@pytest.mark.parametrize("count", [4, 8])
def test_one_finite_element_model_seeds_the_paper_rotor(paper_rotor, monkeypatch, count):
    # The coarse model that places the count-th root is made fine enough to be the
    # seeding model too (ROUGH_GROWTH, rough_element_lengths): one model is built, and
    # the elements of each field are no longer than that field's seeding bound
    # (seed_element_length) at the interval's reach.
    import rotorbeam.analysis.critical as module

    built, bounds = [], []
    original_model, original_bound = module.fe_model, module.seed_element_length

    def counted(*args, **kwargs):
        built.append(original_model(*args, **kwargs))
        return built[-1]

    def bound(*args):
        bounds.append(original_bound(*args)[0])
        return original_bound(*args)

    monkeypatch.setattr(module, "fe_model", counted)  # the name critical_speeds calls
    monkeypatch.setattr(module, "seed_element_length", bound)
    critical = module.critical_speeds(paper_rotor, count=count)
    assert len(built) == 1
    assert np.all(built[0].field_element_length <= bounds[0] * (1 + 1e-12))
    assert critical.forward.size == critical.backward.size == count


def test_seed_elements_follow_each_fields_wavenumber(paper_rotor):
    # Each field is meshed for its own waves: elements of 1 / (its largest wavenumber at
    # the reach), so the paper rotor's 40 mm fields get longer elements than its 20 mm
    # ones (bending wavenumbers go as d^-1/2: 0.7 of them), and a model built with them
    # resolves every field as the one-length model resolved the thinnest. Its critical
    # speeds (the seeds) are then within about 1e-3 of the exact ones (1.1e-3 here):
    # tolerance 3e-3, the widest seed offset of the search (SEED_OFFSETS), which is
    # what the seeds must be good for.
    from rotorbeam.analysis.critical import seed_element_length
    from rotorbeam.analysis.search import field_wavenumbers

    lay = rb.layout(paper_rotor.without_damping())
    reach = 20000.0
    longest, capped = seed_element_length(lay, paper_rotor.length, reach)
    assert not capped
    np.testing.assert_allclose(longest * field_wavenumbers(lay, reach), 1.0, rtol=1e-12)
    thin, thick = longest[lay.diameter == 0.02], longest[lay.diameter == 0.04]
    assert thick.min() > 1.3 * thin.max()
    model = fe_model(lay, elements_per_field=2, max_element_length=longest)
    assert np.all(model.field_element_length <= longest * (1 + 1e-12))
    exact = critical_speeds(paper_rotor.without_damping(), max_speed=reach / 1.5)
    seeds = synchronous_critical_speeds(model, direction="forward")
    for root in exact.forward:
        assert np.min(np.abs(seeds - root)) <= 3e-3 * root
