"""API 684 / API 617 lateral analysis checks: machine data, separation margins, unbalance, q_A.

The formulas are those of ``shared/spec/API684.md`` (API 684 2nd ed. section 2, API 617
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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import field_error
from rotorbeam.machine import (
    STAGE_FACTOR,
    Clearance,
    Machine,
    Stage,
    _positive,
    machine_from_table,
)

__all__ = [
    "CLAUSES",
    "Check",
    "Clearance",
    "Machine",
    "ModeChecks",
    "SeparationMargins",
    "Stage",
    "anticipated_cross_coupling",
    "api684_checks",
    "machine_from_table",
    "required_separation_margin",
    "separation_margins",
    "unbalance_amount",
    "unbalance_scale_factor",
    "vibration_limit",
]

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm

#: Where each check comes from (the clauses of API 684 2nd ed. and API 617 8th ed.).
CLAUSES = {
    "amplification factor": "API 684 2.8.1, API 617 6.8.2.10",
    "separation margin": "API 684 2.8.2, API 617 6.8.2.10",
    "unbalance": "API 617 6.8.2.7",
    "vibration limit": "API 617 6.8.2.8",
    "clearance": "API 617 6.8.2.11",
    "level I stability": "API 617 6.8.5, API 684 3.x",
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


@dataclass(frozen=True)
class SeparationMargins:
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
    min_speed = _positive("min_speed", min_speed, "rad/s")
    mcs = _positive("mcs", mcs, "rad/s")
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
    weight = _positive("weight", weight, "kg")
    n = min(_positive("mcs", mcs, "rad/s"), speed_cap) / RPM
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
    mcs = _positive("mcs", mcs, "rad/s")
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
    ratio = _positive("limit", limit, "m") / _positive("amplitude", amplitude, "m")
    return float(min(max_factor, max(min_factor, ratio)))


# --- anticipated cross-coupling -----------------------------------------------------


def anticipated_cross_coupling(
    stages: Sequence[Stage],
    speed: float,
    *,
    kind: str = "centrifugal",
    constant: float = 9.55,
    factors: Mapping[str, float] | None = None,
) -> np.ndarray:
    """Anticipated cross-coupled stiffness ``q_A`` of each stage, N/m (API 617 6.8.5).

    ``q_A = P B_c C (rho_d / rho_s) / (D_c H_c N)`` with ``P`` in W, ``D_c`` and ``H_c``
    in m, ``N`` in rpm and ``C = 9.55`` (``C P / N`` is the stage torque, N m), so that
    ``q_A`` is in N/m; ``B_c = 3`` for centrifugal stages, 1.5 for axial compressors
    and turbines, which drop the density ratio. ``Q_A`` is the sum.

    Parameters
    ----------
    stages : sequence of Stage
    speed : float
        Operating speed (the MCS), rad/s.
    kind : str
        The machine's kind, for stages that give none.
    constant : float
        ``C`` (9.55 for this SI form).
    factors : mapping, optional
        ``B_c`` by kind (default ``{"centrifugal": 3, "axial": 1.5, "turbine": 1.5}``).

    Returns
    -------
    ndarray
        ``q_A`` of each stage, N/m.
    """
    factors = dict(STAGE_FACTOR if factors is None else factors)
    n = _positive("speed", speed, "rad/s") / RPM
    out = []
    for i, stage in enumerate(stages):
        name = stage.kind or kind
        if name not in factors:
            raise field_error(
                f"stages[{i + 1}].kind",
                f"must be one of {', '.join(map(repr, factors))}",
                value=name,
            )
        ratio = stage.density_ratio if name == "centrifugal" else 1.0
        out.append(
            stage.power * factors[name] * constant * ratio / (stage.diameter * stage.height * n)
        )
    return np.array(out, dtype=float)


# --- the checks, per mode ---------------------------------------------------------


@dataclass(frozen=True)
class Check:
    """One API check of one mode.

    Attributes
    ----------
    number : int
        Its number in the mode's table.
    name : str
    value : float or None
        The computed value (``None`` if not checked).
    limit : float or None
        The limit it is compared with.
    unit : str
    clause : str
        Where the check comes from.
    status : str
        ``"pass"``, ``"fail"``, ``"info"`` (a value with no limit) or ``"not checked"``.
    note : str
        Why not checked, or what the limit means.
    """

    number: int
    name: str
    value: float | None
    limit: float | None
    unit: str
    clause: str
    status: str
    note: str = ""


@dataclass(frozen=True)
class ModeChecks:
    """The checks of one resonance (forward critical speed), rad/s.

    Attributes
    ----------
    mode : int
        1 for the lowest resonance.
    speed : float
        Peak speed, rad/s.
    probe : float
        Position of the response the peak was read at, m.
    checks : tuple of Check
    """

    mode: int
    speed: float
    probe: float
    checks: tuple[Check, ...]


def api684_checks(
    rotor,
    machine: Machine,
    *,
    count: int = 4,
    top: float | None = None,
    stability_points: int = 21,
) -> tuple[tuple[ModeChecks, ...], tuple[str, ...]]:
    """The API 684 / 617 lateral checks that the data allow, one table per mode.

    Resonance peaks are read at every probe (at the first disk, with a note, if the
    machine has no probes) from 0 to ``top`` (default 1.25 trip, or 1.25 MCS);
    each mode's peak is the probe's with the largest amplitude. Checks: the
    amplification factor, the separation margin, and (mode 1) Level I stability
    with ``Q_A`` from the stages at the MCS. What cannot be checked is listed as
    such: the standard unbalance response, the vibration limit at the probes and the
    clearance check are not implemented yet.

    Parameters
    ----------
    rotor : Rotor
        A damped rotor.
    machine : Machine
    count : int
        Damped critical speeds of each direction seeding the peak search.
    top : float, optional
        End of the speed range searched, rad/s.
    stability_points : int
        ``Q`` values of the Level I sweep.

    Returns
    -------
    modes : tuple of ModeChecks
    notes : tuple of str
        Anything not checked for the whole machine, and the analyses' warnings.
    """
    from rotorbeam.analysis.peaks import resonance_peaks
    from rotorbeam.analysis.stability import level1_stability

    notes: list[str] = []
    probes = machine.probes
    if not probes:
        first = rotor.disks[0].x if rotor.disks else rotor.length / 2
        probes = (first,)
        notes.append(f"machine.probes: none given; the resonance peaks are read at x = {first:g} m")
    top = 1.25 * (machine.trip or machine.mcs) if top is None else float(top)
    speeds = np.linspace(0.0, top, 2001)
    readings = [resonance_peaks(rotor, at=p, speeds=speeds, count=count) for p in probes]
    for r in readings:
        notes += [w for w in r.warnings if w not in notes]
    # Each resonance once: by the damped critical speed it belongs to, else its speed.
    best: dict[float, tuple[float, float, float, float]] = {}
    for probe, r in zip(probes, readings, strict=True):
        for s, a, af, c in zip(
            r.speed, r.amplitude, r.amplification_factor, r.critical_speed, strict=True
        ):
            key = round(float(c if np.isfinite(c) else s), 6)
            if key not in best or a > best[key][1]:
                best[key] = (float(s), float(a), float(af), float(probe))
    peaks = sorted(best.values())
    margins = (
        separation_margins(
            [p[0] for p in peaks],
            [p[2] for p in peaks],
            min_speed=machine.min_speed,
            mcs=machine.mcs,
        )
        if peaks
        else None
    )
    stability = None
    if machine.stages:
        q = anticipated_cross_coupling(machine.stages, machine.mcs, kind=machine.kind)
        stability = level1_stability(
            rotor,
            speed=machine.mcs,
            at=[s.x for s in machine.stages],
            weights=q / q.sum(),
            q_a=float(q.sum()),
            points=stability_points,
        )
        notes += [w for w in stability.warnings if w not in notes]
    out = []
    for i, (speed, _, af, probe) in enumerate(peaks):
        checks = [
            Check(
                1,
                "amplification factor",
                None if np.isnan(af) else af,
                2.5,
                "-",
                CLAUSES["amplification factor"],
                "not checked" if np.isnan(af) else "info",
                "a separation margin is required for AF >= 2.5",
            ),
            Check(
                2,
                f"separation margin ({margins.location[i]} the operating range)",
                float(margins.actual[i]),
                None if np.isnan(margins.required[i]) else float(margins.required[i]),
                "%",
                CLAUSES["separation margin"],
                margins.status[i],
                "actual >= required" if margins.status[i] != "not checked" else "no AF",
            ),
        ]
        if i == 0:
            if stability is None:
                checks.append(
                    Check(
                        3,
                        "Level I stability",
                        None,
                        None,
                        "-",
                        CLAUSES["level I stability"],
                        "not checked",
                        "no machine.stages to give Q_A",
                    )
                )
            else:
                checks.append(
                    Check(
                        3,
                        "Q_0 / Q_A",
                        stability.ratio,
                        stability.min_ratio,
                        "-",
                        CLAUSES["level I stability"],
                        stability.status["Q_0/Q_A"],
                        f"Q_A = {stability.q_a:.6g} N/m, Q_0 = {stability.q_0:.6g} N/m",
                    )
                )
                checks.append(
                    Check(
                        4,
                        "log decrement at Q_A",
                        stability.log_dec_at_q_a,
                        stability.min_log_dec,
                        "-",
                        CLAUSES["level I stability"],
                        stability.status["delta_A"],
                        "first forward mode at the MCS",
                    )
                )
        out.append(ModeChecks(i + 1, speed, probe, tuple(checks)))
    notes.append(
        "not checked (not implemented yet): the standard unbalance response runs "
        f"({CLAUSES['unbalance']}), the vibration limit at the probes "
        f"({CLAUSES['vibration limit']}) and the clearance check ({CLAUSES['clearance']})"
    )
    return tuple(out), tuple(notes)
