"""Benchmark of the climber (docs/climbing.md): the time per tendril cycle of a climb.

Measures, on this machine and in the same run (interleaved, round-robin):

- the whole ten-tendril climb of ``examples/climb_trellis.toml`` with its target raised so that
  all of its ``max_nodes`` tendrils work (``simulate_climber``, the result and its views' history
  included), divided by its number of tendril cycles;
- the same climb without the result's history (``ClimberSimulator`` cycles only);
- the baseline: one ``tendrilsim.simulate`` of node 1's tendril with every support placed in its
  frame (what one cycle calls);
- and the ten cycles' own tendril scenarios (each node's frame and supports), simulated one
  after the other: what the climb costs beyond the tendril simulator is the difference.

Run: ``python benchmarks/bench_climber.py [--quick]``. Prints medians (p10, p90) and the ratios;
always exits 0 (a report, not a test).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from _common import Bench, fmt_time, run_round_robin, stats, table

import tendrilsim
from tendrilsim.climber import (
    ClimberSimulator,
    climber_scenario_from_dict,
    node_frame,
    simulate_climber,
)
from tendrilsim.scenario import read_toml

TRELLIS = Path(__file__).resolve().parents[1] / "examples" / "climb_trellis.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer rounds")
    args = ap.parse_args()
    raw = read_toml(TRELLIS)
    raw["climber"]["target_height"] = "5 m"  # every one of max_nodes tendrils works
    raw["climber"]["max_nodes"] = 10
    sc = climber_scenario_from_dict(raw, str(TRELLIS), units_required=True)
    r = simulate_climber(sc)  # warm up (numba caches, imports)
    cycles = r.summary["tendrils"]
    sim = ClimberSimulator(sc)
    first = sim.tendril_scenario(1, node_frame(sim.node_position(1, sim.birth(1)), 0.0))

    sim.run_cycles()
    own = [sim.tendril_scenario(cy.node, cy.frame) for cy in sim.cycles if cy.result is not None]

    def each() -> None:
        for x in own:
            tendrilsim.simulate(x)

    def cycles_only() -> None:
        s = ClimberSimulator(sc)
        s.run_cycles()

    ns = {
        "simulate_climber": simulate_climber,
        "sc": sc,
        "simulate": tendrilsim.simulate,
        "first": first,
        "cycles_only": cycles_only,
        "each": each,
    }
    climb = Bench(f"simulate_climber, {cycles} cycles", "simulate_climber(sc)", ns)
    bare = Bench(f"the {cycles} cycles without the history", "cycles_only()", ns)
    one = Bench("simulate(node 1's tendril, same supports)", "simulate(first)", ns)
    own_b = Bench(f"simulate each of the {len(own)} cycles' tendrils", "each()", ns)
    benches = [climb, bare, one, own_b]
    run_round_robin(benches, 5 if args.quick else 20, batch_ns=2e8, warmup_rounds=1)
    c, b, o, e = (stats(x.samples) for x in benches)
    rows = [
        [x.name, fmt_time(s["median_ns"]), fmt_time(s["p10_ns"]), fmt_time(s["p90_ns"])]
        for x, s in ((climb, c), (bare, b), (one, o), (own_b, e))
    ]
    print(table(["benchmark", "median", "p10", "p90"], rows, [False, True, True, True]))
    per, per_bare = c["median_ns"] / cycles, b["median_ns"] / cycles
    print(
        f"per tendril cycle: {fmt_time(per)} (with the history), {fmt_time(per_bare)} (cycles "
        f"only); one simulate {fmt_time(o['median_ns'])}: ratio {per / o['median_ns']:.2f} and "
        f"{per_bare / o['median_ns']:.2f}"
    )
    print(
        f"the climb's own cost beyond its tendrils' simulate calls: "
        f"{fmt_time(c['median_ns'] - e['median_ns'])} in all "
        f"({c['median_ns'] / e['median_ns']:.2f}x the {len(own)} simulate calls)"
    )
    print(
        f"the whole {cycles}-tendril climb: {c['median_ns'] / 1e9:.3f} s "
        f"(outcome {r.outcome}, top {r.summary['top_height'] * 1e3:.0f} mm)"
    )


if __name__ == "__main__":
    main()
