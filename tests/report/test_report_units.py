"""The report's tables in the model's ``[analysis] units``; report.json stays SI."""

from __future__ import annotations

import html as markup
import json
import math
import re
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.report import collect, tables
from rotorbeam.report.data import write_data
from rotorbeam.report.figures import figure_specs
from rotorbeam.report.html import highlights, render_html
from rotorbeam.report.tables import bearings_table

from conftest import EXAMPLES, read_with

# Table values are the SI values times one factor each: round-off of one product.
RTOL = 1e-14


@pytest.fixture(scope="module")
def data():
    rotor, options = read_with(
        EXAMPLES / "kandouci2024.toml", speed_points=40, modes=1, speed_range=(0.0, 1500.0)
    )
    return collect(rotor, options, campbell_points=5)


def in_units(data, units: str):
    """The same results shown in other units (the report's options changed only)."""
    return replace(data, options=replace(data.options, units=units))


def _column(table, name):
    k = table.columns.index(name)
    return np.array([np.nan if row[k] is None else row[k] for row in table.rows], dtype=float)


def test_tables_in_rpm_um_peak_to_peak(data):
    si = tables(data)
    chosen = tables(in_units(data, "rpm,um,pk-pk"))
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
    written = write_data(in_units(data, "Hz,mil,pk-pk"), tmp_path)
    document = json.loads(written["report.json"].read_text())
    table = document["tables"]["critical_speeds"]
    assert "critical speed [rad/s]" in table["columns"]
    # The CSV of a table is what the page shows: in the chosen units.
    header = (tmp_path / "critical_speeds.csv").read_text().splitlines()[0]
    assert "critical speed [Hz]" in header


def test_command_line_summary_in_the_chosen_units(data):
    from rotorbeam.cli.report import report_summary

    text = report_summary(in_units(data, "rpm,um"), "report/index.html")
    assert "forward [rpm]" in text and "backward [rpm]" in text
    assert "|W| [um 0-pk]" in text and "at [rpm]" in text
    first = f"{data.critical.forward[0] / (2 * math.pi / 60):.6g}"
    assert first in text


def test_static_figures_in_the_chosen_units(data):
    # The report's PNG/SVG figures follow [analysis] units as its tables do: each array
    # drawn is the SI array times a factor written here (rtol: the round-off of one
    # product), each axis label names the unit.
    from rotorbeam.report.figures import _build

    chosen = in_units(data, "rpm,um,pk-pk")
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


def _page_text(data) -> str:
    """What a person reads on the page: the text without scripts, styles and tags."""
    page = render_html(data, [])
    text = re.sub(r"<script.*?</script>|<style.*?</style>", "", page, flags=re.S)
    return markup.unescape(re.sub(r"<[^>]+>", " ", text))


def test_no_si_leaks_on_the_page_in_rpm_um_peak_to_peak(data):
    rpm = 2 * math.pi / 60  # rad/s per rpm, by hand
    shown = replace(
        in_units(data, "rpm,um,pk-pk"),
        # a warning and a note as the analyses write them, in rad/s
        warnings=("campbell: branch 2 is UNSTABLE from 830.096 to 1361.36 rad/s",),
        notes=("forward critical speed(s) 2574.91, 4802.39 rad/s lie outside 0-1361.36 rad/s",),
    )
    text = _page_text(shown)
    assert "rad/s" not in text and "m 0-pk" not in text
    # the warning and the note in rpm: 830.096 rad/s = 7926.83 rpm (830.096 / rpm by hand)
    assert f"from {830.096 / rpm:.6g} to {1361.36 / rpm:.6g} rpm" in text
    assert (
        f"{2574.91 / rpm:.6g}, {4802.39 / rpm:.6g} rpm lie outside 0-{1361.36 / rpm:.6g} rpm"
        in (text)
    )
    # the cards: the first critical speed and the largest peak in rpm and um pk-pk
    cards = dict((what, value) for what, value, _ in highlights(shown))
    first = float(data.critical.forward[0])
    assert cards["first forward critical speed"].startswith(f"{first / rpm:.6g} rpm,")
    peak = max(
        (p for p in data.peaks if p.found and p.direction == "forward"), key=lambda p: p.amplitude
    )
    assert cards["largest resonance peak"].startswith(f"{2e6 * peak.amplitude:.4g} um pk-pk at")
    assert f"{peak.speed / rpm:.6g} rpm" in cards["largest resonance peak"]
    # the analysis options and the footer say the model's units
    options = {row[0]: (row[1], row[2]) for row in tables(shown)["options"].rows}
    low, high = data.options.speed_range
    assert options["speed range"] == (f"{low / rpm:.6g} to {high / rpm:.6g}", "rpm")
    assert "Speeds and frequencies are in rpm, vibration amplitudes in um pk-pk" in text


def test_the_bearings_table_speeds_in_the_model_unit():
    rotor = rb.load_model(EXAMPLES / "journal_bearing_compressor.toml")
    # The table reads only the rotor, its stations and the units (no analysis needed).
    shown = SimpleNamespace(units=rb.parse_units("rpm"))
    table = bearings_table(
        SimpleNamespace(rotor=rotor, layout=rb.layout(rotor), static=None, options=shown)
    )
    rpm = 2 * math.pi / 60  # rad/s per rpm, by hand
    speeds = np.array(rotor.bearings[0].speeds)
    column = _column(table, "speed [rpm]")
    np.testing.assert_allclose(column[: speeds.size], speeds / rpm, rtol=RTOL)
    assert not any("rad/s" in header for header in table.columns)
    assert f"from {speeds[0] / rpm:.6g} to {speeds[-1] / rpm:.6g} rpm" in table.rows[0][3]


def test_no_si_leaks_in_the_static_table_or_the_frf_caption_of_a_tabulated_machine():
    # The journal-bearing compressor (tables, gravity) with an [[frf]] at 1000 rad/s,
    # shown in rpm: the static reactions' note says at which speed the tables are read,
    # and the FRF's caption the spin, both in rpm (1000 rad/s = 9549.3 rpm by hand);
    # nothing on the page says rad/s.
    rotor, options = read_with(
        EXAMPLES / "journal_bearing_compressor.toml",
        speed_points=40,
        modes=1,
        units="rpm,um,pk-pk",
        frf=(FrfRequest(input=0.5, outputs=0.5, speed=1000.0, frequency_points=20),),
    )
    with pytest.warns(rb.RotorbeamWarning):
        data = collect(rotor, options, campbell_points=4)
    assert data.static is not None and data.frfs
    text = _page_text(data)
    assert "Tabulated bearings read at" in text and "rad/s" not in text
    (caption,) = [s.caption for s in figure_specs(data) if s.key.startswith("frf")]
    assert f"spinning at {1000.0 * 30 / math.pi:.6g} rpm" in caption and "rad/s" not in caption
