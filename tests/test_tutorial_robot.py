"""docs/tutorial-robot.md runs as written: its scenario file, every command (each must succeed,
and the lines of the ``text`` block after it must appear in what it prints), every Python block,
in a fresh folder; the files it says it writes exist."""

from __future__ import annotations

import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from tendrilsim.cli import main

DOC = Path(__file__).resolve().parents[1] / "docs" / "tutorial-robot.md"
BLOCK = re.compile(r"```(\w+)\n(.*?)```", re.S)


def _blocks() -> list[tuple[str, str, str]]:
    """(language, body, the paragraph before it) of every fenced block, in order."""
    text = DOC.read_text(encoding="utf-8")
    out = []
    for m in BLOCK.finditer(text):
        before = text[: m.start()].rstrip().rsplit("\n\n", 1)[-1]
        out.append((m.group(1), m.group(2), before))
    return out


def _normal(text: str) -> str:
    return " ".join(text.split())


def test_the_tutorial_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    blocks = _blocks()
    kinds = [k for k, _, _ in blocks]
    assert kinds.count("toml") == 1 and kinds.count("console") >= 4 and "python" in kinds
    printed = python_out = ""
    ran = 0
    for kind, body, before in blocks:
        if kind == "toml":
            name = re.findall(r"`([\w.]+\.toml)`", before)[-1]  # "Save this as `x.toml`:"
            Path(name).write_text(body, encoding="utf-8")
        elif kind == "console":
            printed = ""
            for line in body.splitlines():
                assert line.startswith("$ tendrilsim "), line
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    code = main(shlex.split(line[2:])[1:])
                assert code == 0, (line, out.getvalue())
                printed += out.getvalue()
                ran += 1
        elif kind == "text":
            for want in body.strip().splitlines():
                assert _normal(want) in _normal(printed), (want, printed[-2000:])
        elif kind == "python":
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(body, str(DOC), "exec"), {"__name__": "tutorial"})
            printed = out.getvalue()
            python_out += printed
    assert ran >= 6
    # what the text says the commands write
    for f in ("results/first_robot/result.npz", "results/first_robot/summary.json",
              "results/first_robot/figures/robot_history.png",
              "results/first_robot/figures/robot_pose.png", "results/first_robot/viewer.html",
              "results/first_robot_statics/summary.json", "results/history.png",
              "results/first_robot.xml", "results/first_robot.urdf",
              "results/first_robot.joints.json"):  # fmt: skip
        assert Path(f).is_file(), f
    assert "RobotResult(scenario='my first robot', outcome='grasped'" in python_out
