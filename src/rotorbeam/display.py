"""Units for people: the speeds, amplitudes and phases of tables and reports.

Everything inside rotorbeam is SI (rad/s, m, rad) and so is every JSON document;
only what a person reads is converted, here and nowhere else. A choice is written
as comma-separated words, one per quantity, in any order (the same text on the
command line, ``--units rpm,um,pk-pk``, and in a model's ``[analysis]`` table,
``units = "rpm,um,pk-pk"``):

- speeds and frequencies: ``rad/s`` (default), ``rpm`` or ``Hz``;
- amplitudes: ``m`` (default), ``mm``, ``um`` (also ``µm``) or ``mil`` (1/1000 in);
- how an amplitude is measured: ``0-pk`` (default: the orbit's semi-major axis, or
  the radius of a circular orbit) or ``pk-pk`` (twice that: the peak-to-peak
  reading of a probe along the major axis);
- phases: ``deg`` (default) or ``rad``.

>>> units = parse_units("rpm,um,pk-pk")
>>> units.speed_label("speed")
'speed [rpm]'
>>> round(float(units.amplitude_value(1e-6)), 12)
2.0
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from rotorbeam.errors import field_error

__all__ = [
    "AMPLITUDE_UNITS",
    "DisplayUnits",
    "MEASURES",
    "PHASE_UNITS",
    "RPM",
    "SPEED_UNITS",
    "parse_units",
]

SpeedUnit = Literal["rad/s", "rpm", "Hz"]
AmplitudeUnit = Literal["m", "mm", "um", "mil"]
Measure = Literal["0-pk", "pk-pk"]
PhaseUnit = Literal["deg", "rad"]

#: One revolution per minute, rad/s: the package's one rpm factor.
RPM = 2.0 * math.pi / 60.0
#: SI value of one unit of speed or frequency, rad/s.
SPEED_UNITS: dict[str, float] = {"rad/s": 1.0, "rpm": RPM, "Hz": 2.0 * math.pi}
#: SI value of one unit of amplitude, m (1 mil = 0.001 in = 25.4 um, exactly).
AMPLITUDE_UNITS: dict[str, float] = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "mil": 25.4e-6}
#: Reading of a 0-peak amplitude: 0-peak itself, or peak-to-peak (twice it).
MEASURES: dict[str, float] = {"0-pk": 1.0, "pk-pk": 2.0}
#: SI value of one unit of phase, rad.
PHASE_UNITS: dict[str, float] = {"deg": math.pi / 180.0, "rad": 1.0}

_SPELLINGS: dict[str, tuple[str, str]] = {
    **{name.lower(): ("speed", name) for name in SPEED_UNITS},
    "rad/sec": ("speed", "rad/s"),
    **{name: ("amplitude", name) for name in AMPLITUDE_UNITS},
    "µm": ("amplitude", "um"),
    "μm": ("amplitude", "um"),
    "mils": ("amplitude", "mil"),
    "0-pk": ("measure", "0-pk"),
    "0-peak": ("measure", "0-pk"),
    "pk": ("measure", "0-pk"),
    "pk-pk": ("measure", "pk-pk"),
    "peak-to-peak": ("measure", "pk-pk"),
    "pp": ("measure", "pk-pk"),
    "deg": ("phase", "deg"),
    "degrees": ("phase", "deg"),
    "rad": ("phase", "rad"),
}
#: A number in a sentence, and a run of them before "rad/s" (joined by ", ", " to ",
#: " and ", "-"): :meth:`DisplayUnits.in_text`.
_NUMBER = re.compile(r"(?<![\w.])[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])")
_RUN = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_SPEEDS = re.compile(
    rf"(?<![\w.])(?P<numbers>{_RUN}(?:(?:, | to | and |-| - |–){_RUN})*) ?rad/s(?![\w/])"
)
_ALLOWED = "rad/s, rpm or Hz; m, mm, um or mil; 0-pk or pk-pk; deg or rad"


@dataclass(frozen=True)
class DisplayUnits:
    """The units a person reads speeds, amplitudes and phases in.

    Parameters
    ----------
    speed : {"rad/s", "rpm", "Hz"}
        Unit of spin speeds and whirl frequencies.
    amplitude : {"m", "mm", "um", "mil"}
        Unit of displacement amplitudes.
    measure : {"0-pk", "pk-pk"}
        0-peak (the orbit's semi-major axis) or peak-to-peak (twice it).
    phase : {"deg", "rad"}
        Unit of phase angles.
    """

    speed: SpeedUnit = "rad/s"
    amplitude: AmplitudeUnit = "m"
    measure: Measure = "0-pk"
    phase: PhaseUnit = "deg"

    def __post_init__(self) -> None:
        for name, table in (
            ("speed", SPEED_UNITS),
            ("amplitude", AMPLITUDE_UNITS),
            ("measure", MEASURES),
            ("phase", PHASE_UNITS),
        ):
            value = getattr(self, name)
            if value not in table:
                raise field_error(
                    f"units.{name}", f"must be one of {', '.join(table)}", value=value
                )

    # --- conversions: SI value in, displayed value out -----------------------

    def speed_value(self, values: object) -> np.ndarray:
        """Speeds or frequencies, rad/s, in :attr:`speed` units."""
        return np.asarray(values, dtype=float) / SPEED_UNITS[self.speed]

    def amplitude_value(self, values: object) -> np.ndarray:
        """0-peak amplitudes, m, in :attr:`amplitude` units as :attr:`measure`."""
        return np.asarray(values, dtype=float) * (
            MEASURES[self.measure] / AMPLITUDE_UNITS[self.amplitude]
        )

    def phase_value(self, values: object) -> np.ndarray:
        """Phase angles, rad, in :attr:`phase` units."""
        return np.asarray(values, dtype=float) / PHASE_UNITS[self.phase]

    # --- headers -------------------------------------------------------------

    @property
    def amplitude_unit(self) -> str:
        """The amplitude unit and measure, as a header shows them: ``um pk-pk``."""
        return f"{self.amplitude} {self.measure}"

    def speed_label(self, name: str) -> str:
        """``name [unit]`` for a speed or frequency column."""
        return f"{name} [{self.speed}]"

    def amplitude_label(self, name: str) -> str:
        """``name [unit measure]`` for an amplitude column."""
        return f"{name} [{self.amplitude_unit}]"

    def phase_label(self, name: str) -> str:
        """``name [unit]`` for a phase column."""
        return f"{name} [{self.phase}]"

    def speed_columns(self, name: str) -> list[str]:
        """Headers of a speed: in :attr:`speed` units, with rpm beside rad/s."""
        headers = [self.speed_label(name)]
        return headers + [f"{name} [rpm]"] if self.speed == "rad/s" else headers

    def speed_cells(self, value: float | None) -> list[float | None]:
        """The cells under :meth:`speed_columns` of one speed, rad/s (None: none)."""
        if value is None:
            return [None] * (2 if self.speed == "rad/s" else 1)
        cells: list[float | None] = [float(self.speed_value(value))]
        rpm = float(value) / SPEED_UNITS["rpm"]
        return cells + [rpm] if self.speed == "rad/s" else cells

    def speed_text(self, value: float) -> str:
        """A speed (rad/s) in a sentence: ``437 rad/s (4173 rpm)`` or ``4173 rpm``."""
        shown = f"{float(self.speed_value(value)):.6g} {self.speed}"
        rpm = float(value) / SPEED_UNITS["rpm"]
        return shown + (f" ({rpm:.6g} rpm)" if self.speed == "rad/s" else "")

    @property
    def major_name(self) -> str:
        """What an orbit's amplitude along its major axis is called in this measure:
        ``"semi-major axis"`` (0-pk) or ``"major axis"`` (pk-pk: the whole axis)."""
        return "semi-major axis" if self.measure == "0-pk" else "major axis"

    def amplitude_text(self, value: float, digits: int = 4) -> str:
        """A 0-peak amplitude (m) in a sentence: ``18.17 um pk-pk``."""
        return f"{float(self.amplitude_value(value)):.{digits}g} {self.amplitude_unit}"

    def in_text(self, text: str) -> str:
        """A sentence written in rad/s (a warning, a note) with its speeds in
        :attr:`speed` units: every number or run of numbers (``830.096 to 1361.36``,
        ``315.871, 512.405``, ``0-1361.36``) before ``rad/s`` is converted, and a
        ``(... rpm)`` after it is dropped when the unit is rpm. Unchanged in rad/s."""
        if self.speed == "rad/s":
            return text
        factor = SPEED_UNITS[self.speed]

        def convert(match: re.Match[str]) -> str:
            numbers = _NUMBER.sub(
                lambda m: f"{float(m.group(0)) / factor:.6g}", match.group("numbers")
            )
            return f"{numbers} {self.speed}"

        text = _SPEEDS.sub(convert, text)
        if self.speed == "rpm":
            text = re.sub(r"(\d rpm) \([^()]*? rpm\)", r"\1", text)
        return text

    @property
    def spec(self) -> str:
        """The choice written back as :func:`parse_units` reads it."""
        return f"{self.speed},{self.amplitude},{self.measure},{self.phase}"

    @property
    def is_default(self) -> bool:
        """True for rad/s, m, 0-pk and deg."""
        return self == DisplayUnits()


def parse_units(text: object, *, field: str = "units") -> DisplayUnits:
    """Read a choice of display units: ``"rpm,um,pk-pk"`` (see the module's doc).

    A quantity not named keeps its default. An unknown word or a quantity named
    twice is a :class:`~rotorbeam.errors.RotorbeamError` naming ``field``.
    """
    if isinstance(text, DisplayUnits):
        return text
    if not isinstance(text, str):
        raise field_error(field, f"must be a string of units ({_ALLOWED})", value=text)
    chosen: dict[str, Any] = {}  # quantity: unit, each one of its Literal's
    for word in (w.strip() for w in text.split(",")):
        if not word:
            continue
        key = word if word in ("µm", "μm") else word.lower()
        if key not in _SPELLINGS:
            raise field_error(field, f"unknown unit {word!r}; allowed: {_ALLOWED}", value=text)
        quantity, unit = _SPELLINGS[key]
        if quantity in chosen and chosen[quantity] != unit:
            raise field_error(
                field, f"gives the {quantity} twice ({chosen[quantity]}, {unit})", value=text
            )
        chosen[quantity] = unit
    return DisplayUnits(**chosen)
