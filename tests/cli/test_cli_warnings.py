"""Warnings where they belong: in every JSON document (SI, as the library wrote them),
once each on stderr in the model's units; and a units object in every document."""

from __future__ import annotations

import json
import math

import pytest

from rotorbeam.cli import main

from conftest import EXAMPLES

RPM = 2 * math.pi / 60  # rad/s per rpm, by hand


def run(capsys, *args) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture(scope="module")
def in_rpm(tmp_path_factory):
    """The journal-bearing compressor with units = "rpm,um,pk-pk" in [analysis]."""
    folder = tmp_path_factory.mktemp("rpm")
    text = (EXAMPLES / "journal_bearing_compressor.toml").read_text()
    text = text.replace("[analysis]\n", '[analysis]\nunits = "rpm,um,pk-pk"\n')
    (folder / "journal_bearing_nde.csv").write_text(
        (EXAMPLES / "journal_bearing_nde.csv").read_text()
    )
    path = folder / "model.toml"
    path.write_text(text)
    return str(path)


def test_json_carries_the_warnings_and_stderr_says_them_once_in_the_model_units(capsys, in_rpm):
    status, out, err = run(capsys, "whirl", in_rpm, "--speed", "100", "--count", "2", "--json")
    assert status == 0
    document = json.loads(out)
    assert isinstance(document["units"], dict)
    table = [w for w in document["warnings"] if "coefficient table" in w]
    assert len(table) == 2  # one per bearing
    assert "(100 rad/s below it)" in table[0]  # JSON: SI, as the library wrote it
    lines = [line for line in err.splitlines() if line.startswith("warning: ")]
    assert len(lines) == len(set(lines)) == len(document["warnings"])
    # stderr in rpm: 100 rad/s = 954.93 rpm, the table from 2000 rpm (by hand)
    assert f"({100 / RPM:.6g} rpm below it)" in err
    assert "(2000 to 14000 rpm)" in err and "rad/s" not in err


def test_every_document_has_a_units_object_and_a_warnings_list(capsys):
    model = str(EXAMPLES / "kandouci2024.toml")
    for args in (
        ["critical-speeds", model, "--count", "2"],
        ["whirl", model, "--speed", "300", "--count", "2"],
        ["response", model, "--speeds", "100:500:3", "--at", "0.1"],
    ):
        status, out, _ = run(capsys, *args, "--json")
        assert status == 0, args
        document = json.loads(out)
        assert isinstance(document["units"], dict), args
        assert document["warnings"] == [], args
    status, out, _ = run(capsys, "critical-speeds", model, "--count", "2", "--json")
    units = json.loads(out)["units"]
    assert units["critical_speed"] == "rad/s"
    assert units.get("log_dec", "1") == "1"  # dimensionless: "1" everywhere


def test_campbell_json_numbers_branches_from_1_and_says_why_not_n_of_each(capsys, in_rpm):
    status, out, _ = run(
        capsys, "campbell", in_rpm, "--speeds", "0:1400:6", "--count", "3", "--json"
    )
    assert status == 0
    document = json.loads(out)
    branches = document["branch"]
    assert branches == list(range(1, len(branches) + 1))
    labels = dict(zip(branches, document["label"], strict=True))
    for branch, direction in zip(
        document["crossing_branch"], document["crossing_direction"], strict=True
    ):
        assert 1 <= branch <= len(branches)
        assert labels[branch][0] == direction[0].upper()
    counts = {d: document["direction"].count(d) for d in ("forward", "backward")}
    told = [w for w in document["notes"] if "not 3 of each direction" in w]
    # This anisotropic rotor's lowest 6 modes are 4 forward and 2 backward: said so.
    assert counts == {"forward": 4, "backward": 2}
    # The tables' range: one warning per bearing for the whole call (merged).
    assert len([w for w in document["warnings"] if "coefficient table" in w]) == 2
    assert len(told) == 1 and "4 forward, 2 backward branches" in told[0]


def test_show_gives_speeds_in_the_models_unit(capsys, in_rpm):
    status, out, _ = run(capsys, "show", in_rpm)
    assert status == 0
    # The DE journal's table: 2000 to 14000 rpm, with the SI value the solver uses.
    line = next(line for line in out.splitlines() if line.startswith('bearing 1 "DE journal"'))
    assert f"2000 rpm ({2000 * RPM:.6g} rad/s) to 14000 rpm ({14000 * RPM:.6g} rad/s)" in line
