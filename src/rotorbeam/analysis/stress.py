"""Shaft stresses from the response (the paper's eq. 19, Figs. 12-13, Table 4).

Axial and torsional loads neglected, as in the paper: bending stress amplitude
``sigma = |M| / W_b`` at the outer fibre (``W_b = pi (d^4 - d_in^4) / (32 d)``),
average shear stress amplitude ``tau = |Q| / S`` and the reduced (von Mises)
amplitude ``sqrt(sigma^2 + 3 tau^2)``. In an isotropic rotor the whirl orbit is a
circle, so these amplitudes are also the largest values over a revolution.
"""

from __future__ import annotations

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.response import Direction, _locate, shaft_response
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.results import StressDistribution
from rotorbeam.solvers import SolverName

__all__ = ["shaft_stresses"]


@single_blas_thread
def shaft_stresses(
    rotor: Rotor,
    speed: float,
    *,
    resolution: int = 400,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> StressDistribution:
    """Stress amplitudes along the whole shaft at one spin speed.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speed : float
        Spin speed, rad/s.
    resolution : int
        About how many positions along the shaft (both sides of every station where
        a stress jumps are always included).
    direction, solver
        As in :func:`rotorbeam.analysis.response.unbalance_response`.

    Returns
    -------
    StressDistribution
    """
    response = shaft_response(
        rotor, speed, resolution=resolution, direction=direction, solver=solver
    )
    lay = layout(rotor)
    fields, _ = _locate(lay, response.x, response.side)
    moment = np.abs(response.M[0])
    shear = np.abs(response.Q[0])
    sigma = moment / lay.section_modulus[fields]
    tau = shear / lay.area[fields]
    return StressDistribution(
        speed=float(response.speed[0]),
        x=response.x,
        side=response.side,
        deflection=np.abs(response.W[0]),
        moment=moment,
        shear=shear,
        sigma=sigma,
        tau=tau,
        reduced=np.sqrt(sigma**2 + 3.0 * tau**2),
        direction=direction,
        solver=solver,
        warnings=response.warnings,
    )
