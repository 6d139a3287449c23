"""How numbers and names read in labels: branch names, plain numbers, axis scales.

The figures (:mod:`rotorbeam.plotting`), the report's tables, data files and
interactive figures name Campbell branches and write numbers the same way; the
rules are here, as text and numbers only (no drawing, no matplotlib).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "axes_text",
    "branch_labels",
    "length_scale",
    "plain_number",
    "si_prefixed",
]


def branch_labels(directions: Sequence[str]) -> list[str]:
    """Names of Campbell branches: ``F1, F2, ..., B1, ..., M1, ..., P1, ...`` by
    direction (forward, backward, mixed, planar) and order."""
    counts: dict[str, int] = {}
    labels = []
    for d in directions:
        counts[d] = counts.get(d, 0) + 1
        labels.append(f"{d[0].upper()}{counts[d]}")
    return labels


def plain_number(value: float, digits: int = 4) -> str:
    """A label's number without an exponent where people write none: ``10690`` (not
    ``1.069e+04``), ``440.3``, ``0.0123``."""
    if 1e-3 <= abs(value) < 1e7:
        return f"{value:.0f}" if abs(value) >= 10 ** (digits - 1) else f"{value:.{digits}g}"
    return f"{value:.{digits}g}"


def length_scale(values: object) -> tuple[float, str]:
    """Scale (per m) and unit of a length axis for values of this size, m: mm from
    1 mm, µm from 1 µm (and for zero), nm below."""
    top = float(np.nanmax(np.abs(np.asarray(values, dtype=float)), initial=0.0))
    if top >= 1e-3:
        return 1e3, "mm"
    if top >= 1e-6 or top == 0:
        return 1e6, "µm"
    return 1e9, "nm"


def axes_text(major: float, minor: float, unit: str = "µm", *, chosen: bool = False) -> str:
    """``"82.2 × 78.6 µm"``: an orbit's two semi-axes given in µm, in the unit of the
    larger (µm, mm or nm); given in another ``unit``, or in a ``chosen`` one, in it."""
    if unit != "µm" or chosen:
        return f"{major:.3g} × {minor:.3g} {unit}"
    if major >= 1000:
        return f"{major / 1000:.3g} × {minor / 1000:.3g} mm"
    if major >= 1 or major == 0:
        return f"{major:.3g} × {minor:.3g} µm"
    return f"{major * 1000:.3g} × {minor * 1000:.3g} nm"


def si_prefixed(values: object, unit: str) -> tuple[float, str]:
    """Scale and unit with an SI prefix for values of this size (``1e-6, "MN/m"``)."""
    top = float(np.nanmax(np.abs(np.asarray(values, dtype=float)), initial=0.0))
    for factor, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if top >= factor:
            return 1 / factor, prefix + unit
    return 1.0, unit
