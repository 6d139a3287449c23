"""The data behind every table and figure, as CSV and JSON files in ``data/``.

Numbers are written with ``repr``: the shortest text that reads back as the same
float, so a program reading a file gets exactly what the analyses returned.
Empty CSV cells (JSON ``null``) mean "no value" (e.g. no resonance peak there);
``inf`` is an unbounded value (the response of an undamped rotor at a critical
speed). Every CSV header carries its unit.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.files import atomic_write
from rotorbeam.io import dump_model
from rotorbeam.report.records import ReportData
from rotorbeam.report.tables import Table, tables
from rotorbeam.results import json_value
from rotorbeam.results.columns import (
    Column,
    cell_text,
    spec_values,
    stacked,
    write_columns,
    write_rows,
)

__all__ = ["DATA_FILES", "WRITERS", "cell_text", "data_files", "write_csv", "write_data"]


def text_writer(text: str) -> Callable[[Path], None]:
    """What :func:`rotorbeam.files.atomic_write` calls to write ``text`` (UTF-8)."""

    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write


def write_csv(
    path: Path, columns: Sequence[str], rows: Iterable[Sequence[object]] | np.ndarray
) -> Path:
    """Write one CSV file with a header row: rows of cells (:func:`cell_text`) or a
    2-d float array, written the same way (:func:`rotorbeam.results.columns.write_rows`)."""
    if isinstance(rows, np.ndarray):
        return write_columns(path, list(zip(columns, np.asarray(rows, float).T, strict=True)))
    return write_rows(path, columns, rows)


def _table_json(table: Table) -> dict[str, object]:
    return {
        "title": table.title,
        "columns": list(table.columns),
        "rows": [[json_value(v) for v in row] for row in table.rows],
        "note": table.note,
    }


# --- the data files: each a writer of its columns (None: not written) -----------------


def _stations(data: ReportData) -> list[Column]:
    lay = data.layout
    what = []
    for j in range(lay.x.size):
        items = [f"disk {i + 1}" for i in lay.disks[j]]
        items += [f"bearing {i + 1}" for i in lay.bearings[j]]
        if lay.segment_ends[j]:
            items.append("segment end")
        what.append("; ".join(items))
    station = np.arange(1, lay.x.size + 1)  # numbered from 1
    return [("station", station), ("x [m]", np.asarray(lay.x, float)), ("what", what)]


def _campbell(data: ReportData) -> list[Column]:
    """One row per spin speed; each branch's frequency, log decrement, whirl and
    stability side by side."""
    spec = data.campbell.data_spec()
    columns: list[Column] = [("spin speed [rad/s]", spec_values(spec, "speed"))]
    whirl = "whirl" if "whirl" in spec.data else None
    for b, label in enumerate(spec_values(spec, "label").tolist()):
        columns += [
            (f"{label} frequency [rad/s]", spec_values(spec, "frequency", branch=b)),
            (f"{label} log decrement [-]", spec_values(spec, "log_dec", branch=b)),
            (
                f"{label} whirl",
                spec_values(spec, "direction", branch=b)
                if whirl is None
                else spec_values(spec, whirl, branch=b),
            ),
            (f"{label} unstable", spec_values(spec, "unstable", branch=b)),
        ]
    return columns


def _crossings(data: ReportData) -> list[Column]:
    spec = data.campbell.data_spec()
    labels = spec_values(spec, "label")
    return [
        ("whirl", spec_values(spec, "crossing_direction")),
        ("branch", labels[spec_values(spec, "crossing_branch") - 1]),
        ("critical speed [rad/s]", spec_values(spec, "crossing_speed")),
        ("log decrement [-]", spec_values(spec, "crossing_log_dec")),
    ]


def _sweep(direction: str) -> Callable[[ReportData], list[Column] | None]:
    """The response sweep of one direction: one row per speed; ``|W|`` (the orbit's
    semi-major axis), phase and dB of each position, then on anisotropic supports the
    circular components ``|A|``, ``|B|`` of every position (both whirls in one file:
    no backward file that would be a copy of the forward one)."""

    def columns(data: ReportData) -> list[Column] | None:
        if direction == "backward" and not data.rotor.isotropic:
            return None
        spec = data.response(direction).data_spec()
        out: list[Column] = [("speed [rad/s]", spec_values(spec, "speed"))]
        labels = [position.label for position in data.positions]
        for p, name in enumerate(labels):
            out += [
                (f"{name} |W| [m]", spec_values(spec, "amplitude", position=p)),
                (f"{name} phase [rad]", spec_values(spec, "phase", position=p)),
                (f"{name} amplitude [dB]", spec_values(spec, "amplitude_db", position=p)),
            ]
        if not data.rotor.isotropic:
            for p, name in enumerate(labels):
                out += [
                    (f"{name} |A| forward [m]", spec_values(spec, "forward_amplitude", position=p)),
                    (
                        f"{name} |B| backward [m]",
                        spec_values(spec, "backward_amplitude", position=p),
                    ),
                ]
        return out

    return columns


def _along(data: ReportData) -> list[Column] | None:
    """The response along the shaft near each forward critical speed."""
    if not data.near:
        return None
    blocks = []
    for item in data.near:
        spec = item.response.data_spec()
        W = spec_values(spec, "W", speed=0)
        blocks.append(
            [
                ("mode", np.asarray(item.mode)),
                ("speed [rad/s]", spec_values(spec, "speed")[0]),
                ("x [m]", spec_values(spec, "x")),
                ("side", spec_values(spec, "side").astype(int)),
                ("|W| [m]", np.abs(W)),
                ("Re W [m]", W.real),
                ("Im W [m]", W.imag),
            ]
        )
    return stacked(blocks)


def _orbits(data: ReportData) -> list[Column] | None:
    """The orbits drawn: phasors ``Y``, ``Z`` and the ellipse at every position, near
    each forward critical speed and at the operating speeds."""
    items = [(f"F{n.mode}", n.response, 0) for n in data.near]
    if data.operating is not None:
        items += [("operating", data.operating, k) for k in range(data.operating.speed.size)]
    blocks = []
    for what, response, row in items:
        spec = response.data_spec()
        for position in data.positions:
            at = {"speed": row, "position": response.index(position.x)}
            Y, Z = spec_values(spec, "y", **at), spec_values(spec, "z", **at)
            blocks.append(
                [
                    ("at", np.asarray(what)),
                    ("speed [rad/s]", spec_values(spec, "speed")[row]),
                    ("position", np.asarray(position.label)),
                    ("x [m]", np.asarray(float(position.x))),
                    ("Re Y [m]", Y.real),
                    ("Im Y [m]", Y.imag),
                    ("Re Z [m]", Z.real),
                    ("Im Z [m]", Z.imag),
                    ("semi-major axis [m]", spec_values(spec, "major", **at)),
                    ("semi-minor axis [m]", spec_values(spec, "minor", **at)),
                    ("major axis angle [rad]", spec_values(spec, "major_angle", **at)),
                    ("whirl", spec_values(spec, "whirl", **at)),
                ]
            )
    return stacked(blocks) or None


def _stresses(data: ReportData) -> list[Column] | None:
    """Stress amplitudes along the shaft near each forward critical speed."""
    if not data.near:
        return None
    blocks = []
    for item in data.near:
        spec = item.stress.data_spec()
        block: list[Column] = [
            ("mode", np.asarray(item.mode)),
            ("speed [rad/s]", spec_values(spec, "speed")),
            ("x [m]", spec_values(spec, "x")),
            ("side", spec_values(spec, "side").astype(int)),
        ]
        for name, header in STRESS_COLUMNS:
            block.append((header, spec_values(spec, name)))
        blocks.append(block)
    return stacked(blocks)


#: The stress distribution's variables in stresses.csv, with their headers.
STRESS_COLUMNS = (
    ("deflection", "deflection [m]"),
    ("moment", "moment [N m]"),
    ("shear", "shear [N]"),
    ("sigma", "sigma [Pa]"),
    ("tau", "tau [Pa]"),
    ("reduced", "reduced [Pa]"),
)


def _mode_shapes(data: ReportData) -> list[Column]:
    """The mode shapes at the critical speeds, numbered from 1 in each direction."""
    counts: dict[str, int] = {}
    blocks = []
    for mode in data.modes:
        spec = mode.data_spec()
        direction = str(spec_values(spec, "direction"))
        counts[direction] = counts.get(direction, 0) + 1
        W = spec_values(spec, "W")
        blocks.append(
            [
                ("whirl", np.asarray(direction)),
                ("mode", np.asarray(counts[direction])),
                ("speed [rad/s]", spec_values(spec, "speed").astype(float)),
                ("log decrement [-]", spec_values(spec, "log_dec").astype(float)),
                ("x [m]", spec_values(spec, "x")),
                ("side", spec_values(spec, "side").astype(int)),
                ("Re W [-]", W.real),
                ("Im W [-]", W.imag),
            ]
        )
    return stacked(blocks)


def _interference(data: ReportData) -> list[Column] | None:
    """The interference diagram in SI: every (excitation, mode), its intersection speed
    inside the diagram's span (empty beyond it) and its separation margin (empty
    without an operating range)."""
    if data.interference is None:
        return None
    spec = data.interference.data_spec()
    factor, frequency = spec_values(spec, "factor"), spec_values(spec, "frequency")
    speed = data.interference.speed
    hit = frequency[None, :] / factor[:, None]
    inside = (speed[0] <= hit) & (hit <= speed[-1])
    margin = spec_values(spec, "margin") if "margin" in spec.data else np.full(hit.shape, np.nan)
    shape = hit.shape
    return [
        ("excitation", np.repeat(spec_values(spec, "excitation"), shape[1])),
        ("label", np.repeat(spec_values(spec, "label").astype(str), shape[1])),
        ("order [-]", np.repeat(factor.astype(float), shape[1])),
        ("mode", np.tile(spec_values(spec, "mode"), shape[0])),
        ("natural frequency [rad/s]", np.tile(frequency.astype(float), shape[0])),
        ("intersection speed [rad/s]", np.where(inside, hit, np.nan).reshape(-1)),
        ("separation margin [-]", np.asarray(margin, float).reshape(-1)),
    ]


def _torsion(data: ReportData) -> list[Column] | None:
    """Torsional and axial natural frequencies in SI."""
    found = [r for r in (data.torsional, data.axial) if r is not None]
    if not found:
        return None
    blocks = []
    for result in found:
        spec = result.data_spec()
        frequency = spec_values(spec, "frequency").astype(float)
        blocks.append(
            [
                ("vibration", spec_values(spec, "kind")),
                ("mode", spec_values(spec, "mode")),
                ("natural frequency [rad/s]", frequency),
                ("natural frequency [Hz]", frequency / (2 * np.pi)),
            ]
        )
    return stacked(blocks)


#: Files written besides the tables' CSVs: name -> what it holds.
DATA_FILES = {
    "model.toml": "the model as analysed (rotorbeam reads it back)",
    "stations.csv": "stations of the solver: position and what sits there",
    "campbell.csv": "Campbell diagram: whirl frequency, log decrement, whirl direction and "
    "stability of each branch at each speed",
    "campbell_crossings.csv": "crossings of the branches with the 1X line",
    "response_forward.csv": "unbalance response sweep (forward whirl) at every disk and bearing",
    "response_backward.csv": "backward-whirl response sweep (the paper's Figs. 5-6 a; "
    "isotropic supports only)",
    "shaft_response.csv": "response along the shaft near each forward critical speed",
    "orbits.csv": "orbits at every disk and bearing (w_y = Re(Y exp(j Omega t)), w_z alike)",
    "stresses.csv": "stress amplitudes along the shaft near each forward critical speed",
    "mode_shapes.csv": "mode shapes at the critical speeds",
    "interference.csv": "torsional interference diagram in SI: every order and mode, the "
    "intersection speed and the API separation margin",
    "torsion.csv": "torsional and axial natural frequencies in SI",
    "report.json": "every table, the options, warnings and notes",
}


def _si_tables(data: ReportData) -> dict[str, Table]:
    """The tables in SI units (rad/s, m 0-pk) for report.json, whatever the model's
    ``[analysis] units`` chose for people."""
    if data.options.units.is_default:
        return tables(data)
    return tables(replace(data, options=replace(data.options, units=DisplayUnits())))


def data_files(data: ReportData) -> dict[str, str]:
    """:data:`DATA_FILES` that this report writes (no backward sweep on anisotropic
    supports)."""
    skip = set() if data.rotor.isotropic else {"response_backward.csv"}
    if not data.near:  # no forward critical speed in the speed range: nothing near one
        skip |= {"shaft_response.csv", "stresses.csv"}
    if data.interference is None:
        skip.add("interference.csv")
    if data.torsional is None and data.axial is None:
        skip.add("torsion.csv")
    return {name: what for name, what in DATA_FILES.items() if name not in skip}


#: The writer of each data file besides the tables' CSVs and model.toml, in the
#: order they are written: its columns, or None where the report has none.
WRITERS: dict[str, Callable[[ReportData], list[Column] | None]] = {
    "stations.csv": _stations,
    "campbell.csv": _campbell,
    "campbell_crossings.csv": _crossings,
    "response_forward.csv": _sweep("forward"),
    "response_backward.csv": _sweep("backward"),
    "shaft_response.csv": _along,
    "orbits.csv": _orbits,
    "stresses.csv": _stresses,
    "mode_shapes.csv": _mode_shapes,
    "interference.csv": _interference,
    "torsion.csv": _torsion,
}


def _report_json(data: ReportData, all_tables: dict[str, Table]) -> str:
    """report.json: every table in SI, the options, warnings, notes and files."""
    options = data.options
    document = {
        "model": data.rotor.name,
        "source": data.source,
        "options": {
            "speed_range": list(options.speed_range),
            "speed_range_given": options.speed_range_given,
            "speed_points": options.speed_points,
            "modes": options.modes,
            "operating_range": None
            if options.operating_range is None
            else list(options.operating_range),
            "allowable_stress": options.allowable_stress,
        },
        "tables": {
            key: _table_json(table)
            for key, table in _si_tables(data).items()
            if data.near or key != "max_stress"
        },
        "warnings": list(data.warnings),
        "notes": list(data.notes),
        "timings": {label: seconds for label, seconds in data.timings},
        "files": {**{f"{k}.csv": t.title for k, t in all_tables.items()}, **data_files(data)},
        "units": {
            "speed": "rad/s",
            "x": "m",
            "amplitude": "m",
            "phase": "rad",
            "stress": "Pa in stresses.csv, MPa in tables (see each header)",
            "side": "-1 left of a station, +1 right of it, 0 inside a field",
        },
    }
    return json.dumps(json_value(document), indent=1, allow_nan=False) + "\n"


def write_data(data: ReportData, folder: Path) -> dict[str, Path]:
    """Write every data file into ``folder`` (each whole or not at all); returns them by
    file name: the tables' CSVs, model.toml, the files of :data:`WRITERS` that the
    report has, report.json."""
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    all_tables = tables(data)
    for key, table in all_tables.items():
        if key == "max_stress" and not data.near:
            continue  # no forward critical speed in the range: nothing near one to write
        written[f"{key}.csv"] = write_csv(folder / f"{key}.csv", table.columns, table.rows)
    model = dump_model(data.rotor, data.options.as_given())
    written["model.toml"] = atomic_write(folder / "model.toml", text_writer(model))
    for name, writer in WRITERS.items():
        columns = writer(data)
        if columns is not None:
            written[name] = write_columns(folder / name, columns)
    text = _report_json(data, all_tables)
    written["report.json"] = atomic_write(folder / "report.json", text_writer(text))
    return written
