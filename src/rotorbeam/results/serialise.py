"""The one serialiser: a result as a JSON-ready document, SI, with its units.

:func:`document` turns any :class:`~rotorbeam.results.tabular.Tabular` result into a
``dict`` that :func:`json.dumps` writes with ``allow_nan=False``. The command line's
``--json`` and the report's ``report.json`` are made of it; nothing else in the
package turns numbers into JSON.

The document, key by key, in this order:

- ``"title"``: what the result is (the result's :class:`DataSpec` title);
- the command's context (the model, the position asked for), if given;
- every coordinate and variable of the result under its own name: an array as
  nested lists, one level per dimension, in the order its ``"dims"`` entry says
  (``"speed": [...]``, ``"amplitude": [[...], ...]`` over speed then position);
- every scalar attribute (the method, the solver, a single speed, ...);
- the results it is made of (:attr:`DataSpec.parts`: an assessment's modes), each a
  document of its own (its own ``"units"``), a list of them, or ``null``;
- ``"dims"``: the dimensions of each array, ``{"amplitude": ["speed", "position"]}``
  (``select`` takes one index along a dimension: ``{"position": 0}`` leaves
  ``"amplitude": ["speed"]`` and a scalar ``"x"``);
- ``"units"``: the SI unit of every quantity in the document (``"1"`` for a pure
  number; text and flags have none);
- ``"warnings"``: what the analysis warned about, each once, in plain words.

Numbers are floats (integers stay integers), written in full precision so that
they read back as the same doubles. What JSON cannot hold is written so:

- NaN ("no value": a mode that is not there, a peak not found) is ``null``;
- an unbounded value is the string ``"inf"`` or ``"-inf"`` (the response of an
  undamped rotor at a critical speed), as in the report's data files;
- a complex array ``W`` is two keys, ``"W_real"`` and ``"W_imag"``, with the same
  unit and dimensions, exactly as the CSV and netCDF files write it
  (:meth:`Tabular.save`): ``W = W_real + 1j * W_imag``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from rotorbeam.results.tabular import Tabular, Variable

__all__ = ["document", "documents", "json_array", "json_value"]


def json_value(value: object) -> Any:
    """One value as JSON holds it: NaN ``None``, ``+-inf`` ``"inf"``/``"-inf"``,
    numpy scalars as Python numbers, arrays and tuples as lists, mappings (and named
    tuples) as objects, a result (:class:`Tabular`) as its :func:`document`. A complex
    scalar is ``[real, imag]``: arrays of them are split by :func:`document` instead."""
    if value is None or isinstance(value, str | bool):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        value = float(value)
        if math.isnan(value):
            return None
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return value
    if isinstance(value, complex | np.complexfloating):
        return [json_value(value.real), json_value(value.imag)]
    if isinstance(value, np.ndarray):
        return json_array(value)
    if isinstance(value, Tabular):  # a result inside: its own document
        return document(value)
    as_dict = getattr(value, "_asdict", None)  # a named tuple: an object
    if callable(as_dict):
        return {str(k): json_value(v) for k, v in as_dict().items()}
    if isinstance(value, Mapping):
        return {str(k): json_value(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_value(v) for v in value]
    raise TypeError(f"no JSON form for {type(value).__name__} {value!r}")


def json_array(values: object) -> Any:
    """A real array as nested lists (a 0-d array: one value), NaN ``None``, ``+-inf``
    ``"inf"``/``"-inf"``; exact (every double as Python's float of it)."""
    array = np.asarray(values)
    if np.iscomplexobj(array):
        raise TypeError("a complex array is split into _real and _imag (document)")
    if array.dtype.kind == "f":
        if np.all(np.isfinite(array)):
            return array.tolist()
        cells = array.astype(object)
        cells[np.isnan(array)] = None
        cells[array == np.inf] = "inf"
        cells[array == -np.inf] = "-inf"
        return cells.tolist()
    if array.dtype.kind in "biuU":
        return array.tolist()
    return json_value(array.tolist())  # objects: each one by json_value


def _parts(name: str, var: Variable):
    """``(name, values)`` of a variable, a complex one as ``name_real``, ``name_imag``."""
    values = np.asarray(var.values)
    if np.iscomplexobj(values):
        yield f"{name}_real", values.real
        yield f"{name}_imag", values.imag
    else:
        yield name, values


def _selected(var: Variable, select: Mapping[str, int]) -> Variable:
    """``var`` at the chosen index of each dimension in ``select`` it runs along."""
    values, dims = np.asarray(var.values), var.dims
    for dim, index in select.items():
        if dim in dims:
            values = np.take(values, index, axis=dims.index(dim))
            dims = tuple(d for d in dims if d != dim)
    return Variable(dims, values, var.unit, var.description)


def document(
    result: Tabular,
    context: Mapping[str, object] | None = None,
    context_units: Mapping[str, str] | None = None,
    *,
    select: Mapping[str, int] | None = None,
) -> dict[str, Any]:
    """``result`` as a JSON-ready document, SI, with its units and warnings.

    Parameters
    ----------
    result : Tabular
        Any result of the package.
    context : mapping, optional
        What the caller adds about the run (the model's name, the machine's speeds):
        written as :func:`json_value` writes it, after the title.
    context_units : mapping of str to str, optional
        The units of the context's quantities (``{"x": "m"}``); of the quantities in a
        context object, under their own names (``{"mcs": "rad/s"}``).
    select : mapping of str to int, optional
        One index along a dimension (``{"position": 0}``: the response at its first
        position): every array along it is taken there and loses that dimension (the
        coordinates along it become scalars).

    Returns
    -------
    dict
        The document (module docstring): ``"title"``, the context, the arrays and the
        scalars under their own names, ``"dims"``, ``"units"`` and ``"warnings"``.

    Raises
    ------
    ValueError
        If two entries would take the same key (a context name that is also a
        variable, a complex ``W`` next to a ``W_real``).
    """
    spec = result.data_spec()
    out: dict[str, Any] = {"title": spec.title}
    dims: dict[str, list[str]] = {}
    units: dict[str, str] = {}

    def put(key: str, value: object, unit: str | None) -> None:
        if key in out or key in ("dims", "units", "warnings"):
            raise ValueError(f"document of {type(result).__name__}: key {key!r} twice")
        out[key] = value
        if unit:
            units[key] = unit

    for key, value in (context or {}).items():
        put(key, json_value(value), None)
    units.update(context_units or {})
    for name, var in [*spec.coords.items(), *spec.data.items()]:
        var = _selected(var, select or {})
        for key, values in _parts(name, var):
            put(key, json_array(values), var.unit or None)
            if values.ndim:
                dims[key] = list(var.dims)
    for name, value in spec.attrs.items():
        put(name, json_value(value), spec.attr_units.get(name))
    for name, part in spec.parts.items():
        if part is None:
            put(name, None, None)
        elif isinstance(part, Tabular):
            put(name, document(part), None)
        else:
            put(name, [document(p) for p in part], None)  # type: ignore[attr-defined]
    out["dims"] = dims
    out["units"] = units
    out["warnings"] = [" ".join(str(w).split()) for w in getattr(result, "warnings", ())]
    return out


def documents(
    key: str,
    results: Sequence[Tabular],
    context: Mapping[str, object] | None = None,
    context_units: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """Several results of one kind (the mode shapes at the critical speeds) as one
    document: ``"title"``, the context, ``key``: the list of their documents (each with
    its own units), ``"units"`` (the context's) and ``"warnings"`` (all of them, each
    once)."""
    parts = [document(r) for r in results]
    said = list(dict.fromkeys(w for part in parts for w in part["warnings"]))
    out: dict[str, Any] = {"title": f"{len(parts)} {key}"}
    out |= {k: json_value(v) for k, v in (context or {}).items()}
    if key in out:
        raise ValueError(f"documents: key {key!r} twice")
    out[key] = parts
    return out | {"units": dict(context_units or {}), "warnings": said}
