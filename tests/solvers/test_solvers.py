"""Both solvers against an independent multiple-shooting reference, against each other,
and where the chain breaks down while the assembly stays exact."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.response import states_at, station_positions
from rotorbeam.solvers import solve
from rotorbeam.solvers.common import inverse_and_condition, null_vector

from conftest import steel, uniform_shaft
from reference import shooting_states


def station_states(rotor: rb.Rotor, omega, spin, force, solver: str) -> tuple[np.ndarray, ...]:
    """States left of stations 1..n and right of stations 0..n-1 (inside the shaft)."""
    lay = rb.layout(rotor)
    solution = solve(lay, omega, spin, force, solver=solver)
    n = lay.n_stations
    left = states_at(solution, lay.x[1:], -np.ones(n - 1, dtype=int))
    right = states_at(solution, lay.x[:-1], np.ones(n - 1, dtype=int))
    return left, right, solution


def shooting(rotor, omega, spin, force, steps=24):
    left, right = shooting_states(rotor, omega, spin, force, steps=steps)
    return left[1:], right[:-1]


def stubby_rotor() -> rb.Rotor:
    """Thick short segments: the Timoshenko cut-off of the 0.5 m segment is near 22 krad/s."""
    material = steel()
    segments = [
        rb.Segment(0.3, 0.30, material),
        rb.Segment(0.4, 0.50, material, inner_diameter=0.2),
        rb.Segment(0.3, 0.25, material),
    ]
    disks = [rb.Disk(0.3, 120.0, 3.0, 5.0, 1e-5, 0.3), rb.Disk(0.85, 60.0, 1.0, 1.8, 2e-5, 2.0)]
    bearings = [rb.Bearing(0.05, 5e9, 2e4), rb.Bearing(0.95, 5e9, 2e4)]
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)


@pytest.mark.parametrize("solver", ["assembled", "chain"])
def test_solvers_match_multiple_shooting(paper_rotor, solver):
    # The paper's rotor over its whole range, forward and backward whirl, at speeds
    # including 0 (static), its resonances and far above them. Tolerance 1e-10 relative
    # to the largest value of each state component at each speed for the assembly;
    # for the chain, which loses digits to the growth of its hyperbolic functions,
    # the error must stay within what its own condition number promises.
    lay = rb.layout(paper_rotor)
    speeds = np.array([0.0, 1e-3, 120.0, 437.0, 1067.0, 2500.0, 3352.0, 8000.0])
    for sign in (1.0, -1.0):
        force = lay.unbalance[None, :] * speeds[:, None] ** 2
        left, right, solution = station_states(paper_rotor, sign * speeds, speeds, force, solver)
        for i, speed in enumerate(speeds):
            ref_left, ref_right = shooting(paper_rotor, sign * speed, speed, force[i])
            size = np.abs(ref_right).max(axis=0) + 1e-300
            if solver == "assembled":
                tolerance = 1e-10
            else:
                tolerance = max(1e-12, 1e-14 * solution.condition[i])
                assert solution.condition[i] < 1e8 or speed > 4000.0
            assert np.all(np.abs(left[i] - ref_left).max(axis=0) <= tolerance * size), speed
            assert np.all(np.abs(right[i] - ref_right).max(axis=0) <= tolerance * size), speed


def test_assembled_exact_through_cutoff_and_zero():
    # A sweep through omega = 0 and through the Timoshenko cut-off frequency of a thick
    # segment (one root pair through zero) must give finite, exact numbers.
    rotor = stubby_rotor()
    lay = rb.layout(rotor)
    cutoffs = np.sqrt(lay.shear_stiffness / (lay.rho * lay.rotary))
    speeds = np.concatenate([[0.0, 1e-9], cutoffs[:2], cutoffs[:2] * (1 + 1e-9), [3e4]])
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    # Complex and non-synchronous points as well: whirl at a fraction of spin.
    omegas = np.concatenate([speeds, 0.5 * speeds[-3:] + 30j])
    spins = np.concatenate([speeds, speeds[-3:]])
    force = np.concatenate([force, force[-3:]])
    left, right, solution = station_states(rotor, omegas, spins, force, "assembled")
    assert np.all(np.isfinite(left)) and np.all(np.isfinite(right))
    for i in range(len(omegas)):
        ref_left, ref_right = shooting(rotor, omegas[i], spins[i], force[i], steps=40)
        size = np.abs(ref_right).max(axis=0) + 1e-300
        # 1e-9: the shooting reference itself carries ~1e-11 here.
        assert np.all(np.abs(right[i] - ref_right).max(axis=0) <= 1e-9 * size), i
        assert np.all(np.abs(left[i] - ref_left).max(axis=0) <= 1e-9 * size), i


def test_chain_equals_assembled_on_the_paper_rotor(paper_rotor):
    # The requirement: chain == assembled to 1e-9 relative over the paper's range.
    lay = rb.layout(paper_rotor)
    speeds = np.linspace(0.0, 4000.0, 801)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    _, a_right, a_solution = station_states(paper_rotor, speeds, speeds, force, "assembled")
    _, c_right, c_solution = station_states(paper_rotor, speeds, speeds, force, "chain")
    size = np.abs(a_right).max(axis=1, keepdims=True)
    assert np.abs(a_right - c_right).max() <= 1e-9 * size.max()
    assert np.all(np.abs(a_right - c_right) <= 1e-9 * size)
    # The characteristic determinants are the same function (up to round-off).
    ratio = np.exp(a_solution.log_abs_delta - c_solution.log_abs_delta)
    ratio = ratio * a_solution.delta_phase / c_solution.delta_phase
    np.testing.assert_allclose(ratio, 1.0, rtol=1e-9, atol=0)


def long_rotor(pieces: int = 40) -> rb.Rotor:
    material = steel()
    segments = [
        rb.Segment(0.25, 0.05 if i % 3 else 0.06, material, shear_coefficient=0.8)
        for i in range(pieces)
    ]
    length = 0.25 * pieces
    disks = [rb.Disk(length * f, 20.0, 0.1, 0.2, 1e-5, f) for f in (0.15, 0.4, 0.65, 0.9)]
    bearings = [rb.Bearing(length * f, 1e8, 500.0) for f in (0.0, 1 / 3, 2 / 3, 1.0)]
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)


def test_chain_breaks_down_on_a_long_rotor_and_says_so():
    # A 10 m rotor at 2000 rad/s: eps2 * length ~ 95, far past the ~30 where the
    # transfer chain has no digits left. The assembled answer matches the shooting
    # reference; the chain's is wrong, and it warns with its condition number.
    rotor = long_rotor()
    lay = rb.layout(rotor)
    speeds = np.array([200.0, 2000.0])
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    ref_left, ref_right = shooting(rotor, speeds[1], speeds[1], force[1], steps=8)
    _, right, solution = station_states(rotor, speeds, speeds, force, "assembled")
    size = np.abs(ref_right).max(axis=0)
    assert np.all(np.abs(right[1] - ref_right).max(axis=0) <= 1e-8 * size)
    assert solution.condition[1] < 1e8

    _, chain_right, chain = station_states(rotor, speeds, speeds, force, "chain")
    assert chain.condition[1] > 1e20  # the chain knows it has lost every digit
    error = np.abs(chain_right[1] - ref_right).max(axis=0) / size
    assert np.nanmax(np.where(np.isfinite(error), error, np.inf)) > 1e-2
    with pytest.warns(rb.RotorbeamWarning, match="chain .* ill-conditioned"):
        try:
            rb.unbalance_response(rotor, speeds, solver="chain")
        except rb.RotorbeamError as error:  # an overflow is reported, never returned
            assert "overflowed" in str(error)
            raise AssertionError("expected a warning, not an overflow, at 2000 rad/s") from None


@pytest.mark.filterwarnings("ignore:no disk has an eccentricity")  # the shaft is balanced
def test_chain_refuses_rigid_supports():
    rotor = uniform_shaft()
    with pytest.raises(rb.RotorbeamError, match="chain solver needs finite bearing stiffness"):
        rb.unbalance_response(rotor, [10.0], solver="chain")


def test_unknown_solver_is_rejected(paper_rotor):
    with pytest.raises(rb.RotorbeamError, match="solver = 'fem': must be one of"):
        rb.unbalance_response(paper_rotor, [10.0], solver="fem")


@pytest.mark.parametrize("solver", ["assembled", "chain"])
def test_splitting_segments_changes_nothing(paper_rotor, solver):
    # Splitting every segment into pieces (and the chain merging them back) must not
    # change an exact answer beyond round-off: 1e-11 relative (the chain's own
    # conditioning on this rotor allows ~1e-9, so compare it to itself).
    pieces = []
    for i, segment in enumerate(paper_rotor.segments):
        count = 1 + i % 3
        pieces += [
            rb.Segment(
                segment.length / count,
                segment.diameter,
                segment.material,
                shear_coefficient=segment.shear_coefficient,
            )
        ] * count
    split = rb.Rotor(segments=pieces, disks=paper_rotor.disks, bearings=paper_rotor.bearings)
    speeds = np.linspace(50.0, 4000.0, 80)
    a = rb.unbalance_response(paper_rotor, speeds, at=[0.1, 0.35, 0.6, 1.1], solver=solver)
    b = rb.unbalance_response(split, speeds, at=[0.1, 0.35, 0.6, 1.1], solver=solver)
    tolerance = 1e-11 if solver == "assembled" else 1e-8
    for name in ("W", "Psi", "Q", "M"):
        ours, theirs = getattr(a, name), getattr(b, name)
        assert np.abs(ours - theirs).max() <= tolerance * np.abs(ours).max(), name


def test_station_positions_cover_both_sides(paper_rotor):
    lay = rb.layout(paper_rotor)
    x, side = station_positions(lay)
    assert len(x) == 2 * lay.n_stations - 2
    assert side[0] == 0 and side[-1] == 0
    assert math.isclose(x[1], 0.1) and side[1] == -1 and side[2] == 1


def test_null_vector_by_inverse_iteration_is_the_smallest_singular_vector():
    # Reference: numpy's SVD. A random complex matrix made singular to rounding
    # (its smallest singular value set to 1e-14 of the largest) gets the SVD's null
    # vector from two steps of inverse iteration to 1e-12 (the iteration's error
    # shrinks as (sigma_min / sigma_2)^2; what is left is the rounding of a 48 x 48
    # inverse of condition 1e14, about 1e-16 x 48 per unit of the vector); a matrix
    # far from singular is no root, and gets the SVD's vector itself (the fallback).
    rng = np.random.default_rng(7)
    a = rng.standard_normal((3, 48, 48)) + 1j * rng.standard_normal((3, 48, 48))
    u, s, vh = np.linalg.svd(a)
    s[:2, -1] = 1e-14 * s[:2, 0]  # two singular to rounding, the third far from it
    m = (u * s[:, None, :]) @ vh
    inverse, condition = inverse_and_condition(m)
    x = null_vector(m, inverse)
    reference = null_vector(m)
    phase = np.sum(np.conj(reference) * x, axis=-1)
    np.testing.assert_allclose(np.abs(phase), 1.0, atol=1e-12)
    np.testing.assert_allclose(x, reference * phase[:, None], atol=1e-12)
    assert np.all(condition[:2] > 1e13) and condition[2] < 1e6
