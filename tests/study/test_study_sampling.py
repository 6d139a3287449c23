"""Samplers: counts, order, seeds, bounds, stratification, and the quantile maps."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import special
from studies import write_study

from rotorbeam.errors import RotorbeamError
from rotorbeam.study.sampling import quantile, sample_count, samples, unit_cube
from rotorbeam.study.spec import Distribution, load_study


def study_file(tmp_path, method: str, n: int, seed: int, name: str = "s.toml"):
    body = f"""
[[parameters]]
name = "k"
set = ["bearings[*].k"]
distribution = {{ kind = "lognormal", median = 1e8, sigma = 0.3 }}
[[parameters]]
name = "m2"
set = ["disks[2].mass"]
distribution = {{ kind = "truncnormal", mean = 4.77, std = 0.2, low = 4.6, high = 4.9 }}
[[parameters]]
name = "x1"
set = ["disks[1].x"]
distribution = {{ kind = "uniform", low = 0.05, high = 0.15 }}
[sampling]
method = "{method}"
samples = {n}
seed = {seed}
"""
    return load_study(write_study(tmp_path, body, name=name))


def test_grid_is_the_full_product_first_parameter_slowest(tmp_path):
    body = """
[[parameters]]
name = "k"
set = ["bearings[*].k"]
values = [1e7, 1e8]
[[parameters]]
name = "m2"
set = ["disks[2].mass"]
values = [4.5, 4.77, 5.0]
"""
    study = load_study(write_study(tmp_path, body))
    assert sample_count(study) == 6
    expected = [[k, m] for k in (1e7, 1e8) for m in (4.5, 4.77, 5.0)]
    assert samples(study).tolist() == expected


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_counts_seeds_bounds_and_reproducibility(tmp_path, method):
    a = samples(study_file(tmp_path, method, 64, 7))
    b = samples(study_file(tmp_path, method, 64, 7, "again.toml"))
    c = samples(study_file(tmp_path, method, 64, 8, "other.toml"))
    assert a.shape == (64, 3)
    assert np.array_equal(a, b)  # the same file and seed: the same samples, to the bit
    assert not np.array_equal(a, c)  # another seed: other samples
    assert np.all(a[:, 0] > 0)  # lognormal
    assert np.all((a[:, 1] >= 4.6) & (a[:, 1] <= 4.9))  # truncated normal
    assert np.all((a[:, 2] >= 0.05) & (a[:, 2] <= 0.15))  # uniform


@pytest.mark.parametrize("method", ["lhs", "sobol"])
def test_each_equal_probability_stratum_holds_one_sample(method):
    # The defining property of a Latin hypercube, and of a Sobol' net of 2^m points
    # in each coordinate: floor(n u) is a permutation of 0..n-1.
    n = 128
    u = unit_cube(method, n, 4, seed=3)
    for j in range(4):
        assert sorted(np.floor(n * u[:, j]).astype(int)) == list(range(n))


def test_quantile_maps_against_closed_forms():
    u = np.array([0.01, 0.2, 0.5, 0.8, 0.99])
    # Normal: mean + std sqrt(2) erfinv(2u - 1); lognormal: median exp(sigma z).
    z = math.sqrt(2.0) * special.erfinv(2 * u - 1)
    normal = Distribution("normal", (("mean", 3.0), ("std", 0.5)))
    lognormal = Distribution("lognormal", (("median", 2e7), ("sigma", 0.25)))
    uniform = Distribution("uniform", (("low", 1.0), ("high", 3.0)))
    # Tolerance: two independent evaluations of the inverse error function (scipy's
    # ndtri and erfinv) agree to a few ulps.
    np.testing.assert_allclose(quantile(normal, u), 3.0 + 0.5 * z, rtol=1e-13)
    np.testing.assert_allclose(quantile(lognormal, u), 2e7 * np.exp(0.25 * z), rtol=1e-13)
    np.testing.assert_allclose(quantile(uniform, u), 1.0 + 2.0 * u, rtol=1e-15)


def test_truncated_normal_is_the_normal_renormalised_in_its_bounds():
    # Its CDF: (Phi(z) - Phi(a)) / (Phi(b) - Phi(a)); the quantile inverts it.
    d = Distribution("truncnormal", (("mean", 0.0), ("std", 1.0), ("low", -0.5), ("high", 2.0)))
    u = np.linspace(0.05, 0.95, 7)
    x = quantile(d, u)

    def phi(t):
        return 0.5 * (1 + special.erf(t / math.sqrt(2)))

    cdf = (phi(x) - phi(-0.5)) / (phi(2.0) - phi(-0.5))
    np.testing.assert_allclose(cdf, u, rtol=1e-10)  # the inversion's own accuracy


def test_a_parameter_without_its_values_or_distribution_is_refused_by_name(tmp_path):
    # A Study built in Python (not parsed) with a grid parameter lacking values gave a bare
    # TypeError from itertools.product; a random one lacking its distribution, an
    # AttributeError in quantile (both found by mypy).
    study = study_file(tmp_path, "random", 4, 1)
    bare = replace(study.parameters[0], values=None, distribution=None)
    with pytest.raises(RotorbeamError, match=r"parameters\.k\.distribution: missing"):
        samples(replace(study, parameters=(bare, *study.parameters[1:])))
    grid = replace(study, parameters=(bare,), sampling=replace(study.sampling, method="grid"))
    with pytest.raises(RotorbeamError, match=r"parameters\.k\.values: missing"):
        samples(grid)
