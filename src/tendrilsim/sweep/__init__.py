"""Design-space sweeps: which supports can this tendril grasp? (see ``docs/sweeps.md``)

A sweep file names a base scenario and axes that override its fields; :func:`run_sweep` runs
every scenario on Dask (a local cluster of processes by default, or an existing cluster) and
returns one row per scenario as a :class:`pandas.DataFrame`, stored as Parquet chunks that
survive crashes and resume. ``tendrilsim.sweep(...)`` is :func:`run_sweep`.

The engine needs the ``sweep`` extra (``pip install 'tendrilsim[sweep]'``: dask[distributed],
pandas, pyarrow); reading and checking sweep files does not, and nothing heavy is imported until
a sweep runs.
"""

from __future__ import annotations

import sys
import types
from typing import Any

from tendrilsim.sweep._design import Design, Row
from tendrilsim.sweep._engine import SweepError, run_sweep
from tendrilsim.sweep._spec import (
    MAX_WITHOUT_YES,
    Axis,
    Derived,
    Sweep,
    check_size,
    is_sweep_file,
    load_sweep,
    sweep_from_dict,
)
from tendrilsim.sweep._store import is_sweep_folder, read_sweep

__all__ = [
    "MAX_WITHOUT_YES",
    "Axis",
    "Derived",
    "Design",
    "Row",
    "Sweep",
    "SweepError",
    "check_size",
    "is_sweep_file",
    "is_sweep_folder",
    "load_sweep",
    "read_sweep",
    "run_sweep",
    "sweep_from_dict",
]


class _CallableModule(types.ModuleType):
    """Lets ``tendrilsim.sweep(...)`` call :func:`run_sweep` while staying a package."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return run_sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
