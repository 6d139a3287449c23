"""The compiled kernel's banded LU against numpy's dense LU, on matrices of the pattern
it factors (the assembled system's block-bidiagonal one, whose structure bounds the
fill-in: rotorbeam.solvers.compiled._last_column), random entries, rows that force
pivoting, and an exactly singular one.

Tolerance 1e-12 on ``ln |det|`` (relative to the matrix's size, ~1 for these O(1)
entries: round-off of two LUs of at most 48 unknowns, measured below 1e-14) and 1e-12
on the phase; a wrong pivot, fill-in entry or sign is O(1). The solve is checked by its
residual, 1e-12 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorbeam.solvers import compiled

pytest.importorskip("numba", reason="the compiled kernel needs numba (rotorbeam[fast])")


def _band_of(dense: np.ndarray, b: int) -> np.ndarray:
    """``dense`` (lower and upper bandwidth ``b``) in the kernel's band storage."""
    m = dense.shape[0]
    band = np.zeros((m, 3 * b + 1), dtype=complex)
    for i in range(m):
        for j in range(max(0, i - b), min(m, i + b + 1)):
            band[i, j - i + b] = dense[i, j]
    return band


def _block_bidiagonal(n: int, width: int, rng) -> np.ndarray:
    """The assembled system's pattern: ``width / 2`` end rows, then for each inner
    station ``width`` rows coupling two fields' ``width`` columns each."""
    half = width // 2
    m = width * n
    dense = np.zeros((m, m), dtype=complex)

    def values(rows: int, cols: int) -> np.ndarray:
        return rng.standard_normal((rows, cols)) + 1j * rng.standard_normal((rows, cols))

    dense[:half, :width] = values(half, width)
    for f in range(1, n):
        rows = slice(half + width * (f - 1), half + width * f)
        dense[rows, width * (f - 1) : width * (f + 1)] = values(width, 2 * width)
    dense[m - half :, m - width :] = values(half, width)
    return dense


def _check(dense: np.ndarray, width: int) -> None:
    m, b = dense.shape[0], width + width // 2 - 1
    band = _band_of(dense, b)
    pivots = np.empty(m, dtype=np.int64)
    compiled._loop()  # the helpers compiled
    log_det, phase = compiled._determinant(band, pivots, m, b, width)
    sign, expected = np.linalg.slogdet(dense)
    if np.isneginf(expected):  # structurally singular (a sparse random pattern)
        assert log_det == -np.inf and phase == 0
        return
    assert abs(log_det - expected) <= 1e-12 * max(1.0, abs(expected))
    assert abs(phase - sign) <= 1e-12
    rhs = np.arange(1, m + 1) * (1.0 - 0.5j)
    x = rhs.astype(complex)
    inverse = 1.0 / band[:, b]
    compiled._solve_factored(band, pivots, inverse, m, b, width, x, False)
    assert np.linalg.norm(dense @ x - rhs) <= 1e-12 * np.linalg.norm(dense, 1) * np.linalg.norm(x)


@pytest.mark.parametrize("n, width", [(1, 4), (6, 4), (12, 4), (5, 8)])
def test_the_assembled_systems_pattern(n, width):
    # Bandwidth width + width / 2 - 1: 5 for the isotropic state, 11 for the doubled one.
    rng = np.random.default_rng(n + width)
    for _ in range(5):
        _check(_block_bidiagonal(n, width, rng), width)


def test_pivoting_in_every_step():
    # Small diagonal entries beside large ones: the steps swap rows, and the fill-in
    # reaches the next field's columns.
    for n, width in ((8, 4), (4, 8)):
        dense = _block_bidiagonal(n, width, np.random.default_rng(7))
        dense[np.diag_indices(dense.shape[0])] *= 1e-6
        _check(dense, width)


def test_a_singular_matrix_gives_minus_infinity():
    dense = _block_bidiagonal(3, 4, np.random.default_rng(3))
    dense[:, 4] = 0.0  # a zero column: a zero pivot at step 4 at the latest
    band = _band_of(dense, 5)
    compiled._loop()
    log_det, phase = compiled._determinant(band, np.empty(12, dtype=np.int64), 12, 5, 4)
    assert log_det == -np.inf and phase == 0
