"""RootCount says "not checked" with None (never a sentinel number), and the
direction accessors refuse a name they do not hold."""

from __future__ import annotations

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.results import NOT_CHECKED, RootCount


def test_root_count_complete_checked_and_not_checked():
    assert RootCount(3, 3).complete is True and RootCount(3, 3).checked
    assert RootCount(2, 3).complete is False
    assert NOT_CHECKED == RootCount(None, None)
    assert NOT_CHECKED.complete is None and not NOT_CHECKED.checked
    found, expected = NOT_CHECKED  # still a pair
    assert found is None and expected is None


def test_an_unchecked_whirl_says_none(paper_rotor):
    whirl = rb.whirl_frequencies(paper_rotor, 400.0, count=2, check=False)
    assert whirl.root_count == (None, None) and whirl.root_count.complete is None
    checked = rb.whirl_frequencies(paper_rotor, 400.0, count=2)
    assert checked.root_count.complete is True


def test_direction_accessors_refuse_an_unknown_name(paper_rotor):
    critical = rb.critical_speeds(paper_rotor, count=2)
    assert np.array_equal(critical.direction("backward"), critical.backward)
    with pytest.raises(RotorbeamError, match="'sideways' is not one of 'forward', 'backward'"):
        critical.direction("sideways")
    with pytest.raises(RotorbeamError, match="'Forward'"):
        critical.log_dec("Forward")
    whirl = rb.whirl_frequencies(paper_rotor, 400.0, count=2)
    assert whirl.direction("mixed") is whirl.mixed  # once silently the backward set
    with pytest.raises(RotorbeamError, match="'up' is not one of"):
        whirl.direction("up")
