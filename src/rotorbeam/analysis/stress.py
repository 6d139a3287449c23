"""Shaft stresses from the response (the paper's eq. 19, Figs. 12-13, Table 4).

Axial and torsional loads neglected, as in the paper: bending stress amplitude
``sigma = |M| / W_b`` at the outer fibre (``W_b = pi (d^4 - d_in^4) / (32 d)``),
average shear stress amplitude ``tau = |Q| / S`` and the reduced (von Mises)
amplitude ``sqrt(sigma^2 + 3 tau^2)``. In an isotropic rotor the whirl orbit is a
circle, so these amplitudes are also the largest values over a revolution.

With anisotropic supports the moment and shear describe ellipses,
``M(t) = M_A exp(j Omega t) + conj(M_B) exp(-j Omega t)`` (docs/theory.md section 8),
and the reduced stress is its largest value over one revolution: with
``|M(t)|^2 = |M_A|^2 + |M_B|^2 + 2 Re(M_A M_B exp(2 j Omega t))`` and the same for
``Q``,

    max_t (sigma(t)^2 + 3 tau(t)^2) = a + |c|,
    a = (|M_A|^2 + |M_B|^2) / W_b^2 + 3 (|Q_A|^2 + |Q_B|^2) / S^2,
    c = 2 M_A M_B / W_b^2 + 6 Q_A Q_B / S^2.

``sigma`` and ``tau`` are then the largest bending and shear stresses over the
revolution (``|M_A| + |M_B|``, ``|Q_A| + |Q_B|``), which need not occur at the same
instant as the largest reduced stress.
"""

from __future__ import annotations

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.response import Direction, locate, shaft_response, shaft_responses
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.results import ShaftResponse, StressDistribution
from rotorbeam.solvers import SolverName

__all__ = ["largest_reduced_stress", "shaft_stresses", "stresses_along"]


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
    return stresses_along(rotor, response)


def stresses_along(rotor: Rotor, response: ShaftResponse) -> StressDistribution:
    """The stress amplitudes of a :func:`~rotorbeam.analysis.response.shaft_response` of
    ``rotor`` (one speed): what :func:`shaft_stresses` returns at that speed, without
    solving the response again (the report has it already)."""
    moment, shear, sigma, tau, reduced = _stresses(rotor, response)
    return StressDistribution(
        speed=float(response.speed[0]),
        x=response.x,
        side=response.side,
        deflection=response.major[0],
        moment=moment[0],
        shear=shear[0],
        sigma=sigma[0],
        tau=tau[0],
        reduced=reduced[0],
        direction=response.direction,
        solver=response.solver,
        warnings=response.warnings,
    )


@single_blas_thread
def largest_reduced_stress(
    rotor: Rotor,
    speeds: object,
    *,
    resolution: int = 400,
    direction: Direction = "forward",
    solver: SolverName = "assembled",
) -> np.ndarray:
    """The largest reduced stress amplitude along the shaft at each spin speed, Pa.

    :attr:`StressDistribution.max_reduced` of :func:`shaft_stresses` at every speed,
    from one batched solve (a study's resonance peaks, say).

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speeds : array_like, shape (S,)
        Spin speeds, rad/s.
    resolution, direction, solver
        As in :func:`shaft_stresses`.

    Returns
    -------
    ndarray, shape (S,)
        The largest reduced (von Mises) stress amplitude at each speed, Pa.
    """
    response = shaft_responses(
        rotor, speeds, resolution=resolution, direction=direction, solver=solver
    )
    return _stresses(rotor, response)[4].max(axis=1)


def _stresses(rotor: Rotor, response):
    """Moment, shear (N m, N), bending, shear and reduced stress amplitudes (Pa) at
    every speed and position of ``response``, arrays (S, P)."""
    lay = layout(rotor)
    fields, _ = locate(lay, response.x, response.side)
    modulus, area = lay.section_modulus[fields], lay.area[fields]
    m_a, m_b = response.M, response.M_backward
    q_a, q_b = response.Q, response.Q_backward
    moment = np.abs(m_a) + np.abs(m_b)
    shear = np.abs(q_a) + np.abs(q_b)
    mean = (np.abs(m_a) ** 2 + np.abs(m_b) ** 2) / modulus**2
    mean += 3.0 * (np.abs(q_a) ** 2 + np.abs(q_b) ** 2) / area**2
    swing = np.abs(2.0 * m_a * m_b / modulus**2 + 6.0 * q_a * q_b / area**2)
    return moment, shear, moment / modulus, shear / area, np.sqrt(mean + swing)
