"""The seam between the robot's co-simulation loop and the mechanics that move the chain.

The loop (:mod:`tendrilsim.robot._sim`) owns what is the same for every engine: the search, the
tendril's rules at the first contact, the controllers, the springs' electro-thermal state
(temperatures, martensite fractions, the force element's memory) and the record. Every control
period it hands the engine a :class:`SpringSet` (the springs' force law at their thermal state
now) and asks it to :meth:`Engine.advance` the mechanics by ``dt``; the engine answers with an
:class:`EngineState`: hinge angles, contacts with their forces, the lateral switches, and every
torque about every hinge as named arrays (forces as data: a test sums them, a figure plots them).

Engines are registered in :data:`ENGINES` by the name a scenario file uses
(``[robot] engine = "kinematic"``, the default, or ``tendrilsim run ... --engine NAME``):
``kinematic`` (no inertia; its hinge model, ``[robot] hinge`` or ``--hinge``, is ``statics``,
the default, each hinge in quasi-static torque balance every control step, or ``kinematic``, the
first robot model's geometry: hinges from the springs' recovered length;
:mod:`tendrilsim.robot.engines.kinematic`) and ``mujoco`` (rigid multibody dynamics with contact,
optional extra). ``docs/architecture.md`` shows how to add one.

Conventions (SI): ``theta`` has shape ``(n, H)`` (``H = 1`` for 2d modules, 2 for 3d); springs
``(n, H, 2)``, the last axis the spring pulling toward ``+`` (index 0) and toward ``-`` (1). At
hinge angle ``theta`` spring 0 is ``L_m - a theta`` long and spring 1 ``L_m + a theta``
(``L_m`` mounted length, ``a`` lever arm); a spring's tension ``F >= 0`` turns the hinge with the
torque ``+a F_0`` and ``-a F_1``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from tendrilsim._registry import Registry
from tendrilsim.mechanics.sma import SMASpring

__all__ = [
    "ENGINES",
    "TORQUE_TERMS",
    "ContactForce",
    "Engine",
    "EngineState",
    "SpringSet",
]

FloatArray = NDArray[np.float64]

#: the friction of a frictionless contact (:meth:`ContactForce.many`), read-only
_NO_FRICTION = np.zeros(3)
_NO_FRICTION.flags.writeable = False
#: the sides of a hinge's pair: spring 0 shortens as theta grows, spring 1 lengthens
_SIGN = np.array([1.0, -1.0])
_SIGN.flags.writeable = False

#: the named torque terms about each hinge, N m, shape (n, H) each; their sum is the residual of
#: the hinge's balance (zero in statics, ``I theta''`` in dynamics). ``stop`` and ``contact``
#: are reactions: what the stop and the contacts carry.
TORQUE_TERMS = ("spring", "gravity", "payload", "table", "friction", "damping", "contact", "stop")


@dataclass(frozen=True)
class SpringSet:
    """The springs of every hinge at their thermal state now: what an engine may pull with.

    Attributes
    ----------
    element : SMASpring or None
        The force element of all springs, stacked to shape ``(n, H, 2)``
        (:func:`tendrilsim.mechanics.sma.stack_springs`); None for ideal actuators.
    martensite : ndarray, shape (n, H, 2)
        Martensite fraction of each spring (1 cold ... 0 hot).
    memory : ndarray, shape (n, H, 2)
        The element's transformation strain (its phase history).
    temperature : ndarray, shape (n, H, 2), K
    mounted_length : ndarray, shape (n, H, 2), m
        Each spring's length at ``theta = 0``.
    lever_arm : ndarray, shape (n, H), m
    drive : ndarray, shape (n, H, 2), A
        The current in each spring over the step (an ideal actuator turns at its rate while
        driven).
    """

    element: SMASpring | None
    martensite: FloatArray
    memory: FloatArray
    temperature: FloatArray
    mounted_length: FloatArray
    lever_arm: FloatArray
    drive: FloatArray

    def lengths(self, theta: FloatArray) -> FloatArray:
        """Spring lengths at hinge angles ``theta`` (n, H): shape (n, H, 2), m."""
        th = np.asarray(theta, dtype=np.float64)[..., None]
        return np.asarray(self.mounted_length - _SIGN * self.lever_arm[..., None] * th)

    def forces(self, theta: FloatArray) -> FloatArray:
        """Spring tensions at ``theta``: shape (n, H, 2), N (zeros for ideal actuators)."""
        if self.element is None:
            return np.zeros_like(self.martensite)
        return self.element.force(self.lengths(theta), self.martensite, self.memory)

    def torque(self, theta: FloatArray) -> FloatArray:
        """Net spring torque about each hinge, ``a (F_0 - F_1)``: shape (n, H), N m.

        One compiled kernel for the lengths, the force law and the torque
        (``SMAElement._pair_torque``, the same numbers) where the shapes are the chain's; the
        NumPy formulation below otherwise (or where the kernels are interpreted).
        """
        if self.element is not None:
            tau = self.element._pair_torque(
                theta, self.mounted_length, self.lever_arm, self.martensite, self.memory
            )
            if tau is not None:
                return tau
        F = self.forces(theta)
        return np.asarray(self.lever_arm * (F[..., 0] - F[..., 1]))


@dataclass(frozen=True)
class ContactForce:
    """One contact between a module and a shape (or the table, or the chain itself).

    Attributes
    ----------
    module : int
    element : str
        ``"basal"`` or ``"upper"``.
    side : int
        The lateral side it presses (+1, -1; +2, -2 for 3d modules), 0 on a front or back face.
    support : int
        Index of the shape in the scenario's ``[[support]]``; -1 the table, -2 the chain itself.
    point : ndarray, shape (3,), m
        On the module's surface.
    normal : ndarray, shape (3,)
        Unit, from the shape toward the module.
    normal_force : float, N
        >= 0.
    friction : ndarray, shape (3,), N
        Tangential force on the module.
    slipping : bool
        The friction is at its Coulomb bound and the contact slides.
    """

    module: int
    element: str
    side: int
    support: int
    point: FloatArray
    normal: FloatArray
    normal_force: float
    friction: FloatArray = field(default_factory=lambda: np.zeros(3))
    slipping: bool = False

    @classmethod
    def many(
        cls,
        module: NDArray[np.int64],
        upper: NDArray[np.bool_],
        side: NDArray[np.int64],
        support: NDArray[np.int64],
        point: FloatArray,
        normal: FloatArray,
        normal_force: FloatArray,
    ) -> list[ContactForce]:
        """Frictionless contacts from arrays, shapes (k,) and (k, 3) (``upper``: on the upper
        element): the instances the constructor makes, with the fields set at once (an engine
        reports dozens per control period; a frozen dataclass's ``__init__`` sets them one by
        one through ``object.__setattr__``). Each contact's ``point`` and ``normal`` are rows
        of a read-only copy of the arrays given, its ``friction`` a shared read-only zero."""
        out: list[ContactForce] = []
        new = object.__new__
        pts = np.array(point, dtype=np.float64)
        nvs = np.array(normal, dtype=np.float64)
        pts.flags.writeable = False
        nvs.flags.writeable = False
        for j, up, sd, sp, pt, nv, f in zip(
            module.tolist(), upper.tolist(), side.tolist(), support.tolist(), pts, nvs,
            normal_force.tolist(), strict=True,
        ):  # fmt: skip
            c = new(cls)
            c.__dict__.update(
                module=j, element="upper" if up else "basal", side=sd, support=sp, point=pt,
                normal=nv, normal_force=f, friction=_NO_FRICTION, slipping=False,
            )  # fmt: skip
            out.append(c)
        return out


@dataclass
class EngineState:
    """What an engine reports after each control period (and at the start).

    Attributes
    ----------
    theta : ndarray, shape (n, H), rad
    base : ndarray, shape (4, 4)
        The chain's base frame.
    contacts : list of ContactForce
    pressed : ndarray of bool, shape (n,)
        Whether each module's lateral switch is pressed.
    side : ndarray of int, shape (n,)
        The pressed side (0 where none is).
    torques : dict of str to ndarray (n, H), N m
        The terms of :data:`TORQUE_TERMS` that the engine models (a missing term is zero).
    blocked, at_stop : ndarray of bool, shape (n, H)
        A hinge held by a contact, or at its stop.
    moved : bool
        Whether any hinge moved during the step.
    info : dict
        Engine-specific extras (physics steps, energy...).
    """

    theta: FloatArray
    base: FloatArray
    contacts: list[ContactForce]
    pressed: NDArray[np.bool_]
    side: NDArray[np.int64]
    torques: dict[str, FloatArray]
    blocked: NDArray[np.bool_]
    at_stop: NDArray[np.bool_]
    moved: bool
    info: dict[str, Any] = field(default_factory=dict)

    def residual(self) -> FloatArray:
        """Sum of the torque terms about each hinge, shape (n, H), N m."""
        out = np.zeros_like(self.theta)
        for v in self.torques.values():
            out = out + v
        return out


@runtime_checkable
class Engine(Protocol):
    """Advances the robot's mechanics one control period at a time.

    ``Engine(simulator)`` is built once per run from the :class:`~tendrilsim.robot.RobotSimulator`
    (its scenario, chain, shapes, modules); :meth:`start` is called once at the first contact, then
    :meth:`advance` every control period.
    """

    name: str

    def start(self, t: float, base: FloatArray, theta: FloatArray) -> EngineState:
        """The state at the first contact (nothing driven yet)."""
        ...

    def advance(self, t: float, dt: float, springs: SpringSet) -> EngineState:
        """Move the mechanics from ``t`` to ``t + dt`` under ``springs``; the state then."""
        ...


#: robot engines by the name a scenario uses (``[robot] engine``, ``tendrilsim run --engine``)
ENGINES: Registry[Any] = Registry("robot engine")
