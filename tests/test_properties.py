"""Property-based tests of the loader: every mutation of a valid model file is either
accepted, and then analysed to finite numbers, or refused with one line naming a field.

Hypothesis mutates the parsed model (a number scaled by a power of ten, as a unit slip
would, or made 0, negative, huge, tiny, NaN, infinite, a string, a list, a table; a
key deleted; an unknown key added) and the raw bytes of the file. The nastiest inputs
found so far are kept as files in ``tests/data/hostile/`` and run through the command
line.
"""

from __future__ import annotations

import copy
import math
import re
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

import rotorbeam as rb
from rotorbeam.cli import main

from conftest import EXAMPLES

HOSTILE = Path(__file__).resolve().parent / "data" / "hostile"
BASE_TEXT = (EXAMPLES / "kandouci2024.toml").read_text(encoding="utf-8")
BASE = tomllib.loads(BASE_TEXT)
#: An error names a field: its message starts with the field's path (an unknown key's
#: own name), else with the table it is about.
FIELD = re.compile(r"^(model file|model|materials|segments|disks|bearings|analysis)\b")
#: The known limit of the assembled solver (tests/test_model.py, the strict xfail):
#: one field with lambda L beyond ~745 at the frequency asked for. Kept well clear of.
LAMBDA_L_LIMIT = 300.0

PROFILE = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,  # the same examples every run: a failure is reproducible
    database=None,
)

numbers = st.one_of(
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e-12, 1e308, -1e308, math.inf, -math.inf, math.nan]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-1e6, max_value=1e6),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.just(10**400),
)
anything = st.one_of(
    numbers,
    st.text(max_size=20),
    st.booleans(),
    st.lists(st.floats(allow_nan=False, width=32), max_size=3),
    st.dictionaries(st.sampled_from(["a", "E", "x"]), st.integers(), max_size=2),
)


def leaves(data, path=()):
    """Every (path, value) of the document's leaves and small arrays."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from leaves(value, (*path, key))
    elif isinstance(data, list) and data and isinstance(data[0], dict):
        for index, value in enumerate(data):
            yield from leaves(value, (*path, index))
    else:
        yield path, data


def tables(data, path=()):
    """Every table (dict) of the document, with its path."""
    if isinstance(data, dict):
        yield path, data
        for key, value in data.items():
            yield from tables(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from tables(value, (*path, index))


def at(data, path):
    for key in path:
        data = data[key]
    return data


LEAVES = [path for path, _ in leaves(BASE)]
NUMBERS = [path for path, value in leaves(BASE) if type(value) in (int, float)]
TABLES = [path for path, _ in tables(BASE)]


@st.composite
def mutated(draw):
    """The base document with one to three random mutations."""
    data = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["scale", "scale", "number", "anything", "delete", "add"]))
        if kind == "scale":  # the same number in other units: near and past the bounds
            path = draw(st.sampled_from(NUMBERS))
            try:
                parent = at(data, path[:-1])
                parent[path[-1]] = parent[path[-1]] * 10.0 ** draw(st.integers(-15, 15))
            except (KeyError, IndexError, TypeError):
                continue
        elif kind in ("number", "anything"):
            path = draw(st.sampled_from(LEAVES))
            value = draw(numbers if kind == "number" else anything)
            try:
                at(data, path[:-1])[path[-1]] = value
            except (KeyError, IndexError, TypeError):
                continue  # an earlier mutation removed or replaced the parent
        elif kind == "delete":
            path = draw(st.sampled_from(LEAVES + TABLES[1:]))
            try:
                del at(data, path[:-1])[path[-1]]
            except (KeyError, IndexError, TypeError):
                continue
        else:
            path = draw(st.sampled_from(TABLES))
            try:
                at(data, path)[draw(st.sampled_from(["zeta", "Length", "k2", "x "]))] = 1.0
            except (KeyError, IndexError, TypeError):
                continue
    return data


def largest_lambda_l(rotor: rb.Rotor, omega: float) -> float:
    """Largest Euler-Bernoulli ``lambda L`` of any segment at ``omega`` (rad/s)."""
    return max(
        (s.material.rho * s.area * omega**2 / (s.material.E * s.inertia)) ** 0.25 * s.length
        for s in rotor.segments
    )


def check_refusal(error: rb.RotorbeamError, file: Path | None = None) -> None:
    event("refused")
    message = str(error)
    assert "\n" not in message and "\r" not in message, message
    if file is not None and message.startswith(f"{file}: "):
        pass  # about the file itself: not UTF-8, not TOML
    elif error.path is not None:
        assert message.startswith(error.path), message
    else:
        assert FIELD.match(message), message
    assert len(message) < 400, message


def accepted_and_finite(rotor: rb.Rotor) -> None:
    event("accepted")
    assume(largest_lambda_l(rotor, 100.0) < LAMBDA_L_LIMIT)
    delta = rb.characteristic(rotor, [100.0], [0.0])
    assert np.isfinite(delta.value).all(), delta
    assert np.isfinite(delta.log_si).all(), delta


@PROFILE
@given(mutated())
def test_mutated_model_is_analysed_or_refused_naming_a_field(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)  # plausibility notes: legal
        try:
            rotor = rb.parse_model(data)
        except rb.RotorbeamError as error:
            check_refusal(error)
            return
        accepted_and_finite(rotor)


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(st.data())
def test_mutated_bytes_are_read_or_refused_in_one_line(tmp_path_factory, data):
    raw = bytearray(BASE_TEXT.encode())
    for _ in range(data.draw(st.integers(1, 4))):
        position = data.draw(st.integers(0, len(raw) - 1))
        raw[position] = data.draw(st.integers(0, 255))
    path = tmp_path_factory.mktemp("bytes") / "model.toml"
    path.write_bytes(bytes(raw))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rb.RotorbeamWarning)
        try:
            rotor = rb.load_model(path)
        except rb.RotorbeamError as error:
            check_refusal(error, path)
            return
        accepted_and_finite(rotor)


@pytest.mark.parametrize("path", sorted(HOSTILE.glob("*.toml")), ids=lambda p: p.name)
def test_hostile_file_is_refused_in_one_line(path, capsys):
    status = main(["show", str(path)])
    out, err = capsys.readouterr()
    assert status != 0
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err
