"""Benchmark of the simulator at large n: the paper's case 1 with 10^3 ... 10^6 sections, exact.

This is a report, not a test: it prints medians and PASS/FAIL against the targets of the
tracker, and always exits 0.

Targets:

1. n = 100,000 sections, ``exact``: ``tendrilsim.simulate`` <= 0.25 s (median, after warm-up);
2. time per section flat from n = 10^3 to 10^6 (max / min of the medians <= 2);
3. n = 10^6 runs, in O(n) memory: the peak resident memory of a process that runs one
   simulation grows by a constant number of bytes per section (the growth from 10^5 to 10^6,
   per added section, within 2x of the growth from 10^4 to 10^5).

The scenario is ``examples/paper_case1.toml`` with more sections of the same total length (the
same tendril, finer), as in ``bench_simulator.py``. Each n runs in its own process (memory is
that process's peak, ``ru_maxrss``), warm-up first, then ``repeat`` timed runs.

Run:  .venv/bin/python benchmarks/bench_large_n.py [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
SIZES = (1_000, 10_000, 100_000, 1_000_000)
TARGET_S = 0.25


def one(n: int, repeat: int) -> dict[str, Any]:
    """Time ``repeat`` simulations of case 1 with ``n`` sections (in this process)."""
    import resource
    import statistics
    import time

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_simulator import scenario

    import tendrilsim

    tendrilsim.simulate(scenario("exact", 100))  # load numba's cache
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    sc = scenario("exact", n)
    times = []
    cpu = []
    for _ in range(repeat):
        t = time.perf_counter()
        c = time.process_time()
        tendrilsim.simulate(sc)  # the result is dropped: one run's memory at a time
        cpu.append(time.process_time() - c)
        times.append(time.perf_counter() - t)
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    last = tendrilsim.simulate(sc)
    return {
        "n": n,
        "median_s": statistics.median(times),
        "min_s": min(times),
        "max_s": max(times),
        "cpu_median_s": statistics.median(cpu),
        "runs": repeat,
        "outcome": last.outcome,
        "events": len(last.events),
        "samples": int(last.time.shape[0]),
        "peak_rss_kib": rss1,
        "rss_before_kib": rss0,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer runs")
    ap.add_argument("--json", metavar="FILE", help="write the numbers to FILE as JSON")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--repeat", type=int, default=5, help=argparse.SUPPRESS)
    opts = ap.parse_args(argv)
    if opts.one:
        print(json.dumps(one(opts.one, opts.repeat)))
        return 0

    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src") + (
        os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else ""
    )
    rows = []
    for n in SIZES:
        repeat = (3 if opts.quick else 7) if n < 1_000_000 else (1 if opts.quick else 3)
        cmd = [sys.executable, __file__, "--one", str(n), "--repeat", str(repeat)]
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
        rows.append(json.loads(res.stdout.strip().splitlines()[-1]))

    print("simulate(case 1, exact) with n sections of the same 50 mm tendril, one process per n:")
    print(
        f"{'n':>10} {'median':>9} {'min':>9} {'max':>9} {'cpu':>9} {'us/section':>11}"
        f" {'samples':>8} {'events':>8} {'peak RSS':>10}  outcome"
    )
    for r in rows:
        print(
            f"{r['n']:>10,} {r['median_s']:>8.3f}s {r['min_s']:>8.3f}s {r['max_s']:>8.3f}s"
            f" {r['cpu_median_s']:>8.3f}s"
            f" {r['median_s'] / r['n'] * 1e6:>11.2f} {r['samples']:>8} {r['events']:>8}"
            f" {r['peak_rss_kib'] / 1024:>8.0f} MiB  {r['outcome']}"
        )
    by = {r["n"]: r for r in rows}
    t5 = by[100_000]["median_s"]
    per = [r["median_s"] / r["n"] for r in rows]
    flat = max(per) / min(per)
    grow_hi = (by[1_000_000]["peak_rss_kib"] - by[100_000]["peak_rss_kib"]) * 1024 / 900_000
    grow_lo = (by[100_000]["peak_rss_kib"] - by[10_000]["peak_rss_kib"]) * 1024 / 90_000
    linear = grow_lo > 0 and grow_hi <= 2.0 * grow_lo
    verdicts = [
        (f"n = 100,000 exact <= {TARGET_S:g} s", f"{t5:.3f} s", t5 <= TARGET_S),
        ("time per section flat, 10^3 .. 10^6 (max/min <= 2)", f"{flat:.2f}", flat <= 2.0),
        (
            "10^6 runs in O(n) memory",
            f"{grow_lo:.0f} B/section (10^4 -> 10^5), {grow_hi:.0f} B/section (10^5 -> 10^6)",
            linear and by[1_000_000]["outcome"] is not None,
        ),
    ]
    print(
        "(median, min, max: wall time of simulate; cpu: its median process time, which a busy"
        " machine inflates less; the verdicts use the wall medians)"
    )
    print()
    for target, measured, ok in verdicts:
        print(f"  {target:<52} {measured:<48} {'PASS' if ok else 'FAIL'}")
    if opts.json:
        Path(opts.json).parent.mkdir(parents=True, exist_ok=True)
        Path(opts.json).write_text(
            json.dumps(
                {
                    "runs": rows,
                    "verdicts": [{"target": t, "measured": m, "pass": ok} for t, m, ok in verdicts],
                },
                indent=2,
            ),
            encoding="utf-8",
        )
        print(f"wrote {opts.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
