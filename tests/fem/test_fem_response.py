"""Tests of rotorbeam.fem: the unbalance response.

The convergence theory and the closed forms are in fem_cases.py.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbeam.fem import (
    fe_model,
    unbalance_response,
)
from rotorbeam.layout import layout

from fem_cases import (
    J_ECC,
    J_LENGTH,
    J_PHASE,
    J_WN,
    J_ZETA,
    _jeffcott_tolerance,
    jeffcott_rotor,
)


def test_jeffcott_unbalance_response():
    """The disk's unbalance response is the Jeffcott closed form (amplitude and phase).

    |W| = e r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2), arg W = phase - atan2(2 zeta r, 1 - r^2),
    at r = 0.2 .. 3 and at the resonance and the peak, to the tolerance of
    :func:`_jeffcott_tolerance` (3.5e-6 .. 1.3e-4 relative here, largest at the
    resonance where |Z| = c Omega is smallest; the errors measured are about
    half of it: 3.2e-5 in amplitude, 6.4e-5 rad in phase at most).
    """
    rotor = jeffcott_rotor()
    model = fe_model(rotor, elements_per_field=2)
    r = np.concatenate([np.linspace(0.2, 3.0, 57), [1.0, 1.0 / math.sqrt(1 - 2 * J_ZETA**2)]])
    spin = r * J_WN
    response = unbalance_response(model, rotor, spin)
    disk_node = model.station_node[1]
    W = response.W[:, disk_node]
    amplitude = J_ECC * r**2 / np.sqrt((1 - r**2) ** 2 + (2 * J_ZETA * r) ** 2)
    phase = J_PHASE - np.arctan2(2 * J_ZETA * r, 1 - r**2)
    tolerance = _jeffcott_tolerance(rotor, spin)
    assert tolerance.max() < 2e-4
    assert np.all(np.abs(np.abs(W) / amplitude - 1.0) <= tolerance)
    phase_error = np.angle(W * np.exp(-1j * phase))
    assert np.all(np.abs(phase_error) <= tolerance)
    # The symmetric mode does not tilt the disk. Tolerance: round-off of the solve,
    # eps cond(D) |W| / L with cond(D) ~ 1e9 (stiff shaft on soft bearings).
    assert np.all(np.abs(response.Psi[:, disk_node]) <= 1e-6 * np.abs(W) / J_LENGTH)
    # The same answer from the layout and from the station unbalance array.
    for source in (layout(rotor), layout(rotor).unbalance):
        again = unbalance_response(model, source, spin)
        np.testing.assert_allclose(again.W, response.W, rtol=1e-14, atol=0)
    # The backward response (omega = -Omega, same force): the disk's translation
    # has no gyroscopic coupling, so only the damping force changes sign:
    # W = U Omega^2 / (k - m Omega^2 - j c Omega), the phase lag becomes a lead.
    backward = unbalance_response(model, rotor, spin, direction="backward")
    np.testing.assert_array_equal(backward.omega, -spin)
    W_back = backward.W[:, disk_node]
    assert np.all(np.abs(np.abs(W_back) / amplitude - 1.0) <= tolerance)
    lead = J_PHASE + np.arctan2(2 * J_ZETA * r, 1 - r**2)
    assert np.all(np.abs(np.angle(W_back * np.exp(-1j * lead))) <= tolerance)
