"""Spearman's rank correlation and first-order Sobol' indices against closed forms
(the Ishigami function, a linear model) and their invariants."""

from __future__ import annotations

import math

import numpy as np

from rotorbeam.study.sampling import unit_cube
from rotorbeam.study.sensitivity import (
    first_order_sobol,
    rank_correlation,
    sobol_bins,
    sobol_standard_error,
)


def test_rank_correlation_equals_the_closed_form_without_ties():
    rng = np.random.default_rng(5)
    x, y = rng.random(40), rng.random(40)
    # Without ties: rho = 1 - 6 sum(d^2) / (n (n^2 - 1)), d the rank differences.
    d = np.argsort(np.argsort(x)) - np.argsort(np.argsort(y))
    n = x.size
    expected = 1 - 6 * np.sum(d**2) / (n * (n**2 - 1))
    assert math.isclose(rank_correlation(x, y), expected, rel_tol=1e-12, abs_tol=1e-14)


def test_monotone_trends_give_plus_and_minus_one_and_missing_values_are_skipped():
    x = np.linspace(1e6, 1e9, 25)
    assert math.isclose(rank_correlation(x, np.sqrt(x)), 1.0, rel_tol=1e-14)
    assert math.isclose(rank_correlation(x, -np.log(x)), -1.0, rel_tol=1e-14)
    y = np.sqrt(x)
    y[3] = np.nan  # a sample without that output counts as none
    assert math.isclose(rank_correlation(x, y), 1.0, rel_tol=1e-14)
    assert math.isnan(rank_correlation(x, np.ones_like(x)))  # a constant: undefined
    assert math.isnan(rank_correlation(x[:2], x[:2]))  # too few samples


# --- first-order Sobol' indices from the given samples ---------------------------------

ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1


def _ishigami(x: np.ndarray) -> np.ndarray:
    a, b = ISHIGAMI_A, ISHIGAMI_B
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def _ishigami_exact() -> tuple[np.ndarray, float]:
    """Closed form, X uniform on [-pi, pi]^3: V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8,
    V3 = 0, V = a^2 / 8 + b pi^4 / 5 + b^2 pi^8 / 18 + 1 / 2; and the bins' smoothing bias
    of each index: the variance of E[Y | X_i] inside a bin of width h = 2 pi / M,
    E[g_i'^2] h^2 / 12 (g_1 = (1 + b pi^4 / 5) sin x, g_2 = a sin^2 x), over V."""
    a, b = ISHIGAMI_A, ISHIGAMI_B
    c = 1 + b * np.pi**4 / 5
    total = a**2 / 8 + b * np.pi**4 / 5 + b**2 * np.pi**8 / 18 + 0.5
    exact = np.array([0.5 * c**2, a**2 / 8, 0.0]) / total
    return exact, total


def _smoothing_bias(n: int) -> np.ndarray:
    exact, total = _ishigami_exact()
    a, b = ISHIGAMI_A, ISHIGAMI_B
    c = 1 + b * np.pi**4 / 5
    h = 2 * np.pi / sobol_bins(n)
    return np.array([c**2 / 2, a**2 / 2, 0.0]) * h**2 / 12 / total


def test_ishigami_closed_form_is_the_published_one():
    exact, _ = _ishigami_exact()
    np.testing.assert_allclose(exact, [0.3139, 0.4424, 0.0], atol=5e-5)


def test_first_order_sobol_of_ishigami_from_independent_draws():
    # n = 4096 independent uniform draws, 64 bins: the estimate is unbiased up to the
    # bins' smoothing (-2.5e-4, -1.4e-3, 0); its standard error from
    # sobol_standard_error is 0.012, 0.012, 0.003 (200 seeds scatter by 0.010, 0.014,
    # 0.004). Tolerance: 4 standard errors plus the smoothing bias.
    n = 4096
    exact, _ = _ishigami_exact()
    x = -np.pi + 2 * np.pi * unit_cube("random", n, 3, 11)
    estimate = first_order_sobol(x, _ishigami(x))
    tolerance = 4 * sobol_standard_error(exact, n) + _smoothing_bias(n)
    assert np.all(np.abs(estimate - exact) <= tolerance)


def test_first_order_sobol_of_ishigami_from_the_studys_sobol_points():
    # The study's own sampler (scrambled Sobol', n = 4096) without the correction for
    # independent draws: 200 scrambles scatter by 0.0005, 0.0011, 0.0002 about the
    # exact values less the bins' smoothing bias; tolerance: that bias plus 4 times the
    # scatter. With the correction the estimate would be low by about (M - 1) / n (1 - S)
    # = 0.011, 0.009, 0.015: past this tolerance, so the test tells them apart.
    n = 4096
    exact, _ = _ishigami_exact()
    x = -np.pi + 2 * np.pi * unit_cube("sobol", n, 3, 3)
    estimate = first_order_sobol(x, _ishigami(x), correction=False)
    tolerance = _smoothing_bias(n) + 4 * np.array([0.0005, 0.0011, 0.0002])
    assert np.all(np.abs(estimate - exact) <= tolerance)
    corrected = first_order_sobol(x, _ishigami(x))
    assert np.all(np.abs(corrected - exact) > tolerance)


def test_first_order_sobol_of_a_linear_model_and_its_invariants():
    # Y = X1 + 2 X2 with X uniform and independent: S = (1/5, 4/5) (variances 1 : 4),
    # and a third parameter that Y ignores: 0. Latin hypercube, n = 1024 (32 bins):
    # tolerance 4 standard errors plus the smoothing bias (h^2 / 12 of a unit slope:
    # (1/32)^2 / 12 / (5 / 12) = 2e-4 of the total, for X2 four times that).
    n = 1024
    x = unit_cube("lhs", n, 3, 2)
    y = x[:, 0] + 2 * x[:, 1]
    exact = np.array([0.2, 0.8, 0.0])
    estimate = first_order_sobol(x, y)
    tolerance = 4 * sobol_standard_error(exact, n) + np.array([2e-4, 8e-4, 0.0])
    assert np.all(np.abs(estimate - exact) <= tolerance)
    # The bins are by rank: a monotone change of a parameter's scale changes nothing.
    rescaled = np.column_stack([np.exp(x[:, 0]), 1e8 * x[:, 1] ** 3, -x[:, 2]])
    np.testing.assert_array_equal(first_order_sobol(rescaled, y), estimate)
    # Missing outputs are left out; too few samples or a constant output: no index.
    y_missing = y.copy()
    y_missing[::7] = np.nan
    assert np.all(np.isfinite(first_order_sobol(x, y_missing)))
    assert np.all(np.isnan(first_order_sobol(x[:10], y[:10])))
    assert np.all(np.isnan(first_order_sobol(x, np.ones(n))))
