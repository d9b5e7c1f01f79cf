"""The one place where quantities with units are converted to SI.

Scenario files, CLI flags and presets give quantities as strings such as ``"50 mm"``,
``"60 deg"``, ``"25 degC"`` or ``"30 %"``, or as plain numbers that are taken to be SI already.
:func:`to_si` turns them into floats in the SI unit of the expected dimension (metres, radians,
seconds, kelvin, amperes, pascals, ...). Nothing else in tendrilsim parses units.

pint is imported on first use, so that importing tendrilsim stays fast.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

from tendrilsim.errors import InputError

__all__ = ["DIMENSIONS", "format_si", "to_si"]

#: The dimensions tendrilsim knows, with the SI unit each is returned in.
DIMENSIONS: dict[str, str] = {
    "length": "m",
    "angle": "rad",
    "time": "s",
    "temperature": "K",
    "current": "A",
    "pressure": "Pa",
    "force": "N",
    "energy": "J",
    "power": "W",
    "mass": "kg",
    "density": "kg/m^3",
    "resistivity": "ohm*m",
    "specific_heat": "J/(kg*K)",
    "heat_transfer_coefficient": "W/(m^2*K)",
    "specific_energy": "J/kg",
    "stiffness": "N/m",
    "angular_velocity": "rad/s",
    "velocity": "m/s",
    "voltage": "V",
    "resistance": "ohm",
    "dimensionless": "",
}


@lru_cache(maxsize=1)
def _registry() -> Any:
    import pint

    return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


def _plain_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def to_si(value: Any, dimension: str, field: str) -> float:
    """Convert a quantity to a float in the SI unit of ``dimension``.

    Parameters
    ----------
    value : str or float or int
        ``"50 mm"``, ``"60 deg"``, ``"25 degC"``, ``"30 %"`` (dimensionless), ``"2 A"``; or a plain
        number (or a string that is only a number, as a CLI flag gives), taken as already in SI
        (kelvin for temperature, radians for angles).
    dimension : str
        One of :data:`DIMENSIONS`.
    field : str
        The name of the field or flag, used in error messages ("" for none).

    Returns
    -------
    float
        The value in SI units.

    Raises
    ------
    InputError
        If the value cannot be parsed, has the wrong dimension, or is not finite.
    """
    if dimension not in DIMENSIONS:
        raise ValueError(f"unknown dimension {dimension!r}; known: {sorted(DIMENSIONS)}")
    pre = f"{field}: " if field else ""
    if isinstance(value, bool):
        raise InputError(f"{pre}expected a {dimension} (e.g. a number or '5 mm'), got {value!r}")
    if isinstance(value, (int, float)):
        out = float(value)
    elif isinstance(value, str) and _plain_number(value):
        out = float(value)  # a number without a unit (a CLI flag such as "10") is SI
    elif isinstance(value, str):
        text = value.strip()
        if dimension == "dimensionless" and text.endswith("%"):
            text = text[:-1].strip() + " percent"
        ureg = _registry()
        try:
            q = ureg.Quantity(text)
        except Exception as exc:  # pint raises several types for bad text
            raise InputError(
                f"{pre}cannot read {value!r} as a {dimension} "
                f"(write a number and a unit, e.g. '5 {DIMENSIONS[dimension] or '%'}')"
            ) from exc
        target = DIMENSIONS[dimension]
        try:
            if dimension == "angle" and q.dimensionless:
                out = float(q.to("radian").magnitude)
            elif target:
                out = float(q.to(target).magnitude)
            else:
                out = float(q.to("dimensionless").magnitude)
        except Exception as exc:
            raise InputError(
                f"{pre}{value!r} is not a {dimension} (expected units convertible to "
                f"{target or 'a pure number'}, got '{q.units:~}')"
            ) from exc
    else:
        raise InputError(
            f"{pre}expected a {dimension} as a number or a string with units, got {value!r}"
        )
    if not math.isfinite(out):
        raise InputError(f"{pre}must be finite, got {value!r}")
    return out


def format_si(value: float | None, unit: str, *, scale: str | None = None, digits: int = 4) -> str:
    """Format an SI value for people, optionally in a scaled unit (``scale="mm"``): the one
    formatter of printed quantities.

    Parameters
    ----------
    value : float or None
        Value in the SI unit ``unit``; None prints ``-``, NaN ``n/a``, infinity ``never``.
    unit : str
        The SI unit of ``value`` (``"m"``, ``"rad"``, ``"K"``...; ``""`` for a pure number).
    scale : str, optional
        The unit to show it in (``"mm"``, ``"deg"``, ``"degC"``, ``"%"`` of a fraction).
        Without it, ``unit``.
    digits : int
        Significant digits.

    Examples
    --------
    >>> format_si(1.5e-3, "m", scale="mm"), format_si(353.15, "K", scale="degC")
    ('1.5 mm', '80 degC')
    >>> format_si(0.25, "", scale="%"), format_si(2.0, "A"), format_si(float("inf"), "s")
    ('25 %', '2 A', 'never')
    """
    if value is None:
        return "-"
    v = float(value)
    if math.isnan(v):
        return "n/a"
    if math.isinf(v):
        return "never"
    if scale is None or scale == unit:
        return f"{v:.{digits}g} {unit}".rstrip()
    if (unit, scale) in _FACTORS:
        return f"{v * _FACTORS[(unit, scale)]:.{digits}g} {scale}"
    if (unit, scale) == ("K", "degC"):
        return f"{v - 273.15:.{digits}g} degC"
    q = _registry().Quantity(v, unit).to(scale)
    return f"{q.magnitude:.{digits}g} {scale}"


#: exact scalings of format_si (pint does the others)
_FACTORS: dict[tuple[str, str], float] = {
    ("m", "mm"): 1e3,
    ("m", "um"): 1e6,
    ("rad", "deg"): 180.0 / math.pi,
    ("Pa", "GPa"): 1e-9,
    ("ohm", "mohm"): 1e3,
    ("", "%"): 100.0,
}
