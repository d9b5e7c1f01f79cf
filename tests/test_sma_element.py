"""The thermomechanical SMA element against hand calculations (two-modulus limit, detwinning,
Clausius-Clapeyron), and the stepper under load."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tendrilsim.errors import InputError
from tendrilsim.mechanics.materials import nitinol_table3
from tendrilsim.mechanics.sma import (
    SMASpring,
    SMAStepper,
    SMAWireActuator,
    get_device,
    stack_springs,
    wahl_factor,
)

# The paper's section-module spring (4.2.1) and issue 18's hand calculation (two-modulus model,
# Waram 1993; An, Ryu and Cho 2012): d = 0.75 mm, D = 5.25 mm, 29 / 0.75 active coils, trained
# (hot) 29 mm, mounted 36 mm (7 mm of stroke), lever arm 12 mm; G_A 28.2 GPa, G_M 10.5 GPa.
D_WIRE, D_COIL, N_COILS, L_A, L_M, ARM = 0.75e-3, 5.25e-3, 29 / 0.75, 29e-3, 36e-3, 12e-3


def paper_spring() -> SMASpring:
    # the section-module preset's NiTi: Table 3 with As/Af 45/55, Ms/Mf 38/30 degC
    mat = get_device("section-module").material
    return SMASpring.from_geometry(D_WIRE, D_COIL, N_COILS, L_A, mat)


def test_two_modulus_rates_match_the_hand_calculation() -> None:
    s = paper_spring()
    # k = G d^4 / (8 D^3 n) by hand: 28.2e9 * 0.75e-3**4 / (8 * 5.25e-3**3 * 38.667) = 199.3 N/m
    k_hand = [g * D_WIRE**4 / (8 * D_COIL**3 * N_COILS) for g in (28.2e9, 10.5e9)]  # 199.3, 74.2
    assert float(s.stiffness(0.0)) == pytest.approx(k_hand[0], rel=1e-12)
    assert float(s.stiffness(1.0)) == pytest.approx(k_hand[1], rel=1e-12)
    # issue 18: k_A = 199 N/m and k_M = 74 N/m, within 1 %
    assert float(s.stiffness(0.0)) == pytest.approx(199.0, rel=0.01)
    assert float(s.stiffness(1.0)) == pytest.approx(74.0, rel=0.01)


def test_the_paper_spring_stays_elastic_so_the_element_is_the_two_modulus_spring() -> None:
    s = paper_spring()
    L = np.linspace(L_A, L_M + 1e-3, 41)
    for xi in (0.0, 0.3, 1.0):
        F = s.force(L, xi, 0.0)
        assert np.allclose(F, s.stiffness(xi) * (L - L_A), rtol=1e-12, atol=0)
        # no detwinning at the paper's strains: the memory stays zero
        assert np.all(s.update_memory(L, xi, 1.0, 0.0) == 0.0)


def _antagonist_angle(s: SMASpring) -> float:
    """Hot (+) against cold (-) spring on a free hinge: the torque balance solved by brentq."""
    from scipy.optimize import brentq

    def torque(th: float) -> float:
        hot = float(s.force(L_M - ARM * th, 0.0))
        cold = float(s.force(L_M + ARM * th, 1.0))
        return ARM * (hot - cold)

    return brentq(torque, 0.0, 0.5, xtol=1e-14)


def test_antagonistic_pair_settles_at_15_3_deg_and_torques_match_issue_18() -> None:
    s = paper_spring()
    th = _antagonist_angle(s)
    # closed form (DESIGN.md): theta = (s/a) (k_A - k_M) / (k_A + k_M) = 15.30 deg
    kA, kM = float(s.stiffness(0.0)), float(s.stiffness(1.0))
    assert math.degrees(th) == pytest.approx(
        math.degrees(7e-3 / ARM * (kA - kM) / (kA + kM)), rel=1e-9
    )
    assert math.degrees(th) == pytest.approx(15.3, rel=0.01)  # issue 18's hand calculation
    # net torque at 0 deg: a * 7 mm * (k_A - k_M) = 0.0105 N m (issue 18)
    net0 = ARM * (float(s.force(L_M, 0.0)) - float(s.force(L_M, 1.0)))
    assert net0 == pytest.approx(0.0105, rel=0.01)
    # holding the upper element horizontal: 48/78 of 0.08 kg at 24 mm under 1 g = 0.0116 N m;
    # one more module on top (0.08 kg at 48 + 39 mm) needs 0.08 N m: both above net0
    g = 9.80665
    hold_own = 0.08 * 48 / 78 * g * 0.024
    hold_next = hold_own + 0.08 * g * (0.048 + 0.039)
    assert hold_own == pytest.approx(0.0116, rel=0.01)
    assert hold_next == pytest.approx(0.08, rel=0.01)
    assert net0 < hold_own < hold_next


def test_wahl_corrected_stress_and_vendor_forces() -> None:
    s = paper_spring()
    C = D_COIL / D_WIRE
    kw = (4 * C - 1) / (4 * C - 4) + 0.615 / C  # Wahl by hand, C = 7: 1.2129
    assert float(wahl_factor(C)) == pytest.approx(kw, rel=1e-15)
    F = 1.0
    assert float(s.shear_stress(F)) == pytest.approx(kw * 8 * F * D_COIL / (math.pi * D_WIRE**3))
    # the vendor's heating pull: tau = 172 MPa -> F = 172e6 pi d^3 / (8 D K_W)
    F172 = float(s.force_at_shear_stress(172e6))
    assert F172 == pytest.approx(172e6 * math.pi * D_WIRE**3 / (8 * D_COIL * kw), rel=1e-12)
    assert float(s.shear_stress(F172)) == pytest.approx(172e6, rel=1e-12)


def test_wire_detwins_on_the_line_and_recovers_on_heating() -> None:
    """A cold wire pulled past sigma_s^cr detwins along the line to e_L; heating recovers it."""
    mat = nitinol_table3()
    w = SMAWireActuator.from_geometry(0.5e-3, 0.1, mat)
    E_M, eL = mat.young_martensite, mat.max_transformation_strain
    s_s, s_f = mat.detwinning_start_stress, mat.detwinning_finish_stress
    assert E_M is not None and eL is not None and s_s is not None and s_f is not None
    A = math.pi * 0.5e-3**2 / 4
    # below sigma_s: elastic
    e1 = 0.5 * s_s / E_M
    assert float(w.force(0.1 * (1 + e1), 1.0)) == pytest.approx(E_M * e1 * A, rel=1e-12)
    # on the line at sigma = (s_s + s_f) / 2: e = sigma / E_M + e_L (sigma - s_s)/(s_f - s_s)
    sig = 0.5 * (s_s + s_f)
    e2 = sig / E_M + eL * (sig - s_s) / (s_f - s_s)
    assert float(w.stress(0.1 * (1 + e2), 1.0, 0.0)) == pytest.approx(sig, rel=1e-9)
    mem = float(w.update_memory(0.1 * (1 + e2), 1.0, 1.0, 0.0))
    assert mem == pytest.approx(0.5 * eL, rel=1e-9)
    # unloaded, it keeps the transformation strain: zero force at L0 (1 + e_t)
    assert float(w.force(0.1 * (1 + mem), 1.0, mem)) == pytest.approx(0.0, abs=1e-12)
    # half of the martensite turns into austenite: half of the memory is recovered, and the
    # free wire contracts to L0 (1 + e_t / 2) with no force
    half = float(w.update_memory(0.1 * (1 + 0.5 * mem), 0.5, 1.0, mem))
    assert half == pytest.approx(0.5 * mem, rel=1e-12)
    assert float(w.force(0.1 * (1 + 0.5 * mem), 0.5, half)) == pytest.approx(0.0, abs=1e-9)
    # held at its detwinned length instead, it pulls: M(0.5) (e_t - e_t/2) A (blocked recovery,
    # capped where the stress detwins the remaining martensite again)
    blocked = float(w.force(0.1 * (1 + mem), 0.5, half))
    assert 0.0 < blocked <= float(w.modulus(0.5)) * 0.5 * mem * A * (1 + 1e-12)
    # past full detwinning: elastic again with e_t = e_L
    e3 = s_f / E_M + eL + 1e-3
    assert float(w.stress(0.1 * (1 + e3), 1.0, 0.0)) == pytest.approx(E_M * (e3 - eL), rel=1e-9)
    # a wire does not push
    assert float(w.force(0.09, 0.0)) == 0.0


def test_stack_broadcasts_like_the_single_springs() -> None:
    mat = nitinol_table3()
    a = paper_spring()
    b = SMASpring.from_geometry(0.5e-3, 4e-3, 20.0, 10e-3, mat)
    st = stack_springs([a, b])
    L = np.array([33e-3, 12e-3])
    xi = np.array([0.2, 0.9])
    F = st.force(L, xi, np.zeros(2))
    assert F[0] == float(a.force(L[0], xi[0]))
    assert F[1] == float(b.force(L[1], xi[1]))


def test_stress_moves_the_transformation_temperatures() -> None:
    """Clausius-Clapeyron: under 100 MPa, As/Af rise by 100/13.8 K and Ms/Mf by 100/8 K
    (Brinson 1993's slopes in the preset)."""
    s = paper_spring()
    st = SMAStepper(s.wire)
    As, Af, Ms, Mf = st.transformation_temperatures(0.0)
    As1, Af1, Ms1, Mf1 = st.transformation_temperatures(100e6)
    assert (As1 - As, Af1 - Af) == pytest.approx((100 / 13.8, 100 / 13.8), rel=1e-12)
    assert (Ms1 - Ms, Mf1 - Mf) == pytest.approx((12.5, 12.5), rel=1e-12)
    # the same heating takes longer under load (Af is higher), and cooling is reached sooner
    free, loaded = SMAStepper(s.wire), SMAStepper(s.wire)
    for _ in range(400):
        free.step(2.0, 0.05)
        loaded.step(2.0, 0.05, stress=60e6)
    assert free.finished_at < loaded.finished_at < math.inf
    assert loaded.martensite_fraction == 0.0


def test_bad_geometry_is_refused() -> None:
    with pytest.raises(InputError, match="coil_diameter"):
        SMASpring.from_geometry(1e-3, 0.5e-3, 10, 10e-3, nitinol_table3())
    with pytest.raises(InputError, match="stress"):
        SMAStepper(paper_spring().wire).step(1.0, 0.1, stress=-1.0)


# ---------------------------------------------------------------------------------------------
# limits, loads and the run under load (issue 18 items 1 and 4)

from tendrilsim.mechanics.sma import (  # noqa: E402
    MAX_CURRENT,
    LinearLoad,
    SMAWire,
    actuator_design,
    equilibrium_length,
    simulate_actuator,
    simulate_sma,
)

D_FLEX = 0.508e-3  # Dynalloy Flexinol 0.020" wire
A_FLEX = math.pi * D_FLEX**2 / 4


def test_preset_limits_and_the_current_bound() -> None:
    mat = nitinol_table3()
    # nitinol_table3.toml: 300 degC safe temperature, 4 % long-life strain (sources in the file)
    assert mat.max_temperature == pytest.approx(573.15)
    assert mat.long_life_strain == pytest.approx(0.04)
    assert "max_temperature" in mat.sources and "long_life_strain" in mat.sources
    assert MAX_CURRENT == 100.0  # the bound `design sma` has always had (docs/design.md)
    with pytest.raises(InputError, match="long_life_strain"):
        import dataclasses

        dataclasses.replace(mat, long_life_strain=0.08)  # above eps_L = 6.7 %


def test_overheating_is_caught_at_the_adiabatic_time() -> None:
    """40 A in a 0.508 mm wire: losses are negligible over the ~20 ms it takes, so the time to
    300 degC is the adiabatic one (Eq. 11 with the latent heat), bracketed by the two
    resistivities: t = rho (c (Tmax - T0) + L) A^2 / (r i^2)."""
    mat = nitinol_table3()
    w = SMAWire(D_FLEX, 0.1, mat)
    res = simulate_sma(w, "40 A for 0.1 s", cool=False)
    assert res.overheated and "overheated" in res.notes[0]
    e = mat.density * (mat.specific_heat * (573.15 - 298.15) + mat.latent_heat)
    t_lo = e * A_FLEX**2 / (mat.resistivity_austenite * 40.0**2)  # 82 uohm cm: faster
    t_hi = e * A_FLEX**2 / (mat.resistivity_martensite * 40.0**2)
    assert t_lo * 0.999 < res.overheated_at < t_hi * 1.01
    st = SMAStepper(w, max_substep=1e-4)  # the heating takes ~20 ms: sub-steps well below it
    for _ in range(40):
        st.step(40.0, 1e-3)
    assert st.overheated and st.overheated_at == pytest.approx(res.overheated_at, rel=0.02)
    # the usual drive does not overheat
    assert not simulate_sma(w, "4 A for 1 s").overheated


def test_dead_load_shifts_the_transformation_and_both_integrators_agree() -> None:
    """Under 70 MPa (Dynalloy's cooling deformation stress) Mf rises by 70 / 8 = 8.75 K
    (Brinson's C_M); cooling to it is sooner. simulate_sma (DOP853 with events) and
    simulate_actuator (the RK4 stepper, force-coupled) agree, converging with dt."""
    mat = nitinol_table3()
    w = SMAWire(D_FLEX, 0.1, mat)
    free = simulate_sma(w, "4 A for 1 s")
    loaded = simulate_sma(w, "4 A for 1 s", stress=70e6)
    assert loaded.wire.material.martensite_finish - mat.martensite_finish == pytest.approx(8.75)
    assert loaded.cooling_time < free.cooling_time
    # the vendor's definition leaves out the last 0.5 % of the stroke: a little sooner
    assert loaded.cooling_time_to(0.995) < loaded.cooling_time
    wire = SMAWireActuator.from_geometry(D_FLEX, 0.1, mat)
    load = LinearLoad.dead(70e6 * A_FLEX)
    errs = []
    for dt in (0.04, 0.02, 0.01):
        run = simulate_actuator(wire, load, "4 A for 1 s", dt=dt)
        errs.append(abs(run.cooling_time - loaded.cooling_time))
        assert run.force_residual(wire, load) < 1e-9  # the balance, recomputed
    assert errs[-1] < errs[0] and errs[-1] < 0.05


def test_operating_points_against_a_dead_load_by_hand() -> None:
    """A 0.508 mm x 100 mm wire: at 70 MPa nothing detwins (below Brinson's 100 MPa), the stroke
    is elastic, 70 (1/E_M - 1/E_A) L0; at 172 MPa (past 170 MPa) all of eps_L = 6.7 % comes in."""
    mat = nitinol_table3()
    EA, EM, eL = mat.young_austenite, mat.young_martensite, mat.max_transformation_strain
    assert EA is not None and EM is not None and eL is not None
    wire = SMAWireActuator.from_geometry(D_FLEX, 0.1, mat)
    d70 = actuator_design(wire, LinearLoad.dead(70e6 * A_FLEX))
    assert d70.stroke == pytest.approx(0.1 * 70e6 * (1 / EM - 1 / EA), rel=1e-9)
    assert d70.transformation_strain == 0.0
    d172 = actuator_design(wire, LinearLoad.dead(172e6 * A_FLEX))
    assert d172.cold_length == pytest.approx(0.1 * (1 + 172e6 / EM + eL), rel=1e-9)
    assert d172.stroke == pytest.approx(0.1 * (172e6 / EM + eL - 172e6 / EA), rel=1e-9)
    assert d172.work == pytest.approx(172e6 * A_FLEX * d172.stroke, rel=1e-12)  # F * stroke
    assert d172.transformation_strain > mat.long_life_strain  # 6.7 % > 4 %: short life
    for d in (d70, d172):  # the balance at both operating points, recomputed
        assert float(wire.force(d.hot_length, 0.0, 0.0)) == pytest.approx(d.hot_force, rel=1e-9)
        cold = float(wire.force(d.cold_length, 1.0, d.cold_memory))
        assert cold == pytest.approx(d.cold_force, rel=1e-9)


def test_antagonist_and_bias_spring_by_hand() -> None:
    """The paper's spring against its cold twin (issue 18): x = (Lm - L0)(k_A - k_M)/(k_A + k_M),
    15.3 deg at the 12 mm lever; a bias spring's work is the trapezoid under its line."""
    s = paper_spring()
    kA, kM = float(s.stiffness(0.0)), float(s.stiffness(1.0))
    ant = LinearLoad.antagonist(s, L_M)
    L_hot = equilibrium_length(s, ant, 0.0)
    x = L_M - L_hot
    assert x == pytest.approx((L_M - L_A) * (kA - kM) / (kA + kM), rel=1e-9)
    assert math.degrees(x / ARM) == pytest.approx(15.3, rel=0.01)  # issue 18
    d = actuator_design(s, ant)
    assert d.cold_length == pytest.approx(L_M, rel=1e-12)  # two cold twins balance midway
    bias = LinearLoad.bias(50.0, 0.5, s)  # 50 N/m, 0.5 N at the trained length
    db = actuator_design(s, bias)
    # hot: kA (L - L0) = 0.5 + 50 (L0 - L); cold: kM (L - L0) = 0.5 + 50 (L0 - L)
    assert db.hot_length - L_A == pytest.approx(0.5 / (kA + 50.0), rel=1e-9)
    assert db.cold_length - L_A == pytest.approx(0.5 / (kM + 50.0), rel=1e-9)
    assert db.work == pytest.approx(0.5 * (db.hot_force + db.cold_force) * db.stroke, rel=1e-12)
    assert db.hot_stress == pytest.approx(float(s.shear_stress(db.hot_force)), rel=1e-12)
    for des, load in ((d, ant), (db, bias)):  # element force = load force at both points
        assert float(s.force(des.hot_length, 0.0)) == pytest.approx(float(load(des.hot_length)))
        cold = float(s.force(des.cold_length, 1.0))
        assert cold == pytest.approx(float(load(des.cold_length)))


# -------------------------------------------------------------------------------------------------
# The compiled law (mechanics/sma/_element_kernel.py) against the element's NumPy formulation
# (SMAElement._stress_numpy and _memory_numpy, the reference): the same operations in the same
# order, so the same numbers to the last bit.


def _random_state(rng: np.random.Generator, shape: tuple[int, ...], L0: float, strain: float):
    """Lengths around ``L0`` (tension and compression, through detwinning), fractions with the
    ends 0 and 1 and values outside [0, 1] (clipped), memories of both signs and beyond the cap."""
    L = L0 * (1.0 + rng.uniform(-3.0, 3.0, shape) * strain)
    xi = rng.choice([0.0, 1.0, -0.1, 1.2, 0.5], shape) * (rng.random(shape) < 0.3) + rng.uniform(
        0.0, 1.0, shape
    ) * (rng.random(shape) >= 0.3)
    xi_before = np.clip(xi + rng.uniform(-0.3, 0.5, shape), -0.1, 1.1)
    m = rng.uniform(-1.5, 1.5, shape) * strain * (rng.random(shape) < 0.8)
    return L, xi, xi_before, m


def _random_spring_grid(rng: np.random.Generator, shape: tuple[int, ...]) -> SMASpring:
    """Springs of random geometry on one material, stacked to ``shape``."""
    mat = nitinol_table3()
    springs = []
    for _ in range(math.prod(shape)):
        d, D, n, L0 = (rng.uniform(*r) for r in ((0.3e-3, 1e-3), (3e-3, 8e-3), (10, 50),
                                                 (10e-3, 40e-3)))  # fmt: skip
        springs.append(SMASpring.from_geometry(d, D, n, L0, mat))
    flat = stack_springs(springs)
    from dataclasses import fields, replace

    return replace(
        flat,
        **{
            f.name: getattr(flat, f.name).reshape(shape)
            for f in fields(flat)
            if isinstance(getattr(flat, f.name), np.ndarray)
        },
    )


@pytest.mark.parametrize("kind", ["spring_grid", "spring", "wire"])
def test_the_compiled_law_gives_the_numpy_formulation_bit_for_bit(kind: str) -> None:
    from tendrilsim.mechanics.sma import _element

    if _element._kernels() is None:
        pytest.skip("kernels interpreted: the element takes its NumPy path (no kernel to compare)")
    rng = np.random.default_rng(18)
    shape = (22, 2, 2)
    if kind == "spring_grid":  # the robot's case: every field an (n, H, 2) array
        el: SMASpring | SMAWireActuator = _random_spring_grid(rng, shape)
        L0, strain = 30e-3, 0.2
    elif kind == "spring":  # one spring, arrays of states (the fields broadcast)
        el = paper_spring()
        L0, strain = L_A, 0.3
    else:  # a tension-only wire
        el = SMAWireActuator.from_geometry(0.5e-3, 0.1, nitinol_table3())
        L0, strain = 0.1, 0.04
    for _ in range(20):
        L, xi, xi0, m = _random_state(rng, shape, L0, strain)
        s_ref, m_ref = el._stress_numpy(L, xi, m)
        s, mk = el._stress_and_memory(L, xi, m)
        assert np.array_equal(s, s_ref) and np.array_equal(mk, m_ref)
        assert np.array_equal(el.stress(L, xi, m), s_ref)
        assert np.array_equal(el.force(L, xi, m), s_ref * el.force_per_stress)
        assert np.array_equal(el.update_memory(L, xi, xi0, m), el._memory_numpy(L, xi, xi0, m))
        # the states reach every branch of the law: elastic, on the line, capped, reversed
        assert np.any(mk != np.clip(m, -el.strain_limit, el.strain_limit))
        assert np.any(s_ref < 0.0) == (kind != "wire")
    # scalars and broadcasting: a 0-d answer, and a row of lengths against one state
    one = el._stress_numpy(L0 * 1.01, 1.0, 0.0)[0]
    assert el.force(L0 * 1.01, 1.0).shape == np.asarray(one).shape
    if kind != "spring_grid":
        Ls = L0 * np.linspace(0.9, 1.1, 7)
        ref = el._stress_numpy(Ls, 0.7, 0.0)[0] * el.force_per_stress
        assert np.array_equal(el.force(Ls, 0.7, 0.0), ref)


def test_the_compiled_pair_torque_gives_the_springset_numpy_path_bit_for_bit() -> None:
    # SpringSet.torque (robot/engines/_protocol.py) in one kernel, against its NumPy formulation
    # written out: lengths L_m - sign a theta, the element's NumPy law, then a (F_0 - F_1)
    from tendrilsim.mechanics.sma import _element
    from tendrilsim.robot.engines import SpringSet

    if _element._kernels() is None:
        pytest.skip("kernels interpreted: SpringSet.torque takes its NumPy path")
    rng = np.random.default_rng(5)
    n, H = 22, 2
    el = _random_spring_grid(rng, (n, H, 2))
    mounted = el.trained_length * rng.uniform(1.0, 1.4, (n, H, 2))
    arm = rng.uniform(5e-3, 20e-3, (n, H))
    for _ in range(20):
        _, xi, _, m = _random_state(rng, (n, H, 2), 30e-3, 0.2)
        springs = SpringSet(
            element=el, martensite=xi, memory=m, temperature=np.full((n, H, 2), 300.0),
            mounted_length=mounted, lever_arm=arm, drive=np.zeros((n, H, 2)),
        )  # fmt: skip
        theta = rng.uniform(-0.5, 0.5, (n, H))
        sign = np.array([1.0, -1.0])
        L = mounted - sign * arm[..., None] * theta[..., None]
        F = el._stress_numpy(L, xi, m)[0] * el.force_per_stress
        ref = arm * (F[..., 0] - F[..., 1])
        assert np.array_equal(springs.torque(theta), ref)
        # other shapes (a batch of angles) take the NumPy path, with the same numbers
        batch = np.stack([theta, -theta])
        assert np.array_equal(springs.torque(batch)[0], ref)


def test_memory_and_force_is_update_memory_then_force() -> None:
    # SMAElement.memory_and_force (one kernel pass) against its definition, the two NumPy
    # formulations in turn: m = _memory_numpy(...), F = _stress_numpy(L, xi, m) * F/s
    rng = np.random.default_rng(11)
    el = _random_spring_grid(rng, (22, 1, 2))
    for _ in range(20):
        L, xi, xi0, m = _random_state(rng, (22, 1, 2), 30e-3, 0.2)
        m_ref = el._memory_numpy(L, xi, xi0, m)
        F_ref = el._stress_numpy(L, xi, m_ref)[0] * el.force_per_stress
        m_new, F = el.memory_and_force(L, xi, xi0, m)
        assert np.array_equal(m_new, m_ref) and np.array_equal(F, F_ref)


def test_the_compiled_pair_step_gives_the_numpy_sequence_bit_for_bit() -> None:
    # SMAElement._pair_step (the robot loop's update_forces in one kernel) against the NumPy
    # sequence it replaces: lengths L_m - sign a theta, _memory_numpy, _stress_numpy at the new
    # memory times F/s, then equivalent_stress(max(F, 0))
    from tendrilsim.mechanics.sma import _element

    if _element._kernels() is None:
        pytest.skip("kernels interpreted: update_forces takes its NumPy path")
    rng = np.random.default_rng(23)
    n, H = 22, 2
    el = _random_spring_grid(rng, (n, H, 2))
    mounted = el.trained_length * rng.uniform(1.0, 1.4, (n, H, 2))
    arm = rng.uniform(5e-3, 20e-3, (n, H))
    for _ in range(20):
        _, xi, xi0, m = _random_state(rng, (n, H, 2), 30e-3, 0.2)
        theta = rng.uniform(-0.5, 0.5, (n, H))
        L = mounted - np.array([1.0, -1.0]) * arm[..., None] * theta[..., None]
        m_ref = el._memory_numpy(L, xi, xi0, m)
        F_ref = el._stress_numpy(L, xi, m_ref)[0] * el.force_per_stress
        s_ref = el.equivalent_stress(np.maximum(F_ref, 0.0))
        out = el._pair_step(theta, mounted, arm, xi, xi0, m)
        assert out is not None
        for got, ref in zip(out, (m_ref, F_ref, s_ref), strict=True):
            assert np.array_equal(got, ref)
    # a shape that is not the element's: no kernel (the caller takes the NumPy sequence)
    assert el._pair_step(np.zeros((n, 1)), mounted, arm, xi, xi0, m) is None
