"""Documented limits: physical ranges of scenario quantities, and the memory and work budgets.

Everything here is checked before any work starts (``docs/scenario.md`` lists the same numbers).
Ranges are SI; messages show them in the units people write (mm, deg, s...).
"""

from __future__ import annotations

import math
from typing import Any

from tendrilsim.errors import InputError

__all__ = [
    "DEFAULT_FRICTION",
    "MAX_FILE_BYTES",
    "MAX_SHAPES",
    "MEMORY_BUDGET",
    "RANGES",
    "ROBOT_WORK_BUDGET",
    "SWEEP_ROBOT_WORK_BUDGET",
    "WORK_BUDGET",
    "check_budget",
    "estimate",
    "show",
]

#: the Coulomb coefficient of a support, an obstacle or the robot's chain when the file gives
#: none (dimensionless): a dry contact of printed plastic on plastic or wood (PLA, ABS on
#: themselves or on wood: 0.3-0.6), the paper's modules on their poles. Kept here, not in
#: ``tendrilsim.mechanics``, so that reading a scenario imports no kernel module (``--jit auto``
#: decides the mode after the scenario is read)
DEFAULT_FRICTION = 0.5

#: the largest scenario file read, bytes (a scenario is a few kB)
MAX_FILE_BYTES = 1_000_000
#: supports and obstacles in one scenario
MAX_SHAPES = 1_000
#: memory one run may use, bytes (estimated before it starts)
MEMORY_BUDGET = 2_000_000_000
#: clearance evaluations of a stepping search (steps x shapes), about a minute of work
WORK_BUDGET = 2_000_000_000
#: hinge updates of a robot run (modules x hinges x control steps x physics steps): the paper's
#: pole (22 modules, 100 ms for 162 s) is about 1e5 and takes seconds; 1e8 is about an hour
ROBOT_WORK_BUDGET = 100_000_000
#: hinge updates of all the runs of a robot sweep (scenarios x the base scenario's estimate):
#: a hundred runs at the budget of one, refused before any work whatever ``--yes`` says
SWEEP_ROBOT_WORK_BUDGET = 10_000_000_000

#: how a dimension is shown to people: (unit, factor from SI)
DISPLAY: dict[str, tuple[str, float]] = {
    "length": ("mm", 1e3),
    "angle": ("deg", 180.0 / math.pi),
    "time": ("s", 1.0),
    "angular_velocity": ("deg/s", 180.0 / math.pi),
    "velocity": ("mm/s", 1e3),
    "pressure": ("MPa", 1e-6),
    "curvature": ("1/m", 1.0),
    "acceleration": ("m/s^2", 1.0),
    "mass": ("kg", 1.0),
    "force": ("N", 1.0),
    "torque": ("N*m", 1.0),
    "density": ("kg/m^3", 1.0),
    "dimensionless": ("", 1.0),
}

#: physical ranges, SI: name -> (low, high); the field's own rule says whether the ends are
#: included. Chosen wide: anything outside is a typo (a unit missing, a wrong exponent).
RANGES: dict[str, tuple[float, float]] = {
    "length": (1e-5, 10.0),  # 10 um .. 10 m: a tendril, a robot arm
    "small_length": (0.0, 1.0),  # radii of the tendril, wires, tolerances: 0 .. 1 m
    "position": (-1000.0, 1000.0),  # coordinates of supports: within 1 km of the stem
    "shape_size": (1e-6, 1000.0),  # radii and lengths of supports: 1 um .. 1 km
    "time": (1e-3, 1e7),  # 1 ms .. 116 days
    "angular_velocity": (1e-8, 1e5),  # bending rate: 6e-7 deg/s .. 6e6 deg/s
    "velocity": (0.0, 1.0),  # growth: up to 1 m/s
    "pressure": (1e3, 1e12),  # shear modulus: 1 kPa .. 1 TPa
    "ratio": (0.0, 100.0),  # dimensionless coefficients
    "curvature": (1e-3, 1e7),  # rest curvature: a 2 km radius .. 0.1 um
    "acceleration": (-1000.0, 1000.0),  # gravity components: within 100 g
    "friction": (0.0, 10.0),  # Coulomb coefficients (rubber on rubber is about 1-2)
}


def show(value: float, dimension: str, digits: int = 4) -> str:
    """``value`` (SI) in the unit people read for ``dimension``: ``0.05`` m -> ``'50 mm'``."""
    unit, factor = DISPLAY.get(dimension, ("", 1.0))
    text = f"{value * factor:.{digits}g}"
    return f"{text} {unit}".rstrip()


def estimate(sc: Any) -> dict[str, float]:
    """Sizes of a run before it starts: samples, bytes of memory and of the files, search work.

    ``sc`` is a :class:`tendrilsim.scenario.Scenario` (this module sits below it).
    """
    cn, out = sc.circumnutation, sc.output
    n = sc.tendril.sections
    samples = cn.max_periods * out.samples_per_period + out.coil_samples + out.fc_samples + 64
    # per sample: base pose (16), stem and tip (6), time, phase, fc length, with temporaries (x3)
    per_sample = 3 * 8 * 25
    # per section: the final state, bending times, clearances, frames, touch table, summary
    per_section = 8 * (12 + 16 + 16 + 10) + 200
    memory = samples * per_sample + n * per_section + 50e6  # + the interpreter and libraries
    files = samples * 8 * 25 + n * 8 * 10
    shapes = max(1, len(sc.support))
    if sc.coiling.method == "stepping":
        w = 2.0 * math.pi / cn.period
        steps = cn.max_periods * cn.period / (sc.coiling.angle_step / w)
    else:
        steps = cn.max_periods * 64 * math.log2(max(2.0, 64 * n))
    return {
        "samples": samples,
        "memory": memory,
        "files": files,
        "work": steps * shapes,
    }


def check_budget(sc: Any, source: str = "scenario") -> dict[str, float]:
    """Refuse a scenario whose run would exceed :data:`MEMORY_BUDGET` or :data:`WORK_BUDGET`.

    Returns the estimate (:func:`estimate`). The message says what to reduce.
    """
    e = estimate(sc)
    problems = []
    if e["memory"] > MEMORY_BUDGET:
        problems.append(
            f"{source}: the run would need about {e['memory'] / 1e9:.3g} GB of memory "
            f"({e['samples']:.4g} trajectory samples, {sc.tendril.sections} sections), more than "
            f"the {MEMORY_BUDGET / 1e9:g} GB budget; reduce output.samples_per_period "
            f"({sc.output.samples_per_period}) or circumnutation.max_periods "
            f"({sc.circumnutation.max_periods:g})"
        )
    if e["work"] > WORK_BUDGET:
        problems.append(
            f"{source}: the stepping search would take about {e['work']:.3g} clearance "
            f"evaluations ({len(sc.support)} shapes), more than the {WORK_BUDGET:.0e} budget; "
            "raise coiling.angle_step, reduce circumnutation.max_periods, or use "
            'coiling.method = "exact"'
        )
    if problems:
        raise InputError(problems)
    return e


def in_range(value: float, low: float, high: float, *, low_open: bool, high_open: bool) -> bool:
    """Whether ``low (<|<=) value (<|<=) high``."""
    above = value > low if low_open else value >= low
    below = value < high if high_open else value <= high
    return above and below


def describe_range(
    low: float, high: float, dimension: str, *, low_open: bool, high_open: bool
) -> str:
    """``'(0, 360] deg'``-style text of a range in display units."""
    unit, factor = DISPLAY.get(dimension, ("", 1.0))
    lo = "-inf" if math.isinf(low) else f"{low * factor:.4g}"
    hi = "inf" if math.isinf(high) else f"{high * factor:.4g}"
    text = f"{'(' if low_open else '['}{lo}, {hi}{')' if high_open else ']'}"
    return f"{text} {unit}".rstrip()


def quoted(value: Any) -> str:
    """A value as it was written in the file (TOML-like: strings in double quotes)."""
    if isinstance(value, str):
        return '"' + value.replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(quoted(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {quoted(v)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return _float_text(value)
    return repr(value)


def _float_text(v: float) -> str:
    """A float as a person writes it: ``1e9`` for 1000000000.0 (TOML keeps the value, not the
    text), ``75e9`` as ``7.5e10``, ``0.5`` as ``0.5``; its shortest digits, so the value is the
    same."""
    text = repr(v)
    if not math.isfinite(v) or v == 0.0 or 1e-4 <= abs(v) < 1e6:
        return text
    import decimal

    sign, digits, exp = decimal.Decimal(text).normalize().as_tuple()
    assert isinstance(exp, int)
    mant = "".join(map(str, digits))
    power = exp + len(mant) - 1
    mant = mant[0] + ("." + mant[1:] if len(mant) > 1 else "")
    return f"{'-' if sign else ''}{mant}e{power}"
