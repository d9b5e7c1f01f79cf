"""The robot's compiled kernels against NumPy references written out here.

References: the module chain as the product of constant-curvature sections
(:func:`tendrilsim.kinematics.section_transforms`, the definition in ``robot/_chain.py``'s
docstring); the statics hinge's NumPy formulations of the same arithmetic; the gap Jacobian
against differenced gaps (the principle of virtual work: a gap's rate per radian is the torque of
its unit normal force); LAPACK's solvers for the Newton step.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tendrilsim.kinematics import section_transforms
from tendrilsim.robot import load_robot_scenario, robot_scenario_from_dict, simulate_robot
from tendrilsim.robot._chain import ModuleChain
from tendrilsim.robot._sim import RobotSimulator
from tendrilsim.robot.engines._contact_set import (
    SELF,
    ContactSet,
    _gap_jacobian_numpy,
    compiled,
    contacts_at,
    find_contacts,
    gap_jacobian,
)
from tendrilsim.robot.engines.statics._legacy import ActiveSetHinge as StaticsHinge  # the default
from tendrilsim.robot.engines.statics._legacy import _kkt_solve


def _reference_frames(
    base: np.ndarray, theta: np.ndarray, lengths: np.ndarray, hinges: np.ndarray
) -> np.ndarray:
    """``H_j = F_j Tz(h_j) R_j``, ``F_{j+1} = H_j Tz(l_j - h_j)`` as 4x4 products, with ``R_j``
    the rotation of a section of bending angle ``theta[j, 0]`` in the plane 0, times that of
    ``theta[j, 1]`` in the plane pi/2 (two hinges)."""
    n, H = theta.shape
    R = section_transforms(theta[:, 0], 1.0, 0.0)
    R[:, :3, 3] = 0.0
    if H == 2:
        Rb = section_transforms(theta[:, 1], 1.0, 0.5 * np.pi)
        Rb[:, :3, 3] = 0.0
        R = R @ Rb
    basal = section_transforms(0.0, hinges, 0.0)
    upper = section_transforms(0.0, lengths - hinges, 0.0)
    out = np.empty((2 * n + 1, 4, 4))
    out[0] = F = base
    for m in range(n):
        Hm = F @ basal[m] @ R[m]
        F = Hm @ upper[m]
        out[2 * m + 1], out[2 * m + 2] = Hm, F
    return out


@pytest.mark.parametrize("H", [1, 2])
def test_chain_frames_match_the_section_product(H: int) -> None:
    rng = np.random.default_rng(7)
    n = 22
    lengths = rng.uniform(0.01, 0.05, n)
    hinges = lengths * rng.uniform(0.2, 0.8, n)
    chain = ModuleChain(lengths, hinges, np.full(n, 5e-3), H)
    base = np.eye(4)
    base[:3, :3] = Rotation.random(random_state=3).as_matrix()
    base[:3, 3] = [0.1, -0.2, 0.3]
    theta = rng.uniform(-0.6, 0.6, (n, H))
    F = chain.frames(base, theta)
    ref = _reference_frames(base, theta, lengths, hinges)
    assert np.max(np.abs(F - ref)) < 1e-15
    # from module 7 on, the frames before it untouched
    theta2 = theta.copy()
    theta2[7:] += 0.1
    G = chain.frames_from(F.copy(), 7, theta2)
    assert np.array_equal(G[:15], F[:15])
    assert np.max(np.abs(G - _reference_frames(base, theta2, lengths, hinges))) < 1e-15
    # rigid: orthonormal rotations, the last row (0, 0, 0, 1)
    Rs = G[:, :3, :3]
    assert np.max(np.abs(Rs @ Rs.transpose(0, 2, 1) - np.eye(3))) < 1e-14
    assert np.array_equal(G[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (2 * n + 1, 1)))


# ------------------------------------------------------------------------------------------
# the statics hinge's kernels against its NumPy formulations (the same arithmetic, written with
# arrays: StaticsHinge._loads_numpy, _axes_numpy, _jacobian(numpy=True), and the contact set's
# NumPy paths), and the gap Jacobian against a finite difference of the gaps (virtual work)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _hinge(example: str, table: bool) -> StaticsHinge:
    data = tomllib.loads((EXAMPLES / example).read_text(encoding="utf-8"))
    data["robot"]["payload"] = "7 g"
    if table:  # gravity along the table's normal, plus a component in its plane
        # the table where the straight chain's search never passes into it (a chain that does
        # is refused): the pole's planar chain lies on it (its 24 mm width: 12 mm below the
        # axis); the 3D chain's tip swings 202.9 mm off its axis in its 25 deg cone, its surface
        # 5 mm more: y = -207.9 mm
        below = {"robot_pole.toml": "-12 mm", "robot_3d.toml": "-210 mm"}[example]
        data["world"] = {
            "gravity": ["1 m/s^2", "-9.80665 m/s^2", "0.5 m/s^2"],
            "table": {"normal": [0, 1, 0], "point": ["0 m", below, "0 m"], "friction": 0.3},
        }
    sim = RobotSimulator(robot_scenario_from_dict(data, example))
    return StaticsHinge(sim)


def _pose(hinge: StaticsHinge, seed: int) -> tuple[np.ndarray, np.ndarray]:
    sim = hinge.sim
    rng = np.random.default_rng(seed)
    theta = rng.uniform(-0.3, 0.3, (sim.n, sim.H))
    base = np.eye(4)
    base[:3, :3] = Rotation.random(random_state=seed).as_matrix()
    return theta, sim.chain.frames(base, theta)


CASES = [("robot_pole.toml", False), ("robot_pole.toml", True), ("robot_3d.toml", True)]


@pytest.mark.skipif(not compiled(), reason="compares the compiled kernels with NumPy")
@pytest.mark.parametrize(("example", "table"), CASES)
def test_loads_and_jacobian_kernels_match_numpy(example: str, table: bool) -> None:
    hinge = _hinge(example, table)
    assert (hinge.mu_press > 0.0) == table
    for seed in range(3):
        theta, frames = _pose(hinge, seed)
        got = hinge.loads(frames, theta)
        ref = hinge._loads_numpy(frames, theta)
        for a, b in zip(got, ref, strict=True):
            assert np.allclose(a, b, rtol=1e-12, atol=1e-15)
        ax, hp = hinge._axes(frames, theta)
        ax_r, hp_r = hinge._axes_numpy(frames, theta)
        assert np.allclose(ax, ax_r, rtol=0, atol=1e-15) and np.allclose(hp, hp_r, atol=1e-15)
        sim = hinge.sim
        idx = [(j, h) for j in range(0, sim.n, 2) for h in range(sim.H)]
        k_rate = np.full((sim.n, sim.H, 2), 150.0)
        first, axes = got[3], got[4]
        J = hinge._jacobian(idx, first, axes, k_rate, 0.1)
        J_ref = hinge._jacobian(idx, first, axes, k_rate, 0.1, numpy=True)
        assert np.allclose(J, J_ref, rtol=1e-12, atol=1e-15)


def _all_keys(n_links: int, n_shapes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    sup = [s for s in range(n_shapes) for _ in range(n_links)]
    seg = [q for _ in range(n_shapes) for q in range(n_links)]
    oth = [-1] * len(seg)
    for i in range(n_links):
        for j in range(i + 4, n_links, 3):  # some self pairs
            sup.append(SELF)
            seg.append(j)
            oth.append(i)
    return (np.array(sup, dtype=np.int64), np.array(seg, dtype=np.int64),
            np.array(oth, dtype=np.int64))  # fmt: skip


@pytest.mark.skipif(not compiled(), reason="compares the compiled kernels with NumPy")
@pytest.mark.parametrize(("example", "table"), CASES)
def test_contact_kernels_match_numpy_and_virtual_work(example: str, table: bool) -> None:
    hinge = _hinge(example, table)
    sim = hinge.sim
    r = sim.chain.segment_radius
    sup, seg, oth = _all_keys(2 * sim.n, len(sim.shapes))
    for seed in range(3):
        theta, frames = _pose(hinge, seed)
        nodes = frames[None, :, :3, 3]
        got = contacts_at(nodes, r, sim.shapes, sup, seg, oth, hinge.shapes_table)
        ref = contacts_at(nodes, r, sim.shapes, sup, seg, oth)  # the shapes' closest_points
        for name in ("point", "other_point", "normal", "gap"):
            assert np.allclose(getattr(got, name), getattr(ref, name), rtol=0, atol=1e-14), name
        # every link within 10 m: all of them, in the NumPy path's order
        fc = find_contacts(frames, r, sim.shapes, None, 10.0, hinge.shapes_table)
        fr = find_contacts(frames, r, sim.shapes, None, 10.0)
        assert fc.keys == fr.keys
        assert np.allclose(fc.gap, fr.gap, rtol=0, atol=1e-14)
        assert np.allclose(fc.normal, fr.normal, rtol=0, atol=1e-14)
        # the gap Jacobian: kernel against NumPy, then against differenced gaps
        cs = ContactSet(sup, seg, oth, got.point[0], got.other_point[0], got.normal[0],
                        got.gap[0])  # fmt: skip
        ax, hp = hinge._axes(frames, theta)
        G = gap_jacobian(cs, ax, hp)
        assert np.allclose(G, _gap_jacobian_numpy(cs, ax, hp), rtol=0, atol=1e-15)
        eps = 1e-6
        for j, h in [(0, 0), (sim.n // 2, sim.H - 1), (sim.n - 2, 0)]:
            gaps = []
            for d in (eps, -eps):  # central differences: truncation O(eps^2)
                th = theta.copy()
                th[j, h] += d
                fr2 = sim.chain.frames(frames[0], th)[None, :, :3, 3]
                gaps.append(
                    contacts_at(fr2, r, sim.shapes, sup, seg, oth, hinge.shapes_table).gap[0]
                )
            fd = (gaps[0] - gaps[1]) / (2.0 * eps)
            assert np.allclose(G[:, j, h], fd, rtol=1e-6, atol=1e-9), (j, h)


def test_kkt_solve_regular_and_rank_deficient() -> None:
    rng = np.random.default_rng(3)
    M = rng.normal(size=(6, 6))
    b = rng.normal(size=6)
    assert np.allclose(_kkt_solve(M, b), np.linalg.solve(M, b), rtol=1e-12)
    # two equal contact rows: singular; the least-squares solution of least norm
    K = np.diag([2.0, 3.0, 4.0])
    row = np.array([[1.0, 0.5, 0.0]])
    A = np.vstack([row, row])
    M2 = np.block([[K, A.T], [A, np.zeros((2, 2))]])
    b2 = np.array([1.0, -1.0, 0.5, 0.2, 0.2])
    x = _kkt_solve(M2, b2)
    assert np.allclose(x, np.linalg.lstsq(M2, b2, rcond=None)[0], rtol=1e-10, atol=1e-12)
    assert np.allclose(M2 @ x, b2, atol=1e-12)  # consistent: solved exactly
    assert abs(x[3] - x[4]) < 1e-12  # the least norm splits the force between the two rows


@pytest.mark.skipif(not compiled(), reason="compares the compiled Newton steps with NumPy's")
def test_compiled_newton_steps_give_the_python_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    """The pole example under 1 g (its chain drapes over the pole: 16 contacts solved with 22
    hinges every period) with the Newton iterations compiled and with them in NumPy (the
    reference: ``_spring_law`` returning None sends every iteration through the Python solve).
    The same run, step for step, to the solver's tolerances."""
    sc = load_robot_scenario(EXAMPLES / "robot_pole.toml")
    fast = simulate_robot(sc)
    monkeypatch.setattr(StaticsHinge, "_spring_law", lambda self, springs: None)
    ref = simulate_robot(sc)
    assert fast.outcome == ref.outcome == "underpowered"
    assert fast.time.shape == ref.time.shape
    assert np.max(np.abs(fast.angle - ref.angle)) < 1e-9  # rad
    assert fast.contact_force is not None and ref.contact_force is not None
    assert np.max(np.abs(fast.contact_force - ref.contact_force)) < 1e-8  # N
    assert fast.summary["engine_info"]["contact_solve_failures"] == 0


def _frames_through(nodes: list[list[float]]) -> np.ndarray:
    """Frames whose origins are the given nodes (the check reads only the positions)."""
    F = np.tile(np.eye(4), (len(nodes), 1, 1))
    F[:, :3, 3] = np.asarray(nodes, dtype=float)
    return F


def test_conditions_hold_flags_each_condition() -> None:
    """``conditions_hold`` against the conditions of ``StaticsHinge._complementarity``, one at a
    time, on hand-built states: a 2-module chain (4 links of 10 mm, radius 1 mm) along z."""
    from tendrilsim.geometry import Cylinder
    from tendrilsim.robot.engines._kernels import conditions_hold
    from tendrilsim.shapes import shape_table

    n, H = 2, 1
    frames = _frames_through([[0, 0, 0.01 * k] for k in range(5)])
    radius = np.full(4, 1e-3)
    far = shape_table([Cylinder([0.05, 0, 0], [0, 0, 1], radius=5e-3)], ["cylinder"], ["support"])
    # a pole whose surface lies 0.5 mm inside the links on x = 0: all four overlap it
    near = shape_table(
        [Cylinder([5.5e-3, 0, 0], [0, 0, 1], radius=5e-3)], ["cylinder"], ["support"]
    )
    z = np.zeros((n, H))
    stop = np.full((n, H), 0.3)
    band = np.full((n, H), 0.01)
    none = np.zeros(0, dtype=np.int64)
    no_force = np.zeros(0)

    def check(table=far, sup=none, seg=none, oth=none, lam=no_force, free=None, at_stop=None,
              theta=z, theta_p=z, sgn=z, D=z, fr=frames, sep=0.025):  # fmt: skip
        free = np.zeros((n, H), bool) if free is None else free
        at_stop = np.zeros((n, H), bool) if at_stop is None else at_stop
        return conditions_hold(fr, theta, theta_p, radius, table, sup, seg, oth, lam, free,
                               at_stop, sgn, stop, band, D, z, sep, 1e-8, 1e-9, 1e-10)  # fmt: skip

    assert check()  # nothing touches, nothing loads the hinges
    assert not check(table=near)  # four overlaps outside the set
    all_four = np.arange(4, dtype=np.int64)
    assert check(table=near, sup=np.zeros(4, np.int64), seg=all_four, oth=np.full(4, -1),
                 lam=np.full(4, 0.1))  # the overlaps are the set's own contacts  # fmt: skip
    assert not check(table=near, sup=np.zeros(4, np.int64), seg=all_four, oth=np.full(4, -1),
                     lam=np.array([0.1, 0.1, -1e-6, 0.1]))  # one pulls  # fmt: skip
    # a free hinge past its stop, one turned back against its sliding sense, one that slides
    # from rest although it has friction
    free = np.ones((n, H), bool)
    assert not check(free=free, theta=np.array([[0.31], [0.0]]))
    assert not check(free=free, theta=np.array([[-0.01], [0.0]]), sgn=np.array([[1.0], [0.0]]))
    assert not check(free=free, theta=np.array([[0.01], [0.0]]))
    assert check(free=free, theta=np.array([[0.01], [0.0]]), sgn=np.array([[1.0], [0.0]]))
    # sticking: the band holds 0.01 N m, not more
    assert check(D=np.array([[0.0099], [-0.0099]]))
    assert not check(D=np.array([[0.0101], [0.0]]))
    # at its stop (+0.3 rad, at rest): pushed into it by any torque, or pulled off by less than
    # the band; pulled off by more, it leaves
    at = np.array([[True], [False]])
    th = np.array([[0.3], [0.0]])
    assert check(at_stop=at, theta=th, theta_p=th, D=np.array([[5.0], [0.0]]))
    assert check(at_stop=at, theta=th, theta_p=th, D=np.array([[-0.0099], [0.0]]))
    assert not check(at_stop=at, theta=th, theta_p=th, D=np.array([[-0.0101], [0.0]]))
    # a hairpin: links 0 and 3 cross 0.5 mm apart, 25 mm apart along the chain
    pin = _frames_through([[0, 0, 0], [0, 0, 0.01], [0.0105, 0, 0.01], [0.0105, 0, 0],
                           [0.0005, 0, 0]])  # fmt: skip
    assert check(fr=pin, sep=0.05)  # too near along the chain to count
    assert not check(fr=pin, sep=0.005)
    assert check(fr=pin, sep=0.005, sup=np.array([SELF]), seg=np.array([3]), oth=np.array([0]),
                 lam=np.array([0.1]))  # fmt: skip
