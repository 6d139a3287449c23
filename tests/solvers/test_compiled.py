"""The compiled Delta loop on what only it solves fast: long rotors, and its hand-offs.

On rotors of at most ``KERNEL_FIELDS`` fields it is checked against the numpy kernel
and the general solver in tests/solvers/test_kernel.py (both paths run every test
there). Here: rotors of 35 and 100 fields against the general assembled solver (the
banded QR sweep, a different factorisation of the same system), the fields that take the
power series, and the switch that turns it off.

Tolerance 1e-10 on ``ln |Delta|`` and the phase: round-off of an LU of 140 to 400
unknowns amplified by the conditioning near a root (measured worst 2.3e-13 on the
35-field compressor at 2000 random points); a wrong entry, sign or pivot is O(1).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.solvers import compiled, solve
from rotorbeam.solvers.kernel import delta_kernel, kernel_applies, kernel_delta, numpy_delta

from conftest import EXAMPLES

pytest.importorskip("numba", reason="the compiled kernel needs numba (rotorbeam[fast])")

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

TOLERANCE = 1e-10


def _points(top: float, count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    omega = rng.uniform(-top, top, count) + 1j * rng.uniform(-0.05 * top, 0.05 * top, count)
    omega[: count // 4] = omega[: count // 4].real  # on the real axis too
    return omega, rng.uniform(0.0, top, count)


def _long_rotor() -> rb.Rotor:
    from run import long_rotor

    return long_rotor()


@pytest.mark.parametrize("name", ["compressor", "long"])
def test_long_rotors_match_the_banded_sweep(name, monkeypatch):
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    if name == "compressor":
        rotor = rb.load_model(EXAMPLES / "compressor_6stage.toml")
    else:
        rotor = _long_rotor()
    lay = rb.layout(rotor)
    assert lay.n_fields > 10 and kernel_applies(lay)
    omega, spin = _points(20000.0, 60, seed=1)
    log_abs, phase, log_scale = kernel_delta(delta_kernel(lay), omega, spin)
    general = solve(lay, omega, spin, coefficients=False)
    assert np.max(np.abs(log_abs - general.log_abs_delta)) < TOLERANCE
    assert np.max(np.abs(phase - general.delta_phase)) < TOLERANCE
    assert np.max(np.abs(log_scale - general.log_delta_scale)) < TOLERANCE


def test_series_fields_match_the_numpy_path(monkeypatch):
    # The static limit and the lowest frequencies take the power series in both paths.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    lay = rb.layout(rb.load_model(EXAMPLES / "kandouci2024.toml"))
    kernel = delta_kernel(lay)
    omega = np.array([0.0, 1e-3, 0.5 + 0.1j, 2.0, 500.0, 3000.0 + 20j], dtype=complex)
    spin = np.array([0.0, 5.0, 1.0, 0.0, 500.0, 1000.0])
    fused = kernel_delta(kernel, omega, spin)
    reference = numpy_delta(kernel, omega, spin)
    for got, want in zip(fused, reference, strict=True):
        assert np.all(np.isfinite(got))
        assert np.max(np.abs(got - want)) < 1e-11


def test_the_switch_turns_it_off(monkeypatch):
    lay = rb.layout(rb.load_model(EXAMPLES / "compressor_6stage.toml"))
    monkeypatch.setenv("ROTORBEAM_COMPILED", "0")
    assert not compiled.available()
    # Without it a long rotor takes the general solver (the numpy kernel stops at 10 fields).
    assert not kernel_applies(lay)
    with pytest.raises(rb.RotorbeamError, match="at most 10 fields"):
        kernel_delta(delta_kernel(lay), np.array([100.0 + 0j]), np.array([100.0]))
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    assert compiled.available() and kernel_applies(lay)


def test_critical_speeds_are_the_same_on_both_paths(monkeypatch):
    # End to end: the searches built on Delta find the same roots through either path.
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    found = {}
    for value in ("1", "0"):
        monkeypatch.setenv("ROTORBEAM_COMPILED", value)
        result = rb.critical_speeds(rotor, count=4)
        found[value] = np.concatenate([result.forward, result.backward])
    # Roots converged to the searches' own tolerance (1e-12 relative) from Delta values
    # that differ by round-off.
    assert np.allclose(found["1"], found["0"], rtol=1e-10, atol=0.0)
