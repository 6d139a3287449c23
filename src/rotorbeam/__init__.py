"""rotorbeam: exact rotordynamics of multi-step Timoshenko rotors.

The method of Kandouci, Adjal, Hamdi Cherif and Tayeb (J. Vibration and Control,
2024): every uniform shaft segment is solved exactly, disks, bearings and section
changes are joined by one station rule, and the whole rotor is solved either by
the paper's chain of coefficient transfer matrices or by a stable banded
assembly. No mesh.

Pipeline: model (:mod:`rotorbeam.model`, :mod:`rotorbeam.io`) -> layout of
stations and fields (:mod:`rotorbeam.layout`) -> exact field solution
(:mod:`rotorbeam.field`) -> station rule (:mod:`rotorbeam.station`) -> solvers
(:mod:`rotorbeam.solvers`) -> analyses (:mod:`rotorbeam.analysis`) -> results
(:mod:`rotorbeam.results`) -> plots, report and command line.

>>> import rotorbeam as rb
>>> rotor = rb.load_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> response = rb.unbalance_response(rotor, [100.0, 437.0], at=[0.1])  # doctest: +SKIP
"""

from rotorbeam import notebook as notebook  # registers the HTML of rotors and results
from rotorbeam.analysis import (
    Campbell,
    Characteristic,
    CriticalSpeedMap,
    CriticalSpeeds,
    Level1Stability,
    ModeShape,
    ResonancePeaks,
    Whirl,
    WhirlSet,
    campbell,
    characteristic,
    critical_mode_shapes,
    critical_speed_map,
    critical_speeds,
    level1_stability,
    mode_shape,
    resonance_peaks,
    resonance_peaks_at,
    shaft_response,
    shaft_stresses,
    unbalance_response,
    whirl_frequencies,
)
from rotorbeam.analysis.campbell import Crossing
from rotorbeam.analysis.forced import ForcedResponse, forced_response
from rotorbeam.analysis.frf import FrequencyResponse, frf
from rotorbeam.analysis.static_line import StaticLine, static_line
from rotorbeam.analysis.ucs import MapIntersection
from rotorbeam.api684 import Check, ModeChecks, SeparationMargins, separation_margins
from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.forces import Force
from rotorbeam.io import dump_model, load_model, parse_model, parse_model_file, read_model
from rotorbeam.layout import Layout, layout
from rotorbeam.machine import Machine, Stage, anticipated_cross_coupling, machine_from_table
from rotorbeam.model import Bearing, Disk, Layer, Material, Rotor, Segment
from rotorbeam.model_file import ModelFile
from rotorbeam.readers.ross import from_ross, read_ross
from rotorbeam.report_options import ReportOptions
from rotorbeam.results import RootCount, ShaftResponse, StressDistribution
from rotorbeam.torsion import NaturalFrequencies, Shaft, Train, axial, load_train, torsional

__version__ = "0.1.0"

__all__ = [
    # results (rotorbeam.results and the analyses' result types)
    "Campbell",
    "Characteristic",
    "Check",
    "CriticalSpeedMap",
    "CriticalSpeeds",
    "Crossing",
    "ForcedResponse",
    "FrequencyResponse",
    "Level1Stability",
    "MapIntersection",
    "ModeChecks",
    "ModeShape",
    "ResonancePeaks",
    "RootCount",
    "SeparationMargins",
    "Whirl",
    "WhirlSet",
    # output units
    "DisplayUnits",
    "parse_units",
    "Machine",
    "Stage",
    "anticipated_cross_coupling",
    "critical_speed_map",
    "level1_stability",
    "machine_from_table",
    "resonance_peaks",
    "resonance_peaks_at",
    "separation_margins",
    "campbell",
    "characteristic",
    "critical_mode_shapes",
    "critical_speeds",
    "mode_shape",
    "whirl_frequencies",
    "Bearing",
    "Disk",
    "Force",
    "Layer",
    "Layout",
    "Material",
    "ModelFile",
    "ReportOptions",
    "Rotor",
    "RotorbeamError",
    "RotorbeamWarning",
    "Segment",
    "ShaftResponse",
    "StaticLine",
    "StressDistribution",
    "dump_model",
    "forced_response",
    "frf",
    "from_ross",
    "layout",
    "load_model",
    "parse_model",
    "parse_model_file",
    "read_model",
    "read_ross",
    "shaft_response",
    "shaft_stresses",
    "static_line",
    "unbalance_response",
    # torsional and axial vibration (rotorbeam.torsion)
    "NaturalFrequencies",
    "Shaft",
    "Train",
    "axial",
    "load_train",
    "torsional",
]
