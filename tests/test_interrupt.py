"""Ctrl-C (SIGINT) in the middle of long commands: exit 130, one line, no traceback, no output.

The processes are real (``python -m tendrilsim``); the signal is sent once the work is under way,
judged by what the process has done rather than by the clock, so that a busy machine changes
nothing but the waiting: a robot run, once it has used 4 s of CPU (past its imports, in its
co-simulation or, with an empty numba cache, in the kernels' compilation); a sweep, once its
first chunk is stored; a compiled kernel, while it runs (it spins until the test lets it return).
References: the standard's "every long loop is bounded and answers Ctrl-C" within 2 s, and the
CLI's documented exit status 130 (``tendrilsim.cli``).
"""

from __future__ import annotations

import mmap
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}
#: how soon a run must answer a Ctrl-C, s (the project's standard)
ANSWER = 2.0


def _default_sigint() -> None:
    """In the child, before it runs: SIGINT at its default, as a terminal's foreground process
    has it. A process started with SIGINT ignored (a background job of a non-interactive shell,
    ``nohup``) inherits the ignore, and Python then rightly keeps ignoring Ctrl-C; the tests must
    not depend on how the suite itself was started."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cpu_seconds(pid: int) -> float | None:
    """CPU time (user + system) a live process has used, s; None where /proc cannot tell."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _interrupt(
    cmd: list[str],
    ready: float | Path,
    cwd: Path,
    within: float = ANSWER,
    env: dict[str, str] | None = None,
    ends_within: float | None = None,
) -> subprocess.CompletedProcess[str]:
    """Start ``cmd``, send SIGINT when ``ready`` (CPU seconds used, or a folder that has a
    chunk), wait. Its answer (the line that says "interrupted") must come ``within`` seconds;
    the process must end then too, or ``ends_within`` seconds (a sweep closes its cluster after
    answering)."""
    p = subprocess.Popen(
        [sys.executable, "-m", "tendrilsim", *cmd],
        cwd=cwd,
        env=ENV if env is None else env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
    )
    lines: list[tuple[float, str]] = []

    def read_stderr() -> None:
        assert p.stderr is not None
        for line in p.stderr:
            lines.append((time.monotonic(), line))

    reader = threading.Thread(target=read_stderr, daemon=True)
    reader.start()
    t0 = time.monotonic()
    try:
        if isinstance(ready, Path):
            while not list(ready.glob("part-*.parquet")):
                assert p.poll() is None, "".join(t for _, t in lines)
                assert time.monotonic() - t0 < 600, "no chunk within 600 s"
                time.sleep(0.05)
        else:
            while True:
                used = _cpu_seconds(p.pid)
                if used is None:  # no /proc: wall-clock time instead
                    time.sleep(2.0 * ready)
                    break
                if used >= ready:
                    break
                assert p.poll() is None, "".join(t for _, t in lines)
                assert time.monotonic() - t0 < 600, f"{used:.1f} s of CPU within 600 s"
                time.sleep(0.05)
        assert p.poll() is None, "the command ended before it could be interrupted"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        assert p.stdout is not None
        out = p.stdout.read()
        p.wait(timeout=120)
        ended = time.monotonic() - sent
        reader.join(timeout=10)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    err = "".join(t for _, t in lines)
    told = [t for t, line in lines if "interrupted" in line]
    answered = (told[0] if told else sent + ended) - sent
    assert answered < within, f"Ctrl-C answered after {answered:.1f} s"
    assert ended < (within if ends_within is None else ends_within), f"ended after {ended:.1f} s"
    return subprocess.CompletedProcess(p.args, p.returncode, out, err)


@pytest.mark.parametrize("kernels", ["cached", "compiling"])
def test_ctrl_c_during_a_run_exits_130_and_writes_nothing(kernels: str, tmp_path: Path) -> None:
    scenario = tmp_path / "pole.toml"
    text = (ROOT / "examples" / "robot_pole.toml").read_text(encoding="utf-8")
    scenario.write_text(text.replace('control_period = "100 ms"', 'control_period = "10 ms"'))
    out = tmp_path / "out"
    env = dict(ENV)
    if kernels == "compiling":  # an empty cache: numba compiles every kernel the run calls
        env["NUMBA_CACHE_DIR"] = str(tmp_path / "numba-cache")
    # 4 s of CPU: past the imports and the kernels' loading (the pole example with its 100 ms
    # period takes 4 s of CPU in all, this one with 10 ms several times that), so that the signal
    # lands in the co-simulation itself, however busy the machine is; with an empty cache, in
    # the kernels' compilation (about 50 s of CPU for the pole example, against 4 s cached)
    done = _interrupt(["run", str(scenario), "-o", str(out)], 4.0, tmp_path, env=env)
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
    done = _interrupt(cmd, out, tmp_path, ends_within=60.0)  # answered, then the cluster closes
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
import mmap, sys
import numpy as np
from numba import njit
from tendrilsim._jit import ctrl_c_as_interrupt, interrupted

with open(sys.argv[1], "r+b") as f:
    shared = mmap.mmap(f.fileno(), 8)
flag = np.frombuffer(shared, dtype=np.int64)  # the test sets it to 1 to let the kernel return

@njit(cache=False)
def spin(flag, out):  # returns new arrays: numba boxes them (and fetches their dtype) on return
    s = 0.0
    n = 0
    while flag[0] == 0 and n < 4_000_000_000:  # out may alias flag: its load is not hoisted
        s += np.sin(n * 1e-3)
        out[n & 1] = s
        n += 1
    return np.full(3, s), np.zeros(2)

out = np.zeros(2)
spin(np.ones(1, dtype=np.int64), out)  # compiled before the test starts
for guarded in (False, True):
    flag[0] = 0
    print("spinning", flush=True)
    try:
        if guarded:
            with ctrl_c_as_interrupt():
                spin(flag, out)
        else:
            spin(flag, out)
        print("finished", flush=True)
    except BaseException as exc:
        print(guarded, type(exc).__name__, interrupted(exc), flush=True)
"""


def test_a_ctrl_c_inside_a_compiled_kernel_is_an_interrupt(tmp_path: Path) -> None:
    # the failure seen in CI on 2026-12-22: the SIGINT landed inside the statics' compiled
    # Newton iterations, and the run exited 1 with numba's SystemError ("returned a result with
    # an exception set", caused by the KeyboardInterrupt) instead of 130. The signal comes from
    # outside (as a terminal's does) while the kernel spins, and the kernel returns only after
    # it: no race with the clock, whatever the load
    flag_file = tmp_path / "flag"
    flag_file.write_bytes(bytes(8))
    p = subprocess.Popen(
        [sys.executable, "-c", KERNEL_CTRL_C, str(flag_file)], cwd=tmp_path, env=ENV,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint,
    )  # fmt: skip
    lines = []
    try:
        with flag_file.open("r+b") as f:
            shared = mmap.mmap(f.fileno(), 8)
            assert p.stdout is not None
            for _ in range(2):
                assert p.stdout.readline().strip() == "spinning", p.stderr
                time.sleep(0.2)  # the kernel is under way (or the signal lands just before it)
                p.send_signal(signal.SIGINT)
                time.sleep(0.2)
                shared[:8] = (1).to_bytes(8, sys.byteorder)  # let it return
                lines.append(p.stdout.readline().strip())
            shared.close()
        p.wait(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
        p.communicate()
    raw, guarded = lines
    # whatever numba raises (SystemError in 0.68, perhaps the KeyboardInterrupt itself later),
    # a Ctrl-C lies behind it, and the guard makes it a KeyboardInterrupt
    assert raw.split()[0] == "False" and raw.endswith("True"), lines
    assert guarded == "True KeyboardInterrupt True", lines


def test_ctrl_c_while_the_command_starts_has_no_traceback(tmp_path: Path) -> None:
    # at once: the signal lands in the imports (of the parser, of the command's module) or in
    # the scenario's reading; each is answered with the one line, exit 130
    scenario = tmp_path / "pole.toml"
    scenario.write_text((ROOT / "examples" / "robot_pole.toml").read_text(encoding="utf-8"))
    done = _interrupt(["run", str(scenario), "-o", str(tmp_path / "out")], 0.3, tmp_path)
    assert done.returncode == 130, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stderr.strip().endswith("interrupted; no output written"), done.stderr
    assert not (tmp_path / "out").exists()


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
