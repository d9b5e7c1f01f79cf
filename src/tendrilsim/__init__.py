"""tendrilsim: model, simulate and design robotic tendrils inspired by climbing plants.

Start here:

- :func:`load` reads any scenario, sweep or result (tendril, robot, climber), by its contents;
- :func:`simulate`, :func:`simulate_robot`, :func:`simulate_climber` run a scenario and return a
  result (:class:`Result`, :class:`RobotResult`, :class:`ClimberResult`); each has ``.plot()``
  (a matplotlib figure) and ``.save(folder)``;
- :func:`load_scenario`, :func:`load_result` and the subpackages' own loaders read one kind.

The maths layer (:mod:`tendrilsim.kinematics`, :mod:`tendrilsim.geometry`,
:mod:`tendrilsim.mechanics`) is pure functions on NumPy arrays in SI units. Importing
``tendrilsim`` itself is cheap: every name above and every subpackage is imported on first use
(``dir(tendrilsim)`` lists them all).
"""

from __future__ import annotations

import importlib
import importlib.util

from tendrilsim import _plots
from tendrilsim._version import __version__

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any

    from tendrilsim._load import load  # noqa: F401
    from tendrilsim.behaviour.simulator import simulate  # noqa: F401 (the lazy names, for type checkers)
    from tendrilsim.climber import ClimberResult, load_climber_result, simulate_climber  # noqa: F401 (the lazy names, for type checkers)
    from tendrilsim.errors import InputError  # noqa: F401 (the lazy names, for type checkers)
    from tendrilsim.result import Result, load_result  # noqa: F401 (the lazy names, for type checkers)
    from tendrilsim.robot import RobotResult, load_robot_result, simulate_robot  # noqa: F401 (the lazy names, for type checkers)
    from tendrilsim.scenario import Scenario, load_scenario  # noqa: F401 (the lazy names, for type checkers)

#: subpackages that ``from tendrilsim import *`` and attribute access load on first use; a name
#: listed here whose module is not installed is left out
_SUBMODULES = {
    name
    for name in (
        "kinematics",
        "geometry",
        "mechanics",
        "trajectory",
        "behaviour",
        "robot",
        "climber",
        "viz",
        "export",
        "units",
        "errata",
        "scenario",
        "result",
        "sweep",
        "optimize",
    )
    if importlib.util.find_spec(f"tendrilsim.{name}") is not None
}

#: top-level names, imported on first use: name -> module
_FUNCTIONS = {
    "load": "tendrilsim._load",
    "load_scenario": "tendrilsim.scenario",
    "Scenario": "tendrilsim.scenario",
    "simulate": "tendrilsim.behaviour.simulator",
    "load_result": "tendrilsim.result",
    "Result": "tendrilsim.result",
    "simulate_robot": "tendrilsim.robot",
    "load_robot_result": "tendrilsim.robot",
    "RobotResult": "tendrilsim.robot",
    "simulate_climber": "tendrilsim.climber",
    "load_climber_result": "tendrilsim.climber",
    "ClimberResult": "tendrilsim.climber",
    "InputError": "tendrilsim.errors",
}

__all__ = ["__version__", *sorted(_FUNCTIONS), *sorted(_SUBMODULES)]


def __getattr__(name: str) -> Any:
    if name in _FUNCTIONS:
        value = getattr(importlib.import_module(_FUNCTIONS[name]), name)
        globals()[name] = value  # the next access is a plain attribute
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f"tendrilsim.{name}")
    raise AttributeError(f"module 'tendrilsim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*__all__, *(n for n in globals() if n.startswith("__"))})


def _load_views() -> object:
    """Import the views, which register each result kind's figures (``result.plot()``)."""
    return importlib.import_module("tendrilsim.viz")


_plots.loader = _load_views
