"""Harmonic loads at any station and any frequency: the forced solve behind FRFs.

The unbalance response (:mod:`rotorbeam.analysis.response`) drives the forward
whirl component alone, at ``omega = +Omega``, with forces on the shear rows. A
force that acts in one lateral direction, a moment, or a force at a frequency that
is not the spin speed drives both circular components of the motion
(docs/theory.md section 8)::

    w(x, t) = A(x) exp(j omega t) + conj(B(x)) exp(-j omega t)

``A`` obeys the field equations at ``(omega, +Omega)``, ``B`` at ``(omega, -Omega)``;
the supports' conjugate parts couple them. A load ``f(t) = F_A exp(j omega t) +
conj(F_B) exp(-j omega t)`` in the complex coordinate ``f = f_y + j f_z`` drives
``A`` with ``F_A`` and ``B`` with ``F_B``:

* a force in ``y`` with phasor ``c`` (``f_y = Re(c exp(j omega t))``):
  ``F_A = F_B = c / 2``;
* a force in ``z``: ``F_A = j c / 2``, ``F_B = -j c / 2``;
* a forward rotating force ``c exp(j omega t)``: ``F_A = c``, ``F_B = 0``;
* a backward rotating one ``c exp(-j omega t)``: ``F_A = 0``, ``F_B = conj(c)``;

and the displacement phasors are ``Y = A + B``, ``Z = -j (A - B)``
(:attr:`rotorbeam.results.ShaftResponse.y`). Moments work the same way in the
complex moment ``T = T_y + j T_z``, ``T_y`` acting in the ``x``-``y`` plane (it does
work on the slope ``dw_y/dx``), so that forces and displacements, moments and
slopes are pairs of the same reciprocity theorem.

In the station rule (:mod:`rotorbeam.station`) an external force ``F`` and moment
``T`` at a station enter as ``Q+ = Q- + ... - F`` and ``M+ = M- - ... - T`` (the same
sign as the disk's inertial force ``m omega^2 W`` and moment ``J_d omega^2 Psi``):
the right-hand side of the shear row is ``-alpha F l^2 / EI0`` and of the moment
row ``-T l / EI0`` in the solvers' dimensionless variables.

The system is the assembled solver's (:mod:`rotorbeam.solvers.assembled`: the
bounded bases and the station rows). Where numba runs, forces on isotropic supports
take the unbalance response's compiled loop (:func:`rotorbeam.solvers.compiled.
compiled_response`: ``B`` with the supports' mirror terms at ``-Omega``), and any other
case the compiled banded LU (:func:`rotorbeam.solvers.compiled.compiled_forced`);
without numba the system is solved dense and batched over the frequency points (one LU a
point for all load cases). Isotropic supports leave the two halves uncoupled: each
is then solved alone with four unknowns per field.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbeam._parallel import CACHE_FIELD_POINTS, over_points
from rotorbeam.curves import yz_phasors
from rotorbeam.errors import RotorbeamError, plain
from rotorbeam.field import basis_states, state_scale
from rotorbeam.layout import Layout
from rotorbeam.model import LENGTH_RANGE, POSITION_TOLERANCE, Rotor, Segment
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import compiled
from rotorbeam.solvers.assembled import doubled_field_solution
from rotorbeam.solvers.delta import backend_for, prepare_delta
from rotorbeam.station import END_ROWS, StationRule, doubled_station_rule
from rotorbeam.supports import TERM_NAMES

__all__ = [
    "HarmonicStates",
    "check_position",
    "harmonic_states",
    "split_at",
    "station_index",
]

#: Complex entries of the dense matrices built at once (about 64 MB).
DENSE_ENTRIES = 4_000_000


def check_position(rotor: Rotor, x: object, name: str) -> float:
    """``x`` (m) as a float if it lies on the shaft, else the error naming ``name``."""
    if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating):
        raise RotorbeamError(f"{name} = {plain(x)!r}: must be an axial position in m (a number)")
    value = float(x)
    length = rotor.length
    tolerance = POSITION_TOLERANCE * length
    if not (np.isfinite(value) and -tolerance <= value <= length + tolerance):
        raise RotorbeamError(
            f"{name} = {plain(x)!r}: is off the shaft, which runs from 0 to {length:g} m"
        )
    return min(max(value, 0.0), length)


def split_at(rotor: Rotor, positions: object) -> Rotor:
    """The same rotor with its segments split at ``positions`` (m), so that each is a
    station (a split segment changes nothing). A position within 1 um
    (``LENGTH_RANGE[0]``, the shortest segment) of a segment end is that end."""
    cuts = sorted({float(x) for x in np.atleast_1d(np.asarray(positions, dtype=float))})
    segments: list[Segment] = []
    start = 0.0
    for segment in rotor.segments:
        end = start + segment.length
        inside = [x for x in cuts if start + LENGTH_RANGE[0] <= x <= end - LENGTH_RANGE[0]]
        last = start
        for x in inside:
            segments.append(dataclasses.replace(segment, length=x - last))
            last = x
        segments.append(dataclasses.replace(segment, length=end - last) if inside else segment)
        start = end
    if len(segments) == len(rotor.segments):
        return rotor
    return dataclasses.replace(rotor, segments=tuple(segments))


def station_index(lay: Layout, x: float) -> int:
    """The station at ``x`` (m); ``x`` must be one (see :func:`split_at`)."""
    j = int(np.argmin(np.abs(lay.x - x)))
    tolerance = max(POSITION_TOLERANCE * (lay.x[-1] - lay.x[0]), LENGTH_RANGE[0])
    if abs(lay.x[j] - x) > tolerance * (1 + 1e-9):
        raise RotorbeamError(f"no station at x = {x!r} m (split the shaft there first)")
    return j


@dataclass(frozen=True, repr=False)
class HarmonicStates(Tabular):
    """States at the output positions for each load case, both whirl components.

    Attributes
    ----------
    forward, backward : ndarray of complex, shape (N, P, 4, K)
        ``[W, Psi, Q, M]`` of ``A`` and of ``B`` (SI) at the P positions, for the K
        load cases, at the N points.
    condition : ndarray, shape (N,)
        1-norm condition number of the system at each point (the larger of the two
        halves' where they are solved apart); ``inf`` where singular.
    """

    forward: np.ndarray
    backward: np.ndarray
    condition: np.ndarray

    @property
    def y(self) -> np.ndarray:
        """Phasors of the ``y`` components ``A + B`` (N, P, 4, K)."""
        return yz_phasors(self.forward, self.backward)[0]

    @property
    def z(self) -> np.ndarray:
        """Phasors of the ``z`` components ``-j (A - B)`` (N, P, 4, K)."""
        return yz_phasors(self.forward, self.backward)[1]

    def _data(self) -> DataSpec:
        grid = ("point", "position", "state", "case")
        n, p, _, k = self.forward.shape
        return DataSpec(
            title="harmonic states (forward and backward whirl components)",
            dims=grid,
            coords={
                "point": Variable(("point",), np.arange(1, n + 1), "1", "point number"),
                "position": Variable(("position",), np.arange(1, p + 1), "1", "output number"),
                "state": Variable(("state",), np.array(["W", "Psi", "Q", "M"]), "", "state"),
                "case": Variable(("case",), np.arange(1, k + 1), "1", "load case number"),
            },
            data={
                # One unit a state (m, rad, N, N m): the state coordinate names it.
                "forward": Variable(grid, self.forward, "SI", "A: W m, Psi rad, Q N, M N m"),
                "backward": Variable(grid, self.backward, "SI", "B: W m, Psi rad, Q N, M N m"),
                "condition": Variable(("point",), self.condition, "1", "condition number"),
            },
            headline=f"largest condition number {np.max(self.condition, initial=0.0):.3g}",
        )


def _locate(lay: Layout, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Field and local coordinate of positions on the shaft (snapped onto stations)."""
    tolerance = POSITION_TOLERANCE * (lay.x[-1] - lay.x[0])
    x = np.clip(np.asarray(x, dtype=float), lay.x[0], lay.x[-1])
    nearest = np.abs(x[:, None] - lay.x[None, :]).argmin(axis=1)
    x = np.where(np.abs(x - lay.x[nearest]) <= tolerance, lay.x[nearest], x)
    fields = lay.field_at(x, side=1)
    xi = np.clip((x - lay.x[fields]) / lay.length[fields], 0.0, 1.0)
    return fields, xi


def _system(rule, start, end):
    """Blocks of the assembled system (:mod:`rotorbeam.solvers.assembled`)."""
    n = start.shape[1]
    left = rule.left_end_rows() @ start[:, 0]
    right = rule.right_end_rows() @ end[:, -1]
    across = -rule.jump_times(end[:, : n - 1], slice(1, n))
    into = rule.right[:, 1:n, :, None] * start[:, 1:n]
    return left, across, into, right


def _block_diagonal(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The two halves' basis states as block-diagonal 8x8 matrices."""
    out = np.zeros(a.shape[:-2] + (8, 8), dtype=complex)
    out[..., :4, :4] = a
    out[..., 4:, 4:] = b
    return out


def _rows(rhs: np.ndarray, width: int) -> np.ndarray:
    """Right-hand sides per station (N, n + 1, w, K) in the system's row order (N, w n, K)."""
    ends = END_ROWS[width]
    n_points, stations = rhs.shape[:2]
    inner = rhs[:, 1 : stations - 1].reshape(n_points, -1, rhs.shape[-1])
    return np.concatenate([rhs[:, 0, ends], inner, rhs[:, -1, ends]], axis=1)


def _solve(rule, start, end, rhs) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (N, n, w, K) and condition numbers (N,) of one system.

    By the compiled banded LU where numba runs (its 1-norm condition estimate), else
    dense and batched: one LU a point solves the K load cases and :data:`PROBES` fixed
    random right-hand sides, whose solutions bound ``||A^-1||_1`` from below; times
    ``||A||_1`` that is the condition estimate (a component along the smallest
    singular vector is almost surely in a random vector: near a resonance the estimate
    grows as the true number does, within a small factor)."""
    n_points, n, width = start.shape[:3]
    half = width // 2
    size = width * n
    n_cases = rhs.shape[-1]
    left, across, into, right = _system(rule, start, end)
    vector = _rows(rhs, width)
    out = np.empty((n_points, size, n_cases), dtype=complex)
    if compiled.available():
        condition = np.zeros(n_points)
        for k in range(n_cases):
            # One compiled banded solve a load case (the matrix is refactored for each).
            out[..., k], condition = compiled.compiled_forced(
                left, across, into, right, vector[..., k]
            )
        return out.reshape(n_points, n, width, n_cases), condition
    condition = np.empty(n_points)
    probes = _probes(size)
    chunk = max(1, DENSE_ENTRIES // (size * size))
    for first in range(0, n_points, chunk):
        part = slice(first, min(first + chunk, n_points))
        m = part.stop - part.start
        matrix = np.zeros((m, size, size), dtype=complex)
        matrix[:, :half, :width] = left[part]
        for j in range(1, n):
            rows = slice(half + width * (j - 1), half + width * j)
            matrix[:, rows, width * (j - 1) : width * j] = across[part, j - 1]
            matrix[:, rows, width * j : width * (j + 1)] = into[part, j - 1]
        matrix[:, size - half :, size - width :] = right[part]
        stacked = np.concatenate([vector[part], np.broadcast_to(probes, (m,) + probes.shape)], -1)
        with np.errstate(all="ignore"):
            try:
                solution = np.linalg.solve(matrix, stacked)
            except np.linalg.LinAlgError:  # some exactly singular: one by one
                solution = np.full(stacked.shape, np.nan, dtype=complex)
                for i in range(m):
                    try:
                        solution[i] = np.linalg.solve(matrix[i], stacked[i])
                    except np.linalg.LinAlgError:
                        pass
            norm = np.abs(matrix).sum(axis=1).max(axis=-1)
            inverse = np.abs(solution[..., n_cases:]).sum(axis=1).max(axis=-1)
            estimate = norm * inverse / np.abs(probes).sum(axis=0).max()
        condition[part] = np.where(np.isfinite(estimate), estimate, np.inf)
        out[part] = solution[..., :n_cases]
    return out.reshape(n_points, n, width, n_cases), condition


#: Random right-hand sides of the dense path's condition estimate.
PROBES = 2


def _probes(size: int) -> np.ndarray:
    """:data:`PROBES` fixed random complex vectors (size, PROBES): the same every call."""
    rng = np.random.default_rng(29)
    return rng.standard_normal((size, PROBES)) + 1j * rng.standard_normal((size, PROBES))


def _station_rhs(rule, half_index: int, ell: np.ndarray, ei0: float, loads: np.ndarray):
    """Rows of one half's loads: shear ``-alpha F l^2 / EI0``, moment ``-T l / EI0``.

    ``loads`` (N or 1, n + 1, 2, K): force (N) and moment (N m) at each station."""
    row = 4 * half_index
    alpha = rule.right[:, :, row + 2]  # (N, n + 1)
    ell = ell.reshape(-1, 1, 1)
    force = -alpha[..., None] * loads[:, :, 0] * ell**2 / ei0
    moment = -loads[:, :, 1] * ell / ei0
    return force, moment


def _compiled_halves(lay, omega, spin, forward, backward, positions) -> HarmonicStates:
    """Forces alone on isotropic supports: each half by the compiled response loop
    (:func:`rotorbeam.solvers.compiled.compiled_response`, the unbalance response's),
    ``A`` at ``(omega, +Omega)`` on the supports, ``B`` at ``(omega, -Omega)`` on their
    mirror (conjugate) terms, one call a half and load case."""
    kernel = prepare_delta(lay).kernel
    fields, xi = _locate(lay, positions)
    terms = lay.support_terms(spin)
    names = TERM_NAMES
    mirrored = dataclasses.replace(terms, **{n: np.conj(getattr(terms, n)) for n in names})
    shape = (omega.size, positions.size, 4, forward.shape[-1])
    states = [np.empty(shape, dtype=complex), np.empty(shape, dtype=complex)]
    condition = np.zeros(omega.size)
    tabulated = terms.kd.shape[0] > 1  # per point: sliced with the chunks
    for k in range(forward.shape[-1]):
        for h, (sign, supports, load) in enumerate(
            ((1.0, terms, forward), (-1.0, mirrored, backward))
        ):
            force = np.broadcast_to(load[:, :, 0, k], (omega.size, lay.n_stations))

            def chunk(part: slice, sign=sign, supports=supports, force=force):
                if tabulated:
                    supports = dataclasses.replace(
                        supports, **{n: getattr(supports, n)[part] for n in names}
                    )
                half, _, cond = compiled.compiled_response(
                    kernel, omega[part], sign * spin[part], force[part], fields, xi, supports
                )
                return half, cond

            # In chunks that stay in cache, over the cores (as the unbalance response).
            size = max(CACHE_FIELD_POINTS // lay.n_fields, 1)
            parts = over_points(chunk, omega.size, max_chunk=size)
            states[h][..., k] = np.concatenate([p[0] for p in parts])
            condition = np.maximum(condition, np.concatenate([p[1] for p in parts]))
    _check(omega, condition, states)
    return HarmonicStates(forward=states[0], backward=states[1], condition=condition)


def _check(omega, condition, states) -> None:
    """Refuse a singular point or a response that is not a finite number."""
    singular = ~np.isfinite(condition)
    if singular.any():
        first = float(omega[singular][0].real)
        raise RotorbeamError(
            f"the system is singular to working precision at {int(singular.sum())} "
            f"frequency point(s), first {first:.9g} rad/s (an undamped resonance to the "
            "last bits): move the frequency off it"
        )
    finite = np.all(np.isfinite(states[0]), axis=(1, 2, 3))
    bad = ~(finite & np.all(np.isfinite(states[1]), axis=(1, 2, 3)))
    if bad.any():
        first = float(omega[bad][0].real)
        raise RotorbeamError(
            f"the response at {int(bad.sum())} frequency point(s), first {first:.6g} "
            "rad/s, is not a finite number: the field solutions overflow there (a "
            "frequency far beyond the rotor's modes?); use lower frequencies"
        )


def harmonic_states(
    lay: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    forward: np.ndarray,
    backward: np.ndarray,
    positions: np.ndarray,
) -> HarmonicStates:
    """Solve for harmonic station loads and give the states at positions.

    Parameters
    ----------
    lay : Layout
        Stations and fields; every loaded station is a station of it.
    omega : ndarray, shape (N,)
        Excitation frequencies, rad/s (real).
    spin : ndarray, shape (N,)
        Spin speed at each point, rad/s.
    forward, backward : ndarray of complex, shape (N or 1, n + 1, 2, K)
        The loads on ``A`` (``F_A``) and on ``B`` (``F_B``) at every station: force (N)
        and moment (N m), for K load cases (module docstring).
    positions : ndarray, shape (P,)
        Axial positions of the outputs, m, on the shaft.

    Returns
    -------
    HarmonicStates
    """
    omega = np.asarray(omega, dtype=complex)
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    if (
        backend_for(lay) == "compiled"  # (no supports that move: docs/theory.md section 13)
        and lay.isotropic
        and not np.any(forward[:, :, 1])
        and not np.any(backward[:, :, 1])
    ):
        return _compiled_halves(lay, omega, spin, forward, backward, positions)
    return _assembled_states(lay, omega, spin, forward, backward, positions)


def _assembled_states(lay, omega, spin, forward, backward, positions) -> HarmonicStates:
    """:func:`harmonic_states` by the assembled system's blocks: any loads, any supports."""
    n_points = omega.size
    n_stations = lay.n_stations
    n_cases = forward.shape[-1]
    ei0 = lay.stiffness_scale
    basis, back = doubled_field_solution(lay, omega, spin)
    rule = doubled_station_rule(lay, omega, spin, (basis.length_scale, back.length_scale))
    fields, xi = _locate(lay, positions)
    if lay.isotropic:
        # The halves are uncoupled (the conjugate support terms vanish): 4 unknowns each.
        halves = []
        for h, field, load in ((0, basis, forward), (1, back, backward)):
            part = slice(4 * h, 4 * h + 4)
            single = StationRule(
                right=rule.right[..., part],
                jump=rule.jump[..., part, part],
                force_row=rule.force_row,
                log_row_scale=rule.log_row_scale,
            )
            force, moment = _station_rhs(single, 0, field.length_scale, ei0, load)
            rhs = np.zeros((n_points, n_stations, 4, n_cases), dtype=complex)
            rhs[:, :, 2] = force
            rhs[:, :, 3] = moment
            coefficients, condition = _solve(single, field.start, field.end, rhs)
            halves.append((field, coefficients, condition))
    else:
        rhs = np.zeros((n_points, n_stations, 8, n_cases), dtype=complex)
        for h, field, load in ((0, basis, forward), (1, back, backward)):
            force, moment = _station_rhs(rule, h, field.length_scale, ei0, load)
            rhs[:, :, 4 * h + 2] = force
            rhs[:, :, 4 * h + 3] = moment
        start = _block_diagonal(basis.start, back.start)
        end = _block_diagonal(basis.end, back.end)
        coefficients, condition = _solve(rule, start, end, rhs)
        halves = [
            (basis, coefficients[:, :, :4], condition),
            (back, coefficients[:, :, 4:], condition),
        ]
    states = []
    for field, coefficients, _ in halves:
        X = basis_states(field, xi, fields)  # (N, P, 4, 4)
        a = coefficients[:, fields]  # (N, P, 4, K)
        with np.errstate(all="ignore"):
            dimensionless = np.einsum("npij,npjk->npik", X, a)
            scale = state_scale(lay, field.length_scale)[:, None, :, None]
            states.append(dimensionless * scale)
    condition = np.maximum(halves[0][2], halves[1][2])
    _check(omega, condition, states)
    return HarmonicStates(forward=states[0], backward=states[1], condition=condition)
