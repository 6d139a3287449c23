"""Foundations given by measured receptances (rotorbeam.foundation).

The "measurement" is written here from a known pedestal, ``H = (K_p - omega^2 M_p +
j omega C_p)^-1`` on a grid of frequencies: at the grid's frequencies the unbalance
response with the receptance table must equal the response with that pedestal (checked
itself against a finite-element reference in tests/test_pedestal.py), between them to
the interpolation's error.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rotorbeam.analysis.pedestals import pedestal_response
from rotorbeam.analysis.response import unbalance_response
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.foundation import Foundation
from rotorbeam.io import dump_model, load_model, parse_model
from rotorbeam.pedestal import Pedestal

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PEDESTAL = Pedestal(mass=30.0, kyy=5e6, kzz=2e6, kyz=3e5, kzy=3e5, cyy=1000.0, czz=1500.0)


def measured(frequencies):
    k, c, m = PEDESTAL.matrices()
    w = np.asarray(frequencies)[:, None, None]
    H = np.linalg.inv(k - w**2 * m + 1j * w * c)
    pairs = {
        key: [[v.real, v.imag] for v in H[:, i, j]]
        for key, (i, j) in {"hyy": (0, 0), "hyz": (0, 1), "hzy": (1, 0), "hzz": (1, 1)}.items()
    }
    return Foundation(frequencies=tuple(frequencies), **pairs)


@pytest.fixture(scope="module")
def friswell():
    return load_model(EXAMPLES / "friswell_5_9_1.toml")


def test_response_on_a_receptance_table_equals_the_pedestal(friswell):
    grid = np.linspace(10.0, 900.0, 400)
    on_table = dataclasses.replace(
        friswell,
        bearings=tuple(
            dataclasses.replace(b, foundation=measured(grid)) for b in friswell.bearings
        ),
    )
    on_pedestal = dataclasses.replace(
        friswell, bearings=tuple(b.with_pedestal(PEDESTAL) for b in friswell.bearings)
    )
    # At the table's own frequencies: the same Z_eff written two ways (Z_b (I + H Z_b)^-1
    # and Z_b (Z_b + Z_p)^-1 Z_p), equal to round-off (1e-9 of the largest amplitude).
    speeds = grid[::37]
    a = unbalance_response(on_table, speeds)
    b = unbalance_response(on_pedestal, speeds)
    scale = np.abs(b.W).max() + np.abs(b.W_backward).max()
    assert np.allclose(a.W, b.W, rtol=0, atol=1e-9 * scale)
    assert np.allclose(a.W_backward, b.W_backward, rtol=0, atol=1e-9 * scale)
    # Between them: PCHIP of a smooth curve on a 2.2 rad/s grid; the response near the
    # pedestal's resonances (about 250 and 450 rad/s) is the most sensitive: 1e-4.
    between = 0.5 * (grid[10:-10:23] + grid[11:-9:23])
    a = unbalance_response(on_table, between)
    b = unbalance_response(on_pedestal, between)
    assert np.allclose(a.W, b.W, rtol=0, atol=1e-4 * scale)


def test_roots_need_a_modal_fit(friswell):
    rotor = dataclasses.replace(
        friswell,
        bearings=tuple(
            dataclasses.replace(b, foundation=measured([10.0, 100.0, 1000.0]))
            for b in friswell.bearings
        ),
    )
    with pytest.raises(RotorbeamError, match=r"bearings\[1\]\.foundation.*modal fit"):
        whirl_frequencies(rotor, 0.0)


def test_a_table_that_does_not_cover_the_speeds_is_warned_about_by_name(friswell):
    rotor = dataclasses.replace(
        friswell,
        bearings=tuple(
            dataclasses.replace(b, foundation=measured([10.0, 100.0, 200.0]), name=f"N{i}")
            for i, b in enumerate(friswell.bearings)
        ),
    )
    with pytest.warns(RotorbeamWarning, match="frequencies outside its foundation") as caught:
        unbalance_response(rotor, [150.0, 300.0])
    names = {str(w.message).split(":")[0] for w in caught}
    assert names == {"N0", "N1"}


def test_bad_tables_are_refused_by_name():
    with pytest.raises(RotorbeamError, match="frequencies.*strictly increasing"):
        Foundation(frequencies=(10.0, 5.0), hyy=[[1e-6, 0.0]] * 2, hzz=[[1e-6, 0.0]] * 2)
    with pytest.raises(RotorbeamError, match=r"hzz.*2 \[real, imaginary\] pairs"):
        Foundation(frequencies=(1.0, 5.0), hyy=[[1e-6, 0.0]] * 2, hzz=[[1e-6, 0.0]])
    with pytest.raises(RotorbeamError, match="singular"):
        Foundation(frequencies=(1.0, 5.0), hyy=[[1e-6, 0.0]] * 2, hzz=[[0.0, 0.0]] * 2)


def test_the_model_file_round_trip(friswell):
    rotor = dataclasses.replace(
        friswell,
        bearings=tuple(
            dataclasses.replace(b, foundation=measured([10.0, 100.0, 1000.0]))
            for b in friswell.bearings
        ),
    )
    again = parse_model(tomllib.loads(dump_model(rotor)))
    assert again.bearings == rotor.bearings


def test_pedestal_response_is_refused_without_pedestals(friswell):
    with pytest.raises(RotorbeamError, match="no bearing stands on a pedestal"):
        pedestal_response(friswell, [100.0])
