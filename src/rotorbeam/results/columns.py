"""CSV files of results laid out as their readers want them, from their DataSpecs.

A data file of the report lays a result's arrays out in its own way (the Campbell
diagram one row per speed, each branch's frequency and log decrement side by side;
the mode shapes one row per mode and position). Its numbers come from the result's
own description, :meth:`~rotorbeam.results.tabular.Tabular.data_spec`, through
:func:`spec_values`, and every such file is written by :func:`write_columns` (rows
of cells by :func:`write_rows`), the same way:

- a float exactly (``repr``: it reads back as the same double); NaN ("no value") and
  ``None`` an empty cell; an unbounded value ``inf`` or ``-inf``;
- a flag ``true`` or ``false``; an integer and text as they are;
- a header row first; the file is written whole or not at all
  (:func:`rotorbeam.files.atomic_write`).
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from rotorbeam.files import atomic_write
from rotorbeam.results.tabular import DataSpec

__all__ = ["Column", "cell_text", "spec_values", "stacked", "write_columns", "write_rows"]

#: One column of a file: its header (with its unit) and its cells, one per row (a
#: scalar: the same in every row).
Column = tuple[str, object]


def spec_values(spec: DataSpec, name: str, **at: int) -> np.ndarray:
    """The values of coordinate, variable or attribute ``name`` of ``spec``, SI.

    ``at`` takes one index along a dimension (``position=2``: the values at the third
    position; the dimension goes). An attribute is a 0-d array.
    """
    var = spec.coords.get(name) or spec.data.get(name)
    if var is None:
        if name not in spec.attrs:
            raise KeyError(f"{spec.title}: no {name!r} among its arrays and attributes")
        return np.asarray(spec.attrs[name])
    values, dims = np.asarray(var.values), var.dims
    for dim, index in at.items():
        values = np.take(values, index, axis=dims.index(dim))
        dims = tuple(d for d in dims if d != dim)
    return values


def cell_text(value: object) -> str:
    """One value as a cell: a float exactly (``repr``), NaN and None empty."""
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return "true" if value else "false"
    if isinstance(value, float | np.floating):
        value = float(value)
        return "" if math.isnan(value) else repr(value)
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value)


def _cells(values: np.ndarray) -> list:
    """A column's values as the csv module writes them (module docstring)."""
    if values.dtype.kind == "f":
        cells = values.astype(object)  # Python floats: the csv module writes their repr
        cells[np.isnan(values)] = None
        return cells.tolist()
    if values.dtype.kind == "b":
        return np.where(values, "true", "false").tolist()
    if values.dtype.kind in "iuU":
        return values.tolist()
    return [cell_text(v) for v in values.tolist()]


def stacked(blocks: Iterable[Sequence[Column]]) -> list[Column]:
    """Blocks of the same columns (one a mode, say) one under the other: each block's
    arrays have one length, its scalars fill it."""
    blocks = list(blocks)
    if not blocks:
        return []
    headers = [h for h, _ in blocks[0]]
    parts: list[list[np.ndarray]] = [[] for _ in headers]
    for block in blocks:
        if [h for h, _ in block] != headers:
            raise ValueError("stacked: every block needs the same columns")
        arrays = [np.asarray(v) for _, v in block]
        rows = max((a.size for a in arrays if a.ndim), default=1)
        for part, array in zip(parts, arrays, strict=True):
            part.append(np.full(rows, array.item(), dtype=array.dtype) if not array.ndim else array)
    return [(h, np.concatenate(p)) for h, p in zip(headers, parts, strict=True)]


def write_columns(path: str | os.PathLike[str], columns: Sequence[Column]) -> Path:
    """Write ``columns`` (:data:`Column`: header and values) as one CSV file.

    Every array column has the number of rows; a scalar fills them. Cells as the
    module docstring says. Returns the path.
    """
    arrays = [np.asarray(v) for _, v in columns]
    rows = max((a.size for a in arrays if a.ndim), default=0)
    if any(a.ndim and a.size != rows for a in arrays):
        raise ValueError(f"{Path(path).name}: columns of {sorted({a.size for a in arrays})} rows")
    cells = [_cells(a.reshape(-1) if a.ndim else np.full(rows, a.item(), a.dtype)) for a in arrays]
    return write_rows(path, [h for h, _ in columns], zip(*cells, strict=True), cells=True)


def write_rows(
    path: str | os.PathLike[str],
    header: Sequence[str],
    rows: Iterable[Sequence[object]],
    *,
    cells: bool = False,
) -> Path:
    """Write a header and rows of values (:func:`cell_text` each; ``cells``: they are
    already what the csv module writes) as one CSV file, whole or not at all."""

    def write(temporary: Path) -> None:
        with temporary.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(header)
            if cells:
                writer.writerows(rows)
            else:
                writer.writerows([cell_text(v) for v in row] for row in rows)

    return atomic_write(path, write)
