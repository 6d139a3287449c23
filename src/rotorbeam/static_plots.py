"""The static line drawn (:func:`rotorbeam.analysis.static_line.static_line`).

Like :mod:`rotorbeam.plotting` (whose style this uses) it draws what the analysis
returned and computes nothing; the figure is made without pyplot, inside
``matplotlib.rc_context(STYLE)``, and matplotlib is imported when it is called.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.plotting import STYLE

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from rotorbeam.analysis.static_line import StaticLine

__all__ = ["static_line_figure"]


def static_line_figure(line: StaticLine, *, title: str = "") -> Figure:
    """Deflection, bending moment and bending stress along the shaft, in ``y`` and ``z``,
    with the bearings marked and their loads in the legend.

    Parameters
    ----------
    line : StaticLine
        From :func:`rotorbeam.static_line`.
    title : str
        The figure's title (default: what it shows).
    """
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    with rc_context(STYLE):
        figure = Figure(figsize=(7.0, 6.0), layout="constrained")
        axes = figure.subplots(3, 1, sharex=True)
        for i, (axis, color) in enumerate((("y", "#1f77b4"), ("z", "#d62728"))):
            if np.any(line.deflection[:, i] != 0):
                axes[0].plot(line.x, line.deflection[:, i], color=color, label=f"w_{axis}")
            if np.any(line.moment[:, i] != 0):
                axes[1].plot(line.x, line.moment[:, i], color=color, label=f"M_{axis}")
        axes[2].plot(line.x, line.stress / 1e6, color="0.2", label="|M| / W_b")
        for n, (x, load) in enumerate(zip(line.bearing_x, line.bearing_load, strict=True)):
            for ax in axes:
                ax.axvline(x, color="0.6", linewidth=0.8, linestyle=":")
            axes[0].plot(
                [x], [line.bearing_deflection[n, 1]], "^", color="0.3", markersize=5,
                label=f"B{n + 1}: {load:.4g} N",
            )  # fmt: skip
        axes[0].set_ylabel("deflection [m]")
        axes[1].set_ylabel("bending moment [N m]")
        axes[2].set_ylabel("bending stress [MPa]")
        axes[2].set_xlabel("x [m]")
        for ax in axes:
            ax.legend(loc="best", fontsize=7)
        g = line.gravity
        figure.suptitle(
            title or f"static line under gravity ({g[0]:.4g}, {g[1]:.4g}) m/s^2 (y, z)",
            x=0.01,
            ha="left",
            fontsize=9.5,
        )
    return figure
