"""The data behind every table and figure, as CSV and JSON files in ``data/``.

Numbers are written with ``repr``: the shortest text that reads back as the same
float, so a program reading a file gets exactly what the analyses returned.
Empty CSV cells (JSON ``null``) mean "no value" (e.g. no resonance peak there);
``inf`` is an unbounded value (the response of an undamped rotor at a critical
speed). Every CSV header carries its unit.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.files import atomic_write
from rotorbeam.io import dump_model
from rotorbeam.labels import branch_labels
from rotorbeam.report.records import ReportData
from rotorbeam.report.tables import Table, tables
from rotorbeam.results import json_value

__all__ = ["DATA_FILES", "cell_text", "data_files", "write_csv", "write_data"]


def text_writer(text: str) -> Callable[[Path], None]:
    """What :func:`rotorbeam.files.atomic_write` calls to write ``text`` (UTF-8)."""

    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write


def cell_text(value: object) -> str:
    """A value as a CSV cell: floats exactly (``repr``), None as an empty cell."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float | np.floating):
        value = float(value)
        if math.isnan(value):
            return ""
        return repr(value)
    return str(value)


def write_csv(
    path: Path, columns: Sequence[str], rows: Iterable[Sequence[object]] | np.ndarray
) -> Path:
    """Write one CSV file with a header row.

    ``rows`` is rows of cells (:func:`cell_text`) or a 2-d float array, written the
    same way, faster: the csv module writes a float as ``repr`` writes it, and NaN
    (no value) as an empty cell.
    """

    def write(temporary: Path) -> None:
        with temporary.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(columns)
            if isinstance(rows, np.ndarray):
                cells = rows.astype(float).astype(object)
                cells[np.isnan(rows)] = None  # written as an empty cell
                writer.writerows(cells.tolist())
            else:
                writer.writerows([cell_text(v) for v in row] for row in rows)

    return atomic_write(path, write)


def _table_json(table: Table) -> dict[str, object]:
    return {
        "title": table.title,
        "columns": list(table.columns),
        "rows": [[json_value(v) for v in row] for row in table.rows],
        "note": table.note,
    }


def _sweep_rows(data: ReportData, direction: str):
    response = data.response(direction)
    amplitude, phase, db = response.amplitude, response.phase, response.amplitude_db
    split = not data.rotor.isotropic
    # Columns: speed, then |W|, phase, dB of each position, then (split) |A|, |B| of each.
    blocks = [np.stack([amplitude, phase, db], axis=2).reshape(response.speed.size, -1)]
    if split:
        forward, backward = response.forward_amplitude, response.backward_amplitude
        blocks.append(np.stack([forward, backward], axis=2).reshape(response.speed.size, -1))
    return np.column_stack([response.speed, *blocks]).astype(float)


def _sweep_columns(data: ReportData) -> list[str]:
    """``|W|`` is the orbit's semi-major axis; anisotropic supports add the circular
    components ``|A|``, ``|B|`` of every position at the end."""
    columns = ["speed [rad/s]"]
    for position in data.positions:
        name = position.label
        columns += [f"{name} |W| [m]", f"{name} phase [rad]", f"{name} amplitude [dB]"]
    if not data.rotor.isotropic:
        for position in data.positions:
            name = position.label
            columns += [f"{name} |A| forward [m]", f"{name} |B| backward [m]"]
    return columns


def _orbits(data: ReportData):
    """The orbits drawn: phasors ``Y``, ``Z`` and the ellipse at every position."""
    items = [(f"F{n.mode}", n.response, 0) for n in data.near]
    if data.operating is not None:
        items += [("operating", data.operating, k) for k in range(data.operating.speed.size)]
    for what, response, row in items:
        for position in data.positions:
            p = response.index(position.x)
            Y, Z = response.y[row, p], response.z[row, p]
            yield (
                what,
                float(response.speed[row]),
                position.label,
                position.x,
                float(Y.real),
                float(Y.imag),
                float(Z.real),
                float(Z.imag),
                float(response.major[row, p]),
                float(response.minor[row, p]),
                float(response.major_angle[row, p]),
                {1: "forward", -1: "backward", 0: "line"}[int(response.whirl[row, p])],
            )


def _campbell(data: ReportData):
    diagram = data.campbell
    labels = branch_labels(diagram.direction)
    columns = ["spin speed [rad/s]"]
    for label in labels:
        columns += [
            f"{label} frequency [rad/s]",
            f"{label} log decrement [-]",
            f"{label} whirl",
            f"{label} unstable",
        ]
    whirl = diagram.whirl
    unstable = diagram.unstable
    rows = []
    for k, speed in enumerate(diagram.speed):
        row: list[object] = [float(speed)]
        for b in range(len(labels)):
            row += [
                float(diagram.frequency[k, b]),
                float(diagram.log_dec[k, b]),
                diagram.direction[b] if whirl is None else str(whirl[k, b]),
                bool(unstable[k, b]),
            ]
        rows.append(row)
    crossings = [(c.direction, labels[c.branch], c.speed, c.log_dec) for c in diagram.crossings]
    return columns, rows, crossings


def _along_rows(data: ReportData):
    for item in data.near:
        W = item.response.W[0]
        for i, x in enumerate(item.response.x):
            yield (
                item.mode,
                item.speed,
                float(x),
                int(item.response.side[i]),
                float(abs(W[i])),
                float(W[i].real),
                float(W[i].imag),
            )


def _stress_rows(data: ReportData):
    for item in data.near:
        s = item.stress
        for i, x in enumerate(s.x):
            yield (
                item.mode,
                s.speed,
                float(x),
                int(s.side[i]),
                float(s.deflection[i]),
                float(s.moment[i]),
                float(s.shear[i]),
                float(s.sigma[i]),
                float(s.tau[i]),
                float(s.reduced[i]),
            )


def _mode_rows(data: ReportData):
    counts: dict[str, int] = {}
    for mode in data.modes:
        counts[mode.direction] = counts.get(mode.direction, 0) + 1
        for i, x in enumerate(mode.x):
            yield (
                mode.direction,
                counts[mode.direction],
                mode.speed,
                mode.log_dec,
                float(x),
                int(mode.side[i]),
                float(mode.W[i].real),
                float(mode.W[i].imag),
            )


def _stations(data: ReportData):
    lay = data.layout
    for j, x in enumerate(lay.x):
        items = [f"disk {i + 1}" for i in lay.disks[j]]
        items += [f"bearing {i + 1}" for i in lay.bearings[j]]
        if lay.segment_ends[j]:
            items.append("segment end")
        yield (j + 1, float(x), "; ".join(items))  # numbered from 1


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


def _interference_rows(data: ReportData):
    """The interference diagram in SI: every (excitation, mode), its intersection speed
    inside the diagram's span (None beyond it) and its separation margin (None without
    an operating range)."""
    diagram = data.interference
    assert diagram is not None
    for e, label in enumerate(diagram.labels):
        for n, value in enumerate(diagram.frequency):
            hit = float(value / diagram.factor[e])
            inside = diagram.speed[0] <= hit <= diagram.speed[-1]
            margin = None if diagram.margin is None else float(diagram.margin[e, n])
            yield (
                e + 1,
                label,
                float(diagram.factor[e]),
                n + 1,
                float(value),
                hit if inside else None,
                margin,
            )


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


def write_data(data: ReportData, folder: Path) -> dict[str, Path]:
    """Write every data file into ``folder``; returns them by file name."""
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    all_tables = tables(data)
    for key, table in all_tables.items():
        if key == "max_stress" and not data.near:
            continue  # no forward critical speed in the range: nothing near one to write
        written[f"{key}.csv"] = write_csv(folder / f"{key}.csv", table.columns, table.rows)
    model = dump_model(data.rotor, data.options.as_given())
    written["model.toml"] = atomic_write(folder / "model.toml", text_writer(model))
    written["stations.csv"] = write_csv(
        folder / "stations.csv", ("station", "x [m]", "what"), _stations(data)
    )
    columns, rows, crossings = _campbell(data)
    written["campbell.csv"] = write_csv(folder / "campbell.csv", columns, rows)
    written["campbell_crossings.csv"] = write_csv(
        folder / "campbell_crossings.csv",
        ("whirl", "branch", "critical speed [rad/s]", "log decrement [-]"),
        crossings,
    )
    # On anisotropic supports there is one response (its |A|, |B| columns carry both
    # whirl components): no backward file that would be a copy of the forward one.
    for direction in ("forward", "backward") if data.rotor.isotropic else ("forward",):
        name = f"response_{direction}.csv"
        written[name] = write_csv(folder / name, _sweep_columns(data), _sweep_rows(data, direction))
    if data.near:  # (no forward critical speed in the range: nothing near one)
        written["shaft_response.csv"] = write_csv(
            folder / "shaft_response.csv",
            ("mode", "speed [rad/s]", "x [m]", "side", "|W| [m]", "Re W [m]", "Im W [m]"),
            _along_rows(data),
        )
    orbits = list(_orbits(data))
    if orbits:
        written["orbits.csv"] = write_csv(
            folder / "orbits.csv",
            (
                "at",
                "speed [rad/s]",
                "position",
                "x [m]",
                "Re Y [m]",
                "Im Y [m]",
                "Re Z [m]",
                "Im Z [m]",
                "semi-major axis [m]",
                "semi-minor axis [m]",
                "major axis angle [rad]",
                "whirl",
            ),
            orbits,
        )
    if data.near:
        written["stresses.csv"] = write_csv(
            folder / "stresses.csv",
            (
                "mode",
                "speed [rad/s]",
                "x [m]",
                "side",
                "deflection [m]",
                "moment [N m]",
                "shear [N]",
                "sigma [Pa]",
                "tau [Pa]",
                "reduced [Pa]",
            ),
            _stress_rows(data),
        )
    written["mode_shapes.csv"] = write_csv(
        folder / "mode_shapes.csv",
        (
            "whirl",
            "mode",
            "speed [rad/s]",
            "log decrement [-]",
            "x [m]",
            "side",
            "Re W [-]",
            "Im W [-]",
        ),
        _mode_rows(data),
    )
    if data.interference is not None:
        written["interference.csv"] = write_csv(
            folder / "interference.csv",
            (
                "excitation",
                "label",
                "order [-]",
                "mode",
                "natural frequency [rad/s]",
                "intersection speed [rad/s]",
                "separation margin [-]",
            ),
            _interference_rows(data),
        )
    found = [r for r in (data.torsional, data.axial) if r is not None]
    if found:
        written["torsion.csv"] = write_csv(
            folder / "torsion.csv",
            ("vibration", "mode", "natural frequency [rad/s]", "natural frequency [Hz]"),
            [
                (r.kind, k, float(w), float(w) / (2 * np.pi))
                for r in found
                for k, w in enumerate(r.frequency, start=1)
            ],
        )
    document = {
        "model": data.rotor.name,
        "source": data.source,
        "options": {
            "speed_range": list(data.options.speed_range),
            "speed_range_given": data.options.speed_range_given,
            "speed_points": data.options.speed_points,
            "modes": data.options.modes,
            "operating_range": None
            if data.options.operating_range is None
            else list(data.options.operating_range),
            "allowable_stress": data.options.allowable_stress,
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
    text = json.dumps(json_value(document), indent=1, allow_nan=False) + "\n"
    written["report.json"] = atomic_write(folder / "report.json", text_writer(text))
    return written
