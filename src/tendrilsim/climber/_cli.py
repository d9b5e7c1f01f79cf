"""The climber's pieces of ``tendrilsim run`` and ``tendrilsim validate``: loading, and the
summary as text. The CLI modules use these when the file has a ``[climber]`` table."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from tendrilsim.climber._scenario import ClimberScenario, load_climber_scenario

__all__ = ["format_climber_summary", "load_checked"]


def load_checked(path: str | Path) -> ClimberScenario:
    """Load a climber scenario and check its budgets (everything checkable before the climb).

    Every tendril's run is checked as a tendril scenario's (``tendrilsim.limits``), with all the
    supports; the climb keeps every tendril's result, so ``max_nodes`` of them must fit in the
    memory budget too.
    """
    from tendrilsim.climber._result import HISTORY_BYTES
    from tendrilsim.errors import InputError
    from tendrilsim.limits import MEMORY_BUDGET, check_budget

    sc = load_climber_scenario(path)
    worst = 0.0
    for k in sorted({1, *sc.overrides}):
        tendril = sc.tendril_of(k).model_copy(update={"support": list(sc.support)})
        where = f"{path}: node {k}'s tendril" if k in sc.overrides else f"{path}: the tendril"
        # one run's estimate includes the interpreter and its libraries (50 MB), once
        worst = max(worst, check_budget(tendril, source=where)["memory"] - 50e6)
    need = worst * sc.climber.max_nodes + HISTORY_BYTES + 50e6
    if need > MEMORY_BUDGET:
        raise InputError(
            f"{path}: the climb would keep up to {sc.climber.max_nodes} tendril results of about "
            f"{worst / 1e6:.3g} MB each ({need / 1e9:.3g} GB with the views' history), more than "
            "the "
            f"{MEMORY_BUDGET / 1e9:g} GB budget; reduce climber.max_nodes, "
            "output.samples_per_period or circumnutation.max_periods"
        )
    return sc


def format_climber_summary(summary: dict[str, Any]) -> str:
    """A readable summary with units (mm, s, mm/s, N)."""
    mm = 1e3
    st = summary["stem"]
    lim = st["free_length_limit"]
    lines = [
        f"scenario      {summary['scenario']}  (climber: growth {summary['growth_rate'] * mm:.4g} "
        f"mm/s, a node every {summary['node_spacing'] * mm:.4g} mm, free-length limit "
        + ("none" if lim is None else f"{lim * mm:.4g} mm")
        + ")",
        f"outcome       {summary['outcome']}: {summary['outcome_meaning']}",
    ]
    if summary.get("reason"):
        lines.append(f"              {summary['reason']}")
    lines.append(
        f"height        top {summary['top_height'] * mm:.4g} mm, highest anchor "
        f"{summary['anchor_height'] * mm:.4g} mm at t = {summary['duration']:.2f} s"
    )
    lines.append(
        f"gained        {summary['height_gained'] * mm:.4g} mm (the stem's top; it grew "
        f"{summary['growth'] * mm:.4g} mm)"
    )
    v = summary.get("mean_speed")
    va = summary.get("anchor_speed")
    lines.append(
        "speed         "
        + ("-" if v is None else f"{v * mm:.4g} mm/s (top)")
        + ("" if va is None else f", {va * mm:.4g} mm/s (highest anchor)")
    )
    lines.append(
        f"tendrils      {summary['tendrils']}: {len(summary['anchors'])} anchored, "
        f"{len(summary['lost'])} lost"
        + (
            " (" + ", ".join(f"{n} {k}" for k, n in summary["lost_by_reason"].items()) + ")"
            if summary["lost"]
            else ""
        )
    )
    lines.append("node  anchored at  support        turns   pull (mm)  height (mm)")
    for a in summary["anchors"]:
        name = a["support_name"] or f"#{a['support']}"
        turns = "-" if a["turns"] is None else f"{a['turns']:.3f}"
        lines.append(
            f"{a['node']:>4}  {a['time']:>9.2f} s  {name:<12} {turns:>7}   {a['pull'] * mm:>9.3f}"
            f"  {a['point'][2] * mm:>11.2f}"
        )
    for x in summary["lost"]:
        lines.append(f"{x['node']:>4}  lost at {x['time']:.2f} s: {x['reason']}")
    if summary.get("run_time") is not None and math.isfinite(summary["run_time"]):
        lines.append(f"run time      {summary['run_time']:.3f} s")
    return "\n".join(lines)
