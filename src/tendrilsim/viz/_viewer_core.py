"""The one core of the three interactive viewers (tendril, robot, climber): one HTML page.

A result kind adds its geometry (plotly traces and animation frames) and its panels; the core
gives every page the same frame: a header with the title and the clock, the 3D scene whose axes
are fixed to a box that holds the whole run (so the camera frames every time), a time slider
with play/pause, the summary's numbers, the events grouped (one line for twenty identical
"switch pressed" at one time), a click on an event jumps there, ``page.html#t=12.5`` opens at a
time, and plotly.js either inlined (the page works alone, offline) or written once beside the
pages (``plotly-VERSION.min.js``: several pages share one copy, and each page opens faster).
"""

from __future__ import annotations

import html
import json
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "PLOTLY_JS_MODES",
    "EventGroup",
    "ViewerPage",
    "beside_is_current",
    "group_events",
    "plotly_js_name",
    "scene_layout",
    "support_traces",
    "time_controls",
    "write_page",
]

F64 = NDArray[np.float64]

#: where plotly.js goes: inside the page, or in one file beside it
PLOTLY_JS_MODES = ("inline", "beside")

#: at most this many lines per kind of event (the others are counted)
EVENTS_PER_KIND = 40

#: called as ``progress(done, total)`` while the frames are built
FrameProgress = Callable[[int, int], None]


# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EventGroup:
    """Events of one kind at one time (to 5 ms), listed as one line.

    Attributes
    ----------
    time : float
        The first event's time, s.
    label : str
        What happened ("switch pressed").
    count : int
        How many events the line stands for.
    members : tuple of int
        The modules (or sections, nodes) concerned, sorted; empty if none.
    noun : str
        What a member is ("module", "section", "node").
    """

    time: float
    label: str
    count: int
    members: tuple[int, ...] = ()
    noun: str = "module"

    def text(self) -> str:
        """The line's text after its time: ``switch pressed ×20 (modules 0-19)``."""
        out = self.label + (f" ×{self.count}" if self.count > 1 else "")
        if self.members:
            many = len(self.members) > 1
            out += f", {self.noun}{'s' if many else ''} {_ranges(self.members)}"
        return out


def _ranges(values: Sequence[int]) -> str:
    """``0-3, 7, 9-10`` for [0, 1, 2, 3, 7, 9, 10]."""
    out: list[str] = []
    start = prev = values[0]
    for v in [*values[1:], None]:
        if v is not None and v == prev + 1:
            prev = v
            continue
        out.append(f"{start}" if start == prev else f"{start}-{prev}")
        if v is not None:
            start = prev = v
    return ", ".join(out)


def group_events(
    events: Iterable[tuple[float, str, int]],
    *,
    noun: str = "module",
    per_kind: int = EVENTS_PER_KIND,
    window: float = 5e-3,
) -> tuple[list[EventGroup], dict[str, int]]:
    """Group ``(time, label, member)`` events for the events panel.

    Events with the same label less than ``window`` seconds after the group's first one are one
    line (their members, -1 for none, collected). At most ``per_kind`` lines are kept per label
    (the earliest); the others are counted.

    Returns
    -------
    groups : list of EventGroup
        In time order.
    left_out : dict
        Label -> events not listed (for the note under the list).
    """
    ev = sorted(((float(t), str(lab), int(m)) for t, lab, m in events), key=lambda e: e[0])
    open_: dict[str, tuple[float, list[int], int]] = {}  # label -> (t0, members, count)
    done: list[EventGroup] = []

    def close(label: str) -> None:
        t0, members, count = open_.pop(label)
        done.append(EventGroup(t0, label, count, tuple(sorted(set(members))), noun))

    for t, label, m in ev:
        if label in open_ and t - open_[label][0] > window:
            close(label)
        if label not in open_:
            open_[label] = (t, [], 0)
        t0, members, count = open_[label]
        if m >= 0:
            members.append(m)
        open_[label] = (t0, members, count + 1)
    for label in list(open_):
        close(label)
    done.sort(key=lambda g: g.time)
    kept: list[EventGroup] = []
    seen: dict[str, int] = {}
    left_out: dict[str, int] = {}
    for g in done:
        seen[g.label] = seen.get(g.label, 0) + 1
        if seen[g.label] <= per_kind:
            kept.append(g)
        else:
            left_out[g.label] = left_out.get(g.label, 0) + g.count
    return kept, left_out


# -------------------------------------------------------------------------------------------------
def scene_layout(
    lo: ArrayLike, hi: ArrayLike, eye: ArrayLike, *, fill: float = 1.0, up: ArrayLike = (0, 0, 1)
) -> dict[str, Any]:
    """The 3D scene: axes fixed to the box ``[lo, hi]`` (mm), equal scales, an orthographic camera.

    Fixed ranges make the camera frame the whole run at every time (plotly would otherwise fit
    the axes to the first frame's traces). ``fill`` scales the box in the plot (1: plotly's
    default size).
    """
    lo_, hi_ = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    span = np.maximum(hi_ - lo_, 1e-9)
    ratio = fill * span / float(np.max(span))
    e, u = np.asarray(eye, dtype=float), np.asarray(up, dtype=float)
    # fewer ticks on a short axis, so that its labels do not run into each other
    axes = {
        f"{a}axis": {"title": {"text": f"{a} (mm)"}, "range": [float(lo_[i]), float(hi_[i])],
                     "nticks": int(np.clip(round(8 * ratio[i] / fill), 3, 8))}
        for i, a in enumerate("xyz")
    }  # fmt: skip
    return {
        "aspectmode": "manual",
        "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
        **axes,
        "camera": {
            "eye": {"x": e[0], "y": e[1], "z": e[2]},
            "up": {"x": u[0], "y": u[1], "z": u[2]},
            "projection": {"type": "orthographic"},
        },
    }


def support_traces(
    supports: Sequence[Any], lo: ArrayLike, hi: ArrayLike, *, opacity: float = 0.55, n: int = 48
) -> list[Any]:
    """The supports and obstacles as plotly surfaces clipped to the box ``[lo, hi]`` (m), in mm.

    Wood for supports, grey for obstacles (never a colour of a heat scale); more than four of
    one role share one legend entry ("20 supports (bar 1, D = 3 mm, ...)").
    """
    import plotly.graph_objects as go

    from tendrilsim.shapes import SHAPES
    from tendrilsim.viz import _style as C

    out: list[Any] = []
    shown: dict[str, int] = {}
    count = {r: sum(1 for s in supports if s.role == r) for r in {s.role for s in supports}}
    for sg in supports:
        mesh = SHAPES[sg.kind].surface(sg, lo, hi, n)  # each kind draws itself
        if mesh is None:
            continue
        X, Y, Z = (np.round(np.asarray(v) * C.MM, 3) for v in mesh)
        col = C.SUPPORT if sg.role == "support" else C.OBSTACLE
        many = count[sg.role] > 4
        first = shown.get(sg.role, 0) == 0
        shown[sg.role] = shown.get(sg.role, 0) + 1
        one = str(sg.label).split(": ", 1)[-1]
        name = f"{count[sg.role]} {sg.role}s ({one}, ...)" if many else sg.label
        out.append(
            go.Surface(
                x=X, y=Y, z=Z, surfacecolor=np.zeros_like(X), colorscale=[[0, col], [1, col]],
                cmin=0, cmax=1, showscale=False, opacity=opacity, name=name, hoverinfo="name",
                showlegend=first or not many, legendgroup=sg.role if many else None,
                lighting={"ambient": 0.55, "diffuse": 0.7, "specular": 0.15, "roughness": 0.6},
            )
        )  # fmt: skip
    return out


def time_controls(times: ArrayLike, *, play_ms: int = 50) -> dict[str, Any]:
    """The layout's time slider (one step per frame, named ``"0"``, ``"1"``...) and play/pause."""
    t = np.asarray(times, dtype=float)
    still = {"frame": {"duration": 0, "redraw": True}, "mode": "immediate",
             "transition": {"duration": 0}}  # fmt: skip
    steps = [
        {"label": f"{v:.1f}", "method": "animate", "args": [[str(k)], still]}
        for k, v in enumerate(t)
    ]
    play = {"frame": {"duration": play_ms, "redraw": True}, "fromcurrent": True,
            "transition": {"duration": 0}, "mode": "immediate"}  # fmt: skip
    pause = {"frame": {"duration": 0, "redraw": False}, "mode": "immediate",
             "transition": {"duration": 0}}  # fmt: skip
    return {
        "sliders": [
            {
                "active": 0, "steps": steps, "x": 0.16, "len": 0.82, "y": 0.0,
                "yanchor": "bottom",
                "currentvalue": {"prefix": "t = ", "suffix": " s",
                                 "font": {"size": 13, "color": "#333"}},
                "font": {"color": "rgba(0,0,0,0)", "size": 8}, "ticklen": 3,
                "pad": {"t": 0, "b": 10},
            }
        ],
        "updatemenus": [
            {
                "type": "buttons", "direction": "left", "x": 0.01, "y": 0.0, "xanchor": "left",
                "yanchor": "bottom", "pad": {"t": 0, "b": 14}, "showactive": False,
                "buttons": [
                    {"label": "▶ play", "method": "animate", "args": [None, play]},
                    {"label": "❚❚", "method": "animate", "args": [[None], pause]},
                ],
            }
        ],
    }  # fmt: skip


# -------------------------------------------------------------------------------------------------
@dataclass
class ViewerPage:
    """What a result kind hands the core to make its page.

    Attributes
    ----------
    figure : plotly.graph_objects.Figure
        The scene, with frames named ``"0"``, ``"1"``... (one per entry of ``times``).
    div_id : str
        The plot's element id (``tendril-view``, ``robot-view``, ``climber-view``).
    api : str
        The page's JavaScript handle (``window.<api>.go(k)``, ``.frames``).
    title : str
        The scenario's name (plain text).
    subtitle : str
        After the title in the header (the outcome; plain text).
    times : array_like
        The frames' times, s, shape (m,).
    status : list of int
        Per frame, an index into ``status_labels`` shown after the clock (the phase), or empty.
    status_labels : list of str
    summary : list of (str, str)
        The summary's rows (label, value with unit).
    events : list of EventGroup
    left_out : dict
        Label -> events not listed.
    panels : str
        More of the side panel (HTML, after the events).
    note : str
        The last note of the side panel (HTML): what the colours and marks mean.
    frame_js : str
        JavaScript run at every frame shown: a body for ``function (k, t)``.
    """

    figure: Any
    div_id: str
    api: str
    title: str
    subtitle: str
    times: ArrayLike
    status: list[int] = field(default_factory=list)
    status_labels: list[str] = field(default_factory=list)
    summary: list[tuple[str, str]] = field(default_factory=list)
    events: list[EventGroup] = field(default_factory=list)
    left_out: dict[str, int] = field(default_factory=dict)
    panels: str = ""
    note: str = ""
    frame_js: str = ""


CSS = """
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
  const gd = document.getElementById(%(div)s);
  const FRAMES = %(frames)s;  // [time, status] per frame
  const STATUS = %(status)s;
  const clock = document.getElementById("clock");
  const items = Array.from(document.querySelectorAll("#events li"));
  const onFrame = function (k, t) { %(frame_js)s };
  function show(k) {
    k = Math.max(0, Math.min(FRAMES.length - 1, k | 0));
    const t = FRAMES[k][0], p = FRAMES[k][1];
    clock.textContent = "t = " + t.toFixed(2) + " s" + (p >= 0 ? "  ·  " + STATUS[p] : "");
    clock.dataset.frame = String(k);
    if (p >= 0) { document.body.dataset.phase = STATUS[p]; }
    let cur = null;
    items.forEach(function (li) {
      li.classList.remove("current");
      if (parseFloat(li.dataset.time) <= t + 1e-6 * Math.max(1, Math.abs(t))) { cur = li; }
    });
    if (cur) { cur.classList.add("current"); }
    onFrame(k, t);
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
  // the time steps are added once the first picture is on screen (two animation frames
  // later); then the page is ready: window.%(api)s appears, readyMs after navigation
  function painted() {
    return new Promise(function (r) {
      requestAnimationFrame(function () { requestAnimationFrame(r); });
    });
  }
  painted().then(function () {
    const block = document.getElementById("viewer-frames");
    return Plotly.addFrames(gd, JSON.parse(block.textContent));
  }).then(function () {
    performance.mark("tendrilsim-ready");
    window.%(api)s = {go: go, frames: FRAMES.length, readyMs: performance.now()};
    window.tendrilsimViewer = window.%(api)s;
    // page.html#t=12.5 opens at that time
    const m = /t=([0-9.eE+-]+)/.exec(window.location.hash);
    if (m) {
      const t = parseFloat(m[1]);
      let k = 0;
      FRAMES.forEach(function (f, q) { if (f[0] <= t + 1e-9) { k = q; } });
      go(k);
    }
  });
})();
"""


def plotly_js_name() -> str:
    """The file name plotly.js gets beside the pages (``plotly-VERSION.min.js``)."""
    import plotly

    return f"plotly-{plotly.__version__}.min.js"


def beside_is_current(folder: str | os.PathLike[str]) -> bool:
    """Whether ``folder`` holds this plotly's :func:`plotly_js_name`, byte for byte."""
    from plotly.offline import get_plotlyjs

    p = Path(folder) / plotly_js_name()
    try:
        return p.is_file() and p.read_bytes() == get_plotlyjs().encode("utf-8")
    except OSError:
        return False


def page_html(page: ViewerPage, *, plotly_js: str = "inline") -> str:
    """The page as a string; ``plotly_js`` is ``"inline"`` or ``"beside"`` (a ``<script src>``
    to :func:`plotly_js_name` in the page's folder)."""
    import plotly.io as pio

    if plotly_js not in PLOTLY_JS_MODES:
        raise ValueError(f"plotly_js: expected one of {PLOTLY_JS_MODES}, got {plotly_js!r}")
    from plotly.io.json import to_json_plotly

    include: bool | str = True if plotly_js == "inline" else plotly_js_name()
    # the frames go in a JSON block that the page adds after the first picture is drawn: the
    # scene is on screen (and rotates) before the browser has read every time step
    fig = page.figure.to_dict()
    frames_json = to_json_plotly(fig.pop("frames", []) or []).replace("</", "<\\/")
    div = pio.to_html(
        fig, full_html=False, include_plotlyjs=include, div_id=page.div_id,
        auto_play=False, config={"displaylogo": False, "responsive": True, "scrollZoom": True},
        default_height="100%", default_width="100%", validate=False,
    )  # fmt: skip
    times = np.asarray(page.times, dtype=float).reshape(-1)
    labels = list(page.status_labels)
    frames = [
        [round(float(t), 6), int(page.status[k]) if page.status else -1]
        for k, t in enumerate(times)
    ]
    rows = "\n".join(
        f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in page.summary
    )
    items = []
    for g in page.events:
        k = int(np.argmin(np.abs(times - g.time))) if times.size else 0
        items.append(
            f'<li data-time="{g.time:.9g}" data-frame="{k}"><b>{g.time:.2f} s</b> '
            f"{html.escape(g.text())}</li>"
        )
    more = ", ".join(f"{n} more {html.escape(lab)}" for lab, n in page.left_out.items())
    more_note = f'<p class="note">Not listed: {more}.</p>' if more else ""
    script = _JS % {
        "div": json.dumps(page.div_id),
        "frames": json.dumps(frames),
        "status": json.dumps(labels),
        "frame_js": page.frame_js,
        "api": page.api,
    }
    title = html.escape(page.title or "tendrilsim result")
    sub = f" · {html.escape(page.subtitle)}" if page.subtitle else ""
    events = (
        f'<ol id="events">{"".join(items)}</ol>{more_note}'
        '<p class="note">Click an event to go there.</p>'
        if items
        else '<ol id="events"></ol><p class="note">No events recorded.</p>'
    )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="tendrilsim">
<title>tendrilsim: {title}</title>
<style>{CSS}</style>
</head>
<body>
<header><h1>tendrilsim · {title}{sub}</h1><span id="clock">t = 0.00 s</span></header>
<main>
<aside>
<h2>Summary</h2>
<table>{rows}</table>
<h2>Events</h2>
{events}
{page.panels}
<p class="note">{page.note} Drag to rotate, scroll to zoom, double-click to reset. Lengths in
mm, equal scales on the three axes.</p>
</aside>
<div id="plot">{div}</div>
</main>
<script type="application/json" id="viewer-frames">{frames_json}</script>
<script>{script}</script>
</body>
</html>
"""


def write_page(
    text: str, path: str | os.PathLike[str], *, plotly_js: str = "inline", flag: str = ""
) -> Path:
    """Write a page (and with ``plotly_js="beside"`` plotly.js next to it), atomically together.

    plotly.js is written only if it is not there already with the same content; a file of that
    name that tendrilsim did not write is refused (:class:`~tendrilsim.errors.InputError`).
    """
    from tendrilsim import _io

    out = Path(path)
    if plotly_js == "inline":
        return _io.write_text(out, text, flag=flag)
    from plotly.offline import get_plotlyjs

    js_name = plotly_js_name()
    js = get_plotlyjs().encode("utf-8")
    same = beside_is_current(out.parent)
    names = [out.name] if same else [out.name, js_name]
    with _io.staged(out.parent, names, flag=flag) as st:
        st.file(out.name).write_text(text, encoding="utf-8")
        if not same:
            st.file(js_name).write_bytes(js)
    return out
