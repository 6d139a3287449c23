"""Frequency response functions (rotorbeam.analysis.frf) against closed forms and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.frf import frequencies_from_text, frf

from conftest import EXAMPLES, compiled_or_numpy
from rotors import stepped_rotor


@pytest.fixture(autouse=True, params=["compiled", "numpy"])
def solver_path(request, monkeypatch):
    """Every test on both paths of the harmonic solve: the compiled banded LU (numba)
    and the dense numpy one."""
    return compiled_or_numpy(request, monkeypatch)


E, RHO, D, L = 2.1e11, 7800.0, 0.05, 1.2
AREA, INERTIA = math.pi * D**2 / 4, math.pi * D**4 / 64
STEEL = rb.Material(E=E, G=E / 2.6, rho=RHO)


def pinned_shaft() -> rb.Rotor:
    """A non-rotating, non-gyroscopic Euler-Bernoulli shaft pinned at both ends (two
    segments, so that a segment end lies inside the span)."""
    return rb.Rotor(
        segments=[rb.Segment(0.5, D, STEEL), rb.Segment(0.7, D, STEEL)],
        bearings=[rb.Bearing(0.0, k=math.inf), rb.Bearing(L, k=math.inf)],
        beam="euler-bernoulli",
        shaft_gyroscopic=False,
    )


def static_green(x: float, a: float, dx: int = 0, da: int = 0) -> float:
    """Deflection at ``x`` of a simply supported beam under a unit force at ``a``: the
    textbook ``b x (L^2 - b^2 - x^2) / (6 E I L)`` for ``x <= a``, ``b = L - a``, and its
    derivatives in ``x`` (``dx = 1``: slope) and in ``a`` (``da = 1``: a unit moment);
    ``x > a`` by the mirror ``x -> L - x``, ``a -> L - a``."""
    sign = 1.0
    if x > a:
        x, a, sign = L - x, L - a, (-1.0) ** (dx + da)
    b = L - a
    value = {
        (0, 0): b * x * (L**2 - b**2 - x**2),
        (1, 0): b * (L**2 - b**2 - 3 * x**2),
        (0, 1): -x * (L**2 - 3 * b**2 - x**2),
        (1, 1): -(L**2 - 3 * b**2 - 3 * x**2),
    }[dx, da]
    return sign * value / (6 * E * INERTIA * L)


def green(x: float, a: float, omega: float, dx: int = 0, da: int = 0) -> float:
    """Receptance of the pinned-pinned Euler-Bernoulli beam: the static Green's function
    plus the modal series of its dynamic remainder, ``sum 2 phi_n(x) phi_n(a) omega^2 /
    (rho A L omega_n^2 (omega_n^2 - omega^2))``, whose terms fall as ``n^-8`` (n^-6 for a
    derivative): 2000 terms leave < 1e-17 of it. ``dx``, ``da``: derivatives in x, a
    (slope output, moment input)."""
    n = np.arange(1, 2001)
    k = n * np.pi / L
    wn2 = E * INERTIA * k**4 / (RHO * AREA)
    shape_x = (k**dx) * (np.sin(k * x) if dx == 0 else np.cos(k * x))
    shape_a = (k**da) * (np.sin(k * a) if da == 0 else np.cos(k * a))
    terms = 2 / (RHO * AREA * L) * shape_x * shape_a * omega**2 / (wn2 * (wn2 - omega**2))
    return static_green(x, a, dx, da) + np.sum(terms)


def pinned_frequencies() -> np.ndarray:
    """The first four natural frequencies ``(n pi / L)^2 sqrt(E I / (rho A))``, rad/s."""
    return np.sqrt(E * INERTIA / (RHO * AREA)) * (np.arange(1, 5) * np.pi / L) ** 2


def test_pinned_shaft_receptance_is_the_closed_form():
    wn = pinned_frequencies()
    # Between the resonances, and the static limit omega = 0.
    omega = np.concatenate([[0.0, 0.5 * wn[0]], 0.5 * (wn[:-1] + wn[1:]), [0.93 * wn[3]]])
    a, b = 0.3, 0.9  # a is inside the first segment: not a station of the model
    result = frf(
        pinned_shaft(),
        speed=0.0,
        inputs=[(a, "y"), (a, "z"), (a, "y", "moment")],
        outputs=[b, (b, "slope"), a],
        frequencies=omega,
    )
    H = result.receptance  # (F, output, direction, input)
    for f, w in enumerate(omega):
        # Exact on both sides: 1e-9 is round-off of the solve (condition ~1e4-1e6)
        # with room; the closed form's series is summed to 1e-17.
        cases = [
            (H[f, 0, 0, 0], green(b, a, w)),  # displacement / force
            (H[f, 0, 1, 1], green(b, a, w)),  # the same in z
            (H[f, 1, 0, 0], green(b, a, w, dx=1)),  # slope / force
            (H[f, 0, 0, 2], green(b, a, w, da=1)),  # displacement / moment
            (H[f, 1, 0, 2], green(b, a, w, dx=1, da=1)),  # slope / moment
            (H[f, 2, 0, 0], green(a, a, w)),  # driving point
        ]
        for value, expected in cases:
            # The static part's finite differences carry ~1e-12 of the largest term.
            assert value == pytest.approx(expected, rel=1e-9)
    # Cross terms: no y-z coupling on a non-rotating isotropic shaft (exact zeros).
    assert np.all(H[:, :, 1, 0] == 0) and np.all(H[:, :, 0, 1] == 0)
    assert np.all(H[:, :, 1, 2] == 0)
    np.testing.assert_allclose(result.mobility, 1j * omega[:, None, None, None] * H)
    np.testing.assert_allclose(result.accelerance, -(omega[:, None, None, None] ** 2) * H)


# Inside a field (0.1), at a disk (0.35, a station), at the free overhung end (1.0).
POINTS_IN = [
    (0.1, "y"),
    (0.1, "z"),
    (0.1, "y", "moment"),
    (0.1, "z", "moment"),
    (0.35, "y"),
    (0.35, "z"),
    (1.0, "y"),
    (1.0, "z"),
    (1.0, "y", "moment"),
    (1.0, "z", "moment"),
]
POINTS_OUT = [0.1, (0.1, "slope"), 0.35, 1.0, (1.0, "slope")]


@pytest.mark.parametrize("anisotropic", [True, False])
def test_reciprocity_at_zero_spin(anisotropic):
    omega = np.linspace(0.0, 3000.0, 7)
    H = frf(
        stepped_rotor(anisotropic=anisotropic),
        speed=0.0,
        inputs=POINTS_IN,
        outputs=POINTS_OUT,
        frequencies=omega,
    ).matrix
    # H is 10 x 10: the outputs' rows are the inputs' work-conjugates in the same order.
    # Maxwell-Betti with symmetric support matrices: H = H^T to round-off (1e-10 of the
    # largest entry: the solve's error, condition ~1e6).
    scale = np.abs(H).max(axis=(1, 2), keepdims=True)
    np.testing.assert_allclose(H / scale, np.swapaxes(H, 1, 2) / scale, atol=1e-10)


def test_reciprocity_with_spin_reverses_the_spin():
    rotor = stepped_rotor()
    omega = np.linspace(50.0, 3000.0, 7)
    plus = frf(rotor, speed=900.0, inputs=POINTS_IN, outputs=POINTS_OUT, frequencies=omega).matrix
    minus = frf(rotor, speed=-900.0, inputs=POINTS_IN, outputs=POINTS_OUT, frequencies=omega).matrix
    scale = np.abs(plus).max(axis=(1, 2), keepdims=True)
    # H_ab(Omega) = H_ba(-Omega)^T (gyroscopic forces are skew): to round-off.
    np.testing.assert_allclose(plus / scale, np.swapaxes(minus, 1, 2) / scale, atol=1e-10)
    # And the spin matters: the gyroscopic coupling is far above round-off.
    assert np.abs(plus - np.swapaxes(plus, 1, 2)).max() / np.abs(plus).max() > 1e-3


@pytest.mark.parametrize("kind", ["anisotropic", "isotropic", "circulatory"])
def test_unbalance_response_is_the_sum_over_disks_of_the_frf(kind):
    rotor = stepped_rotor(anisotropic=kind != "isotropic", circulatory=kind == "circulatory")
    outputs = [0.1, 0.5, 0.85]
    for speed in (300.0, 1234.5, 2600.0):
        inputs = [(d.x, direction) for d in rotor.disks for direction in ("y", "z")]
        H = frf(rotor, speed=speed, inputs=inputs, outputs=outputs, frequencies=[speed]).receptance[
            0
        ]
        # The unbalance force m e Omega^2 exp(j phase) rotates forward: a y force of
        # phasor F and a z force of phasor -j F.
        y = np.zeros(len(outputs), dtype=complex)
        z = np.zeros(len(outputs), dtype=complex)
        for i, disk in enumerate(rotor.disks):
            force = disk.unbalance * speed**2
            y += H[:, 0, 2 * i] * force + H[:, 0, 2 * i + 1] * (-1j * force)
            z += H[:, 1, 2 * i] * force + H[:, 1, 2 * i + 1] * (-1j * force)
        response = rb.unbalance_response(rotor, [speed], at=outputs)
        scale = np.abs(response.y).max()
        # Two solves of the same exact equations: round-off (1e-8 of the amplitude).
        np.testing.assert_allclose(y, response.y[0], rtol=0, atol=1e-8 * scale)
        np.testing.assert_allclose(z, response.z[0], rtol=0, atol=1e-8 * scale)


def half_power(frequency: np.ndarray, magnitude: np.ndarray) -> tuple[float, float]:
    """Peak frequency (parabola through the top three points) and half-power width
    (linear interpolation of |H|^2 at half its peak)."""
    i = int(np.argmax(magnitude))
    y0, y1, y2 = magnitude[i - 1 : i + 2]
    step = frequency[1] - frequency[0]
    peak = frequency[i] + 0.5 * step * (y0 - y2) / (y0 - 2 * y1 + y2)
    power = magnitude**2
    half = 0.5 * power.max()
    lo = i - np.argmax(power[i::-1] < half)
    hi = i + np.argmax(power[i:] < half)
    left = np.interp(half, [power[lo], power[lo + 1]], [frequency[lo], frequency[lo + 1]])
    right = np.interp(half, [power[hi], power[hi - 1]], [frequency[hi], frequency[hi - 1]])
    return peak, right - left


@pytest.mark.parametrize("speed", [0.0, 1500.0])
def test_peaks_at_the_damped_whirl_frequencies_with_half_power_widths_of_the_log_decs(speed):
    rotor = stepped_rotor(c=150.0, anisotropic=False)
    whirl = rb.whirl_frequencies(rotor, speed, count=2)
    for root in whirl.forward.eigenvalue[:2]:
        wd, sigma = root.real, root.imag
        omega = np.linspace(wd - 8 * sigma, wd + 8 * sigma, 4001)
        # A forward rotating unit force (y phasor 1, z phasor -j) drives the forward
        # modes alone on isotropic supports: H_f = H_yy - j H_yz.
        result = frf(
            rotor, speed=speed, inputs=[(0.35, "y"), (0.35, "z")], outputs=[0.35], frequencies=omega
        )
        forward = result.y[:, 0, 0] - 1j * result.y[:, 0, 1]
        peak, width = half_power(omega, np.abs(forward))
        log_dec = 2 * np.pi * sigma / wd
        # One pole R / (omega_root - omega) gives |H| peaking at Re(omega_root) with
        # half-power width 2 Im(omega_root) = Re(omega_root) * log dec / pi, whatever
        # the phase of R. The other poles add a slowly varying background that moves
        # the peak by a fraction of sigma and the width by about zeta (~3e-3 here,
        # measured 0.02 sigma and 5e-4): 0.05 sigma and 1 %; the grid step is sigma / 250.
        assert abs(peak - wd) < 0.05 * sigma
        assert width == pytest.approx(wd * log_dec / np.pi, rel=0.01)


def test_anisotropic_supports_at_zero_spin_split_into_two_isotropic_planes():
    # kyz = kzy = 0 and no spin: the y plane is the rotor on k = kyy, c = cyy, the z plane
    # the rotor on kzz, czz (METHOD.md section 8's check), solved by the 4-unknown path;
    # the anisotropic rotor by the coupled 8-unknown one. Round-off: 1e-10.
    steel = rb.Material.from_constants(E=2.1e11, nu=0.3, rho=7850.0)
    segments = [rb.Segment(0.4, 0.05, steel), rb.Segment(0.6, 0.04, steel)]
    disks = [rb.Disk(0.5, 6.0, 0.02, 0.04)]
    specs = [(0.0, 1e7, 3e7, 200.0, 500.0), (1.0, 2e7, 0.5e7, 300.0, 100.0)]
    aniso = rb.Rotor(
        segments=segments,
        disks=disks,
        bearings=[rb.Bearing(x, kyy=a, kzz=b, cyy=c, czz=d) for x, a, b, c, d in specs],
    )
    plane_y = rb.Rotor(
        segments=segments,
        disks=disks,
        bearings=[rb.Bearing(x, k=a, c=c) for x, a, _, c, _ in specs],
    )
    plane_z = rb.Rotor(
        segments=segments,
        disks=disks,
        bearings=[rb.Bearing(x, k=b, c=d) for x, _, b, _, d in specs],
    )
    omega = np.linspace(0.0, 4000.0, 41)
    options = dict(inputs=[(0.3, "y"), (0.3, "z")], outputs=[0.3, 0.8], frequencies=omega)
    H = frf(aniso, **options).receptance
    Hy = frf(plane_y, **options).receptance
    Hz = frf(plane_z, **options).receptance
    scale = np.abs(H).max()
    np.testing.assert_allclose(H[:, :, 0, 0], Hy[:, :, 0, 0], rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(H[:, :, 1, 1], Hz[:, :, 1, 1], rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(H[:, :, 1, 0], 0, atol=1e-10 * scale)
    np.testing.assert_allclose(H[:, :, 0, 1], 0, atol=1e-10 * scale)


def test_a_load_on_a_rigid_support_moves_nothing():
    # The pinned support takes the whole force: every response is zero.
    result = frf(pinned_shaft(), inputs=0.0, outputs=[0.3, 0.9], frequencies=[0.0, 300.0])
    assert np.all(result.receptance == 0)
    # A moment there turns the shaft (a pin holds no moment): statically, the Green's
    # function's derivative in a at a = 0 (static_green; exact, round-off of the solve).
    turned = frf(pinned_shaft(), inputs=(0.0, "y", "moment"), outputs=0.3, frequencies=[0.0])
    assert turned.y[0, 0, 0] == pytest.approx(static_green(0.3, 0.0, da=1), rel=1e-9)


@pytest.mark.parametrize("isotropic", [False, True])
def test_tabulated_support_is_read_at_the_spin(isotropic):
    steel = rb.Material.from_constants(E=2.1e11, nu=0.3, rho=7850.0)
    segments = [rb.Segment(1.0, 0.05, steel)]
    kzz, czz = ([1e7, 3e7], [100.0, 300.0]) if isotropic else ([2e7, 5e7], [200.0, 100.0])
    table = rb.Bearing(
        0.0, kyy=[1e7, 3e7], kzz=kzz, cyy=[100.0, 300.0], czz=czz, speeds=[0.0, 1000.0]
    )
    fixed = rb.Bearing(0.0, kyy=3e7, kzz=kzz[1], cyy=300.0, czz=czz[1])
    other = rb.Bearing(1.0, k=2e7, c=100.0)
    omega = np.linspace(10.0, 4000.0, 9)
    options = dict(speed=1000.0, inputs=[0.0, 0.7], outputs=[0.2, 1.0], frequencies=omega)
    tabulated = frf(rb.Rotor(segments=segments, bearings=[table, other]), **options)
    constant = frf(rb.Rotor(segments=segments, bearings=[fixed, other]), **options)
    # At a row of the table the coefficients are that row exactly: the same FRF.
    np.testing.assert_allclose(tabulated.receptance, constant.receptance, rtol=1e-12)


def test_frf_of_the_paper_rotor_as_data():
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    result = frf(
        rotor, speed=500.0, inputs=0.6, outputs=[0.1, 1.0], frequencies=np.linspace(0, 3000, 31)
    )
    assert result.receptance.shape == (31, 2, 2, 2)
    frame = result.to_dataframe()
    assert len(frame) == 31 * 2 * 2 * 2
    assert frame.attrs["units"]["receptance"] == "m/N"
    dataset = result.to_xarray()
    assert dict(dataset.sizes) == {"frequency": 31, "output": 2, "direction": 2, "input": 2}
    np.testing.assert_array_equal(dataset["receptance"].values, result.receptance)
    assert "receptance" in repr(result)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (dict(inputs=1.5, outputs=0.5, frequencies=[10.0]), "inputs[1].x = 1.5: is off the shaft"),
        (dict(inputs=0.5, outputs=[0.2, -0.1], frequencies=[10.0]), "outputs[2].x = -0.1: is off"),
        (dict(inputs=0.5, outputs=0.5, frequencies=[]), "frequencies: give a non-empty"),
        (
            dict(inputs=0.5, outputs=0.5, frequencies=[10.0, -1.0]),
            "frequencies: excitation frequencies must be finite and >= 0",
        ),
        (dict(inputs=(0.5, "x"), outputs=0.5, frequencies=[10.0]), "inputs[1].direction = 'x'"),
        (
            dict(inputs=0.5, outputs=(0.5, "strain"), frequencies=[10.0]),
            "outputs[1].kind = 'strain'",
        ),
        (dict(inputs=[], outputs=0.5, frequencies=[10.0]), "inputs: give at least one"),
        (
            dict(inputs=0.5, outputs=0.5, frequencies=[10.0], quantity="compliance"),
            "quantity = 'compliance'",
        ),
        (dict(inputs=0.5, outputs=0.5, frequencies=[10.0], speed=float("nan")), "speed = nan"),
    ],
)
def test_bad_input_is_refused_by_name(options, message):
    rotor = pinned_shaft()
    with pytest.raises(rb.RotorbeamError) as error:
        frf(rotor, **options)
    assert message in str(error.value)


def test_one_point_as_a_list_is_one_point():
    rotor = pinned_shaft()
    a = frf(rotor, inputs=[0.3, "z"], outputs=[0.9, "slope"], frequencies=[100.0])
    b = frf(rotor, inputs=(0.3, "z"), outputs=[(0.9, "slope")], frequencies=[100.0])
    np.testing.assert_array_equal(a.receptance, b.receptance)
    assert len(a.inputs) == 1 and len(a.outputs) == 1


def test_frequencies_from_text():
    np.testing.assert_array_equal(frequencies_from_text("0:100:5"), [0, 25, 50, 75, 100])
    np.testing.assert_array_equal(frequencies_from_text("10, 20,30"), [10, 20, 30])
    with pytest.raises(rb.RotorbeamError, match="--frequencies = '1:2'"):
        frequencies_from_text("1:2")
    with pytest.raises(rb.RotorbeamError, match="--frequencies: give a non-empty"):
        frequencies_from_text("")


def test_outputs_and_inputs_are_numbered_from_1():
    result = frf(
        pinned_shaft(),
        inputs=[(0.3, "y"), (0.3, "y", "moment")],
        outputs=[0.9, (0.9, "slope")],
        frequencies=[0.0, 100.0],
    )
    assert result.unit(1, 1) == "m/N" and result.unit(2, 2) == "rad/(N m)"
    assert result.unit(1, 2) == "m/(N m)" and result.units == "SI"
    assert result.peak(1, "y", 1) in (0.0, 100.0)
    with pytest.raises(rb.RotorbeamError, match="output = 0: give a number from 1 to 2"):
        result.unit(0, 1)
    with pytest.raises(rb.RotorbeamError, match="input = 3: give a number from 1 to 2"):
        result.peak(1, "y", 3)
