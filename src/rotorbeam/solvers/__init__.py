"""Solvers of the exact rotor equations: the paper's chain and the stable assembly.

Both take the same inputs and give a :class:`Solution`: the coefficient vector of
every field's exact solution, and the characteristic determinant ``Delta``. The
dispatch is one-way: :func:`solve` here picks a solver module; the solvers share
:mod:`rotorbeam.solvers.common` (the :class:`Solution` and helpers), which imports
neither.
"""

from __future__ import annotations

import numpy as np

from rotorbeam.errors import RotorbeamError
from rotorbeam.layout import Layout
from rotorbeam.solvers import assembled, chain
from rotorbeam.solvers.common import SOLVERS, Solution, SolverName

__all__ = ["SOLVERS", "Solution", "SolverName", "solve"]


def solve(
    layout: Layout,
    omega: np.ndarray,
    spin: np.ndarray,
    force: np.ndarray | None = None,
    *,
    solver: SolverName = "assembled",
    coefficients: bool = True,
    determinant: bool = True,
    null: bool | str = False,
    doubled: bool | None = None,
) -> Solution:
    """Solve the rotor equations at a batch of frequency points.

    Parameters
    ----------
    layout : Layout
        Stations and fields.
    omega : array_like, shape (N,)
        Signed whirl frequency, rad/s; may be complex.
    spin : array_like, shape (N,)
        Spin speed, rad/s.
    force : array_like of complex, shape (N, n + 1), optional
        Force at each station, N (the unbalance force ``m e Omega^2 exp(j phase)``).
    solver : {"assembled", "chain"}
        The stable block-banded assembly (default) or the paper's chain of
        coefficient transfer matrices.
    coefficients : bool
        Also return the coefficient vectors (else only ``Delta``).
    determinant : bool
        Also compute ``Delta`` (else ``log_abs_delta``, ``delta_phase`` and
        ``log_delta_scale`` are None: a forced response does not need them).
    null : bool or {"svd", "natanson"}
        Return a null vector of the homogeneous system instead of the forced
        solution (for mode shapes at a root of ``Delta``): the smallest singular
        vector of the final 4x4 system (``True`` or ``"svd"``), or, with the chain
        solver, the paper's algebraic complements of the first row of ``P``
        (``"natanson"``, eq. 51).
    doubled : bool or None
        Carry the doubled state (8 unknowns per field, docs/theory.md section 8):
        ``None`` (default) when some support is anisotropic, i.e. has a conjugate
        part ``K_c != 0``; ``True`` forces it on an isotropic rotor too (its answer
        is then the 4-unknown one, a check of the doubled path).

    Returns
    -------
    Solution
    """
    if solver == "assembled":
        run = assembled.solve
    elif solver == "chain":
        run = chain.solve
    else:
        allowed = ", ".join(repr(s) for s in SOLVERS)
        raise RotorbeamError(f"solver = {solver!r}: must be one of {allowed}")
    omega = np.atleast_1d(np.asarray(omega, dtype=complex))
    spin = np.broadcast_to(np.asarray(spin, dtype=float), omega.shape)
    if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(spin))):
        raise RotorbeamError("whirl frequencies and spin speeds must be finite numbers")
    return run(
        layout,
        omega,
        spin,
        force,
        coefficients=coefficients,
        determinant=determinant,
        null=null,
        doubled=doubled,
    )
