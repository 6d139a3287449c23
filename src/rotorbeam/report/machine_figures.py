"""Figures of the report's magnetic bearings and pedestals, with matplotlib.

Nothing here computes physics: each function draws results of
:func:`rotorbeam.report.collect` in the style of :mod:`rotorbeam.plotting` and returns
a :class:`matplotlib.figure.Figure` made without pyplot, in the given display units.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.analysis.magnetic import ISO_14839_ZONES, Sensitivity
from rotorbeam.analysis.pedestals import PedestalResponse
from rotorbeam.display import DisplayUnits
from rotorbeam.plotting import COLORS, STYLE, WIDTH

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["sensitivity_figure", "pedestal_figure"]


def sensitivity_figure(
    functions: Sequence[Sensitivity], *, units: DisplayUnits | None = None
) -> Figure:
    """``|S|`` of each magnetic bearing's loop over frequency (log axes), each at its
    spin speed, its peak marked, and the ISO 14839-3 zone limits A/B, B/C, C/D."""
    import matplotlib
    from matplotlib.figure import Figure

    units = units or DisplayUnits()
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(WIDTH, 3.8), layout="constrained")
        ax: Any = figure.subplots()
        for i, s in enumerate(functions):
            color = COLORS[i % len(COLORS)]
            label = f"bearing {s.bearing} at {units.speed_text(s.speed)}"
            ax.plot(units.speed_value(s.frequency), np.abs(s.S), color=color, label=label)
            ax.plot(
                float(units.speed_value(s.peak_frequency)),
                s.peak,
                "o",
                color=color,
                markersize=4,
            )
        for name, limit in zip("ABC", ISO_14839_ZONES, strict=True):
            ax.axhline(limit, color="#7f7f7f", linestyle=":", linewidth=0.8)
            ax.text(
                1.0,
                limit,
                f" {name}/{chr(ord(name) + 1)}",
                transform=ax.get_yaxis_transform(),
                va="center",
                fontsize=7,
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(units.speed_label("frequency"))
        ax.set_ylabel("|S| [-]")
        ax.legend(loc="lower right", fontsize=7)
        figure.suptitle(
            "magnetic bearings: sensitivity functions, ISO 14839-3 zone limits",
            x=0.01,
            ha="left",
            fontsize=9.5,
        )
    return figure


def pedestal_figure(response: PedestalResponse, *, units: DisplayUnits | None = None) -> Figure:
    """The semi-major axis of each pedestal's orbit over spin speed (the unbalance
    response), in the display units' amplitude and measure."""
    import matplotlib
    from matplotlib.figure import Figure

    units = units or DisplayUnits()
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(WIDTH, 3.4), layout="constrained")
        ax: Any = figure.subplots()
        speed = units.speed_value(response.speed)
        for column, number in enumerate(response.bearing):
            ax.plot(
                speed,
                units.amplitude_value(response.major[:, column]),
                color=COLORS[column % len(COLORS)],
                label=f"pedestal of bearing {int(number)} (x = {float(response.x[column]):g} m)",
            )
        ax.set_yscale("log")
        ax.set_xlabel(units.speed_label("spin speed"))
        ax.set_ylabel(units.amplitude_label(f"orbit {units.major_name}"))
        ax.legend(loc="upper right", fontsize=7)
        figure.suptitle("pedestal response to the unbalance", x=0.01, ha="left", fontsize=9.5)
    return figure
