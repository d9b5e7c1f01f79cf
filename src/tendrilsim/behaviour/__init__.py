"""Behaviours of the tendril and the simulator that chains them (paper 3.4, Fig. 7).

One module per behaviour: :mod:`~tendrilsim.behaviour.search` (circumnutation until the first
touch), :mod:`~tendrilsim.behaviour.rules` (the support rules),
:mod:`~tendrilsim.behaviour.coiling` (coiling section by section),
:mod:`~tendrilsim.behaviour.free_coiling` (Eq. 10's pull and the spring's shape),
:mod:`~tendrilsim.behaviour.control` (the controller protocol and registry), and the
:mod:`~tendrilsim.behaviour.simulator` that chains them. ``Simulator`` and ``simulate`` are
imported on first use, so that importing one behaviour module does not load the simulator.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tendrilsim.behaviour.simulator import Simulator, simulate

__all__ = ["Simulator", "simulate"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        return getattr(importlib.import_module("tendrilsim.behaviour.simulator"), name)
    raise AttributeError(f"module 'tendrilsim.behaviour' has no attribute {name!r}")
