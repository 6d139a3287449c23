"""A bearing's pedestal: a mass on its own springs and dampers to ground, in series.

A bearing on a pedestal pushes the shaft with its impedance ``Z_b(s)`` against the
pedestal, not against ground; the pedestal, a rigid mass ``M_p`` (``diag(m_y, m_z)``)
on its own 2x2 stiffness and damping ``K_p``, ``C_p`` to ground, has the impedance
``Z_p(s) = K_p + s C_p + s^2 M_p`` (``y`` horizontal, ``z`` vertical, the force on the
pedestal ``-Z_p u``; docs/theory.md section 13). With ``w`` the shaft's and ``u`` the
pedestal's displacement at the bearing::

    f_shaft = -Z_b (w - u),     Z_b (w - u) = Z_p u

so the shaft sees the two in series, ``Z_eff = Z_b (Z_b + Z_p)^-1 Z_p``, and the
pedestal moves by ``u = (Z_b + Z_p)^-1 Z_b w``. This module holds the pedestal as a
model value (:class:`Pedestal`) and the 2x2 complex impedance algebra the solvers use
(:func:`impedance`, :func:`series`, :func:`whirl_parts`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import RotorbeamError, field_error

__all__ = [
    "PEDESTAL_KEYS",
    "Pedestal",
    "impedance",
    "pedestal_motion",
    "series",
    "whirl_parts",
]

#: The stiffness and damping entries of a pedestal (its mass is ``mass``).
PEDESTAL_KEYS = ("kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz")
_UNITS = {"k": "N/m", "c": "N s/m"}
#: The bounds of the bearing coefficients (rotorbeam.model), for the same reasons.
_BOUND = {"k": 1e15, "c": 1e12}
MAX_PEDESTAL_MASS = 1e9


def _number(path: str, value: object, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise field_error(path, f"must be a number (in {unit})", value=value)
    number = float(value)
    if not math.isfinite(number):
        raise field_error(path, f"must be a finite number (in {unit})", value=value)
    return number


@dataclass(frozen=True)
class Pedestal:
    """A pedestal under a bearing: a mass on its own stiffness and damping to ground.

    Parameters
    ----------
    mass : float or (float, float)
        Its mass, kg: one value for both directions or the pair ``(m_y, m_z)``; 0 for
        a massless pedestal (then a stiffness, in series with the bearing's).
    kyy, kyz, kzy, kzz : float
        Its stiffness matrix to ground, N/m (``y`` horizontal, ``z`` vertical).
    cyy, cyz, czy, czz : float
        Its damping matrix to ground, N s/m.

    Raises
    ------
    RotorbeamError
        For a pedestal with neither mass nor stiffness (it would not exist), a mass
        in one direction only, negative mass or direct coefficients, or a massless
        pedestal with damping (its first-order mode has no finite-element seed).
    """

    mass: float | tuple[float, float] = 0.0
    kyy: float = 0.0
    kyz: float = 0.0
    kzy: float = 0.0
    kzz: float = 0.0
    cyy: float = 0.0
    cyz: float = 0.0
    czy: float = 0.0
    czz: float = 0.0

    def __post_init__(self) -> None:
        mass = self.mass
        if isinstance(mass, list | tuple):
            if len(mass) != 2:
                raise field_error(
                    "mass", "must be one mass in kg or the pair [m_y, m_z]", value=list(mass)
                )
            pair = tuple(_number(f"mass[{i + 1}]", m, "kg") for i, m in enumerate(mass))
        else:
            pair = (_number("mass", mass, "kg"),) * 2
        for m in pair:
            if not 0.0 <= m <= MAX_PEDESTAL_MASS:
                raise field_error(
                    "mass", f"must lie in [0, {MAX_PEDESTAL_MASS:g}] (in kg)", value=self.mass
                )
        if (pair[0] == 0.0) != (pair[1] == 0.0):
            raise field_error(
                "mass",
                "a pedestal has mass in both directions or in none (a massless one is a "
                "spring in series)",
                value=self.mass,
            )
        object.__setattr__(self, "mass", pair if isinstance(mass, list | tuple) else pair[0])
        for key in PEDESTAL_KEYS:
            unit = _UNITS[key[0]]
            value = _number(key, getattr(self, key), unit)
            bound = _BOUND[key[0]]
            if not -bound <= value <= bound:
                raise field_error(
                    key, f"must lie in [-{bound:g}, {bound:g}] (in {unit})", value=value
                )
            if key[1] == key[2] and value < 0.0:
                raise field_error(
                    key, f"a direct coefficient must be zero or positive (in {unit})", value=value
                )
            object.__setattr__(self, key, value)
        if pair[0] == 0.0 and self.kyy == 0.0 and self.kzz == 0.0:
            raise field_error(
                "pedestal",
                "has zero mass and zero stiffness: give its mass (kg) and/or its stiffness "
                "kyy, kzz (N/m) to ground",
                value={"mass": self.mass, "kyy": self.kyy, "kzz": self.kzz},
            )
        if pair[0] == 0.0 and (self.kyy == 0.0 or self.kzz == 0.0):
            raise field_error(
                "pedestal",
                "a massless pedestal needs stiffness in both directions (kyy > 0 and kzz > 0)",
                value={"kyy": self.kyy, "kzz": self.kzz},
            )
        if pair[0] == 0.0 and self.damped:
            raise field_error(
                "pedestal",
                "a massless pedestal with damping is not supported (its first-order mode has "
                "no finite-element seed): give its mass",
                value={"cyy": self.cyy, "czz": self.czz},
            )

    @property
    def masses(self) -> tuple[float, float]:
        """``(m_y, m_z)``, kg."""
        if isinstance(self.mass, tuple):
            return self.mass
        return (self.mass, self.mass)

    @property
    def massless(self) -> bool:
        """True for a pedestal without mass (a spring in series with the bearing)."""
        return self.masses[0] == 0.0

    @property
    def damped(self) -> bool:
        """True if any damping coefficient is non-zero."""
        return any(getattr(self, k) != 0.0 for k in PEDESTAL_KEYS[4:])

    @property
    def isotropic(self) -> bool:
        """True if the pedestal does not couple ``w`` to its conjugate (docs/theory.md
        section 8): ``m_y = m_z``, ``kyy = kzz``, ``kyz = -kzy``, the same for damping."""
        my, mz = self.masses
        return (
            my == mz
            and self.kyy == self.kzz
            and self.kyz == -self.kzy
            and self.cyy == self.czz
            and self.cyz == -self.czy
        )

    def matrices(self) -> np.ndarray:
        """Stiffness (N/m), damping (N s/m) and mass (kg) matrices, shape (3, 2, 2)."""
        my, mz = self.masses
        return np.array(
            [
                [[self.kyy, self.kyz], [self.kzy, self.kzz]],
                [[self.cyy, self.cyz], [self.czy, self.czz]],
                [[my, 0.0], [0.0, mz]],
            ]
        )

    def with_damping(self, factor: float) -> Pedestal:
        """A copy with every damping coefficient multiplied by ``factor``."""
        values = {k: getattr(self, k) for k in PEDESTAL_KEYS[:4]}
        values |= {k: getattr(self, k) * factor for k in PEDESTAL_KEYS[4:]}
        return Pedestal(mass=self.mass, **values)

    def with_circulatory(self, factor: float) -> Pedestal:
        """A copy with the skew-symmetric part of the stiffness, ``(kyz - kzy) / 2``,
        multiplied by ``factor`` (``0``: the conservative pedestal)."""
        mean, skew = 0.5 * (self.kyz + self.kzy), 0.5 * (self.kyz - self.kzy)
        values = {k: getattr(self, k) for k in PEDESTAL_KEYS}
        values["kyz"], values["kzy"] = mean + factor * skew, mean - factor * skew
        return Pedestal(mass=self.mass, **values)


def impedance(matrices: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``K + s C + s^2 M`` for coefficient matrices (..., 3, 2, 2) at eigenvalues ``s`` (N,).

    Returns complex (N, 2, 2) (the leading axis of ``matrices``, if any, of size N or 1).
    """
    s = np.asarray(s, dtype=complex).reshape(-1, 1, 1)
    m = np.asarray(matrices)
    return m[..., 0, :, :] + s * m[..., 1, :, :] + s * s * m[..., 2, :, :]


def series(bearing: np.ndarray, pedestal: np.ndarray) -> np.ndarray:
    """``Z_b (Z_b + Z_p)^-1 Z_p`` of impedances (N, 2, 2): the two in series."""
    return bearing @ _solve(bearing + pedestal, pedestal)


def pedestal_motion(bearing: np.ndarray, pedestal: np.ndarray) -> np.ndarray:
    """``(Z_b + Z_p)^-1 Z_b``, (N, 2, 2): the pedestal's motion per unit shaft motion."""
    return _solve(bearing + pedestal, bearing)


def _solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.solve(matrix, rhs)
    except np.linalg.LinAlgError:
        raise RotorbeamError(
            "a frequency asked is exactly one at which a pedestal vibrates with the shaft "
            "held still (det(Z_b + Z_p) = 0): move it off that frequency"
        ) from None


def whirl_parts(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The 2x2 ``y, z`` matrices (..., 2, 2) in the forward/backward coordinates.

    With ``[y, z] = U [A, B]`` (docs/theory.md section 8) ``U^-1 Z U = [[d, c], [c_m, d_m]]``::

        d   = (zyy + zzz)/2 + j (zzy - zyz)/2     c   = (zyy - zzz)/2 + j (zyz + zzy)/2
        d_m = (zyy + zzz)/2 - j (zzy - zyz)/2     c_m = (zyy - zzz)/2 - j (zyz + zzy)/2

    For real ``Z`` these are the direct and conjugate parts and their conjugates; for
    ``K + s C + s^2 M`` at complex ``s`` the mirrored ones conjugate the coefficients,
    not ``s``. Returns ``(d, c, d_m, c_m)``.
    """
    yy, yz = z[..., 0, 0], z[..., 0, 1]
    zy, zz = z[..., 1, 0], z[..., 1, 1]
    mean, half = 0.5 * (yy + zz), 0.5 * (yy - zz)
    skew, sym = 0.5j * (zy - yz), 0.5j * (yz + zy)
    return mean + skew, half + sym, mean - skew, half - sym
