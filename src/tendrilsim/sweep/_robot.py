"""Sweeps whose base is a robot scenario (a ``[robot]`` section, ``docs/robot.md``).

The sweep file is the same; only three things differ from a tendril sweep:

- **Which fields exist.** A tendril scenario's field tree is its validated model. A robot
  scenario's file layout (``robot.module.actuator.wire_diameter``, ``robot.controller.on_time``)
  is not its SI model's (a module holds an ``SMAWire``), so the tree is built here: every
  field the base file writes, with the defaults of ``[robot]``, its ``module`` (or each of a
  ``[[robot.module]]`` list), ``actuator``, ``sensors`` and ``controller``, and the shared
  tables (``circumnutation``, ``support``, ``output``, ``world`` where the robot reads it) from
  their validated models, all in SI. A path that is not in the tree is asked of the validator
  itself: the base with the axis's first value at that path is validated, and the path exists
  unless the validator calls it an unknown field. So a field a later version of the robot
  scenario adds can be swept with no change here.
- **Validation.** Each row is :func:`tendrilsim.robot.robot_scenario_from_dict` of the base
  with its overrides (plain numbers are SI, as in a tendril sweep); the base file itself is
  validated as ``tendrilsim run`` does (units required).
- **The columns.** :data:`ROBOT_COLUMNS`: the outcome and the robot summary's key numbers
  (wrap angle, energy, time to grasp, ...), each read from the summary where it is (NaN where
  the run has none).
"""

from __future__ import annotations

import copy
import itertools
import math
import re
from typing import Any

from tendrilsim.errors import InputError

__all__ = [
    "ROBOT_COLUMNS",
    "ROBOT_UNITS",
    "is_robot_data",
    "robot_failed",
    "robot_field_tree",
    "robot_prepared",
    "robot_result_row",
    "robot_validate",
    "unknown_to_validator",
]

#: result column -> (where it is in the robot summary, unit); the first path present is used.
#: The force columns read the fields of the torque-balance hinge (issue 18) where a run has
#: them (``totals.largest_torque_demanded``, ``totals.holdable_payload``); they stay NaN for the
#: kinematic hinge. Without a total, ``peak_temperature``, ``peak_spring_stress`` and
#: ``peak_contact_force`` are the largest and ``torque_margin`` the smallest of the modules' own
#: (``per_module[*]``, one value or one per hinge). ``underpowered_module`` and
#: ``torque_deficit`` (how much torque the hinge lacks) are read from an ``underpowered`` run's
#: reason ("module 4 cannot turn its hinge ...: short by 0.012 N m", "module 4's hinge cannot
#: hold the chain ... (short by 5.3 N m)"), which is where the robot summary states them, or
#: from its ``underpowered`` event.
ROBOT_COLUMNS: dict[str, tuple[tuple[tuple[str, ...], ...], str]] = {
    "outcome": ((("outcome",),), ""),
    "wrap_angle": ((("wrap_angle",),), "rad"),
    "energy": ((("totals", "energy"),), "J"),
    "time_to_grasp": ((("totals", "time_to_grasp"),), "s"),
    "time_to_grasp_from_contact": ((("totals", "time_to_grasp_from_contact"),), "s"),
    "first_contact_module": ((("first_contact", "module"),), ""),
    "first_contact_arclength": ((("first_contact", "arclength"),), "m"),
    "heating_time": ((("totals", "heating_time"),), "s"),
    "peak_supply_current": ((("totals", "peak_supply_current"),), "A"),
    "peak_temperature": ((("totals", "peak_temperature"),), "K"),
    "torque_margin": ((("totals", "torque_margin"),), "N*m"),
    "max_torque": ((("totals", "largest_torque_demanded"),), "N*m"),
    "payload_capacity": ((("totals", "holdable_payload"),), "kg"),
    "peak_spring_stress": ((("totals", "peak_spring_stress"),), "Pa"),
    "peak_contact_force": ((("totals", "peak_contact_force"),), "N"),
    "underpowered_module": ((("underpowered", "module"),), ""),
    "torque_deficit": ((("underpowered", "short_by"),), "N*m"),
    "duration": ((("duration",),), "s"),
    "mass": ((("mass",),), "kg"),
    "allowed_stress": ((("totals", "allowed_stress"),), "Pa"),
    "temperature_limit": ((("totals", "temperature_limit"),), "K"),
    "hold_force": ((("grasp", "hold_force"),), "N"),
}
ROBOT_UNITS = {c: u for c, (_, u) in ROBOT_COLUMNS.items()}
#: the module and the missing torque in an ``underpowered`` reason (robot/_result.py)
_SHORT = re.compile(r"^module (\d+)\b.*?\bshort by ([-+0-9.eE]+) N m")


def is_robot_data(data: dict[str, Any]) -> bool:
    """Whether a parsed scenario is a robot scenario (it has a ``[robot]`` table)."""
    return isinstance(data, dict) and "robot" in data


def robot_validate(data: dict[str, Any], source: str, *, file: bool = False) -> Any:
    """:func:`tendrilsim.robot.robot_scenario_from_dict` (``file``: units required, as a file)."""
    from tendrilsim.robot import robot_scenario_from_dict

    return robot_scenario_from_dict(data, source, units_required=file)


def _si_leaf(value: Any) -> Any:
    """A value as written, in the tree's terms: a quantity string becomes its SI float."""
    from tendrilsim.units import dimension_of, to_si

    if isinstance(value, str):
        try:
            dim = dimension_of(value)
        except InputError:
            return value  # a word: 'timer', 'basal', 'none'
        if dim is not None:
            return to_si(value, dim, "")
        try:
            return float(value)
        except ValueError:  # pragma: no cover - dimension_of took it for a plain number
            return value
    if isinstance(value, dict):
        return {k: _si_leaf(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_si_leaf(v) for v in value]
    return value


def _merge(tree: Any, written: Any) -> Any:
    """``tree`` with the values of ``written`` put over it (tables merged key by key)."""
    if isinstance(tree, dict) and isinstance(written, dict):
        out = dict(tree)
        for k, v in written.items():
            out[k] = _merge(tree.get(k), v)
        return out
    if isinstance(tree, list) and isinstance(written, list) and len(tree) == len(written):
        return [_merge(a, b) for a, b in zip(tree, written, strict=True)]
    return copy.deepcopy(written)


def _module_tree(m: Any) -> dict[str, Any]:
    a = m.actuator
    mat = a.wire.material
    return {
        "length": m.length, "hinge": m.hinge, "width": m.width, "mass": m.mass, "dof": m.dof,
        "limit_angle": m.limit_angle, "lever_arm": m.lever_arm,
        "actuator": {
            "model": a.model, "preset": a.preset, "wire_diameter": a.wire.diameter,
            "active_length": a.active_length, "mounted_length": a.mounted_length,
            "austenite_start": mat.austenite_start, "austenite_finish": mat.austenite_finish,
            "martensite_start": mat.martensite_start,
            "martensite_finish": mat.martensite_finish, "current": a.current, "rate": a.rate,
            "h": a.h, "emissivity": a.emissivity,
        },
        "sensors": {"span": m.sensors.span, "threshold": m.sensors.threshold},
    }  # fmt: skip


def robot_prepared(base: dict[str, Any]) -> dict[str, Any]:
    """A copy of the base scenario as a sweep edits it: ``controller = "timer"`` as a table."""
    out = copy.deepcopy(base)
    rob = out.get("robot")
    if isinstance(rob, dict) and isinstance(rob.get("controller"), str):
        rob["controller"] = {"name": rob["controller"]}
    return out


def robot_field_tree(base: dict[str, Any], source: str) -> dict[str, Any]:
    """The field tree of a robot scenario: every field a sweep axis can set, SI values.

    Raises
    ------
    InputError
        If the base scenario is invalid (as a scenario file).
    """
    sc = robot_validate(base, source, file=True)
    rb = sc.robot
    raw_robot = base.get("robot", {})
    mods = rb.modules
    if isinstance(raw_robot.get("module"), list):
        module: Any = [_module_tree(m) for m in mods]
    else:
        module = _module_tree(mods[0])
    robot = {
        "modules": len(mods), "control_period": rb.control_period, "duration": rb.duration,
        "tail": rb.tail, "ambient": rb.ambient, "min_free_length": rb.min_free_length,
        "max_support_diameter": rb.max_support_diameter, "grasp_wrap": rb.grasp_wrap,
        "supply_current": rb.supply_current,
        "controller": {"name": rb.controller, **rb.controller_params},
        "module": module,
    }  # fmt: skip
    tree: dict[str, Any] = {"name": sc.name, "robot": robot}
    for key in ("circumnutation", "output", "world"):
        part = getattr(sc, key, None)
        if part is not None and hasattr(part, "model_dump"):
            tree[key] = part.model_dump()
    tree["support"] = [s.model_dump() for s in sc.support]
    return _merge(_as_lists(tree), _si_leaf(robot_prepared(base)))


def _as_lists(value: Any) -> Any:
    """Tuples of a model dump (a vector such as ``world.gravity``) as lists, as TOML has them."""
    if isinstance(value, dict):
        return {k: _as_lists(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_as_lists(v) for v in value]
    return value


def unknown_to_validator(prepared: dict[str, Any], parts: tuple[Any, ...], value: Any) -> str:
    """Whether the robot validator knows the field at ``parts``: '' if it does, else its word.

    The base (valid) is validated with ``value`` at ``parts`` (the containers on the way
    created empty); any other complaint (the value out of range) still means the field exists.
    """
    obj: Any = copy.deepcopy(prepared)
    root = obj
    for p, nxt in itertools.pairwise(parts):
        if isinstance(obj, dict):
            if p not in obj:
                obj[p] = {} if isinstance(nxt, str) else []
            obj = obj[p]
        elif isinstance(obj, list) and isinstance(p, int) and p < len(obj):
            obj = obj[p]
        else:
            return "it is not a table or a list there"
    if isinstance(obj, dict):
        obj[parts[-1]] = value
    elif isinstance(obj, list) and isinstance(parts[-1], int) and parts[-1] < len(obj):
        obj[parts[-1]] = value
    else:
        return "it is not a table or a list there"
    try:
        robot_validate(root, "scenario")
    except InputError as exc:
        unknown = [p for p in exc.problems if "unknown field" in p or "unknown key" in p]
        if unknown:
            return unknown[0].removeprefix("scenario: ")
    return ""


def _find(summary: dict[str, Any], path: tuple[str, ...]) -> tuple[bool, Any]:
    obj: Any = summary
    for p in path:
        if not isinstance(obj, dict) or p not in obj:
            return False, None
        obj = obj[p]
    return True, obj


def _flat(v: Any) -> list[Any]:
    """A per-module value as a list (one per hinge, or the value alone)."""
    return list(v) if isinstance(v, (list, tuple)) else [v]


def _number(v: Any) -> float:
    if v is None or isinstance(v, (dict, list, str)):
        return math.nan
    return float(v)


def robot_result_row(summary: dict[str, Any]) -> dict[str, Any]:
    """The table's result columns from a robot run's ``summary`` (NaN where it has no value)."""
    row: dict[str, Any] = {}
    for col, (paths, _) in ROBOT_COLUMNS.items():
        value: Any = None
        for path in paths:
            found, value = _find(summary, path)
            if found:
                break
        row[col] = str(value) if col == "outcome" else _number(value)
    # totals a summary does not give: the extreme of its per-module values
    picks = (
        ("peak_temperature", max), ("torque_margin", min), ("peak_spring_stress", max),
        ("peak_contact_force", max), ("allowed_stress", min),
    )  # fmt: skip
    for col, pick in picks:
        if math.isnan(row[col]):
            vals = [_number(v) for m in summary.get("per_module", []) for v in _flat(m.get(col))]
            vals = [v for v in vals if not math.isnan(v)]
            row[col] = pick(vals) if vals else math.nan
    if summary.get("outcome") == "underpowered" and isinstance(summary.get("reason"), str):
        m = _SHORT.search(summary["reason"])
        if m is not None:
            if math.isnan(row["underpowered_module"]):
                row["underpowered_module"] = float(m.group(1))
            if math.isnan(row["torque_deficit"]):
                row["torque_deficit"] = float(m.group(2))
    if math.isnan(row["underpowered_module"]):
        for ev in summary.get("events", []):
            if isinstance(ev, dict) and ev.get("kind") == "underpowered" and "module" in ev:
                row["underpowered_module"] = _number(ev["module"])
                break
    row["error"] = None
    return row


def robot_failed(message: str) -> dict[str, Any]:
    """The row of a robot scenario that is invalid or failed."""
    row: dict[str, Any] = {c: math.nan for c in ROBOT_COLUMNS}
    row["outcome"] = None
    row["error"] = message
    return row
