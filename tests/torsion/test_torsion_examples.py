"""The torsion examples run, and the documentation's snippet holds."""

from __future__ import annotations

import math

import numpy as np

import rotorbeam as rb

from conftest import EXAMPLES


def test_the_train_example_loads_and_is_complete():
    train = rb.load_train(EXAMPLES / "torsion" / "train.toml")
    assert [s.name for s in train.shafts] == ["motor", "bull gear", "pinion and impeller"]
    # The operating range is the motor's [machine] min_speed and mcs.
    assert train.operating_range == (1480 * math.pi / 30, 1500 * math.pi / 30)
    result = rb.torsional(train, count=6)
    assert result.root_count.complete and result.rigid_modes == 1
    diagram = rb.torsion.interference_diagram(train, count=6)
    assert diagram.margin.shape == (len(diagram.labels), 6)
    # The mesh order: 87 teeth on the bull gear, which turns at the motor's speed.
    assert "mesh gears[1] (87x bull gear)" in diagram.labels
    np.testing.assert_allclose(diagram.factor[diagram.labels.index("1x pinion and impeller")], 3.0)
    frame = result.to_dataframe()
    assert list(frame.index) == list(range(1, 7)) and frame.attrs["units"]["frequency"] == "rad/s"
