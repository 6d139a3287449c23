"""Cross-check against ROSS 3.1: the undamped critical speed map and Level I stability.

What ROSS 3.1 has (read in its source, ``ross/rotor_assembly.py``): ``Rotor.run_ucs``
and ``Rotor.run_level1``. It has no ``Report`` class with ``ucs`` or
``stability_level_1`` any more (the only ``Report`` in 3.1 is its 2-to-3 migration
tool's), so those two methods are what is compared.

- ``run_ucs(stiffness_range=(5, 10), num=11, num_modes=16, synchronous=True)``
  replaces every bearing by ``BearingElement(kxx=k, cxx=0)`` (isotropic, undamped)
  for ``k = logspace(5, 10, 11)`` N/m, runs Rouch's synchronous modal analysis (the
  gyroscopic matrix folded into the mass matrix) and keeps every other root (each
  isotropic one appears twice): the forward synchronous undamped critical speeds,
  the quantity of :func:`rotorbeam.critical_speed_map` on the same grid with the
  same mode count. Its default ``synchronous=False`` is a different quantity (the
  natural frequencies at rest, without any gyroscopic effect): recorded beside it,
  not compared. ROSS's values are also checked against the critical speeds of its
  own assembled matrices on the same supports (the runner's pencil), to round-off
  (``UCS_ROUND_OFF``).
- ``run_level1(n, stiffness_range=(0, 4e4), num=9)`` with ``rated_w`` = the spin
  adds ``BearingElement(n, kxx=0, cxx=0, kxy=Q, kyx=-Q)`` (our ``k_yz = +Q``,
  ``k_zy = -Q``, the sign of :func:`rotorbeam.level1_stability`) at one node for
  ``Q = linspace(0, 4e4, 9)`` N/m and returns the log decrement of the first
  non-backward mode of ``run_modal(speed)`` by damped frequency. That is the
  lowest forward lateral mode only if no torsional, axial or mixed mode comes
  first: the runner also picks the lowest *forward lateral* mode itself, and the
  test asserts the two coincide here, so ROSS's own ``run_level1`` is compared. It
  does not compute ``Q_0``: the runner finds it on ROSS's model by Brent's method on
  the same log decrement.

The rotor is the paper's (examples/kandouci2024.toml: k = 1e8 N/m, c = 1e4 N s/m,
the damped case) with Cowper's shear coefficient, which is the one ROSS uses; Level
I at 3000 rad/s with ``Q`` at the middle disk (x = 0.6 m).

ROSS runs on 8, 16 and 32 elements per segment. Its error falls like h^2 (the
Timoshenko element's rate), so the tolerance on ``|ROSS(32) - ours| / |ours|`` is

    tol = |ROSS(16) - ROSS(32)| / |ours| + floor

(an h^2 error gives 3 times the expected error on 32 elements; it holds for any
observed order of 1 or more), and the difference must shrink as the mesh is
refined: where ROSS's error on 32 elements is above 10 floors, it falls 8 -> 16 -> 32
with an observed order 16 -> 32 within 2 +- 0.5; where only the error on 16 is, it
falls 16 -> 32. Floors (round-off, as in the other ROSS cross-checks): 1e-8
relative on frequencies (ROSS's eigenvalues, from ``M^-1 K`` state matrices, vary by
~2e-9 relative between calls), so ``2 pi 1e-8`` absolute on a log decrement
``2 pi Re(s) / |Im(s)|``; on ``Q_0`` that divided by the log decrement's slope
``d delta / dQ`` there, plus Brent's ``1e-9 Q_0``. (Measured: two runs of this test
gave log decrements on 32 elements up to 2e-9 apart; within one run ROSS's
``run_level1`` and the runner's own sweep agree to ~2e-12.)

Marked ``ross``: left out of the default run (``python -m pytest -m ross`` runs it).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import rotorbeam as rb

from ross_bridge import ross_batch_request, run_ross  # tools/, see conftest

try:
    from validation_tools import Record, mesh_row, paper_rotor, ross_python, with_cowper
except ImportError:  # tests/validation imported as a package
    from .validation_tools import Record, mesh_row, paper_rotor, ross_python, with_cowper

pytestmark = pytest.mark.ross

MESHES = (8, 16, 32)
#: log10 of the stiffness grid's ends (N/m) and its size: rotorbeam ucs --stiffness 1e5:1e10:11
EXPONENTS = (5.0, 10.0)
GRID = 11
COUNT = 4
SPEED = 3000.0  # rad/s, Level I spin
POSITION = 0.6  # m, the middle disk
Q_RANGE = (0.0, 4e4, 9)  # N/m: Q_0 is near 1.4e4 N/m
#: Frequencies: ROSS's eigen-solves vary by ~2e-9 relative from one call to the next.
MODAL_ROUND_OFF = 1e-8
#: run_ucs (a dense eig of ROSS's non-symmetric state matrix, M^-1 K inside) against the
#: Hermitian pencil on the same matrices: on the softest supports (1e5 N/m, ~7e6 times
#: below the stiffest element's 12 E I / L^3 on 32 elements) it lost up to 8e-9 in two
#: runs, the conditioning's eps * 7e6 / 2 ~ 1e-9 with some slack: allowance 5e-8.
UCS_ROUND_OFF = 5e-8
#: Log decrements, absolute: an eigenvalue good to MODAL_ROUND_OFF relative gives
#: 2 pi Re(s) / Im(s) to 2 pi MODAL_ROUND_OFF.
LOG_DEC_FLOOR = 2 * math.pi * MODAL_ROUND_OFF
#: Brent's tolerance on Q_0, relative (the runner's xtol and rotorbeam's Q0_TOLERANCE 1e-9).
Q0_BRENT = 1e-9
#: Observed order 16 -> 32 elements: 2 +- this, where the error is above 10 floors.
ORDER_SLACK = 0.5


def rotor() -> rb.Rotor:
    """The paper's rotor, damped case (examples/kandouci2024.toml), Cowper's shear coefficient."""
    return with_cowper(paper_rotor(1e8, 1e4))


def stiffness_grid() -> np.ndarray:
    return np.logspace(*EXPONENTS, GRID)


def tasks(n: int) -> list[dict]:
    out = [
        {
            "kind": "ucs",
            "exponents": list(EXPONENTS),
            "num": GRID,
            "count": COUNT,
            "synchronous": True,
            "pencil": n == MESHES[-1],
        },
        {
            "kind": "level1",
            "speed": SPEED,
            "position": POSITION,
            "q_range": list(Q_RANGE),
            "q_0": True,
            "modes": 6,
        },
    ]
    if n == MESHES[0]:  # ROSS's default, the natural frequencies at rest: shown, not compared
        out.append(dict(out[0], synchronous=False, pencil=False))
    return out


@pytest.fixture(scope="module")
def record():
    record = Record(
        "ross_api684",
        "ROSS 3.1 cross-check: undamped critical speed map and Level I stability",
        "ROSS (ross-rotordynamics 3.1) Rotor.run_ucs and Rotor.run_level1 on 8, 16 and 32 "
        "elements per segment, run by tools/ross_runner.py",
        notes=[
            "The paper's rotor (examples/kandouci2024.toml, k = 1e8 N/m, c = 1e4 N s/m) with "
            "Cowper's shear coefficient (ROSS's).",
            "UCS: run_ucs(stiffness_range=(5, 10), num=11, num_modes=16, synchronous=True), "
            "Rouch's synchronous analysis on isotropic undamped supports k = 1e5..1e10 N/m: "
            "the 4 forward undamped critical speeds per stiffness, against "
            "rotorbeam.critical_speed_map(rotor, logspace(5, 10, 11), count=4). ROSS's "
            "values also against the critical speeds of its own assembled matrices on the "
            "same supports (K - Omega^2 (M - jG)), 32 elements per segment, to 5e-8 (its "
            "dense eig of M^-1 K on the softest supports; up to 8e-9 seen).",
            "Level I: run_level1(n=node at x = 0.6 m, stiffness_range=(0, 4e4), num=9) with "
            "rated_w = 3000 rad/s: kxy = +Q, kyx = -Q (our k_yz = +Q, k_zy = -Q) at the node; "
            "the log decrement of ROSS's first non-backward mode, which is here the lowest "
            "forward lateral mode (asserted), against rotorbeam.level1_stability(rotor, "
            "speed=3000, at=0.6, q_max=4e4, points=9). Q_0 and the frequency there: Brent's "
            "method on ROSS's model (ROSS itself has no Q_0).",
            "Tolerance = |ROSS(16) - ROSS(32)| / |ours| + floor (3 times ROSS's expected "
            "error on 32 elements for its h^2 convergence); the error must shrink 8 -> 16 -> "
            "32 with an observed order 16 -> 32 of 2 +- 0.5 where it is above 10 floors. "
            "Floors (round-off): 1e-8 relative on frequencies (ROSS's eigenvalues vary by "
            "~2e-9 between calls), 2 pi 1e-8 absolute on log decrements, on Q_0 that "
            "divided by the log decrement's slope plus 1e-9 Q_0.",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def ross(record):
    python = ross_python(record)
    model = rotor()
    runs = [(f"api684/{n}", model, n, tasks(n)) for n in MESHES]
    start = time.perf_counter()
    result = run_ross(ross_batch_request(runs, disable_jit=True), timeout=900, python=python)
    record.extra["runner"] = {
        "ross_version": result["ross_version"],
        "python": result["python"],
        "numpy": result["numpy"],
        "import_s": result["timing"]["import_s"],
        "elapsed_s": time.perf_counter() - start,
        "runs": {run["label"]: run["timing"] for run in result["runs"]},
        "tasks": {
            f"{run['label']} {t['kind']}{'' if t.get('synchronous', True) else ' at rest'}": t[
                "timing"
            ]["first_call_s"]
            for run in result["runs"]
            for t in run["tasks"]
        },
    }
    assert result["ross_version"].startswith("3.1.")
    return model, {run["elements_per_segment"]: run for run in result["runs"]}


@pytest.fixture(scope="module")
def ours():
    """rotorbeam's map and Level I sweep of the same rotor on the same grids."""
    model = rotor()
    start = time.perf_counter()
    ucs = rb.critical_speed_map(model, stiffness_grid(), count=COUNT)
    stability = rb.level1_stability(
        model, speed=SPEED, at=POSITION, q_max=Q_RANGE[1], points=Q_RANGE[2]
    )
    return ucs, stability, time.perf_counter() - start


def ucs_task(run: dict, synchronous: bool = True) -> dict:
    return next(t for t in run["tasks"] if t["kind"] == "ucs" and t["synchronous"] == synchronous)


def level1_task(run: dict) -> dict:
    return next(t for t in run["tasks"] if t["kind"] == "level1")


def converge(record, group, case, quantity, ours, values, floor, unit=""):
    """A row for ROSS's finest mesh against ours; errors and observed orders in ``extra``.

    Returns the row and whether the error shrinks with the mesh (None where it is
    within 10 floors of round-off on the two finer meshes and so cannot show it).
    """
    row, errors, orders = mesh_row(
        record, group, case, quantity, ours, values, floor, MESHES, unit=unit
    )
    verdict = None
    if errors[-1] > 10 * floor:
        verdict = errors[0] > errors[1] > errors[2] and abs(orders[-1] - 2.0) <= ORDER_SLACK
    elif errors[-2] > 10 * floor:
        verdict = errors[-2] > errors[-1]
    row.extra["shrinks"] = verdict
    return row, verdict


def check_shrinking(what: list[tuple[str, bool | None]], least: int) -> None:
    bad = [name for name, ok in what if ok is False]
    assert not bad, f"ROSS's error does not shrink at order 2 +- {ORDER_SLACK}: {bad}"
    shown = sum(ok is True for _, ok in what)
    assert shown >= least, f"only {shown} values are above round-off to show convergence"


def test_ross_ucs_is_the_forward_synchronous_critical_speeds(ross, record):
    """run_ucs(synchronous=True) against the pencil on ROSS's own matrices, same supports."""
    _, runs = ross
    fine = ucs_task(runs[MESHES[-1]])
    assert fine["stiffness"] == pytest.approx(list(stiffness_grid()), rel=1e-14)
    rows = []
    for k, ucs_row, pencil_row in zip(
        fine["stiffness"], fine["forward"], fine["pencil_forward"], strict=True
    ):
        for mode, (value, pencil) in enumerate(zip(ucs_row, pencil_row, strict=True), start=1):
            rows.append(
                record.add(
                    "ROSS run_ucs vs ROSS matrices",
                    f"{MESHES[-1]} elements per segment",
                    f"forward {mode} at k = {k:.3g} N/m",
                    pencil,
                    value,
                    UCS_ROUND_OFF,
                    unit="rad/s",
                )
            )
    record.check(rows)
    # Its default (synchronous=False) is the rotor at rest: a different quantity, shown.
    at_rest = ucs_task(runs[MESHES[0]], synchronous=False)
    rouch = ucs_task(runs[MESHES[0]])
    record.extra["ucs_at_rest"] = {
        "elements_per_segment": MESHES[0],
        "stiffness": at_rest["stiffness"],
        "at_rest": at_rest["forward"],
        "synchronous": rouch["forward"],
    }
    record.extra["ucs_intersections"] = fine["intersections"]


def test_critical_speed_map_against_ross(ross, ours, record):
    _, runs = ross
    ucs, _, _ = ours
    per_mesh = [ucs_task(runs[n]) for n in MESHES]
    for entry in per_mesh:
        assert entry["stiffness"] == pytest.approx(list(ucs.stiffness), rel=1e-14)
    rows, shrinking = [], []
    for i, k in enumerate(ucs.stiffness):
        for mode in range(COUNT):
            mine = float(ucs.forward[i, mode])
            values = [entry["forward"][i][mode] for entry in per_mesh]
            # Finite elements bound the undamped critical speeds from above.
            assert all(v > mine * (1 - MODAL_ROUND_OFF) for v in values), (k, mode, values)
            what = f"forward {mode + 1} at k = {k:.3g} N/m"
            row, verdict = converge(
                record, "critical speed map", "isotropic undamped supports", what, mine,
                values, MODAL_ROUND_OFF * mine, "rad/s",
            )  # fmt: skip
            rows.append(row)
            shrinking.append((what, verdict))
    record.extra["ucs_shrinking"] = shrinking
    record.check(rows)
    check_shrinking(shrinking, least=len(rows) // 2)


def test_level1_log_decrement_against_ross(ross, ours, record):
    _, runs = ross
    _, stability, _ = ours
    per_mesh = [level1_task(runs[n]) for n in MESHES]
    spread = 0.0
    for entry in per_mesh:
        assert entry["ross_q"] == pytest.approx(list(stability.q), rel=1e-14, abs=1e-9)
        assert entry["node_x"] == pytest.approx(POSITION, abs=1e-12)
        # ROSS's own pick (first non-backward mode) is the lowest forward lateral mode.
        assert all(entry["ross_pick_is_forward_lateral"]), entry["ross_pick_is_forward_lateral"]
        spread = max(
            spread,
            max(abs(a - b) for a, b in zip(entry["ross_log_dec"], entry["log_dec"], strict=True)),
        )
    # The runner's sweep repeats ROSS's own solves: the same numbers (recorded).
    record.extra["log_dec_spread"] = spread
    assert spread < 1e-3 * LOG_DEC_FLOOR, f"ROSS's two sweeps differ by {spread:.1e}"
    rows, shrinking = [], []
    for i, q in enumerate(stability.q):
        what = f"log decrement at Q = {q:.6g} N/m"
        values = [entry["ross_log_dec"][i] for entry in per_mesh]
        row, verdict = converge(
            record, "Level I", f"{SPEED:g} rad/s, Q at x = {POSITION:g} m", what,
            float(stability.log_dec[i]), values, LOG_DEC_FLOOR,
        )  # fmt: skip
        rows.append(row)
        shrinking.append((what, verdict))
        what = f"first forward frequency at Q = {q:.6g} N/m"
        values = [entry["frequency"][i] for entry in per_mesh]
        mine = float(stability.frequency[i])
        row, verdict = converge(
            record, "Level I", f"{SPEED:g} rad/s, Q at x = {POSITION:g} m", what, mine,
            values, MODAL_ROUND_OFF * mine, "rad/s",
        )  # fmt: skip
        rows.append(row)
        shrinking.append((what, verdict))
    record.extra["level1_shrinking"] = shrinking
    record.check(rows)
    check_shrinking(shrinking, least=len(rows) // 2)


def test_level1_q0_against_ross(ross, ours, record):
    _, runs = ross
    _, stability, _ = ours
    per_mesh = [level1_task(runs[n]) for n in MESHES]
    assert all(entry["q_0"] is not None for entry in per_mesh)
    q_0 = stability.q_0
    # The log decrement's slope at Q_0, from our sweep's bracketing points.
    j = int(np.searchsorted(stability.q, q_0))
    slope = abs(
        (stability.log_dec[j] - stability.log_dec[j - 1]) / (stability.q[j] - stability.q[j - 1])
    )
    floor = LOG_DEC_FLOOR / slope + Q0_BRENT * q_0
    rows = []
    row, q_verdict = converge(
        record, "Level I", f"{SPEED:g} rad/s, Q at x = {POSITION:g} m", "Q_0",
        q_0, [entry["q_0"] for entry in per_mesh], floor, "N/m",
    )  # fmt: skip
    rows.append(row)
    mine = stability.frequency_at_q_0
    row, f_verdict = converge(
        record, "Level I", f"{SPEED:g} rad/s, Q at x = {POSITION:g} m", "frequency at Q_0",
        mine, [entry["frequency_at_q_0"] for entry in per_mesh], MODAL_ROUND_OFF * mine, "rad/s",
    )  # fmt: skip
    rows.append(row)
    record.extra["q_0_floor"] = floor
    record.extra["brent_evaluations"] = [entry["brent_evaluations"] for entry in per_mesh]
    record.check(rows)
    check_shrinking([("Q_0", q_verdict), ("frequency at Q_0", f_verdict)], least=1)
