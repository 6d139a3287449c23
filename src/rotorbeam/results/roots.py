"""How complete a root search is: :class:`RootCount`."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["RootCount"]


class RootCount(NamedTuple):
    """How complete a root search is: roots ``found`` against the ``expected`` count.

    ``expected`` comes from an independent count over the same region (the argument
    principle, or the finite-element model's count). When the search was not
    checked, both are ``None`` (never a sentinel number): ``RootCount(None, None)``,
    whose :attr:`complete` is ``None`` ("not known"), not ``False``. A tuple, so
    ``found, expected = result.root_count`` works.
    """

    found: int | None
    expected: int | None

    @property
    def checked(self) -> bool:
        """True if an independent count was made (``expected`` is not None)."""
        return self.found is not None and self.expected is not None

    @property
    def complete(self) -> bool | None:
        """True if every root expected was found, False if some are missing, None if
        the search was not checked."""
        if self.found is None or self.expected is None:
            return None
        return self.found == self.expected


#: The count of a search that was not checked.
NOT_CHECKED = RootCount(None, None)
