"""The API 684 / 617 figures: the undamped critical speed map and Level I stability."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.plotting.campbell import API_MINIMUM_LOG_DEC
from rotorbeam.plotting.style import (
    BAND,
    RPM_FUNCTIONS,
    Shown,
    legend_beside,
    log_scale,
    new_figure,
    styled,
    suptitle,
)
from rotorbeam.supports import bearing_matrices

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.analysis.stability import Level1Stability
    from rotorbeam.analysis.ucs import CriticalSpeedMap
    from rotorbeam.model import Bearing

__all__ = ["MAP_COLORS", "critical_speed_map_figure", "level1_figure"]

#: Colours of the bearings' stiffness curves on the critical speed map.
MAP_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b")


def _draw_modes(ax: Axes, k: np.ndarray, forward: np.ndarray) -> None:
    """Each mode's critical speed over the support stiffness, numbered at its end."""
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


def _speed_limits(
    forward: np.ndarray, operating_range: tuple[float, float] | None
) -> tuple[float, float]:
    """The speed axis: the critical speeds' span widened, and the operating range's."""
    positive = forward[np.isfinite(forward) & (forward > 0)]
    low = float(positive.min()) * 0.7 if positive.size else 1.0
    high = float(positive.max()) * 1.4 if positive.size else 10.0
    if operating_range is not None:
        low = min(low, 0.8 * operating_range[0])
        high = max(high, 1.25 * operating_range[1])
    return low, high


def _draw_bearings(
    ax: Axes, bearings: Sequence[Bearing], low: float, high: float, shown: Shown
) -> None:
    """Each bearing's direct stiffness: ``kyy`` and ``kzz`` over the speeds ``low`` to
    ``high`` (in the speed unit) for a table, a vertical line for a constant bearing,
    nothing for a rigid one."""
    for b, bearing in enumerate(bearings):
        name = bearing.name or f"B{b + 1}"
        color = MAP_COLORS[b % len(MAP_COLORS)]
        if bearing.tabulated:
            speeds = np.geomspace(max(low, 1e-3), high, 200)  # in the speed unit
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RotorbeamWarning)
                matrices = bearing_matrices(bearing, speeds / shown.speed(1.0))[:, 0]
            for axis, style in ((0, "--"), (1, ":")):
                label = f"{name} k{'yy' if axis == 0 else 'zz'}"
                ax.plot(matrices[:, axis, axis], speeds, style, color=color, label=label)
        elif not bearing.rigid:
            with np.errstate(all="ignore"):
                value = float(bearing_matrices(bearing, np.array([0.0]))[0, 0, 0, 0])
            ax.axvline(value, color=color, linestyle="--", linewidth=1.0, label=f"{name} k")


@styled
def critical_speed_map_figure(
    critical_map: CriticalSpeedMap,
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
    k = np.asarray(critical_map.stiffness, dtype=float)
    finite = np.isfinite(k)
    k = k[finite]
    shown = Shown(units)
    forward = shown.speed(np.asarray(critical_map.forward)[finite])
    operating_range = shown.operating_range(operating_range)
    figure = new_figure(3.8)
    ax = figure.subplots()
    _draw_modes(ax, k, forward)
    low, high = _speed_limits(forward, operating_range)
    _draw_bearings(ax, bearings, low, high, shown)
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
    log_scale(ax, "x")
    log_scale(ax, "y")
    ax.set_xlim(k.min(), k.max())
    ax.set_ylim(low, high)
    ax.set_xlabel("support stiffness on every bearing k [N/m]")
    ax.set_ylabel(shown.speed_label("critical speed"))
    if shown.rpm_axis:
        top = ax.secondary_yaxis("right", functions=RPM_FUNCTIONS)
        top.set_ylabel("[rpm]")
    suptitle(figure, "undamped critical speed map (API 684 2.2)")
    legend_beside(ax, 1.12)
    return figure


@styled
def level1_figure(
    stability: Level1Stability,
    *,
    minimum: float = API_MINIMUM_LOG_DEC,
    units: DisplayUnits | None = None,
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
    figure = new_figure(3.4)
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
    suptitle(figure, f"Level I stability at {Shown(units).chosen.speed_text(stability.speed)}")
    legend_beside(ax)
    return figure
