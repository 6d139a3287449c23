"""API 617 Level I stability: the log decrement of the first forward mode against ``Q``.

A destabilising cross-coupled stiffness ``Q`` is added at given positions as a
zero-stiffness support with ``k_yz = +Q``, ``k_zy = -Q`` (``K_d = -j Q``: it stays
isotropic and runs on the fast path; destabilising for forward whirl in docs/theory.md
section 8's convention). ``Q`` is swept from 0 (to ``10 Q_A`` by default); at each
``Q`` the log decrement of the lowest forward whirl root at the operating speed comes
from :func:`rotorbeam.analysis.whirl.whirl_frequencies`, which treats the complex
``K_d`` exactly. ``Q_0``, where the log decrement reaches 0, is found by Brent's
method on the exact log decrement, bracketed by the sweep. The acceptance criteria
(API 617 6.8.5) are ``Q_0 / Q_A >= 2`` and ``delta(Q_A) >= 0.1``.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.level1_path import (
    FirstForwardPath,
    follow_first_forward,
    same_root,
    trusted_step,
)
from rotorbeam.analysis.roots import brentq
from rotorbeam.analysis.whirl import Whirl, refine_whirl, whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.layout import layout
from rotorbeam.machine import anticipated_cross_coupling
from rotorbeam.model import Bearing, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import SolverName

__all__ = ["Level1Stability", "level1_stability", "with_cross_coupling"]

#: Relative tolerance of Q_0 (Brent's method on the exact log decrement).
Q0_TOLERANCE = 1e-9


@dataclass(frozen=True, repr=False)
class Level1Stability(Tabular):
    """Log decrement of the first forward mode against the added cross-coupling.

    Attributes
    ----------
    speed : float
        Spin speed of the analysis (the MCS), rad/s.
    x : ndarray
        Positions where the cross-coupling acts, m.
    weights : ndarray
        Share of ``Q`` at each position (sum 1).
    q : ndarray
        Total cross-coupled stiffness of the sweep, N/m.
    log_dec : ndarray
        Log decrement of the first forward mode at each ``q``.
    frequency : ndarray
        Its damped natural frequency, rad/s.
    q_0 : float
        ``Q`` where the log decrement is 0, N/m; ``NaN`` if it stays positive over the
        sweep (``Q_0 > q.max()``), 0 if the rotor is unstable already at ``Q = 0``.
    frequency_at_q_0 : float
        The mode's frequency at ``q_0``, rad/s (``NaN`` likewise).
    q_a : float or None
        The anticipated cross-coupling ``Q_A``, N/m, if given.
    log_dec_at_q_a : float or None
        ``delta(Q_A)``.
    ratio : float or None
        ``Q_0 / Q_A`` (``inf`` when ``Q_0`` lies beyond the sweep: at least ``q.max() / Q_A``).
    status : dict
        ``"Q_0/Q_A"`` and ``"delta_A"``: ``"pass"``, ``"fail"`` or ``"not checked"`` (no ``Q_A``).
    min_ratio, min_log_dec : float
        The criteria used.
    warnings : tuple of str
    """

    speed: float
    x: np.ndarray
    weights: np.ndarray
    q: np.ndarray
    log_dec: np.ndarray
    frequency: np.ndarray
    q_0: float
    frequency_at_q_0: float
    q_a: float | None = None
    log_dec_at_q_a: float | None = None
    ratio: float | None = None
    status: dict = dataclasses.field(default_factory=dict)
    min_ratio: float = 2.0
    min_log_dec: float = 0.1
    warnings: tuple[str, ...] = ()

    @property
    def verdict(self) -> str | None:
        """``"pass"`` if every Level I criterion passes, ``"fail"`` if one fails, else
        ``"not checked"``; None without ``q_A`` (nothing to judge against)."""
        if self.q_a is None:
            return None
        values = set(self.status.values())
        return "fail" if "fail" in values else "pass" if values == {"pass"} else "not checked"

    def _data(self) -> DataSpec:
        sweep, where = ("q",), ("position",)
        attrs: dict[str, object] = {
            "speed": self.speed,
            "q_0": self.q_0,
            "frequency_at_q_0": self.frequency_at_q_0,
            "q_a": self.q_a,
            "log_dec_at_q_a": self.log_dec_at_q_a,
            "ratio": self.ratio,
            "min_ratio": self.min_ratio,
            "min_log_dec": self.min_log_dec,
        }
        names = {"Q_0/Q_A": "status_ratio", "delta_A": "status_log_dec_at_q_a"}
        attrs.update({names.get(k, f"status_{k}"): v for k, v in self.status.items()})
        attrs["verdict"] = self.verdict
        headline = f"Q_0 = {self.q_0:.6g} N/m"
        if self.q_a is not None:
            headline += f", Q_A = {self.q_a:.6g} N/m, Q_0/Q_A = {self.ratio:.4g}"
        return DataSpec(
            title=f"API 617 Level I stability at {self.speed:.6g} rad/s",
            dims=sweep,
            coords={
                "q": Variable(sweep, self.q, "N/m", "total cross-coupled stiffness"),
                "position": Variable(where, np.arange(1, self.x.size + 1), "1", "position"),
                "x": Variable(where, self.x, "m", "where the cross-coupling acts"),
            },
            data={
                "log_dec": Variable(sweep, self.log_dec, "1", "first forward mode's log dec"),
                "frequency": Variable(sweep, self.frequency, "rad/s", "its damped frequency"),
                "weights": Variable(where, self.weights, "1", "share of Q at each position"),
            },
            attrs=attrs,
            attr_units={
                "speed": "rad/s",
                "q_0": "N/m",
                "frequency_at_q_0": "rad/s",
                "q_a": "N/m",
                "log_dec_at_q_a": "1",
                "ratio": "1",
                "min_ratio": "1",
                "min_log_dec": "1",
            },
            headline=headline,
        )


def with_cross_coupling(
    rotor: Rotor,
    q: float,
    x: Sequence[float] | np.ndarray,
    weights: Sequence[float] | np.ndarray,
):
    """The rotor with ``k_yz = +w Q``, ``k_zy = -w Q`` supports added at positions ``x``.

    Parameters
    ----------
    rotor : Rotor
    q : float
        Total cross-coupled stiffness ``Q``, N/m.
    x : sequence of float
        Positions, m.
    weights : sequence of float
        Share of ``Q`` at each position.
    """
    added = tuple(
        Bearing(float(p), kyz=float(w * q), kzy=float(-w * q), name=f"Q{i + 1}")
        for i, (p, w) in enumerate(zip(x, weights, strict=True))
    )
    return dataclasses.replace(rotor, bearings=tuple(rotor.bearings) + added)


#: Steps of the search for the end of a sweep given neither q_a nor q_max.
REACH_START, REACH_STEP, REACH_STEPS = 1.0 / 64.0, 4.0, 12


def _reach(rotor: Rotor, speed: float, first_forward) -> float:
    """The first ``Q`` (N/m) of ``s/64, s/16, ...`` (``s`` the bearings' mean direct
    stiffness at ``speed``) at which the first forward mode's log decrement is <= 0;
    the last one tried if it never is (the sweep then says Q_0 lies beyond)."""
    direct = []
    for bearing in rotor.bearings:
        if bearing.rigid:
            continue
        speeds, table = bearing.table()
        row = int(np.argmin(np.abs(speeds - speed))) if speeds.size > 1 else 0
        direct += [abs(table[row, 0, 0, 0]), abs(table[row, 0, 1, 1])]
    scale = float(np.mean([d for d in direct if d > 0])) if any(d > 0 for d in direct) else 1e7
    q = scale * REACH_START
    for _ in range(REACH_STEPS):
        if first_forward(q)[0] <= 0:
            return q
        q *= REACH_STEP
    return q / REACH_STEP


def _stage_defaults(rotor: Rotor, speed, at, q_a, weights):
    """The spin speed, ``Q_A`` and the shares the ``[machine]`` table gives by default.

    Returns ``(speed, q_a, weights, positions)``, each as given when given.
    """
    machine = rotor.machine
    stages = () if machine is None else machine.stages
    if speed is None:
        if machine is None:
            raise RotorbeamError(
                "speed: give the spin speed (rad/s), or a [machine] table whose mcs is used"
            )
        speed = machine.mcs
    if machine is not None and stages and (q_a is None or (at is None and weights is None)):
        stage_q = anticipated_cross_coupling(stages, float(speed), kind=machine.kind)
        q_a = float(stage_q.sum()) if q_a is None else q_a
        if at is None and weights is None:
            weights = stage_q / stage_q.sum()
    if at is None:
        if not stages:
            raise RotorbeamError(
                "at: give the position(s) of the cross-coupling (m), or [[machine.stages]] "
                "in the model's [machine] table (their positions are then used)"
            )
        at = [stage.x for stage in stages]
    return speed, q_a, weights, at


def _positions_and_shares(rotor: Rotor, at, weights) -> tuple[np.ndarray, np.ndarray]:
    """The positions of the cross-coupling, m, and their shares of ``Q`` (sum 1), checked."""
    x = np.atleast_1d(np.asarray(at, dtype=float))
    if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)):
        raise RotorbeamError(f"at = {at!r}: give one or more axial positions in m")
    if not (x.min() >= 0.0 and x.max() <= rotor.length * (1 + 1e-12)):
        raise RotorbeamError(
            f"at = {at!r}: positions must lie on the shaft (0 to {rotor.length:g} m)"
        )
    w = np.full(x.size, 1.0 / x.size) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != x.shape or np.any(~np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise RotorbeamError(
            f"weights = {weights!r}: give one share >= 0 per position of at ({x.size}), not all 0"
        )
    return x, w / w.sum()


def _checked_sweep(q_a, q_max, points, speed) -> tuple[float | None, float, float | None]:
    """``q_a``, ``speed`` and the end of the sweep (default ``10 q_a``), checked."""
    if q_a is not None and not (np.isfinite(q_a) and q_a > 0):
        raise RotorbeamError(f"q_a = {q_a!r}: must be a cross-coupled stiffness > 0 N/m")
    if q_max is None and q_a is not None:
        q_max = 10.0 * float(q_a)
    if q_max is not None and not (np.isfinite(q_max) and q_max > 0):
        raise RotorbeamError(f"q_max = {q_max!r}: must be a cross-coupled stiffness > 0 N/m")
    if isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 2:
        raise RotorbeamError(f"points = {points!r}: must be an integer >= 2")
    speed = float(speed)
    if not (np.isfinite(speed) and speed >= 0):
        raise RotorbeamError(f"speed = {speed!r}: must be a spin speed >= 0 rad/s")
    return q_a, speed, q_max


def _whirl_search_of(
    rotor: Rotor,
    speed: float,
    x: np.ndarray,
    w: np.ndarray,
    count: int,
    solver: SolverName,
    notes: list[str],
) -> Callable[[float], Whirl]:
    """``q -> Whirl``: a whole whirl search with ``Q = q`` added, its first forward root
    checked to be there.

    The whirl finder's warnings, while the first forward mode is stable, are added to
    ``notes``. Each ``q`` is searched once (the sweep's end and ``Q_A`` are searched to
    verify the followed root, and again if the sweep falls back to whole searches).
    """
    searched: dict[float, Whirl] = {}

    def search(q: float) -> Whirl:
        if q not in searched:
            searched[q] = _whole_search(q)
        return searched[q]

    def _whole_search(q: float) -> Whirl:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RotorbeamWarning)
            whirl = whirl_frequencies(
                with_cross_coupling(rotor, q, x, w), speed, count=count, solver=solver
            )
        root = whirl.forward
        if root.eigenvalue.size == 0:
            raise RotorbeamError(
                f"Level I stability: no forward whirl root found at Q = {q:.6g} N/m"
            )
        if root.log_dec[0] >= 0:
            # Unstable roots lie outside the whirl finder's counting rectangle, and its
            # UNSTABLE notes are the point of the sweep: keep the others, while stable.
            for item in caught:
                text = str(item.message)
                if "UNSTABLE" not in text and text not in notes:
                    notes.append(text)
        return whirl

    return search


def _first_forward_of(
    search: Callable[[float], Whirl],
) -> Callable[[float], tuple[float, float]]:
    """``q -> (log decrement, frequency)`` of the first forward mode, each from a whole
    whirl search (``search``, from :func:`_whirl_search_of`)."""

    def first_forward(q: float) -> tuple[float, float]:
        root = search(q).forward
        return float(root.log_dec[0]), float(root.frequency[0])

    return first_forward


def _refine_of(
    rotor: Rotor, speed: float, x: np.ndarray, w: np.ndarray, solver: SolverName
) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray | None]:
    """``(q, seeds, forward) -> roots``: the followed whirl roots refined by Newton's
    method on the exact ``Delta`` of the rotor with ``Q = q``; None where a root did
    not converge or the step is not trusted
    (:func:`rotorbeam.analysis.level1_path.trusted_step`)."""

    def refine(q: float, seeds: np.ndarray, forward: np.ndarray) -> np.ndarray | None:
        lay = layout(with_cross_coupling(rotor, q, x, w))
        roots, converged = refine_whirl(lay, speed, seeds, solver=solver)
        if not converged.all() or not trusted_step(seeds, roots, forward):
            return None
        return roots

    return refine


def _along_path(
    path: FirstForwardPath,
    refine: Callable[[float, np.ndarray, np.ndarray], np.ndarray | None],
    first_forward: Callable[[float], tuple[float, float]],
) -> Callable[[float], tuple[float, float]]:
    """``q -> (log decrement, frequency)`` of the followed root, refined from the path's
    nearest roots (a whole search where that step is not trusted)."""

    def along(q: float) -> tuple[float, float]:
        seeds, forward = path.seeds(q)
        roots = refine(q, seeds, forward)
        if roots is None:
            return first_forward(q)
        root = roots[0]
        return float(2 * np.pi * root.imag / abs(root.real)), float(abs(root.real))

    return along


def _sweep_by_path(
    q: np.ndarray,
    q_a: float | None,
    search: Callable[[float], Whirl],
    refine: Callable[[float, np.ndarray, np.ndarray], np.ndarray | None],
    isotropic: bool,
    report: Callable[[float], None],
) -> FirstForwardPath | None:
    """The first forward root followed over the sweep, verified by whole searches at its
    end and at ``Q_A`` (within the sweep); None on a mode switch."""
    path = follow_first_forward(q, search, refine, isotropic, report)
    if path is not None and q_a is not None and q_a <= q[-1]:
        seeds, forward = path.seeds(q_a)
        roots = refine(q_a, seeds, forward)
        whole = search(q_a).forward.eigenvalue[0]
        if roots is None or not same_root(roots[0], whole):
            return None
    return path


def _sweep(
    q: np.ndarray,
    q_a: float | None,
    search: Callable[[float], Whirl],
    first_forward: Callable[[float], tuple[float, float]],
    refine: Callable[[float, np.ndarray, np.ndarray], np.ndarray | None] | None,
    progress: Callable[[str, float], None] | None,
) -> tuple[np.ndarray, np.ndarray, Callable[[float], tuple[float, float]]]:
    """The log decrement and frequency of the first forward mode at each ``q``, and
    ``q -> (log decrement, frequency)`` for the search of ``Q_0``.

    The root followed from ``q`` to ``q`` (``refine`` given, no mode switch), else a
    whole whirl search at each ``q``.
    """
    reached = [0.0]  # the fraction drawn: a fallback's sweep does not draw it again

    def report(fraction: float) -> None:
        if progress is not None and fraction > reached[0]:
            reached[0] = fraction
            progress("Level I stability", fraction)

    if refine is not None:
        isotropic = search(float(q[0])).forward.forward_share is None
        path = _sweep_by_path(q, q_a, search, refine, isotropic, report)
        if path is not None:
            roots = path.first
            log_dec = 2 * np.pi * roots.imag / np.abs(roots.real)
            return log_dec, np.abs(roots.real), _along_path(path, refine, first_forward)
    rows = []
    for i, v in enumerate(q):  # a whole whirl search per value of Q
        rows.append(first_forward(float(v)))
        report((i + 1) / q.size)
    sweep = np.array(rows)
    return sweep[:, 0], sweep[:, 1], first_forward


def _threshold(
    q: np.ndarray,
    log_dec: np.ndarray,
    frequency: np.ndarray,
    speed: float,
    q_max: float,
    first_forward: Callable[[float], tuple[float, float]],
    notes: list[str],
) -> tuple[float, float]:
    """``Q_0``, where the log decrement reaches 0, N/m, and the frequency there, rad/s.

    Brent's method on the exact log decrement in the sweep's first bracket; ``NaN``
    if the sweep stays stable, 0 if unstable already at ``Q = 0`` (with a note).
    """
    crossing = np.flatnonzero((log_dec[:-1] > 0) & (log_dec[1:] <= 0))
    if log_dec[0] <= 0:
        notes.append(
            f"Level I stability: the first forward mode is unstable already at Q = 0 "
            f"(log decrement {log_dec[0]:.4g} at {speed:.6g} rad/s)"
        )
        return 0.0, float(frequency[0])
    if crossing.size == 0:
        notes.append(
            f"Level I stability: the log decrement stays above 0 up to Q = {q_max:.6g} N/m "
            f"(Q_0 is larger; {log_dec[-1]:.4g} there)"
        )
        return float("nan"), float("nan")
    k = int(crossing[0])
    if log_dec[k + 1] == 0:
        q_0 = float(q[k + 1])
    else:
        q_0 = float(
            brentq(
                lambda v: first_forward(v)[0],
                q[k],
                q[k + 1],
                xtol=Q0_TOLERANCE * q[k + 1],
                rtol=Q0_TOLERANCE,
            )
        )
    return q_0, first_forward(q_0)[1]


def _acceptance(
    q_a: float | None,
    q_0: float,
    q_max: float,
    min_ratio: float,
    min_log_dec: float,
    first_forward: Callable[[float], tuple[float, float]],
    notes: list[str],
) -> tuple[dict[str, str], float | None, float | None]:
    """API 617 6.8.5: ``Q_0 / Q_A >= min_ratio`` and ``delta(Q_A) >= min_log_dec``.

    Returns the status of each, the log decrement at ``Q_A`` and the ratio
    (``None`` without ``Q_A``).
    """
    status = {"Q_0/Q_A": "not checked", "delta_A": "not checked"}
    if q_a is None:
        return status, None, None
    log_dec_a = first_forward(float(q_a))[0]
    if np.isnan(q_0):
        ratio = float("inf")
        bound = q_max / q_a
        status["Q_0/Q_A"] = "pass" if bound >= min_ratio else "not checked"
        if bound < min_ratio:
            notes.append(
                f"Level I stability: Q_0 lies beyond the sweep's end {q_max:.6g} N/m, which "
                f"is only {bound:.3g} Q_A: sweep further to check Q_0/Q_A >= {min_ratio:g}"
            )
    else:
        ratio = q_0 / float(q_a)
        status["Q_0/Q_A"] = "pass" if ratio >= min_ratio else "fail"
    status["delta_A"] = "pass" if log_dec_a >= min_log_dec else "fail"
    return status, log_dec_a, ratio


def level1_stability(
    rotor: Rotor,
    *,
    speed: float | None = None,
    at: float | Sequence[float] | None = None,
    q_a: float | None = None,
    q_max: float | None = None,
    weights: Sequence[float] | None = None,
    points: int = 21,
    count: int = 2,
    min_ratio: float = 2.0,
    min_log_dec: float = 0.1,
    solver: SolverName = "assembled",
    progress: Callable[[str, float], None] | None = None,
    track: bool = True,
) -> Level1Stability:
    """API 617 Level I stability sweep of the cross-coupled stiffness ``Q``.

    Parameters
    ----------
    rotor : Rotor
        The rotor on its bearings (their damping at ``speed`` is what stabilises it).
    speed : float, optional
        Spin speed, rad/s; default: the MCS of the rotor's ``[machine]`` table.
    at : float or sequence of float, optional
        Position(s) of the cross-coupling, m (stages, or midspan); default: the
        ``[[machine.stages]]`` positions, each with the share of its own ``q_A``.
    q_a : float, optional
        Anticipated cross-coupling ``Q_A``, N/m; default with ``[[machine.stages]]``:
        the sum of their :func:`~rotorbeam.machine.anticipated_cross_coupling` at
        ``speed``.
    q_max : float, optional
        End of the sweep, N/m; default ``10 q_a``, and without ``q_a`` the first
        ``Q`` at which the log decrement has fallen to 0 (found by steps of 4x from a
        64th of the bearings' direct stiffness): ``Q_0`` needs neither.
    weights : sequence of float, optional
        Share of ``Q`` at each position (normalised to sum 1; default equal shares,
        or the stages' ``q_A`` shares).
    points : int
        Values of ``Q`` in the sweep, equally spaced from 0 (>= 2).
    count : int
        Forward and backward roots asked of the whirl finder (the first forward
        one is used).
    min_ratio, min_log_dec : float
        Acceptance: ``Q_0 / Q_A >= min_ratio`` and ``delta(Q_A) >= min_log_dec``.
    solver : {"assembled", "chain"}
    progress : callable, optional
        Called as ``progress(label, fraction)`` as the work goes on (fraction from
        0 to 1), e.g. to draw a progress line; it never changes the result.
    track : bool
        Follow the first forward root from ``Q`` to ``Q`` by Newton's method
        (:mod:`rotorbeam.analysis.level1_path`: whole whirl searches at the sweep's
        start and end and at ``Q_A`` verify it; on a mode switch a whole search at
        every ``Q`` replaces it), ``Q_0`` from the followed root too; False: a whole
        whirl search at every ``Q`` (and in every step of the search for ``Q_0``).
        Both give the same roots, to Newton's tolerance.

    Returns
    -------
    Level1Stability
    """
    speed, q_a, weights, at = _stage_defaults(rotor, speed, at, q_a, weights)
    x, w = _positions_and_shares(rotor, at, weights)
    q_a, speed, q_max = _checked_sweep(q_a, q_max, points, speed)
    notes: list[str] = []
    search = _whirl_search_of(rotor, speed, x, w, count, solver, notes)
    first_forward = _first_forward_of(search)
    if q_max is None:  # Q_0 needs neither q_a nor q_max: step out until delta <= 0
        q_max = _reach(rotor, speed, first_forward)
    q = np.linspace(0.0, float(q_max), points)
    refine = _refine_of(rotor, speed, x, w, solver) if track else None
    log_dec, frequency, crossing = _sweep(q, q_a, search, first_forward, refine, progress)
    q_0, f_0 = _threshold(q, log_dec, frequency, speed, q_max, crossing, notes)
    status, log_dec_a, ratio = _acceptance(
        q_a, q_0, q_max, min_ratio, min_log_dec, first_forward, notes
    )
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return Level1Stability(
        speed=speed,
        x=x,
        weights=w,
        q=q,
        log_dec=log_dec,
        frequency=frequency,
        q_0=q_0,
        frequency_at_q_0=float(f_0),
        q_a=None if q_a is None else float(q_a),
        log_dec_at_q_a=log_dec_a,
        ratio=ratio,
        status=status,
        min_ratio=min_ratio,
        min_log_dec=min_log_dec,
        warnings=tuple(notes),
    )
