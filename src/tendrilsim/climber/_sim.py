"""The climb: a stem that grows, a tendril at every node, grasps, pulls and anchors.

The model (``docs/climbing.md``), in short:

* The stem grows at its top at ``growth_rate``: its length is ``S(t) = S0 + g t``. Node ``k``
  sits at stem length ``s_k = first_node + (k - 1) node_spacing``, born when ``S(t) = s_k``.
* Above the last anchor (the base, at first) the stem is straight along ``+z``.
* The tendrils work one after the other, lowest first: node ``k``'s tendril starts when it is
  born and the tendril below is done. It is the tendril simulator's own run
  (:func:`tendrilsim.simulate`), in the node's frame: origin at the node, ``z`` up, turned
  about ``z`` by ``(k - 1) phyllotaxis``; the world's supports are placed in that frame.
* A tendril that grasps anchors its node at the grasp. Its free-coiling pull (Eq. 10, bounded by
  the spring's force limit against the weight it lifts) moves the node by the simulator's stem
  displacement, scaled to the stroke the force allows; the stem above the node moves with it
  (the internode below lengthens: the growth zone yields to the pull).
* So the top is at ``base + S(t) z + sum_k Delta_k frac_k(t)``: growth plus the pulls.
* The stem above the last anchor holds itself up only up to ``free_length_limit`` (Greenhill's
  self-buckling length, or ``max_free_length``): longer, the climber has ``stalled``.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.climber._result import OUTCOMES, ClimberResult, build_result
from tendrilsim.climber._scenario import ClimberScenario
from tendrilsim.errors import InputError
from tendrilsim.result import Result
from tendrilsim.scenario import Scenario

__all__ = ["ClimberSimulator", "TendrilCycle", "node_frame", "simulate_climber", "to_node_frame"]

F64 = NDArray[np.float64]
Progress = Callable[[str, float], None]


def node_frame(position: Any, azimuth: float) -> F64:
    """The node's frame (4, 4): origin at ``position`` (m), ``z`` up, turned by ``azimuth``."""
    c, s = math.cos(azimuth), math.sin(azimuth)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = np.asarray(position, dtype=float)
    return T


def to_node_frame(spec: Any, T: F64) -> Any:
    """A support entry (SI) placed in the frame ``T`` (its coordinates seen from the node)."""
    R, p = T[:3, :3], T[:3, 3]

    def point(x: Any) -> list[float]:
        out: list[float] = (R.T @ (np.asarray(x, dtype=float) - p)).tolist()
        return out

    def vector(x: Any) -> list[float]:
        out: list[float] = (R.T @ np.asarray(x, dtype=float)).tolist()
        return out

    if spec.kind == "cylinder":
        return spec.model_copy(update={"center": point(spec.center), "axis": vector(spec.axis)})
    if spec.kind == "sphere":
        return spec.model_copy(update={"center": point(spec.center)})
    if spec.kind == "plane":
        return spec.model_copy(update={"point": point(spec.point), "normal": vector(spec.normal)})
    raise InputError(  # pragma: no cover - refused when the scenario is validated
        f"support kind {spec.kind!r}: a climber places cylinders, spheres and planes"
    )


def node_problems(sc: Scenario) -> list[str]:
    """The tendril scenario's checks that depend on where its node is: nothing through the node
    (the stem, at the origin), nothing in or touching the straight start pose (t = 0); the same
    rules as :func:`tendrilsim.scenario.consistency_problems`, whose other rules (between
    fields, between supports) the climber scenario checked once, in the world frame."""
    from tendrilsim.scenario import _start_direction
    from tendrilsim.shapes import SHAPES

    td = sc.tendril
    origin = np.zeros((1, 3))
    tip = td.length * np.asarray([_start_direction(sc.circumnutation)])
    out: list[str] = []
    for i, spec in enumerate(sc.support):
        shape = SHAPES[spec.kind].from_spec(spec)
        stem = float(shape.signed_distance(origin)[0])
        name = f"support[{i}]" + (f" {spec.name!r}" if spec.name else "")
        if stem < td.radius or stem <= 0.0:
            out.append(f"{name} is {stem * 1e3:.4g} mm from the node (tendril radius "
                       f"{td.radius * 1e3:.4g} mm): the node is in or on it")  # fmt: skip
            continue
        clearance = float(shape.clearance(origin, tip)[0])
        if clearance < td.radius or clearance <= 0.0:
            depth = (td.radius - clearance) * 1e3
            azimuth = math.degrees(sc.circumnutation.start_azimuth)
            out.append(
                f"{name}: the straight tendril at t = 0 goes {depth:.4g} mm deep into it "
                f"(start azimuth {azimuth:.4g} deg in the node's frame)"
            )
    return out


@dataclass
class TendrilCycle:
    """One node's tendril: where and when it worked, what it did (SI; times are the climb's)."""

    node: int
    arclength: float  #: stem length from the base to the node, m
    born: float  #: s
    start: float  #: its search starts, s
    frame: F64  #: the node's frame when its search started (4, 4)
    result: Result | None = None  #: the tendril simulator's run (None: blocked)
    status: str = ""  #: "anchored" or a reason it was lost
    reason: str = ""
    grasp: float = math.nan  #: s
    pull_start: float = math.nan
    pull_end: float = math.nan
    end: float = math.nan  #: the cycle ends (pull end, or the tendril gave up), s
    stroke: float = 0.0  #: the pull the node received, m
    full_pull: float = 0.0  #: Eq. (10)'s l0 - l1, m
    delta: F64 = field(default_factory=lambda: np.zeros(3))  #: the node's displacement, m
    lifted_weight: float = 0.0  #: the weight the pull lifts, along the pull, N
    pull_limited_by: str = "none"
    lateral_stiffness: float = math.nan  #: 3 E I / s^3 of the stem at the node, N/m

    @property
    def anchored(self) -> bool:
        """Whether the tendril grasped and holds its node."""
        return self.status == "anchored"

    def fraction(self, t: float) -> float:
        """How much of the pull is done at ``t`` (0 before, 1 after; linear between)."""
        if not self.anchored or not math.isfinite(self.pull_start):
            return 0.0
        if t <= self.pull_start:
            return 0.0
        if t >= self.pull_end or self.pull_end <= self.pull_start:
            return 1.0
        return (t - self.pull_start) / (self.pull_end - self.pull_start)


class ClimberSimulator:
    """Runs a climber scenario: ``ClimberSimulator(scenario).run()`` gives a ClimberResult."""

    def __init__(self, scenario: ClimberScenario, progress: Progress | None = None) -> None:
        self.sc = scenario
        self.progress = progress
        c = scenario.climber
        self.c = c
        self.base = np.asarray(c.base, dtype=float)
        self.up = np.array([0.0, 0.0, 1.0])
        g = np.asarray(scenario.gravity, dtype=float)
        self.g = g
        self.q = c.stem.weight_per_length(float(np.linalg.norm(g)))  # N/m
        self.l_max = scenario.free_length_limit
        self.cycles: list[TendrilCycle] = []

    # stem kinematics ------------------------------------------------------------------------
    def stem_length(self, t: float) -> float:
        """``S(t) = S0 + g t``, m."""
        return self.c.initial_length + self.c.growth_rate * t

    def birth(self, k: int) -> float:
        """When node ``k`` appears at the top, s."""
        return max(0.0, (self.c.node_arclength(k) - self.c.initial_length) / self.c.growth_rate)

    def node_position(self, k: int, t: float) -> F64:
        """Node ``k`` (or the top: ``k = 0`` with ``s`` of the top) at time ``t``, m.

        ``base + s_k z + sum of the displacements of the anchored nodes j <= k``.
        """
        s = self.c.node_arclength(k)
        return self._carried(s, k, t)

    def top(self, t: float) -> F64:
        """The top of the stem at ``t``, m."""
        return self._carried(self.stem_length(t), 10**9, t)

    def _carried(self, s: float, k: int, t: float) -> F64:
        p = self.base + s * self.up
        for cy in self.cycles:
            if cy.node <= k and cy.anchored:
                p = p + cy.delta * cy.fraction(t)
        return p

    def stall_time(self, s_anchor: float) -> float:
        """When the stem above an anchor at stem length ``s_anchor`` outgrows the limit, s."""
        if not math.isfinite(self.l_max):
            return math.inf
        return max(0.0, (s_anchor + self.l_max - self.c.initial_length) / self.c.growth_rate)

    # one tendril ---------------------------------------------------------------------------
    def tendril_scenario(self, k: int, T: F64) -> Scenario:
        """Node ``k``'s tendril scenario with the supports in its frame ``T`` (checked as a
        tendril scenario: nothing through the node, a free start pose)."""
        base = self.sc.tendril_of(k)
        sup = [to_node_frame(s, T) for s in self.sc.support]
        sc = base.model_copy(update={"support": sup, "name": f"{self.sc.name} node {k}"})
        problems = node_problems(sc)
        if problems:
            raise InputError(problems)
        return sc

    def _cycle(self, k: int, t_free: float, s_anchor: float) -> TendrilCycle:
        born = self.birth(k)
        start = max(born, t_free)
        T = node_frame(self.node_position(k, start), (k - 1) * self.c.phyllotaxis)
        cy = TendrilCycle(k, self.c.node_arclength(k), born, start, T)
        try:
            sc = self.tendril_scenario(k, T)
        except InputError as exc:
            cy.status, cy.reason, cy.end = "blocked", "; ".join(exc.problems), start
            return cy
        from tendrilsim.behaviour.simulator import simulate

        r = simulate(sc)
        cy.result = r
        outcome = r.outcome
        duration = float(r.summary["duration"])
        if outcome != "grasped":
            cy.status, cy.end = outcome, start + duration
            cy.reason = str(r.summary.get("outcome_meaning", ""))
            return cy
        grasp = [float(t) for t, kind in zip(r.events.time, r.events.kind, strict=True)]
        kinds = r.events.kind.tolist()
        cy.grasp = start + grasp[kinds.index("grasp")]
        fc = r.summary["free_coiling"]
        cy.full_pull = float(fc["pull_distance"]) if fc.get("done") else 0.0
        if cy.full_pull > 0:
            cy.pull_start, cy.pull_end = start + r.fc_start, start + r.fc_end
        else:
            cy.pull_start = cy.pull_end = cy.grasp
        cy.end = cy.pull_end
        # the pull's direction in the world, and the weight it lifts (the stem from the last
        # anchor to the top: the node's share of the growing internode, and everything above)
        d_local = r.fc_direction if cy.full_pull > 0 else np.zeros(3)
        d = T[:3, :3] @ d_local
        above = max(self.stem_length(cy.pull_start) - cy.arclength, 0.0)
        below = cy.arclength - s_anchor
        lift = max(0.0, -float(d @ self.g) / max(float(np.linalg.norm(self.g)), 1e-300))
        W = self.q * (above + 0.5 * below) * lift if np.linalg.norm(self.g) > 0 else 0.0
        cy.lifted_weight = W
        stroke = cy.full_pull
        K = fc.get("stiffness")
        if W > 0 and K is not None and cy.full_pull > 0:
            limit = float(fc["pull_force_limit"])
            if W > limit:
                cy.status = "too_weak"
                cy.reason = (
                    f"the pull must lift {W:.4g} N, more than the spring's force limit "
                    f"{limit:.4g} N: the coil cannot hold the stem"
                )
                cy.end = cy.grasp
                return cy
            stroke = max(0.0, cy.full_pull - W / float(K))
            cy.pull_limited_by = "weight" if stroke < cy.full_pull else "none"
        cy.stroke = stroke
        cy.delta = d * stroke
        force = fc.get("pull_force_limit")
        if force is not None and stroke > 0:
            # the stem holds the node laterally: a cantilever from the last anchor, stiffness
            # 3 E I / s^3, under the spring's lateral force (at most its bound); the growing
            # internode yields along the axis
            axial = float(cy.delta @ self.up) * self.up
            lateral = cy.delta - axial
            lat = float(np.linalg.norm(lateral))
            if lat > 0:
                k_s = 3.0 * self.c.stem.bending_stiffness / max(below, 1e-12) ** 3
                f_lat = float(force) * lat / stroke
                cy.lateral_stiffness = k_s
                if f_lat / k_s < lat:
                    cy.delta = axial + lateral * (f_lat / k_s / lat)
                    cy.pull_limited_by = "stem_stiffness"
        cy.status = "anchored"
        return cy

    # the climb -----------------------------------------------------------------------------
    def run(self) -> ClimberResult:
        """Run the climb and return its result."""
        t0 = _time.perf_counter()
        outcome, reason, t_end = self.run_cycles()
        return build_result(self, outcome, reason, t_end, _time.perf_counter() - t0)

    def run_cycles(self) -> tuple[str, str, float]:
        """Run every tendril cycle (filling :attr:`cycles`); return the outcome, why, and the
        end time (s). :meth:`run` then assembles the result."""
        c = self.c
        s_anchor, t_free = 0.0, 0.0
        outcome, reason, t_end = "", "", c.duration
        reached_at = math.nan
        for k in range(1, c.max_nodes + 1):
            t_stall = self.stall_time(s_anchor)
            born = self.birth(k)
            if max(born, t_free) >= min(c.duration, t_stall):
                break
            cy = self._cycle(k, t_free, s_anchor)
            self.cycles.append(cy)
            if self.progress is not None:
                self.progress("climbing", min(1.0, cy.start / c.duration))
            if cy.anchored:
                if cy.grasp > t_stall or cy.grasp > c.duration:
                    cy.status, cy.reason = "late", "the climb had ended before it grasped"
                    cy.delta = np.zeros(3)
                    break
                s_anchor = cy.arclength
                if c.target_height is not None:
                    hit = self._reach_time(cy, c.target_height)
                    if math.isfinite(hit) and hit <= c.duration:
                        reached_at = hit
                        outcome = "reached"
                        reason = f"node {k} anchored at {c.target_height * 1e3:.6g} mm or above"
                        break
            t_free = cy.end
        if not outcome:
            t_stall = self.stall_time(s_anchor)
            used = len(self.cycles) >= c.max_nodes
            t_last = min(c.duration, self.cycles[-1].end) if used else c.duration
            if t_stall <= t_last:
                outcome, t_end = "stalled", t_stall
                last = (
                    "the base" if s_anchor == 0 else f"the anchor at stem length {s_anchor:.6g} m"
                )
                reason = (
                    f"the stem above {last} grew past its free-length limit "
                    f"({self.l_max * 1e3:.6g} mm) before a tendril anchored it"
                )
            else:
                outcome, t_end = "unfinished", t_last
                if used and t_last < c.duration:
                    reason = f"all max_nodes ({c.max_nodes}) tendrils have worked"
                else:
                    reason = f"the duration ({c.duration:.6g} s) ran out"
        else:
            t_end = reached_at
        for cy in self.cycles:  # a cycle cut short by the end of the climb
            if (cy.anchored and cy.grasp > t_end) or (not cy.anchored and cy.end > t_end):
                cy.status, cy.reason = "late", "the climb ended before it grasped"
                cy.delta, cy.end = np.zeros(3), t_end
        assert outcome in OUTCOMES
        return outcome, reason, t_end

    def _reach_time(self, cy: TendrilCycle, target: float) -> float:
        """When node ``cy.node`` reaches height ``target`` while anchored (inf: never)."""
        z0 = float(self.node_position(cy.node, cy.grasp)[2])
        if z0 >= target:
            return cy.grasp
        z1 = float(self.node_position(cy.node, cy.pull_end)[2])
        if z1 < target or z1 <= z0:
            return math.inf
        return cy.pull_start + (target - z0) / (z1 - z0) * (cy.pull_end - cy.pull_start)


def simulate_climber(scenario: ClimberScenario, progress: Progress | None = None) -> ClimberResult:
    """Run a climber scenario (see :mod:`tendrilsim.climber`) and return its result."""
    from tendrilsim._jit import ctrl_c_as_interrupt

    with ctrl_c_as_interrupt():  # a Ctrl-C inside a kernel: KeyboardInterrupt
        return ClimberSimulator(scenario, progress).run()
