"""Frequency response functions between any two points of the rotor, exact.

A harmonic force (or moment) of unit amplitude acts at an input position in ``y``
or ``z``, at an excitation frequency ``omega`` that is independent of the spin speed
``Omega``; the receptance is the displacement (or slope) phasor it causes at an
output position, in ``y`` and in ``z``::

    w_y(x_out, t) = Re(H_y(omega) exp(j omega t)),   f(x_in, t) = Re(exp(j omega t))

One linear solve per frequency of the exact field solutions
(:mod:`rotorbeam.analysis.harmonic`), batched over all frequencies and all inputs:
no mesh, no modal truncation. Mobility is ``j omega H``, accelerance
``-omega^2 H``. With spin the rotor is not reciprocal: ``H_ab(Omega) =
H_ba(-Omega)^T`` (a gyroscopic system's Maxwell-Betti theorem), ``H_ab = H_ba^T``
at zero spin (for supports with symmetric stiffness and damping matrices).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.harmonic import check_position, harmonic_states, split_at, station_index
from rotorbeam.analysis.response import SYSTEM_CONDITION_LIMIT
from rotorbeam.errors import RotorbeamError, RotorbeamWarning, plain
from rotorbeam.frf_plots import bode
from rotorbeam.layout import layout
from rotorbeam.model import MAX_SPEED, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, listing

__all__ = ["FrequencyResponse", "Point", "Quantity", "frf", "frequencies_from_text"]

Quantity = Literal["receptance", "mobility", "accelerance"]
QUANTITIES: tuple[str, ...] = ("receptance", "mobility", "accelerance")
#: The most excitation frequencies of one FRF.
MAX_FREQUENCIES = 1_000_000

_DIRECTIONS = ("y", "z")
_INPUT_KINDS = ("force", "moment")
_OUTPUT_KINDS = ("displacement", "slope")


@dataclass(frozen=True)
class Point:
    """One input or output of an FRF.

    Attributes
    ----------
    x : float
        Axial position, m.
    kind : str
        ``"force"`` or ``"moment"`` (inputs), ``"displacement"`` or ``"slope"`` (outputs).
    direction : str
        ``"y"`` or ``"z"`` (inputs only; every output gives both).
    """

    x: float
    kind: str
    direction: str = ""

    @property
    def unit(self) -> str:
        """The SI unit of the load or the response."""
        return {"force": "N", "moment": "N m", "displacement": "m", "slope": "rad"}[self.kind]


def _choice(value: object, allowed: tuple[str, ...], name: str) -> str:
    if not isinstance(value, str) or value not in allowed:
        shown = ", ".join(repr(a) for a in allowed)
        raise RotorbeamError(f"{name} = {plain(value)!r}: must be one of {shown}")
    return value


def _items(value: object, name: str) -> list:
    if isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool):
        return [value]
    if isinstance(value, dict):
        return [value]
    if isinstance(value, tuple | list) and value and isinstance(value[-1], str):
        return [value]  # one (x, direction[, kind]) item, as a tuple or a list
    if isinstance(value, str) or not hasattr(value, "__iter__"):
        raise RotorbeamError(
            f"{name} = {plain(value)!r}: give a position in m, a (position, direction) "
            "pair, or a list of them"
        )
    items = list(value)
    if not items:
        raise RotorbeamError(f"{name}: give at least one position")
    return items


def _parse_inputs(rotor: Rotor, value: object) -> list[Point]:
    points = []
    for number, item in enumerate(_items(value, "inputs"), start=1):
        name = f"inputs[{number}]"
        kind = "force"
        directions: tuple[str, ...] = _DIRECTIONS
        if isinstance(item, dict):
            unknown = set(item) - {"x", "direction", "kind"}
            if unknown or "x" not in item:
                raise RotorbeamError(
                    f"{name} = {plain(item)!r}: give x and optionally direction ('y' or "
                    "'z') and kind ('force' or 'moment')"
                )
            x = item["x"]
            if "direction" in item:
                directions = (_choice(item["direction"], _DIRECTIONS, f"{name}.direction"),)
            kind = _choice(item.get("kind", "force"), _INPUT_KINDS, f"{name}.kind")
        elif isinstance(item, tuple | list) and not isinstance(item, str):
            if not 1 <= len(item) <= 3:
                raise RotorbeamError(
                    f"{name} = {plain(item)!r}: give (x, direction) or (x, direction, kind)"
                )
            x = item[0]
            if len(item) > 1:
                directions = (_choice(item[1], _DIRECTIONS, f"{name}.direction"),)
            if len(item) > 2:
                kind = _choice(item[2], _INPUT_KINDS, f"{name}.kind")
        else:
            x = item
        position = check_position(rotor, x, f"{name}.x")
        points += [Point(position, kind, d) for d in directions]
    return points


def _parse_outputs(rotor: Rotor, value: object) -> list[Point]:
    points = []
    for number, item in enumerate(_items(value, "outputs"), start=1):
        name = f"outputs[{number}]"
        kind = "displacement"
        if isinstance(item, dict):
            unknown = set(item) - {"x", "kind"}
            if unknown or "x" not in item:
                raise RotorbeamError(
                    f"{name} = {plain(item)!r}: give x and optionally kind "
                    "('displacement' or 'slope')"
                )
            x = item["x"]
            kind = _choice(item.get("kind", kind), _OUTPUT_KINDS, f"{name}.kind")
        elif isinstance(item, tuple | list) and not isinstance(item, str):
            if len(item) not in (1, 2):
                raise RotorbeamError(f"{name} = {plain(item)!r}: give x or (x, kind)")
            x = item[0]
            if len(item) == 2:
                kind = _choice(item[1], _OUTPUT_KINDS, f"{name}.kind")
        else:
            x = item
        points.append(Point(check_position(rotor, x, f"{name}.x"), kind))
    return points


def check_frequencies(frequencies: object, name: str = "frequencies") -> np.ndarray:
    """Excitation frequencies (rad/s) as a 1-D array: finite, >= 0, at least one."""
    try:
        array = np.atleast_1d(np.asarray(frequencies, dtype=float))
    except (TypeError, ValueError):
        raise RotorbeamError(
            f"{name} = {plain(frequencies)!r}: must be a list of frequencies in rad/s"
        ) from None
    if array.ndim != 1 or array.size == 0:
        raise RotorbeamError(f"{name}: give a non-empty list of excitation frequencies in rad/s")
    if array.size > MAX_FREQUENCIES:
        raise RotorbeamError(f"{name}: at most {MAX_FREQUENCIES} frequencies; got {array.size}")
    bad = ~np.isfinite(array) | (array < 0.0)
    if bad.any():
        raise RotorbeamError(
            f"{name}: excitation frequencies must be finite and >= 0 rad/s; got "
            f"{float(array[bad][0])!r}"
        )
    if np.any(array > MAX_SPEED):
        raise RotorbeamError(
            f"{name}: frequencies up to {MAX_SPEED:g} rad/s are analysed; got "
            f"{float(array.max())!r} rad/s"
        )
    return array


def frequencies_from_text(text: str, name: str = "--frequencies") -> np.ndarray:
    """``"10,20,30"`` (a list) or ``"START:STOP:N"`` (N evenly spaced, ends included), rad/s."""
    text = text.strip()
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise ValueError
            values = np.linspace(start, stop, count)
        else:
            values = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise RotorbeamError(
            f"{name} = {text!r}: give a list 'F1,F2,...' or 'START:STOP:N' (N >= 1) in rad/s"
        ) from None
    return check_frequencies(values, name)


@dataclass(frozen=True, repr=False)
class FrequencyResponse(Tabular):
    """Receptances between inputs and outputs over excitation frequencies.

    Attributes
    ----------
    frequency : ndarray, shape (F,)
        Excitation frequencies ``omega``, rad/s.
    speed : float
        Spin speed ``Omega``, rad/s.
    receptance : ndarray of complex, shape (F, P, 2, K)
        ``H[f, p, d, k]``: the response phasor at output ``p`` in direction ``d``
        (``y``, ``z``) to a unit harmonic load of input ``k``, SI (m/N, rad/N, m/(N m)
        or rad/(N m) by the kinds: :meth:`unit`).
    inputs : tuple of Point
        The K inputs (position, ``force``/``moment``, ``y``/``z``).
    outputs : tuple of Point
        The P outputs (position, ``displacement``/``slope``).
    quantity : str
        What :attr:`values` gives: ``"receptance"``, ``"mobility"`` (``j omega H``) or
        ``"accelerance"`` (``-omega^2 H``).
    condition : ndarray, shape (F,)
        1-norm condition number of the system at each frequency.
    warnings : tuple of str
        Numerical trouble met, in plain words.
    """

    frequency: np.ndarray
    speed: float
    receptance: np.ndarray
    inputs: tuple[Point, ...]
    outputs: tuple[Point, ...]
    quantity: str
    condition: np.ndarray
    warnings: tuple[str, ...] = ()

    @property
    def mobility(self) -> np.ndarray:
        """``j omega H``: velocity per unit load (F, P, 2, K)."""
        return 1j * self.frequency[:, None, None, None] * self.receptance

    @property
    def accelerance(self) -> np.ndarray:
        """``-omega^2 H``: acceleration per unit load (F, P, 2, K)."""
        return -(self.frequency[:, None, None, None] ** 2) * self.receptance

    @property
    def values(self) -> np.ndarray:
        """The chosen :attr:`quantity` (F, P, 2, K)."""
        return getattr(self, self.quantity)

    @property
    def y(self) -> np.ndarray:
        """:attr:`values` in ``y`` (F, P, K)."""
        return self.values[:, :, 0]

    @property
    def z(self) -> np.ndarray:
        """:attr:`values` in ``z`` (F, P, K)."""
        return self.values[:, :, 1]

    @property
    def matrix(self) -> np.ndarray:
        """:attr:`values` as a matrix per frequency (F, 2 P, K): rows output 1 ``y``,
        output 1 ``z``, output 2 ``y``, ..."""
        shape = self.receptance.shape
        return self.values.reshape(shape[0], 2 * shape[1], shape[3])

    def _index(self, number: object, count: int, what: str) -> int:
        """The array index of an output or input number (numbered from 1)."""
        if isinstance(number, bool) or not isinstance(number, int | np.integer):
            raise RotorbeamError(f"{what} = {plain(number)!r}: give a number from 1 to {count}")
        if not 1 <= number <= count:
            raise RotorbeamError(f"{what} = {int(number)}: give a number from 1 to {count}")
        return int(number) - 1

    def unit(self, output: int = 1, input: int = 1) -> str:
        """SI unit of :attr:`values` for an output and an input, numbered from 1."""
        top = self.outputs[self._index(output, len(self.outputs), "output")].unit
        top = {
            "receptance": top,
            "mobility": f"{top}/s",
            "accelerance": f"{top}/s^2",
        }[self.quantity]
        bottom = self.inputs[self._index(input, len(self.inputs), "input")].unit
        return f"{top}/({bottom})" if " " in bottom else f"{top}/{bottom}"

    @property
    def units(self) -> str:
        """One unit if all entries share it, else ``"SI"`` (see :meth:`unit`)."""
        found = {
            self.unit(p, k)
            for p in range(1, len(self.outputs) + 1)
            for k in range(1, len(self.inputs) + 1)
        }
        return found.pop() if len(found) == 1 else "SI"

    def peak(self, output: int = 1, direction: str = "y", input: int = 1) -> float:
        """Frequency (rad/s) of the largest ``|values|`` of one entry (numbered from 1)."""
        d = _DIRECTIONS.index(_choice(direction, _DIRECTIONS, "direction"))
        p = self._index(output, len(self.outputs), "output")
        k = self._index(input, len(self.inputs), "input")
        return float(self.frequency[int(np.argmax(np.abs(self.values[:, p, d, k])))])

    def _data(self) -> DataSpec:
        dims = ("frequency", "output", "direction", "input")
        coords = {
            "frequency": Variable(("frequency",), self.frequency, "rad/s", "excitation frequency"),
            "output": Variable(
                ("output",), np.arange(1, len(self.outputs) + 1), "1", "output number"
            ),
            "output_x": Variable(
                ("output",), np.array([p.x for p in self.outputs]), "m", "output position"
            ),
            "output_kind": Variable(
                ("output",), np.array([p.kind for p in self.outputs]), "", "displacement or slope"
            ),
            "direction": Variable(("direction",), np.array(_DIRECTIONS), "", "response direction"),
            "input": Variable(("input",), np.arange(1, len(self.inputs) + 1), "1", "input number"),
            "input_x": Variable(
                ("input",), np.array([p.x for p in self.inputs]), "m", "input position"
            ),
            "input_kind": Variable(
                ("input",), np.array([p.kind for p in self.inputs]), "", "force or moment"
            ),
            "input_direction": Variable(
                ("input",), np.array([p.direction for p in self.inputs]), "", "load direction"
            ),
        }
        data = {
            self.quantity: Variable(dims, self.values, self.units, f"{self.quantity} (SI)"),
            "condition": Variable(("frequency",), self.condition, "1", "condition number"),
            "unit": Variable(
                ("output", "input"),
                np.array(
                    [
                        [self.unit(p, k) for k in range(1, len(self.inputs) + 1)]
                        for p in range(1, len(self.outputs) + 1)
                    ],
                    dtype=str,
                ).reshape(len(self.outputs), len(self.inputs)),
                "",
                "SI unit of the values of an output and an input",
            ),
        }
        magnitude = np.abs(self.values)
        f, p, d, k = (int(i) for i in np.unravel_index(int(np.argmax(magnitude)), magnitude.shape))
        headline = (
            f"largest |{self.quantity}| {magnitude[f, p, d, k]:.4g} {self.unit(p + 1, k + 1)} at "
            f"{self.frequency[f]:.6g} rad/s (output {p + 1} {_DIRECTIONS[d]}, input {k + 1})"
        )
        return DataSpec(
            title=f"{self.quantity} at spin {self.speed:.6g} rad/s, "
            f"frequencies {listing(self.frequency, 'rad/s', 2)}",
            dims=dims,
            coords=coords,
            data=data,
            attrs={"speed": self.speed, "quantity": self.quantity},
            attr_units={"speed": "rad/s"},
            headline=headline,
        )

    def plot(
        self,
        *,
        outputs: list[int] | None = None,
        inputs: list[int] | None = None,
        title: str = "",
    ):
        """Bode plot (:func:`rotorbeam.frf_plots.bode`)."""

        return bode(self, outputs=outputs, inputs=inputs, title=title)


def _loads(lay, inputs: list[Point]) -> tuple[np.ndarray, np.ndarray]:
    """Unit loads on ``A`` and ``B`` (1, n + 1, 2, K) (harmonic module docstring)."""
    forward = np.zeros((1, lay.n_stations, 2, len(inputs)), dtype=complex)
    backward = np.zeros_like(forward)
    for k, point in enumerate(inputs):
        j = station_index(lay, point.x)
        row = 0 if point.kind == "force" else 1
        if point.direction == "y":
            forward[0, j, row, k], backward[0, j, row, k] = 0.5, 0.5
        else:
            forward[0, j, row, k], backward[0, j, row, k] = 0.5j, -0.5j
    return forward, backward


@single_blas_thread
def frf(
    rotor: Rotor,
    *,
    speed: float = 0.0,
    inputs: object,
    outputs: object,
    frequencies: object,
    quantity: Quantity = "receptance",
) -> FrequencyResponse:
    """Frequency response functions of the rotor spinning at ``speed``.

    Parameters
    ----------
    rotor : Rotor
        The rotor, on every support it has (tabulated ones at the spin speed).
    speed : float
        Spin speed ``Omega``, rad/s; negative spins the rotor the other way
        (tabulated supports are read at ``|Omega|``).
    inputs : float, tuple, dict or list of them
        Where the unit harmonic load acts: a position ``x`` (m: a force in ``y`` and
        one in ``z``, two inputs), ``(x, "y" | "z")``, ``(x, direction, "force" |
        "moment")`` or ``{"x": ..., "direction": ..., "kind": ...}``. A moment in
        ``y`` bends the shaft in the ``x``-``y`` plane (it does work on the slope
        ``dw_y/dx``).
    outputs : float, tuple, dict or list of them
        Where the response is taken: ``x``, ``(x, "displacement" | "slope")`` or
        ``{"x": ..., "kind": ...}``; each gives ``y`` and ``z``. The slope in ``y``
        is ``dw_y/dx`` (the bending rotation ``Psi``, which for a Timoshenko beam
        differs from ``dw/dx`` by the shear strain).
    frequencies : array_like, shape (F,)
        Excitation frequencies ``omega``, rad/s, finite and >= 0.
    quantity : {"receptance", "mobility", "accelerance"}
        What :attr:`FrequencyResponse.values` gives (all three are available).

    Returns
    -------
    FrequencyResponse
    """
    _choice(quantity, QUANTITIES, "quantity")
    if isinstance(speed, bool) or not isinstance(speed, int | float | np.integer | np.floating):
        raise RotorbeamError(f"speed = {plain(speed)!r}: must be a spin speed in rad/s")
    spin = float(speed)
    if not np.isfinite(spin) or abs(spin) > MAX_SPEED:
        raise RotorbeamError(
            f"speed = {spin!r}: must be a finite spin speed within +-{MAX_SPEED:g} rad/s"
        )
    omega = check_frequencies(frequencies)
    ins = _parse_inputs(rotor, inputs)
    outs = _parse_outputs(rotor, outputs)
    lay = layout(split_at(rotor, [p.x for p in ins]))
    forward, backward = _loads(lay, ins)
    states = harmonic_states(
        lay, omega, np.full(omega.shape, spin), forward, backward, np.array([p.x for p in outs])
    )
    row = np.array([0 if p.kind == "displacement" else 1 for p in outs])
    picked = np.arange(len(outs))
    y = states.y[:, picked, row]  # (F, P, K)
    z = states.z[:, picked, row]
    receptance = np.stack([y, z], axis=2)
    notes = []
    near = states.condition > SYSTEM_CONDITION_LIMIT
    if near.any():
        worst = int(np.argmax(states.condition))
        notes.append(
            f"FRF: {int(near.sum())} frequency point(s) lie within round-off of an undamped "
            f"resonance (worst at {omega[worst]:.9g} rad/s): the response there is limited "
            "only by rounding"
        )
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=3)
    return FrequencyResponse(
        frequency=omega,
        speed=spin,
        receptance=receptance,
        inputs=tuple(ins),
        outputs=tuple(outs),
        quantity=quantity,
        condition=states.condition,
        warnings=tuple(notes),
    )
