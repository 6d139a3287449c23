"""Disks from their geometry, and unbalance from a balance quality grade.

Two input forms of a model file that the loader (:mod:`rotorbeam.io`) turns into the one
representation a :class:`~rotorbeam.model.Disk` has (mass, ``Jd``, ``Jp``, eccentricity,
phase), docs/theory.md section 10:

- a disk as a hollow cylinder of outer diameter ``Do``, bore ``Di`` and width ``w``, of
  density ``rho``::

      m  = rho pi (Do^2 - Di^2) w / 4
      Jp = m (Do^2 + Di^2) / 8
      Jd = Jp / 2 + m w^2 / 12

  (the thin-disk limit ``w -> 0`` is ``Jd = Jp / 2``);
- an unbalance of balance quality grade ``G`` (ISO 21940-11: ``G = e Omega`` in mm/s) at
  the maximum service speed ``Omega`` (rad/s): the eccentricity ``e = G / Omega``, in m
  ``G [mm/s] / 1000 / Omega [rad/s]``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from rotorbeam.errors import field_error
from rotorbeam.limits import (
    DENSITY_RANGE,
    LENGTH_RANGE,
    MAX_ECCENTRICITY,
    MAX_MASS,
    MAX_SPEED,
    bounded,
)

__all__ = [
    "DiskInertia",
    "hollow_cylinder",
    "unbalance_eccentricity",
    "grade_eccentricity",
    "parse_grade",
    "GRADES",
]

#: The balance quality grades of ISO 21940-11, mm/s (each 2.5 times the one before).
GRADES = (0.4, 1.0, 2.5, 6.3, 16.0, 40.0, 100.0, 250.0, 630.0, 1600.0, 4000.0)

_GRADE = re.compile(r"\s*G\s*(?P<value>\d+(?:\.\d+)?)\s*")


@dataclass(frozen=True)
class DiskInertia:
    """Mass and moments of inertia of a rigid disk.

    Attributes
    ----------
    mass : float
        kg.
    Jd : float
        Diametral moment of inertia about the centre of mass, kg m^2.
    Jp : float
        Polar moment of inertia, kg m^2.
    """

    mass: float
    Jd: float
    Jp: float


def hollow_cylinder(
    *, outer_diameter: float, inner_diameter: float, width: float, rho: float
) -> DiskInertia:
    """Mass and inertias of a hollow cylinder (a thick disk), docs/theory.md section 10.

    Parameters
    ----------
    outer_diameter : float
        ``Do``, m.
    inner_diameter : float
        ``Di``, m, from 0 (solid) to less than ``Do``.
    width : float
        Axial width ``w``, m.
    rho : float
        Density, kg/m^3.

    Returns
    -------
    DiskInertia
        ``m = rho pi (Do^2 - Di^2) w / 4``, ``Jp = m (Do^2 + Di^2) / 8`` and
        ``Jd = Jp / 2 + m w^2 / 12``.

    Raises
    ------
    RotorbeamError
        Naming the field, if a value is out of range or ``Di >= Do``.
    """
    do = bounded("outer_diameter", outer_diameter, "m", *LENGTH_RANGE)
    di = bounded("inner_diameter", inner_diameter, "m", 0.0, LENGTH_RANGE[1])
    if not di < do:
        raise field_error(
            "inner_diameter",
            f"must be smaller than the outer_diameter {do:g} m",
            value=inner_diameter,
        )
    w = bounded("width", width, "m", *LENGTH_RANGE)
    density = bounded("rho", rho, "kg/m^3", *DENSITY_RANGE)
    mass = density * math.pi * (do - di) * (do + di) * w / 4.0
    polar = mass * (do * do + di * di) / 8.0
    return DiskInertia(mass=mass, Jd=polar / 2.0 + mass * w * w / 12.0, Jp=polar)


def unbalance_eccentricity(unbalance: float, mass: float) -> float:
    """The eccentricity of an unbalance ``U = m e`` on a disk of mass ``m``.

    Parameters
    ----------
    unbalance : float
        ``U``, kg m (12 g mm is 1.2e-5 kg m).
    mass : float
        The disk's mass, kg, positive.

    Returns
    -------
    float
        ``e = U / m``, m.

    Raises
    ------
    RotorbeamError
        For ``unbalance`` (negative, or too large) or ``mass`` (out of range, or zero:
        an unbalance needs a mass to sit on).
    """
    u = bounded("unbalance", unbalance, "kg m", 0.0, MAX_MASS * MAX_ECCENTRICITY)
    m = bounded("mass", mass, "kg", 0.0, MAX_MASS)
    if m == 0.0:
        raise field_error("unbalance", "needs a disk mass > 0 (the mass is 0 kg)", value=u)
    return u / m


def parse_grade(text: object) -> float:
    """The ``G`` of a balance quality grade written ``"G2.5"``, mm/s.

    Raises
    ------
    RotorbeamError
        For ``grade`` (the field), if ``text`` is not one of ISO 21940-11's grades
        :data:`GRADES` written ``"G<value>"``.
    """
    match = _GRADE.fullmatch(text) if isinstance(text, str) else None
    value = float(match.group("value")) if match else math.nan
    if value not in GRADES:
        allowed = ", ".join(f"G{g:g}" for g in GRADES)
        raise field_error("grade", f"must be a balance quality grade: {allowed}", value=text)
    return value


def grade_eccentricity(grade: float, speed: float) -> float:
    """The eccentricity of balance quality grade ``grade`` at ``speed`` (ISO 21940-11).

    Parameters
    ----------
    grade : float
        ``G = e Omega``, mm/s (2.5 for G2.5).
    speed : float
        The maximum service speed ``Omega``, rad/s.

    Returns
    -------
    float
        ``e = G / Omega``, m: ``G / 1000 / Omega``.

    Raises
    ------
    RotorbeamError
        For ``grade_speed``, if the speed is not positive and at most
        :data:`~rotorbeam.model.MAX_SPEED`.
    """
    omega = bounded("grade_speed", speed, "rad/s", 0.0, MAX_SPEED)
    if omega == 0.0:
        raise field_error("grade_speed", "must be positive (in rad/s)", value=speed)
    return grade / 1000.0 / omega
