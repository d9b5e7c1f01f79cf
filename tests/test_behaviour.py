"""The behaviour modules: controllers driven by the simulator, the root finder, the search laws."""

from __future__ import annotations

import copy
import math
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq

import tendrilsim
from tendrilsim.behaviour._pieces import CHORD
from tendrilsim.behaviour._roots import first_root, stack_levels
from tendrilsim.behaviour.control import (
    CONTROLLERS,
    Bend,
    Command,
    Contact,
    ControllerBase,
    Heat,
    Reflex,
    Stop,
)
from tendrilsim.errors import InputError
from tendrilsim.result import Result
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = tomllib.loads((EXAMPLES / "paper_case1_ideal.toml").read_text())


def run(controller: str = "reflex", **tables: dict[str, Any]) -> Result:
    d = copy.deepcopy(CASE1)
    d["coiling"] = {**d.get("coiling", {}), "controller": controller}
    for key, value in tables.items():
        if key == "support":
            d["support"] = value
        else:
            d[key] = {**d.get(key, {}), **value}
    return tendrilsim.simulate(scenario_from_dict(d))


# -------------------------------------------------------------------------------------------------
# controllers


class FirstK(ControllerBase):
    """Bends like the reflex until ``K`` sections after the first touch, then stops."""

    K = 5

    def reset(self, units: int) -> None:
        self.first = -1
        self.units = units

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        if self.first < 0:
            self.first = contact.unit
        if contact.unit - self.first >= self.K:
            return [Stop(f"{self.K} sections coiled")]
        return [Bend(contact.unit + 1)]


class PyReflex(Reflex):
    """The reflex, but not the built-in class: the simulator drives it from Python."""


class Heater(ControllerBase):
    def on_contact(self, contact: Contact) -> Sequence[Command]:
        return [Heat(contact.unit + 1, 1, 0.5)]


class Backwards(ControllerBase):
    def on_contact(self, contact: Contact) -> Sequence[Command]:
        return [Bend(contact.unit - 1)]


for _name, _cls in [("test_first_k", FirstK), ("test_py_reflex", PyReflex),
                    ("test_heater", Heater), ("test_backwards", Backwards)]:  # fmt: skip
    CONTROLLERS.add(_name, _cls)


@pytest.fixture(scope="module")
def reflex() -> Result:
    return run()


@pytest.mark.parametrize(
    "tables",
    [
        {},  # the paper's case 1
        {"coiling": {"method": "stepping"}},
        # a second support hit by the swinging rest: obstructed (tests/test_simulator.py)
        {"support": [
            dict(kind="cylinder", center=["10 mm", "10 mm", "0 mm"], radius="1 mm"),
            dict(kind="cylinder", center=["-10 mm", "5 mm", "0 mm"], radius="1.5 mm"),
        ]},
    ],
)  # fmt: skip
def test_python_driven_reflex_equals_the_compiled_one(tables: dict[str, Any]) -> None:
    compiled, python = run("reflex", **tables), run("test_py_reflex", **tables)
    assert python.summary == compiled.summary
    for name in ("curvature", "phi", "bend_start", "bend_end", "tip_position", "final_clearance"):
        np.testing.assert_array_equal(getattr(python, name), getattr(compiled, name))


def test_a_controller_that_stops_after_k_sections(reflex: Result) -> None:
    r = run("test_first_k")
    assert r.outcome == "stopped"
    assert r.summary["outcome_meaning"].endswith("5 sections coiled")
    assert r.summary["events"][-1]["kind"] == "stop"
    first = r.summary["first_contact"]["section"]
    assert first == reflex.summary["first_contact"]["section"] == 49
    bent = np.nonzero(np.isfinite(r.bend_start))[0]
    # it acts as the reflex until the touch on section first + 5, so it bends what the reflex
    # bent up to there (section 51 already touches when its turn comes: not bent), exactly as
    # the reflex bent it, and nothing after
    by_reflex = np.nonzero(np.isfinite(reflex.bend_start))[0]
    np.testing.assert_array_equal(bent, by_reflex[by_reflex <= first + 5])
    assert r.summary["touch_order"][-1] == first + 5
    np.testing.assert_array_equal(r.curvature[bent], reflex.curvature[bent])
    np.testing.assert_array_equal(r.bend_end[bent], reflex.bend_end[bent])
    assert r.summary["free_coiling"]["done"] is False  # no grasp, no pull
    assert r.summary["duration"] == pytest.approx(float(np.nanmax(r.bend_end)))


def test_controller_commands_the_tendril_cannot_carry_out() -> None:
    with pytest.raises(InputError, match="returned Heat: the tendril simulator carries out Bend"):
        run("test_heater")
    with pytest.raises(InputError, match=r"Bend\(48\) after a touch on section 49"):
        run("test_backwards")


def test_unknown_controller_is_an_input_error() -> None:
    d = copy.deepcopy(CASE1)
    d["coiling"] = {"controller": "telepathy"}
    with pytest.raises(InputError, match=r"coiling.controller: unknown controller; allowed: "
                       r"'reflex'"):  # fmt: skip
        scenario_from_dict(d)


# -------------------------------------------------------------------------------------------------
# the root finder


def test_stack_size_covers_every_level() -> None:
    # ceil(log2(1 / 1e-12)) = 40 levels, plus the working pair and a margin
    assert stack_levels(1.0, 1e-12) == 44
    assert stack_levels(1.0, 0.0) == stack_levels(1.0, 1e-320) == 1104  # capped: float range


def _chord_end_x(theta: float, ls: float) -> float:
    """x of the end of a section of length ls bent by theta toward +x (Webster-Jones)."""
    return ls * (1.0 - math.cos(theta)) / theta


@pytest.mark.parametrize("xtol", [1e-12, 1e-300])
def test_first_root_of_a_bending_chord_against_brentq(xtol: float) -> None:
    ls, x0 = 0.5e-3, 0.2e-3
    # a plane x = x0 bounding the solid x > x0 (its normal -x points out of the solid)
    shapes = np.array([[2, 1, x0, 0, 0, -1, 0, 0, 0, 0]], dtype=np.float64)
    root = brentq(lambda th: _chord_end_x(th, ls) - x0, 1e-9, math.pi, xtol=1e-16, rtol=1e-15)
    theta = first_root(
        CHORD, 0.0, math.pi, math.pi / 16, ls, xtol, 0.0, np.zeros(8), np.zeros(3), shapes,
        np.zeros(3), 0.0, 0.0, np.eye(4), 0.0, ls,
    )  # fmt: skip
    assert theta == pytest.approx(root, abs=max(xtol, 1e-15))
    assert _chord_end_x(theta, ls) >= x0 * (1 - 1e-12)  # the right end of the bracket touches


# -------------------------------------------------------------------------------------------------
# the search laws


@pytest.mark.parametrize("mode", ["3d", "2d"])
def test_spiral_search_finds_the_first_contact_of_a_brute_force_sweep(mode: str) -> None:
    """A growing cone (or swing) must not skip a contact: the exact search's Lipschitz bound
    covers the amplitude the law reaches by the end of the search."""
    from tendrilsim.geometry import Cylinder

    support = [dict(kind="cylinder", center=["15 mm", "0 mm", "20 mm"], axis=[0, 1, 0],
                    radius="2 mm")] if mode == "2d" else None  # fmt: skip
    tables: dict[str, Any] = {
        "circumnutation": {"mode": mode, "cone_angle": "20 deg", "cone_growth": "8 deg"}
    }
    if support is not None:
        tables["support"] = support
    r = run(**tables)
    fc = r.summary["first_contact"]
    assert fc is not None
    spec = r.summary["supports"][0]
    c = Cylinder(spec["center"], spec["axis"], spec["radius"], spec["length"])
    t = np.linspace(0.0, 180.0, 90_001)
    d = np.array([r.search.rotation(float(x))[:3, 2] for x in t])
    t_ref = t[np.argmax(c.clearance(np.zeros_like(d), 50e-3 * d) <= 0)]
    assert fc["time"] == pytest.approx(t_ref, abs=2 * (t[1] - t[0]))


@pytest.mark.parametrize("mode", ["3d", "2d"])
def test_speed_bound_holds_and_is_tight(mode: str) -> None:
    """The exact search's guarantee rests on speed_bound: the stem axis never turns faster."""
    from tendrilsim.trajectory import SEARCH_MODES

    law = SEARCH_MODES[mode](period=60.0, cone_angle=math.radians(20), cone_growth=math.radians(8))  # type: ignore[call-arg]
    periods = 3.0
    t = np.linspace(0.0, periods * 60.0, 200_001)
    z = np.array([law.rotation(float(x))[:3, 2] for x in t[::10]])
    dt = 10 * (t[1] - t[0])
    speed = np.linalg.norm(np.diff(z, axis=0), axis=1) / dt  # rad/s (chords of a unit vector)
    bound = law.speed_bound(periods)
    assert speed.max() <= bound
    assert bound <= 1.5 * speed.max()
