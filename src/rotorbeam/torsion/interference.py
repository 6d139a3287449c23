"""The torsional interference diagram: natural frequencies against the train's speed,
the excitation orders, their intersections and the API separation margins.

Torsional natural frequencies do not change with speed, so each is a horizontal line
over the speed of shaft 1; each excitation is a ray ``frequency = factor x speed of
shaft 1``: the 1x and 2x of every shaft (``factor`` = the shaft's speed ratio, from the
gear meshes), the mesh frequency of every gear with ``teeth`` (teeth of a wheel x its
shaft's speed) and any order the user lists (of shaft 1's speed, or of a named
shaft's). An intersection is where a ray meets a natural frequency.

API 617 (and 684 for torsion) asks every natural frequency to be at least 10 % away
from every excitation frequency over the operating speed range ``[min, max]``: with
``f_low = factor min`` and ``f_high = factor max`` the margin of a natural frequency
``omega_n`` is ``omega_n / f_high - 1`` above the band, ``1 - omega_n / f_low`` below it
and negative inside it (minus the distance to the nearer end, over it); it passes at
0.10 or more.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from rotorbeam.display import DisplayUnits
from rotorbeam.errors import RotorbeamError
from rotorbeam.results.tabular import DataSpec, Tabular, Variable
from rotorbeam.torsion.api import Model, as_network, as_train
from rotorbeam.torsion.natural import natural_frequencies
from rotorbeam.torsion.plotting import interference_figure

__all__ = ["InterferenceDiagram", "interference_diagram", "REQUIRED_MARGIN"]

#: API separation margin of a torsional natural frequency from an excitation.
REQUIRED_MARGIN = 0.10


@dataclass(frozen=True, repr=False)
class InterferenceDiagram(Tabular):
    """Natural frequencies, excitation rays, intersections and separation margins.

    Attributes
    ----------
    speed : ndarray, shape (S,)
        Speeds of shaft 1 the diagram spans, rad/s.
    frequency : ndarray, shape (N,)
        Elastic torsional natural frequencies, rad/s.
    labels : tuple of str
        Each excitation: ``"1x motor"``, ``"mesh gears[1] (87 teeth on pinion)"``.
    factor : ndarray, shape (E,)
        Excitation frequency over the speed of shaft 1.
    intersection_speed, intersection_frequency : ndarray, shape (I,)
        Where a ray meets a natural frequency inside the speed span, rad/s.
    intersection_mode, intersection_excitation : ndarray of int, shape (I,)
        Which mode and which excitation, numbered from 1.
    operating_range : (float, float) or None
        Operating speed range of shaft 1, rad/s.
    margin : ndarray, shape (E, N) or None
        Separation margins (module doc); ``None`` without an operating range.
    names : tuple of str
        The shafts' names.
    units : DisplayUnits
    """

    speed: np.ndarray
    frequency: np.ndarray
    labels: tuple[str, ...]
    factor: np.ndarray
    intersection_speed: np.ndarray
    intersection_frequency: np.ndarray
    intersection_mode: np.ndarray
    intersection_excitation: np.ndarray
    operating_range: tuple[float, float] | None
    margin: np.ndarray | None
    names: tuple[str, ...] = ()
    units: DisplayUnits = field(default_factory=DisplayUnits)
    warnings: tuple[str, ...] = ()

    @property
    def passes(self) -> np.ndarray | None:
        """Margin >= 10 % for each (excitation, mode), or None without an operating range."""
        return None if self.margin is None else self.margin >= REQUIRED_MARGIN

    def _data(self) -> DataSpec:
        coords = {
            "excitation": Variable(
                ("excitation",), np.arange(1, len(self.labels) + 1), "1", "excitation number"
            ),
            "label": Variable(("excitation",), np.array(self.labels, dtype=object), "", "what"),
            "mode": Variable(("mode",), np.arange(1, self.frequency.size + 1), "1", "mode"),
            "intersection": Variable(
                ("intersection",),
                np.arange(1, self.intersection_speed.size + 1),
                "1",
                "intersection number",
            ),
        }
        data = {
            "factor": Variable(("excitation",), self.factor, "1", "frequency / speed of shaft 1"),
            "frequency": Variable(("mode",), self.frequency, "rad/s", "natural frequency"),
            "intersection_speed": Variable(
                ("intersection",), self.intersection_speed, "rad/s", "speed of shaft 1"
            ),
            "intersection_frequency": Variable(
                ("intersection",), self.intersection_frequency, "rad/s", "frequency"
            ),
            "intersection_mode": Variable(("intersection",), self.intersection_mode, "1", "mode"),
            "intersection_excitation": Variable(
                ("intersection",), self.intersection_excitation, "1", "excitation"
            ),
        }
        if self.margin is not None:
            data["margin"] = Variable(
                ("excitation", "mode"), self.margin, "1", "API separation margin"
            )
        attrs: dict[str, object] = {"required_margin": REQUIRED_MARGIN}
        if self.operating_range is not None:
            attrs["operating_min"], attrs["operating_max"] = self.operating_range
        failing = 0 if self.margin is None else int(np.sum(self.margin < REQUIRED_MARGIN))
        return DataSpec(
            title="torsional interference diagram",
            dims=("excitation", "mode"),
            coords=coords,
            data=data,
            attrs=attrs,
            attr_units={"required_margin": "1", "operating_min": "rad/s", "operating_max": "rad/s"},
            headline=(
                f"{self.intersection_speed.size} intersections; "
                + ("no operating range" if self.margin is None else f"{failing} margins < 10 %")
            ),
        )

    def plot(self, *, units: DisplayUnits | None = None):
        """The diagram (:func:`rotorbeam.torsion.plotting.interference_figure`)."""

        return interference_figure(self, units=units)


def margins(
    frequency: np.ndarray, factor: np.ndarray, operating_range: tuple[float, float]
) -> np.ndarray:
    """Separation margins (module doc), shape (E, N)."""
    low = factor[:, None] * operating_range[0]
    high = factor[:, None] * operating_range[1]
    w = frequency[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        above = w / high - 1.0
        below = np.where(low > 0, 1.0 - w / low, -np.inf)
        inside = -np.minimum(w - low, high - w) / w
    return np.where(w >= high, above, np.where(w <= low, below, inside))


def interference_diagram(
    model: Model,
    *,
    count: int = 6,
    speeds: Sequence[float] | None = None,
    orders: Sequence[float | tuple[int, float]] = (),
    operating_range: tuple[float, float] | None = None,
    harmonics: Sequence[float] = (1.0, 2.0),
) -> InterferenceDiagram:
    """The interference diagram of a shaft or train.

    Parameters
    ----------
    model : Rotor, Shaft, Train, str or Path
    count : int
        How many natural frequencies.
    speeds : (float, float) or None
        Speed span of shaft 1, rad/s; default 0 to 1.2 x the operating maximum (or to
        the speed where the highest 1x ray meets the highest frequency).
    orders : sequence of float or (int, float)
        More excitations: an order of shaft 1's speed, or ``(shaft, order)``.
    operating_range : (float, float) or None
        Of shaft 1, rad/s; default the train's (``[train] operating_range``, a model's
        ``[machine]`` or ``[analysis] operating_range``).
    harmonics : sequence of float
        The orders drawn for every shaft (1x and 2x).

    Returns
    -------
    InterferenceDiagram
    """
    train = as_train(model)
    _, net = as_network(train, "torsional")
    result = natural_frequencies(net, count, resolution=2, names=(), units=train.units)
    ratio = np.abs(net.speed_factor())
    names = tuple(s.name or f"shaft {i}" for i, s in enumerate(train.shafts, start=1))
    labels, factor = [], []
    for s, name in enumerate(names):
        for h in harmonics:
            labels.append(f"{h:g}x {name}")
            factor.append(h * ratio[s])
    for number, gear in enumerate(train.gears, start=1):
        order = gear.mesh_order
        if order is not None:
            first = gear.shafts[0] - 1
            labels.append(f"mesh gears[{number}] ({order:g}x {names[first]})")
            factor.append(order * ratio[first])
    for number, item in enumerate(orders, start=1):
        shaft, value = (1, item) if isinstance(item, int | float) else item
        if not 1 <= int(shaft) <= len(names):
            raise RotorbeamError(f"orders[{number}]: shaft {shaft!r} is not a shaft of the train")
        if not (isinstance(value, int | float) and value > 0):
            raise RotorbeamError(f"orders[{number}] = {value!r}: must be a number > 0")
        labels.append(f"{value:g}x {names[int(shaft) - 1]}")
        factor.append(float(value) * ratio[int(shaft) - 1])
    factor_ = np.asarray(factor)
    operating = operating_range if operating_range is not None else train.operating_range
    if speeds is None:
        top = 1.2 * operating[1] if operating else result.frequency[-1] / factor_.min() * 1.1
        span = (0.0, float(top))
    else:
        span = (float(speeds[0]), float(speeds[1]))
        if not 0.0 <= span[0] < span[1]:
            raise RotorbeamError(f"speeds = {list(speeds)!r}: needs 0 <= min < max (rad/s)")
    speed = np.linspace(span[0], span[1], 201)
    hit = result.frequency[None, :] / factor_[:, None]  # (E, N) speed of each intersection
    inside = (hit >= span[0]) & (hit <= span[1])
    excitation, mode = np.nonzero(inside)
    return InterferenceDiagram(
        speed=speed,
        frequency=result.frequency,
        labels=tuple(labels),
        factor=factor_,
        intersection_speed=hit[excitation, mode],
        intersection_frequency=result.frequency[mode],
        intersection_mode=mode + 1,
        intersection_excitation=excitation + 1,
        operating_range=operating,
        margin=None if operating is None else margins(result.frequency, factor_, operating),
        names=names,
        units=train.display_units,
    )
