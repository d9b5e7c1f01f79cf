"""The Python API shows itself: ``dir`` and ``help`` list the public names, ``tendrilsim.load``
reads every kind of file and points each one-kind loader to the right one, every result kind has
``.plot()`` returning a matplotlib figure and a short ``repr``, and the annotations resolve."""

from __future__ import annotations

import importlib
import inspect
import pydoc
import subprocess
import sys
import typing
from pathlib import Path

import pytest

import tendrilsim
from tendrilsim.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"

#: a two-module robot by a post (tests/test_robot_views.py): about a second to run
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

PUBLIC = ("load", "load_scenario", "load_result", "simulate", "simulate_robot",
          "simulate_climber", "load_robot_result", "load_climber_result", "Result", "RobotResult",
          "ClimberResult", "Scenario", "InputError", "robot", "climber", "viz", "export",
          "sweep")  # fmt: skip


def test_dir_lists_the_public_names_without_importing_them() -> None:
    code = (
        "import sys, tendrilsim; names = dir(tendrilsim); "
        "print(sorted(names)); print('tendrilsim.robot' in sys.modules)"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True,
        env={"PYTHONPATH": str(ROOT / "src"), "PATH": ""}, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    listed, loaded = proc.stdout.splitlines()
    for name in PUBLIC:
        assert repr(name) in listed, name
    assert "'importlib'" not in listed and "'TYPE_CHECKING'" not in listed
    assert loaded == "False"  # lazy loading kept


def test_help_lists_the_public_functions_and_classes() -> None:
    text = pydoc.render_doc(tendrilsim, renderer=pydoc.plaintext)
    listed = ("\n    load(path", "\n    simulate_robot(", "\n    class Result(", "viz (package)")
    for name in listed:
        assert name in text, name


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    from tendrilsim.climber import load_climber_scenario, simulate_climber
    from tendrilsim.robot import load_robot_scenario, simulate_robot

    d = tmp_path_factory.mktemp("api")
    robot_toml = d / "robot.toml"
    robot_toml.write_text(ROBOT)
    tendrilsim.simulate(tendrilsim.load_scenario(EX / "paper_case1.toml")).save(d / "tendril")
    simulate_robot(load_robot_scenario(robot_toml)).save(d / "robot")
    simulate_climber(load_climber_scenario(EX / "climb_pole.toml")).save(d / "climber")
    return {"robot.toml": robot_toml, "tendril": d / "tendril", "robot": d / "robot",
            "climber": d / "climber"}  # fmt: skip


def test_load_recognises_every_kind(runs: dict[str, Path]) -> None:
    from tendrilsim.climber import ClimberResult, ClimberScenario
    from tendrilsim.result import Result
    from tendrilsim.robot import RobotResult, RobotScenario
    from tendrilsim.scenario import Scenario
    from tendrilsim.sweep import Sweep

    assert type(tendrilsim.load(EX / "paper_case1.toml")) is Scenario
    assert type(tendrilsim.load(runs["robot.toml"])) is RobotScenario
    assert type(tendrilsim.load(EX / "climb_pole.toml")) is ClimberScenario
    assert type(tendrilsim.load(EX / "sweep_climb_trellis.toml")) is Sweep
    assert type(tendrilsim.load(runs["tendril"])) is Result
    assert type(tendrilsim.load(runs["tendril"] / "summary.json")) is Result
    assert type(tendrilsim.load(runs["robot"])) is RobotResult
    assert type(tendrilsim.load(runs["climber"] / "result.npz")) is ClimberResult
    with pytest.raises(InputError, match=r"nothing\.toml: no such file or folder"):
        tendrilsim.load(runs["tendril"] / "nothing.toml")


def test_one_kind_loaders_point_to_the_right_one(runs: dict[str, Path]) -> None:
    from tendrilsim.climber import load_climber_scenario
    from tendrilsim.robot import load_robot_scenario
    from tendrilsim.sweep import load_sweep

    with pytest.raises(InputError, match=r"a robot file, not a tendril scenario: read it with "
                       r"tendrilsim\.robot\.load_robot_scenario\(\)"):  # fmt: skip
        tendrilsim.load_scenario(runs["robot.toml"])
    with pytest.raises(InputError, match=r"a climber file, .*load_climber_scenario\(\)"):
        tendrilsim.load_scenario(EX / "climb_pole.toml")
    with pytest.raises(InputError, match=r"a sweep file, .*tendrilsim\.sweep\.load_sweep\(\)"):
        tendrilsim.load_scenario(EX / "sweep_robot_pole.toml")
    with pytest.raises(InputError, match=r"a tendril file, not a robot .*load_scenario\(\)"):
        load_robot_scenario(EX / "paper_case1.toml")
    with pytest.raises(InputError, match=r"a robot file, not a climber .*load_robot_scenario"):
        load_climber_scenario(runs["robot.toml"])
    with pytest.raises(InputError, match=r"a robot result, .*tendrilsim\.robot\.load_robot_res"):
        tendrilsim.load_result(runs["robot"])
    with pytest.raises(InputError, match=r"a climber result, .*load_climber_result"):
        tendrilsim.load_result(runs["climber"])
    assert load_sweep(EX / "sweep_robot_pole.toml").kind == "robot"
    sweep_folder = runs["tendril"].parent / "sweep"
    sweep_folder.mkdir()
    (sweep_folder / "_sweep.json").write_text("{}")
    with pytest.raises(InputError, match=r"a sweep folder, not a result: .*read_sweep"):
        tendrilsim.load_result(sweep_folder)


@pytest.mark.parametrize(
    ("kind", "which"),
    [("tendril", None), ("tendril", "coiling"), ("robot", None), ("robot", "history"),
     ("climber", None), ("climber", "history")],
)  # fmt: skip
def test_plot_returns_a_figure_on_every_result_kind(
    runs: dict[str, Path], kind: str, which: str | None
) -> None:
    from matplotlib.figure import Figure

    result = tendrilsim.load(runs[kind])
    fig = result.plot() if which is None else result.plot(which)
    assert isinstance(fig, Figure) and fig.axes
    name = type(result).__name__
    with pytest.raises(ValueError, match=rf"{name}\.plot: unknown figure 'spiral'; choose one"):
        result.plot("spiral")


def test_plot_draws_the_view_floors_figure(runs: dict[str, Path]) -> None:
    from tendrilsim.viz import robot as viz_robot

    r = tendrilsim.load(runs["robot"])
    a, b = r.plot("pose", k=0), viz_robot.figure_robot_pose(r, k=0)
    assert [ax.get_title() for ax in a.axes] == [ax.get_title() for ax in b.axes]
    assert [len(ax.lines) for ax in a.axes] == [len(ax.lines) for ax in b.axes]


@pytest.mark.parametrize("kind", ["tendril", "robot", "climber"])
def test_repr_is_one_short_line(runs: dict[str, Path], kind: str) -> None:
    result = tendrilsim.load(runs[kind])
    text = repr(result)
    assert "\n" not in text and "array(" not in text and len(text) < 240, text
    assert text.startswith(type(result).__name__ + "(scenario=")
    assert f"outcome={result.outcome!r}" in text
    n = int(result.time.shape[0])
    assert f"samples={n}," in text
    assert f"to {float(result.time[-1]):.4g} s" in text


#: modules whose public names are annotated for users
HINTED = ("tendrilsim", "tendrilsim.kinematics", "tendrilsim.geometry", "tendrilsim.mechanics",
          "tendrilsim.mechanics.sma", "tendrilsim.mechanics.materials", "tendrilsim.trajectory",
          "tendrilsim.shapes", "tendrilsim.behaviour.control", "tendrilsim.behaviour.simulator",
          "tendrilsim.robot", "tendrilsim.climber", "tendrilsim.viz", "tendrilsim.viz.robot",
          "tendrilsim.viz.climber", "tendrilsim.export", "tendrilsim.units", "tendrilsim.errata",
          "tendrilsim.scenario", "tendrilsim.result", "tendrilsim.sweep",
          "tendrilsim.summary")  # fmt: skip


def test_type_hints_resolve() -> None:
    from matplotlib.figure import Figure

    bad = []
    for module in HINTED:
        mod = importlib.import_module(module)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            targets = [obj]
            if inspect.isclass(obj):
                targets += [v for k, v in vars(obj).items() if inspect.isfunction(v)]
            for t in targets:
                if inspect.isfunction(t) or inspect.isclass(t):
                    try:
                        typing.get_type_hints(t)
                    except Exception as exc:
                        bad.append(f"{module}.{name}: {exc}")
    assert bad == []
    hints = typing.get_type_hints(tendrilsim.viz.plot, include_extras=True)
    assert hints["result"] is tendrilsim.Result
    assert "matplotlib.figure.Figure" in str(hints["return"])
    assert Figure.__name__ == "Figure"
