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
    """Ten 10 mm modules in microgravity around a 30 mm pole (optionally a table through the
    chain): the file that crashed the engine (a switch pressed by the table had no shape)."""
    world: dict[str, Any] = {"gravity": "0 m/s^2"}
    if table:
        world["table"] = {"normal": [0, 1, 0], "point": ["0 mm", "0 mm", "0 mm"],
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
