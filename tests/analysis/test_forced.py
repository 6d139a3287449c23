"""Harmonic forces ([[forces]], rotorbeam.analysis.forced) against the FRF and the unbalance."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.forced import forced_response
from rotorbeam.forces import Force

from rotors import stepped_rotor

OUT = [0.1, 0.5, 0.85]


def without_unbalance(rotor: rb.Rotor) -> rb.Rotor:
    disks = tuple(dataclasses.replace(d, eccentricity=0.0) for d in rotor.disks)
    return dataclasses.replace(rotor, disks=disks)


@pytest.mark.parametrize("anisotropic", [True, False])
def test_a_forward_force_at_1x_is_an_unbalance(anisotropic):
    rotor = stepped_rotor(anisotropic=anisotropic)
    speed = 1400.0
    forces = [
        Force(d.x, abs(d.unbalance) * speed**2, "forward", np.angle(d.unbalance), harmonic=1)
        for d in rotor.disks
    ]
    pushed = forced_response(without_unbalance(rotor), [speed], at=OUT, forces=forces)
    unbalanced = rb.unbalance_response(rotor, [speed], at=OUT)
    scale = np.abs(unbalanced.y).max()
    # Two paths through the same exact equations (the forces' harmonic solve, the
    # unbalance solver): round-off, 1e-9 of the amplitude.
    np.testing.assert_allclose(pushed.y[:, 0], unbalanced.y, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(pushed.z[:, 0], unbalanced.z, rtol=0, atol=1e-9 * scale)
    assert pushed.components == ("1x",)
    # With the unbalance on as well, the two add as phasors (one component).
    both = forced_response(rotor, [speed], at=OUT, forces=forces)
    np.testing.assert_allclose(both.y[:, 0], 2 * unbalanced.y, rtol=0, atol=2e-9 * scale)


@pytest.mark.parametrize("direction", ["y", "z", "forward", "backward"])
def test_forces_at_any_harmonic_are_the_frf_times_their_phasors(direction):
    rotor = without_unbalance(stepped_rotor())
    speeds = np.array([200.0, 900.0, 1700.0])
    force = Force(0.62, 35.0, direction, 0.7, harmonic=2.5)
    response = forced_response(rotor, speeds, at=OUT, forces=[force])
    c = 35.0 * np.exp(0.7j)
    # The phasors of f_y and f_z (docs/frf.md): fixed ones directly, rotating ones
    # from f_y + j f_z = c exp(+-j omega t).
    fy, fz = {
        "y": (c, 0),
        "z": (0, c),
        "forward": (c, -1j * c),
        "backward": (np.conj(c), 1j * np.conj(c)),
    }[direction]
    for k, speed in enumerate(speeds):
        H = rb.frf(
            rotor,
            speed=speed,
            inputs=[(0.62, "y"), (0.62, "z")],
            outputs=OUT,
            frequencies=[2.5 * speed],
        )
        y = H.y[0, :, 0] * fy + H.y[0, :, 1] * fz
        z = H.z[0, :, 0] * fy + H.z[0, :, 1] * fz
        scale = np.abs(np.concatenate([y, z])).max()
        np.testing.assert_allclose(response.y[k, 0], y, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(response.z[k, 0], z, rtol=0, atol=1e-10 * scale)
    np.testing.assert_array_equal(response.frequency[:, 0], 2.5 * speeds)


def test_components_at_different_frequencies_and_their_amplitude():
    rotor = stepped_rotor()
    speeds = np.linspace(100.0, 2000.0, 5)
    forces = [Force(0.62, 20.0, "y", harmonic=2), Force(0.3, 5.0, "z", frequency=314.0)]
    response = forced_response(rotor, speeds, at=OUT, forces=forces)
    assert response.components == ("1x", "2x", "314 rad/s")
    np.testing.assert_array_equal(response.frequency[:, 2], 314.0)
    # The amplitude is the sum of the components' semi-major axes, each from A and B.
    unbalanced = rb.unbalance_response(rotor, speeds, at=OUT)
    np.testing.assert_allclose(response.major[:, 0], unbalanced.major, rtol=1e-9)
    np.testing.assert_allclose(response.amplitude, response.major.sum(axis=1))
    assert len(response.to_dataframe()) == 5 * 3 * 3


def test_forces_from_a_model_file(tmp_path):
    text = (
        "[materials.steel]\nE = 210e9\nnu = 0.3\nrho = 7800\n"
        '[[segments]]\nlength = 1.0\ndiameter = 0.05\nmaterial = "steel"\n'
        "[[bearings]]\nx = 0.0\nk = 1e7\n[[bearings]]\nx = 1.0\nk = 1e7\n"
        '[[forces]]\nx = "300 mm"\namplitude = "0.1 kN"\ndirection = "backward"\nphase = "90 deg"\n'
        "harmonic = 2\n"
        '[[forces]]\nx = 0.5\namplitude = 10\nfrequency = "50 Hz"\n'
    )
    path = tmp_path / "forced.toml"
    path.write_text(text)
    rotor = rb.load_model(path)
    first, second = rotor.forces
    assert (first.x, first.amplitude, first.direction, first.harmonic) == (
        0.3,
        100.0,
        "backward",
        2.0,
    )
    assert first.phase == pytest.approx(np.pi / 2)
    assert second.frequency == pytest.approx(100 * np.pi) and second.direction == "y"
    path.write_text(rb.dump_model(rotor))
    assert rb.load_model(path).forces == rotor.forces
    # Refused by name: a rotating force at harmonic 0, both or neither of harmonic and
    # frequency, an unknown direction, a position off the shaft.
    for bad, replacement, message in [
        ("harmonic = 2\n", "harmonic = 0\n", "forces[1].harmonic = 0: a static force"),
        ("harmonic = 2\n", "harmonic = 2\nfrequency = 3\n", "forces[1].harmonic = 2: give either"),
        ('direction = "backward"', 'direction = "sideways"', "forces[1].direction = 'sideways'"),
        ('x = "300 mm"', "x = 3.0", "forces[1].x = 3.0: is off the shaft"),
    ]:
        path.write_text(text.replace(bad, replacement, 1))
        with pytest.raises(rb.RotorbeamError) as error:
            rb.load_model(path)
        assert message in str(error.value)


def test_positions_off_the_shaft_are_refused():
    rotor = stepped_rotor()
    force = Force(0.62, 1.0, "y", harmonic=2)
    with pytest.raises(rb.RotorbeamError, match=r"at\[2\] = 1.5: is off the shaft"):
        forced_response(rotor, [100.0], at=[0.2, 1.5], forces=[force], unbalance=False)


def test_nothing_to_drive_is_refused():
    with pytest.raises(rb.RotorbeamError, match="nothing drives the rotor"):
        forced_response(without_unbalance(stepped_rotor()), [100.0])
