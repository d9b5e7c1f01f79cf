"""The API reference's check of broken references (docs/api/conf.py, ``make docs``): a reference
to a name that exists is kept, one to a name that does not stays an error."""

from __future__ import annotations

import importlib.util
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
