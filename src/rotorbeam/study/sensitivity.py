"""Sensitivity of a study's outputs to its parameters, and their spread.

* Spearman's rank correlation ``rho_s`` of each output with each parameter, over the
  samples where both are finite: the Pearson correlation of their ranks (ties get
  their mean rank). ``rho_s = +1`` (``-1``) for an output that rises (falls)
  monotonically with the parameter, whatever the shape of the curve; near 0 for
  none. It measures a monotone trend, not a share of variance.
* First-order Sobol' indices ``S_i = Var(E[Y | X_i]) / Var(Y)`` (the share of the
  output's variance that parameter ``i`` explains alone), estimated from the given
  samples, with no extra runs (:func:`first_order_sobol`): the samples are sorted
  into ``M`` bins of equal count along ``X_i`` (its quantiles), and the variance of
  the bins' means over the variance of ``Y`` (the correlation ratio) is corrected for
  the spread that the bins' finite counts add. It needs the samples to be draws of
  the parameters' joint distribution: ``random``, ``lhs`` and ``sobol`` sampling (the
  parameters are independent), not a grid. Saltelli's estimator
  (``scipy.stats.sobol_indices``) would instead need its own design of ``N (d + 2)``
  runs on paired matrices; the given-data estimator uses the study as it is, and
  for any of the random samplings.
* Percentiles (5, 25, 50, 75, 95 %) of each output over the finished samples.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from rotorbeam.results import json_value
from rotorbeam.study.results import StudyResults

__all__ = [
    "MIN_SOBOL_SAMPLES",
    "PERCENTILES",
    "first_order_sobol",
    "named_output_columns",
    "output_columns",
    "percentiles",
    "rank_correlation",
    "sensitivity",
    "sobol_bins",
    "sobol_standard_error",
]

PERCENTILES = (5.0, 25.0, 50.0, 75.0, 95.0)
#: Fewest samples with finite values for a correlation.
MIN_SAMPLES = 3
#: Fewest samples with finite values for first-order Sobol' indices (4 bins of 4).
MIN_SOBOL_SAMPLES = 16
#: Samplings whose samples are draws of the parameters' distribution.
RANDOM_METHODS = ("random", "lhs", "sobol")


def output_columns(results: StudyResults) -> list[tuple[str, str, np.ndarray]]:
    """Every output as (label, unit, values per sample): each mode its own column."""
    return [(label, unit, values) for _, label, unit, values in named_output_columns(results)]


def named_output_columns(results: StudyResults) -> list[tuple[str, str, str, np.ndarray]]:
    """Every output as (key, label, unit, values): the key as in results.csv's header
    (``forward_critical_speed_1``, ``peak_response``), without the unit."""
    columns = []
    labels = {
        "forward_critical_speeds": "forward critical speed",
        "backward_critical_speeds": "backward critical speed",
        "forward_log_decs": "forward log dec",
        "backward_log_decs": "backward log dec",
    }
    units = {"forward_log_decs": "1", "backward_log_decs": "1"}
    for key, label in labels.items():
        array = results.arrays[key]
        for m in range(results.modes):
            column = array[:, m]
            if np.isfinite(column).any():
                name = f"{key.removesuffix('s')}_{m + 1}"
                columns.append((name, f"{label} {m + 1}", units.get(key, "rad/s"), column))
    scalars = {
        "peak_response": ("peak response", "m"),
        "peak_speed": ("peak speed", "rad/s"),
        "max_stress": ("max stress", "Pa"),
        "margin_surplus": ("separation margin surplus", "%"),
    }
    for key, (label, unit) in scalars.items():
        if key in results.arrays and np.isfinite(results.arrays[key]).any():
            columns.append((key, label, unit, results.arrays[key]))
    return columns


def rank_correlation(parameter: np.ndarray, output: np.ndarray) -> float:
    """Spearman's rank correlation over the samples where both are finite (``NaN``
    with fewer than :data:`MIN_SAMPLES` or a constant column)."""
    parameter, output = np.asarray(parameter, float), np.asarray(output, float)
    good = np.isfinite(parameter) & np.isfinite(output)
    if good.sum() < MIN_SAMPLES:
        return float("nan")
    a = stats.rankdata(parameter[good])
    b = stats.rankdata(output[good])
    a, b = a - a.mean(), b - b.mean()
    scale = np.sqrt(np.sum(a * a) * np.sum(b * b))
    if scale == 0:
        return float("nan")
    return float(np.sum(a * b) / scale)


def percentiles(values: np.ndarray) -> np.ndarray:
    """The :data:`PERCENTILES` of the finite values (``NaN`` if there are none)."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return np.full(len(PERCENTILES), np.nan)
    return np.percentile(values, PERCENTILES)


def sobol_bins(n: int) -> int:
    """Bins of :func:`first_order_sobol` for ``n`` samples: ``floor(sqrt(n))``, at least 2.

    The trade-off: the bins' means vary by sampling error, an upward bias of about
    ``(M - 1) / n (1 - S_i)`` (corrected), and each bin smooths ``E[Y | X_i]`` over its
    width, a downward bias of order ``1 / M^2`` for a smooth conditional mean; with
    ``M = sqrt(n)`` each bin holds ``sqrt(n)`` samples and both shrink as ``n`` grows.
    """
    return max(2, int(np.sqrt(n)))


def first_order_sobol(
    parameters: np.ndarray, output: np.ndarray, *, correction: bool = True
) -> np.ndarray:
    """First-order Sobol' indices of one output from given samples, each parameter.

    ``S_i = Var(E[Y | X_i]) / Var(Y)``. Over the samples where every parameter and the
    output are finite (``n`` of them), the samples are sorted by ``X_i`` into ``M =``
    :func:`sobol_bins` ``(n)`` bins of (nearly) equal count, and the correlation ratio
    ``eta^2 = sum_m n_m (ybar_m - ybar)^2 / sum_k (y_k - ybar)^2`` is corrected for the
    spread that ``n_m`` samples a bin leave in their mean: with independent draws
    (``random``; ``lhs`` too, whose points are independent within a bin),
    ``E[eta^2] ~ S_i + r (1 - S_i)``, ``r = (M - 1) / (n - 1)``, so the estimate is
    ``(eta^2 - r) / (1 - r)``. The points of a scrambled Sobol' sequence in one bin are
    themselves evenly spread over the other parameters, so their mean errs far less
    than ``1 / sqrt(n_m)`` and that correction would overshoot (by ``-0.011`` on the
    Ishigami function at ``n = 4096``, tests/study/test_study_sensitivity.py): for
    ``sobol`` sampling give ``correction=False``. What remains is the bins' smoothing
    of ``E[Y | X_i]``, a bias of order ``1 / M^2`` downward. The estimate can come out
    slightly below 0 (or, with few samples, outside ``[0, 1]``): sampling error, left
    visible rather than clipped; its standard error is about
    :func:`sobol_standard_error`. The bins are by rank, so the indices do not change
    under a monotone change of a parameter's scale (``k`` or ``log k``).

    Parameters
    ----------
    parameters : ndarray, shape (n_samples, n_parameters)
        The samples' parameter values (draws of independent distributions).
    output : ndarray, shape (n_samples,)
        One output; ``NaN`` where missing.
    correction : bool
        Correct for the bins' sampling spread (independent draws: ``random``, ``lhs``);
        False for a scrambled Sobol' sequence.

    Returns
    -------
    ndarray, shape (n_parameters,)
        The indices, dimensionless; ``NaN`` with fewer than :data:`MIN_SOBOL_SAMPLES`
        finite samples or a constant output.
    """
    x = np.asarray(parameters, dtype=float)
    y = np.asarray(output, dtype=float)
    d = x.shape[1]
    good = np.isfinite(y) & np.all(np.isfinite(x), axis=1)
    x, y = x[good], y[good]
    n = y.size
    if n < MIN_SOBOL_SAMPLES:
        return np.full(d, np.nan)
    deviation = y - y.mean()
    total = float(np.sum(deviation * deviation))
    if total == 0:
        return np.full(d, np.nan)
    bins = sobol_bins(n)
    # Quantile bins: the rank (0 to n - 1) of each sample along each parameter.
    ranks = np.argsort(np.argsort(x, axis=0, kind="stable"), axis=0, kind="stable")
    which = (ranks * bins) // n + bins * np.arange(d)[None, :]
    counts = np.bincount(which.ravel(), minlength=bins * d).reshape(d, bins)
    sums = np.bincount(which.ravel(), weights=np.repeat(deviation, d), minlength=bins * d)
    sums = sums.reshape(d, bins)
    between = np.sum(sums * sums / counts, axis=1)
    ratio = between / total
    if not correction:
        return ratio
    r = (bins - 1) / (n - 1)
    return (ratio - r) / (1 - r)


def sobol_standard_error(index: np.ndarray, n: int) -> np.ndarray:
    """About the standard error of :func:`first_order_sobol` from ``n`` independent draws.

    ``sqrt(4 S (1 - S)^2 / n + 2 (M - 1) / n^2)``: the first term is the large-sample
    variance of a squared correlation ratio (as of ``R^2``, for normally scattered
    residuals), the second the spread of the bins' means that remains when ``S = 0``
    (a ``chi^2`` with ``M - 1`` degrees of freedom over ``n``). On the Ishigami function
    at ``n = 4096`` it gives 0.012, 0.012, 0.003 where 200 seeds scatter by 0.010,
    0.014, 0.004 (random) and 0.010, 0.010, 0.004 (lhs); scrambled Sobol' points
    scatter by 0.0005, 0.0011, 0.0002: for them it is a generous upper bound.
    """
    s = np.clip(np.asarray(index, dtype=float), 0.0, 1.0)
    bins = sobol_bins(n)
    return np.sqrt(4 * s * (1 - s) ** 2 / n + 2 * (bins - 1) / n**2)


def sensitivity(results: StudyResults, method: str) -> dict:
    """The sensitivity of every output to every parameter, as a JSON-ready document.

    Over the samples that ran (status ``ok``): ``rank_correlation[output][parameter]``
    (Spearman) and, for a random study (``method`` random, lhs or sobol),
    ``first_order_sobol[output][parameter]`` and ``first_order_sobol_standard_error``
    likewise (``None`` for a grid, or a number that cannot be estimated); ``samples``:
    how many samples ran; ``sobol_bins``: the bins of the Sobol' estimator. Outputs are
    named as in results.csv's headers (``forward_critical_speed_1``, ``peak_response``),
    all dimensionless; the numbers as :func:`rotorbeam.results.json_value` writes them.
    """
    ok = results.ok
    n = int(ok.sum())
    random = method in RANDOM_METHODS

    rank: dict[str, dict[str, float | None]] = {}
    sobol: dict[str, dict[str, float | None]] = {}
    error: dict[str, dict[str, float | None]] = {}
    for key, _, _, values in named_output_columns(results):
        y = np.where(ok, values, np.nan)
        rank[key] = {
            name: json_value(rank_correlation(results.values[:, j], y))
            for j, name in enumerate(results.names)
        }
        if random:
            indices = first_order_sobol(results.values, y, correction=method != "sobol")
            used = int(np.sum(np.isfinite(y) & np.all(np.isfinite(results.values), axis=1)))
            spread = sobol_standard_error(indices, max(used, 1))
            sobol[key] = {n_: json_value(v) for n_, v in zip(results.names, indices, strict=True)}
            error[key] = {
                n_: json_value(v) if np.isfinite(i) else None
                for n_, v, i in zip(results.names, spread, indices, strict=True)
            }
    return {
        "samples": n,
        "rank_correlation": rank,
        "first_order_sobol": sobol if random else None,
        "first_order_sobol_standard_error": error if random else None,
        "sobol_bins": sobol_bins(n) if random and n >= MIN_SOBOL_SAMPLES else None,
    }
