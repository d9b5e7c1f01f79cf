"""Sphinx configuration of the API reference (``make docs``), built from the numpydoc docstrings."""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "src")))
os.environ.setdefault("MPLBACKEND", "Agg")

project = "tendrilsim"
author = "tendrilsim developers"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]
autosummary_generate = True
autodoc_typehints = "none"  # numpydoc's Parameters sections give the types, shapes and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()
nitpicky = True
html_theme = "alabaster"
exclude_patterns = ["_build"]
autodoc_default_options = {"members": True}


# -------------------------------------------------------------------------------------------------
# broken references: a reference to something that is not documented here (a private module, a
# constant without a docstring, a name of numpy or matplotlib) is kept as text when the object
# exists; only a reference to nothing (a renamed or removed name) stays a warning, which
# ``make docs`` (``-n -W``) turns into an error.


def _has_attribute(cls: object, name: str) -> bool:
    """A class attribute, a dataclass field or annotation, or an instance attribute its methods
    set (``self.name = ...``)."""
    import inspect

    if hasattr(cls, name) or name in getattr(cls, "__annotations__", {}):
        return True
    import re

    try:
        source = inspect.getsource(cls)  # type: ignore[arg-type]
    except (OSError, TypeError):
        return False
    return re.search(rf"self\.{re.escape(name)}\s*[:=]", source) is not None


def _resolve(name: str) -> bool:
    import importlib
    import inspect

    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except Exception:
            continue
        rest = parts[i:]
        for k, p in enumerate(rest):
            if hasattr(obj, p):
                obj = getattr(obj, p)
            elif k == len(rest) - 1 and inspect.isclass(obj) and _has_attribute(obj, p):
                return True
            else:
                return False
        return True
    return False


def _missing_reference(app, env, node, contnode):  # type: ignore[no-untyped-def]
    if node.get("refdomain") != "py":
        return None
    target = "".join(node["reftarget"].split()).lstrip("~.")
    module, cls = node.get("py:module"), node.get("py:class")
    candidates = [target, f"tendrilsim.{target}", f"builtins.{target}"]
    if module:
        candidates += [f"{module}.{target}"]
        parent = module.rsplit(".", 1)[0]
        candidates += [f"{parent}.{target}"]
        if cls:
            candidates += [f"{module}.{cls}.{target}"]
    source = str(getattr(node, "source", "") or "")
    if "docstring of " in source:  # the object whose docstring holds the reference
        owner = source.rsplit("docstring of ", 1)[1].strip()
        candidates.append(f"{owner}.{target}")  # a class's docstring names its own members
        while "." in owner:
            owner = owner.rsplit(".", 1)[0]
            candidates.append(f"{owner}.{target}")
    if module and "<autosummary>" in source:  # a submodule's summary line, in its package's page
        import sys

        candidates += [f"{m}.{target}" for m in list(sys.modules) if m.startswith(module + ".")]
    if any(_resolve(c) for c in candidates):
        return contnode
    # a name given without its module (``StaticsHinge.loads`` in a sibling module, a method named
    # in its module's docstring): kept if it exists in the same package; a name that exists
    # nowhere there is still a broken reference
    import inspect
    import sys

    if module:
        package = module.rsplit(".", 1)[0] if "." in module else module
        near = [m for m in list(sys.modules) if m == package or m.startswith(package + ".")]
        candidates = [f"{m}.{target}" for m in near]
        mod = sys.modules.get(module)
        for name, obj in vars(mod).items() if mod is not None else ():
            if inspect.isclass(obj) and getattr(obj, "__module__", "") == module:
                candidates.append(f"{module}.{name}.{target}")
    if any(_resolve(c) for c in candidates):
        return contnode
    return None


def setup(app):  # type: ignore[no-untyped-def]
    app.connect("missing-reference", _missing_reference)
