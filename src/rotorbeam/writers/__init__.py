"""Writers of other programs' rotor files.

:mod:`rotorbeam.writers.ross` writes ROSS 3.1 rotor files (``Rotor.load`` reads them).
"""

from rotorbeam.writers.ross import RossExport, ross_text, write_ross

__all__ = ["RossExport", "ross_text", "write_ross"]
