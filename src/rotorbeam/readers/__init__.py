"""Readers of other programs' rotor files: each returns rotorbeam model values.

:mod:`rotorbeam.readers.ross` reads ROSS 3.1 rotor files (``Rotor.save`` TOML).
"""

from rotorbeam.readers.ross import RossImport, from_ross, read_ross

__all__ = ["RossImport", "from_ross", "read_ross"]
