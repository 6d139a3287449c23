"""Solvers of the exact rotor equations: the paper's chain and the stable assembly.

Both take the same inputs and give a :class:`Solution`: the coefficient vector of
every field's exact solution, and the characteristic determinant ``Delta``. See
:func:`solve`.
"""

from rotorbeam.solvers.common import SOLVERS, Solution, SolverName, solve

__all__ = ["SOLVERS", "Solution", "SolverName", "solve"]
