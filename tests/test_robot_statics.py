"""The statics hinge (issue 18): every hinge in torque balance at every recorded step, the hand
calculations of the paper's module, and the outcomes that gravity, friction and payload change.

The balance is recomputed here from the recorded angles, martensite fractions and memory with an
independent derivation (the spring from its geometry, gravity summed mass by mass), not with the
engine's code; the reactions (friction, table, contact, stop) are taken from the record and
checked to be admissible (inside their bands, pushing the right way, only where they act).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim.mechanics.sma import SMASpring
from tendrilsim.robot import (
    RobotResult,
    load_robot_scenario,
    robot_scenario_from_dict,
    simulate_robot,
)
from tendrilsim.robot._scenario import RobotScenario

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
G = 9.80665


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def recompute(sc: RobotScenario, r: RobotResult) -> dict[str, np.ndarray]:
    """Spring, gravity, payload and damping torques and the table band, from the record."""
    mods = sc.robot.modules
    n, H = len(mods), r.angle.shape[2]
    g = np.asarray(sc.world.gravity, dtype=float)
    mu_press = 0.0
    if sc.world.table is not None:
        nt = np.asarray(sc.world.table.unit_normal)
        press = max(0.0, -float(g @ nt))
        g = g + press * nt
        mu_press = sc.world.table.friction * press
    # each spring from its geometry: d, D = wire length / (pi n_c), n_c = active / d coils
    springs = []
    for m in mods:
        a = m.actuator
        nc = a.active_length / a.wire.diameter
        D = a.wire.length / (math.pi * nc)
        springs.append(
            SMASpring.from_geometry(a.wire.diameter, D, nc, a.active_length, a.wire.material)
        )
    N = r.time.shape[0]
    out = {k: np.full((N, n, H), np.nan) for k in ("spring", "gravity", "payload", "damping")}
    out["band"] = np.full((N, n, H), np.nan)
    dt = sc.robot.control_period
    rows = np.nonzero(np.isfinite(r.torques["spring"][:, 0, 0]))[0]
    for k in rows:
        fr = r.frames_at(int(k))
        pts = fr[:, :3, 3]
        masses: list[tuple[int, float, np.ndarray]] = []  # (owner hinge index, m, position)
        for j, m in enumerate(mods):
            # the mass in proportion to each element's length at its middle (default centre)
            masses.append((2 * j, m.mass * m.hinge / m.length, 0.5 * (pts[2 * j] + pts[2 * j + 1])))
            masses.append(
                (
                    2 * j + 1,
                    m.mass * (1 - m.hinge / m.length),
                    0.5 * (pts[2 * j + 1] + pts[2 * j + 2]),
                )
            )
        for j, m in enumerate(mods):
            a_l = m.lever_arm
            for h in range(H):
                th = float(r.angle[k, j, h])
                sp = springs[j]
                L = m.actuator.mounted_length
                F0 = float(sp.force(L - a_l * th, r.martensite[k, j, h, 0], r.memory[k, j, h, 0]))
                F1 = float(sp.force(L + a_l * th, r.martensite[k, j, h, 1], r.memory[k, j, h, 1]))
                out["spring"][k, j, h] = a_l * (F0 - F1)
                pre = fr[2 * j] @ np.array(
                    [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, m.hinge], [0, 0, 0, 1.0]]
                )
                p = pre[:3, 3]
                if h == 0:
                    axis = pre[:3, 1]
                else:  # -x of pre Ry(theta_a)
                    ta = float(r.angle[k, j, 0])
                    axis = -(math.cos(ta) * pre[:3, 0] - math.sin(ta) * pre[:3, 2])
                # every distal point mass (the upper element of j and all beyond): m_k, r_k
                mk = np.array([mm for o, mm, _ in masses if o >= 2 * j + 1])
                rk = np.array([rr for o, _, rr in masses if o >= 2 * j + 1])
                rel = rk - p
                tg = float(axis @ _cross(mk @ rel, g))  # a . sum m_k (r_k - p) x g
                arms = np.linalg.norm(np.cross(axis[None, :], rel), axis=1)
                band = mu_press * float(mk @ arms)
                tip = pts[-1]
                out["gravity"][k, j, h] = tg
                out["payload"][k, j, h] = float(axis @ _cross(tip - p, sc.robot.payload * g))
                band += mu_press * sc.robot.payload * float(np.linalg.norm(_cross(axis, tip - p)))
                out["band"][k, j, h] = band
                prev = r.angle[k - 1, j, h]
                out["damping"][k, j, h] = -m.hinge_damping * (th - prev) / dt
    return out


def contact_torques(sc: RobotScenario, r: RobotResult) -> np.ndarray:
    """``a . sum_e (M_e - p x F_e)`` about every hinge from the recorded contact forces on the
    elements it turns (upper element of its module and all beyond), (N, n, H), N m."""
    mods = sc.robot.modules
    n, H = len(mods), r.angle.shape[2]
    F = np.asarray(r.contact_element_force)
    M = np.asarray(r.contact_element_moment)
    out = np.zeros((r.time.shape[0], n, H))
    for k in range(r.time.shape[0]):
        fr = r.frames_at(int(k))
        for j, m in enumerate(mods):
            pre = fr[2 * j] @ np.array(
                [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, m.hinge], [0, 0, 0, 1.0]]
            )
            p = pre[:3, 3]
            Fd = F[k, 2 * j + 1 :].sum(axis=0)
            Md = M[k, 2 * j + 1 :].sum(axis=0)
            for h in range(H):
                if h == 0:
                    axis = pre[:3, 1]
                else:
                    ta = float(r.angle[k, j, 0])
                    axis = -(math.cos(ta) * pre[:3, 0] - math.sin(ta) * pre[:3, 2])
                out[k, j, h] = float(axis @ (Md - _cross(p, Fd)))
    return out


def check_balance(sc: RobotScenario, r: RobotResult, tol: float = 1e-8) -> float:
    """Assert the balance and the reactions' admissibility; return the largest |residual|, N m."""
    rc = recompute(sc, r)
    rec = r.torques
    rows = np.isfinite(rc["spring"][:, 0, 0])
    assert rows.sum() >= 1
    res = (
        rc["spring"] + rc["gravity"] + rc["payload"] + rc["damping"]
        + rec["friction"] + rec["table"] + rec["contact"] + rec["stop"]
    )[rows]  # fmt: skip
    worst = float(np.max(np.abs(res)))
    assert worst < tol, worst
    # the contact torques are those of one set of contact forces: recomputed about every hinge
    # from the recorded force and moment on each element (every element the hinge turns)
    ct = contact_torques(sc, r)
    np.testing.assert_allclose(rec["contact"][rows], ct[rows], rtol=0, atol=1e-9)
    assert np.all(r.contact_force[rows] >= 0.0)
    # the recorded terms are the recomputed ones
    for k in ("spring", "gravity", "payload", "damping"):
        np.testing.assert_allclose(rec[k][rows], rc[k][rows], rtol=0, atol=1e-10)
    # reactions: friction within the hinge's Coulomb torque, table within its band
    tau_c = np.array([[m.hinge_friction] for m in sc.robot.modules])
    assert np.all(np.abs(rec["friction"][rows]) <= tau_c + 1e-12)
    assert np.all(np.abs(rec["table"][rows]) <= rc["band"][rows] + 1e-12)
    # the stop pushes back from the stop, only there
    stop = rec["stop"][rows]
    th = r.angle[rows]
    lim = np.array([[m.limit_angle] for m in sc.robot.modules])
    assert np.all((stop == 0) | (np.abs(th) >= lim - 1e-9))
    assert np.all(stop * th <= 1e-15)
    return worst


def _pole(**changes: Any) -> dict[str, Any]:
    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    for path, value in changes.items():
        node = data
        keys = path.split("__")
        for key in keys[:-1]:
            node = node.setdefault(key, {})
        node[keys[-1]] = value
    return data


ROBOT_EXAMPLES = sorted(EXAMPLES.glob("robot_*.toml"))


@pytest.mark.parametrize("path", ROBOT_EXAMPLES, ids=[p.name for p in ROBOT_EXAMPLES])
def test_every_hinge_of_every_robot_example_is_in_balance(path: Path) -> None:
    """The issue's "done when": recomputed from the recorded angles and temperatures (through
    the martensite fractions they gave), every hinge balances at every recorded step."""
    sc = load_robot_scenario(path)
    assert sc.robot.hinge == "statics"  # the default
    r = simulate_robot(sc)
    assert check_balance(sc, r) < 1e-8
    assert r.summary["engine_info"]["contact_solve_failures"] == 0


def _free(**robot: Any) -> dict[str, Any]:
    """Two paper modules; a thin post touches module 0's basal element on its -x side, so that
    its hinge turns away from the post (tests/test_robot.py's set-up)."""
    return {
        "name": "free module",
        "robot": {"modules": 2, "controller": {"name": "timer", "on_time": "40 s"},
                  "tail": "1 s", "control_period": "200 ms", **robot},
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": {"mode": "2d", "cone_angle": "5 deg", "period": "60 s",
                           "start_azimuth": "180 deg"},
        "support": [{"kind": "cylinder", "center": ["-17.5 mm", "0 mm", "15 mm"],
                     "axis": [0, 1, 0], "radius": "5 mm"}],
    }  # fmt: skip


def _settled_angle(r: RobotResult) -> float:
    k = int(np.argmax(r.martensite[:, 0, 0, 1] <= 0.0))  # the hot spring fully austenite
    assert r.martensite[k, 0, 0, 1] == 0.0 and r.martensite[k, 0, 0, 0] == 1.0
    return abs(float(r.angle[k, 0, 0]))


def test_the_paper_module_settles_at_15_3_deg() -> None:
    # issue 18's hand calculation (two-modulus springs, Waram 1993; An, Ryu and Cho 2012):
    # theta = (s / a) (k_A - k_M) / (k_A + k_M) = (7 / 12) (199.3 - 74.2) / (199.3 + 74.2) rad
    kA, kM = 28.2e9, 10.5e9  # the rates scale with G: the ratio is G's
    hand = math.degrees(7.0 / 12.0 * (kA - kM) / (kA + kM))
    assert hand == pytest.approx(15.3, rel=0.01)
    angles = []
    for period in ("400 ms", "200 ms", "100 ms"):
        data = _free(control_period=period)
        r = simulate_robot(robot_scenario_from_dict(data, units_required=True))
        angles.append(_settled_angle(r))
        check_balance(robot_scenario_from_dict(data, units_required=True), r)
    # quasi-static: the settled angle does not depend on the control period
    assert max(angles) - min(angles) < 1e-9
    assert math.degrees(angles[-1]) == pytest.approx(hand, rel=1e-6)


def test_microgravity_without_friction_reproduces_the_kinematic_geometry() -> None:
    # springs strong enough to reach the stop: over a lever of 8 mm the balance angle
    # (7 / 8) (k_A - k_M) / (k_A + k_M) = 23 deg lies past the 17 deg stop, where the kinematic
    # hinge (7 mm / 8 mm = 50 deg of free stroke) stops too
    data = _free()
    data["robot"]["module"] = {"lever_arm": "8 mm"}
    st = simulate_robot(robot_scenario_from_dict(data, units_required=True))
    data["robot"]["hinge"] = "kinematic"
    kin = simulate_robot(robot_scenario_from_dict(data, units_required=True))
    assert st.summary["per_module"][0]["saturated"] and kin.summary["per_module"][0]["saturated"]
    np.testing.assert_allclose(
        st.summary["per_module"][0]["final_angle"], kin.summary["per_module"][0]["final_angle"]
    )


# the paper's module by hand: k_M = G_M d^4 / (8 D^3 n), the cold pair's hinge stiffness
# 2 a^2 k_M, the upper element's mass 0.08 kg x 48/78 at 24 mm above the hinge (issue 18)
K_M = 10.5e9 * 0.75e-3**4 / (8 * 5.25e-3**3 * (29 / 0.75))
K_A = 28.2e9 * 0.75e-3**4 / (8 * 5.25e-3**3 * (29 / 0.75))
ARM = 12e-3
K_COLD = 2 * ARM**2 * K_M  # 0.0214 N m / rad
M_UP, H_UP, L_UP = 0.08 * 48 / 78, 24e-3, 48e-3


def _tilt(r: RobotResult, k: int) -> float:
    """Angle of the base's axis from vertical at sample k, rad."""
    return math.acos(float(r.base_transform[k, 2, 2]))


def _first(r: RobotResult) -> int:
    return int(np.searchsorted(r.time, r.summary["search_end"]))


def _sag_by_hand(load_moment: float, tilt: float) -> float:
    """|theta| where the cold pair holds the leaning upper element: K theta = M g sin(tilt +
    theta), M the distal first moment (kg m); brentq."""
    from scipy.optimize import brentq

    return brentq(lambda x: K_COLD * x - load_moment * G * math.sin(tilt + x), 0.0, 0.3)


def test_gravity_sags_one_module_as_the_hand_calculation_says() -> None:
    data = _free(modules=1)
    data["world"] = {}  # the default: standard gravity along -z
    sc = robot_scenario_from_dict(data, units_required=True)
    r = simulate_robot(sc)
    k = _first(r)
    hand = _sag_by_hand(M_UP * H_UP, _tilt(r, k))
    assert abs(float(r.angle[k, 0, 0])) == pytest.approx(hand, rel=1e-6)
    check_balance(sc, r)
    # microgravity: no sag at all
    r0 = simulate_robot(robot_scenario_from_dict(_free(modules=1), units_required=True))
    assert r0.angle[_first(r0), 0, 0] == 0.0


def test_a_payload_sags_the_hinge_and_past_its_stiffness_the_chain_cannot_stand() -> None:
    # critical payload at the tip (48 mm above the hinge): (K_COLD / g - M_UP H_UP) / L_UP
    critical = (K_COLD / G - M_UP * H_UP) / L_UP
    assert critical == pytest.approx(0.0208, rel=0.01)
    data = _free(modules=1, payload="0.015 kg")
    data["world"] = {}
    r = simulate_robot(robot_scenario_from_dict(data, units_required=True))
    k = _first(r)
    hand = _sag_by_hand(M_UP * H_UP + 0.015 * L_UP, _tilt(r, k))
    assert abs(float(r.angle[k, 0, 0])) == pytest.approx(hand, rel=1e-6)
    data = _free(modules=1, payload="0.03 kg")
    data["world"] = {}
    s = simulate_robot(robot_scenario_from_dict(data, units_required=True)).summary
    assert s["outcome"] == "underpowered"
    assert "module 0's hinge" in s["reason"] and "payload" in s["reason"]
    # in microgravity a payload weighs nothing: the same run as without it
    a = simulate_robot(robot_scenario_from_dict(_free(modules=1), units_required=True))
    b = simulate_robot(
        robot_scenario_from_dict(_free(modules=1, payload="1 kg"), units_required=True)
    )
    np.testing.assert_array_equal(a.angle, b.angle)
    assert b.summary["outcome"] == a.summary["outcome"]


def _on_table(mu: float, **robot: Any) -> dict[str, Any]:
    data = _free(**robot)
    data["world"] = {
        "gravity": ["0 m/s^2", "-9.80665 m/s^2", "0 m/s^2"],
        "table": {"normal": [0, 1, 0], "point": ["0 mm", "-12 mm", "0 mm"], "friction": mu},
    }
    return data


def test_table_friction_stops_the_hinge_where_the_hand_calculation_says() -> None:
    # one module flat on a table: the band mu g M_UP H_UP against the net spring torque
    # a (k_A (s - a theta) - k_M (s + a theta)), s = 7 mm: it stops where they are equal
    mu = 0.2
    band = mu * G * M_UP * H_UP
    theta = (ARM * 7e-3 * (K_A - K_M) - band) / (ARM**2 * (K_A + K_M))
    sc = robot_scenario_from_dict(_on_table(mu, modules=1), units_required=True)
    r = simulate_robot(sc)
    check_balance(sc, r)
    assert _settled_angle(r) == pytest.approx(theta, rel=1e-6)
    assert math.degrees(theta) == pytest.approx(11.9, abs=0.05)
    # two modules: the band mu g (M_UP H_UP + 0.08 kg x 87 mm) = 0.016 N m exceeds the 0.0105 N m
    # the springs give at 0 deg: the hinge cannot move
    two = simulate_robot(robot_scenario_from_dict(_on_table(mu, modules=2), units_required=True))
    assert two.summary["outcome"] == "underpowered"
    assert float(np.max(np.abs(two.angle[:, 0, 0]))) == 0.0
    # mu = 0: the table changes nothing (its normal force carries the weight): microgravity's run
    a = simulate_robot(robot_scenario_from_dict(_on_table(0.0, modules=2), units_required=True))
    b = simulate_robot(robot_scenario_from_dict(_free(modules=2), units_required=True))
    np.testing.assert_array_equal(a.angle, b.angle)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"robot__module__mass": "-0.08 kg"}, ["robot.module.mass", ">= 0 kg", "-0.08 kg"]),
        ({"world__gravity": "9.81"}, ["world.gravity", "9.81", "m/s^2"]),
        ({"world__table": {"normal": [0, 1, 0]}}, ["world.table.friction", "required"]),
        ({"robot__payload": "-1 kg"}, ["robot.payload", ">= 0 kg"]),
        ({"robot__hinge": "springy"}, ["robot.hinge", "'statics'", "'kinematic'"]),
        ({"robot__engine": "bullet"}, ["robot.engine", "'kinematic'"]),
        ({"robot__module__hinge_friction": "-1 N*m"}, ["robot.module.hinge_friction", ">= 0"]),
        ({"robot__module__mass_center": "70 mm"}, ["robot.module.mass_center", "[15, 54] mm"]),
        # issue 18: "1 ns" was accepted and ran for ever; the work is estimated and bounded
        ({"robot__control_period": "1 ns"}, ["robot.control_period", "1 ns", "budget"]),
        # and 1e6 A ran to 1e13 degC: the bound of `tendrilsim design sma --current`
        ({"robot__controller__current": "1e6 A"}, ["robot.controller.current", "<= 100 A"]),
        ({"robot__module__actuator__current": "1e6 A"}, ["actuator.current", "<= 100 A"]),
    ],
)
def test_bad_statics_input_is_refused_naming_the_field(
    change: dict[str, Any], words: list[str]
) -> None:
    from tendrilsim.errors import InputError

    data = _pole(**change)
    with pytest.raises(InputError) as exc:
        robot_scenario_from_dict(data, "pole.toml", units_required=True)
    text = str(exc.value)
    for w in words:
        assert w in text, (w, text)


def test_design_sma_and_the_robot_share_the_current_bound() -> None:
    from tendrilsim._cli import design
    from tendrilsim.mechanics.sma import MAX_CURRENT
    from tendrilsim.robot import _scenario, _sim

    # one constant: design sma's flag, the robot's fields and its run-time check
    assert design._RANGES["--current"][1] == MAX_CURRENT == 100.0
    assert _scenario.MAX_CURRENT is MAX_CURRENT and _sim.MAX_CURRENT is MAX_CURRENT


def test_a_controller_asking_for_more_than_the_bound_stops_the_run() -> None:
    from tendrilsim.behaviour.control import Command, Contact, ControllerBase, Heat
    from tendrilsim.errors import InputError

    class Huge(ControllerBase):
        def on_contact(self, contact: Contact) -> list[Command]:
            return [Heat(contact.unit, contact.side, 1e6, contact.time + 1.0)]

    sc = robot_scenario_from_dict(_free(modules=1), units_required=True)
    with pytest.raises(InputError, match="between 0 and 100 A"):
        simulate_robot(sc, controller=Huge())


def test_a_spring_past_the_safe_temperature_ends_the_run_as_overheated() -> None:
    from dataclasses import replace

    from tendrilsim.mechanics.sma import SMAWire

    sc = robot_scenario_from_dict(_free(modules=1), units_required=True)
    m = sc.robot.modules[0]
    w = m.actuator.wire
    # a documented safe temperature of 60 degC (a test value: the preset's is filled elsewhere);
    # 2 A heats the paper's spring past it (design sma: about 17 s to Af = 55 degC, and on)
    mat = replace(w.material, max_temperature=273.15 + 60.0)
    act = m.actuator.model_copy(update={"wire": SMAWire(w.diameter, w.length, mat)})
    mod = m.model_copy(update={"actuator": act})
    sc = sc.model_copy(update={"robot": sc.robot.model_copy(update={"modules": (mod,)})})
    r = simulate_robot(sc)
    s = r.summary
    assert s["outcome"] == "overheated"
    assert "module 0" in s["reason"] and "60.0 degC" in s["reason"]
    # it ends at the first recorded sample past the limit, no later
    T = r.temperature[:, 0, 0].max(axis=1)
    k = int(np.argmax(T > mat.max_temperature))
    assert k == T.shape[0] - 1
    assert T[k - 1] <= mat.max_temperature
    ev = next(e for e in s["events"] if e["kind"] == "overheated")
    assert ev["time"] == pytest.approx(float(r.time[k]))
    assert f"t = {r.time[k]:.2f} s" in s["reason"]


@pytest.mark.parametrize(
    ("n", "length", "radius", "center", "cone"),
    # (the scene 50 modules, 50 mm, pole 5 mm at (10, 25) mm, 25 deg agrees as well: 0.713 turns
    # against the tendril's 0.697; left out for the suite's time)
    [(40, 0.06, 8.0, (14.0, 30.0), 30.0)],
)
def test_ideal_short_modules_follow_the_tendril_on_more_scenes(
    n: int, length: float, radius: float, center: tuple[float, float], cone: float
) -> None:
    """tests/test_robot.py's tendril equivalence (ideal modules of 1 mm or so, hinged at their
    tops, the touch law) on two more scenes, with the statics hinge (the default)."""
    from tendrilsim.behaviour.simulator import simulate
    from tendrilsim.scenario import scenario_from_dict

    r_body = 0.25e-3
    support = [{"kind": "cylinder", "center": [f"{center[0]} mm", "0 mm", f"{center[1]} mm"],
                "axis": [0, 1, 0], "radius": f"{radius} mm"}]  # fmt: skip
    circ = {"mode": "2d", "cone_angle": f"{cone} deg", "period": "60 s"}
    tendril = simulate(
        scenario_from_dict(
            {
                "tendril": {
                    "length": length,
                    "sections": n,
                    "limit_angle": "60 deg",
                    "min_free_length": 0,
                    "radius": r_body,
                },
                "free_coiling": {
                    "wire_diameter": "1 mm",
                    "coil_diameter": "5 mm",
                    "enabled": False,
                },
                "circumnutation": circ,
                "coiling": {"law": "touch", "min_turns": 0.25},
                "support": support,
            }
        )
    ).summary
    robot = simulate_robot(
        robot_scenario_from_dict(
            {
                "robot": {
                    "modules": n,
                    "controller": "angle",
                    "control_period": "10 ms",
                    "tail": 0,
                    "grasp_wrap": "90 deg",
                    "module": {
                        "length": length / n,
                        "hinge": length / n,
                        "width": 2 * r_body,
                        "limit_angle": "60 deg",
                        "actuator": {"model": "ideal", "rate": "20 deg/s"},
                        "sensors": {"threshold": "1 um"},
                    },
                },
                "world": {"gravity": "0 m/s^2"},
                "circumnutation": circ,
                "support": support,
            }
        )
    )
    s = robot.summary
    assert tendril["outcome"] == s["outcome"] == "grasped"
    assert s["first_contact"]["module"] == tendril["first_contact"]["section"]
    assert s["contact_order"][-1] == n - 1
    # hinged chords against arcs: a few % (tests/test_robot.py)
    assert s["wrap_angle"] / (2 * math.pi) == pytest.approx(tendril["coils"], rel=0.05)


def test_hinge_friction_and_damping_balance_and_act_as_the_hand_calculation_says() -> None:
    # Coulomb friction 0.005 N m: the hinge stops where the springs' torque falls to it,
    # theta = (a s (k_A - k_M) - tau_c) / (a^2 (k_A + k_M)); damping slows it on the way only
    tau_c = 0.005
    data = _free(modules=1)
    data["robot"]["module"] = {"hinge_friction": f"{tau_c} N*m", "hinge_damping": "0.05 N*m*s/rad"}
    sc = robot_scenario_from_dict(data, units_required=True)
    r = simulate_robot(sc)
    check_balance(sc, r)
    assert np.any(r.torques["damping"][np.isfinite(r.torques["damping"])] != 0.0)
    theta = (ARM * 7e-3 * (K_A - K_M) - tau_c) / (ARM**2 * (K_A + K_M))
    # held hot for 20 s after the transformation ends, many times the damping's time constant
    # c / (a^2 (k_A + k_M)) = 1.3 s: the largest angle is the friction's stop
    assert float(np.max(np.abs(r.angle[:, 0, 0]))) == pytest.approx(theta, rel=1e-6)
    # friction above the 0.0105 N m the springs give at 0 deg: the hinge never moves
    data = _free(modules=2)
    data["robot"]["module"] = {"hinge_friction": "0.011 N*m"}
    s = simulate_robot(robot_scenario_from_dict(data, units_required=True)).summary
    assert s["outcome"] == "underpowered" and "friction" in s["reason"]


def _friction_pole() -> RobotScenario:
    """The pole example's first 12 s with 5 mN m of hinge friction."""
    return robot_scenario_from_dict(
        _pole(robot__module__hinge_friction="0.005 N*m", robot__duration="12 s"),
        units_required=True,
    )


def _unbalanced_times(r: RobotResult) -> np.ndarray:
    """The recorded times whose torque terms do not sum to zero (above 1e-8 N m), s."""
    res = np.abs(r.torque_residual()).reshape(r.time.size, -1)
    rows = np.isfinite(res[:, 0])
    return r.time[rows][np.max(res[rows], axis=1) > 1e-8]


def test_a_chain_that_falls_onto_a_shape_with_hinge_friction_balances_in_every_period() -> None:
    # hinge friction on the 22-module pole: the chain falls onto the frictionless pole at about
    # 7 s, lying on many contacts with most hinges sticking (statically indeterminate); the
    # solve now closes every period (measured 2026-12-22 over the whole run: 0 of the periods
    # at 0.1 / 0.5 / 1 / 2 / 5 / 10 mN m; 8 / 21 / 10 / 3 / 6 / 4 before the balance with the
    # statuses held, all between 7.0 and 10.6 s; docs/robot.md, "Forces"). The first 12 s:
    sc = _friction_pole()
    r = simulate_robot(sc)
    info = r.summary["engine_info"]
    fails = info["contact_solve_failures"]
    # the periods whose recorded torques do not sum to zero are exactly those counted: none
    bad = _unbalanced_times(r)
    assert bad.size == fails == 0
    assert info["first_contact_solve_failure"] is None
    assert not [s for s in r.summary["notes"] if "did not converge" in s]
    assert r.time[-1] > 11.0 and np.any(r.contact_force > 0.0)
    # and every period balances with admissible reactions, recomputed from the record
    check_balance(sc, r)


def test_a_contact_solve_that_does_not_converge_is_reported_where_it_happens(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # the same run without the balance with the statuses held and without giving up on a cycle
    # (the solve as it was before them): a few periods' solves do not close (measured
    # 2026-12-22: 6 in the first 12 s)
    from tendrilsim.robot.engines.statics import _legacy

    monkeypatch.setattr(_legacy.ActiveSetHinge, "_polish", lambda self, *args: None)
    monkeypatch.setattr(_legacy, "CONTACT_REVISITS", 10**9)
    sc = _friction_pole()
    r = simulate_robot(sc)
    info = r.summary["engine_info"]
    fails = info["contact_solve_failures"]
    assert 0 < fails <= 10
    # the periods whose recorded torques do not sum to zero are exactly those counted
    bad = _unbalanced_times(r)
    assert bad.size == fails
    assert bad[0] == pytest.approx(info["first_contact_solve_failure"], abs=1e-9)
    note = [s for s in r.summary["notes"] if "did not converge" in s]
    assert len(note) == 1 and f"{fails} control period" in note[0]
    # every other period balances
    res = np.abs(r.torque_residual()).reshape(r.time.size, -1)
    rows = np.isfinite(res[:, 0])
    good = np.ones(r.time.size, dtype=bool)
    good[rows] = np.max(res[rows], axis=1) <= 1e-8
    assert good.sum() == r.time.size - fails


def test_the_torques_are_saved_and_loaded_with_their_units(tmp_path: Path) -> None:
    import json

    from tendrilsim.robot import load_robot_result
    from tendrilsim.robot.engines import TORQUE_TERMS

    sc = robot_scenario_from_dict(_free(modules=1), units_required=True)
    r = simulate_robot(sc)
    r.save(tmp_path / "one")
    back = load_robot_result(tmp_path / "one")
    assert set(back.torques) == set(TORQUE_TERMS)
    for k in TORQUE_TERMS:
        np.testing.assert_array_equal(back.torques[k], r.torques[k])
    units = json.loads(str(np.load(tmp_path / "one" / "result.npz")["units"]))
    assert units["torque_spring"] == "N*m" and units["contact_force"] == "N"
    np.testing.assert_array_equal(back.memory, r.memory)
    # the balance from the loaded record
    assert check_balance(sc, back) < 1e-8


# -------------------------------------------------------------------------------------------------
# one consistent set of contact forces: a contact loads every hinge before it


def _pressing(engine: str) -> dict[str, Any]:
    """Two paper modules in microgravity; module 1 touches a 20 mm pole along its side, heats
    and presses its upper element on the pole; module 0's pair stays cold."""
    return {
        "robot": {"modules": 2, "control_period": "50 ms", "engine": engine, "duration": "40 s",
                  "controller": {"name": "timer", "on_time": "30 s", "current": "2 A"},
                  "module": {"hinge_damping": "0.02 N*m*s/rad", "sensors": {"span": "body"}}},
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": {"mode": "2d", "cone_angle": "20 deg", "period": "60 s"},
        "support": [{"kind": "cylinder", "center": ["60 mm", "0 mm", "105 mm"],
                     "axis": [0, 1, 0], "radius": "20 mm"}],
    }  # fmt: skip


def test_a_contact_force_loads_every_hinge_before_the_one_it_blocks() -> None:
    """Module 1's hot spring presses its upper element on the pole; the pole's push turns
    module 0's hinge, whose cold pair resists as a linear spring: by hand, ``theta_0 =
    tau_contact,0 / (-2 a^2 k_M)`` with ``k_M = G_M d^4 / (8 D^3 n)`` (the issue's 74 N/m). The
    first statics hinge's per-hinge reactions left module 0 at 0 deg and held module 1 where it
    first touched (1.3e-5 deg, 1.2 N): the two hinges together turn along the pole (hinge 1 to
    15.1 deg, hinge 0 back by 2.1 deg), as MuJoCo does (next test)."""
    sc = robot_scenario_from_dict(_pressing("kinematic"))
    r = simulate_robot(sc)
    check_balance(sc, r)
    m = sc.robot.modules[0]
    a = m.actuator
    nc = a.active_length / a.wire.diameter
    D = a.wire.length / (math.pi * nc)
    G_M = a.wire.material.shear_modulus_martensite
    k_M = G_M * a.wire.diameter**4 / (8 * D**3 * nc)
    assert k_M == pytest.approx(74.2, rel=2e-3)  # the hand value
    assert np.all(r.martensite[-1, 0] == 1.0)  # module 0 cold
    tau0 = float(r.torques["contact"][-1, 0, 0])
    assert abs(tau0) > 5e-4  # the pole's push reaches module 0's hinge
    theta0 = float(r.angle[-1, 0, 0])
    assert theta0 == pytest.approx(tau0 / (2 * m.lever_arm**2 * k_M), rel=1e-6)
    assert r.contact_force[-1, 1] > 0 and r.contact_force[-1, 0] == 0


def test_the_contact_forces_agree_with_mujoco_on_the_same_scene() -> None:
    """The same scene in MuJoCo (damped hinges, settled): its soft contact and the statics'
    rigid one give the same pose and the same push on module 0's hinge within a few percent
    (measured: angles 1.2 % and 0.9 %, hinge 0's contact torque 1.2 %, normal force 6 %)."""
    pytest.importorskip("mujoco")
    out = {}
    for engine in ("kinematic", "mujoco"):
        r = simulate_robot(robot_scenario_from_dict(_pressing(engine)))
        out[engine] = r
    s, mj = out["kinematic"], out["mujoco"]
    assert s.outcome == mj.outcome
    np.testing.assert_allclose(mj.angle[-1, :, 0], s.angle[-1, :, 0], rtol=0.02)
    assert float(mj.torques["contact"][-1, 0, 0]) == pytest.approx(
        float(s.torques["contact"][-1, 0, 0]), rel=0.03
    )
    assert float(mj.contact_force[-1, 1]) == pytest.approx(float(s.contact_force[-1, 1]), rel=0.1)
