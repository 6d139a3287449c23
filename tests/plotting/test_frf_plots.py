"""Bode and Nyquist figures of an FRF (rotorbeam.frf_plots): they draw the result's numbers."""

from __future__ import annotations

import numpy as np

import rotorbeam as rb
from rotorbeam.frf_plots import bode, nyquist


def test_bode_and_nyquist_draw_the_values(paper_rotor, tmp_path):
    omega = np.linspace(0.0, 3000.0, 61)
    result = rb.frf(paper_rotor, speed=500.0, inputs=(0.6, "y"), outputs=[0.1], frequencies=omega)
    figure = result.plot()
    ax = figure.axes[0]
    # One curve an entry that is not zero: y and z at the output (the spin couples them).
    lines = [line for line in ax.get_lines() if line.get_label().startswith("w_")]
    assert [line.get_label() for line in lines] == [
        "w_y(0.1 m) / F_y(0.6 m)",
        "w_z(0.1 m) / F_y(0.6 m)",
    ]
    np.testing.assert_array_equal(lines[0].get_ydata(), np.abs(result.y[:, 0, 0]))
    np.testing.assert_array_equal(lines[0].get_xdata(), omega)
    figure.savefig(tmp_path / "bode.png")
    figure = nyquist(result)
    curve = figure.axes[0].get_lines()[0]
    np.testing.assert_array_equal(curve.get_xdata(), result.y[:, 0, 0].real)
    np.testing.assert_array_equal(curve.get_ydata(), result.y[:, 0, 0].imag)
    figure.savefig(tmp_path / "nyquist.png")
    # At zero spin on isotropic supports y and z decouple: the zero z entry is not drawn.
    still = rb.frf(paper_rotor, speed=0.0, inputs=(0.6, "y"), outputs=[0.1], frequencies=omega)
    assert (
        len([line for line in bode(still).axes[0].get_lines() if line.get_label().startswith("w_")])
        == 1
    )


def test_static_line_figure_draws_the_line(paper_rotor, tmp_path):
    line = rb.static_line(paper_rotor)
    figure = line.plot()
    deflection = [c for c in figure.axes[0].get_lines() if c.get_label() == "w_z"]
    np.testing.assert_array_equal(deflection[0].get_ydata(), line.deflection[:, 1])
    # w_y is zero everywhere under gravity in -z on isotropic supports: not drawn.
    assert not [c for c in figure.axes[0].get_lines() if c.get_label() == "w_y"]
    stress = figure.axes[2].get_lines()[0]
    np.testing.assert_array_equal(stress.get_ydata(), line.stress / 1e6)
    labels = [c.get_label() for c in figure.axes[0].get_lines()]
    assert f"B2: {line.bearing_load[1]:.4g} N" in labels
    figure.savefig(tmp_path / "static.png")
