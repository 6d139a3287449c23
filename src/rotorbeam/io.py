"""Model files: TOML, read into a :class:`~rotorbeam.model.Rotor` in SI units.

A bare number is SI, as below; any number may instead be a string with its unit
(``length = "120 mm"``, ``speeds = ["3000 rpm", "100 Hz"]``, ``kyy = "1.2e5 lbf/in"``),
converted to SI on load by :mod:`rotorbeam.units`, whose table ``FIELDS`` gives each
field's dimension. The schema (a contract: extend it, don't change it)::

    [model]                       # optional
    name = "..."                  # optional
    beam = "timoshenko"           # "timoshenko" | "rayleigh" | "euler-bernoulli"
    shaft_gyroscopic = true       # the paper's "GM of shaft" switch

    [materials.steel]             # any number of named materials
    E = 210e9                     # Pa; give exactly two of E, G (Pa), nu
    nu = 0.3
    rho = 7900                    # kg/m^3

    [[segments]]                  # left to right, uniform each
    length = 0.1                  # m
    diameter = 0.02               # m
    inner_diameter = 0.0          # optional, m
    material = "steel"
    shear_coefficient = 0.75      # optional; default: Cowper's formula
    layers = [                    # optional: concentric layers moving with it, e.g. a
      { diameter = 0.03, inner_diameter = 0.02, material = "lead", mass_only = true },
    ]                             # sleeve (mass_only: no stiffness; shear_coefficient too)

    [[disks]]                     # rigid disks, any number
    x = 0.1                       # m, anywhere on the shaft
    mass = 4.91                   # kg
    Jd = 0.0124                   # kg m^2
    Jp = 0.0248                   # kg m^2
    eccentricity = 1e-6           # optional, m
    phase = 0.785398              # optional, rad

    [[disks]]                     # or from its geometry (module disks): a hollow cylinder
    x = 0.6
    outer_diameter = 0.2          # m
    inner_diameter = 0.04         # optional, m; default: the shaft's diameter at x
    width = 0.02                  # m
    material = "steel"            # a name from [materials], or rho = 7850 (kg/m^3)
    unbalance = 5e-6              # kg m ("5 g mm"), instead of eccentricity; or
    # grade = "G2.5"              # ISO 21940-11 balance grade, with
    # grade_speed = 314.16        # its speed, rad/s ("3000 rpm"): e = G / grade_speed

    [[bearings]]                  # isotropic supports, any number
    x = 0.0                       # m
    k = 1e8                       # N/m (inf: rigid)
    c = 2000                      # optional, N s/m

    [[bearings]]                  # or 2x2 matrices (both direct entries of each family)
    x = 1.0                       # m
    name = "NDE journal"          # optional label
    kyy = 2e8                     # N/m: kyy, kyz, kzy, kzz
    kyz = 5e7
    kzy = -5e7
    kzz = 3e8
    cyy = 2e4                     # N s/m: cyy, cyz, czy, czz
    czz = 3e4
    myy = 1.5                     # kg, added mass: myy, myz, mzy, mzz
    mzz = 1.5
    allow_negative = false        # optional: accept negative direct coefficients

    [[bearings]]                  # speed-dependent: one value per speed
    x = 1.0
    speeds = [300.0, 600.0, 900.0]    # rad/s, strictly increasing, >= 2
    kyy = [1.0e8, 1.2e8, 1.3e8]       # a single number is constant over the table
    kzz = [1.5e8, 1.6e8, 1.7e8]
    cyy = 2e4
    czz = 2e4

    [[bearings]]                  # torsional / axial supports (module torsion), optional
    x = 0.0                       # on any bearing, or alone
    kt = 1e6                      # N m/rad to ground (inf: clamped); ct: N m s/rad
    kx = 1e8                      # N/m, thrust bearing (inf: fixed); cx: N s/m

    [[bearings]]                  # or the table from a CSV file (module bearing_table)
    x = 1.0
    table = "journal.csv"         # relative to the model file's folder

A disk has ``x`` and either ``mass, Jd, Jp`` or ``outer_diameter, width`` and one of
``material``, ``rho`` (``inner_diameter`` optional; at a step of the shaft it is
required), and at most one of ``eccentricity``, ``unbalance`` and ``grade`` (which
needs ``grade_speed``); the loader turns each form into the disk's mass, ``Jd``, ``Jp``
and eccentricity (:func:`read_model` keeps what it derived).

A bearing needs ``x`` and coefficients: ``k``/``c``, matrix entries or a ``table``
(one of these forms only). Incomplete data is refused, never read as zero: ``c``
without ``k`` (``k = 0`` for a damper only); matrix entries or CSV columns without both
direct entries of their family (``kyy``, ``kzz`` always; ``cyy``, ``czz`` with any
damping; ``myy``, ``mzz`` with any added mass). A missing cross-coupled entry is 0.
Between the speeds of a table the coefficients are
interpolated by PCHIP; outside they are held at the end rows, with a warning.

    [analysis]                    # optional: what the report analyses
    speed_range = [0.0, 4000.0]   # rad/s
    speed_points = 2000
    modes = 4
    operating_range = [300.0, 350.0]  # rad/s
    allowable_stress = 410e6      # Pa
    units = "rpm,um,pk-pk"        # tables for people: see rotorbeam.display

    [machine]                     # optional: the API 684 / 617 checks (module machine)
    min_speed = 942.5             # rad/s, minimum operating speed (required)
    mcs = 1204.3                  # rad/s, maximum continuous speed (required)
    trip = 1264.5                 # rad/s, trip speed
    kind = "centrifugal-compressor"  # | "axial-compressor" | "turbine" | "pump" | "other"
    probes = [0.2, 1.9]           # m, vibration probe positions
    journal_loads = [1200.0, 1300.0]  # N, one per bearing (default: from the weight)

    [[machine.clearances]]        # close clearances, any number
    x = 0.8                       # m
    diametral = 4e-4              # m, minimum diametral clearance
    name = "impeller 3 eye seal"  # optional label

    [[machine.stages]]            # stages for the Level I q_A, any number
    x = 0.8                       # m
    power = 1.2e6                 # W, rated power of the stage
    diameter = 0.38               # m, impeller diameter D_c
    height = 0.012                # m, smallest flow-path height H_c
    density_ratio = 1.3           # discharge over suction gas density (>= 1)

Every error names the field the way the file does (``segments[3].diameter``),
the value and what is allowed. Tables and array items are numbered from 1, as a person
counts them: ``segments[1]`` is the first ``[[segments]]`` table.
"""

from __future__ import annotations

from rotorbeam.model_file import Derived, ModelFile
from rotorbeam.model_writer import dump_model
from rotorbeam.readers.toml_model import load_model, parse_model, parse_model_file, read_model

# The reader is rotorbeam.readers.toml_model (its sections in rotorbeam.readers.toml_disks,
# rotorbeam.readers.toml_bearings and rotorbeam.readers.toml_schema), the writer
# rotorbeam.model_writer; they are named here: ``from rotorbeam.io import read_model``.
__all__ = [
    "load_model",
    "parse_model",
    "parse_model_file",
    "dump_model",
    "read_model",
    "ModelFile",
    "Derived",
]
