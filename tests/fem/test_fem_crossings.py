"""The finite-element crossings of the 1X line (rotorbeam.fem.crossings) against the full
finite-element model they reduce: the reduced roots against the dense doubled eigen-solve,
and each crossing against the full model's root at its spin speed."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.fem.crossings import (
    real_form,
    reduced_basis,
    synchronous_crossings,
    whirl_roots,
)
from rotorbeam.layout import layout

from conftest import EXAMPLES

# The turbine's tables end at 14000 rpm and start at 500: the roots are probed beyond
# them on purpose (the rows are held there), which warns.
pytestmark = pytest.mark.filterwarnings("ignore::rotorbeam.supports.TableRangeWarning")

#: Top of the range: 1.2 x the steam turbine's 1.25 x trip (10395 rpm), rad/s.
TOP = 1.2 * 1.25 * 10395 * np.pi / 30


@pytest.fixture(scope="module")
def model():
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # tables held beyond their range
        return fe_model(layout(turbine), elements_per_field=2, max_element_length=0.05)


def full_roots(model, spin: float, top: float = TOP) -> np.ndarray:
    """The whirling roots (Re omega > 0) below ``top`` of the dense doubled eigen-solve."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        omega = whirl_eigenvalues(model, spin).omega
    return omega[(omega.real > 1e-6 * np.abs(omega)) & (omega.real < top)]


def test_the_basis_is_mass_orthonormal(model):
    # An invariant of the Rayleigh-Ritz step: Phi^T M Phi = I to round-off.
    basis = reduced_basis(model, TOP, 0.5 * TOP)
    gram = basis.T @ model.M @ basis
    assert np.allclose(gram, np.eye(basis.shape[1]), atol=1e-10)


def test_the_real_form_has_the_doubled_forms_roots(model):
    # T^-1 X T with T = [[I, jI], [I, -jI]] is a similarity: the same eigenvalues; and
    # real for a real rotor's K, M and damping with the gyroscopic term.
    m = 3
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(m, m)) + 1j * rng.normal(size=(m, m)), rng.normal(size=(m, m))
    doubled = np.block([[a, b + 1j * b], [(b + 1j * b).conj(), a.conj()]])
    identity = np.eye(m)
    T = np.block([[identity, 1j * identity], [identity, -1j * identity]])
    expected = np.linalg.inv(T) @ doubled @ T
    assert np.allclose(expected.imag, 0.0, atol=1e-13)
    assert np.allclose(real_form(doubled[None])[0], expected.real, atol=1e-13)


@pytest.mark.parametrize("spin", [0.0, 41.0, 600.0, 1200.0, 1600.0])
def test_reduced_roots_match_the_full_model(model, spin):
    # The reduction keeps the modes up to twice the top, plus the supports' static
    # deflections: measured at most 1.4e-4 relative (the roots near the top are the
    # least accurate; 8e-4 at 5000 rad/s with a top of 5242), 1e-6 at low speed.
    # Tolerance 2e-3: above the largest seen on any top.
    basis = reduced_basis(model, TOP, 0.5 * TOP)
    reduced = whirl_roots(model, basis, np.array([spin]))[0]
    reduced = reduced[np.isfinite(reduced)]
    for root in full_roots(model, spin):
        assert np.min(np.abs(reduced - root)) <= 2e-3 * abs(root), root


@pytest.mark.parametrize("top", [TOP, 5242.4])
def test_every_crossing_is_a_root_of_the_full_model_on_the_1x_line(model, top):
    # At each crossing's spin the dense model has a root omega = Omega + j eta: measured
    # within 5e-4 relative (the reduction's error near the top of 5242 rad/s, what
    # critical_speeds(count=4) searches); tolerance 2e-3. (5242: the journals' two
    # heavily damped modes, the first backward one and four more.)
    speed, eta = synchronous_crossings(model, top)
    assert speed.size >= (3 if top == TOP else 7)
    assert np.all(np.diff(speed) > 0) and np.all((speed > 0) & (speed < top))
    for spin, decay in zip(speed, eta, strict=True):
        root = spin + 1j * decay
        assert np.min(np.abs(full_roots(model, spin, top) - root)) <= 2e-3 * abs(root)


def test_a_close_pair_of_crossings_stays_two(model):
    # The two journals' heavily damped modes cross the 1X line 0.84 rad/s apart near
    # 41 rad/s (below the tables, held): two crossings, one per branch, each a root of
    # the full model (the pairing of all roots together keeps the branches apart).
    speed, eta = synchronous_crossings(model, TOP)
    low = speed < 100.0
    assert low.sum() == 2
    assert np.diff(speed[low])[0] > 0.1
    for spin, decay in zip(speed[low], eta[low], strict=True):
        root = spin + 1j * decay
        assert np.min(np.abs(full_roots(model, spin) - root)) <= 1e-5 * abs(root)


def test_models_with_pedestals_are_not_reduced():
    rotor = rb.load_model(EXAMPLES / "friswell_pedestals.toml")
    assert synchronous_crossings(fe_model(layout(rotor)), 1000.0) is None
