"""Mechanics of the tendril and its actuators (paper sections 2 and 4). SI units throughout.

- Helical spring of the free-coiling (FC) part: :func:`spring_stiffness` (Eq. 1),
  :func:`spring_stiffness_from_length` (Eq. 2), :func:`coiled_length` (Eq. 10),
  :func:`spring_index`, :func:`spring_force` and :func:`design_spring`.
- An elastic rod in quasi-static balance (a climbing stem): :func:`solve_rod` (weight, pulling
  springs, contact with solids), checked against :func:`cantilever_tip_deflection`.
- Perversion: :func:`perversion_centreline`, two opposite-handed helices with zero net twist.
- Capstan grip of the coils: :func:`capstan_ratio`, :func:`capstan_holding_force`.
- A contact's Coulomb coefficient from its two bodies': :func:`combine_friction` (Drake's rule).
- The tendril's bending demand: :func:`bending_demand` (strain ``r kappa``, moment ``E I kappa``).
- Shape-memory-alloy actuators: :mod:`tendrilsim.mechanics.sma`; materials:
  :mod:`tendrilsim.mechanics.materials`; figures: :mod:`tendrilsim.mechanics.plots`
  (matplotlib, imported only there).

Importing this package imports NumPy only (scipy on first use); ``sma``, ``materials`` and
``plots`` are loaded on first attribute access.
"""

from __future__ import annotations

import importlib
from typing import Any

from tendrilsim.mechanics._capstan import (
    capstan_holding_force,
    capstan_ratio,
    capstan_required_friction,
    capstan_tension_profile,
    wrap_angle_from_coils,
)
from tendrilsim.mechanics._demand import bending_demand
from tendrilsim.mechanics._friction import DEFAULT_FRICTION, combine_friction
from tendrilsim.mechanics._perversion import (
    Perversion,
    perversion_centreline,
    perversion_min_end_to_end,
)
from tendrilsim.mechanics._rod import (
    RodSolution,
    RodSpring,
    cantilever_tip_deflection,
    solve_rod,
)
from tendrilsim.mechanics._spring import (
    SPRING_INDEX_RANGE,
    SpringDesign,
    SpringIndexWarning,
    coiled_length,
    coils_from_length,
    design_spring,
    helix_pitch_angle,
    spring_force,
    spring_force_limit,
    spring_index,
    spring_shear_stress,
    spring_stiffness,
    spring_stiffness_from_length,
)

__all__ = [
    "DEFAULT_FRICTION",
    "SPRING_INDEX_RANGE",
    "Perversion",
    "RodSolution",
    "RodSpring",
    "SpringDesign",
    "SpringIndexWarning",
    "bending_demand",
    "cantilever_tip_deflection",
    "capstan_holding_force",
    "capstan_ratio",
    "capstan_required_friction",
    "capstan_tension_profile",
    "coiled_length",
    "coils_from_length",
    "combine_friction",
    "design_spring",
    "helix_pitch_angle",
    "materials",
    "perversion_centreline",
    "perversion_min_end_to_end",
    "plots",
    "sma",
    "solve_rod",
    "spring_force",
    "spring_force_limit",
    "spring_index",
    "spring_shear_stress",
    "spring_stiffness",
    "spring_stiffness_from_length",
    "wrap_angle_from_coils",
]


def __getattr__(name: str) -> Any:
    if name in ("sma", "materials", "plots"):
        return importlib.import_module(f"tendrilsim.mechanics.{name}")
    raise AttributeError(f"module 'tendrilsim.mechanics' has no attribute {name!r}")
