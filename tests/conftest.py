"""Shared fixtures: the example rotors and small builders."""

from __future__ import annotations

import math
import os
import sys

# The tests' dense eigen-solves are small: BLAS threads only fight over the two cores.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
from pathlib import Path

import pytest

import rotorbeam as rb

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
# Tooling that is not a test (the ROSS bridge, the validation report) lives in tools/.
sys.path.insert(0, str(ROOT / "tools"))


def steel(E: float = 210e9, nu: float = 0.3, rho: float = 7900.0) -> rb.Material:
    return rb.Material.from_constants(E=E, nu=nu, rho=rho, name="steel")


def uniform_shaft(
    *,
    length: float = 1.0,
    diameter: float = 0.05,
    material: rb.Material | None = None,
    shear_coefficient: float | None = 0.75,
    pieces: int = 1,
    disks: tuple[rb.Disk, ...] = (),
    bearings: tuple[rb.Bearing, ...] | None = None,
    beam: str = "timoshenko",
    shaft_gyroscopic: bool = True,
) -> rb.Rotor:
    """A uniform shaft in ``pieces`` equal segments, pinned (rigid supports) at both ends."""
    material = material or rb.Material.from_constants(E=211e9, nu=0.3, rho=7810.0)
    segment = rb.Segment(
        length=length / pieces,
        diameter=diameter,
        material=material,
        shear_coefficient=shear_coefficient,
    )
    if bearings is None:
        bearings = (rb.Bearing(0.0, math.inf), rb.Bearing(length, math.inf))
    return rb.Rotor(
        segments=(segment,) * pieces,
        disks=disks,
        bearings=bearings,
        beam=beam,
        shaft_gyroscopic=shaft_gyroscopic,
    )


@pytest.fixture(scope="session")
def paper_rotor() -> rb.Rotor:
    """The paper's validation rotor, k = 1e8 N/m, c = 10000 N s/m (examples/kandouci2024.toml)."""
    return rb.load_model(EXAMPLES / "kandouci2024.toml")


def compiled_or_numpy(request, monkeypatch) -> str:
    """Body of the autouse fixtures that run a module's tests on both paths of the
    assembled solver: the compiled loops (numba, rotorbeam[fast]) and the numpy code,
    chosen by ``ROTORBEAM_COMPILED``; returns the path's name."""
    if request.param == "compiled":
        pytest.importorskip("numba", reason="the compiled path needs numba (rotorbeam[fast])")
        monkeypatch.setenv("ROTORBEAM_COMPILED", "1")
    else:
        monkeypatch.setenv("ROTORBEAM_COMPILED", "0")
    return request.param


#: The tests that take most of the suite's time (measured with --durations, two busy
#: cores: the report of every example, the browser, the random rotors against the
#: finite-element reference, the thread-count invariance, the study runs): marked
#: ``slow``, so that ``python -m pytest -m "not slow"`` is a quick subset.
SLOW = (
    "tests/report/test_report.py",
    "tests/report/test_report_browser.py",
    "tests/report/test_report_build.py",
    "tests/validation/",
    "tests/test_parallel.py",
    "tests/study/test_study_run.py",
    "tests/study/test_study_cli.py",
    "tests/study/test_study_kill.py",
    "tests/study/test_study_dask.py",
    "tests/cli/test_cli_warnings.py::test_campbell_json",
    "tests/analysis/test_critical_damped_anisotropic.py::test_the_turbine_on_its_tables",
    "tests/analysis/test_critical_damped_anisotropic.py::test_each_damped_critical_speed",
    "tests/analysis/test_api684.py::test_a_critically_damped_mode_without",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        # The ROSS cross-checks too: -m "not slow" replaces the default -m "not ross".
        if item.nodeid.startswith(SLOW) or item.get_closest_marker("ross") is not None:
            item.add_marker(pytest.mark.slow)


def read_with(path, **changes) -> tuple[rb.Rotor, rb.ReportOptions]:
    """A model file's rotor and its report options, some changed (``None``: kept)."""
    model = rb.read_model(path)
    return model.rotor, model.options.updated(**changes)
