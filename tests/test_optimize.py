"""Optimisation under constraints: the file, the margins and objectives pymoo is given (by hand),
the binding constraint, the scenario files, seeded sampling, and a run on a real Dask cluster
that resumes after kill -9 and after Ctrl-C to the same designs as an uninterrupted run."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tendrilsim import _toml
from tendrilsim.errors import InputError
from tendrilsim.optimize import load_optimize, optimize_from_dict
from tendrilsim.optimize._report import binding, dump_toml, scenario_of
from tendrilsim.optimize._run import MISSING, NO_VALUE, design_rows, margins
from tendrilsim.sweep._design import unit_samples

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1.toml"
ROBOT = ROOT / "examples" / "robot_pole.toml"
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}

TENDRIL = f"""
scenario = "{CASE1.as_posix()}"
name = "small"
[[variable]]
field = "tendril.length"
range = ["35 mm", "70 mm"]
[[variable]]
field = "tendril.sections"
range = [20, 40]
[[variable]]
name = "r"
logrange = ["0.5 mm", "3 mm"]
[derived]
"support.0.radius" = "r"
[[constraint]]
column = "outcome"
in = ["grasped"]
[[constraint]]
column = "coils"
min = 1.0
[[objective]]
maximize = "coils"
[[objective]]
minimize = "first_contact_arclength"
[optimizer]
population = 6
generations = 3
seed = 7
"""


def spec_of(tmp_path: Path, text: str, name: str = "opt.toml") -> Any:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return load_optimize(p)


def test_variables_are_parsed_by_the_sweep_parser(tmp_path: Path) -> None:
    sp = spec_of(tmp_path, TENDRIL)
    assert [a.column for a in sp.design.axes] == ["tendril.length", "tendril.sections", "r"]
    length, sections, r = sp.design.axes
    assert length.bounds == pytest.approx((0.035, 0.070)) and not length.log
    assert sections.kind == "integer"
    assert r.log and r.bounds == pytest.approx((5e-4, 3e-3))
    assert sp.budget == 6 * 3
    # unit-cube corners map to the bounds; the log variable's middle is the geometric mean
    rows = design_rows(sp, np.array([[0.0, 0.0, 0.5], [1.0, 1.0, 1.0]]), 10)
    assert [r_.index for r_ in rows] == [10, 11]
    assert rows[0].columns["tendril.length"] == pytest.approx(0.035)
    assert rows[0].columns["tendril.sections"] == 20
    assert rows[0].columns["r"] == pytest.approx(math.sqrt(5e-4 * 3e-3))
    assert rows[1].columns["tendril.length"] == pytest.approx(0.070)
    assert rows[1].columns["tendril.sections"] == 40
    assert (("support", 0, "radius"), f"{3e-3!r} m") in rows[1].overrides


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (('maximize = "coils"', 'maximize = "torque"'), "'torque': not a numeric result"),
        (("min = 1.0", 'min = "1 mm"'), r"coils is a plain number .*got '1 mm'"),
        (("min = 1.0", 'max = "material"'), "'material' is the alloy's own rule"),
        (('in = ["grasped"]', "max = 2"), r"outcome is a word; .* not max = 2"),
        (('range = ["35 mm", "70 mm"]', 'range = ["35 s", "70 s"]'), "variable 1"),
        (("population = 6", "population = 1"), r"optimizer.population: .* 2..100,000, got 1"),
        (("algorithm", "algorithm"), ""),
    ],
)
def test_bad_files_name_the_field_and_the_value(tmp_path: Path, edit: Any, match: str) -> None:
    text = TENDRIL.replace(*edit)
    if not match:
        text = TENDRIL.replace("[optimizer]", '[optimizer]\nalgorithm = "cmaes"')
        match = "optimizer.algorithm: expected 'nsga2', 'nsga3' or 'tpe', got 'cmaes'"
    with pytest.raises(InputError, match=match):
        spec_of(tmp_path, text)


def test_scenes_may_not_set_what_the_variables_set(tmp_path: Path) -> None:
    text = TENDRIL + '[scenes]\n[[scenes.axis]]\nfield = "support.0.radius"\nvalues = ["1 mm"]\n'
    with pytest.raises(InputError, match=r"scenes set support.0.radius, which the variables"):
        spec_of(tmp_path, text)


def test_robot_constraints_read_the_material_rule(tmp_path: Path) -> None:
    text = f"""
scenario = "{ROBOT.as_posix()}"
[[variable]]
field = "robot.module.lever_arm"
range = ["4 mm", "20 mm"]
[[constraint]]
column = "peak_spring_stress"
max = "material"
[[constraint]]
column = "peak_temperature"
max = "material"
[[constraint]]
column = "hold_force"
min = "2 N"
[[constraint]]
column = "mass"
max = "2000 g"
[[constraint]]
column = "outcome"
in = ["grasped"]
[[objective]]
minimize = "energy"
"""
    sp = spec_of(tmp_path, text)
    stress, temp, hold, mass, outcome = sp.constraints
    assert (stress.limit_column, temp.limit_column) == ("allowed_stress", "temperature_limit")
    assert hold.kind == "min" and hold.limit == pytest.approx(2.0) and hold.unit == "N"
    assert mass.limit == pytest.approx(2.0)  # 2000 g in kg
    assert outcome.allowed == ("grasped",)
    with pytest.raises(InputError, match=r"unknown outcome\(s\) 'grasp'"):
        spec_of(tmp_path, text.replace('in = ["grasped"]', 'in = ["grasp"]'))


def _runs(rows: list[dict[str, Any]]) -> Any:
    import pandas as pd

    return pd.DataFrame(rows)


def test_margins_and_objectives_by_hand(tmp_path: Path) -> None:
    pytest.importorskip("pandas")
    text = TENDRIL + '[scenes]\n[[scenes.axis]]\nfield = "support.0.center.0"\n'
    text += 'values = ["8 mm", "12 mm"]\n'
    sp = spec_of(tmp_path, text)
    assert sp.n_scenes == 2
    base = {"first_contact_arclength": 0.01, "error": None}
    runs = _runs(
        [
            # design 0: grasps in both scenes, coils 2.0 and 1.5 (worst 1.5)
            {**base, "outcome": "grasped", "coils": 2.0, "first_contact_arclength": 0.02},
            {**base, "outcome": "grasped", "coils": 1.5},
            # design 1: one scene slips; coils 0.5 (short of 1 by half the bound)
            {**base, "outcome": "grasped", "coils": 3.0},
            {**base, "outcome": "slipped", "coils": 0.5},
            # design 2: the second scene is invalid (no values)
            {**base, "outcome": "grasped", "coils": 1.2},
            {
                "outcome": None,
                "coils": float("nan"),
                "first_contact_arclength": float("nan"),
                "error": "scenario 5: bad",
            },
        ]
    )
    F, G = margins(sp, runs)
    # objectives: maximize coils -> pymoo minimises -worst (the smallest over the scenes);
    # minimize arclength -> the largest over the scenes
    assert F[0].tolist() == [-1.5, 0.02]
    assert F[1].tolist() == [-0.5, 0.01]
    assert F[2].tolist() == [NO_VALUE, NO_VALUE]
    # constraints: outcome (0 holds / 1), coils >= 1 as (1 - coils) / 1, valid and defined
    assert G[0].tolist() == [0.0, -0.5, 0.0]
    assert G[1].tolist() == [1.0, 0.5, 0.0]
    assert G[2].tolist() == [1.0, MISSING, 1.0]


def test_binding_constraint_and_by_how_much(tmp_path: Path) -> None:
    pytest.importorskip("pandas")
    from tendrilsim.optimize._report import _designs

    sp = spec_of(tmp_path, TENDRIL)
    base = {"tendril.length": 0.05, "tendril.sections": 30, "r": 1e-3, "error": None,
            "first_contact_arclength": 0.01, "scene_index": 0, "generation": 0}  # fmt: skip
    runs = _runs(
        [
            {**base, "design": 0, "scenario": 0, "outcome": "slipped", "coils": 0.2},
            {**base, "design": 1, "scenario": 1, "outcome": "grasped", "coils": 0.75},
        ]
    )
    designs = _designs(sp, runs)
    assert not designs["feasible"].any()
    b = binding(sp, designs, runs)
    assert b is not None and b["design"] == 1  # least violation: 0.25 against 1 + 0.8
    (item,) = b["violated"]
    assert item["constraint"] == "coils >= 1 turns"
    assert item["value"] == 0.75 and item["limit"] == 1.0 and item["by"] == pytest.approx(0.25)


def test_scenario_files_are_toml_that_loads_as_the_design(tmp_path: Path) -> None:
    from tendrilsim.scenario import scenario_from_dict

    sp = spec_of(tmp_path, TENDRIL)
    raw = scenario_of(sp, [1.0, 0.0, 1.0])
    text = dump_toml(raw, "a header\nof two lines")
    assert text.startswith("# a header\n# of two lines\n")
    back = _toml.loads(text)
    assert back == raw
    sc = scenario_from_dict(back)
    assert sc.tendril.length == pytest.approx(0.070)
    assert sc.tendril.sections == 20
    assert sc.support[0].radius == pytest.approx(3e-3)


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_sampling_is_seeded_and_from_scipy_qmc(method: str) -> None:
    from scipy.stats import qmc

    a = unit_samples(method, 16, 3, 42)
    assert np.array_equal(a, unit_samples(method, 16, 3, 42))
    assert not np.array_equal(a, unit_samples(method, 16, 3, 43))
    assert a.shape == (16, 3) and ((a >= 0) & (a < 1)).all()
    if method == "lhs":  # one point in each of the 16 strata of every axis
        for j in range(3):
            assert sorted((a[:, j] * 16).astype(int)) == list(range(16))
        ref = qmc.LatinHypercube(d=3, rng=np.random.default_rng(42)).random(16)
        assert np.array_equal(a, ref)
    if method == "sobol":  # 16 = 2^4 points: each axis's 16 strata hold one point each
        for j in range(3):
            assert sorted((a[:, j] * 16).astype(int)) == list(range(16))


def _cmd(spec: Path, out: Path) -> list[str]:
    return [sys.executable, "-m", "tendrilsim", "optimize", str(spec), "-o", str(out),
            "--workers", "2", "--quiet", "--no-figures"]  # fmt: skip


def _same_designs(a: Path, b: Path) -> None:
    import pandas as pd

    da = pd.read_parquet(a / "_designs.parquet")
    db = pd.read_parquet(b / "_designs.parquet")
    assert len(da) == len(db) == 18
    assert da.equals(db)
    ra = pd.read_parquet(a).sort_values("scenario").drop(columns="run_time")
    rb = pd.read_parquet(b).sort_values("scenario").drop(columns="run_time")
    assert ra.reset_index(drop=True).equals(rb.reset_index(drop=True))


def test_run_resumes_after_kill_9_and_ctrl_c_to_the_same_designs(tmp_path: Path) -> None:
    pytest.importorskip("pymoo")
    pytest.importorskip("distributed")
    psutil = pytest.importorskip("psutil")
    import pandas as pd

    spec = tmp_path / "opt.toml"
    spec.write_text(TENDRIL, encoding="utf-8")
    whole = tmp_path / "whole"
    done = subprocess.run(_cmd(spec, whole), env=ENV, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    df = pd.read_parquet(whole)
    assert sorted(df["scenario"]) == list(range(18))
    assert sorted(df["generation"].unique()) == [0, 1, 2]

    for sig, code in ((signal.SIGKILL, -9), (signal.SIGINT, 130)):
        out = tmp_path / f"cut{int(sig)}"
        proc = subprocess.Popen(_cmd(spec, out), env=ENV, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE,  # SIGINT at its default in the child
                                preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
                                )  # fmt: skip
        children: list[Any] = []
        try:
            deadline = time.monotonic() + 200
            while len(list(out.glob("part-*.parquet"))) < 1:
                assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
                assert time.monotonic() < deadline, "the optimisation made no progress"
                children = psutil.Process(proc.pid).children(recursive=True) or children
                time.sleep(0.01)
            proc.send_signal(sig)
            assert proc.wait(timeout=60) == code
            psutil.wait_procs(children, timeout=15)
        finally:
            if proc.poll() is None:
                proc.kill()
            for c in children:
                if c.is_running():
                    c.kill()
        assert 1 <= len(list(out.glob("part-*.parquet"))) < 3
        again = subprocess.run(_cmd(spec, out), env=ENV, capture_output=True, text=True,
                               timeout=300)  # fmt: skip
        assert again.returncode == 0, again.stderr
        _same_designs(whole, out)


def test_a_file_of_another_optimisation_is_refused(tmp_path: Path) -> None:
    pytest.importorskip("pymoo")
    pytest.importorskip("distributed")
    from tendrilsim.sweep._store import SweepStore

    sp = spec_of(tmp_path, TENDRIL)
    out = tmp_path / "out"
    SweepStore.open(out, sp.store_sweep()).close()
    other = spec_of(tmp_path, TENDRIL.replace("seed = 7", "seed = 8"), "other.toml")
    with pytest.raises(InputError, match="holds another sweep"):
        SweepStore.open(out, other.store_sweep())


def test_optimize_from_dict_needs_an_objective(tmp_path: Path) -> None:
    data = _toml.loads(TENDRIL)
    del data["objective"]
    with pytest.raises(InputError, match=r"give at least one \[\[objective\]\]"):
        optimize_from_dict(data, "x.toml", tmp_path)


def test_hold_force_absent_from_the_summary_is_a_clear_error(tmp_path: Path) -> None:
    pytest.importorskip("pandas")
    from tendrilsim.optimize._run import check_reported

    text = f"""
scenario = "{ROBOT.as_posix()}"
[[variable]]
field = "robot.module.lever_arm"
range = ["4 mm", "20 mm"]
[[constraint]]
column = "hold_force"
min = "2 N"
[[objective]]
minimize = "energy"
"""
    sp = spec_of(tmp_path, text)
    nan = float("nan")
    check_reported(sp, _runs([{"outcome": "underpowered", "hold_force": nan}]))  # no grasp yet
    check_reported(sp, _runs([{"outcome": "grasped", "hold_force": 3.0}]))  # reported
    with pytest.raises(InputError, match=r"hold_force: .* does not report grasp.hold_force"):
        check_reported(sp, _runs([{"outcome": "grasped", "hold_force": nan}]))


def test_cli_bad_file_exits_2_without_a_traceback(tmp_path: Path) -> None:
    from tendrilsim.cli import main

    p = tmp_path / "bad.toml"
    p.write_text(TENDRIL.replace('minimize = "first_contact_arclength"', 'minimize = "speed"'))
    assert main(["optimize", str(p), "-o", str(tmp_path / "o")]) == 2
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("algorithm", ["nsga2", "nsga3", "tpe"])
def test_the_optimisers_replay_the_same_designs_from_the_same_results(
    tmp_path: Path, algorithm: str
) -> None:
    # resuming reruns the seeded optimiser over the stored results: it must ask the same points
    pytest.importorskip("pymoo")
    if algorithm == "tpe":
        pytest.importorskip("optuna")
    text = TENDRIL.replace("[optimizer]", f'[optimizer]\nalgorithm = "{algorithm}"')
    sp = spec_of(tmp_path, text)
    from tendrilsim.optimize._run import Asker

    def fake(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # a smooth two-objective problem with one constraint in the unit cube
        F = np.column_stack([X[:, 0] ** 2 + X[:, 1], (1 - X[:, 0]) ** 2 + X[:, 2]])
        G = np.column_stack([0.5 - X[:, 1] - X[:, 2], np.zeros(len(X)), np.zeros(len(X))])
        return F, G

    asked = []
    for _ in range(2):
        a = Asker.of(sp)
        xs = []
        while a.has_next():
            X = a.ask()
            xs.append(X.copy())
            a.tell(*fake(X))
        asked.append(xs)
    assert len(asked[0]) == sp.generations
    for x0, x1 in zip(*asked, strict=True):
        assert x0.shape == (sp.population, 3)
        assert np.array_equal(x0, x1)
    # the first population is the file's Latin hypercube for both libraries
    from tendrilsim.sweep._design import unit_samples

    assert np.allclose(asked[0][0], unit_samples("lhs", sp.population, 3, sp.seed))


def test_a_scene_may_set_a_field_the_base_leaves_at_its_default(tmp_path: Path) -> None:
    # paper_case1.toml has no [output] table: the scene's field is set on the design's scenario
    text = TENDRIL + (
        '[scenes]\n[[scenes.axis]]\nfield = "output.samples_per_period"\nvalues = [40, 80]\n'
    )
    sp = spec_of(tmp_path, text)
    from tendrilsim.scenario import scenario_from_dict
    from tendrilsim.sweep._spec import set_path

    rows = design_rows(sp, np.array([[0.5, 0.5, 0.5]]), 0)
    assert len(rows) == 2
    raw = sp.design.prepared
    for path, value in rows[1].overrides:
        raw = set_path(raw, path, value)
    assert scenario_from_dict(raw).output.samples_per_period == 80


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("optimize_*.toml")))
def test_the_example_files_are_valid(path: Path, capsys: Any) -> None:
    from tendrilsim.cli import main

    if path.name == "optimize_robot_base.toml":  # the robot files' base scenario
        return
    assert main(["validate", str(path)]) == 0
    assert "valid optimisation: " in capsys.readouterr().out


def test_a_sobol_sweep_design_is_seeded(tmp_path: Path) -> None:
    from tendrilsim.sweep import Design, load_sweep

    body = f"""
scenario = "{CASE1.as_posix()}"
[[axis]]
field = "support.0.radius"
range = ["0.5 mm", "3 mm"]
[[axis]]
field = "tendril.sections"
range = [20, 60]
[design]
method = "sobol"
count = 8
seed = 11
"""
    path = tmp_path / "s.toml"
    path.write_text(body, encoding="utf-8")
    a, b = Design(load_sweep(path)), Design(load_sweep(path))
    rows = [a.row(i).columns for i in range(8)]
    assert rows == [b.row(i).columns for i in range(8)]
    u = unit_samples("sobol", 8, 2, 11)  # the design is scipy's scrambled Sobol' points
    assert [r["support.0.radius"] for r in rows] == pytest.approx(list(5e-4 + u[:, 0] * 2.5e-3))
    assert sorted((u[:, 0] * 8).astype(int)) == list(range(8))  # 2^3 points: balanced
