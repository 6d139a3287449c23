"""Trains: a geared train against its single-speed equivalent, the rigid-coupling limit,
and the train file (units, errors naming the field)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

import rotorbeam as rb
from rotorbeam.errors import RotorbeamError
from rotorbeam.model import Disk, Material, Segment
from rotorbeam.torsion import Coupling, Gear, Shaft, Train, load_train, network, torsional
from rotorbeam.torsion.solve import tree_solve
from rotorbeam.torsion.system import reference_stiffness, system_matrix

STEEL = Material(E=211e9, G=81.2e9, rho=7810.0)


def _motor() -> Shaft:
    return Shaft(
        segments=[Segment(0.4, 0.09, STEEL), Segment(0.6, 0.07, STEEL)],
        disks=[Disk(0.0, 200.0, 0.0, 2.0), Disk(1.0, 40.0, 0.0, 0.5)],
        name="motor",
    )


def _pinion(diameter_scale: float = 1.0, inertia_scale: float = 1.0) -> Shaft:
    return Shaft(
        segments=[
            Segment(0.25, 0.05 * diameter_scale, STEEL),
            Segment(0.35, 0.04 * diameter_scale, STEEL),
        ],
        disks=[
            Disk(0.0, 3.0, 0.0, 0.02 * inertia_scale),
            Disk(0.6, 20.0, 0.0, 0.3 * inertia_scale),
        ],
        name="pinion",
    )


def _joined(first: Shaft, second: Shaft) -> Shaft:
    """``first`` then ``second`` as one shaft (``second``'s x shifted by first's length)."""
    shift = first.length
    return Shaft(
        segments=first.segments + second.segments,
        disks=first.disks + tuple(Disk(d.x + shift, d.mass, 0.0, d.Jp) for d in second.disks),
    )


@pytest.mark.parametrize("ratio", [3.0, 0.4])
def test_a_geared_train_equals_its_single_speed_equivalent(ratio):
    # Referred to the motor's speed, the pinion's inertias and stiffnesses are times n^2:
    # its inertias Jp n^2 and its sections J n^2 (the diameter times sqrt(n), a solid
    # section, so G J and rho J both scale by n^2 and the wave speed stays).
    train = Train(shafts=(_motor(), _pinion()), gears=(Gear((1, 2), (1.0, 0.0), ratio),))
    equivalent = _joined(_motor(), _pinion(math.sqrt(ratio), ratio**2))
    geared = torsional(train, count=6)
    single = torsional(equivalent, count=6)
    # Both narrowed to ulps; the referred sections round at 1e-16: 1e-12.
    np.testing.assert_allclose(geared.frequency, single.frequency, rtol=1e-12)
    assert geared.rigid_modes == single.rigid_modes == 1
    # The rigid-body mode turns the pinion -n times the motor (the mesh reverses).
    on_pinion = geared.shaft == 2
    np.testing.assert_allclose(geared.rigid_shape[~on_pinion], 1.0, atol=1e-9)
    np.testing.assert_allclose(geared.rigid_shape[on_pinion], -ratio, rtol=1e-9)
    # Each mode turns the pinion's far end -n times the equivalent's (referred) far end,
    # relative to the motor's end at x = 0 (the same mode, any scale).
    for mode in range(3):
        geared_end = geared.shape[mode][on_pinion][-1] / geared.shape[mode][0]
        single_end = single.shape[mode][-1] / single.shape[mode][0]
        assert geared_end == pytest.approx(-ratio * single_end, rel=1e-9)


def test_a_mesh_stiffness_is_a_spring_referred_to_the_first_shaft():
    # A finite mesh k (N m/rad on the motor's side) = the referred pinion on a coupling k.
    k = 2e6
    ratio = 2.5
    train = Train(
        shafts=(_motor(), _pinion()),
        gears=(Gear((1, 2), (1.0, 0.0), ratio, mesh_stiffness=k),),
    )
    coupled = Train(
        shafts=(_motor(), _pinion(math.sqrt(ratio), ratio**2)),
        couplings=(Coupling((1, 2), k),),
    )
    np.testing.assert_allclose(
        torsional(train, 6).frequency, torsional(coupled, 6).frequency, rtol=1e-12
    )


def test_a_stiff_coupling_joins_two_shafts_into_one():
    one = torsional(_joined(_motor(), _pinion()), count=4).frequency
    rigid = torsional(
        Train(shafts=(_motor(), _pinion()), couplings=(Coupling((1, 2), math.inf),)), 4
    )
    np.testing.assert_allclose(rigid.frequency, one, rtol=1e-12)
    # A finite coupling converges to it as 1/k (the compliance 1/k adds to the shaft's).
    stiffness = np.array([1e8, 1e9, 1e10, 1e11])
    errors = [
        abs(
            torsional(
                Train(shafts=(_motor(), _pinion()), couplings=(Coupling((1, 2), k),)), 4
            ).frequency[0]
            / one[0]
            - 1
        )
        for k in stiffness
    ]
    slope = np.polyfit(np.log(stiffness), np.log(errors), 1)[0]
    assert abs(slope + 1.0) < 0.02, slope


def _write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


MOTOR = """
[model]
name = "motor"
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810
[[segments]]
length = "1000 mm"
diameter = 0.08
material = "steel"
[[disks]]
x = 0.0
mass = 200
Jd = 1
Jp = 2.0
[[disks]]
x = 1.0
mass = 40
Jd = 0.3
Jp = 0.5
"""

PINION = """
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810
[[segments]]
length = 0.6
diameter = 0.05
material = "steel"
[[disks]]
x = 0.0
mass = 3
Jd = 0.01
Jp = 0.02
[[disks]]
x = 0.6
mass = 20
Jd = 0.2
Jp = 0.3
"""


def test_a_train_file_reads_with_units_and_runs(tmp_path):
    _write(tmp_path, "motor.toml", MOTOR)
    _write(tmp_path, "pinion.toml", PINION)
    path = _write(
        tmp_path,
        "train.toml",
        """
[train]
name = "motor and pinion"
operating_range = ["1480 rpm", "1500 rpm"]
[[train.shafts]]
model = "motor.toml"
[[train.shafts]]
model = "pinion.toml"
name = "pinion"
[[train.gears]]
shafts = [1, 2]
at = ["1000 mm", 0.0]
ratio = 3.0
teeth = [87, 29]
""",
    )
    train = load_train(path)
    assert [s.name for s in train.shafts] == ["motor", "pinion"]
    assert train.gears[0].teeth == (87, 29) and train.gears[0].mesh_order == 87.0
    assert train.operating_range == pytest.approx((1480 * math.pi / 30, 1500 * math.pi / 30))
    direct = Train(
        shafts=(
            rb.torsion.load_shaft(tmp_path / "motor.toml"),
            rb.torsion.load_shaft(tmp_path / "pinion.toml"),
        ),
        gears=(Gear((1, 2), (1.0, 0.0), 3.0),),
    )
    np.testing.assert_array_equal(torsional(path, 3).frequency, torsional(direct, 3).frequency)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            "[[train.gears]]\nshafts = [1, 2]\nat = [1.0, 0.0]\nratio = 3.0\nteeth = [80, 29]\n",
            "train.gears[1].ratio = 3.0: must be teeth[1] / teeth[2] = 80/29",
        ),
        (
            "[[train.gears]]\nshafts = [1, 3]\nat = [1.0, 0.0]\nratio = 3.0\n",
            "train.gears[1].shafts[2] = 3: there are 2 shafts",
        ),
        (
            "[[train.couplings]]\nshafts = [1, 2]\nstiffness = -5.0\n",
            "train.couplings[1].stiffness = -5.0: must lie in [0, 1e+15] (in N m/rad) or be inf",
        ),
        (
            "[[train.couplings]]\nshafts = [1, 2]\nstiffness = '5 N/m'\n",
            "train.couplings[1].stiffness = '5 N/m': the unit 'N/m' is a stiffness",
        ),
        (
            "[[train.couplings]]\nshafts = [1, 2]\nstiffness = 5e5\nspeed = 3\n",
            "train.couplings[1].speed: unknown key",
        ),
        (
            "[[train.gears]]\nshafts = [1, 2]\nat = [1.7, 0.0]\nratio = 3.0\n",
            "train.gears[1].at[1] = 1.7: is off shaft 1",
        ),
        ("", "shaft 2 of the train is connected to nothing"),
        (
            "[[train.couplings]]\nshafts = [1, 2]\nstiffness = 5e5\n"
            "[[train.gears]]\nshafts = [1, 2]\nat = [0.5, 0.3]\nratio = 3.0\n",
            "close a loop",
        ),
    ],
)
def test_bad_train_files_are_refused_naming_the_field(tmp_path, body, message):
    _write(tmp_path, "motor.toml", MOTOR)
    _write(tmp_path, "pinion.toml", PINION)
    head = (
        '[train]\n[[train.shafts]]\nmodel = "motor.toml"\n[[train.shafts]]\nmodel = "pinion.toml"\n'
    )
    path = _write(tmp_path, "train.toml", head + body)
    with pytest.raises(RotorbeamError) as caught:
        torsional(path, 2)
    assert message in str(caught.value)


def test_axial_takes_one_shaft_only():
    with pytest.raises(RotorbeamError, match="shaft by shaft"):
        rb.axial(Train(shafts=(_motor(), _pinion()), couplings=(Coupling((1, 2), 1e6),)))


def test_three_identical_branches_give_double_roots_and_two_shapes():
    # A hub driving three identical pinions: in the modes where the hub stands still the
    # pinions are clamped at their mesh, and two independent combinations of them (sum
    # zero) share each frequency of the clamped pinion (a double root).
    branches = 3
    hub = Shaft(segments=[Segment(0.5, 0.1, STEEL)], disks=[Disk(0.5, 50.0, 0.0, 1.0)], name="hub")
    train = Train(
        shafts=(hub,) + (_pinion(),) * branches,
        gears=tuple(Gear((1, k), (0.5, 0.0), 2.0) for k in range(2, 2 + branches)),
    )
    result = torsional(train, count=8)
    clamped = Shaft(
        segments=_pinion().segments,
        disks=_pinion().disks,
        bearings=[rb.Bearing(0.0, kt=math.inf)],
    )
    reference = torsional(clamped, count=2).frequency
    for value in reference:
        close = np.flatnonzero(np.abs(result.frequency / value - 1) < 1e-12)
        assert close.size == 2, (value, result.frequency)
        # The two shapes are independent: their pinion parts have rank 2.
        pinions = result.shape[close][:, result.shaft > 1]
        assert np.linalg.matrix_rank(pinions, tol=1e-8) == 2
        # The hub stands still in them.
        np.testing.assert_allclose(result.shape[close][:, result.shaft == 1], 0.0, atol=1e-9)
    assert result.root_count.complete


def _fe_train(train: Train, per_metre: float, top: int = 10) -> np.ndarray:
    """Linear finite elements (consistent mass) on every shaft, couplings as springs
    between their nodes, rigid meshes as the constraint u_b = -n u_a (eliminated by a
    transformation); the lowest frequencies."""
    offsets, nodes_of, elements = [], [], []
    total = 0
    for shaft in train.shafts:
        breaks = sorted({*shaft.segment_ends, *[d.x for d in shaft.disks]})
        ends = np.asarray(shaft.segment_ends)
        nodes = [0.0]
        for left, right in zip(breaks[:-1], breaks[1:], strict=True):
            segment = shaft.segments[int(np.searchsorted(ends, 0.5 * (left + right))) - 1]
            count = max(1, int(math.ceil((right - left) * per_metre)))
            h = (right - left) / count
            for _ in range(count):
                elements.append((total + len(nodes) - 1, segment, h))
                nodes.append(nodes[-1] + h)
        offsets.append(total)
        nodes_of.append(np.array(nodes))
        total += len(nodes)
    stiffness, mass = np.zeros((total, total)), np.zeros((total, total))
    for i, segment, h in elements:
        gj = segment.material.G * segment.polar_inertia
        rj = segment.material.rho * segment.polar_inertia
        stiffness[i : i + 2, i : i + 2] += gj / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
        mass[i : i + 2, i : i + 2] += rj * h / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])

    def node(shaft_number, x):
        nodes = nodes_of[shaft_number - 1]
        return offsets[shaft_number - 1] + int(np.argmin(np.abs(nodes - x)))

    for number, shaft in enumerate(train.shafts, start=1):
        for disk in shaft.disks:
            j = node(number, disk.x)
            mass[j, j] += disk.Jp
    for coupling in train.couplings:
        first, second = coupling.shafts
        at = coupling.at or (train.shafts[first - 1].length, 0.0)
        i, j = node(first, at[0]), node(second, at[1])
        stiffness[np.ix_([i, j], [i, j])] += coupling.stiffness * np.array([[1, -1], [-1, 1]])
    transform = np.eye(total)
    for gear in train.gears:
        i, j = node(gear.shafts[0], gear.at[0]), node(gear.shafts[1], gear.at[1])
        column = np.zeros(total)  # u_j = -n u_i: drop j's column, add it to i's
        transform[:, i] -= gear.ratio * transform[:, j]
        transform[:, j] = column
    keep = np.any(transform != 0, axis=0)
    transform = transform[:, keep]
    k = transform.T @ stiffness @ transform
    m = transform.T @ mass @ transform
    values = scipy.linalg.eigh(k, m, eigvals_only=True, subset_by_index=[0, top])
    return np.sqrt(np.abs(values))


def test_a_geared_and_coupled_train_against_finite_elements():
    # Motor -- coupling -- gearbox wheel shaft -- mesh -- two pinions (a tree): the FE
    # frequencies converge from above to the exact ones (1e-4 at 400 elements per metre),
    # and the FE count below a bound between two exact roots equals the exact count.
    wheel = Shaft(
        segments=[Segment(0.8, 0.1, STEEL)],
        disks=[Disk(0.0, 5.0, 0.0, 0.1), Disk(0.5, 60.0, 0.0, 1.2)],
        name="wheel",
    )
    train = Train(
        shafts=(_motor(), wheel, _pinion(), _pinion()),
        couplings=(Coupling((1, 2), 3e5),),
        gears=(Gear((2, 3), (0.5, 0.0), 3.0), Gear((2, 4), (0.5, 0.6), 2.0)),
    )
    exact = torsional(train, count=7)
    fe = _fe_train(train, 400)
    assert exact.rigid_modes == 1
    np.testing.assert_allclose(fe[1:8], exact.frequency, rtol=1e-4)
    # Upper bounds, up to the dense eigen-solver's rounding (eps lambda_max / lambda_1,
    # some 1e-8 at this mesh): 1e-7.
    assert np.all(fe[1:8] >= exact.frequency * (1 - 1e-7))
    bound = 0.5 * (exact.frequency[-2] + exact.frequency[-1])
    assert int(np.sum(fe < bound)) == 1 + 6


def test_the_tree_solution_is_the_system_matrix_solution():
    # The forced response by elimination along the tree against a dense solve of the
    # bounded system matrix (numpy LU) of a damped geared train: 1e-10.
    train = Train(
        shafts=(_motor(), _pinion(), _pinion()),
        couplings=(Coupling((1, 2), 3e5, damping=40.0),),
        gears=(Gear((1, 3), (0.4, 0.6), 2.5, mesh_stiffness=5e6),),
    )
    net = network(train.shafts, train.links(), kind="torsional")
    omega = np.linspace(10.0, 20000.0, 37)
    rng = np.random.default_rng(3)
    loads = rng.standard_normal((omega.size, net.n_nodes)) + 0j
    state = tree_solve(net, omega, loads, loss=0.02)
    matrix = system_matrix(net, omega, damped=True, loss=0.02)
    rhs = np.zeros(matrix.shape[:2], dtype=complex)
    rhs[:, net.n_members :] = -loads / reference_stiffness(net)
    dense = np.linalg.solve(matrix, rhs[..., None])[..., 0]
    scale = np.max(np.abs(dense), axis=1, keepdims=True)
    np.testing.assert_allclose(state / scale, dense / scale, rtol=0, atol=1e-10)
