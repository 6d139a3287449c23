"""The sensitivity function of a magnetic bearing's loop, against a closed form.

The nearly rigid rotor of tests/test_amb.py at zero spin: in the bearings'
displacements ``x_1, x_2`` its mass matrix is ``m/4 [[1, 1], [1, 1]] + J_d/(4 a^2)
[[1, -1], [-1, 1]]`` (``a`` half the span, the mass at mid-span). With loop 1 open
(its force ``+k_s x_1`` alone) and loop 2 closed, the plant is ``P = [(M s^2 +
diag(-k_s, Z(s)))^-1]_11`` and ``S = 1 / (1 + k_i G P)``, written out here.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from rotorbeam.analysis.magnetic import ISO_14839_ZONES, sensitivity, zone
from rotorbeam.errors import RotorbeamError

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from test_amb import AMB, JD, MASS, SPAN, rigid_rotor  # noqa: E402


def test_sensitivity_of_a_rigid_rotor_equals_the_closed_form():
    omega = np.linspace(5.0, 3000.0, 600)
    result = sensitivity(rigid_rotor(), 1, omega)
    a = SPAN / 2
    M = MASS / 4 * np.ones((2, 2)) + JD / (4 * a * a) * np.array([[1.0, -1.0], [-1.0, 1.0]])
    s = 1j * omega
    Z = AMB.impedance(s)
    P = np.empty(omega.size, dtype=complex)
    for i in range(omega.size):
        D = M * s[i] ** 2 + np.diag([-AMB.ks, Z[i]])
        P[i] = np.linalg.inv(D)[0, 0]
    S = 1.0 / (1.0 + AMB.ki * AMB.controller(s) * P)
    # The shaft is stiff, not rigid (7e14 N/m against 1e6): 1e-7 relative.
    assert np.allclose(result.plant, P, rtol=1e-7)
    assert np.allclose(result.S, S, rtol=1e-7)
    k = np.argmax(np.abs(S))
    assert result.peak == pytest.approx(abs(S[k]), rel=1e-7)
    assert result.peak_frequency == omega[k]
    assert result.zone == zone(abs(S[k]))
    assert result.peak_db == pytest.approx(20 * np.log10(abs(S[k])), rel=1e-7)


def test_iso_14839_zones():
    """Zone A below 3 (9.5 dB), B below 4 (12 dB), C below 5 (14 dB), D beyond."""
    assert ISO_14839_ZONES == (3.0, 4.0, 5.0)
    assert [zone(p) for p in (1.2, 2.99, 3.0, 3.9, 4.5, 5.0, 9.0)] == list("AABBCDD")
    assert zone(3.5, (4.0, 5.0, 6.0)) == "A"


def test_bad_requests_are_refused():
    rotor = rigid_rotor()
    with pytest.raises(RotorbeamError, match="bearing number from 1 to 2"):
        sensitivity(rotor, 3, [100.0])
    with pytest.raises(RotorbeamError, match="frequencies"):
        sensitivity(rotor, 1, [0.0, 100.0])
