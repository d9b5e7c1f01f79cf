"""The pole example under each gravity case, with the statics hinge (docs/robot.md, "The pole
under each gravity case").

The paper's 22-module chain (timer 2 A x 10 s) on poles of several radii, the pole's near side
70 mm from the base axis, in three worlds: 1 g in the chain's plane (the file), microgravity
(``[world] gravity = "0 m/s^2"``), and flat on a table (gravity along the table's normal, the
hinges' axis, mu = 0.2). Prints the outcome, the wrap, the largest torque demanded, the peak
contact force and the reason.

Usage: python examples/robot_pole_gravity.py [--radii 150,250,350,400,500]
(default: the example's 400 mm; prints a table; writes nothing)
"""

from __future__ import annotations

import argparse
import math
import tomllib
from pathlib import Path
from typing import Any

from tendrilsim.robot import robot_scenario_from_dict, simulate_robot

HERE = Path(__file__).resolve().parent

WORLDS: dict[str, dict[str, Any]] = {
    "1 g": {},
    "microgravity": {"gravity": "0 m/s^2"},
    "table, mu 0.2": {
        "gravity": ["0 m/s^2", "-9.80665 m/s^2", "0 m/s^2"],
        "table": {"normal": [0, 1, 0], "point": ["0 m", "-12 mm", "0 m"], "friction": 0.2},
    },
}


def scenario(radius_mm: float, world: dict[str, Any]) -> dict[str, Any]:
    """The pole example with the pole's radius and the world changed."""
    data = tomllib.loads((HERE / "robot_pole.toml").read_text(encoding="utf-8"))
    data["support"][0]["radius"] = f"{radius_mm} mm"
    data["support"][0]["center"] = [f"{70 + radius_mm} mm", "0 mm", "200 mm"]
    if world:
        data["world"] = world
    return data


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--radii", default="400", help="pole radii in mm, comma separated")
    args, _ = ap.parse_known_args()  # (an output folder, as CI passes one, is not used)
    radii = [float(v) for v in args.radii.split(",")]
    print(f"{'pole':>8} {'world':>14} {'outcome':>16} {'wrap':>8} {'torque':>10} {'contact':>9}"
          "  reason")  # fmt: skip
    for radius in radii:
        for name, world in WORLDS.items():
            sc = robot_scenario_from_dict(scenario(radius, world), f"pole {radius:g} mm, {name}")
            s = simulate_robot(sc).summary
            wrap = "-" if s["wrap_angle"] is None else f"{math.degrees(s['wrap_angle']):.0f} deg"
            tot = s["totals"]
            torque = tot.get("largest_torque_demanded")
            t_txt = "-" if torque is None else f"{torque:.3g} N m"
            peak = s.get("contacts", {}).get("peak_normal_force", 0.0) or 0.0
            print(f"{radius:>5.0f} mm {name:>14} {s['outcome']:>16} {wrap:>8} {t_txt:>10} "
                  f"{peak:>7.3g} N  {s.get('reason', '')}")  # fmt: skip


if __name__ == "__main__":
    main()
