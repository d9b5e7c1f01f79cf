"""Time-domain co-simulation of the modular robot (paper 3.2 last paragraph, 4.2.1).

search (circumnutation of the straight chain, the tendril's law) -> first contact -> the
tendril's support rules -> every control period: sense (lateral switches from the geometry),
control (each module's controller through :mod:`tendrilsim.behaviour.control`), actuate (each
spring's temperature and martensite fraction from :class:`~tendrilsim.mechanics.sma.SMABank`,
under the stress of its force), move (the engine, :mod:`tendrilsim.robot.engines`: a
:class:`~tendrilsim.robot.engines.SpringSet` in, hinge angles, contacts, switches and torques
out) -> until the robot is quiet for ``tail`` seconds, or ``duration``. The equations are in
``docs/robot.md``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.behaviour.control import (
    CONTROLLERS,
    Bend,
    Command,
    Contact,
    Controller,
    ControllerBase,
    Heat,
    Signal,
    Stop,
    UnitState,
)
from tendrilsim.errors import InputError
from tendrilsim.geometry import chain_self_distance
from tendrilsim.mechanics.sma import MAX_CURRENT, SMABank, SMASpring, stack_springs
from tendrilsim.mechanics.sma._bank import SpringView
from tendrilsim.robot._chain import ModuleChain
from tendrilsim.robot._contacts import CONTACT_ARRAYS, module_contacts
from tendrilsim.robot._result import RobotResult
from tendrilsim.robot._scenario import RobotScenario
from tendrilsim.robot.engines import ENGINES, TORQUE_TERMS, EngineState, SpringSet
from tendrilsim.shapes import SHAPES
from tendrilsim.trajectory import SEARCH_MODES

__all__ = ["RobotSimulator", "simulate_robot"]

Progress = Callable[[str, float], None]

#: clearance counted as "not passing into a shape" when a hinge is limited by contact, m
_TOUCH_TOL = 1e-9
#: the search stops when the straight chain comes this close to touching, m
_SEARCH_TOL = 1e-9


def make_controller(sc: RobotScenario) -> Controller:
    """The scenario's controller, built from the registry with its parameters."""
    from tendrilsim.robot import _controllers  # noqa: F401  (registers timer and angle)

    cls = CONTROLLERS[sc.robot.controller]
    return cls(**sc.robot.controller_params)


class RobotSimulator:
    """Runs one robot scenario: ``RobotSimulator(scenario).run()`` returns a :class:`RobotResult`.

    Parameters
    ----------
    scenario : RobotScenario
    controller : Controller, optional
        Replaces the scenario's (any object with the protocol's four methods).
    progress : callable, optional
        ``progress(phase, fraction)``.
    """

    def __init__(
        self,
        scenario: RobotScenario,
        controller: Controller | None = None,
        progress: Progress | None = None,
    ) -> None:
        self.sc = scenario
        rb = scenario.robot
        self.mods = rb.modules
        self.n = len(self.mods)
        self.H = self.mods[0].hinges
        self.chain = ModuleChain(
            [m.length for m in self.mods],
            [m.hinge for m in self.mods],
            [m.radius for m in self.mods],
            self.H,
        )
        self.kinds = [SHAPES[s.kind] for s in scenario.support]
        self.shapes = [k.from_spec(s) for k, s in zip(self.kinds, scenario.support, strict=True)]
        self.roles = [s.role for s in scenario.support]
        self.controller = make_controller(scenario) if controller is None else controller
        self.controller_name = (
            scenario.robot.controller if controller is None else type(controller).__name__
        )
        if not isinstance(self.controller, Controller):
            raise InputError(
                "controller: must have reset, on_contact, on_signal and on_tick "
                "(see tendrilsim.behaviour.control.Controller)"
            )
        self.progress = progress
        self.spring_element = _spring_grid(self.mods, self.H)
        #: every spring's mounted length (n, H, 2) and every hinge's lever arm (n, H), m: the
        #: same arrays in every SpringSet (to be read, not written; not flagged read-only, as
        #: numba's dispatch of a read-only array to a kernel is some microseconds slower)
        self._spring_mounts = (
            np.array([[[m.actuator.mounted_length] * 2 for _ in range(self.H)] for m in self.mods]),
            np.array([[m.lever_arm] * self.H for m in self.mods]),
        )
        self._base_now = np.eye(4)
        #: whether the contact that last blocked each hinge was the chain itself (not a shape)
        self.held_by_self = np.zeros((self.n, self.H), dtype=bool)
        # the links each module's switches watch: its basal element, or its whole body
        segs = [
            (q, j)
            for j, m in enumerate(self.mods)
            for q in ((2 * j,) if m.sensors.span == "basal" else (2 * j, 2 * j + 1))
        ]
        self._sensing_segments = (
            np.array([q for q, _ in segs], dtype=np.int64),
            np.array([j for _, j in segs], dtype=np.int64),
        )
        self._sensing_owner = [j for _, j in segs]
        #: the radius and the switches' threshold of the module that watches each such link, m
        self._sensing_reach = (
            np.array([self.mods[j].radius for _, j in segs], dtype=np.float64),
            np.array([self.mods[j].sensors.threshold for _, j in segs], dtype=np.float64),
        )
        #: the circumnutation law, the tendril's (``tendrilsim.trajectory``)
        self.law = SEARCH_MODES[scenario.circumnutation.mode].from_scenario(scenario.circumnutation)
        B0 = self.base(0.0)
        c0 = self.chain.clearance(self.chain.frames(B0, np.zeros((self.n, self.H))), self.shapes)
        if c0 < -_TOUCH_TOL:
            raise InputError(
                f"{scenario.name}: the straight chain at t = 0 passes into a support or obstacle "
                f"(by {-c0 * 1e3:.4g} mm): not a physical start; move the support or the chain"
            )
        if scenario.world.table is not None:
            self._check_table(scenario)

    def _check_table(self, scenario: RobotScenario) -> None:
        """Refuse a table the straight chain passes into: at t = 0, or anywhere in its search's
        first period (the base's motion must keep the chain on the table's side).

        The chain lies on the table: each segment's axis is at least its radius above the plane
        (``world.table.point``, along ``world.table.normal``). A plane through the chain, or along
        its axis (a body half sunk in the table), is not a physical start.
        """
        table = scenario.world.table
        assert table is not None
        n = np.asarray(table.unit_normal)
        p = np.asarray(table.point, dtype=float)
        r = self.chain.segment_radius
        zero = np.zeros((self.n, self.H))
        period = scenario.circumnutation.period
        for t in np.linspace(0.0, period, 49):
            p0, p1 = self.chain.segments(self.chain.frames(self.base(float(t)), zero))
            depth = float(np.max(r - np.minimum((p0 - p) @ n, (p1 - p) @ n)))
            if depth > _TOUCH_TOL:
                when = "at t = 0" if t == 0.0 else f"during its search (t = {t:.4g} s)"
                raise InputError(
                    f"{scenario.name}: world.table: the straight chain {when} passes into the "
                    f"table by {depth * 1e3:.4g} mm (the plane through point, along normal, must "
                    "have every module on its side, its axis at least half the module's width "
                    "above it); move world.table.point, or turn world.table.normal"
                )

    # ---------------------------------------------------------------------------------------------
    def base(self, t: float) -> NDArray[np.float64]:
        """Pose of the chain's base at time ``t`` of the search (the tendril's law)."""
        return np.asarray(self.law.rotation(t), dtype=np.float64)

    def _straight_gap(self, t: float) -> float:
        """Smallest clearance - radius of the straight chain at time ``t`` (0: it touches).

        The chain sweeps until it touches (the switches' threshold is their reach once it
        stops; the tendril's search stops at its contact tolerance in the same way).
        """
        B = self.base(t)
        fr = self.chain.frames(B, np.zeros((self.n, self.H)))
        return self.chain.clearance(fr, self.shapes) - _SEARCH_TOL

    def search(self) -> float | None:
        """Time of the first contact of the circumnutating straight chain, or None."""
        cn = self.sc.circumnutation
        if not self.shapes:
            return None
        t_max = cn.max_periods * cn.period
        dt = cn.period / 720.0
        steps = math.ceil(t_max / dt)
        if self._straight_gap(0.0) <= 0.0:
            return 0.0
        t_prev = 0.0
        for k in range(1, steps + 1):
            t = min(k * dt, t_max)
            if self._straight_gap(t) <= 0.0:
                lo, hi = t_prev, t
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if self._straight_gap(mid) <= 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if hi - lo < 1e-9:
                        break
                return hi
            t_prev = t
            if self.progress is not None and k % 200 == 0:
                self.progress("search", 0.25 * t / t_max)
        return None

    # ---------------------------------------------------------------------------------------------
    def _sense(
        self, frames: NDArray[np.float64]
    ) -> tuple[NDArray[np.bool_], list[tuple[int, int, NDArray[Any], NDArray[Any]] | None]]:
        """Which modules' switches are pressed, and for each: (side, shape, point, normal)."""
        n = self.n
        pressed = np.zeros(n, dtype=bool)
        info: list[tuple[int, int, NDArray[Any], NDArray[Any]] | None] = [None] * n
        if not self.shapes:
            return pressed, info
        segs, owner_arr = self._sensing_segments
        radius, threshold = self._sensing_reach
        owner = self._sensing_owner
        cps = self.chain.closest(frames, self.shapes, segs)
        best = [math.inf] * n
        for si, cp in enumerate(cps):
            # clearance - radius - threshold of the owner module, for every watched segment
            gaps = np.asarray(cp.clearance, dtype=np.float64) - radius - threshold
            near = np.flatnonzero(gaps <= _TOUCH_TOL)
            if near.size == 0:
                continue
            normal = np.asarray(cp.normal, dtype=np.float64)
            on_segment = np.asarray(cp.on_segment, dtype=np.float64)
            # side_of of every near segment at once (its sums, element by element)
            F = frames[2 * owner_arr[near], :3, :2]
            d = -normal[near]
            dx = (d[:, 0] * F[:, 0, 0] + d[:, 1] * F[:, 1, 0]) + d[:, 2] * F[:, 2, 0]
            dy = (d[:, 0] * F[:, 0, 1] + d[:, 1] * F[:, 1, 1]) + d[:, 2] * F[:, 2, 1]
            lateral = np.where(dx > 0, 1, -1)
            off = 0 if self.H == 1 else np.where(dy > 0, 2, -2)
            sides = np.where(np.abs(dx) >= np.abs(dy), lateral, off).tolist()
            points, normals = on_segment[near], normal[near]  # copies (rows handed out below)
            for i, (q, gap, side) in enumerate(
                zip(near.tolist(), gaps[near].tolist(), sides, strict=True)
            ):
                j = owner[q]
                if gap < best[j]:
                    if side == 0:
                        continue  # a contact on the front or back face: no lateral switch there
                    best[j] = gap
                    pressed[j] = True
                    info[j] = (side, si, points[i], normals[i])
        return pressed, info

    def side_of(self, frames: NDArray[np.float64], j: int, d: NDArray[np.float64]) -> int:
        """The lateral side of module ``j`` that faces the direction ``d`` (from the module toward
        what it touches): +1, -1 (+2, -2 in 3d) along its basal element's x (y) axis, where its
        switches sit; 0 on the front or back face of a planar module."""
        # d . x and d . y of the basal frame, summed in order ((d0 F0 + d1 F1) + d2 F2), as
        # d @ F[:3, i] sums three terms (and as _sense does for many segments at once)
        (x0, y0), (x1, y1), (x2, y2) = frames[2 * j, :3, :2].tolist()
        d0, d1, d2 = np.asarray(d, dtype=np.float64).tolist()
        dx = d0 * x0 + d1 * x1 + d2 * x2
        dy = d0 * y0 + d1 * y1 + d2 * y2
        if self.H == 1:
            return (1 if dx > 0 else -1) if abs(dx) >= abs(dy) else 0
        return (1 if dx > 0 else -1) if abs(dx) >= abs(dy) else (2 if dy > 0 else -2)

    def sides_of(
        self, frames: NDArray[np.float64], j: NDArray[np.int64], d: NDArray[np.float64]
    ) -> NDArray[np.int64]:
        """:meth:`side_of` of several modules ``j`` (k,) and directions ``d`` (k, 3) at once."""
        F = frames[2 * np.asarray(j, dtype=np.int64)]
        dx = (d * F[:, :3, 0]).sum(axis=1)
        dy = (d * F[:, :3, 1]).sum(axis=1)
        x_side = np.where(dx > 0, 1, -1)
        other = np.zeros_like(x_side) if self.H == 1 else np.where(dy > 0, 2, -2)
        return np.asarray(np.where(np.abs(dx) >= np.abs(dy), x_side, other), dtype=np.int64)

    # ---------------------------------------------------------------------------------------------
    def _self_gap(self, frames: NDArray[np.float64]) -> float:
        """Smallest distance between the bodies of links more than two pitches apart, m.

        Negative: the chain passes through itself. Links closer along the chain than
        ``2 pitch + width`` cannot meet at hinge angles below 90 deg and are not compared.
        """
        width = 2.0 * float(self.chain.radii.max())
        pitch = float(self.chain.lengths.max())
        d, _, _ = chain_self_distance(frames[:, :3, 3], 2.0 * pitch + width, 2.0 * width)
        return d - width

    def moved_from(self, j: int) -> int:
        """The first segment that module ``j``'s hinge moves: its upper element, or (an upper
        element of no length being the hinge's point, which does not move) the next module's."""
        return 2 * j + 1 if self.chain.hinge_pos[j] < self.chain.lengths[j] else 2 * j + 2

    def _limit_by_contact(
        self,
        frames: NDArray[np.float64],
        theta: NDArray[np.float64],
        j: int,
        h: int,
        target: float,
        was_blocked: bool = False,
    ) -> tuple[float, bool]:
        """Move hinge (j, h) toward ``target`` as far as the shapes allow; (angle, blocked).

        ``frames`` are the chain's frames at the angles ``theta`` (not changed).
        """
        old = float(theta[j, h])
        # the upper element of module j and everything after it: what the hinge moves (an upper
        # element of no length is the hinge's point, which does not move: a contact there must
        # not hold the hinge, or the reflex stalls where the tendril's touch law goes on)
        first = self.moved_from(j)
        work = frames.copy()

        kinds = {"self": False}

        def gap(a: float) -> float:
            theta[j, h] = a
            self.chain.frames_from(work, j, theta)
            g = self.chain.clearance(work, self.shapes, first)
            theta[j, h] = old
            sg = self._self_gap(work)
            kinds["self"] = sg < g  # the chain itself, not a shape, is the nearer
            return min(g, sg)

        tiny = old + math.copysign(min(1e-7, abs(target - old)), target - old)
        if was_blocked and gap(tiny) < -_TOUCH_TOL:
            self.held_by_self[j, h] = kinds["self"]
            return old, True  # still held where it was (the common case while it heats on)
        if gap(target) >= -_TOUCH_TOL:
            return target, False
        if not was_blocked and gap(tiny) < -_TOUCH_TOL:
            self.held_by_self[j, h] = kinds["self"]
            return old, True
        lo, hi = old, target  # lo allowed, hi not
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            if gap(mid) >= -_TOUCH_TOL:
                lo = mid
            else:
                hi = mid
            if abs(hi - lo) < 1e-10:
                break
        gap(hi)
        self.held_by_self[j, h] = kinds["self"]
        return lo, True

    # ---------------------------------------------------------------------------------------------
    def run(self) -> RobotResult:
        """Run the scenario and return its result."""
        sc, rb, n, H = self.sc, self.sc.robot, self.n, self.H
        cn = sc.circumnutation
        events: list[dict[str, Any]] = [{"time": 0.0, "kind": "start", "module": -1}]
        t_c = self.search()
        t_search_end = t_c if t_c is not None else cn.max_periods * cn.period
        # search samples
        n_s = max(2, math.ceil(sc.output.samples_per_period * t_search_end / cn.period) + 1)
        ts = np.linspace(0.0, t_search_end, n_s)
        rec = _Recorder(n, H, rb.ambient)
        zeros = np.zeros((n, H))
        for t in ts[:-1]:
            rec.add_idle(float(t), self.base(float(t)), zeros)
        base = self.base(t_search_end)
        theta = np.zeros((n, H))
        outcome: str | None = None
        reason = ""
        first: dict[str, Any] | None = None
        frames = self.chain.frames(base, theta)
        if t_c is None:
            outcome = "not_found"
            events.append({"time": t_search_end, "kind": "not_found", "module": -1})
        else:
            first = self._first_contact(t_c, frames)
            events.append({"time": t_c, "kind": "contact", **first})
            outcome = self._rules(first)
            if outcome is not None:
                events.append({"time": t_c, "kind": outcome, "module": first["module"]})
        state = _State(self, base, theta)
        t_end = t_search_end
        if outcome is None:
            outcome, reason, t_end = self._cosimulate(state, rec, events, t_search_end)
        else:
            rec.add_idle(t_search_end, base, theta)
        return self._result(rec, events, state, outcome, reason, first, t_search_end, t_end)

    # ---------------------------------------------------------------------------------------------
    def _first_contact(self, t: float, frames: NDArray[np.float64]) -> dict[str, Any]:
        p0, p1 = self.chain.segments(frames)
        r = self.chain.segment_radius
        best: tuple[float, int, int, Any] | None = None
        for si, s in enumerate(self.shapes):
            cp = s.closest_points(p0, p1)
            gaps = cp.clearance - r
            q = int(np.argmin(gaps))
            if best is None or gaps[q] < best[0]:
                best = (float(gaps[q]), q, si, cp)
        assert best is not None
        _, q, si, cp = best
        j = q // 2
        s_base = float(self.chain.lengths[:j].sum())
        arc = s_base + (0.0 if q % 2 == 0 else float(self.chain.hinge_pos[j]))
        seg_len = float(np.linalg.norm(p1[q] - p0[q]))
        arc += float(cp.t[q]) * seg_len
        return {
            "module": j,
            "element": "basal" if q % 2 == 0 else "upper",
            "support": si,
            "point": cp.on_segment[q].tolist(),
            "normal": cp.normal[q].tolist(),
            "arclength": arc,
            "time": t,
        }

    def _rules(self, first: dict[str, Any]) -> str | None:
        """The tendril simulator's rules at the first contact (obstacle, D_max, l_min, tip)."""
        spec = self.sc.support[first["support"]]
        rb = self.sc.robot
        j = first["module"]
        if spec.role == "obstacle":
            return "obstructed"
        radius = self.kinds[first["support"]].wrap_radius(self.shapes[first["support"]])
        if (
            radius is not None
            and rb.max_support_diameter is not None
            and 2.0 * radius > rb.max_support_diameter
        ):
            return "slipped"
        if first["arclength"] < rb.min_free_length:
            return "too_close"
        if j == self.n - 1 and self.mods[j].hinge >= self.mods[j].length:
            return "tip_contact"
        return None

    # ---------------------------------------------------------------------------------------------
    def make_engine(self) -> Any:
        """The scenario's engine (``[robot] engine``), built for this run."""
        return ENGINES[self.sc.robot.engine](self)

    def cold_springs(self, st: _State | None = None) -> SpringSet:
        """The springs as they are at the start (cold, undriven), or in the state ``st``."""
        n, H = self.n, self.H
        lm, arm = self._spring_mounts
        if st is None:
            return SpringSet(
                element=self.spring_element, martensite=np.ones((n, H, 2)),
                memory=np.zeros((n, H, 2)), temperature=np.full((n, H, 2), self.sc.robot.ambient),
                mounted_length=lm, lever_arm=arm, drive=np.zeros((n, H, 2)),
            )  # fmt: skip
        return SpringSet(
            element=self.spring_element, martensite=st.xi, memory=st.memory.copy(),
            temperature=st.temperature(), mounted_length=lm, lever_arm=arm,
            drive=st.applied.copy(),
        )  # fmt: skip

    def _cosimulate(
        self, st: _State, rec: _Recorder, events: list[dict[str, Any]], t0: float
    ) -> tuple[str, str, float]:
        rb, n = self.sc.robot, self.n
        dt = rb.control_period
        ctrl = self.controller
        ctrl.reset(n)
        t = t0
        t_stop = t0 + rb.duration
        quiet_since = t0
        steps = math.ceil(rb.duration / dt) + 1
        outcome, reason = "", ""
        pressed_prev = np.zeros(n, dtype=bool)
        # a controller that keeps ControllerBase's on_tick does nothing with the states
        ticks = getattr(type(ctrl), "on_tick", None) is not ControllerBase.on_tick
        es = st.engine.start(t0, st.base, st.theta)
        st.take(es)
        st.update_forces(self.cold_springs(st), st.xi)
        if st.engine_torques:
            sag = self._sagged(es)
            if sag is not None:
                rec.add(t, st)
                events.append({"time": t, "kind": "underpowered", "module": sag[0]})
                return "underpowered", sag[1], t
        for k in range(steps):
            pressed = es.pressed
            st.touching = pressed
            # the shape each pressed switch meets (a lateral contact with a support or obstacle)
            info = {c.module: c for c in es.contacts if c.side != 0 and c.support >= 0}
            commands: list[Command] = []
            for j in np.nonzero(pressed & ~pressed_prev)[0]:
                c = info[int(j)]
                side, si, p, nrm = c.side, c.support, c.point, c.normal
                if math.isnan(st.touch_time[j]):
                    st.touch_time[j] = t
                    st.touch_order.append(int(j))
                events.append(
                    {"time": t, "kind": "switch", "module": int(j), "side": side, "support": si,
                     "point": p.tolist()}
                )  # fmt: skip
                quiet_since = t
                commands += ctrl.on_contact(Contact(t, int(j), si, tuple(p), tuple(nrm), side))
            pressed_prev = pressed
            if ticks:
                commands += ctrl.on_tick(t, st.unit_states())
            stop = self._execute(commands, st, events, t)
            rec.add(t, st)
            if stop is not None:
                outcome, reason = "stopped", stop
                events.append({"time": t, "kind": "stopped", "module": -1, "reason": stop})
                break
            hot = st.overheated()
            if hot is not None:
                jm, side, temp, limit = hot
                outcome = "overheated"
                reason = (
                    f"module {jm}'s spring on side {side:+d} reached {temp - 273.15:.1f} degC at "
                    f"t = {t:.2f} s, past the alloy's safe temperature {limit - 273.15:.1f} degC"
                )
                events.append({"time": t, "kind": "overheated", "module": jm, "side": side,
                               "temperature": temp})  # fmt: skip
                break
            active = st.driven(t)
            if not active and not st.moved and t - quiet_since >= rb.tail - 1e-9:
                break
            if t >= t_stop - 1e-9:
                if active or st.moved:
                    outcome, reason = "unfinished", f"the duration ({rb.duration:g} s) ran out"
                break
            if active or st.moved:
                quiet_since = t + dt
            es = st.advance(t, dt)
            t = t0 + (k + 1) * dt
            if self.progress is not None:  # every control period (a bar throttles its drawing)
                self.progress("robot", 0.25 + 0.7 * min((t - t0) / rb.duration, 1.0))
        return outcome, reason, t

    def angle_to_touch(self, theta: NDArray[Any], j: int, h: int, s: float) -> float | None:
        """The angle of hinge (j, h), turning from ``theta[j, h]`` toward ``s`` (+1, -1) with the
        other hinges fixed, at which module ``j + 1``'s switches first reach a shape (None: not
        before the stop)."""
        if j + 1 >= self.n or not self.shapes:
            return None
        m = self.mods[j + 1]
        segs = np.array([2 * j + 2] + ([2 * j + 3] if m.sensors.span == "body" else []))
        th = np.array(theta, dtype=float)
        base = self.chain.frames(self._base_now, th)
        start = float(th[j, h])
        end = s * self.mods[j].limit_angle

        def gap(a: float) -> float:
            th[j, h] = a
            fr = self.chain.frames_from(base.copy(), j, th)
            cps = self.chain.closest(fr, self.shapes, segs)
            return min(float(np.min(cp.clearance)) for cp in cps) - m.radius - m.sensors.threshold

        if (end - start) * s <= 0.0:
            return None
        grid = np.linspace(start, end, 33)
        prev = grid[0]
        if gap(prev) <= 0.0:
            return float(prev)
        for a in grid[1:]:
            if gap(float(a)) <= 0.0:
                lo, hi = float(prev), float(a)
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    if gap(mid) <= 0.0:
                        hi = mid
                    else:
                        lo = mid
                return hi
            prev = a
        return None

    def _sagged(self, es: EngineState) -> tuple[int, str] | None:
        """The first hinge that the cold springs cannot hold off its stop at the first contact."""
        for j, m in enumerate(self.mods):
            if m.actuator.model == "ideal":
                continue
            for h in range(self.H):
                if not es.at_stop[j, h]:
                    continue
                load = -(es.torques["gravity"][j, h] + es.torques["payload"][j, h])
                held = es.torques["spring"][j, h] + es.torques["friction"][j, h] + es.torques[
                    "table"][j, h]  # fmt: skip
                weight = (
                    f"the weight of the distal modules"
                    f"{' and the payload' if self.sc.robot.payload > 0 else ''}"
                )
                at = f"{math.degrees(abs(es.theta[j, h])):.4g} deg"
                if abs(load) > abs(held):
                    return j, (
                        f"module {j}'s hinge cannot hold the chain off its stop: {weight} needs "
                        f"{abs(load):.4g} N m about it at {at}, its springs and friction give "
                        f"{abs(held):.4g} N m there (short by {abs(load) - abs(held):.4g} N m); "
                        "the chain sags onto its stops before it can search"
                    )
                return j, (
                    f"module {j}'s hinge rests on its stop ({at}) before the search: its cold "
                    f"springs' balance with {weight} lies beyond the stop (there they give "
                    f"{abs(held):.4g} N m against the {abs(load):.4g} N m the load needs, and "
                    "the stop takes the rest); the chain starts bent onto its stops"
                )
        return None

    def _execute(
        self, commands: list[Command], st: _State, events: list[dict[str, Any]], t: float
    ) -> str | None:
        """Carry out the commands (signals deliver at once, their answers too); Stop's reason."""
        queue = list(commands)
        budget = 100 * (self.n + 1)
        while queue:
            budget -= 1
            if budget < 0:
                raise RuntimeError("the controller keeps answering signals with signals")
            c = queue.pop(0)
            if isinstance(c, Heat):
                st.command(c, t)
                events.append(
                    {"time": t, "kind": "heat" if c.current > 0 else "heat_off",
                     "module": c.unit, "side": c.side, "current": c.current,
                     "until": c.until if math.isfinite(c.until) else None}
                )  # fmt: skip
            elif isinstance(c, Signal):
                if not 0 <= c.unit < self.n:
                    continue
                events.append(
                    {"time": max(t, c.time), "kind": "signal", "module": c.unit,
                     "source": c.source}
                )  # fmt: skip
                queue += list(self.controller.on_signal(max(t, c.time), c.unit, c.source))
            elif isinstance(c, Stop):
                return c.reason or "the controller stopped the robot"
            elif isinstance(c, Bend):
                raise InputError(
                    "controller: Bend is the tendril simulator's command; a robot module is "
                    "driven by Heat(unit, side, current, until)"
                )
        return None

    # ---------------------------------------------------------------------------------------------
    def _result(
        self, rec: _Recorder, events: list[dict[str, Any]], st: _State, outcome: str,
        reason: str, first: dict[str, Any] | None, t_search: float, t_end: float,
    ) -> RobotResult:  # fmt: skip
        from tendrilsim.robot._result import build_result

        return build_result(self, rec, events, st, outcome, reason, first, t_search, t_end)


# -------------------------------------------------------------------------------------------------
class _State:
    """Hinge angles, springs and commands of every module during the co-simulation."""

    def __init__(self, sim: RobotSimulator, base: NDArray[np.float64], theta: NDArray[Any]):
        self.sim = sim
        n, H = sim.n, sim.H
        self.base = base
        self.theta = theta
        self.blocked = np.zeros((n, H), dtype=bool)
        self.saturated = np.zeros((n, H), dtype=bool)
        self.touching = np.zeros(n, dtype=bool)
        self.touch_time = np.full(n, np.nan)
        self.touch_order: list[int] = []
        self.moved = False
        rb = sim.sc.robot
        #: every SMA spring of the chain in one bank (stepped at once), indexed in (j, h, p) order
        idx = np.full((n, H, 2), -1, dtype=np.int64)
        wires: list[Any] = []
        hs: list[float | None] = []
        eps: list[float] = []
        for j, m in enumerate(sim.mods):
            a = m.actuator
            if a.model != "sma":
                continue
            for h in range(H):
                for p in range(2):
                    idx[j, h, p] = len(wires)
                    wires.append(a.wire)
                    hs.append(a.h)
                    eps.append(a.emissivity)
        self._sel = idx >= 0
        #: every spring is an SMA spring: the bank's arrays are the (n, H, 2) grid, flattened
        self._all_sma = bool(self._sel.all())
        self.bank = SMABank(wires, ambient=rb.ambient, h=hs, emissivity=eps) if wires else None
        #: (j, h, p) of each of the bank's wires, in its order (that of the loop above)
        self._jhp = np.argwhere(self._sel)
        #: each wire's safe temperature (K, inf: none), and the constants of its resistance
        #: ``r(xi) L / A`` (SMAWire.resistance: resistivities, length, cross-section)
        self._limit = np.array(
            [math.inf if w.material.max_temperature is None else w.material.max_temperature
             for w in wires]
        )  # fmt: skip
        self._ohm_parts = tuple(
            np.array([f(w) for w in wires], dtype=np.float64)
            for f in (
                lambda w: w.material.resistivity_martensite,
                lambda w: w.material.resistivity_austenite,
                lambda w: w.length,
                lambda w: w.area,
            )
        )
        #: springs[j][h][p]: p = 0 pulls toward +, 1 toward - (None: ideal actuator); views of
        #: the bank with a stepper's attributes
        bank = self.bank
        self.springs: list[list[list[SpringView | None]]] = [
            [
                [
                    bank.spring(int(idx[j, h, p])) if bank is not None and idx[j, h, p] >= 0
                    else None
                    for p in range(2)
                ]
                for h in range(H)
            ]
            for j in range(n)
        ]  # fmt: skip
        self.engine = sim.make_engine()
        #: whether the engine balances torques (the statics hinge; the kinematic one does not)
        self.engine_torques = bool(getattr(self.engine, "computes_torques", True))
        self.memory = np.zeros((n, H, 2))  # the force element's transformation strain
        self.stress = np.zeros((n, H, 2))  # equivalent tensile stress of the last step, Pa
        self.force = np.zeros((n, H, 2))
        self.peak_force = np.zeros((n, H, 2))
        self.min_xi = np.ones((n, H, 2))
        self.torques: dict[str, NDArray[Any]] = {}
        self.contact_force = np.zeros(n)
        self.contact_arrays = module_contacts([], n)
        self.peak_contact = np.zeros(n)
        self.peak_angle = np.zeros((n, H))
        self.current = np.zeros((n, H, 2))
        self.until = np.zeros((n, H, 2))
        self.applied = np.zeros((n, H, 2))  # current over the step that starts now
        self.heat_on = np.full((n, H, 2), np.nan)
        self.heat_intervals: list[list[tuple[float, float, int]]] = [[] for _ in range(n)]
        self.supply_peak = 0.0

    def command(self, c: Heat, t: float) -> None:
        sim = self.sim
        if not 0 <= c.unit < sim.n:
            raise InputError(f"controller: Heat for module {c.unit}, but there are {sim.n} modules")
        h = abs(c.side) - 1
        if not 0 <= h < sim.H or c.side == 0:
            allowed = "+1 or -1" if sim.H == 1 else "+1, -1, +2 or -2"
            raise InputError(
                f"controller: Heat side {c.side} for module {c.unit}; its sides are {allowed}"
            )
        if not (math.isfinite(c.current) and 0 <= c.current <= MAX_CURRENT):
            raise InputError(
                f"controller: Heat current must be between 0 and {MAX_CURRENT:g} A (the limit of "
                f"tendrilsim design sma), got {c.current!r}"
            )
        p = 0 if c.side > 0 else 1
        self._close(c.unit, h, p, t)
        self.current[c.unit, h, p] = c.current
        self.until[c.unit, h, p] = c.until if c.current > 0 else t
        if c.current > 0:
            self.heat_on[c.unit, h, p] = t

    def _close(self, j: int, h: int, p: int, t: float) -> None:
        """Record the heating interval that ends at ``t`` (if one is open)."""
        t_on = self.heat_on[j, h, p]
        if not math.isnan(t_on):
            end = min(t, self.until[j, h, p])
            if end > t_on:
                self.heat_intervals[j].append((float(t_on), float(end), (h + 1) * (1 - 2 * p)))
            self.heat_on[j, h, p] = math.nan

    def driven(self, t: float) -> bool:
        """Whether any actuator has current at ``t``."""
        return bool(((self.current > 0) & (self.until > t + 1e-12)).any())

    def unit_states(self) -> list[UnitState]:
        out = []
        for j in range(self.sim.n):
            sp = [s for hs in self.springs[j] for s in hs]
            out.append(
                UnitState(
                    unit=j,
                    angle=float(self.theta[j, 0]),
                    temperatures=tuple(s.temperature for s in sp if s is not None),
                    currents=tuple(float(c) for c in self.applied[j].ravel()),
                    touching=bool(self.touching[j]),
                    angles=tuple(float(a) for a in self.theta[j]),
                    blocked=bool(np.any(self.blocked[j])),
                    at_stop=bool(np.any(self.saturated[j])),
                    martensite=tuple(s.martensite_fraction for s in sp if s is not None),
                )
            )
        return out

    def _grid(self, values: NDArray[np.float64] | None, fill: float) -> NDArray[np.float64]:
        """The bank's per-wire ``values`` on the (n, H, 2) grid of springs (a new array), ``fill``
        where a module has an ideal actuator (or everywhere without a bank)."""
        shape = (self.sim.n, self.sim.H, 2)
        if values is not None and self._all_sma:
            return np.array(values, dtype=np.float64).reshape(shape)
        out = np.full(shape, fill)
        if values is not None:
            out[self._sel] = values
        return out

    @property
    def xi(self) -> NDArray[np.float64]:
        """Martensite fraction of every spring, (n, H, 2) (1 for ideal actuators)."""
        return self._grid(None if self.bank is None else self.bank.martensite_fraction, 1.0)

    def temperature(self) -> NDArray[np.float64]:
        """Temperature of every spring, (n, H, 2), K (the air's for ideal actuators)."""
        bank = self.bank
        return self._grid(None if bank is None else bank.temperature, self.sim.sc.robot.ambient)

    def energy(self) -> NDArray[np.float64]:
        """Electrical energy delivered to each module's springs so far, (n,), J."""
        E = self._grid(None if self.bank is None else self.bank.energy, 0.0)
        return np.asarray(E.sum(axis=(1, 2)))

    def resistance(self) -> NDArray[np.float64]:
        """Electrical resistance of every spring now, (n, H, 2), ohm (NaN for ideal ones).

        ``SMAWire.resistance`` of every wire at once: ``(xi r_M + (1 - xi) r_A) L / A``, the
        same operations (``xi`` clipped to [0, 1] as ``SMAMaterial.resistivity`` does)."""
        if self.bank is None:
            return self._grid(None, np.nan)
        rM, rA, L, A = self._ohm_parts
        x = np.minimum(np.maximum(self.bank.martensite_fraction, 0.0), 1.0)
        return self._grid((x * rM + (1.0 - x) * rA) * L / A, np.nan)

    def overheated(self) -> tuple[int, int, float, float] | None:
        """(module, side, temperature, limit) of the first spring past its safe temperature
        (the first in (module, hinge, side) order: the bank's)."""
        if self.bank is None:
            return None
        hot = np.flatnonzero(self.bank.temperature > self._limit)
        if hot.size == 0:
            return None
        k = int(hot[0])
        j, h, p = (int(v) for v in self._jhp[k])
        return j, (h + 1) * (1 - 2 * p), float(self.bank.temperature[k]), float(self._limit[k])

    def take(self, es: EngineState) -> None:
        """Adopt the engine's state (angles, flags, torques)."""
        self.theta = es.theta.copy()
        self.blocked = es.blocked.copy()
        self.saturated = es.at_stop.copy()
        self.moved = es.moved
        self.torques = es.torques
        cf = es.info.get("contact_force")
        self.contact_force = np.zeros(self.sim.n) if cf is None else np.asarray(cf)
        self.contact_arrays = module_contacts(es.contacts, self.sim.n)
        self.peak_angle = np.maximum(self.peak_angle, np.abs(self.theta))
        self.sim._base_now = es.base
        self.peak_contact = np.maximum(self.peak_contact, self.contact_force)

    def advance(self, t: float, dt: float) -> EngineState:
        """Heat the springs over ``[t, t + dt]`` (under their stress) and move the hinges."""
        sim = self.sim
        on = (self.current > 0) & (self.until > t + 1e-12)
        self.applied = np.where(on, self.current, 0.0)
        self.supply_peak = max(self.supply_peak, float(self.applied.sum()))
        xi_before = self.xi
        # close intervals whose timer ends in this step
        for j, h, p in zip(*np.nonzero(~np.isnan(self.heat_on) & (self.until <= t + dt)),
                           strict=True):  # fmt: skip
            self._close(int(j), int(h), int(p), float(self.until[j, h, p]))
        if self.bank is not None:
            sel = self._sel
            i = self.applied[sel]
            t_off = self.until[sel]
            # a timer that ends inside the step: the current flows until it ends
            split = (i > 0) & (t_off < t + dt - 1e-12)
            on_for = np.where(split, t_off - t, dt)
            self.bank.step(i, dt, self.stress[sel], on_for=on_for)
        springs = sim.cold_springs(self)
        self.min_xi = np.minimum(self.min_xi, springs.martensite)
        es = self.engine.advance(t, dt, springs)
        self.take(es)
        self.update_forces(springs, xi_before)
        return es

    def update_forces(self, springs: SpringSet, xi_before: NDArray[np.float64]) -> None:
        """The springs' memory, forces and stress at the angles now (statics hinge only)."""
        el = self.sim.spring_element
        if el is None or not self.engine_torques:
            return
        step = el._pair_step(
            self.theta, springs.mounted_length, springs.lever_arm, springs.martensite, xi_before,
            self.memory,
        )  # fmt: skip
        if step is None:  # the NumPy formulation (what the kernel computes)
            L = springs.lengths(self.theta)
            # update_memory, then the force at the new memory
            self.memory, F = el.memory_and_force(L, springs.martensite, xi_before, self.memory)
            # the stress that moves the transformation temperatures (Clausius-Clapeyron)
            self.stress = el.equivalent_stress(np.maximum(F, 0.0))
        else:
            self.memory, F, self.stress = step
        self.force = F
        self.peak_force = np.maximum(self.peak_force, F)


class _Recorder:
    """Samples of the run (one per control period in the co-simulation)."""

    def __init__(self, n: int, H: int, ambient: float) -> None:
        self.n, self.H, self.ambient = n, H, ambient
        self.t: list[float] = []
        self.base: list[NDArray[Any]] = []
        self.theta: list[NDArray[Any]] = []
        self.T: list[NDArray[Any]] = []
        self.xi: list[NDArray[Any]] = []
        self.i: list[NDArray[Any]] = []
        self.R: list[NDArray[Any]] = []
        self.E: list[NDArray[Any]] = []
        self.touch: list[NDArray[Any]] = []
        self.memory: list[NDArray[Any]] = []
        self.contact_force: list[NDArray[Any]] = []
        #: friction, force vector, point and slipping of the contacts per module (_contacts.py)
        self.contacts: dict[str, list[NDArray[Any]]] = {k: [] for k in CONTACT_ARRAYS}
        #: torque terms by name (TORQUE_TERMS), one (n, H) array per sample (NaN in the search)
        self.torques: dict[str, list[NDArray[Any]]] = {k: [] for k in TORQUE_TERMS}

    def add_idle(self, t: float, base: NDArray[Any], theta: NDArray[Any]) -> None:
        n, H = self.n, self.H
        self.t.append(t)
        self.base.append(base.copy())
        self.theta.append(theta.copy())
        self.T.append(np.full((n, H, 2), self.ambient))
        self.xi.append(np.ones((n, H, 2)))
        self.i.append(np.zeros((n, H, 2)))
        self.R.append(np.full((n, H, 2), np.nan))
        self.E.append(np.zeros(n))
        self.touch.append(np.zeros(n, dtype=bool))
        self.memory.append(np.zeros((n, H, 2)))
        self.contact_force.append(np.zeros(n))
        for name, arr in module_contacts([], n).items():
            if name in self.contacts:
                self.contacts[name].append(arr)
        for v in self.torques.values():
            v.append(np.full((n, H), np.nan))

    def add(self, t: float, st: _State) -> None:
        n, H = self.n, self.H
        T = st.temperature()
        xi = st.xi
        R = st.resistance()
        E = st.energy()
        on = (st.current > 0) & (st.until > t + 1e-12)
        self.t.append(t)
        self.base.append(st.base.copy())
        self.theta.append(st.theta.copy())
        self.T.append(T)
        self.xi.append(xi)
        self.i.append(np.where(on, st.current, 0.0))
        self.R.append(R)
        self.E.append(E)
        self.touch.append(st.touching.copy())
        self.memory.append(st.memory.copy())
        self.contact_force.append(st.contact_force.copy())
        for k in self.contacts:
            # module_contacts' arrays are new at every take and never written: no copy
            self.contacts[k].append(st.contact_arrays[k])
        for k, v in self.torques.items():
            tq = st.torques.get(k) if st.engine_torques else None
            v.append(np.full((n, H), np.nan) if tq is None else np.array(tq, dtype=float))


def _spring_grid(mods: Any, H: int) -> SMASpring | None:
    """Every spring's force element stacked to shape (n, H, 2) (None: ideal actuators only)."""
    from dataclasses import fields, replace

    try:
        one = [m.actuator.spring for m in mods]
    except InputError:
        if any(m.actuator.model == "sma" for m in mods):
            raise
        return None
    flat = stack_springs([s for s in one for _ in range(2 * H)])
    shape = (len(one), H, 2)
    values: dict[str, Any] = {}
    for f in fields(flat):
        v = getattr(flat, f.name)
        if isinstance(v, np.ndarray) and v.shape == (len(one) * 2 * H,):
            values[f.name] = v.reshape(shape)
    return replace(flat, **values)


def simulate_robot(
    scenario: RobotScenario,
    controller: Controller | None = None,
    progress: Progress | None = None,
) -> RobotResult:
    """Run a robot scenario; return its :class:`RobotResult`.

    Parameters
    ----------
    scenario : RobotScenario
        From :func:`tendrilsim.robot.load_robot_scenario`.
    controller : Controller, optional
        Use this controller instead of the scenario's (a user's own, for instance).
    progress : callable, optional
        ``progress(phase, fraction)``.

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, also where it reaches a compiled kernel (:func:`tendrilsim._jit.interrupted`).
    """
    from tendrilsim._jit import ctrl_c_as_interrupt

    with ctrl_c_as_interrupt():
        return RobotSimulator(scenario, controller, progress).run()
