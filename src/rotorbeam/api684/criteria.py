"""The API 684 / API 617 criteria: separation margins, unbalance, vibration limit, q_A.

The formulas are those of docs/theory.md section 10 (API 684 2nd ed. section 2, API 617
8th/9th ed. 6.8, as restated from the standards' public summaries and ROSS). The
standards are not quoted here: every limit is a keyword parameter whose default is
the value below, and a user's own edition wins. The standards write speeds in rpm
and amplitudes in micrometres; these functions take and give SI (rad/s, m, kg m,
N/m) and convert inside.

* Separation margin (API 684 2.8, API 617 6.8.2.10): no margin for ``AF < 2.5``;
  below the minimum operating speed ``SM = min(16, 17 (1 - 1/(AF - 1.5)))`` %, above
  the maximum continuous speed (MCS) ``SM = min(26, 10 + 17 (1 - 1/(AF - 1.5)))`` %.
* Unbalance (API 617 6.8.2.7): ``U = 6350 W / N`` g mm, ``N`` the MCS in rpm capped at
  25 000 rpm; vibration limit ``A_vl = min(25.4, 25.4 sqrt(12000 / N))`` um
  peak-to-peak; scale factor ``S_cc = A_vl / A_max`` limited to [0.5, 6].
* Anticipated cross-coupling (API 617 6.8.5): ``q_A = P B_c C (rho_d / rho_s) /
  (D_c H_c N)`` per stage, in the dimensionally consistent SI form used here: ``P``
  in W, ``D_c`` and ``H_c`` in m, ``N`` in rpm, ``C = 9.55`` (``60 / (2 pi)``, so that
  ``C P / N`` is the stage torque in N m), ``q_A`` in N/m. It equals the US form
  (hp, in, rpm, ``C = 63``, klbf/in) to the rounding of the two constants (0.05 %).
  Note: the reading "P in kW, D_c and H_c in mm, q_A in kN/mm" of the same formula
  with ``C = 9.55`` gives 1000 times less than the US form; it is not used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbeam.display import RPM
from rotorbeam.errors import field_error, positive
from rotorbeam.results.tabular import DataSpec, Tabular, Variable

__all__ = [
    "CLAUSES",
    "SeparationMargins",
    "required_separation_margin",
    "separation_margins",
    "unbalance_amount",
    "unbalance_scale_factor",
    "vibration_limit",
]


#: Where each check comes from (the clauses of API 684 2nd ed. and API 617 8th ed.).
CLAUSES = {
    "amplification factor": "API 684 2.8.1, API 617 6.8.2.10",
    "separation margin": "API 684 2.8.2, API 617 6.8.2.10",
    "unbalance": "API 617 6.8.2.7",
    "vibration limit": "API 617 6.8.2.8, 6.8.2.9",
    "clearance": "API 617 6.8.2.11",
    "level I stability": "API 617 6.8.5 (Level I stability)",
    "undamped critical speed map": "API 684 2.2",
}

# --- separation margins -----------------------------------------------------------


def required_separation_margin(
    amplification_factor: object,
    *,
    above: object,
    af_threshold: float = 2.5,
    below_cap: float = 16.0,
    above_cap: float = 26.0,
    above_offset: float = 10.0,
    slope: float = 17.0,
    af_offset: float = 1.5,
) -> np.ndarray:
    """Required separation margin of resonance peaks, percent.

    Parameters
    ----------
    amplification_factor : array_like
        ``AF`` of each peak (dimensionless).
    above : array_like of bool
        True for a peak above the MCS, False for one below the minimum operating speed.
    af_threshold : float
        Below this ``AF`` the mode is critically damped: no margin (0 %).
    below_cap, above_cap, above_offset, slope, af_offset : float
        ``min(below_cap, slope (1 - 1/(AF - af_offset)))`` below,
        ``min(above_cap, above_offset + slope (1 - 1/(AF - af_offset)))`` above, %.

    Returns
    -------
    ndarray
        Percent; ``NaN`` where ``AF`` is ``NaN``.
    """
    af = np.asarray(amplification_factor, dtype=float)
    above = np.broadcast_to(np.asarray(above, dtype=bool), af.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        term = slope * (1.0 - 1.0 / (af - af_offset))
    required = np.where(
        above, np.minimum(above_cap, above_offset + term), np.minimum(below_cap, term)
    )
    required = np.where(af < af_threshold, 0.0, required)
    return np.where(np.isnan(af), np.nan, required)


@dataclass(frozen=True, repr=False)
class SeparationMargins(Tabular):
    """Separation margins of resonance peaks from the operating range.

    Attributes
    ----------
    speed : ndarray
        Peak speeds ``N_c``, rad/s.
    amplification_factor : ndarray
        ``AF`` of each peak.
    location : tuple of str
        ``"below"`` the minimum operating speed, ``"above"`` the MCS, or ``"inside"``
        the operating range.
    required : ndarray
        Required margin, %; 0 for ``AF`` below the threshold (no margin required).
    actual : ndarray
        ``max(100 (N_min - N_c)/N_c, 100 (N_c - MCS)/MCS)``, %: the margin below or
        above (negative inside the operating range).
    status : tuple of str
        ``"pass"``, ``"fail"`` or ``"not checked"`` (no ``AF``: a half-power speed is missing).
    min_speed, mcs : float
        The operating range, rad/s.
    clause : str
    """

    speed: np.ndarray
    amplification_factor: np.ndarray
    location: tuple[str, ...]
    required: np.ndarray
    actual: np.ndarray
    status: tuple[str, ...]
    min_speed: float
    mcs: float
    clause: str = CLAUSES["separation margin"]

    def _data(self) -> DataSpec:
        along = ("peak",)
        fails = sum(1 for s in self.status if s == "fail")
        return DataSpec(
            title="API 684 separation margins",
            dims=along,
            coords={"peak": Variable(along, np.arange(1, self.speed.size + 1), "1", "peak")},
            data={
                "speed": Variable(along, self.speed, "rad/s", "peak speed N_c"),
                "amplification_factor": Variable(along, self.amplification_factor, "1", "AF"),
                "location": Variable(along, np.array(self.location, dtype=str), "", "where"),
                "required": Variable(along, self.required, "%", "required margin"),
                "actual": Variable(along, self.actual, "%", "actual margin"),
                "status": Variable(along, np.array(self.status, dtype=str), "", "result"),
            },
            attrs={"min_speed": self.min_speed, "mcs": self.mcs, "clause": self.clause},
            attr_units={"min_speed": "rad/s", "mcs": "rad/s"},
            headline=f"{self.speed.size} peak(s), {fails} failing",
        )


def separation_margins(
    speed: object,
    amplification_factor: object,
    *,
    min_speed: float,
    mcs: float,
    af_threshold: float = 2.5,
    below_cap: float = 16.0,
    above_cap: float = 26.0,
    above_offset: float = 10.0,
    slope: float = 17.0,
    af_offset: float = 1.5,
) -> SeparationMargins:
    """Required and actual separation margins of resonance peaks, and pass/fail.

    A peak with ``AF < af_threshold`` needs no margin and passes wherever it lies; a
    peak with a larger ``AF`` inside the operating range fails.

    Parameters
    ----------
    speed : array_like
        Peak speeds ``N_c``, rad/s (e.g. :attr:`ResonancePeaks.speed`).
    amplification_factor : array_like
        Their ``AF`` (e.g. :attr:`ResonancePeaks.amplification_factor`).
    min_speed, mcs : float
        Minimum operating speed and maximum continuous speed, rad/s.
    af_threshold, below_cap, above_cap, above_offset, slope, af_offset : float
        The limits, see :func:`required_separation_margin`.

    Returns
    -------
    SeparationMargins
    """
    n_c = np.atleast_1d(np.asarray(speed, dtype=float))
    af = np.broadcast_to(np.asarray(amplification_factor, dtype=float), n_c.shape)
    min_speed = positive("min_speed", min_speed, "rad/s")
    mcs = positive("mcs", mcs, "rad/s")
    if mcs < min_speed:
        raise field_error("mcs", f"must be >= min_speed = {min_speed:g} rad/s", value=mcs)
    below_margin = 100.0 * (min_speed - n_c) / n_c
    above_margin = 100.0 * (n_c - mcs) / mcs
    actual = np.maximum(below_margin, above_margin)
    location = tuple("below" if s < min_speed else "above" if s > mcs else "inside" for s in n_c)
    # Inside the range, the nearer side's formula gives the (unmet) requirement.
    above = above_margin >= below_margin
    required = required_separation_margin(
        af,
        above=above,
        af_threshold=af_threshold,
        below_cap=below_cap,
        above_cap=above_cap,
        above_offset=above_offset,
        slope=slope,
        af_offset=af_offset,
    )
    status = []
    for a, need, have, where in zip(af, required, actual, location, strict=True):
        if np.isnan(a):
            status.append("not checked")
        elif a < af_threshold:
            status.append("pass")
        elif where == "inside":
            status.append("fail")
        else:
            status.append("pass" if have >= need else "fail")
    return SeparationMargins(
        speed=n_c,
        amplification_factor=np.array(af),
        location=location,
        required=required,
        actual=actual,
        status=tuple(status),
        min_speed=min_speed,
        mcs=mcs,
    )


# --- unbalance and vibration limit --------------------------------------------------


def unbalance_amount(
    weight: float, mcs: float, *, coefficient: float = 6350.0, speed_cap: float = 25000.0 * RPM
) -> float:
    """API 617 unbalance ``U = 6350 W / N`` (g mm, ``W`` kg, ``N`` rpm), in kg m.

    Parameters
    ----------
    weight : float
        ``W``: the journal static load (or the overhung mass), kg.
    mcs : float
        Maximum continuous speed, rad/s (capped at ``speed_cap``).
    coefficient : float
        The 6350 of ``U = 6350 W / N`` (g mm rpm / kg).
    speed_cap : float
        Speed above which ``N`` is held, rad/s (25 000 rpm, as ROSS does).

    Returns
    -------
    float
        ``U``, kg m (applied as ``2 U`` at one antinode, or ``U`` at each of two).
    """
    weight = positive("weight", weight, "kg")
    n = min(positive("mcs", mcs, "rad/s"), speed_cap) / RPM
    return coefficient * weight / n * 1e-6  # g mm -> kg m


def vibration_limit(
    mcs: float, *, base: float = 25.4e-6, reference_speed: float = 12000.0 * RPM
) -> float:
    """API 617 vibration limit ``A_vl = min(25.4, 25.4 sqrt(12000 / N))`` um, in m.

    Parameters
    ----------
    mcs : float
        Maximum continuous speed, rad/s.
    base : float
        The 25.4 um, m (peak-to-peak).
    reference_speed : float
        The 12 000 rpm, rad/s.

    Returns
    -------
    float
        Peak-to-peak limit, m.
    """
    mcs = positive("mcs", mcs, "rad/s")
    return min(base, base * math.sqrt(reference_speed / mcs))


def unbalance_scale_factor(
    limit: float, amplitude: float, *, max_factor: float = 6.0, min_factor: float = 0.5
) -> float:
    """Scale factor ``S_cc = A_vl / A_max``, limited to ``[min_factor, max_factor]``.

    Parameters
    ----------
    limit : float
        ``A_vl``, m peak-to-peak.
    amplitude : float
        ``A_max``, the largest peak-to-peak amplitude at a probe in the operating range, m.
    max_factor, min_factor : float
        The limits (6, and ROSS's floor 0.5).
    """
    ratio = positive("limit", limit, "m") / positive("amplitude", amplitude, "m")
    return float(min(max_factor, max(min_factor, ratio)))


# --- anticipated cross-coupling -----------------------------------------------------
