"""How numbers and names read in labels (rotorbeam.labels), against hand-written text."""

from __future__ import annotations

import numpy as np

from rotorbeam.labels import axes_text, branch_labels, length_scale, plain_number, si_prefixed


def test_branch_labels_count_mixed_branches():
    assert branch_labels(["forward", "mixed", "backward", "forward", "mixed"]) == [
        "F1",
        "M1",
        "B1",
        "F2",
        "M2",
    ]


def test_orbit_semi_axes_stay_in_a_chosen_unit():
    # Default (µm): the text switches to nm or mm by size; a chosen unit is kept.
    assert axes_text(0.455, 0.4) == "455 × 400 nm"
    assert axes_text(0.455, 0.4, "µm", chosen=True) == "0.455 × 0.4 µm"
    assert axes_text(2.5, 1.0, "mil") == "2.5 × 1 mil"
    assert axes_text(2500.0, 1000.0) == "2.5 × 1 mm"


def test_plain_numbers_have_no_exponent_where_people_write_none():
    assert plain_number(10690.2) == "10690" and plain_number(440.31) == "440.3"
    assert plain_number(0.0123) == "0.0123"
    assert plain_number(2.5e8) == "2.5e+08"


def test_length_scale_and_prefixes_follow_the_size():
    # The largest finite magnitude decides (NaN ignored); the boundaries are inclusive.
    assert length_scale(np.array([-2e-3, 1e-6])) == (1e3, "mm")
    assert length_scale(np.array([1e-6, np.nan])) == (1e6, "µm")
    assert length_scale(np.zeros(3)) == (1e6, "µm")
    assert length_scale(5e-9) == (1e9, "nm")
    assert si_prefixed(np.array([3e6, -1e5]), "N/m") == (1e-6, "MN/m")
    assert si_prefixed(np.array([2.5e9]), "N/m") == (1e-9, "GN/m")
    assert si_prefixed(np.array([999.0]), "kg") == (1.0, "kg")
