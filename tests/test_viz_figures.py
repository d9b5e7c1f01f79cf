"""The static figures: they draw what the geometry says, where it says, for both paper cases."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.result import Result

pytest.importorskip("matplotlib")

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from mpl_toolkits.mplot3d import proj3d

from tendrilsim import viz
from tendrilsim.viz import _scene as S
from tendrilsim.viz import _style as C

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
DPI = 60


@pytest.fixture(scope="module")
def case1() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case1_ideal.toml"))


@pytest.fixture(scope="module")
def case2() -> Result:
    return tendrilsim.simulate(tendrilsim.load_scenario(EXAMPLES / "paper_case2.toml"))


def _draw(fig) -> np.ndarray:
    fig.set_dpi(DPI)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].astype(float)


def _pixels(ax, P_m: np.ndarray, height: int) -> np.ndarray:
    """Pixel (row, col) of world points (m) in a drawn 3D axes."""
    P = P_m * C.MM
    xs, ys, _ = proj3d.proj_transform(P[:, 0], P[:, 1], P[:, 2], ax.get_proj())
    xy = ax.transData.transform(np.column_stack([xs, ys]))
    return np.column_stack([height - xy[:, 1], xy[:, 0]])


def _near_colour(img: np.ndarray, colour: str, tol: float = 40.0) -> np.ndarray:
    rgb = np.array(to_rgb(colour)) * 255
    return np.linalg.norm(img - rgb, axis=2) < tol


def test_all_figures_that_apply(case1: Result, case2: Result):
    assert viz.available_figures(case1) == [
        "circumnutation", "touch", "coiling", "free_coiling", "trajectory", "joint_angles",
    ]  # fmt: skip
    assert viz.available_figures(case2) == [
        "circumnutation", "touch", "trajectory", "joint_angles",
    ]  # fmt: skip
    figs = viz.plot(case2)
    assert list(figs) == viz.available_figures(case2)
    for fig in figs.values():
        assert fig.axes and fig.get_suptitle().startswith("paper case 2")


def test_result_plot_is_one_figure(case2: Result):
    from matplotlib.figure import Figure

    fig = case2.plot()  # the tip's trajectory, by default
    assert isinstance(fig, Figure)
    assert fig.get_suptitle() == viz.figure_trajectory(case2).get_suptitle()
    with pytest.raises(ValueError, match=r"Result\.plot: unknown figure 'all'.*draws them all"):
        case2.plot("all")


def test_touch_figure_puts_the_tendril_where_it_is(case1: Result):
    """The tendril's colour covers the projected FC part, and appears nowhere else in the view."""
    fig = viz.figure_touch(case1)
    img = _draw(fig)
    ax = fig.axes[0]
    H = img.shape[0]
    t = case1.summary["first_contact"]["time"]
    shape = S.tendril_shape(case1, t, S.supports_of(case1))
    # points along the FC part, away from the markers at its ends
    a, b = shape.fc[0], shape.fc[-1]
    s = np.linspace(0.15, 0.85, 60)[:, None]
    P = a + s * (b - a)
    hidden = S.occluded(P, viz._figures.Scene3D(case1).view, S.supports_of(case1))
    rc = np.rint(_pixels(ax, P[~hidden], H)).astype(int)
    green = _near_colour(img, C.TENDRIL)
    hits = [green[r - 2 : r + 3, c - 2 : c + 3].any() for r, c in rc]
    assert np.mean(hits) > 0.95
    # ... and nowhere far from that line inside the 3D axes
    bbox = ax.get_window_extent()
    r0, r1 = int(H - bbox.y1), int(H - bbox.y0)
    c0, c1 = int(bbox.x0), int(bbox.x1)
    rows, cols = np.nonzero(green[r0:r1, c0:c1])
    pts = np.column_stack([rows + r0, cols + c0]).astype(float)
    line = _pixels(ax, np.linspace(a, b, 400), H)
    d = np.min(np.linalg.norm(pts[:, None, :] - line[None, ::4, :], axis=2), axis=1)
    assert pts.shape[0] > 50 and np.mean(d < 6.0) > 0.98


def test_coiling_figure_marks_contacts_on_the_support(case1: Result):
    fig = viz.figure_coiling(case1)
    img = _draw(fig)
    H = img.shape[0]
    zoom = fig.axes[1]
    orange = _near_colour(img, C.CONTACT)
    frames = case1.frames_at(case1.fc_start)
    cs = np.array(case1.summary["contact_sections"])
    # the arcs' midpoints, from the state at that time (independently of the figure's sagitta)
    from tendrilsim.kinematics import section_transform

    _, kk, pp, ll = case1.state_at(case1.fc_start)
    mid = np.array([(frames[i] @ section_transform(kk[i], ll[i] / 2, pp[i]))[:3, 3] for i in cs])
    view = viz._figures.Scene3D(case1).view
    seen = ~S.occluded(mid, view, S.supports_of(case1))
    rc = np.rint(_pixels(zoom, mid[seen], H)).astype(int)
    hits = [orange[r - 2 : r + 3, c - 2 : c + 3].any() for r, c in rc]
    assert len(hits) > 10 and np.mean(hits) > 0.9


def test_supports_drawn_as_solids(case2: Result):
    """The 20 mm support covers a wide area of the touch figure in its own colour."""
    fig = viz.figure_touch(case2)
    img = _draw(fig)
    ax = fig.axes[0]
    H = img.shape[0]
    wood = np.linalg.norm(img - np.array(to_rgb(C.SUPPORT)) * 255, axis=2) < 70
    (s,) = S.supports_of(case2)
    c = _pixels(ax, s.center[None, :] + np.array([[0.0, 0.0, 0.02]]), H)[0]
    r, col = int(c[0]), int(c[1])
    assert wood[r - 3 : r + 4, col - 3 : col + 4].mean() > 0.8
    assert wood.mean() > 0.03


def test_different_phases_different_pictures(case1: Result):
    t_search = 0.5 * case1.search_end
    t_coil = 0.5 * (case1.search_end + case1.fc_start)
    t_fc = case1.fc_end
    frames = {
        t: viz.render_frame(case1, t, size=(320, 240), dpi=40) for t in (t_search, t_coil, t_fc)
    }
    imgs = [f.astype(float) for f in frames.values()]
    for i in range(3):
        for j in range(i + 1, 3):
            assert np.mean(np.abs(imgs[i] - imgs[j])) > 0.5
    again = viz.render_frame(case1, t_coil, size=(320, 240), dpi=40)
    np.testing.assert_array_equal(again, frames[t_coil])


def test_free_coiling_figure_draws_the_spring(case1: Result):
    fig = viz.figure_free_coiling(case1)
    img = _draw(fig)
    spring = _near_colour(img, C.SPRING, 60) | _near_colour(img, C.SPRING_2, 60)
    assert spring[:, : img.shape[1] * 2 // 3].mean() > 0.003
    # the right panel holds the lengths: l0 and l1 as in the summary
    texts = " ".join(t.get_text() for t in fig.axes[2].texts)
    f = case1.summary["free_coiling"]
    assert f"l0 = {f['l0'] * 1e3:.2f} mm" in texts and f"l1 = {f['l1'] * 1e3:.2f} mm" in texts


def test_joint_angles_heatmap_matches_bending(case1: Result):
    fig = viz.figure_joint_angles(case1, samples=50)
    im = fig.axes[1].images[0]
    data = np.asarray(im.get_array())
    final = np.degrees(np.abs(case1.curvature) * case1.section_length)
    np.testing.assert_allclose(data[:, -1], final, atol=1e-9)


def test_save_formats(case2: Result, tmp_path: Path):
    from PIL import Image

    (png,) = viz.save_figures(case2, tmp_path, "png", which="trajectory", dpi=40)
    with Image.open(png) as im:
        assert im.size[0] > 100 and im.size[1] > 100
    (svg,) = viz.save_figures(case2, tmp_path, "svg", which=["trajectory"])
    assert "<svg" in svg.read_text()[:1000]
    (pdf,) = viz.save_figures(case2, tmp_path, "pdf", which=["trajectory"])
    assert pdf.read_bytes()[:4] == b"%PDF"
    with pytest.raises(ValueError, match="format must be png, svg or pdf"):
        viz.save_figures(case2, tmp_path, "bmp")


def test_bad_names(case2: Result):
    with pytest.raises(ValueError, match="unknown figure"):
        viz.plot(case2, "spiral")
    with pytest.raises(ValueError, match="no coiling"):
        viz.plot(case2, "coiling")
    with pytest.raises(ValueError, match="no free coiling"):
        viz.plot(case2, ["free_coiling"])
