"""URDF export read by a standard URDF parser (yourdfpy): its forward kinematics equal ours."""

from __future__ import annotations

import json
import logging
import math
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tendrilsim
from tendrilsim.export import ExportState, export_state, joints_path, to_urdf

yourdfpy = pytest.importorskip("yourdfpy")

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"
LIMIT = math.radians(60)
TOL_POS = 1e-9  # m
TOL_ROT = 1e-9  # rad


def _rotation(rng: np.random.Generator) -> np.ndarray:
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q * np.sign(np.linalg.det(Q))


def _random_state(rng: np.random.Generator, n: int, base: np.ndarray | None = None) -> ExportState:
    l = rng.uniform(0.2, 1.0, n) * 5e-4
    k = rng.uniform(-1.0, 1.0, n) * LIMIT / l
    k[rng.random(n) < 0.2] = 0.0
    if base is None:
        base = np.eye(4)
        base[:3, :3] = _rotation(rng)
        base[:3, 3] = rng.normal(size=3) * 0.01
    return ExportState(
        k, rng.uniform(-np.pi, np.pi, n), l, base=base, rest_length=np.full(n, 5e-4),
        limit_angle=LIMIT, radius=5e-5,
    )  # fmt: skip


def _load(path: Path, caplog: pytest.LogCaptureFixture | None = None) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        if caplog is not None:
            with caplog.at_level(logging.WARNING):
                u = yourdfpy.URDF.load(
                    str(path), build_collision_scene_graph=False, load_meshes=False
                )
                assert u.validate()
            assert [r for r in caplog.records if r.levelno >= logging.WARNING] == []
            return u
        return yourdfpy.URDF.load(str(path), build_collision_scene_graph=False, load_meshes=False)


def _set(u: Any, positions: dict[str, float]) -> None:
    u.update_cfg({name: positions[name] for name in u.actuated_joint_names})


def _world_frames(u: Any, n: int, *, direct: bool = False) -> np.ndarray:
    """base, s0 .. s{n-1} in the world, by the parser's kinematics.

    yourdfpy multiplies a path's transforms with ``numpy.linalg.multi_dot``, whose ordering search
    is cubic in the path length: for long chains, compose the parser's transforms from one
    section end to the next (each is a path of six joints) instead.
    """
    T = u.get_transform("base", "world")
    out = [T]
    for i in range(n):
        if direct:
            T = u.get_transform(f"s{i}", "world")
        else:
            T = T @ u.get_transform(f"s{i}", "base" if i == 0 else f"s{i - 1}")
        out.append(T)
    return np.asarray(out)


def _errors(A: np.ndarray, B: np.ndarray) -> tuple[float, float]:
    ep = float(np.max(np.linalg.norm(A[:, :3, 3] - B[:, :3, 3], axis=1)))
    fro = np.linalg.norm(A[:, :3, :3] - B[:, :3, :3], axis=(1, 2))
    eo = float(np.max(2.0 * np.arcsin(np.minimum(fro / (2.0 * math.sqrt(2.0)), 1.0))))
    return ep, eo


@pytest.fixture(scope="module")
def case1() -> tendrilsim.result.Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(CASE1))


def test_case1_loads_cleanly_and_matches(
    case1: Any, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "c1.urdf"
    st = export_state(case1, "final", radius=1e-4)
    to_urdf(st, path)
    u = _load(path, caplog)
    n = 100
    assert len(u.robot.links) == 2 + 6 * n + 1 and len(u.robot.joints) == 1 + 6 * n + 1
    assert len(u.actuated_joint_names) == 3 * n  # theta3, theta4 are mimic joints
    joints = json.loads(joints_path(path).read_text())
    assert joints["state"] == "final" and joints["joints"] == st.joint_positions()
    _set(u, joints["joints"])
    ep, eo = _errors(_world_frames(u, n), case1.final_frames())
    assert ep < TOL_POS and eo < TOL_ROT, (ep, eo)
    # the mimic joints took theta2 and -theta1
    q = st.joint_values()
    cfg = dict(zip(u.actuated_joint_names, u.cfg, strict=True))
    assert cfg["s7_theta1"] == q[7, 0] and cfg["s7_d3"] == q[7, 2]


def test_supports_and_capsules(case1: Any, tmp_path: Path) -> None:
    to_urdf(export_state(case1, "final", radius=1e-4), tmp_path / "c1.urdf")
    u = _load(tmp_path / "c1.urdf")
    links = {link.name: link for link in u.robot.links}
    support = links["support0"]
    assert support.collisions[0].geometry.cylinder.radius == pytest.approx(1e-3)
    assert support.collisions[0].geometry.cylinder.length == pytest.approx(0.2)
    np.testing.assert_allclose(u.get_transform("support0", "world")[:3, 3], [0.01, 0.01, 0.0])
    chord = links["s3_l2"]
    kinds = sorted(
        "cylinder" if c.geometry.cylinder is not None else "sphere" for c in chord.collisions
    )
    assert kinds == ["cylinder", "sphere", "sphere"]
    assert all(
        (c.geometry.cylinder or c.geometry.sphere).radius == pytest.approx(1e-4)
        for c in chord.collisions
    )
    # radius 0: drawn, no collision geometry
    to_urdf(export_state(case1, "final"), tmp_path / "thin.urdf")
    thin = {link.name: link for link in _load(tmp_path / "thin.urdf").robot.links}
    assert thin["s3_l2"].collisions == [] and len(thin["s3_l2"].visuals) == 3


@pytest.mark.parametrize("n", [1, 8])
def test_random_states_direct_paths(rng: np.random.Generator, tmp_path: Path, n: int) -> None:
    ref = _random_state(rng, n)
    to_urdf(ref, tmp_path / "r.urdf")
    u = _load(tmp_path / "r.urdf")
    for _ in range(5):
        st = _random_state(rng, n, base=ref.base)
        _set(u, st.joint_positions())
        ep, eo = _errors(_world_frames(u, n, direct=True), st.frames())
        assert ep < TOL_POS and eo < TOL_ROT, (ep, eo)


def test_random_states_long_chain(rng: np.random.Generator, tmp_path: Path) -> None:
    ref = _random_state(rng, 150)
    to_urdf(ref, tmp_path / "r.urdf", coupled=False)
    u = _load(tmp_path / "r.urdf")
    assert len(u.actuated_joint_names) == 5 * 150
    for _ in range(3):
        st = _random_state(rng, 150, base=ref.base)
        _set(u, st.joint_positions())
        ep, eo = _errors(_world_frames(u, 150), st.frames())
        assert ep < TOL_POS and eo < TOL_ROT, (ep, eo)


def test_fixed_chord(rng: np.random.Generator, tmp_path: Path) -> None:
    st = _random_state(rng, 10)
    to_urdf(st, tmp_path / "f.urdf", chord="fixed")
    u = _load(tmp_path / "f.urdf")
    assert len(u.actuated_joint_names) == 2 * 10 and "s0_d3" not in u.actuated_joint_names
    _set(u, st.joint_positions("fixed"))
    ep, eo = _errors(_world_frames(u, 10, direct=True), st.frames())
    assert ep < TOL_POS and eo < TOL_ROT


@pytest.mark.parametrize("pitch", [math.pi / 2, -math.pi / 2, math.pi / 2 - 1e-9, 1.5707963267])
def test_base_at_gimbal_lock(rng: np.random.Generator, tmp_path: Path, pitch: float) -> None:
    """A base pose whose roll-pitch-yaw is (nearly) singular keeps its accuracy."""
    c, s = math.cos(pitch), math.sin(pitch)
    cz, sz = math.cos(0.3), math.sin(0.3)
    base = np.eye(4)
    base[:3, :3] = (
        np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
        @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        @ np.array([[1, 0, 0], [0, cz, -sz], [0, sz, cz]])
    )
    base[:3, 3] = [0.01, -0.02, 0.03]
    st = _random_state(rng, 4, base=base)
    to_urdf(st, tmp_path / "b.urdf")
    u = _load(tmp_path / "b.urdf")
    _set(u, st.joint_positions())
    ep, eo = _errors(_world_frames(u, 4, direct=True), st.frames())
    assert ep < 1e-15 and eo < 1e-14, (ep, eo)


def test_joint_files(case1: Any, tmp_path: Path) -> None:
    path = tmp_path / "c1.urdf"
    st = export_state(case1, 30.0)
    to_urdf(st, path)
    js = json.loads(joints_path(path).read_text())
    assert js["time"] == 30.0 and js["sections"] == 100 and js["units"]["revolute"] == "rad"
    assert js["independent_joints"][:3] == ["s0_theta1", "s0_theta2", "s0_d3"]
    np.testing.assert_array_equal(np.array(js["base_transform"]), st.base)
    text = joints_path(path, ".yaml").read_text()
    assert text.splitlines()[3:6] == [
        "joint_state_publisher:",
        "  ros__parameters:",
        "    zeros:",
    ]
    values = dict(re.findall(r"^ {6}(s\d+_\w+): (\S+)$", text, flags=re.M))
    assert {k: float(v) for k, v in values.items()} == st.joint_positions()
    assert "c1.joints.json" in path.read_text()[:2000]


def test_sphere_and_plane_supports(
    rng: np.random.Generator, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    supports = (
        {"kind": "sphere", "center": [0.0, 0.01, 0.0], "radius": 2e-3},
        {"kind": "plane", "point": [0.0, 0.0, -0.01], "normal": [0.0, 0.0, 2.0]},
        {"kind": "cylinder", "center": [0.01, 0, 0], "axis": [1.0, 1.0, 0], "radius": 1e-3},
    )
    k, phi, l = np.zeros(5), np.zeros(5), np.full(5, 1e-3)
    st = ExportState(k, phi, l, supports=supports, radius=1e-4, limit_angle=LIMIT)
    to_urdf(st, tmp_path / "s.urdf")
    u = _load(tmp_path / "s.urdf", caplog)
    links = {link.name: link for link in u.robot.links}
    assert links["obstacle0"].collisions[0].geometry.sphere.radius == pytest.approx(2e-3)
    box = links["obstacle1"].collisions[0].geometry.box.size
    T = u.get_transform("obstacle1", "world")
    top = T[:3, 3] + T[:3, 2] * box[2] / 2  # the box's top face is the plane
    assert top[2] == pytest.approx(-0.01, abs=1e-15) and box[0] > 2 * 5e-3
    cyl = u.get_transform("support2", "world")
    np.testing.assert_allclose(cyl[:3, 2], np.array([1.0, 1.0, 0]) / math.sqrt(2), atol=1e-15)
    length = links["support2"].collisions[0].geometry.cylinder.length
    assert length >= 2 * 2 * 5e-3  # infinite: reaches past the tendril
