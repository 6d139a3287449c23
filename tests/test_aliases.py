"""The old attribute names read the new ones (kept for merging; to be removed)."""

from __future__ import annotations

import importlib

import numpy as np

import rotorbeam as rb
from rotorbeam.aliases import ALIASES
from rotorbeam.fem.eigen import WhirlEigenvalues


def test_every_alias_is_a_read_only_property_of_its_new_name():
    for module, cls, old, new in ALIASES:
        kind = getattr(importlib.import_module(module), cls)
        alias = getattr(kind, old)
        assert isinstance(alias, property) and alias.fset is None, (cls, old)
        assert new in alias.__doc__


def test_aliases_return_the_new_values(paper_rotor):
    whirl = rb.whirl_frequencies(paper_rotor, 300.0, count=2)
    assert whirl.spin is whirl.speed
    assert whirl.overdamped is whirl.overdamped_decay_rate
    found, expected = whirl.counted
    assert (found, expected) == whirl.root_count and whirl.root_count.complete
    critical = rb.critical_speeds(paper_rotor, count=2)
    assert critical.checked is critical.root_count
    assert all(count.found == count.expected for count in critical.checked.values())
    values = rb.characteristic(paper_rotor, np.array([100.0]), np.array([5.0]))
    assert values.spin is values.speed
    assert values.speed[0] == 5.0


def test_finite_element_eigenvalues_speak_the_same_words():
    # s = -1 + 10 j: frequency |Im s| = 10 rad/s, log dec -2 pi Re(s) / |Im s| = pi / 5
    # (by hand); the old names give the same arrays.
    roots = WhirlEigenvalues(speed=3.0, s=np.array([-1.0 + 10.0j]))
    assert roots.spin == roots.speed == 3.0
    assert roots.frequency[0] == 10.0
    assert roots.log_dec[0] == np.pi / 5
    assert np.array_equal(roots.log_decrement, roots.log_dec)
    assert np.array_equal(roots.natural_frequency, roots.frequency)
