"""``tendrilsim validate FILE``: check a scenario file without running it."""

from __future__ import annotations

import argparse

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any


#: the one-line help of the command (``tendrilsim --help`` lists it)
HELP = "check a scenario file"


def register(sub: Any) -> None:
    """Add the ``validate`` subcommand."""
    p = sub.add_parser(
        "validate",
        help=HELP,
        description="Check a scenario file: one message per problem (field, value, what is "
        "allowed), exit 2 if any; otherwise print the scenario in SI units and exit 0.",
    )
    p.add_argument("scenario", nargs="+", help="scenario file(s) (TOML)")
    p.add_argument("--quiet", action="store_true", help="print nothing when valid")


def run(args: argparse.Namespace) -> int:
    """Validate each file; return the exit code."""
    import json

    from tendrilsim.errors import InputError
    from tendrilsim.robot import is_robot_scenario
    from tendrilsim.robot._cli import load_checked
    from tendrilsim.scenario import load_scenario

    problems: list[str] = []
    for path in args.scenario:
        try:
            sc = load_checked(path) if is_robot_scenario(path) else load_scenario(path)
        except InputError as exc:
            problems.extend(exc.problems)
            continue
        if not args.quiet:
            print(f"{path}: valid")
            print(json.dumps(sc.model_dump(), indent=2))
    if problems:
        raise InputError(problems)
    return 0
