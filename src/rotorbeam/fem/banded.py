"""Banded factorisations of the sparse matrices of large finite-element models.

The model's matrices are banded in the order of the nodes (beam elements couple
neighbouring nodes only); the extra unknowns (pedestals, the B half of the doubled
form) couple few entries far off the diagonal. A symmetric permutation (reverse
Cuthill-McKee) brings every such matrix back to a narrow band, and a permutation
``P A P^T`` is a congruence: it keeps the definiteness (and the inertia) of ``A``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["banded_upper", "is_positive_definite"]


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
    order = reverse_cuthill_mckee(A, symmetric_mode=True)
    B = A[order][:, order].tocoo()
    upper = B.row <= B.col
    i, j, v = B.row[upper], B.col[upper], B.data[upper]
    u = int(np.max(j - i)) if j.size else 0
    ab = np.zeros((u + 1, A.shape[0]), dtype=B.dtype)
    np.add.at(ab, (u + i - j, j), v)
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
