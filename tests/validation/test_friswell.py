"""Validation against Friswell et al. (2010), examples 5.9.1, 5.9.5 and 5.9.9.

Reference data: ``data/friswell_examples.csv`` (the book's six-element values and
ROSS 3.1's six-element log decrements, from ``data/friswell_examples.md``); the
models are ``examples/friswell_5_9_*.toml``.

The book's numbers are those of a six-element finite-element model (nodes every
0.25 m), printed to 4-5 digits, so they differ from the exact answer by the
six-element discretisation error, up to ~5e-4 on the higher modes. The tolerance of
each entry is what that reference can claim, estimated without using our answer:

    tol = (half a unit of the last printed digit + |FE6 - FE_inf|) / |printed| + 1e-6

where FE6 is the six-element model (rotorbeam.fem on the book's mesh, the same
Timoshenko element as the book's and ROSS's) and FE_inf the Richardson
extrapolation (h^2) of 8x and 16x refined meshes, good to ~1e-8 here; the 1e-6 is
what we claim for FE_inf against the exact answer. Two more groups back this up:
the book's values are FE6 to their printed digits (so the tolerance is the
reference's real error bar), and FE_inf agrees with ours to 1e-6. The models are
built from the book's geometry (validation_tools.friswell_model), not from
examples/*.toml, whose rounded disk data move some frequencies by ~6e-6.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbeam.fem import fe_model, whirl_eigenvalues

try:
    from validation_tools import (
        RPM,
        Record,
        friswell_model,
        half_unit,
        lowest_whirl,
        read_csv,
    )
except ImportError:  # tests/validation imported as a package
    from .validation_tools import (
        RPM,
        Record,
        friswell_model,
        half_unit,
        lowest_whirl,
        read_csv,
    )

BOOK_ELEMENT = 0.25  # m: the book's six-element mesh
#: Converged FE (Richardson) against ours: the FE reference's own error is ~1e-8 here.
CONVERGED_TOLERANCE = 1e-6

ROWS = read_csv("friswell_examples.csv")
CASES = sorted({(r["example"], int(r["spin_rpm"])) for r in ROWS})
QUANTITY = {
    "whirl": "whirl frequency",
    "damped": "damped natural frequency",
    "modulus": "|s| ('undamped natural frequency')",
    "log_dec": "log decrement",
}


@pytest.fixture(scope="module")
def record():
    record = Record(
        "friswell",
        "Friswell et al. (2010), examples 5.9.1, 5.9.5, 5.9.9",
        "Friswell, Penny, Garvey & Lees, Dynamics of Rotating Machines (Cambridge, 2010), "
        "chapter 5, six-element values (data/friswell_examples.csv, from "
        "shared/validation/friswell_examples.md); log decrements of 5.9.5 from ROSS 3.1 "
        "with six elements",
        notes=[
            "Tolerance = (half a unit of the last printed digit + |FE6 - FE_inf|) / |printed| "
            "+ 1e-6: "
            "the book's own six-element discretisation error, estimated from finite-element "
            "models alone (FE6 on the book's mesh, FE_inf the h^2 Richardson extrapolation "
            "of 8x and 16x refined meshes), plus its rounding, plus the 1e-6 we claim for "
            "FE_inf.",
            "Group 'reference check': the book's printed values are the six-element model's "
            "to the printed digits (tolerance: half a unit of the last digit).",
            "Group 'converged FE': FE_inf against ours, tolerance 1e-6.",
        ],
    )
    yield record
    record.write()


def fe_table(rotor, spin: float, element: float, count: int) -> np.ndarray:
    """``(frequency, log_dec, |s|)`` of the ``count`` lowest non-overdamped FE roots."""
    model = fe_model(rotor, elements_per_field=1, max_element_length=element * (1 + 1e-12))
    roots = whirl_eigenvalues(model, spin)
    s = roots.s[~roots.overdamped]
    # The log decrement from s itself: WhirlEigenvalues.log_dec warns on an
    # undamped model (see the xfail test below).
    table = np.column_stack([np.abs(s.imag), -2 * np.pi * s.real / np.abs(s.imag), np.abs(s)])
    return table[np.argsort(table[:, 0], kind="stable")][:count]


def value(table: np.ndarray | list, mode: int, quantity: str) -> float:
    frequency, log_dec, modulus = table[mode - 1]
    if quantity == "whirl":
        return frequency
    if quantity == "damped":
        return frequency / (2 * math.pi)
    if quantity == "modulus":
        return modulus / (2 * math.pi)
    return log_dec


@pytest.mark.parametrize("case", CASES, ids=[f"{e}-{rpm}rpm" for e, rpm in CASES])
def test_friswell_example(record, case):
    name, rpm = case
    rotor = friswell_model(name)
    spin = rpm * RPM
    ours = [
        (f, d, math.hypot(f, d * f / (2 * math.pi))) for f, d, _ in lowest_whirl(rotor, spin, 6)
    ]
    # |s| = |omega| = hypot(Re omega, Im omega), Im omega = log_dec Re omega / (2 pi).
    six = fe_table(rotor, spin, BOOK_ELEMENT, 6)
    fine = fe_table(rotor, spin, BOOK_ELEMENT / 8, 6)
    finer = fe_table(rotor, spin, BOOK_ELEMENT / 16, 6)
    converged = finer + (finer - fine) / 3
    rows = []
    for entry in (r for r in ROWS if r["example"] == name and int(r["spin_rpm"]) == rpm):
        mode, quantity = int(entry["mode"]), entry["quantity"]
        printed = float(entry["printed"])
        rounding = half_unit(entry["printed"])
        fe6, fe_inf = value(six, mode, quantity), value(converged, mode, quantity)
        what = f"mode {mode} {QUANTITY[quantity]} at {rpm} rpm"
        tolerance = (rounding + abs(fe6 - fe_inf)) / abs(printed) + CONVERGED_TOLERANCE
        rows.append(
            record.add(
                f"example {name}",
                entry["source"],
                what,
                printed,
                value(ours, mode, quantity),
                tolerance,
                unit=entry["unit"],
                extra={"six_element": fe6, "fe_inf": fe_inf},
            )
        )
        rows.append(
            record.add(
                "reference check",
                f"example {name}: printed vs six-element FE",
                what,
                printed,
                fe6,
                rounding / abs(printed) * (1 + 1e-9),
                unit=entry["unit"],
            )
        )
        rows.append(
            record.add(
                "converged FE",
                f"example {name}: FE_inf vs ours",
                what,
                fe_inf,
                value(ours, mode, quantity),
                CONVERGED_TOLERANCE,
                unit=entry["unit"],
            )
        )
    assert rows
    record.check(rows)


def test_fe_log_decrement_of_an_undamped_model_does_not_warn(record):
    # The FE reference's log decrements of an undamped model are zero to the round-off
    # of its eigen-solve (1e-9: the eigenvalues' real parts are ~1e-12 of their size)
    # and give no warning (this found a bug: 0 * inf inside np.where warned).
    row = record.add(
        "FE reference",
        "rotorbeam.fem.WhirlEigenvalues.log_dec, example 5.9.1 (undamped)",
        "largest |log decrement| of an undamped FE model, without a warning",
        0.0,
        math.nan,
        1e-9,
    )
    rotor = friswell_model("5.9.1")
    roots = whirl_eigenvalues(fe_model(rotor, elements_per_field=8), 0.0)
    row.ours = float(np.abs(roots.log_dec[~roots.overdamped]).max())
    row.error = row.ours
    record.check([row])
