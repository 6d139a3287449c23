"""Banded factorisations of the sparse matrices of large finite-element models.

The model's matrices are banded in the order of the nodes (beam elements couple
neighbouring nodes only); the extra unknowns (pedestals, the B half of the doubled
form) couple few entries far off the diagonal. A symmetric permutation (reverse
Cuthill-McKee) brings every such matrix back to a narrow band, and a permutation
``P A P^T`` is a congruence: it keeps the definiteness (and the inertia) of ``A``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["banded_upper", "is_positive_definite", "negative_eigenvalues"]

#: A pivot of the banded ``L D L^H`` (no pivoting) smaller than this fraction of the
#: largest diagonal entry, or an entry of the working band grown past
#: ``1 / PIVOT_TOLERANCE`` times the largest entry, makes the count unsafe: it is then
#: refused (the caller takes the dense Bunch-Kaufman factorisation).
PIVOT_TOLERANCE = 1e-10
#: A matrix whose band in its own order is at most this wide is not reordered.
NATURAL_BAND = 8


def banded_upper(matrix) -> np.ndarray:
    """The upper band of a Hermitian sparse matrix, permuted to a narrow band.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Hermitian (only its upper triangle is read, after the permutation).

    Returns
    -------
    ndarray, shape (u + 1, n)
        LAPACK's upper band storage ``ab[u + i - j, j] = A[i, j]`` (``i <= j``) of
        ``P A P^T``, ``u`` its bandwidth (for :func:`scipy.linalg.cholesky_banded`).
    """
    from scipy.sparse import csr_matrix  # (imported on use, as scipy.linalg)
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    A = csr_matrix(matrix)
    A.sum_duplicates()
    B = A.tocoo()
    if B.nnz and np.max(np.abs(B.col - B.row)) > NATURAL_BAND:
        # (The shaft's own order has a band of 3; a pedestal or the doubled form's
        # coupling are far off it: reordered.)
        order = reverse_cuthill_mckee(A, symmetric_mode=True)
        B = A[order][:, order].tocoo()
    upper = B.row <= B.col
    i, j, v = B.row[upper], B.col[upper], B.data[upper]
    u = int(np.max(j - i)) if j.size else 0
    ab = np.zeros((u + 1, A.shape[0]), dtype=B.dtype)
    ab[u + i - j, j] = v  # (each entry once: duplicates summed above)
    return ab


def is_positive_definite(matrix) -> bool:
    """Whether a Hermitian sparse matrix is positive definite (its banded Cholesky
    factorisation exists), at a cost linear in its size for a narrow band."""
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    try:
        scipy.linalg.cholesky_banded(banded_upper(matrix), lower=False, check_finite=True)
    except np.linalg.LinAlgError:
        return False
    return True


def negative_eigenvalues(matrix) -> int | None:
    """Number of negative eigenvalues of a Hermitian sparse matrix (its inertia).

    By Sylvester's law of inertia, the number of negative pivots ``d_k`` of
    ``P A P^T = L D L^H`` (``P`` the reverse Cuthill-McKee order, ``D`` diagonal, no
    pivoting: a congruence). The factorisation works on a sliding window of the
    band, ``O(n u^2)`` operations for a bandwidth ``u``. Without pivoting a tiny
    pivot would make the count unreliable: then (a pivot below
    :data:`PIVOT_TOLERANCE` of the largest diagonal entry, or growth of the band past
    its inverse) the answer is None, for the caller to count densely.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Hermitian.

    Returns
    -------
    int or None
    """
    ab = banded_upper(matrix)
    u, n = ab.shape[0] - 1, ab.shape[1]
    # Full (u + 1) x (u + 1) window of rows and columns k..k+u of the updated matrix.
    full = np.zeros((n + u, u + 1), dtype=ab.dtype)  # full[j, r] = A[j - r, j]
    for r in range(u + 1):
        full[r:n, r] = ab[u - r, r:]
    scale = float(np.max(np.abs(ab[u]))) if n else 0.0
    if not scale > 0.0:
        return None
    window = np.zeros((u + 1, u + 1), dtype=ab.dtype)
    for j in range(min(u + 1, n)):
        column = full[j, : j + 1][::-1]  # A[0..j, j]
        window[: j + 1, j] = column
        window[j, : j + 1] = column.conj()
    negative = 0
    limit = scale / PIVOT_TOLERANCE
    for k in range(n):
        d = window[0, 0].real
        if abs(d) < PIVOT_TOLERANCE * scale:
            return None
        negative += d < 0.0
        column = window[1:, 0]
        window[1:, 1:] -= np.outer(column, column.conj()) / d
        # Slide: drop row and column k, bring in column k + u + 1 of A.
        window[:-1, :-1] = window[1:, 1:]
        j = k + u + 1
        if j < n:
            new = full[j, : u + 1][::-1]  # A[j-u..j, j]
            window[:, -1] = new
            window[-1, :] = new.conj()
        else:
            window[:, -1] = 0.0
            window[-1, :] = 0.0
            window[-1, -1] = scale  # (identity padding past the end: not counted)
        if abs(window).max() > limit:
            return None
    return int(negative)
