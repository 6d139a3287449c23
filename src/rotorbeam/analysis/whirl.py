"""Free whirl at a given spin speed: the complex roots of ``Delta(omega, Omega)`` in ``omega``.

At a fixed spin ``Omega`` the free motions are ``exp(j omega t)`` with complex
``omega`` (``s = j omega``): forward whirl for ``Re omega > 0``, backward for
``Re omega < 0``, decaying for ``Im omega > 0``. Each root gives the damped
natural frequency ``|Re omega|``, the damping ratio ``-Re(s) / |s|`` and the
logarithmic decrement ``-2 pi Re(s) / |Im(s)|``. A root with a damping ratio of
0.99 or more decays by a factor of more than 1e19 in one of its "cycles": it is an
overdamped, non-oscillating motion (a real ``s`` without spin; gyroscopic coupling
tilts it slightly off the real axis) and is reported as such, with its decay rate,
not as a frequency.

The roots are seeded from a finite-element model fine enough for the frequency
range and refined by Newton's method on the exact, entire ``Delta``; the
argument principle then counts the roots of ``Delta`` inside a rectangle around
them, and the count must equal the number of roots found.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.anisotropic import mode_directions
from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.roots import newton_log, winding_number
from rotorbeam.analysis.search import wavenumber
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, plain
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.fem.crossings import reduced_whirl_roots
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.results import RootCount
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing
from rotorbeam.solvers import SolverName
from rotorbeam.solvers.delta import Delta
from rotorbeam.whirl_table import uncovered_notes

__all__ = ["WhirlSet", "Whirl", "whirl_frequencies", "refine_whirl", "split_whirl"]

#: A root with a damping ratio Im(omega) / |omega| at least this is overdamped.
OVERDAMPED = 0.99
#: Element length of the seeding finite-element model times the largest wavenumber:
#: seeds within about 1 % (Newton's method and the root count do the rest), at a
#: quarter of the cost of a mesh twice as fine (complex eigen-solves grow as n^3).
WHIRL_ELEMENT_WAVENUMBER = 1.0
#: Least number of elements of the rough model that places the count-th root of a
#: rotor (an eigen-solution grows as the cube of its size; the doubled form of
#: anisotropic supports is twice the size): short enough that it gives the paper
#: rotor's seeds too, up to its top speed.
COARSE_ELEMENTS = 20
#: Undamped modes per wanted root of each direction that the rough model's
#: (isotropic) whirl roots are solved on (pseudo-modal reduction): on the examples
#: the roots up to twice the count-th move by at most 2e-3 (relative) from the full
#: model's (6 modes a root: 2e-4), far below the 1 % a seed may be off, at a fifth of
#: the cost of the full problem (its eigenvalues grow as the cube of its size).
ROUGH_MODES_PER_ROOT = 4
#: Newton's method stops when a step is this small (relative), or its error estimated
#: from the contraction of the steps is: the secant steps of its last iterations
#: (:func:`rotorbeam.analysis.roots.newton_log`) leave an error of about the product of
#: the last two steps, so 1e-13 keeps the roots at round-off (the closed forms of
#: ``tests/analysis/test_whirl.py``: 1.2e-14; 3.4e-12 with 1e-11, which forward
#: differences alone had kept at round-off too).
NEWTON_TOLERANCE = 1e-13

#: The directions a :class:`Whirl` holds, for :meth:`Whirl.direction`.
WHIRL_DIRECTIONS = ("forward", "backward", "mixed", "planar")

#: A root with ``Im omega < -UNSTABLE |omega|`` grows: an unstable mode (smaller
#: negative parts are the round-off of an undamped root, whose Im omega is 0).
UNSTABLE = 1e-9
#: Roots closer than this (relative) are one root.
SAME_ROOT = 1e-8


def _set_variables(dims: tuple[str, ...], sets: list[WhirlSet]) -> dict[str, Variable]:
    """The roots of several sets, one row each, padded with NaN to the longest."""
    size = max([w.eigenvalue.size for w in sets] + [0])

    def padded(values, dtype=float) -> np.ndarray:
        out = np.full((len(sets), size), np.nan, dtype=dtype)
        for row, v in enumerate(values):
            out[row, : np.size(v)] = v
        return out if len(dims) == 2 else out[0]

    shares = [
        np.full(w.eigenvalue.shape, np.nan) if w.forward_share is None else w.forward_share
        for w in sets
    ]
    return {
        "eigenvalue": Variable(
            dims, padded([w.eigenvalue for w in sets], complex), "rad/s", "whirl root omega"
        ),
        "frequency": Variable(
            dims,
            padded([w.frequency for w in sets]),
            "rad/s",
            "damped natural frequency |Re omega|",
        ),
        "log_dec": Variable(dims, padded([w.log_dec for w in sets]), "1", "logarithmic decrement"),
        "damping_ratio": Variable(
            dims, padded([w.damping_ratio for w in sets]), "1", "damping ratio"
        ),
        "forward_share": Variable(
            dims,
            padded(shares),
            "1",
            "forward share of the shaft's kinetic energy (NaN: isotropic)",
        ),
    }


def _modes(size: int) -> Variable:
    return Variable(("mode",), np.arange(1, size + 1), "1", "mode number, lowest first")


@dataclass(frozen=True, repr=False)
class WhirlSet(Tabular):
    """Whirl roots of one direction, by ascending damped natural frequency.

    Attributes
    ----------
    eigenvalue : ndarray of complex
        The roots ``omega`` (signed real part), rad/s.
    forward_share : ndarray or None
        Anisotropic supports: the forward component's share of each mode's shaft
        kinetic energy (1 purely forward, 0 purely backward; see
        :mod:`rotorbeam.analysis.direction`); None for isotropic supports, where
        every mode is purely forward or purely backward.
    """

    eigenvalue: np.ndarray
    forward_share: np.ndarray | None = None

    @property
    def frequency(self) -> np.ndarray:
        """Damped natural frequency ``|Re omega|``, rad/s (positive)."""
        return np.abs(self.eigenvalue.real)

    @property
    def s(self) -> np.ndarray:
        """Eigenvalue ``s = j omega``, 1/s."""
        return 1j * self.eigenvalue

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re(s) / |s| = Im(omega) / |omega|``."""
        return self.eigenvalue.imag / np.abs(self.eigenvalue)

    @property
    def log_dec(self) -> np.ndarray:
        """Logarithmic decrement ``-2 pi Re(s) / |Im(s)| = 2 pi Im(omega) / |Re(omega)|``."""
        return 2 * np.pi * self.eigenvalue.imag / np.abs(self.eigenvalue.real)

    @property
    def undamped_natural_frequency(self) -> np.ndarray:
        """``|s| = |omega|``, rad/s."""
        return np.abs(self.eigenvalue)

    def _data(self) -> DataSpec:
        return DataSpec(
            title="whirl roots",
            dims=("mode",),
            coords={"mode": _modes(self.eigenvalue.size)},
            data=_set_variables(("mode",), [self]),
            headline="frequency " + listing(self.frequency, "rad/s"),
        )


@dataclass(frozen=True, repr=False)
class Whirl(Tabular):
    """Free whirl of a rotor at one spin speed.

    Attributes
    ----------
    speed : float
        Spin speed, rad/s.
    forward, backward : WhirlSet
        The lowest roots of each direction. With anisotropic supports a mode is
        classified by its orbits (:mod:`rotorbeam.analysis.direction`) and reported
        once: forward modes with ``Re omega > 0``, backward ones with
        ``Re omega < 0`` (the mirror root ``-conj(omega)`` of the same motion), as
        for isotropic supports.
    overdamped_decay_rate : ndarray
        Decay rates ``Re s = -Im omega`` (1/s, negative) of the overdamped roots found.
    root_count : RootCount
        ``(found, expected)``: roots found inside the checked rectangle and the
        argument principle's count there (``(None, None)`` when not checked; for
        anisotropic supports both roots of every mirror pair ``omega``,
        ``-conj(omega)`` count).
    mixed : WhirlSet
        Anisotropic supports: modes whose orbits change direction along the shaft
        (``Re omega > 0``); empty otherwise.
    planar : WhirlSet
        Anisotropic supports: modes whose orbits are straight lines (forward and
        backward components equal: every mode at zero spin), ``Re omega > 0``; they
        count towards both directions' ``count``.
    warnings : tuple of str
        Numerical trouble, in plain words.
    """

    speed: float
    forward: WhirlSet
    backward: WhirlSet
    overdamped_decay_rate: np.ndarray
    root_count: RootCount
    warnings: tuple[str, ...] = ()
    mixed: WhirlSet = WhirlSet(np.zeros(0, dtype=complex))
    planar: WhirlSet = WhirlSet(np.zeros(0, dtype=complex))

    def direction(self, name: str) -> WhirlSet:
        """The roots of one direction: ``"forward"``, ``"backward"``, ``"mixed"`` or
        ``"planar"``.

        Raises
        ------
        RotorbeamError
            For another name.
        """
        if name not in WHIRL_DIRECTIONS:
            raise RotorbeamError(
                f"whirl: direction {plain(name)!r} is not one of "
                + ", ".join(repr(n) for n in WHIRL_DIRECTIONS)
            )
        return getattr(self, name)

    def _data(self) -> DataSpec:
        names = ["forward", "backward"] + [
            n for n in ("mixed", "planar") if getattr(self, n).eigenvalue.size
        ]
        sets = [getattr(self, n) for n in names]
        size = max(w.eigenvalue.size for w in sets)
        keep = np.arange(size)[None, :] < np.array([w.eigenvalue.size for w in sets])[:, None]
        data = _set_variables(("direction", "mode"), sets)
        data["overdamped_decay_rate"] = Variable(
            ("overdamped_root",), self.overdamped_decay_rate, "1/s", "Re s of an overdamped root"
        )
        return DataSpec(
            title=f"free whirl at {self.speed:.6g} rad/s",
            dims=("direction", "mode"),
            coords={
                "direction": Variable(("direction",), np.array(names), "", "whirl direction"),
                "mode": _modes(size),
                "overdamped_root": Variable(
                    ("overdamped_root",),
                    np.arange(1, self.overdamped_decay_rate.size + 1),
                    "1",
                    "overdamped root number",
                ),
            },
            data=data,
            attrs={
                "speed": self.speed,
                "roots_found": self.root_count.found,
                "roots_expected": self.root_count.expected,
            },
            attr_units={"speed": "rad/s"},
            headline=(
                f"forward {listing(self.forward.frequency, 'rad/s')}, "
                f"backward {listing(self.backward.frequency, 'rad/s')}"
            ),
            keep=keep,
        )


def _log_delta(lay: Layout | Delta, spin: float, solver: SolverName):
    """``ln Delta_SI`` at one spin speed, as ``f(z)`` (``lay``: the layout, or its
    prepared ``Delta``)."""
    target = prepared(lay, solver)

    def log_function(z: np.ndarray) -> np.ndarray:
        return characteristic(target, z, np.full(z.shape, spin), solver=solver).log_si

    return log_function


def _fe_seeds(lay: Layout, spin: float, top: float, coarse, coarse_roots) -> np.ndarray:
    """Finite-element whirl roots ``omega`` up to ``|Re omega| <= top``: those of the
    coarse model when its elements are already short enough, else a finer model's."""

    longest = WHIRL_ELEMENT_WAVENUMBER / max(wavenumber(lay, top), 1e-12)
    covered = np.abs(coarse_roots).max(initial=0.0) >= 2.3 * top
    if np.diff(coarse.x).max() <= longest and covered:
        return coarse_roots
    model = fe_model(lay, elements_per_field=2, max_element_length=longest)
    if not lay.isotropic:
        # The doubled form reduced on the lowest modes and the supports' deflections
        # (both mirrors come out): far cheaper than its dense eigen-solve.
        reduced = reduced_whirl_roots(model, spin, 2.3 * top)
        if reduced is not None:
            return reduced
    return _both_mirrors(whirl_eigenvalues(model, spin, up_to=2.3 * top).omega)


def _both_mirrors(roots: np.ndarray) -> np.ndarray:
    """The doubled form's roots come once per mode (``Re omega > 0``): add the mirror
    roots ``-conj(omega)``, which the exact doubled ``Delta`` has too."""
    roots = np.asarray(roots, dtype=complex)
    positive = roots[roots.real > 0]
    return np.concatenate([roots, -np.conj(positive)])


def refine_whirl(
    lay: Layout | Delta,
    spin: float | np.ndarray,
    seeds: np.ndarray,
    *,
    solver: SolverName = "assembled",
) -> tuple[np.ndarray, np.ndarray]:
    """Refine approximate whirl roots on the exact ``Delta``, all at once.

    Parameters
    ----------
    lay : Layout or Delta
        The rotor's layout, or its prepared ``Delta``
        (:func:`rotorbeam.analysis.characteristic.prepared`).
    spin : float or ndarray
        Spin speed of all seeds, or of each seed, rad/s.
    seeds : ndarray of complex
        Approximate roots ``omega``, rad/s.

    Returns
    -------
    roots : ndarray of complex
    converged : ndarray of bool
    """
    seeds = np.asarray(seeds, dtype=complex)
    spins = np.broadcast_to(np.asarray(spin, dtype=float), seeds.shape)
    if seeds.size == 0:
        return seeds, np.zeros(0, dtype=bool)
    # Keep each start in its basin: steps below a third of the distance to the
    # nearest other seed at the same spin.
    distance = np.abs(seeds[:, None] - seeds[None, :])
    distance[spins[:, None] != spins[None, :]] = np.inf
    np.fill_diagonal(distance, np.inf)
    max_step = np.maximum(distance.min(axis=1) / 3, 1e-9 * np.abs(seeds))
    target = prepared(lay, solver)

    def log_function(z: np.ndarray, index: np.ndarray) -> np.ndarray:
        return characteristic(target, z, spins[index], solver=solver).log_si

    return newton_log(log_function, seeds, max_step=max_step, tolerance=NEWTON_TOLERANCE)


def split_whirl(roots: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Forward (ascending), backward (ascending ``|Re omega|``) and overdamped roots."""
    roots = np.asarray(roots, dtype=complex)
    over = roots.imag >= OVERDAMPED * np.abs(roots)
    forward = roots[(roots.real > 0) & ~over]
    backward = roots[(roots.real <= 0) & ~over]
    return forward[np.argsort(forward.real)], backward[np.argsort(-backward.real)], roots[over]


def _distinct(roots: np.ndarray) -> np.ndarray:
    keep: list[int] = []
    for i, root in enumerate(roots):
        if all(abs(root - roots[j]) > SAME_ROOT * max(abs(root), 1.0) for j in keep):
            keep.append(i)
    return roots[keep]


def _rough_roots(lay: Layout, length: float, spin: float, count: int):
    """A rough finite-element model and its roots, and how high the search must reach.

    The coarse model tells how high the ``count``-th root of each direction lies (to
    within the 30 % margin: one element a field does). Returns the model, its finite
    roots (rad/s) and that height ``top``, rad/s.
    """
    coarse = fe_model(lay, elements_per_field=1, max_element_length=length / COARSE_ELEMENTS)
    # (Anisotropic supports: each mode once, so the count-th of each direction lies
    # below the 2 count-th mode.)
    wanted = count if lay.isotropic else 2 * count
    # (The doubled form is solved dense: all its roots come at once. The single form
    # on the model's ROUGH_MODES_PER_ROOT * count lowest undamped modes.)
    rough = whirl_eigenvalues(
        coarse,
        spin,
        count=count if lay.isotropic else None,
        modes=ROUGH_MODES_PER_ROOT * count if lay.isotropic else None,
    ).omega
    if not lay.isotropic:
        rough = _both_mirrors(rough)
    tops = []
    sides = split_whirl(rough[np.isfinite(rough)])[:2]
    for name, side in zip(("forward", "backward"), sides, strict=True):
        if side.size < wanted:
            raise RotorbeamError(
                f"the finite-element model resolves only {side.size} {name} whirl "
                f"roots; asked for {count}"
            )
        tops.append(abs(side[wanted - 1].real))
    return coarse, rough[np.isfinite(rough)], 1.3 * max(tops)


def _seeded_roots(target, lay: Layout, spin, top, coarse, rough, count, solver, notes):
    """The roots Newton's method reaches from a refined finite-element model's seeds.

    With anisotropic supports the modes split between the directions only once they
    are classified, so the region grows until it holds ``count`` of each (or 4
    tries). Returns the roots and ``_directions_of``'s classification of them.
    """
    for _ in range(1 if lay.isotropic else 4):
        seeds = _fe_seeds(lay, spin, 1.5 * top, coarse, rough)
        # The region of interest: whirl up to 1.6 top and damping up to Im omega = 1.6 top.
        seeds = seeds[np.isfinite(seeds) & (np.abs(seeds.real) <= 1.6 * top)]
        seeds = seeds[seeds.imag <= 1.6 * top]
        roots, converged = refine_whirl(target, spin, seeds, solver=solver)
        roots, found, over, shares = _directions_of(lay, spin, _distinct(roots[converged]), target)
        if lay.isotropic or _enough(found, count):
            break
        top *= 1.5
    if not converged.all():
        failed = ", ".join(f"{w.real:.6g}{w.imag:+.4g}j" for w in seeds[~converged])
        notes.append(
            f"whirl at {spin:.6g} rad/s: Newton's method did not converge from "
            f"{int((~converged).sum())} finite-element seed(s) omega = {failed} rad/s "
            f"(searched: |Re omega| <= {1.6 * top:.6g} rad/s); their neighbourhoods are "
            "searched if the root count says a root is missing"
        )
    return roots, found, over, shares


def _double_roots(target, spin, roots, region, solver, notes) -> int:
    """How many of the roots the count misses are the multiplicity of double roots.

    An exceptional point (two modes coincide: a double root, as where a support's
    cross-coupling makes its stiffness eigenvalues equal) counts twice but is one
    root: count each root alone, and say so.
    """
    low, high = region
    inside = roots[_inside(roots, low, high)]
    multiplicity = _multiplicities(target, spin, inside, solver)
    repeated = multiplicity > 1
    if not repeated.any():
        return 0
    listed = ", ".join(
        f"{w.real:.6g}{w.imag:+.4g}j rad/s (multiplicity {m})"
        for w, m in zip(inside[repeated], multiplicity[repeated], strict=True)
        if w.real >= 0
    )
    notes.append(
        f"whirl at {spin:.6g} rad/s: double root(s) {listed}: two modes coincide "
        "there (an exceptional point); each is listed once and counts "
        "with its multiplicity"
    )
    return int((multiplicity[repeated] - 1).sum())


def _checked_roots(lay, target, spin, roots, found, over, shares, count, solver, notes):
    """Count the roots by the argument principle; search for those the seeds missed.

    Returns the (completed) roots' classification, the lowest ``count`` of each
    direction and their shares, and the count ``(found, counted)``.
    """
    sets, shares = _lowest(found, shares, count)
    counted, missing, region = _count(target, spin, roots, sets, solver)
    if missing > 0:
        # A root the seeds missed: search the rectangle's parts whose count exceeds
        # the roots known there, until the count closes.
        extra = _recover(lay, target, spin, roots, region, solver)
        if extra.size:
            notes.append(
                f"whirl at {spin:.6g} rad/s: {extra.size} root(s) that no finite-element "
                "seed led to were found by searching where the argument principle counted "
                "them"
            )
            roots, found, over, shares = _directions_of(
                lay, spin, _distinct(np.concatenate([roots, extra])), target
            )
            sets, shares = _lowest(found, shares, count)
            counted, missing, region = _count(target, spin, roots, sets, solver)
    if missing > 0:
        missing -= _double_roots(target, spin, roots, region, solver, notes)
    if missing != 0:
        low, high = region
        notes.append(
            f"whirl at {spin:.6g} rad/s: {counted[0]} roots found where the argument "
            f"principle counts {counted[1]} in |Re omega| < {high.real:.6g}, "
            f"0 <= Im omega < {high.imag:.6g} rad/s: a root may be missing"
        )
    return over, sets, shares, counted


def _result_notes(rotor: Rotor, spin: float, sets: dict, count: int) -> list[str]:
    """Notes on the roots reported: the bearings' tables they leave, too few, unstable."""
    forward, backward = sets["forward"], sets["backward"]
    mixed, planar = sets["mixed"], sets["planar"]
    reported = np.concatenate([forward, backward, mixed, planar])
    notes = list(uncovered_notes(rotor.bearings, spin, reported, f"whirl at {spin:.6g} rad/s"))
    if forward.size + planar.size < count or backward.size + planar.size < count:
        notes.append(
            f"whirl at {spin:.6g} rad/s: found {forward.size} forward and {backward.size} "
            f"backward roots, fewer than the {count} asked for"
        )
    unstable = [
        (name, w)
        for name, ws in (
            ("forward", forward),
            ("backward", backward),
            ("mixed", mixed),
            ("planar", planar),
        )
        for w in ws
        if w.imag < -UNSTABLE * abs(w)
    ]
    for name, w in unstable:
        notes.append(
            f"whirl at {spin:.6g} rad/s: the {name} mode at {abs(w.real):.6g} rad/s is "
            f"UNSTABLE (log decrement {2 * np.pi * w.imag / abs(w.real):.4g} < 0): its "
            "vibration grows"
        )
    return notes


@single_blas_thread
def whirl_frequencies(
    rotor: Rotor,
    spin: float,
    *,
    count: int = 4,
    solver: SolverName = "assembled",
    check: bool = True,
    delta: Delta | None = None,
) -> Whirl:
    """The lowest free whirl roots at one spin speed, forward and backward.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    spin : float
        Spin speed ``Omega``, rad/s.
    count : int
        Number of forward and of backward roots wanted.
    solver : {"assembled", "chain"}
        Which solver evaluates ``Delta``.
    check : bool
        Count the roots by the argument principle (a few hundred more evaluations).
    delta : Delta, optional
        ``rotor``'s prepared characteristic function
        (:func:`rotorbeam.solvers.delta.prepare_delta`), if the caller has it (a
        Campbell diagram builds one for all its speeds).

    Returns
    -------
    Whirl
    """
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 1:
        raise RotorbeamError(f"count = {plain(count)!r}: must be an integer >= 1")
    spin = float(spin)
    if not np.isfinite(spin) or spin < 0:
        raise RotorbeamError(f"spin = {spin!r}: must be a finite spin speed >= 0 rad/s")
    notes: list[str] = []
    # Delta prepared once for the search and the count (or the caller's).
    target = prepared(layout(rotor) if delta is None else delta, solver)
    lay = target.layout

    coarse, rough, top = _rough_roots(lay, rotor.length, spin, count)
    roots, found, over, shares = _seeded_roots(
        target, lay, spin, top, coarse, rough, count, solver, notes
    )
    counted: tuple[int | None, int | None] = (None, None)
    if check and roots.size:
        over, sets, shares, counted = _checked_roots(
            lay, target, spin, roots, found, over, shares, count, solver, notes
        )
    else:
        sets, shares = _lowest(found, shares, count)
    notes += _result_notes(rotor, spin, sets, count)
    forward, backward = sets["forward"], sets["backward"]
    mixed, planar = sets["mixed"], sets["planar"]
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return Whirl(
        speed=spin,
        forward=WhirlSet(forward, shares["forward"]),
        backward=WhirlSet(backward, shares["backward"]),
        overdamped_decay_rate=-over.imag,
        root_count=RootCount(*counted),
        warnings=tuple(notes),
        mixed=WhirlSet(mixed, shares["mixed"]),
        planar=WhirlSet(planar, shares["planar"]),
    )


_DIRECTIONS = ("forward", "backward", "mixed", "planar")


def _directions_of(lay: Layout, spin: float, roots: np.ndarray, delta: Delta | None = None):
    """All roots (for the count), the roots of each direction, the overdamped ones and
    the forward energy shares (None for isotropic supports); ``delta``: the rotor's
    prepared characteristic function, for the mode shapes' compiled path."""
    if lay.isotropic:
        forward, backward, over = split_whirl(roots)
        empty = np.zeros(0, dtype=complex)
        found = {"forward": forward, "backward": backward, "mixed": empty, "planar": empty}
        return roots, found, over, dict.fromkeys(_DIRECTIONS)
    return _classify(lay, spin, roots, delta)


def _enough(found: dict, count: int) -> bool:
    return min(found["forward"].size, found["backward"].size) + found["planar"].size >= count


def _lowest(found: dict, shares: dict, count: int):
    """The lowest ``count`` of each direction, planar modes counting for both (each
    side's candidates are its own modes and the planar ones); mixed modes are kept up
    to the highest root reported."""
    sets, shares = dict(found), dict(shares)
    keep_planar = np.zeros(sets["planar"].size, dtype=bool)
    for name in ("forward", "backward"):
        own, planar = np.abs(sets[name].real), np.abs(sets["planar"].real)
        candidates = np.concatenate([own, planar])
        chosen = np.argsort(candidates, kind="stable")[:count]
        mine = np.sort(chosen[chosen < own.size])
        keep_planar[chosen[chosen >= own.size] - own.size] = True
        sets[name] = sets[name][mine]
        if shares[name] is not None:
            shares[name] = shares[name][mine]
    sets["planar"] = sets["planar"][keep_planar]
    if shares["planar"] is not None:
        shares["planar"] = shares["planar"][keep_planar]
    reported = np.concatenate([sets[n] for n in ("forward", "backward", "planar")])
    reach = np.abs(reported.real).max(initial=0.0)
    keep = np.abs(sets["mixed"].real) <= reach * (1 + 1e-9)
    sets["mixed"] = sets["mixed"][keep]
    if shares["mixed"] is not None:
        shares["mixed"] = shares["mixed"][keep]
    return sets, shares


def _count(target, spin: float, roots: np.ndarray, sets: dict, solver: SolverName):
    """The argument principle's count in a rectangle just past the highest root reported
    (``target``: the layout or its prepared ``Delta``).

    Returns ``(found, counted)``, ``counted - found`` (NaN-free: unresolved counts as a
    mismatch of 1) and the rectangle's corners.
    """
    # (For anisotropic supports ``roots`` holds both roots of every mirror pair.)
    # A rectangle reaching a little past the highest root reported, its top edge at a
    # damping ratio of about 0.7, its bottom edge just below the real axis.
    reported = np.concatenate([sets[name] for name in _DIRECTIONS])
    reach = max(np.abs(reported.real).max(initial=0.0), 1e-6)
    beyond = np.sort(np.abs(roots.real[np.abs(roots.real) > reach * (1 + 1e-9)]))
    edge = 0.5 * (reach + beyond[0]) if beyond.size else 1.05 * reach
    edge = min(edge, 1.05 * reach)
    low, high = complex(-edge, -1e-3 * edge), complex(edge, edge)
    inside = _inside(roots, low, high)
    number, resolved = _winding(target, spin, roots, low, high, solver)
    found = int(inside.sum())
    missing = number - found if resolved else max(1, number - found)
    return (found, number), missing, (low, high)


def _multiplicities(target, spin, roots: np.ndarray, solver) -> np.ndarray:
    """How many zeros of ``Delta`` each root is (the argument principle on a small
    square around it, a tenth of the distance to its nearest neighbour at most)."""
    out = np.ones(roots.size, dtype=int)
    for k, w in enumerate(roots):
        others = np.delete(roots, k)
        near = np.abs(others - w).min(initial=np.inf)
        half = min(1e-4 * max(abs(w), 1.0), 0.1 * near)
        corner = complex(half, half)
        number, resolved = winding_number(
            _log_delta(target, spin, solver), (w - corner, w + corner), known=roots[k : k + 1]
        )
        if resolved and number > 1:
            out[k] = number
    return out


def _inside(roots: np.ndarray, low: complex, high: complex) -> np.ndarray:
    return (
        (roots.real > low.real)
        & (roots.real < high.real)
        & (roots.imag > low.imag)
        & (roots.imag < high.imag)
    )


def _winding(target, spin, roots, low, high, solver) -> tuple[int, bool]:
    """The argument principle on a rectangle (:func:`rotorbeam.analysis.roots.winding_number`).

    The roots found are divided out of ``Delta`` for the sampling (they add exactly
    one each to the count, whether or not they are zeros): the sides then need no
    dense samples next to the lightly damped roots, while a zero the search missed
    is still a zero of what is sampled, found by the same tests.
    """
    return winding_number(_log_delta(target, spin, solver), (low, high), known=roots)


#: Deepest halving of the counting rectangle when a root is searched for.
MAX_SPLITS = 12


def _recover(lay, target, spin, roots, region, solver) -> np.ndarray:
    """Roots inside ``region`` that ``roots`` lacks: halve the rectangle (along its
    longer side, cutting between known roots) while a part counts more zeros than it
    holds known roots, then start Newton's method from a grid of points in it
    (``target``: ``lay``'s prepared ``Delta``)."""
    found: list[complex] = []
    parts = [region]
    for _ in range(MAX_SPLITS):
        if not parts:
            break
        nxt = []
        for low, high in parts:
            known = np.concatenate([roots, np.array(found, dtype=complex)])
            number, _ = _winding(target, spin, known, low, high, solver)
            if number <= int(_inside(known, low, high).sum()):
                continue
            width, height = (high - low).real, (high - low).imag
            starts = (
                low.real
                + width * np.linspace(0.1, 0.9, 5)[:, None]
                + 1j * (low.imag + height * np.linspace(0.05, 0.6, 4)[None, :])
            ).ravel()
            new, ok = refine_whirl(target, spin, starts, solver=solver)
            inside = new[ok & _inside(new, low, high)]
            new_roots = [
                w
                for w in _distinct(inside)
                if np.all(np.abs(known - w) > SAME_ROOT * max(abs(w), 1.0))
            ]
            if new_roots:
                found += new_roots
                # (A mirror root belongs to the same motion: the exact Delta has it.)
                if not lay.isotropic:
                    found += [-np.conj(w) for w in new_roots if abs(w.real) > 0]
                continue
            # Halve along the longer side.
            if width >= height:
                middle = low.real + 0.5 * width
                nxt += [(low, complex(middle, high.imag)), (complex(middle, low.imag), high)]
            else:
                middle = low.imag + 0.5 * height
                nxt += [(low, complex(high.real, middle)), (complex(low.real, middle), high)]
        parts = nxt
    return _distinct(np.array(found, dtype=complex))


def _classify(lay: Layout, spin: float, roots: np.ndarray, delta: Delta | None = None):
    """Anisotropic supports: each mode once, classified by its orbits.

    The roots come in mirror pairs ``omega``, ``-conj(omega)`` (one motion); the one
    with ``Re omega > 0`` is classified, and a backward mode is reported as its
    mirror (``Re omega < 0``). Returns all roots (both of each pair, for the count),
    the roots of each direction (:data:`_DIRECTIONS`), the overdamped ones, and the
    forward energy shares.
    """

    over = roots.imag >= OVERDAMPED * np.abs(roots)
    positive = roots[(roots.real > 0) & ~over]
    negative = roots[(roots.real <= 0) & ~over]
    # Each mode once: the positive roots, and any negative root whose mirror was missed.
    mirrored = -np.conj(negative)
    missed = [w for w in mirrored if np.all(np.abs(positive - w) > SAME_ROOT * abs(w))]
    modes = np.concatenate([positive, np.array(missed, dtype=complex)])
    modes = modes[np.argsort(modes.real)]
    direction, share = mode_directions(lay, modes, np.full(modes.size, spin), delta=delta)
    every = np.concatenate([modes, -np.conj(modes), roots[over]])
    found, shares = {}, {}
    for name in _DIRECTIONS:
        pick = direction == name
        found[name], shares[name] = modes[pick], share[pick]
    order = np.argsort(modes[direction == "backward"].real)
    found["backward"] = -np.conj(found["backward"][order])
    shares["backward"] = shares["backward"][order]
    return every, found, roots[over], shares
