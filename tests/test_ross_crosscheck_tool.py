"""tools/ross_crosscheck.py offline: rotorbeam's side and the side-by-side table.

ROSS's side is a hand-made result in the runner's file-mode format (tools/ross_runner.py
``run_file``); the table must pair each rotorbeam root with ROSS's nearest mode and show
their relative difference, computed here by hand.
"""

from __future__ import annotations

from pathlib import Path

import rotorbeam as rb

from ross_crosscheck import rotorbeam_roots, table  # tools/, see conftest

DATA = Path(__file__).resolve().parent / "data" / "ross"


def test_table_pairs_each_root_with_the_nearest_ross_mode():
    rotor = rb.read_ross(DATA / "simple.toml").rotor
    ours = rotorbeam_roots(rotor, 300.0, 2)
    assert [r["frequency"] for r in ours] == sorted(r["frequency"] for r in ours)
    first = ours[0]["frequency"]
    modes = [  # out of order on purpose, one far away
        {"wd": 10 * first, "log_dec": 0.1, "whirl": "forward"},
        {"wd": first * (1 + 2e-5), "log_dec": 0.25, "whirl": "backward"},
    ]
    result = {
        "file": "simple.toml",
        "speed": 300.0,
        "mesh": "the file's own mesh",
        "ross_version": "3.1.0",
        "rotorbeam": {"roots": ours, "mass": rotor.mass},
        "ross": {
            "mass": rotor.mass,
            "meshes": [{"subdivisions": 1, "elements": 3, "modal": {"modes": modes}}],
        },
    }
    text = table(result)
    row = text.splitlines()[4]
    assert row.split()[0] == "1" and "2.00e-05" in row and "0.25000" in row
