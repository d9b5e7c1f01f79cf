"""Output ownership (tendrilsim._io): manifests, atomic sets, locks, and faults (kill -9)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tendrilsim import _io, load_result
from tendrilsim.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"
CASE2 = ROOT / "examples" / "paper_case2.toml"
SRC = str(ROOT / "src")


def _env(**extra: str) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=SRC, MPLBACKEND="Agg")
    env.update(extra)
    return env


def _cli(*args: str, **env: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "tendrilsim", *args],
        env=_env(**env),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(pred, timeout: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    end = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > end:
            raise AssertionError("timed out waiting for the child process")
        time.sleep(0.05)


def _staging(d: Path) -> list[Path]:
    return [p for p in d.iterdir() if p.name.startswith(_io.TMP_PREFIX)] if d.is_dir() else []


def _staged_complete(d: Path, names: tuple[str, ...]) -> bool:
    return any(all((s / n).is_file() for n in names) for s in _staging(d))


# -------------------------------------------------------------------------------------------------
def test_only_tendrilsims_files_are_replaced(tmp_path: Path) -> None:
    d = tmp_path / "out"
    _io.write_text(d / "a.txt", "one")
    (d / "mine.txt").write_text("the user's")
    _io.write_text(d / "a.txt", "two")  # ours: replaced
    assert (d / "a.txt").read_text() == "two" and (d / "mine.txt").read_text() == "the user's"
    with pytest.raises(InputError, match="was not written by tendrilsim"):
        _io.write_text(d / "mine.txt", "x")
    (d / "a.txt").write_text("edited by hand")  # changed since: no longer ours to replace
    with pytest.raises(InputError, match="was changed since tendrilsim wrote it"):
        _io.write_text(d / "a.txt", "three")
    assert (d / "a.txt").read_text() == "edited by hand"
    assert not _staging(d)


def test_check_before_work(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="is a file"):
        _io.check_output_folder(tmp_path / "f" / "sub", ["r"], flag="-o: ")
    with pytest.raises(InputError, match="cannot write here"):
        _io.check_output_file("/proc/x/y.png", flag="-o: ")
    with pytest.raises(InputError, match="was not written by tendrilsim"):
        _io.check_output_file(tmp_path / "f")
    _io.check_output_folder(tmp_path / "new" / "deeper", ["r"])  # creatable: fine
    assert not (tmp_path / "new").exists()  # and nothing was created


def test_permissions_are_the_usual_ones(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        _io.write_text(tmp_path / "d" / "x.txt", "x")
    finally:
        os.umask(old)
    assert (tmp_path / "d").stat().st_mode & 0o777 == 0o755
    assert (tmp_path / "d" / "x.txt").stat().st_mode & 0o777 == 0o644


def test_a_failed_write_leaves_the_previous_set(tmp_path: Path) -> None:
    d = tmp_path / "set"
    with _io.staged(d, ["a", "b"]) as st:
        st.file("a").write_text("a1")
        st.file("b").write_text("b1")
    with pytest.raises(KeyboardInterrupt), _io.staged(d, ["a", "b"]) as st:
        st.file("a").write_text("a2")
        raise KeyboardInterrupt
    assert (d / "a").read_text() == "a1" and (d / "b").read_text() == "b1"
    assert not _staging(d)


def test_stale_staging_is_removed_and_a_committed_one_finished(tmp_path: Path) -> None:
    d = tmp_path / "set"
    with _io.staged(d, ["a", "b"]) as st:
        st.file("a").write_text("a1")
        st.file("b").write_text("b1")
    # a run killed while writing: a staging folder without a commit record
    dead = d / f"{_io.TMP_PREFIX}999999-dead"
    dead.mkdir()
    (dead / "a").write_text("half")
    # a run killed while moving the files in: "a" moved already, "b" not yet
    half = d / f"{_io.TMP_PREFIX}999999-half"
    half.mkdir()
    (half / "b").write_text("b2")
    (half / "COMMIT.json").write_text(json.dumps(["a", "b"]))
    (d / "a").write_text("a2")
    with _io.locked_folder(d):
        pass
    assert (d / "a").read_text() == "a2" and (d / "b").read_text() == "b2"
    assert not _staging(d)
    _io.write_text(d / "b", "b3")  # both are recorded as ours again
    _io.write_text(d / "a", "a3")


def test_a_second_writer_waits_then_gets_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    d = tmp_path / "busy"
    monkeypatch.setattr(_io, "LOCK_WAIT", 0.2)
    with _io.locked_folder(d), pytest.raises(InputError, match="another tendrilsim process"):
        _io.write_text(d / "x", "x")
    _io.write_text(d / "x", "x")  # once released, it goes through


# -------------------------------------------------------------------------------------------------
def test_run_beside_the_users_files_keeps_them(tmp_path: Path) -> None:
    d = tmp_path / "D"
    d.mkdir()
    (d / "scenario.toml").write_text(CASE1.read_text())
    (d / "thesis.tex").write_text("\\section{keep}")
    p = _cli("run", str(d / "scenario.toml"), "-o", str(d), "--quiet")
    assert p.wait(120) == 0, p.stderr.read() if p.stderr else ""
    assert (d / "thesis.tex").read_text() == "\\section{keep}"
    assert (d / "scenario.toml").read_text() == CASE1.read_text()
    assert load_result(d).outcome == "grasped"
    # an unrelated summary.json is refused, not replaced
    e = tmp_path / "E"
    e.mkdir()
    (e / "summary.json").write_text('{"mine": 1}')
    p = _cli("run", str(CASE1), "-o", str(e))
    assert p.wait(120) == 2
    err = p.stderr.read() if p.stderr else ""
    assert "summary.json" in err and "not written by tendrilsim" in err and "Traceback" not in err
    assert sorted(x.name for x in e.iterdir()) == ["summary.json"]


def test_kill_during_save_keeps_the_previous_result(tmp_path: Path) -> None:
    d = tmp_path / "r"
    assert _cli("run", str(CASE2), "-o", str(d), "--quiet").wait(120) == 0
    before = (d / "summary.json").read_bytes()
    p = _cli("run", str(CASE1), "-o", str(d), "--quiet", TENDRILSIM_TEST_PAUSE="staged:60")
    _wait_for(lambda: _staged_complete(d, ("result.npz", "summary.json")))
    os.kill(p.pid, signal.SIGKILL)
    p.wait(30)
    assert (d / "summary.json").read_bytes() == before  # the previous result, whole
    assert load_result(d).outcome == "slipped"
    assert not _staging(d)  # the reader's lock tidied the killed run's staging
    assert _cli("run", str(CASE1), "-o", str(d), "--quiet").wait(120) == 0
    assert load_result(d).outcome == "grasped" and not _staging(d)


def test_kill_while_moving_files_in_is_finished_by_the_next_reader(tmp_path: Path) -> None:
    d = tmp_path / "r"
    assert _cli("run", str(CASE2), "-o", str(d), "--quiet").wait(120) == 0
    p = _cli("run", str(CASE1), "-o", str(d), "--quiet", TENDRILSIM_TEST_PAUSE="committing:60")
    _wait_for(lambda: any((s / "COMMIT.json").is_file() for s in _staging(d)))
    time.sleep(0.2)  # the first file has been moved in; the process sleeps before the second
    os.kill(p.pid, signal.SIGKILL)
    p.wait(30)
    r = load_result(d)  # rolls forward: both files of the new result
    assert r.outcome == "grasped" and r.summary["scenario"] == "paper case 1"
    assert not _staging(d)


def test_kill_during_render_leaves_no_partial_figure(tmp_path: Path) -> None:
    d = tmp_path / "r"
    figs = d / "figures"
    pause = "staged@circumnutation.png:60"  # once every figure is drawn into the staging
    p = _cli("run", str(CASE1), "-o", str(d), "--render", TENDRILSIM_TEST_PAUSE=pause)
    _wait_for(lambda: _staged_complete(figs, ("circumnutation.png", "touch.png")), 300)
    os.kill(p.pid, signal.SIGKILL)
    p.wait(30)
    assert not [x for x in figs.iterdir() if x.suffix == ".png"]  # none, not a 0-byte one
    assert load_result(d).outcome == "grasped"  # the result was complete before the figures
    p = _cli("run", str(CASE1), "-o", str(d), "--render", "--quiet")
    assert p.wait(300) == 0
    pngs = sorted(figs.glob("*.png"))
    assert len(pngs) >= 4 and all(x.stat().st_size > 1000 for x in pngs)
    assert not _staging(d) and not _staging(figs)


def test_concurrent_saves_are_serialised(tmp_path: Path) -> None:
    d = tmp_path / "r"
    procs = [
        _cli("run", str(c), "-o", str(d), "--quiet", TENDRILSIM_TEST_PAUSE="staged:1")
        for c in (CASE1, CASE2)
    ]
    codes = [p.wait(180) for p in procs]
    errs = [p.stderr.read() if p.stderr else "" for p in procs]
    assert codes == [0, 0], errs
    r = load_result(d)
    assert r.outcome in ("grasped", "slipped")
    # both files are of the same run
    npz = np.load(d / "result.npz", allow_pickle=False)
    assert npz["curvature"].shape[0] == r.summary["sections"]
    assert sorted(x.name for x in d.iterdir()) == [_io.MANIFEST, "result.npz", "summary.json"]


def test_a_result_from_before_manifests_is_replaced(tmp_path: Path) -> None:
    # a result folder an older tendrilsim wrote (no manifest) is recognised and replaced; the
    # same names holding something else are refused
    d = tmp_path / "old"
    assert _cli("run", str(CASE2), "-o", str(d), "--quiet").wait(120) == 0
    (d / _io.MANIFEST).unlink()
    assert _cli("run", str(CASE1), "-o", str(d), "--quiet").wait(120) == 0
    assert load_result(d).outcome == "grasped"
    e = tmp_path / "foreign"
    e.mkdir()
    np.savez(e / "result.npz", x=np.arange(3))
    (e / "summary.json").write_text('{"mine": true}')
    p = _cli("run", str(CASE1), "-o", str(e))
    assert p.wait(120) == 2
    assert json.loads((e / "summary.json").read_text()) == {"mine": True}
