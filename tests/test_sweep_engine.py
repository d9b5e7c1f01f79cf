"""The sweep engine on real Dask clusters: identical rows to single runs, resume after kill -9,
an external scheduler and worker, the stored table and the design maps."""

from __future__ import annotations

import copy
import math
import os
import signal
import socket
import subprocess
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")
psutil = pytest.importorskip("psutil")

import tendrilsim  # noqa: E402
from tendrilsim.scenario import scenario_from_dict  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MPLBACKEND": "Agg"}
RESULTS = ["outcome", "coils", "first_contact_arclength", "wrapped_length", "pull_distance"]

SMALL = f"""
scenario = "{CASE1.as_posix()}"
[[axis]]
field = "support.0.radius"
values = ["0.3 mm", "1 mm", "2.5 mm"]
[[axis]]
field = "tendril.length"
values = ["50 mm", "70 mm"]
[[axis]]
field = "tendril.max_length"
values = ["60 mm", "80 mm"]
"""


def expected(radius: str, length: str, max_length: str) -> dict[str, Any]:
    """One scenario built by hand from the TOML and run with tendrilsim.simulate."""
    d = copy.deepcopy(tomllib.loads(CASE1.read_text()))
    d["support"][0]["radius"] = radius
    d["tendril"]["length"] = length
    d["tendril"]["max_length"] = max_length
    try:
        s = tendrilsim.simulate(scenario_from_dict(d)).summary
    except tendrilsim.errors.InputError as exc:
        return {"error": str(exc)}
    fc = s["free_coiling"]
    return {
        "outcome": s["outcome"],
        "coils": math.nan if s["coils"] is None else s["coils"],
        "first_contact_arclength": (s["first_contact"] or {}).get("arclength", math.nan),
        "wrapped_length": math.nan if s["wrapped_length"] is None else s["wrapped_length"],
        "pull_distance": fc["pull_distance"] if fc and fc["done"] else math.nan,
        "error": None,
    }


def same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Any]:
    tmp = tmp_path_factory.mktemp("small")
    (tmp / "small.toml").write_text(SMALL, encoding="utf-8")
    df = tendrilsim.sweep(tmp / "small.toml", tmp / "out", workers=1, batch=3)
    return tmp, df


def test_small_sweep_rows_equal_single_simulate_calls(small_sweep: tuple[Path, Any]) -> None:
    tmp, df = small_sweep
    assert list(df["scenario"]) == list(range(12))
    assert list(df.columns) == [
        "support.0.radius", "tendril.length", "tendril.max_length", *RESULTS,
        "error", "run_time", "scenario",
    ]  # fmt: skip
    radii, lengths, maxes = ["0.3 mm", "1 mm", "2.5 mm"], ["50 mm", "70 mm"], ["60 mm", "80 mm"]
    k = 0
    for r in radii:
        for ln in lengths:
            for m in maxes:
                row = df.iloc[k]
                # the axes in SI (metres)
                assert row["support.0.radius"] == float(r.split()[0]) * 1e-3
                assert row["tendril.length"] == float(ln.split()[0]) * 1e-3
                want = expected(r, ln, m)
                if want["error"] is not None:
                    # 70 mm with max_length 60 mm: invalid for this combination only
                    assert (ln, m) == ("70 mm", "60 mm")
                    assert "max_length" in row["error"] and pd.isna(row["outcome"])
                else:
                    assert row["error"] is None or pd.isna(row["error"])
                    for c in RESULTS:
                        assert same(row[c], want[c]), (k, c, row[c], want[c])
                k += 1
    assert set(df["outcome"].dropna()) >= {"grasped", "too_thin"}
    # the stored table is the same, read without tendrilsim
    stored = pd.read_parquet(tmp / "out").sort_values("scenario").reset_index(drop=True)
    pd.testing.assert_frame_equal(stored, df)
    assert (tmp / "out" / "_sweep.toml").read_text() == SMALL


def test_units_and_version_are_recorded(small_sweep: tuple[Path, Any]) -> None:
    import json

    import pyarrow.parquet as pq

    tmp, _ = small_sweep
    part = sorted((tmp / "out").glob("part-*.parquet"))[0]
    meta = json.loads(pq.read_schema(part).metadata[b"tendrilsim.sweep"])
    assert meta["tendrilsim"] == tendrilsim.__version__
    assert meta["units"]["support.0.radius"] == "m" and meta["units"]["run_time"] == "s"
    # no value is a Parquet null, not a NaN (SQL readers skip nulls; NaN would poison max())
    table = pq.read_table(tmp / "out")
    coils = table.column("coils")
    assert coils.null_count == int(pd.isna(table.to_pandas()["coils"]).sum()) > 0


def test_rerun_of_a_finished_sweep_runs_nothing(small_sweep: tuple[Path, Any]) -> None:
    from tendrilsim.sweep._engine import last_report

    tmp, df = small_sweep
    again = tendrilsim.sweep(tmp / "small.toml", tmp / "out")
    assert last_report["done_before"] == 12 and "run" not in last_report
    pd.testing.assert_frame_equal(again, df)


def test_a_folder_of_another_sweep_is_refused(small_sweep: tuple[Path, Any]) -> None:
    tmp, _ = small_sweep
    (tmp / "other.toml").write_text(SMALL.replace("2.5 mm", "2 mm"), encoding="utf-8")
    with pytest.raises(tendrilsim.errors.InputError, match="holds another sweep"):
        tendrilsim.sweep(tmp / "other.toml", tmp / "out")
    (tmp / "mine").mkdir()
    (tmp / "mine" / "notes.txt").write_text("mine")
    with pytest.raises(tendrilsim.errors.InputError, match="not a sweep folder"):
        tendrilsim.sweep(tmp / "small.toml", tmp / "mine")
    assert (tmp / "mine" / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize("fmt", ["png", "svg"])
def test_render_draws_the_design_maps(small_sweep: tuple[Path, Any], fmt: str) -> None:
    from tendrilsim.cli import main

    tmp, _ = small_sweep
    out = tmp / f"maps_{fmt}"
    args = ["render", str(tmp / "out"), "-o", str(out), "--format", fmt, "--quiet"]
    assert main([*args, "--x", "support.0.radius", "--at", "tendril.max_length=80 mm"]) == 0
    for name in ("outcome", "coils", "pull_distance"):
        assert (out / f"map_{name}.{fmt}").stat().st_size > 1000
    # the stored table stays readable with the maps written elsewhere
    assert len(pd.read_parquet(tmp / "out")) == 12


def test_map_legend_names_each_outcome(small_sweep: tuple[Path, Any]) -> None:
    import json

    from tendrilsim.viz import sweep_maps

    tmp, df = small_sweep
    manifest = json.loads((tmp / "out" / "_sweep.json").read_text())
    figs = sweep_maps(df, manifest, ["outcome"], x="support.0.radius", y="tendril.length")
    labels = [t.get_text() for t in figs["outcome"].axes[0].get_legend().get_texts()]
    # max_length held at its first value (60 mm): 70 mm rows are invalid
    assert any(lbl.startswith("invalid") for lbl in labels)
    assert any(lbl.startswith("too_thin") for lbl in labels)


def sweep_cmd(sweep: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "tendrilsim", "sweep", str(sweep), "-o", str(out), *extra]


def test_resume_after_kill_9(tmp_path: Path) -> None:
    rng = np.random.default_rng(20150301)
    sweep = tmp_path / "resume.toml"
    sweep.write_text(
        f"""
scenario = "{CASE1.as_posix()}"
[[axis]]
field = "support.0.radius"
linspace = ["0.6 mm", "3 mm", 10]
[[axis]]
field = "support.0.center.0"
linspace = ["6 mm", "14 mm", 12]
""",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    cmd = sweep_cmd(sweep, out, "--workers", "1", "--batch", "5", "--quiet")
    target = int(rng.integers(2, 20))  # kill after this many chunks (of 24) ...
    extra = float(rng.uniform(0.0, 0.05))  # ... and a little later, mid-write or mid-task
    proc = subprocess.Popen(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    children: list[Any] = []
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("part-*.parquet"))) < target:
            assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
            assert time.monotonic() < deadline, "the sweep made no progress"
            children = psutil.Process(proc.pid).children(recursive=True) or children
            time.sleep(0.01)
        time.sleep(extra)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        # the local cluster's worker processes go with it
        _, alive = psutil.wait_procs(children, timeout=15)
        assert not alive, f"worker processes survived the kill: {alive}"
    finally:
        if proc.poll() is None:
            proc.kill()
        for c in children:
            if c.is_running():
                c.kill()
    before = len(list(out.glob("part-*.parquet")))
    assert 0 < before < 24
    done = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    df = pd.read_parquet(out)
    assert sorted(df["scenario"]) == list(range(120))  # none lost, none twice
    assert not list(out.glob(".*tmp"))
    # a few rows, picked at random, against single runs
    base = tomllib.loads(CASE1.read_text())
    for i in rng.choice(120, size=4, replace=False):
        row = df[df["scenario"] == i].iloc[0]
        d = copy.deepcopy(base)
        d["support"][0]["radius"] = float(row["support.0.radius"])
        d["support"][0]["center"][0] = float(row["support.0.center.0"])
        s = tendrilsim.simulate(scenario_from_dict(d)).summary
        assert row["outcome"] == s["outcome"]
        assert same(row["coils"], math.nan if s["coils"] is None else s["coils"])


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_sweep_on_a_real_cluster(small_sweep: tuple[Path, Any], tmp_path: Path) -> None:
    from distributed import Client

    tmp, local = small_sweep
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-m", "dask"]
    procs = []
    try:
        procs.append(
            subprocess.Popen(
                [*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                 "--dashboard-address", ":0", "--no-show"],
                env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            )
        )  # fmt: skip
        procs.append(
            subprocess.Popen(
                [*dask, "worker", address, "--nthreads", "1", "--nworkers", "1",
                 "--host", "127.0.0.1", "--dashboard-address", ":0", "--no-nanny"],
                env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            )
        )  # fmt: skip
        with Client(address, timeout="60s") as c:
            c.wait_for_workers(1, timeout=60)
        out = tmp_path / "cluster"
        p = subprocess.run(
            sweep_cmd(tmp / "small.toml", out, "--scheduler", address, "--quiet"),
            env=ENV, capture_output=True, text=True, timeout=180,
        )  # fmt: skip
        assert p.returncode == 0, p.stderr
    finally:
        for pr in reversed(procs):
            pr.terminate()
        for pr in procs:
            try:
                pr.wait(timeout=15)
            except subprocess.TimeoutExpired:
                pr.kill()
                pr.wait(timeout=5)
    remote = pd.read_parquet(out).sort_values("scenario").reset_index(drop=True)
    cols = [c for c in local.columns if c != "run_time"]
    pd.testing.assert_frame_equal(remote[cols], local[cols])
