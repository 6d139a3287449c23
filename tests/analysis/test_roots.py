"""The shared root machinery (rotorbeam.analysis.roots) on functions with known zeros."""

from __future__ import annotations

import numpy as np
import pytest

from rotorbeam.analysis.roots import log_derivative, newton_log, winding_number


def _polynomial(zeros: np.ndarray):
    """``ln p`` of the monic polynomial with these zeros, for points ``z``."""

    def log_p(z: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):  # ln 0 = -inf at a zero hit exactly
            return np.log(z[:, None] - zeros[None, :]).sum(axis=1)

    return log_p


def test_two_zeros_between_two_samples_near_a_side_are_counted():
    # Issue 12's whirl count at 242848 rad/s: two roots 12 rad/s apart, 4.6 rad/s above
    # the rectangle's bottom edge, fell between two samples 55 rad/s apart; the phase
    # turned by 2 pi between them and the count saw 0. Here the same geometry with a
    # polynomial (its zeros known exactly): the count must be exact, an integer, so
    # there is no tolerance.
    zeros = np.array([-52.6 + 0.0025j, -40.5 + 0.0063j, 975.6 + 3j, -3060 + 1.4j])
    corners = (complex(-4608.7, -4.6087), complex(4608.7, 4608.7))
    for points in (160, 400, 505):
        count, resolved = winding_number(_polynomial(zeros), corners, points=points)
        assert resolved
        assert count == 4


@pytest.mark.parametrize("seed", range(5))
def test_count_equals_the_zeros_inside_for_random_polynomials(seed):
    # Random zeros, some pressed against the sides (within 1e-3 of the box's size):
    # the winding number is an integer that must equal the zeros inside exactly.
    rng = np.random.default_rng(seed)
    zeros = rng.uniform(-1.2, 1.2, 12) + 1j * rng.uniform(-0.2, 1.2, 12)
    zeros[:3] = zeros[:3].real + 1j * rng.uniform(-1e-3, 1e-3, 3)  # at the bottom edge
    low, high = complex(-1, 0), complex(1, 1)
    inside = (zeros.real > -1) & (zeros.real < 1) & (zeros.imag > 0) & (zeros.imag < 1)
    count, resolved = winding_number(_polynomial(zeros), (low, high))
    assert resolved
    assert count == int(inside.sum())


def test_log_derivative_matches_the_closed_form():
    # p'/p = sum 1 / (z - z_k). The forward difference with h = 1e-8 scale has a
    # truncation error of about h |p''/p| / 2 (here ~1e-7 relative) and a rounding error
    # of about eps / h (~1e-8): tolerance 1e-6 relative.
    zeros = np.array([0.3 + 0.2j, -0.5 + 0.7j, 0.9 + 0.1j])
    z = np.array([0.0 + 0.0j, 1.0 + 1.0j, -1.0 + 0.5j])
    _, slope = log_derivative(_polynomial(zeros), z, 1.0)
    exact = (1.0 / (z[:, None] - zeros[None, :])).sum(axis=1)
    np.testing.assert_allclose(slope, exact, rtol=1e-6)


def test_newton_log_converges_to_the_zeros_all_at_once():
    # Starts within 5 % of each zero; the roots are found to the Newton tolerance
    # (1e-13 relative step; the polynomial is evaluated to ~1e-15): tolerance 1e-11.
    zeros = np.array([1.0 + 0.5j, -2.0 + 0.1j, 3.0 + 2.0j])
    log_p = _polynomial(zeros)
    roots, converged = newton_log(lambda z, index: log_p(z), zeros * 1.05)
    assert converged.all()
    np.testing.assert_allclose(roots, zeros, rtol=1e-11)


def test_newton_log_trust_region_lets_close_starts_travel():
    # Two close zeros (0.5 apart) and starts 2 away from them: the step cap of a third
    # of the starts' spacing (0.167) would need 12 capped steps just to get there;
    # with the cap growing where the Newton model proves right, each start reaches its
    # own zero within 12 iterations. Tolerance as above (1e-11 relative).
    zeros = np.array([10.0 + 0.0j, 10.5 + 0.0j])
    starts = zeros + 2.0j
    log_p = _polynomial(zeros)
    roots, converged = newton_log(
        lambda z, index: log_p(z), starts, max_step=0.5 / 3, max_iterations=12
    )
    assert converged.all()
    np.testing.assert_allclose(roots, zeros, rtol=1e-11)
