"""The critical speed map's search of every stiffness together against the search of
each stiffness on its own (critical_speeds, itself checked against closed forms and the
paper's tables), and the rise of every critical speed with the support stiffness."""

from __future__ import annotations

import numpy as np

import rotorbeam as rb
from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.map_search import forward_map
from rotorbeam.analysis.ucs import critical_speed_map, on_stiffness

from conftest import EXAMPLES


def test_together_equals_one_by_one():
    # Both refine the same exact roots to the root tolerance (1e-14 relative steps):
    # 1e-12 relative allows the few ulps by which two evaluation orders can differ.
    paper = rb.load_model(EXAMPLES / "kandouci2024.toml")
    stiffness = np.logspace(5, 10, 9)
    forward, certified = forward_map(on_stiffness, paper, stiffness, 4)
    assert certified.all()
    for i, k in enumerate(stiffness):
        alone = critical_speeds(on_stiffness(paper, k), count=4, method="undamped").forward
        np.testing.assert_allclose(forward[i], alone[:4], rtol=1e-12)
    # Every forward critical speed rises with the stiffness (module docstring).
    assert np.all(np.diff(forward, axis=0) > 0)


def test_map_with_rigid_supports_and_the_chain_solver():
    # k = inf is searched on its own (another layout), the chain solver (finite k only)
    # stiffness by stiffness: the kernel is the assembled solver's.
    paper = rb.load_model(EXAMPLES / "kandouci2024.toml")
    stiffness = [1e6, 1e8, np.inf]
    fused = critical_speed_map(paper, stiffness, count=3)
    chain = critical_speed_map(paper, stiffness[:2], count=3, solver="chain")
    # The chain's Delta loses digits to its growth (tests/solvers): 1e-9 relative.
    np.testing.assert_allclose(fused.forward[:2], chain.forward, rtol=1e-9)
    rigid = critical_speeds(on_stiffness(paper, np.inf), count=3, method="undamped").forward
    np.testing.assert_array_equal(fused.forward[2], rigid)
