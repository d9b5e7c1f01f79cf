"""The ``elastic`` coiling law (issue 20): the energy minimum, its convergence in n, its
reductions to ``geodesic`` and ``tight``, and the ``no_grip`` outcome.

References: a brute-force minimisation of the energy per length (a grid over the heading, not the
closed form), an independent scipy integration of the heading ODE, and the other laws' results.
"""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import tendrilsim
from tendrilsim.behaviour._coil_laws import (
    elastic_grips,
    elastic_heading,
    elastic_turn_curvature,
)
from tendrilsim.errors import InputError
from tendrilsim.result import OUTCOMES, Result
from tendrilsim.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = tomllib.loads((EXAMPLES / "paper_case1_ideal.toml").read_text())
A = 1e-3  # case 1: offset radius (support 1 mm, thin tendril)
ALPHA0 = math.radians(35.0)  # case 1's arrival heading (DESIGN.md)
KAPPA_GRIP = math.sin(ALPHA0) ** 2 / A  # 328.99 1/m: below it the tendril cannot press


def run(mod: dict[str, Any]) -> Result:
    d = copy.deepcopy(CASE1)
    for key, value in mod.items():
        table, field = key.split(".")
        d[table][field] = value
    return tendrilsim.simulate(scenario_from_dict(d))


def elastic(kappa0: float, n: int = 100, **more: Any) -> Result:
    mod = {"coiling.law": "elastic", "coiling.rest_curvature": f"{kappa0!r} 1/m"}
    mod["tendril.sections"] = n  # type: ignore[assignment]
    mod.update({f"coiling.{k}": v for k, v in more.items()})
    return run(mod)


def ode_turns(wrapped: float, alpha0: float, target: float, a: float, kt: float) -> float:
    """Turns of a heading that moves from ``alpha0`` toward ``target`` at total curvature
    ``kt`` (``|dalpha/ds| = sqrt(kt^2 - (sin^2(alpha) / a)^2)``) and then holds,
    ``dpsi/ds = sin alpha / a``: an independent integration (scipy, with an event within 1e-9
    rad of the target, where the rate may vanish)."""
    sign = 1.0 if target >= alpha0 else -1.0

    def f(s: float, y: np.ndarray) -> list[float]:
        kn = math.sin(y[0]) ** 2 / a
        return [sign * math.sqrt(max(kt * kt - kn * kn, 0.0)), math.sin(y[0]) / a]

    def reach(s: float, y: np.ndarray) -> float:
        return y[0] - (target - sign * 1e-9)

    reach.terminal = True  # type: ignore[attr-defined]
    if target == alpha0:
        return wrapped * math.sin(alpha0) / (2 * math.pi * a)
    sol = solve_ivp(f, (0, wrapped), [alpha0, 0.0], events=reach, rtol=1e-11, atol=1e-13)
    s_end, psi = float(sol.t[-1]), float(sol.y[1, -1])
    psi += (wrapped - s_end) * math.sin(target) / a  # the helix of the target heading
    return psi / (2 * math.pi)


# -------------------------------------------------------------------------------------------------
# the energy minimum


def _brute_minimum(a: float, kappa0: float, c: float | None) -> float:
    """The heading of least energy per length on a grid of headings (the issue's energies)."""
    alpha = np.linspace(0.0, 0.5 * math.pi, 200_001)
    k = np.sin(alpha) ** 2 / a
    e = (k - kappa0) ** 2
    if c is not None:
        e = e + c * (np.sin(alpha) * np.cos(alpha) / a) ** 2
    return float(alpha[np.argmin(e)])


@pytest.mark.parametrize("a_kappa", [0.0, 0.2, 0.6, 0.95, 1.0, 1.5])
def test_sensed_heading_is_the_bending_minimum(a_kappa: float) -> None:
    got = elastic_heading(A, a_kappa / A, "sensed")
    assert got == pytest.approx(_brute_minimum(A, a_kappa / A, None), abs=2e-5)
    if a_kappa <= 1:
        assert math.sin(got) ** 2 == pytest.approx(a_kappa, abs=1e-12)  # sin^2 = a kappa0


@pytest.mark.parametrize("c", [0.3, 0.667, 0.75, 0.95, 1.0, 1.3])
@pytest.mark.parametrize("a_kappa", [0.2, 0.45, 0.6, 0.8, 1.2])
def test_material_heading_is_the_bending_and_twist_minimum(c: float, a_kappa: float) -> None:
    got = elastic_heading(A, a_kappa / A, "material", c)
    ref = _brute_minimum(A, a_kappa / A, c)
    assert got == pytest.approx(ref, abs=2e-5)
    if c < 1:
        x = min(max((a_kappa - c / 2) / (1 - c), 0.0), 1.0)  # the closed form
        assert math.sin(got) ** 2 == pytest.approx(x, abs=1e-12)


def test_heading_values_by_hand() -> None:
    # sin^2 = 0.6 -> 50.77 deg; material, c = 0.75: (0.6 - 0.375) / 0.25 = 0.9 -> 71.57 deg
    assert math.degrees(elastic_heading(A, 600.0)) == pytest.approx(50.7685, abs=1e-4)
    assert math.degrees(elastic_heading(A, 600.0, "material", 0.75)) == pytest.approx(
        71.5651, abs=1e-4
    )
    assert elastic_heading(A, 300.0, "material", 0.75) == 0.0  # a kappa0 < c / 2: straight
    # the turning curvature: kappa0, or the target helix's when larger, at most 1 / a
    assert elastic_turn_curvature(A, 600.0, elastic_heading(A, 600.0)) == pytest.approx(600.0)
    assert elastic_turn_curvature(A, 600.0, math.radians(71.5651)) == pytest.approx(900.0, 1e-5)
    assert elastic_turn_curvature(A, 1500.0, 0.5 * math.pi) == pytest.approx(1000.0)
    with pytest.raises(ValueError, match="curvature frame"):
        elastic_heading(A, 600.0, "twisted")


# -------------------------------------------------------------------------------------------------
# the coil: convergence in n, against the independent ODE


CASES = [
    ("sensed-600", 600.0, {}),  # heading up 35 -> 50.8 deg
    ("sensed-850", 850.0, {}),  # heading up 35 -> 67.2 deg
]


@pytest.mark.parametrize(("name", "kappa0", "more"), CASES, ids=[c[0] for c in CASES])
def test_elastic_converges_in_n_to_the_ode(name: str, kappa0: float, more: dict[str, Any]) -> None:
    coils = {}
    for n in (100, 400, 800, 3200):
        res = elastic(kappa0, n, **more)
        assert res.outcome == "grasped", (n, res.outcome)
        coils[n] = res.summary["coils"]
    ref = coils[3200]
    err = {n: abs(coils[n] / ref - 1) for n in (100, 400, 800)}
    assert err[100] < 0.02  # the target: n = 100 within 2 % of n = 3200
    # second order, like the other laws (docs/scenario.md)
    assert err[400] < err[100] / 3 + 1e-4 and err[800] < 1e-3
    s = elastic(kappa0, 3200, **more).summary
    wrapped = 50e-3 - s["first_contact"]["arclength"]
    target = elastic_heading(A, kappa0)
    # the turning curvature, by hand: max(kappa0, sin^2(alpha_e) / a), at most 1 / a
    kt = min(max(kappa0, math.sin(target) ** 2 / A), 1 / A)
    assert ref == pytest.approx(ode_turns(wrapped, ALPHA0, target, A, kt), rel=2e-3)


# -------------------------------------------------------------------------------------------------
# reductions


def test_elastic_is_tight_when_the_rest_curvature_closes_the_coil() -> None:
    # sensed, a kappa0 >= 1: the minimum is the tight coil, reached at the tight law's rate
    tight = run({"coiling.law": "tight"}).summary
    for kappa0 in (1000.0, 1500.0):
        s = elastic(kappa0).summary
        assert s["coils"] == pytest.approx(tight["coils"], rel=1e-12)
        assert s["contact_sections"] == tight["contact_sections"]
    # material: a trained coil narrower than the support (a kappa0 > 1) grips, and its minimum
    # on the support, (a kappa0 - c/2) / (1 - c) > 1, is the tight coil
    m = elastic(1100.0, curvature_frame="material").summary
    assert m["outcome"] == "grasped"
    assert m["coils"] == pytest.approx(tight["coils"], rel=1e-12)


def test_elastic_is_geodesic_at_the_grip_threshold() -> None:
    # kappa0 -> sin^2(alpha_0) / a from above: the minimum is the arrival heading itself
    geo = run({"coiling.law": "geodesic"}).summary["coils"]
    s = elastic(KAPPA_GRIP * (1 + 1e-9)).summary
    assert s["outcome"] == "grasped"
    assert s["coils"] == pytest.approx(geo, rel=1e-5)


def test_material_with_free_twist_is_sensed() -> None:
    # the minimum on the support: with c -> 0 the twist costs nothing
    for a_kappa in (0.2, 0.6, 0.9):
        assert elastic_heading(A, a_kappa / A, "material", 1e-9) == pytest.approx(
            elastic_heading(A, a_kappa / A, "sensed"), abs=1e-8
        )


def test_a_trained_diameter_is_its_curvature() -> None:
    # kappa0 = 2 / D: a 3.333 mm coil is 600 1/m
    by_d = run({"coiling.law": "elastic", "coiling.trained_diameter": f"{2 / 600.0!r} m"})
    assert by_d.summary["coils"] == pytest.approx(elastic(600.0).summary["coils"], rel=1e-12)


# -------------------------------------------------------------------------------------------------
# no grip


def test_a_rest_curvature_that_cannot_press_does_not_grip() -> None:
    res = elastic(0.99 * KAPPA_GRIP)
    assert res.outcome == "no_grip"
    assert res.summary["outcome_meaning"] == OUTCOMES["no_grip"]
    assert "no_grip" in [e["kind"] for e in res.summary["events"]]
    assert not np.any(res.curvature)  # it touched and did not coil
    assert res.summary["free_coiling"]["done"] is False
    assert elastic(1.01 * KAPPA_GRIP).outcome == "grasped"


def test_a_trained_coil_wider_than_the_support_does_not_grip() -> None:
    # material frame: the trained coil (radius 1 / kappa0, zero energy) encloses the support
    # whenever 1 / kappa0 >= a, so the rod lifts off into it (the Cosserat rod does:
    # docs/paper-comparison.md); it grips only where a kappa0 > 1
    assert elastic(0.99 * KAPPA_GRIP, curvature_frame="material").outcome == "no_grip"
    assert elastic(600.0, curvature_frame="material").outcome == "no_grip"
    assert elastic(990.0, curvature_frame="material").outcome == "no_grip"
    assert elastic(1010.0, curvature_frame="material").outcome == "grasped"
    assert elastic_grips(A, 1010.0, ALPHA0, "material")
    assert not elastic_grips(A, 990.0, ALPHA0, "material") and elastic_grips(A, 990.0, ALPHA0)


# -------------------------------------------------------------------------------------------------
# scenario fields


def _coiling(**fields: Any) -> dict[str, Any]:
    d = copy.deepcopy(CASE1)
    d["coiling"].update(fields)
    return d


def test_elastic_needs_a_rest_curvature() -> None:
    with pytest.raises(InputError, match="rest_curvature"):
        scenario_from_dict(_coiling(law="elastic"))
    with pytest.raises(InputError, match="not both"):
        scenario_from_dict(
            _coiling(law="elastic", rest_curvature="500 1/m", trained_diameter="4 mm")
        )


def test_rest_curvature_units() -> None:
    sc = scenario_from_dict(_coiling(law="elastic", rest_curvature="0.5 1/mm"))
    assert sc.coiling.kappa0 == pytest.approx(500.0, rel=1e-12)
    with pytest.raises(InputError, match="curvature"):
        scenario_from_dict(_coiling(law="elastic", rest_curvature="5 mm"))
    with pytest.raises(InputError, match="rest_curvature"):
        scenario_from_dict(_coiling(law="elastic", rest_curvature="-5 1/m"))
    with pytest.raises(InputError, match="curvature_frame"):
        scenario_from_dict(_coiling(law="elastic", rest_curvature="5 1/m", curvature_frame="x"))


def test_the_example_scenario_coils_by_the_elastic_law() -> None:
    from tendrilsim.scenario import load_scenario

    res = tendrilsim.simulate(load_scenario(EXAMPLES / "elastic_case1.toml"))
    s = res.summary
    assert s["coiling_law"] == "elastic" and s["outcome"] == "grasped"
    assert s["coils"] == pytest.approx(elastic(600.0).summary["coils"], rel=1e-12)
