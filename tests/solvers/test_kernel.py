"""The fused Delta kernel against the general assembled solver, which the rest of the
suite checks against closed forms, published tables and a multiple-shooting reference.

Both paths of the kernel (the compiled loop of :mod:`rotorbeam.solvers.compiled`, with its
banded LU, and the fused numpy operations) run every test here. Both compute the same
determinant as the general solver by different operations (the kernel skips the
column scaling, takes the basis determinant in closed form and sums the row scales
analytically), so they agree to round-off: the tolerance 1e-11 on ``ln |Delta|``
(a relative 1e-11 on Delta itself) allows round-off amplified by the determinant of a
24x24 system near a root (measured worst case 2.3e-12 over the example rotors), and
would catch any wrong sign, row or term (those are O(1) or more).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.solvers import solve
from rotorbeam.solvers.delta import Delta, kernel_applies, kernel_delta
from rotorbeam.solvers.kernel import DeltaKernel, delta_kernel

from conftest import EXAMPLES, compiled_or_numpy, steel, uniform_shaft

TOLERANCE = 1e-11


@pytest.fixture(autouse=True, params=["compiled", "numpy"])
def kernel_path(request, monkeypatch):
    """Every test on both paths of the kernel: the compiled loop and the numpy one."""
    return compiled_or_numpy(request, monkeypatch)


def _rotors() -> dict[str, rb.Rotor]:
    material = steel()
    segments = [
        rb.Segment(0.3, 0.08, material),
        rb.Segment(0.4, 0.12, material, inner_diameter=0.04),
        rb.Segment(0.3, 0.07, material),
    ]
    disks = [rb.Disk(0.3, 20.0, 0.3, 0.5, 1e-5, 0.3), rb.Disk(0.85, 8.0, 0.1, 0.18)]
    table = rb.Bearing(
        0.95,
        kyy=(2e7, 4e7, 9e7),
        kzz=(2e7, 4e7, 9e7),
        cyy=(3e3, 2e3, 1e3),
        czz=(3e3, 2e3, 1e3),
        myy=(0.0, 0.5, 1.0),
        mzz=(0.0, 0.5, 1.0),
        speeds=(0.0, 15000.0, 40000.0),
    )
    return {
        "paper": rb.load_model(EXAMPLES / "kandouci2024.toml"),
        "pinned": uniform_shaft(pieces=3, disks=(rb.Disk(0.5, 5.0, 0.02, 0.04),)),
        "euler, rigid inside": uniform_shaft(
            length=2.0,
            beam="euler-bernoulli",
            shaft_gyroscopic=False,
            bearings=(rb.Bearing(0.0, 1e7, 50.0), rb.Bearing(1.0, math.inf), rb.Bearing(2.0, 1e7)),
        ),
        "tabulated, added mass": rb.Rotor(
            segments=segments, disks=disks, bearings=[rb.Bearing(0.05, 5e7, 2e3), table]
        ),
    }


def _points(top: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    line = np.linspace(1.0, top, 120)
    damped = rng.uniform(-top, top, 120) + 1j * rng.uniform(-0.1 * top, 0.1 * top, 120)
    omega = np.concatenate([line, -line, damped, [0.0, 1e-3]])
    spin = np.concatenate([line, line, rng.uniform(0.0, top, 120), [0.0, 5.0]])
    return omega, spin


@pytest.mark.parametrize("name", list(_rotors()))
def test_kernel_matches_the_general_solver(name):
    rotor = _rotors()[name]
    lay = rb.layout(rotor)
    assert kernel_applies(lay)
    omega, spin = _points(30000.0, np.random.default_rng(7))
    general = solve(lay, omega, spin, coefficients=False)
    log_abs, phase, log_scale = kernel_delta(delta_kernel(lay), omega.astype(complex), spin)
    # Among them the static points (omega = 0 and 1e-3 rad/s) and the lowest
    # frequencies of short fields, which take the power series.
    assert np.max(np.abs(log_abs - general.log_abs_delta)) < TOLERANCE
    assert np.max(np.abs(phase - general.delta_phase)) < TOLERANCE
    assert np.max(np.abs(log_scale - general.log_delta_scale)) < TOLERANCE


def test_kernel_takes_supports_per_point():
    # A different support stiffness at each point (the critical speed map) equals the
    # rotor built with that stiffness, point by point.
    from rotorbeam.analysis.ucs import on_stiffness
    from rotorbeam.supports import SupportTerms

    rotor = _rotors()["paper"]
    stiffness = np.array([1e5, 1e6, 1e7, 1e8, 1e9, 1e10])
    speeds = np.array([50.0, 300.0, 900.0, 2000.0, 4000.0, 9000.0])
    base = rb.layout(on_stiffness(rotor, 1.0))
    unit = base.support_terms(np.zeros(1)).kd.real
    zero = np.zeros((1, base.n_stations), dtype=complex)
    terms = SupportTerms(kd=stiffness[:, None] * unit, kc=zero, cd=zero, cc=zero, md=zero, mc=zero)
    fused = kernel_delta(delta_kernel(base), speeds.astype(complex), speeds, supports=terms)
    for j, k in enumerate(stiffness):
        general = solve(rb.layout(on_stiffness(rotor, k)), speeds[j : j + 1], speeds[j : j + 1])
        assert abs(fused[0][j] - general.log_abs_delta[0]) < TOLERANCE
        assert abs(fused[1][j] - general.delta_phase[0]) < TOLERANCE
        assert abs(fused[2][j] - general.log_delta_scale[0]) < TOLERANCE


@pytest.mark.parametrize("factor", [0.0, 0.3, 1.0])
def test_kernel_with_scaled_damping_is_the_kernel_of_the_scaled_layout(factor):
    # Deriving the kernel (only its supports change) must give what preparing the
    # scaled layout from scratch gives: every constant equal, and Delta bit for bit.
    import dataclasses

    lay = rb.layout(_rotors()["paper"])
    derived = delta_kernel(lay).with_nonconservative(factor)
    fresh = delta_kernel(lay.with_nonconservative(factor))
    for item in dataclasses.fields(DeltaKernel):
        if item.name in ("layout", "supports", "packed", "packed_supports"):
            continue
        np.testing.assert_array_equal(getattr(derived, item.name), getattr(fresh, item.name))
    for name in ("kd", "kc", "cd", "cc", "md", "mc"):
        np.testing.assert_array_equal(
            getattr(derived.supports, name), getattr(fresh.supports, name)
        )
    omega, spin = _points(30000.0, np.random.default_rng(3))
    a = kernel_delta(derived, omega.astype(complex), spin)
    b = kernel_delta(fresh, omega.astype(complex), spin)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)


def test_characteristic_takes_the_kernel_and_fills_series_points():
    lay = rb.layout(_rotors()["paper"])
    omega, spin = _points(8000.0, np.random.default_rng(3))
    target = prepared(lay)
    assert isinstance(target, Delta) and isinstance(target.kernel, DeltaKernel)
    fused = characteristic(target, omega, spin)
    general = solve(lay, omega, spin, coefficients=False)
    assert np.all(np.isfinite(fused.log_abs))
    assert (
        np.max(
            np.abs(
                fused.log_si
                - (
                    general.log_abs_delta
                    + general.log_delta_scale
                    + 1j * np.angle(general.delta_phase)
                )
            )
        )
        < 1e-10
    )
    # The same through a Rotor or a Layout.
    assert np.array_equal(characteristic(lay, omega, spin).log_abs, fused.log_abs)


def test_general_path_where_the_kernel_does_not_apply(kernel_path):
    # Without the compiled loop an anisotropic rotor takes the general solver; with it,
    # every rotor takes the kernel (tests/solvers/test_compiled.py).
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    lay = rb.layout(rotor)
    if kernel_path == "compiled":
        assert kernel_applies(lay) and prepared(lay).backend == "compiled"
        assert prepared(lay).fused
        return
    assert not kernel_applies(lay)
    assert prepared(lay).backend == "general" and prepared(lay).kernel is None
    chain = prepared(rb.layout(_rotors()["paper"]), "chain")
    assert chain.backend == "general" and chain.solver == "chain"


def test_kernel_rejects_non_finite_points():
    with pytest.raises(rb.RotorbeamError, match="finite"):
        characteristic(prepared(rb.layout(_rotors()["paper"])), [np.nan], [1.0])


def test_supports_per_point_need_the_kernel():
    lay = rb.layout(_rotors()["paper"])
    terms = lay.support_terms(np.zeros(1))
    with pytest.raises(rb.RotorbeamError, match="supports per point"):
        characteristic(lay, [100.0], [100.0], solver="chain", supports=terms)
    # A prepared Delta passes through prepared() unchanged (or is rebuilt from its
    # layout for the chain solver).
    delta = prepared(lay)
    assert prepared(delta) is delta
    chain = prepared(delta, "chain")
    assert chain.layout is lay and chain.solver == "chain" and chain.kernel is None
