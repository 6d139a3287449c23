"""Figures of torsional results: what they draw is the result's data, in its units."""

from __future__ import annotations

import numpy as np

import rotorbeam as rb
from rotorbeam.display import DisplayUnits
from rotorbeam.torsion.plotting import mode_shapes_figure, train_axis

from conftest import EXAMPLES


def test_mode_shapes_figure_draws_the_shapes_and_loads():
    result = rb.torsional(EXAMPLES / "friswell_5_9_1.toml", count=2)
    figure = mode_shapes_figure(result, units=DisplayUnits(speed="Hz"))
    top, bottom = figure.axes
    lines = [line for line in top.get_lines() if line.get_label().startswith("1:")]
    np.testing.assert_array_equal(lines[0].get_ydata(), result.shape[0])
    texts = [t.get_text() for t in top.get_legend().get_texts()]
    assert texts[0] == f"1: {result.frequency[0] / (2 * np.pi):.5g} Hz"
    assert bottom.get_ylabel() == "torque [N m/rad]"
    assert result.plot().axes  # the result's own plot method


def test_train_axis_lays_shafts_end_to_end():
    x = np.array([0.0, 1.0, 0.0, 0.5])
    laid, spans = train_axis(x, np.array([1, 1, 2, 2]))
    gap = 0.06 * 1.5
    np.testing.assert_allclose(laid, [0.0, 1.0, 1.0 + gap, 1.5 + gap])
    assert spans == [(0.0, 1.0), (1.0 + gap, 1.5 + gap)]
