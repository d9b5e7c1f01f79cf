"""Benchmark of design-space sweeps on Dask (issue 12).

Targets: a 10,000-scenario sweep of the paper's case 1 (support radius x distance, 100 x 100) on
the local default cluster with 2 workers takes <= 0.65x the time of the same 10,000
``tendrilsim.simulate`` calls in one process, and <= 30 s of wall time on the 2-core machine.
Reported as well: the cluster's start-up and warm-up (each worker imports tendrilsim and loads
numba's kernels once), the per-task overhead (a Dask round trip and a chunk write), and the
scaling from 1 to 2 workers.

The baseline builds the 10,000 scenarios first (not timed in the ratio: the sweep pays for that
validation inside its time, the baseline does not) and then times only the ``simulate`` calls.
The sweep's time is the wall time of ``tendrilsim.sweep(...)`` from the call to the returned
table: cluster start, warm-up, every scenario's validation and run, the Parquet chunks, and the
read-back.

Run: ``python benchmarks/bench_sweep.py [--quick] [--json FILE]``. Always exits 0 (a report).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import shutil
import tempfile
import time
import tomllib
from pathlib import Path
from typing import Any

import tendrilsim
from tendrilsim.scenario import scenario_from_dict
from tendrilsim.sweep import load_sweep
from tendrilsim.sweep._engine import last_report

CPU: dict[str, float] = {}
CASE1 = Path(__file__).resolve().parents[1] / "examples" / "paper_case1.toml"


def sweep_file(folder: Path, n: int) -> Path:
    p = folder / "bench.toml"
    p.write_text(
        f"""scenario = "{CASE1.as_posix()}"
[[axis]]
field = "support.0.radius"
linspace = ["0.5 mm", "3 mm", {n}]
[[axis]]
field = "support.0.center.0"
linspace = ["6 mm", "14 mm", {n}]
""",
        encoding="utf-8",
    )
    return p


def baseline(n: int) -> tuple[float, float, list[str]]:
    """(build time, simulate time, outcomes) of the n x n scenarios in this process."""
    import numpy as np

    base = tomllib.loads(CASE1.read_text())
    tendrilsim.simulate(scenario_from_dict(base))  # warm-up: numba kernels
    t0 = time.perf_counter()
    scenarios = []
    for r in np.linspace(0.5e-3, 3e-3, n):
        for x in np.linspace(6e-3, 14e-3, n):
            d = copy.deepcopy(base)
            d["support"][0]["radius"] = f"{float(r)!r} m"
            d["support"][0]["center"][0] = f"{float(x)!r} m"
            scenarios.append(scenario_from_dict(d))
    t1 = time.perf_counter()
    c1 = time.process_time()
    outcomes = [tendrilsim.simulate(sc).outcome for sc in scenarios]
    t2 = time.perf_counter()
    CPU["baseline"] = time.process_time() - c1
    return t1 - t0, t2 - t1, outcomes


def timed_sweep(path: Path, workers: int, folder: Path) -> tuple[float, dict[str, Any], Any]:
    out = folder / f"out{workers}"
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    df = tendrilsim.sweep(load_sweep(path), out, workers=workers)
    wall = time.perf_counter() - t0
    return wall, dict(last_report), df


def task_overhead(tmp: Path) -> dict[str, float]:
    """Dask round trip of an empty task on a 2-worker local cluster, and one chunk write."""
    import logging

    import pyarrow as pa
    from distributed import Client, LocalCluster

    from tendrilsim.sweep._store import SweepStore

    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None,
                     silence_logs=logging.CRITICAL) as cluster,
        Client(cluster) as client,
    ):  # fmt: skip
        client.gather(client.map(int, range(20), pure=False))
        n = 400
        t0 = time.perf_counter()
        client.gather(client.map(int, range(n), pure=False))
        per_task = (time.perf_counter() - t0) / n
    tmp.mkdir(parents=True, exist_ok=True)
    store = SweepStore(tmp, {})
    table = pa.table({"a": [0.1] * 313, "b": ["grasped"] * 313})
    t0 = time.perf_counter()
    for i in range(20):
        store.write_chunk(i * 313, (i + 1) * 313, table)
    write = (time.perf_counter() - t0) / 20
    return {"dask_task_s": per_task, "chunk_write_s": write}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="2,500 scenarios instead of 10,000")
    ap.add_argument("--json", help="write the numbers to this file")
    args = ap.parse_args()
    n = 50 if args.quick else 100
    total = n * n
    tmp = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    try:
        path = sweep_file(tmp, n)
        print(
            f"tendrilsim sweep benchmark: case 1, support radius x distance, {n} x {n} = {total:,}"
        )
        build, sim, outcomes = baseline(n)
        print(
            f"baseline, one process:  simulate {sim:6.2f} s ({sim / total * 1e3:.2f} ms each); "
            f"building the scenarios {build:.2f} s more ({build / total * 1e3:.2f} ms each)"
        )
        wall2, rep2, df2 = timed_sweep(path, 2, tmp)
        wall1, rep1, df1 = timed_sweep(path, 1, tmp)
        assert list(df2["outcome"]) == outcomes == list(df1["outcome"]), "sweep != single runs"
        over = task_overhead(tmp / "chunks")
        for w, wall, rep in ((2, wall2, rep2), (1, wall1, rep1)):
            print(
                f"sweep, {w} worker(s):     wall {wall:6.2f} s = start-up {rep['startup']:.2f} s + "
                f"warm-up {rep['warm_up']:.2f} s + run {rep['run']:.2f} s (+ read-back); "
                f"{rep['tasks']} tasks of {rep['batch']}"
            )
        task_s = rep2["run"] / rep2["tasks"] * rep2["threads"]
        print(
            f"per-task overhead:      Dask round trip {over['dask_task_s'] * 1e3:.2f} ms + chunk "
            f"write {over['chunk_write_s'] * 1e3:.2f} ms, against {task_s:.2f} s per task "
            f"({(over['dask_task_s'] + over['chunk_write_s']) / task_s * 100:.2f} %)"
        )
        cpu = CPU["baseline"]
        cpu2 = rep2.get("cpu_workers", float("nan")) + rep2["cpu_client"]
        print(
            f"CPU time:               baseline {cpu:.2f} s; 2-worker sweep: workers "
            f"{rep2.get('cpu_workers', float('nan')):.2f} s + this process "
            f"{rep2['cpu_client']:.2f} s = x{cpu2 / cpu:.2f} of the baseline"
        )
        load = os.getloadavg()
        print(
            f"load average (1, 5, 15 min) at the end: {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}"
        )
        # On an idle machine each process gets a core: the baseline's wall time is its CPU time,
        # and the sweep's is its start-up plus the run's CPU time shared by the two cores.
        idle = (rep2["startup"] + rep2["warm_up"] + cpu2 / 2) / cpu
        print(
            f"estimate for an idle 2-core machine from the CPU times (not a measurement): "
            f"x{idle:.2f}"
        )
        scale_run = rep1["run"] / rep2["run"]
        print(f"scaling 1 -> 2 workers: run phase x{scale_run:.2f}, wall x{wall1 / wall2:.2f}")
        ratio = wall2 / sim
        ok_ratio = "PASS" if ratio <= 0.65 else "FAIL"
        ok_wall = "PASS" if wall2 <= 30.0 else "FAIL"
        print()
        print(
            f"2-worker sweep / single-process simulate calls: {ratio:.3f} (target <= 0.65): "
            f"{ok_ratio}"
        )
        print(f"2-worker sweep wall time: {wall2:.2f} s (target <= 30 s): {ok_wall}")
        print(
            f"(against building and simulating the 10,000 scenarios in one process: "
            f"{wall2 / (sim + build):.3f})"
        )
        if args.json:
            Path(args.json).write_text(
                json.dumps(
                    {
                        "scenarios": total,
                        "baseline_simulate_s": sim,
                        "baseline_build_s": build,
                        "sweep2": {"wall_s": wall2, **rep2},
                        "sweep1": {"wall_s": wall1, **rep1},
                        "overhead": over,
                        "ratio": ratio,
                        "baseline_cpu_s": cpu,
                        "loadavg": load,
                        "idle_estimate": idle,
                    },
                    indent=2,
                )
            )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
