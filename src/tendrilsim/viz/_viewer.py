"""Interactive 3D viewer of a result: one self-contained HTML file (plotly), works offline.

The page holds the tendril and the supports in a 3D scene that rotates and zooms (plotly's
WebGL ``scatter3d``/``surface``), a time slider and play/pause buttons (plotly animation frames:
the tendril, the FC spring, the tip's trail and the contacts at each time), a clock with the
phase, the list of events (a click jumps there) and the summary's numbers. plotly.js is inlined,
so the file needs no network.
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.result import Result
from tendrilsim.viz import _scene as S
from tendrilsim.viz import _style as C

__all__ = ["viewer_html", "write_viewer"]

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
    Q = np.round(np.asarray(P, dtype=np.float64).reshape(-1, 3) * C.MM, 4)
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


def _figure(result: Result, frames: int) -> tuple[Any, F64]:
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
    steps = [
        {
            "label": f"{t:.1f}",
            "method": "animate",
            "args": [
                [str(k)],
                {
                    "mode": "immediate",
                    "frame": {"duration": 0, "redraw": True},
                    "transition": {"duration": 0},
                },
            ],
        }
        for k, t in enumerate(times)
    ]
    span = (hi - lo) * C.MM
    ratio = span / float(np.max(span))
    from tendrilsim.viz._figures import Scene3D

    v = S.view_direction(20.0, Scene3D(result, supports)._default_azim())
    eye = 1.5 * v
    layout = {
        "title": {
            "text": _title(result, float(times[0]), phases[0]),
            "x": 0.02,
            "font": {"size": 15},
        },
        "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "paper_bgcolor": "white",
        "legend": {"x": 0.01, "y": 0.92, "bgcolor": "rgba(255,255,255,0.7)", "font": {"size": 11}},
        "scene": {
            "aspectmode": "manual",
            "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
            "xaxis": {"title": {"text": "x (mm)"}, "range": [lo[0] * C.MM, hi[0] * C.MM]},
            "yaxis": {"title": {"text": "y (mm)"}, "range": [lo[1] * C.MM, hi[1] * C.MM]},
            "zaxis": {"title": {"text": "z (mm)"}, "range": [lo[2] * C.MM, hi[2] * C.MM]},
            "camera": {
                "eye": {"x": eye[0], "y": eye[1], "z": eye[2]},
                "projection": {"type": "orthographic"},
            },
        },
        "sliders": [
            {
                "active": 0,
                "steps": steps,
                "x": 0.16,
                "len": 0.82,
                "y": 0.0,
                "yanchor": "bottom",
                "currentvalue": {
                    "prefix": "t = ",
                    "suffix": " s",
                    "font": {"size": 13, "color": "#333"},
                },
                "font": {"color": "rgba(0,0,0,0)", "size": 8},
                "ticklen": 3,
                "pad": {"t": 0, "b": 10},
            }
        ],
        "updatemenus": [
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.01,
                "y": 0.0,
                "xanchor": "left",
                "yanchor": "bottom",
                "pad": {"t": 0, "b": 14},
                "showactive": False,
                "buttons": [
                    {
                        "label": "▶ play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": 50, "redraw": True},
                                "fromcurrent": True,
                                "transition": {"duration": 0},
                                "mode": "immediate",
                            },
                        ],
                    },
                    {
                        "label": "❚❚",
                        "method": "animate",
                        "args": [
                            [None],
                            {
                                "frame": {"duration": 0, "redraw": False},
                                "mode": "immediate",
                                "transition": {"duration": 0},
                            },
                        ],
                    },
                ],
            }
        ],
    }
    fig = go.Figure(data=data, frames=fr, layout=layout)
    return fig, np.column_stack([times, phases])


def _title(result: Result, t: float, phase: int) -> str:
    return (
        f"{html.escape(str(result.summary.get('scenario', '')))} — t = {t:.2f} s — "
        f"<b>{S.PHASE_LABELS[phase]}</b>"
    )


_CSS = """
body { margin: 0; font-family: system-ui, -apple-system, "Segoe UI", sans-serif; color: #222; }
header { padding: 8px 16px; background: #1a7f37; color: white; display: flex;
         align-items: baseline; gap: 24px; }
header h1 { font-size: 18px; margin: 0; }
#clock { font-variant-numeric: tabular-nums; font-size: 15px; }
main { display: flex; height: calc(100vh - 44px); }
#plot { flex: 1 1 auto; min-width: 0; }
#plot > div { height: 100%; }
aside { order: 2; flex: 0 0 320px; overflow-y: auto; padding: 8px 14px; border-left: 1px solid #ddd;
        background: #fafafa; font-size: 13px; }
aside h2 { font-size: 14px; margin: 14px 0 6px; }
table { border-collapse: collapse; width: 100%; }
td { padding: 3px 4px; border-bottom: 1px solid #eee; vertical-align: top; }
td:first-child { color: #555; white-space: nowrap; }
ol { padding-left: 18px; margin: 0; }
li { padding: 2px 4px; cursor: pointer; border-radius: 3px; }
li:hover { background: #e8f3ea; }
li.current { background: #d4ecd9; font-weight: 600; }
.phase { display: inline-block; width: 10px; height: 10px; border-radius: 2px;
         margin-right: 6px; vertical-align: middle; }
.note { color: #666; font-size: 12px; }
"""

_JS = """
(function () {
  const gd = document.getElementById("tendril-view");
  const FRAMES = %(frames)s;  // [time, phase] per frame
  const PHASES = %(phases)s;
  const COLORS = %(colors)s;
  const clock = document.getElementById("clock");
  const items = Array.from(document.querySelectorAll("#events li"));
  function show(k) {
    k = Math.max(0, Math.min(FRAMES.length - 1, k | 0));
    const t = FRAMES[k][0], p = FRAMES[k][1];
    clock.textContent = "t = " + t.toFixed(2) + " s  ·  " + PHASES[p];
    clock.style.color = "white";
    clock.dataset.frame = String(k);
    document.body.dataset.phase = PHASES[p];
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
  window.tendrilViewer = {go: go, frames: FRAMES.length};
})();
"""


def viewer_html(result: Result, *, frames: int = 150) -> str:
    """The viewer page as a string (see :func:`write_viewer`)."""
    fig, table = _figure(result, frames)
    import plotly.io as pio

    div = pio.to_html(
        fig, full_html=False, include_plotlyjs=True, div_id="tendril-view", auto_play=False,
        config={"displaylogo": False, "responsive": True, "scrollZoom": True},
        default_height="100%", default_width="100%",
    )  # fmt: skip
    times = table[:, 0]
    summary = result.summary
    rows = "\n".join(
        f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>"
        for k, v in S.summary_rows(summary)
    )
    events = []
    n_coil = 0
    for e in result.events:
        if e.kind == "coil_contact":
            n_coil += 1
            continue
        k = int(np.argmin(np.abs(times - e.time)))
        sec = f", section {e.section}" if e.section >= 0 else ""
        label = _EVENT_LABELS.get(e.kind, e.kind)
        events.append(
            f'<li data-time="{e.time:.9g}" data-frame="{k}">'
            f"<b>{e.time:.2f} s</b> {html.escape(label)}{sec}</li>"
        )
    phase_list = "".join(
        f'<div><span class="phase" style="background:{C.PHASE_COLORS[p]}"></span>'
        f"{S.PHASE_LABELS[p]}</div>"
        for p in sorted(set(int(v) for v in result.phase))
    )
    script = _JS % {
        "frames": json.dumps([[round(float(t), 6), int(p)] for t, p in table]),
        "phases": json.dumps(list(S.PHASE_LABELS)),
        "colors": json.dumps(list(C.PHASE_COLORS)),
    }
    title = html.escape(str(summary.get("scenario", "tendrilsim result")))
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
<header><h1>tendrilsim · {title}</h1><span id="clock">t = 0.00 s</span></header>
<main>
<aside>
<h2>Summary</h2>
<table>{rows}</table>
<h2>Events</h2>
<ol id="events">{"".join(events)}</ol>
<p class="note">{n_coil} coil contacts (orange dots). Click an event to go there.</p>
<h2>Phases</h2>
{phase_list}
<p class="note">Drag to rotate, scroll to zoom, double-click to reset. Lengths in mm;
equal scales on the three axes.</p>
</aside>
<div id="plot">{div}</div>
</main>
<script>{script}</script>
</body>
</html>
"""


def write_viewer(result: Result, path: str | os.PathLike[str], *, frames: int = 150) -> Path:
    """Write the interactive viewer of a result as one self-contained HTML file.

    Parameters
    ----------
    result : Result
    path : path-like
        Output ``.html`` file (written atomically: a temporary file, then renamed).
    frames : int
        Time steps of the slider (evenly spaced, plus every event's time).

    Returns
    -------
    Path
    """
    from tendrilsim import _io

    out = Path(path)
    return _io.write_text(out, viewer_html(result, frames=frames))
