"""The report page: one HTML file, standard library only (string templates).

The page needs no network: its figures are PNG files beside it in ``figures/``
(with SVG copies for print), its numbers are in ``data/``. One script of the
package's own, inlined, makes most figures interactive on screen from the numbers
embedded in the page (:mod:`rotorbeam.report.interactive`); without script, and in
print, the page shows the PNG. Every number in a table cell carries its exact value
in a ``data-value`` attribute.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from html import escape
from string import Template

import numpy as np

from rotorbeam import __version__
from rotorbeam.analysis.campbell import CRITICALLY_DAMPED_LOG_DEC
from rotorbeam.labels import branch_labels
from rotorbeam.plotting import API_MINIMUM_LOG_DEC
from rotorbeam.report import interactive
from rotorbeam.report.data import cell_text, data_files
from rotorbeam.report.figures import FigureSpec
from rotorbeam.report.notes import unstable_branches
from rotorbeam.report.records import ReportData
from rotorbeam.report.tables import Table, tables
from rotorbeam.results.shaft import StressDistribution

__all__ = ["SECTIONS", "highlights", "render_html", "format_value"]

#: Sections of the page: (id, heading), in reading order.
SECTIONS = (
    ("summary", "At a glance"),
    ("model", "Model"),
    ("critical-speeds", "Critical speeds"),
    ("campbell", "Campbell diagram"),
    ("magnetic", "Magnetic bearings"),
    ("response", "Unbalance response"),
    ("shaft", "Response along the shaft and mode shapes"),
    ("stresses", "Stresses"),
    ("static", "Static line and bearing loads"),
    ("frf", "Frequency responses"),
    ("torsion", "Torsional vibration"),
    ("api684", "API 684 / 617 assessment"),
    ("warnings", "Warnings and notes"),
)

PAGE = Template(
    """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="rotorbeam $version">
<title>$title</title>
<style>
$css
</style>
</head>
<body>
<header>
<h1>$heading</h1>
<p class="source">$source</p>
<nav><ol>
$nav
</ol></nav>
</header>
<main>
$body
</main>
<footer>
<p>Made by rotorbeam $version, an exact (mesh-free) rotordynamics library. $units The
numbers behind every table and figure are in <a href="data/report.json">data/</a>, in SI
units (each file says them).$interactive</p>
</footer>
$script
</body>
</html>
"""
)

CSS = """
:root { --ink: #1b1f24; --muted: #5b6570; --rule: #d6dbe0; --band: #f4f6f8; --accent: #1f77b4;
        --bad: #b3261e; --good: #2e7d32; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); background: #fff;
       font: 15px/1.5 "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif; }
header, main, footer { max-width: 1160px; margin: 0 auto; padding: 0 24px; }
header { padding-top: 20px; border-bottom: 1px solid var(--rule); }
h1 { font-size: 26px; margin: 0 0 4px; }
h2 { font-size: 21px; margin: 36px 0 8px; padding-top: 8px; border-top: 2px solid var(--ink); }
h3 { font-size: 16px; margin: 22px 0 6px; }
.source { color: var(--muted); margin: 0 0 10px; }
nav ol { display: flex; flex-wrap: wrap; gap: 4px 18px; padding: 0; margin: 0 0 12px;
         list-style: none; counter-reset: s; }
nav li { counter-increment: s; }
nav li::before { content: counter(s) ". "; color: var(--muted); }
a { color: var(--accent); }
p.lead { color: #333; max-width: 900px; }
.glance { display: grid; grid-template-columns: repeat(auto-fit, minmax(240px, 1fr)); gap: 10px;
          margin: 12px 0; }
.glance div { background: var(--band); border-left: 4px solid var(--accent); padding: 8px 12px; }
.glance div.bad { border-left-color: var(--bad); }
.glance div.good { border-left-color: var(--good); }
.glance b { display: block; font-size: 12px; text-transform: uppercase; letter-spacing: .04em;
            color: var(--muted); }
.glance span { font-size: 17px; }
.tablewrap { overflow-x: auto; margin: 8px 0 4px; }
table { border-collapse: collapse; font-size: 13px; }
caption { text-align: left; font-weight: bold; padding: 4px 0; }
th, td { padding: 3px 9px; border-bottom: 1px solid var(--rule); white-space: nowrap; }
th { background: var(--band); text-align: right; font-weight: 600; white-space: normal;
     vertical-align: bottom; min-width: 4em; max-width: 10em; }
th:first-child, td.text { text-align: left; }
td.text { white-space: normal; min-width: 6em; max-width: 26em; }
table.wide { font-size: 11.5px; }
table.wide th, table.wide td { padding: 2px 5px; }
table.wide th { min-width: 3em; max-width: 7em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.bad { color: var(--bad); font-weight: bold; }
td.good { color: var(--good); }
tbody tr:nth-child(even) { background: #fafbfc; }
p.note { font-size: 13px; color: var(--muted); margin: 2px 0 14px; max-width: 960px; }
figure { margin: 14px 0 22px; }
figure img { display: block; width: 100%; max-width: 1125px; height: auto;
             border: 1px solid var(--rule); }
figcaption { font-size: 13px; color: #333; margin-top: 4px; max-width: 960px; }
figcaption .files { color: var(--muted); }
ul.warnings li { margin: 4px 0; }
ul.warnings li.numerical { color: var(--bad); }
footer { color: var(--muted); font-size: 13px; border-top: 1px solid var(--rule);
         margin-top: 40px; padding-bottom: 30px; }
@media print { body { font-size: 11px; } h2 { break-before: page; }
               figure { break-inside: avoid; } }
""".strip()


def format_value(value: object) -> str:
    """How a table value is shown: six significant digits, "inf" unbounded, "–" none."""
    if value is None:
        return "–"
    if isinstance(value, float | np.floating):
        value = float(value)
        if math.isnan(value):
            return "–"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return f"{value:.6g}"
    return str(value)


#: A table of more columns than this is set smaller (class "wide") to fit the page.
WIDE_COLUMNS = 9


def _table(table: Table) -> str:
    head = "".join(f"<th>{escape(c)}</th>" for c in table.columns)
    body = []
    for row in table.rows:
        cells = []
        for value in row:
            if isinstance(value, float | int | np.number) and not isinstance(value, bool):
                exact = escape(cell_text(float(value)) or "nan")
                cells.append(
                    f'<td class="num" data-value="{exact}">{escape(format_value(value))}</td>'
                )
            elif value is None:
                cells.append('<td class="num">–</td>')
            else:
                css = "text bad" if value in ("exceeds", "fail") else "text"
                css = "text good" if value == "pass" else css
                cells.append(f'<td class="{css}">{escape(str(value))}</td>')
        body.append("<tr>" + "".join(cells) + "</tr>")
    note = f'<p class="note">{escape(table.note)}</p>' if table.note else ""
    # Many columns (a bearing's matrices, the API checks): smaller, so that it fits.
    wide = ' class="wide"' if len(table.columns) > WIDE_COLUMNS else ""
    return (
        f'<div class="tablewrap"><table id="table-{table.key}"{wide}>'
        f"<caption>{escape(table.title)} "
        f'<a class="csv" href="data/{table.key}.csv">CSV</a></caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table></div>{note}"
    )


#: What the footer says about the page's script.
INTERACTIVE_NOTE = (
    " The page has one script of its own (no network): on screen the Bode, Campbell, "
    "stability, orbit, shaft-response, mode-shape and stress figures zoom (click, then the "
    "wheel), pan (drag), reset (double-click) and read out the nearest point (hover), in "
    "the units of the tables; without script, and in print, the page shows the static "
    "figures."
)


def _figure(spec: FigureSpec, plot: str = "", formats: Sequence[str] = ("svg", "png")) -> str:
    order = sorted(formats, key=lambda f: f != "svg")  # the print format first
    files = [f'<a href="figures/{spec.key}.{f}">{escape(f.upper())}</a>' for f in order]
    files += [f'<a href="data/{escape(name)}">{escape(name)}</a>' for name in spec.data]
    return (
        f'<figure id="figure-{spec.key}">{plot}<img class="rb-static" '
        f'src="figures/{spec.key}.png" alt="{escape(spec.caption)}" loading="eager">'
        f'<figcaption>{escape(spec.caption)} <span class="files">Files: '
        f"{' · '.join(files)}</span></figcaption></figure>"
    )


def highlights(data: ReportData) -> list[tuple[str, str, str]]:
    """The few numbers an engineer looks at first: ``(what, value, state)``.

    ``state`` is ``"bad"``, ``"good"`` or ``""``; used on the page and the terminal.
    """
    return [
        *_first_critical(data),
        *_operating_range(data),
        *_largest_response_and_stress(data),
        *_stability(data),
        *_warning_counts(data),
    ]


def _first_critical(data: ReportData) -> list[tuple[str, str, str]]:
    """The first forward critical speed that needs a separation margin."""
    items: list[tuple[str, str, str]] = []
    units = data.options.units
    forward = data.critical.forward
    low, high = data.options.speed_range
    log_dec = data.critical.forward_log_dec
    # API 684 needs no separation margin for a critically damped mode (AF ~ pi / log dec
    # < 2.5): the headline is the first one that is not, the others said beside it.
    damped = np.zeros(forward.size, dtype=bool)
    if log_dec is not None:
        damped = np.asarray(log_dec) > CRITICALLY_DAMPED_LOG_DEC
    in_range = (forward >= low) & (forward <= high)
    inside = np.flatnonzero(in_range & ~damped)
    grazed = forward[in_range & damped]
    aside = (
        f" ({len(grazed)} critically damped below it, from "
        f"{units.speed_text(float(grazed[0]))}: no separation margin required)"
        if grazed.size and (not inside.size or grazed[0] < forward[inside[0]])
        else ""
    )
    if inside.size:
        first = float(forward[inside[0]])
        text = units.speed_text(first)
        if log_dec is not None:  # damped
            text += f", log dec {float(log_dec[inside[0]]):.3g}"
        items.append(("first forward critical speed", text + aside, ""))
    elif grazed.size:
        items.append(
            (
                "first forward critical speed",
                f"none that needs a separation margin up to {units.speed_text(high)}"
                + aside.replace(" below it", ""),
                "good",
            )
        )
    elif forward.size:  # every one beyond the speed range: said, never a headline number
        items.append(
            (
                "first forward critical speed",
                f"none up to {units.speed_text(high)}, the top of the speed range (the "
                f"first, {units.speed_text(float(forward[0]))}, lies beyond it)",
                "good",
            )
        )
    return items


def _operating_range(data: ReportData) -> list[tuple[str, str, str]]:
    """Critical speeds inside the operating range, or the nearest margin."""
    items: list[tuple[str, str, str]] = []
    units = data.options.units
    low, high = data.options.speed_range
    operating = data.options.operating_range
    if operating is not None:
        speeds = np.concatenate([data.critical.forward, data.critical.backward])
        speeds = speeds[(speeds >= low) & (speeds <= high)]  # the tables list the others
        inside = speeds[(speeds >= operating[0]) & (speeds <= operating[1])]
        if inside.size:
            shown = ", ".join(f"{v:.5g}" for v in units.speed_value(inside))
            text = f"critical speed(s) {shown} {units.speed} inside"
            items.append(("operating range", text, "bad"))
        else:
            margins = [abs(s - operating[0]) / operating[0] for s in speeds if s < operating[0]]
            margins += [abs(s - operating[1]) / operating[1] for s in speeds if s > operating[1]]
            text = (
                f"no critical speed inside; nearest {100 * min(margins):.3g} % away"
                if margins
                else "no critical speed inside, none in the speed range"
            )
            items.append(("operating range", text, "good"))
    return items


def _largest_response_and_stress(data: ReportData) -> list[tuple[str, str, str]]:
    """The largest resonance peak and reduced stress."""
    items: list[tuple[str, str, str]] = []
    units = data.options.units
    found = [p for p in data.peaks if p.found and p.direction == "forward"]
    if data.has_unbalance and found:
        top = max(found, key=lambda p: p.amplitude)
        where = data.positions[top.position].label
        if math.isinf(top.amplitude):
            text = "unbounded at the critical speeds (undamped bearings)"
        else:
            amplitude = units.amplitude_text(top.amplitude)
            text = f"{amplitude} at {where}, {units.speed_text(top.speed)}"
        items.append(("largest resonance peak", text, ""))
    candidates = _stress_candidates(data)
    if data.has_unbalance and candidates:
        stress, where = max(candidates, key=lambda c: c[0].max_reduced)
        text = f"{stress.max_reduced / 1e6:.4g} MPa at x = {stress.x_max:.4g} m ({where})"
        state = ""
        allowable = data.options.allowable_stress
        if allowable is not None:
            ratio = stress.max_reduced / allowable
            text += f"; {100 * ratio:.3g} % of the allowable"
            state = "bad" if ratio > 1 else "good"
        items.append(("largest reduced stress", text, state))
    return items


def _stress_candidates(data: ReportData) -> list[tuple[StressDistribution, str]]:
    """The stresses the headline chooses the largest of, each with where it was
    evaluated, in words: near each forward critical speed in the range that is not
    critically damped (a critically damped one is no resonance: the shaft is not
    loaded there), and at the top of the operating range; near the critically damped
    ones only when there is nothing else."""
    units = data.options.units
    log_dec = data.critical.forward_log_dec
    near: list[tuple[StressDistribution, str]] = []
    grazed: list[tuple[StressDistribution, str]] = []
    for item in data.near:
        if data.damped:
            where = f"near F{item.mode}, {units.speed_text(item.speed)}"
        else:
            where = (
                f"at {item.speed / item.critical_speed:g} x F{item.mode}: undamped, "
                "it depends on that choice"
            )
        critically = log_dec is not None and log_dec[item.mode - 1] > CRITICALLY_DAMPED_LOG_DEC
        (grazed if critically else near).append((item.stress, where))
    if data.operating_stress is not None:
        top = data.operating_stress
        where = f"at the top of the operating range, {units.speed_text(top.speed)}"
        near.append((top.stress, where))
    return near or [(s, w + ", critically damped") for s, w in grazed]


def _stability(data: ReportData) -> list[tuple[str, str, str]]:
    """Unstable branches, or the least log decrement."""
    items: list[tuple[str, str, str]] = []
    units = data.options.units
    diagram = data.campbell
    unstable = unstable_branches(diagram)
    if unstable:
        names = ", ".join(u[0] for u in unstable)
        start = min(u[1] for u in unstable)
        items.append(
            (
                "stability",
                f"UNSTABLE: {names} (negative log decrement from {units.speed_text(start)})",
                "bad",
            )
        )
    elif data.damped and np.isfinite(diagram.log_dec).any():
        decrement = np.where(np.isfinite(diagram.log_dec), diagram.log_dec, np.inf)
        k, b = np.unravel_index(int(np.argmin(decrement)), decrement.shape)
        least = float(decrement[k, b])
        label = branch_labels(diagram.direction)[b]
        at = units.speed_text(diagram.speed[k])
        text = f"stable; least log decrement {least:.3g} ({label} at {at})"
        ok = least >= API_MINIMUM_LOG_DEC
        text += "" if ok else f", below API 684's {API_MINIMUM_LOG_DEC:g}"
        items.append(("stability", text, "good" if ok else ""))
    return items


def _warning_counts(data: ReportData) -> list[tuple[str, str, str]]:
    """How many numerical warnings and notes."""
    items: list[tuple[str, str, str]] = []
    count, notes = len(data.warnings), len(data.notes)
    parts = [f"{count} numerical warning{'s' * (count != 1)}"] if count else []
    parts += [f"{notes} note{'s' * (notes != 1)} on the results"] if notes else []
    items.append(("warnings", "; ".join(parts) or "none", "bad" if count else ""))
    return items


def _units_note(units) -> str:
    """What the page's numbers are in (the model's units for people)."""
    speed = "rad/s (rpm where it says so)" if units.speed == "rad/s" else units.speed
    return (
        f"Speeds and frequencies are in {speed}, vibration amplitudes in "
        f"{units.amplitude_unit}, phases in {units.phase}; positions along the shaft in m."
    )


def _glance(data: ReportData) -> str:
    cells = "".join(
        f'<div class="{state}"><b>{escape(what)}</b><span>{escape(value)}</span></div>'
        for what, value, state in highlights(data)
    )
    return f'<div class="glance">{cells}</div>'


def _section(key: str, heading: str, parts: Sequence[str]) -> str:
    return f'<section id="{key}">\n<h2>{escape(heading)}</h2>\n' + "\n".join(parts) + "\n</section>"


def _p(text: str) -> str:
    return f'<p class="lead">{escape(text)}</p>'


def _warnings(data: ReportData) -> list[str]:
    parts = []
    shown = data.options.units.in_text  # the speeds in the report's unit
    if data.warnings:
        items = "".join(f'<li class="numerical">{escape(shown(w))}</li>' for w in data.warnings)
        parts += [
            _p(
                "Numerical trouble the analyses met (near-singular points, roots close "
                "together, an ill-conditioned chain method, a root count that did not match). "
                "The results around them deserve a second look."
            ),
            f'<ul class="warnings" id="numerical-warnings">{items}</ul>',
        ]
    else:
        parts.append(
            '<p class="lead" id="numerical-warnings">The analyses raised no numerical warning.</p>'
        )
    if data.notes:
        items = "".join(f"<li>{escape(shown(n))}</li>" for n in data.notes)
        parts += [
            "<h3>Notes on the results</h3>",
            f'<ul class="warnings" id="notes">{items}</ul>',
        ]
    return parts


def _assessment(data: ReportData, all_tables, by_section) -> list[str]:
    """The API 684 / 617 assessment section: what was checked, per mode, and what not."""
    assessment = data.assessment
    if assessment is None:
        why = (
            "the model file has no [machine] table (minimum operating speed, MCS, trip, "
            "probes, close clearances, stages)"
            if data.rotor.machine is None
            else "the bearings have no damping (the resonance peaks would be infinite)"
        )
        return [_p(f"Not assessed: {why}. See `rotorbeam api684`.")]
    machine = data.rotor.machine
    assert machine is not None  # an assessment needs a [machine] table
    checks = [c for m in assessment.modes for c in m.checks]
    failed = sum(c.status == "fail" for c in checks)
    passed = sum(c.status == "pass" for c in checks)
    parts = [
        _p(
            f"The lateral checks of API 684 / API 617 for {len(assessment.modes)} mode(s) up "
            f"to 1.25 times the trip speed: {passed} pass, {failed} fail (verdict: "
            f"{assessment.verdict}). The standard that applies to this machine "
            f"({machine.kind}): {machine.standard}. Each mode is "
            "excited by its own standard unbalance (U = 6350 W / N g mm, placed on the "
            "disk(s) nearest its antinode(s)); its response at the probes gives the peak, "
            "the amplification factor and the separation margin; A_max is checked against "
            "A_vl, and the response scaled by S_cc against 75 % of each close clearance "
            "from 0 to trip. Amplitudes are peak-to-peak along the orbit's major axis. "
            "Level I stability (mode 1) uses q_A in its SI form: P in W, D_c and H_c in m, "
            "N in rpm, C = 9.55, q_A in N/m (docs/theory.md section 10)."
        ),
        _table(all_tables["api684_machine"]),
    ]
    for mode in assessment.modes:
        parts.append(_table(all_tables[f"api684_mode_{mode.mode}"]))
    parts += by_section.get("api684", [])
    not_checked = [n for n in assessment.notes if "not checked" in n or "none given" in n]
    if not_checked:
        shown = data.options.units.in_text
        items = "".join(f"<li>{escape(shown(n))}</li>" for n in not_checked)
        parts += [
            "<h3>Not checked</h3>",
            f'<ul class="warnings" id="api684-not-checked">{items}</ul>',
        ]
    parts.append(_table(all_tables["api684_defaults"]))
    return parts


def _magnetic(data: ReportData, all_tables, by_section) -> list[str]:
    """The magnetic bearings' section: their sensitivity peaks and zones."""
    if not data.on_magnetic_bearings:
        return [_p("No bearing is a magnetic bearing (amb table): nothing to show here.")]
    if "magnetic_bearings" not in all_tables:
        return [
            _p(
                "The sensitivity functions are computed for isotropic supports only (an "
                "anisotropic support couples the two axes' loops): not shown."
            )
        ]
    units = data.options.units
    worst = max(data.magnetic, key=lambda s: s.peak)
    return [
        _p(
            "Each magnetic bearing's control loop: the peak of its sensitivity function "
            "rates its robustness (ISO 14839-3). The largest peak is "
            f"{worst.peak:.3g} ({worst.peak_db:.3g} dB) at bearing {worst.bearing}, at "
            f"{units.speed_text(worst.peak_frequency)}, spinning at "
            f"{units.speed_text(worst.speed)}: zone {worst.zone}."
        ),
        *by_section.get("magnetic", []),
        _table(all_tables["magnetic_bearings"]),
    ]


def _torsion(data: ReportData, all_tables, by_section) -> list[str]:
    """The torsional and axial natural frequencies and the interference diagram."""
    if "torsional" not in all_tables:
        return [
            _p("The torsional and axial natural frequencies could not be computed: see the notes.")
        ]
    parts = [
        _p(
            "The rotor's torsional and axial vibration, uncoupled from its bending: the "
            "lowest natural frequencies of the rotor as one shaft, and the torsional "
            "interference diagram against the speed range with the 1x and 2x orders"
            + (
                " and the API 10 % separation margins around the operating range."
                if data.options.operating_range is not None
                else " (the model gives no operating range: no margins)."
            )
        ),
        _table(all_tables["torsional"]),
        *by_section.get("torsion", []),
    ]
    if "torsional_interference" in all_tables:
        parts.append(_table(all_tables["torsional_interference"]))
    return parts


def _figures(
    data: ReportData, specs: Sequence[FigureSpec], formats: Sequence[str]
) -> dict[str, list[str]]:
    """Each section's figures (with their interactive plots), by section id; the speed
    tables' coefficients under ``"bearing_coefficients"`` (shown under the bearing table)."""
    by_section: dict[str, list[str]] = {}
    for spec in specs:
        if spec.key == "bearing_coefficients":
            by_section.setdefault(spec.key, []).append(_figure(spec, "", formats))
        else:
            plot = interactive.figure_html(data, spec.key)
            by_section.setdefault(spec.section, []).append(_figure(spec, plot, formats))
    return by_section


def _model(data: ReportData, all_tables, by_section) -> list[str]:
    rotor = data.rotor
    model = [
        _p(
            f"{len(rotor.segments)} shaft segments, {len(rotor.disks)} disks and "
            f"{len(rotor.bearings)} bearings; total mass {rotor.mass:.6g} kg, shaft length "
            f"{rotor.length:.6g} m. {rotor.beam.capitalize()} beam theory, shaft gyroscopic "
            f"moment {'included' if rotor.shaft_gyroscopic else 'neglected'}."
        ),
        *by_section.get("model", []),
        _table(all_tables["model"]),
        _table(all_tables["segments"]),
    ]
    if rotor.disks:
        model.append(_table(all_tables["disks"]))
    model += [_table(all_tables["bearings"]), *by_section.get("bearing_coefficients", [])]
    if "pedestals" in all_tables:
        model.append(_table(all_tables["pedestals"]))
        model += by_section.get("pedestals", [])
    return model + ["<h3>Analysis options</h3>", _table(all_tables["options"])]


#: Why a rotor on magnetic bearings has no undamped critical speeds in its report.
MAGNETIC_CRITICAL = (
    "The rotor stands on magnetic bearings: its supports are controllers, with no undamped "
    "limit, so undamped critical speeds are not defined and are not shown. The critical "
    "speeds here are the closed-loop whirl roots' crossings of the 1X line in the Campbell "
    "diagram (the controller's states included), with their log decrements."
)


def _critical(data: ReportData, all_tables, by_section) -> list[str]:
    reading = (
        "damped critical speeds: the spin speeds at which a damped whirl frequency equals "
        "the spin speed, with the logarithmic decrement of that whirl"
        if data.damped
        else "undamped critical speeds: the spin speeds at which a natural whirl frequency "
        "equals the spin speed"
    )
    parts = [
        _p(
            f"The lowest {data.options.modes} forward and backward {reading}, with "
            "and without the shaft's own gyroscopic moment (GM), as in the paper's "
            "Tables 2-3."
        )
    ]
    if data.on_magnetic_bearings:
        parts.append(_p(MAGNETIC_CRITICAL))
    return parts + [_table(all_tables["critical_speeds"])]


def _speeds_shown(data: ReportData) -> str:
    """``from 0 to 4000 rad/s``: the speed range in the report's speed unit."""
    units = data.options.units
    low, high = (float(v) for v in units.speed_value(data.options.speed_range))
    return f"from {low:.6g} to {high:.6g} {units.speed}"


def _campbell(data: ReportData, all_tables, by_section) -> list[str]:
    unstable = (
        " Some branches are UNSTABLE (negative log decrement): see the notes."
        if data.campbell.unstable.any()
        else ""
    )
    lead = (
        f"Whirl frequencies {_speeds_shown(data)}; a critical speed is where a branch "
        "crosses the 1X line. Below, the stability of each branch: its logarithmic "
        "decrement." + unstable
    )
    return [_p(lead), *by_section.get("campbell", [])]


def _response(data: ReportData, all_tables, by_section) -> list[str]:
    if not data.has_unbalance:
        return [
            _p("No disk is unbalanced: the unbalance response is zero."),
            *by_section.get("response", []),
            *([_table(all_tables["forced_response"])] if "forced_response" in all_tables else []),
        ]
    response = [
        _p(
            f"Synchronous response to the disks' unbalance at every disk and bearing, "
            f"{data.forward.speed.size} speeds {_speeds_shown(data)}, dense "
            "around each critical speed so that the sharp resonances are resolved."
        ),
        *by_section.get("response", []),
        _table(all_tables["peaks"]),
    ]
    for key in ("operating_response", "forced_response"):
        if key in all_tables:
            response.append(_table(all_tables[key]))
    return response


def _shaft(data: ReportData, all_tables, by_section) -> list[str]:
    lead = (
        "The deflected shaft near each forward critical speed, and the whirling "
        "mode shapes at the critical speeds (largest |W| = 1)."
    )
    return [_p(lead), *by_section.get("shaft", [])]


def _stresses(data: ReportData, all_tables, by_section) -> list[str]:
    allowable = data.options.allowable_stress
    compared = (
        f", compared with the allowable {allowable / 1e6:.4g} MPa."
        if allowable is not None
        else "; the model gives no allowable stress ([analysis] allowable_stress)."
    )
    stresses = [
        _p(
            "Stress amplitudes along the shaft near each forward critical speed and their "
            "maxima (the paper's Table 4)" + compared
        ),
        *by_section.get("stresses", []),
    ]
    if data.has_unbalance and data.near:
        stresses.append(_table(all_tables["max_stress"]))
    elif data.has_unbalance:
        stresses.append(
            _p(
                "No forward critical speed lies in the speed range (every forward mode "
                "there is too damped to cross the 1X line, or lies above the range): no "
                "response or stresses along the shaft near one are shown."
            )
        )
    return stresses


def _static(data: ReportData, all_tables, by_section) -> list[str]:
    if "static_reactions" not in all_tables:
        return [_p("The supports cannot hold the rotor statically: no static line.")]
    return [*by_section.get("static", []), _table(all_tables["static_reactions"])]


def _frf(data: ReportData, all_tables, by_section) -> list[str]:
    if "frf_peaks" not in all_tables:
        return [_p("The model asks for no frequency response ([[frf]] entries).")]
    return [*by_section.get("frf", []), _table(all_tables["frf_peaks"])]


def _files(data: ReportData) -> str:
    """The list of data files, each with what it holds."""
    files = "".join(
        f'<li><a href="data/{escape(n)}">{escape(n)}</a>: {escape(d)}</li>'
        for n, d in data_files(data).items()
    )
    return (
        '<section id="files"><h3>Data files</h3><ul>'
        + files
        + "<li>one CSV per table, linked from its caption</li></ul></section>"
    )


#: What each section of :data:`SECTIONS` holds: ``(data, tables, figures) -> parts``.
CONTENTS = {
    "summary": lambda data, all_tables, by_section: [_glance(data)],
    "model": _model,
    "critical-speeds": _critical,
    "campbell": _campbell,
    "magnetic": _magnetic,
    "response": _response,
    "shaft": _shaft,
    "stresses": _stresses,
    "static": _static,
    "frf": _frf,
    "torsion": _torsion,
    "api684": _assessment,
    "warnings": lambda data, all_tables, by_section: _warnings(data),
}


def render_html(
    data: ReportData, specs: Sequence[FigureSpec], formats: Sequence[str] = ("png", "svg")
) -> str:
    """The page, as text; ``formats`` are the figure files written (PNG among them)."""
    all_tables = tables(data)
    by_section = _figures(data, specs, formats)
    sections = [
        _section(key, heading, CONTENTS[key](data, all_tables, by_section))
        for key, heading in SECTIONS
    ]
    sections.append(_files(data))
    nav = "\n".join(f'<li><a href="#{key}">{escape(title)}</a></li>' for key, title in SECTIONS)
    source = f"model file {data.source}" if data.source else "model built in Python"
    name = data.rotor.name or data.source or "rotor"
    return PAGE.substitute(
        version=escape(__version__),
        title=escape(f"rotorbeam report: {name}"),
        heading=escape(name),
        source=escape(source),
        nav=nav,
        css=CSS + "\n" + interactive.CSS,
        body="\n".join(sections),
        interactive=escape(INTERACTIVE_NOTE),
        units=escape(_units_note(data.options.units)),
        script=interactive.script_html(),
    )
