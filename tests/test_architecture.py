"""The structure: the floors and what may import what, no import cycle, the public surface."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "tendrilsim"


def _modules() -> dict[str, Path]:
    mods = {}
    for f in sorted(PKG.rglob("*.py")):
        parts = list(f.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = f
    return mods


MODULES = _modules()


def _ancestors(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def _import_graph() -> dict[str, set[str]]:
    """The tendrilsim modules each module imports, from grimp's graph of the package: every
    import statement, those inside functions included, ``if TYPE_CHECKING:`` blocks excluded;
    with the packages Python runs on the way to an imported module."""
    import importlib.util

    import grimp

    spec = importlib.util.find_spec("tendrilsim")
    assert spec is not None and spec.origin is not None
    assert Path(spec.origin).resolve().parent == PKG, f"tendrilsim is imported from {spec.origin}"
    graph = grimp.build_graph("tendrilsim", exclude_type_checking_imports=True, cache_dir=None)
    assert set(graph.modules) == set(MODULES), set(graph.modules) ^ set(MODULES)
    out = {}
    for m in graph.modules:
        own = set(_ancestors(m))
        deps = set(graph.find_modules_directly_imported_by(m))
        for d in list(deps):
            deps.update(a for a in _ancestors(d) if a not in own)
        deps.discard(m)
        out[m] = deps
    return out


GRAPH = _import_graph()


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle() -> None:
    # every import counts, those inside a function too: a lazy import is still an import
    assert _cycles(GRAPH) == []


def test_the_graph_counts_imports_inside_functions() -> None:
    # viz._figures imports the kinematics only inside figure_circumnutation and _tip_path; the
    # package tendrilsim imports the simulator only inside a TYPE_CHECKING block (not an import)
    src = (PKG / "viz" / "_figures.py").read_text(encoding="utf-8")
    assert "\n    from tendrilsim.kinematics import chain_frames" in src
    assert "tendrilsim.kinematics" in GRAPH["tendrilsim.viz._figures"]
    assert "tendrilsim.behaviour.simulator" not in GRAPH["tendrilsim"]


#: modules that import a module by its name as a string (importlib.import_module, __import__),
#: which no import graph sees, each with what it imports: only downward or the package's own
HIDDEN_IMPORTS = {
    "tendrilsim": "the top-level names and subpackages, on first use (the top floor)",
    "tendrilsim.cli": "the subcommands' modules, tendrilsim._cli.* (the same floor)",
    "tendrilsim.mechanics": "its own subpackages sma, materials, plots, on first use",
    "tendrilsim.sweep._engine": "dask, pandas, pyarrow, to name the missing extra",
    "tendrilsim.optimize._run": "optuna, pymoo, to name the missing extra",
}


def test_no_import_hides_from_the_graph() -> None:
    found = set()
    for m, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
                if name in ("import_module", "__import__"):
                    found.add(m)
    assert found == set(HIDDEN_IMPORTS)


def test_the_cycle_check_can_fail() -> None:
    # a cycle the package once had: behaviour.simulator -> result -> behaviour._kernels,
    # through the behaviour package that imported the simulator
    g = {
        "b": {"b.simulator"},
        "b.simulator": {"result"},
        "result": {"b._kernels", "b"},
        "b._kernels": set(),
    }
    assert _cycles(g) == [["b", "b.simulator", "result"]]


def test_every_module_imports_alone_in_a_fresh_interpreter() -> None:
    # one interpreter per module would take a minute: one interpreter that forgets every
    # tendrilsim module before importing the next gives each module a fresh start
    names = sorted(m for m in MODULES if not m.endswith("__main__"))
    code = (
        "import importlib, sys\n"
        f"for name in {names!r}:\n"
        "    for m in [k for k in sys.modules if k.startswith('tendrilsim')]:\n"
        "        del sys.modules[m]\n"
        "    importlib.import_module(name)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True,
        env={"PYTHONPATH": str(SRC), "MPLBACKEND": "Agg", "PATH": ""}, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_star_import_lists_only_modules_that_exist() -> None:
    proc = subprocess.run(
        [sys.executable, "-c", "from tendrilsim import *; print(sorted(dir()))"],
        capture_output=True, text=True, env={"PYTHONPATH": str(SRC), "PATH": ""}, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "'behaviour'" in proc.stdout and "'trajectory'" in proc.stdout
    import tendrilsim

    for name in tendrilsim.__all__:
        assert hasattr(tendrilsim, name), name


@pytest.mark.parametrize("module", ["tendrilsim.result", "tendrilsim.behaviour.control"])
def test_lower_modules_do_not_load_the_simulator(module: str) -> None:
    proc = subprocess.run(
        [sys.executable, "-c", f"import sys, {module}; "
         "print('tendrilsim.behaviour.simulator' in sys.modules)"],
        capture_output=True, text=True, env={"PYTHONPATH": str(SRC), "PATH": ""}, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.strip() == "False"


# -------------------------------------------------------------------------------------------------
# the floors of docs/architecture.md: a module imports only from its own floor or below

FLOORS: list[tuple[int, tuple[str, ...]]] = [
    (0, ("tendrilsim.errors", "tendrilsim.units", "tendrilsim._registry",
         "tendrilsim._validation", "tendrilsim._json", "tendrilsim._io", "tendrilsim.limits",
         "tendrilsim._jit", "tendrilsim._toml", "tendrilsim._version", "tendrilsim._plots",
         "tendrilsim._repr", "tendrilsim._typing")),
    (1, ("tendrilsim.kinematics", "tendrilsim.geometry", "tendrilsim.mechanics",
         "tendrilsim.errata")),
    (2, ("tendrilsim.shapes", "tendrilsim.trajectory")),
    (3, ("tendrilsim.behaviour.", "tendrilsim.behaviour")),  # all but the simulator
    (4, ("tendrilsim.scenario", "tendrilsim.result", "tendrilsim.summary")),
    (5, ("tendrilsim.behaviour.simulator", "tendrilsim.robot", "tendrilsim.climber",
         "tendrilsim.export")),
    (6, ("tendrilsim.viz", "tendrilsim.sweep", "tendrilsim.optimize", "tendrilsim._cli",
         "tendrilsim.cli", "tendrilsim.__main__", "tendrilsim._load")),
    (6, ("=tendrilsim",)),  # the package itself, not what is under it
]  # fmt: skip


def floor_of(module: str) -> int:
    best, best_len = -1, -1
    for floor, prefixes in FLOORS:
        for p in prefixes:
            if p.startswith("="):
                p, only = p[1:], True
            else:
                only = False
            exact = p == module
            under = not only and (
                (p.endswith(".") and module.startswith(p)) or module.startswith(p + ".")
            )
            if (exact or under) and (len(p) > best_len or exact):
                best, best_len = floor, len(p) + (1000 if exact else 0)
    assert best >= 0, f"{module} has no floor: add it to FLOORS and docs/architecture.md"
    return best


def test_every_module_has_a_floor() -> None:
    for m in MODULES:
        floor_of(m)
    assert floor_of("tendrilsim.behaviour.search") == 3
    assert floor_of("tendrilsim.behaviour.simulator") == 5
    assert floor_of("tendrilsim.geometry._shapes") == 1
    assert floor_of("tendrilsim.robot.engines.mujoco") == 5
    assert floor_of("tendrilsim") == 6
    with pytest.raises(AssertionError, match=r"tendrilsim\.newpackage has no floor"):
        floor_of("tendrilsim.newpackage")


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    bad = []
    for m, deps in graph.items():
        for d in deps:
            if floor_of(d) > floor_of(m):
                bad.append(f"{m} (floor {floor_of(m)}) imports {d} (floor {floor_of(d)})")
    return sorted(bad)


def test_nothing_imports_upward() -> None:
    assert upward_imports(GRAPH) == []


def test_the_floor_check_can_fail() -> None:
    g = {
        "tendrilsim.kinematics._dh": {"tendrilsim.behaviour.coiling"},
        "tendrilsim.behaviour.coiling": {"tendrilsim.result"},
    }
    assert upward_imports(g) == [
        "tendrilsim.behaviour.coiling (floor 3) imports tendrilsim.result (floor 4)",
        "tendrilsim.kinematics._dh (floor 1) imports tendrilsim.behaviour.coiling (floor 3)",
    ]
