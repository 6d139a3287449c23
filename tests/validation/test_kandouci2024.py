"""Validation against Kandouci et al. (2024): Tables 2-4, and Tan et al.'s finite-element values.

Reference data: ``data/kandouci2024_tables.csv`` (Tables 2 and 3 as printed, with
Tan et al. 2021's values as the paper quotes them) and ``data/kandouci2024_table4.csv``
(Table 4). The rotor is docs/theory.md section 7's (``examples/kandouci2024.toml``): its
diameters are inferred, not printed, and fit the paper's Table 2 to ~0.5 % RMS.

Readings, as the paper's: "RP" = the resonance peak of the unbalance response at
disk 1 (``method="peak"``; for the undamped Table 3 the peaks are the undamped
roots, ``method="undamped"``); "Eq50" = the minimum of ``|Delta|`` on the real speed
axis (``method="min-delta"``). Tan et al.'s values are from a Rayleigh-beam finite
element model (the paper says so) of the damped rotor: compared with our Rayleigh
beam and the rigorous damped critical speed (``method="damped"``).

Tolerances. The paper's values: 1 % (docs/theory.md section 7: the inferred diameters
and the paper's own root search; nothing is tuned). Tan et al.'s: 1.5 %, the same
1 % plus Tan's apparent stiffness (his values behave like a Rayleigh beam with
E ~ 206 GPa instead of 210, about -1 % on frequencies). Table 4 (stresses): no
tolerance can be met; see test_table4_stresses.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

import rotorbeam as rb

from reference import shooting_states

try:
    from validation_tools import Record, paper_rotor, read_csv
except ImportError:  # tests/validation imported as a package
    from .validation_tools import Record, paper_rotor, read_csv

PAPER_TOLERANCE = 0.01
TAN_TOLERANCE = 0.015
#: Stress at a resonance, against the paper's: 10 % would allow for the ~1 % the
#: inferred model carries on frequencies, amplified through the modal damping.
STRESS_TOLERANCE = 0.10
#: Our stresses against the independent multiple-shooting solution (tests/reference.py).
SHOOTING_TOLERANCE = 1e-8

TABLES = read_csv("kandouci2024_tables.csv")
TABLE4 = read_csv("kandouci2024_table4.csv")
READING = {"RP": "peak", "Eq50": "min-delta", "Tan2021": "damped"}


@pytest.fixture(scope="module")
def tables_record():
    record = Record(
        "kandouci2024_tables",
        "Kandouci et al. (2024), Tables 2 and 3: whirling (critical) speeds",
        "Kandouci, Adjal, Hamdi Cherif & Tayeb, J. Vibration and Control 30 (2024) "
        "3659-3676, Tables 2 and 3 as printed (data/kandouci2024_tables.csv); rotor of "
        "docs/theory.md section 7 (examples/kandouci2024.toml, inferred diameters)",
        notes=[
            "Tolerance 1 %: the rotor's diameters are inferred (docs/theory.md section 7) and the "
            "paper's numbers carry its own root search; nothing is tuned.",
            "RP = resonance peak of the response at disk 1 (method='peak'; the undamped "
            "roots for Table 3); Eq50 = minimum of |Delta| on the real speed axis "
            "(method='min-delta'). GM = the shaft's gyroscopic moment.",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def tan_record():
    record = Record(
        "tan2021",
        "Tan et al. (2021) finite-element values, as quoted by Kandouci et al. (2024)",
        "Tan et al. 2021 (FE, Rayleigh beam) as quoted in Kandouci et al. (2024) Tables 2 "
        "and 3 (data/kandouci2024_tables.csv); rotor of docs/theory.md section 7",
        notes=[
            "Compared with our Rayleigh beam (Tan's model), damped critical speeds "
            "(method='damped') for the damped bearings, undamped roots otherwise.",
            "Tolerance 1.5 %: 1 % for the inferred diameters plus ~1 % for Tan's apparent "
            "stiffness (his values behave like E ~ 206 GPa).",
            "'Timoshenko - Tan' in the notes column: our Timoshenko answer against Tan, for "
            "information: shear deformation, which Tan's Rayleigh elements leave out, lowers "
            "the fourth forward critical speed most, which is why the paper's values are below "
            "Tan's there.",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def table4_record():
    record = Record(
        "kandouci2024_table4",
        "Kandouci et al. (2024), Table 4: maximum reduced stress near the forward critical speeds",
        "Kandouci et al. (2024) Table 4 (data/kandouci2024_table4.csv): k = 1e8 N/m, "
        "c = 1e4 N s/m, e = 1e-6 m; the paper evaluates at its own Eq.(50) speeds",
        notes=[
            "Not reproduced; the explanation follows the table.",
            f"Tolerance {STRESS_TOLERANCE:.0%} on a peak stress (allowing for the ~1 % the "
            "inferred rotor carries on frequencies, amplified through the modal damping).",
            "Group 'independent check': our maximum stress against the multiple-shooting "
            "solution of tests/reference.py at the same speed and station (1e-8).",
        ],
    )
    yield record
    record.write()


_CACHE: dict[tuple, rb.analysis.critical.CriticalSpeeds] = {}


def ours(k: float, c: float, gm: bool, method: str, beam: str = "timoshenko"):
    key = (k, c, gm, method, beam)
    if key not in _CACHE:
        rotor = paper_rotor(k, c).with_options(shaft_gyroscopic=gm, beam=beam)
        _CACHE[key] = rb.critical_speeds(rotor, count=4, method=method)
    return _CACHE[key]


def case_name(row: dict[str, str]) -> str:
    k, c = float(row["k"]), float(row["c"])
    gm = "GM considered" if row["shaft_gm"] == "1" else "GM neglected"
    return f"Table {row['table']}: k = {k:.0e} N/m, c = {c:g} N s/m, {gm}"


@pytest.mark.parametrize("table", ["2", "3"])
def test_paper_tables_2_and_3(tables_record, table):
    rows = []
    for row in TABLES:
        if row["table"] != table or row["method"] == "Tan2021":
            continue
        k, c, gm = float(row["k"]), float(row["c"]), row["shaft_gm"] == "1"
        method = READING[row["method"]] if c > 0 else "undamped"
        direction = "forward" if row["direction"] == "F" else "backward"
        result = ours(k, c, gm, method).direction(direction)
        for mode in range(1, 5):
            rows.append(
                tables_record.add(
                    f"Table {table}",
                    case_name(row),
                    f"{row['direction']}{mode} ({row['method']})",
                    float(row[f"mode{mode}"]),
                    result[mode - 1],
                    PAPER_TOLERANCE,
                    unit="rad/s",
                    extra={
                        "table": table,
                        "k": k,
                        "c": c,
                        "shaft_gm": gm,
                        "direction": direction,
                        "method": row["method"],
                        "reading": method,
                        "mode": mode,
                    },
                )
            )
    assert len(rows) == 4 * sum(
        1 for r in TABLES if r["table"] == table and r["method"] != "Tan2021"
    )
    tables_record.check(rows)


def test_tan_finite_element_values(tan_record):
    rows = []
    for row in TABLES:
        if row["method"] != "Tan2021":
            continue
        k, c, gm = float(row["k"]), float(row["c"]), row["shaft_gm"] == "1"
        method = "damped" if c > 0 else "undamped"
        direction = "forward" if row["direction"] == "F" else "backward"
        rayleigh = ours(k, c, gm, method, beam="rayleigh").direction(direction)
        timoshenko = ours(k, c, gm, method).direction(direction)
        for mode in range(1, 5):
            tan = float(row[f"mode{mode}"])
            rows.append(
                tan_record.add(
                    f"Table {row['table']}",
                    case_name(row),
                    f"{row['direction']}{mode} (Rayleigh beam)",
                    tan,
                    rayleigh[mode - 1],
                    TAN_TOLERANCE,
                    unit="rad/s",
                    reason=f"Timoshenko - Tan: {(timoshenko[mode - 1] - tan) / tan:+.2%}",
                    extra={"timoshenko": timoshenko[mode - 1], "mode": mode},
                )
            )
    assert len(rows) == 4 * sum(1 for r in TABLES if r["method"] == "Tan2021")
    tan_record.check(rows)


def stress_peak(rotor: rb.Rotor, centre: float, width: float) -> tuple[float, float]:
    """Speed and value of the largest maximum reduced stress within ``centre +- width``."""

    def negative(speed: float) -> float:
        return -rb.shaft_stresses(rotor, speed, resolution=100).max_reduced

    grid = np.linspace(centre - width, centre + width, 41)
    values = [negative(s) for s in grid]
    i = int(np.argmin(values))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    found = scipy.optimize.minimize_scalar(
        negative, bounds=(lo, hi), method="bounded", options={"xatol": 1e-7 * centre}
    )
    return float(found.x), -float(found.fun)


def shooting_stress(rotor: rb.Rotor, speed: float, x: float) -> float:
    """Largest reduced stress on either side of the station at ``x`` (multiple shooting)."""
    lay = rb.layout(rotor)
    force = lay.unbalance * speed**2
    left, right = shooting_states(rotor, speed, speed, force, steps=24)
    j = int(np.argmin(np.abs(lay.x - x)))
    assert abs(lay.x[j] - x) < 1e-9, "the maximum stress is expected at a station"
    values = []
    if j > 0:
        values.append((left[j], j - 1))
    if j < lay.n_fields:
        values.append((right[j], j))
    stresses = []
    for state, field in values:
        sigma = abs(state[3]) / lay.section_modulus[field]
        tau = abs(state[2]) / lay.area[field]
        stresses.append(math.sqrt(sigma**2 + 3 * tau**2))
    return max(stresses)


def test_table4_stresses(table4_record):
    rotor = paper_rotor(1e8, 1e4)
    damped = rb.critical_speeds(rotor, count=4, method="damped")
    rows = []
    for mode, row in enumerate(TABLE4, start=1):
        paper_speed = float(row["forward_critical_speed_rad_s"])
        paper_stress = float(row["max_reduced_stress_MPa"]) * 1e6
        speed, log_dec = damped.forward[mode - 1], damped.forward_log_dec[mode - 1]
        half_power = log_dec / math.pi * speed  # 2 zeta Omega
        at_paper = rb.shaft_stresses(rotor, paper_speed)
        at_critical = rb.shaft_stresses(rotor, speed)
        peak_speed, peak_stress = stress_peak(rotor, speed, 3 * half_power)
        info = {
            "mode": mode,
            "paper_speed": paper_speed,
            "damped_critical_speed": speed,
            "log_dec": log_dec,
            "half_power_width": half_power,
            "offset_in_widths": (paper_speed - speed) / half_power,
            "x_at_paper_speed": at_paper.x_max,
            "x_at_critical": at_critical.x_max,
            "peak_speed": peak_speed,
            "peak_stress": peak_stress,
        }
        reason = (
            f"ours/paper = {at_critical.max_reduced / paper_stress:.3g} at our damped critical "
            f"speed; the ratio varies from mode to mode, so no unit or scale slip explains it"
        )
        rows.append(
            table4_record.add(
                "at the paper's speed",
                f"mode F{mode}: {paper_speed:g} rad/s (paper)",
                "max reduced stress",
                paper_stress,
                at_paper.max_reduced,
                STRESS_TOLERANCE,
                unit="Pa",
                expected="not met",
                reason=(
                    f"the paper's speed is {info['offset_in_widths']:+.1f} half-power widths "
                    f"from our resonance; " + reason
                ),
                extra=info,
            )
        )
        rows.append(
            table4_record.add(
                "at our damped critical speed",
                f"mode F{mode}: {speed:.3f} rad/s (ours)",
                "max reduced stress",
                paper_stress,
                at_critical.max_reduced,
                STRESS_TOLERANCE,
                unit="Pa",
                expected="not met",
                reason=reason,
                extra=info,
            )
        )
        rows.append(
            table4_record.add(
                "at our stress peak",
                f"mode F{mode}: {peak_speed:.3f} rad/s (ours)",
                "max reduced stress",
                paper_stress,
                peak_stress,
                STRESS_TOLERANCE,
                unit="Pa",
                expected="not met",
                reason=reason,
                extra=info,
            )
        )
        for what, result, at in (
            ("paper's speed", at_paper, paper_speed),
            ("damped critical speed", at_critical, speed),
        ):
            rows.append(
                table4_record.add(
                    "independent check",
                    f"mode F{mode}: at the {what}, x = {result.x_max:g} m",
                    "max reduced stress vs multiple shooting",
                    shooting_stress(rotor, at, result.x_max),
                    result.max_reduced,
                    SHOOTING_TOLERANCE,
                    unit="Pa",
                )
            )
        # The peak of the stress is within a fraction of a half-power width of the
        # damped critical speed: the resonance is where the stress is largest.
        assert abs(peak_speed - speed) < half_power
        assert peak_stress >= at_critical.max_reduced * (1 - 1e-9)
    table4_record.check(rows)
