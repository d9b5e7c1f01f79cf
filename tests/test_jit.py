"""The interpreted kernels (``TENDRILSIM_JIT=off``) give the compiled kernels' results, bit for bit.

The reference is numba's compiled code, an independent execution of the same source: each
variant below is simulated in two fresh processes, one per mode, and every array of the saved
result and every field of the summary must be identical. Then the CLI's ``--jit auto`` choice:
small runs are interpreted (numba is never imported), large ones compiled, and an interpreted run
that outlasts its budget restarts itself compiled with the same result.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CASE1 = ROOT / "examples" / "paper_case1_ideal.toml"

# (name, scenario edits) -- every coiling law, both methods, both paper cases, a thick tendril,
# 2d circumnutation, an obstacle sphere and a plane beside the support
VARIANTS: dict[str, dict[str, dict[str, object]]] = {
    "case1": {},
    "tight": {"coiling": {"law": "tight"}},
    "touch": {"coiling": {"law": "touch"}},
    "stepping": {"coiling": {"method": "stepping", "angle_step": "0.5 deg"}},
    "case2": {"support0": {"center": ["10 mm", "20 mm", "0 mm"], "radius": "10 mm"}},
    "thick": {"tendril": {"radius": "0.4 mm", "sections": 60}},
    "planar": {"circumnutation": {"mode": "2d"}},
    "sphere": {
        "extra": {"kind": "sphere", "center": ["11.3 mm", "2 mm", "16.4 mm"], "radius": "1.5 mm"}
    },
    "plane": {"extra": {"kind": "plane", "point": ["0 mm", "0 mm", "-1 mm"], "normal": [0, 0, 1]}},
}

SCRIPT = r"""
import json, sys, tomllib
from pathlib import Path
from tendrilsim import _jit
from tendrilsim.behaviour.simulator import simulate
from tendrilsim.scenario import scenario_from_dict

variants = json.loads(sys.argv[2])
out = Path(sys.argv[3])
for name, edits in variants.items():
    data = tomllib.loads(Path(sys.argv[1]).read_text())
    for section, fields in edits.items():
        if section == "support0":
            data["support"][0].update(fields)
        elif section == "extra":
            data["support"].append(fields)
        else:
            data[section].update(fields)
    simulate(scenario_from_dict(data, name)).save(out / name)
print("interpreted" if _jit.interpreting() else "compiled", "numba" in sys.modules)
"""


def _python(code: str, args: list[str], env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """``python -c code args...`` in a fresh process."""
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def _simulate_all(mode: str, out: Path) -> str:
    env = dict(os.environ, TENDRILSIM_JIT=mode)
    done = _python(SCRIPT, [str(CASE1), json.dumps(VARIANTS), str(out)], env)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


@pytest.fixture(scope="module")
def both_modes(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, str, str]:
    base = tmp_path_factory.mktemp("jit")
    said_on = _simulate_all("on", base / "on")
    said_off = _simulate_all("off", base / "off")
    return base / "on", base / "off", said_on, said_off


def test_the_modes_are_what_they_say(both_modes: tuple[Path, Path, str, str]) -> None:
    _, _, said_on, said_off = both_modes
    assert said_on == "compiled True"
    assert said_off == "interpreted False"  # the interpreted process never imports numba


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_interpreted_equals_compiled(name: str, both_modes: tuple[Path, Path, str, str]) -> None:
    on, off, _, _ = both_modes
    a = np.load(on / name / "result.npz")
    b = np.load(off / name / "result.npz")
    assert sorted(a.files) == sorted(b.files)
    for key in a.files:
        assert a[key].dtype == b[key].dtype, key
        assert np.array_equal(a[key], b[key], equal_nan=a[key].dtype.kind == "f"), key
    sa = json.loads((on / name / "summary.json").read_text())
    sb = json.loads((off / name / "summary.json").read_text())
    assert sa == sb


def test_variants_cover_the_outcomes(both_modes: tuple[Path, Path, str, str]) -> None:
    # the comparison above means something only if the variants take different paths
    on, _, _, _ = both_modes
    outcomes = {json.loads((on / n / "summary.json").read_text())["outcome"] for n in VARIANTS}
    assert {"grasped", "slipped", "obstructed"} <= outcomes


def _cli(args: list[str], env_extra: dict[str, str]) -> subprocess.CompletedProcess[str]:
    # main() from a fresh process; the last line tells whether numba was imported, and it is
    # missing if the process replaced itself (the promotion to compiled kernels)
    code = (
        "import sys; from tendrilsim.cli import main; rc = main(sys.argv[1:]); "
        "print('numba imported:', 'numba' in sys.modules); sys.exit(rc)"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith("TENDRILSIM_")}
    env.update(env_extra)
    return _python(code, args, env)


def _scenario(tmp_path: Path, sections: int) -> Path:
    p = tmp_path / f"n{sections}.toml"
    p.write_text(CASE1.read_text().replace("sections = 100", f"sections = {sections}"))
    return p


def test_auto_interprets_a_small_run_and_compiles_a_large_one(tmp_path: Path) -> None:
    small = _cli(["run", str(CASE1), "-o", str(tmp_path / "a"), "--quiet"], {})
    assert small.returncode == 0, small.stderr
    assert small.stdout.strip().endswith("numba imported: False")
    large = _scenario(tmp_path, 1200)  # 1200 sections x 1 support > INTERPRET_MAX_WORK = 1000
    big = _cli(["run", str(large), "-o", str(tmp_path / "b"), "--quiet"], {})
    assert big.returncode == 0, big.stderr
    assert big.stdout.strip().endswith("numba imported: True")
    forced = _cli(["run", str(CASE1), "-o", str(tmp_path / "c"), "--quiet", "--jit", "on"], {})
    assert forced.stdout.strip().endswith("numba imported: True")
    env = _cli(["run", str(CASE1), "-o", str(tmp_path / "d"), "--quiet"], {"TENDRILSIM_JIT": "on"})
    assert env.stdout.strip().endswith("numba imported: True")
    drawn = _cli(["run", str(CASE1), "-o", str(tmp_path / "e"), "--quiet", "--render"], {})
    assert drawn.stdout.strip().endswith("numba imported: True")  # figures: compiled
    for folder in "bcde":
        assert (tmp_path / folder / "result.npz").exists()
    a = np.load(tmp_path / "a" / "result.npz")
    c = np.load(tmp_path / "c" / "result.npz")
    for key in a.files:
        assert np.array_equal(a[key], c[key], equal_nan=a[key].dtype.kind == "f"), key


def test_a_slow_interpreted_run_restarts_compiled(tmp_path: Path) -> None:
    # a budget of 1 us: the interpreted run is abandoned at once, the process replaces itself
    # with the same command, compiled, and writes the same result as a compiled run
    slow = _cli(
        ["run", str(CASE1), "-o", str(tmp_path / "p")], {"TENDRILSIM_INTERPRET_BUDGET": "1e-6"}
    )
    assert slow.returncode == 0, slow.stderr
    assert "numba imported" not in slow.stdout  # the first process did not finish: exec'd
    assert "outcome       grasped" in slow.stdout  # the restarted one printed the summary once
    assert slow.stdout.count("outcome ") == 1
    ref = _cli(["run", str(CASE1), "-o", str(tmp_path / "r"), "--jit", "on"], {})
    a = np.load(tmp_path / "p" / "result.npz")
    b = np.load(tmp_path / "r" / "result.npz")
    for key in a.files:
        assert np.array_equal(a[key], b[key], equal_nan=a[key].dtype.kind == "f"), key
    assert ref.returncode == 0


def test_without_an_interpreter_to_restart_the_run_finishes_as_python(tmp_path: Path) -> None:
    # exec fails (as in an embedded Python): the abandoned run is run again interpreted, to the end
    code = (
        "import os, sys\n"
        "def no_exec(*a):\n"
        "    raise OSError('no interpreter')\n"
        "os.execve = no_exec\n"
        "from tendrilsim.cli import main\n"
        "rc = main(sys.argv[1:])\n"
        "print('numba imported:', 'numba' in sys.modules); sys.exit(rc)\n"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith("TENDRILSIM_")}
    env["TENDRILSIM_INTERPRET_BUDGET"] = "1e-6"
    done = _python(code, ["run", str(CASE1), "-o", str(tmp_path / "x"), "--quiet"], env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("numba imported: False")
    ref = _cli(["run", str(CASE1), "-o", str(tmp_path / "r"), "--jit", "on", "--quiet"], {})
    assert ref.returncode == 0
    a = np.load(tmp_path / "x" / "result.npz")
    b = np.load(tmp_path / "r" / "result.npz")
    for key in a.files:
        assert np.array_equal(a[key], b[key], equal_nan=a[key].dtype.kind == "f"), key
