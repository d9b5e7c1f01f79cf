"""``tendrilsim export``: formats, states, output files, exit codes and messages."""

from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from tendrilsim._io import MANIFEST
from tendrilsim.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASE1 = EXAMPLES / "paper_case1_ideal.toml"


@pytest.fixture(scope="module")
def result_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "case1"
    assert main(["run", str(CASE1), "-o", str(out), "--quiet"]) == 0
    return out


def test_scenario_to_mjcf(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "c1.xml"
    assert main(["export", str(CASE1), "--format", "mjcf", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "MJCF" in text and "100 sections" in text and "final" in text
    root = ET.parse(out).getroot()
    assert root.tag == "mujoco" and root.find("compiler").get("angle") == "radian"
    assert root.find("keyframe/key").get("name") == "final"
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != MANIFEST) == [
        "c1.xml"
    ]  # no temporary files left


def test_result_to_urdf_at_a_time(
    result_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "t.urdf"  # format from the extension
    assert (
        main(["export", str(result_dir), "--at", "10s", "-o", str(out), "--radius", "0.1 mm"]) == 0
    )
    assert "t = 10 s" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != MANIFEST) == [
        "t.joints.json",
        "t.joints.yaml",
        "t.urdf",
    ]
    js = json.loads((tmp_path / "t.joints.json").read_text())
    assert js["time"] == 10.0 and len(js["joints"]) == 500
    robot = ET.parse(out).getroot()
    assert robot.tag == "robot"
    cyl = robot.find("link[@name='s0_l2']/collision/geometry/cylinder")
    assert cyl is not None and float(cyl.get("radius")) == pytest.approx(1e-4)


def test_options(result_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "f.urdf"
    args = ["--format", "urdf", "--at", "initial", "-o", str(out), "--fixed-chord"]
    args += ["--uncoupled", "--visual-radius", "50 um", "--quiet"]
    assert main(["export", str(result_dir), *args]) == 0
    robot = ET.parse(out).getroot()
    assert robot.find("joint[@name='s0_d3']").get("type") == "fixed"
    assert robot.find("joint[@name='s0_theta3']/mimic") is None
    ball = robot.find("link[@name='s0_l2']/visual/geometry/sphere")
    assert float(ball.get("radius")) == pytest.approx(5e-5)


def test_default_output_name(
    result_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["export", str(result_dir), "--format", "mjcf", "--quiet"]) == 0
    assert (tmp_path / "case1.xml").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--format", "mjcf", "--at", "1000 s"], "--at: '1000 s' is outside the run"),
        (["--format", "mjcf", "--at", "-2"], "--at: '-2' is outside the run"),
        (["--format", "mjcf", "--at", "3 mm"], "--at: '3 mm' is not a time"),
        (["--format", "mjcf", "--at", "soon"], "--at: cannot read 'soon'"),
        ([], "--format: missing"),
        (["-o", "x.stl"], "--format: missing"),
        (["--format", "urdf", "--radius", "-1 mm"], "--radius: must be >= 0"),
        (["--format", "urdf", "--radius", "1 s"], "--radius: '1 s' is not a length"),
        (["--format", "urdf", "--visual-radius", "0"], "--visual-radius: must be > 0"),
    ],
)
def test_bad_flags_exit_2(
    result_dir: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    args: list[str],
    message: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["export", str(result_dir), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_unknown_format_is_an_argparse_error(result_dir: Path) -> None:
    with pytest.raises(SystemExit) as info:
        main(["export", str(result_dir), "--format", "stl"])
    assert info.value.code == 2


def test_neither_scenario_nor_result(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("hello = [")
    p = subprocess.run(
        [sys.executable, "-m", "tendrilsim", "export", str(tmp_path / "notes.txt"),
         "--format", "urdf", "-o", str(tmp_path / "x.urdf")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 2
    assert "is neither a scenario file (TOML) nor a result folder" in p.stderr
    assert "Traceback" not in p.stderr
    assert not (tmp_path / "x.urdf").exists()
    assert main(["export", str(tmp_path / "nothing"), "--format", "urdf"]) == 2
