"""The docs speak to users and agree with the parser: no tracker numbers or dated notes in the
user docs; the figure names and sizes ``render`` documents are the ones it takes."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
USER_DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@pytest.mark.parametrize("doc", USER_DOCS, ids=lambda p: p.name)
def test_no_tracker_numbers_or_dated_notes(doc: Path) -> None:
    text = doc.read_text(encoding="utf-8")
    for pattern in (r"\b[Ii]ssues? #?\d+", r"\b20\d\d-\d\d-\d\d\b", r"\b\d{1,2} December 20\d\d",
                    r"this morning", r"\d\d:\d\d UTC"):  # fmt: skip
        found = re.findall(pattern, text)
        assert not found, f"{doc.name}: {found} (say what the user gets, not when or which issue)"


def _render_parser() -> argparse.ArgumentParser:
    from tendrilsim._cli import render

    top = argparse.ArgumentParser()
    render.register(top.add_subparsers())
    sub = top._subparsers._group_actions[0]  # type: ignore[union-attr]
    return sub.choices["render"]  # type: ignore[no-any-return]


def test_render_takes_every_figure_name_it_documents() -> None:
    from tendrilsim._cli import render
    from tendrilsim.viz import FIGURES
    from tendrilsim.viz.climber import CLIMBER_FIGURES

    p = _render_parser()
    which = next(a for a in p._actions if a.dest == "which")
    assert set(which.choices) == {*FIGURES, *render.ROBOT_FIGURES, *CLIMBER_FIGURES, "all"}
    assert render.CLIMBER_FIGURE_NAMES == CLIMBER_FIGURES
    for name in which.choices:
        assert name in which.help or name == "all", name
    size = next(a for a in p._actions if a.dest == "size")
    assert f"({size.default})" in size.help  # the documented default is the parser's


def test_every_documented_cli_default_is_the_parsers() -> None:
    """An option whose help ends with its default in brackets, ``(150)``, has that default."""
    from tendrilsim.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    checked = []
    for name, sp in sub.choices.items():
        for a in sp._actions:
            m = re.search(r"\(([^()]*)\)\s*$", a.help or "")
            if not a.option_strings or m is None or a.default in (None, False, argparse.SUPPRESS):
                continue
            if "'" in m.group(1):
                continue  # examples of values, not the default
            d = a.default
            text = f"{d:g}" if isinstance(d, float) else " ".join(map(str, d)) if isinstance(
                d, list) else str(d)  # fmt: skip
            written = m.group(1).removeprefix("default ").removeprefix("default: ")
            assert written.startswith(text), (name, a.option_strings, a.default, a.help)
            checked.append((name, a.dest))
    assert ("render", "which") in checked and ("render", "dpi") in checked
