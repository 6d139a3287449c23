"""The shared rotor-aware search (rotorbeam.analysis.search) on functions with known roots."""

from __future__ import annotations

import numpy as np

from rotorbeam.analysis.search import roots_until_counted, seed_grid, sign_roots


def _cubic(x: np.ndarray, sign: np.ndarray) -> np.ndarray:
    # Line +1: roots 1, 1.0004, 3 (a close pair no uniform grid of 32 points resolves);
    # line -1: roots 2, 2.5.
    forward = (x - 1.0) * (x - 1.0004) * (x - 3.0)
    backward = (x - 2.0) * (x - 2.5)
    return np.where(sign > 0, forward, backward)


def test_sign_roots_finds_a_close_pair_from_its_dip():
    # The pair 1, 1.0004 lies between two samples (spacing 0.13): no sign change, only
    # a dip of |f|, where the opposite sign is looked for. Roots are refined to a few
    # ulps (refine_brackets): tolerance 1e-12 relative.
    grids = {"forward": np.linspace(0.0, 4.0, 32)[1:], "backward": np.linspace(0.0, 4.0, 32)[1:]}
    roots = sign_roots(_cubic, grids, {"forward": 1.0, "backward": -1.0})
    np.testing.assert_allclose(roots["forward"], [1.0, 1.0004, 3.0], rtol=1e-12)
    np.testing.assert_allclose(roots["backward"], [2.0, 2.5], rtol=1e-12)


def test_roots_until_counted_finds_both_roots_of_a_close_pair():
    # A close pair 1, 1 + 1e-6 leaves no sign change on the grid around the seeds (two
    # near 1: the count says two roots are there); the dip search or, failing it, the
    # densification near the seeds no root is close to must find both. Tolerance 1e-12
    # relative, as above.
    def f(x, sign):
        return (x - 1.0) * (x - (1.0 + 1e-6)) * (x - 3.0)

    seeds = np.array([0.999, 1.001, 3.0])
    grid = {"all": seed_grid(4.0, seeds)}
    roots = roots_until_counted(f, grid, {"all": 1.0}, {"all": seeds}, {"all": 4.0})["all"]
    np.testing.assert_allclose(roots, [1.0, 1.0 + 1e-6, 3.0], rtol=1e-12)


def test_seed_grid_brackets_each_seed():
    # Every seed is sampled with the offsets 3e-4 and 3e-3 either side (clipped to the
    # interval), so a root within 3e-3 of a seed (the seeding model's error is about
    # 1e-3) is bracketed. Exact arithmetic on the samples themselves: tolerance 0.
    grid = seed_grid(10.0, np.array([2.0, 9.9]))
    for seed in (2.0, 9.9):
        for offset in (3e-4, 3e-3):
            for point in (seed * (1 - offset), min(seed * (1 + offset), 10.0)):
                assert np.any(grid == point)
    assert grid.min() > 0 and grid.max() == 10.0


def _circulatory_rotor():
    """A uniform shaft on damped bearings with skew-symmetric (circulatory) stiffness
    and added mass."""
    import dataclasses

    import rotorbeam as rb

    from conftest import uniform_shaft

    shaft = uniform_shaft()
    bearings = (
        rb.Bearing(0.0, kyy=2e7, kzz=2e7, kyz=3e6, kzy=-3e6, cyy=900.0, czz=900.0),
        rb.Bearing(shaft.length, kyy=1e7, kzz=1e7, cyy=400.0, czz=400.0, myz=0.5, mzy=-0.5),
    )
    rotor = dataclasses.replace(shaft, bearings=bearings)
    assert rotor.isotropic and any(b.circulatory for b in bearings)
    return rotor


def test_damping_steps_interpolate_the_support_terms_exactly():
    # The homotopy's support terms at damping scale t, interpolated between t = 0 and
    # t = 1, against the layout of the rotor scaled by t itself: the same to rounding
    # (1e-14 relative: two or three operations on terms of one size), for damping and
    # a skew-symmetric (circulatory) stiffness and added mass.
    from rotorbeam.analysis.search import _scaled_supports
    from rotorbeam.layout import layout
    from rotorbeam.solvers.kernel import DeltaKernel
    from rotorbeam.supports import TERM_NAMES

    rotor = _circulatory_rotor()
    scaled = _scaled_supports(layout(rotor), "assembled")
    for t in (0.0, 0.25, 0.5, 0.875, 1.0):
        kernel = scaled(t)
        assert isinstance(kernel, DeltaKernel)
        direct = layout(rotor.scaled_nonconservative(t)).support_terms(np.zeros(1))
        for name in TERM_NAMES:  # (the coefficient arrays; nothing of this rotor moves)
            got, want = getattr(kernel.supports, name), getattr(direct, name)
            scale = max(np.abs(want).max(), 1e-300)
            assert np.abs(got - want).max() <= 1e-14 * scale, (t, name)
        assert kernel.supports.moving == direct.moving == ()


def test_layout_with_nonconservative_is_the_layout_of_the_scaled_rotor():
    # Layout.with_nonconservative scales the supports without placing the stations
    # again: it must equal the layout of rotor.scaled_nonconservative(t) exactly (the
    # same bearings, the same arithmetic), fields and support terms, for damping and
    # circulatory stiffness and added mass.
    import dataclasses

    from rotorbeam.layout import layout

    rotor = _circulatory_rotor()
    for t in (0.0, 0.3, 1.0):
        fast = layout(rotor).with_nonconservative(t)
        slow = layout(rotor.scaled_nonconservative(t))
        assert fast.supports == slow.supports
        spin = np.array([0.0, 100.0])
        for name in ("kd", "kc", "cd", "cc", "md", "mc"):
            np.testing.assert_array_equal(
                getattr(fast.support_terms(spin), name), getattr(slow.support_terms(spin), name)
            )
        for field in dataclasses.fields(fast):
            if field.name != "supports":
                np.testing.assert_array_equal(getattr(fast, field.name), getattr(slow, field.name))


def _paper_variant(k: float, c: float):
    import dataclasses

    import rotorbeam as rb

    from conftest import EXAMPLES

    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    bearings = tuple(dataclasses.replace(b, k=k, c=c) for b in rotor.bearings)
    return dataclasses.replace(rotor, bearings=bearings)


def test_damping_tangent_is_the_slope_of_the_root_path():
    # The homotopy's predictor, -J^-1 dG/dt, against the central difference of the
    # root path itself: the paper rotor's most strongly damped root followed (its
    # 6th forward critical speed, whose decay rate at half the damping is 1470 rad/s),
    # at t = 0.5 +- 1e-3 by Newton's method to 1e-12. The difference's error is
    # O(1e-6 |path''|), the tangent's forward differences (h = 1e-7 relative) leave
    # about 1e-5 of the slope: tolerance 1e-4 of the path's size per unit t.
    from rotorbeam.analysis.search import _damping_tangent, _scaled_supports, synchronous_newton
    from rotorbeam.layout import layout

    rotor = _paper_variant(1e8, 1e4)
    scaled = _scaled_supports(layout(rotor), "assembled")
    sign = np.array([1.0])
    speed, eta, ok = synchronous_newton(
        scaled(0.5),
        sign,
        np.array([10314.0]),
        np.array([1470.0]),
        solver="assembled",
        tolerance=1e-12,
    )
    assert ok.all()
    ends = []
    for t in (0.499, 0.501):
        s, e, ok = synchronous_newton(
            scaled(t), sign, speed, eta, solver="assembled", tolerance=1e-12
        )
        assert ok.all()
        ends.append((s[0], e[0]))
    slope = ((ends[1][0] - ends[0][0]) / 2e-3, (ends[1][1] - ends[0][1]) / 2e-3)
    rate = _damping_tangent(scaled, 0.5, sign, speed, eta, "assembled")
    size = np.hypot(speed[0], eta[0])
    assert abs(rate[0][0] - slope[0]) <= 1e-4 * size
    assert abs(rate[1][0] - slope[1]) <= 1e-4 * size
    assert abs(slope[1]) > 1e3  # the decay rate does move: the test has something to see
    # The homotopy's tangent from the Jacobian of Newton's last step (taken a step of at
    # most the tolerance, here 1e-6 relative, from the root): the same slope.
    start = (np.array([speed[0] * (1 + 1e-3)]), np.array([eta[0] * (1 - 1e-3)]))
    *_, last = synchronous_newton(
        scaled(0.5), sign, *start, solver="assembled", tolerance=1e-6, jacobian=True
    )
    reused = _damping_tangent(scaled, 0.5, sign, speed, eta, "assembled", jacobian=last)
    assert abs(reused[0][0] - slope[0]) <= 1e-4 * size
    assert abs(reused[1][0] - slope[1]) <= 1e-4 * size
    assert last[0][0] != speed[0]  # taken at Newton's last point, not at the root


def test_damping_homotopy_does_not_depend_on_its_steps(monkeypatch):
    # An exact path-following answer does not depend on the step: the paper rotor on
    # softer, more damped bearings (k = 1e7 N/m, c = 1000 N s/m), whose strongly damped
    # roots the homotopy follows, gives the same damped critical speeds with its steps
    # (1/2 down to 1/1024 of the damping) as with steps of at most 1/200 (and moves of at
    # most 2 %). Without the tangent predictor the large steps lost two of the roots.
    # Tolerance 1e-8 relative: both are Newton roots to 1e-12; a root of another path
    # differs by per cents.
    import rotorbeam as rb
    import rotorbeam.analysis.search as search

    rotor = _paper_variant(1e7, 1e3)
    coarse = rb.critical_speeds(rotor, count=8)
    monkeypatch.setattr(search, "LARGEST_DAMPING_STEP", 1 / 200)
    monkeypatch.setattr(search, "SMALLEST_DAMPING_STEP", 1 / 5000)
    monkeypatch.setattr(search, "MAX_MOVE", 0.02)
    fine = rb.critical_speeds(rotor, count=8)
    for direction in ("forward", "backward"):
        assert coarse.direction(direction).size == 8
        np.testing.assert_allclose(
            coarse.direction(direction), fine.direction(direction), rtol=1e-8
        )
