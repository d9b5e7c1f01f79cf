"""Benchmark of the modular robot's co-simulation (docs/robot.md).

Measures, on this machine and in the same run:

- one control period of one spring with :class:`tendrilsim.mechanics.sma.SMAStepper` (50 ms
  at 2 A; the wire heats on through the batches toward its 2 A equilibrium), against the
  baseline: the same 10 s drive solved at once by ``simulate_sma`` (solve_ivp), divided by its
  200 periods;
- a whole robot run of ``examples/robot_pole.toml`` (22 paper modules, timer), per run and per
  control period.

Run: ``python benchmarks/bench_robot.py [--quick]``. Prints medians (p10, p90) and the ratio;
always exits 0 (a report, not a test).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from _common import Bench, fmt_time, run_round_robin, stats, table

from tendrilsim.mechanics.sma import SMAStepper, get_device, simulate_sma
from tendrilsim.robot import load_robot_scenario, simulate_robot

POLE = Path(__file__).resolve().parents[1] / "examples" / "robot_pole.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer rounds and runs")
    args = ap.parse_args()
    wire = get_device("section-module").wire
    stepper = SMAStepper(wire)
    for _ in range(40):  # into the transformation range, where the model does the most work
        stepper.step(2.0, 0.05)
    ns = {"s": stepper, "simulate_sma": simulate_sma, "wire": wire}
    step = Bench("SMAStepper.step, 50 ms at 2 A", "s.step(2.0, 0.05); s.time = 2.0", ns)
    whole = Bench(
        "simulate_sma, 2 A for 10 s (200 periods)",
        "simulate_sma(wire, [(2.0, 10.0)], cool=False, points_per_step=2)",
        ns,
    )
    rounds = 20 if args.quick else 100
    run_round_robin([step, whole], rounds, batch_ns=2e6)
    st, wh = stats(step.samples), stats(whole.samples)
    per_period = wh["median_ns"] / 200.0
    rows = [
        [step.name, fmt_time(st["median_ns"]), fmt_time(st["p10_ns"]), fmt_time(st["p90_ns"])],
        [whole.name, fmt_time(wh["median_ns"]), fmt_time(wh["p10_ns"]), fmt_time(wh["p90_ns"])],
    ]
    print(table(["benchmark", "median", "p10", "p90"], rows, [False, True, True, True]))
    print(
        f"stepper per period / solve_ivp per period: {st['median_ns'] / per_period:.2f} "
        f"({fmt_time(st['median_ns'])} vs {fmt_time(per_period)})"
    )
    sc = load_robot_scenario(POLE)
    simulate_robot(sc)  # warm up (numba caches, imports)
    times, periods = [], 0
    for _ in range(2 if args.quick else 5):
        t0 = time.perf_counter()
        r = simulate_robot(sc)
        times.append(time.perf_counter() - t0)
        periods = int((r.time > r.summary["search_end"]).sum())
    med = statistics.median(times)
    print(
        f"robot_pole.toml (22 modules, {periods} control periods): median {med:.2f} s per run, "
        f"{1e3 * med / max(periods, 1):.2f} ms per control period "
        f"(min {min(times):.2f} s, max {max(times):.2f} s over {len(times)} runs)"
    )


if __name__ == "__main__":
    main()
