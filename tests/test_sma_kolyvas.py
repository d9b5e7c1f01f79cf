"""The SMA spring model against a published antagonistic SMA-spring device (issue 18).

Source: Kolyvas et al. (2018), "Model based design of antagonistic shape memory alloy spring
devices", J. Intell. Mater. Syst. Struct., doi:10.1177/1045389X18770880. The paper's text was not
reachable here; the numbers below are the ones in the authors' public repository that accompanies
the paper (github.com/efthymiosKolyvas/modelBasedDesignSMAs, commit ccf48ae): the spring of the
experiment (``experiment/pythonFiles/utilities/springProperties.py``: d = 0.51 mm, D = 3.45 mm,
8 active coils, 0.35 ohm, 0.1155 J/K) and the parameters of the simulation
(``simulationFiles/``: free length 6 mm, three springs anchored 36 mm apart with 2 mm of fittings
each, Ms/Mf/Af/As = 60/43/83/69 degC, and a force-deflection operator in gram-force and mm with
elastic slopes 50 and 80 gf/mm, detwinning from 110 gf to 460 gf over 24 mm of transformation
deflection, and a stress rate of 10.6 gf/K). docs/design.md ("Against a published antagonistic
device") tabulates the comparison; these tests pin the model's side of it to hand calculations
and state each gap as a number, so that a change of the model that moves a gap fails here.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from tendrilsim.mechanics.materials import flexinol, nitinol_table3
from tendrilsim.mechanics.sma import SMASpring

GF = 9.80665e-3  # N per gram-force
# Kolyvas et al. 2018, the authors' repository (see the module docstring)
D_WIRE, D_COIL, COILS, FREE_LENGTH = 0.51e-3, 3.45e-3, 8.0, 6.0e-3
K_R_OHM, K_HEAT_CAPACITY = 0.35, 0.1155  # ohm, J/K (one spring)
K_SLOPE_SMALL, K_SLOPE_LARGE = 50.0, 80.0  # gf/mm, the operator's elastic slopes
K_DETWIN_START, K_DETWIN_FINISH, K_TRANSFORMATION = 110.0, 460.0, 24.0  # gf, gf, mm
K_STRESS_RATE = 10.6  # gf/K
K_MS, K_MF, K_AF, K_AS = 60.0, 43.0, 83.0, 69.0  # degC
# the rig: three springs at 120 deg, anchors 36 mm apart, node at the centroid, 2 mm fittings
K_DEFLECTION = 36.0 / math.sqrt(3.0) - (6.0 + 2.0)  # mm, each spring at the symmetric point


@pytest.fixture(scope="module")
def spring() -> SMASpring:
    return SMASpring.from_geometry(D_WIRE, D_COIL, COILS, FREE_LENGTH, nitinol_table3())


def test_rates_against_the_hand_formula_and_the_published_slopes(spring: SMASpring) -> None:
    """k = G d^4 / (8 D^3 n) by hand with Table 3's G_A / G_M = 28.2 / 10.5 GPa: 725.9 / 270.3
    N/m. Kolyvas's operator has 50 gf/mm (490.3 N/m) below detwinning and 80 gf/mm (784.5 N/m)
    past it; read as two-modulus rates they mean G = 19.0 and 30.5 GPa. Gap: the model's hot rate
    is 7.5 % below their stiff slope, its cold rate 45 % below their soft one."""
    kA, kM = float(spring.stiffness(0.0)), float(spring.stiffness(1.0))
    hand = D_WIRE**4 / (8 * D_COIL**3 * COILS)
    assert kA == pytest.approx(28.2e9 * hand, rel=1e-12)
    assert kA == pytest.approx(725.93, abs=0.01)
    assert kM == pytest.approx(270.29, abs=0.01)
    assert kA / (K_SLOPE_LARGE * GF * 1e3) == pytest.approx(0.925, abs=0.001)
    assert kM / (K_SLOPE_SMALL * GF * 1e3) == pytest.approx(0.551, abs=0.001)
    # their slopes as shear moduli of the same geometry
    g_small = K_SLOPE_SMALL * GF * 1e3 / hand
    g_large = K_SLOPE_LARGE * GF * 1e3 / hand
    assert g_small == pytest.approx(19.05e9, rel=1e-3)
    assert g_large == pytest.approx(30.48e9, rel=1e-3)


def test_resistance_and_heat_capacity_of_the_spring_wire(spring: SMASpring) -> None:
    """The thermal model heats pi D n = 86.71 mm of wire. R = rho L / A with Table 3's 82 / 76
    uohm cm: 0.348 / 0.323 ohm; Kolyvas's 0.35 ohm (two digits, +-0.005) agrees with the
    austenite value to 0.6 %. Heat capacity m c: 0.0368 J/K with Table 3's 322 J/(kg K), 0.0956
    J/K with Dynalloy's 837; their 0.1155 J/K (what it includes is not stated in the code) is
    3.1x and 1.2x these."""
    w = spring.wire
    assert w.length == pytest.approx(math.pi * D_COIL * COILS, rel=1e-12)
    area = math.pi * D_WIRE**2 / 4
    assert w.resistance(0.0) == pytest.approx(82e-8 * w.length / area, rel=1e-12)
    assert w.resistance(0.0) == pytest.approx(K_R_OHM, abs=0.005)  # within their last digit
    assert w.resistance(1.0) == pytest.approx(0.3226, abs=1e-4)
    mass = 6450.0 * area * w.length
    assert w.heat_capacity == pytest.approx(mass * 322.0, rel=1e-12)
    assert K_HEAT_CAPACITY / w.heat_capacity == pytest.approx(3.14, abs=0.01)
    assert K_HEAT_CAPACITY / (mass * 837.0) == pytest.approx(1.21, abs=0.01)


def test_detwinning_and_the_cold_force_at_the_rigs_deflection(spring: SMASpring) -> None:
    """Detwinning starts at tau_s = 100 MPa / sqrt(3) = 57.7 MPa (Brinson's 100 MPa, von Mises),
    F = tau pi d^3 / (8 D) = 0.872 N (88.9 gf) against Kolyvas's 110 gf (-19 %). The model's
    plateau spans gamma_L = sqrt(3) 6.7 % = 68.1 mm of deflection up to 151 gf; theirs 24 mm up to
    460 gf. At the rig's deflection (each spring 12.78 mm past free length) the cold spring,
    loaded from zero, pulls 0.955 N in the model and 110 + 12.70 (12.78 - 2.2) = 244.5 gf =
    2.397 N in their operator: the model's detwinning plateau (annealed NiTi) is 14x softer than
    the trained springs'. The same gap as Flexinol's wire rule (docs/paper-comparison.md)."""
    fps = math.pi * D_WIRE**3 / (8 * D_COIL)
    f_start = float(spring.detwin_start) * fps
    assert f_start == pytest.approx(100e6 / math.sqrt(3) * fps, rel=1e-12)
    assert f_start / GF == pytest.approx(88.89, abs=0.01)
    assert f_start / (K_DETWIN_START * GF) == pytest.approx(0.808, abs=0.001)
    plateau = float(spring.strain_limit / spring.strain_per_length)
    assert plateau == pytest.approx(math.sqrt(3) * 0.067 * math.pi * COILS * D_COIL**2 / D_WIRE)
    assert plateau * 1e3 == pytest.approx(68.07, abs=0.01)
    # their operator, evaluated by hand on the loading branch from zero
    slope = (K_DETWIN_FINISH - K_DETWIN_START) / (
        K_DETWIN_FINISH / K_SLOPE_LARGE + K_TRANSFORMATION - K_DETWIN_START / K_SLOPE_SMALL
    )
    theirs = (K_DETWIN_START + slope * (K_DEFLECTION - K_DETWIN_START / K_SLOPE_SMALL)) * GF
    assert theirs == pytest.approx(2.397, abs=0.001)
    ours = float(spring.force(FREE_LENGTH + K_DEFLECTION * 1e-3, 1.0, 0.0))
    assert ours == pytest.approx(0.9547, abs=1e-4)
    # the model's point lies on its plateau: above the start, below the finish force
    assert f_start < ours < float(spring.detwin_finish) * fps


def test_transformation_temperatures_and_stress_rate_against_table3() -> None:
    """Their zero-load Mf/Ms/As/Af = 43/60/69/83 degC against the preset's 42/52/68/80 (within
    1-3 K except Ms, 8 K). Their 10.6 gf/K, as the element's equivalent tensile stress
    sqrt(3) 8 F D / (pi d^3), is 11.92 MPa/K: between Brinson's C_M = 8 and C_A = 13.8 MPa/K."""
    mat = nitinol_table3()
    ours = [mat.martensite_finish, mat.martensite_start, mat.austenite_start, mat.austenite_finish]
    theirs = [K_MF, K_MS, K_AS, K_AF]
    gaps = [t + 273.15 - o for t, o in zip(theirs, ours, strict=True)]
    assert gaps == pytest.approx([1.0, 8.0, 1.0, 3.0], abs=1e-9)
    rate = K_STRESS_RATE * GF * math.sqrt(3) * 8 * D_COIL / (math.pi * D_WIRE**3)
    assert rate / 1e6 == pytest.approx(11.92, abs=0.01)
    assert mat.stress_rate_martensite < rate < mat.stress_rate_austenite


@pytest.fixture(scope="module")
def flexinol_spring() -> SMASpring:
    return SMASpring.from_geometry(D_WIRE, D_COIL, COILS, FREE_LENGTH, flexinol())


def test_the_flexinol_preset_against_the_trained_springs(flexinol_spring: SMASpring) -> None:
    """The ``flexinol`` preset (detwinning 28.7 -> 70 MPa up to 4 %, derived from Dynalloy's wire
    rules; moduli as Table 3) in the same spring. Rates unchanged (725.9 / 270.3 N/m: the vendor
    publishes no moduli). Detwinning starts at 28.7 MPa / sqrt(3) in shear: 25.51 gf (Kolyvas 110
    gf, -77 %) and ends at 62.23 gf (460 gf) after sqrt(3) 4 % = 40.64 mm of deflection (24 mm).
    At the rig's 12.78 mm the cold spring pulls 0.352 N (Kolyvas 2.397 N, -85 %; Table 3 0.955
    N). Their 2.397 N is a Wahl shear stress of 193.8 MPa (C = 6.765, K_W = 1.2210): 2.8x the
    vendor's 70 MPa cooling-deformation rule (0.866 N for this spring) and above even its 172 MPa
    heating-pull rule (2.127 N). No constants derived from the vendor's rules reach it: read as
    shear stresses (the spring pages quote the same 172 / 70 MPa), the plateau gives 0.596 N.
    Electrics with Dynalloy's 100 / 80 uohm cm: 0.424 / 0.340 ohm (their 0.35 ohm: +21 % / -3 %);
    heat capacity with 0.2 cal/(g K): 0.0956 J/K (theirs 1.21x)."""
    s = flexinol_spring
    w = s.wire
    area = math.pi * D_WIRE**2 / 4
    assert w.resistance(0.0) == pytest.approx(100e-8 * w.length / area, rel=1e-12)
    assert w.resistance(0.0) == pytest.approx(0.4245, abs=1e-4)
    assert w.resistance(1.0) == pytest.approx(0.3396, abs=1e-4)
    assert K_HEAT_CAPACITY / w.heat_capacity == pytest.approx(1.21, abs=0.01)
    fps = math.pi * D_WIRE**3 / (8 * D_COIL)
    assert float(s.stiffness(0.0)) == pytest.approx(725.93, abs=0.01)
    assert float(s.stiffness(1.0)) == pytest.approx(270.29, abs=0.01)
    f_start = float(s.detwin_start) * fps
    assert f_start == pytest.approx(28.7e6 / math.sqrt(3) * fps, rel=1e-12)
    assert f_start / GF == pytest.approx(25.51, abs=0.01)
    assert float(s.detwin_finish) * fps / GF == pytest.approx(62.23, abs=0.01)
    plateau = float(s.strain_limit / s.strain_per_length)
    assert plateau * 1e3 == pytest.approx(math.sqrt(3) * 0.04 * math.pi * COILS * D_COIL**2
                                          / D_WIRE * 1e3)  # fmt: skip
    assert plateau * 1e3 == pytest.approx(40.64, abs=0.01)
    ours = float(s.force(FREE_LENGTH + K_DEFLECTION * 1e-3, 1.0, 0.0))
    assert ours == pytest.approx(0.3519, abs=1e-4)
    assert ours / 2.397 - 1 == pytest.approx(-0.853, abs=0.001)
    assert float(s.index) == pytest.approx(6.7647, abs=1e-4)
    assert float(s.shear_stress(2.397)) / 1e6 == pytest.approx(193.8, abs=0.1)
    assert float(s.force_at_shear_stress(70e6)) == pytest.approx(0.866, abs=0.001)
    assert float(s.force_at_shear_stress(172e6)) == pytest.approx(2.127, abs=0.001)
    # the vendor's spring rules read as shear stresses (28.7 / 70 MPa in shear, not / sqrt(3)):
    # still 0.596 N at the rig's deflection, -75 %
    r3 = math.sqrt(3)
    mat = flexinol()
    shear_read = dataclasses.replace(
        mat,
        detwinning_start_stress=mat.detwinning_start_stress * r3,
        detwinning_finish_stress=mat.detwinning_finish_stress * r3,
    )
    s2 = SMASpring.from_geometry(D_WIRE, D_COIL, COILS, FREE_LENGTH, shear_read)
    assert float(s2.detwin_start) == pytest.approx(28.7e6, rel=1e-12)
    f2 = float(s2.force(FREE_LENGTH + K_DEFLECTION * 1e-3, 1.0, 0.0))
    assert f2 == pytest.approx(0.5957, abs=1e-4)
    assert f2 / 2.397 - 1 == pytest.approx(-0.751, abs=0.001)


# the rig's plane: anchors on the vertices of an equilateral triangle of side 36 mm, the node at
# its centroid, 2 mm of fittings between anchor and spring (Kolyvas's initializationFile.m)
_R = 36e-3 / math.sqrt(3)
_ANCHORS = [(_R * math.cos(a), _R * math.sin(a)) for a in (math.pi / 2, 7 * math.pi / 6,
                                                            11 * math.pi / 6)]  # fmt: skip


def _node_with_one_spring_hot(s: SMASpring) -> tuple[float, list[float], list[float]]:
    """All three springs cold at the symmetric point (each 12.78 mm past free length, loaded
    from zero), then spring 0 fully hot (xi = 0, its memory recovered) and the two others cold,
    loaded further from the memory they hold. By symmetry the node moves toward anchor 0 along
    the y axis: the balance there solved by brentq; the 2-D net force at that node is then
    checked to vanish. Returns (node displacement, lengths, forces), m and N."""
    import numpy as np
    from scipy.optimize import brentq

    q = np.array(_ANCHORS)
    fit = 2e-3
    m0 = float(s.update_memory(_R - fit, 1.0, 1.0, 0.0))
    xi, mem = (0.0, 1.0, 1.0), (0.0, m0, m0)

    def forces(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        v = q - p
        dist = np.linalg.norm(v, axis=1)
        f = np.array([float(s.force(dist[j] - fit, xi[j], mem[j])) for j in range(3)])
        return (f[:, None] * v / dist[:, None]).sum(axis=0), dist - fit, f

    y = brentq(lambda y: float(forces(np.array([0.0, y]))[0][1]), 0.0, _R - fit - 1e-4,
               xtol=1e-15)  # fmt: skip
    net, lengths, f = forces(np.array([0.0, y]))
    assert np.abs(net).max() < 1e-9 * f.max()
    return y, list(lengths), list(f)


def test_three_springs_at_120_deg_one_hot_two_cold() -> None:
    """The planar device, one spring hot and two cold (quasi-static, the model's force law).
    Table 3 NiTi: the node moves 10.66 mm toward the hot spring's anchor; the hot spring is then
    2.12 mm past its free length and pulls 1.542 N (Wahl shear 124.7 MPa, inside the 172 MPa
    rule); each cold one 19.70 mm and 1.015 N, at 40.53 deg to the axis there (60 deg at the
    centroid; balance: 1.542 = 2 x 1.015 x cos 40.53 deg). flexinol: 11.89 mm, hot 0.899 mm past
    free length and 0.652 N (52.8 MPa), cold 20.64 mm and 0.419 N at 38.94 deg. Nothing
    published to compare with was reachable: Kolyvas's repository holds no measured node
    positions; its simulation's controller steers the node to ``referencePoints`` lj/10 =
    3.6 mm from the centroid, each opposite one anchor; with one spring fully hot either preset
    moves the node about 3x that far (toward an anchor). Not a validation."""

    for mat, disp, (l_hot, l_cold), (f_hot, f_cold), tau_hot in (
        (nitinol_table3(), 10.660, (8.125, 25.698), (1.5424, 1.0147), 124.7),
        (flexinol(), 11.886, (6.899, 26.641), (0.6523, 0.4193), 52.8),
    ):
        s = SMASpring.from_geometry(D_WIRE, D_COIL, COILS, FREE_LENGTH, mat)
        y, lengths, f = _node_with_one_spring_hot(s)
        assert y * 1e3 == pytest.approx(disp, abs=1e-3)
        assert lengths[0] * 1e3 == pytest.approx(l_hot, abs=1e-3)
        assert lengths[1] == pytest.approx(lengths[2], rel=1e-12)  # symmetric
        assert lengths[1] * 1e3 == pytest.approx(l_cold, abs=1e-3)
        assert f[0] == pytest.approx(f_hot, abs=1e-4)
        assert f[1] == pytest.approx(f_cold, abs=1e-4)
        assert float(s.shear_stress(f[0])) / 1e6 == pytest.approx(tau_hot, abs=0.1)
        # the balance along the axis by hand: F_hot = 2 F_cold cos(angle of a cold spring)
        ax, ay = _ANCHORS[1]
        cos_b = (y - ay) / math.hypot(ax, y - ay)
        assert f[0] == pytest.approx(2 * f[1] * cos_b, rel=1e-9)
        assert y > 36e-3 / 10  # beyond the controller's 3.6 mm targets
