"""Undamped critical speed map (API 684 2.2): critical speeds against support stiffness.

Every bearing is replaced by an isotropic, undamped support of the same stiffness
``k`` (no cross-coupling, damping or added mass), and the forward synchronous
undamped critical speeds are found for each ``k`` of a (log-spaced) list as
:func:`rotorbeam.analysis.critical.critical_speeds` (``method="undamped"``) finds them,
all finite ``k`` searched together (:mod:`rotorbeam.analysis.map_search`). Low ``k``
tends to the free-free rotor (two rigid-body modes, then the free-free bending
modes), high ``k`` to the rotor on rigid supports (``k = inf`` is allowed).

Where the model's bearings carry speed tables, their direct stiffnesses ``kyy(N)``
and ``kzz(N)`` (:func:`rotorbeam.supports.bearing_matrices`) drawn on the same axes
cross the critical-speed curves ``N_c(k)``: the speeds where
``k = k_bearing(N_c(k))``, found by Brent's method in ``log k`` on the exact
``N_c(k)``, bracketed by the map, are the expected critical speeds.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.map_search import forward_map
from rotorbeam.analysis.roots import brentq
from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import layout
from rotorbeam.model import Bearing, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import SolverName
from rotorbeam.supports import SupportTerms, bearing_matrices

__all__ = ["CriticalSpeedMap", "MapIntersection", "critical_speed_map", "on_stiffness"]

#: Relative tolerance of an intersection's stiffness (Brent's method in log k).
INTERSECTION_TOLERANCE = 1e-10
#: Find the intersections on the exact synchronous determinant of the rotor on the
#: bearing's stiffness (False: Brent's method on the map's curves only, whole
#: critical-speed searches at every step; the tests compare the two).
EXACT_CROSSINGS = True


@dataclass(frozen=True)
class MapIntersection:
    """Where a critical-speed curve meets a bearing's stiffness curve.

    Attributes
    ----------
    mode : int
        Which forward critical speed (1 the lowest).
    bearing : str
        The bearing's name (``B<number>`` if it has none).
    axis : str
        ``"kyy"`` or ``"kzz"``.
    speed : float
        The critical speed there, rad/s.
    stiffness : float
        The stiffness there, N/m.
    extrapolated : bool
        True if the speed lies outside the bearing's table (its end row is held).
    """

    mode: int
    bearing: str
    axis: str
    speed: float
    stiffness: float
    extrapolated: bool


@dataclass(frozen=True, repr=False)
class CriticalSpeedMap(Tabular):
    """Undamped critical speed map.

    Attributes
    ----------
    stiffness : ndarray, shape (n,)
        Support stiffness applied to every bearing, N/m.
    forward : ndarray, shape (n, count)
        Forward undamped critical speeds at each stiffness, rad/s, ascending
        (``NaN`` where fewer were found).
    intersections : tuple of MapIntersection
        With the tabulated bearings' ``kyy`` and ``kzz`` curves (empty if none is
        tabulated).
    warnings : tuple of str
    """

    stiffness: np.ndarray
    forward: np.ndarray
    intersections: tuple[MapIntersection, ...] = ()
    warnings: tuple[str, ...] = ()

    def _data(self) -> DataSpec:
        grid, along = ("stiffness", "mode"), ("intersection",)
        cuts = self.intersections

        def column(name: str, dtype) -> np.ndarray:
            return np.array([getattr(c, name) for c in cuts], dtype=dtype)

        lowest = self.forward[:, 0] if self.forward.size else np.zeros(0)
        return DataSpec(
            title="undamped critical speed map (forward)",
            dims=grid,
            coords={
                "stiffness": Variable(("stiffness",), self.stiffness, "N/m", "support stiffness"),
                "mode": Variable(
                    ("mode",), np.arange(1, self.forward.shape[1] + 1), "1", "mode number"
                ),
                "intersection": Variable(along, np.arange(1, len(cuts) + 1), "1", "number"),
            },
            data={
                "forward": Variable(grid, self.forward, "rad/s", "forward critical speed"),
                "intersection_mode": Variable(along, column("mode", int), "1", "mode number"),
                "intersection_bearing": Variable(along, column("bearing", str), "", "bearing"),
                "intersection_axis": Variable(along, column("axis", str), "", "kyy or kzz"),
                "intersection_speed": Variable(along, column("speed", float), "rad/s", "speed"),
                "intersection_stiffness": Variable(
                    along, column("stiffness", float), "N/m", "stiffness there"
                ),
                "intersection_extrapolated": Variable(
                    along, column("extrapolated", bool), "1", "outside the bearing's table"
                ),
            },
            headline=(
                f"mode 1 from {np.nanmin(lowest):.6g} to {np.nanmax(lowest):.6g} rad/s"
                if np.isfinite(lowest).any()
                else "no critical speed found"
            )
            + (f"; {len(cuts)} intersection(s)" if cuts else ""),
        )


def on_stiffness(rotor: Rotor, k: float) -> Rotor:
    """The rotor with every bearing replaced by an isotropic undamped support ``k`` (N/m).

    A bearing on a pedestal keeps its pedestal, undamped, in series with ``k``
    (docs/theory.md section 13); a rigid ``k`` there leaves the pedestal itself, its
    mass as the support's added mass.
    """
    bearings = []
    for i, b in enumerate(rotor.bearings):
        name = b.name or f"B{i + 1}"
        pedestal = None if b.pedestal is None else b.pedestal.with_damping(0.0)
        if pedestal is not None and math.isinf(k):
            my, mz = pedestal.masses
            values = {key: getattr(pedestal, key) for key in ("kyy", "kyz", "kzy", "kzz")}
            bearings.append(Bearing(b.x, myy=my, mzz=mz, name=name, **values))
            continue
        bearings.append(Bearing(b.x, k=float(k), name=name, pedestal=pedestal))
    return dataclasses.replace(rotor, bearings=tuple(bearings))


def _forward(rotor: Rotor, k: float, count: int, solver: SolverName, notes: list[str]):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = critical_speeds(
            on_stiffness(rotor, k), count=count, method="undamped", solver=solver
        )
    for item in caught:
        text = f"k = {k:.4g} N/m: {item.message}"
        if text not in notes:
            notes.append(text)
    out = np.full(count, np.nan)
    out[: min(count, result.forward.size)] = result.forward[:count]
    return out


def _forward_together(rotor, k, count, solver, notes) -> tuple[np.ndarray, np.ndarray]:
    """The stiffnesses searched together (:mod:`rotorbeam.analysis.map_search`), and
    which of them are certified there (the others are searched on their own)."""
    forward = np.full((k.size, count), np.nan)
    done = np.zeros(k.size, dtype=bool)
    finite = np.flatnonzero(np.isfinite(k))
    if solver != "assembled" or finite.size < 2:
        return forward, done
    unique, inverse = np.unique(k[finite], return_inverse=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        together = forward_map(on_stiffness, rotor, unique, count)
    for item in caught:
        text = f"critical speed map: {item.message}"
        if text not in notes:
            notes.append(text)
    if together is not None:
        forward[finite], done[finite] = together[0][inverse], together[1][inverse]
    return forward, done


def critical_speed_map(
    rotor: Rotor,
    stiffness: object,
    *,
    count: int = 4,
    solver: SolverName = "assembled",
    progress: Callable[[str, float], None] | None = None,
) -> CriticalSpeedMap:
    """Forward undamped critical speeds against a support stiffness on every bearing.

    Parameters
    ----------
    rotor : Rotor
        The rotor; its bearings give the positions (and, if tabulated, the
        stiffness curves to intersect).
    stiffness : array_like
        Support stiffnesses, N/m, > 0 (``inf`` for rigid supports); typically
        ``np.logspace(5, 10, 11)``.
    count : int
        How many forward critical speeds at each stiffness.
    solver : {"assembled", "chain"}
    progress : callable, optional
        Called as ``progress(label, fraction)`` as the work goes on (fraction from
        0 to 1), e.g. to draw a progress line; it never changes the result.

    Returns
    -------
    CriticalSpeedMap
    """
    k = np.atleast_1d(np.asarray(stiffness, dtype=float))
    if k.ndim != 1 or k.size == 0 or np.any(np.isnan(k)) or np.any(k <= 0):
        raise RotorbeamError(
            f"stiffness = {stiffness!r}: give one or more support stiffnesses > 0 N/m (inf: rigid)"
        )
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 1:
        raise RotorbeamError(f"count = {count!r}: must be an integer >= 1")
    if not rotor.bearings:
        raise RotorbeamError(
            "critical speed map: the rotor has no bearings to set the stiffness of"
        )
    k = np.sort(k)
    notes: list[str] = []
    forward, done = _forward_together(rotor, k, count, solver, notes)
    for i in range(k.size):
        if not done[i]:  # a whole critical-speed search for this stiffness on its own
            forward[i] = _forward(rotor, float(k[i]), count, solver, notes)
        if progress is not None:
            progress("critical speed map", (i + 1) / (k.size + 1))
    crossings = _intersections(rotor, k, forward, count, solver, notes)
    if progress is not None:
        progress("critical speed map", 1.0)
    return CriticalSpeedMap(
        stiffness=k, forward=forward, intersections=tuple(crossings), warnings=tuple(notes)
    )


def _bearing_stiffness(bearing: Bearing, axis: int, speed) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return bearing_matrices(bearing, np.atleast_1d(speed))[:, 0, axis, axis]


#: The intersection's speed from the exact determinant and the critical speed of the
#: rotor on supports of the bearing's stiffness there agree to this (relative), or the
#: crossing is searched on the map's curve instead: both are roots of the same exact
#: ``Delta`` to about 1e-13, and another mode's critical speed is far further off.
SAME_CROSSING = 1e-8
#: Relative tolerance of an intersection's speed on the exact determinant (Brent's
#: method): the stiffness there then follows to this times the bearing curve's slope in
#: log-log (below 3 for oil films), far inside INTERSECTION_TOLERANCE.
CROSSING_SPEED_TOLERANCE = 1e-13


def _synchronous_on_supports(
    rotor: Rotor, solver: SolverName
) -> Callable[[np.ndarray, np.ndarray], np.ndarray] | None:
    """``f(speeds, k)``: the synchronous forward ``Re Delta(N, N)`` of the rotor on
    isotropic undamped supports of stiffness ``k`` per point, from one prepared
    ``Delta`` (the support terms varying along the point axis); None where that does
    not apply (another solver, a pedestal, or a rotor the fused kernel does not solve):
    the crossings are then searched on the map's curves."""
    if solver != "assembled" or any(b.pedestal is not None for b in rotor.bearings):
        return None
    unit_rotor = on_stiffness(rotor, 1.0)
    lay = layout(unit_rotor)
    target = prepared(lay)
    if not target.fused:
        return None
    unit = lay.support_terms(np.zeros(1)).kd.real[0]  # the bearings at each station
    zero = np.zeros((1, lay.n_stations), dtype=complex)

    def f(speeds: np.ndarray, k: np.ndarray) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        kd = (np.asarray(k, dtype=float)[:, None] * unit).astype(complex)
        terms = SupportTerms(kd=kd, kc=zero, cd=zero, cc=zero, md=zero, mc=zero)
        return characteristic(target, speeds, speeds, supports=terms).value.real

    return f


def _crossing_on_determinant(
    sync: Callable[[np.ndarray, np.ndarray], np.ndarray],
    rotor: Rotor,
    bearing: Bearing,
    axis: int,
    mode: int,
    low: float,
    high: float,
    solver: SolverName,
    notes: list[str],
) -> tuple[float, float] | None:
    """The crossing of mode ``mode`` (from 0) with a bearing's curve between the map's
    critical speeds ``low < high`` of that mode: the root of the exact synchronous
    ``Delta`` of the rotor on supports ``k_b(N)``, checked to be the mode's critical
    speed on those supports. ``(speed, stiffness)``, or None (the check fails or the
    determinant does not change sign)."""

    def g(n: float) -> float:
        k = _bearing_stiffness(bearing, axis, n)
        return float(sync(np.array([n]), k)[0])

    g_low, g_high = g(low), g(high)
    if not (np.isfinite(g_low) and np.isfinite(g_high)) or np.sign(g_low) == np.sign(g_high):
        return None
    n = float(
        brentq(g, low, high, xtol=CROSSING_SPEED_TOLERANCE * low, rtol=CROSSING_SPEED_TOLERANCE)
    )
    stiff = float(_bearing_stiffness(bearing, axis, n)[0])
    speed = float(_forward(rotor, stiff, mode + 1, solver, notes)[mode])
    if not abs(speed - n) <= SAME_CROSSING * n:
        return None  # another mode's root, or no root: search on the map's curve
    return speed, stiff


def _crossing_on_map(
    rotor: Rotor,
    bearing: Bearing,
    axis: int,
    mode: int,
    low_k: float,
    high_k: float,
    solver: SolverName,
    notes: list[str],
) -> tuple[float, float]:
    """The crossing by Brent's method in ``log k`` on the map's exact curve ``N_c(k)``
    (each value a whole critical-speed search), between the map's stiffnesses
    ``low_k < high_k``. ``(speed, stiffness)``."""

    def h(t: float) -> float:
        n = _forward(rotor, float(np.exp(t)), mode + 1, solver, notes)[mode]
        return float(t - np.log(_bearing_stiffness(bearing, axis, n)[0]))

    t = brentq(h, np.log(low_k), np.log(high_k), xtol=INTERSECTION_TOLERANCE)
    stiff = float(np.exp(t))
    return float(_forward(rotor, stiff, mode + 1, solver, notes)[mode]), stiff


def _crossings_of(
    rotor: Rotor,
    bearing: Bearing,
    axis: int,
    k: np.ndarray,
    forward: np.ndarray,
    count: int,
    sync: Callable[[np.ndarray, np.ndarray], np.ndarray] | None,
    solver: SolverName,
    notes: list[str],
) -> list[tuple[int, float, float]]:
    """Every crossing of one bearing axis' stiffness curve with the map's curves:
    ``(mode, speed, stiffness)``, mode from 1."""
    found: list[tuple[int, float, float]] = []
    log_k = np.log(k)
    for mode in range(count):
        n_c = forward[:, mode]
        good = np.isfinite(n_c)
        kb = np.full(k.size, np.nan)
        kb[good] = _bearing_stiffness(bearing, axis, n_c[good])
        with np.errstate(invalid="ignore", divide="ignore"):
            gap = log_k - np.log(kb)
        change = np.flatnonzero(np.isfinite(gap[:-1]) & np.isfinite(gap[1:]))
        change = change[np.sign(gap[change]) != np.sign(gap[change + 1])]
        for j in change:
            crossing = None
            if sync is not None and n_c[j] < n_c[j + 1]:
                crossing = _crossing_on_determinant(
                    sync, rotor, bearing, axis, mode, n_c[j], n_c[j + 1], solver, notes
                )
            if crossing is None:
                crossing = _crossing_on_map(
                    rotor, bearing, axis, mode, k[j], k[j + 1], solver, notes
                )
            speed, stiff = crossing
            if any(m == mode + 1 and abs(v - stiff) <= 1e-8 * stiff for m, _, v in found):
                continue  # the same crossing, found from both sides of a grid point
            found.append((mode + 1, speed, stiff))
    return found


def _intersections(rotor, k, forward, count, solver, notes) -> list[MapIntersection]:
    """The crossings of the tabulated bearings' ``kyy`` and ``kzz`` curves with the
    map's curves (each found once for bearings of the same table)."""
    finite = np.isfinite(k)
    k, forward = k[finite], forward[finite]
    if k.size < 2:
        return []
    out: list[MapIntersection] = []
    done: dict[tuple, list[tuple[int, float, float]]] = {}
    sync = None
    for i, bearing in enumerate(rotor.bearings):
        if bearing.speeds is None:
            continue
        if sync is None:
            sync = _synchronous_on_supports(rotor, solver) if EXACT_CROSSINGS else None
        name = bearing.name or f"B{i + 1}"
        for axis, label in ((0, "kyy"), (1, "kzz")):
            speeds, table = bearing.table()
            key = (speeds.tobytes(), table[:, 0, axis, axis].tobytes())
            if key not in done:
                done[key] = _crossings_of(
                    rotor, bearing, axis, k, forward, count, sync, solver, notes
                )
            for mode, speed, stiff in done[key]:
                outside = not (speeds[0] <= speed <= speeds[-1])
                out.append(MapIntersection(mode, name, label, speed, stiff, outside))
    if any(c.extrapolated for c in out):
        notes.append(
            "critical speed map: some intersections lie outside their bearing's coefficient "
            "table (its end row is held there)"
        )
    return out
