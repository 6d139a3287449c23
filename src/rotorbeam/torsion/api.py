"""The entry points: ``rb.torsional(model)``, ``rb.axial(model)`` on a shaft or a train.

``model`` is a :class:`~rotorbeam.model.Rotor`, a
:class:`~rotorbeam.torsion.shaft.Shaft`, a :class:`~rotorbeam.torsion.train.Train`,
or the path of a model file or of a train file (one with a ``[train]`` table).
"""

from __future__ import annotations

from pathlib import Path

from rotorbeam.errors import RotorbeamError
from rotorbeam.model import Rotor
from rotorbeam.torsion.natural import NaturalFrequencies, natural_frequencies
from rotorbeam.torsion.network import Network, network
from rotorbeam.torsion.shaft import Shaft, parse_shaft, read_toml
from rotorbeam.torsion.train import Train, parse_train

__all__ = ["Model", "load", "as_train", "as_network", "torsional", "axial"]

Model = Rotor | Shaft | Train | str | Path


def load(path: str | Path) -> Shaft | Train:
    """A model file as a :class:`Shaft`, or a train file as a :class:`Train`."""
    path = Path(path)
    data = read_toml(path)
    if "train" in data:
        return parse_train(data, base=path.parent)
    return parse_shaft(data, base=path.parent)


def as_train(model: Model) -> Train:
    """Any accepted model as a :class:`Train` (a single shaft is a train of one)."""
    if isinstance(model, str | Path):
        model = load(model)
    if isinstance(model, Rotor):
        model = Shaft.from_rotor(model)
    if isinstance(model, Shaft):
        return Train(shafts=(model,), name=model.name)
    if isinstance(model, Train):
        return model
    raise RotorbeamError(
        f"model: expected a Rotor, Shaft, Train or the path of a model or train file, "
        f"got {type(model).__name__}"
    )


def as_network(model: Model, kind: str) -> tuple[Train, Network]:
    """The train and its :class:`Network` for ``kind`` (``"torsional"`` or ``"axial"``)."""
    train = as_train(model)
    if kind == "axial" and len(train.shafts) > 1:
        raise RotorbeamError(
            "axial vibration is analysed shaft by shaft: give one model (couplings and gear "
            "meshes of a train carry torque, not an axial force, here)"
        )
    return train, network(train.shafts, train.links(), kind=kind)


def torsional(model: Model, count: int = 4, *, resolution: int = 400) -> NaturalFrequencies:
    """The ``count`` lowest elastic torsional natural frequencies and mode shapes.

    Parameters
    ----------
    model : Rotor, Shaft, Train, str or Path
        A shaft or a train (module doc); bearings are not needed: only the supports'
        ``kt`` restrain torsion.
    count : int
        How many elastic natural frequencies.
    resolution : int
        About how many positions per shaft for the mode shapes.

    Returns
    -------
    NaturalFrequencies
        Frequencies in rad/s, shapes (angle, largest 1) and internal torque; the
        rigid-body mode apart.
    """
    train, net = as_network(model, "torsional")
    return natural_frequencies(
        net, count, resolution=resolution, names=_names(train), units=train.units
    )


def axial(model: Model, count: int = 4, *, resolution: int = 400) -> NaturalFrequencies:
    """The ``count`` lowest elastic axial natural frequencies and mode shapes.

    As :func:`torsional` with ``E A``, ``rho A``, the disks' masses and the thrust
    bearings (``kx``, ``cx``); one shaft only.
    """
    train, net = as_network(model, "axial")
    return natural_frequencies(
        net, count, resolution=resolution, names=_names(train), units=train.units
    )


def _names(train: Train) -> tuple[str, ...]:
    return tuple(s.name or f"shaft {i}" for i, s in enumerate(train.shafts, start=1))
