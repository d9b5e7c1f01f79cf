"""Geometry of the views (no plotting library): spring, occlusion, tendril shape, supports."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.result import Result
from tendrilsim.viz import _scene as S

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def case1() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))


@pytest.fixture(scope="module")
def case2() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case2.toml"))


def _torsion_signs(P: np.ndarray) -> np.ndarray:
    d = np.diff(P, axis=0)
    return np.sign(np.einsum("ij,ij->i", np.cross(d[:-2], d[1:-1]), d[2:]))


class TestSpring:
    def test_none_before_the_pull_and_in_runs_without_one(self, case1: Result, case2: Result):
        assert S.fc_spring(case1, case1.fc_start - 1.0) is None
        assert S.fc_spring(case1, 0.0) is None
        assert S.fc_spring(case2, float(case2.time[-1])) is None

    @pytest.mark.parametrize("frac", [0.1, 0.5, 1.0])
    def test_ends_length_diameter_and_perversion(self, case1: Result, frac: float):
        r = case1
        t = r.fc_start + frac * (r.fc_end - r.fc_start)
        P = S.fc_spring(r, t, S.supports_of(r), n_points=2001)
        assert P is not None
        frames = r.frames_at(t)
        m = r.fc_sections
        # its ends are the stem and the first contact's section end
        np.testing.assert_allclose(P[0], frames[0, :3, 3], atol=1e-12)
        np.testing.assert_allclose(P[-1], frames[m, :3, 3], atol=1e-12)
        # the wire keeps its length (the FC sections' length before the pull)
        wire = float(np.sum(r.section_length[:m]))
        length = float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))
        assert length == pytest.approx(wire, rel=1e-4)
        # every point is at D / 2 from the helix axis, parallel to the stem-contact line
        D = r.summary["free_coiling"]["coil_diameter"]
        u = (P[-1] - P[0]) / np.linalg.norm(P[-1] - P[0])
        w = P - P[0]
        radial = w - (w @ u)[:, None] * u
        # least-squares circle through the points seen along the axis (Kasa fit)
        a1 = np.cross(u, [0.0, 0.0, 1.0] if abs(u[2]) < 0.9 else [1.0, 0.0, 0.0])
        a1 /= np.linalg.norm(a1)
        a2 = np.cross(u, a1)
        xy = np.column_stack([radial @ a1, radial @ a2])
        A = np.column_stack([2 * xy, np.ones(len(xy))])
        (cx, cy, c), *_ = np.linalg.lstsq(A, np.sum(xy**2, axis=1), rcond=None)
        radius = math.sqrt(c + cx**2 + cy**2)
        assert radius == pytest.approx(D / 2, rel=1e-6)
        centre = cx * a1 + cy * a2
        # two helices of opposite handedness: torsion changes sign once, in the middle
        sg = _torsion_signs(P)
        n = sg.size
        first, second = sg[: int(0.3 * n)], sg[int(0.7 * n) :]
        assert np.all(first == first[0]) and np.all(second == -first[0])
        # zero net twist: the azimuth about the axis comes back to where it started
        e1 = (radial[0] - centre) / np.linalg.norm(radial[0] - centre)
        e2 = np.cross(u, e1)
        q = radial - centre
        ang = np.unwrap(np.arctan2(q @ e2, q @ e1))
        assert abs(ang[-1] - ang[0]) < 1e-6
        assert np.max(np.abs(ang - ang[0])) > 0.5  # and it does turn

    def test_coils_away_from_the_support(self, case1: Result):
        r = case1
        P = S.fc_spring(r, r.fc_end, S.supports_of(r))
        assert P is not None
        sup = S.supports_of(r)[0]
        mid = P[P.shape[0] // 2]
        w = mid - sup.center
        rho = np.linalg.norm(w - (w @ sup.axis) * sup.axis)
        assert rho > sup.radius


class TestTendrilShape:
    def test_parts_join_and_tip_matches_the_result(self, case1: Result):
        r = case1
        sup = S.supports_of(r)
        for k in range(0, r.time.size, 17):
            t = float(r.time[k])
            sh = S.tendril_shape(r, t, sup)
            np.testing.assert_allclose(sh.gc[-1], r.tip_position[k], atol=1e-12)
            np.testing.assert_allclose(sh.fc[0], r.stem_position[k], atol=1e-12)
            np.testing.assert_allclose(sh.fc[-1], sh.gc[0], atol=1e-12)
            assert sh.phase == int(r.phase[k])
            assert sh.spring == (r.fc_start < t and r.fc_sections > 0)

    def test_centreline_points_are_on_the_arcs(self, case1: Result):
        # sampled arcs: consecutive points are chords of the sections, shorter than their arcs
        r = case1
        t = float(r.fc_start)
        P = S.tendril_centreline(r, t, per_section=8)
        length = float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))
        assert length == pytest.approx(float(np.sum(r.section_length)), rel=1e-3)
        assert length <= float(np.sum(r.section_length)) + 1e-15

    def test_phase_at_samples(self, case1: Result):
        for t, p in zip(case1.time, case1.phase, strict=True):
            assert S.phase_at(case1, float(t)) == int(p)


class TestOcclusion:
    def test_cylinder_hides_what_is_behind(self):
        cyl = S.SupportGeometry(
            "cylinder", "support", None, np.zeros(3), np.array([0, 0, 1.0]), 1.0
        )
        view = np.array([1.0, 0.0, 0.0])  # the viewer is at +x
        pts = np.array(
            [
                [2.0, 0.0, 0.0],  # in front
                [-2.0, 0.0, 0.0],  # behind
                [1.0, 0.0, 0.0],  # on the front surface
                [-1.0, 0.0, 0.0],  # on the back surface
                [-2.0, 1.5, 0.0],  # behind but beside it
                [math.cos(2.0), math.sin(2.0), 0.0],  # on the surface, far side
            ]
        )
        hidden = S.occluded(pts, view, [cyl])
        assert hidden.tolist() == [False, True, False, True, False, True]

    def test_finite_cylinder_and_sphere(self):
        cyl = S.SupportGeometry(
            "cylinder", "support", None, np.zeros(3), np.array([0, 0, 1.0]), 1.0, 2.0
        )
        sph = S.SupportGeometry("sphere", "obstacle", None, np.array([0, 5.0, 0]), np.zeros(3), 1)
        view = np.array([1.0, 0.0, 0.0])
        pts = np.array([[-2.0, 0.0, 0.5], [-2.0, 0.0, 3.0], [-3.0, 5.0, 0.0], [3.0, 5.0, 0.0]])
        assert S.occluded(pts, view, [cyl, sph]).tolist() == [True, False, True, False]


class TestSupports:
    def test_from_summary(self, case1: Result):
        (s,) = S.supports_of(case1)
        assert s.kind == "cylinder" and s.role == "support"
        np.testing.assert_allclose(s.center, [0.01, 0.01, 0.0])
        assert s.radius == pytest.approx(1e-3)
        assert "D = 2 mm" in s.label

    def test_old_result_without_supports_warns(self, case1: Result, tmp_path: Path):
        case1.save(tmp_path / "r")
        js = tmp_path / "r" / "summary.json"
        summary = json.loads(js.read_text())
        del summary["supports"]
        js.write_text(json.dumps(summary))
        r = tendrilsim.load_result(tmp_path / "r")
        with pytest.warns(UserWarning, match="does not store its supports"):
            assert S.supports_of(r) == []

    def test_bounds_hold_the_run(self, case1: Result):
        lo, hi = S.scene_bounds(case1, S.supports_of(case1))
        for P in (case1.tip_position, case1.stem_position):
            assert np.all(P >= lo) and np.all(P <= hi)

    def test_runs_share_points(self):
        assert S.runs(np.array([0, 0, 1, 1, 1, 0])) == [(0, 2, 0), (1, 5, 1), (4, 6, 0)]
        assert S.runs(np.array([], dtype=bool)) == []
