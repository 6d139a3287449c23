"""Stations go at every segment end and item; items at one position add up."""

from __future__ import annotations

import numpy as np
import pytest

import rotorbeam as rb

from conftest import steel


def rotor(**changes) -> rb.Rotor:
    material = steel()
    options = dict(
        segments=[
            rb.Segment(0.1, 0.02, material),
            rb.Segment(0.1, 0.02, material),
            rb.Segment(0.4, 0.04, material),
        ],
        disks=[rb.Disk(0.25, 2.0, 0.01, 0.02, 1e-6), rb.Disk(0.25, 1.0, 0.0, 0.0)],
        bearings=[rb.Bearing(0.0, 1e7, 10.0), rb.Bearing(0.6, 1e7), rb.Bearing(0.6, 2e7, 5.0)],
    )
    options.update(changes)
    return rb.Rotor(**options)


def test_stations_at_segment_ends_and_items():
    lay = rb.layout(rotor())
    np.testing.assert_allclose(lay.x, [0.0, 0.1, 0.2, 0.25, 0.6], rtol=0, atol=1e-15)
    assert lay.n_fields == 4
    np.testing.assert_allclose(lay.length, [0.1, 0.1, 0.05, 0.35], rtol=1e-14)
    assert list(lay.segment) == [0, 1, 2, 2]
    assert lay.segment_ends == (True, True, True, False, True)


def test_items_at_one_position_add_up():
    lay = rb.layout(rotor())
    assert lay.mass[3] == 3.0 and lay.Jd[3] == 0.01 and lay.Jp[3] == 0.02
    terms = lay.support_terms(np.zeros(1))
    assert terms.kd[0, 4] == 3e7 and terms.cd[0, 4] == 5.0 and terms.kc[0, 4] == 0
    assert lay.disks[3] == (0, 1) and lay.bearings[4] == (1, 2)
    assert lay.unbalance[3] == pytest.approx(2e-6)


def test_rounding_of_cumulative_lengths_is_one_station():
    # 0.1 + 0.1 + 0.4 = 0.6000000000000001 in floating point; a bearing at 0.6 is that station.
    lay = rb.layout(rotor())
    assert lay.n_stations == 5
    assert lay.bearings[-1] == (1, 2)


def test_layout_arrays_are_read_only():
    lay = rb.layout(rotor())
    with pytest.raises(ValueError):
        lay.length[0] = 1.0


def test_fixed_support_terms_are_kept_read_only_and_scaled_layouts_get_their_own():
    # Supports that do not depend on the spin speed: one set of terms for every spin,
    # equal to a fresh sum of the bearings, read-only (shared by every later call); a
    # layout with scaled damping (with_nonconservative) has its own, scaled.
    lay = rb.layout(rotor())
    first = lay.support_terms(np.zeros(1))
    again = lay.support_terms(np.array([10.0, 500.0]))
    fresh = rb.supports.support_terms(lay.supports, lay.n_stations, np.zeros(1))
    assert again is first
    np.testing.assert_array_equal(first.cd, fresh.cd)
    with pytest.raises(ValueError):
        first.kd[0, 0] = 1.0
    half = lay.with_nonconservative(0.5).support_terms(np.zeros(1))
    np.testing.assert_array_equal(half.cd, 0.5 * fresh.cd)
    np.testing.assert_array_equal(half.kd, fresh.kd)


def test_bare_stations():
    material = steel()
    lay = rb.layout(
        rotor(
            segments=[rb.Segment(0.3, 0.03, material), rb.Segment(0.3, 0.03, material)],
            disks=[],
        )
    )
    # x = 0.3 joins two identical segments and carries nothing: nothing jumps there.
    assert list(lay.bare) == [False, True, False]


def test_beam_options_reach_the_fields():
    base = rotor()
    lay = rb.layout(base)
    assert np.all(np.isfinite(lay.shear_stiffness))
    np.testing.assert_array_equal(lay.polar, 2 * lay.inertia)
    rayleigh = rb.layout(base.with_options(beam="rayleigh", shaft_gyroscopic=False))
    assert np.all(np.isinf(rayleigh.shear_stiffness))
    assert np.all(rayleigh.polar == 0) and np.all(rayleigh.rotary == rayleigh.inertia)
    euler = rb.layout(base.with_options(beam="euler-bernoulli"))
    assert np.all(euler.rotary == 0) and np.all(np.isinf(euler.shear_stiffness))


def test_rotor_is_not_changed_by_options():
    base = rotor()
    other = base.with_options(shaft_gyroscopic=False)
    assert base.shaft_gyroscopic and not other.shaft_gyroscopic
    assert base.without_damping().bearings[0].c == 0.0 and base.bearings[0].c == 10.0
