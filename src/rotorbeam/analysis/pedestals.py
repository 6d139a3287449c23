"""The unbalance response of the pedestals under the bearings (docs/theory.md section 13).

A bearing on a pedestal carries ``Z_b (w - u) = Z_p u`` at the running speed, so the
pedestal's displacement follows from the shaft's at the bearing::

    u = (Z_b + Z_p)^-1 Z_b w,     s = j Omega

with the 2x2 ``y, z`` impedances (:mod:`rotorbeam.pedestal`). In the forward and
backward circular components of the shaft's orbit, ``[W_A, W_B]`` (docs/theory.md
section 8), the same matrix acts as ``[[d, c], [c_m, d_m]]``
(:func:`rotorbeam.pedestal.whirl_parts`), so the pedestal's orbit is an ellipse too:
``u(t) = U_A exp(j Omega t) + conj(U_B) exp(-j Omega t)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam.analysis.response import response_to_unbalance
from rotorbeam.curves import yz_phasors
from rotorbeam.errors import RotorbeamError
from rotorbeam.model import Rotor
from rotorbeam.pedestal import impedance, pedestal_motion, whirl_parts
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import SolverName
from rotorbeam.supports import bearing_matrices

__all__ = ["PedestalResponse", "pedestal_response"]


@dataclass(frozen=True, repr=False)
class PedestalResponse(Tabular):
    """The pedestals' unbalance response over spin speeds.

    Attributes
    ----------
    speed : ndarray, shape (N,)
        Spin speeds ``Omega``, rad/s.
    bearing : ndarray of int, shape (B,)
        The number (from 1) of each bearing on a pedestal, in the model's order.
    x : ndarray, shape (B,)
        Their axial positions, m.
    forward, backward : ndarray of complex, shape (N, B)
        The pedestal's forward and backward circular components ``U_A``, ``U_B``, m.
    shaft_forward, shaft_backward : ndarray of complex, shape (N, B)
        The shaft's ``W_A``, ``W_B`` at the bearing, m.
    """

    speed: np.ndarray
    bearing: np.ndarray
    x: np.ndarray
    forward: np.ndarray
    backward: np.ndarray
    shaft_forward: np.ndarray
    shaft_backward: np.ndarray

    @property
    def y(self) -> np.ndarray:
        """Phasor of the horizontal motion, ``u_y(t) = Re(Y exp(j Omega t))``, m."""
        return yz_phasors(self.forward, self.backward)[0]

    @property
    def z(self) -> np.ndarray:
        """Phasor of the vertical motion, ``u_z(t) = Re(Z exp(j Omega t))``, m."""
        return yz_phasors(self.forward, self.backward)[1]

    @property
    def major(self) -> np.ndarray:
        """Semi-major axis of the pedestal's orbit, ``|U_A| + |U_B|``, m."""
        return np.abs(self.forward) + np.abs(self.backward)

    @property
    def minor(self) -> np.ndarray:
        """Semi-minor axis, ``||U_A| - |U_B||``, m."""
        return np.abs(np.abs(self.forward) - np.abs(self.backward))

    def _data(self) -> DataSpec:
        grid = ("speed", "bearing")
        shaft_major = np.abs(self.shaft_forward) + np.abs(self.shaft_backward)
        data = {
            "major": Variable(grid, self.major, "m", "semi-major axis of the pedestal's orbit"),
            "minor": Variable(grid, self.minor, "m", "semi-minor axis"),
            "y_amplitude": Variable(grid, np.abs(self.y), "m", "|Y|, horizontal"),
            "y_phase": Variable(grid, np.angle(self.y), "rad", "arg Y"),
            "z_amplitude": Variable(grid, np.abs(self.z), "m", "|Z|, vertical"),
            "z_phase": Variable(grid, np.angle(self.z), "rad", "arg Z"),
            "shaft_major": Variable(grid, shaft_major, "m", "the shaft's orbit at the bearing"),
            "forward": Variable(grid, self.forward, "m", "pedestal's forward component U_A"),
            "backward": Variable(grid, self.backward, "m", "pedestal's backward component U_B"),
            "shaft_forward": Variable(grid, self.shaft_forward, "m", "shaft's W_A"),
            "shaft_backward": Variable(grid, self.shaft_backward, "m", "shaft's W_B"),
        }
        headline = ""
        if self.major.size:
            k, b = np.unravel_index(int(np.argmax(self.major)), self.major.shape)
            headline = (
                f"largest pedestal orbit {self.major[k, b]:.4g} m (bearing "
                f"{int(self.bearing[b])}) at {self.speed[k]:.6g} rad/s"
            )
        return DataSpec(
            title="pedestal unbalance response",
            dims=grid,
            coords={
                "speed": Variable(("speed",), self.speed, "rad/s", "spin speed"),
                "bearing": Variable(("bearing",), self.bearing, "1", "bearing number"),
                "x": Variable(("bearing",), self.x, "m", "bearing position"),
            },
            data=data,
            headline=headline,
        )


def pedestal_response(
    rotor: Rotor, speeds: object, *, solver: SolverName = "assembled"
) -> PedestalResponse:
    """The unbalance response of every pedestal (and of the shaft above it).

    Parameters
    ----------
    rotor : Rotor
        The rotor; some of its bearings stand on pedestals.
    speeds : array_like, shape (N,)
        Spin speeds, rad/s.
    solver : {"assembled"}
        The solver of the shaft's response (the chain solver has no pedestals).

    Returns
    -------
    PedestalResponse

    Raises
    ------
    RotorbeamError
        If no bearing stands on a pedestal.
    """
    chosen = [(i, b, b.pedestal) for i, b in enumerate(rotor.bearings) if b.pedestal is not None]
    if not chosen:
        raise RotorbeamError(
            "pedestal response: no bearing stands on a pedestal (bearings[i].pedestal)"
        )
    x = np.array([b.x for _, b, _ in chosen])
    shaft = response_to_unbalance(rotor, speeds, at=x, solver=solver)
    speed = shaft.speed
    s = 1j * speed
    forward = np.empty((speed.size, len(chosen)), dtype=complex)
    backward = np.empty_like(forward)
    for column, (i, b, pedestal) in enumerate(chosen):
        z_b = impedance(bearing_matrices(b, speed, label=f"B{i + 1}"), s)
        z_p = impedance(pedestal.matrices(), s)
        d, c, d_m, c_m = whirl_parts(pedestal_motion(z_b, z_p))
        w_a, w_b = shaft.W[:, column], shaft.W_backward[:, column]
        forward[:, column] = d * w_a + c * w_b
        backward[:, column] = c_m * w_a + d_m * w_b
    return PedestalResponse(
        speed=speed,
        bearing=np.array([i + 1 for i, _, _ in chosen]),
        x=x,
        forward=forward,
        backward=backward,
        shaft_forward=shaft.W.copy(),
        shaft_backward=shaft.W_backward.copy(),
    )
