"""Results: plain immutable objects holding numpy arrays and their grid, and what
they are as data.

Every result type of the package is :class:`Tabular`: it describes its arrays once
(:meth:`Tabular.data_spec`, a :class:`DataSpec` of :class:`Variable` s with their SI
units), and from that come its short ``repr``, ``to_dataframe()``, ``to_xarray()``,
``save(path)`` and its JSON document, :func:`document` (the one serialiser, used by
the command line's ``--json`` and the report's data files).

Modules: :mod:`~rotorbeam.results.tabular` (the vocabulary), :mod:`~rotorbeam.results.
serialise` (the document), :mod:`~rotorbeam.results.shaft` (the response and the
stresses along the shaft), :mod:`~rotorbeam.results.roots` (how complete a root search
is). The result types of the analyses live beside them in :mod:`rotorbeam.analysis`,
:mod:`rotorbeam.torsion` and :mod:`rotorbeam.api684`.
"""

from rotorbeam.results.roots import NOT_CHECKED, RootCount
from rotorbeam.results.serialise import document, documents, json_array, json_value
from rotorbeam.results.shaft import ShaftResponse, StressDistribution
from rotorbeam.results.tabular import (
    DataSpec,
    Tabular,
    Variable,
    grid_parts,
    listing,
    position_coords,
)

__all__ = [
    "NOT_CHECKED",
    "DataSpec",
    "RootCount",
    "ShaftResponse",
    "StressDistribution",
    "Tabular",
    "Variable",
    "document",
    "documents",
    "grid_parts",
    "json_array",
    "json_value",
    "listing",
    "position_coords",
]
