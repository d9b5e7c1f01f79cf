"""The export's chain (Table 1, "wj"), its joint values and limits, and how states are resolved."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.errors import InputError
from tendrilsim.export import ExportState, export_state, joint_names, joint_values, to_urdf
from tendrilsim.export._chain import (
    FIXED,
    matrix_from_rpy,
    quat_from_matrix,
    rotation_to,
    rpy_from_matrix,
    section_bodies,
)
from tendrilsim.kinematics import dh_from_arc, dh_table, dh_transform, section_transform

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"


@pytest.fixture(scope="module")
def case1() -> tendrilsim.result.Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(CASE1))


def _arcs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    l = rng.uniform(0.0, 1e-3, n)
    k = rng.uniform(-1.0, 1.0, n) * 2 * np.pi / np.maximum(l, 1e-9)
    k[::7] = 0.0
    return k, l, rng.uniform(-np.pi, np.pi, n)


class TestJointValues:
    def test_equal_dh_from_arc_wj(self, rng: np.random.Generator) -> None:
        k, l, p = _arcs(rng, 500)
        q = joint_values(k, l, p)
        ref = np.array([dh_from_arc(a, b, c, "wj") for a, b, c in zip(k, l, p, strict=True)])
        assert q.shape == (500, 5)
        np.testing.assert_allclose(q, ref, rtol=0, atol=1e-15)

    def test_fixed_factors_and_joints_give_section_transform(
        self, rng: np.random.Generator
    ) -> None:
        k, l, p = _arcs(rng, 300)
        for a, b, c in zip(k, l, p, strict=True):
            q = joint_values(a, b, c)[0]
            (X1, ax1, an1), (X2, ax2, an2) = section_bodies(q)
            S = section_transform(a, b, c)
            np.testing.assert_allclose(X1 @ X2, S, rtol=0, atol=1e-14)
            np.testing.assert_allclose(X1 @ X2, dh_transform(dh_table(a, b, c, "wj")), atol=1e-14)
            # the chord body: at the section's start, z along the chord, of length d3
            np.testing.assert_allclose(X1[:3, 3], 0.0, atol=0)
            np.testing.assert_allclose(X1[:3, 2] * q[2], S[:3, 3], atol=1e-15)
            np.testing.assert_allclose(np.linalg.norm(ax1, axis=1), 1.0, atol=1e-15)
            np.testing.assert_allclose(np.linalg.norm(ax2, axis=1), 1.0, atol=1e-15)
            np.testing.assert_allclose(an1, 0.0, atol=1e-15)  # every joint at its body's origin
            np.testing.assert_allclose(an2, 0.0, atol=1e-15)
            # the slide is along the chord
            np.testing.assert_allclose(X2[:3, :3] @ ax2[0], [0, 0, 1], atol=1e-15)

    def test_moving_the_joints_in_the_body_frames(self, rng: np.random.Generator) -> None:
        """X(q + dq) == X(q) C1(dq1) C2(dq2) ..., each C_k about/along its axis and anchor."""

        def move(
            X: np.ndarray, axes: np.ndarray, anchors: np.ndarray, dqs: list[float]
        ) -> np.ndarray:
            T = X.copy()
            for u, a, dq in zip(axes, anchors, dqs, strict=True):
                C = np.eye(4)
                K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
                R = np.eye(3) + math.sin(dq) * K + (1 - math.cos(dq)) * K @ K
                C[:3, :3], C[:3, 3] = R, a - R @ a
                T = T @ C
            return T

        for _ in range(50):
            k, l, p = _arcs(rng, 2)
            q0, q1 = joint_values(k, l, p)
            (X1, ax1, an1), (X2, ax2, an2) = section_bodies(q0)
            B1 = move(X1, ax1, an1, [q1[0] - q0[0], q1[1] - q0[1]])
            S = np.eye(4)
            S[:3, 3] = ax2[0] * (q1[2] - q0[2])
            B2 = move(X2 @ S, ax2[1:], an2[1:], [q1[3] - q0[3], q1[4] - q0[4]])
            (Y1, _, _), (Y2, _, _) = section_bodies(q1)
            np.testing.assert_allclose(B1, Y1, atol=1e-14)
            np.testing.assert_allclose(B2, Y2, atol=1e-14)

    def test_names(self) -> None:
        assert joint_names(2)[:5] == ["s0_theta1", "s0_theta2", "s0_d3", "s0_theta3", "s0_theta4"]
        assert len(joint_names(3, "fixed")) == 12
        assert "s1_d3" not in joint_names(3, "fixed")


class TestRotations:
    def test_rpy_round_trip(self, rng: np.random.Generator) -> None:
        for _ in range(200):
            Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            Q *= np.sign(np.linalg.det(Q))
            np.testing.assert_allclose(matrix_from_rpy(*rpy_from_matrix(Q)), Q, atol=1e-14)
        for F in FIXED:  # gimbal lock included (pitch = -+pi/2)
            np.testing.assert_allclose(matrix_from_rpy(*rpy_from_matrix(F)), F, atol=1e-15)
        for e in (0.0, 1e-16, 1e-14, 1e-12, 1e-10, 1e-8):  # next to the lock
            for sign in (1.0, -1.0):
                r, y = rng.uniform(-np.pi, np.pi, 2)
                R = matrix_from_rpy(r, sign * (np.pi / 2 - e), y)
                np.testing.assert_allclose(matrix_from_rpy(*rpy_from_matrix(R)), R, atol=1e-15)

    def test_quat_and_rotation_to(self, rng: np.random.Generator) -> None:
        for _ in range(100):
            z = rng.normal(size=3)
            R = rotation_to(z)
            np.testing.assert_allclose(R[:, 2], z / np.linalg.norm(z), atol=1e-15)
            np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
            w, x, y, zz = quat_from_matrix(R)
            assert w >= 0 and abs(w * w + x * x + y * y + zz * zz - 1) < 1e-15
        np.testing.assert_allclose(rotation_to(np.array([0, 0, -1.0]))[:, 2], [0, 0, -1])


class TestLimits:
    def test_state_values_lie_in_the_limits(self, rng: np.random.Generator) -> None:
        limit = math.radians(60)
        n = 400
        l = np.full(n, 5e-4)
        k = rng.uniform(-1, 1, n) * limit / l
        k[:4] = [limit / l[0], -limit / l[0], 0.0, limit / l[0]]
        st = ExportState(k, rng.uniform(-np.pi, np.pi, n), l, limit_angle=limit)
        q = st.joint_values()
        lim = st.joint_limits()
        assert np.all(q >= lim[..., 0] - 1e-12) and np.all(q <= lim[..., 1] + 1e-12)

    def test_limits_above_pi(self, rng: np.random.Generator) -> None:
        n = 200
        l = np.full(n, 1e-3)
        k = rng.uniform(-1, 1, n) * 1.9 * np.pi / l
        st = ExportState(k, rng.uniform(-np.pi, np.pi, n), l, limit_angle=1.9 * np.pi)
        q, lim = st.joint_values(), st.joint_limits()
        assert np.all(q >= lim[..., 0] - 1e-12) and np.all(q <= lim[..., 1] + 1e-12)

    def test_bend_beyond_the_limit_is_refused(self) -> None:
        with pytest.raises(InputError, match="section 1 bends by 61 deg"):
            ExportState([0.0, math.radians(61) / 1e-3], [0, 0], [1e-3, 1e-3], limit_angle=1.0472)
        st = ExportState([0.0, math.radians(61) / 1e-3], [0, 0], [1e-3, 1e-3])
        assert np.all(np.isinf(st.joint_limits()[:, [0, 1, 3, 4]]))

    def test_bad_state(self) -> None:
        with pytest.raises(ValueError, match="one length"):
            ExportState([0.0, 1.0], [0.0], [1e-3, 1e-3])
        with pytest.raises(ValueError, match="base"):
            ExportState([0.0], [0.0], [1e-3], base=np.ones((4, 4)))
        with pytest.raises(InputError, match=r"supports\[0\]: kind"):
            ExportState([0.0], [0.0], [1e-3], supports=({"kind": "torus"},))


class TestExportState:
    def test_result_final_matches_frames(self, case1: tendrilsim.result.Result) -> None:
        st = export_state(case1, "final")
        np.testing.assert_array_equal(st.frames(), case1.final_frames())
        assert st.label == "final" and st.time == case1.summary["duration"]
        assert st.limit_angle == pytest.approx(math.radians(60), rel=1e-12)
        assert st.radius == 0.0 and st.supports[0]["kind"] == "cylinder"

    def test_times(self, case1: tendrilsim.result.Result) -> None:
        st = export_state(case1, "initial")
        np.testing.assert_allclose(st.frames(), case1.frames_at(0.0), atol=0)
        for at in (10.0, "10 s", "10", "10s"):
            st = export_state(case1, at)
            assert st.time == 10.0 and st.label == "t = 10 s"
            np.testing.assert_allclose(st.frames(), case1.frames_at(10.0), atol=0)

    @pytest.mark.parametrize(
        ("at", "match"),
        [
            ("1000 s", "outside the run"),
            (-1.0, "outside the run"),
            ("3 mm", "is not a time"),
            ("later", "as a time"),
            (float("nan"), "outside the run"),
        ],
    )
    def test_bad_times(self, case1: tendrilsim.result.Result, at: object, match: str) -> None:
        with pytest.raises(InputError, match=match) as info:
            export_state(case1, at, flag="--at")  # type: ignore[arg-type]
        assert info.value.problems[0].startswith("--at: ")

    def test_scenario_and_paths(self, case1: tendrilsim.result.Result, tmp_path: Path) -> None:
        st = export_state(CASE1, "final")
        np.testing.assert_allclose(st.frames(), case1.final_frames(), atol=1e-15)
        assert st.name == "paper case 1" and st.supports[0]["radius"] == pytest.approx(1e-3)
        case1.save(tmp_path / "r")
        for p in (tmp_path / "r", tmp_path / "r" / "summary.json", tmp_path / "r" / "result.npz"):
            st2 = export_state(p, "final", radius=2e-4)
            np.testing.assert_array_equal(st2.frames(), case1.final_frames())
            assert st2.radius == 2e-4
            assert st2.supports[0]["center"] == pytest.approx([0.01, 0.01, 0.0])

    def test_not_a_source(self, tmp_path: Path) -> None:
        (tmp_path / "x.stl").write_bytes(b"\x00solid")
        with pytest.raises(InputError, match="neither a scenario file"):
            export_state(tmp_path / "x.stl")
        with pytest.raises(InputError, match="no such file"):
            export_state(tmp_path / "missing.toml")
        (tmp_path / "empty").mkdir()
        with pytest.raises(InputError, match="not a tendrilsim result folder"):
            export_state(tmp_path / "empty")
        with pytest.raises(TypeError):
            export_state(42)  # type: ignore[arg-type]

    def test_old_result_without_supports_warns(
        self, case1: tendrilsim.result.Result, tmp_path: Path
    ) -> None:
        d = case1.save(tmp_path / "old")
        js = json.loads((d / "summary.json").read_text())
        del js["supports"]
        (d / "summary.json").write_text(json.dumps(js))
        with pytest.warns(UserWarning, match="does not record its supports"):
            st = export_state(d)
        assert st.supports == ()

    def test_files_are_written_atomically(self, tmp_path: Path) -> None:
        st = ExportState([0.0, 100.0], [0.0, 1.0], [1e-3, 1e-3], limit_angle=1.0, radius=1e-4)
        to_urdf(st, tmp_path / "t.urdf")
        names = sorted(p.name for p in tmp_path.iterdir())
        assert names == [".tendrilsim-manifest.json", "t.joints.json", "t.joints.yaml", "t.urdf"]
        assert (tmp_path / "t.urdf").stat().st_mode & 0o044  # readable by others, like open()


def test_result_folder_records_radius_and_limit(tmp_path: Path) -> None:
    # a result folder carries the tendril's radius and limit angle into the export's defaults
    sc = tendrilsim.load_scenario(
        Path(__file__).resolve().parents[1] / "examples" / "paper_case1_ideal.toml"
    )
    sc = sc.model_copy(update={"tendril": sc.tendril.model_copy(update={"radius": 1e-4})})
    out = tendrilsim.simulate(sc).save(tmp_path / "thick")
    state = export_state(out, "final")
    assert state.radius == 1e-4
    assert state.limit_angle == pytest.approx(math.radians(60))
    assert export_state(out, "final", radius=2e-4).radius == 2e-4
