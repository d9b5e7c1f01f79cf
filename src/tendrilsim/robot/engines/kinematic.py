"""The ``kinematic`` engine: hinges without inertia, moved once per control period by a hinge model.

Hinge models are registered in :data:`HINGES` (``[robot] hinge = ...``):

``statics`` (the default)
    Every hinge in quasi-static torque balance each control period, frictionless contacts: an
    active-set Newton method (:mod:`tendrilsim.robot.engines.statics._legacy`).
``statics-friction``
    The same balance with Coulomb friction at every contact and only stable balances: one
    convex program per step, solved by Clarabel (:mod:`tendrilsim.robot.engines.statics._convex`).
``kinematic``
    The first robot model's geometry (:class:`KinematicHinge`): a hinge goes where the hot spring's
    recovered length puts it (stroke over lever arm), limited by the stop and by contact; the cold
    spring does not resist and no load acts. No torques.

The equations are in ``docs/robot.md`` ("Hinge models").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim._registry import Registry
from tendrilsim.robot.engines._protocol import (
    ENGINES,
    TORQUE_TERMS,
    ContactForce,
    EngineState,
    SpringSet,
)

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.robot._sim import RobotSimulator

__all__ = ["HINGES", "KinematicEngine", "KinematicHinge"]

FloatArray = NDArray[np.float64]

#: hinge models of the kinematic engine by the name ``[robot] hinge`` uses
HINGES: Registry[Any] = Registry("hinge model")


class KinematicHinge:
    """The first robot model: a hinge goes where its hot spring's recovered length puts it.

    A spring recovers toward its active length as its martensite fraction drops; while fully
    martensite it follows the hinge (its "rest" length is the one it was stretched to). An ideal
    actuator turns its hinge at ``rate`` while driven. The stop and contacts limit the motion.
    """

    computes_torques = False

    def __init__(self, sim: RobotSimulator) -> None:
        self.sim = sim
        n, H = sim.n, sim.H
        #: length of each spring when it was last fully martensite (it follows the hinge then)
        self.rest = np.array(
            [[[m.actuator.mounted_length] * 2 for _ in range(H)] for m in sim.mods]
        )
        self.block_dir = np.zeros((n, H))

    def start(self, eng: KinematicEngine) -> dict[str, FloatArray]:
        return {}

    def advance(
        self, eng: KinematicEngine, t: float, dt: float, springs: SpringSet
    ) -> dict[str, FloatArray]:
        sim = self.sim
        frames = eng.frames
        for j, m in enumerate(sim.mods):
            for h in range(sim.H):
                target = self._target(eng, j, h, m, dt, springs)
                if target == eng.theta[j, h]:
                    continue
                angle, blocked = sim._limit_by_contact(
                    frames, eng.theta, j, h, target, bool(eng.blocked[j, h])
                )
                eng.blocked[j, h] = blocked
                if angle != eng.theta[j, h]:
                    eng.moved = True
                    eng.theta[j, h] = angle
                    sim.chain.frames_from(frames, j, eng.theta)
                eng.at_stop[j, h] = abs(eng.theta[j, h]) >= m.limit_angle - 1e-9
        return {}

    def _target(
        self, eng: KinematicEngine, j: int, h: int, m: Any, dt: float, springs: SpringSet
    ) -> float:
        """Where the springs (or the ideal actuator) would put hinge (j, h) without contact."""
        a = m.actuator
        th = float(eng.theta[j, h])
        stop = m.limit_angle
        if a.model == "ideal":
            drive = springs.drive[j, h, 0] > 0, springs.drive[j, h, 1] > 0
            if drive[0] and not drive[1]:
                th += a.rate * dt
            elif drive[1] and not drive[0]:
                th -= a.rate * dt
            return min(max(th, -stop), stop)
        lo, hi = -math.inf, math.inf
        lm, la, arm = a.mounted_length, a.active_length, m.lever_arm
        for p, sign in ((0, 1.0), (1, -1.0)):
            length = lm - sign * arm * th
            xi = float(springs.martensite[j, h, p])
            if xi >= 1.0 - 1e-12:
                self.rest[j, h, p] = max(length, la)  # cold: it follows the hinge
                continue
            recovered = la + xi * (self.rest[j, h, p] - la)  # length it pulls itself to
            bound = (lm - recovered) / arm  # sign * theta >= bound
            if sign > 0:
                lo = bound
            else:
                hi = -bound
        if lo > hi:  # both springs hot: equal austenite springs meet half-way
            th = 0.5 * (lo + hi)
        else:
            th = min(max(th, lo), hi)
        return min(max(th, -stop), stop)


HINGES.add("kinematic", KinematicHinge)


@ENGINES.register("kinematic")
class KinematicEngine:
    """No inertia: a hinge model moves the hinges once per control period (:data:`HINGES`).

    Parameters
    ----------
    sim : RobotSimulator
        The run's simulator: its scenario (``[robot] hinge``), chain, shapes and sensing.
    """

    name = "kinematic"

    def __init__(self, sim: RobotSimulator) -> None:
        self.sim = sim
        n, H = sim.n, sim.H
        self.hinge = HINGES[sim.sc.robot.hinge](sim)
        self.theta = np.zeros((n, H))
        self.base = np.eye(4)
        self.frames = sim.chain.frames(self.base, self.theta)
        self.blocked = np.zeros((n, H), dtype=bool)
        self.at_stop = np.zeros((n, H), dtype=bool)
        self.moved = False
        #: the end times of the control periods whose contact solve did not converge, s
        self.failure_times: list[float] = []

    def summary_info(self) -> dict[str, Any]:
        """What the summary's ``engine`` reports: the contact solve's periods that needed the
        energy minimisation and those that did not converge (0 in every example; the first
        such period's time, s, or None)."""
        h = self.hinge
        if not getattr(h, "computes_torques", False):
            return {}
        info = {
            "contact_minimisations": int(getattr(h, "minimisations", 0)),
            "contact_solve_failures": int(getattr(h, "failures", 0)),
            "first_contact_solve_failure": self.failure_times[0] if self.failure_times else None,
        }
        if hasattr(h, "summary_info"):
            info.update(h.summary_info())
        return info

    @property
    def computes_torques(self) -> bool:
        """Whether the hinge model balances torques (``statics``) or not (``kinematic``)."""
        return bool(self.hinge.computes_torques)

    def start(self, t: float, base: FloatArray, theta: FloatArray) -> EngineState:
        self.base = np.asarray(base, dtype=np.float64)
        self.theta = np.array(theta, dtype=np.float64)
        self.frames = self.sim.chain.frames(self.base, self.theta)
        self.moved = False
        failed = getattr(self.hinge, "failures", 0)
        torques = self.hinge.start(self)
        if getattr(self.hinge, "failures", 0) > failed:
            self.failure_times.append(float(t))
        return self._state(torques)

    def advance(self, t: float, dt: float, springs: SpringSet) -> EngineState:
        self.moved = False
        failed = getattr(self.hinge, "failures", 0)
        torques = self.hinge.advance(self, t, dt, springs)
        if getattr(self.hinge, "failures", 0) > failed:
            self.failure_times.append(float(t + dt))  # the state it leaves, at t + dt
        return self._state(torques)

    def _state(self, torques: dict[str, FloatArray]) -> EngineState:
        sim = self.sim
        pressed, info = sim._sense(self.frames)
        side = np.zeros(sim.n, dtype=np.int64)
        # the contact forces (statics), then each pressed switch's contact (it carries nothing
        # of its own: its module's force is in the first list), last, so that the loop reads
        # the switch's contact for each module
        contacts: list[ContactForce] = list(getattr(self.hinge, "contacts", []))
        force = np.zeros(sim.n)
        for c in contacts:
            force[c.module] += c.normal_force
        for j in range(sim.n):
            inf = info[j]
            if inf is None:
                continue
            sd, si, p, nrm = inf
            side[j] = sd
            contacts.append(
                ContactForce(
                    module=j, element="basal", side=sd, support=si, point=p, normal=nrm,
                    normal_force=0.0,
                )
            )  # fmt: skip
        return EngineState(
            theta=self.theta.copy(),
            base=self.base.copy(),
            contacts=contacts,
            pressed=pressed,
            side=side,
            torques={k: v.copy() for k, v in torques.items() if k in TORQUE_TERMS},
            blocked=self.blocked.copy(),
            at_stop=self.at_stop.copy(),
            moved=self.moved,
            info={
                "contact_force": force,
                "sweeps": getattr(self.hinge, "sweeps", 0),
                "contact_converged": getattr(self.hinge, "contact_converged", True),
            },
        )
