"""The report's static line and harmonic forces (rotorbeam.report: collect, tables, html)."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.report import collect, tables
from rotorbeam.report.analyses import with_analysis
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
    rotor = with_analysis(rotor, speed_points=60, modes=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        return collect(rotor)


def test_static_reactions_table_is_the_static_line(data):
    table = tables(data)["static_reactions"]
    line = rb.static_line(data.rotor)
    np.testing.assert_array_equal([row[3] for row in table.rows], line.reaction[:, 1])
    np.testing.assert_array_equal([row[4] for row in table.rows], line.bearing_load)
    assert "static" in render_html(data, [])


def test_forced_table_has_one_row_a_frequency(data):
    table = tables(data)["forced_response"]
    assert [row[0] for row in table.rows] == ["1x", "2x"]
    forced = rb.forced_response(data.rotor, data.forward.speed, at=[p.x for p in data.positions])
    units = data.rotor.analysis.units
    expected = [float(units.amplitude_value(forced.major[:, c].max())) for c in range(2)]
    np.testing.assert_allclose([row[1] for row in table.rows], expected, rtol=1e-12)
    assert "Response to the harmonic forces" in render_html(data, [])


def test_no_forces_no_table(data):
    plain = dataclasses.replace(data, forced=None)
    assert "forced_response" not in tables(plain)
