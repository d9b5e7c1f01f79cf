"""The Cosserat-rod reference (validation/rod_reference.py, issue 20): its measurements on an
analytic helix, and one reduced rod case on PyElastica (skipped only where PyElastica is absent).

The full comparison table and the rod's resolution study are ``validation/coil_table.py``
(docs/paper-comparison.md); this is the CI's coarse check that the reference runs, settles and
agrees with the law on one row.
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))  # not a package

from rod_reference import RodCase, element_length, measure, mode_frequencies, stable_dt


def helix_positions(case: RodCase, alpha: float) -> np.ndarray:
    """A rod straight up to ``s_c`` then on the helix of heading ``alpha`` on the offset
    cylinder, as node positions (3, n + 1): the analytic reference for :func:`measure`."""
    a = case.R + case.r
    s = np.arange(case.n_elements + 1) * case.L / case.n_elements
    u = np.clip(s - case.s_c, 0.0, None)
    psi = u * math.sin(alpha) / a
    z = u * math.cos(alpha)
    pos = np.vstack([a * np.cos(psi), a * np.sin(psi), z])
    # the straight part, tangent at the contact (heading alpha there)
    t0 = np.array([0.0, math.sin(alpha), math.cos(alpha)])
    before = s < case.s_c
    pos[:, before] = np.array([a, 0.0, 0.0])[:, None] + (s[before] - case.s_c) * t0[:, None]
    return pos


def test_measure_on_an_analytic_helix() -> None:
    case = RodCase(n_elements=400, s_c=25e-3, r=0.25e-3, R=1e-3, stem="elastic")
    alpha = math.radians(60.0)
    m = measure(helix_positions(case, alpha), case)
    a = 1.25e-3
    # turns: s sin(alpha) / (2 pi a) over the 25 mm after the contact (DESIGN.md)
    assert m["turns"] == pytest.approx(25e-3 * math.sin(alpha) / (2 * math.pi * a), rel=1e-9)
    # the heading of every chord of a helix is alpha, to the chord's O(l^2) sagitta tilt
    assert m["heading"] == pytest.approx(alpha, abs=1e-3)
    assert m["grip"] and m["contact_fraction"] == 1.0
    assert m["wrapped_length"] == pytest.approx(25e-3, abs=case.L / case.n_elements)
    # points of a helix an arc u apart: d^2 = 2 a^2 (1 - cos(u sin(alpha) / a)) + (u cos alpha)^2,
    # least over u beyond half a turn's worth of arc on the cylinder (pi a, the simulator's rule)
    u = np.linspace(math.pi * a + case.L / case.n_elements, 25e-3, 200_001)
    d = np.sqrt(2 * a**2 * (1 - np.cos(u * math.sin(alpha) / a)) + (u * math.cos(alpha)) ** 2)
    assert m["self_distance"] == pytest.approx(d.min(), rel=0.01)
    # lifted off: the same helix on a radius 10 % larger is not in contact
    lifted = helix_positions(case, alpha) * np.array([[1.1], [1.1], [1.0]])
    assert not measure(lifted, case)["grip"]


def test_the_time_step_follows_the_stretch_wave() -> None:
    # the fastest mode of the reference (E = 10 MPa, rho = 1000 kg/m^3, r = 0.25 mm) is the
    # stretch wave of the node chain, omega = 2 c / dx with c = sqrt(E / rho) = 100 m/s (by hand);
    # Position Verlet is stable for omega dt < 2, and the step is 0.4 of that: dt = 0.4 dx / c.
    # (a rest curvature below the arrival's, a kappa0 = 0.25 < sin^2(35 deg), presses nowhere:
    # the penalty is the wrap load's, a slow spring)
    for n in (25, 50, 100):
        case = RodCase(n_elements=n, R=3e-3, r=0.25e-3, kappa0=0.25 / 3.25e-3)
        dx = element_length(case)  # the GC part's share of n over L (stem held)
        assert dx == pytest.approx(case.L / n, rel=0.05)
        w = mode_frequencies(case)
        assert w["stretch"] == pytest.approx(2 * 100.0 / dx, rel=1e-12)
        assert max(w.values()) == w["stretch"]
        assert stable_dt(case) == pytest.approx(0.4 * dx / 100.0, rel=1e-12)
    # the shortest flexural wave, (2/dx)^2 sqrt(EI / rho A), is r / dx times the stretch wave:
    # equal at dx = r, faster below
    case = RodCase(n_elements=400, r=0.25e-3)
    assert mode_frequencies(case)["flexural"] > mode_frequencies(case)["stretch"]
    # a pressing rod's penalty (row 2: a kappa0 = 1.5) is a spring sqrt(2 k / m) faster than the
    # stretch wave at 50 elements: it sets the step there
    case = RodCase(n_elements=50, R=3e-3, r=0.25e-3, kappa0=1.5 / 3.25e-3)
    w = mode_frequencies(case)
    assert max(w.values()) == w["contact"] > w["stretch"]
    assert stable_dt(case) == pytest.approx(0.8 / w["contact"], rel=1e-12)


def test_the_penalty_is_sized_for_the_tips_boundary_layer() -> None:
    from rod_reference import _contact_stiffness

    # a semi-infinite beam on a Winkler foundation k' with an end moment M sinks
    # 2 M beta^2 / k' at its end, beta = (k' / 4 EI)^(1/4) (Hetenyi 1946); the free tip carries
    # M = EI (kappa0 - 1/a): the penalty per length k' = k / dx is set so that this is
    # penetration_target r
    case = RodCase(n_elements=50, R=3e-3, r=0.25e-3, kappa0=1.5 / 3.25e-3)
    EI = case.E * math.pi * case.r**4 / 4
    k_line = _contact_stiffness(case)[0] / element_length(case)
    beta = (k_line / (4 * EI)) ** 0.25
    M = EI * (case.kappa0 - 1 / 3.25e-3)
    assert 2 * M * beta**2 / k_line == pytest.approx(case.penetration_target * case.r, rel=1e-9)
    # the same penalty per length at every resolution
    k100 = _contact_stiffness(replace(case, n_elements=100))[0]
    assert k100 / element_length(replace(case, n_elements=100)) == pytest.approx(k_line)


def test_the_heading_elastica_reduces_to_the_geodesic_and_the_ring() -> None:
    pytest.importorskip("scipy")
    from rod_reference import heading_elastica

    a, alpha0, length = 3.25e-3, math.radians(35.0), 22.75e-3
    # at the grip threshold kappa0 = sin^2(alpha0) / a the arrival heading is already the
    # minimum: alpha stays alpha0, the geodesic helix, s sin(alpha0) / (2 pi a) turns (DESIGN.md)
    turns, alpha, _ = heading_elastica(a, math.sin(alpha0) ** 2 / a, alpha0, length)
    assert np.allclose(alpha, alpha0, atol=1e-9)
    assert turns == pytest.approx(length * math.sin(alpha0) / (2 * math.pi * a), rel=1e-9)
    # a kappa0 > 1: the heading rises to the ring (90 deg) over a length a / sqrt(2 (a kappa0 - 1))
    # (the linearised equation about 90 deg); the turns lie below the ring's s / (2 pi a)
    turns, alpha, u = heading_elastica(a, 1.5 / a, alpha0, length)
    assert alpha[-1] == pytest.approx(math.pi / 2, abs=2e-3)
    assert np.all(np.diff(alpha) >= -1e-12)
    assert turns < length / (2 * math.pi * a)
    ell = a / math.sqrt(2 * 0.5)
    late = u > 3 * ell
    # beyond a few transition lengths the distance to 90 deg decays as exp(-u / ell)
    beta = math.pi / 2 - alpha[late & (u < length - 3 * ell)]
    rate = -np.polyfit(u[late & (u < length - 3 * ell)], np.log(beta), 1)[0]
    assert rate == pytest.approx(1 / ell, rel=0.02)


def test_contact_is_measured_on_the_element_segments() -> None:
    from rod_reference import element_gaps

    # a regular polygon whose sides touch the circle of radius a at their middles: every side's
    # gap is 0, while its vertices stand out by a (1 / cos(pi / m) - 1)
    a, m = 3.25e-3, 12
    phi = (np.arange(m + 1) + 0.5) * 2 * math.pi / m
    rv = a / math.cos(math.pi / m)
    pos = np.vstack([rv * np.cos(phi), rv * np.sin(phi), np.zeros(m + 1)])
    assert np.allclose(element_gaps(pos, a), 0.0, atol=1e-15)
    assert rv - a == pytest.approx(a * (1 / math.cos(math.pi / m) - 1))


# The rod's resolution study on the table's row 2 (docs/paper-comparison.md, "The rod's own
# resolution"): turns T(dx) = T_INF - C_DX2 dx^2 from the runs at 25, 50 and 100 elements
# (observed order 1.97, so C dx^2; dx the GC part's element length)
T_INF_ROW2 = 1.0466
C_DX2_ROW2 = 0.0108e6  # 1/m^2


def test_a_reduced_rod_case_grips_settles_and_agrees_with_the_law() -> None:
    pytest.importorskip("elastica")
    from coil_table import ROWS, law_numbers, rod_case
    from rod_reference import element_length, run_rod

    # the table's row 2 (sensed frame, R 3 mm, cone 35, a kappa0 = 1.5), reduced: 20 elements
    # over the tendril (9 over the GC part, 2.53 mm), courant 0.6, the penalty for 5 % of r, a
    # 0.3 s reflex (the table: 50 elements, courant 0.4, 3 %, 0.5 s); about 25 s alone
    row = ROWS[1]
    assert row.frame == "sensed" and row.a_kappa == 1.5 and row.R == 3e-3
    laws = law_numbers(row, ("geodesic", "elastic"))
    assert laws["elastic"]["outcome"] == "grasped"
    case = replace(rod_case(row, laws, 20, 0.0), courant=0.6, penetration_target=0.05,
                   reflex_time=0.3, ramp_time=0.03, max_time=1.0)  # fmt: skip
    res = run_rod(case)
    assert res.settled  # kinetic energy and shape change over the last 0.1 s (RodResult)
    assert res.shape_change < 0.01 * case.r
    assert res.reflex_done and res.grip and res.contact_fraction > 0.7
    # the penalty is sized for the tip's boundary layer to sink 5 % of r (Hetenyi's end moment)
    assert res.penetration < 0.05 * case.r
    # the heading closes toward the tight coil's (the law's alpha_e = 90 deg)
    assert math.degrees(res.heading) > 80.0
    # turns: the study's rate puts this resolution at T_INF - C dx^2; with that correction the
    # rod agrees with elastic within the 5 %
    dx = element_length(case)
    assert res.turns == pytest.approx(T_INF_ROW2 - C_DX2_ROW2 * dx**2, abs=0.03)
    assert laws["elastic"]["coils"] == pytest.approx(res.turns + C_DX2_ROW2 * dx**2, rel=0.05)
