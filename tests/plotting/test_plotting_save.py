"""save_figure settles the layout once and draws each file once: the same files as
matplotlib's own savefig, which draws a figure with a layout engine twice."""

from __future__ import annotations

import io

import matplotlib
import numpy as np

import rotorbeam as rb
from rotorbeam import plotting

from conftest import uniform_shaft


def _bode():
    disk = rb.Disk(0.5, mass=20.0, Jd=0.05, Jp=0.1, eccentricity=1e-4)
    bearings = tuple(rb.Bearing(x, k=2e7, c=800.0) for x in (0.0, 1.0))
    rotor = uniform_shaft(disks=(disk,), bearings=bearings)
    response = rb.unbalance_response(rotor, np.linspace(20.0, 2000.0, 40), at=[0.5, 0.0])
    return plotting.bode_figure(response, ["disk 1", "bearing 1"], critical_speeds=[600.0])


def _draws(figure) -> list[int]:
    """Count the figure's draws (an attribute of this figure only)."""
    count = [0]
    draw = figure.draw

    def counted(renderer):
        count[0] += 1
        return draw(renderer)

    figure.draw = counted
    return count


def test_files_are_matplotlibs_own_and_each_is_drawn_once(tmp_path):
    # The reference: savefig with the constrained layout (a dry-run draw settles it in
    # the PNG), then the SVG with the layout kept, as save_figure did before.
    reference = _bode()
    expected = {}
    with matplotlib.rc_context(plotting.STYLE):
        for fmt, metadata in (("png", {"Software": None}), ("svg", {"Date": None})):
            buffer = io.BytesIO()
            reference.savefig(buffer, format=fmt, metadata=metadata)
            expected[fmt] = buffer.getvalue()
            reference.set_layout_engine("none")
    figure = _bode()
    draws = _draws(figure)
    paths = plotting.save_figure(figure, tmp_path / "bode")
    assert [p.read_bytes() for p in paths] == [expected["png"], expected["svg"]]
    assert draws[0] == 2  # one draw a file
    # The figure keeps its layout engine, and its canvas (the files were drawn on an
    # Agg canvas of their own).
    assert figure.get_layout_engine() is not None
    assert type(figure.canvas) is matplotlib.backend_bases.FigureCanvasBase


def test_the_png_reuses_the_text_extents_the_layout_measured(tmp_path, monkeypatch):
    # On one Agg canvas the layout and the PNG share a renderer, and with it
    # matplotlib's cache of text extents: no text is measured twice (each measure
    # below is a miss of that cache). On a canvas-less figure the layout measured on a
    # renderer of its own and the PNG everything again.
    from matplotlib.backends.backend_agg import RendererAgg

    measured = []
    original = RendererAgg.get_text_width_height_descent

    def counted(self, text, prop, ismath):
        measured.append((text, prop.get_size_in_points(), prop.get_weight(), ismath, self.dpi))
        return original(self, text, prop, ismath)

    monkeypatch.setattr(RendererAgg, "get_text_width_height_descent", counted)
    plotting.save_figure(_bode(), tmp_path / "bode", ("png",))
    assert measured and len(measured) == len(set(measured))
