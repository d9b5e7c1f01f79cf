"""The simulator: the paper's cases, every outcome, the two methods, invariants, save/load."""

from __future__ import annotations

import copy
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tendrilsim
from tendrilsim.geometry import Cylinder
from tendrilsim.kinematics import chain_frames
from tendrilsim.result import Result
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = tomllib.loads((EXAMPLES / "paper_case1_ideal.toml").read_text())


def scenario(mod: dict[str, Any] | None = None, support: list[dict[str, Any]] | None = None) -> Any:
    """Case 1 with fields replaced (``{"tendril.radius": "0.1 mm"}``) and/or other supports."""
    d = copy.deepcopy(CASE1)
    for key, value in (mod or {}).items():
        table, field = key.split(".")
        d[table][field] = value
    if support is not None:
        d["support"] = support
    return scenario_from_dict(d)


def cyl(
    center: list[Any], radius: Any, axis: tuple[float, ...] = (0, 0, 1), **kw: Any
) -> list[dict[str, Any]]:
    return [dict(kind="cylinder", center=center, axis=list(axis), radius=radius, **kw)]


def run(mod: dict[str, Any] | None = None, support: list[dict[str, Any]] | None = None) -> Result:
    return tendrilsim.simulate(scenario(mod, support))


def assert_no_penetration(r: Result, radius: float = 0.0) -> None:
    """No chord inside the support's offset surface, but for a coiled arc's chord: the geodesic
    and tight laws lay each coiled section's arc on the surface, so its chord dips inside by the
    arc's sagitta ``(l / theta)(1 - cos(theta / 2))`` (docs/scenario.md)."""
    theta = r.curvature * r.section_length
    sag = np.where(theta > 0, r.section_length * (1 - np.cos(theta / 2)) / np.where(
        theta > 0, theta, 1), 0.0)  # fmt: skip
    coiled = np.isfinite(r.bend_start)
    allowed = np.where(coiled, radius - 1.01 * sag - 1e-12, radius - 1e-12)
    assert np.all(r.final_clearance >= allowed)


@pytest.fixture(scope="module")
def case1() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))


# -------------------------------------------------------------------------------------------------
# the paper's cases


def test_case1_grasps_like_the_paper(case1: Result) -> None:
    s = case1.summary
    assert s["outcome"] == "grasped"
    # paper 3.4.1: "hits the cylindrical support at about half of its length of 23 mm"
    assert 20e-3 <= s["first_contact"]["arclength"] <= 26e-3
    # paper: "It creates, in this case, four coils": wrapped length / circumference 3.3 .. 4.6
    assert 3.3 <= s["wrapped_circumferences"] <= 4.6
    assert s["wrapped_circumferences"] == pytest.approx(
        s["wrapped_length"] / (2 * math.pi * 1e-3), rel=1e-12
    )
    assert 1.0 < s["coils"] < s["wrapped_circumferences"]  # a helix turns less than it wraps
    assert s["contact_sections"][-1] == 99


def test_case1_free_coiling_numbers_from_eq10(case1: Result) -> None:
    f = case1.summary["free_coiling"]
    l0 = case1.summary["first_contact"]["arclength"]
    # Eq. (10) by hand: n_c = l0 / (pi D), l1 = c1 n_c d_t, D = 5 mm, d_t = 1.5 mm, c1 = 1
    n_c = l0 / (math.pi * 5e-3)
    assert f["l0"] == pytest.approx(l0)
    assert f["n_c"] == pytest.approx(n_c, rel=1e-12)
    assert f["l1"] == pytest.approx(1.5e-3 * n_c, rel=1e-12)
    assert f["pull_distance"] == pytest.approx(l0 - 1.5e-3 * n_c, rel=1e-12)
    # paper: the stem is pulled by about 20 mm
    assert 18e-3 < f["pull_distance"] < 24e-3
    # the stem moved by the pull distance toward the (fixed) grasp point
    stem = case1.stem_position
    assert np.linalg.norm(stem[-1] - stem[0]) == pytest.approx(f["pull_distance"], rel=1e-12)
    first = np.array(case1.summary["first_contact"]["point"])
    frames = case1.final_frames()
    assert np.linalg.norm(first - frames[0, :3, 3]) == pytest.approx(f["l1"], rel=1e-9)


def test_case1_first_contact_against_brute_force(case1: Result) -> None:
    # Independent reference: sample the cone sweep finely with the geometry's clearance.
    c = Cylinder([10e-3, 10e-3, 0], [0, 0, 1], 1e-3, 0.2)
    alpha = math.radians(35)
    t = np.linspace(0, 10, 200_001)  # 60 s per turn: 5e-5 s steps
    psi = 2 * math.pi * t / 60
    d = np.stack(
        [
            np.sin(alpha) * np.cos(psi),
            np.sin(alpha) * np.sin(psi),
            np.full_like(psi, math.cos(alpha)),
        ],
        1,
    )
    clr = c.clearance(np.zeros_like(d), 0.05 * d)
    t_ref = t[np.argmax(clr <= 0)]
    assert case1.summary["first_contact"]["time"] == pytest.approx(t_ref, abs=1e-4)


def test_case2_hits_and_stops() -> None:
    r = tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case2.toml"))
    s = r.summary
    assert s["outcome"] == "slipped"
    assert s["support"]["diameter"] > 17.5e-3
    assert [e["kind"] for e in s["events"]][-2:] == ["contact", "slip"]
    assert s["free_coiling"]["done"] is False
    assert np.all(np.isnan(r.bend_start))  # nothing bent


# -------------------------------------------------------------------------------------------------
# methods agree


@pytest.mark.parametrize(
    ("mod", "support", "step"),
    [
        ({}, None, "0.1 deg"),  # the paper's case 1
        ({}, cyl(["10 mm", "10 mm", "25 mm"], "1 mm", (1, -1, 1)), "0.1 deg"),
        # a planar wrap accumulates the steps' overshoot: 0.1 deg gives coils within 1.1 % and
        # loses every third section from the contact set; 0.001 deg agrees (docs/scenario.md)
        (
            {"circumnutation.mode": "2d", "circumnutation.cone_angle": "40 deg"},
            cyl(["15 mm", "0 mm", "20 mm"], "2 mm", (0, 1, 0)),
            "0.001 deg",
        ),
    ],
)
def test_stepping_agrees_with_exact(mod: dict[str, Any], support: Any, step: str) -> None:
    ex = run({**mod, "coiling.method": "exact"}, support).summary
    st = run({**mod, "coiling.method": "stepping", "coiling.angle_step": step}, support).summary
    assert ex["outcome"] == st["outcome"]
    assert ex["first_contact"]["section"] == st["first_contact"]["section"]
    assert ex["contact_sections"] == st["contact_sections"]
    if ex["coils"] is not None:
        assert st["coils"] == pytest.approx(ex["coils"], rel=0.01)


def test_exact_search_and_coiling_touch_without_penetrating(case1: Result) -> None:
    tol = 1e-9  # coiling.contact_tolerance
    fc = case1.summary["first_contact"]
    assert 0.0 <= fc["clearance"] <= tol
    assert_no_penetration(case1)
    clr = case1.final_clearance
    assert np.all(clr[case1.summary["contact_sections"]] <= case1.summary["report_tolerance"])
    # every coiled section after the landing (docs/scenario.md) is reported as touching
    b = fc["section"] + 1
    assert set(range(b + 3, 100)) <= set(case1.summary["contact_sections"])


def test_touch_law_stops_each_section_at_the_touch() -> None:
    r = run({"coiling.law": "touch"})
    clr = r.final_clearance
    assert clr.min() >= 0.0
    touched = [e["section"] for e in r.summary["events"] if e["kind"] == "coil_contact"]
    assert np.all(clr[touched] <= 1e-9 * 1.01)


# -------------------------------------------------------------------------------------------------
# every outcome


def test_too_thin() -> None:
    # smallest coilable radius: 0.5 mm / (pi/3) = 0.477 mm; a 0.3 mm support is too thin
    r = run({}, cyl(["10 mm", "10 mm", "0 mm"], "0.3 mm"))
    assert r.outcome == "too_thin"
    assert r.summary["min_coilable_radius"] == pytest.approx(0.5e-3 / (math.pi / 3))


def test_too_close() -> None:
    r = run({}, cyl(["5 mm", "5 mm", "0 mm"], "1 mm"))
    assert r.outcome == "too_close"
    assert r.summary["first_contact"]["arclength"] < 15e-3  # l_min = 30 % of 50 mm


def test_limit_reached() -> None:
    # the geodesic and tight laws bend by at most l / R, within the limit whenever the too_thin
    # rule lets them start (tests/test_coiling_laws.py); the touch law can reach the limit
    r = run(
        {"tendril.limit_angle": "10 deg", "coiling.law": "touch"},
        cyl(["10 mm", "10 mm", "0 mm"], "3 mm"),
    )
    assert r.outcome == "limit_reached"
    last = int(np.nanargmax(r.bend_end))
    assert r.curvature[last] * 0.5e-3 == pytest.approx(math.radians(10))
    assert np.all(np.isnan(r.bend_start[last + 1 :]))


def test_not_found() -> None:
    r = run({}, cyl(["100 mm", "0 mm", "0 mm"], "1 mm"))
    assert r.outcome == "not_found"
    assert r.summary["duration"] == pytest.approx(3 * 60)
    assert r.summary["first_contact"] is None


def test_support_behind_the_stem() -> None:
    r = run({}, cyl(["10 mm", "0 mm", "-60 mm"], "1 mm", (0, 1, 0), length="20 mm"))
    assert r.outcome == "not_found"


def test_support_through_the_stem_is_refused() -> None:
    from tendrilsim.errors import InputError

    # the stem (origin) is 1 mm inside a 1 mm cylinder through it (its axis): depth 1 mm
    with pytest.raises(InputError, match=r"support\[0\].*goes through the stem.*1 mm inside"):
        scenario({}, cyl(["0 mm", "0 mm", "0 mm"], "1 mm", (1, 0, 0)))


def test_start_inside_a_support_is_refused() -> None:
    from tendrilsim.errors import InputError

    # case 1 started at azimuth 45 deg: the straight tendril's axis passes through the support's
    # axis (at (10, 10) mm, radius 1 mm), so it goes 1 mm deep into it (issue 9, point 5)
    with pytest.raises(InputError, match=r"support\[0\].*t = 0 goes 1 mm deep"):
        scenario({"circumnutation.start_azimuth": "45 deg"})
    # a 20 mm thick tendril at azimuth 0: the support's axis is 10 sqrt(2) mm from the stem, so
    # the stem is within the tendril's radius of it: 20 - (10 sqrt(2) - 1) = 6.858 mm deep
    with pytest.raises(InputError, match=r"goes through the stem.*depth 6\.858 mm"):
        scenario({"tendril.radius": "20 mm"})


def test_obstacle_stops_the_motion() -> None:
    r = run({}, [dict(kind="sphere", center=["10 mm", "10 mm", "25 mm"], radius="3 mm")])
    assert r.outcome == "obstructed"
    assert r.summary["contact_sections"] == []


def test_contact_at_the_last_section() -> None:
    R = 1e-3
    d = 50e-3 * math.sin(math.radians(35)) + R - 1e-6  # the tip just reaches it
    r = run(
        {"circumnutation.start_azimuth": "-30 deg"},
        cyl([d * math.cos(0.2), d * math.sin(0.2), 0], R),
    )
    assert r.outcome == "tip_contact"
    assert r.summary["first_contact"]["section"] == 99


def test_contact_at_the_first_section() -> None:
    # a cylinder (axis y) tangent to the straight tendril at 0.25 mm of arc length, at t = 0
    a = math.radians(35)
    u = np.array([math.sin(a), 0, math.cos(a)])
    nrm = np.array([math.cos(a), 0, -math.sin(a)])
    R = 2e-3
    center = 0.25e-3 * u + (R + 1e-10) * nrm
    r = run({"tendril.min_free_length": "0 mm"}, cyl(list(center), R, (0, 1, 0)))
    fc = r.summary["first_contact"]
    assert fc["section"] == 0
    assert fc["arclength"] == pytest.approx(0.25e-3, abs=1e-6)
    assert fc["time"] == 0.0
    assert r.outcome in ("grasped", "limit_reached")
    assert not np.isnan(r.bend_start[1])  # coiling started at section 1


def test_tangent_contact_is_found() -> None:
    # 2d sweep of amplitude A: at the extreme tilt the tendril is tangent to a cylinder (axis y)
    A = math.radians(30)
    u = np.array([math.sin(A), 0, math.cos(A)])
    nrm = np.array([math.cos(A), 0, -math.sin(A)])
    R = 2e-3
    center = 30e-3 * u + R * nrm  # tangent at 30 mm of arc length
    r = run(
        {"circumnutation.mode": "2d", "circumnutation.cone_angle": "30 deg"},
        cyl(list(center), R, (0, 1, 0)),
    )
    fc = r.summary["first_contact"]
    assert fc is not None
    # touching means clearance <= contact_tolerance (1 nm); near the extreme tilt the clearance
    # grows as s A (w dt)^2 / 2 (s = 30 mm, A = pi/6, w = 2 pi / 60 s): 1 nm at dt ~ 3.4 ms
    assert fc["time"] == pytest.approx(60 / 4, abs=5e-3)  # the extreme of sin at a quarter period
    assert 0.0 <= fc["clearance"] <= 1e-9
    assert fc["arclength"] == pytest.approx(30e-3, abs=1e-4)


@pytest.mark.parametrize("axis", [(1, -1, 0), (1, -1, 1), (0, 1, 0)])
def test_horizontal_and_inclined_supports_never_penetrated(axis: tuple[int, ...]) -> None:
    # start pointing away, so that the search sweeps into the support
    r = run(
        {"circumnutation.start_azimuth": "180 deg"}, cyl(["10 mm", "10 mm", "25 mm"], "2 mm", axis)
    )
    assert r.summary["first_contact"] is not None
    assert r.summary["first_contact"]["clearance"] >= 0.0
    assert_no_penetration(r)
    if r.outcome == "grasped":
        assert r.summary["coils"] > 0.5


def test_inclined_support_grasped() -> None:
    r = run({}, cyl(["10 mm", "10 mm", "25 mm"], "1 mm", (1, -1, 1)))
    assert r.outcome == "grasped"
    assert r.summary["coils"] > 2


def test_2d_mode_stays_in_the_plane() -> None:
    r = run(
        {"circumnutation.mode": "2d", "circumnutation.cone_angle": "40 deg"},
        cyl(["15 mm", "0 mm", "20 mm"], "2 mm", (0, 1, 0)),
    )
    assert r.summary["first_contact"] is not None
    np.testing.assert_allclose(r.final_frames()[:, 1, 3], 0.0, atol=1e-15)
    assert set(np.round(np.mod(r.phi[np.isfinite(r.bend_start)], 2 * np.pi), 12)) <= {
        0.0,
        round(np.pi, 12),
    }


def test_thick_tendril_keeps_its_radius_off_the_support() -> None:
    r = run({"tendril.radius": "0.2 mm"})
    assert r.outcome == "grasped"
    assert_no_penetration(r, 0.2e-3)


# -------------------------------------------------------------------------------------------------
# results


def test_final_shape_rebuilds_with_chain_frames(case1: Result) -> None:
    fin = case1.summary["final"]
    frames = chain_frames(
        fin["curvature"], fin["length"], fin["phi"], np.array(fin["base_transform"])
    )
    np.testing.assert_allclose(frames, case1.frames_at(case1.summary["duration"]), atol=1e-15)
    np.testing.assert_allclose(frames[-1, :3, 3], case1.tip_position[-1], atol=1e-15)


def test_save_load_round_trip(case1: Result, tmp_path: Path) -> None:
    out = case1.save(tmp_path / "run")
    back = tendrilsim.load_result(out)
    assert back.summary == tendrilsim.load_result(out).summary
    assert back.summary["outcome"] == case1.summary["outcome"]
    for name in (
        "time",
        "phase",
        "base_transform",
        "tip_position",
        "curvature",
        "phi",
        "bend_start",
    ):
        np.testing.assert_array_equal(getattr(back, name), getattr(case1, name))
    assert [(e.time, e.kind, e.section, e.support) for e in back.events] == [
        (e.time, e.kind, e.section, e.support) for e in case1.events
    ]
    np.testing.assert_array_equal([e.point for e in back.events], [e.point for e in case1.events])
    t = 0.5 * case1.summary["duration"]
    np.testing.assert_array_equal(back.frames_at(t), case1.frames_at(t))
    # opens without tendrilsim
    data = np.load(out / "result.npz")
    assert int(data["format_version"]) == 2
    assert "curvature" in data["units"].item()
    # the circumnutation law by name (examples/paper_case1_ideal.toml: 3d, 35 deg, 60 s, ccw)
    law = json.loads(data["search_law"].item())
    assert law["mode"] == "3d" and law["direction"] == 1.0
    assert law["cone_angle"] == pytest.approx(math.radians(35)) and law["period"] == 60.0
    assert back.search == case1.search and back.growth == case1.growth


def test_format_1_results_still_load(case1: Result, tmp_path: Path) -> None:
    """A result written by format 1 (positional ``search_params``) loads with the same law."""
    out = case1.save(tmp_path / "run")
    arrays = dict(np.load(out / "result.npz"))
    law, g = case1.search, case1.growth
    arrays["search_params"] = np.array(
        [0.0, law.cone_angle, law.cone_growth, law.period, law.start_azimuth, law.direction,  # type: ignore[attr-defined]
         g.rate, g.initial, g.maximum]
    )  # fmt: skip
    del arrays["search_law"], arrays["growth"]
    arrays["format_version"] = np.int64(1)
    np.savez(out / "result.npz", **arrays)
    back = tendrilsim.load_result(out)
    assert back.search == case1.search and back.growth == case1.growth
    np.testing.assert_array_equal(back.frames_at(3.0), case1.frames_at(3.0))


def test_state_at_follows_the_phases(case1: Result) -> None:
    # during the search the tendril is straight and sweeps the cone
    base, k, _, _ = case1.state_at(3.0)
    assert np.all(k == 0)
    assert math.degrees(math.acos(base[2, 2])) == pytest.approx(35.0)
    # at the end of coiling every bent section has its final curvature
    base, k, _, _ = case1.state_at(case1.fc_start)
    np.testing.assert_array_equal(k, case1.curvature)


def test_save_is_atomic(case1: Result, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "run"
    case1.save(out)
    before = (out / "summary.json").read_bytes()

    def boom(*a: Any, **k: Any) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez_compressed", boom)
    with pytest.raises(KeyboardInterrupt):
        case1.save(out)
    assert (out / "summary.json").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_summary_reports_spring_and_capstan() -> None:
    r = run({"tendril.friction": 0.3, "free_coiling.shear_modulus": "30 MPa"})
    f = r.summary["free_coiling"]
    l0 = f["l0"]
    # Eq. (2) by hand: K = G pi d_t^4 / (8 D^2 l0) = 30e6 * pi * (1.5e-3)^4 / (8 * (5e-3)^2 * l0)
    K = 30e6 * math.pi * 1.5e-3**4 / (8 * 5e-3**2 * l0)
    assert f["stiffness"] == pytest.approx(K, rel=1e-12)
    assert 90 < K < 100  # ~97 N/m for l0 = 24.6 mm
    assert f["pull_force"] == pytest.approx(K * (l0 - f["l1"]), rel=1e-12)
    c = r.summary["capstan"]
    assert c["wrap_angle"] == pytest.approx(2 * math.pi * r.summary["coils"])
    assert c["holding_ratio"] == pytest.approx(math.exp(0.3 * c["wrap_angle"]), rel=1e-12)
    assert run().summary["capstan"] is None  # no friction given


def test_growing_tendril_reaches_a_support_it_could_not() -> None:
    short = {"tendril.length": "20 mm"}
    assert run(short).outcome == "not_found"  # case 1's contact needs 24.6 mm
    grow = {**short, "tendril.growth_rate": "0.2 mm/s", "tendril.max_length": "50 mm"}
    grow["coiling.min_turns"] = 0.0  # grown to only ~26 mm, it wraps less than a turn
    r = run(grow)
    fc = r.summary["first_contact"]
    assert r.outcome == "grasped"
    # the length at the contact is L0 + g t, and all sections share it
    L = 20e-3 + 0.2e-3 * fc["time"]
    assert r.summary["length"] == pytest.approx(L, rel=1e-12)
    np.testing.assert_allclose(r.section_length, L / 100, rtol=1e-12)
    # independent check of the contact: brute-force sweep of the growing straight tendril
    c = Cylinder([10e-3, 10e-3, 0], [0, 0, 1], 1e-3, 0.2)
    t = np.linspace(0, 3 * 60, 400_001)
    psi = 2 * math.pi * t / 60
    a = math.radians(35)
    d = np.stack(
        [np.sin(a) * np.cos(psi), np.sin(a) * np.sin(psi), np.full_like(psi, math.cos(a))], 1
    )
    length = np.minimum(20e-3 + 0.2e-3 * t, 50e-3)[:, None]
    t_ref = t[np.argmax(c.clearance(np.zeros_like(d), length * d) <= 0)]
    assert fc["time"] == pytest.approx(t_ref, abs=2 * (t[1] - t[0]))
    # during the search the state has the grown length
    _, _, _, lengths = r.state_at(0.5 * fc["time"])
    assert lengths.sum() == pytest.approx(20e-3 + 0.2e-3 * 0.5 * fc["time"], rel=1e-12)


def test_max_length_below_length_is_rejected() -> None:
    from tendrilsim.errors import InputError

    with pytest.raises(InputError, match="max_length"):
        scenario({"tendril.max_length": "10 mm"})


def test_save_refuses_a_file_or_a_foreign_folder(case1: Result, tmp_path: Path) -> None:
    from tendrilsim.errors import InputError

    f = tmp_path / "file"
    f.write_text("keep me")
    with pytest.raises(InputError, match="not a folder"):
        case1.save(f)
    d = tmp_path / "foreign"
    d.mkdir()
    (d / "data.txt").write_text("keep me")
    (d / "summary.json").write_text("{}")  # the user's own file of that name
    with pytest.raises(InputError, match="was not written by tendrilsim"):
        case1.save(d)
    assert f.read_text() == "keep me" and (d / "data.txt").read_text() == "keep me"
    assert (d / "summary.json").read_text() == "{}"
    # without the clash the result is written beside the user's files, which stay
    (d / "summary.json").unlink()
    case1.save(d)
    assert (d / "data.txt").read_text() == "keep me"
    assert tendrilsim.load_result(d).outcome == case1.outcome


def test_touching_another_support_while_coiling_stops_it() -> None:
    # case 1's support, and a second one that the rest of the tendril, swinging about the first
    # as it coils, hits
    two = cyl(["10 mm", "10 mm", "0 mm"], "1 mm") + cyl(["0 mm", "10 mm", "0 mm"], "1.5 mm")
    r = run({}, two)
    assert r.outcome == "obstructed"
    last = r.summary["events"][-1]
    assert last["kind"] == "obstructed" and last["support"] == 1
    assert r.summary["first_contact"]["support"] == 0
    assert r.summary["free_coiling"]["done"] is False


def test_progress_is_reported_during_a_long_coiling() -> None:
    calls: list[tuple[str, float]] = []
    r = tendrilsim.simulate(
        scenario({"tendril.sections": 20_000}), progress=lambda p, f: calls.append((p, f))
    )
    assert r.outcome == "grasped"
    fractions = [f for _, f in calls]
    assert fractions == sorted(fractions) and fractions[0] == 0.0 and fractions[-1] == 1.0
    assert sum(p == "coiling" for p, _ in calls) >= 4  # the coiling loop came back to report


def test_section_history_matches_the_bending_times(case1: Result) -> None:
    k, length = case1.section_history()
    assert k.shape == length.shape == (case1.time.shape[0], 100)
    np.testing.assert_array_equal(k[0], 0.0)  # straight while searching
    np.testing.assert_array_equal(k[-1], case1.curvature)  # final shape at the end
    i = 60  # a section bends linearly in time between its bend_start and bend_end
    mid = 0.5 * (case1.bend_start[i] + case1.bend_end[i])
    kk, _ = case1.section_history(np.array([mid]))
    assert kk[0, i] == pytest.approx(0.5 * case1.curvature[i], rel=1e-12)
    # free coiling shortens the sections from the stem to the first contact by the pull
    assert length[0].sum() - length[-1].sum() == pytest.approx(case1.fc_pull, rel=1e-12)
