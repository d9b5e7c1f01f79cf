"""Short ``repr`` of the results: what a run is, in one line, never its arrays."""

from __future__ import annotations

from typing import Any

__all__ = ["short_repr", "time_span"]


def time_span(time: Any) -> str:
    """``"0 to 12.3 s"`` for a sample-time array of shape (N,) in s (``"no samples"`` if empty)."""
    n = int(getattr(time, "shape", (0,))[0]) if getattr(time, "ndim", 1) else 0
    if n == 0:
        return "no samples"
    return f"{float(time[0]):.4g} to {float(time[-1]):.4g} s"


def short_repr(name: str, **fields: Any) -> str:
    """``name(key=value, ...)``: strings quoted, everything else as ``str``.

    Examples
    --------
    >>> short_repr("Result", scenario="case 1", sections=20)
    "Result(scenario='case 1', sections=20)"
    """
    parts = [f"{k}={v!r}" if isinstance(v, str) else f"{k}={v}" for k, v in fields.items()]
    return f"{name}({', '.join(parts)})"
