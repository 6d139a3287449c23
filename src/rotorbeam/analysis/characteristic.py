"""The characteristic function ``Delta(omega, Omega)``: the paper's ``|P|`` (eq. 50).

``Delta`` is the determinant of the rotor's homogeneous equations at whirl
frequency ``omega`` and spin ``Omega``; it vanishes exactly at the free whirl
frequencies. Both solvers give the same function (the chain's 4x4 ``|P|`` and the
assembled banded determinant, normalized so that the choice of basis drops out).

Two scalings are returned:

* ``value``: ``Delta`` in dimensionless variables divided by its exponential
  growth ``exp(sum Re lambda L)``, finite and smooth over any range, real for an
  undamped rotor on the synchronous lines ``omega = +-Omega`` (its sign changes
  mark the undamped critical speeds);
* ``log_si``: the complex logarithm of ``Delta`` written in SI units for the
  left-end states of the fields, an entire function of ``omega`` (no poles), used
  for root finding and root counting in the complex plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.solvers import SolverName
from rotorbeam.solvers.delta import Delta, prepare_delta
from rotorbeam.supports import SupportTerms

__all__ = ["Characteristic", "Delta", "characteristic", "prepared"]


@dataclass(frozen=True, repr=False)
class Characteristic(Tabular):
    """Values of ``Delta`` at a batch of points.

    Attributes
    ----------
    omega : ndarray of complex, shape (N,)
        Whirl frequencies, rad/s.
    speed : ndarray, shape (N,)
        Spin speeds, rad/s.
    log_abs : ndarray, shape (N,)
        ``ln |Delta|`` of the finite, scaled ``Delta``.
    phase : ndarray of complex, shape (N,)
        ``Delta / |Delta|`` (the same for both scalings).
    log_scale : ndarray, shape (N,)
        Add to ``log_abs`` for ``ln |Delta_SI|``.
    """

    omega: np.ndarray
    speed: np.ndarray
    log_abs: np.ndarray
    phase: np.ndarray
    log_scale: np.ndarray

    @property
    def value(self) -> np.ndarray:
        """The finite, scaled ``Delta`` (dimensionless)."""
        with np.errstate(under="ignore"):
            return self.phase * np.exp(self.log_abs)

    @property
    def log_si(self) -> np.ndarray:
        """``ln Delta_SI`` with its imaginary part the phase angle in (-pi, pi]."""
        return self.log_abs + self.log_scale + 1j * np.angle(self.phase)

    def _data(self) -> DataSpec:
        point = ("point",)
        return DataSpec(
            title="characteristic determinant Delta",
            dims=point,
            coords={"point": Variable(point, np.arange(1, self.omega.size + 1), "1", "point")},
            data={
                "omega": Variable(point, self.omega, "rad/s", "whirl frequency"),
                "speed": Variable(point, self.speed, "rad/s", "spin speed"),
                "log_abs": Variable(point, self.log_abs, "1", "ln |Delta|, scaled"),
                "phase": Variable(point, self.phase, "1", "Delta / |Delta|"),
                "log_scale": Variable(point, self.log_scale, "1", "ln of the SI scale"),
            },
            headline=f"smallest ln |Delta| {np.min(self.log_abs):.6g}" if self.omega.size else "",
        )


def prepared(lay: Layout | Delta, solver: SolverName = "assembled") -> Delta:
    """What a search passes to :func:`characteristic` for many calls on one rotor: its
    :class:`~rotorbeam.solvers.delta.Delta`, built once (one already built for this
    solver is passed through)."""
    return prepare_delta(lay, solver)


@single_blas_thread
def characteristic(
    rotor: Rotor | Layout | Delta,
    omega: object,
    spin: object,
    *,
    solver: SolverName = "assembled",
    supports: SupportTerms | None = None,
) -> Characteristic:
    """Evaluate ``Delta(omega, Omega)`` at a batch of points.

    Parameters
    ----------
    rotor : Rotor, Layout or Delta
        The rotor, its layout, or its prepared ``Delta``
        (:func:`rotorbeam.solvers.delta.prepare_delta`: a search that calls it many
        times prepares it once).
    omega : array_like of complex, shape (N,)
        Signed whirl frequencies, rad/s (``> 0`` forward, ``< 0`` backward).
    spin : array_like, shape (N,)
        Spin speeds, rad/s.
    solver : {"assembled", "chain"}
        Which solver's determinant (a prepared ``Delta`` of another solver is rebuilt
        for this one).
    supports : SupportTerms, optional
        Isotropic support terms per point (arrays (N, n + 1)) in place of the rotor's,
        e.g. a different support stiffness at each point (the critical speed map);
        only where the fused kernel solves the rotor.

    Returns
    -------
    Characteristic
    """
    if isinstance(rotor, Rotor):
        rotor = layout(rotor)
    delta = prepare_delta(rotor, solver)
    omega, spin, log_abs, phase, log_scale = delta(omega, spin, supports=supports)
    return Characteristic(
        omega=omega, speed=spin, log_abs=log_abs, phase=phase, log_scale=log_scale
    )
