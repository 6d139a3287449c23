"""The command line: the JSON contracts, tables for people, errors with a non-zero exit."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.cli import main

from conftest import EXAMPLES

MODEL = str(EXAMPLES / "kandouci2024.toml")


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_response_json_contract(capsys, paper_rotor):
    status, out, _ = run(
        capsys, "response", MODEL, "--speeds", "100:500:5", "--at", "0.1", "--json"
    )
    assert status == 0
    document = json.loads(out)
    assert {"speed", "x", "amplitude", "phase"} <= document.keys()
    assert document["units"]["speed"] == "rad/s"
    np.testing.assert_allclose(document["speed"], [100, 200, 300, 400, 500])
    assert document["x"] == 0.1
    expected = rb.unbalance_response(paper_rotor, document["speed"], at=[0.1])
    np.testing.assert_allclose(document["amplitude"], expected.amplitude[:, 0], rtol=1e-15)
    np.testing.assert_allclose(document["phase"], expected.phase[:, 0], rtol=1e-15)


def test_response_speed_list_and_rpm(capsys, paper_rotor):
    status, out, _ = run(
        capsys, "response", MODEL, "--speeds", "1000,3000", "--rpm", "--at", "0.6", "--json"
    )
    assert status == 0
    document = json.loads(out)
    np.testing.assert_allclose(document["speed"], np.array([1000, 3000]) * math.pi / 30)


def test_response_chain_solver_and_table(capsys):
    status, out, _ = run(
        capsys, "response", MODEL, "--speeds", "400:480:3", "--at", "0.1", "--solver", "chain"
    )
    assert status == 0
    # Phase in degrees for people; the amplitude says it is 0-peak.
    assert "speed [rad/s]" in out and "|W| [m 0-pk]" in out and "phase [deg]" in out
    assert len(out.strip().splitlines()) == 3 + 3


def test_stress_json_contract(capsys, paper_rotor):
    status, out, _ = run(capsys, "stress", MODEL, "--speed", "437.165", "--json")
    assert status == 0
    document = json.loads(out)
    keys = {
        "speed",
        "x",
        "deflection",
        "moment",
        "shear",
        "sigma",
        "tau",
        "reduced",
        "max_reduced",
        "x_max",
    }
    assert keys <= document.keys()
    expected = rb.shaft_stresses(paper_rotor, 437.165)
    np.testing.assert_allclose(document["reduced"], expected.reduced, rtol=1e-15)
    assert document["max_reduced"] == expected.max_reduced
    assert document["x_max"] == expected.x_max
    # Both sides of each station where something jumps: 0.1 m carries a disk.
    assert document["x"].count(0.1) == 2


def test_show_prints_stations_and_totals(capsys):
    status, out, _ = run(capsys, "show", MODEL)
    assert status == 0
    assert "length: 1.2 m" in out
    assert "disk 1" in out and "bearing 3" in out and "disk 0" not in out
    assert "fields: 6" in out


def test_show_prints_what_was_written_and_derived(capsys):
    status, out, _ = run(capsys, "show", str(EXAMPLES / "kandouci2024_units.toml"))
    assert status == 0
    disk = rb.load_model(EXAMPLES / "kandouci2024_units.toml").disks[0]
    # The disks in SI, then what the geometry and the g mm gave, then each field as written.
    assert f"disks[1]: mass = {disk.mass:.6g} kg, Jd = {disk.Jd:.6g} kg m^2, Jp = " in out
    assert "from hollow cylinder Do = 0.2 m, Di = 0.02 m (the shaft's diameter at x)" in out
    assert f"disks[1]: eccentricity = {disk.eccentricity:.6g} m, from unbalance U = 4.91e-06" in out
    assert "  segments[1].length         '100 mm' = 0.1 m\n" in out
    assert "  analysis.speed_range[2]    '38200 rpm' = 4000.294646 rad/s\n" in out  # 38200 pi/30
    status, out, _ = run(capsys, "show", MODEL)
    assert "written with units" not in out and "disks[1]:" not in out  # all SI


def test_show_prints_isotropic_bearings(capsys):
    status, out, err = run(capsys, "show", MODEL)
    assert status == 0 and err == ""
    section = out.split("\nbearings\n")[1].split("\n\nstations")[0].splitlines()
    rotor = rb.load_model(MODEL)
    k, c = rotor.bearings[0].k, rotor.bearings[0].c
    assert section[0] == "bearing 1 at x = 0 m: isotropic"
    assert section[1].split() == ["K", "[N/m]", f"{k:.5g}", "0"]
    assert section[2].split() == ["0", f"{k:.5g}"]
    assert section[3].split() == ["C", "[N", "s/m]", f"{c:.5g}", "0"]
    assert "anisotropic (K_c, C_c or M_c != 0: kyy != kzz or kyz != -kzy" in section[-2]
    assert section[-2].endswith(": none") and section[-1].endswith(": none")
    assert "see bearings" not in out


def test_show_prints_matrices_and_added_mass(capsys, tmp_path):
    text = (EXAMPLES / "kandouci2024.toml").read_text()
    head, first, *rest = text.split("[[bearings]]")
    assert "k = " in first
    anisotropic = (
        "\nx = 0.0\nkyy = 2e7\nkyz = 1e6\nkzy = -3e6\nkzz = 3e7\ncyy = 10\nczz = 0\n"
        "myy = 0\nmzz = 0.5\n\n"
    )
    path = tmp_path / "anisotropic.toml"
    path.write_text("[[bearings]]".join([head, anisotropic, *rest]))
    status, out, err = run(capsys, "show", str(path))
    assert status == 0 and err == ""
    lines = out.splitlines()
    start = lines.index("bearing 1 at x = 0 m: anisotropic, cross-coupled")
    assert [line.split() for line in lines[start + 1 : start + 7]] == [
        ["K", "[N/m]", "2e+07", "1e+06"],
        ["-3e+06", "3e+07"],
        ["C", "[N", "s/m]", "10", "0"],
        ["0", "0"],
        ["M", "[kg]", "0", "0"],
        ["0", "0.5"],
    ]
    assert "cross-coupled (kyz, kzy, cyz, czy, myz or mzy != 0): bearing 1" in out
    assert "kyz != -kzy, and the same for c, m): bearing 1\n" in out
    station = next(line for line in lines if line.endswith("bearing 1") and "see" in line)
    assert station.split()[2:6] == ["see", "bearings", "see", "bearings"]
    assert "see bearings: an anisotropic, cross-coupled, added-mass or speed-dependent" in out


def test_show_prints_speed_tables(capsys):
    model = EXAMPLES / "journal_bearing_compressor.toml"
    status, out, err = run(capsys, "show", str(model))
    assert status == 0
    assert err == ""  # no evaluation outside the tables
    rotor = rb.load_model(model)
    speeds, matrices = rotor.bearings[1].table()
    head = (
        f'bearing 2 "NDE journal" at x = 1.495 m: anisotropic, cross-coupled; speed table of '
        f"{speeds.size} rows, {speeds[0]:.6g} rad/s (2000 rpm) to {speeds[-1]:.6g} rad/s "
        "(14000 rpm) (PCHIP between rows, end rows held outside)"
    )
    lines = out.splitlines()
    start = lines.index(head)
    assert lines[start + 1] == f"  at {speeds[0]:.6g} rad/s (2000 rpm):"
    assert lines[start + 2].split()[2:] == [f"{v:.5g}" for v in matrices[0, 0, 0]]
    assert lines[start + 6] == f"  at {speeds[-1]:.6g} rad/s (14000 rpm):"
    assert lines[start + 8].split() == [f"{v:.5g}" for v in matrices[-1, 0, 1]]
    assert "cross-coupled (kyz, kzy, cyz, czy, myz or mzy != 0): bearing 1, bearing 2" in out


def test_bad_model_prints_error_and_fails(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((EXAMPLES / "kandouci2024.toml").read_text().replace("rho = 7900", "rho = -1"))
    status, out, err = run(capsys, "show", str(bad))
    assert status == 2
    assert err.strip() == "error: materials.steel.rho = -1: must lie in [1e-12, 1e+06] (in kg/m^3)"
    assert out == ""


def test_bad_speeds_fail(capsys):
    status, _, err = run(capsys, "response", MODEL, "--speeds", "0:10", "--at", "0.1")
    assert status == 2
    assert "START:STOP:N" in err


def test_chain_warning_reaches_stderr(capsys):
    status, _, err = run(
        capsys, "response", MODEL, "--speeds", "20000", "--at", "0.1", "--solver", "chain"
    )
    assert status in (0, 2)
    assert "chain" in err


def test_missing_arguments_exit_nonzero(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["response", MODEL])
    assert caught.value.code != 0


def test_critical_speeds_json_contract(capsys, paper_rotor):
    status, out, _ = run(capsys, "critical-speeds", MODEL, "--count", "3", "--json")
    assert status == 0
    document = json.loads(out)
    # The result's document (rotorbeam.results.document): critical_speed over
    # (direction, mode), one row a direction, null where a direction has fewer modes.
    assert document["direction"] == ["forward", "backward"]
    assert document["dims"]["critical_speed"] == ["direction", "mode"]
    assert document["units"]["critical_speed"] == "rad/s"
    assert document["units"]["log_dec"] == "1"
    forward, backward = document["critical_speed"]
    expected = rb.critical_speeds(paper_rotor, count=3)
    np.testing.assert_allclose(forward, expected.forward, rtol=1e-12)
    np.testing.assert_allclose(backward, expected.backward, rtol=1e-12)
    np.testing.assert_allclose(document["log_dec"][0], expected.forward_log_dec, rtol=1e-9)
    assert len(document["log_dec"][1]) == 3
    assert forward == sorted(forward)
    assert document["roots_found_forward"] == document["roots_expected_forward"] or (
        document["roots_expected_forward"] is None
    )


def test_critical_speeds_max_and_no_gyroscopic(capsys, paper_rotor):
    status, out, _ = run(
        capsys,
        "critical-speeds",
        str(EXAMPLES / "kandouci2024_k1e7.toml"),
        "--max",
        "1100",
        "--no-shaft-gyroscopic",
        "--json",
    )
    assert status == 0
    document = json.loads(out)
    assert document["shaft_gyroscopic"] is False
    assert "log_dec" not in document  # undamped
    forward, backward = document["critical_speed"]
    assert all(v <= 1100 for v in forward + backward if v is not None)
    undamped = rb.load_model(EXAMPLES / "kandouci2024_k1e7.toml").with_options(
        shaft_gyroscopic=False
    )
    expected = rb.critical_speeds(undamped, max_speed=1100.0)
    found = [v for v in forward if v is not None]  # null: padding past the last mode
    np.testing.assert_allclose(found, expected.forward, rtol=1e-12)


def test_whirl_json_contract(capsys):
    model = str(EXAMPLES / "friswell_5_9_5.toml")
    status, out, _ = run(
        capsys, "whirl", model, "--speed", "4000", "--rpm", "--count", "2", "--json"
    )
    assert status == 0
    document = json.loads(out)
    assert document["speed"] == pytest.approx(4000 * math.pi / 30)
    # The Whirl's document: each quantity over (direction, mode), one row a direction.
    assert document["direction"][:2] == ["forward", "backward"]
    assert document["dims"]["frequency"] == ["direction", "mode"]
    assert document["units"]["frequency"] == "rad/s" and document["units"]["log_dec"] == "1"
    for row in document["frequency"][:2]:
        assert len(row) == 2 and all(f > 0 for f in row)
    expected = rb.whirl_frequencies(rb.load_model(model), 4000 * math.pi / 30, count=2)
    np.testing.assert_allclose(document["frequency"][0], expected.forward.frequency)
    np.testing.assert_allclose(document["log_dec"][1], expected.backward.log_dec)
    assert document["roots_found"] == document["roots_expected"]


def test_campbell_and_modes_json(capsys):
    model = str(EXAMPLES / "friswell_5_9_1.toml")
    status, out, _ = run(capsys, "campbell", model, "--speeds", "0:600:7", "--count", "2", "--json")
    assert status == 0
    document = json.loads(out)
    assert len(document["speed"]) == 7 and document["branch"] == [1, 2, 3, 4]
    assert document["dims"]["frequency"] == ["speed", "branch"]
    assert set(document["direction"]) == {"forward", "backward"}
    assert document["crossing_speed"] and document["units"]["crossing_speed"] == "rad/s"
    status, out, _ = run(capsys, "modes", model, "--count", "2", "--json")
    assert status == 0
    document = json.loads(out)
    assert document["method"] == "svd"
    modes = document["modes"]  # each a ModeShape's own document
    assert [m["direction"] for m in modes] == ["forward", "forward", "backward", "backward"]
    for mode in modes:
        amplitude = np.hypot(mode["W_real"], mode["W_imag"])
        assert amplitude.max() == pytest.approx(1.0)


# --- the one rule at the boundary: one `error:` line, no traceback -------------------


def error_lines(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("error:")]


def test_version(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["--version"])
    assert caught.value.code == 0
    out = capsys.readouterr().out
    assert out.strip() == f"rotorbeam {rb.__version__}"


def test_unexpected_failure_is_one_line_and_debug_shows_traceback(capsys, monkeypatch):
    import rotorbeam.cli.common
    import rotorbeam.cli.show

    def broken(path):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(rotorbeam.cli.common, "read_model", broken)
    monkeypatch.setattr(rotorbeam.cli.show, "read_model", broken)  # what show reads with
    status, out, err = run(capsys, "show", MODEL)
    assert status == 1 and out == ""
    assert len(err.splitlines()) == 1
    assert err.startswith("error: internal error (ZeroDivisionError: float division by zero)")
    assert "--debug" in err and "Traceback" not in err
    for args in (["--debug", "show", MODEL], ["show", MODEL, "--debug"]):
        status, _, err = run(capsys, *args)
        assert status == 1
        assert "Traceback" in err and "ZeroDivisionError" in err
        assert len(error_lines(err)) == 1


def test_usage_error_is_one_line(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["response", MODEL, "--speeds", "0:1:2"])
    assert caught.value.code == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [
        "error: rotorbeam response: the following arguments are required: --at "
        "(see rotorbeam response --help)"
    ]


def test_os_error_is_one_line(capsys, monkeypatch):
    import rotorbeam.cli.common
    import rotorbeam.cli.show

    def denied(path):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(rotorbeam.cli.common, "read_model", denied)
    monkeypatch.setattr(rotorbeam.cli.show, "read_model", denied)  # what show reads with
    status, _, err = run(capsys, "show", MODEL)
    assert status == 1
    assert err.splitlines() == [f"error: {MODEL}: Permission denied"]


def test_report_into_a_file_is_refused(capsys, tmp_path):
    existing = tmp_path / "report.html"
    existing.write_text("not a folder")
    status, out, err = run(capsys, "report", MODEL, "-o", str(existing))
    assert status == 2 and out == ""
    assert err.splitlines() == [
        f"error: -o {existing}: is a file, not a folder; give a folder for the report"
    ]
    status, _, err = run(capsys, "report", MODEL, "-o", str(existing / "sub"))
    assert status == 2
    assert err.splitlines() == [
        f"error: -o {existing / 'sub'}: {existing} is a file, not a folder; give a folder "
        "for the report"
    ]


def test_position_off_the_shaft_prints_a_plain_number(capsys):
    status, _, err = run(capsys, "response", MODEL, "--speeds", "100", "--at", "5.0")
    assert status == 2
    assert err.splitlines() == [
        "error: position x = 5.0 m is off the shaft, which runs from 0 to 1.2 m"
    ]


def test_numpy_values_are_shown_plain():
    with pytest.raises(rb.RotorbeamError) as caught:
        rb.Disk(x=np.float64(0.1), mass=np.float64(-1.0))
    assert str(caught.value) == "mass = -1.0: must lie in [0, 1e+09] (in kg)"
    with pytest.raises(rb.RotorbeamError, match=r"^count = -1:"):
        rb.critical_speeds(rb.load_model(MODEL), count=np.int64(-1))


class _ClosedPipe:
    """A stdout whose reader has gone away."""

    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")

    def flush(self) -> None:
        raise BrokenPipeError(32, "Broken pipe")


def test_broken_pipe_ends_quietly(capsys, monkeypatch):
    monkeypatch.setattr("sys.stdout", _ClosedPipe())
    status = main(["show", MODEL])
    assert status == 141
    assert capsys.readouterr().err == ""


def test_piped_into_head_subprocess():
    import subprocess
    import sys

    command = [sys.executable, "-m", "rotorbeam.cli", "response", MODEL]
    command += ["--speeds", "0:4000:4000", "--at", "0.1"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = process.stdout.readline()
    process.stdout.close()  # what `| head -1` does
    err = process.stderr.read().decode()
    process.stderr.close()
    status = process.wait(timeout=120)
    assert first.startswith(b"unbalance response")
    assert "Traceback" not in err and "BrokenPipeError" not in err
    assert status in (0, 141)


def test_the_command_exits_with_the_status_of_main_and_freezes_the_collector(monkeypatch):
    import gc

    from rotorbeam.cli import entry

    monkeypatch.setattr(entry, "main", lambda: 2)
    try:
        with pytest.raises(SystemExit) as exit:
            entry.console()
        assert exit.value.code == 2
        assert gc.get_freeze_count() > 0  # the exit's collections have nothing to scan
    finally:
        gc.unfreeze()


def test_python_m_rotorbeam_cli_exits_with_the_status(tmp_path):
    import subprocess
    import sys

    command = [sys.executable, "-m", "rotorbeam.cli", "show"]
    missing = subprocess.run(
        [*command, str(tmp_path / "missing.toml")], capture_output=True, text=True
    )
    assert missing.returncode == 2
    assert missing.stderr.startswith("error: ") and "missing.toml" in missing.stderr
    shown = subprocess.run([*command, MODEL], capture_output=True, text=True)
    assert shown.returncode == 0 and "segments" in shown.stdout


def test_warnings_are_one_line_each(capsys, tmp_path):
    from test_io import BASE, millimetres

    path = tmp_path / "mm.toml"
    path.write_text(millimetres(BASE))
    status, out, err = run(capsys, "show", str(path))
    assert status == 0 and "segments" in out
    lines = err.splitlines()
    assert len(lines) == 3 and all(line.startswith("warning: ") for line in lines)
    assert lines[0] == (
        "warning: the shaft is 1000 m long (over 100 m): lengths are in m; were they given in mm?"
    )


def test_response_without_unbalance_warns(capsys, tmp_path):
    path = tmp_path / "balanced.toml"
    path.write_text((EXAMPLES / "kandouci2024.toml").read_text().replace("eccentricity", "# e"))
    status, out, err = run(capsys, "response", str(path), "--speeds", "100", "--at", "0.1")
    assert status == 0 and out
    assert err.splitlines() == [
        "warning: no disk has an eccentricity: the response is zero everywhere"
    ]


def test_timeout_stops_a_command_with_one_error_line(capsys, monkeypatch):
    import time

    import rotorbeam.cli.common
    import rotorbeam.cli.show

    def slow(path):  # stands for a search that runs too long
        time.sleep(5.0)
        raise AssertionError("the time limit did not stop the command")

    monkeypatch.setattr(rotorbeam.cli.common, "read_model", slow)
    monkeypatch.setattr(rotorbeam.cli.show, "read_model", slow)
    started = time.perf_counter()
    for args in (["--timeout", "0.2", "show", MODEL], ["show", MODEL, "--timeout", "0.2"]):
        status, out, err = run(capsys, *args)
        assert status == 124 and out == ""
        assert err.splitlines() == [
            "error: show did not finish within 0.2 s (--timeout): ask for fewer speeds, "
            "modes or samples, or a longer --timeout"
        ]
    assert time.perf_counter() - started < 4.0  # both stopped long before the sleep ended


def test_timeout_must_be_a_number_of_seconds(capsys):
    for value in ("-1", "nan", "soon"):
        with pytest.raises(SystemExit) as caught:
            main(["show", MODEL, "--timeout", value])
        assert caught.value.code == 2
        assert "give a number of seconds >= 0" in capsys.readouterr().err


def test_timeout_zero_means_no_limit(capsys):
    status, out, _ = run(capsys, "show", MODEL, "--timeout", "0")
    assert status == 0 and out


def test_show_prints_the_machine_table(capsys):
    status, out, _ = run(capsys, "show", str(EXAMPLES / "compressor_6stage.toml"))
    assert status == 0
    section = out[out.index("machine (for the API 684 / 617 checks)") : out.index("stations")]
    machine = rb.load_model(EXAMPLES / "compressor_6stage.toml").machine
    assert f"kind: {machine.kind}" in section
    # 11500 rpm as the file gives it, with its value in rad/s (2 pi / 60 rad/s per rpm).
    assert f"MCS: {machine.mcs:.6g} rad/s ({machine.mcs * 60 / (2 * math.pi):.6g} rpm)" in section
    assert section.count("gas seal") == 2 and "diametral [um]" in section
    assert [line.split()[0] for line in section.splitlines() if "centrifugal-compressor" in line][
        1:
    ] == [str(i) for i in range(1, len(machine.stages) + 1)]


def test_overdamped_roots_are_given_as_re_s_that_says_they_decay(capsys):
    # The turbine's film damping makes two roots non-oscillating at the MCS.
    model = str(EXAMPLES / "steam_turbine.toml")
    status, out, _ = run(capsys, "whirl", model, "--speed", "9450 rpm", "--count", "2")
    assert status == 0
    status, text, _ = run(capsys, "whirl", model, "--speed", "9450 rpm", "--count", "2", "--json")
    rates = json.loads(text)["overdamped_decay_rate"]
    assert rates and all(r < 0 for r in rates)  # Re s < 0: decaying, as the line says
    line = next(x for x in out.splitlines() if x.startswith("overdamped"))
    assert "Re s [1/s] (< 0: they decay)" in line
    shown = [float(v) for v in line.rsplit("decay): ", 1)[1].split(", ")]
    np.testing.assert_allclose(shown, rates, rtol=5e-6)  # six digits printed


def test_critical_speeds_marks_the_critically_damped(capsys):
    # API 684 2.8.1: AF < 2.5 needs no separation margin; with AF ~ pi / log dec that is
    # a log decrement above pi / 2.5. The steam turbine to 15000 rpm has the journals'
    # two heavily damped modes (log dec 7.8) and lightly damped ones; each row is marked
    # exactly when the JSON of the same command gives a log decrement above pi / 2.5.
    model = str(EXAMPLES / "steam_turbine.toml")
    options = ("critical-speeds", model, "--max", "15000 rpm")
    status, out, _ = run(capsys, *options)
    assert status == 0
    lines = [line for line in out.splitlines()[3:] if line.strip()]
    rows = [line.split() for line in lines if not line.startswith("beyond:")]
    # The speed range column (the file's 0-13000 rpm): "beyond" on the rows above it.
    beyond = [row[-1] == "beyond" for row in rows]
    rows = [row[:-1] if far else row for row, far in zip(rows, beyond, strict=True)]
    status, text, _ = run(capsys, *options, "--json")
    doc = json.loads(text)
    decs = [d for part in doc["log_dec"] for d in part if d is not None]
    speeds = [v for part in doc["critical_speed"] for v in part if v is not None]
    assert len(rows) == len(decs) and any(d > math.pi / 2.5 for d in decs)
    assert beyond == [v > 13000 * math.pi / 30 for v in speeds]
    for row, dec in zip(rows, decs, strict=True):
        assert (row[-2:] == ["critically", "damped"]) == (dec > math.pi / 2.5), row


def test_speeds_default_to_the_models_speed_range(capsys, tmp_path):
    # Without --speeds: campbell takes 50 speeds over [analysis] speed_range (the
    # file's 0 to 1000 rad/s), response its speed_points; a model without a speed
    # range is refused naming --speeds and what to give.
    model = str(EXAMPLES / "friswell_5_9_1.toml")
    status, out, _ = run(capsys, "campbell", model, "--count", "2", "--json")
    assert status == 0
    np.testing.assert_allclose(json.loads(out)["speed"], np.linspace(0.0, 1000.0, 50))
    options = rb.read_model(model).options
    status, out, _ = run(capsys, "response", model, "--at", "0.5", "--json")
    assert status == 0
    speeds = json.loads(out)["speed"]
    np.testing.assert_allclose(speeds, np.linspace(0.0, 1000.0, options.speed_points))
    text = (EXAMPLES / "friswell_5_9_1.toml").read_text()
    bare = tmp_path / "no_range.toml"
    bare.write_text(text.replace("speed_range = [0.0, 1000.0]\n", ""))
    status, _, err = run(capsys, "campbell", str(bare))
    assert status != 0
    assert "--speeds: not given" in err and "speed_range" in err


def test_a_bearing_tables_range_is_one_warning_over_the_whole_command(capsys):
    # api684 on the turbine runs several analyses, each of which leaves the journals'
    # tables (500 to 14000 rpm) at other speeds; the command says so once per bearing,
    # with every speed that left it (the widest spans), on stderr and in the JSON.
    model = str(EXAMPLES / "steam_turbine.toml")
    status, _, err = run(capsys, "api684", model)
    assert status == 0
    lines = [line for line in err.splitlines() if "outside its coefficient table" in line]
    assert [line.split(":")[1].strip() for line in lines] == ["DE journal", "NDE journal"]
    assert all("(0 to " in line and "rpm above it" in line for line in lines)
    status, out, _ = run(capsys, "api684", model, "--json")
    texts = [w for w in json.loads(out)["warnings"] if "outside its coefficient table" in w]
    assert len(texts) == 2


def test_critical_speeds_beyond_the_speed_range_are_marked(capsys):
    # The turbine's lowest 4 + 4 reach 45 859 rpm, beyond its [analysis] speed range (to
    # 13 000 rpm, 1.25 x trip), where the journals' tables hold their end rows: those
    # rows say "beyond" (as the report's table does), exactly where the JSON of the same
    # command is above 13 000 rpm, and a line says what the column means.
    model = str(EXAMPLES / "steam_turbine.toml")
    status, out, _ = run(capsys, "critical-speeds", model)
    assert status == 0
    lines = [line for line in out.splitlines()[3:] if line.strip()]
    assert lines[-1] == "beyond: above the model's [analysis] speed range (to 13000 rpm)"
    marked = [line.split()[-1] == "beyond" for line in lines[:-1]]
    status, text, _ = run(capsys, "critical-speeds", model, "--json")
    speeds = [v for part in json.loads(text)["critical_speed"] for v in part if v is not None]
    assert marked == [v > 13000 * math.pi / 30 for v in speeds] and any(marked) and not all(marked)


def test_peaks_with_none_says_so(capsys):
    # The turbine's journal modes in its speed range are critically damped: at the DE
    # journal's side no resonance peak rises. The table is not left empty: a line says
    # there is none, and the warning (on stderr) why; the JSON has no peak.
    model = str(EXAMPLES / "steam_turbine.toml")
    status, out, err = run(capsys, "peaks", model, "--at", "140 mm")
    assert status == 0
    assert out.splitlines()[-1].startswith("none: the response has no resonance peak there")
    assert "no peak of the response near the damped critical speed(s)" in err
    status, out, _ = run(capsys, "peaks", model, "--at", "140 mm", "--json")
    assert json.loads(out)["speed"] == []
