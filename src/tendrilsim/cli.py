"""The ``tendrilsim`` command line: a thin layer over the library.

Each subcommand lives in its own module under :mod:`tendrilsim._cli`, which imports the library
only when the command runs, so that ``tendrilsim --help`` answers fast. A subcommand module
defines ``HELP`` (its one-line help), ``register(subparsers)`` (argparse only) and
``run(args) -> int``. Only the command being run registers its arguments; the others appear by
name and help line, which is all that the top-level help and argparse's "invalid choice" need.

Exit codes: 0 success (for ``run``: any outcome of a valid scenario), 2 invalid input (a message per
problem on stderr, no traceback), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Any

from tendrilsim._jit import interrupted
from tendrilsim.errors import InputError

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from collections.abc import Sequence

#: subcommand name -> module under tendrilsim._cli
COMMANDS: dict[str, str] = {
    "run": "run",
    "validate": "validate",
    "demo": "demo",
    "design": "design",
    "render": "render",
    "view": "view",
    "export": "export",
    "sweep": "sweep",
    "sweep-plot": "sweep",
    "optimize": "optimize",
}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """Build the argument parser.

    Parameters
    ----------
    command : str, optional
        Register the arguments of this subcommand only (the others by name and help line);
        by default every subcommand gets its arguments.
    """
    from tendrilsim import __version__

    parser = argparse.ArgumentParser(
        prog="tendrilsim",
        description="Model, simulate and design robotic tendrils inspired by climbing plants.",
    )
    parser.add_argument("--version", action="version", version=f"tendrilsim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    registered: set[str] = set()
    for name, module in COMMANDS.items():
        if module in registered:
            continue  # a module that registers several subcommands (sweep, sweep-plot)
        mod = importlib.import_module(f"tendrilsim._cli.{module}")
        if command is None or COMMANDS.get(command) == module:
            mod.register(sub)
            registered.add(module)
        else:
            sub.add_parser(name, help=getattr(mod, "HELPS", {}).get(name, mod.HELP))
    return parser


def _command(argv: Sequence[str]) -> str:
    """The subcommand named in ``argv`` ("" if none): its first word that is not an option."""
    for word in argv:
        if not word.startswith("-"):
            return word
    return ""


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Called as the process's entry (``argv`` None: the ``tendrilsim`` script, ``python -m
    tendrilsim``), a Ctrl-C ends the process as soon as its message is printed
    (:func:`exit_now`): every ``finally`` has run by then (staging folders removed), and the
    interpreter's teardown of numba and the loaded libraries, a second or more on a busy
    machine, is skipped.
    """
    words = sys.argv[1:] if argv is None else list(argv)
    if argv is None and _command(words) not in _OWN_SHUTDOWN:
        _watch_interrupts()
    try:
        code = _main(words)
    except KeyboardInterrupt:  # while the parser or the command's module was imported
        print("tendrilsim: interrupted; no output written", file=sys.stderr)
        code = 130
    if argv is None and code == 130 and _command(words) not in _OWN_SHUTDOWN:
        exit_now(code)
    return code


#: commands that close a cluster of their own after a Ctrl-C (their workers must be told)
_OWN_SHUTDOWN = ("sweep", "optimize")
#: how long a Ctrl-C may wait for the main thread before the watchdog answers it, s
INTERRUPT_GRACE = 1.0
#: how long the watchdog waits at most for a staged write to finish before it answers, s
WRITE_GRACE = 30.0


#: modules inside which a Ctrl-C is not raised as ``KeyboardInterrupt`` (numba's and llvmlite's
#: compiler: raised in one of llvmlite's ctypes callbacks it would be printed as an ignored
#: exception with its traceback, and compilation would go on); the watchdog answers it instead
_COMPILER_MODULES = ("llvmlite", "numba.core")


def _on_sigint(signum: int, frame: Any) -> None:
    """SIGINT's handler in the CLI: ``KeyboardInterrupt``, as Python's own, except inside the
    compiler (:data:`_COMPILER_MODULES`), where the watchdog of :func:`_watch_interrupts` ends
    the process within :data:`INTERRUPT_GRACE` s."""
    f = frame
    while f is not None:
        if str(f.f_globals.get("__name__", "")).startswith(_COMPILER_MODULES):
            return
        f = f.f_back
    raise KeyboardInterrupt


def _watch_interrupts() -> None:
    """Answer a Ctrl-C within :data:`INTERRUPT_GRACE` s even where the main thread cannot.

    Python raises ``KeyboardInterrupt`` in the main thread only between its bytecodes; inside a
    long call into a library (numba's LLVM compilation of a kernel takes tens of seconds of CPU
    on an empty cache) it would come only when the call returns. The signal's C handler writes
    its number to a pipe (:func:`signal.set_wakeup_fd`); a daemon thread blocked on that pipe
    wakes, waits :data:`INTERRUPT_GRACE` s for the main thread to answer (it normally does, and
    ends the process with :func:`exit_now`), and otherwise prints the interrupt line and ends the
    process with 130 itself. It never ends it while a staged write (``tendrilsim._io.staged``)
    is under way, so no result is left half-written; staging folders of a run stopped before it
    wrote anything do not exist yet.
    """
    import os
    import signal
    import threading
    import time

    from tendrilsim import _io

    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return  # ignored (a background job, nohup) or handled by the caller: left as it is
    try:
        r, w = os.pipe()
        os.set_blocking(w, False)
        signal.set_wakeup_fd(w, warn_on_full_buffer=False)
    except (OSError, ValueError):  # not the main thread, or no pipes: Python's own handling
        return
    signal.signal(signal.SIGINT, _on_sigint)

    def watch() -> None:
        while True:
            try:
                data = os.read(r, 64)
            except OSError:
                return
            if signal.SIGINT not in data:
                continue
            time.sleep(INTERRUPT_GRACE)
            t0 = time.monotonic()
            while _io.writing() and time.monotonic() - t0 < WRITE_GRACE:
                time.sleep(0.05)
            print("tendrilsim: interrupted; no output written", file=sys.stderr)
            exit_now(130)

    threading.Thread(target=watch, name="tendrilsim-ctrl-c", daemon=True).start()


def exit_now(code: int) -> None:
    """End the process at once with ``code``, after flushing stdout and stderr (no interpreter
    teardown: for a Ctrl-C, whose cleanup has run in the ``finally`` blocks)."""
    import os

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe, a closed stream
            pass
    os._exit(code)


def _main(words: list[str]) -> int:
    parser = build_parser(_command(words))
    args = parser.parse_args(words)
    args.argv_words = words  # what a command that restarts itself runs again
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
    except SystemError as exc:
        if not interrupted(exc):  # a Ctrl-C that reached a compiled kernel: numba's SystemError
            raise
        print(f"tendrilsim {args.command}: interrupted; no output written", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
