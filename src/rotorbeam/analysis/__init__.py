"""Analyses built on the exact solvers: response, stresses, critical speeds, whirl, modes."""

from rotorbeam.analysis.campbell import Campbell, campbell
from rotorbeam.analysis.characteristic import Characteristic, characteristic
from rotorbeam.analysis.critical import CriticalSpeeds, critical_speeds
from rotorbeam.analysis.modes import ModeShape, critical_mode_shapes, mode_shape
from rotorbeam.analysis.peaks import ResonancePeaks, resonance_peaks, resonance_peaks_at
from rotorbeam.analysis.response import shaft_response, unbalance_response
from rotorbeam.analysis.stability import Level1Stability, level1_stability
from rotorbeam.analysis.stress import shaft_stresses
from rotorbeam.analysis.ucs import CriticalSpeedMap, critical_speed_map
from rotorbeam.analysis.whirl import Whirl, WhirlSet, whirl_frequencies

__all__ = [
    "CriticalSpeedMap",
    "Level1Stability",
    "ResonancePeaks",
    "critical_speed_map",
    "level1_stability",
    "resonance_peaks",
    "resonance_peaks_at",
    "Campbell",
    "Characteristic",
    "CriticalSpeeds",
    "ModeShape",
    "Whirl",
    "WhirlSet",
    "campbell",
    "characteristic",
    "critical_mode_shapes",
    "critical_speeds",
    "mode_shape",
    "shaft_response",
    "shaft_stresses",
    "unbalance_response",
    "whirl_frequencies",
]
