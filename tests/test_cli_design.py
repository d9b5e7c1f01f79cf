"""``tendrilsim design``: JSON keys and values, tables, plots, and bad input (exit 2)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from tendrilsim.cli import main


def run_json(capsys, *argv):
    assert main(["design", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_spring_json(capsys):
    # G = 80 GPa, d = 0.5 mm, D = 5 mm, l0 = 10 pi D = 157.0796 mm: n_c = 10,
    # K = 80e9 * 6.25e-14 / (8 * 1.25e-7 * 10) = 500 N/m, l1 = 1.0 * 10 * 0.5 mm = 5 mm.
    out = run_json(
        capsys,
        "spring",
        "--shear-modulus",
        "80GPa",
        "--wire-diameter",
        "0.5mm",
        "--coil-diameter",
        "5mm",
        "--free-length",
        f"{10 * math.pi * 5:.10f}mm",
    )
    assert out["coils"] == pytest.approx(10.0)
    assert out["stiffness"] == pytest.approx(500.0)
    assert out["coiled_length"] == pytest.approx(5e-3)
    assert out["warnings"] == []


def test_spring_table_and_index_warning(capsys):
    argv = [
        "design",
        "spring",
        "--shear-modulus",
        "28GPa",
        "--wire-diameter",
        "0.5mm",
        "--coil-diameter",
        "1mm",
        "--coils",
        "4",
        "--packing",
        "1.2",
        "--length",
        "5mm",
    ]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "stiffness K" in text and "coiled length l1" in text
    assert "warning: spring index D/d_t = 2" in text


def test_sma_adiabatic_current(capsys):
    # Paper: 0.5 mm, 25 -> 80 degC in 3 s needs 1.3-1.4 A (hand calculation in test_mechanics_sma).
    out = run_json(
        capsys,
        "sma",
        "--adiabatic",
        "--wire-diameter",
        "0.5mm",
        "--start",
        "25degC",
        "--target",
        "80degC",
        "--time",
        "3s",
    )
    assert out["current"] == pytest.approx(1.3898, rel=1e-4)
    assert sorted(out["current_range"]) == pytest.approx([1.3380, 1.3898], rel=1e-4)


def test_sma_adiabatic_time(capsys):
    out = run_json(
        capsys,
        "sma",
        "--adiabatic",
        "--wire-diameter",
        "0.5mm",
        "--start",
        "25degC",
        "--target",
        "80degC",
        "--current",
        "1.3898A",
        "--length",
        "100mm",
    )
    assert out["time"] == pytest.approx(3.0, rel=1e-4)
    # energy m c dT = 1.26645e-4 kg * 322 * 55 = 2.2429 J
    assert out["energy"] == pytest.approx(2.2429, rel=1e-4)


def test_sma_model_current_for_time(capsys):
    out = run_json(
        capsys,
        "sma",
        "--wire-diameter",
        "0.5mm",
        "--target",
        "80degC",
        "--time",
        "3s",
        "--h",
        "30 W/m^2/K",
    )
    assert out["mode"] == "model"
    assert out["time_to_finish"] == pytest.approx(3.0, rel=1e-5)
    assert out["current"] > 1.4
    assert abs(out["energy_balance"]["residual"]) < 1e-6 * out["energy_balance"]["electrical"]


def test_sma_profile_and_plot(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png = tmp_path / "sma.png"
    argv = [
        "design",
        "sma",
        "--wire-diameter",
        "0.75mm",
        "--target",
        "55degC",
        "--profile",
        "2 A for 10 s",
        "--plot",
        str(png),
    ]
    assert main(argv) == 0
    assert "2 A for 10 s, then cooling" in capsys.readouterr().out
    assert png.stat().st_size > 1000


def test_sma_preset_json(capsys):
    out = run_json(capsys, "sma", "--preset", "coiling-wire")
    lo, hi = sorted(out["eq11"]["current_range"])
    assert 1.3 <= lo < hi <= 1.4
    assert out["hold"]["time_to_finish"] > 3.0
    assert out["paper_drive"]["time_to_finish"] is None  # never: inf -> null


def test_perversion_and_capstan(tmp_path, capsys):
    csv = tmp_path / "c.csv"
    out = run_json(
        capsys,
        "perversion",
        "--free-length",
        "200mm",
        "--coil-diameter",
        "10mm",
        "--end-to-end",
        "100mm",
        "--wire-diameter",
        "1mm",
        "--save",
        str(csv),
    )
    assert abs(out["net_twist"]) < 1e-12
    assert out["end_to_end"] == pytest.approx(0.1)
    assert csv.read_text().startswith("s,x,y,z,tx,ty,tz")
    # 4 coils, mu = 0.3: exp(0.3 * 8 pi) = 1881.5; 0.1 N at the tip holds 188.15 N.
    out = run_json(capsys, "capstan", "--friction", "0.3", "--coils", "4", "--tip-tension", "0.1N")
    assert out["ratio"] == pytest.approx(1881.5, rel=1e-4)
    assert out["holding_force"] == pytest.approx(188.15, rel=1e-4)
    out = run_json(capsys, "capstan", "--friction", "0.3", "--wrap-angle", "4turn")
    assert out["wrap_angle"] == pytest.approx(8 * math.pi)


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (
            ["sma", "--adiabatic", "--wire-diameter=-0.5mm", "--target", "80degC", "--time", "3s"],
            r"--wire-diameter: .-0.5mm. \(-0.5 mm\) is outside the allowed range \(0, 100\] mm",
        ),
        (
            [
                "sma",
                "--adiabatic",
                "--wire-diameter",
                "0.5mm",
                "--start",
                "85degC",
                "--target",
                "80degC",
                "--time",
                "3s",
            ],
            "must be above --start",
        ),
        (["sma", "--preset", "nope"], "unknown device 'nope'; presets"),
        (
            ["sma", "--adiabatic", "--wire-diameter", "0.5", "--target", "80degC", "--time", "3s"],
            "needs a unit",
        ),
        (["sma", "--wire-diameter", "0.5mm", "--target", "80degC"], "exactly one of --current"),
        (["sma", "--preset", "free-coiling", "--wire-diameter", "2mm"], "cannot be combined"),
        (
            [
                "spring",
                "--shear-modulus",
                "80GPa",
                "--wire-diameter",
                "0.5mm",
                "--coil-diameter",
                "0.4mm",
                "--coils",
                "3",
            ],
            "must exceed wire_diameter",
        ),
        (
            [
                "perversion",
                "--free-length",
                "100mm",
                "--coil-diameter",
                "5mm",
                "--end-to-end",
                "150mm",
            ],
            "--end-to-end: .150mm. is longer than the wire",
        ),
        (["capstan", "--friction", "-1", "--coils", "2"], "--friction: -1 is outside the allowed"),
        (
            ["capstan", "--friction", "0.3", "--result", "/nonexistent/run"],
            "not a tendrilsim result",
        ),
    ],
)
def test_bad_input_exit_2(capsys, argv, match):
    assert main(["design", *argv]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "error:" in err
    import re

    assert re.search(match, err), err


def test_sma_forces_of_a_flexinol_wire(capsys):
    """0.508 mm wire: Dynalloy's rules by hand, F = sigma pi d^2 / 4: 34.86 N at 172 MPa and
    14.19 N at 70 MPa (the rules as the vendor's "Flexinol Actuator Springs" page states them; the
    wire table's 0.020" row, 3560 g, was not found in a stored source, so it is not asserted
    here: docs/paper-comparison.md). The default
    load is a dead load at the cooling deformation force; under it Mf rises by 70 / 8 K."""
    out = run_json(
        capsys, "sma", "--wire-diameter", "0.508mm", "--profile", "4 A for 1 s", "--h", "60"
    )
    f = out["forces"]
    area = math.pi * 0.508e-3**2 / 4
    assert f["heating_pull_force"] == pytest.approx(172e6 * area, rel=1e-12)
    assert f["cooling_deformation_force"] == pytest.approx(70e6 * area, rel=1e-12)
    assert f["load_kind"] == "dead load" and f["load_force"] == f["cooling_deformation_force"]
    assert f["hot_stress"] == pytest.approx(70e6) and f["cold_stress"] == pytest.approx(70e6)
    assert f["loaded_martensite_finish"] == pytest.approx(
        out["material"]["martensite_finish"] + 8.75
    )
    # cooling under the load ends sooner than the stress-free run, and the vendor's definition
    # (last 0.5 % of the stroke left out) sooner still; the run is in balance
    assert f["loaded_vendor_cooling_time"] < f["loaded_cooling_time"] < out["cooling_time"]
    assert f["loaded_force_residual"] < 1e-9
    # the coupled stepper agrees with the other integrator (DOP853 with events) under a dead load
    from tendrilsim.mechanics.materials import nitinol_table3
    from tendrilsim.mechanics.sma import SMAWire, simulate_sma

    ref = simulate_sma(SMAWire(0.508e-3, 0.1, nitinol_table3()), "4 A for 1 s", h=60.0, stress=70e6)
    assert f["loaded_cooling_time"] == pytest.approx(ref.cooling_time, rel=0.01)
    assert f["work_per_cycle"] == pytest.approx(f["load_force"] * f["stroke"], rel=1e-12)
    assert any("does not detwin" in n for n in f["notes"])  # 70 MPa < Brinson's 100 MPa
    assert any("--material flexinol" in n for n in f["notes"])  # the trained-wire preset


def test_sma_forces_of_the_paper_spring_against_its_antagonist(tmp_path, capsys):
    """The section-module spring (issue 18's hand calculation): k_A 199.3, k_M 74.2 N/m, and the
    antagonistic pair mounted at 36 mm settles 7 mm (k_A - k_M)/(k_A + k_M) = 3.20 mm from the
    middle: 15.3 deg at the 12 mm lever."""
    pytest.importorskip("matplotlib")
    png = tmp_path / "pair.png"
    argv = ["sma", "--wire-diameter", "0.75mm", "--coil-diameter", "5.25mm", "--coils",
            f"{29 / 0.75:.12g}", "--trained-length", "29mm", "--antagonist-length", "36mm",
            "--as", "45degC", "--af", "55degC", "--ms", "38degC", "--mf", "30degC",
            "--current", "3A", "--h", "60", "--plot", str(png)]  # fmt: skip
    f = run_json(capsys, *argv)["forces"]
    per_G = 0.75e-3**4 / (8 * 5.25e-3**3 * 29 / 0.75)  # k = G d^4 / (8 D^3 n)
    kA, kM = 28.2e9 * per_G, 10.5e9 * per_G
    assert (f["rate_austenite"], f["rate_martensite"]) == pytest.approx((kA, kM), rel=1e-9)
    assert f["stroke"] == pytest.approx(7e-3 * (kA - kM) / (kA + kM), rel=1e-9)
    assert math.degrees(f["stroke"] / 12e-3) == pytest.approx(15.3, rel=0.01)  # issue 18
    C = 5.25 / 0.75
    kw = (4 * C - 1) / (4 * C - 4) + 0.615 / C
    assert f["wahl_factor"] == pytest.approx(kw)
    per_N = kw * 8 * 5.25e-3 / (math.pi * 0.75e-3**3)  # Wahl: tau = K_W 8 F D / (pi d^3)
    assert f["hot_stress"] == pytest.approx(per_N * f["hot_force"])
    assert f["heating_pull_force"] == pytest.approx(172e6 / per_N)
    assert f["loaded_force_residual"] < 1e-9  # the run under the antagonist is in balance
    assert png.stat().st_size > 1000
    # the table prints the same
    assert main(["design", *argv[:-2]]) == 0
    text = capsys.readouterr().out
    assert "against an antagonist" in text and "work per cycle" in text


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--coils", "10"], "--coils: spring flags; give --coil-diameter"),
        (["--coil-diameter", "5mm"], "needs --coils or --trained-length"),
        (["--dead-load", "1N", "--bias-rate", "100 N/m"], "at most one load"),
        (["--bias-preload", "1N"], "--bias-preload: needs --bias-rate"),
        (["--profile", "1e6 A for 1 s"], "above the 100 A tendrilsim accepts"),
        (["--dead-load=-1N"], "--dead-load: .-1N. .* outside the allowed range"),
        (["--coil-diameter", "5mm", "--coils", "10", "--length", "50mm"], "--length: a spring"),
    ],
)
def test_sma_force_flags_bad_input(capsys, argv, match):
    import re

    base = ["design", "sma", "--wire-diameter", "0.5mm"]
    if "--profile" not in argv:
        base += ["--current", "2A"]
    assert main([*base, *argv]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and re.search(match, err), err


def test_current_bound_is_the_shared_constant():
    from tendrilsim._cli.design import _RANGES
    from tendrilsim.mechanics.sma import MAX_CURRENT

    assert _RANGES["--current"][1] == MAX_CURRENT


def test_cli_module_is_cheap_to_import():
    code = (
        "import sys, tendrilsim._cli.design; "
        "print(any(m in sys.modules for m in ('numpy', 'scipy', 'matplotlib')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
