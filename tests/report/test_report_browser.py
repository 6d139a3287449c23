"""The report in a real browser: headless Chromium, no network, every image loaded,
the interactive figures drawn, zoomed, panned and read out.

Skipped, with the reason in the test summary, where Chromium is not installed
(Debian's ``chromium`` package; ``.ci/run`` installs it).
"""

from __future__ import annotations

import html as markup
import json
import os
import re
import shutil
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import plotting
from rotorbeam.report import build_report

from conftest import EXAMPLES, read_with


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return "/usr/bin/chromium" if os.access("/usr/bin/chromium", os.X_OK) else None


CHROMIUM = _chromium()
pytestmark = pytest.mark.skipif(
    CHROMIUM is None,
    reason="no headless browser: Debian's chromium is not installed "
    "(apt-get install -y chromium; .ci/run does it)",
)

#: Appended to a copy of the page: records load errors and writes what it saw
#: into the DOM, which --dump-dom prints.
CHECK = """
<script>
var failed = [];
window.addEventListener("error", function (e) {
  failed.push(e.target && e.target.src ? "load " + e.target.src : "script " + e.message);
}, true);
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var out = document.createElement("div");
  out.id = "browser-check";
  out.setAttribute("data-images", String(images.length));
  out.setAttribute("data-loaded", String(loaded.length));
  out.setAttribute("data-failed", failed.join(" | "));
  out.setAttribute("data-width", String(document.documentElement.scrollWidth));
  document.body.appendChild(out);
});
</script>
"""


def _browser(tmp: Path, *args: str) -> subprocess.CompletedProcess:
    command = [
        CHROMIUM,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--no-first-run",
        "--no-default-browser-check",
        "--hide-scrollbars",
        # No network: every host name fails to resolve, and no proxy is reached.
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--proxy-server=127.0.0.1:9",
        f"--user-data-dir={tmp / 'profile'}",
        *args,
    ]
    return subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    rotor, options = read_with(EXAMPLES / "kandouci2024.toml", speed_points=300)
    folder = tmp_path_factory.mktemp("browser")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return build_report(
            rotor, folder / "report", options=options, source="examples/kandouci2024.toml"
        )


@pytest.fixture(scope="module")
def page(built) -> Path:
    return built[1]


def test_the_page_renders_offline_and_every_image_loads(page, tmp_path):
    html = page.read_text(encoding="utf-8")
    # One script, the package's own, inline; the others are JSON data blocks.
    assert len(re.findall(r"<script>", html)) == 1
    assert len(re.findall(r"<script", html)) == 1 + html.count('type="application/json"')
    assert not re.search(r"<script[^>]*\ssrc=", html)
    assert not re.search(r"https?:", html), "no URL of any network in the page"
    assert not re.search(r"""(src|href)=["'](https?:)?//""", html), "nothing from a network"
    check = page.with_name("_browser_check.html")
    check.write_text(html.replace("</body>", CHECK + "</body>"), encoding="utf-8")
    result = _browser(
        tmp_path,
        "--window-size=1280,2000",
        "--virtual-time-budget=10000",
        "--dump-dom",
        check.as_uri(),
    )
    assert result.returncode == 0, result.stderr[-2000:]
    found = re.search(r'<div id="browser-check"([^>]*)>', result.stdout)
    assert found, "the page did not finish loading:\n" + result.stdout[-2000:]
    attributes = dict(re.findall(r'data-(\w+)="([^"]*)"', found.group(1)))
    assert attributes["failed"] == ""
    images = int(attributes["images"])
    assert images >= 9 and attributes["loaded"] == attributes["images"], attributes
    assert int(attributes["width"]) <= 1280, "no horizontal scrolling at 1280 px"


def test_screenshot(page, tmp_path):
    shot = page.with_name("screenshot.png")
    result = _browser(tmp_path, "--window-size=1280,2000", f"--screenshot={shot}", page.as_uri())
    assert result.returncode == 0, result.stderr[-2000:]
    data = shot.read_bytes()
    assert data.startswith(b"\x89PNG")
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (1280, 2000)
    assert len(data) > 100_000, "a page with figures, not a blank one"
    print(f"screenshot: {shot}")


#: Appended to a copy of the page: checks the interactive figures with synthetic
#: events (wheel, mousemove, drag, double-click) on the Bode plot at the disks and
#: writes what it saw, as JSON, into the DOM. TARGET is a data point to zoom and
#: hover at.
INTERACTIVE_CHECK = """
<script>
var failed = [];
window.addEventListener("error", function (e) {
  failed.push(e.target && e.target.src ? "load " + e.target.src : "script " + e.message);
}, true);
/* Pixels of a panel's plot area that are not white. */
function inked(panel) {
  var ratio = window.devicePixelRatio || 1, c = panel.canvas;
  var x0 = Math.round(panel.x.a * ratio), x1 = Math.round(panel.x.b * ratio);
  var y0 = Math.round(panel.y.b * ratio), y1 = Math.round(panel.y.a * ratio);
  var data = c.getContext("2d").getImageData(x0, y0, x1 - x0, y1 - y0).data, n = 0;
  for (var i = 0; i < data.length; i += 4) {
    if (data[i] < 250 || data[i + 1] < 250 || data[i + 2] < 250) n++;
  }
  return n;
}
/* What the series add: the inked pixels, less those with every series hidden. */
function ink(figure, panel) {
  var all = inked(panel), shown = figure.hidden;
  figure.hidden = {};
  panel.series.forEach(function (s) { figure.hidden[s.name] = true; });
  panel.draw();
  var bare = inked(panel);
  figure.hidden = shown;
  panel.draw();
  return all - bare;
}
function range(axis) { return [axis.lo, axis.hi]; }
window.addEventListener("load", function () {
  var out = { figures: {}, failed: failed };
  try {
    var figures = window.rotorbeamFigures;
    Object.keys(figures).forEach(function (key) {
      var figure = document.getElementById("figure-" + key);
      var img = figure.querySelector("img");
      out.figures[key] = {
        live: figure.className.indexOf("rb-live") >= 0,
        imageShown: getComputedStyle(img).display !== "none",
        panels: figures[key].panels.map(function (p) {
          return { points: p.drawn, ink: ink(figures[key], p), width: p.canvas.width };
        }),
      };
    });
    var target = TARGET;
    var bode = figures[target.key], panel = bode.panels[0], phase = bode.panels[1];
    out.before = range(panel.x);
    out.plotWidth = panel.x.b - panel.x.a;
    // Before a click the wheel scrolls the page: the event is not taken.
    var at = panel.toClient(target.speed, target.amplitude);
    var wheel = new WheelEvent("wheel", {
      clientX: at.x, clientY: at.y, deltaY: -100, bubbles: true, cancelable: true });
    panel.canvas.dispatchEvent(wheel);
    out.wheelBeforeClick = { taken: wheel.defaultPrevented, range: range(panel.x) };
    panel.canvas.dispatchEvent(new MouseEvent("mousedown", {
      clientX: at.x, clientY: at.y, button: 0, bubbles: true }));
    window.dispatchEvent(new MouseEvent("mouseup", { clientX: at.x, clientY: at.y }));
    // Aimed at the target again every 10 notches, as a hand would: events carry whole
    // pixels, and one pixel of the whole axis is 4 rad/s.
    for (var i = 0; i < target.notches; i++) {
      var at = i % 10 ? at : panel.toClient(target.speed, target.amplitude);
      panel.canvas.dispatchEvent(new WheelEvent("wheel", {
        clientX: at.x, clientY: at.y, deltaY: -100, bubbles: true, cancelable: true }));
    }
    out.zoomed = range(panel.x);
    out.zoomedPhase = range(phase.x);
    out.zoomedPoints = panel.drawn;
    at = panel.toClient(target.speed, target.amplitude);
    panel.canvas.dispatchEvent(new MouseEvent("mousemove", {
      clientX: at.x, clientY: at.y, bubbles: true }));
    out.readout = panel.readout.textContent;
    panel.canvas.dispatchEvent(new MouseEvent("mousedown", {
      clientX: at.x, clientY: at.y, button: 0, bubbles: true }));
    window.dispatchEvent(new MouseEvent("mousemove", { clientX: at.x + 100, clientY: at.y }));
    window.dispatchEvent(new MouseEvent("mouseup", { clientX: at.x + 100, clientY: at.y }));
    out.panned = range(panel.x);
    panel.canvas.dispatchEvent(new MouseEvent("dblclick", {
      clientX: at.x, clientY: at.y, bubbles: true }));
    out.reset = range(panel.x);
    // Readouts of other figures: a point of a named series of a panel, hovered.
    out.hovers = target.hovers.map(function (h) {
      var p = figures[h.key].panels[h.panel];
      var s = p.series.filter(function (s) { return s.name === h.series; })[0];
      var at = p.toClient(s.x[h.index], s.y[h.index]);
      p.canvas.dispatchEvent(new MouseEvent("mousemove", {
        clientX: at.x, clientY: at.y, bubbles: true }));
      return p.readout.textContent;
    });
  } catch (error) {
    failed.push("check: " + error.message);
  }
  out.resources = performance.getEntriesByType("resource").map(function (r) { return r.name; });
  out.requested = window.requested;
  out.links = Array.prototype.map.call(document.querySelectorAll("[src], [href]"), function (e) {
    return e.src || e.href;
  });
  var node = document.createElement("pre");
  node.id = "interactive-check";
  node.textContent = JSON.stringify(out);
  document.body.appendChild(node);
});
</script>
"""


#: Inserted at the top of <head>, before any other script: records every call of the
#: browser's network interfaces (there should be none).
SPY = """
<script>
window.requested = [];
(function () {
  function spy(owner, name) {
    var original = owner[name];
    if (!original) return;
    owner[name] = function () {
      window.requested.push(name + " " + String(arguments[0]));
      return original.apply(this, arguments);
    };
  }
  spy(window, "fetch");
  spy(XMLHttpRequest.prototype, "open");
  spy(navigator, "sendBeacon");
  spy(window, "WebSocket");
  spy(window, "EventSource");
  spy(window, "Worker");
})();
</script>
"""


def _numbers(text: str) -> dict[str, float]:
    """``name = value`` pairs of a readout."""
    found = re.findall(r"([^,:(]+?) = (-?[0-9.]+(?:e[-+][0-9]+)?)", text)
    return {name.strip(): float(value) for name, value in found}


def test_the_interactive_figures_draw_zoom_pan_and_read_out(built, tmp_path):
    """Every interactive figure drawn; zoom into the first resonance of disk 1 (1 rad/s
    wide on a 4000 rad/s axis), a readout of a point there, pan, reset, no request.

    The target is a point of the sweep's cluster half a half-power width above the
    peak of disk 1: after 40 wheel notches (a factor 1.22 each, ~3000 in all, aimed
    at the target every 10) the cluster's speeds are several pixels apart, so the
    nearest point is the target.
    The readout writes 6 significant digits: relative 5e-6.
    """
    data, index = built
    html = index.read_text(encoding="utf-8")
    keys = re.findall(r'class="rb-plot-data" data-key="(\w+)"', html)
    response = data.forward
    critical = float(data.critical.forward[0])
    width = 2 * float(data.critical.forward_log_dec[0]) / (2 * np.pi) * critical
    near = np.flatnonzero(np.abs(response.speed - critical) < 4 * width)
    peak = int(near[np.argmax(response.major[near, 0])])
    k = int(np.searchsorted(response.speed, response.speed[peak] + width / 2))
    speed, amplitude = float(response.speed[k]), float(response.major[k, 0])
    phase = float(plotting.unwrapped_phase(response.phase, response.major)[k, 0])
    # The Campbell diagram's and stability plot's F1 at the last speed but one, where
    # no other branch is near.
    campbell = data.campbell
    branch = plotting.branch_labels(campbell.direction).index("F1")
    row = campbell.speed.size - 2
    hovers = [
        {"key": key, "panel": 0, "series": "F1", "index": row} for key in ("campbell", "stability")
    ]
    # The first orbit (disk 1 at F1) a quarter of a revolution after t = 0.
    embedded = re.search(r'data-key="orbits">(.*?)</script>', html, re.S).group(1)
    orbits = json.loads(embedded)
    orbit = orbits["panels"][0]["series"][0]
    quarter = plotting.ORBIT_POINTS // 4
    hovers.append({"key": "orbits", "panel": 0, "series": orbit["name"], "index": quarter})
    target = {
        "key": "bode_disks",
        "speed": speed,
        "amplitude": amplitude,
        "notches": 40,
        "hovers": hovers,
    }
    check = index.with_name("_interactive_check.html")
    script = INTERACTIVE_CHECK.replace("TARGET", json.dumps(target))
    page = html.replace("<head>", "<head>" + SPY, 1).replace("</body>", script + "</body>")
    check.write_text(page, encoding="utf-8")
    result = _browser(
        tmp_path,
        "--window-size=1280,2000",
        "--virtual-time-budget=10000",
        "--dump-dom",
        check.as_uri(),
    )
    assert result.returncode == 0, result.stderr[-2000:]
    found = re.search(r'<pre id="interactive-check">(.*?)</pre>', result.stdout, re.S)
    assert found, "the page did not finish loading:\n" + result.stdout[-2000:]
    out = json.loads(markup.unescape(found.group(1)))
    assert out["failed"] == [], out["failed"]
    # No request leaves the page: no call of a network interface, and every resource
    # and link is a file beside the page (Chromium lists file: loads in the resource
    # timing or not, depending on its version: they are checked when it does).
    assert out["requested"] == []
    assert all(r.startswith("file:") for r in out["resources"]), out["resources"]
    assert len(out["links"]) > 20 and all(u.startswith("file:") for u in out["links"])
    assert sorted(out["figures"]) == sorted(keys) and len(keys) >= 8
    for key, figure in out["figures"].items():
        assert figure["live"] and not figure["imageShown"], key
        for panel in figure["panels"]:
            assert panel["points"] > 0 and panel["width"] > 100, key
            assert panel["ink"] > 50, (key, panel)  # pixels the series drew

    (lo, hi), (zlo, zhi) = out["before"], out["zoomed"]
    assert out["wheelBeforeClick"] == {"taken": False, "range": out["before"]}
    assert zhi - zlo < (hi - lo) / 1000, "zooming narrows the speed axis"
    assert zlo < speed < zhi and out["zoomedPhase"] == out["zoomed"], "the phase follows"
    # Resolved: the half-power band spans many pixels and the cluster's points are drawn.
    assert width / (zhi - zlo) * out["plotWidth"] > 50
    assert out["zoomedPoints"] > 100
    readout = out["readout"]
    print(f"zoomed to {zlo:.6f} .. {zhi:.6f} rad/s; readout: {readout}")
    assert readout.startswith("disk 1: "), readout
    values = _numbers(readout)
    assert values["Ω"] == pytest.approx(speed, rel=5e-6)
    assert values["|W|"] == pytest.approx(amplitude, rel=5e-6)
    assert values["phase"] == pytest.approx(phase, rel=5e-6, abs=5e-6)
    assert re.search(r"rad/s \(\S+ rpm\)", readout) and " m 0-pk, phase = " in readout
    assert readout.endswith(" deg")

    text = out["hovers"].pop()
    print(f"readout: {text}")
    values = _numbers(text)
    assert text.startswith("forward whirl: w_y = ") and text.endswith(" Ω t = 90 deg"), text
    for name, axis in (("w_y", "x"), ("w_z", "y")):
        expected = orbits["arrays"][orbit[axis]][quarter]
        assert values[name] == pytest.approx(expected, rel=5e-6, abs=1e-9)
    for text in out["hovers"]:
        print(f"readout: {text}")
        values = _numbers(text)
        assert text.startswith("F1: ") and text.endswith("whirl: forward"), text
        assert values["Ω"] == pytest.approx(campbell.speed[row], rel=5e-6)
        decrement = values.get("log dec", values.get("δ"))  # Campbell's extra, stability's y
        assert decrement == pytest.approx(campbell.log_dec[row, branch], rel=5e-6)
        assert values["ω"] == pytest.approx(campbell.frequency[row, branch], rel=5e-6)

    (plo, phi) = out["panned"]
    shift = 100 / out["plotWidth"] * (zhi - zlo)
    assert zlo - plo == pytest.approx(shift, rel=1e-6) and zhi - phi == pytest.approx(
        shift, rel=1e-6
    )
    assert out["reset"] == out["before"], "double-click resets"


def test_print_shows_the_static_figures_not_the_canvases(page, tmp_path):
    """Printed (to PDF), the page holds one image per static figure and no canvas.

    Chromium's PDF writes each distinct picture once as an image object: a printed
    canvas would be one more each (the page has about 60 panels).
    """
    html = page.read_text(encoding="utf-8")
    pdf = tmp_path / "report.pdf"
    result = _browser(
        tmp_path, "--virtual-time-budget=10000", f"--print-to-pdf={pdf}", page.as_uri()
    )
    assert result.returncode == 0, result.stderr[-2000:]
    images = len(re.findall(rb"/Subtype\s*/Image", pdf.read_bytes()))
    assert images == html.count('<img class="rb-static"') >= 9


#: Appended to a copy of an unstable rotor's page: the unstable series in the Campbell
#: and stability figures (legend, hover), the red band's pixels, and whether every
#: table fits its place without scrolling.
UNSTABLE_CHECK = """
<script>
window.addEventListener("load", function () {
  var out = { failed: [] };
  try {
    var figures = window.rotorbeamFigures;
    ["campbell", "stability"].forEach(function (key) {
      var figure = figures[key];
      var legend = Array.prototype.map.call(
        figure.legend.querySelectorAll("span"), function (s) { return s.textContent; });
      var panel = figure.panels[figure.panels.length - 1];
      var series = panel.series.filter(function (s) { return s.name === "unstable"; })[0];
      var at = panel.toClient(series.x[0], series.y[0]);
      panel.canvas.dispatchEvent(new MouseEvent("mousemove", {
        clientX: at.x, clientY: at.y, bubbles: true }));
      out[key] = { legend: legend, readout: panel.readout.textContent,
                   points: series.x.length };
    });
    // The stability panel's band: reddish pixels below the 0 line, none drawn above it.
    var panel = figures.stability.panels[0];
    panel.hover = null;
    figures.stability.hidden = {};
    panel.series.forEach(function (s) { figures.stability.hidden[s.name] = true; });
    panel.draw();
    var ratio = window.devicePixelRatio || 1, c = panel.canvas.getContext("2d");
    var zero = Math.round(panel.y.px(0) * ratio);
    var x = Math.round(0.5 * (panel.x.a + panel.x.b) * ratio);
    var below = c.getImageData(x, zero + 6, 1, 1).data;
    var above = c.getImageData(x, zero - 6, 1, 1).data;
    out.band = { below: Array.prototype.slice.call(below, 0, 3),
                 above: Array.prototype.slice.call(above, 0, 3) };
    out.tables = Array.prototype.map.call(document.querySelectorAll(".tablewrap"),
      function (w) { return { id: w.firstChild.id, table: w.firstChild.scrollWidth,
                              room: w.clientWidth }; });
  } catch (error) {
    out.failed.push(error.message);
  }
  var node = document.createElement("pre");
  node.id = "unstable-check";
  node.textContent = JSON.stringify(out);
  document.body.appendChild(node);
});
</script>
"""


def test_unstable_points_and_band_on_screen_and_tables_that_fit(tmp_path_factory, tmp_path):
    from rotors import anisotropic_rotor

    rotor, options = anisotropic_rotor(), rb.ReportOptions(speed_points=60, modes=2)
    folder = tmp_path_factory.mktemp("unstable")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        data, index = build_report(rotor, folder / "report", options=options, source="anisotropic")
    assert data.campbell.unstable.any()
    check = index.with_name("_unstable_check.html")
    html = index.read_text(encoding="utf-8")
    check.write_text(html.replace("</body>", UNSTABLE_CHECK + "</body>"), encoding="utf-8")
    result = _browser(
        tmp_path,
        "--window-size=1280,2000",
        "--virtual-time-budget=10000",
        "--dump-dom",
        check.as_uri(),
    )
    assert result.returncode == 0, result.stderr[-2000:]
    found = re.search(r'<pre id="unstable-check">(.*?)</pre>', result.stdout, re.S)
    assert found, result.stdout[-2000:]
    out = json.loads(markup.unescape(found.group(1)))
    assert out["failed"] == []
    expected = int(data.campbell.unstable.sum())
    for key in ("campbell", "stability"):
        assert "unstable" in out[key]["legend"]
        assert out[key]["points"] == expected  # every unstable point, none other
        assert out[key]["readout"].startswith("unstable: "), out[key]["readout"]
        assert "branch: F" in out[key]["readout"]
    red, green, blue = out["band"]["below"]
    assert red > green and red > blue, out["band"]  # the red band below 0
    red, green, blue = out["band"]["above"]
    assert red == green == blue, out["band"]  # white (or a grey grid line): no red above 0
    for table in out["tables"]:
        assert table["table"] <= table["room"] + 1, table  # fits: no scrolling
