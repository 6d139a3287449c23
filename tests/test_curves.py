"""The numbers behind drawn curves (rotorbeam.curves), each against a closed form."""

from __future__ import annotations

import numpy as np

from rotorbeam.curves import aligned_shape, branch_runs, orbit_points, unwrapped_phase


def test_unwrapped_phase_steps_over_undefined_points():
    """Round-off amplitudes and NaN leave gaps; the unwrapping steps over them."""
    phase = np.array([0.1, 3.0, -3.0, -2.0, np.nan, 2.0])
    amplitude = np.array([1.0, 1e-12, 1.0, 1.0, 1.0, 1.0])
    degrees = unwrapped_phase(phase, amplitude)
    assert np.isnan(degrees[[1, 4]]).all()
    # -3.0 follows 0.1 (the last defined), -2.0 follows it, 2.0 is 4 rad above: -2 pi.
    np.testing.assert_allclose(
        degrees[[0, 2, 3, 5]], np.degrees([0.1, -3.0, -2.0, 2.0 - 2 * np.pi]), rtol=1e-15
    )
    assert unwrapped_phase(phase[:, None]).shape == (6, 1)


def test_orbit_points_are_the_ellipse_of_the_complex_amplitudes():
    """``Y = a``, ``Z = -j b``: ``w_y = a cos(2 pi t)``, ``w_z = b sin(2 pi t)`` (a forward
    ellipse with semi-axes a along y and b along z). One complex product per point:
    round-off only, atol a few ulp of the amplitude."""
    a, b = 3e-5, 1e-5
    turns = np.linspace(0.0, 1.0, 17)
    wy, wz = orbit_points(a, -1j * b, turns)
    np.testing.assert_allclose(wy, a * np.cos(2 * np.pi * turns), rtol=0, atol=1e-20)
    np.testing.assert_allclose(wz, b * np.sin(2 * np.pi * turns), rtol=0, atol=1e-20)


def test_aligned_shape_turns_the_largest_point_real():
    """``W exp(-j arg W_max)``: the largest point real and positive, |W| unchanged."""
    W = np.array([0.5, 2.0, 1.0]) * np.exp(1j * np.array([0.3, 2.0, -1.0]))
    turned = aligned_shape(W)
    np.testing.assert_allclose(turned[1], 2.0, rtol=1e-15)
    np.testing.assert_allclose(np.abs(turned), np.abs(W), rtol=1e-15)
    np.testing.assert_allclose(turned, W * np.exp(-2j), rtol=1e-15)
    assert aligned_shape(np.zeros(0)).size == 0


def test_branch_runs_overlap_by_one_speed():
    """A run ends on the first speed of the next, so the drawn line stays unbroken; an
    empty whirl name is the branch's own direction."""
    whirl = np.array([["forward", ""], ["forward", ""], ["mixed", ""], ["backward", ""]])
    runs = [
        (b, name, (s.start, s.stop)) for b, name, s in branch_runs(whirl, ["forward", "backward"])
    ]
    assert runs == [
        (0, "forward", (0, 3)),
        (0, "mixed", (2, 4)),
        (0, "backward", (3, 4)),
        (1, "backward", (0, 4)),
    ]
    assert [(b, n) for b, n, _ in branch_runs(None, ["forward", "mixed"])] == [
        (0, "forward"),
        (1, "mixed"),
    ]
