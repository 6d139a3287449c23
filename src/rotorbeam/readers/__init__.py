"""Readers of rotor files (rotorbeam's own and other programs'): each returns model values.

:mod:`rotorbeam.readers.ross` reads ROSS 3.1 rotor files (``Rotor.save`` TOML). rotorbeam's
own model files are read by :mod:`rotorbeam.readers.toml_model` (by section:
:mod:`~rotorbeam.readers.toml_disks`, :mod:`~rotorbeam.readers.toml_bearings`, the keys in
:mod:`~rotorbeam.readers.toml_schema`), named by :mod:`rotorbeam.io`.
"""

from rotorbeam.readers.ross import RossImport, from_ross, read_ross

__all__ = ["RossImport", "from_ross", "read_ross"]
