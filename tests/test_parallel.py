"""The frequency axis split over threads gives the same numbers, to the last bit."""

import warnings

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
    # Chunks of a fixed size, whatever the thread count: 4 full ones and the rest.
    assert [p.size for p in parts] == [_parallel.MIN_CHUNK] * 4 + [1100 - 4 * _parallel.MIN_CHUNK]
    np.testing.assert_array_equal(np.concatenate(parts), np.arange(1100))
    monkeypatch.setenv("ROTORBEAM_THREADS", "1")
    again = _parallel.over_points(lambda part: np.arange(1100)[part], 1100)
    assert [p.size for p in again] == [p.size for p in parts]
    # Up to one chunk's worth of points: one call, in this thread.
    assert len(_parallel.over_points(lambda part: part, _parallel.MIN_CHUNK)) == 1


@pytest.mark.parametrize("value", ["0", "-2", "two"])
def test_a_bad_thread_count_is_refused(monkeypatch, value):
    monkeypatch.setenv("ROTORBEAM_THREADS", value)
    with pytest.raises(rb.RotorbeamError, match="ROTORBEAM_THREADS"):
        _parallel.thread_count()


def test_campbell_of_the_compressor_does_not_depend_on_the_threads(monkeypatch):
    # The case reported in issue 12: it differed by about 2e-12 between 1 and 2
    # threads when the chunks followed the thread count.
    rotor = rb.load_model(EXAMPLES / "compressor_6stage.toml")
    # 8 branches over blocks of up to 64 speeds: 512 points a call, two chunks.
    speeds = np.linspace(0.0, 1748.78, 300)
    one = _with_threads(monkeypatch, 1, lambda: rb.campbell(rotor, speeds, count=4))
    two = _with_threads(monkeypatch, 2, lambda: rb.campbell(rotor, speeds, count=4))
    np.testing.assert_array_equal(two.eigenvalue, one.eigenvalue)


@pytest.mark.parametrize(
    "name", sorted(p.name for p in EXAMPLES.glob("*.toml") if not p.name.startswith("study_"))
)
def test_every_workload_of_every_example_does_not_depend_on_the_threads(name, monkeypatch):
    rotor = rb.load_model(EXAMPLES / name)
    speeds = np.linspace(1.0, 2000.0, 700)

    def work():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # (tables held past their ends)
        critical = rb.critical_speeds(rotor, count=2)
        speed = float(critical.forward[0]) * 0.97
        return (
            rb.unbalance_response(rotor, speeds).W,
            critical.forward,
            critical.backward,
            rb.whirl_frequencies(rotor, speed, count=2).forward.eigenvalue,
            rb.shaft_stresses(rotor, speed).reduced,
        )

    with warnings.catch_warnings():
        one = _with_threads(monkeypatch, 1, work)
        two = _with_threads(monkeypatch, 2, work)
    for a, b in zip(one, two, strict=True):
        np.testing.assert_array_equal(b, a)
