"""Whirling mode shapes (the paper's eqs. 51-53, Figs. 14-15).

At a root of ``Delta`` the homotopic equations have a non-trivial solution, the
mode shape. Two ways to get it:

* ``"svd"`` (default, robust): the null vector of the assembled solver's final
  4x4 system (its smallest right singular vector), carried back through the
  stored orthogonal eliminations to every field;
* ``"natanson"`` (the paper's): the algebraic complements (cofactors) of the
  first row of the chain's 4x4 matrix ``P`` give the first field's coefficient
  vector (eq. 51), and the chain carries it to the others (eq. 53).

Shapes are normalized so that the largest ``|W|`` along the shaft is 1, with
``W`` real and positive there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.critical import CriticalSpeeds, critical_speeds
from rotorbeam.analysis.direction import shaft_weights, whirl_direction
from rotorbeam.analysis.response import backward_states_at, shaft_positions, states_at
from rotorbeam.analysis.search import DIRECTIONS, SIGN
from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.plotting import mode_shapes_figure
from rotorbeam.results import position_coords
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import SolverName, solve

__all__ = ["ModeShape", "mode_shape", "shapes_at", "critical_mode_shapes"]

NullMethod = Literal["svd", "natanson"]


@dataclass(frozen=True, repr=False)
class ModeShape(Tabular):
    """A whirling mode shape along the shaft.

    Attributes
    ----------
    direction : str
        ``"forward"`` or ``"backward"``.
    speed : float
        Spin speed, rad/s.
    eigenvalue : complex
        The whirl root ``omega``, rad/s.
    x, side : ndarray, shape (P,)
        Positions along the shaft (m) and sides, as in
        :class:`~rotorbeam.results.ShaftResponse`.
    W, Psi, Q, M : ndarray of complex, shape (P,)
        The shape: displacement (max ``|W|`` = 1), slope (1/m), shear force and
        bending moment (per unit of the largest displacement: N/m, N m/m).
    method : str
        ``"svd"`` or ``"natanson"``.
    W_backward, Psi_backward, Q_backward, M_backward : ndarray of complex, shape (P,)
        The backward whirl component ``B`` of the shape (zero for isotropic
        supports), on the same scale: the orbit at each position is the ellipse
        ``W exp(j omega t) + conj(W_backward) exp(-j conj(omega) t)``.
    forward_share : float
        The forward component's share of the shaft's kinetic energy (1 or 0 for
        isotropic supports).
    residual : float
        Smallest singular value of the final 4x4 system over its largest (how
        singular the system is at ``eigenvalue``; round-off at an exact root).
    """

    direction: str
    speed: float
    eigenvalue: complex
    x: np.ndarray
    side: np.ndarray
    W: np.ndarray
    Psi: np.ndarray
    Q: np.ndarray
    M: np.ndarray
    method: str
    residual: float
    W_backward: np.ndarray | None = None
    Psi_backward: np.ndarray | None = None
    Q_backward: np.ndarray | None = None
    M_backward: np.ndarray | None = None
    forward_share: float = 1.0

    @property
    def major(self) -> np.ndarray:
        """Semi-major axis of the orbit at each position (same scale as ``W``)."""
        backward = 0.0 if self.W_backward is None else np.abs(self.W_backward)
        return np.abs(self.W) + backward

    @property
    def minor(self) -> np.ndarray:
        """Semi-minor axis of the orbit at each position."""
        backward = 0.0 if self.W_backward is None else np.abs(self.W_backward)
        return np.abs(np.abs(self.W) - backward)

    @property
    def log_dec(self) -> float:
        """Logarithmic decrement ``2 pi Im omega / |Re omega|``."""
        return float(2 * np.pi * self.eigenvalue.imag / abs(self.eigenvalue.real))

    @property
    def frequency(self) -> float:
        """Damped natural frequency ``|Re omega|``, rad/s."""
        return float(abs(self.eigenvalue.real))

    def _data(self) -> DataSpec:
        along = ("position",)
        data = {}
        for name, unit, what in (
            ("W", "1", "displacement, largest |W| = 1"),
            ("Psi", "1/m", "slope per unit displacement"),
            ("Q", "N/m", "shear force per unit displacement"),
            ("M", "N m/m", "bending moment per unit displacement"),
        ):
            data[name] = Variable(along, getattr(self, name), unit, what)
            backward = getattr(self, f"{name}_backward")
            if backward is not None:
                data[f"{name}_backward"] = Variable(along, backward, unit, f"{what}, backward")
        return DataSpec(
            title=f"{self.direction} mode shape at {self.speed:.6g} rad/s",
            dims=along,
            coords=position_coords(self.x, self.side),
            data=data,
            attrs={
                "direction": self.direction,
                "speed": self.speed,
                "eigenvalue_real": float(self.eigenvalue.real),
                "eigenvalue_imag": float(self.eigenvalue.imag),
                "frequency": self.frequency,
                "log_dec": self.log_dec,
                "method": self.method,
                "residual": self.residual,
                "forward_share": self.forward_share,
            },
            attr_units={
                "speed": "rad/s",
                "eigenvalue_real": "rad/s",
                "eigenvalue_imag": "rad/s",
                "frequency": "rad/s",
                "log_dec": "1",
                "residual": "1",
                "forward_share": "1",
            },
            headline=(
                f"whirl {self.frequency:.6g} rad/s, log dec {self.log_dec:.4g}, "
                f"residual {self.residual:.2g}"
            ),
        )

    def plot(self, rotor, **options: object):
        """The shape along the shaft (:func:`rotorbeam.plotting.mode_shapes_figure`)."""

        return mode_shapes_figure([self], rotor, **options)


def _shapes(
    rotor: Rotor,
    omega: np.ndarray,
    spin: np.ndarray,
    method: NullMethod,
    resolution: int,
) -> tuple[ModeShape, ...]:
    """Mode shapes at whirl roots ``omega`` (spins ``spin``), all in one batched solve."""
    if method not in ("svd", "natanson"):
        raise RotorbeamError(f"method = {method!r}: must be 'svd' or 'natanson'")
    lay = layout(rotor)
    solver: SolverName = "assembled" if method == "svd" else "chain"
    omega = np.asarray(omega, dtype=complex)
    spin = np.asarray(spin, dtype=float)
    if omega.size == 0:
        return ()
    solution = solve(lay, omega, spin, solver=solver, null=method)
    condition = solution.condition
    if condition is None:  # (a guard: a solve with coefficients gives it)
        raise RotorbeamError(f"mode shapes: the {solver} solver gave no condition number")
    x, side = shaft_positions(lay, resolution=resolution)
    states = states_at(solution, x, side)  # (modes, positions, 4)
    backward = backward_states_at(solution, x, side)
    # Scale: the largest orbit (semi-major axis) is 1, with W real and positive there.
    major = np.abs(states[..., 0]) + np.abs(backward[..., 0])
    peak = np.argmax(major, axis=1)
    scale = states[np.arange(omega.size), peak, 0]
    scale = (
        np.where(np.abs(scale) > 0, scale / np.abs(scale), 1.0) * major[np.arange(omega.size), peak]
    )
    if np.any(scale == 0):
        bad = omega[np.flatnonzero(scale == 0)[0]]
        raise RotorbeamError(f"the mode at omega = {bad} rad/s has no displacement")
    states = states / scale[:, None, None]
    backward = backward / np.conj(scale)[:, None, None]
    if lay.isotropic:
        directions = np.where(omega.real > 0, "forward", "backward")
        shares = (omega.real > 0).astype(float)
    else:
        inside = side == 0
        directions, shares = whirl_direction(
            states[:, inside, 0], backward[:, inside, 0], shaft_weights(lay, x[inside])
        )
    return tuple(
        ModeShape(
            direction=str(directions[k]),
            speed=float(spin[k]),
            eigenvalue=complex(omega[k]),
            x=x,
            side=side,
            W=states[k, :, 0],
            Psi=states[k, :, 1],
            Q=states[k, :, 2],
            M=states[k, :, 3],
            method=method,
            residual=float(1.0 / condition[k]),
            W_backward=backward[k, :, 0],
            Psi_backward=backward[k, :, 1],
            Q_backward=backward[k, :, 2],
            M_backward=backward[k, :, 3],
            forward_share=float(shares[k]),
        )
        for k in range(omega.size)
    )


@single_blas_thread
def mode_shape(
    rotor: Rotor,
    omega: complex,
    spin: float,
    *,
    method: NullMethod = "svd",
    resolution: int = 400,
) -> ModeShape:
    """The mode shape at a root ``omega`` of ``Delta(omega, spin)``.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    omega : complex
        A whirl root, rad/s (forward for ``Re omega > 0``).
    spin : float
        Spin speed, rad/s.
    method : {"svd", "natanson"}
        Null vector of the assembled system, or the paper's algebraic complements.
    resolution : int
        About how many positions along the shaft.

    Returns
    -------
    ModeShape
    """
    return _shapes(rotor, np.array([omega]), np.array([spin]), method, resolution)[0]


@single_blas_thread
def shapes_at(
    rotor: Rotor,
    critical: CriticalSpeeds,
    *,
    method: NullMethod = "svd",
    resolution: int = 400,
) -> tuple[ModeShape, ...]:
    """Mode shapes at given critical speeds, all in one batched solve.

    At a damped critical speed ``Omega`` the whirl root is ``+-Omega + j eta`` with
    ``eta = log_dec Omega / (2 pi)``; an undamped reading has ``eta = 0``. Speeds
    reported as NaN (a ``"peak"`` reading without a peak) are skipped.

    Returns
    -------
    tuple of ModeShape
        Forward modes first, each direction in the order of ``critical``.
    """
    omega, spin = [], []
    # Anisotropic supports: every critical speed is a root on omega = +Omega.
    signs = SIGN if rotor.isotropic else dict.fromkeys(DIRECTIONS, 1.0)
    for direction in DIRECTIONS:
        speeds = critical.direction(direction)
        log_dec = critical.log_dec(direction)
        eta = np.zeros(speeds.shape) if log_dec is None else log_dec * speeds / (2 * np.pi)
        keep = np.isfinite(speeds)
        omega.append(signs[direction] * speeds[keep] + 1j * eta[keep])
        spin.append(speeds[keep])
    return _shapes(rotor, np.concatenate(omega), np.concatenate(spin), method, resolution)


@single_blas_thread
def critical_mode_shapes(
    rotor: Rotor,
    *,
    count: int = 4,
    method: NullMethod = "svd",
    resolution: int = 400,
) -> tuple[ModeShape, ...]:
    """Mode shapes at the lowest ``count`` forward and backward critical speeds.

    For a damped rotor these are the damped critical speeds: the whirl root
    ``omega = +-Omega + j eta`` at spin ``Omega`` (those that
    :func:`rotorbeam.critical_speeds` finds, which warns about any it cannot).

    Returns
    -------
    tuple of ModeShape
        Forward modes first, each direction ascending.
    """
    critical = critical_speeds(rotor, count=count)
    return shapes_at(rotor, critical, method=method, resolution=resolution)
