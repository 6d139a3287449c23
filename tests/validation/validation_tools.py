"""Shared helpers of the validation suite: reference data, model variants, the results record.

Every validation case compares one number of ours with one reference number and
records a row: the reference value, ours, the relative error, the tolerance and
whether the case is met. Each test module keeps a :class:`Record` (module-scoped
fixture) that it writes, when the module ends, to
``tests/artifacts/validation/<table>.json``; ``tools/make_report.py`` turns those files
into ``docs/validation.md``. A case that is expected not to be met (a published
value we do not reproduce, for a reason we can state) is recorded with
``expected="not met"`` and that reason: it stays in the table, marked, and the test
fails if it starts passing (then its explanation is wrong) as well as when any
other case fails.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime as _dt
import json
import math
import os
import platform
import subprocess
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

import rotorbeam as rb

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
ROOT = HERE.parents[1]
EXAMPLES = ROOT / "examples"
#: Where the tests write their results (git-ignored); ROTORBEAM_VALIDATION_ARTIFACTS overrides.
ARTIFACTS = Path(
    os.environ.get("ROTORBEAM_VALIDATION_ARTIFACTS") or ROOT / "tests" / "artifacts" / "validation"
)
RPM = math.pi / 30.0
EPS = float(np.finfo(float).eps)


# ------------------------------------------------------------------- the record


def relative_error(ours: float, reference: float) -> float:
    """``|ours - reference| / |reference|`` (absolute when the reference is 0)."""
    ours, reference = float(ours), float(reference)
    scale = abs(reference) if reference != 0.0 else 1.0
    return abs(ours - reference) / scale


@dataclasses.dataclass
class Row:
    """One validation case."""

    group: str
    case: str
    quantity: str
    reference: float
    ours: float
    tolerance: float | None
    unit: str = ""
    error: float | None = None
    expected: str = "met"  # or "not met": a published value we do not reproduce
    reason: str = ""
    extra: dict[str, Any] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.error is None:
            self.error = relative_error(self.ours, self.reference)

    @property
    def met(self) -> bool:
        return (
            self.tolerance is not None
            and self.error is not None
            and math.isfinite(self.error)
            and self.error <= self.tolerance
        )

    @property
    def status(self) -> str:
        if self.expected == "not met":
            return "not met (expected)" if not self.met else "UNEXPECTEDLY MET"
        return "met" if self.met else "FAILED"

    @property
    def ok(self) -> bool:
        return self.met == (self.expected == "met")


class Record:
    """The rows of one report table, written to ``ARTIFACTS/<name>.json``."""

    def __init__(self, name: str, title: str, source: str, notes: Iterable[str] = ()) -> None:
        self.name = name
        self.title = title
        self.source = source
        self.notes = list(notes)
        self.rows: list[Row] = []
        self.extra: dict[str, Any] = {}
        self.skipped: str | None = None
        self.started = time.time()

    def add(self, *args: Any, **kwargs: Any) -> Row:
        row = Row(*args, **kwargs)
        self.rows.append(row)
        return row

    def check(self, rows: Iterable[Row] | None = None) -> None:
        """Assert that every row (or the given ones) is met, or not met as expected."""
        rows = self.rows if rows is None else list(rows)
        bad = [r for r in rows if not r.ok]
        assert not bad, "\n".join(
            f"{r.group} / {r.case} / {r.quantity}: ours {r.ours!r}, reference {r.reference!r}, "
            f"error {r.error:.3e}, tolerance {r.tolerance}, {r.status}"
            for r in bad
        )

    def write(self) -> Path:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        rows = []
        for r in self.rows:
            item = dataclasses.asdict(r)
            item["status"] = r.status
            item["met"] = r.met
            rows.append(_jsonable(item))
        payload = {
            "name": self.name,
            "title": self.title,
            "source": self.source,
            "notes": self.notes,
            "skipped": self.skipped,
            "interval": [self.started, time.time()],
            "rows": rows,
            "extra": _jsonable(self.extra),
            "environment": environment(),
        }
        path = ARTIFACTS / f"{self.name}.json"
        path.write_text(json.dumps(payload, indent=1, allow_nan=False), encoding="utf-8")
        return path


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=10, check=True
    ).stdout.strip()


def environment() -> dict[str, str]:
    """When and with what the results were produced."""
    try:
        commit = _git("rev-parse", "--short", "HEAD")
        if _git("status", "--porcelain", "--untracked-files=no"):
            commit += " (with uncommitted changes)"
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    import scipy

    return {
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": commit,
        "rotorbeam": rb.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "platform": platform.platform(),
    }


# ----------------------------------------------------------------- reference data


def read_csv(name: str) -> list[dict[str, str]]:
    """Rows of ``data/<name>`` as dicts; lines starting with ``#`` are comments."""
    with open(DATA / name, encoding="utf-8", newline="") as handle:
        lines = [line for line in handle if line.strip() and not line.startswith("#")]
    return list(csv.DictReader(lines))


def half_unit(printed: str) -> float:
    """Half a unit of the last printed decimal of a number as printed (``"86.66"`` -> 0.005)."""
    text = printed.strip().lower()
    mantissa = text.split("e")[0]
    exponent = int(text.split("e")[1]) if "e" in text else 0
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (exponent - decimals)


# ------------------------------------------------------------------ model variants


def with_bearings(rotor: rb.Rotor, k: float, c: float) -> rb.Rotor:
    """The rotor with every bearing's stiffness ``k`` (N/m) and damping ``c`` (N s/m)."""
    bearings = tuple(dataclasses.replace(b, k=float(k), c=float(c)) for b in rotor.bearings)
    return dataclasses.replace(rotor, bearings=bearings)


def with_cowper(rotor: rb.Rotor) -> rb.Rotor:
    """The rotor with Cowper's shear coefficient on every segment (ROSS's default)."""
    segments = tuple(dataclasses.replace(s, shear_coefficient=None) for s in rotor.segments)
    return dataclasses.replace(rotor, segments=segments)


def paper_rotor(k: float = 1e8, c: float = 1e4) -> rb.Rotor:
    """The rotor of docs/theory.md section 7 (examples/kandouci2024.toml) on bearings (k, c)."""
    return with_bearings(rb.load_model(EXAMPLES / "kandouci2024.toml"), k, c)


def example(name: str) -> rb.Rotor:
    return rb.load_model(EXAMPLES / f"{name}.toml")


def whirl_table(whirl: rb.analysis.whirl.Whirl) -> list[tuple[float, float, str]]:
    """``(frequency, log_dec, direction)`` of the forward and backward roots, by frequency."""
    rows = [
        (float(f), float(d), "forward")
        for f, d in zip(whirl.forward.frequency, whirl.forward.log_dec, strict=True)
    ]
    rows += [
        (float(f), float(d), "backward")
        for f, d in zip(whirl.backward.frequency, whirl.backward.log_dec, strict=True)
    ]
    return sorted(rows)


def lowest_whirl(rotor: rb.Rotor, spin: float, count: int) -> list[tuple[float, float, str]]:
    """The ``count`` lowest whirl roots of both directions together, by frequency.

    Asks for ``count`` roots of each direction, so that the ``count`` lowest of the
    union are certainly all there.
    """
    return whirl_table(rb.whirl_frequencies(rotor, spin, count=count))[:count]


# ------------------------------------------------------- Friswell et al.'s rotors

#: Friswell et al. (2010) chapter 5 (data/friswell_examples.md): steel shaft 1.5 m x 50 mm,
#: E = 211 GPa, G = 81.2 GPa, rho = 7810 kg/m^3, Cowper's shear coefficient; disks 70 mm
#: wide on a 50 mm bore. Per example: disks (x, outer diameter), bearings (x, k, c).
FRISWELL = {
    "5.9.1": {"disks": ((0.5, 0.28), (1.0, 0.35)), "bearings": ((0.0, 1e6, 0.0), (1.5, 1e6, 0.0))},
    "5.9.5": {
        "disks": ((0.5, 0.28), (1.0, 0.35)),
        "bearings": ((0.0, 1e6, 3e3), (1.5, 1e6, 3e3)),
    },
    "5.9.9": {"disks": ((1.5, 0.35),), "bearings": ((0.0, 1e7, 0.0), (1.0, 1e7, 0.0))},
}


def friswell_disk(x: float, outer: float, rho: float, **unbalance: float) -> rb.Disk:
    """The book's 70 mm wide steel disk on a 50 mm bore, inertias from its geometry."""
    width, bore = 0.07, 0.05
    mass = rho * math.pi * width * (outer**2 - bore**2) / 4.0
    jp = mass * (outer**2 + bore**2) / 8.0
    jd = jp / 2.0 + mass * width**2 / 12.0
    return rb.Disk(x=x, mass=mass, Jd=jd, Jp=jp, **unbalance)


def friswell_model(name: str, *, eccentricity: float = 0.0) -> rb.Rotor:
    """Friswell et al.'s example ``name`` ("5.9.1", "5.9.5", "5.9.9") at full precision.

    examples/friswell_5_9_*.toml round the disk data to 5-6 digits, which moves some
    frequencies by ~6e-6, more than the book's printed digits allow; here the disks
    come from their geometry as in the book. ``eccentricity`` (m) goes on the last
    disk, phase 0.7 rad, for unbalance responses (the book's examples have none).
    """
    spec = FRISWELL[name]
    steel = rb.Material(E=211e9, G=81.2e9, rho=7810.0, name="steel")
    disks = [friswell_disk(x, outer, steel.rho) for x, outer in spec["disks"]]
    if eccentricity:
        disks[-1] = dataclasses.replace(disks[-1], eccentricity=eccentricity, phase=0.7)
    return rb.Rotor(
        segments=(rb.Segment(length=1.5, diameter=0.05, material=steel),),
        disks=tuple(disks),
        bearings=tuple(rb.Bearing(x, k, c) for x, k, c in spec["bearings"]),
        name=f"Friswell et al. example {name}",
    )


def mesh_row(record, group, case, quantity, ours, values, floor, meshes, unit=""):
    """A row for a reference's finest mesh against ``ours``, its convergence in ``extra``.

    ``values`` are the reference on ``meshes`` (coarse to fine). The tolerance is the
    difference of the two finest meshes plus ``floor`` (round-off), relative to ``ours``:
    three times the finest mesh's expected error for an h^2 method.

    Returns
    -------
    row, errors, orders
        The record's row; the absolute errors per mesh; the observed orders between
        successive meshes (``log2`` of the error ratios, NaN where an error is 0).
    """
    scale = abs(ours) if ours != 0 else 1.0
    errors = [abs(v - ours) for v in values]
    orders = [
        math.log2(a / b) if a > 0 and b > 0 else float("nan")
        for a, b in zip(errors[:-1], errors[1:], strict=True)
    ]
    tolerance = (abs(values[-2] - values[-1]) + floor) / scale
    richardson = values[-1] + (values[-1] - values[-2]) / 3.0
    row = record.add(
        group,
        case,
        quantity,
        values[-1],
        ours,
        tolerance,
        unit=unit,
        extra={
            "meshes": list(meshes),
            "ross": list(values),
            "errors": [err / scale for err in errors],
            "orders": orders,
            "richardson_error": abs(richardson - ours) / scale,
        },
    )
    return row, errors, orders


def ross_python(record) -> Path:
    """ROSS's interpreter (its environment built on first use), or the test skipped
    with the reason, recorded in ``record``."""
    import pytest

    from ross_bridge import ensure_ross  # tools/, see tests/conftest.py

    python, reason = ensure_ross()
    if python is None:
        record.skipped = f"ROSS unavailable: {reason}"
        pytest.skip(record.skipped)
    return python
