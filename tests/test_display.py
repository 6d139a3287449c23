"""Display units: every factor against a hand value, the parser, the model round trip."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from rotorbeam import RotorbeamError, dump_model, parse_model, parse_model_file
from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.report_options import ReportOptions

# Hand values are exact decimal definitions (1 in = 25.4 mm, 1 rev = 2 pi rad); the
# conversion is one multiplication or division in double precision, so the only error
# is round-off: a few ulp, rtol 1e-15.
RTOL = 1e-15


@pytest.mark.parametrize(
    ("unit", "si_per_unit"),
    [("rad/s", 1.0), ("rpm", 2 * math.pi / 60), ("Hz", 2 * math.pi)],
)
def test_speed_factors(unit, si_per_unit):
    units = DisplayUnits(speed=unit)
    # 3000 rpm is 100 pi rad/s; 50 Hz is 100 pi rad/s as well.
    assert units.speed_value(si_per_unit * 3000.0) == pytest.approx(3000.0, rel=RTOL)
    assert units.speed_label("speed") == f"speed [{unit}]"


def test_hand_speeds():
    assert DisplayUnits(speed="rpm").speed_value(100 * math.pi) == pytest.approx(3000.0, rel=RTOL)
    assert DisplayUnits(speed="Hz").speed_value(100 * math.pi) == pytest.approx(50.0, rel=RTOL)


@pytest.mark.parametrize(
    ("unit", "value"),
    [("m", 25.4e-6), ("mm", 25.4e-3), ("um", 25.4), ("mil", 1.0)],
)
def test_amplitude_factors_one_mil(unit, value):
    # 1 mil = 0.001 in = 25.4 um, written out by hand for each unit.
    assert DisplayUnits(amplitude=unit).amplitude_value(25.4e-6) == pytest.approx(value, rel=RTOL)


def test_peak_to_peak_is_twice_zero_peak():
    # A circular orbit of radius r: a probe reads from -r to +r, 2 r peak to peak.
    zero_peak = DisplayUnits(amplitude="um")
    pk_pk = DisplayUnits(amplitude="um", measure="pk-pk")
    r = np.array([1e-6, 3.5e-5])
    assert np.array_equal(pk_pk.amplitude_value(r), 2.0 * zero_peak.amplitude_value(r))
    assert pk_pk.amplitude_value(1e-6) == pytest.approx(2.0, rel=RTOL)
    assert pk_pk.amplitude_label("amplitude") == "amplitude [um pk-pk]"


def test_phase_in_degrees():
    units = DisplayUnits()
    assert units.phase_value(math.pi / 2) == pytest.approx(90.0, rel=RTOL)
    assert units.phase_value(-math.pi) == pytest.approx(-180.0, rel=RTOL)
    assert DisplayUnits(phase="rad").phase_value(1.25) == 1.25
    assert units.phase_label("phase") == "phase [deg]"


def test_parser_any_order_and_spellings():
    assert parse_units("um, pk-pk, rpm") == DisplayUnits("rpm", "um", "pk-pk", "deg")
    assert parse_units("µm,HZ,pp,rad") == DisplayUnits("Hz", "um", "pk-pk", "rad")
    assert parse_units("") == DisplayUnits()
    units = DisplayUnits("Hz", "mil", "pk-pk", "rad")
    assert parse_units(units.spec) == units


@pytest.mark.parametrize("text", ["rpm,furlong", "rpm,Hz", "um,mm"])
def test_parser_refuses_unknown_and_twice(text):
    with pytest.raises(RotorbeamError, match=r"units = .*(unknown unit|twice)"):
        parse_units(text)


def test_dataclass_refuses_a_wrong_unit():
    with pytest.raises(RotorbeamError, match=r"units\.amplitude = 'inch': must be one of"):
        DisplayUnits(amplitude="inch")


def test_analysis_units_round_trip_through_the_model_file(paper_rotor):
    options = ReportOptions(units="rpm,mil,pk-pk")
    assert options.units == DisplayUnits("rpm", "mil", "pk-pk", "deg")
    text = dump_model(paper_rotor, options)
    assert 'units = "rpm,mil,pk-pk,deg"' in text
    model = parse_model_file(tomllib.loads(text))
    assert model.options == options and model.rotor == paper_rotor
    # The default is not written: existing files dump unchanged.
    assert "units" not in dump_model(paper_rotor)


def test_analysis_units_error_names_the_field(paper_rotor):
    data = tomllib.loads(dump_model(paper_rotor))
    data["analysis"] = {"units": "rpm,furlong"}
    with pytest.raises(RotorbeamError, match=r"analysis\.units = 'rpm,furlong': unknown unit"):
        parse_model(data)
    with pytest.raises(RotorbeamError, match=r"units = 3: must be a string"):
        ReportOptions(units=3)


@pytest.mark.parametrize(
    ("text", "spec", "expected"),
    [
        # 1 rpm = 2 pi / 60 rad/s: 830.096 rad/s = 7926.83 rpm, 1361.36 = 13000 (by hand)
        ("UNSTABLE from 830.096 to 1361.36 rad/s", "rpm", "UNSTABLE from 7926.83 to 13000 rpm"),
        ("speeds 315.871, 512.405 rad/s could", "rpm", "speeds 3016.35, 4893.11 rpm could"),
        ("the speed range 0-1361.36 rad/s: they", "rpm", "the speed range 0-13000 rpm: they"),
        # rpm beside rad/s is dropped once the speed itself is in rpm
        ("at 2574.91 rad/s (24589 rpm), log dec", "rpm", "at 24588.6 rpm, log dec"),
        # 1 Hz = 2 pi rad/s
        ("near 628.319 rad/s", "Hz", "near 100 Hz"),
        # not speeds: unchanged
        ("q_A = 5e6 N/m at x = 0.5 m", "rpm", "q_A = 5e6 N/m at x = 0.5 m"),
        ("from 830.096 to 1361.36 rad/s", "rad/s", "from 830.096 to 1361.36 rad/s"),
    ],
)
def test_speeds_in_a_sentence_in_the_chosen_unit(text, spec, expected):
    assert parse_units(spec).in_text(text) == expected
