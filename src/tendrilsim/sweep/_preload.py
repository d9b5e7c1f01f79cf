"""Imported by the fork server of a local cluster, before the workers fork from it.

- Warms tendrilsim once (a small scenario): every worker then starts with numba's kernels and
  the unit registry loaded.
- Ignores SIGINT: Ctrl-C on a terminal reaches the whole process group, and the sweep's own
  process is the one that stops the workers cleanly (they would print tracebacks otherwise).
"""

from __future__ import annotations

import signal

from tendrilsim.sweep._run import warm_up

#: a small valid scenario (the paper's case 1)
_CASE = {
    "tendril": {"length": "50 mm", "sections": 100, "limit_angle": "60 deg",
                "min_free_length": "30 %", "max_support_diameter": "17.5 mm"},
    "free_coiling": {"wire_diameter": "1.5 mm", "coil_diameter": "5 mm"},
    "circumnutation": {"cone_angle": "35 deg", "period": "60 s"},
    "support": [{"kind": "cylinder", "center": ["10 mm", "10 mm", "0 mm"], "radius": "1 mm",
                 "length": "200 mm"}],
}  # fmt: skip

signal.signal(signal.SIGINT, signal.SIG_IGN)
try:
    warm_up(_CASE)
except Exception:  # pragma: no cover - a worker then warms up on its first task
    pass
