"""The frequency axis split over threads gives the same numbers, to the last bit."""

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import _parallel
from rotorbeam.analysis.characteristic import characteristic

from conftest import EXAMPLES


@pytest.fixture(scope="module")
def rotor():
    return rb.load_model(EXAMPLES / "kandouci2024.toml")


def _with_threads(monkeypatch, count, call):
    monkeypatch.setenv("ROTORBEAM_THREADS", str(count))
    return call()


def test_unbalance_response_does_not_depend_on_the_threads(rotor, monkeypatch):
    # 1500 speeds: 5 chunks of 300 with 5 threads, one batch with 1. Each speed is
    # solved independently, so the answers must be identical, not just close.
    speeds = np.linspace(0.0, 4000.0, 1500)
    one = _with_threads(monkeypatch, 1, lambda: rb.unbalance_response(rotor, speeds))
    five = _with_threads(monkeypatch, 5, lambda: rb.unbalance_response(rotor, speeds))
    for name in ("W", "Psi", "Q", "M", "condition"):
        np.testing.assert_array_equal(getattr(five, name), getattr(one, name))


def test_characteristic_does_not_depend_on_the_threads(rotor, monkeypatch):
    omega = np.linspace(-5000.0, 5000.0, 1200) + 30j
    spin = np.full(omega.shape, 1500.0)
    one = _with_threads(monkeypatch, 1, lambda: characteristic(rotor, omega, spin))
    three = _with_threads(monkeypatch, 3, lambda: characteristic(rotor, omega, spin))
    np.testing.assert_array_equal(three.log_si, one.log_si)


def test_chunks_cover_the_axis_in_order(monkeypatch):
    monkeypatch.setenv("ROTORBEAM_THREADS", "4")
    parts = _parallel.over_points(lambda part: np.arange(1100)[part], 1100)
    assert len(parts) == 4
    np.testing.assert_array_equal(np.concatenate(parts), np.arange(1100))
    # Below two chunks' worth of points: one call, in this thread.
    assert len(_parallel.over_points(lambda part: part, 2 * _parallel.MIN_CHUNK - 1)) == 1


@pytest.mark.parametrize("value", ["0", "-2", "two"])
def test_a_bad_thread_count_is_refused(monkeypatch, value):
    monkeypatch.setenv("ROTORBEAM_THREADS", value)
    with pytest.raises(rb.RotorbeamError, match="ROTORBEAM_THREADS"):
        _parallel.thread_count()
