"""Independent references for the tests: closed forms and a multiple-shooting solver.

``shooting_states`` solves the rotor equations without rotorbeam's field basis,
station rule or solvers: every field is cut into short steps, each bridged by the
exact propagator ``expm(A h)`` of docs/theory.md section 3 (well conditioned because
the step is short), and the station rule of docs/theory.md section 4 is written out
again here in physical units. All steps and stations form one dense linear
system (the "multiple shooting" method). It is exact up to round-off for any
whirl frequency, real or complex, and is slow, which is fine for tests.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

import rotorbeam as rb


def state_matrix(lay: rb.Layout, field: int, omega: complex, spin: float) -> np.ndarray:
    """``A`` of dS/dx = A S for S = [W, Psi, Q, M] in physical units (docs/theory.md section 3)."""
    a = 1.0 / lay.shear_stiffness[field]  # 0 for Rayleigh / Euler-Bernoulli
    b = 1.0 / (lay.E[field] * lay.inertia[field])
    c = lay.rho[field] * lay.area[field] * omega**2
    d = lay.rho[field] * (lay.rotary[field] * omega**2 - lay.polar[field] * spin * omega)
    return np.array([[0, 1, a, 0], [0, 0, 0, b], [-c, 0, 0, 0], [0, -d, -1, 0]], dtype=complex)


def shooting_states(
    rotor: rb.Rotor,
    omega: complex,
    spin: float,
    force: np.ndarray,
    *,
    steps: int = 24,
) -> tuple[np.ndarray, np.ndarray]:
    """States just left and just right of every station.

    Parameters
    ----------
    rotor : Rotor
    omega, spin : whirl frequency and spin speed, rad/s.
    force : complex force at each station of ``rb.layout(rotor)``, N (added to the shear
        jump as ``Q+ = Q- + (k + j omega c - m omega^2) W - F``).
    steps : int
        Propagator steps per field.

    Returns
    -------
    left, right : ndarray of complex, shape (n + 1, 4)
        ``[W, Psi, Q, M]`` left and right of each station (the ends' outer sides are
        the free-end states with Q = M = 0).
    """
    lay = rb.layout(rotor)
    n = lay.n_fields
    # Unknowns: the state at every step node of every field, field by field.
    per_field = steps + 1
    size = 4 * n * per_field
    # Scale states to comparable sizes: W ~ L, Psi ~ 1, Q ~ EI / L^2, M ~ EI / L.
    length = lay.x[-1]
    ei = float(np.exp(np.mean(np.log(lay.E * lay.inertia))))
    scale = np.array([length, 1.0, ei / length**2, ei / length])
    rows: list[np.ndarray] = []
    rhs: list[complex] = []

    def unknown(field: int, node: int) -> slice:
        start = 4 * (field * per_field + node)
        return slice(start, start + 4)

    def add(*terms: tuple[slice, np.ndarray], value: complex = 0.0) -> None:
        row = np.zeros(size, dtype=complex)
        for where, c in terms:
            row[where] += c * scale  # the unknowns are scaled states
        norm = np.abs(row).max()
        rows.append(row / norm)
        rhs.append(value / norm)

    for e in range(n):
        step = scipy.linalg.expm(state_matrix(lay, e, omega, spin) * lay.length[e] / steps)
        for k in range(steps):
            for i in range(4):
                add((unknown(e, k + 1), np.eye(4)[i]), (unknown(e, k), -step[i]))

    terms = lay.support_terms(np.array([spin]))

    def station_terms(j: int) -> tuple[complex, complex, bool]:
        kd = complex(terms.direct(omega)[0, j]) - omega**2 * lay.mass[j]
        jd = lay.Jd[j] * omega**2 - lay.Jp[j] * spin * omega
        return kd, jd, bool(lay.rigid[j])

    e_w, e_psi, e_q, e_m = np.eye(4)
    for j in range(n + 1):
        kd, jd, rigid = station_terms(j)
        if 0 < j < n:
            left, right = unknown(j - 1, steps), unknown(j, 0)
            add((right, e_w), (left, -e_w))
            add((right, e_psi), (left, -e_psi))
            if rigid:
                add((left, e_w))
            else:  # Q+ - Q- - kd W- = -F
                add((right, e_q), (left, -e_q - kd * e_w), value=-force[j])
            add((right, e_m), (left, -e_m + jd * e_psi))  # M+ = M- - jd Psi
        elif j == 0:  # left end: Q+ = kd W - F, M+ = -jd Psi
            right = unknown(0, 0)
            if rigid:
                add((right, e_w))
            else:
                add((right, e_q - kd * e_w), value=-force[0])
            add((right, e_m + jd * e_psi))
        else:  # right end: 0 = Q- + kd W - F, 0 = M- - jd Psi
            left = unknown(n - 1, steps)
            if rigid:
                add((left, e_w))
            else:
                add((left, e_q + kd * e_w), value=force[n])
            add((left, e_m - jd * e_psi))
    matrix = np.array(rows)
    solution = np.linalg.solve(matrix, np.array(rhs)).reshape(n, per_field, 4) * scale
    left = np.zeros((n + 1, 4), dtype=complex)
    right = np.zeros((n + 1, 4), dtype=complex)
    left[1:] = solution[:, -1]
    right[:-1] = solution[:, 0]
    left[0, :2] = right[0, :2]  # free-end states outside the shaft
    right[n, :2] = left[n, :2]
    return left, right


def simply_supported_fourier(
    *,
    length: float,
    E: float,
    G: float,
    rho: float,
    area: float,
    inertia: float,
    shear_coefficient: float | None,
    rotary: bool,
    gyroscopic: bool,
    omega: float,
    spin: float,
    force: float,
    at: float,
    x: np.ndarray,
    terms: int = 200_000,
) -> tuple[np.ndarray, np.ndarray]:
    """W and Psi of a pinned-pinned uniform spinning shaft under a harmonic point force.

    With ``W = sum A_n sin(k_n x)``, ``Psi = sum B_n cos(k_n x)`` (``k_n = n pi / L``),
    which satisfy W = M = 0 at both ends exactly, the field equations with a point
    load ``F delta(x - a)`` split into one 2x2 system per ``n``:

        [[rho S omega^2 - kGS k^2, kGS k], [kGS k, rho J - EI k^2 - kGS]] [A; B] = [-p_n; 0]

    with ``p_n = 2 F sin(k_n a) / L`` and ``J = I omega^2 - I_p Omega omega``. For the
    Rayleigh and Euler-Bernoulli beams (``shear_coefficient=None``) the shear
    stiffness is infinite: ``B = k A`` and ``(rho S omega^2 + rho J k^2 - EI k^4) A = -p_n``.
    ``A_n`` falls like ``n^-4``, so ``terms`` terms leave a relative error near ``terms^-3``.
    """
    n = np.arange(1, terms + 1)
    k = n * math.pi / length
    p = 2.0 * force * np.sin(k * at) / length
    J = (inertia * omega**2 if rotary else 0.0) - (
        2 * inertia * spin * omega if gyroscopic else 0.0
    )
    if shear_coefficient is None:
        A = -p / (rho * area * omega**2 + rho * J * k**2 - E * inertia * k**4)
        B = k * A
    else:
        kgs = shear_coefficient * G * area
        a11 = rho * area * omega**2 - kgs * k**2
        a12 = kgs * k
        a22 = rho * J - E * inertia * k**2 - kgs
        det = a11 * a22 - a12 * a12
        A = -p * a22 / det
        B = p * a12 / det
    x = np.asarray(x, dtype=float)
    # Sum the smallest terms first for accuracy.
    W = (A[::-1, None] * np.sin(np.outer(k[::-1], x))).sum(axis=0)
    Psi = (B[::-1, None] * np.cos(np.outer(k[::-1], x))).sum(axis=0)
    return W, Psi


def simply_supported_whirl(
    n: int,
    spin: float,
    *,
    length: float,
    E: float,
    G: float,
    rho: float,
    area: float,
    inertia: float,
    shear_coefficient: float | None,
    gyroscopic: bool = True,
    synchronous: str | None = None,
) -> tuple[float, float]:
    """Forward and backward whirl frequency (both positive, rad/s) of mode ``n`` of a
    pinned-pinned uniform spinning shaft, from the closed forms of closed_forms.md.

    Timoshenko: (kGS k^2 - rho S w^2)(EI k^2 + kGS - rho I w^2 + 2 rho I Omega w) - (kGS k)^2 = 0;
    Rayleigh (``shear_coefficient=None``): (rho S + rho I k^2) w^2 - 2 rho I k^2 Omega w
    - EI k^4 = 0, with k = n pi / L and signed w. With ``synchronous="forward"`` or
    ``"backward"`` the spin is tied to the whirl (Omega = w or -w) and the result is
    the critical speed (``spin`` is ignored).
    """
    k = n * math.pi / length
    g = 2.0 * rho * inertia if gyroscopic else 0.0  # rho I_p
    if shear_coefficient is None:
        # (rho S + rho I k^2) w^2 - g k^2 Omega w - EI k^4 = 0
        a2, a0 = rho * area + rho * inertia * k**2, -E * inertia * k**4
        if synchronous is None:
            roots = np.roots([a2, -g * k**2 * spin, a0])
        else:
            tie = 1.0 if synchronous == "forward" else -1.0
            roots = np.roots([a2 - tie * g * k**2, 0.0, a0])
    else:
        kgs = shear_coefficient * G * area
        a, b = kgs * k**2, rho * area
        c, d = E * inertia * k**2 + kgs, rho * inertia
        # (a - b w^2)(c - d w^2 + e w) - (kgs k)^2, e = g Omega (or +-g w when tied)
        if synchronous is None:
            e = g * spin
            coefficients = [b * d, -b * e, -(a * d + b * c), a * e, a * c - (kgs * k) ** 2]
        else:
            tie = 1.0 if synchronous == "forward" else -1.0
            d_eff = d - tie * g  # c - (d - tie g) w^2
            coefficients = [b * d_eff, 0.0, -(a * d_eff + b * c), 0.0, a * c - (kgs * k) ** 2]
        roots = np.roots(coefficients)
    roots = roots[np.abs(roots.imag) < 1e-9 * np.abs(roots)].real
    forward = roots[roots > 0].min()
    backward = -roots[roots < 0].max()
    return float(forward), float(backward)
