"""The study report: ``OUTDIR/index.html``, static and self-contained, PNG figures beside it.

What it shows, from the stored results (no analysis is run here):

* the study: model, sampling, samples finished / failed / pending, the engine;
* the parameters, with their fields, units and values or distributions;
* critical speeds against each parameter (one parameter: curves; a grid over two:
  maps of each forward critical speed, like the critical speed map; otherwise
  scatter plots), and the peak response and max stress likewise;
* for random studies (random, lhs, sobol): percentiles (5-95 % and 25-75 % bands,
  median) and histograms of every output;
* the samples that failed (with the message) and those failing an API 684 check;
* the sensitivity of each output to each parameter: Spearman's rank correlation and,
  for random studies, first-order Sobol' indices from the given samples
  (:mod:`rotorbeam.study.sensitivity`), also written to ``sensitivity.json``;
* links to the data files (``results.csv``, ``results.nc``, ``sensitivity.json``,
  ``parts/``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from html import escape
from pathlib import Path

import numpy as np

from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.files import atomic_write
from rotorbeam.plotting import STYLE
from rotorbeam.results import json_value
from rotorbeam.study.results import StudyResults
from rotorbeam.study.sensitivity import (
    MIN_SOBOL_SAMPLES,
    PERCENTILES,
    named_output_columns,
    output_columns,
    percentiles,
    sensitivity,
)
from rotorbeam.study.spec import Study

__all__ = ["write_study_report"]


def _write_text(path: Path, text: str) -> None:
    path.write_text(text, encoding="utf-8")


#: Most rows in the table of failing samples.
MAX_ROWS = 100
_CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.6em 0;font-size:0.9em}
td,th{border:1px solid #ccc;padding:0.2em 0.5em;text-align:left}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.fail{color:#b00}
figure{margin:1em 0}
img{max-width:100%}
.note{color:#555;font-size:0.9em}
"""


def _fmt(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{value:.5g}"


def _table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = []
        for v in row:
            if isinstance(v, float | np.floating):
                cells.append(f'<td class="num">{escape(_fmt(float(v)))}</td>')
            else:
                cells.append(f"<td>{escape(str(v))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def _figure_file(figure, folder: Path, name: str) -> str:
    path = folder / "figures" / f"{name}.png"
    figure.savefig(path)
    return f'<figure><img src="figures/{name}.png" alt="{escape(name)}"></figure>'


def _panels(count: int, height: float):
    """A figure of ``count`` panels in two columns (no pyplot: nothing global)."""
    from matplotlib.figure import Figure

    rows = (count + 1) // 2
    figure = Figure(figsize=(7.5, height * rows), layout="constrained")
    axes = figure.subplots(rows, 2 if count > 1 else 1, squeeze=False).ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    return figure, list(axes[:count])


def _log_axis(values: np.ndarray) -> bool:
    values = values[np.isfinite(values)]
    return bool(values.size and values.min() > 0 and values.max() / values.min() > 20)


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted grid values (midpoints; geometric on a log axis)."""
    c = np.sort(np.asarray(centres, float))
    if c.size == 1:
        return np.array([c[0] * 0.9, c[0] * 1.1]) if c[0] else np.array([-0.5, 0.5])
    if _log_axis(c):
        inner = np.sqrt(c[1:] * c[:-1])
        return np.concatenate([[c[0] ** 2 / inner[0]], inner, [c[-1] ** 2 / inner[-1]]])
    inner = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - inner[0]], inner, [2 * c[-1] - inner[-1]]])


def _curves(study: Study, results: StudyResults, columns, folder: Path) -> str:
    """Each output against each parameter (scatter; sorted lines for a 1-parameter grid)."""
    d = len(study.parameters)
    ok = results.ok
    line = study.sampling.method == "grid" and d == 1
    parts = []
    for j, parameter in enumerate(study.parameters):
        x = results.values[:, j]
        figure, axes = _panels(len(columns), 2.6)
        order = np.argsort(x, kind="stable")
        for ax, (label, unit, y) in zip(axes, columns, strict=True):
            keep = ok & np.isfinite(y)
            if line:
                o = order[keep[order]]
                ax.plot(x[o], y[o], "o-", markersize=3)
            else:
                ax.plot(x[keep], y[keep], ".", markersize=3, alpha=0.7)
            ax.set_xlabel(f"{parameter.name} [{parameter.unit}]")
            ax.set_ylabel(f"{label} [{unit}]")
            if _log_axis(x):
                ax.set_xscale("log")
            if _log_axis(y) and _spans_decades(unit):
                ax.set_yscale("log")
        figure.suptitle(f"outputs against {parameter.name}")
        parts.append(_figure_file(figure, folder, f"against_{parameter.name}"))
    return "\n".join(parts)


def _maps(study: Study, results: StudyResults, columns, folder: Path) -> str:
    """A grid over two parameters: a map of each output over the two."""
    p, q = study.parameters
    p_values, q_values = p.grid_values(), q.grid_values()
    nx, ny = len(p_values), len(q_values)
    ix, iy = np.argsort(p_values), np.argsort(q_values)
    x, y = np.array(p_values)[ix], np.array(q_values)[iy]
    figure, axes = _panels(len(columns), 2.8)
    from matplotlib.colors import LogNorm

    for ax, (label, unit, values) in zip(axes, columns, strict=True):
        z = np.where(results.ok, values, np.nan).reshape(nx, ny).T[np.ix_(iy, ix)]
        norm = LogNorm() if _spans_decades(unit) and _log_axis(z.ravel()) else None
        mesh = ax.pcolormesh(
            _edges(x), _edges(y), np.ma.masked_invalid(z), shading="flat", norm=norm
        )
        figure.colorbar(mesh, ax=ax, label=f"{label} [{unit}]")
        ax.set_xlabel(f"{p.name} [{p.unit}]")
        ax.set_ylabel(f"{q.name} [{q.unit}]")
        if _log_axis(x):
            ax.set_xscale("log")
        if _log_axis(y):
            ax.set_yscale("log")
    figure.suptitle(f"map over {p.name} and {q.name} (grid points; blank: failed)")
    return _figure_file(figure, folder, "map")


def _spread(results: StudyResults, columns, folder: Path) -> tuple[str, str]:
    """Percentile bands and histograms of every output (random studies)."""
    ok = results.ok
    figure, axes = _panels(len(columns), 2.4)
    rows = []
    for ax, (label, unit, values) in zip(axes, columns, strict=True):
        v = values[ok & np.isfinite(values)]
        pct = percentiles(v)
        rows.append([f"{label} [{unit}]", int(v.size), *map(float, pct)])
        if v.size:
            ax.hist(v, bins=min(40, max(5, v.size // 5)), color="#8aa", edgecolor="white")
            ax.axvspan(pct[0], pct[4], color="C0", alpha=0.12, label="5-95 %")
            ax.axvspan(pct[1], pct[3], color="C0", alpha=0.25, label="25-75 %")
            ax.axvline(pct[2], color="C3", label="median")
        ax.set_xlabel(f"{label} [{unit}]")
        ax.set_ylabel("samples")
    if axes:
        axes[0].legend()
    figure.suptitle("spread of the outputs: histograms with percentile bands")
    headers = ["output", "samples"] + [f"P{p:g}" for p in PERCENTILES]
    return _figure_file(figure, folder, "spread"), _table(headers, rows)


def study_units(study: Study) -> DisplayUnits:
    """The model's units for people (``[analysis] units``; default rad/s, m, 0-pk)."""
    analysis = study.model_data.get("analysis", {})
    text = analysis.get("units") if isinstance(analysis, dict) else None
    return DisplayUnits() if text is None else parse_units(text, field="analysis.units")


def shown_columns(columns, units: DisplayUnits):
    """Output columns ``(label, unit, values)`` in the model's units for people: speeds
    in its speed unit, the peak response (0-peak, m) in its amplitude unit and measure,
    stresses in MPa; the rest (log decrements, %) as they are."""
    out: list[tuple[str, str, np.ndarray]] = []
    for label, unit, values in columns:
        values = np.asarray(values, dtype=float)
        if unit == "rad/s":
            out.append((label, units.speed, units.speed_value(values)))
        elif unit == "m":
            out.append((label, units.amplitude_unit, units.amplitude_value(values)))
        elif unit == "Pa":
            out.append((label, "MPa", values / 1e6))
        else:
            out.append((label, unit, values))
    return out


def _spans_decades(unit: str) -> bool:
    """An amplitude or a stress (shown by :func:`shown_columns`): may span decades."""
    return unit == "MPa" or unit.endswith(("0-pk", "pk-pk"))


def _shown_unit(unit: str, units: DisplayUnits) -> str:
    return {"rad/s": units.speed, "m": units.amplitude_unit, "Pa": "MPa"}.get(unit, unit)


def _number(value: float | None) -> float:
    return float("nan") if value is None else float(value)


def _sensitivity(study: Study, results: StudyResults, document: dict) -> str:
    """The sensitivity tables, from the same document as ``sensitivity.json``."""
    names = list(study.names)
    keyed = [
        (key, label, unit)
        for key, label, unit, _ in named_output_columns(results)
        if "log dec" not in label
    ]
    rank = document["rank_correlation"]
    units = study_units(study)
    keyed = [(k, label, _shown_unit(unit, units)) for k, label, unit in keyed]
    rows = [
        [f"{label} [{unit}]"] + [_number(rank[k][n]) for n in names] for k, label, unit in keyed
    ]
    parts = [
        '<p class="note">Spearman rank correlation of each output with each parameter '
        "(+1: rises monotonically with it, -1: falls, 0: no monotone trend), over the "
        f"{document['samples']} samples that ran.</p>",
        _table(["output"] + names, rows),
    ]
    sobol = document["first_order_sobol"]
    if sobol is None:
        parts.append(
            '<p class="note">No Sobol\' indices: they are estimated from random samples '
            "(random, lhs or sobol sampling), and a grid is not one.</p>"
        )
        return "\n".join(parts)
    bins = document["sobol_bins"]
    if bins is None:
        parts.append(
            '<p class="note">No Sobol\' indices: too few samples ran '
            f"(at least {MIN_SOBOL_SAMPLES}).</p>"
        )
        return "\n".join(parts)
    error = document["first_order_sobol_standard_error"]

    def cell(k: str, n: str) -> str:
        value, spread = sobol[k][n], error[k][n]
        if value is None:
            return ""
        return f"{value:.3f} \u00b1 {spread:.3f}" if spread is not None else f"{value:.3f}"

    sobol_rows = [[f"{label} [{unit}]"] + [cell(k, n) for n in names] for k, label, unit in keyed]
    corrected = study.sampling.method != "sobol"
    parts += [
        '<p class="note">First-order Sobol\' indices S<sub>i</sub> = Var(E[Y | X<sub>i</sub>]) '
        "/ Var(Y): the share of each output's variance that the parameter explains alone "
        "(the rest is the other parameters and their interactions), estimated from these "
        f"samples with {bins} bins of equal count along each parameter"
        + (
            ", corrected for the bins' sampling spread"
            if corrected
            else " (Sobol' points: no correction for the bins' sampling spread is made)"
        )
        + ". \u00b1: about one standard error for independent draws"
        + ("" if corrected else ", a generous bound for Sobol' points")
        + "; a value slightly below 0 is such error. See docs/studies.md.</p>",
        _table(["output"] + names, sobol_rows),
    ]
    return "\n".join(parts)


def _failing(results: StudyResults, names) -> str:
    status = results.text["status"]
    api = results.text["api684_status"]
    rows = []
    for i in range(results.n_samples):
        why = ""
        if status[i] == "failed":
            why = results.text["message"][i]
        elif api[i] == "fail":
            why = "API 684: " + results.text["api684_failures"][i]
        if why:
            values = ", ".join(
                f"{n} = {v:.6g}" for n, v in zip(names, results.values[i], strict=True)
            )
            rows.append(
                [i + 1, status[i] if status[i] == "failed" else "fails a margin", values, why]
            )
    if not rows:
        checked = api.count("pass") + api.count("fail")
        if checked:
            return (
                f"<p>None: every finished sample ran, and the {checked} checked against "
                "API 684 pass.</p>"
            )
        return (
            "<p>None: every finished sample ran. No margin was checked ([outputs] api684 is off, "
            "or the model file has no [machine] table).</p>"
        )
    note = ""
    if len(rows) > MAX_ROWS:
        note = f'<p class="note">The first {MAX_ROWS} of {len(rows)}; all are in results.csv.</p>'
    return _table(["sample", "what", "parameters", "why"], rows[:MAX_ROWS]) + note


def _parameters(study: Study) -> str:
    rows = []
    for p in study.parameters:
        if p.values is not None:
            what = ", ".join(f"{v:g}" for v in p.values)
        else:
            d = p.sampled()
            what = f"{d.kind}: " + ", ".join(f"{k} = {v:g}" for k, v in d.values)
        rows.append([p.name, ", ".join(p.paths), p.unit, what])
    return _table(["name", "sets", "unit", "values / distribution"], rows)


def write_study_report(study: Study, run, folder: str | Path) -> Path:
    """Write the study report.

    Parameters
    ----------
    study : Study
    run : StudyRun
        From :func:`rotorbeam.study.run_study`.
    folder : str or Path
        The study's output folder: ``index.html`` and ``figures/*.png`` go there.

    Returns
    -------
    Path
        The ``index.html`` written.
    """
    import matplotlib

    folder = Path(folder)
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    results: StudyResults = run.results
    units = study_units(study)
    # For people: the model's units (results.csv and results.nc stay SI).
    columns = shown_columns([c for c in output_columns(results) if "log dec" not in c[0]], units)
    status = results.text["status"]
    counts = {s: status.count(s) for s in ("ok", "failed", "pending")}
    engine = run.engine
    where = f"{engine.kind}, {engine.workers} worker(s)" + (
        f", scheduler {engine.scheduler}" if engine.scheduler else ""
    )
    sections = [
        f"<h1>Design study: {escape(study.source.name)}</h1>",
        _table(
            ["", ""],
            [
                ["study file", str(study.source)],
                ["model file", str(study.model_path)],
                ["sampling", f"{study.sampling.method}, seed {study.sampling.seed}"],
                [
                    "samples",
                    f"{results.n_samples}: {counts['ok']} ok, {counts['failed']} failed, "
                    f"{counts['pending']} pending",
                ],
                ["engine", where],
                ["this run", f"{run.seconds:.1f} s ({run.resumed} samples resumed from disk)"],
            ],
        ),
        "<h2>Parameters</h2>",
        _parameters(study),
        '<p class="note">Outputs (docs/studies.md): forward and backward critical speeds '
        "(damped, with log decrements, for damped bearings), the largest resonance peak of the "
        "unbalance response and its speed (rotorbeam.resonance_peaks at the first disk unless "
        "[outputs] at is given), the largest reduced stress amplitude along the shaft at those "
        "peaks, and API 684 checks where the model has a [machine] table. Shown in the "
        f"model's units ({escape(units.spec)}: speeds in {escape(units.speed)}, amplitudes "
        f"in {escape(units.amplitude_unit)}, stresses in MPa); results.csv and results.nc "
        "stay SI.</p>",
    ]
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        if columns and counts["ok"]:
            sections.append("<h2>Outputs against the parameters</h2>")
            d = len(study.parameters)
            if study.sampling.method == "grid" and d == 2:
                sections.append(_maps(study, results, columns, folder))
            sections.append(_curves(study, results, columns, folder))
            if study.sampling.method != "grid":
                figure, table = _spread(results, columns, folder)
                sections += ["<h2>Spread of the outputs</h2>", table, figure]
    sections += ["<h2>Samples that failed or fail a margin</h2>", _failing(results, study.names)]
    noted = sum(1 for n in results.text["notes"] if n)
    if noted:
        sections.append(
            f'<p class="note">{noted} of {results.n_samples} samples carry notes from the analyses '
            "(a critical speed left out, no peak of an undamped variant, ...): see the notes "
            "column of results.csv. A missing number counts as no sample in the tables.</p>"
        )
    document = sensitivity(results, study.sampling.method)
    text = json.dumps(json_value(document), indent=1, allow_nan=False) + "\n"
    atomic_write(folder / "sensitivity.json", lambda target: _write_text(target, text))
    if columns and counts["ok"]:
        sections += ["<h2>Sensitivity</h2>", _sensitivity(study, results, document)]
    files = ["results.csv", "results.nc", "sensitivity.json", "study.json", "parts/"]
    links = " ".join(f'<a href="{f}">{f}</a>' for f in files if (folder / f.rstrip("/")).exists())
    sections.append(f"<h2>Data</h2><p>{links}</p>")
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>rotorbeam study: {escape(study.source.name)}</title>"
        f"<style>{_CSS}</style></head><body>\n" + "\n".join(sections) + "\n</body></html>\n"
    )
    path = folder / "index.html"
    return atomic_write(path, lambda target: _write_text(target, page))
