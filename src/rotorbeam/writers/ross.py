"""Write a rotorbeam model as a ROSS rotor file that ROSS 3.1.0's ``Rotor.load`` reads.

The file has the layout of ``ross.Rotor.save`` (:mod:`rotorbeam.readers.ross` reads it
back): ``ross_version = "3.1.0"``, an empty ``[parameters]`` table, one
``ShaftElement`` table per finite element (a segment's layers as further elements
with the same node number ``n``, ROSS's way), ``DiskElement`` s, and
``BearingElement`` s (``SealElement`` s for supports named ``Seal...``) at the nodes.
rotorbeam's axes ``y``, ``z``, ``x`` are ROSS's ``x`` (horizontal), ``y`` (vertical),
``z`` (axial): ``kyy, kyz, kzy, kzz`` are written as ``kxx, kxy, kyx, kyy`` (``c``
and ``m`` alike), a speed table as ROSS's rotor ``speed`` axis.

**The mesh.** ROSS is a finite-element code, so each field of the model (the uniform
piece between two stations: segment ends, disks, bearings) is cut into equal
elements. By default each field's elements are sized by its bending wavenumber ``k``
at the highest root checked (``k h <= c``, ``c`` halved) until the lowest ``modes``
whirl roots of the finite-element model at ``spin`` agree with rotorbeam's exact
roots to ``tolerance`` (relative). rotorbeam's FE reference (:mod:`rotorbeam.fem`)
uses the element ROSS uses (Timoshenko, static shape functions, consistent mass),
so its error on the mesh is the error ROSS's model of the file has (the opt-in
check ``tools/ross_crosscheck.py`` measures ROSS's); ``elements_per_segment`` sets
the mesh instead (each segment's elements shared out among its fields by length).

The thrust terms ``kx``, ``cx`` are written as ROSS's axial ``kzz``, ``czz``. Not
carried, by name: a rigid support (ROSS has none: refused), a torsional support ``kt``,
``ct`` (ROSS's bearings have none: warned), a disk's unbalance
(ROSS takes it when an analysis is run: warned), a given shear coefficient that is
neither Cowper's nor Hutchinson's for the section (ROSS computes its own: warned).
A mass-only layer is written as an element of a material with ``E = G = 1000 Pa``
(ROSS has no mass-only element; XLTRC2-style models use 1 psi): its stiffness is
below 1e-7 of a steel section's, as the warning says.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotorbeam.analysis.search import field_wavenumbers
from rotorbeam.analysis.whirl import whirl_frequencies
from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.fem import fe_model, whirl_eigenvalues
from rotorbeam.layout import Layout, layout
from rotorbeam.model import Bearing, Material, Rotor, Segment, cowper_shear_coefficient
from rotorbeam.readers.ross import AXES, ROSS_FORMAT, ross_shear_coefficient

__all__ = ["RossExport", "MASS_ONLY_MODULUS", "check_speed", "ross_text", "write_ross"]

#: Young's and shear modulus of a mass-only layer's material in the file, Pa.
MASS_ONLY_MODULUS = 1000.0
#: The first bound on (wavenumber x element length) of the mesh search, and how many
#: times it is halved at most (the FE error falls like h^2: 1/4 a halving).
_FIRST_KH, _HALVINGS = 0.8, 8


@dataclass(frozen=True)
class RossExport:
    """A ROSS rotor file written from a model.

    Attributes
    ----------
    text : str
        The file (TOML).
    nodes : ndarray
        Axial positions of its nodes, m.
    elements_per_field : ndarray of int
        Elements of each field of the model's layout.
    fe_error : float or None
        Largest relative difference between the lowest roots of the finite-element
        model of this mesh and the exact ones (``None`` with ``elements_per_segment``).
    warnings : tuple of str
        What the file does not carry (also issued by :func:`write_ross`).
    """

    text: str
    nodes: np.ndarray
    elements_per_field: np.ndarray
    fe_error: float | None
    warnings: tuple[str, ...]


def _quoted(key: str) -> str:
    return '"' + key.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise RotorbeamError(f"cannot write {value!r} to a ROSS file")
        return repr(value)
    if isinstance(value, str):
        return _quoted(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r}")


def _roots(rotor: Rotor, spin: float, modes: int) -> np.ndarray:
    """The lowest exact roots, every one with ``Re omega > 0`` (a backward root
    ``omega`` of the isotropic form as the ``-conj(omega)`` of the same motion)."""
    whirl = whirl_frequencies(rotor, spin, count=modes)
    sets = [whirl.forward, whirl.backward, whirl.mixed, whirl.planar]
    roots = np.concatenate([s.eigenvalue for s in sets if s is not None])
    return np.where(roots.real < 0, -np.conj(roots), roots)


def _mesh_error(rotor: Rotor, counts: np.ndarray, exact: np.ndarray, spin: float) -> float:
    """Largest relative distance of an exact root from the FE roots of the mesh."""
    lay = layout(rotor)
    model = fe_model(lay, elements_per_field=1, max_element_length=lay.length / counts * 1.000001)
    fe = whirl_eigenvalues(model, spin, count=2 * len(exact) + 4).omega
    fe = np.where(fe.real < 0, -np.conj(fe), fe)
    return max(float(np.min(np.abs(fe - root)) / abs(root)) for root in exact)


def check_speed(rotor: Rotor) -> float:
    """The spin speed of the mesh check: 0, or inside every speed table (the largest
    first speed of the tables, if no table ends before it)."""
    tables = [b.speeds for b in rotor.bearings if b.speeds is not None]
    if not tables:
        return 0.0
    low, high = max(t[0] for t in tables), min(t[-1] for t in tables)
    return float(low if low <= high else tables[0][0])


def _shared_out(segment: np.ndarray, length: np.ndarray, total: int) -> np.ndarray:
    """Elements of each field: ``total`` a segment, shared out among its fields in
    proportion to their lengths (largest remainder, at least one a field), as
    ``tools/ross_runner.py`` meshes a segment."""
    counts = np.ones(len(length), dtype=int)
    for number in np.unique(segment):
        fields = np.flatnonzero(segment == number)
        if len(fields) >= total:
            continue
        share = total * length[fields] / length[fields].sum()
        whole = np.maximum(1, np.floor(share)).astype(int)
        left = total - whole.sum()
        order = np.argsort(-(share - whole), kind="stable")
        whole[order[: max(left, 0)]] += 1
        counts[fields] = whole
    return counts


def _counts(
    rotor: Rotor,
    elements_per_segment: int | None,
    tolerance: float,
    modes: int,
    spin: float,
    warned: list[str],
) -> tuple[np.ndarray, float | None]:
    lay = layout(rotor)
    if elements_per_segment is not None:
        if isinstance(elements_per_segment, bool) or not isinstance(elements_per_segment, int):
            raise RotorbeamError(f"elements_per_segment = {elements_per_segment!r}: an integer")
        if elements_per_segment < 1:
            raise RotorbeamError(f"elements_per_segment = {elements_per_segment!r}: must be >= 1")
        return _shared_out(lay.segment, lay.length, elements_per_segment), None
    with warnings.catch_warnings():
        # The check only sizes the mesh: an unstable mode is no concern of the file, and
        # a root found badly shows as a large FE error (refined, then warned below).
        warnings.simplefilter("ignore", RotorbeamWarning)
        return _refined(rotor, lay, tolerance, modes, spin, warned)


def _refined(
    rotor: Rotor, lay, tolerance: float, modes: int, spin: float, warned: list[str]
) -> tuple[np.ndarray, float]:
    exact = _roots(rotor, spin, modes)
    # Elements of each field sized by its bending wavenumber at the highest root:
    # k h <= c, c halved until the FE roots are within the tolerance.
    wavenumber = field_wavenumbers(lay, float(np.max(np.abs(exact))))
    c = _FIRST_KH
    for _ in range(_HALVINGS + 1):
        counts = np.maximum(1, np.ceil(wavenumber * lay.length / c * (1 - 1e-12))).astype(int)
        error = _mesh_error(rotor, counts, exact, spin)
        if error <= tolerance:
            return counts, error
        c /= 2.0
    warned.append(
        f"the finest mesh tried ({counts.sum()} elements) leaves an FE error of "
        f"{error:.2g} on the lowest {modes} modes, above the tolerance {tolerance:g}"
    )
    return counts, error


def _shear_method(
    where: str, material: Material, diameter: float, inner: float, given: float | None,
    warned: list[str],
) -> str:  # fmt: skip
    if given is None:
        return "cowper"
    ratio = inner / diameter
    for method in ("cowper", "hutchinson"):
        if abs(ross_shear_coefficient(material.nu, ratio, method) - given) <= 1e-12 * given:
            return method
    cowper = cowper_shear_coefficient(material.nu, ratio)
    warned.append(
        f"{where}.shear_coefficient = {given:g} is not carried: ROSS computes its own "
        f"(Cowper's, {cowper:.6g})"
    )
    return "cowper"


def _material_table(material: Material, name: str, mass_only: bool) -> list[str]:
    E = G = MASS_ONLY_MODULUS
    if not mass_only:
        E, G = material.E, material.G
    return [
        f"name = {_value(name)}",
        f"rho = {_value(material.rho)}",
        f"E = {_value(E)}",
        f"G_s = {_value(G)}",
        'color = "#525252"',
    ]


def _bearing_lines(bearing: Bearing, number: int, node: int, tag: str) -> list[str]:
    if bearing.rigid:
        raise RotorbeamError(
            f"bearings[{number}] (x = {bearing.x:g} m) is rigid (k = inf): ROSS has no rigid "
            "support; give it a finite stiffness",
            path=f"bearings[{number}].k",
        )
    speeds, matrices = bearing.table()  # (P,), (P, 3, 2, 2)
    entry = {
        "kyy": (0, 0, 0), "kyz": (0, 0, 1), "kzy": (0, 1, 0), "kzz": (0, 1, 1),
        "cyy": (1, 0, 0), "cyz": (1, 0, 1), "czy": (1, 1, 0), "czz": (1, 1, 1),
        "myy": (2, 0, 0), "myz": (2, 0, 1), "mzy": (2, 1, 0), "mzz": (2, 1, 1),
    }  # fmt: skip
    lines = [f"n = {node}"]
    for ross, key in AXES.items():
        column = [float(v) for v in matrices[(slice(None), *entry[key])]]
        lines.append(f"{ross} = {_value(column if bearing.tabulated else column[0])}")
    for ours, ross in (("kx", "kzz"), ("cx", "czz")):  # the thrust terms: ROSS's axial z
        value = float(getattr(bearing, ours, 0.0))
        if value != 0.0:
            if not math.isfinite(value):
                raise RotorbeamError(
                    f"bearings[{number}].{ours} = inf (a fixed thrust bearing): ROSS has no rigid "
                    "support; give it a finite stiffness",
                    path=f"bearings[{number}].{ours}",
                )
            lines.append(f"{ross} = {_value(value)}")
    if bearing.tabulated:
        lines.append(f"speed = {_value([float(v) for v in speeds])}")
    lines += [f"tag = {_value(tag)}", "scale_factor = 1"]
    return lines


def _mesh_nodes(lay: Layout, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nodes of the mesh, m, and the node of each station."""
    nodes = np.concatenate(
        [lay.x[i] + lay.length[i] * np.arange(c) / c for i, c in enumerate(counts)] + [lay.x[-1:]]
    )
    station_node = np.concatenate([[0], np.cumsum(counts)]).astype(int)
    nodes[station_node] = lay.x
    return nodes, station_node


def _material_name(
    names: dict[tuple[Material, bool], str], material: Material, mass_only: bool
) -> str:
    """The file's name of a material (added to ``names``, unique, on first use)."""
    if (material, mass_only) not in names:
        base = (material.name or "material") + ("_mass_only" if mass_only else "")
        taken = set(names.values())
        names[(material, mass_only)] = base if base not in taken else f"{base}_{len(names)}"
    return names[(material, mass_only)]


def _segment_sections(
    segment: Segment,
    number: int,
    shear: bool,
    methods: dict[tuple[int, int], str],
    warned: list[str],
) -> list[tuple[float, float, Material, bool, str]]:
    """The sections of segment ``number`` (the shaft, then its layers) as ROSS elements.

    Each is ``(diameter, inner diameter, material, mass only, shear method)``; the
    shear method of each is chosen once (``methods``), with its warnings.
    """
    sections: list[tuple[float, float, Material, bool, str]] = []
    key = (number, -1)
    if key not in methods:
        methods[key] = _shear_method(
            f"segments[{number}]", segment.material, segment.diameter,
            segment.inner_diameter, segment.shear_coefficient if shear else None, warned,
        )  # fmt: skip
    sections.append(
        (segment.diameter, segment.inner_diameter, segment.material, False, methods[key])
    )
    for i, layer in enumerate(segment.layers):
        key = (number, i)
        if key not in methods:
            methods[key] = _shear_method(
                f"segments[{number}].layers[{i + 1}]", layer.material, layer.diameter,
                layer.inner_diameter, layer.shear_coefficient if shear else None, warned,
            )  # fmt: skip
            if layer.mass_only:
                warned.append(
                    f"segments[{number}].layers[{i + 1}] is mass-only: written as an element "
                    f"of E = G = {MASS_ONLY_MODULUS:g} Pa (ROSS has no mass-only element)"
                )
        sections.append(
            (
                layer.diameter,
                layer.inner_diameter,
                layer.material,
                layer.mass_only,
                methods[key],
            )
        )
    return sections


def _shaft_elements(
    rotor: Rotor,
    lay: Layout,
    counts: np.ndarray,
    nodes: np.ndarray,
    station_node: np.ndarray,
    warned: list[str],
) -> tuple[list[list[str]], list[list[str]]]:
    """The ``ShaftElement`` tables of the mesh and their material tables."""
    shear = rotor.beam == "timoshenko"
    flags = [
        f"shear_effects = {_value(shear)}",
        f"rotary_inertia = {_value(rotor.beam != 'euler-bernoulli')}",
        f"gyroscopic = {_value(rotor.shaft_gyroscopic)}",
    ]
    names: dict[tuple[Material, bool], str] = {}
    shafts: list[list[str]] = []
    materials: list[list[str]] = []
    methods: dict[tuple[int, int], str] = {}
    for field, count in enumerate(counts):
        number = int(lay.segment[field]) + 1
        sections = _segment_sections(rotor.segments[number - 1], number, shear, methods, warned)
        for k in range(count):
            node = int(station_node[field]) + k
            length = float(nodes[node + 1] - nodes[node])
            for diameter, inner, material, mass_only, method in sections:
                tag = f"ShaftElement {len(shafts)}"
                name = _material_name(names, material, mass_only)
                shafts.append(
                    [
                        f"[{_quoted('ShaftElement_' + tag)}]",
                        f"L = {_value(length)}",
                        f"idl = {_value(inner)}",
                        f"odl = {_value(diameter)}",
                        f"idr = {_value(inner)}",
                        f"odr = {_value(diameter)}",
                        f"n = {node}",
                        "axial_force = 0",
                        "torque = 0",
                        *flags,
                        f"shear_method_calc = {_value(method)}",
                        f"tag = {_value(tag)}",
                    ]
                )
                materials.append(
                    [f"[{_quoted('ShaftElement_' + tag)}.material]"]
                    + _material_table(material, name, mass_only)
                )
    return shafts, materials


def _disk_elements(
    rotor: Rotor, lay: Layout, station_node: np.ndarray, warned: list[str]
) -> list[list[str]]:
    """The ``DiskElement`` tables, at the disks' stations (their unbalance warned)."""
    disks: list[list[str]] = []
    for number, disk in enumerate(rotor.disks, start=1):
        if disk.eccentricity != 0.0:
            warned.append(
                f"disks[{number}].eccentricity = {disk.eccentricity:g} m is not carried: ROSS "
                "takes the unbalance when an unbalance response is run"
            )
        node = int(station_node[int(np.argmin(np.abs(lay.x - disk.x)))])
        tag = f"Disk {number - 1}"
        disks.append(
            [
                f"[{_quoted('DiskElement_' + tag)}]",
                f"n = {node}",
                f"m = {_value(disk.mass)}",
                f"Id = {_value(disk.Jd)}",
                f"Ip = {_value(disk.Jp)}",
                f"tag = {_value(tag)}",
                "scale_factor = 1",
            ]
        )
    return disks


def _bearing_elements(
    rotor: Rotor, lay: Layout, station_node: np.ndarray, warned: list[str]
) -> list[list[str]]:
    """The ``BearingElement`` (``SealElement``) tables, with unique tags."""
    bearings: list[list[str]] = []
    tags = {f"Disk {number}" for number in range(len(rotor.disks))}  # ROSS: all tags unique
    for number, bearing in enumerate(rotor.bearings, start=1):
        seal = bearing.name.lower().startswith("seal")
        kind = "SealElement" if seal else "BearingElement"
        tag = bearing.name or f"Bearing {number - 1}"
        while tag in tags:
            tag = f"{tag} ({number})"
        tags.add(tag)
        node = int(station_node[int(np.argmin(np.abs(lay.x - bearing.x)))])
        for term in ("kt", "ct"):
            if getattr(bearing, term, 0.0) != 0.0:
                warned.append(
                    f"bearings[{number}].{term} (torsional support) is not carried: ROSS's "
                    "bearings have no torsional coefficient"
                )
        bearings.append(
            [f"[{_quoted(kind + '_' + tag)}]"] + _bearing_lines(bearing, number, node, tag)
        )
    return bearings


def _header(
    rotor: Rotor,
    source: str,
    elements: int,
    intervals: int,
    elements_per_segment: int | None,
    error: float | None,
    mesh_check: str,
    warned: list[str],
) -> list[str]:
    """The file's comment lines: where it comes from, the axes, the mesh, the warnings."""
    return [
        f"Written by rotorbeam for ROSS {ROSS_FORMAT}'s Rotor.load"
        + (f", from the model {source}" if source else "")
        + f" ({rotor.name!r})." * bool(rotor.name),
        "SI units. rotorbeam's y, z, x are ROSS's x (horizontal), y (vertical), z (axial): "
        "kyy, kyz, kzy, kzz -> kxx, kxy, kyx, kyy.",
        f"Mesh: {elements} shaft elements on {intervals} node intervals"
        + (
            f" (elements_per_segment = {elements_per_segment})."
            if error is None
            else f", refined until rotorbeam's FE model of this mesh is within {error:.2g} "
            + mesh_check
        ),
        *(f"Warning: {w}" for w in warned),
    ]


def ross_text(
    rotor: Rotor,
    *,
    elements_per_segment: int | None = None,
    tolerance: float = 1e-4,
    modes: int = 4,
    spin: float | None = None,
    source: str = "",
) -> RossExport:
    """The ROSS rotor file of ``rotor`` (see the module's docstring).

    Parameters
    ----------
    rotor : Rotor
        The model.
    elements_per_segment : int or None
        Elements of each segment; ``None`` refines the mesh until the FE error on the
        lowest ``modes`` roots at ``spin`` is below ``tolerance``.
    tolerance : float
        Relative FE error allowed on those roots.
    modes : int
        Forward and backward roots checked.
    spin : float or None
        Spin speed of the check, rad/s; ``None``: :func:`check_speed`.
    source : str
        The model file's name, for the header.
    """
    if not (isinstance(tolerance, int | float) and 0.0 < tolerance < 1.0):
        raise RotorbeamError(f"tolerance = {tolerance!r}: must lie in (0, 1) (relative)")
    if isinstance(modes, bool) or not isinstance(modes, int) or modes < 1:
        raise RotorbeamError(f"modes = {modes!r}: must be an integer >= 1")
    warned: list[str] = []
    spin = check_speed(rotor) if spin is None else float(spin)
    counts, error = _counts(rotor, elements_per_segment, tolerance, modes, spin, warned)
    lay = layout(rotor)
    nodes, station_node = _mesh_nodes(lay, counts)
    shafts, materials = _shaft_elements(rotor, lay, counts, nodes, station_node, warned)
    disks = _disk_elements(rotor, lay, station_node, warned)
    bearings = _bearing_elements(rotor, lay, station_node, warned)
    mesh_check = (
        f"(relative) of the exact lowest {modes} forward and backward roots at "
        f"{spin:g} rad/s (tolerance {tolerance:g})."
    )
    header = _header(
        rotor, source, len(shafts), len(nodes) - 1, elements_per_segment, error, mesh_check, warned
    )
    blocks = [[f"ross_version = {_value(ROSS_FORMAT)}"], ["[parameters]"]]
    blocks += shafts + disks + bearings + materials
    text = "\n".join(f"# {line}" for line in header) + "\n\n"
    text += "\n\n".join("\n".join(block) for block in blocks) + "\n"
    return RossExport(
        text=text,
        nodes=nodes,
        elements_per_field=counts,
        fe_error=error,
        warnings=tuple(warned),
    )


def write_ross(rotor: Rotor, path: str | Path, **options: object) -> RossExport:
    """Write :func:`ross_text` of ``rotor`` to ``path``; warn of what it does not carry.

    The file is written whole or not at all (nothing half-written on an error).
    """
    path = Path(path)
    export = ross_text(rotor, source=options.pop("source", ""), **options)  # type: ignore[arg-type]
    for message in export.warnings:
        warnings.warn(message, RotorbeamWarning, stacklevel=2)
    temporary = path.with_name(path.name + ".part")
    try:
        temporary.write_text(export.text, encoding="utf-8")
        temporary.replace(path)
    except OSError as error:
        temporary.unlink(missing_ok=True)
        raise RotorbeamError(f"{path}: cannot write the ROSS file ({error.strerror})") from None
    return export
