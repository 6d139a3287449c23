"""The one CSV writer of the report's data files (rotorbeam.results.columns): its cell
rules against hand-written expected text, and values taken from a result's DataSpec."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.results.columns import spec_values, stacked, write_columns, write_rows
from rotorbeam.results.tabular import DataSpec, Variable


def test_cells_exact_floats_empty_nan_inf_flags_text_and_scalars(tmp_path):
    path = write_columns(
        tmp_path / "a.csv",
        [
            ("x [m]", np.array([0.1 + 0.2, math.nan, math.inf, -math.inf])),
            ("n", np.array([1, 2, 3, 4])),
            ("flag", np.array([True, False, True, False])),
            ("what", np.array(["a", "b, c", "", "d"])),
            ("mixed", np.array([None, 1.5, "x", True], dtype=object)),
            ("same", np.asarray("F1")),  # a scalar fills every row
        ],
    )
    assert path.read_text(encoding="utf-8") == (
        "x [m],n,flag,what,mixed,same\n"
        "0.30000000000000004,1,true,a,,F1\n"
        ',2,false,"b, c",1.5,F1\n'
        "inf,3,true,,x,F1\n"
        "-inf,4,false,d,true,F1\n"
    )
    # Rows of values are written by the same rules.
    rows = write_rows(tmp_path / "b.csv", ["x", "flag"], [(math.nan, True), (0.5, None)])
    assert rows.read_text(encoding="utf-8") == "x,flag\n,true\n0.5,\n"


def test_columns_of_different_lengths_are_refused_and_nothing_is_written(tmp_path):
    with pytest.raises(ValueError, match="rows"):
        write_columns(tmp_path / "c.csv", [("a", np.arange(3)), ("b", np.arange(2))])
    assert list(tmp_path.iterdir()) == []


def test_stacked_blocks_fill_their_scalars():
    columns = stacked(
        [
            [("mode", np.asarray(1)), ("x", np.array([0.0, 1.0]))],
            [("mode", np.asarray(2)), ("x", np.array([0.5, 1.5, 2.5]))],
        ]
    )
    assert [h for h, _ in columns] == ["mode", "x"]
    assert columns[0][1].tolist() == [1, 1, 2, 2, 2]
    assert columns[1][1].tolist() == [0.0, 1.0, 0.5, 1.5, 2.5]
    with pytest.raises(ValueError, match="same columns"):
        stacked([[("a", np.asarray(1))], [("b", np.asarray(1))]])


def test_spec_values_take_one_index_along_a_dimension_and_read_attributes():
    values = np.arange(6.0).reshape(2, 3)  # over (speed, position)
    spec = DataSpec(
        title="t",
        dims=("speed", "position"),
        coords={"speed": Variable(("speed",), np.array([1.0, 2.0]), "rad/s")},
        data={"a": Variable(("speed", "position"), values, "m")},
        attrs={"solver": "assembled"},
    )
    assert spec_values(spec, "a", position=1).tolist() == [1.0, 4.0]
    assert spec_values(spec, "a", speed=1, position=2) == 5.0
    assert spec_values(spec, "speed").tolist() == [1.0, 2.0]
    assert spec_values(spec, "solver") == "assembled"
    with pytest.raises(KeyError, match="nothing"):
        spec_values(spec, "nothing")
