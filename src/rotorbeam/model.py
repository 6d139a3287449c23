"""The rotor model: immutable values, SI units, validated when built.

A :class:`Rotor` is a shaft of uniform :class:`Segment` s laid end to end from
``x = 0``, carrying rigid :class:`Disk` s and resting on isotropic viscoelastic
:class:`Bearing` s at any axial positions. Every object checks itself when it is
built and raises :class:`~rotorbeam.errors.RotorbeamError` naming the field, the
value and what is allowed. Nothing here is ever modified after construction:
``dataclasses.replace`` or :meth:`Rotor.with_options` give changed copies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

from rotorbeam.errors import RotorbeamError, field_error

__all__ = [
    "BeamModel",
    "Material",
    "Segment",
    "Disk",
    "Bearing",
    "Analysis",
    "Rotor",
    "cowper_shear_coefficient",
]

BeamModel = Literal["timoshenko", "rayleigh", "euler-bernoulli"]
BEAM_MODELS: tuple[str, ...] = get_args(BeamModel)

#: Two axial positions closer than this fraction of the shaft length are one station.
POSITION_TOLERANCE = 1e-9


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


def _positive(name: str, value: object, unit: str) -> float:
    number = _number(name, value, unit=unit)
    if not (0.0 < number < math.inf):
        raise field_error(name, f"must be positive and finite{_in(unit)}", value=value)
    return number


def _non_negative(name: str, value: object, unit: str, *, allow_inf: bool = False) -> float:
    number = _number(name, value, unit=unit)
    upper = "" if allow_inf else " and finite"
    if number < 0.0 or (number == math.inf and not allow_inf):
        raise field_error(name, f"must be zero or positive{upper}{_in(unit)}", value=value)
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
        object.__setattr__(self, "E", _positive("E", self.E, "Pa"))
        object.__setattr__(self, "G", _positive("G", self.G, "Pa"))
        object.__setattr__(self, "rho", _positive("rho", self.rho, "kg/m^3"))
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
            G = _positive("G", G, "Pa")
            E = 2.0 * G * (1.0 + nu)
        elif G is None:
            E = _positive("E", E, "Pa")
            G = E / (2.0 * (1.0 + nu))
        return cls(E=E, G=G, rho=rho, name=name)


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
    """

    length: float
    diameter: float
    material: Material
    inner_diameter: float = 0.0
    shear_coefficient: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _positive("length", self.length, "m"))
        object.__setattr__(self, "diameter", _positive("diameter", self.diameter, "m"))
        inner = _non_negative("inner_diameter", self.inner_diameter, "m")
        if inner >= self.diameter:
            raise field_error(
                "inner_diameter",
                f"must be smaller than the outer diameter {self.diameter:g} m",
                value=self.inner_diameter,
            )
        object.__setattr__(self, "inner_diameter", inner)
        if not isinstance(self.material, Material):
            raise field_error("material", "must be a Material", value=self.material)
        if self.shear_coefficient is not None:
            k = _number("shear_coefficient", self.shear_coefficient)
            if not 0.0 < k <= 1.0:
                raise field_error("shear_coefficient", "must lie in (0, 1]", value=k)
            object.__setattr__(self, "shear_coefficient", k)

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
        """Mass of the segment, kg."""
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
        object.__setattr__(self, "mass", _non_negative("mass", self.mass, "kg"))
        object.__setattr__(self, "Jd", _non_negative("Jd", self.Jd, "kg m^2"))
        object.__setattr__(self, "Jp", _non_negative("Jp", self.Jp, "kg m^2"))
        e = _non_negative("eccentricity", self.eccentricity, "m")
        object.__setattr__(self, "eccentricity", e)
        object.__setattr__(self, "phase", _finite("phase", self.phase, "rad"))

    @property
    def unbalance(self) -> complex:
        """Complex unbalance ``m e exp(j phase)``, kg m."""
        return self.mass * self.eccentricity * complex(math.cos(self.phase), math.sin(self.phase))


@dataclass(frozen=True)
class Bearing:
    """An isotropic viscoelastic support.

    Parameters
    ----------
    x : float
        Axial position, m.
    k : float
        Stiffness, N/m; ``math.inf`` for a rigid (pinned) support.
    c : float
        Viscous damping, N s/m.
    """

    x: float
    k: float
    c: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", _finite("x", self.x, "m"))
        object.__setattr__(self, "k", _non_negative("k", self.k, "N/m", allow_inf=True))
        object.__setattr__(self, "c", _non_negative("c", self.c, "N s/m"))

    @property
    def rigid(self) -> bool:
        """True for an infinitely stiff support."""
        return self.k == math.inf


@dataclass(frozen=True)
class Analysis:
    """What the report analyses, when the model file does not say otherwise.

    Parameters
    ----------
    speed_range : (float, float) or None
        Spin-speed range of the sweeps, rad/s; ``None`` chooses one from the
        critical speeds found.
    speed_points : int
        Number of speeds in the unbalance-response sweep.
    modes : int
        Number of forward and of backward critical speeds and modes reported.
    operating_range : (float, float) or None
        Operating spin-speed range, rad/s, for the separation margins.
    allowable_stress : float or None
        Allowable reduced (von Mises) stress amplitude, Pa.
    """

    speed_range: tuple[float, float] | None = None
    speed_points: int = 2000
    modes: int = 4
    operating_range: tuple[float, float] | None = None
    allowable_stress: float | None = None

    def __post_init__(self) -> None:
        for name in ("speed_range", "operating_range"):
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, str) or not hasattr(value, "__len__") or len(value) != 2:
                raise field_error(name, "must be [min, max] in rad/s", value=value)
            low = _non_negative(f"{name}[0]", value[0], "rad/s")
            high = _positive(f"{name}[1]", value[1], "rad/s")
            if not low < high:
                raise field_error(name, "needs min < max (rad/s)", value=list(value))
            object.__setattr__(self, name, (low, high))
        for name, low in (("speed_points", 10), ("modes", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise field_error(name, f"must be an integer >= {low}", value=value)
        if self.allowable_stress is not None:
            stress = _positive("allowable_stress", self.allowable_stress, "Pa")
            object.__setattr__(self, "allowable_stress", stress)


@dataclass(frozen=True)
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
    analysis : Analysis
        Options of the report.
    """

    segments: tuple[Segment, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    beam: BeamModel = "timoshenko"
    shaft_gyroscopic: bool = True
    name: str = ""
    analysis: Analysis = field(default_factory=Analysis)

    def __post_init__(self) -> None:
        for name in ("segments", "disks", "bearings"):
            value = getattr(self, name)
            if isinstance(value, str) or not hasattr(value, "__iter__"):
                raise field_error(name, "must be a sequence", value=value)
            object.__setattr__(self, name, tuple(value))
        if not self.segments:
            raise field_error("segments", "the shaft needs at least one segment")
        for name, kind in (("segments", Segment), ("disks", Disk), ("bearings", Bearing)):
            for index, item in enumerate(getattr(self, name)):
                if not isinstance(item, kind):
                    raise field_error(f"{name}[{index}]", f"must be a {kind.__name__}", value=item)
        if self.beam not in BEAM_MODELS:
            allowed = ", ".join(repr(b) for b in BEAM_MODELS)
            raise field_error("beam", f"must be one of {allowed}", value=self.beam)
        if not isinstance(self.shaft_gyroscopic, bool):
            raise field_error(
                "shaft_gyroscopic", "must be true or false", value=self.shaft_gyroscopic
            )
        if not isinstance(self.analysis, Analysis):
            raise field_error("analysis", "must be an Analysis", value=self.analysis)
        length = self.length
        tolerance = POSITION_TOLERANCE * length
        for name in ("disks", "bearings"):
            for index, item in enumerate(getattr(self, name)):
                if not -tolerance <= item.x <= length + tolerance:
                    raise field_error(
                        f"{name}[{index}].x",
                        f"is off the shaft, which runs from 0 to {length:g} m",
                        value=item.x,
                    )
        supports = sorted(b.x for b in self.bearings if b.k > 0.0)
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
        return any(b.c > 0.0 for b in self.bearings)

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

    def without_damping(self) -> Rotor:
        """A copy with every bearing's damping set to zero."""
        return replace(self, bearings=tuple(replace(b, c=0.0) for b in self.bearings))

    def scaled_damping(self, factor: float) -> Rotor:
        """A copy with every bearing's damping multiplied by ``factor``."""
        return replace(self, bearings=tuple(replace(b, c=b.c * factor) for b in self.bearings))
