"""Report options (rotorbeam.report_options, rotorbeam.model_file): beside the rotor, not in it.

No number is computed here: the checks are that the options read from a model file are
those written, that they survive dump_model and read_model unchanged (exact equality of
the floats: the writer uses repr), and that the rotor carries none of them.
"""

from __future__ import annotations

import dataclasses
import tomllib

import pytest

import rotorbeam as rb
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.model_file import check_on_shaft
from rotorbeam.report import collect

from conftest import EXAMPLES


def test_the_rotor_carries_no_report_option():
    fields = {f.name for f in dataclasses.fields(rb.Rotor)}
    assert not fields & {f.name for f in dataclasses.fields(rb.ReportOptions)}
    assert "analysis" not in fields


def test_a_model_file_gives_the_rotor_and_its_options():
    model = rb.read_model(EXAMPLES / "kandouci2024.toml")
    assert model.rotor == rb.load_model(EXAMPLES / "kandouci2024.toml")
    # examples/kandouci2024.toml: [analysis] speed_range = [0.0, 4000.0], as written.
    assert model.options.speed_range == (0.0, 4000.0)
    assert rb.ReportOptions().speed_range is None  # the defaults: none given


def test_dump_model_writes_the_options_back(tmp_path):
    request = FrfRequest(0.6, (0.1, 1.0), speed=300.0, frequency_range=(0.0, 600.0))
    options = rb.ReportOptions(
        speed_range=(0.0, 1500.0),
        speed_points=300,
        modes=3,
        operating_range=(300.0, 350.0),
        allowable_stress=2.5e8,
        units="rpm,um,pk-pk",
        frf=(request,),
    )
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    text = rb.dump_model(rotor, options)
    assert "[analysis]" in text and "[[frf]]" in text
    again = rb.parse_model_file(tomllib.loads(text))
    assert again.rotor == rotor and again.options == options
    # A ModelFile writes its own options; a rotor alone writes none.
    assert rb.dump_model(again) == text
    assert "[analysis]" not in rb.dump_model(rotor)


def test_updated_keeps_what_is_not_given():
    options = rb.ReportOptions(speed_points=300, modes=3)
    assert options.updated(modes=None, speed_points=None) is options
    assert options.updated(modes=2) == rb.ReportOptions(speed_points=300, modes=2)
    with pytest.raises(rb.RotorbeamError, match="modes = 0: must be an integer from 1 to 100"):
        options.updated(modes=0)


def test_an_frf_off_the_shaft_is_refused_beside_the_rotor():
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")  # 1.2 m long
    off = rb.ReportOptions(frf=(FrfRequest(0.5, (0.1, 2.0)),))
    message = r"frf\[1\]\.outputs\[2\] = 2.0: is off the shaft, which runs from 0 to 1.2 m"
    with pytest.raises(rb.RotorbeamError, match=message):
        rb.ModelFile(rotor, off)
    with pytest.raises(rb.RotorbeamError, match=message):
        check_on_shaft(off, rotor)
    with pytest.raises(rb.RotorbeamError, match=message):
        collect(rotor, off)  # before any analysis runs
