"""Figures, the animation and the viewer of a climb (:class:`tendrilsim.climber.ClimberResult`).

- :func:`figure_climb_history`: the heights of the top and of the highest anchor against time,
  each tendril's cycle (search to pull) as a bar, anchors and losses marked.
- :func:`figure_climb_pose`: the stem and every tendril at one instant, side views (x-z, y-z).
- :func:`animate_climb`: the climb as GIF or MP4 (the pose's views in time).
- :func:`write_climber_viewer`: one self-contained HTML page (plotly, offline): the stem and
  every tendril in 3D with a time slider.
- :func:`render_climber`: all of them into a folder (``tendrilsim run CLIMB.toml --render``).

matplotlib and plotly are imported when a view is drawn.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from tendrilsim.viz import _style as C

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from tendrilsim.climber import ClimberResult

__all__ = [
    "CLIMBER_FIGURES",
    "animate_climb",
    "climber_viewer_html",
    "figure_climb_history",
    "figure_climb_pose",
    "render_climber",
    "write_climber_viewer",
]

#: the figures :func:`render_climber` writes (without the extension)
CLIMBER_FIGURES = ("climb_history", "climb_pose")


def figure_climb_history(r: ClimberResult) -> Figure:
    """Heights (mm) of the top and of the highest anchor against time, with every cycle."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 6.0), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1.3])
    t, s = r.time, r.summary
    ax1.plot(t, r.top[:, 2] * C.MM, color=C.STEM, label="top of the stem")
    ax1.plot(t, r.anchor_height * C.MM, color=C.TENDRIL, label="highest anchor")
    for a in s["anchors"]:
        ax1.plot(a["time"], a["point"][2] * C.MM, "o", color=C.TENDRIL, ms=4)
    if s.get("target_height") is not None:
        ax1.axhline(s["target_height"] * C.MM, color="0.4", ls="--", lw=0.8, label="target")
    lim = s["stem"]["free_length_limit"]
    if lim is not None:
        ax1.plot(t, (r.anchor_height + lim) * C.MM, color=C.STEM, ls=":", lw=0.8,
                 label="anchor + free-length limit")  # fmt: skip
    top_max = float(np.nanmax(r.top[:, 2]))
    if s.get("target_height") is not None:
        top_max = max(top_max, float(s["target_height"]))
    ax1.set_ylim(min(0.0, float(np.nanmin(r.anchor_height))) * C.MM, 1.15 * top_max * C.MM)
    ax1.set_ylabel("height (mm)")
    ax1.legend(loc="upper left", fontsize=8)
    ax1.grid(alpha=0.3)
    for i in range(r.cycle_node.shape[0]):
        k = int(r.cycle_node[i])
        status = str(r.cycle_status[i])
        t0, t1, tg = float(r.cycle_start[i]), float(r.cycle_end[i]), float(r.cycle_grasp[i])
        color = C.TENDRIL if status == "anchored" else C.FIRST_TOUCH
        ax2.plot([t0, t1], [k, k], color=color, lw=4, solid_capstyle="butt")
        if np.isfinite(tg):
            ax2.plot(tg, k, "|", color="k", ms=8)
        if status != "anchored":
            ax2.text(t1, k, f" {status}", va="center", fontsize=7, color=C.FIRST_TOUCH)
    from matplotlib.ticker import MaxNLocator

    ax2.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax2.set_ylabel("node")
    ax2.set_xlabel("time (s)")
    ax2.grid(alpha=0.3)
    ax2.set_title("each tendril's cycle: green anchored (| the grasp), red lost", fontsize=8)
    fig.suptitle(
        f"{s.get('scenario', 'climber')}: {s.get('outcome', '')}; mean speed "
        + ("-" if s.get("mean_speed") is None else f"{s['mean_speed'] * C.MM:.3g} mm/s")
    )
    return fig


def _supports_2d(ax: Any, r: ClimberResult, plane: tuple[int, int], lo: Any, hi: Any) -> None:
    from tendrilsim.shapes import SHAPES
    from tendrilsim.viz import _scene as S

    for sg in S.supports_of(cast(Any, r)):
        mesh = SHAPES[sg.kind].surface(sg, lo, hi, 24)
        if mesh is None:
            continue
        X, Y, Z = (np.asarray(m) * C.MM for m in mesh)
        P = (X, Y, Z)
        color = C.SUPPORT if sg.role == "support" else C.OBSTACLE
        ax.scatter(P[plane[0]].ravel(), P[plane[1]].ravel(), s=0.3, color=color, alpha=0.25,
                   rasterized=True)  # fmt: skip


def _bounds(r: ClimberResult) -> tuple[Any, Any]:
    pts = np.concatenate([r.stem_points.reshape(-1, 3), r.stem_shape.reshape(-1, 3),
                          r.tendril_points.reshape(-1, 3)])  # fmt: skip
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo)) + 0.01
    return lo - pad, hi + pad


def _draw(ax: Any, r: ClimberResult, k: int, plane: tuple[int, int]) -> list[Any]:
    a, b = plane
    out = []
    sp = r.stem_points[k]
    ok = np.all(np.isfinite(sp), axis=1)
    body = r.stem_shape[k]  # the stem's body (its rod's balance), and its nodes on it
    good = np.all(np.isfinite(body), axis=1)
    out += ax.plot(body[good, a] * C.MM, body[good, b] * C.MM, color=C.STEM, lw=2.5)
    out += ax.plot(sp[ok, a][1:-1] * C.MM, sp[ok, b][1:-1] * C.MM, "o", color=C.STEM, ms=3)
    # the anchors that hold the stem at this time, and each spring's pull (node to anchor)
    t = float(r.time[k])
    for c in range(r.cycle_node.shape[0]):
        if str(r.cycle_status[c]) != "anchored" or not t >= float(r.cycle_grasp[c]):
            continue
        node, anchor = sp[int(r.cycle_node[c])], r.cycle_anchor[c]
        if not (np.all(np.isfinite(node)) and np.all(np.isfinite(anchor))):
            continue
        out += ax.plot([node[a] * C.MM, anchor[a] * C.MM], [node[b] * C.MM, anchor[b] * C.MM],
                       ls=":", color=C.TENDRIL, lw=1.0)  # fmt: skip
        out += ax.plot([anchor[a] * C.MM], [anchor[b] * C.MM], "x", color=C.TENDRIL, ms=5)
        force = float(r.cycle_force[c])
        if np.isfinite(force) and t >= float(r.cycle_end[c]):  # its tension once it has pulled
            out.append(ax.annotate(f"{force:.3g} N", (anchor[a] * C.MM, anchor[b] * C.MM),
                                   xytext=(3, 3), textcoords="offset points", fontsize=6,
                                   color=C.TENDRIL))  # fmt: skip
    for c in range(r.tendril_points.shape[1]):
        p = r.tendril_points[k, c]
        good = np.all(np.isfinite(p), axis=1)
        if not good.any():
            continue
        color = C.TENDRIL if str(r.cycle_status[c]) == "anchored" else C.TENDRIL_LIGHT
        out += ax.plot(p[good, a] * C.MM, p[good, b] * C.MM, color=color, lw=1.2)
    return out


def _setup(ax: Any, r: ClimberResult, plane: tuple[int, int], lo: Any, hi: Any) -> None:
    names = "xyz"
    _supports_2d(ax, r, plane, lo, hi)
    ax.set_xlim(lo[plane[0]] * C.MM, hi[plane[0]] * C.MM)
    ax.set_ylim(lo[plane[1]] * C.MM, hi[plane[1]] * C.MM)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[plane[0]]} (mm)")
    ax.set_ylabel(f"{names[plane[1]]} (mm)")
    ax.grid(alpha=0.3)


_PLANES = ((0, 2), (1, 2))


def figure_climb_pose(r: ClimberResult, k: int = -1) -> Figure:
    """The stem (nodes marked) and every tendril at sample ``k``: x-z and y-z views."""
    from matplotlib.figure import Figure

    lo, hi = _bounds(r)
    fig = Figure(figsize=(9, 7), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, plane in zip(axes, _PLANES, strict=True):
        _setup(ax, r, plane, lo, hi)
        _draw(ax, r, k, plane)
    fig.suptitle(f"{r.summary.get('scenario', 'climber')}, t = {r.time[k]:.1f} s")
    return fig


def animate_climb(
    r: ClimberResult, path: str | Path, *, fps: int = 15, duration: float = 8.0, dpi: int = 80
) -> Path:
    """Write the climb as an animation (``.gif`` with Pillow, ``.mp4`` with imageio-ffmpeg);
    ``duration`` seconds of video cover the whole climb."""
    from matplotlib import animation
    from matplotlib.figure import Figure

    out = Path(path)
    if out.suffix.lower() not in (".gif", ".mp4"):
        from tendrilsim.errors import InputError

        raise InputError(f"animation: {out.name}: write a .gif or .mp4 file")
    frames = max(2, round(fps * duration))
    times = np.linspace(r.time[0], r.time[-1], frames)
    idx = np.clip(np.searchsorted(r.time, times), 0, r.time.shape[0] - 1)
    lo, hi = _bounds(r)
    fig = Figure(figsize=(9, 7), dpi=dpi, layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, plane in zip(axes, _PLANES, strict=True):
        _setup(ax, r, plane, lo, hi)
    drawn: list[Any] = []

    def update(q: int) -> list[Any]:
        nonlocal drawn
        for a in drawn:
            a.remove()
        drawn = []
        for ax, plane in zip(axes, _PLANES, strict=True):
            drawn += _draw(ax, r, int(idx[q]), plane)
        fig.suptitle(f"t = {r.time[idx[q]]:7.1f} s")
        return drawn

    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
    from tendrilsim.viz._animation import save_animation

    return save_animation(anim, out, fps)


def climber_viewer_html(r: ClimberResult, *, frames: int = 120) -> str:
    """The viewer page (see :func:`write_climber_viewer`) as a string."""
    import plotly.graph_objects as go
    import plotly.io as pio

    from tendrilsim.shapes import SHAPES
    from tendrilsim.viz import _scene as S

    n_f = max(2, int(frames))
    idx = np.unique(
        np.clip(
            np.searchsorted(r.time, np.linspace(r.time[0], r.time[-1], n_f)), 0, r.time.size - 1
        )
    )
    lo, hi = _bounds(r)
    n_t = r.tendril_points.shape[1]

    def line(p: Any, color: str, width: int, name: str, markers: bool = False) -> Any:
        good = np.all(np.isfinite(p), axis=1)
        q = p[good] * C.MM
        return go.Scatter3d(
            x=q[:, 0], y=q[:, 1], z=q[:, 2], mode="lines+markers" if markers else "lines",
            line={"color": color, "width": width}, marker={"size": 3, "color": color},
            showlegend=False, name=name, hoverinfo="name",
        )  # fmt: skip

    def scene(k: int) -> list[Any]:
        out = [line(r.stem_points[k], C.STEM, 8, "stem", markers=True)]
        for c in range(n_t):
            status = str(r.cycle_status[c])
            color = C.TENDRIL if status == "anchored" else C.TENDRIL_LIGHT
            out.append(
                line(r.tendril_points[k, c], color, 4, f"node {int(r.cycle_node[c])}: {status}")
            )
        return out

    static = []
    for sg in S.supports_of(cast(Any, r)):
        mesh = SHAPES[sg.kind].surface(sg, lo, hi, 48)
        if mesh is None:
            continue
        X, Y, Z = mesh
        static.append(
            go.Surface(
                x=X * C.MM,
                y=Y * C.MM,
                z=Z * C.MM,
                surfacecolor=np.zeros_like(X),
                colorscale=[[0, C.SUPPORT], [1, C.SUPPORT]],
                showscale=False,
                opacity=0.5,
                name=sg.label,
                hoverinfo="name",
            )
        )
    fig = go.Figure(
        data=[*static, *scene(int(idx[0]))],
        frames=[
            go.Frame(
                data=scene(int(k)),
                traces=list(range(len(static), len(static) + 1 + n_t)),
                name=str(q),
            )
            for q, k in enumerate(idx)
        ],
    )
    steps = [
        {"args": [[str(q)], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}],
         "label": f"{r.time[k]:.0f} s", "method": "animate"}
        for q, k in enumerate(idx)
    ]  # fmt: skip
    s = r.summary
    fig.update_layout(
        title=f"{s.get('scenario', 'climber')}: {s.get('outcome', '')} (top "
        f"{s['top_height'] * C.MM:.0f} mm, {len(s['anchors'])} anchors, {len(s['lost'])} lost)",
        scene={"aspectmode": "data", "xaxis_title": "x (mm)", "yaxis_title": "y (mm)",
               "zaxis_title": "z (mm)"},
        sliders=[{"steps": steps, "currentvalue": {"prefix": "t = "}}],
        updatemenus=[{"type": "buttons", "buttons": [
            {"label": "play", "method": "animate",
             "args": [None, {"frame": {"duration": 80, "redraw": True}, "fromcurrent": True}]},
            {"label": "pause", "method": "animate",
             "args": [[None], {"frame": {"duration": 0}, "mode": "immediate"}]},
        ]}],
    )  # fmt: skip
    return str(pio.to_html(fig, full_html=True, include_plotlyjs=True, auto_play=False))


def write_climber_viewer(r: ClimberResult, path: str | Path, *, frames: int = 120) -> Path:
    """Write the interactive 3D viewer of a climb (the stem, every tendril, the supports, a time
    slider) as one self-contained HTML file, atomically."""
    from tendrilsim import _io

    return _io.write_text(Path(path), climber_viewer_html(r, frames=frames))


def render_climber(
    r: ClimberResult, folder: str | Path, *, fmt: str = "png", dpi: float = 110.0,
    animation: bool = False, viewer: bool = False,
) -> list[Path]:  # fmt: skip
    """Write the climb history and the final pose (with ``animation`` a GIF, with ``viewer``
    the HTML viewer) into ``folder``."""
    from tendrilsim import _io

    d = Path(folder)
    figures = (
        (f"climb_history.{fmt}", figure_climb_history(r)),
        (f"climb_pose.{fmt}", figure_climb_pose(r)),
    )
    with _io.staged(d, [name for name, _ in figures]) as st:  # together, each one whole
        for name, fig in figures:
            fig.savefig(st.file(name), dpi=dpi, format=fmt)
    written = [d / name for name, _ in figures]
    if animation:
        written.append(animate_climb(r, d / "climb.gif"))
    if viewer:
        written.append(write_climber_viewer(r, d / "climber.html"))
    return written
