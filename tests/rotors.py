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
