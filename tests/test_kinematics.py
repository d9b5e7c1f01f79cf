"""Kinematics: closed form vs DH product, invariants, inverse, Jacobian, planar form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tendrilsim.kinematics import (
    arc_from_transform,
    chain_frames,
    dh_from_arc,
    dh_table,
    dh_transform,
    paper_section_transform,
    planar_chain,
    section_transform,
    section_transforms,
    tip_jacobian,
)

TWO_PI = 2.0 * np.pi


def _random_arcs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random arcs with bending angles in [-2 pi, 2 pi] and the special curvatures mixed in."""
    l = rng.uniform(1e-4, 0.05, n)
    theta = rng.uniform(-TWO_PI, TWO_PI, n)
    k = theta / l
    special = rng.choice(n, size=n // 10, replace=False)
    k[special[0::4]] = 0.0
    k[special[1::4]] = 1e-12
    k[special[2::4]] = -1e-12
    k[special[3::4]] = TWO_PI / l[special[3::4]]  # full circles
    phi = rng.uniform(-np.pi, np.pi, n)
    return k, l, phi


def _rot_vee(R: np.ndarray) -> np.ndarray:
    """Axis-angle vector of a rotation matrix (small-angle safe for what the tests need)."""
    angle = np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-12:
        return 0.5 * w
    return angle / (2.0 * np.sin(angle)) * w


class TestDHEqualsClosedForm:
    """DESIGN.md: the DH product and the closed form agree to 1e-12 (10,000 configurations)."""

    def test_wj_variant_equals_section_transform(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 10_000)
        worst = 0.0
        for ki, li, pi in zip(k, l, phi, strict=True):
            A = dh_transform(dh_table(ki, li, pi, "wj"))
            B = section_transform(ki, li, pi)
            worst = max(worst, float(np.abs(A - B).max()))
        assert worst < 1e-12

    def test_paper_variant_equals_corrected_eq9(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 10_000)
        worst = 0.0
        for ki, li, pi in zip(k, l, phi, strict=True):
            A = dh_transform(dh_table(ki, li, pi, "paper"))
            B = paper_section_transform(ki, li, pi)
            worst = max(worst, float(np.abs(A - B).max()))
        assert worst < 1e-12

    def test_paper_form_bends_toward_phi_plus_pi(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 500)
        for ki, li, pi in zip(k, l, phi, strict=True):
            A = paper_section_transform(ki, li, pi)
            np.testing.assert_allclose(A, section_transform(ki, li, pi + np.pi), atol=1e-14)
            np.testing.assert_allclose(A, section_transform(-ki, li, pi), atol=1e-14)

    def test_dh_values_hand_case(self) -> None:
        # Hand: k l = pi/2, phi = 0 -> h = pi/4; wj: theta1 = atan2(-cos h, sin h) = -pi/4,
        # theta2 = asin(0) = 0, d3 = l sinc(pi/4) = l * (sqrt(2)/2)/(pi/4) = 2 sqrt(2) l / pi.
        l = 0.01
        q = dh_from_arc(np.pi / 2 / l, l, 0.0, "wj")
        np.testing.assert_allclose(
            q, [-np.pi / 4, 0.0, 2 * np.sqrt(2) * l / np.pi, 0.0, np.pi / 4], atol=1e-15
        )
        qp = dh_from_arc(np.pi / 2 / l, l, 0.0, "paper")
        # paper: theta1 = atan2(cos h, -sin h) = 3 pi/4, theta3 = theta2 + pi, theta4 = theta1 + pi
        np.testing.assert_allclose(qp, [3 * np.pi / 4, 0.0, q[2], np.pi, 7 * np.pi / 4], atol=1e-15)

    def test_bad_variant(self) -> None:
        with pytest.raises(ValueError, match="variant"):
            dh_from_arc(1.0, 0.01, 0.0, "dh")  # type: ignore[arg-type]


class TestSectionTransform:
    def test_quarter_circle_by_hand(self) -> None:
        # Hand: a quarter circle of radius r in the x-z plane ends at (r, 0, r), its tangent +x.
        r = 0.02
        T = section_transform(1 / r, np.pi * r / 2, 0.0)
        np.testing.assert_allclose(T[:3, 3], [r, 0, r], atol=1e-15)
        np.testing.assert_allclose(T[:3, 2], [1, 0, 0], atol=1e-15)
        # toward phi = pi/2 it ends at (0, r, r)
        T = section_transform(1 / r, np.pi * r / 2, np.pi / 2)
        np.testing.assert_allclose(T[:3, 3], [0, r, r], atol=1e-15)

    def test_straight_section(self) -> None:
        T = section_transform(0.0, 0.03, 1.0)
        expected = np.eye(4)
        expected[2, 3] = 0.03
        np.testing.assert_array_equal(T, expected)

    def test_full_circle_is_identity(self) -> None:
        l = 0.01
        T = section_transform(TWO_PI / l, l, 0.7)
        np.testing.assert_allclose(T, np.eye(4), atol=1e-15)

    def test_rotations_orthonormal(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 2000)
        T = section_transforms(k, l, phi)
        R = T[:, :3, :3]
        np.testing.assert_allclose(
            np.einsum("nji,njk->nik", R, R), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
        )
        np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)
        np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0, 0, 0, 1.0], (2000, 4)))

    def test_arc_length(self) -> None:
        # The section's curve, subdivided into 2000 sub-sections, has polygon length -> l.
        k, l, phi = 140.0, 0.04, 0.4  # bending angle 5.6 rad
        m = 2000
        frames = chain_frames(np.full(m, k), np.full(m, l / m), np.zeros(m))
        seg = np.linalg.norm(np.diff(frames[:, :3, 3], axis=0), axis=1)
        # polygon of m chords of a circle: total = l sinc(k l / 2m) -> relative defect (kl/m)^2/24
        assert seg.sum() == pytest.approx(l * np.sinc(k * l / (2 * m) / np.pi), rel=1e-12)
        np.testing.assert_allclose(frames[-1], section_transform(k, l, 0.0), atol=1e-12)
        assert phi  # the subdivision above is in the section's own plane

    def test_continuity_at_zero_curvature(self) -> None:
        l, phi = 0.02, 0.3
        T0 = section_transform(0.0, l, phi)
        for k in (1e-3, 1e-6, 1e-9, 1e-12, -1e-12):
            # first order in k: rotation entries move by <= |theta| = l |k| (sin theta <= theta),
            # the position by <= l^2 |k| / 2 ((1 - cos kl)/k <= k l^2 / 2)
            d = np.abs(section_transform(k, l, phi) - T0)
            assert d[:3, :3].max() <= l * abs(k) + 1e-17
            assert d[:3, 3].max() <= l * l * abs(k) / 2 + 1e-17

    def test_negative_curvature_is_opposite_plane(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 300)
        np.testing.assert_allclose(
            section_transforms(-k, l, phi), section_transforms(k, l, phi + np.pi), atol=1e-14
        )

    def test_batched_equals_single(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 200)
        batch = section_transforms(k, l, phi)
        for i in range(200):
            np.testing.assert_array_equal(batch[i], section_transform(k[i], l[i], phi[i]))

    def test_broadcast_scalars(self) -> None:
        T = section_transforms([1.0, 2.0, 3.0], 0.01, 0.0)
        assert T.shape == (3, 4, 4)
        np.testing.assert_array_equal(T[1], section_transform(2.0, 0.01, 0.0))
        assert section_transforms(1.0, 0.01, 0.0).shape == (1, 4, 4)

    @pytest.mark.parametrize(
        ("args", "name"),
        [
            ((np.nan, 0.01, 0.0), "curvature"),
            ((1.0, np.inf, 0.0), "length"),
            ((1.0, -0.01, 0.0), "length"),
            ((1.0, 0.01, np.nan), "phi"),
        ],
    )
    def test_bad_input(self, args: tuple[float, float, float], name: str) -> None:
        with pytest.raises(ValueError, match=name):
            section_transform(*args)
        with pytest.raises(ValueError, match=name):
            section_transforms(*args)
        with pytest.raises(ValueError, match=name):
            chain_frames(*args)

    def test_mismatched_shapes(self) -> None:
        with pytest.raises(ValueError, match="broadcast"):
            section_transforms([1.0, 2.0], [0.01, 0.02, 0.03], 0.0)
        with pytest.raises(ValueError, match="scalar"):
            section_transform(np.array([1.0, 2.0]), 0.01, 0.0)  # type: ignore[arg-type]


class TestChain:
    def test_chain_equals_sequential_products(self, rng: np.random.Generator) -> None:
        k, l, phi = _random_arcs(rng, 100)
        base = section_transform(30.0, 0.02, 1.1)
        base[:3, 3] += [0.1, -0.2, 0.3]
        frames = chain_frames(k, l, phi, base)
        T = base.copy()
        np.testing.assert_array_equal(frames[0], base)
        for i in range(100):
            T = T @ section_transform(k[i], l[i], phi[i])
            np.testing.assert_allclose(frames[i + 1], T, atol=1e-13)

    def test_circle_of_sections(self) -> None:
        # Hand: n sections of k = 2 pi / L in one plane close a circle of circumference L.
        n, L = 100, 0.05
        frames = chain_frames(TWO_PI / L, L / n, np.zeros(n))
        np.testing.assert_allclose(frames[-1], np.eye(4), atol=1e-14)
        r = L / TWO_PI
        np.testing.assert_allclose(frames[n // 2, :3, 3], [2 * r, 0, 0], atol=1e-15)

    def test_out_argument(self) -> None:
        out = np.empty((4, 4, 4))
        res = chain_frames([1.0, 2.0, 3.0], 0.01, 0.0, out=out)
        assert res is out
        with pytest.raises(ValueError, match="out"):
            chain_frames([1.0, 2.0, 3.0], 0.01, 0.0, out=np.empty((3, 4, 4)))

    def test_bad_base(self) -> None:
        with pytest.raises(ValueError, match="base"):
            chain_frames([1.0], 0.01, 0.0, base=np.ones((4, 4)))
        with pytest.raises(ValueError, match="base"):
            chain_frames([1.0], 0.01, 0.0, base=np.eye(3))


class TestInverse:
    def test_round_trip(self, rng: np.random.Generator) -> None:
        l = rng.uniform(1e-3, 0.05, 2000)
        theta = rng.uniform(-0.999 * TWO_PI, 0.999 * TWO_PI, 2000)
        phi = rng.uniform(-np.pi, np.pi, 2000)
        for ki, li, pi in zip(theta / l, l, phi, strict=True):
            T = section_transform(ki, li, pi)
            k2, l2, p2 = arc_from_transform(T)
            assert l2 == pytest.approx(li, rel=1e-9)
            assert k2 >= 0.0
            np.testing.assert_allclose(section_transform(k2, l2, p2), T, atol=1e-12)

    def test_straight(self) -> None:
        T = section_transform(0.0, 0.02, 0.0)
        assert arc_from_transform(T) == (0.0, pytest.approx(0.02), 0.0)

    def test_unreachable_twist(self) -> None:
        T = np.eye(4)
        T[2, 3] = 0.01
        c, s = np.cos(0.3), np.sin(0.3)
        T[:2, :2] = [[c, -s], [s, c]]  # a twist about z: no constant-curvature section does this
        with pytest.raises(ValueError, match="not reachable"):
            arc_from_transform(T)

    def test_unreachable_position(self) -> None:
        T = section_transform(50.0, 0.02, 0.0)
        T[0, 3] += 0.005
        with pytest.raises(ValueError, match="not reachable"):
            arc_from_transform(T)

    def test_not_a_transform(self) -> None:
        with pytest.raises(ValueError, match="T must"):
            arc_from_transform(np.ones((4, 4)))


class TestJacobian:
    def test_against_central_differences(self, rng: np.random.Generator) -> None:
        n = 12
        k = rng.uniform(-150, 150, n)
        k[3] = 0.0  # straight section: the phi column is zero there, the k column is not
        l = np.full(n, 0.004)
        phi = rng.uniform(-np.pi, np.pi, n)
        base = section_transform(20.0, 0.01, 0.5)
        J = tip_jacobian(k, l, phi, base)
        tip = chain_frames(k, l, phi, base)[-1]
        eps = 1e-6
        num = np.zeros_like(J)
        for i in range(n):
            for c, arr in ((0, k), (1, phi)):
                a, b = arr.copy(), arr.copy()
                a[i] += eps
                b[i] -= eps
                args_a = (a, l, phi) if c == 0 else (k, l, a)
                args_b = (b, l, phi) if c == 0 else (k, l, b)
                Ta, Tb = chain_frames(*args_a, base)[-1], chain_frames(*args_b, base)[-1]
                num[:3, 2 * i + c] = (Ta[:3, 3] - Tb[:3, 3]) / (2 * eps)
                dR = (Ta[:3, :3] - Tb[:3, :3]) / (2 * eps) @ tip[:3, :3].T
                num[3:, 2 * i + c] = [dR[2, 1], dR[0, 2], dR[1, 0]]
        # central differences: error ~ eps^2 * third derivative; generous 1e-7 absolute
        np.testing.assert_allclose(J, num, atol=1e-7)
        np.testing.assert_allclose(J[:, 7], 0.0, atol=1e-15)  # phi of the straight section

    def test_hand_single_straight_section(self) -> None:
        # Hand: straight section of length l, bending it (dk) at phi = 0 moves the tip by
        # d/dk (1 - cos kl)/k |_{k=0} = l^2 / 2 along +x and turns it by l about +y.
        l = 0.03
        J = tip_jacobian([0.0], [l], [0.0])
        np.testing.assert_allclose(J[:, 0], [l * l / 2, 0, 0, 0, l, 0], atol=1e-16)

    def test_small_curvature_is_smooth(self) -> None:
        J0 = tip_jacobian([0.0, 0.0], [0.01, 0.01], [0.2, -0.4])
        J1 = tip_jacobian([1e-7, -1e-7], [0.01, 0.01], [0.2, -0.4])
        assert np.abs(J1 - J0).max() < 1e-8


class TestPlanar:
    def test_planar_equals_3d(self, rng: np.random.Generator) -> None:
        n = 50
        k = rng.uniform(-200, 200, n)
        l = rng.uniform(1e-3, 5e-3, n)
        phi = np.where(rng.random(n) < 0.5, 0.0, np.pi)
        pos, heading = planar_chain(k, l, phi)
        frames = chain_frames(k, l, phi)
        np.testing.assert_allclose(pos, frames[:, :3, 3][:, [0, 2]], atol=1e-14)
        np.testing.assert_allclose(frames[:, 1, 3], 0.0, atol=1e-15)
        tangent = frames[:, :3, 2]
        np.testing.assert_allclose(np.sin(heading), tangent[:, 0], atol=1e-13)
        np.testing.assert_allclose(np.cos(heading), tangent[:, 2], atol=1e-13)

    def test_heading_and_origin(self) -> None:
        # Hand: one straight section of length 1 at heading pi/2 from origin (1, 2) ends at (2, 2).
        pos, heading = planar_chain([0.0], [1.0], heading=np.pi / 2, origin=(1.0, 2.0))
        np.testing.assert_allclose(pos[-1], [2.0, 2.0], atol=1e-15)
        assert heading[-1] == pytest.approx(np.pi / 2)

    def test_out_of_plane_rejected(self) -> None:
        with pytest.raises(ValueError, match="phi"):
            planar_chain([1.0], [0.01], [0.5])


@pytest.mark.parametrize("variant", ["paper", "wj"])
def test_dh_from_arcs_is_dh_from_arc_of_each_section(variant: str) -> None:
    from tendrilsim.kinematics import dh_from_arc, dh_from_arcs

    rng = np.random.default_rng(10)
    k = rng.uniform(-300.0, 300.0, 50)
    k[:3] = 0.0  # straight sections: d3 is the length
    l = rng.uniform(0.0, 1e-3, 50)
    p = rng.uniform(-np.pi, np.pi, 50)
    q = dh_from_arcs(k, l, p, variant)  # type: ignore[arg-type]
    ref = np.array([dh_from_arc(a, b, c, variant) for a, b, c in zip(k, l, p, strict=True)])  # type: ignore[arg-type]
    np.testing.assert_allclose(q, ref, rtol=0, atol=1e-15)


def test_helix_chain_follows_a_helix() -> None:
    from tendrilsim.kinematics import chain_frames, helix_chain

    L, n, a, turns = 0.05, 2000, 1e-3, 4.0
    h = helix_chain(L, n, a, turns)
    # cos(alpha) = 2 pi a turns / L (the 50 mm wrap 4 times); kappa = cos^2 / a
    assert math.cos(h.pitch_angle) == pytest.approx(2 * math.pi * a * turns / L, rel=1e-12)
    assert h.kappa == pytest.approx(math.cos(h.pitch_angle) ** 2 / a, rel=1e-12)
    F = chain_frames(h.curvature, h.length, h.phi)
    T = F[:, :3, 2]
    u = T[:-1].mean(axis=0)  # over whole turns the tangents average to the helix axis
    u /= np.linalg.norm(u)
    # a helix's tangent keeps the pitch angle with the plane normal to its axis
    np.testing.assert_allclose(T @ u, math.sin(h.pitch_angle), atol=2e-3)
    # and its points keep the radius from the axis (through the centroid of whole turns)
    P = F[:, :3, 3]
    c = P[:-1].mean(axis=0)
    w = P - c
    radial = w - np.outer(w @ u, u)
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), a, rtol=2e-2)
    with pytest.raises(ValueError, match="cannot wind"):
        helix_chain(0.005, 10, 1e-3, 4.0)


def test_chain_frames_at_selected_ends_equal_the_full_chain() -> None:
    # reference: the full chain's frames at the same indices (repeated and end indices included)
    rng = np.random.default_rng(3)
    n = 500
    k = rng.normal(0.0, 50.0, n)
    k[100:200] = 30.0  # a run of equal sections (the cached trigonometry)
    length, phi = np.full(n, 1e-3), rng.uniform(-3.0, 3.0, n)
    full = chain_frames(k, length, phi)
    idx = np.array([0, 0, 3, 150, 250, 499, 500])
    np.testing.assert_allclose(chain_frames(k, length, phi, at=idx), full[idx], atol=1e-15)
    with pytest.raises(ValueError, match="ascending"):
        chain_frames(k, length, phi, at=[3, 2])
