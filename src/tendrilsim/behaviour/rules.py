"""The support rules (paper 3.4, Fig. 7): what the first touch decides before any coiling.

Each rule is a small named object: when it applies to the first touch, the run stops with its
outcome and its event. They are tried in the order of :data:`RULES`; the first that applies
wins, and if none does the tendril coils.

=================  ===============  ======================================================
rule               outcome          applies when
=================  ===============  ======================================================
``obstacle``       ``obstructed``   the touched shape is an obstacle, not a support
``slip``           ``slipped``      the support is wider than ``tendril.max_support_diameter``
``too_thin``       ``too_thin``     its radius is below ``l_i / limit_angle`` (one section
                                    cannot wrap it); both read the shape's wrap radius
                                    (:meth:`tendrilsim.shapes.ShapeKind.wrap_radius`)
``too_close``      ``too_close``    the touch is nearer the stem than ``tendril.min_free_length``
``tip_contact``    ``tip_contact``  the touch is on the last section: nothing is left to coil
=================  ===============  ======================================================
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from tendrilsim.behaviour._touch import Touch

__all__ = ["RULES", "Rule", "RuleInput", "first_rule"]


@dataclass(frozen=True)
class RuleInput:
    """What a rule looks at: the first touch, the touched shape's spec and the tendril."""

    touch: Touch
    spec: Any  # the scenario's [[support]] entry that was touched
    tendril: Any  # the scenario's [tendril]
    sections: int
    #: the radius a coiling tendril would wrap (m; ShapeKind.wrap_radius), None if none
    wrap_radius: float | None = None


@dataclass(frozen=True)
class Rule:
    """A support rule: if ``applies``, the run stops with ``outcome`` and an ``event``."""

    name: str
    outcome: str
    event: str
    applies: Callable[[RuleInput], bool]


def _slips(x: RuleInput) -> bool:
    r, d_max = x.wrap_radius, x.tendril.max_support_diameter
    return r is not None and d_max is not None and 2.0 * r > d_max


def _too_thin(x: RuleInput) -> bool:
    r = x.wrap_radius
    return r is not None and r < x.tendril.min_coilable_radius


def _too_close(x: RuleInput) -> bool:
    return bool(x.touch.arclength < x.tendril.min_free_length)


#: the rules, in the order they are tried
RULES: tuple[Rule, ...] = (
    Rule("obstacle", "obstructed", "obstructed", lambda x: x.spec.role == "obstacle"),
    Rule("slip", "slipped", "slip", _slips),
    Rule("too_thin", "too_thin", "too_thin", _too_thin),
    Rule("too_close", "too_close", "too_close", _too_close),
    Rule("tip_contact", "tip_contact", "tip_contact", lambda x: x.touch.section >= x.sections - 1),
)


def first_rule(x: RuleInput, rules: Sequence[Rule] = RULES) -> Rule | None:
    """The first rule that applies to the first touch, or None (then the tendril coils)."""
    for rule in rules:
        if rule.applies(x):
            return rule
    return None
