"""Progress bars of the command line (tqdm), on stderr and only when stderr is a terminal.

One :class:`ProgressBar` serves the two kinds of progress the library reports:

- counts, ``bar(done, total)``: frames encoded, viewer frames built, scenarios of a sweep;
- a fraction of a run, ``bar.fraction(phase, fraction)``: :func:`tendrilsim.simulate`,
  ``simulate_robot`` and ``simulate_climber`` call ``progress(phase, fraction)``.

Nothing is drawn with ``--quiet``, or when stderr is a file or a pipe (a log stays clean). The
Python API keeps its plain ``progress`` callbacks; this module only draws them.
"""

from __future__ import annotations

import sys
from types import TracebackType
from typing import Any

__all__ = ["ProgressBar"]

#: steps of a fraction bar (0.1 %)
_STEPS = 1000


class ProgressBar:
    """A tqdm bar on stderr, drawn only on a terminal and without ``--quiet``.

    Parameters
    ----------
    label : str
        Shown first ("encoding", "viewer", "sweep"); a fraction bar shows the run's phase.
    enabled : bool
        False (``--quiet``) draws nothing; so does a stderr that is not a terminal.
    unit : str
        What is counted ("frames", "scenarios"); unused by a fraction bar.
    delay : float
        Seconds before the bar appears (a short job prints nothing), s.

    Notes
    -----
    Use it as a context manager (or call :meth:`close`), so that an error or Ctrl-C leaves the
    terminal on a fresh line.
    """

    def __init__(self, label: str, enabled: bool, unit: str = "frames", delay: float = 0.0):
        self.label = label
        self.unit = unit
        self.delay = float(delay)
        self.enabled = bool(enabled) and _is_terminal(sys.stderr)
        self._bar: Any = None

    # -- counts --------------------------------------------------------------------------------
    def __call__(self, done: int, total: int) -> None:
        """Show ``done`` of ``total`` (work done before the first call, a resumed sweep's, is
        not counted in the rate)."""
        if not self.enabled:
            return
        if self._bar is None:
            self._bar = self._open(
                total=int(total), initial=int(done), unit=self.unit,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} "
                + self.unit + ", {rate_fmt}, {elapsed}, eta {remaining}",
                mininterval=0.0,  # a call per frame or stored batch: each one is shown
            )  # fmt: skip
        bar = self._bar
        if bar.total != total:
            bar.total = int(total)
        bar.update(int(done) - bar.n)
        if done >= total:
            self.close()

    # -- a fraction of a run -------------------------------------------------------------------
    def fraction(self, phase: str, fraction: float) -> None:
        """Show the run's ``phase`` and ``fraction`` (0..1) done."""
        if not self.enabled:
            return
        if self._bar is None:
            self._bar = self._open(
                total=_STEPS, initial=0, unit="",
                bar_format="{desc:>12} {percentage:5.1f} %|{bar}| {elapsed}<{remaining}",
            )  # fmt: skip
        bar = self._bar
        if bar.desc != phase:
            bar.set_description_str(phase, refresh=False)
        step = max(0, min(_STEPS, round(_STEPS * float(fraction))))
        if step > bar.n:
            bar.update(step - bar.n)

    # -- life ----------------------------------------------------------------------------------
    def _open(self, **kw: Any) -> Any:
        from tqdm import tqdm

        # follow the terminal's size; one that reports none (a pseudo-terminal a CI runner
        # opens is 0 x 0, where tqdm would hide the bar) gets 100 columns and 24 rows
        sized = _columns(sys.stderr) > 0
        fixed = {} if sized else {"ncols": 100, "nrows": 24}
        return tqdm(
            desc=kw.pop("desc", self.label), file=sys.stderr, delay=self.delay,
            dynamic_ncols=sized, leave=True, **{"mininterval": 0.2, **fixed, **kw},
        )  # fmt: skip

    def close(self) -> None:
        """End the bar (its last state stays on its line)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _columns(stream: Any) -> int:
    import os

    try:
        return os.get_terminal_size(stream.fileno()).columns
    except (AttributeError, ValueError, OSError):
        return 0


def _is_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
