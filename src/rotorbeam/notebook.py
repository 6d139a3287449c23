"""Rotors and results in a Jupyter notebook: the HTML of their ``_repr_html_``.

A notebook shows an object with its ``_repr_html_`` when the object is the last
expression of a cell. :meth:`rotorbeam.model.Rotor._repr_html_` and
:meth:`rotorbeam.results.tabular.Tabular._repr_html_` ask :func:`rotorbeam.html_display.html_of`,
with which this module registers its two renderers (at the end of the module):

- :func:`rotor_html`: the rotor drawn to scale as inline SVG (the report's drawing,
  :func:`rotorbeam.plotting.rotor_figure`), then compact tables of its segments,
  disks and bearings, numbered from 1 with SI units in every header (phases in
  degrees, as everywhere a person reads them), and its totals;
- :func:`result_html`: what a result is, its grid and ranges, a small table of its
  headline numbers (the same numbers as its ``repr``), its settings (text, flags
  and counts) and its warnings: never a whole array, so the size does not grow with the grid.

Every text is HTML-escaped. matplotlib is imported only inside :func:`rotor_svg`,
so ``import rotorbeam`` stays light. Nothing
is cached: each call draws again.

>>> import rotorbeam as rb
>>> rotor = rb.load_model("examples/kandouci2024_units.toml")  # doctest: +SKIP
>>> rotor  # in a notebook: the drawing and the tables  # doctest: +SKIP
"""

from __future__ import annotations

import hashlib
import html
import io
import math
import re
from collections.abc import Iterable, Sequence

import numpy as np

from rotorbeam.html_display import html_of
from rotorbeam.layout import layout
from rotorbeam.model import Bearing, Rotor
from rotorbeam.plotting import STYLE, rotor_figure
from rotorbeam.results.tabular import Tabular, grid_parts

__all__ = [
    "MAX_ROWS",
    "MAX_STATION_LABELS",
    "headline_rows",
    "result_html",
    "rotor_html",
    "rotor_svg",
]

#: Rows of a model table shown in full; a longer table shows its first rows and says
#: how many more there are (the rotor itself holds them all).
MAX_ROWS = 50
#: Stations labelled in the drawing; beyond, the labels would overlap, and the
#: drawing leaves them out.
MAX_STATION_LABELS = 60
#: Settings of a result shown (text, flags, counts), and the characters of each.
MAX_SETTINGS = 12
MAX_TEXT = 120
#: Warnings of a result quoted, and the characters of each.
MAX_WARNINGS = 3
MAX_WARNING_TEXT = 300

#: Compact tables: the notebook's own table style, a smaller font, right-aligned numbers.
_TABLE = '<table style="font-size: 90%; margin: 0.2em 0 0.6em 0">'


def _text(value: object) -> str:
    """``value`` as escaped HTML text."""
    return html.escape(str(value), quote=True)


def _shown(value: object) -> str:
    """A cell as text: numbers to 6 significant digits (as the ``repr`` does)."""
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):.6g}"
    return str(value)


def _clipped(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _table(
    columns: Sequence[str],
    rows: Iterable[Sequence[object]],
    *,
    caption: str = "",
    more: str = "",
) -> str:
    """A compact HTML table; numbers right-aligned; every text escaped."""
    parts = [_TABLE]
    if caption:
        parts.append(f'<caption style="text-align: left">{_text(caption)}</caption>')
    parts.append("<thead><tr>" + "".join(f"<th>{_text(c)}</th>" for c in columns) + "</tr></thead>")
    parts.append("<tbody>")
    for row in rows:
        cells = []
        for value in row:
            number = isinstance(value, int | float | np.number) and not isinstance(value, bool)
            align = ' style="text-align: right"' if number else ' style="text-align: left"'
            cells.append(f"<td{align}>{_text(_shown(value))}</td>")
        parts.append("<tr>" + "".join(cells) + "</tr>")
    if more:
        parts.append(f'<tr><td colspan="{len(columns)}"><em>{_text(more)}</em></td></tr>')
    parts.append("</tbody></table>")
    return "".join(parts)


def _limited(rows: list[tuple[object, ...]], what: str) -> tuple[list[tuple[object, ...]], str]:
    """The first :data:`MAX_ROWS` rows and a note on the rest."""
    if len(rows) <= MAX_ROWS:
        return rows, ""
    return rows[:MAX_ROWS], f"... and {len(rows) - MAX_ROWS} more {what} (not shown)"


# --- the rotor -----------------------------------------------------------------


def rotor_svg(rotor: Rotor) -> str:
    """The rotor drawn to scale, as an ``<svg>`` element to inline in HTML.

    The drawing is :func:`rotorbeam.plotting.rotor_figure` (stations labelled up to
    :data:`MAX_STATION_LABELS` of them), written as SVG with its text as text (not
    paths: a third of the size, and searchable). The XML prologue is dropped, the
    size follows the notebook's width, and the drawing's style sheet applies to
    this drawing only (matplotlib's applies to ``*``, which would restyle the page).

    Parameters
    ----------
    rotor : Rotor
        The rotor.

    Returns
    -------
    str
        One ``<svg ...>...</svg>`` element.
    """
    import matplotlib

    stations = layout(rotor).n_stations <= MAX_STATION_LABELS
    figure = rotor_figure(rotor, stations=stations)
    buffer = io.StringIO()
    with matplotlib.rc_context({**STYLE, "svg.fonttype": "none"}):  # type: ignore[dict-item]
        figure.savefig(buffer, format="svg", metadata={"Date": None})
    svg = buffer.getvalue()
    svg = svg[svg.index("<svg") :]
    svg = re.sub(r"\s*<metadata>.*?</metadata>", "", svg, count=1, flags=re.DOTALL)
    # An id from the drawing itself: the same rotor gives the same page, two rotors
    # on one page do not share it.
    name = "rotorbeam-" + hashlib.sha1(svg.encode("utf-8")).hexdigest()[:12]
    end = svg.index(">")
    head = re.sub(r'\s(width|height)="[^"]*"', "", svg[:end])  # the viewBox keeps the shape
    head = head.replace(
        "<svg", f'<svg id="{name}" width="100%" style="max-width: 60em; height: auto"', 1
    )
    return (head + svg[end:]).replace("*{", f"#{name} *{{", 1).rstrip()


def _segment_rows(rotor: Rotor) -> list[tuple[object, ...]]:
    ends = rotor.segment_ends
    return [
        (
            n,
            ends[n - 1],
            ends[n],
            s.length,
            s.diameter,
            s.inner_diameter,
            s.material.name,
            s.material.E,
            s.material.G,
            s.material.rho,
            s.kappa,
            s.mass,
        )
        for n, s in enumerate(rotor.segments, start=1)
    ]


SEGMENT_COLUMNS = (
    "#",
    "from x [m]",
    "to x [m]",
    "length [m]",
    "diameter [m]",
    "inner diameter [m]",
    "material",
    "E [Pa]",
    "G [Pa]",
    "rho [kg/m^3]",
    "shear coefficient [-]",
    "mass [kg]",
)

DISK_COLUMNS = (
    "#",
    "x [m]",
    "mass [kg]",
    "Jd [kg m^2]",
    "Jp [kg m^2]",
    "eccentricity [m]",
    "phase [deg]",
    "unbalance m e [kg m]",
)


def _disk_rows(rotor: Rotor) -> list[tuple[object, ...]]:
    return [
        (
            n,
            d.x,
            d.mass,
            d.Jd,
            d.Jp,
            d.eccentricity,
            math.degrees(d.phase),
            d.mass * d.eccentricity,
        )
        for n, d in enumerate(rotor.disks, start=1)
    ]


_ENTRIES = ("yy", "yz", "zy", "zz")


def _support(bearing: Bearing) -> str:
    if bearing.rigid:
        return "rigid"
    kind = "isotropic" if bearing.isotropic else "anisotropic"
    if bearing.circulatory:
        kind += ", cross-coupled"
    if bearing.speeds is not None:  # tabulated
        count = len(bearing.speeds)
        shown = "first and last shown" if count > 2 else "both shown"
        kind += f", table of {count} speeds ({shown})"
    return kind


def _bearing_table(rotor: Rotor) -> tuple[tuple[str, ...], list[tuple[object, ...]]]:
    """Columns and rows of the bearings: ``k``, ``c`` if every bearing is given so,
    else the matrices; a speed-dependent bearing at its first and last table speed."""
    bearings = rotor.bearings
    named = any(b.name for b in bearings)
    head: tuple[str, ...] = ("#",) + (("name",) if named else ()) + ("x [m]", "support")
    if all(b.k is not None for b in bearings):
        rows = [
            (n, *((b.name,) if named else ()), b.x, _support(b), b.k, b.c)
            for n, b in enumerate(bearings, start=1)
        ]
        return head + ("k [N/m]", "c [N s/m]"), rows
    masses = any(np.any(b.table()[1][:, 2] != 0) for b in bearings)
    groups = [("k", "N/m"), ("c", "N s/m")] + ([("m", "kg")] if masses else [])
    tabulated = any(b.tabulated for b in bearings)
    columns = head + (("speed [rad/s]",) if tabulated else ())
    columns += tuple(f"{letter}{e} [{unit}]" for letter, unit in groups for e in _ENTRIES)
    rows = []
    for n, b in enumerate(bearings, start=1):
        speeds, table = b.table()
        for r in sorted({0, len(speeds) - 1}):
            row: list[object] = [n, *((b.name,) if named else ()), b.x]
            row.append(_support(b) if r == 0 else "")
            if tabulated:
                row.append(float(speeds[r]) if b.tabulated else None)
            for g in range(len(groups)):
                values = [float(v) for v in table[r, g].ravel()]
                if b.rigid and g == 0:
                    values = [math.inf, 0.0, 0.0, math.inf]
                row += values
            rows.append(tuple(row))
    return columns, rows


def _totals(rotor: Rotor) -> list[tuple[object, ...]]:
    disks = math.fsum(d.mass for d in rotor.disks)
    return [
        ("shaft length [m]", rotor.length),
        ("shaft mass [kg]", rotor.shaft_mass),
        ("disk mass [kg]", disks),
        ("total mass [kg]", rotor.mass),
        ("segments", len(rotor.segments)),
        ("disks", len(rotor.disks)),
        ("bearings", len(rotor.bearings)),
        ("stations (solver)", layout(rotor).n_stations),
        ("beam theory", rotor.beam),
        ("shaft gyroscopic moment", "included" if rotor.shaft_gyroscopic else "neglected"),
    ]


def _section(title: str, body: str) -> str:
    return f"<details open><summary><strong>{_text(title)}</strong></summary>{body}</details>"


def rotor_html(rotor: Rotor) -> str:
    """The HTML a notebook shows for ``rotor``: its drawing, tables and totals.

    Parameters
    ----------
    rotor : Rotor
        The rotor.

    Returns
    -------
    str
        One ``<div>``: a heading, the drawing (:func:`rotor_svg`), the totals and
        tables of the segments, disks and bearings (each numbered from 1, SI units
        in the headers, phases in degrees, at most :data:`MAX_ROWS` rows each).
    """
    name = f": {rotor.name}" if rotor.name else ""
    parts = [
        '<div class="rotorbeam-rotor">',
        f"<p><strong>Rotor</strong>{_text(name)}</p>",
        f"<div>{rotor_svg(rotor)}</div>",
        _table(("quantity", "value"), _totals(rotor), caption="Totals"),
    ]
    rows, more = _limited(_segment_rows(rotor), "segments")
    parts.append(
        _section(f"Segments ({len(rotor.segments)})", _table(SEGMENT_COLUMNS, rows, more=more))
    )
    if rotor.disks:
        rows, more = _limited(_disk_rows(rotor), "disks")
        parts.append(_section(f"Disks ({len(rotor.disks)})", _table(DISK_COLUMNS, rows, more=more)))
    columns, rows = _bearing_table(rotor)
    rows, more = _limited(rows, "bearing rows")
    parts.append(_section(f"Bearings ({len(rotor.bearings)})", _table(columns, rows, more=more)))
    parts.append("</div>")
    return "".join(parts)


# --- results ---------------------------------------------------------------------

#: A number where a headline's value starts: ``440.3``, ``-1e-05``, ``.5``, ``inf``,
#: or ``none`` (:func:`rotorbeam.results.tabular.listing` of no values).
_NUMBER = re.compile(r"^[-+]?(\d|\.\d|inf\b|nan\b|none\b)")


def _top_level(text: str, separator: str) -> list[str]:
    """``text`` split at ``separator`` outside parentheses and brackets."""
    parts, depth, start, i = [], 0, 0, 0
    while i < len(text):
        char = text[i]
        if char in "([":
            depth += 1
        elif char in ")]":
            depth = max(depth - 1, 0)
        elif depth == 0 and text.startswith(separator, i):
            parts.append(text[start:i])
            start = i = i + len(separator)
            continue
        i += 1
    parts.append(text[start:])
    return [p.strip() for p in parts if p.strip()]


def _labelled(piece: str) -> tuple[str, str, str]:
    """``(label, value, form)`` of one piece of a headline.

    ``"forward 440.3"`` is ``("forward", "440.3", "words")``: words, then a number;
    ``"Q_0 = 1e+06 N/m"`` is ``("Q_0", "1e+06 N/m", "equals")``; anything else is
    ``("", piece, "")``.
    """
    tokens = piece.split()
    k = next((i for i, t in enumerate(tokens) if _NUMBER.match(t)), None)
    if k is None or k == 0:
        return "", piece, ""
    if "=" not in tokens[:k]:
        return " ".join(tokens[:k]), " ".join(tokens[k:]), "words"
    if k == 2 and tokens[1] == "=":
        return tokens[0], " ".join(tokens[k:]), "equals"
    return "", piece, ""


def headline_rows(headline: str) -> list[tuple[str, str]]:
    """The headline of a ``repr`` as ``(label, value)`` rows.

    The parts between ``"; "`` are rows. Inside a part, a comma-separated piece that
    starts with words and a number (``"log dec 0.002"``) starts a row of its own
    (so ``"forward 437.6, 1062.85 rad/s, backward 386.5, 1050.8 rad/s"`` is two
    rows), and so does ``"name = number"`` after another of its kind
    (``"Q_0 = 1e+06 N/m, Q_A = 2e+06 N/m"``); any other piece continues its row
    (``"9.9e-06 m at 3400 rad/s, x = 0.6 m"``).
    """
    rows: list[tuple[str, str]] = []
    for part in _top_level(headline, "; "):
        label, value, form = "", "", None
        for piece in _top_level(part, ", "):
            new_label, new_value, new_form = _labelled(piece)
            starts = new_form == "words" or (new_form == "equals" and form in (None, "equals"))
            if form is None or starts:
                if form is not None:
                    rows.append((label, value))
                label, value, form = new_label, new_value, new_form
            else:
                value += ", " + piece
        rows.append((label, value))
    return rows


def _settings(attrs: dict[str, object]) -> list[tuple[str, str]]:
    """The settings of a result that need no unit: text, flags and counts, each clipped.

    Physical scalars (a speed, a position) are left out: a result's attributes do
    not say their unit, and a number without one is not shown; the title and the
    headline carry them (``"at 400 rad/s"``).
    """
    rows = []
    for key, value in attrs.items():
        if isinstance(value, bool | np.bool_):
            text = _shown(bool(value))
        elif isinstance(value, int | np.integer):
            text = str(int(value))
        elif isinstance(value, str):
            text = value
        else:
            continue
        rows.append((key, _clipped(text, MAX_TEXT)))
        if len(rows) == MAX_SETTINGS:
            break
    return rows


def result_html(result: Tabular) -> str:
    """The HTML a notebook shows for a result: what it is, its grid, its headline numbers.

    Parameters
    ----------
    result : Tabular
        Any result type.

    Returns
    -------
    str
        One ``<div>``: the type and title; a table of the grid (each dimension, its
        size and range, as the ``repr`` says them); a table of the headline numbers
        (:func:`headline_rows` of the ``repr``'s headline); up to
        :data:`MAX_SETTINGS` settings (text, flags and counts); the number of
        warnings and the first :data:`MAX_WARNINGS` of them. No array is shown
        whole, so the size is bounded whatever the grid (a few kB).
    """

    spec = result._data()
    parts = [
        '<div class="rotorbeam-result">',
        f"<p><strong>{_text(type(result).__name__)}</strong>: {_text(spec.title)}</p>",
        _table(("dimension", "size", "range"), grid_parts(spec), caption="Grid"),
    ]
    if spec.headline:
        rows = headline_rows(spec.headline)
        parts.append(_table(("quantity", "value"), rows, caption="Headline numbers"))
    settings = _settings(spec.attrs)
    if settings:
        parts.append(_table(("setting", "value"), settings, caption="Settings"))
    warnings = tuple(getattr(result, "warnings", ()) or ())
    if warnings:
        items = "".join(
            f"<li>{_text(_clipped(str(w), MAX_WARNING_TEXT))}</li>" for w in warnings[:MAX_WARNINGS]
        )
        more = len(warnings) - MAX_WARNINGS
        if more > 0:
            items += f"<li><em>... and {more} more</em></li>"
        parts.append(f"<p>{len(warnings)} warning(s):</p><ul>{items}</ul>")
    parts.append(
        "<p><small>The arrays: <code>.to_dataframe()</code>, <code>.to_xarray()</code>, "
        "<code>.save(path)</code>.</small></p></div>"
    )
    return "".join(parts)


html_of.register(Rotor, rotor_html)
html_of.register(Tabular, result_html)
