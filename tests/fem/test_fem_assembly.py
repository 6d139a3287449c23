"""Tests of rotorbeam.fem: the mesh, the degree-of-freedom bookkeeping and input checks.

The convergence theory and the closed forms are in fem_cases.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.errors import RotorbeamError
from rotorbeam.fem import (
    FEModel,
    dynamic_matrix,
    fe_model,
    synchronous_critical_speeds,
    unbalance_response,
)
from rotorbeam.layout import layout

from fem_cases import (
    paper_rotor,
    simply_supported,
)


def test_mesh_and_dof_bookkeeping():
    """Stations are nodes, fields are cut evenly, rigid supports lose their W (exact)."""
    rotor = paper_rotor()
    lay = layout(rotor)
    model = fe_model(rotor, elements_per_field=3, max_element_length=0.05)
    assert isinstance(model, FEModel)
    np.testing.assert_array_equal(model.x[model.station_node], lay.x)
    counts = np.diff(model.station_node)
    np.testing.assert_array_equal(counts, np.maximum(3, np.ceil(lay.length / 0.05 - 1e-9)))
    assert np.all(np.diff(model.x) <= 0.05 * (1 + 1e-12))
    assert model.n_dof == 2 * model.n_nodes  # no rigid support
    ss = fe_model(simply_supported(), elements_per_field=4)
    assert ss.n_dof == 2 * ss.n_nodes - 2
    assert ss.w_dof[0] == ss.w_dof[-1] == -1
    assert list(ss.dof_kind[:2]) == ["Psi", "W"]
    assert np.all(ss.dof_node[ss.w_dof[1:-1]] == np.arange(1, ss.n_nodes - 1))
    for matrix in (ss.K, ss.M, ss.Gp, ss.C):
        np.testing.assert_array_equal(matrix, matrix.T)
    # Total translational mass: rigid translation of the free model gives shaft + disks.
    free = fe_model(rotor, elements_per_field=2)
    translation = np.zeros(free.n_dof)
    translation[free.w_dof] = 1.0
    assert translation @ free.M @ translation == pytest.approx(rotor.mass, rel=1e-13)


def test_support_terms_of_fixed_supports_are_shared_read_only():
    """Supports that do not depend on the spin speed: the model's terms at its supported
    W are the layout's there, the same object at every spin, and read-only."""
    rotor = paper_rotor()
    model = fe_model(rotor, elements_per_field=2)
    terms = model.support_terms(0.0)
    assert model.support_terms(np.array([100.0, 900.0])) is terms
    expected = layout(rotor).support_terms(np.zeros(1))
    for name in ("kd", "kc", "cd", "cc", "md", "mc"):
        np.testing.assert_array_equal(
            getattr(terms, name), getattr(expected, name)[:, model.support_station]
        )
    with pytest.raises(ValueError):
        terms.cd[0, 0] = 0.0


def test_element_lengths_per_field():
    """One longest element per field: each field cut into the fewest equal elements no
    longer than its own bound (exact counts), and a scalar is the same bound everywhere."""
    rotor = paper_rotor()
    lay = layout(rotor)
    bounds = np.linspace(0.03, 0.09, lay.n_fields)
    model = fe_model(rotor, elements_per_field=1, max_element_length=bounds)
    counts = np.ceil(lay.length / bounds * (1 - 1e-12))
    np.testing.assert_array_equal(np.diff(model.station_node), counts)
    # Each field's element length, as its nodes are spaced (1e-12: round-off of x).
    np.testing.assert_allclose(model.field_element_length, lay.length / counts, rtol=1e-12)
    spacing = np.diff(model.x)
    for f in range(lay.n_fields):
        inside = spacing[model.station_node[f] : model.station_node[f + 1]]
        np.testing.assert_allclose(inside, model.field_element_length[f], rtol=1e-9)
    same = fe_model(rotor, elements_per_field=1, max_element_length=np.full(lay.n_fields, 0.05))
    np.testing.assert_array_equal(
        same.x, fe_model(rotor, elements_per_field=1, max_element_length=0.05).x
    )


def test_bad_input_raises_rotorbeam_error():
    """Options and arguments are checked."""
    rotor = simply_supported()
    for options in (
        {"elements_per_field": 0},
        {"elements_per_field": 2.0},
        {"max_element_length": 0.0},
        {"max_element_length": math.inf},
        {"max_element_length": np.array([0.1, -0.1])},
        {"max_element_length": np.array([0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1])},
    ):
        with pytest.raises(RotorbeamError, match="max_element_length|elements_per_field"):
            fe_model(rotor, **options)
    model = fe_model(rotor, elements_per_field=2)
    with pytest.raises(RotorbeamError):
        synchronous_critical_speeds(model, direction="sideways")
    with pytest.raises(RotorbeamError):
        unbalance_response(model, np.zeros(5), [100.0])
    with pytest.raises(RotorbeamError):
        unbalance_response(model, paper_rotor(), [100.0])
    with pytest.raises(RotorbeamError):
        dynamic_matrix(model, [math.nan], [0.0])
    with pytest.raises(RotorbeamError):
        unbalance_response(model, rotor, [100.0], direction="sideways")
