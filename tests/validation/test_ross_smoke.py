"""Smoke test of the ROSS bridge: ROSS reproduces Friswell et al. example 5.9.1.

Friswell, Penny, Garvey & Lees, "Dynamics of Rotating Machines" (2010), example 5.9.1
(data in shared/validation/friswell_examples.md): the book's numbers come from a
six-element model, nodes every 0.25 m, so ROSS on the same mesh must print the same
digits. Marked ``ross`` (``python -m pytest -m ross`` runs it; the default run leaves it
out) and skipped, with the reason, when ROSS cannot be had here (see tools/ross_bridge.py).

One runner call does everything; numba's JIT is turned off in it, which only saves
ROSS's ~7 s compile of its whirl-orbit routine and changes no number.
"""

from __future__ import annotations

import cmath
import math

import pytest

from rotorbeam.model import Bearing, Disk, Material, Rotor, Segment

from ross_bridge import ensure_ross, ross_request, run_ross  # tools/, see conftest

pytestmark = pytest.mark.ross

RPM = math.pi / 30.0
SPEEDS = (0.0, 4000.0 * RPM)
#: Friswell et al. (2010), example 5.9.1, six-element model, rad/s.
BOOK = {
    0.0: (86.66, 86.66, 274.31, 274.31, 716.79, 716.79),
    4000.0 * RPM: (85.39, 87.80, 251.78, 294.71, 600.18, 827.08),
}
UNBALANCE_SPEED = 40.0  # rad/s, well below the first critical speed (~86 rad/s)
UNBALANCE_PHASE = 0.7  # rad


def _disk(x: float, outer: float, *, rho: float, eccentricity: float = 0.0) -> Disk:
    """Friswell's 70 mm wide steel disk with a 50 mm bore."""
    width, bore = 0.07, 0.05
    mass = rho * math.pi * width * (outer**2 - bore**2) / 4.0
    jp = mass * (outer**2 + bore**2) / 8.0
    jd = jp / 2.0 + mass * width**2 / 12.0
    return Disk(x=x, mass=mass, Jd=jd, Jp=jp, eccentricity=eccentricity, phase=UNBALANCE_PHASE)


def friswell_591() -> Rotor:
    steel = Material(E=211e9, G=81.2e9, rho=7810.0, name="steel")
    return Rotor(
        segments=(Segment(length=1.5, diameter=0.05, material=steel),),
        disks=(
            _disk(0.5, 0.28, rho=steel.rho, eccentricity=1e-4),
            _disk(1.0, 0.35, rho=steel.rho),
        ),
        bearings=(Bearing(x=0.0, k=1e6), Bearing(x=1.5, k=1e6)),
        name="Friswell 5.9.1",
    )


@pytest.fixture(scope="module")
def ross_result() -> tuple[Rotor, dict]:
    python, reason = ensure_ross()
    if python is None:
        pytest.skip(f"ROSS unavailable: {reason}")
    rotor = friswell_591()
    tasks = [
        {"kind": "modal", "speeds": list(SPEEDS), "modes": 6},
        {"kind": "unbalance", "speeds": [UNBALANCE_SPEED], "positions": [0.5, 1.0]},
    ]
    request = ross_request(rotor, tasks, elements_per_segment=6, disable_jit=True)
    return rotor, run_ross(request, timeout=300, python=python)


def test_mesh_and_model_match_the_book(ross_result):
    rotor, result = ross_result
    assert result["ross_version"].startswith("3.1.")
    mesh = result["mesh"]
    assert mesh["nodes_x"] == pytest.approx([0.25 * i for i in range(7)], abs=1e-12)
    assert mesh["disk_nodes"] == [2, 4]
    assert mesh["bearing_nodes"] == [0, 6]
    # ROSS's default shear coefficient is Cowper's, the one rotorbeam uses.
    assert mesh["kappa"] == pytest.approx([rotor.segments[0].kappa] * 6, rel=1e-12)


def test_ross_reproduces_friswell_591_six_element_frequencies(ross_result):
    _, result = ross_result
    modal = result["tasks"][0]
    for entry in modal["speeds"]:
        frequencies = [mode["wd"] for mode in entry["modes"]]
        book = BOOK[entry["speed"]]
        # to the printed digits: within half a unit of the last printed decimal
        assert all(abs(f - b) <= 0.005 for f, b in zip(frequencies, book, strict=True)), (
            entry["speed"],
            frequencies,
            book,
        )
        assert all(mode["wn"] == pytest.approx(mode["wd"]) for mode in entry["modes"])
    at_speed = modal["speeds"][1]["modes"]
    # gyroscopic split: the lower of each pair whirls backward, the upper forward
    assert [mode["whirl"] for mode in at_speed] == ["backward", "forward"] * 3
    # ROSS's torsional mode (about 650 rad/s) is kept apart from the lateral modes
    assert any(other["type"] == "torsional" for other in modal["speeds"][0]["other_modes"])


def test_unbalance_response_follows_rotorbeam_convention(ross_result):
    rotor, result = ross_result
    response = result["tasks"][1]
    assert response["speeds"] == [UNBALANCE_SPEED]
    for position in response["positions"]:
        forward = complex(*position["W_forward"][0])
        backward = complex(*position["W_backward"][0])
        # isotropic rotor: pure forward whirl; below the first critical speed the
        # undamped response is in phase with the unbalance m e exp(j phase)
        assert abs(backward) <= 1e-9 * abs(forward)
        assert abs(forward) > 0.0
        assert cmath.phase(forward) == pytest.approx(cmath.phase(rotor.disks[0].unbalance))
        assert position["amplitude"][0] == pytest.approx(abs(forward))
