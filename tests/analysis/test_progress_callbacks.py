"""The analyses' progress callbacks: fractions rise to 1 and never change the result."""

from __future__ import annotations

import numpy as np

import rotorbeam as rb

from conftest import EXAMPLES


def _recorder():
    calls: list[tuple[str, float]] = []
    return calls, lambda label, fraction: calls.append((label, fraction))


def _rising_to_one(calls, label):
    fractions = [f for name, f in calls if name == label]
    assert fractions and fractions[-1] == 1.0
    assert all(0.0 <= f <= 1.0 for f in fractions)
    assert np.all(np.diff(fractions) >= 0)


def test_campbell_progress():
    rotor = rb.load_model(EXAMPLES / "friswell_5_9_1.toml")
    speeds = np.linspace(0.0, 800.0, 5)
    calls, progress = _recorder()
    followed = rb.campbell(rotor, speeds, count=1, progress=progress)
    _rising_to_one(calls, "Campbell diagram")
    # Exactly the same numbers without it: the callback only observes.
    assert np.array_equal(followed.eigenvalue, rb.campbell(rotor, speeds, count=1).eigenvalue)


def test_critical_speed_map_and_level1_progress(paper_rotor):
    calls, progress = _recorder()
    stiffness = np.array([1e6, 1e8])
    drawn = rb.critical_speed_map(paper_rotor, stiffness, count=1, progress=progress)
    _rising_to_one(calls, "critical speed map")
    assert len(calls) == stiffness.size + 1
    plain = rb.critical_speed_map(paper_rotor, stiffness, count=1)
    assert np.array_equal(drawn.forward, plain.forward)
    calls, progress = _recorder()
    rb.level1_stability(
        paper_rotor, speed=400.0, at=0.4, points=3, count=1, q_max=1e6, progress=progress
    )
    _rising_to_one(calls, "Level I stability")
    assert len(calls) == 3
