"""The ``rotorbeam`` entry point: run one command, every failure as one ``error:`` line.

The commands themselves are in this package's modules, one per concern; this
module only runs the parsed one, under a wall-clock limit, with its warnings
printed once each and a broken pipe ended quietly.
"""

from __future__ import annotations

import contextlib
import gc
import os
import signal
import sys
import threading
import traceback
import warnings
from collections.abc import Iterator, Sequence
from typing import NoReturn

from rotorbeam._threads import once_each
from rotorbeam.cli.parser import build_parser, one_line
from rotorbeam.errors import RotorbeamError, RotorbeamWarning


class _Timeout(Exception):
    """Raised in the main thread when the command's wall-clock limit has passed."""


@contextlib.contextmanager
def _time_limit(seconds: float) -> Iterator[None]:
    """Raise :class:`_Timeout` after ``seconds`` of wall-clock time (0: no limit).

    Uses the interval timer of Unix; where there is none (Windows) or outside the
    main thread, the command runs without a limit.
    """
    usable = (
        seconds > 0.0
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def expire(signum: int, frame: object) -> NoReturn:
        raise _Timeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _describe(error: BaseException) -> tuple[str, int]:
    """The ``error:`` line and exit status for an exception that ended a command."""
    if isinstance(error, RotorbeamError):
        return str(error), 2
    if isinstance(error, OSError):
        where = f"{error.filename}: " if error.filename else ""
        return f"{where}{error.strerror or error}", 1
    if isinstance(error, MemoryError):
        return "out of memory: try fewer speeds or a smaller model", 1
    name = type(error).__name__
    return (
        f"internal error ({name}: {error}); please report it with the model file "
        "(rerun with --debug for the traceback)",
        1,
    )


def _quiet_stdout() -> None:
    """Point stdout at devnull after a broken pipe, so that exiting does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # no file descriptor (captured output)
        pass


def _print_warnings(caught: list[warnings.WarningMessage], shown=None) -> None:
    """Each warning once, its speeds in the tables' units (``shown``: the model's
    :class:`~rotorbeam.display.DisplayUnits`, once the command has read it); the
    warnings of one kind and place (a bearing table's range) merged over the whole
    command, as each analysis merges its own."""
    seen: set[str] = set()
    for warning in once_each(list(caught)):
        text = one_line(str(warning.message))
        if shown is not None:
            text = shown.in_text(text)
        if text not in seen:
            seen.add(text)
            print(f"warning: {text}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Every failure ends as one line ``error: ...`` on stderr and a non-zero status
    (2 for bad input, 1 for anything else; ``--debug`` adds the traceback); every
    warning is one line ``warning: ...``. Output piped into a program that stops
    reading (``| head``) ends quietly.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RotorbeamWarning)
            args.caught_warnings = caught  # read by --json documents (common.emit)
            try:
                with _time_limit(args.timeout):
                    args.run(args)
                sys.stdout.flush()
            finally:
                _print_warnings(caught, getattr(args, "shown_units", None))
    except _Timeout:
        print(
            f"error: {args.command} did not finish within {args.timeout:g} s (--timeout): "
            "ask for fewer speeds, modes or samples, or a longer --timeout",
            file=sys.stderr,
        )
        return 124  # as timeout(1) reports it
    except BrokenPipeError:
        _quiet_stdout()
        return 141  # 128 + SIGPIPE, as the shell reports a command killed by a broken pipe
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # the one rule at the boundary: no traceback unless asked
        if getattr(args, "debug", False):
            traceback.print_exc()
        message, status = _describe(error)
        print(f"error: {one_line(message)}", file=sys.stderr)
        return status
    return 0


def console() -> NoReturn:
    """The ``rotorbeam`` command: :func:`main`, then exit with its status.

    Before exiting, every object left is moved out of the garbage collector's reach
    (:func:`gc.freeze`): the interpreter's last collections, at exit, then have
    nothing to scan. Once numba's compiled code is loaded those collections took
    about 0.7 s of every command's time (measured on the paper rotor: ``rotorbeam
    report`` 0.75 s, a bare cached ``njit`` function 0.7 s), for memory the system
    takes back anyway. :func:`main`, which tests and scripts call, does not do this.
    """
    status = main()
    gc.freeze()
    sys.exit(status)
