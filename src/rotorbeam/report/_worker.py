"""What a drawing process of the report imports before it is given any figure.

:func:`rotorbeam.report.build.build_report` draws the figures in a pool of worker
processes. Where the platform has the "forkserver" start method, the pool's fork
server imports this module once, while the analyses run in the parent; every worker
is then forked from it with matplotlib, the plotting module and the report's figure
code already imported and warmed up (fonts loaded, the mathtext parser built), so no
worker pays for that again. Elsewhere ("spawn") each worker imports it on start.

Only drawing processes import this module. The warm-up figure is drawn inside
:data:`rotorbeam.plotting.STYLE`'s ``rc_context`` into memory and dropped; then
every object so far is moved out of the garbage collector's reach
(:func:`gc.freeze`), so that the collections of a forked worker neither scan the
fork server's imports again nor copy the memory pages they share with it.

A figure makes and drops hundreds of thousands of small objects (artists,
transforms, paths): with Python's default thresholds the collector ran about 300
times over the paper rotor's figures, a tenth of their drawing time. A drawing
process collects far less often (:mod:`rotorbeam._gc`; the figures' garbage cycles
are still collected, after a figure or two); only drawing processes, which import
this module, do so for good.
"""

from __future__ import annotations

import gc
import io
from typing import Any

# No collection while matplotlib is imported and warmed up (a tenth of that time); its
# objects are frozen below, the collector enabled again after.
gc.disable()

import matplotlib.backends.backend_agg  # noqa: E402, F401
import matplotlib.backends.backend_svg  # noqa: E402, F401

import rotorbeam.plotting  # noqa: E402
import rotorbeam.report.figures  # noqa: E402, F401
from rotorbeam._gc import set_few_collections  # noqa: E402

__all__ = ["warm_up"]


def warm_up() -> None:
    """Draw a small figure (a log axis, a legend, mathtext) as PNG and SVG in memory."""
    import matplotlib

    style: dict[Any, Any] = rotorbeam.plotting.STYLE  # matplotlib's keys are Literals
    with matplotlib.rc_context(style):
        figure = rotorbeam.plotting.new_figure(1.0, 2.0)
        ax = figure.subplots()
        ax.plot([1.0, 10.0], [1e-6, 1e-3], label="Ω [rad/s]")
        ax.set_yscale("log")
        ax.legend()
        for fmt in ("png", "svg"):
            figure.savefig(io.BytesIO(), format=fmt)


warm_up()
set_few_collections()
gc.enable()
