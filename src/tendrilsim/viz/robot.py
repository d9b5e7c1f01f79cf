"""Figures and the animation of a modular-robot run (:class:`tendrilsim.robot.RobotResult`).

- :func:`figure_robot_history`: every module's hinge angle and spring temperature against time,
  with the heating intervals.
- :func:`figure_robot_pose`: the chain at one instant, each module coloured by its temperature.
- :func:`animate_robot`: the run as GIF or MP4, modules coloured by temperature.
- :func:`render_robot`: all of them into a folder (``tendrilsim run ROBOT.toml --render``).

The tendril's figures, animation and viewer (:mod:`tendrilsim.viz`) read a tendril
:class:`~tendrilsim.result.Result`, whose sections are arcs without temperature; a robot's
modules are hinged rigid links with springs, so they have these views of their own.
matplotlib is imported when a view is drawn.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tendrilsim.viz import _style as C

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from tendrilsim.robot import RobotResult

__all__ = ["animate_robot", "figure_robot_history", "figure_robot_pose", "render_robot"]

_C0 = 273.15


def _temperature_norm(r: RobotResult) -> tuple[Any, Any]:
    from matplotlib import colormaps
    from matplotlib.colors import Normalize

    T = r.module_temperature() - _C0
    lo = float(np.min(T))
    hi = max(float(np.max(T)), lo + 30.0)
    return Normalize(lo, hi), colormaps["inferno"]


def figure_robot_history(r: RobotResult) -> Figure:
    """Hinge angles (deg) and hottest-spring temperatures (degC) of every module against time."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 6.5), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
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
    per_module = r.summary.get("per_module", [])
    if per_module:
        lim = math.degrees(per_module[0]["limit_angle"])
        for y in (lim, -lim):
            ax1.axhline(y, color="0.6", lw=0.6, ls=":")
    ax1.set_ylabel("hinge angle (deg)")
    ax2.set_ylabel("spring temperature (degC)")
    ax2.set_xlabel("time (s)")
    if len(moving) <= 12:
        ax1.legend(fontsize=7, ncol=2, loc="best")
    s = r.summary
    fig.suptitle(f"{s.get('scenario', 'robot')}: {s.get('outcome', '')}")
    return fig


def _support_patches(ax: Any, summary: dict[str, Any], sc_supports: list[dict[str, Any]]) -> None:
    from matplotlib.patches import Circle

    for sp in sc_supports:
        if sp.get("kind") == "cylinder" and abs(sp["axis"][1]) > 0.99:
            c = sp["center"]
            ax.add_patch(
                Circle((c[0] * C.MM, c[2] * C.MM), sp["radius"] * C.MM, color=C.SUPPORT, alpha=0.5)
            )


def figure_robot_pose(
    r: RobotResult, k: int = -1, supports: list[dict[str, Any]] | None = None
) -> Figure:
    """The chain at sample ``k`` in the x-z plane, each module coloured by its temperature.

    Parameters
    ----------
    r : RobotResult
    k : int
        Sample index (default the last).
    supports : list of dict, optional
        Shapes to draw (``summary["supports"]`` by default): cylinders whose axis is along y are
        drawn as their cross-section.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 6.5), layout="constrained")
    ax = fig.subplots()
    norm, cmap = _temperature_norm(r)
    _draw_chain(ax, r, k, norm, cmap)
    _support_patches(ax, r.summary, supports or r.summary.get("supports", []))
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    from matplotlib.cm import ScalarMappable

    fig.colorbar(ScalarMappable(norm, cmap), ax=ax, label="hottest spring of the module (degC)")
    ax.set_title(f"t = {r.time[k]:.2f} s")
    _fit(ax, r, supports or r.summary.get("supports", []))
    return fig


def _draw_chain(ax: Any, r: RobotResult, k: int, norm: Any, cmap: Any) -> list[Any]:
    pts = r.points_at(k) * C.MM
    Tm = r.module_temperature()[k] - _C0
    lines = []
    for j in range(r.n_modules):
        seg = pts[2 * j : 2 * j + 3]
        lw = max(2.0, 0.5 * r.module_width[j] * C.MM)
        (ln,) = ax.plot(seg[:, 0], seg[:, 2], color=cmap(norm(Tm[j])), lw=lw, solid_capstyle="butt")
        lines.append(ln)
        mk = ax.plot(seg[1, 0], seg[1, 2], "o", color="k", ms=2.5)[0]
        lines.append(mk)
        if r.touching[k, j]:
            lines.append(ax.plot(seg[0, 0], seg[0, 2], "s", color=C.CONTACT, ms=4)[0])
    return lines


def _fit(ax: Any, r: RobotResult, supports: list[dict[str, Any]]) -> None:
    P = np.concatenate([r.points_at(k) for k in (0, r.time.shape[0] - 1)]) * C.MM
    xs, zs = list(P[:, 0]), list(P[:, 2])
    for sp in supports:
        if sp.get("kind") == "cylinder" and abs(sp["axis"][1]) > 0.99:
            c, R = np.asarray(sp["center"]) * C.MM, sp["radius"] * C.MM
            xs += [c[0] - R, c[0] + R]
            zs += [c[2] - R, c[2] + R]
    pad = 0.05 * max(max(xs) - min(xs), max(zs) - min(zs), 1.0)
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(zs) - pad, max(zs) + pad)


def animate_robot(
    r: RobotResult, path: str | Path, *, fps: int = 15, duration: float = 8.0, dpi: int = 80
) -> Path:
    """Write the run as an animation (``.gif`` with Pillow, ``.mp4`` with imageio-ffmpeg).

    The chain is drawn in the x-z plane, each module coloured by its hottest spring; ``duration``
    seconds of video cover the whole run (samples picked evenly in time).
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
    fig = Figure(figsize=(6, 6), dpi=dpi, layout="constrained")
    ax = fig.subplots()
    norm, cmap = _temperature_norm(r)
    supports = r.summary.get("supports", [])
    fig.colorbar(ScalarMappable(norm, cmap), ax=ax, label="module temperature (degC)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    _support_patches(ax, r.summary, supports)
    _fit(ax, r, supports)
    drawn: list[Any] = []

    def update(q: int) -> list[Any]:
        nonlocal drawn
        for a in drawn:
            a.remove()
        drawn = _draw_chain(ax, r, int(idx[q]), norm, cmap)
        ax.set_title(f"t = {r.time[idx[q]]:6.2f} s")
        return drawn

    anim = animation.FuncAnimation(fig, update, frames=frames, blit=False)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.stem}.tmp{out.suffix}")
    if out.suffix.lower() == ".gif":
        anim.save(tmp, writer=animation.PillowWriter(fps=fps))
    else:
        import imageio_ffmpeg
        import matplotlib as mpl

        mpl.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
        anim.save(tmp, writer=animation.FFMpegWriter(fps=fps))
    tmp.replace(out)
    return out


def render_robot(r: RobotResult, folder: str | Path, *, animation: bool = False) -> list[Path]:
    """Write the history and the final pose (and, with ``animation``, a GIF) into ``folder``."""
    d = Path(folder)
    d.mkdir(parents=True, exist_ok=True)
    written = []
    for name, fig in (
        ("robot_history.png", figure_robot_history(r)),
        ("robot_pose.png", figure_robot_pose(r)),
    ):
        p = d / name
        tmp = d / f".{name}.tmp.png"
        fig.savefig(tmp, dpi=110)
        tmp.replace(p)
        written.append(p)
    if animation:
        written.append(animate_robot(r, d / "robot.gif"))
    return written
