"""``tendrilsim.load(path)``: any file or folder tendrilsim reads, by what it holds."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from tendrilsim.errors import InputError

__all__ = ["load"]


def load(path: str | os.PathLike[str]) -> Any:
    """Read any file or folder tendrilsim writes or reads, recognised by its contents.

    ============================================  =============================================
    ``path``                                      returns (the loader it calls)
    ============================================  =============================================
    a tendril scenario (``.toml``)                :class:`~tendrilsim.scenario.Scenario`
                                                  (:func:`~tendrilsim.scenario.load_scenario`)
    a robot scenario (``[robot]``)                :class:`~tendrilsim.robot.RobotScenario`
                                                  (:func:`~tendrilsim.robot.load_robot_scenario`)
    a climber scenario (``[climber]``)            :class:`~tendrilsim.climber.ClimberScenario`
                                                  (:func:`~tendrilsim.climber.load_climber_scenario`)
    a sweep file (``scenario = ...``, axes)       :class:`~tendrilsim.sweep.Sweep`
                                                  (:func:`~tendrilsim.sweep.load_sweep`)
    a tendril result folder                       :class:`~tendrilsim.result.Result`
                                                  (:func:`~tendrilsim.result.load_result`)
    a robot result folder                         :class:`~tendrilsim.robot.RobotResult`
                                                  (:func:`~tendrilsim.robot.load_robot_result`)
    a climber result folder                       :class:`~tendrilsim.climber.ClimberResult`
                                                  (:func:`~tendrilsim.climber.load_climber_result`)
    a sweep folder                                its table, a :class:`pandas.DataFrame`
                                                  (:func:`~tendrilsim.sweep.read_sweep`)
    ============================================  =============================================

    A result's ``summary.json`` or ``result.npz`` stands for its folder.

    Parameters
    ----------
    path : str or os.PathLike
        The file or folder.

    Returns
    -------
    Scenario, RobotScenario, ClimberScenario, Sweep, Result, RobotResult, ClimberResult or
    pandas.DataFrame

    Raises
    ------
    InputError
        If ``path`` does not exist, is none of these, or does not validate (the loader's
        message: every problem at once).
    """
    p = Path(path)
    if p.is_file() and p.name in ("summary.json", "result.npz"):
        p = p.parent
    if p.is_dir():
        return _load_folder(p)
    if not p.exists():
        raise InputError(
            f"{p}: no such file or folder (expected a scenario or sweep file, or a result or "
            "sweep folder)"
        )
    from tendrilsim.scenario import file_kind, read_toml

    kind = file_kind(read_toml(p))
    if kind == "robot":
        from tendrilsim.robot import load_robot_scenario

        return load_robot_scenario(p)
    if kind == "climber":
        from tendrilsim.climber import load_climber_scenario

        return load_climber_scenario(p)
    if kind == "sweep":
        from tendrilsim.sweep import load_sweep

        return load_sweep(p)
    from tendrilsim.scenario import load_scenario

    return load_scenario(p)


def _load_folder(p: Path) -> Any:
    from tendrilsim.sweep._store import is_sweep_folder

    if is_sweep_folder(p):
        from tendrilsim.sweep import read_sweep

        return read_sweep(p)
    from tendrilsim.climber._result import is_climber_result

    if is_climber_result(p):
        from tendrilsim.climber import load_climber_result

        return load_climber_result(p)
    from tendrilsim._cli._robot import is_robot_result

    if is_robot_result(p):
        from tendrilsim.robot import load_robot_result

        return load_robot_result(p)
    from tendrilsim.result import load_result

    return load_result(p)
