"""The command line: run and validate, exit codes, messages, atomic output."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tendrilsim.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = (EXAMPLES / "paper_case1_ideal.toml").read_text()


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_run_case1_prints_summary_and_writes_result(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "case1"
    assert main(["run", str(EXAMPLES / "paper_case1_ideal.toml"), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "grasped" in text and "mm" in text and "coils" in text and "l1 =" in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "grasped"
    assert summary["units"]["l1"] == "m"
    assert (out / "result.npz").is_file()


def test_run_any_outcome_exits_zero(tmp_path: Path) -> None:
    assert (
        main(["run", str(EXAMPLES / "paper_case2.toml"), "-o", str(tmp_path / "c2"), "--quiet"])
        == 0
    )
    assert json.loads((tmp_path / "c2" / "summary.json").read_text())["outcome"] == "slipped"


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ('length = "50 mm"', "", "tendril.length: required field is missing"),
        ('length = "50 mm"', 'length = "50 s"', "tendril.length"),
        ('length = "50 mm"', "length = nan", "tendril.length"),
        ('radius = "1 mm"', 'radius = "-1 mm"', "support[0].radius"),
        ("sections = 100", "sections = 0", "tendril.sections"),
        ('cone_angle = "35 deg"', 'cone_angle = "35 kg"', "circumnutation.cone_angle"),
        ('mode = "3d"', 'mode = "4d"', "circumnutation.mode"),
        ('method = "exact"', 'methd = "exact"', "coiling.methd: unknown field"),
        ("axis = [0, 0, 1]", "axis = [0, 0, 0]", "support[0].axis"),
    ],
)
def test_bad_scenario_exit_2_with_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, field: str
) -> None:
    assert old in CASE1
    path = write(tmp_path, CASE1.replace(old, new, 1))
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert field in err
    assert "Traceback" not in err
    assert not out.exists()  # nothing written
    assert main(["validate", str(path)]) == 2


def test_one_message_per_problem(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = CASE1.replace("sections = 100", "sections = 0").replace(
        'radius = "1 mm"', 'radius = "-1 mm"'
    )
    assert main(["validate", str(write(tmp_path, text))]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2
    assert any("tendril.sections" in e for e in err) and any("support[0].radius" in e for e in err)


def test_not_toml_and_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(write(tmp_path, "this is [ not toml"))]) == 2
    assert "not valid TOML" in capsys.readouterr().err
    assert main(["run", str(tmp_path / "nope.toml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_validate_ok(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(EXAMPLES / "paper_case1_ideal.toml")]) == 0
    out = capsys.readouterr().out
    assert out.strip().endswith("paper_case1_ideal.toml: valid")  # quiet: no scenario dump
    assert main(["validate", "--show", str(EXAMPLES / "paper_case1_ideal.toml")]) == 0
    out = capsys.readouterr().out
    assert '"min_free_length": 0.015' in out  # 30 % of 50 mm, in SI


def test_help_is_fast_and_has_no_traceback() -> None:
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(
        [sys.executable, "-m", "tendrilsim", "--help"], capture_output=True, text=True
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert p.returncode == 0 and "run" in p.stdout
    # the CPU the command used, not the clock (which a busy machine stretches): about 0.1 s;
    # importing numpy alone takes more than 0.1 s, numba more than 0.5 s
    assert cpu < 1.0, cpu
    code = (
        "import sys, tendrilsim.cli; heavy = ('numpy', 'scipy', 'numba', 'pint', 'matplotlib'); "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy))"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.stdout.strip() == "[]"  # nothing heavy is imported by the CLI's module


def test_bad_scenario_through_the_console_script(tmp_path: Path) -> None:
    path = write(tmp_path, CASE1.replace("sections = 100", "sections = -3"))
    p = subprocess.run(
        [sys.executable, "-m", "tendrilsim", "run", str(path)], capture_output=True, text=True
    )
    assert p.returncode == 2
    assert "tendril.sections" in p.stderr and "Traceback" not in p.stderr
