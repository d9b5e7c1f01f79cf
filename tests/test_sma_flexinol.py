"""The ``flexinol`` material preset (trained Dynalloy Flexinol LT actuator wire) against the
vendor's rules, worked by hand; and the ``nitinol_table3`` preset unchanged beside it.

Sources (docs/design.md, "Materials"): Dynalloy, "Technical Characteristics of Flexinol Actuator
Wires" (F1140 Rev I.2, physical properties); Dynalloy's Flexinol pages, footnote ** (heating
pull force at ~172 MPa, cooling deformation force at ~70 MPa); the Muscle Wires FAQ (Flexinol
sold by Mondo-tronics: "three to five percent range ... millions of cycles", cold deformation
weight "about one sixth" of the heated force). Hand values: two phase moduli
``E = 2 (1 + nu) G`` (75.012 / 27.930 GPa) and the linear detwinning plateau between 28.7 and
70 MPa up to 4 % (``tendrilsim.mechanics.sma._element``).
"""

from __future__ import annotations

import math

import pytest

from tendrilsim.mechanics.materials import MATERIALS, flexinol, get_material, nitinol_table3
from tendrilsim.mechanics.sma import (
    LinearLoad,
    SMAWireActuator,
    actuator_design,
    simulate_actuator,
)

C0 = 273.15
# the vendor's rules (Dynalloy Flexinol pages, footnote **)
PULL, DEFORM = 172e6, 70e6  # Pa
# the preset's moduli: typical NiTi E = 75 / 28 GPa via G = 28.2 / 10.5 GPa and nu = 0.33
E_A, E_M = 2 * 1.33 * 28.2e9, 2 * 1.33 * 10.5e9
# the preset's plateau (derived in docs/design.md): start 172/6 MPa, finish 70 MPa, eps_L 4 %
S_S, S_F, EPS_L = 28.7e6, 70e6, 0.04
# the 0.020" (0.508 mm) wire, 100 mm trained length
D, L0 = 0.508e-3, 0.1
AREA = math.pi * D * D / 4


def wire(d: float = D) -> SMAWireActuator:
    return SMAWireActuator.from_geometry(d, L0, flexinol())


def test_the_preset_is_registered_and_carries_the_vendors_values() -> None:
    m = get_material("flexinol")
    assert "flexinol" in MATERIALS and m is flexinol()
    # Dynalloy F1140 Rev I.2, physical properties
    assert m.density == pytest.approx(6450.0)  # 0.235 lb/in^3 (6.45 g/cm^3)
    assert m.resistivity_austenite == pytest.approx(100e-8)  # 39 uohm in (100 uohm cm)
    assert m.resistivity_martensite == pytest.approx(80e-8)  # 32 uohm in (80 uohm cm)
    assert m.specific_heat == pytest.approx(836.8)  # 0.2 cal/(g C), thermochemical calorie
    assert m.latent_heat == pytest.approx(24183.52)  # 5.78 cal/g
    assert m.poisson_ratio == 0.33
    assert m.austenite_start == pytest.approx(C0 + 70.0)  # the standard 70 degC "LT" alloy
    # the vendor's rules, and the derived plateau
    assert (m.allowed_shear_stress, m.deformation_stress) == (PULL, DEFORM)
    assert m.detwinning_start_stress == pytest.approx(PULL / 6, abs=0.1e6)  # Muscle Wires FAQ
    assert (m.detwinning_finish_stress, m.max_transformation_strain) == (S_F, EPS_L)
    assert m.long_life_strain == 0.04  # the vendor's "about 4 %" (3-5 %)
    # every value names its source
    assert set(m.sources) >= {
        "density", "resistivity_austenite", "resistivity_martensite", "specific_heat",
        "latent_heat", "austenite_start", "austenite_finish", "martensite_start",
        "martensite_finish", "max_transformation_strain", "detwinning_start_stress",
        "detwinning_finish_stress", "allowed_shear_stress", "deformation_stress",
    }  # fmt: skip
    assert "F1140" in m.sources["resistivity_austenite"]


def test_a_dead_load_at_70_MPa_strokes_4_percent_within_the_vendors_3_to_5() -> None:
    """Cold: the whole 4 % plateau plus 70 MPa / E_M; hot: 70 MPa / E_A. Stroke by hand
    4 % + 70 MPa (1 / 27.930 - 1 / 75.012) / GPa = 4.1573 % (Dynalloy: 3-5 %)."""
    d = actuator_design(wire(), LinearLoad.dead(DEFORM * AREA))
    hand = EPS_L + DEFORM * (1 / E_M - 1 / E_A)
    assert hand == pytest.approx(0.041573, abs=1e-6)
    assert d.stroke / L0 == pytest.approx(hand, rel=1e-9)
    assert 0.03 <= d.stroke / L0 <= 0.05  # the vendor's 3-5 %
    assert d.transformation_strain == pytest.approx(EPS_L, rel=1e-9)
    # against nitinol_table3 (Brinson's 100 MPa start): no detwinning, 0.157 %, 26x less
    t3 = actuator_design(SMAWireActuator.from_geometry(D, L0, nitinol_table3()), d.load)
    assert t3.stroke / L0 == pytest.approx(DEFORM * (1 / E_M - 1 / E_A), rel=1e-9)
    assert d.stroke / t3.stroke == pytest.approx(26.4, abs=0.1)


def test_at_the_172_MPa_heating_pull_rule_the_wire_recovers_its_stroke_on_heating() -> None:
    """Under the heating-pull rule's dead load the cold wire holds the (saturated) 4 % plus
    172 MPa / E_M, the hot one 172 MPa / E_A: stroke 4.3865 % by hand, still inside 3-5 %.
    Heated under it (0.004" wire, 0.2 A until finished: Af moves up by 172 / 13.8 = 12.46 K),
    the wire lifts the load through all of it."""
    hand = EPS_L + PULL * (1 / E_M - 1 / E_A)
    assert hand == pytest.approx(0.043865, abs=1e-6)
    d = actuator_design(wire(), LinearLoad.dead(PULL * AREA))
    assert d.stroke / L0 == pytest.approx(hand, rel=1e-9)
    assert 0.03 <= d.stroke / L0 <= 0.05
    assert d.hot_stress == pytest.approx(PULL) and d.hot_force == pytest.approx(34.86, abs=0.01)
    thin = wire(0.102e-3)
    load = LinearLoad.dead(PULL * math.pi * 0.102e-3**2 / 4)
    run = simulate_actuator(thin, load, "0.2 A until finished", dt=0.005, cooling_dt=0.01)
    assert math.isfinite(run.time_to_finish)
    assert run.stroke / L0 == pytest.approx(hand, rel=1e-9)
    assert run.length.min() == pytest.approx(L0 * (1 + PULL / E_A), rel=1e-12)
    assert run.force_residual(thin, load) < 1e-9


def test_the_recovered_stroke_against_a_bias_spring_by_hand() -> None:
    """A bias spring of 200 N/m preloaded to the vendor's 70 MPa (14.19 N) at the trained length,
    F = F0 - k (L - L0). Cold, on the plateau (two moduli + plateau arithmetic):
    ``e = eps_L (s - s_s) / (s_f - s_s) + s / E_M`` and ``s A = F0 - k L0 e``, so
    ``s = (F0 + k L0 eps_L s_s / (s_f - s_s)) / (A + k L0 (eps_L / (s_f - s_s) + 1 / E_M))``
    = 66.18 MPa (between 28.7 and 70: on the plateau). Hot: ``s = F0 / (A + k L0 / E_A)``
    = 69.91 MPa. Stroke ``L0 (e_cold - e_hot)`` = 3.774 mm, of which 3.630 % is transformation
    strain."""
    k, F0 = 200.0, DEFORM * AREA
    w = wire()
    d = actuator_design(w, LinearLoad.bias(k, F0, w))
    h = EPS_L / (S_F - S_S)
    s_cold = (F0 + k * L0 * h * S_S) / (AREA + k * L0 * (h + 1 / E_M))
    s_hot = F0 / (AREA + k * L0 / E_A)
    assert s_cold / 1e6 == pytest.approx(66.18, abs=0.01)
    assert s_hot / 1e6 == pytest.approx(69.91, abs=0.01)
    e_cold = h * (s_cold - S_S) + s_cold / E_M
    e_hot = s_hot / E_A
    assert d.cold_stress == pytest.approx(s_cold, rel=1e-9)
    assert d.hot_stress == pytest.approx(s_hot, rel=1e-9)
    assert d.stroke == pytest.approx(L0 * (e_cold - e_hot), rel=1e-9)
    assert d.stroke * 1e3 == pytest.approx(3.774, abs=0.001)
    assert d.transformation_strain == pytest.approx(h * (s_cold - S_S), rel=1e-9)
    assert d.work == pytest.approx(0.5 * (s_cold + s_hot) * AREA * d.stroke, rel=1e-9)


#: nitinol_table3 in SI as loaded before the flexinol preset was added (commit 0094d84)
TABLE3 = {
    "name": "NiTi (paper Table 3)",
    "density": 6449.999999999999,
    "resistivity_austenite": 8.2e-07,
    "resistivity_martensite": 7.6e-07,
    "specific_heat": 322.0,
    "latent_heat": 24200.0,
    "austenite_start": 341.15,
    "austenite_finish": 353.15,
    "martensite_start": 325.15,
    "martensite_finish": 315.15,
    "shear_modulus_austenite": 28200000000.0,
    "shear_modulus_martensite": 10500000000.0,
    "allowed_shear_stress": 172000000.0,
    "recovery_stress": 500000000.0,
    "young_modulus_austenite": None,
    "young_modulus_martensite": None,
    "poisson_ratio": 0.33,
    "max_transformation_strain": 0.067,
    "detwinning_start_stress": 100000000.0,
    "detwinning_finish_stress": 170000000.0,
    "stress_rate_austenite": 13800000.0,
    "stress_rate_martensite": 8000000.0,
    "deformation_stress": 70000000.0,
    "max_temperature": 573.15,
    "long_life_strain": 0.04,
}


def test_nitinol_table3_is_unchanged_and_still_the_default() -> None:
    d = nitinol_table3().to_dict()
    d.pop("sources")
    assert d == TABLE3  # bit for bit
    # its documented wire numbers (docs/paper-comparison.md): 0.157 mm at 70 MPa, 7.09 mm at 172
    w = SMAWireActuator.from_geometry(D, L0, nitinol_table3())
    assert actuator_design(w, LinearLoad.dead(DEFORM * AREA)).stroke * 1e3 == pytest.approx(
        0.1573, abs=1e-4
    )
    assert actuator_design(w, LinearLoad.dead(PULL * AREA)).stroke * 1e3 == pytest.approx(
        7.087, abs=1e-3
    )


def test_design_sma_takes_the_preset_by_name(capsys) -> None:
    """``tendrilsim design sma --material flexinol``: the default load (a dead load at the 70 MPa
    rule) strokes 4.157 mm of the 100 mm wire, and no "does not detwin" note."""
    import json

    from tendrilsim.cli import main

    argv = ["design", "sma", "--material", "flexinol", "--wire-diameter", "0.508mm"]
    assert main([*argv, "--profile", "4 A for 1 s", "--h", "60", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    f = out["forces"]
    assert out["material"]["name"] == flexinol().name
    assert f["stroke"] == pytest.approx(L0 * (EPS_L + DEFORM * (1 / E_M - 1 / E_A)), rel=1e-9)
    assert f["transformation_strain"] == pytest.approx(EPS_L, rel=1e-9)
    assert not any("does not detwin" in n for n in f["notes"])
    assert not any("long-life" in n for n in f["notes"])
