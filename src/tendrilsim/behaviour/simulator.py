"""The tendril simulator: the state machine of the paper's Fig. 7.

::

    SEARCH ──touch──> RULES ──none applies──> COILING ──grasped──> FREE_COILING ──> DONE
       │                │                        │
       └─no touch──> DONE   └─a rule applies──> DONE  └─limit / obstructed / stopped──> DONE

Each state is one method of :class:`Simulator` and one module of :mod:`tendrilsim.behaviour`:
the search (:mod:`~tendrilsim.behaviour.search`, along a circumnutation law), the support rules
(:mod:`~tendrilsim.behaviour.rules`), coiling (:mod:`~tendrilsim.behaviour.coiling`, driven by
a controller of :mod:`~tendrilsim.behaviour.control`) and free coiling
(:mod:`~tendrilsim.behaviour.free_coiling`). See ``docs/scenario.md`` for the rules and
``docs/paper-comparison.md`` for how they reproduce the paper's cases.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from tendrilsim import mechanics as mech
from tendrilsim.behaviour import _coil_laws as CL
from tendrilsim.behaviour import coiling as C
from tendrilsim.behaviour._body import RESOLUTION, body_reset, new_body
from tendrilsim.behaviour._dispatch import frames_and_clearance
from tendrilsim.behaviour._touch import Touch, Touches
from tendrilsim.behaviour.control import CONTROLLERS, Bend, Contact, ControllerBase, Reflex, Stop
from tendrilsim.behaviour.free_coiling import Pull, free_coiling_numbers, plan_pull
from tendrilsim.behaviour.rules import RuleInput, first_rule
from tendrilsim.behaviour.search import Search
from tendrilsim.errors import InputError
from tendrilsim.geometry import ClosestPoints, chain_self_distance
from tendrilsim.kinematics import chain_frames
from tendrilsim.result import (
    FORMAT_VERSION,
    OUTCOMES,
    PHASES,
    Event,
    Events,
    Result,
)
from tendrilsim.scenario import Scenario
from tendrilsim.shapes import SHAPES, shape_table
from tendrilsim.summary import (
    Bending,
    Capstan,
    CoilGap,
    Demand,
    FinalState,
    FirstContact,
    FreeCoilingInfo,
    Summary,
    SupportInfo,
    TendrilInfo,
)
from tendrilsim.trajectory import SEARCH_MODES, Growth, tips_into

__all__ = ["Simulator", "State", "simulate"]

Progress = Callable[[str, float], None]
F64 = NDArray[np.float64]

# sample phases of Result.phase
_SEARCH, _COILING, _FREE_COILING, _STOPPED = range(4)


class State(enum.Enum):
    """The simulator's states (paper Fig. 7)."""

    SEARCH = "search"
    RULES = "rules"
    COILING = "coiling"
    FREE_COILING = "free_coiling"
    DONE = "done"


@dataclass
class _Run:
    """What a run changes (the model -- the scenario -- stays fixed)."""

    k: F64
    phi: F64
    bend_start: F64
    bend_end: F64
    touch: Touch | None = None  # the first touch
    touches: Touches = field(default_factory=Touches.empty)  # the first and every later one
    outcome: str = ""
    stop_reason: str = ""
    t_search: float = 0.0  # when the search ended, s
    t_end: float = 0.0  # when the run ended, s
    base: F64 = field(default_factory=lambda: np.eye(4))  # stem pose after the search
    fc_info: dict[str, Any] | None = None
    pull: Pull = field(default_factory=Pull)
    law: str = "none"  # the coiling law that ran (set by the COILING state)
    law_bend: F64 = field(default_factory=lambda: np.zeros(0))  # the law's bending per section
    self_distance: float = math.inf  # of the coil, m (inf: nothing within reach)
    body_hit: F64 = field(default_factory=lambda: np.full(4, np.nan))  # where it met itself


class Simulator:
    """Runs one scenario: ``Simulator(scenario).run()`` returns a :class:`~tendrilsim.Result`.

    Parameters
    ----------
    scenario : Scenario
        A validated scenario (SI units).
    progress : callable, optional
        Called as ``progress(phase, fraction)`` while the run goes on (for a progress bar).
    """

    def __init__(self, scenario: Scenario, progress: Progress | None = None) -> None:
        self.sc = scenario
        self.progress = progress
        td = scenario.tendril
        self.n = td.sections
        self.ls = td.section_length
        self.L = td.length
        self.limit = td.limit_angle
        self.target = td.radius + scenario.coiling.contact_tolerance
        self.kinds = [SHAPES[s.kind] for s in scenario.support]
        self.shapes = [k.from_spec(s) for k, s in zip(self.kinds, scenario.support, strict=True)]
        self.roles = [s.role for s in scenario.support]
        self.table = shape_table(self.shapes, [k.name for k in self.kinds], self.roles)
        cn = scenario.circumnutation
        self.law = SEARCH_MODES[cn.mode].from_scenario(cn)
        self.growth = Growth(
            td.growth_rate, td.length, td.max_length if td.max_length is not None else td.length
        )
        self.searcher = Search(
            self.law, self.growth, cn.max_periods, self.n, td.length, scenario.coiling.method,
            scenario.coiling.contact_tolerance, self.target, scenario.coiling.angle_step,
        )  # fmt: skip
        self.origin = np.zeros(3)
        self.events: list[Event | Events] = []  # in order; Events: the coiling's contacts

    # ---------------------------------------------------------------------------------------------
    def _closest(self, shape: int, p0: F64, p1: F64) -> ClosestPoints:
        return self.shapes[shape].closest_points(p0, p1)

    def _event(self, time: float, kind: str, touch: Touch | None = None, section: int = -1) -> None:
        if touch is None:
            self.events.append(Event(time, kind, section))
        else:
            p = touch.point
            self.events.append(
                Event(
                    time, kind, touch.section, (float(p[0]), float(p[1]), float(p[2])), touch.shape
                )
            )

    def _all_events(self) -> Events:
        """The events so far, in order, as one :class:`~tendrilsim.result.Events`."""
        parts: list[Events] = []
        single: list[Event] = []
        for e in self.events:
            if isinstance(e, Event):
                single.append(e)
            else:
                parts += [Events.of(single), e]
                single = []
        return Events.concat([*parts, Events.of(single)])

    def _grow_to(self, length: float) -> None:
        """The tendril's length when the search stops (it grows only while it searches)."""
        self.L = length
        self.ls = length / self.n

    def _progress(self, phase: str, fraction: float) -> None:
        if self.progress is not None:
            self.progress(phase, fraction)

    # ---------------------------------------------------------------------------------------------
    # the states

    def _search(self, run: _Run) -> State:
        """SEARCH: circumnutation until the straight tendril first comes within reach."""
        touch, length = self.searcher.first_touch(self.table, self.shapes, self.origin)
        self._grow_to(length)
        self._progress("coiling", 0.25)
        run.t_search = touch.time if touch is not None else self.searcher.t_max
        run.base = self.searcher.base(run.t_search, self.origin)
        run.t_end = run.t_search
        if touch is None:
            run.outcome = "not_found"
            self._event(run.t_end, "not_found")
            return State.DONE
        self._event(touch.time, "contact", touch)
        run.touch, run.touches = touch, Touches.of(touch)
        return State.RULES

    def _rules(self, run: _Run) -> State:
        """RULES: the support rules decide on the first touch whether to coil."""
        assert run.touch is not None
        touch = run.touch
        spec = self.sc.support[touch.shape]
        radius = self.kinds[touch.shape].wrap_radius(self.shapes[touch.shape])
        rule = first_rule(RuleInput(touch, spec, self.sc.tendril, self.n, radius))
        if rule is None:
            return State.COILING
        run.outcome = rule.outcome
        self._event(touch.time, rule.event, touch)
        return State.DONE

    def _coiling(self, run: _Run) -> State:
        """COILING: the controller bends the sections one by one from the first touch."""
        assert run.touch is not None
        first = run.touch
        name = self.sc.coiling.controller
        cls = CONTROLLERS[name]
        run.law = self._law_for(first, run.base)
        run.law_bend = np.full(self.n, np.nan)
        if run.law == "elastic" and not self._presses(first, run):
            # its own curve encloses the support without pressing on it (docs/scenario.md)
            run.outcome = "no_grip"
            self._event(first.time, "no_grip", first)
            return State.DONE
        if run.law != "touch":
            driver = None if cls is Reflex else (cls(), name)
            status, table, m, t_end = self._coil_by_law(first, run, driver)
        elif cls is Reflex:
            status, table, m, t_end = self._reflex(first, run)
        else:
            status, table, m, t_end = self._drive(cls(), name, first, run)
        n = self.n
        run.t_end = t_end
        rows = table[:m]  # one touch each
        run.touches = Touches.of(first, rows)
        # their events, as arrays: "obstructed" on an obstacle or another shape
        shape = rows[:, 2].astype(np.int64)
        obstacle = np.array([role == "obstacle" for role in self.roles], dtype=bool)
        other = obstacle[shape] | (shape != first.shape)
        self.events.append(
            Events(
                rows[:, 0],
                np.where(other, "obstructed", "coil_contact"),
                rows[:, 1].astype(np.int64),
                rows[:, 3:6],
                shape,
            )
        )
        if status == C.LIMIT_REACHED or (
            status == C.GRASPED
            and not np.isnan(run.bend_end[n - 1])
            and run.touches[-1].section < n - 1
        ):
            self._event(t_end, "limit", section=int(np.nanargmax(run.bend_end)))
        if status == _STOP:
            run.outcome = "stopped"
            self._event(t_end, "stop", section=run.touches[-1].section)
            return State.DONE
        run.outcome = {
            C.GRASPED: "grasped", C.LIMIT_REACHED: "limit_reached", C.OBSTRUCTED: "obstructed",
            C.SELF_CONTACT: "self_contact",
        }[status]  # fmt: skip
        if status == C.SELF_CONTACT:
            run.stop_reason = self._body_reason(run)
            self._event(t_end, "self_contact", section=int(run.body_hit[0]))
            return State.DONE
        if run.outcome != "grasped":
            return State.DONE
        # the grasp criterion: no self-contact, and at least min_turns about the support's axis
        turns = self._turns(run)
        run.self_distance = self._coil_self_distance(run)
        if run.self_distance < 2.0 * self.sc.tendril.radius * (1.0 - 1e-6):
            run.outcome = "self_contact"
            run.stop_reason = (
                f"the finished coil's turns lie {run.self_distance * 1e3:.4g} mm apart, closer "
                f"than the tendril's diameter {2e3 * self.sc.tendril.radius:.4g} mm"
            )
            self._event(t_end, "self_contact", run.touches[-1])
            return State.DONE
        if turns < self.sc.coiling.min_turns:
            run.outcome = "short_wrap"
            self._event(t_end, "short_wrap", run.touches[-1])
            return State.DONE
        self._event(t_end, "grasp", run.touches[-1])
        return State.FREE_COILING

    def _free_coiling(self, run: _Run) -> State:
        """FREE_COILING: the FC part coils into a spring and pulls the stem (Eq. 10)."""
        fc = self.sc.free_coiling
        info = self._fc_numbers(run)
        first = run.touches[0]
        l0, l1 = info["l0"], info["l1"]
        if fc.enabled and l0 > l1:
            run.pull = plan_pull(first.section, l0, l1, run.t_end, fc.duration, run.base[:3, 2])
            self._event(run.pull.start, "fc_start", section=first.section)
            self._event(run.pull.end, "fc_end", section=first.section)
            run.t_end = run.pull.end
            info["done"] = True
        return State.DONE

    _STATES: ClassVar[dict[State, Callable[[Simulator, _Run], State]]] = {
        State.SEARCH: _search,
        State.RULES: _rules,
        State.COILING: _coiling,
        State.FREE_COILING: _free_coiling,
    }

    # ---------------------------------------------------------------------------------------------
    def run(self) -> Result:
        """Run the scenario and return its result."""
        n = self.n
        run = _Run(np.zeros(n), np.zeros(n), np.full(n, np.nan), np.full(n, np.nan))
        self.events = [Event(0.0, "start")]
        self._progress("search", 0.0)
        state = State.SEARCH
        for _ in range(len(State)):  # every state is visited at most once
            if state is State.DONE:
                break
            state = self._STATES[state](self, run)
        if run.touch is not None:
            self._fc_numbers(run)
        return self._result(run)

    def _fc_numbers(self, run: _Run) -> dict[str, Any]:
        """The free-coiling numbers of the first touch (reported for every touched run)."""
        if run.fc_info is None:
            run.fc_info = free_coiling_numbers(run.touches[0].arclength, self.sc.free_coiling)
        return run.fc_info

    # ---------------------------------------------------------------------------------------------
    # coiling: the compiled reflex, or any controller driven from Python

    def _coil_args(self) -> tuple[Any, ...]:
        co = self.sc.coiling
        return (
            self.n, self.ls, self.limit, self.target, co.contact_tolerance, self.table,
            co.method == "stepping", co.angle_step, self.law.planar, co.rate, C.LAW_TOUCH,
        )  # fmt: skip

    def _body(self, first: Touch, run: _Run) -> tuple[Any, ...]:
        """The tendril's body while it coils (:mod:`tendrilsim.behaviour._body`): the still part
        starts as the straight stem from the base to the section after the first touch; with
        radius 0 (the paper's idealisation) nothing is checked."""
        r, tol = self.sc.tendril.radius, self.sc.coiling.contact_tolerance
        P, S, cnt, dev = new_body(self.n)
        start = self._start_frame(first, run)[:3, 3].copy()
        body_reset(P, S, cnt, dev, run.base[:3, 3].copy(), start, (first.section + 1) * self.ls)
        thr = 2.0 * r - max(tol, 2e-6 * r) if r > 0.0 else 0.0
        params = np.array([thr, 2.0 * self.ls + math.pi * r, RESOLUTION * r])
        return P, S, cnt, dev, params, run.body_hit

    def _body_reason(self, run: _Run) -> str:
        """Where the tendril met itself, in words (from ``run.body_hit``)."""
        b, s_move, s0, s1 = (float(v) for v in run.body_hit)
        ls, mm = self.ls, 1e3
        first = run.touches[0].section
        if s0 == 0.0:
            what = f"its own stem (sections 0-{first}, from the base to the first contact)"
        else:
            i0, i1 = round(s0 / ls), max(round(s1 / ls) - 1, round(s0 / ls))
            what = f"its own coiled part (section{'s' if i1 > i0 else ''} {i0}" + (
                f"-{i1})" if i1 > i0 else ")"
            )
        moving = "bending" if s_move < (b + 1) * ls else "straight rest beyond it"
        return (
            f"section {int(b)} stopped bending: its {moving} (from {s_move * mm:.4g} mm of arc "
            f"length) met {what}"
        )

    def _start_frame(self, first: Touch, run: _Run) -> F64:
        """Frame at the start of the section after the first touch (the tendril is straight)."""
        F = run.base.copy()
        F[:3, 3] += run.base[:3, 2] * (first.section + 1) * self.ls
        return F

    def _reflex(self, first: Touch, run: _Run) -> tuple[int, F64, int, float]:
        """The paper's reflex, compiled (:func:`tendrilsim.behaviour.coiling.coil_loop`)."""
        n = self.n
        F = self._start_frame(first, run)
        table = np.empty((n + 1, len(C.TOUCH_COLUMNS)))
        normal = first.normal.copy()
        touched, t, m = first.section, first.time, 0
        chunk = max(1000, n // 50) if n <= 100_000 else 1000  # back to Python often (Ctrl-C)
        n_, ls, limit, target, tol, shapes, stepping, dtheta, planar, rate, law = self._coil_args()
        body = self._body(first, run)
        while True:
            status, m, t, touched = C.coil_loop(
                F, normal, touched, first.shape, n_, ls, limit, target, tol, shapes, stepping,
                dtheta, planar, rate, law, t, run.k, run.phi, run.bend_start, run.bend_end,
                table, m, touched + 1 + chunk, *body,
            )  # fmt: skip
            if status != C.PAUSED:
                return status, table, m, t
            self._progress("coiling", 0.25 + 0.5 * (touched + 1) / n)

    def _drive(
        self, controller: ControllerBase, name: str, first: Touch, run: _Run
    ) -> tuple[int, F64, int, float]:
        """Any other controller: called once per contact; ``Bend`` bends that section with the
        coiling law (:func:`tendrilsim.behaviour.coiling.coil_section`), ``Stop`` stops."""
        n = self.n
        F = self._start_frame(first, run)
        table = np.empty((n + 1, len(C.TOUCH_COLUMNS)))
        normal = first.normal.copy()
        touched, t, m = first.section, first.time, 0
        _, ls, limit, target, tol, shapes, stepping, dtheta, planar, rate, law = self._coil_args()
        controller.reset(n)
        contact = _contact_of(first)
        last_bent = first.section
        body = self._body(first, run)
        for _ in range(n + 1):  # every Bend moves on by one section at least
            cmd = self._command(controller, name, contact, touched, last_bent)
            if isinstance(cmd, str):
                run.stop_reason = cmd
                return _STOP, table, m, t
            if cmd < 0:  # no command at the tip
                return C.GRASPED, table, m, t
            u = cmd
            F[:3, 3] += F[:3, 2] * (u - touched - 1) * self.ls  # the sections between: straight
            status, m, t, now = C.coil_section(
                F, normal, u, first.shape, n, ls, limit, target, tol, shapes, stepping, dtheta,
                planar, rate, law, t, run.k, run.phi, run.bend_start, run.bend_end, table, m,
                *body,
            )  # fmt: skip
            last_bent = max(u, now)
            if status != C.TOUCHED:
                return status, table, m, t
            touched = now
            contact = _contact_of_row(table[m - 1])
            self._progress("coiling", 0.25 + 0.5 * (touched + 1) / n)
        raise AssertionError("unreachable: a Bend always moves on")  # pragma: no cover

    # ---------------------------------------------------------------------------------------------
    # coiling by a law (geodesic, tight, elastic): tendrilsim.behaviour._coil_laws

    def _law_for(self, first: Touch, base: F64) -> str:
        """The coiling law that applies to this touch (``touch`` where a law cannot)."""
        law = self.sc.coiling.law
        kind, shape = self.kinds[first.shape], self.shapes[first.shape]
        wrap = kind.wrap_axis(shape)
        if law == "touch" or wrap is None or kind.wrap_radius(shape) is None:
            return "touch"  # the laws follow a curve on a cylinder: a shape with a wrap axis
        if self.law.planar:
            axis = np.asarray(wrap[1], dtype=float)
            if abs(float(axis @ base[:3, 1])) < 1 - 1e-9:
                return "touch"  # a planar tendril can wind only about an axis normal to its plane
        return law

    def _wrap_geometry(self, shape: int) -> tuple[F64, F64, float, float]:
        """Axis point, unit axis, support radius and half length of a shape that has a wrap
        axis (m)."""
        kind, geom = self.kinds[shape], self.shapes[shape]
        wrap, radius = kind.wrap_axis(geom), kind.wrap_radius(geom)
        assert wrap is not None and radius is not None
        center, axis = (np.ascontiguousarray(v, dtype=float) for v in wrap)
        half = float(getattr(geom, "half_length", math.inf))
        return center, axis / np.linalg.norm(axis), float(radius), half

    def _arrival_heading(self, first: Touch, run: _Run) -> float:
        """The straight tendril's heading at the first contact, rad from the support's axis
        (what :func:`tendrilsim.behaviour._coil_laws.plan_coil` starts from)."""
        if self.law.planar:
            return 0.5 * math.pi
        center, axis, _, _ = self._wrap_geometry(first.shape)
        w = np.asarray(first.point, float) - center
        w -= (w @ axis) * axis
        e_psi = np.cross(axis, w / np.linalg.norm(w))
        t = run.base[:3, 2]
        return math.atan2(abs(float(t @ e_psi)), abs(float(t @ axis)))

    def _elastic_kappa(self) -> float:
        kappa0 = self.sc.coiling.kappa0
        assert kappa0 is not None  # the scenario requires it for law = "elastic"
        return kappa0

    def _presses(self, first: Touch, run: _Run) -> bool:
        """Whether an elastic tendril presses on the support (:func:`CL.elastic_grips`)."""
        _, _, radius, _ = self._wrap_geometry(first.shape)
        a = radius + self.sc.tendril.radius
        return CL.elastic_grips(
            a, self._elastic_kappa(), self._arrival_heading(first, run),
            self.sc.coiling.curvature_frame,
        )  # fmt: skip

    def _plan(
        self, run: _Run, F: F64, contact: F64, shape: int, b0: int
    ) -> tuple[int, int, F64, F64]:
        """The law's arcs of sections ``b0 ..`` from frame ``F`` (not changed)."""
        n, r = self.n, self.sc.tendril.radius
        co = self.sc.coiling
        center, axis, radius, half = self._wrap_geometry(shape)
        gap = co.pitch if co.pitch is not None else 2.0 * r
        heading = turn = 0.0
        if run.law == "elastic":
            kappa0 = self._elastic_kappa()
            heading = CL.elastic_heading(radius + r, kappa0, co.curvature_frame, co.twist_ratio)
            turn = CL.elastic_turn_curvature(radius + r, kappa0, heading)
        kp, pp = np.zeros(n - b0), np.zeros(n - b0)
        status, planned, _, _ = CL.plan_coil(
            C.COILING_LAWS[run.law], F.copy(), np.asarray(contact, float), center, axis,
            radius + r, gap, half, self.ls, n - b0, self.limit, self.law.planar, kp, pp,
            run.law_bend[b0:], heading, turn,
        )  # fmt: skip
        return status, planned, kp, pp

    def _coil_by_law(
        self, first: Touch, run: _Run, driver: tuple[ControllerBase, str] | None
    ) -> tuple[int, F64, int, float]:
        """Coiling on a cylinder by the ``geodesic``, ``tight`` or ``elastic`` law.

        The reflex (``driver`` None) bends the planned sections one after the other, compiled,
        returning now and then to report progress; another controller is asked at every contact
        (``Bend(u)``: section ``u`` bends by the law, replanned from there if sections were
        skipped; ``Stop``: stop).
        """
        n, ls = self.n, self.ls
        co = self.sc.coiling
        b0 = first.section + 1
        F = self._start_frame(first, run)
        others_index = np.array([i for i in range(len(self.shapes)) if i != first.shape], np.int64)
        others = self.table[others_index]
        row = self.table[first.shape].copy()
        table = np.empty((n - b0 + 2, len(C.TOUCH_COLUMNS)))
        status, planned, kp, pp = self._plan(run, F, first.point, first.shape, b0)
        stepping = co.method == "stepping"
        m, t = 0, first.time
        body = self._body(first, run)

        def bend(j0: int, j1: int) -> int:
            """0: bent as planned; otherwise the status that ends the coiling."""
            nonlocal m, t
            hit, m, t = CL.bend_planned(
                j0, j1, kp, pp, F, row, first.shape, others, others_index, b0, n, ls, stepping,
                co.angle_step, co.contact_tolerance, self.target, co.rate, t, run.k, run.phi,
                run.bend_start, run.bend_end, table, m, *body,
            )  # fmt: skip
            return (0, C.OBSTRUCTED, C.SELF_CONTACT)[hit]

        def finish(j: int) -> tuple[int, F64, int, float]:
            if status == CL.LIMIT_REACHED and j >= planned:
                return C.LIMIT_REACHED, table, m, t
            if status == CL.OFF_END and j >= planned:
                self._event(t, "off_end", section=b0 + planned - 1)
            return C.GRASPED, table, m, t

        if driver is None:
            chunk = 1000  # back to Python now and then: progress, and Ctrl-C is answered
            for j in range(0, planned, chunk):
                if stop := bend(j, min(planned, j + chunk)):
                    return stop, table, m, t
                self._progress("coiling", 0.25 + 0.5 * (b0 + min(planned, j + chunk)) / n)
            return finish(planned)
        controller, name = driver
        controller.reset(n)
        contact = _contact_of(first)
        touched, j = first.section, 0
        for _ in range(n + 1):  # every Bend moves on by one section at least
            cmd = self._command(controller, name, contact, touched, touched)
            if isinstance(cmd, str):
                run.stop_reason = cmd
                return _STOP, table, m, t
            if cmd < 0:  # no command at the tip
                return finish(j)
            if cmd != b0 + j:  # sections skipped stay straight: plan again from the new one
                F[:3, 3] += F[:3, 2] * (cmd - (b0 + j)) * ls
                b0, j = cmd, 0
                status, planned, kp, pp = self._plan(run, F, F[:3, 3].copy(), first.shape, b0)
            if j >= planned:
                return finish(j)
            if stop := bend(j, j + 1):
                return stop, table, m, t
            touched, j = b0 + j, j + 1
            contact = _contact_of_row(table[m - 1])
            self._progress("coiling", 0.25 + 0.5 * (touched + 1) / n)
        raise AssertionError("unreachable: a Bend always moves on")  # pragma: no cover

    def _command(
        self, controller: ControllerBase, name: str, contact: Contact, touched: int,
        last_bent: int,
    ) -> int | str:  # fmt: skip
        """The section the controller bends next (-1: none, at the tip), or why it stops.

        ``touched`` is the section of the contact, ``last_bent`` the last section bent or
        touched so far: a Bend must come after it.
        """
        commands = list(controller.on_contact(contact))
        bends = [c for c in commands if isinstance(c, Bend)]
        stops = [c for c in commands if isinstance(c, Stop)]
        others = [c for c in commands if not isinstance(c, Bend | Stop)]
        if others:
            kinds = sorted({type(c).__name__ for c in others})
            raise InputError(
                f"controller {name!r} returned {', '.join(kinds)}: the tendril simulator "
                "carries out Bend and Stop only"
            )
        if stops:
            return stops[0].reason or f"controller {name!r} stopped"
        if not bends:
            return -1 if touched >= self.n - 1 else f"controller {name!r} gave no command"
        if len(bends) > 1:
            raise InputError(
                f"controller {name!r} returned {len(bends)} Bend commands for one contact: "
                "the tendril bends one section at a time"
            )
        u = bends[0].unit
        if not last_bent < u < self.n:
            raise InputError(
                f"controller {name!r}: Bend({u}) after a touch on section {touched}: only a "
                f"section after every bent or touched one can bend "
                f"({last_bent + 1}..{self.n - 1})"
            )
        return u

    def _coil_frames(self, run: _Run) -> F64:
        """The chain's frames when the coiling ended."""
        return chain_frames(run.k, np.full(self.n, self.ls), run.phi, base=run.base)

    def _turns(self, run: _Run) -> float:
        """Turns about the coiled support's axis from the first contact to the last."""
        first = run.touches[0]
        on = run.touches.on(first.shape)
        axis = self.kinds[first.shape].wrap_axis(self.shapes[first.shape])
        if axis is None or len(on) < 2:
            return 0.0
        return _wrap_turns(
            self._coil_frames(run), first, run.touches[int(on[-1])], *axis,
            to_end=run.law != "touch",
        )  # fmt: skip

    def _coil_self_distance(self, run: _Run) -> float:
        """Smallest distance between coiled chords more than half a turn apart (``inf``: none
        within reach), m; from the first contact's section to the tip."""
        first = run.touches[0]
        r = self.sc.tendril.radius
        if r == 0.0:
            return math.inf  # a thin tendril touches itself only where it would cross itself
        radius = self.kinds[first.shape].wrap_radius(self.shapes[first.shape])
        a = (radius if radius is not None else self.L) + r
        frames = self._coil_frames(run)
        d, _, _ = chain_self_distance(
            frames[first.section :, :3, 3], math.pi * a, 2.0 * r + 4.0 * self.ls
        )
        return d

    # ---------------------------------------------------------------------------------------------
    def _result(self, run: _Run) -> Result:
        n, ls = self.n, self.ls
        pull = run.pull
        result = Result(
            time=np.zeros(0), phase=np.zeros(0, dtype=np.int64), base_transform=np.zeros((0, 4, 4)),
            fc_length=np.zeros(0), stem_position=np.zeros((0, 3)), tip_position=np.zeros((0, 3)),
            section_length=np.full(n, ls), curvature=run.k, phi=run.phi,
            bend_start=run.bend_start, bend_end=run.bend_end, final_clearance=np.zeros(n),
            events=self._all_events(), summary={}, search=self.law, growth=self.growth,
            search_end=run.t_search, base_after_search=run.base.copy(),
            fc_sections=pull.sections, fc_start=pull.start, fc_end=pull.end,
            fc_pull=pull.distance, fc_direction=pull.direction.copy(),
        )  # fmt: skip
        self._progress("sampling", 0.75)
        self._sample(result, run.t_search, run.t_end, run.touches)
        self._progress("done", 1.0)
        result.summary = self._summary(result, run)
        if run.outcome in ("stopped", "self_contact") and run.stop_reason:
            result.summary["outcome_meaning"] = f"{OUTCOMES[run.outcome]}: {run.stop_reason}"
        return result

    def _sample(self, r: Result, t_search: float, t_end: float, touches: Touches) -> None:
        sc = self.sc
        cn = sc.circumnutation
        n_search = max(2, math.ceil(sc.output.samples_per_period * t_search / cn.period) + 1)
        times = [np.linspace(0.0, t_search, n_search)]
        bent = np.isfinite(r.bend_end)
        if np.any(bent):
            coil_end = float(np.nanmax(r.bend_end))
            times.append(np.linspace(t_search, coil_end, sc.output.coil_samples))
        if r.fc_sections > 0:
            times.append(np.linspace(r.fc_start, r.fc_end, sc.output.fc_samples))
        # every event but the many coil contacts (the coil samples cover those)
        ev = r.events
        times.append(np.concatenate([ev.time[ev.kind != "coil_contact"], [t_end]]))
        t = _unique(np.concatenate(times))
        N = t.shape[0]
        phase = np.full(N, _SEARCH, dtype=np.int64)
        phase[t >= t_search] = _COILING if np.any(bent) else _STOPPED
        if r.fc_sections > 0:
            phase[t > r.fc_start] = _FREE_COILING
        phase[t >= t_end] = _STOPPED
        base = np.empty((N, 4, 4))
        tip = np.empty((N, 3))
        # in chunks, so that Ctrl-C is answered between them: a call costs about one pass over
        # the sections plus a little per sample (tips_into follows what changed), so at least
        # 256 samples each (a call of 10^6 sections takes about 0.1 s)
        step = max(256, int(2e6 // max(self.n, 1)))
        law, growth, fc_vec = r.search.pack(), r.growth.pack(), r.fc_vector()
        for i0 in range(0, N, step):
            i1 = min(N, i0 + step)
            tips_into(
                t[i0:i1], law, growth, r.search_end, r.base_after_search, r.curvature, r.phi,
                r.section_length, r.bend_start, r.bend_end, fc_vec, base[i0:i1], tip[i0:i1],
            )  # fmt: skip
        l0 = touches[0].arclength if touches else self.L
        fc_len = np.full(N, l0)
        if r.fc_sections > 0:
            s = np.clip((t - r.fc_start) / (r.fc_end - r.fc_start), 0.0, 1.0)
            fc_len -= r.fc_pull * s
        r.time, r.phase, r.base_transform = t, phase, base
        r.tip_position, r.stem_position, r.fc_length = tip, base[:, :3, 3].copy(), fc_len
        # final state's clearance of every chord
        B, kk, pp, ll = r.state_at(t_end)
        fr = np.empty((self.n + 1, 4, 4))
        clr = np.empty(self.n)
        idx = np.empty(self.n, dtype=np.int64)
        if self.table.shape[0] > 0:
            frames_and_clearance(kk, ll, pp, B, self.table, fr, clr, idx)
        else:
            clr[:] = np.inf
        r.final_clearance = clr

    def _summary(self, r: Result, run: _Run) -> dict[str, Any]:
        outcome, touches, fc_info, t_end = run.outcome, run.touches, run.fc_info, run.t_end
        sc = self.sc
        B, kk, pp, ll = r.state_at(t_end)
        first = touches[0] if len(touches) else None
        is_support = np.array([role == "support" for role in self.roles] + [False], dtype=bool)
        touch_order = touches.section[is_support[touches.shape]].tolist()
        rep = sc.coiling.report_tolerance
        rep = 0.05 * self.ls if rep is None else rep
        contact_sections: list[int] = []
        coiling_outcomes = (
            "grasped", "short_wrap", "self_contact", "limit_reached", "obstructed", "stopped"
        )  # fmt: skip
        coil_gap: CoilGap | None = None
        if len(touches) and outcome in coiling_outcomes:
            # the final chords within the report tolerance of a support (free coiling does not
            # move the grasping part); see docs/scenario.md
            supports = self.table[self.table[:, 1] < 0.5]
            clr = np.empty(self.n)
            t_grasp = r.fc_start if r.fc_sections > 0 else t_end  # before the pull
            Bg, kg, pg, lg = r.state_at(t_grasp)
            frames_and_clearance(
                kg, lg, pg, Bg, supports, np.empty((self.n + 1, 4, 4)), clr,
                np.empty(self.n, dtype=np.int64),
            )  # fmt: skip
            in_reach = clr <= sc.tendril.radius + rep
            first = touches[0]
            reach = np.nonzero(in_reach)[0]
            contact_sections = reach[reach >= first.section].tolist()
            laid = touches.section[1:][touches.shape[1:] == first.shape]
            if run.law in ("geodesic", "tight", "elastic") and laid.size:
                # how close the law laid its sections on the support (docs/scenario.md)
                gaps = clr[laid] - sc.tendril.radius
                coil_gap = CoilGap(smallest=float(np.min(gaps)), largest=float(np.max(gaps)))
        elif len(touches):
            contact_sections = [touches[0].section]
        coils: float | None = None
        wrapped: float | None = None
        circumferences: float | None = None
        support: dict[str, Any] | None = None
        on_first = touches.on(first.shape) if first is not None else np.zeros(0, np.int64)
        coiled = outcome in coiling_outcomes and len(on_first) > 1
        if first is not None and self.roles[first.shape] == "support":
            spec = sc.support[first.shape]
            support = {"index": first.shape, "kind": spec.kind, "name": spec.name}
            last = touches[int(on_first[-1])]  # the last touch on the coiled support
            shape, kind = self.shapes[first.shape], self.kinds[first.shape]
            radius, axis = kind.wrap_radius(shape), kind.wrap_axis(shape)
            by_law = run.law in ("geodesic", "tight", "elastic")
            # a law's coil ends at the end of its last section on the support
            s_last = (last.section + 1) * self.ls if by_law else last.arclength
            if coiled:
                wrapped = max(s_last - first.arclength, 0.0)
            if radius is not None and axis is not None and coiled:
                frames = r.frames_at(t_end) if r.fc_sections == 0 else r.frames_at(r.fc_start)
                coils = _wrap_turns(frames, first, last, *axis, to_end=by_law)
                circumferences = max(s_last - first.arclength, 0.0) / (2.0 * math.pi * radius)
            if radius is not None:
                support["radius"] = radius
                support["diameter"] = 2 * radius
        capstan = None
        if coils is not None and sc.tendril.friction is not None:
            wrap = 2.0 * math.pi * coils
            ratio = float(mech.capstan_ratio(sc.tendril.friction, wrap))
            pull = None if fc_info is None else fc_info.get("pull_force")
            capstan = Capstan(
                friction=sc.tendril.friction, wrap_angle=wrap, holding_ratio=ratio,
                pull_force=pull, tip_tension_needed=None if pull is None else pull / ratio,
            )  # fmt: skip
        summary = Summary(
            format_version=FORMAT_VERSION,
            scenario=sc.name,
            outcome=outcome,
            outcome_meaning=OUTCOMES[outcome],
            method=sc.coiling.method,
            sections=self.n,
            length=self.L,
            duration=t_end,
            support=None if support is None else SupportInfo(**support),
            supports=[k.to_dict(s) for k, s in zip(self.kinds, sc.support, strict=True)],
            first_contact=None
            if first is None
            else FirstContact(
                section=first.section,
                arclength=first.arclength,
                point=first.point.tolist(),
                time=first.time,
                support=first.shape,
                clearance=first.clearance,
            ),
            capstan=capstan,
            contact_sections=contact_sections,
            touch_order=touch_order,
            report_tolerance=rep,
            coils=coils,
            wrapped_length=wrapped,
            wrapped_circumferences=circumferences,
            coiling_law=run.law,
            min_turns=sc.coiling.min_turns,
            bending=_bending(kk, self.ls, run.law_bend, touches),
            coil_gap=coil_gap,
            self_distance=None if math.isinf(run.self_distance) else run.self_distance,
            min_coilable_radius=sc.tendril.min_coilable_radius,
            tendril=TendrilInfo(
                sections=self.n,
                length=self.L,
                section_length=self.ls,
                radius=sc.tendril.radius,
                limit_angle=sc.tendril.limit_angle,
            ),
            free_coiling=None if fc_info is None else FreeCoilingInfo(**fc_info),
            demand=_demand(sc.tendril, kk, touches),
            final=FinalState(
                base_transform=B.tolist(),
                curvature=kk.tolist(),
                phi=pp.tolist(),
                length=ll.tolist(),
                min_clearance=float(np.min(r.final_clearance)) if self.n else None,
            ),
            events=[],  # filled below, from the arrays
            phases=list(PHASES),
        )
        d = summary.to_dict()
        # the events as EventRecord lists them (time, kind, section, point, support), made from
        # the typed arrays of Result.events without one validated model per event
        d["events"] = r.events.as_dicts()
        return d


#: status of the Python-driven coiling when the controller stops it
_STOP = -1


def _contact_of(touch: Touch) -> Contact:
    """A touch as a controller's :class:`~tendrilsim.behaviour.control.Contact`."""
    p, q = touch.point, touch.normal
    return Contact(
        touch.time, touch.section, touch.shape, (float(p[0]), float(p[1]), float(p[2])),
        (float(q[0]), float(q[1]), float(q[2])),
    )  # fmt: skip


def _contact_of_row(row: F64) -> Contact:
    """A row of the touch table (:data:`~tendrilsim.behaviour.coiling.TOUCH_COLUMNS`)."""
    return Contact(
        float(row[0]), int(row[1]), int(row[2]), (float(row[3]), float(row[4]), float(row[5])),
        (float(row[6]), float(row[7]), float(row[8])),
    )  # fmt: skip


def _unique(a: NDArray[Any]) -> NDArray[Any]:
    """``np.unique(a)`` of a 1-D array, in one pass when ``a`` is already sorted (the touches'
    sections, the sample times: np.unique would sort or hash 10^6 of them again)."""
    if a.shape[0] < 2 or not (a[1:] >= a[:-1]).all():
        return np.unique(a)
    return a[np.concatenate(([True], a[1:] != a[:-1]))]


def _demand(td: Any, k: F64, touches: Touches) -> Demand | None:
    """The bending demand of the coiled sections (those on the first support), with
    ``[tendril.material]`` (docs/scenario.md); None without it or without a coil."""
    if td.material is None or len(touches) < 2:
        return None
    idx = _unique(touches.section[1:][touches.shape[1:] == touches.shape[0]])
    if idx.size == 0:
        return None
    m = td.material
    d = mech.bending_demand(np.asarray(k)[idx], td.radius, m.young_modulus, m.allowed_strain)
    over = np.asarray(d["overstrained"])
    return Demand(
        young_modulus=m.young_modulus, allowed_strain=m.allowed_strain,
        second_moment=d["second_moment"], coiled_sections=idx.tolist(),
        strain=d["strain"].tolist(), moment=d["moment"].tolist(), max_strain=d["max_strain"],
        max_moment=d["max_moment"], overstrained=bool(over.any()),
        overstrained_sections=idx[over].tolist(),
    )  # fmt: skip


def _bending(k: F64, ls: float, law_bend: F64, touches: Touches) -> Bending | None:
    """Bending angle per coiled section (rad): what the sections took and the law's own curve."""
    if len(touches) < 2:
        return None
    idx = _unique(touches.section[1:][touches.shape[1:] == touches.shape[0]])
    if idx.size == 0:
        return None
    theta = np.asarray(k)[idx] * ls
    lb = np.asarray(law_bend)[idx]
    return Bending(
        sections=len(idx), median=float(np.median(theta)), min=float(np.min(theta)),
        max=float(np.max(theta)), first=float(theta[0]),
        law_median=float(np.median(lb)) if np.all(np.isfinite(lb)) else None,
    )  # fmt: skip


def _wrap_turns(
    frames: F64, first: Touch, last: Touch, center: F64, a: F64, to_end: bool = False
) -> float:
    """Turns about the support's axis (through ``center``, unit ``a``) of the tendril from the
    first contact point to the last (``to_end``: to the end of the last touching section)."""
    end = frames[last.section + 1, :3, 3] if to_end else last.point
    P = np.concatenate(
        [first.point[None], frames[first.section + 1 : last.section + 1, :3, 3], end[None]]
    ) - np.asarray(center)
    a0, a1, a2 = (float(v) for v in a)
    e1 = np.array([0.0 * a1 - 0.0 * a2, a2 * 1.0 - a0 * 0.0, a0 * 0.0 - a1 * 1.0])  # a x x
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.array([a1 * 0.0 - a2 * 1.0, a2 * 0.0 - a0 * 0.0, a0 * 1.0 - a1 * 0.0])  # a x y
    e1 /= np.linalg.norm(e1)
    b0, b1, b2 = (float(v) for v in e1)
    e2 = np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])  # a x e1
    return abs(_unwrapped_span(np.arctan2(P @ e2, P @ e1))) / (2.0 * math.pi)


def _unwrapped_span(p: F64) -> float:
    """``np.unwrap(p)[-1] - p[0]`` of a 1-D ``p`` (rad), by unwrap's own operations (the same
    bits) without its general-axis overhead; the cross products above are ``np.cross``'s."""
    lo, period = -math.pi, 2.0 * math.pi
    dd = p[1:] - p[:-1]
    ddmod = np.mod(dd - lo, period) + lo
    np.copyto(ddmod, -lo, where=(ddmod == lo) & (dd > 0))
    correct = ddmod - dd
    np.copyto(correct, 0.0, where=np.abs(dd) < -lo)
    last = p[-1] + correct.cumsum()[-1] if dd.shape[0] else p[-1]
    return float(last - p[0])


def simulate(scenario: Scenario, progress: Progress | None = None) -> Result:
    """Run a scenario; return its :class:`~tendrilsim.result.Result`.

    Parameters
    ----------
    scenario : Scenario
        From :func:`tendrilsim.load_scenario` or :func:`tendrilsim.scenario.scenario_from_dict`.
    progress : callable, optional
        ``progress(phase, fraction)`` callback.

    Raises
    ------
    tendrilsim.errors.WorkLimitError
        If a root search reached its work limit (``MAX_EVALUATIONS`` evaluations): the message
        says what to change.
    """
    from tendrilsim._jit import ctrl_c_as_interrupt
    from tendrilsim.behaviour._roots import MAX_EVALUATIONS, RootSearchLimit
    from tendrilsim.errors import WorkLimitError

    try:
        with ctrl_c_as_interrupt():  # a Ctrl-C inside a kernel: KeyboardInterrupt
            return Simulator(scenario, progress).run()
    except RootSearchLimit:
        raise WorkLimitError(
            f"{scenario.name}: a contact search needed more than {MAX_EVALUATIONS:,} clearance "
            "evaluations (a piece moves too fast for coiling.contact_tolerance); raise "
            "coiling.contact_tolerance, or use fewer sections or fewer shapes"
        ) from None
