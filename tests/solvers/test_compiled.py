"""The compiled Delta loop on what only it solves fast: long rotors, and its hand-offs.

On rotors of at most ``KERNEL_FIELDS`` fields it is checked against the numpy kernel
and the general solver in tests/solvers/test_kernel.py (both paths run every test
there). Here: rotors of 35 and 100 fields against the general assembled solver (the
banded QR sweep, a different factorisation of the same system), the doubled state of
anisotropic supports against the general doubled solver, the fields that take the power
series, the switch that turns it off, and the compiled forced solutions.

Tolerance 1e-10 on ``ln |Delta|`` and the phase: round-off of an LU of 140 to 400
unknowns amplified by the conditioning near a root (measured worst 2.3e-13 on the
35-field compressor at 2000 random points); a wrong entry, sign or pivot is O(1).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.solvers import compiled, solve
from rotorbeam.solvers.kernel import delta_kernel, kernel_applies, kernel_delta, numpy_delta

from conftest import EXAMPLES

pytest.importorskip("numba", reason="the compiled kernel needs numba (rotorbeam[fast])")

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

TOLERANCE = 1e-10


def _points(top: float, count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    omega = rng.uniform(-top, top, count) + 1j * rng.uniform(-0.05 * top, 0.05 * top, count)
    omega[: count // 4] = omega[: count // 4].real  # on the real axis too
    return omega, rng.uniform(0.0, top, count)


def _long_rotor() -> rb.Rotor:
    from run import long_rotor

    return long_rotor()


@pytest.mark.parametrize("name", ["compressor", "long"])
def test_long_rotors_match_the_banded_sweep(name, monkeypatch):
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    if name == "compressor":
        rotor = rb.load_model(EXAMPLES / "compressor_6stage.toml")
    else:
        rotor = _long_rotor()
    lay = rb.layout(rotor)
    assert lay.n_fields > 10 and kernel_applies(lay)
    omega, spin = _points(20000.0, 60, seed=1)
    log_abs, phase, log_scale = kernel_delta(delta_kernel(lay), omega, spin)
    general = solve(lay, omega, spin, coefficients=False)
    assert np.max(np.abs(log_abs - general.log_abs_delta)) < TOLERANCE
    assert np.max(np.abs(phase - general.delta_phase)) < TOLERANCE
    assert np.max(np.abs(log_scale - general.log_delta_scale)) < TOLERANCE


@pytest.mark.parametrize("name", ["anisotropic", "journal bearings"])
def test_doubled_state_matches_the_general_solver(name, monkeypatch):
    # Anisotropic, cross-coupled supports (the doubled state, 8 unknowns a field): the
    # bench's anisotropic paper rotor (6 fields) and the journal-bearing compressor
    # (35 fields, coefficients tabulated in speed), against the general doubled solver,
    # static and low-frequency points (power series) included.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    if name == "anisotropic":
        from run import anisotropic_models

        rotor = anisotropic_models()["c2000_anisotropic"]
        omega, spin = _points(8000.0, 60, seed=2)
    else:
        rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
        omega, spin = _points(1400.0, 60, seed=2)
        spin = 210.0 + 0.9 * spin  # inside the bearings' tables (209 to 1466 rad/s)
    omega[:4] = [0.0, 1e-3, 0.5, 2.0]
    lay = rb.layout(rotor)
    assert not lay.isotropic and kernel_applies(lay)
    log_abs, phase, log_scale = kernel_delta(delta_kernel(lay), omega, spin)
    general = solve(lay, omega, spin, coefficients=False)
    assert np.max(np.abs(log_abs - general.log_abs_delta)) < TOLERANCE
    assert np.max(np.abs(phase - general.delta_phase)) < TOLERANCE
    assert np.max(np.abs(log_scale - general.log_delta_scale)) < TOLERANCE


def test_series_fields_match_the_numpy_path(monkeypatch):
    # The static limit and the lowest frequencies take the power series in both paths.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    lay = rb.layout(rb.load_model(EXAMPLES / "kandouci2024.toml"))
    kernel = delta_kernel(lay)
    omega = np.array([0.0, 1e-3, 0.5 + 0.1j, 2.0, 500.0, 3000.0 + 20j], dtype=complex)
    spin = np.array([0.0, 5.0, 1.0, 0.0, 500.0, 1000.0])
    fused = kernel_delta(kernel, omega, spin)
    reference = numpy_delta(kernel, omega, spin)
    for got, want in zip(fused, reference, strict=True):
        assert np.all(np.isfinite(got))
        assert np.max(np.abs(got - want)) < 1e-11


def test_the_switch_turns_it_off(monkeypatch):
    lay = rb.layout(rb.load_model(EXAMPLES / "compressor_6stage.toml"))
    monkeypatch.setenv("ROTORBEAM_COMPILED", "0")
    assert not compiled.available()
    # Without it a long rotor takes the general solver (the numpy kernel stops at 10 fields).
    assert not kernel_applies(lay)
    with pytest.raises(rb.RotorbeamError, match="at most 10 fields"):
        kernel_delta(delta_kernel(lay), np.array([100.0 + 0j]), np.array([100.0]))
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    assert compiled.available() and kernel_applies(lay)


def test_the_packed_constants_follow_a_replaced_kernel(monkeypatch):
    # The kernel packs its constants and support terms for the compiled loop once;
    # a kernel made from it with other supports (dataclasses.replace, as the damping
    # homotopy does) must pack those, not keep the old ones.
    import dataclasses

    from rotorbeam.supports import SupportTerms

    pytest.importorskip("numba")
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    kernel = delta_kernel(rb.layout(rb.load_model(EXAMPLES / "kandouci2024.toml")))
    assert kernel.packed and kernel.packed_supports is not None
    names = ("kd", "kc", "cd", "cc", "md", "mc")
    halved = SupportTerms(**{n: 0.5 * getattr(kernel.supports, n) for n in names})
    replaced = dataclasses.replace(kernel, supports=halved)
    omega, spin = _points(3000.0, 16, seed=5)
    given = kernel_delta(kernel, omega, spin, supports=halved)  # packed per call
    for got, want in zip(kernel_delta(replaced, omega, spin), given, strict=True):
        assert np.array_equal(got, want)
    assert not np.array_equal(kernel_delta(kernel, omega, spin)[0], given[0])


def test_critical_speeds_are_the_same_on_both_paths(monkeypatch):
    # End to end: the searches built on Delta find the same roots through either path.
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    found = {}
    for value in ("1", "0"):
        monkeypatch.setenv("ROTORBEAM_COMPILED", value)
        result = rb.critical_speeds(rotor, count=4)
        found[value] = np.concatenate([result.forward, result.backward])
    # Roots converged to the searches' own tolerance (1e-12 relative) from Delta values
    # that differ by round-off.
    assert np.allclose(found["1"], found["0"], rtol=1e-10, atol=0.0)


def _blocks(lay, speeds):
    """The forced system's blocks as the assembled solver builds them."""
    from rotorbeam.field import field_solution
    from rotorbeam.solvers.assembled import _blocks, _rhs_vector
    from rotorbeam.station import END_ROWS, dimensionless_force, station_rule

    basis = field_solution(lay, speeds, speeds, kind="bounded")
    rule = station_rule(lay, speeds, speeds, basis.length_scale)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    rhs = rule.rhs(dimensionless_force(lay, force, basis.length_scale), speeds.size)
    return (*_blocks(rule, basis.start, basis.end), _rhs_vector(rhs, END_ROWS[4]))


def _dense(left, across, into, right):
    """The same systems as dense matrices (N, 4n, 4n)."""
    n_points, n = left.shape[0], across.shape[1] + 1
    size = 4 * n
    matrix = np.zeros((n_points, size, size), dtype=complex)
    matrix[:, 0:2, 0:4] = left
    for j in range(1, n):
        rows = slice(2 + 4 * (j - 1), 2 + 4 * j)
        matrix[:, rows, 4 * (j - 1) : 4 * j] = across[:, j - 1]
        matrix[:, rows, 4 * j : 4 * (j + 1)] = into[:, j - 1]
    matrix[:, size - 2 :, size - 4 :] = right
    return matrix


def test_forced_banded_solve_against_dense_algebra(monkeypatch):
    # The compressor (35 fields, 140 unknowns): the solution against numpy's dense solve
    # of the same matrices, and the condition estimate against the exact 1-norm
    # condition number. Hager's estimate is a lower bound by construction (each value
    # is ||A^-1 v||_1 for a unit vector v), and within a factor of 3 in practice
    # (Higham 1988): both are checked at every point.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    lay = rb.layout(rb.load_model(EXAMPLES / "compressor_6stage.toml"))
    speeds = np.linspace(100.0, 3000.0, 12)
    left, across, into, right, vector = _blocks(lay, speeds)
    coefficients, condition = compiled.compiled_forced(left, across, into, right, vector)
    matrix = _dense(left, across, into, right)
    exact = np.linalg.solve(matrix, vector[..., None])[..., 0]
    # Round-off of two pivoted LU factorisations of a system of condition up to ~1e5.
    assert np.max(np.abs(coefficients - exact)) < 1e-10 * np.max(np.abs(exact))
    true = np.linalg.cond(matrix, 1)
    assert np.all(condition <= true * (1 + 1e-9))
    assert np.all(condition >= true / 3)


def test_forced_banded_solve_reports_an_exactly_singular_system(monkeypatch):
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    lay = rb.layout(rb.load_model(EXAMPLES / "compressor_6stage.toml"))
    left, across, into, right, vector = _blocks(lay, np.array([500.0, 900.0]))
    left = left.copy()
    left[0] = 0.0  # the first point's end rows vanish: no pivot in its first column
    coefficients, condition = compiled.compiled_forced(left, across, into, right, vector)
    assert np.isinf(condition[0]) and np.all(np.isnan(coefficients[0]))
    assert np.isfinite(condition[1]) and np.all(np.isfinite(coefficients[1]))


def test_long_rotor_response_is_the_same_on_both_paths(monkeypatch):
    # The 102-field bench rotor's unbalance response: compiled banded LU against the
    # QR sweep, to round-off of systems of condition up to ~1e6 (measured 1e-12).
    rotor = _long_rotor()
    speeds = np.linspace(50.0, 3000.0, 40)
    found = {}
    for value in ("1", "0"):
        monkeypatch.setenv("ROTORBEAM_COMPILED", value)
        found[value] = rb.unbalance_response(rotor, speeds, at=[d.x for d in rotor.disks])
    a, b = found["1"].amplitude, found["0"].amplitude
    assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(b))


def test_compiles_in_memory_where_nothing_can_be_cached():
    # A read-only installation with no writable cache folder: numba refuses cache=True
    # at decoration ("no locator available"); the kernel is then compiled in memory.
    calls = []

    class Numba:
        @staticmethod
        def njit(cache, **options):
            calls.append((cache, options["nogil"]))
            if cache:
                raise RuntimeError("cannot cache function 'f': no locator available for file")
            return lambda function: ("compiled", function)

    def function():
        return None

    assert compiled._jit(Numba, function) == ("compiled", function)
    assert calls == [(True, True), (False, True)]


# ------------------------------------------------- the compiled unbalance response


def _response_rotors() -> dict[str, tuple[rb.Rotor, np.ndarray]]:
    """Rotors and speeds (rad/s): the paper's (damped), the same undamped at 1e-4 from
    its first critical speed, the 35-field compressor, the doubled state of the bench's
    anisotropic rotor and of the journal-bearing compressor (tabulated bearings). Each
    but the last with zero spin and the lowest speeds (power-series fields: the interior
    positions then take the series at ``xi``)."""
    from run import anisotropic_models

    paper = rb.load_model(EXAMPLES / "kandouci2024.toml")
    undamped = paper.without_damping()
    critical = float(rb.critical_speeds(undamped, count=1).forward[0])
    low = np.array([0.0, 1e-3, 0.5, 2.0])
    return {
        "paper": (paper, np.concatenate([low, [critical], np.linspace(10.0, 5000.0, 23)])),
        "undamped, next to its first critical speed": (
            undamped,
            np.concatenate([low, critical * (1.0 + np.array([-1e-4, 1e-4])), [800.0]]),
        ),
        "compressor": (
            rb.load_model(EXAMPLES / "compressor_6stage.toml"),
            np.concatenate([low, np.linspace(50.0, 3000.0, 9)]),
        ),
        "anisotropic": (
            anisotropic_models()["c2000_anisotropic"],
            np.concatenate([low, np.linspace(50.0, 6000.0, 11)]),
        ),
        # Tabulated cross-coupled bearings (support terms per speed), 35 fields doubled.
        "journal bearings": (
            rb.load_model(EXAMPLES / "journal_bearing_compressor.toml"),
            np.linspace(210.0, 1460.0, 7),
        ),
    }


def _response_on_both_paths(monkeypatch, rotor, speeds, at):
    found = {}
    for value in ("1", "0"):
        monkeypatch.setenv("ROTORBEAM_COMPILED", value)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rb.RotorbeamWarning)  # the undamped rotor's
            found[value] = rb.unbalance_response(rotor, speeds, at=at)
    return found["1"], found["0"]


RESPONSE_ROTORS = [
    "paper",
    "undamped, next to its first critical speed",
    "compressor",
    "anisotropic",
    "journal bearings",
]


@pytest.mark.parametrize("name", RESPONSE_ROTORS)
def test_compiled_response_equals_the_numpy_path(name, monkeypatch):
    # The compiled loop (basis, station rows, banded LU, states at the positions) against
    # the numpy path (field_solution, station_rule, the QR sweep or, past 10 fields, the
    # same banded LU from numpy-built blocks, and basis_states): every state, forward and
    # backward components, at the stations, the disks and points inside the fields.
    # Tolerance 1e-10 relative to the largest value of the quantity at that speed: two
    # factorisations of systems of condition up to ~1e6 (the undamped rotor at 1e-4
    # from its critical speed: 6e5) differ by eps * cond ~ 1e-10 at worst (measured
    # 1.5e-12 on the paper's rotor, 2.7e-11 on the undamped one); a wrong entry, sign
    # or position is O(1).
    rotor, speeds = _response_rotors()[name]
    lay = rb.layout(rotor)
    inside = lay.x[:-1] + np.array([0.013, 0.5, 0.97])[:, None] * lay.length
    at = np.concatenate([lay.x, [d.x for d in rotor.disks], inside.ravel()])
    fast, reference = _response_on_both_paths(monkeypatch, rotor, speeds, at)
    for quantity in ("W", "Psi", "Q", "M", "W_backward", "Psi_backward", "Q_backward"):
        got, want = getattr(fast, quantity), getattr(reference, quantity)
        scale = np.abs(want).max(axis=1, keepdims=True)
        assert np.all(np.abs(got - want) <= 1e-10 * scale), quantity
    if speeds[0] == 0.0:
        assert np.all(fast.W[0] == 0.0)  # no spin, no unbalance force
    if not rb.layout(rotor).isotropic:
        assert np.abs(fast.W_backward).max() > 1e-3 * np.abs(fast.W).max()


def test_compiled_shaft_response_equals_the_numpy_path(monkeypatch):
    # Along the whole shaft, both sides of every station (the shear force and moment
    # jump there), at a speed between the first two critical speeds; tolerance as above.
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    found = {}
    for value in ("1", "0"):
        monkeypatch.setenv("ROTORBEAM_COMPILED", value)
        found[value] = rb.shaft_response(rotor, 700.0, resolution=120)
    assert np.array_equal(found["1"].x, found["0"].x)
    for quantity in ("W", "Psi", "Q", "M"):
        got, want = getattr(found["1"], quantity), getattr(found["0"], quantity)
        assert np.abs(got - want).max() <= 1e-10 * np.abs(want).max(), quantity


def _assembled_system(lay, speeds):
    """The forced systems as the numpy path builds them (N, m, m) and the right-hand
    sides (N, m): isotropic or doubled."""
    from rotorbeam.solvers.assembled import _blocks, _rhs_vector, system_parts
    from rotorbeam.station import END_ROWS, dimensionless_force

    basis, _, rule, blocks = system_parts(lay, speeds, speeds, doubled=not lay.isotropic)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    rhs = rule.rhs(dimensionless_force(lay, force, basis.length_scale), speeds.size)
    left, across, into, right = _blocks(rule, blocks.start, blocks.end)
    w = left.shape[-1]
    h, n = w // 2, lay.n_fields
    size = w * n
    matrix = np.zeros((speeds.size, size, size), dtype=complex)
    matrix[:, :h, :w] = left
    for j in range(1, n):
        rows = slice(h + w * (j - 1), h + w * j)
        matrix[:, rows, w * (j - 1) : w * j] = across[:, j - 1]
        matrix[:, rows, w * j : w * (j + 1)] = into[:, j - 1]
    matrix[:, size - h :, size - w :] = right
    return matrix, _rhs_vector(rhs, END_ROWS[w])


@pytest.mark.parametrize("name", ["paper", "anisotropic"])
def test_compiled_response_condition_against_dense_algebra(name, monkeypatch):
    # The condition number the compiled response reports is the whole system's 1-norm
    # one (Hager-Higham's estimate): against numpy's exact np.linalg.cond(A, 1) of the
    # dense system the numpy path builds (unit basis columns, the same rows). A lower
    # bound (each estimate is ||A^-1 v||_1 for a unit v; 1e-8 allows the two builds'
    # rounding, amplified by a condition up to ~1e6) and within a factor of 3
    # (Higham 1988), at every point: zero spin, the static limit, near and between
    # the critical speeds.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    rotor, speeds = _response_rotors()[name]
    lay = rb.layout(rotor)
    fields, xi = np.zeros(1, dtype=int), np.zeros(1)
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    _, _, condition = compiled.compiled_response(
        delta_kernel(lay), speeds.astype(complex), speeds, force, fields, xi
    )
    matrix, _ = _assembled_system(lay, speeds)
    true = np.linalg.cond(matrix, 1)
    assert np.all(condition <= true * (1 + 1e-8))
    assert np.all(condition >= true / 3)


def test_compiled_response_solves_the_dense_system(monkeypatch):
    # The states against numpy's dense solve of the numpy path's matrices (not the QR
    # sweep), evaluated by field.basis_states inside every field. Tolerance 1e-10
    # relative, as above.
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    from rotorbeam.analysis.response import locate
    from rotorbeam.field import basis_states, field_solution, state_scale

    rotor, speeds = _response_rotors()["paper"]
    lay = rb.layout(rotor)
    matrix, rhs = _assembled_system(lay, speeds)
    coefficients = np.linalg.solve(matrix, rhs[..., None])[..., 0].reshape(speeds.size, -1, 4)
    x = lay.x[:-1] + 0.37 * lay.length
    fields, xi = locate(lay, x, np.zeros(x.size, dtype=int))
    basis = field_solution(lay, speeds, speeds, kind="bounded")
    X = basis_states(basis, xi, fields)
    want = np.einsum("npij,npj->npi", X, coefficients[:, fields])
    want = want * state_scale(lay, basis.length_scale)[:, None, :]
    force = lay.unbalance[None, :] * speeds[:, None] ** 2
    got, _, _ = compiled.compiled_response(
        delta_kernel(lay), speeds.astype(complex), speeds, force, fields, xi
    )
    scale = np.abs(want).max(axis=1, keepdims=True)
    assert np.all(np.abs(got - want) <= 1e-10 * scale)


def test_a_singular_point_is_an_error_not_a_nan(monkeypatch):
    # Where the banded LU meets a zero pivot the loop leaves NaN states and an infinite
    # condition number; the response refuses them, naming the speed, instead of
    # returning NaN (exactly singular systems do not arise from real speeds: the loop's
    # answer is imitated here).
    monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")

    def singular_at_the_second(kernel, omega, spin, force, fields, xi):
        states = np.zeros((omega.size, fields.size, 4), dtype=complex)
        states[1] = np.nan
        return states, np.zeros_like(states), np.array([1e3, np.inf, 1e3])

    monkeypatch.setattr(compiled, "compiled_response", singular_at_the_second)
    with pytest.raises(rb.RotorbeamError, match="singular to working precision at 1 speed"):
        rb.unbalance_response(rotor, [100.0, 437.5, 900.0], at=[0.1])


def test_the_determinant_of_pivots_far_beyond_the_floating_range():
    # The pivots' product is rescaled only when it leaves 1e+-100: a band matrix of 12
    # pivots of 1e60 e^(j k) (det 1e720 e^(66 j), far beyond a double) and one row swap
    # (det -1e60 e^(j 5) 1e60 for the swapped pair), against the closed form to 1e-12
    # (round-off of 12 products; a pivot left out is 138 in the log).
    m, w, b = 12, 4, 5
    band = np.zeros((m, 3 * b + 1), dtype=complex)
    for k in range(m):
        band[k, b] = 1e60 * np.exp(1j * k)
    log_det, sign = compiled._determinant(band.copy(), np.zeros(m, dtype=np.int64), m, b, w)
    assert log_det == pytest.approx(m * np.log(1e60), rel=1e-12)
    assert abs(sign - np.exp(1j * 66.0)) < 1e-12
    # Rows 4 and 5 as [[1e-70, 1e60 e^(5j)], [1e60, 0]]: the LU swaps them.
    band[4, b], band[4, b + 1] = 1e-70, 1e60 * np.exp(5j)
    band[5, b - 1], band[5, b] = 1e60, 0.0
    log_det, sign = compiled._determinant(band.copy(), np.zeros(m, dtype=np.int64), m, b, w)
    expected = -np.exp(1j * (66.0 - 4.0))  # e^(4j) e^(5j) replaced by -e^(5j)
    assert log_det == pytest.approx(m * np.log(1e60), rel=1e-12)
    assert abs(sign - expected) < 1e-12
