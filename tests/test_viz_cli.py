"""``tendrilsim render`` and ``tendrilsim view``: outputs, bad input (exit 2), a fast --help."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tendrilsim._io import MANIFEST
from tendrilsim.cli import main

pytest.importorskip("matplotlib")

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def result2(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cli") / "case2"
    assert main(["run", str(EXAMPLES / "paper_case2.toml"), "-o", str(out), "--quiet"]) == 0
    return out


@pytest.fixture
def newer(result2: Path, tmp_path: Path) -> Path:
    """A copy of a result that claims a newer format version."""
    d = tmp_path / "newer"
    d.mkdir()
    (d / "summary.json").write_text((result2 / "summary.json").read_text())
    with np.load(result2 / "result.npz") as data:
        arrays = dict(data)
    arrays["format_version"] = np.int64(99)
    np.savez_compressed(d / "result.npz", **arrays)
    return d


def test_render_figures(result2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "figs"
    code = main(["render", str(result2), "-o", str(out), "--which", "touch", "--dpi", "40"])
    assert code == 0
    assert [p.name for p in out.iterdir() if p.name != MANIFEST] == ["touch.png"]
    assert "wrote" in capsys.readouterr().out


def test_render_default_folder_svg(result2: Path):
    assert (
        main(["render", str(result2), "--format", "svg", "--which", "trajectory", "--quiet"]) == 0
    )
    assert (result2 / "figures" / "trajectory.svg").read_text().lstrip().startswith("<?xml")


def test_render_animation(result2: Path, tmp_path: Path):
    out = tmp_path / "a.gif"
    args = ["render", str(result2), "--animate", str(out), "--fps", "4", "--duration", "1"]
    assert main([*args, "--size", "160x120", "--quiet"]) == 0
    assert out.read_bytes()[:3] == b"GIF"
    assert not (tmp_path / "figures").exists()


def test_run_render(tmp_path: Path):
    out = tmp_path / "r"
    assert (
        main(["run", str(EXAMPLES / "paper_case2.toml"), "-o", str(out), "--render", "--quiet"])
        == 0
    )
    names = sorted(p.name for p in (out / "figures").iterdir() if p.name != MANIFEST)
    assert names == ["circumnutation.png", "joint_angles.png", "touch.png", "trajectory.png"]


def test_view(result2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "v.html"
    assert main(["view", str(result2), "-o", str(out), "--frames", "10"]) == 0
    assert "self-contained" in capsys.readouterr().out
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")


@pytest.mark.parametrize("command", [["render"], ["view"], ["render", "--animate", "x.mp4"]])
def test_not_a_result_exit_2(
    command: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    (tmp_path / "junk.txt").write_text("hello")
    code = main([command[0], str(tmp_path), *command[1:]])
    assert code == 2
    err = capsys.readouterr().err
    assert "not a tendrilsim result folder" in err and "Traceback" not in err


@pytest.mark.parametrize("command", ["render", "view"])
def test_newer_format_exit_2(command: str, newer: Path, capsys: pytest.CaptureFixture[str]):
    assert main([command, str(newer)]) == 2
    err = capsys.readouterr().err
    assert "format version 99 is newer" in err and "upgrade tendrilsim" in err


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--animate", "a.avi"], "must end in .mp4 or .gif"),
        (["--animate", "a.mp4", "--fps", "0"], "--fps"),
        (["--animate", "a.mp4", "--size", "big"], "--size"),
        (["--which", "coiling"], "does not apply to this run"),
        (["--dpi", "0"], "--dpi"),
    ],
)
def test_render_bad_flags_exit_2(
    result2: Path, extra: list[str], match: str, capsys: pytest.CaptureFixture[str]
):
    assert main(["render", str(result2), *extra]) == 2
    assert match in capsys.readouterr().err


def test_view_bad_output_exit_2(result2: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    assert main(["view", str(result2), "-o", str(tmp_path / "v.png")]) == 2
    assert ".html" in capsys.readouterr().err


def test_help_imports_no_plotting_library():
    code = (
        "import sys\n"
        "from tendrilsim.cli import build_parser\n"
        "build_parser().format_help()\n"
        "heavy = [m for m in ('matplotlib', 'plotly', 'imageio_ffmpeg') "
        "if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
