"""``tendrilsim optimize SPEC.toml -o OUT``: the best feasible designs under constraints.

Searches the design variables of an optimisation file with Optuna's TPE or pymoo's NSGA-II, each
generation evaluated on Dask (a local cluster by default, ``--scheduler`` for an existing one)
and stored in OUT as Parquet; the same command again continues an interrupted run to the same
designs. See ``docs/design.md`` (Optimisation).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

HELP = "search the best feasible designs (Optuna/pymoo on Dask); front, scenario files"
HELPS = {"optimize": HELP}


def register(sub: Any) -> None:
    """Add the ``optimize`` subcommand."""
    p = sub.add_parser(
        "optimize",
        help=HELP,
        description="Search the design variables of an optimisation file (a base scenario of a "
        "tendril, robot or climber; variables, constraints, objectives, optional scenes; see "
        "docs/design.md) with Optuna's TPE (the default) or pymoo's NSGA-II or NSGA-III. Each "
        "generation runs on Dask (local processes by default, --scheduler for a cluster) and "
        "is stored in OUT as Parquet; "
        "running the same command again continues an interrupted run to the same designs. "
        "Writes the designs, the Pareto front, the best feasible designs as scenario files "
        "(OUT/_best), figures (OUT/_figures) and a summary that names the binding constraint "
        "when nothing is feasible. Exit 0 when done (feasible or not), 2 for invalid input, 1 if "
        "the cluster fails, 130 on Ctrl-C.",
    )
    p.add_argument("spec", metavar="SPEC", help="optimisation file (TOML)")
    p.add_argument("-o", "--output", help="folder (default: results/<file stem>)")
    p.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="existing Dask scheduler, tcp://host:port"
    )
    p.add_argument("--best", type=int, default=5, help="best designs written as scenarios (5)")
    p.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run(args: argparse.Namespace) -> int:
    """Run the optimisation; return the exit code."""
    from tendrilsim._cli._progress import ProgressBar
    from tendrilsim.errors import InputError
    from tendrilsim.optimize import load_optimize
    from tendrilsim.optimize._report import describe
    from tendrilsim.optimize._run import require_optimizer, run_optimize
    from tendrilsim.sweep import SweepError
    from tendrilsim.sweep._engine import start_fork_server

    if not (isinstance(args.best, int) and 0 <= args.best <= 1000):
        raise InputError(f"--best: must be a whole number in 0..1000, got {args.best!r}")
    sp = load_optimize(args.spec)
    if args.scheduler is None:
        start_fork_server()
    require_optimizer()
    out = Path(args.output) if args.output else Path("results") / Path(args.spec).stem
    bar = ProgressBar("optimize", not args.quiet, unit="runs")
    t0 = time.perf_counter()
    try:
        res = run_optimize(
            sp, out, workers=args.workers, scheduler=args.scheduler, progress=bar,
            figures=not args.no_figures, best=args.best,
        )  # fmt: skip
    except KeyboardInterrupt:
        print(
            f"\ntendrilsim optimize: interrupted; the finished generations are stored in {out}/ "
            "(run the same command again to continue)",
            file=sys.stderr,
        )
        return 130
    except SweepError as exc:
        print(f"tendrilsim optimize: error: {exc}", file=sys.stderr)
        return 1
    if not args.quiet:
        for line in describe(res.summary):
            print(line)
        print(
            f"done          in {time.perf_counter() - t0:.1f} s; runs in {out}/ (Parquet), "
            f"designs {out}/_designs.parquet, front {out}/_front.parquet"
        )
    return 0
