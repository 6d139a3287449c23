"""What both solvers return, and the helpers they share (no solver imported here)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from rotorbeam.field import FieldSolution
from rotorbeam.layout import Layout

__all__ = ["SOLVERS", "Solution", "SolverName"]

SolverName = Literal["assembled", "chain"]
SOLVERS: tuple[str, ...] = get_args(SolverName)


@dataclass(frozen=True)
class Solution:
    """Solution of the rotor equations at a batch of frequency points.

    Attributes
    ----------
    layout : Layout
        Stations and fields solved (the chain solver merges identical fields).
    field : FieldSolution
        The exact field solutions used (of the forward component ``A`` for the
        doubled state).
    coefficients : ndarray of complex, shape (N, n, 4) or (N, n, 8), or None
        Coefficient vector of each field (``None`` when only ``Delta`` was asked);
        8 per field for the doubled state (see :attr:`doubled`).
    log_abs_delta : ndarray, shape (N,) or None
        ``ln |Delta|`` of the scaled characteristic determinant (see
        :func:`rotorbeam.analysis.characteristic.characteristic`).
    delta_phase : ndarray of complex, shape (N,)
        ``Delta / |Delta|``.
    log_delta_scale : ndarray, shape (N,)
        ``ln |Delta_SI| - ln |Delta|``: adding it gives the determinant of the system
        written in SI units for the left-end states of the fields, an entire
        function of ``omega`` (for root finding in the complex plane), whose phase is
        ``delta_phase`` too.
    condition : ndarray, shape (N,) or None
        Condition number of the final system (``inf`` when singular): the 4x4 system
        left after the banded sweep, or the whole system when it is solved dense or,
        for a forced solution of more than ten fields, by the compiled banded LU
        (:mod:`rotorbeam.solvers.compiled`, its 1-norm condition estimated).
        Computed only with the coefficients.
    solver : str
        ``"assembled"`` or ``"chain"``.
    backward_field : FieldSolution or None
        The field solutions at ``(omega, -Omega)`` of the backward component ``B``
        of the doubled state; None for isotropic supports.
    """

    layout: Layout
    field: FieldSolution
    coefficients: np.ndarray | None
    log_abs_delta: np.ndarray | None
    delta_phase: np.ndarray | None
    log_delta_scale: np.ndarray | None
    condition: np.ndarray | None
    solver: str
    backward_field: FieldSolution | None = None

    @property
    def doubled(self) -> bool:
        """True for the doubled state (anisotropic supports): the coefficients are
        (N, n, 8), the forward component ``A`` (first four, solved with
        :attr:`field`) and the backward one ``B`` (last four, :attr:`backward_field`)."""
        return self.backward_field is not None


def slog_product(values: np.ndarray, axis: int = -1) -> tuple[np.ndarray, np.ndarray]:
    """``ln |prod|`` and ``prod / |prod|`` of complex values along ``axis``."""
    magnitude = np.abs(values)
    with np.errstate(divide="ignore"):
        log_abs = np.log(magnitude).sum(axis=axis)
    phase = np.where(magnitude > 0, values / np.where(magnitude > 0, magnitude, 1.0), 1.0)
    return log_abs, np.prod(phase, axis=axis)


#: A null vector from inverse iteration is kept when ``|M x| <= NULL_RESIDUAL |M|_F``
#: for the unit ``x`` (else the SVD gives it): at a root converged to round-off the
#: residual is near 1e-15, and a point that is no root (say a Newton step short of
#: one) gets the exact smallest singular vector, as before.
NULL_RESIDUAL = 1e-9


def null_vector(matrix: np.ndarray, inverse: np.ndarray | None = None) -> np.ndarray:
    """Right singular vector of the smallest singular value, for each matrix (..., m, m).

    With ``inverse`` (the matrices' inverses, NaN where a matrix is singular) the
    vector comes from two steps of inverse iteration on ``M^H M`` (``x = M^-1 M^-H b``,
    matrix-vector products only: its error shrinks as ``(sigma_min / sigma_2)^2``),
    kept where its residual is below :data:`NULL_RESIDUAL`; the SVD gives the rest
    (and all of them without ``inverse``). The SVD costs about 7x an inverse.
    """
    if inverse is None:
        _, _, vh = np.linalg.svd(matrix)
        return np.conj(vh[..., -1, :])
    m = matrix.shape[-1]
    # A fixed start with no special direction (every component nonzero, unequal).
    start = np.exp(1j * np.arange(1, m + 1)) * (1.0 + np.arange(m) / m)
    with np.errstate(all="ignore"):
        step = np.einsum("...ji,j->...i", np.conj(inverse), start)  # M^-H b
        x = np.einsum("...ij,...j->...i", inverse, step)
        x = x / np.linalg.norm(x, axis=-1, keepdims=True)
        residual = np.linalg.norm(np.einsum("...ij,...j->...i", matrix, x), axis=-1)
        size = np.linalg.norm(matrix, axis=(-2, -1))
        good = np.isfinite(residual) & (residual <= NULL_RESIDUAL * size)
    if not good.all():
        _, _, vh = np.linalg.svd(matrix[~good])
        x[~good] = np.conj(vh[..., -1, :])
    return x


def algebraic_complements(matrix: np.ndarray) -> np.ndarray:
    """Cofactors of the first row of each matrix (..., 4, 4): Natanson's null vector.

    At a singular matrix of rank 3 they solve ``matrix @ h = 0`` (the paper's eq. 51).
    """
    n = matrix.shape[-1]
    rows = matrix[..., 1:, :]
    cofactors = []
    for column in range(n):
        minor = np.delete(rows, column, axis=-1)
        cofactors.append((-1) ** column * np.linalg.det(minor))
    return np.stack(cofactors, axis=-1)


def condition_number(matrix: np.ndarray) -> np.ndarray:
    """1-norm condition number of each matrix (..., m, m); ``inf`` where singular."""
    return inverse_and_condition(matrix)[1]


def inverse_and_condition(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The inverse (NaN where singular or not finite) and the 1-norm condition number
    (``inf`` there) of each matrix (..., m, m)."""
    out = np.full(matrix.shape[:-2], np.inf)
    inverse = np.full(matrix.shape, np.nan, dtype=np.result_type(matrix.dtype, float))
    finite = np.all(np.isfinite(matrix), axis=(-2, -1))
    good = matrix if finite.all() else matrix[finite]
    if good.size == 0:
        return inverse, out
    norm = np.abs(good).sum(axis=-2).max(axis=-1)
    try:
        inverses = np.linalg.inv(good)
    except np.linalg.LinAlgError:  # some exactly singular: one by one
        inverses = np.full(good.shape, np.nan, dtype=inverse.dtype)
        for index in np.ndindex(good.shape[:-2]):
            try:
                inverses[index] = np.linalg.inv(good[index])
            except np.linalg.LinAlgError:
                pass
    with np.errstate(invalid="ignore"):
        values = norm * np.abs(inverses).sum(axis=-2).max(axis=-1)
    out[finite] = np.where(np.isnan(values), np.inf, values)
    inverse[finite] = inverses
    return inverse, out


def delta_scale(field, rule, layout) -> np.ndarray:
    """``ln |Delta_SI| - ln |Delta|`` (see :class:`Solution`), shape (N,).

    ``Delta`` is divided by ``exp(sum Re lambda L)`` and written for dimensionless
    states ``s = D^-1 S`` with dimensionless rows; undo both.
    """
    ell = field.length_scale
    log_det_d = np.log(layout.stiffness_scale**2 / ell**2)  # ln det D per field
    rows = 0.0 if rule is None else rule.log_row_scale.sum(axis=1)
    return field.growth.sum(axis=1) - rows - layout.n_fields * log_det_d
