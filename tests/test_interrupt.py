"""Ctrl-C (SIGINT) in the middle of long commands: exit 130, one line, no traceback, no output.

The processes are real (``python -m tendrilsim``); the signal is sent once the work is under way
(a robot run, about half a minute long with its 10 ms control period; a sweep, once its first
chunk is stored). Reference: the standard's "every long loop is bounded and answers Ctrl-C",
and the CLI's documented exit status 130 (``tendrilsim.cli``).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}


def _interrupt(cmd: list[str], ready: float | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Start ``cmd``, send SIGINT when ``ready`` (seconds, or a folder that has a chunk), wait."""
    p = subprocess.Popen(
        [sys.executable, "-m", "tendrilsim", *cmd],
        cwd=cwd,
        env=ENV,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    t0 = time.monotonic()
    try:
        if isinstance(ready, Path):
            while not list(ready.glob("part-*.parquet")):
                assert p.poll() is None, p.communicate()
                assert time.monotonic() - t0 < 120, "no chunk within 120 s"
                time.sleep(0.05)
        else:
            time.sleep(ready)
        assert p.poll() is None, "the command ended before it could be interrupted"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    answered = time.monotonic() - sent
    assert answered < 10.0, f"Ctrl-C answered after {answered:.1f} s"
    return subprocess.CompletedProcess(p.args, p.returncode, out, err)


def test_ctrl_c_during_a_run_exits_130_and_writes_nothing(tmp_path: Path) -> None:
    scenario = tmp_path / "pole.toml"
    text = (ROOT / "examples" / "robot_pole.toml").read_text(encoding="utf-8")
    scenario.write_text(text.replace('control_period = "100 ms"', 'control_period = "10 ms"'))
    out = tmp_path / "out"
    # 8 s: past the imports and the kernels' compilation even on a loaded machine (the run lasts
    # about 30 s quiet, longer loaded), so that the signal lands in the co-simulation itself
    done = _interrupt(["run", str(scenario), "-o", str(out)], 8.0, tmp_path)
    assert done.returncode == 130, done.stderr
    assert "interrupted; no output written" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists() or not any(out.iterdir())  # nothing, not even a staging folder


def test_ctrl_c_during_a_sweep_keeps_the_chunks_and_resumes(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    pd = pytest.importorskip("pandas")
    sweep = tmp_path / "s.toml"
    sweep.write_text(
        f'scenario = "{(ROOT / "examples" / "paper_case1_ideal.toml").as_posix()}"\n'
        '[[axis]]\nfield = "support.0.radius"\nlinspace = ["0.5 mm", "3 mm", 60]\n'
        '[[axis]]\nfield = "support.0.center.0"\nlinspace = ["6 mm", "14 mm", 60]\n',
        encoding="utf-8",
    )
    out = tmp_path / "out"
    cmd = ["sweep", str(sweep), "-o", str(out), "--workers", "1", "--batch", "40"]
    done = _interrupt(cmd, out, tmp_path)
    assert done.returncode == 130, done.stderr
    assert "Traceback" not in done.stderr
    assert "interrupted" in done.stderr
    kept = len(list(out.glob("part-*.parquet")))
    assert 0 < kept < 90  # 3600 scenarios in tasks of 40: stopped before the end
    again = subprocess.run(
        [sys.executable, "-m", "tendrilsim", "sweep", *cmd[1:]],
        cwd=tmp_path,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert again.returncode == 0, again.stderr
    df = pd.read_parquet(out)
    assert sorted(df["scenario"]) == list(range(3600))  # all of them, each once


KERNEL_CTRL_C = """
import os, signal, threading
import numpy as np
from numba import njit
from tendrilsim._jit import ctrl_c_as_interrupt, interrupted

@njit(cache=False)
def long(n):  # returns new arrays: numba boxes them (and fetches their dtype) on return
    s = 0.0
    for i in range(n):
        s += np.sin(i * 1e-3)
    return np.full(3, s), np.zeros(2)

long(1)  # compiled before the clock starts
def ctrl_c():
    os.kill(os.getpid(), signal.SIGINT)
for guarded in (False, True):
    threading.Timer(0.2, ctrl_c).start()
    try:
        if guarded:
            with ctrl_c_as_interrupt():
                long(10**8)
        else:
            long(10**8)
        print("finished")
    except BaseException as exc:
        print(guarded, type(exc).__name__, interrupted(exc))
"""


def test_a_ctrl_c_inside_a_compiled_kernel_is_an_interrupt(tmp_path: Path) -> None:
    # the failure seen in CI on 2026-12-22: the SIGINT landed inside the statics' compiled
    # Newton iterations, and the run exited 1 with numba's SystemError ("returned a result with
    # an exception set", caused by the KeyboardInterrupt) instead of 130
    done = subprocess.run(
        [sys.executable, "-c", KERNEL_CTRL_C], cwd=tmp_path, env=ENV, capture_output=True,
        text=True, timeout=120, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    raw, guarded = done.stdout.split("\n")[:2]
    # whatever numba raises (SystemError in 0.68, perhaps the KeyboardInterrupt itself later),
    # a Ctrl-C lies behind it, and the guard makes it a KeyboardInterrupt
    assert raw.split()[0] == "False" and raw.endswith("True"), done.stdout
    assert guarded == "True KeyboardInterrupt True", done.stdout


def test_the_cli_exits_130_where_a_ctrl_c_comes_back_as_numbas_system_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import tendrilsim._cli.run as run_cmd
    from tendrilsim.cli import main

    def interrupted_in_a_kernel(args: object) -> int:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("returned a result with an exception set") from exc

    monkeypatch.setattr(run_cmd, "run", interrupted_in_a_kernel)
    assert main(["run", "x.toml"]) == 130
    assert "interrupted; no output written" in capsys.readouterr().err

    def broken(args: object) -> int:
        raise SystemError("a real one")

    monkeypatch.setattr(run_cmd, "run", broken)
    with pytest.raises(SystemError, match="a real one"):
        main(["run", "x.toml"])
