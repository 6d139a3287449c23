"""The ``rotorbeam`` command: a thin layer over the API.

Each sub-command reads a model file, runs one analysis and prints a table for
people or, with ``--json``, one JSON object for programs. Speeds are rad/s unless
``--rpm`` is given, which changes only how input speeds are read (JSON output
stays in rad/s); every JSON document carries a ``"units"`` object. ``--units``
(default: the model's ``[analysis] units``, else rad/s, m, 0-pk, deg) chooses the
units of the tables only (:mod:`rotorbeam.display`); JSON stays SI. Long commands
draw a progress line on stderr when it is a terminal, unless ``--quiet``.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import json
import math
import os
import signal
import sys
import threading
import traceback
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np

from rotorbeam.errors import RotorbeamError, RotorbeamWarning

if TYPE_CHECKING:
    from rotorbeam.display import DisplayUnits
    from rotorbeam.model import Bearing, Rotor

__all__ = ["main"]

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


def _parse_speeds(text: str, rpm: bool) -> np.ndarray:
    """``START:STOP:N`` (N equally spaced, both ends included) or ``a,b,c``."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise ValueError
            values = np.linspace(start, stop, count)
        else:
            values = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise RotorbeamError(
            f"--speeds {text!r}: give START:STOP:N (N >= 1 equally spaced speeds) or a "
            "comma-separated list"
        ) from None
    return values * RPM if rpm else values


def _parse_speed(text: str, rpm: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        raise RotorbeamError(f"--speed {text!r}: give one spin speed") from None
    return value * RPM if rpm else value


def _load(args: argparse.Namespace):
    from rotorbeam.io import load_model

    rotor = load_model(args.model)
    if getattr(args, "no_shaft_gyroscopic", False):
        rotor = rotor.with_options(shaft_gyroscopic=False)
    return rotor


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    def cell(value: Any) -> str:
        if isinstance(value, float):
            return f"{value:.6g}"
        return str(value)

    cells = [[cell(v) for v in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def _emit(args: argparse.Namespace, document: dict[str, Any], table: Callable[[], str]) -> None:
    if args.json:
        json.dump(document, sys.stdout, indent=None if args.compact else 1, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(table())


def _floats(values: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(values).ravel()]


# --- output units and progress ------------------------------------------------


def _units(args: argparse.Namespace, rotor: Rotor) -> DisplayUnits:
    """The tables' units: ``--units``, else the model's ``[analysis] units``."""
    from rotorbeam.display import parse_units

    text = getattr(args, "units", None)
    return rotor.analysis.units if text is None else parse_units(text, field="--units")


class _Line:
    """``progress(label, fraction)`` drawn by :class:`rotorbeam.progress.Progress`
    on stderr (only when it is a terminal; never with ``--quiet``), in percent."""

    def __init__(self, args: argparse.Namespace, label: str, *, stream=None) -> None:
        from rotorbeam.progress import Progress

        enabled = False if getattr(args, "quiet", False) else None
        self.label = label
        self.line = Progress(100, label, stream=stream, enabled=enabled)

    def __enter__(self) -> _Line:
        self.line.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.line.close()

    def __call__(self, label: str, fraction: float) -> None:
        done = round(100 * min(max(fraction, 0.0), 1.0))
        self.line.advance(max(0, done - self.line.done), label=f"{self.label}: {label}")


# --- show -------------------------------------------------------------------


def _machine_section(machine) -> list[str]:
    """The ``[machine]`` table as read: speeds, probes, clearances, stages, loads."""
    speeds = [("minimum operating speed", machine.min_speed), ("MCS", machine.mcs)]
    if machine.trip is not None:
        speeds.append(("trip speed", machine.trip))
    lines = [f"  kind: {machine.kind}"]
    lines += [f"  {name}: {value:.6g} rad/s ({value / RPM:.6g} rpm)" for name, value in speeds]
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
        table = _table(["clearance", "x [m]", "diametral [um]", "name"], rows)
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
        lines += ["  " + line for line in _table(headers, rows).splitlines()]
    return lines


def _cmd_show(args: argparse.Namespace) -> None:
    from rotorbeam.io import read_model
    from rotorbeam.layout import layout

    model = read_model(args.model)
    rotor = model.rotor
    lay = layout(rotor)
    print(f"model: {rotor.name or args.model}")
    print(f"beam: {rotor.beam}; shaft gyroscopic moment: {rotor.shaft_gyroscopic}")
    print(
        f"length: {rotor.length:.6g} m; mass: {rotor.mass:.6g} kg "
        f"(shaft {rotor.shaft_mass:.6g} kg, disks {rotor.mass - rotor.shaft_mass:.6g} kg)"
    )
    print()
    print("segments")
    rows = []
    for i, s in enumerate(rotor.segments, start=1):
        rows.append(
            [
                i,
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
            ]
        )
    print(
        _table(
            [
                "#",
                "length [m]",
                "d [mm]",
                "d_in [mm]",
                "material",
                "E [GPa]",
                "G [GPa]",
                "rho [kg/m3]",
                "shear coef [-]",
                "S [m2]",
                "I [m4]",
                "mass [kg]",
            ],
            rows,
        )
    )
    if rotor.disks:
        print()
        print("disks")
        for line in _disks_section(rotor, model.derived):
            print(line)
    print()
    print("bearings")
    for line in _bearings_section(rotor):
        print(line)
    if rotor.machine is not None:
        print()
        print("machine (for the API 684 / 617 checks)")
        for line in _machine_section(rotor.machine):
            print(line)
    print()
    print("stations (as the solver sees them)")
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
    print(
        _table(
            [
                "#",
                "x [m]",
                "k [N/m]",
                "c [N s/m]",
                "mass [kg]",
                "Jd [kg m2]",
                "Jp [kg m2]",
                "m e [kg m]",
                "what",
            ],
            rows,
        )
    )
    if any(_SEE_BEARINGS in row for row in rows):
        print(
            f"{_SEE_BEARINGS}: an anisotropic, cross-coupled, added-mass or speed-dependent "
            "support; its matrices are listed under bearings"
        )
    print()
    print(f"fields: {lay.n_fields} (uniform pieces between stations, each solved exactly)")
    if model.written:
        print()
        print("written with units (converted to SI on load)")
        width = max(len(w.path) for w in model.written)
        for w in model.written:
            print(f"  {w.path:<{width}}  {w.text!r} = {w.value:.10g} {w.unit}")


def _disks_section(rotor: Rotor, derived: Sequence[Any]) -> list[str]:
    """The disks as read (SI), then the values derived from a geometry or a grade."""
    rows = [
        [i, d.x, d.mass, d.Jd, d.Jp, d.eccentricity, d.phase, abs(d.unbalance)]
        for i, d in enumerate(rotor.disks, start=1)
    ]
    headers = ["#", "x [m]", "mass [kg]", "Jd [kg m2]", "Jp [kg m2]", "e [m]", "phase [rad]"]
    lines = _table(headers + ["m e [kg m]"], rows).splitlines()
    groups: dict[tuple[str, str], list[Any]] = {}
    for item in derived:  # one line per disk and input form: mass, Jd, Jp share theirs
        groups.setdefault((item.path.split(".")[0], item.source), []).append(item)
    for (disk, source), items in groups.items():
        values = ", ".join(f"{i.path.split('.')[1]} = {i.value:.6g} {i.unit}" for i in items)
        formulas = "; ".join(i.formula for i in items)
        lines.append(f"{disk}: {values}, from {source} ({formulas})")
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


def _speed(value: float) -> str:
    return f"{value:.6g} rad/s ({value / RPM:.6g} rpm)"


def _bearing_lines(number: int, bearing: Bearing) -> list[str]:
    """One bearing of ``show`` (numbered from 1): where, what kind, its matrices (a
    table: first and last row)."""
    name = f' "{bearing.name}"' if bearing.name else ""
    head = f"bearing {number}{name} at x = {bearing.x:.6g} m"
    speeds, matrices = bearing.table()
    kind = "isotropic" if bearing.isotropic else "anisotropic"
    if _cross_coupled(bearing):
        kind += ", cross-coupled"
    if not bearing.tabulated:
        return [f"{head}: {kind}"] + _matrices_lines(bearing, matrices[0], "    ")
    lines = [
        f"{head}: {kind}; speed table of {speeds.size} rows, {_speed(speeds[0])} to "
        f"{_speed(speeds[-1])} (PCHIP between rows, end rows held outside)",
    ]
    for row in (0, speeds.size - 1):
        lines.append(f"  at {_speed(speeds[row])}:")
        lines += _matrices_lines(bearing, matrices[row], "    ")
    return lines


def _bearings_section(rotor: Rotor) -> list[str]:
    """Every bearing's matrices, then which supports are anisotropic and cross-coupled."""
    lines: list[str] = []
    for number, bearing in enumerate(rotor.bearings, start=1):
        lines += _bearing_lines(number, bearing)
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


# --- response and stress ----------------------------------------------------


def _cmd_response(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.response import unbalance_response

    rotor = _load(args)
    speeds = _parse_speeds(args.speeds, args.rpm)
    result = unbalance_response(
        rotor, speeds, at=[args.at], direction=args.direction, solver=args.solver
    )
    amplitude = result.amplitude[:, 0]
    phase = result.phase[:, 0]
    y, z = result.y[:, 0], result.z[:, 0]
    whirl = {1: "forward", -1: "backward", 0: "straight"}
    document = {
        "speed": _floats(result.speed),
        "x": float(args.at),
        "amplitude": _floats(amplitude),
        "phase": _floats(phase),
        "forward_amplitude": _floats(result.forward_amplitude[:, 0]),
        "backward_amplitude": _floats(result.backward_amplitude[:, 0]),
        "major": _floats(result.major[:, 0]),
        "minor": _floats(result.minor[:, 0]),
        "major_angle": _floats(result.major_angle[:, 0]),
        "whirl": [whirl[int(v)] for v in result.whirl[:, 0]],
        "y_amplitude": _floats(np.abs(y)),
        "y_phase": _floats(np.angle(y)),
        "z_amplitude": _floats(np.abs(z)),
        "z_phase": _floats(np.angle(z)),
        "direction": args.direction,
        "solver": args.solver,
        "units": {
            "speed": "rad/s",
            "x": "m",
            "amplitude": "m (semi-major axis of the orbit, 0-peak)",
            "phase": "rad (of the forward component)",
            "forward_amplitude": "m",
            "backward_amplitude": "m",
            "major": "m",
            "minor": "m",
            "major_angle": "rad (from y towards z)",
            "y_amplitude": "m",
            "y_phase": "rad",
            "z_amplitude": "m",
            "z_phase": "rad",
        },
    }

    units = _units(args, rotor)

    def table() -> str:
        head = f"unbalance response ({args.direction} whirl) at x = {args.at:g} m\n"
        a_ = units.amplitude_value
        if rotor.isotropic:
            rows = [
                [*units.speed_cells(s), float(a_(a)), float(units.phase_value(p))]
                for s, a, p in zip(result.speed, amplitude, phase, strict=True)
            ]
            headers = units.speed_columns("speed") + [
                units.amplitude_label("|W|"),
                units.phase_label("phase"),
            ]
            return head + _table(headers, rows)
        # Anisotropic supports: the orbit is an ellipse (semi-axes; pk-pk: the axes).
        rows = [
            [*units.speed_cells(s), *(float(a_(v)) for v in (a, b, f, k)), whirl[int(w)]]
            for s, a, b, f, k, w in zip(
                result.speed,
                result.major[:, 0],
                result.minor[:, 0],
                result.forward_amplitude[:, 0],
                result.backward_amplitude[:, 0],
                result.whirl[:, 0],
                strict=True,
            )
        ]
        headers = units.speed_columns("speed") + [
            units.amplitude_label(name) for name in ("major", "minor", "|A|", "|B|")
        ]
        head += "orbit axes; |A|, |B|: forward and backward circular components\n"
        return head + _table(headers + ["whirl"], rows)

    _emit(args, document, table)


def _cmd_stress(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.stress import shaft_stresses

    rotor = _load(args)
    speed = _parse_speed(args.speed, args.rpm)
    result = shaft_stresses(rotor, speed, direction=args.direction, solver=args.solver)
    document = {
        "speed": result.speed,
        "x": _floats(result.x),
        "deflection": _floats(result.deflection),
        "moment": _floats(result.moment),
        "shear": _floats(result.shear),
        "sigma": _floats(result.sigma),
        "tau": _floats(result.tau),
        "reduced": _floats(result.reduced),
        "max_reduced": result.max_reduced,
        "x_max": result.x_max,
        "direction": args.direction,
        "solver": args.solver,
        "units": {
            "speed": "rad/s",
            "x": "m",
            "deflection": "m",
            "moment": "N m",
            "shear": "N",
            "sigma": "Pa",
            "tau": "Pa",
            "reduced": "Pa",
            "max_reduced": "Pa",
            "x_max": "m",
        },
    }

    units = _units(args, rotor)

    def table() -> str:
        step = max(1, len(result.x) // 40)
        keep = sorted(set(range(0, len(result.x), step)) | {int(np.argmax(result.reduced))})
        rows = [
            [
                float(result.x[i]),
                float(units.amplitude_value(result.deflection[i])),
                float(result.moment[i]),
                float(result.shear[i]),
                float(result.sigma[i] / 1e6),
                float(result.tau[i] / 1e6),
                float(result.reduced[i] / 1e6),
            ]
            for i in keep
        ]
        head = (
            f"stress amplitudes along the shaft at {units.speed_text(result.speed)}, "
            f"{args.direction} whirl\n"
        )
        tail = (
            f"\nmaximum reduced stress {result.max_reduced / 1e6:.6g} MPa at x = "
            f"{result.x_max:.6g} m"
        )
        headers = ["x [m]", units.amplitude_label("|W|"), "|M| [N m]", "|Q| [N]"]
        headers += ["sigma [MPa]", "tau [MPa]"]
        return head + _table(headers + ["reduced [MPa]"], rows) + tail

    _emit(args, document, table)


# --- critical speeds, whirl, Campbell, modes -----------------------------------


def _list(values) -> list[float | None]:
    return [None if not np.isfinite(v) else float(v) for v in np.asarray(values, float)]


def _cmd_critical_speeds(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.critical import critical_speeds

    rotor = _load(args)
    limit = None if args.max is None else args.max * (RPM if args.rpm else 1.0)
    count = None if limit is not None else args.count
    result = critical_speeds(
        rotor, count=count, max_speed=limit, method=args.method, at=args.at, solver=args.solver
    )
    document: dict[str, Any] = {
        "units": "rad/s",
        "forward": _list(result.forward),
        "backward": _list(result.backward),
        "method": result.method,
        "shaft_gyroscopic": result.shaft_gyroscopic,
    }
    if result.forward_log_dec is not None:
        document["forward_log_dec"] = _list(result.forward_log_dec)
        document["backward_log_dec"] = _list(result.backward_log_dec)
    units = _units(args, rotor)

    def table() -> str:
        rows = []
        for name in ("forward", "backward"):
            speeds = result.direction(name)
            decs = result.log_dec(name)
            for k, speed in enumerate(speeds):
                row = [name, k + 1, *units.speed_cells(speed)]
                if decs is not None:
                    row.append(float(decs[k]))
                rows.append(row)
        headers = ["direction", "mode", *units.speed_columns("speed")]
        if result.forward_log_dec is not None:
            headers.append("log dec [-]")
        gyro = "included" if result.shaft_gyroscopic else "neglected"
        head = f"critical speeds ({result.method}; shaft gyroscopic moment {gyro})\n"
        return head + _table(headers, rows)

    _emit(args, document, table)


def _whirl_document(whirl) -> dict[str, Any]:
    names = ("forward", "backward")
    names += tuple(n for n in ("mixed", "planar") if getattr(whirl, n).eigenvalue.size)
    document: dict[str, Any] = {}
    for name in names:
        roots = getattr(whirl, name)
        document[name] = {
            "frequency": _floats(roots.frequency),
            "log_dec": _floats(roots.log_dec),
            "damping_ratio": _floats(roots.damping_ratio),
        }
        if roots.forward_share is not None:
            document[name]["forward_energy_share"] = _floats(roots.forward_share)
    return document


def _frequency_headers(units: DisplayUnits) -> list[str]:
    """Whirl frequency columns: the chosen unit, and Hz beside rad/s as before."""
    headers = [units.speed_label("frequency")]
    return headers + ["frequency [Hz]"] if units.speed == "rad/s" else headers


def _frequency_cells(units: DisplayUnits, value: float) -> list[float]:
    cells = [float(units.speed_value(value))]
    return cells + [float(value / (2 * math.pi))] if units.speed == "rad/s" else cells


def _cmd_whirl(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.whirl import whirl_frequencies

    rotor = _load(args)
    speed = _parse_speed(args.speed, args.rpm)
    whirl = whirl_frequencies(rotor, speed, count=args.count, solver=args.solver)
    document = {"speed": speed, **_whirl_document(whirl)}
    document["overdamped_decay_rate"] = _floats(whirl.overdamped_decay_rate)
    document["units"] = {
        "speed": "rad/s",
        "frequency": "rad/s",
        "log_dec": "1",
        "damping_ratio": "1",
        "overdamped_decay_rate": "1/s",
        "forward_energy_share": "1 (forward share of the shaft's kinetic energy)",
    }
    units = _units(args, rotor)

    def table() -> str:
        rows = []
        for name in ("forward", "backward", "mixed", "planar"):
            roots = getattr(whirl, name)
            for k in range(roots.eigenvalue.size):
                rows.append(
                    [
                        name,
                        k + 1,
                        *_frequency_cells(units, roots.frequency[k]),
                        float(roots.log_dec[k]),
                        float(roots.damping_ratio[k]),
                    ]
                )
        head = f"whirl at spin {units.speed_text(speed)}\n"
        headers = ["direction", "mode", *_frequency_headers(units), "log dec [-]"]
        body = _table(headers + ["damping ratio [-]"], rows)
        if whirl.overdamped_decay_rate.size:
            body += "\noverdamped (non-oscillating) roots, decay rate [1/s]: " + ", ".join(
                f"{v:.6g}" for v in whirl.overdamped_decay_rate
            )
        return head + body

    _emit(args, document, table)


def _cmd_campbell(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.campbell import campbell

    rotor = _load(args)
    speeds = _parse_speeds(args.speeds, args.rpm)
    with _Line(args, "Campbell diagram") as line:
        result = campbell(rotor, speeds, count=args.count, solver=args.solver, progress=line)
    units = _units(args, rotor)
    document = {
        "speed": _floats(result.speed),
        "branches": [
            {
                "direction": result.direction[b],
                "frequency": _list(result.frequency[:, b]),
                "log_dec": _list(result.log_dec[:, b]),
            }
            for b in range(len(result.direction))
        ],
        "crossings": [
            {"direction": c.direction, "branch": c.branch, "speed": c.speed, "log_dec": c.log_dec}
            for c in result.crossings
        ],
        "units": {"speed": "rad/s", "frequency": "rad/s", "log_dec": "1"},
    }

    def table() -> str:
        labels = [
            f"{d[0].upper()}{sum(1 for x in result.direction[: b + 1] if x == d)}"
            for b, d in enumerate(result.direction)
        ]
        headers = [units.speed_label("speed")] + [units.speed_label(label) for label in labels]
        rows = [
            [float(units.speed_value(result.speed[k]))]
            + [float(v) for v in units.speed_value(result.frequency[k])]
            for k in range(result.speed.size)
        ]
        crossings = "\n".join(
            f"  branch {labels[c.branch]}: critical speed {units.speed_text(c.speed)}, "
            f"log dec {c.log_dec:.4g}"
            for c in result.crossings
        )
        return (
            "Campbell diagram: damped natural frequencies (F forward, B backward)\n"
            + _table(headers, rows)
            + "\ncrossings with the 1X line:\n"
            + (crossings or "  none in this speed range")
        )

    _emit(args, document, table)


def _cmd_modes(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.modes import critical_mode_shapes

    rotor = _load(args)
    shapes = critical_mode_shapes(rotor, count=args.count, method=args.method)
    document = {
        "modes": [
            {
                "direction": m.direction,
                "speed": m.speed,
                "whirl_frequency": float(abs(m.eigenvalue.real)),
                "log_dec": m.log_dec,
                "x": _floats(m.x),
                "W_real": _floats(m.W.real),
                "W_imag": _floats(m.W.imag),
            }
            for m in shapes
        ],
        "method": args.method,
        "units": {"speed": "rad/s", "whirl_frequency": "rad/s", "x": "m", "W": "1 (max |W| = 1)"},
    }

    units = _units(args, rotor)

    def table() -> str:
        rows = []
        for m in shapes:
            nodes = np.flatnonzero(np.diff(np.sign(m.W.real)) != 0)
            rows.append(
                [
                    m.direction,
                    *units.speed_cells(m.speed),
                    m.log_dec,
                    len(nodes),
                    float(m.x[int(np.argmax(np.abs(m.W)))]),
                ]
            )
        headers = ["direction", *units.speed_columns("speed"), "log dec [-]", "nodes [-]"]
        return "mode shapes at the critical speeds\n" + _table(headers + ["max |W| at [m]"], rows)

    _emit(args, document, table)


# --- report -----------------------------------------------------------------


def _report_summary(data, index) -> str:
    """One screen: critical speeds, peak responses, largest stress, where the report is."""
    from rotorbeam.report import highlights

    rotor = data.rotor
    units = rotor.analysis.units
    lines = [
        f"{rotor.name or data.source}: {len(rotor.segments)} segments, {len(rotor.disks)} "
        f"disks, {len(rotor.bearings)} bearings, {rotor.mass:.4g} kg, {rotor.length:.4g} m",
        "",
    ]
    critical = data.critical
    rows = []
    for k in range(max(critical.forward.size, critical.backward.size)):
        row: list[Any] = [k + 1]
        for name in ("forward", "backward"):
            speeds, decs = critical.direction(name), critical.log_dec(name)
            row.append(float(units.speed_value(speeds[k])) if k < speeds.size else "-")
            if decs is not None:
                row.append(float(decs[k]) if k < decs.size else "-")
        rows.append(row)
    headers = ["mode", units.speed_label("forward")]
    if data.damped:
        headers.append("log dec")
    headers.append(units.speed_label("backward"))
    if data.damped:
        headers.append("log dec")
    lines += ["critical speeds", _table(headers, rows), ""]
    if data.has_unbalance and not data.damped:
        lines += ["resonance peaks: unbounded at every critical speed (undamped bearings)", ""]
    elif data.has_unbalance:
        rows = []
        for p, position in enumerate(data.positions):
            peaks = [q for q in data.peaks_at(p) if q.found]
            if peaks:
                top = max(peaks, key=lambda q: q.amplitude)
                rows.append(
                    [
                        position.label,
                        float(position.x),
                        float(units.amplitude_value(top.amplitude)),
                        float(units.speed_value(top.speed)),
                    ]
                )
        if rows:
            lines += [
                "largest resonance peak at each disk and bearing (forward whirl)",
                _table(
                    [
                        "position",
                        "x [m]",
                        units.amplitude_label("|W|"),
                        units.speed_label("at"),
                    ],
                    rows,
                ),
                "",
            ]
    for what, value, _ in highlights(data):
        if what in ("largest reduced stress", "operating range", "warnings"):
            lines.append(f"{what}: {value}")
    lines.append(f"report: {index}")
    return "\n".join(lines)


def _check_folder(output: str) -> None:
    """Refuse an output folder that cannot be one, before any work is done."""
    from pathlib import Path

    path = Path(output)
    for place in (path, *path.parents):
        if place.exists() and not place.is_dir():
            what = "is a file" if place == path else f"{place} is a file"
            raise RotorbeamError(f"-o {output}: {what}, not a folder; give a folder for the report")
        if place.exists():
            return


def _cmd_report(args: argparse.Namespace) -> None:
    from rotorbeam._gc import few_collections
    from rotorbeam.report import build_report
    from rotorbeam.report.analyses import with_analysis

    _check_folder(args.output)
    rotor = with_analysis(_load(args), speed_points=args.speed_points, modes=args.modes)
    if getattr(args, "units", None) is not None:
        rotor = with_analysis(rotor, units=_units(args, rotor))
    # While the report runs, fewer garbage collections (rotorbeam._gc: with the default
    # thresholds the collector took a tenth of the analyses' time). Restored after.
    with few_collections(), _Line(args, "report") as line:
        data, index = build_report(
            rotor, args.output, source=args.model, progress=line, parallel=True
        )
    print(_report_summary(data, index))


# --- API 684 / 617 ------------------------------------------------------------


def _none(value) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def _cmd_peaks(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.peaks import resonance_peaks

    rotor, _ = _load_machine(args)
    speeds = None if args.speeds is None else _parse_speeds(args.speeds, args.rpm)
    result = resonance_peaks(rotor, at=args.at, speeds=speeds, count=args.count, solver=args.solver)
    rows = [
        {
            "speed": float(s),
            "amplitude": float(a),
            "half_power": [_none(h[0]), _none(h[1])],
            "amplification_factor": _none(af),
        }
        for s, a, h, af in zip(
            result.speed,
            result.amplitude,
            result.half_power,
            result.amplification_factor,
            strict=True,
        )
    ]
    document = {
        "x": result.x,
        "speed_range": list(result.speed_range),
        "peaks": rows,
        "units": {
            "speed": "rad/s",
            "amplitude": "m (semi-major axis of the orbit, 0-peak)",
            "half_power": "rad/s",
            "amplification_factor": "-",
            "x": "m",
        },
    }

    units = _units(args, rotor)

    def table() -> str:
        body = [
            [
                k + 1,
                *units.speed_cells(r["speed"]),
                float(units.amplitude_value(r["amplitude"])),
                *(
                    ["-", "-"]
                    if None in r["half_power"]
                    else [float(units.speed_value(h)) for h in r["half_power"]]
                ),
                "-" if r["amplification_factor"] is None else r["amplification_factor"],
            ]
            for k, r in enumerate(rows)
        ]
        head = f"resonance peaks of the unbalance response at x = {result.x:g} m\n"
        return head + _table(
            [
                "peak",
                *units.speed_columns("speed"),
                units.amplitude_label("amplitude"),
                units.speed_label("N1"),
                units.speed_label("N2"),
                "AF [-]",
            ],
            body,
        )

    _emit(args, document, table)


def _load_machine(args: argparse.Namespace):
    """The rotor and its ``[machine]`` table's Machine (``rotor.machine``, None if absent)."""
    rotor = _load(args)
    return rotor, rotor.machine


def _cmd_stability(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.api684 import anticipated_cross_coupling
    from rotorbeam.analysis.stability import level1_stability

    rotor, machine = _load_machine(args)
    staged = machine is not None and bool(machine.stages)
    if (args.speed is None or args.at is None) and not staged:
        raise RotorbeamError(
            "stability: give --speed and --at, or a [machine] table with mcs and "
            "[[machine.stages]] (whose MCS and stage positions are then used)"
        )
    speed = machine.mcs if args.speed is None else _parse_speed(args.speed, args.rpm)
    q_a = weights = None
    if staged:
        q = anticipated_cross_coupling(machine.stages, speed, kind=machine.kind)
        q_a = float(q.sum())
    if args.at is None:
        at = [s.x for s in machine.stages]
        weights = q / q.sum()
    else:
        try:
            at = [float(v) for v in args.at.split(",")]
        except ValueError:
            raise RotorbeamError(f"--at {args.at!r}: give positions in m, a or a,b,c") from None
    with _Line(args, "Level I stability") as line:
        result = level1_stability(
            rotor,
            speed=speed,
            at=at,
            q_a=q_a,
            q_max=args.q_max,
            weights=weights,
            points=args.points,
            solver=args.solver,
            progress=line,
        )
    units = _units(args, rotor)
    document = {
        "speed": result.speed,
        "x": _floats(result.x),
        "q": _floats(result.q),
        "log_dec": _floats(result.log_dec),
        "frequency": _floats(result.frequency),
        "q_0": _none(result.q_0),
        "frequency_at_q_0": _none(result.frequency_at_q_0),
        "q_a": result.q_a,
        "log_dec_at_q_a": result.log_dec_at_q_a,
        "ratio": _none(result.ratio),
        "verdict": _verdict(result.status) if result.q_a is not None else None,
        "status": result.status,
        "units": {
            "q": "N/m",
            "q_0": "N/m",
            "q_a": "N/m",
            "speed": "rad/s",
            "frequency": "rad/s",
            "frequency_at_q_0": "rad/s",
            "x": "m",
            "log_dec": "-",
        },
    }

    def table() -> str:
        body = [
            [float(q), float(d), float(units.speed_value(f))]
            for q, d, f in zip(result.q, result.log_dec, result.frequency, strict=True)
        ]
        head = (
            f"Level I stability at {units.speed_text(result.speed)}, cross-coupling at x = "
            f"{', '.join(f'{v:g}' for v in result.x)} m\n"
        )
        there = float(units.speed_value(result.frequency_at_q_0))
        tail = f"\nQ_0 = {result.q_0:.6g} N/m, frequency there {there:.6g} {units.speed}"
        if result.q_a is not None:
            tail += (
                f"\nQ_A = {result.q_a:.6g} N/m: Q_0/Q_A = {result.ratio:.4g} "
                f"({result.status['Q_0/Q_A']}), log dec at Q_A = {result.log_dec_at_q_a:.4g} "
                f"({result.status['delta_A']})"
            )
        headers = ["Q [N/m]", "log dec [-]", units.speed_label("frequency")]
        return head + _table(headers, body) + tail

    _emit(args, document, table)


def _verdict(status: dict[str, str]) -> str:
    """``"pass"`` if every Level I criterion passes, else ``"fail"`` (or ``"not checked"``)."""
    values = set(status.values())
    return "fail" if "fail" in values else "pass" if values == {"pass"} else "not checked"


def _parse_stiffness(text: str) -> np.ndarray:
    """``START:STOP:N`` (N log-spaced, both ends included) or ``a,b,c``, N/m."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            start_, stop_, n = float(start), float(stop), int(count)
            if not (0 < start_ < stop_ and n >= 1):
                raise ValueError
            return np.logspace(np.log10(start_), np.log10(stop_), n)
        return np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise RotorbeamError(
            f"--stiffness {text!r}: give START:STOP:N (N log-spaced stiffnesses, 0 < START "
            "< STOP, N/m) or a comma-separated list"
        ) from None


def _cmd_ucs(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.ucs import critical_speed_map

    rotor, _ = _load_machine(args)
    stiffness = _parse_stiffness(args.stiffness)
    with _Line(args, "critical speed map") as line:
        result = critical_speed_map(
            rotor, stiffness, count=args.count, solver=args.solver, progress=line
        )
    units = _units(args, rotor)
    document = {
        "stiffness": _list(result.stiffness),
        "forward": [_list(row) for row in result.forward],
        "intersections": [
            {
                "mode": c.mode,
                "bearing": c.bearing,
                "axis": c.axis,
                "speed": c.speed,
                "stiffness": c.stiffness,
                "extrapolated": c.extrapolated,
            }
            for c in result.intersections
        ],
        "units": {"stiffness": "N/m (null: rigid)", "forward": "rad/s", "speed": "rad/s"},
    }

    def table() -> str:
        headers = ["k [N/m]"] + [units.speed_label(f"mode {i + 1}") for i in range(args.count)]
        body = [
            [float(k), *map(float, units.speed_value(row))]
            for k, row in zip(result.stiffness, result.forward, strict=True)
        ]
        text = "undamped critical speed map (forward)\n" + _table(headers, body)
        if result.intersections:
            text += "\n\nintersections with the bearings' stiffness\n" + _table(
                ["mode", "bearing", "axis", *units.speed_columns("speed"), "k [N/m]"],
                [
                    [c.mode, c.bearing, c.axis, *units.speed_cells(c.speed), c.stiffness]
                    for c in result.intersections
                ],
            )
        return text

    _emit(args, document, table)


def _unbalance_document(run) -> dict[str, Any] | None:
    """The standard unbalance run of one mode, for ``api684 --json`` (SI)."""
    if run is None:
        return None
    p = run.placement
    return {
        "placement": p.kind,
        "antinodes": list(p.antinodes),
        "disks": list(p.disks),
        "x": list(p.x),
        "amount": list(p.amount),
        "phase": list(p.phase),
        "weight": list(p.weight),
        "probes": _floats(run.probes),
        "probe_amplitude": _floats(run.probe_amplitude),
        "probe_speed": _floats(run.probe_speed),
        "a_max": run.a_max,
        "a_vl": run.a_vl,
        "scale_factor": run.scale_factor,
        "clearances": [
            {
                "name": c.name,
                "x": c.x,
                "clearance_amplitude": float(run.clearance_amplitude[j]),
                "clearance_speed": float(run.clearance_speed[j]),
                "scaled_amplitude": _none(run.scaled_amplitude[j]),
                "clearance_limit": float(run.clearance_limit[j]),
                "status": run.clearance_status[j],
            }
            for j, c in enumerate(run.clearances)
        ],
    }


def _cmd_api684(args: argparse.Namespace) -> None:
    from rotorbeam.analysis.api684 import api684_checks

    rotor, machine = _load_machine(args)
    if machine is None:
        raise RotorbeamError(
            "machine: the model file has no [machine] table (min_speed, mcs in rad/s, ...): "
            "the API checks need the operating range"
        )
    assessment = api684_checks(
        rotor, machine, count=args.count, stability_points=args.stability_points
    )
    modes, notes = assessment.modes, assessment.notes
    loads = assessment.loads
    document = {
        "machine": {
            "min_speed": machine.min_speed,
            "mcs": machine.mcs,
            "trip": machine.trip,
            "kind": machine.kind,
        },
        "journal_loads": None
        if loads is None
        else {"x": _floats(loads.x), "load": _floats(loads.load), "source": loads.source},
        "rigid_first_critical": assessment.rigid_first_critical,
        "modes": [
            {
                "mode": m.mode,
                "speed": m.speed,
                "probe": m.probe,
                "unbalance": _unbalance_document(m.unbalance),
                "checks": [
                    {
                        "number": c.number,
                        "name": c.name,
                        "value": _none(c.value),
                        "limit": _none(c.limit),
                        "unit": c.unit,
                        "clause": c.clause,
                        "status": c.status,
                        "note": c.note,
                    }
                    for c in m.checks
                ],
            }
            for m in modes
        ],
        "not_checked": list(notes),
        "defaults": dict(assessment.defaults),
        "units": {
            "speed": "rad/s",
            "probe": "m",
            "min_speed": "rad/s",
            "mcs": "rad/s",
            "trip": "rad/s",
            "rigid_first_critical": "rad/s",
            "load": "N",
            "x": "m",
            "amount": "kg m",
            "phase": "rad",
            "weight": "kg",
            "probe_amplitude": "m peak-to-peak (major axis)",
            "clearance_amplitude": "m peak-to-peak (major axis, unscaled)",
            "a_max": "m peak-to-peak",
            "a_vl": "m peak-to-peak",
            "scaled_amplitude": "m peak-to-peak",
            "clearance_limit": "m",
            "probe_speed": "rad/s",
            "clearance_speed": "rad/s",
            "value": "the check's unit",
        },
    }

    def table() -> str:
        parts = []
        for m in modes:
            head = (
                f"mode {m.mode}: peak at {m.speed:.6g} rad/s ({m.speed / RPM:.6g} rpm), "
                f"read at x = {m.probe:g} m"
            )
            body = [
                [
                    c.number,
                    c.name,
                    "-" if c.value is None else float(c.value),
                    "-" if c.limit is None else float(c.limit),
                    c.unit,
                    c.clause,
                    c.status,
                ]
                for c in m.checks
            ]
            parts.append(
                head
                + "\n"
                + _table(["#", "check", "value", "limit", "unit", "clause", "result"], body)
            )
        parts += [f"note: {n}" for n in notes]
        return "\n\n".join(parts)

    _emit(args, document, table)


# --- design studies -----------------------------------------------------------


def _cmd_study(args: argparse.Namespace) -> None:
    from rotorbeam.study import load_study, run_study, write_study_report
    from rotorbeam.study.sensitivity import sensitivity

    study = load_study(args.study)
    run = run_study(study, args.output, workers=args.workers, scheduler=args.scheduler)
    report = write_study_report(study, run, args.output)
    results = run.results
    document = results.document()
    document["engine"] = {
        "kind": run.engine.kind,
        "workers": run.engine.workers,
        "scheduler": run.engine.scheduler,
    }
    document["sensitivity"] = sensitivity(results, study.sampling.method)
    document["files"] = {
        "folder": str(args.output),
        "csv": "results.csv",
        "netcdf": "results.nc" if (run.folder / "results.nc").exists() else None,
        "report": report.name,
        "sensitivity": "sensitivity.json",
    }

    def table() -> str:
        status = results.text["status"]
        lines = [
            f"study {study.source.name}: {results.n_samples} samples ({study.sampling.method}), "
            f"{status.count('ok')} ok, {status.count('failed')} failed, "
            f"{status.count('pending')} pending; {run.resumed} resumed from disk",
            f"engine: {run.engine.kind}, {run.engine.workers} worker(s); {run.seconds:.1f} s",
            f"results: {run.folder / 'results.csv'}; report: {report}",
        ]
        forward = results.arrays["forward_critical_speeds"]
        for m in range(results.modes):
            column = forward[results.ok, m]
            column = column[np.isfinite(column)]
            if column.size:
                lines.append(
                    f"forward critical speed {m + 1}: {column.min():.6g} to "
                    f"{column.max():.6g} rad/s"
                )
        return "\n".join(lines)

    _emit(args, document, table)


# --- parser -----------------------------------------------------------------


def _version() -> str:
    """The installed distribution's version, else the package's ``__version__``."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rotorbeam")
    except PackageNotFoundError:
        from rotorbeam import __version__

        return __version__


class _Parser(argparse.ArgumentParser):
    """Usage errors as one ``error:`` line too, pointing at ``--help``."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {self.prog}: {_one_line(message)} (see {self.prog} --help)\n")


def _debug(p: argparse.ArgumentParser, default: object) -> None:
    p.add_argument(
        "--debug",
        action="store_true",
        default=default,
        help="show the traceback of a failure",
    )
    p.add_argument(
        "--timeout",
        type=_seconds,
        default=default if default is argparse.SUPPRESS else DEFAULT_TIMEOUT,
        metavar="SECONDS",
        help=f"stop with an error after this long (default {DEFAULT_TIMEOUT:g} s; 0: no limit)",
    )


#: Wall-clock limit of one command, s: every search is bounded on its own (capped model
#: sizes, iterations and eigenvalue counts), and this stops whatever still runs too long.
DEFAULT_TIMEOUT = 1800.0


class _Timeout(Exception):
    """Raised in the main thread when the command's wall-clock limit has passed."""


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise argparse.ArgumentTypeError(
            f"--timeout {text!r}: give a number of seconds >= 0 (0: no limit)"
        )
    return value


@contextlib.contextmanager
def _time_limit(seconds: float):
    """Raise :class:`_Timeout` after ``seconds`` of wall-clock time (0: no limit).

    Uses the interval timer of Unix; where there is none (Windows) or outside the
    main thread, the command runs without a limit.
    """
    usable = (
        seconds > 0.0
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def expire(signum, frame):
        raise _Timeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rotorbeam",
        description="Exact rotordynamics of multi-step Timoshenko rotors (no mesh).",
    )
    parser.add_argument("--version", action="version", version=f"rotorbeam {_version()}")
    _debug(parser, False)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name: str, run: Callable[[argparse.Namespace], None], help: str):
        p = sub.add_parser(name, help=help, description=help)
        p.add_argument("model", help="model file (TOML; SI numbers, or with units: '120 mm')")
        _debug(p, argparse.SUPPRESS)  # after the command too, without undoing one before it
        p.set_defaults(run=run)
        return p

    def outputs(p: argparse.ArgumentParser) -> None:
        p.add_argument("--json", action="store_true", help="print one JSON object")
        p.add_argument("--compact", action="store_true", help="JSON on one line")

    def solver(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--solver",
            choices=["assembled", "chain"],
            default="assembled",
            help="stable assembly (default) or the paper's chain",
        )

    def rpm(p: argparse.ArgumentParser) -> None:
        p.add_argument("--rpm", action="store_true", help="input speeds are in rpm")

    def units(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--units",
            default=None,
            metavar="LIST",
            help="units of the table, e.g. rpm,um,pk-pk (speed rad/s|rpm|Hz, amplitude "
            "m|mm|um|mil, 0-pk|pk-pk, phase deg|rad; default: the model's [analysis] "
            "units, else rad/s,m,0-pk,deg); JSON stays SI",
        )

    def quiet(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--quiet", action="store_true", help="no progress line on stderr (a terminal only)"
        )

    command("show", _cmd_show, "validate a model and print it as the solver sees it")

    p = command("response", _cmd_response, "synchronous unbalance response at one position")
    p.add_argument("--speeds", required=True, help="START:STOP:N or a,b,c (rad/s)")
    p.add_argument("--at", required=True, type=float, help="axial position, m")
    p.add_argument("--direction", choices=["forward", "backward"], default="forward")
    rpm(p)
    solver(p)
    units(p)
    outputs(p)

    def gyro(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--no-shaft-gyroscopic",
            action="store_true",
            help="neglect the shaft's gyroscopic moment (the disks keep theirs)",
        )

    p = command("critical-speeds", _cmd_critical_speeds, "forward and backward critical speeds")
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    p.add_argument("--max", type=float, default=None, help="all up to this speed instead")
    p.add_argument(
        "--method",
        choices=["auto", "undamped", "damped", "peak", "min-delta"],
        default="auto",
        help="damped rotors: rigorous (damped), response peak, or min |Delta|",
    )
    p.add_argument("--at", type=float, default=None, help="position of the peak reading, m")
    gyro(p)
    rpm(p)
    solver(p)
    units(p)
    outputs(p)

    p = command("whirl", _cmd_whirl, "whirl frequencies and log decrements at one spin speed")
    p.add_argument("--speed", required=True, help="spin speed (rad/s)")
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    gyro(p)
    rpm(p)
    solver(p)
    units(p)
    outputs(p)

    p = command("campbell", _cmd_campbell, "Campbell diagram data over a speed range")
    p.add_argument("--speeds", required=True, help="START:STOP:N or a,b,c (rad/s)")
    p.add_argument("--count", type=int, default=4, help="branches of each direction")
    gyro(p)
    rpm(p)
    solver(p)
    units(p)
    quiet(p)
    outputs(p)

    p = command("modes", _cmd_modes, "mode shapes at the critical speeds")
    p.add_argument("--count", type=int, default=4, help="how many of each direction")
    p.add_argument("--method", choices=["svd", "natanson"], default="svd")
    gyro(p)
    units(p)
    outputs(p)

    p = command(
        "report",
        _cmd_report,
        "all analyses in one engineering report: OUTDIR/index.html, figures/ and data/",
    )
    p.add_argument("-o", "--output", default="report", help="report folder (default: report)")
    p.add_argument(
        "--speed-points",
        type=int,
        default=None,
        help="uniform speeds of the sweeps (default: the model's [analysis], else 2000)",
    )
    p.add_argument(
        "--modes",
        type=int,
        default=None,
        help="critical speeds of each direction (default: the model's [analysis], else 4)",
    )
    units(p)
    quiet(p)

    p = command("stress", _cmd_stress, "stress amplitudes along the shaft at one speed")
    p.add_argument("--speed", required=True, help="spin speed (rad/s)")
    p.add_argument("--direction", choices=["forward", "backward"], default="forward")
    rpm(p)
    solver(p)
    units(p)
    outputs(p)

    p = command("peaks", _cmd_peaks, "resonance peaks, half-power speeds and amplification factors")
    p.add_argument("--at", required=True, type=float, help="axial position, m")
    p.add_argument("--speeds", default=None, help="sweep START:STOP:N or a,b,c (rad/s)")
    p.add_argument("--count", type=int, default=4, help="damped critical speeds seeding it")
    gyro(p)
    rpm(p)
    solver(p)
    units(p)
    outputs(p)

    p = command("stability", _cmd_stability, "API 617 Level I stability: log dec against Q")
    p.add_argument(
        "--speed", default=None, help="spin speed (rad/s); default: the [machine] table's mcs"
    )
    p.add_argument(
        "--at",
        default=None,
        help="position(s) of the cross-coupling, m (a,b,..); default: the [machine] stages",
    )
    p.add_argument("--q-max", type=float, default=None, help="end of the sweep, N/m")
    p.add_argument("--points", type=int, default=21, help="values of Q in the sweep")
    gyro(p)
    rpm(p)
    solver(p)
    units(p)
    quiet(p)
    outputs(p)

    p = command("ucs", _cmd_ucs, "undamped critical speed map against support stiffness")
    p.add_argument("--stiffness", default="1e5:1e10:11", help="START:STOP:N log-spaced, N/m")
    p.add_argument("--count", type=int, default=4, help="forward critical speeds per stiffness")
    gyro(p)
    solver(p)
    units(p)
    quiet(p)
    outputs(p)

    p = command("api684", _cmd_api684, "API 684 / 617 lateral checks from the [machine] table")
    p.add_argument("--count", type=int, default=4, help="damped critical speeds seeding peaks")
    p.add_argument(
        "--stability-points", type=int, default=21, help="values of Q in the Level I sweep"
    )
    gyro(p)
    outputs(p)

    help_ = "design study: a parameter sweep or Monte Carlo over a model file"
    p = sub.add_parser("study", help=help_, description=help_)
    p.add_argument("study", help="study file (TOML: model, [[parameters]], [sampling], [outputs])")
    _debug(p, argparse.SUPPRESS)
    p.set_defaults(run=_cmd_study)
    p.add_argument("-o", "--output", required=True, help="output folder (resumed if it exists)")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    p.add_argument("--scheduler", default=None, help="run on this Dask scheduler (address)")
    outputs(p)
    return parser


def _one_line(text: str) -> str:
    """``text`` on one line: its lines joined, blank ones dropped."""
    return " ".join(line.strip() for line in str(text).splitlines() if line.strip())


def _describe(error: BaseException) -> tuple[str, int]:
    """The ``error:`` line and exit status for an exception that ended a command."""
    if isinstance(error, RotorbeamError):
        return str(error), 2
    if isinstance(error, OSError):
        where = f"{error.filename}: " if error.filename else ""
        return f"{where}{error.strerror or error}", 1
    if isinstance(error, MemoryError):
        return "out of memory: try fewer speeds or a smaller model", 1
    name = type(error).__name__
    return (
        f"internal error ({name}: {error}); please report it with the model file "
        "(rerun with --debug for the traceback)",
        1,
    )


def _quiet_stdout() -> None:
    """Point stdout at devnull after a broken pipe, so that exiting does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # no file descriptor (captured output)
        pass


def _print_warnings(caught: list[warnings.WarningMessage]) -> None:
    seen: set[str] = set()
    for warning in caught:
        text = _one_line(str(warning.message))
        if text not in seen:
            seen.add(text)
            print(f"warning: {text}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Every failure ends as one line ``error: ...`` on stderr and a non-zero status
    (2 for bad input, 1 for anything else; ``--debug`` adds the traceback); every
    warning is one line ``warning: ...``. Output piped into a program that stops
    reading (``| head``) ends quietly.
    """
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RotorbeamWarning)
            try:
                with _time_limit(args.timeout):
                    args.run(args)
                sys.stdout.flush()
            finally:
                _print_warnings(caught)
    except _Timeout:
        print(
            f"error: {args.command} did not finish within {args.timeout:g} s (--timeout): "
            "ask for fewer speeds, modes or samples, or a longer --timeout",
            file=sys.stderr,
        )
        return 124  # as timeout(1) reports it
    except BrokenPipeError:
        _quiet_stdout()
        return 141  # 128 + SIGPIPE, as the shell reports a command killed by a broken pipe
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # the one rule at the boundary: no traceback unless asked
        if getattr(args, "debug", False):
            traceback.print_exc()
        message, status = _describe(error)
        print(f"error: {_one_line(message)}", file=sys.stderr)
        return status
    return 0


def console() -> NoReturn:
    """The ``rotorbeam`` command: :func:`main`, then exit with its status.

    Before exiting, every object left is moved out of the garbage collector's reach
    (:func:`gc.freeze`): the interpreter's last collections, at exit, then have
    nothing to scan. Once numba's compiled code is loaded those collections took
    about 0.7 s of every command's time (measured on the paper rotor: ``rotorbeam
    report`` 0.75 s, a bare cached ``njit`` function 0.7 s), for memory the system
    takes back anyway. :func:`main`, which tests and scripts call, does not do this.
    """
    status = main()
    gc.freeze()
    sys.exit(status)


if __name__ == "__main__":  # pragma: no cover
    console()
