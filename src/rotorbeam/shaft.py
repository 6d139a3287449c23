"""The shaft's pieces: materials, uniform segments and their concentric layers.

Immutable values in SI units, each checked when it is built (the ranges of
:mod:`rotorbeam.limits`); a :class:`~rotorbeam.model.Rotor` lays its segments end to
end from ``x = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.limits import (
    DENSITY_RANGE,
    LENGTH_RANGE,
    MODULUS_RANGE,
    SHEAR_COEFFICIENT_RANGE,
    as_number,
    bounded,
)

__all__ = [
    "Material",
    "Layer",
    "Segment",
    "annulus_area",
    "annulus_inertia",
    "cowper_shear_coefficient",
]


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
            nu = as_number("nu", nu)
            if not -1.0 < nu < 0.5:
                raise field_error("nu", "Poisson's ratio must lie in (-1, 0.5)", value=nu)
        if E is None:  # (then G and nu are given)
            G = bounded("G", G, "Pa", *MODULUS_RANGE)
            E = _derived("E", 2.0 * G * (1.0 + cast(float, nu)), "2 G (1 + nu)")
        elif G is None:
            E = bounded("E", E, "Pa", *MODULUS_RANGE)
            G = _derived("G", E / (2.0 * (1.0 + cast(float, nu))), "E / (2 (1 + nu))")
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


def annulus_area(diameter: float, inner_diameter: float) -> float:
    """Area of an annular section ``pi (d^2 - d_in^2) / 4``, m^2 (diameters in m)."""
    return math.pi * (diameter**2 - inner_diameter**2) / 4.0


def annulus_inertia(diameter: float, inner_diameter: float) -> float:
    """Second moment of area of an annular section about a diameter,
    ``pi (d^4 - d_in^4) / 64``, m^4 (diameters in m)."""
    return math.pi * (diameter**4 - inner_diameter**4) / 64.0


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
        return annulus_area(self.diameter, self.inner_diameter)

    @property
    def inertia(self) -> float:
        """Second moment of area about a diameter, m^4."""
        return annulus_inertia(self.diameter, self.inner_diameter)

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
        return annulus_area(self.diameter, self.inner_diameter)

    @property
    def inertia(self) -> float:
        """Second moment of area ``I`` about a diameter, m^4."""
        return annulus_inertia(self.diameter, self.inner_diameter)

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
