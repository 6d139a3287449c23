"""The commands added beside the first ones tell the truth in the model's units (issue
26): ``frf``, ``static``, ``forced``, ``torsional``, ``axial``, ``pedestals``,
``sensitivity``, ``ucs --stiffness`` and ``import``/``export``. Each table header is in
the model's unit and its numbers are the SI JSON of the same run converted by hand; a
unit-string option gives what its SI bare number gives; errors echo what was written."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from rotorbeam.amb import MagneticBearing
from rotorbeam.cli import main
from rotorbeam.io import dump_model, load_model
from rotorbeam.model import Bearing

from conftest import EXAMPLES

TURBINE = str(EXAMPLES / "steam_turbine.toml")  # units = "rpm,um,pk-pk", range 0-13000 rpm
PEDESTALS = str(EXAMPLES / "friswell_pedestals.toml")  # speed_range 0-400 rad/s
TRAIN = str(EXAMPLES / "torsion" / "train.toml")  # units = "rpm", 1480-1500 rpm
PAPER = str(EXAMPLES / "kandouci2024.toml")
RPM = 2 * math.pi / 60  # rad/s per rpm, by hand
# Tables print 6 significant digits ("%.6g"): within 5e-6 relative of the exact value.
PRINTED = 5e-6
# A unit string and its SI bare number give the same SI value up to the rounding of
# the conversion (pint's exact fractions, then one float rounding): 1e-15 relative.
CONVERTED = 1e-15


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def json_of(capsys, *args) -> dict:
    status, out, err = run(capsys, *args, "--json")
    assert status == 0, err
    return json.loads(out)


def columns(out: str, title_lines: int = 1) -> dict[str, np.ndarray]:
    """The first table under ``title_lines`` lines of ``out``, by header, as floats."""
    lines = out.splitlines()[title_lines:]
    header, dashes, body = lines[0], lines[1], []
    for line in lines[2:]:
        if len(line) != len(dashes):
            break
        body.append(line)
    spans, start = [], 0
    for dash in dashes.split("  "):
        spans.append((start, start + len(dash)))
        start += len(dash) + 2

    def number(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            return math.nan

    return {
        header[a:b].strip(): np.array([number(row[a:b].strip()) for row in body]) for a, b in spans
    }


# --- frf ------------------------------------------------------------------------------


FRF = ["frf", TURBINE, "--input", "440 mm", "--output", "200 mm", "--frequencies"]


def test_frf_table_in_rpm_and_um_per_newton_against_the_json(capsys):
    args = [*FRF, "0:200:5 Hz", "--speed", "9000 rpm"]
    document = json_of(capsys, *args)
    status, out, err = run(capsys, *args)
    assert status == 0 and "a bare number" not in err
    assert out.splitlines()[0].endswith("spin 9000 rpm")
    table = columns(out)
    # A receptance is a transfer ratio (0-pk over 0-pk): um/N, never pk-pk.
    assert list(table)[:3] == ["frequency [rpm]", "|y| x=0.2 [um/N]", "|z| x=0.2 [um/N]"]
    np.testing.assert_allclose(
        table["frequency [rpm]"], np.array(document["frequency"]) / RPM, rtol=PRINTED
    )
    # receptance over (frequency, output, direction): output 1, direction y
    real = np.array(document["receptance_real"])[:, 0, 0]
    imag = np.array(document["receptance_imag"])[:, 0, 0]
    si = np.hypot(real, imag)
    np.testing.assert_allclose(table["|y| x=0.2 [um/N]"], si / 1e-6, rtol=PRINTED)
    assert document["units"]["receptance_real"] == "m/N"  # the JSON stays SI


def test_frf_unit_strings_equal_their_si_numbers(capsys):
    written = json_of(capsys, *FRF, "0:200:5 Hz", "--speed", "9000 rpm")
    hz = json_of(capsys, *FRF, "0:200:5", "--hz", "--speed", "9000", "--rpm")
    bare = json_of(
        capsys, "frf", TURBINE, "--input", "0.44", "--output", "0.2", "--frequencies",
        f"0:{400 * math.pi!r}:5", "--speed", repr(9000 * RPM),
    )  # fmt: skip
    for other in (hz, bare):
        np.testing.assert_allclose(other["frequency"], written["frequency"], rtol=CONVERTED)
        assert other["speed"] == pytest.approx(written["speed"], rel=CONVERTED)
        assert other["input_x"] == pytest.approx(written["input_x"], rel=CONVERTED)
        np.testing.assert_allclose(
            np.array(other["receptance_real"])[:, 0, 1],
            np.array(written["receptance_real"])[:, 0, 1],
            rtol=1e-9,
        )  # the same speeds to 1e-15: the receptances agree to the solve's round-off


def test_frf_errors_echo_what_was_written_and_bare_speeds_far_beyond_warn(capsys):
    status, _, err = run(capsys, *FRF, "0:200:5 kg")
    assert status == 2 and "error: --frequencies '0:200:5 kg': the unit 'kg' is a mass" in err
    status, _, err = run(capsys, "frf", TURBINE, "--input", "440 mm", "--output", "2 m",
                         "--frequencies", "10")  # fmt: skip
    assert status == 2 and "error: --output '2 m': is off the shaft" in err
    # 9000 bare is rad/s: 85944 rpm, more than 3x the model's 13000 rpm.
    status, _, err = run(capsys, *FRF, "10", "--speed", "9000")
    assert status == 0
    assert "--speed '9000': a bare number is rad/s; 9000 of them is 85943.7 rpm" in err
    assert "e.g. '9000 rpm'" in err


# --- static and forced ----------------------------------------------------------------


def test_static_deflections_in_um_not_peak_to_peak(capsys):
    args = ["static", TURBINE, "--speed", "9000 rpm", "--gravity", "9.81 m/s^2"]
    document = json_of(capsys, *args)
    status, out, _ = run(capsys, *args)
    assert status == 0
    assert "bearings at spin 9000 rpm" in out.splitlines()[0]
    table = columns(out)
    assert "w_z [um]" in table and "w_z [um pk-pk]" not in table and "w_z [m]" not in table
    si = np.array(document["bearing_deflection_z"])
    np.testing.assert_allclose(table["w_z [um]"], si / 1e-6, rtol=PRINTED)
    largest = document["max_deflection"] / 1e-6
    assert f"largest deflection {largest:.6g} um" in out
    assert table["bearing"].tolist() == [1, 2]  # numbered from 1
    assert "DE journal" in out and "NDE journal" in out
    bare = json_of(capsys, "static", TURBINE, "--speed", repr(9000 * RPM), "--gravity", "9.81")
    assert bare["gravity_z"] == document["gravity_z"] and bare["gravity_y"] == 0.0
    np.testing.assert_allclose(bare["deflection_z"], document["deflection_z"], rtol=1e-12)


def test_static_gravity_errors_echo_what_was_written(capsys):
    status, _, err = run(capsys, "static", TURBINE, "--gravity", "1 kg")
    assert status == 2 and "error: --gravity '1 kg': the unit 'kg' is a mass" in err
    status, _, err = run(capsys, "static", TURBINE, "--gravity", "-9.81 m/s^2")
    assert status == 2 and "error: --gravity '-9.81 m/s^2': must be finite and >= 0" in err


def test_forced_in_the_models_units_and_unit_strings(capsys):
    args = ["forced", TURBINE, "--speeds", "3000:9000:3 rpm", "--at", "440 mm"]
    document = json_of(capsys, *args)
    status, out, _ = run(capsys, *args)
    assert status == 0
    table = columns(out)
    assert list(table) == ["speed [rpm]", "1x axis [um pk-pk]", "sum [um pk-pk]"]
    # pk-pk: twice the 0-peak semi-major axis of the JSON.
    np.testing.assert_allclose(
        table["sum [um pk-pk]"], 2 * np.array(document["amplitude"]) / 1e-6, rtol=PRINTED
    )
    bare = json_of(capsys, "forced", TURBINE, "--speeds", "3000:9000:3", "--rpm", "--at", "0.44")
    np.testing.assert_allclose(bare["speed"], document["speed"], rtol=CONVERTED)
    assert bare["x"] == pytest.approx(document["x"], rel=CONVERTED)
    status, _, err = run(capsys, "forced", TURBINE, "--speeds", "100", "--at", "5 kg")
    assert status == 2 and "error: --at '5 kg': the unit 'kg' is a mass" in err


# --- torsional and axial --------------------------------------------------------------


def test_torsional_frequencies_in_rpm_and_hz_beside_rad_s(capsys):
    document = json_of(capsys, "torsional", TRAIN, "--count", "3")
    status, out, _ = run(capsys, "torsional", TRAIN, "--count", "3")
    assert status == 0
    table = columns(out)
    assert table["mode"].tolist() == [1, 2, 3]  # numbered from 1
    np.testing.assert_allclose(
        table["frequency [rpm]"], np.array(document["frequency"]) / RPM, rtol=PRINTED
    )
    status, out, _ = run(capsys, "torsional", TRAIN, "--count", "3", "--units", "rad/s")
    table = columns(out)
    np.testing.assert_allclose(
        table["frequency [Hz]"], np.array(document["frequency"]) / (2 * math.pi), rtol=PRINTED
    )


def test_torsional_response_with_unit_strings(capsys):
    written = ["torsional", TRAIN, "--count", "2", "--response", "10,100 Hz"]
    written += ["--torque", "500 mm:1 kN m:1", "--damping-ratio", "0.02"]
    bare = ["torsional", TRAIN, "--count", "2", "--response", f"{20 * math.pi!r},"
            f"{200 * math.pi!r}", "--torque", "0.5:1000:1", "--damping-ratio", "0.02"]  # fmt: skip
    one, other = json_of(capsys, *written), json_of(capsys, *bare)
    np.testing.assert_allclose(
        one["response"]["frequency"], other["response"]["frequency"], rtol=CONVERTED
    )
    np.testing.assert_allclose(
        one["response"]["torque_real"], other["response"]["torque_real"], rtol=1e-9
    )
    status, out, _ = run(capsys, *written)
    assert status == 0
    part = out[out.index("forced torsional response") :]
    table = columns(part)
    assert "max |stress| [MPa 0-pk]" in table and "max |torque| [N m 0-pk]" in table
    response = one["response"]  # the forced response's own document
    stress = np.hypot(response["shear_stress_real"], response["shear_stress_imag"])  # Pa
    np.testing.assert_allclose(
        table["max |stress| [MPa 0-pk]"], stress.max(axis=1) / 1e6, rtol=PRINTED
    )
    np.testing.assert_allclose(table["frequency [rpm]"], [600.0, 6000.0], rtol=PRINTED)


def test_torsion_errors_echo_the_torque_and_bare_speeds_warn(capsys):
    args = ["torsional", TRAIN, "--response", "10 Hz", "--torque"]
    status, _, err = run(capsys, *args, "0.1:100:1")
    assert status == 2 and "error: --torque '0.1:100:1': is not a station of shaft 1" in err
    status, _, err = run(capsys, *args, "0.5:100 kg:1")
    assert status == 2 and "error: --torque '0.5:100 kg:1': the unit 'kg' is a mass" in err
    # The train's operating range ends at 1500 rpm; a bare 1800 is rad/s (17189 rpm).
    status, _, err = run(capsys, "torsional", TRAIN, "--interference", "--speeds", "0:1800:3")
    assert status == 0 and "--speeds '0:1800:3': a bare number is rad/s" in err
    status, _, err = run(capsys, "torsional", TRAIN, "--interference", "--speeds",
                         "0:1800:3 rpm")  # fmt: skip
    assert status == 0 and "a bare number" not in err


# The library's solve at 0 multiplies an inf before it refuses (a numpy RuntimeWarning,
# left to the torsion package): ignored here, where only the error's text is tested.
@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_a_torsion_error_gives_its_speeds_in_the_trains_unit(capsys):
    # An undamped free train at 0 (its rigid-body mode): singular, said in rpm.
    status, _, err = run(capsys, "torsional", TRAIN, "--response", "0", "--torque", "0.5")
    assert status == 2 and "singular at 0 rpm" in err and "rad/s" not in err


def test_axial_displacement_is_an_amplitude_in_um_peak_to_peak(capsys):
    args = ["axial", TURBINE, "--count", "1", "--response", "100,2000 rpm"]
    args += ["--torque", "440 mm:1 kN", "--damping-ratio", "0.05"]
    document = json_of(capsys, *args)
    status, out, _ = run(capsys, *args)
    assert status == 0
    table = columns(out[out.index("forced axial response") :])
    header = "max |displacement| [um pk-pk]"
    assert header in table and "max |force| [N 0-pk]" in table
    response = document["response"]
    motion = np.hypot(response["displacement_real"], response["displacement_imag"])
    np.testing.assert_allclose(table[header], 2 * motion.max(axis=1) / 1e-6, rtol=PRINTED)


# --- pedestals and sensitivity --------------------------------------------------------


def test_pedestals_in_the_chosen_units_and_a_bare_speed_far_beyond(capsys):
    args = ["pedestals", PEDESTALS, "--speeds", "1000:3000:3 rpm"]
    document = json_of(capsys, *args)
    status, out, err = run(capsys, *args, "--units", "rpm,um,pk-pk")
    assert status == 0 and "a bare number" not in err
    assert out.startswith("pedestal of bearing 1 at x = 0 m")
    assert "major and minor axes" in out.splitlines()[0]
    table = columns(out)
    np.testing.assert_allclose(table["speed [rpm]"], [1000, 2000, 3000], rtol=PRINTED)
    np.testing.assert_allclose(
        table["major [um pk-pk]"], 2 * np.array(document["major"])[:, 0] / 1e-6, rtol=PRINTED
    )
    # 3000 bare is rad/s: more than 3x the model's 400 rad/s.
    status, _, err = run(capsys, "pedestals", PEDESTALS, "--speeds", "0:3000:3")
    assert status == 0 and "--speeds '0:3000:3': a bare number is rad/s" in err


@pytest.fixture
def amb_model(tmp_path):
    rotor = load_model(EXAMPLES / "friswell_5_9_1.toml")
    amb = MagneticBearing(ks=2e5, ki=50.0, kp=2.4e4, ki_ctrl=2e4, kd=20.0, tau=1e-4)
    rotor = dataclasses.replace(
        rotor, bearings=tuple(Bearing(b.x, amb=amb) for b in rotor.bearings)
    )
    path = tmp_path / "amb.toml"
    path.write_text(dump_model(rotor))
    return str(path)


def test_sensitivity_in_hz_and_unit_strings(capsys, amb_model):
    args = ["sensitivity", amb_model, "--bearing", "1", "--frequencies", "2:300:40 Hz"]
    document = json_of(capsys, *args)
    status, out, _ = run(capsys, *args, "--units", "Hz")
    assert status == 0
    table = columns(out)
    assert list(table) == ["frequency [Hz]", "|S| [-]", "|S| [dB]"]
    frequency = np.array(document["frequency"])
    shown = table["frequency [Hz]"]
    # The table keeps every k-th row and the peak's: each shown value is one of the JSON's.
    index = [int(np.argmin(abs(frequency / (2 * math.pi) - v))) for v in shown]
    np.testing.assert_allclose(shown, frequency[index] / (2 * math.pi), rtol=PRINTED)
    np.testing.assert_allclose(
        table["|S| [-]"], np.array(document["sensitivity"])[index], rtol=PRINTED
    )
    peak = document["peak_frequency"] / (2 * math.pi)
    assert f"at {peak:.6g} Hz: ISO 14839-3 zone {document['zone']}" in out
    hz = json_of(capsys, "sensitivity", amb_model, "--bearing", "1", "--frequencies",
                 "2:300:40", "--hz")  # fmt: skip
    np.testing.assert_allclose(hz["frequency"], document["frequency"], rtol=CONVERTED)
    status, _, err = run(capsys, "sensitivity", amb_model, "--bearing", "1",
                         "--frequencies", "2:300:40 m")  # fmt: skip
    assert status == 2 and "error: --frequencies '2:300:40 m': the unit 'm' is a length" in err


# --- ucs --stiffness ------------------------------------------------------------------


def test_ucs_stiffness_takes_unit_strings(capsys):
    base = ["ucs", PAPER, "--count", "1"]
    si = json_of(capsys, *base, "--stiffness", "1e5:1e9:3")
    written = json_of(capsys, *base, "--stiffness", "0.1:1000:3 kN/mm")  # 1 kN/mm = 1e6 N/m
    np.testing.assert_allclose(written["stiffness"], si["stiffness"], rtol=1e-14)
    listed = json_of(capsys, *base, "--stiffness", "1e5, 1e7 N/m")
    np.testing.assert_allclose(listed["stiffness"], [1e5, 1e7], rtol=CONVERTED)
    status, _, err = run(capsys, *base, "--stiffness", "1e5:1e9:3 N/s")
    assert status == 2 and "error: --stiffness '1e5:1e9:3 N/s': the unit 'N/s'" in err
    status, _, err = run(capsys, *base, "--stiffness", "0:1e9:3")
    assert status == 2 and "error: --stiffness '0:1e9:3': give 0 < START < STOP" in err


# --- export and import ----------------------------------------------------------------


def test_export_and_import_list_each_warning_once(capsys, tmp_path):
    ross = tmp_path / "ross.toml"
    document = json_of(capsys, "export", "ross", PAPER, "-o", str(ross), "--modes", "1")
    assert isinstance(document["warnings"], list)
    assert len(document["warnings"]) == len(set(document["warnings"]))
    back = json_of(capsys, "import", "ross", str(ross), "-o", str(tmp_path / "back.toml"))
    assert len(back["warnings"]) == len(set(back["warnings"]))
    assert back["units"] == {"length": "m", "mass": "kg"}
