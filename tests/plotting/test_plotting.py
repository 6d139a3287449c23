"""Figures: labelled axes with units, legends, PNG and SVG files, no global state touched."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import plotting
from rotorbeam.curves import unwrapped_phase

from conftest import EXAMPLES
from rotors import anisotropic_rotor, tabulated_rotor


@pytest.fixture(scope="module")
def results():
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    critical = rb.critical_speeds(rotor, count=2)
    speeds = np.linspace(10.0, 1200.0, 120)
    at = [d.x for d in rotor.disks] + [b.x for b in rotor.bearings]
    near = [float(s) for s in critical.forward]
    return {
        "rotor": rotor,
        "campbell": rb.campbell(rotor, np.linspace(0.0, 1200.0, 7), count=2),
        "forward": rb.unbalance_response(rotor, speeds, at=at),
        "backward": rb.unbalance_response(rotor, speeds, at=at, direction="backward"),
        "along": [rb.shaft_response(rotor, s) for s in near],
        "stresses": [rb.shaft_stresses(rotor, s) for s in near],
        "modes": rb.critical_mode_shapes(rotor, count=2),
    }


def _positions(rotor):
    return [(f"disk {i + 1}", d.x) for i, d in enumerate(rotor.disks)] + [
        (f"bearing {i + 1}", b.x) for i, b in enumerate(rotor.bearings)
    ]


@pytest.fixture(scope="module")
def anisotropic():
    rotor = anisotropic_rotor()
    at = [x for _, x in _positions(rotor)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # unstable branches, root counts
        return {
            "rotor": rotor,
            "campbell": rb.campbell(rotor, np.linspace(0.0, 4000.0, 21), count=4),
            "forward": rb.unbalance_response(rotor, np.linspace(10.0, 3500.0, 150), at=at),
            "along": [rb.shaft_response(rotor, s) for s in (438.9, 1408.6, 3322.3)],
        }


def _figures(r):
    labels = ["disk 1", "disk 2", "disk 3", "bearing 1", "bearing 2", "bearing 3"]
    peaks = [[(440.3, 1e-4)] for _ in labels]
    return {
        "rotor": plotting.rotor_figure(r["rotor"]),
        "campbell": plotting.campbell_figure(r["campbell"], operating_range=(300.0, 350.0)),
        "bode": plotting.bode_figure(
            r["forward"], labels[:3], columns=[0, 1, 2], peaks=peaks[:3], critical_speeds=[440.3]
        ),
        "db": plotting.response_db_figure(
            r["forward"], r["backward"], labels, peaks=[{"forward": p} for p in peaks]
        ),
        "polar": plotting.polar_figure(r["forward"], labels, peaks=peaks),
        "along": plotting.shaft_response_figure(r["along"], ["F1", "F2"], r["rotor"]),
        "modes": plotting.mode_shapes_figure(r["modes"], r["rotor"]),
        "stress": plotting.stress_figure(r["stresses"], ["F1", "F2"], r["rotor"], allowable=410e6),
        "orbits": plotting.orbit_figure(r["along"], ["F1", "F2"], _positions(r["rotor"])),
        "stability": plotting.stability_figure(r["campbell"], operating_range=(300.0, 350.0)),
    }


def test_every_axis_is_labelled_with_its_unit(results):
    for name, figure in _figures(results).items():
        shown = [ax for ax in figure.axes if ax.get_visible() and ax.name != "polar"]
        for ax in shown:
            assert "[" in ax.get_ylabel() and ax.get_ylabel().endswith("]"), name
            if ax.get_xlabel():
                assert "[" in ax.get_xlabel() and ax.get_xlabel().endswith("]"), name
        assert not shown or any(ax.get_xlabel() for ax in shown), name
        for ax in figure.axes:
            if ax.get_visible() and ax.name == "polar":
                assert "[" in ax.get_title(), f"{name}: polar panels say their unit"


def test_legends_where_curves_need_names(results):
    figures = _figures(results)
    for name in ("campbell", "bode", "db", "along", "modes", "stress", "stability"):
        assert any(ax.get_legend() is not None for ax in figures[name].axes), name
    campbell = figures["campbell"].axes[0]
    texts = [t.get_text() for t in campbell.get_legend().get_texts()]
    assert {"F1", "F2", "B1", "B2", "1X (synchronous)", "operating range"} <= set(texts)


def test_bode_marks_peaks_and_draws_amplitude_in_metres_on_a_log_scale(results):
    figure = _figures(results)["bode"]
    amplitude, phase = figure.axes[0], figure.axes[1]
    assert amplitude.get_yscale() == "log" and amplitude.get_ylabel() == "amplitude |W| [m]"
    assert phase.get_ylabel() == "phase of W [deg]"
    markers = [line for line in amplitude.get_lines() if line.get_marker() == "v"]
    assert len(markers) >= 3


def test_files_are_written_as_png_and_svg(results, tmp_path):
    figure = _figures(results)["campbell"]
    paths = plotting.save_figure(figure, tmp_path / "campbell")
    assert [p.name for p in paths] == ["campbell.png", "campbell.svg"]
    png, svg = (p.read_bytes() for p in paths)
    assert png.startswith(b"\x89PNG")
    width = int.from_bytes(png[16:20], "big")
    assert width == round(plotting.WIDTH * plotting.STYLE["savefig.dpi"])
    assert b"<svg" in svg[:400] and len(svg) > 10_000
    again = plotting.campbell_figure(results["campbell"], operating_range=(300.0, 350.0))
    paths = plotting.save_figure(again, tmp_path / "again")
    assert paths[1].read_bytes() == svg, "the same figure gives the same SVG file"


def test_drawing_changes_no_global_state(results, tmp_path):
    import matplotlib

    before = dict(matplotlib.rcParams)
    backend = matplotlib.get_backend()
    for name, figure in _figures(results).items():
        plotting.save_figure(figure, tmp_path / name, formats=("png",))
    assert dict(matplotlib.rcParams) == before
    assert matplotlib.get_backend() == backend


def test_importing_rotorbeam_imports_no_matplotlib():
    code = (
        "import sys, rotorbeam, rotorbeam.plotting, rotorbeam.report, rotorbeam.cli\n"
        "assert 'matplotlib' not in sys.modules, 'matplotlib imported'\n"
        "import rotorbeam as rb\n"
        "from rotorbeam import plotting\n"
        "rotor = rb.load_model(sys.argv[1])\n"
        "plotting.rotor_figure(rotor)\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
    )
    subprocess.run([sys.executable, "-c", code, str(EXAMPLES / "kandouci2024.toml")], check=True)


# --- anisotropic supports: orbits, the forward/backward split, stability, bearings ---


def _semi_axes(line) -> tuple[float, float]:
    """Semi-axes of the ellipse through a drawn orbit: its points are evenly spaced over
    one revolution (the first repeated at the end), so their second moments are exactly
    those of the ellipse, ``a^2 / 2`` and ``b^2 / 2`` along its axes."""
    points = line.get_xydata()[:-1]
    moments = np.linalg.eigvalsh(points.T @ points / len(points))
    return float(np.sqrt(2 * moments[1])), float(np.sqrt(max(2 * moments[0], 0.0)))


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _by_gid(ax, gid):
    return [line for line in ax.get_lines() if line.get_gid() == gid]


@pytest.mark.parametrize("case", ["isotropic", "anisotropic"])
def test_orbits_are_the_ellipses_of_the_response(case, results, anisotropic):
    r = results if case == "isotropic" else anisotropic
    positions = _positions(r["rotor"])
    responses = r["along"]
    figure = plotting.orbit_figure(responses, [f"at {s.speed[0]:g}" for s in responses], positions)
    axes = figure.axes
    assert len(axes) == len(responses) * len(positions), "one panel per speed and position"
    backward = ellipses = 0
    for k, response in enumerate(responses):
        for n, (label, x) in enumerate(positions):
            ax = axes[k * len(positions) + n]
            p = response.index(x)
            major, minor = response.major[0, p] * 1e6, response.minor[0, p] * 1e6
            (orbit,) = _by_gid(ax, "orbit")
            a, b = _semi_axes(orbit)
            assert abs(a - major) <= 1e-9 * major and abs(b - minor) <= 1e-9 * major
            if case == "isotropic":
                assert abs(a - b) <= 1e-9 * a, "isotropic supports: circles"
            # t = 0 is (Re Y, Re Z); the major axis has the orbit's angle and length.
            (start,) = _by_gid(ax, "t = 0")
            np.testing.assert_allclose(
                start.get_xydata()[0],
                [response.y[0, p].real * 1e6, response.z[0, p].real * 1e6],
                rtol=1e-12,
                atol=1e-12 * major,
            )
            lines = _by_gid(ax, "major axis")
            if minor > (1 - 1e-6) * major:
                assert not lines, "a circle has no major axis"
            else:
                (axis,) = lines
                ends = axis.get_xydata()
                assert abs(np.hypot(*ends[1]) - major) <= 1e-9 * major
                angle = response.major_angle[0, p]
                assert abs(_cross(ends[1] / major, [np.cos(angle), np.sin(angle)])) < 1e-12
                ellipses += 1
            # The direction of motion: the arrow turns the way the orbit whirls.
            (arrow,) = [c for c in ax.texts if c.arrow_patch is not None]
            tail, head = np.array(arrow.xyann), np.array(arrow.xy)
            turn = np.sign(_cross(tail, head - tail))
            assert turn == response.whirl[0, p]
            color = orbit.get_color()
            assert color == (plotting.FORWARD if turn > 0 else plotting.BACKWARD)["color"]
            backward += turn < 0
            assert ax.get_aspect() == 1.0
            assert ax.get_xlabel() == "w_y [µm]" and ax.get_ylabel() == "w_z [µm]"
            assert ax.get_title(loc="left").startswith(label)
    texts = {t.get_text() for t in figure.legends[0].get_texts()}
    assert {"forward whirl", "t = 0", "direction of motion"} <= texts
    assert ("backward whirl" in texts) == (backward > 0)
    assert ("major axis" in texts) == (ellipses > 0)
    if case == "anisotropic":
        assert backward > 0, "the example has backward orbits at 3322 rad/s"
        assert ellipses == len(axes)
    else:
        assert ellipses == 0


def test_bode_splits_the_orbit_into_its_circular_components(results, anisotropic):
    labels = ["disk 1", "disk 2", "disk 3"]
    for r, split in ((results, False), (anisotropic, True)):
        response = r["forward"]
        figure = plotting.bode_figure(response, labels, columns=[0, 1, 2])
        ax = figure.axes[0]
        assert ax.get_yscale() == "log"
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert ("forward component |A|" in texts) == split
        assert ("backward component |B|" in texts) == split
        lines = [line for line in ax.get_lines() if len(line.get_xdata())]
        curves = [line for line in lines if line.get_marker() in ("None", "", None)]
        assert len(curves) == 3 * (3 if split else 1)
        for n in range(3):
            drawn = [np.asarray(c.get_ydata()) for c in curves]
            wanted = [response.major[:, n]]
            if split:
                wanted += [response.forward_amplitude[:, n], response.backward_amplitude[:, n]]
            for values in wanted:
                assert any(np.array_equal(d, values) for d in drawn)
        thin = [c for c in curves if c.get_linewidth() < 1.0]
        assert len(thin) == (6 if split else 0)
        assert ax.get_ylabel() == ("semi-major axis [m]" if split else "amplitude |W| [m]")


def test_campbell_styles_each_speed_by_its_whirl_and_marks_instability(results, anisotropic):
    for r, unstable in ((results, False), (anisotropic, True)):
        diagram = r["campbell"]
        assert bool(diagram.unstable.any()) == unstable
        figure = plotting.campbell_figure(diagram)
        ax = figure.axes[0]
        segments = [line for line in ax.get_lines() if str(line.get_gid()).startswith("branch")]
        assert segments
        for line in segments:
            _, b, name = line.get_gid().split()
            assert line.get_linestyle() == plotting.WHIRL_STYLES[name]
            k = np.searchsorted(diagram.speed, np.asarray(line.get_xdata())[:-1])
            assert set(diagram.whirl[k, int(b)]) <= {name, ""} or len(k) == 0
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert ("unstable (log dec < 0)" in texts) == unstable
        red = [line for line in ax.get_lines() if line.get_color() == plotting.UNSTABLE["color"]]
        drawn = sum(len(line.get_xdata()) for line in red)
        assert drawn == int(diagram.unstable.sum())
    directions = set(anisotropic["campbell"].whirl.ravel()) - {""}
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    for name in directions:
        assert f"{name} whirl" in texts


def test_stability_plot_draws_zero_and_the_api_minimum(results, anisotropic):
    for r in (results, anisotropic):
        diagram = r["campbell"]
        figure = plotting.stability_figure(diagram)
        (ax,) = [a for a in figure.axes if a.get_ylabel()]
        assert ax.get_ylabel() == "log decrement δ [-]"
        assert ax.get_xlabel() == "spin speed Ω [rad/s]"
        levels = [
            float(line.get_ydata()[0])
            for line in ax.get_lines()
            if len(line.get_ydata()) == 2 and list(line.get_xdata()) == [0, 1]
        ]
        assert 0.0 in levels and 0.1 in levels
        low, high = ax.get_ylim()
        assert low < 0.0 and high > 0.1
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert {"0: unstable below", "0.1: API 684 minimum"} <= set(texts)
        unstable = diagram.unstable
        assert ("unstable (log dec < 0)" in texts) == bool(unstable.any())
        red = [line for line in ax.get_lines() if line.get_color() == plotting.UNSTABLE["color"]]
        points = np.concatenate([line.get_xydata() for line in red]) if red else np.zeros((0, 2))
        assert len(points) == int(unstable.sum())
        assert np.all(points[:, 1] < 0)
        segments = [line for line in ax.get_lines() if str(line.get_gid()).startswith("branch")]
        for b in range(diagram.eigenvalue.shape[1]):
            mine = [line for line in segments if line.get_gid().split()[1] == str(b)]
            y = np.concatenate([np.asarray(line.get_ydata()) for line in mine])
            assert np.all(np.isin(diagram.log_dec[:, b][np.isfinite(diagram.log_dec[:, b])], y))


def test_bearing_coefficients_figure_draws_the_table_and_its_interpolation(tmp_path):
    from rotorbeam.supports import bearing_matrices

    rotor = tabulated_rotor()
    figure = plotting.bearing_coefficients_figure(rotor.bearings, speed_range=(0.0, 4500.0))
    axes = figure.axes
    assert len(axes) == 2 * len(rotor.bearings), "stiffness and damping of every bearing"
    for r, bearing in enumerate(rotor.bearings):
        speeds, table = bearing.table()
        for g, ax in enumerate(axes[2 * r : 2 * r + 2]):
            assert ax.get_xlabel() in ("", "spin speed Ω [rad/s]")
            scale = {"stiffness [MN/m]": 1e-6, "damping [kN s/m]": 1e-3}[ax.get_ylabel()]
            lines = {line.get_label(): line for line in ax.get_lines()}
            for name, (i, j) in {"yy": (0, 0), "yz": (0, 1), "zy": (1, 0), "zz": (1, 1)}.items():
                curve = lines["kc"[g] + name]
                x = np.asarray(curve.get_xdata())
                expected = bearing_matrices(bearing, x)[:, g, i, j] * scale
                np.testing.assert_allclose(curve.get_ydata(), expected, rtol=1e-12)
                markers = [
                    line
                    for line in ax.get_lines()
                    if line.get_marker() == "o" and line.get_color() == curve.get_color()
                ]
                np.testing.assert_array_equal(markers[0].get_xdata(), speeds)
                np.testing.assert_allclose(
                    markers[0].get_ydata(), table[:, g, i, j] * scale, rtol=1e-15
                )
    texts = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert texts == ["kyy", "kyz", "kzy", "kzz"]
    paths = plotting.save_figure(figure, tmp_path / "bearings")
    assert all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="coefficient table"):
        plotting.bearing_coefficients_figure(anisotropic_rotor().bearings)


# --- the phase, unwrapped ---------------------------------------------------------------

#: A Jeffcott rotor (as tests/fem/fem_cases.py builds it): a light shaft 100 times as
#: stiff as steel, 1e-5 times as dense, a 50 kg disk at mid-span, soft damped bearings.
#: The unbalance's phase is chosen so that the wrapped phase crosses +-180 deg.
JEFFCOTT = dict(mass=50.0, stiffness=1e5, zeta=0.01, phase=-2.5, length=0.4, diameter=0.1)


def _jeffcott() -> tuple[rb.Rotor, float, float]:
    j = JEFFCOTT
    link = rb.Material.from_constants(E=210e11, nu=0.3, rho=7900e-5)
    shaft = rb.Segment(j["length"], j["diameter"], link, shear_coefficient=0.75)
    disk = rb.Disk(j["length"] / 2, j["mass"], Jd=0.5, Jp=1.0, eccentricity=1e-4, phase=j["phase"])
    damping = 2 * j["zeta"] * np.sqrt(j["stiffness"] * j["mass"])
    bearings = tuple(rb.Bearing(x, j["stiffness"] / 2, damping / 2) for x in (0.0, j["length"]))
    return rb.Rotor(segments=(shaft,), disks=(disk,), bearings=bearings), damping, link


def test_unwrapped_phase_through_a_resonance_is_the_jeffcott_closed_form():
    """The Bode plot's phase through the resonance of a Jeffcott rotor.

    Closed form: ``W = m e Omega^2 exp(j phi0) / (k - m Omega^2 + j c Omega)``, whose
    continuous phase ``phi0 - atan2(c Omega, k - m Omega^2)`` falls by 180 deg through
    the resonance. The beam model differs from the Jeffcott impedance by the shaft's
    mass and flexibility, ``|dZ| <= m_s Omega^2 + |k + j c Omega|^2 / k_s``, which moves
    the phase by at most ``|dZ| / |Z|`` rad; twice that is the tolerance (as in
    tests/fem/test_fem_eigen.py), at most 0.04 deg here.

    The steps: ``|dphi/dOmega| = |d/dOmega atan2(2 zeta r, 1 - r^2)| <= 1 / (zeta omega_n)``
    (its maximum, at ``r = 1`` up to O(zeta^2)), so no step between two speeds ``h`` apart
    exceeds ``h / (zeta omega_n)`` rad; 1 % more covers the O(zeta^2) shift of the
    maximum and the beam's deviation. In the grid's cluster (``h = 0.16 zeta omega_n``)
    that is 9.3 deg, where a wrapped curve jumps by 360.
    """
    rotor, damping, link = _jeffcott()
    j = JEFFCOTT
    k, m = j["stiffness"], j["mass"]
    wn = np.sqrt(k / m)
    cluster = wn + np.linspace(-4, 4, 101) * 2 * j["zeta"] * wn
    speed = np.unique(np.concatenate([np.linspace(0.2, 3.0, 200) * wn, cluster]))
    response = rb.unbalance_response(rotor, speed, at=[j["length"] / 2])
    unwrapped = unwrapped_phase(response.phase, response.major)[:, 0]

    exact = np.degrees(j["phase"] - np.arctan2(damping * speed, k - m * speed**2))
    segment = rotor.segments[0]
    flexibility = j["length"] ** 3 / (48 * link.E * segment.inertia) + j["length"] / (
        4 * segment.kappa * link.G * segment.area
    )
    dz = rotor.shaft_mass * speed**2 + np.abs(k + 1j * damping * speed) ** 2 * flexibility
    tolerance = np.degrees(2 * dz / np.abs(k - m * speed**2 + 1j * damping * speed))
    assert tolerance.max() < 0.05
    assert np.all(np.abs(unwrapped - exact) <= tolerance)

    wrapped = np.degrees(response.phase[:, 0])
    assert np.abs(np.diff(wrapped)).max() > 300, "the case crosses +-180 deg"
    turns = (unwrapped - wrapped) / 360
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)  # mod 360, to round-off
    bound = np.degrees(1.01 * np.diff(speed) / (j["zeta"] * wn))
    assert np.all(np.abs(np.diff(unwrapped)) <= bound)
    assert np.abs(np.diff(unwrapped)).max() < 9.3

    figure = plotting.bode_figure(response, ["disk 1"])
    drawn = figure.axes[1].get_lines()[0].get_ydata()
    np.testing.assert_array_equal(drawn, unwrapped)  # the figure draws it
    assert figure.axes[1].get_ylim()[0] < exact.min() and figure.axes[1].get_ylim()[1] > exact.max()


def test_api684_figures_draw_the_numbers_given():
    # The critical speed map: its curves are the map's forward critical speeds (the rigid
    # row left out), its red dots the intersections; the Level I figure's line is the
    # sweep. Exact: the figure holds the arrays themselves.
    from rotorbeam.analysis.stability import level1_stability
    from rotorbeam.analysis.ucs import critical_speed_map

    from conftest import uniform_shaft

    table = dict(kyy=[1e6, 1e7, 1e8], kzz=[1e6, 1e7, 1e8], speeds=[0.0, 1000.0, 3000.0])
    rotor = uniform_shaft(
        beam="euler-bernoulli",
        shaft_gyroscopic=False,
        bearings=(rb.Bearing(0.0, **table), rb.Bearing(1.0, **table)),
    )
    result = critical_speed_map(rotor, [1e5, 1e7, 1e9, np.inf], count=2)
    figure = plotting.critical_speed_map_figure(
        result, rotor.bearings, operating_range=(300.0, 400.0)
    )
    ax = figure.axes[0]
    modes = [line for line in ax.lines if (line.get_gid() or "").startswith("mode ")]
    assert len(modes) == 2
    np.testing.assert_array_equal(modes[0].get_xdata(), [1e5, 1e7, 1e9])
    np.testing.assert_array_equal(modes[1].get_ydata(), result.forward[:3, 1])
    dots = [line for line in ax.lines if line.get_label() == "intersections"]
    assert len(dots) == 1 and len(dots[0].get_xdata()) == len(result.intersections) == 8
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1)
    damped = uniform_shaft(
        disks=(disk,), bearings=(rb.Bearing(0.0, k=2e7, c=2000.0), rb.Bearing(1.0, k=2e7, c=2000.0))
    )
    stability = level1_stability(damped, speed=800.0, at=0.5, q_a=3000.0, points=4)
    figure = plotting.level1_figure(stability)
    line = figure.axes[0].lines[0]
    np.testing.assert_array_equal(line.get_xdata(), stability.q)
    np.testing.assert_array_equal(line.get_ydata(), stability.log_dec)
    labels = [item.get_label() for item in figure.axes[0].lines]
    assert any(label.startswith("Q_A = ") for label in labels)
    assert any(label.startswith("Q_0 = ") for label in labels)


def test_rotor_figure_draws_each_pedestal_under_its_bearing():
    """A pedestal is a block (its mass) under the bearing on a zigzag spring to ground;
    a bearing without one has none."""
    from matplotlib.colors import to_rgba
    from matplotlib.patches import Rectangle

    rotor = rb.load_model(EXAMPLES / "friswell_pedestals.toml")
    on = [b.x for b in rotor.bearings if b.pedestal is not None]
    assert on
    figure = plotting.rotor_figure(rotor)
    ax = figure.axes[0]
    blocks = [
        p for p in ax.patches if isinstance(p, Rectangle) and p.get_facecolor() == to_rgba("0.75")
    ]
    assert len(blocks) == len(on)
    for block, x in zip(sorted(blocks, key=lambda p: p.get_x()), sorted(on), strict=True):
        assert block.get_x() + 0.5 * block.get_width() == pytest.approx(x)
        # Below the shaft.
        assert block.get_y() + block.get_height() < 0
    springs = [line for line in ax.lines if len(line.get_xdata()) == 9]
    # Each spring starts and ends on its bearing's axis.
    assert sorted(float(s.get_xdata()[0]) for s in springs) == pytest.approx(sorted(on))
    assert all(s.get_xdata()[-1] == s.get_xdata()[0] for s in springs)
    plain = rb.load_model(EXAMPLES / "friswell_5_9_1.toml")
    ax = plotting.rotor_figure(plain).axes[0]
    assert not [p for p in ax.patches if p.get_facecolor() == to_rgba("0.75")]
