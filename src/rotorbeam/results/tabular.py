"""Results as data: a short ``repr``, a data frame, a labelled dataset and files.

Every result type mixes in :class:`Tabular` and describes its arrays once, in
:meth:`Tabular._data`, as a :class:`DataSpec`: named dimensions (``speed``,
``position``, ``mode``, ``direction``, ...), their coordinates and the variables on
them, each with its SI unit. From that one description come

- ``repr(result)``: what it is, the size and range of its grid, its headline
  numbers, and never a whole array;
- :meth:`Tabular.to_dataframe`: a :mod:`pandas` frame, one row per point of the
  grid (a ``MultiIndex`` over several dimensions), units in ``frame.attrs["units"]``;
- :meth:`Tabular.to_xarray`: an :mod:`xarray` dataset with the named dimensions and
  ``units`` attributes;
- :meth:`Tabular.save`: a CSV file (the frame, each header ``name [unit]``) or a
  netCDF file (the dataset, through SciPy's netCDF3 writer), chosen by the suffix;
- :func:`rotorbeam.results.serialise.document`: a JSON-ready document, SI with its
  units (the command line's ``--json``).

pandas and xarray are optional (``pip install rotorbeam[data]``) and imported only
inside these methods. Neither format stores complex numbers: a complex variable
``W`` is written as ``W_real`` and ``W_imag`` (in memory, frames and datasets keep
it complex). Values are written in full precision, so a file reads back equal.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.files import atomic_write
from rotorbeam.html_display import html_of

if TYPE_CHECKING:  # optional dependencies ([data] extra)
    import pandas as pd
    import xarray as xr

__all__ = ["DataSpec", "Tabular", "Variable", "grid_parts", "listing", "position_coords"]

#: Suffixes :meth:`Tabular.save` writes.
SAVE_SUFFIXES = (".csv", ".nc")


@dataclass(frozen=True)
class Variable:
    """One named array of a result.

    Attributes
    ----------
    dims : tuple of str
        Its dimensions, one name per axis.
    values : ndarray
        The values, SI.
    unit : str
        Their unit (``"1"`` for a pure number, ``""`` for text).
    description : str
        What it is, in a few words.
    """

    dims: tuple[str, ...]
    values: np.ndarray
    unit: str
    description: str = ""


@dataclass(frozen=True)
class DataSpec:
    """What a result holds, for :class:`Tabular`.

    Attributes
    ----------
    title : str
        What the result is (``"unbalance response"``).
    dims : tuple of str
        The grid of the data frame, in order; each has a coordinate in ``coords``.
    coords : dict of str to Variable
        Coordinates: one named like each dimension, and others along them
        (``side`` along ``position``).
    data : dict of str to Variable
        The variables. Those on dimensions outside ``dims`` go to the dataset only.
    attrs : dict
        Scalars: the speed of a single-speed result, the solver, ...
    attr_units : dict of str to str
        The SI unit of each attribute that is a quantity (``{"speed": "rad/s"}``);
        text, flags and counts have none.
    parts : dict of str to Tabular, sequence of Tabular or None
        The results this one is made of (an assessment's modes, its journal loads):
        nested documents in :func:`rotorbeam.results.document`, left out of the frame
        and the dataset (each is data of its own).
    headline : str
        The headline numbers, for ``repr``.
    keep : ndarray of bool or None
        Over the grid (shape of ``dims``): False on padding (a direction with
        fewer modes than another), which the frame leaves out.
    """

    title: str
    dims: tuple[str, ...]
    coords: dict[str, Variable]
    data: dict[str, Variable]
    attrs: dict[str, object] = field(default_factory=dict)
    attr_units: dict[str, str] = field(default_factory=dict)
    parts: dict[str, object] = field(default_factory=dict)
    headline: str = ""
    keep: np.ndarray | None = None


def position_coords(x: np.ndarray, side: np.ndarray) -> dict[str, Variable]:
    """The ``position`` dimension (numbered from 1) with its ``x`` and ``side``."""
    return {
        "position": Variable(("position",), np.arange(1, x.size + 1), "1", "position number"),
        "x": Variable(("position",), x, "m", "axial position"),
        "side": Variable(("position",), side, "1", "-1 left of a station, +1 right, 0 inside"),
    }


def listing(values: object, unit: str, limit: int = 4) -> str:
    """``1, 2, 3 rad/s``: the first ``limit`` values then ``...``, for a repr."""
    values = np.atleast_1d(np.asarray(values))
    shown = ", ".join(f"{v:.6g}" for v in values[:limit])
    more = ", ..." if values.size > limit else ""
    return f"{shown or 'none'}{more} {unit}".rstrip()


def _require(name: str) -> ModuleType:
    """Import the optional ``name`` (pandas or xarray), or say how to install it."""
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError:
        raise RotorbeamError(
            f"{name} is not installed: results as data need it; "
            "pip install rotorbeam[data] (pandas and xarray)"
        ) from None


def _grid_text(spec: DataSpec) -> str:
    """``speed: 41 from 0 to 4000 rad/s, position: 3 (x from 0.1 to 0.9 m)``."""
    return ", ".join(f"{dim}: {size} {extent}".rstrip() for dim, size, extent in grid_parts(spec))


def grid_parts(spec: DataSpec) -> list[tuple[str, int, str]]:
    """Each dimension of the grid, its size and its range in words.

    ``("speed", 41, "from 0 to 4000 rad/s")``, ``("position", 3, "(x from 0.1 to
    0.9 m)")``, ``("direction", 2, "(forward, backward)")``; the range is empty when
    there is nothing to say.
    """
    parts = []
    for dim in spec.dims:
        coord = spec.coords[dim]
        # A numbered dimension (position 1..P) shows the range of a physical
        # coordinate along it (x in m), if it has one.
        physical = [
            (name, c)
            for name, c in spec.coords.items()
            if c.dims == (dim,)
            and c.unit not in ("", "1")
            and np.asarray(c.values).dtype.kind == "f"
        ]
        if coord.unit in ("", "1") and physical and physical[0][0] != dim:
            name, other = physical[0]
            values = np.asarray(other.values)
            finite = values[np.isfinite(values)]
            text = ""
            if finite.size:
                text = f"({name} from {finite.min():.6g} to {finite.max():.6g} {other.unit})"
            parts.append((dim, values.size, text))
            continue
        values = np.asarray(coord.values)
        text = ""
        if values.size and values.dtype.kind in "fiu":
            finite = values[np.isfinite(values)] if values.dtype.kind == "f" else values
            if finite.size:
                low, high = float(finite.min()), float(finite.max())
                unit = f" {coord.unit}" if coord.unit not in ("", "1") else ""
                text = f"from {low:.6g} to {high:.6g}{unit}"
        elif values.size:
            text = "(" + ", ".join(dict.fromkeys(str(v) for v in values.ravel()[:4])) + ")"
        parts.append((dim, values.size, text))
    return parts


def _on_grid(values: np.ndarray, var_dims: tuple[str, ...], dims: tuple[str, ...]) -> np.ndarray:
    """``values`` (axes ``var_dims``, a subset of ``dims``) with its axes in the order
    of ``dims`` and length 1 on the others: ready to broadcast over the grid."""
    values = np.asarray(values)
    order = sorted(range(len(var_dims)), key=lambda i: dims.index(var_dims[i]))
    values = np.transpose(values, order)
    present = [var_dims[i] for i in order]
    shape = [values.shape[present.index(d)] if d in present else 1 for d in dims]
    return values.reshape(shape)


class Tabular:
    """Mixin of every result type: ``repr``, frames, datasets, files (module doc)."""

    __slots__ = ()

    def _data(self) -> DataSpec:  # pragma: no cover - every result defines it
        raise NotImplementedError

    def data_spec(self) -> DataSpec:
        """What the result holds (:class:`DataSpec`): its grid, variables and units,
        from which its ``repr``, frame, dataset, files and JSON document
        (:func:`rotorbeam.results.document`) all come."""
        return self._data()

    # --- repr ------------------------------------------------------------------

    def __repr__(self) -> str:
        spec = self._data()
        text = f"<{type(self).__name__}: {spec.title}; {_grid_text(spec)}"
        if spec.headline:
            text += f"; {spec.headline}"
        warnings = getattr(self, "warnings", ())
        if warnings:
            text += f"; {len(warnings)} warning(s)"
        return text + ">"

    def _repr_html_(self) -> str | None:
        """What a notebook shows: the headline numbers as HTML (:func:`rotorbeam.notebook.
        result_html`, registered in :mod:`rotorbeam.html_display`)."""
        return html_of(self)

    # --- pandas ----------------------------------------------------------------

    def to_dataframe(self) -> pd.DataFrame:
        """The result as a :class:`pandas.DataFrame`, one row per point of its grid.

        Returns
        -------
        pandas.DataFrame
            Indexed by the grid's dimensions (a ``MultiIndex`` for more than one);
            a column for each coordinate and variable on them. ``attrs["units"]``
            maps every index level and column to its unit, ``attrs["title"]`` says
            what the result is; the scalars are in ``attrs["attrs"]``.

        Raises
        ------
        RotorbeamError
            If pandas is not installed.
        """
        pd = _require("pandas")
        spec = self._data()
        dims = spec.dims
        sizes = [np.asarray(spec.coords[d].values).size for d in dims]
        if len(dims) == 1:
            index = pd.Index(np.asarray(spec.coords[dims[0]].values), name=dims[0])
        else:
            index = pd.MultiIndex.from_product(
                [np.asarray(spec.coords[d].values) for d in dims], names=list(dims)
            )
        columns: dict[str, np.ndarray] = {}
        units = {d: spec.coords[d].unit for d in dims}
        for name, var in [*spec.coords.items(), *spec.data.items()]:
            if name in dims or not set(var.dims) <= set(dims):
                continue
            grid = _on_grid(var.values, var.dims, dims)
            columns[name] = np.broadcast_to(grid, sizes).reshape(-1).copy()
            units[name] = var.unit
        frame = pd.DataFrame(columns, index=index)
        if spec.keep is not None:
            frame = frame[np.asarray(spec.keep, dtype=bool).reshape(-1)]
        frame.attrs["title"] = spec.title
        frame.attrs["units"] = units
        frame.attrs["attrs"] = dict(spec.attrs)
        return frame

    # --- xarray ----------------------------------------------------------------

    def to_xarray(self) -> xr.Dataset:
        """The result as an :class:`xarray.Dataset` with named dimensions.

        Returns
        -------
        xarray.Dataset
            Every coordinate and variable with ``attrs["units"]`` (and
            ``long_name``); the scalars and ``title`` in the dataset's attributes.
            The arrays are copies: changing them leaves the result as it was.

        Raises
        ------
        RotorbeamError
            If xarray is not installed.
        """
        xr = _require("xarray")
        spec = self._data()

        def entry(var: Variable):
            attrs = {"units": var.unit}
            if var.description:
                attrs["long_name"] = var.description
            return (var.dims, np.array(var.values, copy=True), attrs)  # not a view

        return xr.Dataset(
            {name: entry(var) for name, var in spec.data.items()},
            coords={name: entry(var) for name, var in spec.coords.items()},
            attrs={"title": spec.title, **spec.attrs},
        )

    # --- files -----------------------------------------------------------------

    def save(self, path: str | os.PathLike) -> Path:
        """Write the result to ``path``: CSV for ``.csv``, netCDF for ``.nc``.

        CSV: the frame of :meth:`to_dataframe`, its index as the first columns,
        each header ``name [unit]``. netCDF (version 3, SciPy's writer): the dataset
        of :meth:`to_xarray`. A complex variable ``v`` becomes ``v_real`` and
        ``v_imag``; netCDF attribute names are words (``Q_0/Q_A`` becomes
        ``Q_0_Q_A``) and a few the writer keeps for itself take a trailing ``_``
        (``mode_``). The file is written whole or not at all.

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        RotorbeamError
            For another suffix, or if pandas (CSV) or xarray (netCDF) is missing.
        """
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in SAVE_SUFFIXES:
            raise RotorbeamError(
                f"save: path {str(path)!r} has suffix {path.suffix!r}; "
                "give .csv (a table) or .nc (netCDF)"
            )
        if suffix == ".csv":
            frame = _csv_frame(self.to_dataframe())
            write = lambda target: frame.to_csv(target)  # noqa: E731
        else:
            dataset = _netcdf_dataset(self.to_xarray())
            write = lambda target: dataset.to_netcdf(target, engine="scipy")  # noqa: E731
        atomic_write(path, write)
        return path


def _split_complex(names_values):
    """``(name, array)`` pairs with each complex array as ``name_real``, ``name_imag``."""
    for name, values in names_values:
        values = np.asarray(values)
        if np.iscomplexobj(values):
            yield f"{name}_real", values.real
            yield f"{name}_imag", values.imag
        else:
            yield name, values


def _csv_frame(frame):
    """The frame as CSV writes it: complex columns split, headers ``name [unit]``."""
    units = frame.attrs["units"]
    columns = {}
    for name in frame.columns:
        for part, values in _split_complex([(name, frame[name].to_numpy())]):
            columns[_header(part, units.get(name, ""))] = values
    out = type(frame)(columns, index=frame.index.copy())
    out.index.names = [_header(n, units.get(n, "")) for n in frame.index.names]
    return out


def _header(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


def _netcdf_dataset(dataset):
    """The dataset as netCDF3 stores it: complex split, text and flags as netCDF has them."""
    out = dataset.copy()
    for name in list(out.data_vars) + [c for c in out.coords if c not in out.dims]:
        values = out[name].values
        if np.iscomplexobj(values):
            attrs = dict(out[name].attrs)
            dims = out[name].dims
            out = out.drop_vars(name)
            out[f"{name}_real"] = (dims, values.real, attrs)
            out[f"{name}_imag"] = (dims, values.imag, attrs)
        elif values.dtype == bool:
            out[name] = out[name].astype(np.int8)
        elif values.dtype == object:
            out[name] = out[name].astype(str)
    out.attrs = {_attribute_name(k): _attribute(v) for k, v in out.attrs.items() if v is not None}
    return out


#: Names SciPy's netCDF3 writer keeps on its file object: a global attribute of the
#: same name would overwrite them (``mode`` breaks the writer).
_WRITER_NAMES = {"fp", "filename", "use_mmap", "mode", "version_byte", "maskandscale"}
_WRITER_NAMES |= {"dimensions", "variables"}


def _attribute_name(key: str) -> str:
    """A valid netCDF attribute name for ``key`` that the writer does not use itself."""
    name = re.sub(r"\W", "_", key)
    return f"{name}_" if name in _WRITER_NAMES or name.startswith("_") else name


def _attribute(value: object) -> object:
    """An attribute netCDF3 can hold: a number, a string or a numeric array."""
    if isinstance(value, bool | np.bool_):
        return int(value)
    if isinstance(value, int | float | str | np.number):
        return value
    if isinstance(value, dict):
        return "; ".join(f"{k}: {v}" for k, v in value.items())
    array = np.asarray(value)
    if array.dtype.kind in "fiu":
        return array
    return ", ".join(str(v) for v in np.ravel(array))
