"""The steam turbine of examples/steam_turbine.toml against the finite-element reference.

A real machine's model (20 stepped segments, ten wheel and blade-ring disks, a coupling
hub, a thrust collar, two tabulated plain journals, strongly cross-coupled) solved by
rotorbeam's exact method and by rotorbeam.fem's Timoshenko beam elements (its own
matrices and scipy's eigen-solvers, independent of the field solution):

* the critical speed map: the lowest four forward undamped critical speeds on isotropic
  supports of 1e7, 1e8 and 1e9 N/m on both bearings;
* the damped whirl roots below 2500 rad/s, forward, backward and overdamped, at 3000
  rpm and at the MCS, with the bearing tables interpolated at each spin, including the sign of
  the forward rigid-body mode's damping (it goes unstable, oil whirl, before the MCS).

Tolerance of each comparison: the difference of the FE model on two meshes (elements of
0.05 and 0.025 over the largest wavenumber of the top frequency): the element's error is
h^2 (Timoshenko), so once the meshes are in the asymptotic range the difference of the
two is 3 times the finer mesh's error. (Coarser meshes, 0.2 and 0.1, are not: the short
fields of the stepped shaft keep their elements, and the halving there cut the error
by 1.7, not 4; from 0.05 to 0.025 it cuts it by 3.8 to 4.2.) Plus 1e-9 relative for
the two solvers' round-off (the FE's dense eigen-solves lose about 1e-12 on modes
carried by the soft bearings).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import steam_turbine_tables as tool

import rotorbeam as rb
from rotorbeam.fem import fe_model
from rotorbeam.fem.eigen import classified_critical_speeds
from rotorbeam.fem.whirl import whirl_eigenvalues

from conftest import EXAMPLES

RPM = math.pi / 30.0
COARSE, FINE = 0.05, 0.025  # element length times the largest wavenumber
ROUND_OFF = 1e-9


@pytest.fixture(scope="module")
def turbine() -> rb.Rotor:
    return rb.load_model(EXAMPLES / "steam_turbine.toml")


def element_length(rotor: rb.Rotor, omega: float, factor: float) -> float:
    """``factor`` over the largest bending wavenumber of the shaft at ``omega``, m
    (Euler-Bernoulli, ``k^4 = rho S omega^2 / (E I)``, the largest over the segments)."""
    k = max(
        (s.material.rho * s.area * omega**2 / (s.material.E * s.inertia)) ** 0.25
        for s in rotor.segments
    )
    return factor / k


def fe_meshes(rotor: rb.Rotor, omega: float, factors=(COARSE, FINE)):
    return (
        fe_model(rotor, max_element_length=element_length(rotor, omega, factor))
        for factor in factors
    )


@pytest.mark.parametrize("stiffness", [1e7, 1e8, 1e9])
def test_critical_speed_map_matches_the_finite_element_model(turbine, stiffness):
    ours = rb.critical_speed_map(turbine, [stiffness], count=4).forward[0]
    supported = rb.Rotor(
        segments=turbine.segments,
        disks=turbine.disks,
        bearings=[rb.Bearing(b.x, stiffness) for b in turbine.bearings],
        beam=turbine.beam,
        shaft_gyroscopic=turbine.shaft_gyroscopic,
    )
    coarse, fine = (
        classified_critical_speeds(model).of("forward")[:4]
        for model in fe_meshes(supported, 1.2 * ours[-1])
    )
    tolerance = np.abs(coarse - fine) + ROUND_OFF * fine
    np.testing.assert_array_less(np.abs(ours - fine), tolerance)


def nearest(fe: np.ndarray, ours: np.ndarray) -> np.ndarray:
    return fe[np.argmin(np.abs(fe[None, :] - ours[:, None]), axis=1)]


#: The whirl roots compared: those below this, rad/s (the lowest two of each direction
#: and the overdamped ones; the dense doubled FE eigen-solve grows as the mesh cubed).
WHIRL_TOP = 2500.0
#: The whirl's meshes, one halving coarser than the map's: the doubled FE model is
#: solved dense (a minute a speed on the map's meshes). There a halving cuts the error
#: by 1.7 to 2.9 (pre-asymptotic: the map's modes), not yet 4; the difference of the two
#: meshes times WHIRL_MARGIN bounds the finer mesh's error for any cut down to 4/3.
WHIRL_MESHES = (2 * COARSE, 2 * FINE)
WHIRL_MARGIN = 3.0


@pytest.mark.parametrize("rpm", [3000.0, 9450.0])
def test_damped_whirl_roots_match_the_finite_element_model(turbine, rpm):
    spin = rpm * RPM
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # the unstable mode's warning
        whirl = rb.whirl_frequencies(turbine, spin, count=3)
    # The FE model gives each mode once, with Re omega >= 0: a backward root as its
    # mirror -conj(omega), an overdamped root Re s < 0 as omega = -j Re s.
    ours = np.concatenate(
        [
            whirl.forward.eigenvalue,
            -np.conj(whirl.backward.eigenvalue),
            -1j * whirl.overdamped_decay_rate,
        ]
    )
    ours = ours[np.abs(ours) < WHIRL_TOP]
    assert ours.size >= 5
    roots = []
    for model in fe_meshes(turbine, 1.2 * WHIRL_TOP, WHIRL_MESHES):
        omega = -1j * whirl_eigenvalues(model, spin).s  # s = j omega
        roots.append(omega[np.abs(omega) < 2 * WHIRL_TOP])
    coarse, fine = (nearest(r, ours) for r in roots)
    tolerance = WHIRL_MARGIN * np.abs(coarse - fine) + ROUND_OFF * np.abs(fine)
    np.testing.assert_array_less(np.abs(ours - fine), tolerance)
    # Every FE root below the top is one of ours (none missed).
    assert np.sum(np.abs(roots[1]) < 0.95 * WHIRL_TOP) == np.sum(np.abs(ours) < 0.95 * WHIRL_TOP)
    # Stability as the FE model says it: the sign of every root's damping agrees.
    np.testing.assert_array_equal(np.sign(ours.imag), np.sign(fine.imag))
    if rpm == 9450.0:
        assert whirl.forward.eigenvalue[0].imag < 0.0  # oil whirl: unstable at the MCS


def test_the_bearing_tables_are_the_short_bearing_closed_forms(turbine):
    """Both tables (the inline one in N/m, the CSV in lbf/in) are what
    tools/steam_turbine_tables.py computes from the model's static loads (6 digits
    written: 1e-5 relative)."""
    loads = tool.bearing_loads(turbine)
    assert tool.CSV.read_text() == tool.csv_text(loads[1])
    for bearing, load in zip(turbine.bearings, loads, strict=True):
        speeds, _ = bearing.table()
        np.testing.assert_allclose(speeds, np.array(tool.SPEEDS_RPM) * RPM, rtol=1e-12)
        for key in tool.KEYS:
            expected = [row[key] for row in tool.rows(load)]
            np.testing.assert_allclose(getattr(bearing, key), expected, rtol=1e-5)
