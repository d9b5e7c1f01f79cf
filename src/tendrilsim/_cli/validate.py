"""``tendrilsim validate FILE``: check a scenario file without running it."""

from __future__ import annotations

import argparse
import sys

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "check scenario or sweep files"


def register(sub: Any) -> None:
    """Add the ``validate`` subcommand."""
    p = sub.add_parser(
        "validate",
        help=HELP,
        description="Check scenario files: one message per problem (field, value as written, "
        "what is allowed), for every file even when another cannot be read; exit 2 if any file "
        "has a problem. Prints 'FILE: valid' for each good file (--show: also the scenario as "
        "resolved, in SI units, as JSON). A sweep file (one with [[axis]] tables) is checked "
        "with its base scenario, naming the axis and the field; the number of scenarios is "
        "printed.",
    )
    p.add_argument("scenario", nargs="+", help="scenario or sweep file(s) (TOML)")
    p.add_argument("--show", action="store_true", help="print each valid scenario in SI units")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run(args: argparse.Namespace) -> int:
    """Validate each file; return the exit code."""
    import json

    from tendrilsim import _jit
    from tendrilsim.errors import InputError
    from tendrilsim.limits import check_budget
    from tendrilsim.scenario import read_toml, scenario_from_dict

    # the checks call a few kernels: as Python they cost less than numba's start-up (0.6 s),
    # with the same results (tendrilsim._jit)
    _jit.choose(interpret=True)
    bad = 0
    for path in args.scenario:
        try:
            data = read_toml(path)  # each file is read once; robots and sweeps import their own
            if "axis" in data:
                _validate_sweep(path, args.quiet)
                continue
            if "variable" in data and "objective" in data:
                from tendrilsim.optimize import load_optimize

                print(f"{path}: valid optimisation: {load_optimize(path).describe()}")
                continue
            sc: Any
            if "climber" in data:
                from tendrilsim.climber._cli import load_checked as load_climber

                sc = load_climber(path)
            elif "robot" in data:
                from tendrilsim.robot._cli import load_checked

                sc = load_checked(path)
            else:
                sc = scenario_from_dict(data, str(path), units_required=True)
                check_budget(sc, source=path)
        except InputError as exc:
            bad += 1
            for problem in exc.problems:
                print(f"tendrilsim validate: error: {problem}", file=sys.stderr)
            continue
        if not args.quiet:
            print(f"{path}: valid")
            if args.show:
                print(json.dumps(sc.model_dump(), indent=2))
    if bad and len(args.scenario) > 1:
        print(
            f"tendrilsim validate: {bad} of {len(args.scenario)} file(s) invalid", file=sys.stderr
        )
    if bad:
        return 2
    return 0


def _validate_sweep(path: str, quiet: bool) -> None:
    from tendrilsim.sweep import MAX_WITHOUT_YES, load_sweep
    from tendrilsim.viz._sweep_maps import _axis_display

    sw = load_sweep(path)
    if quiet:
        return
    print(f"{path}: valid sweep: {sw.describe()}")
    if sw.count > MAX_WITHOUT_YES:
        print(f"  more than {MAX_WITHOUT_YES:,} scenarios: `tendrilsim sweep` needs --yes")
    for a in sw.axes:
        what = ".".join(str(p) for p in a.field) if a.field else "(named, for [derived])"
        label, f = _axis_display({"column": a.column, "dimension": a.dimension, "unit": a.unit})
        unit = label.rsplit("[", 1)[-1].rstrip("]") if "[" in label else ""
        if a.bounds is not None:
            lo, hi = a.bounds
            span = f"{'log-' if a.log else ''}uniform in [{lo * f:.4g}, {hi * f:.4g}] {unit}"
        elif a.kind == "categorical":
            span = f"{len(a.si)} values: {', '.join(map(str, a.si))}"
        else:
            lo, hi = min(a.si), max(a.si)
            span = f"{len(a.si)} values, {lo * f:.4g} .. {hi * f:.4g} {unit}"
        print(f"  axis {a.column}: sets {what}; {span.rstrip()}")
    for d in sw.derived:
        print(f"  derived {'.'.join(str(p) for p in d.field)} = {d.expression.text}")
