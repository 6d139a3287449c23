"""Active magnetic bearings: a negative position stiffness and a current-controlled force.

A magnetic bearing pulls the rotor towards the nearer pole: its force at a bias
current is ``f = k_s w + k_i i`` (``k_s > 0`` the negative position stiffness, N/m;
``k_i`` the current gain, N/A). A PID controller on the measured displacement sets
the control current, with a first-order filter on the derivative (time constant
``tau``) and optionally a first-order sensor/amplifier lag ``lag``::

    i = -G(s) w,     G(s) = (k_p + k_ic / s + k_d s / (1 + tau s)) / (1 + lag s)

so that the force on the shaft is ``-Z(s) w`` with the impedance (docs/theory.md
section 13)

    Z(s) = -k_s + k_i G(s)

in both lateral directions (the same controller on each axis: an isotropic support).
``Z`` is rational: its denominator ``D(s) = s^[k_ic != 0] (1 + tau s)^[k_d != 0, tau > 0]
(1 + lag s)^[lag > 0]`` has the controller's own poles, which the solvers clear from
``Delta`` (multiplying it by ``D``) as they clear a pedestal's, so that the
closed-loop roots (the controller's states among them) are the zeros of an entire
function. The equivalent stiffness and damping at a real frequency ``omega`` are
ROSS's: ``k_eq = Re Z(j omega)``, ``c_eq = Im Z(j omega) / omega``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import RotorbeamWarning, field_error

__all__ = ["AMB_KEYS", "MagneticBearing"]

#: The keys of an ``amb`` table and their SI units.
AMB_KEYS = {
    "ks": "N/m",
    "ki": "N/A",
    "kp": "A/m",
    "ki_ctrl": "A/(m s)",
    "kd": "A s/m",
    "tau": "s",
    "lag": "s",
}
_BOUND = 1e15


def _number(path: str, value: object, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise field_error(path, f"must be a number (in {unit})", value=value)
    number = float(value)
    if not (math.isfinite(number) and abs(number) <= _BOUND):
        raise field_error(
            path, f"must be a finite number in [-1e15, 1e15] (in {unit})", value=value
        )
    return number


@dataclass(frozen=True)
class MagneticBearing:
    """An active magnetic bearing with a PID controller (module docstring).

    Parameters
    ----------
    ks : float
        Negative position stiffness, given as its size ``k_s >= 0``, N/m (the
        bearing's force is ``+k_s w`` at zero control current).
    ki : float
        Current gain, N/A, ``> 0``.
    kp, ki_ctrl, kd : float
        Proportional (A/m), integral (A/(m s)) and derivative (A s/m) gains of the
        controller, each ``>= 0``.
    tau : float
        Time constant of the derivative's first-order filter, s (0: no filter).
    lag : float
        Time constant of a first-order sensor/amplifier lag, s (0: none).

    Raises
    ------
    RotorbeamError
        For a bearing without a controller (every gain zero: with ``k_s > 0`` it is
        unstable open loop, with ``k_s = 0`` it is no support), negative gains or
        time constants, or ``ki <= 0``.

    Warns
    -----
    RotorbeamWarning
        When the static stiffness ``-k_s + k_i k_p`` is not positive and there is no
        integral action: the rotor then falls onto the pole (a root with ``Re s > 0``).
    """

    ks: float = 0.0
    ki: float = 0.0
    kp: float = 0.0
    ki_ctrl: float = 0.0
    kd: float = 0.0
    tau: float = 0.0
    lag: float = 0.0

    def __post_init__(self) -> None:
        for key, unit in AMB_KEYS.items():
            value = _number(key, getattr(self, key), unit)
            if value < 0.0:
                raise field_error(key, f"must be zero or positive (in {unit})", value=value)
            object.__setattr__(self, key, value)
        if self.kp == 0.0 and self.ki_ctrl == 0.0 and self.kd == 0.0:
            what = (
                f"with the negative position stiffness -ks = {-self.ks:g} N/m it is unstable "
                "open loop"
                if self.ks > 0
                else "it is no support at all"
            )
            raise field_error(
                "amb",
                f"has no controller (kp = ki_ctrl = kd = 0): {what}; give the PID gains",
                value={key: getattr(self, key) for key in AMB_KEYS},
            )
        if not self.ki > 0.0:
            raise field_error("ki", "the current gain must be positive (in N/A)", value=self.ki)
        if self.static_stiffness <= 0.0 and self.ki_ctrl == 0.0:
            warnings.warn(
                f"amb: the static stiffness -ks + ki kp = {self.static_stiffness:.6g} N/m is "
                "not positive and there is no integral action (ki_ctrl = 0): the rotor is "
                "unstable on it (a root with Re s > 0)",
                RotorbeamWarning,
                stacklevel=3,
            )

    @property
    def static_stiffness(self) -> float:
        """``-k_s + k_i k_p``, N/m: the proportional part at zero frequency."""
        return -self.ks + self.ki * self.kp

    def controller(self, s: np.ndarray) -> np.ndarray:
        """``G(s)``, A/m, at eigenvalues ``s``."""
        s = np.asarray(s, dtype=complex)
        g = self.kp + np.zeros_like(s)
        if self.ki_ctrl:
            g = g + self.ki_ctrl / s
        if self.kd:
            g = g + self.kd * s / (1.0 + self.tau * s)
        if self.lag:
            g = g / (1.0 + self.lag * s)
        return g

    def impedance(self, s: np.ndarray) -> np.ndarray:
        """``Z(s) = -k_s + k_i G(s)``, N/m, at eigenvalues ``s``."""
        return -self.ks + self.ki * self.controller(s)

    def denominator(self, s: np.ndarray) -> np.ndarray:
        """``D(s)``, the product of the controller's first-order factors (1 without)."""
        s = np.asarray(s, dtype=complex)
        d = np.ones_like(s)
        if self.ki_ctrl:
            d = d * s
        if self.kd and self.tau:
            d = d * (1.0 + self.tau * s)
        if self.lag:
            d = d * (1.0 + self.lag * s)
        return d

    def equivalent(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """ROSS's equivalent stiffness ``Re Z(j omega)`` (N/m) and damping
        ``Im Z(j omega) / omega`` (N s/m) at real frequencies ``omega`` (rad/s, != 0)."""
        omega = np.asarray(omega, dtype=float)
        z = self.impedance(1j * omega)
        return z.real, z.imag / omega
