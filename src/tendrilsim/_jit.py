"""The JIT in one place: numba's ``njit`` and ``objmode``, or the same kernels run as Python.

Every kernel module takes ``njit`` and ``objmode`` from here, never from numba itself. By default
they are numba's: kernels compile on first use (or load from numba's on-disk cache).

A process may instead choose, before its first kernel module is imported, to run the kernels
as plain Python (:func:`choose`, or ``TENDRILSIM_JIT=off`` in the environment). ``njit``
then returns the function unchanged and ``objmode`` is a context manager that does nothing,
and numba is not imported at all. The kernels are the same source code, executed by CPython:
the same IEEE-754 operations in the same order, and the same C library for ``math.sin`` etc.
as numba's compiled code calls. The tests check results against compiled runs array by array
(``tests/test_jit.py``). This mode is 15 to 50 times slower per kernel call, but it skips
numba's start-up (its compiler context, about 0.5 s, and loading each cached kernel). That is
the better deal for a small one-off run, such as ``tendrilsim run`` of the paper's cases, which
interprets in 40 ms what compiles and runs in 0.6 s. ``tendrilsim run`` makes that choice
itself, and it falls back to compiled kernels when a run turns out large (see
:mod:`tendrilsim._cli.run`).

The choice is per process and final: once a kernel module has been imported, :func:`choose` cannot
change it; it returns the mode in force.
"""

from __future__ import annotations

import contextlib
import os

TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable, Iterator
    from typing import Any

#: environment variable read when the first kernel is defined: ``off`` interprets, ``on`` compiles
ENV = "TENDRILSIM_JIT"

_interpreting: bool | None = None  # None: not decided yet (no kernel defined)


def interpreting() -> bool:
    """Whether this process's kernels run as Python (decides the mode from :data:`ENV` if it is
    not decided yet)."""
    global _interpreting
    if _interpreting is None:
        _interpreting = os.environ.get(ENV, "on").strip().lower() in ("off", "0", "false", "no")
    return _interpreting


def choose(interpret: bool) -> bool:
    """Interpret (True) or compile (False) this process's kernels, if not decided yet.

    Parameters
    ----------
    interpret : bool
        The mode wanted. It is taken only if no kernel module has been imported yet (nor the
        mode asked for); otherwise the mode stays.

    Returns
    -------
    bool
        Whether the kernels are interpreted: the mode in force after the call.
    """
    global _interpreting
    if _interpreting is None:
        _interpreting = interpret
    return _interpreting


def _unchanged(*args: Any, **options: Any) -> Any:
    """``njit`` of the interpreted mode: the function itself (``@njit`` and ``@njit(...)``)."""
    if len(args) == 1 and callable(args[0]) and not options:
        return args[0]

    def unchanged(func: Callable[..., Any]) -> Callable[..., Any]:
        return func

    return unchanged


def _no_objmode(*args: Any, **types: Any) -> contextlib.nullcontext[None]:
    """``objmode`` of the interpreted mode: a context manager that does nothing."""
    return contextlib.nullcontext()


def __getattr__(name: str) -> Any:
    # ``from tendrilsim._jit import njit, objmode`` in a kernel module lands here: the mode is
    # decided then. Compiled, they are numba's own objects (numba must see its ``objmode``
    # itself inside a kernel).
    if name not in ("njit", "objmode"):
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    if interpreting():
        return _unchanged if name == "njit" else _no_objmode
    import numba

    return getattr(numba, name)


def interrupted(exc: BaseException) -> bool:
    """Whether a Ctrl-C (``KeyboardInterrupt``) lies behind ``exc``.

    A SIGINT that arrives while a compiled kernel runs is raised when the kernel next calls into
    Python, at the latest when it boxes the arrays it returns (numba fetches their dtype through
    its ``numba_unpickle`` helper). numba then reports a ``SystemError`` ("returned a result
    with an exception set") whose cause is the ``KeyboardInterrupt`` (numba 0.68; reproduced in
    ``tests/test_interrupt.py``).

    Parameters
    ----------
    exc : BaseException
        The exception raised.

    Returns
    -------
    bool
        True if ``exc`` or any exception in its chain of causes and contexts is a
        ``KeyboardInterrupt``.
    """
    seen: set[int] = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return False


@contextlib.contextmanager
def ctrl_c_as_interrupt() -> Iterator[None]:
    """Raise ``KeyboardInterrupt`` where a Ctrl-C reaches the code inside as another error
    (:func:`interrupted`): what the user did, not a crash."""
    try:
        yield
    except SystemError as exc:
        if interrupted(exc):
            raise KeyboardInterrupt from exc
        raise
