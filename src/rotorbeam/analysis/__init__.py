"""Analyses built on the exact solvers: response, stresses, critical speeds, whirl, modes."""

from rotorbeam.analysis.response import shaft_response, unbalance_response
from rotorbeam.analysis.stress import shaft_stresses

__all__ = ["unbalance_response", "shaft_response", "shaft_stresses"]
