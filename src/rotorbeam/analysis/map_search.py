"""The critical speed map's search: every stiffness at once on one rotor's matrices.

:func:`rotorbeam.analysis.ucs.critical_speed_map` needs the forward undamped critical
speeds of the rotor with every bearing replaced by an isotropic support ``k``, for
many ``k``. Searched one stiffness at a time (:func:`~rotorbeam.analysis.critical.critical_speeds`)
each ``k`` rebuilds its layout and finite-element models and calls ``Delta`` a few times
with a few dozen points. Only the support terms depend on ``k``, so here

* one finite-element model serves every ``k``: its shaft and disk matrices do not
  depend on the supports, and ``K(k) = K_shaft + k B`` with ``B`` the bearings'
  incidence on the supported displacements. Its elements are sized for the highest
  stiffness, whose critical speeds are the highest: the positive eigenvalues
  ``nu = 1 / Omega^2`` of the symmetric-definite pencil ``(M - Gp, K(k))`` are
  Rayleigh quotients ``v^T (M - Gp) v / v^T K(k) v``, which cannot grow as ``K(k)``
  grows, so every forward critical speed rises with ``k``, and a model fine enough
  at the highest ``k`` is fine enough at every ``k``;
* the exact ``Delta`` of every stiffness is evaluated in one call, the stiffness
  varying along the point axis (:func:`rotorbeam.solvers.delta.kernel_delta` with
  support terms per point), and the sign-change search, its dips, its refinement and
  its densification until the count closes run on all stiffnesses' lines together
  (:func:`rotorbeam.analysis.search.roots_until_counted`, the same search as
  :func:`~rotorbeam.analysis.critical.critical_speeds`, seeded the same way).

**Completeness** is certified as in :func:`~rotorbeam.analysis.critical.critical_speeds`,
stiffness by stiffness: the roots found below the end of each stiffness' interval
(chosen in a gap of its finite-element spectrum) are as many as the finite-element
eigenvalues there. A stiffness whose count does not close, or where the finite-element
model finds fewer than ``count`` critical speeds, is searched again on its own by
:func:`~rotorbeam.analysis.critical.critical_speeds`, which says what it found.
"""

from __future__ import annotations

import warnings

import numpy as np

from rotorbeam._threads import single_blas_thread
from rotorbeam.analysis.characteristic import characteristic, prepared
from rotorbeam.analysis.critical import MAX_SEED_ELEMENTS, seed_element_length
from rotorbeam.analysis.search import gap_top, roots_until_counted, seed_grid
from rotorbeam.errors import RotorbeamWarning
from rotorbeam.fem import fe_model, synchronous_critical_speeds
from rotorbeam.fem.eigen import NU_TOLERANCE
from rotorbeam.layout import layout
from rotorbeam.model import Rotor
from rotorbeam.supports import SupportTerms

__all__ = ["forward_map"]

#: The end of each stiffness' interval: this factor above its ``count``-th critical
#: speed (then moved into a gap of the finite-element spectrum), as critical_speeds.
TOP_FACTOR = 1.3
#: The seeding model's elements are sized for this factor above the highest ``top``.
REACH_FACTOR = 1.5


def _rough_reach(on_stiffness, rotor: Rotor, stiffness: np.ndarray, count: int):
    """How high the search must reach (rad/s), from a rough finite-element model at
    the highest stiffness, and the longest seeding element there (m, capped?).

    None if that model finds fewer than ``count`` forward critical speeds.
    """
    top_lay = layout(on_stiffness(rotor, float(stiffness[-1])))
    rough = fe_model(
        top_lay,
        elements_per_field=4 if len(rotor.segments) < 30 else 1,
        max_element_length=rotor.length / 60,
    )
    highest = synchronous_critical_speeds(rough, direction="forward", count=count)
    if highest.size < count:
        return None
    reach = REACH_FACTOR * TOP_FACTOR * highest[count - 1]
    longest, capped = seed_element_length(top_lay, rotor.length, reach)
    return reach, longest, capped


def _stiffness_seeds(model, unit: np.ndarray, stiffness: np.ndarray, count: int):
    """The seeding model's forward critical speeds at every stiffness, and the top of
    each search (NaN where the model finds fewer than ``count``).

    ``K(k) = K_shaft + k B`` (``B`` on the supported ``W``), ``M_eff = M - Gp``
    (forward whirl).
    """
    import scipy.linalg  # (imported on use: it is half of importing rotorbeam)

    incidence = unit[model.support_station]
    m_eff = model.M - model.Gp
    diagonal = model.support_dof
    tops = np.empty(stiffness.size)
    seeds = []
    for i, k in enumerate(stiffness):
        K = model.K.copy()
        K[diagonal, diagonal] += k * incidence
        nu = scipy.linalg.eigh(m_eff, K, eigvals_only=True)
        keep = nu > NU_TOLERANCE * np.max(np.abs(nu))
        found = np.sort(1.0 / np.sqrt(nu[keep]))
        if found.size < count:
            tops[i] = np.nan
            seeds.append(found)
            continue
        top = gap_top(found, TOP_FACTOR * found[count - 1], count)
        tops[i] = top
        seeds.append(found[found <= top])
    return tops, seeds


def _on_stiffness_delta(target, unit: np.ndarray, n_stations: int):
    """``f(speeds, k)``: the synchronous ``Re Delta`` of the rotor on supports ``k`` N/m."""
    zero = np.zeros((1, n_stations), dtype=complex)

    def f(speeds: np.ndarray, k: np.ndarray) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        terms = SupportTerms(
            kd=(np.asarray(k)[:, None] * unit).astype(complex),
            kc=zero,
            cd=zero,
            cc=zero,
            md=zero,
            mc=zero,
        )
        return characteristic(target, speeds, speeds, supports=terms).value.real

    return f


@single_blas_thread
def forward_map(
    on_stiffness, rotor: Rotor, stiffness: np.ndarray, count: int
) -> tuple[np.ndarray, np.ndarray] | None:
    """Forward undamped critical speeds at every stiffness, searched together.

    Parameters
    ----------
    on_stiffness : callable
        ``on_stiffness(rotor, k)``: the rotor on isotropic undamped supports ``k``.
    rotor : Rotor
    stiffness : ndarray, shape (K,)
        Finite, distinct support stiffnesses, N/m, ascending.
    count : int
        How many forward critical speeds at each stiffness.

    Returns
    -------
    (forward, certified) or None
        ``forward`` (K, count), rad/s, ascending (NaN where fewer); ``certified`` (K,)
        whether the count closed at that stiffness (the others must be searched on
        their own). None where this search does not apply (the fused kernel does not
        solve the rotor, or the finite-element model finds fewer than ``count``
        critical speeds at the highest stiffness): search stiffness by stiffness.
    """
    # The rotor at the lowest stiffness (its finite-element model must be held: as the
    # stiffness-by-stiffness search would check it there); the others differ in kd only.
    lowest = float(stiffness[0])
    lay = layout(on_stiffness(rotor, lowest))
    target = prepared(lay)
    if not target.fused:
        return None
    rough = _rough_reach(on_stiffness, rotor, stiffness, count)
    if rough is None:
        return None
    reach, longest, capped = rough
    if capped:
        warnings.warn(
            f"critical speeds: the finite-element check is limited to {MAX_SEED_ELEMENTS} "
            f"elements, too coarse for roots up to {reach:.6g} rad/s: the highest critical "
            "speeds found are less certain (ask for fewer)",
            RotorbeamWarning,
            stacklevel=2,
        )
    # The seeding model of critical_speeds (elements of at most 1 / wavenumber at the
    # reach), at the highest stiffness' reach: as fine as every stiffness needs.
    model = fe_model(lay, elements_per_field=2, max_element_length=longest)
    unit = lay.support_terms(np.zeros(1)).kd.real[0] / lowest  # bearings per station
    tops, seeds = _stiffness_seeds(model, unit, stiffness, count)
    names = [int(i) for i in np.flatnonzero(np.isfinite(tops))]
    forward = np.full((stiffness.size, count), np.nan)
    certified = np.zeros(stiffness.size, dtype=bool)
    if not names:
        return forward, certified
    lines = {i: float(stiffness[i]) for i in names}
    f = _on_stiffness_delta(target, unit, lay.n_stations)
    grids = {i: seed_grid(tops[i], seeds[i]) for i in names}
    roots = roots_until_counted(
        f, grids, lines, {i: seeds[i] for i in names}, {i: tops[i] for i in names}
    )
    for i in names:
        if roots[i].size == seeds[i].size:
            certified[i] = True
            found = roots[i][:count]
            forward[i, : found.size] = found
    return forward, certified
