"""ROSS 3.1.0 on the hand-written ROSS files and on a file rotorbeam exports.

Runs ROSS (``-m ross``; skipped with the reason where ROSS cannot be had, see
tools/ross_bridge.py): ``Rotor.load`` of each file, ``Rotor.refine`` into 8 and 16
elements an interval, ``run_modal``, against rotorbeam's exact roots of the same file
read by :mod:`rotorbeam.readers.ross`. This is what shows the reader reads a file as ROSS
does (the same geometry, materials, layers, disks and bearing tables, axes mapped) and
that ROSS loads what the writer writes.

Tolerances. ROSS's error is ``C2 h^2 + O(h^4)``, so ``(4 f_16 - f_8) / 3`` cancels the
h^2 term; 1e-6 relative on the damped frequencies leaves room for the O(h^4) remainder
on these short coarse files (measured: at most 2.0e-7, layer.toml) while any modelling difference (a
mapped axis, a layer, a disk) shows at 1e-3 or more. Log decrements: 1e-5 absolute.
The exported file: ROSS within 1e-4 on the file's own mesh (the writer's tolerance).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.readers.ross import read_ross
from rotorbeam.writers.ross import write_ross

from ross_bridge import RossUnavailable, run_ross  # tools/, see conftest

pytestmark = pytest.mark.ross

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"
SPEED = 500.0


def exact(rotor: rb.Rotor) -> list[tuple[float, float]]:
    whirl = rb.whirl_frequencies(rotor, SPEED, count=2)
    roots = []
    for found in (whirl.forward, whirl.backward, whirl.mixed, whirl.planar):
        roots += list(zip(found.frequency, found.log_dec, strict=True))
    return sorted(roots)


def ross_modes(path: Path, subdivisions: list[int]) -> list[list[dict]]:
    try:
        result = run_ross(
            {"file": str(path), "speed": SPEED, "modes": 6, "subdivisions": subdivisions},
            timeout=1800.0,
        )
    except RossUnavailable as error:
        pytest.skip(str(error))
    return [mesh["modal"]["modes"] for mesh in result["meshes"]]


def nearest(modes: list[dict], frequency: float) -> dict:
    return min(modes, key=lambda mode: abs(mode["wd"] - frequency))


@pytest.mark.parametrize("name", ["simple.toml", "layer.toml", "bearing_table.toml"])
def test_ross_reads_the_hand_written_files_as_rotorbeam_does(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)  # an unstable mode of the file
        ours = exact(read_ross(DATA / name).rotor)
    coarse, fine = ross_modes(DATA / name, [8, 16])
    for frequency, log_dec in ours:
        a, b = nearest(coarse, frequency), nearest(fine, frequency)
        extrapolated = (4 * b["wd"] - a["wd"]) / 3
        assert abs(extrapolated - frequency) <= 1e-6 * frequency, (name, frequency, a, b)
        dec = (4 * b["log_dec"] - a["log_dec"]) / 3
        assert abs(dec - log_dec) <= 1e-5, (name, log_dec, a, b)


def test_ross_loads_the_exported_file_within_its_tolerance(tmp_path):
    with warnings.catch_warnings():
        # bearing_table.toml's cross-coupling leaves a forward mode unstable at 500 rad/s
        # (warned): the comparison holds all the same.
        warnings.simplefilter("ignore", RotorbeamWarning)
        rotor = read_ross(DATA / "bearing_table.toml").rotor
        ours = exact(rotor)
    path = tmp_path / "exported.toml"
    write_ross(rotor, path, tolerance=1e-4)
    (modes,) = ross_modes(path, [1])
    for frequency, _ in ours:
        assert abs(nearest(modes, frequency)["wd"] - frequency) <= 1e-4 * frequency
    assert np.isfinite(frequency)
