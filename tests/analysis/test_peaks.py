"""Resonance peaks: AF against pi/delta, half-power speeds against a dense exact sweep."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.peaks import resonance_peaks, resonance_peaks_at

from conftest import EXAMPLES, uniform_shaft


def damped_rotor(c: float) -> rb.Rotor:
    """A 1 m, 50 mm steel shaft with a 20 kg disk at midspan (no polar inertia) on two
    isotropic bearings k = 2e7 N/m, damping ``c`` N s/m; no shaft gyroscopic moment, so
    that the whirl frequency does not move with the spin."""
    disk = rb.Disk(0.5, mass=20.0, Jd=0.0, Jp=0.0, eccentricity=1e-5)
    bearings = (rb.Bearing(0.0, k=2e7, c=c), rb.Bearing(1.0, k=2e7, c=c))
    return uniform_shaft(disks=(disk,), bearings=bearings, shaft_gyroscopic=False)


@pytest.mark.parametrize("c", [200.0, 1000.0])
def test_amplification_factor_matches_pi_over_log_decrement(c):
    # For one lightly damped mode AF = N_c / (N2 - N1) = 1 / (2 zeta) (1 + O(zeta^2)) and
    # pi / delta = sqrt(1 - zeta^2) / (2 zeta): they agree to O(zeta^2). Measured:
    # 6e-8 at zeta = 1.3e-4 (c = 200), 1.6e-6 at zeta = 6.7e-4 (c = 1000), i.e. about
    # 3.5 zeta^2; the tolerance is 20 zeta^2. The whirl root is taken at the peak speed.
    rotor = damped_rotor(c)
    peaks = resonance_peaks(rotor, at=0.5, count=1)
    assert len(peaks) == 1
    whirl = rb.whirl_frequencies(rotor, float(peaks.speed[0]), count=1)
    delta = float(whirl.forward.log_dec[0])
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    assert peaks.amplification_factor[0] == pytest.approx(np.pi / delta, rel=20 * zeta**2)
    # The peak belongs to the damped critical speed it was seeded from.
    assert peaks.critical_speed[0] == pytest.approx(peaks.speed[0], rel=1e-3)


def test_half_power_speeds_match_dense_sweep():
    # The crossings of peak/sqrt(2) on a dense exact sweep of 20001 points over
    # +-4 half-power widths, by linear interpolation, lie within one grid spacing of
    # the root-found half-power speeds (linear interpolation of a smooth curve on that
    # grid errs by far less than the spacing). The sweep's largest sample is within
    # one spacing of the peak speed and below the peak amplitude (the exact maximum).
    rotor = damped_rotor(1000.0)
    peaks = resonance_peaks(rotor, at=0.5, count=1)
    n1, n2 = peaks.half_power[0]
    width = n2 - n1
    speeds = np.linspace(peaks.speed[0] - 4 * width, peaks.speed[0] + 4 * width, 20001)
    spacing = speeds[1] - speeds[0]
    amplitude = rb.unbalance_response(rotor, speeds, at=[0.5]).amplitude[:, 0]
    k = int(np.argmax(amplitude))
    assert abs(speeds[k] - peaks.speed[0]) <= spacing
    assert amplitude[k] <= peaks.amplitude[0] * (1 + 1e-12)
    level = peaks.amplitude[0] / np.sqrt(2)
    left = np.flatnonzero((amplitude[:k][:-1] < level) & (amplitude[:k][1:] >= level))[-1]
    right = k + np.flatnonzero((amplitude[k:][:-1] >= level) & (amplitude[k:][1:] < level))[0]

    def cross(i):
        a, b = amplitude[i], amplitude[i + 1]
        return speeds[i] + (level - a) / (b - a) * spacing

    assert abs(cross(left) - n1) <= spacing
    assert abs(cross(right) - n2) <= spacing
    # And on the exact response the half-power speeds are where it is peak/sqrt(2) (1e-9:
    # the root finder stops at about 1e-14 relative in speed; the slope there is finite).
    at_half = rb.unbalance_response(rotor, [n1, n2], at=[0.5]).amplitude[:, 0]
    np.testing.assert_allclose(at_half, level, rtol=1e-9)


def test_paper_rotor_peaks_and_the_critical_speed_peak_reading(paper_rotor):
    # All four forward peaks of the paper's rotor at x = 0.6 m, each a true maximum of
    # the exact response (its neighbours at +-1e-6 relative are lower), and the same
    # speeds as critical_speeds(method="peak"), which uses the same reader (1e-9: both
    # read the amplitude to 1e-12, so each speed to about 1.4e-6 zeta, 5e-10 relative at
    # the first mode's zeta = 3.7e-4, in windows of different widths).
    peaks = resonance_peaks(paper_rotor, at=0.6, count=4)
    assert len(peaks) == 4
    assert np.all(np.isfinite(peaks.amplification_factor))
    assert np.all(peaks.half_power[:, 0] < peaks.speed) and np.all(
        peaks.speed < peaks.half_power[:, 1]
    )
    around = np.concatenate([peaks.speed * (1 - 1e-6), peaks.speed * (1 + 1e-6)])
    side = rb.unbalance_response(paper_rotor, around, at=[0.6]).amplitude[:, 0]
    assert np.all(side[:4] < peaks.amplitude) and np.all(side[4:] < peaks.amplitude)
    reading = critical_speeds(paper_rotor, count=4, method="peak", at=0.6)
    np.testing.assert_allclose(reading.forward, peaks.speed, rtol=1e-9)


def test_sampled_sweep_and_node_warning():
    # With the sweep given, the range is the sweep's; the second mode (antisymmetric)
    # has a node at midspan: it shows no peak there, and a warning says so.
    rotor = damped_rotor(1000.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        peaks = resonance_peaks(rotor, at=0.5, speeds=np.linspace(0, 2500, 501), count=2)
    assert peaks.speed_range == (0.0, 2500.0)
    assert len(peaks) == 1
    assert any("no peak" in str(w.message) for w in caught)


def test_errors_name_the_option():
    rotor = damped_rotor(1000.0)
    with pytest.raises(rb.RotorbeamError, match="no damping"):
        resonance_peaks(rotor.without_damping(), at=0.5)
    with pytest.raises(rb.RotorbeamError, match="count"):
        resonance_peaks(rotor, at=0.5, count=0)
    with pytest.raises(rb.RotorbeamError, match="speeds"):
        resonance_peaks(rotor, at=0.5, speeds=[1.0, 2.0])


def test_the_default_sweep_stays_in_the_models_speed_range():
    from rotorbeam.machine import Machine
    from rotorbeam.study.evaluate import peak_reach

    rotor = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
    narrow = rb.ReportOptions(speed_range=(0.0, 600.0))
    peaks = rb.resonance_peaks(rotor, at=0.6, count=2, speed_range=narrow.speed_range)
    assert peaks.speed_range == (0.0, 600.0)  # not 1.25 x the highest critical speed
    assert np.all(peaks.speed <= 600.0)
    # The study's peak search: the same range, else 1.25 x the trip, else the modes'.
    found = np.array([440.0, 1500.0])
    assert peak_reach(narrow, None, found) == 600.0
    free = rb.ReportOptions(speed_range=None)
    machine = Machine(min_speed=300.0, mcs=400.0, trip=440.0)
    assert peak_reach(free, machine, found) == 1.25 * 440.0
    assert peak_reach(free, None, found) == 1.25 * 1500.0


_PEAK_FIELDS = ("speed", "amplitude", "half_power", "amplification_factor")


@pytest.mark.parametrize("anisotropic", [False, True])
def test_peaks_at_several_positions_equal_one_call_per_position(paper_rotor, anisotropic):
    # resonance_peaks_at reads every position from one sweep, one search for the peaks
    # and one for the half-power speeds; each position's numbers must be those of its
    # own resonance_peaks call. The response at a speed and position is the same
    # arithmetic either way (measured: bitwise equal on these rotors and the steam
    # turbine's standard unbalance runs); 1e-13 allows only round-off. Anisotropic: the
    # paper's rotor (c = 2000) on cross-coupled bearings, forward and backward modes.
    rotor = paper_rotor
    if anisotropic:
        c2000 = rb.load_model(EXAMPLES / "kandouci2024_c2000.toml")
        bearing = dict(kyy=1e8, kzz=5e7, kyz=5e6, kzy=5e6, cyy=2000.0, czz=3000.0)
        rotor = replace(c2000, bearings=tuple(rb.Bearing(b.x, **bearing) for b in c2000.bearings))
    positions = [0.2, 0.6, 1.0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        together = resonance_peaks_at(rotor, at=positions, count=3)
        alone = [resonance_peaks(rotor, at=x, count=3) for x in positions]
    assert len(together) == len(positions)
    for x, mine, own in zip(positions, together, alone, strict=True):
        assert mine.x == own.x == x and len(own) > 0
        for name in _PEAK_FIELDS:
            np.testing.assert_allclose(getattr(mine, name), getattr(own, name), rtol=1e-13)
        np.testing.assert_array_equal(mine.critical_speed, own.critical_speed)
        assert mine.speed_range == own.speed_range and mine.warnings == own.warnings
    # Positions differ: a mix-up of positions would show (the peak heights differ).
    assert not np.allclose(together[0].amplitude, together[1].amplitude)
    with pytest.raises(rb.RotorbeamError, match="at ="):
        resonance_peaks_at(rotor, at=[], count=3)
