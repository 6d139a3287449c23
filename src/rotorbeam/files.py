"""Writing a file whole or not at all.

Every file rotorbeam writes for a person or a program (results, study records, the
report's data) goes through :func:`atomic_write`: the content is written to a
temporary file beside the target and moved onto it with :func:`os.replace`, so a
reader never sees half a file and a failure leaves the old file (or none). The
temporary file is created with mode ``0o666`` less the process's umask, as
:func:`open` would create the target itself (``tempfile.mkstemp`` would make it
``0o600``, and the results would not be readable beside the user's other files).
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Callable
from pathlib import Path

__all__ = ["atomic_write"]


def atomic_write(
    path: str | os.PathLike[str], write: Callable[[Path], None], *, sync: bool = False
) -> Path:
    """Write ``path`` by calling ``write(temporary)`` and moving the result onto ``path``.

    Parameters
    ----------
    path : str or path-like
        The file to write; its folder must exist.
    write : callable
        Called once with the temporary path (in the same folder), which it writes.
    sync : bool
        Flush the file to the disk before it is moved (records that a resumed run
        must be able to trust after a crash).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    temporary = folder / f".{path.name}.{uuid.uuid4().hex}.tmp"
    handle = os.open(temporary, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666)
    os.close(handle)
    try:
        write(temporary)
        if sync:
            handle = os.open(temporary, os.O_RDONLY)
            try:
                os.fsync(handle)
            finally:
                os.close(handle)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    return path
