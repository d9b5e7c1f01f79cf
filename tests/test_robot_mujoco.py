"""The mujoco robot engine and its MJCF against hand calculations: statics (the paper's module
free, under 1 g, with a payload; a cantilever chain), energy (frictionless, undamped), switches
and contact forces with their balance, the capstan (documented gap), the missing extra."""

from __future__ import annotations

import dataclasses
import math
import sys
import types
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from tendrilsim.errors import InputError
from tendrilsim.export._robot_mjcf import physics_timestep, robot_mjcf, spring_element
from tendrilsim.mechanics.sma import stack_springs
from tendrilsim.robot import robot_scenario_from_dict
from tendrilsim.robot.engines import ENGINES, SpringSet

mujoco = pytest.importorskip("mujoco")

from tendrilsim.robot.engines.mujoco import MujocoEngine  # noqa: E402

G = 9.80665
# the paper's module (4.2.1, Fig. 11; the robot scenario's defaults): 78 mm, hinge at 30 mm, 24 mm
# wide, 0.08 kg, stop 17 deg, lever 12 mm, springs mounted 36 mm, trained 29 mm
L_MOD, HINGE, MASS, ARM, L_M, L_A = 78e-3, 30e-3, 0.08, 12e-3, 36e-3, 29e-3


def scenario(modules: int = 1, gravity: tuple[float, float, float] = (0.0, 0.0, 0.0),
             damping: float = 2e-3, mass: float = MASS, payload: float = 0.0,
             support: list[dict[str, Any]] | None = None, friction: float = 0.0,
             period: str = "100 ms", threshold: str = "1 mm",
             table: dict[str, Any] | None = None) -> Any:  # fmt: skip
    """A robot scenario of paper modules (SI numbers where no unit is written)."""
    world: dict[str, Any] = {"gravity": [f"{g} m/s^2" for g in gravity]}
    if table is not None:
        world["table"] = table
    data: dict[str, Any] = {
        "robot": {"modules": modules, "control_period": period, "engine": "mujoco",
                  "payload": f"{payload} kg",
                  "module": {"mass": f"{mass} kg", "sensors": {"threshold": threshold},
                             "hinge_damping": f"{damping} N*m*s/rad",
                             "hinge_friction": f"{friction} N*m"}},
        "circumnutation": {"mode": "2d", "cone_angle": "20 deg", "period": "60 s"},
        "world": world,
    }  # fmt: skip
    if support:
        data["support"] = support
    return robot_scenario_from_dict(data)


def springs(sc: Any, martensite: np.ndarray) -> SpringSet:
    """The scenario's springs at the martensite fractions (n, H, 2), no memory."""
    mods = sc.robot.modules
    n, H = len(mods), mods[0].hinges
    el = stack_springs([spring_element(m.actuator) for m in mods for _ in range(2 * H)])
    arr = {
        f.name: np.asarray(getattr(el, f.name)).reshape(n, H, 2)
        for f in dataclasses.fields(el)
        if f.name not in ("equivalent", "tension_only", "material")
    }
    el = dataclasses.replace(el, **arr)
    return SpringSet(
        element=el, martensite=np.asarray(martensite, dtype=float),
        memory=np.zeros((n, H, 2)), temperature=np.full((n, H, 2), 300.0),
        mounted_length=np.full((n, H, 2), L_M), lever_arm=np.full((n, H), ARM),
        drive=np.zeros((n, H, 2)),
    )  # fmt: skip


def engine(sc: Any, base: np.ndarray | None = None) -> MujocoEngine:
    n = len(sc.robot.modules)
    eng = MujocoEngine(types.SimpleNamespace(sc=sc, n=n, H=sc.robot.modules[0].hinges))
    eng.start(0.0, np.eye(4) if base is None else base, np.zeros((n, 1)))
    return eng


def settle(eng: MujocoEngine, ss: SpringSet, dt: float = 0.1, t_max: float = 20.0) -> Any:
    st = None
    for k in range(int(t_max / dt)):
        st = eng.advance(k * dt, dt, ss)
        if k > 5 and np.max(np.abs(st.info["qvel"])) < 1e-9:
            break
    return st


#: the chain horizontal (its axis along world +x), its hinges bending up (+x local = +z world)
HORIZONTAL = np.array([[0, 0, 1, 0], [0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1]], dtype=float)
HOT_COLD = np.array([[[0.0, 1.0]]])  # spring 0 (toward +) hot, spring 1 cold


def hand_angle(load: float) -> float:
    """The hinge angle of one module whose gravity torque is ``-load cos(theta)`` (N m):
    the two springs of the SMA element (hot toward +, cold toward -) balance it, brentq."""
    el = spring_element(scenario().robot.modules[0].actuator)

    def torque(th: float) -> float:
        hot = float(el.force(L_M - ARM * th, 0.0))
        cold = float(el.force(L_M + ARM * th, 1.0))
        return ARM * (hot - cold) - load * math.cos(th)

    return brentq(torque, -0.3, 0.3, xtol=1e-14)


# -------------------------------------------------------------------------------------------------
def test_the_mjcf_loads_with_links_hinges_springs_switches_shapes_and_the_table() -> None:
    sc = scenario(
        2, gravity=(0.0, 0.0, -G),
        support=[{"kind": "cylinder", "center": ["60 mm", "0 mm", "100 mm"], "axis": [0, 1, 0],
                  "radius": "20 mm"}],
        table={"normal": [0, 1, 0], "friction": 0.3, "point": ["0 m", "-13 mm", "0 m"]},
    )  # fmt: skip
    spec = robot_mjcf(sc)
    m = mujoco.MjModel.from_xml_string(spec.xml)
    assert m.nbody == 1 + 2 * 2  # world + two links per module
    # two hinges, and a slide along the table's normal per upper element (the chain lies on it)
    assert m.njnt == 2 + 2 and m.ntendon == 4 and m.nu == 4
    assert [m.joint(i).name for i in range(m.njnt)] == ["m0_h0", "m0_lie", "m1_h0", "m1_lie"]
    assert m.nsensor == 2 * 2  # a touch sensor on each lateral side of each basal element
    assert np.allclose(m.jnt_range[0], [-math.radians(17), math.radians(17)])
    assert m.dof_damping[0] == pytest.approx(2e-3)
    assert np.allclose(m.opt.gravity, [0, 0, -G])
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC and m.opt.impratio == 10
    # mass split in proportion to length: 30/78 and 48/78 of 0.08 kg (hand)
    assert m.body("m0_basal").mass[0] == pytest.approx(MASS * 30 / 78)
    assert m.body("m0_upper").mass[0] == pytest.approx(MASS * 48 / 78)
    # the upper link's inertia about y: a box 24 x 24 x 48 mm, m (b^2 + c^2) / 12
    iy = MASS * 48 / 78 * (0.024**2 + 0.048**2) / 12
    assert m.body("m0_upper").inertia[1] == pytest.approx(iy)
    assert m.geom("table").friction[0] == pytest.approx(0.3)
    # every link meets every shape through an explicit pair with the scenario's coefficient: the
    # table's 0.3 as it is, the support's 0.5 combined with the modules' 0.5 (2 ab / (a + b))
    pairs = {
        frozenset((m.geom(int(a)).name, m.geom(int(b)).name)): float(f[0])
        for a, b, f in zip(m.pair_geom1, m.pair_geom2, m.pair_friction, strict=True)
    }
    assert set(pairs) == {frozenset((g, s)) for g in ("m0_upper", "m1_basal", "m1_upper")
                          for s in ("support0", "table")}  # fmt: skip
    assert all(mu == pytest.approx(0.3 if "table" in k else 0.5) for k, mu in pairs.items())
    assert m.geom("support0").contype == 0 and m.geom("support0").conaffinity == 0
    # the cold springs (k_M = 74.2 N/m, rest 29 mm) hold the straight chain: zero net torque
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert m.tendon_stiffness[0] == pytest.approx(74.22, rel=1e-3)
    assert np.allclose(d.qfrc_spring, 0.0, atol=1e-15)
    assert physics_timestep(0.1) == (pytest.approx(2e-3), 50)


def test_free_hinge_settles_at_the_two_modulus_angle_15_3_deg() -> None:
    # issue 18 / DESIGN.md: theta = (s/a)(k_A - k_M)/(k_A + k_M) = 15.3 deg, 0 g, no load
    el = spring_element(scenario().robot.modules[0].actuator)
    kA, kM = float(el.stiffness(0.0)), float(el.stiffness(1.0))
    closed = math.degrees(7e-3 / ARM * (kA - kM) / (kA + kM))
    assert closed == pytest.approx(15.3, rel=0.01)
    angles = []
    for scale in (1.0, 0.25):  # physics steps of 2 ms and 0.5 ms
        sc = scenario()
        eng = engine(sc)
        eng.spec.max_step *= scale  # type: ignore[union-attr]
        st = settle(eng, springs(sc, HOT_COLD), dt=sc.robot.control_period)
        angles.append(math.degrees(st.theta[0, 0]))
        # balance: the spring torque and the rest sum to zero at rest (recomputed from the state)
        tau_hand = springs(sc, HOT_COLD).torque(st.theta)
        assert st.torques["spring"][0, 0] == pytest.approx(float(tau_hand[0, 0]), abs=1e-9)
        assert abs(float(st.residual()[0, 0])) < 1e-8
    assert angles[0] == pytest.approx(closed, abs=0.2)
    assert angles[1] == pytest.approx(closed, abs=0.2)
    assert angles[0] == pytest.approx(angles[1], abs=1e-4)  # converged in the timestep


@pytest.mark.parametrize("payload", [0.0, 0.02])
def test_horizontal_module_under_1g_settles_at_the_quasi_static_angle(payload: float) -> None:
    # the upper element (48/78 of 0.08 kg at 24 mm) and a payload at the tip (48 mm), under 1 g:
    # the torque balance a (F_hot - F_cold) = (m_u g 24 mm + m_p g 48 mm) cos(theta), by brentq
    load = (MASS * 48 / 78 * 0.024 + payload * 0.048) * G
    expect = math.degrees(hand_angle(load))
    sc = scenario(gravity=(0.0, 0.0, -G), payload=payload)
    eng = engine(sc, HORIZONTAL)
    st = settle(eng, springs(sc, HOT_COLD))
    got = math.degrees(st.theta[0, 0])
    assert got == pytest.approx(expect, abs=0.2)
    # gravity torques reported by MuJoCo against the hand lever arms at the settled angle
    c = math.cos(st.theta[0, 0])
    assert st.torques["gravity"][0, 0] == pytest.approx(-MASS * 48 / 78 * 0.024 * G * c, rel=1e-6)
    assert st.torques["payload"][0, 0] == pytest.approx(-payload * 0.048 * G * c, abs=1e-12)
    assert abs(float(st.residual()[0, 0])) < 1e-7


def test_cantilever_chain_matches_the_hand_statics_within_1_percent() -> None:
    # three light paper modules (1 g each) horizontal under 1 g, both springs cold (k_M = 74.2
    # N/m each, balanced at 0): each hinge sags until a^2 (2 k_M) theta_j carries the weight of
    # everything beyond it. The hand calculation: the planar chain's torque balance, fsolve.
    n, mass = 3, 0.001
    sc = scenario(n, gravity=(0.0, 0.0, -G), mass=mass)
    el = spring_element(sc.robot.modules[0].actuator)
    K = ARM**2 * 2 * float(el.stiffness(1.0))  # N m / rad about each hinge

    def gravity_torques(th: np.ndarray) -> np.ndarray:
        # links in order: basal 0, upper 0, basal 1, ...; absolute angle of module j's upper
        # element and of module j+1's basal element: sum of th[:j+1]; masses by length
        phi_b = np.concatenate([[0.0], np.cumsum(th)[:-1]])
        phi_u = np.cumsum(th)
        pts, ms = [], []
        x = np.zeros(2)
        hinges = []
        for j in range(n):
            d_b = np.array([math.cos(phi_b[j]), math.sin(phi_b[j])])
            pts.append(x + 0.5 * HINGE * d_b)
            ms.append(mass * HINGE / L_MOD)
            x = x + HINGE * d_b
            hinges.append(x.copy())
            d_u = np.array([math.cos(phi_u[j]), math.sin(phi_u[j])])
            pts.append(x + 0.5 * (L_MOD - HINGE) * d_u)
            ms.append(mass * (L_MOD - HINGE) / L_MOD)
            x = x + (L_MOD - HINGE) * d_u
        tau = np.zeros(n)
        for j in range(n):
            for q in range(2 * j + 1, 2 * n):  # every link beyond hinge j
                tau[j] += -(pts[q][0] - hinges[j][0]) * ms[q] * G  # r x (0, -m g), z component
        return tau

    th_hand = fsolve(lambda th: gravity_torques(th) - K * th, np.zeros(n), xtol=1e-12)
    eng = engine(sc, HORIZONTAL)
    st = settle(eng, springs(sc, np.ones((n, 1, 2))), t_max=40.0)
    got = st.theta[:, 0]
    assert np.all(th_hand < 0) and np.degrees(abs(th_hand[0])) > 1.0  # it sags measurably
    assert np.allclose(got, th_hand, rtol=0.01)
    # MuJoCo's joint torques (gravity, springs) against the hand ones at the settled angles
    assert np.allclose(st.torques["gravity"][:, 0], gravity_torques(got), rtol=0.01)
    assert np.allclose(st.torques["spring"][:, 0], -K * got, rtol=1e-6)
    assert np.max(np.abs(st.residual())) < 1e-8


def _swing_energy(base: np.ndarray, g: float, step_scale: float = 1.0) -> np.ndarray:
    """Energy above the rest state of three paper modules swung 5 deg at each hinge from the
    straight pose and let go, sampled every 10 ms for 10 s, J (no damping, friction, contact)."""
    n = 3
    sc = scenario(n, gravity=(0.0, 0.0, -g), damping=0.0)
    eng = engine(sc, base)
    eng.spec.max_step *= step_scale  # type: ignore[union-attr]
    ss = springs(sc, np.ones((n, 1, 2)))  # cold: the straight chain is the rest state
    e_rest = eng.advance(0.0, 0.0, ss).info["potential_energy"]
    eng.data.qpos[eng._qadr] = math.radians(5.0)
    eng._forward()
    energies = []
    for k in range(1000):
        st = eng.advance(0.01 * k, 0.01, ss)
        energies.append(st.info["potential_energy"] + st.info["kinetic_energy"] - e_rest)
        assert not np.any(st.at_stop)  # no stop, no dissipation there
    return np.array(energies)


#: the chain hanging down from its base (z local = -z world), gravity straightens it
HANGING = np.diag([1.0, -1.0, -1.0, 1.0])


@pytest.mark.parametrize(("base", "g"), [(HORIZONTAL, 0.0), (HANGING, G)])
def test_frictionless_undamped_unheated_chain_keeps_its_energy_within_1_percent(
    base: np.ndarray, g: float
) -> None:
    # the paper's modules in microgravity, and hanging under 1 g (upright or horizontal they
    # would rest on their stops, which dissipate). The drift: the mean energy of the last
    # second against the first's (the semi-implicit Euler step's energy oscillates by O(omega
    # dt) within a swing; that oscillation is bounded, below 3 % peak to peak at 2 ms).
    E = _swing_energy(base, g)
    drift = abs(E[-100:].mean() - E[:100].mean()) / E[0]
    assert E[0] > 0 and drift < 0.01
    assert np.ptp(E) / E[0] < 0.03
    # convergence: the drift is first order in the timestep
    E2 = _swing_energy(base, g, 0.5)
    drift2 = abs(E2[-100:].mean() - E2[:100].mean()) / E2[0]
    assert drift2 == pytest.approx(0.5 * drift, rel=0.15)


def test_switch_contact_force_and_its_balance_on_a_cylinder() -> None:
    # one module in 0 g, its hot spring bends it (+x) into a cylinder beside the upper element:
    # the contact carries the spring torque (balance), the basal switch sees the cylinder only
    # within its reach
    sup = [{"kind": "cylinder", "center": ["27 mm", "0 mm", "60 mm"], "axis": [0, 1, 0],
            "radius": "10 mm"}]  # fmt: skip
    sc = scenario(support=sup)
    eng = engine(sc)
    st = settle(eng, springs(sc, HOT_COLD))
    assert 0 < math.degrees(st.theta[0, 0]) < 15.0  # held by the cylinder below 15.3 deg
    on_upper = [c for c in st.contacts if c.element == "upper" and c.support == 0]
    assert on_upper and on_upper[0].normal_force > 0
    # the contact's torque about the hinge balances the springs' (recomputed from the state)
    tau_s = float(springs(sc, HOT_COLD).torque(st.theta)[0, 0])
    assert st.torques["contact"][0, 0] == pytest.approx(-tau_s, rel=1e-3)
    c = on_upper[0]
    hinge = np.array([0.0, 0.0, HINGE])
    arm = np.cross(c.point - hinge, c.normal * c.normal_force + c.friction)[1]
    assert arm == pytest.approx(-tau_s, rel=0.02)  # the one contact carries it (frictionless)
    assert st.blocked[0, 0] and not st.pressed[0]  # the upper element has no switch

    # a cylinder beside the basal element, 0.5 mm from it: within the 1 mm reach, side +1
    sup2 = [{"kind": "cylinder", "center": ["22.5 mm", "0 mm", "15 mm"], "axis": [0, 1, 0],
             "radius": "10 mm"}]  # fmt: skip
    sc2 = scenario(support=sup2)
    st2 = engine(sc2).start(0.0, np.eye(4), np.zeros((1, 1)))
    assert st2.pressed[0] and st2.side[0] == 1
    sc3 = scenario(support=sup2, threshold="0.2 mm")
    st3 = engine(sc3).start(0.0, np.eye(4), np.zeros((1, 1)))
    assert not st3.pressed[0]


def test_the_engine_is_registered_and_says_which_extra_it_needs(monkeypatch: Any) -> None:
    assert ENGINES["mujoco"] is MujocoEngine
    sc = scenario()
    monkeypatch.setitem(sys.modules, "mujoco", None)  # as if not installed
    with pytest.raises(InputError, match=r"tendrilsim\[physics\]"):
        MujocoEngine(types.SimpleNamespace(sc=sc, n=1, H=1))
    with pytest.raises(InputError, match=r"robot.engine: 'mujoco' needs MuJoCo.*\[physics\]"):
        scenario()  # validate says so too, before any work


# -------------------------------------------------------------------------------------------------
def _capstan_slide(mu: float, wrap: float, ratio: float) -> float:
    """How far (m) a chain wrapped ``wrap`` over a cylinder slides in 0.2 s when its load end is
    pulled with 1 N and its other end held with ``ratio`` times the capstan force
    ``exp(-mu wrap)`` N. MuJoCo with the engine's contact settings (:data:`CONTACT`): planar
    links 1 mm long of 0.3 mm radius (issue 19's trial) over a 20 mm cylinder, gravity off."""
    from tendrilsim.export._robot_mjcf import CONTACT

    r, R, seg, tail, dt = 0.3e-3, 20e-3, 1e-3, 4e-3, 5e-4
    Rc = R + r
    phi0, phi1 = math.pi / 2 + wrap / 2, math.pi / 2 - wrap / 2

    def arc(phi: float) -> np.ndarray:
        return np.array([Rc * math.cos(phi), Rc * math.sin(phi)])

    def tangent(phi: float) -> np.ndarray:  # along the chain (phi decreasing)
        return np.array([math.sin(phi), -math.cos(phi)])

    nt, na = round(tail / seg), max(2, round(Rc * wrap / seg))
    P = [arc(phi0) - tangent(phi0) * seg * i for i in range(nt, 0, -1)]
    P += [arc(phi0 - wrap * i / na) for i in range(na + 1)]
    P += [arc(phi1) + tangent(phi1) * seg * i for i in range(1, nt + 1)]
    pts = np.array(P)
    opt = (
        f'timestep="{dt}" gravity="0 0 0" cone="{CONTACT["cone"]}" '
        f'impratio="{CONTACT["impratio"]}" integrator="{CONTACT["integrator"]}"'
    )
    xml = (
        f'<mujoco><compiler angle="radian"/><option {opt}/><default><geom solref='
        f'"{CONTACT["solref"]}" solimp="{CONTACT["solimp"]}" friction="{mu} 0 0" condim="3"/>'
        f'<joint damping="1e-5" armature="1e-9"/></default><worldbody><geom type="cylinder" '
        f'size="{R} 0.05" quat="0.7071068 0.7071068 0 0" contype="1" conaffinity="2"/>'
    )
    prev, close = 0.0, ""
    for i in range(len(pts) - 1):
        d = pts[i + 1] - pts[i]
        ang = math.atan2(d[0], d[1])
        if i == 0:
            xml += (
                f'<body name="b0" pos="{pts[0][0]} 0 {pts[0][1]}" euler="0 {ang} 0"><joint '
                'type="slide" axis="1 0 0"/><joint type="slide" axis="0 0 1"/><joint type='
                '"hinge" axis="0 1 0"/>'
            )
        else:
            xml += (
                f'<body name="b{i}" pos="0 0 {np.linalg.norm(pts[i] - pts[i - 1])}" '
                f'euler="0 {ang - prev} 0"><joint type="hinge" axis="0 1 0"/>'
            )
        xml += (
            f'<geom type="capsule" fromto="0 0 0 0 0 {np.linalg.norm(d)}" size="{r}" '
            'mass="1e-4" contype="2" conaffinity="1"/>'
        )
        prev, close = ang, close + "</body>"
    m = mujoco.MjModel.from_xml_string(xml + close + "</worldbody></mujoco>")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    first, last = m.body("b0").id, m.body(f"b{len(pts) - 2}").id
    x0 = d.xpos[first].copy()
    t0, t1 = tangent(phi0), tangent(phi1)
    steps = round(0.2 / dt)
    for k in range(steps):
        ramp = min(1.0, k / (0.2 * steps))
        d.xfrc_applied[last, :3] = ramp * np.array([t1[0], 0.0, t1[1]])
        d.xfrc_applied[first, :3] = (
            -ramp * ratio * math.exp(-mu * wrap) * np.array([t0[0], 0.0, t0[1]])
        )
        mujoco.mj_step(m, d)
    return float(np.linalg.norm(d.xpos[first] - x0))


@pytest.mark.parametrize("mu", [0.2, 0.5])
@pytest.mark.parametrize("wrap", [math.pi / 2, math.pi])
def test_capstan_holds_within_10_percent_of_exp_mu_theta(mu: float, wrap: float) -> None:
    # the capstan equation (Euler-Eytelwein): the chain holds while T_load / T_hold <=
    # exp(mu theta). 10 % above the holding force it stays (< 0.1 mm in 0.2 s), 10 % below it
    # runs off (> 10 mm): MuJoCo's holding force is within 10 % of exp(-mu theta).
    assert _capstan_slide(mu, wrap, 1.1) < 1e-4
    assert _capstan_slide(mu, wrap, 0.9) > 1e-2


@pytest.mark.parametrize(
    ("g", "base", "payload"),
    [(0.0, np.eye(4), 0.0), (G, HORIZONTAL, 0.0), (G, HORIZONTAL, 0.02)],
    ids=["free", "1g", "1g-payload"],
)
def test_mujoco_settles_where_the_quasi_static_engine_balances(
    g: float, base: np.ndarray, payload: float
) -> None:
    # issue 19's statics cross-check: the same springs (hot +, cold -) on the paper's module,
    # the statics hinge of the kinematic engine against MuJoCo at rest: within 0.2 deg
    from tendrilsim.robot import RobotSimulator
    from tendrilsim.robot.engines import KinematicEngine

    sc = scenario(gravity=(0.0, 0.0, -g), payload=payload)
    ss = springs(sc, HOT_COLD)
    ke = KinematicEngine(RobotSimulator(sc))
    st = ke.start(0.0, base, np.zeros((1, 1)))
    for k in range(20):
        st = ke.advance(0.1 * k, 0.1, ss)
    mj = settle(engine(sc, base), ss)
    assert math.degrees(mj.theta[0, 0]) == pytest.approx(math.degrees(st.theta[0, 0]), abs=0.2)
    assert abs(float(mj.residual()[0, 0])) < 1e-7  # MuJoCo's own balance, recomputed
