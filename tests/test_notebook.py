"""Rotors and results in a notebook: the HTML of ``_repr_html_`` and docs/notebook.md.

The HTML is parsed with :mod:`html.parser` (tags balanced, tables read cell by cell)
and its numbers are compared with the model's own values, printed as the tables
print them (6 significant digits), or with totals worked out by hand here. The
doc's cells run as a notebook runs them: the last expression of a cell is shown
(its ``_repr_html_`` built and parsed), and each ``text`` block after a cell is
that value's ``repr``.
"""

from __future__ import annotations

import ast
import dataclasses
import html
import json
import math
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import notebook
from rotorbeam.notebook import MAX_ROWS, headline_rows

from conftest import EXAMPLES, ROOT, uniform_shaft

#: Elements HTML writes without an end tag.
VOID = {"br", "hr", "img", "meta", "link", "input", "col", "wbr"}
#: A rotor's display costs at most what one inline PNG figure of the report's width
#: costs in a saved notebook (7.5 x 3 in at 100 dpi: 30-60 kB in base64). Measured:
#: 22.7 kB for the paper's rotor, 52 kB for the 25-segment compressor, 55 kB for an
#: 80-segment shaft (tables cut at MAX_ROWS rows, stations unlabelled).
MAX_ROTOR_HTML = 64_000
#: A result's display: fixed parts (about 1 kB) + at most 12 settings of 120
#: characters + 3 warnings of 300 + the headline (repr-sized, under 300 characters),
#: each with its markup: about 6 kB at worst; measured 1.0-1.9 kB.
MAX_RESULT_HTML = 8_000


class Page(HTMLParser):
    """Parses HTML, checks that tags balance, and reads the tables."""

    def __init__(self, text: str) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[str] = []
        self.tags: list[str] = []
        self.texts: list[str] = []
        self.svg_texts: list[str] = []
        self.tables: list[dict] = []
        self._cell: list[str] | None = None
        self._label: list[str] | None = None
        self._last_label = ""
        self.feed(text)
        self.close()
        assert not self.stack, f"unclosed tags {self.stack}"

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag in VOID:
            return
        self.stack.append(tag)
        if tag == "table":
            self.tables.append({"label": self._last_label, "columns": [], "rows": []})
        elif tag == "tr":
            self.tables[-1]["rows"].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag in ("caption", "summary"):
            self._label = []

    def handle_startendtag(self, tag, attrs):
        self.tags.append(tag)

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes {self.stack[-1:]}"
        self.stack.pop()
        if tag in ("td", "th"):
            text = "".join(self._cell)
            table = self.tables[-1]
            if tag == "th":
                table["columns"].append(text)
            else:
                table["rows"][-1].append(text)
            self._cell = None
        elif tag == "tr" and not self.tables[-1]["rows"][-1]:
            self.tables[-1]["rows"].pop()  # the header row
        elif tag in ("caption", "summary"):
            label = "".join(self._label)
            self._label = None
            if tag == "caption":
                self.tables[-1]["label"] = label
            else:
                self._last_label = label

    def handle_data(self, data):
        self.texts.append(data)
        if "svg" in self.stack:
            self.svg_texts.append(data.strip())
        for part in (self._cell, self._label):
            if part is not None:
                part.append(data)

    def table(self, label: str) -> dict:
        found = [t for t in self.tables if t["label"].startswith(label)]
        assert len(found) == 1, (label, [t["label"] for t in self.tables])
        return found[0]


def shown(value: float) -> str:
    """A number as the tables print it."""
    return f"{value:.6g}"


def column(table: dict, name: str) -> list[str]:
    k = table["columns"].index(name)
    return [row[k] for row in table["rows"] if len(row) == len(table["columns"])]


@pytest.fixture(scope="module")
def small_rotor() -> rb.Rotor:
    """Two segments, two disks, a flexible and a rigid bearing, names to escape."""
    steel = rb.Material.from_constants(E=210e9, nu=0.3, rho=7850.0, name="<i>steel</i>")
    segments = (
        rb.Segment(length=0.3, diameter=0.04, material=steel),
        rb.Segment(length=0.5, diameter=0.05, inner_diameter=0.01, material=steel),
    )
    disks = (
        rb.Disk(x=0.2, mass=12.345, Jd=0.0234, Jp=0.0456, eccentricity=2.5e-5, phase=math.pi / 2),
        rb.Disk(x=0.6, mass=3.21, Jd=0.005, Jp=0.009),
    )
    bearings = (
        rb.Bearing(x=0.0, k=1.5e7, c=250.0),
        rb.Bearing(x=0.8, k=math.inf, name="<b>&"),
    )
    name = "<script>alert('x')</script> & co"
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings, name=name)


@pytest.fixture(scope="module")
def small_page(small_rotor) -> tuple[str, Page]:
    text = small_rotor._repr_html_()
    return text, Page(text)


def test_the_rotor_is_drawn_as_inline_svg(small_page):
    text, page = small_page
    assert page.tags.count("svg") == 1
    assert text.index("<svg") < text.index("<table")  # the drawing first, then the tables
    assert not text.lstrip().startswith("<?xml") and "<!DOCTYPE" not in text
    # The drawing labels every disk and bearing (text as text, not glyph paths).
    assert {"D1", "D2", "B1", "B2"} <= set(page.svg_texts)
    assert "D3" not in page.svg_texts and "B3" not in page.svg_texts
    # matplotlib's style sheet is scoped to this drawing, not to the whole page.
    svg_id = re.search(r'<svg[^>]* id="([^"]+)"', text).group(1)
    assert "*{" not in text.replace(f"#{svg_id} *{{", "")


def test_the_tables_hold_the_models_numbers(small_rotor, small_page):
    _, page = small_page
    segments = page.table("Segments (2)")
    assert column(segments, "#") == ["1", "2"]
    assert column(segments, "length [m]") == ["0.3", "0.5"]
    assert column(segments, "inner diameter [m]") == ["0", "0.01"]
    disks = page.table("Disks (2)")
    assert column(disks, "#") == ["1", "2"]
    assert column(disks, "mass [kg]") == ["12.345", "3.21"]
    assert column(disks, "Jp [kg m^2]") == ["0.0456", "0.009"]
    assert column(disks, "phase [deg]") == ["90", "0"]
    assert column(disks, "unbalance m e [kg m]") == [shown(12.345 * 2.5e-5), "0"]
    bearings = page.table("Bearings (2)")
    assert column(bearings, "#") == ["1", "2"]
    assert column(bearings, "k [N/m]") == ["1.5e+07", "inf"]
    assert column(bearings, "c [N s/m]") == ["250", "0"]
    assert column(bearings, "support") == ["isotropic", "rigid"]
    # Totals against the hand formulas: rho pi (d^2 - d_in^2) / 4 L per segment.
    totals = dict(page.table("Totals")["rows"])
    shaft = 7850.0 * math.pi / 4 * (0.04**2 * 0.3 + (0.05**2 - 0.01**2) * 0.5)
    # 6 significant digits printed: within half a unit of the 6th digit, 5e-6.
    assert float(totals["shaft mass [kg]"]) == pytest.approx(shaft, rel=5e-6)
    assert float(totals["total mass [kg]"]) == pytest.approx(shaft + 12.345 + 3.21, rel=5e-6)
    assert float(totals["shaft length [m]"]) == pytest.approx(0.8, rel=5e-6)
    assert (totals["segments"], totals["disks"], totals["bearings"]) == ("2", "2", "2")


def test_every_header_says_its_unit(small_page):
    _, page = small_page
    words = {"#", "name", "material", "support", "quantity", "value"}
    for table in page.tables:
        for header in table["columns"]:
            assert header in words or re.search(r"\[[^\]]+\]$", header), header
    rows = page.table("Totals")["rows"]
    counts = {"segments", "disks", "bearings", "stations (solver)", "beam theory"}
    for label, _ in rows:
        assert label in counts or "shaft gyroscopic" in label or label.endswith("]"), label


def test_every_text_is_escaped(small_rotor, small_page):
    text, page = small_page
    assert not {"script", "b", "i"} & set(page.tags)
    assert "&lt;b&gt;&amp;" in text
    cells = [c for t in page.tables for row in t["rows"] for c in row]
    assert "<b>&" in cells and "<i>steel</i>" in cells
    assert small_rotor.name in "".join(page.texts)


def test_anisotropic_table_bearings_show_their_matrices_at_both_ends():
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    text = rotor._repr_html_()
    page = Page(text)
    assert len(text) < MAX_ROTOR_HTML
    bearings = page.table("Bearings (2)")
    columns = bearings["columns"]
    for name in ("kyy [N/m]", "kzy [N/m]", "czz [N s/m]", "speed [rad/s]", "name"):
        assert name in columns
    assert column(bearings, "name") == ["DE journal", "DE journal", "NDE journal", "NDE journal"]
    for n, bearing in enumerate(rotor.bearings):
        speeds, table = bearing.table()
        assert "table of 13 speeds" in bearings["rows"][2 * n][columns.index("support")]
        for row, r in zip(bearings["rows"][2 * n : 2 * n + 2], (0, -1), strict=True):
            assert row[columns.index("speed [rad/s]")] == shown(speeds[r])
            assert row[columns.index("kyz [N/m]")] == shown(table[r, 0, 0, 1])
            assert row[columns.index("cyy [N s/m]")] == shown(table[r, 1, 0, 0])


def test_a_long_rotor_is_cut_to_bounded_tables():
    rotor = uniform_shaft(pieces=80)
    text = rotor._repr_html_()
    page = Page(text)
    segments = page.table("Segments (80)")
    assert column(segments, "#") == [str(n) for n in range(1, MAX_ROWS + 1)]
    assert segments["rows"][-1] == [f"... and {80 - MAX_ROWS} more segments (not shown)"]
    # 81 stations are too many to label: no station number in the drawing.
    assert not {"40", "80"} & set(page.svg_texts)
    assert len(text) < MAX_ROTOR_HTML


@pytest.mark.parametrize("name", ["kandouci2024_units", "compressor_6stage"])
def test_the_examples_display_within_the_size_bound(name):
    rotor = rb.load_model(EXAMPLES / f"{name}.toml")
    text = rotor._repr_html_()
    page = Page(text)
    assert len(text) < MAX_ROTOR_HTML
    assert len(page.table("Segments")["rows"]) == len(rotor.segments)
    assert column(page.table("Disks"), "mass [kg]") == [shown(d.mass) for d in rotor.disks]


def test_importing_the_notebook_module_does_not_import_matplotlib():
    code = "import sys, rotorbeam.notebook; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# --- results -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def results(paper_rotor):
    rotor = paper_rotor
    return {
        "critical": rb.critical_speeds(rotor, count=2),
        "response": rb.unbalance_response(rotor, np.linspace(0.0, 4000.0, 11), at=[0.1, 0.5]),
        "stress": rb.shaft_stresses(rotor, 437.0, resolution=20),
        "whirl": rb.whirl_frequencies(rotor, 400.0, count=2),
        "campbell": rb.campbell(rotor, np.linspace(0.0, 600.0, 4), count=1),
    }


def headline_cells(page: Page) -> list[str]:
    return [c for row in page.table("Headline numbers")["rows"] for c in row]


def test_results_show_their_grid_and_headline_numbers(results):
    sizes = {
        "critical": {"direction": 2, "mode": 2},
        "response": {"speed": 11, "position": 2},
        "stress": {"position": results["stress"].x.size},
        "whirl": {"direction": 2, "mode": 2},
        "campbell": {"speed": 4, "branch": results["campbell"].frequency.shape[1]},
    }
    for name, result in results.items():
        text = result._repr_html_()
        page = Page(text)
        assert len(text) < MAX_RESULT_HTML, name
        assert type(result).__name__ in page.texts, name
        grid = page.table("Grid")
        assert {row[0]: int(row[1]) for row in grid["rows"]} == sizes[name], name
    critical = results["critical"]
    cells = headline_cells(Page(critical._repr_html_()))
    assert cells == [
        "forward",
        f"{shown(critical.forward[0])}, {shown(critical.forward[1])} rad/s",
        "backward",
        f"{shown(critical.backward[0])}, {shown(critical.backward[1])} rad/s",
    ]
    response = results["response"]
    page = Page(response._repr_html_())
    assert ["speed", "11", "from 0 to 4000 rad/s"] in page.table("Grid")["rows"]
    top = " ".join(headline_cells(page))
    assert f"{response.amplitude.max():.4g} m" in top
    stress = results["stress"]
    assert f"{stress.max_reduced / 1e6:.4g} MPa" in " ".join(
        headline_cells(Page(stress._repr_html_()))
    )
    whirl = results["whirl"]
    cells = headline_cells(Page(whirl._repr_html_()))
    assert cells[0::2] == ["forward", "backward"]
    assert shown(whirl.forward.frequency[0]) in cells[1]
    assert shown(whirl.backward.frequency[0]) in cells[3]


def test_every_kind_of_result_displays(paper_rotor):
    """The other result types: the page parses, names the type, stays small, and its
    headline table says what the repr says."""
    others = [
        rb.resonance_peaks(paper_rotor, at=0.2, count=2),
        rb.critical_mode_shapes(paper_rotor, count=1, resolution=20)[0],
        rb.critical_speed_map(paper_rotor, np.logspace(6.0, 9.0, 3), count=1),
        rb.characteristic(paper_rotor, np.array([100.0 + 1j, 200.0]), np.array([0.0, 10.0])),
        rb.separation_margins(
            np.array([300.0, 900.0]), np.array([8.0, np.nan]), min_speed=400.0, mcs=800.0
        ),
    ]
    for result in others:
        text = result._repr_html_()
        page = Page(text)
        name = type(result).__name__
        assert name in page.texts and len(text) < MAX_RESULT_HTML, name
        headline = result._data().headline
        cells = " ".join(c for c in headline_cells(page) if c)
        # The same words and numbers as the repr, only laid out as rows.
        assert sorted(cells.replace(",", " ").split()) == sorted(
            headline.replace(",", " ").replace(";", " ").replace(" = ", " ").split()
        ), name
    peaks = others[0]
    cells = headline_cells(Page(peaks._repr_html_()))
    listed = ", ".join(shown(v) for v in peaks.speed)  # every peak of the sweep
    assert peaks.speed.size >= 2 and cells[:2] == ["peaks at", f"{listed} rad/s"]


def test_result_html_does_not_grow_with_the_grid(paper_rotor, results):
    """No array is shown whole: 2001 speeds display like 11 (only the numbers differ)."""
    small = results["response"]._repr_html_()
    large = rb.unbalance_response(
        paper_rotor, np.linspace(0.0, 4000.0, 2001), at=[0.1, 0.5]
    )._repr_html_()
    assert abs(len(large) - len(small)) < 40
    assert len(large) < MAX_RESULT_HTML


def test_result_warnings_are_escaped_clipped_and_counted(results):
    noisy = dataclasses.replace(
        results["response"],
        warnings=tuple(f"<b>warning {n}</b> & " + "x" * 1000 for n in range(1, 6)),
    )
    text = noisy._repr_html_()
    page = Page(text)
    assert "b" not in page.tags
    assert page.tags.count("li") == 4  # three quoted, then "and 2 more"
    assert "5 warning(s):" in page.texts
    assert "... and 2 more" in page.texts
    assert "<b>warning 1</b> & xxx" in "".join(page.texts)
    assert "warning 4" not in text
    assert len(text) < MAX_RESULT_HTML


@pytest.mark.parametrize(
    ("headline", "rows"),
    [
        (
            "forward 440.1, 1070 rad/s; backward 387.3, 1037 rad/s",
            [("forward", "440.1, 1070 rad/s"), ("backward", "387.3, 1037 rad/s")],
        ),
        (
            "forward 437.6, 1062 rad/s, backward 386.5, 1050 rad/s",
            [("forward", "437.6, 1062 rad/s"), ("backward", "386.5, 1050 rad/s")],
        ),
        (
            "largest amplitude 9.9e-06 m at 3400 rad/s, x = 0.6 m",
            [("largest amplitude", "9.9e-06 m at 3400 rad/s, x = 0.6 m")],
        ),
        (
            "Q_0 = 1e+06 N/m, Q_A = 2e+06 N/m, Q_0/Q_A = 0.5",
            [("Q_0", "1e+06 N/m"), ("Q_A", "2e+06 N/m"), ("Q_0/Q_A", "0.5")],
        ),
        (
            "whirl 440 rad/s, log dec 0.0023, residual 1e-10",
            [("whirl", "440 rad/s"), ("log dec", "0.0023"), ("residual", "1e-10")],
        ),
        (
            "4 branches; 1X crossings at 440, 387 rad/s",
            [("", "4 branches"), ("", "1X crossings at 440, 387 rad/s")],
        ),
        ("forward none rad/s", [("forward", "none rad/s")]),
        ("12 checks, 3 failing", [("", "12 checks, 3 failing")]),
        ("", []),
    ],
)
def test_headline_rows(headline, rows):
    assert headline_rows(headline) == rows


def test_the_display_is_the_same_each_time(small_rotor):
    """No hidden state: the same rotor gives the same page (reproducible notebooks)."""
    assert small_rotor._repr_html_() == notebook.rotor_html(small_rotor)


# --- docs/notebook.md ---------------------------------------------------------------


def _blocks(text: str) -> list[tuple[str, str]]:
    return re.findall(r"^```(\w+)\n(.*?)^```$", text, flags=re.DOTALL | re.MULTILINE)


def _run_cell(source: str, namespace: dict) -> object:
    """Run a cell as a notebook does: its last expression is its value."""
    tree = ast.parse(source)
    last = tree.body[-1] if tree.body and isinstance(tree.body[-1], ast.Expr) else None
    body = tree.body[:-1] if last is not None else tree.body
    exec(compile(ast.Module(body=body, type_ignores=[]), "<cell>", "exec"), namespace)
    if last is None:
        return None
    return eval(compile(ast.Expression(last.value), "<cell>", "eval"), namespace)


def test_the_notebook_doc_runs_and_its_outputs_hold(tmp_path, monkeypatch):
    blocks = _blocks((ROOT / "docs" / "notebook.md").read_text(encoding="utf-8"))
    assert [kind for kind, _ in blocks].count("python") >= 5
    (tmp_path / "examples").symlink_to(EXAMPLES)  # the cells run from the repository's root
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    value = None
    shown_html = 0
    checked = 0
    for kind, source in blocks:
        if kind == "python":
            value = _run_cell(source, namespace)
            if hasattr(value, "_repr_html_"):  # what the notebook shows
                Page(value._repr_html_())
                shown_html += 1
        elif kind == "text":
            assert repr(value) == source.rstrip("\n")
            checked += 1
    assert shown_html >= 3  # the rotor, the critical speeds, the response
    assert checked >= 5
    for name in ("critical", "response", "frame", "figure"):
        assert name in namespace
    assert namespace["figure"].axes


# --- in a browser ----------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

#: Measures the drawings and the style around them once the page has loaded.
PROBE = """
<p id="outside">outside the drawings</p>
<script>
window.addEventListener("load", function () {
  var out = Array.prototype.map.call(document.querySelectorAll("svg"), function (svg) {
    var box = svg.getBoundingClientRect();
    var path = svg.querySelector("path");
    return {width: box.width, height: box.height, join: getComputedStyle(path).strokeLinejoin};
  });
  var pre = document.createElement("pre");
  pre.id = "check";
  pre.textContent = JSON.stringify(
    {svgs: out, outside: getComputedStyle(document.getElementById("outside")).strokeLinejoin});
  document.body.appendChild(pre);
});
</script>
"""


@pytest.mark.skipif(CHROMIUM is None, reason="no headless browser (Debian's chromium)")
def test_two_rotors_render_on_one_page_without_restyling_it(tmp_path, small_rotor):
    """As a notebook page holds them: two drawings of a sensible size, each with its
    own line joins, and nothing outside them restyled."""
    paper = rb.load_model(EXAMPLES / "kandouci2024_units.toml")
    body = paper._repr_html_() + small_rotor._repr_html_()
    page = tmp_path / "page.html"
    page.write_text(f"<!DOCTYPE html><html><body>{body}{PROBE}</body></html>", encoding="utf-8")
    command = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--proxy-server=127.0.0.1:9",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--window-size=1000,2000",
        "--virtual-time-budget=5000",
        "--dump-dom",
        page.as_uri(),
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    found = re.search(r'<pre id="check">(.*?)</pre>', done.stdout, re.S)
    assert found, done.stdout[-2000:]
    seen = json.loads(html.unescape(found.group(1)))
    assert len(seen["svgs"]) == 2
    for svg in seen["svgs"]:
        # 100 % of a 1000 px window, capped at 60em (960 px at 16 px); the height
        # follows the drawing's proportions.
        assert 600 < svg["width"] <= 1000 and 100 < svg["height"] < svg["width"]
        assert svg["join"] == "round"  # matplotlib's style sheet, scoped to its drawing
    assert seen["outside"] == "miter"  # the browser's default: the page is not restyled
