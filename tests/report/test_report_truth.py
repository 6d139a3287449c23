"""Results that say what they are, and the report read on a real machine."""

from __future__ import annotations

import os
from dataclasses import replace

import pytest

import rotorbeam as rb
from rotorbeam.report import collect
from rotorbeam.report.data import write_data
from rotorbeam.report.figures import figure_specs

from conftest import EXAMPLES, read_with


@pytest.fixture(scope="module")
def anisotropic():
    """The paper rotor on anisotropic bearings (kzz = 0.6 kyy, czz = 1.3 cyy)."""
    rotor, options = read_with(EXAMPLES / "kandouci2024.toml", speed_points=30, modes=1)
    bearings = [
        rb.Bearing(x=b.x, kyy=b.k, kzz=0.6 * b.k, cyy=b.c, czz=1.3 * b.c) for b in rotor.bearings
    ]
    return collect(replace(rotor, bearings=bearings), options, campbell_points=4)


def test_no_backward_response_copy_on_anisotropic_supports(anisotropic, tmp_path):
    data = anisotropic
    assert not data.rotor.isotropic
    written = write_data(data, tmp_path)
    assert "response_backward.csv" not in written
    assert not (tmp_path / "response_backward.csv").exists()
    spec = next(s for s in figure_specs(data) if s.key == "response_db")
    assert "response_backward.csv" not in spec.data
    assert "|A| and |B|" in spec.caption
    # The forward file carries both whirl components.
    header = (tmp_path / "response_forward.csv").read_text().splitlines()[0]
    assert "|A| forward [m]" in header and "|B| backward [m]" in header


def test_results_files_are_written_with_the_mode_of_the_others(anisotropic, tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("a file written the ordinary way\n")
    expected = os.stat(plain).st_mode & 0o777
    saved = anisotropic.critical.save(tmp_path / "critical.csv")  # through a temporary file
    assert os.stat(saved).st_mode & 0o777 == expected  # not mkstemp's 0600
    written = write_data(anisotropic, tmp_path / "data")
    assert {os.stat(p).st_mode & 0o777 for p in written.values()} == {expected}


def test_one_orbit_per_axial_position():
    from types import SimpleNamespace

    from rotorbeam.report.analyses import Position
    from rotorbeam.report.figures import orbit_places

    positions = (
        Position("disk", 0, 0.1),
        Position("disk", 1, 0.5),
        Position("bearing", 0, 0.0),
        Position("bearing", 1, 0.5),  # at disk 2's x: one orbit for both
        Position("bearing", 2, 1.0),
    )
    data = SimpleNamespace(positions=positions, rotor=SimpleNamespace(length=1.0))
    assert orbit_places(data) == [
        ("disk 1", 0.1),
        ("disk 2, bearing 2", 0.5),
        ("bearing 1", 0.0),
        ("bearing 3", 1.0),
    ]


def test_interactive_orbits_one_panel_per_place_and_speed(anisotropic):
    from rotorbeam.report.figures import orbit_places
    from rotorbeam.report.interactive import plot_data

    plot = plot_data(anisotropic, "orbits")
    speeds = len(anisotropic.near) + (
        0 if anisotropic.operating is None else anisotropic.operating.speed.size
    )
    assert len(plot["panels"]) == len(orbit_places(anisotropic)) * speeds


def test_stations_are_numbered_from_1_everywhere(anisotropic, tmp_path):
    import csv

    from rotorbeam.report import tables

    write_data(anisotropic, tmp_path)
    with (tmp_path / "stations.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [int(r["station"]) for r in rows] == list(range(1, len(rows) + 1))
    # The bearings table's station is the stations.csv row at the bearing's x.
    table = tables(anisotropic)["bearings"]
    k, s = table.columns.index("x [m]"), table.columns.index("station")
    for row in table.rows:
        if row[k] is not None:
            assert float(rows[row[s] - 1]["x [m]"]) == row[k]


def test_the_summary_says_no_peak_in_range(anisotropic):
    from rotorbeam.cli.report import report_summary

    # Every peak of the first position taken away: the summary still lists it.
    first = [p for p in anisotropic.peaks if p.position != 0]
    text = report_summary(replace(anisotropic, peaks=tuple(first)), "report/index.html")
    line = next(line for line in text.splitlines() if line.lstrip().startswith("disk 1 "))
    assert "no peak in range" in line


def test_labels_for_people():
    from rotorbeam import plotting
    from rotorbeam.display import parse_units

    # A crossing's label without an exponent; colours distinct however many curves.
    assert plotting.plain_number(10690.2) == "10690" and plotting.plain_number(440.31) == "440.3"
    colors = plotting.curve_colors(12)
    assert len(set(colors)) == 12
    assert len(set(plotting.curve_colors(31))) == 31
    # "semi-major axis [um pk-pk]" contradicted itself: the whole axis is pk-pk.
    assert parse_units("um,pk-pk").major_name == "major axis"
    assert parse_units("um").major_name == "semi-major axis"
    # A backward mode whose Re W is 0 everywhere is drawn turned, not flat.
    import numpy as np

    W = 1j * np.linspace(0.0, 1.0, 5)  # Re W = 0 at every point
    turned = plotting.aligned_shape(W)
    np.testing.assert_allclose(turned.real, np.linspace(0.0, 1.0, 5), atol=1e-15)


def test_api_checks_for_people_in_the_models_units():
    from rotorbeam.api684 import Check
    from rotorbeam.display import parse_units
    from rotorbeam.report.tables import check_cells

    units = parse_units("rpm,um,pk-pk")
    rpm = 2 * 3.141592653589793 / 60  # rad/s per rpm, by hand
    # A map intersection (rad/s in SI) in rpm, its note's speed too.
    speed = Check(
        5,
        "map intersection: B1 kyy",
        1000.0,
        None,
        "rad/s",
        "API 684 2.2",
        "info",
        "largest at 1000 rad/s",
    )
    value, limit, unit, note = check_cells(speed, units)
    assert unit == "rpm" and value == pytest.approx(1000 / rpm, rel=1e-15) and limit is None
    assert note == f"largest at {1000 / rpm:.6g} rpm"
    # An amplitude as the standard writes it, um peak-to-peak.
    amplitude = Check(4, "A_max", 2.5e-5, 5e-5, "m p-p", "API 617 6.8.2.8", "pass")
    value, limit, unit, _ = check_cells(amplitude, units)
    assert (value, limit, unit) == (pytest.approx(25.0), pytest.approx(50.0), "µm p-p")


def test_the_gyroscopic_moment_neglected_runs_warnings_say_so():
    import warnings

    from rotorbeam.report.analyses import labelled

    def run():
        warnings.warn("forward critical speeds: found 2", rb.RotorbeamWarning, stacklevel=1)
        return 7

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert labelled("shaft gyroscopic moment neglected", run) == 7
    assert [str(w.message) for w in caught] == [
        "shaft gyroscopic moment neglected: forward critical speeds: found 2"
    ]


def test_a_peak_at_the_sweeps_maximum_reads_0_db(anisotropic):
    from rotorbeam.report.tables import peak_table

    data = anisotropic
    found = [p for p in data.peaks if p.found]
    assert found
    peak = found[0]
    top = float(data.response(peak.direction).amplitude[:, peak.position].max())
    # The exact maximum a hair above the sampled one: 0 dB, not a stray 1e-07 (which read
    # like an amplitude in m); to 0.01 dB.
    shifted = replace(data, peaks=(replace(peak, amplitude=top * (1 + 1e-8)),))
    table = peak_table(shifted)
    column = table.columns.index("peak [dB re the sweep's largest]")
    assert table.rows[0][column] == 0.0
