"""A study's results as arrays over the samples, and their files (CSV, netCDF) and JSON.

One :class:`StudyResults` holds every sample's parameter values and outputs, SI
units: speeds rad/s, amplitudes m, stresses Pa, log decrements and margins as
numbers. A missing number is ``NaN`` in the arrays, empty in the CSV and ``null``
in JSON (an unbounded one ``inf`` in the arrays and the CSV, ``"inf"`` in JSON: the
one serialiser's rules, :mod:`rotorbeam.results.serialise`), and each sample's
``status`` / ``message`` / ``notes`` say why (``"failed"`` with the error,
``"pending"`` not run yet, or a note such as an undamped variant having no response
peak).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbeam.files import atomic_write
from rotorbeam.results import json_array
from rotorbeam.results.columns import write_columns
from rotorbeam.study.spec import Study

if TYPE_CHECKING:  # optional dependency ([data] extra)
    import xarray as xr

__all__ = ["SCALARS", "UNITS", "StudyResults", "collect_records"]

#: One number per sample: name and unit.
SCALARS = {
    "peak_response": "m",
    "peak_speed": "rad/s",
    "max_stress": "Pa",
    "max_stress_speed": "rad/s",
    "margin_surplus": "%",
}
UNITS = {
    "forward_critical_speeds": "rad/s",
    "backward_critical_speeds": "rad/s",
    "forward_log_decs": "1",
    "backward_log_decs": "1",
    **SCALARS,
}
_TEXT = ("status", "message", "notes", "method", "api684_status", "api684_failures")
_MODES = {
    "forward_critical_speeds": "forward",
    "backward_critical_speeds": "backward",
    "forward_log_decs": "forward_log_dec",
    "backward_log_decs": "backward_log_dec",
}


def _nan(value: Any) -> float:
    return math.nan if value is None else float(value)


@dataclass(frozen=True)
class StudyResults:
    """Every sample of a study, its parameter values and outputs.

    Attributes
    ----------
    names : tuple of str
        Parameter names.
    parameter_units : tuple of str
    values : ndarray, shape (n_samples, n_parameters)
        Parameter values, SI.
    modes : int
        Critical speeds of each direction.
    arrays : dict of str to ndarray
        ``forward_critical_speeds``, ``backward_critical_speeds``,
        ``forward_log_decs``, ``backward_log_decs`` (shape ``(n_samples, modes)``)
        and the per-sample numbers of :data:`SCALARS` (shape ``(n_samples,)``), in the
        units of :data:`UNITS`.
    text : dict of str to tuple of str
        ``status``, ``message``, ``notes``, ``method`` (critical-speed method),
        ``api684_status``, ``api684_failures`` per sample.
    """

    names: tuple[str, ...]
    parameter_units: tuple[str, ...]
    values: np.ndarray
    modes: int
    arrays: Mapping[str, np.ndarray]
    text: Mapping[str, tuple[str, ...]]

    @property
    def n_samples(self) -> int:
        """Samples in the study."""
        return int(self.values.shape[0])

    @property
    def ok(self) -> np.ndarray:
        """Where a sample ran without error."""
        return np.array([s == "ok" for s in self.text["status"]], dtype=bool)

    def document(self) -> dict[str, Any]:
        """The ``--json`` document's ``parameters``, ``results`` and ``units``, its
        numbers as :func:`rotorbeam.results.json_array` writes them (NaN ``null``, an
        unbounded value ``"inf"``)."""
        results: dict[str, Any] = {k: json_array(v) for k, v in self.arrays.items()}
        results.update({k: list(v) for k, v in self.text.items()})
        units = dict(UNITS)
        units.update(
            {f"parameters.{n}": u for n, u in zip(self.names, self.parameter_units, strict=True)}
        )
        return {
            "parameters": {n: json_array(self.values[:, j]) for j, n in enumerate(self.names)},
            "results": results,
            "units": units,
        }

    def columns(self) -> list[tuple[str, list]]:
        """The CSV's columns: header (with its unit) and one cell per sample."""
        cols: list[tuple[str, list]] = [("sample", list(range(1, self.n_samples + 1)))]
        for j, (name, unit) in enumerate(zip(self.names, self.parameter_units, strict=True)):
            cols.append((f"{name} [{unit}]", list(self.values[:, j])))
        cols += [(k, list(self.text[k])) for k in ("status", "method")]
        for key, unit in UNITS.items():
            array = self.arrays.get(key)
            if array is None:
                continue
            if array.ndim == 2:
                stem = key.removesuffix("s")
                cols += [(f"{stem}_{m + 1} [{unit}]", list(array[:, m])) for m in range(self.modes)]
            else:
                cols.append((f"{key} [{unit}]", list(array)))
        cols += [(k, list(self.text[k])) for k in ("api684_status", "api684_failures")]
        cols += [(k, list(self.text[k])) for k in ("message", "notes")]
        return cols

    def write_csv(self, path: Path) -> None:
        """``results.csv``: one row per sample (numbered from 1), units in the headers;
        written by :func:`rotorbeam.results.columns.write_columns` (a float exactly, NaN
        an empty cell, an unbounded value ``inf``), whole or not at all."""
        columns = [(header, np.asarray(cells)) for header, cells in self.columns()]
        write_columns(Path(path), columns)

    def to_xarray(self) -> xr.Dataset:
        """An ``xarray.Dataset``: dimensions ``sample`` (from 1), ``direction``
        (forward, backward) and ``mode`` (from 1); parameters as coordinates along
        ``sample``; units as attributes. Needs the extra ``rotorbeam[data]``."""
        import xarray as xr

        sample = np.arange(1, self.n_samples + 1)
        speeds = np.stack(
            [self.arrays["forward_critical_speeds"], self.arrays["backward_critical_speeds"]],
            axis=1,
        )
        decs = np.stack([self.arrays["forward_log_decs"], self.arrays["backward_log_decs"]], axis=1)
        data: dict[str, Any] = {
            "critical_speed": (("sample", "direction", "mode"), speeds, {"units": "rad/s"}),
            "log_dec": (("sample", "direction", "mode"), decs, {"units": "1"}),
        }
        for key, unit in SCALARS.items():
            if key in self.arrays:
                data[key] = (("sample",), self.arrays[key], {"units": unit})
        for key, column in self.text.items():
            data[key] = (("sample",), np.array(column, dtype=str))
        coords: dict[str, Any] = {
            "sample": sample,
            "direction": ["forward", "backward"],
            "mode": np.arange(1, self.modes + 1),
        }
        for j, (name, unit) in enumerate(zip(self.names, self.parameter_units, strict=True)):
            coords[name] = ("sample", self.values[:, j], {"units": unit})
        return xr.Dataset(data, coords=coords, attrs={"title": "rotorbeam design study"})

    def write_netcdf(self, path: Path) -> None:
        """``results.nc`` (netCDF, written to a temporary file and moved in place)."""
        dataset = self.to_xarray()
        atomic_write(path, dataset.to_netcdf)


def collect_records(
    study: Study, values: np.ndarray, records: Mapping[int, dict[str, Any]]
) -> StudyResults:
    """The arrays of a study from its sample records (missing samples: ``pending``).

    Parameters
    ----------
    study : Study
    values : ndarray, shape (n_samples, n_parameters)
        Every sample's parameter values.
    records : mapping of int to dict
        Records of :func:`rotorbeam.study.evaluate.evaluate_sample` by sample index.
    """
    n, m = values.shape[0], study.outputs.critical_speeds
    arrays: dict[str, np.ndarray] = {k: np.full((n, m), np.nan) for k in _MODES}
    keys = []
    if study.outputs.peak_response or study.outputs.max_stress:
        keys += ["peak_response", "peak_speed"]
    if study.outputs.max_stress:
        keys += ["max_stress", "max_stress_speed"]
    if study.outputs.api684:
        keys.append("margin_surplus")
    arrays.update({k: np.full(n, np.nan) for k in keys})
    text: dict[str, list[str]] = {k: [""] * n for k in _TEXT}
    text["status"] = ["pending"] * n
    for i, record in records.items():
        for key, field in _MODES.items():
            row = record.get(field)
            if row is not None:
                arrays[key][i] = [_nan(v) for v in row]
        for key in keys:
            arrays[key][i] = _nan(record.get(key))
        for key in _TEXT:
            text[key][i] = str(record.get(key, "") or "")
    return StudyResults(
        names=study.names,
        parameter_units=tuple(p.unit for p in study.parameters),
        values=np.array(values, dtype=float),
        modes=m,
        arrays=arrays,
        text={k: tuple(v) for k, v in text.items()},
    )
