"""Sensitivity of a study's outputs to its parameters, and their spread.

* Spearman's rank correlation ``rho_s`` of each output with each parameter, over the
  samples where both are finite: the Pearson correlation of their ranks (ties get
  their mean rank). ``rho_s = +1`` (``-1``) for an output that rises (falls)
  monotonically with the parameter, whatever the shape of the curve; near 0 for
  none. It measures a monotone trend, not a share of variance: Sobol' indices
  would need Saltelli's paired sample matrices (``N (d + 2)`` runs), which this
  version does not draw, so none are given (also for ``sobol`` sampling, whose
  points are used as a well-spread sample).
* Percentiles (5, 25, 50, 75, 95 %) of each output over the finished samples.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from rotorbeam.study.results import StudyResults

__all__ = ["PERCENTILES", "output_columns", "percentiles", "rank_correlation"]

PERCENTILES = (5.0, 25.0, 50.0, 75.0, 95.0)
#: Fewest samples with finite values for a correlation.
MIN_SAMPLES = 3


def output_columns(results: StudyResults) -> list[tuple[str, str, np.ndarray]]:
    """Every output as (label, unit, values per sample): each mode its own column."""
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
                columns.append((f"{label} {m + 1}", units.get(key, "rad/s"), column))
    scalars = {
        "peak_response": ("peak response", "m"),
        "peak_speed": ("peak speed", "rad/s"),
        "max_stress": ("max stress", "Pa"),
        "margin_surplus": ("separation margin surplus", "%"),
    }
    for key, (label, unit) in scalars.items():
        if key in results.arrays and np.isfinite(results.arrays[key]).any():
            columns.append((label, unit, results.arrays[key]))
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
