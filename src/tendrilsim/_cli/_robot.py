"""What the verbs that read a result (``render``, ``view``, ``export``) do with a robot result or a
robot scenario: a robot result folder is told apart by its ``result.npz`` (``kind = "robot"``),
whichever engine wrote it."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

__all__ = ["export_robot_mjcf", "is_robot_result", "is_robot_source"]


def is_robot_result(path: str | Path) -> bool:
    """Whether ``path`` is a folder holding a robot result (``result.npz`` of kind ``robot``)."""
    npz = Path(path) / "result.npz"
    if not npz.is_file():
        return False
    import numpy as np

    try:
        with np.load(npz, allow_pickle=False) as data:
            return "kind" in data.files and str(data["kind"]) == "robot"
    except Exception:  # a damaged file (truncated, a corrupt member): the loaders say what is wrong
        return False


def is_robot_source(path: str | Path) -> bool:
    """A robot result folder or a robot scenario file."""
    p = Path(path)
    if p.is_dir():
        return is_robot_result(p)
    from tendrilsim.robot import is_robot_scenario

    return p.is_file() and is_robot_scenario(p)


def _state_of_result(result: Any, at: str) -> tuple[Any, Any, str, float]:
    """(base, theta, label, time) of a robot result at ``initial``, ``final`` or a time."""
    from tendrilsim.errors import InputError
    from tendrilsim.units import to_si

    if at == "initial":
        k = 0
    elif at == "final":
        k = result.time.shape[0] - 1
    else:
        t = to_si(at, "time", "--at")
        t0, t1 = float(result.time[0]), float(result.time[-1])
        if not (math.isfinite(t) and t0 - 1e-9 <= t <= t1 + 1e-9):
            raise InputError(
                f"--at: {at!r} is outside the run (0 to {t1:.6g} s); give initial, final or a "
                "time in it"
            )
        import numpy as np

        k = int(np.argmin(np.abs(result.time - t)))
    return result.base_transform[k], result.angle[k], at, float(result.time[k])


def export_robot_mjcf(source: str | Path, at: str, out: Path, fmt: str = "mjcf") -> str:
    """Write the MJCF (or, ``fmt="urdf"``, the URDF and its joint values) of a robot scenario (the
    chain straight at the start of its search) or of a robot result (its state ``at``) to
    ``out``; a one-line description of what was written."""
    import numpy as np

    from tendrilsim.errors import InputError
    from tendrilsim.export import joints_path, write_robot_mjcf, write_robot_urdf
    from tendrilsim.robot import load_robot_result, load_robot_scenario, robot_scenario_from_dict

    src = Path(source)
    if src.is_dir():
        result = load_robot_result(src)
        data = result.summary.get("scenario_data")
        if not isinstance(data, dict):
            raise InputError(
                f"{src}: this robot result does not keep its scenario (written before "
                "tendrilsim recorded it); export the scenario file instead"
            )
        sc = robot_scenario_from_dict(data, str(src), units_required=True)
        base, theta, label, t = _state_of_result(result, at)
    else:
        sc = load_robot_scenario(src)
        if at not in ("initial", "final"):
            raise InputError(
                f"--at: {at!r}: a scenario file has one state, its start (initial); run it and "
                "export the result folder for a state in the run"
            )
        from tendrilsim.robot import RobotSimulator

        sim = RobotSimulator(sc)
        base, theta, label, t = sim.base(0.0), np.zeros((sim.n, sim.H)), "initial", 0.0
    n = len(sc.robot.modules)
    if fmt == "urdf":
        urdf = write_robot_urdf(sc, out, base, theta, label=f"{label} (t = {t:.6g} s)")
        return (
            f"URDF  {out}  (robot: {n} modules, {n * len(urdf.joints[0])} hinges, state {label}, "
            f"t = {t:.6g} s)\njoints {joints_path(out)}"
        )
    spec = write_robot_mjcf(sc, out, base, theta, label=f"{label} (t = {t:.6g} s)")
    return (
        f"MJCF  {out}  (robot: {n} modules, {n * len(spec.joints[0])} hinges, "
        f"{2 * n * len(spec.joints[0])} spring tendons, state {label}, t = {t:.6g} s; "
        f"timestep {spec.timestep * 1e3:.4g} ms)"
    )
