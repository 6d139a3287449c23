"""Damped critical speeds on anisotropic, cross-coupled supports (the doubled Delta):
the finite-element crossings refined on the exact Delta against two independent
references, the older path (Newton's method followed as the damping is switched on, and
the exact whirl branches' crossings of a Campbell diagram) and the dense finite-element
model's whirl roots at each critical speed."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

import rotorbeam as rb
import rotorbeam.analysis.critical as critical
from rotorbeam.analysis.anisotropic import crossing_roots
from rotorbeam.analysis.characteristic import prepared
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.layout import layout

from conftest import EXAMPLES
from rotors import anisotropic_rotor

# The steam turbine's tables end at 14000 rpm; count=4 searches to 50000 rpm, where the
# end rows are held (which warns), and reports the modes it could not follow.
pytestmark = pytest.mark.filterwarnings("ignore::rotorbeam.RotorbeamWarning")

RPM = math.pi / 30


def constant_turbine() -> rb.Rotor:
    """The steam turbine on constant bearings: each the row of its table at 9000 rpm."""
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    bearings = []
    for b in turbine.bearings:
        speeds, table = b.table()
        k, c, m = table[int(np.searchsorted(speeds, 9000 * RPM, side="right")) - 1]
        values = {
            f"{kind}{p}{q}": float(matrix[i, j])
            for kind, matrix in (("k", k), ("c", c), ("m", m))
            for i, p in enumerate("yz")
            for j, q in enumerate("yz")
        }
        bearings.append(rb.Bearing(b.x, name=b.name, **values))
    return dataclasses.replace(turbine, bearings=tuple(bearings))


def all_roots(result: rb.CriticalSpeeds) -> np.ndarray:
    """Every damped critical speed of ``result`` as ``Omega + j eta``, sorted by speed."""
    speed = np.concatenate([result.forward, result.backward])
    dec = np.concatenate([result.forward_log_dec, result.backward_log_dec])
    order = np.argsort(speed)
    return (speed + 1j * dec * speed / (2 * np.pi))[order]


def older_path(rotor: rb.Rotor, monkeypatch, **options) -> rb.CriticalSpeeds:
    """``critical_speeds`` without the finite-element crossings (the homotopy and the
    exact Campbell diagram's crossings instead)."""
    with monkeypatch.context() as patched:
        patched.setattr(critical, "crossing_roots", lambda *args, **kwargs: None)
        return rb.critical_speeds(rotor, **options)


def test_the_crossings_alone_find_the_roots_newtons_method_reaches():
    # On the paper's rotor on anisotropic, cross-coupled supports Newton's method from
    # every undamped critical speed reaches its damped root (the crossings are then not
    # needed): the crossings on their own, refined on the exact Delta, find each of
    # those roots again (1e-9 relative: both refined to 1e-12) and nothing spurious
    # below the highest (every refined crossing is one of them).
    rotor = anisotropic_rotor()
    top = 3500.0  # rad/s: 4 + 4 roots and more
    expected = all_roots(rb.critical_speeds(rotor, max_speed=top))
    assert expected.size >= 8
    speed, eta, ok = crossing_roots(rotor, prepared(layout(rotor), "assembled"), top)
    assert ok.all()
    found = (speed + 1j * eta)[speed <= top]
    for root in expected:
        assert np.min(np.abs(found - root)) <= 1e-9 * abs(root), root
    for root in found:
        assert np.min(np.abs(expected - root)) <= 1e-9 * abs(root), root


@pytest.mark.parametrize(
    "make", [anisotropic_rotor, constant_turbine], ids=["paper-anisotropic", "turbine-constant"]
)
def test_the_crossings_find_every_root_the_older_path_finds(make, monkeypatch):
    # Two independent searches of the same roots of the exact Delta, each refined by
    # Newton's method to 1e-12: the same speeds and decay rates to 1e-9 relative (the
    # refinement's own reach, far below any physical tolerance).
    rotor = make()
    new = all_roots(rb.critical_speeds(rotor, count=4))
    old = all_roots(older_path(rotor, monkeypatch, count=4))
    for root in old:
        assert np.min(np.abs(new - root)) <= 1e-9 * abs(root), root
    assert new.size == old.size


def test_the_turbine_on_its_tables_gains_the_two_journal_modes_the_older_path_missed(
    monkeypatch,
):
    # On its tables the older path followed 8 Campbell branches and missed the two
    # heavily damped journal modes near 390 rpm (below the tables, the 500 rpm row held);
    # every root it did find is found again (1e-9, as above).
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    new = all_roots(rb.critical_speeds(turbine, count=4))
    old = all_roots(older_path(turbine, monkeypatch, count=4))
    for root in old:
        assert np.min(np.abs(new - root)) <= 1e-9 * abs(root), root
    low = new[new.real < 500 * RPM]
    assert low.size == 2 and np.all(2 * np.pi * low.imag / low.real > 5)  # log dec > 5


def test_each_damped_critical_speed_is_a_whirl_root_of_the_finite_element_model():
    # The dense doubled finite-element model (4 elements per field) at each critical
    # speed's spin has the whirl root omega = Omega + j eta: the mesh error of these
    # modes, measured at most 2e-4 relative; tolerance 1e-3.
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    roots = all_roots(rb.critical_speeds(turbine, max_speed=1.25 * 10395 * RPM))
    assert roots.size >= 3
    model = fe_model(layout(turbine), elements_per_field=4)
    for root in roots:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rb.RotorbeamWarning)
            omega = whirl_eigenvalues(model, root.real).omega
        assert np.min(np.abs(omega - root)) <= 1e-3 * abs(root), root
