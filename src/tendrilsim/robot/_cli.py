"""The robot's pieces of ``tendrilsim run`` and ``tendrilsim validate``: loading with every check
that can be made before a run, and the summary as text.

The CLI modules (:mod:`tendrilsim._cli.run`, :mod:`tendrilsim._cli.validate`) use these when the
file has a ``[robot]`` section.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from tendrilsim.errors import InputError
from tendrilsim.robot._scenario import RobotScenario, engine_problems, load_robot_scenario

__all__ = ["format_robot_summary", "load_checked"]


def load_checked(
    path: str | Path, engine: str | None = None, hinge: str | None = None
) -> RobotScenario:
    """Load a robot scenario and check its start pose (everything checkable before a run).

    ``engine`` and ``hinge`` override ``[robot] engine`` and ``[robot] hinge``
    (``tendrilsim run --engine NAME --hinge NAME``); an unknown name is an :class:`InputError`
    that lists the registered ones.
    """
    from tendrilsim.robot._sim import RobotSimulator
    from tendrilsim.robot.engines import ENGINES, HINGES

    sc = load_robot_scenario(path)
    update: dict[str, Any] = {}
    for flag, value, reg in (("--engine", engine, ENGINES), ("--hinge", hinge, HINGES)):
        if value is None:
            continue
        if value not in reg.names():
            raise InputError(
                f"{flag}: unknown {reg.what} {value!r}; registered: {list(reg.names())}"
            )
        update[flag[2:]] = value
    if update:
        sc = sc.model_copy(update={"robot": sc.robot.model_copy(update=update)})
        rb = sc.robot
        problems = engine_problems(rb.modules, rb.engine, rb.hinge, rb.payload, sc.source)
        if problems:
            flags = " ".join(f"--{k} {v}" for k, v in update.items())
            raise InputError([f"{path}: {where} (with {flags}): {msg}" for where, msg in problems])
    RobotSimulator(sc)  # refuses a chain that starts inside a support
    return sc


def _deg(x: float) -> str:
    return f"{math.degrees(x):.4g} deg"


def _ranges(items: list[int]) -> str:
    """``[0, 1, 2, 3, 20, 21]`` -> ``"0-3, 20-21"``."""
    out: list[str] = []
    start = prev = items[0]
    for k in [*items[1:], None]:
        if k is not None and k == prev + 1:
            prev = k
            continue
        out.append(str(start) if start == prev else f"{start}-{prev}")
        if k is not None:
            start = prev = k
    return ", ".join(out)


def _no_payload(summary: dict[str, Any], g: float) -> str:
    """Why the summary has no holdable payload: the engine's hinges give no margin, or no
    hinge carries a payload's weight."""
    eng, hinge = summary.get("engine", "kinematic"), summary.get("hinge")
    if eng != "kinematic":
        return f"not estimated (the {eng} engine has no quasi-static hinge margins)"
    if hinge != "statics":
        return f"not estimated (the {hinge} hinge has no forces)"
    if g == 0.0:
        return "any (no gravity: a payload weighs nothing)"
    return "any (a payload at the tip loads no hinge: gravity lies along their axes)"


def format_robot_summary(summary: dict[str, Any]) -> str:
    """A readable summary with units (mm, deg, degC, s, J, A)."""
    mm = 1e3
    tot = summary["totals"]
    lines = [
        f"scenario      {summary['scenario']}  (robot: {summary['modules']} {summary['dof']} "
        f"modules, {summary['length'] * mm:.4g} mm, {summary['mass']:.4g} kg; controller "
        f"{summary['controller']['name']})",
        f"outcome       {summary['outcome']}: {summary['outcome_meaning']}",
    ]
    if summary.get("reason"):
        lines.append(f"              {summary['reason']}")
    fc = summary.get("first_contact")
    if fc:
        lines.append(
            f"first contact module {fc['module']} ({fc['element']} element) at "
            f"{fc['arclength'] * mm:.4g} mm of the chain, t = {fc['time']:.3f} s"
        )
    sup = summary.get("support")
    if sup and sup.get("radius") is not None:
        lines.append(
            f"support       {sup['kind']} #{sup['index']}, radius {sup['radius'] * mm:.4g} mm"
        )
    if summary.get("wrap_angle") is not None:
        lines.append(f"wrap          {_deg(summary['wrap_angle'])} about the support axis")
    lines.append("module  touched  heating (s)  peak T    energy   final angle")
    idle = [
        int(m["module"])
        for m in summary["per_module"]
        if m["touched_at"] is None and m["heating_time"] == 0
    ]
    for m in summary["per_module"]:
        if m["touched_at"] is None and m["heating_time"] == 0:
            continue
        touched = "-" if m["touched_at"] is None else f"{m['touched_at']:.2f} s"
        pk = m["peak_temperature"]
        peak = "-" if pk is None else f"{pk - 273.15:.1f} degC"
        ang = ", ".join(_deg(a) for a in m["final_angle"])
        flag = " (at its stop)" if m["saturated"] else ""
        lines.append(
            f"{m['module']:>6}  {touched:>7}  {m['heating_time']:>11.2f}  {peak:>9}  "
            f"{m['energy']:>6.2f} J  {ang}{flag}"
        )
    if idle:
        what = (
            "no module"
            if len(idle) == len(summary["per_module"])
            else f"module{'s' if len(idle) > 1 else ''} {_ranges(idle)}"
        )
        lines.append(f"  ({what}: never touched, never heated)")
    grasp = tot["time_to_grasp"]
    lines.append(
        f"totals        energy {tot['energy']:.4g} J, heating {tot['heating_time']:.4g} s, peak "
        f"supply current {tot['peak_supply_current']:.4g} A"
        + ("" if grasp is None else f", grasped at t = {grasp:.2f} s")
    )
    if "largest_torque_demanded" in tot:
        hold = tot.get("holdable_payload")
        w = summary.get("world", {})
        g = sum(x * x for x in w.get("gravity", [0.0, 0.0, 0.0])) ** 0.5
        eng = summary.get("engine", "kinematic")
        model = f"hinge {summary.get('hinge')}" if eng == "kinematic" else f"engine {eng}"
        lines.append(
            f"forces        {model}, gravity {g:.4g} m/s^2"
            + (f", table mu {w['table']['friction']:g}" if w.get("table") else "")
            + f"; largest torque demanded {tot['largest_torque_demanded']:.4g} N m (module "
            f"{tot['largest_torque_demanded_at']['module']}); payload it could hold "
            + (_no_payload(summary, g) if hold is None else f"{hold:.4g} kg")
        )
        peak = max(summary["per_module"], key=lambda m: m.get("peak_spring_stress", 0.0))
        if peak.get("allowed_stress"):
            lines.append(
                f"              peak spring stress {peak['peak_spring_stress'] / 1e6:.4g} MPa "
                f"(Wahl, module {peak['module']}) against {peak['allowed_stress'] / 1e6:.4g} MPa "
                "allowed"
            )
    est = summary["estimates"]
    lo, hi = est["min_support_radius"], est["max_support_radius"]
    if lo <= hi:
        lines.append(
            f"estimates     support radius about {lo * mm:.4g} to {hi * mm:.4g} mm for this "
            "chain (polygon estimate)"
        )
    else:
        lines.append(
            f"estimates     no support radius fits this chain (polygon estimate): its stops curl "
            f"it no tighter than about {lo * mm:.4g} mm, and the modules after the first contact "
            f"wrap grasp_wrap only about a radius up to {hi * mm:.4g} mm"
        )
    c = summary.get("contacts")
    if isinstance(c, dict) and c.get("peak_module") is not None:
        slip = (
            f"slipped (modules {', '.join(str(j) for j in c['slipping_modules'])}, first at "
            f"t = {c['first_slip_time']:.2f} s)"
            if c.get("slipped")
            else "no contact slipped"
        )
        lines.append(
            f"contacts      peak normal force {c['peak_normal_force']:.4g} N (module "
            f"{c['peak_module']}, t = {c['peak_time']:.2f} s); {slip}"
        )
    for note in summary.get("notes", []):
        lines.append(f"note          {note}")
    lines.append(f"duration      {summary['duration']:.3f} s simulated")
    return "\n".join(lines)
