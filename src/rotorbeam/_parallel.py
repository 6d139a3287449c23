"""The frequency axis split over the cores.

Every frequency point is solved independently, so a large batch is cut into
contiguous chunks solved at once in threads: numpy's array operations and batched
LAPACK calls release the GIL, and each thread runs single-threaded BLAS (the caller
holds :func:`rotorbeam._threads.single_blas_thread`'s limit). The chunks are the
same computation as one batch, point by point, so the results do not depend on how
many threads ran (tests/test_parallel.py checks it to the last bit).

The number of threads is the cores this process may use, or the environment
variable ``ROTORBEAM_THREADS`` (``1`` turns threading off).
"""

from __future__ import annotations

import os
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
#: Fewest points a thread gets: below this the work per array operation is too
#: small for threads to pay off.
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
        The results of the chunks, in order (one chunk, in this thread, when the
        batch is small and no ``max_chunk`` cuts it, or one thread is set).
    """
    threads = thread_count()
    chunks = max(1, min(threads, n_points // MIN_CHUNK))
    if max_chunk is not None:
        chunks = max(chunks, -(-n_points // max(1, max_chunk)))
    chunks = min(chunks, max(1, n_points))
    bounds = [round(k * n_points / chunks) for k in range(chunks + 1)]
    parts = [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    workers = min(threads, chunks)
    if workers <= 1:
        return [function(part) for part in parts]
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="rotorbeam") as pool:
        return list(pool.map(function, parts))
