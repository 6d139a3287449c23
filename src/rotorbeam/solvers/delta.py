"""``Delta(omega, Omega)`` of one rotor, prepared once: the object every search takes.

A :class:`Delta` is built once per rotor and analysis (:func:`prepare_delta`) from a
layout, a solver and a back-end, and called on arrays of whirl frequencies and spin
speeds. It holds everything that does not change from one call to the next:

* the back-end, chosen here and nowhere else: ``"compiled"`` (the numba loop of
  :mod:`rotorbeam.solvers.compiled`, any rotor, the assembled solver), ``"numpy"`` (the
  fused array operations of :mod:`rotorbeam.solvers.kernel`, isotropic rotors of at
  most :data:`~rotorbeam.solvers.kernel.KERNEL_FIELDS` fields) or ``"general"`` (the
  solvers of :func:`rotorbeam.solvers.solve`, any rotor, either solver);
* the rotor's constants for the fused back-ends (:class:`~rotorbeam.solvers.kernel.DeltaKernel`);
* the supports: fixed terms when no bearing depends on the spin speed, else the PCHIP
  interpolant of every bearing table, built once (:func:`rotorbeam.supports.table_interpolant`)
  and evaluated once per distinct spin speed of a call: every frequency point, Newton
  step and branch at one spin shares them (a Campbell's call at one speed evaluates the
  tables once, not once a point).

The values are those of :func:`rotorbeam.solvers.delta.kernel_delta` and of the general
solvers, bit for bit: the same interpolant at the same spin speeds, the same kernel.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rotorbeam._parallel import CACHE_FIELD_POINTS, over_points
from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import Layout
from rotorbeam.solvers import SolverName, compiled, solve
from rotorbeam.solvers.kernel import KERNEL_FIELDS, DeltaKernel, delta_kernel, numpy_delta
from rotorbeam.supports import SupportTerms, support_terms, table_interpolant

__all__ = [
    "BACKENDS",
    "Backend",
    "Delta",
    "backend_for",
    "kernel_applies",
    "kernel_delta",
    "prepare_delta",
]

Backend = Literal["compiled", "numpy", "general"]
BACKENDS: tuple[str, ...] = ("compiled", "numpy", "general")

#: Most (point x field) work of one chunk of the compiled loop (a thread's unit):
#: about 4 ms, where the threads of a call pay for themselves (a chunk of the paper
#: rotor, 256 points of 10 fields, does not: it stays whole).
COMPILED_CHUNK_WORK = 4096

_TERMS = ("kd", "kc", "cd", "cc", "md", "mc")


def backend_for(lay: Layout, solver: SolverName = "assembled") -> Backend:
    """The back-end that evaluates ``Delta`` of ``lay`` with ``solver``: the compiled
    loop where numba is installed, else the fused numpy kernel where it applies
    (isotropic, few fields), else the general solvers; the chain solver always the
    general path. (The one place the back-end is chosen.)

    A rotor with supports that move (bearings on pedestals, magnetic bearings, whirl
    frequency tables: :attr:`Layout.moving`) always takes the general path: their
    impedance depends on the whirl frequency, which the fused loops do not carry, and
    the general assembly clears their poles (:func:`rotorbeam.station.cleared`)."""
    if solver != "assembled" or lay.moving:
        return "general"
    if compiled.available():
        return "compiled"
    if lay.isotropic and lay.n_fields <= KERNEL_FIELDS:
        return "numpy"
    return "general"


def kernel_applies(lay: Layout) -> bool:
    """Whether a fused back-end (compiled or numpy) solves ``lay``: every rotor where
    the compiled loop runs, else isotropic supports and few fields."""
    return backend_for(lay) != "general"


def kernel_delta(
    kernel: DeltaKernel,
    omega: np.ndarray,
    spin: np.ndarray,
    *,
    supports: SupportTerms | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Delta`` at a batch of points from prepared constants, by the fused back-end of
    :func:`backend_for` (the compiled loop where numba runs, else
    :func:`~rotorbeam.solvers.kernel.numpy_delta`, which solves isotropic rotors of at
    most :data:`~rotorbeam.solvers.kernel.KERNEL_FIELDS` fields): ``log_abs, phase,
    log_scale`` as :func:`~rotorbeam.solvers.kernel.numpy_delta` returns them. One
    batch, one thread; supports per point as in :meth:`Delta.__call__`, else the
    kernel's (interpolated at ``spin`` where tabulated)."""
    if supports is None and kernel.supports is None:
        supports = kernel.layout.support_terms(spin)
    if backend_for(kernel.layout) == "compiled":
        return compiled.compiled_delta(kernel, omega, spin, supports)
    return numpy_delta(kernel, omega, spin, supports=supports)


@dataclass(frozen=True)
class Delta:
    """The characteristic function of one rotor, prepared for many calls.

    Build it with :func:`prepare_delta`; call it as ``delta(omega, spin)``.

    Attributes
    ----------
    layout : Layout
        The rotor's stations and fields.
    solver : {"assembled", "chain"}
        Which solver's determinant.
    backend : {"compiled", "numpy", "general"}
        How it is evaluated (module docstring).
    kernel : DeltaKernel or None
        The rotor's constants for the fused back-ends (None for ``"general"``).
    interpolants : tuple or None
        Per bearing of ``layout.supports``, its table's PCHIP interpolant (None for a
        constant bearing); None when no bearing is tabulated.
    """

    layout: Layout
    solver: SolverName
    backend: Backend
    kernel: DeltaKernel | None
    interpolants: tuple | None

    @property
    def fused(self) -> bool:
        """True where the fused kernel (compiled or numpy) evaluates ``Delta``."""
        return self.kernel is not None

    @property
    def isotropic(self) -> bool:
        """True if every support is isotropic (four unknowns a field)."""
        return self.layout.isotropic

    @property
    def fixed_supports(self) -> SupportTerms | None:
        """The support terms when no support depends on the spin speed, else None."""
        if self.kernel is not None:
            return self.kernel.supports
        return None if self.layout.tabulated else self.layout.support_terms(np.zeros(1))

    def support_terms(self, spin: np.ndarray) -> SupportTerms:
        """The summed support terms at the spin speeds ``spin`` (rad/s), arrays (N, n + 1),
        or (1, n + 1) when they are the same for every point (no table, or one spin
        speed): each bearing table is evaluated once per distinct spin speed."""
        fixed = self.fixed_supports
        if fixed is not None:
            return fixed
        spin = np.atleast_1d(np.asarray(spin, dtype=float))
        # The tables see |spin| (supports.bearing_matrices): one evaluation per value.
        distinct, where = np.unique(np.abs(spin), return_inverse=True)
        terms = support_terms(
            self.layout.supports,
            self.layout.n_stations,
            distinct,
            interpolants=self.interpolants,
        )
        if distinct.size == 1:
            return terms
        return SupportTerms(**{name: getattr(terms, name)[where] for name in _TERMS})

    def with_supports(self, supports: SupportTerms | None, lay: Layout | None = None) -> Delta:
        """This ``Delta`` with other fixed support terms (fused back-ends only; ``lay``
        the layout they belong to, if given): the rotor's constants kept."""
        if self.kernel is None:
            raise RotorbeamError("fixed support terms: only for the fused Delta kernel")
        out = copy.copy(self)
        kernel = self.kernel.with_supports(supports, lay)
        object.__setattr__(out, "kernel", kernel)
        object.__setattr__(out, "layout", kernel.layout)
        if lay is not None:
            object.__setattr__(out, "interpolants", _interpolants(lay))
        return out

    def with_nonconservative(self, factor: float) -> Delta:
        """The ``Delta`` of ``layout.with_nonconservative(factor)``: the damping and the
        circulatory stiffness of every support scaled by ``factor``; the fields' constants
        kept, tables interpolated anew (PCHIP of the scaled table, as the rotor's)."""
        lay = self.layout.with_nonconservative(factor)
        out = copy.copy(self)
        object.__setattr__(out, "layout", lay)
        object.__setattr__(out, "interpolants", _interpolants(lay))
        if self.kernel is not None:
            object.__setattr__(out, "kernel", self.kernel.with_nonconservative(factor))
        return out

    def __call__(
        self, omega: object, spin: object, *, supports: SupportTerms | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``Delta`` at a batch of points.

        Parameters
        ----------
        omega : array_like of complex, shape (N,)
            Signed whirl frequencies, rad/s (``> 0`` forward, ``< 0`` backward).
        spin : array_like, shape (N,) or scalar
            Spin speeds, rad/s.
        supports : SupportTerms, optional
            Support terms per point (arrays (N, n + 1) or (1, n + 1)) in place of the
            rotor's, e.g. a different support stiffness at each point (the critical
            speed map); fused back-ends only.

        Returns
        -------
        omega, spin, log_abs, phase, log_scale : ndarray, shape (N,)
            The points and ``ln |Delta|``, ``Delta / |Delta|`` and the log of the SI
            scale (:class:`rotorbeam.solvers.common.Solution`'s names).
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=complex))
        spin = np.asarray(spin, dtype=float)
        if spin.shape != omega.shape:
            spin = np.broadcast_to(spin, omega.shape)
        if supports is not None and self.kernel is None:
            raise RotorbeamError(
                "supports per point: only for isotropic rotors with the assembled solver, of "
                f"at most {KERNEL_FIELDS} fields without the compiled kernel (rotorbeam[fast])"
            )
        if omega.size and not (np.isfinite(omega).all() and np.isfinite(spin).all()):
            raise RotorbeamError("whirl frequencies and spin speeds must be finite numbers")
        if supports is None and self.kernel is not None and self.kernel.supports is None:
            # Tabulated supports: each table once per distinct spin of this call.
            supports = self.support_terms(spin)
        lay = self.layout
        kernel = self.kernel

        def chunk(part: slice) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            if kernel is None:
                solution = solve(
                    lay, omega[part], spin[part], solver=self.solver, coefficients=False
                )
                log_abs = solution.log_abs_delta
                phase, scale = solution.delta_phase, solution.log_delta_scale
                if log_abs is None or phase is None or scale is None:  # (a guard: never)
                    raise RotorbeamError(f"the {self.solver} solver gave no Delta")
                return log_abs, phase, scale
            terms = supports
            if terms is not None:
                # The arrays per point are cut to the chunk; those of one row broadcast.
                terms = SupportTerms(
                    **{
                        n: v if v.shape[0] == 1 else v[part]
                        for n, v in ((n, getattr(supports, n)) for n in _TERMS)
                    }
                )
            if self.backend == "compiled":
                return compiled.compiled_delta(kernel, omega[part], spin[part], terms)
            return numpy_delta(kernel, omega[part], spin[part], supports=terms)

        # The points split over the cores, in chunks small enough for the cache.
        # (The compiled loop solves a point in about 1 us a field, 4 for the doubled
        # state, whatever the batch: its chunks are cut by work, so that a root search's
        # calls of a few dozen points on a long rotor run on every core too.)
        if self.backend == "compiled":
            work = lay.n_fields * (1 if lay.isotropic else 4)
            max_chunk = max(1, COMPILED_CHUNK_WORK // work)
        else:
            max_chunk = CACHE_FIELD_POINTS // lay.n_fields
        parts = over_points(chunk, omega.size, max_chunk=max_chunk)
        if len(parts) == 1:
            log_abs, phase, log_scale = parts[0]
        else:
            log_abs, phase, log_scale = (np.concatenate(v) for v in zip(*parts, strict=True))
        return omega, np.array(spin), log_abs, phase, log_scale


def _interpolants(lay: Layout) -> tuple | None:
    """Each bearing's speed-table interpolant (None for a constant bearing and for a
    whirl-frequency table, which is evaluated per whirl frequency), or None for no table."""
    if not lay.tabulated:
        return None
    return tuple(
        table_interpolant(b) if b.speeds is not None and not b.rigid else None
        for _, _, b in lay.supports
    )


def prepare_delta(
    lay: Layout | Delta, solver: SolverName = "assembled", backend: Backend | None = None
) -> Delta:
    """The :class:`Delta` of a layout, built once for the many calls of an analysis.

    Parameters
    ----------
    lay : Layout or Delta
        The rotor's layout, or a ``Delta`` already prepared (returned as it is when its
        solver and back-end are the ones asked for, else rebuilt from its layout).
    solver : {"assembled", "chain"}
    backend : {"compiled", "numpy", "general"}, optional
        Default: :func:`backend_for` (the fastest that applies).

    Raises
    ------
    RotorbeamError
        A back-end that cannot evaluate this rotor (``"compiled"`` without numba,
        ``"numpy"`` for an anisotropic or long rotor, a fused one with the chain solver).
    """
    if isinstance(lay, Delta):
        if lay.solver == solver and (backend is None or backend == lay.backend):
            return lay
        lay = lay.layout
    chosen = backend_for(lay, solver) if backend is None else backend
    if chosen not in BACKENDS:
        raise RotorbeamError(f"backend {chosen!r}: must be one of {', '.join(BACKENDS)}")
    if chosen != "general" and solver != "assembled":
        raise RotorbeamError(f"backend {chosen!r} evaluates the assembled solver only")
    if chosen == "compiled" and not compiled.available():
        raise RotorbeamError("backend 'compiled' needs numba (pip install rotorbeam[fast])")
    if chosen == "numpy" and not (lay.isotropic and lay.n_fields <= KERNEL_FIELDS):
        raise RotorbeamError(
            f"backend 'numpy' solves isotropic rotors of at most {KERNEL_FIELDS} fields"
        )
    kernel = None if chosen == "general" else delta_kernel(lay)
    return Delta(
        layout=lay, solver=solver, backend=chosen, kernel=kernel, interpolants=_interpolants(lay)
    )
