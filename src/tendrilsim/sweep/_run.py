"""What a worker does: apply a row's overrides to the raw scenario, validate it, simulate it.

The base scenario is validated once per worker; a row validates only the tables its overrides
change (:func:`tendrilsim.scenario.scenario_from_edit`: the same scenario and the same error
messages as :func:`tendrilsim.scenario.scenario_from_dict`, for about two thirds of the work
with the paper's case 1). Then :func:`tendrilsim.simulate` and the result's summary. Only
plain Python values cross the wire, so that any Dask worker with tendrilsim installed can run
a batch.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

from tendrilsim.sweep._spec import FieldPath, set_path

__all__ = [
    "CLIMBER_COLUMNS",
    "CLIMBER_UNITS",
    "RESULT_COLUMNS",
    "RESULT_UNITS",
    "Rows",
    "climber_row",
    "cpu_seconds",
    "is_climber",
    "result_columns",
    "result_row",
    "result_units",
    "run_batch",
    "warm_up",
]

#: the result columns of the table, after the axes and before ``scenario``
RESULT_COLUMNS = (
    "outcome",
    "coils",
    "first_contact_arclength",
    "wrapped_length",
    "pull_distance",
    "error",
    "run_time",
)
#: their units
RESULT_UNITS = {
    "outcome": "",
    "coils": "turns",
    "first_contact_arclength": "m",
    "wrapped_length": "m",
    "pull_distance": "m",
    "error": "",
    "run_time": "s",
}

#: the result columns of a climber sweep (a base scenario with a ``[climber]`` table)
CLIMBER_COLUMNS = (
    "outcome",
    "mean_speed",
    "anchor_speed",
    "top_height",
    "anchor_height",
    "anchors",
    "lost",
    "duration",
    "error",
    "run_time",
)
CLIMBER_UNITS = {
    "outcome": "",
    "mean_speed": "m/s",
    "anchor_speed": "m/s",
    "top_height": "m",
    "anchor_height": "m",
    "anchors": "1 (tendrils anchored)",
    "lost": "1 (tendrils lost)",
    "duration": "s",
    "error": "",
    "run_time": "s",
}


def is_climber(prepared: dict[str, Any]) -> bool:
    """Whether a sweep's base scenario is a climber (it has a ``[climber]`` table)."""
    return isinstance(prepared, dict) and "climber" in prepared


def result_columns(prepared: dict[str, Any]) -> tuple[str, ...]:
    """The result columns of a sweep over ``prepared`` (tendril, climber or robot)."""
    from tendrilsim.sweep._robot import ROBOT_COLUMNS, is_robot_data

    if is_robot_data(prepared):
        return (*ROBOT_COLUMNS, "error", "run_time")
    return CLIMBER_COLUMNS if is_climber(prepared) else RESULT_COLUMNS


def result_units(prepared: dict[str, Any]) -> dict[str, str]:
    """Their units."""
    from tendrilsim.sweep._robot import ROBOT_UNITS, is_robot_data

    if is_robot_data(prepared):
        return {**ROBOT_UNITS, "error": "", "run_time": "s"}
    return CLIMBER_UNITS if is_climber(prepared) else RESULT_UNITS


def climber_row(summary: dict[str, Any]) -> dict[str, Any]:
    """The climber table's result columns from a climb's ``summary`` (NaN: no value)."""
    return {
        "outcome": str(summary["outcome"]),
        "mean_speed": _num(summary.get("mean_speed")),
        "anchor_speed": _num(summary.get("anchor_speed")),
        "top_height": _num(summary.get("top_height")),
        "anchor_height": _num(summary.get("anchor_height")),
        "anchors": float(len(summary["anchors"])),
        "lost": float(len(summary["lost"])),
        "duration": _num(summary.get("duration")),
        "error": None,
    }


def _run_climber(raw: dict[str, Any], index: int) -> dict[str, Any]:
    from tendrilsim.climber import climber_scenario_from_dict, simulate_climber
    from tendrilsim.errors import InputError

    try:
        sc = climber_scenario_from_dict(raw, f"scenario {index}")
    except InputError as exc:
        return _failed("; ".join(exc.problems), CLIMBER_COLUMNS)
    try:
        return climber_row(simulate_climber(sc).summary)
    except Exception as exc:  # a simulator failure must not lose the rest of the sweep
        return _failed(
            f"scenario {index}: simulation failed: {type(exc).__name__}: {exc}", CLIMBER_COLUMNS
        )


Batch = list[tuple[int, list[tuple[FieldPath | None, Any]]]]


@dataclass(frozen=True, slots=True)
class Rows:
    """A task's rows ``[(index, overrides), ...]`` in a box that Dask does not open.

    Dask walks every list and tuple given to a task, looking for futures in them: for a batch
    of rows, about 0.1 ms per scenario under a profiler, in the sweep's own process, which
    shares the cores with the workers.
    """

    batch: Batch


def _num(v: Any) -> float:
    return math.nan if v is None else float(v)


def result_row(summary: dict[str, Any]) -> dict[str, Any]:
    """The table's result columns from a run's ``summary`` (NaN where the run has no value).

    ``pull_distance`` is the free-coiling pull actually performed (NaN when there was none).
    """
    fc = summary.get("first_contact") or {}
    free = summary.get("free_coiling") or {}
    return {
        "outcome": str(summary["outcome"]),
        "coils": _num(summary.get("coils")),
        "first_contact_arclength": _num(fc.get("arclength")),
        "wrapped_length": _num(summary.get("wrapped_length")),
        "pull_distance": _num(free.get("pull_distance")) if free.get("done") else math.nan,
        "error": None,
    }


def _failed(message: str, columns: tuple[str, ...] = RESULT_COLUMNS) -> dict[str, Any]:
    row: dict[str, Any] = {c: math.nan for c in columns if c != "run_time"}
    row["outcome"] = None
    row["error"] = message
    return row


#: the last base scenario this process validated: (raw, validated); a sweep's tasks all get the
#: same raw object (scattered once to each worker)
_base: tuple[dict[str, Any], Any] | None = None


def base_scenario(prepared: dict[str, Any]) -> Any:
    """``scenario_from_dict(prepared)``, validated once per ``prepared`` object (None if invalid:
    a sweep's base never is)."""
    global _base
    from tendrilsim.errors import InputError
    from tendrilsim.scenario import scenario_from_dict

    if _base is None or _base[0] is not prepared:
        try:
            _base = (prepared, scenario_from_dict(prepared))
        except InputError:
            _base = (prepared, None)
    return _base[1]


def run_robot_one(
    prepared: dict[str, Any], index: int, overrides: list[tuple[Any, Any]]
) -> dict[str, Any]:
    """:func:`run_one` of a robot scenario: validate, :func:`tendrilsim.robot.simulate_robot`."""
    from tendrilsim.errors import InputError
    from tendrilsim.robot import simulate_robot
    from tendrilsim.sweep._robot import robot_failed, robot_result_row, robot_validate

    t0 = time.perf_counter()
    raw = prepared
    bad = [v for p, v in overrides if p is None]
    if bad:
        row = robot_failed("; ".join(bad))
    else:
        try:
            for path, value in overrides:
                raw = set_path(raw, path, value)
            sc = robot_validate(raw, f"scenario {index}")
        except InputError as exc:
            row = robot_failed("; ".join(exc.problems))
        except (KeyError, IndexError, TypeError) as exc:  # a path through a missing list item
            row = robot_failed(f"scenario {index}: cannot set the field: {exc}")
        else:
            try:
                row = robot_result_row(simulate_robot(sc).summary)
                if math.isnan(row["temperature_limit"]):
                    row["temperature_limit"] = temperature_limit(sc)
            except InputError as exc:  # e.g. a chain that starts inside the support
                row = robot_failed("; ".join(exc.problems))
            except Exception as exc:  # a simulator failure must not lose the rest of the sweep
                row = robot_failed(
                    f"scenario {index}: simulation failed: {type(exc).__name__}: {exc}"
                )
    row["run_time"] = time.perf_counter() - t0
    return row


def temperature_limit(sc: Any) -> float:
    """The lowest documented safe temperature of a robot scenario's spring alloys, K (NaN if
    none of them documents one, or the actuators are ideal)."""
    limits = []
    for m in sc.robot.modules:
        act = m.actuator
        wire = getattr(act, "wire", None) if getattr(act, "model", "sma") == "sma" else None
        t = getattr(getattr(wire, "material", None), "max_temperature", None)
        if t is not None:
            limits.append(float(t))
    return min(limits) if limits else math.nan


def run_one(
    prepared: dict[str, Any], index: int, overrides: list[tuple[Any, Any]]
) -> dict[str, Any]:
    """Validate and simulate one scenario; an invalid one gives its error message instead."""
    from tendrilsim.sweep._robot import is_robot_data

    if is_robot_data(prepared):
        return run_robot_one(prepared, index, overrides)
    from tendrilsim.behaviour.simulator import simulate
    from tendrilsim.errors import InputError
    from tendrilsim.scenario import scenario_from_edit

    t0 = time.perf_counter()
    raw = prepared
    bad = [v for p, v in overrides if p is None]
    if bad:
        row = _failed("; ".join(bad), result_columns(prepared))
    elif is_climber(prepared):
        for path, value in overrides:
            raw = set_path(raw, path, value)
        row = _run_climber(raw, index)
    else:
        for path, value in overrides:
            raw = set_path(raw, path, value)
        try:
            sc = scenario_from_edit(raw, f"scenario {index}", prepared, base_scenario(prepared))
        except InputError as exc:
            row = _failed("; ".join(exc.problems))
        else:
            try:
                row = result_row(simulate(sc).summary)
            except Exception as exc:  # a simulator failure must not lose the rest of the sweep
                row = _failed(f"scenario {index}: simulation failed: {type(exc).__name__}: {exc}")
    row["run_time"] = time.perf_counter() - t0
    return row


def run_batch(
    prepared: dict[str, Any], batch: Batch | Rows, version: str | None = None
) -> dict[str, list[Any]]:
    """Run a batch of rows ``[(index, overrides), ...]`` (or :class:`Rows` of them); return the
    result columns as lists.

    With ``version``, refuse to run under another tendrilsim version (a worker that joined the
    cluster after the start was not checked).
    """
    import tendrilsim

    if version is not None and tendrilsim.__version__ != version:
        raise RuntimeError(
            f"this worker runs tendrilsim {tendrilsim.__version__}, the sweep {version}"
        )
    columns = result_columns(prepared)
    out: dict[str, list[Any]] = {c: [] for c in ("scenario", *columns)}
    for index, overrides in batch.batch if isinstance(batch, Rows) else batch:
        row = run_one(prepared, index, overrides)
        out["scenario"].append(index)
        for c in columns:
            out[c].append(row[c])
    return out


def cpu_seconds() -> float:
    """CPU time (user + system) of this process so far, s."""
    return time.process_time()


def warm_up(prepared: dict[str, Any]) -> dict[str, Any]:
    """Import tendrilsim and run the base scenario once (numba loads or compiles its kernels).

    Returns the worker's tendrilsim version, process id and the time it took (s).
    """
    import os

    import tendrilsim

    t0 = time.perf_counter()
    from tendrilsim.sweep._robot import is_robot_data, robot_validate

    if is_robot_data(prepared):
        # validation and the simulator's set-up (a robot run may take seconds: not run here)
        from tendrilsim.robot import RobotSimulator

        RobotSimulator(robot_validate(prepared, "scenario"))
    else:
        run_one(prepared, -1, [])
    return {
        "version": tendrilsim.__version__,
        "pid": os.getpid(),
        "seconds": time.perf_counter() - t0,
        "cpu": cpu_seconds(),
    }
