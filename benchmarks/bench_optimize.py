"""Benchmark of ``tendrilsim optimize`` (docs/design.md, Optimisation).

Two parts, each measured in one run on this machine:

1. **Which optimiser** (``--compare``): pymoo's NSGA-II against Optuna's NSGA-II and TPE
   samplers (the pymoo NSGA-II and the Optuna TPE are ``tendrilsim optimize``'s own loop,
   ``algorithm = "nsga2"`` and ``"tpe"``), the same evaluations (the sweep worker's
   ``run_one``, in this process), the same unit-cube encoding, the same seeds, batches of one
   population (as the Dask loop asks), on two of the design questions:

   - ``tendril``: the robust tendril of ``examples/optimize_tendril_robust.toml`` (every support
     of its scenes grasped; maximise the worst coils, minimise the tendril's length): the
     feasible front's hypervolume after each batch;
   - ``climber``: the trellis climber of ``examples/optimize_climber.toml`` (reach the top;
     maximise the mean speed): the best feasible speed after each batch.

   Printed: for each optimiser and seed, the evaluations until it first reaches 95 % of the best
   value any run found (hypervolume, or speed), the final value, the wall time, and the time
   spent in the optimiser itself (ask and tell), medians over the seeds.

2. **Speed** (``--speed``): ``EVALS`` evaluations (population 50) of the speed question on the
   local Dask cluster with 1 and with 2 workers, against ``EVALS / workers`` times the median
   single evaluation of the same rows in this process: the ratio (target <= 1.1 on 2 workers)
   and the throughput from 1 to 2 workers (target >= 1.8x). Cluster start-up is reported apart.
   Also the single evaluation of the 22-module pole under the statics (target <= 0.3 s).

Run: ``python benchmarks/bench_optimize.py [--compare] [--speed] [--quick]`` (both by default).
Always exits 0 (a report, not a test).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"


def _evaluator(spec: Any) -> Any:
    """f(X) -> (F, G) for unit-cube designs X, evaluated in this process (the worker's code)."""
    from tendrilsim.optimize._run import design_rows, margins
    from tendrilsim.sweep._run import result_columns, run_one

    cols = result_columns(spec.design.prepared)

    def f(X: np.ndarray, start: int) -> tuple[np.ndarray, np.ndarray]:
        import pandas as pd

        rows = design_rows(spec, X, start)
        res = [run_one(spec.design.prepared, r.index, r.overrides) for r in rows]
        df = pd.DataFrame(
            [{**r.columns, **{c: x[c] for c in cols}} for r, x in zip(rows, res, strict=True)]
        )
        return margins(spec, df)

    return f


def _score(F: np.ndarray, G: np.ndarray, ref: np.ndarray | None) -> float:
    """Hypervolume of the feasible points (several objectives), or the best feasible value."""
    feas = (G <= 0).all(axis=1)
    if not feas.any():
        return 0.0
    if F.shape[1] == 1:
        return float(-F[feas, 0].min())  # maximised objective: pymoo minimises -value
    from pymoo.indicators.hv import HV

    return float(HV(ref_point=ref)(F[feas]))


def run_product(spec: Any, f: Any, budget: int, pop: int, seed: int, algo: str) -> dict[str, Any]:
    """The loop of ``tendrilsim optimize`` (its Asker: pymoo's NSGA-II or Optuna's TPE)."""
    import dataclasses

    from tendrilsim.optimize._run import Asker

    sp = dataclasses.replace(
        spec, algorithm=algo, population=pop, generations=budget // pop, seed=seed
    )
    asker = Asker.of(sp)
    Fs, Gs, own, t0 = [], [], 0.0, time.perf_counter()
    while asker.has_next():
        a = time.perf_counter()
        X = asker.ask()
        own += time.perf_counter() - a
        F, G = f(X, sum(len(x) for x in Fs))
        a = time.perf_counter()
        asker.tell(F, G)
        own += time.perf_counter() - a
        Fs.append(F)
        Gs.append(G)
    return {"F": Fs, "G": Gs, "wall": time.perf_counter() - t0, "own": own}


def run_optuna(spec: Any, f: Any, budget: int, pop: int, seed: int, kind: str) -> dict[str, Any]:
    """Optuna's NSGA-II sampler, batches of one population (its first: Optuna's own)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    d = len(spec.design.axes)
    m = len(spec.objectives)

    sampler: Any = optuna.samplers.NSGAIISampler(population_size=pop, seed=seed)
    study = optuna.create_study(directions=["minimize"] * m, sampler=sampler)
    Fs, Gs, own, t0 = [], [], 0.0, time.perf_counter()
    done = 0
    while done < budget:
        a = time.perf_counter()
        trials = [study.ask() for _ in range(pop)]
        X = np.array([[t.suggest_float(f"x{j}", 0.0, 1.0) for j in range(d)] for t in trials])
        own += time.perf_counter() - a
        F, G = f(X, done)
        a = time.perf_counter()
        for t, fv, gv in zip(trials, F, G, strict=True):
            for j, x in enumerate(gv):
                t.set_constraint(f"g{j}", float(x))
            study.tell(t, list(map(float, fv)) if m > 1 else float(fv[0]))
        own += time.perf_counter() - a
        Fs.append(F)
        Gs.append(G)
        done += pop
    return {"F": Fs, "G": Gs, "wall": time.perf_counter() - t0, "own": own}


def compare(quick: bool) -> None:
    from tendrilsim.optimize import load_optimize

    questions = {
        "tendril": (EX / "optimize_tendril_robust.toml", 96 if quick else 160, 16),
        "climber": (EX / "optimize_climber.toml", 24 if quick else 48, 8),
    }
    seeds = [1, 2] if quick else [1, 2, 3]
    for q, (path, budget, pop) in questions.items():
        spec = load_optimize(path)
        f = _evaluator(spec)
        runs: dict[tuple[str, int], dict[str, Any]] = {}
        for seed in seeds:
            for name in ("pymoo-nsga2", "optuna-nsga2", "optuna-tpe"):
                if name == "optuna-nsga2":
                    runs[name, seed] = run_optuna(spec, f, budget, pop, seed, "nsga2")
                else:
                    runs[name, seed] = run_product(spec, f, budget, pop, seed, name.split("-")[1])
        allF = np.vstack([np.vstack(r["F"]) for r in runs.values()])
        allG = np.vstack([np.vstack(r["G"]) for r in runs.values()])
        feas = (allG <= 0).all(axis=1)
        ref = allF[feas].max(axis=0) * 1.0 + 1e-9 if feas.any() and allF.shape[1] > 1 else None
        best = _score(allF, allG, ref)
        print(f"\n{q}: {spec.describe()}; budget {budget} designs in batches of {pop}")
        print(
            f"  best over every run: {best:.6g} ({'hypervolume' if ref is not None else 'value'})"
        )
        print(
            f"  {'optimiser':14s} {'evals to 95%':>13s} {'final':>10s} {'wall s':>8s} {'own s':>7s}"
        )
        for name in ("pymoo-nsga2", "optuna-nsga2", "optuna-tpe"):
            reach, final, wall, own = [], [], [], []
            for seed in seeds:
                r = runs[name, seed]
                F = np.vstack(r["F"])
                G = np.vstack(r["G"])
                hit = budget * 10  # not reached
                for n in range(pop, len(F) + 1, pop):
                    if best > 0 and _score(F[:n], G[:n], ref) >= 0.95 * best:
                        hit = n
                        break
                reach.append(hit)
                final.append(_score(F, G, ref))
                wall.append(r["wall"])
                own.append(r["own"])
            med = statistics.median(reach)
            print(
                f"  {name:14s} {('>' + str(budget)) if med > budget else str(int(med)):>13s} "
                f"{statistics.median(final):10.4g} {statistics.median(wall):8.1f} "
                f"{statistics.median(own):7.3f}   (per seed: {reach})"
            )


SPEED = """
scenario = "{case}"
name = "speed"
[[variable]]
field = "support.0.radius"
range = ["0.5 mm", "3 mm"]
[[variable]]
field = "tendril.length"
range = ["40 mm", "70 mm"]
[[objective]]
maximize = "coils"
[optimizer]
algorithm = "{algorithm}"
population = 50
generations = {gens}
seed = 5
"""


def speed(quick: bool, evals: int, algorithm: str) -> None:
    import tempfile

    from tendrilsim.optimize import load_optimize, run_optimize
    from tendrilsim.optimize._run import design_rows, last_report
    from tendrilsim.sweep._design import unit_samples
    from tendrilsim.sweep._run import run_one

    gens = max(1, evals // 50)
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "speed.toml"
        p.write_text(
            SPEED.format(case=(EX / "paper_case1.toml").as_posix(), gens=gens, algorithm=algorithm)
        )
        spec = load_optimize(p)
        rows = design_rows(spec, unit_samples("random", 60, 2, 9), 0)
        run_one(spec.design.prepared, 0, rows[0].overrides)  # warm
        single = []
        for r in rows:
            t = time.perf_counter()
            run_one(spec.design.prepared, r.index, r.overrides)
            single.append(time.perf_counter() - t)
        one = statistics.median(single)
        n = gens * 50
        out = {}
        for w in (1, 2):
            t = time.perf_counter()
            run_optimize(spec, None, workers=w, figures=False)
            wall = time.perf_counter() - t
            out[w] = (wall, dict(last_report))
        print(
            f"\nspeed: {n} evaluations of case 1 (support radius x length), population 50, "
            f"{algorithm}"
        )
        print(f"  single evaluation in this process: median {one * 1e3:.2f} ms (60 designs)")
        for w, (wall, rep) in out.items():
            ideal = n / w * one
            print(
                f"  {w} worker(s): {rep['evaluate']:.2f} s evaluating "
                f"({rep['evaluate'] / ideal:.2f} x {n}/{w} x single), optimiser "
                f"{rep['optimizer']:.2f} s, start-up "
                f"{rep['startup']:.2f} s, wall {wall:.2f} s"
            )
        r1 = out[1][1]["evaluate"] + out[1][1]["optimizer"]
        r2 = out[2][1]["evaluate"] + out[2][1]["optimizer"]
        print(
            f"  throughput 1 -> 2 workers: {r1 / r2:.2f}x (evaluation and optimiser, "
            "start-up apart)"
        )

    from tendrilsim.robot import load_robot_scenario, simulate_robot

    sc = load_robot_scenario(EX / "robot_pole.toml")
    simulate_robot(sc)
    ts = []
    for _ in range(1 if quick else 3):
        t = time.perf_counter()
        simulate_robot(sc)
        ts.append(time.perf_counter() - t)
    print(
        "\nrobot: one evaluation of the 22-module pole (statics): median "
        f"{statistics.median(ts):.2f} s"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--compare", action="store_true", help="only the optimisers' comparison")
    ap.add_argument("--speed", action="store_true", help="only the speed part")
    ap.add_argument("--quick", action="store_true", help="smaller budgets, fewer seeds")
    ap.add_argument("--evals", type=int, default=500, help="evaluations of the speed part (500)")
    ap.add_argument(
        "--algorithm", default="tpe", help="the speed part's optimiser: tpe (default) or nsga2"
    )
    args = ap.parse_args()
    both = not (args.compare or args.speed)
    if args.compare or both:
        compare(args.quick)
    if args.speed or both:
        speed(args.quick, args.evals, args.algorithm)


if __name__ == "__main__":
    main()
