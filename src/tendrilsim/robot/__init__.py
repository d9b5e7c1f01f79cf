"""The modular robot: a chain of reflexive modules, each with its own switches, SMA and timer.

The paper's closing sections (3.2, last paragraph; 4.2.1, Fig. 11) describe the system the
simulator is for: a chain of independent embedded modules; each senses contact with a switch on
each side of its basal element, heats the NiTi spring of that side for a while, bends its hinge
and passes the reflex signal on. This package co-simulates that in the time domain:

- :func:`load_robot_scenario`, :func:`robot_scenario_from_dict`: the ``[robot]`` scenario
  (``docs/robot.md``); :func:`is_robot_scenario` tells one from a tendril scenario.
- :func:`simulate_robot` / :class:`RobotSimulator`: search, contact, control, the springs'
  electro-thermal model (:class:`tendrilsim.mechanics.sma.SMAStepper`), the hinges.
- :class:`TimerController` (``timer``, the paper's) and :class:`AngleController` (``angle``,
  closed loop), registered in :data:`tendrilsim.behaviour.control.CONTROLLERS`.
- :class:`RobotResult`, :func:`load_robot_result`: the histories and the summary.
"""

from tendrilsim.robot._chain import ModuleChain
from tendrilsim.robot._controllers import AngleController, TimerController
from tendrilsim.robot._result import OUTCOMES, RobotResult, load_robot_result
from tendrilsim.robot._scenario import (
    ActuatorSpec,
    ModuleSpec,
    RobotScenario,
    RobotSpec,
    SensorSpec,
    is_robot_scenario,
    load_robot_scenario,
    robot_scenario_from_dict,
)
from tendrilsim.robot._sim import RobotSimulator, simulate_robot

__all__ = [
    "OUTCOMES",
    "ActuatorSpec",
    "AngleController",
    "ModuleChain",
    "ModuleSpec",
    "RobotResult",
    "RobotScenario",
    "RobotSimulator",
    "RobotSpec",
    "SensorSpec",
    "TimerController",
    "is_robot_scenario",
    "load_robot_result",
    "load_robot_scenario",
    "robot_scenario_from_dict",
    "simulate_robot",
]
