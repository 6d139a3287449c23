"""Support coefficients that depend on the whirl frequency (and the spin speed).

Tilting-pad bearings and squeeze-film dampers are reduced to stiffness, damping and
added-mass coefficients at several excitation (whirl) frequencies, often at several
spin speeds too. A bearing's ``whirl_table`` holds them: ``frequencies`` (rad/s) and,
optionally, ``speeds`` (rad/s), each coefficient one value per frequency or, with
speeds, one list per speed of one value per frequency. Docs: docs/theory.md
section 13.

At a spin speed ``Omega`` and a whirl frequency ``omega`` the coefficients are
interpolated by PCHIP, first in spin speed, then in whirl frequency, at

    f = |Re omega|,

the damped natural frequency of a root (the imaginary part of ``s = j omega``):
**the assumption** is that a bearing whirling at a damped root behaves as at a
steady whirl of the same frequency (the coefficients are measured or computed for
steady harmonic whirl, and a lightly damped root is nearly that). The support is then
``Z = K(f) + s C(f) + s^2 M(f)``. ``Delta`` is no longer analytic in ``omega`` (it
depends on ``Re omega`` through the coefficients); its zeros are the fixed points
where the coefficients belong to the root's own frequency, which Newton's method
finds from the seeds, and the argument principle's winding number still counts them
(the degree of a continuous map: each simple zero of a nearly analytic function
counts once). The finite-element model takes the coefficients at ``f = Omega``
(synchronous, as for a speed table): exact for the critical speeds (``omega =
Omega``), seeds for the whirl roots. The unbalance response evaluates them at the
running speed, ``f = Omega``. Outside the table the end values are held; roots and
speeds the table does not cover are warned about by the bearing's name
(:func:`uncovered`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from rotorbeam.errors import field_error

__all__ = ["WHIRL_TABLE_KEYS", "WhirlTable"]

#: The coefficient entries of a whirl table (a missing one is 0).
WHIRL_TABLE_KEYS = (
    "kyy", "kyz", "kzy", "kzz",
    "cyy", "cyz", "czy", "czz",
    "myy", "myz", "mzy", "mzz",
)  # fmt: skip
_UNIT = {"k": "N/m", "c": "N s/m", "m": "kg"}


def _axis(name: str, value: Any) -> tuple[float, ...]:
    if isinstance(value, str | bytes) or not hasattr(value, "__len__") or len(value) < 2:
        raise field_error(name, "must be a list of at least 2 values in rad/s", value=value)
    out = []
    for i, v in enumerate(value):
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0 <= v < math.inf:
            raise field_error(f"{name}[{i + 1}]", "must be >= 0 and finite (rad/s)", value=v)
        out.append(float(v))
    if any(b <= a for a, b in zip(out, out[1:], strict=False)):
        raise field_error(name, "must be strictly increasing", value=list(value))
    return tuple(out)


@dataclass(frozen=True)
class WhirlTable:
    """A bearing's coefficients against whirl frequency (and spin speed).

    Parameters
    ----------
    frequencies : sequence of float
        Whirl frequencies of the table, rad/s, strictly increasing, at least two.
    speeds : sequence of float or None
        Spin speeds, rad/s, strictly increasing, at least two; None for a table over
        the whirl frequency alone.
    kyy, ..., mzz : float, sequence or nested sequence
        Each coefficient (N/m, N s/m, kg): one number (constant), one value per
        frequency, or (with ``speeds``) one list per speed of one value per frequency.
    """

    frequencies: tuple[float, ...]
    speeds: tuple[float, ...] | None = None
    kyy: object = 0.0
    kyz: object = 0.0
    kzy: object = 0.0
    kzz: object = 0.0
    cyy: object = 0.0
    cyz: object = 0.0
    czy: object = 0.0
    czz: object = 0.0
    myy: object = 0.0
    myz: object = 0.0
    mzy: object = 0.0
    mzz: object = 0.0

    def __post_init__(self) -> None:
        freqs = _axis("frequencies", self.frequencies)
        object.__setattr__(self, "frequencies", freqs)
        speeds = None if self.speeds is None else _axis("speeds", self.speeds)
        object.__setattr__(self, "speeds", speeds)
        rows = 1 if speeds is None else len(speeds)
        for key in WHIRL_TABLE_KEYS:
            object.__setattr__(self, key, self._entry(key, getattr(self, key), rows, len(freqs)))

    def _entry(self, key: str, value: object, rows: int, columns: int) -> tuple:
        unit = _UNIT[key[0]]

        def number(path: str, v: object) -> float:
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise field_error(path, f"must be a finite number (in {unit})", value=v)
            if key[1] == key[2] and v < 0:
                raise field_error(path, f"a direct coefficient must be >= 0 (in {unit})", value=v)
            return float(v)

        if not isinstance(value, list | tuple):
            v = number(key, value)
            return tuple((v,) * columns for _ in range(rows))
        if self.speeds is None:
            if len(value) != columns:
                raise field_error(
                    key, f"has {len(value)} values but frequencies has {columns}", value=value
                )
            return (tuple(number(f"{key}[{j + 1}]", v) for j, v in enumerate(value)),)
        if len(value) != rows or not all(isinstance(r, list | tuple) for r in value):
            raise field_error(
                key,
                f"must be {rows} lists (one per speed) of {columns} values (one per frequency)",
                value=value,
            )
        out = []
        for i, row in enumerate(value):
            if len(row) != columns:
                raise field_error(
                    f"{key}[{i + 1}]", f"has {len(row)} values, not {columns}", value=row
                )
            out.append(tuple(number(f"{key}[{i + 1}][{j + 1}]", v) for j, v in enumerate(row)))
        return tuple(out)

    def values(self) -> np.ndarray:
        """The table, (P, F, 3, 2, 2): speeds (1 without), frequencies, the matrices."""
        data = np.array([getattr(self, key) for key in WHIRL_TABLE_KEYS])  # (12, P, F)
        return np.moveaxis(data, 0, -1).reshape(data.shape[1], data.shape[2], 3, 2, 2)

    @property
    def isotropic(self) -> bool:
        """True if no coefficient couples ``w`` to its conjugate (section 8)."""
        v = self.values()
        return bool(np.all(v[..., 0, 0] == v[..., 1, 1]) and np.all(v[..., 0, 1] == -v[..., 1, 0]))

    @property
    def damped(self) -> bool:
        """True if any damping coefficient is non-zero."""
        return bool(np.any(self.values()[..., 1, :, :] != 0.0))

    @property
    def holds(self) -> bool:
        """True if the table has direct stiffness somewhere."""
        v = self.values()
        return bool(np.any(v[..., 0, 0, 0] != 0.0) or np.any(v[..., 0, 1, 1] != 0.0))

    def scaled(self, damping: float, circulatory: float) -> WhirlTable:
        """A copy with the damping times ``damping`` and the skew-symmetric stiffness and
        added mass times ``circulatory`` (:meth:`rotorbeam.model.Bearing.with_nonconservative`)."""
        v = self.values().copy()
        v[..., 1, :, :] *= damping
        for kind in (0, 2):
            yz, zy = v[..., kind, 0, 1].copy(), v[..., kind, 1, 0].copy()
            mean, skew = 0.5 * (yz + zy), 0.5 * (yz - zy)
            v[..., kind, 0, 1], v[..., kind, 1, 0] = (
                mean + circulatory * skew,
                mean - circulatory * skew,
            )
        flat = v.reshape(v.shape[0], v.shape[1], 12)
        entries = {}
        for k, key in enumerate(WHIRL_TABLE_KEYS):
            column = flat[..., k]
            entries[key] = column[0].tolist() if self.speeds is None else column.tolist()
        return WhirlTable(frequencies=self.frequencies, speeds=self.speeds, **entries)

    def at(self, spin: np.ndarray, frequency: np.ndarray) -> np.ndarray:
        """The coefficient matrices at spin speeds ``spin`` (P,) and whirl frequencies
        ``frequency`` (N,), P = N or 1: (N, 3, 2, 2), the ends held outside the table."""
        from scipy.interpolate import PchipInterpolator  # (0.6 s to import: on use)

        frequency = np.abs(np.asarray(frequency, dtype=float).reshape(-1))
        spin = np.abs(np.asarray(spin, dtype=float).reshape(-1))
        freqs = np.array(self.frequencies)
        f = np.clip(frequency, freqs[0], freqs[-1])
        table = self.values().reshape(-1, freqs.size, 12)  # (P, F, 12)
        if self.speeds is None:
            out = PchipInterpolator(freqs, table[0], axis=0)(f)
            return out.reshape(-1, 3, 2, 2)
        speeds = np.array(self.speeds)
        held = np.clip(spin, speeds[0], speeds[-1])
        out = np.empty((f.size, 12))
        spins = np.broadcast_to(held, f.shape) if held.size == 1 else held
        for value in np.unique(spins):
            rows = spins == value
            at_speed = PchipInterpolator(speeds, table, axis=0)(value)  # (F, 12)
            out[rows] = PchipInterpolator(freqs, at_speed, axis=0)(f[rows])
        return out.reshape(-1, 3, 2, 2)

    def uncovered(self, spin: float, frequencies: np.ndarray) -> np.ndarray:
        """Which of ``frequencies`` (rad/s, their ``|Re|``) or the spin lie outside."""
        f = np.abs(np.real(np.asarray(frequencies)))
        low, high = self.frequencies[0], self.frequencies[-1]
        out = (f < low * (1 - 1e-12)) | (f > high * (1 + 1e-12))
        if self.speeds is not None and not self.speeds[0] <= abs(spin) <= self.speeds[-1]:
            out = np.ones_like(out)
        return out


def uncovered_notes(bearings, spin: float, roots: np.ndarray, what: str) -> list[str]:
    """Warnings, by bearing name, for the roots (``|Re omega|``) or the spin speed that a
    bearing's whirl table does not cover (``what`` says which analysis)."""
    notes = []
    roots = np.asarray(roots)
    roots = roots[np.isfinite(roots)]
    for number, bearing in enumerate(bearings, start=1):
        table = bearing.whirl_table
        if table is None or roots.size == 0:
            continue
        outside = table.uncovered(spin, roots)
        if outside.any():
            name = bearing.name or f"B{number}"
            listed = ", ".join(f"{abs(w.real):.6g}" for w in roots[outside][:6])
            notes.append(
                f"{what}: {name}'s whirl table (frequencies {table.frequencies[0]:.6g} to "
                f"{table.frequencies[-1]:.6g} rad/s"
                + (
                    f", speeds {table.speeds[0]:.6g} to {table.speeds[-1]:.6g} rad/s"
                    if table.speeds is not None
                    else ""
                )
                + f") does not cover the root(s) at {listed} rad/s (spin {spin:.6g} rad/s): "
                "its end values were held there"
            )
    return notes
