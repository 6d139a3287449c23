"""Stresses against statics: a light shaft on rigid supports under a point force."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import rotorbeam as rb

from conftest import EXAMPLES


def test_stresses_of_a_simply_supported_shaft_match_statics():
    # A nearly massless hollow shaft (rho = 1e-8 kg/m^3) pinned at both ends carries the
    # unbalance force F of a massless disk at mid-span. Its inertia forces, rho S omega^2
    # times the integral of W, are ~1e-14 of F, so the shear force and moment are the
    # static ones: Q = F/2, M = F x / 2 left of the load. Tolerance 1e-9 relative.
    material = rb.Material.from_constants(E=210e9, nu=0.3, rho=1e-8)
    d, d_in, length = 0.04, 0.025, 1.0
    unbalance, speed = 2e-4, 50.0
    mass = 1e-12
    rotor = rb.Rotor(
        segments=(rb.Segment(length, d, material, inner_diameter=d_in),),
        disks=(rb.Disk(0.5, mass, eccentricity=unbalance / mass),),
        bearings=(rb.Bearing(0.0, math.inf), rb.Bearing(length, math.inf)),
    )
    result = rb.shaft_stresses(rotor, speed)
    force = unbalance * speed**2
    x = result.x
    moment = np.where(x <= 0.5, force * x / 2, force * (length - x) / 2)
    area = math.pi * (d**2 - d_in**2) / 4
    modulus = math.pi * (d**4 - d_in**4) / (32 * d)
    np.testing.assert_allclose(result.moment, moment, rtol=0, atol=1e-9 * moment.max())
    np.testing.assert_allclose(result.shear, force / 2, rtol=1e-9)
    np.testing.assert_allclose(result.sigma, moment / modulus, rtol=0, atol=1e-9 * force / modulus)
    np.testing.assert_allclose(result.tau, force / 2 / area, rtol=1e-9)
    reduced = np.sqrt((moment / modulus) ** 2 + 3 * (force / 2 / area) ** 2)
    np.testing.assert_allclose(result.reduced, reduced, rtol=1e-9)
    assert result.x_max == pytest.approx(0.5)
    assert result.max_reduced == pytest.approx(reduced.max(), rel=1e-9)
    # Both sides of the loaded station are sampled.
    assert np.count_nonzero(np.isclose(x, 0.5)) == 2


def test_stress_jumps_at_a_section_change(paper_rotor):
    # At x = 0.2 m the diameter steps from 20 to 40 mm: the moment is continuous there
    # (no item) while the bending stress drops by the ratio of section moduli, 8.
    result = rb.shaft_stresses(paper_rotor, 437.0)
    left = np.flatnonzero(np.isclose(result.x, 0.2) & (result.side == -1))[0]
    right = np.flatnonzero(np.isclose(result.x, 0.2) & (result.side == 1))[0]
    assert result.moment[right] == pytest.approx(result.moment[left], rel=1e-10)
    assert result.sigma[left] / result.sigma[right] == pytest.approx(8.0, rel=1e-12)


@pytest.mark.parametrize("name", ["kandouci2024.toml", "kandouci2024_c2000.toml"])
def test_largest_reduced_stress_at_many_speeds_is_that_of_each_speed(name):
    # One batched solve at several speeds against shaft_stresses at each speed alone
    # (the same positions, states solved speed by speed in the compiled loop or the
    # sweep): equal to round-off, 1e-12.
    from rotorbeam.analysis.stress import largest_reduced_stress

    rotor = rb.load_model(EXAMPLES / name)
    speeds = np.array([300.0, 440.0, 1070.0, 2500.0])
    each = [rb.shaft_stresses(rotor, s).max_reduced for s in speeds]
    np.testing.assert_allclose(largest_reduced_stress(rotor, speeds), each, rtol=1e-12)


def test_largest_reduced_stress_on_anisotropic_supports_is_that_of_each_speed():
    from rotorbeam.analysis.stress import largest_reduced_stress

    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    bearings = tuple(
        rb.Bearing(b.x, kyy=1e7, kzz=4e6, kyz=1e5, kzy=-1e5, cyy=2000.0, czz=2000.0)
        for b in rotor.bearings
    )
    rotor = dataclasses.replace(rotor, bearings=bearings)
    assert not rb.layout(rotor).isotropic
    speeds = np.array([350.0, 900.0, 2000.0])
    each = [rb.shaft_stresses(rotor, s).max_reduced for s in speeds]
    np.testing.assert_allclose(largest_reduced_stress(rotor, speeds), each, rtol=1e-12)
