"""The Campbell diagram and the stability plot: the branches of a :class:`Campbell`
over spin speed, coloured by branch and styled by whirl direction."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.curves import branch_runs
from rotorbeam.display import DisplayUnits
from rotorbeam.labels import branch_labels, plain_number
from rotorbeam.plotting.style import (
    COLORS,
    Shown,
    add_rpm_axis,
    legend_beside,
    new_figure,
    operating_band,
    styled,
    suptitle,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from rotorbeam.analysis import Campbell

__all__ = [
    "API_MINIMUM_LOG_DEC",
    "BRANCH_COLORS",
    "MIXED",
    "UNSTABLE",
    "WHIRL_STYLES",
    "branch_colors",
    "campbell_figure",
    "stability_figure",
]

#: Line style of a whirl direction in the Campbell and stability plots.
WHIRL_STYLES = {"forward": "-", "backward": "--", "mixed": ":", "planar": "-."}
UNSTABLE: dict[str, Any] = dict(
    color="#d62728",
    marker="o",
    markersize=3.5,
    markeredgecolor="#7a1010",
    markeredgewidth=0.4,
    linestyle="none",
    zorder=7,
)
#: Branch colours: the palette without its red, which marks unstable points.
BRANCH_COLORS = tuple(c for c in COLORS if c != UNSTABLE["color"])
#: The open diamonds of the speeds where a branch is mixed.
MIXED: dict[str, Any] = dict(
    marker="D", markersize=3.0, markerfacecolor="white", linestyle="none", zorder=6
)
#: API 684's minimum logarithmic decrement of a mode (its stability level I).
API_MINIMUM_LOG_DEC = 0.1


def branch_colors(directions: Sequence[str]) -> list[str]:
    """One colour per branch, by its order within its direction."""
    labels = branch_labels(directions)
    return [BRANCH_COLORS[(int(label[1:]) - 1) % len(BRANCH_COLORS)] for label in labels]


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


def _draw_branches(
    diagram: Campbell, speed: np.ndarray, panels: Sequence[tuple[Axes, np.ndarray]]
) -> set[str]:
    """Each branch's runs of one direction (:func:`rotorbeam.curves.branch_runs`) in its
    colour and its direction's line style, in every panel ``(axes, values)`` (the
    first one's lines labelled ``F1, B1, ...``), then the mixed points; returns the
    directions drawn."""
    labels = branch_labels(diagram.direction)
    colors = branch_colors(diagram.direction)
    present: set[str] = set()
    labelled: set[int] = set()
    for b, name, part in branch_runs(diagram.whirl, diagram.direction):
        present.add(name)
        style = WHIRL_STYLES.get(name, "-")
        label = labels[b] if b not in labelled else None
        labelled.add(b)
        for n, (ax, values) in enumerate(panels):
            ax.plot(
                speed[part],
                values[part, b],
                style,
                color=colors[b],
                label=label if n == 0 else None,
                gid=f"branch {b} {name}",
            )
    for ax, values in panels:
        _mixed_points(ax, diagram, speed, values, colors)
    return present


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


def _unstable_points(ax: Axes, speed: np.ndarray, values: np.ndarray, unstable: np.ndarray) -> bool:
    """Red dots where a branch is unstable; returns whether there were any."""
    if not unstable.any():
        return False
    rows, columns = np.nonzero(unstable)
    ax.plot(speed[rows], values[rows, columns], **UNSTABLE)
    return True


def _mark_directions(
    ax: Axes, present: set[str], speed: np.ndarray, values: np.ndarray, unstable: np.ndarray
) -> None:
    """The line styles' legend (unless every branch is forward) and the unstable points
    with their legend entry."""
    if len(present) > 1 or "forward" not in present:
        _whirl_legend(ax, present)
    if _unstable_points(ax, speed, values, unstable):
        ax.plot([], [], label="unstable (log dec < 0)", **UNSTABLE)


def _draw_critical_speeds(ax: Axes, diagram: Campbell, speed: np.ndarray, shown: Shown) -> None:
    """The 1X line and its crossings (the critical speeds: circles forward, squares
    backward), each labelled with its speed."""
    ax.plot([0, speed[-1]], [0, speed[-1]], color="k", linewidth=0.9, label="1X (synchronous)")
    for crossing in diagram.crossings:
        forward = crossing.direction == "forward"
        at = float(shown.speed(crossing.speed))
        ax.plot(
            at, at, "o" if forward else "s", markerfacecolor="white", markeredgecolor="k", zorder=5
        )
        ax.annotate(
            plain_number(at),
            (at, at),
            xytext=(-6, 3) if forward else (6, -3),
            textcoords="offset points",
            ha="right" if forward else "left",
            va="bottom" if forward else "top",
            fontsize=7,
        )
    for marker, direction in (("o", "forward"), ("s", "backward")):
        ax.plot(
            [],
            [],
            marker,
            markerfacecolor="white",
            markeredgecolor="k",
            label=f"critical speed, {direction}",
        )


def _log_dec_panel(
    bx: Axes,
    speed: np.ndarray,
    decrement: np.ndarray,
    unstable: np.ndarray,
    operating_range: tuple[float, float] | None,
) -> None:
    """The Campbell diagram's lower panel: the band, unstable points, the zero line."""
    operating_band(bx, operating_range, label=False)
    _unstable_points(bx, speed, decrement, unstable)
    bx.set_ylabel("log decrement [-]")
    bx.axhline(0.0, color="k", linewidth=0.6)


@styled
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
    shown = Shown(units)
    speed = shown.speed(diagram.speed)
    frequency = shown.speed(diagram.frequency)
    operating_range = shown.operating_range(operating_range)
    decrement = diagram.log_dec
    unstable = diagram.unstable
    if log_dec is None:
        log_dec = bool(np.nanmax(np.abs(decrement), initial=0.0) > 1e-9)
    figure = new_figure(5.6 if log_dec else 3.8)
    if log_dec:
        ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    else:
        ax, bx = figure.subplots(), None
    panels = [(ax, frequency)] + ([] if bx is None else [(bx, decrement)])
    present = _draw_branches(diagram, speed, panels)
    _draw_critical_speeds(ax, diagram, speed, shown)
    _mark_directions(ax, present, speed, frequency, unstable)
    operating_band(ax, operating_range)
    top = float(np.nanmax(frequency, initial=speed[-1]))
    ax.set_xlim(speed[0], speed[-1])
    ax.set_ylim(0, min(top, 1.6 * speed[-1]) * 1.05)
    ax.set_ylabel(shown.speed_label("whirl frequency ω"))
    suptitle(
        figure,
        "Campbell diagram (line style: whirl direction at each speed; red dots: unstable)"
        if unstable.any() or "mixed" in present
        else "Campbell diagram (F forward, solid; B backward, dashed)",
    )
    legend_beside(ax)
    add_rpm_axis(ax, shown)
    if bx is not None:
        _log_dec_panel(bx, speed, decrement, unstable, operating_range)
    (ax if bx is None else bx).set_xlabel(shown.speed_label("spin speed Ω"))
    return figure


@styled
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
    shown = Shown(units)
    speed = shown.speed(diagram.speed)
    operating_range = shown.operating_range(operating_range)
    decrement = diagram.log_dec
    unstable = diagram.unstable
    figure = new_figure(3.6)
    ax = figure.subplots()
    present = _draw_branches(diagram, speed, [(ax, decrement)])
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
    _mark_directions(ax, present, speed, decrement, unstable)
    operating_band(ax, operating_range)
    ax.set_xlim(speed[0], speed[-1])
    ax.set_ylim(low - pad, high + pad)
    ax.set_ylabel("log decrement δ [-]")
    ax.set_xlabel(shown.speed_label("spin speed Ω"))
    count = int(unstable.any(axis=0).sum())
    verdict = f"{count} branch(es) unstable" if count else "no branch unstable"
    suptitle(figure, f"stability: log decrement of each branch over spin speed ({verdict})")
    legend_beside(ax)
    add_rpm_axis(ax, shown)
    return figure
