"""The report in a real browser: headless Chromium, no network, every image loaded.

Skipped, with the reason in the test summary, where Chromium is not installed
(Debian's ``chromium`` package; ``.ci/run`` installs it).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import warnings
from pathlib import Path

import pytest

import rotorbeam as rb
from rotorbeam.report import build_report
from rotorbeam.report.analyses import with_analysis

from conftest import EXAMPLES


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
#: into the DOM, which --dump-dom prints. The report itself has no script.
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
def page(tmp_path_factory) -> Path:
    rotor = with_analysis(rb.load_model(EXAMPLES / "kandouci2024.toml"), speed_points=300)
    folder = tmp_path_factory.mktemp("browser")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _, index = build_report(rotor, folder / "report", source="examples/kandouci2024.toml")
    return index


def test_the_page_renders_offline_and_every_image_loads(page, tmp_path):
    html = page.read_text(encoding="utf-8")
    assert "<script" not in html, "the report needs no script"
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
