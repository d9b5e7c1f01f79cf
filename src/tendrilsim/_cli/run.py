"""``tendrilsim run SCENARIO [-o OUTDIR]``: run a scenario, print its summary, save the result."""

from __future__ import annotations

import argparse
import os
import sys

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
    p.add_argument(
        "--engine",
        metavar="NAME",
        help="robot scenarios: override [robot] engine (kinematic, or a registered engine such "
        "as mujoco)",
    )
    p.add_argument(
        "--hinge",
        metavar="NAME",
        help="robot scenarios: override [robot] hinge, the kinematic engine's hinge model "
        "(statics, the default, or kinematic)",
    )
    p.add_argument("--json", action="store_true", help="print summary.json instead of a table")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument(
        "--render", action="store_true", help="also draw the figures into OUTDIR/figures"
    )
    p.add_argument(
        "--jit",
        choices=["auto", "on", "off"],
        default="auto",
        help="compile the kernels with numba (on), run them as Python (off), or choose by the "
        "run's size (auto, the default: small runs without --render are interpreted, which "
        "skips numba's start-up; the results are the same)",
    )


#: auto: a run of at most this many sections x supports is interpreted (case 1: 100, in 40 ms)
INTERPRET_MAX_WORK = 1000
#: auto: an interpreted run that lasts longer than this starts again with compiled kernels (s).
#: It is about numba's start-up, which interpretation saves (0.5-0.7 s on the reference machine):
#: then no run takes more than about twice its best time (the ski-rental rule).
#: ``TENDRILSIM_INTERPRET_BUDGET`` (seconds) overrides it, for tests and tuning.
INTERPRET_BUDGET = 0.6


class _Promote(BaseException):
    """The interpreted run outlasted :data:`INTERPRET_BUDGET`; start again compiled."""


def _estimated_work(data: dict[str, Any]) -> float:
    """Sections x supports of the parsed (not yet validated) scenario; inf if not readable."""
    tendril = data.get("tendril")
    sections = tendril.get("sections") if isinstance(tendril, dict) else None
    supports = data.get("support", [])
    if not isinstance(sections, int) or not isinstance(supports, list):
        return float("inf")
    return sections * max(1, len(supports))


def _choose_jit(args: argparse.Namespace, data: dict[str, Any]) -> bool:
    """Set this process's kernel mode (see :mod:`tendrilsim._jit`); True if it may promote.

    ``auto`` interprets a small run without ``--render`` only where it can be promoted to
    compiled kernels if it turns out slow (a POSIX interval timer in the main thread) and when
    ``TENDRILSIM_JIT`` does not decide.
    """
    import signal
    import threading

    from tendrilsim import _jit

    if args.jit != "auto":
        _jit.choose(interpret=args.jit == "off")
        return False
    if (
        os.environ.get(_jit.ENV)
        or not hasattr(signal, "setitimer")
        or threading.current_thread() is not threading.main_thread()
        or _estimated_work(data) > INTERPRET_MAX_WORK
        or args.render  # drawing calls the kernels for every figure: case 1 draws 1 s slower
    ):
        return False  # the environment (or numba's default, compiled) decides
    return _jit.choose(interpret=True)


def _budget() -> float:
    """:data:`INTERPRET_BUDGET`, or ``TENDRILSIM_INTERPRET_BUDGET`` if that is a number > 0."""
    try:
        budget = float(os.environ.get("TENDRILSIM_INTERPRET_BUDGET", INTERPRET_BUDGET))
    except ValueError:
        return INTERPRET_BUDGET
    return budget if budget > 0 else INTERPRET_BUDGET


def _under_budget(simulate: Callable[..., Any], words: list[str]) -> Callable[..., Any]:
    """``simulate`` that restarts this command with compiled kernels if it is slow or fails.

    An interpreted run that outlasts :data:`INTERPRET_BUDGET`, or that raises anything but a
    user error or Ctrl-C (interpreted Python and compiled numba differ in rare corners, such as
    a division by zero), is abandoned: nothing has been written yet, and the process replaces
    itself with the same command, ``TENDRILSIM_JIT=on``.
    """
    import signal

    from tendrilsim.errors import InputError

    def alarm(signum: int, frame: Any) -> None:
        if armed[0]:
            raise _Promote

    armed = [True]

    def interpreted(scenario: Any, progress: Any) -> Any:
        import numpy as np

        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # as compiled
            return simulate(scenario, progress=progress)

    def simulate_or_restart(scenario: Any, progress: Any = None) -> Any:
        previous = signal.signal(signal.SIGALRM, alarm)
        try:
            signal.setitimer(signal.ITIMER_REAL, _budget())
            result = interpreted(scenario, progress)
            armed[0] = False
            return result
        except (InputError, KeyboardInterrupt):
            raise
        except (_Promote, Exception):
            pass
        finally:
            armed[0] = False
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        from tendrilsim import _jit

        sys.stdout.flush()
        sys.stderr.flush()
        env = dict(os.environ, **{_jit.ENV: "on"})
        try:
            os.execve(sys.executable, [sys.executable, "-m", "tendrilsim", *words], env)
        except OSError:  # no interpreter to start again (embedded Python...): finish as Python
            return interpreted(scenario, progress)
        raise AssertionError("unreachable")  # pragma: no cover

    return simulate_or_restart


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
        lines.append(f"turns         {summary['coils']:.3f} about the support axis")
        lines.append(
            f"wrapped       {summary['wrapped_length'] * mm:.3f} mm = "
            f"{summary['wrapped_circumferences']:.3f} support circumferences (the paper's count "
            "of coils)"
        )
        td = summary.get("tendril") or {}
        if td.get("radius") == 0.0:
            lines.append(
                "              tendril radius 0 (the paper's idealisation): the turns may lie on "
                "one another"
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
    """Run the scenario (a robot one if it has a ``[robot]`` section, a climber one if it has a
    ``[climber]`` table); return the exit code."""
    # the file is read once; the robot package (and its SMA presets) is imported for robots only
    from tendrilsim.scenario import read_toml, scenario_from_dict

    data = read_toml(args.scenario)
    if "climber" in data:
        from tendrilsim.climber import simulate_climber
        from tendrilsim.climber._cli import format_climber_summary
        from tendrilsim.climber._cli import load_checked as load_climber

        def render_climber(result: Any, folder: Any) -> None:
            from tendrilsim.viz.climber import render_climber

            render_climber(result, folder)

        if args.method:
            print("tendrilsim run: note: --method is for tendril scenarios", file=sys.stderr)
        climber = load_climber(args.scenario)
        from tendrilsim.viz.climber import CLIMBER_FIGURES

        return _simulate_and_save(
            args, climber, simulate_climber, format_climber_summary, render_climber,
            figures=CLIMBER_FIGURES,
        )  # fmt: skip
    if "robot" in data:
        from tendrilsim.robot import simulate_robot
        from tendrilsim.robot._cli import format_robot_summary, load_checked

        def render_robot(result: Any, folder: Any) -> None:
            from tendrilsim.viz.robot import render_robot

            render_robot(result, folder)

        if args.method:
            print("tendrilsim run: note: --method is for tendril scenarios", file=sys.stderr)
        robot = load_checked(
            args.scenario, engine=getattr(args, "engine", None), hinge=getattr(args, "hinge", None)
        )
        return _simulate_and_save(args, robot, simulate_robot, format_robot_summary, render_robot)

    promotable = _choose_jit(args, data)
    from tendrilsim.behaviour.simulator import simulate

    if promotable:
        simulate = _under_budget(simulate, list(args.argv_words))

    def render(result: Any, folder: Any) -> None:
        from tendrilsim._cli.render import render_result

        render_result(result, folder, "png")

    for flag in ("engine", "hinge"):
        if getattr(args, flag, None):
            print(f"tendrilsim run: note: --{flag} is for robot scenarios", file=sys.stderr)
    sc = scenario_from_dict(data, str(args.scenario), units_required=True)
    if args.method:
        sc = sc.model_copy(
            update={"coiling": sc.coiling.model_copy(update={"method": args.method})}
        )
    # an interpreted attempt that is abandoned draws no progress bar (the compiled run does)
    bar_after = INTERPRET_BUDGET + 0.5 if promotable else 0.5
    return _simulate_and_save(args, sc, simulate, format_summary, render, bar_after)


def _simulate_and_save(
    args: argparse.Namespace,
    scenario: Any,
    simulate: Callable[..., Any],
    describe: Callable[[dict[str, Any]], str],
    render: Callable[[Any, Any], None],
    bar_after: float = 0.5,
    figures: tuple[str, ...] | None = None,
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
            out / "figures", [f"{n}.png" for n in figures or FIGURE_NAMES], flag="--render: "
        )
    from tendrilsim._cli._progress import ProgressBar

    # a tqdm bar on a terminal (after bar_after seconds: a short run prints none)
    with ProgressBar("run", not args.quiet, delay=bar_after) as bar:
        result = simulate(scenario, progress=bar.fraction)
        bar.fraction("done", 1.0)  # a run that ends early (a grasp) ends its bar too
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
