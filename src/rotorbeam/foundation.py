"""A foundation given by its measured receptances under a bearing.

A foundation (a casing, a frame, a pedestal too complex to model) is often known only
by its receptance matrix ``H(omega)`` at the bearing, measured at real frequencies:
displacement per unit force, m/N, complex, in the lateral axes ``y`` (horizontal) and
``z`` (vertical). In series with the bearing it acts as the pedestal of
docs/theory.md section 13 with ``Z_p = H^-1``::

    Z_eff = Z_b (Z_b + H^-1)^-1 H^-1 = Z_b (I + H Z_b)^-1

(no inverse of ``H`` needed). Measured values exist at real frequencies only, so the
foundation enters the analyses at real frequencies: the unbalance response (at
``omega = Omega``) and any frequency response. Whirl roots lie at complex frequencies,
where a table has no values: they need a modal fit of the foundation (a mass on
springs and dampers: give it as the bearing's ``pedestal``), and a root search on a
rotor with a receptance table is refused with that message. Between the table's
frequencies ``H`` is interpolated by PCHIP in its real and imaginary parts (as the
bearing tables in spin speed); outside the table the end values are held, with a
warning naming the bearing. A negative (backward) frequency takes
``H(-omega) = conj(H(omega))``, the receptance of a real structure.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import cast

import numpy as np

from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_error

__all__ = ["RECEPTANCE_KEYS", "Foundation"]

#: The entries of the receptance matrix, each a list of ``[real, imaginary]`` pairs (m/N).
RECEPTANCE_KEYS = ("hyy", "hyz", "hzy", "hzz")


def _pairs(key: str, value: object, rows: int) -> tuple[complex, ...]:
    if not isinstance(value, list | tuple) or len(value) != rows:
        raise field_error(
            key,
            f"must be a list of {rows} [real, imaginary] pairs in m/N, one per frequency",
            value=value,
        )
    out = []
    for i, pair in enumerate(value):
        path = f"{key}[{i + 1}]"
        if isinstance(pair, complex):
            number = pair
        elif isinstance(pair, list | tuple) and len(pair) == 2:
            parts = []
            for part in pair:
                if isinstance(part, bool) or not isinstance(part, int | float):
                    raise field_error(path, "must be a pair [real, imaginary] in m/N", value=pair)
                parts.append(float(part))
            number = complex(parts[0], parts[1])
        else:
            raise field_error(path, "must be a pair [real, imaginary] in m/N", value=pair)
        if not (math.isfinite(number.real) and math.isfinite(number.imag)):
            raise field_error(path, "must be finite (in m/N)", value=pair)
        out.append(number)
    return tuple(out)


@dataclass(frozen=True)
class Foundation:
    """Measured receptances of the foundation under a bearing (module docstring).

    Parameters
    ----------
    frequencies : sequence of float
        Frequencies of the table, rad/s, strictly increasing, at least two, >= 0.
    hyy, hyz, hzy, hzz : sequence of [float, float] or complex
        The receptance matrix's entries at each frequency, m/N, as ``[real,
        imaginary]`` pairs; ``hyz``, ``hzy`` may be left out (zero).

    Raises
    ------
    RotorbeamError
        For a table that is not strictly increasing, entries of the wrong length, or a
        receptance matrix that is singular at one of its frequencies.
    """

    frequencies: tuple[float, ...]
    hyy: tuple[complex, ...]
    hzz: tuple[complex, ...]
    hyz: tuple[complex, ...] | None = None
    hzy: tuple[complex, ...] | None = None

    def __post_init__(self) -> None:
        value = self.frequencies
        if isinstance(value, str | bytes) or not hasattr(value, "__len__") or len(value) < 2:
            raise field_error(
                "frequencies", "must be a list of at least 2 frequencies in rad/s", value=value
            )
        freqs = []
        for i, f in enumerate(value):
            if isinstance(f, bool) or not isinstance(f, int | float) or not 0 <= f < math.inf:
                raise field_error(
                    f"frequencies[{i + 1}]", "must be >= 0 and finite (rad/s)", value=f
                )
            freqs.append(float(f))
        if any(b <= a for a, b in zip(freqs, freqs[1:], strict=False)):
            raise field_error("frequencies", "must be strictly increasing", value=list(value))
        object.__setattr__(self, "frequencies", tuple(freqs))
        rows = len(freqs)
        for key in RECEPTANCE_KEYS:
            entry = getattr(self, key)
            if entry is None:
                entry = [[0.0, 0.0]] * rows
            object.__setattr__(self, key, _pairs(key, list(entry), rows))
        det = np.linalg.det(self.table())
        scale = np.abs(self.table()).max(axis=(1, 2)) ** 2
        bad = np.flatnonzero(np.abs(det) <= 1e-14 * scale)
        if bad.size:
            raise field_error(
                "hyy",
                f"the receptance matrix is singular at {freqs[bad[0]]:g} rad/s (row "
                f"{bad[0] + 1}): a foundation must move under a force in both directions",
                value=self.hyy[bad[0]],
            )

    @property
    def isotropic(self) -> bool:
        """True if ``H`` does not couple ``w`` to its conjugate (docs/theory.md section 8):
        ``hyy = hzz`` and ``hyz = -hzy`` at every frequency."""
        hyz, hzy = (cast(tuple[complex, ...], h) for h in (self.hyz, self.hzy))  # set when built
        return all(
            a == d and b == -c for a, b, c, d in zip(self.hyy, hyz, hzy, self.hzz, strict=True)
        )

    def table(self) -> np.ndarray:
        """The receptance matrices, (F, 2, 2) complex, m/N."""
        h = np.empty((len(self.frequencies), 2, 2), dtype=complex)
        h[:, 0, 0], h[:, 0, 1] = self.hyy, self.hyz
        h[:, 1, 0], h[:, 1, 1] = self.hzy, self.hzz
        return h

    def receptance(self, omega: np.ndarray, *, label: str = "a bearing") -> np.ndarray:
        """``H`` at real frequencies ``omega`` (N,), (N, 2, 2), m/N (module docstring).

        Raises
        ------
        RotorbeamError
            For a complex frequency: the table has no values there.
        """
        omega = np.asarray(omega).reshape(-1)
        if np.iscomplexobj(omega) and np.any(omega.imag != 0.0):
            raise RotorbeamError(
                f"{label}: a foundation given by measured receptances has values at real "
                "frequencies only, and whirl roots lie at complex ones: roots, critical "
                "speeds, Campbell diagrams and stability need a modal fit of it (give it as "
                "the bearing's pedestal: mass, stiffness and damping); the unbalance "
                "response uses the table"
            )
        w = np.abs(omega.real)
        freqs = np.array(self.frequencies)
        low, high = freqs[0], freqs[-1]
        if np.any((w < low) | (w > high)):
            warnings.warn(
                f"{label}: frequencies outside its foundation's receptance table ({low:.6g} to "
                f"{high:.6g} rad/s) were used; the end values are held there",
                RotorbeamWarning,
                stacklevel=4,
            )
        from scipy.interpolate import PchipInterpolator  # (0.6 s to import: on use)

        table = self.table().reshape(len(freqs), -1)
        held = np.clip(w, low, high)
        real = PchipInterpolator(freqs, table.real, axis=0)(held)
        imag = PchipInterpolator(freqs, table.imag, axis=0)(held)
        h = (real + 1j * imag).reshape(-1, 2, 2)
        # A real structure: H(-omega) = conj(H(omega)).
        return np.where((omega.real < 0)[:, None, None], np.conj(h), h)
