"""The robot's controllers, registered in :data:`tendrilsim.behaviour.control.CONTROLLERS`.

``timer`` (the paper's, 4.2.1)
    A module's lateral switch is pressed -> current ``current`` in the spring on that side for
    ``on_time`` -> the reflex signal goes to the next module. A module fires once.
``angle`` (closed loop)
    The same start, but the current is switched off as soon as the next module touches, the
    hinge is stopped by the support or reaches its mechanical stop, or the hinge reaches
    ``target_angle``; ``max_on_time`` is a safety cut.

A scenario names one in ``[robot.controller] name``; its other fields are the dataclass's
parameters (``UNITS`` says the dimension of each, so that ``"10 s"`` and ``"2 A"`` are read by
:func:`tendrilsim.units.to_si`). A user controller is any :class:`ControllerBase` subclass
registered with ``CONTROLLERS.add("mine", Mine)`` or passed to
:func:`tendrilsim.robot.simulate_robot` as an instance.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

from tendrilsim.behaviour.control import (
    CONTROLLERS,
    Command,
    Contact,
    ControllerBase,
    Heat,
    Signal,
    UnitState,
)
from tendrilsim.errors import InputError

__all__ = ["AngleController", "TimerController"]


def _positive(name: str, value: float, unit: str) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InputError(f"{name}: must be a finite value > 0 {unit}, got {value!r}")


@CONTROLLERS.register("timer")
@dataclass
class TimerController(ControllerBase):
    """The paper's module controller: switch pressed -> ``current`` for ``on_time`` -> signal.

    Parameters
    ----------
    on_time : float, s
        How long the timer keeps the power on (paper: 10 s).
    current : float, A
        The current the switch lets through (paper: 2 A).
    """

    UNITS: ClassVar[dict[str, str]] = {"on_time": "time", "current": "current"}

    on_time: float = 10.0
    current: float = 2.0
    fired: set[int] = field(default_factory=set, repr=False)
    units: int = field(default=0, repr=False)

    def __post_init__(self) -> None:
        _positive("on_time", self.on_time, "s")
        _positive("current", self.current, "A")

    def reset(self, units: int) -> None:
        """Start a run with ``units`` modules."""
        self.units = units
        self.fired = set()

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        """Heat the spring on the pressed side for ``on_time``; signal the next module."""
        if contact.unit in self.fired or contact.side == 0:
            return []
        self.fired.add(contact.unit)
        out: list[Command] = [
            Heat(contact.unit, contact.side, self.current, contact.time + self.on_time)
        ]
        if contact.unit + 1 < self.units:
            out.append(Signal(contact.unit + 1, contact.time, contact.unit))
        return out


@CONTROLLERS.register("angle")
@dataclass
class AngleController(ControllerBase):
    """Closed loop: heat from the switch until the next module touches or the angle is reached.

    Parameters
    ----------
    current : float, A
    target_angle : float, rad, optional
        Switch off when the driven hinge reaches it (default: only on contact / block).
    max_on_time : float, s
        Switch off after this long in any case (a safety cut; default 60 s).
    """

    UNITS: ClassVar[dict[str, str]] = {
        "current": "current",
        "target_angle": "angle",
        "max_on_time": "time",
    }

    current: float = 2.0
    target_angle: float | None = None
    max_on_time: float = 60.0
    units: int = field(default=0, repr=False)
    driving: dict[int, int] = field(default_factory=dict, repr=False)
    done: set[int] = field(default_factory=set, repr=False)

    def __post_init__(self) -> None:
        _positive("current", self.current, "A")
        _positive("max_on_time", self.max_on_time, "s")
        if self.target_angle is not None:
            _positive("target_angle", self.target_angle, "rad")

    def reset(self, units: int) -> None:
        """Start a run with ``units`` modules."""
        self.units = units
        self.driving = {}
        self.done = set()

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        """Start heating the pressed side (once per module) and signal the next module."""
        u = contact.unit
        if u in self.driving or u in self.done or contact.side == 0:
            return []
        self.driving[u] = contact.side
        out: list[Command] = [Heat(u, contact.side, self.current, contact.time + self.max_on_time)]
        if u + 1 < self.units:
            out.append(Signal(u + 1, contact.time, u))
        return out

    def on_tick(self, time: float, states: Sequence[UnitState]) -> Sequence[Command]:
        """Switch off the modules whose job is done."""
        out: list[Command] = []
        for u, side in list(self.driving.items()):
            st = states[u]
            hinge = abs(side) - 1
            angle = st.angles[hinge] if st.angles else st.angle
            next_touching = u + 1 < len(states) and states[u + 1].touching
            reached = self.target_angle is not None and abs(angle) >= self.target_angle - 1e-12
            if next_touching or st.blocked or st.at_stop or reached:
                out.append(Heat(u, side, 0.0))
                del self.driving[u]
                self.done.add(u)
        return out
