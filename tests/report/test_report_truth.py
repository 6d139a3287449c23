"""Results that say what they are, and the report read on a real machine."""

from __future__ import annotations

import os
from dataclasses import replace

import pytest

import rotorbeam as rb
from rotorbeam.report import collect
from rotorbeam.report.analyses import with_analysis
from rotorbeam.report.data import write_data
from rotorbeam.report.figures import figure_specs

from conftest import EXAMPLES


@pytest.fixture(scope="module")
def anisotropic():
    """The paper rotor on anisotropic bearings (kzz = 0.6 kyy, czz = 1.3 cyy)."""
    rotor = rb.load_model(EXAMPLES / "kandouci2024.toml")
    bearings = [
        rb.Bearing(x=b.x, kyy=b.k, kzz=0.6 * b.k, cyy=b.c, czz=1.3 * b.c) for b in rotor.bearings
    ]
    rotor = with_analysis(replace(rotor, bearings=bearings), speed_points=30, modes=1)
    return collect(rotor, campbell_points=4)


def test_no_backward_response_copy_on_anisotropic_supports(anisotropic, tmp_path):
    data = anisotropic
    assert not data.rotor.isotropic
    written = write_data(data, tmp_path)
    assert "response_backward.csv" not in written
    assert not (tmp_path / "response_backward.csv").exists()
    spec = next(s for s in figure_specs(data) if s.key == "response_db")
    assert "response_backward.csv" not in spec.data
    assert "|A| and |B|" in spec.caption
    # The forward file carries both whirl components.
    header = (tmp_path / "response_forward.csv").read_text().splitlines()[0]
    assert "|A| forward [m]" in header and "|B| backward [m]" in header


def test_results_files_are_written_with_the_mode_of_the_others(anisotropic, tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("a file written the ordinary way\n")
    expected = os.stat(plain).st_mode & 0o777
    saved = anisotropic.critical.save(tmp_path / "critical.csv")  # through a temporary file
    assert os.stat(saved).st_mode & 0o777 == expected  # not mkstemp's 0600
    written = write_data(anisotropic, tmp_path / "data")
    assert {os.stat(p).st_mode & 0o777 for p in written.values()} == {expected}
