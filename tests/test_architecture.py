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


def imports_of(name: str, path: Path) -> set[str]:
    """The tendrilsim modules ``name`` imports, anywhere in the file (lazy imports included,
    ``if TYPE_CHECKING:`` blocks excluded), with the packages Python runs on the way to them."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            skip.update(id(n) for n in ast.walk(node))
    named: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            named.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:
                base = name.split(".")
                base = base[: len(base) - node.level + (path.name == "__init__.py")]
                mod = ".".join(base + ([mod] if mod else []))
            subs = {f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in MODULES}
            named.update(subs)
            if len(subs) < len(node.names):
                named.add(mod)
    own = set(_ancestors(name))
    out = set()
    for m in named:
        if m in MODULES:
            out.add(m)
            out.update(a for a in _ancestors(m) if a not in own and a in MODULES)
    out.discard(name)
    return out


GRAPH = {m: imports_of(m, p) for m, p in MODULES.items()}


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
    # the allowed upward imports (EXCEPTIONS) are lazy, inside a function, by their rule: they
    # cannot make an import-time cycle, so they are not edges here (Result.plot -> viz would
    # otherwise close viz -> sweep -> climber -> result)
    graph = {m: {d for d in deps if (m, d) not in EXCEPTIONS} for m, deps in GRAPH.items()}
    assert _cycles(graph) == []


def test_the_cycle_check_can_fail() -> None:
    # the cycle of December 2026: behaviour.simulator -> result -> behaviour._kernels, through the
    # behaviour package that imported the simulator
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
         "tendrilsim._jit", "tendrilsim._toml")),
    (1, ("tendrilsim.kinematics", "tendrilsim.geometry", "tendrilsim.mechanics",
         "tendrilsim.errata")),
    (2, ("tendrilsim.shapes", "tendrilsim.trajectory")),
    (3, ("tendrilsim.behaviour.", "tendrilsim.behaviour")),  # all but the simulator
    (4, ("tendrilsim.scenario", "tendrilsim.result", "tendrilsim.summary")),
    (5, ("tendrilsim.behaviour.simulator", "tendrilsim.climber")),
    (6, ("tendrilsim.viz", "tendrilsim.export", "tendrilsim.sweep", "tendrilsim.optimize",
         "tendrilsim._cli",
         "tendrilsim.cli", "tendrilsim.__main__", "tendrilsim")),
]  # fmt: skip

#: upward imports allowed, each with its reason (docs/architecture.md)
EXCEPTIONS = {
    ("tendrilsim.result", "tendrilsim.viz"): "Result.plot, imported lazily",
    ("tendrilsim.behaviour", "tendrilsim.behaviour.simulator"): "lazy re-export of simulate",
}


def floor_of(module: str) -> int:
    best, best_len = -1, -1
    for floor, prefixes in FLOORS:
        for p in prefixes:
            exact = p == module
            under = (p.endswith(".") and module.startswith(p)) or module.startswith(p + ".")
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


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    bad = []
    for m, deps in graph.items():
        for d in deps:
            if floor_of(d) > floor_of(m) and (m, d) not in EXCEPTIONS:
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
