"""The ``rotorbeam`` argument parser: the top level, then each command module's own."""

from __future__ import annotations

import argparse
from importlib.metadata import PackageNotFoundError, version
from typing import NoReturn

from rotorbeam import __version__
from rotorbeam.cli import (
    api684,
    critical,
    frf,
    interchange,
    report,
    response,
    show,
    stability,
    study,
    supports,
    torsion,
    whirl,
)
from rotorbeam.cli.options import add_debug

#: The command modules, in the order ``--help`` lists them; each has ``register(sub)``.
COMMANDS = (
    show,
    response,
    critical,
    whirl,
    report,
    stability,
    api684,
    study,
    torsion,
    frf,
    interchange,
    supports,
)


def one_line(text: str) -> str:
    """``text`` on one line: its lines joined, blank ones dropped."""
    return " ".join(line.strip() for line in str(text).splitlines() if line.strip())


def installed_version() -> str:
    """The installed distribution's version, else the package's ``__version__``."""
    try:
        return version("rotorbeam")
    except PackageNotFoundError:
        return __version__


class Parser(argparse.ArgumentParser):
    """Usage errors as one ``error:`` line too, pointing at ``--help``."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {self.prog}: {one_line(message)} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The parser of every sub-command (each sets ``run``, the function it calls)."""
    parser = Parser(
        prog="rotorbeam",
        description="Exact rotordynamics of multi-step Timoshenko rotors (no mesh).",
    )
    parser.add_argument("--version", action="version", version=f"rotorbeam {installed_version()}")
    add_debug(parser, False)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in COMMANDS:
        module.register(sub)
    return parser
