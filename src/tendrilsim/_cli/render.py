"""``tendrilsim render RESULT_DIR``: the figures of a saved result, or an animation of it.

Figures like the paper's Fig. 8 and Fig. 9 (PNG, SVG or PDF) into ``RESULT_DIR/figures`` (or
``-o DIR``); with ``--animate FILE.mp4`` (or ``.gif``) the whole run as a video instead (and the
figures too if ``-o`` is given). Views read the saved result; they never re-run the simulation.
"""

from __future__ import annotations

import argparse
import time

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

    from tendrilsim.result import Result

FIGURE_NAMES = ("circumnutation", "touch", "coiling", "free_coiling", "trajectory", "joint_angles")
#: the figures of a robot result (``tendrilsim render`` of a folder a robot run wrote)
ROBOT_FIGURES = ("robot_history", "robot_pose")
#: the figures of a climber result (tendrilsim.viz.climber.CLIMBER_FIGURES, not imported here)
CLIMBER_FIGURE_NAMES = ("climb_history", "climb_pose")


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "draw the figures of a saved result, or animate it"


def register(sub: Any) -> None:
    """Add the ``render`` subcommand."""
    p = sub.add_parser(
        "render",
        help=HELP,
        description="Draw the figures of a result folder (written by `tendrilsim run`): "
        "circumnutation, first touch, coiling, free coiling, tip trajectory, joint angles (those "
        "that apply to the run). With --animate, write a video of the whole run instead (and the "
        "figures as well if -o is given). For a sweep folder (written by `tendrilsim sweep`), "
        "draw its design maps (see sweep-plot: --x, --y, --at, --maps). Exit 2 for a folder that "
        "is neither.",
    )
    p.add_argument(
        "result", help="result folder (result.npz and summary.json), or a sweep folder (its maps)"
    )
    p.add_argument("-o", "--output", help="figures folder (default: RESULT/figures)")
    p.add_argument(
        "--format", choices=["png", "svg", "pdf"], default="png", help="figure format (png)"
    )
    p.add_argument("--dpi", type=float, default=150.0, help="PNG resolution (150)")
    p.add_argument(
        "--which",
        nargs="+",
        choices=[*FIGURE_NAMES, *ROBOT_FIGURES, *CLIMBER_FIGURE_NAMES, "all"],
        default=["all"],
        metavar="NAME",
        help=f"figures to draw: for a tendril {', '.join(FIGURE_NAMES)}; for a robot "
        f"{', '.join(ROBOT_FIGURES)}; for a climb {', '.join(CLIMBER_FIGURE_NAMES)}; or all "
        "(default: all that apply)",
    )
    p.add_argument("--animate", metavar="FILE", help="write an animation (.mp4 or .gif)")
    p.add_argument("--fps", type=float, default=30.0, help="animation frames per second (30)")
    p.add_argument(
        "--duration", default="10 s", help="animation length, a time with units ('10 s', '1 min')"
    )
    p.add_argument(
        "--size",
        default="960x720",
        help="a tendril's animation size in pixels, WIDTHxHEIGHT (960x720); a robot's or a "
        "climb's animation has its figure's size",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    from tendrilsim._cli.sweep import add_plot_options

    add_plot_options(p, with_common=False)


def render_result(result: Result, out_dir: str | Path, fmt: str = "png") -> list[Path]:
    """Write every figure that applies to ``result`` into ``out_dir``; return the paths.

    Used by ``tendrilsim run --render`` (PNG at 150 dpi).
    """
    from tendrilsim.viz import save_figures

    return save_figures(result, out_dir, fmt, dpi=150.0)


def _size(text: str) -> tuple[int, int]:
    from tendrilsim.errors import InputError

    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise InputError(f"--size: expected WIDTHxHEIGHT in pixels, got {text!r}") from None
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise InputError(f"--size: width and height must be in 16..8192 pixels, got {text!r}")
    return w, h


def run(args: argparse.Namespace) -> int:
    """Render; return the exit code."""
    import math
    from pathlib import Path

    from tendrilsim.errors import InputError
    from tendrilsim.result import load_result
    from tendrilsim.sweep import is_sweep_folder
    from tendrilsim.units import to_si

    if is_sweep_folder(args.result):
        from tendrilsim._cli.sweep import plot

        if args.animate:
            raise InputError("--animate: a sweep folder has maps, not a run to animate")
        return plot(args)
    from tendrilsim._cli._robot import is_robot_result
    from tendrilsim.climber._result import is_climber_result

    if is_climber_result(args.result):
        return _render_climber(args)
    if is_robot_result(args.result):
        return _robot(args)
    _only(args.which, FIGURE_NAMES, "a tendril result")
    result = load_result(args.result)
    say = (lambda *a: None) if args.quiet else print
    args.duration = to_si(args.duration, "time", "--duration")
    if args.animate:
        _check_animation(args, args.duration)
    if not (math.isfinite(args.dpi) and 10 <= args.dpi <= 1200):
        raise InputError(f"--dpi: must be in 10..1200, got {args.dpi:g}")
    size = _size(args.size)
    from tendrilsim import _io

    figures_out = None
    if not args.animate or args.output:
        figures_out = Path(args.output) if args.output else Path(args.result) / "figures"
        names = FIGURE_NAMES if "all" in args.which else args.which
        _io.check_output_folder(figures_out, [f"{n}.{args.format}" for n in names], flag="-o: ")
    if args.animate:
        _io.check_output_file(args.animate, flag="--animate: ")
    try:
        from tendrilsim import viz
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"{exc}; install the views with: pip install 'tendrilsim[viz]'") from None
    if figures_out is not None:
        out = figures_out
        which: list[str] | str = "all" if "all" in args.which else list(args.which)
        available = viz.available_figures(result)
        if which != "all":
            missing = [w for w in which if w not in available]
            if missing:
                raise InputError(
                    f"--which: {', '.join(missing)} does not apply to this run (outcome "
                    f"{result.outcome!r}); it has: {', '.join(available)}"
                )
        try:
            paths = viz.save_figures(result, out, args.format, which=which, dpi=args.dpi)
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise InputError(str(exc)) from None
        for p in paths:
            say(f"wrote {p}")
    if args.animate:
        from tendrilsim._cli._progress import ProgressBar

        t0 = time.perf_counter()
        try:
            with ProgressBar("encoding", not args.quiet, unit="frames") as bar:
                path = viz.animate(
                    result, args.animate, fps=args.fps, duration=args.duration, size=size,
                    progress=bar,
                )  # fmt: skip
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise InputError(str(exc)) from None
        n = max(1, round(args.fps * args.duration))
        say(
            f"wrote {path}: a {n / args.fps:.1f} s video ({n} frames at {args.fps:g} fps) of "
            f"{result.time[-1]:.1f} s of the run; encoded in {time.perf_counter() - t0:.1f} s"
        )
    return 0


def _render_climber(args: argparse.Namespace) -> int:
    """``render`` of a climber result: its history and pose figures, or its animation."""
    import math
    from pathlib import Path

    from tendrilsim import _io
    from tendrilsim.climber import load_climber_result
    from tendrilsim.errors import InputError
    from tendrilsim.units import to_si

    result = load_climber_result(args.result)
    say = (lambda *a: None) if args.quiet else print
    duration = to_si(args.duration, "time", "--duration")
    chosen = _only(args.which, CLIMBER_FIGURE_NAMES, "a climber result")
    if args.animate:
        _check_animation(args, duration)
    if not (math.isfinite(args.dpi) and 10 <= args.dpi <= 1200):
        raise InputError(f"--dpi: must be in 10..1200, got {args.dpi:g}")
    from tendrilsim.viz.climber import CLIMBER_FIGURES, animate_climb, render_climber

    figures_out = None
    if not args.animate or args.output:
        figures_out = Path(args.output) if args.output else Path(args.result) / "figures"
        _io.check_output_folder(figures_out, [f"{n}.{args.format}" for n in chosen], flag="-o: ")
    if args.animate:
        _io.check_output_file(args.animate, flag="--animate: ")
    if figures_out is not None and list(chosen) == list(CLIMBER_FIGURES):
        for p in render_climber(result, figures_out, fmt=args.format, dpi=args.dpi):
            say(f"wrote {p}")
    elif figures_out is not None:
        from tendrilsim.viz.climber import figure_climb_history, figure_climb_pose

        draw = {"climb_history": figure_climb_history, "climb_pose": figure_climb_pose}
        for p in _save(figures_out, {n: draw[n](result) for n in chosen}, args.format, args.dpi):
            say(f"wrote {p}")
    if args.animate:
        from tendrilsim._cli._progress import ProgressBar

        fps = max(1, round(args.fps))
        size = _size(args.size)
        with ProgressBar("encoding", not args.quiet, unit="frames") as bar:
            path = animate_climb(
                result, args.animate, fps=fps, duration=duration, size=size, dpi=100,
                progress=bar,
            )  # fmt: skip
        say(f"wrote {path}: a {duration:.1f} s video of {result.time[-1]:.1f} s of the climb")
    return 0


def _robot(args: argparse.Namespace) -> int:
    """Render a robot result: its history and pose figures, or its animation."""
    from pathlib import Path

    from tendrilsim import _io
    from tendrilsim.errors import InputError
    from tendrilsim.robot import load_robot_result
    from tendrilsim.units import to_si

    say = (lambda *a: None) if args.quiet else print
    result = load_robot_result(args.result)
    chosen = _only(args.which, ROBOT_FIGURES, "a robot result")
    if args.format != "png":
        raise InputError(f"--format {args.format}: a robot result's figures are PNG")
    duration = to_si(args.duration, "time", "--duration")
    if args.animate:
        _check_animation(args, duration)
        _io.check_output_file(args.animate, flag="--animate: ")
    try:
        from tendrilsim.viz import robot as viz_robot
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"{exc}; install the views with: pip install 'tendrilsim[viz]'") from None
    if not args.animate or args.output:
        out = Path(args.output) if args.output else Path(args.result) / "figures"
        _io.check_output_folder(out, [f"{n}.png" for n in chosen], flag="-o: ")
        if list(chosen) == list(ROBOT_FIGURES):
            paths = viz_robot.render_robot(result, out, dpi=args.dpi)
        else:
            draw = {"robot_history": viz_robot.figure_robot_history,
                    "robot_pose": viz_robot.figure_robot_pose}  # fmt: skip
            paths = _save(out, {n: draw[n](result) for n in chosen}, "png", args.dpi)
        for p in paths:
            say(f"wrote {p}")
    if args.animate:
        from tendrilsim._cli._progress import ProgressBar

        t0 = time.perf_counter()
        size = _size(args.size)
        with ProgressBar("encoding", not args.quiet, unit="frames") as bar:
            path = viz_robot.animate_robot(
                result, args.animate, fps=max(1, round(args.fps)), duration=duration,
                size=size, dpi=100, progress=bar,
            )  # fmt: skip
        say(
            f"wrote {path}: a {duration:.1f} s animation of {result.time[-1]:.1f} s of the run; "
            f"encoded in {time.perf_counter() - t0:.1f} s"
        )
    return 0


def _check_animation(args: Any, duration: float) -> None:
    """The ``--animate`` file's kind, ``--fps`` and ``--duration`` (s), for every kind of result."""
    import math
    from pathlib import Path

    from tendrilsim.errors import InputError

    if Path(args.animate).suffix.lower() not in (".mp4", ".gif"):
        raise InputError(f"--animate: the file must end in .mp4 or .gif, got {args.animate!r}")
    if not (math.isfinite(args.fps) and 0 < args.fps <= 240):
        raise InputError(f"--fps: must be in (0, 240], got {args.fps:g}")
    if not (math.isfinite(duration) and 0 < duration <= 3600):
        raise InputError(f"--duration: must be in (0, 3600] s, got {duration:g}")
    _size(args.size)


def _only(which: list[str], names: tuple[str, ...], what: str) -> tuple[str, ...]:
    """The figures ``--which`` asks of ``what`` (all its ``names`` for ``all``); another kind's
    figure names are refused, naming this kind's."""
    from tendrilsim.errors import InputError

    if "all" in which:
        return names
    other = [w for w in which if w not in names]
    if other:
        raise InputError(
            f"--which: {', '.join(other)}: not a figure of {what}; it has the figures "
            f"{', '.join(names)} (or all)"
        )
    return tuple(dict.fromkeys(which))


def _save(folder: Path, figures: dict[str, Any], fmt: str, dpi: float) -> list[Path]:
    """Write ``{name: Figure}`` into ``folder`` as ``name.fmt``, together (``_io.staged``)."""
    from pathlib import Path

    from tendrilsim import _io

    d = Path(folder)
    files = {f"{n}.{fmt}": fig for n, fig in figures.items()}
    with _io.staged(d, list(files)) as st:
        for name, fig in files.items():
            fig.savefig(st.file(name), dpi=dpi, format=fmt)
    return [d / name for name in files]
