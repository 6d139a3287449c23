"""The rotor as the solvers see it: stations and the uniform fields between them.

A station is placed at every segment end and at every disk and bearing; items
at one position add up. Between two neighbouring stations lies one *field*: a
uniform piece of one segment, solved exactly. Station ``j`` joins field ``j - 1``
(on its left) and field ``j`` (on its right); station 0 is the left end and
station ``n`` the right end of the shaft.

All arrays are plain numpy arrays, one entry per field or per station, so that
the physics can be evaluated for all fields and all frequencies at once.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from rotorbeam.model import POSITION_TOLERANCE, Bearing, Rotor
from rotorbeam.supports import SupportTerms, support_terms

__all__ = ["Layout", "layout"]


@dataclass(frozen=True)
class Layout:
    """Stations and fields of a rotor, as arrays.

    Attributes
    ----------
    x : ndarray, shape (n + 1,)
        Station positions, m.
    segment : ndarray of int, shape (n,)
        Index of the model segment each field belongs to.
    length, E, G, rho : ndarray, shape (n,)
        Field length (m), Young's and shear moduli (Pa), density (kg/m^3).
    diameter, inner_diameter : ndarray, shape (n,)
        Outer and inner diameter, m.
    area, inertia : ndarray, shape (n,)
        Section area (m^2) and second moment of area (m^4).
    rotary : ndarray, shape (n,)
        Second moment of area that carries rotary inertia, m^4 (0 for
        Euler-Bernoulli).

    A field of a segment with layers (:class:`rotorbeam.model.Layer`) has equivalent
    ``inertia = E I / E``, ``rho = rho S / S``, ``rotary = rho I / rho`` and
    ``shear_stiffness``, each sum over the section and its layers, so that every
    product the solvers form (``E I``, ``rho S``, ``rho I``, ``rho I_p``) is the sum.
    polar : ndarray, shape (n,)
        Polar second moment that carries the shaft gyroscopic moment, m^4 (0 when
        the shaft gyroscopic moment is neglected).
    shear_stiffness : ndarray, shape (n,)
        ``k G S``, N; ``inf`` for the Rayleigh and Euler-Bernoulli beams.
    rigid : ndarray of bool, shape (n + 1,)
        Stations with an infinitely stiff (pinned) support.
    supports : tuple of (int, int, Bearing)
        Every bearing with its station and its index in the model; their
        coefficients at a spin speed come from :meth:`support_terms`.
    mass, Jd, Jp : ndarray, shape (n + 1,)
        Summed disk mass (kg) and moments of inertia (kg m^2).
    unbalance : ndarray of complex, shape (n + 1,)
        Summed ``m e exp(j phase)``, kg m.
    disks, bearings : tuple of tuple of int
        Indices of the model's disks and bearings at each station.
    segment_ends : tuple of bool
        Whether each station is a segment end.
    length_scale, stiffness_scale : float
        Reference length (m) and bending stiffness (N m^2) that make the state
        vectors dimensionless inside the solvers.
    """

    x: np.ndarray
    segment: np.ndarray
    length: np.ndarray
    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray
    diameter: np.ndarray
    inner_diameter: np.ndarray
    area: np.ndarray
    inertia: np.ndarray
    rotary: np.ndarray
    polar: np.ndarray
    shear_stiffness: np.ndarray
    rigid: np.ndarray
    supports: tuple[tuple[int, int, Bearing], ...]
    mass: np.ndarray
    Jd: np.ndarray
    Jp: np.ndarray
    unbalance: np.ndarray
    disks: tuple[tuple[int, ...], ...]
    bearings: tuple[tuple[int, ...], ...]
    segment_ends: tuple[bool, ...]
    length_scale: float
    stiffness_scale: float

    @property
    def n_fields(self) -> int:
        """Number of fields ``n``."""
        return len(self.length)

    @property
    def n_stations(self) -> int:
        """Number of stations ``n + 1``."""
        return len(self.x)

    @property
    def bending_stiffness(self) -> np.ndarray:
        """``E I`` of each field, N m^2."""
        return self.E * self.inertia

    @property
    def section_modulus(self) -> np.ndarray:
        """Bending section modulus ``W_b = 2 I / d`` of each field, m^3."""
        return 2.0 * self.inertia / self.diameter

    @functools.cached_property
    def isotropic(self) -> bool:
        """True if every support is isotropic: four unknowns per field suffice.

        (Worked out on first use and kept: the layout does not change, and every
        evaluation of ``Delta`` asks.)
        """
        return all(b.isotropic for _, _, b in self.supports)

    @property
    def tabulated(self) -> bool:
        """True if some support's coefficients depend on the spin speed."""
        return any(b.tabulated for _, _, b in self.supports)

    @property
    def moving(self) -> bool:
        """True if some bearing stands on a pedestal or is a magnetic bearing
        (docs/theory.md section 13): its impedance then depends on the whirl frequency,
        solved by the numpy path."""
        return any(
            b.pedestal is not None
            or b.amb is not None
            or b.foundation is not None
            or b.whirl_table is not None
            for _, _, b in self.supports
        )

    def with_nonconservative(self, factor: float) -> Layout:
        """The layout of ``rotor.scaled_nonconservative(factor)`` without placing the
        stations again: every support's damping and circulatory stiffness scaled by
        ``factor`` (:meth:`rotorbeam.model.Bearing.with_nonconservative`)."""
        scaled = tuple((j, i, b.with_nonconservative(factor)) for j, i, b in self.supports)
        return dataclasses.replace(self, supports=scaled)

    def support_terms(self, spin: np.ndarray, *, synchronous: bool = False) -> SupportTerms:
        """Support coefficients at every station at the spin speeds ``spin`` (rad/s).

        Arrays (1, n + 1) where no support depends on the spin speed: then worked out
        once and kept, read-only (a root search asks at every step).
        """
        if not self.tabulated:
            return self._fixed_support_terms
        return support_terms(self.supports, self.n_stations, spin, synchronous=synchronous)

    @functools.cached_property
    def _fixed_support_terms(self) -> SupportTerms:
        terms = support_terms(self.supports, self.n_stations, np.zeros(1))
        for name in ("kd", "kc", "cd", "cc", "md", "mc"):
            getattr(terms, name).setflags(write=False)
        return terms

    @property
    def bare(self) -> np.ndarray:
        """Stations where no quantity jumps: no item and the same section on both sides."""
        supported = np.zeros(self.n_stations, dtype=bool)
        supported[[station for station, _, _ in self.supports]] = True
        items = supported | (self.mass != 0) | (self.Jd != 0) | (self.Jp != 0)
        same = np.zeros(self.n_stations, dtype=bool)
        names = (
            "E",
            "G",
            "rho",
            "diameter",
            "inner_diameter",
            "shear_stiffness",
            "inertia",
            "rotary",
        )
        same[1:-1] = np.all([getattr(self, a)[:-1] == getattr(self, a)[1:] for a in names], axis=0)
        return same & ~items & (self.unbalance == 0)

    def field_at(self, x: np.ndarray, *, side: np.ndarray | int = 1) -> np.ndarray:
        """Index of the field holding each position.

        Parameters
        ----------
        x : array_like
            Axial positions, m, on the shaft.
        side : array_like of {-1, +1}
            At a station, take the field on its left (-1) or right (+1); at the
            ends the one field there is taken.
        """
        x = np.asarray(x, dtype=float)
        side = np.broadcast_to(np.asarray(side), x.shape)
        left = np.searchsorted(self.x, x, side="left") - 1
        right = np.searchsorted(self.x, x, side="right") - 1
        index = np.where(side < 0, left, right)
        return np.clip(index, 0, self.n_fields - 1)


def _near_any(x: np.ndarray, points: np.ndarray, tolerance: float) -> np.ndarray:
    """Whether each of ``x`` lies within ``tolerance`` of one of the sorted ``points``."""
    index = np.clip(np.searchsorted(points, x), 1, len(points) - 1)
    return np.minimum(np.abs(x - points[index - 1]), np.abs(x - points[index])) <= tolerance


def _cluster(positions: list[float], tolerance: float) -> list[float]:
    """Merge positions closer than ``tolerance``; keep the first of each group."""
    merged: list[float] = []
    for x in sorted(positions):
        if not merged or x - merged[-1] > tolerance:
            merged.append(x)
    return merged


def _station_positions(rotor: Rotor, tolerance: float) -> np.ndarray:
    """The stations, m: segment ends, disks and bearings, merged within ``tolerance``.

    Segment ends win over items within the tolerance, so that x = 0.6 and a
    cumulative sum of 0.6000000000000001 are one station.
    """
    total = rotor.length
    ends = list(rotor.segment_ends)
    items = [d.x for d in rotor.disks] + [b.x for b in rotor.bearings]
    stations = _cluster(ends + [min(max(x, 0.0), total) for x in items], tolerance)
    end_array = np.array(ends)
    for i, x in enumerate(stations):
        k = int(np.argmin(np.abs(end_array - x)))
        if abs(end_array[k] - x) <= tolerance:
            stations[i] = ends[k]
    return np.array(stations)


def _field_sections(rotor: Rotor, segments: list) -> tuple[np.ndarray, ...]:
    """Each field's ``I``, ``k G S``, ``rho``, rotary and polar second moments.

    Layers (docs/theory.md, "Layers"): the solvers form E I, k G S, rho S, rho I and
    rho I_p from these arrays; the sums are carried by an equivalent second moment
    E I / E of the section, density rho S / S and rotary moment rho I / rho.
    """
    n = len(segments)
    inertia = np.array([s.inertia for s in segments])
    timoshenko = rotor.beam == "timoshenko"
    shear = np.array(
        [s.kappa * s.material.G * s.area if timoshenko else math.inf for s in segments]
    )
    rho = np.array([s.material.rho for s in segments])
    rotary_inertia = inertia
    layered = [i for i, s in enumerate(segments) if s.layers]
    if layered:
        inertia, shear, rho, rotary_inertia = (
            inertia.copy(),
            shear.copy(),
            rho.copy(),
            inertia.copy(),
        )
        for i in layered:
            s = segments[i]
            inertia[i] = s.bending_stiffness / s.material.E
            shear[i] = s.shear_stiffness if timoshenko else math.inf
            rho[i] = s.mass_per_length / s.area
            rotary_inertia[i] = s.rotary_per_length / rho[i]
    rotary = rotary_inertia if rotor.beam != "euler-bernoulli" else np.zeros(n)
    polar = 2.0 * rotary_inertia if rotor.shaft_gyroscopic else np.zeros(n)
    return inertia, shear, rho, rotary, polar


def _station_items(rotor: Rotor, x: np.ndarray):
    """The disks and bearings at each station: summed mass, ``J_d``, ``J_p`` and
    unbalance, rigid support, the supports ``(station, bearing, Bearing)`` and the
    disk and bearing numbers of each station."""
    n_stations = len(x)

    def station_of(position: float) -> int:
        return int(np.argmin(np.abs(x - position)))

    mass, Jd, Jp = (np.zeros(n_stations) for _ in range(3))
    rigid = np.zeros(n_stations, dtype=bool)
    supports = []
    unbalance = np.zeros(n_stations, dtype=complex)
    disks: list[list[int]] = [[] for _ in range(n_stations)]
    bearings: list[list[int]] = [[] for _ in range(n_stations)]
    for i, disk in enumerate(rotor.disks):
        j = station_of(disk.x)
        mass[j] += disk.mass
        Jd[j] += disk.Jd
        Jp[j] += disk.Jp
        unbalance[j] += disk.unbalance
        disks[j].append(i)
    for i, bearing in enumerate(rotor.bearings):
        j = station_of(bearing.x)
        rigid[j] |= bearing.rigid
        supports.append((j, i, bearing))
        bearings[j].append(i)
    return mass, Jd, Jp, unbalance, rigid, supports, disks, bearings


def layout(rotor: Rotor) -> Layout:
    """Place the stations of ``rotor`` and describe its fields as arrays."""
    total = rotor.length
    tolerance = POSITION_TOLERANCE * total
    ends = list(rotor.segment_ends)
    x = _station_positions(rotor, tolerance)
    n = len(x) - 1
    seg_index = np.searchsorted(np.array(ends), 0.5 * (x[:-1] + x[1:])) - 1
    seg_index = np.clip(seg_index, 0, len(rotor.segments) - 1)
    segments = [rotor.segments[i] for i in seg_index]
    length = np.diff(x)
    inertia, shear, rho, rotary, polar = _field_sections(rotor, segments)
    mass, Jd, Jp, unbalance, rigid, supports, disks, bearings = _station_items(rotor, x)
    E = np.array([s.material.E for s in segments])
    stiffness = E * inertia
    arrays = dict(
        x=x,
        segment=seg_index,
        length=length,
        E=E,
        G=np.array([s.material.G for s in segments]),
        rho=rho,
        diameter=np.array([s.diameter for s in segments]),
        inner_diameter=np.array([s.inner_diameter for s in segments]),
        area=np.array([s.area for s in segments]),
        inertia=inertia,
        rotary=rotary,
        polar=polar,
        shear_stiffness=shear,
        rigid=rigid,
        mass=mass,
        Jd=Jd,
        Jp=Jp,
        unbalance=unbalance,
    )
    for array in arrays.values():
        array.setflags(write=False)
    return Layout(
        **arrays,
        supports=tuple(supports),
        disks=tuple(tuple(d) for d in disks),
        bearings=tuple(tuple(b) for b in bearings),
        segment_ends=tuple(bool(v) for v in _near_any(x, np.array(ends), tolerance)),
        length_scale=total / n,
        stiffness_scale=float(np.exp(np.mean(np.log(stiffness)))),
    )
