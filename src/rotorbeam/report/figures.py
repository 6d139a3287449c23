"""The report's figures: which ones, what each shows, its data files, and drawing them.

Each figure is drawn by :mod:`rotorbeam.plotting` from the :class:`ReportData`
and written as PNG and SVG into ``figures/``. :func:`render` draws one figure by
key, so figures can be drawn in another process. Every figure shows the report's
display units (``data.options.units``: ``--units`` or ``[analysis] units``, those of
its tables and interactive figures; :mod:`rotorbeam.display`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from rotorbeam import plotting
from rotorbeam.analysis.frf import FrequencyResponse
from rotorbeam.display import DisplayUnits
from rotorbeam.errors import RotorbeamError
from rotorbeam.frf_plots import bode
from rotorbeam.report.machine_figures import pedestal_figure, sensitivity_figure
from rotorbeam.report.records import ReportData
from rotorbeam.static_plots import static_line_figure
from rotorbeam.torsion.plotting import interference_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

T = TypeVar("T")

__all__ = ["FigureSpec", "figure_specs", "render", "titles"]


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes
    ----------
    key : str
        File stem in ``figures/`` (``<key>.png``, ``<key>.svg``).
    section : str
        HTML id of the section that shows it.
    caption : str
        What it shows.
    data : tuple of str
        Files in ``data/`` with the numbers drawn.
    cost : float
        Drawing time (PNG and SVG), s, measured on the paper's rotor: the drawing
        processes take the costliest first.
    """

    key: str
    section: str
    caption: str
    data: tuple[str, ...]
    cost: float


def _peaks(data: ReportData, position: int, direction: str = "forward"):
    return [(p.speed, p.amplitude) for p in data.peaks_at(position, direction)]


def _units(data: ReportData):
    """The report's display units (those of its tables)."""
    return data.options.units


def _columns(data: ReportData, kind: str) -> list[int]:
    return [i for i, p in enumerate(data.positions) if p.kind == kind]


def _bode(data: ReportData, kind: str):
    columns = _columns(data, kind)
    return plotting.bode_figure(
        data.forward,
        [data.positions[i].label for i in columns],
        columns=columns,
        peaks=[_peaks(data, i) for i in columns],
        critical_speeds=data.critical.forward,
        operating_range=data.options.operating_range,
        title=f"unbalance response at the {kind}s ("
        + ("forward whirl" if data.rotor.isotropic else "semi-major axis of the orbits")
        + "); dotted: critical speeds",
        units=_units(data),
    )


def titles(data: ReportData) -> list[str]:
    """Panel titles near each forward critical speed, in the display speed unit:
    ``F1: at the critical speed 440.297 rad/s`` (undamped: the speed used)."""
    units = _units(data)

    def speed(value: float) -> str:
        return f"{float(units.speed_value(value)):.6g}"

    if data.damped:
        return [
            f"F{n.mode}: at the critical speed {speed(n.speed)} {units.speed}" for n in data.near
        ]
    return [
        f"F{n.mode}: {speed(n.speed)} {units.speed} ({n.speed / n.critical_speed:g} x "
        f"{speed(n.critical_speed)})"
        for n in data.near
    ]


def orbit_places(data: ReportData) -> list[tuple[str, float]]:
    """Where the orbits are drawn: one place per axial position (a disk and a bearing
    at one x share one orbit: ``"disk 2, bearing 1"``), in the order of the positions."""
    places: list[tuple[list[str], float]] = []
    tolerance = 1e-9 * max(data.rotor.length, 1.0)
    for position in data.positions:
        for labels, x in places:
            if abs(x - position.x) <= tolerance:
                labels.append(position.label)
                break
        else:
            places.append(([position.label], position.x))
    return [(", ".join(labels), x) for labels, x in places]


def _orbits(data: ReportData):
    """Orbits at every disk and bearing near each forward critical speed and at the ends
    of the operating range."""
    units = _units(data)
    responses = [n.response for n in data.near]
    shown = titles(data)
    rows = [0] * len(responses)
    if data.operating is not None:
        for k, speed in enumerate(data.operating.speed):
            responses.append(data.operating)
            shown.append(f"operating range: {float(units.speed_value(speed)):.6g} {units.speed}")
            rows.append(k)
    return plotting.orbit_figure(responses, shown, orbit_places(data), rows=rows, units=units)


def given(value: T | None) -> T:
    """A result a figure draws: :func:`figure_specs` lists the figure only when it is there."""
    if value is None:
        raise RotorbeamError("this report has no such result to draw")
    return value


def _build(key: str) -> Callable[[ReportData], Figure]:
    if key == "static_line":
        return lambda d: static_line_figure(given(d.static))
    if key.startswith("frf_"):  # the [[frf]] entries' Bode plots
        return lambda d: bode(d.frfs[int(key[4:]) - 1])

    if key in ("sensitivity", "pedestal_response"):
        if key == "sensitivity":
            return lambda d: sensitivity_figure(d.magnetic, units=_units(d))
        return lambda d: pedestal_figure(given(d.pedestals), units=_units(d))
    if key == "interference":
        return lambda d: interference_figure(given(d.interference), units=_units(d))

    labels = lambda d: [p.label for p in d.positions]  # noqa: E731
    builders: dict[str, Callable[[ReportData], Figure]] = {
        "rotor": lambda d: plotting.rotor_figure(d.rotor),
        # The log decrements are in the stability plot.
        "campbell": lambda d: plotting.campbell_figure(
            d.campbell, operating_range=d.options.operating_range, log_dec=False, units=_units(d)
        ),
        "stability": lambda d: plotting.stability_figure(
            d.campbell, operating_range=d.options.operating_range, units=_units(d)
        ),
        "bearing_coefficients": lambda d: plotting.bearing_coefficients_figure(
            d.rotor.bearings, speed_range=d.options.speed_range, units=_units(d)
        ),
        "orbits": _orbits,
        "bode_disks": lambda d: _bode(d, "disk"),
        "bode_bearings": lambda d: _bode(d, "bearing"),
        "response_db": lambda d: plotting.response_db_figure(
            d.forward,
            d.backward if d.rotor.isotropic else None,  # else a copy of the forward one
            labels(d),
            peaks=[
                {"forward": _peaks(d, i), "backward": _peaks(d, i, "backward")}
                for i in range(len(d.positions))
            ],
            operating_range=d.options.operating_range,
            units=_units(d),
        ),
        "polar": lambda d: plotting.polar_figure(
            d.forward,
            labels(d),
            peaks=[_peaks(d, i) for i in range(len(d.positions))],
            units=_units(d),
        ),
        "shaft_response": lambda d: plotting.shaft_response_figure(
            [n.response for n in d.near], titles(d), d.rotor, units=_units(d)
        ),
        "mode_shapes": lambda d: plotting.mode_shapes_figure(d.modes, d.rotor, units=_units(d)),
        "api684_map": lambda d: plotting.critical_speed_map_figure(
            given(given(d.assessment).critical_map),
            d.rotor.bearings,
            operating_range=(given(d.rotor.machine).min_speed, given(d.rotor.machine).mcs),
            units=_units(d),
        ),
        "api684_level1": lambda d: plotting.level1_figure(
            given(given(d.assessment).stability), units=_units(d)
        ),
        "stresses": lambda d: plotting.stress_figure(
            [n.stress for n in d.near],
            titles(d),
            d.rotor,
            allowable=d.options.allowable_stress,
        ),
    }
    return builders[key]


#: The report's figures, by key: section, caption, data files and relative drawing cost.
#: :func:`figure_specs` picks those a report has (:func:`_shown`), in this order.
FIGURES: dict[str, FigureSpec] = {
    "rotor": FigureSpec(
        "rotor",
        "model",
        "The rotor drawn to scale: shaft segments, disks (D), bearings (B) and the "
        "solver's stations. Disks are drawn as uniform disks with their mass and "
        "polar moment of inertia.",
        ("segments.csv", "disks.csv", "bearings.csv", "stations.csv", "model.toml"),
        0.2,
    ),
    "bearing_coefficients": FigureSpec(
        "bearing_coefficients",
        "model",
        "Coefficients of the speed-dependent bearings: stiffness and damping matrix "
        "entries over spin speed, the table's rows as markers and the monotone cubic "
        "(PCHIP) interpolation the analyses use between them; outside the table the "
        "end rows are held.",
        ("bearings.csv",),
        0.7,
    ),
    "pedestal_response": FigureSpec(
        "pedestal_response",
        "pedestals",
        "The pedestals' response to the unbalance: the semi-major axis of each "
        "pedestal's orbit over spin speed (log scale).",
        ("pedestals.csv",),
        0.3,
    ),
    "campbell": FigureSpec(
        "campbell",
        "campbell",
        "Campbell diagram: whirl frequencies of the forward (F) and backward (B) branches "
        "over spin speed, the synchronous 1X line and the critical speeds where they "
        "cross it. The line style gives each branch's whirl direction at every speed "
        "(solid forward, dashed backward, dotted with diamonds mixed); red dots mark "
        "speeds where a branch is unstable.",
        ("campbell.csv", "campbell_crossings.csv"),
        0.4,
    ),
    "stability": FigureSpec(
        "stability",
        "campbell",
        "Stability: the logarithmic decrement of each branch over spin speed. Below 0 "
        "(red band) a branch grows: unstable, red dots. The dash-dotted line is API 684's "
        "minimum log decrement 0.1.",
        ("campbell.csv",),
        0.35,
    ),
    "bode_disks": FigureSpec(
        "bode_disks",
        "response",
        "Bode plot of the unbalance response at the disks: amplitude |W| and "
        "phase over spin speed, resonance peaks marked.",
        ("response_forward.csv", "peaks.csv"),
        0.75,
    ),
    "bode_bearings": FigureSpec(
        "bode_bearings",
        "response",
        "Bode plot of the unbalance response at the bearings.",
        ("response_forward.csv", "peaks.csv"),
        0.65,
    ),
    "response_db": FigureSpec(
        "response_db",
        "response",
        "The response in the paper's decibels, 20 log10(|W| / max |W|), at every disk "
        "and bearing: forward whirl (the unbalance response) and backward whirl under "
        "the same loads (the paper's Figs. 5-6).",
        ("response_forward.csv", "response_backward.csv", "peaks.csv"),
        0.7,
    ),
    "polar": FigureSpec(
        "polar",
        "response",
        "Polar plot of the unbalance response W at every disk and bearing: each loop "
        "is a resonance, traced as the speed rises.",
        ("response_forward.csv", "peaks.csv"),
        0.65,
    ),
    "orbits": FigureSpec(
        "orbits",
        "response",
        "Orbits of the shaft's centre at every disk and bearing near each forward "
        "critical speed{operating}: the ellipse traced over one revolution, on equal "
        "axes (each panel its own scale). The dot is the position at t = 0, the arrow "
        "the direction of motion (blue forward whirl, red backward), the dashed line the "
        "major axis. "
        "Isotropic supports give circles.",
        ("orbits.csv",),
        1.2,
    ),
    "shaft_response": FigureSpec(
        "shaft_response",
        "shaft",
        "Deflection along the shaft near each forward critical speed (the paper's "
        "Figs. 8-11): the orbit radius |W| and its two components.",
        ("shaft_response.csv",),
        0.55,
    ),
    "mode_shapes": FigureSpec(
        "mode_shapes",
        "shaft",
        "Whirling mode shapes at the critical speeds (the paper's Figs. 14-15), forward "
        "and backward mode of each order together.",
        ("mode_shapes.csv",),
        0.55,
    ),
    "stresses": FigureSpec(
        "stresses",
        "stresses",
        "Stress amplitudes along the shaft near each forward critical speed (the "
        "paper's Figs. 12-13): reduced (von Mises), bending and shear.",
        ("stresses.csv", "max_stress.csv"),
        0.5,
    ),
    "sensitivity": FigureSpec(
        "sensitivity",
        "magnetic",
        "Sensitivity functions |S| = |1 / (1 + L)| of the magnetic bearings' control "
        "loops over frequency, at rest and at the top of the operating range, each "
        "peak marked; the dotted lines are ISO 14839-3's zone limits (A below 3, B "
        "below 4, C below 5, D beyond).",
        ("magnetic_bearings.csv",),
        0.3,
    ),
    "interference": FigureSpec(
        "interference",
        "torsion",
        "Torsional interference diagram: the torsional natural frequencies "
        "(horizontal lines) against the spin speed, the 1x and 2x orders (dashed), "
        "their intersections (dots), the operating range (green band) and API's "
        "10 % margins around it (pale band).",
        ("interference.csv", "torsional_interference.csv"),
        0.3,
    ),
    "api684_map": FigureSpec(
        "api684_map",
        "api684",
        "Undamped critical speed map (API 684 2.2): the forward undamped critical "
        "speeds against a support stiffness applied to every bearing (isotropic, no "
        "damping), with the bearings' own direct stiffness over speed drawn on the "
        "same axes (dashed kyy, dotted kzz; a constant bearing as a vertical line) "
        "and their intersections, the expected critical speeds (red dots). The "
        "band is the operating range.",
        ("api684_machine.csv",),
        0.5,
    ),
    "api684_level1": FigureSpec(
        "api684_level1",
        "api684",
        "Level I stability (API 617 6.8.5): the log decrement of the first forward "
        "mode at the MCS against the cross-coupled stiffness Q at the stages "
        "(k_yz = +Q, k_zy = -Q, shared as the stages' q_A), from 0 to 10 Q_A; Q_0 "
        "(where it crosses 0) is root-found on the exact log decrement.",
        ("api684_mode_1.csv",),
        0.3,
    ),
    "static_line": FigureSpec(
        "static_line",
        "static",
        "The static line under gravity on the supports (with their offsets): "
        "deflection, bending moment and bending stress along the shaft; the "
        "bearings dotted, their static loads in the legend.",
        ("static_reactions.csv",),
        0.4,
    ),
}
#: The response in decibels on anisotropic supports: one response, no backward copy.
RESPONSE_DB_ANISOTROPIC = FigureSpec(
    "response_db",
    "response",
    "The unbalance response in the paper's decibels, 20 log10(|W| / max |W|), at "
    "every disk and bearing. On anisotropic supports there is one response, whose "
    "orbits carry both whirl components: its forward and backward circular "
    "components |A| and |B| are in the Bode plots and response_forward.csv; no "
    "separate backward-whirl response is drawn.",
    ("response_forward.csv", "peaks.csv"),
    0.7,
)


def _shown(data: ReportData) -> dict[str, bool]:
    """Which of :data:`FIGURES` this report has: the response over speed whenever the
    rotor is unbalanced; along the shaft (and its stresses) near a forward critical speed
    only where one lies in the speed range."""
    unbalanced, near, assessment = data.has_unbalance, bool(data.near), data.assessment
    return {
        "rotor": True,
        "bearing_coefficients": any(b.tabulated for b in data.rotor.bearings),
        "pedestal_response": data.pedestals is not None,
        "campbell": True,
        "stability": True,
        "bode_disks": unbalanced and bool(_columns(data, "disk")),
        "bode_bearings": unbalanced,
        "response_db": unbalanced,
        "polar": unbalanced,
        "orbits": unbalanced and bool(data.near or data.operating),
        "shaft_response": unbalanced and near,
        "mode_shapes": True,
        "stresses": unbalanced and near,
        "sensitivity": bool(data.magnetic),
        "interference": data.interference is not None,
        "api684_map": assessment is not None and assessment.critical_map is not None,
        "api684_level1": assessment is not None and assessment.stability is not None,
        "static_line": data.static is not None,
    }


def _spec(data: ReportData, key: str) -> FigureSpec:
    """The figure ``key`` of this report: :data:`FIGURES`' entry, told for its data."""
    spec = FIGURES[key]
    if key == "response_db" and not data.rotor.isotropic:
        return RESPONSE_DB_ANISOTROPIC
    if key == "orbits":
        operating = " and at the ends of the operating range" if data.operating else ""
        return replace(spec, caption=spec.caption.format(operating=operating))
    if key == "api684_level1" and data.assessment is not None and not data.assessment.modes:
        # Its table is mode 1's; a machine with no mode below the top speed (e.g.
        # overdamped rigid-body modes) has only the machine's.
        return replace(spec, data=("api684_machine.csv",))
    return spec


def _frf_spec(number: int, result: FrequencyResponse, units: DisplayUnits) -> FigureSpec:
    """The Bode plot of the report's ``[[frf]]`` entry ``number`` (from 1), its spin
    speed in the report's ``units``."""
    source = result.inputs[0]
    return FigureSpec(
        f"frf_{number}",
        "frf",
        f"Frequency response {number}: {result.quantity} for a unit {source.kind} in "
        f"{source.direction} at x = {source.x:g} m, the rotor spinning at "
        f"{units.speed_text(result.speed)}; magnitude (log scale) and phase over the "
        "excitation frequency.",
        ("frf_peaks.csv",),
        0.4,
    )


def figure_specs(data: ReportData) -> list[FigureSpec]:
    """The figures this report has, in reading order."""
    specs = [_spec(data, key) for key, shown in _shown(data).items() if shown]
    units = data.options.units
    return specs + [_frf_spec(n, result, units) for n, result in enumerate(data.frfs, start=1)]


def render(data: ReportData, key: str, folder: Path, formats: Sequence[str]) -> list[Path]:
    """Draw the figure ``key`` and write it into ``folder``; returns the files."""
    figure = _build(key)(data)
    return plotting.save_figure(figure, folder / key, formats)
