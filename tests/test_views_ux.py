"""What a user meets in the views: progress bars only on a terminal, one viewer core (grouped
events, fixed axes, plotly.js beside the pages), a robot run with many events through every view,
robot figures with the post in every view and bodies at their width, animations of the size asked
for, a heat scale that no support's colour is on, and the MJCF camera on the chain."""

from __future__ import annotations

import io
import math
import os
import pty
import re
import select
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tendrilsim.cli import main

pytest.importorskip("plotly")
pytest.importorskip("matplotlib")

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"

#: two modules of the paper's default geometry by a post (as tests/test_robot_views.py)
ROBOT = """
name = "two modules by a post"
[robot]
modules = 2
tail = "1 s"
control_period = "100 ms"
[robot.controller]
name = "timer"
on_time = "10 s"
[circumnutation]
mode = "2d"
cone_angle = "5 deg"
period = "60 s"
start_azimuth = "180 deg"
[[support]]
kind = "cylinder"
center = ["-17.5 mm", "0 mm", "15 mm"]
axis = [0, 1, 0]
radius = "5 mm"
"""


@pytest.fixture(scope="module")
def robot_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("robot")
    f = d / "robot.toml"
    f.write_text(ROBOT)
    out = d / "run"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    return out


# -------------------------------------------------------------------------------------------------
# the viewer core
def test_identical_events_at_one_time_are_one_line_and_a_kind_is_capped():
    from tendrilsim.viz._viewer_core import group_events

    # twenty switches pressed at 6.87 s on modules 2..21, one 10 ms later (another line)
    ev = [(6.87, "switch pressed", m) for m in range(2, 22)]
    ev += [(6.88, "switch pressed", 22), (0.0, "start of the search", -1)]
    groups, left = group_events(ev, window=5e-3)
    assert [g.text() for g in groups] == [
        "start of the search",
        "switch pressed ×20, modules 2-21",
        "switch pressed, module 22",
    ]
    assert left == {}
    # 50 heating events at 50 times: 40 lines kept, 10 events counted
    groups, left = group_events([(0.1 * k, "heating on", 3) for k in range(50)], per_kind=40)
    assert len(groups) == 40 and left == {"heating on": 10}
    assert groups[0].text() == "heating on, module 3"


def test_scene_axes_hold_the_box_with_equal_scales():
    from tendrilsim.viz._viewer_core import scene_layout

    sc = scene_layout([0.0, -10.0, 0.0], [400.0, 10.0, 200.0], (1, -1, 0.5), fill=1.0)
    assert sc["xaxis"]["range"] == [0.0, 400.0] and sc["yaxis"]["range"] == [-10.0, 10.0]
    # aspect ratios are the spans over the largest: 400 : 20 : 200
    r = sc["aspectratio"]
    assert (r["x"], r["y"], r["z"]) == pytest.approx((1.0, 0.05, 0.5))
    assert sc["yaxis"]["nticks"] == 3 and sc["xaxis"]["nticks"] == 8  # a short axis: few ticks
    assert sc["camera"]["projection"]["type"] == "orthographic"


def _lab(rgb: np.ndarray) -> np.ndarray:
    """sRGB (0..1) -> CIELAB (D65), by the formulas of IEC 61966-2-1 and CIE 15:2004."""
    lin = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    M = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
    xyz = lin @ M.T / np.array([0.95047, 1.0, 1.08883])
    d = 6.0 / 29.0
    f = np.where(xyz > d**3, np.cbrt(xyz), xyz / (3 * d**2) + 4.0 / 29.0)
    return np.stack(
        [116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1
    )


def _closest(scale: list[list[object]], colour: str) -> float:
    """Smallest CIE76 colour difference between a plotly colour scale (linear in sRGB, as
    plotly.js interpolates it) and one colour."""
    from matplotlib.colors import to_rgb

    stops = np.array([float(p) for p, _ in scale])
    rgb = np.array([to_rgb(str(c)) for _, c in scale])
    x = np.linspace(0.0, 1.0, 501)
    line = np.stack([np.interp(x, stops, rgb[:, i]) for i in range(3)], axis=1)
    return float(np.min(np.linalg.norm(_lab(line) - _lab(np.array(to_rgb(colour))), axis=1)))


def test_the_heat_scale_is_far_from_the_supports_obstacles_and_contacts():
    from tendrilsim.viz import _style as C

    # a difference of about 2.3 is just noticeable; 40 is another colour altogether
    for colour in (C.SUPPORT, C.OBSTACLE, C.CONTACT):
        assert _closest(C.HEAT, colour) > 40.0, colour
    # the scale it replaces went through the wood's colour (modules at 40 degC looked like it)
    old = [[0.0, "#7a9cc6"], [0.35, "#c9b27c"], [0.65, "#f08a24"], [1.0, "#c0142c"]]
    assert _closest(old, C.SUPPORT) < 25.0 and _closest(old, C.OBSTACLE) < 15.0


def test_plotly_js_beside_is_written_once_and_a_foreign_file_is_refused(robot_run: Path, tmp_path):
    from tendrilsim.viz._viewer_core import plotly_js_name

    d = tmp_path / "pages"
    a, b = d / "a.html", d / "b.html"
    args = ["view", str(robot_run), "--frames", "4", "--plotly-js", "beside", "--quiet"]
    assert main([*args, "-o", str(a)]) == 0
    js = d / plotly_js_name()
    first = js.stat().st_mtime_ns
    assert main([*args, "-o", str(b)]) == 0
    assert js.stat().st_mtime_ns == first  # the same plotly.js: not written again
    for page in (a, b):
        text = page.read_text(encoding="utf-8")
        assert re.search(rf'<script[^>]* src="{re.escape(plotly_js_name())}"', text)
        assert "plotly.js v" not in text
    inline = tmp_path / "inline.html"
    assert main(["view", str(robot_run), "--frames", "4", "-o", str(inline), "--quiet"]) == 0
    assert inline.stat().st_size > a.stat().st_size + 3_000_000  # plotly.js is 4.7 MB
    # a file of that name that tendrilsim did not write is not overwritten, before any work
    e = tmp_path / "other"
    e.mkdir()
    (e / plotly_js_name()).write_text("// someone else's\n")
    assert main([*args, "-o", str(e / "c.html")]) == 2
    assert not (e / "c.html").exists()
    assert (e / plotly_js_name()).read_text() == "// someone else's\n"


# -------------------------------------------------------------------------------------------------
# a robot run with more than 100 events
def _many_events(r):
    ev = [{"time": 0.0, "kind": "start", "module": -1}]
    ev += [{"time": 0.5, "kind": "switch", "module": j % 2, "side": 1} for j in range(60)]
    ev += [{"time": 0.1 * k, "kind": "heat", "module": 1, "side": 1} for k in range(80)]
    r.summary["events"] = ev
    return ev


def test_a_robot_run_with_many_events_keeps_them_and_every_view_draws(robot_run, tmp_path):
    from tendrilsim.robot import load_robot_result
    from tendrilsim.viz.robot import robot_events, robot_viewer_html

    r = load_robot_result(robot_run)
    ev = _many_events(r)
    r.save(tmp_path / "many")
    import json

    on_disk = json.loads((tmp_path / "many" / "summary.json").read_text())
    assert on_disk["events"]["stored_in"] == "result.npz" and on_disk["events"]["count"] == 141
    back = load_robot_result(tmp_path / "many")
    assert back.summary["events"] == ev and robot_events(back) == ev
    page = robot_viewer_html(back, frames=5)
    # the 60 switches at 0.5 s are one line; 80 heating events: 40 lines and a count
    assert "switch pressed (side +1) ×60, modules 0-1" in page
    assert page.count("heating on (side +1), module 1</li>") == 40
    assert "Not listed: 40 more heating on (side +1)." in page
    out = tmp_path / "v.html"
    assert main(["view", str(tmp_path / "many"), "-o", str(out), "--frames", "5", "--quiet"]) == 0
    figs = tmp_path / "figs"
    assert main(["render", str(tmp_path / "many"), "-o", str(figs), "--dpi", "30", "--quiet"]) == 0


def test_a_result_whose_events_pointer_leads_nowhere_still_views(robot_run, tmp_path):
    """Results written before the events went into result.npz hold a pointer to arrays that
    the file does not have: the viewer says so instead of failing."""
    from tendrilsim.robot import load_robot_result
    from tendrilsim.viz.robot import robot_viewer_html

    r = load_robot_result(robot_run)
    r.summary["events"] = {
        "stored_in": "result.npz",
        "arrays": "event_time, event_kind, event_section, event_point, event_support",
        "count": 141,
    }
    page = robot_viewer_html(r, frames=4)
    assert "written without its events" in page and "No events recorded." in page


# -------------------------------------------------------------------------------------------------
# robot figures
def _robot_3d(tmp_path: Path) -> Path:
    """A 3D chain beside a vertical post (the post is seen from the side in the x-z view)."""
    text = (ROOT / "examples" / "robot_3d.toml").read_text()
    f = tmp_path / "r3d.toml"
    f.write_text(text)
    out = tmp_path / "r3d"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    return out


def test_robot_pose_draws_the_post_in_every_view_and_modules_at_their_width(tmp_path):
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Circle, Polygon

    from tendrilsim.robot import load_robot_result
    from tendrilsim.viz.robot import figure_robot_pose

    r = load_robot_result(_robot_3d(tmp_path))
    (post,) = r.summary["supports"]
    assert post["kind"] == "cylinder" and abs(post["axis"][2]) > 0.99  # upright
    c, R = np.asarray(post["center"]) * 1e3, post["radius"] * 1e3
    fig = figure_robot_pose(r, 0)
    top, side = (a for a in fig.axes if a.get_title())
    assert top.get_title() == "top (x-y)" and side.get_title() == "side (x-z)"
    # from the top the post is its cross-section; from the side a band x in c +- R
    (circle,) = [p for p in top.patches if isinstance(p, Circle)]
    assert circle.center == pytest.approx((c[0], c[1])) and circle.radius == pytest.approx(R)
    (band,) = [p for p in side.patches if isinstance(p, Polygon)]
    xs = band.get_xy()[:, 0]
    assert (xs.min(), xs.max()) == pytest.approx((c[0] - R, c[0] + R))
    lo, hi = side.get_xlim()
    assert lo <= c[0] - R and c[0] + R <= hi  # and the view shows it
    # each link is a box of square cross-section w x w (THICKNESS_RATIO 1): seen from any side
    # its silhouette is at least w and at most w sqrt(2) across (not a line of a few points)
    w = r.module_width[0] * 1e3
    (links,) = [k for k in side.collections if isinstance(k, PolyCollection)]
    angles = np.radians(np.arange(0.0, 180.0, 0.25))
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    for P in links.get_paths():
        across = float(np.min(np.ptp(P.vertices @ dirs.T, axis=0)))
        assert w * (1 - 1e-3) <= across <= w * math.sqrt(2) * (1 + 1e-3)
    # every label is inside the canvas (laid out and drawn as savefig does)
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()
    W, H = fig.canvas.get_width_height()
    for ax in (top, side):
        for label in (ax.xaxis.label, ax.yaxis.label, ax.title):
            bb = label.get_window_extent()
            assert bb.x0 >= 0 and bb.y0 >= 0 and bb.x1 <= W and bb.y1 <= H, label.get_text()


def test_cold_springs_are_one_colour_without_a_scale_and_keys_explain_the_marks(robot_run):
    from tendrilsim.robot import load_robot_result
    from tendrilsim.viz.robot import _cold, figure_robot_history, figure_robot_pose

    r = load_robot_result(robot_run)
    # the second half of the run with a spring heated 30 K and half transformed (austenite)
    half = r.time.size // 2
    r.temperature[half:, 0] += 30.0
    r.martensite[half:, 0] = 0.5
    r.current[half:, 0] = 2.0
    cold = [k for k in range(r.time.size) if _cold(r, k)]
    hot = [k for k in range(r.time.size) if not _cold(r, k)]
    assert cold == list(range(half)) and hot == list(range(half, r.time.size))

    def colorbars(fig):
        return [a for a in fig.axes if a.get_label() == "<colorbar>"]

    assert colorbars(figure_robot_pose(r, cold[0])) == []
    fig = figure_robot_pose(r, hot[-1])
    assert [a.get_ylabel() for a in colorbars(fig)] == ["hottest spring (degC)"]
    keys = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert "switch pressed (touching a support)" in keys and "hinge" in keys
    assert any(k.startswith("module at its width") for k in keys) and "support" in keys
    h = figure_robot_history(r)
    assert [a.get_ylabel() for a in colorbars(h)] == ["module (0: at the base)"]
    # the kinematic engine's balances are steps, not ramps between samples
    assert r.summary["engine"] == "kinematic"
    assert {ln.get_drawstyle() for ln in h.axes[0].get_lines() if len(ln.get_xdata()) > 2} == {
        "steps-post"
    }
    texts = [t.get_text() for ax in h.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    lim = math.degrees(r.summary["per_module"][0]["limit_angle"])
    assert f"hinge stop ±{lim:.3g} deg" in texts and "a spring is heated (shaded)" in texts


def test_animations_have_the_size_asked_for(robot_run, tmp_path):
    from PIL import Image

    gif = tmp_path / "r.gif"
    args = ["render", str(robot_run), "--animate", str(gif), "--fps", "2", "--duration", "1 s"]
    assert main([*args, "--size", "320x240", "--quiet"]) == 0
    assert Image.open(gif).size == (320, 240)
    assert main([*args[:3], str(tmp_path / "x.gif"), *args[4:], "--size", "9x9"]) == 2


# -------------------------------------------------------------------------------------------------
# progress: a bar on a terminal, nothing otherwise
def _run_on_pty(cmd: list[str], timeout: float = 300.0) -> tuple[int, str]:
    """Run ``cmd`` with stderr on a pseudo-terminal (stdout a pipe); return (code, stderr)."""
    master, slave = pty.openpty()
    env = {**os.environ, "PYTHONPATH": str(SRC), "MPLBACKEND": "Agg", "COLUMNS": "100"}
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=slave, env=env)
    os.close(slave)
    out = io.BytesIO()
    while True:
        ready, _, _ = select.select([master], [], [], timeout)
        if not ready:
            p.kill()
            raise AssertionError(f"{cmd}: no output for {timeout} s")
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        out.write(chunk)
    os.close(master)
    return p.wait(timeout=timeout), out.getvalue().decode("utf-8", "replace")


def test_a_progress_bar_on_a_terminal_and_none_in_a_pipe_or_with_quiet(robot_run, tmp_path):
    py = [sys.executable, "-m", "tendrilsim", "render", str(robot_run), "--fps", "8"]
    cmd = [*py, "--duration", "1 s", "--size", "480x360"]
    code, err = _run_on_pty([*cmd, "--animate", str(tmp_path / "a.gif")])
    assert code == 0, err
    # tqdm's bar: the label, the count of frames and the whole of it at the end
    assert re.search(r"encoding: 100%\|[^|]*\| 8/8", err), err
    code, err = _run_on_pty([*cmd, "--animate", str(tmp_path / "b.gif"), "--quiet"])
    assert code == 0 and err == "", err
    env = {**os.environ, "PYTHONPATH": str(SRC), "MPLBACKEND": "Agg"}
    piped = subprocess.run([*cmd, "--animate", str(tmp_path / "c.gif")], env=env,
                           capture_output=True, text=True, timeout=300)  # fmt: skip
    assert piped.returncode == 0 and piped.stderr == "", piped.stderr


def test_the_progress_bar_draws_fractions_and_counts_only_on_a_terminal(monkeypatch):
    from tendrilsim._cli._progress import ProgressBar

    master, slave = pty.openpty()
    term = os.fdopen(slave, "w", buffering=1)
    try:
        monkeypatch.setattr(sys, "stderr", term)
        with ProgressBar("run", True) as bar:
            for f in (0.0, 0.25, 0.5, 1.0):
                bar.fraction("coiling", f)
        with ProgressBar("viewer", True, unit="frames") as count:
            for k in range(1, 6):
                count(k, 5)
        with ProgressBar("quiet", False) as off:  # --quiet
            off(1, 2)
        term.flush()
        text = os.read(master, 65536).decode()
    finally:
        term.close()
        os.close(master)
    assert "coiling" in text and "100.0 %" in text
    assert re.search(r"viewer: 100%\|[^|]*\| 5/5", text) and "quiet" not in text
    # not a terminal: nothing
    buf = io.StringIO()
    monkeypatch.setattr(sys, "stderr", buf)
    bar = ProgressBar("run", True)
    bar.fraction("search", 0.5)
    bar(1, 2)
    bar.close()
    assert buf.getvalue() == ""


# -------------------------------------------------------------------------------------------------
def test_the_mjcf_camera_frames_the_chain_not_the_pole(robot_run, tmp_path):
    pytest.importorskip("mujoco")
    import xml.etree.ElementTree as ET

    from tendrilsim.robot import load_robot_result

    xml = tmp_path / "r.xml"
    assert main(["export", str(robot_run), "-o", str(xml), "--at", "final", "--quiet"]) == 0
    root = ET.parse(xml).getroot()
    st, gl = root.find("statistic"), root.find("visual/global")
    assert st is not None and gl is not None
    r = load_robot_result(robot_run)
    P = r.points_at(-1)
    w = float(r.module_width.max())
    lo, hi = P.min(axis=0) - w, P.max(axis=0) + w
    center = np.array([float(v) for v in st.get("center", "").split()])
    assert np.allclose(center, 0.5 * (lo + hi), atol=1e-9)
    assert float(st.get("extent", "nan")) == pytest.approx(float(np.max(hi - lo)), rel=1e-9)
    # square to the chain's x-z plane: looking along y (MuJoCo's azimuth 90 deg), from above
    assert float(gl.get("azimuth", "nan")) == pytest.approx(90.0)
    assert float(gl.get("elevation", "nan")) < 0.0
