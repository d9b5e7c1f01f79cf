"""Benchmark of the shape dispatch: a compiled shape kind against one answered in Python.

A shape kind registered without compiled kernels (``docs/architecture.md``, "how to add a
shape") is called back from the compiled dispatch through its geometry's ``closest_points``.
This prints the cost of one clearance query (``segment_min_all`` over one shape, called from
Python) for the built-in compiled cylinder and for the same cylinder registered as a Python kind,
and their ratio; both give the same clearance. It also times case 1 with its support given
either way (``touch`` law, the one a new kind coils with).

Run: ``python benchmarks/bench_shape_dispatch.py [--quick]``; always exits 0 (a report).
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time
import tomllib
from pathlib import Path
from typing import Literal

import numpy as np
from _common import Bench, fmt_time, run_round_robin, stats

import tendrilsim
from tendrilsim.behaviour._dispatch import segment_min_all
from tendrilsim.geometry import Cylinder
from tendrilsim.scenario import CylinderSpec, scenario_from_dict
from tendrilsim.shapes import SHAPES, ShapeKind, register_shape, shape_table

CASE1 = Path(__file__).resolve().parents[1] / "examples" / "paper_case1.toml"


class _PythonCylinderSpec(CylinderSpec):
    kind: Literal["cylinder_in_python"]  # type: ignore[assignment]


class _PythonCylinder(ShapeKind):
    """The cylinder again, without compiled kernels."""

    name = "cylinder_in_python"
    geometry = Cylinder
    spec = _PythonCylinderSpec

    def from_spec(self, spec: object) -> Cylinder:
        return SHAPES["cylinder"].from_spec(spec)

    def wrap_radius(self, shape: Cylinder) -> float:
        return shape.radius

    def wrap_axis(self, shape: Cylinder) -> tuple[np.ndarray, np.ndarray]:
        return shape.center, shape.axis


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer rounds")
    args = ap.parse_args()
    register_shape(_PythonCylinder())
    c = Cylinder([0.01, 0.01, 0.0], [0.0, 0.0, 1.0], 1e-3, 0.2)
    compiled = shape_table([c], ["cylinder"], ["support"])
    python = shape_table([c], ["cylinder_in_python"], ["support"])
    p0, p1 = np.zeros(3), np.array([0.02, 0.0, 0.03])
    same = segment_min_all(compiled, p0, p1)[0] == segment_min_all(python, p0, p1)[0]
    ns = {"q": segment_min_all, "p0": p0, "p1": p1, "compiled": compiled, "python": python}
    benches = [
        Bench("compiled cylinder", "q(compiled, p0, p1)", ns),
        Bench("cylinder answered in Python", "q(python, p0, p1)", ns),
    ]
    run_round_robin(benches, 30 if args.quick else 200, 0.5e6 if args.quick else 1e6)
    med = [stats(b.samples)["median_ns"] for b in benches]
    print("one clearance query through the dispatch, called from Python (median over batches)")
    for b, m in zip(benches, med, strict=True):
        print(f"  {b.name:<30} {fmt_time(m)}")
    print(f"  ratio Python / compiled: {med[1] / med[0]:.1f}x; same clearance: {same}")

    # case 1 with its support given either way (touch law)
    d = tomllib.loads(CASE1.read_text())
    d["coiling"]["law"] = "touch"
    runs = {}
    for kind in ("cylinder", "cylinder_in_python"):
        dk = copy.deepcopy(d)
        dk["support"][0]["kind"] = kind
        sc = scenario_from_dict(dk)
        tendrilsim.simulate(sc)  # warm-up
        times = []
        for _ in range(3 if args.quick else 7):
            t0 = time.perf_counter()
            r = tendrilsim.simulate(sc)
            times.append(time.perf_counter() - t0)
        runs[kind] = (statistics.median(times), r.summary["coils"])
    (tc, cc), (tp, cp) = runs["cylinder"], runs["cylinder_in_python"]
    print("case 1 (touch law), median run time")
    print(f"  compiled cylinder            {tc * 1e3:.1f} ms, coils {cc:.6f}")
    print(f"  cylinder answered in Python  {tp * 1e3:.1f} ms, coils {cp:.6f}")
    print(f"  ratio: {tp / tc:.1f}x")


if __name__ == "__main__":
    main()
