"""The frequency responses a model file asks its report for: ``[[frf]]`` entries.

Each names an input (position, direction, force or moment), one or more output
positions (displacement or slope), the spin speed and the excitation frequencies
(a list, or a range and a number of points; by default 0 to the report's top speed):
the report draws its Bode plot and tabulates its peaks (:func:`rotorbeam.frf`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rotorbeam.errors import field_error

__all__ = ["FrfRequest", "FRF_KEYS"]

#: The keys of an ``[[frf]]`` entry of a model file: the fields of :class:`FrfRequest`.
FRF_KEYS = (
    "input",
    "outputs",
    "speed",
    "input_direction",
    "input_kind",
    "output_kind",
    "frequencies",
    "frequency_range",
    "frequency_points",
    "quantity",
    "name",
)

#: The most frequency points of one entry.
MAX_POINTS = 100_000
#: Largest speed or frequency accepted, rad/s.
MAX_FREQUENCY = 1e7


def _number(name: str, value: object, unit: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(name, f"must be a number (in {unit})", value=value)
    number = float(value)
    if not (math.isfinite(number) and low <= number <= high):
        raise field_error(name, f"must lie in [{low:g}, {high:g}] (in {unit})", value=value)
    return number


def _choice(name: str, value: object, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise field_error(name, f"must be one of {', '.join(map(repr, allowed))}", value=value)
    return str(value)


@dataclass(frozen=True)
class FrfRequest:
    """One ``[[frf]]`` entry.

    Parameters
    ----------
    input : float
        Input position, m.
    outputs : float or sequence of float
        Output positions, m.
    speed : float
        Spin speed, rad/s.
    input_direction : {"y", "z"}
    input_kind : {"force", "moment"}
    output_kind : {"displacement", "slope"}
    frequencies : sequence of float or None
        Excitation frequencies, rad/s (then not ``frequency_range``).
    frequency_range : (float, float) or None
        ``[low, high]``, rad/s, with ``frequency_points`` points; neither this nor
        ``frequencies``: 0 to the report's top speed.
    frequency_points : int
        Points of the range.
    quantity : {"receptance", "mobility", "accelerance"}
    name : str
        Label in the report.
    """

    input: float
    outputs: tuple[float, ...]
    speed: float = 0.0
    input_direction: str = "y"
    input_kind: str = "force"
    output_kind: str = "displacement"
    frequencies: tuple[float, ...] | None = None
    frequency_range: tuple[float, float] | None = None
    frequency_points: int = 400
    quantity: str = "receptance"
    name: str = ""

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "input", _number("input", self.input, "m", -math.inf, math.inf))
        outputs = self.outputs
        if isinstance(outputs, int | float) and not isinstance(outputs, bool):
            outputs = (outputs,)
        if isinstance(outputs, str) or not hasattr(outputs, "__iter__") or not len(outputs):
            raise field_error("outputs", "must be a position in m or a list of them", value=outputs)
        set_(
            self,
            "outputs",
            tuple(
                _number(f"outputs[{i}]", v, "m", -math.inf, math.inf)
                for i, v in enumerate(outputs, 1)
            ),
        )
        top = MAX_FREQUENCY
        set_(self, "speed", _number("speed", self.speed, "rad/s", -top, top))
        set_(self, "input_direction", _choice("input_direction", self.input_direction, ("y", "z")))
        set_(self, "input_kind", _choice("input_kind", self.input_kind, ("force", "moment")))
        kinds = ("displacement", "slope")
        set_(self, "output_kind", _choice("output_kind", self.output_kind, kinds))
        quantities = ("receptance", "mobility", "accelerance")
        set_(self, "quantity", _choice("quantity", self.quantity, quantities))
        if not isinstance(self.name, str):
            raise field_error("name", "must be a string", value=self.name)
        if self.frequencies is not None and self.frequency_range is not None:
            raise field_error(
                "frequencies",
                "give frequencies or frequency_range, not both",
                value=self.frequencies,
            )
        if self.frequencies is not None:
            values = self.frequencies
            if isinstance(values, str) or not hasattr(values, "__iter__") or not len(values):
                raise field_error("frequencies", "must be a non-empty list in rad/s", value=values)
            set_(
                self,
                "frequencies",
                tuple(
                    _number(f"frequencies[{i}]", v, "rad/s", 0.0, top)
                    for i, v in enumerate(values, 1)
                ),
            )
        if self.frequency_range is not None:
            value = self.frequency_range
            if isinstance(value, str) or not hasattr(value, "__len__") or len(value) != 2:
                raise field_error("frequency_range", "must be [low, high] in rad/s", value=value)
            low = _number("frequency_range[1]", value[0], "rad/s", 0.0, top)
            high = _number("frequency_range[2]", value[1], "rad/s", 0.0, top)
            if not low < high:
                raise field_error("frequency_range", "needs low < high (rad/s)", value=list(value))
            set_(self, "frequency_range", (low, high))
        points = self.frequency_points
        if isinstance(points, bool) or not isinstance(points, int) or not 2 <= points <= MAX_POINTS:
            raise field_error(
                "frequency_points", f"must be an integer from 2 to {MAX_POINTS}", value=points
            )
