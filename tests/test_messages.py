"""What the robot's summary and ``design sma`` say: what binds, in the right order and sign.

References: hand-built summaries for the text (each line's condition is set by hand), an analytic
spring for the balance angle, the timer's own current for the supply's peak, and ``design sma``
given the same spring by its geometry for the preset's forces.
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import pytest

from tendrilsim.cli import main
from tendrilsim.errors import InputError
from tendrilsim.robot import robot_scenario_from_dict, simulate_robot
from tendrilsim.robot._cli import format_robot_summary
from tendrilsim.robot._result import _balance_angle


def _two_modules(**robot: Any) -> dict[str, Any]:
    """Two paper modules; a thin post presses module 0's switch, whose timer heats it alone."""
    return {
        "name": "two modules",
        "robot": {
            "modules": 2,
            "controller": {"name": "timer", "on_time": "5 s", "current": "2 A"},
            "tail": "1 s",
            "hinge": "kinematic",
            **robot,
        },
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


@pytest.fixture(scope="module")
def summary() -> dict[str, Any]:
    return simulate_robot(robot_scenario_from_dict(_two_modules())).summary


# -------------------------------------------------------------------------------------------------
# the supply's current


def test_one_module_heated_draws_its_own_current_and_no_note(summary: dict[str, Any]) -> None:
    # only module 0's switch is pressed: the supply gives the timer's 2 A, one module's current
    assert summary["totals"]["peak_supply_current"] == pytest.approx(2.0, abs=1e-12)
    assert not any("supply" in n for n in summary["notes"])


@pytest.mark.parametrize("key", ["supply_current", "supply_limit"])
def test_a_peak_above_the_supply_is_noted(key: str) -> None:
    s = simulate_robot(robot_scenario_from_dict(_two_modules(**{key: "1.5 A"}))).summary
    notes = [n for n in s["notes"] if "supply" in n]
    assert notes == [
        "peak supply current 2 A exceeds the supply's 1.5 A ([robot] supply_current): the run "
        "assumes every module got its current; a real supply would have sagged"
    ]


def test_supply_current_and_its_old_name_together_are_refused() -> None:
    with pytest.raises(InputError, match="older name of supply_current"):
        robot_scenario_from_dict(_two_modules(supply_current="2 A", supply_limit="2 A"))
    with pytest.raises(InputError, match=r"supply_current: must be > 0 A .* got '-2 A'"):
        robot_scenario_from_dict(_two_modules(supply_current="-2 A"))


# -------------------------------------------------------------------------------------------------
# the summary's text


def test_idle_modules_are_listed_not_left_out(summary: dict[str, Any]) -> None:
    text = format_robot_summary(summary)
    assert "  (module 1: never touched, never heated)" in text  # module 0 is in the table
    s = copy.deepcopy(summary)
    s["per_module"] = [dict(s["per_module"][1], module=k) for k in range(22)]
    for k in (4, 5, 6, 19):
        s["per_module"][k] = dict(summary["per_module"][0], module=k)
    text = format_robot_summary(s)
    assert "  (modules 0-3, 7-18, 20-21: never touched, never heated)" in text
    s["per_module"] = [dict(summary["per_module"][1], module=k) for k in range(3)]
    assert "  (no module: never touched, never heated)" in format_robot_summary(s)


def test_a_support_estimate_that_fits_no_radius_says_so(summary: dict[str, Any]) -> None:
    s = copy.deepcopy(summary)
    s["estimates"] = {"min_support_radius": 10.74e-3, "max_support_radius": 9.732e-3}
    text = format_robot_summary(s)
    assert "10.74 to 9.732" not in text
    assert "no support radius fits this chain" in text
    assert "no tighter than about 10.74 mm" in text and "up to 9.732 mm" in text
    s["estimates"] = {"min_support_radius": 9.732e-3, "max_support_radius": 10.74e-3}
    assert "support radius about 9.732 to 10.74 mm" in format_robot_summary(s)


def test_the_payload_it_could_hold_is_explained_when_there_is_no_number(
    summary: dict[str, Any],
) -> None:
    s = copy.deepcopy(summary)
    s["totals"].update(
        largest_torque_demanded=0.0,
        largest_torque_demanded_at={"module": 0, "time": 0.0},
        holdable_payload=None,
    )
    s["engine"], s["hinge"] = "mujoco", "statics"
    assert "payload it could hold not estimated (the mujoco engine" in format_robot_summary(s)
    s["engine"], s["world"] = "kinematic", {"gravity": [0.0, 0.0, 0.0]}
    assert "payload it could hold any (no gravity" in format_robot_summary(s)
    assert "hold -" not in format_robot_summary(s)


# -------------------------------------------------------------------------------------------------
# the balance angle named as the cause of an underpowered hinge


class _LinearHinge:
    """A hinge whose load needs 1 N m toward +s at any angle and whose fully transformed spring
    gives ``k (a0 - a)``: they balance at ``a0 - 1 / k`` (by hand)."""

    def __init__(self, k: float, a0: float) -> None:
        self.k, self.a0 = k, a0

    def demand(self, st: Any, j: int, h: int, s: float, a: float) -> tuple[float, float, str]:
        return 1.0, self.k * (self.a0 - a), "a test load"


@pytest.mark.parametrize(("k", "a0"), [(10.0, 0.4), (4.0, 0.6), (50.0, 0.1)])
def test_balance_angle_is_where_the_spring_meets_the_load(k: float, a0: float) -> None:
    target = math.radians(40.0)
    got = _balance_angle(_LinearHinge(k, a0), None, 0, 0, 1.0, 0.0, target)  # type: ignore[arg-type]
    assert got == pytest.approx(a0 - 1.0 / k, abs=1e-6 * target)


def test_balance_angle_ends_of_the_span() -> None:
    # the spring carries the load nowhere (a0 - 1/k < 0): the hinge's own angle
    assert _balance_angle(_LinearHinge(1.0, 0.5), None, 0, 0, 1.0, 0.1, 0.7) == 0.1  # type: ignore[arg-type]
    # everywhere (a0 - 1/k beyond the target): the target
    assert _balance_angle(_LinearHinge(10.0, 2.0), None, 0, 0, 1.0, 0.0, 0.7) == 0.7  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------------
# design sma: a preset's forces are those of the same spring given by its geometry


def test_section_module_preset_prints_the_forces_of_its_spring(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["design", "sma", "--preset", "section-module", "--json"]) == 0
    preset = json.loads(capsys.readouterr().out)["forces"]
    # the paper's spring (4.2.1): 750 um wire, 6 mm outer diameter -> D = 5.25 mm, 29 mm when
    # active, close-wound; the preset's material (Table 3 NiTi, Af 55, As 45, Ms 38, Mf 30 degC)
    argv = [
        "design", "sma", "--wire-diameter", "750um", "--coil-diameter", "5.25mm",
        "--trained-length", "29mm", "--current", "2A", "--material", "nitinol_table3",
        "--af", "55degC", "--as", "45degC", "--ms", "38degC", "--mf", "30degC", "--json",
    ]  # fmt: skip
    assert main(argv) == 0
    geometry = json.loads(capsys.readouterr().out)["forces"]
    assert preset == geometry
    assert preset["heating_pull_force"] > 0 and preset["element"] == "spring"
    assert main(["design", "sma", "--preset", "section-module"]) == 0
    assert "heating pull force (172 MPa Wahl-corrected shear)" in capsys.readouterr().out
