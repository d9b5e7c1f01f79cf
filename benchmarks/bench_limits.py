"""Benchmark: bounded work. Ctrl-C latency of long runs; a 10^6-section result viewed and rendered.

A report, not a test: it prints, for each step, the wall time and the peak memory (RSS of the
child process) against the targets of issue 14 (Ctrl-C answered within 1 s; view and render of
a 10^6-section result each under 60 s and 2 GB), and always exits 0. Every step runs the
``tendrilsim`` command line in a child process (``python -m tendrilsim``), with this checkout's
``src`` first on the path.

Run:  MPLBACKEND=Agg .venv/bin/python benchmarks/bench_limits.py
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE1 = (ROOT / "examples" / "paper_case1.toml").read_text()
ENV = dict(os.environ, PYTHONPATH=str(ROOT / "src"), MPLBACKEND="Agg")


def _cli(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "tendrilsim", *args], env=ENV, stderr=subprocess.PIPE, text=True
    )


def _timed(label: str, target_s: float, target_gb: float | None, *args: str) -> None:
    t = time.perf_counter()
    p = _cli(*args)
    _, status, usage = os.wait4(p.pid, 0)
    dt = time.perf_counter() - t
    rc = os.waitstatus_to_exitcode(status)
    p.returncode = rc
    gb = usage.ru_maxrss / 1e6  # KB -> GB, this child's peak
    ok = rc == 0 and dt <= target_s and (target_gb is None or gb <= target_gb)
    mem = f", peak {gb:.2f} GB (target {target_gb:g})" if target_gb else ""
    print(f"{label:<34} {dt:7.1f} s (target {target_s:g}){mem}  {'PASS' if ok else 'FAIL'}")


def _interrupt(label: str, scenario: Path, out: Path, after: float = 6.0) -> None:
    p = _cli("run", str(scenario), "-o", str(out), "--quiet")
    time.sleep(after)
    t = time.perf_counter()
    p.send_signal(signal.SIGINT)
    assert p.stderr is not None
    line = p.stderr.readline()  # "interrupted; no output written": the answer to Ctrl-C
    answered = time.perf_counter() - t
    rc = p.wait()
    exited = time.perf_counter() - t
    ok = rc == 130 and answered <= 1.0 and "interrupted" in line and not out.exists()
    print(f"{label:<34} {answered:7.2f} s to answer, {exited:.2f} s to exit {rc} (target 1 s, "
          f"nothing written)  {'PASS' if ok else 'FAIL'}")  # fmt: skip


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        far = d / "far.toml"  # a 10,000-period search that never finds the support
        far.write_text(
            CASE1.replace("max_periods = 3", "max_periods = 10000").replace(
                'center = ["10 mm", "10 mm", "0 mm"]', 'center = ["100 mm", "100 mm", "0 mm"]'
            )
        )
        big = d / "big.toml"
        big.write_text(CASE1.replace("sections = 100", "sections = 1000000"))
        _interrupt("Ctrl-C in a 10,000-period search", far, d / "o1")
        _interrupt("Ctrl-C in a 10^6-section run", big, d / "o2")
        _timed("run 10^6 sections", 120.0, None, "run", str(big), "-o", str(d / "big"), "--quiet")
        _timed("view 10^6 sections", 60.0, 2.0, "view", str(d / "big"), "-o", str(d / "v.html"))
        _timed("render 10^6 sections", 60.0, 2.0, "render", str(d / "big"), "-o", str(d / "f"))


if __name__ == "__main__":
    main()
