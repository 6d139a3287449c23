"""Magnetic bearings (rotorbeam.amb, docs/theory.md section 13), against closed forms.

A nearly rigid rotor (E = 1e18 Pa, a shaft of negligible mass, the mass in one disk at
mid-span) on two identical magnetic bearings: its translational and conical modes are
the roots of polynomials written here from Newton's law, ``m s^2 + 2 Z(s) = 0`` and
``J_d s^2 - j J_p Omega s + 2 a^2 Z(s) = 0`` with ``Z = -k_s + k_i G(s)`` (times the
controller's denominator), solved by numpy's polynomial roots.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rotorbeam.amb import MagneticBearing
from rotorbeam.analysis.characteristic import characteristic
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.response import unbalance_response
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.io import dump_model, load_model, parse_model
from rotorbeam.model import Bearing, Disk, Material, Rotor, Segment

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SPAN = 0.6
MASS, JD, JP = 20.0, 0.5, 0.2
AMB = MagneticBearing(ks=2e5, ki=50.0, kp=8e3, ki_ctrl=2e4, kd=6.0, tau=2e-4)


def rigid_rotor(amb=AMB, *, lag=None):
    stiff = Material(E=1e18, G=4e17, rho=1e-9, name="rigid")
    if lag is not None:
        amb = MagneticBearing(
            ks=amb.ks, ki=amb.ki, kp=amb.kp, ki_ctrl=amb.ki_ctrl, kd=amb.kd, tau=amb.tau, lag=lag
        )
    return Rotor(
        segments=[Segment(length=SPAN, diameter=0.05, material=stiff)],
        disks=[Disk(x=SPAN / 2, mass=MASS, Jd=JD, Jp=JP, eccentricity=1e-5)],
        bearings=[Bearing(0.0, amb=amb), Bearing(SPAN, amb=amb)],
    )


def closed_form(amb, spin, lag=0.0):
    """The roots ``omega = -j s`` of the translational and conical polynomials."""
    s = np.polynomial.Polynomial([0.0, 1.0])
    one = np.polynomial.Polynomial([1.0])
    # Z = -ks + ki (kp + kic / s + kd s / (1 + tau s)) / (1 + lag s), over
    # D = s (1 + tau s) (1 + lag s).
    D = s * (one + amb.tau * s) * (one + lag * s)
    gain = amb.kp * s * (one + amb.tau * s) + amb.ki_ctrl * (one + amb.tau * s) + amb.kd * s * s
    N = -amb.ks * D + amb.ki * gain
    a = SPAN / 2
    translational = MASS * s * s * D + 2 * N
    conical = (JD * s * s - 1j * JP * spin * s) * D + 2 * a * a * N
    return [-1j * p.roots() for p in (translational, conical)]


@pytest.mark.parametrize("spin", [0.0, 300.0])
@pytest.mark.parametrize("lag", [0.0, 1e-4])
def test_closed_loop_roots_of_a_rigid_rotor_equal_the_closed_form(spin, lag):
    rotor = rigid_rotor(lag=lag)
    whirl = whirl_frequencies(rotor, spin, count=2)
    assert whirl.root_count.found == whirl.root_count.expected
    found = np.concatenate([whirl.forward.eigenvalue, whirl.backward.eigenvalue])
    wanted = np.concatenate(closed_form(AMB, spin, lag))
    # The oscillating roots (the overdamped ones are the controller's, checked below).
    wanted = wanted[np.abs(wanted.real) > 1e-6 * np.abs(wanted)]
    for root in found:
        nearest = wanted[np.argmin(np.abs(wanted - root))]
        # The shaft is not quite rigid: its stiffness 48 E I / L^3 ~ 7e14 N/m against
        # the bearings' 1e5-1e6 N/m shifts the roots by about 1e-9 (relative); 1e-7.
        assert abs(root - nearest) <= 1e-7 * abs(nearest), (root, nearest)
    assert found.size == 4
    # The integrators' slow real roots, overdamped: decay rates Re s = -Im omega.
    slow = np.sort(np.concatenate([w[np.abs(w) < 50.0] for w in closed_form(AMB, spin, lag)]))
    decay = np.sort(-whirl.overdamped_decay_rate)
    assert np.allclose(decay[: slow.size], np.sort(slow.imag), rtol=1e-6)


def test_a_spring_and_damper_equal_to_the_controller_at_a_root_has_that_root():
    """``Z(s_r) = k + s_r c`` with ``c = Im Z / Im s_r``, ``k = Re Z - c Re s_r``: the
    rotor on those two springs and dampers has the magnetic one's root ``s_r``
    (Friswell's flexible rotor on magnetic bearings of about 1 MN/m and 1000 N s/m)."""
    friswell = load_model(EXAMPLES / "friswell_5_9_1.toml")
    amb = MagneticBearing(ks=2e5, ki=50.0, kp=2.4e4, ki_ctrl=2e4, kd=20.0, tau=1e-4)
    rotor = dataclasses.replace(
        friswell, bearings=tuple(Bearing(b.x, amb=amb) for b in friswell.bearings)
    )
    roots = whirl_frequencies(rotor, 2000.0 * np.pi / 30, count=3)
    for root in (roots.forward.eigenvalue[1], roots.backward.eigenvalue[2]):
        s_r = 1j * root
        z = amb.impedance(s_r)
        c = z.imag / s_r.imag
        k = z.real - c * s_r.real
        passive = dataclasses.replace(
            friswell, bearings=tuple(Bearing(b.x, k=k, c=c) for b in friswell.bearings)
        )
        again = whirl_frequencies(passive, 2000.0 * np.pi / 30, count=3)
        found = np.concatenate([again.forward.eigenvalue, again.backward.eigenvalue])
        # Both converge to 1e-13 (relative); 1e-10.
        assert np.min(np.abs(found - root)) <= 1e-10 * abs(root), (root, found)


def test_equivalent_coefficients_are_rosss():
    """ROSS's ``k_eq = Re Z(j w)``, ``c_eq = Im Z(j w) / w``: for a PD controller
    ``-k_s + k_i k_p`` and ``k_i k_d`` at every frequency; with the filter and the
    integral the formulas written out here."""
    pd = MagneticBearing(ks=2e5, ki=50.0, kp=8e3, kd=6.0)
    w = np.array([10.0, 300.0, 3000.0])
    k, c = pd.equivalent(w)
    assert np.allclose(k, -2e5 + 50.0 * 8e3, rtol=1e-14)
    assert np.allclose(c, 50.0 * 6.0, rtol=1e-14)
    k, c = AMB.equivalent(w)
    tau = AMB.tau
    # kd j w / (1 + j w tau) = kd (w^2 tau + j w) / (1 + w^2 tau^2); kic / (j w) = -j kic / w
    k_hand = -AMB.ks + AMB.ki * (AMB.kp + AMB.kd * w**2 * tau / (1 + (w * tau) ** 2))
    c_hand = AMB.ki * (AMB.kd / (1 + (w * tau) ** 2) - AMB.ki_ctrl / w**2)
    assert np.allclose(k, k_hand, rtol=1e-13)
    assert np.allclose(c, c_hand, rtol=1e-13)


def test_the_controllers_poles_are_cleared():
    """``Delta`` times ``D(s)^2`` (one factor per bearing) is entire: finite and smooth
    through the integrator's pole at ``s = 0`` (``omega = 0``) and the filter's at
    ``s = -1/tau`` (``omega = j / tau``), where ``Z`` itself is infinite. Around each
    pole, at distances ``h`` and ``10 h`` (``h`` a thousandth of the distance to the
    nearest closed-loop root, 5 and 30 rad/s), ``Delta`` changes by about
    ``20 h / distance`` (2 %); an uncleared double pole would change it a hundredfold."""
    rotor = rigid_rotor()
    for pole, h in ((0.0, 5e-3), (1j / AMB.tau, 3e-2)):
        points = pole + h * np.array([1.0, -1.0, 1j, -1j, 10.0, -10j])
        values = characteristic(rotor, points, 0.0).log_si
        assert np.all(np.isfinite(values))
        spread = np.abs(np.exp(values - values[0]) - 1.0)
        assert spread.max() < 0.05


def test_unbalance_response_of_the_rigid_rotor():
    """The disk's synchronous response ``U Omega^2 / (-m Omega^2 + 2 Z(j Omega))``: the
    unbalance at the centre excites the translational mode alone."""
    rotor = rigid_rotor()
    speeds = np.array([50.0, 140.0, 400.0])
    response = unbalance_response(rotor, speeds, at=[SPAN / 2])
    U = MASS * 1e-5
    wanted = U * speeds**2 / (-MASS * speeds**2 + 2 * AMB.impedance(1j * speeds))
    assert np.allclose(response.W[:, 0], wanted, rtol=1e-7)


def test_an_amb_without_controller_is_refused_by_name():
    with pytest.raises(RotorbeamError, match="amb.*no controller.*unstable open loop") as caught:
        Bearing(0.0, amb={"ks": 2e5, "ki": 50.0})
    assert caught.value.path == "amb.amb" or caught.value.path.startswith("amb")
    with pytest.warns(RotorbeamWarning, match="static stiffness"):
        MagneticBearing(ks=2e5, ki=10.0, kp=1e3, kd=5.0)  # -ks + ki kp < 0, no integral
    with pytest.raises(RotorbeamError, match="cannot be combined with k"):
        Bearing(0.0, k=1e6, amb=AMB)
    with pytest.raises(RotorbeamError, match="ki"):
        MagneticBearing(ks=2e5, ki=0.0, kp=8e3)


def test_critical_speeds_are_refused_on_magnetic_bearings():
    with pytest.raises(RotorbeamError, match="magnetic bearings"):
        critical_speeds(rigid_rotor(), count=2, method="undamped")


def test_the_model_file_reads_and_writes_magnetic_bearings():
    text = dump_model(rigid_rotor())
    data = tomllib.loads(text)
    assert data["bearings"][0]["amb"]["ks"] == AMB.ks
    again = parse_model(data)
    assert again.bearings == rigid_rotor().bearings
