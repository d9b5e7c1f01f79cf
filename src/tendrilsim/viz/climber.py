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

from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np

from tendrilsim._typing import Figure
from tendrilsim.climber import ClimberResult
from tendrilsim.viz import _style as C

__all__ = [
    "CLIMBER_FIGURES",
    "animate_climb",
    "climber_viewer_html",
    "climber_viewer_page",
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
    for q, a in enumerate(s["anchors"]):
        ax1.plot(a["time"], a["point"][2] * C.MM, "o", color=C.TENDRIL, ms=4,
                 label="an anchor (its node's height)" if q == 0 else None)  # fmt: skip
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
    """Every support's silhouette in the view (a bar seen end-on is a circle, from the side a
    band), as the robot's figures draw them."""
    from tendrilsim.viz.robot import _support_patches

    a, b = plane
    k = 3 - a - b  # the axis along the view
    _support_patches(ax, r.summary.get("supports", []), (a, b, k, ""))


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
    radius = float(r.summary.get("stem", {}).get("radius", 0.0)) * C.MM
    P = body[good][:, [a, b]] * C.MM
    if P.shape[0] >= 2 and radius > 0:  # the stem at its width
        from matplotlib.patches import Polygon

        out.append(ax.add_patch(Polygon(_thick(P, radius), closed=True, color=C.STEM, lw=0)))
    elif P.shape[0] >= 2:
        out += ax.plot(P[:, 0], P[:, 1], color=C.STEM, lw=2.5)
    out += ax.plot(sp[ok, a][1:-1] * C.MM, sp[ok, b][1:-1] * C.MM, "o", color="k", ms=2.5, zorder=4)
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


def _thick(P: Any, radius: float) -> Any:
    """The outline (m + m, 2) of a polyline ``P`` (m, 2) widened to ``radius`` on each side."""
    T = np.gradient(P, axis=0)
    T /= np.maximum(np.linalg.norm(T, axis=1, keepdims=True), 1e-12)
    N = np.stack([-T[:, 1], T[:, 0]], axis=1) * radius
    return np.concatenate([P + N, (P - N)[::-1]])


def _key(fig: Any, r: ClimberResult) -> None:
    """The key of the pose figure and the animation."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    radius = float(r.summary.get("stem", {}).get("radius", 0.0)) * C.MM
    handles = [
        Patch(color=C.STEM, label=f"stem (at its radius, {radius:.3g} mm)"),
        Line2D([], [], color="k", ls="", marker="o", ms=3, label="node"),
        Line2D([], [], color=C.TENDRIL, lw=1.2, label="tendril that anchors"),
        Line2D([], [], color=C.TENDRIL_LIGHT, lw=1.2, label="tendril that is lost"),
    ]
    roles = {sp.get("role", "support") for sp in r.summary.get("supports", [])}
    if "support" in roles:
        handles.append(Patch(color=C.SUPPORT, alpha=0.5, label="support"))
    if roles - {"support"}:
        handles.append(Patch(color=C.OBSTACLE, alpha=0.5, label="obstacle"))
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8, frameon=False)


def _ratios(lo: Any, hi: Any) -> list[float]:
    return [float(np.clip((hi[a] - lo[a]) / (hi[b] - lo[b]), 0.15, 4.0)) for a, b in _PLANES]


def _pose_size(lo: Any, hi: Any) -> tuple[float, float]:
    """A figure size (inches) that the two views fill: 6 in tall views, the key below."""
    return (float(np.clip(6.0 * sum(_ratios(lo, hi)) + 2.5, 6.0, 16.0)), 7.0)


def _pose_axes(fig: Any, r: ClimberResult, lo: Any, hi: Any) -> list[Any]:
    """The two side views, their widths in proportion to what each shows (equal scales)."""
    ratios = _ratios(lo, hi)
    axes = list(np.atleast_1d(fig.subplots(1, 2, width_ratios=ratios)))
    for ax, plane, name in zip(axes, _PLANES, ("front (x-z)", "side (y-z)"), strict=True):
        _setup(ax, r, plane, lo, hi)
        ax.set_title(name, fontsize=9)
    return axes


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
    """The stem at its width (nodes marked) and every tendril at sample ``k``, the supports as
    their silhouettes, with a key: front (x-z) and side (y-z) views."""
    from matplotlib.figure import Figure

    lo, hi = _bounds(r)
    fig = Figure(figsize=_pose_size(lo, hi), layout="constrained")
    axes = _pose_axes(fig, r, lo, hi)
    for ax, plane in zip(axes, _PLANES, strict=True):
        _draw(ax, r, k, plane)
    _key(fig, r)
    fig.suptitle(f"{r.summary.get('scenario', 'climber')}, t = {r.time[k]:.1f} s")
    return fig


def animate_climb(
    r: ClimberResult,
    path: str | Path,
    *,
    fps: int = 15,
    duration: float = 8.0,
    dpi: int = 80,
    size: tuple[int, int] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the climb as an animation (``.gif`` with Pillow, ``.mp4`` with imageio-ffmpeg);
    ``duration`` seconds of video cover the whole climb. ``size`` is (width, height) in pixels
    (default: the pose figure's size at ``dpi``); ``progress(done, total)`` after each frame."""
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
    from tendrilsim.viz.robot import _figsize

    fig = Figure(figsize=_figsize(size, dpi, _pose_size(lo, hi), out), dpi=dpi,
                 layout="constrained")  # fmt: skip
    axes = _pose_axes(fig, r, lo, hi)
    _key(fig, r)
    drawn: list[Any] = []

    def update(q: int) -> list[Any]:
        nonlocal drawn
        for a in drawn:
            a.remove()
        drawn = []
        for ax, plane in zip(axes, _PLANES, strict=True):
            drawn += _draw(ax, r, int(idx[q]), plane)
        fig.suptitle(f"{r.summary.get('scenario', 'climber')}, t = {r.time[idx[q]]:7.1f} s")
        return drawn

    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
    from tendrilsim.viz._animation import save_animation

    return save_animation(anim, out, fps, progress)


def _climber_rows(s: dict[str, Any]) -> list[tuple[str, str]]:
    """The climb's summary as (label, value with unit) rows, mm and s."""
    mm = 1e3
    st = s.get("stem", {})
    lim = st.get("free_length_limit")
    rows = [("scenario", str(s.get("scenario", ""))), ("outcome", str(s.get("outcome", "")))]
    if s.get("reason"):
        rows.append(("reason", str(s["reason"])))
    rows += [
        ("top of the stem", f"{s.get('top_height', 0.0) * mm:.4g} mm"),
        ("highest anchor", f"{s.get('anchor_height', 0.0) * mm:.4g} mm"),
        ("mean speed", "-" if s.get("mean_speed") is None else f"{s['mean_speed'] * mm:.3g} mm/s"),
        ("growth", f"{s.get('growth_rate', 0.0) * mm:.3g} mm/s, a node every "
                   f"{s.get('node_spacing', 0.0) * mm:.3g} mm"),
        ("stem", f"radius {st.get('radius', 0.0) * mm:.3g} mm, free-length limit "
                 + ("none" if lim is None else f"{lim * mm:.4g} mm")),
        ("tendrils", f"{s.get('tendrils', 0)}: {len(s.get('anchors', []))} anchored, "
                     f"{len(s.get('lost', []))} lost"),
    ]  # fmt: skip
    by = s.get("lost_by_reason") or {}
    if by:
        rows.append(("lost by", ", ".join(f"{k} {v}" for k, v in by.items())))
    rows.append(("duration", f"{s.get('duration', 0.0):.1f} s"))
    return rows


def climber_viewer_page(
    r: ClimberResult, *, frames: int = 120, progress: Callable[[int, int], None] | None = None
) -> Any:
    """The climber viewer's scene and panels (a :class:`~tendrilsim.viz._viewer_core.ViewerPage`).

    The stem is a tube at its radius, the tendrils lines (dark green: they anchor, light: they
    are lost), the anchors so far diamonds, the supports surfaces; the axes hold the whole
    climb, so every time is framed.
    """
    import plotly.graph_objects as go

    from tendrilsim.viz import _scene as S
    from tendrilsim.viz import _viewer_core as core

    s = r.summary
    n_f = max(2, int(frames))
    keys = [float(a["time"]) for a in s.get("anchors", [])]
    keys += [float(x["time"]) for x in s.get("lost", [])]
    want = np.concatenate([np.linspace(r.time[0], r.time[-1], n_f), keys])
    idx = np.unique(np.clip(np.searchsorted(r.time, want - 1e-9), 0, r.time.size - 1))
    lo, hi = _bounds(r)
    radius = float(s.get("stem", {}).get("radius", 2e-3))
    anchored = np.array([str(v) == "anchored" for v in r.cycle_status], dtype=bool)
    n_t = r.tendril_points.shape[1]
    anchors = s.get("anchors", [])
    A_t = np.array([float(a["time"]) for a in anchors])
    A_p = np.array([a["point"] for a in anchors], dtype=float).reshape(-1, 3) * C.MM

    def joined(P: Any) -> dict[str, Any]:
        """Polylines (c, p, 3), m, as one line trace's x, y, z (NaN between them), mm."""
        parts = []
        for p in P:
            good = np.all(np.isfinite(p), axis=1)
            if good.sum() >= 2:
                parts += [p[good] * C.MM, np.full((1, 3), np.nan)]
        Q = np.concatenate(parts) if parts else np.zeros((0, 3))
        return {"x": Q[:, 0], "y": Q[:, 1], "z": Q[:, 2]}

    def dynamic(k: int) -> list[dict[str, Any]]:
        sp = r.stem_points[k]
        sp = sp[np.all(np.isfinite(sp), axis=1)]
        if sp.shape[0] >= 2:
            X, Y, Z = (v * C.MM for v in S.tube_mesh(sp, radius, 10))
        else:
            X = Y = Z = np.full((2, 2), np.nan)
        nodes = sp[1:-1] * C.MM
        T = r.tendril_points[k]
        shown = A_t <= r.time[k] + 1e-9
        return [
            {"x": X, "y": Y, "z": Z, "surfacecolor": np.zeros_like(X)},
            {"x": nodes[:, 0], "y": nodes[:, 1], "z": nodes[:, 2]},
            *(joined(T[c : c + 1]) for c in range(n_t)),
            {"x": A_p[shown, 0], "y": A_p[shown, 1], "z": A_p[shown, 2]},
        ]

    static = core.support_traces(S.supports_of(cast(Any, r)), lo, hi, opacity=0.5)
    d0 = dynamic(int(idx[0]))
    kinds = ("surface", "scatter3d", *("scatter3d",) * n_t, "scatter3d")
    # one trace per tendril (its hover names its node), one legend entry per fate
    tendril_styles = []
    first_of: dict[bool, int] = {}
    for c in range(n_t):
        ok = bool(anchored[c])
        first_of.setdefault(ok, c)
        tendril_styles.append(
            {"mode": "lines", "line": {"width": 4 if ok else 3,
                                       "color": C.TENDRIL if ok else C.TENDRIL_LIGHT},
             "name": f"node {int(r.cycle_node[c])}: {r.cycle_status[c]}",
             "legendgroup": "anchor" if ok else "lost", "showlegend": first_of[ok] == c,
             "legendgrouptitle": {"text": "tendrils that anchor" if ok else
                                  "tendrils that are lost"},
             "hoverinfo": "name"}
        )  # fmt: skip
    styles: list[dict[str, Any]] = [
        {"colorscale": [[0, C.STEM], [1, C.STEM]], "showscale": False, "cmin": 0, "cmax": 1,
         "name": f"stem (at its radius, {radius * C.MM:.3g} mm)", "showlegend": True,
         "hoverinfo": "name", "lighting": {"ambient": 0.6, "diffuse": 0.7, "specular": 0.1}},
        {"mode": "markers", "marker": {"size": 3, "color": "black"}, "name": "nodes",
         "hoverinfo": "name"},
        *tendril_styles,
        {"mode": "markers", "marker": {"size": 6, "color": C.FIRST_TOUCH, "symbol": "diamond"},
         "name": "anchors so far", "hoverinfo": "name"},
    ]  # fmt: skip

    def trace(kind: str, d: dict[str, Any], style: dict[str, Any] | None = None) -> Any:
        cls = go.Surface if kind == "surface" else go.Scatter3d
        return cls(**d, **(style or {}))

    traces = [trace(k, d, st) for k, d, st in zip(kinds, d0, styles, strict=True)]
    dyn = list(range(len(static), len(static) + len(traces)))
    fr = []
    for q, k in enumerate(idx):
        data = dynamic(int(k)) if q else d0
        fr.append(
            go.Frame(
                name=str(q),
                data=[trace(kd, d) for kd, d in zip(kinds, data, strict=True)],
                traces=dyn,
            )
        )
        if progress is not None:
            progress(q + 1, idx.size)
    fig = go.Figure(data=[*static, *traces], frames=fr)
    fig.update_layout(
        margin={"l": 0, "r": 0, "t": 10, "b": 0}, paper_bgcolor="white",
        legend={"x": 0.01, "y": 0.97, "bgcolor": "rgba(255,255,255,0.7)", "font": {"size": 11}},
        scene=core.scene_layout(lo * C.MM, hi * C.MM, (1.25, -1.25, 0.55), fill=1.3),
        **core.time_controls(r.time[idx], play_ms=80),
    )  # fmt: skip
    names = {i: str(sp.get("name") or f"support {i}") for i, sp in
             enumerate(s.get("supports", []))}  # fmt: skip
    ev: list[tuple[float, str, int]] = []
    for i in range(r.cycle_node.shape[0]):
        ev.append((float(r.cycle_start[i]), "tendril starts its search", int(r.cycle_node[i])))
    for a in anchors:
        where = a.get("support_name") or names.get(int(a.get("support", -1)), "a support")
        ev.append((float(a["time"]), f"anchored on {where}", int(a["node"])))
    for x in s.get("lost", []):
        ev.append((float(x["time"]), f"lost: {x.get('reason', '')}", int(x["node"])))
    events, left_out = core.group_events(ev, noun="node")
    return core.ViewerPage(
        figure=fig, div_id="climber-view", api="climberViewer",
        title=str(s.get("scenario", "climber")), subtitle=str(s.get("outcome", "")),
        times=r.time[idx], summary=_climber_rows(s), events=events, left_out=left_out,
        note="Stem at its radius (purple), its nodes black; tendrils dark green where they "
        "anchor, light green where they are lost; red diamonds: the anchors so far.",
    )  # fmt: skip


def climber_viewer_html(
    r: ClimberResult,
    *,
    frames: int = 120,
    plotly_js: str = "inline",
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """The viewer page (see :func:`write_climber_viewer`) as a string."""
    from tendrilsim.viz import _viewer_core as core

    page = climber_viewer_page(r, frames=frames, progress=progress)
    return core.page_html(page, plotly_js=plotly_js)


def write_climber_viewer(
    r: ClimberResult,
    path: str | Path,
    *,
    frames: int = 120,
    plotly_js: str = "inline",
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the interactive 3D viewer of a climb (the stem, every tendril, the supports, a time
    slider, the summary and the events) as one HTML file, atomically; ``plotly_js`` as in
    :func:`tendrilsim.viz.write_viewer`."""
    from tendrilsim.viz import _viewer_core as core

    text = climber_viewer_html(r, frames=frames, plotly_js=plotly_js, progress=progress)
    return core.write_page(text, path, plotly_js=plotly_js)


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
