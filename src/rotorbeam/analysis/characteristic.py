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

from rotorbeam._parallel import CACHE_FIELD_POINTS, over_points
from rotorbeam._threads import single_blas_thread
from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Rotor
from rotorbeam.solvers import SolverName, compiled, solve
from rotorbeam.solvers.kernel import (
    KERNEL_FIELDS,
    DeltaKernel,
    delta_kernel,
    kernel_applies,
    kernel_delta,
)
from rotorbeam.supports import SupportTerms
from rotorbeam.tabular import DataSpec, Tabular, Variable

#: Most (point x field) work of one chunk of the compiled loop (a thread's unit):
#: about 4 ms, where the threads of a call pay for themselves (a chunk of the paper
#: rotor, 256 points of 10 fields, does not: it stays whole).
COMPILED_CHUNK_WORK = 4096

__all__ = ["Characteristic", "characteristic", "prepared"]

_TERMS = ("kd", "kc", "cd", "cc", "md", "mc")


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


def prepared(lay: Layout | DeltaKernel, solver: SolverName = "assembled") -> Layout | DeltaKernel:
    """What a search passes to :func:`characteristic` for many calls on one rotor.

    The rotor's constants prepared once (:func:`rotorbeam.solvers.kernel.delta_kernel`)
    where the fused kernel solves it (isotropic supports, few fields, the assembled
    solver), else the layout itself; constants already prepared are passed through.
    """
    if isinstance(lay, DeltaKernel):
        return lay if solver == "assembled" else lay.layout
    if solver == "assembled" and kernel_applies(lay):
        return delta_kernel(lay)
    return lay


@single_blas_thread
def characteristic(
    rotor: Rotor | Layout | DeltaKernel,
    omega: object,
    spin: object,
    *,
    solver: SolverName = "assembled",
    supports: SupportTerms | None = None,
) -> Characteristic:
    """Evaluate ``Delta(omega, Omega)`` at a batch of points.

    Parameters
    ----------
    rotor : Rotor, Layout or DeltaKernel
        The rotor, its layout, or its layout's constants prepared by
        :func:`rotorbeam.solvers.kernel.delta_kernel` (a search that calls ``Delta``
        many times prepares them once).
    omega : array_like of complex, shape (N,)
        Signed whirl frequencies, rad/s (``> 0`` forward, ``< 0`` backward).
    spin : array_like, shape (N,)
        Spin speeds, rad/s.
    solver : {"assembled", "chain"}
        Which solver's determinant.
    supports : SupportTerms, optional
        Isotropic support terms per point (arrays (N, n + 1)) in place of the rotor's,
        e.g. a different support stiffness at each point (the critical speed map);
        only where the fused kernel solves the rotor.

    Returns
    -------
    Characteristic
    """
    kernel = rotor if isinstance(rotor, DeltaKernel) else None
    if kernel is not None:
        lay = kernel.layout
    else:
        lay = rotor if isinstance(rotor, Layout) else layout(rotor)
    omega = np.atleast_1d(np.asarray(omega, dtype=complex))
    spin = np.asarray(spin, dtype=float)
    if spin.shape != omega.shape:
        spin = np.broadcast_to(spin, omega.shape)
    # (Asked once a call: a root search makes hundreds of small calls.)
    with_compiled = compiled.available()
    fused = solver == "assembled" and kernel_applies(lay)
    if fused and kernel is None:
        kernel = delta_kernel(lay)
    if supports is not None and not fused:
        raise RotorbeamError(
            "supports per point: only for isotropic rotors with the assembled solver, of at "
            f"most {KERNEL_FIELDS} fields without the compiled kernel (rotorbeam[fast])"
        )
    if omega.size and not (np.isfinite(omega).all() and np.isfinite(spin).all()):
        raise RotorbeamError("whirl frequencies and spin speeds must be finite numbers")

    def general(w: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        solution = solve(lay, w, s, solver=solver, coefficients=False)
        return solution.log_abs_delta, solution.delta_phase, solution.log_delta_scale

    def chunk(part: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if not fused:
            return general(omega[part], spin[part])
        # The fused kernel: the same Delta in fewer operations.
        terms = supports
        if terms is not None:
            # The arrays per point are cut to the chunk; those of one row broadcast.
            values = {name: getattr(terms, name) for name in _TERMS}
            terms = SupportTerms(
                **{n: v if v.shape[0] == 1 else v[part] for n, v in values.items()}
            )
        if with_compiled:
            return compiled.compiled_delta(kernel, omega[part], spin[part], terms)
        return kernel_delta(kernel, omega[part], spin[part], supports=terms)

    # The points split over the cores, in chunks small enough for the cache.
    # (The compiled loop solves a point in about 1 us a field, 4 for the doubled state,
    # whatever the batch: its chunks are cut by work, so that a root search's calls of
    # a few dozen points on a long rotor run on every core too.)
    if fused and with_compiled:
        work = lay.n_fields * (1 if lay.isotropic else 4)
        max_chunk = max(1, COMPILED_CHUNK_WORK // work)
    else:
        max_chunk = CACHE_FIELD_POINTS // lay.n_fields
    parts = over_points(chunk, omega.size, max_chunk=max_chunk)
    if len(parts) == 1:
        log_abs, phase, log_scale = parts[0]
    else:
        log_abs, phase, log_scale = (np.concatenate(v) for v in zip(*parts, strict=True))
    return Characteristic(
        omega=omega,
        speed=np.array(spin),
        log_abs=log_abs,
        phase=phase,
        log_scale=log_scale,
    )
