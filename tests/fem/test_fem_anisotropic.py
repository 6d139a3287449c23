"""Tests of rotorbeam.fem with general (anisotropic, cross-coupled, tabulated) supports.

The doubled complex form over ``[u_A, u_B]`` (docs/theory.md section 8) is checked
against Friswell et al. (2010), examples 5.9.1-5.9.4, against exact invariants of
the support matrices, and against a straightforward real-coordinate model (y and
z planes, 4 DOF per node) assembled here from the same element matrices. Every
tolerance says where it comes from.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import (
    classified_critical_speeds,
    classify,
    count_critical_speeds_below,
    dynamic_matrix,
    element_matrices,
    fe_model,
    synchronous_critical_speeds,
    unbalance_response,
    whirl_eigenvalues,
)
from rotorbeam.layout import layout

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "friswell_5_9_1.toml"
RPM = 2.0 * math.pi / 60.0
HZ = 2.0 * math.pi
#: Relative round-off allowance of a dense eigen-solve of these models (the
#: eigenvalues come out to ~1e-13 relative; cond of the modes ~1e3 at most).
ROUND_OFF = 1e-9


def _disk(x: float, outer: float) -> rb.Disk:
    """The book's 70 mm wide steel disk on a 50 mm bore, inertias from its geometry
    (32.5897 kg, J_d 0.17809, J_p 0.32956 kg m^2 for D = 280 mm; 51.5253 kg, 0.42358,
    0.80508 for 350 mm as examples/friswell_5_9_1.toml rounds them)."""
    width, bore, rho = 0.07, 0.05, 7810.0
    mass = rho * math.pi * width * (outer**2 - bore**2) / 4.0
    jp = mass * (outer**2 + bore**2) / 8.0
    return rb.Disk(x=x, mass=mass, Jd=jp / 2.0 + mass * width**2 / 12.0, Jp=jp)


def friswell(**bearing) -> rb.Rotor:
    """Friswell's 5.9.1 rotor on two equal bearings ``Bearing(x, **bearing)``.

    The shaft and material of examples/friswell_5_9_1.toml (1.5 m, d = 50 mm,
    E = 211 GPa, G = 81.2 GPa, rho = 7810 kg/m^3, Cowper's shear coefficient); the
    disks at full precision from their geometry: the file's 5-6 digit disk data move
    the 827.08 rad/s mode of 5.9.1 at 4000 rpm by 5.8e-6 relative, past the book's
    rounding (827.07486 against 827.08 +- 0.005).
    """
    base = rb.load_model(EXAMPLE)
    return dataclasses.replace(
        base,
        disks=(_disk(0.5, 0.28), _disk(1.0, 0.35)),
        bearings=tuple(rb.Bearing(x, **bearing) for x in (0.0, 1.5)),
    )


# Friswell et al. (2010), "Dynamics of Rotating Machines", examples 5.9.1-5.9.4:
# (example, bearing, elements per field, spin rpm, unit, printed natural frequencies as
# printed, so that trailing zeros keep their digit).
# 5.9.1-5.9.3 are the book's six-element values (2 per field, the stations at 0.5
# and 1.0 m cut the shaft in three fields); 5.9.4's come from 48 elements (16 per field).
FRISWELL = [
    ("5.9.1", dict(k=1e6), 2, 0, 1.0, "86.66 86.66 274.31 274.31 716.79 716.79"),
    ("5.9.1", dict(k=1e6), 2, 4000, 1.0, "85.39 87.80 251.78 294.71 600.18 827.08"),
    ("5.9.2", dict(kyy=1e6, kzz=0.8e6), 2, 0, 1.0, "82.65 86.66 254.52 274.31 679.49 716.79"),
    (
        "5.9.2",
        dict(kyy=1e6, kzz=0.8e6),
        2,
        4000,
        1.0,
        "82.33 86.86 239.64 287.25 583.49 806.89",
    ),
    ("5.9.3", dict(kyy=1e6, kzz=0.2e6), 2, 4000, HZ, "8.545 13.77 22.35 44.06 78.76 120.4"),
    (
        "5.9.4",
        dict(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6),
        16,
        0,
        HZ,
        "11.663 14.801 33.970 49.192 97.944 126.568",
    ),
    (
        "5.9.4",
        dict(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6),
        16,
        4000,
        HZ,
        "11.652 14.788 33.155 49.686 89.401 133.721",
    ),
]


def _printed(text: str) -> tuple[np.ndarray, np.ndarray]:
    """The values printed in the book, and half a unit of the last printed digit of each."""
    words = text.split()
    half = [0.5 * 10.0 ** -len(w.split(".")[1]) if "." in w else 0.5 for w in words]
    return np.array([float(w) for w in words]), np.array(half)


@pytest.mark.parametrize(("example", "bearing", "per_field", "rpm", "unit", "printed"), FRISWELL)
def test_friswell_examples(example, bearing, per_field, rpm, unit, printed):
    """The six lowest natural frequencies reproduce the book's to its printed digits.

    Tolerance: half a unit of the last printed digit (the book's rounding) plus
    1e-9 relative for our round-off. The model is the book's mesh, so no
    discretisation error enters (measured: within 0.91 of the half unit at most,
    5.9.2 at 4000 rpm, mode 1: 82.32547 against 82.33). The example file's disk data
    are rounded to 5-6 digits (moves some frequencies by ~6e-6 relative, far
    inside the printed rounding).
    """
    model = fe_model(friswell(**bearing), elements_per_field=per_field)
    assert model.n_elements == 3 * per_field
    whirl = whirl_eigenvalues(model, rpm * RPM)
    got = whirl.frequency[:6] / unit
    printed, half_unit = _printed(printed)
    tolerance = half_unit + ROUND_OFF * printed
    miss = np.abs(got - printed) - tolerance
    if example == "5.9.3":
        # Not reproduced: mode 5, 78.75483 Hz against the printed 78.76, misses the
        # rounding by 1.7e-4 Hz (2.2e-6 relative). Not the mesh (finer meshes move it
        # down, to 78.7449 on 64 per field), nor Cowper's coefficient alone: a
        # shear coefficient of ~0.890-0.895 instead of 0.8863 would bring it in (and
        # keep the others), Hutchinson's 0.924 pushes mode 4 out. Held to what we
        # measure, so that a change shows.
        assert 0.0 < miss[4] <= 2.5e-6 * printed[4], miss
        miss[4] = 0.0
    assert np.all(miss <= 0.0), (got, printed)
    assert model.isotropic == (example == "5.9.1")
    assert whirl.doubled == (example != "5.9.1")


def test_friswell_5_9_2_directions():
    """5.9.2 at 4000 rpm: the six lowest modes alternate backward / forward; at 0 rpm
    every orbit is a straight line (along the bearings' principal axes).

    Exact labels; the forward share is below 0.5 for the backward and above for the
    forward modes (exact inequalities).
    """
    model = fe_model(friswell(kyy=1e6, kzz=0.8e6), elements_per_field=2)
    whirl = whirl_eigenvalues(model, 4000 * RPM)
    assert list(whirl.direction[:6]) == ["backward", "forward"] * 3
    assert np.all((whirl.forward_share[:6] > 0.5) == (whirl.direction[:6] == "forward"))
    still = whirl_eigenvalues(model, 0.0)
    # The six lowest: higher up the y and z modes (a bearing hardly moves there) come
    # within round-off of each other and their eigenvectors mix.
    assert np.all(still.direction[:6] == "planar")
    # forward()/backward() split by the classification.
    np.testing.assert_array_equal(whirl.forward().frequency[:3], whirl.frequency[1:6:2])


# ---------------------------------------------------------------------------
# Invariants of the support matrices.
# ---------------------------------------------------------------------------


def _by_frequency(s: np.ndarray) -> np.ndarray:
    """Eigenvalues by ascending frequency Im s (their real parts may be round-off)."""
    return s[np.argsort(s.imag)]


def _frequencies(rotor: rb.Rotor, spin: float, count: int = 12) -> np.ndarray:
    """The lowest natural frequencies, each pair omega / -conj(omega) once, rad/s."""
    whirl = whirl_eigenvalues(fe_model(rotor, elements_per_field=2), spin)
    return np.sort(whirl.frequency)[:count]


def test_zero_spin_is_the_union_of_two_isotropic_rotors():
    """At Omega = 0 with kyz = kzy = 0 the y and z planes decouple: the spectrum is the
    union of the isotropic rotors with k = kyy and k = kzz (each once).

    Tolerance ROUND_OFF relative (eigenvalues to ~1e-13; measured 2e-14).
    """
    aniso = _frequencies(friswell(kyy=1e6, kzz=0.2e6, cyy=300.0, czz=100.0), 0.0)
    parts = [
        whirl_eigenvalues(fe_model(friswell(k=k, c=c), elements_per_field=2), 0.0).forward()
        for k, c in ((1e6, 300.0), (0.2e6, 100.0))
    ]
    union = np.sort(np.concatenate([p.frequency for p in parts]))[:12]
    np.testing.assert_allclose(aniso, union, rtol=ROUND_OFF)


@pytest.mark.parametrize("rpm", [0, 4000])
def test_rotating_the_principal_axes_changes_nothing(rpm):
    """kyy = kzz = 1, kyz = kzy = 0.5 MN/m is kyy = 1.5, kzz = 0.5 MN/m turned by 45 deg.

    A rotation of the bearing axes multiplies K_c by exp(2 j theta) (a unitary change
    of the B half): every eigenvalue, damped ones too, is unchanged. Also a general
    angle with damping. Tolerance ROUND_OFF relative to the largest |s| kept.
    """
    spin = rpm * RPM
    turned = whirl_eigenvalues(
        fe_model(friswell(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6), elements_per_field=2), spin
    )
    principal = whirl_eigenvalues(
        fe_model(friswell(kyy=1.5e6, kzz=0.5e6), elements_per_field=2), spin
    )
    np.testing.assert_allclose(
        _by_frequency(turned.s[:12]), _by_frequency(principal.s[:12]), rtol=ROUND_OFF
    )
    theta = 0.3
    R = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    k = R @ np.diag([1.5e6, 0.5e6]) @ R.T
    c = R @ np.diag([400.0, 100.0]) @ R.T
    general = friswell(
        kyy=k[0, 0], kyz=k[0, 1], kzy=k[1, 0], kzz=k[1, 1],
        cyy=c[0, 0], cyz=c[0, 1], czy=c[1, 0], czz=c[1, 1],
    )  # fmt: skip
    damped = friswell(kyy=1.5e6, kzz=0.5e6, cyy=400.0, czz=100.0)
    a = whirl_eigenvalues(fe_model(general, elements_per_field=2), spin).s[:12]
    b = whirl_eigenvalues(fe_model(damped, elements_per_field=2), spin).s[:12]
    np.testing.assert_allclose(_by_frequency(a), _by_frequency(b), rtol=ROUND_OFF)


def test_skew_cross_coupling_splits_modes_into_growing_and_decaying_pairs():
    """kyz = -kzy = q at zero spin: K_d = k - j q, isotropic (single form, complex K).

    The forward and backward whirl of each mode have the same frequency and log
    decrements +-delta (the conjugate of the forward equation is the backward one
    with q -> -q; at zero spin nothing else tells the directions apart).
    Tolerance ROUND_OFF relative (frequencies) and ROUND_OFF times the largest
    |delta| (decrements). delta is not zero: the cross-coupling does work.
    """
    q = 2e5
    model = fe_model(friswell(kyy=1e6, kzz=1e6, kyz=q, kzy=-q), elements_per_field=2)
    assert model.isotropic
    terms = model.support_terms(0.0)
    np.testing.assert_array_equal(terms.kd, 1e6 - 1j * q)
    whirl = whirl_eigenvalues(model, 0.0)
    forward, backward = whirl.forward(), whirl.backward()
    assert len(forward.s) == len(backward.s) == model.n_dof
    np.testing.assert_allclose(forward.frequency, backward.frequency, rtol=ROUND_OFF)
    delta = forward.log_dec
    assert np.abs(delta[:3]).min() > 1e-4
    np.testing.assert_allclose(
        delta, -backward.log_dec, rtol=0, atol=ROUND_OFF * np.abs(delta).max()
    )
    # The roots make the (non-symmetric) dynamic matrix singular.
    D = dynamic_matrix(model, whirl.omega[:6], 0.0)
    sigma = np.linalg.svd(D, compute_uv=False)
    assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10)


def test_isotropic_model_in_the_doubled_form_gives_the_same_roots_once():
    """An isotropic rotor run through the doubled form: its roots with Re omega > 0
    are the forward roots and -conj of the backward roots of the single form, each
    once, with the same directions. Damped, spinning, 5.9.1 with c = 500 N s/m.

    Tolerance 1e-10 relative to |s| (two dense eigen-solves, round-off ~1e-13).
    """
    model = fe_model(friswell(k=1e6, c=500.0), elements_per_field=2)
    spin = 4000 * RPM
    single = whirl_eigenvalues(model, spin)
    whirl = whirl_eigenvalues(model, spin, doubled=True)
    assert whirl.doubled and np.all(whirl.omega.real > 0)
    s, direction, share = whirl.s, whirl.direction, whirl.forward_share
    order = np.argsort(s.imag)
    # omega' = -conj(omega) with omega = -j s is s' = conj(s).
    forward, backward = single.forward().s, single.backward().s
    expected = np.concatenate([forward, np.conj(backward)])
    labels = np.array(["forward"] * len(forward) + ["backward"] * len(backward))
    ref = np.argsort(expected.imag)
    assert len(s) == len(expected) == 2 * model.n_dof
    np.testing.assert_allclose(s[order], expected[ref], rtol=1e-10)
    np.testing.assert_array_equal(direction[order], labels[ref])
    np.testing.assert_allclose(share[order], labels[ref] == "forward", rtol=0, atol=1e-10)
    # classify() on the doubled form of an isotropic mode: all A or all B.
    u = np.zeros((2, 2 * model.n_dof), dtype=complex)
    u[0, : model.n_dof] = 1.0
    u[1, model.n_dof :] = 1.0
    assert list(classify(model, u)[0]) == ["forward", "backward"]


# ---------------------------------------------------------------------------
# A straightforward real-coordinate reference: y and z planes, 4 DOF per node.
# ---------------------------------------------------------------------------

#: A general support: anisotropic, cross-coupled both ways, damped, with added mass.
GENERAL = dict(
    kyy=1.2e6, kyz=0.3e6, kzy=-0.1e6, kzz=0.5e6,
    cyy=400.0, cyz=50.0, czy=-30.0, czz=150.0,
    myy=2.0, myz=0.4, mzy=0.1, mzz=1.0,
)  # fmt: skip


def real_coordinate_model(rotor: rb.Rotor, per_field: int):
    """Real matrices over q = [w_y, psi_y, w_z, psi_z] per node (psi = dw/dx, m and rad).

    Assembled element by element from :func:`element_matrices` (the same Timoshenko
    element), disks on the nodes, the bearings' 2x2 matrices on (w_y, w_z). The complex
    form ``M w'' + (C - j Omega Gp) w' + K w = F``, ``w = w_y + j w_z``, splits into
    ``M y'' + C y' + Omega Gp z' + K y = F_y`` and ``M z'' + C z' - Omega Gp y' + K z = F_z``:
    the gyroscopic matrix couples the planes as ``Omega [[0, Gp], [-Gp, 0]]`` on q'.
    Returns (K, C, M, G, W_y index, W_z index), ``G`` to be multiplied by ``Omega``.
    """
    model = fe_model(rotor, elements_per_field=per_field)  # only for the node positions
    x = model.x
    seg = rotor.segments[0]
    mat = seg.material
    n_nodes = len(x)
    size = 4 * n_nodes
    K, C, M, G = (np.zeros((size, size)) for _ in range(4))
    for e in range(n_nodes - 1):
        Ke, Mt, Mr = element_matrices(
            [x[e + 1] - x[e]],
            [mat.E * seg.inertia],
            [seg.kappa * mat.G * seg.area],
            [mat.rho * seg.area],
            [mat.rho * seg.inertia],
        )
        _, _, Ge = element_matrices(
            [x[e + 1] - x[e]],
            [mat.E * seg.inertia],
            [seg.kappa * mat.G * seg.area],
            [0.0],
            [mat.rho * 2.0 * seg.inertia],
        )
        y = np.array([4 * e, 4 * e + 1, 4 * e + 4, 4 * e + 5])
        z = y + 2
        for rows, cols, block, target in (
            (y, y, Ke[0], K), (z, z, Ke[0], K),
            (y, y, Mt[0] + Mr[0], M), (z, z, Mt[0] + Mr[0], M),
            (y, z, Ge[0], G), (z, y, -Ge[0], G),
        ):  # fmt: skip
            target[np.ix_(rows, cols)] += block
    node = {round(v, 9): i for i, v in enumerate(x)}
    for disk in rotor.disks:
        i = node[round(disk.x, 9)]
        for j in (4 * i, 4 * i + 2):
            M[j, j] += disk.mass
        for j in (4 * i + 1, 4 * i + 3):
            M[j, j] += disk.Jd
        G[4 * i + 1, 4 * i + 3] += disk.Jp
        G[4 * i + 3, 4 * i + 1] -= disk.Jp
    for bearing in rotor.bearings:
        i = node[round(bearing.x, 9)]
        yz = [4 * i, 4 * i + 2]
        _, table = bearing.table()
        for target, block in zip((K, C, M), table[0], strict=True):
            target[np.ix_(yz, yz)] += block
    return K, C, M, G, 4 * np.arange(n_nodes), 4 * np.arange(n_nodes) + 2


def test_forced_response_matches_the_real_coordinate_model():
    """The orbit from (A, B) is the real-coordinate response, for a general support.

    Unbalance U = m e exp(j phase) on the second disk: F_y + j F_z = U Omega^2
    exp(j Omega t), i.e. the phasors F_y = U Omega^2, F_z = -j U Omega^2. Then
    w_y = Re(Y exp(j Omega t)), w_z = Re(Z exp(j Omega t)) with Y = A + B,
    Z = -j (A - B). Tolerance 1e-9 relative to the largest amplitude: two dense
    solves of matrices with condition numbers up to ~1e7 near the resonances.
    """
    rotor = dataclasses.replace(
        friswell(**GENERAL),
        disks=(
            _disk(0.5, 0.28),
            dataclasses.replace(_disk(1.0, 0.35), eccentricity=1e-4, phase=0.7),
        ),
    )
    model = fe_model(rotor, elements_per_field=3)
    spin = np.linspace(10.0, 900.0, 40)
    response = unbalance_response(model, rotor, spin)
    K, C, M, G, iy, iz = real_coordinate_model(rotor, 3)
    U = rotor.disks[1].unbalance
    disk = model.station_node[2]
    F = np.zeros((len(spin), K.shape[0]), dtype=complex)
    F[:, iy[disk]] = U * spin**2
    F[:, iz[disk]] = -1j * U * spin**2
    D = (
        K[None]
        + 1j * spin[:, None, None] * (C[None] + spin[:, None, None] * G[None])
        - spin[:, None, None] ** 2 * M[None]
    )
    q = np.linalg.solve(D, F[..., None])[..., 0]
    Y, Z = q[:, iy], q[:, iz]
    A, B = response.W, response.W_backward
    scale = np.abs(Y).max()
    np.testing.assert_allclose(A + B, Y, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(-1j * (A - B), Z, rtol=0, atol=1e-9 * scale)
    assert np.abs(B).max() > 1e-2 * np.abs(A).max()  # the support does couple
    major, minor = response.orbit
    assert np.all(major >= minor)
    # An isotropic rotor has no backward component.
    iso = unbalance_response(
        fe_model(friswell(k=1e6), elements_per_field=2), np.array([0, 0, 1e-5, 0]), spin
    )
    assert not iso.W_backward.any()


def test_whirl_eigenvalues_match_the_real_coordinate_model():
    """The doubled form's roots (Re omega > 0) are the real-coordinate state-space
    eigenvalues with Im s > 0, for the general support at 4000 rpm.

    Tolerance 1e-9 relative: two dense eigen-solves, round-off ~1e-13 (the lowest
    12; the real model's plain companion form loses digits on the highest modes).
    """
    rotor = friswell(**GENERAL)
    spin = 4000 * RPM
    K, C, M, G, _, _ = real_coordinate_model(rotor, 2)
    n = K.shape[0]
    A = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C + spin * G)]]
    )
    s = scipy.linalg.eigvals(A)
    s = _by_frequency(s[s.imag > 0])[:12]
    whirl = whirl_eigenvalues(fe_model(rotor, elements_per_field=2), spin)
    np.testing.assert_allclose(whirl.s[:12], s, rtol=1e-9)


# ---------------------------------------------------------------------------
# Synchronous critical speeds and Sylvester's count.
# ---------------------------------------------------------------------------


def test_anisotropic_critical_speeds_are_bracketed_and_are_whirl_roots():
    """5.9.2 (kyy = 1, kzz = 0.8 MN/m): synchronous critical speeds of the doubled form.

    The support stiffness lies between 0.8 I and I (Loewner order), so the j-th
    critical speed (both directions, ascending) lies between the j-th of the
    isotropic rotors with k = 0.8 and 1 MN/m (Courant-Fischer on the pencil
    ``(M2 - G2) - nu K2`` with K2 positive definite: each positive ``nu_j`` decreases
    as K2 grows); checked to 1e-12 relative (eigh round-off). The isotropic forward
    critical near 86.9 rad/s splits into 82.64 and 86.67 rad/s with backward whirl
    in between. Every critical speed Omega_c is a whirl frequency at spin Omega_c
    with the same classification, and makes D2(Omega_c, Omega_c) singular.
    Tolerances: 1e-9 relative for the whirl frequency (two eigen-solves, ~1e-13);
    sigma_min / sigma_max below 1e-10 (as for the isotropic model).
    """
    model = fe_model(friswell(kyy=1e6, kzz=0.8e6), elements_per_field=2)
    critical = classified_critical_speeds(model)
    assert np.all(np.diff(critical.speed) > 0)
    low = critical.speed < 1000.0
    soft, stiff = (
        classified_critical_speeds(fe_model(friswell(k=k), elements_per_field=2)).speed
        for k in (0.8e6, 1e6)
    )
    j = np.arange(low.sum())
    assert np.all(soft[j] <= critical.speed[j] * (1 + 1e-12))
    assert np.all(critical.speed[j] <= stiff[j] * (1 + 1e-12))
    assert soft[0] < critical.speed[0] < critical.speed[1] < stiff[1]
    np.testing.assert_array_equal(
        synchronous_critical_speeds(model, direction="backward"), critical.of("backward")
    )
    D = dynamic_matrix(model, critical.speed[low], critical.speed[low])
    sigma = np.linalg.svd(D, compute_uv=False)
    assert np.all(sigma[:, -1] / sigma[:, 0] < 1e-10)
    for speed, direction in zip(critical.speed[low], critical.direction[low], strict=True):
        whirl = whirl_eigenvalues(model, speed)
        i = np.argmin(np.abs(whirl.frequency / speed - 1.0))
        assert abs(whirl.frequency[i] / speed - 1.0) < 1e-9
        assert whirl.direction[i] == direction


def test_sylvester_count_of_the_doubled_matrix_counts_critical_speeds():
    """Negative eigenvalues of D2(Omega, Omega) (undamped, real symmetric supports)
    equal the number of synchronous critical speeds below Omega, of both directions.

    Verified numerically at 80 speeds from 1 to 1e5 rad/s on 5.9.2 and 5.9.4 (the
    statement's proof, congruence with I - Omega^2 diag(nu), needs K2 Hermitian
    positive definite). Exact integer equality; speeds within 1e-6 relative of a
    critical speed are skipped (the count is ambiguous there).
    """
    for bearing in (dict(kyy=1e6, kzz=0.8e6), dict(kyy=1e6, kzz=1e6, kyz=0.5e6, kzy=0.5e6)):
        model = fe_model(friswell(**bearing), elements_per_field=2)
        critical = classified_critical_speeds(model).speed
        for speed in np.geomspace(1.0, 1e5, 80):
            if np.min(np.abs(critical / speed - 1.0)) < 1e-6:
                continue
            expected = int(np.sum(critical < speed))
            assert count_critical_speeds_below(model, speed, direction="all") == expected
            D = dynamic_matrix(model, speed, speed)[0]
            assert int(np.sum(np.linalg.eigvalsh(D) < 0)) == expected
        with pytest.raises(RotorbeamError):
            count_critical_speeds_below(model, 100.0)  # one direction: coupled here
    iso = fe_model(friswell(k=1e6), elements_per_field=2)
    both = classified_critical_speeds(iso)
    assert count_critical_speeds_below(iso, 500.0, direction="all") == np.sum(both.speed < 500.0)
    skew = fe_model(friswell(kyy=1e6, kzz=1e6, kyz=1e5, kzy=-1e5), elements_per_field=2)
    with pytest.raises(RotorbeamError):
        count_critical_speeds_below(skew, 100.0)


def test_tabulated_supports_are_evaluated_at_each_spin():
    """A bearing tabulated against spin: at a table speed the FE model has exactly the
    constant bearing of that row (eigenvalues and responses equal to 1e-12 relative:
    the same matrices, the same arithmetic up to the summation order)."""
    speeds = (0.0, 200.0, 400.0, 600.0)
    kyy = (1e6, 1.1e6, 1.3e6, 1.6e6)
    kzz = (0.8e6, 0.85e6, 0.9e6, 1.0e6)
    tab = fe_model(friswell(kyy=kyy, kzz=kzz, speeds=speeds), elements_per_field=2)
    assert tab.tabulated
    for i in (1, 3):
        const = fe_model(friswell(kyy=kyy[i], kzz=kzz[i]), elements_per_field=2)
        a = whirl_eigenvalues(tab, speeds[i]).s[:8]
        b = whirl_eigenvalues(const, speeds[i]).s[:8]
        np.testing.assert_allclose(a, b, rtol=1e-12)
    spin = np.array([200.0, 600.0])
    unb = np.array([0, 0, 1e-5, 0])
    r_tab = unbalance_response(tab, unb, spin)
    for j, i in enumerate((1, 3)):
        const = fe_model(friswell(kyy=kyy[i], kzz=kzz[i]), elements_per_field=2)
        r = unbalance_response(const, unb, spin[j : j + 1])
        np.testing.assert_allclose(r_tab.W[j], r.W[0], rtol=1e-12)
        np.testing.assert_allclose(r_tab.W_backward[j], r.W_backward[0], rtol=1e-12)
    # The layout is the one the model was built from.
    assert tab.layout.n_stations == layout(friswell(k=1e6)).n_stations
