"""Interactive figures of the report: the numbers each figure draws, as JSON in the page.

On screen the report's Bode, Campbell, stability, orbit, response-along-the-shaft,
mode-shape and stress figures can be zoomed (click, then the mouse wheel), panned (drag) and read
(hover: the nearest point's values with their units); double-click resets. A small
script of the package's own, ``interactive.js`` (plain JavaScript, no library, no
network), draws them on a ``<canvas>`` from the JSON embedded in the page; it is
inlined once per page. The static PNG stays in the page: it is what a browser without
script shows and what is printed. Why a script of our own and not plotly.js:
``docs/figures.md``.

Every array drawn is taken from the same :class:`ReportData` arrays as the static
figure and the CSV files in ``data/``, in the static figure's units (said in each axis
label): amplitudes in m, the phase in degrees unwrapped along speed
(:func:`rotorbeam.plotting.unwrapped_phase`), orbits and deflections in the static
figure's µm/mm/nm, stresses in MPa. Numbers are written with ``repr`` (exactly the
floats of the arrays); a value that is not finite is ``null`` (a gap in the line).

The JSON of one figure::

    {"key": "bode_disks", "title": "...", "linkx": true, "columns": 1,
     "arrays": {"speed": [...], "amplitude 1": [...], ...},
     "panels": [{"title": "", "xlabel": "spin speed Ω [rad/s]", "ylabel": "...",
                 "xname": "Ω", "xunit": "rad/s", "yname": "|W|", "yunit": "m",
                 "xscale": "linear", "yscale": "log", "rpm": true, "zoom": "x",
                 "yfit": true, "equal": false, "height": 300, "xlim": [lo, hi],
                 "ylim": [lo, hi], "ystep": null,
                 "series": [{"name": "disk 1", "x": "speed", "y": "amplitude 1",
                             "color": "#1f77b4", "dash": [], "width": 1.2,
                             "marker": null, "line": true, "legend": true,
                             "extra": [{"name": "phase", "unit": "deg",
                                        "values": "phase 1"}]}],
                 "vlines": [{"x": 440.3, "color": "#8c8c8c", "dash": [2, 2],
                             "label": "critical speed F1"}],
                 "hlines": [...], "bands": [{"lo": 942.0, "hi": 1204.0,
                                             "label": "operating range"}]}]}

Series name their arrays (``x``, ``y``, extras' ``values``) in ``arrays``, so an array
shared by several series (the speeds) is written once.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from html import escape
from importlib import resources

import numpy as np

from rotorbeam import plotting
from rotorbeam.report.analyses import ReportData
from rotorbeam.report.figures import _titles

__all__ = ["CSS", "KEYS", "figure_html", "plot_data", "script_html"]

#: Grey of reference lines (critical speeds), as in the static figures.
_REFERENCE = "#8c8c8c"
_DASHED = [6, 3]
_DOTTED = [1.5, 2.5]
_DASH_DOT = [6, 2, 1.5, 2]
_STYLES = {"-": [], "--": _DASHED, ":": _DOTTED, "-.": _DASH_DOT}

CSS = """
.rb-plot { margin: 0 0 4px; }
.rb-plot .rb-grid { display: grid; gap: 6px 12px; }
.rb-plot .rb-panel { position: relative; min-width: 0; }
.rb-plot .rb-panel-title { font-size: 12px; color: #333; margin: 2px 0 0 4px; }
.rb-plot canvas { display: block; width: 100%; cursor: crosshair;
                  border: 1px solid var(--rule, #d6dbe0); }
.rb-plot .rb-readout { font-size: 12px; min-height: 1.5em; color: #1b1f24;
                       font-variant-numeric: tabular-nums; padding: 1px 4px; }
.rb-plot .rb-readout.rb-cursor { color: #5b6570; }
.rb-plot .rb-legend { display: flex; flex-wrap: wrap; gap: 2px 14px; font-size: 12px;
                      margin: 2px 0; }
.rb-plot .rb-legend span { cursor: pointer; user-select: none; }
.rb-plot .rb-legend span.rb-off { opacity: .35; text-decoration: line-through; }
.rb-plot .rb-legend i { display: inline-block; width: 22px; margin: 0 5px 3px 0;
                        vertical-align: middle; border-top: 2px solid; }
.rb-plot .rb-help { font-size: 12px; color: #5b6570; margin: 2px 0; }
@media screen { figure.rb-live > img.rb-static { display: none; } }
@media print { .rb-plot { display: none !important; }
               figure.rb-live > img.rb-static { display: block !important; } }
""".strip()


def _number(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


class _Figure:
    """Collects the arrays and panels of one figure's JSON."""

    def __init__(self, key: str, title: str, *, linkx: bool = False, columns: int = 1):
        self.document: dict[str, object] = {
            "key": key,
            "title": title,
            "linkx": linkx,
            "columns": columns,
            "arrays": {},
            "panels": [],
        }

    def array(self, name: str, values: object) -> str:
        """Add an array of numbers (not finite: null); returns its name."""
        arrays = self.document["arrays"]
        assert name not in arrays, name
        flat = np.asarray(values, dtype=float).ravel()
        arrays[name] = [_number(v) for v in flat]
        return name

    def text(self, name: str, values: Sequence[str]) -> str:
        """Add an array of words (shown by the readout); returns its name."""
        self.document["arrays"][name] = [str(v) for v in values]
        return name

    def panel(self, **options: object) -> dict[str, object]:
        panel: dict[str, object] = {
            "title": "",
            "xscale": "linear",
            "yscale": "linear",
            "rpm": False,
            "zoom": "x",
            "yfit": False,
            "equal": False,
            "height": 300,
            "xlim": None,
            "ylim": None,
            "ystep": None,
            "series": [],
            "vlines": [],
            "hlines": [],
            "bands": [],
        }
        panel.update(options)
        self.document["panels"].append(panel)
        return panel


def _series(
    name: str,
    x: str,
    y: str,
    color: str,
    *,
    dash: Sequence[float] = (),
    width: float = 1.2,
    marker: str | None = None,
    line: bool = True,
    legend: bool = True,
    extra: Sequence[tuple[str, str, str]] = (),
) -> dict[str, object]:
    """A series: ``extra`` holds ``(name, unit, array)`` read out at each point."""
    return {
        "name": name,
        "x": x,
        "y": y,
        "color": color,
        "dash": list(dash),
        "width": width,
        "marker": marker,
        "line": line,
        "legend": legend,
        "extra": [{"name": n, "unit": u, "values": v} for n, u, v in extra],
    }


def _band(operating_range: tuple[float, float] | None) -> list[dict[str, object]]:
    if operating_range is None:
        return []
    return [{"lo": operating_range[0], "hi": operating_range[1], "label": "operating range"}]


def _critical_lines(speeds: Sequence[float], prefix: str = "F") -> list[dict[str, object]]:
    return [
        {"x": float(s), "color": _REFERENCE, "dash": [2, 2], "label": f"critical speed {prefix}{k}"}
        for k, s in enumerate(speeds, start=1)
        if math.isfinite(s)
    ]


SPEED_AXIS = dict(xlabel="spin speed Ω [rad/s]", xname="Ω", xunit="rad/s", rpm=True)
ALONG_AXIS = dict(xlabel="axial position x [m]", xname="x", xunit="m", zoom="xy")


# --- figures -------------------------------------------------------------------------


def _amplitude_range(amplitude: np.ndarray) -> list[float] | None:
    """The static Bode plot's amplitude range: six decades below the top at most."""
    positive = amplitude[np.isfinite(amplitude) & (amplitude > 0)]
    if not positive.size:
        return None
    return [max(positive.min(), positive.max() * 1e-6) / 2, positive.max() * 3]


def _bode(data: ReportData, kind: str) -> dict[str, object]:
    """Amplitude (log) and unwrapped phase (deg) over the sweep, linked in speed."""
    response = data.forward
    columns = [i for i, p in enumerate(data.positions) if p.kind == kind]
    split = bool(np.any(response.W_backward[:, columns] != 0))
    major = response.major
    degrees = plotting.unwrapped_phase(response.phase, major)
    figure = _Figure(
        f"bode_{kind}s",
        f"unbalance response at the {kind}s",
        linkx=True,
    )
    speed = figure.array("speed", response.speed)
    what = "semi-major axis" if split else "|W|"
    low = 0.0 if response.speed[0] < 0.05 * response.speed[-1] else float(response.speed[0])
    xlim = [low, float(response.speed[-1])]
    amplitude = figure.panel(
        **SPEED_AXIS,
        ylabel="semi-major axis [m]" if split else "amplitude |W| [m]",
        yname=what,
        yunit="m",
        yscale="log",
        yfit=True,
        xlim=xlim,
        ylim=_amplitude_range(major[:, columns]),
        height=300,
        vlines=_critical_lines(data.critical.forward),
        bands=_band(data.options.operating_range),
    )
    phase = figure.panel(
        **SPEED_AXIS,
        title="phase, unwrapped along the speed axis",
        ylabel="phase of A [deg]" if split else "phase of W [deg]",
        yname="phase",
        yunit="deg",
        yfit=True,
        xlim=xlim,
        ystep=90,
        height=200,
        vlines=_critical_lines(data.critical.forward),
        bands=_band(data.options.operating_range),
    )
    for n, column in enumerate(columns):
        label = data.positions[column].label
        color = plotting.COLORS[n % len(plotting.COLORS)]
        a = figure.array(f"amplitude {label}", major[:, column])
        p = figure.array(f"phase {label}", degrees[:, column])
        extra = [("phase", "deg", p)]
        if split:
            fa = figure.array(f"|A| {label}", response.forward_amplitude[:, column])
            fb = figure.array(f"|B| {label}", response.backward_amplitude[:, column])
            extra += [("|A|", "m", fa), ("|B|", "m", fb)]
            amplitude["series"] += [
                _series(f"{label} |A|", speed, fa, color, dash=_DASH_DOT, width=0.7, legend=False),
                _series(f"{label} |B|", speed, fb, color, dash=_DOTTED, width=0.7, legend=False),
            ]
        amplitude["series"].append(_series(label, speed, a, color, extra=extra))
        phase["series"].append(_series(label, speed, p, color, width=0.9, extra=[(what, "m", a)]))
        found = [q for q in data.peaks_at(column) if q.found and math.isfinite(q.amplitude)]
        if found:
            px = figure.array(f"peak speed {label}", [q.speed for q in found])
            py = figure.array(f"peak amplitude {label}", [q.amplitude for q in found])
            amplitude["series"].append(
                _series(
                    f"{label} resonance peak", px, py, color, marker="v", line=False, legend=False
                )
            )
    return figure.document


def _branches(data: ReportData):
    diagram = data.campbell
    labels = plotting.branch_labels(diagram.direction)
    colors = plotting._branch_colors(diagram.direction)  # the static figure's colours
    return diagram, labels, colors


def _branch_series(figure, panel, speed, data: ReportData, *, y: str) -> None:
    """One series per Campbell branch: its frequency or its log decrement over spin
    speed, the other and the whirl direction in the readout."""
    diagram, labels, colors = _branches(data)
    whirl = diagram.whirl
    for b, label in enumerate(labels):
        f = figure.array(f"frequency {label}", diagram.frequency[:, b])
        d = figure.array(f"log dec {label}", diagram.log_dec[:, b])
        names = [diagram.direction[b]] * diagram.speed.size if whirl is None else whirl[:, b]
        w = figure.text(f"whirl {label}", names)
        style = _STYLES[plotting.WHIRL_STYLES.get(diagram.direction[b], "-")]
        shown, other = (f, ("log dec", "-", d)) if y == "frequency" else (d, ("ω", "rad/s", f))
        panel["series"].append(
            _series(label, speed, shown, colors[b], dash=style, extra=[other, ("whirl", "", w)])
        )


def _campbell(data: ReportData) -> dict[str, object]:
    """Whirl frequency of each branch over spin speed, the 1X line, the crossings."""
    diagram, labels, colors = _branches(data)
    figure = _Figure("campbell", "Campbell diagram")
    speed = figure.array("speed", diagram.speed)
    top = float(np.nanmax(diagram.frequency, initial=diagram.speed[-1]))
    top = min(top, 1.6 * diagram.speed[-1]) * 1.05
    panel = figure.panel(
        **SPEED_AXIS,
        ylabel="whirl frequency ω [rad/s]",
        yname="ω",
        yunit="rad/s",
        zoom="xy",
        xlim=[float(diagram.speed[0]), float(diagram.speed[-1])],
        ylim=[0.0, top],
        height=380,
        bands=_band(data.options.operating_range),
    )
    _branch_series(figure, panel, speed, data, y="frequency")
    one = figure.array("1X", [0.0, float(diagram.speed[-1])])
    panel["series"].append(_series("1X (synchronous)", one, one, "#000000", width=0.9))
    for direction, marker in (("forward", "o"), ("backward", "s")):
        crossings = [c for c in diagram.crossings if c.direction == direction]
        if crossings:
            c = figure.array(f"critical {direction}", [c.speed for c in crossings])
            d = figure.array(f"critical {direction} log dec", [c.log_dec for c in crossings])
            panel["series"].append(
                _series(
                    f"critical speed, {direction}",
                    c,
                    c,
                    "#000000",
                    marker=marker,
                    line=False,
                    extra=[("log dec", "-", d)],
                )
            )
    return figure.document


def _stability(data: ReportData) -> dict[str, object]:
    """Log decrement of each branch over spin speed, 0 and API 684's minimum."""
    diagram, labels, colors = _branches(data)
    figure = _Figure("stability", "stability: log decrement of each branch")
    speed = figure.array("speed", diagram.speed)
    panel = figure.panel(
        **SPEED_AXIS,
        ylabel="log decrement δ [-]",
        yname="δ",
        yunit="-",
        zoom="xy",
        xlim=[float(diagram.speed[0]), float(diagram.speed[-1])],
        height=300,
        bands=_band(data.options.operating_range),
        hlines=[
            {"y": 0.0, "color": "#000000", "dash": [], "label": "0: unstable below"},
            {
                "y": plotting.API_MINIMUM_LOG_DEC,
                "color": "#4d4d4d",
                "dash": _DASH_DOT,
                "label": f"{plotting.API_MINIMUM_LOG_DEC:g}: API 684 minimum",
            },
        ],
    )
    _branch_series(figure, panel, speed, data, y="log_dec")
    return figure.document


def _orbits(data: ReportData) -> dict[str, object]:
    """One square panel per position and speed: the orbit in µm, t = 0 marked."""
    responses = [(n.response, 0, title) for n, title in zip(data.near, _titles(data), strict=True)]
    if data.operating is not None:
        for k, speed in enumerate(data.operating.speed):
            responses.append((data.operating, k, f"operating range: {speed:.6g} rad/s"))
    count = len(data.positions)
    columns = count if count <= 6 else math.ceil(count / math.ceil(count / 6))  # as the PNG
    figure = _Figure("orbits", "orbits of the shaft's centre", columns=columns)
    turns = np.arange(plotting.ORBIT_POINTS + 1) / plotting.ORBIT_POINTS
    angle = figure.array("angle", 360.0 * turns)
    for r, (response, row, title) in enumerate(responses):
        for position in data.positions:
            p = response.index(position.x)
            Y, Z = response.y[row, p] * 1e6, response.z[row, p] * 1e6
            major = float(response.major[row, p]) * 1e6
            minor = float(response.minor[row, p]) * 1e6
            whirl = int(response.whirl[row, p])
            color = plotting.WHIRL_COLORS[whirl]
            wy, wz = plotting._orbit_points(Y, Z, turns)  # the static figure's points
            name = f"{r} {position.label}"
            y = figure.array(f"w_y {name}", wy)
            z = figure.array(f"w_z {name}", wz)
            y0 = figure.array(f"w_y(0) {name}", wy[:1])
            z0 = figure.array(f"w_z(0) {name}", wz[:1])
            reach = 1.2 * major if major > 0 else 1.0
            series = [
                _series(
                    f"{plotting.WHIRL_NAMES[whirl]} whirl",
                    y,
                    z,
                    color,
                    extra=[("Ω t", "deg", angle)],
                ),
                _series("t = 0", y0, z0, color, marker="o", line=False),
            ]
            if major > 0:  # a thick stroke just after t = 0: the direction of motion
                ay, az = plotting._orbit_points(Y, Z, np.array(plotting.ORBIT_ARROW))
                series.append(
                    _series(
                        "direction of motion",
                        figure.array(f"w_y arrow {name}", ay),
                        figure.array(f"w_z arrow {name}", az),
                        color,
                        width=3.5,
                    )
                )
            if minor < (1 - plotting.CIRCLE) * major:  # a circle has no major axis
                ends = np.array([-1.0, 1.0]) * major
                theta = float(response.major_angle[row, p])
                series.append(
                    _series(
                        "major axis",
                        figure.array(f"w_y major {name}", ends * math.cos(theta)),
                        figure.array(f"w_z major {name}", ends * math.sin(theta)),
                        "#737373",
                        dash=_DASHED,
                        width=0.6,
                    )
                )
            figure.panel(
                title=f"{title}: {position.label}, "
                + plotting._axes_text(major, minor)
                + f", {plotting.WHIRL_NAMES[whirl]} whirl",
                xlabel="w_y [µm]",
                ylabel="w_z [µm]",
                xname="w_y",
                xunit="µm",
                yname="w_z",
                yunit="µm",
                zoom="xy",
                equal=True,
                height=0,  # square
                xlim=[-reach, reach],
                ylim=[-reach, reach],
                series=series,
            )
    return figure.document


def _along(data: ReportData) -> dict[str, object]:
    """|W|, Re W and Im W along the shaft near each forward critical speed."""
    figure = _Figure("shaft_response", "response along the shaft", columns=2)
    for k, (item, title) in enumerate(zip(data.near, _titles(data), strict=True)):
        response = item.response
        W = response.W[0]
        scale, unit = plotting._micro(np.abs(W))
        x = figure.array(f"x {k}", response.x)
        series = []
        for name, values, color, dash, width in (
            ("|W|", np.abs(W), "#000000", [], 1.2),
            ("w_y = Re W", W.real, plotting.COLORS[0], [], 0.8),
            ("w_z = Im W", W.imag, plotting.COLORS[1], _DASHED, 0.8),
        ):
            y = figure.array(f"{name} {k}", values * scale)
            series.append(_series(name, x, y, color, dash=dash, width=width))
        figure.panel(
            **ALONG_AXIS,
            title=title,
            ylabel=f"deflection [{unit}]",
            yname="deflection",
            yunit=unit,
            xlim=[0.0, data.rotor.length],
            height=240,
            series=series,
            vlines=_items(data),
        )
    return figure.document


def _items(data: ReportData) -> list[dict[str, object]]:
    """Disks (grey) and bearings (green) as vertical lines along the shaft."""
    lines = [
        {"x": d.x, "color": plotting.DISK, "dash": [], "label": f"disk {i}"}
        for i, d in enumerate(data.rotor.disks, start=1)
    ]
    lines += [
        {"x": b.x, "color": plotting.BEARING, "dash": [3, 2], "label": f"bearing {i}"}
        for i, b in enumerate(data.rotor.bearings, start=1)
    ]
    return lines


def _modes(data: ReportData) -> dict[str, object]:
    """Forward and backward mode of each order in one panel, Re W (largest |W| = 1)."""
    orders: dict[int, dict[str, object]] = {}
    counts: dict[str, int] = {}
    for mode in data.modes:  # as plotting.mode_shapes_figure pairs them
        name = mode.direction if mode.direction == "backward" else "forward"
        counts[name] = counts.get(name, 0) + 1
        orders.setdefault(counts[name], {})[name] = mode
    figure = _Figure("mode_shapes", "whirling mode shapes", columns=2)
    styles = {"forward": plotting.FORWARD, "backward": plotting.BACKWARD}
    for k, pair in sorted(orders.items()):
        series = []
        for name in ("forward", "backward"):
            mode = pair.get(name)
            if mode is None:
                continue
            x = figure.array(f"x {name} {k}", mode.x)
            y = figure.array(f"Re W {name} {k}", mode.W.real)
            style = styles[name]
            series.append(
                _series(
                    f"{name} {mode.speed:.5g} rad/s",
                    x,
                    y,
                    style["color"],
                    dash=_STYLES[style["linestyle"]],
                )
            )
        figure.panel(
            **ALONG_AXIS,
            title=f"mode {k}",
            ylabel="Re W / max |W| [-]",
            yname="Re W / max |W|",
            yunit="-",
            xlim=[0.0, data.rotor.length],
            ylim=[-1.1, 1.1],
            height=220,
            series=series,
            vlines=_items(data),
        )
    return figure.document


def _stresses(data: ReportData) -> dict[str, object]:
    """Reduced, bending and shear stress amplitudes along the shaft, MPa."""
    figure = _Figure("stresses", "stress amplitudes along the shaft", columns=2)
    allowable = data.options.allowable_stress
    for k, (item, title) in enumerate(zip(data.near, _titles(data), strict=True)):
        stress = item.stress
        x = figure.array(f"x {k}", stress.x)
        series = []
        for name, values, color, dash, width in (
            ("reduced (von Mises)", stress.reduced, "#000000", [], 1.2),
            ("bending σ", stress.sigma, plotting.COLORS[0], [], 0.8),
            ("shear τ", stress.tau, plotting.COLORS[2], _DASHED, 0.8),
        ):
            y = figure.array(f"{name} {k}", values / 1e6)
            series.append(_series(name, x, y, color, dash=dash, width=width))
        mx = figure.array(f"x max {k}", [stress.x_max])
        my = figure.array(f"max {k}", [stress.max_reduced / 1e6])
        series.append(_series("maximum", mx, my, "#000000", marker="v", line=False))
        top = stress.max_reduced / 1e6
        hlines = []
        if allowable is not None:
            hlines.append(
                {
                    "y": allowable / 1e6,
                    "color": plotting.COLORS[1],
                    "dash": [],
                    "label": "allowable",
                }
            )
            top = max(top, allowable / 1e6) if allowable / 1e6 <= 3 * top else top
        figure.panel(
            **ALONG_AXIS,
            title=title,
            ylabel="stress amplitude [MPa]",
            yname="stress",
            yunit="MPa",
            xlim=[0.0, data.rotor.length],
            ylim=[0.0, 1.15 * top if top > 0 else 1.0],
            height=240,
            series=series,
            hlines=hlines,
            vlines=_items(data),
        )
    return figure.document


_BUILDERS: dict[str, Callable[[ReportData], dict[str, object]]] = {
    "campbell": _campbell,
    "stability": _stability,
    "bode_disks": lambda d: _bode(d, "disk"),
    "bode_bearings": lambda d: _bode(d, "bearing"),
    "orbits": _orbits,
    "shaft_response": _along,
    "mode_shapes": _modes,
    "stresses": _stresses,
}
#: The figures that are interactive on the page (the others are static only).
KEYS = tuple(_BUILDERS)


def plot_data(data: ReportData, key: str) -> dict[str, object] | None:
    """The JSON document (as a dict) of figure ``key``, or None if it is static only."""
    builder = _BUILDERS.get(key)
    return None if builder is None else builder(data)


def figure_html(data: ReportData, key: str) -> str:
    """The interactive figure's place and data on the page ("" if it is static only).

    The place stays hidden until the script has drawn the figure; then the figure
    gets the class ``rb-live`` and its static image is hidden on screen (not in print).
    """
    document = plot_data(data, key)
    if document is None:
        return ""
    text = json.dumps(document, ensure_ascii=False, allow_nan=False, separators=(",", ":"))
    text = text.replace("</", "<\\/")  # never ends the script element
    return (
        f'<div class="rb-plot" id="plot-{escape(key)}" hidden></div>'
        f'<script type="application/json" class="rb-plot-data" data-key="{escape(key)}">'
        f"{text}</script>"
    )


def script_html() -> str:
    """The drawing script, inlined once per page (``<script>...</script>``)."""
    source = resources.files("rotorbeam.report").joinpath("interactive.js").read_text("utf-8")
    return f"<script>\n{source}</script>"
