"""``Delta`` of an isotropic rotor compiled point by point (numba, optional).

The fused numpy kernel (:mod:`rotorbeam.solvers.kernel`) pays about sixty array
operations a call whatever the number of points, and a dense ``4n x 4n`` LU per
point. Root searches call ``Delta`` hundreds of times with a few points each, so
both costs are felt. This module computes the same ``Delta`` (docs/theory.md
sections 3 to 5, written out in :mod:`rotorbeam.solvers.kernel`) in one compiled
loop over the points:

* per point, the root pairs, the bounded basis at both ends of every field, the
  station rule's rows and the basis determinants, in scalars;
* the ``4n x 4n`` system stored as a band (it is block bidiagonal: every entry lies
  within 5 of the diagonal) and factored by Gaussian elimination with partial
  pivoting inside the band, the pivots' logarithms and phases summed: the cost is
  linear in the number of fields (about 60 complex multiply-adds a row), so long
  rotors need no other path.

The pivoting is the dense LU's (partial, over the rows that can be nonzero), so
``Delta`` is the same to rounding; ``tests/solvers/test_compiled.py`` checks it
against the numpy kernel and the general solver. Points where a field needs the
power series (the static limit or a double root, :data:`rotorbeam.field.SEPARATION`)
take it as the numpy path does (:func:`rotorbeam.field.series_states`).

Forced solutions (:func:`compiled_response`, the unbalance response) run the same
per-point helpers in their own loop: the bases with unit columns (as
:func:`rotorbeam.field.field_solution` scales them), the unbalance on the shear rows,
the banded LU's solve, Hager-Higham's estimate of the whole system's 1-norm condition
number from the factors, and the physical states at the asked positions (the basis
inside a field by :func:`_basis_at`), so that no array of blocks is built in numpy.

numba is an optional dependency (``pip install rotorbeam[fast]``); without it, or
with the environment variable ``ROTORBEAM_COMPILED=0``, every call takes the numpy
path. The first call in a process loads the compiled code from numba's cache (a
few seconds to compile the first time on a machine).
"""

from __future__ import annotations

import cmath
import importlib.util
import math
import os
import threading

import numpy as np

from rotorbeam.field import SEPARATION, SERIES_TERMS, SMALL_ROOT

__all__ = ["available", "compiled_delta", "compiled_forced", "compiled_response"]

#: The compiled loops by name, each built (numba imported, its cache read) on first
#: use: numba costs about half a second to import, which ``import rotorbeam`` should
#: not pay, and a forced solution should not compile the ``Delta`` loop.
_compiled: dict = {}
_lock = threading.Lock()
#: The functions the compiled loops call (compiled with them).
_HELPERS = (
    "_cosh_shc",
    "_series_states",
    "_half_arrays",
    "_half_roots",
    "_half_stations",
    "_scratch",
    "_prepare_point",
    "_row_scales",
    "_field_states",
    "_field_rows",
    "_determinant",
    "_modulus",
    "_size2",
    "_rescaled",
    "_last_column",
    "_factor",
    "_solve_factored",
    "_inverse_norm",
    "_system_scratch",
    "_condition_solve",
    "_unit_columns",
    "_basis_at",
)


def available() -> bool:
    """Whether the compiled kernel runs here (numba installed, not switched off)."""
    if os.environ.get("ROTORBEAM_COMPILED", "1") == "0":
        return False
    return bool(_compiled) or importlib.util.find_spec("numba") is not None


def _loop(name: str = "_points"):
    """The compiled loop ``name`` (:func:`_points`, :func:`_forced_points` or
    :func:`_response_points`), compiled or read from numba's cache once."""
    with _lock:  # the point axis runs in threads (rotorbeam._parallel): compile once
        if name not in _compiled:
            _compiled[name] = _jit(_compiled_helpers(), globals()[name])
    return _compiled[name]


def _compiled_helpers():
    """numba, after compiling the functions the loops call (:data:`_HELPERS`), once.

    The loops call them by their global names: the compiled ones from then on. The
    caller holds :data:`_lock`.
    """
    import numba

    for name in _HELPERS:
        if not hasattr(globals()[name], "py_func"):
            globals()[name] = _jit(numba, globals()[name])
    return numba


def _cosh_shc(z: complex) -> tuple[complex, complex]:
    """``cosh(z)`` and ``sinh(z) / z``, the latter accurate near 0 (as
    :func:`rotorbeam.field._shc`), from one ``cosh``, ``sinh``, ``cos`` and ``sin`` of
    the real and imaginary parts (``cmath.cosh`` and ``cmath.sinh`` take four each)."""
    ch, sh = math.cosh(z.real), math.sinh(z.real)
    c, s = math.cos(z.imag), math.sin(z.imag)
    cosh = complex(ch * c, sh * s)
    if abs(z) < 0.1:
        z2 = z * z
        return cosh, 1.0 + z2 / 6.0 * (1.0 + z2 / 20.0 * (1.0 + z2 / 42.0 * (1.0 + z2 / 72.0)))
    return cosh, complex(sh * c, ch * s) / z


def _series_states(gamma: complex, phi: float, delta: complex, xi: float, out) -> None:
    """``expm(xi L A)`` of a field in local variables by its power series, into ``out`` (4x4).

    As :func:`rotorbeam.field.series_states`: ``(xi L A)^2`` is block diagonal,
    ``xi^2 [[-gamma phi, 1], [gamma, -delta]]`` on ``(W, M)`` and
    ``xi^2 [[-delta, -1], [-gamma, -gamma phi]]`` on ``(Psi, Q)``, and
    ``expm(xi L A) = cosh_series(Z) + xi L A sinh_series(Z)``.
    """
    shear = gamma * phi
    x2 = xi * xi
    size = 2.0 * x2 * max(abs(shear), 1.0, abs(gamma), abs(delta))
    terms, bound = 1, size / 2.0
    while bound > 1e-17 and terms < SERIES_TERMS:
        terms += 1
        bound *= size / ((2 * terms - 1) * (2 * terms))
    # blocks b = 0 (W, M), 1 (Psi, Q); series s = 0 (cosh), 1 (sinh); entries t11..t22.
    z = np.empty((2, 4), dtype=np.complex128)
    z[0, 0], z[0, 1], z[0, 2], z[0, 3] = -shear * x2, x2, gamma * x2, -delta * x2
    z[1, 0], z[1, 1], z[1, 2], z[1, 3] = -delta * x2, -x2, -gamma * x2, -shear * x2
    t = np.zeros((2, 2, 4), dtype=np.complex128)
    for b in range(2):
        for series in range(2):
            t[b, series, 0] = 1.0
            t[b, series, 3] = 1.0
    for k in range(terms, 0, -1):
        for series in range(2):
            f = 1.0 / ((2 * k - 1 + series) * (2 * k + series))
            for b in range(2):
                z11, z12, z21, z22 = z[b, 0], z[b, 1], z[b, 2], z[b, 3]
                t11, t12 = t[b, series, 0], t[b, series, 1]
                t21, t22 = t[b, series, 2], t[b, series, 3]
                t[b, series, 0] = 1.0 + f * (z11 * t11 + z12 * t21)
                t[b, series, 1] = f * (z11 * t12 + z12 * t22)
                t[b, series, 2] = f * (z21 * t11 + z22 * t21)
                t[b, series, 3] = 1.0 + f * (z21 * t12 + z22 * t22)
    for r in range(4):
        for c in range(4):
            out[r, c] = 0.0
    # cosh part: (W, M) block on indices (0, 3), (Psi, Q) block on (1, 2).
    out[0, 0], out[0, 3], out[3, 0], out[3, 3] = t[0, 0, 0], t[0, 0, 1], t[0, 0, 2], t[0, 0, 3]
    out[1, 1], out[1, 2], out[2, 1], out[2, 2] = t[1, 0, 0], t[1, 0, 1], t[1, 0, 2], t[1, 0, 3]
    # xi L A times the sinh part: (W, M) -> (Psi, Q) is [[0, 1], [-gamma, 0]],
    out[1, 0], out[1, 3] = xi * t[0, 1, 2], xi * t[0, 1, 3]
    out[2, 0], out[2, 3] = -xi * gamma * t[0, 1, 0], -xi * gamma * t[0, 1, 1]
    # (Psi, Q) -> (W, M) is [[1, phi], [-delta, -1]].
    out[0, 1] = xi * (t[1, 1, 0] + phi * t[1, 1, 2])
    out[0, 2] = xi * (t[1, 1, 1] + phi * t[1, 1, 3])
    out[3, 1] = xi * (-delta * t[1, 1, 0] - t[1, 1, 2])
    out[3, 2] = xi * (-delta * t[1, 1, 1] - t[1, 1, 3])


def _half_arrays(half, gamma, delta, shear, P, lam, trig, series):
    """One half's scratch arrays (views), as :func:`_half_roots` and
    :func:`_field_states` take them."""
    return (
        gamma[half],
        delta[half],
        shear[half],
        P[half],
        lam[half],
        trig[half],
        series[half],
    )


def _half_roots(w, spin, mass_term, rotary_term, polar_term, phi, inverse_length, half):
    """Root pairs of every field of one half of the state at ``(omega, spin)`` (as
    :func:`rotorbeam.field._roots`), into the half's scratch arrays; returns the
    largest wavenumber ``|lambda| / L``, 1/m."""
    gamma, delta, shear, P, lam, trig, series = half
    w2 = w * w
    wavenumber = 0.0
    for f in range(phi.shape[0]):
        g = mass_term[f] * w2
        dl = rotary_term[f] * w2 - polar_term[f] * spin * w
        sh = g * phi[f]
        b = sh + dl
        root = cmath.sqrt((sh - dl) ** 2 + 4.0 * g)
        if (b.conjugate() * root).real < 0.0:
            root = -root
        q = -0.5 * (b + root)
        c = sh * dl - g
        gamma[f] = g
        delta[f] = dl
        shear[f] = sh
        P[f, 0] = q
        P[f, 1] = 0.0j if q == 0.0 else c / q
        for k in range(2):
            lk = cmath.sqrt(P[f, k])
            lam[f, k] = lk
            magnitude = abs(lk)
            trig[f, k] = magnitude <= SMALL_ROOT
            wavenumber = max(wavenumber, magnitude * inverse_length[f])
        series[f] = trig[f, 0] and trig[f, 1] and abs(P[f, 1] - P[f, 0]) < SEPARATION
    return wavenumber


def _half_stations(w, spin, ell, kd, cd, md, mass, jd_disk, jp_disk, free, ei0, rows):
    """``alpha``, ``alpha kd`` and ``jd`` of every station (the station rule, docs/theory.md
    section 4) of one half, into ``rows``; returns ``sum ln alpha`` over free stations."""
    alpha, alpha_kd, jd = rows
    w2 = w * w
    ell3 = ell**3 / ei0
    log_alpha = 0.0
    for j in range(free.shape[0]):
        load = kd[j] + 1j * w * cd[j] - w2 * (md[j] + mass[j])
        if free[j]:
            a = 1.0 / (1.0 + abs(kd[j] * ell3))
            alpha[j] = a
            alpha_kd[j] = a * (load * ell3)
            log_alpha += math.log(a)
        else:
            alpha[j] = 0.0
            alpha_kd[j] = 1.0
        jd[j] = (jd_disk[j] * w2 - jp_disk[j] * spin * w) * (ell / ei0)
    return log_alpha


def _field_states(f, half, phi_f, log_basis_scale_f, log_ell, d, start, end, logs):
    """The bounded basis of field ``f`` at both ends in local variables, into ``start``
    and ``end`` (4x4), and (with ``logs``, else zeros and 1) its terms of
    ``ln det X_f(0)`` and of its phase, and its growth. Of ``det X_f(0)`` a factor
    ``factor`` is returned as it is, its log and phase for the caller to take once for
    every field (:func:`_points`)."""
    gamma, delta, shear, P, lam, trig, series = half
    g_f = gamma[f]
    log_basis = 0.0
    angle = 0.0
    growth = 0.0
    factor = 1.0 + 0.0j
    for k in range(2):
        lk = lam[f, k]
        gk = P[f, k] + shear[f]
        c0 = 2 * k
        growth += abs(lk.real)
        if series[f]:
            continue
        if trig[f, k]:
            ch, sc = _cosh_shc(lk)
            start[0, c0], start[1, c0], start[2, c0], start[3, c0] = 1.0, 0.0, 0.0, gk
            start[0, c0 + 1], start[1, c0 + 1] = 0.0, gk
            start[2, c0 + 1], start[3, c0 + 1] = -g_f, 0.0
            end[0, c0], end[1, c0] = ch, gk * sc
            end[2, c0], end[3, c0] = -g_f * sc, gk * ch
            end[0, c0 + 1], end[1, c0 + 1] = P[f, k] * sc, gk * ch
            end[2, c0 + 1], end[3, c0 + 1] = -g_f * ch, gk * P[f, k] * sc
        else:
            # v(lambda) = [lambda, g, -gamma, lambda g]: exp(-lambda xi) v(-lambda) and
            # exp(lambda (xi - 1)) v(lambda).
            decay = cmath.exp(-lk)
            v0, v1, v2, v3 = lk, gk, -g_f, lk * gk
            start[0, c0], start[1, c0], start[2, c0], start[3, c0] = -v0, v1, v2, -v3
            start[0, c0 + 1], start[1, c0 + 1] = v0 * decay, v1 * decay
            start[2, c0 + 1], start[3, c0 + 1] = v2 * decay, v3 * decay
            for r in range(4):
                end[r, c0] = start[r, c0] * decay
            end[0, c0 + 1], end[1, c0 + 1], end[2, c0 + 1], end[3, c0 + 1] = v0, v1, v2, v3
            if logs:
                factor *= -2.0 * lk
                log_basis -= lk.real
                angle -= lk.imag
    if series[f]:
        # The global identity at xi = 0 and D expm(L A) D^-1 at xi = 1 (the rows are
        # scaled by D by the caller): locally D^-1 and expm(L A) D^-1; det X_f(0) = 1
        # cancels its ln det D.
        _series_states(g_f, phi_f, delta[f], 1.0, end)
        for r in range(4):
            for c in range(4):
                start[r, c] = 1.0 / d[c] if r == c else 0.0
                end[r, c] = end[r, c] / d[c]
        log_basis -= log_basis_scale_f + 2.0 * log_ell
    elif logs:
        dP = P[f, 1] - P[f, 0]
        factor *= -g_f * dP * dP
    return log_basis, angle, growth, factor


def _scratch(n):
    """One point's scratch arrays, both halves, reused from point to point: the root
    pairs (as :func:`_half_arrays` takes them), the station rows (``alpha``,
    ``alpha kd``, ``jd``, the conjugate coupling and the support terms of one half)."""
    roots = (
        np.empty((2, n), dtype=np.complex128),  # gamma
        np.empty((2, n), dtype=np.complex128),  # delta
        np.empty((2, n), dtype=np.complex128),  # gamma phi
        np.empty((2, n, 2), dtype=np.complex128),  # P
        np.empty((2, n, 2), dtype=np.complex128),  # lambda
        np.empty((2, n, 2), dtype=np.bool_),  # cosh/sinh pair
        np.empty((2, n), dtype=np.bool_),  # power series
    )
    stations = (
        np.empty((2, n + 1)),  # alpha
        np.empty((2, n + 1), dtype=np.complex128),  # alpha kd
        np.empty((2, n + 1), dtype=np.complex128),  # jd
        np.zeros((2, n + 1), dtype=np.complex128),  # conjugate coupling
        np.empty(n + 1, dtype=np.complex128),  # kd
        np.empty(n + 1, dtype=np.complex128),  # cd
        np.empty(n + 1, dtype=np.complex128),  # md
    )
    return roots, stations


def _prepare_point(w, s, row, rotor, terms, halves, roots, stations, ell, log_ell):
    """The root pairs, length scales and station rows of every half at one point
    ``(omega, Omega) = (w, s)`` (support terms ``terms[:, row]``), into the scratch
    arrays; returns the point's terms of ``ln det X(0)`` and of ``ln |Delta_SI| -
    ln |Delta|`` that do not depend on the fields."""
    (phi, mass_term, rotary_term, polar_term, inverse_length) = rotor[:5]
    station_mass, station_jd, station_jp, free = rotor[9:13]
    length_scale, stiffness_scale, log_basis_constant, row_log_ell, row_log_constant = rotor[13:]
    gamma, delta, shear, P, lam, trig, series = roots
    alpha, alpha_kd, jd, couple, kd, cd, md = stations
    n = phi.shape[0]
    log_ei0 = math.log(stiffness_scale)
    log_basis = 0.0
    scale = 0.0
    for half in range(halves):
        arrays = _half_arrays(half, gamma, delta, shear, P, lam, trig, series)
        spin = s if half == 0 else -s
        wavenumber = _half_roots(
            w, spin, mass_term, rotary_term, polar_term, phi, inverse_length, arrays
        )
        ell[half] = length_scale / max(1.0, length_scale * wavenumber)
        log_ell[half] = math.log(ell[half])
        # The B half sees the supports conjugated (docs/theory.md section 8).
        for j in range(n + 1):
            kd[j] = terms[0, row, j] if half == 0 else terms[0, row, j].conjugate()
            cd[j] = terms[2, row, j] if half == 0 else terms[2, row, j].conjugate()
            md[j] = terms[4, row, j] if half == 0 else terms[4, row, j].conjugate()
        log_alpha = _half_stations(
            w,
            spin,
            ell[half],
            kd,
            cd,
            md,
            station_mass,
            station_jd,
            station_jp,
            free,
            stiffness_scale,
            (alpha[half], alpha_kd[half], jd[half]),
        )
        rows = log_alpha + row_log_ell * log_ell[half] + row_log_constant
        log_basis += log_basis_constant + 2.0 * n * log_ell[half]
        scale -= rows + n * (2.0 * log_ei0 - 2.0 * log_ell[half])
    if halves == 2:
        # J[2, 4] and J[6, 0]: the conjugate support terms on the other half's W.
        for j in range(n + 1):
            if free[j]:
                kc, cc, mc = terms[1, row, j], terms[3, row, j], terms[5, row, j]
                term = kc + 1j * w * cc - w * w * mc
                mirrored = kc.conjugate() + 1j * w * cc.conjugate() - w * w * mc.conjugate()
                common = ell[0] * ell[1] / stiffness_scale
                couple[0, j] = alpha[0, j] * term * ell[0] * common
                couple[1, j] = alpha[1, j] * mirrored * ell[1] * common
    return log_basis, scale


def _row_scales(f, ell, w_scale, q_scale, m_scale, d):
    """The local-to-global diagonal ``D = [L / l, 1, EI l^2 / (L^2 EI0), EI l / (L EI0)]``
    of field ``f`` at the length scale ``l``, into ``d``."""
    d[0] = w_scale[f] / ell
    d[1] = 1.0
    d[2] = q_scale[f] * ell * ell
    d[3] = m_scale[f] * ell


def _field_rows(band, f, n, halves, b, d, start, end, stations):
    """The station rows on field ``f``'s coefficients, into the band: ``R X_f(0)`` at
    station ``f`` (the left end's rows when ``f = 0``) and ``-J X_f(1)`` at station
    ``f + 1`` (the right end's rows when ``f = n - 1``), from the field's bases in local
    variables at both ends (``start``, ``end``: (half, 4, 4)) and row scales ``d``
    (half, 4)."""
    alpha, alpha_kd, jd, couple = stations[:4]
    width = 4 * halves
    h = width // 2
    size = width * n
    for half in range(halves):
        other = 1 - half
        column = width * f + 4 * half
        other_column = width * f + 4 * other
        dh = d[half]
        st = start[half]
        en = end[half]
        # R X_f(0) at station f: the left end's rows (Q, M) when f = 0.
        if f == 0:
            top = 2 * half
            for c in range(4):
                w_row = dh[0] * st[0, c]
                q_row = alpha[half, 0] * dh[2] * st[2, c] - alpha_kd[half, 0] * w_row
                m_row = dh[3] * st[3, c] + jd[half, 0] * (dh[1] * st[1, c])
                band[top, column + c - top + b] = q_row
                band[top + 1, column + c - top - 1 + b] = m_row
                if halves == 2:
                    value = -couple[half, 0] * d[other, 0] * start[other, 0, c]
                    band[top, other_column + c - top + b] += value
        else:
            top = h + width * (f - 1) + 4 * half
            for c in range(4):
                for r in range(4):
                    value = dh[r] * st[r, c]
                    if r == 2:
                        value *= alpha[half, f]
                    i = top + r
                    band[i, column + c - i + b] = value
        # -J X_f(1) at station f + 1 (the right end's rows Q, M when f = n - 1).
        s = f + 1
        last = f == n - 1
        top = size - h + 2 * half if last else h + width * f + 4 * half
        shear_row = top if last else top + 2
        for c in range(4):
            w_row = -dh[0] * en[0, c]
            psi_row = -dh[1] * en[1, c]
            q_row = -alpha[half, s] * dh[2] * en[2, c] + alpha_kd[half, s] * w_row
            m_row = -dh[3] * en[3, c] - jd[half, s] * psi_row
            if last:
                band[top, column + c - top + b] = q_row
                band[top + 1, column + c - top - 1 + b] = m_row
            else:
                band[top, column + c - top + b] = w_row
                band[top + 1, column + c - top - 1 + b] = psi_row
                band[top + 2, column + c - top - 2 + b] = q_row
                band[top + 3, column + c - top - 3 + b] = m_row
            if halves == 2:
                value = -couple[half, s] * d[other, 0] * end[other, 0, c]
                band[shear_row, other_column + c - shear_row + b] += value


def _points(omega, spin, rotor, terms, halves, log_abs, phase, log_scale):
    """The loop over points: writes ``log_abs``, ``phase`` and ``log_scale``.

    ``rotor`` is the tuple of the kernel's constants (:func:`_rotor`). ``terms`` is
    (6, rows, n + 1): ``kd, kc, cd, cc, md, mc`` per point (``rows = N``) or for all
    points (``rows = 1``). ``halves`` is 1 (isotropic: 4 unknowns a field) or 2 (the
    doubled state of docs/theory.md section 8: the forward component ``A`` at
    ``(omega, +Omega)``, the backward one ``B`` at ``(omega, -Omega)`` with the
    supports conjugated, coupled at the supports by the conjugate parts).
    """
    phi = rotor[0]
    w_scale, q_scale, m_scale, log_basis_scale = rotor[5:9]
    n = phi.shape[0]
    width = 4 * halves  # unknowns a field
    h = width // 2  # end rows
    size = width * n
    b = width + h - 1  # bandwidth
    band = np.zeros((size, 3 * b + 1), dtype=np.complex128)
    pivots = np.empty(size, dtype=np.int64)
    roots, stations = _scratch(n)
    gamma, delta, shear, P, lam, trig, series = roots
    start = np.empty((2, 4, 4), dtype=np.complex128)
    end = np.empty((2, 4, 4), dtype=np.complex128)
    d = np.empty((2, 4))
    ell = np.empty(2)
    log_ell = np.empty(2)
    per_point = terms.shape[1] > 1
    for p in range(omega.shape[0]):
        row = p if per_point else 0
        total_log_basis, total_scale = _prepare_point(
            omega[p], spin[p], row, rotor, terms, halves, roots, stations, ell, log_ell
        )
        total_angle = 0.0
        total_growth = 0.0
        # The fields' factors of det X_f(0), multiplied as they are and rescaled only
        # when they leave 1e-100 < |product| < 1e100 (:func:`_rescaled`).
        product = 1.0 + 0.0j
        band[:, :] = 0.0
        for f in range(n):
            for half in range(halves):
                arrays = _half_arrays(half, gamma, delta, shear, P, lam, trig, series)
                _row_scales(f, ell[half], w_scale, q_scale, m_scale, d[half])
                log_basis, angle, growth, factor = _field_states(
                    f,
                    arrays,
                    phi[f],
                    log_basis_scale[f],
                    log_ell[half],
                    d[half],
                    start[half],
                    end[half],
                    True,
                )
                total_log_basis += log_basis
                total_angle += angle
                total_growth += growth
                factor, total_log_basis = _rescaled(factor, total_log_basis)
                product, total_log_basis = _rescaled(product * factor, total_log_basis)
            _field_rows(band, f, n, halves, b, d, start, end, stations)
        total_log_basis += math.log(_modulus(product))
        total_angle += cmath.phase(product)
        log_det, sign = _determinant(band, pivots, size, b, width)
        log_abs[p] = log_det - total_log_basis - total_growth
        phase[p] = sign * cmath.exp(-1j * total_angle)
        log_scale[p] = total_growth + total_scale


def _determinant(band, pivots, m, b, w):
    """``ln |det|`` and ``det / |det|`` of a band matrix, from :func:`_factor` (in place).

    The pivots' product is taken as it is and rescaled (its modulus taken into the log)
    only when it leaves ``1e-100 < |product| < 1e100`` (:func:`_rescaled`): one ``log``
    and one division a point in place of one of each per pivot, the same to round-off.
    """
    if not _factor(band, pivots, m, b, w):
        return -math.inf, 0.0j
    log_det = 0.0
    product = 1.0 + 0.0j
    for k in range(m):
        product, log_det = _rescaled(product * band[k, b], log_det)
        if pivots[k] != k:
            product = -product
    size = _modulus(product)
    return log_det + math.log(size), product / size


def _rotor(kernel) -> tuple:
    """The kernel's constants as the compiled loops take them: those it packed when it
    was made (:class:`~rotorbeam.solvers.kernel.DeltaKernel`), else packed now."""
    return kernel.packed if kernel.packed else packed_rotor(kernel)


def packed_rotor(kernel) -> tuple:
    """The kernel's constants as the compiled loops take them (:func:`_prepare_point`)."""
    lay = kernel.layout

    def real(a):
        return np.ascontiguousarray(a, dtype=float)

    return (
        real(kernel.phi),
        real(kernel.mass_term),
        real(kernel.rotary_term),
        real(kernel.polar_term),
        real(kernel.inverse_length),
        real(kernel.w_scale),
        real(kernel.q_scale),
        real(kernel.m_scale),
        real(kernel.log_basis_scale),
        real(kernel.station_mass),
        real(kernel.station_jd),
        real(kernel.station_jp),
        np.ascontiguousarray(kernel.free, dtype=bool),
        float(lay.length_scale),
        float(lay.stiffness_scale),
        float(kernel.log_basis_constant),
        float(kernel.row_log_ell),
        float(kernel.row_log_constant),
    )


def _terms(kernel, spin: np.ndarray, supports) -> np.ndarray:
    """The support terms per point or one row for all, stacked (6, rows, n + 1)."""
    if supports is None and kernel.packed_supports is not None:
        return kernel.packed_supports
    if supports is None:
        supports = kernel.supports
    if supports is None:
        supports = kernel.layout.support_terms(spin)
    return stacked_supports(supports)


def stacked_supports(supports) -> np.ndarray:
    """Support terms as the compiled loops take them, stacked (6, rows, n + 1)."""
    names = ("kd", "kc", "cd", "cc", "md", "mc")
    return np.ascontiguousarray(
        np.stack(np.broadcast_arrays(*(getattr(supports, name) for name in names))),
        dtype=complex,
    )


def compiled_delta(kernel, omega: np.ndarray, spin: np.ndarray, supports=None):
    """``Delta`` at a batch of points with the compiled loop (see the module docstring).

    Parameters are those of :func:`rotorbeam.solvers.delta.kernel_delta`; an
    anisotropic rotor's ``Delta`` is that of its doubled state.

    Returns
    -------
    log_abs, phase, log_scale : ndarray, shape (N,)
        As :func:`rotorbeam.solvers.delta.kernel_delta`.
    """
    n_points = omega.shape[0]
    log_abs = np.empty(n_points)
    phase = np.empty(n_points, dtype=complex)
    log_scale = np.empty(n_points)
    _loop()(
        np.ascontiguousarray(omega, dtype=complex),
        np.ascontiguousarray(spin, dtype=float),
        _rotor(kernel),
        _terms(kernel, spin, supports),
        1 if kernel.layout.isotropic else 2,
        log_abs,
        phase,
        log_scale,
    )
    return log_abs, phase, log_scale


# ----------------------------------------------------------------- forced solutions


def _factor(band, pivots, m, b, w):
    """Banded LU with partial pivoting in place (``band[i, j - i + b]`` holds entry
    ``(i, j)``, lower and upper bandwidth ``b``; the upper factor reaches ``2 b``).

    The multiplier of row ``i`` at step ``k`` is left at ``(i, k)``, the pivot row of
    step ``k`` in ``pivots[k]`` (LAPACK's ``gbtrf`` order). Returns False at a zero pivot.
    The rows that reach field ``f``'s ``w`` columns are those of its two stations,
    which reach no further than field ``f + 1``'s, and so do their combinations: the
    updates stop there (:func:`_last_column`), short of ``k + 2 b``.
    """
    for k in range(m):
        last_row = min(k + b, m - 1)
        last_col = _last_column(k, m, w)
        best = k
        best_size = _size2(band[k, b])
        for i in range(k + 1, last_row + 1):
            value = _size2(band[i, k - i + b])
            if value > best_size:
                best, best_size = i, value
        pivots[k] = best
        if best_size == 0.0:
            return False
        if best != k:
            for j in range(k, last_col + 1):
                t = band[k, j - k + b]
                band[k, j - k + b] = band[best, j - best + b]
                band[best, j - best + b] = t
        inverse = 1.0 / band[k, b]
        for i in range(k + 1, last_row + 1):
            a = band[i, k - i + b]
            if a != 0.0:
                factor = a * inverse
                band[i, k - i + b] = factor
                for j in range(k + 1, last_col + 1):
                    band[i, j - i + b] -= factor * band[k, j - k + b]
    return True


def _last_column(k, m, w):
    """The last column a row of the factors can reach from column ``k`` on: the end of
    the next field's ``w`` columns (:func:`_factor`)."""
    return min(w * (k // w) + 2 * w - 1, m - 1)


def _modulus(z: complex) -> float:
    """``|z|`` from the square root of ``|z|^2`` (to an ulp of ``abs``, which guards
    against overflow at every call: here only outside ``1e-145 < |z| < 1e145``)."""
    size2 = z.real * z.real + z.imag * z.imag
    if 1e-290 < size2 < 1e290:
        return math.sqrt(size2)
    return abs(z)


def _size2(z: complex) -> float:
    """``|z|^2`` (orders as ``|z|`` does, without its square root)."""
    return z.real * z.real + z.imag * z.imag


def _rescaled(product: complex, log_sum: float) -> tuple[complex, float]:
    """``product`` brought back to modulus 1, its log added to ``log_sum``, where it
    leaves ``1e-100 < |product| < 1e100`` (a running product of pivots or factors is
    kept in range so: no ``log`` per factor, no overflow); a product of 0 is kept."""
    size2 = _size2(product)
    if 1e-200 < size2 < 1e200 or size2 == 0.0:
        return product, log_sum
    modulus = _modulus(product)
    return product / modulus, log_sum + math.log(modulus)


def _solve_factored(band, pivots, inverse, m, b, w, x, conjugate):
    """``A x = rhs`` (or ``A^H x = rhs`` with ``conjugate``) in place, from :func:`_factor`
    and the reciprocals of its pivots (``inverse``)."""
    if not conjugate:
        for k in range(m):
            p = pivots[k]
            if p != k:
                x[k], x[p] = x[p], x[k]
            for i in range(k + 1, min(k + b, m - 1) + 1):
                x[i] -= band[i, k - i + b] * x[k]
        for k in range(m - 1, -1, -1):
            total = x[k]
            for j in range(k + 1, _last_column(k, m, w) + 1):
                total -= band[k, j - k + b] * x[j]
            x[k] = total * inverse[k]
    else:
        for k in range(m):
            total = x[k]
            # The rows of U that reach column k: from the previous field's on.
            for j in range(max(0, w * (k // w) - w), k):
                total -= band[j, k - j + b].conjugate() * x[j]
            x[k] = total * inverse[k].conjugate()
        for k in range(m - 1, -1, -1):
            total = x[k]
            for i in range(k + 1, min(k + b, m - 1) + 1):
                total -= band[i, k - i + b].conjugate() * x[i]
            x[k] = total
            p = pivots[k]
            if p != k:
                x[k], x[p] = x[p], x[k]


def _inverse_norm(band, pivots, inverse, m, b, w, x, z):
    """An estimate of ``||A^-1||_1`` from the factors (Hager's method with Higham's
    refinements, as LAPACK's ``zlacn2``): a lower bound, in practice within a factor
    of 3 and usually exact, from about five solves."""
    for i in range(m):
        x[i] = 1.0 / m
    _solve_factored(band, pivots, inverse, m, b, w, x, False)
    estimate = 0.0
    for i in range(m):
        estimate += _modulus(x[i])
    if m == 1:
        return estimate
    j = 0
    for _ in range(5):
        for i in range(m):
            size = _modulus(x[i])
            z[i] = x[i] * (1.0 / size) if size > 0.0 else 1.0
        _solve_factored(band, pivots, inverse, m, b, w, z, True)
        previous_j = j
        j = 0
        for i in range(1, m):
            if _size2(z[i]) > _size2(z[j]):
                j = i
        if _ > 0 and _size2(z[j]) <= _size2(z[previous_j]):
            break
        for i in range(m):
            x[i] = 0.0
        x[j] = 1.0
        _solve_factored(band, pivots, inverse, m, b, w, x, False)
        previous = estimate
        estimate = 0.0
        for i in range(m):
            estimate += _modulus(x[i])
        if estimate <= previous:
            estimate = previous
            break
    # Higham's alternative vector, against the estimator's worst cases.
    for i in range(m):
        x[i] = (1.0 if i % 2 == 0 else -1.0) * (1.0 + i / (m - 1))
    _solve_factored(band, pivots, inverse, m, b, w, x, False)
    alternative = 0.0
    for i in range(m):
        alternative += _modulus(x[i])
    return max(estimate, 2.0 * alternative / (3.0 * m))


def _system_scratch(m, b):
    """A forced system's scratch arrays, reused from point to point: the band (``m``
    unknowns, bandwidth ``b``), the pivots, and the condition estimate's column sums,
    three vectors and the pivots' reciprocals (:func:`_condition_solve`)."""
    return (
        np.zeros((m, 3 * b + 1), dtype=np.complex128),
        np.empty(m, dtype=np.int64),
        np.empty(m),
        np.empty(m, dtype=np.complex128),
        np.empty(m, dtype=np.complex128),
        np.empty(m, dtype=np.complex128),
        np.empty(m, dtype=np.complex128),
    )


def _condition_solve(band, pivots, m, b, w, x, y, z, inverse, column_sum):
    """Factor the band in place, solve for ``x`` (the right-hand side, overwritten) and
    return the 1-norm condition estimate ``||A||_1 * est(||A^-1||_1)``; ``inf`` (and
    ``x`` left as it was) where a pivot is exactly zero. ``y``, ``z``, ``inverse``,
    ``column_sum``: scratch of length ``m``."""
    # ||A||_1: the largest column sum, before the factors overwrite the band.
    for c in range(m):
        column_sum[c] = 0.0
    for i in range(m):
        for c in range(max(0, i - b), min(m, i + b + 1)):
            column_sum[c] += _modulus(band[i, c - i + b])
    norm = 0.0
    for c in range(m):
        norm = max(norm, column_sum[c])
    if not _factor(band, pivots, m, b, w):
        return np.inf
    for k in range(m):
        inverse[k] = 1.0 / band[k, b]
    _solve_factored(band, pivots, inverse, m, b, w, x, False)
    return norm * _inverse_norm(band, pivots, inverse, m, b, w, y, z)


def _forced_points(left, across, into, right, rhs, coefficients, condition, singular):
    """The block-bidiagonal systems of :mod:`rotorbeam.solvers.assembled`, one a point:
    assembled as a band, factored, solved, and the 1-norm condition estimated."""
    n_points = rhs.shape[0]
    w = left.shape[2]
    h = w // 2
    n = across.shape[1] + 1
    m = w * n
    b = w + h - 1
    band, pivots, column_sum, x, y, z, inverse = _system_scratch(m, b)
    for p in range(n_points):
        band[:, :] = 0.0
        for r in range(h):
            for c in range(w):
                band[r, c - r + b] = left[p, r, c]
                i = m - h + r
                band[i, m - w + c - i + b] = right[p, r, c]
        for j in range(1, n):
            top = h + w * (j - 1)
            for r in range(w):
                i = top + r
                for c in range(w):
                    band[i, w * (j - 1) + c - i + b] = across[p, j - 1, r, c]
                    band[i, w * j + c - i + b] = into[p, j - 1, r, c]
        for i in range(m):
            x[i] = rhs[p, i]
        condition[p] = _condition_solve(band, pivots, m, b, w, x, y, z, inverse, column_sum)
        singular[p] = not math.isfinite(condition[p])
        if not singular[p]:
            for i in range(m):
                coefficients[p, i] = x[i]


def _unit_columns(f, half, d, start, end, scale):
    """Scale field ``f``'s basis columns (local, at both ends) to unit size in global
    variables (row scales ``d``) where their form peaks, as
    :func:`rotorbeam.field.field_solution` does: at ``xi = 1`` for the bounded
    ``exp(lambda (xi - 1))`` columns, else at ``xi = 0``; the factors into ``scale``."""
    trig = half[5]
    for c in range(4):
        at_end = (c == 1 and not trig[f, 0]) or (c == 3 and not trig[f, 1])
        total = 0.0
        for r in range(4):
            value = d[r] * (end[r, c] if at_end else start[r, c])
            total += value.real * value.real + value.imag * value.imag
        size = math.sqrt(total)
        factor = 1.0 / size if size > 0.0 else 1.0
        scale[c] = factor
        for r in range(4):
            start[r, c] *= factor
            end[r, c] *= factor


def _basis_at(f, half, phi_f, xi, d, out):
    """The bounded basis of field ``f`` at ``0 < xi < 1`` in local variables (the forms of
    :func:`_field_states`, unscaled), into ``out`` (4x4); as
    :func:`rotorbeam.field.basis_states` before its column scale."""
    gamma, delta, shear, P, lam, trig, series = half
    g_f = gamma[f]
    if series[f]:
        # expm(xi L A) D^-1: the global identity at xi = 0 carried to xi.
        _series_states(g_f, phi_f, delta[f], xi, out)
        for r in range(4):
            for c in range(4):
                out[r, c] = out[r, c] / d[c]
        return
    for k in range(2):
        lk = lam[f, k]
        gk = P[f, k] + shear[f]
        c0 = 2 * k
        if trig[f, k]:
            # "c" has W = cosh(lambda xi), "s" has W = lambda sinh(lambda xi).
            ch, sc = _cosh_shc(lk * xi)
            sc *= xi
            out[0, c0], out[1, c0], out[2, c0], out[3, c0] = ch, gk * sc, -g_f * sc, gk * ch
            out[0, c0 + 1], out[1, c0 + 1] = P[f, k] * sc, gk * ch
            out[2, c0 + 1], out[3, c0 + 1] = -g_f * ch, gk * P[f, k] * sc
        else:
            # exp(-lambda xi) v(-lambda) and exp(lambda (xi - 1)) v(lambda).
            minus = cmath.exp(-lk * xi)
            plus = cmath.exp(lk * (xi - 1.0))
            v0, v1, v2, v3 = lk, gk, -g_f, lk * gk
            out[0, c0], out[1, c0] = -v0 * minus, v1 * minus
            out[2, c0], out[3, c0] = v2 * minus, -v3 * minus
            out[0, c0 + 1], out[1, c0 + 1] = v0 * plus, v1 * plus
            out[2, c0 + 1], out[3, c0 + 1] = v2 * plus, v3 * plus


def _response_points(omega, spin, force, fields, xi, rotor, terms, halves, states, condition):
    """The forced loop: per point the system of :func:`_points` with unit basis columns
    and the unbalance on the shear rows, solved by the banded LU with its condition
    estimate (``condition``), and the physical states ``[W, Psi, Q, M]`` of every half at
    the positions (``fields``, ``xi``) into ``states`` (N, positions, halves, 4)."""
    phi = rotor[0]
    w_scale, q_scale, m_scale, log_basis_scale = rotor[5:9]
    ei0 = rotor[14]
    n = phi.shape[0]
    width = 4 * halves
    h = width // 2
    size = width * n
    b = width + h - 1
    band, pivots, column_sum, x, y, z, inverse = _system_scratch(size, b)
    roots, stations = _scratch(n)
    gamma, delta, shear, P, lam, trig, series = roots
    alpha = stations[0]
    start = np.empty((n, 2, 4, 4), dtype=np.complex128)
    end = np.empty((n, 2, 4, 4), dtype=np.complex128)
    d = np.empty((n, 2, 4))
    scale = np.empty((n, 2, 4))
    basis = np.empty((4, 4), dtype=np.complex128)
    ell = np.empty(2)
    log_ell = np.empty(2)
    per_point = terms.shape[1] > 1
    for p in range(omega.shape[0]):
        row = p if per_point else 0
        _prepare_point(omega[p], spin[p], row, rotor, terms, halves, roots, stations, ell, log_ell)
        band[:, :] = 0.0
        for f in range(n):
            for half in range(halves):
                arrays = _half_arrays(half, gamma, delta, shear, P, lam, trig, series)
                _row_scales(f, ell[half], w_scale, q_scale, m_scale, d[f, half])
                _field_states(
                    f,
                    arrays,
                    phi[f],
                    log_basis_scale[f],
                    log_ell[half],
                    d[f, half],
                    start[f, half],
                    end[f, half],
                    False,
                )
                _unit_columns(f, arrays, d[f, half], start[f, half], end[f, half], scale[f, half])
            _field_rows(band, f, n, halves, b, d[f], start[f], end[f], stations)
        # The unbalance on the A half's shear rows: -alpha F l^2 / EI0 (station.py).
        for i in range(size):
            x[i] = 0.0
        for j in range(n + 1):
            if force[p, j] != 0.0:
                i = 0 if j == 0 else (size - h if j == n else h + width * (j - 1) + 2)
                x[i] = -alpha[0, j] * force[p, j] * (ell[0] * ell[0] / ei0)
        condition[p] = _condition_solve(band, pivots, size, b, width, x, y, z, inverse, column_sum)
        if not math.isfinite(condition[p]):
            states[p] = np.nan
            continue
        for k in range(fields.shape[0]):
            f = fields[k]
            # Local variables to physical ones: [L, 1, EI / L^2, EI / L].
            physical = (w_scale[f], 1.0, q_scale[f] * ei0, m_scale[f] * ei0)
            for half in range(halves):
                if xi[k] == 0.0:
                    X = start[f, half]
                elif xi[k] == 1.0:
                    X = end[f, half]
                else:
                    arrays = _half_arrays(half, gamma, delta, shear, P, lam, trig, series)
                    _basis_at(f, arrays, phi[f], xi[k], d[f, half], basis)
                    for c in range(4):
                        for r in range(4):
                            basis[r, c] *= scale[f, half, c]
                    X = basis
                first = width * f + 4 * half
                for r in range(4):
                    total = 0.0j
                    for c in range(4):
                        total += X[r, c] * x[first + c]
                    states[p, k, half, r] = physical[r] * total


def _jit(numba, function):
    """``function`` compiled, cached on disk where numba finds a writable place (beside
    the package, or its user-wide cache folder); without one, compiled in memory."""
    options = {"nogil": True, "error_model": "numpy"}
    try:
        return numba.njit(cache=True, **options)(function)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(cache=False, **options)(function)


def compiled_forced(
    left: np.ndarray, across: np.ndarray, into: np.ndarray, right: np.ndarray, rhs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Solve the assembled solver's block-bidiagonal systems, one per point.

    Parameters
    ----------
    left, right : ndarray of complex, shape (N, h, w)
        The end rows on the first and on the last field's coefficients (``w`` = 4,
        or 8 for the doubled state, ``h = w / 2``).
    across, into : ndarray of complex, shape (N, n - 1, w, w)
        Each inner station's rows on the field before it and on the field after it.
    rhs : ndarray of complex, shape (N, w n)
        The right-hand sides in the rows' order.

    Returns
    -------
    coefficients : ndarray of complex, shape (N, w n)
        (NaN where the system is exactly singular).
    condition : ndarray, shape (N,)
        The 1-norm condition number of each system (an estimate: a lower bound, in
        practice within a factor of 3); ``inf`` where it is exactly singular.
    """
    n_points, size = rhs.shape
    coefficients = np.empty((n_points, size), dtype=complex)
    condition = np.empty(n_points)
    singular = np.zeros(n_points, dtype=bool)

    def cast(a):
        return np.ascontiguousarray(a, dtype=complex)

    arrays = (cast(left), cast(across), cast(into), cast(right), cast(rhs))
    _loop("_forced_points")(*arrays, coefficients, condition, singular)
    coefficients[singular] = np.nan
    return coefficients, condition


def compiled_response(
    kernel,
    omega: np.ndarray,
    spin: np.ndarray,
    force: np.ndarray,
    fields: np.ndarray,
    xi: np.ndarray,
    supports=None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A forced solution and its states at positions, in one compiled loop over the points.

    Per point, the system of the assembled solver (:mod:`rotorbeam.solvers.assembled`:
    the bounded bases with unit columns, the station rows, the forces on the shear
    rows) is built in the loop from the root pairs (the helpers of :func:`compiled_delta`),
    solved by the banded LU with partial pivoting, its 1-norm condition estimated, and
    the states evaluated at the positions; anisotropic supports take the doubled state.

    Parameters
    ----------
    kernel : DeltaKernel
        The rotor's constants (:func:`rotorbeam.solvers.kernel.delta_kernel`).
    omega : ndarray of complex, shape (N,)
        Whirl frequencies, rad/s (``+Omega`` for the unbalance response).
    spin : ndarray, shape (N,)
        Spin speeds, rad/s.
    force : ndarray of complex, shape (N, n + 1)
        The force at each station, N (it drives the forward component ``A``).
    fields : ndarray of int, shape (P,)
        The field of each position (numbered from 0).
    xi : ndarray, shape (P,)
        Its local coordinate ``x / L`` in ``[0, 1]``; 0 and 1 are the field's ends.
    supports : SupportTerms, optional
        As in :func:`compiled_delta`.

    Returns
    -------
    forward, backward : ndarray of complex, shape (N, P, 4)
        The physical states ``[W, Psi, Q, M]`` (m, rad, N, N m) of the forward component
        ``A`` and of the backward one ``B`` (zero for isotropic supports) at the
        positions; NaN at points whose system is exactly singular.
    condition : ndarray, shape (N,)
        The 1-norm condition number of each point's whole system (Hager-Higham's
        estimate from the factors: a lower bound, in practice within a factor of 3);
        ``inf`` where it is exactly singular.
    """
    halves = 1 if kernel.layout.isotropic else 2
    n_points = omega.shape[0]
    fields = np.ascontiguousarray(fields, dtype=np.int64)
    states = np.zeros((n_points, fields.size, halves, 4), dtype=complex)
    condition = np.empty(n_points)
    _loop("_response_points")(
        np.ascontiguousarray(omega, dtype=complex),
        np.ascontiguousarray(spin, dtype=float),
        np.ascontiguousarray(force, dtype=complex),
        fields,
        np.ascontiguousarray(xi, dtype=float),
        _rotor(kernel),
        _terms(kernel, spin, supports),
        halves,
        states,
        condition,
    )
    forward = states[:, :, 0]
    backward = states[:, :, 1] if halves == 2 else np.zeros_like(forward)
    return forward, backward, condition
