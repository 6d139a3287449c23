"""Figures along the shaft: the deflection at some speeds, mode shapes, stresses."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.curves import aligned_shape
from rotorbeam.display import DisplayUnits
from rotorbeam.plotting.style import (
    BACKWARD,
    BEARING,
    COLORS,
    DISK,
    FORWARD,
    MIXED_MODE,
    Shown,
    grid_shape,
    new_figure,
    panel_axes,
    styled,
    suptitle,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.analysis import ModeShape
    from rotorbeam.model import Rotor
    from rotorbeam.results import ShaftResponse, StressDistribution

__all__ = ["mode_shapes_figure", "shaft_response_figure", "stress_figure"]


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


@styled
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
    shown = Shown(units)
    count = len(responses)
    rows, _ = grid_shape(count)
    figure = new_figure(2.2 * rows + 0.5)
    axes = panel_axes(figure, count)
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
    suptitle(figure, "unbalance response along the shaft (disks: grey lines; bearings: ▲)")
    return figure


@styled
def mode_shapes_figure(
    modes: Sequence[ModeShape], rotor: Rotor, *, units: DisplayUnits | None = None
) -> Figure:
    """Whirling mode shapes (the paper's Figs. 14-15): forward and backward mode ``k``
    in one panel, each turned so that its largest point is real
    (:func:`rotorbeam.curves.aligned_shape`), largest ``|W|`` = 1: the real part as the
    line, ``|W|`` (the orbit's size along the shaft) as a thin line of the same colour;
    each mode's speed in the legend, in rad/s or the speed unit of ``units`` (a
    :class:`~rotorbeam.display.DisplayUnits`)."""
    shown = Shown(units)
    orders: dict[int, dict[str, ModeShape]] = {}
    counts: dict[str, int] = {}
    for mode in modes:
        # (Anisotropic supports: a mixed or planar mode takes the forward slot.)
        name = mode.direction if mode.direction == "backward" else "forward"
        counts[name] = counts.get(name, 0) + 1
        orders.setdefault(counts[name], {})[name] = mode
    count = len(orders)
    rows, _ = grid_shape(count)
    figure = new_figure(2.1 * rows + 0.5)
    axes = panel_axes(figure, count)
    for ax, (k, pair) in zip(axes, sorted(orders.items()), strict=True):
        parts = []
        for name, style in (("forward", FORWARD), ("backward", BACKWARD), ("mixed", MIXED_MODE)):
            shape = pair.get(name)
            if shape is None:
                continue
            label = f"{name} {shown.speed_text(shape.speed, 5)}"
            turned = aligned_shape(shape.W)
            ax.plot(shape.x, turned.real, label=label, **style)
            ax.plot(shape.x, np.abs(turned), color=style["color"], linewidth=0.6, alpha=0.6)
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
    suptitle(
        figure,
        "whirling mode shapes at the critical speeds (real part, turned so that the "
        "largest point is real; thin: |W|)",
    )
    return figure


@styled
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
    rows, _ = grid_shape(count)
    figure = new_figure(2.2 * rows + 0.5)
    axes = panel_axes(figure, count)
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
    suptitle(figure, "stress amplitudes along the shaft")
    return figure
