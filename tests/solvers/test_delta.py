"""The prepared characteristic function (rotorbeam.solvers.delta.Delta).

References: the layout's own support terms (rotorbeam.supports.support_terms, a PCHIP
built at every call) and the fused kernel fed with them; the same arithmetic on the
same numbers, so equal to the last bit.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.solvers import compiled
from rotorbeam.solvers.delta import Delta, backend_for, kernel_delta, prepare_delta

from conftest import EXAMPLES


@pytest.fixture(scope="module")
def turbine_layout() -> rb.Layout:
    return rb.layout(rb.load_model(EXAMPLES / "steam_turbine.toml"))


def test_tables_are_evaluated_once_per_spin_and_give_the_layouts_terms(turbine_layout):
    # Spins repeated (a Campbell call: one spin for every point) and mixed, inside and
    # outside the tables (held end rows, with the one warning of each bearing).
    delta = prepare_delta(turbine_layout)
    spins = np.array([300.0, 300.0, 990.0, 10.0, 990.0, 2000.0, 300.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        ours = delta.support_terms(spins)
        theirs = turbine_layout.support_terms(spins)
        one = delta.support_terms(np.full(5, 990.0))
    for name in ("kd", "kc", "cd", "cc", "md", "mc"):
        np.testing.assert_array_equal(getattr(ours, name), getattr(theirs, name))
        # One spin: one row for every point.
        assert getattr(one, name).shape == (1, turbine_layout.n_stations)
        np.testing.assert_array_equal(getattr(one, name)[0], getattr(theirs, name)[2])


def test_delta_equals_the_kernel_on_the_layouts_terms(turbine_layout):
    delta = prepare_delta(turbine_layout)
    rng = np.random.default_rng(5)
    spin = np.repeat(rng.uniform(100.0, 1400.0, 4), 8)
    omega = rng.uniform(-3000.0, 3000.0, spin.size) + 1j * rng.uniform(0.0, 300.0, spin.size)
    _, _, log_abs, phase, log_scale = delta(omega, spin)
    want = kernel_delta(delta.kernel, omega, spin)
    for got, expected in zip((log_abs, phase, log_scale), want, strict=True):
        np.testing.assert_array_equal(got, expected)


def test_with_nonconservative_is_the_scaled_layouts_delta(turbine_layout):
    delta = prepare_delta(turbine_layout).with_nonconservative(0.25)
    fresh = prepare_delta(turbine_layout.with_nonconservative(0.25))
    omega, spin = np.array([400.0 + 20j, -800.0 + 5j]), np.array([500.0, 900.0])
    for got, expected in zip(delta(omega, spin)[2:], fresh(omega, spin)[2:], strict=True):
        np.testing.assert_array_equal(got, expected)


def test_the_backend_is_chosen_once_and_checked(turbine_layout):
    delta = prepare_delta(turbine_layout)
    assert isinstance(delta, Delta) and delta.backend == backend_for(turbine_layout)
    assert prepare_delta(delta) is delta
    chain = prepare_delta(turbine_layout, "chain")
    assert chain.backend == "general" and chain.kernel is None
    with pytest.raises(rb.RotorbeamError, match="assembled solver only"):
        prepare_delta(turbine_layout, "chain", backend="compiled")
    with pytest.raises(rb.RotorbeamError, match="isotropic"):
        prepare_delta(turbine_layout, backend="numpy")
    with pytest.raises(rb.RotorbeamError, match="must be one of"):
        prepare_delta(turbine_layout, backend="gpu")
    if compiled.available():
        assert delta.backend == "compiled" and delta.fused
