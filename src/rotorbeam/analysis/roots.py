"""Batched root finding: brackets, complex Newton, root counting, peak search.

Every routine works on many roots at once: each iteration is one call of the
function on an array of points, so the cost is a few batched evaluations, not a
Python loop per root or per frequency point.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np

from rotorbeam.errors import RotorbeamError

__all__ = [
    "refine_brackets",
    "sign_change_brackets",
    "step_converged",
    "newton_log",
    "log_derivative",
    "winding_number",
    "zoom_maximum",
]

#: Relative tolerance of refined real roots: a few units in the last place.
REAL_TOLERANCE = 4e-16
#: Two successive regula falsi estimates this close (relative) end the refinement.
STEP_TOLERANCE = 1e-14


def sign_change_brackets(
    x: np.ndarray, f: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Intervals ``[x_i, x_{i+1}]`` of a sorted grid where ``f`` changes sign.

    An exact zero on the grid gives a degenerate bracket ``[x_i, x_i]``.

    Returns
    -------
    lower, upper : ndarray
        The brackets' ends, ascending.
    f_lower, f_upper : ndarray
        ``f`` there.
    """
    sign = np.sign(f)
    zero = np.flatnonzero(sign == 0)
    change = np.flatnonzero(sign[:-1] * sign[1:] < 0)
    low = np.concatenate([change, zero])
    high = np.concatenate([change + 1, zero])
    order = np.argsort(x[low])
    low, high = low[order], high[order]
    return x[low], x[high], f[low], f[high]


def refine_brackets(
    function: Callable[[np.ndarray, np.ndarray], np.ndarray],
    lower: np.ndarray,
    upper: np.ndarray,
    *,
    values: tuple[np.ndarray, np.ndarray] | None = None,
    max_iterations: int = 100,
) -> np.ndarray:
    """Roots of smooth real functions in sign-change brackets, all at once.

    Safeguarded inverse interpolation (as Brent's method, one evaluation a step):
    the next estimate is where the inverse quadratic through the last three points
    (the secant through the last two where that fails) is zero, or the bracket's
    middle wherever the estimate leaves the bracket or the bracket fails to halve
    while the estimates stay large; the bracket is kept around the root throughout,
    so that it always converges. Stops when an estimate moves the last one by at
    most :data:`STEP_TOLERANCE` (relative: the interpolation's error is then far
    smaller still, the convergence being superlinear, of order 1.8) or the bracket
    is a few ulps wide.

    Parameters
    ----------
    function : callable
        ``function(x, index)`` gives the real function values at points ``x`` for
        the brackets ``index`` (so that one call can serve several functions).
    lower, upper : ndarray
        Brackets with ``f(lower) f(upper) <= 0``.
    values : (ndarray, ndarray), optional
        ``f(lower)`` and ``f(upper)`` if already known.
    """
    a = np.array(lower, dtype=float)
    b = np.array(upper, dtype=float)
    if a.size == 0:
        return a
    everything = np.arange(a.size)
    if values is None:
        both = function(np.concatenate([a, b]), np.concatenate([everything, everything]))
        fa, fb = both[: a.size], both[a.size :]
    else:
        fa, fb = (np.array(v, dtype=float) for v in values)
    done = (fa == 0) | (fb == 0) | (a == b)
    root = np.where(fa == 0, a, np.where(fb == 0, b, 0.5 * (a + b)))
    # First estimate: the secant through the bracket's ends.
    c = _interpolated(a, fa, b, fb)
    c = np.where(np.isfinite(c) & (c > np.minimum(a, b)) & (c < np.maximum(a, b)), c, 0.5 * (a + b))
    # The two points evaluated before the estimate (at first the bracket's ends).
    p, fp, q, fq = b.copy(), fb.copy(), a.copy(), fa.copy()
    width = np.abs(b - a)
    for _ in range(max_iterations):
        active = np.flatnonzero(~done)
        if active.size == 0:
            break
        ca = c[active]
        fc = function(ca, active)
        # Keep the root bracketed.
        aa, bb, fa_, fb_ = a[active], b[active], fa[active], fb[active]
        left = np.sign(fc) == np.sign(fa_)
        aa, fa_ = np.where(left, ca, aa), np.where(left, fc, fa_)
        bb, fb_ = np.where(left, bb, ca), np.where(left, fb_, fc)
        pa, fpa, qa, fqa = p[active], fp[active], q[active], fq[active]
        estimate = _interpolated(ca, fc, pa, fpa, qa, fqa)
        secant = _interpolated(ca, fc, pa, fpa)
        estimate = np.where(np.isfinite(estimate), estimate, secant)
        inside = np.isfinite(estimate)
        inside &= (estimate >= np.minimum(aa, bb)) & (estimate <= np.maximum(aa, bb))
        # An estimate this close means the root is found (checked before any bisection).
        move = np.abs(estimate - ca)
        tiny = inside & (move <= STEP_TOLERANCE * np.abs(ca))
        halved = np.abs(bb - aa) <= 0.5 * width[active]
        use = inside & (halved | (move < 0.25 * np.abs(bb - aa)))
        step = np.where(use, estimate, 0.5 * (aa + bb))
        settled = (fc == 0) | tiny
        settled |= np.abs(bb - aa) <= REAL_TOLERANCE * np.maximum(np.abs(aa), np.abs(bb))
        a[active], b[active], fa[active], fb[active] = aa, bb, fa_, fb_
        q[active], fq[active], p[active], fp[active] = pa, fpa, ca, fc
        width[active] = np.abs(bb - aa)
        root[active] = np.where(fc == 0, ca, step)
        c[active] = step
        done[active[settled]] = True
    return root


def _interpolated(x0, f0, x1, f1, x2=None, f2=None):
    """Zero of the inverse interpolant of ``x(f)`` through two or three points, in
    Newton's form about ``(x0, f0)`` (inf or NaN where two values coincide)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        d01 = (x1 - x0) / (f1 - f0)
        estimate = x0 - f0 * d01
        if x2 is None:
            return estimate
        d12 = (x2 - x1) / (f2 - f1)
        return estimate + f0 * (f1 / (f2 - f0)) * (d12 - d01)


def step_converged(
    step: np.ndarray, previous: np.ndarray, scale: np.ndarray, tolerance: float
) -> np.ndarray:
    """Whether an iteration has converged, elementwise.

    Converged when any of these holds:

    * the step is below ``tolerance`` times ``scale``;
    * the steps contract (this one at most a tenth of the previous one) and the
      error left after this step, estimated from the contraction as
      ``step^2 / previous`` (the next step of a linearly or faster converging
      iteration), is below ``tolerance`` times ``scale``: the iteration that would
      only confirm it is saved;
    * the step is below 1e-9 times ``scale`` and has stopped shrinking (more than half
      the previous step: the rounding floor of the function has been reached).

    Parameters
    ----------
    step, previous : ndarray
        Sizes of this and the previous step (same unit as ``scale``; ``inf`` before
        the first).
    scale : ndarray
        Size of the unknown.
    tolerance : float
        Relative tolerance.
    """
    floor = (step <= 1e-9 * scale) & (step > 0.5 * previous)
    with np.errstate(invalid="ignore", over="ignore"):
        contracting = np.isfinite(previous) & (step <= 0.1 * previous)
        contracting &= step * (step / np.maximum(previous, 1e-300)) <= tolerance * scale
    return (step <= tolerance * scale) | contracting | floor


#: Newton's method takes the derivative from the secant through the last two points
#: once the last step was at most this (relative), else from a forward difference.
SECANT_STEP = 1e-3
#: A cut Newton step is confirmed when the next Newton step equals its remainder to
#: this fraction: the function is as the linear model says over the step.
TRUSTED = 0.1


def newton_log(
    log_function: Callable[[np.ndarray, np.ndarray], np.ndarray],
    start: np.ndarray,
    *,
    tolerance: float = 1e-13,
    max_iterations: int = 60,
    max_step: np.ndarray | float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Complex roots of an analytic function given through its logarithm, all at once.

    Newton's method with the derivative from a forward difference of ``f`` itself,
    made relative to ``f(z)``: ``f'(z) / f(z) = (e^(ln f(z+h) - ln f(z)) - 1) / h`` with
    ``h = 1e-7 |z|``. Unlike a difference of ``ln f`` it stays accurate when the root
    lies between ``z`` and ``z + h``; its error of order ``h`` only makes the
    convergence linear with a factor of about 1e-7 per step once close. Once the last
    step was a full one of at most :data:`SECANT_STEP` (relative), the derivative is the
    secant through the last two points instead, ``(1 - e^(ln f(z_last) - ln f(z))) /
    (z - z_last)``, in the same relative form: one evaluation a step instead of two,
    and superlinear convergence (order 1.6) from there. The step is
    limited to ``max_step`` to keep each start in its basin; where a cut step proves
    the local model right (the next Newton step is the remainder of the last one, to
    :data:`TRUSTED` of the step taken), that start's limit grows fourfold, so that a start
    far from its root does not crawl towards it in steps of ``max_step`` (a trust
    region). ``log_function(z, index)`` gives ``ln f`` at points ``z`` for the starts
    ``index`` (so that one call can serve several functions).

    Returns
    -------
    roots : ndarray of complex
    converged : ndarray of bool
    """
    z = np.array(start, dtype=complex)
    converged = np.zeros(z.shape, dtype=bool)
    if z.size == 0:
        return z, converged
    limit = np.broadcast_to(np.asarray(np.inf if max_step is None else max_step, float), z.shape)
    limit = limit.copy()
    previous = np.full(z.shape, np.inf)
    # The uncut Newton step of the last iteration where it was cut (NaN otherwise).
    remainder = np.full(z.shape, np.nan + 0j)
    # The last point and ln f there, for the secant, where the last step was a full one.
    last_z = np.full(z.shape, np.nan + 0j)
    last_log = np.full(z.shape, np.nan + 0j)
    for _ in range(max_iterations):
        active = np.flatnonzero(~converged)
        if active.size == 0:
            break
        za = z[active]
        scale = np.maximum(np.abs(za), 1e-300)
        # The derivative by a forward difference where there is no secant to take
        # (the first step, after a cut one, or a secant that is not finite).
        known = np.isfinite(last_z[active]) & np.isfinite(last_log[active])
        fresh = np.flatnonzero(~known | (za == last_z[active]))
        h = 1e-7 * scale[fresh]
        logs = log_function(
            np.concatenate([za, za[fresh] + h]), np.concatenate([active, active[fresh]])
        )
        m = za.size
        base, plus = logs[:m], logs[m:]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            # Secant: f'/f = (f(z) - f(z_last)) / (z - z_last) / f(z).
            ratio = -np.expm1(last_log[active] - base) / (za - last_z[active])
            ratio[fresh] = np.expm1(plus - base[fresh]) / h
            step = -1.0 / ratio
        # ln f = -inf: f is exactly 0 there (a zero pivot), the point is a root.
        exact = np.isneginf(base.real)
        bad = ~np.isfinite(step) & ~exact
        step = np.where(bad | exact, 0.0, step)
        # A cut step whose remainder the new Newton step confirms: the limit grows.
        expected = remainder[active]
        trusted = np.abs(step - expected) <= TRUSTED * np.abs(expected)  # (False if NaN)
        limit[active[trusted]] *= 4.0
        size = np.abs(step)
        cap = limit[active]
        shrink = np.minimum(1.0, cap / np.maximum(size, 1e-300))  # (cap may be inf)
        remainder[active] = np.where(shrink < 1.0, step * (1.0 - shrink), np.nan)
        step = step * shrink
        # The secant serves once the steps are small (it is the derivative between the
        # two points, off by about the step times f''/f'), not after a cut step.
        close = (shrink == 1.0) & (np.abs(step) <= SECANT_STEP * scale)
        last_z[active] = np.where(close, za, np.nan)
        last_log[active] = base
        z[active] = za + step
        done = (step_converged(np.abs(step), previous[active], scale, tolerance) & ~bad) | exact
        previous[active] = np.abs(step)
        converged[active[done]] = True
    return z, converged


#: Most phase turn (radians) accepted between two neighbouring samples of the contour.
MAX_TURN = np.pi / 4
#: Most ``|d ln f / dz| |dz|`` (radians) accepted at either end of a contour segment:
#: a zero of ``f`` between two samples (or near the segment) makes this about 2 or more,
#: whatever the phase difference of the two samples shows.
MAX_LOG_STEP = 1.0


def log_derivative(
    log_function: Callable[[np.ndarray], np.ndarray], z: np.ndarray, scale: float
) -> tuple[np.ndarray, np.ndarray]:
    """``ln f(z)`` and ``f'(z) / f(z)`` from one call of ``log_function``.

    The derivative is the forward difference of ``f`` relative to ``f(z)``,
    ``(e^(ln f(z+h) - ln f(z)) - 1) / h`` with ``h = 1e-8 scale`` (``scale``: the size
    of the region, so that points near 0 get a step of the same size): accurate to
    ``O(h |f''/f|)`` even when a zero lies between ``z`` and ``z + h``.
    """
    z = np.asarray(z, dtype=complex)
    h = 1e-8 * scale
    logs = log_function(np.concatenate([z, z + h]))
    base, plus = logs[: z.size], logs[z.size :]
    with np.errstate(over="ignore", invalid="ignore"):
        ratio = np.expm1(plus - base) / h
    return base, ratio


def winding_number(
    log_function: Callable[[np.ndarray], np.ndarray],
    corners: tuple[complex, complex],
    *,
    known: np.ndarray | None = None,
    points: int = 32,
    max_points: int = 200_000,
) -> tuple[int, bool]:
    """Number of zeros of an entire function inside a rectangle (argument principle).

    The phase of ``f`` is followed along the rectangle's boundary, counter-clockwise,
    with segments split until, across each, the phase turns by less than
    :data:`MAX_TURN` and ``|f'/f|`` times the segment's length is below
    :data:`MAX_LOG_STEP` at both ends. The second test is what makes the count safe
    without knowing where the zeros are: two zeros near a side and between two
    samples turn the phase by a whole ``2 pi`` there, which the phases of the two
    samples alone cannot show (they differ by about 0), but each zero adds about
    ``2 / |dz|`` to ``|f'/f|`` at both samples.

    With ``known`` points ``r_k`` (roots a search found), the phase followed is that
    of ``g = f / prod (z - r_k)`` (deflation), and each ``r_k`` inside adds exactly 1
    back. The count is the same whatever ``known`` holds: each ``z - r_k`` winds
    exactly once around the boundary if ``r_k`` is inside and not at all otherwise,
    so a point of ``known`` that is no zero of ``f`` adds a pole to ``g`` and takes
    nothing from the count; a zero of ``f`` that the search missed is a zero of ``g``
    and is resolved by the same two tests, which apply to ``g`` in full. What the
    division changes is only the sampling: near a lightly damped root the phase of
    ``f`` swings by ``pi`` over a few root distances from the boundary, that of ``g``
    does not, so the sides need far fewer samples there.

    Parameters
    ----------
    log_function : callable
        Maps an array of complex points to ``ln f`` there (imaginary part: the phase).
    corners : (complex, complex)
        Lower-left and upper-right corners.
    known : ndarray of complex, optional
        Points divided out of ``f`` (see above); none on the boundary.
    points : int
        Samples of the first pass along the boundary.
    max_points : int
        Most samples in all.

    Returns
    -------
    count : int
        The winding number of ``f`` along the boundary.
    resolved : bool
        Whether every segment was resolved before ``max_points`` were used.
    """
    low, high = corners
    back = 0
    if known is not None and np.size(known):
        known = np.asarray(known, dtype=complex).ravel()
        back = int(
            (
                (known.real > low.real)
                & (known.real < high.real)
                & (known.imag > low.imag)
                & (known.imag < high.imag)
            ).sum()
        )
        log_function = _deflated(log_function, known)
    path = np.array([low, complex(high.real, low.imag), high, complex(low.real, high.imag), low])
    sides = np.abs(np.diff(path))
    scale = float(sides.max())
    per_side = np.maximum(2, np.round(points * sides / sides.sum()).astype(int))
    nodes = np.concatenate(
        [np.linspace(path[i], path[i + 1], per_side[i], endpoint=False) for i in range(4)]
        + [path[-1:]]
    )
    logs, slope = log_derivative(log_function, nodes, scale)
    phase, steep = logs.imag, np.abs(slope)
    for _ in range(60):
        turn = np.angle(np.exp(1j * np.diff(phase)))
        reach = np.abs(np.diff(nodes)) * np.maximum(steep[:-1], steep[1:])
        excess = np.maximum(np.abs(turn) / MAX_TURN, reach / MAX_LOG_STEP)
        excess = np.where(np.isfinite(excess), excess, 2.0)
        coarse = np.flatnonzero(excess > 1.0)
        if coarse.size == 0:
            return int(np.rint(turn.sum() / (2 * np.pi))) + back, True
        # Split each coarse segment into as many pieces as its excess asks for (at
        # most 8 at once: the excess is only an estimate), so that few passes do.
        pieces = np.clip(np.ceil(excess[coarse]), 2, 8).astype(int)
        if nodes.size + int((pieces - 1).sum()) > max_points:
            break
        owner = np.repeat(coarse, pieces - 1)
        fraction = np.concatenate([np.arange(1, p) / p for p in pieces])
        inner = nodes[owner] + fraction * (nodes[owner + 1] - nodes[owner])
        new_logs, new_slope = log_derivative(log_function, inner, scale)
        nodes = np.insert(nodes, owner + 1, inner)
        phase = np.insert(phase, owner + 1, new_logs.imag)
        steep = np.insert(steep, owner + 1, np.abs(new_slope))
    turn = np.angle(np.exp(1j * np.diff(phase)))
    return int(np.rint(turn.sum() / (2 * np.pi))) + back, False


def _deflated(log_function, known: np.ndarray):
    """``ln g = ln f - sum ln (z - r_k)``: ``f`` with the points ``known`` divided out."""

    def log_g(z: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):  # (a sample on a known point: -inf, refined)
            return log_function(z) - np.log(z[:, None] - known[None, :]).sum(axis=1)

    return log_g


#: Curvature is read off a bracket only where ``g`` at both ends exceeds ``g`` at its
#: best point by this much (relative): well above rounding, so the differences are not
#: noise.
RESOLVED = 1e-10


def _curvature(a, x, b, ga, gx, gb, previous: np.ndarray) -> np.ndarray:
    """The curvature ``g[a, x, b]`` (second divided difference, ``>= 0`` in a bracket)
    where the bracket resolves it, else ``previous``.

    Resolved means balanced (``x`` at least a tenth of the width from either end: a
    slope over a tiny side amplifies rounding) and with end values above ``g(x)`` by
    :data:`RESOLVED` (relative). The curvature at a smooth maximum does not change as
    the bracket shrinks, so the last resolved value serves.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        c = ((gb - gx) / (b - x) + (ga - gx) / (x - a)) / (b - a)
        balanced = np.minimum(x - a, b - x) >= 0.1 * (b - a)
        above = RESOLVED * np.abs(gx)
        resolved = balanced & (ga - gx >= above) & (gb - gx >= above) & np.isfinite(c)
    return np.where(resolved, c, previous)


def _flat(a, x, b, c, gx, flatness: float) -> np.ndarray:
    """Whether ``-g`` is flat to ``flatness`` (relative) over each bracket ``a < x < b``.

    For a parabola of curvature ``c`` whose minimum lies in the bracket, that minimum
    is at most ``max(x - a, b - x)`` from ``x``, so ``g(x)`` exceeds it by at most
    ``c max(x - a, b - x)^2``.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        bound = c * np.maximum(x - a, b - x) ** 2
    return np.isfinite(bound) & (bound <= flatness * np.abs(gx))


def _brent_update(state: tuple, u: np.ndarray, gu: np.ndarray, where: np.ndarray) -> tuple:
    """Brent's bookkeeping after ``g(u)``, where ``where``: the bracket ``[a, b]`` (with
    ``g`` there), the best point ``x``, the second best ``w``, the previous ``w``, ``v``."""
    a, b, x, w, v, ga, gb, gx, gw, gv = state
    improved = where & (gu <= gx)
    worse = where & ~(gu <= gx)
    to_a = (improved & (u >= x), worse & (u < x))
    to_b = (improved & (u < x), worse & (u >= x))
    a, ga = (
        np.where(to_a[0], x, np.where(to_a[1], u, a)),
        np.where(to_a[0], gx, np.where(to_a[1], gu, ga)),
    )
    b, gb = (
        np.where(to_b[0], x, np.where(to_b[1], u, b)),
        np.where(to_b[0], gx, np.where(to_b[1], gu, gb)),
    )
    second = worse & ((gu <= gw) | (w == x))
    third = worse & ~second & ((gu <= gv) | (v == x) | (v == w))
    v = np.where(improved | second, w, np.where(third, u, v))
    gv = np.where(improved | second, gw, np.where(third, gu, gv))
    w, gw = (
        np.where(improved, x, np.where(second, u, w)),
        np.where(improved, gx, np.where(second, gu, gw)),
    )
    x, gx = np.where(improved, u, x), np.where(improved, gu, gx)
    return a, b, x, w, v, ga, gb, gx, gw, gv


#: Golden-section fraction of Brent's method, (3 - sqrt 5) / 2.
GOLDEN = 0.5 * (3.0 - 5.0**0.5)


def zoom_maximum(
    function: Callable[[np.ndarray], np.ndarray],
    lower: np.ndarray,
    upper: np.ndarray,
    *,
    points: int = 41,
    tolerance: float = 1e-12,
    method: Literal["grid", "brent"] = "grid",
    flatness: float | None = None,
    max_iterations: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Maximum of a real function in each of several windows, all at once.

    Each window is first sampled on ``points`` points; a best sample on the edge of
    the window is reported as not interior. Then, by ``method``:

    * ``"grid"`` (any continuous function, kinks included): the window is shrunk to
      two samples either side of its best sample and sampled again on ``points``
      points, until it is ``tolerance`` (relative) wide: a factor of about
      ``(points - 1) / 4`` a call (10 for 41 points).
    * ``"brent"`` (a smooth function): the best sample and its neighbours bracket a
      maximum, refined by Brent's method (R. P. Brent, *Algorithms for Minimization
      without Derivatives*, 1973, ch. 5) in every window at once: a parabola through
      the three best points so far where its vertex falls well inside the bracket and
      the steps shrink, a golden-section step otherwise, so that it converges
      superlinearly on a smooth maximum and never more slowly than golden section.
      Each iteration is one call of ``function`` with two points per window: Brent's
      point ``u`` and a point for the bracket's far end (after a parabolic step the
      mirror of the best point ``x`` about ``u``, which lands beyond the maximum when
      the parabola is right; after a golden-section step the mirror about ``x`` of
      the bracket's end nearer to it), so that the bracket shrinks from both ends
      (Brent's method alone converges to the maximum from one side and shrinks the
      bracket's other side only by golden-section steps). It
      stops where the bracket is ``tolerance`` (relative) wide about its best point,
      or, with ``flatness``, where the function is flat to ``flatness`` (relative)
      over the bracket (:func:`_flat`, with the curvature of the last bracket that
      resolved it, :func:`_curvature`): the value at the best point is then within
      ``flatness`` of the maximum's, for a function that is a parabola over the
      bracket (any smooth one, once the bracket is small). A window whose best sample
      is on its edge is not refined (its ``x`` is that edge).

    Parameters
    ----------
    function : callable
        Maps an array of points, window after window (the same number of points for
        each window, in the windows' order), to the function's values there.
    lower, upper : ndarray
        The windows.
    points : int
        Samples of each window in the first pass (and of each pass of ``"grid"``).
    tolerance : float
        Relative tolerance on where the maximum is.
    method : {"grid", "brent"}
    flatness : float, optional
        ``"brent"`` only: relative tolerance on the maximum's value (see above).
    max_iterations : int, optional
        Most passes (``"grid"``, default 40) or iterations after the first pass
        (``"brent"``, default 100).

    Returns
    -------
    x : ndarray
        Where each maximum is.
    interior : ndarray of bool
        False where the best sample of the first pass was on the window's edge (no
        peak inside).
    """
    if method not in ("grid", "brent"):
        raise RotorbeamError(f"method = {method!r}: must be 'grid' or 'brent'")
    if flatness is not None and method != "brent":
        raise RotorbeamError(f"flatness = {flatness!r}: only with method = 'brent'")
    if method == "grid":
        return _grid_maximum(
            function,
            lower,
            upper,
            points,
            tolerance,
            40 if max_iterations is None else max_iterations,
        )
    return _brent_maximum(
        function,
        lower,
        upper,
        points,
        tolerance,
        flatness,
        100 if max_iterations is None else max_iterations,
    )


def _grid_maximum(function, lower, upper, points, tolerance, max_iterations):
    """:func:`zoom_maximum` by shrinking grids."""
    a = np.array(lower, dtype=float)
    b = np.array(upper, dtype=float)
    if a.size == 0:
        return a, np.zeros(0, dtype=bool)
    t = np.linspace(0.0, 1.0, points)
    interior = np.ones(a.shape, dtype=bool)
    best = 0.5 * (a + b)
    for iteration in range(max_iterations):
        grid = a[:, None] + (b - a)[:, None] * t[None, :]
        values = function(grid.ravel()).reshape(grid.shape)
        k = np.argmax(values, axis=1)
        best = grid[np.arange(a.size), k]
        if iteration == 0:
            interior = (k > 0) & (k < points - 1)
        step = (b - a) / (points - 1)
        a = np.maximum(a, best - 2 * step)
        b = np.minimum(b, best + 2 * step)
        if np.all(b - a <= tolerance * np.abs(best)):
            break
    return best, interior


def _brent_maximum(function, lower, upper, points, tolerance, flatness, max_iterations):
    """:func:`zoom_maximum` by Brent's method with a second, mirrored point a call."""
    lo = np.array(lower, dtype=float)
    hi = np.array(upper, dtype=float)
    n = lo.size
    if n == 0:
        return lo, np.zeros(0, dtype=bool)
    t = np.linspace(0.0, 1.0, max(int(points), 3))
    grid = lo[:, None] + (hi - lo)[:, None] * t[None, :]
    values = np.asarray(function(grid.ravel()), dtype=float).reshape(grid.shape)
    rows = np.arange(n)
    k = np.argmax(values, axis=1)
    last = t.size - 1
    interior = (k > 0) & (k < last)
    left, right = np.maximum(k - 1, 0), np.minimum(k + 1, last)
    # Brent's method minimises g = -f on [a, b]: x is the best point so far, w the
    # second best, v the previous w; d the last step, e the one before.
    a, b = grid[rows, left], grid[rows, right]
    x, gx = grid[rows, k], -values[rows, k]
    g_left, g_right = -values[rows, left], -values[rows, right]
    ga, gb = g_left, g_right
    curvature = _curvature(a, x, b, ga, gx, gb, np.full(n, np.inf))
    better = g_left <= g_right
    w = np.where(better, a, b)
    gw = np.where(better, g_left, g_right)
    v = np.where(better, b, a)
    gv = np.where(better, g_right, g_left)
    # The first step may be a parabola through the three samples.
    e = b - a
    d = np.zeros(n)
    floor = 4 * np.finfo(float).eps * np.maximum(np.abs(hi - lo), np.finfo(float).tiny)
    active = interior.copy()
    for _ in range(max_iterations):
        middle = 0.5 * (a + b)
        tol1 = tolerance * np.abs(x) + floor
        tol2 = 2.0 * tol1
        active &= np.abs(x - middle) > tol2 - 0.5 * (b - a)
        if flatness is not None:
            curvature = _curvature(a, x, b, ga, gx, gb, curvature)
            active &= ~_flat(a, x, b, curvature, gx, flatness)
        if not active.any():
            break
        # The parabola through (v, gv), (w, gw), (x, gx): its vertex is x + p / q.
        r = (x - w) * (gx - gv)
        q = (x - v) * (gx - gw)
        p = (x - v) * q - (x - w) * r
        q = 2.0 * (q - r)
        p = np.where(q > 0, -p, p)
        q = np.abs(q)
        before = e
        parabolic = np.abs(e) > tol1
        parabolic &= np.abs(p) < np.abs(0.5 * q * before)
        parabolic &= (p > q * (a - x)) & (p < q * (b - x))
        golden_e = np.where(x >= middle, a - x, b - x)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(parabolic, p / np.where(q == 0, 1.0, q), GOLDEN * golden_e)
        u = x + step
        # Never evaluate within tol1 of the bracket's ends or of x.
        near_end = parabolic & ((u - a < tol2) | (b - u < tol2))
        step = np.where(near_end, np.copysign(tol1, middle - x), step)
        e = np.where(parabolic, d, golden_e)
        d = step
        u = x + np.where(np.abs(d) >= tol1, d, np.copysign(tol1, d))
        u = np.where(active, u, x)
        # A second point, for the bracket's far end (Brent's method alone converges
        # to the maximum from one side and shrinks the bracket's other side only by
        # golden-section steps): after a parabolic step the mirror of x about u, which
        # lands beyond the maximum where the parabola is right; after a golden step,
        # where x sits close to one end, the mirror of that end about x. It costs a
        # point, not a call.
        near = np.where(b - x < x - a, b, a)
        mirror = np.where(parabolic, 2.0 * u - x, 2.0 * x - near)
        mirrored = active & (mirror - a > tol2) & (b - mirror > tol2)
        mirrored &= np.abs(mirror - u) > tol1
        mirror = np.where(mirrored, mirror, u)
        both = function(np.stack([u, mirror], axis=1).ravel())
        both = -np.asarray(both, dtype=float).reshape(n, 2)
        gu, gm = both[:, 0], both[:, 1]
        state = (a, b, x, w, v, ga, gb, gx, gw, gv)
        state = _brent_update(state, u, gu, active)
        # (Only inside the bracket that u left: beyond it the maximum is not.)
        inside = mirrored & (mirror > state[0]) & (mirror < state[1]) & (mirror != state[2])
        state = _brent_update(state, mirror, gm, inside)
        a, b, x, w, v, ga, gb, gx, gw, gv = state
    return x, interior


def brentq(*args, **kwargs):
    """:func:`scipy.optimize.brentq`, imported when first called (scipy.optimize costs
    about 0.3 s to import, which ``import rotorbeam`` should not pay)."""
    from scipy.optimize import brentq as scipy_brentq

    return scipy_brentq(*args, **kwargs)
