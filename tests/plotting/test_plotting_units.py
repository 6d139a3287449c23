"""Static figures in the display units: the plotted arrays are the SI results converted.

Each expected array is the SI array times a factor written here by hand (60/(2 pi) per
rad/s for rpm, 1/(2 pi) for Hz, 1e6 for um, 1e3 for mm, 1/25.4e-6 for mil, 2 for
peak-to-peak), not taken from :mod:`rotorbeam.display`. The figure holds the product
of the SI array and one factor, so the only difference is the round-off of that
product and of the factor itself: rtol 1e-12.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import plotting
from rotorbeam.display import parse_units

from conftest import uniform_shaft

RTOL = 1e-12
PER_RPM = 60.0 / (2.0 * math.pi)  # rpm per rad/s
PER_HZ = 1.0 / (2.0 * math.pi)  # Hz per rad/s
PER_MIL = 1.0 / 25.4e-6  # mil per m (1 mil = 0.001 in = 25.4 um)


@pytest.fixture(scope="module")
def results():
    """A disk on a uniform shaft on anisotropic, damped supports: elliptic orbits, a
    backward component, two damped modes below 2000 rad/s."""
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-4)
    bearings = tuple(rb.Bearing(x, kyy=2e7, kzz=1e7, cyy=800.0, czz=800.0) for x in (0.0, 1.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    speeds = np.linspace(20.0, 2000.0, 60)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # planar modes: told, not tested
        return {
            "rotor": rotor,
            "forward": rb.unbalance_response(rotor, speeds, at=[0.5, 0.0]),
            "along": [rb.shaft_response(rotor, s) for s in (400.0, 900.0)],
            "campbell": rb.campbell(rotor, np.linspace(0.0, 2000.0, 5), count=2),
            "modes": rb.critical_mode_shapes(rotor, count=1),
        }


def _lines(ax, **style):
    """The lines of ``ax`` with data (not legend proxies) and the given line width."""
    return [
        line
        for line in ax.get_lines()
        if len(line.get_xdata()) > 2
        and all(getattr(line, f"get_{k}")() == v for k, v in style.items())
    ]


def test_bode_in_rpm_um_peak_to_peak(results):
    response = results["forward"]
    units = parse_units("rpm,um,pk-pk")
    peaks = [[(700.0, 3e-5)], [(700.0, 1e-6)]]
    figure = plotting.bode_figure(
        response,
        ["disk 1", "bearing 1"],
        peaks=peaks,
        critical_speeds=[650.0],
        operating_range=(300.0, 500.0),
        units=units,
    )
    ax, bx = figure.axes[:2]
    curves = _lines(ax, linewidth=plotting.STYLE["lines.linewidth"])
    assert len(curves) == 2  # the semi-major axes of both positions
    for p, line in enumerate(curves):
        np.testing.assert_allclose(line.get_xdata(), response.speed * PER_RPM, rtol=RTOL)
        np.testing.assert_allclose(line.get_ydata(), response.major[:, p] * 1e6 * 2, rtol=RTOL)
    # Anisotropic supports: the forward and backward circular components, thin lines.
    split = _lines(ax, linewidth=0.7)
    assert len(split) == 4
    np.testing.assert_allclose(
        split[0].get_ydata(), response.forward_amplitude[:, 0] * 2e6, rtol=RTOL
    )
    np.testing.assert_allclose(
        split[1].get_ydata(), response.backward_amplitude[:, 0] * 2e6, rtol=RTOL
    )
    # The phase in degrees, unwrapped along speed (every |W| here is far above round-off).
    phases = _lines(bx, linewidth=0.9)
    for p, line in enumerate(phases):
        expected = np.unwrap(response.phase[:, p]) * 180.0 / math.pi
        np.testing.assert_allclose(line.get_xdata(), response.speed * PER_RPM, rtol=RTOL)
        np.testing.assert_allclose(line.get_ydata(), expected, rtol=RTOL, atol=1e-12)
        assert np.all(np.abs(np.diff(line.get_ydata())) < 180.0)
    markers = [
        line for line in ax.get_lines() if line.get_marker() == "v" and len(line.get_xdata())
    ]
    np.testing.assert_allclose(markers[0].get_xdata(), [700.0 * PER_RPM], rtol=RTOL)
    np.testing.assert_allclose(markers[0].get_ydata(), [3e-5 * 2e6], rtol=RTOL)
    critical = [line for line in ax.get_lines() if line.get_color() == "0.55"]
    np.testing.assert_allclose(critical[0].get_xdata(), [650.0 * PER_RPM] * 2, rtol=RTOL)
    band = [p for p in ax.patches if p.get_label() == "operating range"][0]
    np.testing.assert_allclose(
        [band.get_x(), band.get_x() + band.get_width()],
        [300.0 * PER_RPM, 500.0 * PER_RPM],
        rtol=RTOL,
    )
    assert ax.get_ylabel() == "major axis [um pk-pk]"  # the whole axis: pk-pk
    assert bx.get_ylabel() == "phase of A [deg]"
    assert bx.get_xlabel() == "spin speed Ω [rpm]"
    assert not ax.child_axes  # no second rpm axis over an rpm axis


def test_bode_phase_in_radians_and_mils(results):
    response = results["forward"]
    figure = plotting.bode_figure(response, ["disk 1", "bearing 1"], units=parse_units("mil,rad"))
    ax, bx = figure.axes[:2]
    line = _lines(ax, linewidth=plotting.STYLE["lines.linewidth"])[0]
    np.testing.assert_allclose(line.get_ydata(), response.major[:, 0] * PER_MIL, rtol=RTOL)
    phase = _lines(bx, linewidth=0.9)[0]
    np.testing.assert_allclose(phase.get_ydata(), np.unwrap(response.phase[:, 0]), rtol=RTOL)
    assert ax.get_ylabel() == "semi-major axis [mil 0-pk]"
    assert bx.get_ylabel() == "phase of A [rad]"
    # rad/s stays the speed unit: the rpm axis along the top stays too.
    assert bx.get_xlabel() == "spin speed Ω [rad/s]" and ax.child_axes


def test_default_units_are_the_figures_own(results):
    # No units: today's figures (SI arrays as they are, rad/s with rpm on top, m, deg).
    response = results["forward"]
    figure = plotting.bode_figure(response, ["disk 1", "bearing 1"])
    ax, bx = figure.axes[:2]
    line = _lines(ax, linewidth=plotting.STYLE["lines.linewidth"])[0]
    np.testing.assert_array_equal(line.get_xdata(), response.speed)
    np.testing.assert_array_equal(line.get_ydata(), response.major[:, 0])
    assert ax.get_ylabel() == "semi-major axis [m]"
    assert bx.get_ylabel() == "phase of A [deg]" and bx.get_xlabel() == "spin speed Ω [rad/s]"
    assert ax.child_axes[0].get_xlabel() == "spin speed [rpm]"
    orbits = plotting.orbit_figure(results["along"], ["a", "b"], [("disk 1", 0.5)])
    assert orbits.axes[0].get_xlabel() == "w_y [µm]"
    along = plotting.shaft_response_figure(results["along"], ["a", "b"], results["rotor"])
    assert along.axes[0].get_ylabel() in ("deflection [µm]", "deflection [mm]")
    campbell = plotting.campbell_figure(results["campbell"])
    assert campbell.axes[0].get_ylabel() == "whirl frequency ω [rad/s]"


def test_campbell_and_stability_in_hz(results):
    diagram = results["campbell"]
    units = parse_units("Hz")
    figure = plotting.campbell_figure(diagram, units=units, log_dec=True)
    ax, bx = figure.axes[:2]
    branches = [line for line in ax.get_lines() if (line.get_gid() or "").startswith("branch ")]
    assert branches
    for line in branches:
        b = int(line.get_gid().split()[1])
        n = len(line.get_xdata())
        k = np.flatnonzero(np.isclose(diagram.speed * PER_HZ, line.get_xdata()[0], rtol=RTOL))[0]
        np.testing.assert_allclose(line.get_xdata(), diagram.speed[k : k + n] * PER_HZ, rtol=RTOL)
        np.testing.assert_allclose(
            line.get_ydata(), diagram.frequency[k : k + n, b] * PER_HZ, rtol=RTOL
        )
    synchronous = [line for line in ax.get_lines() if line.get_label() == "1X (synchronous)"][0]
    np.testing.assert_allclose(synchronous.get_ydata(), [0.0, 2000.0 * PER_HZ], rtol=RTOL)
    assert ax.get_ylabel() == "whirl frequency ω [Hz]"
    assert bx.get_xlabel() == "spin speed Ω [Hz]" and bx.get_ylabel() == "log decrement [-]"
    stability = plotting.stability_figure(diagram, units=units).axes[0]
    line = [x for x in stability.get_lines() if (x.get_gid() or "").startswith("branch ")][0]
    np.testing.assert_allclose(line.get_xdata()[-1], 2000.0 * PER_HZ, rtol=RTOL)
    assert stability.get_xlabel() == "spin speed Ω [Hz]"


def test_orbits_in_mils(results):
    responses = results["along"]
    figure = plotting.orbit_figure(
        responses, ["a", "b"], [("disk 1", 0.5), ("bearing 1", 0.0)], units=parse_units("mil")
    )
    turns = np.arange(plotting.ORBIT_POINTS + 1) / plotting.ORBIT_POINTS
    panels = [ax for ax in figure.axes if ax.get_lines()]
    assert len(panels) == 4
    for n, ax in enumerate(panels):
        response, x = responses[n // 2], (0.5, 0.0)[n % 2]
        p = response.index(x)
        orbit = [line for line in ax.get_lines() if line.get_gid() == "orbit"][0]
        rotation = np.exp(2j * np.pi * turns)
        np.testing.assert_allclose(
            orbit.get_xdata(), (response.y[0, p] * rotation).real * PER_MIL, rtol=RTOL, atol=0
        )
        np.testing.assert_allclose(
            orbit.get_ydata(), (response.z[0, p] * rotation).real * PER_MIL, rtol=RTOL, atol=0
        )
        assert ax.get_xlabel() == "w_y [mil]" and ax.get_ylabel() == "w_z [mil]"
        major = float(response.major[0, p]) * PER_MIL
        assert f"{major:.3g} × " in ax.get_title(loc="left")
        assert ax.get_title(loc="left").endswith(" mil")


def test_along_the_shaft_polar_and_modes_in_the_chosen_units(results):
    along = results["along"]
    figure = plotting.shaft_response_figure(
        along, ["a", "b"], results["rotor"], units=parse_units("mm,pk-pk")
    )
    ax = figure.axes[0]
    total = [line for line in ax.get_lines() if line.get_label() == "|W|"][0]
    # A deflection is a coordinate: in mm, without the peak-to-peak factor.
    np.testing.assert_allclose(total.get_ydata(), np.abs(along[0].W[0]) * 1e3, rtol=RTOL)
    assert ax.get_ylabel() == "deflection [mm]"
    response = results["forward"]
    polar = plotting.polar_figure(response, ["disk 1", "bearing 1"], units=parse_units("um,pk-pk"))
    line = polar.axes[0].get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), response.amplitude[:, 0] * 2e6, rtol=RTOL)
    np.testing.assert_array_equal(line.get_xdata(), response.phase[:, 0])  # the angle, rad
    assert "[µm pk-pk]" in polar.axes[0].get_title()
    modes = plotting.mode_shapes_figure(
        results["modes"], results["rotor"], units=parse_units("rpm")
    )
    labels = [t.get_text() for t in modes.axes[0].get_legend().get_texts()]
    mode = results["modes"][0]
    slot = "backward" if mode.direction == "backward" else "forward"  # planar: forward's
    assert f"{slot} {mode.speed * PER_RPM:.5g} rpm" in labels


def test_api684_and_bearing_figures_in_rpm():
    from rotorbeam.analysis.stability import level1_stability
    from rotorbeam.analysis.ucs import critical_speed_map
    from rotorbeam.supports import bearing_matrices

    table = dict(kyy=[1e6, 1e7, 1e8], kzz=[1e6, 1e7, 1e8], speeds=[0.0, 1000.0, 3000.0])
    rotor = uniform_shaft(
        beam="euler-bernoulli",
        shaft_gyroscopic=False,
        bearings=(rb.Bearing(0.0, **table), rb.Bearing(1.0, **table)),
    )
    units = parse_units("rpm")
    result = critical_speed_map(rotor, [1e5, 1e7, 1e9], count=2)
    figure = plotting.critical_speed_map_figure(
        result, rotor.bearings, operating_range=(300.0, 400.0), units=units
    )
    ax = figure.axes[0]
    modes = [line for line in ax.lines if (line.get_gid() or "").startswith("mode ")]
    np.testing.assert_allclose(modes[1].get_ydata(), result.forward[:, 1] * PER_RPM, rtol=RTOL)
    dots = [line for line in ax.lines if line.get_label() == "intersections"][0]
    np.testing.assert_allclose(
        dots.get_ydata(), [c.speed * PER_RPM for c in result.intersections], rtol=RTOL
    )
    # A bearing's curve: its stiffness at each speed drawn, the speed in rpm.
    curve = [line for line in ax.lines if line.get_label() == "B1 kyy"][0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # speeds beyond the table
        check = bearing_matrices(rotor.bearings[0], curve.get_ydata() / PER_RPM)
    np.testing.assert_allclose(curve.get_xdata(), check[:, 0, 0, 0], rtol=1e-9)
    assert ax.get_ylabel() == "critical speed [rpm]" and not ax.child_axes
    coefficients = plotting.bearing_coefficients_figure(rotor.bearings, units=units)
    rows = [line for line in coefficients.axes[0].lines if line.get_marker() == "o"][0]
    np.testing.assert_allclose(rows.get_xdata(), np.array(table["speeds"]) * PER_RPM, rtol=RTOL)
    assert coefficients.axes[-1].get_xlabel() == "spin speed Ω [rpm]"
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1)
    damped = uniform_shaft(
        disks=(disk,), bearings=(rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    )
    stability = level1_stability(damped, speed=800.0, at=0.5, q_a=3000.0, points=3)
    level1 = plotting.level1_figure(stability, units=units)
    assert level1.get_suptitle() == f"Level I stability at {800.0 * PER_RPM:.6g} rpm"
