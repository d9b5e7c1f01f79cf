"""TOML parsing, in one place: ``tomli`` when installed, else the standard library's ``tomllib``.

``tomllib`` is ``tomli`` (the same parser, the same errors and messages) shipped as pure Python;
tomli's wheels are compiled with mypyc and parse a scenario about 3x faster (case 1: 73 us
against 240 us, ``benchmarks/bench_simulator.py``), which is half of what loading a scenario costs.
"""

from __future__ import annotations

try:
    from tomli import TOMLDecodeError, loads
except ImportError:  # pragma: no cover - tomli is a dependency; tomllib is the same parser
    from tomllib import TOMLDecodeError, loads  # type: ignore[assignment]

__all__ = ["TOMLDecodeError", "loads"]
