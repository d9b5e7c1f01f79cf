"""Views of a saved result: the paper's figures, animations and an interactive 3D viewer.

Views read a :class:`~tendrilsim.result.Result` (from :func:`tendrilsim.simulate` or
:func:`tendrilsim.load_result`); they never re-run a simulation.

- :func:`plot` / :meth:`Result.plot <tendrilsim.result.Result.plot>`: matplotlib figures like the
  paper's Fig. 8 (a-f) and Fig. 9 (a-b); :func:`save_figures` writes them as PNG, SVG or PDF.
- :func:`animate`: the whole run as MP4 or GIF (ffmpeg from the ``imageio-ffmpeg`` package).
- :func:`write_viewer`: one self-contained HTML file with the run in 3D (plotly), a time slider
  and the summary.
- :func:`sweep_maps` / :func:`save_sweep_maps`: design maps of a sweep folder (the outcome over two
  axes, heat maps of coils and pull).

The plotting libraries (matplotlib, plotly, imageio-ffmpeg: ``pip install 'tendrilsim[viz]'``)
are imported only when a view is drawn.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from tendrilsim import _plots
from tendrilsim.viz._animation import animate, render_frame
from tendrilsim.viz._figures import (
    FIGURES,
    available_figures,
    figure_circumnutation,
    figure_coiling,
    figure_free_coiling,
    figure_joint_angles,
    figure_touch,
    figure_trajectory,
    plot,
    save_figures,
)
from tendrilsim.viz._scene import (
    PHASE_LABELS,
    SupportGeometry,
    TendrilShape,
    fc_spring,
    occluded,
    phase_at,
    supports_of,
    tendril_centreline,
    tendril_shape,
)
from tendrilsim.viz._sweep_maps import save_sweep_maps, sweep_maps
from tendrilsim.viz._viewer import viewer_html, write_viewer

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "FIGURES",
    "PHASE_LABELS",
    "SupportGeometry",
    "TendrilShape",
    "animate",
    "available_figures",
    "fc_spring",
    "figure_circumnutation",
    "figure_coiling",
    "figure_free_coiling",
    "figure_joint_angles",
    "figure_touch",
    "figure_trajectory",
    "occluded",
    "phase_at",
    "plot",
    "render_frame",
    "save_figures",
    "save_sweep_maps",
    "supports_of",
    "sweep_maps",
    "tendril_centreline",
    "tendril_shape",
    "viewer_html",
    "write_viewer",
]


# -------------------------------------------------------------------------------------------------
# the figures behind each result's ``.plot()`` (``tendrilsim._plots``: results do not import views)


def _one(name: str, which: Any, allowed: tuple[str, ...]) -> str:
    if not isinstance(which, str) or which not in allowed:
        raise ValueError(
            f"{name}.plot: unknown figure {which!r}; choose one of {', '.join(allowed)}"
            + (" (tendrilsim.viz.plot(result) draws them all)" if name == "Result" else "")
        )
    return which


def _tendril_figure(result: Any, which: str, **kw: Any) -> Figure:
    name = _one("Result", which, tuple(FIGURES))
    return plot(result, name, **kw)[name]


def _robot_figure(result: Any, which: str, **kw: Any) -> Figure:
    from tendrilsim.viz import robot

    fns = {"pose": robot.figure_robot_pose, "history": robot.figure_robot_history}
    return fns[_one("RobotResult", which, tuple(fns))](result, **kw)


def _climber_figure(result: Any, which: str, **kw: Any) -> Figure:
    from tendrilsim.viz import climber

    fns = {"pose": climber.figure_climb_pose, "history": climber.figure_climb_history}
    return fns[_one("ClimberResult", which, tuple(fns))](result, **kw)


_plots.PLOTTERS.add("tendril", _tendril_figure)
_plots.PLOTTERS.add("robot", _robot_figure)
_plots.PLOTTERS.add("climber", _climber_figure)
