"""The report on magnetic bearings, its torsional vibration section and its pedestals.

References: the crossings of the Campbell diagram are checked against the definition
of a critical speed (a whirl root with ``Re omega = Omega`` at that speed, from
:func:`rotorbeam.analysis.whirl.whirl_frequencies`); the sensitivity peak against a
dense independent grid of :func:`rotorbeam.analysis.magnetic.sensitivity`; the
torsional frequencies against :func:`rotorbeam.torsional` on the same model, converted
to rpm by hand; the separation margins against API's definition written here.
"""

from __future__ import annotations

import csv
import math
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.magnetic import sensitivity
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.report import collect, tables
from rotorbeam.report.build import write_report
from rotorbeam.report.figures import _build, figure_specs

from conftest import EXAMPLES, read_with

RPM = 2 * math.pi / 60  # rad/s per rpm, by hand


@pytest.fixture(scope="module")
def amb():
    rotor, options = read_with(EXAMPLES / "magnetic" / "amb_rotor.toml", speed_points=60)
    return collect(rotor, options, source="amb_rotor.toml", campbell_points=22)


@pytest.fixture(scope="module")
def amb_page(amb, tmp_path_factory):
    folder = tmp_path_factory.mktemp("amb")
    index = write_report(amb, folder, formats=("png",))
    return folder, index.read_text(encoding="utf-8")


def _column(table, name):
    k = table.columns.index(name)
    return [row[k] for row in table.rows]


def test_the_amb_rotor_has_no_undamped_critical_speeds():
    rotor = rb.load_model(EXAMPLES / "magnetic" / "amb_rotor.toml")
    with pytest.raises(rb.errors.RotorbeamError, match="magnetic bearings"):
        rb.critical_speeds(rotor, count=2)


def test_amb_critical_speeds_are_whirl_roots_on_the_1x_line(amb):
    assert amb.on_magnetic_bearings and amb.damped
    assert amb.critical.forward.size >= 2
    for direction in ("forward", "backward"):
        for speed, log_dec in zip(
            amb.critical.direction(direction), amb.critical.log_dec(direction), strict=True
        ):
            roots = whirl_frequencies(amb.rotor, float(speed), count=4)
            branch = roots.forward if direction == "forward" else roots.backward
            k = int(np.argmin(np.abs(np.abs(branch.eigenvalue.real) - speed)))
            # The crossing is root-found on the exact roots (to ~1e-10); 1e-6 allows for
            # the search's tolerance.
            assert abs(abs(branch.eigenvalue[k].real) - speed) <= 1e-6 * speed
            w = branch.eigenvalue[k]
            assert log_dec == pytest.approx(2 * math.pi * w.imag / abs(w.real), rel=1e-5)


def test_amb_report_builds_with_its_section_and_notes(amb_page):
    folder, page = amb_page
    assert 'id="magnetic"' in page and "Magnetic bearings: sensitivity peaks" in page
    assert "undamped critical speeds are not defined" in page
    assert (folder / "figures" / "sensitivity.png").is_file()
    assert (folder / "data" / "magnetic_bearings.csv").is_file()
    assert not (folder / "figures" / "api684_map.png").exists()


def test_amb_sensitivity_peak_is_magnetic_pys_and_resolved(amb):
    assert [s.bearing for s in amb.magnetic] == [1, 1, 2, 2]
    op = amb.options.operating_range[1]
    assert [s.speed for s in amb.magnetic] == [0.0, op, 0.0, op]
    table = tables(amb)["magnetic_bearings"]
    for row, s in zip(table.rows, amb.magnetic, strict=True):
        again = sensitivity(amb.rotor, s.bearing, s.frequency, speed=s.speed)
        assert row[3] == again.peak and row[6] == again.zone
        # The speeds in rpm, as the model's units say.
        assert row[2] == pytest.approx(s.speed / RPM, rel=1e-14)
        assert row[5] == pytest.approx(again.peak_frequency / RPM, rel=1e-14)
        # A dense grid of 4001 points over a decade around the peak: the report's
        # refined peak is within 0.1 % of it (the peak's half-power width is ~3 %).
        dense = np.geomspace(s.peak_frequency / 3, s.peak_frequency * 3, 4001)
        best = sensitivity(amb.rotor, s.bearing, dense, speed=s.speed).peak
        assert s.peak == pytest.approx(best, rel=1e-3)
        assert s.zone == ("A" if s.peak < 3 else "B" if s.peak < 4 else "C" if s.peak < 5 else "D")


def test_torsional_section_has_rb_torsional_in_the_models_unit(amb, amb_page):
    wanted = rb.torsional(amb.rotor, count=4)
    along = rb.axial(amb.rotor, count=4)
    table = tables(amb)["torsional"]
    assert table.columns == ("vibration", "mode", "natural frequency [rpm]")
    values = np.array(_column(table, "natural frequency [rpm]"), dtype=float)
    expected = np.concatenate([wanted.frequency, along.frequency]) / RPM
    np.testing.assert_allclose(values, expected, rtol=1e-12)
    assert "rigid-body mode at 0" in table.note
    _, page = amb_page
    assert 'id="torsion"' in page and f"{values[0]:.6g}" in page


def test_interference_data_file_is_si_with_units_and_apis_margins(amb, amb_page):
    folder, _ = amb_page
    with open(folder / "data" / "interference.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    frequency = rb.torsional(amb.rotor, count=4).frequency
    low, high = amb.options.operating_range
    assert len(rows) == 2 * frequency.size
    for row in rows:
        order = float(row["order [-]"])
        w = float(row["natural frequency [rad/s]"])
        assert w == pytest.approx(frequency[int(row["mode"]) - 1], rel=1e-12)
        # API: above the band w / (order max) - 1, below 1 - w / (order min), inside
        # minus the distance to the nearer end over w.
        f_low, f_high = order * low, order * high
        if w >= f_high:
            margin = w / f_high - 1
        elif w <= f_low:
            margin = 1 - w / f_low
        else:
            margin = -min(w - f_low, f_high - w) / w
        assert float(row["separation margin [-]"]) == pytest.approx(margin, rel=1e-12)
        if row["intersection speed [rad/s]"]:
            assert float(row["intersection speed [rad/s]"]) == pytest.approx(w / order)
    # The 2x order crosses the first torsional mode inside the operating range.
    table = tables(amb)["torsional_interference"]
    assert "FAILS" in _column(table, "API 10 %")


def test_interference_figure_series(amb):
    figure = _build("interference")(amb)
    ax = figure.axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert any(label.startswith("1x") for label in labels)
    assert any(label.startswith("2x") for label in labels)
    two = next(line for line in ax.lines if line.get_label().startswith("2x"))
    x, y = (np.asarray(v, dtype=float) for v in two.get_data())
    np.testing.assert_allclose(y, 2 * x, rtol=1e-12)  # in rpm both
    flat = [
        float(np.asarray(line.get_ydata())[0])
        for line in ax.lines
        if line.get_label().startswith("_")
    ]
    first = rb.torsional(amb.rotor, count=1).frequency[0] / RPM
    assert any(abs(v - first) <= 1e-9 * first for v in flat)


def test_sensitivity_figure_series(amb):
    figure = _build("sensitivity")(amb)
    lines = [ln for ln in figure.axes[0].lines if ln.get_label().startswith("bearing")]
    assert len(lines) == len(amb.magnetic)
    for line, s in zip(lines, amb.magnetic, strict=True):
        np.testing.assert_allclose(line.get_ydata(), np.abs(s.S))
        np.testing.assert_allclose(line.get_xdata(), s.frequency / RPM, rtol=1e-14)


@pytest.fixture(scope="module")
def pedestals():
    rotor, options = read_with(
        EXAMPLES / "friswell_pedestals.toml", speed_points=40, modes=2, units="rpm,um,pk-pk"
    )
    # Its mixed and planar modes are warned about (tests/report/test_report_truth.py).
    with pytest.warns(rb.errors.RotorbeamWarning):
        return collect(rotor, options, campbell_points=8)


def test_pedestal_figure_and_table_in_the_models_units(pedestals):
    assert "pedestal_response" in [s.key for s in figure_specs(pedestals)]
    figure = _build("pedestal_response")(pedestals)
    lines = figure.axes[0].lines
    response = pedestals.pedestals
    assert len(lines) == response.bearing.size
    for column, line in enumerate(lines):
        # um pk-pk: twice the semi-major axis, in micrometres.
        np.testing.assert_allclose(line.get_ydata(), 2e6 * response.major[:, column], rtol=1e-14)
        np.testing.assert_allclose(line.get_xdata(), response.speed / RPM, rtol=1e-14)
    table = tables(pedestals)["pedestals"]
    assert "largest orbit [um pk-pk]" in table.columns and "at speed [rpm]" in table.columns
    k = table.columns.index("largest orbit [um pk-pk]")
    np.testing.assert_allclose(
        [row[k] for row in table.rows], 2e6 * response.major.max(axis=0), rtol=1e-14
    )


def test_a_rotor_without_magnetic_bearings_says_so(pedestals):
    assert pedestals.magnetic == ()
    assert "magnetic_bearings" not in tables(pedestals)
    assert "sensitivity" not in [s.key for s in figure_specs(replace(pedestals))]
