"""The coiling laws (issue 9): convergence in n, uniform bending, the real grasp threshold,
no self-intersection, exact == stepping, the grasp criterion, the bounded pull force.

References are analytic (the helix on the offset cylinder, an independent ODE integration with
scipy, a hand calculation of the spring's force limit) or the paper's rules; every simulated
number is asserted together with its convergence in the number of sections.
"""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import tendrilsim
from tendrilsim.result import Result
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = tomllib.loads((EXAMPLES / "paper_case1_ideal.toml").read_text())
L, R = 50e-3, 1e-3  # case 1: tendril length, support radius


def run(mod: dict[str, Any] | None = None, **support: Any) -> Result:
    """Case 1 with dotted fields replaced (``{"tendril.radius": "0.1 mm"}``) and the support's
    fields replaced by keyword."""
    d = copy.deepcopy(CASE1)
    for key, value in (mod or {}).items():
        table, field = key.split(".")
        d[table][field] = value
    d["support"][0].update(support)
    return tendrilsim.simulate(scenario_from_dict(d))


def tilted(deg: float) -> dict[str, Any]:
    """A 1 mm support through (8, 8, 20) mm, its axis tilted ``deg`` from vertical in x-z."""
    b = math.radians(deg)
    return {"center": ["8 mm", "8 mm", "20 mm"], "axis": [math.sin(b), 0.0, math.cos(b)]}


def geodesic_turns(wrapped: float, alpha: float, a: float) -> float:
    """Turns of a helix of heading ``alpha`` on radius ``a`` over arc length ``wrapped``."""
    return wrapped * math.sin(alpha) / (2 * math.pi * a)


def tight_turns(wrapped: float, alpha0: float, a: float, alpha_t: float = math.pi / 2) -> float:
    """Turns of the tight law's curve, by an independent integration of its heading ODE
    ``dalpha/ds = sqrt(1 - sin^4 alpha) / a`` (up to ``alpha_t``), ``dpsi/ds = sin alpha / a``."""

    def f(s: float, y: np.ndarray) -> list[float]:
        al = min(y[0], alpha_t)
        da = math.sqrt(max(1 - math.sin(al) ** 4, 0.0)) / a if al < alpha_t else 0.0
        return [da, math.sin(al) / a]

    sol = solve_ivp(f, (0, wrapped), [alpha0, 0.0], rtol=1e-11, atol=1e-13)
    return float(sol.y[1, -1] / (2 * math.pi))


def seg_dist(P0: np.ndarray, P1: np.ndarray, Q0: np.ndarray, Q1: np.ndarray) -> np.ndarray:
    """Closest distance between every segment P0P1 (N, 3) and every Q0Q1 (M, 3): (N, M).

    Minimises over a fine grid of both parameters and then the clamped two-step projection,
    which is exact for segments (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1 = (P1 - P0)[:, None, :]
    d2 = (Q1 - Q0)[None, :, :]
    r = P0[:, None, :] - Q0[None, :, :]
    a = (d1 * d1).sum(-1)
    e = (d2 * d2).sum(-1)
    f = (d2 * r).sum(-1)
    c = (d1 * r).sum(-1)
    b = (d1 * d2).sum(-1)
    den = a * e - b * b
    s = np.where(den > 1e-30, np.clip((b * f - c * e) / np.where(den > 1e-30, den, 1), 0, 1), 0)
    t = np.clip((b * s + f) / e, 0, 1)
    s = np.clip((b * t - c) / a, 0, 1)
    t = np.clip((b * s + f) / e, 0, 1)
    dv = r + d1 * s[..., None] - d2 * t[..., None]
    return np.sqrt((dv * dv).sum(-1))


def self_distance(res: Result) -> float:
    """Smallest distance between the centre lines of coiled chords more than half a turn apart."""
    s = res.summary
    sup = s["supports"][s["support"]["index"]]
    c, ax = np.array(sup["center"]), np.array(sup["axis"])
    frames = res.frames_at(res.fc_start if res.fc_sections else s["duration"])
    b = s["first_contact"]["section"] + 1
    P = frames[b:, :3, 3]
    e1 = np.cross(ax, [1.0, 0, 0]) if abs(ax[0]) < 0.9 else np.cross(ax, [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)
    Q = P - c
    ang = np.unwrap(np.arctan2(Q @ e2, Q @ e1))
    mid = 0.5 * (ang[1:] + ang[:-1])
    D = seg_dist(P[:-1], P[1:], P[:-1], P[1:])
    far = np.abs(mid[:, None] - mid[None, :]) > math.pi
    return float(D[far].min()) if far.any() else math.inf


# -------------------------------------------------------------------------------------------------
# convergence in the number of sections, against the analytic curve


@pytest.mark.parametrize("law", ["geodesic", "tight"])
@pytest.mark.parametrize("support", [{}, tilted(60)], ids=["case1", "tilt60"])
def test_coils_converge_in_n(law: str, support: dict[str, Any]) -> None:
    coils = {}
    for n in (100, 400, 800, 3200):
        res = run({"tendril.sections": n, "coiling.law": law}, **support)
        assert res.outcome == "grasped", n
        coils[n] = res.summary["coils"]
    ref = coils[3200]
    err = {n: abs(coils[n] / ref - 1) for n in (100, 400, 800)}
    assert err[100] < 0.02  # the target: n = 100 within 2 % of n = 3200
    # measured (docs/scenario.md): 0.1-0.9 % at n = 100, 0.01-0.03 % at 400, < 0.01 % at 800
    assert err[400] < err[100] / 3 + 1e-4 and err[800] < 1e-3


def test_case1_geodesic_is_the_helix_of_the_arrival_angle() -> None:
    res = run({"tendril.sections": 3200, "coiling.law": "geodesic"})
    s = res.summary
    wrapped = L - s["first_contact"]["arclength"]  # the wrap reaches the tip
    assert s["wrapped_length"] == pytest.approx(wrapped, rel=1e-12)
    # DESIGN.md: the 35 deg arrival gives 25.41 mm -> 2.32 turns on the 1 mm offset cylinder
    assert wrapped == pytest.approx(25.41e-3, abs=0.01e-3)
    assert s["coils"] == pytest.approx(geodesic_turns(wrapped, math.radians(35), R), rel=1e-3)


def test_case1_tight_is_the_independent_ode() -> None:
    res = run({"tendril.sections": 3200, "coiling.law": "tight"})
    s = res.summary
    wrapped = L - s["first_contact"]["arclength"]
    ref = tight_turns(wrapped, math.radians(35), R)
    assert ref == pytest.approx(4.01, abs=0.01)  # the paper's "four coils", as turns
    assert s["coils"] == pytest.approx(ref, rel=2e-3)
    # and wrapped length / circumference, the paper's own count, is 4.04 for every law
    assert s["wrapped_circumferences"] == pytest.approx(wrapped / (2 * math.pi * R), rel=1e-12)


# -------------------------------------------------------------------------------------------------
# uniform bending, and the real grasp threshold


@pytest.mark.parametrize(
    ("law", "expected"),
    [
        ("geodesic", 0.5e-3 * math.sin(math.radians(35)) ** 2 / R),  # l sin^2(alpha) / a
        ("tight", 0.5e-3 / R),  # l / a
    ],
)
def test_bending_per_section_is_uniform_along_the_wrap(law: str, expected: float) -> None:
    res = run({"coiling.law": law})
    b = res.summary["first_contact"]["section"] + 1
    theta = res.curvature[b:] * res.section_length[b:]
    # the first three sections land the straight tendril on the surface (docs/scenario.md);
    # from then on every section bends by the law's angle within 10 %
    assert np.all(np.abs(theta[3:] / expected - 1) < 0.10)
    assert res.summary["bending"]["law_median"] == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("law", ["geodesic", "tight"])
def test_smallest_support_grasped_is_the_too_thin_rule(law: str) -> None:
    rule = 0.5e-3 / math.radians(60)  # l / limit = 0.477 mm
    above = run({"coiling.law": law, "free_coiling.enabled": False}, radius=f"{1.05 * rule} m")
    below = run({"coiling.law": law, "free_coiling.enabled": False}, radius=f"{0.95 * rule} m")
    assert above.outcome == "grasped"
    assert below.outcome == "too_thin"
    # every coiled section stays under the limit angle
    assert np.nanmax(above.curvature * above.section_length) <= math.radians(60) + 1e-12


def test_the_touch_law_keeps_its_artifact() -> None:
    # the first simulator's scheme (law = "touch") bends every other section twice as much, so a
    # 0.9 mm support (1.9 x the rule) reaches the limit: the reason for the laws
    res = run({"coiling.law": "touch", "free_coiling.enabled": False}, radius="0.9 mm")
    assert res.outcome == "limit_reached"
    assert run({"free_coiling.enabled": False}, radius="0.9 mm").outcome == "grasped"


# -------------------------------------------------------------------------------------------------
# self-contact


@pytest.mark.parametrize("law", ["geodesic", "tight"])
def test_a_thick_tendril_never_passes_through_itself(law: str) -> None:
    # the case: radius 0.3 mm, where the first simulator's chords 83 and 99 were 0.056 mm
    # apart; a steep arrival (tilt 80) makes the geodesic clamp to the tight heading
    for support in ({}, tilted(80)):
        for n in (100, 400):
            res = run(
                {"tendril.radius": "0.3 mm", "tendril.sections": n, "coiling.law": law}, **support
            )
            assert res.outcome == "grasped"
            assert self_distance(res) >= 2 * 0.3e-3 * (1 - 1e-6)


def test_tight_turns_lie_side_by_side() -> None:
    res = run({"tendril.radius": "0.3 mm", "tendril.sections": 400, "coiling.law": "tight"})
    # adjacent turns touch: the closest distance between centre lines is the diameter
    assert self_distance(res) == pytest.approx(0.6e-3, rel=2e-3)


def test_planar_coil_stacks_turn_on_turn() -> None:
    mod = {
        "circumnutation.mode": "2d",
        "circumnutation.cone_angle": "40 deg",
        "tendril.radius": "0.3 mm",
        "coiling.law": "tight",
    }
    res = run(mod, center=["15 mm", "0 mm", "20 mm"], axis=[0, 1, 0], radius="2 mm")
    np.testing.assert_allclose(res.final_frames()[:, 1, 3], 0.0, atol=1e-12)
    # in a plane the second turn lies on the first (radius + 2 r per turn: the spiral) ...
    b = res.summary["first_contact"]["section"] + 1
    P = res.frames_at(res.summary["duration"])[b + 1 :, :3, 3]
    from tendrilsim.geometry import chain_self_distance

    d, _, _ = chain_self_distance(P, math.pi * 2.3e-3, 2e-3)
    assert d >= 0.6e-3 * (1 - 1e-6)
    # ... but its straight rest, turned by the coiling front, meets the tendril's own incoming
    # stem after about half a turn (docs/robot.md: the robot's links stop there too); the coiling
    # stops there, short of passing through, and the outcome says where
    assert res.outcome == "self_contact"
    assert 0.4 < res.summary["coils"] < 1.0
    assert "met its own stem" in res.summary["outcome_meaning"]
    nodes = res.frames_at(res.summary["duration"])[:, :3, 3]
    d, _, _ = chain_self_distance(nodes, 2 * 0.5e-3 + math.pi * 0.3e-3, 2e-3)
    assert d >= 0.6e-3 - 1e-9
    thin = run({**mod, "tendril.radius": "0 mm"}, center=["15 mm", "0 mm", "20 mm"],
               axis=[0, 1, 0], radius="2 mm")  # fmt: skip
    assert thin.outcome == "grasped"


# -------------------------------------------------------------------------------------------------
# exact and stepping agree


@pytest.mark.parametrize("tilt", [0, 30, 45, 60, 70, 80])
def test_stepping_agrees_with_exact_over_tilts(tilt: int) -> None:
    support = {} if tilt == 0 else tilted(tilt)
    ex = run({}, **support).summary
    st = run({"coiling.method": "stepping"}, **support).summary  # the default 0.1 deg step
    assert ex["outcome"] == st["outcome"]
    assert ex["contact_sections"] == st["contact_sections"]
    assert st["coils"] == pytest.approx(ex["coils"], rel=0.01)


def test_stepping_converges_as_the_step_shrinks() -> None:
    # the steps find the step in which the tendril first touches; the time is then refined
    # inside that step, so every step size gives the exact coil to the refinement's tolerance
    support = tilted(60)
    ex = run({}, **support).summary["coils"]
    for step in ("1 deg", "0.1 deg", "0.01 deg"):
        st = run({"coiling.method": "stepping", "coiling.angle_step": step}, **support).summary
        assert st["coils"] == pytest.approx(ex, rel=1e-5)


# -------------------------------------------------------------------------------------------------
# invariances


def test_rotating_the_scene_about_the_stem_changes_nothing() -> None:
    base = run().summary
    # the support rotated by 90 deg about z and the search started 90 deg later
    rot = run({"circumnutation.start_azimuth": "90 deg"}, center=["-10 mm", "10 mm", "0 mm"])
    assert rot.summary["coils"] == pytest.approx(base["coils"], rel=1e-9)
    assert rot.summary["contact_sections"] == base["contact_sections"]


def test_a_mirrored_scene_mirrors_the_coil() -> None:
    base = run().summary
    # mirror in the x-z plane: the support at y -> -y, the search turning the other way
    mir = run({"circumnutation.direction": "cw"}, center=["10 mm", "-10 mm", "0 mm"]).summary
    assert mir["coils"] == pytest.approx(base["coils"], rel=1e-9)
    assert mir["first_contact"]["point"][1] == pytest.approx(-base["first_contact"]["point"][1])


def test_scaling_every_length_keeps_the_turns() -> None:
    base = run({"tendril.radius": "0.1 mm", "coiling.law": "tight"}).summary
    d = copy.deepcopy(CASE1)
    d["tendril"].update(length="100 mm", max_support_diameter="35 mm", radius="0.2 mm")
    d["free_coiling"].update(wire_diameter="3 mm", coil_diameter="10 mm")
    d["coiling"]["law"] = "tight"
    d["support"][0].update(center=["20 mm", "20 mm", "0 mm"], radius="2 mm", length="400 mm")
    twice = tendrilsim.simulate(scenario_from_dict(d)).summary
    # to the root finder's absolute tolerance (1 nm, not scaled)
    assert twice["coils"] == pytest.approx(base["coils"], rel=1e-6)
    assert twice["wrapped_length"] == pytest.approx(2 * base["wrapped_length"], rel=1e-6)


# -------------------------------------------------------------------------------------------------
# when a wrap holds


def test_a_fraction_of_a_turn_is_a_short_wrap() -> None:
    # tilt 45: the contact comes near the tip and the wrap makes 0.05 turns
    res = run({}, **tilted(45))
    assert res.outcome == "short_wrap"
    assert res.summary["coils"] < 1.0
    assert res.summary["free_coiling"]["done"] is False
    held = run({"coiling.min_turns": 0.0}, **tilted(45))
    assert held.outcome == "grasped"


def test_a_coil_that_runs_off_a_short_support_stops_at_its_end() -> None:
    # a 6 mm long support: the geodesic coil climbs 8.97 mm per turn, so it leaves it after ~0.4
    # turns
    res = run(
        {"coiling.min_turns": 0.0, "coiling.law": "geodesic"},
        length="6 mm",
        center=["10 mm", "10 mm", "20 mm"],
    )
    kinds = [e["kind"] for e in res.summary["events"]]
    assert "off_end" in kinds
    assert res.summary["coils"] < 1.0


# -------------------------------------------------------------------------------------------------
# the free-coiling pull force


def test_pull_force_is_bounded_by_the_wire() -> None:
    res = run({"free_coiling.shear_modulus": "30 GPa"})
    fc = res.summary["free_coiling"]
    d, D, G = 1.5e-3, 5e-3, 30e9
    l0, l1 = fc["l0"], fc["l1"]
    K = G * math.pi * d**4 / (8 * D**2 * l0)  # Eq. (2)
    assert fc["pull_force_linear"] == pytest.approx(K * (l0 - l1), rel=1e-12)
    assert fc["pull_force_linear"] > 2000  # the linear law's kilonewtons (issue: ~2.1 kN)
    # hand calculation: C = 10/3, Wahl K_W = (4C-1)/(4C-4) + 0.615/C = 1.5060; tau = 172 MPa
    C = D / d
    kw = (4 * C - 1) / (4 * C - 4) + 0.615 / C
    assert kw == pytest.approx(1.5060, abs=1e-4)
    f_max = math.pi * d**3 * 172e6 / (8 * D * kw)
    assert f_max == pytest.approx(30.27, abs=0.01)
    assert fc["pull_force"] == pytest.approx(f_max, rel=1e-12)
    assert fc["pull_force_limited_by"] == "allowed_shear_stress"
    # work: the force holds at F_max until the stretch is F_max / K, then falls linearly
    xe = f_max / K
    assert fc["pull_work"] == pytest.approx(f_max * (l0 - l1 - xe) + 0.5 * K * xe**2, rel=1e-12)


def test_a_soft_spring_stays_linear() -> None:
    res = run({"free_coiling.shear_modulus": "1 MPa"})
    fc = res.summary["free_coiling"]
    assert fc["pull_force_limited_by"] == "linear"
    assert fc["pull_force"] == pytest.approx(fc["pull_force_linear"], rel=1e-12)


def test_the_touch_law_stops_short_of_itself_and_says_so() -> None:
    # the first simulator's finding: radius 0.3 mm, its chords 83 and 99 0.056 mm apart at the
    # end; now the coiling stops where the body would first pass through itself
    res = run({"tendril.radius": "0.3 mm", "coiling.law": "touch"})
    assert res.outcome == "self_contact"
    assert "stopped bending" in res.summary["outcome_meaning"]
    from tendrilsim.geometry import chain_self_distance

    nodes = res.frames_at(res.summary["duration"])[:, :3, 3]
    d, _, _ = chain_self_distance(nodes, 2 * 0.5e-3 + math.pi * 0.3e-3, 2e-3)
    assert d >= 0.6e-3 - 1e-9
    for law in ("geodesic", "tight"):
        ok = run({"tendril.radius": "0.3 mm", "coiling.law": law})
        assert ok.outcome == "grasped"
        d = ok.summary["self_distance"]
        assert d is None or d >= 0.6e-3 * (1 - 1e-6)


def test_chain_self_distance_against_brute_force() -> None:
    from tendrilsim.geometry import chain_self_distance

    rng = np.random.default_rng(7)
    P = np.cumsum(rng.normal(size=(60, 3)) * 0.1, axis=0)
    d, i, j = chain_self_distance(P, 0.5, 10.0)
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
    D = seg_dist(P[:-1], P[1:], P[:-1], P[1:])
    far = (s[None, :-1] - s[1:, None]) >= 0.5  # start of the later minus end of the earlier
    assert d == pytest.approx(D[far].min(), abs=1e-12)
    assert far[i, j] and D[i, j] == pytest.approx(d, abs=1e-12)


def test_a_python_reflex_coils_like_the_compiled_one() -> None:
    # a controller registered in Python that does what the reflex does goes through the same law
    from tendrilsim.behaviour.control import CONTROLLERS, Bend, Contact, ControllerBase

    class PyReflex(ControllerBase):
        def reset(self, units: int) -> None:
            self.units = units

        def on_contact(self, contact: Contact) -> list[Bend]:
            return [] if contact.unit + 1 >= self.units else [Bend(contact.unit + 1)]

    if "py-reflex-test" not in CONTROLLERS:
        CONTROLLERS.add("py-reflex-test", PyReflex)
    for law in ("geodesic", "tight"):
        ref = run({"coiling.law": law}).summary
        py = run({"coiling.law": law, "coiling.controller": "py-reflex-test"}).summary
        assert py["outcome"] == ref["outcome"] == "grasped"
        assert py["contact_sections"] == ref["contact_sections"]
        assert py["coils"] == pytest.approx(ref["coils"], rel=1e-12)
