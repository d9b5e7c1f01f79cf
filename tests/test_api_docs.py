"""The API reference's check of broken references (docs/api/conf.py, ``make docs``): a reference
to a name that exists is kept, one to a name that does not stays an error."""

from __future__ import annotations

import ast
import importlib.util
import re
from pathlib import Path
from types import SimpleNamespace

CONF = Path(__file__).resolve().parents[1] / "docs" / "api" / "conf.py"


def _conf():
    spec = importlib.util.spec_from_file_location("tendrilsim_api_conf", CONF)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _node(target: str, module: str | None = None, source: str = "") -> dict:
    node = SimpleNamespace(source=source)
    data = {"refdomain": "py", "reftarget": target, "py:module": module, "py:class": None}

    class Node(dict):
        pass

    n = Node(data)
    n.source = node.source  # type: ignore[attr-defined]
    return n


def test_existing_names_resolve_and_missing_ones_do_not() -> None:
    conf = _conf()
    keep = object()
    ok = [
        _node("tendrilsim.result.Result"),
        _node("Result", module="tendrilsim.result"),
        _node("numpy.ndarray"),
        _node("SMAStepper.overheated_at", module="tendrilsim.mechanics.sma"),  # set in __init__
        _node("chain_frames_into", source="x.py:docstring of tendrilsim.kinematics._kernels.f"),
    ]
    for n in ok:
        assert conf._missing_reference(None, None, n, keep) is keep, dict(n)
    bad = [
        _node("tendrilsim.result.NoSuchThing"),
        _node("no_such_function", module="tendrilsim.result"),
        _node("SMAStepper.no_such_attribute", module="tendrilsim.mechanics.sma"),
    ]
    for n in bad:
        assert conf._missing_reference(None, None, n, keep) is None, dict(n)
    assert conf.nitpicky is True and "numpydoc" in conf.extensions


ROLE = re.compile(r":(func|class|meth|attr|data|mod|obj|exc):`([^`]+)`")


def _docstrings() -> list[tuple[str, str | None, str, str]]:
    """(module, class or None, owner's dotted name, docstring) of every module, class and
    function of the package, and the ``#:`` comments of its module attributes."""
    src = Path(__file__).resolve().parents[1] / "src"
    out = []
    for f in sorted((src / "tendrilsim").rglob("*.py")):
        parts = list(f.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        module = ".".join(parts)
        text = f.read_text(encoding="utf-8")
        tree = ast.parse(text)
        out.append((module, None, module, ast.get_docstring(tree) or ""))
        comments = "\n".join(line.split("#:", 1)[1] for line in text.splitlines() if "#:" in line)
        out.append((module, None, module, comments))

        def walk(node: ast.AST, cls: str | None, module: str = module) -> None:
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    owner = ".".join(x for x in (module, cls, child.name) if x)
                    doc = ast.get_docstring(child) or ""
                    out.append((module, cls, owner, doc))
                    if isinstance(child, ast.ClassDef):
                        walk(child, child.name if cls is None else f"{cls}.{child.name}", module)

        walk(tree, None)
    return out


def test_every_cross_reference_in_a_docstring_names_something_that_exists() -> None:
    """What ``make docs`` checks (a reference to nothing fails it), here on the docstrings'
    text, in seconds: every ``:func:``, ``:class:``, ... role names an importable object."""
    conf = _conf()
    keep = object()
    broken = []
    count = 0
    for module, cls, owner, doc in _docstrings():
        for role, target in ROLE.findall(doc):
            target = target.split("<")[-1].rstrip(">").strip()  # `text <target>`
            if role == "mod" and target.startswith("~"):
                target = target[1:]
            count += 1
            node = _node(target, module=module, source=f"x.py:docstring of {owner}")
            node["py:class"] = cls
            if conf._missing_reference(None, None, node, keep) is not keep:
                broken.append(f"{owner}: :{role}:`{target}`")
    assert count > 500  # the package's docstrings cross-reference a lot
    assert broken == [], "\n".join(broken)
