"""Sweeps of robot scenarios: field paths of the robot file, a small sweep end to end, its maps.

The reference for every row is a single :func:`tendrilsim.robot.simulate_robot` call on the
scenario built by hand from the base file's TOML (the same check as ``test_sweep_engine.py``
makes for tendril sweeps). The base uses ideal actuators so that the four runs take about a
second each.
"""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest

from tendrilsim.errors import InputError
from tendrilsim.sweep import load_sweep, sweep_from_dict
from tendrilsim.sweep._design import Design
from tendrilsim.sweep._robot import ROBOT_COLUMNS, robot_result_row

ROOT = Path(__file__).resolve().parents[1]
POLE = ROOT / "examples" / "robot_pole.toml"

BASE = """
name = "ideal modules on a pole"
[robot]
modules = 12
control_period = "100 ms"
duration = "120 s"
grasp_wrap = "180 deg"
[robot.controller]
name = "timer"
on_time = "10 s"
current = "2 A"
[robot.module.actuator]
model = "ideal"
[circumnutation]
mode = "2d"
cone_angle = "20 deg"
period = "60 s"
[[support]]
kind = "cylinder"
center = ["470 mm", "0 mm", "200 mm"]
axis = [0, 1, 0]
radius = "400 mm"
"""

SWEEP = """
scenario = "base.toml"
name = "ideal robot: modules x pole radius"
[[axis]]
field = "robot.modules"
values = [12, 22]
[[axis]]
name = "radius"
values = ["300 mm", "400 mm"]
[derived]
"support.0.radius" = "radius"
"support.0.center.0" = "radius + 70 mm"
"""


def _sweep(axes: str, base: Path = POLE) -> Any:
    data = tomllib.loads(f'scenario = "{base.as_posix()}"\n' + axes)
    return sweep_from_dict(data, "test.toml", base.parent)


def test_example_robot_sweep_is_valid() -> None:
    sw = load_sweep(ROOT / "examples" / "sweep_robot_pole.toml")
    assert sw.kind == "robot" and len(sw) == 20 and sw.shape == (5, 4)
    row = Design(sw).row(7)  # radius index 1 (250 mm), lever arm index 3 (30 mm)
    assert row.columns == {"radius": pytest.approx(0.25), "robot.module.lever_arm": 0.03}
    fields = dict(row.overrides)
    assert fields[("robot", "module", "lever_arm")] == "30 mm"
    assert float(fields[("support", 0, "center", 0)].split()[0]) == pytest.approx(0.32)


@pytest.mark.parametrize(
    ("path", "values", "kind"),
    [
        ("robot.modules", "[4, 8]", "integer"),
        ("robot.module.lever_arm", '["10 mm", "20 mm"]', "numeric"),
        ("robot.module.actuator.current", '["1.5 A", "2.5 A"]', "numeric"),
        ("robot.controller.on_time", '["5 s", "10 s"]', "numeric"),
        ("robot.module.sensors.span", '["basal", "body"]', "categorical"),
        ("support.0.radius", '["300 mm", "400 mm"]', "numeric"),
        ("circumnutation.cone_angle", '["10 deg", "20 deg"]', "numeric"),
        # not written in robot_pole.toml: the defaults of the robot file
        ("robot.tail", '["5 s", "20 s"]', "numeric"),
        ("robot.module.actuator.rate", '["10 deg/s", "20 deg/s"]', "numeric"),
        # not in the tree at all: the robot validator knows it (explicit spring geometry)
        ("robot.module.actuator.outer_diameter", '["5 mm", "6 mm"]', "numeric"),
    ],
)
def test_robot_field_paths(path: str, values: str, kind: str) -> None:
    sw = _sweep(f'[[axis]]\nfield = "{path}"\nvalues = {values}\n')
    (axis,) = sw.axes
    assert axis.kind == kind and axis.field is not None
    for k in range(len(sw)):
        from tendrilsim.sweep._robot import robot_validate
        from tendrilsim.sweep._spec import set_path

        raw = sw.prepared
        for p, v in Design(sw).row(k).overrides:
            assert p is not None
            raw = set_path(raw, p, v)
        robot_validate(raw, "row")  # every row is a valid robot scenario


def test_vector_field_set_whole() -> None:
    """A vector field with one list per value: the column holds the vectors as written."""
    sw = _sweep(
        '[[axis]]\nfield = "support.0.center"\n'
        'values = [["470 mm", "0 mm", "200 mm"], ["520 mm", "0 mm", "250 mm"]]\n'
    )
    (axis,) = sw.axes
    assert axis.kind == "categorical"
    assert axis.si == ("[470 mm, 0 mm, 200 mm]", "[520 mm, 0 mm, 250 mm]")
    from tendrilsim.sweep._robot import robot_validate
    from tendrilsim.sweep._spec import set_path

    ((path, value),) = Design(sw).row(1).overrides
    sc = robot_validate(set_path(sw.prepared, path, value), "row")
    assert tuple(sc.support[0].center) == pytest.approx((0.52, 0.0, 0.25))
    with pytest.raises(InputError, match="center"):  # a vector of 2 is refused up front
        _sweep('[[axis]]\nfield = "support.0.center"\nvalues = [["1 mm", "2 mm"]]\n')


def test_wire_diameter_axis_with_its_coil() -> None:
    """A wire diameter makes the spring explicit: the robot file then needs the outer diameter
    too (docs/robot.md), here derived so that the paper's mean coil diameter (5.25 mm) stays."""
    sw = _sweep(
        '[[axis]]\nfield = "robot.module.actuator.wire_diameter"\nname = "d"\n'
        'values = ["500 um", "750 um"]\n'
        '[derived]\n"robot.module.actuator.outer_diameter" = "d + 5.25 mm"\n'
    )
    from tendrilsim.sweep._robot import robot_validate
    from tendrilsim.sweep._spec import set_path

    for k, d in enumerate((0.5e-3, 0.75e-3)):
        raw = sw.prepared
        for p, v in Design(sw).row(k).overrides:
            raw = set_path(raw, p, v)
        a = robot_validate(raw, "row").robot.modules[0].actuator
        assert a.wire.diameter == pytest.approx(d)
        # close-wound: active length / d coils of mean diameter 5.25 mm (robot/_scenario.py)
        assert a.wire.length == pytest.approx(29e-3 / d * math.pi * 5.25e-3)
    # without it, the sweep is valid but every row is not: its error names the field
    alone = _sweep('[[axis]]\nfield = "robot.module.actuator.wire_diameter"\nvalues = ["500 um"]\n')
    from tendrilsim.sweep._run import run_one

    row = run_one(alone.prepared, 0, Design(alone).row(0).overrides)
    assert row["outcome"] is None and "outer_diameter: required" in row["error"]


def test_robot_sweep_errors_name_the_field() -> None:
    with pytest.raises(InputError, match="lever_arm"):  # the validator lists what exists there
        _sweep('[[axis]]\nfield = "robot.module.lever_armm"\nvalues = ["10 mm"]\n')
    with pytest.raises(InputError, match=r"robot\.module\.lever_arm.*2 s"):
        _sweep('[[axis]]\nfield = "robot.module.lever_arm"\nvalues = ["2 s", "3 s"]\n')
    with pytest.raises(InputError, match="whole number"):
        _sweep('[[axis]]\nfield = "robot.modules"\nvalues = [2.5]\n')
    with pytest.raises(InputError, match="unknown field"):
        _sweep('[[axis]]\nfield = "world2.gravity"\nvalues = ["1 m/s^2"]\n')


def test_every_robot_outcome_has_a_map_colour() -> None:
    from tendrilsim.robot import OUTCOMES
    from tendrilsim.viz._sweep_maps import OUTCOME_COLOURS

    assert set(OUTCOMES) <= set(OUTCOME_COLOURS)
    assert len(set(OUTCOME_COLOURS.values())) == len(OUTCOME_COLOURS)


def test_result_row_reads_the_summary() -> None:
    summary = {
        "outcome": "grasped",
        "wrap_angle": 3.0,
        "first_contact": {"module": 4, "arclength": 0.3},
        "totals": {"energy": 12.5, "time_to_grasp": 40.0, "largest_torque_demanded": 0.08},
        "per_module": [
            {"peak_temperature": 330.0, "torque_margin": [0.004], "peak_spring_stress": 9e7},
            {"peak_temperature": None, "torque_margin": [-0.002], "peak_spring_stress": 1.2e8},
        ],
        "events": [{"time": 3.0, "kind": "touch", "module": 2}],
        "duration": 50.0,
    }
    row = robot_result_row(summary)
    assert row["outcome"] == "grasped" and row["energy"] == 12.5 and row["wrap_angle"] == 3.0
    assert row["first_contact_module"] == 4.0 and row["max_torque"] == 0.08
    # the extremes over the modules: the hottest, the smallest margin, the largest stress
    assert row["peak_temperature"] == 330.0 and row["torque_margin"] == -0.002
    assert row["peak_spring_stress"] == 1.2e8
    assert math.isnan(row["payload_capacity"]) and math.isnan(row["time_to_grasp_from_contact"])
    assert math.isnan(row["underpowered_module"])
    assert set(row) == {*ROBOT_COLUMNS, "error"}
    # without totals: the modules' own, per hinge (3d modules have two)
    per = {
        "outcome": "underpowered",
        "per_module": [{"torque_margin": [0.004, -0.001]}, {}],
        "events": [{"time": 9.0, "kind": "underpowered", "module": 1}],
    }
    assert robot_result_row(per)["torque_margin"] == -0.001
    assert robot_result_row(per)["underpowered_module"] == 1.0


def _by_hand(modules: int, radius_mm: float) -> dict[str, Any]:
    """One scenario of SWEEP built by hand and run with simulate_robot."""
    from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

    d = copy.deepcopy(tomllib.loads(BASE))
    d["robot"]["modules"] = modules
    d["support"][0]["radius"] = f"{radius_mm} mm"
    d["support"][0]["center"][0] = f"{radius_mm + 70.0} mm"
    return simulate_robot(robot_scenario_from_dict(d)).summary


def test_small_robot_sweep_end_to_end(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    import json

    import tendrilsim
    from tendrilsim.cli import main

    (tmp_path / "base.toml").write_text(BASE, encoding="utf-8")
    (tmp_path / "sweep.toml").write_text(SWEEP, encoding="utf-8")
    out = tmp_path / "out"
    df = tendrilsim.sweep(tmp_path / "sweep.toml", out, workers=1)
    assert list(df["scenario"]) == [0, 1, 2, 3] and df["error"].isna().all()
    for _, r in df.iterrows():
        want = _by_hand(int(r["robot.modules"]), round(r["radius"] * 1e3, 6))
        assert r["outcome"] == want["outcome"]
        assert r["wrap_angle"] == pytest.approx(want["wrap_angle"], rel=1e-12)
        assert r["energy"] == want["totals"]["energy"]
        grasp = want["totals"]["time_to_grasp"]
        assert (math.isnan(r["time_to_grasp"]) and grasp is None) or r["time_to_grasp"] == grasp
        assert r["first_contact_module"] == want["first_contact"]["module"]
    # the map shows different outcomes (hand check: 12 modules of 78 mm wrap less than half of
    # a 400 mm pole; 22 modules close the wrap: robot_pole.toml's grasp)
    assert df["outcome"].nunique() >= 2
    assert "grasped" in set(df["outcome"])
    manifest = json.loads((out / "_sweep.json").read_text())
    assert manifest["kind"] == "robot"
    assert manifest["columns"]["wrap_angle"] == "rad" and manifest["columns"]["energy"] == "J"
    assert main(["render", str(out), "--quiet"]) == 0
    figs = sorted(p.name for p in (out / "_figures").iterdir())
    want = ["map_energy.png", "map_outcome.png", "map_time_to_grasp.png", "map_wrap_angle.png"]
    if df["torque_margin"].notna().any():  # the torque-balance hinge reports its margins
        want.append("map_torque_margin.png")
    assert figs == sorted(want)
    assert main(["render", str(out), "--quiet", "--maps", "coils"]) == 2  # a tendril map


def _row_scenario(sw: Any, k: int) -> Any:
    from tendrilsim.sweep._robot import robot_validate
    from tendrilsim.sweep._spec import set_path

    raw = sw.prepared
    for p, v in Design(sw).row(k).overrides:
        assert p is not None
        raw = set_path(raw, p, v)
    return robot_validate(raw, f"row {k}")


def test_world_gravity_axes() -> None:
    """[world] gravity swept three ways; the reference is the vector each form means (docs of
    tendrilsim.scenario.World: one quantity is the magnitude along -z)."""
    g = 9.80665  # standard gravity, m/s^2
    magnitude = _sweep('[[axis]]\nfield = "world.gravity"\nvalues = ["9.80665 m/s^2", "0 m/s^2"]\n')
    (axis,) = magnitude.axes
    assert axis.kind == "numeric" and axis.dimension == "acceleration" and axis.si == (g, 0.0)
    assert _row_scenario(magnitude, 0).world.gravity == pytest.approx((0.0, 0.0, -g))
    assert _row_scenario(magnitude, 1).world.gravity == (0.0, 0.0, 0.0)  # microgravity
    vectors = _sweep(
        '[[axis]]\nfield = "world.gravity"\n'
        'values = [["0 m/s^2", "0 m/s^2", "-9.81 m/s^2"], ["1.62 m/s^2", "0 m/s^2", "0 m/s^2"]]\n'
    )
    assert _row_scenario(vectors, 1).world.gravity == pytest.approx((1.62, 0.0, 0.0))
    tilted = _sweep(
        '[[axis]]\nname = "tilt"\nvalues = ["0 deg", "30 deg", "90 deg"]\n'
        '[derived]\n"world.gravity.0" = "9.80665 m/s^2 * sin(tilt)"\n'
        '"world.gravity.2" = "-9.80665 m/s^2 * cos(tilt)"\n'
    )
    for k, deg in enumerate((0.0, 30.0, 90.0)):
        a = math.radians(deg)  # gravity tilted by a about y, in the x-z plane of the chain
        want = (g * math.sin(a), 0.0, -g * math.cos(a))
        assert _row_scenario(tilted, k).world.gravity == pytest.approx(want, abs=1e-12)
    with pytest.raises(InputError, match="gravity"):  # units are checked before anything runs
        _sweep('[[axis]]\nfield = "world.gravity"\nvalues = ["9.81 m", "0 m"]\n')


def test_underpowered_row_has_its_numbers() -> None:
    """The paper's chain under 1 g on the 150 mm pole (the torque-balance hinge): issue 18's
    hand calculation says a hinge cannot lift what lies above it, so the row is underpowered,
    with the module and the missing torque its summary's reason states."""
    import re

    from tendrilsim.robot import robot_scenario_from_dict, simulate_robot
    from tendrilsim.sweep._run import run_one

    sw = _sweep(
        '[[axis]]\nname = "radius"\nvalues = ["150 mm"]\n'
        '[derived]\n"support.0.radius" = "radius"\n"support.0.center.0" = "radius + 70 mm"\n'
    )
    row = run_one(sw.prepared, 0, Design(sw).row(0).overrides)
    assert row["outcome"] == "underpowered", row
    d = copy.deepcopy(tomllib.loads(POLE.read_text()))
    d["support"][0]["radius"], d["support"][0]["center"][0] = "150 mm", "220 mm"
    reason = simulate_robot(robot_scenario_from_dict(d)).summary["reason"]
    m = re.search(r"module (\d+)\b.*short by ([0-9.eE+-]+) N m", reason)
    assert m is not None, reason
    assert row["underpowered_module"] == int(m.group(1))
    assert row["torque_deficit"] == pytest.approx(float(m.group(2))) and row["torque_deficit"] > 0
    assert row["torque_margin"] < 0 and row["max_torque"] > 0  # the balance's own numbers
