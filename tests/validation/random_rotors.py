"""A generator of valid random rotor models, for checking rotorbeam against its FE reference.

``random_rotor(seed)`` draws, reproducibly from the seed alone (numpy's PCG64):

- 2 to 40 uniform segments, 20 to 300 mm long, of 15 to 120 mm nominal diameter
  (each segment 0.6 to 1.6 times the rotor's nominal), hollow with probability 0.35
  (bore 0.2 to 0.85 of the outside), of steel, stainless steel, aluminium or titanium
  (a second material on some segments with probability 0.2), with Cowper's shear
  coefficient or a given one in [0.5, 0.95];
- 1 to 5 rigid disks, anywhere on the shaft or on a segment end, sized from a steel
  disk 1.5 to 5 shaft diameters across and 10 to 80 mm wide, with an eccentricity of
  1 to 100 um at a random phase;
- 2 to 5 bearings at distinct positions (both shaft ends with probability 0.7 each),
  stiffness log-uniform in 1e5 to 1e10 N/m, damping log-uniform in 10 to 1e4 N s/m
  (none with probability 0.2);
- Timoshenko (70 %), Rayleigh (15 %) or Euler-Bernoulli (15 %) beams, the shaft's
  gyroscopic moment on with probability 0.8.

Every model is valid by construction (the Rotor constructor checks it again).
"""

from __future__ import annotations

import math

import numpy as np

import rotorbeam as rb

__all__ = ["MATERIALS", "random_rotor"]

#: (name, E (Pa), Poisson's ratio, density (kg/m^3)).
MATERIALS = (
    ("steel", 210e9, 0.30, 7850.0),
    ("stainless", 193e9, 0.29, 8000.0),
    ("aluminium", 70e9, 0.33, 2700.0),
    ("titanium", 114e9, 0.34, 4430.0),
)
STEEL_DENSITY = 7850.0


def _material(index: int) -> rb.Material:
    name, E, nu, rho = MATERIALS[index]
    return rb.Material.from_constants(E=E, nu=nu, rho=rho, name=name)


def random_rotor(seed: int) -> rb.Rotor:
    """A valid random rotor, a function of ``seed`` alone."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 41))
    first = int(rng.integers(len(MATERIALS)))
    second = int(rng.integers(len(MATERIALS))) if rng.random() < 0.2 else first
    nominal = rng.uniform(0.015, 0.12)
    segments = []
    for _ in range(n):
        material = _material(second if rng.random() < 0.3 else first)
        diameter = nominal * rng.uniform(0.6, 1.6)
        inner = diameter * rng.uniform(0.2, 0.85) if rng.random() < 0.35 else 0.0
        kappa = None if rng.random() < 0.5 else float(rng.uniform(0.5, 0.95))
        segments.append(
            rb.Segment(
                length=float(rng.uniform(0.02, 0.3)),
                diameter=float(diameter),
                material=material,
                inner_diameter=float(inner),
                shear_coefficient=kappa,
            )
        )
    ends = np.concatenate([[0.0], np.cumsum([s.length for s in segments])])
    total = float(ends[-1])

    disks = []
    for _ in range(int(rng.integers(1, 6))):
        x = float(rng.choice(ends)) if rng.random() < 0.5 else float(rng.uniform(0.0, total))
        segment = segments[min(int(np.searchsorted(ends, x, side="right")) - 1, n - 1)]
        bore = segment.diameter
        outer = bore * rng.uniform(1.5, 5.0)
        width = rng.uniform(0.01, 0.08)
        mass = STEEL_DENSITY * math.pi * width * (outer**2 - bore**2) / 4
        jp = mass * (outer**2 + bore**2) / 8
        jd = jp / 2 + mass * width**2 / 12
        disks.append(
            rb.Disk(
                x=x,
                mass=float(mass),
                Jd=float(jd),
                Jp=float(jp),
                eccentricity=float(10 ** rng.uniform(-6, -4)),
                phase=float(rng.uniform(0, 2 * math.pi)),
            )
        )

    count = int(rng.integers(2, 6))
    positions: list[float] = []
    if rng.random() < 0.7:
        positions.append(0.0)
    if rng.random() < 0.7:
        positions.append(total)
    while len(positions) < count:
        x = float(rng.uniform(0.0, total))
        if all(abs(x - p) > 0.01 * total for p in positions):
            positions.append(x)
    bearings = []
    for x in sorted(positions):
        k = float(10 ** rng.uniform(5, 10))
        c = 0.0 if rng.random() < 0.2 else float(10 ** rng.uniform(1, 4))
        bearings.append(rb.Bearing(x=x, k=k, c=c))

    beam = str(rng.choice(["timoshenko"] * 14 + ["rayleigh"] * 3 + ["euler-bernoulli"] * 3))
    return rb.Rotor(
        segments=tuple(segments),
        disks=tuple(disks),
        bearings=tuple(bearings),
        beam=beam,
        shaft_gyroscopic=bool(rng.random() < 0.8),
        name=f"random rotor, seed {seed}",
    )
