"""The report's tables, built once from :class:`ReportData` and written as HTML and CSV.

A :class:`Table` holds plain values (float, int, str or None) under headers that
carry their units; the HTML page and the CSV file show the same values, so the
numbers a reader sees are the numbers a program reads.
"""

from __future__ import annotations

import math
from typing import SupportsFloat

import numpy as np

from rotorbeam.analysis.campbell import CRITICALLY_DAMPED_LOG_DEC, critically_damped_text
from rotorbeam.analysis.critical import CriticalSpeeds
from rotorbeam.analysis.static import JournalLoads
from rotorbeam.display import DisplayUnits
from rotorbeam.layout import Layout
from rotorbeam.model import Rotor
from rotorbeam.pedestal import PEDESTAL_KEYS
from rotorbeam.report.feature_tables import (
    forced_table,
    frf_table,
    interference_table,
    magnetic_table,
    static_table,
    torsion_table,
)
from rotorbeam.report.records import ReportData
from rotorbeam.report.steps import RANGE_MARGIN
from rotorbeam.report.table import Table

__all__ = ["Table", "tables", "check_cells", "critical_rows", "peak_table", "stress_table"]


def segments_table(rotor: Rotor) -> Table:
    """The shaft's segments (the report's and ``rotorbeam show``'s)."""
    ends = rotor.segment_ends
    rows = []
    for i, s in enumerate(rotor.segments):
        rows.append(
            (
                i + 1,
                ends[i],
                ends[i + 1],
                s.length,
                s.diameter * 1e3,
                s.inner_diameter * 1e3,
                s.material.name,
                s.material.E / 1e9,
                s.material.G / 1e9,
                s.material.rho,
                s.kappa,
                s.area,
                s.inertia,
                s.mass,
            )
        )
    columns = (
        "#",
        "from x [m]",
        "to x [m]",
        "length [m]",
        "d [mm]",
        "d_in [mm]",
        "material",
        "E [GPa]",
        "G [GPa]",
        "rho [kg/m^3]",
        "shear coefficient [-]",
        "S [m^2]",
        "I [m^4]",
        "mass [kg]",
    )
    return Table("segments", "Shaft segments", columns, tuple(rows))


def _station_of(lay: Layout, x: float) -> int:
    """The station at ``x``, numbered from 1 (as the rotor drawing and stations.csv)."""
    return int(np.argmin(np.abs(lay.x - x))) + 1


def disks_table(rotor: Rotor, lay: Layout) -> Table:
    """The disks and the stations they are at (the report's and ``rotorbeam show``'s)."""
    rows = []
    for i, d in enumerate(rotor.disks):
        rows.append(
            (
                i + 1,
                d.x,
                _station_of(lay, d.x),
                d.mass,
                d.Jd,
                d.Jp,
                d.eccentricity * 1e6,
                math.degrees(d.phase),
                d.mass * d.eccentricity * 1e6,
            )
        )
    columns = (
        "#",
        "x [m]",
        "station",
        "mass [kg]",
        "Jd [kg m^2]",
        "Jp [kg m^2]",
        "eccentricity [um]",
        "phase [deg]",
        "unbalance m e [g mm]",
    )
    return Table("disks", "Disks", columns, tuple(rows))


ENTRIES = ("yy", "yz", "zy", "zz")


def _support_kind(bearing, units) -> str:
    """``"isotropic"``, ``"anisotropic"``, ``"rigid"``; speed-dependent ones say so (their
    speeds in the report's unit)."""
    if bearing.rigid:
        return "rigid"
    kind = "isotropic" if bearing.isotropic else "anisotropic"
    for name in ("pedestal", "amb", "whirl_table", "foundation"):
        if getattr(bearing, name) is not None:
            kind += f", {name.replace('_', ' ')} (docs/supports.md)"
    if bearing.speeds is not None:
        low, high = units.speed_value([bearing.speeds[0], bearing.speeds[-1]])
        count = len(bearing.speeds)
        kind += f", table: {count} speeds from {low:.6g} to {high:.6g} {units.speed}"
    return kind


def _load(value: SupportsFloat | None) -> float | None:
    return None if value is None else float(value)


def bearings_table(data: ReportData) -> Table:
    """The supports: ``k``, ``c`` for isotropic ones given so, else their matrices (one
    row per table speed for a speed-dependent bearing)."""
    bearings = data.rotor.bearings
    rigid = "k = inf is a rigid support." if any(b.rigid for b in bearings) else ""
    # The static load under gravity (the static line), what a journal bearing's
    # coefficients are computed at; None if the supports cannot hold the rotor.
    loads = [None] * len(bearings) if data.static is None else data.static.bearing_load
    load_note = " Static load: under gravity, from the static line." if data.static else ""
    if all(b.k is not None for b in bearings):
        rows: list[tuple[object, ...]] = [
            (i + 1, b.x, _station_of(data.layout, b.x), b.k, b.c, _load(loads[i]))
            for i, b in enumerate(bearings)
        ]
        header = ("#", "x [m]", "station", "k [N/m]", "c [N s/m]", "static load [N]")
        note = (rigid + load_note).strip()
        return Table("bearings", "Bearings (isotropic)", header, tuple(rows), note)
    masses = any(np.any(b.table()[1][:, 2] != 0) for b in bearings)
    groups = [("k", "N/m", 0), ("c", "N s/m", 1)] + ([("m", "kg", 2)] if masses else [])
    units = data.options.units
    columns = ["#", "x [m]", "station", "support", units.speed_label("speed")]
    columns += [f"{letter}{e} [{unit}]" for letter, unit, _ in groups for e in ENTRIES]
    columns.append("static load [N]")
    rows = []
    for i, b in enumerate(bearings):
        speeds, table = b.table()
        for r in range(len(speeds)):
            first = r == 0
            row: list[object] = [
                i + 1,
                b.x,
                _station_of(data.layout, b.x),
                _support_kind(b, units) if first else "",
                float(units.speed_value(speeds[r])) if b.tabulated else None,
            ]
            for _, _, g in groups:
                values = [float(v) for v in table[r, g].ravel()]
                if b.rigid and g == 0:
                    values = [math.inf, 0.0, 0.0, math.inf]
                row += values
            row.append(_load(loads[i]) if first else None)
            rows.append(tuple(row))
    anisotropic = [f"B{i}" for i, b in enumerate(bearings, start=1) if not b.isotropic]
    tabulated = [f"B{i}" for i, b in enumerate(bearings, start=1) if b.tabulated]
    note = (
        "Force on the shaft -K [w_y, w_z] - C [w_y', w_z']"
        + (" - M [w_y'', w_z'']" if masses else "")
        + ", with K = [[kyy, kyz], [kzy, kzz]] and C, M alike."
    )
    if anisotropic:
        note += (
            f" Anisotropic (kyy != kzz or kyz != -kzy, the same for c, m): "
            f"{', '.join(anisotropic)}; their orbits are ellipses."
        )
    if tabulated:
        note += (
            f" Speed-dependent: {', '.join(tabulated)}, one row per table speed; between "
            "them the coefficients are interpolated (PCHIP), outside the end rows are held."
        )
    if rigid:
        note += " " + rigid
    note += load_note
    title = "Bearings" + (" (anisotropic: " + ", ".join(anisotropic) + ")" if anisotropic else "")
    return Table("bearings", title, tuple(columns), tuple(rows), note)


def pedestals_table(data: ReportData) -> Table | None:
    """Each bearing's pedestal (mass, stiffness, damping to ground) and the largest
    semi-major axis of its orbit over the sweep, with its speed."""
    response = data.pedestals
    if response is None:
        return None
    columns = ["bearing", "x [m]", "m_y [kg]", "m_z [kg]"]
    columns += [f"{key} [{'N/m' if key[0] == 'k' else 'N s/m'}]" for key in PEDESTAL_KEYS]
    units = data.options.units
    columns += [units.amplitude_label("largest orbit"), units.speed_label("at speed")]
    rows = []
    for column, number in enumerate(response.bearing):
        pedestal = data.rotor.bearings[number - 1].pedestal
        major = response.major[:, column]
        k = int(np.argmax(major))
        rows.append(
            (
                int(number),
                float(response.x[column]),
                *pedestal.masses,
                *(float(getattr(pedestal, key)) for key in PEDESTAL_KEYS),
                float(units.amplitude_value(major[k])),
                float(units.speed_value(response.speed[k])),
            )
        )
    note = (
        "Each pedestal is a mass on its own stiffness and damping to ground, in series "
        "with its bearing (docs/theory.md section 13); its orbit under the unbalance is "
        "an ellipse, its semi-major axis (0-peak) given at its largest over the sweep."
    )
    return Table("pedestals", "Pedestals", tuple(columns), tuple(rows), note)


def model_table(data: ReportData) -> Table:
    rotor = data.rotor
    lay = data.layout
    disks = rotor.mass - rotor.shaft_mass
    rows = (
        ("shaft length", rotor.length, "m"),
        ("shaft mass", rotor.shaft_mass, "kg"),
        ("disk mass", disks, "kg"),
        ("total mass", rotor.mass, "kg"),
        ("segments", len(rotor.segments), ""),
        ("disks", len(rotor.disks), ""),
        ("bearings", len(rotor.bearings), ""),
        ("stations (solver)", lay.n_stations, ""),
        ("fields (uniform pieces, each solved exactly)", lay.n_fields, ""),
        ("beam theory", rotor.beam, ""),
        ("shaft gyroscopic moment", "included" if rotor.shaft_gyroscopic else "neglected", ""),
    )
    return Table("model", "Model", ("quantity", "value", "unit"), rows)


def options_table(data: ReportData) -> Table:
    o = data.options
    units = data.options.units
    low, high = units.speed_value(o.speed_range)
    clusters = data.forward.speed.size - o.speed_points
    rows = [
        (
            "speed range",
            f"{low:.6g} to {high:.6g}",
            units.speed,
            "model file"
            if o.speed_range_given
            else f"default: 0 to {RANGE_MARGIN:g} x the highest critical speed found",
        ),
        (
            "sweep points",
            data.forward.speed.size,
            "",
            f"{o.speed_points} uniform + {max(clusters, 0)} clustered at the critical speeds",
        ),
        ("modes of each direction", o.modes, "", ""),
        ("Campbell diagram points", data.campbell.speed.size, "", ""),
        (
            "operating range",
            "none"
            if o.operating_range is None
            else "{:.6g} to {:.6g}".format(*units.speed_value(o.operating_range)),
            units.speed if o.operating_range is not None else "",
            "",
        ),
        (
            "allowable stress",
            "none" if o.allowable_stress is None else o.allowable_stress / 1e6,
            "MPa" if o.allowable_stress is not None else "",
            "reduced (von Mises) stress amplitude",
        ),
        (
            "units of the tables",
            data.options.units.spec,
            "",
            "speed, amplitude, 0-pk or pk-pk, phase; data/report.json stays SI",
        ),
    ]
    return Table(
        "options", "Analysis options", ("option", "value", "unit", "where from"), tuple(rows)
    )


def _margin(speed: float, operating_range: tuple[float, float] | None) -> float | None:
    """Separation of a critical speed from the operating range, % of the nearest edge."""
    if operating_range is None or not np.isfinite(speed):
        return None
    low, high = operating_range
    if speed < low:
        return 100.0 * (low - speed) / low
    if speed > high:
        return 100.0 * (speed - high) / high
    return 0.0


def _log_decs(critical: CriticalSpeeds, direction: str) -> np.ndarray:
    """The log decrements of one direction (empty: undamped)."""
    decs = critical.log_dec(direction)
    return np.zeros(0) if decs is None else decs


def critical_rows(data: ReportData) -> Table:
    """Critical speeds, forward and backward, with and without the shaft's gyroscopic
    moment (the paper's Tables 2-3), log decrements where damped."""
    main = data.critical
    bare = data.critical_no_gyroscopic
    damped = data.damped
    disk = data.positions[0] if data.positions and data.positions[0].kind == "disk" else None
    peak = disk is not None and damped
    operating = data.options.operating_range
    units = data.options.units
    columns = ["whirl", "mode", *units.speed_columns("critical speed")]
    if damped:
        columns.append("log decrement [-]")
    if peak:
        columns.append(units.speed_label("resonance peak at disk 1"))
        readings = {
            d: {p.mode: p.speed if p.found else None for p in data.peaks_at(0, d)}
            for d in ("forward", "backward")
        }
    columns.append(units.speed_label("shaft GM neglected"))
    if damped:
        columns.append("log decrement, GM neglected [-]")
    columns.append("shaft GM effect [%]")
    if operating is not None:
        columns.append("separation margin [%]")
    low, high = data.options.speed_range
    speeds_all = np.concatenate([main.forward, main.backward])
    beyond = bool(np.any((speeds_all < low) | (speeds_all > high)))
    decs_all = (
        np.concatenate([main.forward_log_dec, main.backward_log_dec]) if damped else np.zeros(0)
    )
    overdamped = bool(np.any(decs_all > CRITICALLY_DAMPED_LOG_DEC))
    if beyond or overdamped:
        columns.append("note")
    rows = []
    for direction in ("forward", "backward"):
        speeds = main.direction(direction)
        others = bare.direction(direction)
        for k, speed in enumerate(speeds):
            row: list[object] = [direction, k + 1, *units.speed_cells(speed)]
            if damped:
                row.append(float(_log_decs(main, direction)[k]))
            if peak:
                row.append(_shown(units.speed_value, readings[direction].get(k + 1)))
            other = float(others[k]) if k < others.size else None
            row.append(_shown(units.speed_value, other))
            if damped:
                decs = bare.log_dec(direction)
                row.append(float(decs[k]) if decs is not None and k < decs.size else None)
            row.append(None if other is None else 100.0 * (float(speed) - other) / other)
            if operating is not None:
                row.append(_margin(float(speed), operating))
            if beyond or overdamped:
                said = [] if low <= speed <= high else ["beyond the speed range: here only"]
                decrement = float(_log_decs(main, direction)[k]) if damped else 0.0
                if decrement > CRITICALLY_DAMPED_LOG_DEC:
                    said.append(f"API 684: {critically_damped_text(decrement)}")
                row.append("; ".join(said))
            rows.append(tuple(row))
    reading = "damped (roots of the characteristic function)" if damped else "undamped"
    note = (
        f"Critical speeds: {reading}, shaft gyroscopic moment (GM) "
        f"{'included' if data.rotor.shaft_gyroscopic else 'neglected'} in the model as given."
    )
    if peak:
        note += (
            " The resonance peak reading is the peak of the unbalance response at disk 1 "
            "(the paper's RP column; backward: the backward-whirl response); none for a "
            "critical speed outside the speed range or without a peak there."
        )
    if operating is not None:
        note += " Separation margin: distance to the nearest edge of the operating range."
    if overdamped:
        note += (
            " A critical speed whose log decrement exceeds pi / 2.5 = 1.26 is critically "
            "damped for API 684 (amplification factor ~ pi / log dec below 2.5, estimated "
            "from the log decrement): no separation margin is required from it."
        )
    if beyond:
        shown = units.speed_value([low, high])
        note += (
            f" Critical speeds beyond the speed range ({shown[0]:.6g}-{shown[1]:.6g} "
            f"{units.speed}) are marked: they are listed here only, not in the headlines, "
            "sweeps, orbits, mode shapes or stresses."
        )
    return Table("critical_speeds", "Critical speeds", tuple(columns), tuple(rows), note)


def _shown(convert, value: float | None) -> float | None:
    """``value`` (SI) in the report's units for people (None stays None)."""
    return None if value is None else float(convert(value))


def peak_table(data: ReportData) -> Table:
    """Resonance peaks at every disk and bearing, both whirl directions."""
    units = data.options.units
    rows = []
    tops = {
        d: data.response(d).amplitude.max(axis=0) if data.response(d).speed.size else None
        for d in ("forward", "backward")
    }
    for peak in data.peaks:
        position = data.positions[peak.position]
        sweep_top = tops[peak.direction]
        top = 0.0 if sweep_top is None else float(sweep_top[peak.position])
        amplitude = peak.amplitude if peak.found else None
        if amplitude is not None and math.isinf(amplitude):
            db = None
        elif amplitude is not None and top > 0:
            # To 0.01 dB: the highest peak is the sweep's maximum, 0 dB (not -3.5e-06,
            # the round-off of the exact maximum against the sampled one).
            db = round(20 * math.log10(amplitude / top), 2) + 0.0
        else:
            db = None
        rows.append(
            (
                position.label,
                position.x,
                peak.direction,
                peak.mode,
                _shown(units.speed_value, peak.critical_speed),
                _shown(units.speed_value, peak.speed if peak.found else None),
                _shown(units.amplitude_value, amplitude),
                db,
            )
        )
    columns = (
        "position",
        "x [m]",
        "whirl",
        "mode",
        units.speed_label("critical speed"),
        units.speed_label("peak speed"),
        units.amplitude_label("peak amplitude"),
        "peak [dB re the sweep's largest]",
    )
    note = (
        "Peaks are read off dense clusters of the sweep around each critical speed "
        "(a few hundred speeds within a few half-power widths 2 zeta Omega). No value: the "
        "response has no peak there (a node of the mode, or too much damping). Only the "
        "critical speeds of the report's modes are marked; a higher mode inside the speed "
        "range shows in the sweeps unmarked."
    )
    if not data.damped:
        note = "Undamped rotor: the response at a critical speed is unbounded (inf)."
    return Table("peaks", "Resonance peaks of the unbalance response", columns, tuple(rows), note)


def operating_table(data: ReportData) -> Table | None:
    """Largest response at each position inside the operating range."""
    if data.options.operating_range is None or not data.has_unbalance:
        return None
    low, high = data.options.operating_range
    speed = data.forward.speed
    inside = (speed >= low) & (speed <= high)
    if not inside.any():
        return None
    units = data.options.units
    rows = []
    for p, position in enumerate(data.positions):
        amplitude = data.forward.amplitude[inside, p]
        k = int(np.argmax(amplitude))
        rows.append(
            (
                position.label,
                position.x,
                float(units.amplitude_value(amplitude[k])),
                float(units.speed_value(speed[inside][k])),
            )
        )
    columns = (
        "position",
        "x [m]",
        units.amplitude_label("largest amplitude"),
        units.speed_label("at speed"),
    )
    shown = units.speed_value([low, high])
    return Table(
        "operating_response",
        f"Unbalance response in the operating range {shown[0]:.6g}-{shown[1]:.6g} {units.speed}",
        columns,
        tuple(rows),
    )


def stress_table(data: ReportData) -> Table:
    """Largest reduced stress along the shaft near each forward critical speed (Table 4)."""
    allowable = data.options.allowable_stress
    units = data.options.units
    columns = [
        "mode",
        units.speed_label("critical speed"),
        units.speed_label("evaluated at"),
        "max reduced stress [MPa]",
        "at x [m]",
        "max bending stress [MPa]",
        "max shear stress [MPa]",
    ]
    if allowable is not None:
        columns += ["allowable [MPa]", "utilisation [%]", "verdict"]
    rows = []
    for item in data.near:
        s = item.stress
        row: list[object] = [
            item.mode,
            float(units.speed_value(item.critical_speed)),
            float(units.speed_value(item.speed)),
            s.max_reduced / 1e6,
            s.x_max,
            float(s.sigma.max()) / 1e6,
            float(s.tau.max()) / 1e6,
        ]
        if allowable is not None:
            ratio = s.max_reduced / allowable
            row += [allowable / 1e6, 100.0 * ratio, "exceeds" if ratio > 1 else "ok"]
        rows.append(tuple(row))
    note = (
        "Stress amplitudes of the paper's eq. (19): bending |M| / W_b at the outer fibre, "
        "average shear |Q| / S and the reduced (von Mises) sqrt(sigma^2 + 3 tau^2); axial "
        "and torsional loads neglected."
    )
    if not data.damped:
        note += " Undamped rotor: evaluated just below each critical speed, where they are finite."
    top = data.operating_stress
    if top is not None:
        s = top.stress
        note += (
            f" At the top of the operating range, {units.speed_text(top.speed)}: max reduced "
            f"stress {s.max_reduced / 1e6:.4g} MPa at x = {s.x_max:.4g} m"
        )
        if allowable is not None:
            note += f" ({100 * s.max_reduced / allowable:.3g} % of the allowable)"
        note += "."
    return Table(
        "max_stress",
        "Maximum reduced stress near each forward critical speed",
        tuple(columns),
        tuple(rows),
        note,
    )


#: How the assessment tables show SI values: the standard's units (um, g mm).
_DISPLAY = {"m p-p": (1e6, "µm p-p"), "kg m": (1e6, "g mm")}


def _in_standard_units(
    value: float | None, unit: str, units: DisplayUnits | None = None
) -> tuple[float | None, str]:
    """A check's value in the standard's units (µm p-p, g mm), a speed in the report's."""
    if unit == "rad/s" and units is not None:
        return (None if value is None else float(units.speed_value(value))), units.speed
    factor, shown = _DISPLAY.get(unit, (1.0, unit))
    return (None if value is None else float(value) * factor), shown


def check_cells(check, units: DisplayUnits) -> tuple[float | None, float | None, str, str]:
    """``(value, limit, unit, note)`` of an API check for people: amplitudes in µm p-p
    and unbalances in g mm (as the standard writes them), speeds and the note's
    speeds in the report's unit."""
    value, unit = _in_standard_units(check.value, check.unit, units)
    limit, _ = _in_standard_units(check.limit, check.unit, units)
    return value, limit, unit, units.in_text(check.note)


def assessment_tables(data: ReportData) -> list[Table]:
    """The API 684 / 617 assessment: the machine, one table per mode, the defaults used."""
    assessment = data.assessment
    machine = data.rotor.machine
    if assessment is None or machine is None:
        return []
    units = data.options.units
    rows = [
        ("minimum operating speed", *units.speed_cells(machine.min_speed)),
        ("maximum continuous speed (MCS)", *units.speed_cells(machine.mcs)),
        ("trip speed", *units.speed_cells(machine.trip)),
    ]
    if assessment.rigid_first_critical is not None:
        rows.append(
            (
                "first critical speed, rigid supports",
                *units.speed_cells(assessment.rigid_first_critical),
            )
        )
    loads = assessment.loads
    note = (
        f"Machine kind: {machine.kind}; the standard that applies: {machine.standard}. The "
        "criteria checked are API 617 8th ed.'s, as restated in the project's spec (where "
        "the user's edition of the applicable standard differs, it wins). Verdict: "
        f"{assessment.verdict}."
    )
    if isinstance(loads, JournalLoads):
        source = (
            "given by the model file"
            if loads.source == "machine"
            else "from the weight of the shaft and disks on rigid supports"
        )
        note += (
            " Journal static loads "
            + source
            + ": "
            + ", ".join(f"B{i + 1} {w:.5g} N" for i, w in enumerate(loads.load))
            + "."
        )
    out = [
        Table(
            "api684_machine",
            "The machine's speeds",
            ("speed", *(f"[{h.split('[')[1]}" for h in units.speed_columns("speed"))),
            tuple(rows),
            note,
        )
    ]
    for mode in assessment.modes:
        body = []
        for c in mode.checks:
            value, limit, unit, text = check_cells(c, units)
            body.append((c.number, c.name, value, limit, unit, c.clause, c.status, text))
        out.append(
            Table(
                f"api684_mode_{mode.mode}",
                "M" + mode.heading.format(data.options.units.speed_text(mode.speed))[1:],
                ("#", "check", "value", "limit", "unit", "clause", "result", "note"),
                tuple(body),
            )
        )
    out.append(
        Table(
            "api684_defaults",
            "The limits used (API 617 8th ed. defaults, as restated in the project's spec)",
            ("check", "default"),
            tuple(assessment.defaults),
            "Every limit is a parameter of rotorbeam.api684; where a user's own "
            "edition of the standard differs, it wins.",
        )
    )
    return out


def tables(data: ReportData) -> dict[str, Table]:
    """Every table of the report, by key, in reading order."""
    items = [
        model_table(data),
        options_table(data),
        segments_table(data.rotor),
        disks_table(data.rotor, data.layout),
        bearings_table(data),
        pedestals_table(data),
        critical_rows(data),
        peak_table(data),
        operating_table(data),
        stress_table(data),
        *assessment_tables(data),
        static_table(data),
        forced_table(data),
        frf_table(data),
        magnetic_table(data),
        torsion_table(data),
        interference_table(data),
    ]
    return {t.key: t for t in items if t is not None}
