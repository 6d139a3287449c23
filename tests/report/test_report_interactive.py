"""The report's interactive figures: the data embedded in the page are the arrays.

The page is rendered without drawing the static figures (``render_html`` on the
analyses' data), and the CSV files are written beside it: what the page embeds is
compared with the :class:`ReportData` arrays and with the CSV files, exactly where
both are written with ``repr`` (the same floats), to the rounding of one operation
where the figure scales a column (MPa, µm). The browser test
(tests/test_report_browser.py) checks that the script draws and reads them.
"""

from __future__ import annotations

import csv
import json
import math
import re
import tomllib
from dataclasses import replace
from importlib import resources

import numpy as np
import pytest

from rotorbeam import plotting
from rotorbeam.display import parse_units
from rotorbeam.report import collect
from rotorbeam.report.data import write_data
from rotorbeam.report.figures import figure_specs
from rotorbeam.report.html import INTERACTIVE_NOTE, render_html
from rotorbeam.report.interactive import KEYS, plot_data
from rotorbeam.report.sweep import CLUSTER_POINTS, CLUSTER_SPAN

from conftest import EXAMPLES, ROOT, read_with

EMBEDDED = re.compile(
    r'<script type="application/json" class="rb-plot-data" data-key="(\w+)">(.*?)</script>',
    re.S,
)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    rotor, options = read_with(EXAMPLES / "kandouci2024.toml", speed_points=120)
    data = collect(rotor, options, source="examples/kandouci2024.toml")
    specs = figure_specs(data)
    html = render_html(data, specs)
    folder = tmp_path_factory.mktemp("interactive")
    write_data(data, folder)
    plots = {key: json.loads(text) for key, text in EMBEDDED.findall(html)}
    return data, specs, html, folder, plots


def _csv(path) -> dict[str, list[str]]:
    with path.open(encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    return {name: [row[i] for row in rows[1:]] for i, name in enumerate(rows[0])}


def _floats(cells) -> list[float | None]:
    return [float(c) if c not in ("", "inf", "-inf") else None for c in cells]


def _arrays(plot) -> dict[str, list]:
    return plot["arrays"]


def test_each_interactive_figure_sits_with_its_static_image(report):
    data, specs, html, _, plots = report
    keys = [s.key for s in specs if s.key in KEYS]
    assert set(plots) == set(keys) and len(keys) >= 8
    for key in keys:
        figure = re.search(rf'<figure id="figure-{key}">(.*?)</figure>', html, re.S).group(1)
        assert figure.startswith(f'<div class="rb-plot" id="plot-{key}" hidden></div>')
        assert f'<img class="rb-static" src="figures/{key}.png"' in figure
    for key in {s.key for s in specs} - set(KEYS):  # static only: no data, no place
        assert f'id="plot-{key}"' not in html


def test_the_page_is_offline_and_says_it_has_a_script(report):
    _, _, html, _, _ = report
    assert not re.search(r"https?:", html), "no URL of any network in the page"
    source = resources.files("rotorbeam.report").joinpath("interactive.js").read_text("utf-8")
    assert html.count(source) == 1, "the script is inlined once"
    assert html.count("<script>") == 1
    assert INTERACTIVE_NOTE.strip() in html
    package = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert "report/interactive.js" in package["package-data"]["rotorbeam"]


def test_every_axis_and_readout_has_its_unit(report):
    *_, plots = report
    for key, plot in plots.items():
        for panel in plot["panels"]:
            for label in (panel["xlabel"], panel["ylabel"]):
                assert re.search(r"\[[^\]]+\]$", label), (key, label)
            assert panel["xunit"] in panel["xlabel"] and panel["yunit"] in panel["ylabel"]
            for series in panel["series"]:
                arrays = _arrays(plot)
                assert len(arrays[series["x"]]) == len(arrays[series["y"]]), (key, series)
                for extra in series["extra"]:
                    assert len(arrays[extra["values"]]) == len(arrays[series["x"]])


def test_bode_draws_the_sweep_and_the_csv_numbers(report):
    data, _, _, folder, plots = report
    sweep = _csv(folder / "response_forward.csv")
    response = data.forward
    degrees = plotting.unwrapped_phase(response.phase, response.major)
    for kind in ("disk", "bearing"):
        plot = plots[f"bode_{kind}s"]
        arrays = _arrays(plot)
        # The non-uniform grid as it is: every speed, the clusters included.
        assert arrays["speed"] == response.speed.tolist()
        assert arrays["speed"] == _floats(sweep["speed [rad/s]"])
        assert plot["linkx"] and [p["yscale"] for p in plot["panels"]] == ["log", "linear"]
        for column, position in enumerate(data.positions):
            if position.kind != kind:
                continue
            label = position.label
            assert arrays[f"amplitude {label}"] == response.major[:, column].tolist()
            assert arrays[f"amplitude {label}"] == _floats(sweep[f"{label} |W| [m]"])
            phase = np.array(arrays[f"phase {label}"], dtype=float)
            np.testing.assert_array_equal(phase, degrees[:, column])
            # The CSV's wrapped phase (rad) modulo 360 deg, to the rounding of degrees().
            turns = (phase - np.degrees(_floats(sweep[f"{label} phase [rad]"]))) / 360
            np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
            peaks = [p for p in data.peaks_at(column) if p.found]
            assert arrays[f"peak speed {label}"] == [p.speed for p in peaks]


def test_bode_phase_through_each_resonance_steps_within_the_bound(report):
    """The report's sweep through each forward critical speed (docs/figures.md).

    Near an isolated lightly damped mode, ``|dphi/dOmega| <= 1 / (zeta Omega_c)``
    (single degree of freedom, ``zeta = delta / (2 pi)`` from the critical speed's log
    decrement), so a step ``h`` moves the phase by at most ``h / (zeta Omega_c)``. The
    other modes add a background that varies on the scale of the mode spacing; 25 %
    more covers it (the paper's rotor reaches 1.01). In the clusters that is at most
    1.25 * 4.6 = 5.7 deg per step, where the wrapped phase jumps by 360.
    """
    data, _, _, _, plots = report
    speed = data.forward.speed
    widths = 2 * data.critical.forward_log_dec / (2 * np.pi) * data.critical.forward
    for kind in ("disk", "bearing"):
        arrays = _arrays(plots[f"bode_{kind}s"])
        for name in [n for n in arrays if n.startswith("phase ")]:
            phase = np.array(arrays[name], dtype=float)
            for centre, width, delta in zip(
                data.critical.forward, widths, data.critical.forward_log_dec, strict=True
            ):
                inside = np.abs(speed - centre) <= CLUSTER_SPAN * width * (1 + 1e-9)
                k = np.flatnonzero(inside)
                assert k.size >= CLUSTER_POINTS - 2, "the cluster is in the sweep"
                steps = np.abs(np.diff(phase[k]))
                bound = np.degrees(1.25 * np.diff(speed[k]) / (delta / (2 * np.pi) * centre))
                assert np.all(steps <= bound), (name, centre, (steps / bound).max())
                assert steps.max() <= 5.8


def test_campbell_and_stability_draw_the_csv_numbers(report):
    data, _, _, folder, plots = report
    table = _csv(folder / "campbell.csv")
    labels = plotting.branch_labels(data.campbell.direction)
    for key, prefix, column in (
        ("campbell", "frequency", "frequency [rad/s]"),
        ("stability", "log dec", "log decrement [-]"),
    ):
        arrays = _arrays(plots[key])
        assert arrays["speed"] == _floats(table["spin speed [rad/s]"])
        for label in labels:
            assert arrays[f"{prefix} {label}"] == _floats(table[f"{label} {column}"])
            assert arrays[f"whirl {label}"] == table[f"{label} whirl"]
    crossings = _csv(folder / "campbell_crossings.csv")
    forward = [
        float(s)
        for s, w in zip(crossings["critical speed [rad/s]"], crossings["whirl"], strict=True)
        if w == "forward"
    ]
    assert _arrays(plots["campbell"])["critical forward"] == forward


def test_mode_shapes_stresses_and_shaft_response_draw_the_csv_numbers(report):
    data, _, _, folder, plots = report
    modes = _csv(folder / "mode_shapes.csv")
    arrays = _arrays(plots["mode_shapes"])
    for whirl in ("forward", "backward"):
        for k in range(1, data.options.modes + 1):
            rows = [
                i
                for i, (w, m) in enumerate(zip(modes["whirl"], modes["mode"], strict=True))
                if w == whirl and int(m) == k
            ]
            assert arrays[f"x {whirl} {k}"] == [float(modes["x [m]"][i]) for i in rows]
            # The shape turned so that its largest point is real (one complex product
            # per point: round-off, 1e-15 of max |W| = 1).
            W = np.array(
                [complex(float(modes["Re W [-]"][i]), float(modes["Im W [-]"][i])) for i in rows]
            )
            top = W[np.argmax(np.abs(W))]
            turned = W * abs(top) / top
            np.testing.assert_allclose(arrays[f"Re W {whirl} {k}"], turned.real, atol=1e-15)
            np.testing.assert_allclose(arrays[f"|W| {whirl} {k}"], np.abs(W), atol=1e-15)
            assert max(arrays[f"Re W {whirl} {k}"]) == pytest.approx(1.0, abs=1e-12)
    stresses = _csv(folder / "stresses.csv")
    arrays = _arrays(plots["stresses"])
    for k, item in enumerate(data.near):
        rows = [i for i, m in enumerate(stresses["mode"]) if int(m) == item.mode]
        assert arrays[f"x {k}"] == [float(stresses["x [m]"][i]) for i in rows]
        for name, column in (("reduced (von Mises)", "reduced"), ("bending σ", "sigma")):
            # One division by 1e6 from the same floats: the same rounding.
            assert arrays[f"{name} {k}"] == [
                float(stresses[f"{column} [Pa]"][i]) / 1e6 for i in rows
            ]
        assert arrays[f"max {k}"] == [item.stress.max_reduced / 1e6]
    along = _csv(folder / "shaft_response.csv")
    arrays = _arrays(plots["shaft_response"])
    for k, item in enumerate(data.near):
        rows = [i for i, m in enumerate(along["mode"]) if int(m) == item.mode]
        unit = plots["shaft_response"]["panels"][k]["yunit"]
        scale = {"mm": 1e3, "µm": 1e6, "nm": 1e9}[unit]
        radius = np.array([float(along["|W| [m]"][i]) for i in rows]) * scale
        # |W| is taken by numpy's vectorised hypot for the figure and the file alike
        # (the file's from the result's DataSpec); the scaling rounds once more.
        np.testing.assert_allclose(arrays[f"|W| {k}"], radius, rtol=5e-16, atol=0)


def test_orbits_are_the_ellipses_of_the_csv_phasors(report):
    """``w_y = Re(Y exp(j theta))``, ``w_z = Re(Z exp(j theta))`` from orbits.csv, µm.

    Written out here with cos and sin (independent of the plotting helper): equal to
    1e-12 of the semi-major axis (a few roundings of numbers of that size).
    """
    data, _, _, folder, plots = report
    table = _csv(folder / "orbits.csv")
    arrays = _arrays(plots["orbits"])
    theta = np.radians(arrays["angle"])
    assert theta[0] == 0 and theta[-1] == 2 * math.pi and len(theta) == plotting.ORBIT_POINTS + 1
    count = len(data.positions)
    for r in range(len(table["at"]) // count):
        for n, position in enumerate(data.positions):
            i = r * count + n
            assert table["position"][i] == position.label
            Y = complex(float(table["Re Y [m]"][i]), float(table["Im Y [m]"][i])) * 1e6
            Z = complex(float(table["Re Z [m]"][i]), float(table["Im Z [m]"][i])) * 1e6
            major = float(table["semi-major axis [m]"][i]) * 1e6
            name = f"{r} {position.label}"
            wy = Y.real * np.cos(theta) - Y.imag * np.sin(theta)
            wz = Z.real * np.cos(theta) - Z.imag * np.sin(theta)
            np.testing.assert_allclose(arrays[f"w_y {name}"], wy, rtol=0, atol=1e-12 * major)
            np.testing.assert_allclose(arrays[f"w_z {name}"], wz, rtol=0, atol=1e-12 * major)


#: Display units other than SI, and the factors that turn SI values into them, written
#: out here from their definitions (not from rotorbeam.display): rpm = 2 pi / 60 rad/s,
#: Hz = 2 pi rad/s, um = 1e-6 m, mil = 25.4e-6 m (exactly), peak-to-peak = 2 x 0-peak.
UNITS = {
    "rpm,um,pk-pk,rad": dict(speed=60 / (2 * math.pi), length=1e6, measure=2.0, deg=False),
    "Hz,mil,deg": dict(speed=1 / (2 * math.pi), length=1 / 25.4e-6, measure=1.0, deg=True),
}
#: Two conversions of the same float (the page's, and this test's with other
#: operations: a product against a quotient, 60 / (2 pi) rounded first): a few
#: roundings of 1.1e-16 each.
CONVERTED = 1e-15


@pytest.fixture(scope="module", params=sorted(UNITS))
def in_units(request, report):
    """The paper rotor's figures in other display units (the same analyses)."""
    data = report[0]
    shown = replace(data, options=replace(data.options, units=parse_units(request.param)))
    plots = {key: plot_data(shown, key) for key in KEYS}
    return request.param, UNITS[request.param], data, plots


def test_interactive_figures_follow_the_display_units(in_units):
    spec, factor, data, plots = in_units
    units = parse_units(spec)
    speed_unit, length_unit = units.speed, {"um": "µm", "mil": "mil"}[units.amplitude]
    amplitude_unit = f"{units.amplitude} {units.measure}"
    amplitude = factor["length"] * factor["measure"]  # per m, 0-peak
    response = data.forward
    for kind in ("disk", "bearing"):
        plot = plots[f"bode_{kind}s"]
        arrays = plot["arrays"]
        assert plot["units"] == {
            "speed": speed_unit,
            "amplitude": amplitude_unit,
            "phase": units.phase,
        }
        top, bottom = plot["panels"]
        for panel in (top, bottom):
            assert panel["xlabel"] == f"spin speed Ω [{speed_unit}]"
            assert panel["xunit"] == speed_unit and panel["rpm"] is False
            lines = [v["x"] for v in panel["vlines"]]
            np.testing.assert_allclose(
                lines, data.critical.forward * factor["speed"], rtol=CONVERTED
            )
        assert top["ylabel"].endswith(f"[{amplitude_unit}]") and top["yunit"] == amplitude_unit
        assert bottom["ylabel"].endswith(f"[{units.phase}]") and bottom["yunit"] == units.phase
        np.testing.assert_allclose(
            arrays["speed"], response.speed * factor["speed"], rtol=CONVERTED
        )
        for column, position in enumerate(data.positions):
            if position.kind != kind:
                continue
            label = position.label
            np.testing.assert_allclose(
                arrays[f"amplitude {label}"], response.major[:, column] * amplitude, rtol=CONVERTED
            )
            # The unwrapped phase equals the SI wrapped phase modulo one turn.
            turn = 360.0 if factor["deg"] else 2 * math.pi
            wrapped = response.phase[:, column] * (180 / math.pi if factor["deg"] else 1.0)
            turns = (np.array(arrays[f"phase {label}"], dtype=float) - wrapped) / turn
            finite = np.isfinite(turns)
            np.testing.assert_allclose(turns[finite], np.round(turns[finite]), atol=1e-12)
            series = next(s for s in top["series"] if s["name"] == label)
            assert [(e["name"], e["unit"]) for e in series["extra"]] == [("phase", units.phase)]
            phase_series = next(s for s in bottom["series"] if s["name"] == label)
            assert phase_series["extra"][0]["unit"] == amplitude_unit
            peaks = [p for p in data.peaks_at(column) if p.found]
            np.testing.assert_allclose(
                arrays[f"peak speed {label}"],
                [p.speed * factor["speed"] for p in peaks],
                rtol=CONVERTED,
            )
            np.testing.assert_allclose(
                arrays[f"peak amplitude {label}"],
                [p.amplitude * amplitude for p in peaks],
                rtol=CONVERTED,
            )
    diagram = data.campbell
    labels = plotting.branch_labels(diagram.direction)
    campbell = plots["campbell"]
    panel, below = campbell["panels"]  # whirl frequency; log decrement (a damped rotor)
    assert panel["ylabel"] == f"whirl frequency ω [{speed_unit}]"
    assert panel["xlabel"] == below["xlabel"] == f"spin speed Ω [{speed_unit}]"
    assert below["ylabel"] == "log decrement [-]"
    arrays = campbell["arrays"]
    np.testing.assert_allclose(arrays["speed"], diagram.speed * factor["speed"], rtol=CONVERTED)
    for b, label in enumerate(labels):
        got = np.array(arrays[f"frequency {label}"], dtype=float)
        np.testing.assert_allclose(got, diagram.frequency[:, b] * factor["speed"], rtol=CONVERTED)
        # The log decrement has no unit: unchanged, to the bit.
        assert plots["stability"]["arrays"][f"log dec {label}"] == _floats(
            [repr(float(v)) for v in diagram.log_dec[:, b]]
        )
    one = arrays["1X"]
    assert one[0] == 0 and one[1] == pytest.approx(diagram.speed[-1] * factor["speed"], rel=1e-15)
    # Orbits: coordinates in the length unit (no peak-to-peak factor on a coordinate).
    orbits = plots["orbits"]
    arrays = orbits["arrays"]
    theta = np.array(arrays["angle"]) * (math.pi / 180 if factor["deg"] else 1.0)
    assert theta[-1] == pytest.approx(2 * math.pi, rel=1e-15)
    for r, item in enumerate(data.near):
        for position in data.positions:
            p = item.response.index(position.x)
            Y, Z = item.response.y[0, p], item.response.z[0, p]
            major = float(item.response.major[0, p]) * factor["length"]
            name = f"{r} {position.label}"
            wy = (Y.real * np.cos(theta) - Y.imag * np.sin(theta)) * factor["length"]
            wz = (Z.real * np.cos(theta) - Z.imag * np.sin(theta)) * factor["length"]
            # A few roundings of numbers of the size of the semi-major axis.
            np.testing.assert_allclose(arrays[f"w_y {name}"], wy, rtol=0, atol=1e-12 * major)
            np.testing.assert_allclose(arrays[f"w_z {name}"], wz, rtol=0, atol=1e-12 * major)
    for panel in orbits["panels"]:
        assert panel["xlabel"] == f"w_y [{length_unit}]" and panel["yunit"] == length_unit
    along = plots["shaft_response"]
    for k, item in enumerate(data.near):
        panel = along["panels"][k]
        assert panel["ylabel"] == f"deflection [{length_unit}]"
        assert f"{item.speed * factor['speed']:.6g} {speed_unit}" in panel["title"]
        np.testing.assert_allclose(
            along["arrays"][f"|W| {k}"],
            np.abs(item.response.W[0]) * factor["length"],
            rtol=CONVERTED,
        )
    # What has no display unit stays as it was: stresses in MPa, positions in m.
    assert plots["stresses"]["panels"][0]["yunit"] == "MPa"
    assert plots["mode_shapes"]["panels"][0]["xunit"] == "m"


#: The static figures' line style of each whirl direction (plotting.WHIRL_STYLES: solid,
#: dashed, dotted), as the canvas dash pattern the page draws it with.
DASHES = {"forward": [], "backward": [6, 3], "mixed": [1.5, 2.5]}


@pytest.fixture(scope="module")
def unstable(report):
    """The paper rotor's diagram made unstable and changing direction where the test
    says: branch 1 grows (Im omega < 0) at speeds 10-29, branch 2 (forward) whirls
    backward at speeds 20-29 and is mixed at speed 35. The figures must show exactly
    that."""
    data = report[0]
    diagram = data.campbell
    eigenvalue = diagram.eigenvalue.copy()
    eigenvalue[10:30, 0] = eigenvalue[10:30, 0].real - 0.01j * np.abs(eigenvalue[10:30, 0])
    whirl = (
        np.array(diagram.whirl, dtype=object)
        if diagram.whirl is not None
        else np.array([list(diagram.direction)] * diagram.speed.size, dtype=object)
    )
    assert diagram.direction[1] == "forward" and set(whirl[:, 1]) == {"forward"}
    whirl[20:30, 1] = "backward"
    whirl[35, 1] = "mixed"
    changed = replace(diagram, eigenvalue=eigenvalue, whirl=whirl.astype(str))
    shown = replace(data, campbell=changed)
    return changed, {key: plot_data(shown, key) for key in ("campbell", "stability")}


def _named(panel, name):
    return [s for s in panel["series"] if s["name"] == name]


def test_unstable_points_are_their_own_red_series_in_both_figures(unstable):
    diagram, plots = unstable
    labels = plotting.branch_labels(diagram.direction)
    grows = diagram.eigenvalue.imag < 0  # the test's own criterion: Im omega < 0 grows
    rows, columns = np.nonzero(grows)
    assert set(columns) == {0} and len(rows) == 20
    campbell, below = plots["campbell"]["panels"]
    (stability,) = plots["stability"]["panels"]
    for plot, panel, y in (
        (plots["campbell"], campbell, diagram.frequency[rows, columns]),
        (plots["campbell"], below, diagram.log_dec[rows, columns]),
        (plots["stability"], stability, diagram.log_dec[rows, columns]),
    ):
        (series,) = _named(panel, "unstable")
        assert series["legend"] and not series["line"] and series["marker"] == "o"
        assert series["color"] == series["face"] == "#d62728"
        arrays = plot["arrays"]
        np.testing.assert_array_equal(arrays[series["x"]], diagram.speed[rows])
        np.testing.assert_array_equal(arrays[series["y"]], y)
        extras = {e["name"]: arrays[e["values"]] for e in series["extra"]}
        assert extras["branch"] == [labels[0]] * 20  # the hover names the branch
        assert extras["whirl"] == [str(w) for w in diagram.whirl[rows, 0]]
    assert "(1 branch(es) unstable)" in plots["stability"]["title"]


def test_the_stability_figure_has_the_red_band_below_zero_and_both_lines(unstable):
    diagram, plots = unstable
    (panel,) = plots["stability"]["panels"]
    (band,) = panel["ybands"]
    assert band["lo"] is None and band["hi"] == 0.0  # from the bottom of the plot to 0
    assert [line["y"] for line in panel["hlines"]] == [0.0, 0.1]
    low, high = panel["ylim"]
    finite = diagram.log_dec[np.isfinite(diagram.log_dec)]
    assert low < min(finite.min(), 0.0) and high > max(finite.max(), 0.1)


def test_each_branch_is_drawn_in_the_style_of_its_whirl_at_each_speed(unstable):
    diagram, plots = unstable
    labels = plotting.branch_labels(diagram.direction)
    for plot in plots.values():
        for panel in plot["panels"]:
            for b, label in enumerate(labels):
                runs = [s for s in _named(panel, label) if s["line"]]
                assert runs, label
                # Each step k -> k+1 of the branch is drawn by one run (a run ends on
                # the first speed of the next, as in the static figure), in the style
                # of the direction at k.
                for k in range(diagram.speed.size - 1):
                    (run,) = [s for s in runs if s["span"][0] <= k and k + 1 < s["span"][1]]
                    assert run["dash"] == DASHES[str(diagram.whirl[k, b])], (label, k)
            second = [s for s in _named(panel, labels[1]) if s["line"]]
            assert [s["dash"] for s in second][:4] == [[], [6, 3], [], [1.5, 2.5]]
            (mixed,) = _named(panel, f"{labels[1]} mixed")
            assert mixed["marker"] == "D" and mixed["face"] == "#ffffff"
            assert plot["arrays"][mixed["x"]] == [diagram.speed[35]]
            # Black legend entries of the line styles drawn, each hiding its runs.
            for name in ("forward", "backward", "mixed"):
                (entry,) = _named(panel, f"{name} whirl")
                assert entry["legend"] and entry["dash"] == DASHES[name]
            assert [s["groups"] for s in second][:2] == [["forward whirl"], ["backward whirl"]]
