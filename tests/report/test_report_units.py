"""The report's tables in the model's ``[analysis] units``; report.json stays SI."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.report import collect, tables
from rotorbeam.report.analyses import with_analysis
from rotorbeam.report.data import write_data

from conftest import EXAMPLES

# Table values are the SI values times one factor each: round-off of one product.
RTOL = 1e-14


@pytest.fixture(scope="module")
def data():
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    rotor = with_analysis(rotor, speed_points=40, modes=1, speed_range=(0.0, 1500.0))
    return collect(rotor, campbell_points=5)


def _column(table, name):
    k = table.columns.index(name)
    return np.array([np.nan if row[k] is None else row[k] for row in table.rows], dtype=float)


def test_tables_in_rpm_um_peak_to_peak(data):
    si = tables(data)
    chosen = tables(
        type(data)(**{**data.__dict__, "rotor": with_analysis(data.rotor, units="rpm,um,pk-pk")})
    )
    rpm = 2 * math.pi / 60  # rad/s per rpm, by hand
    pairs = [
        ("critical_speeds", "critical speed [rad/s]", "critical speed [rpm]", 1 / rpm),
        ("peaks", "peak speed [rad/s]", "peak speed [rpm]", 1 / rpm),
        ("peaks", "peak amplitude [m 0-pk]", "peak amplitude [um pk-pk]", 2e6),
        ("max_stress", "evaluated at [rad/s]", "evaluated at [rpm]", 1 / rpm),
    ]
    for key, si_name, chosen_name, factor in pairs:
        np.testing.assert_allclose(
            _column(chosen[key], chosen_name), _column(si[key], si_name) * factor, rtol=RTOL
        )
        assert si_name not in chosen[key].columns
    # Every speed and amplitude header of those tables says its unit.
    for key in ("critical_speeds", "peaks", "max_stress"):
        for header in chosen[key].columns:
            assert "[rad/s]" not in header and "[m 0-pk]" not in header, header
    options = {row[0]: row[1] for row in chosen["options"].rows}
    assert options["units of the tables"] == "rpm,um,pk-pk,deg"


def test_report_json_stays_si(data, tmp_path):
    rotor = with_analysis(data.rotor, units="Hz,mil,pk-pk")
    written = write_data(replace(data, rotor=rotor), tmp_path)
    document = json.loads(written["report.json"].read_text())
    table = document["tables"]["critical_speeds"]
    assert "critical speed [rad/s]" in table["columns"]
    # The CSV of a table is what the page shows: in the chosen units.
    header = (tmp_path / "critical_speeds.csv").read_text().splitlines()[0]
    assert "critical speed [Hz]" in header


def test_command_line_summary_in_the_chosen_units(data):
    from rotorbeam.cli.report import report_summary

    rotor = with_analysis(data.rotor, units="rpm,um")
    text = report_summary(replace(data, rotor=rotor), "report/index.html")
    assert "forward [rpm]" in text and "backward [rpm]" in text
    assert "|W| [um 0-pk]" in text and "at [rpm]" in text
    first = f"{data.critical.forward[0] / (2 * math.pi / 60):.6g}"
    assert first in text


def test_static_figures_in_the_chosen_units(data):
    # The report's PNG/SVG figures follow [analysis] units as its tables do: each array
    # drawn is the SI array times a factor written here (rtol: the round-off of one
    # product), each axis label names the unit.
    from rotorbeam.report.figures import _build

    chosen = replace(data, rotor=with_analysis(data.rotor, units="rpm,um,pk-pk"))
    rpm = 2 * math.pi / 60  # rad/s per rpm, by hand
    bode = _build("bode_disks")(chosen)
    ax, bx = bode.axes[:2]
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_xdata(), data.forward.speed / rpm, rtol=1e-12)
    np.testing.assert_allclose(line.get_ydata(), data.forward.major[:, 0] * 2e6, rtol=1e-12)
    assert ax.get_ylabel() == "amplitude |W| [um pk-pk]"
    assert bx.get_xlabel() == "spin speed Ω [rpm]" and bx.get_ylabel() == "phase of W [deg]"
    campbell = _build("campbell")(chosen).axes[0]
    assert campbell.get_ylabel() == "whirl frequency ω [rpm]"
    orbits = _build("orbits")(chosen)
    texts = [t.get_text() for t in orbits.texts]
    near = data.near[0]
    assert any(f"{near.speed / rpm:.6g} rpm" in t for t in texts)
    assert not any("rad/s" in t for t in texts)
    assert orbits.axes[0].get_xlabel() == "w_y [µm]"  # a coordinate: no pk-pk factor
    for key in ("stability", "response_db", "shaft_response", "mode_shapes", "stresses"):
        figure = _build(key)(chosen)
        labels = [ax.get_xlabel() for ax in figure.axes] + [ax.get_title() for ax in figure.axes]
        labels += [
            t.get_text()
            for ax in figure.axes
            if ax.get_legend()
            for t in ax.get_legend().get_texts()
        ]
        assert not any("rad/s" in text for text in labels), (key, labels)
    # The default units: rad/s, m 0-pk, deg.
    default = _build("bode_disks")(data).axes
    assert default[0].get_ylabel() == "amplitude |W| [m 0-pk]"
    assert default[1].get_xlabel() == "spin speed Ω [rad/s]"
