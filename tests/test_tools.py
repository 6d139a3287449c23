"""The test setup itself: the default run is offline, the ROSS cross-checks are opt-in,
and the tooling that is not a test lives in tools/ and still imports."""

from __future__ import annotations

import tomllib

from conftest import ROOT


def test_ross_tests_are_marked_and_deselected_by_default():
    options = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    pytest_options = options["tool"]["pytest"]["ini_options"]
    assert "-m 'not ross'" in pytest_options["addopts"]
    assert any(marker.startswith("ross:") for marker in pytest_options["markers"])
    users = [
        path
        for path in (ROOT / "tests").rglob("test_*.py")
        if "ensure_ross" in path.read_text(encoding="utf-8")
    ]
    assert users, "no ROSS test found"
    for path in users:
        assert "pytestmark = pytest.mark.ross" in path.read_text(encoding="utf-8"), path


def test_tools_import():
    import make_report
    import ross_bridge

    assert ross_bridge.RUNNER == ROOT / "tools" / "ross_runner.py"
    assert make_report.ROOT == ROOT
    import campbell_grids

    assert campbell_grids.ROOT == ROOT and callable(campbell_grids.main)


def test_make_report_without_records_says_what_to_run(tmp_path, monkeypatch, capsys):
    import make_report

    monkeypatch.setattr(make_report, "ARTIFACTS", tmp_path)
    assert make_report.main(["--output", str(tmp_path / "validation.md")]) == 2
    assert 'python -m pytest tests/validation -m ""' in capsys.readouterr().err


def test_ross_api684_section_renders_a_record_and_a_skip():
    import make_report

    def row(group, quantity, ours, errors, tolerance):
        return {
            "group": group,
            "case": "c",
            "quantity": quantity,
            "reference": ours * (1 + errors[-1]),
            "ours": ours,
            "error": errors[-1],
            "tolerance": tolerance,
            "unit": "rad/s",
            "status": "met",
            "extra": {
                "meshes": [8, 16, 32],
                "errors": errors,
                "orders": [2.0, 2.0],
                "richardson_error": 1e-9,
                "shrinks": True,
            },
        }

    data = {
        "source": "ROSS",
        "notes": [],
        "skipped": None,
        "rows": [
            row("ROSS run_ucs vs ROSS matrices", "forward 1 at k = 1e+05 N/m", 100.0, [1e-9], 5e-8),
            row(
                "critical speed map",
                "forward 1 at k = 1e+05 N/m",
                100.0,
                [4e-6, 1e-6, 2.5e-7],
                1e-6,
            ),
            row("Level I", "log decrement at Q = 0 N/m", 0.005, [4e-6, 1e-6, 2.5e-7], 1e-5),
            row("Level I", "Q_0", 1.4e4, [4e-6, 1e-6, 2.5e-7], 1e-5),
        ],
        "extra": {
            "runner": {"ross_version": "3.1.0", "elapsed_s": 1.0, "import_s": 0.5},
            "ucs_at_rest": {
                "elements_per_segment": 8,
                "at_rest": [[90.0, 200.0]],
                "synchronous": [[100.0, 200.0]],
            },
        },
    }
    text = make_report.ross_api684_section(data)
    assert "| k = 1e+05 N/m | 100 |" in text
    assert "quantity, 0 % to 10 % away" in text  # the 200s agree, |90 - 100| / 100
    assert "2.0e-08 absolute" in text  # 4e-6 of the log decrement 0.005
    skipped = make_report.ross_api684_section(dict(data, skipped="ROSS unavailable: no"))
    assert "**Skipped:** ROSS unavailable: no" in skipped and "Critical speed map" not in skipped
