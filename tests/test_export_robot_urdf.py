"""A robot's URDF: loaded by yourdfpy, its links at the frames of the MJCF's bodies in MuJoCo and
of the robot's own chain (tendrilsim.robot.ModuleChain), hinges with the stops as limits, the
inertia of the MJCF; written by ``tendrilsim export ROBOT --format urdf``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from tendrilsim.cli import main
from tendrilsim.export import joints_path, robot_mjcf, write_robot_urdf
from tendrilsim.robot import RobotSimulator, load_robot_scenario

mujoco = pytest.importorskip("mujoco")
yourdfpy = pytest.importorskip("yourdfpy")

EX = Path(__file__).resolve().parents[1] / "examples"


def _pose(rng: np.random.Generator, sc) -> tuple[np.ndarray, np.ndarray]:
    """A random base pose and hinge angles within the stops (seeded)."""
    n, H = len(sc.robot.modules), sc.robot.modules[0].hinges
    lim = sc.robot.modules[0].limit_angle
    theta = rng.uniform(-lim, lim, size=(n, H))
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    B = np.eye(4)
    B[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    B[:3, 3] = rng.uniform(-0.05, 0.05, size=3)
    return B, theta


def _mujoco_frames(sc, B, theta, tmp: Path) -> dict[str, np.ndarray]:
    spec = robot_mjcf(sc, B, theta)
    m = mujoco.MjModel.from_xml_string(spec.xml)
    d = mujoco.MjData(m)
    for j, names in enumerate(spec.joints):
        for h, name in enumerate(names):
            d.qpos[m.joint(name).qposadr[0]] = theta[j, h]
    mujoco.mj_kinematics(m, d)
    out = {}
    for i in range(1, m.nbody):
        T = np.eye(4)
        T[:3, :3] = d.xmat[i].reshape(3, 3)
        T[:3, 3] = d.xpos[i]
        out[m.body(i).name] = T
    T = np.eye(4)
    T[:3, :3] = d.site("tip").xmat.reshape(3, 3)
    T[:3, 3] = d.site("tip").xpos
    out["tip"] = T
    return out


@pytest.mark.parametrize("example", ["robot_pole.toml", "robot_3d.toml"])
def test_urdf_frames_are_the_mjcf_bodies_in_mujoco(
    example: str, rng: np.random.Generator, tmp_path: Path
) -> None:
    sc = load_robot_scenario(EX / example)
    chain = RobotSimulator(sc).chain
    n = len(sc.robot.modules)
    for trial in range(3):
        B, theta = _pose(rng, sc)
        path = tmp_path / f"r{trial}.urdf"
        spec = write_robot_urdf(sc, path, B, theta, label="random")
        urdf = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
        urdf.update_cfg({name: theta[j, h] for j in range(n) for h, name in
                         enumerate(spec.joints[j])})  # fmt: skip
        ref = _mujoco_frames(sc, B, theta, tmp_path)
        names = [f"m{j}_{e}" for j in range(n) for e in ("basal", "upper")] + ["tip"]
        for name in names:
            T = urdf.get_transform(frame_to=name, frame_from="world")
            np.testing.assert_allclose(T, ref[name], atol=1e-12, err_msg=name)
        # the robot's own chain: F_j at the base of module j, F_n the top (ModuleChain.frames)
        F = chain.frames(B, theta)
        for j in range(n):
            T = urdf.get_transform(frame_to=f"m{j}_basal", frame_from="world")
            np.testing.assert_allclose(T, F[2 * j], atol=1e-12)
        tip = urdf.get_transform(frame_to="tip", frame_from="world")
        np.testing.assert_allclose(tip[:3, 3], F[-1][:3, 3], atol=1e-12)
        assert json.loads(joints_path(path).read_text())["joints"] == spec.positions


def test_hinges_limits_and_inertia_are_the_mjcfs(tmp_path: Path) -> None:
    sc = load_robot_scenario(EX / "robot_3d.toml")
    path = tmp_path / "r.urdf"
    write_robot_urdf(sc, path)
    urdf = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    n = len(sc.robot.modules)
    mod = sc.robot.modules[0]
    revolute = [j for j in urdf.robot.joints if j.type == "revolute"]
    assert len(revolute) == 2 * n  # two hinges per 3d module
    for j in revolute:
        assert j.limit.lower == pytest.approx(-math.radians(30.0), rel=1e-15)  # limit_angle
        assert j.limit.upper == pytest.approx(math.radians(30.0), rel=1e-15)
    axes = {j.name: tuple(j.axis) for j in revolute}
    assert axes["m0_h0"] == (0.0, 1.0, 0.0) and axes["m0_h1"] == (-1.0, 0.0, 0.0)
    m = mujoco.MjModel.from_xml_string(robot_mjcf(sc).xml)
    total = sum(link.inertial.mass for link in urdf.robot.links if link.inertial is not None)
    # the modules' mass (16 x 12 g, the file) is the MJCF's, body by body
    assert total == pytest.approx(n * 0.012, rel=1e-12)
    for link in urdf.robot.links:
        if link.inertial is None:
            continue
        b = m.body(link.name)
        assert link.inertial.mass == pytest.approx(float(m.body_mass[b.id]), rel=1e-12)
        I = link.inertial.inertia
        np.testing.assert_allclose(np.diag(I), m.body_inertia[b.id], rtol=1e-12)
    w, L, h = mod.width, mod.length, mod.hinge
    basal = next(x for x in urdf.robot.links if x.name == "m0_basal")
    # a solid box w x w x h of mass m h / L: I_xx = m (w^2 + h^2) / 12 (THICKNESS_RATIO 1)
    mb = 0.012 * h / L
    assert basal.inertial.inertia[0, 0] == pytest.approx(mb * (w * w + h * h) / 12, rel=1e-12)


def test_cli_exports_a_robot_as_urdf(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "pole.urdf"
    assert main(["export", str(EX / "robot_pole.toml"), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"URDF  {out}  (robot: ") and "state initial" in text
    urdf = yourdfpy.URDF.load(str(out), build_scene_graph=True, load_meshes=False)
    assert "support0" in urdf.link_map and "tip" in urdf.link_map
    assert json.loads(joints_path(out).read_text())["state"].startswith("initial")
    # the file it wrote may be written again
    assert main(["export", str(EX / "robot_pole.toml"), "-o", str(out), "--quiet"]) == 0
