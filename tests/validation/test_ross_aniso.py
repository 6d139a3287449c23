"""Cross-check against ROSS 3.1: anisotropic, cross-coupled, damped, speed-dependent supports.

The paper's rotor (examples/kandouci2024_c2000.toml, Cowper's shear coefficient as
ROSS has it) on three identical bearings with full 2x2 stiffness and damping
matrices tabulated at three spin speeds (0, 2000, 4000 rad/s; PCHIP between the
rows on both sides: rotorbeam and ROSS both use scipy's ``PchipInterpolator``, and
every speed here lies inside the table, where ROSS's linear extrapolation and our
held end rows do not matter). The matrices are anisotropic (``kzz != kyy``) and
cross-coupled in stiffness and damping with distinct ``yz`` and ``zy`` entries, so a
swapped or sign-flipped mapping to ROSS's ``kxy``/``kyx`` would show.

ROSS runs on 8, 16 and 32 elements per segment. Its error against ours falls like
h^2 (the Timoshenko element's rate), so the difference of the two finer meshes
estimates its own error on the finest: for an order p it is (2^p - 1) times that
error, 3 for p = 2. The tolerance on ``|ROSS(32) - ours| / |ours|`` is

    tol = |ROSS(16) - ROSS(32)| / |ours| + floor

which holds for any observed order of 1 or more (floor: 1e-8 relative on ROSS's
modal eigenvalues, 2 pi 1e-8 absolute on log decrements, 1e-9 on responses); and
the observed order log2(e16 / e32), where the error is well above round-off, must
lie within 2 +- 0.5. Compared: the 8 lowest whirl roots at 3000 rad/s (frequency
and log decrement; ROSS's lateral modes by frequency, ours of all whirl sets) and
the orbit's major semi-axis |A| + |B| at every disk at five speeds.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest

import rotorbeam as rb

from ross_bridge import ross_batch_request, run_ross  # tools/, see conftest

try:
    from validation_tools import EXAMPLES, Record, mesh_row, ross_python, with_cowper
except ImportError:  # tests/validation imported as a package
    from .validation_tools import EXAMPLES, Record, mesh_row, ross_python, with_cowper

pytestmark = pytest.mark.ross

MESHES = (8, 16, 32)
SPIN = 3000.0
MODES = 8
FORCED_SPEEDS = (400.0, 1000.0, 1500.0, 2500.0, 3500.0)
TABLE_SPEEDS = (0.0, 2000.0, 4000.0)
ROUND_OFF = 1e-9
MODAL_ROUND_OFF = 1e-8
#: Observed order 16 -> 32 elements: 2 +- this, where the error is above round-off.
ORDER_SLACK = 0.5


def rotor() -> rb.Rotor:
    """The paper's rotor on anisotropic cross-coupled bearings tabulated over speed."""
    base = with_cowper(rb.load_model(EXAMPLES / "kandouci2024_c2000.toml"))
    k, c = 1e8, 2000.0
    rows = np.array([1.0, 1.1, 1.3])  # the coefficients grow with speed, not linearly
    soft = np.array([1.0, 0.9, 0.85])
    table = {
        "kyy": k * rows,
        "kzz": 0.6 * k * rows,
        "kyz": 0.15 * k * rows,
        "kzy": 0.14 * k * rows,
        "cyy": c * soft,
        "czz": 1.3 * c * soft,
        "cyz": 0.1 * c * soft,
        "czy": 0.05 * c * soft,
    }
    bearings = tuple(
        rb.Bearing(b.x, speeds=list(TABLE_SPEEDS), **{key: list(v) for key, v in table.items()})
        for b in base.bearings
    )
    return dataclasses.replace(base, bearings=bearings, name="paper's rotor, anisotropic table")


@pytest.fixture(scope="module")
def record():
    record = Record(
        "ross_aniso",
        "ROSS 3.1 cross-check: anisotropic cross-coupled supports over speed",
        "ROSS (ross-rotordynamics 3.1) finite-element models on 8, 16 and 32 elements "
        "per segment, run by tools/ross_runner.py",
        notes=[
            "The paper's rotor (c = 2000 N s/m case, Cowper's shear coefficient) on three "
            "bearings kyy = k r, kzz = 0.6 k r, kyz = 0.15 k r, kzy = 0.14 k r, cyy = c s, "
            "czz = 1.3 c s, cyz = 0.1 c s, czy = 0.05 c s with k = 1e8 N/m, c = 2000 N s/m, "
            "r = (1, 1.1, 1.3) and s = (1, 0.9, 0.85) at 0, 2000, 4000 rad/s (PCHIP).",
            "Tolerance = |ROSS(16) - ROSS(32)| / |ours| + round-off (1e-8 on ROSS's "
            "eigenvalues, 2 pi 1e-8 absolute on log decrements, 1e-9 on responses): for "
            "ROSS's h^2 error the tolerance is 3 times its expected error on 32 elements. "
            "The observed order 16 -> 32 must lie within 2 +- 0.5 where the error is "
            "above 100 times the round-off.",
            "Whirl roots: the 8 lowest at 3000 rad/s, ROSS's lateral ones against ours of "
            "all whirl sets, by frequency. Forced response: the orbit's major semi-axis "
            "|A| + |B| at each disk, from ROSS's x, y phasors (our y, z).",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def ross(record):
    python = ross_python(record)
    model = rotor()
    positions = [d.x for d in model.disks]
    tasks = [
        {"kind": "modal", "speeds": [SPIN], "modes": MODES + 2},
        {"kind": "unbalance", "speeds": list(FORCED_SPEEDS), "positions": positions},
    ]
    runs = [(f"aniso/{n}", model, n, tasks) for n in MESHES]
    start = time.perf_counter()
    result = run_ross(ross_batch_request(runs, disable_jit=True), timeout=900, python=python)
    record.extra["runner"] = {
        "ross_version": result["ross_version"],
        "python": result["python"],
        "numpy": result["numpy"],
        "import_s": result["timing"]["import_s"],
        "elapsed_s": time.perf_counter() - start,
        "runs": {run["label"]: run["timing"] for run in result["runs"]},
    }
    return model, {run["elements_per_segment"]: run for run in result["runs"]}


def task(run: dict, kind: str) -> dict:
    return next(t for t in run["tasks"] if t["kind"] == kind)


def ross_roots(run: dict, lowest: float) -> list[tuple[float, float, str]]:
    modes = task(run, "modal")["speeds"][0]["modes"]
    found = [
        (m["wd"], m["log_dec"], m["whirl"])
        for m in modes
        if m["wd"] is not None
        and m["log_dec"] is not None
        and m["damping_ratio"] is not None
        and m["damping_ratio"] < 0.99
        and m["wd"] > 1e-2 * lowest
    ]
    return sorted(found)[:MODES]


def our_roots(model: rb.Rotor) -> list[tuple[float, float, str]]:
    whirl = rb.whirl_frequencies(model, SPIN, count=MODES)
    rows = []
    for name in ("forward", "backward", "mixed", "planar"):
        ws = getattr(whirl, name)
        rows += [(float(f), float(d), name) for f, d in zip(ws.frequency, ws.log_dec, strict=True)]
    return sorted(rows)[:MODES]


def converge(record, group, case, quantity, ours, values, floor, unit=""):
    """A row for ROSS's finest mesh against ours; the observed orders in ``extra``."""
    row, errors, orders = mesh_row(
        record, group, case, quantity, ours, values, floor, MESHES, unit=unit
    )
    usable = errors[-1] > 100 * floor
    return row, (orders[-1] if usable else None)


def check_orders(orders):
    bad = [(what, p) for what, p in orders if p is not None and abs(p - 2.0) > ORDER_SLACK]
    assert not bad, f"observed orders 16 -> 32 away from 2: {bad}"


def test_aniso_table_reaches_ross(ross):
    """The request carries the full matrices and the speed table."""
    model, runs = ross
    assert not model.bearings[0].isotropic and model.bearings[0].tabulated
    assert runs[MESHES[-1]]["mesh"]["n_elements"] >= 6 * MESHES[-1]


def test_aniso_whirl_frequencies_and_log_decrements(ross, record):
    model, runs = ross
    ours = our_roots(model)
    assert len(ours) == MODES
    theirs = [ross_roots(runs[n], ours[0][0]) for n in MESHES]
    assert all(len(t) == MODES for t in theirs)
    rows, orders = [], []
    for mode, o in enumerate(ours, start=1):
        what = f"mode {mode} ({o[2]}) at {SPIN:g} rad/s"
        freq = [t[mode - 1][0] for t in theirs]
        row, p = converge(
            record, "whirl frequency", "anisotropic table", what, o[0], freq,
            MODAL_ROUND_OFF * o[0], "rad/s",
        )  # fmt: skip
        rows.append(row)
        orders.append((f"frequency {what}", p))
        dec = [t[mode - 1][1] for t in theirs]
        row, p = converge(
            record, "log decrement", "anisotropic table", what, o[1], dec,
            2 * math.pi * MODAL_ROUND_OFF,
        )  # fmt: skip
        rows.append(row)
        orders.append((f"log decrement {what}", p))
        assert o[1] > 0, f"{what}: the rotor must be stable"
    record.extra["whirl_orders"] = orders
    record.check(rows)
    check_orders(orders)


def test_aniso_orbit_major_axes(ross, record):
    model, runs = ross
    positions = [d.x for d in model.disks]
    ours = rb.unbalance_response(model, list(FORCED_SPEEDS), at=positions)
    rows, orders = [], []
    for j, x in enumerate(positions):
        per_mesh = [task(runs[n], "unbalance")["positions"][j] for n in MESHES]
        assert all(p["x"] == pytest.approx(x) for p in per_mesh)
        for i, speed in enumerate(FORCED_SPEEDS):
            major = [p["major"][i] for p in per_mesh]
            mine = float(ours.major[i, j])
            what = f"major semi-axis at {speed:g} rad/s"
            row, p = converge(
                record, "orbit major axis", f"disk at x = {x:g} m", what, mine, major,
                ROUND_OFF * mine, "m",
            )  # fmt: skip
            row.extra["summary"] = True
            row.extra["backward_share_ours"] = float(
                ours.backward_amplitude[i, j] / ours.forward_amplitude[i, j]
            )
            rows.append(row)
            orders.append((f"disk {x:g} m, {speed:g} rad/s", p))
    record.extra["orbit_orders"] = orders
    record.check(rows)
    check_orders(orders)
