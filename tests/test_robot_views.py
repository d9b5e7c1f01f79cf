"""A robot result through every verb (render, view, export), whichever engine wrote it; the robot
viewer frames the whole chain and draws its modules as bodies; the exported MJCF loads in MuJoCo
in the recorded pose."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from tendrilsim.cli import main
from tendrilsim.robot import load_robot_result

ROBOT = """
name = "two modules by a post"
[robot]
modules = 2
tail = "1 s"
control_period = "100 ms"
[robot.controller]
name = "timer"
on_time = "10 s"
[circumnutation]
mode = "2d"
cone_angle = "5 deg"
period = "60 s"
start_azimuth = "180 deg"
[[support]]
kind = "cylinder"
center = ["-17.5 mm", "0 mm", "15 mm"]
axis = [0, 1, 0]
radius = "5 mm"
"""


@pytest.fixture(scope="module")
def robot_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    d = tmp_path_factory.mktemp("robot")
    f = d / "robot.toml"
    f.write_text(ROBOT)
    out = d / "run"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    return f, out


def test_render_draws_a_robot_result(robot_run: tuple[Path, Path], tmp_path: Path) -> None:
    _, out = robot_run
    assert main(["render", str(out), "-o", str(tmp_path / "fig"), "--dpi", "40", "--quiet"]) == 0
    names = sorted(p.name for p in (tmp_path / "fig").iterdir() if p.suffix == ".png")
    assert names == ["robot_history.png", "robot_pose.png"]
    gif = tmp_path / "run.gif"
    args = ["render", str(out), "--animate", str(gif), "--fps", "4", "--duration", "1 s"]
    assert main([*args, "--quiet"]) == 0
    assert gif.read_bytes()[:3] == b"GIF"


def test_render_refuses_tendril_figures_for_a_robot(
    robot_run: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    _, out = robot_run
    assert main(["render", str(out), "--which", "touch"]) == 2
    err = capsys.readouterr().err
    assert "--which: touch: not a figure of a robot result; it has the figures" in err
    assert "the figures robot_history, robot_pose (or all)" in err


def test_render_which_robot_pose_draws_that_figure_only(
    robot_run: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the figure names the parser offers are the ones the messages offer
    _, out = robot_run
    fig = tmp_path / "fig"
    assert main(["render", str(out), "--which", "robot_pose", "-o", str(fig), "--dpi", "40"]) == 0
    assert sorted(p.name for p in fig.iterdir() if p.suffix == ".png") == ["robot_pose.png"]
    case1 = tmp_path / "case1"
    run = ["run", str(Path(__file__).resolve().parents[1] / "examples" / "paper_case1.toml")]
    assert main([*run, "-o", str(case1), "--quiet"]) == 0
    assert main(["render", str(case1), "--which", "robot_pose"]) == 2
    assert "not a figure of a tendril result; it has the figures circumnutation" in (
        capsys.readouterr().err
    )


def _axis_ranges(page: str) -> dict[str, tuple[float, float]]:
    """The scene's axis ranges written in the page's plotly layout (mm)."""
    out = {}
    for ax in "xyz":
        m = re.search(
            rf'"{ax}axis":\{{"title":\{{"text":"{ax} \(mm\)"\}},"range":\[([^,]+),([^\]]+)\]', page
        )
        assert m is not None, ax
        out[ax] = (float(m.group(1)), float(m.group(2)))
    return out


def test_view_frames_the_whole_chain_with_bodies_and_panels(
    robot_run: tuple[Path, Path], tmp_path: Path
) -> None:
    _, out = robot_run
    html = tmp_path / "v.html"
    assert main(["view", str(out), "-o", str(html), "--frames", "10", "--quiet"]) == 0
    page = html.read_text(encoding="utf-8")
    r = load_robot_result(out)
    ranges = _axis_ranges(page)
    # every point of the chain, at t = 0 and at the end, with its half width, is inside the axes
    for k in (0, -1):
        P = r.points_at(k) * 1e3
        for ax, i in (("x", 0), ("y", 1), ("z", 2)):
            lo, hi = ranges[ax]
            w = 0.5 * r.module_width.max() * 1e3
            assert lo <= P[:, i].min() - w and P[:, i].max() + w <= hi
    # the modules are a mesh of boxes (8 vertices per link, two links per module)
    assert '"type":"mesh3d"' in page
    assert "Summary" in page and "Events" in page and "switch pressed" in page
    assert "module 0:" in page and "degC" in page
    assert f"<b>{r.summary['outcome']}" in page or r.summary["outcome"] in page


def test_export_writes_a_robot_mjcf_that_loads_in_the_recorded_pose(
    robot_run: tuple[Path, Path], tmp_path: Path
) -> None:
    mujoco = pytest.importorskip("mujoco")
    f, out = robot_run
    xml = tmp_path / "final.xml"
    assert main(["export", str(out), "-o", str(xml), "--at", "final", "--quiet"]) == 0
    m = mujoco.MjModel.from_xml_path(str(xml))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_kinematics(m, d)
    r = load_robot_result(out)
    F = r.frames_at(r.time.size - 1)
    for j in range(r.n_modules):
        # body frames: m{j}_basal at F_j, m{j}_upper at the hinge frame H_j (after its rotation)
        assert np.allclose(d.xpos[m.body(f"m{j}_basal").id], F[2 * j, :3, 3], atol=1e-12)
        assert np.allclose(
            d.xmat[m.body(f"m{j}_upper").id].reshape(3, 3), F[2 * j + 1, :3, :3], atol=1e-12
        )
    assert abs(r.angle[-1, 0, 0]) > math.radians(1.0)  # a bent pose, not the straight one
    # the scenario file too (its start); and the result as URDF, its hinge angles beside it
    assert main(["export", str(f), "-o", str(tmp_path / "start.xml"), "--quiet"]) == 0
    mujoco.MjModel.from_xml_path(str(tmp_path / "start.xml"))
    urdf_path = tmp_path / "r.urdf"
    assert main(["export", str(out), "--at", "final", "-o", str(urdf_path), "--quiet"]) == 0
    yourdfpy = pytest.importorskip("yourdfpy")
    urdf = yourdfpy.URDF.load(str(urdf_path), build_scene_graph=True, load_meshes=False)
    urdf.update_cfg(json.loads(urdf_path.with_name("r.joints.json").read_text())["joints"])
    for j in range(r.n_modules):
        T = urdf.get_transform(frame_to=f"m{j}_upper", frame_from="world")
        assert np.allclose(T, F[2 * j + 1], atol=1e-12)


def test_export_at_a_time_outside_the_run_is_refused(
    robot_run: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, out = robot_run
    assert main(["export", str(out), "-o", str(tmp_path / "x.xml"), "--at", "1e6 s"]) == 2
    assert "outside the run" in capsys.readouterr().err
    assert not (tmp_path / "x.xml").exists()


def test_contact_arrays_sum_per_module_and_go_through_save_figure_and_viewer(
    robot_run: tuple[Path, Path], tmp_path: Path
) -> None:
    from tendrilsim.robot._contacts import contact_summary, module_contacts
    from tendrilsim.robot.engines import ContactForce
    from tendrilsim.viz.robot import figure_robot_history, robot_viewer_html

    # two contacts on module 1 (2 N and 1 N, friction 0.3 N and 0.1 N along z), none on module 0
    cs = [
        ContactForce(1, "upper", 1, 0, np.array([0.0, 0.0, 0.1]), np.array([-1.0, 0.0, 0.0]),
                     2.0, np.array([0.0, 0.0, 0.3]), False),
        ContactForce(1, "basal", 1, 0, np.array([0.0, 0.0, 0.4]), np.array([-1.0, 0.0, 0.0]),
                     1.0, np.array([0.0, 0.0, 0.1]), True),
    ]  # fmt: skip
    one = module_contacts(cs, 2)
    assert one["contact_force"].tolist() == [0.0, 3.0]
    assert one["contact_friction"][1] == pytest.approx(0.4)
    assert np.allclose(one["contact_vector"][1], [-3.0, 0.0, 0.4])
    assert np.allclose(one["contact_point"][1], [0.0, 0.0, (2 * 0.1 + 0.4) / 3])  # weighted
    assert np.all(np.isnan(one["contact_point"][0])) and one["contact_slipping"].tolist() == [
        False, True,
    ]  # fmt: skip
    _, out = robot_run
    r = load_robot_result(out)
    N = r.time.size
    for k, v in one.items():
        setattr(r, k, np.repeat(v[None], N, axis=0) * (np.arange(N) >= N // 2).reshape(
            (N,) + (1,) * v.ndim))  # fmt: skip
    s = contact_summary(r.time, r.contact_force, r.contact_slipping)  # type: ignore[arg-type]
    assert s["peak_normal_force"] == 3.0 and s["peak_module"] == 1 and s["slipped"]
    assert s["first_slip_time"] == pytest.approx(float(r.time[N // 2]))
    r.save(tmp_path / "with_contacts")
    back = load_robot_result(tmp_path / "with_contacts")
    assert np.array_equal(back.contact_force, r.contact_force)  # type: ignore[arg-type]
    fig = figure_robot_history(back)
    plots = [a for a in fig.axes if a.get_label() != "<colorbar>"]  # (the modules' key)
    assert len(plots) == 3 and "contact force" in plots[2].get_ylabel()
    page = robot_viewer_html(back, frames=5)
    assert "contact force (3.03 N per" in page and "peak 3.03 N" in page  # |(-3, 0, 0.4)| N


def test_the_exported_mjcf_stepped_with_the_recorded_springs_reproduces_a_mujoco_run(
    tmp_path: Path,
) -> None:
    # issue 19's "done when": the MJCF that `tendrilsim export` writes for a robot, stepped with
    # the recorded thermal state of the springs (martensite fraction and memory, what the
    # recorded currents made of them), reproduces the MuJoCo run
    mujoco = pytest.importorskip("mujoco")
    from tendrilsim.export._robot_mjcf import physics_timestep

    text = ROBOT.replace("modules = 2\n", 'modules = 2\nengine = "mujoco"\n').replace(
        "[circumnutation]", '[robot.module]\nhinge_damping = "0.005 N*m*s/rad"\n[circumnutation]'
    )
    f = tmp_path / "robot_mj.toml"
    f.write_text(text)
    out = tmp_path / "run"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    r = load_robot_result(out)
    assert r.summary["engine"] == "mujoco" and r.summary["engine_info"]["physics_timestep"] > 0
    k0 = int(np.argmin(np.abs(r.time - r.summary["search_end"])))
    xml = tmp_path / "contact.xml"
    at = f"{r.time[k0]:.9f} s"
    assert main(["export", str(out), "--at", at, "-o", str(xml), "--quiet"]) == 0
    m = mujoco.MjModel.from_xml_path(str(xml))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    from tendrilsim.robot import load_robot_scenario

    sc = load_robot_scenario(f)
    el = sc.robot.modules[0].actuator.spring
    lm = sc.robot.modules[0].actuator.mounted_length
    n = r.n_modules
    ten = [m.tendon(f"m{j}_h0_s{p}").id for j in range(n) for p in range(2)]
    qadr = [m.jnt_qposadr[m.joint(f"m{j}_h0").id] for j in range(n)]
    worst = 0.0
    for k in range(k0, r.time.size - 1):
        xi, mem = r.martensite[k + 1].ravel(), r.memory[k].ravel()  # the state over the step
        m.tendon_stiffness[ten] = el.stiffness(xi)
        m.tendon_lengthspring[ten, 0] = m.tendon_lengthspring[ten, 1] = el.rest_length(xi, mem) - lm
        _, steps = physics_timestep(float(r.time[k + 1] - r.time[k]), m.opt.timestep + 1e-15)
        mujoco.mj_step(m, d, nstep=steps)
        worst = max(worst, float(np.max(np.abs(d.qpos[qadr] - r.angle[k + 1, :, 0]))))
    assert r.time.size - k0 > 20 and np.max(np.abs(r.angle[-1])) > math.radians(1.0)
    assert worst < 1e-9  # rad, over the whole run
