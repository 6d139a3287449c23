"""Magnetic bearings: the sensitivity function of each control loop, ISO 14839-3 zones.

With a rotor on magnetic bearings (:mod:`rotorbeam.amb`), the loop of bearing ``b``
is opened at its controller: the plant ``P(j omega)`` is the shaft's receptance at the
bearing (displacement per unit force there, m/N) with that bearing's force reduced to
its negative stiffness ``+k_s w`` and every other support, magnetic ones closed, in
place. The controller closes it with ``f = -k_i G(s) w``, so a force ``F`` there moves
the shaft by ``P F / (1 + k_i G P)``: the sensitivity function is

    S(j omega) = 1 / (1 + L(j omega)),      L = k_i G(j omega) P(j omega)

the open-loop transfer function ``L`` as ISO 14839-3 measures it (a signal injected at
the controller's input). Its peak ``max |S|`` over the frequencies asked rates the
loop's robustness; ISO 14839-3 places it in the zones A (``< 3``, 9.5 dB: newly
commissioned machines), B (``< 4``, 12 dB: unrestricted long-term operation), C
(``< 5``, 14 dB: restricted operation) and D (beyond: damage can occur). The limits are
keyword parameters: a user's own edition of the standard wins. The receptance is the
exact solver's forced solution at each frequency, isotropic rotors only (the magnetic
bearing itself is isotropic; an anisotropic rotor couples the two axes' loops).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.response import states_at
from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import layout
from rotorbeam.model import Bearing, Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import solve

__all__ = ["ISO_14839_ZONES", "Sensitivity", "sensitivity", "zone"]

#: The upper limits of the peak sensitivity of zones A, B and C (ISO 14839-3); beyond C
#: is zone D.
ISO_14839_ZONES = (3.0, 4.0, 5.0)


def zone(peak: float, limits: tuple[float, float, float] = ISO_14839_ZONES) -> str:
    """The ISO 14839-3 zone (``"A"`` to ``"D"``) of a peak sensitivity ``peak``."""
    for name, limit in zip("ABC", limits, strict=True):
        if peak < limit:
            return name
    return "D"


@dataclass(frozen=True, repr=False)
class Sensitivity(Tabular):
    """The sensitivity function of one magnetic bearing's loop.

    Attributes
    ----------
    bearing : int
        The bearing's number (from 1).
    speed : float
        Spin speed, rad/s.
    frequency : ndarray, shape (N,)
        Frequencies ``omega``, rad/s.
    plant : ndarray of complex, shape (N,)
        ``P(j omega)``, m/N: the receptance with the loop open.
    open_loop : ndarray of complex, shape (N,)
        ``L = k_i G P``.
    S : ndarray of complex, shape (N,)
        ``1 / (1 + L)``.
    peak : float
        ``max |S|`` over the frequencies.
    peak_frequency : float
        Where it is, rad/s.
    zone : str
        ISO 14839-3's zone of the peak.
    """

    bearing: int
    speed: float
    frequency: np.ndarray
    plant: np.ndarray
    open_loop: np.ndarray
    S: np.ndarray
    peak: float
    peak_frequency: float
    zone: str

    @property
    def peak_db(self) -> float:
        """The peak in dB, ``20 log10 max |S|``."""
        return float(20.0 * np.log10(self.peak))

    def _data(self) -> DataSpec:
        along = ("frequency",)
        return DataSpec(
            title=f"sensitivity function of magnetic bearing {self.bearing}",
            dims=along,
            coords={"frequency": Variable(along, self.frequency, "rad/s", "frequency")},
            data={
                "sensitivity": Variable(along, np.abs(self.S), "1", "|S|"),
                "sensitivity_phase": Variable(along, np.angle(self.S), "rad", "arg S"),
                "S": Variable(along, self.S, "1", "S = 1 / (1 + L)"),
                "open_loop": Variable(along, self.open_loop, "1", "L = k_i G P"),
                "plant": Variable(along, self.plant, "m/N", "P, the loop open"),
            },
            attrs={
                "bearing": self.bearing,
                "speed": self.speed,
                "peak": self.peak,
                "peak_db": self.peak_db,
                "peak_frequency": self.peak_frequency,
                "zone": self.zone,
            },
            attr_units={"speed": "rad/s", "peak": "1", "peak_db": "dB", "peak_frequency": "rad/s"},
            headline=(
                f"peak |S| {self.peak:.4g} at {self.peak_frequency:.6g} rad/s: zone {self.zone}"
            ),
        )


def sensitivity(
    rotor: Rotor,
    bearing: int,
    frequencies: object,
    *,
    speed: float = 0.0,
    limits: tuple[float, float, float] = ISO_14839_ZONES,
) -> Sensitivity:
    """The sensitivity function of the loop of magnetic bearing number ``bearing``.

    Parameters
    ----------
    rotor : Rotor
        A rotor with isotropic supports.
    bearing : int
        The magnetic bearing's number, from 1.
    frequencies : array_like, shape (N,)
        Frequencies, rad/s, > 0 (the peak is the largest over them).
    speed : float
        Spin speed, rad/s.
    limits : (float, float, float)
        The zone limits A/B, B/C and C/D of the peak.

    Returns
    -------
    Sensitivity
    """
    count = len(rotor.bearings)
    if isinstance(bearing, bool) or not isinstance(bearing, int) or not 1 <= bearing <= count:
        raise RotorbeamError(f"bearing = {bearing!r}: must be a bearing number from 1 to {count}")
    chosen = rotor.bearings[bearing - 1]
    amb = chosen.amb
    if amb is None:
        raise RotorbeamError(f"bearings[{bearing}] is not a magnetic bearing (no amb table)")
    omega = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if omega.ndim != 1 or omega.size == 0 or not np.all(np.isfinite(omega) & (omega > 0)):
        raise RotorbeamError("frequencies: must be finite frequencies > 0 rad/s")
    opened = Bearing(chosen.x, kyy=-amb.ks, kzz=-amb.ks, allow_negative=True, name=chosen.name)
    bearings = list(rotor.bearings)
    bearings[bearing - 1] = opened
    lay = layout(dataclasses.replace(rotor, bearings=tuple(bearings)))
    if not lay.isotropic:
        raise RotorbeamError(
            "sensitivity: only for rotors with isotropic supports (an anisotropic support "
            "couples the two axes' loops)"
        )
    station = int(np.argmin(np.abs(lay.x - chosen.x)))
    force = np.zeros((omega.size, lay.n_stations), dtype=complex)
    force[:, station] = 1.0
    solution = solve(lay, omega, np.full(omega.size, float(speed)), force, determinant=False)
    plant = states_at(solution, np.array([lay.x[station]]), np.array([0]))[:, 0, 0]
    loop = amb.ki * amb.controller(1j * omega) * plant
    S = 1.0 / (1.0 + loop)
    k = int(np.argmax(np.abs(S)))
    peak = float(np.abs(S[k]))
    return Sensitivity(
        bearing=bearing,
        speed=float(speed),
        frequency=omega,
        plant=plant,
        open_loop=loop,
        S=S,
        peak=peak,
        peak_frequency=float(omega[k]),
        zone=zone(peak, limits),
    )
