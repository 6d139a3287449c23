"""Figures of rotors and of analysis results, with matplotlib.

Every function takes results the analyses returned and draws them: nothing here
computes physics. Each returns a :class:`matplotlib.figure.Figure` made without
pyplot (no global figure manager, no backend switch); :func:`save_figure` writes
it as PNG and SVG. matplotlib is imported when a function is called, not when
rotorbeam is, and every figure is drawn and saved inside
``matplotlib.rc_context(STYLE)``, so nothing global changes.

>>> import rotorbeam as rb
>>> from rotorbeam import plotting
>>> rotor = rb.load_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> figure = plotting.rotor_figure(rotor)  # doctest: +SKIP
>>> plotting.save_figure(figure, "rotor")  # rotor.png, rotor.svg  # doctest: +SKIP
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.analysis import Campbell, ModeShape
    from rotorbeam.model import Rotor
    from rotorbeam.results import ShaftResponse, StressDistribution

__all__ = [
    "STYLE",
    "FORMATS",
    "branch_labels",
    "rotor_figure",
    "campbell_figure",
    "bode_figure",
    "response_db_figure",
    "polar_figure",
    "shaft_response_figure",
    "mode_shapes_figure",
    "stress_figure",
    "save_figure",
]

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
FORMATS = ("png", "svg")
#: Width of every figure, inches (the report's column at 150 dpi).
WIDTH = 7.5
COLORS = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#7f7f7f",
    "#bcbd22",
)
FORWARD = dict(color="#1f77b4", linestyle="-")
BACKWARD = dict(color="#d62728", linestyle="--")
SHAFT = "#b8c4d0"
DISK = "#5a6b7d"
BEARING = "#2ca02c"
BAND = dict(color="#f0c040", alpha=0.18, linewidth=0)

#: The local matplotlib style of every figure (applied with ``rc_context``).
STYLE: dict[str, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    # Titles sit at a fixed height: matplotlib's automatic placement measures every
    # tick label again at each draw (a third of the time of a grid of panels).
    # Figures with a second speed axis on top put their title in the suptitle.
    "axes.titley": 1.0,
    "axes.titlepad": 4.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "axes.axisbelow": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.2,
    "lines.markersize": 5.0,
    "legend.frameon": False,
    "figure.dpi": 100.0,
    "savefig.dpi": 150.0,
    "svg.fonttype": "path",
    "svg.hashsalt": "rotorbeam",
}


def _styled(function: Callable[..., Figure]) -> Callable[..., Figure]:
    """Draw inside the local style."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        import matplotlib

        with matplotlib.rc_context(STYLE):
            return function(*args, **kwargs)

    return wrapper


def _figure(height: float, width: float = WIDTH) -> Figure:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _grid(count: int, columns: int = 2) -> tuple[int, int]:
    columns = max(1, min(columns, count))
    return math.ceil(count / columns), columns


def _subplots(figure: Figure, count: int, columns: int = 2, **kwargs) -> list[Axes]:
    rows, cols = _grid(count, columns)
    axes = figure.subplots(rows, cols, squeeze=False, **kwargs).ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    return list(axes[:count])


def _rpm_axis(ax: Axes) -> None:
    """A second speed axis in rpm along the top."""
    top = ax.secondary_xaxis("top", functions=(lambda s: s / RPM, lambda n: n * RPM))
    top.set_xlabel("spin speed [rpm]")


def _band(ax: Axes, operating_range: tuple[float, float] | None, label: bool = True) -> None:
    if operating_range is not None:
        ax.axvspan(*operating_range, **BAND, label="operating range" if label else None)


def _critical_lines(ax: Axes, speeds: Sequence[float], **kwargs) -> None:
    style = dict(color="0.55", linewidth=0.6, linestyle=":", zorder=0)
    style.update(kwargs)
    for speed in speeds:
        if np.isfinite(speed):
            ax.axvline(speed, **style)


# --- the rotor ----------------------------------------------------------------


def _disk_geometry(rotor: Rotor, disk, shaft_diameter: float, density: float):
    """Outer diameter and width of the uniform disk with the disk's mass and ``Jp``.

    ``Jp = m (D^2 + d^2) / 8`` on a bore ``d`` (the shaft) gives ``D``; the width
    follows from the mass at the shaft's density. Only for drawing.
    """
    if disk.mass <= 0 or disk.Jp <= 0:
        return None
    squared = 8.0 * disk.Jp / disk.mass - shaft_diameter**2
    if squared <= (1.05 * shaft_diameter) ** 2:
        return None
    outer = math.sqrt(squared)
    width = disk.mass / (density * math.pi * (outer**2 - shaft_diameter**2) / 4.0)
    width = min(max(width, 0.004 * rotor.length), 0.1 * rotor.length)
    return outer, width


def _segments_at(rotor: Rotor, x: float) -> list:
    """The segments whose span holds ``x`` (two at a segment end)."""
    ends = rotor.segment_ends
    tolerance = 1e-9 * rotor.length
    touching = [
        s
        for i, s in enumerate(rotor.segments)
        if ends[i] - tolerance <= x <= ends[i + 1] + tolerance
    ]
    return touching or [rotor.segments[-1]]


@_styled
def rotor_figure(rotor: Rotor, *, stations: bool = True) -> Figure:
    """The rotor drawn to scale: shaft segments, disks, bearings and stations.

    Disks are drawn as the uniform disks on the shaft with their mass and polar
    moment of inertia (outer diameter from ``Jp / m``, width from the mass at the
    shaft's density); a disk without ``Jp`` is a dot. Bearings are triangles under
    the shaft, labelled B1, B2, ...; disks are labelled D1, D2, ...
    """
    from matplotlib.patches import Polygon, Rectangle

    from rotorbeam.layout import layout

    lay = layout(rotor)
    ends = rotor.segment_ends
    radius = max(s.diameter for s in rotor.segments) / 2
    geometry = []
    for disk in rotor.disks:
        touching = _segments_at(rotor, disk.x)
        d = max(seg.diameter for seg in touching)
        g = _disk_geometry(rotor, disk, d, touching[0].material.rho)
        geometry.append(g)
        if g is not None:
            radius = max(radius, g[0] / 2)
    length = rotor.length
    support = 0.35 * radius + 0.02 * length
    figure = _figure(3.0)
    ax = figure.subplots()
    ax.set_aspect("equal")
    ax.grid(False)
    for i, segment in enumerate(rotor.segments):
        r = segment.diameter / 2
        ax.add_patch(
            Rectangle(
                (ends[i], -r),
                segment.length,
                2 * r,
                facecolor=SHAFT,
                edgecolor="0.3",
                linewidth=0.6,
                zorder=2,
            )
        )
        if segment.inner_diameter > 0:
            ri = segment.inner_diameter / 2
            ax.add_patch(
                Rectangle(
                    (ends[i], -ri),
                    segment.length,
                    2 * ri,
                    facecolor="white",
                    edgecolor="0.5",
                    linewidth=0.4,
                    linestyle="--",
                    zorder=3,
                )
            )
    ax.axhline(0.0, color="0.4", linewidth=0.5, linestyle="-.", zorder=4)
    for n, (disk, g) in enumerate(zip(rotor.disks, geometry, strict=True), start=1):
        if g is None:
            ax.plot([disk.x], [0.0], "o", color=DISK, zorder=5)
            top = radius * 0.3
        else:
            outer, width = g
            ax.add_patch(
                Rectangle(
                    (disk.x - width / 2, -outer / 2),
                    width,
                    outer,
                    facecolor=DISK,
                    edgecolor="0.15",
                    linewidth=0.6,
                    alpha=0.9,
                    zorder=5,
                )
            )
            top = outer / 2
        ax.annotate(
            f"D{n}",
            (disk.x, top),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=7.5,
        )
    bearing_apex = []
    for n, bearing in enumerate(rotor.bearings, start=1):
        r = max(seg.diameter for seg in _segments_at(rotor, bearing.x)) / 2
        size = support
        apex = -r
        bearing_apex.append(apex)
        ax.add_patch(
            Polygon(
                [
                    (bearing.x, apex),
                    (bearing.x - 0.5 * size, apex - size),
                    (bearing.x + 0.5 * size, apex - size),
                ],
                closed=True,
                facecolor=BEARING,
                edgecolor="0.15",
                linewidth=0.6,
                zorder=6,
            )
        )
        ax.plot(
            [bearing.x - 0.7 * size, bearing.x + 0.7 * size],
            [apex - size] * 2,
            color="0.15",
            linewidth=1.0,
            zorder=6,
        )
        ax.annotate(
            f"B{n}",
            (bearing.x, apex - size),
            xytext=(0, -2),
            textcoords="offset points",
            ha="center",
            va="top",
            fontsize=7.5,
        )
    bottom = min([-radius] + [b - support for b in bearing_apex])
    low = bottom - (0.09 if stations else 0.05) * length
    if stations:
        line = bottom - 0.035 * length
        last = -math.inf
        row = 0
        for j, x in enumerate(lay.x):
            # Labels closer than about two characters go on a second row.
            row = 1 - row if x - last < 0.022 * length and row == 0 else 0
            last = x
            ax.plot([x, x], [line, line + 0.012 * length], color="0.35", linewidth=0.6)
            ax.annotate(
                str(j),
                (x, line),
                xytext=(0, -1 - 7 * row),
                textcoords="offset points",
                ha="center",
                va="top",
                fontsize=6,
                color="0.35",
            )
    high = radius + 0.06 * length
    ax.set_xlim(-0.03 * length, 1.03 * length)
    ax.set_ylim(low, high)
    # Equal scales: the height follows from the rotor's proportions (plus labels).
    figure.set_size_inches(WIDTH, min(max(0.85 * WIDTH * (high - low) / length + 0.9, 1.8), 5.0))
    ax.set_xlabel("axial position x [m]")
    ax.set_ylabel("radius [m]")
    title = "rotor to scale (stations numbered below)" if stations else "rotor to scale"
    ax.set_title(title, loc="left")
    return figure


# --- Campbell diagram -------------------------------------------------------------


def branch_labels(directions: Sequence[str]) -> list[str]:
    """Names of Campbell branches: ``F1, F2, ..., B1, ...`` by direction and order."""
    counts: dict[str, int] = {}
    labels = []
    for d in directions:
        counts[d] = counts.get(d, 0) + 1
        labels.append(f"{d[0].upper()}{counts[d]}")
    return labels


@_styled
def campbell_figure(
    diagram: Campbell,
    *,
    operating_range: tuple[float, float] | None = None,
    log_dec: bool | None = None,
) -> Figure:
    """Campbell diagram: whirl frequency of each branch over spin speed, the 1X line
    and the critical speeds (its crossings); below it the log decrements.

    Parameters
    ----------
    diagram : Campbell
        From :func:`rotorbeam.campbell`.
    operating_range : (float, float), optional
        Shaded, rad/s.
    log_dec : bool, optional
        Draw the log decrement panel (default: when any branch is damped).
    """
    speed = diagram.speed
    frequency = diagram.frequency
    decrement = diagram.log_dec
    if log_dec is None:
        log_dec = bool(np.nanmax(np.abs(decrement), initial=0.0) > 1e-9)
    figure = _figure(5.6 if log_dec else 3.8)
    if log_dec:
        ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    else:
        ax, bx = figure.subplots(), None
    labels = branch_labels(diagram.direction)
    for b, direction in enumerate(diagram.direction):
        order = int(labels[b][1:]) - 1
        color = COLORS[order % len(COLORS)]
        style = "-" if direction == "forward" else "--"
        ax.plot(speed, frequency[:, b], style, color=color, label=labels[b])
        if bx is not None:
            bx.plot(speed, decrement[:, b], style, color=color)
    top = float(np.nanmax(frequency, initial=speed[-1]))
    top = min(top, 1.6 * speed[-1]) * 1.05
    ax.plot([0, speed[-1]], [0, speed[-1]], color="k", linewidth=0.9, label="1X (synchronous)")
    for crossing in diagram.crossings:
        marker = "o" if crossing.direction == "forward" else "s"
        ax.plot(
            crossing.speed,
            crossing.speed,
            marker,
            markerfacecolor="white",
            markeredgecolor="k",
            zorder=5,
        )
        forward = crossing.direction == "forward"
        ax.annotate(
            f"{crossing.speed:.4g}",
            (crossing.speed, crossing.speed),
            xytext=(-6, 3) if forward else (6, -3),
            textcoords="offset points",
            ha="right" if forward else "left",
            va="bottom" if forward else "top",
            fontsize=7,
        )
    ax.plot(
        [], [], "o", markerfacecolor="white", markeredgecolor="k", label="critical speed, forward"
    )
    ax.plot(
        [], [], "s", markerfacecolor="white", markeredgecolor="k", label="critical speed, backward"
    )
    _band(ax, operating_range)
    ax.set_xlim(speed[0], speed[-1])
    ax.set_ylim(0, top)
    ax.set_ylabel("whirl frequency ω [rad/s]")
    figure.suptitle(
        "Campbell diagram (F forward, solid; B backward, dashed)", x=0.01, ha="left", fontsize=9.5
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _rpm_axis(ax)
    last = bx if bx is not None else ax
    if bx is not None:
        _band(bx, operating_range, label=False)
        bx.set_ylabel("log decrement [-]")
        bx.axhline(0.0, color="k", linewidth=0.6)
    last.set_xlabel("spin speed Ω [rad/s]")
    return figure


# --- unbalance response -------------------------------------------------------


def _peak_markers(ax, peaks, color, y=None):
    """Mark peaks ``(speed, value)``; ``y`` maps a peak to its y value."""
    xs = [p[0] for p in peaks if np.isfinite(p[0]) and np.isfinite(p[1])]
    ys = [p[1] if y is None else y(p) for p in peaks if np.isfinite(p[0]) and np.isfinite(p[1])]
    if xs:
        ax.plot(xs, ys, "v", color=color, markeredgecolor="k", markeredgewidth=0.5, zorder=6)


@_styled
def bode_figure(
    response: ShaftResponse,
    labels: Sequence[str],
    *,
    columns: Sequence[int] | None = None,
    peaks: Sequence[Sequence[tuple[float, float]]] | None = None,
    critical_speeds: Sequence[float] = (),
    operating_range: tuple[float, float] | None = None,
    title: str = "",
) -> Figure:
    """Bode plot: amplitude ``|W|`` (m, log scale) and phase over spin speed.

    Parameters
    ----------
    response : ShaftResponse
        From :func:`rotorbeam.unbalance_response`.
    labels : sequence of str
        A label for each column (position) of ``response``.
    columns : sequence of int, optional
        The columns to draw (default: all).
    peaks : sequence, optional
        For each drawn column, its resonance peaks as ``(speed, amplitude)``: marked.
    critical_speeds : sequence of float
        Drawn as dotted vertical lines, rad/s.
    operating_range : (float, float), optional
        Shaded, rad/s.
    """
    columns = list(range(response.x.size)) if columns is None else list(columns)
    figure = _figure(5.0)
    ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[1.6, 1])
    speed = response.speed
    for n, column in enumerate(columns):
        color = COLORS[n % len(COLORS)]
        amplitude = response.amplitude[:, column]
        ax.plot(speed, amplitude, color=color, label=labels[n])
        bx.plot(speed, np.degrees(response.phase[:, column]), color=color, linewidth=0.9)
        if peaks is not None:
            _peak_markers(ax, peaks[n], color)
    if peaks is not None and any(len(p) for p in peaks):
        ax.plot(
            [],
            [],
            "v",
            color="0.6",
            markeredgecolor="k",
            markeredgewidth=0.5,
            label="resonance peak",
        )
    for axes in (ax, bx):
        _critical_lines(axes, critical_speeds)
        _band(axes, operating_range, label=axes is ax)
    ax.set_yscale("log")
    positive = response.amplitude[:, columns]
    positive = positive[positive > 0]
    if positive.size:
        ax.set_ylim(max(positive.min(), positive.max() * 1e-6) / 2, positive.max() * 3)
    ax.set_ylabel("amplitude |W| [m]")
    figure.suptitle(title or "unbalance response (forward whirl)", x=0.01, ha="left", fontsize=9.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _rpm_axis(ax)
    bx.set_ylim(-180, 180)
    bx.set_yticks([-180, -90, 0, 90, 180])
    bx.set_ylabel("phase of W [deg]")
    bx.set_xlabel("spin speed Ω [rad/s]")
    bx.set_xlim(0 if speed[0] < 0.05 * speed[-1] else speed[0], speed[-1])
    return figure


@_styled
def response_db_figure(
    forward: ShaftResponse,
    backward: ShaftResponse | None,
    labels: Sequence[str],
    *,
    peaks: Sequence[dict[str, Sequence[tuple[float, float]]]] | None = None,
    operating_range: tuple[float, float] | None = None,
    floor: float = -80.0,
) -> Figure:
    """The paper's response in dB, ``20 log10(|W| / max |W|)``, one panel per position,
    forward and backward whirl (its Figs. 5-6).

    Parameters
    ----------
    forward, backward : ShaftResponse
        Sweeps at the same positions; ``backward`` may be None.
    labels : sequence of str
        One per position.
    peaks : sequence of dict, optional
        For each position, ``{"forward": [(speed, amplitude), ...], "backward": ...}``.
    floor : float
        Lowest dB drawn.
    """
    count = forward.x.size
    rows, _ = _grid(count)
    figure = _figure(1.9 * rows + 0.6)
    axes = _subplots(figure, count, sharex=True)
    sweeps = [("forward", forward, FORWARD)]
    if backward is not None:
        sweeps.append(("backward", backward, BACKWARD))
    for p, ax in enumerate(axes):
        for name, response, style in sweeps:
            db = response.amplitude_db[:, p]
            ax.plot(response.speed, np.maximum(db, floor - 10), label=name, **style)
            if peaks is not None:
                top = np.nanmax(response.amplitude[:, p])
                marks = [
                    (s, 20 * np.log10(a / top))
                    for s, a in peaks[p].get(name, ())
                    if np.isfinite(a) and a > 0 and top > 0
                ]
                _peak_markers(ax, marks, style["color"])
        _band(ax, operating_range, label=False)
        ax.set_ylim(floor, 5)
        ax.set_title(labels[p], loc="left")
        ax.set_ylabel("amplitude [dB]")
    for ax in axes[-2:]:
        ax.set_xlabel("spin speed Ω [rad/s]")
    axes[0].legend(loc="lower right")
    figure.suptitle(
        "response in dB, 20 log10(|W| / max |W|), resonance peaks marked",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    return figure


def _micro(values: np.ndarray) -> tuple[float, str]:
    """Scale for a length axis: (factor, unit)."""
    top = float(np.nanmax(np.abs(values), initial=0.0))
    if top >= 1e-3:
        return 1e3, "mm"
    if top >= 1e-6 or top == 0:
        return 1e6, "µm"
    return 1e9, "nm"


@_styled
def polar_figure(
    response: ShaftResponse,
    labels: Sequence[str],
    *,
    peaks: Sequence[Sequence[tuple[float, float]]] | None = None,
) -> Figure:
    """Polar plot of the response: ``W`` in the complex plane over the speed range,
    one panel per position, peaks marked."""
    from matplotlib.ticker import MaxNLocator

    count = response.x.size
    rows, _ = _grid(count, 3)
    figure = _figure(2.5 * rows + 0.4)
    axes = _subplots(figure, count, 3, subplot_kw={"projection": "polar"})
    for p, ax in enumerate(axes):
        scale, unit = _micro(response.amplitude[:, p])
        color = COLORS[p % len(COLORS)]
        ax.plot(response.phase[:, p], response.amplitude[:, p] * scale, color=color, linewidth=0.9)
        if peaks is not None:
            for speed, _ in peaks[p]:
                if not np.isfinite(speed):
                    continue
                k = int(np.argmin(np.abs(response.speed - speed)))
                ax.plot(
                    response.phase[k, p],
                    response.amplitude[k, p] * scale,
                    "v",
                    color=color,
                    markeredgecolor="k",
                    markeredgewidth=0.5,
                )
        ax.set_title(f"{labels[p]}, |W| [{unit}]", fontsize=8.5, pad=20)
        ax.tick_params(labelsize=6.5)
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.set_thetagrids(range(0, 360, 90))
        ax.set_rlabel_position(45)
    figure.suptitle(
        "polar plot of the unbalance response W (forward whirl), peaks marked",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    return figure


# --- along the shaft ---------------------------------------------------------------


def _mark_items(ax: Axes, rotor: Rotor) -> None:
    """Disks (grey lines) and bearings (green triangles on the axis) along x."""
    from matplotlib.transforms import blended_transform_factory

    transform = blended_transform_factory(ax.transData, ax.transAxes)
    for disk in rotor.disks:
        ax.axvline(disk.x, color=DISK, linewidth=0.6, alpha=0.5, zorder=0)
    if rotor.bearings:
        ax.plot(
            [b.x for b in rotor.bearings],
            [0.0] * len(rotor.bearings),
            "^",
            color=BEARING,
            markeredgecolor="k",
            markeredgewidth=0.4,
            transform=transform,
            clip_on=False,
            zorder=6,
        )


@_styled
def shaft_response_figure(
    responses: Sequence[ShaftResponse],
    titles: Sequence[str],
    rotor: Rotor,
) -> Figure:
    """The deflection along the shaft at some spin speeds (the paper's Figs. 8-11):
    ``|W|`` and its components ``w_y = Re W``, ``w_z = Im W``."""
    count = len(responses)
    rows, _ = _grid(count)
    figure = _figure(2.2 * rows + 0.5)
    axes = _subplots(figure, count)
    for ax, response, title in zip(axes, responses, titles, strict=True):
        W = response.W[0]
        scale, unit = _micro(np.abs(W))
        ax.plot(response.x, np.abs(W) * scale, color="k", label="|W|")
        ax.plot(response.x, W.real * scale, color=COLORS[0], linewidth=0.8, label="w_y = Re W")
        ax.plot(
            response.x,
            W.imag * scale,
            color=COLORS[1],
            linewidth=0.8,
            linestyle="--",
            label="w_z = Im W",
        )
        _mark_items(ax, rotor)
        ax.set_title(title, loc="left")
        ax.set_ylabel(f"deflection [{unit}]")
        ax.set_xlim(0, rotor.length)
    for ax in axes[-2:]:
        ax.set_xlabel("axial position x [m]")
    axes[0].legend(loc="best")
    figure.suptitle(
        "unbalance response along the shaft (disks: grey lines; bearings: ▲)",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    return figure


@_styled
def mode_shapes_figure(modes: Sequence[ModeShape], rotor: Rotor) -> Figure:
    """Whirling mode shapes (the paper's Figs. 14-15): forward and backward mode ``k``
    in one panel, ``Re W`` with the largest ``|W|`` = 1."""
    orders: dict[int, dict[str, ModeShape]] = {}
    counts = {"forward": 0, "backward": 0}
    for mode in modes:
        # (Anisotropic supports: a mixed or planar mode takes the forward slot.)
        name = mode.direction if mode.direction == "backward" else "forward"
        counts[name] += 1
        orders.setdefault(counts[name], {})[name] = mode
    count = len(orders)
    rows, _ = _grid(count)
    figure = _figure(2.1 * rows + 0.5)
    axes = _subplots(figure, count)
    for ax, (k, pair) in zip(axes, sorted(orders.items()), strict=True):
        parts = []
        for name, style in (("forward", FORWARD), ("backward", BACKWARD)):
            mode = pair.get(name)
            if mode is None:
                continue
            ax.plot(mode.x, mode.W.real, label=f"{name} {mode.speed:.5g} rad/s", **style)
            parts.append(f"{name[0].upper()}{k}")
        ax.axhline(0.0, color="k", linewidth=0.5)
        _mark_items(ax, rotor)
        ax.set_ylim(-1.1, 1.1)
        ax.set_xlim(0, rotor.length)
        ax.set_title(f"mode {k} ({', '.join(parts)})", loc="left")
        ax.set_ylabel("Re W / max |W| [-]")
        ax.legend(loc="lower left", fontsize=7)
    for ax in axes[-2:]:
        ax.set_xlabel("axial position x [m]")
    figure.suptitle("whirling mode shapes at the critical speeds", x=0.01, ha="left", fontsize=9.5)
    return figure


@_styled
def stress_figure(
    stresses: Sequence[StressDistribution],
    titles: Sequence[str],
    rotor: Rotor,
    *,
    allowable: float | None = None,
) -> Figure:
    """Stress amplitudes along the shaft (the paper's Figs. 12-13): reduced (von Mises),
    bending and shear, in MPa, the maximum marked, the allowable drawn when it is
    within sight."""
    count = len(stresses)
    rows, _ = _grid(count)
    figure = _figure(2.2 * rows + 0.5)
    axes = _subplots(figure, count)
    for ax, stress, title in zip(axes, stresses, titles, strict=True):
        ax.plot(stress.x, stress.reduced / 1e6, color="k", label="reduced (von Mises)")
        ax.plot(stress.x, stress.sigma / 1e6, color=COLORS[0], linewidth=0.8, label="bending σ")
        ax.plot(
            stress.x,
            stress.tau / 1e6,
            color=COLORS[2],
            linewidth=0.8,
            linestyle="--",
            label="shear τ",
        )
        ax.plot(stress.x_max, stress.max_reduced / 1e6, "v", color="k", zorder=6)
        ax.annotate(
            f"max {stress.max_reduced / 1e6:.4g} MPa",
            (stress.x_max, stress.max_reduced / 1e6),
            xytext=(5, 0),
            textcoords="offset points",
            fontsize=7,
            va="center",
        )
        top = stress.max_reduced / 1e6
        if allowable is not None and allowable / 1e6 <= 3 * top:
            ax.axhline(allowable / 1e6, color=COLORS[1], linewidth=1.0, label="allowable")
            top = max(top, allowable / 1e6)
        elif allowable is not None:
            ax.plot([], [], " ", label=f"allowable {allowable / 1e6:.4g} MPa (off scale)")
        _mark_items(ax, rotor)
        ax.set_ylim(0, 1.15 * top if top > 0 else 1.0)
        ax.set_xlim(0, rotor.length)
        ax.set_title(title, loc="left")
        ax.set_ylabel("stress amplitude [MPa]")
    for ax in axes[-2:]:
        ax.set_xlabel("axial position x [m]")
    axes[0].legend(loc="upper right", fontsize=7)
    figure.suptitle("stress amplitudes along the shaft", x=0.01, ha="left", fontsize=9.5)
    return figure


# --- files ---------------------------------------------------------------------------


def save_figure(figure: Figure, stem: str | Path, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write ``figure`` as ``stem.png``, ``stem.svg`` (the formats given); returns the paths.

    Files are reproducible: no dates in their metadata, fixed SVG ids.
    """
    import matplotlib

    stem = Path(stem)
    paths = []
    engine = figure.get_layout_engine()
    with matplotlib.rc_context(STYLE):
        try:
            for fmt in formats:
                path = stem.with_suffix(f".{fmt}")
                metadata = {"Date": None} if fmt == "svg" else {"Software": None}
                figure.savefig(path, format=fmt, metadata=metadata)
                paths.append(path)
                # The layout is settled by the first file: keep it for the others.
                figure.set_layout_engine("none")
        finally:
            figure.set_layout_engine(engine)
    return paths
