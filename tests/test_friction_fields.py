"""The friction fields of the scenario and the one rule that combines two bodies' coefficients."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim.errors import InputError
from tendrilsim.mechanics import DEFAULT_FRICTION, combine_friction
from tendrilsim.robot import robot_scenario_from_dict
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_combine_friction_is_drakes_rule() -> None:
    # Drake, CalcContactFrictionFromSurfaceProperties: 2 mu_a mu_b / (mu_a + mu_b), by hand
    assert combine_friction(0.2, 0.6) == pytest.approx(2 * 0.2 * 0.6 / 0.8)  # 0.3
    assert combine_friction(0.35, 0.5) == pytest.approx(0.35 / 0.85)  # 0.41176...
    # limits: equal coefficients give themselves back; a frictionless body slides on anything
    assert combine_friction(0.5, 0.5) == pytest.approx(0.5)
    assert combine_friction(0.0, 0.7) == 0.0
    assert combine_friction(0.0, 0.0) == 0.0
    # symmetric, and between the smaller coefficient and twice it
    rng = np.random.default_rng(26)
    a, b = rng.uniform(0.0, 2.0, 50), rng.uniform(0.0, 2.0, 50)
    mu = combine_friction(a, b)
    assert isinstance(mu, np.ndarray) and mu.shape == (50,)
    np.testing.assert_allclose(mu, combine_friction(b, a), rtol=1e-15)
    assert np.all(mu >= np.minimum(a, b) - 1e-15) and np.all(mu <= 2 * np.minimum(a, b) + 1e-15)
    np.testing.assert_array_equal(combine_friction([0.0, 0.5], 0.0), [0.0, 0.0])


def test_combine_friction_refuses_a_negative_coefficient() -> None:
    with pytest.raises(ValueError, match="mu_b must be >= 0"):
        combine_friction(0.5, -0.1)
    with pytest.raises(ValueError, match="mu_a"):
        combine_friction(float("nan"), 0.1)


def _pole() -> dict[str, Any]:
    return tomllib.loads((EXAMPLES / "robot_pole.toml").read_text())


def test_robot_friction_fields_default_to_half_and_read_what_is_written() -> None:
    sc = robot_scenario_from_dict(_pole())
    assert DEFAULT_FRICTION == 0.5
    assert sc.support[0].friction == 0.5
    assert all(m.friction == 0.5 for m in sc.robot.modules)
    data = _pole()
    data["support"][0]["friction"] = 0.8
    data["robot"]["module"]["friction"] = "0.25"
    data["support"].append(
        {"kind": "sphere", "center": ["0 mm", "300 mm", "0 mm"], "radius": "10 mm",
         "friction": 0.0}
    )  # fmt: skip
    sc = robot_scenario_from_dict(data)
    assert sc.support[0].friction == 0.8 and sc.support[1].friction == 0.0
    assert all(m.friction == 0.25 for m in sc.robot.modules)


@pytest.mark.parametrize(
    ("where", "value", "words"),
    [
        ("module", -0.1, ["robot.module.friction", "-0.1", ">= 0"]),
        ("module", "lots", ["robot.module.friction", "lots"]),
        ("support", 11, ["friction", "11", "10"]),
    ],
)
def test_bad_friction_names_the_field(where: str, value: Any, words: list[str]) -> None:
    data = _pole()
    if where == "module":
        data["robot"]["module"]["friction"] = value
    else:
        data["support"][0]["friction"] = value
    with pytest.raises(InputError) as exc:
        robot_scenario_from_dict(data)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_the_table_friction_stays_required() -> None:
    data = _pole()
    data.setdefault("world", {})["table"] = {"normal": [0, 1, 0]}
    with pytest.raises(InputError, match="friction"):
        robot_scenario_from_dict(data)


def test_a_tendril_scenario_accepts_a_shape_friction() -> None:
    data = tomllib.loads((EXAMPLES / "paper_case1.toml").read_text())
    base = scenario_from_dict(data)
    data["support"][0]["friction"] = 0.9
    sc = scenario_from_dict(data)
    assert sc.support[0].friction == 0.9 and base.support[0].friction == 0.5
