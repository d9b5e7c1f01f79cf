"""A tendril with a body: case 1's thickness, D_max from the natural radius, the free coil's wire,
the coiling that stops short of its own stem where the ideal robot stops, and the check's
invariance under a rotated or mirrored scene."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim.behaviour.simulator import simulate
from tendrilsim.errors import InputError
from tendrilsim.geometry import chain_self_distance
from tendrilsim.scenario import scenario_from_dict

ROOT = Path(__file__).resolve().parents[1]
CASE1 = tomllib.loads((ROOT / "examples" / "paper_case1.toml").read_text())


def _case1(**changes: Any) -> dict[str, Any]:
    d = copy.deepcopy(CASE1)
    for key, value in changes.items():
        table, field = key.split("__")
        if value is None:
            d[table].pop(field, None)
        else:
            d[table][field] = value
    return d


# -------------------------------------------------------------------------------------------------
# one tendril, one thickness; D_max from the natural radius


def test_case1_has_the_free_coils_wire_as_its_body() -> None:
    sc = scenario_from_dict(_case1())
    # Table 2: d_t = 1.5 mm, the wire of the free coil, which is the tendril itself
    assert sc.tendril.radius == pytest.approx(0.75e-3, rel=1e-12)
    assert sc.free_coiling.wire_diameter == pytest.approx(1.5e-3, rel=1e-12)
    # Table 2: D_max = 17.5 mm = 2 x 3.5 x 2.5 mm, the free coil's (D = 5 mm) natural radius
    assert sc.tendril.max_support_diameter == pytest.approx(17.5e-3, rel=1e-12)


@pytest.mark.parametrize(
    ("coiling", "dmax"),
    [
        ({}, 2 * 3.5 * 2.5e-3),  # the free coil's radius, D / 2
        ({"rest_curvature": "600 1/m"}, 2 * 3.5 / 600.0),  # 1 / kappa0
        ({"trained_diameter": "4 mm"}, 2 * 3.5 * 2e-3),  # kappa0 = 2 / D
    ],
)
def test_auto_dmax_follows_the_natural_radius_not_the_thickness(
    coiling: dict[str, str], dmax: float
) -> None:
    for radius in ("0 mm", "0.75 mm", "0.2 mm"):
        d = _case1(tendril__radius=radius, free_coiling__wire_diameter="1.5 mm")
        d["coiling"].update(coiling)
        assert scenario_from_dict(d).tendril.max_support_diameter == pytest.approx(dmax, rel=1e-12)
    d = _case1(tendril__slip_ratio=3.0)
    assert scenario_from_dict(d).tendril.max_support_diameter == pytest.approx(15e-3, rel=1e-12)


def test_the_wire_needs_a_diameter_where_the_tendril_has_none() -> None:
    with pytest.raises(InputError, match=r"free_coiling\.wire_diameter"):
        scenario_from_dict(_case1(tendril__radius="0 mm", free_coiling__wire_diameter=None))


# -------------------------------------------------------------------------------------------------
# case 1's coil with a body, and its convergence


def test_case1_turns_are_the_touching_helix_bound_and_converge() -> None:
    turns = {}
    for n in (100, 400):
        s = simulate(scenario_from_dict(_case1(tendril__sections=n))).summary
        assert s["outcome"] == "grasped"
        turns[n] = s["coils"]
        # the paper's "four coils": the wrapped length over the support's circumference
        assert s["wrapped_circumferences"] == pytest.approx(4.06, abs=0.01)
        # a helix whose turns touch makes at most L_w / sqrt((pi (D + d))^2 + d^2) turns
        # (D = 2 mm, d = 1.5 mm): the tight coil starts at the 35 deg arrival and closes up to it
        bound = s["wrapped_length"] / math.hypot(math.pi * 3.5e-3, 1.5e-3)
        assert 0.98 * bound <= s["coils"] <= bound
        assert s["self_distance"] >= 1.5e-3 * (1 - 1e-6)
    # measured: 2.2715 (n = 100), 2.2729 (400), 2.2731 (3,200)
    assert turns[100] == pytest.approx(turns[400], rel=1e-3)


# -------------------------------------------------------------------------------------------------
# the stall scene of docs/robot.md: the tendril stops where the ideal robot stops

STALL = (60, 0.06, 3.0, (10.0, 30.0), 20.0)  # modules, length (m), pole radius (mm), centre, cone


def _stall(n: int, length: float, radius: float, center: tuple[float, float], cone: float) -> Any:
    support = [{"kind": "cylinder", "center": [f"{center[0]} mm", "0 mm", f"{center[1]} mm"],
                "axis": [0, 1, 0], "radius": f"{radius} mm"}]  # fmt: skip
    circ = {"mode": "2d", "cone_angle": f"{cone} deg", "period": "60 s"}
    tendril = {
        "tendril": {"length": length, "sections": n, "limit_angle": "60 deg",
                    "min_free_length": 0, "radius": 0.25e-3},
        "free_coiling": {"coil_diameter": "5 mm", "enabled": False},
        "circumnutation": circ,
        "coiling": {"law": "touch", "min_turns": 0.25},
        "support": support,
    }  # fmt: skip
    robot = {
        "robot": {
            "modules": n, "controller": "angle", "control_period": "10 ms", "tail": 0,
            "grasp_wrap": "90 deg",
            "module": {"length": length / n, "hinge": length / n, "width": 0.5e-3,
                       "limit_angle": "60 deg", "actuator": {"model": "ideal", "rate": "20 deg/s"},
                       "sensors": {"threshold": "1 um"}},
        },
        "world": {"gravity": "0 m/s^2"},
        "circumnutation": circ,
        "support": support,
    }  # fmt: skip
    return tendril, robot


def _wrap_to_front(res: Any, center: np.ndarray, axis: np.ndarray) -> float:
    """Turns about the axis from the first contact to the end of the furthest bent section (the
    robot's measure: to the hinge point of the furthest module that moved)."""
    from tendrilsim.robot._result import _wrap_angle

    s = res.summary
    frames = res.frames_at(s["duration"])
    front = int(np.nonzero(np.asarray(s["final"]["curvature"]))[0].max())
    fc = s["first_contact"]
    pts = [np.asarray(fc["point"])] + [
        frames[j + 1, :3, 3] for j in range(fc["section"], front + 1)
    ]
    return _wrap_angle(np.asarray(pts), center, axis) / (2 * math.pi)


def test_the_tendril_stops_where_the_ideal_robot_stops_on_the_stall_scene() -> None:
    from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

    n, length, _, center, _ = STALL
    tendril_data, robot_data = _stall(*STALL)
    res = simulate(scenario_from_dict(tendril_data))
    s = res.summary
    # its straight rest, turned by the front after about half a turn, meets its own stem
    assert s["outcome"] == "self_contact"
    assert "met its own stem" in s["outcome_meaning"]
    nodes = res.frames_at(s["duration"])[:, :3, 3]
    d, _, _ = chain_self_distance(nodes, 2 * length / n + math.pi * 0.25e-3, 2e-3)
    assert d >= 0.5e-3 - 1e-9  # stopped short of passing through
    robot = simulate_robot(robot_scenario_from_dict(robot_data)).summary
    assert "held by the chain itself" in robot["reason"]
    c = np.array([center[0] * 1e-3, 0.0, center[1] * 1e-3])
    mine = _wrap_to_front(res, c, np.array([0.0, 1.0, 0.0]))
    # measured: 0.5576 turns against the robot's 0.5608 (before, the tendril went on to 1.38)
    assert mine == pytest.approx(robot["wrap_angle"] / (2 * math.pi), rel=0.02)


# -------------------------------------------------------------------------------------------------
# invariance of the body check: the same scene turned about the stem's axis, and mirrored


def _rz(beta: float) -> np.ndarray:
    c, s = math.cos(beta), math.sin(beta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _scene(M: np.ndarray, azimuth: float, direction: str) -> Any:
    d = _case1(tendril__radius="0.3 mm")
    d["coiling"]["law"] = "touch"
    d["circumnutation"]["start_azimuth"] = f"{math.degrees(azimuth)!r} deg"
    d["circumnutation"]["direction"] = direction
    c = M @ np.array([10.0, 10.0, 0.0])
    a = M @ np.array([0.0, 0.0, 1.0])
    d["support"][0]["center"] = [f"{float(v)!r} mm" for v in c]
    d["support"][0]["axis"] = [float(v) for v in a]
    return simulate(scenario_from_dict(d))


def test_the_body_check_is_invariant_under_rotation_and_mirroring() -> None:
    ref = _scene(np.eye(3), 0.0, "ccw")
    s0 = ref.summary
    assert s0["outcome"] == "self_contact" and "stopped bending" in s0["outcome_meaning"]
    front = int(np.nonzero(np.asarray(s0["final"]["curvature"]))[0].max())
    beta = 1.1
    mirror = np.diag([1.0, -1.0, 1.0])
    for M, az, direction in ((_rz(beta), beta, "ccw"), (mirror, 0.0, "cw")):
        other = _scene(M, az, direction)
        s1 = other.summary
        assert s1["outcome"] == s0["outcome"]
        assert int(np.nonzero(np.asarray(s1["final"]["curvature"]))[0].max()) == front
        assert s1["coils"] == pytest.approx(s0["coils"], rel=1e-6)
        assert s1["duration"] == pytest.approx(s0["duration"], rel=1e-6)
        # the final chain is the reference's, moved by M
        p0 = ref.frames_at(s0["duration"])[:, :3, 3]
        p1 = other.frames_at(s1["duration"])[:, :3, 3]
        np.testing.assert_allclose(p1, p0 @ M.T, atol=1e-8)


def test_the_body_checks_segment_distance_is_the_geometry_floors() -> None:
    from tendrilsim.behaviour._body import _seg_seg
    from tendrilsim.geometry import segment_segment_distance

    rng = np.random.default_rng(27)
    for _ in range(300):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        if rng.random() < 0.2:
            q1 = q0 + (p1 - p0) * rng.normal()  # parallel
        if rng.random() < 0.1:
            p1 = p0.copy()  # a point
        assert _seg_seg(p0, p1, q0, q1) == pytest.approx(
            segment_segment_distance(p0, p1, q0, q1), rel=1e-12, abs=1e-14
        )
