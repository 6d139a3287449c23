"""What the machine is: operating speeds, probes, close clearances, stages (a ``[machine]`` table).

The data the API 684 / 617 checks (:mod:`rotorbeam.api684`) need beyond the
rotor itself, read from a model file's optional ``[machine]`` table by
:func:`rotorbeam.io.load_model` and carried by the rotor as :attr:`Rotor.machine
<rotorbeam.model.Rotor.machine>`. Speeds in rad/s, positions and clearances in m,
powers in W, loads in N: SI like the rest of the file. Errors name the field as the
file does, numbered from 1 (``machine.stages[2].power``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rotorbeam.display import RPM
from rotorbeam.errors import RotorbeamError, field_error, positive

__all__ = [
    "KINDS",
    "anticipated_cross_coupling",
    "STANDARDS",
    "STAGE_FACTOR",
    "Clearance",
    "Machine",
    "Stage",
    "machine_from_table",
    "machine_table",
    "positions",
]

#: Machine kinds and their stage factor ``B_c`` of the anticipated cross-coupling.
STAGE_FACTOR = {"centrifugal-compressor": 3.0, "axial-compressor": 1.5, "turbine": 1.5}
#: Kinds of machine: the stage kinds, a pump (API 610) and any other machine (no q_A).
KINDS = ("centrifugal-compressor", "axial-compressor", "turbine", "pump", "other")
#: The purchase standard that applies to each kind of machine. rotorbeam's lateral
#: checks are API 684's methods with the API 617 8th ed. criteria restated in the
#: project's spec (shared/spec/API684.md) as defaults; for a steam turbine API 612
#: applies, for a pump API 610: where their criteria differ, the user's standard wins.
STANDARDS = {
    "centrifugal-compressor": "API 617",
    "axial-compressor": "API 617",
    "turbine": "API 612 (special-purpose steam turbines)",
    "pump": "API 610",
    "other": "none given (API 617's criteria used)",
}


@dataclass(frozen=True)
class Stage:
    """One impeller or blade row, for the anticipated cross-coupling ``q_A``.

    Parameters
    ----------
    x : float
        Axial position, m (where its cross-coupling is applied).
    power : float
        Rated power of the stage, W.
    diameter : float
        Impeller (or blade) diameter ``D_c``, m.
    height : float
        Smallest flow-path height ``H_c`` at the diffuser or impeller exit, m.
    density_ratio : float
        Discharge-to-suction gas density ratio ``rho_d / rho_s`` (>= 1; only
        centrifugal stages use it).
    kind : str or None
        ``"centrifugal-compressor"``, ``"axial-compressor"`` or ``"turbine"``; ``None``
        takes the machine's.
    """

    x: float
    power: float
    diameter: float
    height: float
    density_ratio: float = 1.0
    kind: str | None = None

    def __post_init__(self) -> None:
        if isinstance(self.x, bool) or not isinstance(self.x, int | float | np.number):
            raise field_error("x", "must be an axial position in m", value=self.x)
        if not math.isfinite(float(self.x)):
            raise field_error("x", "must be a finite axial position in m", value=self.x)
        object.__setattr__(self, "x", float(self.x))
        object.__setattr__(self, "power", positive("power", self.power, "W"))
        object.__setattr__(self, "diameter", positive("diameter", self.diameter, "m"))
        object.__setattr__(self, "height", positive("height", self.height, "m"))
        ratio = positive("density_ratio", self.density_ratio, "(dimensionless)")
        if ratio < 1.0:
            raise field_error(
                "density_ratio", "must be >= 1 (discharge over suction density)", value=ratio
            )
        object.__setattr__(self, "density_ratio", ratio)
        if self.kind is not None and self.kind not in STAGE_FACTOR:
            raise field_error(
                "kind", f"must be one of {', '.join(map(repr, STAGE_FACTOR))}", value=self.kind
            )


@dataclass(frozen=True)
class Clearance:
    """A close clearance (seal, impeller eye) for the clearance check.

    Parameters
    ----------
    x : float
        Axial position, m.
    diametral : float
        Minimum diametral clearance there, m.
    name : str
        Label in tables.
    """

    x: float
    diametral: float
    name: str = ""

    def __post_init__(self) -> None:
        if isinstance(self.x, bool) or not isinstance(self.x, int | float | np.number):
            raise field_error("x", "must be an axial position in m", value=self.x)
        object.__setattr__(self, "x", float(self.x))
        object.__setattr__(self, "diametral", positive("diametral", self.diametral, "m"))
        if not isinstance(self.name, str):
            raise field_error("name", "must be a string", value=self.name)


@dataclass(frozen=True)
class Machine:
    """The operating data of the machine that the API checks need.

    Parameters
    ----------
    min_speed : float
        Minimum operating speed, rad/s.
    mcs : float
        Maximum continuous speed, rad/s (``>= min_speed``).
    trip : float or None
        Trip speed, rad/s (``>= mcs``); ``None`` if not given.
    kind : str
        ``"centrifugal-compressor"``, ``"axial-compressor"``, ``"turbine"``, ``"pump"``
        or ``"other"``.
    probes : tuple of float
        Axial positions of the vibration probes, m.
    clearances : tuple of Clearance
        Close clearances.
    stages : tuple of Stage
        Stages, for the anticipated cross-coupling.
    journal_loads : tuple of float
        Static load of each bearing, N, in the order of the model's bearings (for the
        API unbalance ``U = 6350 W / N``); empty (the default): computed from the
        rotor's weight (:func:`rotorbeam.analysis.static.journal_loads`).
    """

    min_speed: float
    mcs: float
    trip: float | None = None
    kind: str = "centrifugal-compressor"
    probes: tuple[float, ...] = ()
    clearances: tuple[Clearance, ...] = ()
    stages: tuple[Stage, ...] = ()
    journal_loads: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        min_speed = positive("min_speed", self.min_speed, "rad/s")
        mcs = positive("mcs", self.mcs, "rad/s")
        if mcs < min_speed:
            raise field_error("mcs", f"must be >= min_speed = {min_speed:g} rad/s", value=self.mcs)
        object.__setattr__(self, "min_speed", min_speed)
        object.__setattr__(self, "mcs", mcs)
        if self.trip is not None:
            trip = positive("trip", self.trip, "rad/s")
            if trip < mcs:
                raise field_error("trip", f"must be >= mcs = {mcs:g} rad/s", value=self.trip)
            object.__setattr__(self, "trip", trip)
        if self.kind not in KINDS:
            raise field_error(
                "kind", f"must be one of {', '.join(map(repr, KINDS))}", value=self.kind
            )
        probes = []
        for i, p in enumerate(self.probes):
            if (
                isinstance(p, bool)
                or not isinstance(p, int | float | np.number)
                or not math.isfinite(p)
            ):
                raise field_error(f"probes[{i + 1}]", "must be an axial position in m", value=p)
            probes.append(float(p))
        object.__setattr__(self, "probes", tuple(probes))
        if isinstance(self.journal_loads, str) or not hasattr(self.journal_loads, "__iter__"):
            raise field_error(
                "journal_loads",
                "must be an array of loads in N, one per bearing",
                value=self.journal_loads,
            )
        loads = tuple(
            positive(f"journal_loads[{i + 1}]", w, "N") for i, w in enumerate(self.journal_loads)
        )
        object.__setattr__(self, "journal_loads", loads)
        for name, kind in (("clearances", Clearance), ("stages", Stage)):
            items = tuple(getattr(self, name))
            for i, item in enumerate(items):
                if not isinstance(item, kind):
                    raise field_error(f"{name}[{i + 1}]", f"must be a {kind.__name__}", value=item)
            object.__setattr__(self, name, items)
        if self.kind in ("pump", "other") and self.stages:
            raise field_error(
                "stages",
                f"a machine of kind {self.kind!r} has no anticipated cross-coupling "
                "(API 610 pumps; API 617's q_A is for compressors and turbines): give no "
                "stages, or the kind of the machine the stages belong to",
                value=len(self.stages),
            )

    @property
    def standard(self) -> str:
        """The purchase standard of this kind of machine (:data:`STANDARDS`)."""
        return STANDARDS[self.kind]

    def stage_kind(self, stage: Stage) -> str:
        """The kind of a stage: its own, else the machine's."""
        return stage.kind or self.kind


_MACHINE_KEYS = (
    "min_speed",
    "mcs",
    "trip",
    "kind",
    "probes",
    "journal_loads",
    "clearances",
    "stages",
)
_STAGE_KEYS = ("x", "power", "diameter", "height", "density_ratio", "kind")
_CLEARANCE_KEYS = ("x", "diametral", "name")


def _unknown(path: str, table: Mapping, allowed: Sequence[str]) -> None:
    extra = [k for k in table if k not in allowed]
    if extra:
        raise field_error(
            f"{path}.{extra[0]}",
            f"unknown key; allowed: {', '.join(allowed)}",
            value=table[extra[0]],
        )


def _records(path: str, value: object, kind, keys: Sequence[str]) -> tuple:
    if not isinstance(value, list | tuple):
        raise field_error(path, "must be an array of tables", value=value)
    out = []
    for i, entry in enumerate(value):
        where = f"{path}[{i + 1}]"
        if not isinstance(entry, Mapping):
            raise field_error(where, "must be a table", value=entry)
        _unknown(where, entry, keys)
        try:
            out.append(kind(**entry))
        except RotorbeamError as error:
            raise error.with_prefix(where) from None
        except TypeError:
            missing = [k for k in keys[:2] if k not in entry]
            raise field_error(f"{where}.{missing[0] if missing else keys[0]}", "missing") from None
    return tuple(out)


def _loads(value: object) -> tuple:
    if not isinstance(value, list | tuple):
        raise field_error("journal_loads", "must be an array of loads in N", value=value)
    return tuple(value)


def machine_from_table(data: Mapping) -> Machine:
    """The :class:`Machine` of a model file's ``[machine]`` table (speeds in rad/s, SI).

    Parameters
    ----------
    data : mapping
        The table's contents: ``min_speed``, ``mcs`` (rad/s, required), ``trip``
        (rad/s), ``kind``, ``probes`` (m), ``clearances`` (an array of tables ``x``,
        ``diametral`` m, ``name``) and ``stages`` (an array of tables ``x`` m,
        ``power`` W, ``diameter`` m, ``height`` m, ``density_ratio``, ``kind``) and
        ``journal_loads`` (N, one per bearing).

    Returns
    -------
    Machine

    Raises
    ------
    RotorbeamError
        Naming the field as ``machine.<key>`` (``machine.stages[2].power``).
    """
    if not isinstance(data, Mapping):
        raise field_error("machine", "must be a table", value=data)
    _unknown("machine", data, _MACHINE_KEYS)
    for key in ("min_speed", "mcs"):
        if key not in data:
            raise field_error(f"machine.{key}", "missing: the speed in rad/s is required")
    try:
        stages = _records("stages", data.get("stages", ()), Stage, _STAGE_KEYS)
        clearances = _records("clearances", data.get("clearances", ()), Clearance, _CLEARANCE_KEYS)
        probes = data.get("probes", ())
        if not isinstance(probes, list | tuple):
            raise field_error("probes", "must be an array of axial positions in m", value=probes)
        return Machine(
            min_speed=data["min_speed"],
            mcs=data["mcs"],
            trip=data.get("trip"),
            kind=data.get("kind", "centrifugal-compressor"),
            probes=tuple(probes),
            journal_loads=_loads(data.get("journal_loads", ())),
            clearances=clearances,
            stages=stages,
        )
    except RotorbeamError as error:
        raise error.with_prefix("machine") from None


def machine_table(machine: Machine) -> dict[str, object]:
    """The ``[machine]`` table of ``machine``: what :func:`machine_from_table` reads back.

    Keys at their defaults (no trip, no probes, ...) are left out.
    """
    table: dict[str, object] = {"min_speed": machine.min_speed, "mcs": machine.mcs}
    if machine.trip is not None:
        table["trip"] = machine.trip
    table["kind"] = machine.kind
    if machine.probes:
        table["probes"] = list(machine.probes)
    if machine.journal_loads:
        table["journal_loads"] = list(machine.journal_loads)
    clearances = []
    for c in machine.clearances:
        entry: dict[str, object] = {"x": c.x, "diametral": c.diametral}
        if c.name:
            entry["name"] = c.name
        clearances.append(entry)
    stages = []
    for st in machine.stages:
        entry = {
            "x": st.x,
            "power": st.power,
            "diameter": st.diameter,
            "height": st.height,
            "density_ratio": st.density_ratio,
        }
        if st.kind is not None:
            entry["kind"] = st.kind
        stages.append(entry)
    if clearances:
        table["clearances"] = clearances
    if stages:
        table["stages"] = stages
    return table


def positions(machine: Machine) -> list[tuple[str, float]]:
    """Every axial position the machine names, with its field path (1-based), m."""
    out = [(f"probes[{i + 1}]", p) for i, p in enumerate(machine.probes)]
    out += [(f"clearances[{i + 1}].x", c.x) for i, c in enumerate(machine.clearances)]
    out += [(f"stages[{i + 1}].x", s.x) for i, s in enumerate(machine.stages)]
    return out


def anticipated_cross_coupling(
    stages: Sequence[Stage],
    speed: float,
    *,
    kind: str = "centrifugal-compressor",
    constant: float = 9.55,
    factors: Mapping[str, float] | None = None,
) -> np.ndarray:
    """Anticipated cross-coupled stiffness ``q_A`` of each stage, N/m (API 617 6.8.5).

    ``q_A = P B_c C (rho_d / rho_s) / (D_c H_c N)`` with ``P`` in W, ``D_c`` and ``H_c``
    in m, ``N`` in rpm and ``C = 9.55`` (``C P / N`` is the stage torque, N m), so that
    ``q_A`` is in N/m; ``B_c = 3`` for centrifugal stages, 1.5 for axial compressors
    and turbines, which drop the density ratio. ``Q_A`` is the sum.

    Parameters
    ----------
    stages : sequence of Stage
    speed : float
        Operating speed (the MCS), rad/s.
    kind : str
        The machine's kind, for stages that give none.
    constant : float
        ``C`` (9.55 for this SI form).
    factors : mapping, optional
        ``B_c`` by kind (default :data:`rotorbeam.machine.STAGE_FACTOR`: 3 for
        ``"centrifugal-compressor"``, 1.5 for ``"axial-compressor"`` and ``"turbine"``).

    Returns
    -------
    ndarray
        ``q_A`` of each stage, N/m.
    """
    factors = dict(STAGE_FACTOR if factors is None else factors)
    n = positive("speed", speed, "rad/s") / RPM  # rpm
    out = []
    for i, stage in enumerate(stages):
        name = stage.kind or kind
        if name not in factors:
            raise field_error(
                f"stages[{i + 1}].kind",
                f"must be one of {', '.join(map(repr, factors))}",
                value=name,
            )
        ratio = stage.density_ratio if name == "centrifugal-compressor" else 1.0
        out.append(
            stage.power * factors[name] * constant * ratio / (stage.diameter * stage.height * n)
        )
    return np.array(out, dtype=float)
