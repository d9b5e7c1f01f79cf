"""``tendrilsim view RESULT_DIR -o viewer.html``: an interactive 3D viewer in one HTML file."""

from __future__ import annotations

import argparse

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "write an interactive 3D viewer (one offline HTML file) of a saved result"


def register(sub: Any) -> None:
    """Add the ``view`` subcommand."""
    p = sub.add_parser(
        "view",
        help=HELP,
        description="Write one HTML file (works offline, from disk) with the run in 3D: rotate "
        "and zoom, a time slider and a play button, the phase, the events and the summary; for "
        "a tendril, a robot or a climber result. plotly.js is inlined unless --plotly-js beside. "
        "Exit 2 for a folder that is not a result.",
    )
    p.add_argument("result", help="result folder (result.npz and summary.json)")
    p.add_argument("-o", "--output", help="HTML file (default: RESULT/viewer.html)")
    p.add_argument(
        "--frames", type=int, default=150, help="time steps of the slider (150, plus events)"
    )
    p.add_argument(
        "--plotly-js",
        choices=["inline", "beside"],
        default="inline",
        help="plotly.js inside the page (inline: the file works alone) or written once beside it "
        "as plotly-VERSION.min.js (beside: pages in one folder share it, each is 4.6 MB smaller "
        "and opens faster); (default inline)",
    )
    p.add_argument("--open", action="store_true", help="open it in the web browser")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run(args: argparse.Namespace) -> int:
    """Write the viewer; return the exit code."""
    from pathlib import Path

    from tendrilsim._cli._robot import is_robot_result
    from tendrilsim.climber._result import is_climber_result
    from tendrilsim.errors import InputError
    from tendrilsim.result import load_result

    climber = is_climber_result(args.result)
    robot = not climber and is_robot_result(args.result)
    result: Any = None
    if climber:
        from tendrilsim.climber import load_climber_result

        result = load_climber_result(args.result)
    elif robot:
        from tendrilsim.robot import load_robot_result

        result = load_robot_result(args.result)
    else:
        result = load_result(args.result)
    if not 2 <= args.frames <= 5000:
        raise InputError(f"--frames: must be in 2..5000, got {args.frames}")
    out = Path(args.output) if args.output else Path(args.result) / "viewer.html"
    if out.suffix.lower() not in (".html", ".htm"):
        raise InputError(f"-o: the viewer is an .html file, got {str(out)!r}")
    from tendrilsim import _io

    _io.check_output_file(out, flag="-o: ")
    if args.plotly_js == "beside":  # a plotly.js there already is used if it is the same
        from tendrilsim.viz._viewer_core import beside_is_current, plotly_js_name

        if not beside_is_current(out.parent):
            _io.check_output_file(out.parent / plotly_js_name(), flag="--plotly-js beside: ")
    try:
        from tendrilsim.viz import write_viewer
        from tendrilsim.viz.climber import write_climber_viewer
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"{exc}; install the views with: pip install 'tendrilsim[viz]'") from None
    if climber:
        write_viewer = write_climber_viewer  # type: ignore[assignment]
    if robot:
        from tendrilsim.viz.robot import write_robot_viewer

        write_viewer = write_robot_viewer  # type: ignore[assignment]
    from tendrilsim._cli._progress import ProgressBar

    try:
        with ProgressBar("viewer", not args.quiet, unit="frames", delay=0.5) as bar:
            path = write_viewer(result, out, frames=args.frames, plotly_js=args.plotly_js,
                                progress=bar)  # fmt: skip
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(str(exc)) from None
    if not args.quiet:
        how = "self-contained" if args.plotly_js == "inline" else "plotly.js beside it"
        print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, {how})")
    if args.open:
        import webbrowser

        webbrowser.open(path.resolve().as_uri())
    return 0
