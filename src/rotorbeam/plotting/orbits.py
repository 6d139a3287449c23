"""Orbits of the shaft's centre: small multiples of ellipses, one per position and speed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.curves import orbit_points
from rotorbeam.display import DisplayUnits
from rotorbeam.labels import axes_text
from rotorbeam.plotting.style import BACKWARD, FORWARD, WIDTH, Shown, styled

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from rotorbeam.results import ShaftResponse

__all__ = [
    "CIRCLE",
    "ORBIT_ARROW",
    "ORBIT_POINTS",
    "WHIRL_COLORS",
    "WHIRL_NAMES",
    "orbit_figure",
]

#: Points of a drawn orbit over one revolution (the first, at t = 0, repeated at the end).
ORBIT_POINTS = 96
#: Where the arrow of the direction of motion starts and ends, fraction of a revolution.
ORBIT_ARROW = (0.06, 0.11)
#: Colour of an orbit by its whirl (:attr:`ShaftResponse.whirl`: 1, -1, 0).
WHIRL_COLORS = {1: FORWARD["color"], -1: BACKWARD["color"], 0: "0.35"}
#: An orbit whose semi-axes differ by less than this (relative) is a circle.
CIRCLE = 1e-6
#: Name of a whirl (:attr:`ShaftResponse.whirl`) in the legend.
WHIRL_NAMES = {1: "forward", -1: "backward", 0: "straight line"}


@dataclass(frozen=True)
class _Grid:
    """The fixed layout of the panels, inches: a block of rows of square panels per
    speed, under its title. The constrained layout engine would take longer than
    drawing the panels. Each cell holds a square panel, its two-line title above, its
    tick labels and axis labels."""

    count: int
    speeds: int
    header: float = 0.24
    top: float = 0.34
    bottom: float = 0.34
    left: float = 0.52
    right: float = 0.04
    above: float = 0.3
    below: float = 0.34

    @property
    def columns(self) -> int:
        count = self.count
        return count if count <= 6 else math.ceil(count / math.ceil(count / 6))

    @property
    def cell(self) -> float:
        return WIDTH / self.columns

    @property
    def side(self) -> float:
        """A panel's side."""
        return min(self.cell - self.left - self.right, self.cell - self.above - self.below + 0.1)

    @property
    def block(self) -> float:
        """The height of one speed's rows of panels with its title."""
        rows = math.ceil(self.count / self.columns)
        return self.header + rows * (self.side + self.above + self.below)

    @property
    def height(self) -> float:
        return self.top + self.speeds * self.block + self.bottom

    def title_height(self, speed: int) -> float:
        """Where the title of row block ``speed`` is, a fraction of the height."""
        return (self.height - self.top - speed * self.block - self.header / 2) / self.height

    def box(self, speed: int, n: int) -> tuple[float, float, float, float]:
        """Left, bottom, width and height of panel ``n`` of speed ``speed``, fractions."""
        row, column = divmod(n, self.columns)
        y0 = self.height - self.top - speed * self.block
        bottom = y0 - self.header - (row + 1) * (self.side + self.above + self.below) + self.below
        return (
            (column * self.cell + self.left) / WIDTH,
            bottom / self.height,
            self.side / WIDTH,
            self.side / self.height,
        )


def _draw_orbit(
    ax: Axes, response: ShaftResponse, row: int, p: int, scale: float, turns: np.ndarray
) -> tuple[float, float, bool]:
    """The orbit of position ``p`` at speed ``row`` scaled to the axis unit, its dot at
    ``t = 0``, its arrow and (unless a circle) its major axis; returns the semi-axes,
    in the axis unit, and whether the major axis was drawn."""
    Y, Z = response.y[row, p] * scale, response.z[row, p] * scale
    major = float(response.major[row, p]) * scale
    minor = float(response.minor[row, p]) * scale
    color = WHIRL_COLORS[int(response.whirl[row, p])]
    wy, wz = orbit_points(Y, Z, turns)
    ax.plot(wy, wz, color=color, linewidth=1.0, gid="orbit")
    drawn = minor < (1 - CIRCLE) * major  # a circle has no major axis
    if drawn:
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
    ax.plot(wy[:1], wz[:1], "o", color=color, markersize=3.5, gid="t = 0")
    if major > 0:
        ay, az = orbit_points(Y, Z, np.array(ORBIT_ARROW))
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
    return major, minor, drawn


def _square_axes(ax: Axes, reach: float) -> None:
    """Equal axes from ``-reach`` to ``reach`` with the ticks a symmetric locator puts
    in view, fixed: a locator's ticks beyond the view are made (and measured) at every
    draw, never drawn."""
    from matplotlib.ticker import FixedLocator, MaxNLocator

    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal", adjustable="box")
    ticks = np.asarray(MaxNLocator(3, symmetric=True).tick_values(-reach, reach))
    ticks = ticks[np.abs(ticks) <= reach * (1 + 1e-9)]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.tick_params(labelsize=6.5, pad=1.5)


def _proxy(**style: Any) -> Line2D:
    from matplotlib.lines import Line2D

    return Line2D([], [], **style)


def _orbit_legend(figure: Figure, present: set[int], axes_drawn: bool) -> None:
    """The legend along the bottom: the whirls drawn, the dot, the arrow, the axis."""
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


@styled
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

    grid = _Grid(len(positions), len(responses))
    figure = Figure(figsize=(WIDTH, grid.height))
    turns = np.arange(ORBIT_POINTS + 1) / ORBIT_POINTS
    scale, unit = Shown(units).length(1e-6)  # µm unless a length unit is chosen
    chosen = units is not None and units.amplitude != "m"
    present: set[int] = set()
    axes_drawn = False
    rows = [0] * len(responses) if rows is None else list(rows)
    for r, (response, title, row) in enumerate(zip(responses, titles, rows, strict=True)):
        figure.text(0.01, grid.title_height(r), title, fontsize=8.5, va="center")
        for n, (label, x) in enumerate(positions):
            ax = figure.add_axes(grid.box(r, n))
            p = response.index(x)
            present.add(int(response.whirl[row, p]))
            major, minor, drawn = _draw_orbit(ax, response, row, p, scale, turns)
            axes_drawn |= drawn
            _square_axes(ax, 1.2 * major if major > 0 else 1.0)
            ax.set_title(
                f"{label}\n{axes_text(major, minor, unit, chosen=chosen)}",
                loc="left",
                fontsize=7,
                linespacing=1.1,
            )
            ax.set_xlabel(f"w_y [{unit}]", fontsize=7, labelpad=1)
            ax.set_ylabel(f"w_z [{unit}]", fontsize=7, labelpad=0)
    _orbit_legend(figure, present, axes_drawn)
    figure.text(
        0.01,
        1 - 0.5 * grid.top / grid.height,
        f"orbits of the shaft's centre in {unit} (semi-major × semi-minor axis under each "
        "position; each panel its own scale)",
        fontsize=9.5,
        va="center",
    )
    return figure
