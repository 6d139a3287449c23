"""Study files: what to vary in a model file, how to sample it, and what to compute.

A study file is TOML (see ``docs/studies.md`` for the whole schema)::

    model = "rotor.toml"                  # relative to the study file
    [[parameters]]
    name = "k"                            # the name in the outputs
    set = ["bearings[*].k"]               # one value into several fields
    values = [1e6, 1e7, 1e8]              # grid values ...
    [[parameters]]
    name = "m2"
    set = ["disks[2].mass"]
    distribution = { kind = "truncnormal", mean = 4.77, std = 0.05, low = 4.6, high = 4.9 }
    [sampling]
    method = "grid"                       # grid | random | lhs | sobol
    samples = 256                         # random / lhs / sobol
    seed = 0
    [outputs]
    critical_speeds = 3
    peak_response = true
    max_stress = true
    api684 = true

A path addresses the model file's own tables and keys as the loader's errors name
them, arrays of tables numbered from 1: ``bearings[1].k``, ``bearings[*].k`` (every
bearing), ``disks[2].mass``, ``segments[3].diameter``, ``materials.steel.E``,
``analysis.allowable_stress``. Values go into a copy of the model file's TOML data,
and :func:`rotorbeam.io.parse_model` builds each variant, so a variant obeys every
rule a model file does. Before anything runs, :func:`load_study` checks each
parameter alone: every path leads to a table of the model file, and the loader
accepts the model at the parameter's probe values (:func:`probe_values`: the grid
values, or the ends of the distribution's support); what fails is reported for
every parameter at once.
"""

from __future__ import annotations

import copy
import hashlib
import math
import re
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rotorbeam.errors import RotorbeamError, field_error
from rotorbeam.io import parse_model

__all__ = [
    "DISTRIBUTIONS",
    "METHODS",
    "Distribution",
    "Outputs",
    "Parameter",
    "Sampling",
    "Study",
    "apply_values",
    "load_study",
    "parse_path",
    "parse_study",
    "probe_values",
    "unit_of",
]

METHODS = ("grid", "random", "lhs", "sobol")
#: Each distribution kind and its keys (every key required).
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
    "truncnormal": ("mean", "std", "low", "high"),
}
#: An unbounded end of a normal distribution is probed this many standard deviations
#: out: a field with a sign rule (a stiffness, a mass, a diameter) then refuses it.
FAR = 1e6
_TOP = {"model", "parameters", "sampling", "outputs"}
#: Names of outputs and dimensions, which a parameter cannot take.
RESERVED = {
    "sample",
    "mode",
    "direction",
    "critical_speed",
    "log_dec",
    "peak_response",
    "peak_speed",
    "max_stress",
    "max_stress_speed",
    "margin_surplus",
    "status",
    "message",
    "notes",
    "method",
    "api684_status",
    "api684_failures",
}
_PARAMETER = {"name", "set", "values", "distribution"}
_SAMPLING = {"method", "samples", "seed", "batch"}
_OUTPUTS = {
    "critical_speeds",
    "peak_response",
    "max_stress",
    "api684",
    "at",
    "peak_points",
    "stress_speeds",
}
_STEP = re.compile(r"(?P<key>[A-Za-z_][A-Za-z0-9_-]*)(?:\[(?P<index>\*|[0-9]+)\])?")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,59}")
#: SI units of the model file's keys, for column headers and attributes.
_UNITS = {
    "length": "m",
    "diameter": "m",
    "inner_diameter": "m",
    "x": "m",
    "eccentricity": "m",
    "mass": "kg",
    "Jd": "kg m^2",
    "Jp": "kg m^2",
    "phase": "rad",
    "k": "N/m",
    "c": "N s/m",
    "E": "Pa",
    "G": "Pa",
    "nu": "1",
    "rho": "kg/m^3",
    "shear_coefficient": "1",
    "allowable_stress": "Pa",
    "min_speed": "rad/s",
    "mcs": "rad/s",
    "trip": "rad/s",
}


def unit_of(path: str) -> str:
    """The SI unit of the field a path ends in (``"N/m"`` for ``bearings[1].k``)."""
    key = path.rsplit(".", 1)[-1]
    if key in _UNITS:
        return _UNITS[key]
    if re.fullmatch(r"k[yz]{2}", key):
        return "N/m"
    if re.fullmatch(r"c[yz]{2}", key):
        return "N s/m"
    if re.fullmatch(r"m[yz]{2}", key):
        return "kg"
    return "as in the model file"


@dataclass(frozen=True)
class Distribution:
    """A probability distribution of one parameter.

    Attributes
    ----------
    kind : str
        ``"uniform"`` (``low``, ``high``), ``"normal"`` (``mean``, ``std``),
        ``"lognormal"`` (``median`` in the field's unit, ``sigma`` of its logarithm)
        or ``"truncnormal"`` (``mean``, ``std``, cut to ``[low, high]``).
    values : tuple of (str, float)
        The keys and their numbers, in the order of :data:`DISTRIBUTIONS`.
    """

    kind: str
    values: tuple[tuple[str, float], ...]

    def __getitem__(self, key: str) -> float:
        return dict(self.values)[key]

    def support(self) -> tuple[float, float]:
        """The lowest and highest value the distribution can give."""
        if self.kind in ("uniform", "truncnormal"):
            return self["low"], self["high"]
        if self.kind == "lognormal":
            return 0.0, math.inf
        return -math.inf, math.inf


@dataclass(frozen=True)
class Parameter:
    """One varied quantity.

    Attributes
    ----------
    name : str
        Its name in the outputs.
    paths : tuple of str
        The model fields it sets, as written (``"bearings[*].k"``).
    values : tuple of float or None
        Grid values.
    distribution : Distribution or None
        For ``random``, ``lhs`` and ``sobol`` sampling.
    unit : str
        The SI unit of its fields.
    """

    name: str
    paths: tuple[str, ...]
    values: tuple[float, ...] | None
    distribution: Distribution | None
    unit: str


@dataclass(frozen=True)
class Sampling:
    """How the samples are drawn: ``method``, ``samples`` (random methods), ``seed``,
    and ``batch`` (samples per task; ``None``: chosen from the count and workers)."""

    method: str = "grid"
    samples: int | None = None
    seed: int = 0
    batch: int | None = None


@dataclass(frozen=True)
class Outputs:
    """What is computed for every sample.

    Attributes
    ----------
    critical_speeds : int
        Forward and backward critical speeds of each sample (with their log
        decrements when damped), ``>= 1``.
    peak_response : bool
        The largest resonance peak of the unbalance response at ``at`` and its speed.
    max_stress : bool
        The largest reduced stress amplitude along the shaft at the resonance peaks
        (and at ``stress_speeds``), and the speed of it.
    api684 : bool
        The API 684 checks where the model file has a ``[machine]`` table.
    at : float or None
        Where the response is read, m (default: each variant's first disk).
    peak_points : int
        Speeds of the sampled sweep from 0 to 1.25 times the highest forward
        critical speed that seeds the peak search.
    stress_speeds : tuple of float
        More spin speeds for ``max_stress``, rad/s.
    """

    critical_speeds: int = 3
    peak_response: bool = True
    max_stress: bool = False
    api684: bool = False
    at: float | None = None
    peak_points: int = 201
    stress_speeds: tuple[float, ...] = ()


@dataclass(frozen=True)
class Study:
    """A validated study file.

    Attributes
    ----------
    source : Path
        The study file.
    model_path : Path
        The model file it varies.
    model_data : dict
        The model file's TOML data (copied before each variant is made).
    parameters : tuple of Parameter
    sampling : Sampling
    outputs : Outputs
    digest : str
        SHA-256 of the study file, the model file and the bearing tables it reads:
        a run's results are only resumed by the same digest.
    """

    source: Path
    model_path: Path
    model_data: dict = field(repr=False)
    parameters: tuple[Parameter, ...]
    sampling: Sampling
    outputs: Outputs
    digest: str

    @property
    def names(self) -> tuple[str, ...]:
        """The parameters' names, in order."""
        return tuple(p.name for p in self.parameters)


# --- paths ----------------------------------------------------------------------


def parse_path(path: str) -> tuple[tuple[str, str | None], ...]:
    """The steps of a path: ``"bearings[*].k"`` is ``(("bearings", "*"), ("k", None))``.

    Raises
    ------
    RotorbeamError
        If the text is not ``key``, ``key[N]`` or ``key[*]`` steps joined by dots.
    """
    if not isinstance(path, str):
        raise RotorbeamError(f"{path!r}: a path must be a string like 'bearings[1].k'")
    steps = []
    for part in path.split("."):
        match = _STEP.fullmatch(part)
        if match is None:
            raise RotorbeamError(
                f"{path!r}: not a path; write tables and keys as in the model file, arrays "
                "numbered from 1: 'bearings[1].k', 'bearings[*].k', 'materials.steel.E'"
            )
        steps.append((match["key"], match["index"]))
    if steps[-1][1] is not None:
        raise RotorbeamError(f"{path!r}: a path must end in a key, not an array item")
    return tuple(steps)


def _targets(data: dict[str, Any], path: str) -> list[tuple[dict[str, Any], str]]:
    """The (table, key) pairs a path sets in ``data``; every table on the way must exist."""
    steps = parse_path(path)
    tables: list[tuple[dict[str, Any], str]] = [(data, "")]
    for key, index in steps[:-1]:
        found = []
        for table, where in tables:
            here = f"{where}.{key}" if where else key
            if key not in table:
                raise RotorbeamError(f"{path!r}: the model file has no {here!r}")
            value = table[key]
            if index is None:
                if not isinstance(value, dict):
                    raise RotorbeamError(f"{path!r}: {here!r} is not a table")
                found.append((value, here))
                continue
            if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
                raise RotorbeamError(f"{path!r}: {here!r} is not an array of tables")
            if index == "*":
                found += [(v, f"{here}[{i}]") for i, v in enumerate(value, start=1)]
            elif not 1 <= int(index) <= len(value):
                raise RotorbeamError(
                    f"{path!r}: the model file has {len(value)} {key} (numbered from 1), "
                    f"no {here}[{int(index)}]"
                )
            else:
                found.append((value[int(index) - 1], f"{here}[{int(index)}]"))
        tables = found
    key = steps[-1][0]
    return [(table, key) for table, _ in tables]


def apply_values(data: dict[str, Any], settings: dict[str, float]) -> dict[str, Any]:
    """A copy of the model file's ``data`` with each path set to its value.

    Parameters
    ----------
    data : dict
        The model file's TOML data (not modified).
    settings : dict
        Path to value (``{"bearings[*].k": 1e7}``).

    Returns
    -------
    dict
    """
    variant = copy.deepcopy(data)
    for path, value in settings.items():
        for table, key in _targets(variant, path):
            # A whole number into an integer field stays an integer (``analysis.modes``).
            old = table.get(key)
            whole = isinstance(value, float) and value.is_integer()
            if isinstance(old, int) and not isinstance(old, bool) and whole:
                table[key] = int(value)
            else:
                table[key] = value
    return variant


# --- the study file -------------------------------------------------------------


def _number(where: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(where, "must be a number", value=value)
    number = float(value)
    if not math.isfinite(number):
        raise field_error(where, "must be a finite number", value=value)
    return number


def _check_keys(table: object, where: str, allowed: set[str]) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise field_error(where, "must be a table", value=table)
    for key in table:
        if key not in allowed:
            raise field_error(
                f"{where}.{key}" if where else key,
                f"unknown key; allowed: {', '.join(sorted(allowed))}",
                value=table[key],
            )
    return table


def _distribution(where: str, table: object) -> Distribution:
    if not isinstance(table, dict):
        raise field_error(where, "must be a table like { kind = 'uniform', ... }", value=table)
    kind = table.get("kind")
    if kind not in DISTRIBUTIONS:
        raise field_error(
            f"{where}.kind", f"must be one of {', '.join(map(repr, DISTRIBUTIONS))}", value=kind
        )
    keys = DISTRIBUTIONS[kind]
    _check_keys(table, where, {"kind", *keys})
    values = {}
    for key in keys:
        if key not in table:
            raise field_error(f"{where}.{key}", f"missing: a {kind} distribution needs it")
        values[key] = _number(f"{where}.{key}", table[key])
    for key in ("std", "sigma"):
        if key in values and not values[key] > 0:
            raise field_error(f"{where}.{key}", "must be > 0", value=values[key])
    if "median" in values and not values["median"] > 0:
        raise field_error(
            f"{where}.median", "must be > 0 (a lognormal value)", value=values["median"]
        )
    if "low" in values and not values["low"] < values["high"]:
        raise field_error(
            f"{where}.high", f"must be > low = {values['low']:g}", value=values["high"]
        )
    if kind == "truncnormal" and not values["low"] <= values["mean"] <= values["high"]:
        raise field_error(f"{where}.mean", "must lie in [low, high]", value=values["mean"])
    return Distribution(kind, tuple((k, values[k]) for k in keys))


def _parameter(where: str, table: object, method: str) -> Parameter:
    table = _check_keys(table, where, _PARAMETER)
    name = table.get("name")
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise field_error(
            f"{where}.name", "must be a name of letters, digits and _ (a column name)", value=name
        )
    paths = table.get("set")
    if isinstance(paths, str):
        paths = [paths]
    if not isinstance(paths, list) or not paths or not all(isinstance(p, str) for p in paths):
        raise field_error(f"{where}.set", "must be a path or a list of paths", value=paths)
    for path in paths:
        parse_path(path)
    values = distribution = None
    if method == "grid":
        if "values" not in table:
            raise field_error(f"{where}.values", "missing: a grid study needs values")
        raw = table["values"]
        if not isinstance(raw, list) or not raw:
            raise field_error(f"{where}.values", "must be a non-empty list of numbers", value=raw)
        values = tuple(_number(f"{where}.values[{i}]", v) for i, v in enumerate(raw, start=1))
        if len(set(values)) != len(values):
            raise field_error(f"{where}.values", "a value is given twice", value=list(values))
        if "distribution" in table:
            raise field_error(f"{where}.distribution", "a grid study takes values only")
    else:
        if "distribution" not in table:
            raise field_error(
                f"{where}.distribution", f"missing: {method} sampling needs a distribution"
            )
        if "values" in table:
            raise field_error(f"{where}.values", f"{method} sampling takes a distribution only")
        distribution = _distribution(f"{where}.distribution", table["distribution"])
    units = {unit_of(p) for p in paths}
    return Parameter(
        name=name,
        paths=tuple(paths),
        values=values,
        distribution=distribution,
        unit=units.pop() if len(units) == 1 else "mixed: " + ", ".join(sorted(units)),
    )


def _sampling(table: object) -> Sampling:
    table = _check_keys(table, "sampling", _SAMPLING)
    method = table.get("method", "grid")
    if method not in METHODS:
        raise field_error("sampling.method", f"must be one of {', '.join(METHODS)}", value=method)
    samples = table.get("samples")
    if method == "grid":
        if samples is not None:
            raise field_error("sampling.samples", "a grid has one sample per combination of values")
    else:
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            raise field_error("sampling.samples", "must be a whole number >= 1", value=samples)
        if method == "sobol" and samples & (samples - 1):
            raise field_error(
                "sampling.samples",
                "sobol sampling needs a power of 2 (its balance properties hold only then)",
                value=samples,
            )
    seed = table.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise field_error("sampling.seed", "must be a whole number >= 0", value=seed)
    batch = table.get("batch")
    if batch is not None and (isinstance(batch, bool) or not isinstance(batch, int) or batch < 1):
        raise field_error("sampling.batch", "must be a whole number >= 1", value=batch)
    return Sampling(method=method, samples=samples, seed=seed, batch=batch)


def _outputs(table: object) -> Outputs:
    table = _check_keys(table, "outputs", _OUTPUTS)
    count = table.get("critical_speeds", 3)
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= 20:
        raise field_error("outputs.critical_speeds", "must be a whole number 1 to 20", value=count)
    flags = {}
    for key in ("peak_response", "max_stress", "api684"):
        value = table.get(key, Outputs.__dataclass_fields__[key].default)
        if not isinstance(value, bool):
            raise field_error(f"outputs.{key}", "must be true or false", value=value)
        flags[key] = value
    at = table.get("at")
    if at is not None:
        at = _number("outputs.at", at)
    points = table.get("peak_points", 201)
    if isinstance(points, bool) or not isinstance(points, int) or not 3 <= points <= 100_000:
        raise field_error("outputs.peak_points", "must be a whole number 3 to 100000", value=points)
    speeds = table.get("stress_speeds", [])
    if not isinstance(speeds, list):
        raise field_error(
            "outputs.stress_speeds", "must be a list of speeds in rad/s", value=speeds
        )
    speeds = tuple(_number(f"outputs.stress_speeds[{i}]", v) for i, v in enumerate(speeds, 1))
    if any(s <= 0 for s in speeds):
        raise field_error("outputs.stress_speeds", "speeds must be > 0 rad/s", value=list(speeds))
    return Outputs(critical_speeds=count, at=at, peak_points=points, stress_speeds=speeds, **flags)


def probe_values(parameter: Parameter) -> tuple[float, ...]:
    """The values of one parameter the loader is asked about before a study runs.

    The grid values; for a distribution, the ends of its support, where an
    unbounded end is probed far out (``mean -+ 1e6 std`` for a normal: it can give
    a negative value, which a stiffness, a mass or a length refuses; the upper
    tail of a lognormal at its ``1 - 1e-12`` quantile), and its centre.
    """
    if parameter.values is not None:
        return tuple(dict.fromkeys(parameter.values))
    d = parameter.distribution
    assert d is not None
    if d.kind == "normal":
        return (d["mean"] - FAR * d["std"], d["mean"], d["mean"] + FAR * d["std"])
    if d.kind == "lognormal":
        # The support starts at 0 (never reached): probe the far lower tail likewise.
        z = 7.034  # the normal's 1 - 1e-12 quantile
        return (
            d["median"] * math.exp(-z * d["sigma"]),
            d["median"],
            d["median"] * math.exp(z * d["sigma"]),
        )
    low, high = d.support()
    return (low, 0.5 * (low + high) if d.kind == "uniform" else d["mean"], high)


def _probe(study_data: dict[str, Any], base: Path, parameter: Parameter) -> str | None:
    """Why the loader refuses the model with this parameter at a probe value (None: it
    accepts them all)."""

    for value in probe_values(parameter):
        settings = dict.fromkeys(parameter.paths, value)
        try:
            variant = apply_values(study_data, settings)
            variant.pop("machine", None)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # unit-slip notes are not refusals
                parse_model(variant, base=base)
        except RotorbeamError as error:
            where = (
                f"its {parameter.distribution.kind} distribution can give {value:g}"
                if parameter.distribution is not None
                else f"value {value:g}"
            )
            return f"{where}, which the model refuses: {error}"
    return None


def _digest(study_bytes: bytes, model_path: Path, model_data: dict[str, Any]) -> str:
    digest = hashlib.sha256()
    digest.update(study_bytes)
    digest.update(model_path.read_bytes())
    for bearing in model_data.get("bearings", []) or []:
        table = bearing.get("table") if isinstance(bearing, dict) else None
        if isinstance(table, str):
            csv = model_path.parent / table
            if csv.is_file():
                digest.update(csv.read_bytes())
    return digest.hexdigest()


def _read_toml(path: Path, what: str) -> tuple[bytes, dict[str, Any]]:
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise RotorbeamError(f"{path}: cannot read the {what} ({error.strerror})") from None
    try:
        return raw, tomllib.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise RotorbeamError(f"{path}: not a valid TOML {what} ({error})") from None


def parse_study(data: dict[str, Any], *, source: Path, raw: bytes = b"") -> Study:
    """Validate a study file's TOML data (see :func:`load_study`)."""
    _check_keys(data, "", _TOP)
    model = data.get("model")
    if not isinstance(model, str) or not model:
        raise field_error(
            "model", "missing: the model file, relative to the study file", value=model
        )
    model_path = (source.parent / model).resolve()
    _, model_data = _read_toml(model_path, "model file")
    sampling = _sampling(data.get("sampling", {}))
    outputs = _outputs(data.get("outputs", {}))
    entries = data.get("parameters")
    if not isinstance(entries, list) or not entries:
        raise field_error("parameters", "missing: give at least one [[parameters]] table")
    parameters = tuple(
        _parameter(f"parameters[{i}]", entry, sampling.method)
        for i, entry in enumerate(entries, start=1)
    )
    names = [p.name for p in parameters]
    for i, name in enumerate(names, start=1):
        if name in RESERVED:
            raise field_error(
                f"parameters[{i}].name", "is the name of an output or dimension", value=name
            )
    for i, name in enumerate(names, start=1):
        if names.index(name) != i - 1:
            raise field_error(f"parameters[{i}].name", "used twice", value=name)
    # Every parameter alone, at its probe values: all refusals reported at once.
    problems = []
    for i, parameter in enumerate(parameters, start=1):
        try:
            problem = _probe(model_data, model_path.parent, parameter)
        except RotorbeamError as error:  # a path to nothing
            problem = str(error)
        if problem is not None:
            problems.append(f"parameters[{i}] ({parameter.name!r}): {problem}")
    if problems:
        raise RotorbeamError(
            f"{source}: nothing was run; "
            + "; ".join(problems)
            + (
                " (a normal distribution is unbounded: use truncnormal with low and high, "
                "or lognormal, for a quantity with a sign rule)"
                if any("its normal distribution can give" in p for p in problems)
                else ""
            )
        )
    return Study(
        source=source,
        model_path=model_path,
        model_data=model_data,
        parameters=parameters,
        sampling=sampling,
        outputs=outputs,
        digest=_digest(raw, model_path, model_data),
    )


def load_study(path: str | Path) -> Study:
    """Read and validate a study file.

    Parameters
    ----------
    path : str or Path
        The study file (TOML).

    Returns
    -------
    Study

    Raises
    ------
    RotorbeamError
        Naming the study file's field for a bad entry; for the parameters, every
        path to nothing and every value the model refuses, per parameter, before
        anything runs.
    """
    source = Path(path).resolve()
    raw, data = _read_toml(source, "study file")
    try:
        return parse_study(data, source=source, raw=raw)
    except RotorbeamError as error:
        if str(error).startswith(str(source)):
            raise
        raise RotorbeamError(f"{source}: {error}") from None
