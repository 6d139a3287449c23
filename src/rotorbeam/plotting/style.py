"""The style every figure shares: colours, line styles, sizes, axis helpers, saving.

matplotlib is imported when a function is called, not when this module is: every
figure is drawn (:func:`styled`) and saved (:func:`save_figure`) inside
``matplotlib.rc_context(STYLE)``, so nothing global changes.
"""

from __future__ import annotations

import colorsys
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.display import AMPLITUDE_UNITS, RPM, DisplayUnits
from rotorbeam.labels import length_scale

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

__all__ = [
    "BACKWARD",
    "BAND",
    "BEARING",
    "COLORS",
    "DISK",
    "FORMATS",
    "FORWARD",
    "LENGTH_LABELS",
    "LIGHT_COLORS",
    "MIXED_MODE",
    "RPM_FUNCTIONS",
    "SHAFT",
    "SPLIT",
    "STYLE",
    "WIDTH",
    "Shown",
    "add_rpm_axis",
    "critical_lines",
    "curve_colors",
    "grid_shape",
    "legend_beside",
    "log_scale",
    "new_figure",
    "operating_band",
    "panel_axes",
    "save_figure",
    "styled",
    "suptitle",
]

#: The files :func:`save_figure` writes by default.
FORMATS = ("png", "svg")
#: Width of every figure, inches (the report's column at 150 dpi).
WIDTH = 7.5
COLORS = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#7f7f7f",
    "#bcbd22",
)
#: Lighter companions of :data:`COLORS` (matplotlib's tab20), for more curves than 10.
LIGHT_COLORS = (
    "#aec7e8",
    "#ff9896",
    "#98df8a",
    "#c5b0d5",
    "#ffbb78",
    "#c49c94",
    "#f7b6d2",
    "#9edae5",
    "#c7c7c7",
    "#dbdb8d",
)


def curve_colors(count: int) -> list[str]:
    """``count`` distinct colours for the curves of one plot: :data:`COLORS`, then
    their lighter companions, then hues spaced evenly around the colour wheel."""
    palette = list(COLORS) + list(LIGHT_COLORS)
    if count <= len(palette):
        return palette[:count]
    return [
        "#{:02x}{:02x}{:02x}".format(
            *(round(255 * c) for c in colorsys.hsv_to_rgb(k / count, 0.75, 0.8))
        )
        for k in range(count)
    ]


FORWARD: dict[str, Any] = dict(color="#1f77b4", linestyle="-")
BACKWARD: dict[str, Any] = dict(color="#d62728", linestyle="--")
MIXED_MODE: dict[str, Any] = dict(color="#9467bd", linestyle=":")
SHAFT = "#b8c4d0"
DISK = "#5a6b7d"
BEARING = "#2ca02c"
BAND: dict[str, Any] = dict(color="#f0c040", alpha=0.18, linewidth=0)
#: The forward and backward circular components of an elliptic orbit in the Bode plot.
SPLIT: dict[str, dict[str, Any]] = {
    "forward": dict(linewidth=0.7, linestyle="-."),
    "backward": dict(linewidth=0.7, linestyle=":"),
}

#: The local matplotlib style of every figure (applied with ``rc_context``).
STYLE: dict[str, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    # Titles sit at a fixed height: matplotlib's automatic placement measures every
    # tick label again at each draw (a third of the time of a grid of panels).
    # Figures with a second speed axis on top put their title in the suptitle.
    "axes.titley": 1.0,
    "axes.titlepad": 4.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "axes.axisbelow": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.2,
    "lines.markersize": 5.0,
    "legend.frameon": False,
    "figure.dpi": 100.0,
    "savefig.dpi": 150.0,
    "svg.fonttype": "path",
    "svg.hashsalt": "rotorbeam",
}


def styled(function: Callable[..., Figure]) -> Callable[..., Figure]:
    """Decorator of every figure function: draw inside ``rc_context(STYLE)``."""

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Figure:
        import matplotlib

        with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # keys: a Literal
            return function(*args, **kwargs)

    return wrapper


def new_figure(height: float, width: float = WIDTH) -> Figure:
    """A figure ``width`` by ``height`` inches with matplotlib's constrained layout,
    made without pyplot (no figure manager, no backend switch)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def suptitle(figure: Figure, text: str) -> None:
    """The figure's title, at its top left, in the size of every figure's title."""
    figure.suptitle(text, x=0.01, ha="left", fontsize=9.5)


def legend_beside(ax: Axes, x: float = 1.01) -> None:
    """The axes' legend outside it, to its right, its top at the axes' top."""
    ax.legend(loc="upper left", bbox_to_anchor=(x, 1.0), borderaxespad=0.0)


def grid_shape(count: int, columns: int = 2) -> tuple[int, int]:
    """Rows and columns of a grid of ``count`` panels at most ``columns`` wide."""
    columns = max(1, min(columns, count))
    return math.ceil(count / columns), columns


def panel_axes(figure: Figure, count: int, columns: int = 2, **kwargs: Any) -> list[Axes]:
    """``count`` axes in a grid (:func:`grid_shape`), the cells left over hidden;
    ``kwargs`` go to ``Figure.subplots`` (``sharex``, ``subplot_kw``)."""
    rows, cols = grid_shape(count, columns)
    axes = figure.subplots(rows, cols, squeeze=False, **kwargs).ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    return list(axes[:count])


def _in_rpm(speed: ArrayLike) -> np.ndarray:
    return np.asarray(speed, dtype=float) / RPM


def _from_rpm(rpm: ArrayLike) -> np.ndarray:
    return np.asarray(rpm, dtype=float) * RPM


#: rad/s to rpm and back: the ``functions`` of a secondary speed axis in rpm.
RPM_FUNCTIONS = (_in_rpm, _from_rpm)

#: How a length unit of :mod:`rotorbeam.display` is written on an axis.
LENGTH_LABELS = {"m": "m", "mm": "mm", "um": "µm", "mil": "mil"}


@dataclass(frozen=True)
class Shown:
    """What the axes of one figure show: SI values in, values in the display units out.

    ``units`` None is the figures' own units (speeds in rad/s, amplitudes in m, phases
    in deg, lengths in µm, mm or nm by their size), the default of every function;
    a :class:`~rotorbeam.display.DisplayUnits` gives speeds and frequencies in its speed
    unit, amplitudes in its amplitude unit as 0-peak or peak-to-peak, phases in its
    phase unit. Lengths (orbit coordinates, deflections) are coordinates, not
    amplitudes: in the amplitude unit without the peak-to-peak factor, or, with m, in
    µm, mm or nm by their size (as the report's interactive figures show them).
    Positions along the shaft stay in m and stresses in MPa.
    """

    units: DisplayUnits | None = None

    @property
    def chosen(self) -> DisplayUnits:
        return DisplayUnits() if self.units is None else self.units

    def speed(self, values: object) -> np.ndarray:
        """Speeds or frequencies, rad/s, in the speed unit."""
        return self.chosen.speed_value(values)

    def speed_label(self, name: str) -> str:
        return self.chosen.speed_label(name)

    def speed_text(self, value: float, digits: int = 6) -> str:
        """``440.297 rad/s``: a speed, rad/s, with its unit."""
        return f"{float(self.speed(value)):.{digits}g} {self.chosen.speed}"

    @property
    def rpm_axis(self) -> bool:
        """A second speed axis in rpm beside rad/s (as the tables' rpm column)."""
        return self.chosen.speed == "rad/s"

    def amplitude(self, values: object) -> np.ndarray:
        """0-peak amplitudes, m, in the amplitude unit and measure."""
        if self.units is None:
            return np.asarray(values, dtype=float)
        return self.units.amplitude_value(values)

    def amplitude_label(self, name: str) -> str:
        return f"{name} [m]" if self.units is None else self.units.amplitude_label(name)

    def length(self, values: object) -> tuple[float, str]:
        """Scale (per m) and unit of lengths of the size of ``values``, m."""
        if self.units is None or self.units.amplitude == "m":
            return length_scale(np.asarray(values, dtype=float))
        return 1.0 / AMPLITUDE_UNITS[self.units.amplitude], LENGTH_LABELS[self.units.amplitude]

    def peak_scale(self, values: object) -> tuple[float, str]:
        """Scale (per m, 0-peak) and unit of amplitudes on a linear axis sized to
        ``values`` (a polar plot's radius): the length unit, times 2 for peak-to-peak."""
        scale, unit = self.length(np.asarray(values, dtype=float) * self._measure)
        return scale * self._measure, unit if self.units is None else f"{unit} {self.units.measure}"

    @property
    def _measure(self) -> float:
        return 2.0 if self.units is not None and self.units.measure == "pk-pk" else 1.0

    def phase(self, degrees: np.ndarray) -> np.ndarray:
        """Phases in degrees, in the phase unit."""
        return degrees if self.chosen.phase == "deg" else np.radians(degrees)

    def phase_label(self, name: str) -> str:
        return self.chosen.phase_label(name)

    def operating_range(self, span: tuple[float, float] | None) -> tuple[float, float] | None:
        return None if span is None else (float(self.speed(span[0])), float(self.speed(span[1])))


def add_rpm_axis(ax: Axes, shown: Shown | None = None) -> None:
    """A second speed axis in rpm along the top (when the speeds are in rad/s)."""
    if shown is not None and not shown.rpm_axis:
        return
    top = ax.secondary_xaxis("top", functions=RPM_FUNCTIONS)
    top.set_xlabel("spin speed [rpm]")


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def log_scale(ax: Axes, which: str) -> None:
    """A log scale whose decades read ``10⁻⁶`` in plain text (superscript digits).

    matplotlib's default labels (``$10^{-6}$``) go through mathtext, a parser run for
    each label at each draw: the labels read the same and cost a tenth as much.
    """
    from matplotlib.ticker import LogFormatter

    class Decades(LogFormatter):
        def __call__(self, x, pos=None):
            text = super().__call__(x, pos)
            exponent = round(math.log10(x)) if text and x > 0 else None
            if exponent is not None and math.isclose(x, 10.0**exponent, rel_tol=1e-9):
                return "10" + str(exponent).translate(_SUPERSCRIPTS)
            return text

    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis.set_major_formatter(Decades(base=10.0))
    axis.set_minor_formatter(Decades(base=10.0, labelOnlyBase=False))


def operating_band(
    ax: Axes, operating_range: tuple[float, float] | None, label: bool = True
) -> None:
    """The operating range as a shaded band over the speed axis (none for None)."""
    if operating_range is not None:
        ax.axvspan(*operating_range, **BAND, label="operating range" if label else None)


def critical_lines(ax: Axes, speeds: Sequence[float] | np.ndarray, **kwargs: Any) -> None:
    """Dotted vertical lines at ``speeds`` (the finite ones); ``kwargs`` restyle them."""
    style: dict[str, Any] = dict(color="0.55", linewidth=0.6, linestyle=":", zorder=0)
    style.update(kwargs)
    for speed in speeds:
        if np.isfinite(speed):
            ax.axvline(speed, **style)


def save_figure(figure: Figure, stem: str | Path, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write ``figure`` as ``stem.png``, ``stem.svg`` (the formats given); returns the paths.

    Files are reproducible: no dates in their metadata, fixed SVG ids.

    The layout (matplotlib's constrained layout) is settled once, at the files'
    resolution, before the first file: the layout ``savefig`` would find in a dry-run
    draw of a PNG, so the files are the same, but each is drawn once (``savefig``
    draws a figure that has a layout engine twice, the first time for its layout).
    """
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    stem = Path(stem)
    paths = []
    engine = figure.get_layout_engine()
    canvas = figure.canvas
    if type(canvas) is FigureCanvasBase:
        # A figure made without pyplot: drawn on one Agg canvas for the layout and the
        # PNG, so that the PNG finds every text's extent measured by the layout
        # (matplotlib caches them per renderer; without a canvas of its own the layout
        # would measure on a renderer of its own, then the PNG again on another).
        FigureCanvasAgg(figure)
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]  # keys: a Literal
        try:
            if engine is not None:
                dpi = figure.get_dpi()
                resolution = matplotlib.rcParams["savefig.dpi"]
                figure.set_dpi(dpi if resolution == "figure" else float(resolution))
                try:
                    engine.execute(figure)
                finally:
                    figure.set_dpi(dpi)
                figure.set_layout_engine(None)
            for fmt in formats:
                path = stem.with_suffix(f".{fmt}")
                metadata = {"Date": None} if fmt == "svg" else {"Software": None}
                figure.savefig(path, format=fmt, metadata=metadata)
                paths.append(path)
        finally:
            figure.set_layout_engine(engine)
            figure.set_canvas(canvas)
    return paths
