"""The API 617 standard unbalance response of one mode: amplitudes, A_vl, S_cc, clearances.

For each resonance (docs/theory.md section 10; the formulas in
:mod:`rotorbeam.api684`):

1. The mode shape at the damped critical speed (:func:`rotorbeam.analysis.modes.mode_shape`)
   is turned so that its largest displacement is real and positive; its real part
   ``r(x)`` along the shaft has its largest value at the main antinode. If the
   opposite-signed lobe reaches ``opposite_share`` (default 0.5) of it, the mode has
   two antinodes of opposite sign (conical, second bending); else one (translatory,
   first bending).
2. The unbalance ``U = 6350 W / N`` g mm (``N`` the MCS in rpm) is placed on the
   disk nearest each antinode (a real unbalance sits on a disk: an impeller, a
   coupling hub), the model's own unbalances removed: one antinode -> ``2 U`` with
   ``W`` the sum of the journal loads; two -> ``U`` at each, 180 degrees apart, each
   ``W`` the load of the bearing nearest its antinode.
3. The response of that rotor (its own run) gives the peak-to-peak major-axis
   amplitude ``2 |A|`` (twice the orbit's semi-major axis). At each probe its
   largest value over the operating range ``[min_speed, MCS]``, and at each close
   clearance its largest value from 0 to the trip speed, are found exactly: the
   interior maxima of a sampled sweep refined on the exact response
   (:func:`rotorbeam.analysis.peak_reading.peak_maximum`), beside the range's ends.
4. ``A_max`` is the largest probe amplitude; ``A_vl = min(25.4, 25.4 sqrt(12000/N))``
   um; the check ``A_max <= A_vl``; ``S_cc = A_vl / A_max`` in ``[0.5, 6]``; at each
   clearance ``S_cc A <= 0.75`` times its minimum diametral clearance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from rotorbeam.analysis.modes import mode_shape
from rotorbeam.analysis.peak_reading import peak_maximum
from rotorbeam.analysis.response import response_to_unbalance
from rotorbeam.analysis.static import STANDARD_GRAVITY, JournalLoads, journal_loads
from rotorbeam.api684.criteria import (
    CLAUSES,
    unbalance_amount,
    unbalance_scale_factor,
    vibration_limit,
)
from rotorbeam.errors import RotorbeamError
from rotorbeam.machine import Clearance, Machine
from rotorbeam.model import Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable

__all__ = [
    "Placement",
    "StandardUnbalanceResponse",
    "loads_of",
    "largest_amplitudes",
    "place_unbalance",
    "standard_unbalance_response",
    "with_placement",
]

#: Share of the main lobe that the opposite lobe of a mode shape must reach for the
#: mode to count as having two antinodes of opposite sign.
OPPOSITE_SHARE = 0.5
#: Samples of each sweep before the maxima are refined.
SWEEP_POINTS = 161


@dataclass(frozen=True)
class Placement:
    """Where and how much standard unbalance is placed for one mode.

    Attributes
    ----------
    kind : str
        ``"one antinode"`` or ``"two antinodes"``.
    antinodes : tuple of float
        Positions of the antinodes on the mode shape, m.
    disks : tuple of int
        The disks carrying the unbalance, numbered from 1.
    x : tuple of float
        Their positions, m.
    amount : tuple of float
        Unbalance on each, kg m (``2 U``, or ``U`` each).
    phase : tuple of float
        Angular position of each, rad (0, and pi for the second).
    weight : tuple of float
        The ``W`` of each ``U = 6350 W / N``, kg.
    """

    kind: str
    antinodes: tuple[float, ...]
    disks: tuple[int, ...]
    x: tuple[float, ...]
    amount: tuple[float, ...]
    phase: tuple[float, ...]
    weight: tuple[float, ...]


@dataclass(frozen=True, repr=False)
class StandardUnbalanceResponse(Tabular):
    """The standard unbalance response of one mode and its checks.

    Attributes
    ----------
    critical_speed : float
        The mode's damped critical speed, rad/s.
    placement : Placement
    loads : JournalLoads
        The journal static loads used.
    probes : ndarray, shape (P,)
        Probe positions, m.
    probe_amplitude, probe_speed : ndarray, shape (P,)
        Largest peak-to-peak major-axis amplitude at each probe over the operating
        range, m, and the speed where it occurs, rad/s.
    a_max : float or None
        The largest of them, m (``None`` without probes).
    a_vl : float
        The vibration limit ``A_vl``, m peak-to-peak.
    vibration_status : str
        ``"pass"`` if ``a_max <= a_vl``, else ``"fail"``; ``"not checked"`` without probes.
    scale_factor : float or None
        ``S_cc = A_vl / A_max`` in ``[0.5, 6]``.
    clearances : tuple of Clearance
    clearance_amplitude, clearance_speed : ndarray, shape (C,)
        Largest peak-to-peak major-axis amplitude at each clearance from 0 to ``top``,
        m (unscaled), and its speed, rad/s.
    scaled_amplitude : ndarray, shape (C,)
        ``S_cc`` times it, m (``NaN`` without ``S_cc``).
    clearance_limit : ndarray, shape (C,)
        ``clearance_fraction`` (0.75) of the minimum diametral clearance, m.
    clearance_status : tuple of str
    operating_range : (float, float)
        rad/s.
    top : float
        End of the clearance check's range (trip, else the MCS), rad/s.
    warnings : tuple of str
    """

    critical_speed: float
    placement: Placement
    loads: JournalLoads
    probes: np.ndarray
    probe_amplitude: np.ndarray
    probe_speed: np.ndarray
    a_max: float | None
    a_vl: float
    vibration_status: str
    scale_factor: float | None
    clearances: tuple[Clearance, ...]
    clearance_amplitude: np.ndarray
    clearance_speed: np.ndarray
    scaled_amplitude: np.ndarray
    clearance_limit: np.ndarray
    clearance_status: tuple[str, ...]
    operating_range: tuple[float, float]
    top: float
    warnings: tuple[str, ...] = ()

    @property
    def unbalance(self) -> float:
        """``U`` of the first placement, kg m (half the single ``2 U``)."""
        p = self.placement
        return p.amount[0] / 2 if p.kind == "one antinode" else p.amount[0]

    def _data(self) -> DataSpec:
        along = ("clearance",)
        p = self.placement
        return DataSpec(
            title=f"standard unbalance response ({p.kind}, {self.critical_speed:.6g} rad/s)",
            dims=along,
            coords={
                "clearance": Variable(
                    along, np.arange(1, len(self.clearances) + 1), "1", "clearance number"
                ),
                "name": Variable(along, np.array([c.name for c in self.clearances], str), ""),
                "clearance_x": Variable(
                    along, np.array([c.x for c in self.clearances], float), "m", "position"
                ),
            },
            data={
                "clearance_amplitude": Variable(
                    along, self.clearance_amplitude, "m", "largest pk-pk major axis, unscaled"
                ),
                "clearance_speed": Variable(along, self.clearance_speed, "rad/s", "its speed"),
                "scaled_amplitude": Variable(along, self.scaled_amplitude, "m", "S_cc times it"),
                "clearance_limit": Variable(along, self.clearance_limit, "m", "75 % of it"),
                "status": Variable(along, np.array(self.clearance_status, str), "", "result"),
                "probes": Variable(("probe",), self.probes, "m", "probe positions"),
                "probe_amplitude": Variable(
                    ("probe",), self.probe_amplitude, "m", "largest pk-pk major axis"
                ),
                "probe_speed": Variable(("probe",), self.probe_speed, "rad/s", "its speed"),
            },
            attrs={
                "critical_speed": self.critical_speed,
                "placement": p.kind,
                "antinodes": list(p.antinodes),
                "disks": list(p.disks),
                "x": list(p.x),
                "amount": list(p.amount),
                "phase": list(p.phase),
                "weight": list(p.weight),
                "a_max": self.a_max,
                "a_vl": self.a_vl,
                "vibration_status": self.vibration_status,
                "scale_factor": self.scale_factor,
                "operating_range": list(self.operating_range),
                "top": self.top,
            },
            attr_units={
                "critical_speed": "rad/s",
                "antinodes": "m",
                "x": "m",
                "amount": "kg m",
                "phase": "rad",
                "weight": "kg",
                "a_max": "m peak-to-peak",
                "a_vl": "m peak-to-peak",
                "scale_factor": "1",
                "operating_range": "rad/s",
                "top": "rad/s",
            },
            headline=f"A_max {self.a_max} m pk-pk against A_vl {self.a_vl:.4g} m",
        )


def loads_of(rotor: Rotor, *, gravity: float = STANDARD_GRAVITY) -> JournalLoads:
    """The journal loads: ``machine.journal_loads`` if the file gives them, else the weight's."""
    machine = rotor.machine
    if machine is not None and machine.journal_loads:
        load = np.array(machine.journal_loads)
        return JournalLoads(
            x=np.array([b.x for b in rotor.bearings]),
            load=load,
            weight=float(load.sum()),
            gravity=gravity,
            source="machine",
        )
    return journal_loads(rotor, gravity=gravity)


def _nearest_disk(rotor: Rotor, x: float, exclude: tuple[int, ...] = ()) -> int:
    candidates = [i for i, d in enumerate(rotor.disks) if d.mass > 0 and i not in exclude]
    if not candidates:
        raise RotorbeamError(
            "standard unbalance: no disk with mass to carry the unbalance (the standard "
            "places it where the rotor's masses are)"
        )
    return min(candidates, key=lambda i: (abs(rotor.disks[i].x - x), i))


def place_unbalance(
    rotor: Rotor,
    shape_x: np.ndarray,
    shape_w: np.ndarray,
    loads: JournalLoads,
    mcs: float,
    *,
    opposite_share: float = OPPOSITE_SHARE,
    coefficient: float = 6350.0,
) -> Placement:
    """Where the standard unbalance goes for a mode of shape ``shape_w`` at ``shape_x``.

    Parameters
    ----------
    rotor : Rotor
    shape_x : ndarray
        Positions along the shaft, m.
    shape_w : ndarray of complex
        The mode's displacement there (any scale and phase).
    loads : JournalLoads
    mcs : float
        Maximum continuous speed, rad/s.
    opposite_share : float
        The opposite lobe's share of the main one above which there are two antinodes.
    coefficient : float
        The 6350 of ``U = 6350 W / N``.

    Returns
    -------
    Placement
    """
    w = np.asarray(shape_w, dtype=complex)
    k = int(np.argmax(np.abs(w)))
    r = (w * np.conj(w[k]) / abs(w[k])).real
    main, opposite = int(np.argmax(r)), int(np.argmin(r))
    x_main, x_opp = float(shape_x[main]), float(shape_x[opposite])
    mass = loads.mass
    if -r[opposite] < opposite_share * r[main]:
        weight = float(mass.sum())
        u = unbalance_amount(weight, mcs, coefficient=coefficient)
        disk = _nearest_disk(rotor, x_main)
        return Placement(
            kind="one antinode",
            antinodes=(x_main,),
            disks=(disk + 1,),
            x=(rotor.disks[disk].x,),
            amount=(2 * u,),
            phase=(0.0,),
            weight=(weight,),
        )
    first = _nearest_disk(rotor, x_main)
    second = _nearest_disk(rotor, x_opp, exclude=(first,))
    weights = []
    for x in (x_main, x_opp):
        nearest = int(np.argmin(np.abs(loads.x - x) + np.where(mass > 0, 0.0, np.inf)))
        weights.append(float(mass[nearest]))
    amounts = tuple(unbalance_amount(wt, mcs, coefficient=coefficient) for wt in weights)
    return Placement(
        kind="two antinodes",
        antinodes=(x_main, x_opp),
        disks=(first + 1, second + 1),
        x=(rotor.disks[first].x, rotor.disks[second].x),
        amount=amounts,
        phase=(0.0, math.pi),
        weight=tuple(weights),
    )


def with_placement(rotor: Rotor, placement: Placement) -> Rotor:
    """A copy of ``rotor`` whose only unbalance is ``placement``'s."""
    disks = [replace(d, eccentricity=0.0, phase=0.0) for d in rotor.disks]
    for number, amount, phase in zip(
        placement.disks, placement.amount, placement.phase, strict=True
    ):
        disk = rotor.disks[number - 1]
        disks[number - 1] = replace(disk, eccentricity=amount / disk.mass, phase=phase)
    return replace(rotor, disks=tuple(disks))


def largest_amplitudes(
    rotor: Rotor, at: np.ndarray, low: float, high: float, *, points: int = SWEEP_POINTS
) -> tuple[np.ndarray, np.ndarray]:
    """The largest peak-to-peak major-axis amplitude at each position over ``[low, high]``.

    The interior maxima of a sweep of ``points`` speeds are refined on the exact
    response; the ends of the range count too.

    Returns
    -------
    amplitude : ndarray
        ``2 |A|_max`` at each position, m.
    speed : ndarray
        Where, rad/s.
    """

    at = np.atleast_1d(np.asarray(at, dtype=float))
    if at.size == 0:
        return np.zeros(0), np.zeros(0)

    def amplitude(speeds: np.ndarray) -> np.ndarray:
        return 2.0 * response_to_unbalance(rotor, speeds, at=at).amplitude  # (N, P)

    grid = np.linspace(low, high, points)
    values = amplitude(grid)
    best = values.argmax(axis=0)
    speed = grid[best].copy()
    height = values[best, np.arange(at.size)].copy()
    inner = (values[1:-1] > values[:-2]) & (values[1:-1] >= values[2:])
    k, column = np.nonzero(inner)
    k = k + 1
    if k.size:
        windows = k.size

        def one(flat: np.ndarray) -> np.ndarray:
            table = amplitude(flat).reshape(windows, -1, at.size)
            return table[np.arange(windows), :, column]

        found, _ = peak_maximum(one, grid[k - 1], grid[k + 1])
        refined = amplitude(found)[np.arange(windows), column]
        for s, a, c in zip(found, refined, column, strict=True):
            if a > height[c]:
                height[c], speed[c] = a, s
    return height, speed


def _mode_placement(rotor, critical_speed, log_dec, loads, mcs, opposite_share, coefficient):
    """The API unbalance placed on the damped mode shape ``omega = Omega + j eta``."""
    eta = log_dec * critical_speed / (2 * np.pi) if np.isfinite(log_dec) else 0.0
    shape = mode_shape(rotor, complex(critical_speed, eta), critical_speed)
    return place_unbalance(
        rotor,
        shape.x,
        shape.W,
        loads,
        mcs,
        opposite_share=opposite_share,
        coefficient=coefficient,
    )


def _vibration_check(probes: np.ndarray, probe_amp: np.ndarray, a_vl: float, notes: list[str]):
    """``A_max`` at the probes against ``A_vl``: ``(A_max, status, S_cc)`` (``None`` if
    not checked: no probes, with a note)."""
    if probes.size:
        a_max = float(probe_amp.max())
        status = "pass" if a_max <= a_vl else "fail"
        scale = unbalance_scale_factor(a_vl, a_max) if a_max > 0 else None
        return a_max, status, scale
    notes.append(
        f"machine.probes: none given; the vibration limit ({CLAUSES['vibration limit']}) "
        "and the scale factor S_cc are not checked"
    )
    return None, "not checked", None


def _clearance_check(clear_amp: np.ndarray, limit: np.ndarray, scale: float | None):
    """The scaled amplitude ``S_cc A`` at each clearance and its status against the limit."""
    scaled = clear_amp * (scale if scale is not None else np.nan)
    status = tuple(
        "not checked" if scale is None else "pass" if s < lim else "fail"
        for s, lim in zip(scaled, limit, strict=True)
    )
    return scaled, status


def standard_unbalance_response(
    rotor: Rotor,
    critical_speed: float,
    *,
    log_dec: float = 0.0,
    machine: Machine | None = None,
    loads: JournalLoads | None = None,
    opposite_share: float = OPPOSITE_SHARE,
    clearance_fraction: float = 0.75,
    coefficient: float = 6350.0,
    points: int = SWEEP_POINTS,
) -> StandardUnbalanceResponse:
    """The API 617 standard unbalance response of the mode at ``critical_speed``.

    Parameters
    ----------
    rotor : Rotor
        A damped rotor with disks (the unbalance is placed on them).
    critical_speed : float
        The mode's damped critical speed, rad/s.
    log_dec : float
        Its log decrement (for the damped mode shape ``omega = Omega + j eta``).
    machine : Machine, optional
        Default ``rotor.machine``.
    loads : JournalLoads, optional
        Default :func:`loads_of`.
    opposite_share : float
        See :func:`place_unbalance`.
    clearance_fraction : float
        Share of the minimum diametral clearance the scaled amplitude must stay below.
    coefficient : float
        The 6350 of ``U = 6350 W / N`` (g mm rpm / kg).
    points : int
        Samples of each sweep before refining.

    Returns
    -------
    StandardUnbalanceResponse
    """

    machine = rotor.machine if machine is None else machine
    if machine is None:
        raise RotorbeamError("machine: the standard unbalance response needs a [machine] table")
    if not (np.isfinite(critical_speed) and critical_speed > 0):
        raise RotorbeamError(
            f"critical_speed = {critical_speed!r}: must be a finite speed > 0 rad/s"
        )
    loads = loads_of(rotor) if loads is None else loads
    placement = _mode_placement(
        rotor, critical_speed, log_dec, loads, machine.mcs, opposite_share, coefficient
    )
    unbalanced = with_placement(rotor, placement)
    notes: list[str] = []
    top = machine.trip if machine.trip is not None else machine.mcs
    if machine.trip is None and machine.clearances:
        notes.append("machine.trip not given: the clearance check runs from 0 to the MCS")
    probes = np.array(machine.probes, dtype=float)
    probe_amp, probe_speed = largest_amplitudes(
        unbalanced, probes, machine.min_speed, machine.mcs, points=points
    )
    a_vl = vibration_limit(machine.mcs)
    a_max, status, scale = _vibration_check(probes, probe_amp, a_vl, notes)
    clear_x = np.array([c.x for c in machine.clearances], dtype=float)
    clear_amp, clear_speed = largest_amplitudes(unbalanced, clear_x, 0.0, top, points=points)
    limit = clearance_fraction * np.array([c.diametral for c in machine.clearances])
    scaled, clear_status = _clearance_check(clear_amp, limit, scale)
    return StandardUnbalanceResponse(
        critical_speed=float(critical_speed),
        placement=placement,
        loads=loads,
        probes=probes,
        probe_amplitude=probe_amp,
        probe_speed=probe_speed,
        a_max=a_max,
        a_vl=a_vl,
        vibration_status=status,
        scale_factor=scale,
        clearances=machine.clearances,
        clearance_amplitude=clear_amp,
        clearance_speed=clear_speed,
        scaled_amplitude=scaled,
        clearance_limit=limit,
        clearance_status=clear_status,
        operating_range=(machine.min_speed, machine.mcs),
        top=float(top),
        warnings=tuple(notes),
    )
