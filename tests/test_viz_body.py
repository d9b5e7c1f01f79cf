"""The tendril drawn at its thickness: a tube of its radius, a line at radius 0."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

import tendrilsim
from tendrilsim.scenario import scenario_from_dict

pytest.importorskip("matplotlib")

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(radius_mm: float) -> tendrilsim.Result:
    # case 1 with its body (0.75 mm), and as the paper idealises it (radius 0)
    name = "paper_case1.toml" if radius_mm > 0 else "paper_case1_ideal.toml"
    d = copy.deepcopy(tomllib.loads((EXAMPLES / name).read_text()))
    return tendrilsim.simulate(scenario_from_dict(d))


@pytest.mark.parametrize("radius_mm", [0.75, 0.0])
def test_the_tendril_is_a_tube_of_its_radius(radius_mm: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from tendrilsim.viz._figures import Scene3D

    r = _run(radius_mm)
    assert r.summary["tendril"]["radius"] == pytest.approx(radius_mm * 1e-3)
    sc = Scene3D(r, supports=[])
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    # a straight piece along z inside the scene: the tube's vertices lie radius from its axis
    z = np.linspace(0.0, 5e-3, 20)
    pts = np.c_[np.full(20, 1e-3), np.full(20, 1e-3), z]
    surfaces: list[np.ndarray] = []
    draw = ax.plot_surface

    def record(X: np.ndarray, Y: np.ndarray, Z: np.ndarray, **kw: object) -> object:
        surfaces.append(np.stack([X, Y, Z], axis=-1).reshape(-1, 3))
        return draw(X, Y, Z, **kw)

    ax.plot_surface = record  # type: ignore[method-assign]
    sc.body(ax, pts, "green")
    tubes = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
    if radius_mm == 0.0:
        assert not tubes and len(ax.lines) >= 1
    else:
        assert len(tubes) == 1 and not ax.lines
        V = surfaces[0]  # the mesh's vertices (k, 3), mm
        off = np.hypot(V[:, 0] - 1.0, V[:, 1] - 1.0)
        assert off == pytest.approx(np.full_like(off, radius_mm), abs=1e-9)  # mm, the radius
    plt.close(fig)
