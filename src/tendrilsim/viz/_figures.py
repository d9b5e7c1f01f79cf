"""Static figures of a result, like the paper's Fig. 8 (a-f) and Fig. 9 (a-b).

Every function takes a :class:`~tendrilsim.result.Result` and returns a
:class:`matplotlib.figure.Figure` (not managed by pyplot: no window opens, nothing leaks in a
loop). Lengths are drawn in millimetres with equal axis scales and an orthographic projection;
supports are shaded solids, and the parts of the tendril behind a support are drawn faded, under
the solid, so that coils read as coils.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim._typing import Axes, Axes3D, Figure
from tendrilsim.result import Result
from tendrilsim.shapes import SHAPES
from tendrilsim.viz import _scene as S
from tendrilsim.viz import _style as C

__all__ = [
    "FIGURES",
    "available_figures",
    "figure_circumnutation",
    "figure_coiling",
    "figure_free_coiling",
    "figure_joint_angles",
    "figure_touch",
    "figure_trajectory",
    "plot",
    "save_figures",
]

F64 = NDArray[np.float64]

# z-order layers (computed_zorder is off: artists are drawn in this order)
Z_CONE, Z_HIDDEN, Z_SOLID, Z_LINE, Z_MARK = 1.0, 2.0, 3.0, 4.0, 5.0


def _mpl() -> Any:
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "tendrilsim's figures need matplotlib: pip install 'tendrilsim[viz]'"
        ) from exc
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3d projection)

    return matplotlib


def _new_figure(width: float, height: float) -> Figure:
    _mpl()
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    return fig


# -------------------------------------------------------------------------------------------------
class Scene3D:
    """Draws a result's 3D scene into matplotlib axes: supports, tendril, cone, markers.

    Parameters
    ----------
    result : Result
    supports : list of SupportGeometry, optional
        Default: the result's (:func:`tendrilsim.viz._scene.supports_of`).
    elev, azim : float, optional
        View angles in degrees; by default a side view across the stem-support line.
    bounds : tuple of array, optional
        ``(lo, hi)`` in metres; default :func:`tendrilsim.viz._scene.scene_bounds` of ``focus``.
    focus : array-like, shape (m, 3), optional
        Points (m) the view must hold; default: the whole run.
    """

    def __init__(
        self,
        result: Result,
        supports: list[S.SupportGeometry] | None = None,
        elev: float | None = None,
        azim: float | None = None,
        bounds: tuple[F64, F64] | None = None,
        focus: Any = None,
    ) -> None:
        self.r = result
        self.supports = S.supports_of(result) if supports is None else supports
        if bounds is None:
            bounds = S.scene_bounds(result, self.supports, points=focus)
        self.lo, self.hi = bounds
        self.elev = 18.0 if elev is None else float(elev)
        self.azim = self._default_azim() if azim is None else float(azim)
        self.view = S.view_direction(self.elev, self.azim)

    def _default_azim(self) -> float:
        stem = self.r.stem_position[0]
        target = None
        for s in self.supports:
            if s.role == "support" and s.kind != "plane":
                target = s.center
                break
        if target is None:
            target = self.r.tip_position[-1]
        d = np.asarray(target) - stem
        beta = math.degrees(math.atan2(d[1], d[0])) if np.hypot(d[0], d[1]) > 0 else 0.0
        return beta - 105.0

    # ---------------------------------------------------------------------------------------------
    def setup(self, ax: Axes3D, title: str | None = None) -> None:
        """Equal scales in mm, orthographic view, labels."""
        lo, hi = self.lo * C.MM, self.hi * C.MM
        ax.set_proj_type("ortho")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(float(v) for v in (hi - lo)), zoom=0.9)
        ax.view_init(elev=self.elev, azim=self.azim)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_zlabel("z (mm)")
        ax.computed_zorder = False
        from matplotlib.ticker import MaxNLocator

        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(5))
            axis.set_pane_color((0.97, 0.97, 0.97, 1.0))
            axis._axinfo["grid"]["color"] = (0.85, 0.85, 0.85, 1.0)
        ax.tick_params(labelsize=8)
        if title:
            ax.set_title(title, fontsize=11, fontweight="bold")

    def supports_legend(self) -> list[Any]:
        """Legend proxies of the supports."""
        from matplotlib.patches import Patch

        return [
            Patch(color=C.SUPPORT if s.role == "support" else C.OBSTACLE, alpha=0.7, label=s.label)
            for s in self.supports
        ]

    def draw_supports(self, ax: Axes3D, alpha: float = 0.45) -> None:
        """The supports and obstacles as shaded solids, clipped to the scene box."""
        from matplotlib.colors import LightSource

        ls = LightSource(azdeg=self.azim + 60.0, altdeg=45.0)
        for s in self.supports:
            color = C.SUPPORT if s.role == "support" else C.OBSTACLE
            mesh = S.support_surface(s, self.lo, self.hi, 64)
            if mesh is None:
                continue
            X, Y, Z = mesh
            if not SHAPES[s.kind].bounded:
                alpha = min(alpha, 0.25)
            for cap in S.support_caps(s, self.lo, self.hi):
                from mpl_toolkits.mplot3d.art3d import Poly3DCollection

                ax.add_collection3d(
                    Poly3DCollection(
                        [cap * C.MM], color=color, alpha=alpha, zorder=Z_SOLID, linewidth=0
                    )
                )
            ax.plot_surface(
                X * C.MM, Y * C.MM, Z * C.MM, color=color, alpha=alpha, shade=True,
                lightsource=ls, linewidth=0, antialiased=True, zorder=Z_SOLID,
                rstride=1, cstride=1,
            )  # fmt: skip

    def draw_cone(self, ax: Axes3D) -> None:
        """The circumnutation cone (3D) or fan (2D), translucent, with its rim and axis."""
        mesh = S.cone_mesh(self.r)
        if mesh is None:
            return
        X, Y, Z = mesh
        ax.plot_surface(
            X * C.MM, Y * C.MM, Z * C.MM, color=C.CONE, alpha=0.10, shade=False, linewidth=0,
            zorder=Z_CONE, rstride=1, cstride=1,
        )  # fmt: skip
        ax.plot(
            X[-1] * C.MM, Y[-1] * C.MM, Z[-1] * C.MM, color=C.CONE, lw=0.8, ls="--",
            zorder=Z_CONE,
        )  # fmt: skip
        apex = self.r.stem_position[0] * C.MM
        L = float(self.r.summary.get("length", 0.0)) * C.MM
        ax.plot(
            [apex[0], apex[0]], [apex[1], apex[1]], [apex[2], apex[2] + L], color=C.CONE,
            lw=0.8, ls=":", zorder=Z_CONE,
        )  # fmt: skip

    def line(
        self, ax: Axes3D, pts: F64, color: str, lw: float = 2.0, alpha: float = 1.0,
        ls: str = "-", z: float = Z_LINE, **kw: Any,
    ) -> None:  # fmt: skip
        """A polyline (m), its hidden runs drawn faded beneath the solids, clipped to the box."""
        if pts.shape[0] < 2:
            return
        hidden = S.occluded(pts, self.view, self.supports, self.lo, self.hi)
        tol = 1e-9 * float(np.max(self.hi - self.lo))
        inside = np.all((pts >= self.lo - tol) & (pts <= self.hi + tol), axis=1)
        code = np.where(inside, hidden.astype(np.int64), 2)  # 0 seen, 1 hidden, 2 outside
        P = pts * C.MM
        for a, b, v in S.runs(code):
            seg = P[a:b]
            h = v == 1
            if seg.shape[0] < 2 or v == 2:
                continue
            ax.plot(
                seg[:, 0], seg[:, 1], seg[:, 2], color=color, lw=lw * (0.8 if h else 1.0),
                alpha=alpha * (0.45 if h else 1.0), ls=ls, zorder=Z_HIDDEN if h else z,
                solid_capstyle="round", **kw,
            )  # fmt: skip

    def tube(self, ax: Axes3D, pts: F64, radius: float, color: str | Sequence[str]) -> None:
        """A shaded tube of ``radius`` (m) about a polyline: the tendril's body, the FC spring's
        wire.

        With two colours, the first half of the polyline gets the first, the rest the second.
        """
        from matplotlib.colors import LightSource

        ls = LightSource(azdeg=self.azim + 60.0, altdeg=45.0)
        colors = [color] if isinstance(color, str) else list(color)
        half = pts.shape[0] // 2
        code = S.occluded(pts, self.view, self.supports, self.lo, self.hi).astype(np.int64)
        if len(colors) > 1:
            code[half:] += 2
        for a, b, v in S.runs(code):
            if b - a < 2:
                continue
            h = v % 2 == 1
            X, Y, Z = S.tube_mesh(pts[a:b], radius, 14)
            ax.plot_surface(
                X * C.MM, Y * C.MM, Z * C.MM, color=colors[v // 2], shade=True, lightsource=ls,
                linewidth=0, antialiased=False, alpha=0.45 if h else 1.0,
                zorder=Z_HIDDEN if h else Z_LINE, rstride=1, cstride=1,
            )  # fmt: skip

    def point(
        self, ax: Axes3D, p: Any, color: str, marker: str = "o", size: float = 40.0,
        edge: str = "k", **kw: Any,
    ) -> None:  # fmt: skip
        """Markers at points (m); those hidden by a support drawn faded beneath it."""
        q = np.asarray(p, dtype=np.float64).reshape(-1, 3)
        hidden = S.occluded(q, self.view, self.supports, self.lo, self.hi)
        for h in (True, False):
            sel = q[hidden == h] * C.MM
            if sel.shape[0] == 0:
                continue
            ax.scatter(
                sel[:, 0], sel[:, 1], sel[:, 2], color=color, marker=marker, s=size,
                zorder=Z_HIDDEN if h else Z_MARK, alpha=0.4 if h else 1.0, depthshade=False,
                edgecolors=edge, linewidths=0.5, **kw,
            )  # fmt: skip

    @property
    def body_radius(self) -> float:
        """The tendril's radius (m) from the run's summary; 0 for the paper's idealisation."""
        return float((self.r.summary.get("tendril") or {}).get("radius", 0.0) or 0.0)

    def body(self, ax: Axes3D, pts: F64, color: str, lw: float = 2.2) -> None:
        """A part of the tendril (polyline, m) at its thickness: a tube of the tendril's radius,
        or a line of ``lw`` points where the radius is 0."""
        r = self.body_radius
        if r <= 0.0 or pts.shape[0] < 2:
            self.line(ax, pts, color, lw=lw)
            return
        # clipped to the box as a line is (a close-up draws only what lies inside it)
        tol = 1e-9 * float(np.max(self.hi - self.lo))
        inside = np.all((pts >= self.lo - tol) & (pts <= self.hi + tol), axis=1)
        for a, b, v in S.runs(inside.astype(np.int64)):
            if v == 1 and b - a >= 2:
                self.tube(ax, pts[a:b], r, color)

    def tendril(self, ax: Axes3D, shape: S.TendrilShape, lw: float = 2.2) -> None:
        """The tendril at one time: FC part (a spring during free coiling) and GC part, at its
        thickness (tubes of its radius; lines of ``lw`` points at radius 0).

        The spring's two helices are shaded in two greens; the perversion joins them.
        """
        if shape.spring:
            d = (self.r.summary.get("free_coiling") or {}).get("wire_diameter", 0.0)
            self.tube(ax, shape.fc, max(0.5 * float(d), 0.0) or 2e-4, (C.SPRING, C.SPRING_2))
        else:
            self.body(ax, shape.fc, C.TENDRIL, lw=lw)
        self.body(ax, shape.gc, C.TENDRIL, lw=lw)

    def stem_marker(self, ax: Axes3D, p: Any) -> None:
        """The stem (base of the tendril)."""
        self.point(ax, p, C.STEM, marker="s", size=45.0)


def _with_side_panel(width: float = 10.0, height: float = 6.4) -> tuple[Figure, Axes3D, Axes]:
    """A figure with one 3D view and, at its right, a panel for the numbers and the legend."""
    fig = _new_figure(width, height)
    gs = fig.add_gridspec(1, 2, width_ratios=(2.1, 1.0))
    ax = fig.add_subplot(gs[0], projection="3d")
    side = fig.add_subplot(gs[1])
    side.set_axis_off()
    return fig, ax, side


def _side(side: Axes, text: str, handles: list[Any]) -> None:
    side.text(
        0.0, 0.97, text, transform=side.transAxes, fontsize=9, va="top", ha="left",
        linespacing=1.5,
        bbox={"boxstyle": "round,pad=0.6", "fc": "#f7f7f7", "ec": "0.75"},
    )  # fmt: skip
    side.legend(handles=handles, loc="lower left", fontsize=9, frameon=False, borderaxespad=0.0)


def _legend(fig: Figure, handles: list[Any], ncol: int = 3) -> None:
    fig.legend(
        handles=handles, loc="outside lower center", ncol=ncol, fontsize=8, frameon=False,
        handlelength=1.8,
    )  # fmt: skip


def _h_line(color: str, label: str, **kw: Any) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], color=color, label=label, **kw)


def _h_mark(color: str, marker: str, label: str, size: float = 7.0) -> Any:
    from matplotlib.lines import Line2D

    return Line2D(
        [], [], color=color, marker=marker, ls="", markersize=size, markeredgecolor="k",
        markeredgewidth=0.5, label=label,
    )  # fmt: skip


def _suptitle(fig: Figure, result: Result, what: str) -> None:
    s = result.summary
    fig.suptitle(
        f"{s.get('scenario', 'tendrilsim')}: {what}  —  outcome: {result.outcome}",
        fontsize=12,
    )


def _note(ax: Axes | Axes3D, text: str) -> None:
    ax.text2D(  # type: ignore[union-attr]
        0.02, 0.98, text, transform=ax.transAxes, fontsize=8, va="top", ha="left",
        bbox={"boxstyle": "round", "fc": "white", "ec": "0.7", "alpha": 0.9},
    )  # fmt: skip


def _first_contact(result: Result) -> dict[str, Any] | None:
    fc = result.summary.get("first_contact")
    return fc if fc else None


def _coil_end(result: Result) -> float:
    """End of the coiling (before any free coiling)."""
    if result.fc_sections > 0:
        return float(result.fc_start)
    be = result.bend_end[np.isfinite(result.bend_end)]
    return float(be.max()) if be.size else float(result.time[-1])


# -------------------------------------------------------------------------------------------------
def figure_circumnutation(
    result: Result, *, snapshots: int = 8, elev: float | None = None, azim: float | None = None
) -> Figure:
    """The search: the straight tendril sweeping its cone, the tip's path, the support.

    Like the paper's Fig. 8a. ``snapshots`` poses over the last period of the search (or all
    of it, if shorter).
    """
    fig, ax, side = _with_side_panel()
    focus = np.concatenate(
        [result.stem_position, S.tendril_centreline(result, result.search_end, 1)]
    )
    sc = Scene3D(
        result, elev=elev, azim=azim,
        bounds=S.scene_bounds(result, S.supports_of(result), points=focus, cone=True),
    )  # fmt: skip
    sc.setup(ax, "Circumnutation: the search")
    sc.draw_cone(ax)
    sc.draw_supports(ax)
    t_end = float(result.search_end)
    period = float(result.search.period)
    # poses over the last period of the search (a whole period shows the whole sweep)
    times = np.linspace(max(0.0, t_end - period), t_end, max(int(snapshots), 2))
    for i, t in enumerate(times[:-1]):
        pts = S.tendril_centreline(result, float(t), 1)
        sc.line(ax, pts, C.TENDRIL_LIGHT, lw=1.4, alpha=0.35 + 0.5 * i / len(times))
    tt = np.linspace(0.0, t_end, 200)
    from tendrilsim.kinematics import chain_frames

    tips = np.array(
        [chain_frames(*_straight(result, float(t)), at=[result.n_sections])[0, :3, 3] for t in tt]
    )  # the straight tendril's tip during the search (only the last frame: O(1) memory)
    sc.line(ax, tips, C.TIP, lw=1.2, ls=":")
    last = S.tendril_shape(result, t_end, sc.supports)
    sc.tendril(ax, last)
    sc.stem_marker(ax, result.stem_position[0])
    law = result.search
    cone0 = float(getattr(law, "cone_angle", math.nan))
    growth = float(getattr(law, "cone_growth", 0.0))
    kind = "swing amplitude" if law.planar else "cone half-angle"
    text = (
        f"{law.name.upper()} circumnutation\n{kind} {math.degrees(cone0):.1f}°"
        + (f" (+{math.degrees(growth):.1f}°/period)" if growth else "")
        + f"\nperiod {period:.4g} s\nsearch {t_end:.2f} s = {t_end / period:.3f} periods"
        + f"\nthen: {result.outcome}"
    )
    _suptitle(fig, result, "circumnutation")
    _side(
        side,
        text,
        [
            _h_line(C.TENDRIL, "tendril at the end of the search"),
            _h_line(C.TENDRIL_LIGHT, "earlier poses"),
            _h_line(C.TIP, "tip path", ls=":"),
            _h_line(C.CONE, "swept cone", ls="--"),
            _h_mark(C.STEM, "s", "stem"),
            *sc.supports_legend(),
        ],
    )
    return fig


def _straight(result: Result, t: float) -> tuple[F64, F64, F64, F64]:
    base, _, phi, length = result.state_at(t)
    return np.zeros_like(length), length, phi, base


def figure_touch(result: Result, *, elev: float | None = None, azim: float | None = None) -> Figure:
    """The first touch, marked, with the FC part (stem to contact) and the rest of the tendril.

    Like the paper's Fig. 8b and Fig. 9a.
    """
    fc = _first_contact(result)
    if fc is None:
        raise ValueError(f"this run has no contact (outcome {result.outcome!r}): nothing to mark")
    fig, ax, side = _with_side_panel()
    t = float(fc["time"])
    sc = Scene3D(result, elev=elev, azim=azim, focus=S.tendril_centreline(result, t, 1))
    sc.setup(ax, "First touch")
    sc.draw_supports(ax)
    shape = S.tendril_shape(result, t, sc.supports)
    sc.body(ax, shape.fc, C.TENDRIL, lw=2.6)
    sc.body(ax, shape.gc, C.TENDRIL_LIGHT, lw=2.2)
    sc.stem_marker(ax, shape.stem)
    sc.point(ax, fc["point"], C.FIRST_TOUCH, marker="*", size=220.0)
    p = np.asarray(fc["point"]) * C.MM
    lines = [
        f"first touch at t = {t:.2f} s",
        f"section {fc['section']} of {result.n_sections}, s = {fc['arclength'] * C.MM:.2f} mm "
        f"of {float(result.summary['length']) * C.MM:.4g} mm",
        f"point ({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f}) mm",
    ]
    sup = result.summary.get("support") or {}
    if "diameter" in sup:
        lines.append(f"support diameter {sup['diameter'] * C.MM:.4g} mm")
    lines.append(f"then: {result.outcome}")
    meaning = str(result.summary.get("outcome_meaning", ""))
    if meaning:
        import textwrap

        lines += textwrap.wrap(meaning, 36)
    _suptitle(fig, result, "first touch")
    _side(
        side,
        "\n".join(lines),
        [
            _h_line(C.TENDRIL, f"stem to contact (l0 = {fc['arclength'] * C.MM:.2f} mm)", lw=2.6),
            _h_line(C.TENDRIL_LIGHT, "rest of the tendril", lw=2.2),
            _h_mark(C.FIRST_TOUCH, "*", "first touch", 11.0),
            _h_mark(C.STEM, "s", "stem"),
            *sc.supports_legend(),
        ],
    )
    return fig


def _contact_points(result: Result, shape: S.TendrilShape) -> F64:
    """Midpoints of the contact sections' arcs (the tendril itself, not its chords), (m, 3).

    A section is a circular arc from frame ``i`` to ``i + 1``; its midpoint lies off the chord's
    midpoint by the sagitta ``|c| tan(theta / 4) / 2`` toward ``z_i - z_{i+1}`` (``theta`` the
    angle between the end tangents). A coiled arc lies on the support's offset surface while its
    chord dips inside it. For a long chain, only the sections whose ends ``shape`` holds.
    """
    cs = [
        int(i) for i in result.summary.get("contact_sections") or [] if 0 <= i < result.n_sections
    ]
    if not cs:
        return np.zeros((0, 3))
    idx = np.array(cs)
    if shape.index is not None:
        held = np.isin(idx, shape.index) & np.isin(idx + 1, shape.index)
        idx = idx[held]
    f0, f1 = shape.section_frames(idx), shape.section_frames(idx + 1)
    p0, p1 = f0[:, :3, 3], f1[:, :3, 3]
    z0, z1 = f0[:, :3, 2], f1[:, :3, 2]
    theta = np.arccos(np.clip(np.sum(z0 * z1, axis=1), -1.0, 1.0))
    out_dir = z0 - z1
    norm = np.linalg.norm(out_dir, axis=1)
    out_dir = np.divide(out_dir, norm[:, None], out=np.zeros_like(out_dir), where=norm[:, None] > 0)
    sag = 0.5 * np.linalg.norm(p1 - p0, axis=1) * np.tan(0.25 * theta)
    out: F64 = 0.5 * (p0 + p1) + sag[:, None] * out_dir
    return out


def _zoom_bounds(pts: F64, supports: list[S.SupportGeometry], pad: float = 0.25) -> tuple[F64, F64]:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    for s in supports:
        if s.kind == "cylinder":
            w = pts - s.center
            a = w @ s.axis
            ring = S._circle(s, float(a.min()), float(a.max()), 24).reshape(-1, 3)
            near = np.linalg.norm(np.cross(w, s.axis), axis=1).min() < 3 * s.radius + 1e-3
            if near:
                lo, hi = np.minimum(lo, ring.min(axis=0)), np.maximum(hi, ring.max(axis=0))
    span = float(np.max(hi - lo))
    c = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo), 0.15 * span) + pad * span
    return c - half, c + half


def figure_coiling(
    result: Result, *, elev: float | None = None, azim: float | None = None
) -> Figure:
    """The tendril wrapped on the support, contact sections marked: whole view and close-up.

    Like the paper's Fig. 8c-d. The state at the end of the coiling (before any free coiling).
    """
    if not np.any(np.isfinite(result.bend_end)):
        raise ValueError(f"this run has no coiling (outcome {result.outcome!r})")
    t = _coil_end(result)
    fig = _new_figure(11.0, 5.6)
    sc = Scene3D(result, elev=elev, azim=azim, focus=S.tendril_centreline(result, t, 1))
    shape = S.tendril_shape(result, t, sc.supports)
    fc = _first_contact(result)
    s = result.summary
    for k, zoom in enumerate((False, True)):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        view = sc
        if zoom:
            bounds = _zoom_bounds(shape.gc, sc.supports)
            view = Scene3D(result, sc.supports, elev=8.0, azim=sc.azim, bounds=bounds)
        view.setup(ax, "Coiling: grasping" if not zoom else "Close-up of the coils")
        view.draw_supports(ax, alpha=0.5)
        view.tendril(ax, shape, lw=2.2 if not zoom else 2.6)
        view.point(
            ax,
            _contact_points(result, shape),
            C.CONTACT,
            size=22.0 if zoom else 9.0,
            edge="none",
        )
        if fc:
            view.point(ax, fc["point"], C.FIRST_TOUCH, marker="*", size=160.0 if zoom else 120.0)
        view.point(ax, shape.tip, C.TIP, marker="o", size=30.0)
        if not zoom:
            view.stem_marker(ax, shape.stem)
            cs = s.get("contact_sections") or []
            lines = [f"coiling ended at t = {t:.2f} s"]
            if cs:
                lines.append(
                    f"contact sections {cs[0]}-{cs[-1]} ({len(cs)} of {result.n_sections})"
                )
            if s.get("coils") is not None:
                lines.append(f"{s['coils']:.2f} coils about the support axis")
            if s.get("wrapped_length") is not None:
                lines.append(f"wrapped length {s['wrapped_length'] * C.MM:.2f} mm")
            _note(ax, "\n".join(lines))
    _suptitle(fig, result, "coiling")
    _legend(
        fig,
        [
            _h_line(C.TENDRIL, "tendril"),
            _h_mark(C.CONTACT, "o", "contact sections", 5.0),
            _h_line(C.TENDRIL, "behind the support", alpha=0.45),
            _h_mark(C.FIRST_TOUCH, "*", "first touch", 10.0),
            _h_mark(C.TIP, "o", "tip"),
            _h_mark(C.STEM, "s", "stem"),
            *sc.supports_legend(),
        ],
        ncol=4,
    )
    return fig


def figure_free_coiling(
    result: Result, *, elev: float | None = None, azim: float | None = None
) -> Figure:
    """The FC part as a perverted spring pulling the stem toward the support; lengths over time.

    Like the paper's Fig. 8e-f. Left, the end of the pull in 3D: the spring of mean diameter
    ``D`` (two helices of opposite handedness joined by a perversion), the FC part at the start
    of the pull and the stem's path. Middle, a close-up of the spring. Right, the FC length
    shrinking from ``l0`` to ``l1`` (Eq. 10) and the stem's displacement over time.
    """
    if result.fc_sections <= 0:
        raise ValueError(f"this run has no free coiling (outcome {result.outcome!r})")
    fig = _new_figure(16.0, 5.8)
    gs = fig.add_gridspec(1, 3, width_ratios=(1.0, 1.0, 0.9), wspace=0.12)
    t0, t1 = float(result.fc_start), float(result.fc_end)
    f0, f1 = S.tendril_centreline(result, t0, 1), S.tendril_centreline(result, t1, 1)
    sc = Scene3D(result, elev=elev, azim=azim, focus=np.concatenate([f0, f1]))
    start = S.tendril_shape(result, t0, sc.supports)
    end = S.tendril_shape(result, t1, sc.supports)
    mask = (result.time >= t0) & (result.time <= t1)
    path = result.stem_position[mask]
    f = result.summary.get("free_coiling") or {}
    D, d = f.get("coil_diameter"), f.get("wire_diameter")
    tm = 0.5 * (t0 + t1)
    mid = S.tendril_shape(result, tm, sc.supports)
    zoom_pts = np.concatenate([mid.fc, mid.gc])
    if D is not None:
        zoom_pts = np.concatenate([zoom_pts, mid.fc + 0.5 * float(D), mid.fc - 0.5 * float(D)])
    zoom = Scene3D(
        result, sc.supports, elev=elev, azim=azim,
        bounds=S.scene_bounds(result, sc.supports, margin=0.05, points=zoom_pts),
    )  # fmt: skip
    titles = (
        f"End of the pull (t = {t1:.1f} s)",
        f"The perverted spring at mid-pull (t = {tm:.1f} s)",
    )
    for k, (view, shape) in enumerate(((sc, end), (zoom, mid))):
        ax = fig.add_subplot(gs[k], projection="3d")
        view.setup(ax, titles[k])
        view.draw_supports(ax)
        if k == 0:
            view.line(ax, start.fc, C.TENDRIL_LIGHT, lw=5.0, alpha=0.8)
            view.line(ax, path, C.STEM, lw=1.8)
            view.stem_marker(ax, start.stem)
        view.tendril(ax, shape)
        view.point(ax, _contact_points(result, shape), C.CONTACT, size=8.0, edge="none")
        view.point(ax, shape.stem, C.STEM, marker="D", size=40.0)
        if shape.spring:
            view.point(ax, shape.fc[shape.fc.shape[0] // 2], "white", marker="o", size=40.0)
    spring_label = (
        f"FC part: spring, D = {D * C.MM:.3g} mm, d_t = {d * C.MM:.3g} mm: one helix"
        if D is not None and d is not None
        else "FC part (spring): one helix"
    )
    _legend(
        fig,
        [
            _h_line(C.SPRING, spring_label, lw=4.0),
            _h_line(C.SPRING_2, "the other, opposite-handed helix", lw=4.0),
            _h_mark("white", "o", "perversion (handedness reverses)"),
            _h_line(C.TENDRIL_LIGHT, "FC part at the start of the pull", lw=4.0),
            _h_line(C.STEM, "stem path"),
            _h_mark(C.STEM, "s", "stem before"),
            _h_mark(C.STEM, "D", "stem"),
            _h_mark(C.CONTACT, "o", "contact sections", 5.0),
            *sc.supports_legend(),
        ],
        ncol=5,
    )
    # lengths over time
    bx = fig.add_subplot(gs[2])
    pad = 0.08 * (t1 - t0)
    tt = np.linspace(t0 - pad, t1 + pad, 300)
    fc_len = np.interp(tt, result.time, result.fc_length) * C.MM
    stem = np.array([np.interp(tt, result.time, result.stem_position[:, j]) for j in range(3)]).T
    disp = np.linalg.norm(stem - start.stem, axis=1)
    bx.plot(tt, fc_len, color=C.SPRING, lw=2.2, label="FC length (prismatic joint)")
    bx.plot(tt, disp * C.MM, color=C.STEM, lw=2.0, label="stem displacement")
    l0, l1 = f.get("l0"), f.get("l1")
    if l0 is not None and l1 is not None:
        for v, name, x, ha, dx in (
            (l0, "l0", t1 + pad, "right", -4),
            (l1, "l1", t0 - pad, "left", 4),
        ):
            bx.axhline(v * C.MM, color="0.5", lw=0.8, ls="--")
            bx.annotate(
                f"{name} = {v * C.MM:.2f} mm", (x, v * C.MM), xytext=(dx, 3),
                textcoords="offset points", ha=ha, va="bottom", fontsize=8, color="0.3",
            )  # fmt: skip
        n_c, pull = f.get("n_c", math.nan), f.get("pull_distance", 0.0) * C.MM
        note = (
            f"Eq. (10): l1 = c1 n_c d_t = c1 l0 d_t / (π D)\n"
            f"n_c = {n_c:.2f} coils, pull {pull:.2f} mm, from t = {t0:.1f} s to {t1:.1f} s"
        )
    else:
        note = None
    bx.axvspan(t0, t1, color=C.PHASE_COLORS[2], alpha=0.12, lw=0)
    bx.set_xlabel("time (s)")
    bx.set_ylabel("length (mm)")
    bx.set_xlim(tt[0], tt[-1])
    bx.set_ylim(0.0, 1.45 * max(float(np.max(fc_len)), float(np.max(disp)) * C.MM))
    bx.grid(alpha=0.3)
    leg = bx.legend(fontsize=8, loc="upper center", title=note, title_fontsize=8)
    leg.get_title().set_multialignment("center")
    bx.set_title("FC length and stem motion", fontsize=11, fontweight="bold")
    _suptitle(fig, result, "free coiling")
    return fig


def _note2d(ax: Axes, text: str) -> None:
    ax.text(
        0.98, 0.97, text, transform=ax.transAxes, fontsize=8, va="top", ha="right",
        bbox={"boxstyle": "round", "fc": "white", "ec": "0.7", "alpha": 0.9},
    )  # fmt: skip


def figure_trajectory(
    result: Result, *, elev: float | None = None, azim: float | None = None
) -> Figure:
    """The tip's trajectory over the whole run, coloured by phase; 3D and seen from above.

    Like the paper's Fig. 9b.
    """
    fig = _new_figure(11.0, 5.6)
    sc = Scene3D(result, elev=elev, azim=azim)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    sc.setup(ax, "Tip trajectory")
    sc.draw_supports(ax, alpha=0.35)
    final = S.tendril_shape(result, float(result.time[-1]), sc.supports)
    sc.line(ax, final.fc, C.TENDRIL_LIGHT, lw=1.4, alpha=0.8)
    sc.line(ax, final.gc, C.TENDRIL_LIGHT, lw=1.4, alpha=0.8)
    _, tips, ph = _tip_path(result)
    for p in range(4):
        for a, b, on in S.runs(ph == p):
            if on and b - a >= 2:
                sc.line(ax, tips[a:b], C.PHASE_COLORS[p], lw=2.2)
    sc.point(ax, tips[0], "white", marker="o", size=40.0)
    sc.point(ax, tips[-1], "k", marker="X", size=60.0)
    sc.stem_marker(ax, result.stem_position[0])
    # top view
    bx = fig.add_subplot(1, 2, 2)
    for s in sc.supports:
        from matplotlib.patches import Circle

        color = C.SUPPORT if s.role == "support" else C.OBSTACLE
        if s.kind == "cylinder" and abs(s.axis[2]) > 0.999:
            bx.add_patch(
                Circle(tuple(s.center[:2] * C.MM), s.radius * C.MM, color=color, alpha=0.6, lw=0)
            )
        elif s.kind == "sphere":
            bx.add_patch(
                Circle(tuple(s.center[:2] * C.MM), s.radius * C.MM, color=color, alpha=0.6, lw=0)
            )
    P = tips * C.MM
    for p in range(4):
        for a, b, on in S.runs(ph == p):
            if on and b - a >= 2:
                bx.plot(P[a:b, 0], P[a:b, 1], color=C.PHASE_COLORS[p], lw=2.0)
    F = np.concatenate([final.fc, final.gc]) * C.MM
    bx.plot(F[:, 0], F[:, 1], color=C.TENDRIL_LIGHT, lw=1.2, zorder=0)
    bx.plot(*P[0, :2], "o", mfc="white", mec="k", ms=7)
    bx.plot(*P[-1, :2], "X", color="k", ms=8)
    st = result.stem_position * C.MM
    bx.plot(*st[0, :2], "s", color=C.STEM, mec="k", ms=7)
    bx.set_aspect("equal", adjustable="datalim")
    bx.set_xlabel("x (mm)")
    bx.set_ylabel("y (mm)")
    bx.grid(alpha=0.3)
    bx.set_title("Seen from above (x-y)", fontsize=11, fontweight="bold")
    length = float(np.sum(np.linalg.norm(np.diff(tips, axis=0), axis=1)))
    _note2d(bx, f"tip path {length * C.MM:.1f} mm over {float(result.time[-1]):.1f} s")
    _suptitle(fig, result, "tip trajectory")
    steps = np.linalg.norm(np.diff(tips, axis=0), axis=1)
    present = [p for p in range(4) if np.sum(steps[(ph[1:] == p) & (ph[:-1] == p)]) > 1e-9]
    _legend(
        fig,
        [_h_line(C.PHASE_COLORS[p], f"tip: {S.PHASE_LABELS[p]}", lw=2.2) for p in present]
        + [
            _h_mark("white", "o", "tip at start"),
            _h_mark("k", "X", "tip at end"),
            _h_mark(C.STEM, "s", "stem"),
            _h_line(C.TENDRIL_LIGHT, "final tendril"),
            *sc.supports_legend(),
        ],
        ncol=4,
    )
    return fig


def _tip_path(result: Result, n: int = 600) -> tuple[F64, F64, NDArray[np.int64]]:
    """Tip positions at the samples plus a dense grid (exact, from the result's state)."""
    from tendrilsim.kinematics import chain_frames

    # the samples' tips are in the result; the dense grid is computed, with a work limit of
    # about 2e7 section transforms (a million-section chain gets 20 extra times, not 600)
    extra = min(n, int(2e7 // max(result.n_sections, 1)))
    grid = S.frame_times(result, extra) if extra > 1 else np.zeros(0)
    t = np.unique(np.concatenate([result.time, grid]))
    tips = np.empty((t.shape[0], 3))
    at_sample = np.searchsorted(result.time, t).clip(0, result.time.size - 1)
    sampled = result.time[at_sample] == t
    tips[sampled] = result.tip_position[at_sample[sampled]]
    for i in np.nonzero(~sampled)[0]:
        base, k, phi, length = result.state_at(float(t[i]))
        tips[i] = chain_frames(k, length, phi, base, at=[k.shape[0]])[0, :3, 3]
    ph = np.array([S.phase_at(result, float(ti)) for ti in t], dtype=np.int64)
    return t, tips, ph


def _phase_bands(ax: Axes, result: Result, labels: bool = True) -> None:
    t, ph = result.time, result.phase
    for a, b, p in _phase_spans(t, ph):
        ax.axvspan(a, b, color=C.PHASE_COLORS[p], alpha=0.10, lw=0)
        if labels and b - a > 0.06 * (t[-1] - t[0]):
            ax.text(
                0.5 * (a + b), 0.03, S.PHASE_LABELS[p], transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=8, color=C.PHASE_COLORS[p], fontweight="bold",
            )  # fmt: skip


def _phase_spans(t: F64, ph: NDArray[np.int64]) -> list[tuple[float, float, int]]:
    out = []
    start = 0
    for i in range(1, len(ph) + 1):
        if i == len(ph) or ph[i] != ph[start]:
            end = t[i] if i < len(ph) else t[-1]
            out.append((float(t[start]), float(end), int(ph[start])))
            start = i
    return out


def figure_joint_angles(result: Result, *, samples: int = 500) -> Figure:
    """Joint angles over time: the base joint of the circumnutation, every section's bending
    angle, and the FC part's prismatic length.
    """
    fig = _new_figure(9.0, 8.0)
    axs = fig.subplots(3, 1, sharex=True, height_ratios=(1.0, 1.6, 1.0))
    t = np.unique(np.concatenate([result.time, S.frame_times(result, samples)]))
    n = result.n_sections
    # at most DRAW_SECTIONS evenly spaced columns: an image cannot show more
    cols = np.unique(np.round(np.linspace(0, n - 1, min(n, S.DRAW_SECTIONS))).astype(np.int64))
    theta = np.empty((t.shape[0], cols.size))
    zdir = np.empty((t.shape[0], 3))
    for i, ti in enumerate(t):
        base, k, _, length = result.state_at(float(ti))
        theta[i] = (k * length)[cols]
        zdir[i] = base[:3, 2]
    ax = axs[0]
    if not result.search.planar:
        tilt = np.degrees(np.arccos(np.clip(zdir[:, 2], -1.0, 1.0)))
        az = np.degrees(np.unwrap(np.arctan2(zdir[:, 1], zdir[:, 0])))
        az[tilt < 1e-9] = np.nan
        ax.plot(t, tilt, color=C.CONE, lw=2.0, label="tilt (cone half-angle)")
        ax.plot(t, az, color=C.STEM, lw=2.0, label="azimuth")
    else:
        swing = np.degrees(np.arctan2(zdir[:, 0], zdir[:, 2]))
        ax.plot(t, swing, color=C.CONE, lw=2.0, label="swing angle (x-z plane)")
    ax.set_ylabel("base joint (deg)")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    _phase_bands(ax, result)
    ax.set_title("Base universal joint (circumnutation)", fontsize=10, loc="left")
    # bending angles
    bx = axs[1]
    deg = np.degrees(theta)
    rmin = result.summary.get("min_coilable_radius")
    limit = (
        math.degrees(float(result.section_length[0]) / float(rmin)) if rmin else math.nan
    )  # the limit angle: smallest coilable radius = section length / limit
    vmax = max(float(np.nanmax(np.abs(deg))), 1.0)
    if math.isfinite(limit):
        vmax = max(vmax, limit)
    im = bx.imshow(
        deg.T, aspect="auto", origin="lower", cmap="viridis", vmin=0.0, vmax=vmax,
        extent=(float(t[0]), float(t[-1]), -0.5, n - 0.5), interpolation="nearest",
    )  # fmt: skip
    cb = fig.colorbar(im, ax=bx, pad=0.01)
    cb.set_label("bending angle θ = κ l (deg)")
    if math.isfinite(limit):
        cb.ax.axhline(limit, color="r", lw=1.5)
        cb.ax.text(
            -0.1, limit, f"limit {limit:.0f}°", transform=cb.ax.get_yaxis_transform(),
            ha="right", va="center", fontsize=7, color="r",
        )  # fmt: skip
    fc = _first_contact(result)
    if fc:
        bx.axhline(fc["section"], color=C.FIRST_TOUCH, lw=1.0, ls="--")
        bx.annotate(
            f"first contact, section {fc['section']}", (float(t[0]), fc["section"]),
            xytext=(4, 4), textcoords="offset points", fontsize=8, color="white",
        )  # fmt: skip
    ok = np.isfinite(result.bend_start)
    if np.any(ok):
        idx = S._subsample(np.nonzero(ok)[0])
        bx.plot(result.bend_start[idx], idx, color="white", lw=0.8, ls=":", label="bending starts")
        bx.legend(fontsize=8, loc="lower right")
    bx.set_ylabel("section")
    bx.set_title("Bending angle of every section", fontsize=10, loc="left")
    # FC prismatic joint
    cx = axs[2]
    cx.plot(result.time, result.fc_length * C.MM, color=C.SPRING, lw=2.0)
    cx.set_ylabel("FC length (mm)")
    cx.set_xlabel("time (s)")
    cx.set_ylim(bottom=0.0)
    cx.grid(alpha=0.3)
    _phase_bands(cx, result, labels=False)
    cx.set_title("FC prismatic joint (stem to first contact)", fontsize=10, loc="left")
    cx.set_xlim(float(t[0]), float(t[-1]))
    _suptitle(fig, result, "joint angles over time")
    return fig


# -------------------------------------------------------------------------------------------------
#: figure name -> function
FIGURES = {
    "circumnutation": figure_circumnutation,
    "touch": figure_touch,
    "coiling": figure_coiling,
    "free_coiling": figure_free_coiling,
    "trajectory": figure_trajectory,
    "joint_angles": figure_joint_angles,
}


def available_figures(result: Result) -> list[str]:
    """The figures that apply to this run, in the paper's order (no coiling figure for a run
    that did not coil, no free-coiling figure for one without a pull)."""
    out = ["circumnutation"]
    if _first_contact(result):
        out.append("touch")
    if np.any(np.isfinite(result.bend_end)):
        out.append("coiling")
    if result.fc_sections > 0:
        out.append("free_coiling")
    out += ["trajectory", "joint_angles"]
    return out


def _names(result: Result, which: str | Sequence[str]) -> list[str]:
    names = (
        available_figures(result)
        if which == "all"
        else [which]
        if isinstance(which, str)
        else list(which)
    )
    bad = [w for w in names if w not in FIGURES]
    if bad:
        raise ValueError(
            f"unknown figure(s) {', '.join(map(repr, bad))}; choose from "
            f"{', '.join(FIGURES)} or 'all'"
        )
    return names


def plot(result: Result, which: str | Sequence[str] = "all", **kw: Any) -> dict[str, Figure]:
    """Draw a result's figures.

    Parameters
    ----------
    result : Result
    which : str or sequence of str
        ``"all"`` (the figures that apply to the run, :func:`available_figures`) or names from
        :data:`FIGURES`: ``circumnutation``, ``touch``, ``coiling``, ``free_coiling``,
        ``trajectory``, ``joint_angles``.
    **kw
        Passed to each 3D figure function (``elev``, ``azim`` in degrees).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        In the order asked.

    Raises
    ------
    ValueError
        For an unknown name, or a figure that does not apply (e.g. ``coiling`` for a run that
        did not coil).
    """
    out = {}
    for name in _names(result, which):
        fn = FIGURES[name]
        args = {k: v for k, v in kw.items() if k in fn.__code__.co_varnames}
        out[name] = fn(result, **args)  # type: ignore[operator]
    return out


def save_figures(
    result: Result,
    out_dir: str | Path,
    fmt: str = "png",
    *,
    which: str | Sequence[str] = "all",
    dpi: float = 150.0,
    **kw: Any,
) -> list[Path]:
    """Draw and write the figures as ``out_dir/<name>.<fmt>``; return the paths written.

    Parameters
    ----------
    fmt : {"png", "svg", "pdf"}
    dpi : float
        For PNG.
    """
    if fmt not in ("png", "svg", "pdf"):
        raise ValueError(f"format must be png, svg or pdf, got {fmt!r}")
    from tendrilsim import _io

    out = Path(out_dir)
    names = _names(result, which)
    files = [f"{name}.{fmt}" for name in names]
    with _io.staged(out, files) as st:  # all the figures appear together, each one whole
        for name, file in zip(names, files, strict=True):
            fig = plot(result, name, **kw)[name]
            fig.savefig(st.file(file), dpi=dpi, format=fmt, metadata=None)
    return [out / f for f in files]
