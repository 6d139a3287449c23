"""Small study files on the paper's rotor for the study tests (fast: 2 critical speeds)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "kandouci2024.toml"

#: Fast outputs: 2 + 2 critical speeds, the peak on a 51-point sweep, the max stress.
FAST_OUTPUTS = """
[outputs]
critical_speeds = 2
peak_response = true
max_stress = true
peak_points = 51
"""


def write_study(folder: Path, body: str, *, model: Path = PAPER, name: str = "study.toml") -> Path:
    """A study file in ``folder`` on ``model`` (an absolute path) with ``body`` after it."""
    path = Path(folder) / name
    path.write_text(f'model = "{model.as_posix()}"\n{body}', encoding="utf-8")
    return path


def stiffness_grid(values: str = "[5e7, 1e8]", batch: int | None = None) -> str:
    """A grid over every bearing's stiffness."""
    sampling = '[sampling]\nmethod = "grid"\n' + (f"batch = {batch}\n" if batch else "")
    return (
        f'[[parameters]]\nname = "k"\nset = ["bearings[*].k"]\nvalues = {values}\n'
        + sampling
        + FAST_OUTPUTS
    )
