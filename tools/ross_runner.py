"""Drive ROSS (ross-rotordynamics 3.1) from a JSON request: ``python ross_runner.py IN OUT``.

This script runs INSIDE the ROSS virtual environment (Python >= 3.13) and must not
import rotorbeam. ``tools/ross_bridge.py`` writes the request, runs this
script in a subprocess and reads the result. Everything is SI: m, kg, kg m^2, N/m,
N s/m, Pa, rad, rad/s.

Request
-------
::

    {
      "rotor": {
        "segments": [{"length", "diameter", "inner_diameter", "E", "G", "rho",
                      "shear_coefficient"}],   # null: ROSS's default (Cowper)
        "disks": [{"x", "mass", "Jd", "Jp", "eccentricity", "phase"}],
        "bearings": [{"x", "k", "c"}           # isotropic; k null: rigid (rigid_stiffness)
                     | {"x", "kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz",
                        "myy", "myz", "mzy", "mzz",  # any of them; missing: 0
                        "speeds"}],            # optional: spin speeds of a table, and
                                               # then lists of one value per speed
        "beam": "timoshenko" | "rayleigh" | "euler-bernoulli",
        "shaft_gyroscopic": true | false
      },
      "elements_per_segment": 8,
      "tasks": [
        {"kind": "modal", "speeds": [...], "modes": 6, "sparse": true, "repeat": 0},
        {"kind": "unbalance", "speeds": [...], "positions": [...], "repeat": 0},
        {"kind": "critical_speeds", "count": 3, "undamped": true, "rtol": 1e-10},
        {"kind": "synchronous", "count": 4, "rouch": true},
        {"kind": "ucs", "exponents": [5, 10], "num": 11, "count": 4,
         "synchronous": true, "pencil": true},
        {"kind": "level1", "speed": 3000.0, "position": 0.6, "q_range": [0, 4e4, 9],
         "q_0": true, "modes": 6}
      ],
      "options": {"disable_jit": false, "rigid_stiffness": null}
    }

Several models (or meshes) in one call, so that ROSS is imported once::

    {"runs": [{"label": "...", "rotor": {...}, "elements_per_segment": 8,
               "tasks": [...]}, ...],
     "options": {...}}

gives ``{"runs": [{"label", "elements_per_segment", "mesh", "timing", "tasks"}, ...]}``
with the same top-level fields (versions, ``timing.import_s``) as a single run.

Mesh
----
Each segment is cut at every disk, bearing and response position strictly inside it;
its ``elements_per_segment`` elements are shared out among the pieces in proportion
to their lengths (largest remainder, at least one per piece), and each piece is cut
into equal elements. So a segment has exactly ``elements_per_segment`` elements
unless it has more pieces than that. Response positions of every unbalance task are
mesh nodes (the mesh is built once for all tasks and reported).

Model mapping
-------------
``timoshenko``: ``shear_effects = rotary_inertia = True``; ``rayleigh``: shear off,
rotary inertia on; ``euler-bernoulli``: both off; ``gyroscopic = shaft_gyroscopic``.
ROSS computes the shear coefficient itself (``shear_method_calc="cowper"``, Cowper
1966, the same formula as ``rotorbeam.model.cowper_shear_coefficient``) and has no
argument for a given one: a given ``shear_coefficient`` is imposed after
construction by setting the element's ``kappa`` and ``phi = 12 E I / (G kappa A L^2)``
(every matrix of the element is a property computed from ``phi``). Bearings are
``BearingElement(kxx = kyy = k, cxx = cyy = c)``, or in the matrix form our
``kyy, kyz, kzy, kzz`` (lateral axes y, z) become ROSS's ``kxx, kxy, kyx, kyy`` (its
x, y; the same for ``c`` and ``m``), and a table over spin speed ``speeds`` becomes
ROSS's ``speed=`` axis (the rotor speed; ROSS 3.1's ``frequency=`` is the whirl
frequency axis), PCHIP-interpolated on both sides (scipy's ``PchipInterpolator``;
outside the table ROSS extrapolates linearly, rotorbeam holds the end rows: keep
analyses inside the table); ROSS has no rigid support, so a
rigid one gets ``rigid_stiffness`` (default 1e6 times the largest element bending
stiffness ``12 E I / Le^3``).

Conventions
-----------
ROSS's coordinates are x (horizontal), y (vertical), z (axial), spin about +z; a
phasor ``X`` means ``x(t) = Re(X exp(j w t))``. The unbalance force is
``F_x + j F_y = m e Omega^2 exp(j (Omega t + phase))`` and ROSS's forward whirl turns
from x towards y. Mapping ROSS (x, y, z) to rotorbeam (y, z, x) keeps both frames
right-handed, so rotorbeam's ``w = w_y + j w_z = W_f exp(+j Omega t) + W_b
exp(-j Omega t)`` has ``W_f = (X + j Y) / 2`` and ``W_b = (conj X + j conj Y) / 2``
(``W_b = 0`` and ``W_f = X`` for an isotropic rotor).

Results (one entry in "tasks" per request task, in order; floats null when NaN)
-------------------------------------------------------------------------------
modal: per speed, the first ``modes`` lateral modes sorted by damped frequency, each
``{"wn": |lambda|, "wd": Im lambda, "log_dec", "damping_ratio", "whirl":
"forward"|"backward"|"mixed", "eigenvalue": [Re, Im]}``; ROSS's torsional and axial
modes in that band are listed apart under "other_modes". Note ROSS's ``wn`` is the
modulus of the damped eigenvalue, not the frequency of the system with c = 0.
unbalance: per position, its node, and per speed ``W_forward``/``W_backward``
``[Re, Im]`` (m), ``amplitude`` = ``|W_forward|`` and ``phase`` = ``arg W_forward``, the orbit's
semi-axes ``major`` = ``|W_f| + |W_b|`` and ``minor`` = ``||W_f| - |W_b||``,
plus ROSS's raw ``x``/``y`` phasors (our ``y``/``z``).
critical_speeds: ROSS's ``run_critical_speed`` (Newton iteration of ``speed =
wd_i(speed)`` on the i-th mode) on the rotor (without bearing damping when
``undamped``); the first ``count`` forward and ``count`` backward lateral ones.
synchronous: the undamped critical speeds of ROSS's finite-element model solved
directly: ROSS's equation of motion ``M q'' + (C + Omega G) q' + K q = F`` with
``q = u exp(j Omega t)`` and no damping gives ``(K - Omega^2 (M - j G)) u = 0`` on the
lateral degrees of freedom (x, y, alpha, beta of every node: ROSS's axial and
torsional ones are uncoupled from them), a Hermitian pencil whose positive
eigenvalues ``Omega^2`` are the critical speeds; each is forward or backward by the
whirl of its mode (``|X + j Y|`` against ``|X - j Y|`` over the translations).
``run_critical_speed`` reaches the same values by a Newton iteration over
``run_modal`` (tens of eigen-solves per mode: minutes on a fine mesh); with
``"rouch": true`` ROSS's own synchronous modal analysis (``run_modal(0,
synchronous=True)``, Rouch's formulation, forward only) is reported beside it as
``rouch_forward`` (without the near-zero roots its dense eig sometimes keeps, below
1 % of the lowest critical speed, listed in ``rouch_dropped``). Result:
``forward``/``backward`` lists of speeds (rad/s),
ascending, the first ``count`` of each, and ``whirl_purity`` (the smaller of the two
whirl norms over the larger, per speed; 0 for a perfectly circular whirl).

ucs: ROSS's ``Rotor.run_ucs(stiffness_range=exponents, num=num, num_modes=4 count,
synchronous=...)``: every bearing replaced by ``BearingElement(kxx=k, cxx=0)``
(isotropic, undamped) for ``k`` in ``numpy.logspace(*exponents, num)`` N/m, then
``run_modal(speed=0, synchronous=...)`` and every other ``wn`` (ROSS reports each
isotropic frequency twice, x and y). With ``synchronous`` true that is Rouch's
synchronous formulation (the gyroscopic matrix folded into the mass matrix), i.e. the
forward synchronous undamped critical speeds; with false it is the natural
frequencies at rest (no gyroscopic effect at all). Result: ``stiffness`` (N/m) and
``forward`` (rad/s, one list of ``count`` per stiffness, ascending), ROSS's
``intersections`` (``{"stiffness", "speed"}`` with the first bearing's ``kxx``), and
with ``"pencil": true`` ``pencil_forward``: the same critical speeds from ROSS's
assembled matrices on the same supports (the synchronous task's pencil), one list
per stiffness.
level1: ROSS's ``Rotor.run_level1(n=node, stiffness_range=(start, stop), num=num)``
with ``rated_w = speed``: a ``BearingElement(n, kxx=0, cxx=0, kxy=Q, kyx=-Q)`` (our
``k_yz = +Q``, ``k_zy = -Q``) added at the node of ``position`` for ``Q`` in
``numpy.linspace(start, stop, num)`` N/m, and the log decrement of the first mode
(by damped frequency, of ROSS's default 6 of ``run_modal(speed)``) whose whirl is not
backward: ``ross_log_dec``. Beside it the same sweep with the mode chosen as
rotorbeam does, the lowest *lateral forward* mode (``modes`` lateral modes asked,
overdamped ones and torsional/axial ones left out): ``q``, ``log_dec``,
``frequency`` (rad/s), ``whirl`` of ROSS's pick and ``ross_pick_is_forward_lateral``
per ``Q``. With ``"q_0": true``, ``q_0`` (N/m) where that log decrement reaches 0,
by Brent's method (``scipy.optimize.brentq``, ``xtol = 1e-9 Q``) bracketed by the
sweep's first sign change, and ``frequency_at_q_0``; null if it never changes sign.

Timing: ``"repeat": R`` runs a task R more times after the first call and reports
``timing = {"first_call_s", "times_s": [...]}``; the top level has
``timing = {"import_s", "build_s"}``. ROSS caches ``run_modal`` and the frequency
response per rotor (``methodtools.lru_cache``, up to 128 calls each); the runner clears
those caches before every task call (and between unbalance chunks) so that repeats
measure real work and memory stays bounded. The first call that
builds mode shapes includes numba's compilation of ROSS's orbit routine (about 7 s),
unless ``options.disable_jit`` sets ``NUMBA_DISABLE_JIT=1`` before ROSS is imported.
"""

from __future__ import annotations

import json
import math
import os
import platform
import sys
import time
import traceback
import warnings

RUNNER_VERSION = 5
POSITION_TOLERANCE = 1e-9  # fraction of the shaft length: positions closer are one node


def _float(value):
    value = float(value)
    return value if math.isfinite(value) else None


def _complex_pair(value):
    return [_float(value.real), _float(value.imag)]


# --------------------------------------------------------------------------- mesh


def _allocate(total, lengths):
    """Split ``total`` elements among pieces in proportion to ``lengths``."""
    length = math.fsum(lengths)
    shares = [total * piece / length for piece in lengths]
    counts = [max(1, math.floor(share)) for share in shares]
    spare = total - sum(counts)
    if spare > 0:
        order = sorted(range(len(lengths)), key=lambda i: (-(shares[i] - counts[i]), i))
        for i in order[:spare]:
            counts[i] += 1
    return counts


def build_mesh(rotor, elements_per_segment, extra_positions=()):
    """Node positions and per-element (segment index, length) of the FE mesh."""
    segments = rotor["segments"]
    ends = [0.0]
    for segment in segments:
        ends.append(ends[-1] + float(segment["length"]))
    total_length = ends[-1]
    tol = POSITION_TOLERANCE * total_length
    points = sorted(
        [float(d["x"]) for d in rotor.get("disks", [])]
        + [float(b["x"]) for b in rotor.get("bearings", [])]
        + [float(x) for x in extra_positions]
    )
    nodes = [0.0]
    elements = []
    for index, (a, b) in enumerate(zip(ends[:-1], ends[1:], strict=True)):
        cuts = []
        for p in points:
            if a + tol < p < b - tol and (not cuts or p - cuts[-1] > tol):
                cuts.append(p)
        bounds = [a, *cuts, b]
        lengths = [right - left for left, right in zip(bounds[:-1], bounds[1:], strict=True)]
        for left, piece, count in zip(
            bounds[:-1], lengths, _allocate(elements_per_segment, lengths), strict=True
        ):
            for k in range(count):
                elements.append((index, piece / count))
                nodes.append(left + piece * (k + 1) / count)
        nodes[-1] = b
    return nodes, elements, tol


def node_at(nodes, x, tol):
    best = min(range(len(nodes)), key=lambda i: abs(nodes[i] - x))
    if abs(nodes[best] - x) > max(tol, 1e-12):
        raise ValueError(f"position {x} m is not a mesh node (nearest {nodes[best]} m)")
    return best


#: Our bearing coefficient names (lateral axes y, z) -> ROSS's (x, y).
ROSS_COEFFICIENTS = {
    "kyy": "kxx", "kyz": "kxy", "kzy": "kyx", "kzz": "kyy",
    "cyy": "cxx", "cyz": "cxy", "czy": "cyx", "czz": "cyy",
    "myy": "mxx", "myz": "mxy", "mzy": "myx", "mzz": "myy",
}  # fmt: skip
DAMPING_COEFFICIENTS = ("cyy", "cyz", "czy", "czz")


def _add(a, b):
    if isinstance(a, list) or isinstance(b, list):
        size = len(a) if isinstance(a, list) else len(b)
        a = a if isinstance(a, list) else [a] * size
        b = b if isinstance(b, list) else [b] * size
        return [u + v for u, v in zip(a, b, strict=True)]
    return a + b


def _nonzero(value):
    return any(v != 0.0 for v in value) if isinstance(value, list) else value != 0.0


def bearing_entries(bearing, rigid_stiffness, *, undamped=False):
    """``(speeds, {our coefficient name: value})`` of one request bearing.

    The isotropic form ``{"x", "k", "c"}`` (``k`` null or infinite: rigid, given
    ``rigid_stiffness``) or the matrix form with any of ``kyy, kyz, kzy, kzz, cyy,
    cyz, czy, czz, myy, myz, mzy, mzz`` (missing: 0), each a number or, with
    ``"speeds"`` (rad/s, the spin speeds of a coefficient table), a list of one value
    per speed. ``undamped`` sets the damping to zero.
    """
    matrix = [key for key in ROSS_COEFFICIENTS if key in bearing]
    if "k" in bearing or "c" in bearing:
        if matrix or bearing.get("speeds") is not None:
            raise ValueError("a bearing has either k and c or the matrix entries, not both")
        k = bearing.get("k")
        k = rigid_stiffness if k is None or math.isinf(float(k)) else float(k)
        c = float(bearing.get("c", 0.0) or 0.0)
        entries = dict.fromkeys(ROSS_COEFFICIENTS, 0.0)
        entries.update(kyy=k, kzz=k, cyy=c, czz=c)
        speeds = None
    else:
        speeds = bearing.get("speeds")
        speeds = None if speeds is None else [float(v) for v in speeds]
        entries = {}
        for key in ROSS_COEFFICIENTS:
            value = bearing.get(key, 0.0)
            if isinstance(value, list):
                if speeds is None or len(value) != len(speeds):
                    raise ValueError(f"bearing {key}: a list needs one value per speed")
                entries[key] = [float(v) for v in value]
            else:
                entries[key] = float(value or 0.0)
    if undamped:
        entries.update(dict.fromkeys(DAMPING_COEFFICIENTS, 0.0))
    return speeds, entries


def bearing_damped(bearing):
    """True if a request bearing has any damping coefficient."""
    _, entries = bearing_entries(bearing, 1.0)
    return any(_nonzero(entries[key]) for key in DAMPING_COEFFICIENTS)


def _ross_coefficients(entries):
    return {ROSS_COEFFICIENTS[key]: value for key, value in entries.items()}


# -------------------------------------------------------------------------- model


def build_rotor(rs, rotor, nodes, elements, tol, *, rigid_stiffness=None, undamped=False):
    beam = rotor.get("beam", "timoshenko")
    if beam not in ("timoshenko", "rayleigh", "euler-bernoulli"):
        raise ValueError(f"unknown beam model {beam!r}")
    shear = beam == "timoshenko"
    rotary = beam != "euler-bernoulli"
    gyroscopic = bool(rotor.get("shaft_gyroscopic", True))
    materials = {}
    shaft = []
    kappas = []
    bending = 0.0
    for index, length in elements:
        segment = rotor["segments"][index]
        key = (float(segment["E"]), float(segment["G"]), float(segment["rho"]))
        if key not in materials:
            materials[key] = rs.Material(
                name=f"rotorbeam_material_{len(materials)}", rho=key[2], E=key[0], G_s=key[1]
            )
        element = rs.ShaftElement(
            L=length,
            idl=float(segment.get("inner_diameter", 0.0) or 0.0),
            odl=float(segment["diameter"]),
            material=materials[key],
            shear_effects=shear,
            rotary_inertia=rotary,
            gyroscopic=gyroscopic,
        )
        given = segment.get("shear_coefficient")
        if shear and given is not None:
            element.kappa = float(given)
            element.phi = (
                12.0
                * element.material.E
                * element.Ie
                / (element.material.G_s * element.kappa * element.A * element.L**2)
            )
        kappas.append(float(element.kappa) if shear else None)
        bending = max(bending, 12.0 * element.material.E * element.Ie / element.L**3)
        shaft.append(element)

    if rigid_stiffness is None:
        rigid_stiffness = 1e6 * bending
    disks = []
    disk_nodes = []
    for disk in rotor.get("disks", []):
        n = node_at(nodes, float(disk["x"]), tol)
        disk_nodes.append(n)
        disks.append(
            rs.DiskElement(
                n=n,
                m=float(disk["mass"]),
                Id=float(disk.get("Jd", 0.0)),
                Ip=float(disk.get("Jp", 0.0)),
            )
        )
    supports = {}
    bearing_nodes = []
    for bearing in rotor.get("bearings", []):
        n = node_at(nodes, float(bearing["x"]), tol)
        bearing_nodes.append(n)
        speeds, entries = bearing_entries(bearing, rigid_stiffness, undamped=undamped)
        if n in supports:  # two supports on one node: add their coefficients
            old_speeds, old = supports[n]
            if old_speeds != speeds:
                raise ValueError(
                    f"two bearings at node {n} with different speed tables cannot be added"
                )
            entries = {key: _add(old[key], entries[key]) for key in entries}
        supports[n] = (speeds, entries)
    bearings = [
        rs.BearingElement(n=n, **_ross_coefficients(entries), speed=speeds)
        for n, (speeds, entries) in sorted(supports.items())
        if any(_nonzero(v) for v in entries.values())
    ]
    model = rs.Rotor(shaft, disks, bearings)
    mesh = {
        "nodes_x": nodes,
        "n_elements": len(shaft),
        "element_lengths": [length for _, length in elements],
        "element_segment": [index for index, _ in elements],
        "kappa": kappas,
        "disk_nodes": disk_nodes,
        "bearing_nodes": bearing_nodes,
        "rigid_stiffness": rigid_stiffness,
        "ndof": int(model.ndof),
        "dof_per_node": int(model.number_dof),
    }
    return model, mesh


# -------------------------------------------------------------------------- tasks


def _whirl(shape):
    return None if shape.whirl is None else str(shape.whirl).lower()


def clear_caches(model):
    """Empty ROSS's per-instance caches (``methodtools.lru_cache`` on ``run_modal`` and
    ``_run_freq_response``); the class-level ``cache_clear`` does not reach them."""
    model.run_modal.cache_clear()
    model._run_freq_response.cache_clear()


def modal_at(model, speed, modes, sparse):
    limit = 2 * model.ndof - 4
    num = min(limit, 2 * (modes + 4))
    while True:
        result = model.run_modal(speed, num_modes=num, sparse=sparse)
        lateral = [i for i, shape in enumerate(result.shapes) if shape.mode_type == "Lateral"]
        if len(lateral) >= modes or num >= limit:
            break
        num = min(limit, 2 * num)
    chosen = lateral[:modes]
    top = result.wd[chosen[-1]] if chosen else math.inf
    records = []
    for i in chosen:
        records.append(
            {
                "wn": _float(result.wn[i]),
                "wd": _float(result.wd[i]),
                "log_dec": _float(result.log_dec[i]),
                "damping_ratio": _float(result.damping_ratio[i]),
                "whirl": _whirl(result.shapes[i]),
                "eigenvalue": _complex_pair(complex(result.evalues[i])),
            }
        )
    others = [
        {"wd": _float(result.wd[i]), "type": result.shapes[i].mode_type.lower()}
        for i, shape in enumerate(result.shapes)
        if shape.mode_type != "Lateral" and result.wd[i] <= top
    ]
    return {"speed": float(speed), "modes": records, "other_modes": others}


def run_modal_task(rs, model, mesh, task):
    modes = int(task.get("modes", 6))
    sparse = bool(task.get("sparse", True))
    clear_caches(model)
    return {"speeds": [modal_at(model, float(s), modes, sparse) for s in task["speeds"]]}


def run_unbalance_task(rs, model, mesh, task, rotor, tol):
    import numpy as np

    speeds = np.asarray([float(s) for s in task["speeds"]], dtype=float)
    nodes = mesh["nodes_x"]
    targets = [node_at(nodes, float(x), tol) for x in task["positions"]]
    unbalanced = [
        (n, float(d["mass"]) * float(d.get("eccentricity", 0.0)), float(d.get("phase", 0.0)))
        for n, d in zip(mesh["disk_nodes"], rotor.get("disks", []), strict=True)
        if float(d["mass"]) * float(d.get("eccentricity", 0.0)) != 0.0
    ]
    dof = model.number_dof
    X = np.zeros((len(speeds), len(targets)), dtype=complex)
    Y = np.zeros_like(X)
    if unbalanced and len(speeds):
        # ROSS keeps the full ndof x ndof x n_speeds FRF three times over: chunk it.
        chunk = max(1, int(2e8 // (48 * model.ndof**2)))
        node_list = [u[0] for u in unbalanced]
        magnitudes = [u[1] for u in unbalanced]
        phases = [u[2] for u in unbalanced]
        for start in range(0, len(speeds), chunk):
            part = speeds[start : start + chunk]
            clear_caches(model)
            response = model.run_unbalance_response(
                node=node_list,
                unbalance_magnitude=magnitudes,
                unbalance_phase=phases,
                speed_range=part,
            )
            resp = response.forced_resp  # (ndof, n_speeds)
            for j, n in enumerate(targets):
                X[start : start + len(part), j] = resp[dof * n + 0, :]
                Y[start : start + len(part), j] = resp[dof * n + 1, :]
            del response, resp
            clear_caches(model)
    forward = (X + 1j * Y) / 2.0
    backward = (np.conj(X) + 1j * np.conj(Y)) / 2.0
    positions = []
    for j, (x, n) in enumerate(zip(task["positions"], targets, strict=True)):
        positions.append(
            {
                "x": float(x),
                "node": n,
                "node_x": nodes[n],
                "W_forward": [_complex_pair(v) for v in forward[:, j]],
                "W_backward": [_complex_pair(v) for v in backward[:, j]],
                "amplitude": [_float(v) for v in np.abs(forward[:, j])],
                "phase": [_float(v) for v in np.angle(forward[:, j])],
                "major": [_float(v) for v in np.abs(forward[:, j]) + np.abs(backward[:, j])],
                "minor": [
                    _float(v) for v in np.abs(np.abs(forward[:, j]) - np.abs(backward[:, j]))
                ],
                "x_phasor": [_complex_pair(v) for v in X[:, j]],
                "y_phasor": [_complex_pair(v) for v in Y[:, j]],
            }
        )
    return {"speeds": [float(s) for s in speeds], "positions": positions}


def run_critical_task(rs, model, mesh, task, rotor, nodes, elements, tol, rigid):
    count = int(task.get("count", 3))
    undamped = bool(task.get("undamped", True))
    rtol = float(task.get("rtol", 1e-10))
    if undamped and any(bearing_damped(b) for b in rotor.get("bearings", [])):
        model, _ = build_rotor(
            rs, rotor, nodes, elements, tol, rigid_stiffness=rigid, undamped=True
        )
    num_modes = min(2 * model.ndof - 4, 2 * (2 * count + 4))
    clear_caches(model)
    result = model.run_critical_speed(num_modes=num_modes, rtol=rtol)
    wn, wd = result.wn(), result.wd()
    found = []
    for i in range(len(wd)):
        whirl = result.whirl_direction[i]
        whirl = None if whirl is None or str(whirl) == "None" else str(whirl).lower()
        found.append(
            {
                "wn": _float(wn[i]),
                "wd": _float(wd[i]),
                "log_dec": _float(result.log_dec[i]),
                "damping_ratio": _float(result.damping_ratio[i]),
                "whirl": whirl,
            }
        )
    lateral = [f for f in found if f["whirl"] is not None]
    lateral.sort(key=lambda f: math.inf if f["wd"] is None else f["wd"])
    return {
        "undamped": undamped,
        "forward": [f for f in lateral if f["whirl"] == "forward"][:count],
        "backward": [f for f in lateral if f["whirl"] == "backward"][:count],
        "all": found,
    }


LATERAL_DOFS = (0, 1, 3, 4)  # x, y, alpha, beta of each node (ROSS's dof_mapping)


def run_synchronous_task(rs, model, mesh, task, rotor, nodes, elements, tol, rigid):
    import numpy as np
    import scipy.linalg

    count = int(task.get("count", 4))
    if any(bearing_damped(b) for b in rotor.get("bearings", [])):
        model, _ = build_rotor(
            rs, rotor, nodes, elements, tol, rigid_stiffness=rigid, undamped=True
        )
    per_node = model.number_dof
    n_nodes = model.ndof // per_node
    lateral = np.array([per_node * n + d for n in range(n_nodes) for d in LATERAL_DOFS])
    full_K = np.asarray(model.K(0.0))
    other = np.setdiff1d(np.arange(model.ndof), lateral)
    coupling = float(np.abs(full_K[np.ix_(lateral, other)]).max(initial=0.0))
    K = full_K[np.ix_(lateral, lateral)]
    M = np.asarray(model.M(0.0))[np.ix_(lateral, lateral)]
    G = np.asarray(model.G())[np.ix_(lateral, lateral)]
    K = 0.5 * (K + K.T)
    M = 0.5 * (M + M.T)
    G = 0.5 * (G - G.T)
    # (K - Omega^2 (M - j G)) u = 0  <=>  (M - j G) u = nu K u, nu = 1 / Omega^2.
    wanted = min(K.shape[0], 4 * count + 8)
    nu, vectors = scipy.linalg.eigh(
        M - 1j * G, K, subset_by_index=[K.shape[0] - wanted, K.shape[0] - 1]
    )
    keep = nu > 64.0 * np.finfo(float).eps * np.abs(nu).max()
    speeds = 1.0 / np.sqrt(nu[keep])
    vectors = vectors[:, keep]
    x = vectors[0::4, :]
    y = vectors[1::4, :]
    plus = np.linalg.norm(x + 1j * y, axis=0)
    minus = np.linalg.norm(x - 1j * y, axis=0)
    forward = plus > minus
    order = np.argsort(speeds)
    result = {
        "forward": [float(v) for v in speeds[order][forward[order]][:count]],
        "backward": [float(v) for v in speeds[order][~forward[order]][:count]],
        "whirl_purity": float((np.minimum(plus, minus) / np.maximum(plus, minus)).max()),
        "lateral_coupling": coupling,
    }
    if task.get("rouch"):
        clear_caches(model)
        modes = min(model.ndof - 2, 2 * (2 * count + 6))
        modal = model.run_modal(0.0, num_modes=modes, synchronous=True)
        found = sorted(
            float(modal.wd[i])
            for i, shape in enumerate(modal.shapes)
            if shape.mode_type == "Lateral" and modal.wd[i] > 0
        )
        # Its dense eig sometimes keeps a near-zero lateral root (round-off of the
        # rigid-body motions): drop what is far below the lowest critical speed.
        floor = 1e-2 * float(speeds.min()) if speeds.size else 0.0
        result["rouch_dropped"] = [v for v in found if v <= floor]
        # ROSS reports each isotropic critical speed twice (x and y): keep one of each.
        distinct = []
        for value in (v for v in found if v > floor):
            if not distinct or value > distinct[-1] * (1.0 + 1e-7):
                distinct.append(value)
        result["rouch_forward"] = distinct[:count]
        clear_caches(model)
    return result


def _on_supports(rotor, k):
    """The request rotor with every bearing an isotropic undamped support ``k`` (N/m)."""
    return dict(
        rotor,
        bearings=[{"x": float(b["x"]), "k": float(k), "c": 0.0} for b in rotor.get("bearings", [])],
    )


def run_ucs_task(rs, model, mesh, task, rotor, nodes, elements, tol, rigid):
    import numpy as np

    start, stop = (float(v) for v in task["exponents"])
    num = int(task.get("num", 20))
    count = int(task.get("count", 4))
    synchronous = bool(task.get("synchronous", True))
    clear_caches(model)
    ucs = model.run_ucs(
        stiffness_range=(start, stop), num=num, num_modes=4 * count, synchronous=synchronous
    )
    wn = np.asarray(ucs.wn, dtype=float)  # (count, num)
    result = {
        "synchronous": synchronous,
        "stiffness": [float(k) for k in ucs.stiffness_log],
        "forward": [[_float(v) for v in wn[:, i]] for i in range(wn.shape[1])],
        "intersections": {
            "stiffness": [float(v) for v in ucs.intersection_points["x"]],
            "speed": [float(v) for v in ucs.intersection_points["y"]],
        },
    }
    if task.get("pencil"):
        pencil = []
        for k in ucs.stiffness_log:
            supported = _on_supports(rotor, k)
            model_k, _ = build_rotor(rs, supported, nodes, elements, tol, rigid_stiffness=rigid)
            sync = run_synchronous_task(
                rs, model_k, mesh, {"count": count}, supported, nodes, elements, tol, rigid
            )
            pencil.append(sync["forward"])
        result["pencil_forward"] = pencil
    clear_caches(model)
    return result


def _first_forward_lateral(rs, rotor, nodes, elements, tol, rigid, speed, x, q, modes):
    """Lowest lateral forward mode of the rotor with ``kxy = Q, kyx = -Q`` at ``x``."""
    coupled = dict(rotor, bearings=[*rotor.get("bearings", []), {"x": x, "kyz": q, "kzy": -q}])
    model, _ = build_rotor(rs, coupled, nodes, elements, tol, rigid_stiffness=rigid)
    entry = modal_at(model, speed, modes, True)
    forward = [
        m
        for m in entry["modes"]
        if m["whirl"] == "forward"
        and m["damping_ratio"] is not None
        and m["damping_ratio"] < 0.99
        and m["wd"] is not None
        and m["wd"] > 0
    ]
    if not forward:
        raise ValueError(f"no lateral forward mode among the first {modes} at Q = {q} N/m")
    first = min(forward, key=lambda m: m["wd"])
    return first, entry


def run_level1_task(rs, model, mesh, task, rotor, nodes, elements, tol, rigid):
    import numpy as np
    import scipy.optimize

    speed = float(task["speed"])
    x = float(task["position"])
    start, stop, num = task["q_range"]
    start, stop, num = float(start), float(stop), int(num)
    modes = int(task.get("modes", 6))
    node = node_at(nodes, x, tol)
    model.rated_w = speed
    clear_caches(model)
    own = model.run_level1(n=node, stiffness_range=(start, stop), num=num)
    clear_caches(model)
    q = np.linspace(start, stop, num)
    log_dec, frequency, picks = [], [], []
    for value in q:
        first, entry = _first_forward_lateral(
            rs, rotor, nodes, elements, tol, rigid, speed, x, float(value), modes
        )
        log_dec.append(first["log_dec"])
        frequency.append(first["wd"])
    ross_log_dec = [float(v) for v in own.log_dec]
    for value, mine in zip(ross_log_dec, log_dec, strict=True):
        picks.append(abs(value - mine) <= 1e-9 * max(1.0, abs(mine)))
    result = {
        "speed": speed,
        "position": x,
        "node": node,
        "node_x": nodes[node],
        "q": [float(v) for v in q],
        "ross_q": [float(v) for v in own.stiffness_range],
        "ross_log_dec": ross_log_dec,
        "log_dec": log_dec,
        "frequency": frequency,
        "ross_pick_is_forward_lateral": picks,
        "q_0": None,
        "frequency_at_q_0": None,
        "brent_evaluations": 0,
    }
    if task.get("q_0"):
        values = np.asarray(log_dec, dtype=float)
        change = np.flatnonzero((values[:-1] > 0) & (values[1:] <= 0))
        if change.size:
            j = int(change[0])
            calls = [0]

            def decrement(v):
                calls[0] += 1
                return _first_forward_lateral(
                    rs, rotor, nodes, elements, tol, rigid, speed, x, float(v), modes
                )[0]["log_dec"]

            q_0 = scipy.optimize.brentq(decrement, q[j], q[j + 1], xtol=1e-9 * q[j + 1], rtol=1e-12)
            first, _ = _first_forward_lateral(
                rs, rotor, nodes, elements, tol, rigid, speed, x, float(q_0), modes
            )
            result.update(q_0=float(q_0), frequency_at_q_0=first["wd"], brent_evaluations=calls[0])
    return result


# --------------------------------------------------------------------------- main


def _run_one(rs, np, rotor, elements_per_segment, tasks, options):
    extra = [x for t in tasks if t.get("kind") == "unbalance" for x in t.get("positions", [])]
    extra += [t["position"] for t in tasks if t.get("kind") == "level1"]
    nodes, elements, tol = build_mesh(rotor, int(elements_per_segment), extra)
    start = time.perf_counter()
    model, mesh = build_rotor(
        rs, rotor, nodes, elements, tol, rigid_stiffness=options.get("rigid_stiffness")
    )
    build_s = time.perf_counter() - start
    rigid = mesh["rigid_stiffness"]

    results = []
    for task in tasks:
        kind = task.get("kind")
        if kind == "modal":
            call = lambda task=task: run_modal_task(rs, model, mesh, task)  # noqa: E731
        elif kind == "unbalance":
            call = lambda task=task: run_unbalance_task(rs, model, mesh, task, rotor, tol)  # noqa: E731
        elif kind == "critical_speeds":
            call = lambda task=task: run_critical_task(  # noqa: E731
                rs, model, mesh, task, rotor, nodes, elements, tol, rigid
            )
        elif kind == "synchronous":
            call = lambda task=task: run_synchronous_task(  # noqa: E731
                rs, model, mesh, task, rotor, nodes, elements, tol, rigid
            )
        elif kind in ("ucs", "level1"):
            runner = run_ucs_task if kind == "ucs" else run_level1_task
            call = lambda task=task, runner=runner: runner(  # noqa: E731
                rs, model, mesh, task, rotor, nodes, elements, tol, rigid
            )
        else:
            results.append({"kind": kind, "error": f"unknown task kind {kind!r}"})
            continue
        caught = []
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                t0 = time.perf_counter()
                entry = call()
                first = time.perf_counter() - t0
                times = []
                for _ in range(int(task.get("repeat", 0) or 0)):
                    t0 = time.perf_counter()
                    call()
                    times.append(time.perf_counter() - t0)
            entry["timing"] = {"first_call_s": first, "times_s": times}
        except Exception as error:  # one task failing should not hide the others
            entry = {
                "error": f"{type(error).__name__}: {error}",
                "traceback": traceback.format_exc(),
            }
        entry["kind"] = kind
        entry["warnings"] = sorted({str(w.message) for w in caught})
        results.append(entry)
    return {"mesh": mesh, "timing": {"build_s": build_s}, "tasks": results}


def run_file(rs, request):
    """A ROSS rotor file (``Rotor.load``) on ROSS's own refinements of its mesh.

    Request ``{"file": PATH, "speed": rad/s, "modes": N, "subdivisions": [1, 2, 4],
    "sparse": true}``: for each ``s`` the rotor's shaft intervals are cut into ``s``
    equal elements (``Rotor.refine(s)``; 1 is the file's mesh) and ``modal_at``
    (above) gives its lowest ``modes`` lateral modes at ``speed``. Result
    ``{"file", "mass", "meshes": [{"subdivisions", "elements", "modal"}]}``.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rotor = rs.Rotor.load(request["file"])
    meshes = []
    for count in request.get("subdivisions", [1]):
        model = rotor if int(count) == 1 else rotor.refine(int(count))
        start = time.perf_counter()
        modal = modal_at(
            model, float(request["speed"]), int(request.get("modes", 6)),
            bool(request.get("sparse", True)),
        )  # fmt: skip
        meshes.append(
            {
                "subdivisions": int(count),
                "elements": len(model.shaft_elements),
                "modal": modal,
                "seconds": time.perf_counter() - start,
            }
        )
    return {
        "file": str(request["file"]),
        "mass": float(rotor.m),
        "load_warnings": [str(w.message) for w in caught],
        "meshes": meshes,
    }


def run(request):
    options = request.get("options") or {}
    if options.get("disable_jit"):
        os.environ["NUMBA_DISABLE_JIT"] = "1"
    start = time.perf_counter()
    import numpy as np
    import ross as rs

    import_s = time.perf_counter() - start
    header = {
        "runner_version": RUNNER_VERSION,
        "ross_version": rs.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "jit_disabled": os.environ.get("NUMBA_DISABLE_JIT") == "1",
    }
    if "file" in request:
        return {**header, "timing": {"import_s": import_s}, **run_file(rs, request)}
    if "runs" in request:
        runs = []
        for spec in request["runs"]:
            start = time.perf_counter()
            one = _run_one(
                rs, np, spec["rotor"], spec["elements_per_segment"], spec.get("tasks", []), options
            )
            one["timing"]["total_s"] = time.perf_counter() - start
            one["label"] = spec.get("label", "")
            one["elements_per_segment"] = int(spec["elements_per_segment"])
            runs.append(one)
        return {**header, "timing": {"import_s": import_s}, "runs": runs}
    one = _run_one(
        rs, np, request["rotor"], request["elements_per_segment"], request.get("tasks", []), options
    )
    return {
        **header,
        "timing": {"import_s": import_s, "build_s": one["timing"]["build_s"]},
        "mesh": one["mesh"],
        "tasks": one["tasks"],
    }


def main(argv):
    if len(argv) != 3:
        print("usage: ross_runner.py REQUEST.json RESULT.json", file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as handle:
        request = json.load(handle)
    try:
        result = run(request)
        code = 0
    except Exception as error:
        result = {"error": f"{type(error).__name__}: {error}", "traceback": traceback.format_exc()}
        code = 1
    with open(argv[2], "w", encoding="utf-8") as handle:
        json.dump(result, handle, allow_nan=False)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv))
