"""The stable solver: every field's coefficients are unknowns of one banded system.

With ``a_i`` the coefficient vector of field ``i`` (``S_i(x) = X_i(x) a_i`` in the
bounded basis of :mod:`rotorbeam.field`), the station rule gives 2 rows at each
end and 4 at each inner station:

    left end:   E_0 X_0(0) a_0                          = f_0
    station j:  R_j X_j(0) a_j - J_j X_{j-1}(L) a_{j-1} = f_j,   j = 1 .. n-1
    right end:  E_n X_{n-1}(L) a_{n-1}                  = f_n

a block-bidiagonal matrix of size 4n whose entries never exceed a few units,
whatever the rotor's length or the frequency (docs/theory.md section 5). It is solved
by one sweep of orthogonal (QR) eliminations from left to right, each on a 6x8
block and batched over all frequency points, then back-substitution: the cost
and memory grow linearly with the number of stations, and no entry grows.

The determinant of the system gives the characteristic function ``Delta``: the
product of the triangular factors' diagonals, the final 4x4 determinant and the
unit determinants of the orthogonal factors, divided by the basis determinants
``det X_i(0)`` so that ``Delta`` does not depend on the basis (it is then the
determinant of the system written for the left-end states of the fields, an
entire function of ``omega``), and by ``exp(sum Re lambda L)`` so that it stays
finite.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.field import FieldSolution, field_solution
from rotorbeam.layout import Layout
from rotorbeam.solvers import compiled
from rotorbeam.solvers.common import (
    Solution,
    delta_scale,
    inverse_and_condition,
    null_vector,
    slog_product,
)
from rotorbeam.station import (
    END_ROWS,
    cleared,
    dimensionless_force,
    doubled_station_rule,
    station_rule,
)

__all__ = ["solve"]

#: For the determinant (root finding) and null vectors (mode shapes), rotors of at
#: most DENSE_FIELDS fields are solved as one dense 4n x 4n system per point (one
#: batched LU call per chunk of DENSE_CHUNK points: fewer Python-level steps,
#: measured 1.6x faster than the sweep on a 6-field rotor; chunks keep the
#: matrices in cache, 25 us a point at 256 against 40 us at 1024 unchunked);
#: forced responses and everything else by the banded QR sweep, whose cost grows
#: linearly with n and which gives the cheap 4x4 condition number the response
#: warnings use.
DENSE_FIELDS = 10
DENSE_CHUNK = 256


def _blocks(rule, start, end):
    """The system's blocks (module docstring), every solver's: the left-end rows on
    ``a_0`` and the right-end rows on ``a_{n-1}`` (N, h, w), and each inner station's
    rows on the field before it (``-J X_{j-1}(L)``) and after it (``R X_j(0)``),
    (N, n - 1, w, w) each."""
    n = start.shape[1]
    left = rule.left_end_rows() @ start[:, 0]
    right = rule.right_end_rows() @ end[:, -1]
    across = -rule.jump_times(end[:, : n - 1], slice(1, n))
    into = rule.right[:, 1:n, :, None] * start[:, 1:n]
    return left, across, into, right


def _rhs_vector(rhs, ends):
    """The right-hand sides (N, n + 1, w) in the rows' order: (N, w n)."""
    n_points, stations = rhs.shape[:2]
    inner = rhs[:, 1 : stations - 1].reshape(n_points, -1)
    return np.concatenate([rhs[:, 0, ends], inner, rhs[:, -1, ends]], axis=1)


def _dense(layout, basis, rule, rhs, *, coefficients, determinant, null):
    """The whole system as one dense matrix per point, factored in batched calls."""
    n = layout.n_fields
    n_points = rhs.shape[0]
    start, end = basis.start, basis.end
    width = start.shape[-1]  # 4 unknowns per field, 8 for the doubled state
    half = width // 2
    ends = END_ROWS[width]
    size = width * n
    left_rows, across, into, right_rows = _blocks(rule, start, end)
    vectors = _rhs_vector(rhs, ends)
    log_abs = np.empty(n_points) if determinant else None
    sign = np.empty(n_points, dtype=complex) if determinant else None
    condition = np.empty(n_points) if coefficients else None
    coeffs = np.empty((n_points, n, width), dtype=complex) if coefficients else None
    for first in range(0, n_points, DENSE_CHUNK):
        part = slice(first, min(first + DENSE_CHUNK, n_points))
        m = part.stop - part.start
        matrix = np.zeros((m, size, size), dtype=complex)
        vector = vectors[part]
        matrix[:, 0:half, 0:width] = left_rows[part]
        for j in range(1, n):
            rows = slice(half + width * (j - 1), half + width * j)
            matrix[:, rows, width * (j - 1) : width * j] = across[part, j - 1]
            matrix[:, rows, width * j : width * (j + 1)] = into[part, j - 1]
        matrix[:, size - half :, size - width :] = right_rows[part]
        if determinant:
            sign[part], log_abs[part] = np.linalg.slogdet(matrix)
        if coefficients:
            inverse, condition[part] = inverse_and_condition(matrix)
            if null:
                solution = null_vector(matrix, inverse)
            else:
                solution = np.linalg.solve(matrix, vector[..., None])[..., 0]
            coeffs[part] = solution.reshape(m, n, width)
    phase = None
    if determinant:
        basis_sign, basis_log = basis_determinant(basis)
        log_abs = log_abs - basis_log.sum(axis=1) - basis.growth.sum(axis=1)
        phase = sign / np.prod(basis_sign, axis=1)
    return coeffs, log_abs, phase, condition


def system_parts(layout: Layout, omega: np.ndarray, spin: np.ndarray, *, doubled: bool):
    """What the assembled system is built from: the field basis (for the doubled state
    its forward half), the backward half (None for the single form), the station rule
    and the blocks (the basis, or the doubled state's two halves block-diagonal)."""
    if not doubled:
        basis = field_solution(layout, omega, spin, kind="bounded")
        return basis, None, station_rule(layout, omega, spin, basis.length_scale), basis
    basis, backward = doubled_field_solution(layout, omega, spin)
    rule = doubled_station_rule(layout, omega, spin, (basis.length_scale, backward.length_scale))
    return basis, backward, rule, _DoubledBasis(basis, backward)


def solve(
    layout: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    force: np.ndarray | None,
    *,
    coefficients: bool = True,
    determinant: bool = True,
    null: bool | str = False,
    doubled: bool | None = None,
) -> Solution:
    """Solve the assembled system; see :func:`rotorbeam.solvers.solve`."""
    if null == "natanson":
        raise RotorbeamError("Natanson's algebraic complements need the chain solver's 4x4 P")
    n = layout.n_fields
    n_points = omega.shape[0]
    if doubled is None:
        doubled = not layout.isotropic
    basis, backward, rule, blocks = system_parts(layout, omega, spin, doubled=doubled)
    forced = force is not None and not null
    rhs = rule.rhs(
        dimensionless_force(layout, force, basis.length_scale)
        if forced and force is not None
        else None,
        n_points,
    )
    run = _dense if n <= DENSE_FIELDS and not forced else _sweep
    if n > DENSE_FIELDS and forced and not determinant and compiled.available():
        # Long rotors' forced solutions by the compiled banded LU: measured 2.2x faster
        # than the sweep on 102 fields; on a few fields the numpy work around the
        # solve dominates and the sweep stays (with its 4x4 condition number).
        run = _banded
    parts = run(
        layout, blocks, rule, rhs, coefficients=coefficients, determinant=determinant, null=null
    )
    coeffs, log_abs, phase, condition = parts
    log_scale = None
    if determinant:
        log_scale = delta_scale(basis, rule, layout)
        if backward is not None:
            # The second half's basis growth and state scales (its rows are in rule).
            log_scale = log_scale + delta_scale(backward, None, layout)
        # Bearings on pedestals: Delta times det(Z_b + Z_p), free of their poles.
        log_abs, phase, log_scale = cleared(rule, log_abs, phase, log_scale)
    return Solution(
        layout=layout,
        field=basis,
        coefficients=coeffs,
        log_abs_delta=log_abs,
        delta_phase=phase,
        log_delta_scale=log_scale,
        condition=condition,
        solver="assembled",
        backward_field=backward,
    )


class _DoubledBasis:
    """The two halves' basis states as block-diagonal 8x8 matrices (start, end, growth)."""

    def __init__(self, forward: FieldSolution, backward: FieldSolution) -> None:
        self.start = _block_diagonal(forward.start, backward.start)
        self.end = _block_diagonal(forward.end, backward.end)
        self.growth = forward.growth + backward.growth
        self.halves = (forward, backward)


def basis_determinant(basis) -> tuple[np.ndarray, np.ndarray]:
    """``det X_i(0)`` of every field as (phase, ln |det|), shape (N, n), without underflow.

    A bounded column ``exp(lambda (xi - 1))`` is ``exp(-lambda)`` times its value at
    ``xi = 1`` at the field's start: past ``Re lambda ~ 745`` that start value underflows
    to 0 and the determinant with it. So the column is taken at ``xi = 1`` and the
    factor ``exp(-lambda)`` added to the logarithm and the phase (docs/theory.md section 5).
    """
    if isinstance(basis, _DoubledBasis):
        parts = [basis_determinant(half) for half in basis.halves]
        return parts[0][0] * parts[1][0], parts[0][1] + parts[1][1]
    start = basis.start.copy()
    log_factor = np.zeros(start.shape[:2])
    phase_factor = np.ones(start.shape[:2], dtype=complex)
    for pair, column in ((0, 1), (1, 3)):
        plus = basis.exponential[..., pair]
        start[..., column] = np.where(plus[..., None], basis.end[..., column], start[..., column])
        lam = basis.lam[..., pair]
        log_factor -= np.where(plus, lam.real, 0.0)
        phase_factor *= np.where(plus, np.exp(-1j * lam.imag), 1.0)
    sign, log_abs = np.linalg.slogdet(start)
    return sign * phase_factor, log_abs + log_factor


def _block_diagonal(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(a.shape[:-2] + (8, 8), dtype=complex)
    out[..., :4, :4] = a
    out[..., 4:, 4:] = b
    return out


def doubled_field_solution(
    layout: Layout, omega: np.ndarray, spin: np.ndarray
) -> tuple[FieldSolution, FieldSolution]:
    """The field solutions of the doubled state: at ``(omega, +Omega)`` for the forward
    component ``A`` and ``(omega, -Omega)`` for the backward one ``B``, in one call."""
    n_points = omega.shape[0]
    both = field_solution(
        layout, np.concatenate([omega, omega]), np.concatenate([spin, -spin]), kind="bounded"
    )
    return _half(both, slice(0, n_points)), _half(both, slice(n_points, 2 * n_points))


def _half(solution: FieldSolution, part: slice) -> FieldSolution:
    changes = {
        name: getattr(solution, name)[part]
        for name in (
            "omega",
            "spin",
            "gamma",
            "delta",
            "P",
            "lam",
            "series",
            "exponential",
            "length_scale",
            "to_global",
            "column_scale",
            "start",
            "end",
        )
    }
    return replace(solution, **changes)


def _banded(layout, basis, rule, rhs, *, coefficients, determinant, null):
    """A forced solution by the compiled banded LU (:func:`rotorbeam.solvers.compiled.
    compiled_forced`): the same system as :func:`_sweep`, its condition number that of
    the whole system (1-norm, estimated)."""
    n = layout.n_fields
    n_points = rhs.shape[0]
    start, end = basis.start, basis.end
    w = start.shape[-1]
    left, across, into, right = _blocks(rule, start, end)
    vector = _rhs_vector(rhs, END_ROWS[w])
    coeffs, condition = compiled.compiled_forced(left, across, into, right, vector)
    return coeffs.reshape(n_points, n, w), None, None, condition


def _sweep(layout, basis, rule, rhs, *, coefficients, determinant, null):
    """The banded QR sweep from left to right, then back-substitution."""
    n = layout.n_fields
    n_points = rhs.shape[0]
    start, end = basis.start, basis.end
    w = start.shape[-1]  # 4 unknowns per field, 8 for the doubled state
    h = w // 2
    ends = END_ROWS[w]

    log_abs = np.zeros(n_points)
    phase = np.ones(n_points, dtype=complex)
    carry, across, into, right = _blocks(rule, start, end)  # carry: (N, 2, 4) rows on a_0
    carry_rhs = rhs[:, 0, ends]
    # Station-major copies, so that each step of the sweep reads and writes
    # contiguous memory (the cost then stays linear in the number of stations).
    into = np.ascontiguousarray(np.moveaxis(into, 1, 0))
    across = np.ascontiguousarray(np.moveaxis(across, 1, 0))
    station_rhs = np.ascontiguousarray(np.moveaxis(rhs[:, 1:n], 1, 0))
    if coefficients:
        upper = np.empty((max(n - 1, 0), n_points, w, w), dtype=complex)
        coupling = np.empty_like(upper)
        upper_rhs = np.empty((max(n - 1, 0), n_points, w), dtype=complex)
    # [a_{j-1} | a_j | rhs] of h + w rows (6 x 9 for 4 unknowns per field)
    block = np.zeros((n_points, h + w, 2 * w + 1), dtype=complex)
    for j in range(1, n):
        block[:, :h, :w] = carry
        block[:, :h, w : 2 * w] = 0.0
        block[:, :h, 2 * w] = carry_rhs
        block[:, h:, :w] = across[j - 1]
        block[:, h:, w : 2 * w] = into[j - 1]
        block[:, h:, 2 * w] = station_rhs[j - 1]
        if determinant:
            # Q itself is needed, for the phase of its determinant.
            q, r = np.linalg.qr(block[:, :, :w], mode="complete")  # (N, 6, 6), (N, 6, 4)
            moved = np.conj(np.swapaxes(q, -1, -2)) @ block[:, :, w:]  # (N, 6, 5)
            triangle = r[:, :w, :]
            step_log, step_phase = slog_product(np.diagonal(triangle, axis1=-2, axis2=-1))
            q_sign, _ = np.linalg.slogdet(q)
            log_abs += step_log
            phase *= step_phase * q_sign
        else:
            # The R factor of the whole 6x9 block is Q^H times the block: the same
            # elimination without forming Q. (Its last two columns' further
            # triangularization only recombines the two carry rows, which is harmless.)
            whole = np.linalg.qr(block, mode="r")  # (N, 6, 9)
            triangle, moved = whole[:, :w, :w], whole[:, :, w:]
        if coefficients:
            upper[j - 1] = triangle
            coupling[j - 1] = moved[:, :w, :w]
            upper_rhs[j - 1] = moved[:, :w, w]
        carry = moved[:, w:, :w]
        carry_rhs = moved[:, w:, w]

    final = np.concatenate([carry, right], axis=1)
    final_rhs = np.concatenate([carry_rhs, rhs[:, n, ends]], axis=1)
    if determinant:
        final_sign, final_log = np.linalg.slogdet(final)
        basis_sign, basis_log = basis_determinant(basis)
        log_abs += final_log - basis_log.sum(axis=1) - basis.growth.sum(axis=1)
        phase *= final_sign / np.prod(basis_sign, axis=1)
    else:
        log_abs = phase = None
    inverse, condition = inverse_and_condition(final) if coefficients else (None, None)

    coeffs = None
    if coefficients:
        coeffs = np.empty((n_points, n, w), dtype=complex)
        if null:
            coeffs[:, n - 1] = null_vector(final, inverse)
        else:
            coeffs[:, n - 1] = np.linalg.solve(final, final_rhs[..., None])[..., 0]
        for j in range(n - 1, 0, -1):
            known = upper_rhs[j - 1] - (coupling[j - 1] @ coeffs[:, j, :, None])[..., 0]
            coeffs[:, j - 1] = np.linalg.solve(upper[j - 1], known[..., None])[..., 0]
    return coeffs, log_abs, phase, condition
