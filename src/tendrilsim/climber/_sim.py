"""The climb: a stem that grows, a tendril at every node, grasps, pulls and anchors.

The model (``docs/climbing.md``), in short:

* The stem grows at its top at ``growth_rate``: its length is ``S(t) = S0 + g t``. Node ``k``
  sits at stem length ``s_k = first_node + (k - 1) node_spacing``, born when ``S(t) = s_k``.
* The stem is an elastic body: a discretised rod (:func:`tendrilsim.mechanics.solve_rod`) of the
  stem's radius, bending stiffness and weight, clamped upright at its base, nearly inextensible,
  resting on and against the supports (their segment queries, the tendrils' contact
  tolerance). Its shape at any time is its quasi-static balance under its weight and the pulls.
* The tendrils work one after the other, lowest first: node ``k``'s tendril starts when it is
  born and the tendril below is done. It is the tendril simulator's own run
  (:func:`tendrilsim.simulate`), in the node's frame: origin at the node, ``z`` up, turned
  about ``z`` by ``(k - 1) phyllotaxis``; the world's supports are placed in that frame.
* A tendril that grasps anchors at its first contact. Its free-coiling part becomes a spring
  from the node to that anchor (Eq. 2 stiffness, the wire's force limit), unloaded at the
  grasp; over the pull its rest length closes from the chord to ``l1`` (Eq. 10), and it pulls
  the node with ``min(K stretch, F_max)``. The node goes where the rod's balance puts it: the
  tendril shortens, the stem bends toward the anchor; no internode stretches.
* Height is the rod's top, where the stem's body ends up.
* The stem above the last anchor holds itself up only up to ``free_length_limit`` (Greenhill's
  self-buckling length, or ``max_free_length``): longer, the climber has ``stalled``.
"""

from __future__ import annotations

import itertools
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
from tendrilsim.mechanics import RodSpring, solve_rod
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
    stroke: float = 0.0  #: how much the spring's chord shortened over the pull, m
    full_pull: float = 0.0  #: Eq. (10)'s l0 - l1, m
    delta: F64 = field(default_factory=lambda: np.zeros(3))  #: the node's move over the pull, m
    anchor: F64 = field(default_factory=lambda: np.full(3, np.nan))  #: the grasp point, m
    chord: float = math.nan  #: node to anchor at the grasp (the unloaded spring), m
    closed: float = math.nan  #: the spring's rest length at the end of the pull (l1), m
    stiffness: float = math.nan  #: the spring's K, N/m (Eq. 2; a rigid link without G)
    force_limit: float = math.inf  #: its force bound F_max, N
    force: float = 0.0  #: its tension at the end of the pull, in the stem's balance, N
    pull_limited_by: str = "none"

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

    def spring(self, index: int, t: float) -> RodSpring:
        """Its free-coiling spring at ``t`` on rod point ``index``: the rest length closes from
        the chord to ``l1`` over the pull."""
        rest = self.chord - self.fraction(t) * max(self.chord - self.closed, 0.0)
        a = (float(self.anchor[0]), float(self.anchor[1]), float(self.anchor[2]))
        return RodSpring(index, a, rest, self.stiffness, self.force_limit)


@dataclass
class StemShape:
    """The stem's balance at one time: its rod points and their stem lengths (SI)."""

    time: float
    arclength: F64  #: (P,) m
    points: F64  #: (P, 3) m
    forces: dict[int, float] = field(default_factory=dict)  #: each held node's spring tension, N
    converged: bool = True
    stable: bool = True
    penetration: float = 0.0  #: m
    contacts: list[NDArray[np.bool_]] = field(default_factory=list)  #: held segments per support

    def at(self, s: float) -> F64:
        """The stem's point at stem length ``s`` (m; linear between the rod's points)."""
        return np.array([np.interp(s, self.arclength, self.points[:, i]) for i in range(3)])


class ClimberSimulator:
    """Runs a climber scenario: ``ClimberSimulator(scenario).run()`` gives a ClimberResult."""

    def __init__(self, scenario: ClimberScenario, progress: Progress | None = None) -> None:
        from tendrilsim.shapes import SHAPES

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
        self.solids = [SHAPES[sp.kind].from_spec(sp) for sp in scenario.support]
        # the deepest the stem may go into a support: the tendrils' contact tolerance, at least
        # 1e-4 of the stem's radius (a penalty contact; the result reports the deepest)
        self.tolerance = max(scenario.tendril.coiling.contact_tolerance, 1e-4 * c.stem.radius)
        self.EA = c.stem.young_modulus * c.stem.area
        self._shapes: dict[float, StemShape] = {}
        self._last: StemShape | None = None
        self.solves = 0

    # stem kinematics ------------------------------------------------------------------------
    def stem_length(self, t: float) -> float:
        """``S(t) = S0 + g t``, m."""
        return self.c.initial_length + self.c.growth_rate * t

    def birth(self, k: int) -> float:
        """When node ``k`` appears at the top, s."""
        return max(0.0, (self.c.node_arclength(k) - self.c.initial_length) / self.c.growth_rate)

    def grid(self, S: float) -> F64:
        """The rod's points' stem lengths for a stem of length ``S`` (m): the base, every node
        below the top and ``climber.stem.segments`` segments per node spacing between them."""
        c = self.c
        cuts = [0.0]
        k = 1
        while c.node_arclength(k) < S - 1e-12:
            cuts.append(c.node_arclength(k))
            k += 1
        if S - cuts[-1] > 1e-12:
            cuts.append(S)
        out = [np.zeros(1)]
        for a, b in itertools.pairwise(cuts):
            n = max(1, math.ceil(c.stem.segments * (b - a) / c.node_spacing - 1e-9))
            out.append(np.linspace(a, b, n + 1)[1:])
        return np.concatenate(out)

    def shape(self, t: float) -> StemShape:
        """The stem's balance at ``t``: the rod under its weight, the springs of the tendrils
        that hold it at ``t``, against the supports (cached by time)."""
        got = self._shapes.get(t)
        if got is not None:
            return got
        S = self.stem_length(t)
        s = self.grid(S)
        if s.shape[0] < 2:
            shp = StemShape(t, s, self.base[None, :].copy())
            self._shapes[t] = shp
            return shp
        springs, held = [], []
        for cy in self.cycles:
            if cy.anchored and cy.grasp <= t and cy.arclength <= S + 1e-12:
                i = int(np.argmin(np.abs(s - cy.arclength)))
                springs.append(cy.spring(i, t))
                held.append(cy.node)
        initial = None
        last = self._last
        if last is not None and last.points.shape[0] >= 2:
            # the previous balance, at the new stem lengths; the top beyond it straight on
            P = np.array([np.interp(s, last.arclength, last.points[:, i]) for i in range(3)]).T
            beyond = s > last.arclength[-1]
            if beyond.any():
                tip = last.points[-1] - last.points[-2]
                tip /= max(float(np.linalg.norm(tip)), 1e-300)
                P[beyond] = last.points[-1] + (s[beyond] - last.arclength[-1])[:, None] * tip
            initial = P
        contacts = None
        if last is not None and last.contacts:
            # the previous balance's contacts, by stem length (segment midpoints)
            mid = 0.5 * (s[:-1] + s[1:])
            contacts = []
            for old in last.contacts:
                m = np.zeros(mid.shape[0], dtype=bool)
                if old.any():
                    idx = np.searchsorted(last.arclength, mid) - 1
                    ok = (idx >= 0) & (idx < old.shape[0])
                    m[ok] = old[idx[ok]]
                contacts.append(m)
        st = self.c.stem
        sol = solve_rod(
            np.diff(s), base=self.base, base_direction=self.up,
            bending_stiffness=st.bending_stiffness, axial_stiffness=self.EA,
            load_per_length=self.q * self.g / max(float(np.linalg.norm(self.g)), 1e-300),
            springs=springs, solids=self.solids, radius=st.radius,
            tolerance=max(self.tolerance, 1e-12), initial=initial, contacts=contacts,
        )  # fmt: skip
        self.solves += 1
        shp = StemShape(t, s, sol.points, dict(zip(held, sol.spring_forces.tolist(), strict=True)),
                        sol.converged, sol.stable, sol.penetration, sol.contacts)  # fmt: skip
        self._shapes[t] = shp
        self._last = shp
        return shp

    def node_position(self, k: int, t: float) -> F64:
        """Node ``k`` at time ``t`` (born by then), m: its point of the stem's balance."""
        return self.shape(t).at(self.c.node_arclength(k))

    def top(self, t: float) -> F64:
        """The top of the stem at ``t``, m."""
        return self.shape(t).points[-1].copy()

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
        # the anchor: the first contact, in the world; the spring: unloaded at the grasp (the
        # chord from the node), closing to l1 (Eq. 10) over the pull
        fc_point = np.asarray(r.summary["first_contact"]["point"], dtype=float)
        cy.anchor = T[:3, :3] @ fc_point + T[:3, 3]
        x0 = self.node_position(k, cy.grasp)
        cy.chord = float(np.linalg.norm(x0 - cy.anchor))
        cy.closed = float(fc["l1"]) if cy.full_pull > 0 else cy.chord
        K = fc.get("stiffness")
        if K is not None:
            cy.stiffness = float(K)
            cy.force_limit = float(fc["pull_force_limit"])
        else:  # the paper's kinematic pull: a link as stiff as the stem, of unbounded force
            cy.stiffness = self.EA / max(float(fc["l0"]), 1e-12)
            cy.force_limit = math.inf
        cy.status = "anchored"
        self.cycles.append(cy)  # its spring holds the stem from the grasp on
        try:
            end = self.shape(cy.pull_end)
        finally:
            self.cycles.pop()
        x1 = end.at(cy.arclength)
        cy.delta = x1 - x0
        cy.stroke = cy.chord - float(np.linalg.norm(x1 - cy.anchor))
        cy.force = end.forces.get(k, 0.0)
        if cy.force <= 0.0:
            cy.pull_limited_by = "none"  # the spring closed: the node followed the whole pull
        elif cy.force >= cy.force_limit * (1 - 1e-12):
            cy.pull_limited_by = "force_limit"  # it pulls at its bound, held by the stem
        else:
            cy.pull_limited_by = "stem"  # its linear force balances the stem's weight, stiffness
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
                    self._shapes.clear()  # its spring no longer holds the stem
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
                self._shapes.clear()
        assert outcome in OUTCOMES
        return outcome, reason, t_end

    def _reach_time(self, cy: TendrilCycle, target: float) -> float:
        """When node ``cy.node`` reaches height ``target`` while anchored (inf: never): at the
        grasp, or during its pull (the first crossing, to 1e-9 s, by bisection of the stem's
        balances)."""
        z0 = float(self.node_position(cy.node, cy.grasp)[2])
        if z0 >= target:
            return cy.grasp
        z1 = float(self.node_position(cy.node, cy.pull_end)[2])
        if z1 < target:
            return math.inf
        lo, hi = cy.pull_start, cy.pull_end
        for _ in range(60):  # bounded: 2^-60 of the pull's duration
            if hi - lo <= 1e-9:
                break
            mid = 0.5 * (lo + hi)
            if float(self.node_position(cy.node, mid)[2]) >= target:
                hi = mid
            else:
                lo = mid
        return hi


def simulate_climber(scenario: ClimberScenario, progress: Progress | None = None) -> ClimberResult:
    """Run a climber scenario (see :mod:`tendrilsim.climber`) and return its result."""
    from tendrilsim._jit import ctrl_c_as_interrupt

    with ctrl_c_as_interrupt():  # a Ctrl-C inside a kernel: KeyboardInterrupt
        return ClimberSimulator(scenario, progress).run()
