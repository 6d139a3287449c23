"""Support coefficients: the direct/conjugate split, speed tables and their use."""

from __future__ import annotations

import dataclasses
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.supports import bearing_matrices, split

EXAMPLES = Path(__file__).parents[1] / "examples"


def test_split_rebuilds_the_real_matrix():
    # K w_vec = Re/Im of (K_d w + K_c conj(w)) for any w: the split is exact (1e-15).
    rng = np.random.default_rng(3)
    matrix = rng.normal(size=(5, 2, 2))
    direct, conjugate = split(matrix)
    w = rng.normal(size=5) + 1j * rng.normal(size=5)
    complex_form = direct * w + conjugate * np.conj(w)
    real_form = np.einsum("nij,nj->ni", matrix, np.stack([w.real, w.imag], axis=-1))
    np.testing.assert_allclose(complex_form.real, real_form[:, 0], atol=1e-15)
    np.testing.assert_allclose(complex_form.imag, real_form[:, 1], atol=1e-15)


def _table_bearing(**extra):
    return rb.Bearing(
        0.0,
        speeds=[100.0, 200.0, 400.0],
        kyy=[1e7, 2e7, 4e7],
        kzz=[2e7, 2.5e7, 2.6e7],
        kyz=[1e6, 3e6, 2e6],
        kzy=-1e6,
        cyy=[1e3, 2e3, 3e3],
        **extra,
    )


def test_table_rows_are_used_exactly_and_the_interpolation_is_monotone():
    bearing = _table_bearing()
    speeds, table = bearing.table()
    np.testing.assert_array_equal(bearing_matrices(bearing, speeds), table)
    # PCHIP: between rows that rise, the curve rises; it never leaves the rows' range.
    fine = np.linspace(100.0, 400.0, 3001)
    kyy = bearing_matrices(bearing, fine)[:, 0, 0, 0]
    assert np.all(np.diff(kyy) >= 0)
    kyz = bearing_matrices(bearing, fine)[:, 0, 0, 1]
    assert kyz.max() <= 3e6 * (1 + 1e-12) and kyz.min() >= 1e6 * (1 - 1e-12)


def test_outside_the_table_the_end_rows_are_held_with_a_warning_naming_the_speeds():
    bearing = _table_bearing(name="NDE")
    _, table = bearing.table()
    with pytest.warns(rb.RotorbeamWarning, match=r"NDE: .*\(100 to 400 rad/s\)") as caught:
        held = bearing_matrices(bearing, np.array([0.0, 50.0, 1000.0]))
        bearing_matrices(bearing, np.array([2000.0]))
    np.testing.assert_array_equal(held[:2], table[[0, 0]])
    np.testing.assert_array_equal(held[2], table[-1])
    # Each says which speeds left the table; one analysis call merges its own into one
    # per bearing (tests/test_threads.py).
    assert [str(w.message) for w in caught] == [
        "NDE: spin speeds outside its coefficient table (100 to 400 rad/s) were used (0 to 50 "
        "rad/s below it and 1000 rad/s above it); the end rows are held there",
        "NDE: spin speeds outside its coefficient table (100 to 400 rad/s) were used (2000 "
        "rad/s above it); the end rows are held there",
    ]
    merged = type(caught[0].message).merged([w.message for w in caught])
    assert "(0 to 50 rad/s below it and 1000 to 2000 rad/s above it)" in str(merged)


def test_a_table_with_one_value_everywhere_equals_the_constant_bearing():
    # A table whose rows are all equal is the constant support: every analysis gives
    # the same numbers (bit for bit: the rows are used exactly where they apply).
    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    constant = dataclasses.replace(
        rotor,
        bearings=tuple(rb.Bearing(b.x, kyy=b.k, kzz=0.7 * b.k, cyy=b.c) for b in rotor.bearings),
    )
    tabulated = dataclasses.replace(
        rotor,
        bearings=tuple(
            rb.Bearing(b.x, speeds=[0.0, 5e3], kyy=[b.k] * 2, kzz=[0.7 * b.k] * 2, cyy=b.c)
            for b in rotor.bearings
        ),
    )
    speeds = np.linspace(10.0, 4000.0, 50)
    a = rb.unbalance_response(constant, speeds)
    b = rb.unbalance_response(tabulated, speeds)
    np.testing.assert_allclose(b.W, a.W, rtol=1e-13, atol=0)
    np.testing.assert_allclose(b.W_backward, a.W_backward, rtol=1e-13, atol=1e-30)


def test_speed_dependent_stiffness_enters_the_response_at_each_speed():
    # The response of the tabulated rotor at speed s equals that of the constant
    # rotor with the coefficients interpolated at s (round-off: 1e-12).
    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    bearings = [
        rb.Bearing(
            b.x,
            speeds=[0.0, 2000.0, 4000.0],
            kyy=[b.k, 2 * b.k, 4 * b.k],
            kzz=[0.5 * b.k, b.k, 1.5 * b.k],
            kyz=[0.0, 0.2 * b.k, 0.4 * b.k],
            kzy=[0.0, -0.3 * b.k, -0.5 * b.k],
            cyy=b.c,
            czz=b.c,
        )
        for b in rotor.bearings
    ]
    tabulated = dataclasses.replace(rotor, bearings=tuple(bearings))
    for speed in (300.0, 1234.5, 3999.0):
        frozen = []
        for b in bearings:
            (k, c, m) = bearing_matrices(b, np.array([speed]))[0]
            frozen.append(
                rb.Bearing(
                    b.x,
                    kyy=k[0, 0],
                    kyz=k[0, 1],
                    kzy=k[1, 0],
                    kzz=k[1, 1],
                    cyy=c[0, 0],
                    czz=c[1, 1],
                )
            )
        constant = dataclasses.replace(rotor, bearings=tuple(frozen))
        a = rb.unbalance_response(tabulated, [speed])
        b = rb.unbalance_response(constant, [speed])
        np.testing.assert_allclose(a.W, b.W, rtol=1e-12, atol=0)
        np.testing.assert_allclose(a.W_backward, b.W_backward, rtol=1e-12, atol=1e-30)


def test_conservative_part_of_a_cross_coupled_bearing():
    # with_nonconservative(0): symmetric stiffness (kyz = kzy = their mean), no damping;
    # (1): unchanged; in between, the skew part scales linearly.
    bearing = rb.Bearing(0.0, kyy=1e7, kzz=2e7, kyz=3e6, kzy=-1e6, cyy=1e3, czz=2e3)
    assert bearing.circulatory
    zero = bearing.with_nonconservative(0.0)
    assert zero.kyz == zero.kzy == 1e6 and not zero.damped and not zero.circulatory
    assert bearing.with_nonconservative(1.0) == bearing
    half = bearing.with_nonconservative(0.5)
    assert half.kyz == pytest.approx(2e6) and half.kzy == pytest.approx(0.0, abs=1e-9)
    assert half.cyy == 500.0
    assert not math.isnan(half.kyy)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _table_bearing().with_nonconservative(0.0).kyz == pytest.approx((-0.0, 1e6, 0.5e6))
