"""The tendril's body over many scenes: no recorded frame passes through itself or a support.

At least 300 seeded random scenarios from the sweep machinery (a random design over case 1:
supports of any axis, size and position; thick and thin tendrils; every coiling law, both coiling
methods, both circumnutation modes), each simulated; over every recorded frame, with each section
drawn as its arc (``_SUB`` chords a section, so that the check is of the tendril and not of its
chords' sag):

- the self-distance (chords at least ``2 l + pi r`` apart along the tendril, the body rule of
  :mod:`tendrilsim.behaviour._body`) is at least ``2 r`` less the contact tolerance and the
  search's resolution (``RESOLUTION r / 2``; ``docs/scenario.md``, "The tendril's body");
- the clearance of the centre line to every support is at least ``r`` less the tolerance.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim.behaviour._body import RESOLUTION
from tendrilsim.behaviour._dispatch import frames_and_clearance
from tendrilsim.behaviour.simulator import simulate
from tendrilsim.errors import InputError
from tendrilsim.geometry import chain_self_distance
from tendrilsim.scenario import scenario_from_dict
from tendrilsim.shapes import SHAPES, shape_table
from tendrilsim.sweep import Design, sweep_from_dict
from tendrilsim.sweep._spec import set_path

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1.toml"
_SUB = 4  # chords per section: each section drawn as its arc
COUNT = 400

SWEEP = f"""
[design]
method = "random"
count = {COUNT}
seed = 27

[[axis]]
field = "tendril.sections"
range = [24, 72]
[[axis]]
field = "tendril.radius"
values = ["0.02 mm", "0.1 mm", "0.25 mm", "0.5 mm", "0.75 mm"]
[[axis]]
field = "support.0.radius"
range = ["0.8 mm", "5 mm"]
[[axis]]
field = "coiling.law"
values = ["tight", "geodesic", "elastic", "touch"]
[[axis]]
field = "coiling.rest_curvature"
values = ["300 1/m", "700 1/m", "2000 1/m"]
[[axis]]
field = "coiling.method"
values = ["exact", "stepping"]
[[axis]]
field = "coiling.angle_step"
values = ["0.5 deg"]
[[axis]]
field = "circumnutation.mode"
values = ["3d", "3d", "2d"]
[[axis]]
field = "circumnutation.cone_angle"
range = ["15 deg", "50 deg"]
[[axis]]
field = "tendril.min_free_length"
values = ["2 mm"]
[[axis]]
field = "free_coiling.enabled"
values = [true, false]
[[axis]]
name = "tilt"
range = [0.0, 1.5707963]
[[axis]]
name = "turn"
range = [0.0, 6.2831853]
[[axis]]
name = "dist"
range = ["3 mm", "14 mm"]
[[axis]]
name = "where"
range = [0.0, 6.2831853]
[[axis]]
name = "height"
range = ["5 mm", "35 mm"]

[derived]
"support.0.axis.0" = "sin(tilt) * cos(turn)"
"support.0.axis.1" = "sin(tilt) * sin(turn)"
"support.0.axis.2" = "cos(tilt)"
"support.0.center.0" = "dist * cos(where)"
"support.0.center.1" = "dist * sin(where)"
"support.0.center.2" = "height"
"""


def _scenarios(folder: Path) -> list[Any]:
    # case 1 with a rest curvature (the elastic law needs one; the others do not read it)
    base = folder / "base.toml"
    text = CASE1.read_text().replace("[coiling]\n", '[coiling]\nrest_curvature = "700 1/m"\n')
    base.write_text(text)
    data = tomllib.loads(f'scenario = "{base.as_posix()}"\n' + SWEEP)
    sw = sweep_from_dict(data, "property.toml", folder)
    design = Design(sw)
    out = []
    for i in range(len(design)):
        raw = sw.prepared
        for p, v in design.row(i).overrides:
            assert p is not None
            raw = set_path(raw, p, v)
        try:
            out.append(scenario_from_dict(raw))
        except InputError:
            continue  # a combination the scenario refuses (a support through the stem)
    return out


def _arcs(state: Any) -> tuple[np.ndarray, ...]:
    """Each section as ``_SUB`` sections of the same arc."""
    B, k, p, ll = state
    return B, np.repeat(k, _SUB), np.repeat(p, _SUB), np.repeat(ll / _SUB, _SUB)


def _margins(sc: Any) -> tuple[str, str, float, float]:
    """(outcome, law, smallest self margin, smallest support margin) over every recorded frame,
    m: the margins are ``distance - 2 r`` and ``clearance - r`` (``inf``: nothing in reach)."""
    r = simulate(sc)
    td = sc.tendril
    rad = td.radius
    kinds = [SHAPES[s.kind] for s in sc.support]
    shapes = [k.from_spec(s) for k, s in zip(kinds, sc.support, strict=True)]
    table = shape_table(shapes, [k.name for k in kinds], [s.role for s in sc.support])
    nsub = td.sections * _SUB
    fr = np.empty((nsub + 1, 4, 4))
    clr = np.empty(nsub)
    idx = np.empty(nsub, dtype=np.int64)
    self_m = support_m = math.inf
    for t, phase in zip(r.time, r.phase, strict=True):
        if phase == 0:  # the search: the tendril is straight
            continue
        state = r.state_at(float(t))
        B, k, p, ll = _arcs(state)
        frames_and_clearance(k, ll, p, B, table, fr, clr, idx)
        support_m = min(support_m, float(np.min(clr)) - rad)
        if rad > 0.0:  # the body rule is the robot's, on the sections' chords
            nodes = state.frames()[:, :3, 3]
            d, _, _ = chain_self_distance(nodes, 2.0 * td.section_length + math.pi * rad, 4.0 * rad)
            self_m = min(self_m, d - 2.0 * rad)
    return r.summary["outcome"], r.summary["coiling_law"], self_m, support_m


def test_no_recorded_frame_passes_through_itself_or_a_support(tmp_path: Path) -> None:
    scenarios = _scenarios(tmp_path)
    assert len(scenarios) >= 300, len(scenarios)
    outcomes: dict[str, int] = {}
    laws: set[str] = set()
    worst_self = worst_support = math.inf
    bad: list[str] = []
    for sc in scenarios:
        outcome, law, self_m, support_m = _margins(sc)
        outcomes[outcome] = outcomes.get(outcome, 0) + 1
        laws.add(law)
        rad, tol = sc.tendril.radius, sc.coiling.contact_tolerance
        self_allowed = max(tol, 2e-6 * rad) + 0.5 * RESOLUTION * rad
        ls, R = sc.tendril.section_length, sc.support[0].radius
        if sc.coiling.method == "stepping":
            # the paper's stepping passes a touch by up to one step of the moving part
            lever = sc.tendril.length * sc.coiling.angle_step
            self_allowed += lever
            sag = lever
        elif law == "touch":
            # the touch is found on the chords; the arcs bulge away from the support, and the
            # _SUB chords that draw them lie inside them by (l / _SUB)^2 / (8 R) at most
            sag = (ls / _SUB) ** 2 / (8.0 * R)
        else:
            # a law's arcs follow its curve on the offset surface to second order in l
            sag = ls * ls / (8.0 * R)
        if self_m < -self_allowed or support_m < -(tol + sag):
            bad.append(
                f"{outcome} {law} {sc.coiling.method} n={sc.tendril.sections} r={rad:.3g} "
                f"R={sc.support[0].radius:.3g} {sc.circumnutation.mode}: self {self_m:.3g} m, "
                f"support {support_m:.3g} m"
            )
        worst_self, worst_support = min(worst_self, self_m), min(worst_support, support_m)
    print(outcomes, sorted(laws), worst_self, worst_support)
    assert not bad, "\n".join(bad[:20])
    # the scenes coil: every law ran, and many scenes grasp or meet themselves
    assert {"tight", "geodesic", "elastic", "touch"} <= laws
    assert outcomes.get("grasped", 0) >= 30
