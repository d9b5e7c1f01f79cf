"""Controllers: what a unit of a tendril does when it senses (paper 2, Fig. 3; 3.2; 4.2.1).

A *unit* senses and acts on its own: a section of the simulated tendril, or a module of the
modular robot. The simulator (:mod:`tendrilsim.behaviour`) and the robot co-simulation
(:mod:`tendrilsim.robot`) tell a controller what its units sense, through the three callbacks
of :class:`Controller`, and carry out the commands it returns. A controller sees only what a
unit's own sensors and its neighbours' signals tell it, never the geometry of the support.

Commands
    :class:`Bend`
        bend ``unit`` toward the stimulus; the coiling law (``[coiling] law``) chooses the arc
        and the rate. This is what the tendril simulator carries out.
    :class:`Heat`
        drive ``current`` (A) through the actuator on ``side`` of ``unit`` until time ``until``
        (s; ``inf``: until another command for that actuator). ``current = 0`` switches it off.
        This is what the robot carries out.
    :class:`Signal`
        pass the reflex signal to ``unit`` (a neighbour) at time ``time``; the receiver's
        controller gets :meth:`Controller.on_signal`.
    :class:`Stop`
        give up: the behaviour stops with ``reason`` as the outcome's explanation.

The paper's behaviour is the default of each: :class:`Reflex` for the tendril (a touch on
section ``i`` bends section ``i + 1``, paper Fig. 3) and the robot's ``timer`` controller
(switch pressed -> current for ``on_time`` on that side -> propagate, paper 4.2.1).
Controllers are registered by name in :data:`CONTROLLERS`; a scenario names one in
``[coiling] controller`` (tendril) or ``[robot] controller`` (robot).

Examples
--------
A controller that lets only the first five sections after the first touch coil:

>>> class FiveSections(ControllerBase):
...     def reset(self, units: int) -> None:
...         self.first = -1
...     def on_contact(self, contact: Contact) -> list[Command]:
...         if self.first < 0:
...             self.first = contact.unit
...         if contact.unit - self.first >= 5:
...             return [Stop("five sections coiled")]
...         return [Bend(contact.unit + 1)]
>>> c = FiveSections()
>>> c.reset(100)
>>> c.on_contact(Contact(time=1.0, unit=40, support=0))
[Bend(unit=41, side=0)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar, Protocol, runtime_checkable

from tendrilsim._registry import Registry

__all__ = [
    "CONTROLLERS",
    "Bend",
    "Command",
    "Contact",
    "Controller",
    "ControllerBase",
    "Heat",
    "Reflex",
    "Signal",
    "Stop",
    "UnitState",
]


@dataclass(frozen=True, slots=True)
class Contact:
    """What a unit's contact sensor reports.

    Parameters
    ----------
    time : float
        When the contact began, s.
    unit : int
        The unit (section or module index, from the stem) whose sensor fired.
    support : int
        Index of the shape touched (the scenario's ``[[support]]`` list).
    point : tuple of 3 float
        The contact point on the unit, world frame, m (NaN where not known).
    normal : tuple of 3 float
        Outward surface normal of the shape at the contact, world frame.
    side : int
        Which lateral switch was pressed, +1 or -1, for units with sides (the robot's 2D
        module: toward the positive or negative bending direction of its hinge); the robot's
        3D module has a second, orthogonal hinge whose switches are +2 and -2; 0 otherwise.
    """

    time: float
    unit: int
    support: int
    point: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    normal: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    side: int = 0


@dataclass(frozen=True, slots=True)
class UnitState:
    """The state of one unit, for time-domain controllers (:meth:`Controller.on_tick`).

    Parameters
    ----------
    unit : int
        Unit index.
    angle : float
        Its bending angle, rad (signed: positive toward side +1).
    temperatures : tuple of float
        Temperature of each actuator, K (empty for ideal actuators).
    currents : tuple of float
        Current in each actuator, A.
    touching : bool
        Whether a contact sensor of the unit is pressed now.
    angles : tuple of float
        Every hinge angle of the unit, rad (the robot's 3D module has two orthogonal hinges;
        ``angle`` is the first). Added for the robot; empty where a unit has one angle only.
    blocked : bool
        Whether the support stops the unit's hinge from turning further (the robot limits a
        hinge by contact). Added for the robot's closed-loop controllers.
    at_stop : bool
        Whether a hinge of the unit is at its mechanical stop (the robot's limit angle).
    martensite : tuple of float
        Martensite fraction of each actuator (1 cold ... 0 fully transformed); empty for ideal
        actuators.
    """

    unit: int
    angle: float
    temperatures: tuple[float, ...] = ()
    currents: tuple[float, ...] = ()
    touching: bool = False
    angles: tuple[float, ...] = ()
    blocked: bool = False
    at_stop: bool = False
    martensite: tuple[float, ...] = ()


@dataclass(frozen=True, slots=True)
class Bend:
    """Bend ``unit`` toward the stimulus (the coiling law chooses the arc)."""

    unit: int
    side: int = 0


@dataclass(frozen=True, slots=True)
class Heat:
    """Drive ``current`` (A) through the actuator on ``side`` of ``unit`` until ``until`` (s)."""

    unit: int
    side: int
    current: float
    until: float = math.inf


@dataclass(frozen=True, slots=True)
class Signal:
    """Pass the reflex signal to ``unit`` at ``time`` (s)."""

    unit: int
    time: float
    source: int = -1


@dataclass(frozen=True, slots=True)
class Stop:
    """Stop the behaviour; ``reason`` explains the outcome."""

    reason: str = ""


Command = Bend | Heat | Signal | Stop


@runtime_checkable
class Controller(Protocol):
    """What the simulator calls. Every callback returns the commands to carry out (maybe none)."""

    def reset(self, units: int) -> None:
        """Start a run with ``units`` units (sections or modules)."""
        ...

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        """A unit's contact sensor fired."""
        ...

    def on_signal(self, time: float, unit: int, source: int) -> Sequence[Command]:
        """``unit`` received the reflex signal that ``source`` sent."""
        ...

    def on_tick(self, time: float, states: Sequence[UnitState]) -> Sequence[Command]:
        """Called every control period by time-domain simulations (the robot)."""
        ...


class ControllerBase:
    """A controller that does nothing: subclass it and override what you need."""

    def reset(self, units: int) -> None:
        """Start a run with ``units`` units."""

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        """No reaction to a contact."""
        return []

    def on_signal(self, time: float, unit: int, source: int) -> Sequence[Command]:
        """No reaction to a neighbour's signal."""
        return []

    def on_tick(self, time: float, states: Sequence[UnitState]) -> Sequence[Command]:
        """No time-domain control."""
        return []


#: controllers by the name a scenario uses
CONTROLLERS: Registry[type[ControllerBase]] = Registry("controller")


@CONTROLLERS.register("reflex")
@dataclass
class Reflex(ControllerBase):
    """The paper's reflex (Fig. 3): a touch on section ``i`` bends section ``i + 1``.

    The tendril simulator runs this controller in a compiled loop (it recognises it); any other
    controller is called from Python once per contact.
    """

    #: what it drives: a tendril's sections (a robot scenario refuses it by this)
    DRIVES: ClassVar[str] = "tendril"

    units: int = field(default=0)

    def reset(self, units: int) -> None:
        """Start a run with ``units`` sections."""
        self.units = units

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        """Bend the next section, or nothing at the tip."""
        if contact.unit + 1 >= self.units:
            return []
        return [Bend(contact.unit + 1, contact.side)]
