"""Random rotors against the finite-element reference: critical speeds and unbalance response.

``random_rotors.random_rotor(seed)`` draws valid models (2-40 segments, hollow and
solid, 1-5 disks, 2-5 bearings of 1e5-1e10 N/m, all three beam theories). For each,
the lowest 8 forward and 8 backward undamped critical speeds and the unbalance
response at every station at 5 speeds (with the bearings' damping) are compared
with rotorbeam.fem's Timoshenko finite-element model, built from the same rotor
but solved independently of the exact field solution (its matrices and scipy).

The FE reference's accuracy sets each tolerance, from the FE alone:

* discretisation: the difference of two meshes, elements of 0.2 and 0.1 over the
  largest wavenumber at the top speed. The error is h^2 (Timoshenko) or h^4, so the
  difference bounds the finer mesh's error (it is 3 to 15 times it);
* round-off: the first-order effect of rounding every entry of the FE matrices,
  for a critical speed ``eps (|v|'|K||v| / v'Kv + |v|'|M||v| / |v'Mv|) / 2`` (mode
  ``v``), for a response ``eps |D^-1| |D| |u|`` (Skeel). Large for a mode carried by
  a soft bearing under a stiff shaft, where the FE's nodal energies cancel (the
  exact method has no such cancellation). The FE responses are solved with
  iterative refinement so that the solver adds nothing to that;
* 1e-10 for the rest of the arithmetic.

Also checked: the FE critical speeds are upper bounds (Rayleigh-Ritz with a
conforming element), to within the round-off bound.

Seeds are fixed: 0 .. N-1, N = ROTORBEAM_RANDOM_ROTORS (default 40), starting at
ROTORBEAM_RANDOM_ROTORS_START (default 0). A failing model (or one on which
rotorbeam raises or warns) is written, with what failed, to
``tests/artifacts/validation/random_rotors/seed_<seed>.toml`` for ``rb.load_model``.
"""

from __future__ import annotations

import math
import os
import traceback
import warnings

import numpy as np
import pytest
import scipy.linalg

import rotorbeam as rb
from rotorbeam.fem import dynamic_matrix, fe_model

try:
    from random_rotors import random_rotor
    from validation_tools import ARTIFACTS, EPS, Record
except ImportError:  # tests/validation imported as a package
    from .random_rotors import random_rotor
    from .validation_tools import ARTIFACTS, EPS, Record

COUNT = 8
RESPONSE_SPEEDS = 5
COARSE, FINE = 0.2, 0.1  # element length times the largest wavenumber
ARITHMETIC = 1e-10
N_MODELS = int(os.environ.get("ROTORBEAM_RANDOM_ROTORS", "40"))
START = int(os.environ.get("ROTORBEAM_RANDOM_ROTORS_START", "0"))
SEEDS = list(range(START, START + N_MODELS))
FAILURES = ARTIFACTS / "random_rotors"


@pytest.fixture(scope="module")
def record():
    record = Record(
        "random_rotors",
        "Random rotors against the finite-element reference",
        "tests/validation/random_rotors.py models (fixed seeds) against rotorbeam.fem "
        "(Timoshenko/Rayleigh/Euler-Bernoulli beam elements), two meshes",
        notes=[
            "One row per model and check: the worst entry by error/tolerance (critical "
            f"speeds: the lowest {COUNT} forward and {COUNT} backward; unbalance response: "
            f"|W| at every station at {RESPONSE_SPEEDS} speeds, error relative to the "
            "largest |W| along the shaft).",
            "Tolerance = difference of the two FE meshes (bounds the finer one's h^2 or h^4 "
            "error) + the FE's round-off bound for that mode + 1e-10.",
            f"Seeds {SEEDS[0]}..{SEEDS[-1]}" if SEEDS else "No seeds",
        ],
    )
    yield record
    record.write()


def max_wavenumber(rotor: rb.Rotor, omega: float) -> float:
    """Largest wavenumber (1/m) of bending, shear or rotary waves at ``omega`` rad/s."""
    top = 0.0
    for s in rotor.segments:
        m = s.material
        bending = (m.rho * s.area * omega**2 / (m.E * s.inertia)) ** 0.25
        shear = omega * math.sqrt(m.rho / (s.kappa * m.G))
        rotary = omega * math.sqrt(m.rho / m.E)
        top = max(top, bending, shear, rotary)
    return top


def fe_critical_speeds(rotor: rb.Rotor, element: float, direction: str):
    """Lowest critical speeds of the FE model and their round-off bounds (relative)."""
    model = fe_model(rotor, elements_per_field=1, max_element_length=element)
    K = model.matrices(0.0)[0][0].real  # shaft and (isotropic, real) bearing stiffness
    M = model.M - model.Gp if direction == "forward" else model.M + model.Gp
    n = K.shape[0]
    wanted = min(n, 2 * COUNT + 8)
    nu, V = scipy.linalg.eigh(M, K, subset_by_index=[n - wanted, n - 1])
    order = np.argsort(-nu)
    nu, V = nu[order], V[:, order]
    keep = nu > 64 * EPS * np.abs(nu).max()
    nu, V = nu[keep][:COUNT], V[:, keep][:, :COUNT]
    absK, absM = np.abs(K), np.abs(M)
    bound = np.empty(nu.size)
    for i in range(nu.size):
        v = V[:, i]
        a = np.abs(v)
        bound[i] = 0.5 * EPS * (a @ absK @ a / (v @ K @ v) + a @ absM @ a / abs(v @ M @ v))
    return 1.0 / np.sqrt(nu), bound, model.n_dof


def fe_response(rotor: rb.Rotor, speeds: np.ndarray, element: float):
    """FE unbalance response ``W`` at the stations and its round-off bound (absolute).

    ``D u = F`` is solved by LU with two steps of iterative refinement, residuals in
    extended precision: a plain LU solve of these stiff systems (a shaft far stiffer
    than soft bearings) loses up to ~1e-5 relative, far more than the rounding of
    the matrix entries themselves justifies. The bound is the first-order effect of
    rounding every entry of D, ``eps |D^-1| |D| |u|`` (Skeel), on the station rows.
    """
    model = fe_model(rotor, elements_per_field=1, max_element_length=element)
    lay = rb.layout(rotor)
    dof = model.w_dof[model.station_node]
    held = dof >= 0
    D_all = dynamic_matrix(model, speeds, speeds)
    W = np.zeros((speeds.size, lay.n_stations), dtype=complex)
    bound = np.zeros((speeds.size, lay.n_stations))
    eye = np.zeros((model.n_dof, int(held.sum())))
    eye[dof[held], np.arange(int(held.sum()))] = 1.0
    for i, speed in enumerate(speeds):
        D = D_all[i]
        F = np.zeros(model.n_dof, dtype=complex)
        np.add.at(F, dof[held], lay.unbalance[held] * speed**2)
        factors = scipy.linalg.lu_factor(D)
        u = scipy.linalg.lu_solve(factors, F)
        re, im = D.real.astype(np.longdouble), D.imag.astype(np.longdouble)
        for _ in range(2):
            ur, ui = u.real.astype(np.longdouble), u.imag.astype(np.longdouble)
            rr = F.real - (re @ ur - im @ ui)
            ri = F.imag - (re @ ui + im @ ur)
            u = u + scipy.linalg.lu_solve(factors, rr.astype(float) + 1j * ri.astype(float))
        rows = scipy.linalg.lu_solve(factors, eye, trans=1).T  # rows of D^-1 at the stations
        W[i, held] = u[dof[held]]
        bound[i, held] = EPS * (np.abs(rows) @ (np.abs(D) @ np.abs(u)))
    return W, bound


def response_speeds(seed: int, criticals: np.ndarray) -> np.ndarray:
    """Speeds up to 1.05 x the 4th forward critical speed, none within 1 % of one."""
    rng = np.random.default_rng([seed, 1])
    top = 1.05 * criticals[3]
    speeds: list[float] = []
    while len(speeds) < RESPONSE_SPEEDS:
        s = float(rng.uniform(0.05, 1.0) * top)
        if np.all(np.abs(s - criticals) > 0.01 * criticals):
            speeds.append(s)
    return np.sort(np.array(speeds))


def write_failure(seed: int, rotor: rb.Rotor, lines: list[str]) -> str:
    FAILURES.mkdir(parents=True, exist_ok=True)
    path = FAILURES / f"seed_{seed}.toml"
    header = [f"# Random rotor seed {seed} (tests/validation/random_rotors.py) failed:"]
    header += ["#   " + line for text in lines for line in text.splitlines()]
    path.write_text("\n".join(header) + "\n\n" + rb.dump_model(rotor), encoding="utf-8")
    return str(path)


def summary(rotor: rb.Rotor) -> str:
    hollow = sum(s.inner_diameter > 0 for s in rotor.segments)
    ks = [b.k for b in rotor.bearings]
    gm = "" if rotor.shaft_gyroscopic else ", GM off"
    return (
        f"{len(rotor.segments)} segments ({hollow} hollow), {len(rotor.disks)} disks, "
        f"{len(rotor.bearings)} bearings {min(ks):.0e}-{max(ks):.0e} N/m, {rotor.beam}{gm}"
    )


def check_model(seed: int, record: Record) -> None:
    rotor = random_rotor(seed)
    undamped = rotor.without_damping()
    name = f"seed {seed}: {summary(rotor)}"
    problems: list[str] = []
    rows = []

    exact = rb.critical_speeds(undamped, count=COUNT, method="undamped")
    top = max(exact.forward[-1], exact.backward[-1])
    k_top = max_wavenumber(rotor, 1.1 * top)
    worst = None
    for direction in ("forward", "backward"):
        ours = exact.direction(direction)
        coarse, _, _ = fe_critical_speeds(undamped, COARSE / k_top, direction)
        fine, bound, n_dof = fe_critical_speeds(undamped, FINE / k_top, direction)
        error = np.abs(ours - fine) / ours
        tolerance = np.abs(coarse - fine) / ours + bound + ARITHMETIC
        below = (fine - ours) / ours < -(bound + ARITHMETIC)
        for i in range(COUNT):
            ratio = error[i] / tolerance[i]
            if worst is None or ratio > worst[0]:
                worst = (ratio, direction, i, fine[i], ours[i], tolerance[i], n_dof)
            if error[i] > tolerance[i] or below[i]:
                problems.append(
                    f"{direction} critical speed {i + 1}: ours {ours[i]!r}, FE {fine[i]!r} "
                    f"(coarse {coarse[i]!r}), error {error[i]:.3e}, tolerance "
                    f"{tolerance[i]:.3e}"
                    + (", FE below ours (not an upper bound)" if below[i] else "")
                )
    ratio, direction, i, fe_value, our_value, tol, n_dof = worst
    rows.append(
        record.add(
            "critical speeds",
            name,
            f"worst: {direction} {i + 1} ({n_dof} FE DOFs)",
            fe_value,
            our_value,
            tol,
            unit="rad/s",
            extra={"seed": seed, "ratio": ratio},
        )
    )

    speeds = response_speeds(seed, exact.forward)
    lay = rb.layout(rotor)
    ours = rb.unbalance_response(rotor, speeds, at=lay.x).W
    k_resp = max_wavenumber(rotor, 1.1 * speeds[-1])
    coarse, _ = fe_response(rotor, speeds, COARSE / k_resp)
    fine, bound = fe_response(rotor, speeds, FINE / k_resp)
    scale = np.abs(ours).max(axis=1)
    error = np.abs(ours - fine).max(axis=1) / scale
    tolerance = (np.abs(coarse - fine).max(axis=1) + bound.max(axis=1)) / scale + ARITHMETIC
    j = int(np.argmax(error / tolerance))
    rows.append(
        record.add(
            "unbalance response",
            name,
            f"worst: max |W| error along the shaft at {speeds[j]:.6g} rad/s",
            float(np.abs(fine[j]).max()),
            float(np.abs(ours[j]).max()),
            float(tolerance[j]),
            unit="m",
            error=float(error[j]),
            extra={"seed": seed, "ratio": float(error[j] / tolerance[j])},
        )
    )
    for k in np.flatnonzero(error > tolerance):
        problems.append(
            f"unbalance response at {speeds[k]!r} rad/s: error {error[k]:.3e}, tolerance "
            f"{tolerance[k]:.3e}"
        )
    if problems:
        path = write_failure(seed, rotor, problems)
        pytest.fail(f"seed {seed} ({path}):\n" + "\n".join(problems))
    record.check(rows)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_rotor_against_fe(record, seed):
    try:
        check_model(seed, record)
    except (Exception, Warning) as error:
        if not isinstance(error, pytest.fail.Exception):
            path = write_failure(seed, random_rotor(seed), [traceback.format_exc()])
            raise AssertionError(f"seed {seed}: {type(error).__name__} ({path})") from error
        raise


def test_generator_is_reproducible_and_covers_the_ranges():
    assert rb.dump_model(random_rotor(7)) == rb.dump_model(random_rotor(7))
    rotors = [random_rotor(seed) for seed in range(200)]
    segments = [len(r.segments) for r in rotors]
    bearings = [len(r.bearings) for r in rotors]
    stiffness = [b.k for r in rotors for b in r.bearings]
    assert min(segments) == 2 and max(segments) == 40
    assert min(bearings) == 2 and max(bearings) == 5
    assert 1e5 <= min(stiffness) < 1e6 and 1e9 < max(stiffness) <= 1e10
    assert any(s.inner_diameter > 0 for r in rotors for s in r.segments)
    assert any(s.inner_diameter == 0 for r in rotors for s in r.segments)
    assert all(1 <= len(r.disks) <= 5 for r in rotors)
    assert {r.beam for r in rotors} == {"timoshenko", "rayleigh", "euler-bernoulli"}


@pytest.mark.parametrize("seed", [325, 429, 529])
def test_critical_speeds_of_the_models_arpack_failed_on(seed):
    # These rotors made the sparse ARPACK path of the finite-element seeds fail (no
    # convergence, or too few eigenvalues and a count check fooled by them): dense
    # eigen-solves below 1500 unknowns, and ARPACK's answer only when complete.
    # Some of them (Rayleigh shafts) have fewer than COUNT forward critical speeds in
    # all: then both the FE model and rotorbeam (with a warning saying so) give the same
    # shorter list.
    rotor = random_rotor(seed).without_damping()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", rb.RotorbeamWarning)
        exact = rb.critical_speeds(rotor, count=COUNT, method="undamped")
    k_top = max_wavenumber(rotor, 1.1 * max(exact.forward[-1], exact.backward[-1]))
    for direction in ("forward", "backward"):
        # The FE's own round-off bound matters here: seed 325's first mode rides on a
        # soft bearing under a shaft 1e3 times stiffer, cond(K) ~ 1e15 on this mesh.
        fe, bound, _ = fe_critical_speeds(rotor, FINE / k_top, direction)
        ours = exact.direction(direction)
        assert ours.size == fe.size
        assert np.all(np.abs(ours - fe) <= (1e-4 + bound) * ours)
        if fe.size < COUNT:
            assert any(f"only {fe.size}" in str(w.message) for w in caught)
