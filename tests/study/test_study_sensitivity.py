"""Spearman's rank correlation against its closed form and its invariants."""

from __future__ import annotations

import math

import numpy as np

from rotorbeam.study.sensitivity import rank_correlation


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
