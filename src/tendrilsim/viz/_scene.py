"""Geometry of a result's scene for the views: pure NumPy, SI units, no plotting library.

Everything a view draws comes from here, so that the figures, the animation and the browser
viewer show the same thing: the tendril's centreline at any time (arcs sampled within each
section), the free-coiling (FC) part as a perverted helical spring once the pull has started,
the supports as meshes clipped to the scene, the circumnutation cone, and which points a solid
support hides from a viewer.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tendrilsim.result import Result
from tendrilsim.shapes import SHAPES, ShapeView
from tendrilsim.shapes.cylinder import axial_range as _axial_range
from tendrilsim.shapes.cylinder import perpendicular_basis as _basis

__all__ = [
    "PHASE_LABELS",
    "SupportGeometry",
    "TendrilShape",
    "chain_at",
    "cone_mesh",
    "cylinder_mesh",
    "draw_indices",
    "fc_spring",
    "frame_times",
    "occluded",
    "phase_at",
    "plane_mesh",
    "scene_bounds",
    "sphere_mesh",
    "support_caps",
    "support_surface",
    "supports_of",
    "tendril_centreline",
    "tendril_shape",
    "tube_mesh",
    "view_direction",
]

#: phase index -> label (``Result.phase``)
PHASE_LABELS = ("search", "coiling", "free coiling", "stopped")

F64 = NDArray[np.float64]


# -------------------------------------------------------------------------------------------------
#: a support or obstacle as the views read it (one type for every shape kind)
SupportGeometry = ShapeView


def supports_of(result: Result) -> list[SupportGeometry]:
    """The supports and obstacles of a result, from ``summary["supports"]``.

    A result written before ``supports`` was stored has none: a :class:`UserWarning` says so and
    the views draw the tendril alone.
    """
    raw = result.summary.get("supports")
    if raw is None:
        warnings.warn(
            "this result does not store its supports' geometry (written by an older tendrilsim);"
            " the views draw the tendril only",
            UserWarning,
            stacklevel=2,
        )
        return []
    return [SHAPES[str(s["kind"])].view(s) for s in raw]


# -------------------------------------------------------------------------------------------------
def phase_at(result: Result, t: float) -> int:
    """Phase index (0 search, 1 coiling, 2 free coiling, 3 stopped) at time ``t``.

    The phase of the last sample at or before ``t`` (the samples include every phase change).
    """
    i = int(np.searchsorted(result.time, t, side="right")) - 1
    return int(result.phase[min(max(i, 0), result.phase.shape[0] - 1)])


def frame_times(result: Result, n: int) -> F64:
    """``n`` times evenly spaced over the whole run, from 0 to its end."""
    return np.linspace(float(result.time[0]), float(result.time[-1]), max(int(n), 1))


def _arc_points(frames: F64, k: F64, phi: F64, length: F64, per_section: int) -> F64:
    """Points along each section's arc (``per_section`` per curved section), world frame."""
    from tendrilsim.kinematics import section_transforms

    n = k.shape[0]
    pts = [frames[0, :3, 3][None, :]]
    curved = np.abs(k * length) > 1e-9
    m = max(int(per_section), 1)
    if m == 1 or not np.any(curved):
        return frames[:, :3, 3].copy()
    frac = np.arange(1, m + 1) / m  # (m,)
    # sub-transforms of every section at fractions of its length: (n, m, 4, 4)
    T = section_transforms(
        np.repeat(k, m), (length[:, None] * frac[None, :]).ravel(), np.repeat(phi, m)
    ).reshape(n, m, 4, 4)
    sub = np.einsum("nij,nmj->nmi", frames[:-1, :3, :3], T[:, :, :3, 3]) + frames[:-1, None, :3, 3]
    for i in range(n):
        pts.append(sub[i] if curved[i] else frames[i + 1, :3, 3][None, :])
    return np.concatenate(pts, axis=0)


#: a chain of more sections than this is drawn through that many of its section ends, evenly
#: spaced (plus the ends that matter: the stem, the first contact, the tip): a screen shows a
#: few thousand points along a curve, and a million-section result stays fast to view
DRAW_SECTIONS = 2000


def draw_indices(n: int, keep: ArrayLike = ()) -> NDArray[np.int64] | None:
    """The section ends (frame indices in 0..n) drawn of an ``n``-section chain; None: all."""
    if n <= DRAW_SECTIONS:
        return None
    even = np.round(np.linspace(0, n, DRAW_SECTIONS + 1)).astype(np.int64)
    extra = np.asarray(keep, dtype=np.int64).reshape(-1)
    idx = np.unique(np.concatenate([even, extra[(extra >= 0) & (extra <= n)]]))
    return idx


def _subsample(values: ArrayLike, m: int = DRAW_SECTIONS) -> NDArray[np.int64]:
    v = np.asarray(values, dtype=np.int64).reshape(-1)
    if v.size <= m:
        return v
    return v[np.round(np.linspace(0, v.size - 1, m)).astype(np.int64)]


def chain_at(
    result: Result, t: float, keep: ArrayLike = ()
) -> tuple[NDArray[np.int64] | None, F64, tuple[F64, F64, F64, F64]]:
    """Frames of the chain at ``t`` to draw: ``(index, frames, state)``.

    ``index`` is None and ``frames`` (n + 1, 4, 4) for a chain of up to :data:`DRAW_SECTIONS`;
    otherwise ``frames[j]`` is frame ``index[j]`` (:func:`draw_indices`, with ``keep``).
    ``state`` is ``result.state_at(t)``.
    """
    from tendrilsim.kinematics import chain_frames

    state = result.state_at(t)
    base, k, phi, length = state
    idx = draw_indices(int(k.shape[0]), keep)
    if idx is None:
        return None, chain_frames(k, length, phi, base), state
    return idx, chain_frames(k, length, phi, base, at=idx), state


def tendril_centreline(result: Result, t: float, per_section: int = 4) -> F64:
    """Centreline of the whole chain at time ``t``, shape (m, 3), m: from the stem to the tip.

    Curved sections are sampled at ``per_section`` points along their arcs (exact points of the
    constant-curvature arcs), straight ones by their ends. A chain longer than
    :data:`DRAW_SECTIONS` is drawn through that many section ends (:func:`draw_indices`).
    """
    idx, frames, (_, k, phi, length) = chain_at(result, t)
    if idx is not None:
        out: F64 = frames[:, :3, 3].copy()
        return out
    return _arc_points(frames, k, phi, length, per_section)


@dataclass(frozen=True)
class TendrilShape:
    """What to draw of the tendril at one time (world frame, m).

    Attributes
    ----------
    time : float
        s.
    phase : int
        Phase index (see :data:`PHASE_LABELS`).
    fc : ndarray, shape (a, 3)
        The FC part, from the stem to the first contact: a straight line before the pull, the
        perverted spring's centreline during and after it (``spring`` is True then).
    gc : ndarray, shape (b, 3)
        The rest, from the first contact (the grasping-coiling part) to the tip. Before any
        contact, the FC part is the whole tendril and ``gc`` holds its tip only.
    spring : bool
        Whether ``fc`` is a spring.
    frames : ndarray, shape (n + 1, 4, 4) or (m, 4, 4)
        The chain's frames (``frames[0]`` the stem, ``frames[-1]`` the tip); for a long chain
        only those of ``index``.
    index : ndarray of int, shape (m,), or None
        Which frames ``frames`` holds (:func:`draw_indices`); None: all of them.
    """

    time: float
    phase: int
    fc: F64
    gc: F64
    spring: bool
    frames: F64
    index: NDArray[np.int64] | None = None

    def section_frames(self, ends: ArrayLike) -> F64:
        """Frames (k, 4, 4) of the section ends ``ends`` (frame indices) this shape holds."""
        e = np.asarray(ends, dtype=np.int64).reshape(-1)
        if self.index is None:
            out: F64 = self.frames[e]
            return out
        j = np.searchsorted(self.index, e)
        j = np.clip(j, 0, max(self.index.size - 1, 0))
        ok = self.index[j] == e
        held: F64 = self.frames[j[ok]]
        return held

    def section_ends(self, ends: ArrayLike) -> F64:
        """Positions (k, 3) of the section ends ``ends`` (frame indices) this shape holds."""
        out: F64 = self.section_frames(ends)[:, :3, 3]
        return out

    @property
    def stem(self) -> F64:
        """Stem position, shape (3,)."""
        return self.frames[0, :3, 3]

    @property
    def tip(self) -> F64:
        """Tip position, shape (3,)."""
        return self.frames[-1, :3, 3]


def _fc_split(result: Result) -> int:
    """Index of the frame that ends the FC part (the first contact's section end)."""
    if result.fc_sections > 0:
        return result.fc_sections
    fc = result.summary.get("first_contact")
    if fc:
        return int(fc["section"]) + 1
    return result.n_sections


def tendril_shape(
    result: Result,
    t: float,
    supports: list[SupportGeometry] | None = None,
    *,
    per_section: int = 4,
    spring_points: int = 301,
) -> TendrilShape:
    """The tendril at time ``t``, split into its FC and GC parts.

    Parameters
    ----------
    result : Result
    t : float
        Time, s.
    supports : list of SupportGeometry, optional
        Used to coil the spring on the side away from the grasped support.
    per_section : int
        Points per curved section (see :func:`tendril_centreline`).
    spring_points : int
        Points of the spring's centreline.
    """
    m = _fc_split(result)
    n = result.n_sections
    keep: list[Any] = [0, m, n]
    if n > DRAW_SECTIONS:  # the contact sections' ends, for the contact markers
        cs = _subsample(result.summary.get("contact_sections") or [])
        keep += [cs, cs + 1]
    idx, frames, (_, k, phi, length) = chain_at(
        result, t, np.concatenate([np.atleast_1d(np.asarray(v)) for v in keep])
    )
    pulling = result.fc_sections > 0 and t > result.fc_start
    spring = None
    j = m if idx is None else int(np.searchsorted(idx, m))
    if pulling:
        spring = fc_spring(
            result, t, supports, n_points=spring_points,
            ends=(frames[0, :3, 3], frames[j, :3, 3]),
        )  # fmt: skip
    if spring is not None:
        fc = spring
    else:
        fc = frames[: j + 1, :3, 3].copy()
    if idx is None:
        gc = _arc_points(frames[m:], k[m:], phi[m:], length[m:], per_section)
    else:
        gc = frames[j:, :3, 3].copy()
    return TendrilShape(float(t), phase_at(result, t), fc, gc, spring is not None, frames, idx)


def fc_spring(
    result: Result,
    t: float,
    supports: list[SupportGeometry] | None = None,
    *,
    n_points: int = 301,
    frames: F64 | None = None,
    ends: tuple[F64, F64] | None = None,
) -> F64 | None:
    """Centreline of the FC part as a perverted helical spring at time ``t``, shape (n_points, 3).

    The wire keeps its length (the FC sections' length before the pull); its two ends are the
    stem and the first contact's section end, its mean coil diameter ``D`` and wire diameter
    ``d_t`` are ``summary["free_coiling"]``'s ``coil_diameter`` and ``wire_diameter``. Two
    helices of opposite handedness joined by a perversion, zero net twist
    (:func:`tendrilsim.mechanics.perversion_centreline`). The helix axis is offset by ``D / 2``
    from the stem-contact line, away from the grasped support. The shape is the behaviour's
    (:func:`tendrilsim.behaviour.free_coiling.spring_centreline`); this reads it off the result.

    Returns None if there is no free coiling at ``t`` (before the pull, or none in the run) or
    the ends are as far apart as the wire is long (a straight wire).
    """
    from tendrilsim.behaviour.free_coiling import spring_centreline

    info = result.summary.get("free_coiling") or {}
    m = result.fc_sections
    if m <= 0 or not (t > result.fc_start) or "coil_diameter" not in info:
        return None
    if ends is not None:
        p0, p1 = ends
    elif frames is None:
        idx, fr, _ = chain_at(result, t, [0, m])
        j = m if idx is None else int(np.searchsorted(idx, m))
        p0, p1 = fr[0, :3, 3], fr[j, :3, 3]
    else:
        p0, p1 = frames[0, :3, 3], frames[m, :3, 3]
    wire = float(np.sum(result.section_length[:m]))
    d = info.get("wire_diameter")
    return spring_centreline(
        p0, p1, wire, float(info["coil_diameter"]),
        None if d is None else float(d), supports or [], n_points=n_points,
    )  # fmt: skip


# -------------------------------------------------------------------------------------------------
def scene_bounds(
    result: Result,
    supports: list[SupportGeometry],
    margin: float = 0.08,
    points: ArrayLike | None = None,
    *,
    cone: bool = False,
) -> tuple[F64, F64]:
    """Axis-aligned box (lo, hi), m, that holds the run's tendril and the supports near it.

    By default the tendril at the start, at the search's end and at the end of the run, and the
    stem and tip trajectories; or the given ``points`` (m, shape (m, 3)); with ``cone``, also
    the circumnutation cone (:func:`cone_mesh`). Then each cylinder's
    cross-section over that extent and each sphere near it; ``margin`` is a fraction of the
    largest side added on every side.
    """
    if points is None:
        pts = [result.stem_position, result.tip_position]
        for t in (0.0, result.search_end, float(result.time[-1])):
            pts.append(tendril_centreline(result, t, 1))
        P = np.concatenate(pts, axis=0)
    else:
        P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    mesh = cone_mesh(result) if cone else None
    if mesh is not None:
        P = np.concatenate([P, np.stack([c.ravel() for c in mesh], axis=1)])
    lo, hi = P.min(axis=0), P.max(axis=0)
    span = float(np.max(hi - lo))
    extra = []
    for s in supports:
        if s.kind == "cylinder":
            a0, a1 = _axial_range(s, lo, hi, pad=0.0)
            if a1 > a0 and _near(s, P, 0.5 * span):
                extra.append(_circle(s, a0, a1, 24).reshape(-1, 3))
        elif s.kind == "sphere" and _near(s, P, 0.5 * span):
            extra.append(np.array([s.center - s.radius, s.center + s.radius]))
    if extra:
        E = np.concatenate(extra, axis=0)
        lo, hi = np.minimum(lo, E.min(axis=0)), np.maximum(hi, E.max(axis=0))
    pad = margin * float(np.max(hi - lo))
    return lo - pad, hi + pad


def _near(s: SupportGeometry, P: F64, reach: float) -> bool:
    """Whether a cylinder or sphere comes within ``reach`` of any of the points."""
    w = P - s.center
    if s.kind == "cylinder":
        w = w - (w @ s.axis)[:, None] * s.axis
    return bool(np.min(np.linalg.norm(w, axis=1)) - s.radius <= reach)


def _circle(s: SupportGeometry, a0: float, a1: float, n: int) -> F64:
    e1, e2 = _basis(s.axis)
    th = np.linspace(0.0, 2.0 * np.pi, n)
    ring = s.radius * (np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2)
    return np.stack([s.center + a * s.axis + ring for a in (a0, a1)])


def support_surface(
    s: SupportGeometry, lo: ArrayLike, hi: ArrayLike, n: int = 48
) -> tuple[F64, F64, F64] | None:
    """The surface grid ``(X, Y, Z)`` of any shape within the box (its kind's
    :meth:`~tendrilsim.shapes.ShapeKind.surface`), ``n`` points around; None if none."""
    return SHAPES[s.kind].surface(s, lo, hi, n)


def support_caps(s: SupportGeometry, lo: ArrayLike, hi: ArrayLike, n: int = 48) -> list[F64]:
    """The flat polygons drawn with a shape's surface (a finite cylinder's end caps)."""
    return SHAPES[s.kind].caps(s, lo, hi, n)


def cylinder_mesh(
    s: SupportGeometry, lo: ArrayLike, hi: ArrayLike, n_theta: int = 48, n_axial: int = 2
) -> tuple[F64, F64, F64]:
    """Grid ``(X, Y, Z)``, each (n_axial, n_theta), of a cylinder's side within a box."""
    from tendrilsim.shapes.cylinder import CylinderKind

    return CylinderKind().surface(s, lo, hi, n_theta, n_axial)


def cylinder_caps(s: SupportGeometry, lo: ArrayLike, hi: ArrayLike, n_theta: int = 48) -> list[F64]:
    """The flat end caps of a finite cylinder that fall inside the drawn range (polygons)."""
    return support_caps(s, lo, hi, n_theta)


def sphere_mesh(s: SupportGeometry, n: int = 32) -> tuple[F64, F64, F64]:
    """Grid ``(X, Y, Z)``, each (n, n), of a sphere."""
    out = SHAPES["sphere"].surface(s, s.center, s.center, n)
    assert out is not None
    return out


def plane_mesh(s: SupportGeometry, lo: ArrayLike, hi: ArrayLike) -> tuple[F64, F64, F64]:
    """A square patch ``(X, Y, Z)``, each (2, 2), of a plane, sized to the box."""
    out = SHAPES["plane"].surface(s, lo, hi, 2)
    assert out is not None
    return out


def cone_mesh(
    result: Result, n_theta: int = 64, t_end: float | None = None
) -> tuple[F64, F64, F64] | None:
    """The surface swept by the straight tendril during the search, ``(X, Y, Z)``.

    3D circumnutation: the cone of half-angle ``cone_angle + growth * t / T`` about the stem
    frame's z axis (the angle reached at ``t_end``, by default the search's end), slant height
    the tendril length. 2D: the fan in the x-z plane. Other laws: the directions they sweep
    (:meth:`~tendrilsim.trajectory.SearchLaw.swept_directions`). None if the search did not move.
    """
    law = result.search
    t1 = result.search_end if t_end is None else t_end
    L = float(result.summary.get("length", np.sum(result.section_length)))
    apex = np.asarray(result.stem_position[0])
    d = law.swept_directions(t1, n_theta)
    if np.allclose(d, d[0], atol=1e-12):
        return None  # the search did not move
    r = np.linspace(0.0, L, 2)
    P = apex + r[:, None, None] * d[None, :, :]
    return P[..., 0], P[..., 1], P[..., 2]


def tube_mesh(points: ArrayLike, radius: float, n_around: int = 12) -> tuple[F64, F64, F64]:
    """A tube of ``radius`` about a polyline, ``(X, Y, Z)`` each (m, n_around).

    Rotation-minimising frames (parallel transport) so that the tube does not twist.
    """
    P = np.asarray(points, dtype=np.float64)
    m = P.shape[0]
    T = np.gradient(P, axis=0)
    T /= np.maximum(np.linalg.norm(T, axis=1, keepdims=True), 1e-300)
    N = np.empty_like(P)
    ref = np.array([0.0, 0.0, 1.0]) if abs(T[0, 2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    n0 = ref - (ref @ T[0]) * T[0]
    N[0] = n0 / np.linalg.norm(n0)
    for i in range(1, m):
        v = N[i - 1] - (N[i - 1] @ T[i]) * T[i]
        nv = np.linalg.norm(v)
        N[i] = v / nv if nv > 1e-12 else N[i - 1]
    B = np.cross(T, N)
    th = np.linspace(0.0, 2.0 * np.pi, n_around)
    ring = np.cos(th)[None, :, None] * N[:, None, :] + np.sin(th)[None, :, None] * B[:, None, :]
    X = P[:, None, :] + radius * ring
    return X[..., 0], X[..., 1], X[..., 2]


# -------------------------------------------------------------------------------------------------
def view_direction(elev: float, azim: float) -> F64:
    """Unit vector from the scene toward a viewer at ``elev``, ``azim`` (degrees, matplotlib's)."""
    e, a = math.radians(elev), math.radians(azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def occluded(
    points: ArrayLike,
    view: ArrayLike,
    supports: list[SupportGeometry],
    lo: ArrayLike | None = None,
    hi: ArrayLike | None = None,
) -> NDArray[np.bool_]:
    """Which points a solid support hides from a viewer looking along ``-view`` (orthographic).

    A point is hidden if the ray from it toward the viewer passes through a cylinder (within its
    drawn length: the box ``lo``, ``hi``) or a sphere; points on a surface facing the viewer are
    visible, those on its far side hidden.

    Parameters
    ----------
    points : array-like, shape (m, 3)
    view : array-like, shape (3,)
        Unit vector toward the viewer (:func:`view_direction`).
    supports : list of SupportGeometry
    lo, hi : array-like, shape (3,), optional
        The drawn box (cylinders are drawn over its extent only).

    Returns
    -------
    ndarray of bool, shape (m,)
    """
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    v = np.asarray(view, dtype=np.float64)
    hidden = np.zeros(P.shape[0], dtype=bool)
    for s in supports:
        if s.kind not in ("cylinder", "sphere"):
            continue  # planes hide nothing drawn in front of them; other kinds are not solved here
        eps = 1e-6 * s.radius
        w = P - s.center
        if s.kind == "cylinder":
            wa, va = w @ s.axis, float(v @ s.axis)
            wp = w - wa[:, None] * s.axis
            vp = v - va * s.axis
        else:
            wa, va = np.zeros(P.shape[0]), 0.0
            wp, vp = w, v
        A = float(vp @ vp)
        if A < 1e-15:
            continue
        B = 2.0 * (wp @ vp)
        C = np.einsum("ij,ij->i", wp, wp) - s.radius**2
        disc = B * B - 4.0 * A * C
        ok = disc > 0
        sq = np.sqrt(np.where(ok, disc, 0.0))
        s1 = (-B - sq) / (2.0 * A)
        s2 = (-B + sq) / (2.0 * A)
        start = np.maximum(s1, 0.0)
        inside_len = (s2 - start) * math.sqrt(A)
        hit = ok & (s2 > eps) & (inside_len > 1e-3 * s.radius)
        if s.kind == "cylinder":
            mid = 0.5 * (start + s2)
            am = wa + mid * va
            a0, a1 = (-0.5 * s.length, 0.5 * s.length)
            if lo is not None and hi is not None:
                b0, b1 = _axial_range(s, np.asarray(lo, float), np.asarray(hi, float), pad=0.0)
                a0, a1 = max(a0, b0), min(a1, b1)
            hit &= (am >= a0) & (am <= a1)
        hidden |= hit
    return hidden


def runs(values: ArrayLike) -> list[tuple[int, int, Any]]:
    """Maximal runs ``(start, stop, value)`` of equal values; consecutive runs share a point.

    A polyline split at the runs' ends draws without gaps: run ``(a, b, v)`` covers points
    ``a .. b - 1`` and the next run starts at ``b - 1``.
    """
    m = np.asarray(values)
    if m.size == 0:
        return []
    out: list[tuple[int, int, Any]] = []
    start = 0
    for i in range(1, m.size + 1):
        if i == m.size or m[i] != m[start]:
            out.append((max(start - 1, 0) if out else start, i, m[start].item()))
            start = i
    return out


def summary_rows(summary: dict[str, Any]) -> list[tuple[str, str]]:
    """The summary's numbers as (label, value with unit) rows, millimetres and seconds."""
    mm = 1e3
    rows: list[tuple[str, str]] = [
        ("scenario", str(summary.get("scenario", ""))),
        ("outcome", str(summary.get("outcome", ""))),
        ("tendril", f"L = {summary['length'] * mm:.4g} mm, {summary['sections']} sections"),
    ]
    sup = summary.get("support")
    if sup and "diameter" in sup:
        rows.append(("support", f"{sup['kind']}, D = {sup['diameter'] * mm:.4g} mm"))
    fc = summary.get("first_contact")
    if fc:
        rows.append(
            (
                "first contact",
                f"section {fc['section']}, s = {fc['arclength'] * mm:.2f} mm, "
                f"t = {fc['time']:.2f} s",
            )
        )
    cs = summary.get("contact_sections") or []
    if cs:
        rows.append(("contact sections", f"{cs[0]}-{cs[-1]} ({len(cs)})"))
    if summary.get("coils") is not None:
        rows.append(("coils", f"{summary['coils']:.2f} turns"))
    if summary.get("wrapped_length") is not None:
        rows.append(("wrapped length", f"{summary['wrapped_length'] * mm:.2f} mm"))
    f = summary.get("free_coiling")
    if f:
        done = "" if f.get("done") else " (not performed)"
        rows.append(("FC l0 → l1", f"{f['l0'] * mm:.2f} → {f['l1'] * mm:.2f} mm{done}"))
        rows.append(("FC coils n_c", f"{f['n_c']:.2f}"))
        rows.append(("stem pull", f"{f['pull_distance'] * mm:.2f} mm{done}"))
        if "coil_diameter" in f:
            rows.append(
                (
                    "spring D / d_t",
                    f"{f['coil_diameter'] * mm:.3g} / {f['wire_diameter'] * mm:.3g} mm",
                )
            )
    rows.append(("duration", f"{summary.get('duration', 0.0):.2f} s"))
    return rows
