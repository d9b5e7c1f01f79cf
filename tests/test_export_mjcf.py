"""MJCF export cross-validated in MuJoCo: kinematics of the s{i} sites and the contact set."""

from __future__ import annotations

import math
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tendrilsim
from tendrilsim._io import MANIFEST
from tendrilsim.errors import InputError
from tendrilsim.export import MAX_SECTIONS, ExportState, _mjcf, export_state, to_mjcf
from tendrilsim.geometry import Cylinder, Plane, Sphere
from tendrilsim.scenario import scenario_from_dict

mujoco = pytest.importorskip("mujoco")

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"
LIMIT = math.radians(60)
TOL_POS = 1e-9  # m
TOL_ROT = 1e-9  # rad


def _rotation(rng: np.random.Generator) -> np.ndarray:
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q * np.sign(np.linalg.det(Q))


def _arcs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    l = rng.uniform(0.2, 1.0, n) * 5e-4
    k = rng.uniform(-1.0, 1.0, n) * LIMIT / l
    k[rng.random(n) < 0.2] = 0.0
    return k, rng.uniform(-np.pi, np.pi, n), l


def _random_state(rng: np.random.Generator, n: int, **kw: Any) -> ExportState:
    k, phi, l = _arcs(rng, n)
    base = np.eye(4)
    base[:3, :3] = _rotation(rng)
    base[:3, 3] = rng.normal(size=3) * 0.01
    kw.setdefault("limit_angle", LIMIT)
    return ExportState(k, phi, l, base=base, rest_length=np.full(n, 5e-4), **kw)


def _load(state: ExportState, path: Path, **kw: Any) -> tuple[Any, Any]:
    to_mjcf(state, path, **kw)
    m = mujoco.MjModel.from_xml_path(str(path))
    return m, mujoco.MjData(m)


def _qpos(m: Any, state: ExportState, chord: str = "prismatic") -> np.ndarray:
    q = np.empty(m.nq)
    for name, v in state.joint_positions(chord).items():  # type: ignore[arg-type]
        q[m.joint(name).qposadr[0]] = v
    return q


def _frame_errors(m: Any, d: Any, frames: np.ndarray) -> tuple[float, float]:
    """Largest position (m) and rotation (rad) error of the sites base, s0 .. s{n-1}."""
    n = frames.shape[0] - 1
    ids = [m.site("base").id] + [m.site(f"s{i}").id for i in range(n)]
    pos = d.site_xpos[ids]
    R = d.site_xmat[ids].reshape(-1, 3, 3)
    ep = float(np.max(np.linalg.norm(pos - frames[:, :3, 3], axis=1)))
    fro = np.linalg.norm(R - frames[:, :3, :3], axis=(1, 2))  # = 2 sqrt(2) sin(angle / 2)
    eo = float(np.max(2.0 * np.arcsin(np.minimum(fro / (2.0 * math.sqrt(2.0)), 1.0))))
    return ep, eo


def _contacts(m: Any, d: Any) -> dict[tuple[int, str], float]:
    """(section, shape geom name) -> smallest contact distance, after mj_kinematics."""
    mujoco.mj_kinematics(m, d)
    mujoco.mj_collision(m, d)
    out: dict[tuple[int, str], float] = {}
    for (g1, g2), dist in zip(d.contact.geom[: d.ncon], d.contact.dist[: d.ncon], strict=True):
        a, b = m.geom(int(g1)).name, m.geom(int(g2)).name
        chord, shape = (a, b) if a.endswith("_chord") else (b, a)
        assert chord.endswith("_chord") and not shape.endswith("_chord"), (a, b)
        key = (int(chord[1:].split("_")[0]), shape)
        out[key] = min(out.get(key, math.inf), float(dist))
    return out


@pytest.fixture(scope="module")
def case1() -> tendrilsim.result.Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(CASE1))


@pytest.fixture(scope="module")
def thick() -> tuple[tendrilsim.result.Result, float]:
    """Case 1 with a tendril of radius 0.1 mm, coiled by the ``touch`` law: each section stops
    at clearance ``radius + 1e-9 m``, a razor-thin band that checks MuJoCo's distances (the
    geodesic and tight laws lay the arcs on the surface, so their chords sag inside it)."""
    data = tomllib.loads(CASE1.read_text())
    radius = 1e-4
    data["tendril"]["radius"] = radius
    data["coiling"]["law"] = "touch"
    # on case 1's 1 mm support the touch law's thick coil passes through itself (self_contact);
    # a 1.5 mm support it wraps cleanly, 2.2 turns
    data["support"][0]["radius"] = "1.5 mm"
    return tendrilsim.simulate(scenario_from_dict(data)), radius


# --------------------------------------------------------------------------------------------------
# loading


def test_loads_without_warnings(case1: Any, tmp_path: Path, capfd: pytest.CaptureFixture) -> None:
    m, d = _load(export_state(case1, radius=1e-4), tmp_path / "c1.xml")
    mujoco.mj_forward(m, d)
    for _ in range(5):
        mujoco.mj_step(m, d)
    out = capfd.readouterr()
    assert out.out == "" and out.err == ""
    assert all(w.number == 0 for w in d.warning)
    assert m.nbody == 1 + 1 + 2 * 100 and m.nq == 500 and m.neq == 200 and m.nkey == 1


def test_zero_radius_is_drawn_only(case1: Any, tmp_path: Path) -> None:
    m, d = _load(export_state(case1), tmp_path / "c1.xml")
    g = m.geom("s10_chord")
    assert g.contype == 0 and g.conaffinity == 0 and g.group == 1
    assert _contacts(m, d) == {}


# --------------------------------------------------------------------------------------------------
# kinematics


def test_case1_final_state_is_qpos0_and_the_keyframe(case1: Any, tmp_path: Path) -> None:
    st = export_state(case1, "final")
    m, d = _load(st, tmp_path / "c1.xml")
    q = _qpos(m, st)
    np.testing.assert_array_equal(m.qpos0, q)
    np.testing.assert_array_equal(m.key("final").qpos, q)
    mujoco.mj_kinematics(m, d)  # qpos = qpos0
    ep, eo = _frame_errors(m, d, case1.final_frames())
    assert ep < TOL_POS and eo < TOL_ROT, (ep, eo)


def test_case1_coiling_states(case1: Any, tmp_path: Path) -> None:
    """The model of the state at the end of the search, moved to states of the coiling."""
    t0 = case1.search_end
    m, d = _load(export_state(case1, t0), tmp_path / "c1.xml")
    for t in np.linspace(t0, case1.fc_start, 6):
        st = export_state(case1, float(t))
        d.qpos[:] = _qpos(m, st)
        mujoco.mj_kinematics(m, d)
        ep, eo = _frame_errors(m, d, case1.frames_at(float(t)))
        assert ep < TOL_POS and eo < TOL_ROT, (t, ep, eo)


@pytest.mark.parametrize("n", [1, 7, 60])
def test_random_states(rng: np.random.Generator, tmp_path: Path, n: int) -> None:
    ref = _random_state(rng, n)
    m, d = _load(ref, tmp_path / "r.xml")
    worst = (0.0, 0.0)
    for _ in range(10):
        k, phi, l = _arcs(rng, n)
        st = ExportState(k, phi, l, base=ref.base)
        d.qpos[:] = _qpos(m, st)
        mujoco.mj_kinematics(m, d)
        ep, eo = _frame_errors(m, d, st.frames())
        worst = (max(worst[0], ep), max(worst[1], eo))
    assert worst[0] < TOL_POS and worst[1] < TOL_ROT, worst


def test_fixed_chord_and_uncoupled(rng: np.random.Generator, tmp_path: Path) -> None:
    st = _random_state(rng, 12)
    m, d = _load(st, tmp_path / "f.xml", chord="fixed", coupled=False)
    assert m.nq == 4 * 12 and m.neq == 0
    mujoco.mj_kinematics(m, d)
    ep, eo = _frame_errors(m, d, st.frames())
    assert ep < TOL_POS and eo < TOL_ROT


def _depth(root: ET.Element) -> int:
    best, stack = 0, [(root, 1)]
    while stack:
        el, d = stack.pop()
        best = max(best, d)
        stack.extend((c, d + 1) for c in el)
    return best


def test_long_chain_is_split_into_included_parts(rng: np.random.Generator, tmp_path: Path) -> None:
    """450 sections, 901 bodies: three files, each nested less than MuJoCo's XML reader allows."""
    st = _random_state(rng, 450)
    with pytest.raises(ValueError, match="pass path"):
        to_mjcf(st)
    to_mjcf(st, tmp_path / "long.xml")
    names = ["long.part1.xml", "long.part2.xml", "long.xml"]
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != MANIFEST) == names
    for name in names:
        assert _depth(ET.parse(tmp_path / name).getroot()) < 500
    # (MuJoCo takes ~10 s to compile a 2250-dof chain: load a shorter one, cut into 20-body parts)


def test_included_parts_load(
    rng: np.random.Generator, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(_mjcf, "PART_DEPTH", 20)
    st = _random_state(rng, 50)
    m, d = _load(st, tmp_path / "parts.xml")
    names = [f"parts.part{k}.xml" for k in range(1, 6)] + ["parts.xml"]
    assert (
        sorted(p.name for p in tmp_path.iterdir() if p.name != MANIFEST) == names
    )  # base + 100 bodies, 20 a file
    assert m.nbody == 102
    mujoco.mj_kinematics(m, d)
    ep, eo = _frame_errors(m, d, st.frames())
    assert ep < TOL_POS and eo < TOL_ROT
    k, phi, l = _arcs(rng, 50)
    other = ExportState(k, phi, l, base=st.base)
    d.qpos[:] = _qpos(m, other)
    mujoco.mj_kinematics(m, d)
    ep, eo = _frame_errors(m, d, other.frames())
    assert ep < TOL_POS and eo < TOL_ROT


def test_too_many_sections(tmp_path: Path) -> None:
    n = MAX_SECTIONS + 1
    st = ExportState(np.zeros(n), np.zeros(n), np.full(n, 1e-4))
    with pytest.raises(InputError, match="at most 511 sections"):
        to_mjcf(st, tmp_path / "x.xml")
    assert not any(tmp_path.iterdir())


# --------------------------------------------------------------------------------------------------
# contacts


def _chord_clearance(state: ExportState, shape: Cylinder | Sphere | Plane) -> np.ndarray:
    F = state.frames()
    return shape.clearance(F[:-1, :3, 3], F[1:, :3, 3])


def test_contact_set_case1_thick_tendril(thick: Any, tmp_path: Path) -> None:
    """MuJoCo's contacts of the coiled tendril are tendrilsim's, on a clear margin.

    tendrilsim stops each coiling section at clearance ``radius + 1e-9 m`` (its contact tolerance);
    the nearest chord not touching is 17 nm farther. Capsules of ``radius + 5 nm`` must touch
    exactly the chords within ``capsule radius - eps`` of the support and no chord farther than
    ``capsule radius + eps`` (``eps = 0.1 nm``; MuJoCo's distances agree to 1e-12 m); capsules of
    ``radius`` (clearance positive everywhere) none.
    """
    result, radius = thick
    eps = 1e-10
    for capsule in (radius + 5e-9, radius):
        st = export_state(result, "final", radius=capsule)
        s = st.supports[0]
        c = _chord_clearance(st, Cylinder(s["center"], s["axis"], s["radius"], s["length"]))
        m, d = _load(st, tmp_path / "thick.xml")
        got = _contacts(m, d)
        touching = {i for i in range(st.n) if c[i] <= capsule - eps}
        apart = {i for i in range(st.n) if c[i] >= capsule + eps}
        assert len(touching) + len(apart) == st.n  # no chord in the ambiguous band
        assert {i for i, _ in got} == touching
        for (i, _), dist in got.items():
            assert abs(dist - (c[i] - capsule)) < 1e-12
        if capsule == radius:
            assert np.all(c > radius) and got == {}
        else:
            assert len(touching) > 25  # the coil's chords


def test_contact_set_equals_the_simulators(thick: Any, tmp_path: Path) -> None:
    """At the grasp (before the pull), capsules of ``radius + report_tolerance`` touch the support
    at exactly the summary's ``contact_sections`` (from the first contact on)."""
    result, radius = thick
    summary = result.summary
    capsule = radius + summary["report_tolerance"]
    st = export_state(result, result.fc_start, radius=capsule)
    s = st.supports[0]
    c = _chord_clearance(st, Cylinder(s["center"], s["axis"], s["radius"], s["length"]))
    assert np.all(np.abs(c - capsule) > 1e-9)  # unambiguous
    m, d = _load(st, tmp_path / "grasp.xml")
    first = summary["first_contact"]["section"]
    got = sorted(i for i, _ in _contacts(m, d) if i >= first)
    assert got == summary["contact_sections"] and len(got) == 52


def test_contact_sets_random_shapes(rng: np.random.Generator, tmp_path: Path) -> None:
    """Cylinders (finite and infinite), spheres and planes near random chains.

    The capsules have the exported state's chord lengths: the other states checked change the
    bending planes only. Penetration depths are compared for spheres and planes only: for a chord
    deep in a cylinder, MuJoCo's depth (the smallest separating translation) is not the deepest
    point's depth.
    """
    n, radius, eps = 40, 5e-5, 1e-9
    checked = touched = 0
    for _ in range(6):
        st0 = _random_state(rng, n, radius=radius)
        F = st0.frames()
        i, j = rng.integers(0, n, 2)
        u = _rotation(rng)[:, 0]
        shapes: list[tuple[dict[str, Any], Cylinder | Sphere | Plane]] = []
        length = None if rng.random() < 0.5 else float(rng.uniform(2e-3, 2e-2))
        cyl_r = float(rng.uniform(3e-4, 2e-3))
        center = F[i, :3, 3] + _rotation(rng)[:, 0] * (cyl_r + rng.uniform(-1e-4, 1e-4))
        shapes.append(
            (
                {
                    "kind": "cylinder",
                    "center": center,
                    "axis": u,
                    "radius": cyl_r,
                    "length": length,
                },
                Cylinder(center, u, cyl_r, length),
            )
        )
        sph_r = float(rng.uniform(2e-4, 2e-3))
        sc = F[j, :3, 3] + _rotation(rng)[:, 0] * (sph_r + rng.uniform(-1e-4, 1e-4))
        shapes.append(({"kind": "sphere", "center": sc, "radius": sph_r}, Sphere(sc, sph_r)))
        normal = _rotation(rng)[:, 0]
        point = F[rng.integers(0, n + 1), :3, 3] - normal * rng.uniform(-1e-4, 1e-4)
        shapes.append(({"kind": "plane", "point": point, "normal": normal}, Plane(point, normal)))
        st = ExportState(
            st0.curvature, st0.phi, st0.length, base=st0.base, limit_angle=LIMIT,
            radius=radius, supports=tuple(s for s, _ in shapes),
        )  # fmt: skip
        m, d = _load(st, tmp_path / "shapes.xml")
        names = [f"{st.supports[k]['role']}{k}" for k in range(len(shapes))]
        for trial in range(4):  # the model's state, then others with the same chord lengths
            phi = rng.uniform(-np.pi, np.pi, n)
            moved = ExportState(st.curvature, phi, st.length, base=st.base) if trial else st
            d.qpos[:] = _qpos(m, moved)
            got = _contacts(m, d)
            for name, (_, shape) in zip(names, shapes, strict=True):
                c = _chord_clearance(moved, shape)
                for sec in range(n):
                    checked += 1
                    if c[sec] <= radius - eps:
                        assert (sec, name) in got, (name, sec, c[sec] - radius)
                        if not name.startswith("support"):  # sphere, plane: same depth
                            assert abs(got[(sec, name)] - (c[sec] - radius)) < 1e-12
                        touched += 1
                    elif c[sec] >= radius + eps:
                        assert (sec, name) not in got, (name, sec, c[sec] - radius)
    assert touched > 10
