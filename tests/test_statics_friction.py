"""The statics with Coulomb friction: its convex program on its own, friction that loads every
hinge, and only stable balances (hand calculations named next to each value)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq

from tendrilsim.robot import robot_scenario_from_dict, simulate_robot
from tendrilsim.robot.engines.statics._problem import (
    ContactProblem,
    mass_rows,
    positive_definite,
    tangent_basis,
)
from tendrilsim.robot.engines.statics._solver import solve
from test_robot_statics import (
    ARM,
    H_UP,
    K_COLD,
    K_M,
    L_UP,
    M_UP,
    _free,
    _on_table,
    _pressing,
    check_balance,
)

G = 9.80665


def _problem(r: list[float], k: float, tau: float = 0.0, **extra: Any) -> ContactProblem:
    """One hinge of stiffness k (N m/rad) under the torque r (N m), optionally one contact."""
    m = len(r)
    c = len(extra.get("gap", []))
    arrays = {
        "force": np.array(r), "stiffness": k * np.eye(m), "lower": np.full(m, -1.0),
        "upper": np.full(m, 1.0), "turned": np.zeros(m), "hinge_friction": np.full(m, tau),
        "gap": np.zeros(c), "normal_rows": np.zeros((c, m)),
        "tangent_rows": np.zeros((c, 2, m)), "slip": np.zeros((c, 2)), "mu": np.zeros(c),
        "free_gap": np.zeros(0), "free_rows": np.zeros((0, m)), "table_bound": np.zeros(0),
        "table_rows": np.zeros((0, 3, m)), "table_slip": np.zeros((0, 3)),
    }  # fmt: skip
    arrays.update({key: np.asarray(v, dtype=np.float64) for key, v in extra.items()})
    return ContactProblem(**arrays)


def test_the_program_slides_a_hinge_past_its_friction_and_sticks_it_below() -> None:
    # by hand: a hinge of rate k under r slides to (r - tau) / k where r > tau, else stays
    s = solve(_problem([0.01], 0.02, tau=0.004))
    assert s.status == "Solved"
    assert s.step[0] == pytest.approx((0.01 - 0.004) / 0.02, rel=1e-9)
    assert s.friction[0] == pytest.approx(-0.004, rel=1e-9)
    s = solve(_problem([0.003], 0.02, tau=0.004))
    assert abs(s.step[0]) < 1e-12
    assert s.friction[0] == pytest.approx(-0.003, rel=1e-9)
    # the stop (a bound) takes what the spring cannot: 0.01 - 0.02 x 0.2 = 0.006 N m
    s = solve(_problem([0.01], 0.02, upper=[0.2]))
    assert s.step[0] == pytest.approx(0.2, rel=1e-9)
    assert s.bound_torque[0] == pytest.approx(-0.006, rel=1e-9)


@pytest.mark.parametrize("mu", [0.2, 0.5, 1.0])
def test_a_contact_holds_within_its_cone_and_slides_on_its_bound(mu: float) -> None:
    # one hinge pushing into a contact: its gap opens at 0.01 m/rad, its point slides at
    # 0.02 m/rad; Anitescu's cone 0.01 d >= mu |0.02 d| holds it (d = 0) with forces in the cone
    s = solve(
        _problem([-0.01], 0.02, gap=[0.0], normal_rows=[[0.01]], tangent_rows=[[[0.02], [0.0]]],
                 mu=[mu])
    )  # fmt: skip
    assert s.status == "Solved" and s.cone <= 1e-12
    # the balance r + 0.01 lambda + 0.02 f = 0 by hand, |f| <= mu lambda
    assert -0.01 + 0.01 * s.normal_force[0] + 0.02 * s.friction_force[0, 0] == pytest.approx(
        0.0, abs=1e-12
    )
    assert np.linalg.norm(s.friction_force[0]) <= mu * s.normal_force[0] + 1e-12
    # the turn that closes the contact into the shape is refused by every cone (0.01 d < 0)
    assert abs(s.step[0]) < 1e-9


def test_the_table_friction_cone_of_one_mass_by_hand() -> None:
    # a mass on a lever of 24 mm turned by the hinge: slides past mu N 0.024 N m
    bound = 0.05 * M_UP * G
    rows = np.array([[[0.024], [0.0], [0.0]]])  # the mass moves along x at 0.024 m/rad
    s = solve(_problem([0.01], 0.02, table_bound=[bound], table_rows=rows, table_slip=[[0, 0, 0]]))
    assert s.step[0] == pytest.approx((0.01 - bound * 0.024) / 0.02, rel=1e-8)
    assert np.linalg.norm(s.table_force[0]) == pytest.approx(bound, rel=1e-8)


def test_the_problem_helpers() -> None:
    rng = np.random.default_rng(7)
    n = rng.normal(size=(5, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    tb = tangent_basis(n)
    frame = np.concatenate([tb, n[:, None, :]], axis=1)  # (t1, t2, n) orthonormal, right-handed
    np.testing.assert_allclose(frame @ np.transpose(frame, (0, 2, 1)), np.eye(3)[None].repeat(5, 0),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(np.linalg.det(frame), 1.0, atol=1e-12)
    # a point 0.1 m along x from a hinge about y at the origin moves along -z at 0.1 m/rad
    rows = mass_rows(np.array([[0.1, 0.0, 0.0]]), np.array([1]), np.array([[[0.0, 1.0, 0.0]]]),
                     np.zeros((1, 3)))  # fmt: skip
    np.testing.assert_allclose(rows[0, :, 0], [0.0, 0.0, -0.1], atol=1e-15)
    # a stiffness that gravity makes indefinite is raised to the floor, the rest kept
    K = np.array([[2.0, 0.0], [0.0, -1.0]])
    np.testing.assert_allclose(positive_definite(K, 1e-3), [[2.0, 0.0], [0.0, 1e-3]])


def test_table_friction_on_the_moving_masses_turns_the_next_hinge() -> None:
    # two modules flat on a table (mu 0.05), module 0 hot. By hand: while hinge 0 slides and
    # hinge 1 has settled, module 1's upper element (M_UP at 24 mm beyond hinge 1, 102 mm beyond
    # hinge 0) moves at right angles to r - p0, its friction mu M_UP g against that motion; the
    # cold pair of hinge 1 holds its torque about hinge 1:
    #   K_COLD t = mu M_UP g 0.024 (0.078 cos t + 0.024) / |r - p0|(t),
    #   |r - p0| = sqrt(0.078^2 + 0.024^2 + 2 0.078 0.024 cos t)
    mu = 0.05

    def balance(t: float) -> float:
        reach = math.sqrt(0.078**2 + 0.024**2 + 2 * 0.078 * 0.024 * math.cos(t))
        return K_COLD * t - mu * M_UP * G * 0.024 * (0.078 * math.cos(t) + 0.024) / reach

    hand = math.degrees(brentq(balance, 0.0, 0.3))
    assert hand == pytest.approx(1.55, abs=0.01)  # the "about +1.5 deg"
    data = _on_table(mu, modules=2)
    data["robot"]["hinge"] = "statics-friction"
    sc = robot_scenario_from_dict(data, units_required=True)
    r = simulate_robot(sc)
    check_balance(sc, r)
    th1 = np.degrees(r.angle[:, 1, 0])
    assert float(np.max(np.abs(th1))) == pytest.approx(hand, abs=1e-3)
    # the table's friction torque on hinge 1 is what its cold pair holds there, K_COLD t
    table = float(np.nanmax(np.abs(r.torques["table"][:, 1, 0])))
    assert table == pytest.approx(K_COLD * math.radians(hand), rel=1e-4)


def _upright(modules: int, payload: str, lean_deg: float) -> tuple[Any, Any]:
    """The module(s) with gravity along the base's axis at the first contact, leaned by
    ``lean_deg`` in the bending plane (found from a microgravity run's base pose)."""
    data = _free(modules=modules, payload=payload, hinge="statics-friction")
    probe = simulate_robot(robot_scenario_from_dict(data, units_required=True))
    k = int(np.searchsorted(probe.time, probe.summary["search_end"]))
    base = probe.base_transform[k]
    e = math.radians(lean_deg)
    g = -G * (math.cos(e) * base[:3, 2] + math.sin(e) * base[:3, 0])
    data["world"] = {"gravity": [f"{float(v)!r} m/s^2" for v in g]}
    sc = robot_scenario_from_dict(data, units_required=True)
    return sc, simulate_robot(sc)


def test_an_inverted_pendulum_below_its_buckling_load_stands_and_above_it_falls() -> None:
    # by hand (the cold pair's stiffness against gravity's): one upright module with m at its
    # tip buckles where g (M_UP H_UP + m L_UP) > 2 a^2 k_M = K_COLD
    assert K_COLD == pytest.approx(2 * ARM**2 * K_M)
    critical = (K_COLD / G - M_UP * H_UP) / L_UP  # 0.0208 kg
    assert critical == pytest.approx(0.0208, rel=0.01)
    for lean in (0.0, 0.001):
        # 10 g < critical: it stands (upright) or sags to K t = M g sin(lean + t) (leaning)
        sc, r = _upright(1, "0.01 kg", lean)
        k = int(np.searchsorted(r.time, r.summary["search_end"]))
        moment = M_UP * H_UP + 0.01 * L_UP
        e = math.radians(lean)
        hand = 0.0
        if e:
            hand = brentq(lambda x, mo=moment, e=e: K_COLD * x - mo * G * math.sin(e + x), 0, 0.3)
        assert abs(float(r.angle[k, 0, 0])) == pytest.approx(hand, abs=1e-9)
        check_balance(sc, r)
        assert r.summary["engine_info"]["unstable_balances"] == 0
        # 50 g > critical: the upright balance is unstable; it falls to its stop
        sc, r = _upright(1, "0.05 kg", lean)
        s = r.summary
        assert s["outcome"] == "underpowered", s["reason"]
        assert "module 0's hinge" in s["reason"] and "payload" in s["reason"]
        assert bool(lean) or s["engine_info"]["unstable_balances"] >= 1


def test_two_upright_cold_modules_fall_over() -> None:
    # by hand: the upright chain's stiffness [[K - A, -B], [-B, K - B]] with
    # A = g (M_UP 0.024 + M_B 0.063 + M_UP 0.102), B = g M_UP 0.024 (the distal first moments)
    m_b = 0.08 * 30 / 78
    A = G * (M_UP * 0.024 + m_b * 0.063 + M_UP * 0.102)
    B = G * M_UP * 0.024
    assert A == pytest.approx(0.0798, abs=1e-4)  # docs/robot.md's 0.0798
    w = np.linalg.eigvalsh(np.array([[K_COLD - A, -B], [-B, K_COLD - B]]))
    assert w[0] < 0.0  # unstable
    for lean in (0.0, 0.001):
        _, r = _upright(2, "0 kg", lean)
        assert r.summary["outcome"] == "underpowered", r.summary["reason"]


def _pressing_with(mu: float) -> dict[str, Any]:
    data = _pressing("kinematic")
    data["robot"]["control_period"] = "200 ms"  # quasi-static: the balance does not depend on it
    data["robot"]["hinge"] = "statics-friction"
    data["robot"]["module"]["friction"] = mu
    data["support"][0]["friction"] = mu
    return data


def test_without_friction_the_convex_statics_is_the_frictionless_statics() -> None:
    # the same scene, mu = 0 on both bodies (Drake's rule gives 0): the active-set statics'
    # balance (hinge 1 pressing on the pole, hinge 0 turned back by the push), to 1e-7 rad
    data = _pressing("kinematic")
    data["robot"]["control_period"] = "200 ms"
    ref = simulate_robot(robot_scenario_from_dict(data))
    sc = robot_scenario_from_dict(_pressing_with(0.0))
    r = simulate_robot(sc)
    check_balance(sc, r)
    assert r.summary["engine_info"]["contact_solve_failures"] == 0
    np.testing.assert_allclose(r.angle[-1], ref.angle[-1], rtol=0, atol=1e-7)
    np.testing.assert_allclose(r.contact_force[-1], ref.contact_force[-1], rtol=1e-5, atol=1e-9)


def test_a_sliding_frictional_contact_that_does_not_converge_is_counted_not_taken() -> None:
    # mu = 0.5 on both bodies: module 1's upper element slides along the pole as its spring
    # heats. The steps of a period (Anitescu's cone linearised at each iterate makes the sliding
    # contact stand off by mu |slip|, and it closes again) do not reach a balance within their
    # 200 programs in most periods after the contact (measured: 117 of 216 at 200 ms). Each
    # such period is counted and named in the notes, its recorded torques do not sum to zero,
    # and every other period balances with its friction inside its cone.
    sc = robot_scenario_from_dict(_pressing_with(0.5))
    r = simulate_robot(sc)
    info = r.summary["engine_info"]
    fails = info["contact_solve_failures"]
    assert fails > 0
    assert any("did not converge" in note for note in r.summary["notes"])
    res = np.abs(r.torque_residual()).reshape(r.time.size, -1)
    rows = np.isfinite(res[:, 0])
    bad = np.max(res[rows], axis=1) > 1e-8
    assert int(bad.sum()) <= fails
    assert info["worst_balance_residual"] < 1e-10 and info["worst_cone_residual"] <= 1e-12
    assert np.all(r.contact_friction[rows] <= 0.5 * r.contact_force[rows] + 1e-12)
