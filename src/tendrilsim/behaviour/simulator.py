"""The tendril simulator: the state machine of the paper's Fig. 7.

search (circumnutation) -> touch -> support rules -> reflex coiling, section by section ->
grasp -> free-coiling pull (Eq. 10). See ``docs/scenario.md`` for the rules and
``docs/paper-comparison.md`` for how they reproduce the paper's cases.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim import mechanics as mech
from tendrilsim.behaviour import _coil_laws as CL
from tendrilsim.behaviour import _kernels as K
from tendrilsim.errors import WorkLimitError
from tendrilsim.geometry import ClosestPoints, Cylinder, Plane, Sphere, chain_self_distance
from tendrilsim.kinematics import chain_frames
from tendrilsim.result import FORMAT_VERSION, OUTCOMES, PHASES, Event, Result
from tendrilsim.scenario import CylinderSpec, PlaneSpec, Scenario, SphereSpec

__all__ = ["Simulator", "simulate"]

Shape = Cylinder | Sphere | Plane
Progress = Callable[[str, float], None]

SEARCH, COILING, FREE_COILING, STOPPED = range(4)


def _shape(spec: CylinderSpec | SphereSpec | PlaneSpec) -> Shape:
    if isinstance(spec, CylinderSpec):
        return Cylinder(spec.center, spec.axis, spec.radius, spec.length)
    if isinstance(spec, SphereSpec):
        return Sphere(spec.center, spec.radius)
    return Plane(spec.point, spec.normal)


def _shape_table(shapes: Sequence[Shape], roles: Sequence[str]) -> NDArray[np.float64]:
    table = np.zeros((max(len(shapes), 0), 10))
    for i, (s, role) in enumerate(zip(shapes, roles, strict=True)):
        row = table[i]
        row[1] = 1.0 if role == "obstacle" else 0.0
        if isinstance(s, Cylinder):
            row[0] = K.CYLINDER
            row[2:5], row[5:8], row[8], row[9] = s.center, s.axis, s.radius, s.half_length
        elif isinstance(s, Sphere):
            row[0] = K.SPHERE
            row[2:5], row[8] = s.center, s.radius
        else:
            row[0] = K.PLANE
            row[2:5], row[5:8] = s.point, s.normal
    return table


@dataclass
class _Touch:
    """A contact found by the search or the coiling."""

    time: float
    section: int
    shape: int
    point: NDArray[np.float64]  # on the tendril
    normal: NDArray[np.float64]  # outward normal of the surface
    arclength: float
    clearance: float = 0.0  # at the touch (negative: the support started inside the tendril)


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
        self.shapes = [_shape(s) for s in scenario.support]
        self.roles = [s.role for s in scenario.support]
        self.table = _shape_table(self.shapes, self.roles)
        cn = scenario.circumnutation
        self.params = np.array(
            [
                0.0 if cn.mode == "3d" else 1.0,
                cn.cone_angle,
                cn.cone_growth,
                cn.period,
                cn.start_azimuth,
                1.0 if cn.direction == "ccw" else -1.0,
                td.growth_rate,
                td.length,
                td.max_length if td.max_length is not None else td.length,
            ]
        )
        self.origin = np.zeros(3)
        self.events: list[Event] = []
        self.law_used = "none"  # the coiling law that ran (set by coil)
        self.law_bend = np.full(self.n, np.nan)
        self.self_distance = math.inf  # of the coil, m (inf: nothing within reach)

    # ---------------------------------------------------------------------------------------------
    def _base(self, t: float) -> NDArray[np.float64]:
        B = np.empty((4, 4))
        p = self.params
        K.base_pose(t, int(p[0]), p[1], p[2], p[3], p[4], p[5], B)
        B[:3, 3] = self.origin
        return B

    def _closest(
        self, shape: int, p0: NDArray[np.float64], p1: NDArray[np.float64]
    ) -> ClosestPoints:
        return self.shapes[shape].closest_points(p0, p1)

    def _event(
        self, time: float, kind: str, touch: _Touch | None = None, section: int = -1
    ) -> None:
        if touch is None:
            self.events.append(Event(time, kind, section))
        else:
            p = touch.point
            self.events.append(
                Event(
                    time, kind, touch.section, (float(p[0]), float(p[1]), float(p[2])), touch.shape
                )
            )

    def _grow_to(self, length: float) -> None:
        """The tendril's length when the search stops (it grows only while it searches)."""
        self.L = length
        self.ls = length / self.n

    def _progress(self, phase: str, fraction: float) -> None:
        if self.progress is not None:
            self.progress(phase, fraction)

    # ---------------------------------------------------------------------------------------------
    def search(self) -> _Touch | None:
        """Circumnutation until the straight tendril first comes within reach of a shape."""
        cn = self.sc.circumnutation
        t_max = cn.max_periods * cn.period
        if self.table.shape[0] == 0:
            return None
        w = 2.0 * math.pi / cn.period
        amp_max = cn.cone_angle + cn.cone_growth * cn.max_periods
        rate = (
            w + cn.cone_growth / cn.period
            if cn.mode == "3d"
            else amp_max * w + cn.cone_growth / cn.period
        )
        grows = self.sc.tendril.growth_rate > 0
        L_max = self.params[8] if grows else self.L
        # the search goes through [0, t_max] in windows of at most a period, so that Ctrl-C is
        # answered between them (a compiled kernel cannot be interrupted)
        window = cn.period
        t0, t = 0.0, math.nan
        while t0 < t_max and math.isnan(t):
            t1 = min(t0 + window, t_max)
            if self.sc.coiling.method == "exact":
                t, _, _ = K.split_first_root(
                    K.STRAIGHT, t1, cn.period / 64.0, rate, 0.0, self.sc.tendril.growth_rate,
                    L_max, 4.0 * self.ls,
                    self.sc.coiling.contact_tolerance, self.target, self.params, self.table,
                    self.origin, np.eye(4), 0.0, self.ls, t0,
                )  # fmt: skip
                if t < 0.0:
                    raise WorkLimitError(
                        f"the contact search near t = {t0:.6g} s needed more than "
                        f"{K.MAX_EVALUATIONS:,} evaluations (a piece moving too fast for the "
                        "contact tolerance); raise coiling.contact_tolerance, or use fewer or "
                        "nearer supports"
                    )
            else:
                dt = self.sc.coiling.angle_step / w
                t = K.step_search(
                    dt, t1, self.target, self.params, self.table, self.origin, self.L,
                    math.ceil(t0 / dt - 1e-9),
                )  # fmt: skip
            self._progress("search", 0.25 * t1 / t_max)
            t0 = t1
        if math.isnan(t):
            return None
        if self.sc.coiling.method != "exact":
            t = self._refine_step(t, self.sc.coiling.angle_step / w)
        B = self._base(t)
        self._grow_to(float(K.length_at(t, self.params, self.L)))
        p1 = self.origin + self.L * B[:3, 2]
        _, _, shape = K.straight_clearance(
            t, self.params, self.table, self.origin, self.L, np.empty((4, 4)), np.empty(3)
        )
        cp = self._closest(shape, self.origin, p1)
        s = max(float(cp.t[0]) * self.L, 0.0)
        section = min(int(s / self.ls), self.n - 1)
        return _Touch(t, section, shape, cp.on_segment[0], cp.normal[0], s, float(cp.clearance[0]))

    def _refine_step(self, t: float, dt: float) -> float:
        """The touching time within the step that detected it, by bisection (stepping search).

        The fixed steps find the step in which the tendril first comes within reach; a grazing
        touch's point along the tendril moves by ``sqrt(2 eps / kappa)`` for an overshoot ``eps``,
        so the time is refined inside that step (to 1e-9 of it) before the contact is taken.
        """
        if t <= 0.0:
            return t
        R, p1 = np.empty((4, 4)), np.empty(3)

        def touching(x: float) -> bool:
            c, _, _ = K.straight_clearance(x, self.params, self.table, self.origin, self.L, R, p1)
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

    # ---------------------------------------------------------------------------------------------
    def coil(
        self, first: _Touch, base: NDArray[np.float64], k: NDArray[np.float64],
        phi: NDArray[np.float64], bend_start: NDArray[np.float64], bend_end: NDArray[np.float64],
    ) -> tuple[str, list[_Touch], float]:  # fmt: skip
        """Reflex coiling from the first touch; fills ``k``, ``phi`` and the bending times.

        Returns the outcome, the touches (first included) and the time coiling ended.
        """
        n, ls = self.n, self.ls
        co = self.sc.coiling
        self.law_used = self._law_for(first, base)
        if self.law_used != "touch":
            return self._coil_by_law(first, base, k, phi, bend_start, bend_end)
        F = base.copy()
        F[:3, 3] += base[:3, 2] * (first.section + 1) * ls
        table = np.empty((n + 1, len(K.TOUCH_COLUMNS)))
        normal = first.normal.copy()
        touched, t, m = first.section, first.time, 0
        # return to Python about 5 times a second (progress, and Ctrl-C is answered at once)
        chunk = 64
        while True:
            tic = time.perf_counter()
            status, m, t, touched = K.coil_loop(
                F, normal, touched, first.shape, n, ls, self.limit, self.target,
                co.contact_tolerance, self.table, co.method == "stepping", co.angle_step,
                self.sc.circumnutation.mode == "2d", co.rate, t,
                k, phi, bend_start, bend_end, table, m, touched + 1 + chunk,
            )  # fmt: skip
            if status == K.WORK_LIMIT:
                raise WorkLimitError(
                    f"the reflex coiling of section {touched + 1} needed more than "
                    f"{K.MAX_EVALUATIONS:,} evaluations of the clearance; raise "
                    "coiling.contact_tolerance, or use fewer sections"
                )
            if status != K.PAUSED:
                break
            elapsed = time.perf_counter() - tic
            chunk = max(1, min(4 * chunk, int(chunk * 0.2 / max(elapsed, 1e-6))))
            self._progress("coiling", 0.25 + 0.5 * (touched + 1) / n)
        t_end = t
        touches = [first]
        for row in table[:m]:
            touch = _Touch(
                float(row[0]), int(row[1]), int(row[2]), row[3:6].copy(), row[6:9].copy(),
                float(row[9]),
            )  # fmt: skip
            touches.append(touch)
            other = self.roles[touch.shape] == "obstacle" or touch.shape != first.shape
            kind = "obstructed" if other else "coil_contact"
            self._event(touch.time, kind, touch)
        if status == K.LIMIT_REACHED or (
            status == K.GRASPED and not np.isnan(bend_end[n - 1]) and touches[-1].section < n - 1
        ):
            last_bent = int(np.nanargmax(bend_end))
            self._event(t_end, "limit", section=last_bent)
        outcome = {
            K.GRASPED: "grasped",
            K.LIMIT_REACHED: "limit_reached",
            K.OBSTRUCTED: "obstructed",
        }
        return outcome[status], touches, t_end

    def _law_for(self, first: _Touch, base: NDArray[np.float64]) -> str:
        """The coiling law that applies to this touch (``touch`` where a law cannot)."""
        law = self.sc.coiling.law
        shape = self.shapes[first.shape]
        if law == "touch" or not isinstance(shape, Cylinder):
            return "touch"
        if self.sc.circumnutation.mode == "2d" and abs(float(shape.axis @ base[:3, 1])) < 1 - 1e-9:
            return "touch"  # a planar tendril can wind only about an axis normal to its plane
        return law

    def _coil_by_law(
        self, first: _Touch, base: NDArray[np.float64], k: NDArray[np.float64],
        phi: NDArray[np.float64], bend_start: NDArray[np.float64], bend_end: NDArray[np.float64],
    ) -> tuple[str, list[_Touch], float]:  # fmt: skip
        """Reflex coiling on a cylinder by the ``geodesic`` or ``tight`` law (``_coil_laws``)."""
        n, ls = self.n, self.ls
        co = self.sc.coiling
        r = self.sc.tendril.radius
        b0 = first.section + 1
        F = base.copy()
        F[:3, 3] += base[:3, 2] * b0 * ls
        others_index = np.array([i for i in range(len(self.shapes)) if i != first.shape], np.int64)
        others = self.table[others_index] if others_index.size else np.zeros((0, 10))
        gap = co.pitch if co.pitch is not None else 2.0 * r
        table = np.empty((n - b0 + 2, len(K.TOUCH_COLUMNS)))
        self.law_bend = np.full(n, np.nan)
        row = self.table[first.shape]
        kp, pp = np.zeros(n - b0), np.zeros(n - b0)
        status, planned, _, _ = CL.plan_coil(
            CL.COILING_LAWS[self.law_used], F.copy(), np.asarray(first.point, float),
            row[2:5].copy(), row[5:8].copy(), float(row[8]) + r, gap, float(row[9]), ls, n - b0,
            self.limit, self.sc.circumnutation.mode == "2d", kp, pp, self.law_bend[b0:],
        )  # fmt: skip
        j, m, t_end = 0, 0, first.time
        # return to Python about 5 times a second (progress, and Ctrl-C is answered at once)
        chunk = 64
        obstructed = False
        while j < planned and not obstructed:
            j1 = min(planned, j + chunk)
            tic = time.perf_counter()
            obstructed, m, t_end = CL.bend_planned(
                j, j1, kp, pp, F, row.copy(), first.shape, others, others_index, b0, n, ls,
                co.method == "stepping", co.angle_step, co.contact_tolerance, self.target,
                co.rate, t_end, k, phi, bend_start, bend_end, table, m,
            )  # fmt: skip
            if math.isnan(t_end):
                raise WorkLimitError(
                    f"the coiling of sections {b0 + j}..{b0 + j1 - 1} needed more than "
                    f"{K.MAX_EVALUATIONS:,} clearance evaluations in one root search; raise "
                    "coiling.contact_tolerance, or use fewer sections or fewer shapes"
                )
            elapsed = time.perf_counter() - tic
            chunk = max(1, min(4 * chunk, int(chunk * 0.2 / max(elapsed, 1e-6))))
            j = j1
            self._progress("coiling", 0.25 + 0.5 * (b0 + j) / n)
        if obstructed:
            status = -1
        touches = [first]
        for row in table[:m]:
            touch = _Touch(
                float(row[0]), int(row[1]), int(row[2]), row[3:6].copy(), row[6:9].copy(),
                float(row[9]),
            )  # fmt: skip
            touches.append(touch)
            if touch.shape != first.shape:
                self._event(touch.time, "obstructed", touch)
            else:
                self._event(touch.time, "coil_contact", touch)
        if status == -1:
            return "obstructed", touches, t_end
        if status == CL.LIMIT_REACHED:
            self._event(t_end, "limit", section=int(np.nanargmax(bend_end)))
            return "limit_reached", touches, t_end
        if status == CL.OFF_END:
            self._event(t_end, "off_end", section=touches[-1].section)
        return "grasped", touches, t_end

    def _self_distance(
        self, k: NDArray[np.float64], phi: NDArray[np.float64], base: NDArray[np.float64],
        touches: list[_Touch],
    ) -> float:  # fmt: skip
        """Smallest distance between coiled chords more than half a turn apart (``inf``: none
        within reach), m; from the first contact's section to the tip."""
        first = touches[0]
        shape = self.shapes[first.shape]
        r = self.sc.tendril.radius
        a = (shape.radius if isinstance(shape, Cylinder | Sphere) else self.L) + r
        frames = chain_frames(k, np.full(self.n, self.ls), phi, base=base)
        d, _, _ = chain_self_distance(
            frames[first.section :, :3, 3], math.pi * a, 2.0 * r + 4.0 * self.ls
        )
        return d

    def _turns(
        self, k: NDArray[np.float64], phi: NDArray[np.float64], base: NDArray[np.float64],
        touches: list[_Touch],
    ) -> float:  # fmt: skip
        """Turns about the coiled cylinder's axis from the first contact to the last."""
        first = touches[0]
        shape = self.shapes[first.shape]
        on = [t for t in touches if t.shape == first.shape]
        if not isinstance(shape, Cylinder) or len(on) < 2:
            return 0.0
        frames = chain_frames(k, np.full(self.n, self.ls), phi, base=base)
        return _wrap_turns(frames, first, on[-1], shape, to_end=self.law_used != "touch")

    # ---------------------------------------------------------------------------------------------
    def run(self) -> Result:
        """Run the scenario and return its result."""
        sc = self.sc
        n, ls = self.n, self.ls
        k = np.zeros(n)
        phi = np.zeros(n)
        bend_start = np.full(n, np.nan)
        bend_end = np.full(n, np.nan)
        self.events = [Event(0.0, "start")]
        self._progress("search", 0.0)
        touch = self.search()
        if touch is None:
            t_max = sc.circumnutation.max_periods * sc.circumnutation.period
            self._grow_to(float(K.length_at(t_max, self.params, self.L)))
        ls = self.ls  # the length the tendril grew to while it searched
        self._progress("coiling", 0.25)
        cn = sc.circumnutation
        t_end_search = touch.time if touch is not None else cn.max_periods * cn.period
        base = self._base(t_end_search)
        touches: list[_Touch] = []
        outcome: str
        t_end = t_end_search
        if touch is None:
            outcome = "not_found"
            self._event(t_end, "not_found")
        else:
            self._event(touch.time, "contact", touch)
            touches = [touch]
            spec = sc.support[touch.shape]
            td = sc.tendril
            if spec.role == "obstacle":
                outcome = "obstructed"
                self._event(touch.time, "obstructed", touch)
            elif (
                isinstance(spec, CylinderSpec)
                and td.max_support_diameter is not None
                and (2.0 * spec.radius > td.max_support_diameter)
            ):
                outcome = "slipped"
                self._event(touch.time, "slip", touch)
            elif isinstance(spec, CylinderSpec) and spec.radius < td.min_coilable_radius:
                outcome = "too_thin"
                self._event(touch.time, "too_thin", touch)
            elif touch.arclength < td.min_free_length:
                outcome = "too_close"
                self._event(touch.time, "too_close", touch)
            elif touch.section >= n - 1:
                outcome = "tip_contact"
                self._event(touch.time, "tip_contact", touch)
            else:
                outcome, touches, t_end = self.coil(touch, base, k, phi, bend_start, bend_end)
                if outcome == "grasped":
                    turns = self._turns(k, phi, base, touches)
                    self.self_distance = self._self_distance(k, phi, base, touches)
                    if self.self_distance < 2.0 * sc.tendril.radius * (1.0 - 1e-6):
                        outcome = "self_contact"
                        self._event(t_end, "self_contact", touches[-1])
                    elif turns < sc.coiling.min_turns:
                        outcome = "short_wrap"
                        self._event(t_end, "short_wrap", touches[-1])
                    else:
                        self._event(t_end, "grasp", touches[-1])
        # free coiling
        fc = sc.free_coiling
        fc_info: dict[str, Any] | None = None
        fc_sections, fc_start, fc_stop, pull = 0, math.nan, math.nan, 0.0
        direction = np.zeros(3)
        if touch is not None and touches:
            first = touches[0]
            l0 = first.arclength
            n_c = l1 = 0.0  # a contact at the stem leaves no free-coiling part
            if l0 > 0:
                n_c = float(mech.coils_from_length(l0, fc.coil_diameter))
                l1 = float(mech.coiled_length(n_c, fc.wire_diameter, fc.packing))  # Eq. (10)
            fc_info = {
                "l0": l0,
                "n_c": n_c,
                "l1": l1,
                "pull_distance": max(l0 - l1, 0.0),
                "coil_diameter": fc.coil_diameter,
                "wire_diameter": fc.wire_diameter,
                "packing": fc.packing,
                "done": False,
            }
            if fc.shear_modulus is not None and l0 > 0:
                stiffness = float(
                    mech.spring_stiffness_from_length(
                        fc.shear_modulus, fc.wire_diameter, fc.coil_diameter, l0
                    )
                )  # Eq. (2)
                fc_info["stiffness"] = stiffness
                fc_info.update(self._pull_force(stiffness, l0, l1))
            if outcome == "grasped" and fc.enabled and l0 > l1:
                pull = l0 - l1
                fc_sections = first.section + 1
                fc_start, fc_stop = t_end, t_end + fc.duration
                direction = base[:3, 2].copy()
                self._event(fc_start, "fc_start", section=first.section)
                self._event(fc_stop, "fc_end", section=first.section)
                t_end = fc_stop
                fc_info["done"] = True
        result = Result(
            time=np.zeros(0), phase=np.zeros(0, dtype=np.int64), base_transform=np.zeros((0, 4, 4)),
            fc_length=np.zeros(0), stem_position=np.zeros((0, 3)), tip_position=np.zeros((0, 3)),
            section_length=np.full(n, ls), curvature=k, phi=phi, bend_start=bend_start,
            bend_end=bend_end, final_clearance=np.zeros(n), events=self.events, summary={},
            search_params=self.params.copy(), search_end=t_end_search,
            base_after_search=base.copy(), fc_sections=fc_sections, fc_start=fc_start,
            fc_end=fc_stop, fc_pull=pull, fc_direction=direction,
        )  # fmt: skip
        self._progress("sampling", 0.75)
        self._sample(result, t_end_search, t_end, touches)
        self._progress("done", 1.0)
        result.summary = self._summary(result, outcome, touches, fc_info, t_end)
        return result

    def _pull_force(self, stiffness: float, l0: float, l1: float) -> dict[str, Any]:
        """The FC spring's pull: linear ``K (L - l1)`` up to the wire's force limit.

        The spring, closed at ``l1``, is stretched to ``l0`` when the pull starts; its force is
        bounded by the allowed shear stress of the wire (Wahl-corrected) and by the SMA's
        recovery stress (as a shear stress, ``sigma / sqrt(3)``), whichever is lower.
        """
        fc = self.sc.free_coiling
        mat = mech.materials.nitinol_table3()
        tau_allowed = fc.allowed_shear_stress or mat.allowed_shear_stress
        sigma_rec = fc.recovery_stress or mat.recovery_stress
        assert tau_allowed is not None and sigma_rec is not None
        tau_rec = sigma_rec / math.sqrt(3.0)
        tau = min(tau_allowed, tau_rec)
        limit = float(mech.spring_force_limit(fc.coil_diameter, fc.wire_diameter, tau))
        linear = float(mech.spring_force(stiffness, l0, l1))
        force = min(linear, limit)
        # length of the FC part at which the force reaches the limit while it shortens
        elastic_from = l1 + limit / stiffness if stiffness > 0 else l0
        return {
            "pull_force": force,
            "pull_force_linear": linear,
            "pull_force_limit": limit,
            "pull_force_limited_by": "linear"
            if linear <= limit
            else ("allowed_shear_stress" if tau_allowed <= tau_rec else "recovery_stress"),
            "pull_force_elastic_below": min(elastic_from, l0),
            "pull_work": _pull_work(stiffness, l0, l1, limit),
            "allowed_shear_stress": tau_allowed,
            "recovery_stress": sigma_rec,
        }

    # ---------------------------------------------------------------------------------------------
    def _sample(self, r: Result, t_search: float, t_end: float, touches: list[_Touch]) -> None:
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
        times.append(np.array([e.time for e in self.events if e.kind != "coil_contact"] + [t_end]))
        t = np.unique(np.concatenate(times))
        N = t.shape[0]
        phase = np.full(N, SEARCH, dtype=np.int64)
        phase[t >= t_search] = COILING if np.any(bent) else STOPPED
        if r.fc_sections > 0:
            phase[t > r.fc_start] = FREE_COILING
        phase[t >= t_end] = STOPPED
        base = np.empty((N, 4, 4))
        tip = np.empty((N, 3))
        # in chunks of about 2e6 section transforms, so that Ctrl-C is answered between them
        step = max(1, int(2e6 // max(self.n, 1)))
        fc_vec = r.fc_vector()
        for i0 in range(0, N, step):
            i1 = min(N, i0 + step)
            K.tips_into(
                t[i0:i1], r.search_params, r.search_end, r.base_after_search, r.curvature, r.phi,
                r.section_length, r.bend_start, r.bend_end, fc_vec, base[i0:i1], tip[i0:i1],
            )  # fmt: skip
            self._progress("sampling", 0.75 + 0.25 * i1 / N)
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
            K.frames_and_clearance(kk, ll, pp, B, self.table, fr, clr, idx)
        else:
            clr[:] = np.inf
        r.final_clearance = clr

    def _summary(
        self, r: Result, outcome: str, touches: list[_Touch], fc_info: dict[str, Any] | None,
        t_end: float,
    ) -> dict[str, Any]:  # fmt: skip
        sc = self.sc
        B, kk, pp, ll = r.state_at(t_end)
        first = touches[0] if touches else None
        touch_order = [t.section for t in touches if self.roles[t.shape] == "support"]
        rep = sc.coiling.report_tolerance
        rep = 0.05 * self.ls if rep is None else rep
        contact_sections: list[int] = []
        coil_gap: dict[str, float] | None = None
        if touches and outcome in (
            "grasped",
            "short_wrap",
            "self_contact",
            "limit_reached",
            "obstructed",
        ):
            # the final chords within the report tolerance of a support (free coiling does not
            # move the grasping part); see docs/scenario.md
            supports = self.table[self.table[:, 1] < 0.5]
            clr = np.empty(self.n)
            t_grasp = r.fc_start if r.fc_sections > 0 else t_end  # before the pull
            Bg, kg, pg, lg = r.state_at(t_grasp)
            K.frames_and_clearance(
                kg, lg, pg, Bg, supports, np.empty((self.n + 1, 4, 4)), clr,
                np.empty(self.n, dtype=np.int64),
            )  # fmt: skip
            in_reach = clr <= sc.tendril.radius + rep
            first = touches[0]
            contact_sections = [int(i) for i in np.nonzero(in_reach)[0] if i >= first.section]
            if self.law_used in ("geodesic", "tight"):
                # how close the law laid its sections on the support (the first few land on it:
                # docs/scenario.md)
                laid = [t.section for t in touches[1:] if t.shape == first.shape]
                if laid:
                    gaps = clr[laid] - sc.tendril.radius
                    coil_gap = {"min": float(np.min(gaps)), "max": float(np.max(gaps))}
        elif touches:
            contact_sections = [touches[0].section]
        coils: float | None = None
        wrapped: float | None = None
        circumferences: float | None = None
        support: dict[str, Any] | None = None
        on_first = [t for t in touches if first is not None and t.shape == first.shape]
        coiled = (
            outcome in ("grasped", "short_wrap", "self_contact", "limit_reached", "obstructed")
            and len(on_first) > 1
        )
        if first is not None and self.roles[first.shape] == "support":
            spec = sc.support[first.shape]
            support = {"index": first.shape, "kind": spec.kind, "name": spec.name}
            last = [t for t in touches if t.shape == first.shape][-1]  # on the coiled support
            shape = self.shapes[first.shape]
            by_law = self.law_used in ("geodesic", "tight")
            # a law's coil ends at the end of its last section on the support
            s_last = (last.section + 1) * self.ls if by_law else last.arclength
            if coiled:
                wrapped = max(s_last - first.arclength, 0.0)
            if isinstance(spec, CylinderSpec) and isinstance(shape, Cylinder) and coiled:
                frames = r.frames_at(t_end) if r.fc_sections == 0 else r.frames_at(r.fc_start)
                coils = _wrap_turns(frames, first, last, shape, to_end=by_law)
                circumferences = max(s_last - first.arclength, 0.0) / (2.0 * math.pi * spec.radius)
            if isinstance(spec, CylinderSpec):
                support["radius"] = spec.radius
                support["diameter"] = 2 * spec.radius
        summary: dict[str, Any] = {
            "format_version": FORMAT_VERSION,
            "scenario": sc.name,
            "outcome": outcome,
            "outcome_meaning": OUTCOMES[outcome],
            "method": sc.coiling.method,
            "sections": self.n,
            "length": self.L,
            "duration": t_end,
            "support": support,
            "supports": [_support_geometry(spec) for spec in sc.support],
            "first_contact": None
            if first is None
            else {
                "section": first.section,
                "arclength": first.arclength,
                "point": first.point.tolist(),
                "time": first.time,
                "support": first.shape,
                "clearance": first.clearance,
            },
            "capstan": None
            if coils is None or sc.tendril.friction is None
            else {
                "friction": sc.tendril.friction,
                "wrap_angle": 2.0 * math.pi * coils,
                "holding_ratio": float(
                    mech.capstan_ratio(sc.tendril.friction, 2.0 * math.pi * coils)
                ),
            },
            "coiling_law": self.law_used,
            "min_turns": sc.coiling.min_turns,
            "bending": _bending_stats(kk, self.ls, self.law_bend, touches),
            "contact_sections": contact_sections,
            "coil_gap": coil_gap,
            "self_distance": None if math.isinf(self.self_distance) else self.self_distance,
            "touch_order": touch_order,
            "report_tolerance": rep,
            "coils": coils,
            "wrapped_length": wrapped,
            "wrapped_circumferences": circumferences,
            "min_coilable_radius": sc.tendril.min_coilable_radius,
            "tendril": {
                "sections": self.n,
                "length": self.L,
                "section_length": self.ls,
                "radius": sc.tendril.radius,
                "limit_angle": sc.tendril.limit_angle,
            },
            "free_coiling": fc_info,
            "final": {
                "base_transform": B.tolist(),
                "curvature": kk.tolist(),
                "phi": pp.tolist(),
                "length": ll.tolist(),
                "min_clearance": float(np.min(r.final_clearance)) if self.n else None,
            },
            "events": [
                {
                    "time": e.time,
                    "kind": e.kind,
                    "section": e.section,
                    "point": None if math.isnan(e.point[0]) else list(e.point),
                    "support": e.support,
                }
                for e in self.events
            ],
            "phases": list(PHASES),
            "units": {
                "length": "m",
                "arclength": "m",
                "point": "m",
                "time": "s",
                "duration": "s",
                "wrapped_length": "m",
                "curvature": "1/m",
                "phi": "rad",
                "base_transform": "m (translation)",
                "l0": "m",
                "l1": "m",
                "pull_distance": "m",
                "stiffness": "N/m",
                "pull_force": "N",
                "pull_force_linear": "N",
                "pull_force_limit": "N",
                "pull_force_elastic_below": "m",
                "pull_work": "J",
                "allowed_shear_stress": "Pa",
                "recovery_stress": "Pa",
                "bending": "rad (per section)",
                "radius": "m",
                "diameter": "m",
                "min_clearance": "m",
                "self_distance": "m (closest centre lines of coiled chords half a turn apart)",
                "coil_gap": "m (coiled chords' clearance; negative: inside the offset surface)",
                "section_length": "m",
                "limit_angle": "rad",
                "coils": "turns about the support axis (wrap angle / 2 pi)",
                "wrapped_circumferences": "wrapped length / support circumference",
                "wrap_angle": "rad",
                "holding_ratio": "1 (tension at the first contact / tension at the tip)",
                "coil_diameter": "m",
                "wire_diameter": "m",
            },
        }
        return summary


def _support_geometry(spec: CylinderSpec | SphereSpec | PlaneSpec) -> dict[str, Any]:
    """A shape of the scenario as plain data (SI, unit axis/normal) for views of the result."""
    d: dict[str, Any] = {"kind": spec.kind, "role": spec.role, "name": spec.name}
    if isinstance(spec, CylinderSpec):
        axis = np.asarray(spec.axis, dtype=float)
        d.update(
            center=list(spec.center), axis=(axis / np.linalg.norm(axis)).tolist(),
            radius=spec.radius, length=spec.length,
        )  # fmt: skip
    elif isinstance(spec, SphereSpec):
        d.update(center=list(spec.center), radius=spec.radius)
    else:
        normal = np.asarray(spec.normal, dtype=float)
        d.update(point=list(spec.point), normal=(normal / np.linalg.norm(normal)).tolist())
    return d


def _bending_stats(
    k: NDArray[np.float64], ls: float, law_bend: NDArray[np.float64], touches: list[_Touch]
) -> dict[str, Any] | None:
    """Bending angle per coiled section (rad): what the sections took and the law's own curve."""
    if len(touches) < 2:
        return None
    idx = sorted({t.section for t in touches[1:] if t.shape == touches[0].shape})
    if not idx:
        return None
    theta = np.asarray(k)[idx] * ls
    lb = np.asarray(law_bend)[idx]
    out: dict[str, Any] = {
        "sections": len(idx),
        "median": float(np.median(theta)),
        "min": float(np.min(theta)),
        "max": float(np.max(theta)),
        "first": float(theta[0]),
    }
    if np.all(np.isfinite(lb)):
        out["law_median"] = float(np.median(lb))
    return out


def _wrap_turns(
    frames: NDArray[np.float64], first: _Touch, last: _Touch, cyl: Cylinder, to_end: bool = False
) -> float:
    """Turns about the cylinder's axis of the tendril from the first contact point to the last
    (``to_end``: to the end of the last touching section)."""
    pts = [first.point]
    pts += [frames[i, :3, 3] for i in range(first.section + 1, last.section + 1)]
    pts.append(frames[last.section + 1, :3, 3] if to_end else last.point)
    P = np.asarray(pts) - cyl.center
    a = cyl.axis
    e1 = np.cross(a, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(a, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    ang = np.unwrap(np.arctan2(P @ e2, P @ e1))
    return float(abs(ang[-1] - ang[0]) / (2.0 * math.pi))


def _pull_work(stiffness: float, l0: float, l1: float, limit: float) -> float:
    """Work of the pull from ``l0`` to ``l1``, J: ``int min(K (L - l1), F_max) dL``."""
    if l0 <= l1:
        return 0.0
    x = l0 - l1  # stretch at the start
    xe = min(x, limit / stiffness) if stiffness > 0 else x  # stretch below which it is linear
    return float(limit * (x - xe) + 0.5 * stiffness * xe * xe)


def simulate(scenario: Scenario, progress: Progress | None = None) -> Result:
    """Run a scenario; return its :class:`~tendrilsim.result.Result`.

    Parameters
    ----------
    scenario : Scenario
        From :func:`tendrilsim.load_scenario` or :func:`tendrilsim.scenario.scenario_from_dict`.
    progress : callable, optional
        ``progress(phase, fraction)`` callback.
    """
    return Simulator(scenario, progress).run()
