"""Design maps of a sweep: the outcome over two axes (one colour per outcome) and heat maps of
coils, pull and the other results over the same axes.

Reads a sweep folder's table (:func:`tendrilsim.sweep.read_sweep`); never runs a simulation.
matplotlib is imported when a map is drawn. On a full grid each scenario is a cell (edges half-way
between values); scattered designs (random, Latin hypercube) are drawn as points.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim._typing import Figure
from tendrilsim.errors import InputError

__all__ = ["MAP_QUANTITIES", "OUTCOME_COLOURS", "save_sweep_maps", "sweep_maps"]

#: result column -> (title, display unit, factor from SI)
MAP_QUANTITIES: dict[str, tuple[str, str, float]] = {
    "outcome": ("outcome", "", 1.0),
    "coils": ("coils about the support", "turns", 1.0),
    "pull_distance": ("free-coiling pull", "mm", 1e3),
    "wrapped_length": ("wrapped length", "mm", 1e3),
    "first_contact_arclength": ("first contact (arc length)", "mm", 1e3),
    "run_time": ("run time", "ms", 1e3),
    # a climber sweep's (tendrilsim.climber)
    "mean_speed": ("climbing speed (top)", "mm/s", 1e3),
    "anchor_speed": ("climbing speed (highest anchor)", "mm/s", 1e3),
    "top_height": ("height of the top", "mm", 1e3),
    "anchor_height": ("height of the highest anchor", "mm", 1e3),
    "anchors": ("tendrils anchored", "", 1.0),
    "lost": ("tendrils lost", "", 1.0),
    "duration": ("duration (simulated)", "s", 1.0),
    # a robot sweep's (tendrilsim.sweep._robot.ROBOT_COLUMNS)
    "wrap_angle": ("wrap about the support", "deg", 180.0 / np.pi),
    "energy": ("electrical energy", "J", 1.0),
    "time_to_grasp": ("time to grasp", "s", 1.0),
    "heating_time": ("heating time (all springs)", "s", 1.0),
    "peak_temperature": ("peak spring temperature", "K", 1.0),
    "peak_supply_current": ("peak supply current", "A", 1.0),
    "torque_margin": ("smallest hinge torque margin", "mN m", 1e3),
    "max_torque": ("largest hinge torque demanded", "mN m", 1e3),
    "payload_capacity": ("payload the chain can hold", "g", 1e3),
    "peak_spring_stress": ("peak spring shear stress", "MPa", 1e-6),
    "peak_contact_force": ("peak contact force", "N", 1.0),
    "torque_deficit": ("torque missing (underpowered)", "mN m", 1e3),
}
DEFAULT_MAPS = ("outcome", "coils", "pull_distance")
#: the default maps of a climber sweep
CLIMBER_MAPS = ("outcome", "mean_speed", "anchor_height")
#: the default maps of a robot sweep (and the torque margin, where the runs have one)
ROBOT_DEFAULT_MAPS = ("outcome", "wrap_angle", "energy", "time_to_grasp")

#: one colour per outcome (colour-blind friendly, Okabe-Ito), and for invalid scenarios; an
#: outcome not listed here gets a colour of matplotlib's tab10 cycle
OUTCOME_COLOURS: dict[str, str] = {
    "grasped": "#009E73",
    "short_wrap": "#B3E2CD",
    "limit_reached": "#56B4E9",
    "too_close": "#E69F00",
    "too_thin": "#CC79A7",
    "slipped": "#D55E00",
    "no_grip": "#E8A07A",
    "tip_contact": "#F0E442",
    "not_found": "#BBBBBB",
    "obstructed": "#0072B2",
    "self_contact": "#882255",
    "stopped": "#999933",
    "reached": "#117733",
    "stalled": "#EE6677",
    "unfinished": "#88CCEE",
    # robot outcomes (tendrilsim.robot.OUTCOMES; Paul Tol's schemes)
    "support_too_large": "#44AA99",
    "saturated": "#332288",
    "wrap_not_closed": "#DDCC77",
    "unsensed": "#AA4499",
    "underpowered": "#661100",
    "overheated": "#CC3311",
    "invalid": "#333333",
}
_SCALE = {"length": ("mm", 1e3), "angle": ("deg", 180.0 / np.pi)}


def _axis_display(axis: dict[str, Any]) -> tuple[str, float]:
    """(label, factor from SI) of an axis."""
    unit, factor = _SCALE.get(axis.get("dimension") or "", (axis.get("unit") or "", 1.0))
    return (f"{axis['column']} [{unit}]" if unit else axis["column"]), factor


def _choose(
    table: Any, manifest: dict[str, Any], x: str | None, y: str | None, at: dict[str, str] | None
) -> tuple[Any, dict[str, Any], dict[str, Any] | None, str]:
    """Pick the two axes and the rows to draw; return (rows, x axis, y axis or None, note)."""
    axes = {a["column"]: a for a in manifest["axes"]}
    plottable = [
        c for c, a in axes.items() if a["kind"] != "categorical" and table[c].nunique() > 1
    ]
    for flag, name in (("--x", x), ("--y", y)):
        if name is not None and name not in axes:
            raise InputError(f"{flag}: no axis {name!r}; the axes are: {', '.join(axes)}")
    xs = x or (plottable[0] if plottable else next(iter(axes)))
    rest = [c for c in plottable if c != xs]
    ys = y or (rest[0] if rest else None)
    if ys == xs:
        raise InputError(f"--y: choose another axis than --x ({xs})")
    rows = table
    notes = []
    at = dict(at or {})
    for c in at:
        if c not in axes:
            raise InputError(f"--at: no axis {c!r}; the axes are: {', '.join(axes)}")
    sampled = manifest["design"]["method"] != "grid"
    for c, a in axes.items():
        if c in (xs, ys) or rows[c].nunique() <= 1:
            continue
        if sampled and c not in at:
            notes.append(f"all {c}")
            continue
        values = np.unique(rows[c].to_numpy())
        if c in at:
            text = at[c]
            if a["kind"] == "categorical":
                pick: Any = text
                if pick not in set(values.tolist()):
                    raise InputError(f"--at {c}={text}: not one of {values.tolist()}")
            else:
                from tendrilsim.units import to_si

                want = to_si(text, a["dimension"] or "dimensionless", f"--at {c}")
                pick = values[int(np.argmin(np.abs(values - want)))]
        else:
            pick = values[0]
        rows = rows[rows[c] == pick]
        if a["kind"] == "categorical":
            notes.append(f"{c} = {pick}")
        else:
            label, factor = _axis_display(a)
            unit = label.rsplit("[", 1)[-1].rstrip("]") if "[" in label else ""
            notes.append(f"{c} = {float(pick) * factor:.4g} {unit}".rstrip())
    return rows, axes[xs], (axes[ys] if ys else None), ", ".join(notes)


def _grid(xv: Any, yv: Any) -> tuple[Any, Any, Any] | None:
    """(x edges, y edges, (ny, nx) index of each row) if the points form a full grid."""
    ux, uy = np.unique(xv), np.unique(yv)
    if len(ux) * len(uy) != len(xv):
        return None
    ix, iy = np.searchsorted(ux, xv), np.searchsorted(uy, yv)
    if len(set(zip(ix.tolist(), iy.tolist(), strict=True))) != len(xv):
        return None

    def edges(u: Any) -> Any:
        if len(u) == 1:
            return np.array([u[0] - 0.5, u[0] + 0.5]) if u[0] == 0 else u[0] * np.array([0.9, 1.1])
        mid = (u[1:] + u[:-1]) / 2
        return np.concatenate([[u[0] - (mid[0] - u[0])], mid, [u[-1] + (u[-1] - mid[-1])]])

    return edges(ux), edges(uy), (iy, ix)


def sweep_maps(
    table: Any,
    manifest: dict[str, Any],
    which: tuple[str, ...] | list[str] | None = None,
    x: str | None = None,
    y: str | None = None,
    at: dict[str, str] | None = None,
) -> dict[str, Figure]:
    """Draw the design maps of a sweep's table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tendrilsim.sweep.read_sweep`.
    manifest : dict
        The folder's ``_sweep.json``.
    which : sequence of str, optional
        Keys of :data:`MAP_QUANTITIES` that are columns of the table. Default (or
        :data:`DEFAULT_MAPS`): outcome, coils and pull for a tendril sweep; :data:`CLIMBER_MAPS`
        for a climber sweep; outcome, wrap angle, energy and time to grasp for a robot sweep (and
        the torque margin where its runs have one).
    x, y : str, optional
        Axis columns for the horizontal and vertical axes (default: the first two that vary).
    at : dict, optional
        Axis column -> value (with units, e.g. ``"2 mm"``) for the other axes of a grid (the
        nearest value is used; default: each one's first value).

    Returns
    -------
    dict of str to matplotlib Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    kind = manifest.get("kind", "tendril")
    if which is None or tuple(which) == DEFAULT_MAPS:
        if kind == "climber":
            which = CLIMBER_MAPS
        elif kind == "robot":
            which = ROBOT_DEFAULT_MAPS
            if "torque_margin" in table and table["torque_margin"].notna().any():
                which = (*which, "torque_margin")
        else:
            which = DEFAULT_MAPS
    available = set(table.columns)
    for w in which:
        if w in MAP_QUANTITIES and w not in available:
            raise InputError(
                f"--maps: {w!r} is not a column of this sweep; it has "
                f"{', '.join(c for c in MAP_QUANTITIES if c in available)}"
            )
        if w not in MAP_QUANTITIES:
            raise InputError(f"--which: unknown map {w!r}; choose from {', '.join(MAP_QUANTITIES)}")
    if len(table) == 0:
        raise InputError("the sweep has no finished scenarios yet: nothing to draw")
    rows, ax_x, ax_y, note = _choose(table, manifest, x, y, at)
    xlabel, fx = _axis_display(ax_x)
    xv = rows[ax_x["column"]].to_numpy(dtype=float) * fx
    if ax_y is not None:
        ylabel, fy = _axis_display(ax_y)
        yv = rows[ax_y["column"]].to_numpy(dtype=float) * fy
    else:
        ylabel, yv = "", np.zeros(len(rows))
    grid = _grid(xv, yv)
    outcome = rows["outcome"].astype(object).where(rows["error"].isna(), "invalid")
    outcome = outcome.fillna("invalid").to_numpy()
    name = manifest.get("name", "sweep")
    figs: dict[str, Figure] = {}
    for w in which:
        title, unit, factor = MAP_QUANTITIES[w]
        fig, ax = plt.subplots(figsize=(7.2, 5.2), layout="constrained")
        if w == "outcome":
            present = [o for o in OUTCOME_COLOURS if o in set(outcome.tolist())]
            present += sorted(set(outcome.tolist()) - set(present))
            extra = iter(plt.get_cmap("tab10").colors)  # type: ignore[attr-defined]
            colours = [OUTCOME_COLOURS.get(o) or next(extra) for o in present]
            code = np.array([present.index(o) for o in outcome], dtype=float)
            cmap = ListedColormap(colours)
            if grid is not None:
                xe, ye, (iy, ix) = grid
                img = np.full((len(ye) - 1, len(xe) - 1), np.nan)
                img[iy, ix] = code
                ax.pcolormesh(xe, ye, img, cmap=cmap, vmin=-0.5, vmax=len(present) - 0.5)
            else:
                ax.scatter(xv, yv, c=[colours[int(k)] for k in code], s=18, edgecolors="none")
            handles = [
                Patch(facecolor=c, edgecolor="0.3", label=f"{o} ({int((outcome == o).sum())})")
                for o, c in zip(present, colours, strict=True)
            ]
            ax.legend(
                handles=handles, title="outcome (scenarios)", loc="upper left",
                bbox_to_anchor=(1.01, 1.0), frameon=False,
            )  # fmt: skip
        else:
            val = rows[w].to_numpy(dtype=float) * factor
            heat = plt.get_cmap("viridis").with_extremes(bad="#E6E6E6")
            finite = val[np.isfinite(val)]
            vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0, 1)
            if grid is not None:
                xe, ye, (iy, ix) = grid
                img = np.full((len(ye) - 1, len(xe) - 1), np.nan)
                img[iy, ix] = val
                mesh: Any = ax.pcolormesh(
                    xe, ye, np.ma.masked_invalid(img), cmap=heat, vmin=vmin, vmax=vmax
                )
            else:
                ok = np.isfinite(val)
                ax.scatter(xv[~ok], yv[~ok], c="#E6E6E6", s=18, edgecolors="none")
                mesh = ax.scatter(
                    xv[ok], yv[ok], c=val[ok], cmap=heat, vmin=vmin, vmax=vmax, s=18,
                    edgecolors="none",
                )  # fmt: skip
            fig.colorbar(mesh, ax=ax, label=f"{title} [{unit}]" if unit else title)
            if not np.isfinite(val).all():
                fig.legend(
                    handles=[Patch(facecolor="#E6E6E6", edgecolor="0.3", label="no value")],
                    loc="outside lower right", frameon=False,
                )  # fmt: skip
        ax.set_xlabel(xlabel)
        if ax_y is not None:
            ax.set_ylabel(ylabel)
        else:
            ax.set_yticks([])
        sub = f" ({note})" if note else ""
        ax.set_title(f"{name}: {title}{sub}\n{len(rows)} scenarios", fontsize=10)
        figs[w] = fig
    return figs


def save_sweep_maps(
    folder: str | Path,
    out_dir: str | Path | None = None,
    fmt: str = "png",
    *,
    dpi: float = 150.0,
    which: tuple[str, ...] | list[str] | None = None,
    x: str | None = None,
    y: str | None = None,
    at: dict[str, str] | None = None,
) -> list[Path]:
    """Draw the maps of a sweep folder into ``out_dir`` (default ``folder/_figures``, a name that
    Parquet readers of the folder skip) as ``map_<quantity>.<fmt>``, each written atomically;
    return the paths."""
    import os

    import matplotlib.pyplot as plt

    from tendrilsim.sweep import read_sweep

    folder = Path(folder)
    table = read_sweep(folder)
    manifest = json.loads((folder / "_sweep.json").read_text(encoding="utf-8"))
    if fmt not in ("png", "svg", "pdf"):
        raise InputError(f"--format: expected png, svg or pdf, got {fmt!r}")
    figs = sweep_maps(table, manifest, which, x=x, y=y, at=at)
    out = Path(out_dir) if out_dir is not None else folder / "_figures"
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for w, fig in figs.items():
        path = out / f"map_{w}.{fmt}"
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        fig.savefig(tmp, format=fmt, dpi=dpi)
        plt.close(fig)
        os.replace(tmp, path)
        paths.append(path)
    return paths
