"""The sparse and banded paths of large finite-element models against dense ones.

Large models (issue 25: a 2000-segment rotor's seeding model has 8000 unknowns) are
assembled sparse, checked for being held by a banded Cholesky factorisation and
counted by a banded ``L D L^H``: these tests hold them to an independent dense
assembly (a loop over the elements) and to numpy's dense eigenvalues.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse

from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import count_critical_speeds_below, fe_model, synchronous_critical_speeds
from rotorbeam.fem.assembly import SPARSE_HELD_DOF
from rotorbeam.fem.banded import is_positive_definite, negative_eigenvalues
from rotorbeam.fem.eigen import SPARSE_COUNT_DOF, SPARSE_SYMMETRIC_DOF
from rotorbeam.fem.elements import element_matrices
from rotorbeam.model import Bearing, Rotor

from fem_cases import paper_rotor


def _rigid_end(rotor: Rotor) -> Rotor:
    """The paper rotor with its first bearing rigid (its ``W`` leaves the model)."""
    first, *rest = rotor.bearings
    return Rotor(
        segments=rotor.segments,
        disks=rotor.disks,
        bearings=(Bearing(first.x, float("inf"), 0.0), *rest),
    )


def _dense_assembly(model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K, M, Gp over the free DOFs by an element loop (np.add.at), independent of
    the library's (sparse) scatter."""
    lay = model.layout
    x = model.x
    field = np.searchsorted(lay.x, 0.5 * (x[:-1] + x[1:])) - 1
    n_full = 2 * len(x)
    K, M, G = (np.zeros((n_full, n_full)) for _ in range(3))
    for e in range(len(x) - 1):
        f = field[e]
        h = np.array([x[e + 1] - x[e]])
        ke, mt, unit = element_matrices(
            h,
            lay.bending_stiffness[f : f + 1],
            lay.shear_stiffness[f : f + 1],
            (lay.rho * lay.area)[f : f + 1],
            np.ones(1),
        )
        where = np.ix_(range(2 * e, 2 * e + 4), range(2 * e, 2 * e + 4))
        K[where] += ke[0]
        M[where] += mt[0] + lay.rho[f] * lay.rotary[f] * unit[0]
        G[where] += lay.rho[f] * lay.polar[f] * unit[0]
    w = 2 * model.station_node
    M[w, w] += lay.mass
    M[w + 1, w + 1] += lay.Jd
    G[w + 1, w + 1] += lay.Jp
    free = np.ones(n_full, dtype=bool)
    free[w[lay.rigid]] = False
    keep = np.flatnonzero(free)
    return tuple(A[np.ix_(keep, keep)] for A in (K, M, G))


@pytest.mark.parametrize("rigid", [False, True])
@pytest.mark.parametrize("elements", [1, 4, 40])
def test_sparse_matrices_equal_a_dense_element_loop(rigid, elements):
    rotor = _rigid_end(paper_rotor()) if rigid else paper_rotor()
    model = fe_model(rotor, elements_per_field=elements)
    reference = _dense_assembly(model)
    for ours, sparse, theirs in zip(
        (model.K, model.M, model.Gp), model.sparse(), reference, strict=True
    ):
        assert scipy.sparse.issparse(sparse)
        # The dense copy is the sparse matrix, entry by entry.
        np.testing.assert_array_equal(ours, sparse.toarray())
        # Against the loop: two element terms summed per entry (in either order: the
        # same sum), so to round-off of the symmetrisation, 1e-15 of the largest.
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-15 * np.abs(theirs).max())
    # Banded: 4 x 4 element blocks, at most 7 entries a row (of 2 DOFs a node).
    assert model.K_sparse.nnz <= 7 * model.n_dof


def _big(rotor: Rotor, elements: int):
    return fe_model(rotor, max_element_length=rotor.length / elements)


def _on(rotor: Rotor, **bearing) -> Rotor:
    """``rotor`` with every bearing replaced by ``Bearing(x, **bearing)``."""
    return Rotor(
        segments=rotor.segments,
        disks=rotor.disks,
        bearings=tuple(Bearing(b.x, **bearing) for b in rotor.bearings),
    )


def test_held_check_of_large_models():
    rotor = paper_rotor()
    assert _big(rotor, 400).n_dof > SPARSE_HELD_DOF  # (held, by the banded check)
    # Anisotropic, cross-coupled, symmetric part definite: held (doubled check).
    general = _on(rotor, kyy=1e7, kzz=6e6, kyz=1.5e6, kzy=1.4e6, cyy=2e3, czz=2e3)
    assert _big(general, 400).n_unknowns > SPARSE_HELD_DOF
    # A symmetric part of the support stiffness with a negative eigenvalue
    # (1e7 - 5e7 N/m) at every bearing: not held, by either check.
    pushed = _on(rotor, kyy=1e7, kzz=1e7, kyz=5e7, kzy=5e7)
    with pytest.raises(RotorbeamError, match="not held"):
        _big(pushed, 400)
    with pytest.raises(RotorbeamError, match="not held"):
        fe_model(pushed)  # (the dense check, for a small model, agrees)


def _pencil(model, direction):
    terms = model.support_terms(0.0)
    d = model.support_dof
    K, M = model.K.copy(), model.M + (-1.0 if direction == "forward" else 1.0) * model.Gp
    K[d, d] += terms.kd[0].real
    M[d, d] += terms.md[0].real
    return M, K


@pytest.mark.parametrize("direction", ["forward", "backward"])
def test_banded_factorisations_against_eigvalsh(direction):
    model = _big(paper_rotor(), 300)
    m_eff, K = _pencil(model, direction)
    nu = scipy.linalg.eigh(m_eff, K, eigvals_only=True)
    speeds = np.sort(1.0 / np.sqrt(nu[nu > 0]))
    assert is_positive_definite(scipy.sparse.csr_matrix(K))
    # Speeds between the critical ones (mid-way: far from a root, where a count
    # can be read reliably) and below the first.
    probes = np.concatenate([[0.5 * speeds[0]], 0.5 * (speeds[:12] + speeds[1:13])])
    for speed in probes:
        matrix = K - speed**2 * m_eff
        exact = int(np.sum(np.linalg.eigvalsh(matrix) < 0.0))
        assert negative_eigenvalues(scipy.sparse.csr_matrix(matrix)) == exact
        assert not is_positive_definite(scipy.sparse.csr_matrix(matrix)) or exact == 0
        assert model.n_dof > SPARSE_COUNT_DOF  # (the banded count)
        assert count_critical_speeds_below(model, speed, direction=direction) == exact


def test_banded_inertia_of_permuted_complex_band_matrices():
    # Random Hermitian band matrices (band 3) in a random order: reverse Cuthill-McKee
    # finds the band again; the count is exact (an integer) against eigvalsh.
    rng = np.random.default_rng(25)
    for n in (3, 17, 150):
        for dtype in (float, complex):
            A = np.zeros((n, n), dtype=dtype)
            for off in range(4):
                v = rng.standard_normal(n - off).astype(dtype)
                if dtype is complex and off:
                    v = v + 1j * rng.standard_normal(n - off)
                A += np.diag(v, off) + (np.diag(v.conj(), -off) if off else 0)
            order = rng.permutation(n)
            A = A[np.ix_(order, order)]
            exact = int(np.sum(np.linalg.eigvalsh(A) < 0.0))
            assert negative_eigenvalues(scipy.sparse.csr_matrix(A)) == exact
            spd = A @ A.conj().T + np.eye(n)
            assert is_positive_definite(scipy.sparse.csr_matrix(spd))
            assert not is_positive_definite(scipy.sparse.csr_matrix(-spd))


@pytest.mark.parametrize("direction", ["forward", "backward"])
def test_sparse_seeds_equal_dense_eigh(direction):
    model = _big(paper_rotor(), 1000)
    assert model.n_dof > SPARSE_SYMMETRIC_DOF  # (ARPACK on the sparse pencil)
    m_eff, K = _pencil(model, direction)
    nu = scipy.linalg.eigh(m_eff, K, eigvals_only=True)
    dense = np.sort(1.0 / np.sqrt(nu[nu > 0]))
    sparse = synchronous_critical_speeds(model, direction=direction, count=6)
    assert sparse.size >= 6
    # ARPACK to tol=1e-13 against LAPACK on the same pencil: 1e-9 relative (the
    # condition of nu = 1 / Omega^2 on this 2000-unknown pencil costs a few digits).
    np.testing.assert_allclose(sparse[:6], dense[:6], rtol=1e-9)
    reach = 1.1 * dense[5]
    found = synchronous_critical_speeds(model, direction=direction, up_to=reach)
    np.testing.assert_allclose(found[found <= reach], dense[dense <= reach], rtol=1e-9)
    assert np.sum(found <= reach) == np.sum(dense <= reach)


def test_banded_count_refuses_a_zero_pivot():
    # [[0, 1], [1, 0]] has the inertia (1, 1) but no L D L^H without pivoting: the
    # banded count says so (None) rather than guess; the dense one is then used.
    swap = scipy.sparse.csr_matrix(np.array([[0.0, 1.0], [1.0, 0.0]]))
    assert negative_eigenvalues(swap) is None
    A = np.diag(np.arange(1.0, 9.0))
    A[:2, :2] = [[0.0, 1.0], [1.0, 0.0]]
    assert negative_eigenvalues(scipy.sparse.csr_matrix(A)) in (None, 1)
