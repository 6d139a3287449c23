"""Synchronous unbalance response of the finite-element model.

See :mod:`rotorbeam.fem` for the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError
from rotorbeam.fem.assembly import Direction, FEModel, checked_direction, dynamic_matrix
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor

__all__ = ["NodalResponse", "unbalance_response"]

#: Entries of the dynamic matrices built at once by :func:`unbalance_response`.
SOLVE_CHUNK = 2**22


@dataclass(frozen=True)
class NodalResponse:
    """Forced response at the nodes, one row per spin speed.

    Attributes
    ----------
    spin : ndarray, shape (N,)
        Spin speed ``Omega``, rad/s.
    omega : ndarray, shape (N,)
        Whirl frequency solved for, rad/s: ``+Omega`` (forward) or ``-Omega`` (backward).
    x : ndarray, shape (n_nodes,)
        Node positions, m.
    W : ndarray of complex, shape (N, n_nodes)
        Lateral displacement amplitude, m (zero on rigid supports).
    Psi : ndarray of complex, shape (N, n_nodes)
        Rotation amplitude, rad.
    W_backward, Psi_backward : ndarray of complex, shape (N, n_nodes)
        The backward component ``B`` of an anisotropic model (zeros for an isotropic
        one), m and rad: the motion is ``W exp(j omega t) + conj(W_backward
        exp(j omega t))`` (docs/theory.md section 8), so the orbit of a node is the
        ellipse ``w_y + j w_z`` with semi-axes ``|W| + |W_backward|`` and
        ``||W| - |W_backward||``.

    Notes
    -----
    For a real-coordinate amplitude ``w_y = Re(Y exp(j omega t))``,
    ``w_z = Re(Z exp(j omega t))``: ``Y = W + W_backward``, ``Z = -j (W - W_backward)``.
    """

    spin: np.ndarray
    omega: np.ndarray
    x: np.ndarray
    W: np.ndarray
    Psi: np.ndarray
    W_backward: np.ndarray
    Psi_backward: np.ndarray

    @property
    def orbit(self) -> tuple[np.ndarray, np.ndarray]:
        """Semi-major and semi-minor axes of each node's orbit, m, shape (N, n_nodes)."""
        a, b = np.abs(self.W), np.abs(self.W_backward)
        return a + b, np.abs(a - b)


def _station_unbalance(model: FEModel, unbalance: Rotor | Layout | np.ndarray) -> np.ndarray:
    if isinstance(unbalance, Rotor):
        unbalance = layout(unbalance)
    if isinstance(unbalance, Layout):
        stations = model.x[model.station_node]
        scale = max(abs(stations[-1] - stations[0]), 1.0)
        if unbalance.n_stations != len(stations) or not np.allclose(
            unbalance.x, stations, rtol=0.0, atol=1e-9 * scale
        ):
            raise RotorbeamError(
                "the rotor's stations do not match the finite-element model's: build the "
                "model from the same rotor"
            )
        return np.asarray(unbalance.unbalance, dtype=complex)
    values = np.asarray(unbalance, dtype=complex)
    if values.shape != model.station_node.shape:
        raise RotorbeamError(
            f"the unbalance needs one complex value (kg m) per station, "
            f"{len(model.station_node)} in all, not shape {values.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise RotorbeamError("the unbalance (kg m) must be finite")
    return values


@single_blas_thread
def unbalance_response(
    model: FEModel,
    unbalance: Rotor | Layout | np.ndarray,
    spin: np.ndarray,
    *,
    direction: Direction = "forward",
) -> NodalResponse:
    """Synchronous unbalance response at the nodes.

    Solves ``D(omega, Omega) u = F`` with ``F = U Omega^2`` on the ``W`` of each
    station's node (``U = m e exp(j phase)``), at ``omega = +Omega`` (forward) or
    ``omega = -Omega`` (backward, same ``F``), the supports at ``Omega``. A force on
    a rigid support goes into its reaction. An anisotropic model is solved in the
    doubled form ``D2 [u_A, u_B] = [F, 0]`` (docs/theory.md section 8): the
    unbalance drives the forward component, the supports couple in the backward one.

    Parameters
    ----------
    model : FEModel
        The finite-element model.
    unbalance : Rotor, Layout or array_like of complex, shape (n_stations,)
        The rotor (or its layout) whose disks carry the unbalance, or the complex
        unbalance ``m e exp(j phase)`` at each station, kg m.
    spin : array_like, shape (N,)
        Spin speeds ``Omega``, rad/s.
    direction : {"forward", "backward"}
        Synchronous whirl direction solved for.

    Returns
    -------
    NodalResponse

    Raises
    ------
    RotorbeamError
        If the unbalance does not fit the model, or ``D`` is singular at a speed
        (an undamped critical speed).
    """
    sign = 1.0 if checked_direction(direction) == "forward" else -1.0
    spin = np.atleast_1d(np.asarray(spin, dtype=float))
    if spin.ndim != 1:
        raise RotorbeamError("spin must be a scalar or a one-dimensional array (rad/s)")
    station_u = _station_unbalance(model, unbalance)
    omega = sign * spin
    per_dof = np.zeros(model.n_dof, dtype=complex)
    dof = model.w_dof[model.station_node]
    held = dof >= 0
    np.add.at(per_dof, dof[held], station_u[held])
    F = per_dof[None, :] * (spin**2)[:, None]
    size = model.n_unknowns
    if size != model.n_dof:  # doubled: the force acts on the forward (A) half only
        F = np.concatenate([F, np.zeros_like(F)], axis=1)
    u = np.empty((len(spin), size), dtype=complex)
    chunk = max(1, SOLVE_CHUNK // max(size**2, 1))
    for start in range(0, len(spin), chunk):
        part = slice(start, start + chunk)
        D = dynamic_matrix(model, omega[part], spin[part])
        try:
            u[part] = np.linalg.solve(D, F[part, :, None])[..., 0]
        except np.linalg.LinAlgError:
            raise RotorbeamError(
                "the dynamic matrix is singular at one of the spin speeds (an undamped "
                "critical speed): move the speed or add damping"
            ) from None
    n = model.n_dof
    W, Psi = model.nodal(u[:, :n])
    if size == n:
        W_b, Psi_b = np.zeros_like(W), np.zeros_like(Psi)
    else:
        W_b, Psi_b = model.nodal(u[:, n:])
    return NodalResponse(
        spin=spin, omega=omega, x=model.x, W=W, Psi=Psi, W_backward=W_b, Psi_backward=Psi_b
    )
