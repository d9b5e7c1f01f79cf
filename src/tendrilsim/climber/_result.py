"""The climb's result: the stem and every tendril in time, the anchors, the losses; save and load.

``result.npz`` (SI; its ``units`` entry names the unit of every array)

=====================  ================  ========================================================
name                   shape             meaning
=====================  ================  ========================================================
``time``               (M,)              sample times, s (uniform, plus every cycle's events)
``top``                (M, 3)            the stem's top, m
``anchor_height``      (M,)              height of the highest anchor (the base before), m
``stem_points``        (M, K + 2, 3)     the stem's base, nodes 1..K and top, m (NaN: a node
                                         not yet born)
``stem_shape``         (M, Q, 3)         the stem's body: its rod's balance at Q evenly spaced
                                         stem lengths from the base to the top, m
``tendril_points``     (M, C, p, 3)      every tendril's centre line (section ends 0, s, 2s,
                                         ..., n with the stride s = ``summary["tendril_stride"]``,
                                         1 unless the history would exceed 200 MB), m (NaN: not
                                         yet born, or blocked; n: the most sections)
``node_arclength``     (K,)              stem length from the base to each node, m
``node_birth``         (K,)              when each node appeared at the top, s
``cycle_node``         (C,)              the node of each tendril cycle (from 1)
``cycle_start``        (C,)              its search starts, s
``cycle_end``          (C,)              it is done (pull end, or it gave up), s
``cycle_grasp``        (C,)              grasp time, s (NaN: none)
``cycle_stroke``       (C,)              how much its spring's chord shortened over the pull, m
``cycle_delta``        (C, 3)            the node's move over its pull, m
``cycle_anchor``       (C, 3)            its grasp point (first contact), m (NaN: none)
``cycle_force``        (C,)              its spring's tension at the end of the pull, N
``cycle_frame``        (C, 4, 4)         the node's frame when its search started (m)
``cycle_status``       (C,)              ``anchored`` or why it was lost
=====================  ================  ========================================================

``summary.json``: the outcome, the anchors, the lost tendrils, the heights and speeds, each
unit in ``units`` (see ``docs/climbing.md``).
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
from tendrilsim._repr import short_repr, time_span
from tendrilsim._typing import Figure
from tendrilsim.errors import InputError
from tendrilsim.result import write_result_folder
from tendrilsim.shapes import SHAPES

if TYPE_CHECKING:  # pragma: no cover
    from tendrilsim.climber._sim import ClimberSimulator

__all__ = ["CLIMBER_FORMAT_VERSION", "LOSSES", "OUTCOMES", "ClimberResult", "load_climber_result"]

CLIMBER_FORMAT_VERSION = 2

#: every outcome of a climb, with its meaning
OUTCOMES: dict[str, str] = {
    "reached": "a node anchored at or above target_height",
    "stalled": "the stem above the last anchor grew longer than it can hold up (its free-length "
    "limit) before a tendril anchored it",
    "unfinished": "the duration (or max_nodes) ran out while the climber still held itself up",
}

#: why a tendril is lost: the tendril simulator's outcomes, and the climber's own
LOSSES: dict[str, str] = {
    "blocked": "its node or its straight start pose is inside or touching a support",
    "late": "the climb ended (stall, target, duration) before it grasped",
}

UNITS = {
    "time": "s",
    "top": "m",
    "anchor_height": "m",
    "stem_points": "m",
    "stem_shape": "m",
    "tendril_points": "m",
    "node_arclength": "m",
    "node_birth": "s",
    "cycle_node": "1 (node index, from 1)",
    "cycle_start": "s",
    "cycle_end": "s",
    "cycle_grasp": "s",
    "cycle_stroke": "m",
    "cycle_delta": "m",
    "cycle_anchor": "m",
    "cycle_force": "N",
    "cycle_frame": "m (translation)",
    "cycle_status": "",
}

_ARRAYS = tuple(UNITS)
_NEW_IN_2 = ("stem_shape", "cycle_anchor", "cycle_force")


@dataclass
class ClimberResult:
    """What a climb produced (SI). See the module docstring for the arrays."""

    time: NDArray[np.float64]
    top: NDArray[np.float64]
    anchor_height: NDArray[np.float64]
    stem_points: NDArray[np.float64]
    stem_shape: NDArray[np.float64]
    tendril_points: NDArray[np.float64]
    node_arclength: NDArray[np.float64]
    node_birth: NDArray[np.float64]
    cycle_node: NDArray[np.int64]
    cycle_start: NDArray[np.float64]
    cycle_end: NDArray[np.float64]
    cycle_grasp: NDArray[np.float64]
    cycle_stroke: NDArray[np.float64]
    cycle_delta: NDArray[np.float64]
    cycle_anchor: NDArray[np.float64]
    cycle_force: NDArray[np.float64]
    cycle_frame: NDArray[np.float64]
    cycle_status: NDArray[np.str_]
    summary: dict[str, Any] = field(default_factory=dict)
    #: the tendril simulator's run of each cycle (in memory only; None when blocked or loaded)
    tendrils: list[Any] = field(default_factory=list, repr=False)

    @property
    def outcome(self) -> str:
        """The outcome's name (see :data:`OUTCOMES`)."""
        return str(self.summary["outcome"])

    @property
    def top_height(self) -> NDArray[np.float64]:
        """Height of the top at each sample, m."""
        return self.top[:, 2]

    def arrays(self) -> dict[str, Any]:
        """The arrays written to ``result.npz``."""
        out: dict[str, Any] = {
            "format_version": np.int64(CLIMBER_FORMAT_VERSION),
            "kind": "climber",
            "units": json.dumps(UNITS),
        }
        for k in _ARRAYS:
            out[k] = getattr(self, k)
        return out

    def save(self, directory: str | os.PathLike[str]) -> Path:
        """Write ``result.npz`` and ``summary.json`` into ``directory``, atomically."""
        return write_result_folder(directory, self.arrays(), self.summary)

    def plot(self, which: str = "pose", **kw: Any) -> Figure:
        """One of the climb's figures (matplotlib), drawn by :mod:`tendrilsim.viz.climber`.

        Parameters
        ----------
        which : str
            ``"pose"`` (the stem and its tendrils at sample ``k``, default the last:
            ``plot("pose", k=0)``) or ``"history"`` (the top's height, the anchors and the
            cycles over time); the same figures as ``tendrilsim render`` (``climb_pose``,
            ``climb_history``).
        **kw
            Passed to the figure function.

        Returns
        -------
        matplotlib.figure.Figure
        """
        return _plots.figure("climber", self, which, **kw)

    def __repr__(self) -> str:
        top = float(self.top[-1, 2]) if self.top.ndim == 2 and self.top.shape[0] else math.nan
        return short_repr(
            "ClimberResult", scenario=str(self.summary.get("scenario", "")),
            outcome=str(self.summary.get("outcome", "")), nodes=int(self.node_birth.shape[0]),
            cycles=int(self.cycle_node.shape[0]), samples=int(self.time.shape[0]),
            time=time_span(self.time), top=f"{top:.4g} m",
        )  # fmt: skip


def is_climber_result(directory: str | os.PathLike[str]) -> bool:
    """Whether ``directory`` holds a climber result (its ``summary.json`` says so)."""
    try:
        s = json.loads((Path(directory) / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(s, dict) and s.get("kind") == "climber"


def load_climber_result(directory: str | os.PathLike[str]) -> ClimberResult:
    """Load a folder written by :meth:`ClimberResult.save` (never unpickles)."""
    d = Path(directory)
    try:
        summary = json.loads((d / "summary.json").read_text(encoding="utf-8"))
        with np.load(d / "result.npz", allow_pickle=False) as data:
            if str(data["kind"]) != "climber":
                raise KeyError("kind")
            version = int(data["format_version"])
            arrays = {k: data[k] for k in _ARRAYS if k in data or k not in _NEW_IN_2}
            C0 = arrays["cycle_node"].shape[0]
            if "stem_shape" not in arrays:  # format 1: the stem's polyline was its body
                arrays["stem_shape"] = arrays["stem_points"]
            arrays.setdefault("cycle_anchor", np.full((C0, 3), np.nan))
            arrays.setdefault("cycle_force", np.full(C0, np.nan))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise InputError(f"{d}: not a tendrilsim climber result folder ({exc})") from None
    if version > CLIMBER_FORMAT_VERSION:
        raise InputError(
            f"{d}: climber result format {version} is newer than this tendrilsim reads"
        )
    M = arrays["time"].shape[0]
    C = arrays["cycle_node"].shape[0]
    shapes = {
        "top": (M, 3), "anchor_height": (M,), "cycle_delta": (C, 3), "cycle_frame": (C, 4, 4),
        "cycle_start": (C,), "cycle_status": (C,),
    }  # fmt: skip
    for k, shp in shapes.items():
        if arrays[k].shape != shp:
            raise InputError(f"{d}: result.npz: {k} has shape {arrays[k].shape}, expected {shp}")
    return ClimberResult(**arrays, summary=summary)


# -------------------------------------------------------------------------------------------------
def _times(sim: ClimberSimulator, t_end: float) -> NDArray[np.float64]:
    ts = [np.linspace(0.0, t_end, sim.c.samples)]
    for cy in sim.cycles:
        ts.append(np.array([cy.start, cy.grasp, cy.pull_start, cy.pull_end, cy.end]))
    t = np.concatenate(ts)
    t = t[np.isfinite(t) & (t >= 0.0) & (t <= t_end)]
    return np.unique(t)


#: the most the tendrils' history may take in memory and in ``result.npz`` (bytes); beyond it
#: every stride-th section end is kept (``summary["tendril_stride"]``)
HISTORY_BYTES = 200e6


def _kept(n: int, stride: int) -> NDArray[np.int64]:
    """Section ends ``0, stride, 2 stride, ..., n`` (the tip always kept)."""
    k = np.arange(0, n + 1, stride, dtype=np.int64)
    if k[-1] != n:
        k = np.append(k, n)
    return k


def _outside(points: NDArray[np.float64], solids: list[Any], radius: float) -> NDArray[np.float64]:
    """The drawn points, those within ``radius`` of a support moved out to that clearance.

    The tendril's run is outside every support in its node's frame; moving it with its node
    (the stem's balance) can carry a point of its free part into a support. A point closer than
    ``radius`` (the tendril's, m) to a support goes to the support's surface plus ``radius``
    along the signed distance's gradient (central differences; for the cylinder, sphere and plane
    the outward normal, so one step lands on the surface, a second corrects a corner).

    Parameters
    ----------
    points : (p, 3) array
        The centre line, m.
    solids : list of shapes
        The supports (with ``signed_distance``).
    radius : float
        The clearance, m.

    Returns
    -------
    (p, 3) array
    """
    out = np.array(points, dtype=float)
    h = 1e-7
    eye = h * np.eye(3)
    for solid in solids:
        for _ in range(2):
            d = np.asarray(solid.signed_distance(out), dtype=float)
            inside = np.isfinite(d) & (d < radius)
            if not inside.any():
                break
            q = out[inside]
            grad = np.stack(
                [
                    (solid.signed_distance(q + eye[j]) - solid.signed_distance(q - eye[j]))
                    / (2.0 * h)
                    for j in range(3)
                ],
                axis=1,
            )
            norm = np.linalg.norm(grad, axis=1)
            ok = norm > 0.0
            step = np.zeros_like(q)
            step[ok] = ((radius - d[inside][ok]) / norm[ok] ** 2)[:, None] * grad[ok]
            out[inside] = q + step
    return out


def build_result(
    sim: ClimberSimulator, outcome: str, reason: str, t_end: float, run_time: float
) -> ClimberResult:
    """Assemble the arrays and the summary of a climb."""
    c = sim.c
    t = _times(sim, t_end)
    M = t.shape[0]
    # every node born by the end
    K = 0
    while K < c.max_nodes and sim.birth(K + 1) <= t_end:
        K += 1
    K = max(K, len(sim.cycles))
    node_s = np.array([c.node_arclength(k) for k in range(1, K + 1)])
    node_b = np.array([sim.birth(k) for k in range(1, K + 1)])
    shapes = [sim.shape(float(ti)) for ti in t]
    top = np.array([sh.points[-1] for sh in shapes])
    stem = np.full((M, K + 2, 3), np.nan)
    stem[:, 0] = sim.base
    stem[:, K + 1] = top
    for j in range(K):
        for i, ti in enumerate(t):
            if node_b[j] <= ti:
                stem[i, j + 1] = shapes[i].at(float(node_s[j]))
    Q = c.stem.segments * (K + 1) + 1
    body = np.empty((M, Q, 3))
    for i, sh in enumerate(shapes):
        u = np.linspace(0.0, float(sh.arclength[-1]), Q)
        body[i] = np.array([np.interp(u, sh.arclength, sh.points[:, d]) for d in range(3)]).T
    anchor_h = np.full(M, float(sim.base[2]))
    for cy in sim.cycles:
        if cy.anchored:
            for i, ti in enumerate(t):
                if ti >= cy.grasp:
                    anchor_h[i] = max(anchor_h[i], float(sim.node_position(cy.node, ti)[2]))
    C = len(sim.cycles)
    n_max = max((cy.result.n_sections for cy in sim.cycles if cy.result is not None), default=0)
    # the views' history of every tendril: at most HISTORY_BYTES (every stride-th section end)
    stride = max(1, math.ceil(M * C * (n_max + 1) * 24 / HISTORY_BYTES))
    keep = _kept(n_max, stride)
    tpts = np.full((M, C, keep.shape[0], 3), np.nan)
    r_tendril = float(sim.sc.tendril.tendril.radius)
    for ci, cy in enumerate(sim.cycles):
        r = cy.result
        if r is None:
            continue
        n = r.n_sections
        dur = float(r.summary["duration"])
        k = _kept(n, stride)
        # drawn from its node: the tendril's run is in its node's frame at its start; the node
        # then goes where the stem's balance puts it. The whole tendril moves with it until the
        # grasp; after it, the free-coiling part bends from the node to the anchor (the shift
        # fades along it) and the coils stay on the support
        s_k = k * (r.summary["length"] / n)
        l0 = float(r.summary["first_contact"]["arclength"]) if cy.anchored else math.inf
        fade = np.clip(1.0 - s_k / l0, 0.0, 1.0) if l0 > 0 else np.zeros(k.shape[0])
        last = None
        for i, ti in enumerate(t):
            if ti < cy.born:
                continue
            T = cy.frame
            if ti < cy.start:  # born, waiting for the tendril below
                F = r.frames_at(0.0)
            elif ti - cy.start >= dur:
                if last is None:
                    last = r.frames_at(dur)
                F = last
            else:
                F = r.frames_at(ti - cy.start)
            p = F[k, :3, 3] @ T[:3, :3].T + T[:3, 3]
            shift = stem[i, cy.node] - p[0] if cy.node <= K else np.zeros(3)
            w = fade if cy.anchored and ti >= cy.grasp else np.ones(k.shape[0])
            tpts[i, ci, : k.shape[0]] = _outside(
                p + w[:, None] * shift[None, :], sim.solids, r_tendril
            )
    res = ClimberResult(
        time=t, top=top, anchor_height=anchor_h, stem_points=stem, stem_shape=body,
        tendril_points=tpts,
        node_arclength=node_s, node_birth=node_b,
        cycle_node=np.array([cy.node for cy in sim.cycles], dtype=np.int64),
        cycle_start=np.array([cy.start for cy in sim.cycles]),
        cycle_end=np.array([cy.end for cy in sim.cycles]),
        cycle_grasp=np.array([cy.grasp for cy in sim.cycles]),
        cycle_stroke=np.array([cy.stroke for cy in sim.cycles]),
        cycle_delta=np.array([cy.delta for cy in sim.cycles]).reshape(C, 3),
        cycle_anchor=np.array([cy.anchor for cy in sim.cycles]).reshape(C, 3),
        cycle_force=np.array([cy.force for cy in sim.cycles]).reshape(C),
        cycle_frame=np.array([cy.frame for cy in sim.cycles]).reshape(C, 4, 4),
        cycle_status=np.array([cy.status for cy in sim.cycles], dtype="U16").reshape(C),
        tendrils=[cy.result for cy in sim.cycles],
    )  # fmt: skip
    res.summary = _summary(sim, outcome, reason, t_end, run_time, res)
    res.summary["tendril_stride"] = stride
    return res


def _summary(
    sim: ClimberSimulator, outcome: str, reason: str, t_end: float, run_time: float,
    res: ClimberResult,
) -> dict[str, Any]:  # fmt: skip
    sc, c = sim.sc, sim.c
    anchors: list[dict[str, Any]] = []
    lost: list[dict[str, Any]] = []
    for cy in sim.cycles:
        r = cy.result
        s = r.summary if r is not None else {}
        if cy.anchored:
            s.get("free_coiling") or {}
            si = int(s["first_contact"]["support"])
            anchors.append(
                {
                    "node": cy.node,
                    "support": si,
                    "support_name": sc.support[si].name,
                    "time": cy.grasp,
                    "turns": s.get("coils"),
                    "first_contact_arclength": s["first_contact"]["arclength"],
                    "pull": cy.stroke,
                    "pull_full": cy.full_pull,
                    "pull_force": cy.force,
                    "pull_force_limit": (cy.force_limit if math.isfinite(cy.force_limit) else None),
                    "spring_stiffness": cy.stiffness,
                    "pull_limited_by": cy.pull_limited_by,
                    "anchor": cy.anchor.tolist(),
                    "pull_start": cy.pull_start,
                    "pull_end": cy.pull_end,
                    "point": sim.node_position(cy.node, t_end).tolist(),
                    "displacement": cy.delta.tolist(),
                }
            )
        else:
            lost.append(
                {
                    "node": cy.node,
                    "reason": cy.status,
                    "detail": cy.reason,
                    "time": cy.end,
                    "start": cy.start,
                }
            )
    z0 = float(sim.base[2])
    top_h = float(res.top[-1, 2])
    anchor_h = float(res.anchor_height[-1])
    growth = c.growth_rate * t_end
    first_top = z0 + c.initial_length
    last_anchor = max((a["time"] for a in anchors), default=math.nan)
    return {
        "format_version": CLIMBER_FORMAT_VERSION,
        "kind": "climber",
        "scenario": sc.name,
        "outcome": outcome,
        "outcome_meaning": OUTCOMES[outcome],
        "reason": reason,
        "duration": t_end,
        "base": list(c.base),
        "growth_rate": c.growth_rate,
        "node_spacing": c.node_spacing,
        "phyllotaxis": c.phyllotaxis,
        "target_height": c.target_height,
        "gravity": list(sc.gravity),
        "stem": {
            **c.stem.model_dump(),
            "bending_stiffness": c.stem.bending_stiffness,
            "weight_per_length": sim.q,
            "free_length_limit": sim.l_max if math.isfinite(sim.l_max) else None,
        },
        "top_height": top_h,
        "anchor_height": anchor_h,
        "height_gained": top_h - first_top,
        "growth": growth,
        "stem_length": sim.stem_length(t_end),
        "stem_balance": {
            "solves": sim.solves,
            "converged": all(sh.converged for sh in sim._shapes.values()),
            "stable": all(sh.stable for sh in sim._shapes.values()),
            "max_penetration": max((sh.penetration for sh in sim._shapes.values()), default=0.0),
            "contact_tolerance": sim.tolerance,
        },
        "mean_speed": (top_h - first_top) / t_end if t_end > 0 else None,
        "anchor_speed": (anchor_h - z0) / last_anchor if anchors and last_anchor > 0 else None,
        "tendrils": len(sim.cycles),
        "anchors": anchors,
        "lost": lost,
        "lost_by_reason": {
            k: sum(1 for x in lost if x["reason"] == k)
            for k in sorted({str(x["reason"]) for x in lost})
        },
        "supports": [SHAPES[sp.kind].to_dict(sp) for sp in sc.support],
        "tendril_radius": sc.tendril.tendril.radius,
        "run_time": run_time,
        "units": {
            "duration": "s",
            "time": "s",
            "start": "s",
            "pull_start": "s",
            "pull_end": "s",
            "base": "m",
            "tendril_radius": "m",
            "growth_rate": "m/s",
            "node_spacing": "m",
            "phyllotaxis": "rad",
            "target_height": "m",
            "gravity": "m/s^2",
            "radius": "m",
            "density": "kg/m^3",
            "young_modulus": "Pa",
            "max_free_length": "m",
            "bending_stiffness": "N m^2",
            "weight_per_length": "N/m",
            "free_length_limit": "m",
            "top_height": "m",
            "anchor_height": "m",
            "height_gained": "m",
            "growth": "m",
            "stem_length": "m",
            "max_penetration": "m",
            "contact_tolerance": "m",
            "spring_stiffness": "N/m",
            "anchor": "m",
            "mean_speed": "m/s",
            "anchor_speed": "m/s",
            "turns": "turns about the support axis",
            "first_contact_arclength": "m",
            "pull": "m",
            "pull_full": "m",
            "pull_force": "N",
            "pull_force_limit": "N",
            "point": "m",
            "displacement": "m",
            "center": "m",
            "length": "m",
            "run_time": "s",
        },
    }
