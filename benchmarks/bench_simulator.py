"""Benchmark of the simulator on the paper's case 1 (issue: simulator performance).

Targets: case 1 with ``exact`` <= 20 ms per run after warm-up; with ``stepping`` at 0.1 deg
<= 1 s; cost per section within 2x from n = 100 to n = 10,000 sections; ``load_scenario`` of
case 1 <= 0.3x ``simulate`` of case 1 (both timed in turn, medians; after a first load, as every
load after the first in a process: pint, if a unit needs it, is loaded once).

The rows of the targets run case 1 as the paper idealises it (``examples/paper_case1_ideal.toml``,
radius 0: the numbers of benchmarks/README.md); then case 1 with its body
(``examples/paper_case1.toml``, radius 0.75 mm, the self-contact check of every bend) is timed
against it at n = 100 and 3,200, the two interleaved, per run and per coiling section.

Run: ``python benchmarks/bench_simulator.py [--quick] [--json FILE]``. Prints medians over
repeated runs (the machine has 2 noisy cores) and the ratios; always exits 0 (a report, not a test).
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

import tendrilsim
from tendrilsim.scenario import scenario_from_dict

CASE1 = Path(__file__).resolve().parents[1] / "examples" / "paper_case1_ideal.toml"
CASE1_BODY = CASE1.with_name("paper_case1.toml")
#: benchmarks/README.md's recorded medians per run (s), one loaded run (2026-12-25, 05:58 UTC):
#: case 1 at radius 0 ("today's case 1", the target) and with its body before the culled checks
RECORDED = {100: {"ideal": 7.2e-3, "body": 18.7e-3}, 3200: {"ideal": 32.6e-3, "body": 0.759}}


def scenario(method: str, n: int, step: str = "0.1 deg", file: Path = CASE1) -> Any:
    d = copy.deepcopy(tomllib.loads(file.read_text()))
    d["tendril"]["sections"] = n
    d["coiling"]["method"] = method
    d["coiling"]["angle_step"] = step
    return scenario_from_dict(d)


def median_time(sc: Any, repeat: int) -> tuple[float, float, float]:
    tendrilsim.simulate(sc)  # warm-up: compile and cache
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        tendrilsim.simulate(sc)
        times.append(time.perf_counter() - t)
    times.sort()
    return statistics.median(times), times[0], times[-1]


def load_vs_simulate(rounds: int) -> tuple[float, float]:
    """Medians (s) of ``load_scenario(case 1)`` and ``simulate`` of it, timed in turn."""
    sc = tendrilsim.load_scenario(CASE1)
    tendrilsim.simulate(sc)
    loads, sims = [], []
    for _ in range(rounds):
        t = time.perf_counter()
        tendrilsim.load_scenario(CASE1)
        loads.append(time.perf_counter() - t)
        t = time.perf_counter()
        tendrilsim.simulate(sc)
        sims.append(time.perf_counter() - t)
    return statistics.median(loads), statistics.median(sims)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--json", help="write the numbers to this file")
    args = ap.parse_args()
    rep = 5 if args.quick else 21
    out: dict[str, Any] = {}
    print("tendrilsim simulator benchmark: paper case 1 (50 mm, 1 mm radius support)")
    head = ("method", "n", "median", "min", "max", "per section")
    print("{:>9} {:>7} {:>10} {:>10} {:>10} {:>12}  outcome".format(*head))
    rows = []
    for method, n, r in [
        ("exact", 100, rep),
        ("stepping", 100, max(3, rep // 3)),
        ("exact", 1000, max(3, rep // 3)),
        ("exact", 10000, 3),
        ("stepping", 1000, 3),
        ("stepping", 10000, 3),
    ]:
        sc = scenario(method, n)
        med, lo, hi = median_time(sc, r)
        outcome = tendrilsim.simulate(sc).outcome
        rows.append(
            {
                "method": method,
                "n": n,
                "median_s": med,
                "min_s": lo,
                "max_s": hi,
                "outcome": outcome,
            }
        )
        print(
            f"{method:>9} {n:>7} {med * 1e3:8.2f} ms {lo * 1e3:7.2f} ms {hi * 1e3:7.2f} ms "
            f"{med / n * 1e6:9.2f} us  {outcome}"
        )
    out["runs"] = rows
    by = {(r["method"], r["n"]): r["median_s"] for r in rows}
    exact100, step100 = by[("exact", 100)], by[("stepping", 100)]
    ratio = (by[("exact", 10000)] / 10000) / (exact100 / 100)
    print()
    ok1 = "PASS" if exact100 <= 0.020 else "FAIL"
    ok2 = "PASS" if step100 <= 1.0 else "FAIL"
    print(f"case 1 exact:           {exact100 * 1e3:.2f} ms (target <= 20 ms): {ok1}")
    print(f"case 1 stepping 0.1deg: {step100 * 1e3:.2f} ms (target <= 1 s): {ok2}")
    print(
        f"exact cost per section, n=10,000 / n=100: {ratio:.2f} (target <= 2): "
        f"{'PASS' if ratio <= 2.0 else 'FAIL'}"
    )
    load, sim = load_vs_simulate(21 if args.quick else 101)
    print(
        f"load_scenario(case 1) {load * 1e3:.2f} ms / simulate(case 1) {sim * 1e3:.2f} ms ="
        f" {load / sim:.3f} (target <= 0.3): {'PASS' if load / sim <= 0.3 else 'FAIL'}"
    )
    out["targets"] = {
        "exact_ms": exact100 * 1e3,
        "stepping_ms": step100 * 1e3,
        "per_section_ratio": ratio,
        "load_scenario_ms": load * 1e3,
        "simulate_case1_ms": sim * 1e3,
        "load_over_simulate": load / sim,
    }
    print()
    print("case 1 with its body (radius 0.75 mm) against radius 0, interleaved; medians")
    body_rows = []
    for n, r in ((100, rep), (3200, max(3, rep // 5))):
        pair = {"ideal": scenario("exact", n), "body": scenario("exact", n, file=CASE1_BODY)}
        res = {k: tendrilsim.simulate(v) for k, v in pair.items()}  # warm-up
        coiled = {k: int((~np.isnan(v.bend_end)).sum()) for k, v in res.items()}
        times: dict[str, list[float]] = {k: [] for k in pair}
        for _ in range(r):
            for k, sc in pair.items():
                t = time.perf_counter()
                tendrilsim.simulate(sc)
                times[k].append(time.perf_counter() - t)
        med = {k: statistics.median(v) for k, v in times.items()}
        for k in pair:
            print(
                f"  n = {n:>5} {k:>5}: {med[k] * 1e3:9.2f} ms per run, "
                f"{med[k] / max(coiled[k], 1) * 1e6:8.2f} us per coiled section "
                f"({coiled[k]} sections), {res[k].outcome}"
            )
        print(f"  n = {n:>5} body / ideal: {med['body'] / med['ideal']:.2f}x per run")
        rec = RECORDED[n]
        print(
            f"  n = {n:>5} recorded: ideal {rec['ideal'] * 1e3:.2f} ms, body "
            f"{rec['body'] * 1e3:.2f} ms ({rec['body'] / rec['ideal']:.2f}x); body now / "
            f"recorded ideal {med['body'] / rec['ideal']:.2f}x, / recorded body "
            f"{med['body'] / rec['body']:.2f}x (the machine's load differs: the ratio of the same"
            " run decides)"
        )
        print(
            f"  n = {n:>5} target (no slower than today's case 1, per run): body / ideal "
            f"{med['body'] / med['ideal']:.2f}x <= 1: "
            f"{'PASS' if med['body'] <= med['ideal'] else 'FAIL'}"
        )
        body_rows.append({"n": n, "median_s": med, "coiled_sections": coiled})
    out["body"] = body_rows
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
