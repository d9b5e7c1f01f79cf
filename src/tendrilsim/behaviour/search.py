"""The search: circumnutation until the straight tendril first comes within reach of a shape.

The law that moves the stem (one class per ``[circumnutation] mode``, registered in
:data:`SEARCH_MODES`) lives in the trajectory floor (:mod:`tendrilsim.trajectory.circumnutation`),
because results rebuild the chain from it; this module finds the first contact along it, exactly
(the Lipschitz root search of :mod:`tendrilsim.behaviour._roots`, guaranteed to find the first
touch) or by the paper's fixed steps (:mod:`tendrilsim.behaviour.stepping`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.behaviour._pieces import STRAIGHT, straight_clearance
from tendrilsim.behaviour._roots import split_first_root
from tendrilsim.behaviour._touch import Touch
from tendrilsim.behaviour.stepping import step_search
from tendrilsim.trajectory.circumnutation import (
    SEARCH_MODES,
    Cone3D,
    Growth,
    SearchLaw,
    Sweep2D,
    register_mode,
)

__all__ = ["SEARCH_MODES", "Cone3D", "Search", "SearchLaw", "Sweep2D", "register_mode"]

F64 = NDArray[np.float64]


@dataclass
class Search:
    """The search of one run.

    Parameters
    ----------
    law : SearchLaw
        How the stem turns.
    growth : Growth
        How the tendril grows while it searches.
    periods : float
        The search gives up after ``periods`` periods of the law.
    sections : int
        Number of sections.
    length : float
        Length at ``t = 0`` (m).
    method : {"exact", "stepping"}
    tolerance : float
        Clearance counted as touching, m (the exact method's tolerance).
    target : float
        Contact distance: tendril radius + tolerance, m.
    angle_step : float
        Stepping: base rotation per step, rad.
    """

    law: SearchLaw
    growth: Growth
    periods: float
    sections: int
    length: float
    method: str
    tolerance: float
    target: float
    angle_step: float

    @property
    def t_max(self) -> float:
        """When the search gives up, s."""
        return self.periods * self.law.period

    def base(self, t: float, origin: F64) -> F64:
        """Stem pose (4, 4) at time ``t``."""
        B = self.law.rotation(t)
        B[:3, 3] = origin
        return B

    def length_at(self, t: float) -> float:
        """Tendril length at time ``t``, m."""
        return self.growth.length(t, self.length)

    def _refine_step(
        self, t: float, dt: float, law: F64, growth: F64, table: F64, origin: F64
    ) -> float:
        """The touching time within the step that detected it, by bisection (stepping search).

        The fixed steps find the step in which the tendril first comes within reach; a grazing
        touch's point along the tendril moves by ``sqrt(2 eps / kappa)`` for an overshoot ``eps``,
        so the time is refined inside that step (to 1e-9 of it) before the contact is taken.
        """
        if t <= 0.0:
            return t
        R, p1 = np.empty((4, 4)), np.empty(3)

        def touching(x: float) -> bool:
            c, _, _ = straight_clearance(x, law, growth, table, origin, self.length, R, p1)
            return bool(c <= self.target)

        lo, hi = max(t - dt, 0.0), t
        if touching(lo):
            return lo
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if touching(mid):
                hi = mid
            else:
                lo = mid
            if hi - lo <= 1e-9 * dt:
                break
        return hi

    def first_touch(
        self, table: F64, shapes: Sequence[Any], origin: F64
    ) -> tuple[Touch | None, float]:
        """The first contact and the tendril's length then (or at ``t_max`` if none).

        ``table`` is the packed shape table, ``shapes`` the geometry objects (their
        ``closest_points`` gives the contact point and normal).
        """
        if table.shape[0] == 0:
            return None, self.length_at(self.t_max)
        law, growth = self.law.pack(), self.growth.pack()
        ls = self.length / self.sections
        # [0, t_max] in windows of one period: Ctrl-C is answered between them (a compiled
        # kernel cannot be interrupted), and each root search is bounded (MAX_EVALUATIONS)
        t, t0 = math.nan, 0.0
        dt = self.law.step_time(self.angle_step)
        while math.isnan(t) and t0 < self.t_max:
            t1 = min(t0 + self.law.period, self.t_max)
            if self.method == "exact":
                grows = self.growth.rate > 0
                L_max = self.growth.maximum if grows else self.length
                t, _, _ = split_first_root(
                    STRAIGHT, t1, self.law.period / 64.0, self.law.speed_bound(self.periods),
                    0.0, self.growth.rate, L_max, 4.0 * ls, self.tolerance, self.target, law,
                    growth, table, origin, np.eye(4), 0.0, ls, t0,
                )  # fmt: skip
            else:
                t = step_search(
                    dt, t1, self.target, law, growth, table, origin, self.length,
                    math.ceil(t0 / dt - 1e-9),
                )  # fmt: skip
            t0 = t1
        if self.method != "exact" and not math.isnan(t):
            t = self._refine_step(t, dt, law, growth, table, origin)
        if math.isnan(t):
            return None, self.length_at(self.t_max)
        B = self.base(t, origin)
        L = self.length_at(t)
        ls = L / self.sections
        p1 = origin + L * B[:3, 2]
        _, _, shape = straight_clearance(
            t, law, growth, table, origin, self.length, np.empty((4, 4)), np.empty(3)
        )
        cp = shapes[shape].closest_points(origin, p1)
        s = max(float(cp.t[0]) * L, 0.0)
        section = min(int(s / ls), self.sections - 1)
        touch = Touch(t, section, shape, cp.on_segment[0], cp.normal[0], s, float(cp.clearance[0]))
        return touch, L
