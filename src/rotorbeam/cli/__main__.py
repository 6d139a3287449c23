"""``python -m rotorbeam.cli``: the ``rotorbeam`` command."""

from rotorbeam.cli.entry import console

console()
