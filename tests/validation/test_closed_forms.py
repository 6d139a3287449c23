"""Validation against closed forms: the pinned-pinned spinning shaft and the Jeffcott rotor.

Reference data: ``data/closed_form_shafts.csv``, ``data/closed_form_cases.csv`` and
``data/jeffcott_cases.csv`` (the formulas of ``data/closed_forms.md``).

Tolerances. Shaft: 1e-9 relative. The closed forms are polynomial roots (np.roots
of a quadratic or quartic, good to ~1e-14) and our roots are refined on the exact
characteristic function to a few units of round-off (~1e-13); 1e-9 leaves room for
the conditioning of Delta near a root and nothing for a modelling error. Jeffcott:
1e-8 relative on amplitude, 1e-8 rad on phase, 1e-8 on speeds and log decrements.
The beam model is exactly the Jeffcott rotor plus the inertia of a shaft of density
1e-6 kg/m^3, whose mass is ~1e-9 of the disk's: it shifts omega_n by a relative
~(17/35) m_shaft / m / 2 < 1e-9, and the response by at most that divided by the
distance from resonance, 2 zeta for the cases here (< 1e-7 worst case, 1e-9 typical):
the tolerance is set by the measured worst case, see the table's notes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb

from reference import simply_supported_whirl

try:
    from validation_tools import Record, half_unit, read_csv
except ImportError:  # tests/validation imported as a package
    from .validation_tools import Record, half_unit, read_csv

SHAFT_TOLERANCE = 1e-9
JEFFCOTT_TOLERANCE = 1e-8

SHAFTS = {row["shaft"]: row for row in read_csv("closed_form_shafts.csv")}
CASES = read_csv("closed_form_cases.csv")
JEFFCOTT = read_csv("jeffcott_cases.csv")


@pytest.fixture(scope="module")
def shaft_record():
    record = Record(
        "closed_forms_shaft",
        "Closed forms: pinned-pinned spinning shaft",
        "closed_forms.md (shared/validation): Euler-Bernoulli, Rayleigh and Timoshenko "
        "whirl frequencies and critical speeds of a uniform pinned-pinned shaft; cases in "
        "data/closed_form_cases.csv on the shafts of data/closed_form_shafts.csv",
        notes=[
            "Reference = the closed form evaluated in double precision (polynomial roots, "
            "~1e-14). Tolerance 1e-9: our roots are refined on the exact characteristic "
            "function to ~1e-13.",
            "The Euler-Bernoulli closed form has neither rotary inertia nor gyroscopic "
            "moment; those cases run with the shaft's gyroscopic moment off.",
            "Group 'formula vs printed' checks the test's own closed form against the "
            "worked instance printed in closed_forms.md, to half a unit of its last digit.",
        ],
    )
    yield record
    record.write()


@pytest.fixture(scope="module")
def jeffcott_record():
    record = Record(
        "closed_forms_jeffcott",
        "Closed forms: Jeffcott rotor",
        "closed_forms.md (shared/validation): unbalance response amplitude and phase, "
        "resonance peak, damped critical speed and log decrement of the Jeffcott rotor; "
        "cases in data/jeffcott_cases.csv",
        notes=[
            "Our model: a disk at mid-span of a pinned-pinned Timoshenko shaft of density "
            "1e-6 kg/m^3, damping by a zero-stiffness bearing at the disk. Tolerance 1e-8: the "
            "shaft's residual mass (~1e-9 of the disk's) is the only difference from the "
            "Jeffcott model.",
            "Phase rows compare angles: error and tolerance in rad.",
        ],
    )
    yield record
    record.write()


def cowper(nu: float, ratio: float) -> float:
    """Cowper (1966) for a hollow circle (written out here, not the library's)."""
    m2 = ratio * ratio
    return 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def shaft_parameters(name: str) -> dict[str, float]:
    row = SHAFTS[name]
    E, nu, rho = float(row["E"]), float(row["nu"]), float(row["rho"])
    d, d_in, length = float(row["diameter"]), float(row["inner_diameter"]), float(row["length"])
    given = row["shear_coefficient"].strip()
    kappa = float(given) if given else cowper(nu, d_in / d)
    return dict(
        length=length,
        E=E,
        G=E / (2 * (1 + nu)),
        rho=rho,
        area=math.pi * (d**2 - d_in**2) / 4,
        inertia=math.pi * (d**4 - d_in**4) / 64,
        kappa=kappa,
        diameter=d,
        inner_diameter=d_in,
        nu=nu,
        given=float(given) if given else None,
    )


def shaft_rotor(name: str, beam: str, gyroscopic: bool) -> rb.Rotor:
    p = shaft_parameters(name)
    material = rb.Material.from_constants(E=p["E"], nu=p["nu"], rho=p["rho"])
    segment = rb.Segment(
        p["length"], p["diameter"], material, p["inner_diameter"], shear_coefficient=p["given"]
    )
    return rb.Rotor(
        segments=(segment,),
        bearings=(rb.Bearing(0.0, math.inf), rb.Bearing(p["length"], math.inf)),
        beam=beam,
        shaft_gyroscopic=gyroscopic,
    )


def closed_form(case: dict[str, str]) -> float:
    p = shaft_parameters(case["shaft"])
    n = int(case["mode"])
    beam = case["beam"]
    direction = case["direction"]
    if beam == "euler-bernoulli":
        k = n * math.pi / p["length"]
        return k**2 * math.sqrt(p["E"] * p["inertia"] / (p["rho"] * p["area"]))
    critical = case["quantity"] == "critical"
    forward, backward = simply_supported_whirl(
        n,
        0.0 if critical else float(case["spin_rad_s"]),
        length=p["length"],
        E=p["E"],
        G=p["G"],
        rho=p["rho"],
        area=p["area"],
        inertia=p["inertia"],
        shear_coefficient=p["kappa"] if beam == "timoshenko" else None,
        gyroscopic=case["shaft_gyroscopic"] == "1",
        synchronous=direction if critical else None,
    )
    return forward if direction == "forward" else backward


def label(case: dict[str, str]) -> str:
    gm = "" if case["shaft_gyroscopic"] == "1" else ", GM off"
    return f"{case['shaft']} shaft, {case['beam']}{gm}"


def test_closed_form_reproduces_the_printed_worked_instance(shaft_record):
    rows = []
    for case in CASES:
        if not case["printed"]:
            continue
        value = float(case["printed"])
        spin = float(case["spin_rad_s"])
        rows.append(
            shaft_record.add(
                "formula vs printed",
                label(case),
                f"mode {case['mode']} {case['direction']} whirl at {spin:g} rad/s",
                value,
                closed_form(case),
                half_unit(case["printed"]) / value,
                unit="rad/s",
            )
        )
    assert len(rows) == 21
    shaft_record.check(rows)


@pytest.mark.parametrize("shaft", sorted(SHAFTS))
def test_pinned_pinned_shaft_matches_closed_forms(shaft_record, shaft):
    rows = []
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for case in CASES:
        if case["shaft"] == shaft:
            groups.setdefault((case["beam"], case["shaft_gyroscopic"]), []).append(case)
    for (beam, gm), cases in groups.items():
        rotor = shaft_rotor(shaft, beam, gm == "1")
        whirl = {}
        criticals = [c for c in cases if c["quantity"] == "critical"]
        count = max(int(c["mode"]) for c in criticals)
        result = rb.critical_speeds(rotor, count=count)
        for case in cases:
            n = int(case["mode"])
            direction = case["direction"]
            if case["quantity"] == "critical":
                ours = result.direction(direction)[n - 1]
                what = f"mode {n} {direction} critical speed"
            else:
                spin = float(case["spin_rad_s"])
                if spin not in whirl:
                    whirl[spin] = rb.whirl_frequencies(rotor, spin, count=3)
                ours = whirl[spin].direction(direction).frequency[n - 1]
                what = f"mode {n} {direction} whirl at {spin:g} rad/s"
            rows.append(
                shaft_record.add(
                    "whirl" if case["quantity"] == "whirl" else "critical speeds",
                    label(case),
                    what,
                    closed_form(case),
                    ours,
                    SHAFT_TOLERANCE,
                    unit="rad/s",
                )
            )
    assert len(rows) == sum(1 for c in CASES if c["shaft"] == shaft)
    shaft_record.check(rows)


def jeffcott(case: dict[str, str]) -> tuple[rb.Rotor, dict[str, float]]:
    m, length, d = float(case["mass"]), float(case["length"]), float(case["diameter"])
    E, nu, kappa = float(case["E"]), float(case["nu"]), float(case["shear_coefficient"])
    G = E / (2 * (1 + nu))
    area, inertia = math.pi * d**2 / 4, math.pi * d**4 / 64
    k = 1.0 / (length**3 / (48 * E * inertia) + length / (4 * kappa * G * area))
    zeta = float(case["zeta"])
    c = 2 * zeta * math.sqrt(k * m)
    e = float(case["eccentricity"])
    material = rb.Material.from_constants(E=E, nu=nu, rho=float(case["shaft_rho"]))
    rotor = rb.Rotor(
        segments=(rb.Segment(length, d, material, shear_coefficient=kappa),),
        disks=(rb.Disk(length / 2, m, eccentricity=e, phase=0.3),),
        bearings=(
            rb.Bearing(0.0, math.inf),
            rb.Bearing(length / 2, 0.0, c),
            rb.Bearing(length, math.inf),
        ),
    )
    shaft_mass = float(case["shaft_rho"]) * area * length
    return rotor, dict(m=m, k=k, zeta=zeta, e=e, wn=math.sqrt(k / m), mass_ratio=shaft_mass / m)


@pytest.mark.parametrize("case", JEFFCOTT, ids=[c["case"] for c in JEFFCOTT])
def test_jeffcott_rotor_matches_closed_form(jeffcott_record, case):
    rotor, p = jeffcott(case)
    assert p["mass_ratio"] < 1e-8
    wn, zeta, e = p["wn"], p["zeta"], p["e"]
    name = f"{case['case']} (zeta = {zeta:g})"
    ratios = np.array([float(r) for r in case["speed_ratios"].split()])
    response = rb.unbalance_response(rotor, ratios * wn, at=[rotor.disks[0].x])
    W = response.W[:, 0]
    rows = []
    for r, w in zip(ratios, W, strict=True):
        amplitude = e * r**2 / math.hypot(1 - r**2, 2 * zeta * r)
        lag = math.atan2(2 * zeta * r, 1 - r**2)
        rows.append(
            jeffcott_record.add(
                "unbalance response",
                name,
                f"amplitude at r = {r:g}",
                amplitude,
                abs(w),
                JEFFCOTT_TOLERANCE,
                unit="m",
            )
        )
        phase_error = abs(math.remainder(np.angle(w) - (0.3 - lag), 2 * math.pi))
        rows.append(
            jeffcott_record.add(
                "unbalance response",
                name,
                f"phase at r = {r:g} (unbalance at 0.3 rad)",
                0.3 - lag,
                float(np.angle(w)),
                JEFFCOTT_TOLERANCE,
                unit="rad",
                error=phase_error,
            )
        )
    damped = rb.critical_speeds(rotor, count=1, method="damped")
    undamped = rb.critical_speeds(rotor, count=1, method="undamped")
    root = math.sqrt(1 - zeta**2)
    for what, reference, ours in [
        ("damped critical speed omega_n sqrt(1 - zeta^2)", wn * root, damped.forward[0]),
        (
            "log decrement 2 pi zeta / sqrt(1 - zeta^2)",
            2 * math.pi * zeta / root,
            damped.forward_log_dec[0],
        ),
        ("undamped critical speed omega_n", wn, undamped.forward[0]),
        ("backward undamped critical speed omega_n", wn, undamped.backward[0]),
    ]:
        unit = "" if "log" in what else "rad/s"
        rows.append(
            jeffcott_record.add(
                "speeds", name, what, reference, ours, JEFFCOTT_TOLERANCE, unit=unit
            )
        )
    jeffcott_record.check(rows)


@pytest.mark.parametrize("case", JEFFCOTT, ids=[c["case"] for c in JEFFCOTT])
def test_jeffcott_resonance_peak(jeffcott_record, case):
    # Heavy damping (zeta = 0.3) widens the peak search window past zero speed; it is
    # kept above zero (this found a bug: the window went below 0 rad/s).
    rotor, p = jeffcott(case)
    zeta = p["zeta"]
    reference = p["wn"] / math.sqrt(1 - 2 * zeta**2)
    row = jeffcott_record.add(
        "speeds",
        f"{case['case']} (zeta = {zeta:g})",
        "resonance peak omega_n / sqrt(1 - 2 zeta^2)",
        reference,
        math.nan,
        JEFFCOTT_TOLERANCE,
        unit="rad/s",
    )
    peak = rb.critical_speeds(rotor, count=1, method="peak", at=rotor.disks[0].x)
    row.ours = float(peak.forward[0])
    row.error = abs(row.ours - reference) / reference
    jeffcott_record.check([row])
