"""The report: every example rendered, its page and files checked against the API."""

from __future__ import annotations

import csv
import html
import io
import json
import math
import multiprocessing
import re
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from html import escape
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.cli import main
from rotorbeam.report import build_report, collect, sweep_speeds, write_report
from rotorbeam.report.data import data_files
from rotorbeam.report.html import SECTIONS, format_value
from rotorbeam.report.sweep import UNDAMPED_CLOSEST

from conftest import EXAMPLES, read_with

#: Examples whose whole report (every figure drawn) is built here: one of each kind.
#: The others are the same rotors with other bearing constants (kandouci2024_k1e6,
#: _k1e7; friswell_5_9_5 is 5.9.1 with damping, as kandouci2024_c2000 is damped):
#: their models run through every analysis in tests/test_parallel.py and their
#: numbers in tests/validation, so drawing their figures again would only add minutes.
#: (examples/study_*.toml are design-study files, not models.)
SAME_KIND = {"kandouci2024_k1e6", "kandouci2024_k1e7", "friswell_5_9_5"}
NAMES = sorted(
    p.stem
    for p in EXAMPLES.glob("*.toml")
    if p.stem not in SAME_KIND and not p.stem.startswith("study_")
)
#: The journal-bearing example's sweeps start below its bearings' tables (held there,
#: with a warning that the report shows): the API values the tests recompute warn too.
pytestmark = pytest.mark.filterwarnings(
    "ignore:.*spin speeds outside its coefficient table:rotorbeam.errors.RotorbeamWarning"
)
#: Fewer uniform speeds than the examples ask for: the peaks come from the clusters.
SPEED_POINTS = 240
#: The example whose figures are also written as SVG (the others PNG only: drawing
#: every figure twice for every example would double the suite's longest step).
SVG_EXAMPLE = "kandouci2024"


class Page(HTMLParser):
    """What the tests read off a page: sections, images, links, table cells."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.sections: list[str] = []
        self.images: list[str] = []
        self.links: list[str] = []
        self.tables: dict[str, list[list[tuple[str, str | None]]]] = {}
        self._table: str | None = None
        self._cell: list[str] | None = None
        self._value: str | None = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self.sections.append(a.get("id", ""))
        elif tag == "img":
            self.images.append(a["src"])
        elif tag == "a" and "href" in a:
            self.links.append(a["href"])
        elif tag == "table":
            self._table = a["id"].removeprefix("table-")
            self.tables[self._table] = []
        elif tag == "tr" and self._table is not None:
            self.tables[self._table].append([])
        elif tag in ("td", "th") and self._table is not None:
            self._cell, self._value = [], a.get("data-value")

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[self._table][-1].append(("".join(self._cell).strip(), self._value))
            self._cell = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)

    def table(self, key: str) -> tuple[list[str], list[list[tuple[str, str | None]]]]:
        rows = self.tables[key]
        return [text for text, _ in rows[0]], rows[1:]

    def column(self, key: str, name: str) -> list[float | None]:
        headers, rows = self.table(key)
        k = headers.index(name)
        return [None if row[k][1] is None else float(row[k][1]) for row in rows]


@dataclass(frozen=True)
class Built:
    rotor: rb.Rotor
    data: rb.report.ReportData
    folder: Path
    page: Page
    html: str
    warned: tuple[str, ...]
    name: str


def _build(name: str, folder: Path):
    """Render one example's report (in a worker process); returns its data and warnings."""
    # The tables in SI (rad/s), which these tests read against the API: a model's own
    # display units (the turbine's rpm, um pk-pk) are tests/test_report_units.py's.
    rotor, options = read_with(
        EXAMPLES / f"{name}.toml", speed_points=SPEED_POINTS, units=rb.ReportOptions().units
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        formats = ("png", "svg") if name == SVG_EXAMPLE else ("png",)
        data, _ = build_report(
            rotor, folder, options=options, source=f"examples/{name}.toml", formats=formats
        )
    return data, tuple(f"{w.category.__name__}: {w.message}" for w in caught)


@pytest.fixture(scope="module")
def reports(tmp_path_factory) -> dict[str, Built]:
    """Every example's report, rendered two at a time (the slowest first)."""
    folders = {name: tmp_path_factory.mktemp(name) for name in NAMES}
    order = sorted(NAMES, key=lambda n: n not in ("compressor_6stage", "steam_turbine"))
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(2, mp_context=context) as pool:
        futures = {name: pool.submit(_build, name, folders[name]) for name in order}
        results = {name: future.result() for name, future in futures.items()}
    built = {}
    for name in NAMES:
        data, warned = results[name]
        html = (folders[name] / "index.html").read_text(encoding="utf-8")
        built[name] = Built(data.rotor, data, folders[name], Page(html), html, warned, name)
    return built


@pytest.fixture(params=NAMES)
def report(request, reports) -> Built:
    return reports[request.param]


def test_the_realistic_machine_is_not_a_toy():
    model = rb.read_model(EXAMPLES / "compressor_6stage.toml")
    rotor = model.rotor
    assert len(rotor.segments) >= 20 and len(rotor.disks) >= 6
    assert any(s.inner_diameter > 0 for s in rotor.segments)
    assert model.options.operating_range is not None


def test_every_section_in_reading_order(report):
    assert report.page.sections[: len(SECTIONS)] == [key for key, _ in SECTIONS]
    for _, heading in SECTIONS:
        assert f"<h2>{heading}</h2>" in report.html


def test_every_figure_is_a_non_empty_file_referenced_from_the_page(report):
    figures = report.folder / "figures"
    files = sorted(p.name for p in figures.iterdir())
    assert files, "no figures"
    for name in files:
        path = figures / name
        assert path.stat().st_size > 1000, name
        assert f"figures/{name}" in report.page.images + report.page.links, name
        head = path.read_bytes()[:64]
        assert (
            head.startswith(b"\x89PNG")
            if name.endswith(".png")
            else b"<svg" in head or (head.startswith(b"<?xml"))
        )
    for src in report.page.images:
        assert (report.folder / src).is_file(), src
        assert src.endswith(".png")
        if report.name == SVG_EXAMPLE:
            assert (report.folder / src).with_suffix(".svg").is_file()
    keys = {Path(src).stem for src in report.page.images}
    expected = {"rotor", "campbell", "stability", "mode_shapes"}
    if any(b.tabulated for b in report.rotor.bearings):
        expected.add("bearing_coefficients")
    if report.data.has_unbalance:
        expected |= {"bode_disks", "bode_bearings", "response_db", "polar"}
        if report.data.near or report.data.operating:
            expected.add("orbits")
        if report.data.near:  # a forward critical speed in the speed range
            expected |= {"shaft_response", "stresses"}
    if report.data.assessment is not None:
        expected.add("api684_map")
        if report.data.assessment.stability is not None:
            expected.add("api684_level1")
    if report.data.static is not None:
        expected.add("static_line")
    if report.data.interference is not None:
        expected.add("interference")
    if report.data.magnetic:
        expected.add("sensitivity")
    if report.data.pedestals is not None:
        expected.add("pedestal_response")
    assert keys == expected


def test_every_data_file_is_written_and_linked(report):
    data = report.folder / "data"
    names = {p.name for p in data.iterdir()}
    tables = {f"{k}.csv" for k in json.loads((data / "report.json").read_text())["tables"]}
    assert names == set(data_files(report.data)) | tables  # no backward copy if anisotropic
    for name in names:
        assert (data / name).stat().st_size > 0
        assert f"data/{name}" in report.page.links, name
    for href in report.page.links:
        assert not href.startswith(("http:", "https:", "//")), href
        if not href.startswith("#"):
            assert (report.folder / href).is_file(), href
    for name in names - {"report.json", "model.toml"}:
        rows = list(csv.reader(io.StringIO((data / name).read_text())))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), name


def test_model_summary_matches_the_model(report):
    rotor, page = report.rotor, report.page
    _, rows = page.table("model")
    values = {row[0][0]: row[1] for row in rows}
    assert float(values["total mass"][1]) == rotor.mass
    assert float(values["shaft length"][1]) == rotor.length
    assert page.column("segments", "length [m]") == [s.length for s in rotor.segments]
    if all(b.k is not None for b in rotor.bearings):  # (matrices are checked apart)
        assert page.column("bearings", "k [N/m]") == [b.k for b in rotor.bearings]
    if rotor.disks:
        assert page.column("disks", "mass [kg]") == [d.mass for d in rotor.disks]
    assert rb.load_model(report.folder / "data" / "model.toml") == rotor


def test_table_text_shows_the_exact_values_rounded(report):
    for key in report.page.tables:
        _, rows = report.page.table(key)
        for row in rows:
            for text, value in row:
                if value is not None:
                    assert text == format_value(float(value)), (key, text, value)


def test_critical_speeds_equal_the_api(report):
    rotor, page, data = report.rotor, report.page, report.data
    modes = data.options.modes
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        api = rb.critical_speeds(rotor, count=modes)
        bare = rb.critical_speeds(rotor.with_options(shaft_gyroscopic=False), count=modes)
    expected = np.concatenate([api.forward, api.backward])
    np.testing.assert_allclose(
        page.column("critical_speeds", "critical speed [rad/s]"), expected, rtol=1e-12
    )
    np.testing.assert_allclose(
        page.column("critical_speeds", "shaft GM neglected [rad/s]"),
        np.concatenate([bare.forward, bare.backward]),
        rtol=1e-12,
    )
    headers, _ = page.table("critical_speeds")
    if rotor.damped:
        np.testing.assert_allclose(
            page.column("critical_speeds", "log decrement [-]"),
            np.concatenate([api.forward_log_dec, api.backward_log_dec]),
            rtol=1e-10,
        )
    else:
        assert "log decrement [-]" not in headers
    # The Campbell diagram's crossings are the same critical speeds, all of them, but
    # the critically damped (API 684: log dec > pi / 2.5, no resonance), where the 1X
    # line only grazes a branch: the diagram names those in its notes, unrefined.
    low, high = data.options.speed_range
    for direction in ("forward", "backward"):
        speeds = api.direction(direction)
        decs = api.log_dec(direction)
        grazing = np.zeros(speeds.size, dtype=bool) if decs is None else decs > np.pi / 2.5
        # (Up to the highest of the count asked for: the range may hold more.)
        top = speeds.max(initial=0.0) * (1 + 1e-9)
        crossings = [
            c.speed
            for c in data.campbell.crossings
            if c.direction == direction and c.speed <= top and not c.critically_damped
        ]
        inside = (speeds > low) & (speeds < high)
        np.testing.assert_allclose(sorted(crossings), speeds[inside & ~grazing], rtol=1e-8)
        refined = np.array([c.speed for c in data.campbell.crossings if c.critically_damped])
        for speed in speeds[inside & grazing]:
            found = refined.size and np.min(np.abs(refined - speed)) <= 1e-8 * speed
            named = any("critically damped" in note for note in data.campbell.warnings)
            assert found or named, speed
    # The mode shapes are taken at them, those in the speed range (nothing is drawn
    # beyond it: the table lists those, marked).
    assert len(data.modes) == np.sum((expected >= low) & (expected <= high))
    for mode in data.modes:
        # (A planar or mixed mode is listed under the direction that dominates.)
        listed = (
            api.direction(mode.direction)
            if mode.direction in ("forward", "backward")
            else np.concatenate([api.forward, api.backward])
        )
        assert np.min(np.abs(listed - mode.speed)) < 1e-8 * mode.speed


def test_mode_shapes_equal_the_api(reports):
    data = reports["kandouci2024"].data
    api = rb.critical_mode_shapes(data.rotor, count=data.options.modes)
    assert [m.direction for m in api] == [m.direction for m in data.modes]
    for mine, theirs in zip(data.modes, api, strict=True):
        assert abs(mine.eigenvalue - theirs.eigenvalue) < 1e-12 * abs(theirs.eigenvalue)
        np.testing.assert_allclose(mine.W, theirs.W, atol=1e-9)


def test_resonance_peaks_equal_the_api_peak_reading(report):
    rotor, data, page = report.rotor, report.data, report.page
    if not rotor.isotropic:
        pytest.skip("the peak reading of critical_speeds is for isotropic supports")
    if not rotor.damped:
        assert all(math.isinf(p.amplitude) for p in data.peaks)
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # a mode without a peak there
        reading = rb.critical_speeds(
            rotor, count=data.options.modes, method="peak", at=rotor.disks[0].x
        )
    for direction in ("forward", "backward"):
        mine = np.array([p.speed for p in data.peaks_at(0, direction)])
        critical = data.critical.direction(direction)
        low, high = data.options.speed_range
        inside = (critical >= low) & (critical <= high)
        api = reading.direction(direction)[inside]
        # A peak beyond the top of the speed range is not read (the sweep ends there).
        api = np.where(api <= high, api, np.nan)
        # Both are the maximum of the exact response (one maximiser). A peak is flat:
        # |W| changes by about (d Omega / width)^2 of itself, so round-off in |W|
        # (1e-13 relative) leaves the speed free to about 1e-6 of the half-power width
        # 2 zeta Omega (measured: at most 1.4e-6); 1e-5 widths bounds that.
        width = critical[inside] * data.critical.log_dec(direction)[inside] / np.pi
        assert np.array_equal(np.isnan(mine), np.isnan(api))
        assert np.all(np.abs(mine - api)[~np.isnan(api)] < 1e-5 * width[~np.isnan(api)])
    found = [p for p in data.peaks if p.found]
    speeds = np.array([p.speed for p in found])
    positions = [data.positions[p.position].x for p in found]
    for direction in ("forward", "backward"):
        pick = [i for i, p in enumerate(found) if p.direction == direction]
        response = rb.unbalance_response(rotor, speeds[pick], at=positions, direction=direction)
        exact = response.amplitude[np.arange(len(pick)), [found[i].position for i in pick]]
        np.testing.assert_array_equal([found[i].amplitude for i in pick], exact)
    assert data.positions[0].x == rotor.disks[0].x
    shown = page.column("peaks", "peak speed [rad/s]")
    assert shown == [p.speed if p.found else None for p in data.peaks]
    rp = page.column("critical_speeds", "resonance peak at disk 1 [rad/s]")
    assert [v for v in rp if v is not None] == [
        p.speed for d in ("forward", "backward") for p in data.peaks_at(0, d) if p.found
    ]


def test_response_files_equal_the_api(report):
    rotor, data = report.rotor, report.data
    if not data.has_unbalance:
        return
    with (report.folder / "data" / "response_forward.csv").open() as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    pick = body[:: max(1, len(body) // 7)]
    speeds = np.array([float(r[0]) for r in pick])
    response = rb.unbalance_response(rotor, speeds, at=[p.x for p in data.positions])
    for p, position in enumerate(data.positions):
        k = header.index(f"{position.label} |W| [m]")
        np.testing.assert_array_equal([float(r[k]) for r in pick], response.amplitude[:, p])
        np.testing.assert_array_equal([float(r[k + 1]) for r in pick], response.phase[:, p])
    # The uniform grid is in the sweep, and the sweep is dense at each critical speed.
    low, high = data.options.speed_range
    uniform = np.linspace(low, high, SPEED_POINTS)
    uniform = uniform[uniform > 0]
    if not rotor.damped:  # except where an undamped critical speed would be hit
        critical = np.concatenate([data.critical.forward, data.critical.backward])
        gap = np.abs(uniform[:, None] / critical[None, :] - 1).min(axis=1)
        uniform = uniform[gap >= UNDAMPED_CLOSEST]
    assert np.isin(uniform, data.forward.speed).all()
    if rotor.damped:
        widths = data.critical.forward * data.critical.forward_log_dec / np.pi  # 2 zeta Omega
        for speed, width in zip(data.critical.forward, widths, strict=True):
            if low <= speed <= high:
                assert (np.abs(data.forward.speed - speed) <= 4 * width).sum() >= 190


def test_stress_table_equals_the_api(report):
    rotor, data, page = report.rotor, report.data, report.page
    if not data.has_unbalance:
        return
    if not data.near:  # no forward critical speed in the speed range (the turbine)
        assert "max_stress" not in page.tables
        assert "No forward critical speed lies in the speed range" in report.html
        return
    at = page.column("max_stress", "evaluated at [rad/s]")
    stress = page.column("max_stress", "max reduced stress [MPa]")
    where = page.column("max_stress", "at x [m]")
    # Near each forward critical speed in the speed range (none drawn beyond it).
    low, high = data.options.speed_range
    forward = data.critical.forward[
        (data.critical.forward >= low) & (data.critical.forward <= high)
    ]
    assert len(at) == forward.size
    for speed, value, x in zip(at, stress, where, strict=True):
        exact = rb.shaft_stresses(rotor, speed)
        assert value == exact.max_reduced / 1e6 and x == exact.x_max
    expected = forward if rotor.damped else 0.99 * forward
    np.testing.assert_allclose(at, expected, rtol=1e-15)
    allowable = data.options.allowable_stress
    headers, rows = page.table("max_stress")
    if allowable is None:
        assert "verdict" not in headers
    else:
        verdicts = [row[headers.index("verdict")][0] for row in rows]
        assert verdicts == ["exceeds" if v > allowable / 1e6 else "ok" for v in stress]


def test_warnings_are_on_the_page_and_issued_once(report):
    data = report.data
    assert list(report.warned) == [f"RotorbeamWarning: {w}" for w in data.warnings], (
        "each numerical warning is issued once, and no other warning"
    )
    shown = data.options.units.in_text  # the page's speeds are in the model's unit
    for text in data.warnings + data.notes:
        assert html.escape(shown(text)) in report.html
    if not data.warnings:
        assert "The analyses raised no numerical" in report.html


def test_design_notes():
    """Examples whose results an engineer must be told about."""
    # c = 2000 N s/m: the paper's rotor goes past its allowable stress at its first two
    # critical speeds; undamped rotors get the "unbounded" note.
    rotor, options = read_with(
        EXAMPLES / "kandouci2024_c2000.toml", speed_points=50, operating_range=(1000.0, 1100.0)
    )
    data = collect(rotor, options)
    notes = " ".join(data.notes)
    assert "above the allowable" in notes
    assert "inside the operating range" in notes
    assert data.options.speed_range == (0.0, 4000.0) and data.options.speed_range_given


def test_default_speed_range_covers_the_critical_speeds():
    rotor, options = read_with(EXAMPLES / "friswell_5_9_9.toml", speed_points=30)
    data = collect(rotor, replace(options, speed_range=None))
    top = max(data.critical.forward.max(), data.critical.backward.max())
    assert len(data.campbell.crossings) == 6, "the highest critical speed is crossed too"
    assert data.options.speed_range == (0.0, 1.25 * top)
    assert not data.options.speed_range_given
    assert not any("outside the speed range" in n for n in data.notes)
    assert "bearings have no damping" in " ".join(data.notes)


def test_sweep_grid_clusters():
    centres, widths = np.array([100.0, 400.0]), np.array([0.2, 1.0])
    speeds = sweep_speeds((0.0, 500.0), 11, centres, widths, damped=True)
    assert speeds[0] > 0 and speeds[-1] == 500.0 and np.all(np.diff(speeds) > 0)
    assert np.isin(np.linspace(50, 500, 10), speeds).all()
    for c, w in zip(centres, widths, strict=True):
        assert (np.abs(speeds - c) <= 4 * w).sum() >= 200
    undamped = sweep_speeds((0.0, 500.0), 11, centres, widths, damped=False)
    for c in centres:
        assert np.min(np.abs(undamped - c)) >= UNDAMPED_CLOSEST * c * (1 - 1e-12)
        assert (np.abs(undamped - c) < 0.01 * c).sum() >= 100


def test_a_rotor_without_unbalance(tmp_path):
    rotor, options = read_with(EXAMPLES / "friswell_5_9_1.toml", speed_points=20, modes=1)
    rotor = replace(rotor, disks=tuple(replace(d, eccentricity=0.0) for d in rotor.disks))
    data = collect(rotor, options, campbell_points=5)
    index = write_report(data, tmp_path, formats=("png",))
    html = index.read_text()
    assert "No disk is unbalanced" in html and "no disk has an eccentricity" in html
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == [
        "campbell.png",
        "interference.png",  # the torsional interference diagram: unbalance or not
        "mode_shapes.png",
        "rotor.png",
        "stability.png",
        "static_line.png",
    ]


def test_command_line(tmp_path, capsys):
    folder = tmp_path / "out"
    model = str(EXAMPLES / "friswell_5_9_9.toml")
    status = main(["report", model, "-o", str(folder), "--speed-points", "40", "--modes", "1"])
    out, err = capsys.readouterr()
    assert status == 0, err
    assert (folder / "index.html").is_file()
    assert f"report: {folder / 'index.html'}" in out
    assert "critical speeds" in out and "largest reduced stress" in out
    assert len(out.splitlines()) < 30, "one screen"
    assert err == "", "no progress bar when stderr is not a terminal"
    document = json.loads((folder / "data" / "report.json").read_text())
    assert document["options"]["speed_points"] == 40 and document["options"]["modes"] == 1


def test_command_line_errors(tmp_path, capsys):
    status = main(["report", str(tmp_path / "missing.toml"), "-o", str(tmp_path)])
    assert status == 2 and "cannot read the model file" in capsys.readouterr().err
    model = str(EXAMPLES / "friswell_5_9_9.toml")
    status = main(["report", model, "-o", str(tmp_path), "--speed-points", "3"])
    assert status == 2 and "speed_points" in capsys.readouterr().err


def test_numerical_warnings_are_collected_once_and_shown(monkeypatch, tmp_path):
    import rotorbeam.report.steps as steps  # where the report's steps look it up

    real = steps.shaft_response

    def troubled(rotor, speed, **kwargs):
        warnings.warn("chain method ill-conditioned (a test)", rb.RotorbeamWarning, stacklevel=2)
        warnings.warn("something else", UserWarning, stacklevel=2)
        return real(rotor, speed, **kwargs)

    monkeypatch.setattr(steps, "shaft_response", troubled)
    rotor, options = read_with(EXAMPLES / "friswell_5_9_9.toml", speed_points=20, modes=2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        data = collect(rotor, options)
    messages = [(w.category, str(w.message)) for w in caught]
    assert messages.count((rb.RotorbeamWarning, "chain method ill-conditioned (a test)")) == 1
    assert messages.count((UserWarning, "something else")) == 2, "other warnings pass through"
    assert data.warnings == ("chain method ill-conditioned (a test)",)
    monkeypatch.setattr(steps, "shaft_response", real)
    html = write_report(data, tmp_path, formats=("png",)).read_text()
    assert '<li class="numerical">chain method ill-conditioned (a test)</li>' in html
    assert "1 numerical warning" in html


def _csv_rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def test_orbit_file_equals_the_api(report):
    """orbits.csv holds the ellipses drawn: near each forward critical speed and at the
    ends of the operating range."""
    data = report.data
    path = report.folder / "data" / "orbits.csv"
    if not data.has_unbalance:
        return
    rows = _csv_rows(path)
    ends = data.options.operating_range
    speeds = len(data.near) + (0 if ends is None else sum(s > 0 for s in ends))
    assert len(rows) == speeds * len(data.positions)
    at = [p.x for p in data.positions]
    for row in rows[:: max(1, len(rows) // 9)]:
        response = rb.unbalance_response(data.rotor, [float(row["speed [rad/s]"])], at=at)
        p = [q.label for q in data.positions].index(row["position"])
        assert float(row["Re Y [m]"]) == pytest.approx(response.y[0, p].real, rel=1e-9, abs=1e-18)
        assert float(row["semi-major axis [m]"]) == pytest.approx(response.major[0, p], rel=1e-9)
        assert float(row["semi-minor axis [m]"]) == pytest.approx(response.minor[0, p], rel=1e-9)
        if data.rotor.isotropic:  # (anisotropic supports may whirl backward)
            assert row["whirl"] == "forward", "isotropic supports whirl forward"


# --- anisotropic and speed-dependent supports -----------------------------------------


def _supported(kind: str) -> rb.Rotor:
    from rotors import anisotropic_rotor, tabulated_rotor

    return (anisotropic_rotor if kind == "anisotropic" else tabulated_rotor)()


#: The report options of the supported rotors' reports.
SUPPORTED = rb.ReportOptions(speed_points=60, modes=2, operating_range=(1000.0, 1100.0))


@pytest.fixture(scope="module", params=["anisotropic", "tabulated"])
def supported(request, tmp_path_factory):
    """The report of the paper's rotor on anisotropic, cross-coupled (and tabulated)
    bearings. ``dump_model`` cannot write such bearings yet: data/model.toml is a stub."""
    import rotorbeam.report.data as report_data

    rotor = _supported(request.param)
    folder = tmp_path_factory.mktemp(request.param)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        data = collect(rotor, SUPPORTED, campbell_points=21)
    real = report_data.dump_model
    report_data.dump_model = lambda rotor, options=None: "# not written yet\n"
    try:
        index = write_report(data, folder, formats=("png", "svg"))
    finally:
        report_data.dump_model = real
    html = index.read_text(encoding="utf-8")
    return request.param, data, folder, Page(html), html


def test_anisotropic_report_has_every_figure(supported):
    kind, data, folder, page, _ = supported
    keys = {Path(src).stem for src in page.images}
    expected = {"rotor", "campbell", "stability", "mode_shapes", "orbits", "shaft_response"}
    expected |= {"bode_disks", "bode_bearings", "response_db", "polar", "stresses"}
    expected.add("interference")  # the torsional section's
    if kind == "tabulated":
        expected.add("bearing_coefficients")
    if data.static is not None:
        expected.add("static_line")
    assert keys == expected
    for key in keys:
        for fmt in ("png", "svg"):
            assert (folder / "figures" / f"{key}.{fmt}").stat().st_size > 1000, key
    rows = _csv_rows(folder / "data" / "orbits.csv")
    assert len(rows) == (len(data.near) + 2) * len(data.positions)
    assert {"forward", "backward"} & {r["whirl"] for r in rows}
    header = list(_csv_rows(folder / "data" / "response_forward.csv")[0])
    assert "disk 1 |A| forward [m]" in header and "disk 1 |B| backward [m]" in header
    header = list(_csv_rows(folder / "data" / "campbell.csv")[0])
    assert "F1 whirl" in header and "F1 unstable" in header


def test_anisotropic_orbit_figure_in_the_report(supported):
    from rotorbeam.report.figures import _build

    _, data, *_ = supported
    figure = _build("orbits")(data)
    assert len(figure.axes) == (len(data.near) + 2) * len(data.positions)
    texts = {t.get_text() for t in figure.legends[0].get_texts()}
    assert {"forward whirl", "t = 0", "direction of motion", "major axis"} <= texts
    bode = _build("bode_disks")(data)
    labels = [t.get_text() for t in bode.axes[0].get_legend().get_texts()]
    assert {"forward component |A|", "backward component |B|"} <= set(labels)


def test_anisotropic_bearing_table_shows_the_matrices(supported):
    kind, data, _, page, _ = supported
    headers, rows = page.table("bearings")
    for name in ("kyy [N/m]", "kyz [N/m]", "kzy [N/m]", "kzz [N/m]", "cyy [N s/m]", "czz [N s/m]"):
        assert name in headers
    support = [row[headers.index("support")][0] for row in rows]
    assert all(s.startswith("anisotropic") for s in support if s)
    kyz = page.column("bearings", "kyz [N/m]")
    if kind == "anisotropic":
        assert kyz == [0.2 * b.kyy for b in data.rotor.bearings]
        assert len(rows) == len(data.rotor.bearings)
    else:
        assert len(rows) == 3 * len(data.rotor.bearings), "a row per table speed"
        assert "table: 3 speeds from 0 to 4000 rad/s" in support[0]
        speeds = page.column("bearings", "speed [rad/s]")
        assert speeds == [0.0, 2000.0, 4000.0] * len(data.rotor.bearings)
        assert kyz == [v for b in data.rotor.bearings for v in b.kyz]
    assert "Bearings (anisotropic: B1, B2, B3)" in supported[4]


def test_unstable_branches_are_named_on_the_page(supported):
    _, data, _, _, html = supported
    assert data.campbell.unstable.any()
    assert any("UNSTABLE" in w for w in data.warnings), "Campbell's warnings reach the report"
    notes = [n for n in data.notes if n.startswith("UNSTABLE: the whirl branch")]
    assert notes and "must not run there" in notes[0]
    for text in data.warnings + data.notes:
        assert escape(text) in html
    assert re.search(r'<li class="numerical">campbell: branch \d+ \(forward\) is UNSTABLE', html)
    assert re.search(r"UNSTABLE: F\d", html), "at a glance"


def test_api684_assessment_section(reports):
    # The showcase carries the whole assessment; the examples without [machine] say so.
    built = reports["compressor_6stage"]
    assessment = built.data.assessment
    assert assessment is not None and assessment.modes
    page = built.page
    assert {"api684_machine", "api684_mode_1", "api684_defaults"} <= set(page.tables)
    headers, rows = page.table("api684_mode_1")
    assert headers == ["#", "check", "value", "limit", "unit", "clause", "result", "note"]
    results = {row[1][0]: row[6][0] for row in rows}
    assert set(results.values()) <= {"pass", "fail", "info", "not checked"}
    assert {
        "Q_0 / Q_A",
        "A_max at the probes",
        "separation margin (below the operating range)",
    } <= (set(results))
    assert sum(name.startswith("clearance: ") for name in results) == 4
    # U in g mm as the table shows it: 6350 W / N with W the rotor's mass (two bearings,
    # statics), N = 11500 rpm, applied as 2U at one antinode for mode 1 (exact: 1e-9 of
    # the six digits' rounding is not asked; the cell's data-value is exact).
    k = [row[1][0] for row in rows].index("unbalance U")
    u = float(rows[k][2][1])
    assert u == pytest.approx(6350 * built.rotor.mass / (1204.277 * 60 / (2 * np.pi)), rel=1e-9)
    assert rows[k][4][0] == "g mm"
    for key in ("api684_map", "api684_level1"):
        assert f"figures/{key}.png" in page.images
    assert "q_A in N/m" in built.html
    others = [name for name in NAMES if reports[name].rotor.machine is None]
    assert others
    for name in others:
        assert "Not assessed: the model file has no [machine] table" in reports[name].html


def test_the_page_links_only_the_figure_files_written(reports, tmp_path):
    png_only = reports["friswell_5_9_1"]
    assert not any(link.endswith(".svg") for link in png_only.page.links)
    assert not list((png_only.folder / "figures").glob("*.svg"))
    both = reports[SVG_EXAMPLE]
    svgs = [link for link in both.page.links if link.endswith(".svg")]
    assert svgs and all((both.folder / link).is_file() for link in svgs)
    # The page shows the PNG: a report without it is refused before anything is written.
    with pytest.raises(rb.RotorbeamError, match=r"formats = \['svg'\].*give 'png'"):
        write_report(png_only.data, tmp_path / "svg_only", formats=("svg",))
    assert not (tmp_path / "svg_only").exists()


def test_collect_computes_the_rotors_critical_speeds_once(monkeypatch):
    # The report's critical speeds feed the peaks, the mode shapes, the responses near
    # them and the API 684 checks: the rotor's own are computed once (the other call is
    # the rotor with the shaft's gyroscopic moment neglected, a different rotor).
    import rotorbeam.analysis.critical as critical_module
    from rotorbeam.machine import Machine
    from rotorbeam.report import steps  # where the report's steps look it up

    rotor, options = read_with(EXAMPLES / "kandouci2024.toml", speed_points=20, modes=2)
    mcs = 0.8 * rb.critical_speeds(rotor, count=2).forward[1]
    rotor = replace(rotor, machine=Machine(min_speed=0.7 * mcs, mcs=mcs, trip=1.05 * mcs))
    calls = []
    real = critical_module.critical_speeds

    def counted(rotor_, **kwargs):
        calls.append(rotor_.shaft_gyroscopic)
        return real(rotor_, **kwargs)

    monkeypatch.setattr(critical_module, "critical_speeds", counted)
    monkeypatch.setattr(steps, "critical_speeds", counted)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        data = collect(rotor, options, campbell_points=5)
    assert data.assessment is not None and data.assessment.modes
    assert calls.count(True) == 1 and calls.count(False) == 1
