"""Figures of rotors and of analysis results, with matplotlib.

Every function takes results the analyses returned and draws them: nothing here
computes physics (the numbers behind the curves are :mod:`rotorbeam.curves`', the
labels' :mod:`rotorbeam.labels`'). Each returns a :class:`matplotlib.figure.Figure`
made without pyplot (no global figure manager, no backend switch);
:func:`save_figure` writes it as PNG and SVG. matplotlib is imported when a function
is called, not when rotorbeam is, and every figure is drawn and saved inside
``matplotlib.rc_context(STYLE)``, so nothing global changes.

The figures by family: :mod:`~rotorbeam.plotting.rotor` (the rotor to scale),
:mod:`~rotorbeam.plotting.campbell` (Campbell diagram, stability),
:mod:`~rotorbeam.plotting.response` (Bode, dB, polar), :mod:`~rotorbeam.plotting.orbits`,
:mod:`~rotorbeam.plotting.shaft` (deflection, mode shapes and stresses along the
shaft), :mod:`~rotorbeam.plotting.bearings` (bearing coefficients),
:mod:`~rotorbeam.plotting.api684` (critical speed map, Level I stability); the style
they share, the axis helpers and :func:`save_figure` are
:mod:`~rotorbeam.plotting.style`'s.

>>> import rotorbeam as rb
>>> from rotorbeam import plotting
>>> rotor = rb.load_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> figure = plotting.rotor_figure(rotor)  # doctest: +SKIP
>>> plotting.save_figure(figure, "rotor")  # rotor.png, rotor.svg  # doctest: +SKIP
"""

from rotorbeam.curves import PHASE_FLOOR, aligned_shape, branch_runs, unwrapped_phase
from rotorbeam.display import RPM
from rotorbeam.labels import branch_labels, plain_number
from rotorbeam.plotting.api684 import critical_speed_map_figure, level1_figure
from rotorbeam.plotting.bearings import (
    COEFFICIENT_GROUPS,
    ENTRY_COLORS,
    ENTRY_STYLES,
    bearing_coefficients_figure,
)
from rotorbeam.plotting.campbell import (
    API_MINIMUM_LOG_DEC,
    BRANCH_COLORS,
    MIXED,
    UNSTABLE,
    WHIRL_STYLES,
    branch_colors,
    campbell_figure,
    stability_figure,
)
from rotorbeam.plotting.orbits import (
    CIRCLE,
    ORBIT_ARROW,
    ORBIT_POINTS,
    WHIRL_COLORS,
    WHIRL_NAMES,
    orbit_figure,
)
from rotorbeam.plotting.response import bode_figure, polar_figure, response_db_figure
from rotorbeam.plotting.rotor import rotor_figure
from rotorbeam.plotting.shaft import mode_shapes_figure, shaft_response_figure, stress_figure
from rotorbeam.plotting.style import (
    BACKWARD,
    BAND,
    BEARING,
    COLORS,
    DISK,
    FORMATS,
    FORWARD,
    LENGTH_LABELS,
    LIGHT_COLORS,
    MIXED_MODE,
    SHAFT,
    SPLIT,
    STYLE,
    WIDTH,
    Shown,
    curve_colors,
    new_figure,
    save_figure,
)

__all__ = [
    # the figures
    "bearing_coefficients_figure",
    "bode_figure",
    "campbell_figure",
    "critical_speed_map_figure",
    "level1_figure",
    "mode_shapes_figure",
    "orbit_figure",
    "polar_figure",
    "response_db_figure",
    "rotor_figure",
    "shaft_response_figure",
    "stability_figure",
    "stress_figure",
    "save_figure",
    # the style the report's interactive figures and other figures share
    "API_MINIMUM_LOG_DEC",
    "BACKWARD",
    "BAND",
    "BEARING",
    "BRANCH_COLORS",
    "CIRCLE",
    "COEFFICIENT_GROUPS",
    "COLORS",
    "DISK",
    "ENTRY_COLORS",
    "ENTRY_STYLES",
    "FORMATS",
    "FORWARD",
    "LENGTH_LABELS",
    "LIGHT_COLORS",
    "MIXED",
    "MIXED_MODE",
    "ORBIT_ARROW",
    "ORBIT_POINTS",
    "SHAFT",
    "SPLIT",
    "STYLE",
    "UNSTABLE",
    "WHIRL_COLORS",
    "WHIRL_NAMES",
    "WHIRL_STYLES",
    "WIDTH",
    "Shown",
    "branch_colors",
    "curve_colors",
    "new_figure",
    # defined outside plotting (rotorbeam.curves, rotorbeam.labels, rotorbeam.display),
    # importable from here as before
    "PHASE_FLOOR",
    "RPM",
    "aligned_shape",
    "branch_labels",
    "branch_runs",
    "plain_number",
    "unwrapped_phase",
]
