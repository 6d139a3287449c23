"""Nothing beyond the speed range drives the report: modes beyond it are listed in the
critical speeds table only, marked; headlines, orbits, mode shapes and stresses stay in it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.machine import Machine
from rotorbeam.report import collect, tables
from rotorbeam.report.html import highlights
from rotorbeam.report.steps import operating_stress

from conftest import EXAMPLES, read_with

TOP = 1000.0  # rad/s: the paper rotor's first forward critical (~440) is below, others not


@pytest.fixture(scope="module")
def data():
    rotor, options = read_with(
        EXAMPLES / "kandouci2024.toml", speed_points=40, modes=3, speed_range=(0.0, TOP)
    )
    return collect(rotor, options, campbell_points=5)


def test_modes_beyond_the_range_are_in_the_table_only_and_marked(data):
    forward = data.critical.forward
    assert np.sum(forward > TOP) >= 1 and np.sum(forward <= TOP) >= 1  # the case at hand
    assert all(item.speed <= TOP for item in data.near)  # shaft response and stresses
    assert len(data.near) == int(np.sum(forward <= TOP))
    assert all(mode.speed <= TOP for mode in data.modes)  # mode shapes
    table = tables(data)["critical_speeds"]
    where = table.columns.index("note")
    speed = table.columns.index("critical speed [rad/s]")
    for row in table.rows:
        beyond = row[speed] > TOP
        assert row[where].startswith("beyond the speed range: here only") is beyond
    assert "listed here only" in table.note
    cards = {what: value for what, value, _ in highlights(data)}
    first = float(forward[forward <= TOP][0])
    assert cards["first forward critical speed"].startswith(f"{first:.6g} rad/s")
    assert any("critical speeds table only" in note for note in data.notes)


def test_no_headline_when_every_mode_lies_beyond(data):
    low = replace(data, options=replace(data.options, speed_range=(0.0, 100.0)))
    cards = {what: value for what, value, _ in highlights(low)}
    text = cards["first forward critical speed"]
    assert text.startswith("none up to 100 rad/s") and "lies beyond it" in text


def test_a_machine_sets_the_default_range_to_1_25_trip():
    rotor, options = read_with(EXAMPLES / "kandouci2024_c2000.toml", speed_points=30, modes=2)
    machine = Machine(min_speed=300.0, mcs=400.0, trip=440.0)
    rotor = replace(rotor, machine=machine)
    options = replace(options, speed_range=None)  # the default range
    data = collect(rotor, options, campbell_points=4)
    assert data.options.speed_range == (0.0, 1.25 * 440.0)  # not 1.25 x the highest mode
    assert all(item.speed <= 550.0 for item in data.near)


def test_an_overdamped_critical_speed_is_marked_critically_damped(data):
    from rotorbeam.analysis.campbell import Crossing

    # API 684: AF < 2.5 is critically damped; AF ~ pi / log dec, so log dec > pi / 2.5.
    assert Crossing(0, "forward", 500.0, 7.4).critically_damped  # AF ~ 0.42
    assert not Crossing(0, "forward", 500.0, 1.2).critically_damped  # AF ~ 2.6
    decs = data.critical.forward_log_dec.copy()
    decs[0] = 7.4
    heavy = replace(data, critical=replace(data.critical, forward_log_dec=decs))
    table = tables(heavy)["critical_speeds"]
    note = table.columns.index("note")
    first = next(row for row in table.rows if row[0] == "forward" and row[1] == 1)
    assert first[note] == (
        "API 684: critically damped (AF ~ pi / log dec = 0.42 < 2.5): no separation margin required"
    )
    assert all("critically damped" not in row[note] for row in table.rows if row is not first)


def test_the_headline_passes_over_critically_damped_modes(data):
    # API 684 2.8.1: a mode with AF < 2.5 (log dec > pi / 2.5) needs no separation
    # margin: the headline is the first forward critical speed that does, the critically
    # damped ones below it said beside it; with none that does, none is the headline.
    forward = data.critical.forward
    decs = data.critical.forward_log_dec.copy()
    decs[0] = 7.4  # the first in range made critically damped
    heavy = replace(data, critical=replace(data.critical, forward_log_dec=decs))
    text = {what: value for what, value, _ in highlights(heavy)}["first forward critical speed"]
    second = float(forward[1])
    if second <= TOP:
        assert text.startswith(f"{second:.6g} rad/s")
    else:
        assert text.startswith(f"none that needs a separation margin up to {TOP:g} rad/s")
    assert "1 critically damped" in text and f"{float(forward[0]):.6g} rad/s" in text


def test_the_stress_headline_is_where_the_shaft_is_loaded(data):
    # A critically damped mode is no resonance: the stresses near it are not where the
    # machine is loaded (the steam turbine's journal modes near 390 rpm gave 1e-4 MPa).
    # The headline takes the largest of the stresses near the critical speeds that are
    # not critically damped and at the top of the operating range; near critically
    # damped ones only when there is nothing else, and then says so. The operating
    # stress is checked against rb.shaft_stresses at that speed (the public analysis).
    rotor = data.rotor
    options = replace(data.options, operating_range=(300.0, 800.0))
    top = operating_stress(rotor, options)
    assert top is not None and top.speed == 800.0
    assert top.stress.max_reduced == pytest.approx(
        rb.shaft_stresses(rotor, 800.0).max_reduced, rel=1e-12
    )

    def card(d) -> str:
        return {what: value for what, value, _ in highlights(d)}["largest reduced stress"]

    decs = data.critical.forward_log_dec.copy()
    decs[0] = 7.4  # F1, the only forward critical speed in range, critically damped
    heavy = replace(data, critical=replace(data.critical, forward_log_dec=decs))
    assert "critically damped" in card(heavy) and "near F1" in card(heavy)
    served = replace(heavy, operating_stress=top)
    assert card(served).startswith(f"{top.stress.max_reduced / 1e6:.4g} MPa")
    assert "at the top of the operating range, 800 rad/s" in card(served)
    # Not critically damped: F1's resonance loads the shaft more than 800 rad/s does.
    near = data.near[0].stress.max_reduced
    assert near > top.stress.max_reduced
    assert card(replace(data, operating_stress=top)).startswith(f"{near / 1e6:.4g} MPa")
