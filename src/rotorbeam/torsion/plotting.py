"""Figures of torsional and axial results, with matplotlib (imported when drawing).

Nothing here computes physics: each function draws a result and returns a
:class:`matplotlib.figure.Figure` made without pyplot, in the style of
:mod:`rotorbeam.plotting` (whose :func:`~rotorbeam.plotting.save_figure` writes it).
The shafts of a train are drawn one after the other along the axis, each from its
own ``x = 0``, with a gap and its name between them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.plotting import COLORS, STYLE, WIDTH

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["mode_shapes_figure", "interference_figure", "response_figure", "train_axis"]


def train_axis(x: np.ndarray, shaft: np.ndarray) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """Positions laid end to end over the shafts (numbered from 1), and each shaft's span."""
    x = np.asarray(x, dtype=float)
    shaft = np.asarray(shaft)
    numbers = np.unique(shaft)
    lengths = [float(np.max(x[shaft == s])) for s in numbers]
    gap = 0.06 * max(sum(lengths), 1e-300)
    start, spans = 0.0, []
    out = np.empty_like(x)
    for s, length in zip(numbers, lengths, strict=True):
        out[shaft == s] = x[shaft == s] + start
        spans.append((start, start + length))
        start += length + gap
    return out, spans


def _speed(units: DisplayUnits, value: float) -> str:
    return f"{float(units.speed_value(value)):.5g} {units.speed}"


def _shafts(ax: Any, spans: list[tuple[float, float]], names: tuple[str, ...]) -> None:
    if len(spans) < 2:
        return
    for (low, high), name in zip(spans, names, strict=False):
        ax.axvspan(low, high, color="#b8c4d0", alpha=0.15, linewidth=0)
        ax.text(
            0.5 * (low + high),
            1.0,
            name,
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
        )


def mode_shapes_figure(
    result: Any, *, modes: Any = None, units: DisplayUnits | None = None
) -> Figure:
    """Mode shapes (top) and their internal torque or force (bottom) along the shafts.

    Parameters
    ----------
    result : NaturalFrequencies
        From :func:`rotorbeam.torsional` or :func:`rotorbeam.axial`.
    modes : sequence of int or None
        Which elastic modes (numbered from 1); default: all.
    units : DisplayUnits or None
        Units of the frequencies in the legend (default: the result's).
    """
    import matplotlib
    from matplotlib.figure import Figure

    units = units or result.units
    chosen = list(range(1, result.frequency.size + 1)) if modes is None else list(modes)
    shape_name, load_name = result.quantity
    load_unit = "N m/rad" if result.kind == "torsional" else "N/m"
    x, spans = train_axis(result.x, result.shaft)
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(WIDTH, 4.6), layout="constrained")
        top, bottom = figure.subplots(2, 1, sharex=True)
        for i, number in enumerate(chosen):
            color = COLORS[i % len(COLORS)]
            label = f"{number}: {_speed(units, result.frequency[number - 1])}"
            for s in np.unique(result.shaft):
                on = result.shaft == s
                top.plot(
                    x[on],
                    result.shape[number - 1, on],
                    color=color,
                    label=label if s == result.shaft[0] else None,
                )
                bottom.plot(x[on], result.load[number - 1, on], color=color)
        for ax in (top, bottom):
            ax.axhline(0.0, color="k", linewidth=0.5)
        _shafts(top, spans, result.names)
        top.set_ylabel(f"{shape_name} / max [-]")
        bottom.set_ylabel(f"{load_name} [{load_unit}]")
        bottom.set_xlabel(
            "position along the shaft x [m]"
            if len(spans) == 1
            else "position along the shafts, each from its own x = 0 [m]"
        )
        top.legend(loc="lower left", fontsize=7, title="mode: frequency", title_fontsize=7)
        rigid = f"; {result.rigid_modes} rigid-body mode at 0" if result.rigid_modes else ""
        figure.suptitle(f"{result.kind} mode shapes{rigid}", x=0.01, ha="left", fontsize=9.5)
    return figure


def interference_figure(diagram: Any, *, units: DisplayUnits | None = None) -> Figure:
    """The interference (Campbell) diagram: natural frequencies against the speed of
    shaft 1, the excitation orders as lines, their intersections and the operating range.
    """
    import matplotlib
    from matplotlib.figure import Figure

    units = units or diagram.units
    speed = units.speed_value(diagram.speed)
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(WIDTH, 4.2), layout="constrained")
        ax = figure.subplots()
        for value in diagram.frequency:
            ax.axhline(float(units.speed_value(value)), color="#1f77b4", linewidth=1.0)
        for i, (label, factor) in enumerate(zip(diagram.labels, diagram.factor, strict=True)):
            ax.plot(
                speed,
                units.speed_value(factor * diagram.speed),
                color=COLORS[(i + 1) % len(COLORS)],
                linestyle="--",
                linewidth=0.9,
                label=label,
            )
        if diagram.intersection_speed.size:
            ax.plot(
                units.speed_value(diagram.intersection_speed),
                units.speed_value(diagram.intersection_frequency),
                "o",
                color="k",
                markersize=3.5,
                label="intersections",
            )
        if diagram.operating_range is not None:
            low, high = (float(units.speed_value(v)) for v in diagram.operating_range)
            ax.axvspan(low, high, color="#2ca02c", alpha=0.15, label="operating range")
            ax.axvspan(low * 0.9, high * 1.1, color="#2ca02c", alpha=0.07, label="API 10 % margin")
        # Up to the highest order at the end of the span (at least the lowest natural
        # frequency): the modes far above every order are listed, not drawn.
        reach = float(np.max(diagram.factor)) * float(diagram.speed[-1])
        shown = max(reach, float(diagram.frequency.min(initial=1e-300)))
        top = float(units.speed_value(min(diagram.frequency.max(initial=shown), shown)))
        top = max(top, float(units.speed_value(reach))) * 1.15
        above = diagram.frequency[units.speed_value(diagram.frequency) > top]
        if above.size:
            listed = ", ".join(f"{float(units.speed_value(v)):.5g}" for v in above)
            ax.text(
                0.99,
                0.98,
                f"above: {listed} {units.speed}",
                transform=ax.transAxes,
                ha="right",
                va="top",
                fontsize=7,
            )
        ax.set_ylim(0, top)
        ax.set_xlim(float(speed[0]), float(speed[-1]))
        ax.set_xlabel(units.speed_label(f"speed of {diagram.names[0]}"))
        ax.set_ylabel(units.speed_label("frequency"))
        ax.legend(loc="upper left", fontsize=7)
        figure.suptitle("torsional interference diagram", x=0.01, ha="left", fontsize=9.5)
    return figure


def response_figure(response: Any, *, units: DisplayUnits | None = None) -> Figure:
    """Forced torsional response: amplitude of the angle, the torque and the shear stress
    along the shafts at each frequency of the response."""
    import matplotlib
    from matplotlib.figure import Figure

    units = units or response.units
    x, spans = train_axis(response.x, response.shaft)
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(WIDTH, 6.0), layout="constrained")
        axes = figure.subplots(3, 1, sharex=True)
        values = (np.abs(response.angle), np.abs(response.torque), np.abs(response.stress))
        labels = ("angle [rad]", "torque [N m]", "shear stress [Pa]")
        for ax, value, label in zip(axes, values, labels, strict=True):
            for i, w in enumerate(response.frequency):
                for s in np.unique(response.shaft):
                    on = response.shaft == s
                    ax.plot(
                        x[on],
                        value[i, on],
                        color=COLORS[i % len(COLORS)],
                        label=_speed(units, w)
                        if (s == response.shaft[0] and ax is axes[0])
                        else None,
                    )
            ax.set_ylabel(label)
        _shafts(axes[0], spans, response.names)
        axes[0].legend(loc="upper right", fontsize=7, title="frequency", title_fontsize=7)
        axes[-1].set_xlabel("position along the shafts [m]")
        figure.suptitle("forced torsional response (amplitudes)", x=0.01, ha="left", fontsize=9.5)
    return figure
