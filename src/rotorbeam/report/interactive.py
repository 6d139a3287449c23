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
figure and the CSV files in ``data/``, in the report's display units
(``data.options.units``: ``--units`` or ``[analysis] units``, the units of the
tables; :mod:`rotorbeam.display`), said in each axis label and readout: spin speeds
and whirl frequencies in its speed unit (rad/s by default, with rpm beside it in the
readout), amplitudes (``|W|``, the semi-major axis, ``|A|``, ``|B|``) in its amplitude
unit as 0-peak or peak-to-peak (m 0-pk by default), the phase in its phase unit (deg
by default) unwrapped along speed (:func:`rotorbeam.curves.unwrapped_phase`).
Orbit coordinates and deflections along the shaft are lengths, not amplitudes: in
the amplitude unit without the 0-peak/peak-to-peak factor, or, with the default m,
in the static figure's µm/mm/nm. Stresses are in MPa and positions along the shaft
in m. Numbers are written with ``repr`` (exactly the floats of the arrays, converted
by one multiplication or division where the unit is not SI); a value that is not
finite is ``null`` (a gap in the line). Each figure's JSON names its units in
``"units"``.

The JSON of one figure::

    {"key": "bode_disks", "title": "...", "linkx": true, "columns": 1,
     "units": {"speed": "rad/s", "amplitude": "m 0-pk", "phase": "deg"},
     "arrays": {"speed": [...], "amplitude 1": [...], ...},
     "panels": [{"title": "", "xlabel": "spin speed Ω [rad/s]", "ylabel": "...",
                 "xname": "Ω", "xunit": "rad/s", "yname": "|W|", "yunit": "m 0-pk",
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
                                             "label": "operating range"}],
                 "ybands": [{"lo": null, "hi": 0.0, "color": "rgba(...)",
                             "label": "unstable"}]}]}

Series name their arrays (``x``, ``y``, extras' ``values``) in ``arrays``, so an array
shared by several series (the speeds) is written once. Optional keys of a series:
``span`` ``[start, stop]`` draws only those points of its arrays (a run of one whirl
direction along a Campbell branch), ``groups`` names legend entries that also hide it
(``"backward whirl"``), ``face``/``edge``/``size`` style its markers. ``ybands`` shade
a range of y (``null``: the edge of the plot), as the stability figure's red band below
a log decrement of 0.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from html import escape
from importlib import resources
from typing import Any

import numpy as np

from rotorbeam import plotting
from rotorbeam.analysis.campbell import critically_damped_text
from rotorbeam.analysis.modes import ModeShape
from rotorbeam.curves import aligned_shape, branch_runs, orbit_points, unwrapped_phase
from rotorbeam.display import DisplayUnits
from rotorbeam.labels import axes_text, branch_labels
from rotorbeam.report.figures import orbit_places, titles
from rotorbeam.report.records import ReportData

__all__ = ["CSS", "KEYS", "figure_html", "plot_data", "script_html"]

#: Grey of reference lines (critical speeds), as in the static figures.
_REFERENCE = "#8c8c8c"
_DASHED: list[float] = [6, 3]
_DOTTED: list[float] = [1.5, 2.5]
_DASH_DOT: list[float] = [6, 2, 1.5, 2]
_STYLES: dict[str, list[float]] = {"-": [], "--": _DASHED, ":": _DOTTED, "-.": _DASH_DOT}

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
.rb-plot .rb-legend canvas.rb-swatch { display: inline-block; width: 26px; height: 10px;
                                       margin: 0 5px 1px 0; vertical-align: middle;
                                       border: none; cursor: pointer; }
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

    def __init__(
        self,
        key: str,
        title: str,
        units: DisplayUnits,
        *,
        linkx: bool = False,
        columns: int = 1,
    ):
        self.arrays: dict[str, list[Any]] = {}
        self.panels: list[dict[str, Any]] = []
        self.document: dict[str, object] = {
            "key": key,
            "title": title,
            "linkx": linkx,
            "columns": columns,
            "units": {
                "speed": units.speed,
                "amplitude": units.amplitude_unit,
                "phase": units.phase,
            },
            "arrays": self.arrays,
            "panels": self.panels,
        }

    def array(self, name: str, values: object) -> str:
        """Add an array of numbers (not finite: null); returns its name."""
        assert name not in self.arrays, name
        flat = np.asarray(values, dtype=float).ravel()
        self.arrays[name] = [_number(v) for v in flat]
        return name

    def shared(self, name: str, values: object) -> str:
        """:meth:`array`, or the array of that name already added (the same numbers
        drawn in two panels are written once)."""
        return name if name in self.arrays else self.array(name, values)

    def text(self, name: str, values: Sequence[str]) -> str:
        """Add an array of words (shown by the readout); returns its name."""
        self.arrays[name] = [str(v) for v in values]
        return name

    def panel(self, **options: object) -> dict[str, Any]:
        panel: dict[str, Any] = {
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
            "ybands": [],
        }
        panel.update(options)
        self.panels.append(panel)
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


def _units(data: ReportData) -> DisplayUnits:
    """The report's display units (those of its tables)."""
    return data.options.units


def _speed(data: ReportData, value: float) -> float:
    """A speed or frequency, rad/s, in the display unit."""
    return float(_units(data).speed_value(value))


def _band(data: ReportData) -> list[dict[str, object]]:
    operating_range = data.options.operating_range
    if operating_range is None:
        return []
    lo, hi = (_speed(data, s) for s in operating_range)
    return [{"lo": lo, "hi": hi, "label": "operating range"}]


def _critical_lines(data: ReportData, prefix: str = "F") -> list[dict[str, object]]:
    return [
        {
            "x": _speed(data, s),
            "color": _REFERENCE,
            "dash": [2, 2],
            "label": f"critical speed {prefix}{k}",
        }
        for k, s in enumerate(data.critical.forward, start=1)
        if math.isfinite(s)
    ]


def _speed_axis(data: ReportData) -> dict[str, object]:
    """The spin-speed axis in the display unit; the readout adds rpm beside rad/s."""
    units = _units(data)
    return dict(
        xlabel=units.speed_label("spin speed Ω"),
        xname="Ω",
        xunit=units.speed,
        rpm=units.speed == "rad/s",
    )


def _length(data: ReportData, values: object) -> tuple[float, str]:
    """Scale (per m) and unit of lengths of the size of ``values``, m (orbit
    coordinates, deflections), as the static figure's (:class:`rotorbeam.plotting.Shown`)."""
    return plotting.Shown(_units(data)).length(values)


ALONG_AXIS = dict(xlabel="axial position x [m]", xname="x", xunit="m", zoom="xy")


# --- figures -------------------------------------------------------------------------


def _amplitude_range(amplitude: np.ndarray) -> list[float] | None:
    """The static Bode plot's amplitude range: six decades below the top at most."""
    positive = amplitude[np.isfinite(amplitude) & (amplitude > 0)]
    if not positive.size:
        return None
    return [max(positive.min(), positive.max() * 1e-6) / 2, positive.max() * 3]


def _bode(data: ReportData, kind: str) -> dict[str, object]:
    """Amplitude (log) and unwrapped phase over the sweep, linked in speed."""
    units = _units(data)
    response = data.forward
    columns = [i for i, p in enumerate(data.positions) if p.kind == kind]
    split = bool(np.any(response.W_backward[:, columns] != 0))
    major = response.major
    degrees = unwrapped_phase(response.phase, major)
    # Unwrapped in degrees (as the static figure); radians on request.
    angles = degrees if units.phase == "deg" else np.radians(degrees)
    figure = _Figure(
        f"bode_{kind}s",
        f"unbalance response at the {kind}s",
        units,
        linkx=True,
    )
    sweep = units.speed_value(response.speed)
    speed = figure.array("speed", sweep)
    what = units.major_name if split else "|W|"  # "major axis" when pk-pk
    low = 0.0 if sweep[0] < 0.05 * sweep[-1] else float(sweep[0])
    xlim = [low, float(sweep[-1])]
    shown = units.amplitude_value(major)
    amplitude = figure.panel(
        **_speed_axis(data),
        ylabel=units.amplitude_label(what if split else "amplitude |W|"),
        yname=what,
        yunit=units.amplitude_unit,
        yscale="log",
        yfit=True,
        xlim=xlim,
        ylim=_amplitude_range(shown[:, columns]),
        height=300,
        vlines=_critical_lines(data),
        bands=_band(data),
    )
    phase = figure.panel(
        **_speed_axis(data),
        title="phase, unwrapped along the speed axis",
        ylabel=units.phase_label("phase of A" if split else "phase of W"),
        yname="phase",
        yunit=units.phase,
        yfit=True,
        xlim=xlim,
        ystep=90 if units.phase == "deg" else math.pi / 2,
        height=200,
        vlines=_critical_lines(data),
        bands=_band(data),
    )
    unit = units.amplitude_unit
    colors = plotting.curve_colors(len(columns))  # the static figure's, distinct
    for n, column in enumerate(columns):
        label = data.positions[column].label
        color = colors[n]
        a = figure.array(f"amplitude {label}", shown[:, column])
        p = figure.array(f"phase {label}", angles[:, column])
        extra: list[tuple[str, str, str]] = [("phase", units.phase, p)]
        if split:
            fa = figure.array(
                f"|A| {label}", units.amplitude_value(response.forward_amplitude[:, column])
            )
            fb = figure.array(
                f"|B| {label}", units.amplitude_value(response.backward_amplitude[:, column])
            )
            extra += [("|A|", unit, fa), ("|B|", unit, fb)]
            amplitude["series"] += [
                _series(f"{label} |A|", speed, fa, color, dash=_DASH_DOT, width=0.7, legend=False),
                _series(f"{label} |B|", speed, fb, color, dash=_DOTTED, width=0.7, legend=False),
            ]
        amplitude["series"].append(_series(label, speed, a, color, extra=extra))
        phase["series"].append(_series(label, speed, p, color, width=0.9, extra=[(what, unit, a)]))
        found = [q for q in data.peaks_at(column) if q.found and math.isfinite(q.amplitude)]
        if found:
            px = figure.array(f"peak speed {label}", units.speed_value([q.speed for q in found]))
            py = figure.array(
                f"peak amplitude {label}", units.amplitude_value([q.amplitude for q in found])
            )
            amplitude["series"].append(
                _series(
                    f"{label} resonance peak", px, py, color, marker="v", line=False, legend=False
                )
            )
    return figure.document


def _branches(data: ReportData):
    diagram = data.campbell
    labels = branch_labels(diagram.direction)
    colors = plotting.branch_colors(diagram.direction)  # the static figure's colours
    return diagram, labels, colors


#: The static figures' red band below a log decrement of 0 (``axhspan``, alpha 0.08).
UNSTABLE_BAND = "rgba(214, 39, 40, 0.08)"


def _branch_series(figure, panel, speed, data: ReportData, *, y: str) -> None:
    """The Campbell branches as the static figures draw them: each branch in its
    colour, in the line style of its whirl direction at each speed (one series per
    run of one direction, :func:`rotorbeam.curves.branch_runs`), open diamonds where
    it is mixed, black legend entries of the line styles when more than one direction
    is drawn, and the unstable points (negative log decrement) as one red series named
    ``"unstable"``. The readout gives the other quantity and the whirl direction."""
    diagram, labels, colors = _branches(data)
    units = _units(data)
    whirl = diagram.whirl
    values, others, words = {}, {}, {}
    for b, label in enumerate(labels):
        f = figure.shared(f"frequency {label}", units.speed_value(diagram.frequency[:, b]))
        d = figure.shared(f"log dec {label}", diagram.log_dec[:, b])
        names = [diagram.direction[b]] * diagram.speed.size if whirl is None else whirl[:, b]
        words[b] = figure.text(f"whirl {label}", names)
        frequency = ("ω", units.speed, f)
        values[b], others[b] = (f, ("log dec", "-", d)) if y == "frequency" else (d, frequency)
    present: set[str] = set()
    for b, name, part in branch_runs(whirl, diagram.direction):
        present.add(name)
        series = _series(
            labels[b],
            speed,
            values[b],
            colors[b],
            dash=_STYLES[plotting.WHIRL_STYLES.get(name, "-")],
            extra=[others[b], ("whirl", "", words[b])],
        )
        series["span"] = [part.start or 0, diagram.speed.size if part.stop is None else part.stop]
        series["groups"] = [f"{name} whirl"]
        panel["series"].append(series)
    shown = {"frequency": units.speed_value(diagram.frequency), "log_dec": diagram.log_dec}[y]
    if whirl is not None:
        for b, label in enumerate(labels):
            mixed = np.flatnonzero(whirl[:, b] == "mixed")
            if mixed.size:
                at = units.speed_value(diagram.speed[mixed])
                series = _series(
                    f"{label} mixed",
                    figure.array(f"mixed speed {label} {y}", at),
                    figure.array(f"mixed {label} {y}", shown[mixed, b]),
                    colors[b],
                    marker="D",
                    line=False,
                    legend=False,
                )
                series["face"] = "#ffffff"
                series["edge"] = colors[b]
                series["groups"] = ["mixed whirl"]
                panel["series"].append(series)
    if len(present) > 1 or "forward" not in present:
        empty = figure.array(f"empty {y}", [])
        for name in ("forward", "backward", "mixed", "planar"):
            if name in present:  # a legend entry of the line style (hides those runs)
                entry = _series(
                    f"{name} whirl",
                    empty,
                    empty,
                    "#000000",
                    dash=_STYLES[plotting.WHIRL_STYLES[name]],
                    width=0.9,
                )
                if name == "mixed":
                    entry["marker"] = "D"
                    entry["face"] = "#ffffff"
                    entry["edge"] = "#000000"
                panel["series"].append(entry)
    unstable = diagram.unstable
    if unstable.any():
        rows, columns = np.nonzero(unstable)
        other = diagram.log_dec if y == "frequency" else units.speed_value(diagram.frequency)
        name, unit = ("log dec", "-") if y == "frequency" else ("ω", units.speed)
        series = _series(
            "unstable",
            figure.array(f"unstable speed {y}", units.speed_value(diagram.speed[rows])),
            figure.array(f"unstable {y}", shown[rows, columns]),
            plotting.UNSTABLE["color"],
            marker="o",
            line=False,
            extra=[
                ("branch", "", figure.text(f"unstable branch {y}", [labels[c] for c in columns])),
                (name, unit, figure.array(f"unstable other {y}", other[rows, columns])),
                (
                    "whirl",
                    "",
                    figure.text(
                        f"unstable whirl {y}",
                        [
                            diagram.direction[c] if whirl is None else whirl[r, c]
                            for r, c in zip(rows, columns, strict=True)
                        ],
                    ),
                ),
            ],
        )
        series["face"] = plotting.UNSTABLE["color"]
        series["edge"] = plotting.UNSTABLE["markeredgecolor"]
        series["size"] = 3.0
        panel["series"].append(series)


def _log_dec_range(diagram, minimum: float = 0.0) -> tuple[float, float]:
    """The static stability figure's log decrement range: 0 and ``minimum`` included,
    8 % of the span beyond the extremes."""
    decrement = diagram.log_dec
    finite = decrement[np.isfinite(decrement)]
    low = min(0.0, float(finite.min())) if finite.size else 0.0
    high = max(minimum, float(finite.max())) if finite.size else minimum
    pad = 0.08 * (high - low) if high > low else 0.1
    return low - pad, high + pad


def _campbell(data: ReportData) -> dict[str, object]:
    """Whirl frequency of each branch over spin speed, the 1X line, the crossings; below
    it (when a branch is damped, as in the static figure) the log decrements."""
    diagram, labels, colors = _branches(data)
    units = _units(data)
    damped = bool(np.nanmax(np.abs(diagram.log_dec), initial=0.0) > 1e-9)
    figure = _Figure("campbell", "Campbell diagram", units, linkx=damped)
    speed = figure.array("speed", units.speed_value(diagram.speed))
    top = float(np.nanmax(diagram.frequency, initial=diagram.speed[-1]))
    top = min(top, 1.6 * diagram.speed[-1]) * 1.05
    first, last = _speed(data, diagram.speed[0]), _speed(data, diagram.speed[-1])
    panel = figure.panel(
        **_speed_axis(data),
        ylabel=units.speed_label("whirl frequency ω"),
        yname="ω",
        yunit=units.speed,
        zoom="xy",
        xlim=[first, last],
        ylim=[0.0, _speed(data, top)],
        height=380,
        bands=_band(data),
    )
    _branch_series(figure, panel, speed, data, y="frequency")
    one = figure.array("1X", [0.0, last])
    panel["series"].append(_series("1X (synchronous)", one, one, "#000000", width=0.9))
    for direction, marker in (("forward", "o"), ("backward", "s")):
        crossings = [c for c in diagram.crossings if c.direction == direction]
        if crossings:
            c = figure.array(
                f"critical {direction}", units.speed_value([c.speed for c in crossings])
            )
            d = figure.array(f"critical {direction} log dec", [c.log_dec for c in crossings])
            api = figure.text(
                f"critical {direction} API 684",
                [
                    critically_damped_text(c.log_dec) if c.critically_damped else "-"
                    for c in crossings
                ],
            )
            panel["series"].append(
                _series(
                    f"critical speed, {direction}",
                    c,
                    c,
                    "#000000",
                    marker=marker,
                    line=False,
                    extra=[("log dec", "-", d), ("API 684", "", api)],
                )
            )
    if damped:
        below = figure.panel(
            **_speed_axis(data),
            ylabel="log decrement [-]",
            yname="δ",
            yunit="-",
            zoom="xy",
            xlim=[first, last],
            ylim=list(_log_dec_range(diagram)),
            height=200,
            bands=_band(data),
            hlines=[{"y": 0.0, "color": "#000000", "dash": [], "label": "0: unstable below"}],
        )
        _branch_series(figure, below, speed, data, y="log_dec")
    return figure.document


def _stability(data: ReportData) -> dict[str, object]:
    """Log decrement of each branch over spin speed, 0 (a red band below it: unstable)
    and API 684's minimum, the unstable points red."""
    diagram, labels, colors = _branches(data)
    units = _units(data)
    count = int(diagram.unstable.any(axis=0).sum())
    verdict = f"{count} branch(es) unstable" if count else "no branch unstable"
    figure = _Figure("stability", f"stability: log decrement of each branch ({verdict})", units)
    speed = figure.array("speed", units.speed_value(diagram.speed))
    panel = figure.panel(
        **_speed_axis(data),
        ylabel="log decrement δ [-]",
        yname="δ",
        yunit="-",
        zoom="xy",
        xlim=[_speed(data, diagram.speed[0]), _speed(data, diagram.speed[-1])],
        ylim=list(_log_dec_range(diagram, plotting.API_MINIMUM_LOG_DEC)),
        height=300,
        bands=_band(data),
        ybands=[{"lo": None, "hi": 0.0, "color": UNSTABLE_BAND, "label": "unstable"}],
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
    """One square panel per position and speed: the orbit (in µm unless the display
    units give a length unit), t = 0 marked."""
    units = _units(data)
    responses = [(n.response, 0, title) for n, title in zip(data.near, titles(data), strict=True)]
    if data.operating is not None:
        for k, speed in enumerate(data.operating.speed):
            shown = f"{_speed(data, speed):.6g} {units.speed}"
            responses.append((data.operating, k, f"operating range: {shown}"))
    places = orbit_places(data)  # one per axial position, as the static figure
    count = len(places)
    columns = count if count <= 6 else math.ceil(count / math.ceil(count / 6))  # as the PNG
    figure = _Figure("orbits", "orbits of the shaft's centre", units, columns=columns)
    turns = np.arange(plotting.ORBIT_POINTS + 1) / plotting.ORBIT_POINTS
    turn = 360.0 if units.phase == "deg" else 2 * math.pi
    angle = figure.array("angle", turn * turns)
    scale, unit = _length(data, 1e-6)
    for r, (response, row, title) in enumerate(responses):
        for label, x in places:
            p = response.index(x)
            Y, Z = response.y[row, p] * scale, response.z[row, p] * scale
            major = float(response.major[row, p]) * scale
            minor = float(response.minor[row, p]) * scale
            whirl = int(response.whirl[row, p])
            color = plotting.WHIRL_COLORS[whirl]
            wy, wz = orbit_points(Y, Z, turns)  # the static figure's points
            name = f"{r} {label}"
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
                    extra=[("Ω t", units.phase, angle)],
                ),
                _series("t = 0", y0, z0, color, marker="o", line=False),
            ]
            if major > 0:  # a thick stroke just after t = 0: the direction of motion
                ay, az = orbit_points(Y, Z, np.array(plotting.ORBIT_ARROW))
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
                title=f"{title}: {label}, "
                + axes_text(major, minor, unit, chosen=units.amplitude != "m")
                + f", {plotting.WHIRL_NAMES[whirl]} whirl",
                xlabel=f"w_y [{unit}]",
                ylabel=f"w_z [{unit}]",
                xname="w_y",
                xunit=unit,
                yname="w_z",
                yunit=unit,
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
    figure = _Figure("shaft_response", "response along the shaft", _units(data), columns=2)
    for k, (item, title) in enumerate(zip(data.near, titles(data), strict=True)):
        response = item.response
        W = response.W[0]
        scale, unit = _length(data, np.abs(W))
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
    """Forward and backward mode of each order in one panel: the shape turned so that
    its largest point is real (its real part, and |W| thin), largest |W| = 1."""
    orders: dict[int, dict[str, ModeShape]] = {}
    counts: dict[str, int] = {}
    for mode in data.modes:  # as plotting.mode_shapes_figure pairs them
        name = mode.direction if mode.direction == "backward" else "forward"
        counts[name] = counts.get(name, 0) + 1
        orders.setdefault(counts[name], {})[name] = mode
    units = _units(data)
    figure = _Figure("mode_shapes", "whirling mode shapes", units, columns=2)
    styles = {"forward": plotting.FORWARD, "backward": plotting.BACKWARD}
    for k, pair in sorted(orders.items()):
        series = []
        for name in ("forward", "backward"):
            if name not in pair:
                continue
            mode = pair[name]
            x = figure.array(f"x {name} {k}", mode.x)
            turned = aligned_shape(mode.W)  # as the static figure
            y = figure.array(f"Re W {name} {k}", turned.real)
            size = figure.array(f"|W| {name} {k}", np.abs(turned))
            style = styles[name]
            label = f"{name} {_speed(data, mode.speed):.5g} {units.speed}"
            series.append(
                _series(
                    label,
                    x,
                    y,
                    style["color"],
                    dash=_STYLES[style["linestyle"]],
                    extra=[("|W|", "-", size)],
                )
            )
            series.append(_series(f"{label} |W|", x, size, style["color"], width=0.6, legend=False))
        figure.panel(
            **ALONG_AXIS,
            title=f"mode {k}",
            ylabel="W turned real at its largest, thin |W|: W / max |W| [-]",
            yname="W / max |W|",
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
    figure = _Figure("stresses", "stress amplitudes along the shaft", _units(data), columns=2)
    allowable = data.options.allowable_stress
    for k, (item, title) in enumerate(zip(data.near, titles(data), strict=True)):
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
