"""The ``rotorbeam`` command: a thin layer over the API.

Each sub-command reads a model file, runs one analysis and prints a table for
people or, with ``--json``, one JSON object for programs. Speeds are rad/s unless
``--rpm`` is given, which changes only how input speeds are read (JSON output
stays in rad/s); every JSON document carries a ``"units"`` object. ``--units``
(default: the model's ``[analysis] units``, else rad/s, m, 0-pk, deg) chooses the
units of the tables only (:mod:`rotorbeam.display`); JSON stays SI. Long commands
draw a progress line on stderr when it is a terminal, unless ``--quiet``.

The package: :mod:`~rotorbeam.cli.entry` (running a command: errors, time limit,
warnings, broken pipes), :mod:`~rotorbeam.cli.parser` (the parser, built from the
command modules), :mod:`~rotorbeam.cli.options` (the shared options),
:mod:`~rotorbeam.cli.common` (reading the model, parsing speeds, printing), and
one module per family of commands (``show``, ``response``, ``critical``,
``whirl``, ``report``, ``stability``, ``api684``, ``study``), each with a
``register(sub)`` that adds its sub-commands and their options.
"""

from rotorbeam.cli.entry import console, main

__all__ = ["console", "main"]
