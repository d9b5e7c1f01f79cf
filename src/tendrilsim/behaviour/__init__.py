"""Behaviours of the tendril (paper 3.4, Fig. 7).

One module per behaviour: :mod:`~tendrilsim.behaviour.search` (circumnutation until the first
touch), :mod:`~tendrilsim.behaviour.rules` (the support rules),
:mod:`~tendrilsim.behaviour.coiling` (coiling section by section),
:mod:`~tendrilsim.behaviour.free_coiling` (Eq. 10's pull and the spring's shape),
:mod:`~tendrilsim.behaviour.control` (the controller protocol and registry). The
:mod:`~tendrilsim.behaviour.simulator` that chains them sits a floor above (it builds a result):
``tendrilsim.simulate`` or ``from tendrilsim.behaviour.simulator import simulate``.
"""

from __future__ import annotations

__all__: list[str] = []


def __getattr__(name: str) -> object:
    if name in ("Simulator", "simulate"):
        raise AttributeError(
            f"tendrilsim.behaviour.{name} is tendrilsim.behaviour.simulator.{name} (also "
            f"tendrilsim.{'simulate' if name == 'simulate' else 'behaviour.simulator.Simulator'})"
        )
    raise AttributeError(f"module 'tendrilsim.behaviour' has no attribute {name!r}")
