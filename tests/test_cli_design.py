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


def test_cli_module_is_cheap_to_import():
    code = (
        "import sys, tendrilsim._cli.design; "
        "print(any(m in sys.modules for m in ('numpy', 'scipy', 'matplotlib')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
