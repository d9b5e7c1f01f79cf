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
    "robot_viewer_html",
    "write_robot_viewer",
]

_C0 = 273.15


def _temperature_norm(r: RobotResult) -> tuple[Any, Any]:
    from matplotlib import colormaps
    from matplotlib.colors import Normalize

    T = r.module_temperature() - _C0
    lo = float(np.min(T))
    hi = max(float(np.max(T)), lo + 30.0)
    return Normalize(lo, hi), colormaps["inferno"]


def figure_robot_history(r: RobotResult) -> Figure:
    """Hinge angles (deg), hottest-spring temperatures (degC) and, when the engine computed them
    (``mujoco``), the contact normal and friction forces (N) of every module against time;
    slipping contacts are marked."""
    from matplotlib.figure import Figure

    forces = r.contact_force is not None and r.contact_friction is not None
    fig = Figure(figsize=(9, 8.5 if forces else 6.5), layout="constrained")
    axes = fig.subplots(3 if forces else 2, 1, sharex=True)
    ax1, ax2 = axes[0], axes[1]
    t = r.time
    moving = [
        j for j in range(r.n_modules) if np.any(r.angle[:, j] != 0) or np.any(r.current[:, j] > 0)
    ]
    if not moving:
        moving = list(range(min(r.n_modules, 5)))
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    Tm = r.module_temperature() - _C0
    for q, j in enumerate(moving):
        col = cmap(q / max(len(moving) - 1, 1))
        for h in range(r.angle.shape[2]):
            ls = "-" if h == 0 else "--"
            ax1.plot(t, np.degrees(r.angle[:, j, h]), ls, color=col, label=f"module {j}")
        ax2.plot(t, Tm[:, j], color=col)
        on = np.any(r.current[:, j] > 0, axis=(1, 2))
        if np.any(on):
            ax2.fill_between(
                t, Tm[:, j].min(), Tm[:, j], where=on, color=col, alpha=0.12, step="post"
            )
    if forces:
        ax3 = axes[2]
        assert r.contact_force is not None and r.contact_friction is not None
        touched = [j for j in range(r.n_modules) if np.any(r.contact_force[:, j] > 0)]
        for q, j in enumerate(touched):
            col = cmap(q / max(len(touched) - 1, 1))
            ax3.plot(t, r.contact_force[:, j], color=col, lw=1.2)
            ax3.plot(t, r.contact_friction[:, j], "--", color=col, lw=0.9)
            if r.contact_slipping is not None and np.any(r.contact_slipping[:, j]):
                sl = r.contact_slipping[:, j]
                ax3.plot(t[sl], r.contact_friction[sl, j], "x", color=col, ms=4)
        ax3.set_ylabel("contact force (N)\nnormal -, friction --, slip x")
        ax3.set_xlabel("time (s)")
    per_module = r.summary.get("per_module", [])
    if per_module:
        lim = math.degrees(per_module[0]["limit_angle"])
        for y in (lim, -lim):
            ax1.axhline(y, color="0.6", lw=0.6, ls=":")
    ax1.set_ylabel("hinge angle (deg)")
    ax2.set_ylabel("spring temperature (degC)")
    if not forces:
        ax2.set_xlabel("time (s)")
    if len(moving) <= 12:
        ax1.legend(fontsize=7, ncol=2, loc="best")
    s = r.summary
    fig.suptitle(f"{s.get('scenario', 'robot')}: {s.get('outcome', '')}")
    return fig


#: projection planes: (horizontal axis, vertical axis, axis along the view, name)
_SIDE = (0, 2, 1, "side (x-z)")
_TOP = (0, 1, 2, "top (x-y)")
_AXES = "xyz"


def _planes(r: RobotResult) -> list[tuple[int, int, int, str]]:
    """Side view for a chain that stays in the x-z plane; top and side views otherwise."""
    P = np.concatenate([r.points_at(k) for k in (0, r.time.shape[0] - 1)])
    return [_SIDE] if np.ptp(P[:, 1]) < 1e-6 else [_TOP, _SIDE]


def _support_patches(
    ax: Any, supports: list[dict[str, Any]], plane: tuple[int, int, int, str]
) -> None:
    """Cylinders seen along their axis, as their cross-section; spheres as circles."""
    from matplotlib.patches import Circle

    i, j, k, _ = plane
    for sp in supports:
        c = np.asarray(sp.get("center", (0.0, 0.0, 0.0))) * C.MM
        col = C.SUPPORT if sp.get("role", "support") == "support" else C.OBSTACLE
        if sp.get("kind") == "cylinder" and abs(sp["axis"][k]) > 0.99:
            ax.add_patch(Circle((c[i], c[j]), sp["radius"] * C.MM, color=col, alpha=0.5))
        elif sp.get("kind") == "sphere":
            ax.add_patch(Circle((c[i], c[j]), sp["radius"] * C.MM, color=col, alpha=0.5))


def _setup(
    ax: Any, r: RobotResult, plane: tuple[int, int, int, str], samples: tuple[int, ...] = (0, -1)
) -> None:
    supports = r.summary.get("supports", [])
    i, j, _, name = plane
    _support_patches(ax, supports, plane)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{_AXES[i]} (mm)")
    ax.set_ylabel(f"{_AXES[j]} (mm)")
    ax.set_title(name, fontsize=9)
    _fit(ax, r, supports, plane, samples)


def figure_robot_pose(r: RobotResult, k: int = -1) -> Figure:
    """The chain at sample ``k``, each module coloured by its hottest spring.

    A chain that stays in the x-z plane is drawn from the side; a 3D one from the top and the
    side. Cylinders seen along their axis and spheres are drawn (``summary["supports"]``).
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.figure import Figure

    planes = _planes(r)
    fig = Figure(figsize=(6.0 * len(planes) + 1.0, 6.5), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(planes)))
    norm, cmap = _temperature_norm(r)
    for ax, plane in zip(axes, planes, strict=True):
        _setup(ax, r, plane, (k,))
        _draw_chain(ax, r, k, norm, cmap, plane)
    fig.colorbar(
        ScalarMappable(norm, cmap), ax=list(axes), label="hottest spring of the module (degC)"
    )
    fig.suptitle(f"{r.summary.get('scenario', 'robot')}, t = {r.time[k]:.2f} s")
    return fig


def _draw_chain(
    ax: Any, r: RobotResult, k: int, norm: Any, cmap: Any, plane: tuple[int, int, int, str]
) -> list[Any]:
    i, j, _, _ = plane
    pts = r.points_at(k) * C.MM
    Tm = r.module_temperature()[k] - _C0
    lines = []
    for m in range(r.n_modules):
        seg = pts[2 * m : 2 * m + 3]
        lw = max(2.0, 0.5 * r.module_width[m] * C.MM)
        (ln,) = ax.plot(seg[:, i], seg[:, j], color=cmap(norm(Tm[m])), lw=lw, solid_capstyle="butt")
        lines.append(ln)
        lines.append(ax.plot(seg[1, i], seg[1, j], "o", color="k", ms=2.5)[0])
        if r.touching[k, m]:
            lines.append(ax.plot(seg[0, i], seg[0, j], "s", color=C.CONTACT, ms=4)[0])
    return lines


def _fit(
    ax: Any,
    r: RobotResult,
    supports: list[dict[str, Any]],
    plane: tuple[int, int, int, str],
    samples: tuple[int, ...],
) -> None:
    i, j, k, _ = plane
    P = np.concatenate([r.points_at(q) for q in samples]) * C.MM
    us, vs = list(P[:, i]), list(P[:, j])
    for sp in supports:
        seen = sp.get("kind") == "sphere" or (
            sp.get("kind") == "cylinder" and abs(sp["axis"][k]) > 0.99
        )
        if seen:
            c, R = np.asarray(sp["center"]) * C.MM, sp["radius"] * C.MM
            us += [c[i] - R, c[i] + R]
            vs += [c[j] - R, c[j] + R]
    pad = 0.05 * max(max(us) - min(us), max(vs) - min(vs), 1.0)
    ax.set_xlim(min(us) - pad, max(us) + pad)
    ax.set_ylim(min(vs) - pad, max(vs) + pad)


def animate_robot(
    r: RobotResult, path: str | Path, *, fps: int = 15, duration: float = 8.0, dpi: int = 80
) -> Path:
    """Write the run as an animation (``.gif`` with Pillow, ``.mp4`` with imageio-ffmpeg).

    The chain is drawn as in :func:`figure_robot_pose`, each module coloured by its hottest
    spring; ``duration`` seconds of video cover the whole run (samples picked evenly in time).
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
    fig = Figure(figsize=(5.0 * len(planes) + 1.0, 5.5), dpi=dpi, layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(planes)))
    norm, cmap = _temperature_norm(r)
    for ax, plane in zip(axes, planes, strict=True):
        _setup(ax, r, plane)
    fig.colorbar(ScalarMappable(norm, cmap), ax=list(axes), label="module temperature (degC)")
    drawn: list[Any] = []

    def update(q: int) -> list[Any]:
        nonlocal drawn
        for a in drawn:
            a.remove()
        drawn = []
        for ax, plane in zip(axes, planes, strict=True):
            drawn += _draw_chain(ax, r, int(idx[q]), norm, cmap, plane)
        fig.suptitle(f"t = {r.time[idx[q]]:6.2f} s")
        return drawn

    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
    from tendrilsim.viz._animation import save_animation

    return save_animation(anim, out, fps)


#: module colours from cold (ambient: a light steel blue, visible) to hot (red)
_HEAT = [[0.0, "#7a9cc6"], [0.35, "#c9b27c"], [0.65, "#f08a24"], [1.0, "#c0142c"]]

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


def robot_viewer_html(r: RobotResult, *, frames: int = 120) -> str:
    """The viewer page (see :func:`write_robot_viewer`) as a string."""
    import html
    import json
    from typing import cast

    import plotly.graph_objects as go
    import plotly.io as pio

    from tendrilsim.shapes import SHAPES
    from tendrilsim.viz import _scene as S

    norm, _ = _temperature_norm(r)
    n_f = max(2, int(frames))
    ev = r.summary.get("events", [])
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

    static = []
    for sg in S.supports_of(cast(Any, r)):
        mesh = SHAPES[sg.kind].surface(sg, lo, hi, 48)  # each kind draws itself
        if mesh is None:
            continue
        X, Y, Z = mesh
        static.append(
            go.Surface(
                x=X * C.MM, y=Y * C.MM, z=Z * C.MM, surfacecolor=np.zeros_like(X),
                colorscale=[[0, C.SUPPORT], [1, C.SUPPORT]], showscale=False, opacity=0.55,
                name=sg.label, hoverinfo="name", showlegend=True,
            )
        )  # fmt: skip
    d0 = dynamic(int(idx[0]))
    traces = [
        go.Mesh3d(
            **d0[0], colorscale=_HEAT, cmin=norm.vmin, cmax=norm.vmax, flatshading=True,
            colorbar={"title": {"text": "module<br>degC"}, "len": 0.6, "x": 0.98},
            name="modules (colour: hottest spring)", hoverinfo="name", showlegend=True,
            lighting={"ambient": 0.6, "diffuse": 0.7, "specular": 0.1},
        ),
        go.Scatter3d(**d0[1], mode="markers", marker={"size": 2.5, "color": "black"},
                     name="hinges", hoverinfo="name"),
        go.Scatter3d(**d0[2], mode="markers", marker={"size": 6, "color": C.CONTACT,
                     "symbol": "square"}, name="switch pressed", hoverinfo="name"),
        go.Scatter3d(**d0[3], mode="lines", line={"width": 6, "color": "#2b83ba"},
                     name=f"contact force ({fref:.3g} N per {reach:.0f} mm; peak {fmax:.3g} N)",
                     hoverinfo="name"),
    ]  # fmt: skip
    first = len(static)
    dyn = list(range(first, first + len(traces)))
    kinds = ("mesh3d", "scatter3d", "scatter3d", "scatter3d")
    fr = [
        go.Frame(
            name=str(q),
            data=[
                go.Mesh3d(**d) if kind == "mesh3d" else go.Scatter3d(**d)
                for kind, d in zip(kinds, dynamic(int(k)) if q else d0, strict=True)
            ],
            traces=dyn,
        )
        for q, k in enumerate(idx)
    ]
    steps = [
        {"args": [[str(q)], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate",
                             "transition": {"duration": 0}}],
         "label": f"{r.time[k]:.1f}", "method": "animate"}
        for q, k in enumerate(idx)
    ]  # fmt: skip
    span = (hi - lo) * C.MM
    ratio = 1.6 * span / float(np.max(span))  # 1.6: the scene fills the plot (orthographic)
    planar = bool(np.ptp(np.concatenate([r.points_at(int(k)) for k in idx[:: max(1, idx.size
                                                                            // 20)]])[:, 1])
                  < 1e-6)  # fmt: skip
    # a planar chain from a little off its plane (a cylinder seen along its axis is a ring)
    eye = {"x": 0.4, "y": -1.45, "z": 0.25} if planar else {"x": 1.0, "y": -1.0, "z": 0.6}
    fig = go.Figure(data=[*static, *traces], frames=fr)
    fig.update_layout(
        margin={"l": 0, "r": 0, "t": 10, "b": 0}, paper_bgcolor="white",
        legend={"x": 0.01, "y": 0.97, "bgcolor": "rgba(255,255,255,0.7)", "font": {"size": 11}},
        scene={
            "aspectmode": "manual",
            "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
            "xaxis": {"title": {"text": "x (mm)"}, "range": [lo[0] * C.MM, hi[0] * C.MM]},
            "yaxis": {"title": {"text": "y (mm)"}, "range": [lo[1] * C.MM, hi[1] * C.MM]},
            "zaxis": {"title": {"text": "z (mm)"}, "range": [lo[2] * C.MM, hi[2] * C.MM]},
            "camera": {"eye": eye, "up": {"x": 0, "y": 0, "z": 1},
                       "projection": {"type": "orthographic"}},
        },
        sliders=[{"active": 0, "steps": steps, "x": 0.16, "len": 0.82, "y": 0.0,
                  "yanchor": "bottom", "currentvalue": {"prefix": "t = ", "suffix": " s"},
                  "font": {"color": "rgba(0,0,0,0)", "size": 8}, "pad": {"t": 0, "b": 10}}],
        updatemenus=[{"type": "buttons", "direction": "left", "x": 0.01, "y": 0.0,
                      "xanchor": "left", "yanchor": "bottom", "pad": {"t": 0, "b": 14},
                      "showactive": False, "buttons": [
            {"label": "▶ play", "method": "animate",
             "args": [None, {"frame": {"duration": 60, "redraw": True}, "fromcurrent": True,
                             "transition": {"duration": 0}, "mode": "immediate"}]},
            {"label": "❚❚", "method": "animate",
             "args": [[None], {"frame": {"duration": 0, "redraw": False},
                               "mode": "immediate", "transition": {"duration": 0}}]},
        ]}],
    )  # fmt: skip
    div = pio.to_html(
        fig, full_html=False, include_plotlyjs=True, div_id="robot-view", auto_play=False,
        config={"displaylogo": False, "responsive": True, "scrollZoom": True},
        default_height="100%", default_width="100%",
    )  # fmt: skip
    t_idx = r.time[idx]
    rows = "\n".join(
        f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>"
        for k, v in _robot_rows(r.summary)
    )
    items = []
    n_heat = 0
    for e in ev:
        kind = str(e.get("kind", ""))
        if kind in ("heat", "heat_off", "signal"):
            n_heat += 1
            if n_heat > 60:
                continue
        q = int(np.argmin(np.abs(t_idx - float(e["time"]))))
        mod = int(e.get("module", -1))
        where = f", module {mod}" if mod >= 0 else ""
        extra = f", side {e['side']:+d}" if isinstance(e.get("side"), int) and e["side"] else ""
        label = _ROBOT_EVENTS.get(kind, kind.replace("_", " "))
        items.append(
            f'<li data-time="{float(e["time"]):.9g}" data-frame="{q}"><b>{float(e["time"]):.2f}'
            f" s</b> {html.escape(label)}{where}{extra}</li>"
        )
    temps = [
        f"<tr><td>module {j}:</td><td id='T{j}'>{Tm[int(idx[0]), j]:.1f} degC</td></tr>"
        for j in range(r.n_modules)
    ]
    script = _ROBOT_JS % {
        "times": json.dumps([round(float(t), 6) for t in t_idx]),
        "temps": json.dumps(np.round(Tm[idx], 1).tolist()),
    }
    title = html.escape(str(r.summary.get("scenario", "robot")))
    outcome = html.escape(str(r.summary.get("outcome", "")))
    from tendrilsim.viz._viewer import _CSS

    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="tendrilsim">
<title>tendrilsim: {title}</title>
<style>{_CSS}</style>
</head>
<body>
<header><h1>tendrilsim · {title} · {outcome}</h1><span id="clock">t = 0.00 s</span></header>
<main>
<aside>
<h2>Summary</h2>
<table>{rows}</table>
<h2>Events</h2>
<ol id="events">{"".join(items)}</ol>
<p class="note">Click an event to go there.</p>
<h2>Temperatures (hottest spring)</h2>
<table>{"".join(temps)}</table>
<p class="note">Modules are drawn as bodies of their width; colour: the hottest spring.
Orange squares: a pressed switch. Blue lines: contact forces. Drag to rotate, scroll to zoom,
double-click to reset. Lengths in mm, equal scales.</p>
</aside>
<div id="plot">{div}</div>
</main>
<script>{script}</script>
</body>
</html>
"""


_ROBOT_JS = """
(function () {
  const gd = document.getElementById("robot-view");
  const TIMES = %(times)s;
  const TEMPS = %(temps)s;
  const clock = document.getElementById("clock");
  const items = Array.from(document.querySelectorAll("#events li"));
  function show(k) {
    k = Math.max(0, Math.min(TIMES.length - 1, k | 0));
    const t = TIMES[k];
    clock.textContent = "t = " + t.toFixed(2) + " s";
    clock.dataset.frame = String(k);
    TEMPS[k].forEach(function (v, j) {
      const c = document.getElementById("T" + j);
      if (c) { c.textContent = v.toFixed(1) + " degC"; }
    });
    let cur = null;
    items.forEach(function (li) {
      li.classList.remove("current");
      if (parseFloat(li.dataset.time) <= t + 1e-6 * Math.max(1, Math.abs(t))) { cur = li; }
    });
    if (cur) { cur.classList.add("current"); }
  }
  function go(k) {
    Plotly.animate(gd, [String(k)], {mode: "immediate", frame: {duration: 0, redraw: true},
                                     transition: {duration: 0}});
    show(k);
  }
  gd.on("plotly_sliderchange", function (e) { show(parseInt(e.step.args[0][0], 10)); });
  gd.on("plotly_animatingframe", function (e) { show(parseInt(e.name, 10)); });
  items.forEach(function (li) {
    li.addEventListener("click", function () { go(parseInt(li.dataset.frame, 10)); });
  });
  show(0);
  Plotly.Plots.resize(gd);
  window.addEventListener("resize", function () { Plotly.Plots.resize(gd); });
  // viewer.html#t=12.5 opens at that time
  const m = /t=([0-9.eE+-]+)/.exec(window.location.hash);
  if (m) {
    const t = parseFloat(m[1]);
    let k = 0;
    TIMES.forEach(function (v, q) { if (v <= t + 1e-9) { k = q; } });
    go(k);
  }
  window.robotViewer = {go: go, frames: TIMES.length};
})();
"""


def write_robot_viewer(r: RobotResult, path: str | Path, *, frames: int = 120) -> Path:
    """Write the interactive 3D viewer of a robot run as one self-contained HTML file.

    Each module is drawn as its two links, coloured by its hottest spring at the slider's time;
    supports and spheres as surfaces. Written atomically.
    """
    from tendrilsim import _io

    return _io.write_text(Path(path), robot_viewer_html(r, frames=frames))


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
