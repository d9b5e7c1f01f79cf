"""Optimisation under constraints: the best feasible designs, and what binds when none is.

An optimisation file names a base scenario (a tendril, a robot or a climber), design variables
(parsed by the sweep's parser: dotted paths, units, log scales, whole numbers, choices,
``[derived]`` fields), constraints on anything the run's summary reports, one or more objectives
and, optionally, scenes every design must pass. :func:`run_optimize` searches it with Optuna's
TPE sampler (the default) or pymoo's NSGA-II / NSGA-III, a generation of designs at a time
evaluated in parallel on the sweep engine's Dask cluster and stored as Parquet, seeded and
resumable. ``tendrilsim.optimize(...)`` is
:func:`run_optimize`. See ``docs/design.md`` (Optimisation).

Needs the ``optimize`` extra (``pip install 'tendrilsim[optimize]'``: Optuna, pymoo and the
sweep engine); reading and checking optimisation files does not.
"""

from __future__ import annotations

import sys
import types
from typing import Any

from tendrilsim.optimize._margins import OptimizeResult
from tendrilsim.optimize._run import run_optimize
from tendrilsim.optimize._spec import (
    Constraint,
    Objective,
    OptimizeSpec,
    is_optimize_file,
    load_optimize,
    optimize_from_dict,
)

__all__ = [
    "Constraint",
    "Objective",
    "OptimizeResult",
    "OptimizeSpec",
    "is_optimize_file",
    "load_optimize",
    "optimize_from_dict",
    "run_optimize",
]


class _CallableModule(types.ModuleType):
    """Lets ``tendrilsim.optimize(...)`` call :func:`run_optimize` while staying a package."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return run_optimize(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
