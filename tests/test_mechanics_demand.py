"""The tendril's own demand (issue 18 item 4): bending strain r kappa, moment E I kappa,
``overstrained`` sections, and the capstan tip tension that holds the free-coiling pull."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.errors import InputError
from tendrilsim.mechanics import bending_demand
from tendrilsim.scenario import read_toml, scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_bending_demand_by_hand() -> None:
    # r = 0.05 mm around a 1.05 mm radius (a 1 mm support plus the tendril's radius), NiTi
    # austenite E = 75 GPa (nitinol_table3's modulus): eps = r / rho = 4.762 %,
    # I = pi r^4 / 4 = 4.909e-18 m^4, M = E I / rho = 3.506e-4 N m
    d = bending_demand([1 / 1.05e-3, -0.5 / 1.05e-3], 0.05e-3, 75e9, 0.04)
    assert d["second_moment"] == pytest.approx(math.pi * 0.05e-3**4 / 4, rel=1e-12)
    assert d["strain"][0] == pytest.approx(0.05 / 1.05, rel=1e-12)
    assert d["strain"][1] == pytest.approx(0.025 / 1.05, rel=1e-12)  # the sign is dropped
    assert d["moment"][0] == pytest.approx(3.5062e-4, rel=1e-4)
    assert d["overstrained"].tolist() == [True, False]  # 4.76 % > 4 % > 2.38 %
    assert d["max_strain"] == d["strain"][0]
    with pytest.raises(ValueError, match="radius"):
        bending_demand([1.0], 0.0, 75e9, 0.04)


def _case1(allowed: str = "4 %", **tendril: object) -> dict:
    d = read_toml(EXAMPLES / "paper_case1_ideal.toml")
    d["tendril"].update({"radius": "0.05 mm", "friction": 0.3, **tendril})
    d["tendril"]["material"] = {"young_modulus": "75 GPa", "allowed_strain": allowed}
    d["free_coiling"]["shear_modulus"] = "28 GPa"
    # the hand calculations below are the geodesic helix's (tight: every turn at about
    # r / (R + r) = 4.8 %, over the 4 % long-life strain)
    d.setdefault("coiling", {})["law"] = "geodesic"
    return d


def test_paper_case_1_demand_and_grip(tmp_path: Path) -> None:
    r = tendrilsim.simulate(scenario_from_dict(_case1()))
    s = r.summary
    assert s["outcome"] == "grasped"
    dm = s["demand"]
    idx = dm["coiled_sections"]
    assert len(idx) == s["bending"]["sections"] == 50
    k = np.abs(np.asarray(s["final"]["curvature"])[idx])
    # the definitions, recomputed from the recorded curvature
    assert np.allclose(dm["strain"], 0.05e-3 * k, rtol=1e-12)
    assert np.allclose(dm["moment"], 75e9 * math.pi * 0.05e-3**4 / 4 * k, rtol=1e-12)
    # hand calculation: a helix of radius rho = R + r = 1.05 mm turning d phi / ds about its axis
    # has curvature rho (d phi / ds)^2; with the wrap's turns and length (summary) the mean
    # strain of the coil is r rho (2 pi coils / wrapped_length)^2 (within 5 %: the chain is a
    # polygon and its pitch is not uniform)
    dphi = 2 * math.pi * s["coils"] / s["wrapped_length"]
    assert np.mean(dm["strain"]) == pytest.approx(0.05e-3 * 1.05e-3 * dphi**2, rel=0.05)
    assert dm["max_strain"] < 0.04 and not dm["overstrained"] and dm["overstrained_sections"] == []
    # capstan: the tip must keep pull / exp(mu theta) for the coils to hold the FC pull
    cap = s["capstan"]
    assert cap["pull_force"] == s["free_coiling"]["pull_force"] > 0
    ratio = math.exp(0.3 * 2 * math.pi * s["coils"])
    assert cap["tip_tension_needed"] == pytest.approx(cap["pull_force"] / ratio, rel=1e-12)
    assert s["units"]["moment"] == "N*m" and s["units"]["tip_tension_needed"] == "N"
    # saved and read back
    back = tendrilsim.load_result(r.save(tmp_path / "run")).summary["demand"]
    assert back["strain"] == pytest.approx(dm["strain"])
    # a stricter material: the sections above 2 % are flagged, and only those
    s2 = tendrilsim.simulate(scenario_from_dict(_case1("2 %"))).summary["demand"]
    over = [i for i, e in zip(s2["coiled_sections"], s2["strain"], strict=True) if e > 0.02]
    assert s2["overstrained"] and s2["overstrained_sections"] == over and over


def test_material_needs_a_radius_and_valid_values() -> None:
    with pytest.raises(InputError, match=r"needs tendril.radius > 0"):
        scenario_from_dict(_case1(radius="0 mm"))
    bad = _case1()
    bad["tendril"]["material"] = {"young_modulus": "-1 GPa", "allowed_strain": "4 %"}
    with pytest.raises(InputError, match="young_modulus"):
        scenario_from_dict(bad)
    bad["tendril"]["material"] = {"young_modulus": "75 GPa"}
    with pytest.raises(InputError, match="allowed_strain"):
        scenario_from_dict(bad)
    # without the table the summary keeps its keys (no demand entry)
    plain = tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))
    assert "demand" not in plain.summary
