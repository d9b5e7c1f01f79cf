"""The project's one JSON encoder: NumPy values and containers to plain JSON data.

Every JSON file or stream tendrilsim writes (``summary.json``, ``design --json``, the export
state) goes through :func:`jsonable` and :func:`dumps`: arrays become lists, NumPy scalars Python
numbers, tuples lists, and non-finite floats (``inf``, ``nan``) ``null`` -- JSON has no such
numbers, and ``null`` reads as "none" ("never", "not available") in every file we write.

Examples
--------
>>> import numpy as np
>>> dumps({"a": np.arange(2), "b": np.float64("inf"), "c": (np.int64(3), True)}, indent=None)
'{"a": [0, 1], "b": null, "c": [3, true]}'
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

__all__ = ["dumps", "jsonable"]


def jsonable(obj: Any) -> Any:
    """Plain JSON data of ``obj`` (dicts, lists, tuples, arrays, NumPy scalars, numbers)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj


def dumps(obj: Any, indent: int | None = 2) -> str:
    """JSON text of ``obj`` (:func:`jsonable` first; never writes NaN or Infinity)."""
    return json.dumps(jsonable(obj), indent=indent, allow_nan=False)
