"""One BLAS thread inside rotorbeam's analyses, and their warnings once each.

The dense linear algebra here is small (4x4 blocks batched over frequency, and
finite-element eigen-solves of a few hundred unknowns). BLAS threads cannot speed
that up, and when the cores are busy with other work OpenBLAS's spinning threads
can slow an eigen-solve of 200 unknowns from 2 ms to a second. Each public analysis
therefore runs with BLAS limited to one thread (restored on return), through
threadpoolctl's controller, found once per process.

The same wrapper gives each public call's warnings once: the warnings raised inside
the outermost analysis call (its inner analyses and solver steps included) are
collected and shown after it, one per message (a warning that carries a ``merge_key``,
as the bearing-table range warning does, merged with the others of its key), at the
caller's line: the first frame outside the rotorbeam package (the user's script, or
the consumer that called the analysis). A call from a worker thread passes its
warnings through unchanged (``warnings.catch_warnings`` is process-wide).
"""

from __future__ import annotations

import functools
import os
import sys
import threading
import warnings
from collections.abc import Callable
from types import FrameType
from typing import ParamSpec, TypeVar

__all__ = ["once_each", "single_blas_thread"]

P = ParamSpec("P")
R = TypeVar("R")
_controller = None
_inside = threading.local()  # set while this thread runs a limited function


#: The package's folder: frames inside it are not "the caller's line".
_PACKAGE = os.path.dirname(os.path.abspath(__file__)) + os.sep


def _caller_level() -> int:
    """The ``stacklevel``, for a ``warnings.warn`` in :func:`_warn_once`, of the first
    frame outside the package (3, the wrapper's caller, if every frame is inside it)."""
    frame: FrameType | None = sys._getframe(2)  # 0: here, 1: _warn_once, 2: the wrapper
    level = 2
    while frame is not None and frame.f_code.co_filename.startswith(_PACKAGE):
        frame = frame.f_back
        level += 1
    return level if frame is not None else 3


def once_each(caught: list[warnings.WarningMessage]) -> list[warnings.WarningMessage]:
    """The warnings of one call, one per message; those with a ``merge_key`` merged
    (``type(message).merged(messages)``) into the first of their key's place."""
    groups: dict[object, list[warnings.WarningMessage]] = {}
    for item in caught:
        key = getattr(item.message, "merge_key", None)
        key = (item.category, str(item.message)) if key is None else (item.category, key)
        groups.setdefault(key, []).append(item)
    out = []
    for items in groups.values():
        first = items[0]
        merged = getattr(type(first.message), "merged", None)
        if merged is not None and len(items) > 1:
            first.message = merged([i.message for i in items])
        out.append(first)
    return out


def _warn_once(function: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
    """``function(...)`` with its warnings collected, then shown once each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = function(*args, **kwargs)
    level = _caller_level()
    for item in once_each(caught):
        warnings.warn(item.message, item.category, stacklevel=level)
    return result


def single_blas_thread(function: Callable[P, R]) -> Callable[P, R]:
    """Run ``function`` with BLAS limited to one thread, its warnings once each at
    the caller's line (module docstring)."""

    @functools.wraps(function)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        global _controller
        if getattr(_inside, "active", False):
            return function(*args, **kwargs)  # an outer call holds the limit already
        if _controller is None:
            # Load scipy's own BLAS first, so that the controller finds and limits it too.
            import scipy.linalg  # noqa: F401
            from threadpoolctl import ThreadpoolController

            _controller = ThreadpoolController()
        with _controller.limit(limits=1, user_api="blas"):
            _inside.active = True
            try:
                if threading.current_thread() is threading.main_thread():
                    return _warn_once(function, *args, **kwargs)
                return function(*args, **kwargs)
            finally:
                _inside.active = False

    return wrapper
