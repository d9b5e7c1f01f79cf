"""``tendrilsim validate FILE...``: check scenario files without running them."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def register(sub: Any) -> None:
    """Add the ``validate`` subcommand."""
    p = sub.add_parser(
        "validate",
        help="check scenario files",
        description="Check scenario files: one message per problem (field, value as written, "
        "what is allowed), for every file even when another cannot be read; exit 2 if any file "
        "has a problem. Prints 'FILE: valid' for each good file (--show: also the scenario as "
        "resolved, in SI units, as JSON).",
    )
    p.add_argument("scenario", nargs="+", help="scenario file(s) (TOML)")
    p.add_argument("--show", action="store_true", help="print each valid scenario in SI units")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run(args: argparse.Namespace) -> int:
    """Validate each file; return the exit code."""
    import json

    from tendrilsim.errors import InputError
    from tendrilsim.limits import check_budget
    from tendrilsim.robot import is_robot_scenario
    from tendrilsim.robot._cli import load_checked
    from tendrilsim.scenario import load_scenario

    bad = 0
    for path in args.scenario:
        try:
            sc: Any
            if is_robot_scenario(path):
                sc = load_checked(path)
            else:
                sc = load_scenario(path)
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
