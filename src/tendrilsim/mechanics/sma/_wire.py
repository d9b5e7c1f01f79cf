"""An SMA wire: geometry, mass, resistance; and the paper's adiabatic Eq. (11).

Eq. (11), ``c m dT = R i^2 dt``, with ``R = r L / A`` and ``m = rho L A`` (``A = pi d^2 / 4``)
gives, the wire length ``L`` cancelling,

.. math::

    i = A \\sqrt{\\frac{\\rho c\\, \\Delta T}{r\\, \\Delta t}}, \\qquad
    \\Delta t = \\frac{\\rho c\\, \\Delta T\\, A^2}{r\\, i^2}.

It neglects the latent heat of the transformation and any heat loss; see
:func:`tendrilsim.mechanics.sma.simulate_sma` for the model with both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from tendrilsim.errors import InputError
from tendrilsim.mechanics.materials import SMAMaterial, nitinol_table3

__all__ = [
    "Phase",
    "SMAWire",
    "adiabatic_current",
    "adiabatic_drive",
    "adiabatic_energy",
    "adiabatic_time",
    "wire_area",
]

#: Which of the two resistivities to use in Eq. (11).
Phase = Literal["martensite", "austenite"]


def _pos(value: float, name: str, unit: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{name}: must be a finite value > 0 {unit}, got {value!r}")
    return v


def wire_area(diameter: float) -> float:
    """Cross-section ``pi d^2 / 4`` (m^2) of a round wire of diameter ``d`` (m) > 0."""
    d = _pos(diameter, "wire_diameter", "m")
    return math.pi * d * d / 4.0


def _resistivity(material: SMAMaterial, phase: Phase) -> float:
    if phase == "martensite":
        return material.resistivity_martensite
    if phase == "austenite":
        return material.resistivity_austenite
    raise InputError(f"phase: must be 'martensite' or 'austenite', got {phase!r}")


def _rise(temperature_rise: float) -> float:
    return _pos(temperature_rise, "temperature_rise", "K (the target must be above the start)")


def adiabatic_current(
    wire_diameter: float,
    temperature_rise: float,
    time: float,
    *,
    material: SMAMaterial | None = None,
    phase: Phase = "martensite",
) -> float:
    """Current (A) that heats a wire by ``temperature_rise`` in ``time``, Eq. (11), no losses.

    Parameters
    ----------
    wire_diameter : float, m
        > 0.
    temperature_rise : float, K
        ``Delta T`` > 0 (target minus start).
    time : float, s
        ``Delta t`` > 0.
    material : SMAMaterial, optional
        Default: the paper's Table 3 NiTi.
    phase : {"martensite", "austenite"}
        Whose resistivity is ``r``. Heating from room temperature happens in martensite, hence the
        default; Table 3's two resistivities give the paper's range 1.3-1.4 A.

    Returns
    -------
    i : float, A
        Independent of the wire length.
    """
    mat = material if material is not None else nitinol_table3()
    A = wire_area(wire_diameter)
    dT = _rise(temperature_rise)
    dt = _pos(time, "time", "s")
    r = _resistivity(mat, phase)
    return A * math.sqrt(mat.density * mat.specific_heat * dT / (r * dt))


def adiabatic_time(
    wire_diameter: float,
    temperature_rise: float,
    current: float,
    *,
    material: SMAMaterial | None = None,
    phase: Phase = "martensite",
) -> float:
    """Time (s) that ``current`` takes to heat a wire by ``temperature_rise``, Eq. (11).

    Parameters
    ----------
    wire_diameter : float, m
    temperature_rise : float, K
        > 0.
    current : float, A
        > 0.
    material : SMAMaterial, optional
        Default: Table 3 NiTi.
    phase : {"martensite", "austenite"}
        See :func:`adiabatic_current`.

    Returns
    -------
    dt : float, s
        Independent of the wire length.
    """
    mat = material if material is not None else nitinol_table3()
    A = wire_area(wire_diameter)
    dT = _rise(temperature_rise)
    i = _pos(current, "current", "A")
    r = _resistivity(mat, phase)
    return mat.density * mat.specific_heat * dT * A * A / (r * i * i)


def adiabatic_energy(
    wire_diameter: float,
    length: float,
    temperature_rise: float,
    *,
    material: SMAMaterial | None = None,
    latent: bool = False,
) -> float:
    """Heat (J) to raise a wire by ``temperature_rise``: ``m c dT`` (plus ``m L`` if ``latent``).

    Parameters
    ----------
    wire_diameter, length : float, m
        > 0.
    temperature_rise : float, K
        > 0.
    material : SMAMaterial, optional
        Default: Table 3 NiTi.
    latent : bool
        Add the latent heat of the full martensite -> austenite transformation.
    """
    mat = material if material is not None else nitinol_table3()
    wire = SMAWire(wire_diameter, length, mat)
    dT = _rise(temperature_rise)
    return wire.mass * (mat.specific_heat * dT + (mat.latent_heat if latent else 0.0))


@dataclass(frozen=True)
class SMAWire:
    """A round SMA wire (or the wire a spring is wound from). SI units.

    Parameters
    ----------
    diameter : float, m
        > 0.
    length : float, m
        > 0 (only the energy, resistance, mass and voltage depend on it).
    material : SMAMaterial
    """

    diameter: float
    length: float
    material: SMAMaterial

    def __post_init__(self) -> None:
        _pos(self.diameter, "wire_diameter", "m")
        _pos(self.length, "length", "m")

    @property
    def area(self) -> float:
        """Cross-section (m^2)."""
        return wire_area(self.diameter)

    @property
    def surface_area(self) -> float:
        """Lateral surface ``pi d L`` (m^2) through which heat is lost."""
        return math.pi * self.diameter * self.length

    @property
    def mass(self) -> float:
        """``rho A L`` (kg)."""
        return self.material.density * self.area * self.length

    @property
    def heat_capacity(self) -> float:
        """``m c`` (J/K)."""
        return self.mass * self.material.specific_heat

    def resistance(self, martensite_fraction: float = 1.0) -> float:
        """Electrical resistance ``r(xi) L / A`` (ohm) at martensite fraction ``xi``."""
        return self.material.resistivity(martensite_fraction) * self.length / self.area


def adiabatic_drive(
    wire: SMAWire, current: float, temperature_rise: float, *, phase: Phase = "martensite"
) -> dict[str, float]:
    """The electrics of an adiabatic drive of ``wire`` at ``current`` (A) for a rise of
    ``temperature_rise`` (K), Eq. (11).

    Returns ``length`` (m), ``mass`` (kg), ``resistance`` ``R`` (ohm, of the ``phase``'s
    resistivity), ``voltage`` ``R i`` (V), ``power`` ``R i^2`` (W) and ``energy`` ``m c dT`` (J,
    no latent heat: what Eq. (11) balances).

    Examples
    --------
    >>> from tendrilsim.mechanics.materials import nitinol_table3
    >>> d = adiabatic_drive(SMAWire(0.5e-3, 0.1, nitinol_table3()), 1.0, 55.0)
    >>> round(d["voltage"] / d["resistance"], 12), round(d["power"] / d["voltage"], 12)  # i, i
    (1.0, 1.0)
    """
    dT = _rise(temperature_rise)
    i = float(current)
    R = wire.resistance(1.0 if phase == "martensite" else 0.0)
    return {
        "length": wire.length,
        "mass": wire.mass,
        "resistance": R,
        "voltage": i * R,
        "power": i * i * R,
        "energy": wire.heat_capacity * dT,
    }
