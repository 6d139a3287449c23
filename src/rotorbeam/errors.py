"""The one error type of rotorbeam, and the warning it gives for numerical trouble."""

from __future__ import annotations

import json
import math
import re
import reprlib
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = [
    "RotorbeamError",
    "RotorbeamWarning",
    "field_error",
    "field_path",
    "plain",
    "positive",
    "toml_key",
]

_UNSET = object()

#: Values in messages: short, and safe for deeply nested or huge ones.
_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxdict = 3, 6, 4
_REPR.maxstring = _REPR.maxother = 60


class RotorbeamError(ValueError):
    """Bad input or an analysis that cannot give a trustworthy answer.

    When the error is about one field of the model, ``path`` names it the way the
    model file does (``segments[3].diameter``), ``value`` is what was given and
    ``allowed`` says what is accepted.
    """

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        value: object = _UNSET,
        allowed: str | None = None,
    ) -> None:
        super().__init__(message)
        self.path = path
        self.value = value
        self.allowed = allowed

    def with_prefix(self, prefix: str) -> RotorbeamError:
        """The same error with ``prefix`` put in front of its field path."""
        if self.path is None:
            return RotorbeamError(f"{prefix}: {self}")
        path = f"{prefix}.{self.path}" if not self.path.startswith("[") else prefix + self.path
        return field_error(path, self.allowed or "", value=self.value)


class RotorbeamWarning(UserWarning):
    """Numerical trouble that did not stop the analysis: read the message."""


def plain(value: object) -> object:
    """``value`` with numpy scalars and arrays made plain Python numbers and lists.

    Messages show values with ``repr``; a numpy scalar's is ``np.float64(5.0)``, so
    every value shown to a person goes through this first.
    """
    if type(value).__module__ == "numpy":
        tolist = getattr(value, "tolist", None)
        if tolist is not None:
            return tolist()
    if isinstance(value, tuple | list):
        return type(value)(plain(v) for v in value)
    return value


def _show(value: object) -> str:
    if value is _UNSET:
        return ""
    value = plain(value)
    if isinstance(value, int) and not -(10**20) < value < 10**20:
        return f" = an integer of {len(str(abs(value)))} digits"
    return f" = {_REPR.repr(value)}"


def field_error(path: str, allowed: str, *, value: object = _UNSET) -> RotorbeamError:
    """Build the error for one field: ``path = value: allowed`` (no value: missing)."""
    return RotorbeamError(
        f"{path}{_show(value)}: {allowed}", path=path, value=value, allowed=allowed
    )


def positive(path: str, value: object, unit: str) -> float:
    """``value`` as a float if it is a finite number > 0 (in ``unit``), else the error
    of the field ``path``."""
    import numpy as np

    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise field_error(path, f"must be a number in {unit}", value=value)
    number = float(value)
    if not (math.isfinite(number) and number > 0):
        raise field_error(path, f"must be a finite number > 0 {unit}", value=value)
    return number


@contextmanager
def field_path(prefix: str) -> Iterator[None]:
    """Put ``prefix`` in front of the path of any field error raised inside."""
    try:
        yield
    except RotorbeamError as error:
        raise error.with_prefix(prefix) from None


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]{1,60}")


def toml_key(key: str) -> str:
    """A key as a field path shows it: bare if TOML allows it bare, else quoted (one line)."""
    return key if _BARE_KEY.fullmatch(key) else json.dumps(key)
