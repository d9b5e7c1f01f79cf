"""The engines agree, measured: the statics with Coulomb friction (``hinge =
"statics-friction"``) against MuJoCo on the scenes of ``validation/engines_agree.py``, and each
against the scene's reference derived by hand (its derivation is the reference function's
docstring there: the two-modulus springs from the wire's geometry, the masses lumped at the
elements' middles, moments about every hinge).

Tolerances (docs/robot.md, "Engines compared"): the same outcome; settled angles within 0.3 deg;
contact normal forces within 10 %; hold force within 15 %. The comparisons that fail on today's
engines are marked ``xfail(strict=True)`` with the measured numbers: an unexpected pass fails,
so that the mark is removed when the engines change.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mujoco")
pytest.importorskip("clarabel")

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
import engines_agree as ea

SCENES = ea.TEST_SCENES


@functools.cache
def row(name: str) -> ea.Row:
    """Both engines on scene ``name``, once per test session."""
    return ea.compare(name)


def _xfail(cases: dict[str, str]) -> list[object]:
    """The scenes, those of ``cases`` marked strict xfail with their reason."""
    return [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=cases[n])) if n in cases else n
        for n in SCENES
    ]


NO_UNDERPOWERED = (
    "MuJoCo's engine has no `underpowered` verdict: it ends the run by its own rules "
    "(measured: {mj}), where the statics says `underpowered` ({why})"
)
OUTCOME_FAILS = {
    "buckling": NO_UNDERPOWERED.format(
        mj="support_too_large, the module on its -17.001 deg stop", why="no stable upright balance"
    ),
    "chain": NO_UNDERPOWERED.format(
        mj="wrap_not_closed, the angles the same to 1e-13 deg",
        why="module 0 cannot turn to where module 1 would touch",
    ),
    "three_d": NO_UNDERPOWERED.format(
        mj="wrap_not_closed, the four angles the same to 1e-12 deg",
        why="module 0 cannot turn to where module 1 would touch",
    ),
    "table2": NO_UNDERPOWERED.format(
        mj="wrap_not_closed; angles within 0.11 deg", why="the table's band holds module 0"
    ),
}


@pytest.mark.parametrize("name", _xfail(OUTCOME_FAILS))
def test_the_same_outcome(name: str) -> None:
    r = row(name)
    assert r.readings["statics"].outcome == r.readings["mujoco"].outcome


@pytest.mark.parametrize("name", SCENES)
def test_the_settled_angles_agree_within_0_3_deg(name: str) -> None:
    r = row(name)
    assert r.numbers["angle"] <= ea.ANGLE_TOL, (r.readings["statics"], r.readings["mujoco"])


NORMAL_FAILS = {
    "contact2_mu": "a frictional contact sliding on the pole: the statics' periods do not "
    "converge (42 of them), its normal force 0.0073 N against MuJoCo's 0.0135 N (46 %)",
}


@pytest.mark.parametrize("name", _xfail(NORMAL_FAILS))
def test_the_contact_normal_forces_agree_within_10_percent(name: str) -> None:
    if name in ea.NO_NORMAL:
        # the table's force is compared with the weight by hand instead (MuJoCo only)
        r = row(name)
        assert r.checks["table_mujoco_ref"], r.numbers
        return
    r = row(name)
    assert r.numbers["normal"] <= ea.FORCE_TOL, (r.readings["statics"], r.readings["mujoco"])


@pytest.mark.parametrize("name", SCENES)
def test_the_hold_force_agrees_within_15_percent(name: str) -> None:
    r = row(name)
    hold = ea.hold_forces(r.readings)
    if hold is None:
        pytest.skip("neither engine's summary has grasp.hold_force yet (the statics with "
                    "friction is to report it); compared once both do")  # fmt: skip
    assert abs(hold[0] - hold[1]) <= ea.HOLD_TOL * max(abs(hold[0]), abs(hold[1]))


REFERENCE_FAILS = {
    ("buckling", "mujoco"): "MuJoCo ends `support_too_large` (no `underpowered` verdict); its "
    "angle is the hand's -17 deg stop (to 0.001 deg)",
    ("hinge_friction", "statics"): "1 period of the statics with friction did not converge "
    "(its notes say so), though the angle is the hand's to 3e-5 deg",
    ("contact2_mu", "statics"): "42 periods did not converge (a sliding frictional contact)",
}


@pytest.mark.parametrize(
    ("name", "engine"),
    [
        pytest.param(n, e, marks=pytest.mark.xfail(strict=True, reason=REFERENCE_FAILS[(n, e)]))
        if (n, e) in REFERENCE_FAILS
        else (n, e)
        for n in SCENES
        for e in ea.ENGINES
    ],
)
def test_each_engine_against_the_hand_reference(name: str, engine: str) -> None:
    r = row(name)
    rd = r.readings[engine]
    ref = r.reference
    # a period whose balance did not converge is no finding
    assert "unconverged" not in rd.notes, rd.notes
    if "angles" in ref:
        np.testing.assert_allclose(rd.angles, ref["angles"], rtol=0, atol=ea.ANGLE_TOL)
    if "normal" in ref and name not in ea.NO_NORMAL:
        big = np.abs(ref["normal"]) > 1e-6
        np.testing.assert_allclose(rd.normal[big], ref["normal"][big], rtol=ea.FORCE_TOL)
        assert np.all(np.abs(rd.normal[~big]) <= 1e-6)
    if ref.get("outcome"):
        assert rd.outcome == ref["outcome"]


def test_the_hand_references_are_the_documented_values() -> None:
    # the hand calculations on their own, against the values the docs and the issue give
    assert ea.K_A == pytest.approx(199.3, abs=0.1) and ea.K_M == pytest.approx(74.2, abs=0.1)
    free = ea.STROKE / ea.ARM * (ea.K_A - ea.K_M) / (ea.K_A + ea.K_M)
    assert np.degrees(free) == pytest.approx(15.286, abs=1e-3)  # docs/robot.md
    # the table: module 0 hot, mu 0.05, hinge 1 turns by "about +1.5 deg"
    r = row("table2")
    assert abs(float(r.reference["angles"][1, 0])) == pytest.approx(1.55, abs=0.01)
    # the buckling load of the upright module: 20.8 g (docs/robot.md)
    assert (ea.K_COLD / ea.G - ea.M_UP * 0.024) / 0.048 == pytest.approx(0.0208, rel=0.01)


def test_an_independent_mujoco_chain_on_the_table_agrees_with_the_hand_and_the_engines() -> None:
    # a MuJoCo model written by hand (not tendrilsim's export), each lumped mass on the table
    # under its own weight: hinge 1 turns against hinge 0 by the hand's 1.553 deg (measured: to
    # 1e-4 deg); hinge 0 stops 0.16 deg past the hand's band (9.643 against 9.480 deg: MuJoCo's
    # soft friction creeps), within the tolerance
    t0, t1 = ea.independent_table_chain(0.05)
    r = row("table2")
    ref = r.reference["angles"][:, 0]
    assert t1 == pytest.approx(-abs(ref[1]), abs=0.03)
    assert t0 == pytest.approx(abs(ref[0]), abs=ea.ANGLE_TOL)
    for e in ea.ENGINES:
        got = r.readings[e].angles[:, 0]
        assert abs(got[0]) == pytest.approx(t0, abs=ea.ANGLE_TOL)
        assert abs(got[1]) == pytest.approx(abs(t1), abs=0.03)
