"""Property-based tests of the solvers: random valid rotors meet exact invariants.

Each property is exact in the mathematics, so the tolerances are round-off ones
(1e-9 relative: two independent root searches or solves of well-conditioned
systems agree to ~1e-12; the margin covers the worst conditioned random rotor).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rotorbeam as rb

STEEL = rb.Material.from_constants(E=210e9, nu=0.3, rho=7850.0)
SETTINGS = settings(
    max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck)
)


@st.composite
def rotors(draw):
    """A shaft of 1-3 segments on two bearings, with 0-2 unbalanced disks."""
    n = draw(st.integers(1, 3))
    lengths = [draw(st.floats(0.1, 0.6)) for _ in range(n)]
    diameters = [draw(st.floats(0.02, 0.08)) for _ in range(n)]
    segments = [rb.Segment(a, d, STEEL) for a, d in zip(lengths, diameters, strict=True)]
    total = math.fsum(lengths)
    disks = [
        rb.Disk(
            draw(st.floats(0.05, 0.95)) * total,
            draw(st.floats(1.0, 20.0)),
            draw(st.floats(0.005, 0.05)),
            draw(st.floats(0.005, 0.1)),
            eccentricity=1e-5,
            phase=draw(st.floats(0.0, 6.0)),
        )
        for _ in range(draw(st.integers(1, 2)))
    ]
    k = draw(st.floats(1e6, 1e9))
    c = draw(st.sampled_from([0.0, 500.0]))
    bearings = [rb.Bearing(0.0, k, c), rb.Bearing(total, k, c)]
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)


def _quiet(call):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        return call()


@SETTINGS
@given(rotors(), st.floats(0.2, 0.8))
def test_splitting_a_segment_changes_no_exact_answer(rotor, where):
    first = rotor.segments[0]
    halves = [
        rb.Segment(where * first.length, first.diameter, first.material),
        rb.Segment((1 - where) * first.length, first.diameter, first.material),
    ]
    split = rb.Rotor(
        segments=halves + list(rotor.segments[1:]), disks=rotor.disks, bearings=rotor.bearings
    )
    speeds = np.linspace(50.0, 3000.0, 7)
    x = [b.x for b in rotor.bearings] + [d.x for d in rotor.disks]
    a = _quiet(lambda: rb.unbalance_response(rotor, speeds, at=x))
    b = _quiet(lambda: rb.unbalance_response(split, speeds, at=x))
    assert np.all(np.isfinite(a.W))
    np.testing.assert_allclose(b.W, a.W, rtol=1e-9, atol=1e-9 * np.abs(a.W).max())


@SETTINGS
@given(rotors(), st.floats(0.01, 0.99))
def test_a_massless_disk_changes_nothing(rotor, where):
    ghost = rb.Disk(where * rotor.length, 0.0, 0.0, 0.0)
    with_ghost = rb.Rotor(
        segments=rotor.segments, disks=rotor.disks + (ghost,), bearings=rotor.bearings
    )
    speeds = np.linspace(50.0, 3000.0, 7)
    x = [d.x for d in rotor.disks]
    a = _quiet(lambda: rb.unbalance_response(rotor, speeds, at=x))
    b = _quiet(lambda: rb.unbalance_response(with_ghost, speeds, at=x))
    np.testing.assert_allclose(b.W, a.W, rtol=1e-9, atol=1e-9 * np.abs(a.W).max())


@SETTINGS
@given(rotors())
def test_a_mirrored_rotor_has_the_same_critical_speeds(rotor):
    length = rotor.length
    mirrored = rb.Rotor(
        segments=tuple(reversed(rotor.segments)),
        disks=tuple(
            rb.Disk(length - d.x, d.mass, d.Jd, d.Jp, d.eccentricity, d.phase) for d in rotor.disks
        ),
        bearings=tuple(rb.Bearing(length - b.x, b.k, b.c) for b in reversed(rotor.bearings)),
    )
    a = _quiet(lambda: rb.critical_speeds(rotor, count=2, method="undamped"))
    b = _quiet(lambda: rb.critical_speeds(mirrored, count=2, method="undamped"))
    np.testing.assert_allclose(b.forward, a.forward, rtol=1e-9)
    np.testing.assert_allclose(b.backward, a.backward, rtol=1e-9)


@SETTINGS
@given(rotors())
def test_forward_and_backward_whirl_coincide_at_zero_spin(rotor):
    whirl = _quiet(lambda: rb.whirl_frequencies(rotor, 0.0, count=2))
    np.testing.assert_allclose(whirl.forward.frequency, whirl.backward.frequency, rtol=1e-9)
    np.testing.assert_allclose(whirl.forward.log_dec, whirl.backward.log_dec, rtol=1e-7, atol=1e-9)
