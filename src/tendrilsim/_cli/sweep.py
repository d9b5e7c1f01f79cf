"""``tendrilsim sweep SWEEP.toml -o OUT`` and ``tendrilsim sweep-plot OUT``: design-space sweeps.

``sweep`` runs every scenario of a sweep file on Dask (a local cluster by default, ``--scheduler``
for an existing one), storing Parquet chunks in OUT as they finish; the same command again
completes an interrupted sweep. ``sweep-plot`` (also ``tendrilsim render OUT``) draws its design
maps. See ``docs/sweeps.md``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

#: the maps sweep-plot can draw (tendrilsim.viz._sweep_maps.MAP_QUANTITIES; not imported here, so
#: that the command line starts fast)
MAPS = (
    "outcome",
    "coils",
    "pull_distance",
    "wrapped_length",
    "first_contact_arclength",
    "run_time",
    "wrap_angle",
    "energy",
    "time_to_grasp",
    "heating_time",
    "peak_temperature",
    "peak_supply_current",
    "torque_margin",
    "max_torque",
    "payload_capacity",
    "peak_spring_stress",
    "peak_contact_force",
    "torque_deficit",
    "mean_speed",
    "anchor_speed",
    "top_height",
    "anchor_height",
    "anchors",
    "lost",
    "duration",
)


HELP = "run a design-space sweep (many scenarios) on Dask; results as Parquet"
#: the help line of each subcommand this module registers
HELPS = {"sweep": HELP, "sweep-plot": "draw the design maps of a sweep folder"}


def register(sub: Any) -> None:
    """Add the ``sweep`` and ``sweep-plot`` subcommands."""
    p = sub.add_parser(
        "sweep",
        help=HELPS["sweep"],
        description="Run every scenario of a sweep file (a base scenario, of a tendril or a "
        "robot, and "
        "axes overriding its fields, see docs/sweeps.md) on Dask: a local cluster of "
        "processes by default, or an existing cluster with --scheduler. Results are stored in"
        " OUT as Parquet chunks while they finish; running the same command again completes "
        "an interrupted sweep (nothing is lost or run twice). Exit 0 when every scenario is "
        "stored (invalid combinations are rows with their error), 2 for invalid input, 1 if "
        "the cluster fails, 130 on Ctrl-C.",
    )
    p.add_argument("sweep", help="sweep file (TOML)")
    p.add_argument("-o", "--output", help="sweep folder (default: results/<sweep file stem>)")
    p.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="existing Dask scheduler, tcp://host:port"
    )
    p.add_argument(
        "--batch",
        type=int,
        help="scenarios per task (default: about 8 tasks per worker, then smaller; >= 20)",
    )
    p.add_argument("--yes", action="store_true", help="run even more than 1,000,000 scenarios")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")

    q = sub.add_parser(
        "sweep-plot",
        help=HELPS["sweep-plot"],
        description="Draw the outcome over two axes of a sweep (one colour per outcome, legend) "
        "and heat maps of coils and pull over the same axes. Other axes of a grid are held at "
        "their first value unless --at gives one. Same as `tendrilsim render OUT`.",
    )
    q.add_argument("result", metavar="OUT", help="sweep folder (written by tendrilsim sweep)")
    add_plot_options(q)


def add_plot_options(q: argparse.ArgumentParser, *, with_common: bool = True) -> None:
    """The map options (``render`` has -o, --format, --dpi, --quiet already)."""
    if with_common:
        q.add_argument("-o", "--output", help="figures folder (default: OUT/_figures)")
        q.add_argument("--format", choices=["png", "svg", "pdf"], default="png", help="(png)")
        q.add_argument("--dpi", type=float, default=150.0, help="PNG resolution (150)")
        q.add_argument("--quiet", action="store_true", help="print nothing but errors")
    q.add_argument("--x", metavar="AXIS", help="horizontal axis (column name; default the first)")
    q.add_argument("--y", metavar="AXIS", help="vertical axis (default the second)")
    q.add_argument(
        "--at",
        nargs="+",
        default=[],
        metavar="AXIS=VALUE",
        help="hold another axis of a grid at a value, e.g. tendril.length='40 mm'",
    )
    q.add_argument(
        "--maps",
        nargs="+",
        choices=list(MAPS),
        default=None,
        metavar="NAME",
        help=f"maps to draw: {', '.join(MAPS)} (default: {' '.join(MAPS[:3])} for a tendril "
        "sweep; outcome mean_speed anchor_height for a climber sweep; outcome wrap_angle energy "
        "time_to_grasp (and torque_margin) for a robot sweep)",
    )


def plot(args: argparse.Namespace) -> int:
    """Draw the maps of ``args.result``; return the exit code."""
    import math

    from tendrilsim.errors import InputError

    if not (math.isfinite(args.dpi) and 10 <= args.dpi <= 1200):
        raise InputError(f"--dpi: must be in 10..1200, got {args.dpi:g}")
    at = {}
    for item in getattr(args, "at", []) or []:
        key, sep, value = item.partition("=")
        if not sep or not key or not value:
            raise InputError(f"--at: expected AXIS=VALUE, got {item!r}")
        at[key.strip()] = value.strip()
    from tendrilsim.sweep import is_sweep_folder

    if not is_sweep_folder(args.result):
        raise InputError(f"{args.result}: not a sweep folder (expected _sweep.json in it)")
    try:
        from tendrilsim.viz import save_sweep_maps
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"{exc}; install the views with: pip install 'tendrilsim[viz]'") from None
    from tendrilsim.sweep._engine import require_engine

    require_engine()
    paths = save_sweep_maps(
        args.result, args.output, args.format, dpi=args.dpi,
        which=getattr(args, "maps", None) or None,
        x=getattr(args, "x", None), y=getattr(args, "y", None), at=at,
    )  # fmt: skip
    if not args.quiet:
        for p in paths:
            print(f"wrote {p}")
    return 0


def _stored(out: Path) -> int:
    from tendrilsim.sweep._store import _PART

    n = 0
    for p in out.iterdir() if out.is_dir() else ():
        m = _PART.match(p.name)
        if m:
            n += int(m.group(2)) - int(m.group(1))
    return n


def run(args: argparse.Namespace) -> int:
    """Run the sweep (or draw its maps); return the exit code."""
    if args.command == "sweep-plot":
        return plot(args)
    from tendrilsim._cli._progress import ProgressBar
    from tendrilsim.sweep import SweepError, load_sweep
    from tendrilsim.sweep._engine import last_report, require_engine, run_sweep, start_fork_server

    sw = load_sweep(args.sweep)
    if args.scheduler is None:
        start_fork_server()  # the local workers' warm-up overlaps the imports of Dask
    require_engine()
    out = Path(args.output) if args.output else Path("results") / Path(args.sweep).stem
    bar = ProgressBar("sweep", not args.quiet, unit="scenarios")
    t0 = time.perf_counter()
    told: list[bool] = []

    def tell() -> None:  # at once: the cluster's shutdown that follows takes seconds
        if told:
            return
        told.append(True)
        print(
            f"\ntendrilsim sweep: interrupted; {_stored(out):,} of {sw.count:,} scenarios are "
            f"stored in {out}/ (run the same command again to finish)",
            file=sys.stderr,
            flush=True,
        )

    try:
        with bar:
            df = run_sweep(
                sw, out, workers=args.workers, scheduler=args.scheduler, batch=args.batch,
                yes=args.yes, progress=bar, on_interrupt=tell,
            )  # fmt: skip
    except KeyboardInterrupt:
        tell()
        return 130
    except SweepError as exc:
        print(f"tendrilsim sweep: error: {exc}", file=sys.stderr)
        return 1
    if not args.quiet:
        new = sw.count - int(last_report.get("done_before", 0))
        counts = df["outcome"].fillna("invalid").value_counts()
        print(f"sweep         {sw.describe()}")
        print(
            f"done          {new:,} run now in {time.perf_counter() - t0:.1f} s"
            + (f" ({last_report['workers']} workers)" if "workers" in last_report else "")
            + f", {sw.count - new:,} stored before"
        )
        print("outcomes      " + ", ".join(f"{k} {v:,}" for k, v in counts.items()))
        errors = int(df["error"].notna().sum())
        if errors:
            first = df.loc[df["error"].notna(), "error"].iloc[0]
            print(f"errors        {errors:,} scenarios are invalid or failed, e.g. {first}")
        print(f"table         {out}/ (Parquet: pandas.read_parquet('{out}'))")
    return 0
