"""The API 684 / 617 assessment of a machine: every check the data allow, one table per mode.

:func:`api684_checks` reads the resonance peaks, runs the standard unbalance of each
mode (:mod:`rotorbeam.api684.standard_unbalance`), Level I stability and the
undamped critical speed map, and judges each against the criteria of
:mod:`rotorbeam.api684.criteria` (docs/theory.md section 11).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.campbell import CRITICALLY_DAMPED_LOG_DEC, critically_damped_text
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.peaks import resonance_peaks_at
from rotorbeam.analysis.stability import level1_stability
from rotorbeam.analysis.ucs import critical_speed_map
from rotorbeam.api684.criteria import (
    CLAUSES,
    separation_margins,
)
from rotorbeam.api684.standard_unbalance import (
    loads_of,
    standard_unbalance_response,
    with_placement,
)
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error
from rotorbeam.machine import Machine, anticipated_cross_coupling
from rotorbeam.results.tabular import DataSpec, Tabular, Variable

__all__ = ["DEFAULTS", "Assessment", "Check", "ModeChecks", "api684_checks"]


# --- the checks, per mode ---------------------------------------------------------


@dataclass(frozen=True)
class Check:
    """One API check of one mode.

    Attributes
    ----------
    number : int
        Its number in the mode's table.
    name : str
    value : float or None
        The computed value (``None`` if not checked).
    limit : float or None
        The limit it is compared with.
    unit : str
    clause : str
        Where the check comes from.
    status : str
        ``"pass"``, ``"fail"``, ``"info"`` (a value with no limit) or ``"not checked"``.
    note : str
        Why not checked, or what the limit means.
    """

    number: int
    name: str
    value: float | None
    limit: float | None
    unit: str
    clause: str
    status: str
    note: str = ""


@dataclass(frozen=True, repr=False)
class ModeChecks(Tabular):
    """The checks of one resonance (forward critical speed), rad/s.

    Attributes
    ----------
    mode : int
        1 for the lowest resonance.
    speed : float
        Peak speed, rad/s.
    probe : float
        Position of the response the peak was read at, m.
    checks : tuple of Check
    unbalance : StandardUnbalanceResponse or None
        The mode's standard unbalance run (``None`` if it could not be made).
    critical_speed : float
        The damped critical speed the peak belongs to, rad/s (``NaN`` if none).
    peaked : bool
        False for a mode whose response has no peak at the probes (``speed`` is then
        the damped critical speed; critically damped when its log decrement says so).
    """

    mode: int
    speed: float
    probe: float
    checks: tuple[Check, ...]
    unbalance: object = None
    critical_speed: float = float("nan")
    peaked: bool = True

    @property
    def heading(self) -> str:
        """What the mode's table is of, in words (speeds left to the caller: ``{}``)."""
        if self.peaked:
            return f"mode {self.mode}: peak at {{}}, read at x = {self.probe:g} m"
        return f"mode {self.mode}: damped critical speed {{}} (no response peak at the probes)"

    def _data(self) -> DataSpec:
        along = ("check",)
        checks = self.checks

        def column(name: str, dtype) -> np.ndarray:
            values = [getattr(c, name) for c in checks]
            if dtype is float:
                values = [np.nan if v is None else v for v in values]
            return np.array(values, dtype=dtype)

        fails = sum(1 for c in checks if c.status == "fail")
        return DataSpec(
            title=f"API checks of mode {self.mode} ({self.speed:.6g} rad/s)",
            dims=along,
            coords={"check": Variable(along, column("number", int), "1", "check number")},
            data={
                "name": Variable(along, column("name", str), "", "check"),
                "value": Variable(along, column("value", float), "", "value (unit column)"),
                "limit": Variable(along, column("limit", float), "", "limit (unit column)"),
                "unit": Variable(along, column("unit", str), "", "unit of value and limit"),
                "clause": Variable(along, column("clause", str), "", "where it comes from"),
                "status": Variable(along, column("status", str), "", "result"),
                "note": Variable(along, column("note", str), "", "note"),
            },
            attrs={
                "mode": self.mode,
                "speed": self.speed,
                "probe": self.probe,
                "peaked": self.peaked,
            },
            attr_units={"speed": "rad/s", "probe": "m"},
            parts={"unbalance": self.unbalance},
            headline=f"{len(checks)} checks, {fails} failing",
        )


@dataclass(frozen=True, repr=False)
class Assessment(Tabular):
    """The API 684 / 617 assessment of a machine: one table per mode, and the rest.

    Attributes
    ----------
    modes : tuple of ModeChecks
    notes : tuple of str
        What is not checked for the whole machine (and why), and the analyses' warnings.
    loads : JournalLoads or None
        The journal static loads used for the unbalance (N per bearing).
    stability : Level1Stability or None
    critical_map : CriticalSpeedMap or None
        The undamped critical speed map (with the bearings' intersections).
    rigid_first_critical : float or None
        The first forward critical speed on rigid supports, rad/s.
    defaults : tuple of (str, str)
        The limits used, in words, for the report.
    """

    modes: tuple[ModeChecks, ...]
    notes: tuple[str, ...]
    loads: object = None
    stability: object = None
    critical_map: object = None
    rigid_first_critical: float | None = None
    defaults: tuple[tuple[str, str], ...] = ()

    @property
    def verdict(self) -> str:
        """The overall result in words: ``"2 of 16 checks fail"``, ``"all 16 checks
        pass"`` (the checks with a pass or fail; information and what was not checked
        aside, counted after it)."""
        checks = [c for m in self.modes for c in m.checks]
        judged = [c for c in checks if c.status in ("pass", "fail")]
        failed = sum(c.status == "fail" for c in judged)
        unchecked = sum(c.status == "not checked" for c in checks)
        if not judged:
            text = "no check could be made"
        elif failed:
            text = f"{failed} of {len(judged)} checks fail"
        else:
            text = f"all {len(judged)} checks pass"
        return text + (f"; {unchecked} not checked" if unchecked else "")

    def _data(self) -> DataSpec:
        along = ("check",)
        checks = [(m.mode, c) for m in self.modes for c in m.checks]

        def column(name: str, dtype) -> np.ndarray:
            values = [getattr(c, name) for _, c in checks]
            if dtype is float:
                values = [np.nan if v is None else v for v in values]
            return np.array(values, dtype=dtype)

        return DataSpec(
            title="API 684 / 617 assessment",
            dims=along,
            coords={
                "check": Variable(along, np.arange(1, len(checks) + 1), "1", "check number"),
                "mode": Variable(along, np.array([m for m, _ in checks], int), "1", "mode"),
            },
            data={
                "name": Variable(along, column("name", str), "", "check"),
                "value": Variable(along, column("value", float), "", "value (unit column)"),
                "limit": Variable(along, column("limit", float), "", "limit (unit column)"),
                "unit": Variable(along, column("unit", str), "", "unit of value and limit"),
                "status": Variable(along, column("status", str), "", "result"),
            },
            attrs={
                "verdict": self.verdict,
                "rigid_first_critical": self.rigid_first_critical,
                "not_checked": list(self.notes),
                "defaults": dict(self.defaults),
            },
            attr_units={"rigid_first_critical": "rad/s"},
            parts={"journal_loads": self.loads, "modes": list(self.modes)},
            headline=self.verdict,
        )


#: The limits of the checks, as the report states them (API 617 8th ed. defaults).
DEFAULTS = (
    ("amplification factor", "a separation margin is required for AF >= 2.5"),
    ("separation margin below N_min", "min(16, 17 (1 - 1/(AF - 1.5))) %"),
    ("separation margin above MCS", "min(26, 10 + 17 (1 - 1/(AF - 1.5))) %"),
    (
        "unbalance",
        "U = 6350 W / N g mm, N = MCS in rpm (held at 25 000 rpm); 2U at one "
        "antinode (W = sum of the journal loads), U at each of two (W = the nearest load)",
    ),
    ("vibration limit", "A_vl = min(25.4, 25.4 sqrt(12000 / N)) um peak-to-peak"),
    ("scale factor", "S_cc = A_vl / A_max, limited to [0.5, 6]"),
    ("clearance", "S_cc A < 75 % of the minimum diametral clearance, 0 to trip"),
    (
        "q_A",
        "P B_c C (rho_d / rho_s) / (D_c H_c N), P in W, D_c and H_c in m, N in rpm, "
        "C = 9.55, q_A in N/m; B_c = 3 centrifugal, 1.5 axial and turbine",
    ),
    ("Level I", "Q_0 / Q_A >= 2 and log dec at Q_A >= 0.1 (first forward mode at the MCS)"),
)


def _check(number, name, value, limit, unit, clause, status, note=""):
    return Check(number, name, value, limit, unit, clause, status, note)


def _unbalance_checks(first: int, run) -> list[Check]:
    """Checks 3 on of one mode from its standard unbalance run."""
    p = run.placement
    where = ", ".join(f"disk {d} (x = {x:g} m)" for d, x in zip(p.disks, p.x, strict=True))
    amounts = " and ".join(f"{a * 1e6:.4g} g mm" for a in p.amount)
    out = [
        _check(
            first,
            "unbalance U",
            run.unbalance,
            None,
            "kg m",
            CLAUSES["unbalance"],
            "info",
            f"{p.kind}: {amounts} at {where}"
            + (", 180 degrees apart" if len(p.disks) == 2 else "")
            + f"; W = {', '.join(f'{w:.4g}' for w in p.weight)} kg ({run.loads.source})",
        )
    ]
    if run.a_max is None:
        out.append(
            _check(
                first + 1,
                "A_max at the probes",
                None,
                run.a_vl,
                "m p-p",
                CLAUSES["vibration limit"],
                "not checked",
                "no machine.probes",
            )
        )
    else:
        k = int(np.argmax(run.probe_amplitude))
        out.append(
            _check(
                first + 1,
                "A_max at the probes",
                run.a_max,
                run.a_vl,
                "m p-p",
                CLAUSES["vibration limit"],
                run.vibration_status,
                f"major axis at x = {run.probes[k]:g} m, {run.probe_speed[k]:.6g} rad/s, "
                "in the operating range; A_max <= A_vl",
            )
        )
    out.append(
        _check(
            first + 2,
            "scale factor S_cc",
            run.scale_factor,
            6.0,
            "-",
            CLAUSES["vibration limit"],
            "info" if run.scale_factor is not None else "not checked",
            "A_vl / A_max in [0.5, 6]" if run.scale_factor is not None else "no A_max",
        )
    )
    for j, c in enumerate(run.clearances):
        label = c.name or f"clearance {j + 1}"
        scaled = run.scaled_amplitude[j]
        out.append(
            _check(
                first + 3 + j,
                f"clearance: {label} (x = {c.x:g} m)",
                None if not np.isfinite(scaled) else float(scaled),
                float(run.clearance_limit[j]),
                "m p-p",
                CLAUSES["clearance"],
                run.clearance_status[j],
                f"S_cc A, largest at {run.clearance_speed[j]:.6g} rad/s (0 to "
                # The clearance in the standard's unit, as the row's values (µm).
                f"{run.top:.6g} rad/s) < 75 % of {c.diametral * 1e6:.6g} µm diametral",
            )
        )
    return out


def _add_new(notes: list[str], more) -> None:
    """Append to ``notes`` those of ``more`` it does not hold yet (in order)."""
    notes += [w for w in more if w not in notes]


def _probe_positions(rotor, machine: Machine, notes: list[str]) -> tuple[float, ...]:
    """Where the resonance peaks are read: the machine's probes, else the first disk."""
    if machine.probes:
        return machine.probes
    first = rotor.disks[0].x if rotor.disks else rotor.length / 2
    notes.append(f"machine.probes: none given; the resonance peaks are read at x = {first:g} m")
    return (first,)


def _damped_modes(rotor, critical, count: int, top: float, notes: list[str]):
    """The damped critical speeds, and the forward ones in ``(0, top]`` with their log dec."""
    if critical is None:
        critical = critical_speeds(rotor, count=count, method="damped")
    elif critical.method != "damped":
        raise RotorbeamError(
            f"critical: the API checks read damped critical speeds, not {critical.method!r} ones"
        )
    _add_new(notes, critical.warnings)
    decs = critical.log_dec("forward")
    decs = np.zeros(critical.forward.size) if decs is None else decs
    found = [
        (float(c), float(d))
        for c, d in zip(critical.forward, decs, strict=True)
        if np.isfinite(c) and 0 < c <= top
    ]
    return critical, found


def _unbalance_loads(rotor, found: list, notes: list[str]):
    """The journal loads the standard unbalance is sized from (``None`` if it cannot be)."""
    if found and rotor.disks:
        try:
            return loads_of(rotor)
        except RotorbeamError as error:
            notes.append(f"not checked: the standard unbalance response: {error}")
    elif found:
        notes.append(
            f"not checked: the standard unbalance response ({CLAUSES['unbalance']}): the "
            "rotor has no disk to carry the unbalance; the peaks are read on the model's "
            "own unbalance"
        )
    return None


def _mode_unbalance_run(rotor, mode: int, crit: float, dec: float, machine, loads, notes):
    """The standard unbalance run of one mode (``None`` without loads or if it fails)."""
    if loads is None:
        return None
    try:
        return standard_unbalance_response(rotor, crit, log_dec=dec, machine=machine, loads=loads)
    except RotorbeamError as error:
        notes.append(f"mode {mode}: the standard unbalance response not run: {error}")
        return None


def _mode_peak(driven, crit: float, probes, speeds, count: int, critical):
    """The largest response peak of the mode at ``crit`` over the probes (all read from
    one sweep).

    Returns ``(speed, amplitude, amplification factor, probe)``, or ``None`` if no
    probe shows a peak of that mode.
    """
    best = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)
        every = resonance_peaks_at(
            driven, at=list(probes), speeds=speeds, count=count, critical=critical
        )
    for probe, r in zip(probes, every, strict=True):
        mine = np.flatnonzero(np.isclose(r.critical_speed, crit, rtol=1e-9))
        for k in mine:
            if best is None or r.amplitude[k] > best[1]:
                best = (
                    float(r.speed[k]),
                    float(r.amplitude[k]),
                    float(r.amplification_factor[k]),
                    float(probe),
                )
    return best


def _mode_peaks(rotor, machine, found, loads, probes, top, count, critical, notes):
    """Each mode's standard unbalance run and its response peak at the probes.

    The peak (the probe with the largest one) gives ``N_c`` and ``AF``. Returns the
    runs and, per mode, ``(speed, amplitude, AF, probe, critical speed, log dec)``.
    """
    speeds = np.linspace(0.0, top, 2001)
    runs, peaks = [], []
    for i, (crit, dec) in enumerate(found):
        run = _mode_unbalance_run(rotor, i + 1, crit, dec, machine, loads, notes)
        driven = rotor if run is None else with_placement(rotor, run.placement)
        best = _mode_peak(driven, crit, probes, speeds, count, critical)
        if best is None and dec > CRITICALLY_DAMPED_LOG_DEC:
            # No resonance to read: so damped that the response does not peak. API 684
            # reads such a mode by its damping: AF ~ pi / log dec < 2.5.
            notes.append(
                f"mode {i + 1} (damped critical speed {crit:.6g} rad/s, log decrement "
                f"{dec:.3g}): no peak of its response at the probes; " + critically_damped_text(dec)
            )
            best = (crit, float("nan"), math.pi / dec, float(probes[0]))
        elif best is None:
            notes.append(
                f"mode {i + 1} (damped critical speed {crit:.6g} rad/s): no peak of its "
                "response at the probes (a node there, or too damped): AF not checked"
            )
            best = (crit, float("nan"), float("nan"), float(probes[0]))
        elif not np.isfinite(best[2]):
            notes.append(
                f"mode {i + 1}: the response does not fall to peak/sqrt(2) on both sides of "
                f"its peak at {best[0]:.6g} rad/s: AF not checked"
            )
        runs.append(run)
        peaks.append((*best, crit, dec))
    return runs, peaks


def _machine_stability(rotor, machine: Machine, points: int, notes: list[str]):
    """Level I stability with ``Q_A`` from the machine's stages at the MCS (or ``None``)."""
    if machine.stages:
        q = anticipated_cross_coupling(machine.stages, machine.mcs, kind=machine.kind)
        stability = level1_stability(
            rotor,
            speed=machine.mcs,
            at=[s.x for s in machine.stages],
            weights=q / q.sum(),
            q_a=float(q.sum()),
            points=points,
        )
        _add_new(notes, stability.warnings)
        return stability
    if machine.kind == "pump":
        notes.append("Level I stability: a pump (API 610) has no anticipated cross-coupling")
    elif machine.kind == "other":
        notes.append(
            "not checked: Level I stability: API 617's anticipated cross-coupling is for "
            "compressors and turbines, not a machine of kind 'other'"
        )
    else:
        notes.append(
            f"not checked: Level I stability ({CLAUSES['level I stability']}): no "
            "machine.stages to give Q_A"
        )
    return None


def _undamped_map(rotor, map_stiffness, count: int, notes: list[str]):
    """The undamped critical speed map and ``N_c1`` on rigid supports (rad/s or ``None``)."""
    stiffness = np.logspace(5, 10, 11) if map_stiffness is None else map_stiffness
    stiffness = np.append(np.asarray(stiffness, dtype=float), np.inf)
    critical_map = critical_speed_map(rotor, stiffness, count=count)
    _add_new(notes, critical_map.warnings)
    rigid = critical_map.forward[-1, 0]
    rigid_first = float(rigid) if np.isfinite(rigid) else None
    if not any(b.tabulated for b in rotor.bearings):
        notes.append(
            f"undamped critical speed map ({CLAUSES['undamped critical speed map']}): the "
            "bearings' stiffness does not vary with speed, so there are no intersections to "
            "list (the map itself is in the report and `rotorbeam ucs`)"
        )
    return critical_map, rigid_first


def _margin_checks(i: int, af: float, margins, *, estimated: bool = False) -> list[Check]:
    """Checks 1 and 2 of mode ``i + 1``: its amplification factor and separation margin
    (``estimated``: ``AF ~ pi / log dec`` of a mode whose response has no peak)."""
    return [
        Check(
            1,
            "amplification factor",
            None if np.isnan(af) else af,
            2.5,
            "-",
            CLAUSES["amplification factor"],
            "not checked" if np.isnan(af) else "info",
            "pi / log dec (no response peak: critically damped)"
            if estimated
            else "a separation margin is required for AF >= 2.5",
        ),
        Check(
            2,
            f"separation margin ({margins.location[i]} the operating range)",
            float(margins.actual[i]),
            None if np.isnan(margins.required[i]) else float(margins.required[i]),
            "%",
            CLAUSES["separation margin"],
            margins.status[i],
            "actual >= required" if margins.status[i] != "not checked" else "no AF",
        ),
    ]


def _map_checks(first: int, mode: int, critical_map) -> list[Check]:
    """The undamped critical speed map's intersections of one mode, numbered from ``first``."""
    out: list[Check] = []
    for c in critical_map.intersections:
        if c.mode == mode:
            out.append(
                _check(
                    first + len(out),
                    f"map intersection: {c.bearing} {c.axis}",
                    c.speed,
                    None,
                    "rad/s",
                    CLAUSES["undamped critical speed map"],
                    "info",
                    f"k = {c.stiffness:.4g} N/m"
                    + (" (beyond the bearing's table)" if c.extrapolated else ""),
                )
            )
    return out


def _stability_checks(first: int, stability) -> list[Check]:
    """Level I stability (mode 1): ``Q_0 / Q_A`` and the log decrement at ``Q_A``."""
    if stability is None:
        return [
            Check(
                first,
                "Level I stability",
                None,
                None,
                "-",
                CLAUSES["level I stability"],
                "not checked",
                "no machine.stages to give Q_A",
            )
        ]
    return [
        Check(
            first,
            "Q_0 / Q_A",
            stability.ratio,
            stability.min_ratio,
            "-",
            CLAUSES["level I stability"],
            stability.status["Q_0/Q_A"],
            f"Q_A = {stability.q_a:.6g} N/m, Q_0 = {stability.q_0:.6g} N/m",
        ),
        Check(
            first + 1,
            "log decrement at Q_A",
            stability.log_dec_at_q_a,
            stability.min_log_dec,
            "-",
            CLAUSES["level I stability"],
            stability.status["delta_A"],
            "first forward mode at the MCS",
        ),
    ]


def _critical_ratio_check(first: int, mcs: float, rigid_first: float) -> Check:
    """The critical speed ratio ``MCS / N_c1`` on rigid supports (mode 1, information)."""
    return _check(
        first,
        "critical speed ratio MCS / N_c1 (rigid supports)",
        mcs / rigid_first,
        None,
        "-",
        CLAUSES["level I stability"],
        "info",
        f"N_c1 = {rigid_first:.6g} rad/s; with the average gas density a point "
        "of API 617's figure (the region is left to the user)",
    )


def _mode_checks(
    i: int, peak, run, margins, critical_map, stability, mcs, rigid_first, notes
) -> ModeChecks:
    """The table of mode ``i + 1``: margins, unbalance, map and (mode 1) stability."""
    speed, amplitude, af, probe, crit, _dec = peak
    checks = _margin_checks(i, af, margins, estimated=bool(np.isnan(amplitude) and np.isfinite(af)))
    if run is not None:
        checks += _unbalance_checks(len(checks) + 1, run)
        _add_new(notes, run.warnings)
    else:
        checks.append(
            _check(
                len(checks) + 1,
                "standard unbalance response",
                None,
                None,
                "-",
                CLAUSES["unbalance"],
                "not checked",
                "see the notes",
            )
        )
    checks += _map_checks(len(checks) + 1, i + 1, critical_map)
    if i == 0:
        checks += _stability_checks(len(checks) + 1, stability)
        if rigid_first is not None:
            checks.append(_critical_ratio_check(len(checks) + 1, mcs, rigid_first))
    return ModeChecks(
        i + 1,
        speed,
        probe,
        tuple(checks),
        unbalance=run,
        critical_speed=crit,
        peaked=not np.isnan(amplitude),
    )


def api684_checks(
    rotor,
    machine: Machine | None = None,
    *,
    count: int = 4,
    top: float | None = None,
    stability_points: int = 21,
    map_stiffness: object = None,
    critical=None,
) -> Assessment:
    """The API 684 / 617 lateral checks that the data allow, one table per mode.

    Resonance peaks are read at every probe (at the first disk, with a note, if the
    machine has no probes) from 0 to ``top`` (default 1.25 trip, or 1.25 MCS);
    each mode's peak is the probe's with the largest amplitude. Checks of each
    mode: the amplification factor, the separation margin, the standard unbalance
    response (:mod:`rotorbeam.api684.standard_unbalance`: ``U``, ``A_max`` against
    ``A_vl``, ``S_cc``, every close clearance), the undamped critical speed map's
    intersections with the bearings' stiffness; mode 1 adds Level I stability with
    ``Q_A`` from the stages at the MCS and the critical speed ratio ``MCS / N_c1``
    (rigid supports). What cannot be checked is listed as such.

    Parameters
    ----------
    rotor : Rotor
        A damped rotor.
    machine : Machine, optional
        Default ``rotor.machine``.
    count : int
        Damped critical speeds of each direction seeding the peak search.
    top : float, optional
        End of the speed range searched, rad/s.
    stability_points : int
        ``Q`` values of the Level I sweep.
    map_stiffness : array_like, optional
        Stiffnesses of the critical speed map, N/m (default 1e5 to 1e10, 11 log-spaced).
    critical : CriticalSpeeds, optional
        ``critical_speeds(rotor, count=count, method="damped")`` if the caller has
        already computed it (the report does): not computed again.

    Returns
    -------
    Assessment
    """
    machine = rotor.machine if machine is None else machine
    if machine is None:
        raise field_error(
            "machine", "the API checks need a [machine] table (min_speed, mcs in rad/s, ...)"
        )
    notes: list[str] = []
    probes = _probe_positions(rotor, machine, notes)
    top = 1.25 * (machine.trip or machine.mcs) if top is None else float(top)
    critical, found = _damped_modes(rotor, critical, count, top, notes)
    loads = _unbalance_loads(rotor, found, notes)
    runs, peaks = _mode_peaks(rotor, machine, found, loads, probes, top, count, critical, notes)
    margins = (
        separation_margins(
            [p[0] for p in peaks],
            [p[2] for p in peaks],
            min_speed=machine.min_speed,
            mcs=machine.mcs,
        )
        if peaks
        else None
    )
    stability = _machine_stability(rotor, machine, stability_points, notes)
    critical_map, rigid_first = _undamped_map(rotor, map_stiffness, count, notes)
    if not machine.clearances:
        notes.append(
            f"not checked: the clearance check ({CLAUSES['clearance']}): no [[machine.clearances]]"
        )
    out = [
        _mode_checks(
            i, peak, runs[i], margins, critical_map, stability, machine.mcs, rigid_first, notes
        )
        for i, peak in enumerate(peaks)
    ]
    return Assessment(
        modes=tuple(out),
        notes=tuple(notes),
        loads=loads,
        stability=stability,
        critical_map=critical_map,
        rigid_first_critical=rigid_first,
        defaults=DEFAULTS,
    )
