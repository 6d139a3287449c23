"""ROSS 3.1.0's 14-support compressor: rotorbeam's exact whirl against ROSS's refined meshes.

Reference: ROSS 3.1.0's damped whirl of its own ``compressor_example.toml`` at 1000 rad/s
on the file's mesh and on ``Rotor.refine`` into 2, 4 and 8 elements an interval
(``data/ross_compressor_1000.csv``), and on the file rotorbeam exports
(``data/ross_compressor_exported_1000.csv``); how they were obtained in
``data/ross_compressor.md``. Marked ``ross`` (it needs the compressor file from ROSS's
installation, see tools/ross_bridge.py; it does not run ROSS): skipped, with the
reason, where ROSS is not installed.

Tolerances. ROSS's error is ``C2 h^2 + O(h^4)``: each halving of its elements must
divide its distance from rotorbeam's root by 4 (3.5 to 4.5: the measured ratios are
3.95 to 4.35, the O(h^4) term shows on the coarsest mesh), and the extrapolation
``(4 f_8 - f_4) / 3`` (which cancels the h^2 term) must agree with rotorbeam's exact
root to 1e-8 relative (measured: 2.0e-9; the remainder is O(h^4) ~ (3.9e-6)^2 / C2-size
terms, and the roots themselves are refined to ~1e-13), its log decrement to 1e-7
absolute (measured 1.6e-8). The exported file must leave ROSS within 1e-4 on its own
mesh, the tolerance the writer was given.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.readers.ross import read_ross

from ross_bridge import ross_venv  # tools/, see conftest

try:
    from validation_tools import Record, read_csv
except ImportError:  # tests/validation imported as a package
    from .validation_tools import Record, read_csv

pytestmark = pytest.mark.ross

SPEED = 1000.0
MODES = 4


def compressor_file() -> Path:
    found = sorted(ross_venv().glob("lib/python3*/site-packages/ross/data/compressor_example.toml"))
    if not found:
        pytest.skip(f"ROSS 3.1 is not installed in {ross_venv()} (tools/ross_bridge.py)")
    return found[0]


def ross_table(name: str) -> dict[int, list[dict[str, float]]]:
    meshes: dict[int, list[dict[str, float]]] = {}
    for row in read_csv(name):
        meshes.setdefault(int(row["subdivisions"]), []).append(
            {"wd": float(row["wd_rad_s"]), "log_dec": float(row["log_dec"])}
        )
    return meshes


@pytest.fixture(scope="module")
def ours() -> tuple[np.ndarray, np.ndarray, rb.Whirl]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorbeamWarning)  # ROSS's own version note
        rotor = read_ross(compressor_file()).rotor
    whirl = rb.whirl_frequencies(rotor, SPEED, count=MODES)
    sets = (whirl.forward, whirl.backward)
    frequency = np.concatenate([s.frequency for s in sets])
    log_dec = np.concatenate([s.log_dec for s in sets])
    order = np.argsort(frequency)
    return frequency[order], log_dec[order], whirl


@pytest.fixture(scope="module")
def record():
    record = Record(
        "ross_compressor",
        "ROSS 3.1.0's compressor (ROSS file import): damped whirl at 1000 rad/s",
        "ROSS 3.1.0's own compressor_example.toml read by rotorbeam.readers.ross; ROSS 3.1.0 "
        "run_modal on Rotor.refine(1, 2, 4, 8) of the same file and on the file rotorbeam "
        "exports (data/ross_compressor_1000.csv, data/ross_compressor_exported_1000.csv; "
        "how obtained: data/ross_compressor.md)",
        notes=[
            "'extrapolated': ROSS's (4 f_8 - f_4) / 3, which cancels its C2 h^2 error; "
            "tolerance 1e-8 relative on frequencies, 1e-7 absolute on log decrements "
            "(error column absolute for those).",
            "'exported file': ROSS on the file's own mesh; tolerance 1e-4, the writer's.",
        ],
    )
    yield record
    record.write()


def nearest(modes: list[dict[str, float]], frequency: float) -> dict[str, float]:
    return min(modes, key=lambda mode: abs(mode["wd"] - frequency))


def test_every_root_found_once(ours):
    frequency, _, whirl = ours
    assert whirl.root_count.found == whirl.root_count.expected
    assert len(frequency) == 2 * MODES
    assert np.all(np.diff(frequency) > 1e-6 * frequency[1:])  # no root twice


def test_ross_converges_to_rotorbeam_as_h_squared(ours, record):
    frequency, log_dec, _ = ours
    meshes = ross_table("ross_compressor_1000.csv")
    rows = []
    for mode, (f, delta) in enumerate(zip(frequency, log_dec, strict=True), start=1):
        ross = [nearest(meshes[s], f) for s in (1, 2, 4, 8)]
        extrapolated = (4 * ross[3]["wd"] - ross[2]["wd"]) / 3
        dec = (4 * ross[3]["log_dec"] - ross[2]["log_dec"]) / 3
        case = f"mode {mode}"
        rows.append(
            record.add(
                "extrapolated", case, "damped frequency", extrapolated, f, 1e-8, unit="rad/s"
            )
        )
        rows.append(
            record.add(
                "extrapolated", case, "log decrement", dec, delta, 1e-7, error=abs(dec - delta)
            )
        )
    record.check(rows)
    for f, delta in zip(frequency, log_dec, strict=True):
        ross = [nearest(meshes[s], f) for s in (1, 2, 4, 8)]
        errors = [r["wd"] - f for r in ross]
        for coarse, fine in zip(errors, errors[1:], strict=False):
            assert 3.5 <= coarse / fine <= 4.5, (f, errors)
        extrapolated = (4 * ross[3]["wd"] - ross[2]["wd"]) / 3
        assert abs(extrapolated - f) <= 1e-8 * f, (f, extrapolated)
        dec = (4 * ross[3]["log_dec"] - ross[2]["log_dec"]) / 3
        assert abs(dec - delta) <= 1e-7, (f, delta, dec)


def test_exported_file_leaves_ross_within_the_tolerance(ours, record):
    frequency, _, _ = ours
    meshes = ross_table("ross_compressor_exported_1000.csv")
    rows = [
        record.add(
            "exported file",
            f"mode {mode}",
            "damped frequency",
            nearest(meshes[1], f)["wd"],
            f,
            1e-4,
            unit="rad/s",
        )  # fmt: skip
        for mode, f in enumerate(frequency, start=1)
    ]
    record.check(rows)
    for f in frequency:
        first, refined = (nearest(meshes[s], f)["wd"] for s in (1, 2))
        assert abs(first - f) <= 1e-4 * f
        assert 3.5 <= (first - f) / (refined - f) <= 4.5
