"""Torsional and axial natural frequencies of single shafts against independent references.

References: closed forms (uniform free-free ``n pi c / L``; a shaft with end inertias
and a clamped shaft with a tip inertia, whose characteristic determinants are written
here from the wave solution ``A cos kx + B sin kx`` and solved by ``brentq``), a linear
finite-element model with consistent mass (assembled and solved here by
``scipy.linalg.eigh``) for the convergence rate and the completeness of the root list,
and invariants (a split segment changes nothing).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from rotorbeam.io import load_model
from rotorbeam.model import Bearing, Disk, Material, Segment
from rotorbeam.torsion import Shaft, axial, network, torsional
from rotorbeam.torsion.count import sturm_count
from rotorbeam.torsion.field import dynamic_stiffness

from conftest import EXAMPLES

STEEL = Material(E=211e9, G=81.2e9, rho=7810.0)


def _roots(f, high: float, points: int = 40_001) -> list[float]:
    """Every sign change of ``f`` on a fine grid of (0, high], refined by brentq."""
    grid = np.linspace(high * 1e-9, high, points)
    values = np.array([f(w) for w in grid])
    change = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    return [brentq(f, grid[i], grid[i + 1], xtol=1e-300, rtol=1e-15) for i in change]


@pytest.mark.parametrize("kind", ["torsional", "axial"])
def test_uniform_free_free_is_n_pi_c_over_l(kind):
    # omega_n = n pi sqrt(G / rho) / L (E axially); the roots are narrowed to a few
    # ulps, so 1e-12 leaves room for the rounding of kL.
    shaft = Shaft(segments=[Segment(1.5, 0.05, STEEL)])
    result = (torsional if kind == "torsional" else axial)(shaft, count=8)
    modulus = STEEL.G if kind == "torsional" else STEEL.E
    exact = np.arange(1, 9) * math.pi * math.sqrt(modulus / STEEL.rho) / 1.5
    np.testing.assert_allclose(result.frequency, exact, rtol=1e-12)
    assert result.rigid_modes == 1
    assert result.root_count.complete
    # The shapes are cos(n pi x / L), largest |u| = 1, and the load s u'.
    x = result.x
    for n in range(1, 4):
        shape = np.cos(n * math.pi * x / 1.5)
        np.testing.assert_allclose(result.shape[n - 1], shape, atol=1e-12)
    section = shaft.segments[0].polar_inertia if kind == "torsional" else shaft.segments[0].area
    load = -modulus * section * (math.pi / 1.5) * np.sin(math.pi * x / 1.5)
    np.testing.assert_allclose(result.load[0], load, atol=1e-12 * np.abs(load).max())
    np.testing.assert_allclose(result.rigid_shape, 1.0, atol=1e-12)


def test_a_split_segment_changes_nothing():
    # Three pieces of one uniform shaft: the same roots to round-off (a few ulps).
    whole = Shaft(segments=[Segment(1.5, 0.05, STEEL)], disks=[Disk(1.5, 3.0, 0.0, 0.02)])
    pieces = Shaft(
        segments=[
            Segment(0.4, 0.05, STEEL),
            Segment(0.75, 0.05, STEEL),
            Segment(0.35, 0.05, STEEL),
        ],
        disks=[Disk(1.5, 3.0, 0.0, 0.02)],
    )
    for run in (torsional, axial):
        np.testing.assert_allclose(run(pieces, 6).frequency, run(whole, 6).frequency, rtol=1e-13)


def test_clamped_shaft_with_tip_inertia_against_its_transcendental_equation():
    # Clamped at 0 (kt = inf), disk J at L: u = B sin kx, G J k cos kL = omega^2 J sin kL.
    inertia = 0.3
    shaft = Shaft(
        segments=[Segment(1.5, 0.05, STEEL)],
        disks=[Disk(1.5, 10.0, 0.0, inertia)],
        bearings=[Bearing(0.0, kt=math.inf)],
    )
    result = torsional(shaft, count=5)
    section = shaft.segments[0].polar_inertia
    gj, wave = STEEL.G * section, math.sqrt(STEEL.G / STEEL.rho)

    def f(w):
        k = w / wave
        return gj * k * math.cos(k * 1.5) - w * w * inertia * math.sin(k * 1.5)

    reference = _roots(f, 1.05 * result.frequency[-1])
    assert result.rigid_modes == 0
    # brentq to 1e-15 relative and roots to ulps: 1e-12.
    np.testing.assert_allclose(result.frequency, reference[:5], rtol=1e-12)
    # The mode shape is sin(k x) scaled to a largest |u| of 1.
    k = result.frequency[0] / wave
    shape = np.sin(k * result.x)
    np.testing.assert_allclose(result.shape[0], shape / shape.max(), atol=1e-11)


def _end_inertias_equation(gj: float, wave: float, length: float, j1: float, j2: float):
    """det of the free shaft with end disks: G J u'(0) = -w^2 J1 u(0), G J u'(L) = w^2 J2 u(L)."""

    def f(w):
        k = w / wave
        s, c = math.sin(k * length), math.cos(k * length)
        return w * w * j1 * (-w * w * j2 * s + gj * k * c) - gj * k * (-w * w * j2 * c - gj * k * s)

    return f


def test_long_hollow_shaft_with_end_inertias_and_no_bearings():
    # 400 m of hollow steel tube (a drill string) in 40 pieces, with inertias at both ends.
    tube = [Segment(10.0, 0.127, STEEL, inner_diameter=0.108) for _ in range(40)]
    j1, j2 = 25.0, 4.0
    shaft = Shaft(segments=tube, disks=[Disk(0.0, 500.0, 0.0, j1), Disk(400.0, 80.0, 0.0, j2)])
    result = torsional(shaft, count=10)
    gj, wave = STEEL.G * tube[0].polar_inertia, math.sqrt(STEEL.G / STEEL.rho)
    reference = _roots(_end_inertias_equation(gj, wave, 400.0, j1, j2), 1.02 * result.frequency[-1])
    # The determinant vanishes at omega = 0 too (the rigid mode): brentq starts above it.
    assert result.rigid_modes == 1
    # 40 segments multiply the rounding of kL: 1e-11.
    np.testing.assert_allclose(result.frequency, reference[:10], rtol=1e-11)
    assert len([r for r in reference if r < result.frequency[-1] * 1.0000001]) == 10


def _transfer_roots(shaft: Shaft, high: float, kind: str = "torsional") -> list[float]:
    """The free-free roots of a stepped shaft with point inertias: the test's own 2x2
    transfer matrix (angle, torque) from end to end, its torque at the far end = 0."""
    stations = sorted({0.0, shaft.length, *[d.x for d in shaft.disks]})
    ends = np.cumsum([0.0] + [s.length for s in shaft.segments])
    torsion = kind == "torsional"

    def inertia(x):
        return sum(d.Jp if torsion else d.mass for d in shaft.disks if abs(d.x - x) < 1e-12)

    def f(w):
        theta, torque = 1.0, 0.0
        for left, right in zip(stations[:-1], stations[1:], strict=True):
            torque -= w * w * inertia(left) * theta
            segment = shaft.segments[int(np.searchsorted(ends, 0.5 * (left + right))) - 1]
            modulus = segment.material.G if torsion else segment.material.E
            section = segment.polar_inertia if torsion else segment.area
            s = modulus * section
            k = w * math.sqrt(segment.material.rho / modulus)
            length = right - left
            c, sn = math.cos(k * length), math.sin(k * length)
            theta, torque = c * theta + sn / (s * k) * torque, -s * k * sn * theta + c * torque
        return torque - w * w * inertia(shaft.length) * theta

    return _roots(f, high)


def test_friswell_5_9_1_free_free_in_torsion_and_axially():
    path = EXAMPLES / "friswell_5_9_1.toml"
    shaft = Shaft.from_rotor(load_model(path))
    for kind, run in (("torsional", torsional), ("axial", axial)):
        result = run(path, count=6)
        reference = _transfer_roots(shaft, 1.02 * result.frequency[-1], kind)
        # brentq on the test's transfer matrix to 1e-15, roots to ulps: 1e-12.
        np.testing.assert_allclose(result.frequency, reference[:6], rtol=1e-12)
        assert result.rigid_modes == 1 and result.root_count.complete


def _fe_frequencies(shaft: Shaft, elements_per_metre: float, top: int = 12) -> np.ndarray:
    """Linear torsional finite elements with consistent mass, element ends at every segment
    end, disk and support (kt); the lowest ``top`` frequencies, ascending."""
    breaks = sorted(
        {*shaft.segment_ends, *[d.x for d in shaft.disks], *[b.x for b in shaft.bearings]}
    )
    ends = np.asarray(shaft.segment_ends)
    nodes, properties = [0.0], []
    for left, right in zip(breaks[:-1], breaks[1:], strict=True):
        segment = shaft.segments[int(np.searchsorted(ends, 0.5 * (left + right))) - 1]
        count = max(1, int(math.ceil((right - left) * elements_per_metre)))
        h = (right - left) / count
        gj = segment.material.G * segment.polar_inertia
        rj = segment.material.rho * segment.polar_inertia
        for i in range(count):
            nodes.append(left + (i + 1) * h)
            properties.append((gj, rj, h))
    nodes = np.array(nodes)
    stiffness, mass = np.zeros((nodes.size, nodes.size)), np.zeros((nodes.size, nodes.size))
    for i, (gj, rj, h) in enumerate(properties):
        stiffness[i : i + 2, i : i + 2] += gj / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
        mass[i : i + 2, i : i + 2] += rj * h / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    for disk in shaft.disks:
        j = int(np.argmin(np.abs(nodes - disk.x)))
        mass[j, j] += disk.Jp
    for bearing in shaft.bearings:
        j = int(np.argmin(np.abs(nodes - bearing.x)))
        stiffness[j, j] += bearing.kt
    top = min(top, nodes.size - 1)
    eigenvalues = scipy.linalg.eigh(stiffness, mass, eigvals_only=True, subset_by_index=[0, top])
    return np.sqrt(np.abs(eigenvalues))


def test_finite_elements_converge_at_their_rate_and_find_the_same_roots():
    # Friswell's shaft (disks at 0.5 m and 1.0 m): linear elements with consistent mass
    # converge as h^2 in frequency, from above.
    shaft = Shaft.from_rotor(load_model(EXAMPLES / "friswell_5_9_1.toml"))
    exact = torsional(shaft, count=4).frequency
    sizes, errors = [], []
    for per_metre in (4, 8, 16, 32, 64):
        fe = _fe_frequencies(shaft, per_metre)[1:5]  # the first is the rigid mode
        assert np.all(fe > exact)  # consistent mass: upper bounds
        sizes.append(1.0 / per_metre)
        errors.append(abs(fe[1] / exact[1] - 1.0))
    slope = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    assert abs(slope - 2.0) < 0.05, slope
    fine = _fe_frequencies(shaft, 400)[1:5]
    np.testing.assert_allclose(fine, exact, rtol=1e-4)


@pytest.mark.parametrize("seed", range(6))
def test_no_root_is_missed_on_random_shafts(seed):
    # Random stepped shafts with disks and torsional supports; the FE eigenvalues below a
    # bound halfway between two exact roots are counted (a fine mesh: each FE root within
    # 1e-4 of its exact one, far less than the gaps) and must equal the exact count.
    rng = np.random.default_rng(seed)
    segments = [
        Segment(float(rng.uniform(0.1, 0.6)), float(rng.uniform(0.03, 0.12)), STEEL)
        for _ in range(rng.integers(2, 6))
    ]
    length = sum(s.length for s in segments)
    disks = [
        Disk(float(rng.uniform(0, length)), 1.0, 0.0, float(rng.uniform(1e-4, 0.5)))
        for _ in range(rng.integers(0, 4))
    ]
    bearings = (
        [Bearing(float(rng.uniform(0, length)), kt=float(rng.uniform(1e4, 1e6)))]
        if seed % 2
        else []
    )
    shaft = Shaft(segments=segments, disks=disks, bearings=bearings)
    result = torsional(shaft, count=8)
    net = network([shaft], kind="torsional")
    exact = np.concatenate([[0.0] * result.rigid_modes, result.frequency])
    gaps = np.diff(exact)
    if np.min(gaps) < 1e-3 * exact[-1]:
        pytest.skip("two roots too close for the FE comparison")
    bound = 0.5 * (exact[-1] + exact[-2])
    fe = _fe_frequencies(shaft, 500)
    assert int(np.sum(fe < bound)) == exact.size - 1 == int(sturm_count(net, np.array([bound]))[0])
    np.testing.assert_allclose(fe[result.rigid_modes : exact.size], result.frequency, rtol=1e-4)


def test_the_count_against_the_eigenvalues_of_the_assembled_dynamic_stiffness():
    # Wittrick-Williams written here with numpy: J0 (clamped segments) + the negative
    # eigenvalues of the assembled 2x2 segment stiffnesses, at frequencies away from poles.
    shaft = Shaft(
        segments=[Segment(0.3, 0.06, STEEL), Segment(0.5, 0.04, STEEL), Segment(0.2, 0.08, STEEL)],
        disks=[Disk(0.3, 1.0, 0.0, 0.05), Disk(1.0, 1.0, 0.0, 0.02)],
        bearings=[Bearing(0.8, kt=3e5)],
    )
    net = network([shaft], kind="torsional")
    omega = np.linspace(10.0, 60_000.0, 301)
    stiffness = dynamic_stiffness(omega, net.rigidity, net.line_inertia, net.length)
    count = []
    for f, w in enumerate(omega):
        matrix = np.zeros((net.n_nodes, net.n_nodes))
        for e in range(net.n_members):
            index = [net.a[e], net.b[e]]
            matrix[np.ix_(index, index)] += stiffness[f, e]
        matrix += np.diag(net.ground_stiffness - w * w * net.inertia)
        kl = w * np.sqrt(net.line_inertia / net.rigidity) * net.length
        j0 = int(np.sum(np.maximum(np.ceil(kl / np.pi) - 1, 0)))
        count.append(j0 + int(np.sum(np.linalg.eigvalsh(matrix) < 0)))
    np.testing.assert_array_equal(sturm_count(net, omega), count)


@pytest.mark.parametrize("kind", ["torsional", "axial"])
def test_a_spring_support_and_a_tip_inertia_against_their_determinant(kind):
    # u = A cos kx + B sin kx; at 0 the support: s u'(0) = k u(0); at L the disk:
    # s u'(L) = omega^2 I u(L). The 2x2 determinant in (A, B) is entire: brentq on it.
    torsion = kind == "torsional"
    support = 4e4 if torsion else 4e7
    inertia = 0.3 if torsion else 30.0
    bearing = Bearing(0.0, kt=support) if torsion else Bearing(0.0, kx=support)
    disk = Disk(1.5, inertia, 0.0, inertia) if torsion else Disk(1.5, inertia, 0.0, 0.0)
    shaft = Shaft(segments=[Segment(1.5, 0.05, STEEL)], disks=[disk], bearings=[bearing])
    result = (torsional if torsion else axial)(shaft, count=5)
    modulus = STEEL.G if torsion else STEEL.E
    s = modulus * (shaft.segments[0].polar_inertia if torsion else shaft.segments[0].area)
    wave = math.sqrt(modulus / STEEL.rho)

    def f(w):
        k = w / wave
        sn, cs = math.sin(1.5 * k), math.cos(1.5 * k)
        return support * (s * k * cs - w * w * inertia * sn) - s * k * (
            s * k * sn + w * w * inertia * cs
        )

    reference = _roots(f, 1.05 * result.frequency[-1])
    assert result.rigid_modes == 0
    np.testing.assert_allclose(result.frequency, reference[:5], rtol=1e-12)
