"""``--units``: tables in the chosen units, values equal to the SI JSON times the factor;
JSON unchanged; progress lines only on a terminal and never with ``--quiet``."""

from __future__ import annotations

import io
import json
import math
from dataclasses import replace

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.cli import main
from rotorbeam.cli.common import ProgressLine

from conftest import EXAMPLES

MODEL = str(EXAMPLES / "kandouci2024.toml")
SMALL = str(EXAMPLES / "friswell_5_9_1.toml")
# Tables print 6 significant digits ("%.6g"): a printed value is within half a unit
# of the 6th digit, 5e-6 relative, of the converted SI value.
PRINTED = 5e-6
RPM = 2 * math.pi / 60  # rad/s per rpm, by hand


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def columns(out: str, title_lines: int = 1) -> dict[str, list[str]]:
    """The table under ``title_lines`` lines of ``out``, by header (cut at the dashes)."""
    lines = out.splitlines()[title_lines:]
    header, dashes, body = lines[0], lines[1], []
    for line in lines[2:]:
        if len(line) != len(dashes):  # every row is as wide as the dashes
            break
        body.append(line)
    spans, start = [], 0
    for dash in dashes.split("  "):
        spans.append((start, start + len(dash)))
        start += len(dash) + 2
    return {header[a:b].strip(): [row[a:b].strip() for row in body] for a, b in spans}


def test_response_table_in_rpm_um_peak_to_peak_degrees(capsys):
    base = ["response", MODEL, "--speeds", "300:500:5", "--at", "0.1"]
    _, out, _ = run(capsys, *base, "--json")
    document = json.loads(out)
    status, out, _ = run(capsys, *base, "--units", "rpm,um,pk-pk")
    assert status == 0
    table = columns(out)
    assert list(table) == ["speed [rpm]", "|W| [um pk-pk]", "phase [deg]"]
    # Hand factors: 1 rpm = 2 pi / 60 rad/s, 1 um = 1e-6 m, pk-pk = 2 x 0-pk, 1 deg = pi/180.
    expected = {
        "speed [rpm]": np.array(document["speed"]) / RPM,
        "|W| [um pk-pk]": 2 * np.array(document["amplitude"]) / 1e-6,
        "phase [deg]": np.array(document["phase"]) * 180 / math.pi,
    }
    for header, values in expected.items():
        shown = np.array([float(v) for v in table[header]])
        np.testing.assert_allclose(shown, values, rtol=PRINTED, atol=1e-9)


def test_units_change_no_json(capsys):
    base = ["response", MODEL, "--speeds", "300:500:3", "--at", "0.1", "--json"]
    _, plain, _ = run(capsys, *base)
    _, chosen, _ = run(capsys, *base, "--units", "Hz,mil,pk-pk,rad")
    assert chosen == plain
    assert json.loads(chosen)["units"]["amplitude"] == "m"  # SI, 0-pk (docs/results.md)


def test_critical_speeds_in_hz(capsys):
    _, out, _ = run(capsys, "critical-speeds", MODEL, "--count", "2", "--json")
    document = json.loads(out)
    _, out, _ = run(capsys, "critical-speeds", MODEL, "--count", "2", "--units", "Hz")
    table = columns(out)
    assert "speed [Hz]" in table and "speed [rad/s]" not in table
    shown = np.array([float(v) for v in table["speed [Hz]"]])
    si = np.array(document["critical_speed"][0] + document["critical_speed"][1])
    np.testing.assert_allclose(shown, si / (2 * math.pi), rtol=PRINTED)


def test_peaks_amplitude_in_mil(capsys):
    base = ["peaks", MODEL, "--at", "0.2", "--count", "1"]
    _, out, _ = run(capsys, *base, "--json")
    document = json.loads(out)
    _, out, _ = run(capsys, *base, "--units", "mil,rpm")
    table = columns(out)
    assert "amplitude [mil 0-pk]" in table and "N1 [rpm]" in table
    shown = np.array([float(v) for v in table["amplitude [mil 0-pk]"]])
    si = np.array(document["amplitude"])
    np.testing.assert_allclose(shown, si / 25.4e-6, rtol=PRINTED)


def test_campbell_in_rpm_and_the_model_default(capsys, tmp_path):
    base = ["campbell", SMALL, "--speeds", "0:800:3", "--count", "1"]
    _, out, _ = run(capsys, *base, "--json")
    document = json.loads(out)
    _, out, _ = run(capsys, *base, "--units", "rpm")
    table = columns(out)
    assert list(table)[:2] == ["speed [rpm]", "F1 [rpm]"]
    shown = np.array([float(v) for v in table["F1 [rpm]"]])
    first = document["direction"].index("forward")
    forward = np.array(document["frequency"])[:, first]
    np.testing.assert_allclose(shown, forward / RPM, rtol=PRINTED)
    # The model's [analysis] units are the default of the tables.
    small = rb.read_model(SMALL)
    model = tmp_path / "model.toml"
    model.write_text(rb.dump_model(small.rotor, replace(small.options, units="rpm")))
    status, out, _ = run(capsys, "campbell", str(model), "--speeds", "0:800:3", "--count", "1")
    assert status == 0
    assert out == run(capsys, *base, "--units", "rpm")[1]


def test_bad_units_are_one_error_line(capsys):
    status, out, err = run(capsys, "critical-speeds", MODEL, "--units", "rpm,inch")
    assert status == 2 and out == ""
    assert err.startswith("error: --units = 'rpm,inch': unknown unit 'inch'; allowed:")


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


class _Args:
    quiet = False


def test_progress_line_on_a_terminal_only_and_never_quiet(monkeypatch):
    monkeypatch.setattr("rotorbeam.progress.REDRAW_INTERVAL", 0.0)  # draw every step
    terminal = _Terminal()
    with ProgressLine(_Args(), "report", stream=terminal) as line:
        line("critical speeds", 0.25)
        assert line.line.text().startswith("report: critical speeds: 25/100 (25%)")
    assert "report: critical speeds: 25/100" in terminal.getvalue()
    assert terminal.getvalue().endswith("\r")  # the line is cleared
    pipe = io.StringIO()
    with ProgressLine(_Args(), "report", stream=pipe) as line:
        line("critical speeds", 0.5)
    assert pipe.getvalue() == ""
    quiet = _Args()
    quiet.quiet = True
    terminal = _Terminal()
    with ProgressLine(quiet, "report", stream=terminal) as line:
        line("critical speeds", 0.5)
    assert terminal.getvalue() == ""


@pytest.mark.parametrize("command", ["campbell", "ucs", "stability", "report"])
def test_long_commands_take_quiet(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "--quiet" in capsys.readouterr().out


# --- quantity options with unit strings ---------------------------------------------


def test_speed_options_take_unit_strings():
    from rotorbeam.cli.common import parse_speed, parse_speeds

    rpm = 2 * math.pi / 60  # rad/s per rpm, by hand
    assert parse_speed("9000 rpm", False) == pytest.approx(9000 * rpm, rel=1e-15)
    assert parse_speed("150 Hz", False) == pytest.approx(300 * math.pi, rel=1e-15)
    assert parse_speed("9000", True) == pytest.approx(9000 * rpm, rel=1e-15)  # --rpm: bare
    assert parse_speed("9000 rpm", True) == pytest.approx(9000 * rpm, rel=1e-15)  # unit wins
    np.testing.assert_allclose(
        parse_speeds("0:13000:14 rpm", False), np.linspace(0, 13000, 14) * rpm, rtol=1e-15
    )
    np.testing.assert_allclose(
        parse_speeds("100,200,300 rpm", False), np.array([100, 200, 300]) * rpm, rtol=1e-15
    )
    np.testing.assert_allclose(
        parse_speeds("9000 rpm, 150 Hz", False), [9000 * rpm, 300 * math.pi], rtol=1e-15
    )
    np.testing.assert_array_equal(parse_speeds("0:1000:3", False), [0.0, 500.0, 1000.0])


def test_a_position_takes_a_unit_string_and_errors_echo_what_was_written():
    from rotorbeam.cli.common import parse_lengths, parse_speeds

    assert parse_lengths("505 mm") == [pytest.approx(0.505, rel=1e-15)]
    assert parse_lengths("100, 250 mm") == [pytest.approx(0.1), pytest.approx(0.25)]
    with pytest.raises(rb.RotorbeamError, match=r"^--at '5 kg': the unit 'kg' is a mass"):
        parse_lengths("5 kg")
    with pytest.raises(rb.RotorbeamError, match=r"^--speeds '0:9000:x4 rpm': give START"):
        parse_speeds("0:9000:x4 rpm", False)


def test_a_bare_speed_far_beyond_the_range_warns(capsys, tmp_path):
    # The model's speed range ends at 4000 rad/s: a bare 9000 (rad/s) is more than 3x
    # that; "9000 rpm" (942 rad/s) and a bare 3000 are not.
    status, out, err = run(capsys, "whirl", MODEL, "--speed", "90000", "--count", "1")
    assert status == 0
    assert "--speed '90000': a bare number is rad/s" in err
    assert "write the unit if another was meant, e.g. '90000 rpm'" in err
    for speed in ("9000 rpm", "3000"):
        status, out, err = run(capsys, "whirl", MODEL, "--speed", speed, "--count", "1")
        assert status == 0 and "a bare number is rad/s" not in err
    status, out, err = run(
        capsys, "response", MODEL, "--speeds", "0:3000:4 rpm", "--at", "100 mm", "--json"
    )
    document = json.loads(out)
    np.testing.assert_allclose(document["speed"], np.linspace(0, 3000, 4) * RPM, rtol=1e-15)
    assert document["x"] == pytest.approx(0.1, rel=1e-15)
