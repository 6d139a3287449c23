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
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.display import AMPLITUDE_UNITS, DisplayUnits

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.analysis import Campbell, ModeShape
    from rotorbeam.model import Bearing, Rotor
    from rotorbeam.results import ShaftResponse, StressDistribution

__all__ = [
    "critical_speed_map_figure",
    "level1_figure",
    "STYLE",
    "FORMATS",
    "aligned_shape",
    "branch_labels",
    "plain_number",
    "curve_colors",
    "rotor_figure",
    "campbell_figure",
    "bode_figure",
    "response_db_figure",
    "polar_figure",
    "unwrapped_phase",
    "orbit_figure",
    "stability_figure",
    "bearing_coefficients_figure",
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
#: Lighter companions of :data:`COLORS` (matplotlib's tab20), for more curves than 10.
LIGHT_COLORS = (
    "#aec7e8",
    "#ff9896",
    "#98df8a",
    "#c5b0d5",
    "#ffbb78",
    "#c49c94",
    "#f7b6d2",
    "#9edae5",
    "#c7c7c7",
    "#dbdb8d",
)


def curve_colors(count: int) -> list[str]:
    """``count`` distinct colours for the curves of one plot: :data:`COLORS`, then
    their lighter companions, then hues spaced evenly around the colour wheel."""
    palette = list(COLORS) + list(LIGHT_COLORS)
    if count <= len(palette):
        return palette[:count]
    import colorsys

    return [
        "#{:02x}{:02x}{:02x}".format(
            *(round(255 * c) for c in colorsys.hsv_to_rgb(k / count, 0.75, 0.8))
        )
        for k in range(count)
    ]


FORWARD = dict(color="#1f77b4", linestyle="-")
BACKWARD = dict(color="#d62728", linestyle="--")
MIXED_MODE = dict(color="#9467bd", linestyle=":")
SHAFT = "#b8c4d0"
DISK = "#5a6b7d"
BEARING = "#2ca02c"
BAND = dict(color="#f0c040", alpha=0.18, linewidth=0)
#: The forward and backward circular components of an elliptic orbit in the Bode plot.
SPLIT = {
    "forward": dict(linewidth=0.7, linestyle="-."),
    "backward": dict(linewidth=0.7, linestyle=":"),
}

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


#: How a length unit of :mod:`rotorbeam.display` is written on an axis.
LENGTH_LABELS = {"m": "m", "mm": "mm", "um": "µm", "mil": "mil"}


@dataclass(frozen=True)
class _Shown:
    """What the axes of one figure show: SI values in, values in the display units out.

    ``units`` None is the figures' own units (speeds in rad/s, amplitudes in m, phases
    in deg, lengths in µm, mm or nm by their size), the default of every function;
    a :class:`~rotorbeam.display.DisplayUnits` gives speeds and frequencies in its speed
    unit, amplitudes in its amplitude unit as 0-peak or peak-to-peak, phases in its
    phase unit. Lengths (orbit coordinates, deflections) are coordinates, not
    amplitudes: in the amplitude unit without the peak-to-peak factor, or, with m, in
    µm, mm or nm by their size (as the report's interactive figures show them).
    Positions along the shaft stay in m and stresses in MPa.
    """

    units: DisplayUnits | None = None

    @property
    def chosen(self) -> DisplayUnits:
        return DisplayUnits() if self.units is None else self.units

    def speed(self, values: object) -> np.ndarray:
        """Speeds or frequencies, rad/s, in the speed unit."""
        return self.chosen.speed_value(values)

    def speed_label(self, name: str) -> str:
        return self.chosen.speed_label(name)

    def speed_text(self, value: float, digits: int = 6) -> str:
        """``440.297 rad/s``: a speed, rad/s, with its unit."""
        return f"{float(self.speed(value)):.{digits}g} {self.chosen.speed}"

    @property
    def rpm_axis(self) -> bool:
        """A second speed axis in rpm beside rad/s (as the tables' rpm column)."""
        return self.chosen.speed == "rad/s"

    def amplitude(self, values: object) -> np.ndarray:
        """0-peak amplitudes, m, in the amplitude unit and measure."""
        if self.units is None:
            return np.asarray(values, dtype=float)
        return self.units.amplitude_value(values)

    def amplitude_label(self, name: str) -> str:
        return f"{name} [m]" if self.units is None else self.units.amplitude_label(name)

    def length(self, values: object) -> tuple[float, str]:
        """Scale (per m) and unit of lengths of the size of ``values``, m."""
        if self.units is None or self.units.amplitude == "m":
            return _micro(np.asarray(values, dtype=float))
        return 1.0 / AMPLITUDE_UNITS[self.units.amplitude], LENGTH_LABELS[self.units.amplitude]

    def peak_scale(self, values: object) -> tuple[float, str]:
        """Scale (per m, 0-peak) and unit of amplitudes on a linear axis sized to
        ``values`` (a polar plot's radius): the length unit, times 2 for peak-to-peak."""
        scale, unit = self.length(np.asarray(values, dtype=float) * self._measure)
        return scale * self._measure, unit if self.units is None else f"{unit} {self.units.measure}"

    @property
    def _measure(self) -> float:
        return 2.0 if self.units is not None and self.units.measure == "pk-pk" else 1.0

    def phase(self, degrees: np.ndarray) -> np.ndarray:
        """Phases in degrees, in the phase unit."""
        return degrees if self.chosen.phase == "deg" else np.radians(degrees)

    def phase_label(self, name: str) -> str:
        return self.chosen.phase_label(name)

    def operating_range(self, span: tuple[float, float] | None) -> tuple[float, float] | None:
        return None if span is None else (float(self.speed(span[0])), float(self.speed(span[1])))


def _rpm_axis(ax: Axes, shown: _Shown | None = None) -> None:
    """A second speed axis in rpm along the top (when the speeds are in rad/s)."""
    if shown is not None and not shown.rpm_axis:
        return
    top = ax.secondary_xaxis("top", functions=(lambda s: s / RPM, lambda n: n * RPM))
    top.set_xlabel("spin speed [rpm]")


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _log_scale(ax: Axes, which: str) -> None:
    """A log scale whose decades read ``10⁻⁶`` in plain text (superscript digits).

    matplotlib's default labels (``$10^{-6}$``) go through mathtext, a parser run for
    each label at each draw: the labels read the same and cost a tenth as much.
    """
    from matplotlib.ticker import LogFormatter

    class Decades(LogFormatter):
        def __call__(self, x, pos=None):
            text = super().__call__(x, pos)
            exponent = round(math.log10(x)) if text and x > 0 else None
            if exponent is not None and math.isclose(x, 10.0**exponent, rel_tol=1e-9):
                return "10" + str(exponent).translate(_SUPERSCRIPTS)
            return text

    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis.set_major_formatter(Decades(base=10.0))
    axis.set_minor_formatter(Decades(base=10.0, labelOnlyBase=False))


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
    bearing_foot = []  # the lowest point of each support's drawing (its pedestal's)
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
        foot = apex - size
        if bearing.pedestal is not None:
            # The pedestal: a mass (block) under the bearing on a spring to ground.
            block = 0.45 * size
            ax.add_patch(
                Rectangle(
                    (bearing.x - 0.45 * size, foot - block),
                    0.9 * size,
                    block,
                    facecolor="0.75",
                    edgecolor="0.15",
                    linewidth=0.6,
                    zorder=6,
                )
            )
            top, spring = foot - block, 0.8 * size
            zig = np.linspace(top, top - spring, 9)
            offsets = 0.18 * size * np.array([0, 1, -1, 1, -1, 1, -1, 1, 0])
            ax.plot(bearing.x + offsets, zig, color="0.15", linewidth=0.7, zorder=6)
            foot = top - spring
            ax.plot(
                [bearing.x - 0.45 * size, bearing.x + 0.45 * size],
                [foot] * 2,
                color="0.15",
                linewidth=1.0,
                zorder=6,
            )
            for h in np.linspace(-0.4, 0.4, 5) * size:  # hatching of the ground
                ax.plot(
                    [bearing.x + h, bearing.x + h - 0.12 * size],
                    [foot, foot - 0.12 * size],
                    color="0.15",
                    linewidth=0.5,
                    zorder=6,
                )
            foot -= 0.12 * size
        bearing_foot.append(foot)
        ax.annotate(
            f"B{n}",
            (bearing.x, foot),
            xytext=(0, -2),
            textcoords="offset points",
            ha="center",
            va="top",
            fontsize=7.5,
        )
    bottom = min([-radius] + [b - support for b in bearing_apex] + bearing_foot)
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
                str(j + 1),  # stations numbered from 1, as in the tables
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
    """Names of Campbell branches: ``F1, F2, ..., B1, ..., M1, ..., P1, ...`` by
    direction (forward, backward, mixed, planar) and order."""
    counts: dict[str, int] = {}
    labels = []
    for d in directions:
        counts[d] = counts.get(d, 0) + 1
        labels.append(f"{d[0].upper()}{counts[d]}")
    return labels


#: Line style of a whirl direction in the Campbell and stability plots.
WHIRL_STYLES = {"forward": "-", "backward": "--", "mixed": ":", "planar": "-."}
UNSTABLE = dict(
    color="#d62728",
    marker="o",
    markersize=3.5,
    markeredgecolor="#7a1010",
    markeredgewidth=0.4,
    linestyle="none",
    zorder=7,
)


def branch_runs(whirl: np.ndarray, directions: Sequence[str]):
    """Runs of equal direction along each branch: ``(branch, direction, slice)``.

    A run ends on the first speed of the next one, so the line stays unbroken.
    ``whirl`` is ``Campbell.whirl`` (or None: each branch's own direction)."""
    for b, first in enumerate(directions):
        if whirl is None:
            yield b, first, slice(None)
            continue
        names = [str(w) or first for w in whirl[:, b]]
        start = 0
        for k in range(1, len(names) + 1):
            if k == len(names) or names[k] != names[start]:
                yield b, names[start], slice(start, min(k + 1, len(names)))
                start = k


#: Branch colours: the palette without its red, which marks unstable points.
BRANCH_COLORS = tuple(c for c in COLORS if c != UNSTABLE["color"])


def branch_colors(directions: Sequence[str]) -> list[str]:
    """One colour per branch, by its order within its direction."""
    labels = branch_labels(directions)
    return [BRANCH_COLORS[(int(label[1:]) - 1) % len(BRANCH_COLORS)] for label in labels]


MIXED = dict(marker="D", markersize=3.0, markerfacecolor="white", linestyle="none", zorder=6)


def _mixed_points(
    ax: Axes, diagram: Campbell, speed: np.ndarray, values: np.ndarray, colors: Sequence[str]
) -> None:
    """Open diamonds where a branch is mixed (its orbits change direction along the shaft)."""
    if diagram.whirl is None:
        return
    for b in range(values.shape[1]):
        mixed = diagram.whirl[:, b] == "mixed"
        if mixed.any():
            ax.plot(speed[mixed], values[mixed, b], color=colors[b], **MIXED)


def _whirl_legend(ax: Axes, present: set[str]) -> None:
    """Legend entries of the line styles (black) for the directions drawn."""
    for name in ("forward", "backward", "mixed", "planar"):
        if name in present:
            extra = MIXED if name == "mixed" else {}
            ax.plot(
                [],
                [],
                WHIRL_STYLES[name],
                color="k",
                linewidth=0.9,
                label=f"{name} whirl",
                **{k: v for k, v in extra.items() if k != "linestyle"},
            )


def _unstable_points(ax: Axes, speed: np.ndarray, values: np.ndarray, unstable: np.ndarray):
    """Red dots where a branch is unstable; returns whether there were any."""
    if not unstable.any():
        return False
    rows, columns = np.nonzero(unstable)
    ax.plot(speed[rows], values[rows, columns], **UNSTABLE)
    return True


def plain_number(value: float, digits: int = 4) -> str:
    """A label's number without an exponent where people write none: ``10690`` (not
    ``1.069e+04``), ``440.3``, ``0.0123``."""
    if 1e-3 <= abs(value) < 1e7:
        return f"{value:.0f}" if abs(value) >= 10 ** (digits - 1) else f"{value:.{digits}g}"
    return f"{value:.{digits}g}"


@_styled
def campbell_figure(
    diagram: Campbell,
    *,
    operating_range: tuple[float, float] | None = None,
    log_dec: bool | None = None,
    units: DisplayUnits | None = None,
) -> Figure:
    """Campbell diagram: whirl frequency of each branch over spin speed, the 1X line
    and the critical speeds (its crossings); below it the log decrements.

    Each branch keeps its colour; its line style gives its whirl direction at every
    speed (``Campbell.whirl``: solid forward, dashed backward, dotted mixed), and red
    dots mark the speeds where it is unstable (negative log decrement).

    Parameters
    ----------
    diagram : Campbell
        From :func:`rotorbeam.campbell`.
    operating_range : (float, float), optional
        Shaded, rad/s.
    log_dec : bool, optional
        Draw the log decrement panel (default: when any branch is damped).
    units : DisplayUnits, optional
        The units the axes show (:mod:`rotorbeam.display`: speeds and frequencies in
        rad/s, rpm or Hz, amplitudes in m, mm, um or mil as 0-peak or peak-to-peak,
        phases in deg or rad); default: rad/s, m and deg with rpm along the top.
    """
    shown = _Shown(units)
    speed = shown.speed(diagram.speed)
    frequency = shown.speed(diagram.frequency)
    operating_range = shown.operating_range(operating_range)
    decrement = diagram.log_dec
    unstable = diagram.unstable
    if log_dec is None:
        log_dec = bool(np.nanmax(np.abs(decrement), initial=0.0) > 1e-9)
    figure = _figure(5.6 if log_dec else 3.8)
    if log_dec:
        ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    else:
        ax, bx = figure.subplots(), None
    labels = branch_labels(diagram.direction)
    colors = branch_colors(diagram.direction)
    present: set[str] = set()
    labelled: set[int] = set()
    for b, name, part in branch_runs(diagram.whirl, diagram.direction):
        present.add(name)
        style = WHIRL_STYLES.get(name, "-")
        label = labels[b] if b not in labelled else None
        labelled.add(b)
        gid = f"branch {b} {name}"
        ax.plot(speed[part], frequency[part, b], style, color=colors[b], label=label, gid=gid)
        if bx is not None:
            bx.plot(speed[part], decrement[part, b], style, color=colors[b], gid=gid)
    _mixed_points(ax, diagram, speed, frequency, colors)
    if bx is not None:
        _mixed_points(bx, diagram, speed, decrement, colors)
    top = float(np.nanmax(frequency, initial=speed[-1]))
    top = min(top, 1.6 * speed[-1]) * 1.05
    ax.plot([0, speed[-1]], [0, speed[-1]], color="k", linewidth=0.9, label="1X (synchronous)")
    for crossing in diagram.crossings:
        marker = "o" if crossing.direction == "forward" else "s"
        at = float(shown.speed(crossing.speed))
        ax.plot(at, at, marker, markerfacecolor="white", markeredgecolor="k", zorder=5)
        forward = crossing.direction == "forward"
        ax.annotate(
            plain_number(at),
            (at, at),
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
    if len(present) > 1 or "forward" not in present:
        _whirl_legend(ax, present)
    if _unstable_points(ax, speed, frequency, unstable):
        ax.plot([], [], label="unstable (log dec < 0)", **UNSTABLE)
    _band(ax, operating_range)
    ax.set_xlim(speed[0], speed[-1])
    ax.set_ylim(0, top)
    ax.set_ylabel(shown.speed_label("whirl frequency ω"))
    figure.suptitle(
        "Campbell diagram (line style: whirl direction at each speed; red dots: unstable)"
        if unstable.any() or "mixed" in present
        else "Campbell diagram (F forward, solid; B backward, dashed)",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _rpm_axis(ax, shown)
    last = bx if bx is not None else ax
    if bx is not None:
        _band(bx, operating_range, label=False)
        _unstable_points(bx, speed, decrement, unstable)
        bx.set_ylabel("log decrement [-]")
        bx.axhline(0.0, color="k", linewidth=0.6)
    last.set_xlabel(shown.speed_label("spin speed Ω"))
    return figure


#: API 684's minimum logarithmic decrement of a mode (its stability level I).
API_MINIMUM_LOG_DEC = 0.1


@_styled
def stability_figure(
    diagram: Campbell,
    *,
    operating_range: tuple[float, float] | None = None,
    minimum: float = API_MINIMUM_LOG_DEC,
    units: DisplayUnits | None = None,
) -> Figure:
    """Stability: the logarithmic decrement of each Campbell branch over spin speed.

    Horizontal lines at 0 (below it a branch grows: unstable) and at ``minimum``
    (API 684's 0.1); unstable points are red dots over a red band below 0. Branch
    colours and line styles as in :func:`campbell_figure`.

    Parameters
    ----------
    diagram : Campbell
        From :func:`rotorbeam.campbell`.
    operating_range : (float, float), optional
        Shaded, rad/s.
    minimum : float
        The smallest acceptable log decrement drawn.
    units : DisplayUnits, optional
        The units the axes show (:mod:`rotorbeam.display`: speeds and frequencies in
        rad/s, rpm or Hz, amplitudes in m, mm, um or mil as 0-peak or peak-to-peak,
        phases in deg or rad); default: rad/s, m and deg with rpm along the top.
    """
    shown = _Shown(units)
    speed = shown.speed(diagram.speed)
    operating_range = shown.operating_range(operating_range)
    decrement = diagram.log_dec
    unstable = diagram.unstable
    figure = _figure(3.6)
    ax = figure.subplots()
    labels = branch_labels(diagram.direction)
    colors = branch_colors(diagram.direction)
    present: set[str] = set()
    labelled: set[int] = set()
    for b, name, part in branch_runs(diagram.whirl, diagram.direction):
        present.add(name)
        label = labels[b] if b not in labelled else None
        labelled.add(b)
        ax.plot(
            speed[part],
            decrement[part, b],
            WHIRL_STYLES.get(name, "-"),
            color=colors[b],
            label=label,
            gid=f"branch {b} {name}",
        )
    _mixed_points(ax, diagram, speed, decrement, colors)
    finite = decrement[np.isfinite(decrement)]
    low = min(0.0, float(finite.min())) if finite.size else 0.0
    high = max(minimum, float(finite.max())) if finite.size else minimum
    pad = 0.08 * (high - low)
    ax.axhline(0.0, color="k", linewidth=0.9, label="0: unstable below")
    ax.axhline(
        minimum,
        color="0.3",
        linewidth=1.0,
        linestyle="-.",
        label=f"{minimum:g}: API 684 minimum",
    )
    ax.axhspan(low - pad, 0.0, color="#d62728", alpha=0.08, linewidth=0)
    if len(present) > 1 or "forward" not in present:
        _whirl_legend(ax, present)
    if _unstable_points(ax, speed, decrement, unstable):
        ax.plot([], [], label="unstable (log dec < 0)", **UNSTABLE)
    _band(ax, operating_range)
    ax.set_xlim(speed[0], speed[-1])
    ax.set_ylim(low - pad, high + pad)
    ax.set_ylabel("log decrement δ [-]")
    ax.set_xlabel(shown.speed_label("spin speed Ω"))
    count = int(unstable.any(axis=0).sum())
    verdict = f"{count} branch(es) unstable" if count else "no branch unstable"
    figure.suptitle(
        f"stability: log decrement of each branch over spin speed ({verdict})",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _rpm_axis(ax, shown)
    return figure


# --- unbalance response -------------------------------------------------------


#: Below this fraction of the largest amplitude of a sweep a phase is round-off, not a
#: phase (a rigid support's |W| ~ 1e-22 m): :func:`unwrapped_phase` leaves it out.
PHASE_FLOOR = 1e-10


def unwrapped_phase(
    phase: np.ndarray, amplitude: np.ndarray | None = None, *, floor: float = PHASE_FLOOR
) -> np.ndarray:
    """The phase of a sweep in degrees, unwrapped along the speed axis (axis 0).

    ``np.unwrap`` adds to each phase the multiple of 2 pi that makes its step from the
    previous speed at most pi, then the result is converted to degrees: the curve has
    no jumps of 360 deg at +-180 deg (its steps are the sweep's own, which the report's
    dense clusters keep small through each resonance: docs/figures.md), it
    starts at the first speed's wrapped phase and equals the wrapped phase modulo 360.

    Parameters
    ----------
    phase : ndarray
        Wrapped phase, rad, shape (N,) or (N, P), speeds along axis 0 (e.g.
        :attr:`ShaftResponse.phase`).
    amplitude : ndarray, optional
        The amplitudes of the same points, m. Where an amplitude is below ``floor``
        times the largest finite one, or not finite, the phase is undefined (round-off)
        and NaN; the unwrapping steps over it.
    floor : float
        Relative amplitude below which a phase is undefined.

    Returns
    -------
    ndarray
        Unwrapped phase, deg, the shape of ``phase``; NaN where it is undefined.
    """
    phase = np.asarray(phase, dtype=float)
    shape = phase.shape
    values = phase.reshape(shape[0], -1) if phase.ndim else phase.reshape(1, 1)
    defined = np.isfinite(values)
    if amplitude is not None:
        size = np.abs(np.asarray(amplitude, dtype=float)).reshape(values.shape)
        finite = np.isfinite(size)
        top = float(size[finite].max(initial=0.0))
        defined &= finite & (size > floor * top)
    # Each undefined point takes the last defined phase before it (0 before the first),
    # so that unwrapping steps over it.
    rows = np.where(defined, np.arange(values.shape[0])[:, None], 0)
    np.maximum.accumulate(rows, axis=0, out=rows)
    filled = np.take_along_axis(values, rows, axis=0)
    filled[~np.take_along_axis(defined, rows, axis=0)] = 0.0
    unwrapped = np.degrees(np.unwrap(filled, axis=0))
    unwrapped[~defined] = np.nan
    return unwrapped.reshape(shape)


def _phase_ticks(ax: Axes, degrees: np.ndarray, per_degree: float = 1.0) -> None:
    """Phase ticks at multiples of 90 deg (180 or 360 when the range is wide); the axis
    is in units of ``1 / per_degree`` deg (``pi / 180`` per degree: radians)."""
    from matplotlib.ticker import MultipleLocator

    finite = degrees[np.isfinite(degrees)]
    span = float(finite.max() - finite.min()) if finite.size else 0.0
    step = 90.0 if span <= 540.0 else (180.0 if span <= 1080.0 else 360.0)
    ax.yaxis.set_major_locator(MultipleLocator(step * per_degree))


def _peak_markers(ax, peaks, color, shown: _Shown, amplitude: bool = True):
    """Mark peaks ``(speed, value)``, SI (``value`` an amplitude, m, or, with
    ``amplitude`` False, drawn as it is)."""
    good = [p for p in peaks if np.isfinite(p[0]) and np.isfinite(p[1])]
    if good:
        xs = shown.speed([p[0] for p in good])
        ys = [p[1] for p in good]
        ys = shown.amplitude(ys) if amplitude else ys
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
    units: DisplayUnits | None = None,
) -> Figure:
    """Bode plot: amplitude (m, log scale) and phase (deg, unwrapped along the speed axis:
    :func:`unwrapped_phase`) over spin speed.

    The amplitude is the orbit's semi-major axis :attr:`ShaftResponse.major`
    (``|W|`` for isotropic supports). When the response has a backward component
    (anisotropic supports) its forward and backward circular components ``|A|``
    (dash-dotted) and ``|B|`` (dotted) are drawn as thinner lines of the same colour,
    and the phase is that of ``A``.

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
    title : str
        The figure's title (default: what it shows).
    units : DisplayUnits, optional
        The units the axes show (:mod:`rotorbeam.display`: speeds and frequencies in
        rad/s, rpm or Hz, amplitudes in m, mm, um or mil as 0-peak or peak-to-peak,
        phases in deg or rad); default: rad/s, m and deg with rpm along the top.
    """
    shown = _Shown(units)
    columns = list(range(response.x.size)) if columns is None else list(columns)
    figure = _figure(5.0)
    ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[1.6, 1])
    speed = shown.speed(response.speed)
    split = bool(np.any(response.W_backward[:, columns] != 0))
    degrees = unwrapped_phase(response.phase, response.major)[:, columns]
    phase = shown.phase(degrees)
    major = shown.amplitude(response.major)
    colors = curve_colors(len(columns))  # distinct, however many curves
    for n, column in enumerate(columns):
        color = colors[n]
        ax.plot(speed, major[:, column], color=color, label=labels[n])
        if split:
            forward = shown.amplitude(response.forward_amplitude[:, column])
            backward = shown.amplitude(response.backward_amplitude[:, column])
            ax.plot(speed, forward, color=color, **SPLIT["forward"])
            ax.plot(speed, backward, color=color, **SPLIT["backward"])
        bx.plot(speed, phase[:, n], color=color, linewidth=0.9)
        if peaks is not None:
            _peak_markers(ax, peaks[n], color, shown)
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
    if split:
        both = "|A| + |B|" if shown.chosen.measure == "0-pk" else "2 (|A| + |B|)"
        ax.plot([], [], color="0.3", label=f"{shown.chosen.major_name} {both}")
        ax.plot([], [], color="0.3", label="forward component |A|", **SPLIT["forward"])
        ax.plot([], [], color="0.3", label="backward component |B|", **SPLIT["backward"])
    for axes in (ax, bx):
        _critical_lines(axes, shown.speed(np.asarray(critical_speeds, dtype=float)))
        _band(axes, shown.operating_range(operating_range), label=axes is ax)
    _log_scale(ax, "y")
    positive = major[:, columns]
    positive = positive[positive > 0]
    if positive.size:
        ax.set_ylim(max(positive.min(), positive.max() * 1e-6) / 2, positive.max() * 3)
    ax.set_ylabel(shown.amplitude_label(shown.chosen.major_name if split else "amplitude |W|"))
    default = (
        "unbalance response (semi-major axis of the orbits)"
        if split
        else ("unbalance response (forward whirl)")
    )
    figure.suptitle(title or default, x=0.01, ha="left", fontsize=9.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _rpm_axis(ax, shown)
    _phase_ticks(bx, degrees, float(shown.phase(np.ones(1))[0]))
    bx.set_ylabel(shown.phase_label("phase of A" if split else "phase of W"))
    bx.set_xlabel(shown.speed_label("spin speed Ω"))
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
    units: DisplayUnits | None = None,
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
    units : DisplayUnits, optional
        The units the axes show (:mod:`rotorbeam.display`: speeds and frequencies in
        rad/s, rpm or Hz, amplitudes in m, mm, um or mil as 0-peak or peak-to-peak,
        phases in deg or rad); default: rad/s, m and deg with rpm along the top.
    """
    shown = _Shown(units)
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
            ax.plot(shown.speed(response.speed), np.maximum(db, floor - 10), label=name, **style)
            if peaks is not None:
                top = np.nanmax(response.amplitude[:, p])
                marks = [
                    (s, 20 * np.log10(a / top))
                    for s, a in peaks[p].get(name, ())
                    if np.isfinite(a) and a > 0 and top > 0
                ]
                _peak_markers(ax, marks, style["color"], shown, amplitude=False)
        _band(ax, shown.operating_range(operating_range), label=False)
        ax.set_ylim(floor, 5)
        ax.set_title(labels[p], loc="left")
        ax.set_ylabel("amplitude [dB]")
    for ax in axes[-2:]:
        ax.set_xlabel(shown.speed_label("spin speed Ω"))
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
    units: DisplayUnits | None = None,
) -> Figure:
    """Polar plot of the response: ``W`` in the complex plane over the speed range,
    one panel per position, peaks marked.

    The radius is the amplitude ``|W|``: in µm, mm or nm by its size (default), or in
    the amplitude unit and measure of ``units`` (with m: µm, mm or nm, 0-peak or
    peak-to-peak); the angle is the phase ``arg W``.
    """
    from matplotlib.ticker import MaxNLocator

    shown = _Shown(units)
    count = response.x.size
    rows, _ = _grid(count, 3)
    figure = _figure(2.5 * rows + 0.4)
    axes = _subplots(figure, count, 3, subplot_kw={"projection": "polar"})
    colors = curve_colors(count)
    for p, ax in enumerate(axes):
        scale, unit = shown.peak_scale(response.amplitude[:, p])
        color = colors[p]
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


# --- orbits ------------------------------------------------------------------------


#: Points of a drawn orbit over one revolution (the first, at t = 0, repeated at the end).
ORBIT_POINTS = 96
#: Where the arrow of the direction of motion starts and ends, fraction of a revolution.
ORBIT_ARROW = (0.06, 0.11)
WHIRL_COLORS = {1: FORWARD["color"], -1: BACKWARD["color"], 0: "0.35"}
#: An orbit whose semi-axes differ by less than this (relative) is a circle.
CIRCLE = 1e-6
WHIRL_NAMES = {1: "forward", -1: "backward", 0: "straight line"}


def _orbit_points(y: complex, z: complex, turns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``w_y(t) = Re(Y exp(j Omega t))``, ``w_z(t) = Re(Z exp(j Omega t))`` at ``Omega t =
    2 pi turns``."""
    phase = np.exp(2j * np.pi * turns)
    return (y * phase).real, (z * phase).real


@_styled
def orbit_figure(
    responses: Sequence[ShaftResponse],
    titles: Sequence[str],
    positions: Sequence[tuple[str, float]],
    *,
    rows: Sequence[int] | None = None,
    units: DisplayUnits | None = None,
) -> Figure:
    """Orbits of the shaft's centre at some positions and spin speeds, small multiples.

    Each panel is the ellipse ``(w_y(t), w_z(t))`` of one position at one speed, in
    µm, on equal axes (each panel its own scale): ``w_y = Re(Y exp(j Omega t))``,
    ``w_z = Re(Z exp(j Omega t))`` from :attr:`ShaftResponse.y` and
    :attr:`ShaftResponse.z`. A dot marks the position at ``t = 0`` and an arrow the
    direction of motion a little later; the dashed line is the major axis
    (:attr:`ShaftResponse.major_angle`; none for a circle). Colour: forward whirl blue, backward red
    (:attr:`ShaftResponse.whirl`). For isotropic supports the orbits are circles.

    The orbit line of a panel holds :data:`ORBIT_POINTS` + 1 points evenly spaced over
    one revolution from ``t = 0`` (the first repeated at the end).

    Parameters
    ----------
    responses : sequence of ShaftResponse
        One per speed (one row of panels each): from :func:`rotorbeam.shaft_response`
        or :func:`rotorbeam.unbalance_response`, holding the positions.
    titles : sequence of str
        One per response (the speed it is at).
    positions : sequence of (str, float)
        Label and axial position (m) of each panel of a row; a position at a station
        is read on its right side (the deflection is continuous).
    rows : sequence of int, optional
        The speed (row) of each response drawn (default: the first of each).
    units : DisplayUnits, optional
        The orbits' coordinates are lengths: in µm by default (and with the amplitude
        unit m), otherwise in the amplitude unit of ``units`` (mm, um or mil), without
        the peak-to-peak factor.
    """
    from matplotlib.figure import Figure
    from matplotlib.ticker import FixedLocator, MaxNLocator

    count = len(positions)
    columns = count if count <= 6 else math.ceil(count / math.ceil(count / 6))
    rows_each = math.ceil(count / columns)
    # A fixed layout (inches): the constrained layout engine would take longer than
    # drawing the panels. Each cell holds a square panel, its two-line title above,
    # its tick labels and axis labels.
    cell = WIDTH / columns
    header, top, bottom = 0.24, 0.34, 0.34
    left, right, above, below = 0.52, 0.04, 0.3, 0.34
    side = min(cell - left - right, cell - above - below + 0.1)
    block = header + rows_each * (side + above + below)
    height = top + len(responses) * block + bottom
    figure = Figure(figsize=(WIDTH, height))
    turns = np.arange(ORBIT_POINTS + 1) / ORBIT_POINTS
    scale, unit = _Shown(units).length(1e-6)  # µm unless a length unit is chosen
    chosen = units is not None and units.amplitude != "m"
    present: set[int] = set()
    axes_drawn = False
    rows = [0] * len(responses) if rows is None else list(rows)
    for r, (response, title, row) in enumerate(zip(responses, titles, rows, strict=True)):
        y0 = height - top - r * block
        figure.text(0.01, (y0 - header / 2) / height, title, fontsize=8.5, va="center")
        for n, (label, x) in enumerate(positions):
            row_in, column = divmod(n, columns)
            ax = figure.add_axes(
                (
                    (column * cell + left) / WIDTH,
                    (y0 - header - (row_in + 1) * (side + above + below) + below) / height,
                    side / WIDTH,
                    side / height,
                )
            )
            p = response.index(x)
            Y, Z = response.y[row, p] * scale, response.z[row, p] * scale
            major = float(response.major[row, p]) * scale
            minor = float(response.minor[row, p]) * scale
            whirl = int(response.whirl[row, p])
            present.add(whirl)
            color = WHIRL_COLORS[whirl]
            wy, wz = _orbit_points(Y, Z, turns)
            ax.plot(wy, wz, color=color, linewidth=1.0, gid="orbit")
            if minor < (1 - CIRCLE) * major:  # a circle has no major axis
                angle = float(response.major_angle[row, p])
                ends = np.array([-1.0, 1.0]) * major
                ax.plot(
                    ends * math.cos(angle),
                    ends * math.sin(angle),
                    color="0.45",
                    linewidth=0.6,
                    linestyle="--",
                    gid="major axis",
                )
                axes_drawn = True
            ax.plot(wy[:1], wz[:1], "o", color=color, markersize=3.5, gid="t = 0")
            if major > 0:
                ay, az = _orbit_points(Y, Z, np.array(ORBIT_ARROW))
                ax.annotate(
                    "",
                    xy=(ay[1], az[1]),
                    xytext=(ay[0], az[0]),
                    arrowprops=dict(
                        arrowstyle="-|>",
                        color=color,
                        linewidth=1.0,
                        mutation_scale=9,
                        shrinkA=0,
                        shrinkB=0,
                    ),
                )
            reach = 1.2 * major if major > 0 else 1.0
            ax.set_xlim(-reach, reach)
            ax.set_ylim(-reach, reach)
            ax.set_aspect("equal", adjustable="box")
            # The ticks a symmetric locator puts in view, fixed: a locator's ticks
            # beyond the view are made (and measured) at every draw, never drawn.
            ticks = MaxNLocator(3, symmetric=True).tick_values(-reach, reach)
            ticks = ticks[np.abs(ticks) <= reach * (1 + 1e-9)]
            ax.xaxis.set_major_locator(FixedLocator(ticks))
            ax.yaxis.set_major_locator(FixedLocator(ticks))
            ax.tick_params(labelsize=6.5, pad=1.5)
            ax.set_title(
                f"{label}\n{_axes_text(major, minor, unit, chosen=chosen)}",
                loc="left",
                fontsize=7,
                linespacing=1.1,
            )
            ax.set_xlabel(f"w_y [{unit}]", fontsize=7, labelpad=1)
            ax.set_ylabel(f"w_z [{unit}]", fontsize=7, labelpad=0)
    handles = [
        _proxy(color=WHIRL_COLORS[w], label=f"{WHIRL_NAMES[w]} whirl")
        for w in (1, -1, 0)
        if w in present
    ]
    handles += [
        _proxy(color="k", marker="o", linestyle="none", markersize=3.5, label="t = 0"),
        _proxy(
            color="k",
            marker=r"$\rightarrow$",
            linestyle="none",
            markersize=8,
            label="direction of motion",
        ),
    ]
    if axes_drawn:
        handles.append(_proxy(color="0.45", linestyle="--", linewidth=0.6, label="major axis"))
    figure.legend(
        handles=handles,
        loc="lower center",
        bbox_to_anchor=(0.5, 0.0),
        ncols=len(handles),
        borderaxespad=0.2,
    )
    figure.text(
        0.01,
        1 - 0.5 * top / height,
        f"orbits of the shaft's centre in {unit} (semi-major × semi-minor axis under each "
        "position; each panel its own scale)",
        fontsize=9.5,
        va="center",
    )
    return figure


def _axes_text(major: float, minor: float, unit: str = "µm", *, chosen: bool = False) -> str:
    """``"82.2 × 78.6 µm"``: two lengths given in µm, in the unit of the larger (µm, mm or
    nm); given in another ``unit``, or in a ``chosen`` one, in it."""
    if unit != "µm" or chosen:
        return f"{major:.3g} × {minor:.3g} {unit}"
    if major >= 1000:
        return f"{major / 1000:.3g} × {minor / 1000:.3g} mm"
    if major >= 1 or major == 0:
        return f"{major:.3g} × {minor:.3g} µm"
    return f"{major * 1000:.3g} × {minor * 1000:.3g} nm"


def _proxy(**style):
    from matplotlib.lines import Line2D

    return Line2D([], [], **style)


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
    *,
    units: DisplayUnits | None = None,
) -> Figure:
    """The deflection along the shaft at some spin speeds (the paper's Figs. 8-11):
    ``|W|`` and its components ``w_y = Re W``, ``w_z = Im W``.

    Deflections are lengths: in µm, mm or nm by their size (default, and with the
    amplitude unit m), otherwise in the amplitude unit of ``units`` (a
    :class:`~rotorbeam.display.DisplayUnits`), without the peak-to-peak factor.
    """
    shown = _Shown(units)
    count = len(responses)
    rows, _ = _grid(count)
    figure = _figure(2.2 * rows + 0.5)
    axes = _subplots(figure, count)
    for ax, response, title in zip(axes, responses, titles, strict=True):
        W = response.W[0]
        scale, unit = shown.length(np.abs(W))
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


def aligned_shape(W: np.ndarray) -> np.ndarray:
    """A mode shape turned so that its largest point is real and positive:
    ``W exp(-j phase(W_max))``. Its real part then draws the shape (a backward mode's
    ``Re W`` may be near 0 everywhere without the turn, and look flat)."""
    W = np.asarray(W, dtype=complex)
    if W.size == 0:
        return W
    k = int(np.argmax(np.abs(W)))
    top = W[k]
    return W if top == 0 else W * (abs(top) / top)


@_styled
def mode_shapes_figure(
    modes: Sequence[ModeShape], rotor: Rotor, *, units: DisplayUnits | None = None
) -> Figure:
    """Whirling mode shapes (the paper's Figs. 14-15): forward and backward mode ``k``
    in one panel, each turned so that its largest point is real
    (:func:`aligned_shape`), largest ``|W|`` = 1: the real part as the line, ``|W|``
    (the orbit's size along the shaft) as a thin line of the same colour; each mode's
    speed in the legend, in rad/s or the speed unit of ``units`` (a
    :class:`~rotorbeam.display.DisplayUnits`)."""
    shown = _Shown(units)
    orders: dict[int, dict[str, ModeShape]] = {}
    counts: dict[str, int] = {}
    for mode in modes:
        # (Anisotropic supports: a mixed or planar mode takes the forward slot.)
        name = mode.direction if mode.direction == "backward" else "forward"
        counts[name] = counts.get(name, 0) + 1
        orders.setdefault(counts[name], {})[name] = mode
    count = len(orders)
    rows, _ = _grid(count)
    figure = _figure(2.1 * rows + 0.5)
    axes = _subplots(figure, count)
    for ax, (k, pair) in zip(axes, sorted(orders.items()), strict=True):
        parts = []
        for name, style in (("forward", FORWARD), ("backward", BACKWARD), ("mixed", MIXED_MODE)):
            mode = pair.get(name)
            if mode is None:
                continue
            label = f"{name} {shown.speed_text(mode.speed, 5)}"
            turned = aligned_shape(mode.W)
            ax.plot(mode.x, turned.real, label=label, **style)
            ax.plot(mode.x, np.abs(turned), color=style["color"], linewidth=0.6, alpha=0.6)
            parts.append(f"{name[0].upper()}{k}")
        ax.axhline(0.0, color="k", linewidth=0.5)
        _mark_items(ax, rotor)
        ax.set_ylim(-1.1, 1.1)
        ax.set_xlim(0, rotor.length)
        ax.set_title(f"mode {k} ({', '.join(parts)})", loc="left")
        ax.set_ylabel("W / max |W| [-]")
        ax.plot([], [], color="0.4", linewidth=0.6, alpha=0.6, label="|W| (thin)")
        ax.legend(loc="lower left", fontsize=7)
    for ax in axes[-2:]:
        ax.set_xlabel("axial position x [m]")
    figure.suptitle(
        "whirling mode shapes at the critical speeds (real part, turned so that the "
        "largest point is real; thin: |W|)",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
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


# --- bearings ------------------------------------------------------------------------

#: Colours of the matrix entries yy, yz, zy, zz.
ENTRY_COLORS = {"yy": "#1f77b4", "yz": "#2ca02c", "zy": "#9467bd", "zz": "#d62728"}
ENTRY_STYLES = {"yy": "-", "yz": "--", "zy": "-.", "zz": "-"}
#: (group index in Bearing.table(), letter, quantity, SI unit)
COEFFICIENT_GROUPS = (
    (0, "k", "stiffness", "N/m"),
    (1, "c", "damping", "N s/m"),
    (2, "m", "added mass", "kg"),
)


def _prefixed(values: np.ndarray, unit: str) -> tuple[float, str]:
    """Scale and unit with an SI prefix for values of this size (``1e-6, "MN/m"``)."""
    top = float(np.nanmax(np.abs(values), initial=0.0))
    for factor, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if top >= factor:
            return 1 / factor, prefix + unit
    return 1.0, unit


@_styled
def bearing_coefficients_figure(
    bearings: Sequence[Bearing],
    *,
    labels: Sequence[str] | None = None,
    speed_range: tuple[float, float] | None = None,
    points: int = 200,
    units: DisplayUnits | None = None,
) -> Figure:
    """Coefficients of speed-dependent bearings over spin speed.

    One row of panels per tabulated bearing (the others are left out): stiffness
    ``kyy, kyz, kzy, kzz`` and damping ``cyy .. czz`` (and the added mass when a
    bearing has one). The table's rows are markers, the curve between them is the
    monotone cubic (PCHIP) interpolation the analyses use
    (:func:`rotorbeam.supports.bearing_matrices`); outside the table, up to the ends
    of ``speed_range``, the end rows are held (dotted).

    Parameters
    ----------
    bearings : sequence of Bearing
    labels : sequence of str, optional
        One per bearing (default ``B1, B2, ...`` or the bearing's name).
    speed_range : (float, float), optional
        The analyses' speed range, rad/s.
    points : int
        Speeds of each curve.
    units : DisplayUnits, optional
        The spin speed axis in rad/s (default) or the speed unit of ``units``.
    """
    from rotorbeam.supports import bearing_matrices

    shown = _Shown(units)
    if labels is None:
        labels = [b.name or f"B{i}" for i, b in enumerate(bearings, start=1)]
    chosen = [(label, b) for label, b in zip(labels, bearings, strict=True) if b.tabulated]
    if not chosen:
        raise ValueError("no bearing has a coefficient table (speeds = [...])")
    groups = [
        g
        for g in COEFFICIENT_GROUPS
        if g[0] < 2 or any(np.any(b.table()[1][:, 2] != 0) for _, b in chosen)
    ]
    figure = _figure(2.3 * len(chosen) + 0.6)
    axes = figure.subplots(len(chosen), len(groups), squeeze=False, sharex=True)
    for r, (label, bearing) in enumerate(chosen):
        speeds, table = bearing.table()
        grid = np.linspace(speeds[0], speeds[-1], points)
        curves = bearing_matrices(bearing, grid, label=label)
        low, high = speeds[0], speeds[-1]
        if speed_range is not None:
            low, high = min(low, speed_range[0]), max(high, speed_range[1])
        for ax, (g, letter, quantity, unit) in zip(axes[r], groups, strict=True):
            scale, prefixed = _prefixed(table[:, g], unit)
            x, rows, ends = shown.speed(grid), shown.speed(speeds), shown.speed([low, high])
            for name, (i, j) in {"yy": (0, 0), "yz": (0, 1), "zy": (1, 0), "zz": (1, 1)}.items():
                color, style = ENTRY_COLORS[name], ENTRY_STYLES[name]
                ax.plot(x, curves[:, g, i, j] * scale, style, color=color, label=letter + name)
                ax.plot(rows, table[:, g, i, j] * scale, "o", color=color, markersize=3.5)
                if low < speeds[0]:
                    ax.plot([ends[0], rows[0]], [table[0, g, i, j] * scale] * 2, ":", color=color)
                if high > speeds[-1]:
                    ax.plot([rows[-1], ends[1]], [table[-1, g, i, j] * scale] * 2, ":", color=color)
            ax.axhline(0.0, color="k", linewidth=0.5)
            ax.set_xlim(*ends)
            ax.set_title(f"{label}: {quantity}", loc="left")
            ax.set_ylabel(f"{quantity} [{prefixed}]")
            if r == 0:
                ax.legend(loc="best", fontsize=7, ncols=2)
    for ax in axes[-1]:
        ax.set_xlabel(shown.speed_label("spin speed Ω"))
    figure.suptitle(
        "bearing coefficients over spin speed (markers: table rows; lines: PCHIP "
        "interpolation; dotted: end rows held)",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    return figure


# --- files ---------------------------------------------------------------------------


@_styled
def critical_speed_map_figure(
    critical_map,
    bearings: Sequence[Bearing] = (),
    *,
    operating_range: tuple[float, float] | None = None,
    units: DisplayUnits | None = None,
) -> Figure:
    """The undamped critical speed map with the bearings' stiffness over it (API 684 2.2).

    The forward undamped critical speeds against the support stiffness on every
    bearing (log-log); each bearing's direct stiffness ``kyy`` and ``kzz`` over spin
    speed drawn on the same axes (a speed-dependent table as a curve, a constant
    bearing as a vertical line); their intersections (the expected critical speeds)
    as dots; the operating range as a band.

    Parameters
    ----------
    critical_map : CriticalSpeedMap
        From :func:`rotorbeam.analysis.ucs.critical_speed_map` (rigid rows, ``k = inf``,
        are left out).
    bearings : sequence of Bearing
        The model's bearings.
    operating_range : (float, float), optional
        rad/s.
    units : DisplayUnits, optional
        The speeds in rad/s with rpm on the right (default) or in the speed unit of
        ``units``.
    """
    from rotorbeam.errors import RotorbeamWarning
    from rotorbeam.supports import bearing_matrices

    k = np.asarray(critical_map.stiffness, dtype=float)
    finite = np.isfinite(k)
    forward = np.asarray(critical_map.forward)[finite]
    k = k[finite]
    shown = _Shown(units)
    forward = shown.speed(forward)
    operating_range = shown.operating_range(operating_range)
    figure = _figure(3.8)
    ax = figure.subplots()
    for m in range(forward.shape[1]):
        ax.plot(
            k,
            forward[:, m],
            "-",
            color="0.15",
            linewidth=1.3,
            label="forward critical speeds" if m == 0 else None,
            gid=f"mode {m + 1}",
        )
        good = np.isfinite(forward[:, m])
        if good.any():
            j = int(np.flatnonzero(good)[-1])
            ax.annotate(
                f"{m + 1}",
                (k[j], forward[j, m]),
                textcoords="offset points",
                xytext=(-8, 4),
                fontsize=7.5,
                va="center",
            )
    positive = forward[np.isfinite(forward) & (forward > 0)]
    low = float(positive.min()) * 0.7 if positive.size else 1.0
    high = float(positive.max()) * 1.4 if positive.size else 10.0
    if operating_range is not None:
        low = min(low, 0.8 * operating_range[0])
        high = max(high, 1.25 * operating_range[1])
    colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"]
    for b, bearing in enumerate(bearings):
        name = bearing.name or f"B{b + 1}"
        color = colors[b % len(colors)]
        if bearing.tabulated:
            speeds = np.geomspace(max(low, 1e-3), high, 200)  # in the speed unit
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RotorbeamWarning)
                matrices = bearing_matrices(bearing, speeds / shown.speed(1.0))[:, 0]
            for axis, style in ((0, "--"), (1, ":")):
                label = f"{name} k{'yy' if axis == 0 else 'zz'}"
                ax.plot(matrices[:, axis, axis], speeds, style, color=color, label=label)
        elif bearing.rigid:
            continue
        else:
            with np.errstate(all="ignore"):
                value = float(bearing_matrices(bearing, np.array([0.0]))[0, 0, 0, 0])
            ax.axvline(value, color=color, linestyle="--", linewidth=1.0, label=f"{name} k")
    crossings = list(critical_map.intersections)
    if crossings:
        ax.plot(
            [c.stiffness for c in crossings],
            shown.speed([c.speed for c in crossings]),
            "o",
            color="#d62728",
            markersize=5,
            label="intersections",
            zorder=5,
        )
    if operating_range is not None:
        ax.axhspan(*operating_range, **BAND, label="operating range")
    _log_scale(ax, "x")
    _log_scale(ax, "y")
    ax.set_xlim(k.min(), k.max())
    ax.set_ylim(low, high)
    ax.set_xlabel("support stiffness on every bearing k [N/m]")
    ax.set_ylabel(shown.speed_label("critical speed"))
    if shown.rpm_axis:
        top = ax.secondary_yaxis("right", functions=(lambda s: s / RPM, lambda n: n * RPM))
        top.set_ylabel("[rpm]")
    figure.suptitle("undamped critical speed map (API 684 2.2)", x=0.01, ha="left", fontsize=9.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.12, 1.0), borderaxespad=0.0)
    return figure


@_styled
def level1_figure(
    stability, *, minimum: float = API_MINIMUM_LOG_DEC, units: DisplayUnits | None = None
) -> Figure:
    """Level I stability: the first forward mode's log decrement against ``Q`` (API 617 6.8.5).

    Parameters
    ----------
    stability : Level1Stability
        From :func:`rotorbeam.analysis.stability.level1_stability`.
    minimum : float
        The smallest acceptable log decrement at ``Q_A`` (0.1), drawn.
    units : DisplayUnits, optional
        The speed in the title: in rad/s and rpm (default) or in the speed unit of
        ``units``.
    """
    q = np.asarray(stability.q, dtype=float)
    figure = _figure(3.4)
    ax = figure.subplots()
    ax.plot(
        q,
        stability.log_dec,
        "o-",
        color="#1f77b4",
        markersize=3.5,
        label="first forward mode at the MCS",
    )
    ax.axhline(0.0, color="k", linewidth=0.9, label="0: unstable below")
    ax.axhline(
        minimum,
        color="0.3",
        linewidth=1.0,
        linestyle="-.",
        label=f"{minimum:g}: API 617 minimum at Q_A",
    )
    if stability.q_a is not None:
        ax.axvline(
            stability.q_a,
            color="#ff7f0e",
            linewidth=1.0,
            linestyle="--",
            label=f"Q_A = {stability.q_a:.4g} N/m",
        )
    if np.isfinite(stability.q_0):
        ax.plot(
            [stability.q_0], [0.0], "D", color="#d62728", label=f"Q_0 = {stability.q_0:.4g} N/m"
        )
    ax.set_xlim(q[0], q[-1])
    ax.set_xlabel("cross-coupled stiffness Q [N/m]")
    ax.set_ylabel("log decrement δ [-]")
    figure.suptitle(
        f"Level I stability at {_Shown(units).chosen.speed_text(stability.speed)}",
        x=0.01,
        ha="left",
        fontsize=9.5,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return figure


def save_figure(figure: Figure, stem: str | Path, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write ``figure`` as ``stem.png``, ``stem.svg`` (the formats given); returns the paths.

    Files are reproducible: no dates in their metadata, fixed SVG ids.

    The layout (matplotlib's constrained layout) is settled once, at the files'
    resolution, before the first file: the layout ``savefig`` would find in a dry-run
    draw of a PNG, so the files are the same, but each is drawn once (``savefig``
    draws a figure that has a layout engine twice, the first time for its layout).
    """
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    stem = Path(stem)
    paths = []
    engine = figure.get_layout_engine()
    canvas = figure.canvas
    if type(canvas) is FigureCanvasBase:
        # A figure made without pyplot: drawn on one Agg canvas for the layout and the
        # PNG, so that the PNG finds every text's extent measured by the layout
        # (matplotlib caches them per renderer; without a canvas of its own the layout
        # would measure on a renderer of its own, then the PNG again on another).
        FigureCanvasAgg(figure)
    with matplotlib.rc_context(STYLE):
        try:
            if engine is not None:
                dpi = figure.get_dpi()
                resolution = matplotlib.rcParams["savefig.dpi"]
                figure.set_dpi(dpi if resolution == "figure" else float(resolution))
                try:
                    engine.execute(figure)
                finally:
                    figure.set_dpi(dpi)
                figure.set_layout_engine(None)
            for fmt in formats:
                path = stem.with_suffix(f".{fmt}")
                metadata = {"Date": None} if fmt == "svg" else {"Software": None}
                figure.savefig(path, format=fmt, metadata=metadata)
                paths.append(path)
        finally:
            figure.set_layout_engine(engine)
            figure.set_canvas(canvas)
    return paths
