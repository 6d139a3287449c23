"""Tests of rotorbeam.fem: the closed forms, the element matrices and exact static loads.

The convergence theory and the closed forms are in fem_cases.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.fem import (
    dynamic_matrix,
    element_matrices,
    fe_model,
)

from fem_cases import (
    EI,
    KGS,
    L_SHAFT,
    euler_bernoulli_frequency,
    rayleigh_critical,
    rayleigh_whirl,
    simply_supported,
    timoshenko_critical,
    timoshenko_whirl,
)


def test_closed_forms_reproduce_worked_instance_table():
    """The closed-form implementation gives closed_forms.md's table.

    Tolerance: half a unit of the last printed digit (5e-4 rad/s) plus 1e-9
    relative for round-off of the root polishing.
    """
    table = {
        0.0: (641.247, (640.753, 640.753), (639.053, 639.053), (2530.525, 2530.525)),
        1000.0: (641.247, (642.295, 639.215), (640.578, 637.531), (2536.410, 2524.651)),
        5000.0: (641.247, (648.498, 633.101), (646.714, 631.480), (2560.079, 2501.283)),
    }
    for spin, (eb, rayleigh, timo1, timo2) in table.items():
        computed = [
            (euler_bernoulli_frequency(1), eb),
            (rayleigh_whirl(1, spin)[0], rayleigh[0]),
            (rayleigh_whirl(1, spin)[1], rayleigh[1]),
            (timoshenko_whirl(1, spin)[0], timo1[0]),
            (timoshenko_whirl(1, spin)[1], timo1[1]),
            (timoshenko_whirl(2, spin)[0], timo2[0]),
            (timoshenko_whirl(2, spin)[1], timo2[1]),
        ]
        for value, printed in computed:
            assert abs(value - printed) <= 5e-4 + 1e-9 * printed, (spin, value, printed)


def test_closed_form_critical_speeds_are_whirl_roots():
    """A critical speed is a whirl frequency at spin = itself (or minus itself).

    Tolerance 1e-9 relative: both are polished polynomial roots (round-off ~1e-13).
    """
    for n in (1, 2):
        forward = timoshenko_critical(n, +1)
        backward = timoshenko_critical(n, -1)
        assert timoshenko_whirl(n, forward)[0] == pytest.approx(forward, rel=1e-9)
        assert timoshenko_whirl(n, backward)[1] == pytest.approx(backward, rel=1e-9)
        assert rayleigh_whirl(n, rayleigh_critical(n, +1))[0] == pytest.approx(
            rayleigh_critical(n, +1), rel=1e-9
        )
        assert rayleigh_whirl(n, rayleigh_critical(n, -1))[1] == pytest.approx(
            rayleigh_critical(n, -1), rel=1e-9
        )


def test_element_matrices_euler_bernoulli_limit():
    """With Phi = 0 the element matrices are the textbook Hermite-cubic ones.

    Tolerance 1e-14 relative: the same rational numbers, written differently.
    """
    L, ei, rs, ri = 0.3, 2.0, 1.5, 0.7
    K, Mt, Mr = element_matrices([L], [ei], [math.inf], [rs], [ri])
    k_ref = (
        ei
        / L**3
        * np.array(
            [
                [12, 6 * L, -12, 6 * L],
                [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                [-12, -6 * L, 12, -6 * L],
                [6 * L, 2 * L**2, -6 * L, 4 * L**2],
            ]
        )
    )
    mt_ref = (
        rs
        * L
        / 420
        * np.array(
            [
                [156, 22 * L, 54, -13 * L],
                [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                [54, 13 * L, 156, -22 * L],
                [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
            ]
        )
    )
    mr_ref = (
        ri
        / (30 * L)
        * np.array(
            [
                [36, 3 * L, -36, 3 * L],
                [3 * L, 4 * L**2, -3 * L, -(L**2)],
                [-36, -3 * L, 36, -3 * L],
                [3 * L, -(L**2), -3 * L, 4 * L**2],
            ]
        )
    )
    for got, ref in ((K[0], k_ref), (Mt[0], mt_ref), (Mr[0], mr_ref)):
        np.testing.assert_allclose(got, ref, rtol=1e-14, atol=1e-14 * np.abs(ref).max())


def _consistent_element(L, ei, kgs, rs, ri):
    """Element matrices integrated from the interdependent shape functions.

    ``W`` cubic, ``Psi = W' + (E I / k G S) W'''`` (the static Timoshenko solutions):
    ``K = int E I Psi'^2 + kGS (W' - Psi)^2``, ``M_t = int rho S W^2``, ``M_r = int rho I Psi^2``
    by 6-point Gauss quadrature (exact for these degree-6 polynomials).
    """
    g = ei / kgs

    def rows(x):
        w = np.array([1.0, x, x**2, x**3])
        dw = np.array([0.0, 1.0, 2 * x, 3 * x**2])
        psi = np.array([0.0, 1.0, 2 * x, 3 * x**2 + 6 * g])
        dpsi = np.array([0.0, 0.0, 2.0, 6 * x])
        return w, dw, psi, dpsi

    T = np.array([rows(0.0)[0], rows(0.0)[2], rows(L)[0], rows(L)[2]])
    Ti = np.linalg.inv(T)
    xg, wg = np.polynomial.legendre.leggauss(6)
    K = np.zeros((4, 4))
    Mt = np.zeros((4, 4))
    Mr = np.zeros((4, 4))
    for xq, wq in zip((xg + 1) * L / 2, wg * L / 2, strict=True):
        w, dw, psi, dpsi = rows(xq)
        K += wq * (ei * np.outer(dpsi, dpsi) + kgs * np.outer(dw - psi, dw - psi))
        Mt += wq * rs * np.outer(w, w)
        Mr += wq * ri * np.outer(psi, psi)
    return tuple(Ti.T @ A @ Ti for A in (K, Mt, Mr))


@pytest.mark.parametrize("phi", [0.05, 1.0, 9.0])
def test_element_matrices_match_interdependent_shape_functions(phi):
    """The closed-form element matrices are the consistent ones of the shape functions.

    Tolerance 1e-12 relative to the largest entry: the inverse of the 4x4 nodal
    map and the quadrature carry round-off of about cond(T) * eps.
    """
    L, ei, rs, ri = 0.3, 2.0, 1.5, 0.7
    kgs = 12.0 * ei / (phi * L**2)
    got = element_matrices([L], [ei], [kgs], [rs], [ri])
    for mine, ref in zip(got, _consistent_element(L, ei, kgs, rs, ri), strict=True):
        np.testing.assert_allclose(mine[0], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("beam", ["timoshenko", "rayleigh"])
def test_static_central_point_load_is_exact(beam):
    """D(0, 0) u = unit force at mid-span gives L^3/(48 EI) + L/(4 kGS) on any mesh.

    The element's shape functions are the exact static solutions, so the FE
    answer is exact. Tolerance 1e-12 relative: round-off of a dense solve, well
    above eps * cond(K) in practice (cond(K) ~ 1e6 on these meshes, but the load
    case is smooth) and far below any discretisation error (1e-3 for 2 elements).
    """
    shear = L_SHAFT / (4.0 * KGS) if beam == "timoshenko" else 0.0
    expected = L_SHAFT**3 / (48.0 * EI) + shear
    for n_elements in (2, 4, 6, 10, 16, 50):
        model = fe_model(simply_supported(beam), elements_per_field=n_elements)
        D = dynamic_matrix(model, 0.0, 0.0)[0]
        middle = n_elements // 2
        force = np.zeros(model.n_dof)
        force[model.w_dof[middle]] = 1.0
        W, _ = model.nodal(np.linalg.solve(D.real, force))
        assert model.x[middle] == pytest.approx(L_SHAFT / 2.0, abs=1e-15)
        assert W[middle] == pytest.approx(expected, rel=1e-12), n_elements


def test_static_off_centre_point_loads_are_exact():
    """A unit force at any node a of a 7-element mesh: W(a) = a^2 b^2/(3 EI L) + a b/(kGS L).

    Tolerance 1e-12 relative, as for the central load.
    """
    model = fe_model(simply_supported("timoshenko"), elements_per_field=7)
    D = dynamic_matrix(model, 0.0, 0.0)[0].real
    for node in range(1, model.n_nodes - 1):
        a = model.x[node]
        b = L_SHAFT - a
        force = np.zeros(model.n_dof)
        force[model.w_dof[node]] = 1.0
        W, _ = model.nodal(np.linalg.solve(D, force))
        expected = a**2 * b**2 / (3.0 * EI * L_SHAFT) + a * b / (KGS * L_SHAFT)
        assert W[node] == pytest.approx(expected, rel=1e-12), node
