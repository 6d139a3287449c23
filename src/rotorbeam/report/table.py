"""One table of the report: plain values under headers that carry their units (the
HTML page and the CSV file show the same values)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Table"]


@dataclass(frozen=True)
class Table:
    """A table of the report.

    Attributes
    ----------
    key : str
        Name of its CSV file (``data/<key>.csv``) and its HTML id.
    title : str
        Caption.
    columns : tuple of str
        Headers, each with its unit in brackets.
    rows : tuple of tuple
        Values: float, int, str or None (nothing to show).
    note : str
        A sentence under the table.
    """

    key: str
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[object, ...], ...]
    note: str = ""
