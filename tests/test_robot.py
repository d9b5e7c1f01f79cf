"""The modular robot (tendrilsim.robot): scenario checks, co-simulation, controllers, outputs."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim.behaviour.control import (
    CONTROLLERS,
    Command,
    Contact,
    ControllerBase,
    Heat,
    UnitState,
)
from tendrilsim.behaviour.simulator import simulate
from tendrilsim.cli import main
from tendrilsim.errors import InputError
from tendrilsim.mechanics.sma import SMAStepper, evaluate_device, get_device, simulate_sma
from tendrilsim.robot import (
    load_robot_result,
    load_robot_scenario,
    robot_scenario_from_dict,
    simulate_robot,
)
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _one_module_free(controller: dict[str, Any]) -> dict[str, Any]:
    """Two paper modules; a thin post touches module 0's basal element on its -x side.

    The hinge then turns the rest of the chain toward -x, away from the post: nothing stops the
    springs but the hinge's own stop.
    """
    return {
        "name": "free module",
        # the first robot model's geometry (springs' recovered length, no load): what these
        # tests assert; the statics hinge has its own tests (tests/test_robot_statics.py)
        "robot": {"modules": 2, "controller": controller, "tail": "1 s", "hinge": "kinematic"},
        "circumnutation": {
            "mode": "2d",
            "cone_angle": "5 deg",
            "period": "60 s",
            "start_azimuth": "180 deg",
        },
        "support": [
            {
                "kind": "cylinder",
                "center": ["-17.5 mm", "0 mm", "15 mm"],
                "axis": [0, 1, 0],
                "radius": "5 mm",
            }
        ],
    }


# -------------------------------------------------------------------------------------------------
# the electro-thermal stepper against the solver behind `tendrilsim design sma`


def test_stepper_matches_the_solve_ivp_model() -> None:
    wire = get_device("section-module").wire
    ref_finish = evaluate_device("section-module").hold.time_to_finish  # 17.46 s at 2 A
    s = SMAStepper(wire)
    for _ in range(int(25 / 0.05)):
        s.step(2.0, 0.05)
    assert s.finished_at == pytest.approx(ref_finish, abs=2e-3)
    paper = simulate_sma(wire, "2 A for 10 s", cool=False)
    s = SMAStepper(wire)
    for _ in range(200):
        s.step(2.0, 0.05)
    assert s.energy == pytest.approx(paper.energy, rel=1e-5)
    assert 1.0 - s.martensite_fraction == pytest.approx(paper.max_progress, abs=1e-4)


def test_stepper_hysteresis_cools_back_through_ms_mf() -> None:
    wire = get_device("section-module").wire
    mat = wire.material
    s = SMAStepper(wire)
    while math.isinf(s.finished_at):
        s.step(2.5, 0.05)
    assert s.martensite_fraction == 0.0
    # cooling: no martensite comes back above Ms (38 degC), all of it below Mf (30 degC)
    while s.temperature > mat.martensite_start + 0.5:
        s.step(0.0, 0.1)
        assert s.martensite_fraction == 0.0
    while s.temperature > mat.martensite_finish - 0.2:
        s.step(0.0, 0.1)
    assert s.martensite_fraction == pytest.approx(1.0, abs=1e-9)


# -------------------------------------------------------------------------------------------------
# heating time and energy of a module


def test_module_heating_time_equals_design_sma_time_to_finish() -> None:
    sc = robot_scenario_from_dict(_one_module_free({"name": "timer", "on_time": "25 s"}))
    r = simulate_robot(sc)
    m0 = r.summary["per_module"][0]
    assert r.summary["first_contact"]["module"] == 0
    assert m0["heating"][0]["side"] == -1  # the post is on the -x side
    started = m0["heating"][0]["start"]
    # `tendrilsim design sma --preset section-module`: "2 A held until finished: 17.5 s"
    expected = evaluate_device("section-module", current=2.0).hold.time_to_finish
    assert expected == pytest.approx(17.46, abs=0.01)
    assert m0["transformation_finished_at"] - started == pytest.approx(expected, abs=2e-3)
    assert m0["heating_time"] == pytest.approx(25.0, abs=1e-9)
    # the hinge stops at 17 deg (a full stroke would give 7 mm / 12 mm = 33 deg)
    assert m0["final_angle"][0] == pytest.approx(-math.radians(17.0), abs=1e-12)
    assert m0["saturated"]


def test_energy_is_the_integral_of_i2_r() -> None:
    sc = robot_scenario_from_dict(_one_module_free({"name": "timer", "on_time": "10 s"}))
    r = simulate_robot(sc)
    t = r.time
    dt = np.diff(t)
    i = r.current[:-1, 0]  # current over each interval, (N - 1, H, 2)
    R = np.nan_to_num(r.resistance[:, 0])
    trapezoid = float(np.sum(i**2 * 0.5 * (R[:-1] + R[1:]) * dt[:, None, None]))
    reported = r.summary["per_module"][0]["energy"]
    assert reported == pytest.approx(trapezoid, rel=2e-4)
    assert r.energy[-1, 0] == pytest.approx(reported, rel=1e-12)
    # and it is the paper's drive: `design sma --preset section-module` reports 44.5 J
    assert reported == pytest.approx(evaluate_device("section-module").paper_drive.energy, rel=1e-4)
    # a constant resistance would be off by the martensite/austenite change (>1 %)
    wire = get_device("section-module").wire
    assert abs(4.0 * wire.resistance(1.0) * 10.0 - reported) > 0.01 * reported


# -------------------------------------------------------------------------------------------------
# the tendril simulator's case, with instantaneous actuators and many short modules


def test_ideal_short_modules_reproduce_the_tendril_simulator() -> None:
    n, L, radius = 40, 0.05, 0.25e-3
    support = [
        {
            "kind": "cylinder",
            "center": ["11 mm", "0 mm", "22 mm"],
            "axis": [0, 1, 0],
            "radius": "6 mm",
        }
    ]
    circ = {"mode": "2d", "cone_angle": "30 deg", "period": "60 s"}
    tendril = simulate(
        scenario_from_dict(
            {
                "tendril": {
                    "length": L,
                    "sections": n,
                    "limit_angle": "60 deg",
                    "min_free_length": 0,
                    "radius": radius,
                },
                "free_coiling": {
                    "wire_diameter": "1 mm",
                    "coil_diameter": "5 mm",
                    "enabled": False,
                },
                "circumnutation": circ,
                # the robot's law: each hinge turns until the next unit touches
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
                        "length": L / n,
                        "hinge": L / n,
                        "width": 2 * radius,
                        "limit_angle": "60 deg",
                        "actuator": {"model": "ideal", "rate": "20 deg/s"},
                        "sensors": {"threshold": "1 um"},
                    },
                },
                "circumnutation": circ,
                "support": support,
            }
        )
    ).summary
    assert tendril["outcome"] == robot["outcome"] == "grasped"
    # the same straight chain, the same circumnutation: the same first contact
    assert robot["first_contact"]["module"] == tendril["first_contact"]["section"]
    assert robot["first_contact"]["time"] == pytest.approx(
        tendril["first_contact"]["time"], abs=1e-6
    )
    order = robot["contact_order"]
    assert order == sorted(order) and order[-1] == n - 1
    # every section whose chord touched in the tendril touches in the robot too (the tendril's
    # arcs can pass a section's chord by without touching it; a rigid module cannot)
    assert set(tendril["touch_order"]) <= set(order)
    # wrap: arcs vs hinged chords of 1.25 mm on a 6.25 mm offset radius differ by a few % (the
    # polygon's corners lie outside the arc)
    assert robot["wrap_angle"] / (2 * math.pi) == pytest.approx(tendril["coils"], rel=0.05)


# -------------------------------------------------------------------------------------------------
# controllers


class _FourSeconds(ControllerBase):
    """A user's controller: 3 A for 4 s in the pressed module, no propagation."""

    def __init__(self) -> None:
        self.ticks = 0

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        return [Heat(contact.unit, contact.side, 3.0, contact.time + 4.0)]

    def on_tick(self, time: float, states: Sequence[UnitState]) -> Sequence[Command]:
        self.ticks += 1
        assert all(isinstance(s, UnitState) for s in states)
        return []


def test_user_controller_plugs_in_without_touching_the_simulator() -> None:
    sc = robot_scenario_from_dict(_one_module_free("timer"))
    ctrl = _FourSeconds()
    r = simulate_robot(sc, controller=ctrl)
    m0 = r.summary["per_module"][0]
    assert ctrl.ticks > 0
    assert m0["heating_time"] == pytest.approx(4.0, abs=1e-9)
    ref = simulate_sma(get_device("section-module").wire, "3 A for 4 s", cool=False).energy
    assert m0["energy"] == pytest.approx(ref, rel=1e-4)
    assert r.summary["per_module"][1]["heating_time"] == 0.0


def test_user_controller_registered_by_name() -> None:
    if "four-seconds" not in CONTROLLERS.names():
        CONTROLLERS.add("four-seconds", _FourSeconds)
    sc = robot_scenario_from_dict(_one_module_free("four-seconds"))
    r = simulate_robot(sc)
    assert r.summary["controller"]["name"] == "four-seconds"
    assert r.summary["per_module"][0]["heating_time"] == pytest.approx(4.0, abs=1e-9)


def test_closed_loop_switches_off_at_the_stop() -> None:
    sc = robot_scenario_from_dict(_one_module_free({"name": "angle", "current": "2 A"}))
    m0 = simulate_robot(sc).summary["per_module"][0]
    # 17 deg of 33 deg: 0.51 of the stroke -> a little after the 10 s that give 48.6 % (46.6 J)
    assert 10.0 < m0["heating_time"] < 11.0
    assert m0["energy"] < 50.0


# -------------------------------------------------------------------------------------------------
# outcomes, files, CLI


def test_pole_example_grasps_and_writes_its_files(tmp_path: Path) -> None:
    out = tmp_path / "pole"
    argv = ["run", str(EXAMPLES / "robot_pole.toml"), "-o", str(out), "--quiet", "--render"]
    assert main([*argv, "--hinge", "kinematic"]) == 0  # the first robot model's geometry
    assert (out / "figures" / "robot_history.png").is_file()
    assert (out / "figures" / "robot_pose.png").is_file()
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "grasped"
    assert s["wrap_angle"] >= math.pi
    assert s["units"]["energy"] == "J" and s["units"]["peak_temperature"] == "K"
    touched = [m for m in s["per_module"] if m["touched_at"] is not None]
    assert [m["module"] for m in touched] == list(range(touched[0]["module"], 22))
    for m in touched:  # the paper's timer: 2 A for 10 s each
        assert m["heating_time"] == pytest.approx(10.0, abs=1e-9)
        assert m["energy"] == pytest.approx(44.46, abs=0.01)  # `design sma`: 44.5 J
    r = load_robot_result(out)
    assert r.angle.shape == (r.time.shape[0], 22, 1)
    assert r.summary["totals"]["energy"] == pytest.approx(r.energy[-1].sum(), rel=1e-12)


def test_thin_pole_saturates_a_module() -> None:
    # modules whose whole body carries the switches (pin at the top): on a 150 mm pole the next
    # link needs about 2 atan(39 / 162) = 27 deg (docs/robot.md), more than the 17 deg stop
    data = _pole(150.0)
    data["robot"]["module"]["hinge"] = "78 mm"
    data["robot"]["controller"] = {"name": "timer", "on_time": "20 s"}
    s = simulate_robot(robot_scenario_from_dict(data)).summary
    assert s["outcome"] == "saturated"
    k = s["contact_order"][-1]
    assert s["per_module"][k]["saturated"]
    assert abs(s["per_module"][k]["final_angle"][0]) == pytest.approx(math.radians(17.0))
    assert s["per_module"][k + 1]["touched_at"] is None


def test_short_timer_leaves_the_wrap_open() -> None:
    # 2 A for 4 s turns the hinge by about 2 deg: the next module of a 400 mm pole needs about 11
    data = _pole(400.0)
    data["robot"]["controller"] = {"name": "timer", "on_time": "4 s"}
    s = simulate_robot(robot_scenario_from_dict(data)).summary
    assert s["outcome"] == "wrap_not_closed"
    assert "below its stop" in s["reason"]


def _pole(radius_mm: float) -> dict[str, Any]:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    data["robot"]["modules"] = 8
    data["robot"]["hinge"] = "kinematic"  # the first robot model's geometry
    data["support"][0]["radius"] = f"{radius_mm} mm"
    data["support"][0]["center"] = [f"{70 + radius_mm} mm", "0 mm", "200 mm"]
    return data


def test_3d_example_uses_both_hinges() -> None:
    sc = load_robot_scenario(EXAMPLES / "robot_3d.toml")
    sc = sc.model_copy(update={"robot": sc.robot.model_copy(update={"hinge": "kinematic"})})
    r = simulate_robot(sc)
    assert r.angle.shape[2] == 2
    sides = {h["side"] for m in r.summary["per_module"] for h in m["heating"]}
    assert sides and sides <= {1, -1, 2, -2}
    assert r.summary["outcome"] == "grasped"


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"module": {"hinge": "90 mm"}}, ["robot.module.hinge", "78 mm", "90 mm"]),
        ({"module": {"width": "-2 mm"}}, ["robot.module.width", "> 0 mm", "-2 mm"]),
        ({"module": {"limit_angle": "120 deg"}}, ["robot.module.limit_angle", "90 deg"]),
        ({"controller": "pid"}, ["robot.controller.name", "'pid'", "timer"]),
        ({"controller": {"name": "timer", "on_time": "10 kg"}}, ["robot.controller.on_time"]),
        ({"module": {"actuator": {"mounted_length": "20 mm"}}}, ["mounted_length", "29 mm"]),
        ({"control_period": "5 s"}, ["robot.control_period", "1000 ms"]),
    ],
)
def test_bad_robot_files_exit_2_with_one_clear_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: dict[str, Any], words: list[str]
) -> None:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    for k, v in change.items():
        if isinstance(v, dict) and isinstance(data["robot"].get(k), dict):
            for kk, vv in v.items():
                if isinstance(vv, dict):
                    data["robot"][k][kk].update(vv)
                else:
                    data["robot"][k][kk] = vv
        else:
            data["robot"][k] = v
    path = tmp_path / "bad.toml"
    path.write_text(_toml(data))
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for w in words:
        assert w in err[0], (w, err[0])
    assert not out.exists()
    assert main(["validate", str(path)]) == 2


def test_validate_accepts_the_examples(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(
            [
                "validate",
                "--quiet",
                str(EXAMPLES / "robot_pole.toml"),
                str(EXAMPLES / "robot_3d.toml"),
            ]
        )
        == 0
    )


def test_a_chain_that_starts_inside_a_support_is_refused() -> None:
    data = _pole(300.0)
    data["support"][0]["center"] = ["200 mm", "0 mm", "200 mm"]
    with pytest.raises(InputError, match="passes into a support"):
        from tendrilsim.robot import RobotSimulator

        RobotSimulator(robot_scenario_from_dict(data))


def test_robot_views(tmp_path: Path) -> None:
    from tendrilsim.viz.robot import animate_robot, render_robot

    r = simulate_robot(robot_scenario_from_dict(_one_module_free("timer")))
    files = render_robot(r, tmp_path / "fig")
    assert [p.name for p in files] == ["robot_history.png", "robot_pose.png"]
    assert all(p.stat().st_size > 1000 for p in files)
    gif = animate_robot(r, tmp_path / "run.gif", fps=4, duration=1.0)
    assert gif.read_bytes()[:3] == b"GIF"
    from tendrilsim.viz.robot import write_robot_viewer

    page = write_robot_viewer(r, tmp_path / "robot.html", frames=5).read_text()
    assert "plotly" in page.lower() and "module 0:" in page and "degC" in page


def _toml(data: dict[str, Any], prefix: str = "") -> str:
    """A tiny TOML writer for the test files (tables, arrays of tables, scalars, lists)."""
    lines, tables = [], []
    for k, v in data.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                lines.append(f"\n[[{prefix}{k}]]")
                lines.append(_toml(item, f"{prefix}{k}.").strip())
        else:
            lines.append(f"{k} = {json.dumps(v)}")
    for k, v in tables:
        lines.append(f"\n[{prefix}{k}]")
        lines.append(_toml(v, f"{prefix}{k}."))
    return "\n".join(lines) + "\n"


def test_hinge_holds_its_angle_when_the_spring_cools() -> None:
    # paper 4.2.1: the springs "almost maintain the final configuration when cooled"
    data = _one_module_free({"name": "timer", "on_time": "25 s"})
    data["robot"]["tail"] = "200 s"
    r = simulate_robot(robot_scenario_from_dict(data))
    mat = get_device("section-module").material
    hot = r.temperature[:, 0, 0, 1]  # module 0, its hinge, the spring pulling toward -
    assert hot.max() > mat.austenite_finish
    assert hot[-1] < mat.martensite_finish  # cooled back below Mf ...
    assert r.martensite[-1, 0, 0, 1] == pytest.approx(1.0)  # ... fully martensite again
    assert r.angle[-1, 0, 0] == pytest.approx(-math.radians(17.0), abs=1e-12)  # the hinge held


def test_validate_prints_the_robot_scenario_in_si(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "--show", str(EXAMPLES / "robot_pole.toml")]) == 0
    out = capsys.readouterr().out
    assert "valid" in out and '"control_period": 0.1' in out


def test_the_chain_does_not_pass_through_itself() -> None:
    # 40 links of 1.25 mm on a 3 mm post: the wrap would need 1.4 turns in the plane
    from tendrilsim.geometry import chain_self_distance

    width = 0.5e-3
    data = {
        "robot": {
            "modules": 40,
            "controller": "angle",
            "control_period": "10 ms",
            "tail": 0,
            "module": {
                "length": "1.25 mm",
                "hinge": "1.25 mm",
                "width": width,
                "limit_angle": "60 deg",
                "actuator": {"model": "ideal", "rate": "20 deg/s"},
                "sensors": {"threshold": "1 um"},
            },
        },
        "circumnutation": {"mode": "2d", "cone_angle": "30 deg", "period": "60 s"},
        "support": [
            {"kind": "cylinder", "center": ["6 mm", "0 mm", "20 mm"], "axis": [0, 1, 0],
             "radius": "3 mm"}
        ],
    }  # fmt: skip
    r = simulate_robot(robot_scenario_from_dict(data))
    pts = r.points_at(-1)
    d, i, _ = chain_self_distance(pts, 2 * 1.25e-3 + width, 2 * width)
    assert i >= 0, "the wrap should come round to meet itself"
    assert d >= width - 1e-9
    assert r.summary["wrap_angle"] > math.pi


# -------------------------------------------------------------------------------------------------
# units: a robot scenario file follows the tendril file's rule (a bare number is refused)


def _set(data: dict[str, Any], path: tuple[Any, ...], value: Any) -> None:
    node: Any = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


_SI = "(a bare number is not accepted: it would be read in SI units)"
_RAD = "(a bare number is not accepted: it would be read as radians)"
_KELVIN = "(a bare number is not accepted: it would be read as kelvin)"


@pytest.mark.parametrize(
    ("path", "value", "words"),
    [
        # [robot]
        (("robot", "max_support_diameter"), 0.5,
         ["robot.max_support_diameter: 0.5 has no unit", _SI, 'write e.g. "0.5 mm"',
          "allowed (0, inf) mm"]),
        (("robot", "grasp_wrap"), 3.14,
         ["robot.grasp_wrap: 3.14 has no unit", _RAD, 'write e.g. "3.14 deg"',
          "allowed (0, 720] deg"]),
        (("robot", "tail"), 20,
         ["robot.tail: 20 has no unit", _SI, 'write e.g. "20 s"', "allowed [0, 10000] s"]),
        (("robot", "control_period"), "50",
         ['robot.control_period: "50" has no unit', _SI, 'write e.g. "50 ms"',
          "allowed (0, 1000] ms"]),
        (("robot", "ambient"), 25,
         ["robot.ambient: 25 has no unit", _KELVIN, 'write e.g. "25 degC"',
          "allowed (-60, 200) degC"]),
        (("robot", "ambient"), 0, ["robot.ambient: 0 has no unit", _KELVIN, '"0 degC"']),
        # a module
        (("robot", "module", "hinge"), 0.03,
         ["robot.module.hinge: 0.03 has no unit", _SI, 'write e.g. "0.03 mm"',
          "allowed [0, inf) mm"]),
        (("robot", "module", "limit_angle"), 17,
         ["robot.module.limit_angle: 17 has no unit", _RAD, 'write e.g. "17 deg"',
          "allowed (0, 90] deg"]),
        (("robot", "module", "mass"), 0.08,
         ["robot.module.mass: 0.08 has no unit", 'write e.g. "0.08 kg"']),
        (("robot", "module", "actuator", "austenite_finish"), 55,
         ["robot.module.actuator.austenite_finish: 55 has no unit", _KELVIN,
          'write e.g. "55 degC"']),
        (("robot", "module", "actuator", "current"), 2,
         ["robot.module.actuator.current: 2 has no unit", 'write e.g. "2 A"',
          "allowed (0, 100] A"]),
        (("robot", "module", "sensors", "threshold"), 0.001,
         ["robot.module.sensors.threshold: 0.001 has no unit", 'write e.g. "0.001 mm"']),
        # a controller parameter
        (("robot", "controller", "on_time"), 10,
         ["robot.controller.on_time: 10 has no unit", _SI, 'write e.g. "10 s"']),
        (("robot", "controller"), {"name": "angle", "current": "2 A", "target_angle": 0.2},
         ["robot.controller.target_angle: 0.2 has no unit", _RAD, 'write e.g. "0.2 deg"']),
        # the shared tables, as the tendril's
        (("circumnutation", "period"), 60,
         ["circumnutation.period: 60 has no unit", _SI, 'write e.g. "60 s"',
          "allowed [0.001, 1e+07] s"]),
        (("circumnutation", "cone_angle"), 0.35,
         ["circumnutation.cone_angle: 0.35 has no unit", _RAD, 'write e.g. "0.35 deg"']),
        (("support", 0, "radius"), 0.4,
         ["support[0].radius: 0.4 has no unit", _SI, 'write e.g. "0.4 mm"']),
    ],
)  # fmt: skip
def test_a_bare_number_in_a_robot_file_is_refused_with_the_fix(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    path: tuple[Any, ...],
    value: Any,
    words: list[str],
) -> None:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    _set(data, path, value)
    bad = tmp_path / "bad.toml"
    bad.write_text(_toml(data))
    for argv in (["validate", str(bad)], ["run", str(bad), "-o", str(tmp_path / "out")]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1, err
        assert err[0].startswith(f"tendrilsim {argv[0]}: error: {bad}: ")
        for w in words:
            assert w in err[0], (w, err[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]  # nothing written
    # the same dictionary from Python: SI numbers accepted unless units are required
    with pytest.raises(InputError, match="has no unit"):
        robot_scenario_from_dict(data, units_required=True)


def test_every_bare_number_of_a_robot_file_is_reported_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    data["robot"]["tail"] = 20
    data["robot"]["module"]["limit_angle"] = 17
    data["robot"]["controller"]["on_time"] = 10
    data["circumnutation"]["period"] = 60
    bad = tmp_path / "bad.toml"
    bad.write_text(_toml(data))
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("has no unit") == 4, err
    for field in ("robot.tail", "robot.module.limit_angle", "robot.controller.on_time",
                  "circumnutation.period"):  # fmt: skip
        assert f"{field}: " in err, (field, err)


def test_a_bare_zero_needs_no_unit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    data["robot"]["tail"] = 0
    data["robot"]["min_free_length"] = 0
    data["robot"]["module"]["hinge"] = 0
    data["robot"]["module"]["sensors"]["threshold"] = 0
    data["circumnutation"]["start_azimuth"] = 0
    path = tmp_path / "zeros.toml"
    path.write_text(_toml(data))
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err
    sc = load_robot_scenario(path)
    assert sc.robot.tail == sc.robot.min_free_length == sc.robot.modules[0].hinge == 0.0


def test_robot_scenario_from_dict_takes_si_numbers_by_default() -> None:
    import tomllib

    data = tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())
    rob, mod = data["robot"], data["robot"]["module"]
    rob.update(control_period=0.1, grasp_wrap=math.pi, tail=20, ambient=298.15)
    rob["controller"].update(on_time=10, current=2)
    mod.update(length=0.078, hinge=0.03, width=0.024, mass=0.08, limit_angle=math.radians(17))
    mod["actuator"]["current"] = 2
    mod["sensors"]["threshold"] = 0.001
    data["circumnutation"].update(cone_angle=math.radians(20), period=60)
    data["support"][0].update(center=[470 * 1e-3, 0, 200 * 1e-3], radius=0.4)  # "470 mm"'s bits
    from_numbers = robot_scenario_from_dict(data)
    assert from_numbers == load_robot_scenario(EXAMPLES / "robot_pole.toml")
    with pytest.raises(InputError) as exc:
        robot_scenario_from_dict(data, units_required=True)
    assert len(exc.value.problems) >= 15 and all("has no unit" in p for p in exc.value.problems)


def test_contact_sums_kernel_gives_the_add_at_formulation_bit_for_bit() -> None:
    # robot/_contacts_kernel.contact_sums against its reference, robot/_contacts._sums_numpy
    # (np.add.at contact after contact, np.cross): the same sums in the same order
    from tendrilsim.robot import _contacts
    from tendrilsim.robot.engines import ContactForce

    if _contacts._kernel() is None:
        pytest.skip("kernels interpreted: module_contacts takes its NumPy path")
    rng = np.random.default_rng(31)
    n = 22
    for K in (1, 5, 32, 80):  # several contacts per module and element among them
        contacts = []
        for _ in range(K):
            nv = rng.normal(size=3)
            c = ContactForce(
                module=int(rng.integers(n)), element=str(rng.choice(["basal", "upper"])),
                side=int(rng.choice([-1, 0, 1])), support=int(rng.integers(-2, 2)),
                point=rng.normal(size=3) * 0.1, normal=nv / np.linalg.norm(nv),
                normal_force=float(rng.uniform(0.0, 2.0) * (rng.random() < 0.8)),
                friction=rng.normal(size=3) * 0.1, slipping=bool(rng.random() < 0.3),
            )  # fmt: skip
            contacts.append(c)
        got = _contacts.module_contacts(contacts, n)
        j = np.array([c.module for c in contacts])
        upper = np.array([c.element == "upper" for c in contacts])
        fn = np.array([c.normal_force for c in contacts])
        slipping = np.array([c.slipping for c in contacts])
        vec = np.array([[getattr(c, a) for c in contacts] for a in ("friction", "normal", "point")])
        ref = (np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
               np.zeros(n, dtype=bool), np.zeros((2 * n, 3)), np.zeros((2 * n, 3)))  # fmt: skip
        _contacts._sums_numpy(j, upper, fn, vec, slipping, *ref)
        names = ["contact_force", None, "contact_vector", "contact_point", "contact_slipping",
                 "contact_element_force", "contact_element_moment"]  # fmt: skip
        for name, r in zip(names, ref, strict=True):
            if name is not None:
                assert np.array_equal(got[name], r, equal_nan=r.dtype.kind == "f"), name
        assert np.array_equal(got["contact_friction"], np.linalg.norm(ref[1], axis=1))
        assert np.isnan(got["contact_point"]).any() == bool(np.any(got["contact_force"] == 0))
    empty = _contacts.module_contacts([], n)
    assert np.isnan(empty["contact_point"]).all() and not empty["contact_force"].any()


@pytest.mark.parametrize("example", ["robot_pole.toml", "robot_3d.toml"])
def test_side_of_and_the_sensed_sides_follow_the_rule_with_the_dot_products(example: str) -> None:
    # reference: the rule of RobotSimulator.side_of's docstring with d @ F[:3, 0] and
    # d @ F[:3, 1] (NumPy's dot products): +-1 along x where |d.x| >= |d.y|, else 0 (2d) or
    # +-2 along y (3d). _sense takes the same sums for all its near segments at once.
    from tendrilsim.robot._sim import RobotSimulator

    sim = RobotSimulator(load_robot_scenario(EXAMPLES / example))
    rng = np.random.default_rng(4)
    n_pressed = 0
    for _ in range(50):
        theta = rng.uniform(-0.3, 0.3, (sim.n, sim.H))
        frames = sim.chain.frames(sim.base(float(rng.uniform(0, 10))), theta)
        for _ in range(10):
            j = int(rng.integers(sim.n))
            d = rng.normal(size=3)
            dx, dy = float(d @ frames[2 * j][:3, 0]), float(d @ frames[2 * j][:3, 1])
            if abs(dx) >= abs(dy):
                ref = 1 if dx > 0 else -1
            else:
                ref = 0 if sim.H == 1 else (2 if dy > 0 else -2)
            assert sim.side_of(frames, j, d) == ref
        # every pressed module's side is side_of of its contact's normal
        pressed, info = sim._sense(frames)
        n_pressed += int(pressed.sum())
        for j in np.nonzero(pressed)[0]:
            side, _, _, normal = info[j]
            assert side == sim.side_of(frames, int(j), -normal) != 0
    assert n_pressed > 100  # the random poses press switches (110 and 221 of them)
