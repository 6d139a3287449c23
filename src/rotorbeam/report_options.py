"""What the report analyses and how it shows it: a model file's ``[analysis]`` table.

These are options of the report (and of the CLI's tables), not properties of the
rotor: a :class:`~rotorbeam.model.Rotor` carries none of them. A model file holds
both, side by side, in a :class:`~rotorbeam.model_file.ModelFile`
(:func:`rotorbeam.io.read_model`); the report, the CLI and the study take the
options as an argument, :class:`ReportOptions` ``()`` by default.

>>> import rotorbeam as rb
>>> options = rb.ReportOptions(speed_range=(0.0, 1500.0), units="rpm,um,pk-pk")
>>> options.updated(modes=2, speed_points=None).modes  # None: left as it is
2
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from rotorbeam.display import DisplayUnits, parse_units
from rotorbeam.errors import field_error
from rotorbeam.frf_requests import FrfRequest
from rotorbeam.limits import MAX_SPEED, STRESS_RANGE, bounded

__all__ = ["ReportOptions", "MAX_SPEED_POINTS", "MAX_MODES"]

#: Uniform speeds of a sweep, at most.
MAX_SPEED_POINTS = 1_000_000
#: Critical speeds of each direction, at most.
MAX_MODES = 100


@dataclass(frozen=True)
class ReportOptions:
    """What the report analyses, when the model file does not say otherwise.

    Parameters
    ----------
    speed_range : (float, float) or None
        Spin-speed range of the sweeps, rad/s; ``None`` chooses one from the
        critical speeds found.
    speed_points : int
        Number of speeds in the unbalance-response sweep.
    modes : int
        Number of forward and of backward critical speeds and modes reported.
    operating_range : (float, float) or None
        Operating spin-speed range, rad/s, for the separation margins.
    allowable_stress : float or None
        Allowable reduced (von Mises) stress amplitude, Pa.
    units : DisplayUnits or str
        Units of the report's tables for people (speeds, amplitudes, 0-peak or
        peak-to-peak, phases), e.g. ``"rpm,um,pk-pk"``: see
        :mod:`rotorbeam.display`. The numbers stay SI everywhere else.
    frf : sequence of FrfRequest
        Frequency responses for the report (a model file's ``[[frf]]``); their
        positions must lie on the rotor's shaft (checked by
        :class:`~rotorbeam.model_file.ModelFile` and the report).
    """

    speed_range: tuple[float, float] | None = None
    speed_points: int = 2000
    modes: int = 4
    operating_range: tuple[float, float] | None = None
    allowable_stress: float | None = None
    units: DisplayUnits = field(default_factory=DisplayUnits)
    frf: tuple[FrfRequest, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "units", parse_units(self.units, field="units"))
        object.__setattr__(self, "frf", tuple(self.frf))
        for number, request in enumerate(self.frf, start=1):
            if not isinstance(request, FrfRequest):
                raise field_error(f"frf[{number}]", "must be an FrfRequest", value=request)
        for name in ("speed_range", "operating_range"):
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, str) or not hasattr(value, "__len__") or len(value) != 2:
                raise field_error(name, "must be [min, max] in rad/s", value=value)
            low = bounded(f"{name}[1]", value[0], "rad/s", 0.0, MAX_SPEED)
            high = bounded(f"{name}[2]", value[1], "rad/s", 0.0, MAX_SPEED)
            if not low < high:
                raise field_error(name, "needs min < max (rad/s)", value=list(value))
            object.__setattr__(self, name, (low, high))
        for name, low, high in (("speed_points", 10, MAX_SPEED_POINTS), ("modes", 1, MAX_MODES)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
                raise field_error(name, f"must be an integer from {low} to {high}", value=value)
        if self.allowable_stress is not None:
            stress = bounded("allowable_stress", self.allowable_stress, "Pa", *STRESS_RANGE)
            object.__setattr__(self, "allowable_stress", stress)

    def updated(self, **changes: object) -> ReportOptions:
        """A copy with some options changed; ``None`` values are ignored (a command-line
        option not given), so ``updated(modes=args.modes)`` keeps the file's."""
        given = {k: v for k, v in changes.items() if v is not None}
        return replace(self, **given) if given else self  # type: ignore[arg-type]
