"""Interactive 3D viewer of a result: one self-contained HTML file (plotly), works offline.

The page holds the tendril and the supports in a 3D scene that rotates and zooms (plotly's
WebGL ``scatter3d``/``surface``), a time slider and play/pause buttons (plotly animation frames:
the tendril, the FC spring, the tip's trail and the contacts at each time), a clock with the
phase, the list of events (a click jumps there) and the summary's numbers. The page's frame is
:mod:`tendrilsim.viz._viewer_core` (shared with the robot and climber viewers); plotly.js is
inlined (the file needs no network) or written once beside the pages.
"""

from __future__ import annotations

import html
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.result import Result
from tendrilsim.viz import _scene as S
from tendrilsim.viz import _style as C
from tendrilsim.viz import _viewer_core as core

__all__ = ["viewer_html", "viewer_page", "write_viewer"]

F64 = NDArray[np.float64]

#: events listed in the viewer (the many ``coil_contact`` ones are counted, not listed)
_EVENT_LABELS = {
    "start": "start of the search",
    "contact": "first touch",
    "grasp": "grasp: coiling reached the tip",
    "limit": "limit angle reached",
    "slip": "slip: support wider than D_max",
    "no_grip": "no grip: the rest curvature cannot press on the support",
    "too_thin": "support too thin",
    "too_close": "contact nearer the stem than l_min",
    "obstructed": "hit an obstacle",
    "tip_contact": "contact on the last section",
    "fc_start": "free coiling starts",
    "fc_end": "free coiling ends",
    "not_found": "search ended without contact",
}


def _plotly() -> Any:
    try:
        import plotly.graph_objects as go
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("the viewer needs plotly: pip install 'tendrilsim[viz]'") from exc
    return go


def _xyz(P: F64) -> dict[str, list[float]]:
    Q = np.round(np.asarray(P, dtype=np.float64).reshape(-1, 3) * C.MM, 3)
    return {"x": Q[:, 0].tolist(), "y": Q[:, 1].tolist(), "z": Q[:, 2].tolist()}


def _surface(go: Any, X: F64, Y: F64, Z: F64, color: str, opacity: float, name: str) -> Any:
    return go.Surface(
        x=np.round(X * C.MM, 4), y=np.round(Y * C.MM, 4), z=np.round(Z * C.MM, 4),
        surfacecolor=np.zeros_like(X), colorscale=[[0, color], [1, color]], cmin=0, cmax=1,
        showscale=False, opacity=opacity, name=name, hoverinfo="name", showlegend=True,
        lighting={"ambient": 0.55, "diffuse": 0.7, "specular": 0.15, "roughness": 0.6},
    )  # fmt: skip


def _times(result: Result, frames: int) -> F64:
    t = S.frame_times(result, frames)
    keys = [e.time for e in result.events if e.kind != "coil_contact"]
    return np.unique(np.concatenate([t, np.asarray(keys, dtype=np.float64)]))


def _dynamic(result: Result, t: float, supports: list[S.SupportGeometry], tips: Any) -> list[Any]:
    """The data of the changing traces at time ``t`` (tendril, trail, contacts, touch, stem)."""
    shape = S.tendril_shape(result, t, supports, per_section=3, spring_points=181)
    if shape.spring:  # the two opposite-handed helices, joined at the perversion
        half = shape.fc.shape[0] // 2
        fc, fc2 = shape.fc[: half + 1], shape.fc[half:]
        fc_line = {"width": 11, "color": C.SPRING}
    else:
        fc, fc2 = shape.fc, np.zeros((0, 3))
        fc_line = {"width": 6, "color": C.TENDRIL}
    tt, tp, ct, cp = tips
    k = int(np.searchsorted(tt, t, side="right"))
    # the contact points so far, at most DRAW_SECTIONS of them (evenly chosen)
    shown = S._subsample(np.arange(int(np.searchsorted(ct, t, side="right"))))
    first = result.summary.get("first_contact")
    touch = np.asarray([first["point"]]) if first and t >= first["time"] else np.zeros((0, 3))
    return [
        {**_xyz(fc), "line": fc_line},
        _xyz(fc2),
        _xyz(shape.gc),
        _xyz(tp[: max(k, 1)]),
        _xyz(cp[shown].reshape(-1, 3)),
        _xyz(touch),
        _xyz(shape.stem),
    ]


def _figure(
    result: Result, frames: int, progress: core.FrameProgress | None = None
) -> tuple[Any, F64]:
    go = _plotly()
    from tendrilsim.viz._figures import _tip_path

    supports = S.supports_of(result)
    lo, hi = S.scene_bounds(result, supports, cone=True)
    data: list[Any] = []
    for s in supports:
        color = C.SUPPORT if s.role == "support" else C.OBSTACLE
        mesh = S.support_surface(s, lo, hi, 48)
        if mesh is None:
            continue
        X, Y, Z = mesh
        data.append(_surface(go, X, Y, Z, color, 0.6, s.label))
    cone = S.cone_mesh(result)
    if cone is not None:
        rim = np.stack([c[-1] for c in cone], axis=1)[:-1]  # (m, 3): the closed rim, once
        apex = np.stack([c[0, 0] for c in cone])
        V = np.vstack([apex, rim]) * C.MM
        m = rim.shape[0]
        closed = not result.search.planar
        i_, j_ = np.arange(1, m + 1), np.arange(2, m + 2)
        if closed:
            j_[-1] = 1
        else:
            i_, j_ = i_[:-1], j_[:-1]
        data.append(
            go.Mesh3d(
                x=np.round(V[:, 0], 4), y=np.round(V[:, 1], 4), z=np.round(V[:, 2], 4),
                i=np.zeros_like(i_), j=i_, k=j_, color=C.CONE, opacity=0.12,
                name="circumnutation cone", hoverinfo="skip", showlegend=True,
                flatshading=True,
            )
        )  # fmt: skip
    first_dynamic = len(data)
    tt, tp, _ = _tip_path(result, 600)
    touches = [e for e in result.events if e.kind in ("contact", "coil_contact")]
    touches.sort(key=lambda e: e.time)
    ct = np.array([e.time for e in touches], dtype=np.float64)
    cp = np.array([e.point for e in touches], dtype=np.float64).reshape(-1, 3)
    tips = (tt, tp, ct, cp)
    times = _times(result, frames)
    d0 = _dynamic(result, float(times[0]), supports, tips)
    line = {"mode": "lines", "hoverinfo": "name"}
    data += [
        go.Scatter3d(name="tendril: stem to first contact (FC part)", **line, **d0[0]),
        go.Scatter3d(
            name="FC spring: the opposite-handed helix",
            **line,
            line={"width": 11, "color": C.SPRING_2},
            **d0[1],
        ),
        go.Scatter3d(
            name="tendril: the rest (GC part)",
            **line,
            line={"width": 6, "color": C.TENDRIL},
            **d0[2],
        ),
        go.Scatter3d(
            name="tip trail", **line, line={"width": 3, "color": C.TIP, "dash": "dot"}, **d0[3]
        ),
        go.Scatter3d(
            name="contacts", mode="markers", marker={"size": 3, "color": C.CONTACT}, **d0[4]
        ),
        go.Scatter3d(
            name="first touch",
            mode="markers",
            marker={"size": 7, "color": C.FIRST_TOUCH, "symbol": "diamond"},
            **d0[5],
        ),
        go.Scatter3d(
            name="stem",
            mode="markers",
            marker={"size": 6, "color": C.STEM, "symbol": "square"},
            **d0[6],
        ),
    ]
    dyn = list(range(first_dynamic, first_dynamic + 7))
    fr = []
    phases = []
    for k, t in enumerate(times):
        ph = S.phase_at(result, float(t))
        phases.append(ph)
        dd = _dynamic(result, float(t), supports, tips) if k else d0
        fr.append(
            go.Frame(
                name=str(k),
                data=[go.Scatter3d(**d) for d in dd],
                traces=dyn,
                layout={"title": {"text": _title(result, float(t), ph)}},
            )
        )
        if progress is not None:
            progress(k + 1, len(times))
    from tendrilsim.viz._figures import Scene3D

    v = S.view_direction(20.0, Scene3D(result, supports)._default_azim())
    layout = {
        "title": {
            "text": _title(result, float(times[0]), phases[0]),
            "x": 0.02,
            "font": {"size": 15},
        },
        "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "paper_bgcolor": "white",
        "legend": {"x": 0.01, "y": 0.92, "bgcolor": "rgba(255,255,255,0.7)", "font": {"size": 11}},
        "scene": core.scene_layout(lo * C.MM, hi * C.MM, 1.5 * v),
        **core.time_controls(times),
    }
    fig = go.Figure(data=data, frames=fr, layout=layout)
    return fig, np.column_stack([times, phases])


def _title(result: Result, t: float, phase: int) -> str:
    return (
        f"{html.escape(str(result.summary.get('scenario', '')))} — t = {t:.2f} s — "
        f"<b>{S.PHASE_LABELS[phase]}</b>"
    )


def viewer_page(
    result: Result, *, frames: int = 150, progress: core.FrameProgress | None = None
) -> core.ViewerPage:
    """The viewer's scene and panels (:class:`~tendrilsim.viz._viewer_core.ViewerPage`)."""
    fig, table = _figure(result, frames, progress)
    summary = result.summary
    n_coil = sum(1 for e in result.events if e.kind == "coil_contact")
    events, left_out = core.group_events(
        ((e.time, _EVENT_LABELS.get(e.kind, e.kind), e.section) for e in result.events
         if e.kind != "coil_contact"),
        noun="section",
    )  # fmt: skip
    phase_list = "".join(
        f'<div><span class="phase" style="background:{C.PHASE_COLORS[p]}"></span>'
        f"{S.PHASE_LABELS[p]}</div>"
        for p in sorted(set(int(v) for v in result.phase))
    )
    return core.ViewerPage(
        figure=fig, div_id="tendril-view", api="tendrilViewer",
        title=str(summary.get("scenario", "tendrilsim result")),
        subtitle=str(summary.get("outcome", "")),
        times=table[:, 0], status=[int(p) for p in table[:, 1]],
        status_labels=list(S.PHASE_LABELS), summary=S.summary_rows(summary),
        events=events, left_out=left_out,
        panels=f'<p class="note">{n_coil} coil contacts (orange dots).</p>'
        f"<h2>Phases</h2>{phase_list}",
        note="Tendril drawn at its width along the centreline; the FC spring is the free-coiled "
        "part during the pull.",
    )  # fmt: skip


def viewer_html(
    result: Result,
    *,
    frames: int = 150,
    plotly_js: str = "inline",
    progress: core.FrameProgress | None = None,
) -> str:
    """The viewer page as a string (see :func:`write_viewer`)."""
    page = viewer_page(result, frames=frames, progress=progress)
    return core.page_html(page, plotly_js=plotly_js)


def write_viewer(
    result: Result,
    path: str | os.PathLike[str],
    *,
    frames: int = 150,
    plotly_js: str = "inline",
    progress: core.FrameProgress | None = None,
) -> Path:
    """Write the interactive viewer of a result as one HTML file.

    Parameters
    ----------
    result : Result
    path : path-like
        Output ``.html`` file (written atomically: a temporary file, then renamed).
    frames : int
        Time steps of the slider (evenly spaced, plus every event's time).
    plotly_js : {"inline", "beside"}
        plotly.js inside the page (it works alone, offline), or written once beside it as
        ``plotly-VERSION.min.js`` (several pages share it; each page is smaller and opens faster).
    progress : callable, optional
        ``progress(done, total)`` as the frames are built.

    Returns
    -------
    Path
    """
    text = viewer_html(result, frames=frames, plotly_js=plotly_js, progress=progress)
    return core.write_page(text, path, plotly_js=plotly_js)
