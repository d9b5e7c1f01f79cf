"""Number formatting and atomic file writing for the exporters."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim._json import dumps

__all__ = ["fmt", "fmt_vec", "json_text", "write_atomic", "xml_text"]


def fmt(x: float) -> str:
    """Shortest text that reads back as the same float64 (``repr``); ``-0.0`` is written 0."""
    v = float(x)
    return "0" if v == 0.0 else repr(v)


def fmt_vec(v: Iterable[float]) -> str:
    """Space-separated :func:`fmt` of each value."""
    return " ".join(fmt(x) for x in np.asarray(v, dtype=np.float64).ravel())


def xml_text(root: ET.Element, comment: str | None = None) -> str:
    """Indented XML text with a declaration, and ``comment`` before the root element."""
    ET.indent(root, space="  ")
    body = ET.tostring(root, encoding="unicode")
    head = '<?xml version="1.0" encoding="utf-8"?>\n'
    if comment:
        safe = comment.replace("--", "- -")
        head += f"<!--\n{safe.rstrip()}\n-->\n"
    return head + body + "\n"


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically, replacing only a file tendrilsim wrote.

    See :mod:`tendrilsim._io` (staging, manifest, lock).
    """
    from tendrilsim import _io

    _io.write_text(path, text)


def json_text(data: Any) -> str:
    """JSON text (indented, no NaN) of plain data (the encoder of :mod:`tendrilsim._json`)."""
    return dumps(data) + "\n"
