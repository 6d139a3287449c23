"""The ``[machine]`` table: read by the loader, validated at load, carried by the rotor,
round-tripped by dump_model."""

from __future__ import annotations

import tomllib

import pytest

import rotorbeam as rb
from rotorbeam.machine import Machine, Stage

from conftest import EXAMPLES

BASE = (EXAMPLES / "kandouci2024_c2000.toml").read_text()
MACHINE = """

[machine]
min_speed = 600.0
mcs = 900.0
trip = 945.0
kind = "centrifugal-compressor"
probes = [0.1, 0.6]
journal_loads = [150.0, 160.0, 170.0]

[[machine.clearances]]
x = 0.6
diametral = 3e-4
name = "eye seal"

[[machine.stages]]
x = 0.6
power = 2000.0
diameter = 0.2
height = 0.01
density_ratio = 1.3

[[machine.stages]]
x = 0.9
power = 1000.0
diameter = 0.2
height = 0.01
kind = "turbine"
"""


def parse(text: str) -> rb.Rotor:
    return rb.parse_model(tomllib.loads(text))


def test_loader_reads_the_machine_table():
    rotor = parse(BASE + MACHINE)
    machine = rotor.machine
    assert isinstance(machine, Machine)
    assert (machine.min_speed, machine.mcs, machine.trip) == (600.0, 900.0, 945.0)
    assert machine.probes == (0.1, 0.6) and machine.journal_loads == (150.0, 160.0, 170.0)
    assert machine.clearances[0].name == "eye seal" and machine.clearances[0].diametral == 3e-4
    assert machine.stages[1] == Stage(
        x=0.9, power=1000.0, diameter=0.2, height=0.01, kind="turbine"
    )
    # Without the table, no machine; with it, the rest of the rotor is the same.
    plain = parse(BASE)
    assert plain.machine is None
    assert plain.segments == rotor.segments and plain.bearings == rotor.bearings


def test_dump_model_round_trips_the_machine():
    rotor = parse(BASE + MACHINE)
    again = parse(rb.dump_model(rotor))
    assert again == rotor
    assert again.machine == rotor.machine
    # A machine with only the required keys writes only those.
    small = parse(BASE + "\n[machine]\nmin_speed = 100.0\nmcs = 200.0\n")
    text = rb.dump_model(small)
    assert "[machine]" in text and "probes" not in text and "[[machine.stages]]" not in text
    assert parse(text) == small


@pytest.mark.parametrize(
    ("addition", "path"),
    [
        # Numbered from 1, as a person counts the [[machine.stages]] tables.
        (
            "\n[[machine.stages]]\nx = 0.5\npower = -1.0\ndiameter = 0.2\nheight = 0.01\n",
            "machine.stages[3].power",
        ),
        ("\n[[machine.clearances]]\nx = 0.5\ndiametral = 0.0\n", "machine.clearances[2].diametral"),
        ("\n[[machine.clearances]]\nx = 5.0\ndiametral = 1e-4\n", "machine.clearances[2].x"),
    ],
)
def test_errors_name_the_field_from_one(addition, path):
    with pytest.raises(rb.RotorbeamError) as error:
        parse(BASE + MACHINE + addition)
    assert error.value.path == path
    assert path in str(error.value)


def test_machine_positions_and_loads_checked_against_the_rotor():
    # The shaft is 1.2 m long: a probe at 2 m is off it.
    bad = BASE + MACHINE.replace("probes = [0.1, 0.6]", "probes = [0.1, 2.0]")
    with pytest.raises(rb.RotorbeamError, match=r"machine\.probes\[2\].*off the shaft"):
        parse(bad)
    # Three bearings: two journal loads are refused, naming the count.
    bad = BASE + MACHINE.replace("[150.0, 160.0, 170.0]", "[150.0, 160.0]")
    with pytest.raises(rb.RotorbeamError, match=r"machine\.journal_loads.*3 bearings"):
        parse(bad)
    bad = BASE + MACHINE.replace("[150.0, 160.0, 170.0]", "[150.0, -1.0, 1.0]")
    with pytest.raises(rb.RotorbeamError, match=r"machine\.journal_loads\[2\]"):
        parse(bad)
    with pytest.raises(rb.RotorbeamError, match=r"machine\.trip.*>= mcs"):
        parse(BASE + MACHINE.replace("trip = 945.0", "trip = 800.0"))
    with pytest.raises(rb.RotorbeamError, match=r"machine\.mass.*unknown key"):
        parse(BASE + MACHINE.replace("kind = ", "mass = 1.0\nkind = "))


@pytest.mark.parametrize("kind", ["pump", "other"])
def test_machines_without_anticipated_cross_coupling_refuse_stages(kind):
    text = BASE + MACHINE.replace('kind = "centrifugal-compressor"', f'kind = "{kind}"')
    with pytest.raises(rb.RotorbeamError, match=rf"machine\.stages.*kind '{kind}'"):
        parse(text)
    without_stages = text[: text.index("[[machine.stages]]")]
    assert parse(without_stages).machine.kind == kind


def test_machine_kind_names_the_allowed_kinds():
    text = BASE + MACHINE.replace('"centrifugal-compressor"', '"centrifugal"')
    with pytest.raises(rb.RotorbeamError) as caught:
        parse(text)
    message = str(caught.value)
    assert "machine.kind" in message and "'centrifugal'" in message
    for kind in ("centrifugal-compressor", "axial-compressor", "turbine", "pump", "other"):
        assert repr(kind) in message
