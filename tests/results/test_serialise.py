"""The one serialiser (:func:`rotorbeam.results.document`): a result's arrays read back
exactly from its JSON text, every quantity with its unit, NaN, inf and complex as the
module documents them, and every result type of the package serialises.

Every comparison of numbers is exact (``np.array_equal``): JSON holds Python's
shortest repr of a double, which reads back as the same double, so any difference is
a bug, not round-off.
"""

from __future__ import annotations

import importlib
import inspect
import json
import math
import pkgutil
import warnings

import numpy as np
import pytest

import rotorbeam as rb
from rotorbeam.analysis.frf import frf
from rotorbeam.analysis.harmonic import HarmonicStates
from rotorbeam.analysis.magnetic import sensitivity
from rotorbeam.analysis.pedestals import PedestalResponse, pedestal_response
from rotorbeam.analysis.static import journal_loads
from rotorbeam.api684 import api684_checks
from rotorbeam.results import DataSpec, Tabular, Variable, document, json_array, json_value
from rotorbeam.torsion.interference import interference_diagram
from rotorbeam.torsion.response import Excitation
from rotorbeam.torsion.response import forced_response as torsional_response

from conftest import EXAMPLES


def read_back(result: Tabular) -> dict:
    """The document through JSON text, as a program reading ``--json`` gets it."""
    return json.loads(json.dumps(document(result), allow_nan=False))


def as_array(values: object) -> np.ndarray:
    """A JSON array back to floats: null NaN, "inf"/"-inf" the infinities."""
    table = {None: math.nan, "inf": math.inf, "-inf": -math.inf}

    def number(v):
        if isinstance(v, list):
            return [number(x) for x in v]
        return table[v] if v is None or isinstance(v, str) else v

    return np.array(number(values), dtype=float)


class Made(Tabular):
    """A result made for the test: NaN, inf, complex and an integer coordinate."""

    warnings = ("a   warning\n on two lines",)

    def _data(self) -> DataSpec:
        return DataSpec(
            title="made",
            dims=("speed", "position"),
            coords={
                "speed": Variable(("speed",), np.array([0.0, 1.5]), "rad/s"),
                "position": Variable(("position",), np.array([1, 2, 3]), "1"),
                "side": Variable(("position",), np.array(["a", "b", "c"]), ""),
            },
            data={
                "value": Variable(
                    ("speed", "position"),
                    np.array([[np.nan, np.inf, -np.inf], [0.1, 1 / 3, -2e-300]]),
                    "m",
                ),
                "W": Variable(
                    ("speed", "position"),
                    np.array([[1 + 2j, -0.5j, np.nan], [3.0, np.inf + 1j, 1e-17 - 1e300j]]),
                    "N m",
                ),
            },
            attrs={"solver": "chain", "top": 2.5, "none": float("nan"), "count": 3},
            attr_units={"top": "rad/s"},
        )


def test_nan_inf_and_complex_as_documented():
    doc = read_back(Made())
    assert doc["value"] == [[None, "inf", "-inf"], [0.1, 1 / 3, -2e-300]]
    # A complex array is two keys, _real and _imag, with the variable's unit and dims.
    assert "W" not in doc and doc["units"]["W_real"] == doc["units"]["W_imag"] == "N m"
    assert doc["dims"]["W_imag"] == ["speed", "position"]
    W = as_array(doc["W_real"]) + 1j * as_array(doc["W_imag"])
    wanted = Made()._data().data["W"].values
    assert np.array_equal(W.real, wanted.real, equal_nan=True)
    assert np.array_equal(W.imag, wanted.imag, equal_nan=True)
    assert doc["side"] == ["a", "b", "c"] and "side" not in doc["units"]
    assert doc["position"] == [1, 2, 3] and isinstance(doc["position"][0], int)
    assert doc["none"] is None and doc["count"] == 3 and doc["solver"] == "chain"
    assert doc["units"]["top"] == "rad/s" and doc["units"]["speed"] == "rad/s"
    assert doc["warnings"] == ["a warning on two lines"]
    assert list(doc)[0] == "title" and list(doc)[-3:] == ["dims", "units", "warnings"]


def test_context_comes_after_the_title_with_its_units_and_never_twice():
    doc = document(Made(), {"x": np.float64(0.5), "model": "m"}, {"x": "m"})
    assert list(doc)[:3] == ["title", "x", "model"]
    assert doc["x"] == 0.5 and type(doc["x"]) is float and doc["units"]["x"] == "m"
    with pytest.raises(ValueError, match="'speed' twice"):
        document(Made(), {"speed": 1.0})


def test_json_value_of_scalars_and_containers():
    assert json_value(np.float32(0.5)) == 0.5 and type(json_value(np.int64(2))) is int
    assert json_value(np.bool_(True)) is True
    assert json_value(complex(1, -np.inf)) == [1.0, "-inf"]
    assert json_value({"a": (np.nan, 1)}) == {"a": [None, 1]}
    assert json_value(rb.RootCount(None, None)) == {"found": None, "expected": None}
    assert json_array(np.array(7.0)) == 7.0
    with pytest.raises(TypeError):
        json_value(object())
    with pytest.raises(TypeError):
        json_array(np.array([1j]))


@pytest.fixture(scope="module")
def response(paper_rotor):
    return rb.unbalance_response(paper_rotor, np.linspace(0.0, 4000.0, 9), at=[0.1, 0.5])


def test_response_round_trip_is_exact(response):
    doc = read_back(response)
    assert np.array_equal(doc["speed"], response.speed)
    assert np.array_equal(doc["x"], response.x)
    assert np.array_equal(as_array(doc["amplitude"]), response.amplitude)
    for name in ("W", "Psi", "Q", "M", "W_backward", "M_backward"):
        values = getattr(response, name)
        assert np.array_equal(as_array(doc[f"{name}_real"]), values.real), name
        assert np.array_equal(as_array(doc[f"{name}_imag"]), values.imag), name
        assert doc["dims"][f"{name}_real"] == ["speed", "position"]
    assert doc["units"]["M_real"] == "N m" and doc["units"]["Q_imag"] == "N"
    assert doc["solver"] == response.solver and doc["direction"] == "forward"


#: The API checks' values and limits: one unit a row, named by the "unit" array beside.
PER_ROW = {"value", "limit"}


def _units_cover_every_number(doc: dict, where: str) -> None:
    """Every key holding a number (or numbers) has a unit; nested documents too."""
    skip = {"title", "dims", "units", "warnings"} | (PER_ROW if "unit" in doc else set())
    for key, value in doc.items():
        if key in skip:
            continue
        if isinstance(value, dict) and "units" in value:
            _units_cover_every_number(value, f"{where}.{key}")
            continue
        if isinstance(value, list) and value and isinstance(value[0], dict) and "units" in value[0]:
            for k, item in enumerate(value):
                _units_cover_every_number(item, f"{where}.{key}[{k}]")
            continue
        flat = list(_leaves(value))
        numbers = [v for v in flat if isinstance(v, float) and not isinstance(v, bool)]
        if numbers and key not in doc["units"]:
            # counts and numbers (ints) may be unitless; a float never is
            raise AssertionError(f"{where}: {key!r} has numbers but no unit")


def _leaves(value):
    if isinstance(value, list):
        for v in value:
            yield from _leaves(v)
    elif isinstance(value, dict):
        for v in value.values():
            yield from _leaves(v)
    else:
        yield value


def _tabular_types() -> set[type]:
    """Every Tabular subclass defined in the package, found by importing every module."""
    found = set()
    for info in pkgutil.walk_packages(rb.__path__, "rotorbeam."):
        if info.name.split(".")[-1].startswith("_") or ".cli" in info.name:
            continue
        module = importlib.import_module(info.name)
        for _, item in inspect.getmembers(module, inspect.isclass):
            if issubclass(item, Tabular) and item is not Tabular and item.__module__ == info.name:
                found.add(item)
    return found


@pytest.fixture(scope="module")
def every_result(paper_rotor, response):
    rotor = paper_rotor
    whirl = rb.whirl_frequencies(rotor, 400.0, count=2)
    pedestals = rb.load_model(EXAMPLES / "friswell_pedestals.toml")
    amb = rb.load_model(EXAMPLES / "magnetic" / "amb_rotor.toml")
    train = EXAMPLES / "torsion" / "train.toml"
    turbine = rb.load_model(EXAMPLES / "steam_turbine.toml")
    with warnings.catch_warnings():  # the turbine's table range: not what is tested here
        warnings.simplefilter("ignore")
        assessment = api684_checks(turbine, turbine.machine, count=2, stability_points=3)
        forced = rb.forced_response(turbine, np.array([300.0, 600.0]), at=[0.44])
    items = [
        response,
        rb.shaft_stresses(rotor, 437.0, resolution=20),
        rb.critical_speeds(rotor, count=2),
        rb.campbell(rotor, np.linspace(0.0, 1000.0, 3), count=2),
        rb.critical_mode_shapes(rotor, count=1, resolution=20)[0],
        rb.resonance_peaks(rotor, at=0.2, count=2),
        rb.critical_speed_map(rotor, np.logspace(6.0, 9.0, 3), count=2),
        rb.characteristic(rotor, np.array([100.0 + 1j, 200.0]), np.array([0.0, 10.0])),
        rb.level1_stability(rotor, speed=400.0, at=0.4, points=3, count=1, q_max=1e7),
        rb.separation_margins(
            np.array([300.0, 900.0]), np.array([8.0, np.nan]), min_speed=400.0, mcs=800.0
        ),
        whirl,
        whirl.forward,
        rb.static_line(rotor),
        forced,
        frf(rotor, inputs=[(0.1, "y")], outputs=[0.5], frequencies=np.array([10.0, 100.0])),
        rb.torsional(train, count=2),
        interference_diagram(train, count=2),
        torsional_response(train, np.array([80.0, 400.0]), [Excitation(0.0, 100.0)]),
        pedestal_response(pedestals, [100.0, 400.0]),
        sensitivity(amb, 1, np.array([10.0, 100.0, 1000.0])),
        journal_loads(rotor),
        HarmonicStates(
            forward=np.ones((2, 1, 4, 1), complex),
            backward=np.zeros((2, 1, 4, 1), complex),
            condition=np.array([1.0, np.inf]),
        ),
        assessment,
        *assessment.modes,
        *[m.unbalance for m in assessment.modes if m.unbalance is not None],
    ]
    return {type(r): r for r in items}


def test_every_result_type_of_the_package_serialises(every_result):
    missing = _tabular_types() - set(every_result)
    assert not missing, f"no example of {sorted(t.__name__ for t in missing)} in the test"
    for kind, result in every_result.items():
        doc = read_back(result)
        assert doc["title"], kind
        assert isinstance(doc["warnings"], list), kind
        _units_cover_every_number(doc, kind.__name__)
        spec = result.data_spec()
        for name, var in [*spec.coords.items(), *spec.data.items()]:
            values = np.asarray(var.values)
            if np.iscomplexobj(values):
                assert np.array_equal(as_array(doc[f"{name}_real"]), values.real, equal_nan=True), (
                    kind,
                    name,
                )
            elif values.dtype.kind in "fiu":
                assert np.array_equal(as_array(doc[name]), values, equal_nan=True), (kind, name)


def test_an_assessment_nests_its_modes_and_loads(every_result):
    from rotorbeam.api684.assessment import Assessment

    assessment = every_result[Assessment]
    doc = read_back(assessment)
    assert doc["verdict"] == assessment.verdict
    assert len(doc["modes"]) == len(assessment.modes)
    first = assessment.modes[0]
    assert doc["modes"][0]["name"] == [c.name for c in first.checks]
    assert doc["modes"][0]["units"]["speed"] == "rad/s"
    assert np.array_equal(doc["journal_loads"]["load"], assessment.loads.load)
    assert doc["journal_loads"]["units"]["load"] == "N"


def test_pedestal_response_document_is_the_arrays():
    # Built by hand: the document holds these exact numbers, on (speed, bearing).
    forward = np.array([[1e-6 + 1e-7j, 2e-6], [3e-6j, 4e-6]])
    backward = np.array([[1e-7, 0.0], [0.0, -1e-7j]])
    result = PedestalResponse(
        speed=np.array([10.0, 20.0]),
        bearing=np.array([1, 2]),
        x=np.array([0.0, 1.0]),
        forward=forward,
        backward=backward,
        shaft_forward=forward * 2,
        shaft_backward=backward * 2,
    )
    doc = read_back(result)
    assert doc["dims"]["major"] == ["speed", "bearing"]
    assert np.array_equal(doc["major"], np.abs(forward) + np.abs(backward))
    assert np.array_equal(doc["forward_imag"], forward.imag)
    assert doc["bearing"] == [1, 2] and doc["units"]["x"] == "m"
