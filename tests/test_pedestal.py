"""Bearings on pedestals (docs/theory.md section 13), against a reference built here.

The reference is a finite-element model in real coordinates ``[y; z]`` written in
this file: the shaft's stiffness, mass and gyroscopic matrices of the existing
finite-element package for the rotor *without* pedestals (checked on its own in
tests/fem), the bearings and the pedestals' masses, springs and dampers added here by
hand as two more unknowns (``y``, ``z``) per pedestal, solved as a first-order
generalized eigenproblem (roots) or a linear system (unbalance response). None of
the code under test (``rotorbeam.pedestal``, the pedestal terms of the supports, the
solvers' clearing factor, the finite-element pedestal unknowns) enters it.

The rotor is Friswell et al.'s example 5.9.1 (a 1.5 m, 50 mm shaft with two disks on
1 MN/m bearings) with each bearing on a 30 kg pedestal.
"""

from __future__ import annotations

import dataclasses
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from rotorbeam.analysis.campbell import campbell
from rotorbeam.analysis.characteristic import characteristic
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.frf import frf
from rotorbeam.analysis.pedestals import pedestal_response
from rotorbeam.analysis.response import unbalance_response
from rotorbeam.analysis.static_line import static_line
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.fem import fe_model
from rotorbeam.io import dump_model, load_model, parse_model
from rotorbeam.model import Bearing
from rotorbeam.pedestal import Pedestal

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RPM = np.pi / 30.0


@pytest.fixture(scope="module")
def friswell():
    return load_model(EXAMPLES / "friswell_5_9_1.toml")


def on_pedestals(rotor, pedestal):
    return dataclasses.replace(
        rotor, bearings=tuple(b.with_pedestal(pedestal) for b in rotor.bearings)
    )


def _bearing_matrices(b):
    if b.k is not None:
        return b.k * np.eye(2), b.c * np.eye(2)
    k = np.array([[b.kyy, b.kyz], [b.kzy, b.kzz]])
    c = np.array([[b.cyy, b.cyz], [b.czy, b.czz]])
    return k, c


def reference_matrices(rotor, pedestal, spin, elements):
    """``K, C, M`` of the real-coordinate model and the DOF indices of each bearing's
    shaft ``W`` (``[y, z]``) and pedestal (``[y, z]``); ``pedestal`` None: on ground."""
    model = fe_model(rotor, elements_per_field=elements)  # rotor on ground bearings
    K, M, G = (np.asarray(a) for a in (model.K, model.M, model.Gp))
    n = K.shape[0]
    count = len(rotor.bearings) if pedestal is not None else 0
    size = 2 * n + 2 * count
    KK, CC, MM = (np.zeros((size, size)) for _ in range(3))
    KK[:n, :n] = KK[n : 2 * n, n : 2 * n] = K
    MM[:n, :n] = MM[n : 2 * n, n : 2 * n] = M
    # M w'' - j Omega Gp w' + K w = 0 with w = y + j z (psi likewise) in real form.
    CC[:n, n : 2 * n] = spin * G
    CC[n : 2 * n, :n] = -spin * G
    places = []
    for i, (station, _, b) in enumerate(model.layout.supports):
        d = int(model.w_dof[model.station_node[station]])
        shaft = [d, n + d]
        kb, cb = _bearing_matrices(b)
        if pedestal is None:
            KK[np.ix_(shaft, shaft)] += kb
            CC[np.ix_(shaft, shaft)] += cb
            places.append((shaft, None))
            continue
        ped = [2 * n + 2 * i, 2 * n + 2 * i + 1]
        for matrix, X in ((KK, kb), (CC, cb)):
            matrix[np.ix_(shaft, shaft)] += X
            matrix[np.ix_(ped, ped)] += X
            matrix[np.ix_(shaft, ped)] -= X
            matrix[np.ix_(ped, shaft)] -= X
        KK[np.ix_(ped, ped)] += np.array(
            [[pedestal.kyy, pedestal.kyz], [pedestal.kzy, pedestal.kzz]]
        )
        CC[np.ix_(ped, ped)] += np.array(
            [[pedestal.cyy, pedestal.cyz], [pedestal.czy, pedestal.czz]]
        )
        MM[ped[0], ped[0]] += pedestal.masses[0]
        MM[ped[1], ped[1]] += pedestal.masses[1]
        places.append((shaft, ped))
    return KK, CC, MM, model, places


def reference_roots(rotor, pedestal, spin, elements):
    """The reference's whirl roots ``omega = -j s`` with ``Re omega > 0``, ascending."""
    KK, CC, MM, _, _ = reference_matrices(rotor, pedestal, spin, elements)
    size = KK.shape[0]
    zero, eye = np.zeros((size, size)), np.eye(size)
    s = scipy.linalg.eigvals(
        np.block([[zero, eye], [-KK, -CC]]), np.block([[eye, zero], [zero, MM]])
    )
    s = s[np.isfinite(s) & (s.imag > 1e-9 * np.abs(s))]
    omega = -1j * s
    return omega[np.argsort(omega.real)]


def exact_roots(whirl):
    """Every root the search reported, each mode once with ``Re omega > 0``, ascending."""
    parts = [
        whirl.forward.eigenvalue,
        -np.conj(whirl.backward.eigenvalue),
        whirl.mixed.eigenvalue,
        whirl.planar.eigenvalue,
    ]
    roots = np.concatenate(parts)
    return roots[np.argsort(roots.real)]


# The pedestal of the issue (anisotropic: a horizontal and a vertical mode per
# pedestal), without and with damping, and an isotropic one (the 4-unknown path).
PEDESTALS = {
    "anisotropic": Pedestal(mass=30.0, kyy=5e6, kzz=2e6),
    "anisotropic damped": Pedestal(mass=30.0, kyy=5e6, kzz=2e6, cyy=1000.0, czz=1000.0),
    "isotropic damped": Pedestal(mass=30.0, kyy=5e6, kzz=5e6, cyy=1000.0, czz=1000.0),
    # Cross terms (symmetric stiffness, skew damping) and two masses.
    "cross-coupled": Pedestal(
        mass=(30.0, 40.0),
        kyy=5e6,
        kyz=1e6,
        kzy=1e6,
        kzz=2e6,
        cyy=800.0,
        cyz=200.0,
        czy=-200.0,
        czz=1200.0,
    ),  # fmt: skip
}


@pytest.mark.parametrize("name", list(PEDESTALS))
@pytest.mark.parametrize("rpm", [0.0, 4000.0])
def test_whirl_roots_match_the_finite_element_reference(friswell, name, rpm):
    pedestal = PEDESTALS[name]
    rotor = on_pedestals(friswell, pedestal)
    spin = rpm * RPM
    whirl = whirl_frequencies(rotor, spin, count=6)
    found = exact_roots(whirl)
    fine = reference_roots(friswell, pedestal, spin, 20)
    coarse = reference_roots(friswell, pedestal, spin, 10)
    # Every reference root below the sixth lowest the search reports (the first six
    # of each direction ask at least that many), the pedestals' own modes among them.
    limit = fine[5].real * (1 + 1e-6)
    wanted = fine[fine.real <= limit]
    assert wanted.size >= 6
    below = found[found.real <= limit * 1.001]
    assert below.size == wanted.size  # found once each, none missing
    # Tolerance: the reference's mesh error. The Timoshenko element converges like
    # h^2 (tests/fem), so the 20-element error is about a third of its difference
    # from 10 elements; twice that difference bounds it, and 1e-9 relative covers the
    # roots' own convergence (1e-13) and the reference eigensolver's round-off.
    # Taken relative and as the largest over the roots compared: in real coordinates
    # an isotropic rotor's roots are double (its y and z planes), which the reference's
    # eigensolver splits by up to 3e-7 (relative) when damped, more than some roots'
    # own mesh change.
    relative = np.max(np.abs(fine[: wanted.size] - coarse[: wanted.size]) / np.abs(wanted))
    mesh = relative * np.abs(wanted)
    error = np.abs(below - wanted)
    assert np.all(error <= 2.0 * mesh + 1e-9 * np.abs(wanted)), (below, wanted, mesh)
    # The log decrements, to the same tolerance carried over (2 pi dIm / Re).
    delta_found = 2 * np.pi * below.imag / below.real
    delta_wanted = 2 * np.pi * wanted.imag / wanted.real
    bound = 2 * np.pi * (2.0 * mesh + 1e-9 * np.abs(wanted)) / wanted.real * 2
    assert np.all(np.abs(delta_found - delta_wanted) <= bound + 1e-12)
    # The argument principle counted as many roots as were found (none missing).
    assert whirl.root_count.found == whirl.root_count.expected


def test_pedestal_modes_are_counted(friswell):
    """The pedestals add their own modes: with them the reference has more roots in
    the range than on ground, and the search finds the one with pedestals."""
    pedestal = PEDESTALS["anisotropic"]
    spin = 0.0
    with_pedestals = reference_roots(friswell, pedestal, spin, 20)
    on_ground = reference_roots(friswell, None, spin, 20)
    limit = with_pedestals[9].real * (1 + 1e-6)
    extra = np.sum(with_pedestals.real <= limit) - np.sum(on_ground.real <= limit)
    assert extra >= 2  # the horizontal and vertical pedestal modes at least
    found = exact_roots(whirl_frequencies(on_pedestals(friswell, pedestal), spin, count=10))
    assert np.sum(found.real <= limit * 1.001) == np.sum(with_pedestals.real <= limit)


def test_unbalance_response_of_shaft_and_pedestal(friswell):
    pedestal = PEDESTALS["anisotropic damped"]
    rotor = on_pedestals(friswell, pedestal)
    speeds = np.array([300.0, 700.0, 2000.0, 4000.0]) * RPM
    result = pedestal_response(rotor, speeds)
    shaft = unbalance_response(rotor, speeds, at=[0.5, 1.0])
    for elements, out in ((10, []), (20, [])):
        for spin in speeds:
            KK, CC, MM, model, places = reference_matrices(friswell, pedestal, spin, elements)
            n = model.n_dof
            force = np.zeros(KK.shape[0], dtype=complex)
            lay = model.layout
            for station in range(lay.n_stations):
                d = model.w_dof[model.station_node[station]]
                if d >= 0 and lay.unbalance[station] != 0:
                    force[d] += lay.unbalance[station] * spin**2  # y: U Omega^2
                    force[n + d] += -1j * lay.unbalance[station] * spin**2  # z
            q = np.linalg.solve(KK + 1j * spin * CC - spin**2 * MM, force)
            disks = [model.w_dof[np.argmin(np.abs(model.x - x))] for x in (0.5, 1.0)]
            out.append(
                [q[p[0]] for _, p in places]
                + [q[p[1]] for _, p in places]
                + [q[d] for d in disks]
                + [q[n + d] for d in disks]
            )
        if elements == 10:
            coarse = np.array(out)
        else:
            fine = np.array(out)
    exact = np.concatenate(
        [
            result.y,
            result.z,
            shaft.W + shaft.W_backward,
            -1j * (shaft.W - shaft.W_backward),
        ],
        axis=1,
    )
    # Tolerance: twice the reference's change from 10 to 20 elements (h^2, as above),
    # and 1e-9 of the largest amplitude for round-off.
    scale = np.abs(fine).max(axis=1, keepdims=True)
    assert np.all(np.abs(exact - fine) <= 2 * np.abs(fine - coarse) + 1e-9 * scale)


def test_a_rigid_pedestal_gives_the_rotor_on_ground(friswell):
    """A pedestal of 1e15 N/m changes the bearing's 1 MN/m by 1e-9 (in series) and puts
    its own mode at 6e6 rad/s: the roots are those on ground to 1e-8."""
    stiff = Pedestal(mass=30.0, kyy=1e15, kzz=1e15)
    for spin in (0.0, 4000 * RPM):
        ground = whirl_frequencies(friswell, spin, count=4)
        raised = whirl_frequencies(on_pedestals(friswell, stiff), spin, count=4)
        for a, b in ((ground.forward, raised.forward), (ground.backward, raised.backward)):
            assert np.allclose(a.eigenvalue, b.eigenvalue, rtol=1e-8, atol=0)


def test_a_massless_pedestal_is_a_spring_in_series(friswell):
    """``k_b k_p / (k_b + k_p)``: the same roots and response as one bearing of that
    stiffness (the same exact solver; the two paths differ in the support term and
    the clearing factor, a constant here)."""
    kp = 4e6
    series = 1e6 * kp / (1e6 + kp)
    massless = on_pedestals(friswell, Pedestal(mass=0.0, kyy=kp, kzz=kp))
    spring = dataclasses.replace(
        friswell, bearings=tuple(Bearing(b.x, k=series) for b in friswell.bearings)
    )
    for spin in (0.0, 3000 * RPM):
        a = whirl_frequencies(massless, spin, count=4)
        b = whirl_frequencies(spring, spin, count=4)
        # Round-off: both converge to 1e-13; 1e-11 leaves room for the series' rounding.
        assert np.allclose(a.forward.eigenvalue, b.forward.eigenvalue, rtol=1e-11, atol=0)
        assert np.allclose(a.backward.eigenvalue, b.backward.eigenvalue, rtol=1e-11, atol=0)
    speeds = np.linspace(100.0, 600.0, 7)
    ra, rb = unbalance_response(massless, speeds), unbalance_response(spring, speeds)
    assert np.allclose(ra.W, rb.W, rtol=1e-9, atol=1e-9 * np.abs(rb.W).max())
    # Delta itself: the massless pedestal's is the spring's times (k_b + k_p)^2 (one
    # clearing factor per bearing), a constant: the phase agrees, the log by 2 ln(5e6).
    w = np.array([50.0, 120.0 + 3j, 400.0 - 2j])
    da, db = characteristic(massless, w, 100.0), characteristic(spring, w, 100.0)
    assert np.allclose(da.log_si - db.log_si, 2 * np.log(1e6 + kp), rtol=0, atol=1e-9)


def test_an_anisotropic_pedestal_splits_into_its_two_planes(friswell):
    """At zero spin, without cross-coupling, the y and z planes decouple: the roots of
    a pedestal (m_y, k_yy, c_yy; m_z, k_zz, c_zz) are those of the two isotropic
    pedestals (m_y, k_yy, c_yy) and (m_z, k_zz, c_zz), each plane once (the doubled
    path against the 4-unknown path)."""
    both = Pedestal(mass=(30.0, 45.0), kyy=5e6, kzz=2e6, cyy=1000.0, czz=3000.0)
    y = Pedestal(mass=30.0, kyy=5e6, kzz=5e6, cyy=1000.0, czz=1000.0)
    z = Pedestal(mass=45.0, kyy=2e6, kzz=2e6, cyy=3000.0, czz=3000.0)
    split = exact_roots(whirl_frequencies(on_pedestals(friswell, both), 0.0, count=6))
    planes = np.concatenate(
        [
            whirl_frequencies(on_pedestals(friswell, p), 0.0, count=6).forward.eigenvalue
            for p in (y, z)
        ]
    )
    planes = planes[np.argsort(planes.real)][:6]
    # Both converge to 1e-13 on their own paths; 1e-10 leaves room for the doubled
    # determinant's conditioning.
    assert np.allclose(split[:6], planes, rtol=1e-10, atol=0)


def test_undamped_critical_speeds_match_the_reference(friswell):
    """Synchronous ``omega = Omega`` undamped: ``K q = Omega^2 (M - j G) q`` in real
    coordinates (Hermitian), the reference's eigenvalues."""
    pedestal = PEDESTALS["anisotropic"]
    rotor = on_pedestals(friswell, pedestal)
    with warnings.catch_warnings():
        # (an anisotropic rotor's critical speeds are planar or mixed modes: warned)
        warnings.simplefilter("ignore", RotorbeamWarning)
        result = critical_speeds(rotor, count=6, method="undamped")
    # Every critical speed of either direction below the lower of the two highest.
    limit = min(result.forward[-1], result.backward[-1]) * (1 + 1e-9)
    found = np.sort(np.concatenate([result.forward, result.backward]))
    found = found[found <= limit]
    speeds = {}
    for elements in (10, 20):
        KK, _, MM, model, _ = reference_matrices(friswell, pedestal, 1.0, elements)
        _, CC, _, _, _ = reference_matrices(friswell, pedestal, 1.0, elements)
        # At spin 1 rad/s CC holds G alone (no damping here): D(Omega, Omega) =
        # K - Omega^2 (M - j G).
        pencil = MM - 1j * CC
        nu = scipy.linalg.eigvalsh(pencil, KK)
        speeds[elements] = np.sort(1.0 / np.sqrt(nu[nu > 1e-14 * nu.max()]))
    wanted = speeds[20][speeds[20] <= limit * (1 + 1e-5)]
    assert found.size == wanted.size >= 6  # none missing, none twice
    mesh = np.abs(wanted - speeds[10][: found.size])
    assert np.all(np.abs(found - wanted) <= 2 * mesh + 1e-9 * wanted), (found, wanted)


def test_the_model_file_reads_pedestals_with_units():
    data = tomllib.loads((EXAMPLES / "friswell_5_9_1.toml").read_text())
    data["bearings"][0]["pedestal"] = {
        "mass": "30 kg",
        "kyy": "5 MN/m",
        "kzz": 2e6,
        "cyy": "1 kN s/m",
    }
    data["bearings"][1]["pedestal"] = {"mass": [30.0, 40.0], "kyy": 5e6, "kzz": 2e6}
    rotor = parse_model(data)
    first, second = (b.pedestal for b in rotor.bearings)
    assert first == Pedestal(mass=30.0, kyy=5e6, kzz=2e6, cyy=1000.0)
    assert second.masses == (30.0, 40.0)
    again = parse_model(tomllib.loads(dump_model(rotor)))
    assert again.bearings == rotor.bearings


@pytest.mark.parametrize(
    ("entry", "path"),
    [
        ({"mass": 0.0, "kyy": 0.0, "kzz": 0.0}, "pedestal"),
        ({"kyy": 5e6}, "pedestal"),
        ({"mass": -1.0, "kyy": 5e6, "kzz": 5e6}, "mass"),
        ({"mass": [30.0, 0.0], "kyy": 5e6, "kzz": 5e6}, "mass"),
        ({"mass": 30.0, "kyy": -5e6}, "kyy"),
        ({"mass": 30.0, "kxx": 5e6}, None),
    ],
)
def test_bad_pedestals_are_refused_by_name(entry, path):
    with pytest.raises((RotorbeamError, TypeError)) as caught:
        Bearing(0.0, k=1e6, pedestal=entry)
    if path is not None:
        assert isinstance(caught.value, RotorbeamError)
        assert caught.value.path == f"pedestal.{path}" or caught.value.path == path


def test_zero_mass_and_zero_stiffness_are_refused_in_the_file(friswell):
    data = tomllib.loads((EXAMPLES / "friswell_5_9_1.toml").read_text())
    data["bearings"][1]["pedestal"] = {"mass": 0.0, "cyy": 10.0}
    with pytest.raises(
        RotorbeamError, match=r"bearings\[2\]\.pedestal.*zero mass and zero stiffness"
    ):
        parse_model(data)


def test_chain_solver_and_rigid_bearings_refuse_pedestals(friswell):
    rotor = on_pedestals(friswell, PEDESTALS["anisotropic"])
    with pytest.raises(RotorbeamError, match="pedestals"):
        characteristic(
            on_pedestals(friswell, Pedestal(mass=30.0, kyy=5e6, kzz=5e6)),
            [100.0],
            0.0,
            solver="chain",
        )
    with pytest.raises(RotorbeamError, match="rigid bearing on a pedestal"):
        Bearing(0.0, k=float("inf"), pedestal=Pedestal(mass=30.0, kyy=5e6, kzz=5e6))
    with pytest.raises(RotorbeamError, match="massless pedestal under a bearing with damping"):
        Bearing(0.0, k=1e6, c=100.0, pedestal=Pedestal(kyy=5e6, kzz=5e6))
    assert rotor.bearings[0].pedestal is not None


def test_campbell_diagram_follows_the_reference(friswell):
    """The Campbell diagram's branches at 0, 2000 and 4000 rpm: each root the diagram
    follows is a root of the reference there (mesh error as above)."""
    pedestal = PEDESTALS["anisotropic damped"]
    rotor = on_pedestals(friswell, pedestal)
    speeds = np.array([0.0, 2000.0, 4000.0]) * RPM
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)  # mixed or planar modes
        diagram = campbell(rotor, speeds, count=3)
    for row, spin in enumerate(speeds):
        fine = reference_roots(friswell, pedestal, spin, 20)
        coarse = reference_roots(friswell, pedestal, spin, 10)
        relative = np.max(np.abs(fine[:12] - coarse[:12]) / np.abs(fine[:12]))
        roots = diagram.eigenvalue[row]
        roots = roots[np.isfinite(roots)]
        roots = np.where(roots.real < 0, -np.conj(roots), roots)  # each mode once
        assert roots.size >= 6
        for root in roots:
            nearest = fine[np.argmin(np.abs(fine - root))]
            assert abs(root - nearest) <= (2 * relative + 1e-9) * abs(nearest), (spin, root)


@pytest.mark.parametrize("name", ["isotropic damped", "anisotropic damped"])
def test_damped_critical_speeds_are_roots_of_the_reference(friswell, name):
    """A damped critical speed ``Omega_c`` with log decrement ``delta`` is a whirl root
    ``omega = Omega_c + j eta``, ``eta = delta Omega_c / (2 pi)``, at spin ``Omega_c``:
    the reference must have that root there (mesh error as above)."""
    pedestal = PEDESTALS[name]
    rotor = on_pedestals(friswell, pedestal)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)  # planar or mixed modes
        result = critical_speeds(rotor, count=3, method="damped")
    checked = 0
    for speeds, decs in (
        (result.forward, result.forward_log_dec),
        (result.backward, result.backward_log_dec),
    ):
        for speed, dec in zip(speeds, decs, strict=True):
            root = speed + 1j * dec * speed / (2 * np.pi)
            fine = reference_roots(friswell, pedestal, speed, 20)
            coarse = reference_roots(friswell, pedestal, speed, 10)
            relative = np.max(np.abs(fine[:10] - coarse[:10]) / np.abs(fine[:10]))
            nearest = fine[np.argmin(np.abs(fine - root))]
            assert abs(nearest - root) <= (2 * relative + 1e-9) * abs(root), (speed, dec)
            checked += 1
    assert checked >= 4


def test_the_static_line_sees_the_pedestal_springs_in_series(friswell):
    """Under gravity a pedestal carries the bearing's load through its own springs: the
    static line on pedestals is that on bearings of ``k_b k_p / (k_b + k_p)`` (the mass
    adds no static stiffness), the deflections at the bearings to round-off."""
    kp = 4e6
    on_pedestal = static_line(on_pedestals(friswell, Pedestal(mass=30.0, kyy=kp, kzz=kp)))
    series = 1e6 * kp / (1e6 + kp)
    spring = static_line(
        dataclasses.replace(
            friswell, bearings=tuple(Bearing(b.x, k=series) for b in friswell.bearings)
        )
    )
    scale = np.abs(spring.deflection).max()
    assert np.allclose(on_pedestal.deflection, spring.deflection, rtol=0, atol=1e-12 * scale)
    assert np.allclose(on_pedestal.reaction, spring.reaction, rtol=1e-12)


def test_frequency_response_matches_the_reference(friswell):
    """The receptance at the second disk for forces in ``y`` and ``z`` there, at 3000
    rpm, against the reference's ``(K + j omega C - omega^2 M)^-1`` (mesh error as
    above: twice the change from 10 to 20 elements, and 1e-9 of the largest)."""
    pedestal = PEDESTALS["cross-coupled"]
    rotor = on_pedestals(friswell, pedestal)
    spin = 3000 * RPM
    omega = np.array([60.0, 150.0, 320.0, 700.0])
    result = frf(
        rotor, speed=spin, inputs=[(1.0, "y"), (1.0, "z")], outputs=[1.0], frequencies=omega
    )
    found = result.receptance[:, 0]  # (F, 2 outputs y z, 2 inputs)
    refs = []
    for elements in (10, 20):
        KK, CC, MM, model, _ = reference_matrices(friswell, pedestal, spin, elements)
        n = model.n_dof
        d = model.w_dof[np.argmin(np.abs(model.x - 1.0))]
        H = np.empty((omega.size, 2, 2), dtype=complex)
        for i, w in enumerate(omega):
            inv = np.linalg.inv(KK + 1j * w * CC - w**2 * MM)
            H[i] = inv[np.ix_([d, n + d], [d, n + d])]
        refs.append(H)
    coarse, fine = refs
    scale = np.abs(fine).max()
    assert np.all(np.abs(found - fine) <= 2 * np.abs(fine - coarse) + 1e-9 * scale)
