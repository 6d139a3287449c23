"""Tests of the finite-element reference model (rotorbeam.fem).

The references are closed forms (``/work/shared/validation/closed_forms.md``),
implemented here independently of the library, and exact properties of the
Timoshenko element. Every tolerance says where it comes from.

Convergence of the Timoshenko element
-------------------------------------
The interdependent-interpolation element is built from the *static* solutions
of the Timoshenko equations, so inside an element the shear force is tied to the
curvature gradient, ``k G S gamma_h = -E I Psi_h''``, and the shear strain
``gamma_h`` is constant per element. A dynamic mode has a shear strain that varies
along the element (``k G S gamma' = -rho S omega^2 W``) and a moment equation
with the inertia term ``(rho I omega^2 - rho I_p Omega omega) Psi``, which the
static shape functions cannot carry. On fine meshes (``Phi = 12 E I / (k G S h^2)
>> 1``) the best fit of one element costs, per unit length,

    dE = h^2 / 12 * [ (rho S omega^2)^2 / (k G S) W^2 + (rho I omega^2 - rho I_p Omega omega)^2
                      / (E I) Psi^2 ]

so the frequency error of the Timoshenko element is ``C2 h^2 + O(h^4)``, not
``O(h^4)``: the asymptotic slope of ``log(error)`` against ``log(h)`` is 2. (For the
Rayleigh and Euler-Bernoulli beams, ``Phi = 0``, the shear strain vanishes
identically, the element is the cubic Hermite element and the slope is 4.) With
the exact mode ``W = sin(kn x)``, ``Psi = beta cos(kn x)``, ``beta = kn - rho S omega^2
/ (k G S kn)``, the first-order perturbation of ``u^T D(omega) u = 0`` turns ``dE``
into a relative frequency error ``C2 h^2`` (see :func:`_leading_h2_error`). The
tests check both statements: the raw error has slope 2 on fine meshes, and once
the derived ``C2 h^2`` is taken off, what remains has slope 4. That the
derived coefficient accounts for the error to O(h^4) is also the proof that the
element matrices (stiffness, translational and rotary mass, polar matrix) are
right: a wrong coefficient in any of them leaves an O(h^2) or O(1) remainder.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import (
    FEModel,
    count_critical_speeds_below,
    dynamic_matrix,
    element_matrices,
    fe_model,
    synchronous_critical_speeds,
    unbalance_response,
    whirl_eigenvalues,
)
from rotorbeam.layout import layout
from rotorbeam.model import Bearing, Disk, Material, Rotor, Segment

EPS = np.finfo(float).eps

# ---------------------------------------------------------------------------
# The closed_forms.md worked instance: simply supported uniform spinning shaft.
# ---------------------------------------------------------------------------
L_SHAFT = 1.0
D_SHAFT = 0.05
E_STEEL = 211e9
RHO_STEEL = 7810.0
NU = 0.3
KAPPA = 0.75
G_STEEL = E_STEEL / (2.0 * (1.0 + NU))
AREA = math.pi * D_SHAFT**2 / 4.0
INERTIA = math.pi * D_SHAFT**4 / 64.0
EI = E_STEEL * INERTIA
KGS = KAPPA * G_STEEL * AREA
RHO_S = RHO_STEEL * AREA
RHO_I = RHO_STEEL * INERTIA

STEEL = Material.from_constants(E=E_STEEL, nu=NU, rho=RHO_STEEL)


def simply_supported(beam: str = "timoshenko", *, shaft_gyroscopic: bool = True) -> Rotor:
    """The worked instance: two rigid supports at the ends, no disks."""
    return Rotor(
        segments=(Segment(L_SHAFT, D_SHAFT, STEEL, shear_coefficient=KAPPA),),
        bearings=(Bearing(0.0, math.inf), Bearing(L_SHAFT, math.inf)),
        beam=beam,
        shaft_gyroscopic=shaft_gyroscopic,
    )


def _real_roots(coefficients: np.ndarray) -> np.ndarray:
    """Real roots of a polynomial, each polished by Newton steps to round-off."""
    roots = np.roots(coefficients)
    roots = roots.real[np.abs(roots.imag) <= 1e-8 * np.abs(roots)]
    derivative = np.polyder(coefficients)
    for _ in range(3):
        roots = roots - np.polyval(coefficients, roots) / np.polyval(derivative, roots)
    return np.sort(roots)


def euler_bernoulli_frequency(n: int) -> float:
    """``omega_n = kn^2 sqrt(E I / (rho S))``, rad/s."""
    kn = n * math.pi / L_SHAFT
    return kn**2 * math.sqrt(EI / RHO_S)


def rayleigh_whirl(n: int, spin: float) -> tuple[float, float]:
    """Forward and backward (magnitude) whirl frequencies of the Rayleigh shaft, rad/s.

    ``(rho S + rho I kn^2) omega^2 - 2 rho I kn^2 Omega omega - E I kn^4 = 0``.
    """
    kn = n * math.pi / L_SHAFT
    a = RHO_S + RHO_I * kn**2
    b = -2.0 * RHO_I * kn**2 * spin
    c = -EI * kn**4
    plus = (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
    minus = c / (a * plus)  # product of the roots: no cancellation
    return plus, -minus


def rayleigh_critical(n: int, sign: int) -> float:
    """Rayleigh critical speed with ``Omega = sign * omega``, rad/s."""
    kn = n * math.pi / L_SHAFT
    return math.sqrt(EI * kn**4 / (RHO_S + RHO_I * kn**2 - 2.0 * sign * RHO_I * kn**2))


def _timoshenko_polynomial(n: int, linear: float, quadratic: float) -> np.ndarray:
    """``(kGS kn^2 - rho S w^2)(E I kn^2 + kGS + linear w + quadratic w^2) - (kGS kn)^2``."""
    kn = n * math.pi / L_SHAFT
    first = np.array([-RHO_S, 0.0, KGS * kn**2])
    second = np.array([quadratic, linear, EI * kn**2 + KGS])
    return np.polysub(np.polymul(first, second), [(KGS * kn) ** 2])


def timoshenko_whirl(n: int, spin: float) -> tuple[float, float]:
    """Forward and backward (magnitude) whirl frequencies of the Timoshenko shaft, rad/s.

    The quartic of closed_forms.md; mode ``n`` of the first spectrum is the root of
    smallest magnitude on each side.
    """
    roots = _timoshenko_polynomial(n, 2.0 * RHO_I * spin, -RHO_I)
    real = _real_roots(roots)
    return real[real > 0].min(), -real[real < 0].max()


def timoshenko_critical(n: int, sign: int) -> float:
    """Timoshenko critical speed with ``Omega = sign * omega``, rad/s."""
    real = _real_roots(_timoshenko_polynomial(n, 0.0, -RHO_I + 2.0 * sign * RHO_I))
    return real[real > 0].min()


def _leading_h2_error(n: int, omega: float, spin: float, *, sync: int = 0) -> float:
    """Leading relative frequency error ``C2 h^2 / h^2`` of the Timoshenko element.

    ``omega`` is the signed exact frequency; ``sync = +1 / -1`` for the forward /
    backward critical speed (``Omega = sync * omega`` moves with ``omega``), 0 for
    whirl at the fixed spin ``spin``. See the module docstring for ``dE``; with
    ``m = u^T M u``, ``g = u^T Gp u`` of the exact mode the root of
    ``E - omega^2 m + Omega omega g`` moves by ``dE / (2 omega m - Omega g)`` at fixed
    spin and by ``dE / (2 omega (m - sync g))`` along ``Omega = sync omega``.
    """
    kn = n * math.pi / L_SHAFT
    beta = kn - RHO_S * omega**2 / (KGS * kn)
    w2, psi2 = L_SHAFT / 2.0, beta**2 * L_SHAFT / 2.0  # integrals of W^2 and Psi^2
    m = RHO_S * w2 + RHO_I * psi2
    g = 2.0 * RHO_I * psi2
    moment = RHO_I * omega**2 - 2.0 * RHO_I * spin * omega
    dE = ((RHO_S * omega**2) ** 2 / KGS * w2 + moment**2 / EI * psi2) / 12.0
    if sync:
        return dE / (2.0 * omega**2 * (m - sync * g))
    return dE / (omega * (2.0 * omega * m - spin * g))


def _slope(h: np.ndarray, error: np.ndarray) -> float:
    """Least-squares slope of ``log|error|`` against ``log h``."""
    return float(np.polyfit(np.log(h), np.log(np.abs(error)), 1)[0])


# ---------------------------------------------------------------------------
# The closed forms themselves.
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# The element.
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# Convergence to the closed forms.
# ---------------------------------------------------------------------------

SPINS = (0.0, 1000.0, 5000.0)


def _whirl_errors(beam: str, meshes: tuple[int, ...]):
    """Relative errors of modes 1, 2, forward and backward, at each spin and mesh."""
    reference = rayleigh_whirl if beam == "rayleigh" else timoshenko_whirl
    errors = {}
    for n_elements in meshes:
        model = fe_model(simply_supported(beam), elements_per_field=n_elements)
        for spin in SPINS:
            whirl = whirl_eigenvalues(model, spin)
            forward = whirl.forward().natural_frequency
            backward = whirl.backward().natural_frequency
            for n in (1, 2):
                exact_f, exact_b = reference(n, spin)
                errors.setdefault((spin, n, +1), []).append(forward[n - 1] / exact_f - 1.0)
                errors.setdefault((spin, n, -1), []).append(backward[n - 1] / exact_b - 1.0)
    return {key: np.array(value) for key, value in errors.items()}


def test_rayleigh_whirl_converges_like_h4():
    """Rayleigh whirl frequencies (modes 1, 2, both directions, 3 spins): slope 4.

    Meshes of 4 to 32 elements. The FE frequencies lie above the exact ones
    (the element is conforming: Rayleigh-Ritz upper bounds at zero spin, and the
    errors stay positive with spin). Slope tolerance 0.15: the fit over four
    meshes still sees a little of the h^6 term on the coarsest one (the slopes
    measured are 3.968-3.992). Error on 32 elements below 2e-6 (measured up to 1.03e-6).
    """
    meshes = (4, 8, 16, 32)
    h = L_SHAFT / np.array(meshes)
    for key, error in _whirl_errors("rayleigh", meshes).items():
        assert np.all(error > 0.0), key
        assert _slope(h, error) == pytest.approx(4.0, abs=0.15), (key, error)
        assert error[-1] < 2e-6, key


def test_timoshenko_whirl_converges_like_h2_plus_derived_h4():
    """Timoshenko whirl frequencies (modes 1, 2, both directions, 3 spins).

    Error = C2 h^2 + O(h^4) with C2 derived in the module docstring. Checks:
    the raw error's slope between 32 and 64 elements is 2 within 0.1 (the
    h^4 part still adds up to 0.03 there: measured 2.015-2.032); the error minus
    C2 h^2, fitted over 8 to 64 elements, has slope 4 within 0.4 (measured
    3.99-4.28: at 5000 rad/s the h^4 and h^6 parts of mode 1 partly cancel on
    coarse meshes); and C2 h^2 is within 2 % of the whole error on 64 elements
    (measured 0.3-0.75 %).
    """
    meshes = (8, 16, 32, 64)
    h = L_SHAFT / np.array(meshes)
    for (spin, n, sign), error in _whirl_errors("timoshenko", meshes).items():
        omega = sign * timoshenko_whirl(n, spin)[0 if sign > 0 else 1]
        leading = _leading_h2_error(n, omega, spin) * h**2
        key = (spin, n, sign)
        assert _slope(h[-2:], error[-2:]) == pytest.approx(2.0, abs=0.1), (key, error)
        assert _slope(h, error - leading) == pytest.approx(4.0, abs=0.4), (key, error)
        assert error[-1] == pytest.approx(leading[-1], rel=0.02), key
        assert 0.0 < error[-1] < 1e-5, key


@pytest.mark.parametrize("direction", ["forward", "backward"])
def test_critical_speeds_converge(direction):
    """Synchronous critical speeds, modes 1, 2: Rayleigh slope 4, Timoshenko C2 h^2 + O(h^4).

    Meshes of 8 to 128 elements (the pencil solve is cheap). Rayleigh: slope 4
    within 0.15 over 4-32 elements (beyond, the errors reach 1e-11 where the
    eigh round-off, ~1e-13, starts to show; measured 3.968-3.992). Timoshenko: raw
    slope 2 within 0.05 between 64 and 128 elements (measured 2.008), remainder
    after C2 h^2 slope 4 within 0.15 over 8-64 elements (measured 4.000-4.007),
    C2 h^2 within 1 % of the error on 128 elements (measured 0.17-0.19 %).
    """
    sign = +1 if direction == "forward" else -1
    meshes = np.array([8, 16, 32, 64, 128])
    h = L_SHAFT / meshes
    rayleigh = [
        synchronous_critical_speeds(
            fe_model(simply_supported("rayleigh"), elements_per_field=m), direction=direction
        )[:2]
        for m in (4, 8, 16, 32)
    ]
    timo = [
        synchronous_critical_speeds(
            fe_model(simply_supported(), elements_per_field=m), direction=direction
        )[:2]
        for m in meshes
    ]
    h_r = L_SHAFT / np.array([4, 8, 16, 32])
    for n in (1, 2):
        error_r = np.array([c[n - 1] for c in rayleigh]) / rayleigh_critical(n, sign) - 1.0
        assert _slope(h_r, error_r) == pytest.approx(4.0, abs=0.15), (n, error_r)
        exact = timoshenko_critical(n, sign)
        error_t = np.array([c[n - 1] for c in timo]) / exact - 1.0
        leading = _leading_h2_error(n, exact, sign * exact, sync=sign) * h**2
        assert _slope(h[-2:], error_t[-2:]) == pytest.approx(2.0, abs=0.05), (n, error_t)
        assert _slope(h[:-1], (error_t - leading)[:-1]) == pytest.approx(4.0, abs=0.15)
        assert error_t[-1] == pytest.approx(leading[-1], rel=0.01), n


def test_euler_bernoulli_without_gyroscopic_moment_matches_closed_form():
    """Euler-Bernoulli with the shaft gyroscopic moment off: spin-independent omega_n.

    The Hermite-cubic element's frequency error is (kn h)^4 / 1440 to leading
    order (1.03e-6 for mode 1 on 16 elements); checked within 5 %: the next
    term is about (kn h)^2 = 0.04 times the leading one.
    """
    n_elements = 16
    model = fe_model(
        simply_supported("euler-bernoulli", shaft_gyroscopic=False), elements_per_field=n_elements
    )
    predicted = (math.pi / n_elements) ** 4 / 1440.0
    for spin in SPINS:
        whirl = whirl_eigenvalues(model, spin)
        for part in (whirl.forward(), whirl.backward()):
            error = part.natural_frequency[0] / euler_bernoulli_frequency(1) - 1.0
            assert error == pytest.approx(predicted, rel=0.05)


# ---------------------------------------------------------------------------
# Internal consistency: whirl vs critical speeds vs Sylvester counts.
# ---------------------------------------------------------------------------


def paper_rotor(*, k: float = 1e7, c: float = 2000.0) -> Rotor:
    """METHOD.md section 7's rotor: three disks with J_p = 2 J_d, three bearings."""
    steel = Material.from_constants(E=210e9, nu=0.3, rho=7900.0)
    lengths = (0.10, 0.10, 0.40, 0.20, 0.20, 0.20)
    diameters = (0.020, 0.020, 0.040, 0.040, 0.030, 0.030)
    segments = tuple(
        Segment(length, d, steel, shear_coefficient=0.75)
        for length, d in zip(lengths, diameters, strict=True)
    )
    disks = (
        Disk(0.1, 4.91, 0.0124, 0.0248, 1e-6, math.pi / 4),
        Disk(0.6, 4.77, 0.0124, 0.0248, 1e-6, math.pi / 4),
        Disk(1.0, 4.85, 0.0124, 0.0248, 1e-6, math.pi / 2),
    )
    bearings = (Bearing(0.0, k, c), Bearing(0.8, k, c), Bearing(1.2, k, c))
    return Rotor(segments=segments, disks=disks, bearings=bearings)


def test_forward_and_backward_whirl_coincide_at_zero_spin():
    """At zero spin the spectrum is symmetric: forward = backward, also with damping.

    K + s C + s^2 M is real at zero spin, so its eigenvalues come in conjugate
    pairs: omega and -conj(omega). Tolerance 1e-9 relative to the largest
    frequency kept, the eig round-off (~1e-13) with margin.
    """
    for model in (
        fe_model(simply_supported(), elements_per_field=8),
        fe_model(paper_rotor(), elements_per_field=2),
    ):
        whirl = whirl_eigenvalues(model, 0.0)
        forward, backward = whirl.forward(), whirl.backward()
        assert len(forward.s) == len(backward.s)
        scale = forward.natural_frequency.max()
        np.testing.assert_allclose(
            forward.natural_frequency, backward.natural_frequency, rtol=0, atol=1e-9 * scale
        )
        np.testing.assert_allclose(forward.damping_ratio, backward.damping_ratio, rtol=0, atol=1e-9)
        # Spinning splits them: the gyroscopic moment stiffens forward whirl.
        spinning = whirl_eigenvalues(model, 3000.0)
        assert spinning.forward().natural_frequency[0] > spinning.backward().natural_frequency[0]


def test_sylvester_count_matches_critical_speeds():
    """count_critical_speeds_below equals the number of critical speeds below each speed.

    Paper rotor (disks with J_p = 2 J_d, so M - Gp is indefinite and some forward
    modes have no critical speed). Exact integer equality; speeds closer than
    1e-6 relative to a critical speed are skipped (the count is ambiguous there).
    The number of forward critical speeds equals the number of positive
    eigenvalues of M - Gp (Sylvester's law for the pencil with K > 0).
    """
    model = fe_model(paper_rotor(), elements_per_field=2)
    speeds = np.geomspace(10.0, 1e6, 60)
    for direction, m_eff in (("forward", model.M - model.Gp), ("backward", model.M + model.Gp)):
        critical = synchronous_critical_speeds(model, direction=direction)
        assert np.all(np.diff(critical) > 0.0)
        assert len(critical) == int(np.sum(np.linalg.eigvalsh(m_eff) > 0.0))
        for speed in speeds:
            if np.min(np.abs(critical / speed - 1.0)) < 1e-6:
                continue
            expected = int(np.sum(critical < speed))
            assert count_critical_speeds_below(model, speed, direction=direction) == expected
    forward = synchronous_critical_speeds(model, direction="forward")
    backward = synchronous_critical_speeds(model, direction="backward")
    assert len(forward) < len(backward) == model.n_dof


def test_critical_speeds_and_whirl_roots_make_D_singular():
    """D(+-Omega_c, Omega_c) of the undamped model and D(omega_i, Omega) are singular.

    Smallest over largest singular value below 1e-10: an eigenvalue accurate to
    ~1e-13 relative leaves sigma_min / sigma_max ~ 1e-13 * (omega^2 |M| / |D|).
    """
    model = fe_model(paper_rotor().without_damping(), elements_per_field=2)
    for direction, sign in (("forward", 1.0), ("backward", -1.0)):
        critical = synchronous_critical_speeds(model, direction=direction)[:4]
        D = dynamic_matrix(model, sign * critical, critical)
        sigma = np.linalg.svd(D, compute_uv=False)
        assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10), direction
        # A critical speed is a whirl frequency at spin equal to it.
        for speed in critical:
            whirl = whirl_eigenvalues(model, speed)
            part = whirl.forward() if sign > 0 else whirl.backward()
            assert np.min(np.abs(part.natural_frequency / speed - 1.0)) < 1e-9
    damped = fe_model(paper_rotor(), elements_per_field=2)
    whirl = whirl_eigenvalues(damped, 2000.0)
    D = dynamic_matrix(damped, whirl.omega[:8], 2000.0)
    sigma = np.linalg.svd(D, compute_uv=False)
    assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10)


# ---------------------------------------------------------------------------
# Jeffcott rotor: unbalance response and damped whirl.
# ---------------------------------------------------------------------------

J_MASS = 50.0  # disk mass, kg
J_ECC = 1e-4  # eccentricity, m
J_PHASE = 0.3  # rad
J_KB = 5e4  # each bearing, N/m
J_ZETA = 0.05
J_K = 2.0 * J_KB
J_C = 2.0 * J_ZETA * math.sqrt(J_K * J_MASS)  # both bearings together, N s/m
J_WN = math.sqrt(J_K / J_MASS)
J_LENGTH = 0.4
J_DIAMETER = 0.1


def jeffcott_rotor() -> Rotor:
    """A very stiff, light shaft with a heavy disk at mid-span on soft damped bearings.

    The shaft is made of an artificial material, 100 times as stiff as steel and
    1e-5 times as dense, so that it is nearly a rigid massless link: shaft mass
    2.5e-4 kg against 50 kg, shaft stiffness 7e10 N/m against 1e5 N/m. The disk
    also has realistic J_d and J_p: at mid-span of a symmetric rotor the
    unbalance excites only the symmetric mode, in which the disk does not tilt.
    """
    link = Material.from_constants(E=100.0 * E_STEEL, nu=NU, rho=RHO_STEEL * 1e-5)
    shaft = Segment(J_LENGTH, J_DIAMETER, link, shear_coefficient=KAPPA)
    disk = Disk(J_LENGTH / 2.0, J_MASS, Jd=0.5, Jp=1.0, eccentricity=J_ECC, phase=J_PHASE)
    bearings = (Bearing(0.0, J_KB, J_C / 2.0), Bearing(J_LENGTH, J_KB, J_C / 2.0))
    return Rotor(segments=(shaft,), disks=(disk,), bearings=bearings)


def _jeffcott_ratios(rotor: Rotor) -> tuple[float, float]:
    """Shaft mass over disk mass, and bearing over shaft stiffness.

    Shaft stiffness at mid-span ``k_s = 1 / (L^3 / (48 E I) + L / (4 k G S))``.
    """
    segment = rotor.segments[0]
    material = segment.material
    flexibility = J_LENGTH**3 / (48.0 * material.E * segment.inertia) + J_LENGTH / (
        4.0 * segment.kappa * material.G * segment.area
    )
    return rotor.shaft_mass / J_MASS, J_K * flexibility


def _jeffcott_tolerance(rotor: Rotor, spin: np.ndarray) -> np.ndarray:
    """Relative deviation of the beam model from the Jeffcott rotor, to first order.

    The beam differs from the Jeffcott impedance ``Z = k - m Omega^2 + j c Omega``
    by (a) the shaft's mass, which moves (almost) rigidly with the disk on soft
    bearings: ``|dZ| <= m_s Omega^2``; (b) the shaft's flexibility ``1 / k_s`` in
    series with the bearings' impedance ``Z_b = k + j c Omega``:
    ``Z_b k_s / (Z_b + k_s) = Z_b - Z_b^2 / k_s + ...``, ``|dZ| <= |Z_b|^2 / k_s``.
    The response ``U Omega^2 / Z`` then changes by at most ``|dZ| / |Z|`` relative
    in amplitude and in phase (rad); a factor 2 covers the second-order terms
    and the discretisation (the element is exact statically; the shaft's own
    modes are 1e4 times higher).
    """
    mass_ratio, stiffness_ratio = _jeffcott_ratios(rotor)
    z_bearing = np.abs(J_K + 1j * J_C * spin)
    d_z = mass_ratio * J_MASS * spin**2 + z_bearing**2 * stiffness_ratio / J_K
    z = np.abs(J_K - J_MASS * spin**2 + 1j * J_C * spin)
    return 2.0 * d_z / z


def test_jeffcott_unbalance_response():
    """The disk's unbalance response is the Jeffcott closed form (amplitude and phase).

    |W| = e r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2), arg W = phase - atan2(2 zeta r, 1 - r^2),
    at r = 0.2 .. 3 and at the resonance and the peak, to the tolerance of
    :func:`_jeffcott_tolerance` (3.5e-6 .. 1.3e-4 relative here, largest at the
    resonance where |Z| = c Omega is smallest; the errors measured are about
    half of it: 3.2e-5 in amplitude, 6.4e-5 rad in phase at most).
    """
    rotor = jeffcott_rotor()
    model = fe_model(rotor, elements_per_field=2)
    r = np.concatenate([np.linspace(0.2, 3.0, 57), [1.0, 1.0 / math.sqrt(1 - 2 * J_ZETA**2)]])
    spin = r * J_WN
    response = unbalance_response(model, rotor, spin)
    disk_node = model.station_node[1]
    W = response.W[:, disk_node]
    amplitude = J_ECC * r**2 / np.sqrt((1 - r**2) ** 2 + (2 * J_ZETA * r) ** 2)
    phase = J_PHASE - np.arctan2(2 * J_ZETA * r, 1 - r**2)
    tolerance = _jeffcott_tolerance(rotor, spin)
    assert tolerance.max() < 2e-4
    assert np.all(np.abs(np.abs(W) / amplitude - 1.0) <= tolerance)
    phase_error = np.angle(W * np.exp(-1j * phase))
    assert np.all(np.abs(phase_error) <= tolerance)
    # The symmetric mode does not tilt the disk. Tolerance: round-off of the solve,
    # eps cond(D) |W| / L with cond(D) ~ 1e9 (stiff shaft on soft bearings).
    assert np.all(np.abs(response.Psi[:, disk_node]) <= 1e-6 * np.abs(W) / J_LENGTH)
    # The same answer from the layout and from the station unbalance array.
    for source in (layout(rotor), layout(rotor).unbalance):
        again = unbalance_response(model, source, spin)
        np.testing.assert_allclose(again.W, response.W, rtol=1e-14, atol=0)
    # The backward response (omega = -Omega, same force): the disk's translation
    # has no gyroscopic coupling, so only the damping force changes sign:
    # W = U Omega^2 / (k - m Omega^2 - j c Omega), the phase lag becomes a lead.
    backward = unbalance_response(model, rotor, spin, direction="backward")
    np.testing.assert_array_equal(backward.omega, -spin)
    W_back = backward.W[:, disk_node]
    assert np.all(np.abs(np.abs(W_back) / amplitude - 1.0) <= tolerance)
    lead = J_PHASE + np.arctan2(2 * J_ZETA * r, 1 - r**2)
    assert np.all(np.abs(np.angle(W_back * np.exp(-1j * lead))) <= tolerance)


def test_jeffcott_peak_and_damped_whirl():
    """Peak speed and complex whirl eigenvalue of the Jeffcott rotor.

    The amplitude peaks at r = 1 / sqrt(1 - 2 zeta^2); the lowest whirl
    eigenvalue is s = omega_n (-zeta +- j sqrt(1 - zeta^2)): damping ratio zeta,
    log decrement 2 pi zeta / sqrt(1 - zeta^2), at any spin (the disk does not
    tilt). Tolerances, twice the first-order deviations (see
    :func:`_jeffcott_tolerance`): omega_n moves by (m_s/m + k/k_s)/2, so the
    frequency and the peak position within m_s/m + k/k_s (~7e-6; the peak also
    within the 1e-5 grid spacing in r); zeta moves by (m_s/m + k/k_s)/2 through
    omega_n and by 2 k/k_s through the damper working in series with the shaft,
    so the damping ratio and log decrement within m_s/m + 5 k/k_s.
    """
    rotor = jeffcott_rotor()
    model = fe_model(rotor, elements_per_field=2)
    mass_ratio, stiffness_ratio = _jeffcott_ratios(rotor)
    tol_frequency = mass_ratio + stiffness_ratio
    tol_damping = mass_ratio + 5.0 * stiffness_ratio
    r = np.linspace(0.99, 1.01, 2001)
    W = unbalance_response(model, rotor, r * J_WN).W[:, model.station_node[1]]
    peak = r[np.argmax(np.abs(W))]
    assert peak == pytest.approx(1.0 / math.sqrt(1.0 - 2.0 * J_ZETA**2), abs=1e-5 + tol_frequency)
    for spin in (0.0, 30.0):
        whirl = whirl_eigenvalues(model, spin)
        for part in (whirl.forward(), whirl.backward()):
            assert part.natural_frequency[0] == pytest.approx(
                J_WN * math.sqrt(1.0 - J_ZETA**2), rel=tol_frequency
            )
            assert part.damping_ratio[0] == pytest.approx(J_ZETA, rel=tol_damping)
            assert part.log_decrement[0] == pytest.approx(
                2.0 * math.pi * J_ZETA / math.sqrt(1.0 - J_ZETA**2), rel=tol_damping
            )


def test_overdamped_roots_are_flagged():
    """A heavily damped support gives real eigenvalues, flagged and kept apart.

    One bearing with a huge damper: its node's mode turns overdamped. Checked
    exactly: flags are booleans, the split drops them, the log decrement is inf.
    """
    base = jeffcott_rotor()
    rotor = Rotor(
        segments=base.segments,
        disks=base.disks,
        bearings=(Bearing(0.0, J_KB, 1e6), Bearing(J_LENGTH, J_KB, 1e6)),
    )
    whirl = whirl_eigenvalues(fe_model(rotor, elements_per_field=2), 0.0)
    over = whirl.overdamped
    assert over.any()
    assert np.all(whirl.s[over].real < 0.0)
    assert np.all(np.isinf(whirl.log_decrement[over]))
    assert len(whirl.forward().s) + len(whirl.backward().s) + over.sum() == len(whirl.s)
    # Oscillating eigenvalues first, ascending in frequency; overdamped ones last.
    assert not over[: len(whirl.s) - over.sum()].any()
    assert np.all(np.diff(whirl.natural_frequency[~over]) >= 0.0)


# ---------------------------------------------------------------------------
# Bookkeeping and errors.
# ---------------------------------------------------------------------------


def test_mesh_and_dof_bookkeeping():
    """Stations are nodes, fields are cut evenly, rigid supports lose their W (exact)."""
    rotor = paper_rotor()
    lay = layout(rotor)
    model = fe_model(rotor, elements_per_field=3, max_element_length=0.05)
    assert isinstance(model, FEModel)
    np.testing.assert_array_equal(model.x[model.station_node], lay.x)
    counts = np.diff(model.station_node)
    np.testing.assert_array_equal(counts, np.maximum(3, np.ceil(lay.length / 0.05 - 1e-9)))
    assert np.all(np.diff(model.x) <= 0.05 * (1 + 1e-12))
    assert model.n_dof == 2 * model.n_nodes  # no rigid support
    ss = fe_model(simply_supported(), elements_per_field=4)
    assert ss.n_dof == 2 * ss.n_nodes - 2
    assert ss.w_dof[0] == ss.w_dof[-1] == -1
    assert list(ss.dof_kind[:2]) == ["Psi", "W"]
    assert np.all(ss.dof_node[ss.w_dof[1:-1]] == np.arange(1, ss.n_nodes - 1))
    for matrix in (ss.K, ss.M, ss.Gp, ss.C):
        np.testing.assert_array_equal(matrix, matrix.T)
    # Total translational mass: rigid translation of the free model gives shaft + disks.
    free = fe_model(rotor, elements_per_field=2)
    translation = np.zeros(free.n_dof)
    translation[free.w_dof] = 1.0
    assert translation @ free.M @ translation == pytest.approx(rotor.mass, rel=1e-13)


def test_bad_input_raises_rotorbeam_error():
    """Options and arguments are checked."""
    rotor = simply_supported()
    for options in (
        {"elements_per_field": 0},
        {"elements_per_field": 2.0},
        {"max_element_length": 0.0},
        {"max_element_length": math.inf},
    ):
        with pytest.raises(RotorbeamError):
            fe_model(rotor, **options)
    model = fe_model(rotor, elements_per_field=2)
    with pytest.raises(RotorbeamError):
        synchronous_critical_speeds(model, direction="sideways")
    with pytest.raises(RotorbeamError):
        unbalance_response(model, np.zeros(5), [100.0])
    with pytest.raises(RotorbeamError):
        unbalance_response(model, paper_rotor(), [100.0])
    with pytest.raises(RotorbeamError):
        dynamic_matrix(model, [math.nan], [0.0])
    with pytest.raises(RotorbeamError):
        unbalance_response(model, rotor, [100.0], direction="sideways")
