"""Progress feedback for long runs: one line on stderr, redrawn in place.

The report, the design studies and long sweeps say how far they are, so that a
run of tens of seconds is never silent. The line goes to standard error (standard
output stays the table or the JSON), only when that stream is a terminal unless
asked otherwise, and is cleared when the work ends. It never changes a result.

>>> with Progress(3, "critical speeds", enabled=False) as progress:
...     for _ in range(3):
...         progress.advance()
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

__all__ = ["Progress"]

#: Fewest seconds between two redraws of the line.
REDRAW_INTERVAL = 0.1


class Progress:
    """A counter of finished steps shown as ``label: 12/40 (30%) 3.1 s``.

    Parameters
    ----------
    total : int
        Steps in the whole run (0 or less: unknown, the count alone is shown).
    label : str
        What is being done, in a few words.
    stream : file, optional
        Where the line goes (default ``sys.stderr``).
    enabled : bool, optional
        Show the line; by default only when ``stream`` is a terminal.
    """

    def __init__(
        self,
        total: int,
        label: str,
        *,
        stream: TextIO | None = None,
        enabled: bool | None = None,
    ) -> None:
        self.total = int(total)
        self.label = label
        self.done = 0
        self._stream = sys.stderr if stream is None else stream
        if enabled is None:
            isatty = getattr(self._stream, "isatty", None)
            enabled = bool(isatty and isatty())
        self.enabled = enabled
        self._start = time.perf_counter()
        self._drawn = 0.0
        self._width = 0

    def __enter__(self) -> Progress:
        self._draw(force=True)
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()

    def advance(self, steps: int = 1, *, label: str | None = None) -> None:
        """Count ``steps`` more finished steps (and optionally change the label)."""
        self.done += int(steps)
        if label is not None:
            self.label = label
        self._draw(force=self.total > 0 and self.done >= self.total)

    def text(self) -> str:
        """The line as it is drawn now."""
        elapsed = time.perf_counter() - self._start
        if self.total > 0:
            share = min(1.0, self.done / self.total)
            return f"{self.label}: {self.done}/{self.total} ({share:.0%}) {elapsed:.1f} s"
        return f"{self.label}: {self.done} {elapsed:.1f} s"

    def close(self) -> None:
        """Clear the line (nothing is left on the terminal)."""
        if self.enabled and self._width:
            self._write("\r" + " " * self._width + "\r")
            self._width = 0

    def _draw(self, *, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._drawn < REDRAW_INTERVAL:
            return
        self._drawn = now
        line = self.text()
        pad = max(0, self._width - len(line))
        self._write("\r" + line + " " * pad)
        self._width = len(line)

    def _write(self, text: str) -> None:
        try:
            self._stream.write(text)
            self._stream.flush()
        except (OSError, ValueError):  # a closed or broken stream: feedback only
            self.enabled = False
