"""Files written through a temporary file get the mode of any other file written."""

from __future__ import annotations

import os

__all__ = ["as_plain_file"]


def as_plain_file(path: str | os.PathLike) -> None:
    """Give ``path`` (a :func:`tempfile.mkstemp` file, created 0600) the mode a plain
    ``open(path, "w")`` gives: 0666 less the process's umask (0644 with the usual 022),
    so that results written atomically are readable as the files beside them."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, 0o666 & ~mask)
