"""The MuJoCo engine models the scene it is given: the scenario's friction on each contact, a
table that carries the chain, hinge friction that holds its band, stops that hold, ideal
actuators, small modules with a table through the chain, and a run that ends once the chain has
settled. References: hand calculations (two-modulus springs, Coulomb bands) and the statics."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

pytest.importorskip("mujoco")

G = 9.80665
# the paper's module and springs (tests/test_robot_statics.py): rates k = G d^4 / (8 D^3 n),
# G_A = 28.2 GPa, G_M = 10.5 GPa, d = 0.75 mm, D = 5.25 mm, n = 29 / 0.75; lever 12 mm; the
# springs pre-stretched by s = 7 mm (mounted 36 mm, trained 29 mm); the upper element 48 mm,
# 0.08 kg x 48 / 78, its centre 24 mm from the hinge
K_M = 10.5e9 * 0.75e-3**4 / (8 * 5.25e-3**3 * (29 / 0.75))
K_A = 28.2e9 * 0.75e-3**4 / (8 * 5.25e-3**3 * (29 / 0.75))
ARM, S = 12e-3, 7e-3
M_UP, H_UP = 0.08 * 48 / 78, 24e-3


def _free(engine: str = "mujoco", **module: Any) -> dict[str, Any]:
    """One paper module, hot on one side; a thin post on its -x side (the statics tests')."""
    return {
        "name": "free module",
        "robot": {"modules": 1, "controller": {"name": "timer", "on_time": "40 s"},
                  "tail": "1 s", "control_period": "200 ms", "engine": engine,
                  "module": module},
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": {"mode": "2d", "cone_angle": "5 deg", "period": "60 s",
                           "start_azimuth": "180 deg"},
        "support": [{"kind": "cylinder", "center": ["-17.5 mm", "0 mm", "15 mm"],
                     "axis": [0, 1, 0], "radius": "5 mm"}],
    }  # fmt: skip


def _balance(band: float) -> float:
    """Where the net spring torque ``a s (k_A - k_M) - a^2 (k_A + k_M) theta`` equals ``band``
    (hand, rad): a hinge that turns against a Coulomb band stops there."""
    return (ARM * S * (K_A - K_M) - band) / (ARM**2 * (K_A + K_M))


def _run(data: dict[str, Any]) -> Any:
    return simulate_robot(robot_scenario_from_dict(data, units_required=True))


def test_hinge_friction_holds_its_band_within_0_2_deg() -> None:
    # the hinge's Coulomb torque tau_c stops it at 10.9 deg (hand); MuJoCo's friction loss,
    # made hard by the noslip solver, holds it there (the soft model crept on to 15.3 deg)
    theta = math.radians(10.9)
    tau = ARM * S * (K_A - K_M) - ARM**2 * (K_A + K_M) * theta
    assert _balance(tau) == pytest.approx(theta)
    r = _run(_free(hinge_friction=f"{tau!r} N*m", hinge_damping="0.002 N*m*s/rad"))
    assert math.degrees(abs(float(r.angle[-1, 0, 0]))) == pytest.approx(10.9, abs=0.2)
    assert math.degrees(float(np.max(np.abs(r.angle)))) <= 10.9 + 0.2
    assert r.summary["outcome"] == _run(_free("kinematic", hinge_friction=f"{tau!r} N*m")).summary[
        "outcome"]  # fmt: skip


def test_a_table_carries_the_chain_and_its_friction_loads_the_hinge() -> None:
    # one module flat on a table (mu 0.35): the table carries the upper element's weight
    # (N = m g = 0.4828 N) and its friction band mu N x 24 mm stops the hinge at 9.39 deg (hand);
    # before the chain lay on the table (the pins carried the weight) it reached its 17 deg stop
    mu = 0.35
    data = _free()
    data["world"] = {
        "gravity": ["0 m/s^2", "-9.80665 m/s^2", "0 m/s^2"],
        "table": {"normal": [0, 1, 0], "point": ["0 mm", "-12 mm", "0 mm"], "friction": mu},
    }
    hand = math.degrees(_balance(mu * G * M_UP * H_UP))
    assert hand == pytest.approx(9.388, abs=1e-3)
    r = _run(data)
    assert math.degrees(abs(float(r.angle[-1, 0, 0]))) == pytest.approx(hand, abs=0.2)
    assert float(r.contact_force[-1, 0]) == pytest.approx(M_UP * G, rel=1e-3)
    # a frictionless table changes nothing: 15.29 deg (damped, or the module swings for ever)
    data["world"]["table"]["friction"] = 0.0
    data["robot"]["module"]["hinge_damping"] = "0.002 N*m*s/rad"
    r0 = _run(data)
    assert math.degrees(abs(float(r0.angle[-1, 0, 0]))) == pytest.approx(
        math.degrees(_balance(0.0)), abs=0.05)  # fmt: skip


def _small(table: bool) -> dict[str, Any]:
    """Ten 10 mm modules in microgravity around a 30 mm pole (optionally on a table): the file
    that crashed the engine (a switch pressed by the table had no shape). The table was through
    the chain; a chain that starts inside its table is now refused before any work, so the table
    is where the chain lies on it (its axis half the 4 mm width above the plane)."""
    world: dict[str, Any] = {"gravity": "0 m/s^2"}
    if table:
        world["table"] = {"normal": [0, 1, 0], "point": ["0 mm", "-2 mm", "0 mm"],
                          "friction": 0.3}  # fmt: skip
    return {
        "name": "ten small modules",
        "robot": {"modules": 10, "control_period": "100 ms", "grasp_wrap": "180 deg",
                  "engine": "mujoco", "controller": {"name": "timer", "on_time": "10 s",
                                                     "current": "2 A"},
                  "module": {"length": "10 mm", "hinge": "4 mm", "width": "4 mm",
                             "mass": "0.002 kg", "hinge_damping": "0.0001 N*m*s/rad",
                             "actuator": {"preset": "section-module", "current": "2 A"}}},
        "circumnutation": {"mode": "2d", "cone_angle": "20 deg", "period": "60 s"},
        "world": world,
        "support": [{"kind": "cylinder", "center": ["22 mm", "0 mm", "50 mm"],
                     "axis": [0, 1, 0], "radius": "15 mm"}],
    }  # fmt: skip


@pytest.mark.parametrize("table", [False, True])
def test_ten_small_modules_run_to_a_verdict_and_their_stops_hold(table: bool) -> None:
    r = _run(_small(table))
    s = r.summary
    assert s["outcome"] not in ("unfinished", "")
    # the modules that saturate stop within 0.5 deg of their 17 deg stop
    assert math.degrees(float(np.max(np.abs(r.angle)))) <= 17.0 + 0.5
    # and at every physics step: a period that overruns a stop by 0.25 deg is stepped again
    assert 0.0 <= s["engine_info"]["stop_overrun"] <= math.radians(0.25)
    switches = [e for e in s["events"] if e["kind"] == "switch"]
    assert switches and all(e["support"] == 0 for e in switches)


@pytest.mark.parametrize("gravity", ["0 m/s^2", "9.80665 m/s^2"])
def test_ideal_actuators_turn_at_their_rate_to_the_stop(gravity: str) -> None:
    # an ideal actuator turns its hinge at its rate while driven, whatever the load (the
    # kinematic model's definition): 5 deg/s to the 17 deg stop, the same outcome as the statics
    out = {}
    for engine in ("kinematic", "mujoco"):
        data = _free(engine, actuator={"model": "ideal", "rate": "5 deg/s"},
                     hinge_damping="0.001 N*m*s/rad")  # fmt: skip
        data["world"] = {"gravity": gravity}
        r = _run(data)
        a = np.degrees(np.abs(r.angle[:, 0, 0]))
        moving = np.flatnonzero((a > 1.0) & (a < 16.0))
        rate = np.polyfit(r.time[moving], a[moving], 1)[0]
        assert rate == pytest.approx(5.0, rel=1e-3), engine
        assert float(a[-1]) == pytest.approx(17.0, abs=0.05), engine
        out[engine] = r.summary["outcome"]
    assert out["mujoco"] == out["kinematic"]


def _capstan_slide(mu: float, wrap: float, ratio: float, seconds: float = 0.2) -> float:
    """How far (m) the held end of a chain wrapped ``wrap`` round a pole slides in ``seconds``
    when it is held with 1 N and its other end pulled with ``ratio exp(mu wrap)`` N.

    The scene is the engine's own MJCF (:func:`robot_mjcf`: its links, the contact pairs with
    the combined friction, its contact settings): modules 1 mm long and 0.6 mm wide (issue 19's
    trial) wrapped as a regular polygon whose edges touch a 20 mm pole, the module's and the
    pole's friction both ``mu`` (combined: ``mu``), gravity off. Two edits make it a rope: the
    first basal element gets a free joint (it is welded to the world in a robot) and the springs
    no stiffness (the hinges turn freely); the physics step is 0.5 ms.
    """
    import xml.etree.ElementTree as ET

    import mujoco

    from tendrilsim.export._robot_mjcf import robot_mjcf

    L, r, R, nt, dt = 1e-3, 0.3e-3, 20e-3, 4, 5e-4
    na = max(2, round(wrap / (2.0 * math.atan(L / (2.0 * (R + r))))))
    delta = wrap / na  # each arc hinge turns by delta; the edges' middles at R + r from the axis
    n = 2 * nt + na
    data = {
        "robot": {"modules": n, "control_period": "100 ms", "engine": "mujoco",
                  "module": {"length": f"{L} m", "hinge": f"{L / 2} m", "width": f"{2 * r} m",
                             "mass": "1e-4 kg", "limit_angle": "30 deg", "friction": mu,
                             "hinge_damping": "1e-5 N*m*s/rad"}},
        "circumnutation": {"mode": "2d", "cone_angle": "5 deg", "period": "60 s"},
        "world": {"gravity": "0 m/s^2"},
        # the first arc hinge at z = L/2 + nt L; the edge before it ends there, its middle at the
        # pole's centre height, R + r from the axis
        "support": [{"kind": "cylinder", "center": [f"{R + r} m", "0 m", f"{nt * L} m"],
                     "axis": [0, 1, 0], "radius": f"{R} m", "friction": mu}],
    }  # fmt: skip
    th = np.zeros((n, 1))
    th[nt : nt + na, 0] = delta
    root = ET.fromstring(robot_mjcf(robot_scenario_from_dict(data), np.eye(4), th).xml)
    key = root.find("keyframe")
    assert key is not None
    root.remove(key)
    hold = root.find(".//body[@name='m0_basal']")
    assert hold is not None
    hold.insert(0, ET.Element("freejoint", {"name": "hold"}))
    m = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    pair = next(i for i in range(m.npair) if "support0" in (
        m.geom(int(m.pair_geom1[i])).name, m.geom(int(m.pair_geom2[i])).name))  # fmt: skip
    assert m.pair_friction[pair, 0] == pytest.approx(mu)
    m.tendon_stiffness[:] = 0.0
    m.opt.timestep = dt
    d = mujoco.MjData(m)
    for j in range(n):
        d.qpos[m.jnt_qposadr[m.joint(f"m{j}_h0").id]] = th[j, 0]
    mujoco.mj_forward(m, d)
    first, last = m.body("m0_basal").id, m.body(f"m{n - 1}_upper").id
    x0 = d.xpos[first].copy()
    steps = round(seconds / dt)
    for k in range(steps):
        ramp = min(1.0, k / (0.2 * steps))
        d.xfrc_applied[last, :3] = ramp * ratio * math.exp(mu * wrap) * np.array(
            [math.sin(wrap), 0.0, math.cos(wrap)])  # fmt: skip
        d.xfrc_applied[first, :3] = ramp * np.array([0.0, 0.0, -1.0])
        mujoco.mj_step(m, d)
    return float(np.linalg.norm(d.xpos[first] - x0))


@pytest.mark.parametrize("mu", [0.2, 0.5])
@pytest.mark.parametrize("wrap", [math.pi / 2, math.pi])
def test_the_engines_chain_holds_0_9_and_slips_at_1_1_times_the_capstan_load(
    mu: float, wrap: float
) -> None:
    # Euler-Eytelwein: a wrap holds while T_load <= exp(mu theta) T_tip. At 0.9 x the held end
    # moves less than 1 mm in 0.2 s (the chain settling on the pole: 0.43, 0.29, 0.27 mm after
    # 0.2, 0.4, 0.8 s at mu 0.5, 180 deg, no creep), at 1.1 x it runs off (> 0.5 m)
    assert _capstan_slide(mu, wrap, 0.9) < 1e-3
    assert _capstan_slide(mu, wrap, 1.1) > 0.5


def test_a_chain_longer_than_the_xml_reader_takes_is_nested_in_segments() -> None:
    # MuJoCo's XML reader takes 500 nested elements (240 modules of two bodies); the engine's
    # model nests longer chains segment by segment (MjSpec): 300 modules, two segments. Its pose
    # is ModuleChain's (the kinematic engine's) to 1e-12 m, and a control period runs
    import types

    from tendrilsim.robot import ModuleChain
    from tendrilsim.robot.engines.mujoco import MujocoEngine

    n = 300
    data = _free(mass="0.001 kg", hinge_damping="0.002 N*m*s/rad")
    data["robot"]["modules"] = n
    sc = robot_scenario_from_dict(data, units_required=True)
    eng = MujocoEngine(types.SimpleNamespace(sc=sc, n=n, H=1))
    theta = np.full((n, 1), 0.001)
    st = eng.start(0.0, np.eye(4), theta)
    m = eng.model
    assert m.nbody == 1 + 2 * n and m.njnt == n and m.ntendon == 2 * n and m.nsensor == 2 * n
    assert m.npair == 2 * n - 1  # every link but the welded first one, with the post
    first = m.body(eng.spec.name(240, "m240_basal")).id
    assert m.body_parentid[first] == m.body("m239_upper").id
    mods = sc.robot.modules
    chain = ModuleChain([md.length for md in mods], [md.hinge for md in mods],
                        [md.width / 2 for md in mods], 1)  # fmt: skip
    frames = chain.frames(np.eye(4), theta)
    ids = [m.body(eng.spec.name(j, f"m{j}_basal")).id for j in range(n)]
    np.testing.assert_allclose(eng.data.xpos[ids], frames[0 : 2 * n : 2, :3, 3], atol=1e-12)
    np.testing.assert_allclose(st.theta, theta, atol=1e-15)


def test_a_run_ends_with_a_verdict_once_the_chain_has_settled() -> None:
    # one module under a sideways 1 g, heated for 40 s: with the default pin damping (the file
    # gives none) it settles and the run ends tail = 1 s after the heating, with a verdict; an
    # undamped hinge swings for ever (MuJoCo keeps its energy) and the run ends unfinished
    from tendrilsim.export._robot_mjcf import PIN_DAMPING
    from tendrilsim.robot.engines.mujoco import SETTLE_SPEED

    assert PIN_DAMPING == 0.01 and SETTLE_SPEED == 1e-3
    ends = {}
    for damping in (None, "0 N*m*s/rad"):
        data = _free(**({} if damping is None else {"hinge_damping": damping}))
        data["world"] = {"gravity": ["9.80665 m/s^2", "0 m/s^2", "0 m/s^2"]}
        data["robot"]["duration"] = "60 s"
        r = _run(data)
        ends[damping] = (r.summary["outcome"], float(r.time[-1] - r.summary["search_end"]))
    assert ends[None][0] not in ("unfinished", "") and ends[None][1] == pytest.approx(41.0)
    assert ends["0 N*m*s/rad"] == ("unfinished", pytest.approx(60.0))


def test_modules_of_different_friction_meet_with_the_combined_coefficient() -> None:
    # five 30 mm modules of friction 0.2, 0.5, 0.8, 0.8, 0.8 curled back onto themselves: module
    # 4 meets module 0 with 2 (0.2)(0.8) / 1.0 = 0.32 (explicit pairs, in place of MuJoCo's max,
    # 0.8); links that MuJoCo's filters keep apart (one rigid body, or parent and child) get none
    import mujoco

    from tendrilsim.export._robot_mjcf import robot_mjcf
    from tendrilsim.mechanics import combine_friction

    mods = [{"friction": mu, "limit_angle": "90 deg", "length": "30 mm", "hinge": "15 mm"}
            for mu in (0.2, 0.5, 0.8, 0.8, 0.8)]  # fmt: skip
    sc = robot_scenario_from_dict({
        "robot": {"module": mods, "control_period": "100 ms", "engine": "mujoco"},
        "circumnutation": {"mode": "2d", "cone_angle": "5 deg", "period": "60 s"},
        "world": {"gravity": "0 m/s^2"},
    })  # fmt: skip
    spec = robot_mjcf(sc, np.eye(4), np.array([[0.0], [1.2], [1.2], [1.5], [0.0]]))
    m = mujoco.MjModel.from_xml_string(spec.xml)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    met = [(frozenset((m.geom(int(c.geom1)).name, m.geom(int(c.geom2)).name)), float(c.friction[0]))
           for c in (d.contact[i] for i in range(d.ncon))]  # fmt: skip
    assert {k for k, _ in met} == {frozenset(("m0_basal", "m4_upper")),
                                   frozenset(("m0_upper", "m4_upper"))}  # fmt: skip
    assert all(mu == pytest.approx(0.32) for _, mu in met)
    assert d.ncon <= 4  # at most two capsule contacts per pair: MuJoCo's own are not added
    pairs = {
        frozenset((m.geom(int(a)).name, m.geom(int(b)).name)): float(f[0])
        for a, b, f in zip(m.pair_geom1, m.pair_geom2, m.pair_friction, strict=True)
    }
    assert frozenset(("m0_upper", "m2_basal")) not in pairs  # one is the other's parent body
    assert frozenset(("m0_basal", "m1_basal")) not in pairs  # excluded: they share a hinge
    assert pairs[frozenset(("m1_basal", "m3_upper"))] == pytest.approx(combine_friction(0.5, 0.8))
