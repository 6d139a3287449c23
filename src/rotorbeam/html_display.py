"""The HTML a notebook shows for a value, looked up by the value's type.

:class:`rotorbeam.model.Rotor` and :class:`rotorbeam.results.tabular.Tabular` sit low in the
pipeline and cannot draw (drawing needs the layout and the plots, which import them),
so their ``_repr_html_`` is ``html_of(self)``, and :mod:`rotorbeam.notebook`, at the
top, registers the renderers (``import rotorbeam`` imports it). A value whose type has
no renderer returns ``None``, and the notebook shows its ``repr``.
"""

from __future__ import annotations

from functools import singledispatch

__all__ = ["html_of"]


@singledispatch
def html_of(value: object) -> str | None:
    """The HTML of ``value`` from the renderer registered for its type, else ``None``."""
    return None
