"""The report drawn by a pool of processes is the report drawn by one, byte for byte.

``rotorbeam report`` draws the figures in worker processes forked from a warm fork
server (:mod:`rotorbeam.report._worker`); the files must not depend on which
process drew a figure.
"""

from __future__ import annotations

import warnings

import pytest

from rotorbeam.plotting import FORMATS
from rotorbeam.report import collect, write_report
from rotorbeam.report.build import _cores, _pool
from rotorbeam.report.figures import figure_specs, render

from conftest import EXAMPLES, read_with


def _files(folder):
    """Every file of a report folder by relative path."""
    return {
        path.relative_to(folder).as_posix(): path.read_bytes()
        for path in folder.rglob("*")
        if path.is_file()
    }


#: Figures drawn here too, to compare: one of each kind of layout (a fixed-size
#: drawing, one panel with a second speed axis, linked panels on log and linear axes,
#: the orbits' grid of fixed panels). Drawing all twice would double the test's time.
COMPARED = ("rotor", "campbell", "bode_disks", "orbits")


@pytest.mark.skipif(_cores() < 2, reason="one core: the report is drawn in this process")
def test_the_pool_draws_the_same_files_as_one_process(tmp_path):
    rotor, options = read_with(EXAMPLES / "kandouci2024.toml", speed_points=120)
    data = collect(rotor, options, source="kandouci2024.toml")
    pool = _pool()  # the one rotorbeam report starts
    assert pool is not None
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            write_report(data, tmp_path / "pool", executor=pool)
    finally:
        pool.shutdown()
    assert not caught, [str(w.message) for w in caught]
    drawn = _files(tmp_path / "pool")
    specs = figure_specs(data)
    for spec in specs:
        for fmt in FORMATS:
            assert f"figures/{spec.key}.{fmt}" in drawn, spec.key
    here = tmp_path / "here"
    here.mkdir()
    for key in COMPARED:
        for path in render(data, key, here, FORMATS):
            assert drawn[f"figures/{path.name}"] == path.read_bytes(), path.name
