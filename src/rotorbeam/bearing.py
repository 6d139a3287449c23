"""A rotor's supports: the :class:`Bearing` and the names of its coefficients.

A bearing is isotropic (``k``, ``c``), a 2x2 matrix of stiffness, damping and added
mass in the lateral axes ``y``, ``z`` (cross-coupled, possibly a table over the spin
speed), a magnetic bearing (:mod:`rotorbeam.amb`) or a table over the whirl frequency
(:mod:`rotorbeam.whirl_table`), on ground, on a pedestal (:mod:`rotorbeam.pedestal`) or
on a measured foundation (:mod:`rotorbeam.foundation`); it checks itself when built.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, cast

import numpy as np

from rotorbeam.amb import MagneticBearing
from rotorbeam.errors import field_error, field_path
from rotorbeam.foundation import Foundation
from rotorbeam.limits import MAX_DAMPING, MAX_MASS, MAX_SPEED, MAX_STIFFNESS, bounded, finite
from rotorbeam.pedestal import Pedestal
from rotorbeam.whirl_table import WhirlTable

__all__ = [
    "Bearing",
    "STIFFNESS_KEYS",
    "DAMPING_KEYS",
    "MASS_KEYS",
    "COEFFICIENT_KEYS",
    "COEFFICIENT_UNITS",
    "COEFFICIENT_BOUNDS",
    "TORSIONAL_AXIAL_KEYS",
    "DIRECT_KEYS",
]

#: The coefficients of a support, in the order of the model file: stiffness (N/m),
#: damping (N s/m) and added mass (kg), each a 2x2 matrix in the lateral axes y, z.
STIFFNESS_KEYS = ("kyy", "kyz", "kzy", "kzz")
DAMPING_KEYS = ("cyy", "cyz", "czy", "czz")
MASS_KEYS = ("myy", "myz", "mzy", "mzz")
COEFFICIENT_KEYS = STIFFNESS_KEYS + DAMPING_KEYS + MASS_KEYS
COEFFICIENT_UNITS = dict.fromkeys(STIFFNESS_KEYS, "N/m") | dict.fromkeys(DAMPING_KEYS, "N s/m")
COEFFICIENT_UNITS |= dict.fromkeys(MASS_KEYS, "kg")
#: Largest magnitude of each coefficient (the bounds of :mod:`rotorbeam.limits`).
COEFFICIENT_BOUNDS = (
    dict.fromkeys(STIFFNESS_KEYS, MAX_STIFFNESS)
    | dict.fromkeys(DAMPING_KEYS, MAX_DAMPING)
    | dict.fromkeys(MASS_KEYS, MAX_MASS)
)
#: A support's torsional and axial terms (rotorbeam.torsion): key, unit, largest value,
#: whether inf (rigid) is allowed.
TORSIONAL_AXIAL_KEYS = (
    ("kt", "N m/rad", MAX_STIFFNESS, True),
    ("ct", "N m s/rad", MAX_DAMPING, False),
    ("kx", "N/m", MAX_STIFFNESS, True),
    ("cx", "N s/m", MAX_DAMPING, False),
)
#: Direct (diagonal) coefficients: negative only with ``allow_negative``.
DIRECT_KEYS = ("kyy", "kzz", "cyy", "czz", "myy", "mzz")


@dataclass(frozen=True)
class Bearing:
    """A support: isotropic, anisotropic, cross-coupled, possibly speed-dependent.

    The force on the shaft is ``-K [w_y, w_z] - C [w_y', w_z'] - M [w_y'', w_z'']``
    with 2x2 matrices in the lateral axes ``y``, ``z`` (docs/theory.md section 8).
    Give either the isotropic shorthand ``k``, ``c`` or any of the matrix entries
    (a missing entry is 0), not both.

    Parameters
    ----------
    x : float
        Axial position, m.
    k : float or None
        Isotropic stiffness, N/m (``kyy = kzz = k``); ``math.inf`` for a rigid
        (pinned) support.
    c : float or None
        Isotropic viscous damping, N s/m (``cyy = czz = c``).
    kyy, kyz, kzy, kzz : float or sequence of float
        Stiffness matrix, N/m; a sequence (one value per entry of ``speeds``) for a
        speed-dependent support.
    cyy, cyz, czy, czz : float or sequence of float
        Damping matrix, N s/m.
    myy, myz, mzy, mzz : float or sequence of float
        Added mass matrix, kg (seals, squeeze-film dampers).
    speeds : sequence of float or None
        Spin speeds of a coefficient table, rad/s, strictly increasing, at least two.
        Between them the coefficients are interpolated by monotone piecewise-cubic
        Hermite interpolation (PCHIP); outside, the end rows are held (with a warning).
    allow_negative : bool
        Accept negative direct coefficients (magnetic bearings, some seals).
    name : str
        Label in tables and warnings (default ``B<number>``).
    kt, ct : float
        Torsional support to ground: stiffness, N m/rad (``math.inf``: clamped), and
        viscous damping, N m s/rad. Only the torsional analyses read them
        (:mod:`rotorbeam.torsion`); a lateral bearing gives no torsional restraint.
    kx, cx : float
        Thrust bearing: axial stiffness, N/m (``math.inf``: fixed), and damping,
        N s/m. Only the axial analyses read them.
    offset : float or (float, float)
        Static position of the support's centre from the line of the others, m (the
        alignment): one number is vertical (``z``), a pair is ``(y, z)``. Only the
        static line (:mod:`rotorbeam.analysis.static_line`) uses it.
    pedestal : Pedestal, dict or None
        The pedestal the bearing stands on (:class:`~rotorbeam.pedestal.Pedestal`, in
        series with it; docs/theory.md section 13); None for a bearing on ground.
    amb : MagneticBearing, dict or None
        An active magnetic bearing (:class:`~rotorbeam.amb.MagneticBearing`: its
        negative stiffness, current gain and PID controller) in place of the
        coefficients; None for a passive bearing.
    foundation : Foundation, dict or None
        Measured receptances of the foundation under the bearing
        (:class:`~rotorbeam.foundation.Foundation`, in series with it): for the
        unbalance response only (roots need a modal fit, a ``pedestal``).
    whirl_table : WhirlTable, dict or None
        Coefficients against the whirl frequency, and optionally the spin speed
        (:class:`~rotorbeam.whirl_table.WhirlTable`), in place of the coefficients.
    """

    x: float
    k: float | None = None
    c: float | None = None
    kyy: float | tuple[float, ...] = 0.0
    kyz: float | tuple[float, ...] = 0.0
    kzy: float | tuple[float, ...] = 0.0
    kzz: float | tuple[float, ...] = 0.0
    cyy: float | tuple[float, ...] = 0.0
    cyz: float | tuple[float, ...] = 0.0
    czy: float | tuple[float, ...] = 0.0
    czz: float | tuple[float, ...] = 0.0
    myy: float | tuple[float, ...] = 0.0
    myz: float | tuple[float, ...] = 0.0
    mzy: float | tuple[float, ...] = 0.0
    mzz: float | tuple[float, ...] = 0.0
    speeds: tuple[float, ...] | None = None
    allow_negative: bool = False
    name: str = ""
    kt: float = 0.0
    ct: float = 0.0
    kx: float = 0.0
    cx: float = 0.0
    offset: float | tuple[float, float] = 0.0
    pedestal: Pedestal | None = None
    amb: MagneticBearing | None = None
    foundation: Foundation | None = None
    whirl_table: WhirlTable | None = None
    #: The coefficients as a table, (12, P): COEFFICIENT_KEYS by table row.
    _values: tuple[tuple[float, ...], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", finite("x", self.x, "m"))
        object.__setattr__(self, "offset", _offset(self.offset))
        if not isinstance(self.allow_negative, bool):
            raise field_error("allow_negative", "must be true or false", value=self.allow_negative)
        if not isinstance(self.name, str):
            raise field_error("name", "must be a string", value=self.name)
        for key, unit, high, rigid in TORSIONAL_AXIAL_KEYS:
            value = bounded(key, getattr(self, key), unit, 0.0, high, allow_inf=rigid)
            object.__setattr__(self, key, value)
        self._check_pedestal()
        given = [key for key in COEFFICIENT_KEYS if _given(getattr(self, key))]
        self._check_amb(given)
        self._check_foundation()
        self._check_whirl_table(given)
        if self.k is not None or self.c is not None:
            self._isotropic_shorthand(given)
            return
        speeds = self._speeds()
        rows = 1 if speeds is None else len(speeds)
        values = []
        for key in COEFFICIENT_KEYS:
            column = self._coefficient(key, getattr(self, key), speeds, rows)
            value = getattr(self, key)
            object.__setattr__(self, key, column if isinstance(value, list | tuple) else column[0])
            values.append(column)
        object.__setattr__(self, "_values", tuple(values))

    def _table_of(self, name: str, kind: type, what: str) -> Any:
        """The field ``name`` as a ``kind`` (a table given as a dict is read into one, in
        place), or None; anything else is refused naming the field and ``what``."""
        value = getattr(self, name)
        if isinstance(value, dict):
            with field_path(name):
                value = kind(**value)
            object.__setattr__(self, name, value)
        if value is not None and not isinstance(value, kind):
            raise field_error(name, what, value=value)
        return value

    def _check_pedestal(self) -> None:
        pedestal = self._table_of(
            "pedestal", Pedestal, "must be a table of mass, kyy, ..., czz (or None)"
        )
        if pedestal is None:
            return
        if self.k == math.inf:
            raise field_error(
                "k",
                "a rigid bearing on a pedestal is the pedestal itself: give the pedestal's "
                "mass, stiffness and damping as this bearing's (k = finite)",
                value=self.k,
            )
        if pedestal.massless:
            dynamic = [self.c] + [getattr(self, key) for key in DAMPING_KEYS + MASS_KEYS]
            values = [
                v for item in dynamic for v in (item if isinstance(item, tuple | list) else [item])
            ]
            if any(v is not None and v != 0 for v in values):
                raise field_error(
                    "pedestal.mass",
                    "a massless pedestal under a bearing with damping or added mass is not "
                    "supported (the series impedance has a mode of its own without a "
                    "finite-element seed): give the pedestal's mass",
                    value=pedestal.mass,
                )

    def _check_whirl_table(self, given: list[str]) -> None:
        table = self._table_of(
            "whirl_table", WhirlTable, "must be a table of frequencies and coefficients"
        )
        if table is None:
            return
        others = given + [n for n in ("k", "c", "speeds") if getattr(self, n) is not None]
        others += [n for n in ("pedestal", "amb", "foundation") if getattr(self, n) is not None]
        if others:
            raise field_error(
                "whirl_table",
                f"cannot be combined with {', '.join(others)}: give the bearing's "
                "coefficients in the table alone",
                value=others,
            )

    def _check_foundation(self) -> None:
        foundation = self._table_of(
            "foundation", Foundation, "must be a table of frequencies and hyy, ..., hzz"
        )
        if foundation is None:
            return
        clash = [n for n in ("pedestal", "amb") if getattr(self, n) is not None]
        if self.k == math.inf:
            clash.append("k = inf")
        if clash:
            raise field_error(
                "foundation",
                f"cannot be combined with {', '.join(clash)}: a bearing stands on one support",
                value=clash,
            )

    def _check_amb(self, given: list[str]) -> None:
        amb = self._table_of(
            "amb", MagneticBearing, "must be a table of ks, ki, kp, ki_ctrl, kd, tau, lag (or None)"
        )
        if amb is None:
            return
        others = given + [name for name in ("k", "c", "speeds") if getattr(self, name) is not None]
        if self.pedestal is not None:
            others.append("pedestal")
        if others:
            raise field_error(
                "amb",
                f"a magnetic bearing cannot be combined with {', '.join(others)}: give its "
                "ks, ki and controller gains alone",
                value=others,
            )

    def _isotropic_shorthand(self, given: list[str]) -> None:
        shorthand = [name for name in ("k", "c") if getattr(self, name) is not None]
        if given:
            raise field_error(
                shorthand[0],
                f"the isotropic {' and '.join(shorthand)} cannot be combined with the "
                f"matrix entries {', '.join(given)}: give one form",
                value=getattr(self, shorthand[0]),
            )
        if self.speeds is not None:
            raise field_error(
                "speeds",
                "a speed table needs the matrix entries (kyy, kzz, ...) as lists, not k and c",
                value=self.speeds,
            )
        k = 0.0 if self.k is None else self.k
        c = 0.0 if self.c is None else self.c
        low = -1.0 if self.allow_negative else 0.0
        k = bounded("k", k, "N/m", low * MAX_STIFFNESS, MAX_STIFFNESS, allow_inf=True)
        c = bounded("c", c, "N s/m", low * MAX_DAMPING, MAX_DAMPING)
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)
        stiffness = 0.0 if math.isinf(k) else k
        direct = {"kyy": stiffness, "kzz": stiffness, "cyy": c, "czz": c}
        object.__setattr__(
            self, "_values", tuple((direct.get(key, 0.0),) for key in COEFFICIENT_KEYS)
        )

    def _speeds(self) -> tuple[float, ...] | None:
        if self.speeds is None:
            return None
        value = self.speeds
        if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
            raise field_error("speeds", "must be a list of spin speeds in rad/s", value=value)
        speeds = tuple(
            bounded(f"speeds[{i + 1}]", v, "rad/s", 0.0, MAX_SPEED) for i, v in enumerate(value)
        )
        if len(speeds) < 2:
            raise field_error("speeds", "a speed table needs at least 2 speeds", value=list(value))
        for i in range(1, len(speeds)):
            if not speeds[i] > speeds[i - 1]:
                raise field_error(
                    "speeds",
                    f"must be strictly increasing (speeds[{i + 1}] = {speeds[i]:g} follows "
                    f"{speeds[i - 1]:g} rad/s)",
                    value=list(value),
                )
        object.__setattr__(self, "speeds", speeds)
        return speeds

    def _coefficient(
        self, key: str, value: object, speeds: tuple[float, ...] | None, rows: int
    ) -> tuple[float, ...]:
        unit = COEFFICIENT_UNITS[key]
        if speeds is None:
            if isinstance(value, list | tuple):
                raise field_error(
                    key,
                    "a list of values needs a speed table (speeds = [...], rad/s)",
                    value=value,
                )
            values: tuple[object, ...] = (value,)
        elif isinstance(value, list | tuple):
            if len(value) != rows:
                raise field_error(
                    key,
                    f"has {len(value)} values but speeds has {rows}: give one per speed",
                    value=list(value),
                )
            values = tuple(value)
        else:
            values = (value,) * rows  # a constant entry of a table
        out = []
        for i, v in enumerate(values):
            name = key if speeds is None else f"{key}[{i + 1}]"
            number = bounded(name, v, unit, -COEFFICIENT_BOUNDS[key], COEFFICIENT_BOUNDS[key])
            if key in DIRECT_KEYS and number < 0 and not self.allow_negative:
                raise field_error(
                    name,
                    f"a direct coefficient must be zero or positive (in {unit}); set "
                    "allow_negative = true for a support that really has negative ones",
                    value=v,
                )
            out.append(number)
        return tuple(out)

    @property
    def rigid(self) -> bool:
        """True for an infinitely stiff support."""
        return self.k == math.inf

    @property
    def tabulated(self) -> bool:
        """True if the coefficients depend on the spin speed (a whirl table too: the
        finite-element model takes it at the whirl frequency ``Omega``)."""
        return self.speeds is not None or self.whirl_table is not None

    @property
    def isotropic(self) -> bool:
        """True if no coefficient couples ``w`` to its conjugate at any speed.

        That is ``kyy = kzz`` and ``kyz = -kzy`` (and the same for damping and
        mass): an isotropic support, possibly with skew-symmetric cross-coupling.
        """
        for group in range(3):
            yy, yz, zy, zz = self._values[4 * group : 4 * group + 4]
            for a, b, c, d in zip(yy, yz, zy, zz, strict=True):
                if a != d or b != -c:
                    return False
        if self.foundation is not None and not self.foundation.isotropic:
            return False
        if self.whirl_table is not None and not self.whirl_table.isotropic:
            return False
        return self.pedestal is None or self.pedestal.isotropic

    @property
    def damped(self) -> bool:
        """True if any damping coefficient (of the pedestal too) is non-zero."""
        own = any(v != 0.0 for column in self._values[4:8] for v in column)
        if self.amb is not None:
            own = self.amb.kd != 0.0 or self.amb.ki_ctrl != 0.0
        if self.whirl_table is not None:
            own = self.whirl_table.damped
        return own or (self.pedestal is not None and self.pedestal.damped)

    @property
    def holds(self) -> bool:
        """True if the support has stiffness (it can hold the shaft)."""
        if self.amb is not None:
            return True  # (its controller holds the rotor: docs/theory.md section 13)
        if self.whirl_table is not None:
            return self.whirl_table.holds
        own = self.rigid or any(v != 0.0 for i in (0, 3) for v in self._values[i])
        pedestal = self.pedestal
        return own and (pedestal is None or pedestal.kyy != 0.0 or pedestal.kzz != 0.0)

    def table(self) -> tuple[np.ndarray, np.ndarray]:
        """The coefficient table: speeds (P,) (``[0]`` if constant), rad/s, and
        the matrices (P, 3, 2, 2): stiffness (N/m), damping (N s/m), added mass (kg)."""
        speeds = np.array(self.speeds if self.speeds is not None else (0.0,))
        values = np.array(self._values)  # (12, P)
        return speeds, values.T.reshape(-1, 3, 2, 2)

    @property
    def circulatory(self) -> bool:
        """True if the stiffness (or added mass) has a skew-symmetric part, ``kyz != kzy``:
        the cross-coupling of fluid-film bearings and seals that feeds energy into
        forward whirl (it makes ``K_d`` complex)."""
        pairs = ((1, 2), (9, 10))  # (kyz, kzy), (myz, mzy)
        return any(
            a != b for i, j in pairs for a, b in zip(self._values[i], self._values[j], strict=True)
        )

    def with_nonconservative(self, factor: float) -> Bearing:
        """A copy with the damping and the skew-symmetric (circulatory) part of the
        stiffness and added mass multiplied by ``factor``.

        ``factor = 0`` leaves the conservative support (symmetric stiffness, no
        damping), whose synchronous roots are real: the start of the damped
        critical-speed search (:mod:`rotorbeam.analysis.critical`).
        """
        if self.whirl_table is not None:
            return replace(self, whirl_table=self.whirl_table.scaled(factor, factor))
        damped = self.with_damping(factor)
        if damped.pedestal is not None:
            damped = damped.with_pedestal(damped.pedestal.with_circulatory(factor))
        if not self.circulatory:
            return damped
        changes: dict[str, Any] = {}
        for yz, zy in (("kyz", "kzy"), ("myz", "mzy")):
            a, b = getattr(self, yz), getattr(self, zy)
            pair = []
            rows = 1 if self.speeds is None else len(self.speeds)
            for u, v in ((a, b), (b, a)):
                if isinstance(u, tuple) or isinstance(v, tuple):
                    us = u if isinstance(u, tuple) else (u,) * rows
                    vs = v if isinstance(v, tuple) else (v,) * rows
                    pair.append(
                        tuple(
                            0.5 * (p + q) + 0.5 * factor * (p - q)
                            for p, q in zip(us, vs, strict=True)
                        )
                    )
                else:
                    pair.append(0.5 * (u + v) + 0.5 * factor * (u - v))
            changes[yz], changes[zy] = pair
        return replace(damped, **changes)

    def with_damping(self, factor: float) -> Bearing:
        """A copy with every damping coefficient (of the pedestal too) multiplied by
        ``factor``. A magnetic bearing's controller is left as it is."""
        if self.amb is not None:
            return self
        if self.whirl_table is not None:
            return replace(self, whirl_table=self.whirl_table.scaled(factor, 1.0))
        if self.pedestal is not None and self.pedestal.damped:
            scaled = replace(self, pedestal=self.pedestal.with_damping(factor))
            return (
                replace(scaled, pedestal=None).with_damping(factor).with_pedestal(scaled.pedestal)
            )
        if self.k is not None:
            return replace(self, c=cast(float, self.c) * factor)  # set with k
        changes: dict[str, Any] = {}
        for key in DAMPING_KEYS:
            value = getattr(self, key)
            changes[key] = (
                tuple(v * factor for v in value) if isinstance(value, tuple) else value * factor
            )
        return replace(self, **changes)

    def with_pedestal(self, pedestal: Pedestal | None) -> Bearing:
        """A copy on ``pedestal`` (None: on ground)."""
        return replace(self, pedestal=pedestal)


def _offset(value: object) -> tuple[float, float]:
    """A bearing's ``offset``: one number (vertical, ``z``) or a pair ``(y, z)``, m."""
    if isinstance(value, list | tuple):
        if len(value) != 2:
            allowed = "must be one number (z, m) or a pair [y, z] in m"
            raise field_error("offset", allowed, value=value)
        y = bounded("offset[1]", value[0], "m", -1.0, 1.0)
        return (y, bounded("offset[2]", value[1], "m", -1.0, 1.0))
    return (0.0, bounded("offset", value, "m", -1.0, 1.0))


def _given(value: object) -> bool:
    """Whether a matrix entry was given (a default 0 counts as not given)."""
    if isinstance(value, list | tuple):
        return True
    return not (isinstance(value, int | float) and not isinstance(value, bool) and value == 0.0)
