"""``rotorbeam show``: a model validated and printed as the solver sees it."""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence

import numpy as np

from rotorbeam.cli.common import RPM, render_table
from rotorbeam.cli.options import Subcommands, add_command
from rotorbeam.display import DisplayUnits
from rotorbeam.io import read_model
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Bearing, Rotor
from rotorbeam.model_file import Derived, ModelFile
from rotorbeam.report.tables import Table, disks_table, segments_table


def _machine_section(machine, units: DisplayUnits) -> list[str]:
    """The ``[machine]`` table as read: speeds (in the model's unit, SI beside),
    probes, clearances, stages, loads."""
    speeds = [("minimum operating speed", machine.min_speed), ("MCS", machine.mcs)]
    if machine.trip is not None:
        speeds.append(("trip speed", machine.trip))
    lines = [f"  kind: {machine.kind}"]
    lines += [f"  {name}: {_speed(value, units)}" for name, value in speeds]
    if machine.probes:
        lines.append("  probes [m]: " + ", ".join(f"{x:g}" for x in machine.probes))
    if machine.journal_loads:
        loads = ", ".join(f"B{i}: {w:g}" for i, w in enumerate(machine.journal_loads, 1))
        lines.append(f"  journal loads [N]: {loads}")
    else:
        lines.append("  journal loads: from the rotor's weight (a static solution)")
    if machine.clearances:
        rows = [
            [i, c.x, c.diametral * 1e6, c.name or "-"] for i, c in enumerate(machine.clearances, 1)
        ]
        table = render_table(["clearance", "x [m]", "diametral [um]", "name"], rows)
        lines += ["  " + line for line in table.splitlines()]
    if machine.stages:
        rows = [
            [
                i,
                st.x,
                st.power,
                st.diameter,
                st.height,
                st.density_ratio,
                machine.stage_kind(st),
            ]
            for i, st in enumerate(machine.stages, 1)
        ]
        headers = ["stage", "x [m]", "power [W]", "D [m]", "H [m]", "rho_d/rho_s", "kind"]
        lines += ["  " + line for line in render_table(headers, rows).splitlines()]
    return lines


def _cmd_show(args: argparse.Namespace) -> None:
    model = read_model(args.model)
    rotor, units = model.rotor, model.options.units
    lay = layout(rotor)
    sections = [_head(rotor, args.model), ["segments", table_text(segments_table(rotor))]]
    sections[-1] += _layers_section(rotor)
    if rotor.disks:
        disks = table_text(disks_table(rotor, lay))
        sections.append(["disks", disks, *_derived_lines(model.derived, units)])
    sections.append(["bearings", *_bearings_section(rotor, units)])
    if rotor.machine is not None:
        machine = _machine_section(rotor.machine, units)
        sections.append(["machine (for the API 684 / 617 checks)", *machine])
    sections.append(["stations (as the solver sees them)", *_stations_section(rotor, lay)])
    sections.append(
        [f"fields: {lay.n_fields} (uniform pieces between stations, each solved exactly)"]
    )
    if model.written:
        sections.append(["written with units (converted to SI on load)", *_written(model)])
    print("\n\n".join("\n".join(lines) for lines in sections))


def table_text(table: Table) -> str:
    """A report table (:mod:`rotorbeam.report.tables`) as text: the one renderer,
    :func:`rotorbeam.cli.common.render_table` (None: an empty cell)."""
    rows = [["" if v is None else v for v in row] for row in table.rows]
    return render_table(table.columns, rows)


def _head(rotor: Rotor, source: str) -> list[str]:
    """The model's name, theory and totals."""
    return [
        f"model: {rotor.name or source}",
        f"beam: {rotor.beam}; shaft gyroscopic moment: {rotor.shaft_gyroscopic}",
        f"length: {rotor.length:.6g} m; mass: {rotor.mass:.6g} kg "
        f"(shaft {rotor.shaft_mass:.6g} kg, disks {rotor.mass - rotor.shaft_mass:.6g} kg)",
    ]


def _stations_section(rotor: Rotor, lay: Layout) -> list[str]:
    """The stations as the solver sees them: supports, masses, unbalance, what is there."""
    rows = []
    for j, x in enumerate(lay.x):
        what = []
        if lay.segment_ends[j]:
            what.append("segment end" if j not in (0, lay.n_stations - 1) else "shaft end")
        what += [f"disk {i + 1}" for i in lay.disks[j]]
        what += [f"bearing {i + 1}" for i in lay.bearings[j]]
        k, c = _station_support([rotor.bearings[i] for i in lay.bearings[j]])
        rows.append(
            [
                j + 1,
                float(x),
                math.inf if lay.rigid[j] else k,
                c,
                float(lay.mass[j]),
                float(lay.Jd[j]),
                float(lay.Jp[j]),
                abs(complex(lay.unbalance[j])),
                ", ".join(what) or "-",
            ]
        )
    headers = ["#", "x [m]", "k [N/m]", "c [N s/m]", "mass [kg]", "Jd [kg m2]", "Jp [kg m2]"]
    lines = [render_table(headers + ["m e [kg m]", "what"], rows)]
    if any(_SEE_BEARINGS in row for row in rows):
        lines.append(
            f"{_SEE_BEARINGS}: an anisotropic, cross-coupled, added-mass or speed-dependent "
            "support; its matrices are listed under bearings"
        )
    return lines


def _written(model: ModelFile) -> list[str]:
    """Every field written with a unit: as written, and its SI value."""
    width = max(len(w.path) for w in model.written)
    return [f"  {w.path:<{width}}  {w.text!r} = {w.value:.10g} {w.unit}" for w in model.written]


def _layers_section(rotor: Rotor) -> list[str]:
    """The segments' layers (sleeves) and their sums (docs/theory.md section 12)."""
    layered = [(i, s) for i, s in enumerate(rotor.segments, start=1) if s.layers]
    if not layered:
        return []
    lines = ["", "layers (the segment's mass above includes them)"]
    for i, s in layered:
        for k, layer in enumerate(s.layers, start=1):
            kind = "mass only" if layer.mass_only else "stiff"
            lines.append(
                f"  segments[{i}].layers[{k}]: d {layer.diameter * 1e3:.6g} mm, d_in "
                f"{layer.inner_diameter * 1e3:.6g} mm, {layer.material.name}, {kind}"
            )
        lines.append(
            f"  segments[{i}] with its layers: E I {s.bending_stiffness:.6g} N m2, "
            f"rho S {s.mass_per_length:.6g} kg/m, rho I {s.rotary_per_length:.6g} kg m"
        )
    return lines


def _derived_lines(derived: Sequence[Derived], units: DisplayUnits) -> list[str]:
    """The disk values derived from a geometry or a grade, one line per disk and input
    form (mass, Jd, Jp share theirs), its speeds in the model's unit."""
    groups: dict[tuple[str, str], list[Derived]] = {}
    for item in derived:
        groups.setdefault((item.path.split(".")[0], item.source), []).append(item)
    lines = []
    for (disk, source), items in groups.items():
        values = ", ".join(f"{i.path.split('.')[1]} = {i.value:.6g} {i.unit}" for i in items)
        formulas = "; ".join(i.formula for i in items)
        lines.append(units.in_text(f"{disk}: {values}, from {source} ({formulas})"))
    return lines


_SEE_BEARINGS = "see bearings"


def _cross_coupled(bearing: Bearing) -> bool:
    """True if an off-diagonal entry (kyz, kzy, cyz, czy, myz, mzy) is non-zero."""
    _, matrices = bearing.table()
    return bool(np.any(matrices[:, :, 0, 1] != 0) or np.any(matrices[:, :, 1, 0] != 0))


def _has_mass(bearing: Bearing) -> bool:
    return bool(np.any(bearing.table()[1][:, 2] != 0))


def _plain(bearing: Bearing) -> bool:
    """A constant isotropic support without cross-coupling or added mass: one k, one c."""
    return (
        not bearing.tabulated
        and bearing.isotropic
        and not _cross_coupled(bearing)
        and not _has_mass(bearing)
    )


def _station_support(bearings: list[Bearing]) -> tuple[float | str, float | str]:
    """The station table's k (N/m) and c (N s/m), or "see bearings" when one number
    would not tell the truth."""
    if not all(_plain(b) for b in bearings):
        return _SEE_BEARINGS, _SEE_BEARINGS
    matrices = [b.table()[1][0] for b in bearings]
    return math.fsum(m[0, 0, 0] for m in matrices), math.fsum(m[1, 0, 0] for m in matrices)


def _matrix_lines(label: str, matrix: np.ndarray, indent: str) -> list[str]:
    """A 2x2 matrix (rows y, z) in two aligned lines after its label."""
    rows = [f"{matrix[r, 0]:>12.5g} {matrix[r, 1]:>12.5g}" for r in range(2)]
    return [f"{indent}{label:<12}{rows[0]}", f"{indent}{'':<12}{rows[1]}"]


def _matrices_lines(bearing: Bearing, matrices: np.ndarray, indent: str) -> list[str]:
    """K, C and (if non-zero) M of one table row (3, 2, 2)."""
    if bearing.rigid:
        lines = [f"{indent}{'K [N/m]':<12}rigid (pinned: W = 0 there)"]
    else:
        lines = _matrix_lines("K [N/m]", matrices[0], indent)
    lines += _matrix_lines("C [N s/m]", matrices[1], indent)
    if np.any(matrices[2] != 0):
        lines += _matrix_lines("M [kg]", matrices[2], indent)
    return lines


def _speed(value: float, units: DisplayUnits) -> str:
    """A speed in the model's unit for people, with the SI value the solver uses."""
    if units.speed == "rad/s":
        return f"{value:.6g} rad/s ({value / RPM:.6g} rpm)"
    return f"{float(units.speed_value(value)):.6g} {units.speed} ({value:.6g} rad/s)"


def _bearing_lines(number: int, bearing: Bearing, units: DisplayUnits) -> list[str]:
    """One bearing of ``show`` (numbered from 1): where, what kind, its matrices (a
    table: first and last row)."""
    name = f' "{bearing.name}"' if bearing.name else ""
    head = f"bearing {number}{name} at x = {bearing.x:.6g} m"
    speeds, matrices = bearing.table()
    kind = "isotropic" if bearing.isotropic else "anisotropic"
    if _cross_coupled(bearing):
        kind += ", cross-coupled"
    moving = _moving_lines(bearing)
    if bearing.amb is not None or bearing.whirl_table is not None:
        return [f"{head}: {kind}"] + moving
    if not bearing.tabulated:
        return [f"{head}: {kind}"] + _matrices_lines(bearing, matrices[0], "    ") + moving
    lines = [
        f"{head}: {kind}; speed table of {speeds.size} rows, {_speed(speeds[0], units)} to "
        f"{_speed(speeds[-1], units)} (PCHIP between rows, end rows held outside)",
    ]
    for row in (0, speeds.size - 1):
        lines.append(f"  at {_speed(speeds[row], units)}:")
        lines += _matrices_lines(bearing, matrices[row], "    ")
    return lines + moving


def _moving_lines(bearing: Bearing) -> list[str]:
    """A pedestal, magnetic bearing, whirl table or foundation (docs/supports.md)."""
    indent = "    "
    if bearing.pedestal is not None:
        p = bearing.pedestal
        k, c, m = p.matrices()
        lines = [f"  on a pedestal (in series): mass {p.masses[0]:.6g}, {p.masses[1]:.6g} kg"]
        return lines + _matrix_lines("K [N/m]", k, indent) + _matrix_lines("C [N s/m]", c, indent)
    if bearing.amb is not None:
        a = bearing.amb
        return [
            f"  magnetic bearing: ks {a.ks:.6g} N/m, ki {a.ki:.6g} N/A, kp {a.kp:.6g} A/m, "
            f"ki_ctrl {a.ki_ctrl:.6g} A/(m s), kd {a.kd:.6g} A s/m, tau {a.tau:.6g} s, "
            f"lag {a.lag:.6g} s (static stiffness {a.static_stiffness:.6g} N/m)"
        ]
    if bearing.whirl_table is not None:
        t = bearing.whirl_table
        speeds = "" if t.speeds is None else f", {len(t.speeds)} spin speeds"
        return [
            f"  whirl table: {len(t.frequencies)} whirl frequencies {t.frequencies[0]:.6g} to "
            f"{t.frequencies[-1]:.6g} rad/s{speeds} (taken at |Re omega|)"
        ]
    if bearing.foundation is not None:
        f = bearing.foundation
        return [
            f"  on a foundation of measured receptances: {len(f.frequencies)} frequencies "
            f"{f.frequencies[0]:.6g} to {f.frequencies[-1]:.6g} rad/s (unbalance response only)"
        ]
    return []


def _bearings_section(rotor: Rotor, units: DisplayUnits) -> list[str]:
    """Every bearing's matrices, then which supports are anisotropic and cross-coupled."""
    lines: list[str] = []
    for number, bearing in enumerate(rotor.bearings, start=1):
        lines += _bearing_lines(number, bearing, units)
    numbered = list(enumerate(rotor.bearings, start=1))
    anisotropic = [f"bearing {i}" for i, b in numbered if not b.isotropic]
    coupled = [f"bearing {i}" for i, b in numbered if _cross_coupled(b)]
    lines.append(
        "anisotropic (K_c, C_c or M_c != 0: kyy != kzz or kyz != -kzy, and the same for c, m): "
        + (", ".join(anisotropic) or "none")
    )
    lines.append(
        "cross-coupled (kyz, kzy, cyz, czy, myz or mzy != 0): " + (", ".join(coupled) or "none")
    )
    return lines


def register(sub: Subcommands) -> None:
    """``show``."""
    add_command(sub, "show", _cmd_show, "validate a model and print it as the solver sees it")
