"""Write docs/validation.md (and its plot) from the results the validation tests record.

Usage::

    python -m pytest tests/validation -m ""  # records tests/artifacts/validation/*.json
    python tools/make_report.py              # writes docs/validation.md, docs/*.png

(``-m ""`` includes the ROSS cross-checks, which the default run leaves out.)
``--run-tests`` runs the validation tests first, ROSS's included. Every number in the document comes
from those JSON files (written by validation_tools.Record); the prose around them
is this script's, with the numbers filled in. Do not edit docs/validation.md by hand.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
VALIDATION = ROOT / "tests" / "validation"
ARTIFACTS = Path(
    os.environ.get("ROTORBEAM_VALIDATION_ARTIFACTS") or ROOT / "tests" / "artifacts" / "validation"
)
DOCS = ROOT / "docs"
PLOT = "validation_ross_convergence.png"
TABLES = (
    "closed_forms_shaft",
    "closed_forms_jeffcott",
    "friswell",
    "kandouci2024_tables",
    "tan2021",
    "kandouci2024_table4",
    "ross",
    "ross_aniso",
    "ross_api684",
    "ross_compressor",
    "random_rotors",
)
#: Tables longer than this are summarised by (group, case), all rows in a <details> block.
COLLAPSE = 60


# ------------------------------------------------------------------ formatting


def g(value, digits: int = 7) -> str:
    if value is None:
        return "—"
    if isinstance(value, str):
        return value
    if value == 0:
        return "0"
    return f"{value:.{digits}g}"


def e(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, float) and not math.isfinite(value):
        return "—"
    return f"{value:.1e}"


def pct(value, digits: int = 2) -> str:
    return "—" if value is None else f"{value:+.{digits}%}"


def status(row: dict) -> str:
    text = row["status"]
    if text == "met":
        return "met"
    if text == "not met (expected)":
        return f"**not met** — {row['reason']}" if row.get("reason") else "**not met**"
    return f"**{text}**"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def unit(row: dict, value=0.0) -> str:
    return f" {row['unit']}" if row.get("unit") and value is not None else ""


def row_cells(row: dict) -> list[str]:
    return [
        row["group"],
        row["case"],
        row["quantity"],
        g(row["reference"]) + unit(row, row["reference"]),
        g(row["ours"]) + unit(row, row["ours"]),
        e(row["error"]),
        e(row["tolerance"]),
        status(row),
    ]


FULL_HEADER = [
    "group",
    "case",
    "quantity",
    "reference",
    "ours",
    "rel. error",
    "tolerance",
    "status",
]


def ratio(row: dict) -> float:
    if row["error"] is None or not row["tolerance"]:
        return math.inf
    return row["error"] / row["tolerance"]


def summarised(rows: list[dict]) -> str:
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for row in rows:
        groups[(row["group"], row["case"])].append(row)
    cells = []
    for (group, case), members in groups.items():
        worst = max(members, key=lambda r: (r["status"] != "met", ratio(r)))
        counts = defaultdict(int)
        for r in members:
            counts[r["status"]] += 1
        state = ", ".join(f"{n} {s}" for s, n in counts.items())
        if any(r["status"] not in ("met", "not met (expected)") for r in members):
            state = f"**{state}**"
        cells.append(
            [
                group,
                case,
                str(len(members)),
                worst["quantity"],
                g(worst["reference"]) + unit(worst, worst["reference"]),
                g(worst["ours"]) + unit(worst, worst["ours"]),
                e(worst["error"]),
                e(worst["tolerance"]),
                f"{ratio(worst):.3g}" if math.isfinite(ratio(worst)) else "—",
                state,
            ]
        )
    header = [
        "group",
        "case",
        "cases",
        "worst case (largest error/tolerance)",
        "reference",
        "ours",
        "rel. error",
        "tolerance",
        "max error / tolerance",
        "status",
    ]
    return table(header, cells)


def rows_table(rows: list[dict]) -> str:
    if len(rows) <= COLLAPSE:
        return table(FULL_HEADER, [row_cells(r) for r in rows])
    return (
        summarised(rows)
        + "\n<details><summary>All "
        + str(len(rows))
        + " cases</summary>\n\n"
        + table(FULL_HEADER, [row_cells(r) for r in rows])
        + "\n</details>\n"
    )


def counts(data: dict) -> tuple[int, int, int, int]:
    rows = data["rows"]
    met = sum(r["status"] == "met" for r in rows)
    expected = sum(r["status"] == "not met (expected)" for r in rows)
    return len(rows), met, expected, len(rows) - met - expected


def header_block(data: dict) -> str:
    out = f"Source: {data['source']}.\n\n"
    for note in data["notes"]:
        out += f"- {note}\n"
    if data.get("skipped"):
        out += f"\n**Skipped:** {data['skipped']}\n"
    return out + "\n"


# ------------------------------------------------------------- special tables


def paper_layout(rows: list[dict], key, columns) -> str:
    """Rows of (table, case, direction, method) with the four modes side by side."""
    grouped: dict[tuple, dict[int, dict]] = defaultdict(dict)
    order = []
    for row in rows:
        k = key(row)
        if k not in grouped:
            order.append(k)
        grouped[k][row["extra"]["mode"]] = row
    cells = []
    for k in order:
        modes = grouped[k]
        line = list(k)
        for mode in range(1, 5):
            line.append(columns(modes[mode]))
        worst = max(modes.values(), key=lambda r: r["error"])
        line.append(e(worst["tolerance"]))
        line.append("met" if all(r["status"] == "met" for r in modes.values()) else "**no**")
        cells.append(line)
    return cells


def kandouci_section(data: dict) -> str:
    rows = data["rows"]

    def key(row):
        x = row["extra"]
        return (
            x["table"],
            f"{x['k']:.0e}",
            g(x["c"]),
            "considered" if x["shaft_gm"] else "neglected",
            row["quantity"][0],
            x["method"],
        )

    def cell(row):
        difference = (row["ours"] - row["reference"]) / row["reference"]
        return f"{row['reference']:.3f} / {row['ours']:.3f} / {pct(difference)}"

    cells = paper_layout(rows, key, cell)
    out = "Each mode cell: paper / ours / (ours - paper) / paper, rad/s.\n\n"
    out += table(
        [
            "Table",
            "k (N/m)",
            "c (N s/m)",
            "shaft GM",
            "dir.",
            "reading",
            "mode 1",
            "mode 2",
            "mode 3",
            "mode 4",
            "tolerance",
            "all met",
        ],
        cells,
    )
    # Systematic pattern: the range of differences by bearing stiffness and mode.
    cells = []
    by_k = defaultdict(lambda: defaultdict(list))
    for row in rows:
        x = row["extra"]
        by_k[x["k"]][x["mode"]].append((row["ours"] - row["reference"]) / row["reference"])
    for k in sorted(by_k):
        line = [f"{k:.0e}"]
        for mode in range(1, 5):
            values = by_k[k][mode]
            line.append(f"{pct(min(values))} to {pct(max(values))}")
        cells.append(line)
    worst = max(rows, key=lambda r: r["error"])
    above = sum(r["ours"] > r["reference"] for r in rows)
    out += (
        f"\n{len(rows)} entries, worst relative difference {worst['error']:.2%} "
        f"({worst['case']}, {worst['quantity']}), all within the 1 % tolerance; ours are "
        f"above the paper's in {above} of the {len(rows)}. The differences are systematic, "
        "not scattered. Range of (ours - paper) / paper by bearing stiffness and mode, over "
        "directions, damping, readings and the shaft's gyroscopic moment:\n\n"
        + table(["k (N/m)", "mode 1", "mode 2", "mode 3", "mode 4"], cells)
        + "\nOn mode 1 the offset grows with the bearing stiffness ("
        + ", ".join(
            f"{pct(sum(by_k[k][1]) / len(by_k[k][1]))} on average at k = {k:.0e} N/m"
            for k in sorted(by_k)
        )
        + "), that is, as the shaft rather than the bearings comes to carry the mode's "
        "strain energy, and it is about the same forward and backward, with and without "
        "the shaft's gyroscopic moment and for both damping values: the signature of a "
        "small difference in the shaft (the inferred diameters of docs/theory.md section 7; "
        "the paper's Figure 4 is not in the text), not of a root-finding error, which "
        "would not repeat across readings and cases. Nothing is tuned to remove it.\n\n"
    )
    out += reading_spread(rows) + gyroscopic_effect(rows)
    return out


def reading_spread(rows: list[dict]) -> str:
    """RP against Eq.(50) in the paper and in ours: the paper's own root search."""
    index = {}
    for row in rows:
        x = row["extra"]
        index[(x["table"], x["c"], x["shaft_gm"], x["direction"], x["method"], x["mode"])] = row
    cells, raw = [], []
    for (table_, c, gm, direction, method, mode), rp in sorted(index.items()):
        if method != "RP" or table_ != "2":
            continue
        eq = index.get((table_, c, gm, direction, "Eq50", mode))
        if eq is None:
            continue
        paper = (rp["reference"] - eq["reference"]) / eq["reference"]
        ours = (rp["ours"] - eq["ours"]) / eq["ours"]
        raw.append((c, direction, mode, paper, ours))
        cells.append([g(c), direction, str(mode), pct(paper, 3), pct(ours, 3)])
    if not cells:
        return ""
    lines = []
    for c in sorted({r[0] for r in raw}):
        members = [r for r in raw if r[0] == c]
        paper = max(members, key=lambda r: abs(r[3]))
        ours = max(members, key=lambda r: abs(r[4]))
        lines.append(
            f"with c = {g(c)} N s/m the paper's two readings differ by up to "
            f"{pct(paper[3], 3)} ({paper[1]} {paper[2]}) and ours by up to "
            f"{pct(ours[4], 3)} ({ours[1]} {ours[2]})"
        )
    return (
        "**Two readings of the same damped critical speed.** The paper's RP (peak of "
        "the response at disk 1) and Eq.(50) (minimum of |Delta|) columns, against our two "
        "readings of our own model: "
        + "; ".join(lines)
        + ". The lighter the damping, the closer the two readings must come (both tend to "
        "the undamped root), so a spread of the paper's at light damping that ours does not "
        "show measures the paper's root search, not the model.\n\n"
        + table(
            [
                "c (N s/m)",
                "dir.",
                "mode",
                "paper (RP - Eq50)/Eq50",
                "ours (peak - min-delta)/min-delta",
            ],
            cells,
        )
        + "\n"
    )


def gyroscopic_effect(rows: list[dict]) -> str:
    """Effect of the shaft's gyroscopic moment: considered minus neglected, paper and ours."""
    index = {}
    for row in rows:
        x = row["extra"]
        index[
            (x["table"], x["k"], x["c"], x["shaft_gm"], x["direction"], x["method"], x["mode"])
        ] = row
    cells, raw = [], []
    for (table_, k, c, gm, direction, method, mode), on in sorted(index.items()):
        if not gm:
            continue
        off = index.get((table_, k, c, False, direction, method, mode))
        if off is None:
            continue
        paper = (on["reference"] - off["reference"]) / off["reference"]
        ours = (on["ours"] - off["ours"]) / off["ours"]
        raw.append((paper, ours))
        cells.append(
            [table_, f"{k:.0e}", g(c), direction, method, str(mode), pct(paper, 3), pct(ours, 3)]
        )
    if not cells:
        return ""
    same = sum((a > 0) == (b > 0) for a, b in raw)
    gap = 100 * max(abs(a - b) for a, b in raw)
    return (
        "**Effect of the shaft's gyroscopic moment** ((considered - neglected) / "
        "neglected, for the readings the paper gives both ways). The sign agrees in "
        f"{same} of {len(cells)} entries (the shaft's gyroscopic moment raises the forward "
        "and lowers the backward speeds, most on the fourth forward mode); the sizes "
        f"differ by up to {gap:.2f} percentage points.\n\n"
        + table(["Table", "k", "c", "dir.", "reading", "mode", "paper", "ours"], cells)
        + "\n"
    )


def friswell_section(data: dict) -> str:
    rows = data["rows"]
    book = [r for r in rows if r["group"].startswith("example")]
    converged = [r for r in rows if r["group"] == "converged FE"]
    worst = max(book, key=lambda r: r["error"])
    disc = max(
        book,
        key=lambda r: abs(r["extra"]["six_element"] - r["extra"]["fe_inf"]) / abs(r["reference"]),
    )
    fe_error = abs(disc["extra"]["six_element"] - disc["extra"]["fe_inf"]) / abs(disc["reference"])
    best = max(converged, key=lambda r: r["error"])
    out = rows_table(rows)
    out += (
        "\nThe printed six-element values (the book's, and ROSS's log decrements) differ "
        f"from ours by up to {worst['error']:.2e} ({worst['group']}, {worst['case']}, "
        f"{worst['quantity']}), which is the six-element model's own discretisation error "
        f"(up to {fe_error:.2e}, {disc['group']}, {disc['quantity']}) plus the rounding of "
        "the printed digits: the ratio error/tolerance is close to 1 wherever the rounding "
        "happens to add to the discretisation error, as the triangle inequality behind the "
        "tolerance allows. The converged finite-element models agree with ours to "
        f"{best['error']:.1e} at worst.\n\n"
    )
    return out


def tan_section(data: dict) -> str:
    rows = data["rows"]

    def key(row):
        case = row["case"]
        return (case.split(":")[0].replace("Table ", ""), case.split(": ")[1], row["quantity"][0])

    def cell(row):
        tim = row["extra"]["timoshenko"]
        return (
            f"{row['reference']:.3f} / {row['ours']:.3f} / "
            f"{pct((row['ours'] - row['reference']) / row['reference'])} "
            f"(Tim. {pct((tim - row['reference']) / row['reference'])})"
        )

    cells = paper_layout(rows, key, cell)
    worst = max(rows, key=lambda r: r["error"])
    worst_tim = max(
        rows, key=lambda r: abs(r["extra"]["timoshenko"] - r["reference"]) / r["reference"]
    )
    tim_error = (worst_tim["extra"]["timoshenko"] - worst_tim["reference"]) / worst_tim["reference"]
    mean = sum((r["ours"] - r["reference"]) / r["reference"] for r in rows) / len(rows)
    shear = defaultdict(list)
    for r in rows:
        shear[r["quantity"].split()[0]].append((r["extra"]["timoshenko"] - r["ours"]) / r["ours"])
    largest = min(shear, key=lambda q: min(shear[q]))
    return (
        "Each mode cell: Tan / ours (Rayleigh beam) / difference, and in brackets our "
        "Timoshenko answer's difference from Tan.\n\n"
        + table(
            [
                "Table",
                "case",
                "dir.",
                "mode 1",
                "mode 2",
                "mode 3",
                "mode 4",
                "tolerance",
                "all met",
            ],
            cells,
        )
        + f"\nOur Rayleigh beam is above Tan's values by {pct(mean)} on average (worst "
        f"{worst['error']:.2%}, {worst['case']}, {worst['quantity']}): Tan's model "
        "behaves like a Rayleigh beam about 2 % softer (E ~ 206 GPa), as docs/theory.md "
        "section 7 found; nothing is tuned to remove that. Shear deformation, which Tan's "
        "Rayleigh elements leave out, lowers our critical speeds by up to "
        f"{pct(min(shear[largest]))} ({largest}, Timoshenko against Rayleigh), so against "
        f"our Timoshenko beam the difference from Tan reaches {pct(tim_error)} "
        f"({worst_tim['case']}, {worst_tim['quantity'].split()[0]}), as the paper says.\n\n"
    )


def table4_section(data: dict) -> str:
    rows = data["rows"]
    by = defaultdict(dict)
    for row in rows:
        by[row["extra"].get("mode") or row["case"]][row["group"]] = row
    cells = []
    checks = [r for r in rows if r["group"] == "independent check"]
    for mode in sorted(k for k in by if isinstance(k, int)):
        groups = by[mode]
        paper = groups["at the paper's speed"]
        x = paper["extra"]
        crit = groups["at our damped critical speed"]
        peak = groups["at our stress peak"]
        mpa = 1e-6
        cells.append(
            [
                f"F{mode}",
                f"{x['paper_speed']:.3f}",
                f"{paper['reference'] * mpa:.4g}",
                f"{paper['ours'] * mpa:.4g} ({paper['ours'] / paper['reference']:.3g}x)",
                f"{x['damped_critical_speed']:.3f}",
                f"{x['offset_in_widths']:+.1f}",
                f"{crit['ours'] * mpa:.4g} ({crit['ours'] / crit['reference']:.3g}x)",
                f"{peak['ours'] * mpa:.4g} at {x['peak_speed']:.3f}",
                f"{x['x_at_critical']:g}",
                "**not reproduced**" if paper["status"] != "met" else "met",
            ]
        )
    worst_check = max(checks, key=lambda r: r["error"]) if checks else None
    out = table(
        [
            "mode",
            "paper's speed (rad/s)",
            "paper (MPa)",
            "ours at the paper's speed (MPa)",
            "our damped critical speed (rad/s)",
            "paper's speed - ours, in half-power widths",
            "ours at our critical speed (MPa)",
            "ours, peak over speed (MPa at rad/s)",
            "x of the maximum (m)",
            "status",
        ],
        cells,
    )
    modes = sorted(k for k in by if isinstance(k, int))
    at_critical = [by[m]["at our damped critical speed"] for m in modes]
    at_paper = [by[m]["at the paper's speed"] for m in modes]
    first = at_paper[0]["extra"]
    shift = (first["paper_speed"] - first["damped_critical_speed"]) / first["damped_critical_speed"]
    spread = [r["ours"] / r["reference"] for r in at_critical]
    there = [r["ours"] / r["reference"] for r in at_paper]
    widths = [r["extra"]["offset_in_widths"] for r in at_paper]
    out += (
        f"\nTolerance {e(rows[0]['tolerance'])} (relative) on each stress. None of the "
        "four is reproduced, by far, and not because of where they are evaluated:\n\n"
        "- The paper evaluates at its own Eq.(50) critical speeds; for mode F1 that is "
        f"{pct(shift)} from our damped critical speed. Our resonances are sharp (half-power "
        "width 2 zeta Omega "
        + ", ".join(f"{r['extra']['half_power_width']:.3g}" for r in at_critical)
        + " rad/s for F1-F4), so the paper's speeds are "
        + ", ".join(f"{w:+.1f}" for w in widths)
        + " half-power widths from our resonances: F1 and F2 of our rotor are off "
        "resonance there and their stress is far below its peak. Hence both columns.\n"
        "- At our own damped critical speeds, which are the peaks of the stress to a "
        "fraction of a width, our stresses are "
        + ", ".join(f"{x:.3g}" for x in spread)
        + " times the paper's for F1-F4. F3 and F4 are broad resonances, where the "
        "evaluation speed hardly matters (ours at the paper's speeds: "
        + ", ".join(f"{x:.3g}" for x in there[2:])
        + " times the paper's). A unit or scale slip would give one factor for every mode; "
        "these vary by two orders of magnitude.\n"
        "- Even at the paper's speeds, with our F1 and F2 off resonance, ours are "
        + ", ".join(f"{x:.3g}" for x in there[:2])
        + " times the paper's. Evaluated at its own critical speeds the paper's rotor is "
        "at resonance, where the stress is largest, yet its values lie below what our "
        "rotor gives even off resonance. We cannot tell what the paper computed (its "
        "Figs. 12-13 are not in the text dump).\n"
        "- Our stresses are right for our model: at every speed above they agree with the "
        "independent multiple-shooting solution of tests/reference.py (the station states "
        "found without rotorbeam's field basis or solvers) to "
        + (f"{worst_check['error']:.1e}" if worst_check else "—")
        + " relative (tolerance 1e-8), and the stress formulas are checked against statics "
        "in tests/analysis/test_stress.py.\n\n"
        "Nothing is tuned to approach the paper's values.\n\n"
    )
    return out


# -------------------------------------------------------------------- ROSS


def ross_section(data: dict) -> str:
    out = header_block(data)
    if data.get("skipped"):
        return out
    runner = data["extra"].get("runner", {})
    rows = data["rows"]
    out += (
        f"ROSS {runner.get('ross_version', '?')} on Python {runner.get('python', '?')} "
        f"(numpy {runner.get('numpy', '?')}), all runs in one call of the runner: "
        f"{runner.get('elapsed_s', float('nan')):.0f} s, of which "
        f"{runner.get('import_s', float('nan')):.0f} s importing ROSS.\n\n"
    )
    frequencies = [
        r for r in rows if "whirl frequency" in r["group"] or "critical speed" in r["group"]
    ]
    if frequencies:
        by_mesh = defaultdict(list)
        for r in frequencies:
            by_mesh[(r["group"].split(":")[0], tuple(r["extra"]["meshes"]))].append(r)
        out += (
            "**Agreement on frequencies.** ROSS on its finer mesh against ours, and the "
            "Richardson extrapolation of its two meshes against ours (whirl frequencies "
            "and undamped critical speeds together):\n\n"
        )
        cells = []
        for (model, meshes), members in by_mesh.items():
            cells.append(
                [
                    model,
                    f"{meshes[1]} (and {meshes[0]})",
                    str(len(members)),
                    e(max(r["error"] for r in members)),
                    e(max(r["extra"]["richardson_error"] for r in members)),
                ]
            )
        out += table(
            [
                "model",
                "elements per segment",
                "values",
                "max |ROSS - ours| / ours",
                "max |Richardson - ours| / ours",
            ],
            cells,
        )
        errors = sorted(r["error"] for r in frequencies)
        worst = max(frequencies, key=lambda r: r["error"])
        rich = max(frequencies, key=lambda r: r["extra"]["richardson_error"])
        below = sum(x <= 1e-6 for x in errors)
        median = errors[len(errors) // 2]
        out += (
            f"\nOn the finer meshes, {below} of the {len(errors)} frequencies agree with "
            f"ours to 1e-6 or better (median {e(median)}); the largest difference, "
            f"{e(worst['error'])}, is {worst['group']} {worst['quantity']}, the highest "
            "mode of its model, and it falls by 4 per halving of the elements (the series "
            "below). Richardson extrapolation of ROSS's two meshes removes the h^2 term and "
            f"agrees with ours to {e(rich['extra']['richardson_error'])} at worst "
            f"({rich['group']} {rich['quantity']}). Converged finite elements and the exact "
            "answer agree to about 1e-6, as they must.\n\n"
        )
    out += rows_table([r for r in rows if r["group"] != "mesh series (paper rotor)"])
    series = data["extra"].get("series")
    if series:
        out += (
            "\n**Mesh refinement series** (paper's rotor, k = 1e8 N/m, c = 1e4 N s/m, "
            "Cowper's shear coefficient): relative error of ROSS against ours.\n\n"
        )
        keys = list(series)
        ns = series[keys[0]]["n"]
        cells = []
        for k in keys:
            errs = [abs(v) for v in series[k]["error"]]
            order = (
                math.log2(errs[-2] / errs[-1]) if errs[-1] > 0 and errs[-2] > 0 else float("nan")
            )
            cells.append([k, g(series[k]["ours"], 9)] + [e(v) for v in errs] + [f"{order:.2f}"])
        out += table(
            ["quantity", "ours (rad/s)"] + [f"n = {n}" for n in ns] + ["order 16->32"], cells
        )
        at8 = {k: abs(v["error"][v["n"].index(8)]) for k, v in series.items() if 8 in v["n"]}
        within = sorted(k for k, v in at8.items() if v <= 1e-5)
        beyond = sorted((k for k in at8 if k not in within), key=lambda k: -at8[k])
        orders = [
            math.log2(abs(v["error"][-2]) / abs(v["error"][-1]))
            for v in series.values()
            if abs(v["error"][-1]) > 0
        ]
        out += (
            f"\n![ROSS's error against ours as its mesh is refined]({PLOT})\n\n"
            f"The error falls like h^2 (observed order {min(orders):.2f} to {max(orders):.2f} "
            "from 16 to 32 elements per segment), the rate of ROSS's Timoshenko element "
            "(its shear strain is constant in each element), towards our answer: it "
            "converges to the exact value, not to a nearby one. Its critical speeds are all "
            "above ours, as Rayleigh-Ritz upper bounds must be (asserted). At 8 elements per "
            f"segment {len(within)} of the {len(at8)} quantities are within 1e-5 of ours; "
            "the rest are the highest modes: "
            + ", ".join(f"{k} ({e(at8[k])})" for k in beyond)
            + ".\n\n"
        )
    return out


def ross_aniso_section(data: dict) -> str:
    """Anisotropic cross-coupled supports over speed: ROSS on 8, 16, 32 elements."""
    out = header_block(data)
    if data.get("skipped"):
        return out
    runner = data["extra"].get("runner", {})
    out += (
        f"ROSS {runner.get('ross_version', '?')}, all meshes in one call of the runner: "
        f"{runner.get('elapsed_s', float('nan')):.0f} s.\n\n"
    )
    cells = []
    for r in data["rows"]:
        extra = r["extra"]
        orders = extra.get("orders", [])
        cells.append(
            [
                r["group"],
                r["case"],
                r["quantity"],
                g(r["ours"], 9),
                *[e(v) for v in extra.get("errors", [])],
                " / ".join("—" if v is None else f"{v:.2f}" for v in orders),
                e(extra.get("richardson_error")),
                e(r["tolerance"]),
                r["status"],
            ]
        )
    meshes = data["rows"][0]["extra"].get("meshes", []) if data["rows"] else []
    out += table(
        ["group", "case", "quantity", "ours"]
        + [f"error n = {n}" for n in meshes]
        + ["orders", "Richardson error", "tolerance", "status"],
        cells,
    )
    return out


def ross_api684_section(data: dict) -> str:
    """ROSS's run_ucs and run_level1 against the critical speed map and Level I."""
    out = header_block(data)
    if data.get("skipped"):
        return out
    extra = data["extra"]
    runner = extra.get("runner", {})
    rows = data["rows"]
    out += (
        f"ROSS {runner.get('ross_version', '?')}, all meshes in one call of the runner: "
        f"{runner.get('elapsed_s', float('nan')):.0f} s, of which "
        f"{runner.get('import_s', float('nan')):.0f} s importing ROSS.\n\n"
    )
    pencil = [r for r in rows if r["group"] == "ROSS run_ucs vs ROSS matrices"]
    if pencil:
        worst = max(pencil, key=lambda r: r["error"])
        out += (
            "**What ROSS's UCS computes.** `run_ucs(synchronous=True)` agrees with the forward "
            "synchronous critical speeds of ROSS's own assembled matrices on the same supports "
            f"(K - Omega^2 (M - jG)) to {e(worst['error'])} at worst over the "
            f"{len(pencil)} values ({worst['case']}): it is the API 684 map. "
        )
    rest = extra.get("ucs_at_rest")
    if rest:
        ratios = [
            abs(a - b) / b
            for row_a, row_b in zip(rest["at_rest"], rest["synchronous"], strict=True)
            for a, b in zip(row_a, row_b, strict=True)
        ]
        out += (
            "Its default, `synchronous=False`, is `run_modal(speed=0)`: the natural "
            "frequencies at rest, without the gyroscopic effect, a different quantity, "
            f"{100 * min(ratios):.2g} % to {100 * max(ratios):.2g} % away from the forward "
            "critical speeds on this rotor (its disks' polar inertia; "
            f"{rest['elements_per_segment']} elements per segment); not compared. "
        )
    out += (
        "ROSS's intersections with constant bearings are the vertical line k = const (the map's "
        "own values there), so they are not compared; rotorbeam intersects only tabulated "
        "bearing curves.\n\n"
    )
    ucs = [r for r in rows if r["group"] == "critical speed map"]
    if ucs:
        meshes = ucs[0]["extra"]["meshes"]
        by_k: dict[str, list[dict]] = defaultdict(list)
        for r in ucs:
            by_k[r["quantity"].split(" at ")[1]].append(r)
        cells = []
        for k, members in by_k.items():
            cells.append(
                [
                    k,
                    ", ".join(g(r["ours"], 9) for r in members),
                    *[e(max(r["extra"]["errors"][i] for r in members)) for i in range(len(meshes))],
                    e(max(r["extra"]["richardson_error"] for r in members)),
                    f"{max(r['error'] / r['tolerance'] for r in members):.3g}",
                    ", ".join(sorted({r["status"] for r in members})),
                ]
            )
        out += (
            "**Critical speed map.** Forward undamped critical speeds 1 to 4 per support "
            "stiffness (ours), and the largest relative error of ROSS's `run_ucs` over the "
            "four modes on each mesh:\n\n"
        )
        out += table(
            ["support stiffness", "ours, modes 1-4 (rad/s)"]
            + [f"max error n = {n}" for n in meshes]
            + ["max Richardson error", "max error / tolerance", "status"],
            cells,
        )
        orders = [r["extra"]["orders"][-1] for r in ucs if r["extra"].get("shrinks")]
        if orders:
            out += (
                f"\nROSS's error falls like h^2 towards ours (observed order 16 -> 32 from "
                f"{min(orders):.2f} to {max(orders):.2f} where it is above round-off), and "
                "its values lie above ours, as finite-element upper bounds must.\n\n"
            )
    level = [r for r in rows if r["group"] == "Level I"]
    if level:
        meshes = level[0]["extra"]["meshes"]
        out += (
            "**Level I.** ROSS's `run_level1` (log decrement of its first non-backward mode; "
            "here the lowest forward lateral mode at every Q, asserted) and Q_0 found on "
            "ROSS's model, against `level1_stability`. Errors relative to ours (absolute "
            "for the log decrements):\n\n"
        )
        cells = []
        for r in level:
            absolute = "log decrement" in r["quantity"]
            scale = abs(r["ours"]) if absolute and r["ours"] else 1.0
            cells.append(
                [
                    r["quantity"],
                    g(r["ours"], 9) + unit(r, r["ours"]),
                    *[e(v * scale) for v in r["extra"]["errors"]],
                    " / ".join(
                        "—" if v is None or not math.isfinite(v) else f"{v:.2f}"
                        for v in r["extra"]["orders"]
                    ),
                    e(r["tolerance"] * scale),
                    r["status"],
                ]
            )
        out += table(
            ["quantity", "ours"]
            + [f"error n = {n}" for n in meshes]
            + ["orders", "tolerance", "status"],
            cells,
        )
        decs = [r for r in level if "log decrement" in r["quantity"]]
        coarse = max(r["extra"]["errors"][0] * abs(r["ours"]) for r in decs)
        q_0 = next((r for r in level if r["quantity"] == "Q_0"), None)
        out += (
            f"\nThe log decrements agree to {e(coarse)} absolute or better already on "
            f"{meshes[0]} elements per segment, inside the eigenvalues' round-off allowance "
            "(2 pi 1e-8), so their orders are noise; the frequencies converge at h^2 "
            "(asserted)"
            + (
                ", and Q_0 with them (orders "
                + " / ".join(f"{v:.2f}" for v in q_0["extra"]["orders"])
                + ")"
                if q_0
                else ""
            )
            + ".\n"
        )
    return out


def plot_series(data: dict, path: Path) -> bool:
    series = (data or {}).get("extra", {}).get("series")
    if not series:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, prefix, title in (
        (axes[0], "critical", "undamped critical speeds"),
        (axes[1], "whirl", "whirl frequencies at 1000 rad/s"),
    ):
        for key, entry in series.items():
            if not key.startswith(prefix):
                continue
            n = entry["n"]
            err = [max(abs(v), 1e-16) for v in entry["error"]]
            label = key.replace(prefix + " ", "").replace(" at 1000 rad/s", "")
            ax.loglog(
                n, err, "o-", ms=3, lw=1, label=label if prefix == "critical" else f"mode {label}"
            )
        n = [1, 32]
        ax.loglog(n, [2e-3, 2e-3 / 32**2], "k--", lw=1, label="slope -2 (h^2)")
        ax.set_xticks([1, 2, 4, 8, 16, 32], ["1", "2", "4", "8", "16", "32"])
        ax.set_xlabel("ROSS elements per shaft segment")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    axes[0].set_ylabel("|ROSS - rotorbeam| / rotorbeam")
    fig.suptitle("ROSS 3.1 converging to the exact answer (Kandouci et al. rotor, Cowper shear)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return True


def random_section(data: dict) -> str:
    rows = data["rows"]
    out = header_block(data)
    if not rows:
        return out + "No random models ran.\n\n"
    seeds = sorted({r["extra"]["seed"] for r in rows if r["group"] != "known bug"})
    failed = [r for r in rows if r["status"] not in ("met", "not met (expected)")]
    lines = []
    for group in ("critical speeds", "unbalance response"):
        members = [r for r in rows if r["group"] == group]
        if not members:
            continue
        worst = max(members, key=lambda r: r["error"])
        tight = max(members, key=ratio)
        lines.append(
            [
                group,
                str(len(members)),
                e(worst["error"]) + f" (seed {worst['extra']['seed']})",
                f"{ratio(tight):.2f} (seed {tight['extra']['seed']})",
                str(sum(r["status"] != "met" for r in members)),
            ]
        )
    out += (
        f"{len(seeds)} models (seeds {seeds[0]}..{seeds[-1]}) in this run; "
        f"{len(failed)} failing checks.\n\n"
        + table(["check", "models", "worst rel. error", "largest error/tolerance", "failed"], lines)
    )
    out += (
        "\n<details><summary>Every model</summary>\n\n"
        + table(FULL_HEADER, [row_cells(r) for r in rows])
        + "\n</details>\n\n"
    )
    return out


# --------------------------------------------------------------------- main


def load() -> dict[str, dict]:
    found = {}
    for name in TABLES:
        path = ARTIFACTS / f"{name}.json"
        if path.exists():
            found[name] = json.loads(path.read_text(encoding="utf-8"))
    return found


def write(results: dict[str, dict]) -> str:
    envs = [d["environment"] for d in results.values()]
    dates = sorted(env["date"] for env in envs)
    commits = sorted({env["commit"] for env in envs})
    env = envs[-1] if envs else {}
    out = [
        "# Validation\n",
        "<!-- Generated by tools/make_report.py from "
        "tests/artifacts/validation/*.json; do not edit. -->\n",
        "rotorbeam against references that rotordynamics users already trust: closed "
        "forms, a textbook, the method's paper and the finite-element model it was "
        "compared with, the open-source code ROSS, and random rotors against a "
        "finite-element reference. Every number below was recorded by the test suite "
        '(`python -m pytest tests/validation -m ""`, which writes '
        "`tests/artifacts/validation/*.json`) and this page was generated from those "
        "records by `python tools/make_report.py`; the tolerance of every "
        "case is justified by its reference's own accuracy, given with each table.\n",
        f"Produced {dates[0] if dates else '?'}"
        + (f" to {dates[-1]}" if len(dates) > 1 and dates[-1] != dates[0] else "")
        + f" from commit {', '.join(commits)}; rotorbeam {env.get('rotorbeam', '?')}, Python "
        f"{env.get('python', '?')}, numpy {env.get('numpy', '?')}, scipy {env.get('scipy', '?')}, "
        f"{env.get('platform', '?')}.\n",
        "## Summary\n",
    ]
    summary = []
    for name in TABLES:
        data = results.get(name)
        if data is None:
            summary.append([name, "not run", "", "", "", ""])
            continue
        n, met, expected, failed = counts(data)
        ratios = [ratio(r) for r in data["rows"] if r["status"] == "met"]
        summary.append(
            [
                f"[{data['title']}](#{anchor(data['title'])})",
                "skipped" if data.get("skipped") else str(n),
                str(met),
                str(expected),
                f"**{failed}**" if failed else "0",
                f"{max(ratios):.3g}" if ratios else "—",
            ]
        )
    out.append(
        table(
            [
                "reference",
                "cases",
                "met",
                "not met (expected, with reason)",
                "failed",
                "largest error / tolerance among met",
            ],
            summary,
        )
    )
    out.append(
        "\nA case marked *not met* is a published value we do not reproduce, or a known "
        "rotorbeam bug (a strict xfail test), kept in the table with its reason.\n"
    )
    bugs = [
        r
        for d in results.values()
        for r in d["rows"]
        if r["status"] == "not met (expected)" and "bug" in r.get("reason", "")
    ]
    if bugs:
        out.append("\n**Known rotorbeam bugs found by this suite** (strict xfail tests):\n")
        out.append("")
        for r in bugs:
            out.append(f"- {r['case']}, {r['quantity']}: {r['reason']}.")
    sections = [
        ("closed_forms_shaft", None),
        ("closed_forms_jeffcott", None),
        ("friswell", friswell_section),
        ("kandouci2024_tables", kandouci_section),
        ("tan2021", tan_section),
        ("kandouci2024_table4", table4_section),
        ("ross", "ross"),
        ("ross_aniso", "ross_aniso"),
        ("ross_api684", "ross_api684"),
        ("ross_compressor", None),
        ("random_rotors", "random"),
    ]
    for name, special in sections:
        data = results.get(name)
        if data is None:
            out.append(f"\n## {name}\n\nNot run: no `{name}.json` in {ARTIFACTS}.\n")
            continue
        out.append(f"\n## {data['title']}\n")
        if special == "ross":
            out.append(ross_section(data))
            continue
        if special == "random":
            out.append(random_section(data))
            continue
        if special == "ross_aniso":
            out.append(ross_aniso_section(data))
            continue
        if special == "ross_api684":
            out.append(ross_api684_section(data))
            continue
        out.append(header_block(data))
        if special is not None:
            out.append(special(data))
            if name == "kandouci2024_table4":
                out.append(
                    "<details><summary>All cases</summary>\n\n"
                    + table(FULL_HEADER, [row_cells(r) for r in data["rows"]])
                    + "\n</details>\n"
                )
        else:
            out.append(rows_table(data["rows"]))
    out.append(
        "\n## Reproducing\n\n"
        '```\npython -m pytest tests/validation -m ""\n'
        "python tools/make_report.py\n```\n\n"
        f"The recorded validation modules ran for {elapsed(results):.0f} s in all "
        "(ROSS's one-time installation, about 70 s, not included). "
        "ROSS needs Python >= 3.13: `tools/ross_bridge.py` builds its own "
        "virtual environment (never the project's); the ROSS tests are marked `ross`, left "
        "out of the default run (`python -m pytest -m ross` runs them) and skipped, with "
        "the reason, where ROSS cannot be had. `ROTORBEAM_RANDOM_ROTORS=N` runs N random "
        "models instead of 40; a failing one is written to "
        "`tests/artifacts/validation/random_rotors/seed_<seed>.toml`.\n"
    )
    return "\n".join(out)


def elapsed(results: dict[str, dict]) -> float:
    """Wall time covered by the recorded modules (the union of their intervals), s."""
    intervals = sorted(tuple(d["interval"]) for d in results.values() if d.get("interval"))
    total, end = 0.0, -math.inf
    for a, b in intervals:
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def anchor(title: str) -> str:
    keep = [c.lower() if c.isalnum() else ("-" if c in " -" else "") for c in title]
    return "".join(keep)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run-tests", action="store_true", help="run the validation tests first")
    parser.add_argument("--output", type=Path, default=DOCS / "validation.md")
    args = parser.parse_args(argv)
    if args.run_tests:
        done = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-m", "", str(VALIDATION)], cwd=ROOT
        )
        if done.returncode not in (0, 1):
            return done.returncode
    results = load()
    if not results:
        print(
            f'no results in {ARTIFACTS}: run `python -m pytest tests/validation -m ""` first',
            file=sys.stderr,
        )
        return 2
    args.output.parent.mkdir(parents=True, exist_ok=True)
    plot_series(results.get("ross"), args.output.parent / PLOT)
    args.output.write_text(write(results), encoding="utf-8")
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
