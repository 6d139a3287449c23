"""The options that several commands share, each added by one function.

Every command module registers its sub-commands with :func:`add_command` and picks
the options it takes from here, so an option reads and behaves the same on every
command.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import TypeAlias

#: The sub-command table of the ``rotorbeam`` parser (argparse's own type).
Subcommands: TypeAlias = "argparse._SubParsersAction[argparse.ArgumentParser]"

#: Wall-clock limit of one command, s: every search is bounded on its own (capped model
#: sizes, iterations and eigenvalue counts), and this stops whatever still runs too long.
DEFAULT_TIMEOUT = 1800.0


def seconds(text: str) -> float:
    """``--timeout``: a number of seconds >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise argparse.ArgumentTypeError(
            f"--timeout {text!r}: give a number of seconds >= 0 (0: no limit)"
        )
    return value


def add_debug(p: argparse.ArgumentParser, default: object) -> None:
    """``--debug`` and ``--timeout`` (before the command, and after it too)."""
    p.add_argument(
        "--debug",
        action="store_true",
        default=default,
        help="show the traceback of a failure",
    )
    p.add_argument(
        "--timeout",
        type=seconds,
        default=default if default is argparse.SUPPRESS else DEFAULT_TIMEOUT,
        metavar="SECONDS",
        help=f"stop with an error after this long (default {DEFAULT_TIMEOUT:g} s; 0: no limit)",
    )


def add_command(
    sub: Subcommands,
    name: str,
    run: Callable[[argparse.Namespace], None],
    help: str,
    *,
    positional: tuple[str, str] = (
        "model",
        "model file (TOML; SI numbers, or with units: '120 mm')",
    ),
) -> argparse.ArgumentParser:
    """A sub-command reading one file (a model by default) and running ``run(args)``."""
    p = sub.add_parser(name, help=help, description=help)
    p.add_argument(positional[0], help=positional[1])
    add_debug(p, argparse.SUPPRESS)  # after the command too, without undoing one before it
    p.set_defaults(run=run)
    return p


def add_outputs(p: argparse.ArgumentParser) -> None:
    """``--json`` and ``--compact``."""
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--compact", action="store_true", help="JSON on one line")


def add_solver(p: argparse.ArgumentParser) -> None:
    """``--solver assembled|chain``."""
    p.add_argument(
        "--solver",
        choices=["assembled", "chain"],
        default="assembled",
        help="stable assembly (default) or the paper's chain",
    )


def add_rpm(p: argparse.ArgumentParser) -> None:
    """``--rpm``: input speeds in rpm."""
    p.add_argument("--rpm", action="store_true", help="bare input speeds are in rpm")


def add_units(p: argparse.ArgumentParser) -> None:
    """``--units``: the units of the printed tables."""
    p.add_argument(
        "--units",
        default=None,
        metavar="LIST",
        help="units of the table, e.g. rpm,um,pk-pk (speed rad/s|rpm|Hz, amplitude "
        "m|mm|um|mil, 0-pk|pk-pk, phase deg|rad; default: the model's [analysis] "
        "units, else rad/s,m,0-pk,deg); JSON stays SI",
    )


def add_quiet(p: argparse.ArgumentParser) -> None:
    """``--quiet``: no progress line."""
    p.add_argument(
        "--quiet", action="store_true", help="no progress line on stderr (a terminal only)"
    )


def add_gyro(p: argparse.ArgumentParser) -> None:
    """``--no-shaft-gyroscopic``."""
    p.add_argument(
        "--no-shaft-gyroscopic",
        action="store_true",
        help="neglect the shaft's gyroscopic moment (the disks keep theirs)",
    )
