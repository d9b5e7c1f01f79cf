"""The climber examples: a trellis climb, a pole climb and a stall (docs/climbing.md).

Run: ``python examples/climb_trellis.py [OUTDIR]``. Simulates ``climb_trellis.toml``,
``climb_pole.toml`` and ``climb_stall.toml``, prints each outcome and its numbers, and saves the
trellis climb with its figures into OUTDIR (default: results/climb_trellis).
"""

import sys
from pathlib import Path

from tendrilsim.climber import load_climber_scenario, simulate_climber

HERE = Path(__file__).resolve().parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results") / "climb_trellis"

for name in ("climb_trellis", "climb_pole", "climb_stall"):
    r = simulate_climber(load_climber_scenario(HERE / f"{name}.toml"))
    s = r.summary
    print(
        f"{name}: {s['outcome']} at t = {s['duration']:.0f} s; top {s['top_height'] * 1e3:.0f} mm "
        f"(the stem grew {s['growth'] * 1e3:.0f} mm); "
        f"{len(s['anchors'])} anchored, {len(s['lost'])} lost; "
        f"mean speed {s['mean_speed'] * 1e3:.3f} mm/s"
    )
    if name == "climb_trellis":
        from tendrilsim.viz.climber import render_climber

        r.save(out)
        for p in render_climber(r, out / "figures"):
            print(f"  wrote {p}")
