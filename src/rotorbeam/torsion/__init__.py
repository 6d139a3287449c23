"""Torsional and axial vibration, exact, of single shafts and geared trains.

Each uniform segment obeys the wave equation (``G J``, ``rho J`` in torsion; ``E A``,
``rho A`` axially) and is solved exactly (:mod:`~rotorbeam.torsion.field`); disks are
point inertias (``Jp``, ``mass``), supports springs to ground (``kt``, ``kx``),
couplings springs and gear meshes ideal transformers (:mod:`~rotorbeam.torsion.network`).
The natural frequencies are bracketed by the Wittrick-Williams count
(:mod:`~rotorbeam.torsion.count`), so none is missed; the mode shapes and the forced
response come from one bounded system matrix (:mod:`~rotorbeam.torsion.system`).
Theory and sign conventions: docs/torsion.md.

>>> import rotorbeam as rb
>>> modes = rb.torsional("examples/friswell_5_9_1.toml", count=3)  # doctest: +SKIP
"""

from rotorbeam.torsion.api import as_network, as_train, axial, load, torsional
from rotorbeam.torsion.interference import InterferenceDiagram, interference_diagram
from rotorbeam.torsion.natural import NaturalFrequencies, natural_frequencies
from rotorbeam.torsion.network import Network, network
from rotorbeam.torsion.response import Excitation, ForcedResponse, forced_response
from rotorbeam.torsion.shaft import Shaft, load_shaft, parse_shaft
from rotorbeam.torsion.train import Coupling, Gear, Train, load_train, parse_train

__all__ = [
    "Coupling",
    "Excitation",
    "ForcedResponse",
    "InterferenceDiagram",
    "Gear",
    "NaturalFrequencies",
    "Network",
    "Shaft",
    "Train",
    "as_network",
    "as_train",
    "axial",
    "forced_response",
    "interference_diagram",
    "load",
    "load_shaft",
    "load_train",
    "natural_frequencies",
    "network",
    "parse_shaft",
    "parse_train",
    "torsional",
]
