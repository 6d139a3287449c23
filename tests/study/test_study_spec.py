"""Study files: paths into the model file, and bad input reported per parameter up front."""

from __future__ import annotations

import copy
import tomllib

import pytest
from studies import PAPER, write_study

from rotorbeam.errors import RotorbeamError
from rotorbeam.study.spec import apply_values, load_study, parse_path, probe_values, unit_of

DATA = tomllib.loads(PAPER.read_text())


def test_paths_parse_as_the_loader_names_fields():
    assert parse_path("bearings[*].k") == (("bearings", "*"), ("k", None))
    assert parse_path("materials.steel.E") == (("materials", None), ("steel", None), ("E", None))
    for bad in ("bearings[1]", "bearings[x].k", "bearings..k", "", "1bearings.k"):
        with pytest.raises(RotorbeamError, match="path"):
            parse_path(bad)


def test_apply_values_sets_every_item_and_leaves_the_input_alone():
    before = copy.deepcopy(DATA)
    variant = apply_values(DATA, {"bearings[*].k": 3e7, "disks[2].mass": 5.5})
    assert [b["k"] for b in variant["bearings"]] == [3e7, 3e7, 3e7]
    assert [d["mass"] for d in variant["disks"]] == [4.91, 5.5, 4.85]
    assert DATA == before  # nothing the caller passed is modified
    # A whole number into an integer field stays an integer, so the loader accepts it.
    assert apply_values(DATA, {"analysis.modes": 3.0})["analysis"]["modes"] == 3
    assert isinstance(apply_values(DATA, {"analysis.modes": 3.0})["analysis"]["modes"], int)


def test_units_of_fields():
    assert unit_of("bearings[1].k") == "N/m"
    assert unit_of("bearings[2].cyz") == "N s/m"
    assert unit_of("disks[2].mass") == "kg"
    assert unit_of("segments[3].diameter") == "m"


def test_bad_paths_and_refused_values_are_reported_per_parameter_before_anything_runs(tmp_path):
    body = """
[[parameters]]
name = "k4"
set = ["bearings[4].k"]
values = [1e7, 1e8]
[[parameters]]
name = "m1"
set = ["disks[1].mass"]
values = [4.0, -1.0]
[[parameters]]
name = "d3"
set = ["segments[3].diameter"]
values = [0.03, 0.04]
[[parameters]]
name = "rho"
set = ["materials.stainless.rho"]
values = [7800.0]
"""
    with pytest.raises(RotorbeamError) as caught:
        load_study(write_study(tmp_path, body))
    message = str(caught.value)
    assert "nothing was run" in message
    # Each bad parameter, numbered from 1 like the model's tables, with what is wrong.
    assert "parameters[1] ('k4')" in message and "3 bearings" in message
    assert "parameters[2] ('m1')" in message and "value -1" in message
    assert "disks[1].mass" in message
    assert "parameters[4] ('rho')" in message and "materials.stainless" in message
    assert "parameters[3]" not in message  # a good parameter is not reported


def test_a_normal_distribution_on_a_stiffness_is_refused_a_lognormal_is_not(tmp_path):
    head = '[sampling]\nmethod = "random"\nsamples = 8\n[[parameters]]\nname = "k"\n'
    head += 'set = ["bearings[*].k"]\n'
    normal = head + 'distribution = { kind = "normal", mean = 1e8, std = 1e6 }\n'
    with pytest.raises(RotorbeamError, match=r"normal distribution can give .*truncnormal"):
        load_study(write_study(tmp_path, normal))
    lognormal = head + 'distribution = { kind = "lognormal", median = 1e8, sigma = 0.1 }\n'
    study = load_study(write_study(tmp_path, lognormal, name="ok.toml"))
    assert study.parameters[0].distribution.kind == "lognormal"


def test_probe_values_cover_the_support():
    body = '[[parameters]]\nname = "k"\nset = ["bearings[*].k"]\n'
    body += (
        'distribution = { kind = "truncnormal", mean = 1e8, std = 1e7, low = 5e7, high = 2e8 }\n'
    )
    body += '[sampling]\nmethod = "lhs"\nsamples = 4\n'
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as folder:
        study = load_study(write_study(Path(folder), body))
    assert probe_values(study.parameters[0]) == (5e7, 1e8, 2e8)


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ('[sampling]\nmethod = "sobol"\nsamples = 10\n', "sampling.samples"),
        ('[sampling]\nmethod = "annealing"\n', "sampling.method"),
        ("[outputs]\ncritical_speeds = 0\n", "outputs.critical_speeds"),
        ("[outputz]\n", "outputz"),
    ],
)
def test_bad_study_fields_name_the_field(tmp_path, body, field):
    params = '[[parameters]]\nname = "k"\nset = ["bearings[*].k"]\n'
    params += 'distribution = { kind = "uniform", low = 1e7, high = 1e8 }\n'
    if "grid" in body or "annealing" in body or "outputs" in body:
        params = params.replace(
            'distribution = { kind = "uniform", low = 1e7, high = 1e8 }', "values = [1e7]"
        )
    with pytest.raises(RotorbeamError, match=field.replace(".", r"\.")):
        load_study(write_study(tmp_path, params + body))
