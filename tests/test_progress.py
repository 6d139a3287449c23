"""The progress line: drawn only when enabled, counts right, leaves nothing behind."""

from __future__ import annotations

import io

from rotorbeam.progress import Progress


def test_disabled_progress_writes_nothing():
    stream = io.StringIO()
    with Progress(4, "work", stream=stream) as progress:  # StringIO is not a terminal
        for _ in range(4):
            progress.advance()
    assert stream.getvalue() == ""
    assert progress.done == 4


def test_enabled_progress_draws_the_count_and_clears_the_line():
    stream = io.StringIO()
    with Progress(2, "critical speeds", stream=stream, enabled=True) as progress:
        progress.advance()
        progress.advance()
        assert progress.text().startswith("critical speeds: 2/2 (100%)")
    written = stream.getvalue()
    assert "critical speeds: 0/2 (0%)" in written
    assert "critical speeds: 2/2 (100%)" in written  # the last step is always drawn
    assert written.endswith("\r")  # cleared: the final redraw is blanks then a return


def test_unknown_total_shows_the_count_alone():
    progress = Progress(0, "samples", enabled=False)
    progress.advance(5)
    assert progress.text().startswith("samples: 5 ")
