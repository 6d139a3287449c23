"""Speed-dependent coefficients of a plain journal bearing from short-bearing theory.

Writes ``examples/journal_bearing_nde.csv`` (the non-drive-end bearing of
``examples/journal_bearing_compressor.toml``) and prints the drive-end bearing as
the inline ``[[bearings]]`` lists of that file, so the example's numbers can be
reproduced::

    python tools/short_bearing_table.py            # write the CSV, print the TOML
    python tools/short_bearing_table.py --check    # exit 1 if the CSV is stale

Theory: the short-bearing (Ocvirk) approximation of a plain, 360-degree journal
bearing with the half-Sommerfeld (pi-film) cavitation condition, as tabulated by
Lund and written in closed form in Friswell, Penny, Garvey and Lees, *Dynamics of
Rotating Machines* (2010), section 5.5. For a static load ``W`` (N), journal radius
``R``, length ``L``, radial clearance ``C`` (m), viscosity ``eta`` (Pa s) and spin
``Omega`` (rad/s), the eccentricity ratio ``e`` solves the load equation

    W = eta Omega R L^3 / (4 C^2) * e sqrt(pi^2 (1 - e^2) + 16 e^2) / (1 - e^2)^2

and with ``h0 = 1 / (pi^2 (1 - e^2) + 16 e^2)^(3/2)`` the coefficients are
``k_ij = (W / C) a_ij`` and ``c_ij = (W / (C Omega)) b_ij``::

    a_hh =  4 h0 (pi^2 (2 - e^2) + 16 e^2)
    a_hv =  pi h0 (pi^2 (1 - e^2)^2 - 16 e^4) / (e sqrt(1 - e^2))
    a_vh = -pi h0 (pi^2 (1 - e^2) (1 + 2 e^2) + 32 e^2 (1 + e^2)) / (e sqrt(1 - e^2))
    a_vv =  4 h0 (pi^2 (1 + 2 e^2) + 32 e^2 (1 + e^2) / (1 - e^2))
    b_hh =  2 pi h0 sqrt(1 - e^2) (pi^2 (1 + 2 e^2) - 16 e^2) / e
    b_hv =  b_vh = -8 h0 (pi^2 (1 + 2 e^2) - 16 e^2)
    b_vv =  2 pi h0 (pi^2 (1 - e^2)^2 + 48 e^2) / (e sqrt(1 - e^2))

``h`` is horizontal and ``v`` the direction of the load (vertical). In rotorbeam's
axes ``y`` is horizontal and ``z`` vertical (the rotor spins from ``y`` to ``z``), so
``kyy = k_hh``, ``kyz = k_hv``, ``kzy = k_vh``, ``kzz = k_vv`` and the same for ``c``.
The bearing loads are the rotor's static reactions under gravity (9.80665 m/s^2),
computed from the shaft and disks of ``examples/compressor_6stage.toml`` (the same
rotor as the journal-bearing example).

Honest limits: short-bearing theory is a fair first estimate for L/D <= 0.5 and an
isoviscous film; it neglects film temperature rise, turbulence and oil inertia (no
added mass). At a fixed load the direct stiffness in the load direction *falls* as
the speed rises (the journal rides nearer the centre), while the cross-coupled
stiffness grows: that is the physics of this model, not a defect of the table.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import NamedTuple

from scipy.optimize import brentq

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import rotorbeam as rb  # noqa: E402

#: The shaft and disks that load the bearings (journal_bearing_compressor.toml has the same).
MODEL = ROOT / "examples" / "compressor_6stage.toml"
CSV = ROOT / "examples" / "journal_bearing_nde.csv"
GRAVITY = 9.80665  # m/s^2

#: The bearing: 100 mm journal, L/D = 0.4, clearance ratio C/R = 2e-3, ISO VG 32 oil
#: at about 50 degC.
RADIUS = 0.05  # m
LENGTH = 0.04  # m
CLEARANCE = 100e-6  # m, radial
VISCOSITY = 0.020  # Pa s
SPEEDS_RPM = tuple(range(2000, 14001, 1000))


class Journal(NamedTuple):
    """A plain journal bearing's geometry and oil: radius, length, radial clearance (m),
    viscosity (Pa s)."""

    radius: float
    length: float
    clearance: float
    viscosity: float


#: The compressor's bearing (the constants above).
COMPRESSOR = Journal(RADIUS, LENGTH, CLEARANCE, VISCOSITY)


def bearing_loads(rotor: rb.Rotor) -> tuple[float, float]:
    """Static reactions (N) of a rotor on two bearings under gravity."""
    left, right = (b.x for b in rotor.bearings)
    masses = [(d.mass, d.x) for d in rotor.disks]
    for segment, start in zip(rotor.segments, rotor.segment_ends, strict=False):
        masses.append((segment.mass, start + 0.5 * segment.length))
    weight = GRAVITY * math.fsum(m for m, _ in masses)
    right_load = GRAVITY * math.fsum(m * (x - left) for m, x in masses) / (right - left)
    return weight - right_load, right_load


def eccentricity(load: float, omega: float, journal: Journal = COMPRESSOR) -> float:
    """The eccentricity ratio that carries ``load`` (N) at ``omega`` (rad/s)."""
    j = journal
    scale = j.viscosity * omega * j.radius * j.length**3 / (4.0 * j.clearance**2)

    def excess(e: float) -> float:
        capacity = e * math.sqrt(math.pi**2 * (1 - e * e) + 16 * e * e) / (1 - e * e) ** 2
        return scale * capacity - load

    return brentq(excess, 1e-9, 1 - 1e-9, xtol=1e-15, rtol=1e-15)


def coefficients(load: float, omega: float, journal: Journal = COMPRESSOR) -> dict[str, float]:
    """kyy ... kzz (N/m) and cyy ... czz (N s/m) at one speed (module docstring)."""
    e = eccentricity(load, omega, journal)
    pi2, e2 = math.pi**2, e * e
    h0 = 1.0 / (pi2 * (1 - e2) + 16 * e2) ** 1.5
    root = math.sqrt(1 - e2)
    k, c = load / journal.clearance, load / (journal.clearance * omega)
    b_hv = -8 * h0 * (pi2 * (1 + 2 * e2) - 16 * e2)
    return {
        "kyy": k * 4 * h0 * (pi2 * (2 - e2) + 16 * e2),
        "kyz": k * math.pi * h0 * (pi2 * (1 - e2) ** 2 - 16 * e2 * e2) / (e * root),
        "kzy": -k
        * math.pi
        * h0
        * (pi2 * (1 - e2) * (1 + 2 * e2) + 32 * e2 * (1 + e2))
        / (e * root),
        "kzz": k * 4 * h0 * (pi2 * (1 + 2 * e2) + 32 * e2 * (1 + e2) / (1 - e2)),
        "cyy": c * 2 * math.pi * h0 * root * (pi2 * (1 + 2 * e2) - 16 * e2) / e,
        "cyz": c * b_hv,
        "czy": c * b_hv,
        "czz": c * 2 * math.pi * h0 * (pi2 * (1 - e2) ** 2 + 48 * e2) / (e * root),
        "eccentricity": e,
    }


KEYS = ("kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz")


def rows(load: float) -> list[dict[str, float]]:
    """The table at every speed of :data:`SPEEDS_RPM`."""
    return [coefficients(load, rpm * math.pi / 30.0) for rpm in SPEEDS_RPM]


def csv_text(load: float) -> str:
    """The CSV file: stiffness in MN/m, damping in N s/m, speed in rpm."""
    lines = [
        "# Non-drive-end bearing of examples/journal_bearing_compressor.toml: plain journal,",
        f"# D = {2e3 * RADIUS:g} mm, L = {1e3 * LENGTH:g} mm, C = {1e6 * CLEARANCE:g} um radial, "
        f"eta = {VISCOSITY:g} Pa s, static load W = {load:.1f} N.",
        "# Short-bearing (Ocvirk) closed forms, written by tools/short_bearing_table.py:",
        "# do not edit by hand. y horizontal, z vertical (the load direction).",
        "speed [rpm], kyy [MN/m], kyz [MN/m], kzy [MN/m], kzz [MN/m], "
        "cyy [N s/m], cyz [N s/m], czy [N s/m], czz [N s/m]",
    ]
    for rpm, row in zip(SPEEDS_RPM, rows(load), strict=True):
        stiffness = [f"{row[key] / 1e6:.5g}" for key in KEYS[:4]]
        damping = [f"{row[key]:.5g}" for key in KEYS[4:]]
        lines.append(", ".join([str(rpm), *stiffness, *damping]))
    return "\n".join(lines) + "\n"


def toml_text(load: float) -> str:
    """The drive-end bearing as inline ``[[bearings]]`` lists (N/m, N s/m, rad/s)."""
    table = rows(load)
    speeds = ", ".join(f"{rpm * math.pi / 30.0:.9g}" for rpm in SPEEDS_RPM)
    lines = [f"# static load W = {load:.1f} N", f"speeds = [{speeds}]"]
    for key in KEYS:
        lines.append(f"{key} = [{', '.join(f'{row[key]:.5g}' for row in table)}]")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the CSV is stale")
    args = parser.parse_args()
    rotor = rb.load_model(MODEL)
    drive_end, non_drive_end = bearing_loads(rotor)
    text = csv_text(non_drive_end)
    if args.check:
        return 0 if CSV.read_text() == text else 1
    CSV.write_text(text)
    print(toml_text(drive_end), end="")
    eps = [row["eccentricity"] for row in rows(drive_end)]
    print(f"# eccentricity ratio {eps[0]:.3f} to {eps[-1]:.3f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
