"""The paper's solver: a chain of coefficient-vector transfer matrices (Kandouci et al. 2024).

Each station rule relates the coefficient vectors of the two fields it joins,

    a_{j} = (R_j X_j(0))^-1 (J_j X_{j-1}(L) a_{j-1} + f_j),

which are the paper's matrices ``C_i`` (a bare joint), ``G_i`` (a disk, with
``F_i`` its unbalance term) and ``R_i`` (a bearing), eqs. 25-27, 37-38 and 41-42.
Consecutive identical fields joined by a bare station are first merged into one
(the paper's eqs. 31-34: the product of their ``C`` matrices is one ``C`` of the
summed length). Chaining expresses every ``a_j`` through ``a_0``; the two end
conditions at each end then give the paper's 4x4 system ``P a_0 = r`` (eqs. 47-48),
whose determinant is the paper's ``|P|`` (eq. 50).

The basis is the paper's ``sin, cos, sinh, cosh`` one, whose hyperbolic part grows
like ``exp(eps2 x)``: past ``eps2 * length ~ 30`` the 4x4 system has lost all
digits (the classical transfer-matrix instability). The condition number of
``P`` is returned with every solution so that callers can say so.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.field import field_solution
from rotorbeam.layout import Layout
from rotorbeam.solvers.common import (
    Solution,
    algebraic_complements,
    condition_number,
    delta_scale,
    null_vector,
)
from rotorbeam.station import dimensionless_force, station_rule

__all__ = ["solve", "merged"]


def merged(layout: Layout) -> tuple[Layout, np.ndarray]:
    """Merge consecutive identical fields joined by a station that carries nothing.

    Returns
    -------
    Layout
        The merged layout (the paper's eqs. 31-34).
    ndarray of int
        For each original station, the index of the merged station at the same
        position, or -1 where the station was merged away.
    """
    keep_stations = np.flatnonzero(~layout.bare)
    first_fields = keep_stations[:-1]
    x = layout.x[keep_stations]
    station_map = np.full(layout.n_stations, -1)
    station_map[keep_stations] = np.arange(len(keep_stations))
    field_arrays: tuple[str, ...] = ("E", "G", "rho", "diameter", "inner_diameter", "area")
    field_arrays += ("inertia", "rotary", "polar", "shear_stiffness", "segment")
    station_arrays = ("rigid", "mass", "Jd", "Jp", "unbalance")
    arrays: dict[str, np.ndarray] = {
        name: getattr(layout, name)[first_fields] for name in field_arrays
    }
    arrays.update({name: getattr(layout, name)[keep_stations] for name in station_arrays})
    merged_layout = replace(
        layout,
        x=x,
        length=np.diff(x),
        disks=tuple(layout.disks[j] for j in keep_stations),
        bearings=tuple(layout.bearings[j] for j in keep_stations),
        supports=tuple((int(station_map[j]), i, b) for j, i, b in layout.supports),
        segment_ends=tuple(layout.segment_ends[j] for j in keep_stations),
        length_scale=layout.length_scale,
        stiffness_scale=layout.stiffness_scale,
        **arrays,
    )
    return merged_layout, station_map


def _solve_each(matrices: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Batched solve; where a matrix is singular to working precision, NaN (the
    caller reports it, with the condition number, instead of returning it)."""
    try:
        return np.linalg.solve(matrices, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan, dtype=complex)
        for i in range(matrices.shape[0]):
            try:
                out[i] = np.linalg.solve(matrices[i], rhs[i])
            except np.linalg.LinAlgError:
                pass
        return out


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
    """Solve by the chain of transfer matrices; see :func:`rotorbeam.solvers.solve`."""
    if doubled or not layout.isotropic:
        raise RotorbeamError(
            "the chain solver (the paper's method) handles isotropic supports only; this "
            "rotor has anisotropic or cross-coupled ones: use solver='assembled'"
        )
    if layout.moving:
        raise RotorbeamError(
            "the chain solver (the paper's method) handles supports to ground only; this "
            "rotor has bearings on pedestals: use solver='assembled'"
        )
    if np.any(layout.rigid):
        raise RotorbeamError(
            "the chain solver needs finite bearing stiffness (a rigid support has an "
            "unknown reaction that a transfer chain cannot carry); use solver='assembled'"
        )
    chain_layout, station_map = merged(layout)
    if force is not None:
        force = np.asarray(force)
        # A merged-away station carries no force, so dropping it loses nothing.
        force = force[:, station_map >= 0]
    n = chain_layout.n_fields
    n_points = omega.shape[0]
    basis = field_solution(chain_layout, omega, spin, kind="paper")
    start, end = basis.start, basis.end
    rule = station_rule(chain_layout, omega, spin, basis.length_scale)
    rhs = rule.rhs(
        None if force is None else dimensionless_force(chain_layout, force, basis.length_scale),
        n_points,
    )
    if null:
        rhs = np.zeros_like(rhs)

    # a_j = transfer[j] a_0 + offset[j]
    transfer = np.empty((n_points, n, 4, 4), dtype=complex)
    offset = np.empty((n_points, n, 4), dtype=complex)
    transfer[:, 0] = np.eye(4)
    offset[:, 0] = 0.0
    log_abs = np.zeros(n_points)
    phase = np.ones(n_points, dtype=complex)
    with np.errstate(all="ignore"):
        for j in range(1, n):
            into = rule.right[:, j, :, None] * start[:, j]  # R_j X_j(0)
            across = rule.jump[:, j] @ end[:, j - 1]  # J_j X_{j-1}(L)
            step = np.linalg.solve(into, across)
            shift = np.linalg.solve(into, rhs[:, j, :, None])[..., 0]
            transfer[:, j] = step @ transfer[:, j - 1]
            offset[:, j] = (step @ offset[:, j - 1, :, None])[..., 0] + shift
            log_abs += np.log(rule.right[:, j, 2])
        right_rows = rule.right_end_rows() @ end[:, n - 1]
        system = np.concatenate(
            [rule.left_end_rows() @ start[:, 0], right_rows @ transfer[:, n - 1]], axis=1
        )
        system_rhs = np.concatenate(
            [rhs[:, 0, 2:4], rhs[:, n, 2:4] - (right_rows @ offset[:, n - 1, :, None])[..., 0]],
            axis=1,
        )
        sign, logdet = np.linalg.slogdet(system)
        start_sign, start_log = np.linalg.slogdet(start[:, 0])
        log_abs += logdet - start_log - basis.growth.sum(axis=1)
        phase *= sign / start_sign
        finite = np.all(np.isfinite(system), axis=(-2, -1))
        condition = condition_number(system)
        coeffs = None
        if coefficients:
            first = np.full((n_points, 4), np.nan, dtype=complex)
            if finite.any():
                if null == "natanson":
                    first[finite] = algebraic_complements(system[finite])
                elif null:
                    first[finite] = null_vector(system[finite])
                else:
                    first[finite] = _solve_each(system[finite], system_rhs[finite])
            coeffs = (transfer @ first[:, None, :, None])[..., 0] + offset
    return Solution(
        layout=chain_layout,
        field=basis,
        coefficients=coeffs,
        log_abs_delta=log_abs,
        delta_phase=phase,
        log_delta_scale=delta_scale(basis, rule, chain_layout),
        condition=condition,
        solver="chain",
    )
