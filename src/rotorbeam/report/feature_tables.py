"""The report's tables of the features beyond the lateral core: magnetic bearings,
torsional and axial natural frequencies, the interference diagram, the static line,
harmonic forces and frequency responses."""

from __future__ import annotations

import numpy as np

from rotorbeam.analysis.magnetic import ISO_14839_ZONES
from rotorbeam.report.records import ReportData
from rotorbeam.report.steps import static_speed
from rotorbeam.report.table import Table
from rotorbeam.torsion.interference import REQUIRED_MARGIN

__all__ = [
    "forced_table",
    "frf_table",
    "interference_table",
    "magnetic_table",
    "static_table",
    "torsion_table",
]


def magnetic_table(data: ReportData) -> Table | None:
    """Each magnetic bearing's sensitivity peak and its ISO 14839-3 zone, at rest and at
    the top of the operating range."""
    if not data.magnetic:
        return None
    units = data.options.units
    columns = (
        "bearing",
        "x [m]",
        units.speed_label("spin speed"),
        "peak |S| [-]",
        "peak [dB]",
        units.speed_label("at frequency"),
        "ISO 14839-3 zone",
    )
    rows = tuple(
        (
            s.bearing,
            float(data.rotor.bearings[s.bearing - 1].x),
            float(units.speed_value(s.speed)),
            s.peak,
            s.peak_db,
            float(units.speed_value(s.peak_frequency)),
            s.zone,
        )
        for s in data.magnetic
    )
    a, b, c = ISO_14839_ZONES
    note = (
        "The sensitivity function S = 1 / (1 + L) of each bearing's control loop, L = k_i G P "
        "the open loop opened at the controller (P the shaft's receptance there with that "
        "bearing reduced to its negative stiffness, every other support in place), over "
        f"{data.magnetic[0].frequency.size} frequencies, refined around the peak. ISO 14839-3 "
        f"zones of the peak: A below {a:g} (newly commissioned machines), B below {b:g} "
        f"(unrestricted long-term operation), C below {c:g} (restricted operation), D "
        "beyond (damage can occur)."
    )
    return Table("magnetic_bearings", "Magnetic bearings: sensitivity peaks", columns, rows, note)


def torsion_table(data: ReportData) -> Table | None:
    """The lowest elastic torsional and axial natural frequencies of the rotor as one
    shaft (the rigid-body mode noted)."""
    found = [r for r in (data.torsional, data.axial) if r is not None]
    if not found:
        return None
    units = data.options.units
    columns = ("vibration", "mode", *units.speed_columns("natural frequency"))
    rows = []
    for result in found:
        for k, value in enumerate(result.frequency, start=1):
            rows.append((result.kind, k, *units.speed_cells(value)))
    rigid = [f"{r.kind}: {r.rigid_modes}" for r in found if r.rigid_modes]
    note = (
        "The rotor as a single shaft: G J and rho J of the segments (E A and rho A axially), "
        "the disks' Jp (masses axially), the supports' kt (kx, cx axially); lateral "
        "bearings do not restrain these motions. Elastic modes only"
        + (
            f"; the free rotor also has a rigid-body mode at 0 ({', '.join(rigid)})."
            if rigid
            else "."
        )
    )
    return Table("torsional", "Torsional and axial natural frequencies", columns, tuple(rows), note)


def interference_table(data: ReportData) -> Table | None:
    """The torsional interference diagram's intersections and, with an operating range,
    the separation margin of every mode from every order."""
    diagram = data.interference
    if diagram is None:
        return None
    units = data.options.units
    columns = ["excitation", "mode", units.speed_label("natural frequency")]
    columns.append(units.speed_label("intersection at speed"))
    margin = diagram.margin
    if margin is not None:
        columns += ["separation margin [%]", "API 10 %"]
    rows = []
    for e, label in enumerate(diagram.labels):
        for n, value in enumerate(diagram.frequency):
            hit = value / diagram.factor[e]
            inside = diagram.speed[0] <= hit <= diagram.speed[-1]
            row: list[object] = [label, n + 1, float(units.speed_value(value))]
            row.append(float(units.speed_value(hit)) if inside else None)
            if margin is not None:
                row.append(100.0 * float(margin[e, n]))
                row.append("passes" if margin[e, n] >= REQUIRED_MARGIN else "FAILS")
            rows.append(tuple(row))
    note = (
        "Where each excitation order (1x and 2x the spin speed) meets each torsional natural "
        "frequency inside the speed range (empty: beyond it)."
    )
    if margin is not None:
        note += (
            " Separation margin (API 617 / 684): the natural frequency's distance from the "
            "order's band over the operating range, over the band's nearer end (negative "
            f"inside the band); it passes at {100 * REQUIRED_MARGIN:g} % or more."
        )
    else:
        note += " The model gives no operating range: no separation margins."
    return Table(
        "torsional_interference", "Torsional interference", tuple(columns), tuple(rows), note
    )


def static_table(data: ReportData) -> Table | None:
    """The bearings' static reactions and journal displacements under gravity."""
    line = data.static
    if line is None:
        return None
    rows = tuple(
        (
            i + 1,
            float(line.bearing_x[i]),
            float(line.reaction[i, 0]),
            float(line.reaction[i, 1]),
            float(line.bearing_load[i]),
            float(line.bearing_deflection[i, 0]),
            float(line.bearing_deflection[i, 1]),
        )
        for i in range(line.bearing_x.size)
    )
    columns = ("#", "x [m]", "R_y [N]", "R_z [N]", "load [N]", "w_y [m]", "w_z [m]")
    speed = static_speed(data.options)
    tabulated = any(b.tabulated for b in data.rotor.bearings)
    note = (
        f"Under gravity {abs(line.gravity[1]):.6g} m/s^2 in -z on the flexible supports, with "
        f"the bearings' offsets: R is the force of the bearing on the shaft, load its "
        f"magnitude (what a journal bearing's coefficients are computed at), w the journal's "
        f"static displacement. Largest deflection {line.max_deflection:.6g} m, largest "
        f"bending stress {line.max_stress / 1e6:.6g} MPa."
    )
    if tabulated:
        note += f" Tabulated bearings read at {data.options.units.speed_text(speed)}."
    return Table("static_reactions", "Static bearing reactions", columns, rows, note)


def forced_table(data: ReportData) -> Table | None:
    """The largest response to each excitation frequency of the unbalance and forces."""
    forced = data.forced
    if forced is None:
        return None
    units = data.options.units
    rows = []
    for c, label in enumerate(forced.components):
        major = forced.major[:, c]
        k, p = np.unravel_index(int(np.argmax(major)), major.shape)
        rows.append(
            (
                label,
                float(units.amplitude_value(major[k, p])),
                float(units.speed_value(forced.speed[k])),
                float(forced.x[p]),
            )
        )
    columns = (
        "excitation",
        units.amplitude_label("largest semi-major axis"),
        units.speed_label("at spin"),
        "at x [m]",
    )
    note = (
        "Responses to the disks' unbalance and the model's [[forces]], one row a distinct "
        "frequency (1x: unbalance and 1x forces, added as phasors); responses at different "
        "frequencies do not add as phasors, their amplitudes bound the sum."
    )
    return Table("forced_response", "Response to the harmonic forces", columns, tuple(rows), note)


def frf_table(data: ReportData) -> Table | None:
    """The largest ``|H|`` of every ``[[frf]]`` entry's outputs, and its frequency."""
    if not data.frfs:
        return None
    units = data.options.units
    rows = []
    for number, result in enumerate(data.frfs, start=1):
        source = result.inputs[0]
        for p, target in enumerate(result.outputs):
            for d, axis in enumerate("yz"):
                magnitude = np.abs(result.values[:, p, d, 0])
                k = int(np.argmax(magnitude))
                rows.append(
                    (
                        number,
                        f"{source.kind} {source.direction} at {source.x:g} m",
                        f"{target.kind} {axis} at {target.x:g} m",
                        float(units.speed_value(result.speed)),
                        float(magnitude[k]),
                        result.unit(p + 1, 1),
                        float(units.speed_value(result.frequency[k])),
                    )
                )
    columns = (
        "frf",
        "input",
        "output",
        units.speed_label("spin"),
        "largest |H|",
        "unit",
        units.speed_label("at frequency"),
    )
    note = (
        "The frequency responses of the model's [[frf]] entries (rotorbeam.frf): the "
        "largest magnitude over the frequencies of each output and direction."
    )
    return Table("frf_peaks", "Frequency responses", columns, tuple(rows), note)
