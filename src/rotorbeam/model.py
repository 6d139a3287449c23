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
from dataclasses import dataclass, replace
from typing import Any, Literal, get_args

from rotorbeam.bearing import (
    COEFFICIENT_BOUNDS,
    COEFFICIENT_KEYS,
    COEFFICIENT_UNITS,
    DAMPING_KEYS,
    DIRECT_KEYS,
    MASS_KEYS,
    STIFFNESS_KEYS,
    TORSIONAL_AXIAL_KEYS,
    Bearing,
)
from rotorbeam.errors import field_error
from rotorbeam.forces import Force
from rotorbeam.html_display import html_of
from rotorbeam.limits import (
    DENSITY_RANGE,
    LENGTH_RANGE,
    MAX_DAMPING,
    MAX_ECCENTRICITY,
    MAX_INERTIA,
    MAX_MASS,
    MAX_SPEED,
    MAX_STIFFNESS,
    MODULUS_RANGE,
    PLAUSIBLE_DIAMETER,
    PLAUSIBLE_LENGTH,
    PLAUSIBLE_MASS,
    POSITION_TOLERANCE,
    SHEAR_COEFFICIENT_RANGE,
    STRESS_RANGE,
    bounded,
    finite,
)
from rotorbeam.machine import Machine, positions
from rotorbeam.shaft import Layer, Material, Segment, cowper_shear_coefficient

# The model's values and their limits, defined in rotorbeam.shaft, rotorbeam.bearing and
# rotorbeam.limits, are named here too: ``from rotorbeam.model import Bearing`` as before.
__all__ = [
    "implausible",
    "BeamModel",
    "BEAM_MODELS",
    "Material",
    "Layer",
    "Segment",
    "Disk",
    "Bearing",
    "Rotor",
    "cowper_shear_coefficient",
    "bounded",
    "STIFFNESS_KEYS",
    "DAMPING_KEYS",
    "MASS_KEYS",
    "COEFFICIENT_KEYS",
    "COEFFICIENT_UNITS",
    "COEFFICIENT_BOUNDS",
    "TORSIONAL_AXIAL_KEYS",
    "DIRECT_KEYS",
    "POSITION_TOLERANCE",
    "LENGTH_RANGE",
    "MODULUS_RANGE",
    "DENSITY_RANGE",
    "SHEAR_COEFFICIENT_RANGE",
    "MAX_MASS",
    "MAX_INERTIA",
    "MAX_ECCENTRICITY",
    "MAX_STIFFNESS",
    "MAX_DAMPING",
    "MAX_SPEED",
    "STRESS_RANGE",
    "PLAUSIBLE_LENGTH",
    "PLAUSIBLE_DIAMETER",
    "PLAUSIBLE_MASS",
]

BeamModel = Literal["timoshenko", "rayleigh", "euler-bernoulli"]
BEAM_MODELS: tuple[str, ...] = get_args(BeamModel)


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
        object.__setattr__(self, "x", finite("x", self.x, "m"))
        object.__setattr__(self, "mass", bounded("mass", self.mass, "kg", 0.0, MAX_MASS))
        object.__setattr__(self, "Jd", bounded("Jd", self.Jd, "kg m^2", 0.0, MAX_INERTIA))
        object.__setattr__(self, "Jp", bounded("Jp", self.Jp, "kg m^2", 0.0, MAX_INERTIA))
        e = bounded("eccentricity", self.eccentricity, "m", 0.0, MAX_ECCENTRICITY)
        object.__setattr__(self, "eccentricity", e)
        object.__setattr__(self, "phase", finite("phase", self.phase, "rad"))

    @property
    def unbalance(self) -> complex:
        """Complex unbalance ``m e exp(j phase)``, kg m."""
        return self.mass * self.eccentricity * complex(math.cos(self.phase), math.sin(self.phase))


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
        changes: dict[str, Any] = {}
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
