"""Animation of a whole run, with its time and phase, encoded to MP4 or GIF.

Frames are drawn by matplotlib (Agg) into one figure whose static parts (supports, cone, axes)
stay; only the tendril, the tip's trail, the contacts and the clock change. They are piped to
the ffmpeg binary shipped by the ``imageio-ffmpeg`` package (no system ffmpeg needed).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from tendrilsim._typing import Axes3D
from tendrilsim.result import Result
from tendrilsim.viz import _scene as S
from tendrilsim.viz import _style as C

__all__ = ["animate", "render_frame"]

#: called as ``progress(done, total)`` after each frame
FrameProgress = Callable[[int, int], None]


class _Animator:
    """One figure, redrawn at each time."""

    def __init__(
        self,
        result: Result,
        size: tuple[int, int] = (960, 720),
        dpi: float = 100.0,
        elev: float | None = None,
        azim: float | None = None,
    ) -> None:
        from tendrilsim.viz._figures import Scene3D, _mpl

        _mpl()
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        w, h = (int(v) for v in size)
        self.fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        self.r = result
        supports = S.supports_of(result)
        self.scene = Scene3D(
            result, supports, elev=elev, azim=azim,
            bounds=S.scene_bounds(result, supports, cone=True),
        )  # fmt: skip
        self.ax = cast("Axes3D", self.fig.add_axes((0.0, 0.1, 1.0, 0.82), projection="3d"))
        self.scene.setup(self.ax)
        lo, hi = self.scene.lo, self.scene.hi
        self.ax.set_box_aspect(tuple(float(v) for v in (hi - lo)), zoom=1.15)
        self.scene.draw_cone(self.ax)
        self.scene.draw_supports(self.ax)
        self.title = self.fig.text(
            0.5, 0.965, "", ha="center", va="top", fontsize=13, fontweight="bold"
        )
        self.sub = self.fig.text(0.5, 0.925, "", ha="center", va="top", fontsize=9, color="0.3")
        self._timeline()
        self._dynamic: list[Any] = []
        self.tips_t, self.tips, _ = _tip_samples(result)
        contacts = [e for e in result.events if e.kind in ("contact", "coil_contact")]
        self.contact_t = np.array([e.time for e in contacts])
        self.contact_p = np.array([e.point for e in contacts]).reshape(-1, 3)
        self.wire_lw = 4.0
        self.canvas.draw()
        self.wire_lw = self._wire_linewidth()

    def _timeline(self) -> None:
        r = self.r
        from tendrilsim.viz._figures import _phase_spans

        tl = self.fig.add_axes((0.08, 0.055, 0.84, 0.035))
        t0, t1 = float(r.time[0]), float(r.time[-1])
        for a, b, p in _phase_spans(r.time, r.phase):
            tl.axvspan(a, max(b, a + 1e-9 * (t1 - t0 + 1)), color=C.PHASE_COLORS[p], alpha=0.8)
            if b - a > 0.08 * (t1 - t0):
                tl.text(
                    0.5 * (a + b), 0.5, S.PHASE_LABELS[p], ha="center", va="center",
                    fontsize=8, color="white", fontweight="bold",
                )  # fmt: skip
        fc = r.summary.get("first_contact")
        if fc:
            tl.plot([fc["time"]], [0.5], "*", color=C.FIRST_TOUCH, mec="k", mew=0.5, ms=11)
        tl.set_xlim(t0, t1)
        tl.set_ylim(0, 1)
        tl.set_yticks([])
        tl.tick_params(labelsize=8)
        tl.set_xlabel("time (s)", fontsize=8, labelpad=1)
        self.cursor = tl.axvline(t0, color="k", lw=2.0)

    def _wire_linewidth(self) -> float:
        """Line width (points) that matches the FC wire diameter on screen."""
        f = self.r.summary.get("free_coiling") or {}
        d = f.get("wire_diameter")
        if not d:
            return 4.0
        from mpl_toolkits.mplot3d import proj3d

        v = self.scene.view
        e = np.cross([0.0, 0.0, 1.0], v)
        e = e / max(float(np.linalg.norm(e)), 1e-12)
        c = 0.5 * (self.scene.lo + self.scene.hi) * C.MM
        q = c + e * 10.0  # 10 mm apart on screen
        M = self.ax.get_proj()
        xs, ys, _ = proj3d.proj_transform(
            np.array([c[0], q[0]]), np.array([c[1], q[1]]), np.array([c[2], q[2]]), M
        )
        px = self.ax.transData.transform(np.column_stack([xs, ys]))
        px_per_mm = float(np.linalg.norm(px[1] - px[0])) / 10.0
        return max(1.5, float(d) * C.MM * px_per_mm * 72.0 / self.fig.dpi)

    def frame(self, t: float) -> NDArray[np.uint8]:
        """The picture at time ``t`` as an (H, W, 3) uint8 array."""
        for a in self._dynamic:
            a.remove()
        self._dynamic = []
        ax, sc, r = self.ax, self.scene, self.r
        before = set(ax.get_children())
        shape = S.tendril_shape(r, t, sc.supports, spring_points=241)
        if shape.spring:
            half = shape.fc.shape[0] // 2
            sc.line(ax, shape.fc[: half + 1], C.SPRING, lw=self.wire_lw)
            sc.line(ax, shape.fc[half:], C.SPRING_2, lw=self.wire_lw)
        else:
            sc.line(ax, shape.fc, C.TENDRIL, lw=2.4)
        sc.line(ax, shape.gc, C.TENDRIL, lw=2.4)
        k = int(np.searchsorted(self.tips_t, t, side="right"))
        if k >= 2:
            sc.line(ax, self.tips[:k], C.TIP, lw=1.0, ls=":")
        hit = self.contact_p[self.contact_t <= t]
        if hit.shape[0]:
            sc.point(ax, hit, C.CONTACT, marker="o", size=10.0)
        fc = r.summary.get("first_contact")
        if fc and t >= fc["time"]:
            sc.point(ax, fc["point"], C.FIRST_TOUCH, marker="*", size=150.0)
        sc.stem_marker(ax, shape.stem)
        self._dynamic = [a for a in ax.get_children() if a not in before]
        phase = S.PHASE_LABELS[shape.phase]
        self.title.set_text(f"t = {t:7.2f} s    {phase}")
        self.sub.set_text(
            f"{r.summary.get('scenario', '')}: outcome {r.outcome}"
            + (", FC part coiled into a perverted spring" if shape.spring else "")
        )
        self.title.set_color(C.PHASE_COLORS[shape.phase])
        self.cursor.set_xdata([t, t])
        self.canvas.draw()
        buf = np.asarray(self.canvas.buffer_rgba())
        return np.ascontiguousarray(buf[..., :3])


def _tip_samples(result: Result, n: int = 800) -> tuple[Any, Any, Any]:
    from tendrilsim.viz._figures import _tip_path

    return _tip_path(result, n)


def render_frame(
    result: Result,
    t: float,
    *,
    size: tuple[int, int] = (960, 720),
    dpi: float = 100.0,
    elev: float | None = None,
    azim: float | None = None,
) -> NDArray[np.uint8]:
    """One frame of the animation at time ``t`` (s): an (H, W, 3) uint8 RGB array."""
    return _Animator(result, size, dpi, elev, azim).frame(float(t))


def _even(size: tuple[int, int], block: int) -> tuple[int, int]:
    w, h = size
    return (w + (-w) % block, h + (-h) % block)


def animate(
    result: Result,
    path: str | os.PathLike[str],
    *,
    fps: float = 30.0,
    duration: float = 10.0,
    size: tuple[int, int] = (960, 720),
    dpi: float = 100.0,
    elev: float | None = None,
    azim: float | None = None,
    progress: FrameProgress | None = None,
) -> Path:
    """Write an animation of the whole run to ``path`` (``.mp4`` or ``.gif``).

    The run's time maps linearly onto ``duration`` seconds of video at ``fps`` frames per
    second; each frame shows the time and the phase, a timeline with the phases, the tendril
    (the FC part as a perverted spring during free coiling), the tip's trail and the contacts.

    Parameters
    ----------
    result : Result
    path : path-like
        Output file; its suffix chooses the format (``.mp4``: H.264; ``.gif``).
    fps : float
        Frames per second, > 0.
    duration : float
        Length of the video in seconds, > 0 (at least one frame).
    size : (int, int)
        Width and height in pixels (rounded up to a multiple of 16 for MP4, 2 for GIF).
    dpi : float
        Text and line scale.
    elev, azim : float, optional
        View angles, degrees.
    progress : callable, optional
        ``progress(done, total)`` after each frame.

    Returns
    -------
    Path
        The file written. On failure (or Ctrl-C) no partial file is left at ``path``.

    Raises
    ------
    ValueError
        For an unknown suffix, or non-positive ``fps`` or ``duration``.
    """
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise ValueError(f"animation file must end in .mp4 or .gif, got {str(out)!r}")
    if not (fps > 0 and math.isfinite(fps)):
        raise ValueError(f"fps must be > 0, got {fps!r}")
    if not (duration > 0 and math.isfinite(duration)):
        raise ValueError(f"duration must be > 0 s, got {duration!r}")
    try:
        import imageio_ffmpeg
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("animations need imageio-ffmpeg: pip install 'tendrilsim[viz]'") from exc
    n = max(1, round(fps * duration))
    block = 16 if suffix == ".mp4" else 2
    size = _even(size, block)
    anim = _Animator(result, size, dpi, elev, azim)
    times = S.frame_times(result, n)
    if suffix == ".mp4":
        kw: dict[str, Any] = {"codec": "libx264", "quality": 7, "macro_block_size": 16}
        kw["output_params"] = ["-movflags", "+faststart"]
    else:
        kw = {
            "codec": "gif",
            "pix_fmt_out": "pal8",
            "quality": None,
            "macro_block_size": 1,
            "output_params": [
                "-filter_complex",
                "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer",
                "-loop",
                "0",
            ],
        }
    from tendrilsim import _io

    with _io.staged(out.parent, [out.name]) as st:
        tmp = st.file(out.name)
        writer = imageio_ffmpeg.write_frames(
            str(tmp), size, fps=fps, ffmpeg_log_level="error", **kw
        )
        try:
            writer.send(None)
            for i, t in enumerate(times):
                img = anim.frame(float(t))
                if img.shape[1] != size[0] or img.shape[0] != size[1]:
                    img = _fit(img, size)
                writer.send(img.tobytes())
                if progress is not None:
                    progress(i + 1, n)
        finally:
            writer.close()
    return out


def _fit(img: NDArray[np.uint8], size: tuple[int, int]) -> NDArray[np.uint8]:
    """Pad (white) or crop an image to ``size`` (width, height)."""
    w, h = size
    out = np.full((h, w, 3), 255, dtype=np.uint8)
    hh, ww = min(h, img.shape[0]), min(w, img.shape[1])
    out[:hh, :ww] = img[:hh, :ww]
    return out


def save_animation(anim: Any, out: Path, fps: int, progress: FrameProgress | None = None) -> Path:
    """Write a matplotlib ``FuncAnimation`` to ``out`` (.gif by Pillow, .mp4 by the ffmpeg that
    imageio-ffmpeg ships), staged by :mod:`tendrilsim._io`: the file appears whole or not at all.
    The robot's and the climber's animations use it; ``progress(done, total)`` after each frame.
    """
    from matplotlib import animation

    from tendrilsim import _io

    def step(i: int, n: int) -> None:
        if progress is not None:
            progress(i + 1, n)

    def write(tmp: Path) -> None:
        if out.suffix.lower() == ".gif":
            anim.save(tmp, writer=animation.PillowWriter(fps=fps), progress_callback=step)
        else:
            import imageio_ffmpeg
            import matplotlib as mpl

            mpl.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
            anim.save(tmp, writer=animation.FFMpegWriter(fps=fps), progress_callback=step)

    return _io.write_with(out, write)
