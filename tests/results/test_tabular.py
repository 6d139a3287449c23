"""Results as data: short repr, frames and datasets equal to the arrays, files read back.

Every comparison of values is exact (``np.array_equal``): the frame, the dataset and
the files hold the result's own doubles (CSV through Python's shortest repr, which
round-trips a double exactly; netCDF3 stores IEEE doubles), so any difference is a
bug, not round-off.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import rotorbeam as rb
from rotorbeam.results.tabular import Tabular

#: A repr is one line a person reads at a prompt: well under two terminal lines of
#: 132 characters each (the longest measured is about 215, critical speeds).
MAX_REPR = 300


@pytest.fixture(scope="module")
def results(paper_rotor):
    rotor = paper_rotor
    items = {
        "response": rb.unbalance_response(rotor, np.linspace(0.0, 4000.0, 11), at=[0.1, 0.5]),
        "stress": rb.shaft_stresses(rotor, 437.0, resolution=40),
        "critical": rb.critical_speeds(rotor, count=3),
        "campbell": rb.campbell(rotor, np.linspace(0.0, 1000.0, 6), count=2),
        "mode": rb.critical_mode_shapes(rotor, count=1, resolution=40)[0],
        "peaks": rb.resonance_peaks(rotor, at=0.2, count=2),
        "map": rb.critical_speed_map(rotor, np.logspace(6.0, 9.0, 4), count=2),
        "characteristic": rb.characteristic(
            rotor, np.array([100.0 + 1j, 200.0]), np.array([0.0, 10.0])
        ),
        "level1": rb.level1_stability(rotor, speed=400.0, at=0.4, points=5, count=1, q_max=1e7),
        "margins": rb.separation_margins(
            np.array([300.0, 900.0]), np.array([8.0, np.nan]), min_speed=400.0, mcs=800.0
        ),
        "checks": rb.ModeChecks(
            mode=1,
            speed=440.0,
            probe=0.2,
            checks=(
                rb.Check(1, "amplification factor", 8.0, 2.5, "-", "API 684", "fail"),
                rb.Check(2, "margin", None, None, "%", "API 684", "not checked", "no AF"),
            ),
        ),
    }
    whirl = rb.whirl_frequencies(rotor, 400.0, count=3)
    items["whirl"], items["whirl_set"] = whirl, whirl.forward
    return items


def test_every_result_type_is_exported_and_tabular():
    for name in (
        "Campbell",
        "Characteristic",
        "CriticalSpeedMap",
        "CriticalSpeeds",
        "Level1Stability",
        "ModeChecks",
        "ModeShape",
        "ResonancePeaks",
        "SeparationMargins",
        "ShaftResponse",
        "StressDistribution",
        "Whirl",
        "WhirlSet",
    ):
        kind = getattr(rb, name)
        assert issubclass(kind, Tabular), name
        assert name in rb.__all__


def test_repr_is_short_and_has_the_headline_numbers(results):
    for name, result in results.items():
        text = repr(result)
        assert len(text) <= MAX_REPR, (name, len(text))
        assert "\n" not in text and "array(" not in text, name
        assert text.startswith(f"<{type(result).__name__}: "), name
    critical = results["critical"]
    assert f"{critical.forward[0]:.6g}" in repr(critical)
    assert f"{critical.backward[0]:.6g}" in repr(critical)
    stress = results["stress"]
    assert f"{stress.max_reduced / 1e6:.4g} MPa" in repr(stress)
    response = results["response"]
    assert f"{response.amplitude.max():.4g} m" in repr(response)
    assert "speed: 11 from 0 to 4000 rad/s" in repr(response)
    assert "position: 2 (x from 0.1 to 0.5 m)" in repr(response)
    whirl = results["whirl"]
    assert f"{whirl.forward.frequency[0]:.6g}" in repr(whirl)
    peaks = results["peaks"]
    assert f"{peaks.speed[0]:.6g}" in repr(peaks)


def test_response_frame_and_dataset_are_the_arrays(results):
    response = results["response"]
    n, p = response.W.shape
    frame = response.to_dataframe()
    assert frame.index.names == ["speed", "position"]
    assert len(frame) == n * p
    assert np.array_equal(frame["W"].to_numpy().reshape(n, p), response.W)
    assert np.array_equal(frame["M_backward"].to_numpy().reshape(n, p), response.M_backward)
    assert np.array_equal(frame["x"].to_numpy().reshape(n, p)[0], response.x)
    assert np.array_equal(frame["condition"].to_numpy().reshape(n, p)[:, 1], response.condition)
    assert frame.attrs["units"]["W"] == "m" and frame.attrs["units"]["speed"] == "rad/s"
    assert frame.attrs["units"]["M"] == "N m"
    dataset = response.to_xarray()
    assert dataset["W"].dims == ("speed", "position")
    assert np.array_equal(dataset["W"].values, response.W)
    assert np.array_equal(dataset["speed"].values, response.speed)
    assert np.array_equal(dataset["x"].values, response.x)
    assert dataset["W"].attrs["units"] == "m"
    assert dataset["Q"].attrs["units"] == "N"
    assert dataset.attrs["solver"] == "assembled"


def test_critical_speeds_frame_has_one_row_per_mode_found(results):
    critical = results["critical"]
    frame = critical.to_dataframe()
    assert len(frame) == critical.forward.size + critical.backward.size
    assert np.array_equal(frame.loc["forward", "critical_speed"].to_numpy(), critical.forward)
    assert np.array_equal(frame.loc["backward", "critical_speed"].to_numpy(), critical.backward)
    assert np.array_equal(frame.loc["forward", "log_dec"].to_numpy(), critical.forward_log_dec)
    dataset = critical.to_xarray()
    assert dataset["critical_speed"].dims == ("direction", "mode")
    forward = dataset["critical_speed"].sel(direction="forward").values
    assert np.array_equal(forward[: critical.forward.size], critical.forward)
    assert dataset["critical_speed"].attrs["units"] == "rad/s"


def test_whirl_frame_drops_padding_and_keeps_the_roots(results):
    whirl = results["whirl"]
    frame = whirl.to_dataframe()
    assert len(frame) == whirl.forward.eigenvalue.size + whirl.backward.eigenvalue.size
    assert np.array_equal(frame.loc["backward", "eigenvalue"].to_numpy(), whirl.backward.eigenvalue)
    assert np.array_equal(frame.loc["forward", "log_dec"].to_numpy(), whirl.forward.log_dec)
    dataset = whirl.to_xarray()
    assert dataset.attrs["speed"] == whirl.speed
    assert dataset["frequency"].attrs["units"] == "rad/s"


def test_campbell_dataset_numbers_branches_from_one(results):
    diagram = results["campbell"]
    dataset = diagram.to_xarray()
    assert np.array_equal(dataset["eigenvalue"].values, diagram.eigenvalue)
    assert list(dataset["branch"].values) == list(range(1, len(diagram.direction) + 1))
    assert list(dataset["crossing_branch"].values) == [c.branch + 1 for c in diagram.crossings]
    assert np.array_equal(dataset["crossing_speed"].values, [c.speed for c in diagram.crossings])
    frame = diagram.to_dataframe()
    assert "crossing_speed" not in frame  # another dimension: in the dataset only
    speeds, branches = diagram.eigenvalue.shape
    assert np.array_equal(
        frame["frequency"].to_numpy().reshape(speeds, branches), diagram.frequency
    )


def _read_csv_column(frame: pd.DataFrame, name: str, unit: str) -> np.ndarray:
    return frame[f"{name} [{unit}]"].to_numpy()


def test_save_csv_reads_back_equal(results, tmp_path):
    response = results["response"]
    n, p = response.W.shape
    path = response.save(tmp_path / "response.csv")
    frame = pd.read_csv(path)
    # Headers carry their units; the index levels come first.
    assert list(frame.columns[:3]) == ["speed [rad/s]", "position [1]", "x [m]"]
    w = _read_csv_column(frame, "W_real", "m") + 1j * _read_csv_column(frame, "W_imag", "m")
    assert np.array_equal(w.reshape(n, p), response.W)
    assert np.array_equal(
        _read_csv_column(frame, "speed", "rad/s").reshape(n, p)[:, 0], response.speed
    )
    stress = results["stress"]
    back = pd.read_csv(stress.save(tmp_path / "stress.csv"))
    assert np.array_equal(_read_csv_column(back, "reduced", "Pa"), stress.reduced)


def test_save_netcdf_reads_back_equal(results, tmp_path):
    response = results["response"]
    with xr.open_dataset(response.save(tmp_path / "response.nc")) as dataset:
        w = dataset["W_real"].values + 1j * dataset["W_imag"].values
        assert np.array_equal(w, response.W)
        assert np.array_equal(dataset["speed"].values, response.speed)
        assert dataset["W_real"].attrs["units"] == "m"
        assert dataset.attrs["direction"] == "forward"
    diagram = results["campbell"]
    with xr.open_dataset(diagram.save(tmp_path / "campbell.nc")) as dataset:
        assert np.array_equal(dataset["frequency"].values, diagram.frequency, equal_nan=True)
        assert list(dataset["direction"].values) == list(diagram.direction)
        assert np.array_equal(dataset["unstable"].values.astype(bool), diagram.unstable)
    critical = results["critical"]
    with xr.open_dataset(critical.save(tmp_path / "critical.nc")) as dataset:
        assert dataset.attrs["shaft_gyroscopic"] == 1
        assert dataset.attrs["method"] == critical.method


def test_every_result_saves_both_formats(results, tmp_path):
    for name, result in results.items():
        for suffix in (".csv", ".nc"):
            path = result.save(tmp_path / f"{name}{suffix}")
            assert path.stat().st_size > 0


def test_wrong_suffix_is_an_error_and_writes_nothing(results, tmp_path):
    target = tmp_path / "response.xlsx"
    with pytest.raises(rb.RotorbeamError, match=r"suffix '\.xlsx'; give \.csv .* or \.nc"):
        results["response"].save(target)
    with pytest.raises(rb.RotorbeamError, match=r"suffix ''"):
        results["response"].save(tmp_path / "response")
    assert list(tmp_path.iterdir()) == []


def test_missing_pandas_or_xarray_says_how_to_install(results, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(rb.RotorbeamError, match=r"pandas is not installed.*rotorbeam\[data\]"):
        results["stress"].to_dataframe()
    with pytest.raises(rb.RotorbeamError, match=r"xarray is not installed.*rotorbeam\[data\]"):
        results["stress"].to_xarray()


def test_plot_is_a_thin_call_into_plotting(results, paper_rotor):
    import matplotlib.pyplot as plt

    figure = results["campbell"].plot()
    assert figure.axes
    plt.close(figure)
    figure = results["stress"].plot(paper_rotor)
    assert figure.axes
    plt.close(figure)
    figure = results["response"].plot()
    assert figure.axes
    plt.close(figure)
    figure = results["mode"].plot(paper_rotor)
    assert figure.axes
    plt.close(figure)


def test_importing_rotorbeam_does_not_import_matplotlib_or_pandas():
    # rotorbeam.plotting is imported (rotorbeam.notebook registers its HTML renderers),
    # but it imports matplotlib only inside the functions that draw; scipy's linalg and
    # optimize (0.6 s of a command's start) only where they solve.
    heavy = ("matplotlib", "pandas", "xarray", "scipy.linalg", "scipy.optimize")
    code = f"import sys, rotorbeam; print(any(m in sys.modules for m in {heavy!r}))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_records_of_text_save_and_read_back(results, tmp_path):
    margins = results["margins"]
    frame = margins.to_dataframe()
    assert list(frame["location"]) == list(margins.location)
    assert np.array_equal(frame["actual"].to_numpy(), margins.actual)
    with xr.open_dataset(margins.save(tmp_path / "margins.nc")) as dataset:
        assert list(dataset["status"].values) == list(margins.status)
        assert dataset.attrs["mcs"] == margins.mcs
    checks = results["checks"]
    back = pd.read_csv(checks.save(tmp_path / "checks.csv"))
    assert list(back["status"]) == ["fail", "not checked"]
    assert back["value"].iloc[0] == 8.0 and np.isnan(back["value"].iloc[1])  # None: no value
    # "mode" is a name SciPy's writer keeps for itself: the attribute is "mode_".
    with xr.open_dataset(checks.save(tmp_path / "checks.nc")) as dataset:
        assert dataset.attrs["mode_"] == 1 and dataset.attrs["probe"] == 0.2


def test_frames_and_datasets_are_copies(results):
    stress = results["stress"]
    before = stress.reduced.copy()
    dataset = stress.to_xarray()
    dataset["reduced"].values[:] = 0.0
    frame = stress.to_dataframe()
    frame.loc[:, "reduced"] = 0.0
    assert np.array_equal(stress.reduced, before)
