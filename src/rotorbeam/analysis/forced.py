"""The response against spin speed to the unbalance and the model's harmonic forces.

Each force (:class:`rotorbeam.forces.Force`) acts at its own frequency, ``n Omega``
or fixed; the unbalance at ``Omega``. Responses at one frequency add as phasors: the
result has one *component* per distinct frequency (the unbalance and the forces at
harmonic 1 share one), each with the phasors ``Y``, ``Z`` of the displacement,
``w_y(t) = Re(Y exp(j omega t))``, and its orbit's semi-major axis
``|A| + |B|`` (``A = (Y + j Z) / 2``, ``B = (Y - j Z) / 2``, docs/theory.md section 8).
Components at different frequencies do not add as phasors; :attr:`ForcedResponse.
amplitude` is the sum of their semi-major axes, the largest displacement the sum
can reach (reached when the frequencies are incommensurate, over a long enough time).
The forces' responses are solved by :mod:`rotorbeam.analysis.harmonic` (batched over
the speeds), the unbalance's by :func:`rotorbeam.analysis.response.unbalance_response`.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.harmonic import (
    check_position,
    harmonic_states,
    split_at,
    station_index,
)
from rotorbeam.analysis.response import (
    SYSTEM_CONDITION_LIMIT,
    response_to_unbalance,
    station_positions,
)
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.forces import Force
from rotorbeam.layout import layout
from rotorbeam.model import MAX_SPEED, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable

__all__ = ["ForcedResponse", "forced_response", "force_loads"]


def force_loads(force: Force) -> tuple[complex, complex]:
    """``(F_A, F_B)`` of a force (:mod:`rotorbeam.analysis.harmonic`), N."""
    c = force.amplitude * np.exp(1j * force.phase)
    if force.direction == "y":
        return 0.5 * c, 0.5 * c
    if force.direction == "z":
        return 0.5j * c, -0.5j * c
    if force.direction == "forward":
        return c, 0.0
    return 0.0, np.conj(c)


@dataclass(frozen=True, repr=False)
class ForcedResponse(Tabular):
    """Response to the unbalance and the harmonic forces over spin speeds.

    Attributes
    ----------
    speed : ndarray, shape (N,)
        Spin speeds, rad/s.
    x : ndarray, shape (P,)
        Positions, m.
    components : tuple of str
        One label a frequency: ``"1x"`` (harmonic 1: the unbalance and forces at 1x),
        ``"2x"``, ``"0.5x"``, ``"314.159 rad/s"`` (fixed).
    frequency : ndarray, shape (N, C)
        Each component's excitation frequency at each speed, rad/s.
    y, z : ndarray of complex, shape (N, C, P)
        Displacement phasors, m.
    warnings : tuple of str
        Numerical trouble met.
    """

    speed: np.ndarray
    x: np.ndarray
    components: tuple[str, ...]
    frequency: np.ndarray
    y: np.ndarray
    z: np.ndarray
    warnings: tuple[str, ...] = ()

    @property
    def major(self) -> np.ndarray:
        """Semi-major axis of each component's orbit ``|A| + |B|``, m (N, C, P)."""
        a = 0.5 * (self.y + 1j * self.z)
        b = 0.5 * (self.y - 1j * self.z)
        return np.abs(a) + np.abs(b)

    @property
    def amplitude(self) -> np.ndarray:
        """Sum of the components' semi-major axes, m (N, P) (module docstring)."""
        return self.major.sum(axis=1)

    def _data(self) -> DataSpec:
        dims = ("speed", "component", "position")
        coords = {
            "speed": Variable(("speed",), self.speed, "rad/s", "spin speed"),
            "component": Variable(
                ("component",), np.array(self.components), "", "excitation frequency"
            ),
            "position": Variable(("position",), np.arange(1, self.x.size + 1), "1", "position"),
            "x": Variable(("position",), self.x, "m", "axial position"),
        }
        data = {
            "y": Variable(dims, self.y, "m", "displacement phasor in y"),
            "z": Variable(dims, self.z, "m", "displacement phasor in z"),
            "major": Variable(dims, self.major, "m", "semi-major axis of the orbit"),
            "frequency": Variable(("speed", "component"), self.frequency, "rad/s", "frequency"),
            "amplitude": Variable(("speed", "position"), self.amplitude, "m", "sum of the axes"),
        }
        amplitude = self.amplitude
        k, p = np.unravel_index(int(np.argmax(amplitude)), amplitude.shape)
        return DataSpec(
            title=f"forced response ({', '.join(self.components)})",
            dims=dims,
            coords=coords,
            data=data,
            headline=(
                f"largest amplitude {amplitude[k, p]:.4g} m at {self.speed[k]:.6g} rad/s, "
                f"x = {self.x[p]:.4g} m"
            ),
        )


def _label(key: tuple[str, float]) -> str:
    kind, value = key
    return f"{value:g}x" if kind == "harmonic" else f"{value:.6g} rad/s"


def _checked_speeds(speeds: ArrayLike) -> np.ndarray:
    """The spin speeds as a 1-D array, rad/s, finite, >= 0 and at most ``MAX_SPEED``."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or speeds.size == 0:
        raise RotorbeamError("speeds: give a non-empty 1-D array of spin speeds in rad/s")
    bad = ~np.isfinite(speeds) | (speeds < 0) | (speeds > MAX_SPEED)
    if bad.any():
        raise RotorbeamError(
            f"speeds: spin speeds must be finite, >= 0 and <= {MAX_SPEED:g} rad/s; got "
            f"{float(speeds[bad][0])!r}"
        )
    return speeds


def _applied_forces(rotor: Rotor, forces: Iterable[Force] | None) -> list[Force]:
    """The harmonic forces that act (default ``rotor.forces``), each checked on the shaft."""
    applied: list[Force] = []
    given: Iterable[object] = rotor.forces if forces is None else forces
    for number, force in enumerate(given, start=1):
        if not isinstance(force, Force):
            raise RotorbeamError(f"forces[{number}]: must be a rotorbeam.forces.Force")
        if not 0 <= force.x <= rotor.length * (1 + 1e-9):
            raise RotorbeamError(
                f"forces[{number}].x = {force.x!r}: is off the shaft, which runs from 0 to "
                f"{rotor.length:g} m"
            )
        applied.append(force)
    return applied


def _response_positions(rotor: Rotor, at: ArrayLike | None) -> np.ndarray:
    """Where the response is given, m (default: every station)."""
    if at is None:
        return np.unique(station_positions(layout(rotor))[0])
    return np.array(
        [check_position(rotor, v, f"at[{i}]") for i, v in enumerate(np.atleast_1d(at), 1)]
    )


def _force_groups(
    rotor: Rotor, applied: list[Force], unbalance: bool
) -> tuple[dict[tuple[str, float], list[Force]], bool]:
    """The forces grouped by frequency (harmonic of the spin, or fixed), the disks'
    unbalance at harmonic 1; and whether the unbalance acts."""
    groups: dict[tuple[str, float], list[Force]] = {}
    has_unbalance = unbalance and any(d.unbalance != 0 for d in rotor.disks)
    if has_unbalance:
        groups[("harmonic", 1.0)] = []
    for force in applied:
        groups.setdefault(force.key, []).append(force)
    if not groups:
        raise RotorbeamError(
            "forced response: nothing drives the rotor (no disk has an eccentricity and "
            "the model has no [[forces]])"
        )
    return groups, has_unbalance


def _group_response(lay, key, group: list[Force], omega, speeds, x, notes: list[str]):
    """The response ``(y, z)`` at ``x`` to one group of forces, shape (N, x.size)."""
    forward = np.zeros((1, lay.n_stations, 2, 1), dtype=complex)
    backward = np.zeros_like(forward)
    for force in group:
        j = station_index(lay, force.x)
        fa, fb = force_loads(force)
        forward[0, j, 0, 0] += fa
        backward[0, j, 0, 0] += fb
    states = harmonic_states(lay, omega, speeds, forward, backward, x)
    near = states.condition > SYSTEM_CONDITION_LIMIT
    if near.any():
        worst = int(np.argmax(states.condition))
        notes.append(
            f"forced response ({_label(key)}): {int(near.sum())} speed(s) lie within "
            f"round-off of an undamped resonance (worst at {speeds[worst]:.9g} rad/s)"
        )
    return states.y[:, :, 0, 0], states.z[:, :, 0, 0]


@single_blas_thread
def forced_response(
    rotor: Rotor,
    speeds: ArrayLike,
    *,
    at: ArrayLike | None = None,
    forces: Iterable[Force] | None = None,
    unbalance: bool = True,
) -> ForcedResponse:
    """Response to the disks' unbalance and harmonic forces over spin speeds.

    Parameters
    ----------
    rotor : Rotor
        The rotor; its ``forces`` (a model file's ``[[forces]]``) act unless
        ``forces`` is given.
    speeds : array_like, shape (N,)
        Spin speeds, rad/s, finite and >= 0.
    at : array_like, optional
        Axial positions, m (default: every station).
    forces : sequence of Force, optional
        The harmonic forces (default ``rotor.forces``).
    unbalance : bool
        Include the disks' unbalance (at harmonic 1, forward).

    Returns
    -------
    ForcedResponse
    """
    speeds = _checked_speeds(speeds)
    applied = _applied_forces(rotor, forces)
    x = _response_positions(rotor, at)
    groups, has_unbalance = _force_groups(rotor, applied, unbalance)
    lay = layout(split_at(rotor, [f.x for f in applied])) if applied else None
    keys = list(groups)
    y = np.zeros((speeds.size, len(keys), x.size), dtype=complex)
    z = np.zeros_like(y)
    frequency = np.zeros((speeds.size, len(keys)))
    notes: list[str] = []
    for g, key in enumerate(keys):
        kind, value = key
        omega = value * speeds if kind == "harmonic" else np.full(speeds.shape, value)
        frequency[:, g] = omega
        if key == ("harmonic", 1.0) and has_unbalance:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", RotorbeamWarning)
                response = response_to_unbalance(rotor, speeds, at=x)
            notes += [str(w.message) for w in caught]
            y[:, g] += response.y
            z[:, g] += response.z
        if not groups[key]:
            continue
        if lay is None:  # a group of forces: the layout was split at them
            raise AssertionError("forced response: forces without their layout")
        group_y, group_z = _group_response(lay, key, groups[key], omega, speeds, x, notes)
        y[:, g] += group_y
        z[:, g] += group_z
    for note in notes:
        warnings.warn(note, RotorbeamWarning, stacklevel=3)
    return ForcedResponse(
        speed=speeds,
        x=x,
        components=tuple(_label(k) for k in keys),
        frequency=frequency,
        y=y,
        z=z,
        warnings=tuple(notes),
    )
