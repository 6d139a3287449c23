"""Rotors that several test folders share, built from the examples."""

from __future__ import annotations

import dataclasses

import rotorbeam as rb

from conftest import EXAMPLES


def anisotropic_rotor(name: str = "kandouci2024_c2000.toml") -> rb.Rotor:
    """The paper's rotor on anisotropic, cross-coupled supports (unstable above ~100 rad/s)."""
    rotor = rb.load_model(EXAMPLES / name)
    bearings = tuple(
        rb.Bearing(b.x, kyy=b.k, kzz=0.5 * b.k, kyz=0.2 * b.k, kzy=-0.3 * b.k, cyy=b.c, czz=b.c)
        for b in rotor.bearings
    )
    return dataclasses.replace(rotor, bearings=bearings, name="anisotropic")


def tabulated_rotor(name: str = "kandouci2024_c2000.toml") -> rb.Rotor:
    """The paper's rotor on bearings whose coefficients are tabulated against speed."""
    rotor = rb.load_model(EXAMPLES / name)
    bearings = tuple(
        rb.Bearing(
            b.x,
            speeds=[0, 2000, 4000],
            kyy=[b.k, 1.5 * b.k, 2 * b.k],
            kzz=[0.5 * b.k, 0.8 * b.k, 1.2 * b.k],
            kyz=[0, 0.1 * b.k, 0.3 * b.k],
            kzy=[0, -0.2 * b.k, -0.4 * b.k],
            cyy=b.c,
            czz=b.c,
        )
        for b in rotor.bearings
    )
    return dataclasses.replace(rotor, bearings=bearings, name="tabulated")


def stepped_rotor(
    *, k: float = 2e7, c: float = 400.0, anisotropic: bool = True, circulatory: bool = False
) -> rb.Rotor:
    """A stepped Timoshenko rotor with two disks, gyroscopic, on damped supports that
    are anisotropic with symmetric cross-coupling (reciprocal at zero spin); with
    ``circulatory`` the second bearing gets a skew-symmetric cross-coupling too and
    added mass (a fluid-film bearing or seal: not reciprocal)."""
    steel = rb.Material.from_constants(E=2.1e11, nu=0.3, rho=7850.0)
    segments = [
        rb.Segment(0.2, 0.04, steel),
        rb.Segment(0.5, 0.06, steel),
        rb.Segment(0.3, 0.045, steel),
    ]
    disks = [rb.Disk(0.35, 8.0, 0.03, 0.06, 2e-5, 0.3), rb.Disk(0.85, 5.0, 0.02, 0.04, 1e-5, 2.0)]
    if anisotropic:
        bearings = [
            rb.Bearing(
                0.05,
                kyy=k,
                kzz=1.7 * k,
                kyz=0.2 * k,
                kzy=0.2 * k,
                cyy=c,
                czz=2 * c,
                cyz=0.3 * c,
                czy=0.3 * c,
            ),
            rb.Bearing(0.95, kyy=1.3 * k, kzz=0.8 * k, cyy=1.5 * c, czz=c)
            if not circulatory
            else rb.Bearing(
                0.95,
                kyy=1.3 * k,
                kzz=0.8 * k,
                kyz=0.4 * k,
                kzy=-0.1 * k,
                cyy=1.5 * c,
                czz=c,
                myy=0.3,
                mzz=0.2,
            ),
        ]
    else:
        bearings = [rb.Bearing(0.05, k=k, c=c), rb.Bearing(0.95, k=1.3 * k, c=1.5 * c)]
    return rb.Rotor(segments=segments, disks=disks, bearings=bearings)
