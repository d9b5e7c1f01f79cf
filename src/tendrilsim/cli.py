"""The ``tendrilsim`` command line: a thin layer over the library.

Each subcommand lives in its own module under :mod:`tendrilsim._cli` and is imported only when
it is run, so that ``tendrilsim --help`` answers fast. A subcommand module defines
``register(subparsers)`` (cheap: argparse only) and ``run(args) -> int``.

Exit codes: 0 success (for ``run``: any outcome of a valid scenario), 2 invalid input (a message per
problem on stderr, no traceback), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from tendrilsim.errors import InputError

#: subcommand name -> module under tendrilsim._cli
COMMANDS: dict[str, str] = {
    "run": "run",
    "validate": "validate",
    "demo": "demo",
    "design": "design",
    "render": "render",
    "view": "view",
    "export": "export",
}


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with every subcommand registered."""
    from tendrilsim import __version__

    parser = argparse.ArgumentParser(
        prog="tendrilsim",
        description="Model, simulate and design robotic tendrils inspired by climbing plants.",
    )
    parser.add_argument("--version", action="version", version=f"tendrilsim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in COMMANDS.values():
        mod = importlib.import_module(f"tendrilsim._cli.{module}")
        mod.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    mod = importlib.import_module(f"tendrilsim._cli.{COMMANDS[args.command]}")
    try:
        return int(mod.run(args))
    except InputError as exc:
        for problem in exc.problems:
            print(f"tendrilsim {args.command}: error: {problem}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    except MemoryError:
        print(
            f"tendrilsim {args.command}: error: out of memory; reduce the run's size (sections, "
            "output samples, max_periods); no output written",
            file=sys.stderr,
        )
        return 2
    except OSError as exc:  # a full disk, a folder removed underneath us...
        where = f"{exc.filename}: " if exc.filename else ""
        print(
            f"tendrilsim {args.command}: error: {where}{exc.strerror or exc}; no partial output "
            "was left",
            file=sys.stderr,
        )
        return 2
    except KeyboardInterrupt:
        print(f"tendrilsim {args.command}: interrupted; no output written", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
