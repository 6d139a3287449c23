"""Figures: labelled axes with units, legends, PNG and SVG files, no global state touched."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam import plotting

from conftest import EXAMPLES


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
    for name in ("campbell", "bode", "db", "along", "modes", "stress"):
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
