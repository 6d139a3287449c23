"""The rotor drawn to scale: shaft segments, disks, bearings (and pedestals), stations."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.layout import layout
from rotorbeam.plotting.style import BEARING, DISK, SHAFT, WIDTH, new_figure, styled

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.model import Bearing, Disk, Rotor, Segment

__all__ = ["rotor_figure"]

#: Size of the bearings' and disks' labels, points.
LABEL_SIZE = 7.5
#: Outline of the drawn supports (bearing, pedestal, ground).
OUTLINE = "0.15"


def _disk_geometry(
    rotor: Rotor, disk: Disk, shaft_diameter: float, density: float
) -> tuple[float, float] | None:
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


def _segments_at(rotor: Rotor, x: float) -> list[Segment]:
    """The segments whose span holds ``x`` (two at a segment end)."""
    ends = rotor.segment_ends
    tolerance = 1e-9 * rotor.length
    touching = [
        s
        for i, s in enumerate(rotor.segments)
        if ends[i] - tolerance <= x <= ends[i + 1] + tolerance
    ]
    return touching or [rotor.segments[-1]]


def _disk_sizes(rotor: Rotor) -> list[tuple[float, float] | None]:
    """Each disk's drawn outer diameter and width, m (None: drawn as a dot)."""
    sizes = []
    for disk in rotor.disks:
        touching = _segments_at(rotor, disk.x)
        d = max(seg.diameter for seg in touching)
        sizes.append(_disk_geometry(rotor, disk, d, touching[0].material.rho))
    return sizes


def _rectangle(ax: Axes, corner: tuple[float, float], width: float, height: float, **style):
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle(corner, width, height, **style))


def _draw_shaft(ax: Axes, rotor: Rotor) -> None:
    """The segments (a bore as a dashed white band) and the centre line."""
    ends = rotor.segment_ends
    for i, segment in enumerate(rotor.segments):
        r = segment.diameter / 2
        _rectangle(
            ax,
            (ends[i], -r),
            segment.length,
            2 * r,
            facecolor=SHAFT,
            edgecolor="0.3",
            linewidth=0.6,
            zorder=2,
        )
        if segment.inner_diameter > 0:
            ri = segment.inner_diameter / 2
            _rectangle(
                ax,
                (ends[i], -ri),
                segment.length,
                2 * ri,
                facecolor="white",
                edgecolor="0.5",
                linewidth=0.4,
                linestyle="--",
                zorder=3,
            )
    ax.axhline(0.0, color="0.4", linewidth=0.5, linestyle="-.", zorder=4)


def _draw_disks(
    ax: Axes, rotor: Rotor, sizes: Sequence[tuple[float, float] | None], radius: float
) -> None:
    """The disks (a dot for one without a drawn size), labelled D1, D2, ... above."""
    for n, (disk, size) in enumerate(zip(rotor.disks, sizes, strict=True), start=1):
        if size is None:
            ax.plot([disk.x], [0.0], "o", color=DISK, zorder=5)
            top = radius * 0.3
        else:
            outer, width = size
            _rectangle(
                ax,
                (disk.x - width / 2, -outer / 2),
                width,
                outer,
                facecolor=DISK,
                edgecolor=OUTLINE,
                linewidth=0.6,
                alpha=0.9,
                zorder=5,
            )
            top = outer / 2
        ax.annotate(
            f"D{n}",
            (disk.x, top),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=LABEL_SIZE,
        )


def _draw_pedestal(ax: Axes, x: float, foot: float, size: float) -> float:
    """A pedestal under a bearing whose base is at ``foot``: a mass (block) on a spring
    to the ground (hatched); returns the lowest point drawn."""
    block = 0.45 * size
    _rectangle(
        ax,
        (x - 0.45 * size, foot - block),
        0.9 * size,
        block,
        facecolor="0.75",
        edgecolor=OUTLINE,
        linewidth=0.6,
        zorder=6,
    )
    top, spring = foot - block, 0.8 * size
    zig = np.linspace(top, top - spring, 9)
    offsets = 0.18 * size * np.array([0, 1, -1, 1, -1, 1, -1, 1, 0])
    ax.plot(x + offsets, zig, color=OUTLINE, linewidth=0.7, zorder=6)
    ground = top - spring
    ax.plot(
        [x - 0.45 * size, x + 0.45 * size], [ground] * 2, color=OUTLINE, linewidth=1.0, zorder=6
    )
    for h in np.linspace(-0.4, 0.4, 5) * size:  # hatching of the ground
        ax.plot(
            [x + h, x + h - 0.12 * size],
            [ground, ground - 0.12 * size],
            color=OUTLINE,
            linewidth=0.5,
            zorder=6,
        )
    return ground - 0.12 * size


def _draw_bearing(ax: Axes, rotor: Rotor, n: int, bearing: Bearing, size: float) -> float:
    """Bearing ``n``: a triangle of height ``size`` under the shaft on its base line (and
    its pedestal), labelled ``Bn`` below; returns the lowest point drawn."""
    from matplotlib.patches import Polygon

    x = bearing.x
    apex = -max(seg.diameter for seg in _segments_at(rotor, x)) / 2
    ax.add_patch(
        Polygon(
            [(x, apex), (x - 0.5 * size, apex - size), (x + 0.5 * size, apex - size)],
            closed=True,
            facecolor=BEARING,
            edgecolor=OUTLINE,
            linewidth=0.6,
            zorder=6,
        )
    )
    foot = apex - size
    ax.plot([x - 0.7 * size, x + 0.7 * size], [foot] * 2, color=OUTLINE, linewidth=1.0, zorder=6)
    if bearing.pedestal is not None:
        foot = _draw_pedestal(ax, x, foot, size)
    ax.annotate(
        f"B{n}",
        (x, foot),
        xytext=(0, -2),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize=LABEL_SIZE,
    )
    return foot


def _draw_stations(ax: Axes, positions: np.ndarray, line: float, length: float) -> None:
    """A tick at each station on a line at height ``line``, numbered from 1 (as in the
    tables) below it; numbers closer than about two characters alternate on two rows."""
    last = -math.inf
    row = 0
    for j, x in enumerate(positions):
        row = 1 - row if x - last < 0.022 * length and row == 0 else 0
        last = x
        ax.plot([x, x], [line, line + 0.012 * length], color="0.35", linewidth=0.6)
        ax.annotate(
            str(j + 1),
            (x, line),
            xytext=(0, -1 - 7 * row),
            textcoords="offset points",
            ha="center",
            va="top",
            fontsize=6,
            color="0.35",
        )


@styled
def rotor_figure(rotor: Rotor, *, stations: bool = True) -> Figure:
    """The rotor drawn to scale: shaft segments, disks, bearings and stations.

    Disks are drawn as the uniform disks on the shaft with their mass and polar
    moment of inertia (outer diameter from ``Jp / m``, width from the mass at the
    shaft's density); a disk without ``Jp`` is a dot. Bearings are triangles under
    the shaft, labelled B1, B2, ...; disks are labelled D1, D2, ...
    """
    sizes = _disk_sizes(rotor)
    radius = max(
        [s.diameter / 2 for s in rotor.segments] + [g[0] / 2 for g in sizes if g is not None]
    )
    length = rotor.length
    support = 0.35 * radius + 0.02 * length  # the height of a bearing's triangle
    figure = new_figure(3.0)
    ax = figure.subplots()
    ax.set_aspect("equal")
    ax.grid(False)
    _draw_shaft(ax, rotor)
    _draw_disks(ax, rotor, sizes, radius)
    feet = [_draw_bearing(ax, rotor, n, b, support) for n, b in enumerate(rotor.bearings, start=1)]
    bottom = min([-radius, *feet])
    low = bottom - (0.09 if stations else 0.05) * length
    if stations:
        _draw_stations(ax, layout(rotor).x, bottom - 0.035 * length, length)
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
