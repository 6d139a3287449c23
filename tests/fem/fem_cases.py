"""Shared cases of the finite-element tests: closed forms and rotors.

Tests of the finite-element reference model (rotorbeam.fem).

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

from rotorbeam.model import Bearing, Disk, Material, Rotor, Segment

EPS = np.finfo(float).eps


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


def paper_rotor(*, k: float = 1e7, c: float = 2000.0) -> Rotor:
    """docs/theory.md section 7's rotor: three disks with J_p = 2 J_d, three bearings."""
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
