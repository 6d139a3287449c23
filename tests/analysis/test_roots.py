"""The shared root machinery (rotorbeam.analysis.roots) on functions with known zeros."""

from __future__ import annotations

import numpy as np
import pytest

from rotorbeam.analysis.roots import (
    log_derivative,
    newton_log,
    refine_brackets,
    winding_number,
    zoom_maximum,
)
from rotorbeam.errors import RotorbeamError


def _polynomial(zeros: np.ndarray):
    """``ln p`` of the monic polynomial with these zeros, for points ``z``."""

    def log_p(z: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):  # ln 0 = -inf at a zero hit exactly
            return np.log(z[:, None] - zeros[None, :]).sum(axis=1)

    return log_p


def test_refine_brackets_finds_known_roots_to_round_off_in_few_evaluations():
    # Brackets of every kind at once: narrow ones around a root (as the seeds of a
    # critical speed search give: 3e-4 relative), wide ones with the root far from the
    # middle, one with an exact zero at an end, one reversed (lower > upper), and a
    # steep function whose secant start is poor. Tolerance 4 ulps relative: the
    # refinement stops at a step of 1e-14 of an interpolation converging with order
    # 1.8, whose error is then far below the step.
    roots = np.array([1.0, 2.0, np.pi, np.sqrt(2.0), 0.5, 7.0])
    lower = np.array([1.0 - 3e-4, 1.2, 3.1, 1.0, 0.5, 9.0])
    upper = np.array([1.0 + 3e-4, 2.7, 3.2, 1.5, 0.9, 6.5])
    calls = []

    def f(x, index):
        calls.append(x.size)
        r = roots[index]
        # Index 4: exp(10 (x - r)) - 1, steep and convex; the others a cubic through r.
        return np.where(index == 4, np.expm1(10 * (x - r)), (x - r) * (1 + (x - r) ** 2) * (x + 3))

    found = refine_brackets(f, lower, upper)
    np.testing.assert_allclose(found, roots, rtol=1e-15, atol=0)
    # One evaluation a bracket and step: at most 8 steps for these (a bisection where
    # the bracket does not halve), 3 for the narrow bracket.
    assert len(calls) <= 9
    narrow = []
    refine_brackets(lambda x, i: (narrow.append(x.size), f(x, i))[1], lower[:1], upper[:1])
    assert len(narrow) <= 4 and sum(narrow) <= 4


def test_refine_brackets_bisects_a_function_the_interpolation_cannot_follow():
    # sign(x - r) |x - r|^0.1 is continuous with an infinite slope at its root, which
    # defeats every interpolation: the bracket must still close on it by bisection.
    # Tolerance: the bracket's end rule (a few ulps), 1e-15 relative.
    root = 0.3

    def f(x, index):
        return np.sign(x - root) * np.abs(x - root) ** 0.1

    found = refine_brackets(f, np.array([0.0]), np.array([1.0]))
    np.testing.assert_allclose(found, [root], rtol=1e-15)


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


def _inside(zeros, low, high):
    return int(
        (
            (zeros.real > low.real)
            & (zeros.real < high.real)
            & (zeros.imag > low.imag)
            & (zeros.imag < high.imag)
        ).sum()
    )


@pytest.mark.parametrize("seed", range(5))
def test_deflated_count_is_the_same_whatever_is_divided_out(seed):
    # The count with known points divided out must equal the zeros inside, exactly (an
    # integer), whether the known points are all the zeros, only some of them (a zero
    # left out 1e-4 from a known one, one pressed against the bottom edge), points that
    # are no zeros at all (a pole of the deflated function, inside and outside), or
    # zeros known only to 1e-9.
    rng = np.random.default_rng(seed)
    zeros = rng.uniform(-1.2, 1.2, 12) + 1j * rng.uniform(-0.2, 1.2, 12)
    zeros[:3] = zeros[:3].real + 1j * rng.uniform(-1e-3, 1e-3, 3)
    zeros[3] = zeros[4] + 1e-4 * np.exp(2j * np.pi * rng.uniform())
    low, high = complex(-1, 0), complex(1, 1)
    exact = _inside(zeros, low, high)
    spurious = np.array([0.1 + 0.5j, -0.7 + 0.3j, 1.5 + 0.5j])
    cases = {
        "all": zeros,
        "some": zeros[4:],
        "spurious": np.concatenate([zeros[5:], spurious]),
        "inexact": zeros * (1 + 1e-9),
    }
    for name, known in cases.items():
        count, resolved = winding_number(_polynomial(zeros), (low, high), known=known)
        assert resolved, name
        assert count == exact, name


def test_deflation_spares_the_samples_next_to_known_zeros():
    # Zeros 1e-4 above the bottom edge turn the phase of f by pi within a few 1e-4 of
    # it, and the sampling must follow that; with those zeros divided out it need not.
    # The counts are equal (exact) and the deflated one uses fewer than half the
    # samples (measured: 66 against 330, the derivative points included).
    zeros = np.array([-0.5 + 1e-4j, 0.2 + 1e-4j, 0.6 + 2e-4j, 0.1 + 0.5j])
    low, high = complex(-1, 0), complex(1, 1)
    used = {}
    for name, known in (("plain", None), ("deflated", zeros)):
        samples = []
        log_p = _polynomial(zeros)

        def counting(z, log_p=log_p, samples=samples):
            samples.append(z.size)
            return log_p(z)

        count, resolved = winding_number(counting, (low, high), known=known)
        assert resolved and count == 4
        used[name] = sum(samples)
    assert used["deflated"] < 0.5 * used["plain"]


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


def test_newton_log_takes_the_secant_once_close(monkeypatch):
    # Starts within 1.4e-4 of three zeros: the first step needs the forward difference
    # (2 evaluations a root), the next ones take the secant through the last two points
    # (1 each). The roots are as exact as with forward differences only (1e-11, as
    # above), with 12 evaluations instead of 18 (measured).
    import rotorbeam.analysis.roots as roots_module

    zeros = np.array([1.0 + 0.5j, -2.0 + 0.1j, 3.0 + 2.0j])
    log_p = _polynomial(zeros)
    used = {}
    for name, secant in (("secant", roots_module.SECANT_STEP), ("difference", 0.0)):
        monkeypatch.setattr(roots_module, "SECANT_STEP", secant)
        points = []

        def counting(z, index, points=points):
            points.append(z.size)
            return log_p(z)

        roots, converged = newton_log(counting, zeros * (1 + 1e-4 * (1 + 1j)))
        assert converged.all()
        np.testing.assert_allclose(roots, zeros, rtol=1e-11)
        used[name] = sum(points)
    assert used["secant"] <= 4 * zeros.size < used["difference"]


def test_newton_log_trust_region_lets_close_starts_travel():
    # Two close zeros (0.5 apart) and starts 2 away from them: the step cap of a third
    # of the starts' spacing (0.167) would need 12 capped steps just to get there (17
    # iterations in all, measured with a cap that does not grow); with the cap growing
    # where the Newton model proves right, each start reaches its own zero within 13
    # (12 with forward differences only; the secant of the last steps costs one more
    # iteration and two fewer evaluations). Tolerance as above (1e-11 relative).
    zeros = np.array([10.0 + 0.0j, 10.5 + 0.0j])
    starts = zeros + 2.0j
    log_p = _polynomial(zeros)
    roots, converged = newton_log(
        lambda z, index: log_p(z), starts, max_step=0.5 / 3, max_iterations=13
    )
    assert converged.all()
    np.testing.assert_allclose(roots, zeros, rtol=1e-11)


# --- zoom_maximum: the peak reader's maximiser ---------------------------------------

#: A single-degree-of-freedom resonance: k = 1e7 N/m, m = 10 kg, one window per damping
#: ratio (light to heavy), off-centre so that the maximum is not a sample of the first pass.
SDOF_K, SDOF_M = 1e7, 10.0
SDOF_ZETA = np.array([1e-4, 1e-3, 1e-2, 0.05, 0.2])


def _sdof():
    """``|1 / (k - m w^2 + i c w)|`` in each window, its peak speeds and amplitudes
    (closed form: ``w_p = w_n sqrt(1 - 2 zeta^2)``, ``|H|_max = 1 / (2 k zeta sqrt(1 -
    zeta^2))``), the windows, and a counter of the calls."""
    k, m, zeta = SDOF_K, SDOF_M, SDOF_ZETA
    c = 2 * zeta * np.sqrt(k * m)
    calls = []

    def amplitude(w: np.ndarray) -> np.ndarray:
        calls.append(w.size)
        w = np.asarray(w, dtype=float).reshape(zeta.size, -1)
        return (1.0 / np.abs(k - m * w**2 + 1j * c[:, None] * w)).ravel()

    wn = np.sqrt(k / m)
    speed = wn * np.sqrt(1 - 2 * zeta**2)
    peak = 1.0 / (2 * k * zeta * np.sqrt(1 - zeta**2))
    lower, upper = wn * (1 - 5.2 * zeta), wn * (1 + 3.2 * zeta)
    return amplitude, speed, peak, lower, upper, calls


def test_brent_maximum_of_a_resonance_matches_the_closed_form():
    # With flatness = 1e-12 the amplitude at the speed found is the peak amplitude to
    # 1e-12 (relative; the stopping rule's bound), plus the rounding of two evaluations
    # of |H| (4 eps). Near the peak |H| falls by (dw / w_p)^2 / (2 zeta^2) (relative,
    # to leading order in zeta), so that bound puts the speed within zeta sqrt(2e-12);
    # the tolerance doubles it for the higher-order terms at zeta = 0.2.
    amplitude, speed, peak, lower, upper, calls = _sdof()
    x, interior = zoom_maximum(amplitude, lower, upper, method="brent", flatness=1e-12)
    assert interior.all()
    eps = np.finfo(float).eps
    defect = 1 - amplitude(x) / peak
    assert np.all(defect <= 1e-12 + 4 * eps)
    assert np.all(np.abs(x / speed - 1) <= 2 * SDOF_ZETA * np.sqrt(2e-12))


def test_brent_maximum_beats_a_dense_sweep_and_the_grid_in_calls():
    # A dense sweep of 100001 points over each window: its best sample lies within one
    # spacing of the maximum found, and is no higher than the amplitude there (to the
    # flatness, 1e-12, and the rounding, 4 eps). Every iteration is one call for all
    # windows, and fewer calls than the grid zoom's (13 here) reach the peak: 9 measured,
    # 12 allowed.
    amplitude, speed, peak, lower, upper, calls = _sdof()
    x, _ = zoom_maximum(amplitude, lower, upper, method="brent", flatness=1e-12)
    brent_calls = len(calls)
    t = np.linspace(0.0, 1.0, 100001)
    dense = lower[:, None] + (upper - lower)[:, None] * t[None, :]
    values = amplitude(dense.ravel()).reshape(dense.shape)
    best = dense[np.arange(dense.shape[0]), values.argmax(axis=1)]
    spacing = (upper - lower) / (t.size - 1)
    assert np.all(np.abs(best - x) <= spacing)
    eps = np.finfo(float).eps
    assert np.all(values.max(axis=1) <= amplitude(x) * (1 + 1e-12 + 4 * eps))
    calls.clear()
    grid_x, _ = zoom_maximum(amplitude, lower, upper, method="grid")
    assert brent_calls <= 12 < len(calls)
    # The two methods agree to what the flatness allows (the bound above, both ways).
    assert np.all(np.abs(x / grid_x - 1) <= 4 * SDOF_ZETA * np.sqrt(2e-12))


def test_brent_maximum_of_a_kink_and_at_an_edge():
    # Not smooth: -|x - 0.3| has no parabola; the golden-section steps still converge,
    # to the position tolerance (the bracket half-width stops below 4 tolerance |x|).
    # A function rising to the window's end: not interior, and the edge is returned.
    def kink(x: np.ndarray) -> np.ndarray:
        return -np.abs(x - 0.3)

    x, interior = zoom_maximum(kink, np.array([0.0, 0.29]), np.array([1.0, 0.5]), method="brent")
    assert interior.all()
    np.testing.assert_allclose(x, 0.3, rtol=4e-12, atol=0)
    for method in ("grid", "brent"):
        x, interior = zoom_maximum(lambda x: x, np.array([0.0]), np.array([1.0]), method=method)
        assert not interior[0]
        assert x[0] == 1.0


def test_zoom_maximum_options_are_checked():
    with pytest.raises(RotorbeamError, match="method = 'newton'"):
        zoom_maximum(np.sin, np.array([0.0]), np.array([3.0]), method="newton")
    with pytest.raises(RotorbeamError, match="flatness"):
        zoom_maximum(np.sin, np.array([0.0]), np.array([3.0]), flatness=1e-12)
