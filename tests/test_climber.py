"""The climber (issue 21): the checks of the issue, each value with its source.

- the stem as an elastic body: a tendril's spring pulls with its Eq. (2) stiffness times its
  stretch, the stem holds it as a cantilever, height is the body's top, no internode
  stretches, a tendril anchored below its node does not lift it, each by hand; a bar inside
  the stem and an initial stem beyond Greenhill's length are refused;
- a trellis beyond reach (length x sin(cone) from the node) stalls at Greenhill's height;
- invariance under a rotation about the vertical and under a mirror;
- convergence of the climbing speed with the tendril's sections, and with the stem's sampling;
- one tendril with a pole is the tendril simulator's own run, to the digit.
"""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.climber import (
    climber_scenario_from_dict,
    is_climber_result,
    load_climber_result,
    simulate_climber,
)
from tendrilsim.errors import InputError
from tendrilsim.scenario import read_toml, scenario_from_dict

EX = Path(__file__).resolve().parents[1] / "examples"
PY = sys.executable


def _raw(name: str) -> dict:
    return read_toml(EX / name)


def _climb(raw: dict):
    return simulate_climber(climber_scenario_from_dict(raw, "test", units_required=True))


def _fraction(a: dict, t_end: float) -> float:
    """How much of an anchor's pull is done at ``t_end`` (linear in time, as the simulator's)."""
    p0, p1 = a["pull_start"], a["pull_end"]
    if p1 <= p0:
        return 1.0 if t_end >= p1 else 0.0
    return min(max((t_end - p0) / (p1 - p0), 0.0), 1.0)


# -------------------------------------------------------------------------------------------------
def _one_node(**changes) -> dict:
    """climb_pole.toml with one tendril, no weight, a soft stem (E = 300 MPa) and spring (G =
    30 MPa: K = 81 N/m, a linear force of about 1.6 N, below its 30 N bound)."""
    raw = _raw("climb_pole.toml")
    raw["world"] = {"gravity": "0 m/s^2"}
    raw["climber"]["max_nodes"] = 1
    raw["climber"]["target_height"] = "10 m"
    raw["climber"]["stem"]["young_modulus"] = "300 MPa"
    raw["free_coiling"]["shear_modulus"] = "30 MPa"
    for path, value in changes.items():
        table, key = path.split(".")
        raw[table][key] = value
    return raw


def test_the_spring_pulls_with_its_linear_force_and_the_stem_balances_it_by_hand():
    r = _climb(_one_node())
    s = r.summary
    a = s["anchors"][0]
    G, d_t, D = 30e6, 1.5e-3, 5.0e-3
    l0 = a["first_contact_arclength"]
    K = G * math.pi * d_t**4 / (8 * D**2 * l0)  # Eq. (2)
    l1 = 1.0 * (l0 / (math.pi * D)) * d_t  # Eq. (10), c1 = 1
    assert a["spring_stiffness"] == pytest.approx(K, rel=1e-12)
    assert a["pull_full"] == pytest.approx(l0 - l1, rel=1e-12)
    # its force: K (stretch), the stretch left where the stem holds the node (not its bound)
    x, anchor = np.asarray(a["point"]), np.asarray(a["anchor"])
    F = K * (np.linalg.norm(x - anchor) - l1)
    assert a["pull_force"] == pytest.approx(F, rel=1e-9)
    assert a["pull_force"] < a["pull_force_limit"] and a["pull_limited_by"] == "stem"
    # the stem holds it as a cantilever from the base: 3 E I / s^3 against the lateral part
    # of the pull (small deflection)
    EI = 300e6 * math.pi * 4e-3**4 / 4
    k_s = 3 * EI / 40e-3**3
    u = (anchor - x) / np.linalg.norm(anchor - x)
    lateral = float(np.hypot(x[0], x[1]))
    assert k_s * lateral == pytest.approx(F * float(np.hypot(u[0], u[1])), rel=0.02)
    # the pull shortened the tendril (its chord), it moved the node toward the anchor
    assert a["pull"] > 0 and float(np.dot(a["displacement"], u)) > 0


def test_the_stems_balance_converges_with_its_segments():
    # the node pulled by its spring, with 2, 4, 8 rod segments per node spacing against 16
    # (measured: 4.9e-5, 1.2e-5, 2.4e-6 m; its move is 0.42 mm): second order, about fourfold
    got = {}
    for m in (2, 4, 8, 16):
        raw = _one_node()
        raw["climber"]["stem"]["segments"] = m
        got[m] = np.asarray(_climb(raw).summary["anchors"][0]["point"])
    err = [float(np.linalg.norm(got[m] - got[16])) for m in (2, 4, 8)]
    assert err[0] / err[1] > 3.0 and err[1] / err[2] > 3.0
    assert err[2] < 5e-6


def test_height_is_where_the_stem_ends_up_and_no_internode_stretches():
    r = _climb(_one_node())
    s = r.summary
    S = s["stem_length"]  # 1 mm/s from a stem of length 0
    assert S == pytest.approx(1e-3 * s["duration"], rel=1e-12)
    body = r.stem_shape[-1]
    length = float(np.sum(np.linalg.norm(np.diff(body, axis=0), axis=1)))
    EA = 300e6 * math.pi * 4e-3**2
    F = s["anchors"][0]["pull_force"]
    assert length <= S * (1 + F / EA) + 1e-12  # nearly inextensible: at most F / EA strain
    assert length >= S * (1 - 1e-3)  # (the views' body is a chord polyline of the rod)
    assert s["top_height"] == pytest.approx(r.top[-1, 2], rel=1e-15)
    assert s["top_height"] <= S * (1 + 1e-9)  # bent toward the pole: below its length
    x1 = np.asarray(s["anchors"][0]["point"])
    assert float(np.linalg.norm(x1)) <= 40e-3 * (1 + F / EA)  # node 1 at 40 mm of stem


def test_a_tendril_anchored_below_its_node_holds_but_does_not_lift():
    raw = _one_node(**{"circumnutation.cone_angle": "120 deg"})
    raw["world"] = {"gravity": "9.81 m/s^2"}
    r = _climb(raw)
    a = r.summary["anchors"][0]
    x1, anchor = np.asarray(a["point"]), np.asarray(a["anchor"])
    x0 = x1 - np.asarray(a["displacement"])
    assert anchor[2] < x0[2] - 5e-3  # anchored well below its node
    assert a["pull_force"] > 0  # it holds
    assert x1[2] <= x0[2] + 1e-9  # it does not lift the node
    body = r.stem_shape[-1]  # nor shorten (or stretch) the stem: its length is its growth
    length = float(np.sum(np.linalg.norm(np.diff(body, axis=0), axis=1)))
    assert length == pytest.approx(r.summary["stem_length"], rel=1e-3)


def test_a_bar_inside_the_stem_is_refused_by_validate_and_run(tmp_path):
    raw = _raw("climb_trellis.toml")
    raw["climber"]["trellis"][0]["distance"] = "5 mm"  # bar axis 5 mm: 3.5 mm from the surface
    with pytest.raises(InputError, match=r"'bar 1' is inside the stem: .* 0\.5 mm inside"):
        climber_scenario_from_dict(raw, "test", units_required=True)
    f = tmp_path / "in.toml"
    text = (
        (EX / "climb_trellis.toml").read_text().replace('distance = "15 mm"', 'distance = "5 mm"')
    )
    f.write_text(text)
    for cmd in ("validate", "run"):
        args = [PY, "-m", "tendrilsim", cmd, str(f)] + (
            ["-o", str(tmp_path / "o")] if cmd == "run" else []
        )
        p = subprocess.run(args, capture_output=True, text=True)
        assert p.returncode == 2, p.stderr
        assert "inside the stem" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


def test_an_initial_stem_longer_than_greenhills_length_is_refused():
    raw = _raw("climb_stall.toml")
    raw["climber"]["initial_length"] = "400 mm"  # Greenhill: 341.8 mm for this stem
    with pytest.raises(InputError, match=r"initial_length: '400 mm' .* at most 341\.8"):
        climber_scenario_from_dict(raw, "test", units_required=True)


# -------------------------------------------------------------------------------------------------
def _pole_at(distance: float) -> dict:
    raw = _raw("climb_pole.toml")
    raw["support"][0]["center"] = [f"{distance * 1e3!r} mm", "0 mm", "0 mm"]
    raw["climber"]["max_nodes"] = 1
    raw["climber"]["target_height"] = "10 m"
    return raw


def test_the_reach_rule_is_the_boundary_of_touch():
    reach = 50e-3 * math.sin(math.radians(35.0))  # length x sin(cone): 28.68 mm
    R = 1e-3
    inside = _climb(_pole_at(reach + R - 0.3e-3)).summary
    outside = _climb(_pole_at(reach + R + 0.3e-3)).summary
    touched = inside["anchors"] or inside["lost"][0]["reason"] != "not_found"
    assert touched
    assert not outside["anchors"] and outside["lost"][0]["reason"] in ("not_found", "late")


def test_trellis_beyond_reach_stalls_at_greenhill_height():
    raw = _raw("climb_stall.toml")
    sc = climber_scenario_from_dict(raw, "stall", units_required=True)
    reach = 50e-3 * math.sin(math.radians(35.0))
    bar_surface = 35e-3 - 1.5e-3
    assert bar_surface > reach  # every bar beyond reach (the precondition of the check)
    r = simulate_climber(sc)
    s = r.summary
    E, rad, rho, g = 0.2e9, 1e-3, 1000.0, 9.81
    EI, q = E * math.pi * rad**4 / 4, rho * math.pi * rad**2 * g
    l_c = (7.837 * EI / q) ** (1 / 3)  # Greenhill (Timoshenko & Gere 2.10): 341.8 mm
    assert l_c == pytest.approx(0.3418, abs=1e-4)
    assert s["outcome"] == "stalled"
    assert s["anchors"] == []
    assert {x["reason"] for x in s["lost"]} <= {"not_found", "late"}
    # the base is the only anchor: the stem at its buckling length (it starts to sag there:
    # measured 0.36 mm below its length)
    assert s["top_height"] == pytest.approx(l_c, abs=1e-3)
    assert s["duration"] == pytest.approx(l_c / 1e-3, rel=1e-12)  # grown at 1 mm/s


def test_stall_above_a_finite_pole_where_the_reach_rule_says():
    raw = _raw("climb_pole.toml")
    raw["support"][0]["length"] = "300 mm"  # the pole ends at z = 150 mm
    raw["climber"].pop("target_height")
    raw["climber"]["stem"]["max_free_length"] = "120 mm"
    r = _climb(raw)
    s = r.summary
    assert s["outcome"] == "stalled" and s["anchors"]
    last = max(s["anchors"], key=lambda a: a["node"])
    # the free top stands above the last anchor (bent a little by the pulls below)
    assert s["top_height"] == pytest.approx(last["point"][2] + 0.120, abs=1e-3)
    # the reach rule: the straight tendril from a node at height h, (d - R) from the pole's
    # surface, first reaches the surface at h + (d - R) cot(cone) (nearest azimuth); it can
    # touch the pole only if that is below the pole's top
    cot = 1.0 / math.tan(math.radians(35.0))
    for i in range(r.cycle_node.shape[0]):
        p = r.cycle_frame[i, :3, 3]
        d = math.hypot(p[0] - 10e-3, p[1] - 10e-3) - 1e-3
        low = p[2] + d * cot
        status = str(r.cycle_status[i])
        if status == "anchored":
            assert low <= 0.150
        elif status == "not_found":
            assert low > 0.150


# -------------------------------------------------------------------------------------------------
def _azimuth(t: dict) -> float:
    return tendrilsim.units.to_si(t.get("azimuth", "0 deg"), "angle", "")


def _rotated(raw: dict, theta: float) -> dict:
    out = copy.deepcopy(raw)
    c, s = math.cos(theta), math.sin(theta)
    for t in out["climber"].get("trellis", []):
        t["azimuth"] = f"{_azimuth(t) + theta!r} rad"
    for sp in out.get("support", []):
        x, y, z = (tendrilsim.units.to_si(v, "length", "") for v in sp["center"])
        sp["center"] = [f"{(c * x - s * y)!r} m", f"{(s * x + c * y)!r} m", f"{z!r} m"]
        ax, ay, az = sp.get("axis", [0, 0, 1])
        sp["axis"] = [c * ax - s * ay, s * ax + c * ay, az]
    start = tendrilsim.units.to_si(out["circumnutation"].get("start_azimuth", "0 deg"), "angle", "")
    out["circumnutation"]["start_azimuth"] = f"{start + theta!r} rad"
    return out


def _mirrored(raw: dict) -> dict:
    out = copy.deepcopy(raw)
    for t in out["climber"].get("trellis", []):
        t["azimuth"] = f"{-_azimuth(t)!r} rad"
    for sp in out.get("support", []):
        x, y, z = (tendrilsim.units.to_si(v, "length", "") for v in sp["center"])
        sp["center"] = [f"{x!r} m", f"{-y!r} m", f"{z!r} m"]
        ax, ay, az = sp.get("axis", [0, 0, 1])
        sp["axis"] = [ax, -ay, az]
    cn = out["circumnutation"]
    cn["direction"] = "cw" if cn.get("direction", "ccw") == "ccw" else "ccw"
    start = tendrilsim.units.to_si(cn.get("start_azimuth", "0 deg"), "angle", "")
    cn["start_azimuth"] = f"{-start!r} rad"
    ph = tendrilsim.units.to_si(out["climber"].get("phyllotaxis", "180 deg"), "angle", "")
    out["climber"]["phyllotaxis"] = f"{-ph!r} rad"
    return out


def _same_climb(a, b, transform) -> None:
    sa, sb = a.summary, b.summary
    assert sa["outcome"] == sb["outcome"]
    assert [x["node"] for x in sa["anchors"]] == [x["node"] for x in sb["anchors"]]
    assert [x["reason"] for x in sa["lost"]] == [x["reason"] for x in sb["lost"]]
    for key in ("top_height", "anchor_height", "duration", "mean_speed"):
        assert sb[key] == pytest.approx(sa[key], rel=1e-7, abs=1e-9), key
    for xa, xb in zip(sa["anchors"], sb["anchors"], strict=True):
        assert xb["turns"] == pytest.approx(xa["turns"], rel=1e-6)
        assert np.allclose(transform(np.asarray(xa["point"])), xb["point"], atol=1e-8)


def test_invariant_under_rotation_about_the_vertical():
    raw = _raw("climb_trellis.toml")
    raw["climber"]["max_nodes"] = 5
    raw["support"] = [
        {
            "kind": "cylinder",
            "center": ["-30 mm", "20 mm", "0 mm"],
            "axis": [-0.2, 0.1, 1.0],
            "radius": "2 mm",
        }
    ]  # a tilted pole too
    theta = 0.7
    c, s = math.cos(theta), math.sin(theta)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    _same_climb(_climb(raw), _climb(_rotated(raw, theta)), lambda p: Rz @ p)


def test_invariant_under_mirror():
    raw = _raw("climb_trellis.toml")
    raw["climber"]["max_nodes"] = 5
    raw["circumnutation"]["start_azimuth"] = "20 deg"  # not a symmetric start
    _same_climb(_climb(raw), _climb(_mirrored(raw)), lambda p: p * np.array([1.0, -1.0, 1.0]))


# -------------------------------------------------------------------------------------------------
def test_climbing_speed_converges_with_sections_and_does_not_depend_on_sampling():
    raw = _raw("climb_pole.toml")
    raw["climber"]["target_height"] = "200 mm"
    speeds = {}
    for n in (50, 100, 200, 400):
        rr = copy.deepcopy(raw)
        rr["tendril"]["sections"] = n
        speeds[n] = _climb(rr).summary["mean_speed"]
    e1 = abs(speeds[50] - speeds[400])
    e2 = abs(speeds[100] - speeds[400])
    e3 = abs(speeds[200] - speeds[400])
    # docs/climbing.md: 1.9e-3, 4.3e-4, 7.9e-5 relative to n = 400 (second order: the error
    # falls 4-5 fold per doubling, as the coils do, docs/scenario.md)
    assert e1 / e2 > 3.0 and e2 / e3 > 3.0
    assert e3 / speeds[400] < 2e-4
    # the views' samples do not change the climb (the stem's balances are solved to 1e-8 of
    # their load, starting from the previous one)
    other = copy.deepcopy(raw)
    other["climber"]["samples"] = 17
    assert _climb(other).summary["mean_speed"] == pytest.approx(speeds[100], rel=1e-9)


# -------------------------------------------------------------------------------------------------
def test_one_tendril_with_a_pole_is_the_tendril_simulator():
    raw = _raw("climb_pole.toml")
    raw["climber"]["max_nodes"] = 1
    raw["climber"]["target_height"] = "10 m"
    r = _climb(raw)
    assert r.summary["tendrils"] == 1
    # the same tendril by hand: its node at (0, 0, 40 mm) (node_spacing), azimuth 0, the pole
    # seen from there
    tendril_raw = {k: v for k, v in raw.items() if k not in ("climber", "world")}
    tendril_raw["support"] = [dict(raw["support"][0], center=["10 mm", "10 mm", "-40 mm"])]
    alone = tendrilsim.simulate(scenario_from_dict(tendril_raw, "alone", units_required=True))
    mine = r.tendrils[0]
    assert mine.summary["outcome"] == alone.summary["outcome"] == "grasped"
    for key in ("coils", "wrapped_length", "first_contact", "free_coiling", "final"):
        assert mine.summary[key] == alone.summary[key], key
    assert np.array_equal(mine.time, alone.time)
    assert np.array_equal(mine.tip_position, alone.tip_position)
    a = r.summary["anchors"][0]
    assert a["pull_full"] == alone.summary["free_coiling"]["pull_distance"]
    assert a["turns"] == alone.summary["coils"]


# -------------------------------------------------------------------------------------------------
def test_save_load_and_cli(tmp_path):
    out = tmp_path / "climb"
    res = subprocess.run(
        [PY, "-m", "tendrilsim", "run", str(EX / "climb_stall.toml"), "-o", str(out), "--json"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    summary = json.loads(res.stdout)
    assert summary["kind"] == "climber" and summary["outcome"] == "stalled"
    assert is_climber_result(out)
    r = load_climber_result(out)
    assert r.outcome == "stalled"
    units = json.loads(str(np.load(out / "result.npz")["units"]))
    assert units["top"] == "m" and units["time"] == "s"
    assert r.summary["units"]["mean_speed"] == "m/s"
    assert r.top.shape == (r.time.shape[0], 3)
    ok = subprocess.run([PY, "-m", "tendrilsim", "validate", str(EX / "climb_trellis.toml")],
                        capture_output=True, text=True)  # fmt: skip
    assert ok.returncode == 0 and "valid" in ok.stdout
    # render and view recognise a climber result
    figs = subprocess.run(
        [PY, "-m", "tendrilsim", "render", str(out), "--quiet"], capture_output=True, text=True
    )
    assert figs.returncode == 0, figs.stderr
    assert sorted(p.name for p in (out / "figures").glob("*.png")) == [
        "climb_history.png", "climb_pose.png",
    ]  # fmt: skip
    page = subprocess.run(
        [PY, "-m", "tendrilsim", "view", str(out), "--frames", "5", "--quiet"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert page.returncode == 0, page.stderr
    html = (out / "viewer.html").read_text()
    for k in (1, 2, 3):  # every tendril of this climb is a trace
        assert f'"name":"node {k}: ' in html


def test_bad_input_names_field_value_and_range(tmp_path):
    raw = _raw("climb_pole.toml")
    raw["climber"]["node_spacing"] = 40
    raw["climber"]["growth_rate"] = "0 mm/s"
    raw["world"] = {"gravity": "9.81 m"}
    raw["climber"]["trellis"] = [{"distance": "20 mm", "spacing": "30 mm"}]
    with pytest.raises(InputError) as exc:
        climber_scenario_from_dict(raw, "f.toml", units_required=True)
    text = "\n".join(exc.value.problems)
    assert "give bars (a number of bars) or height" in text
    assert "climber.node_spacing: 40 has no unit" in text
    assert "climber.growth_rate" in text and "0 mm/s" in text
    assert "world.gravity" in text
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (EX / "climb_pole.toml").read_text().replace('node_spacing = "40 mm"', "node_spacing = 40")
    )
    out = tmp_path / "o"
    res = subprocess.run([PY, "-m", "tendrilsim", "run", str(bad), "-o", str(out)],
                         capture_output=True, text=True)  # fmt: skip
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "climber.node_spacing" in res.stderr and not out.exists()


def test_node_override_changes_one_tendril():
    raw = _raw("climb_pole.toml")
    raw["climber"]["max_nodes"] = 2
    raw["climber"]["target_height"] = "10 m"
    raw["climber"]["node"] = [{"index": 2, "circumnutation": {"max_periods": 0.01}}]
    s = _climb(raw).summary
    assert [a["node"] for a in s["anchors"]] == [1]
    assert s["lost"][0]["node"] == 2 and s["lost"][0]["reason"] == "not_found"


# -------------------------------------------------------------------------------------------------
def test_climber_sweep_rows_are_single_climbs_and_maps_draw(tmp_path):
    pytest.importorskip("distributed")
    text = (EX / "climb_trellis.toml").read_text()
    (tmp_path / "base.toml").write_text(text.replace("max_nodes = 12", "max_nodes = 3"))
    (tmp_path / "s.toml").write_text(
        'scenario = "base.toml"\n'
        '[[axis]]\nfield = "climber.trellis.0.spacing"\nname = "bar_spacing"\n'
        'values = ["25 mm", "40 mm"]\n'
        '[[axis]]\nfield = "climber.node_spacing"\nvalues = ["30 mm", "45 mm"]\n'
    )
    df = tendrilsim.sweep(tmp_path / "s.toml", tmp_path / "out", workers=1, batch=2)
    assert len(df) == 4 and df["error"].isna().all()
    manifest = json.loads((tmp_path / "out" / "_sweep.json").read_text())
    assert manifest["kind"] == "climber" and manifest["columns"]["mean_speed"] == "m/s"
    base = _raw("climb_trellis.toml")
    base["climber"]["max_nodes"] = 3
    for _, row in df.iterrows():
        raw = copy.deepcopy(base)
        raw["climber"]["trellis"][0]["spacing"] = f"{row['bar_spacing']!r} m"
        raw["climber"]["node_spacing"] = f"{row['climber.node_spacing']!r} m"
        s = _climb(raw).summary
        assert row["outcome"] == s["outcome"]
        assert row["mean_speed"] == s["mean_speed"]
        assert row["anchors"] == len(s["anchors"])
    from tendrilsim.viz import save_sweep_maps

    paths = save_sweep_maps(tmp_path / "out", x="bar_spacing")
    assert sorted(p.name for p in paths) == [
        "map_anchor_height.png", "map_mean_speed.png", "map_outcome.png",
    ]  # fmt: skip


def test_every_climb_outcome_has_its_own_map_colour():
    from tendrilsim.climber import OUTCOMES
    from tendrilsim.viz._sweep_maps import OUTCOME_COLOURS

    assert set(OUTCOMES) <= set(OUTCOME_COLOURS)
    assert len(set(OUTCOME_COLOURS.values())) == len(OUTCOME_COLOURS)


def test_a_climber_result_is_named_where_a_tendril_result_is_expected(tmp_path):
    raw = _raw("climb_stall.toml")
    raw["climber"]["duration"] = "100 s"
    r = _climb(raw)
    r.save(tmp_path / "c")
    with pytest.raises(InputError, match="a climber result, not a tendril's"):
        tendrilsim.load_result(tmp_path / "c")
    pytest.importorskip("PIL")
    from tendrilsim.viz.climber import animate_climb

    gif = animate_climb(load_climber_result(tmp_path / "c"), tmp_path / "c.gif", fps=2, duration=1)
    assert gif.stat().st_size > 1000


def test_a_large_history_keeps_every_stride_th_section_end(monkeypatch):
    import tendrilsim.climber._result as R

    raw = _raw("climb_pole.toml")
    raw["climber"]["target_height"] = "150 mm"
    full = _climb(raw)
    monkeypatch.setattr(R, "HISTORY_BYTES", full.tendril_points.nbytes / 3.5)
    thin = _climb(raw)
    assert full.summary["tendril_stride"] == 1 and thin.summary["tendril_stride"] == 4
    n = full.tendril_points.shape[2] - 1  # 100 sections: ends 0, 4, ..., 100
    assert np.array_equal(
        thin.tendril_points, full.tendril_points[:, :, 0 : n + 1 : 4], equal_nan=True
    )
    assert thin.summary["top_height"] == full.summary["top_height"]  # the views only


def test_the_memory_budget_counts_every_tendril_result(tmp_path):
    from tendrilsim.climber._cli import load_checked

    big = tmp_path / "big.toml"
    big.write_text(
        (EX / "climb_trellis.toml").read_text()
        .replace("max_nodes = 12", "max_nodes = 10000")
        .replace("max_periods = 2", "max_periods = 1000")
    )  # fmt: skip
    with pytest.raises(InputError, match=r"reduce climber\.max_nodes"):
        load_checked(big)
    assert load_checked(EX / "climb_trellis.toml").climber.max_nodes == 12
