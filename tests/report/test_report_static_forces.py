"""The report's static line, harmonic forces and [[frf]] entries (rotorbeam.report)."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.report import build_report, collect, tables
from rotorbeam.report.html import render_html


@pytest.fixture(scope="module")
def data() -> rb.report.ReportData:
    steel = rb.Material.from_constants(E=2.1e11, nu=0.3, rho=7850.0)
    rotor = rb.Rotor(
        segments=[rb.Segment(0.4, 0.05, steel), rb.Segment(0.6, 0.06, steel)],
        disks=[rb.Disk(0.5, 10.0, 0.05, 0.1, 1e-5)],
        bearings=[rb.Bearing(0.0, k=5e7, c=500.0), rb.Bearing(1.0, k=5e7, c=500.0, offset=2e-5)],
        forces=[rb.Force(0.5, 40.0, "y", harmonic=2.0)],
        name="static and forces",
    )
    request = FrfRequest(0.5, (0.2, 0.9), speed=300.0, frequency_range=(0.0, 2000.0))
    options = rb.ReportOptions(speed_points=60, modes=2, frf=(request,))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        return collect(rotor, options)


def test_static_reactions_table_is_the_static_line(data):
    table = tables(data)["static_reactions"]
    line = rb.static_line(data.rotor)
    np.testing.assert_array_equal([row[3] for row in table.rows], line.reaction[:, 1])
    np.testing.assert_array_equal([row[4] for row in table.rows], line.bearing_load)
    bearings = tables(data)["bearings"]
    column = bearings.columns.index("static load [N]")
    np.testing.assert_array_equal([row[column] for row in bearings.rows], line.bearing_load)
    assert "static" in render_html(data, [])


def test_forced_table_has_one_row_a_frequency(data):
    table = tables(data)["forced_response"]
    assert [row[0] for row in table.rows] == ["1x", "2x"]
    forced = rb.forced_response(data.rotor, data.forward.speed, at=[p.x for p in data.positions])
    units = data.options.units
    expected = [float(units.amplitude_value(forced.major[:, c].max())) for c in range(2)]
    np.testing.assert_allclose([row[1] for row in table.rows], expected, rtol=1e-12)
    assert "Response to the harmonic forces" in render_html(data, [])


def test_no_forces_no_table(data):
    plain = dataclasses.replace(data, forced=None)
    assert "forced_response" not in tables(plain)


def test_frf_entries_in_the_report(data, tmp_path):
    table = tables(data)["frf_peaks"]
    result = rb.frf(
        data.rotor, speed=300.0, inputs=(0.5, "y"), outputs=[0.2, 0.9],
        frequencies=np.linspace(0.0, 2000.0, 400),
    )  # fmt: skip
    expected = [np.abs(result.receptance[:, p, d, 0]).max() for p in range(2) for d in range(2)]
    np.testing.assert_allclose([row[4] for row in table.rows], expected, rtol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        built, index = build_report(
            data.rotor, tmp_path, options=data.options.as_given(), formats=("png",)
        )
    assert (tmp_path / "figures" / "frf_1.png").exists()
    assert (tmp_path / "figures" / "static_line.png").exists()
    html = index.read_text(encoding="utf-8")
    assert "Frequency responses" in html and "frf_1.png" in html
    assert (tmp_path / "data" / "frf_peaks.csv").exists()


def test_frf_entries_from_a_model_file(tmp_path):
    text = (
        "[materials.steel]\nE = 210e9\nnu = 0.3\nrho = 7800\n"
        '[[segments]]\nlength = 1.0\ndiameter = 0.05\nmaterial = "steel"\n'
        "[[bearings]]\nx = 0.0\nk = 1e7\n[[bearings]]\nx = 1.0\nk = 1e7\n"
        '[[frf]]\ninput = "600 mm"\noutputs = [0.1, "1 m"]\nspeed = "3000 rpm"\n'
        'frequency_range = [0, "100 Hz"]\nfrequency_points = 50\ninput_direction = "z"\n'
    )
    path = tmp_path / "frf.toml"
    path.write_text(text)
    model = rb.read_model(path)
    (request,) = model.options.frf
    assert (request.input, request.outputs, request.input_direction) == (0.6, (0.1, 1.0), "z")
    assert request.speed == pytest.approx(100 * np.pi)
    assert request.frequency_range == pytest.approx((0.0, 200 * np.pi))
    path.write_text(rb.dump_model(model))  # the rotor and its options, written back
    assert rb.read_model(path).options.frf == model.options.frf
    for bad, replacement, message in [
        ('input = "600 mm"', "input = 2.0", "frf[1].input = 2.0: is off the shaft"),
        ("frequency_points = 50", "frequency_points = 1", "frf[1].frequency_points = 1"),
        ('input_direction = "z"', 'input_direction = "x"', "frf[1].input_direction = 'x'"),
    ]:
        path.write_text(text.replace(bad, replacement))
        with pytest.raises(rb.RotorbeamError) as error:
            rb.load_model(path)
        assert message in str(error.value)
