"""SMA actuators under load, against the vendor's rules and tables (docs/paper-comparison.md).

1. Flexinol wires: the heating pull force at 172 MPa and the cooling time in still air, stress-free
   and under the vendor's 70 MPa and 172 MPa, with the vendor's definition (the last 0.5 % of the
   stroke left out), against Dynalloy's wire table (0.004, 0.006, 0.010 and 0.020 inch, "LT" 70 degC
   alloy, each driven with the table's current for a 1 s contraction); for both material
   presets, ``nitinol_table3`` (the default) and ``flexinol`` (trained wire), with the stroke of
   each wire under dead loads at the 70 and 172 MPa rules.
2. The paper's section-module spring against its antagonist: rates, operating points, stroke,
   hinge angle at the 12 mm lever of issue 18, Wahl-corrected stresses, the vendor's spring rules,
   and the work per cycle.

Run: ``python examples/sma_load.py`` (about 20 s).
"""

from __future__ import annotations

import math

from tendrilsim.mechanics.materials import SMAMaterial, flexinol, nitinol_table3
from tendrilsim.mechanics.sma import (
    LinearLoad,
    SMASpring,
    SMAWire,
    SMAWireActuator,
    actuator_design,
    current_for_time,
    get_device,
    simulate_sma,
)

#: Dynalloy's Flexinol wire table (LT = 70 degC austenite start): diameter (inch), pull force at
#: 172 MPa (g), current for a 1 s contraction (mA), cooling time in static air (s). Only the
#: 0.004 inch row is confirmed (secondary sources: docs/paper-comparison.md); the 0.006, 0.010
#: and 0.020 inch rows are UNCONFIRMED recollections (no stored source), printed with a "*".
FLEXINOL = [
    (0.004, 143, 200, 1.1),
    (0.006, 321, 410, 2.0),
    (0.010, 891, 1050, 5.4),
    (0.020, 3560, 4000, 16.8),
]


def wires(mat: SMAMaterial) -> None:
    c = [t - 273.15 for t in (mat.austenite_start, mat.austenite_finish)]
    m = [t - 273.15 for t in (mat.martensite_start, mat.martensite_finish)]
    print(
        f"Flexinol wire (100 mm), {mat.name} (As/Af {c[0]:g}/{c[1]:g}, Ms/Mf {m[0]:g}/{m[1]:g} "
        "degC), still air:"
    )
    print("  (* table value not confirmed from a stored source; see docs/paper-comparison.md)")
    print(
        f"  {'d [mm]':>7} {'pull@172 [N]':>12} {'table [N]':>9} {'finish [s]':>10} "
        f"{'progress':>8} {'@172 MPa':>8} {'I for 1 s':>9} {'cool 0 MPa':>10} {'70 MPa':>7} "
        f"{'172 MPa':>8} {'(0.5 % left out)':>16} {'table':>6}"
    )
    for d_in, grams, mA, t_table in FLEXINOL:
        d = d_in * 25.4e-3
        area = math.pi * d * d / 4
        w = SMAWire(d, 0.1, mat)
        profile = f"{mA / 1000:g} A for 1 s"
        runs = {s: simulate_sma(w, profile, stress=s * 1e6) for s in (0, 70, 172)}
        star = "" if d_in == 0.004 else "*"  # only the 0.004 inch row is confirmed

        # a run that never began to transform has no cooling time to report
        cool = {
            k: f"{r.cooling_time:.3g}" if r.max_progress > 0 else "n/a" for k, r in runs.items()
        }
        hot = runs[172]
        vendor = f"{hot.cooling_time_to(0.995):.3g}" if hot.max_progress > 0.005 else "n/a"
        print(
            f"  {d * 1e3:7.3f} {172e6 * area:12.3f} {grams * 9.80665e-3:8.3f}{star or ' '} "
            f"{runs[0].time_to_finish:10.3g} {runs[0].max_progress:8.0%} "
            f"{hot.max_progress:8.0%} {current_for_time(w, 1.0):9.3g} "
            f"{cool[0]:>10} {cool[70]:>7} {cool[172]:>8} {vendor:>16} {t_table:6.3g}{star}"
        )
    strokes = []
    for stress in (70e6, 172e6):
        w = SMAWireActuator.from_geometry(0.508e-3, 0.1, mat)
        load = LinearLoad.dead(stress * math.pi * 0.508e-3**2 / 4)
        strokes.append(f"{actuator_design(w, load).stroke / 0.1:.3%} at {stress / 1e6:g} MPa")
    print(f"  dead-load stroke (any diameter): {', '.join(strokes)} (vendor: 3-5 %)\n")


def wires_one_second(mat: SMAMaterial) -> None:
    """Each wire driven with the current that finishes its transformation in 1 s under the
    load (the model's own "current for a 1 s contraction"), then cooled under the same load."""
    print(f"  {mat.name}: each wire driven with the model's current for a 1 s contraction")
    print(
        f"  {'d [mm]':>7} {'table I [A]':>11} {'I 0 MPa':>8} {'70 MPa':>7} {'172 MPa':>8} "
        f"{'cool 0 MPa':>10} {'70 MPa':>7} {'172 MPa':>8} {'70, 0.5 % left out':>18} "
        f"{'table':>6}"
    )
    for d_in, _grams, mA, t_table in FLEXINOL:
        d = d_in * 25.4e-3
        w = SMAWire(d, 0.1, mat)
        star = "" if d_in == 0.004 else "*"
        amps, runs = {}, {}
        for stress in (0, 70, 172):
            amps[stress] = current_for_time(w, 1.0, stress=stress * 1e6)
            runs[stress] = simulate_sma(w, amps[stress], stress=stress * 1e6)
        print(
            f"  {d * 1e3:7.3f} {mA / 1000:10.3g}{star or ' '} {amps[0]:8.3g} {amps[70]:7.3g} "
            f"{amps[172]:8.3g} {runs[0].cooling_time:10.3g} {runs[70].cooling_time:7.3g} "
            f"{runs[172].cooling_time:8.3g} {runs[70].cooling_time_to(0.995):18.3g} "
            f"{t_table:6.3g}{star}"
        )
    print()


def antagonist() -> None:
    mat = get_device("section-module").material
    s = SMASpring.from_geometry(0.75e-3, 5.25e-3, 29 / 0.75, 29e-3, mat)
    d = actuator_design(s, LinearLoad.antagonist(s, 36e-3))
    kA, kM = float(s.stiffness(0.0)), float(s.stiffness(1.0))
    print("\nThe paper's section-module spring against its cold twin (mounted at 36 mm):")
    print(f"  rates k_A / k_M            {kA:.1f} / {kM:.1f} N/m")
    print(f"  hot / cold length          {d.hot_length * 1e3:.3f} / {d.cold_length * 1e3:.3f} mm")
    print(
        f"  stroke                     {d.stroke * 1e3:.3f} mm = "
        f"{math.degrees(d.stroke / 12e-3):.2f} deg at a 12 mm lever"
    )
    print(f"  force hot / cold           {d.hot_force:.3f} / {d.cold_force:.3f} N")
    print(
        f"  Wahl shear stress hot/cold {d.hot_stress / 1e6:.1f} / {d.cold_stress / 1e6:.1f} MPa "
        "(rule 172 MPa)"
    )
    print(
        f"  vendor rules               heating pull {float(s.force_at_shear_stress(172e6)):.3f} N, "
        f"cooling deformation {float(s.force_at_shear_stress(70e6)):.3f} N"
    )
    print(f"  work per cycle             {d.work * 1e3:.3f} mJ")


if __name__ == "__main__":
    wires(nitinol_table3())
    wires(flexinol())
    wires_one_second(flexinol())
    antagonist()
