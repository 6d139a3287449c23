"""Critical speeds: where the whirl is synchronous with the spin (the paper's section 3.2).

Undamped (``method="undamped"``): the real roots of ``Delta(+-Omega, Omega)``, the
paper's ``|P| = 0`` (eq. 50), forward (``omega = +Omega``) and backward
(``omega = -Omega``). ``Delta`` is entire and real on these lines for an undamped
rotor, so every simple root is a sign change. To be sure that none is missed, a
finite-element model fine enough for the speed range gives seeds and, more
importantly, a count (Sylvester's law of inertia): the exact search must find as
many roots as the finite-element model has in the same interval, and searches
more finely around any seed it has not matched. Each root is then refined on
``Delta`` itself to full precision.

Damped rotors have no real roots. Three readings are offered:

* ``"damped"`` (the rigorous one): the spin speed ``Omega`` at which a damped whirl
  frequency has ``Re omega = +-Omega``: a root ``(Omega, eta)`` of
  ``Delta(+-Omega + j eta, Omega) = 0``, followed from the undamped root as the
  damping is switched on (on anisotropic supports also the crossings of the
  finite-element whirl branches with the 1X line, refined on ``Delta``:
  docs/theory.md section 9); the log decrement there is ``2 pi eta / Omega``;
* ``"peak"``: the resonance peaks of the unbalance response at a station (the
  paper's "RP" column);
* ``"min-delta"``: the minima of ``|Delta(+-Omega, Omega)|`` on the real speed axis
  (the paper's "Eq. (50)" column for damped bearings).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.anisotropic import (
    crossing_roots,
    mode_directions,
    seed_speeds,
    synchronous_roots,
)
from rotorbeam.analysis.campbell import campbell
from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.direction import listed_backward
from rotorbeam.analysis.peak_reading import peak_speeds
from rotorbeam.analysis.roots import zoom_maximum
from rotorbeam.analysis.search import (
    DIRECTIONS,
    SIGN,
    damping_homotopy,
    field_wavenumbers,
    gap_top,
    peak_windows,
    roots_until_counted,
    seed_grid,
    synchronous_newton,
    synchronous_values,
)
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, plain
from rotorbeam.fem import fe_model, synchronous_critical_speeds
from rotorbeam.fem.eigen import SPARSE_SYMMETRIC_DOF
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.results import RootCount
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing
from rotorbeam.solvers import SolverName
from rotorbeam.solvers.delta import Delta

__all__ = ["CriticalSpeeds", "Method", "critical_speeds", "damped_synchronous_roots"]

Method = Literal["auto", "undamped", "damped", "peak", "min-delta"]

#: Element length of the seeding finite-element model times each field's largest
#: wavenumber at the top of the range: about 1e-3 relative error on the roots
#: (measured on the paper's rotor with one length for the whole shaft: 1e-3 at 1.0,
#: 3e-4 at 0.5; with each field's own, at most 1.5e-3 on the example rotors' 8 + 8).
SEED_ELEMENT_WAVENUMBER = 1.0
#: Most elements of the seeding finite-element model (its eigen-solution stays within
#: seconds); beyond, the check is coarser and a note says so.
MAX_SEED_ELEMENTS = 600

#: Elements per field of the coarse models that place the end of the search (the
#: first that has ``count`` critical speeds of each direction is used).
ROUGH_ELEMENTS = (1, 4, 16)
#: The coarse models' elements are at most the shaft's length over this (times the
#: elements per field of :data:`ROUGH_ELEMENTS`) for four roots of each direction,
#: over ``(count / 4) ** ROUGH_GROWTH`` times this for more: fine enough, on every
#: example rotor, to serve as the seeding model too (the count-th root's wavenumber,
#: and with it :func:`seed_element_length`'s bound, grows about so: 2.3 times from
#: 4 to 8 roots on the paper rotor), so that no second model is built.
ROUGH_DIVISIONS = 20
ROUGH_GROWTH = 1.25


def _direction_name(name: str) -> str:
    """``name`` if it is ``"forward"`` or ``"backward"``, else a clear error."""
    if name not in ("forward", "backward"):
        raise RotorbeamError(
            f"critical speeds: direction {plain(name)!r} is not one of 'forward', 'backward'"
        )
    return name


@dataclass(frozen=True, repr=False)
class CriticalSpeeds(Tabular):
    """Critical speeds of a rotor, forward and backward.

    Attributes
    ----------
    forward, backward : ndarray
        Critical speeds, rad/s, ascending (``NaN`` only for a ``"peak"`` reading
        whose mode shows no peak at the chosen station; a warning says so).
    forward_log_dec, backward_log_dec : ndarray or None
        Logarithmic decrements of the damped critical speeds (``method="damped"``).
    method : str
        The reading used: ``"undamped"``, ``"damped"``, ``"peak"`` or ``"min-delta"``.
    shaft_gyroscopic : bool
        Whether the shaft's gyroscopic moment was included.
    root_count : dict of str to RootCount
        For each direction (``"all"`` for anisotropic supports), ``(found,
        expected)``: roots found by the exact search and the finite-element count
        for the same interval.
    warnings : tuple of str
        Anything that needs the user's attention, in plain words.
    """

    forward: np.ndarray
    backward: np.ndarray
    forward_log_dec: np.ndarray | None
    backward_log_dec: np.ndarray | None
    method: str
    shaft_gyroscopic: bool
    root_count: dict
    warnings: tuple[str, ...] = ()

    def direction(self, name: str) -> np.ndarray:
        """The critical speeds of one direction, ``"forward"`` or ``"backward"``.

        Raises
        ------
        RotorbeamError
            For another name.
        """
        return self.forward if _direction_name(name) == "forward" else self.backward

    def log_dec(self, name: str) -> np.ndarray | None:
        """The log decrements of one direction (None unless damped); another name
        than ``"forward"`` or ``"backward"`` raises :class:`RotorbeamError`."""
        if _direction_name(name) == "forward":
            return self.forward_log_dec
        return self.backward_log_dec

    def _data(self) -> DataSpec:
        names = ("forward", "backward")
        sizes = np.array([self.forward.size, self.backward.size])
        size = int(sizes.max())
        keep = np.arange(size)[None, :] < sizes[:, None]

        def padded(rows) -> np.ndarray:
            out = np.full((2, size), np.nan)
            for k, row in enumerate(rows):
                out[k, : row.size] = row
            return out

        both = ("direction", "mode")
        data = {
            "critical_speed": Variable(
                both, padded([self.forward, self.backward]), "rad/s", "critical speed"
            )
        }
        if self.forward_log_dec is not None:
            data["log_dec"] = Variable(
                both,
                padded([self.forward_log_dec, self.backward_log_dec]),
                "1",
                "logarithmic decrement",
            )
        gyro = "included" if self.shaft_gyroscopic else "neglected"
        return DataSpec(
            title=f"critical speeds ({self.method}; shaft gyroscopic moment {gyro})",
            dims=both,
            coords={
                "direction": Variable(("direction",), np.array(names), "", "whirl direction"),
                "mode": Variable(("mode",), np.arange(1, size + 1), "1", "mode number"),
            },
            data=data,
            attrs={
                "method": self.method,
                "shaft_gyroscopic": self.shaft_gyroscopic,
                **{f"roots_found_{d}": count.found for d, count in self.root_count.items()},
                **{f"roots_expected_{d}": count.expected for d, count in self.root_count.items()},
            },
            headline=(
                f"forward {listing(self.forward, 'rad/s')}; "
                f"backward {listing(self.backward, 'rad/s')}"
            ),
            keep=keep,
        )


def _seeds(rotor: Rotor, lay: Layout, count: int | None, max_speed: float | None, notes: list[str]):
    """Finite-element seeds and the end of the search interval for each direction.

    The end lies in a gap of the finite-element spectrum, so that its count of
    roots below the end cannot be upset by a root that sits on the end. ``lay`` is
    ``rotor``'s layout (built once by the caller, shared by every model built here).
    """

    tops: dict[str, float] = {}
    rough = None
    if max_speed is not None:
        tops = dict.fromkeys(DIRECTIONS, float(max_speed))
    else:
        if count is None:  # (a guard: _checked gives a count when max_speed is None)
            raise RotorbeamError("critical speeds: give count or max_speed")
        # Only where the count-th critical speed lies is needed here, to within the
        # 30 % margin below: a coarse model places it well enough (one element a field
        # puts the paper rotor's 8th 0.8 % high). The seeds and the count come from
        # a model refined for the whole interval; elements of at most a twentieth of
        # the shaft (in its thinnest fields, longer in the thicker ones) make the rough
        # model that one already for the paper rotor's four critical speeds of each
        # direction (38 unknowns), and of a 48th for its eight (82 unknowns), so that
        # no second model is built.
        divisions = ROUGH_DIVISIONS * max(1.0, count / 4) ** ROUGH_GROWTH
        for elements in ROUGH_ELEMENTS:
            rough = fe_model(
                lay,
                elements_per_field=elements if len(rotor.segments) < 30 else 1,
                max_element_length=rough_element_lengths(
                    lay, rotor.length / (divisions * elements)
                ),
            )
            found = {
                d: synchronous_critical_speeds(rough, direction=d, count=count) for d in DIRECTIONS
            }
            if all(found[d].size >= count for d in DIRECTIONS):
                break
        for d in DIRECTIONS:
            if found[d].size == 0:
                raise RotorbeamError(f"the rotor has no {d} critical speed")
            if found[d].size < count:
                # Forward synchronous whirl can have finitely many critical speeds (a
                # Rayleigh shaft's stop at k = sqrt(S / I), disks with J_p > J_d have
                # no conical one): search past the last the FE model has, report them.
                notes.append(
                    f"{d} critical speeds: the rotor has only {found[d].size} (a fine "
                    f"finite-element model finds no more); {count} were asked for"
                )
            tops[d] = 1.3 * found[d][min(count, found[d].size) - 1]
    reach = 1.5 * max(tops.values())
    longest, capped = seed_element_length(lay, rotor.length, reach)
    if capped:
        notes.append(
            f"critical speeds: the finite-element check is limited to {MAX_SEED_ELEMENTS} "
            f"elements, too coarse for roots up to {reach:.6g} rad/s: the highest critical "
            "speeds found are less certain (ask for fewer, or give max_speed)"
        )
    if rough is not None and _fine_enough(rough, longest) and rough.n_dof <= SPARSE_SYMMETRIC_DOF:
        seeds = found  # fine enough for the seeds, and solved in full (a dense eigh)
    else:
        model = fe_model(lay, elements_per_field=2, max_element_length=longest)
        seeds = {
            d: synchronous_critical_speeds(model, direction=d, up_to=reach) for d in DIRECTIONS
        }
    for d in DIRECTIONS:
        tops[d] = gap_top(seeds[d], tops[d], count)
    return tops, seeds


def seed_element_length(lay: Layout, length: float, reach: float) -> tuple[np.ndarray, bool]:
    """Longest element of each field of the seeding finite-element model for roots up
    to ``reach``, m, shape (n,).

    ``SEED_ELEMENT_WAVENUMBER`` over the field's largest wavenumber at ``reach`` (each
    field meshed for its own waves: a thick field's are longer), but never more than
    ``MAX_SEED_ELEMENTS`` elements on the shaft: a root far up the spectrum (an
    Euler-Bernoulli shaft with its gyroscopic moment has forward critical speeds at
    millions of rad/s) would need a model whose eigen-solution takes minutes, so the
    cost is bounded instead (every element lengthened by the same factor); ``True``
    says so (the caller warns). ``length`` is the shaft's, m.
    """
    longest = SEED_ELEMENT_WAVENUMBER / np.maximum(field_wavenumbers(lay, reach), 1e-12)
    elements = float(np.sum(lay.length / longest))
    if elements > MAX_SEED_ELEMENTS:
        return longest * (elements / MAX_SEED_ELEMENTS), True
    return longest, False


def rough_element_lengths(lay: Layout, shortest: float) -> np.ndarray:
    """Element lengths of each field, m, ``shortest`` in the field of the largest
    wavenumber and longer in the others in proportion: the wavenumbers taken where that
    field's is ``1 / shortest`` (found from its Euler-Bernoulli wavenumber
    ``(rho S omega^2 / EI)^(1/4)``), the seeding bound's shape
    (:func:`seed_element_length`) at the frequency this mesh resolves."""
    target = 1.0 / shortest
    omega = np.min(target**2 * np.sqrt(lay.bending_stiffness / (lay.rho * lay.area)))
    k = np.maximum(field_wavenumbers(lay, float(omega)), 1e-12)
    return shortest * k.max() / k


def _fine_enough(model, longest: np.ndarray) -> bool:
    """Whether every field of ``model`` has elements no longer than ``longest`` (m, one
    a field)."""
    return bool(np.all(model.field_element_length <= longest * (1.0 + 1e-12)))


def _undamped_roots(
    rotor: Rotor,
    *,
    count: int | None,
    max_speed: float | None,
    solver: SolverName,
    lay: Layout | Delta | None = None,
) -> tuple[dict[str, np.ndarray], dict[str, tuple[int, int]], list[str]]:
    """Undamped critical speeds of both directions, checked against the FE count
    (``lay``: the rotor's layout or its prepared ``Delta``, if the caller has it)."""
    notes: list[str] = []
    undamped = prepared(layout(rotor) if lay is None else lay, solver).with_nonconservative(0.0)
    f = synchronous_values(undamped, solver)
    stations = undamped.layout
    tops, seeds = _seeds(rotor, stations, count, max_speed, notes)
    inside: dict[str, np.ndarray] = {d: seeds[d][seeds[d] <= tops[d]] for d in DIRECTIONS}
    grids: dict[str, np.ndarray] = {d: seed_grid(tops[d], inside[d]) for d in DIRECTIONS}
    # Roots missing against the finite-element count: searched densely near the
    # seeds that no root is close to.
    roots = roots_until_counted(f, grids, SIGN, inside, tops)
    checked: dict[str, tuple[int, int]] = {}
    for d in DIRECTIONS:
        if roots[d].size != inside[d].size:
            notes.append(
                f"{d} critical speeds: the exact search found {roots[d].size} roots below "
                f"{tops[d]:.6g} rad/s where the finite-element check counts "
                f"{inside[d].size}; close or double roots may be merged or missed"
            )
        checked[d] = (int(roots[d].size), int(inside[d].size))
        if max_speed is not None:
            roots[d] = roots[d][roots[d] <= max_speed]
        elif count is None:  # (a guard: _checked gives a count when max_speed is None)
            raise RotorbeamError("critical speeds: give count or max_speed")
        else:
            roots[d] = roots[d][:count]
            said = any(
                note.startswith(f"{d} critical speeds: the rotor has only") for note in notes
            )
            if roots[d].size < count and not said:
                # (The rough model's count says so first, when it sees the end of the
                # spectrum; the search's own result always does.)
                notes.append(
                    f"{d} critical speeds: the rotor has only {roots[d].size} below "
                    f"{tops[d]:.6g} rad/s, the end of the search; {count} were asked for"
                )
    return roots, checked, notes


def damped_synchronous_roots(
    rotor: Rotor,
    undamped_roots: dict[str, np.ndarray],
    *,
    solver: SolverName = "assembled",
    tolerance: float = 1e-12,
    lay: Layout | Delta | None = None,
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Damped critical speeds: ``(Omega, eta)`` with ``Delta(+-Omega + j eta, Omega) = 0``.

    Newton's method from the undamped roots of both directions at once. Lightly
    damped roots move little when the damping is switched on, so the full damping
    is tried first; where that fails, or moves a root far, the damping is switched
    on gradually (from zero, halving the step where Newton's method struggles).

    Parameters
    ----------
    rotor : Rotor
        The damped rotor.
    undamped_roots : dict
        ``{"forward": speeds, "backward": speeds}``, rad/s, of the undamped rotor.
    lay : Layout or Delta, optional
        ``rotor``'s layout or its prepared ``Delta``, if the caller has it (else it is
        built here).

    Returns
    -------
    dict
        For each direction ``(speed, eta, converged)``: ``Omega`` (rad/s), ``Im omega``
        (rad/s, the whirl's decay rate) and whether Newton's method converged.
    """
    names = [d for d in DIRECTIONS if d in undamped_roots]
    start = np.concatenate([np.asarray(undamped_roots[d], dtype=float) for d in names])
    signs = np.concatenate([np.full(len(undamped_roots[d]), SIGN[d]) for d in names])
    speed, eta = start.copy(), np.zeros_like(start)
    converged = np.ones(start.shape, dtype=bool)
    if start.size and rotor.nonconservative:
        # (Prepared once for the first Newton and the homotopy.)
        full = prepared(layout(rotor) if lay is None else lay, solver)
        speed, eta, converged = synchronous_newton(
            full, signs, start, eta, solver=solver, tolerance=tolerance
        )
        light = converged & (np.abs(speed - start) < 0.05 * start) & (np.abs(eta) < 0.3 * speed)
        # Two starts that reached the same root: at least one of them jumped.
        same = np.abs(speed[:, None] - speed[None, :]) < 1e-8 * speed[:, None]
        same &= signs[:, None] == signs[None, :]
        light &= same.sum(axis=1) == 1
        if not light.all():
            redo = ~light
            speed[redo], eta[redo], converged[redo] = damping_homotopy(
                full,
                signs[redo],
                start[redo],
                solver=solver,
                tolerance=tolerance,
                # The others where they are: damped if found, else undamped.
                neighbours=(signs, np.where(light, speed, start), np.flatnonzero(redo)),
            )
    out: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    offset = 0
    for d in names:
        size = len(undamped_roots[d])
        part = slice(offset, offset + size)
        out[d] = (speed[part], eta[part], converged[part])
        offset += size
    return out


def _peaks(rotor, direction, centres, widths, at, solver):
    # The one peak reader of rotorbeam (rotorbeam.analysis.peak_reading).

    return peak_speeds(rotor, centres, widths, at=at, direction=direction, solver=solver)


def _min_delta(rotor, direction, centres, widths, solver):
    target = prepared(layout(rotor), solver)
    sign = SIGN[direction]

    def closeness(speeds):
        return -characteristic(target, sign * speeds, speeds, solver=solver).log_abs

    return zoom_maximum(closeness, np.maximum(centres - widths, 1e-3 * centres), centres + widths)


@single_blas_thread
def critical_speeds(
    rotor: Rotor,
    *,
    count: int | None = None,
    max_speed: float | None = None,
    method: Method = "auto",
    at: float | None = None,
    solver: SolverName = "assembled",
) -> CriticalSpeeds:
    """Forward and backward critical speeds.

    Parameters
    ----------
    rotor : Rotor
        The rotor (use ``rotor.with_options(shaft_gyroscopic=False)`` to neglect the
        shaft's gyroscopic moment, as in the paper's tables).
    count : int, optional
        How many of each direction, the lowest first (default 4 when ``max_speed``
        is not given).
    max_speed : float, optional
        Find all critical speeds up to this spin speed, rad/s, instead of ``count``.
    method : {"auto", "undamped", "damped", "peak", "min-delta"}
        Reading (see the module docstring); ``"auto"`` is ``"damped"`` for a rotor
        with damped bearings and ``"undamped"`` otherwise.
    at : float, optional
        Position of the response for ``method="peak"``, m (default: the first disk).
    solver : {"assembled", "chain"}
        Which solver evaluates ``Delta`` and the response.

    Returns
    -------
    CriticalSpeeds
    """
    count, method = _checked(rotor, count, max_speed, method)
    if not rotor.isotropic:
        return _anisotropic_critical_speeds(rotor, count, max_speed, method, solver)
    if at is None:
        at = rotor.disks[0].x if rotor.disks else rotor.bearings[0].x
    # For a damped rotor searched up to max_speed, search the undamped rotor a little
    # higher: damping moves critical speeds.
    top = None if max_speed is None else max_speed * (1.2 if rotor.nonconservative else 1.0)
    # The rotor's Delta prepared once; the undamped rotor's is derived from it.
    lay = prepared(layout(rotor), solver)
    undamped, checked, notes = _undamped_roots(
        rotor, count=count, max_speed=top, solver=solver, lay=lay
    )
    undamped_only = method == "undamped" or not rotor.nonconservative
    damped = (
        {} if undamped_only else damped_synchronous_roots(rotor, undamped, solver=solver, lay=lay)
    )
    speeds: dict[str, np.ndarray] = {}
    log_decs: dict[str, np.ndarray | None] = {}
    for direction in DIRECTIONS:
        if undamped_only:
            result, log_dec = undamped[direction], None
        else:
            speed, eta = _followed(direction, undamped[direction], damped[direction], notes)
            result, log_dec = _read(rotor, direction, speed, eta, method, at, solver, notes)
        if max_speed is not None:
            keep = ~(result > max_speed)
            result = result[keep]
            log_dec = None if log_dec is None else log_dec[keep]
        speeds[direction], log_decs[direction] = result, log_dec
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=2)
    return CriticalSpeeds(
        forward=speeds["forward"],
        backward=speeds["backward"],
        forward_log_dec=log_decs["forward"],
        backward_log_dec=log_decs["backward"],
        method=method,
        shaft_gyroscopic=rotor.shaft_gyroscopic,
        root_count={d: RootCount(*pair) for d, pair in checked.items()},
        warnings=tuple(notes),
    )


METHODS = ("auto", "undamped", "damped", "peak", "min-delta")


def _checked(rotor: Rotor, count, max_speed, method) -> tuple[int | None, Method]:
    """``count`` (4 by default without ``max_speed``) and the reading (``"auto"``
    resolved), or a clear error on a bad option."""
    if count is not None and max_speed is not None:
        raise RotorbeamError("give either count or max_speed, not both")
    if max_speed is None:
        count = 4 if count is None else count
        if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 1:
            raise RotorbeamError(f"count = {plain(count)!r}: must be an integer >= 1")
    elif not (np.isfinite(max_speed) and max_speed > 0):
        raise RotorbeamError(f"max_speed = {plain(max_speed)!r}: must be a positive speed in rad/s")
    if method not in METHODS:
        raise RotorbeamError(f"method = {method!r}: must be one of {', '.join(map(repr, METHODS))}")
    if method == "auto":
        method = "damped" if rotor.nonconservative else "undamped"
    return count, method


def _followed(direction: str, roots: np.ndarray, damped, notes: list[str]):
    """The damped roots ``(speed, eta)`` of one direction that could be followed from
    the undamped ``roots`` (the others said in ``notes``)."""
    speed, eta, ok = damped
    if not ok.all():
        notes.append(
            f"{direction} damped critical speeds: the roots that start from the "
            f"undamped critical speeds {', '.join(f'{v:.6g}' for v in roots[~ok])} "
            "rad/s could not be followed as the damping is switched on (they meet another "
            "root and leave the synchronous line, or are overdamped): left out"
        )
    return speed[ok], eta[ok]


def _read(rotor, direction, speed, eta, method, at, solver, notes):
    """One direction's critical speeds in the reading ``method`` from its damped roots
    ``(speed, eta)``: ``(speeds, log decrements or None)``, sorted by damped root."""
    order = np.argsort(speed)
    log_dec = 2 * np.pi * eta / speed
    if method == "damped":
        return speed[order], log_dec[order]
    widths = peak_windows(speed, log_dec)
    if method == "min-delta":
        return _min_delta(rotor, direction, speed, widths, solver)[0][order], None
    result, interior = _peaks(rotor, direction, speed, widths, at, solver)
    if not interior.all():
        near = ", ".join(f"{s:.6g}" for s in speed[~interior])
        notes.append(
            f"{direction} resonance peaks: no peak of the response at x = {at:g} m near "
            f"{near} rad/s (the mode has a node there, or is too damped): reported as NaN"
        )
        result = np.where(interior, result, np.nan)
    return result[order], None


def _anisotropic_critical_speeds(rotor, count, max_speed, method, solver) -> CriticalSpeeds:
    """Critical speeds on anisotropic supports (see :mod:`rotorbeam.analysis.anisotropic`)."""

    if method in ("peak", "min-delta"):
        raise RotorbeamError(
            f"method = {method!r} is not available for anisotropic supports yet: use "
            "'damped' (roots of the doubled characteristic function) or 'undamped'"
        )
    notes: list[str] = []
    undamped = rotor.scaled_nonconservative(0.0)
    lay_undamped = layout(undamped)
    every = seed_speeds(undamped, None)  # the finite-element model's, once
    if max_speed is not None:
        top = float(max_speed) * (1.2 if rotor.nonconservative else 1.0)
    else:
        rough = every[: 2 * count + 2]
        top = 1.3 * float(rough[min(2 * count, rough.size) - 1]) if rough.size else 1e3
    # The modes split between the directions only once classified: the search grows
    # once (to 1.6 times) if a direction is short, no further: backward critical
    # speeds can be few or absent on fluid-film bearings (a note then says so).
    for _ in range(2):
        seeds = every[every <= 1.5 * top]
        # End the search in a gap of the seeds, so that the count is unambiguous.
        top = gap_top(seeds, top)
        roots = synchronous_roots(undamped, top, seeds, solver=solver)
        directions, share = mode_directions(lay_undamped, roots, roots)
        backward = listed_backward(directions, share)
        if max_speed is not None or min(np.sum(~backward), np.sum(backward)) >= count:
            break
        top *= 1.6
    expected = int(np.sum(seeds <= top))
    checked = {"all": (int(roots.size), expected)}
    if roots.size != expected:
        notes.append(
            f"critical speeds: the exact search found {roots.size} synchronous roots below "
            f"{top:.6g} rad/s where the finite-element check counts {expected}; close or "
            "double roots may be merged or missed"
        )
    speed, log_dec = roots, None
    if method == "damped" and rotor.nonconservative:
        speed, eta = _damped_anisotropic(rotor, roots, top, solver, notes)
        log_dec = 2 * np.pi * eta / speed
        directions, share = mode_directions(layout(rotor), speed + 1j * eta, speed)
        backward = listed_backward(directions, share)
    planar = speed[directions == "planar"]
    if planar.size:
        notes.append(
            "critical speed(s) "
            + ", ".join(f"{v:.6g}" for v in planar)
            + " rad/s: planar modes (straight-line orbits, the forward and backward "
            "components equal): listed as forward, since the unbalance excites them"
        )
    for value, direction, part in zip(speed, directions, share, strict=True):
        if direction == "mixed":
            notes.append(
                f"the critical speed at {value:.6g} rad/s is a mixed mode (its orbits change "
                f"direction along the shaft; {100 * part:.0f} % of its kinetic energy whirls "
                "forward): listed with the direction that dominates"
            )
    out: dict[str, np.ndarray] = {}
    decs: dict[str, np.ndarray | None] = {}
    for name, mask in (("forward", ~backward), ("backward", backward)):
        order = np.argsort(speed[mask])
        values = speed[mask][order]
        dec = None if log_dec is None else log_dec[mask][order]
        keep = np.ones(values.size, dtype=bool)
        if max_speed is not None:
            keep = values <= max_speed
        else:
            keep[count:] = False
        out[name] = values[keep]
        decs[name] = None if dec is None else dec[keep]
        if max_speed is None and values.size < count:
            notes.append(
                f"{name} critical speeds: found {values.size} below {top:.6g} rad/s, fewer "
                f"than the {count} asked for"
            )
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=3)
    return CriticalSpeeds(
        forward=out["forward"],
        backward=out["backward"],
        forward_log_dec=decs["forward"],
        backward_log_dec=decs["backward"],
        method=method if rotor.nonconservative else "undamped",
        shaft_gyroscopic=rotor.shaft_gyroscopic,
        root_count={d: RootCount(*pair) for d, pair in checked.items()},
        warnings=tuple(notes),
    )


def _damped_anisotropic(
    rotor: Rotor, roots: np.ndarray, top: float, solver: SolverName, notes: list[str]
) -> tuple[np.ndarray, np.ndarray]:
    """Damped critical speeds on anisotropic supports: ``(Omega, eta)``, rad/s, sorted.

    Two independent sources, merged: Newton's method from each undamped critical
    speed ``roots`` with the full damping (lightly damped modes move little), and the
    crossings of the finite-element model's damped whirl branches with the 1X line
    (:func:`rotorbeam.analysis.anisotropic.crossing_seeds`), each refined on the
    exact ``Delta``. Only where the second is not available (pedestals, magnetic
    bearings) or one of its crossings cannot be refined are the undamped roots that
    Newton's method could not reach followed as the damping is switched on
    (:func:`damping_homotopy`) and the exact whirl branches' crossings taken from a
    Campbell diagram. ``notes`` gets what the reader should know.
    """
    full = prepared(layout(rotor), solver)
    signs = np.ones(roots.size)
    speed, eta, ok = synchronous_newton(
        full, signs, roots, np.zeros_like(roots), solver=solver, tolerance=1e-12
    )
    light = ok & (np.abs(speed - roots) < 0.05 * roots) & (np.abs(eta) < 0.3 * speed)
    same = np.abs(speed[:, None] - speed[None, :]) < 1e-8 * speed[:, None]
    light &= same.sum(axis=1) == 1
    found_speed, found_eta = speed[light], eta[light]
    crossings = None if light.all() else crossing_roots(rotor, full, top, solver)
    if crossings is not None and crossings[0].size:
        s_speed, s_eta, s_ok = crossings
        s_speed, s_eta = s_speed[s_ok], s_eta[s_ok]
        known = np.array([np.any(np.abs(found_speed - v) <= 1e-6 * v) for v in s_speed], dtype=bool)
        notes.append(
            "damped critical speeds: Newton's method from the undamped critical speeds "
            + ", ".join(f"{v:.6g}" for v in roots[~light])
            + " rad/s did not reach a nearby damped root (strong damping and cross-coupling); "
            f"the crossings of the finite-element whirl branches with the 1X line, refined on "
            f"the exact characteristic function, add {int(np.sum(~known))} (of {s_speed.size})"
        )
        found_speed = np.concatenate([found_speed, s_speed[~known]])
        found_eta = np.concatenate([found_eta, s_eta[~known]])
        if s_ok.all():
            return _sorted_once(found_speed, found_eta, notes)
    if light.all():
        return _sorted_once(found_speed, found_eta, notes)
    # The older path: follow the roots as the damping is switched on, and take the
    # exact whirl branches' crossings with the 1X line from a Campbell diagram.
    damped = damped_synchronous_roots(rotor, {"forward": roots}, solver=solver, lay=full)
    speed, eta, ok = damped["forward"]
    extra_speed, extra_eta = _crossing_roots(rotor, top, None, solver, full)
    speed = np.concatenate([found_speed, speed[ok], extra_speed])
    eta = np.concatenate([found_eta, eta[ok], extra_eta])
    notes.append(
        "damped critical speeds: the roots that start from the undamped critical "
        f"speeds {', '.join(f'{v:.6g}' for v in roots[~ok])} rad/s could not be "
        "followed as the damping and cross-coupling are switched on; the whirl "
        "branches' crossings with the 1X line were added"
    )
    return _sorted_once(speed, eta, notes)


def _sorted_once(speed: np.ndarray, eta: np.ndarray, notes: list[str]):
    """The roots sorted by speed, each once (two sources or two undamped roots may
    reach the same damped root: kept once)."""
    order = np.argsort(speed)
    speed, eta = speed[order], eta[order]
    same = np.concatenate([[False], np.diff(speed) <= 1e-6 * speed[1:]])
    return speed[~same], eta[~same]


def _crossing_roots(rotor, top: float, count: int | None, solver, delta):
    """Damped critical speeds as the crossings of the whirl branches with the 1X line
    (a Campbell diagram from 0 to ``top``): ``(speed, eta)`` arrays, rad/s (``delta``:
    the rotor's prepared ``Delta``, the homotopy's)."""

    branches = 2 * (count or 4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)  # reported by the caller
        diagram = campbell(
            rotor, np.linspace(0.0, top, 33), count=branches, solver=solver, delta=delta
        )
    speed = np.array([c.speed for c in diagram.crossings])
    eta = np.array([c.log_dec * c.speed / (2 * np.pi) for c in diagram.crossings])
    return speed, eta
