"""The rotor model: immutable values, SI units, validated when built.

A :class:`Rotor` is a shaft of uniform :class:`Segment` s laid end to end from
``x = 0``, carrying rigid :class:`Disk` s and resting on viscoelastic
:class:`Bearing` s (isotropic, anisotropic, cross-coupled or speed-dependent) at
any axial positions. Every object checks itself when it is built and raises
:class:`~rotorbeam.errors.RotorbeamError` naming the field, the value and what is
allowed; items are numbered from 1 (``disks[1]`` is the first disk). Nothing here
is ever modified after construction: ``dataclasses.replace`` or
:meth:`Rotor.with_options` give changed copies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Literal, get_args

import numpy as np

from rotorbeam.amb import MagneticBearing
from rotorbeam.errors import RotorbeamError, field_error, field_path
from rotorbeam.forces import Force
from rotorbeam.foundation import Foundation
from rotorbeam.html_display import html_of
from rotorbeam.machine import Machine, positions
from rotorbeam.pedestal import Pedestal
from rotorbeam.whirl_table import WhirlTable

__all__ = [
    "implausible",
    "BeamModel",
    "Material",
    "Layer",
    "Segment",
    "Disk",
    "Bearing",
    "Rotor",
    "cowper_shear_coefficient",
]

BeamModel = Literal["timoshenko", "rayleigh", "euler-bernoulli"]
BEAM_MODELS: tuple[str, ...] = get_args(BeamModel)

#: Two axial positions closer than this fraction of the shaft length are one station.
POSITION_TOLERANCE = 1e-9

# The validity range of the inputs, SI units: wide enough for any real machine from a
# dental drill to a turbine-generator set, narrow enough that no product the solvers
# form (d^4, rho S L, k L^3 / (E I), ...) can overflow or underflow. Values outside are
# refused, naming the field, the value and the range (README: "Valid inputs and warnings").

#: Segment lengths and diameters and the wall (d - d_in) / 2 of a hollow one, m.
LENGTH_RANGE = (1e-6, 1e4)
#: Young's and shear moduli, Pa (up to 1e18: a shaft made "rigid" on purpose).
MODULUS_RANGE = (1e3, 1e18)
#: Densities, kg/m^3 (down to 1e-12: a shaft made "massless" on purpose).
DENSITY_RANGE = (1e-12, 1e6)
#: Timoshenko shear coefficients (the given one; Cowper's lies in [0.5, 0.9]).
SHEAR_COEFFICIENT_RANGE = (1e-3, 1.0)
#: Disk masses, kg.
MAX_MASS = 1e9
#: Disk moments of inertia, kg m^2.
MAX_INERTIA = 1e9
#: Disk eccentricities, m (a large one on a tiny mass is a point force ``m e Omega^2``).
MAX_ECCENTRICITY = 1e12
#: Bearing stiffnesses, N/m (``inf`` beyond: a rigid support).
MAX_STIFFNESS = 1e15
#: Bearing damping, N s/m.
MAX_DAMPING = 1e12
#: Spin speeds, rad/s (the analyses' and the report options').
MAX_SPEED = 1e7
#: Allowable stresses, Pa.
STRESS_RANGE = (1e3, 1e15)

# Legal, but almost certainly a unit slip (mm for m, g/cm^3 for kg/m^3): warned about.

#: Whole shafts longer than this, m.
PLAUSIBLE_LENGTH = 100.0
#: Segment diameters larger than this, m.
PLAUSIBLE_DIAMETER = 10.0
#: Rotors (shaft and disks) heavier than this, kg.
PLAUSIBLE_MASS = 1e6


def _number(name: str, value: object, *, unit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(name, f"must be a number{_in(unit)}", value=value)
    try:
        number = float(value)
    except OverflowError:  # an integer beyond any float
        raise field_error(name, f"too large to be a number{_in(unit)}", value=value) from None
    if math.isnan(number):
        raise field_error(name, f"must be a number{_in(unit)}, not NaN", value=value)
    return number


def _in(unit: str) -> str:
    return f" (in {unit})" if unit else ""


def bounded(
    name: str,
    value: object,
    unit: str,
    low: float,
    high: float,
    *,
    allow_inf: bool = False,
) -> float:
    """``value`` as a float in ``[low, high]`` (or ``inf`` if ``allow_inf``), else an error.

    The error names the field, the value and the range: ``k = -1.0: must lie in
    [0, 1e+15] (in N/m) or be inf (rigid)``.
    """
    number = _number(name, value, unit=unit)
    if allow_inf and number == math.inf:
        return number
    if not low <= number <= high:
        rigid = " or be inf (rigid)" if allow_inf else ""
        raise field_error(name, f"must lie in [{low:g}, {high:g}]{_in(unit)}{rigid}", value=value)
    return number


def _positive(name: str, value: object, unit: str) -> float:
    number = _number(name, value, unit=unit)
    if not (0.0 < number < math.inf):
        raise field_error(name, f"must be positive and finite{_in(unit)}", value=value)
    return number


def _finite(name: str, value: object, unit: str) -> float:
    number = _number(name, value, unit=unit)
    if not math.isfinite(number):
        raise field_error(name, f"must be finite{_in(unit)}", value=value)
    return number


def cowper_shear_coefficient(nu: float, inner_ratio: float = 0.0) -> float:
    """Cowper's (1966) shear coefficient of a solid or hollow circular section.

    Parameters
    ----------
    nu : float
        Poisson's ratio.
    inner_ratio : float
        Inner over outer diameter, 0 for a solid section.

    Returns
    -------
    float
        ``6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2)``,
        which is ``6 (1 + nu) / (7 + 6 nu)`` for a solid circle.
    """
    m2 = inner_ratio * inner_ratio
    a = (1.0 + m2) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)


@dataclass(frozen=True)
class Material:
    """A linear elastic isotropic material.

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    G : float
        Shear modulus, Pa.
    rho : float
        Density, kg/m^3.
    name : str
        Optional label.

    Use :meth:`from_constants` to give any two of ``E``, ``G`` and ``nu``.
    """

    E: float
    G: float
    rho: float
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "E", bounded("E", self.E, "Pa", *MODULUS_RANGE))
        object.__setattr__(self, "G", bounded("G", self.G, "Pa", *MODULUS_RANGE))
        object.__setattr__(self, "rho", bounded("rho", self.rho, "kg/m^3", *DENSITY_RANGE))
        nu = self.nu
        if not -1.0 < nu < 0.5:
            raise field_error(
                "nu",
                f"Poisson's ratio E/(2G) - 1 with E = {self.E:g} Pa and G = {self.G:g} Pa "
                "must lie in (-1, 0.5)",
                value=nu,
            )

    @property
    def nu(self) -> float:
        """Poisson's ratio ``E / (2 G) - 1``."""
        return self.E / (2.0 * self.G) - 1.0

    @classmethod
    def from_constants(
        cls,
        *,
        rho: float,
        E: float | None = None,
        G: float | None = None,
        nu: float | None = None,
        name: str = "",
    ) -> Material:
        """Build a material from exactly two of ``E`` (Pa), ``G`` (Pa) and ``nu``."""
        given = [key for key, value in (("E", E), ("G", G), ("nu", nu)) if value is not None]
        if len(given) != 2:
            raise RotorbeamError(
                f"give exactly two of E, G, nu (got {', '.join(given) or 'none'})",
                path=None,
            )
        if nu is not None:
            nu = _number("nu", nu)
            if not -1.0 < nu < 0.5:
                raise field_error("nu", "Poisson's ratio must lie in (-1, 0.5)", value=nu)
        if E is None:
            G = bounded("G", G, "Pa", *MODULUS_RANGE)
            E = _derived("E", 2.0 * G * (1.0 + nu), "2 G (1 + nu)")
        elif G is None:
            E = bounded("E", E, "Pa", *MODULUS_RANGE)
            G = _derived("G", E / (2.0 * (1.0 + nu)), "E / (2 (1 + nu))")
        return cls(E=E, G=G, rho=rho, name=name)


def _derived(name: str, value: float, formula: str) -> float:
    """A modulus computed from the two given constants, in :data:`MODULUS_RANGE`."""
    low, high = MODULUS_RANGE
    if not low <= value <= high:
        raise field_error(
            name,
            f"{formula} from the given constants must lie in [{low:g}, {high:g}] (in Pa)",
            value=value,
        )
    return value


def _annulus(diameter: object, inner_diameter: object) -> tuple[float, float]:
    """The outer and inner diameter of a section, checked: ``0 <= inner < outer``."""
    diameter = bounded("diameter", diameter, "m", *LENGTH_RANGE)
    inner = bounded("inner_diameter", inner_diameter, "m", 0.0, LENGTH_RANGE[1])
    if inner >= diameter:
        raise field_error(
            "inner_diameter",
            f"must be smaller than the outer diameter {diameter:g} m",
            value=inner_diameter,
        )
    if inner > 0.0 and (diameter - inner) / 2.0 < LENGTH_RANGE[0]:
        raise field_error(
            "inner_diameter",
            f"leaves a wall thinner than {LENGTH_RANGE[0]:g} m in the outer diameter "
            f"{diameter:g} m",
            value=inner_diameter,
        )
    return diameter, inner


@dataclass(frozen=True)
class Layer:
    """A further concentric layer of a segment: a sleeve, a shrunk-on hub, a lamination
    stack (XLTRC2's and ROSS's "mass-only" elements).

    The segment and its layers move as one beam: their bending stiffnesses ``E I``,
    shear stiffnesses ``k G S``, masses ``rho S`` and rotary and polar inertias
    ``rho I``, ``rho I_p`` per length add up (docs/theory.md, "Layers").

    Parameters
    ----------
    diameter : float
        Outer diameter, m.
    material : Material
        The layer's material.
    inner_diameter : float
        Inner diameter, m; 0 for a full section.
    mass_only : bool
        True: the layer adds mass and inertia and no stiffness (a sleeve that does
        not carry load).
    shear_coefficient : float or None
        Its shear coefficient; ``None``: Cowper's for its own section.
    """

    diameter: float
    material: Material
    inner_diameter: float = 0.0
    mass_only: bool = False
    shear_coefficient: float | None = None

    def __post_init__(self) -> None:
        diameter, inner = _annulus(self.diameter, self.inner_diameter)
        object.__setattr__(self, "diameter", diameter)
        object.__setattr__(self, "inner_diameter", inner)
        if not isinstance(self.material, Material):
            raise field_error("material", "must be a Material", value=self.material)
        if not isinstance(self.mass_only, bool):
            raise field_error("mass_only", "must be true or false", value=self.mass_only)
        if self.shear_coefficient is not None:
            k = bounded("shear_coefficient", self.shear_coefficient, "", *SHEAR_COEFFICIENT_RANGE)
            object.__setattr__(self, "shear_coefficient", k)

    @property
    def area(self) -> float:
        """Section area, m^2."""
        return math.pi * (self.diameter**2 - self.inner_diameter**2) / 4.0

    @property
    def inertia(self) -> float:
        """Second moment of area about a diameter, m^4."""
        return math.pi * (self.diameter**4 - self.inner_diameter**4) / 64.0

    @property
    def kappa(self) -> float:
        """The shear coefficient used: the given one or Cowper's for the section."""
        if self.shear_coefficient is not None:
            return self.shear_coefficient
        return cowper_shear_coefficient(self.material.nu, self.inner_diameter / self.diameter)


@dataclass(frozen=True)
class Segment:
    """A uniform length of shaft, solid or hollow.

    Parameters
    ----------
    length : float
        Axial length, m.
    diameter : float
        Outer diameter, m.
    material : Material
        The segment's material.
    inner_diameter : float
        Bore diameter, m; 0 for a solid shaft.
    shear_coefficient : float or None
        Timoshenko shear coefficient in (0, 1]; ``None`` uses Cowper's formula
        for the section (:func:`cowper_shear_coefficient`).
    layers : sequence of Layer
        Further concentric layers moving with the section (sleeves, mass-only or
        not); their stiffnesses and inertias add to the section's
        (:attr:`bending_stiffness`, :attr:`mass_per_length`, ...).
    """

    length: float
    diameter: float
    material: Material
    inner_diameter: float = 0.0
    shear_coefficient: float | None = None
    layers: tuple[Layer, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", bounded("length", self.length, "m", *LENGTH_RANGE))
        diameter, inner = _annulus(self.diameter, self.inner_diameter)
        object.__setattr__(self, "diameter", diameter)
        object.__setattr__(self, "inner_diameter", inner)
        if not isinstance(self.material, Material):
            raise field_error("material", "must be a Material", value=self.material)
        if self.shear_coefficient is not None:
            k = bounded("shear_coefficient", self.shear_coefficient, "", *SHEAR_COEFFICIENT_RANGE)
            object.__setattr__(self, "shear_coefficient", k)
        layers = self.layers
        if isinstance(layers, str) or not hasattr(layers, "__iter__"):
            raise field_error("layers", "must be a sequence of Layer", value=layers)
        object.__setattr__(self, "layers", tuple(layers))
        for number, layer in enumerate(self.layers, start=1):
            if not isinstance(layer, Layer):
                raise field_error(f"layers[{number}]", "must be a Layer", value=layer)

    @property
    def bending_stiffness(self) -> float:
        """``E I`` of the section and its stiff layers, N m^2."""
        own = self.material.E * self.inertia
        return own + math.fsum(
            layer.material.E * layer.inertia for layer in self.layers if not layer.mass_only
        )

    @property
    def shear_stiffness(self) -> float:
        """``k G S`` of the section and its stiff layers, N."""
        own = self.kappa * self.material.G * self.area
        return own + math.fsum(
            layer.kappa * layer.material.G * layer.area
            for layer in self.layers
            if not layer.mass_only
        )

    @property
    def mass_per_length(self) -> float:
        """``rho S`` of the section and all its layers, kg/m."""
        own = self.material.rho * self.area
        return own + math.fsum(layer.material.rho * layer.area for layer in self.layers)

    @property
    def rotary_per_length(self) -> float:
        """``rho I`` of the section and all its layers, kg m (``rho I_p`` is twice it)."""
        own = self.material.rho * self.inertia
        return own + math.fsum(layer.material.rho * layer.inertia for layer in self.layers)

    @property
    def area(self) -> float:
        """Cross-section area ``S``, m^2."""
        return math.pi * (self.diameter**2 - self.inner_diameter**2) / 4.0

    @property
    def inertia(self) -> float:
        """Second moment of area ``I`` about a diameter, m^4."""
        return math.pi * (self.diameter**4 - self.inner_diameter**4) / 64.0

    @property
    def polar_inertia(self) -> float:
        """Polar second moment of area ``I_p = 2 I``, m^4."""
        return 2.0 * self.inertia

    @property
    def section_modulus(self) -> float:
        """Bending section modulus ``W_b = pi (d^4 - d_in^4) / (32 d)``, m^3."""
        return 2.0 * self.inertia / self.diameter

    @property
    def kappa(self) -> float:
        """The shear coefficient used: the given one or Cowper's for the section."""
        if self.shear_coefficient is not None:
            return self.shear_coefficient
        return cowper_shear_coefficient(self.material.nu, self.inner_diameter / self.diameter)

    @property
    def mass(self) -> float:
        """Mass of the segment with its layers, kg."""
        if self.layers:
            return self.mass_per_length * self.length
        return self.material.rho * self.area * self.length


@dataclass(frozen=True)
class Disk:
    """A rigid disk, possibly unbalanced.

    Parameters
    ----------
    x : float
        Axial position of its centre of mass, m.
    mass : float
        Mass, kg.
    Jd : float
        Diametral moment of inertia, kg m^2.
    Jp : float
        Polar moment of inertia, kg m^2.
    eccentricity : float
        Distance of the centre of mass from the shaft axis, m.
    phase : float
        Angular position of the unbalance, rad.
    """

    x: float
    mass: float
    Jd: float = 0.0
    Jp: float = 0.0
    eccentricity: float = 0.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", _finite("x", self.x, "m"))
        object.__setattr__(self, "mass", bounded("mass", self.mass, "kg", 0.0, MAX_MASS))
        object.__setattr__(self, "Jd", bounded("Jd", self.Jd, "kg m^2", 0.0, MAX_INERTIA))
        object.__setattr__(self, "Jp", bounded("Jp", self.Jp, "kg m^2", 0.0, MAX_INERTIA))
        e = bounded("eccentricity", self.eccentricity, "m", 0.0, MAX_ECCENTRICITY)
        object.__setattr__(self, "eccentricity", e)
        object.__setattr__(self, "phase", _finite("phase", self.phase, "rad"))

    @property
    def unbalance(self) -> complex:
        """Complex unbalance ``m e exp(j phase)``, kg m."""
        return self.mass * self.eccentricity * complex(math.cos(self.phase), math.sin(self.phase))


#: The coefficients of a support, in the order of the model file: stiffness (N/m),
#: damping (N s/m) and added mass (kg), each a 2x2 matrix in the lateral axes y, z.
STIFFNESS_KEYS = ("kyy", "kyz", "kzy", "kzz")
DAMPING_KEYS = ("cyy", "cyz", "czy", "czz")
MASS_KEYS = ("myy", "myz", "mzy", "mzz")
COEFFICIENT_KEYS = STIFFNESS_KEYS + DAMPING_KEYS + MASS_KEYS
COEFFICIENT_UNITS = dict.fromkeys(STIFFNESS_KEYS, "N/m") | dict.fromkeys(DAMPING_KEYS, "N s/m")
COEFFICIENT_UNITS |= dict.fromkeys(MASS_KEYS, "kg")
#: Largest magnitude of each coefficient (see the bounds above).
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
        object.__setattr__(self, "x", _finite("x", self.x, "m"))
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
        changes: dict[str, object] = {}
        for yz, zy in (("kyz", "kzy"), ("myz", "mzy")):
            a, b = getattr(self, yz), getattr(self, zy)
            pair = []
            for u, v in ((a, b), (b, a)):
                if isinstance(u, tuple) or isinstance(v, tuple):
                    us = u if isinstance(u, tuple) else (u,) * len(self.speeds)
                    vs = v if isinstance(v, tuple) else (v,) * len(self.speeds)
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
            return replace(self, c=self.c * factor)
        changes: dict[str, object] = {}
        for key in DAMPING_KEYS:
            value = getattr(self, key)
            scaled = (
                tuple(v * factor for v in value) if isinstance(value, tuple) else value * factor
            )
            changes[key] = scaled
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


@dataclass(frozen=True, repr=False)
class Rotor:
    """A rotor-bearing system.

    Parameters
    ----------
    segments : sequence of Segment
        The shaft from left (``x = 0``) to right.
    disks : sequence of Disk
        Rigid disks, anywhere on the shaft.
    bearings : sequence of Bearing
        Supports, anywhere on the shaft; at least two positions with ``k > 0``.
    beam : {"timoshenko", "rayleigh", "euler-bernoulli"}
        Shaft theory: Timoshenko (shear and rotary inertia), Rayleigh (rotary
        inertia, no shear) or Euler-Bernoulli (neither).
    shaft_gyroscopic : bool
        Include the gyroscopic moment of the shaft (the disks always keep theirs).
        It is independent of ``beam``, as in ROSS: an Euler-Bernoulli shaft has no
        rotary inertia but keeps its gyroscopic moment unless this is false (set it
        false for the classical non-gyroscopic Euler-Bernoulli shaft).
    name : str
        Label used in reports.
    machine : Machine or None
        What the machine is (operating speeds, probes, close clearances, stages) for
        the API 684 / 617 checks: a model file's ``[machine]`` table
        (:mod:`rotorbeam.machine`); ``None`` if the file has none. Its positions
        must lie on the shaft and its ``journal_loads``, if given, number one per
        bearing.
    forces : sequence of Force
        Harmonic forces on the shaft (:mod:`rotorbeam.forces`): a model file's
        ``[[forces]]``, for :func:`rotorbeam.analysis.forced.forced_response`.
    """

    segments: tuple[Segment, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    beam: BeamModel = "timoshenko"
    shaft_gyroscopic: bool = True
    name: str = ""
    machine: Machine | None = None
    forces: tuple[Force, ...] = ()

    def __post_init__(self) -> None:
        for name in ("segments", "disks", "bearings", "forces"):
            value = getattr(self, name)
            if isinstance(value, str) or not hasattr(value, "__iter__"):
                raise field_error(name, "must be a sequence", value=value)
            object.__setattr__(self, name, tuple(value))
        if not self.segments:
            raise field_error("segments", "the shaft needs at least one segment")
        kinds = (("segments", Segment), ("disks", Disk), ("bearings", Bearing), ("forces", Force))
        for name, kind in kinds:
            for number, item in enumerate(getattr(self, name), start=1):
                if not isinstance(item, kind):
                    raise field_error(f"{name}[{number}]", f"must be a {kind.__name__}", value=item)
        if self.beam not in BEAM_MODELS:
            allowed = ", ".join(repr(b) for b in BEAM_MODELS)
            raise field_error("beam", f"must be one of {allowed}", value=self.beam)
        if not isinstance(self.shaft_gyroscopic, bool):
            raise field_error(
                "shaft_gyroscopic", "must be true or false", value=self.shaft_gyroscopic
            )
        length = self.length
        tolerance = POSITION_TOLERANCE * length
        for name in ("disks", "bearings", "forces"):
            for number, item in enumerate(getattr(self, name), start=1):
                if not -tolerance <= item.x <= length + tolerance:
                    raise field_error(
                        f"{name}[{number}].x",
                        f"is off the shaft, which runs from 0 to {length:g} m",
                        value=item.x,
                    )
        self._check_machine(length, tolerance)
        supports = sorted(b.x for b in self.bearings if b.holds)
        positions = sum(
            1 for i, x in enumerate(supports) if i == 0 or x - supports[i - 1] > tolerance
        )
        if positions < 2:
            found = "no bearing" if not self.bearings else f"{positions} position(s) with k > 0"
            raise field_error(
                "bearings",
                "the rotor needs supports (k > 0) at two or more axial positions to be held; "
                f"found {found}",
            )

    def _check_machine(self, length: float, tolerance: float) -> None:
        machine = self.machine
        if machine is None:
            return
        if not isinstance(machine, Machine):
            raise field_error("machine", "must be a Machine (rotorbeam.machine)", value=machine)
        for path, x in positions(machine):
            if not -tolerance <= x <= length + tolerance:
                raise field_error(
                    f"machine.{path}",
                    f"is off the shaft, which runs from 0 to {length:g} m",
                    value=x,
                )
        loads = machine.journal_loads
        if loads and len(loads) != len(self.bearings):
            raise field_error(
                "machine.journal_loads",
                f"must give one load in N per bearing ({len(self.bearings)} bearings); "
                f"got {len(loads)}",
                value=list(loads),
            )

    @property
    def length(self) -> float:
        """Total shaft length, m."""
        return math.fsum(s.length for s in self.segments)

    @property
    def shaft_mass(self) -> float:
        """Mass of the shaft, kg."""
        return math.fsum(s.mass for s in self.segments)

    @property
    def mass(self) -> float:
        """Total mass of shaft and disks, kg."""
        return self.shaft_mass + math.fsum(d.mass for d in self.disks)

    @property
    def segment_ends(self) -> tuple[float, ...]:
        """Axial positions of the segment ends, m, from 0 to :attr:`length`."""
        ends = [0.0]
        for segment in self.segments:
            ends.append(ends[-1] + segment.length)
        return tuple(ends)

    @property
    def damped(self) -> bool:
        """True if any bearing has damping."""
        return any(b.damped for b in self.bearings)

    @property
    def isotropic(self) -> bool:
        """True if every bearing is isotropic (see :attr:`Bearing.isotropic`)."""
        return all(b.isotropic for b in self.bearings)

    def __repr__(self) -> str:
        """One line: the name, the shaft, what is on it (the fields: ``rotor.segments``...)."""
        kind = "isotropic" if self.isotropic else "anisotropic"
        parts = [
            f"{len(self.segments)} segments",
            f"L = {self.length:.6g} m",
            f"{self.mass:.6g} kg",
            f"{len(self.disks)} disks",
            f"{len(self.bearings)} bearings ({kind}{', damped' if self.damped else ''})",
            self.beam,
        ]
        if not self.shaft_gyroscopic:
            parts.append("shaft gyroscopic moment off")
        if self.machine is not None:
            parts.append(f"[machine] {self.machine.kind}")
        name = f"{self.name!r}: " if self.name else ""
        return f"Rotor({name}{', '.join(parts)})"

    def _repr_html_(self) -> str | None:
        """What a notebook shows: the rotor drawn to scale and its tables
        (:func:`rotorbeam.notebook.rotor_html`, registered in :mod:`rotorbeam.html_display`)."""
        return html_of(self)

    def with_options(
        self,
        *,
        beam: BeamModel | None = None,
        shaft_gyroscopic: bool | None = None,
    ) -> Rotor:
        """A copy with another beam theory or shaft gyroscopic switch."""
        changes: dict[str, object] = {}
        if beam is not None:
            changes["beam"] = beam
        if shaft_gyroscopic is not None:
            changes["shaft_gyroscopic"] = shaft_gyroscopic
        return replace(self, **changes)

    @property
    def nonconservative(self) -> bool:
        """True if some bearing has damping or circulatory (skew) stiffness."""
        return any(b.damped or b.circulatory for b in self.bearings)

    def scaled_nonconservative(self, factor: float) -> Rotor:
        """A copy with every bearing's damping and circulatory stiffness scaled by
        ``factor`` (:meth:`Bearing.with_nonconservative`); 0 gives the conservative rotor."""
        return replace(self, bearings=tuple(b.with_nonconservative(factor) for b in self.bearings))

    def without_damping(self) -> Rotor:
        """A copy with every bearing's damping set to zero."""
        return self.scaled_damping(0.0)

    def scaled_damping(self, factor: float) -> Rotor:
        """A copy with every bearing's damping multiplied by ``factor``."""
        return replace(self, bearings=tuple(b.with_damping(factor) for b in self.bearings))


def implausible(rotor: Rotor) -> list[str]:
    """What is legal in ``rotor`` but almost certainly a unit slip, in plain words.

    A shaft longer than :data:`PLAUSIBLE_LENGTH`, a segment wider than
    :data:`PLAUSIBLE_DIAMETER` or a rotor heavier than :data:`PLAUSIBLE_MASS`: each
    note says what it saw and the unit expected. :func:`rotorbeam.io.parse_model`
    gives them as :class:`~rotorbeam.errors.RotorbeamWarning`.
    """
    notes = []
    if rotor.length > PLAUSIBLE_LENGTH:
        notes.append(
            f"the shaft is {rotor.length:g} m long (over {PLAUSIBLE_LENGTH:g} m): lengths are "
            "in m; were they given in mm?"
        )
    wide = [n for n, s in enumerate(rotor.segments, start=1) if s.diameter > PLAUSIBLE_DIAMETER]
    if wide:
        more = f" (and {len(wide) - 1} more segments)" if len(wide) > 1 else ""
        diameter = rotor.segments[wide[0] - 1].diameter
        notes.append(
            f"segments[{wide[0]}].diameter = {diameter:g} m{more} is over "
            f"{PLAUSIBLE_DIAMETER:g} m: diameters are in m; were they given in mm?"
        )
    if rotor.mass > PLAUSIBLE_MASS:
        notes.append(
            f"the rotor's mass is {rotor.mass:g} kg (over {PLAUSIBLE_MASS:g} kg): masses are "
            "in kg, densities in kg/m^3 and lengths in m; was one given in other units?"
        )
    return notes
