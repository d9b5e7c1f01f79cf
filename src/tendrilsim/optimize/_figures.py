"""Figures of an optimisation: the front, each objective against each variable, the margins."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim.optimize._spec import OptimizeSpec

__all__ = ["figures", "save_figures"]


def figures(spec: OptimizeSpec, designs: Any, front: Any) -> dict[str, Any]:
    """The matplotlib figures: ``front``, ``objectives``, ``margins`` (name -> Figure)."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "cairo"):
        matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    feas = designs["feasible"].to_numpy(bool)
    out: dict[str, Any] = {}
    objs = spec.objectives

    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    ax = fig.add_subplot()
    if len(objs) >= 2:
        x, y = objs[0].column, objs[1].column
        ax.scatter(designs.loc[~feas, x], designs.loc[~feas, y], s=12, c="0.75",
                   label=f"infeasible ({int((~feas).sum())})")  # fmt: skip
        ax.scatter(designs.loc[feas, x], designs.loc[feas, y], s=16, c="C0",
                   label=f"feasible ({int(feas.sum())})")  # fmt: skip
        if len(front):
            f = front.sort_values(x)
            ax.plot(f[x], f[y], "o-", c="C3", label=f"front ({len(front)})")
        ax.set_xlabel(objs[0].label)
        ax.set_ylabel(objs[1].label)
    else:
        x = objs[0].column
        ax.scatter(designs.loc[~feas, "design"], designs.loc[~feas, x], s=12, c="0.75",
                   label=f"infeasible ({int((~feas).sum())})")  # fmt: skip
        ax.scatter(designs.loc[feas, "design"], designs.loc[feas, x], s=16, c="C0",
                   label=f"feasible ({int(feas.sum())})")  # fmt: skip
        if len(front):
            ax.scatter(front["design"], front[x], s=40, c="C3", marker="*", label="best")
        ax.set_xlabel("design (evaluation order)")
        ax.set_ylabel(objs[0].label)
    ax.set_title(f"{spec.name}: {'front' if len(objs) >= 2 else 'objective'}")
    ax.legend(fontsize=8)
    out["front"] = fig

    axes = spec.design.axes
    fig = Figure(figsize=(3.2 * len(axes), 2.6 * len(objs)), layout="constrained")
    grid = fig.subplots(len(objs), len(axes), squeeze=False)
    for i, o in enumerate(objs):
        for j, a in enumerate(axes):
            ax = grid[i][j]
            xs = designs[a.column]
            if a.kind == "categorical":
                cats = sorted({str(v) for v in xs})
                xs = np.array([cats.index(str(v)) for v in xs])
                ax.set_xticks(range(len(cats)), cats, rotation=30, fontsize=7)
            ax.scatter(np.asarray(xs)[~feas], designs[o.column][~feas], s=8, c="0.75")
            ax.scatter(np.asarray(xs)[feas], designs[o.column][feas], s=10, c="C0")
            if a.log:
                ax.set_xscale("log")
            if i == len(objs) - 1:
                ax.set_xlabel(f"{a.column}" + (f" ({a.unit})" if a.unit else ""), fontsize=8)
            if j == 0:
                ax.set_ylabel(o.label, fontsize=8)
    fig.suptitle("objectives against the variables (grey: infeasible)", fontsize=9)
    out["objectives"] = fig

    cons = [*spec.constraints]
    n = len(cons) + 1
    fig = Figure(figsize=(6.4, 1.6 + 1.2 * n), layout="constrained")
    grid = fig.subplots(n, 1, squeeze=False, sharex=True)
    labels = [c.label for c in cons] + ["valid, every objective defined"]
    for j in range(n):
        ax = grid[j][0]
        g = designs[f"margin.{j}"] if j < len(cons) else (~designs["valid"]).astype(float)
        ax.axhspan(min(float(np.nanmin(g)), 0.0) - 0.05, 0.0, color="C2", alpha=0.15, lw=0)
        ax.axhline(0.0, c="C2", lw=0.8)
        ax.scatter(designs["design"], g, s=8, c=np.where(g <= 0, "C0", "C3"))
        ax.set_ylabel("margin", fontsize=8)
        ax.set_title(labels[j], fontsize=8)
    grid[-1][0].set_xlabel("design (evaluation order); <= 0 (green) holds")
    out["margins"] = fig
    return out


def save_figures(spec: OptimizeSpec, designs: Any, front: Any, folder: Path) -> list[Path]:
    """Write the figures as PNG into ``folder``; return the paths."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figures(spec, designs, front).items():
        p = folder / f"{name}.png"
        tmp = folder / f".{name}.png.tmp"
        fig.savefig(tmp, dpi=120, format="png")
        tmp.replace(p)
        paths.append(p)
    return paths
