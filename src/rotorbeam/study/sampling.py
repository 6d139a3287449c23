"""The samples of a study: a full grid, or draws from the parameters' distributions.

* ``grid``: every combination of the parameters' values, the first parameter
  varying slowest (``itertools.product`` order).
* ``random``: independent uniform numbers from ``numpy.random.default_rng(seed)``.
* ``lhs``: a Latin hypercube (``scipy.stats.qmc.LatinHypercube``): in each
  parameter, each of the ``n`` equal-probability strata holds exactly one sample.
* ``sobol``: a scrambled Sobol' sequence (``scipy.stats.qmc.Sobol``), ``n`` a power
  of 2.

The random methods draw points ``u`` in the unit cube and map each coordinate
through its distribution's quantile function (``scipy.stats``: ``uniform``,
``norm``, ``lognorm`` with ``s = sigma, scale = median``, ``truncnorm``), so the
same file and seed give the same samples on every machine and the samples never
depend on how the study is run.
"""

from __future__ import annotations

import inspect
import itertools

import numpy as np
from scipy import stats
from scipy.stats import qmc

from rotorbeam.errors import RotorbeamError
from rotorbeam.study.spec import Distribution, Study

__all__ = ["quantile", "sample_count", "samples", "unit_cube"]

#: Most samples of one study (a grid's product included).
MAX_SAMPLES = 10_000_000


def sample_count(study: Study) -> int:
    """How many samples the study has."""
    if study.sampling.method == "grid":
        count = 1
        for p in study.parameters:
            count *= len(p.values or ())
        return count
    return int(study.sampling.samples or 0)


def _generator(engine: type, rng: np.random.Generator) -> dict[str, np.random.Generator]:
    parameters = inspect.signature(engine).parameters
    return {"rng": rng} if "rng" in parameters else {"seed": rng}


def unit_cube(method: str, n: int, d: int, seed: int) -> np.ndarray:
    """``n`` points in ``[0, 1)^d`` by ``method`` (``random``, ``lhs`` or ``sobol``)."""
    rng = np.random.default_rng(seed)
    if method == "random":
        return rng.random((n, d))
    # scipy >= 1.15 names the generator ``rng``; older versions ``seed`` (same meaning).
    if method == "lhs":
        return qmc.LatinHypercube(d, **_generator(qmc.LatinHypercube, rng)).random(n)
    if method == "sobol":
        return qmc.Sobol(d, scramble=True, **_generator(qmc.Sobol, rng)).random(n)
    raise RotorbeamError(f"sampling.method = {method!r}: must be random, lhs or sobol here")


def quantile(distribution: Distribution, u: np.ndarray) -> np.ndarray:
    """The values of ``distribution`` at the probabilities ``u`` (its inverse CDF)."""
    d = distribution
    if d.kind == "uniform":
        return stats.uniform.ppf(u, loc=d["low"], scale=d["high"] - d["low"])
    if d.kind == "normal":
        return stats.norm.ppf(u, loc=d["mean"], scale=d["std"])
    if d.kind == "lognormal":
        return stats.lognorm.ppf(u, s=d["sigma"], scale=d["median"])
    a, b = (d["low"] - d["mean"]) / d["std"], (d["high"] - d["mean"]) / d["std"]
    return stats.truncnorm.ppf(u, a, b, loc=d["mean"], scale=d["std"])


def samples(study: Study) -> np.ndarray:
    """Every sample's parameter values, shape ``(n, n_parameters)``, in SI units.

    Raises
    ------
    RotorbeamError
        If a grid has more than :data:`MAX_SAMPLES` combinations, or a draw is not
        finite (a quantile at probability 0: never by the methods here).
    """
    n = sample_count(study)
    if n > MAX_SAMPLES:
        raise RotorbeamError(
            f"sampling: {n} samples; at most {MAX_SAMPLES} in one study (split it)"
        )
    d = len(study.parameters)
    if study.sampling.method == "grid":
        grid = itertools.product(*(p.grid_values() for p in study.parameters))
        return np.array(list(grid), dtype=float).reshape(n, d)
    u = unit_cube(study.sampling.method, n, d, study.sampling.seed)
    columns = [quantile(p.sampled(), u[:, j]) for j, p in enumerate(study.parameters)]
    values = np.column_stack(columns)
    if not np.all(np.isfinite(values)):
        raise RotorbeamError("sampling: a draw is not finite (a probability of 0 or 1)")
    return values
