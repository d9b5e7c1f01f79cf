"""The worked examples of docs/architecture.md, executed as written: a new shape, a new search
mode and a new controller, each registered and used in a simulation."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tendrilsim
from tendrilsim.geometry import Cylinder

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")


def example(heading: str) -> str:
    """The first ```python block after ``## heading``."""
    section = DOC.split(f"## {heading}\n", 1)[1]
    m = re.search(r"```python\n(.*?)```", section, re.S)
    assert m is not None, heading
    return m.group(1)


def run_example(heading: str, monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    monkeypatch.chdir(ROOT)
    ns: dict[str, Any] = {"__name__": f"architecture_example_{heading}"}
    code = compile(example(heading), f"docs/architecture.md: {heading}", "exec", dont_inherit=True)
    exec(code, ns)
    return ns


@pytest.fixture(scope="module")
def case1() -> tendrilsim.result.Result:
    # the scenario the examples start from (case 1 with its body, radius 0.75 mm), so each
    # example differs from it only in what it registers
    return tendrilsim.simulate(tendrilsim.load_scenario(ROOT / "examples" / "paper_case1.toml"))


def test_how_to_add_a_shape(monkeypatch: pytest.MonkeyPatch, case1: Any, tmp_path: Path) -> None:
    ns = run_example("How to add a shape", monkeypatch)
    r = ns["result"]
    # the rod from z = -100 mm to 100 mm is case 1's cylinder (centre z = 0, length 200 mm), so
    # the Python callback path must give what the compiled cylinder kernels give
    assert r.outcome == case1.outcome == "grasped"
    fc, fc1 = r.summary["first_contact"], case1.summary["first_contact"]
    assert fc["section"] == fc1["section"]
    assert fc["time"] == pytest.approx(fc1["time"], abs=1e-9)
    assert r.summary["contact_sections"] == case1.summary["contact_sections"]
    assert r.summary["coils"] == pytest.approx(case1.summary["coils"], rel=1e-9)
    np.testing.assert_allclose(r.curvature, case1.curvature, rtol=1e-9, atol=1e-9)
    assert r.summary["supports"][0]["kind"] == "rod"
    assert r.summary["support"]["diameter"] == pytest.approx(2e-3)
    # the views read it back
    from tendrilsim.viz import _scene

    (view,) = _scene.supports_of(r)
    assert view.kind == "rod" and view.length == pytest.approx(0.2)
    # and the MJCF export writes its surface as a mesh, which MuJoCo reads
    mujoco = pytest.importorskip("mujoco")
    from tendrilsim.export import to_mjcf

    xml = to_mjcf(r, tmp_path / "rod.xml")
    m = mujoco.MjModel.from_xml_string(xml)
    g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "support0")
    assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
    # the mesh's vertices lie on the rod's surface: 1 mm from its axis (x = y = 10 mm)
    v = m.mesh_vert[m.mesh_vertadr[0] : m.mesh_vertadr[0] + m.mesh_vertnum[0]]
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    world = v @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
    np.testing.assert_allclose(np.hypot(world[:, 0] - 10e-3, world[:, 1] - 10e-3), 1e-3, rtol=1e-5)


def test_how_to_add_a_search_mode(monkeypatch: pytest.MonkeyPatch) -> None:
    ns = run_example("How to add a search mode", monkeypatch)
    r = ns["result"]
    law = r.search
    assert law.name == "ellipse"
    fc = r.summary["first_contact"]
    assert fc is not None
    # reference: brute-force sweep of the straight tendril along the law's directions; its body
    # (radius 0.75 mm, examples/paper_case1.toml) touches when its axis comes that close
    c = Cylinder([10e-3, 10e-3, 0], [0, 0, 1], 1e-3, 0.2)
    t = np.linspace(0.0, fc["time"] * 1.01, 40_001)
    d = np.array([law.direction(float(ti)) for ti in t])
    touching = c.clearance(np.zeros_like(d), 50e-3 * d) <= 0.75e-3
    assert touching.any()
    t_ref = t[np.argmax(touching)]
    assert fc["time"] == pytest.approx(t_ref, abs=2 * (t[1] - t[0]))
    # the saved law loads back by name, and rebuilds the same chain
    assert tendrilsim.trajectory.SearchLaw.from_dict(law.to_dict()) == law
    base, _, _, _ = r.state_at(0.5 * fc["time"])
    np.testing.assert_allclose(base[:3, 2], law.direction(0.5 * fc["time"]), atol=1e-12)


def test_how_to_add_a_controller(monkeypatch: pytest.MonkeyPatch, case1: Any) -> None:
    ns = run_example("How to add a controller", monkeypatch)
    r = ns["result"]
    assert r.outcome == "stopped"
    assert r.summary["outcome_meaning"].endswith("five sections coiled")
    first = r.summary["first_contact"]["section"]
    bent = np.nonzero(np.isfinite(r.bend_start))[0]
    by_reflex = np.nonzero(np.isfinite(case1.bend_start))[0]
    np.testing.assert_array_equal(bent, by_reflex[by_reflex <= first + 5])
    assert not math.isnan(r.summary["duration"])
