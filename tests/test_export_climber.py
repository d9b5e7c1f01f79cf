"""A climb's MJCF at a chosen time: MuJoCo loads it; its stem and tendrils are the result's
polylines at that sample, of the stem's and the tendril's radii; no tendril passes through the
pole (MuJoCo's own distance query); ``tendrilsim export CLIMB_RESULT --at TIME``."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tendrilsim.cli import main
from tendrilsim.climber import ClimberResult, load_climber_scenario, simulate_climber
from tendrilsim.errors import InputError
from tendrilsim.export import climber_mjcf, write_climber_mjcf

mujoco = pytest.importorskip("mujoco")

EX = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def climb(tmp_path_factory: pytest.TempPathFactory) -> tuple[ClimberResult, Path]:
    r = simulate_climber(load_climber_scenario(EX / "climb_pole.toml"))
    out = tmp_path_factory.mktemp("climb") / "run"
    r.save(out)
    return r, out


def _capsule_ends(m, name: str) -> tuple[np.ndarray, np.ndarray, float]:
    g = m.geom(name)
    axis = g.quat  # MuJoCo turns fromto into a centre, an orientation and a half-length
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, axis)
    z = R.reshape(3, 3)[:, 2]
    half = float(g.size[1])
    return g.pos - half * z, g.pos + half * z, float(g.size[0])


@pytest.mark.parametrize("at", ["final", "150 s"])
def test_the_scene_is_the_results_sample(climb, at: str, tmp_path: Path) -> None:
    r, _ = climb
    spec = write_climber_mjcf(r, tmp_path / "c.xml", at)
    k = spec.sample
    t = 150.0 if at == "150 s" else float(r.time[-1])
    assert k == int(np.argmin(np.abs(r.time - t)))
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "c.xml"))
    stem = r.stem_shape[k]  # the stem's body: its rod's balance, base to top
    assert np.all(np.isfinite(stem))
    assert len(spec.stem) == stem.shape[0] - 1  # one capsule between consecutive points
    r_stem = r.summary["stem"]["radius"]
    for name in spec.stem:
        i = int(name[4:])
        a, b, radius = _capsule_ends(m, name)
        ends = sorted([a, b], key=lambda p: float(np.linalg.norm(p - stem[i])))
        np.testing.assert_allclose(ends[0], stem[i], atol=1e-12)
        np.testing.assert_allclose(ends[1], stem[i + 1], atol=1e-12)
        assert radius == pytest.approx(r_stem, rel=1e-15)
    # every tendril started by then, and only those
    started = {c for c in range(r.cycle_node.shape[0])
               if np.isfinite(r.tendril_points[k, c]).all(axis=1).sum() >= 2}  # fmt: skip
    assert set(spec.tendrils) == started
    for c, names in spec.tendrils.items():  # each drawn from its node
        a, b, _ = _capsule_ends(m, names[0])
        node = r.stem_points[k, r.cycle_node[c]]
        start = min((a, b), key=lambda p: float(np.linalg.norm(p - node)))
        np.testing.assert_allclose(start, node, atol=1e-12)
    if at == "150 s":
        assert 0 < len(started) < r.cycle_node.shape[0]  # the climb is under way
    assert m.site("top").id >= 0


def test_no_tendril_passes_through_the_pole(climb) -> None:
    """The tendrils' points in the file are outside the pole (by the tendril's radius); the
    anchored ones lie on it. MuJoCo's own distance between each capsule and the pole is at most
    the capsule's drawn radius plus the chord's sagitta below zero: a straight chord between two
    points on a circle of radius R cuts R - sqrt(R^2 - l^2 / 4) into it (l its length)."""
    r, _ = climb
    spec = climber_mjcf(r, "final")
    m = mujoco.MjModel.from_xml_string(spec.xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pole = r.summary["supports"][0]
    c0, axis, R = np.asarray(pole["center"]), np.asarray(pole["axis"]), pole["radius"]
    axis = axis / np.linalg.norm(axis)
    r_t = r.summary["tendril_radius"]

    def radial(p: np.ndarray) -> float:
        v = p - c0
        return float(np.linalg.norm(v - (v @ axis) * axis))

    fromto = np.zeros(6)
    anchored = 0
    for c, names in spec.tendrils.items():
        nearest = math.inf
        for n in names:
            a, b, drawn = _capsule_ends(m, n)
            for p in (a, b):
                assert radial(p) >= R + r_t - 1e-9, (c, n, radial(p) - R)
                nearest = min(nearest, radial(p) - R)
            length = float(np.linalg.norm(b - a))
            sagitta = R - math.sqrt(max(R * R - 0.25 * length * length, 0.0))
            dist = mujoco.mj_geomDistance(m, d, m.geom(n).id, m.geom("support0").id, 1.0, fromto)
            assert dist >= -(drawn + sagitta) - 1e-7, (c, n, dist)
        if r.cycle_status[c] == "anchored":
            anchored += 1
            assert nearest < 1e-6, (c, nearest)  # the coil is on the pole
    assert anchored == len(r.summary["anchors"]) >= 1


def test_cli_exports_a_climb(climb, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    _, out = climb
    xml = tmp_path / "climb.xml"
    assert main(["export", str(out), "--at", "150 s", "-o", str(xml)]) == 0
    assert capsys.readouterr().out.startswith(f"MJCF  {xml}  (climb: t = ")
    mujoco.MjModel.from_xml_path(str(xml))
    assert main(["export", str(out), "--at", "1e6 s", "-o", str(tmp_path / "x.xml")]) == 2
    assert "outside the climb" in capsys.readouterr().err
    assert not (tmp_path / "x.xml").exists()
    assert main(["export", str(out), "--format", "urdf", "-o", str(tmp_path / "x.urdf")]) == 2
    assert "a climb is exported as MJCF" in capsys.readouterr().err
    with pytest.raises(InputError, match=r"--at: '-5 s' is outside the climb \(0 to "):
        climber_mjcf(climb[0], "-5 s")
    assert math.isfinite(climb[0].summary["tendril_radius"])
