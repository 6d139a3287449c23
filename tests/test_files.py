"""rotorbeam.files: a file is written whole or not at all, readable like any other."""

from __future__ import annotations

import os
import stat

import pytest

from rotorbeam.files import atomic_write


def test_the_file_gets_the_mode_open_would_give_it(tmp_path):
    # The reference: the mode a plain open() gives a new file under this umask.
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    written = atomic_write(tmp_path / "atomic.txt", lambda p: p.write_text("y"))
    assert written.read_text() == "y"
    assert stat.S_IMODE(written.stat().st_mode) == stat.S_IMODE(plain.stat().st_mode)


def test_a_umask_of_022_gives_0644(tmp_path):
    old = os.umask(0o022)
    try:
        written = atomic_write(tmp_path / "r.csv", lambda p: p.write_text("a"), sync=True)
    finally:
        os.umask(old)
    assert stat.S_IMODE(written.stat().st_mode) == 0o644


def test_a_failed_write_keeps_the_old_file_and_leaves_nothing_beside_it(tmp_path):
    target = tmp_path / "results.csv"
    target.write_text("old")

    def broken(path):
        path.write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        atomic_write(target, broken)
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv"]
