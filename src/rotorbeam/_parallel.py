"""The frequency axis split over the cores.

Every frequency point is solved independently, so a large batch is cut into
contiguous chunks solved at once in threads: numpy's array operations and batched
LAPACK calls release the GIL, and each thread runs single-threaded BLAS (the caller
holds :func:`rotorbeam._threads.single_blas_thread`'s limit). The chunks have a fixed
size (:data:`MIN_CHUNK` points, fewer for long rotors), whatever the number of
threads, so the results do not depend on how many threads ran, nor on the order
in which they finish (tests/test_parallel.py checks it to the last bit).

The number of threads is the cores this process may use, or the environment
variable ``ROTORBEAM_THREADS`` (``1`` turns threading off). The threads are started
once per process and kept (starting them for every call cost more than the work of a
root search's small calls: 1.4 s of a 42-speed Campbell diagram's 7 s); a call made
from one of them runs its chunks in that thread (no pool waits on itself), and a
forked child process starts its own.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

from rotorbeam.errors import RotorbeamError

__all__ = ["CACHE_FIELD_POINTS", "MIN_CHUNK", "over_points", "thread_count"]

T = TypeVar("T")

#: Most (frequency point x field) pairs solved in one chunk: the solvers' arrays of
#: 4x4 complex blocks then stay within a few MB (in cache), and the cost per point
#: stays linear in the number of fields instead of growing once they spill to memory.
CACHE_FIELD_POINTS = 32768
#: Points in one chunk (a thread's unit of work): below this the work per array
#: operation is too small for threads to pay off.
MIN_CHUNK = 256


def thread_count() -> int:
    """Threads to use: ``ROTORBEAM_THREADS`` if set, else the cores available."""
    value = os.environ.get("ROTORBEAM_THREADS")
    if value is not None:
        try:
            count = int(value)
        except ValueError:
            count = 0
        if count < 1:
            raise RotorbeamError(
                f"ROTORBEAM_THREADS = {value!r}: must be a whole number of threads >= 1"
            )
        return count
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


_pools: dict[int, ThreadPoolExecutor] = {}
_pools_lock = threading.Lock()
_worker = threading.local()


def _forget_pools() -> None:
    """In a forked child: the parent's threads are not there, start afresh."""
    global _pools_lock
    _pools.clear()
    _pools_lock = threading.Lock()


os.register_at_fork(after_in_child=_forget_pools)


def _pool(workers: int) -> ThreadPoolExecutor:
    """The process's pool of ``workers`` threads (started on first use)."""
    with _pools_lock:
        pool = _pools.get(workers)
        if pool is None:
            pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="rotorbeam")
            _pools[workers] = pool
        return pool


def _in_worker(function: Callable[[slice], T], part: slice) -> T:
    _worker.active = True
    try:
        return function(part)
    finally:
        _worker.active = False


def over_points(
    function: Callable[[slice], T], n_points: int, *, max_chunk: int | None = None
) -> list[T]:
    """``function`` on contiguous chunks of ``range(n_points)``, in threads.

    Parameters
    ----------
    function : callable
        Maps a slice of the point axis to its result.
    n_points : int
        Size of the point axis.
    max_chunk : int, optional
        Most points in one chunk (to keep a long rotor's arrays in cache).

    Returns
    -------
    list
        The results of the chunks, in order (computed in this thread when there is
        one chunk or one thread is set).
    """
    # The chunks do not depend on the number of threads: numpy's vectorised loops
    # may round differently (by an ulp) for different batch sizes, so a split that
    # followed the thread count would make the results depend on it.
    size = MIN_CHUNK if max_chunk is None else max(1, min(MIN_CHUNK, max_chunk))
    bounds = list(range(0, n_points, size)) + [n_points]
    if n_points == 0:
        bounds = [0, 0]
    parts = [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    if len(parts) == 1:  # (most calls of a root search: no threads to ask for)
        return [function(parts[0])]
    workers = min(thread_count(), len(parts))
    if workers <= 1 or getattr(_worker, "active", False):
        return [function(part) for part in parts]
    pool = _pool(thread_count())
    return list(pool.map(_in_worker, [function] * len(parts), parts))
