"""The numbers the optimiser gets from the runs (margins, objectives) and the result type.

Shared by the loop (:mod:`tendrilsim.optimize._run`) and the report
(:mod:`tendrilsim.optimize._report`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.optimize._spec import OptimizeSpec
from tendrilsim.sweep._design import Design, Row

__all__ = ["MISSING", "NO_VALUE", "OptimizeResult", "design_rows", "margins"]

#: the margin of a run that has no value for a constraint (invalid, or the quantity not
#: reported): as far from feasible as a bound missed by its own size
MISSING = 1.0
#: a finite stand-in for an objective that has no value (the design is infeasible anyway)
NO_VALUE = 1e30


@dataclass
class OptimizeResult:
    """What :func:`run_optimize` returns.

    Attributes
    ----------
    runs : pandas.DataFrame
        Every run (design x scene): variables in SI, scene columns, results, ``generation``,
        ``design``, ``scene_index``, ``scenario``.
    designs : pandas.DataFrame
        One row per design: variables, the worst value over the scenes of each objective and
        constrained column, each constraint's margin (``margin.<i>``; <= 0 holds), ``feasible``.
    front : pandas.DataFrame
        The feasible designs no other feasible design dominates (empty if none is feasible).
    summary : dict
        What ``_optimize.json`` holds (counts, the best designs, the binding constraint).
    out : Path or None
        The folder.
    """

    runs: Any
    designs: Any
    front: Any
    summary: dict[str, Any]
    out: Path | None = None
    files: list[Path] = field(default_factory=list)


def design_rows(spec: OptimizeSpec, X: NDArray[np.float64], start: int) -> list[Row]:
    """The runs of the designs ``X`` (unit cube, (n, d)): design-major, then scene; indices
    from ``start``."""
    design = Design(spec.design)
    scenes = (
        [Row(0, {}, [])] if spec.scenes is None else Design(spec.scenes).rows(0, spec.scenes.count)
    )
    out = []
    k = start
    for x in X:
        dr = design.row_at(k, x)
        for sr in scenes:
            out.append(Row(k, {**dr.columns, **sr.columns}, [*dr.overrides, *sr.overrides]))
            k += 1
    return out


def margins(spec: OptimizeSpec, runs: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(F, G) of the designs of ``runs`` (a table of n x scenes rows, design-major).

    F (n, objectives): each objective's worst value over the scenes, as pymoo minimises it
    (negated for ``maximize``; :data:`NO_VALUE` where a scene has none). G (n, constraints + 1):
    each constraint's relative margin, worst over the scenes (<= 0 holds: ``(value - max) /
    |max|``, ``(min - value) / |min|``, 0 or 1 for an outcome), then 0 if every run is valid
    and has every objective, else 1.
    """
    k = spec.n_scenes
    n = len(runs) // k
    F = np.empty((n, len(spec.objectives)))
    G = np.empty((n, len(spec.constraints) + 1))
    err = runs["error"].notna().to_numpy().reshape(n, k)
    for j, o in enumerate(spec.objectives):
        v = runs[o.column].to_numpy(dtype=float).reshape(n, k)
        worst = v.max(axis=1) if o.sense == "minimize" else v.min(axis=1)
        worst = np.where(np.isnan(v).any(axis=1), np.nan, worst)
        F[:, j] = np.where(np.isnan(worst), NO_VALUE, worst if o.sense == "minimize" else -worst)
    for j, c in enumerate(spec.constraints):
        if c.kind == "in":
            vals = runs[c.column].to_numpy(dtype=object).reshape(n, k)
            g = np.array([[0.0 if v in c.allowed else 1.0 for v in row] for row in vals])
        else:
            v = runs[c.column].to_numpy(dtype=float).reshape(n, k)
            if c.limit_column is not None:
                lim = runs[c.limit_column].to_numpy(dtype=float).reshape(n, k)
                scale = np.where(np.isfinite(lim) & (lim != 0), np.abs(lim), 1.0)
            else:
                lim = np.full_like(v, float(c.limit))  # type: ignore[arg-type]
                scale = np.full_like(v, c.scale)
            with np.errstate(invalid="ignore"):
                g = (v - lim) / scale if c.kind == "max" else (lim - v) / scale
            g = np.where(np.isnan(g), MISSING, g)
        G[:, j] = g.max(axis=1)
    undefined = err.any(axis=1) | (F >= NO_VALUE).any(axis=1)
    G[:, -1] = undefined.astype(float)
    return F, G
