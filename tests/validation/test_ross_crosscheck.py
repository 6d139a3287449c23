"""Cross-check against ROSS (ross-rotordynamics 3.1): the same models on refined meshes.

ROSS is a finite-element code: its answers approach ours as its elements shrink,
with the Timoshenko element's error falling like h^2. So every comparison uses
two meshes, n and 2n elements per segment: the difference of the two is an
estimate of ROSS's own discretisation error on the coarser one (for an h^2 error it
is 3 times the error of the finer), and the tolerance on ``|ROSS(2n) - ours|`` is

    tol = |ROSS(n) - ROSS(2n)| / |ours| + 1e-9

(an observed order of convergence of 1 or more suffices; 1e-9 covers round-off,
1e-8 on ROSS's modal eigenvalues, which vary by ~2e-9 from one call to the next;
on a log decrement 2 pi Re(s) / Im(s) that is 2 pi 1e-8 absolute). The table
also shows the Richardson extrapolation ``ROSS(2n) + (ROSS(2n) - ROSS(n)) / 3``
against ours. A separate mesh series, 1 to 32
elements per segment on the paper's rotor, checks that the error falls at ROSS's
expected rate (order 2) towards our answer, and gives docs/validation.md its plot.

Shear: ROSS's shaft elements use Cowper's coefficient (it takes no other), so our
models here use Cowper's too (``shear_coefficient = None``); the test checks that
the coefficient ROSS used is ours.

Critical speeds come from ROSS's assembled matrices (``K - Omega^2 (M - j G)``, the
"synchronous" task of ross_runner.py): ROSS's own ``run_critical_speed`` iterates
``run_modal`` tens of times per mode (minutes on these meshes). Its forward values
are checked against ROSS's own synchronous modal analysis (Rouch's formulation).

Everything ROSS does runs in one call of the runner (one import of ROSS, numba's
JIT off) from a module fixture. Marked ``ross``: left out of the default run,
``python -m pytest -m ross`` runs it (building ROSS's environment if need be), and
skipped, with the reason, where ROSS cannot be installed (see tools/ross_bridge.py).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import rotorbeam as rb

from ross_bridge import ross_batch_request, run_ross  # tools/, see conftest

try:
    from validation_tools import (
        RPM,
        Record,
        friswell_model,
        paper_rotor,
        ross_python,
        with_cowper,
    )
except ImportError:  # tests/validation imported as a package
    from .validation_tools import (
        RPM,
        Record,
        friswell_model,
        paper_rotor,
        ross_python,
        with_cowper,
    )

pytestmark = pytest.mark.ross

ROUND_OFF = 1e-9
#: ROSS's modal eigenvalues (shift-invert ARPACK on a state matrix built with M^-1 K)
#: vary by ~2e-9 relative from one runner call to the next: allowance 1e-8.
MODAL_ROUND_OFF = 1e-8
SERIES = (1, 2, 4, 8, 16, 32)
#: Comparison meshes (coarse, fine), elements per segment.
PAPER_MESHES = (16, 32)
PAPER_UNBALANCE_MESHES = (8, 16)
FRISWELL_MESHES = (48, 96)
PAPER_SPINS = (0.0, 1000.0, 3000.0)
FRISWELL_SPINS = (0.0, 4000.0 * RPM)
SERIES_SPIN = 1000.0
#: ROSS's own synchronous modal analysis is slow on fine meshes: checked on this one.
ROUCH_MESH = 8
WHIRL_MODES = 8
CRITICAL_COUNT = 4


def models() -> dict[str, rb.Rotor]:
    return {
        "paper": with_cowper(paper_rotor(1e8, 1e4)).with_options(),
        "paper_k1e6": with_cowper(paper_rotor(1e6, 0.0)),
        "5.9.1": friswell_model("5.9.1"),
        "5.9.5": friswell_model("5.9.5", eccentricity=1e-5),
        "5.9.9": friswell_model("5.9.9"),
    }


def unbalance_speeds(rotor: rb.Rotor, top: float, count: int) -> list[float]:
    """A sweep to ``top`` plus each damped critical speed and half a width either side."""
    damped = rb.critical_speeds(rotor, max_speed=top)
    speeds = list(np.linspace(0.02 * top, top, count))
    for speed, log_dec in zip(damped.forward, damped.forward_log_dec, strict=True):
        speeds.append(speed)
        if log_dec < 1.0:  # a resonance sharp enough to have flanks
            width = log_dec / math.pi * speed
            speeds += [speed - width / 2, speed + width / 2]
    return sorted(float(s) for s in speeds)


def plan(rotors: dict[str, rb.Rotor]) -> tuple[list, dict]:
    runs: list = []
    meta: dict = {}
    paper = rotors["paper"]
    meta["paper_unbalance_speeds"] = unbalance_speeds(paper, 3800.0, 40)
    meta["friswell_unbalance_speeds"] = unbalance_speeds(rotors["5.9.5"], 1000.0, 30)
    for n in sorted(set(SERIES) | set(PAPER_MESHES)):
        tasks = [{"kind": "synchronous", "count": CRITICAL_COUNT + 1, "rouch": n == ROUCH_MESH}]
        spins = PAPER_SPINS if n in PAPER_MESHES else (SERIES_SPIN,)
        tasks.append({"kind": "modal", "speeds": list(spins), "modes": WHIRL_MODES + 2})
        if n in PAPER_UNBALANCE_MESHES:
            tasks.append(
                {
                    "kind": "unbalance",
                    "speeds": meta["paper_unbalance_speeds"],
                    "positions": [d.x for d in paper.disks],
                }
            )
        runs.append((f"paper/{n}", paper, n, tasks))
    for n in PAPER_MESHES:
        tasks = [
            {"kind": "synchronous", "count": CRITICAL_COUNT},
            {"kind": "modal", "speeds": [SERIES_SPIN], "modes": WHIRL_MODES + 2},
        ]
        runs.append((f"paper_k1e6/{n}", rotors["paper_k1e6"], n, tasks))
    for name in ("5.9.1", "5.9.5", "5.9.9"):
        for n in FRISWELL_MESHES:
            tasks = [
                {"kind": "synchronous", "count": 3},
                # dense: ARPACK is slow on the overhung rotor's double roots at rest
                {"kind": "modal", "speeds": list(FRISWELL_SPINS), "modes": 8, "sparse": False},
            ]
            if name == "5.9.5":
                tasks.append(
                    {
                        "kind": "unbalance",
                        "speeds": meta["friswell_unbalance_speeds"],
                        "positions": [d.x for d in rotors[name].disks],
                    }
                )
            runs.append((f"{name}/{n}", rotors[name], n, tasks))
    return runs, meta


@pytest.fixture(scope="module")
def record():
    record = Record(
        "ross",
        "ROSS 3.1 cross-check",
        "ROSS (ross-rotordynamics 3.1) finite-element models of the same rotors, refined "
        "meshes, run by tools/ross_runner.py",
        notes=[
            "Tolerance = |ROSS(n) - ROSS(2n)| / |ours| + 1e-9: ROSS's own discretisation "
            "error estimated from its two meshes (an h^2 error is a third of the difference "
            "on the finer mesh); 'Richardson' = ROSS(2n) + (ROSS(2n) - ROSS(n))/3 against ours. "
            "The round-off allowance is 1e-8 for ROSS's modal eigenvalues (they vary by "
            "~2e-9 from one call to the next), i.e. 2 pi 1e-8 absolute on log decrements.",
            "Shear coefficient: Cowper's on both sides (ROSS's default; checked per element).",
            "Critical speeds: undamped, from ROSS's assembled K, M, G (K - Omega^2 (M - jG), "
            "lateral DOFs); the forward ones agree with ROSS's own synchronous modal "
            "analysis (Rouch) to round-off.",
            "Unbalance response: the complex response (amplitude and phase) at each disk; "
            "speeds include each damped critical speed and half a half-power width either "
            "side, where the response is most sensitive to the FE frequency error.",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def ross(record):
    python = ross_python(record)
    rotors = models()
    runs, meta = plan(rotors)
    start = time.perf_counter()
    result = run_ross(ross_batch_request(runs, disable_jit=True), timeout=900, python=python)
    elapsed = time.perf_counter() - start
    by_label = {run["label"]: run for run in result["runs"]}
    record.extra["runner"] = {
        "ross_version": result["ross_version"],
        "python": result["python"],
        "numpy": result["numpy"],
        "import_s": result["timing"]["import_s"],
        "elapsed_s": elapsed,
        "runs": {label: run["timing"] for label, run in by_label.items()},
    }
    return rotors, by_label, meta, result


def task(run: dict, kind: str) -> dict:
    return next(t for t in run["tasks"] if t["kind"] == kind)


def ross_whirl(entry: dict, count: int, lowest: float) -> list[tuple[float, float, str]]:
    """ROSS's lateral modes, (wd, log_dec, whirl), without the overdamped ones and
    without near-zero round-off roots (below 1 % of ``lowest``, our lowest frequency)."""
    modes = [
        (m["wd"], m["log_dec"], m["whirl"])
        for m in entry["modes"]
        if m["wd"] is not None
        and m["log_dec"] is not None
        and m["damping_ratio"] is not None
        and m["damping_ratio"] < 0.99
        and m["wd"] > 1e-2 * lowest
    ]
    return sorted(modes)[:count]


def our_whirl(rotor: rb.Rotor, spin: float, count: int) -> list[tuple[float, float, str]]:
    whirl = rb.whirl_frequencies(rotor, spin, count=count)
    forward, backward = whirl.forward, whirl.backward
    rows = [(f, d, "forward") for f, d in zip(forward.frequency, forward.log_dec, strict=True)]
    rows += [(f, d, "backward") for f, d in zip(backward.frequency, backward.log_dec, strict=True)]
    return sorted(rows)[:count]


def compare(
    record, group, case, quantity, ours, coarse, fine, meshes, unit="", floor=None, **extra
):
    """A row: ROSS's finer mesh against ours, tolerance from ROSS's two meshes.

    ``floor`` is the absolute round-off allowance (default ``ROUND_OFF |ours|``).
    """
    scale = abs(ours) if ours != 0 else 1.0
    floor = ROUND_OFF * scale if floor is None else floor
    tolerance = (abs(coarse - fine) + floor) / scale
    richardson = fine + (fine - coarse) / 3.0
    return record.add(
        group,
        case,
        quantity,
        fine,
        ours,
        tolerance,
        unit=unit,
        extra={
            "ross_coarse": coarse,
            "meshes": list(meshes),
            "richardson_error": abs(richardson - ours) / scale,
            **extra,
        },
    )


def test_ross_uses_our_shear_coefficient(ross, record):
    rotors, runs, _, result = ross
    assert result["ross_version"].startswith("3.1.")
    rows = []
    for label, run in runs.items():
        rotor = rotors[label.split("/")[0]]
        kappas = run["mesh"]["kappa"]
        segments = run["mesh"]["element_segment"]
        worst = max(
            abs(k - rotor.segments[s].kappa) / rotor.segments[s].kappa
            for k, s in zip(kappas, segments, strict=True)
        )
        rows.append(
            record.add(
                "shear coefficient",
                "every element of every run",
                f"{label}: ROSS's Cowper coefficient vs ours (worst element)",
                rotor.segments[0].kappa,
                rotor.segments[0].kappa,
                1e-12,
                error=worst,
            )
        )
    record.check(rows)


def test_whirl_frequencies_and_log_decrements(ross, record):
    rotors, runs, _, _ = ross
    cases = [("paper", PAPER_MESHES, PAPER_SPINS), ("paper_k1e6", PAPER_MESHES, (SERIES_SPIN,))]
    cases += [(name, FRISWELL_MESHES, FRISWELL_SPINS) for name in ("5.9.1", "5.9.5", "5.9.9")]
    rows = []
    for name, meshes, spins in cases:
        rotor = rotors[name]
        count = WHIRL_MODES if name.startswith("paper") else 6
        coarse_run, fine_run = (runs[f"{name}/{n}"] for n in meshes)
        for i, spin in enumerate(spins):
            ours = our_whirl(rotor, spin, count)
            coarse = ross_whirl(task(coarse_run, "modal")["speeds"][i], count, ours[0][0])
            fine = ross_whirl(task(fine_run, "modal")["speeds"][i], count, ours[0][0])
            assert len(coarse) == len(fine) == len(ours) == count
            for mode, (o, c, f) in enumerate(zip(ours, coarse, fine, strict=True), start=1):
                if spin > 0:
                    assert f[2] == o[2], (name, spin, mode, f, o)
                whirl = o[2] if spin > 0 else "pair"
                what = f"mode {mode} ({whirl}) at {spin:.6g} rad/s"
                rows.append(
                    compare(
                        record,
                        f"{name}: whirl frequency",
                        name,
                        what,
                        o[0],
                        c[0],
                        f[0],
                        meshes,
                        "rad/s",
                        floor=MODAL_ROUND_OFF * o[0],
                    )
                )
                if rotor.damped:
                    # An eigenvalue good to MODAL_ROUND_OFF relative gives the log
                    # decrement 2 pi Re(s) / Im(s) to 2 pi MODAL_ROUND_OFF absolute.
                    floor = 2 * math.pi * MODAL_ROUND_OFF
                    group = f"{name}: log decrement"
                    rows.append(
                        compare(record, group, name, what, o[1], c[1], f[1], meshes, floor=floor)
                    )
    record.check(rows)


def test_critical_speeds(ross, record):
    rotors, runs, _, _ = ross
    rows = []
    for name, meshes, count in [
        ("paper", PAPER_MESHES, CRITICAL_COUNT),
        ("paper_k1e6", PAPER_MESHES, CRITICAL_COUNT),
        ("5.9.1", FRISWELL_MESHES, 3),
        ("5.9.5", FRISWELL_MESHES, 3),
        ("5.9.9", FRISWELL_MESHES, 3),
    ]:
        ours = rb.critical_speeds(rotors[name], count=count, method="undamped")
        coarse, fine = (task(runs[f"{name}/{n}"], "synchronous") for n in meshes)
        for direction in ("forward", "backward"):
            for mode in range(count):
                rows.append(
                    compare(
                        record,
                        f"{name}: undamped critical speed",
                        name,
                        f"{direction} {mode + 1}",
                        ours.direction(direction)[mode],
                        coarse[direction][mode],
                        fine[direction][mode],
                        meshes,
                        "rad/s",
                    )
                )
        assert fine["whirl_purity"] < 1e-6 and fine["lateral_coupling"] == 0.0
    # ROSS's own synchronous analysis against the pencil on ROSS's matrices.
    fine = task(runs[f"paper/{ROUCH_MESH}"], "synchronous")
    record.extra["rouch_dropped"] = fine.get("rouch_dropped", [])
    for mode, (rouch, pencil) in enumerate(
        zip(fine["rouch_forward"], fine["forward"], strict=False), start=1
    ):
        rows.append(
            record.add(
                "ROSS synchronous analysis vs ROSS matrices",
                f"paper/{ROUCH_MESH}",
                f"forward {mode}: run_modal(synchronous=True) vs K - Omega^2 (M - jG)",
                rouch,
                pencil,
                ROUND_OFF,
                unit="rad/s",
            )
        )
    record.check(rows)


def test_unbalance_response_at_the_disks(ross, record):
    rotors, runs, meta, _ = ross
    rows = []
    for name, meshes, speeds in [
        ("paper", PAPER_UNBALANCE_MESHES, meta["paper_unbalance_speeds"]),
        ("5.9.5", FRISWELL_MESHES, meta["friswell_unbalance_speeds"]),
    ]:
        rotor = rotors[name]
        positions = [d.x for d in rotor.disks]
        ours = rb.unbalance_response(rotor, speeds, at=positions)
        coarse, fine = (task(runs[f"{name}/{n}"], "unbalance") for n in meshes)
        for j, x in enumerate(positions):
            assert fine["positions"][j]["x"] == pytest.approx(x)
            W_c = np.array([complex(*v) for v in coarse["positions"][j]["W_forward"]])
            W_f = np.array([complex(*v) for v in fine["positions"][j]["W_forward"]])
            for i, speed in enumerate(speeds):
                w = ours.W[i, j]
                scale = abs(w)
                richardson = W_f[i] + (W_f[i] - W_c[i]) / 3
                rows.append(
                    record.add(
                        f"{name}: unbalance response",
                        f"disk at x = {x:g} m",
                        f"W at {speed:.6g} rad/s",
                        abs(W_f[i]),
                        abs(w),
                        abs(W_c[i] - W_f[i]) / scale + ROUND_OFF,
                        unit="m",
                        error=abs(W_f[i] - w) / scale,
                        extra={
                            "speed": speed,
                            "meshes": list(meshes),
                            "richardson_error": abs(richardson - w) / scale,
                            "phase_ours": float(np.angle(w)),
                            "phase_ross": float(np.angle(W_f[i])),
                            "summary": True,
                        },
                    )
                )
    record.check(rows)


def test_error_falls_at_the_expected_rate(ross, record):
    """Mesh series 1..32 elements per segment on the paper's rotor: order 2 towards ours."""
    rotors, runs, _, _ = ross
    rotor = rotors["paper"]
    critical = rb.critical_speeds(rotor, count=CRITICAL_COUNT + 1, method="undamped")
    whirl = our_whirl(rotor, SERIES_SPIN, WHIRL_MODES)
    series: dict[str, dict] = {}
    for n in SERIES:
        run = runs[f"paper/{n}"]
        sync = task(run, "synchronous")
        modal = next(s for s in task(run, "modal")["speeds"] if s["speed"] == SERIES_SPIN)
        ross_modes = ross_whirl(modal, WHIRL_MODES, whirl[0][0])
        for direction in ("forward", "backward"):
            for mode in range(CRITICAL_COUNT + 1):
                key = f"critical {direction} {mode + 1}"
                ours = critical.direction(direction)[mode]
                entry = series.setdefault(key, {"ours": ours, "n": [], "error": []})
                entry["n"].append(n)
                entry["error"].append((sync[direction][mode] - ours) / ours)
        for mode, (o, r) in enumerate(zip(whirl, ross_modes, strict=True), start=1):
            key = f"whirl {mode} at {SERIES_SPIN:g} rad/s"
            entry = series.setdefault(key, {"ours": o[0], "n": [], "error": []})
            entry["n"].append(n)
            entry["error"].append((r[0] - o[0]) / o[0])
    record.extra["series"] = series
    rows = []
    for key, entry in series.items():
        errors = np.abs(entry["error"])
        # FE upper bounds: ROSS's undamped critical speeds lie above ours.
        if key.startswith("critical"):
            assert np.all(np.asarray(entry["error"]) > -ROUND_OFF), key
        # Order between 8, 16 and 32 elements per segment (the asymptotic range).
        last = errors[-3:]
        usable = last[-1] > 100 * ROUND_OFF
        orders = np.log2(last[:-1] / last[1:])
        rows.append(
            record.add(
                "mesh series (paper rotor)",
                key,
                "observed order of convergence, 16 -> 32 elements per segment",
                2.0,
                float(orders[-1]) if usable else 2.0,
                0.25,
                error=abs(float(orders[-1]) - 2.0) if usable else 0.0,
                extra={"orders": orders.tolist(), "errors": errors.tolist()},
            )
        )
    record.check(rows)
