"""Bode and Nyquist figures of a frequency response (:mod:`rotorbeam.analysis.frf`).

Like :mod:`rotorbeam.plotting` (whose style, phase unwrapping and saving these use),
each function draws what the analysis returned and computes no physics; it returns a
:class:`matplotlib.figure.Figure` made without pyplot, drawn inside
``matplotlib.rc_context(STYLE)``. matplotlib is imported when a function is called.

>>> import rotorbeam as rb
>>> from rotorbeam.frf_plots import bode
>>> h = rb.frf(rotor, speed=500.0, inputs=(0.6, "y"), outputs=0.1,
...            frequencies=np.linspace(0, 3000, 601))  # doctest: +SKIP
>>> bode(h).savefig("frf.png")  # doctest: +SKIP
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.curves import unwrapped_phase
from rotorbeam.plotting import STYLE

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from rotorbeam.analysis.frf import FrequencyResponse

__all__ = ["bode", "nyquist"]

_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def _entries(result: FrequencyResponse, outputs, inputs) -> list[tuple[int, int, int, str]]:
    """(output, direction, input, label) of every curve drawn."""
    outputs = range(len(result.outputs)) if outputs is None else [n - 1 for n in outputs]
    inputs = range(len(result.inputs)) if inputs is None else [n - 1 for n in inputs]
    entries = []
    for k in inputs:
        source = result.inputs[k]
        for p in outputs:
            target = result.outputs[p]
            for d, axis in enumerate("yz"):
                if not np.any(result.values[:, p, d, k] != 0):
                    continue  # an exact zero (no coupling): nothing to draw
                what = "slope" if target.kind == "slope" else "w"
                entries.append(
                    (
                        p,
                        d,
                        k,
                        f"{what}_{axis}({target.x:g} m) / {source.kind[0].upper()}_"
                        f"{source.direction}({source.x:g} m)",
                    )
                )
    return entries


def bode(
    result: FrequencyResponse,
    *,
    outputs: list[int] | None = None,
    inputs: list[int] | None = None,
    title: str = "",
) -> Figure:
    """Bode plot: ``|H|`` (log scale) and its phase (deg, unwrapped) over frequency.

    Parameters
    ----------
    result : FrequencyResponse
        From :func:`rotorbeam.frf`.
    outputs, inputs : list of int, optional
        Which outputs and inputs to draw (numbered from 1; default all). Entries that are
        zero at every frequency (no coupling) are left out.
    title : str
        The figure's title (default: what it shows).
    """
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    with rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(7.0, 5.0), layout="constrained")
        ax, bx = figure.subplots(2, 1, sharex=True, height_ratios=[1.6, 1])
        for n, (p, d, k, label) in enumerate(_entries(result, outputs, inputs)):
            values = result.values[:, p, d, k]
            color = _COLORS[n % len(_COLORS)]
            ax.plot(result.frequency, np.abs(values), color=color, label=label)
            phase = unwrapped_phase(np.angle(values)[:, None], np.abs(values)[:, None])[:, 0]
            bx.plot(result.frequency, phase, color=color, linewidth=0.9)
        ax.set_yscale("log")
        ax.set_ylabel(f"|{result.quantity}| [{result.units}]")
        ax.legend(loc="best", fontsize=7)
        bx.set_ylabel("phase [deg]")
        bx.set_xlabel("excitation frequency ω [rad/s]")
        figure.suptitle(
            title or f"{result.quantity} at spin {result.speed:.6g} rad/s",
            x=0.01,
            ha="left",
            fontsize=9.5,
        )
    return figure


def nyquist(
    result: FrequencyResponse,
    *,
    outputs: list[int] | None = None,
    inputs: list[int] | None = None,
    title: str = "",
) -> Figure:
    """Nyquist plot: ``Im H`` against ``Re H``, one curve an entry (arguments: :func:`bode`)."""
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    with rc_context(STYLE):  # type: ignore[arg-type]  # rcParams keys as str
        figure = Figure(figsize=(5.5, 5.0), layout="constrained")
        ax = figure.subplots()
        for n, (p, d, k, label) in enumerate(_entries(result, outputs, inputs)):
            values = result.values[:, p, d, k]
            color = _COLORS[n % len(_COLORS)]
            ax.plot(values.real, values.imag, color=color, label=label)
            ax.plot(values.real[:1], values.imag[:1], "o", color=color, markersize=3)
        ax.axhline(0.0, color="0.7", linewidth=0.6)
        ax.axvline(0.0, color="0.7", linewidth=0.6)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"Re {result.quantity} [{result.units}]")
        ax.set_ylabel(f"Im {result.quantity} [{result.units}]")
        ax.legend(loc="best", fontsize=7)
        figure.suptitle(
            title or f"{result.quantity} at spin {result.speed:.6g} rad/s (dot: lowest ω)",
            x=0.01,
            ha="left",
            fontsize=9.5,
        )
    return figure
