"""Figures and the animation of a modular-robot run (:class:`tendrilsim.robot.RobotResult`).

- :func:`figure_robot_history`: every module's hinge angle and spring temperature against time,
  with the heating intervals.
- :func:`figure_robot_pose`: the chain at one instant, each module coloured by its temperature.
- :func:`animate_robot`: the run as GIF or MP4, modules coloured by temperature.
- :func:`write_robot_viewer`: one self-contained HTML page (plotly, offline): the chain in 3D
  with a time slider, each module coloured by its temperature.
- :func:`render_robot`: all of them into a folder (``tendrilsim run ROBOT.toml --render``).

The tendril's figures, animation and viewer (:mod:`tendrilsim.viz`) read a tendril
:class:`~tendrilsim.result.Result`, whose sections are arcs without temperature; a robot's
modules are hinged rigid links with springs, so they have these views of their own.
matplotlib is imported when a view is drawn.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim._typing import Figure
from tendrilsim.robot import RobotResult
from tendrilsim.viz import _style as C

__all__ = [
    "animate_robot",
    "figure_robot_history",
    "figure_robot_pose",
    "render_robot",
    "robot_events",
    "robot_viewer_html",
    "robot_viewer_page",
    "write_robot_viewer",
]

_C0 = 273.15


#: a run whose springs never warm by more than this (K) is drawn in one colour, without a scale
COLD_SPAN = 1.0

#: the modules' colour when every spring is cold
_COLD = "#5b7fa8"


def _heat_cmap() -> Any:
    """:data:`tendrilsim.viz._style.HEAT` as a matplotlib colour map (the viewer's scale)."""
    from matplotlib.colors import LinearSegmentedColormap

    return LinearSegmentedColormap.from_list("tendrilsim-heat", list(C.HEAT))


def _temperature_norm(r: RobotResult) -> tuple[Any, Any]:
    from matplotlib.colors import Normalize

    T = r.module_temperature() - _C0
    lo = float(np.min(T))
    hi = max(float(np.max(T)), lo + 30.0)
    return Normalize(lo, hi), _heat_cmap()


def _cold(r: RobotResult, k: int | None = None) -> bool:
    """Whether every spring is cold at sample ``k`` (or over the whole run): all martensite (no
    austenite, so no spring pulls), or within :data:`COLD_SPAN` of the run's coldest."""
    T = r.module_temperature()
    seen = T if k is None else T[k]
    M = r.martensite if k is None else r.martensite[k]
    return bool(np.all(M >= 1.0 - 1e-3)) or float(np.max(seen) - np.min(T)) < COLD_SPAN


def figure_robot_history(r: RobotResult) -> Figure:
    """Hinge angles (deg), hottest-spring temperatures (degC) and, when the engine computed them
    (``mujoco``), the contact normal and friction forces (N) of every module against time;
    slipping contacts are marked. A colour bar is the key of the modules (by number, 0 at the
    base); the dotted lines are the hinge stops; shading marks the heating. The kinematic
    engine's angles are drawn as steps (a balance per sample), MuJoCo's as lines."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    forces = r.contact_force is not None and r.contact_friction is not None
    fig = Figure(figsize=(9.5, 8.5 if forces else 6.5), layout="constrained")
    axes = fig.subplots(3 if forces else 2, 1, sharex=True)
    ax1, ax2 = axes[0], axes[1]
    t = r.time
    moving = [
        j for j in range(r.n_modules) if np.any(r.angle[:, j] != 0) or np.any(r.current[:, j] > 0)
    ]
    if not moving:
        moving = list(range(min(r.n_modules, 5)))
    cmap = colormaps["viridis"]
    mod_norm = Normalize(0, max(r.n_modules - 1, 1))

    def color(j: int) -> Any:
        return cmap(mod_norm(j))

    Tm = r.module_temperature() - _C0
    # a quasi-static engine records a balance at each sample and nothing between: its angles
    # are steps (a sag under a load is a jump at the sample, not a ramp from the one before)
    steps = str(r.summary.get("engine", "kinematic")) == "kinematic"
    for j in moving:
        col = color(j)
        for h in range(r.angle.shape[2]):
            ls = "-" if h == 0 else "--"
            ax1.plot(t, np.degrees(r.angle[:, j, h]), ls, color=col, lw=1.1,
                     drawstyle="steps-post" if steps else "default")  # fmt: skip
        ax2.plot(t, Tm[:, j], color=col, lw=1.1)
    on = np.any(r.current > 0, axis=tuple(range(1, r.current.ndim)))
    heated = bool(np.any(on))
    if heated:  # while any spring is heated (one band, not one per module)
        ax2.fill_between(t, 0, 1, where=on, transform=ax2.get_xaxis_transform(), color="0.5",
                         alpha=0.15, step="post", lw=0)  # fmt: skip
    if forces:
        ax3 = axes[2]
        assert r.contact_force is not None and r.contact_friction is not None
        touched = [j for j in range(r.n_modules) if np.any(r.contact_force[:, j] > 0)]
        for j in touched:
            col = color(j)
            ax3.plot(t, r.contact_force[:, j], color=col, lw=1.2)
            ax3.plot(t, r.contact_friction[:, j], "--", color=col, lw=0.9)
            if r.contact_slipping is not None and np.any(r.contact_slipping[:, j]):
                sl = r.contact_slipping[:, j]
                ax3.plot(t[sl], r.contact_friction[sl, j], "x", color=col, ms=4)
        ax3.set_ylabel("contact force (N)")
        ax3.set_xlabel("time (s)")
        ax3.legend(
            handles=[
                Line2D([], [], color="0.3", lw=1.2, label="normal"),
                Line2D([], [], color="0.3", lw=0.9, ls="--", label="friction"),
                Line2D([], [], color="0.3", ls="", marker="x", ms=4, label="slipping"),
            ],
            fontsize=7, loc="upper right", ncols=3,
        )  # fmt: skip
    keys = []
    per_module = r.summary.get("per_module", [])
    if per_module:
        lim = math.degrees(per_module[0]["limit_angle"])
        for y in (lim, -lim):
            ax1.axhline(y, color="0.45", lw=0.8, ls=":")
        keys.append(
            Line2D([], [], color="0.45", lw=0.8, ls=":", label=f"hinge stop ±{lim:.3g} deg")
        )
    if r.angle.shape[2] > 1:
        keys.append(Line2D([], [], color="0.3", ls="--", label="second hinge (2 DOF)"))
    if keys:
        ax1.legend(handles=keys, fontsize=7, loc="upper right")
    if heated:
        ax2.legend(
            handles=[Patch(color="0.5", alpha=0.25, label="a spring is heated (shaded)")],
            fontsize=7, loc="upper right",
        )  # fmt: skip
    ax1.set_ylabel("hinge angle (deg)")
    ax2.set_ylabel("hottest spring (degC)")
    for ax in axes:
        ax.grid(alpha=0.3)
    if not forces:
        ax2.set_xlabel("time (s)")
    fig.colorbar(
        ScalarMappable(mod_norm, cmap), ax=list(axes), label="module (0: at the base)",
        shrink=0.6, ticks=_module_ticks(r.n_modules),
    )  # fmt: skip
    s = r.summary
    fig.suptitle(f"{s.get('scenario', 'robot')}: {s.get('outcome', '')}")
    return fig


def _module_ticks(n: int) -> list[int]:
    step = max(1, math.ceil((n - 1) / 8))
    return list(range(0, n, step))


#: projection planes: (horizontal axis, vertical axis, axis along the view, name)
_SIDE = (0, 2, 1, "side (x-z)")
_TOP = (0, 1, 2, "top (x-y)")
_AXES = "xyz"


def _planes(r: RobotResult) -> list[tuple[int, int, int, str]]:
    """Side view for a chain that stays in the x-z plane; top and side views otherwise."""
    P = np.concatenate([r.points_at(k) for k in (0, r.time.shape[0] - 1)])
    return [_SIDE] if np.ptp(P[:, 1]) < 1e-6 else [_TOP, _SIDE]


def _support_outline(sp: dict[str, Any], plane: tuple[int, int, int, str]) -> Any:
    """A support's silhouette in a view (mm): ``("circle", centre, radius)`` or
    ``("band", centre, direction, half_length, radius)`` (a cylinder seen from the side: its
    axis projected, infinite if the cylinder is); None for what the view cannot show."""
    i, j, k, _ = plane
    c = np.asarray(sp.get("center", (0.0, 0.0, 0.0)), dtype=float) * C.MM
    R = float(sp.get("radius", 0.0)) * C.MM
    if sp.get("kind") == "sphere":
        return ("circle", c[[i, j]], R)
    if sp.get("kind") != "cylinder":
        return None
    a = np.asarray(sp["axis"], dtype=float)
    a = a / np.linalg.norm(a)
    d = a[[i, j]]
    if abs(a[k]) > 0.99:  # seen along its axis: its cross-section
        return ("circle", c[[i, j]], R)
    L = sp.get("length")
    h = 1e6 if L is None or not math.isfinite(L) else 0.5 * float(L) * C.MM
    return ("band", c[[i, j]], d, h, R)


def _band_polygon(c: Any, d: Any, h: float, R: float) -> Any:
    """The four corners of a band (mm)."""
    u = d / max(float(np.linalg.norm(d)), 1e-12)
    n = np.array([-u[1], u[0]])
    return np.array([c - d * h + n * R, c + d * h + n * R, c + d * h - n * R, c - d * h - n * R])


def _support_patches(
    ax: Any, supports: list[dict[str, Any]], plane: tuple[int, int, int, str]
) -> None:
    """Every support as its silhouette: cylinders seen along their axis and spheres as circles,
    cylinders seen from the side as bands (a post standing beside the chain)."""
    from matplotlib.patches import Circle, Polygon

    for sp in supports:
        col = C.SUPPORT if sp.get("role", "support") == "support" else C.OBSTACLE
        o = _support_outline(sp, plane)
        if o is None:
            continue
        if o[0] == "circle":
            ax.add_patch(Circle(tuple(o[1]), o[2], color=col, alpha=0.5, lw=0))
        else:
            ax.add_patch(Polygon(_band_polygon(*o[1:]), closed=True, color=col, alpha=0.5, lw=0))


def _limits(
    r: RobotResult, plane: tuple[int, int, int, str], samples: Any
) -> tuple[float, float, float, float]:
    """The view's limits (mm): the chain at ``samples`` with its width, and the supports near it
    (a post beside the chain is shown across its width, not along its whole length)."""
    i, j, _, _ = plane
    P = np.concatenate([r.points_at(int(q)) for q in samples]) * C.MM
    w = 0.5 * float(np.max(r.module_width)) * C.MM
    u0, u1 = float(P[:, i].min()) - w, float(P[:, i].max()) + w
    v0, v1 = float(P[:, j].min()) - w, float(P[:, j].max()) + w
    us, vs = [u0, u1], [v0, v1]
    reach = max(u1 - u0, v1 - v0, 1.0)
    for sp in r.summary.get("supports", []):
        o = _support_outline(sp, plane)
        if o is None:
            continue
        if o[0] == "circle":
            c, R = o[1], o[2]
            us += [c[0] - R, c[0] + R]
            vs += [c[1] - R, c[1] + R]
            continue
        c, d, h, R = o[1:]
        # the band's centre line where it passes by the chain (within a chain's size of it)
        s = np.linspace(-h, h, 4001) if h < 1e5 else np.linspace(-4 * reach, 4 * reach, 4001)
        s = s + float(np.dot(np.array([0.5 * (u0 + u1), 0.5 * (v0 + v1)]) - c, d)) / max(
            float(np.dot(d, d)), 1e-12
        )
        s = np.clip(s, -h, h)
        Q = c + s[:, None] * d
        near = (Q[:, 0] > u0 - reach) & (Q[:, 0] < u1 + reach)
        near &= (Q[:, 1] > v0 - reach) & (Q[:, 1] < v1 + reach)
        if not near.any():
            continue
        B = np.concatenate([_band_polygon(q, d, 0.0, R) for q in Q[near][::50]])
        # a band reaches across the view: only its width widens the limits
        u = d / max(float(np.linalg.norm(d)), 1e-12)
        if abs(u[1]) > 0.9:  # upright in the view
            us += [float(B[:, 0].min()), float(B[:, 0].max())]
        elif abs(u[0]) > 0.9:  # lying along the view's horizontal
            vs += [float(B[:, 1].min()), float(B[:, 1].max())]
        else:
            us += [float(np.clip(B[:, 0].min(), u0 - reach, None)),
                   float(np.clip(B[:, 0].max(), None, u1 + reach))]  # fmt: skip
            vs += [float(np.clip(B[:, 1].min(), v0 - reach, None)),
                   float(np.clip(B[:, 1].max(), None, v1 + reach))]  # fmt: skip
    pad = 0.05 * max(max(us) - min(us), max(vs) - min(vs), 1.0)
    return min(us) - pad, max(us) + pad, min(vs) - pad, max(vs) + pad


def _axes(
    fig: Any, r: RobotResult, planes: list[tuple[int, int, int, str]], samples: Any
) -> list[Any]:
    """One axes per view, their widths in proportion to what each shows (equal scales)."""
    lims = [_limits(r, p, samples) for p in planes]
    ratios = [float(np.clip((u1 - u0) / (v1 - v0), 0.25, 4.0)) for u0, u1, v0, v1 in lims]
    axes = np.atleast_1d(fig.subplots(1, len(planes), width_ratios=ratios))
    for ax, plane, (u0, u1, v0, v1) in zip(axes, planes, lims, strict=True):
        i, j, _, name = plane
        _support_patches(ax, r.summary.get("supports", []), plane)
        ax.set_xlim(u0, u1)
        ax.set_ylim(v0, v1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(f"{_AXES[i]} (mm)")
        ax.set_ylabel(f"{_AXES[j]} (mm)")
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.25)
    return list(axes)


def _key(fig: Any, r: RobotResult, cold: bool, T_cold: float) -> None:
    """The figure's key: modules, hinges, pressed switches, supports."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    body = (
        f"module at its width (springs cold: martensite, at most {T_cold:.0f} degC)"
        if cold
        else "module at its width (colour: hottest spring)"
    )
    handles = [
        Patch(facecolor=_COLD if cold else C.HEAT[1][1], edgecolor="0.15", label=body),
        Line2D([], [], color="k", ls="", marker="o", ms=3, label="hinge"),
        Line2D(
            [],
            [],
            color=C.CONTACT,
            ls="",
            marker="s",
            ms=5,
            label="switch pressed (touching a support)",
        ),
    ]
    roles = {sp.get("role", "support") for sp in r.summary.get("supports", [])}
    if "support" in roles:
        handles.append(Patch(color=C.SUPPORT, alpha=0.5, label="support"))
    if roles - {"support"}:
        handles.append(Patch(color=C.OBSTACLE, alpha=0.5, label="obstacle"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3),
               fontsize=8, frameon=False)  # fmt: skip


def figure_robot_pose(r: RobotResult, k: int = -1) -> Figure:
    """The chain at sample ``k``, each module a body at its width coloured by its hottest spring
    (one colour, and no scale, when every spring is cold).

    A chain that stays in the x-z plane is drawn from the side; a 3D one from the top and the
    side. Every support is drawn in every view (``summary["supports"]``): cylinders seen along
    their axis and spheres as circles, cylinders seen from the side as bands.
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.figure import Figure

    planes = _planes(r)
    k = int(k) % r.time.shape[0]
    fig = Figure(figsize=(5.5 * len(planes) + 1.5, 6.5), layout="constrained")
    axes = _axes(fig, r, planes, (k,))
    norm, cmap = _temperature_norm(r)
    cold = _cold(r, k)
    for ax, plane in zip(axes, planes, strict=True):
        _draw_chain(ax, r, k, norm, cmap, plane, cold)
    if not cold:
        fig.colorbar(ScalarMappable(norm, cmap), ax=axes, label="hottest spring (degC)",
                     shrink=0.8)  # fmt: skip
    _key(fig, r, cold, float(r.module_temperature()[k].max() - _C0))
    fig.suptitle(f"{r.summary.get('scenario', 'robot')}, t = {r.time[k]:.2f} s")
    return fig


def _draw_chain(
    ax: Any, r: RobotResult, k: int, norm: Any, cmap: Any, plane: tuple[int, int, int, str],
    cold: bool = False,
) -> list[Any]:  # fmt: skip
    """The chain at sample ``k``: every link a body at its width (the silhouette of its box),
    hinges as dots, the base of a module whose switch is pressed as an orange square."""
    from matplotlib.collections import PolyCollection
    from scipy.spatial import ConvexHull

    i, j, _, _ = plane
    V, _, owner = _links(r, k)
    Tm = r.module_temperature()[k] - _C0
    polys, colors = [], []
    for q in range(V.shape[0] // 8):
        P = V[8 * q : 8 * q + 8][:, [i, j]]
        polys.append(P[ConvexHull(P).vertices])
        m = int(owner[8 * q])
        colors.append(_COLD if cold else cmap(norm(Tm[m])))
    pc = PolyCollection(polys, facecolors=colors, edgecolors="0.15", linewidths=0.4, zorder=3)
    out = [ax.add_collection(pc)]
    pts = r.points_at(k) * C.MM
    out += ax.plot(pts[1::2, i], pts[1::2, j], "o", color="k", ms=2.5, zorder=4)
    base = pts[0:-1:2][np.asarray(r.touching[k], dtype=bool)]
    if base.size:
        out += ax.plot(base[:, i], base[:, j], "s", color=C.CONTACT, ms=5, zorder=5)
    return out


def _figsize(
    size: tuple[int, int] | None, dpi: float, default: tuple[float, float], out: Path
) -> tuple[float, float]:
    """The figure size (inches) that gives ``size`` pixels at ``dpi`` (even for an MP4)."""
    if size is None:
        return default
    w, h = (int(v) for v in size)
    if out.suffix.lower() == ".mp4":
        w, h = w + w % 2, h + h % 2
    return w / dpi, h / dpi


def animate_robot(
    r: RobotResult,
    path: str | Path,
    *,
    fps: int = 15,
    duration: float = 8.0,
    dpi: int = 80,
    size: tuple[int, int] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the run as an animation (``.gif`` with Pillow, ``.mp4`` with imageio-ffmpeg).

    The chain is drawn as in :func:`figure_robot_pose`, each module coloured by its hottest
    spring; ``duration`` seconds of video cover the whole run (samples picked evenly in time).
    ``size`` is (width, height) in pixels (default: the figure's own, at ``dpi``; an MP4's is
    rounded up to even numbers); ``progress(done, total)`` after each frame.
    """
    from matplotlib import animation
    from matplotlib.cm import ScalarMappable
    from matplotlib.figure import Figure

    out = Path(path)
    if out.suffix.lower() not in (".gif", ".mp4"):
        from tendrilsim.errors import InputError

        raise InputError(f"animation: {out.name}: write a .gif or .mp4 file")
    frames = max(2, round(fps * duration))
    times = np.linspace(r.time[0], r.time[-1], frames)
    idx = np.clip(np.searchsorted(r.time, times), 0, r.time.shape[0] - 1)
    planes = _planes(r)
    fig = Figure(figsize=_figsize(size, dpi, (5.0 * len(planes) + 1.0, 5.5), out), dpi=dpi,
                 layout="constrained")  # fmt: skip
    every = np.unique(np.linspace(0, r.time.size - 1, min(r.time.size, 60)).astype(int))
    axes = _axes(fig, r, planes, every)  # limits that hold the whole run
    norm, cmap = _temperature_norm(r)
    cold = _cold(r)
    if not cold:
        fig.colorbar(ScalarMappable(norm, cmap), ax=axes, label="hottest spring (degC)",
                     shrink=0.8)  # fmt: skip
    _key(fig, r, cold, float(r.module_temperature().max() - _C0))
    drawn: list[Any] = []

    def update(q: int) -> list[Any]:
        nonlocal drawn
        for a in drawn:
            a.remove()
        drawn = []
        for ax, plane in zip(axes, planes, strict=True):
            drawn += _draw_chain(ax, r, int(idx[q]), norm, cmap, plane, cold)
        fig.suptitle(f"{r.summary.get('scenario', 'robot')}, t = {r.time[idx[q]]:6.2f} s")
        return drawn

    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
    from tendrilsim.viz._animation import save_animation

    return save_animation(anim, out, fps, progress)


#: events listed in the robot viewer, with their labels
_ROBOT_EVENTS = {
    "start": "start of the search",
    "contact": "first contact",
    "switch": "switch pressed",
    "heat": "heating on",
    "heat_off": "heating off",
    "signal": "reflex signal",
    "grasp": "grasp",
    "stopped": "stopped by the controller",
    "not_found": "search ended without contact",
    "obstructed": "hit an obstacle",
}


def _box_mesh(frames: Any, lengths: Any, widths: Any, thickness: Any) -> tuple[Any, Any]:
    """Vertices (m, 8, 3) and the 12 triangles (12, 3) of boxes along each frame's z axis."""
    u = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0],
                  [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float)  # fmt: skip
    local = u[None, :, :] * np.stack([0.5 * widths, 0.5 * thickness, lengths], axis=1)[:, None, :]
    R = frames[:, :3, :3]
    V = np.einsum("mij,mkj->mki", R, local) + frames[:, None, :3, 3]
    tri = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                    [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])  # fmt: skip
    return V, tri


def _links(r: RobotResult, k: int) -> tuple[Any, Any, Any]:
    """The chain's links at sample ``k`` as one mesh: vertices (mm), triangles, link of each."""
    from tendrilsim.export._robot_mjcf import THICKNESS_RATIO

    F = r.frames_at(k)
    n = r.n_modules
    idx = np.arange(2 * n)  # basal j from F[2 j], upper j from H_j = F[2 j + 1]
    lengths = np.where(idx % 2 == 0, np.repeat(r.module_hinge, 2),
                       np.repeat(r.module_length - r.module_hinge, 2))  # fmt: skip
    widths = np.repeat(r.module_width, 2)
    V, tri = _box_mesh(F[idx], lengths, widths, THICKNESS_RATIO * widths)
    m = V.shape[0]
    faces = (tri[None, :, :] + 8 * np.arange(m)[:, None, None]).reshape(-1, 3)
    return V.reshape(-1, 3) * C.MM, faces, np.repeat(idx // 2, 8)


def _contact_arrays(r: RobotResult) -> dict[str, Any] | None:
    """The result's contact histories, when its engine recorded them."""
    got = dict(r.contact_arrays())
    if r.contact_force is None or not all(k in got for k in ("contact_point", "contact_vector")):
        return None
    got["contact_force"] = r.contact_force
    return got


def _robot_bounds(r: RobotResult) -> tuple[Any, Any]:
    """A box around the chain in every recorded pose (and its width), m."""
    ks = np.unique(np.linspace(0, r.time.size - 1, min(r.time.size, 60)).astype(int))
    P = np.concatenate([r.points_at(int(k)) for k in ks])
    pad = float(np.max(r.module_width))
    lo, hi = P.min(axis=0) - pad, P.max(axis=0) + pad
    span = float(np.max(hi - lo))
    mid = 0.5 * (lo + hi)
    # at least a tenth of the largest span on every axis (a planar chain is flat)
    half = np.maximum(0.5 * (hi - lo), 0.1 * span)
    return mid - half, mid + half


def _robot_rows(summary: dict[str, Any]) -> list[tuple[str, str]]:
    """The summary's numbers as (label, value with unit) rows."""
    mm = 1e3
    tot = summary.get("totals", {})
    rows = [
        ("scenario", str(summary.get("scenario", ""))),
        ("outcome", str(summary.get("outcome", ""))),
    ]
    if summary.get("reason"):
        rows.append(("reason", str(summary["reason"])))
    engine = str(summary.get("engine", "kinematic"))
    info = summary.get("engine_info") or {}
    if engine == "kinematic" and summary.get("hinge"):
        engine += f" ({summary['hinge']} hinge)"
    if info.get("physics_timestep"):
        engine += (
            f", {info['physics_timestep'] * 1e3:.3g} ms steps, "
            f"{info.get('steps_per_control_period')} per control period"
        )
    rows.append(("engine", engine))
    rows += [
        ("modules", f"{summary.get('modules')} ({summary.get('dof')})"),
        ("chain", f"{summary.get('length', 0.0) * mm:.4g} mm, {summary.get('mass', 0.0):.4g} kg"),
        ("controller", str(summary.get("controller", {}).get("name", ""))),
    ]
    if summary.get("wrap_angle") is not None:
        rows.append(("wrap", f"{math.degrees(summary['wrap_angle']):.1f} deg"))
    if tot.get("time_to_grasp") is not None:
        rows.append(("grasped at", f"{tot['time_to_grasp']:.2f} s"))
    rows.append(("energy", f"{tot.get('energy', 0.0):.4g} J"))
    if tot.get("peak_supply_current") is not None:
        rows.append(("peak supply", f"{tot['peak_supply_current']:.3g} A"))
    c = summary.get("contacts")
    if isinstance(c, dict):
        rows.append(("peak contact force", f"{c.get('peak_normal_force', 0.0):.4g} N"))
        rows.append(("any contact slipped", "yes" if c.get("slipped") else "no"))
    rows.append(("duration", f"{summary.get('duration', 0.0):.2f} s"))
    return rows


def robot_events(r: RobotResult) -> list[dict[str, Any]]:
    """The run's events as dicts (time, kind, module...), wherever the result keeps them.

    A result whose ``summary["events"]`` is a pointer to ``result.npz`` (a run with many
    events) has them put back by :func:`~tendrilsim.robot.load_robot_result`; a pointer to
    arrays the file does not hold (written by an older tendrilsim) gives no events.
    """
    ev = r.summary.get("events", [])
    if not isinstance(ev, list):
        return []
    return [e for e in ev if isinstance(e, dict) and "time" in e]


def _event_groups(r: RobotResult) -> tuple[list[Any], dict[str, int]]:
    from tendrilsim.viz import _viewer_core as core

    def label(e: dict[str, Any]) -> str:
        kind = str(e.get("kind", ""))
        text = _ROBOT_EVENTS.get(kind, kind.replace("_", " "))
        side = e.get("side")
        if isinstance(side, int) and side and kind in ("switch", "heat", "heat_off", "overheated"):
            text += f" (side {side:+d})"
        return text

    return core.group_events(
        (float(e["time"]), label(e), int(e.get("module", -1))) for e in robot_events(r)
    )


def robot_viewer_page(
    r: RobotResult, *, frames: int = 120, progress: Callable[[int, int], None] | None = None
) -> Any:
    """The robot viewer's scene and panels (a :class:`tendrilsim.viz._viewer_core.ViewerPage`)."""
    import json
    from typing import cast

    import plotly.graph_objects as go

    from tendrilsim.viz import _scene as S
    from tendrilsim.viz import _viewer_core as core

    norm, _ = _temperature_norm(r)
    n_f = max(2, int(frames))
    ev = robot_events(r)
    times = np.concatenate(
        [np.linspace(r.time[0], r.time[-1], n_f), [float(e["time"]) for e in ev]]
    )
    idx = np.unique(np.clip(np.searchsorted(r.time, times - 1e-9), 0, r.time.size - 1))
    Tm = r.module_temperature() - _C0
    lo, hi = _robot_bounds(r)
    contact = _contact_arrays(r)
    fmax, fref = 1.0, 1.0
    if contact is not None:
        F = np.linalg.norm(contact["contact_vector"], axis=-1)
        fmax = max(float(np.max(F, initial=0.0)), 1e-9)
        # the arrows' scale: the 90th percentile of the forces drawn is 8 % of the scene (a
        # peak would make the others too short to see beside the modules' width)
        fref = max(float(np.percentile(F[F > 0], 90)) if np.any(F > 0) else fmax, 1e-9)
    reach = 0.08 * float(np.max(hi - lo)) * C.MM  # mm per fref

    def dynamic(k: int) -> list[dict[str, Any]]:
        V, faces, owner = _links(r, k)
        pts = r.points_at(k) * C.MM
        hinge = pts[1::2]
        touching = pts[0:-1:2][np.asarray(r.touching[k], dtype=bool)]
        out = [
            {"x": V[:, 0], "y": V[:, 1], "z": V[:, 2], "i": faces[:, 0], "j": faces[:, 1],
             "k": faces[:, 2], "intensity": Tm[k, owner]},
            {"x": hinge[:, 0], "y": hinge[:, 1], "z": hinge[:, 2]},
            {"x": touching[:, 0], "y": touching[:, 1], "z": touching[:, 2]},
        ]  # fmt: skip
        seg: list[Any] = []
        if contact is not None:
            on = np.nonzero(np.isfinite(contact["contact_point"][k, :, 0]))[0]
            for j in on:
                p = contact["contact_point"][k, j] * C.MM
                f = contact["contact_vector"][k, j]
                q = p + f / fref * reach
                seg += [p, q, [np.nan] * 3]
        A = np.asarray(seg, dtype=float).reshape(-1, 3)
        out.append({"x": A[:, 0], "y": A[:, 1], "z": A[:, 2]})
        return out

    static = core.support_traces(S.supports_of(cast(Any, r)), lo, hi, opacity=0.55)
    d0 = dynamic(int(idx[0]))
    traces = [
        go.Mesh3d(
            **d0[0], colorscale=C.HEAT, cmin=norm.vmin, cmax=norm.vmax, flatshading=True,
            colorbar={"title": {"text": "hottest<br>spring<br>(degC)"}, "len": 0.6, "x": 0.98},
            name="modules at their width (colour: hottest spring)", hoverinfo="name",
            showlegend=True, lighting={"ambient": 0.6, "diffuse": 0.7, "specular": 0.1},
        ),
        go.Scatter3d(**d0[1], mode="markers", marker={"size": 2.5, "color": "black"},
                     name="hinges", hoverinfo="name"),
        go.Scatter3d(**d0[2], mode="markers", marker={"size": 6, "color": C.CONTACT,
                     "symbol": "square"}, name="switch pressed (orange square)",
                     hoverinfo="name"),
        go.Scatter3d(**d0[3], mode="lines", line={"width": 6, "color": C.FORCE},
                     name=f"contact force ({fref:.3g} N per {reach:.0f} mm; peak {fmax:.3g} N)",
                     hoverinfo="name"),
    ]  # fmt: skip
    first = len(static)
    dyn = list(range(first, first + len(traces)))
    kinds = ("mesh3d", "scatter3d", "scatter3d", "scatter3d")
    fr = []
    for q, k in enumerate(idx):
        data = dynamic(int(k)) if q else d0
        fr.append(
            go.Frame(
                name=str(q),
                data=[
                    go.Mesh3d(**d) if kind == "mesh3d" else go.Scatter3d(**d)
                    for kind, d in zip(kinds, data, strict=True)
                ],
                traces=dyn,
            )
        )
        if progress is not None:
            progress(q + 1, idx.size)
    sample = idx[:: max(1, idx.size // 20)]
    planar = bool(np.ptp(np.concatenate([r.points_at(int(k)) for k in sample])[:, 1]) < 1e-6)
    # a planar chain from a little off its plane (a cylinder seen along its axis is a ring)
    eye = (0.4, -1.45, 0.25) if planar else (1.0, -1.0, 0.6)
    fig = go.Figure(data=[*static, *traces], frames=fr)
    fig.update_layout(
        margin={"l": 0, "r": 0, "t": 10, "b": 0}, paper_bgcolor="white",
        legend={"x": 0.01, "y": 0.97, "bgcolor": "rgba(255,255,255,0.7)", "font": {"size": 11}},
        # 1.6: the scene fills the plot (orthographic)
        scene=core.scene_layout(lo * C.MM, hi * C.MM, eye, fill=1.6),
        **core.time_controls(r.time[idx], play_ms=60),
    )  # fmt: skip
    events, left_out = _event_groups(r)
    lost = (
        '<p class="note">This result was written without its events (an older tendrilsim '
        "stored a pointer to arrays it did not write); run it again to list them.</p>"
        if r.summary.get("events") and not ev
        else ""
    )
    temps = [
        f"<tr><td>module {j}:</td><td id='T{j}'>{Tm[int(idx[0]), j]:.1f} degC</td></tr>"
        for j in range(r.n_modules)
    ]
    frame_js = (
        f"const TEMPS = {json.dumps(np.round(Tm[idx], 1).tolist())}; "
        'TEMPS[k].forEach(function (v, j) { const c = document.getElementById("T" + j); '
        'if (c) { c.textContent = v.toFixed(1) + " degC"; } });'
    )
    return core.ViewerPage(
        figure=fig, div_id="robot-view", api="robotViewer",
        title=str(r.summary.get("scenario", "robot")), subtitle=str(r.summary.get("outcome", "")),
        times=r.time[idx], summary=_robot_rows(r.summary), events=events, left_out=left_out,
        panels=f"{lost}<h2>Temperatures (hottest spring)</h2><table>{''.join(temps)}</table>",
        note="Modules are drawn as bodies of their width; colour: the hottest spring (blue cold, "
        "crimson hot). Orange squares: a pressed switch. Green lines: contact forces.",
        frame_js=frame_js,
    )  # fmt: skip


def robot_viewer_html(
    r: RobotResult,
    *,
    frames: int = 120,
    plotly_js: str = "inline",
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """The viewer page (see :func:`write_robot_viewer`) as a string."""
    from tendrilsim.viz import _viewer_core as core

    page = robot_viewer_page(r, frames=frames, progress=progress)
    return core.page_html(page, plotly_js=plotly_js)


def write_robot_viewer(
    r: RobotResult,
    path: str | Path,
    *,
    frames: int = 120,
    plotly_js: str = "inline",
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the interactive 3D viewer of a robot run as one HTML file, atomically.

    Each module is drawn as its two links at their width, coloured by its hottest spring at the
    slider's time; supports and spheres as surfaces. ``plotly_js``: ``"inline"`` (the page works
    alone) or ``"beside"`` (one ``plotly-VERSION.min.js`` next to the pages);
    ``progress(done, total)`` is called as the frames are built.
    """
    from tendrilsim.viz import _viewer_core as core

    text = robot_viewer_html(r, frames=frames, plotly_js=plotly_js, progress=progress)
    return core.write_page(text, path, plotly_js=plotly_js)


def render_robot(
    r: RobotResult,
    folder: str | Path,
    *,
    animation: bool = False,
    viewer: bool = False,
    dpi: float = 110.0,
) -> list[Path]:
    """Write the history and the final pose (PNG at ``dpi``; with ``animation`` a GIF, with
    ``viewer`` the HTML viewer) into ``folder``."""
    from tendrilsim import _io

    d = Path(folder)
    figures = (
        ("robot_history.png", figure_robot_history(r)),
        ("robot_pose.png", figure_robot_pose(r)),
    )
    with _io.staged(d, [name for name, _ in figures]) as st:  # together, each one whole
        for name, fig in figures:
            fig.savefig(st.file(name), dpi=dpi, format="png")
    written = [d / name for name, _ in figures]
    if animation:
        written.append(animate_robot(r, d / "robot.gif"))
    if viewer:
        written.append(write_robot_viewer(r, d / "robot.html"))
    return written
