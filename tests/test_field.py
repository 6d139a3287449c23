"""The exact field solution: every basis state solves dS/dx = A S, in every regime,
including the degenerate points (omega -> 0, the Timoshenko cut-off)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import rotorbeam as rb
from rotorbeam.field import basis_displacements, basis_states, field_solution, state_scale

from conftest import steel


def stepped_rotor(beam: str = "timoshenko") -> rb.Rotor:
    material = steel()
    lengths = [0.1, 0.1, 0.4, 0.2, 0.2, 0.2]
    diameters = [0.02, 0.02, 0.04, 0.04, 0.03, 0.03]
    segments = [
        rb.Segment(
            length,
            diameter,
            material,
            inner_diameter=0.3 * diameter * (i % 2),
            shear_coefficient=0.75,
        )
        for i, (length, diameter) in enumerate(zip(lengths, diameters, strict=True))
    ]
    return rb.Rotor(
        segments=segments,
        bearings=[rb.Bearing(0.0, 1e8), rb.Bearing(1.2, 1e8)],
        beam=beam,
    )


def state_matrix(
    lay: rb.Layout, field: int, omega: complex, spin: float, length_scale: float
) -> np.ndarray:
    """dS/dx = A S from docs/theory.md section 3, in the solvers' dimensionless state."""
    a = 1.0 / lay.shear_stiffness[field]
    b = 1.0 / lay.bending_stiffness[field]
    c = lay.rho[field] * lay.area[field] * omega**2
    d = lay.rho[field] * (lay.rotary[field] * omega**2 - lay.polar[field] * spin * omega)
    A = np.array([[0, 1, a, 0], [0, 0, 0, b], [-c, 0, 0, 0], [0, -d, -1, 0]], dtype=complex)
    scale = state_scale(lay, np.array([length_scale]))[0]
    return A * scale[None, :] / scale[:, None]


# Points chosen to exercise every regime of the basis: the static limit, the power
# series, cosh/sinh pairs, bounded exponentials of large roots, backward whirl and
# complex (damped) frequencies, up to a hundred times the rotor's fourth mode.
OMEGAS = [1e-9, 1.0, 300.0, 437.0, 3000.0, -3000.0, 2e4, 1.2e5, 3e5 + 2e4j, -5000 + 300j]
SPINS = [0.0, 1.0, 300.0, 437.0, 3000.0, 3000.0, 1e4, 1e5, 3e5, 3000.0]


@pytest.mark.parametrize("beam", ["timoshenko", "rayleigh", "euler-bernoulli"])
@pytest.mark.parametrize("kind", ["bounded", "paper"])
def test_basis_solves_the_field_equations(beam, kind):
    # Reference: the exact propagator expm(A h) over a short step h = L/50, where it is
    # perfectly conditioned, applied to our state at xi; it must give our state at
    # xi + 1/50. Tolerance 1e-12 relative to each column's size: a few hundred
    # roundings in the exponentials and the matrix exponential.
    lay = rb.layout(stepped_rotor(beam))
    solution = field_solution(lay, np.array(OMEGAS), np.array(SPINS), kind=kind)
    n = lay.n_fields
    fields = np.arange(n)
    for xi in (0.0, 0.37, 0.98):
        here = basis_states(solution, np.full(n, xi), fields)
        there = basis_states(solution, np.full(n, xi + 0.02), fields)
        for i, (omega, spin) in enumerate(zip(OMEGAS, SPINS, strict=True)):
            if kind == "paper" and abs(omega) > 1e5:
                continue  # the paper's basis overflows its own scale there; see solvers tests
            for e in fields:
                A = state_matrix(lay, e, omega, spin, solution.length_scale[i])
                step = scipy.linalg.expm(A * 0.02 * lay.length[e])
                expected = step @ here[i, e]
                size = np.abs(there[i, e]).max(axis=0)
                error = np.abs(expected - there[i, e]).max(axis=0) / size
                assert error.max() < 1e-12, (omega, e, xi, error)


def test_basis_is_independent_at_degenerate_points():
    # omega -> 0 (all four roots -> 0) and the Timoshenko cut-off frequency of each
    # field (one root pair through zero): the basis must stay finite and well
    # conditioned there, so that a sweep through these points gives finite numbers.
    lay = rb.layout(stepped_rotor())
    cutoff = np.sqrt(lay.shear_stiffness / (lay.rho * lay.rotary))
    omegas = np.concatenate([[0.0, 1e-300, 1e-12, 1e-6], cutoff, cutoff * (1 + 1e-12)])
    solution = field_solution(lay, omegas, np.zeros_like(omegas))
    n = lay.n_fields
    start = basis_states(solution, np.zeros(n), np.arange(n))
    assert np.all(np.isfinite(start))
    # Condition of the basis at the field's start: bounded by a modest number at these
    # points (the static ones are exactly the identity).
    condition = np.linalg.cond(start)
    assert condition.max() < 1e4
    np.testing.assert_allclose(start[0], np.broadcast_to(np.eye(4), start[0].shape), atol=1e-15)


def test_cutoff_is_where_a_root_pair_vanishes():
    lay = rb.layout(stepped_rotor())
    cutoff = np.sqrt(lay.shear_stiffness / (lay.rho * lay.rotary))
    solution = field_solution(lay, cutoff, np.zeros_like(cutoff))
    roots = np.abs(solution.P[np.arange(lay.n_fields), np.arange(lay.n_fields)])
    assert np.all(roots.min(axis=-1) < 1e-10 * roots.max(axis=-1))


def test_forward_and_backward_coincide_at_zero_spin():
    lay = rb.layout(stepped_rotor())
    omega = np.array([500.0, -500.0])
    solution = field_solution(lay, omega, np.zeros(2))
    np.testing.assert_allclose(solution.P[0], solution.P[1], rtol=1e-14)


def test_gyroscopic_term_enters_with_spin():
    lay = rb.layout(stepped_rotor())
    still = field_solution(lay, np.array([800.0]), np.array([0.0]))
    spinning = field_solution(lay, np.array([800.0]), np.array([800.0]))
    # delta = rho (I omega^2 - I_p Omega omega) L^2 / EI with I_p = 2 I: the sign flips.
    np.testing.assert_allclose(spinning.delta, -still.delta, rtol=1e-14)


def test_largest_wavenumber_of_euler_bernoulli_fields_is_the_closed_form():
    # Euler-Bernoulli without spin (the polar term stays in this model):
    # lambda^4 = rho A omega^2 L^4 / EI, so |lambda| / L = (rho A omega^2 / EI)^(1/4)
    # in every field; the largest is over the fields.
    from rotorbeam.field import largest_wavenumber

    lay = rb.layout(stepped_rotor("euler-bernoulli"))
    omega = np.array([50.0, 800.0, -3000.0])
    expected = ((lay.rho * lay.area)[None, :] * omega[:, None] ** 2 / lay.bending_stiffness) ** 0.25
    got = largest_wavenumber(lay, omega, np.zeros(3))
    np.testing.assert_allclose(got, expected.max(axis=1), rtol=1e-12)
    # And it is the one field_solution scales its length by (any beam, spin, damping).
    lay = rb.layout(stepped_rotor())
    omega, spin = np.array([300.0 + 5j, -2500.0, 9000.0]), np.array([0.0, 4000.0, 100.0])
    solution = field_solution(lay, omega, spin)
    np.testing.assert_array_equal(
        largest_wavenumber(lay, omega, spin),
        (np.abs(solution.lam) / lay.length[None, :, None]).max(axis=(1, 2)),
    )


@pytest.mark.parametrize("beam", ["timoshenko", "euler-bernoulli"])
def test_basis_displacements_are_the_displacement_row_of_the_basis_states(beam):
    # basis_displacements writes the W row alone (lam sinh(lam xi) for P xi shc(lam
    # xi), each form only where it is taken); it must give basis_states' row to a few
    # roundings: 1e-13 of each column's largest state, at every regime of OMEGAS (the
    # static limit and the power series included) and at field ends and inside.
    lay = rb.layout(stepped_rotor(beam))
    solution = field_solution(lay, np.array(OMEGAS), np.array(SPINS))
    assert solution.series.any() and solution.exponential.any() and (~solution.exponential).any()
    xi = np.tile([0.0, 0.013, 0.37, 0.5, 0.98, 1.0], lay.n_fields)
    fields = np.repeat(np.arange(lay.n_fields), 6)
    full = basis_states(solution, xi, fields)
    row = basis_displacements(solution, xi, fields)
    size = np.abs(full).max(axis=-2)
    assert np.all(np.abs(row - full[..., 0, :]) <= 1e-13 * size)
