"""Building many small acyclic objects at once (a long coil's touches and events).

Python's cycle collector runs every few hundred new containers and, as the heap grows, over all
of them: building 10^5 touch records with it running costs several times what building them
does. Such records hold no reference cycle, so nothing is lost by letting the collector wait.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["collector_paused"]


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause the cycle collector inside the block (as it was before, after it)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
