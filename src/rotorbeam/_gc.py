"""Fewer garbage collections where a job makes and drops many small objects.

Drawing a figure makes and drops hundreds of thousands of small objects (artists,
transforms, paths), and so do the report's analyses: with Python's default threshold
(a collection of the youngest generation every 700 allocations) the collector took a
tenth of the report's time. The report's drawing processes
(:mod:`rotorbeam.report._worker`) and ``rotorbeam report`` itself collect every
:data:`YOUNG` allocations instead, with what was imported before moved out of the
collector's reach (:func:`gc.freeze`); garbage cycles are still collected.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

__all__ = ["YOUNG", "few_collections"]

#: Allocations between collections of the youngest generation (Python's default: 700);
#: the older generations every 10 of the younger's.
YOUNG = 20_000


def set_few_collections() -> None:
    """Freeze what exists now and collect every :data:`YOUNG` allocations, for good."""
    gc.freeze()
    gc.set_threshold(YOUNG, 10, 10)


@contextlib.contextmanager
def few_collections() -> Iterator[None]:
    """:func:`set_few_collections` inside the block; the thresholds restored and the
    frozen objects released after."""
    threshold = gc.get_threshold()
    set_few_collections()
    try:
        yield
    finally:
        gc.set_threshold(*threshold)
        gc.unfreeze()
