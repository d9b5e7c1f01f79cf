"""``tendrilsim run SCENARIO [-o OUTDIR]``: run a scenario, print its summary, save the result."""

from __future__ import annotations

import argparse
import sys
import time

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "run a scenario and save its result"


def register(sub: Any) -> None:
    """Add the ``run`` subcommand."""
    p = sub.add_parser(
        "run",
        help=HELP,
        description="Run a scenario file (TOML). Prints a summary; writes result.npz and "
        "summary.json into OUTDIR atomically. Exit 0 for any outcome of a valid scenario, 2 for "
        "an invalid one.",
    )
    p.add_argument("scenario", help="scenario file (TOML), see docs/scenario.md")
    p.add_argument("-o", "--output", help="result folder (default: results/<scenario file stem>)")
    p.add_argument("--method", choices=["exact", "stepping"], help="override coiling.method")
    p.add_argument("--json", action="store_true", help="print summary.json instead of a table")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument(
        "--render", action="store_true", help="also draw the figures into OUTDIR/figures"
    )


def _ranges(values: list[int]) -> str:
    if not values:
        return "none"
    out, start, prev = [], values[0], values[0]
    for v in [*values[1:], None]:
        if v is not None and v == prev + 1:
            prev = v
            continue
        out.append(f"{start}" if start == prev else f"{start}-{prev}")
        if v is not None:
            start = prev = v
    return ", ".join(out)


def format_summary(summary: dict[str, Any]) -> str:
    """A readable summary with units (mm, s, N/m)."""
    mm = 1e3
    lines = [
        f"scenario      {summary['scenario']}  ({summary['method']} method, "
        f"{summary['sections']} sections, L = {summary['length'] * mm:.4g} mm)"
    ]
    lines.append(f"outcome       {summary['outcome']}: {summary['outcome_meaning']}")
    fc = summary.get("first_contact")
    if fc:
        p = fc["point"]
        lines.append(
            f"first contact section {fc['section']} at {fc['arclength'] * mm:.3f} mm of arc length,"
            " "
            f"t = {fc['time']:.3f} s, point ({p[0] * mm:.3f}, {p[1] * mm:.3f}, {p[2] * mm:.3f}) mm"
        )
    if summary.get("support"):
        s = summary["support"]
        if "diameter" in s:
            lines.append(
                f"support       {s['kind']} #{s['index']}, diameter {s['diameter'] * mm:.4g} mm"
            )
    if summary.get("contact_sections"):
        lines.append(
            f"contact       sections {_ranges(summary['contact_sections'])} "
            f"({len(summary['contact_sections'])} sections)"
        )
    if summary.get("coils") is not None:
        lines.append(
            f"coils         {summary['coils']:.3f} turns about the support axis; wrapped length "
            f"{summary['wrapped_length'] * mm:.3f} mm = {summary['wrapped_circumferences']:.3f} "
            "support circumferences"
        )
    f = summary.get("free_coiling")
    if f:
        lines.append(
            f"free coiling  l0 = {f['l0'] * mm:.3f} mm, n_c = {f['n_c']:.3f} coils, "
            f"l1 = {f['l1'] * mm:.3f} mm, pull {f['pull_distance'] * mm:.3f} mm"
            + ("" if f.get("done") else " (not performed: no grasp)")
        )
        if "stiffness" in f:
            lines.append(
                f"              stiffness K = {f['stiffness']:.4g} N/m (Eq. 2), pull force "
                f"{f['pull_force']:.4g} N at the start of the pull"
            )
    if summary.get("capstan"):
        c = summary["capstan"]
        lines.append(
            f"capstan       holding ratio exp(mu * wrap) = {c['holding_ratio']:.4g} "
            f"(mu = {c['friction']:g}, wrap {c['wrap_angle']:.3f} rad)"
        )
    lines.append(f"duration      {summary['duration']:.3f} s simulated")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run the scenario (a robot one if it has a ``[robot]`` section); return the exit code."""
    from tendrilsim.robot import is_robot_scenario

    if is_robot_scenario(args.scenario):
        from tendrilsim.robot import simulate_robot
        from tendrilsim.robot._cli import format_robot_summary, load_checked

        def render_robot(result: Any, folder: Any) -> None:
            from tendrilsim.viz.robot import render_robot

            render_robot(result, folder)

        if args.method:
            print("tendrilsim run: note: --method is for tendril scenarios", file=sys.stderr)
        robot = load_checked(args.scenario)
        return _simulate_and_save(args, robot, simulate_robot, format_robot_summary, render_robot)

    from tendrilsim.behaviour import simulate
    from tendrilsim.scenario import load_scenario

    def render(result: Any, folder: Any) -> None:
        from tendrilsim._cli.render import render_result

        render_result(result, folder, "png")

    sc = load_scenario(args.scenario)
    if args.method:
        sc = sc.model_copy(
            update={"coiling": sc.coiling.model_copy(update={"method": args.method})}
        )
    return _simulate_and_save(args, sc, simulate, format_summary, render)


def _simulate_and_save(
    args: argparse.Namespace,
    scenario: Any,
    simulate: Callable[..., Any],
    describe: Callable[[dict[str, Any]], str],
    render: Callable[[Any, Any], None],
) -> int:
    """Run with a progress bar, save atomically, render, print the summary."""
    import json
    from pathlib import Path

    out = Path(args.output) if args.output else Path("results") / Path(args.scenario).stem
    # everything that can be checked is checked before the simulation starts
    from tendrilsim import _io
    from tendrilsim._cli.render import FIGURE_NAMES
    from tendrilsim.limits import check_budget
    from tendrilsim.result import RESULT_FILES, is_old_result
    from tendrilsim.scenario import Scenario

    if isinstance(scenario, Scenario):  # (a robot scenario has its own checks)
        check_budget(scenario, source=args.scenario)
    _io.check_output_folder(out, RESULT_FILES, flag="-o: ", adoptable=lambda: is_old_result(out))
    if args.render:
        _io.check_output_folder(
            out / "figures", [f"{n}.png" for n in FIGURE_NAMES], flag="--render: "
        )
    show = sys.stderr.isatty() and not args.quiet
    t0 = time.perf_counter()

    def progress(phase: str, fraction: float) -> None:
        if show and time.perf_counter() - t0 > 0.5:
            bar = "#" * int(30 * fraction)
            print(f"\r{phase:>12} [{bar:<30}] {100 * fraction:5.1f} %", end="", file=sys.stderr)

    result = simulate(scenario, progress=progress)
    if show and time.perf_counter() - t0 > 0.5:
        print(file=sys.stderr)
    result.save(out)
    stale = [n for n in ("figures", "viewer.html") if (out / n).exists()]
    if stale and not args.quiet and not (args.render and stale == ["figures"]):
        left = [n for n in stale if not (args.render and n == "figures")]
        print(
            f"note: {', '.join(left)} in {out} are from the previous result (kept); "
            "draw them again with `tendrilsim render` / `tendrilsim view`",
            file=sys.stderr,
        )
    if args.render:
        render(result, out / "figures")
    if not args.quiet:
        if args.json:
            print(json.dumps(result.summary, indent=2))
        else:
            print(describe(result.summary))
            print(f"result        {out}/ (result.npz, summary.json)")
    return 0
