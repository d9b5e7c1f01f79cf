"""The discretised elastic rod (tendrilsim.mechanics._rod) against beam theory."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tendrilsim.geometry import Cylinder
from tendrilsim.mechanics._rod import RodSpring, cantilever_tip_deflection, solve_rod

EI, EA, L = 0.1, 1.0e5, 0.3  # N m^2, N, m


def _cantilever(n: int, q: float, **kw):
    return solve_rod(
        np.full(n, L / n),
        base=[0, 0, 0],
        base_direction=[1, 0, 0],
        bending_stiffness=EI,
        axial_stiffness=EA,
        load_per_length=[0, 0, -q],
        **kw,
    )


def test_cantilever_under_its_weight_converges_to_w_l4_over_8_ei_at_second_order():
    # small deflection (tip / L ~ 3e-4), so the linear beam's w L^4 / (8 E I) is the limit
    q = 0.01
    ref = cantilever_tip_deflection(q, L, EI)  # 1.0125e-4 m by hand: 0.01 * 0.3**4 / 0.8
    assert ref == pytest.approx(0.01 * 0.3**4 / 0.8, rel=1e-12)
    errs = []
    for n in (10, 20, 40, 80):
        s = _cantilever(n, q)
        assert s.converged and s.stable
        errs.append(-s.points[-1, 2] / ref - 1.0)
    # measured: 1.0e-2, 2.5e-3, 6.2e-4, 1.6e-4 (fourfold per doubling)
    assert errs[-1] < 2e-4
    for a, b in itertools.pairwise(errs):
        assert a / b == pytest.approx(4.0, rel=0.05)


def test_cantilever_tip_force_is_p_l3_over_3_ei():
    # a spring that pulls at its force limit from far below acts as a constant tip force P
    P, n = 0.01, 80
    far = RodSpring(index=n, anchor=(L, 0.0, -1.0e6), rest_length=0.0, stiffness=1.0, force_limit=P)
    s = _cantilever(n, 0.0, springs=[far])
    ref = P * L**3 / (3 * EI)  # 9e-4 m (Timoshenko & Gere)
    assert -s.points[-1, 2] == pytest.approx(ref, rel=2e-3)
    assert s.spring_forces[0] == pytest.approx(P, rel=1e-12)


def test_propped_cantilever_rests_on_a_bar_with_three_eighths_of_its_weight():
    # a bar whose top touches the straight rod's tip from below: a propped cantilever, whose
    # prop carries 3 q L / 8 (uniform load; Roark's formulas, table 8.1 case 2e)
    q, r, n = 0.05, 2e-3, 60
    bar = Cylinder(center=[L, 0.0, -r - 1.5e-3], axis=[0, 1, 0], radius=1.5e-3, length=0.1)
    s = _cantilever(n, q, solids=[bar], radius=r, tolerance=1e-7)
    assert s.converged and s.stable
    assert s.penetration <= 1e-7
    assert float(s.contact_force[:, 2].sum()) == pytest.approx(3 * q * L / 8, rel=0.02)
    # without the bar the tip would sag q L^4 / (8 E I) = 0.5 mm, far more than the tolerance
    assert cantilever_tip_deflection(q, L, EI) > 1000 * 1e-7


def test_a_column_buckles_under_its_weight_at_greenhills_length_at_second_order():
    # a vertical column clamped at its foot buckles under its own weight at q l^3 / E I = 7.837
    # (Greenhill 1881; Timoshenko & Gere sec. 2.10): below, the straight balance is stable (and
    # shortened by q l^2 / (2 EA)); above, the solver leaves the straight saddle and sags
    q = 1.0
    lc = (7.837 * EI / q) ** (1 / 3)

    def column(n, f):
        return solve_rod(
            np.full(n, f * lc / n),
            base=[0, 0, 0],
            base_direction=[0, 0, 1],
            bending_stiffness=EI,
            axial_stiffness=EA,
            load_per_length=[0, 0, -q],
        )

    s = column(40, 0.95)
    assert s.converged and s.stable
    assert np.hypot(*s.points[-1, :2]) < 1e-9
    length = 0.95 * lc
    assert s.points[-1, 2] == pytest.approx(length - q * length**2 / (2 * EA), abs=1e-8)
    errs = []
    for n in (10, 20):
        lo, hi = 0.9, 1.1
        for _ in range(16):
            f = 0.5 * (lo + hi)
            s = column(n, f)
            bent = np.hypot(*s.points[-1, :2]) > 1e-6
            assert bent or (s.converged and s.stable)  # straight only while that is stable
            lo, hi = (lo, f) if bent else (f, hi)
        errs.append(1.0 - 0.5 * (lo + hi))
    # measured: 1.7e-3 (n = 10), 4.1e-4 (20), 9.1e-5 (40), 1.0e-5 (80)
    assert 0 < errs[1] < 5e-4
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.15)


def test_bad_rest_lengths_are_refused():
    with pytest.raises(ValueError, match="rest_lengths must be positive"):
        solve_rod(
            [0.1, 0.0],
            base=[0, 0, 0],
            base_direction=[0, 0, 1],
            bending_stiffness=1.0,
            axial_stiffness=1.0,
        )


def test_the_hessian_is_the_gradients_derivative():
    # the exact banded Hessian against central differences of the exact gradient, on a bent,
    # stretched rod with a spring (seeded)
    from tendrilsim.mechanics import _rod

    rng = np.random.default_rng(7)
    n, length = 12, 0.1
    sp = RodSpring(
        index=n, anchor=(0.015, 0.0, 0.1), rest_length=0.002, stiffness=80.0, force_limit=12.0
    )
    rod = _rod._Rod(
        np.full(n, length / n),
        np.zeros(3),
        np.array([0.0, 0.0, 1.0]),
        0.6,
        1.5e5,
        np.array([0.0, 0.0, -0.5]),
        [sp],
        [],
        0.004,
    )
    s = np.linspace(0.0, length, n + 1)
    X = (s[1:, None] * np.array([0.0, 0.0, 1.0]) + rng.normal(0, 1e-3, (n, 3))).ravel()
    h = 1e-7
    fd = np.empty((3 * n, 3 * n))
    for j in range(3 * n):
        a, b = X.copy(), X.copy()
        a[j] += h
        b[j] -= h
        fd[:, j] = (rod.energy_grad(a)[1] - rod.energy_grad(b)[1]) / (2 * h)
    ab = rod.hessian_exact(X)
    H = np.zeros_like(fd)
    for j in range(3 * n):
        for i in range(max(0, j - 8), j + 1):
            H[i, j] = H[j, i] = ab[8 + i - j, j]
    assert np.abs(H - fd).max() < 1e-8 * np.abs(fd).max()  # measured 3e-11
