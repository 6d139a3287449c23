"""A model file as read: the rotor, the report's options beside it, how it was written.

:func:`rotorbeam.io.read_model` returns a :class:`ModelFile`; :func:`rotorbeam.io.load_model`
gives only its rotor. The ``[analysis]`` table and the ``[[frf]]`` entries are the
:class:`~rotorbeam.report_options.ReportOptions`, which the report, the CLI and the study
take as an argument: the :class:`~rotorbeam.model.Rotor` is the physical model only.

>>> import rotorbeam as rb
>>> model = rb.read_model("examples/kandouci2024.toml")  # doctest: +SKIP
>>> rotor, options = model.rotor, model.options  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rotorbeam.errors import field_error
from rotorbeam.model import POSITION_TOLERANCE, Rotor
from rotorbeam.report_options import ReportOptions
from rotorbeam.units import Written

__all__ = ["ModelFile", "Derived", "check_on_shaft"]


@dataclass(frozen=True)
class Derived:
    """A disk value the loader worked out from another input form.

    Attributes
    ----------
    path : str
        The disk's field it fills: ``disks[2].Jd``, ``disks[1].eccentricity``.
    value : float
        In SI.
    unit : str
        The SI unit of ``value``.
    formula : str
        How: ``"Jd = Jp / 2 + m w^2 / 12"``.
    source : str
        From what, in words: ``"hollow cylinder Do = 0.2 m, ..."``.
    """

    path: str
    value: float
    unit: str
    formula: str
    source: str


@dataclass(frozen=True)
class ModelFile:
    """A model file as read: the rotor, the report's options, how its numbers were written.

    Attributes
    ----------
    rotor : Rotor
        The physical model, SI units.
    options : ReportOptions
        The file's ``[analysis]`` table and ``[[frf]]`` entries (the defaults if it
        has none); its FRF positions lie on the rotor's shaft (checked here).
    written : tuple of Written
        Every field written with a unit, as written and in SI (:mod:`rotorbeam.units`).
    derived : tuple of Derived
        Disk masses and inertias from a geometry, eccentricities from an unbalance or a
        balance grade (:mod:`rotorbeam.disks`).
    """

    rotor: Rotor
    options: ReportOptions = field(default_factory=ReportOptions)
    written: tuple[Written, ...] = ()
    derived: tuple[Derived, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.rotor, Rotor):
            raise field_error("rotor", "must be a Rotor", value=self.rotor)
        check_on_shaft(self.options, self.rotor)


def check_on_shaft(options: ReportOptions, rotor: Rotor) -> None:
    """Refuse ``options`` whose ``[[frf]]`` inputs or outputs lie off ``rotor``'s shaft.

    Raises
    ------
    RotorbeamError
        Naming the entry (``frf[1].outputs[2]``), the position and the shaft's extent.
    """
    if not isinstance(options, ReportOptions):
        raise field_error("options", "must be a ReportOptions", value=options)
    length = rotor.length
    tolerance = POSITION_TOLERANCE * length
    for number, request in enumerate(options.frf, start=1):
        places = [("input", request.input)]
        places += [(f"outputs[{i}]", v) for i, v in enumerate(request.outputs, start=1)]
        for name, x in places:
            if not -tolerance <= x <= length + tolerance:
                raise field_error(
                    f"frf[{number}].{name}",
                    f"is off the shaft, which runs from 0 to {length:g} m",
                    value=x,
                )
