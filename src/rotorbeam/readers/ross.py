"""Read ROSS rotor files (``ross.Rotor.save`` TOML, the format of ROSS 3.1.0).

A ROSS file is a TOML document: ``ross_version``, a ``[parameters]`` table (the
``ross.Rotor`` arguments) and one table per element, named ``"<Class>_<tag>"``
(``["ShaftElement_ShaftElement 0"]``, ``["BearingElement_Bearing 0"]``), a shaft
element's material in its ``.material`` sub-table. :func:`read_ross` turns it into a
:class:`~rotorbeam.model.Rotor`, SI units as in the file:

- **shaft elements** (``L, idl, odl, idr, odr, n, material``): the elements are sorted
  by their node number ``n`` as ROSS sorts them and laid end to end; the first element
  with a node number is the segment, further elements with the same ``n`` are its
  **layers** (:class:`~rotorbeam.model.Layer`; ROSS adds their matrices, rotorbeam their
  ``E I``, ``k G S``, ``rho S`` and ``rho I``: docs/theory.md section 12). A tapered
  element (``idl != idr`` or ``odl != odr``) becomes ``taper_steps`` uniform segments of
  the diameters at their mid-lengths: a stated approximation (a warning and the model
  file's header), whose error falls as ``1 / taper_steps^2``. ROSS's shear coefficient
  (Cowper or Hutchinson, from the element's mean diameter ratio) is kept. The flags
  ``shear_effects``, ``rotary_inertia`` and ``gyroscopic`` must be the same on every
  element; they give the model's ``beam`` and ``shaft_gyroscopic``;
- **disks** (``n, m, Id, Ip``);
- **bearings and seals** (``BearingElement``, ``SealElement``): stiffness, damping and
  added mass, constant or over a rotor ``speed`` table (PCHIP between the speeds, as ROSS
  interpolates), with ROSS's axes mapped to rotorbeam's: ROSS's ``x`` (horizontal),
  ``y`` (vertical), ``z`` (axial) are rotorbeam's ``y``, ``z``, ``x`` (both frames
  right-handed, spin about the axial axis), so ``kxx, kxy, kyx, kyy`` become ``kyy,
  kyz, kzy, kzz`` (``c`` and ``m`` alike). ROSS's axial ``kzz``, ``czz`` become the
  thrust terms ``kx``, ``cx`` when constant (the axial analyses read them); a table of
  them, or an axial added mass ``mzz``, is warned and not carried.

Refused, by name: a point mass (in ROSS a ``PointMass`` has degrees of freedom of its
own, held by bearings linked to it through ``n_link``: a pedestal, which rotorbeam does
not model yet), any other element class (magnetic bearings, couplings, motors, fault
elements, classes rotorbeam does not know), a table over whirl ``frequency``, a bearing
linked to another node (``n_link``), shaft elements with axial force, torque or
proportional damping (``alpha``, ``beta``), rotor proportional or modal damping, and a
file of a ROSS version whose format has not been checked (``allow_version`` reads it
anyway, with a warning). Versions read: 3.1 (the format of 3.1.0) and 3.0 (ROSS 3.1.0
ships its ``compressor_example.toml`` marked ``3.0.0.dev0`` and loads it unchanged).

Where ROSS and rotorbeam differ on purpose: outside a speed table ROSS extrapolates
linearly from the end slopes; rotorbeam holds the end rows (and warns): keep analyses
inside the tables. A ROSS model is a finite-element mesh of these elements; rotorbeam
solves each element exactly, so the two agree to ROSS's mesh error.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rotorbeam.errors import RotorbeamError, RotorbeamWarning, field_path
from rotorbeam.model import BeamModel, Bearing, Disk, Layer, Material, Rotor, Segment
from rotorbeam.model_writer import dump_model

__all__ = [
    "ROSS_FORMAT",
    "READ_VERSIONS",
    "RossImport",
    "from_ross",
    "parse_ross",
    "read_ross",
    "ross_shear_coefficient",
]

#: The ROSS release whose rotor-file format this module reads and writes.
ROSS_FORMAT = "3.1.0"
#: ``major.minor`` of the ``ross_version`` values read without ``allow_version``.
READ_VERSIONS = ("3.0", "3.1")
#: The element classes read.
SHAFT, DISK, POINT_MASS = "ShaftElement", "DiskElement", "PointMass"
BEARINGS = ("BearingElement", "SealElement")
#: Why some known ROSS classes are refused.
_REFUSED = {
    "MagneticBearingElement": "magnetic bearings (controller feedback) are not supported yet",
    "CouplingElement": "couplings (a flexible shaft element with torsional data) are not supported",
    "MotorElement": "motor elements (electromagnetic forces) are not supported",
    "BallBearingElement": "give its coefficients as a BearingElement",
    "RollerBearingElement": "give its coefficients as a BearingElement",
    "MagneticBearing": "magnetic bearings are not supported yet",
    "Crack": "faults are not supported",
    "Rubbing": "faults are not supported",
    "MisalignmentFlex": "faults are not supported",
    "MisalignmentRigid": "faults are not supported",
}
_SHAFT_KEYS = {
    "L", "idl", "odl", "idr", "odr", "material", "n", "axial_force", "torque",
    "shear_effects", "rotary_inertia", "gyroscopic", "shear_method_calc", "tag",
    "alpha", "beta",
}  # fmt: skip
_MATERIAL_KEYS = {"name", "rho", "E", "G_s", "Poisson", "color"}
_DISK_KEYS = {"n", "m", "Id", "Ip", "tag", "scale_factor", "color"}
#: ROSS's bearing coefficients in ROSS's axes -> rotorbeam's keys (lateral ones).
AXES = {
    "kxx": "kyy", "kxy": "kyz", "kyx": "kzy", "kyy": "kzz",
    "cxx": "cyy", "cxy": "cyz", "cyx": "czy", "cyy": "czz",
    "mxx": "myy", "mxy": "myz", "myx": "mzy", "myy": "mzz",
}  # fmt: skip
_AXIAL = ("kzz", "czz", "mzz")
#: Bearing keys that only draw or describe the element (no dynamics).
_BEARING_DRAWING = {"tag", "color", "scale_factor", "radial_clearance", "seal_leakage"}
_BEARING_KEYS = set(AXES) | set(_AXIAL) | _BEARING_DRAWING
_BEARING_KEYS |= {"n", "n_link", "speed", "frequency", "interpolation"}
#: Rotor parameters that change the dynamics and that rotorbeam cannot carry when set.
_DAMPING_PARAMETERS = ("alpha", "beta", "default_damping_ratio", "modal_damping_ratio")
_PARAMETERS = {"min_w", "max_w", "rated_w", "tag", *_DAMPING_PARAMETERS}
#: Two lengths of layered elements this close (relative) are one length.
_SAME_LENGTH = 1e-9


@dataclass(frozen=True)
class RossImport:
    """A ROSS rotor file as read.

    Attributes
    ----------
    rotor : Rotor
        The model, SI units.
    source : str
        The file read.
    ross_version : str
        The file's ``ross_version``.
    nodes : tuple of float
        Axial positions of ROSS's nodes, m (node ``n`` of the file is ``nodes[n - n0]``).
    notes : tuple of str
        What the import did: element counts, layers, the version.
    warnings : tuple of str
        Approximations and what was not carried (each also issued as a
        :class:`~rotorbeam.errors.RotorbeamWarning` by :func:`read_ross`).
    """

    rotor: Rotor
    source: str
    ross_version: str
    nodes: tuple[float, ...]
    notes: tuple[str, ...]
    warnings: tuple[str, ...]

    def header(self) -> str:
        """The comment block of the model file: source, ROSS version, approximations."""
        lines = [
            f"Imported from the ROSS rotor file {self.source}",
            f"(ross_version = {self.ross_version!r}; read as the format of ROSS "
            f"{ROSS_FORMAT}) by rotorbeam's ROSS reader (rotorbeam.readers.ross).",
            "SI units. ROSS's axes x (horizontal), y (vertical), z (axial) are "
            "rotorbeam's y, z, x:",
            "ROSS kxx, kxy, kyx, kyy -> kyy, kyz, kzy, kzz (and c, m alike).",
            "Outside a bearing's speed table rotorbeam holds the end rows; ROSS "
            "extrapolates linearly.",
            *self.notes,
            *(f"Warning: {w}" for w in self.warnings),
        ]
        return "\n".join(f"# {line}".rstrip() for line in lines) + "\n"

    def model_toml(self) -> str:
        """The model file (TOML): :meth:`header` and :func:`rotorbeam.io.dump_model`."""
        return self.header() + "\n" + dump_model(self.rotor)


def ross_shear_coefficient(nu: float, ratio: float, method: str = "cowper") -> float:
    """The shear coefficient ROSS 3.1 gives an element (``ShaftElement.kappa``).

    Parameters
    ----------
    nu : float
        Poisson's ratio ``E / (2 G) - 1``.
    ratio : float
        The element's mean inner diameter over its mean outer diameter.
    method : {"cowper", "hutchinson"}
        ROSS's ``shear_method_calc``.
    """
    r2 = ratio * ratio
    r12 = (1 + r2) ** 2
    if method == "cowper":
        return 6 * r12 * ((1 + nu) / (r12 * (7 + 6 * nu) + r2 * (20 + 12 * nu)))
    if method == "hutchinson":
        return (
            6
            * r12
            * ((1 + nu) / (r12 * (7 + 12 * nu + 4 * nu**2) + 4 * r2 * (5 + 6 * nu + 2 * nu**2)))
        )
    raise RotorbeamError(
        f"shear_method_calc = {method!r}: ROSS 3.1 knows 'cowper' and 'hutchinson'"
    )


def read_ross(path: str | Path, *, taper_steps: int = 8, allow_version: bool = False) -> RossImport:
    """Read a ROSS rotor file (``Rotor.save`` TOML of ROSS 3.1).

    Parameters
    ----------
    path : str or Path
        The file.
    taper_steps : int
        Uniform segments a tapered element becomes.
    allow_version : bool
        Read a file of a ROSS version outside :data:`READ_VERSIONS` (with a warning)
        instead of refusing it.

    Returns
    -------
    RossImport

    Raises
    ------
    RotorbeamError
        For a file that is not a ROSS rotor file, of an unchecked version, or holding
        something rotorbeam cannot carry (named in the message).

    Warns
    -----
    RotorbeamWarning
        For each approximation and each thing not carried (:attr:`RossImport.warnings`).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        raise RotorbeamError(f"{path}: cannot read the ROSS file ({error})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise RotorbeamError(f"{path}: not valid TOML: {error}") from None
    try:
        result = parse_ross(
            data, source=str(path), taper_steps=taper_steps, allow_version=allow_version
        )
    except RotorbeamError as error:
        raise RotorbeamError(f"{path}: {error}", path=error.path) from None
    for message in result.warnings:
        warnings.warn(f"{path.name}: {message}", RotorbeamWarning, stacklevel=2)
    return result


def from_ross(path: str | Path, **options: Any) -> Rotor:
    """The :class:`~rotorbeam.model.Rotor` of a ROSS rotor file (:func:`read_ross`)."""
    return read_ross(path, **options).rotor


def _element_path(key: str, field: str | None = None) -> str:
    quoted = '"' + key.replace('"', '\\"') + '"'
    return quoted if field is None else f"{quoted}.{field}"


def _refuse(key: str, field: str | None, message: str, value: object = None) -> RotorbeamError:
    where = _element_path(key, field)
    shown = "" if value is None else f" = {value!r}"
    return RotorbeamError(f"{where}{shown}: {message}", path=where)


def _number(key: str, table: dict[str, Any], field: str, default: float | None = None) -> float:
    if field not in table:
        if default is None:
            raise _refuse(key, field, "missing; this key is required")
        return default
    value = table[field]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _refuse(key, field, "must be a number", value)
    if not math.isfinite(value):
        raise _refuse(key, field, "must be finite", value)
    return float(value)


def _flag(key: str, table: dict[str, Any], field: str) -> bool:
    value = table.get(field, True)
    if not isinstance(value, bool):
        raise _refuse(key, field, "must be true or false", value)
    return value


def _check_keys(key: str, table: dict[str, Any], allowed: set[str]) -> None:
    for name in table:
        if name not in allowed:
            raise _refuse(
                key,
                name,
                f"unknown key for this ROSS {ROSS_FORMAT} element; known: "
                f"{', '.join(sorted(allowed))}",
            )


def _node(key: str, table: dict[str, Any], field: str = "n") -> int:
    value = table.get(field)
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        if field not in table:
            raise _refuse(key, field, "missing; this key is required")
        raise _refuse(key, field, "must be a node number (an integer)", value)
    return value


def _version(data: dict[str, Any], allow_version: bool) -> tuple[str, list[str]]:
    version = data.get("ross_version")
    if not isinstance(version, str):
        raise RotorbeamError(
            "not a ROSS rotor file: it has no ross_version string (ROSS's Rotor.save writes one)",
            path="ross_version",
        )
    parts = version.split(".")
    major_minor = ".".join(parts[:2])
    if major_minor in READ_VERSIONS:
        return version, []
    message = (
        f"ross_version = {version!r}: rotorbeam reads the rotor files of ROSS "
        f"{ROSS_FORMAT} (versions {', '.join(v + '.*' for v in READ_VERSIONS)}), whose format "
        "it was checked against"
    )
    if not allow_version:
        raise RotorbeamError(
            f"{message}; read it anyway with allow_version=True (--any-version)",
            path="ross_version",
        )
    return version, [f"{message}; read anyway (allow_version): check the result"]


def _material(key: str, table: object, cache: dict[tuple, Material]) -> Material:
    if not isinstance(table, dict):
        raise _refuse(key, "material", "must be a table (name, rho, E, G_s)")
    where = f"{key}.material"
    _check_keys(where, table, _MATERIAL_KEYS)
    name = str(table.get("name", ""))
    rho = _number(where, table, "rho")
    given = {k: _number(where, table, k) for k in ("E", "G_s", "Poisson") if k in table}
    if len(given) < 2:
        raise _refuse(where, None, "needs two of E, G_s and Poisson (and rho)")
    E, G, nu = given.get("E"), given.get("G_s"), given.get("Poisson")
    if E is not None and G is not None:
        pass
    elif E is not None and nu is not None:
        G = E / (2 * (1 + nu))
    elif G is not None and nu is not None:
        E = G * 2 * (1 + nu)
    else:  # two of the three were given
        raise AssertionError(f"{where}: two of E, G_s and Poisson, got {sorted(given)}")
    signature = (name, E, G, rho)
    if signature not in cache:
        with field_path(_element_path(key, "material")):
            cache[signature] = Material(E=E, G=G, rho=rho, name=_label(name))
    return cache[signature]


def _label(name: str) -> str:
    """A ROSS material name as a bare TOML key (letters, digits, _ and -)."""
    label = "".join(c if c.isalnum() or c in "_-" else "_" for c in name)
    return label or "material"


@dataclass(frozen=True)
class _Shaft:
    key: str
    n: int
    L: float
    idl: float
    odl: float
    idr: float
    odr: float
    material: Material
    shear_effects: bool
    rotary_inertia: bool
    gyroscopic: bool
    method: str

    @property
    def tapered(self) -> bool:
        return self.idl != self.idr or self.odl != self.odr

    def kappa(self) -> float:
        ratio = ((self.idl + self.idr) / 2) / ((self.odl + self.odr) / 2)
        return ross_shear_coefficient(self.material.nu, ratio, self.method)

    def section(self, t: float) -> tuple[float, float]:
        """Outer and inner diameter at the fraction ``t`` of its length."""
        return self.odl + (self.odr - self.odl) * t, self.idl + (self.idr - self.idl) * t


def _shaft(key: str, table: dict[str, Any], materials: dict[tuple, Material]) -> _Shaft:
    _check_keys(key, table, _SHAFT_KEYS)
    for name in ("axial_force", "torque", "alpha", "beta"):
        if _number(key, table, name, 0.0) != 0.0:
            what = {
                "axial_force": "axial force (its geometric stiffness)",
                "torque": "torque (its geometric stiffness)",
                "alpha": "proportional (Rayleigh) damping alpha M",
                "beta": "proportional (Rayleigh) damping beta K",
            }[name]
            raise _refuse(key, name, f"rotorbeam has no shaft {what}: not carried", table[name])
    method = table.get("shear_method_calc", "cowper")
    if method not in ("cowper", "hutchinson"):
        raise _refuse(key, "shear_method_calc", "ROSS 3.1 knows 'cowper' and 'hutchinson'", method)
    idl, odl = _number(key, table, "idl"), _number(key, table, "odl")
    return _Shaft(
        key=key,
        n=_node(key, table),
        L=_number(key, table, "L"),
        idl=idl,
        odl=odl,
        idr=_number(key, table, "idr", idl),
        odr=_number(key, table, "odr", odl),
        material=_material(key, table.get("material"), materials),
        shear_effects=_flag(key, table, "shear_effects"),
        rotary_inertia=_flag(key, table, "rotary_inertia"),
        gyroscopic=_flag(key, table, "gyroscopic"),
        method=method,
    )


def _beam(shafts: list[_Shaft]) -> tuple[BeamModel, bool]:
    first = shafts[0]
    for shaft in shafts[1:]:
        for flag in ("shear_effects", "rotary_inertia", "gyroscopic"):
            if getattr(shaft, flag) != getattr(first, flag):
                raise _refuse(
                    shaft.key,
                    flag,
                    f"differs from {first.key!r} ({getattr(first, flag)}): rotorbeam has one "
                    "beam theory and one shaft gyroscopic switch for the whole rotor",
                    getattr(shaft, flag),
                )
    beams: dict[tuple[bool, bool], BeamModel] = {
        (True, True): "timoshenko",
        (False, True): "rayleigh",
        (False, False): "euler-bernoulli",
    }
    pair = (first.shear_effects, first.rotary_inertia)
    if pair not in beams:
        raise _refuse(
            first.key,
            "rotary_inertia",
            "shear without rotary inertia is not a beam theory rotorbeam has "
            "(Timoshenko, Rayleigh or Euler-Bernoulli)",
            False,
        )
    return beams[pair], first.gyroscopic


def _segments(
    shafts: list[_Shaft], beam: str, taper_steps: int, notes: list[str], warned: list[str]
) -> tuple[list[Segment], list[int], list[float]]:
    """The segments, the node numbers, and the node positions (m)."""
    shafts = sorted(shafts, key=lambda s: s.n)  # stable, as ROSS sorts them
    groups: list[list[_Shaft]] = []
    for shaft in shafts:
        if groups and groups[-1][0].n == shaft.n:
            groups[-1].append(shaft)
        else:
            groups.append([shaft])
    for before, after in zip(groups, groups[1:], strict=False):
        if after[0].n != before[0].n + 1:
            raise _refuse(
                after[0].key,
                "n",
                f"follows node {before[0].n}: ROSS's shaft elements have consecutive node numbers",
                after[0].n,
            )
    segments: list[Segment] = []
    positions = [0.0]
    layered = tapered = 0
    shear = beam == "timoshenko"
    for group in groups:
        core = group[0]
        for layer in group[1:]:
            if abs(layer.L - core.L) > _SAME_LENGTH * core.L:
                raise _refuse(
                    layer.key,
                    "L",
                    f"a layer of {core.key!r} (same n = {core.n}) must have its length "
                    f"{core.L!r} m",
                    layer.L,
                )
        layered += len(group) > 1
        steps = taper_steps if any(s.tapered for s in group) else 1
        if steps > 1:
            tapered += 1
            names = ", ".join(repr(s.key) for s in group if s.tapered)
            warned.append(
                f"tapered element {names} (n = {core.n}) read as {steps} uniform segments "
                "of the diameters at their mid-lengths (error ~ 1/steps^2; taper_steps / "
                "--taper-steps)"
            )
        for k in range(steps):
            t = (k + 0.5) / steps
            pieces = []
            for shaft in group:
                diameter, inner = shaft.section(t)
                given = None
                if shear and (shaft.tapered or shaft.method != "cowper"):
                    given = shaft.kappa()  # ROSS's: the element's mean ratio
                pieces.append((diameter, inner, shaft.material, given))
            (diameter, inner, material, given), rest = pieces[0], pieces[1:]
            with field_path(_element_path(core.key)):
                segments.append(
                    Segment(
                        length=core.L / steps,
                        diameter=diameter,
                        material=material,
                        inner_diameter=inner,
                        shear_coefficient=given,
                        layers=tuple(
                            Layer(diameter=d, material=m, inner_diameter=i, shear_coefficient=g)
                            for d, i, m, g in rest
                        ),
                    )
                )
        positions.append(positions[-1] + core.L)
    notes.append(
        f"{len(shafts)} ROSS shaft elements on {len(groups)} node intervals -> "
        f"{len(segments)} segments ({layered} with layers: ROSS elements sharing a node "
        f"number; {tapered} tapered)."
    )
    nodes = [g[0].n for g in groups] + [groups[-1][0].n + 1]
    return segments, nodes, positions


def _position(key: str, n: int, nodes: list[int], positions: list[float]) -> float:
    if n not in nodes:
        raise _refuse(key, "n", f"is not a shaft node (nodes {nodes[0]} to {nodes[-1]})", n)
    return positions[nodes.index(n)]


def _coefficients(
    key: str, table: dict[str, Any], speeds: list[float] | None
) -> dict[str, float | tuple[float, ...]]:
    rows = 1 if speeds is None else len(speeds)
    defaults = {"kyy": "kxx", "cyy": "cxx", "myy": "mxx"}
    out: dict[str, float | tuple[float, ...]] = {}
    for ross, ours in AXES.items():
        name = ross if ross in table or ross not in defaults else defaults[ross]
        if name not in table:
            if ross in ("kxx", "cxx"):
                raise _refuse(key, ross, "missing; ROSS requires it")
            continue
        value = table[name]
        values = value if isinstance(value, list) else [value]
        for i, v in enumerate(values):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise _refuse(key, f"{name}[{i + 1}]", "must be a finite number", v)
        if all(v == 0 for v in values):
            continue  # a zero column, constant or over the table: 0
        if len(values) == 1:
            out[ours] = float(values[0])
        elif len(values) == rows:
            out[ours] = tuple(float(v) for v in values)
        else:
            raise _refuse(key, name, f"has {len(values)} values; the speed table has {rows}", value)
    return out


def _bearing(
    key: str, table: dict[str, Any], nodes: list[int], positions: list[float], warned: list[str]
) -> Bearing:
    for name in table:
        if name not in _BEARING_KEYS:
            warned.append(
                f"{_element_path(key, name)} is not a ROSS {ROSS_FORMAT} bearing key: ignored"
            )
    if table.get("n_link") is not None:
        raise _refuse(
            key,
            "n_link",
            "a bearing linked to another node (a pedestal or a point mass): rotorbeam has no "
            "pedestals yet; not carried",
            table["n_link"],
        )
    if table.get("frequency") is not None:
        raise _refuse(
            key,
            "frequency",
            "a table over the whirl frequency: rotorbeam's tables are over the spin speed; "
            "not carried",
        )
    speeds = table.get("speed")
    if speeds is not None:
        if not isinstance(speeds, list):
            speeds = [speeds]
        for i, v in enumerate(speeds):
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise _refuse(key, f"speed[{i + 1}]", "must be a finite speed in rad/s", v)
        if len(speeds) < 2:
            speeds = None  # a one-row table is constant (ROSS holds it everywhere)
    axial: dict[str, float] = {}
    for name in _AXIAL:
        value = table.get(name, 0.0)
        values = value if isinstance(value, list) else [value]
        if all(v == 0 for v in values):
            continue
        ours = {"kzz": "kx", "czz": "cx"}.get(name)
        if ours is not None and all(v == values[0] for v in values):
            axial[ours] = float(values[0])  # a constant thrust term: the axial analyses'
        else:
            what = "a speed table" if ours is not None else "axial added mass"
            warned.append(
                f"{_element_path(key, name)} ({what}) is not carried: rotorbeam's axial "
                "support is a constant kx, cx"
            )
    if speeds is not None and len(speeds) > 2 and table.get("interpolation") == "linear":
        warned.append(
            f"{_element_path(key, 'interpolation')} = 'linear': rotorbeam interpolates its "
            "tables by PCHIP (the two agree at the table's speeds)"
        )
    coefficients = _coefficients(key, table, speeds)
    direct = ("kyy", "kzz", "cyy", "czz", "myy", "mzz")
    negative = any(v < 0 for name in direct for v in _entries(coefficients.get(name, 0.0)))
    x = _position(key, _node(key, table), nodes, positions)
    tag = table.get("tag", "")
    with field_path(_element_path(key)):
        return Bearing(
            x=x,
            speeds=None if speeds is None else tuple(float(v) for v in speeds),
            allow_negative=negative,
            name=str(tag) if tag is not None else "",
            kyy=coefficients.get("kyy", 0.0),
            kyz=coefficients.get("kyz", 0.0),
            kzy=coefficients.get("kzy", 0.0),
            kzz=coefficients.get("kzz", 0.0),
            cyy=coefficients.get("cyy", 0.0),
            cyz=coefficients.get("cyz", 0.0),
            czy=coefficients.get("czy", 0.0),
            czz=coefficients.get("czz", 0.0),
            myy=coefficients.get("myy", 0.0),
            myz=coefficients.get("myz", 0.0),
            mzy=coefficients.get("mzy", 0.0),
            mzz=coefficients.get("mzz", 0.0),
            kx=axial.get("kx", 0.0),
            cx=axial.get("cx", 0.0),
        )


def _entries(value: float | tuple[float, ...]) -> tuple[float, ...]:
    return value if isinstance(value, tuple) else (value,)


def _disk(key: str, table: dict[str, Any], nodes: list[int], positions: list[float]) -> Disk:
    _check_keys(key, table, _DISK_KEYS)
    x = _position(key, _node(key, table), nodes, positions)
    with field_path(_element_path(key)):
        return Disk(
            x=x,
            mass=_number(key, table, "m"),
            Jd=_number(key, table, "Id"),
            Jp=_number(key, table, "Ip"),
        )


def _point_mass(key: str, table: dict[str, Any]) -> RotorbeamError:
    """The refusal of a point mass: in ROSS 3.1 a ``PointMass`` has degrees of freedom
    of its own (``Rotor.ndof`` counts them apart from the shaft's nodes, whatever its
    ``n``), held only by bearings linked to it (``n_link``): a pedestal."""
    return _refuse(
        key,
        None,
        f"a ROSS point mass (m = {table.get('m', table.get('mx'))!r} kg at node "
        f"{table.get('n')!r}) is a pedestal: its own degrees of freedom, held by bearings "
        "linked to it (n_link); rotorbeam has no pedestals yet: not carried",
    )


def parse_ross(
    data: dict[str, Any],
    *,
    source: str = "",
    taper_steps: int = 8,
    allow_version: bool = False,
) -> RossImport:
    """:func:`read_ross` on a parsed TOML document (no warnings issued: see
    :attr:`RossImport.warnings`)."""
    if isinstance(taper_steps, bool) or not isinstance(taper_steps, int) or taper_steps < 1:
        raise RotorbeamError(f"taper_steps = {taper_steps!r}: must be an integer >= 1")
    if not isinstance(data, dict):
        raise RotorbeamError("not a ROSS rotor file (not a TOML table)")
    version, warned = _version(data, allow_version)
    notes: list[str] = []
    parameters = data.get("parameters", {})
    if not isinstance(parameters, dict):
        raise RotorbeamError("parameters: must be a table", path="parameters")
    for name, value in parameters.items():
        if name not in _PARAMETERS:
            warned.append(f"parameters.{name} is not a ROSS {ROSS_FORMAT} rotor parameter: ignored")
        elif name in _DAMPING_PARAMETERS and value not in (None, 0, 0.0, []):
            raise RotorbeamError(
                f"parameters.{name} = {value!r}: ROSS's rotor proportional / modal damping; "
                "rotorbeam has none: not carried",
                path=f"parameters.{name}",
            )
    if parameters.get("rated_w") is not None:
        notes.append(f"ROSS's rated_w = {parameters['rated_w']!r} rad/s (not used by the model).")
    materials: dict[tuple, Material] = {}
    shafts, disks_in, bearings_in, masses_in = [], [], [], []
    for key, table in data.items():
        if key in ("parameters", "ross_version") or key.startswith("_"):
            continue
        kind = key.split("_")[0]
        if not isinstance(table, dict):
            raise _refuse(key, None, "an element must be a table")
        if kind == SHAFT:
            shafts.append(_shaft(key, table, materials))
        elif kind == DISK:
            disks_in.append((key, table))
        elif kind in BEARINGS:
            bearings_in.append((key, table))
        elif kind == POINT_MASS:
            masses_in.append((key, table))
        else:
            why = _REFUSED.get(kind, "a class rotorbeam does not know")
            raise _refuse(
                key,
                None,
                f"ROSS element class {kind!r}: {why}; rotorbeam reads {SHAFT}, {DISK}, "
                f"{', '.join(BEARINGS)} and {POINT_MASS}",
            )
    if not shafts:
        raise RotorbeamError("the ROSS file has no ShaftElement: no shaft to read")
    beam, gyroscopic = _beam(shafts)
    segments, nodes, positions = _segments(shafts, beam, taper_steps, notes, warned)
    disks = [_disk(key, table, nodes, positions) for key, table in disks_in]
    for key, table in masses_in:
        raise _point_mass(key, table)
    bearings = [_bearing(key, table, nodes, positions, warned) for key, table in bearings_in]
    notes.append(
        f"{len(disks_in)} disks, {len(bearings_in)} bearings and seals; beam {beam!r}, "
        f"shaft gyroscopic {'on' if gyroscopic else 'off'}."
    )
    name = parameters.get("tag") or (Path(source).stem if source else "ross")
    rotor = Rotor(
        segments=tuple(segments),
        disks=tuple(disks),
        bearings=tuple(bearings),
        beam=beam,
        shaft_gyroscopic=gyroscopic,
        name=str(name),
    )
    return RossImport(
        rotor=rotor,
        source=source,
        ross_version=version,
        nodes=tuple(positions),
        notes=tuple(notes),
        warnings=tuple(warned),
    )
