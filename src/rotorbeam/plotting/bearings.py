"""The coefficients of speed-dependent bearings over spin speed."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.labels import si_prefixed
from rotorbeam.plotting.style import Shown, new_figure, styled, suptitle
from rotorbeam.supports import bearing_matrices

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from rotorbeam.model import Bearing

__all__ = [
    "COEFFICIENT_GROUPS",
    "ENTRY_COLORS",
    "ENTRY_STYLES",
    "bearing_coefficients_figure",
]


ENTRY_COLORS = {"yy": "#1f77b4", "yz": "#2ca02c", "zy": "#9467bd", "zz": "#d62728"}
ENTRY_STYLES = {"yy": "-", "yz": "--", "zy": "-.", "zz": "-"}
#: (group index in Bearing.table(), letter, quantity, SI unit)
COEFFICIENT_GROUPS = (
    (0, "k", "stiffness", "N/m"),
    (1, "c", "damping", "N s/m"),
    (2, "m", "added mass", "kg"),
)


@styled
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
    shown = Shown(units)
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
    figure = new_figure(2.3 * len(chosen) + 0.6)
    axes = figure.subplots(len(chosen), len(groups), squeeze=False, sharex=True)
    for r, (label, bearing) in enumerate(chosen):
        speeds, table = bearing.table()
        grid = np.linspace(speeds[0], speeds[-1], points)
        curves = bearing_matrices(bearing, grid, label=label)
        low, high = speeds[0], speeds[-1]
        if speed_range is not None:
            low, high = min(low, speed_range[0]), max(high, speed_range[1])
        for ax, (g, letter, quantity, unit) in zip(axes[r], groups, strict=True):
            scale, prefixed = si_prefixed(table[:, g], unit)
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
    suptitle(
        figure,
        "bearing coefficients over spin speed (markers: table rows; lines: PCHIP "
        "interpolation; dotted: end rows held)",
    )
    return figure
