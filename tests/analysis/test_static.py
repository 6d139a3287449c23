"""Journal static loads: statics on two supports, the continuous beam on three."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.static import STANDARD_GRAVITY, journal_loads

from conftest import uniform_shaft

G = STANDARD_GRAVITY


def test_two_supports_are_statics():
    # A 1 m, 50 mm shaft (rho = 7810 kg/m^3: m_s = 7810 * pi/4 * 0.05^2 * 1 = 15.335 kg)
    # with a 10 kg disk at 0.3 m, on bearings at 0.1 and 0.9 m. Moments about the first
    # bearing: R2 * 0.8 = m_s g (0.5 - 0.1) + 10 g (0.3 - 0.1), so
    # R2 = (15.335 * 0.4 + 10 * 0.2) g / 0.8 = 10.168 g N and R1 = (25.335 - 10.168) g N.
    # The bearings' stiffness does not enter (two supports: statically determinate).
    disk = rb.Disk(0.3, mass=10.0)
    for k in (1e7, math.inf):
        rotor = uniform_shaft(disks=(disk,), bearings=(rb.Bearing(0.1, k=k), rb.Bearing(0.9, k=k)))
        loads = journal_loads(rotor)
        m_s = rotor.shaft_mass
        assert m_s == pytest.approx(7810 * math.pi / 4 * 0.05**2, rel=1e-12)
        r2 = (m_s * 0.4 + 10.0 * 0.2) * G / 0.8
        # 1e-12: a 6 x 6 linear solve of polynomials, exact to round-off.
        np.testing.assert_allclose(loads.load, [rotor.mass * G - r2, r2], rtol=1e-12)
        assert loads.weight == pytest.approx(rotor.mass * G, rel=1e-12)
        np.testing.assert_allclose(loads.mass, loads.load / G)


@pytest.mark.parametrize("beam", ["euler-bernoulli", "timoshenko"])
def test_three_supports_continuous_beam(beam):
    # Two equal spans of a uniform beam (L = 1 m in all) under its own weight q L, rigid
    # supports at the ends and the middle. The middle reaction R from compatibility of
    # the simply supported beam of span L: the midspan deflection under q,
    # 5 q L^4/(384 EI) + q L^2/(8 kappa G S), equals the one under R,
    # R L^3/(48 EI) + R L/(4 kappa G S). With a = EI/(kappa G S L^2) (0 for
    # Euler-Bernoulli): R / (q L) = (5/384 + a/8) / (1/48 + a/4); for a = 0 the classical
    # 10/16, the ends 3/16 each. Exact to round-off: 1e-12.
    rotor = uniform_shaft(
        beam=beam,
        pieces=2,
        bearings=(rb.Bearing(0.0, math.inf), rb.Bearing(0.5, math.inf), rb.Bearing(1.0, math.inf)),
    )
    s = rotor.segments[0]
    a = s.material.E * s.inertia / (s.kappa * s.material.G * s.area) if beam == "timoshenko" else 0
    middle = (5 / 384 + a / 8) / (1 / 48 + a / 4)
    loads = journal_loads(rotor)
    weight = rotor.mass * G
    ends = (1 - middle) / 2
    np.testing.assert_allclose(loads.load / weight, [ends, middle, ends], rtol=1e-12)
    if beam == "euler-bernoulli":
        assert middle == pytest.approx(10 / 16, rel=1e-15)
    else:  # shear flexibility moves load to the ends (a = 5.4e-4 here)
        assert middle < 10 / 16
    assert loads.load.sum() == pytest.approx(weight, rel=1e-12)


def test_bearings_sharing_a_position_share_its_load_and_errors():
    bearings = (rb.Bearing(0.0, k=1e7), rb.Bearing(0.0, k=2e7), rb.Bearing(1.0, k=1e7))
    loads = journal_loads(uniform_shaft(bearings=bearings))
    weight = uniform_shaft().mass * G
    # Symmetric: half the weight at x = 0, split between its two bearings (1e-12).
    np.testing.assert_allclose(loads.load, [weight / 4, weight / 4, weight / 2], rtol=1e-12)
    with pytest.raises(rb.RotorbeamError, match="gravity"):
        journal_loads(uniform_shaft(), gravity=-1.0)
