"""The report's notes: findings about the results the reader should not miss.

Critical speeds outside the speed range or inside the operating range, close modes,
unstable whirl branches, anisotropic or undamped supports, no unbalance, stresses
over the allowable: each in plain words, from the results (nothing is computed here).
"""

from __future__ import annotations

import numpy as np

from rotorbeam.analysis import Campbell, CriticalSpeeds
from rotorbeam.labels import branch_labels
from rotorbeam.layout import Layout
from rotorbeam.model import Rotor
from rotorbeam.report.records import NearCritical, Options
from rotorbeam.report.sweep import UNDAMPED_NEAR

__all__ = ["CLOSE_MODES", "notes", "unstable_branches"]

#: Two critical speeds of one direction closer than this (relative) are "close".
CLOSE_MODES = 0.01


def unstable_branches(diagram: Campbell) -> list[tuple[str, float, float, float, float]]:
    """The Campbell branches that are unstable somewhere: ``(label, from, to, least log
    decrement, at speed)``, speeds in rad/s, in branch order."""
    labels = branch_labels(diagram.direction)
    unstable = diagram.unstable
    found = []
    for b in np.flatnonzero(unstable.any(axis=0)):
        where = diagram.speed[unstable[:, b]]
        decrement = np.where(unstable[:, b], diagram.log_dec[:, b], np.inf)
        k = int(np.argmin(decrement))
        found.append(
            (
                labels[b],
                float(where.min()),
                float(where.max()),
                float(decrement[k]),
                float(diagram.speed[k]),
            )
        )
    return found


def notes(
    rotor: Rotor,
    options: Options,
    critical: CriticalSpeeds,
    near: tuple[NearCritical, ...],
    lay: Layout,
    diagram: Campbell | None = None,
) -> list[str]:
    """Findings the reader should not miss, in plain words (``lay``: the rotor's layout,
    for its unbalance)."""
    found = []
    if diagram is not None:
        for label, start, stop, least, at in unstable_branches(diagram):
            found.append(
                f"UNSTABLE: the whirl branch {label} of the Campbell diagram has a negative "
                f"logarithmic decrement from {start:.6g} to {stop:.6g} rad/s (down to "
                f"{least:.3g} at {at:.6g} rad/s): a vibration in that mode grows instead of "
                "dying out, and the rotor must not run there. Cross-coupled support "
                "stiffness (kyz != kzy) usually drives it; more damping or less "
                "cross-coupling is the cure."
            )
    low, high = options.speed_range
    for direction in ("forward", "backward"):
        speeds = critical.direction(direction)
        outside = speeds[(speeds < low) | (speeds > high)]
        if outside.size:
            listed = ", ".join(f"{s:.6g}" for s in outside)
            found.append(
                f"{direction} critical speed(s) {listed} rad/s lie outside the speed range "
                f"{low:.6g}-{high:.6g} rad/s: they are listed in the critical speeds table "
                "only (marked there), not in the headlines, sweeps, orbits, mode shapes or "
                "stresses."
            )
        ordered = np.sort(speeds)
        for a, b in zip(ordered[:-1], ordered[1:], strict=True):
            if b - a < CLOSE_MODES * b:
                found.append(
                    f"two {direction} critical speeds lie close together ({a:.6g} and "
                    f"{b:.6g} rad/s): their response peaks merge, and each reading of them "
                    "is less certain than usual."
                )
    if options.operating_range is not None:
        op_low, op_high = options.operating_range
        for direction in ("forward", "backward"):
            for k, speed in enumerate(critical.direction(direction), start=1):
                if op_low <= speed <= op_high:
                    found.append(
                        f"the {direction} critical speed {k} ({speed:.6g} rad/s) lies inside "
                        f"the operating range {op_low:.6g}-{op_high:.6g} rad/s."
                    )
    if not rotor.isotropic:
        names = ", ".join(f"B{i}" for i, b in enumerate(rotor.bearings, start=1) if not b.isotropic)
        found.append(
            f"anisotropic supports ({names}): the orbits are ellipses, forward and backward "
            "whirl couple, and the unbalance excites the backward modes too. The response "
            "shown is the orbit's semi-major axis; the 'backward' response plots show the "
            "same (physical) response, read at the backward critical speeds."
        )
    if not rotor.damped:
        found.append(
            "the bearings have no damping: the response at a critical speed is unbounded. "
            "The sweep stops short of each critical speed, and the response and stresses "
            f"'near' a critical speed are shown at {UNDAMPED_NEAR:g} times it; their size "
            "depends on that choice. Give the bearings damping (c) for realistic amplitudes."
        )
    if not np.any(lay.unbalance != 0):
        found.append(
            "no disk has an eccentricity: the unbalance response and the stresses are zero. "
            "Give a disk an eccentricity (and phase) to see them."
        )
    allowable = options.allowable_stress
    if allowable is not None:
        for item in near:
            if item.stress.max_reduced > allowable:
                found.append(
                    f"near the forward critical speed {item.mode} ({item.speed:.6g} rad/s) the "
                    f"reduced stress reaches {item.stress.max_reduced / 1e6:.4g} MPa at x = "
                    f"{item.stress.x_max:.4g} m, above the allowable "
                    f"{allowable / 1e6:.4g} MPa."
                )
    return found
