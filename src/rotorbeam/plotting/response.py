"""The unbalance response over spin speed: Bode plot, response in dB, polar plot."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import numpy as np

from rotorbeam.curves import unwrapped_phase
from rotorbeam.display import DisplayUnits
from rotorbeam.plotting.style import (
    BACKWARD,
    FORWARD,
    SPLIT,
    Shown,
    add_rpm_axis,
    critical_lines,
    curve_colors,
    grid_shape,
    legend_beside,
    log_scale,
    new_figure,
    operating_band,
    panel_axes,
    styled,
    suptitle,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.projections.polar import PolarAxes

    from rotorbeam.results import ShaftResponse

__all__ = ["bode_figure", "polar_figure", "response_db_figure"]


def _phase_ticks(ax: Axes, degrees: np.ndarray, per_degree: float = 1.0) -> None:
    """Phase ticks at multiples of 90 deg (180 or 360 when the range is wide); the axis
    is in units of ``1 / per_degree`` deg (``pi / 180`` per degree: radians)."""
    from matplotlib.ticker import MultipleLocator

    finite = degrees[np.isfinite(degrees)]
    span = float(finite.max() - finite.min()) if finite.size else 0.0
    step = 90.0 if span <= 540.0 else (180.0 if span <= 1080.0 else 360.0)
    ax.yaxis.set_major_locator(MultipleLocator(step * per_degree))


def _peak_markers(
    ax: Axes,
    peaks: Sequence[tuple[float, float]],
    color: str,
    shown: Shown,
    amplitude: bool = True,
) -> None:
    """Mark peaks ``(speed, value)``, SI (``value`` an amplitude, m, or, with
    ``amplitude`` False, drawn as it is)."""
    good = [p for p in peaks if np.isfinite(p[0]) and np.isfinite(p[1])]
    if good:
        xs = shown.speed([p[0] for p in good])
        values = [p[1] for p in good]
        ys = shown.amplitude(values) if amplitude else values
        ax.plot(xs, ys, "v", color=color, markeredgecolor="k", markeredgewidth=0.5, zorder=6)


def _bode_legend(ax: Axes, peaks: bool, split: bool, shown: Shown) -> None:
    """Legend entries (grey) of the peak markers and of the forward/backward split."""
    if peaks:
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


@styled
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
    shown = Shown(units)
    columns = list(range(response.x.size)) if columns is None else list(columns)
    figure = new_figure(5.0)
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
    _bode_legend(ax, peaks is not None and any(len(p) for p in peaks), split, shown)
    for axes in (ax, bx):
        critical_lines(axes, shown.speed(np.asarray(critical_speeds, dtype=float)))
        operating_band(axes, shown.operating_range(operating_range), label=axes is ax)
    log_scale(ax, "y")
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
    suptitle(figure, title or default)
    legend_beside(ax)
    add_rpm_axis(ax, shown)
    _phase_ticks(bx, degrees, float(shown.phase(np.ones(1))[0]))
    bx.set_ylabel(shown.phase_label("phase of A" if split else "phase of W"))
    bx.set_xlabel(shown.speed_label("spin speed Ω"))
    bx.set_xlim(0 if speed[0] < 0.05 * speed[-1] else speed[0], speed[-1])
    return figure


@styled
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
    shown = Shown(units)
    count = forward.x.size
    rows, _ = grid_shape(count)
    figure = new_figure(1.9 * rows + 0.6)
    axes = panel_axes(figure, count, sharex=True)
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
        operating_band(ax, shown.operating_range(operating_range), label=False)
        ax.set_ylim(floor, 5)
        ax.set_title(labels[p], loc="left")
        ax.set_ylabel("amplitude [dB]")
    for ax in axes[-2:]:
        ax.set_xlabel(shown.speed_label("spin speed Ω"))
    axes[0].legend(loc="lower right")
    suptitle(figure, "response in dB, 20 log10(|W| / max |W|), resonance peaks marked")
    return figure


def length_scale(values: np.ndarray) -> tuple[float, str]:
    """Scale for a length axis: (factor, unit)."""
    top = float(np.nanmax(np.abs(values), initial=0.0))
    if top >= 1e-3:
        return 1e3, "mm"
    if top >= 1e-6 or top == 0:
        return 1e6, "µm"
    return 1e9, "nm"


@styled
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

    shown = Shown(units)
    count = response.x.size
    rows, _ = grid_shape(count, 3)
    figure = new_figure(2.5 * rows + 0.4)
    axes = panel_axes(figure, count, 3, subplot_kw={"projection": "polar"})
    colors = curve_colors(count)
    for p, ax in enumerate(cast("list[PolarAxes]", axes)):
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
    suptitle(figure, "polar plot of the unbalance response W (forward whirl), peaks marked")
    return figure
