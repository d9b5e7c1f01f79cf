"""The robot's result: time histories per module, the summary, save and load.

``result.npz`` (SI; its ``units`` entry names the unit of every array)

==========================  ==============  =================================================
name                        shape           meaning
==========================  ==============  =================================================
``time``                    (N,)            sample times, s (search, then every control period)
``base_transform``          (N, 4, 4)       pose of the chain's base (m)
``angle``                   (N, n, H)       hinge angles, rad (H = 1 for 2d, 2 for 3d modules)
``temperature``             (N, n, H, 2)    spring temperatures, K; last axis: the spring
                                            pulling toward + and toward -
``martensite``              (N, n, H, 2)    martensite fraction of each spring (1 cold)
``current``                 (N, n, H, 2)    current from this sample to the next, A
``resistance``              (N, n, H, 2)    spring resistance at the sample, ohm (NaN: ideal)
``energy``                  (N, n)          electrical energy delivered so far, J
``touching``                (N, n)          whether the module's switch is pressed
``memory``                  (N, n, H, 2)    each spring's transformation strain (the force
                                            element's phase history; 0: never detwinned)
``contact_force``           (N, n)          normal force of the contacts on each module, N
``torque_<term>``           (N, n, H)       every torque about every hinge, N m, for each term
                                            of ``TORQUE_TERMS`` (spring, gravity, payload,
                                            table, friction, damping, contact, stop); their sum
                                            is the hinge's balance (0 in statics). NaN in the
                                            search and with the kinematic hinge (no torques)
``module_length``           (n,)            m
``module_hinge``            (n,)            hinge position from the module's base, m
``module_width``            (n,)            m
``contact_friction``        (N, n)          magnitude of the summed friction force on each
                                            module, N (0 where the engine has no friction)
``contact_vector``          (N, n, 3)       total contact force on each module (normal and
                                            friction, world frame), N
``contact_point``           (N, n, 3)       its mean point (normal-force weighted), m; NaN: none
``contact_slipping``        (N, n)          whether a contact of the module slides
``contact_element_force``   (N, 2 n, 3)     total contact force on each element (basal 2 j,
                                            upper 2 j + 1; world frame), N
``contact_element_moment``  (N, 2 n, 3)     its moment about the world origin, N m: the
                                            contacts' torque about hinge j (axis a, point p) is
                                            ``a . sum_e (M_e - p x F_e)`` over e >= 2 j + 1
==========================  ==============  =================================================

``summary.json``: the outcome, the per-module table and the totals (see ``docs/robot.md``).
"""

from __future__ import annotations

import json
import math
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim import _plots
from tendrilsim._json import jsonable
from tendrilsim._repr import short_repr, time_span
from tendrilsim._typing import Figure
from tendrilsim.errors import InputError
from tendrilsim.result import write_result_folder
from tendrilsim.robot._chain import ModuleChain
from tendrilsim.robot._contacts import contact_summary
from tendrilsim.robot.engines._protocol import TORQUE_TERMS

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.robot._sim import RobotSimulator, _Recorder, _State

__all__ = ["OUTCOMES", "ROBOT_FORMAT_VERSION", "RobotResult", "load_robot_result"]

ROBOT_FORMAT_VERSION = 1

#: every outcome of a robot run, with its meaning
OUTCOMES: dict[str, str] = {
    "grasped": "the reflex reached the last module and the chain wraps the support by at "
    "least grasp_wrap",
    "support_too_large": "every module coiled, but the chain is too short to wrap the support "
    "by grasp_wrap",
    "saturated": "a module reached its hinge's stop without the next module touching: the "
    "support is too thin for the hinge angle",
    "wrap_not_closed": "a module stopped bending (its heating ended) before the next module "
    "touched: too little heat (current, on_time)",
    "unsensed": "the chain touched a support where no switch is (an upper element or a front "
    "face), so no module reacted",
    "not_found": "the search ended without contact",
    "obstructed": "the first contact was an obstacle (not a support)",
    "slipped": "the support is wider than max_support_diameter",
    "too_close": "the first contact is nearer the base than min_free_length",
    "tip_contact": "the first contact is on the last module, past its hinge: nothing to bend",
    "underpowered": "a hinge cannot reach what the wrap needs: the load (the distal modules' "
    "weight, the payload, friction) takes more torque than its springs give",
    "overheated": "a spring was driven past the alloy's documented safe temperature",
    "stopped": "the controller stopped the robot",
    "unfinished": "the duration ran out while modules were still heating or moving",
}

UNITS = {
    "time": "s",
    "base_transform": "m (translation)",
    "angle": "rad",
    "temperature": "K",
    "martensite": "1 (martensite fraction)",
    "current": "A",
    "resistance": "ohm",
    "energy": "J",
    "touching": "bool",
    "module_length": "m",
    "module_hinge": "m",
    "module_width": "m",
    "memory": "1 (transformation strain)",
    "contact_force": "N",
    **{f"torque_{k}": "N*m" for k in TORQUE_TERMS},
    "contact_friction": "N",
    "contact_vector": "N",
    "contact_point": "m",
    "contact_slipping": "bool",
    "contact_element_force": "N",
    "contact_element_moment": "N*m",
}


@dataclass
class RobotResult:
    """What a robot run produced (SI). See the module docstring for the arrays."""

    time: NDArray[np.float64]
    base_transform: NDArray[np.float64]
    angle: NDArray[np.float64]
    temperature: NDArray[np.float64]
    martensite: NDArray[np.float64]
    current: NDArray[np.float64]
    resistance: NDArray[np.float64]
    energy: NDArray[np.float64]
    touching: NDArray[np.bool_]
    module_length: NDArray[np.float64]
    module_hinge: NDArray[np.float64]
    module_width: NDArray[np.float64]
    summary: dict[str, Any] = field(default_factory=dict)
    memory: NDArray[np.float64] | None = None
    contact_force: NDArray[np.float64] | None = None
    torques: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    def torque_residual(self) -> NDArray[np.float64]:
        """Sum of the recorded torque terms about every hinge, (N, n, H), N m (NaN: none)."""
        if not self.torques:
            return np.full(self.angle.shape, np.nan)
        return np.asarray(sum(self.torques[k] for k in TORQUE_TERMS if k in self.torques))

    #: contact histories per module (:data:`tendrilsim.robot._contacts.CONTACT_ARRAYS`; with
    #: ``contact_force`` the normal force), None where the result has none
    contact_friction: NDArray[np.float64] | None = None
    contact_vector: NDArray[np.float64] | None = None
    contact_point: NDArray[np.float64] | None = None
    contact_slipping: NDArray[np.bool_] | None = None
    contact_element_force: NDArray[np.float64] | None = None
    contact_element_moment: NDArray[np.float64] | None = None

    @property
    def outcome(self) -> str:
        """The outcome's name (see :data:`OUTCOMES`)."""
        return str(self.summary["outcome"])

    @property
    def n_modules(self) -> int:
        """Number of modules."""
        return int(self.module_length.shape[0])

    def chain(self) -> ModuleChain:
        """The chain's geometry."""
        from tendrilsim.robot._chain import ModuleChain

        return ModuleChain(
            self.module_length.tolist(),
            self.module_hinge.tolist(),
            (0.5 * self.module_width).tolist(),
            self.angle.shape[2],
        )

    def frames_at(self, k: int) -> NDArray[np.float64]:
        """Frames ``[F_0, H_0, ..., F_n]`` at sample ``k``, shape (2 n + 1, 4, 4)."""
        return self.chain().frames(self.base_transform[k], self.angle[k])

    def points_at(self, k: int) -> NDArray[np.float64]:
        """The chain's polyline (base, hinge, top of each module), shape (2 n + 1, 3), m."""
        return self.frames_at(k)[:, :3, 3]

    def module_temperature(self) -> NDArray[np.float64]:
        """Hottest spring of each module at each sample, shape (N, n), K."""
        return self.temperature.reshape(self.time.shape[0], self.n_modules, -1).max(axis=2)

    def arrays(self) -> dict[str, Any]:
        """The arrays written to ``result.npz``."""
        return {
            "format_version": np.int64(ROBOT_FORMAT_VERSION),
            "kind": "robot",
            "units": json.dumps(UNITS),
            "time": self.time,
            "base_transform": self.base_transform,
            "angle": self.angle,
            "temperature": self.temperature,
            "martensite": self.martensite,
            "current": self.current,
            "resistance": self.resistance,
            "energy": self.energy,
            "touching": self.touching,
            "module_length": self.module_length,
            "module_hinge": self.module_hinge,
            "module_width": self.module_width,
            **({} if self.memory is None else {"memory": self.memory}),
            **({} if self.contact_force is None else {"contact_force": self.contact_force}),
            **{f"torque_{k}": v for k, v in self.torques.items()},
            **self.contact_arrays(),
        }

    def contact_arrays(self) -> dict[str, Any]:
        """The contact histories that the run recorded (empty if its engine computes none)."""
        from tendrilsim.robot._contacts import CONTACT_ARRAYS

        return {k: getattr(self, k) for k in CONTACT_ARRAYS if getattr(self, k) is not None}

    def save(self, directory: str | os.PathLike[str]) -> Path:
        """Write ``result.npz`` and ``summary.json`` into ``directory``, atomically.

        A run with more than 100 events keeps them in ``result.npz`` (``events_json``: the
        list as JSON text) and ``summary.json`` holds a pointer; :func:`load_robot_result`
        puts them back.
        """
        from tendrilsim.result import _JSON_LIST_MAX

        arrays, summary = self.arrays(), self.summary
        events = summary.get("events")
        if isinstance(events, list) and len(events) > _JSON_LIST_MAX:
            arrays["events_json"] = np.str_(json.dumps(jsonable(events)))
            summary = {
                **summary,
                "events": {"stored_in": "result.npz", "array": "events_json",
                           "count": len(events)},
            }  # fmt: skip
        return write_result_folder(directory, arrays, summary)

    def plot(self, which: str = "pose", **kw: Any) -> Figure:
        """One of the run's figures (matplotlib), drawn by :mod:`tendrilsim.viz.robot`.

        Parameters
        ----------
        which : str
            ``"pose"`` (the chain at sample ``k``, default the last: ``plot("pose", k=0)``) or
            ``"history"`` (hinge angles, spring temperatures and currents over time); the same
            figures as ``tendrilsim render`` (``robot_pose``, ``robot_history``).
        **kw
            Passed to the figure function.

        Returns
        -------
        matplotlib.figure.Figure
        """
        return _plots.figure("robot", self, which, **kw)

    def __repr__(self) -> str:
        engine = self.summary.get("engine")
        return short_repr(
            "RobotResult", scenario=str(self.summary.get("scenario", "")),
            outcome=str(self.summary.get("outcome", "")), modules=self.n_modules,
            hinges=int(self.angle.shape[2]) if self.angle.ndim == 3 else 0,
            samples=int(self.time.shape[0]), time=time_span(self.time),
            **({"engine": str(engine.get("name", ""))} if isinstance(engine, dict) else {}),
        )  # fmt: skip


def load_robot_result(directory: str | os.PathLike[str]) -> RobotResult:
    """Load a folder written by :meth:`RobotResult.save`."""
    d = Path(directory)
    try:
        summary = json.loads((d / "summary.json").read_text(encoding="utf-8"))
        data = np.load(d / "result.npz", allow_pickle=False)
        if str(data["kind"]) != "robot":
            raise KeyError("kind")
        version = int(data["format_version"])
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise InputError(f"{d}: not a tendrilsim robot result folder ({exc})") from None
    if version > ROBOT_FORMAT_VERSION:
        raise InputError(f"{d}: robot result format {version} is newer than this tendrilsim reads")
    keys = (
        "time", "base_transform", "angle", "temperature", "martensite", "current", "resistance",
        "energy", "touching", "module_length", "module_hinge", "module_width",
    )  # fmt: skip
    from tendrilsim.robot._contacts import CONTACT_ARRAYS

    extra: dict[str, Any] = {
        k: data[k] for k in ("memory", "contact_force", *CONTACT_ARRAYS) if k in data
    }
    torques = {k: data[f"torque_{k}"] for k in TORQUE_TERMS if f"torque_{k}" in data}
    events = summary.get("events")
    if isinstance(events, dict) and events.get("array") == "events_json" and "events_json" in data:
        summary["events"] = json.loads(str(data["events_json"]))
    return RobotResult(**{k: data[k] for k in keys}, summary=summary, torques=torques, **extra)


# -------------------------------------------------------------------------------------------------
def _wrap_angle(points: NDArray[np.float64], center: Any, axis: Any) -> float:
    """Angle (rad) swept about ``axis`` by the polyline ``points``."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    e1 = np.cross(a, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(a, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    P = points - np.asarray(center, dtype=float)
    ang = np.unwrap(np.arctan2(P @ e2, P @ e1))
    return float(abs(ang[-1] - ang[0]))


def _forces(sim: RobotSimulator, st: _State, res: RobotResult) -> dict[str, Any]:
    """Per module: peak spring stress (Wahl) against the allowed, torque margin, contact force;
    totals: the largest torque demanded and the payload the chain could hold (statics only)."""
    n = sim.n
    per: list[dict[str, Any]] = [{} for _ in range(n)]
    totals: dict[str, Any] = {}
    el = sim.spring_element
    if el is None or not st.engine_torques:
        return {"per_module": per, "totals": totals}
    tau = el.shear_stress(np.maximum(st.peak_force, 0.0))  # (n, H, 2), Pa
    hinge = getattr(st.engine, "hinge", None)
    if hinge is not None and hasattr(hinge, "capacity"):
        margin, per_kg = hinge.capacity(st)
    else:  # an engine without a quasi-static hinge model (mujoco): no margins to report
        margin = np.full((n, sim.H), np.nan)
        per_kg = np.zeros((n, sim.H))
    for j, m in enumerate(sim.mods):
        mat = m.actuator.wire.material
        per[j] = {
            "peak_spring_force": float(st.peak_force[j].max()),
            "peak_spring_stress": float(tau[j].max()),
            "allowed_stress": getattr(mat, "allowed_shear_stress", None),
            "torque_margin": [None if math.isnan(x) else float(x) for x in margin[j]],
            "peak_contact_force": float(st.peak_contact[j]),
        }
    load = res.torques["gravity"] + res.torques["payload"] + res.torques["table"]
    finite = np.nan_to_num(np.abs(load), nan=-1.0)
    where = np.unravel_index(int(np.argmax(finite)), finite.shape)
    totals["largest_torque_demanded"] = float(max(finite.max(), 0.0))
    totals["largest_torque_demanded_at"] = {
        "module": int(where[1]),
        "time": float(res.time[int(where[0])]),
    }
    with np.errstate(divide="ignore", invalid="ignore"):
        cap = np.where(per_kg > 1e-15, margin / per_kg, np.inf)
    hold = float(np.min(cap))
    totals["holdable_payload"] = None if not math.isfinite(hold) else max(hold, 0.0)
    if hinge is None or not hasattr(hinge, "capacity"):
        totals["holdable_payload"] = None
    return {"per_module": per, "totals": totals}


def _shortfall(sim: RobotSimulator, st: _State, k: int, h: int) -> tuple[str, str] | None:
    """``("underpowered", reason)`` when module ``k``'s springs, fully transformed, cannot carry
    its load to the angle where module ``k + 1`` would touch (None: more heat would do it)."""
    heat = st.heat_intervals[k]
    if not heat:
        return None
    side = heat[-1][2]
    s = 1.0 if side > 0 else -1.0
    need = sim.angle_to_touch(st.theta, k, h, s)
    hinge = getattr(st.engine, "hinge", None)
    if hinge is None or not hasattr(hinge, "demand"):
        return None
    m = sim.mods[k]
    if m.actuator.model == "ideal":
        return None  # an ideal actuator delivers whatever its motion needs
    target = s * m.limit_angle if need is None else need
    demand, available, parts = hinge.demand(st, k, h, s, target)
    if s * available >= s * demand:
        return None  # fully heated, the springs would get there: too little heat
    where = (
        f"{math.degrees(abs(target)):.4g} deg, where module {k + 1} would touch"
        if need is not None
        else f"its stop ({math.degrees(m.limit_angle):.4g} deg; module {k + 1} would not touch "
        "even there)"
    )
    now = float(st.theta[k, h])
    balance = _balance_angle(hinge, st, k, h, s, now, target)
    give = s * available
    pull = " (negative: they pull back)" if give < 0.0 else ""
    free = m.free_angle
    stroke = (
        f"; a fully recovered spring turns the hinge by {math.degrees(free):.4g} deg (stroke / "
        "lever arm)"
        if free < abs(target)
        else ""
    )
    return "underpowered", (
        f"module {k} cannot turn its hinge to {where}: fully transformed, its springs balance "
        f"the load ({parts}) at {math.degrees(abs(balance)):.4g} deg{stroke}; at "
        f"{math.degrees(abs(target)):.4g} deg the load needs {s * demand:.4g} N m toward it and "
        f"the springs give {give:.4g} N m{pull}: short by {s * (demand - available):.4g} N m "
        f"there (it stopped at {math.degrees(abs(now)):.4g} deg)"
    )


def _balance_angle(
    hinge: Any, st: _State, k: int, h: int, s: float, start: float, target: float
) -> float:
    """The angle between ``start`` and ``target`` (rad) where hinge (k, h)'s fully transformed
    springs stop carrying its load: the first where ``s (available - demand)`` turns negative
    (scanned in 40 steps, then bisected to 1e-6 of the span); ``start`` if they do not carry it
    there."""

    def surplus(a: float) -> float:
        demand, available, _ = hinge.demand(st, k, h, s, a)
        return s * (available - demand)

    grid = np.linspace(start, target, 41)
    lo = start
    if surplus(lo) < 0.0:
        return start
    for a in grid[1:]:
        if surplus(float(a)) < 0.0:
            hi = float(a)
            break
        lo = float(a)
    else:
        return target
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if surplus(mid) < 0.0:
            hi = mid
        else:
            lo = mid
        if abs(hi - lo) <= 1e-6 * max(abs(target - start), 1e-12):
            break
    return 0.5 * (lo + hi)


def _engine_summary(engine: Any) -> dict[str, Any]:
    """The engine's name and what it says about itself (``summary_info``: physics timestep...)."""
    out: dict[str, Any] = {"name": str(getattr(engine, "name", type(engine).__name__))}
    hinge = getattr(engine, "hinge", None)
    if hinge is not None:
        out["hinge"] = str(getattr(hinge, "name", type(hinge).__name__))
    info = getattr(engine, "summary_info", None)
    if callable(info):
        out.update(info())
    return out


def build_result(
    sim: RobotSimulator, rec: _Recorder, events: list[dict[str, Any]], st: _State, outcome: str,
    reason: str, first: dict[str, Any] | None, t_search: float, t_end: float,
) -> RobotResult:  # fmt: skip
    """Assemble the arrays and the summary of a run."""
    sc, rb, n = sim.sc, sim.sc.robot, sim.n
    res = RobotResult(
        time=np.asarray(rec.t), base_transform=np.asarray(rec.base), angle=np.asarray(rec.theta),
        temperature=np.asarray(rec.T), martensite=np.asarray(rec.xi), current=np.asarray(rec.i),
        resistance=np.asarray(rec.R), energy=np.asarray(rec.E),
        touching=np.asarray(rec.touch, dtype=bool), module_length=sim.chain.lengths.copy(),
        module_hinge=sim.chain.hinge_pos.copy(),
        module_width=np.array([m.width for m in sim.mods]),
        memory=np.asarray(rec.memory), contact_force=np.asarray(rec.contact_force),
        torques={k: np.asarray(v) for k, v in rec.torques.items()} if st.engine_torques else {},
        contact_friction=np.asarray(rec.contacts["contact_friction"]),
        contact_vector=np.asarray(rec.contacts["contact_vector"]),
        contact_point=np.asarray(rec.contacts["contact_point"]),
        contact_slipping=np.asarray(rec.contacts["contact_slipping"], dtype=bool),
        contact_element_force=np.asarray(rec.contacts["contact_element_force"]),
        contact_element_moment=np.asarray(rec.contacts["contact_element_moment"]),
    )  # fmt: skip
    for j in range(n):  # heating still on at the end
        for h in range(sim.H):
            for p in range(2):
                st._close(j, h, p, t_end)
    order = st.touch_order
    wrap: float | None = None
    spec = sc.support[first["support"]] if first is not None else None
    frames = sim.chain.frames(st.base, st.theta)
    if not outcome:
        if not order:
            outcome = "unsensed"
            reason = (
                f"the first contact is on module {first['module']}'s {first['element']} element"
                if first is not None
                else ""
            )
        else:
            # the front of the reflex: the furthest module that touched or was driven
            acted = [j for j in range(n) if st.heat_intervals[j]]
            f0, last = order[0], max(order + acted)
            axis = None
            if first is not None:
                si = first["support"]
                axis = sim.kinds[si].wrap_axis(sim.shapes[si])
            if axis is not None:  # a shape one can coil about (a cylinder)
                pts = [np.asarray(first["point"]) if first is not None else frames[2 * f0, :3, 3]]
                pts += [frames[2 * j + 1, :3, 3] for j in range(f0, last + 1)]
                wrap = _wrap_angle(np.asarray(pts), axis[0], axis[1])
            if last == n - 1:
                if wrap is None or wrap >= rb.grasp_wrap - 1e-9:
                    outcome = "grasped"
                else:
                    outcome = "support_too_large"
                    reason = (
                        f"the chain wraps {math.degrees(wrap):.1f} deg of the support, less than "
                        f"grasp_wrap = {math.degrees(rb.grasp_wrap):.1f} deg"
                    )
            else:
                k = last
                h = int(np.argmax(np.abs(st.theta[k])))
                if st.heat_intervals[k]:
                    h = abs(st.heat_intervals[k][-1][2]) - 1
                peak = st.peak_angle[k, h]
                if st.blocked[k, h] and sim.held_by_self[k, h]:
                    outcome = "wrap_not_closed"
                    reason = (
                        f"module {k}'s hinge is held by the chain itself (its straight rest "
                        f"meets the coiled part) at {math.degrees(abs(st.theta[k, h])):.4g} deg "
                        f"and module {k + 1} did not touch"
                    )
                elif st.blocked[k, h]:
                    outcome = "wrap_not_closed"
                    reason = (
                        f"module {k}'s hinge is held by the support at "
                        f"{math.degrees(abs(st.theta[k, h])):.4g} deg and module {k + 1} did not "
                        "touch"
                    )
                elif abs(st.theta[k, h]) >= sim.mods[k].limit_angle - 1e-9:
                    outcome = "saturated"
                    reason = (
                        f"module {k} reached its stop ({math.degrees(sim.mods[k].limit_angle):.4g}"
                        f" deg) and module {k + 1} did not touch"
                    )
                else:
                    short = _shortfall(sim, st, k, h) if st.engine_torques else None
                    if short is not None:
                        outcome, reason = short
                    else:
                        outcome = "wrap_not_closed"
                        reason = (
                            f"module {k} stopped at {math.degrees(abs(st.theta[k, h])):.4g} deg, "
                            f"below its stop, and module {k + 1} did not touch"
                        )
                        if st.engine_torques and peak > abs(st.theta[k, h]) + 1e-6:
                            reason += (
                                f" (it reached {math.degrees(peak):.4g} deg while heated, then "
                                "its cooled springs turned it back)"
                            )
    if outcome == "grasped":
        events.append({"time": float(np.nanmax(st.touch_time)), "kind": "grasp", "module": n - 1})
    # forces: per module and totals (the statics hinge)
    forces = _forces(sim, st, res)
    # per module
    modules: list[dict[str, Any]] = []
    for j, m in enumerate(sim.mods):
        heat = st.heat_intervals[j]
        springs = [s for hs in st.springs[j] for s in hs if s is not None]
        modules.append(
            {
                "module": j,
                "touched_at": None if math.isnan(st.touch_time[j]) else float(st.touch_time[j]),
                "heating": [{"start": a, "end": b, "side": side} for a, b, side in heat],
                "heating_time": float(sum(b - a for a, b, _ in heat)),
                "peak_temperature": max((s.peak_temperature for s in springs), default=None),
                "energy": float(sum(s.energy for s in springs)),
                "transformation_finished_at": min(
                    (s.finished_at + t_search for s in springs if math.isfinite(s.finished_at)),
                    default=None,
                ),
                "final_angle": [float(a) for a in st.theta[j]],
                "saturated": bool(np.any(st.saturated[j])),
                "blocked": bool(np.any(st.blocked[j])),
                "limit_angle": m.limit_angle,
                **forces["per_module"][j],
            }
        )
    energy = float(sum(mm["energy"] for mm in modules))
    t_grasp = float(np.nanmax(st.touch_time)) if outcome == "grasped" else None
    pitch = float(np.mean([m.length for m in sim.mods]))
    m0 = sim.mods[0]
    r_min = pitch / (2.0 * math.tan(0.5 * m0.limit_angle)) - m0.radius
    after = n - (first["module"] if first is not None else 0)
    notes = []
    summary_engine = _engine_summary(st.engine)
    if rb.supply_current is not None and st.supply_peak > rb.supply_current + 1e-12:
        notes.append(
            f"peak supply current {st.supply_peak:.4g} A exceeds the supply's "
            f"{rb.supply_current:.4g} A ([robot] supply_current): the run assumes every module got "
            "its current; a real supply would have sagged"
        )
    elif rb.supply_current is None and st.supply_peak > 1e-12 + max(
        [m.actuator.current for m in sim.mods] + [float(rb.controller_params.get("current", 0))]
    ):
        notes.append(
            f"peak supply current {st.supply_peak:.4g} A (several modules heated at once); give "
            "[robot] supply_current to check it against the supply"
        )
    fails = int(summary_engine.get("contact_solve_failures", 0))
    if fails:
        worst = float(np.nanmax(np.abs(res.torque_residual()))) if res.torques else float("nan")
        notes.append(
            f"{fails} control period(s)' contact solve did not converge, the first ending at "
            f"{summary_engine.get('first_contact_solve_failure'):.4g} s: their balance is not "
            f"closed (largest recorded torque residual {worst:.3g} N m), and the run from there "
            'is not a finding (docs/robot.md, "Forces")'
        )
    angle_from_stroke = m0.free_angle
    if angle_from_stroke < m0.limit_angle:
        notes.append(
            f"a fully recovered spring turns the hinge by {math.degrees(angle_from_stroke):.4g} deg"
            f", less than the stop ({math.degrees(m0.limit_angle):.4g} deg)"
        )
    summary: dict[str, Any] = {
        "format_version": ROBOT_FORMAT_VERSION,
        "kind": "robot",
        "scenario": sc.name,
        "outcome": outcome,
        "outcome_meaning": OUTCOMES[outcome],
        "reason": reason,
        "modules": n,
        "dof": m0.dof,
        "engine_info": summary_engine,
        "contacts": contact_summary(
            res.time, np.asarray(rec.contact_force), np.asarray(rec.contacts["contact_slipping"])
        ),
        "controller": {
            "name": sim.controller_name,
            "params": dict(rb.controller_params) if sim.controller_name == rb.controller else {},
        },
        "length": sim.chain.total_length,
        "mass": rb.mass,
        "duration": t_end,
        "search_end": t_search,
        "first_contact": first,
        "contact_order": order,
        "wrap_angle": wrap,
        "support": None
        if spec is None
        else {
            "index": first["support"] if first else None,
            "kind": spec.kind,
            "name": spec.name,
            "radius": getattr(spec, "radius", None),
        },
        "totals": {
            "energy": energy,
            "time_to_grasp": t_grasp,
            "time_to_grasp_from_contact": None if t_grasp is None else t_grasp - t_search,
            "peak_supply_current": st.supply_peak,
            "heating_time": float(sum(mm["heating_time"] for mm in modules)),
            **forces["totals"],
        },
        "engine": rb.engine,
        "hinge": rb.hinge,
        "world": {
            "gravity": list(sc.world.gravity),
            "table": None
            if sc.world.table is None
            else {
                "normal": list(sc.world.table.unit_normal),
                "friction": sc.world.table.friction,
            },
        },
        "payload": rb.payload,
        "estimates": {
            "min_support_radius": r_min,
            "max_support_radius": after * pitch / rb.grasp_wrap - m0.radius,
            "note": "polygon estimates: a hinge-to-hinge pitch tangent to the support at its "
            "middle needs 2 atan(pitch / (2 (R + width/2))) of hinge angle; a wrap of "
            "grasp_wrap needs about (modules after the first contact) * pitch of chain",
        },
        "supports": [k.to_dict(sp) for k, sp in zip(sim.kinds, sc.support, strict=True)],
        "per_module": modules,
        "notes": notes,
        "events": events,
        "scenario_data": sc.source,
        "units": {
            "time": "s",
            "duration": "s",
            "touched_at": "s",
            "start": "s",
            "end": "s",
            "heating_time": "s",
            "peak_temperature": "K",
            "energy": "J",
            "final_angle": "rad",
            "limit_angle": "rad",
            "wrap_angle": "rad",
            "length": "m",
            "mass": "kg",
            "arclength": "m",
            "point": "m",
            "radius": "m",
            "current": "A",
            "peak_supply_current": "A",
            "time_to_grasp": "s",
            "min_support_radius": "m",
            "max_support_radius": "m",
            "transformation_finished_at": "s",
            "until": "s",
            "gravity": "m/s^2",
            "payload": "kg",
            "peak_spring_stress": "Pa",
            "allowed_stress": "Pa",
            "peak_spring_force": "N",
            "torque_margin": "N*m",
            "peak_contact_force": "N",
            "largest_torque_demanded": "N*m",
            "holdable_payload": "kg",
        },
    }
    res.summary = summary
    return res
