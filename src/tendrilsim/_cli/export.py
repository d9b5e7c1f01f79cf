"""``tendrilsim export SOURCE --format urdf|mjcf [--at initial|final|TIME] -o FILE``."""

from __future__ import annotations

import argparse

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any

_SUFFIX = {"urdf": ".urdf", "mjcf": ".xml"}
_FORMAT_OF_SUFFIX = {".urdf": "urdf", ".xml": "mjcf", ".mjcf": "mjcf"}


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "export a tendril or a robot to URDF or MJCF (MuJoCo), or a climb to MJCF"


def register(sub: Any) -> None:
    """Add the ``export`` subcommand."""
    p = sub.add_parser(
        "export",
        help=HELP,
        description="Write the tendril of a scenario (simulated first) or of a result folder, in "
        "one state, as the paper's rigid-chain equivalent (Table 1): URDF (with the joint "
        "values in FILE's stem + .joints.json and .joints.yaml) or MJCF (the joint values are "
        "the joints' ref and a keyframe). Frames s{i} are the section ends. A robot scenario (or "
        "robot result) is written as MJCF (two links per module, hinges with their stops, "
        "a tendon and a motor per spring, touch sensors on the switches) or URDF (the same links, "
        "hinges and frames; the hinge angles in FILE's stem + .joints.json). A climber result (or "
        "scenario, climbed first) is written as MJCF: the stem, its tendrils and the supports at "
        "--at. See docs/export.md.",
    )
    p.add_argument(
        "source", help="scenario file (TOML) or result folder (tendril, robot or climber)"
    )
    p.add_argument(
        "--format",
        choices=sorted(_SUFFIX),
        help="output format (default: from the extension of -o: .urdf, or .xml/.mjcf)",
    )
    p.add_argument(
        "--at",
        default="final",
        help="state to export: initial, final (default) or a time in the run, e.g. 10s",
    )
    p.add_argument("-o", "--output", help="file to write (default: <source name>.urdf / .xml)")
    p.add_argument(
        "--radius",
        help="tendril radius for the collision capsules, e.g. '0.1 mm' (default: the scenario's "
        "tendril.radius; 0 for a result folder, which does not record it)",
    )
    p.add_argument(
        "--visual-radius", help="radius of the drawn tendril (default: the radius, or L/500)"
    )
    p.add_argument(
        "--uncoupled",
        action="store_true",
        help="no mimic joints / equality constraints theta3 = theta2, theta4 = -theta1",
    )
    p.add_argument(
        "--fixed-chord",
        action="store_true",
        help="the chords as fixed joints at the state's length instead of prismatic joints",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def _length(value: str | None, flag: str) -> float | None:
    if value is None:
        return None
    from tendrilsim.errors import InputError
    from tendrilsim.units import to_si

    try:
        v = float(value)
    except ValueError:
        v = to_si(value, "length", flag)
    if v < 0:
        raise InputError(f"{flag}: must be >= 0, got {value!r}")
    return v


def run(args: argparse.Namespace) -> int:
    """Export; return the exit code."""
    from pathlib import Path

    from tendrilsim.errors import InputError
    from tendrilsim.export import export_state, joints_path, to_mjcf, to_urdf

    fmt = args.format
    out = Path(args.output) if args.output else None
    from tendrilsim._cli._robot import is_robot_source

    if is_robot_source(args.source):
        return _robot(args, fmt, out)
    if _is_climber_source(args.source):
        return _climber(args, fmt, out)
    if fmt is None:
        if out is None or out.suffix.lower() not in _FORMAT_OF_SUFFIX:
            raise InputError(
                "--format: missing; give --format urdf or --format mjcf (or an -o FILE ending "
                "in .urdf, .xml or .mjcf)"
            )
        fmt = _FORMAT_OF_SUFFIX[out.suffix.lower()]
    radius = _length(args.radius, "--radius")
    visual = _length(args.visual_radius, "--visual-radius")
    if visual is not None and visual <= 0:
        raise InputError(f"--visual-radius: must be > 0, got {args.visual_radius!r}")
    src = Path(args.source)
    if out is None:
        out = Path(src.resolve().name if src.is_dir() else src.stem).with_suffix(_SUFFIX[fmt])
    from tendrilsim import _io

    _io.check_output_file(out, flag="-o: ")
    if fmt == "urdf":
        for extra in (joints_path(out), joints_path(out, ".yaml")):
            _io.check_output_file(extra, flag="-o: ")
    state = export_state(src, args.at, radius=radius, flag="--at")
    opts: dict[str, Any] = {
        "visual_radius": visual,
        "coupled": not args.uncoupled,
        "chord": "fixed" if args.fixed_chord else "prismatic",
    }
    try:
        if fmt == "urdf":
            to_urdf(state, out, **opts)
        else:
            to_mjcf(state, out, **opts)
    except OSError as exc:
        raise InputError(f"-o: cannot write {str(out)!r} ({exc.strerror or exc})") from None
    if not args.quiet:
        what = f"{state.n} sections, state {state.label}"
        if state.time is not None and state.label in ("initial", "final"):
            what += f" (t = {state.time:.6g} s)"
        print(f"{fmt.upper()}  {out}  ({what}, radius {state.radius * 1e3:.4g} mm)")
        if fmt == "urdf":
            print(f"joints {joints_path(out)}, {joints_path(out, '.yaml')}")
    return 0


def _robot(args: argparse.Namespace, fmt: str | None, out: Any) -> int:
    """A robot scenario or result: its MJCF or URDF."""
    from pathlib import Path

    from tendrilsim import _io
    from tendrilsim._cli._robot import export_robot_mjcf
    from tendrilsim.errors import InputError

    if fmt is None and out is not None and out.suffix.lower() in _FORMAT_OF_SUFFIX:
        fmt = _FORMAT_OF_SUFFIX[out.suffix.lower()]
    tendril_only = {
        "--radius": args.radius,
        "--visual-radius": args.visual_radius,
        "--uncoupled": args.uncoupled,
        "--fixed-chord": args.fixed_chord,
    }
    for flag, value in tendril_only.items():
        if value:
            raise InputError(f"{flag}: for a tendril; a robot's links have their module's width")
    src = Path(args.source)
    fmt = fmt or "mjcf"
    if out is None:
        out = Path(src.resolve().name if src.is_dir() else src.stem).with_suffix(_SUFFIX[fmt])
    _io.check_output_file(out, flag="-o: ")
    if fmt == "urdf":
        from tendrilsim.export import joints_path

        _io.check_output_file(joints_path(out), flag="-o: ")
    try:
        line = export_robot_mjcf(src, args.at, out, fmt)
    except OSError as exc:
        raise InputError(f"-o: cannot write {str(out)!r} ({exc.strerror or exc})") from None
    if not args.quiet:
        print(line)
    return 0


def _is_climber_source(source: str) -> bool:
    """A climber result folder or a climber scenario file."""
    from pathlib import Path

    p = Path(source)
    if p.is_dir():
        from tendrilsim.climber import is_climber_result

        return is_climber_result(p)
    if p.is_file() and p.suffix.lower() == ".toml":
        from tendrilsim.climber import is_climber_scenario

        return is_climber_scenario(p)
    return False


def _climber(args: argparse.Namespace, fmt: str | None, out: Any) -> int:
    """A climber result (or scenario, climbed first): the MJCF of the stem and its tendrils at
    ``--at``."""
    from pathlib import Path

    from tendrilsim import _io
    from tendrilsim.errors import InputError

    if fmt is None and out is not None and out.suffix.lower() in _FORMAT_OF_SUFFIX:
        fmt = _FORMAT_OF_SUFFIX[out.suffix.lower()]
    if fmt == "urdf":
        raise InputError(
            "--format urdf: a climb is exported as MJCF (a static scene of the stem, its tendrils "
            "and the supports at one time); give --format mjcf or -o FILE.xml"
        )
    tendril_only = {
        "--radius": args.radius,
        "--visual-radius": args.visual_radius,
        "--uncoupled": args.uncoupled,
        "--fixed-chord": args.fixed_chord,
    }
    for flag, value in tendril_only.items():
        if value:
            raise InputError(f"{flag}: for a tendril; a climb has its stem's and tendrils' radii")
    src = Path(args.source)
    if out is None:
        out = Path(src.resolve().name if src.is_dir() else src.stem).with_suffix(".xml")
    _io.check_output_file(out, flag="-o: ")
    from tendrilsim.climber import load_climber_result
    from tendrilsim.export import write_climber_mjcf

    if args.at not in ("initial", "final"):  # its units, before the climb (its span after)
        from tendrilsim.units import to_si

        try:
            float(args.at)
        except ValueError:
            to_si(args.at, "time", "--at")
    if src.is_dir():
        result = load_climber_result(src)
    else:
        from tendrilsim.climber import simulate_climber
        from tendrilsim.climber._cli import load_checked

        result = simulate_climber(load_checked(src))
    from tendrilsim.export._climber_mjcf import climber_sample

    climber_sample(result, args.at)  # a time outside the climb is refused before writing
    try:
        spec = write_climber_mjcf(result, out, args.at)
    except OSError as exc:
        raise InputError(f"-o: cannot write {str(out)!r} ({exc.strerror or exc})") from None
    if not args.quiet:
        n = sum(len(v) for v in spec.tendrils.values())
        print(
            f"MJCF  {out}  (climb: t = {spec.time:.6g} s, {len(spec.stem)} stem capsules, "
            f"{len(spec.tendrils)} tendrils in {n} capsules)"
        )
    return 0
