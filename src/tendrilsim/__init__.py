"""tendrilsim: model, simulate and design robotic tendrils inspired by climbing plants.

The maths layer (:mod:`tendrilsim.kinematics`, :mod:`tendrilsim.geometry`,
:mod:`tendrilsim.mechanics`) is pure functions on NumPy arrays in SI units. Importing
``tendrilsim`` itself is cheap: subpackages are imported on first use.
"""

from __future__ import annotations

import importlib
import importlib.util

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (fast --help)
if TYPE_CHECKING:
    from typing import Any

__version__ = "0.1.0"

#: subpackages that ``from tendrilsim import *`` and attribute access load on first use; a name
#: listed here whose module is not installed (``robot`` is being written) is left out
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

#: top-level functions, imported on first use: name -> module
_FUNCTIONS = {
    "load_scenario": "tendrilsim.scenario",
    "simulate": "tendrilsim.behaviour",
    "load_result": "tendrilsim.result",
}

__all__ = ["__version__", *sorted(_FUNCTIONS), *sorted(_SUBMODULES)]


def __getattr__(name: str) -> Any:
    if name in _FUNCTIONS:
        return getattr(importlib.import_module(_FUNCTIONS[name]), name)
    if name in _SUBMODULES:
        return importlib.import_module(f"tendrilsim.{name}")
    raise AttributeError(f"module 'tendrilsim' has no attribute {name!r}")
