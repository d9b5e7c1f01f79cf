"""The one place where units are read: tendrilsim.units.to_si."""

from __future__ import annotations

import math

import pytest

from tendrilsim.errors import InputError
from tendrilsim.units import FAST_UNITS, _fast, _with_pint, format_si, to_si


@pytest.mark.parametrize(
    ("value", "dimension", "expected"),
    [
        ("50 mm", "length", 0.05),
        ("750 um", "length", 750e-6),
        ("60 deg", "angle", math.pi / 3),
        ("25 degC", "temperature", 298.15),  # offset unit
        ("30 %", "dimensionless", 0.3),
        ("2.5 A", "current", 2.5),
        ("30 MPa", "pressure", 30e6),
        ("20 deg/s", "angular_velocity", math.radians(20)),
        ("82 microohm*cm", "resistivity", 82e-8),  # Table 3
        ("322 J/(kg*K)", "specific_heat", 322.0),  # Table 3
        ("6.45 g/cm^3", "density", 6450.0),  # Table 3
        ("1 min", "time", 60.0),
        (0.02, "length", 0.02),  # plain numbers are SI
        ("0.02", "length", 0.02),  # also as the text of a CLI flag
        (3, "time", 3.0),
    ],
)
def test_to_si(value: object, dimension: str, expected: float) -> None:
    assert to_si(value, dimension, "x") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "dimension", "match"),
    [
        ("5 s", "length", "tendril.length: '5 s' is not a length"),
        ("abc", "length", "tendril.length: cannot read 'abc'"),
        ("nan", "length", "tendril.length: must be finite"),
        (float("inf"), "length", "must be finite"),
        (True, "length", "expected a length"),
        ([1, 2], "length", "expected a length"),
    ],
)
def test_bad_quantities_name_the_field(value: object, dimension: str, match: str) -> None:
    with pytest.raises(InputError, match=match):
        to_si(value, dimension, "tendril.length")


def test_unknown_dimension_is_a_programming_error() -> None:
    with pytest.raises(ValueError, match="unknown dimension"):
        to_si("1 m", "colour", "x")


def test_format_si() -> None:
    assert format_si(0.0246, "m", scale="mm") == "24.6 mm"
    assert format_si(math.pi, "rad", scale="deg") == "180 deg"
    assert format_si(298.15, "K", scale="degC") == "25 degC"


# --------------------------------------------------------------------------------------------------
# the fast path: common units without pint, pint's result to the last bit

NUMBERS = [
    "0", "-0", "1", "5", "17.5", "0.1", "0.5", "1.5", "23", "200", "-40", "+5", "5.", ".5",
    "1e-3", "2.5E2", "3e+1", "123456.789", "0.000123",
]  # fmt: skip


def _numbers(seed: int, count: int) -> list[str]:
    """Seeded decimal strings of the kinds scenario files use (1 to 6 decimals, any sign)."""
    import random

    r = random.Random(seed)
    out = [f"{r.uniform(-1000.0, 1000.0):.{r.randint(0, 6)}f}" for _ in range(count)]
    return out + [str(r.randint(0, 500)) for _ in range(count // 4)]


def _bits(x: float) -> bytes:
    import struct

    return struct.pack("<d", x)


@pytest.mark.parametrize(
    ("dimension", "unit"),
    [(d, u) for d, units in FAST_UNITS.items() for u in units],
)
def test_fast_units_match_pint(dimension: str, unit: str) -> None:
    """Every unit of the fast path gives exactly what pint gives (pint: the reference)."""
    for number in NUMBERS + _numbers(sum(map(ord, unit)), 60):
        for text in (f"{number} {unit}", f"  {number}  {unit} ", f"{number}\t{unit}"):
            fast = _fast(text, dimension)
            assert fast is not None, text
            assert _bits(fast) == _bits(_with_pint.__wrapped__(text, dimension, "")), text


def test_fast_path_leaves_everything_else_to_pint() -> None:
    assert _fast("5 mm", "time") is None  # the unit of another dimension: pint's error
    assert _fast("5 MM", "length") is None
    assert _fast("5mm", "length") is None  # no space: pint reads it
    assert to_si("5mm", "length", "") == to_si("5 mm", "length", "")
    assert _fast("5 mm / s", "velocity") is None
    assert _fast("nan mm", "length") is None
    assert _fast("1_0 mm", "length") is None
    assert _fast("82 microohm*cm", "resistivity") is None
    with pytest.raises(InputError, match="is not a time"):
        to_si("5 mm", "time", "duration")
    with pytest.raises(InputError, match="must be finite"):
        to_si("1e400 mm", "length", "length")


def test_case1_needs_no_pint() -> None:
    """Loading the paper's case 1 imports no pint (a fresh interpreter: pint is not imported)."""
    import subprocess
    import sys
    from pathlib import Path

    case = Path(__file__).resolve().parents[1] / "examples" / "paper_case1_ideal.toml"
    code = (
        "import sys, tendrilsim; tendrilsim.load_scenario(sys.argv[1]); "
        "print('pint' in sys.modules)"
    )
    res = subprocess.run(
        [sys.executable, "-c", code, str(case)], capture_output=True, text=True, check=True
    )
    assert res.stdout.strip() == "False"
