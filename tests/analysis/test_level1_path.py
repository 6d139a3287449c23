"""Level I stability by continuation (rotorbeam.analysis.level1_path) against a whole
whirl search at every Q (``track=False``): the same sweep, Q_0 and delta(Q_A)."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
import rotorbeam.analysis.stability as stability
from rotorbeam.analysis.stability import level1_stability

from conftest import EXAMPLES, uniform_shaft

# Tolerances. Each root is Newton's on the same exact Delta, stopped at a step of 1e-13
# of |omega| (whirl.NEWTON_TOLERANCE) from different starts: the two agree to a few
# 1e-13 of |omega| (measured: 2e-14 on the frequency, 2e-13 on the log decrement of the
# journal-bearing compressor). The frequency to 1e-12 (relative) and the log decrement,
# 2 pi Im omega / |Re omega|, to 1e-11 (absolute) leave a factor of 5 to 50. Q_0: two
# Brent searches, each stopped within Q0_TOLERANCE (1e-9, relative) of the crossing
# (measured 7e-12 apart), so 2e-9.
FREQUENCY_RTOL = 1e-12
LOG_DEC_ATOL = 1e-11
Q0_RTOL = 2 * stability.Q0_TOLERANCE


def _both(rotor, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        followed = level1_stability(rotor, **options)
        whole = level1_stability(rotor, track=False, **options)
    return followed, whole


def _same_sweep(followed, whole):
    np.testing.assert_array_equal(followed.q, whole.q)
    np.testing.assert_allclose(followed.frequency, whole.frequency, rtol=FREQUENCY_RTOL)
    np.testing.assert_allclose(followed.log_dec, whole.log_dec, rtol=0, atol=LOG_DEC_ATOL)
    assert followed.status == whole.status and followed.warnings == whole.warnings
    if whole.log_dec_at_q_a is not None:
        assert abs(followed.log_dec_at_q_a - whole.log_dec_at_q_a) <= LOG_DEC_ATOL


def _count_paths(monkeypatch) -> list[bool]:
    """Record whether each sweep was followed (True) or fell back (False)."""
    kept: list[bool] = []
    original = stability._sweep_by_path

    def recorded(*args, **kwargs):
        path = original(*args, **kwargs)
        kept.append(path is not None)
        return path

    monkeypatch.setattr(stability, "_sweep_by_path", recorded)
    return kept


def test_followed_sweep_equals_whole_searches_isotropic(monkeypatch):
    # The disk rotor of test_api684's Q_0 against the FE model (isotropic bearings,
    # Q_0 = 7731.81 N/m inside the sweep: Brent's method on the followed root).
    kept = _count_paths(monkeypatch)
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-5)
    bearings = (rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    followed, whole = _both(rotor, speed=800.0, at=0.5, q_a=3000.0, points=11)
    assert kept == [True]  # the continuation served (no mode switch here)
    _same_sweep(followed, whole)
    assert 0 < whole.q_0 < whole.q[-1]
    assert followed.q_0 == pytest.approx(whole.q_0, rel=Q0_RTOL)
    assert followed.frequency_at_q_0 == pytest.approx(whole.frequency_at_q_0, rel=FREQUENCY_RTOL)


def test_followed_sweep_equals_whole_searches_anisotropic(monkeypatch):
    # The paper's rotor (c = 2000) on anisotropic, cross-coupled constant bearings: the
    # modes are classified by their orbits, a backward one followed as its mirror root;
    # Q_0 lies inside the sweep.
    kept = _count_paths(monkeypatch)
    paper = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    bearings = tuple(
        rb.Bearing(b.x, kyy=1e8, kzz=5e7, kyz=5e6, kzy=5e6, cyy=2000.0, czz=3000.0)
        for b in paper.bearings
    )
    rotor = replace(paper, bearings=bearings)
    followed, whole = _both(rotor, speed=900.0, at=0.6, q_a=500.0, points=11)
    assert kept == [True]
    _same_sweep(followed, whole)
    assert 0 < whole.q_0 < whole.q[-1]
    assert followed.q_0 == pytest.approx(whole.q_0, rel=Q0_RTOL)


def test_a_mode_switch_falls_back_to_whole_searches(monkeypatch):
    # The paper's rotor at 400 rad/s with Q up to 1e7 N/m in 4 steps: the first forward
    # root of the whole searches is another mode at the sweep's end (its damping jumps
    # from Im omega = -423 to -75 rad/s): the followed path is abandoned and the sweep
    # is the whole searches', exactly.
    kept = _count_paths(monkeypatch)
    paper = rb.load_model(EXAMPLES / "kandouci2024.toml")
    followed, whole = _both(paper, speed=400.0, at=0.4, points=5, count=1, q_max=1e7)
    assert kept == [False]
    np.testing.assert_array_equal(followed.log_dec, whole.log_dec)
    np.testing.assert_array_equal(followed.frequency, whole.frequency)
    assert followed.q_0 == whole.q_0


@pytest.mark.slow
def test_followed_sweep_equals_whole_searches_on_journal_bearings():
    # The journal-bearing compressor (tabulated, strongly cross-coupled plain journals)
    # at 700 rad/s: Q_0 about 1e6 N/m inside the sweep to 10 Q_A.
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    followed, whole = _both(rotor, speed=700.0, at=rotor.length / 2, q_a=2e5)
    _same_sweep(followed, whole)
    assert 0 < whole.q_0 < whole.q[-1]
    assert followed.q_0 == pytest.approx(whole.q_0, rel=Q0_RTOL)
