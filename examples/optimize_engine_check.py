"""Rerun the designs an optimisation chose under another engine: does the verdict hold?

``python examples/optimize_engine_check.py OUT [--engine mujoco]`` reads ``OUT/_best/*.toml``
(the best feasible designs, or ``nearest*.toml`` when none is feasible) written by
``tendrilsim optimize SPEC -o OUT``, runs each under the optimisation's own engine and under
``--engine`` (default MuJoCo), and prints for each the outcome, the constrained values and
whether every constraint of the optimisation file holds (its verdict) under both.

Given a folder that holds no optimisation (an empty one), it first runs a minimal one there: two
designs of ``examples/optimize_robot_1g.toml`` on one worker, so that the script runs on its own.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import pandas as pd

from tendrilsim import _toml
from tendrilsim.optimize import load_optimize, run_optimize
from tendrilsim.optimize._run import margins
from tendrilsim.sweep._robot import is_robot_data, robot_prepared
from tendrilsim.sweep._run import run_one


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("out", help="an optimisation folder (tendrilsim optimize ... -o OUT)")
    ap.add_argument("--engine", default="mujoco", help="the other engine (mujoco)")
    args = ap.parse_args()
    out = Path(args.out)
    if not (out / "_optimize.json").is_file():
        tiny = dataclasses.replace(
            load_optimize(Path(__file__).parent / "optimize_robot_1g.toml"),
            population=2,
            generations=1,
        )
        run = out / "opt_1g_tiny"
        print(f"{out} holds no optimisation: running two designs of the 1 g question into {run}")
        run_optimize(tiny, run, workers=1, figures=False)
        out = run
    summary = json.loads((out / "_optimize.json").read_text())
    spec_file = json.loads((out / "_sweep.json").read_text())["sweep_file"]
    spec = dataclasses.replace(load_optimize(spec_file), scenes=None)  # one file = one scene
    files = sorted((out / "_best").glob("*.toml"))
    print(f"{summary['name']}: {len(files)} design file(s) of {out}")
    for f in files:
        raw = _toml.loads(f.read_text())
        if not is_robot_data(raw):
            print(f"{f.name}: not a robot scenario; the engines are the robot's")
            continue
        raw = robot_prepared(raw)
        rows = []
        for engine in (None, args.engine):
            over = [] if engine is None else [(("robot", "engine"), engine)]
            rows.append(run_one(raw, 0, over))
        df = pd.DataFrame(rows)
        _, G = margins(spec, df)
        for engine, row, g in zip(("own", args.engine), rows, G, strict=True):
            held = "holds" if (g <= 0).all() else "fails"
            vals = ", ".join(
                f"{c.column} {row[c.column]:.4g}"
                for c in spec.constraints
                if c.kind != "in" and isinstance(row[c.column], float)
            )
            print(
                f"{f.name:28s} {engine:8s} {row['outcome'] or 'invalid':16s} "
                f"energy {row['energy']:.4g} J, {vals}; constraints: {held}"
                + (f" (error: {row['error']})" if row.get("error") else "")
            )


if __name__ == "__main__":  # (the local cluster's workers import this file)
    main()
