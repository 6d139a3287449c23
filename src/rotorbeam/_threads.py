"""One BLAS thread inside rotorbeam's analyses.

The dense linear algebra here is small (4x4 blocks batched over frequency, and
finite-element eigen-solves of a few hundred unknowns). BLAS threads cannot speed
that up, and when the cores are busy with other work OpenBLAS's spinning threads
can slow an eigen-solve of 200 unknowns from 2 ms to a second. Each public analysis
therefore runs with BLAS limited to one thread (restored on return), through
threadpoolctl's controller, found once per process.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from typing import ParamSpec, TypeVar

__all__ = ["single_blas_thread"]

P = ParamSpec("P")
R = TypeVar("R")
_controller = None
_inside = threading.local()  # set while this thread runs a limited function


def single_blas_thread(function: Callable[P, R]) -> Callable[P, R]:
    """Run ``function`` with BLAS limited to one thread."""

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
                return function(*args, **kwargs)
            finally:
                _inside.active = False

    return wrapper
