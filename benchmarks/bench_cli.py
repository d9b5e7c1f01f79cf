"""Benchmark of what a user of the command line waits for: whole processes, start to exit.

This is a report, not a test: it prints medians and PASS/FAIL against the targets of the
tracker, and always exits 0.

Targets (each a ratio to a baseline process timed in the same run, interleaved):

1. ``tendrilsim run examples/paper_case1.toml -o DIR`` <= 2x ``python -c "import numpy, numba"``;
2. ``tendrilsim --help`` <= 1.5x ``python -c pass`` + 30 ms.

``run`` is timed as a user types it: its default ``--jit auto`` runs a case this small with its
kernels interpreted (numba is not imported; the results are the same bit for bit,
tests/test_jit.py). Two reference rows, not targets: the same run with compiled kernels
(``--jit on``), and the floor that numba sets: a process that imports numpy and
numba and calls one cached ``@njit`` kernel (numba then builds its compiler context, which
imports scipy.linalg). Each round runs every command once, in turn, so that a burst of load on
this noisy 2-core machine hits all of them alike; the statistics are over rounds. Numba's cache
is warmed first (one run), as it is on any machine after the first run, and so is Python's
bytecode of tendrilsim (this workplace sets ``PYTHONDONTWRITEBYTECODE``; the script unsets it
for its processes, as a normal install has compiled bytecode). ``run`` writes into a fresh
temporary folder each time.

Run:  .venv/bin/python benchmarks/bench_cli.py [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1.toml"
#: not a target: what any use of a numba kernel costs a new process (numba's compiler context,
#: which imports scipy.linalg, and one kernel loaded from the cache)
FLOOR = "floor: import numpy, numba + 1 cached kernel"
#: not a target: the same run with its kernels compiled (``--jit on``; the default ``auto``
#: interprets a run this small, which skips numba's start-up, see tendrilsim._jit)
RUN_COMPILED = "tendrilsim run case1 -o DIR --jit on"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    src = str(ROOT / "src")
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("MPLBACKEND", "Agg")
    # as after any install: Python may cache tendrilsim's bytecode (numpy's and numba's is cached
    # by pip), so that the processes compare like with like
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    for key in [k for k in env if k.startswith("TENDRILSIM_")]:
        del env[key]  # the default --jit auto decides, as for a user
    return env


def _time(cmd: list[str], env: dict[str, str]) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - t


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer rounds")
    ap.add_argument("--json", metavar="FILE", help="write the numbers to FILE as JSON")
    opts = ap.parse_args(argv)
    rounds = 5 if opts.quick else 15
    env = _env()
    py = sys.executable
    # the console script that pip installs next to the interpreter, as a user types it; it imports
    # tendrilsim from PYTHONPATH (this checkout) first. Without it, python -m tendrilsim.
    script = Path(sys.executable).with_name("tendrilsim")
    cli = [str(script)] if script.exists() else [py, "-m", "tendrilsim"]
    tmp = Path(tempfile.mkdtemp(prefix="bench_cli_"))
    try:
        out = tmp / "case1"
        run = [*cli, "run", str(CASE1), "-o", str(out)]
        commands = {
            "python -c pass": [py, "-c", "pass"],
            'python -c "import numpy, numba"': [py, "-c", "import numpy, numba"],
            FLOOR: [
                py,
                "-c",
                "import numpy, numba; from tendrilsim.geometry._kernels import _clamp01;"
                " _clamp01(0.5)",
            ],
            "tendrilsim --help": [*cli, "--help"],
            "tendrilsim run case1 -o DIR": run,
            RUN_COMPILED: [*run, "--jit", "on"],
        }
        _time([*run, "--jit", "on"], env)  # warm numba's cache (and the OS's file cache)
        shutil.rmtree(out, ignore_errors=True)
        _time(run, env)
        samples: dict[str, list[float]] = {k: [] for k in commands}
        for _ in range(rounds):
            for name, cmd in commands.items():
                if out.exists():
                    shutil.rmtree(out)
                samples[name].append(_time(cmd, env))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    med = {k: statistics.median(v) for k, v in samples.items()}
    print(f"Processes, median of {rounds} interleaved rounds (s):")
    width = max(map(len, med))
    for name, m in med.items():
        lo, hi = min(samples[name]), max(samples[name])
        print(f"  {name:<{width}}  {m:7.3f}   (min {lo:.3f}, max {hi:.3f})")
    r_run = med["tendrilsim run case1 -o DIR"] / med['python -c "import numpy, numba"']
    help_budget = 1.5 * med["python -c pass"] + 0.030
    r_help = med["tendrilsim --help"] / help_budget
    verdicts = [
        ("run case 1 <= 2x import numpy, numba", f"{r_run:.2f}x", r_run <= 2.0),
        (
            "--help <= 1.5x python -c pass + 30 ms",
            f"{med['tendrilsim --help'] * 1e3:.0f} ms vs {help_budget * 1e3:.0f} ms"
            f" ({r_help:.2f}x of the budget)",
            r_help <= 1.0,
        ),
    ]
    floor = med[FLOOR] / med['python -c "import numpy, numba"']
    r_compiled = med[RUN_COMPILED] / med['python -c "import numpy, numba"']
    print(
        f"(the floor is {floor:.2f}x import numpy, numba; run case 1 is"
        f" {med['tendrilsim run case1 -o DIR'] / med[FLOOR]:.2f}x the floor; compiled, it is"
        f" {r_compiled:.2f}x import numpy, numba)"
    )
    print()
    for target, measured, ok in verdicts:
        print(f"  {target:<42} {measured:<34} {'PASS' if ok else 'FAIL'}")
    if opts.json:
        report = {
            "rounds": rounds,
            "samples_s": samples,
            "median_s": med,
            "verdicts": [{"target": t, "measured": m, "pass": ok} for t, m, ok in verdicts],
        }
        Path(opts.json).parent.mkdir(parents=True, exist_ok=True)
        Path(opts.json).write_text(json.dumps(report, indent=2), encoding="utf-8")
        print(f"wrote {opts.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
