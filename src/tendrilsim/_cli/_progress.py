"""A one-line progress bar on stderr, shown only when stderr is a terminal."""

from __future__ import annotations

import sys
import time


class ProgressBar:
    """``label [#####     ] done/total unit, rate, eta`` on stderr (only on a terminal).

    Parameters
    ----------
    label : str
        Shown first.
    enabled : bool
        False (``--quiet``) shows nothing; so does a stderr that is not a terminal.
    unit : str
        What is counted ("frames", "scenarios").
    """

    def __init__(self, label: str, enabled: bool, unit: str = "frames") -> None:
        self.label = label
        self.unit = unit
        self.enabled = enabled and sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.start: int | None = None  # work done before the bar started (a resumed sweep)

    def __call__(self, done: int, total: int) -> None:
        """Show ``done`` of ``total``."""
        if not self.enabled:
            return
        if self.start is None:
            self.start, self.t0 = done, time.perf_counter()
        f = done / max(total, 1)
        bar = "#" * int(30 * f)
        el = time.perf_counter() - self.t0
        rate = (done - self.start) / el if el > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("nan")
        print(
            f"\r{self.label} [{bar:<30}] {done}/{total} {self.unit}, {rate:,.0f}/s, "
            f"{el:5.1f} s, eta {eta:5.1f} s ",
            end="" if done < total else "\n",
            file=sys.stderr,
        )
