"""Scenario files: schema, loading and validation.

A scenario is a TOML file (see ``docs/scenario.md`` for every field). Quantities are given with
units as strings (``"50 mm"``, ``"60 deg"``, ``"30 %"``) or as plain SI numbers; this module is the
only place where a scenario's units are read, through :func:`tendrilsim.units.to_si`. The validated
:class:`Scenario` holds SI floats only.

Invalid input raises :class:`tendrilsim.errors.InputError` with one message per problem, each
naming the field path, the value and what is allowed.
"""

from __future__ import annotations

import functools
import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal, Union, get_args

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from tendrilsim import _toml
from tendrilsim.errors import InputError
from tendrilsim.limits import (
    DEFAULT_FRICTION,
    MAX_FILE_BYTES,
    MAX_SHAPES,
    RANGES,
    describe_range,
    in_range,
    quoted,
    show,
)
from tendrilsim.units import to_si

__all__ = [
    "STANDARD_GRAVITY",
    "Circumnutation",
    "Coiling",
    "CylinderSpec",
    "FreeCoiling",
    "Output",
    "PlaneSpec",
    "Scenario",
    "SphereSpec",
    "Table",
    "Tendril",
    "TendrilMaterial",
    "World",
    "load_scenario",
    "read_toml",
    "scenario_from_dict",
    "scenario_from_edit",
]


_STRICT = "units_required"  # validation context key: scenario files require units


def _is_bare_number(v: Any) -> bool:
    if isinstance(v, bool):
        return False
    if isinstance(v, (int, float)):
        return True
    if isinstance(v, str):
        try:
            float(v)
        except ValueError:
            return False
        return True
    return False


def _example_unit(dimension: str) -> str:
    return {
        "length": "mm",
        "angle": "deg",
        "time": "s",
        "angular_velocity": "deg/s",
        "velocity": "mm/s",
        "pressure": "MPa",
        "curvature": "1/m",
        "acceleration": "m/s^2",
    }.get(dimension, "")


def _lacks_unit(v: Any, dimension: str) -> bool:
    """Whether ``v`` is a bare number that a file must not give for ``dimension``.

    Zero is the same in every unit of a dimension and may stay bare, except a temperature
    (0 K is not 0 degC).
    """
    return _is_bare_number(v) and (float(v) != 0.0 or dimension == "temperature")


def _no_unit_message(v: Any, dimension: str, unit: str, allowed: str = "") -> str:
    """Why a bare number is refused and how to write it (``unit``: the one to suggest).

    The one wording of the rule, for tendril and robot scenario files: the value as written,
    what it would have been read as, the fix, and (``allowed``) the field's range.
    """
    number = quoted(v) if not isinstance(v, str) else v.strip()
    if dimension == "angle":
        read_as = "as radians"
    elif dimension == "temperature":
        read_as = "as kelvin"
    else:
        read_as = "in SI units"
    hint = f" (a bare number is not accepted: it would be read {read_as})"
    tail = f"; allowed {allowed}" if allowed else ""
    return f'{quoted(v)} has no unit{hint}; write e.g. "{number} {unit}"{tail}'


def _convert(
    v: Any,
    dimension: str,
    info: ValidationInfo,
    rng: tuple[float, float, bool, bool] | None,
) -> float:
    """A quantity as written -> SI float, with the range check; ValueError in the user's terms."""
    if isinstance(v, bool) or not isinstance(v, (str, int, float)):
        raise ValueError(
            f"{quoted(v)} is not a {dimension.replace('_', ' ')}; write a quantity with its "
            f'unit, e.g. "5 {_example_unit(dimension)}"'
        )
    strict = bool(info.context and info.context.get(_STRICT))
    if isinstance(v, str):  # each distinct text is parsed and checked once
        return _convert_text(v, dimension, strict, rng)
    return _convert_value(v, dimension, strict, rng)


def _convert_value(
    v: str | int | float, dimension: str, strict: bool, rng: tuple[float, float, bool, bool] | None
) -> float:
    """:func:`_convert` of a string or a number (ValueError in the user's terms)."""
    shown = quoted(v)
    unit = _example_unit(dimension)
    if strict and unit and _lacks_unit(v, dimension):
        allowed = ""
        if rng is not None:
            allowed = describe_range(rng[0], rng[1], dimension, low_open=rng[2], high_open=rng[3])
        raise ValueError(_no_unit_message(v, dimension, unit, allowed))
    try:
        out = to_si(v, dimension, "")
    except InputError as exc:
        raise ValueError(str(exc)) from None
    if rng is not None and not in_range(out, rng[0], rng[1], low_open=rng[2], high_open=rng[3]):
        raise ValueError(
            f"{shown} is outside the allowed range "
            f"{describe_range(rng[0], rng[1], dimension, low_open=rng[2], high_open=rng[3])}"
            + (
                f" (it is {show(out, dimension)})"
                if isinstance(v, str) and show(out, dimension) != " ".join(v.split())
                else ""
            )
        )
    return out


#: accepted quantities written as text -> SI (errors are not cached: they are raised again)
_convert_text = functools.lru_cache(maxsize=4096)(_convert_value)


def _quantity(
    dimension: str,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> BeforeValidator:
    rng = None if low is None or high is None else (low, high, low_open, high_open)

    def convert(v: Any, info: ValidationInfo) -> Any:
        return _convert(v, dimension, info, rng)

    return BeforeValidator(convert)


_L = RANGES["length"]
_S = RANGES["small_length"]
_SH = RANGES["shape_size"]
_T = RANGES["time"]
_W = RANGES["angular_velocity"]
_V = RANGES["velocity"]
_P = RANGES["pressure"]
_R = RANGES["ratio"]
_K = RANGES["curvature"]

TendrilLength = Annotated[float, _quantity("length", *_L)]
SmallLength = Annotated[float, _quantity("length", *_S)]
ShapeSize = Annotated[float, _quantity("length", *_SH, low_open=True)]
Length = Annotated[float, _quantity("length", 0.0, _L[1])]
Angle = Annotated[float, _quantity("angle", -4 * math.pi, 4 * math.pi)]
Time = Annotated[float, _quantity("time", *_T)]
Pressure = Annotated[float, _quantity("pressure", *_P)]
AngularVelocity = Annotated[float, _quantity("angular_velocity", *_W)]
Velocity = Annotated[float, _quantity("velocity", *_V)]
Ratio = Annotated[float, _quantity("dimensionless", *_R)]
PositiveRatio = Annotated[float, _quantity("dimensionless", *_R, low_open=True)]
WireSize = Annotated[float, _quantity("length", 0.0, 1.0, low_open=True)]


def _vector(dimension: str | None) -> BeforeValidator:
    def convert(v: Any, info: ValidationInfo) -> Any:
        if not isinstance(v, (list, tuple)) or len(v) != 3:
            raise ValueError(f"expected a list of 3 values, got {quoted(v)}")
        if dimension is None:
            out = []
            for x in v:
                if isinstance(x, bool) or not isinstance(x, (int, float)):
                    raise ValueError(f"expected 3 plain numbers (a direction), got {quoted(v)}")
                if not math.isfinite(x) or abs(x) > 1e100:
                    raise ValueError(f"must be 3 finite numbers of sensible size, got {quoted(v)}")
                out.append(float(x))
            return out
        lo, hi = RANGES["position"]
        rng = (lo, hi, False, False)
        try:
            return [_convert(x, dimension, info, rng) for x in v]
        except ValueError as exc:
            raise ValueError(f"in {quoted(v)}: {exc}") from None

    return BeforeValidator(convert)


Point = Annotated[list[float], _vector("length")]
Direction = Annotated[list[float], _vector(None)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class TendrilMaterial(_Model):
    """``[tendril.material]``: what the tendril is made of, for its bending demand (SI).

    With it (and ``tendril.radius > 0``) the summary's ``demand`` gives each coiled section's
    surface strain ``r kappa`` and bending moment ``E I kappa``, and flags the sections whose
    strain exceeds ``allowed_strain`` (``overstrained``).
    """

    young_modulus: Annotated[float, _quantity("pressure", *_P, low_open=True)] = Field(
        description="Young's modulus E, Pa"
    )
    allowed_strain: Annotated[float, _quantity("dimensionless", 0.0, 1.0, low_open=True)] = Field(
        description="largest surface (bending) strain, e.g. '4 %' for NiTi over many cycles"
    )


class Tendril(_Model):
    """The tendril: its length, sections and the paper's support-size rules (SI)."""

    length: TendrilLength = Field(description="total length L, m")
    sections: int = Field(ge=1, le=1_000_000, description="number n of equal sections")
    limit_angle: Annotated[float, _quantity("angle", 0.0, 2 * math.pi, low_open=True)] = Field(
        description="largest bending angle of one section, rad"
    )
    min_free_length: Length = Field(
        description="l_min, m (a percentage in the file is of the length)"
    )
    max_support_diameter: ShapeSize | None = Field(
        default=None, description="D_max, m; None: no slip limit"
    )
    radius: SmallLength = Field(
        default=0.0,
        description="the tendril's radius (its body: contact, self-contact, the free coil's "
        "wire), m; 0 is the paper's idealisation (turns may overlap)",
    )
    slip_ratio: PositiveRatio = Field(
        default=3.5,
        description="Goriely-Neukirch ratio for max_support_diameter = 'auto' (D_max = 2 x "
        "slip_ratio x the natural radius)",
    )
    growth_rate: Velocity = Field(
        default=0.0, description="growth of the length while it searches, m/s"
    )
    max_length: TendrilLength | None = Field(
        default=None, description="growth stops at this length, m (default: no limit)"
    )
    friction: Ratio | None = Field(
        default=None, description="friction coefficient with the support (capstan grip)"
    )
    material: TendrilMaterial | None = Field(
        default=None, description="Young's modulus and allowed strain (bending demand)"
    )

    @model_validator(mode="before")
    @classmethod
    def _relative_fields(cls, data: Any) -> Any:
        """Resolve ``min_free_length = "30 %"`` and ``max_support_diameter = "auto"``.

        Anything this cannot resolve is left for the field validators to report.
        """
        if not isinstance(data, dict):
            return data
        data = dict(data)

        def si(key: str, dimension: str, default: Any = None) -> float | None:
            try:
                return to_si(data.get(key, default), dimension, "")
            except InputError:
                return None

        mfl = data.get("min_free_length", 0.0)
        if isinstance(mfl, str) and mfl.strip().endswith("%"):
            frac, L = si("min_free_length", "dimensionless"), si("length", "length")
            lo, hi = RANGES["length"]
            if frac is not None and L is not None and lo <= L <= hi and 0 <= frac <= 1e3:
                data["min_free_length"] = f"{frac * L!r} m"
            elif frac is not None:
                data["min_free_length"] = 0.0  # the length (or the %) gets its own message
        dmax = data.get("max_support_diameter")
        if isinstance(dmax, str) and dmax.strip() == "auto":
            # resolved by the scenario, which knows the natural radius (Scenario._natural_dmax)
            raise ValueError(
                "max_support_diameter = 'auto' is 2 x slip_ratio x the tendril's natural radius, "
                "which a scenario gives ([coiling] rest_curvature or trained_diameter, or "
                '[free_coiling] coil_diameter); give a diameter here (e.g. "17.5 mm")'
            )
        return data

    @model_validator(mode="after")
    def _max_length_above_length(self) -> Tendril:
        if self.max_length is not None and self.max_length < self.length:
            raise ValueError(
                f"max_length ({show(self.max_length, 'length')}) must be >= length "
                f"({show(self.length, 'length')})"
            )
        return self

    @model_validator(mode="after")
    def _material_needs_radius(self) -> Tendril:
        if self.material is not None and not self.radius > 0:
            raise ValueError(
                "[tendril.material] needs tendril.radius > 0 (the bending strain is r kappa); "
                f"radius is {show(self.radius, 'length')}"
            )
        return self

    @property
    def section_length(self) -> float:
        """Length of one section, m."""
        return self.length / self.sections

    @property
    def min_coilable_radius(self) -> float:
        """Smallest support radius that one section can wrap, ``l_i / limit_angle``, m."""
        return self.section_length / self.limit_angle


class FreeCoiling(_Model):
    """The free-coiling (FC) spring of Eq. (10) and the pull it drives."""

    wire_diameter: WireSize = Field(
        description="d_t, m: the free coil is made of the tendril, so the default is "
        "2 x tendril.radius (required when the radius is 0)"
    )
    coil_diameter: WireSize = Field(description="mean coil diameter D, m")
    packing: PositiveRatio = Field(default=1.0, description="spring-packing coefficient c1")
    duration: Time = Field(default=20.0, description="time the pull takes, s")
    shear_modulus: Pressure | None = Field(
        default=None, description="G of the tendril material, Pa (for K and pull force)"
    )
    allowed_shear_stress: Pressure | None = Field(
        default=None,
        gt=0,
        description="largest shear stress the FC wire may carry, Pa; default the NiTi "
        "material's (Wahl-corrected, bounds the pull force)",
    )
    recovery_stress: Pressure | None = Field(
        default=None,
        gt=0,
        description="largest (tensile) recovery stress of the SMA, Pa; default the NiTi "
        "material's; in the spring's wire it is a shear stress of recovery_stress / sqrt(3)",
    )
    enabled: bool = True


class Circumnutation(_Model):
    """The search motion of the base universal joint."""

    mode: str = Field(
        default="3d", description="a registered circumnutation law (tendrilsim.trajectory)"
    )
    cone_angle: Annotated[
        float, _quantity("angle", 0.0, math.pi, low_open=True, high_open=True)
    ] = Field(description="3d: cone half-angle; 2d: sweep amplitude, rad")
    period: Time = Field(description="one revolution (3d) or one back-and-forth (2d), s")
    start_azimuth: Angle = Field(default=0.0, description="3d: start azimuth; 2d: start phase")
    max_periods: float = Field(default=3.0, gt=0, le=10_000)
    cone_growth: Annotated[float, _quantity("angle", 0.0, math.pi)] = Field(
        default=0.0, description="added to cone_angle every period (spiral search), rad"
    )
    direction: Literal["ccw", "cw"] = "ccw"

    @field_validator("mode")
    @classmethod
    def _registered_mode(cls, v: str) -> str:
        from tendrilsim.trajectory.circumnutation import SEARCH_MODES

        if v not in SEARCH_MODES:
            allowed = ", ".join(repr(n) for n in SEARCH_MODES.names())
            raise ValueError(f"unknown circumnutation mode; allowed: {allowed}")
        return v


class Coiling(_Model):
    """Reflex coiling: how the touching angle of each section is found, and how fast it bends."""

    method: Literal["exact", "stepping"] = "exact"
    angle_step: Annotated[float, _quantity("angle", 0.0, math.radians(10), low_open=True)] = Field(
        default=math.radians(0.1), description="stepping: rad"
    )
    rate: AngularVelocity = Field(
        default=math.radians(20.0), description="bending speed of a section, rad/s"
    )
    contact_tolerance: Annotated[float, _quantity("length", 0.0, 1e-3)] = Field(
        default=1e-9, description="clearance counted as touching, m"
    )
    report_tolerance: SmallLength | None = Field(
        default=None,
        description="final chords within this of a support are reported as contact sections, "
        "m; a percentage in the file is of the section length; default 5 % of it",
    )
    law: Literal["geodesic", "tight", "elastic", "touch"] = Field(
        default="tight",
        description="how each coiling section chooses its arc on a cylinder (docs/scenario.md); "
        "the default is elastic where rest_curvature or trained_diameter is given",
    )
    rest_curvature: Annotated[float, _quantity("curvature", *_K, low_open=True)] | None = Field(
        default=None,
        description="elastic law: the curvature kappa0 the reflex switches on, 1/m",
    )
    trained_diameter: ShapeSize | None = Field(
        default=None,
        description="elastic law: instead of rest_curvature, the centre-line diameter D of the "
        "trained (flat) coil, m; kappa0 = 2 / D",
    )
    curvature_frame: Literal["sensed", "material"] = Field(
        default="sensed",
        description="elastic law: the curvature follows the stimulus (sensed) or is fixed in "
        "the material at the touch (material)",
    )
    twist_ratio: Annotated[float, _quantity("dimensionless", 0.0, 100.0, low_open=True)] = Field(
        default=0.75,
        description="elastic law, material frame: c = GJ / EI (1 / (1 + Poisson ratio) for a "
        "round isotropic rod; 0.75 for nu = 1/3)",
    )
    pitch: Length | None = Field(
        default=None,
        gt=0,
        description="distance kept between the centre lines of adjacent turns, m; default the "
        "tendril's diameter",
    )
    min_turns: float = Field(
        default=1.0,
        ge=0,
        le=1000,
        description="turns about the support's axis a wrap needs to hold (grasp criterion)",
    )
    controller: str = Field(
        default="reflex", description="a registered controller (tendrilsim.behaviour.control)"
    )

    @model_validator(mode="before")
    @classmethod
    def _elastic_where_the_curvature_is_known(cls, data: Any) -> Any:
        """No ``law`` given: ``elastic`` where the rest curvature is known (the law that follows
        the Cosserat rod on every row that settles, docs/scenario.md), else ``tight``."""
        if isinstance(data, dict) and "law" not in data:
            if data.get("rest_curvature") is not None or data.get("trained_diameter") is not None:
                data = {**data, "law": "elastic"}
        return data

    @model_validator(mode="after")
    def _elastic_needs_a_curvature(self) -> Coiling:
        if self.rest_curvature is not None and self.trained_diameter is not None:
            raise ValueError(
                "give rest_curvature or trained_diameter, not both (kappa0 = 2 / D: "
                f"{show(self.rest_curvature, 'curvature')} and "
                f"{show(self.trained_diameter, 'length')})"
            )
        if self.law == "elastic" and self.kappa0 is None:
            raise ValueError(
                'law = "elastic" needs rest_curvature (e.g. "500 1/m") or trained_diameter '
                '(e.g. "4 mm")'
            )
        return self

    @property
    def kappa0(self) -> float | None:
        """The elastic law's rest curvature, 1/m (None if neither field is given)."""
        if self.rest_curvature is not None:
            return self.rest_curvature
        if self.trained_diameter is not None:
            return 2.0 / self.trained_diameter
        return None

    @field_validator("controller")
    @classmethod
    def _registered_controller(cls, v: str) -> str:
        from tendrilsim.behaviour.control import CONTROLLERS

        if v not in CONTROLLERS:
            allowed = ", ".join(repr(n) for n in CONTROLLERS.names())
            raise ValueError(f"unknown controller; allowed: {allowed}")
        return v


class CylinderSpec(_Model):
    """A cylinder: a support (graspable) by default."""

    kind: Literal["cylinder"]
    center: Point
    axis: Direction = Field(default_factory=lambda: [0.0, 0.0, 1.0])
    radius: ShapeSize
    length: ShapeSize | None = None
    role: Literal["support", "obstacle"] = "support"
    name: str | None = None
    friction: Annotated[float, _quantity("dimensionless", *RANGES["friction"])] = Field(
        default=DEFAULT_FRICTION,
        description="Coulomb coefficient mu of the shape's surface (robot contacts; combined "
        "with the chain's by tendrilsim.mechanics.combine_friction)",
    )

    @field_validator("axis")
    @classmethod
    def _nonzero_axis(cls, v: list[float]) -> list[float]:
        if math.hypot(*v) == 0:
            raise ValueError("axis must not be the zero vector")
        return v


class SphereSpec(_Model):
    """A sphere: an obstacle (it stops the motion where it is hit)."""

    kind: Literal["sphere"]
    center: Point
    radius: ShapeSize
    role: Literal["obstacle"] = "obstacle"
    name: str | None = None
    friction: Annotated[float, _quantity("dimensionless", *RANGES["friction"])] = Field(
        default=DEFAULT_FRICTION,
        description="Coulomb coefficient mu of the shape's surface (robot contacts; combined "
        "with the chain's by tendrilsim.mechanics.combine_friction)",
    )


class PlaneSpec(_Model):
    """A plane bounding a half-space solid (the side opposite to the normal): an obstacle."""

    kind: Literal["plane"]
    point: Point
    normal: Direction
    role: Literal["obstacle"] = "obstacle"
    name: str | None = None
    friction: Annotated[float, _quantity("dimensionless", *RANGES["friction"])] = Field(
        default=DEFAULT_FRICTION,
        description="Coulomb coefficient mu of the shape's surface (robot contacts; combined "
        "with the chain's by tendrilsim.mechanics.combine_friction)",
    )

    @field_validator("normal")
    @classmethod
    def _nonzero_normal(cls, v: list[float]) -> list[float]:
        if math.hypot(*v) == 0:
            raise ValueError("normal must not be the zero vector")
        return v


ShapeSpec = Annotated[CylinderSpec | SphereSpec | PlaneSpec, Field(discriminator="kind")]


#: standard gravity, m/s^2 (CGPM 1901; z is the stem's axis, up)
STANDARD_GRAVITY = 9.80665


def _gravity(v: Any, info: ValidationInfo) -> Any:
    """``[world] gravity``: 3 accelerations (a vector), or one (its magnitude along -z)."""
    lo, hi = RANGES["acceleration"]
    rng = (lo, hi, False, False)
    if isinstance(v, (list, tuple)):
        if len(v) != 3:
            raise ValueError(f"expected 3 accelerations (x, y, z), got {quoted(v)}")
        try:
            return tuple(_convert(x, "acceleration", info, rng) for x in v)
        except ValueError as exc:
            raise ValueError(f"in {quoted(v)}: {exc}") from None
    g = _convert(v, "acceleration", info, (0.0, hi, False, False))
    return (0.0, 0.0, -g if g else 0.0)


class Table(_Model):
    """A plane the chain lies on (a planar robot built flat on a table), with Coulomb friction.

    The table is the plane through ``point`` with unit ``normal`` (pointing to the side the chain
    lies on); ``friction`` is the coefficient ``mu`` between the modules and the table (required:
    there is no sensible default).
    """

    point: Point = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    normal: Direction
    friction: Annotated[float, _quantity("dimensionless", *RANGES["friction"])] = Field(
        description="Coulomb coefficient mu between the chain and the table"
    )

    @model_validator(mode="after")
    def _unit_normal(self) -> Table:
        n = math.sqrt(sum(x * x for x in self.normal))
        if n < 1e-12:
            raise ValueError("normal must not be the zero vector")
        return self

    @property
    def unit_normal(self) -> tuple[float, float, float]:
        """The normal scaled to length 1."""
        n = math.sqrt(sum(x * x for x in self.normal))
        return (self.normal[0] / n, self.normal[1] / n, self.normal[2] / n)


class World(_Model):
    """``[world]``: gravity and an optional table, shared by robot and climber scenarios. SI.

    ``gravity`` is a vector of accelerations, ``["0 m/s^2", "0 m/s^2", "-9.81 m/s^2"]``, or one
    quantity, its magnitude along -z (``"9.81 m/s^2"``; ``"0 m/s^2"`` is microgravity). The default
    is standard gravity along -z, because z is the stem's axis pointing up (the paper's frames,
    ``docs/conventions.md``): a robot or a climber is tested the way it will be built, on Earth,
    unless the file says otherwise.
    """

    gravity: Annotated[tuple[float, float, float], BeforeValidator(_gravity)] = Field(
        default=(0.0, 0.0, -STANDARD_GRAVITY), description="gravity, m/s^2"
    )
    table: Table | None = None

    @property
    def g(self) -> float:
        """Magnitude of gravity, m/s^2."""
        return math.sqrt(sum(x * x for x in self.gravity))


class Output(_Model):
    """How densely the trajectory is sampled."""

    samples_per_period: int = Field(default=180, ge=2, le=100_000)
    coil_samples: int = Field(default=100, ge=2, le=100_000)
    fc_samples: int = Field(default=50, ge=2, le=100_000)


class Scenario(_Model):
    """A validated scenario, all quantities in SI."""

    @model_validator(mode="before")
    @classmethod
    def _percent_of_section(cls, data: Any) -> Any:
        """Resolve ``coiling.report_tolerance = "5 %"`` (of the section length)."""
        if not isinstance(data, dict):
            return data
        co, td = data.get("coiling"), data.get("tendril")
        if not isinstance(co, dict) or not isinstance(td, dict):
            return data
        rt = co.get("report_tolerance")
        if isinstance(rt, str) and rt.strip().endswith("%"):
            try:
                frac = to_si(rt, "dimensionless", "")
                ls = to_si(td.get("length"), "length", "") / int(td.get("sections", 0))
            except (InputError, TypeError, ValueError, ZeroDivisionError):
                return data  # the field validators report what is wrong
            data = {**data, "coiling": {**co, "report_tolerance": f"{frac * ls!r} m"}}
        return data

    @model_validator(mode="before")
    @classmethod
    def _one_tendril(cls, data: Any) -> Any:
        """The free coil's wire is the tendril: ``free_coiling.wire_diameter`` defaults to
        ``2 x tendril.radius``; ``tendril.max_support_diameter = "auto"`` is ``2 x slip_ratio x``
        the natural radius: ``1 / kappa0`` of ``[coiling]`` (rest_curvature or trained_diameter)
        where given, else the free coil's radius ``coil_diameter / 2`` (paper section 3.4 and
        Table 2: ``D_max = 17.5 mm = 2 x 3.5 x 2.5 mm``)."""
        if not isinstance(data, dict):
            return data
        td, fc, co = data.get("tendril"), data.get("free_coiling"), data.get("coiling")
        if not isinstance(td, dict):
            return data
        co = co if isinstance(co, dict) else {}

        def si(table: dict[str, Any], key: str, dimension: str) -> float | None:
            try:
                return to_si(table.get(key), dimension, "") if key in table else None
            except InputError:
                return None

        if isinstance(fc, dict) and "wire_diameter" not in fc:
            r = si(td, "radius", "length")
            if r is not None and r > 0:
                data = {**data, "free_coiling": {**fc, "wire_diameter": f"{2.0 * r!r} m"}}
        dmax = td.get("max_support_diameter")
        if isinstance(dmax, str) and dmax.strip() == "auto":
            ratio = si(td, "slip_ratio", "dimensionless") if "slip_ratio" in td else 3.5
            natural = None
            k0, dt = si(co, "rest_curvature", "curvature"), si(co, "trained_diameter", "length")
            if k0 is not None and k0 > 0:
                natural = 1.0 / k0
            elif dt is not None and dt > 0:
                natural = 0.5 * dt
            elif isinstance(fc, dict):
                dc = si(fc, "coil_diameter", "length")
                natural = 0.5 * dc if dc is not None and dc > 0 else None
            if natural is not None and ratio is not None:
                dmax_si = f"{2 * ratio * natural!r} m"
                data = {**data, "tendril": {**td, "max_support_diameter": dmax_si}}
        return data

    name: str = "scenario"
    tendril: Tendril
    free_coiling: FreeCoiling
    circumnutation: Circumnutation
    coiling: Coiling = Field(default_factory=Coiling)
    support: list[ShapeSpec] = Field(default_factory=list, max_length=MAX_SHAPES)
    output: Output = Field(default_factory=Output)


_BUILT_IN_SPECS: tuple[type[_Model], ...] = (CylinderSpec, SphereSpec, PlaneSpec)
_support_kinds: tuple[str, ...] = ("cylinder", "sphere", "plane")


def _refresh_support_kinds() -> None:
    """Let ``[[support]]`` take every registered shape kind (:data:`tendrilsim.shapes.SHAPES`).

    The built-in kinds' entries are the models above; a kind registered later brings its own
    pydantic model (:attr:`tendrilsim.shapes.ShapeKind.spec`), added here to the union.
    """
    global _support_kinds
    from tendrilsim.shapes import SHAPES

    names = SHAPES.names()
    if names == _support_kinds:
        return
    extra = tuple(k.spec for _, k in SHAPES.items() if k.spec is not None)
    specs = _BUILT_IN_SPECS + tuple(m for m in extra if m not in _BUILT_IN_SPECS)
    union: Any = Annotated[Union[specs], Field(discriminator="kind")]  # noqa: UP007
    Scenario.model_fields["support"].annotation = list[union]
    Scenario.model_rebuild(force=True)
    _support_kinds = names


_KINDS = ("cylinder", "sphere", "plane")


def _key_problem(key: str, allowed: list[str]) -> str:
    """Why an unknown key is unknown: a typo (closest allowed key) or a look-alike letter."""
    import difflib
    import unicodedata

    odd = [(i, c) for i, c in enumerate(key) if ord(c) > 127 or not c.isprintable()]
    hint = ""
    if odd:
        shown = ", ".join(
            f"{c!r} (U+{ord(c):04X} {unicodedata.name(c, 'unnamed character')}) at position {i + 1}"
            for i, c in odd
        )
        hint = f"; the key contains non-ASCII or invisible characters: {shown}"
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    if close:
        hint += f"; did you mean {close[0]!r}?"
    return f"unknown field{hint} (allowed here: {', '.join(allowed)}; see docs/scenario.md)"


def _allowed_keys(data: Any, parts: list[str]) -> list[str]:
    """The field names of the table at ``parts`` (a pydantic location without the last key)."""
    model: Any = Scenario
    i = 0
    while i < len(parts):
        p = parts[i]
        if i == 0 and p == "world":  # robot and climber files' table (not a tendril field)
            model = World
            i += 1
            continue
        if p == "support":
            i += 1  # the index
            node = data.get("support") if isinstance(data, dict) else None
            idx = int(parts[i]) if i < len(parts) and parts[i].isdigit() else 0
            kind = None
            if isinstance(node, list) and idx < len(node) and isinstance(node[idx], dict):
                kind = node[idx].get("kind")
            model = {"cylinder": CylinderSpec, "sphere": SphereSpec, "plane": PlaneSpec}.get(
                str(kind), CylinderSpec
            )
            i += 1
            if i < len(parts) and parts[i] in _KINDS:
                i += 1
            continue
        field = getattr(model, "model_fields", {}).get(p)
        ann = getattr(field, "annotation", None)
        for a in (ann, *get_args(ann)):  # `Table | None`: the model inside
            if isinstance(a, type) and issubclass(a, BaseModel):
                model = a
                break
        i += 1
    return list(getattr(model, "model_fields", {}))


def _format_errors(err: ValidationError, source: str, data: Any = None) -> list[str]:
    """pydantic's errors in the user's terms: field path, value as written, what is allowed."""
    problems: list[tuple[str, str]] = []
    alternatives: dict[str, list[str]] = {}  # a union's literal choices, by field
    for e in err.errors():
        # tagged unions add the tag to the location: support.0.cylinder.radius -> support[0].radius
        # and other unions their member's schema ("function-before[convert(), float]",
        # "literal['auto']"): the user's field is the path without them
        parts = [str(p) for p in e["loc"] if not _SCHEMA_TAG.search(str(p))]
        pretty: list[str] = []
        for i, p in enumerate(parts):
            if p.isdigit() and pretty:
                pretty[-1] += f"[{p}]"
            elif i > 0 and parts[i - 1].isdigit() and p in _support_kinds:
                continue
            else:
                pretty.append(p)
        if e["type"] == "literal_error" and len(parts) < len(e["loc"]):
            # one member of a union (a quantity or "auto"): said with the other member's problem
            expected = str((e.get("ctx") or {}).get("expected", "")).replace("'", '"')
            alternatives.setdefault(".".join(pretty) or "(top level)", []).append(expected)
            continue
        loc = ".".join(pretty) or "(top level)"
        kind = e["type"]
        value = e.get("input")
        ctx = e.get("ctx") or {}
        got = f" (got {quoted(value)})"
        if kind == "missing":
            msg, got = "required field is missing", ""
        elif kind == "extra_forbidden":
            msg, got = _key_problem(parts[-1], _allowed_keys(data, parts[:-1])), ""
        elif kind == "value_error":
            msg = e["msg"].removeprefix("Value error, ")
            scalar = isinstance(value, (str, int, float)) and not isinstance(value, bool)
            if not scalar or quoted(value) in msg:
                got = ""  # the validator shows the value itself
        elif kind in ("union_tag_invalid", "union_tag_not_found"):
            loc = f"{loc}.kind"
            msg = 'must be "cylinder", "sphere" or "plane"'
            got = (
                " (missing)"
                if kind == "union_tag_not_found"
                else f" (got {quoted(ctx.get('tag', '?'))})"
            )
        elif kind in ("model_type", "model_attributes_type", "dict_type"):
            table = loc.split(".")[-1]
            msg = f"must be a table ([{table}] with its fields, or {{ key = value }})"
        elif kind == "list_type" and loc == "support":
            msg = (
                "write [[support]] (double brackets: a list of tables, one per support), "
                "not [support]"
            )
            got = ""
        elif kind == "list_type":
            msg = "must be a list [ ... ]"
        elif kind == "too_long":
            msg = f"at most {ctx.get('max_length')} entries (got {ctx.get('actual_length')})"
            got = ""
        elif kind == "literal_error":
            msg = f"must be one of {ctx.get('expected', '')}".replace("'", '"')
        elif kind in ("int_type", "int_parsing", "int_from_float"):
            msg = "must be a whole number"
        elif kind in ("float_type", "float_parsing", "finite_number"):
            msg = "must be a plain finite number"
        elif kind in ("bool_type", "bool_parsing"):
            msg = "must be true or false"
        elif kind in ("string_type",):
            msg = "must be text in quotes"
        elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
            op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<"}.get(kind, "<=")
            bound = next(iter(ctx.values()), "?")
            msg = f"must be {op} {bound}"
        else:
            msg = e["msg"].replace("Input should be", "must be")
        problems.append((loc, f"{source}: {loc}: {msg}{got}"))
    out = []
    for loc, text in problems:
        if loc in alternatives:
            text += f"; or {' or '.join(alternatives.pop(loc))}"
        out.append(text)
    for loc, choices in alternatives.items():  # a union whose only problem is its choice
        out.append(f"{source}: {loc}: must be one of {', '.join(choices)}")
    return out


#: a pydantic schema's name in an error's location (a union's member), not a field
_SCHEMA_TAG = re.compile(r"[\[\]()]|^(float|int|str|bool|none)$")


@functools.lru_cache(maxsize=64)  # the models are frozen: a sweep's rows share theirs
def _start_direction(cn: Circumnutation) -> tuple[float, float, float]:
    """Unit direction of the straight tendril at t = 0 (the search law's base pose)."""
    from tendrilsim.trajectory import SEARCH_MODES

    law = SEARCH_MODES[cn.mode].from_scenario(cn)
    x, y, z = (float(v) for v in law.rotation(0.0)[:3, 2])
    return x, y, z


def _segment_distance(p0: Any, p1: Any, q0: Any, q1: Any) -> float:
    """Distance between segments ``[p0, p1]`` and ``[q0, q1]`` (3D)."""
    import numpy as np

    p0, p1, q0, q1 = (np.asarray(v, dtype=np.float64) for v in (p0, p1, q0, q1))
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    c, b = d1 @ r, d1 @ d2
    den = a * e - b * b
    s = float(np.clip((b * f - c * e) / den, 0, 1)) if den > 1e-300 * max(a * e, 1e-300) else 0.0
    t = (b * s + f) / e if e > 0 else 0.0
    if t < 0:
        t, s = 0.0, float(np.clip(-c / a, 0, 1)) if a > 0 else 0.0
    elif t > 1:
        t, s = 1.0, float(np.clip((b - c) / a, 0, 1)) if a > 0 else 0.0
    return float(np.linalg.norm(p0 + s * d1 - (q0 + t * d2)))


def _name_of(i: int, spec: Any) -> str:
    label = f" {spec.name!r}" if spec.name else ""
    return f"support[{i}]{label} ({spec.kind}, {spec.role})"


def consistency_problems(sc: Scenario) -> list[str]:
    """Rules between fields, checked before any work (see docs/scenario.md, "Consistency").

    * ``min_free_length < length``; ``radius < length / 2``;
    * nothing through the stem (the base point), nothing in or touching the straight start pose
      (t = 0): the clearance of the stem and of the start pose to every shape must be at least
      the tendril radius (and > 0);
    * supports do not overlap: the distance between two support cylinders' axes (segments for
      finite ones) is at least the sum of their radii.
    """
    import numpy as np

    from tendrilsim.shapes import SHAPES

    td, cn = sc.tendril, sc.circumnutation
    out: list[str] = []
    if td.min_free_length >= td.length:
        out.append(
            f"tendril.min_free_length ({show(td.min_free_length, 'length')}) must be shorter "
            f"than tendril.length ({show(td.length, 'length')}): no contact could ever start "
            "coiling"
        )
    if td.radius >= td.length / 2:
        out.append(
            f"tendril.radius ({show(td.radius, 'length')}) must be smaller than half of "
            f"tendril.length ({show(td.length, 'length')})"
        )
    origin = np.zeros((1, 3))  # (1, 3): the shapes' fast path for arrays of points
    tip = td.length * np.asarray([_start_direction(cn)])
    shapes: list[Any] = []
    for i, spec in enumerate(sc.support):
        shape = SHAPES[spec.kind].from_spec(spec)
        shapes.append(shape)
        if not hasattr(shape, "signed_distance") or not hasattr(shape, "clearance"):
            continue  # a registered kind without the distance queries: not checked here
        stem = float(shape.signed_distance(origin)[0])
        if stem < td.radius or stem <= 0.0:
            where = (
                f"the stem is {show(-stem, 'length')} inside it"
                if stem < 0
                else f"it is {show(stem, 'length')} from the stem, within the tendril radius"
            )
            out.append(
                f"{_name_of(i, spec)} goes through the stem (the base point, at the origin): "
                f"{where}; depth {show(td.radius - stem, 'length')} with the tendril radius "
                f"{show(td.radius, 'length')}; move the shape away from the origin"
            )
            continue
        clearance = float(shape.clearance(origin, tip)[0])
        if clearance < td.radius or clearance <= 0.0:
            out.append(
                f"{_name_of(i, spec)}: the straight tendril at t = 0 goes "
                f"{show(td.radius - clearance, 'length')} deep into it (clearance of its axis "
                f"{show(clearance, 'length')}, tendril radius {show(td.radius, 'length')}; start "
                f"pose: cone_angle {show(cn.cone_angle, 'angle')}, start_azimuth "
                f"{show(cn.start_azimuth, 'angle')}); start the tendril outside every shape "
                "(change circumnutation.start_azimuth or move the shape)"
            )
    cyl = [
        (i, s, shapes[i])
        for i, s in enumerate(sc.support)
        if isinstance(s, CylinderSpec) and s.role == "support"
    ]
    if len(cyl) <= 200:  # pairs: at most 20,000
        for a in range(len(cyl)):
            for b in range(a + 1, len(cyl)):
                (i, si, ci), (j, sj, cj) = cyl[a], cyl[b]
                hi = ci.half_length if ci.is_finite else 1e4
                hj = cj.half_length if cj.is_finite else 1e4
                d = _segment_distance(
                    ci.center - hi * ci.axis, ci.center + hi * ci.axis,
                    cj.center - hj * cj.axis, cj.center + hj * cj.axis,
                )  # fmt: skip
                overlap = si.radius + sj.radius - d
                if overlap > 0:
                    out.append(
                        f"{_name_of(i, si)} and {_name_of(j, sj)} overlap by "
                        f"{show(overlap, 'length')}: supports must not overlap (their axes at "
                        "least the sum of their radii apart); make one of them an obstacle "
                        '(role = "obstacle") or move it'
                    )
    return out


def scenario_from_dict(
    data: dict[str, Any], source: str = "scenario", *, units_required: bool = False
) -> Scenario:
    """Validate a scenario given as a dictionary (the parsed TOML).

    Parameters
    ----------
    data : dict
        The scenario's tables and fields, quantities as strings with units, or (unless
        ``units_required``) numbers taken as SI.
    source : str
        Name used in error messages (the file path).
    units_required : bool
        Refuse bare numbers for dimensional quantities (what a scenario file must follow).

    Returns
    -------
    Scenario

    Raises
    ------
    InputError
        One message per problem, each with the field path, the value and what is allowed.
    """
    if not isinstance(data, dict):
        raise InputError(f"{source}: a scenario is a table of tables, got {quoted(data)}")
    try:
        _refresh_support_kinds()
        sc = Scenario.model_validate(data, context={_STRICT: units_required})
    except ValidationError as err:
        raise InputError(_format_errors(err, source, data)) from None
    problems = consistency_problems(sc)
    if problems:
        raise InputError([f"{source}: {p}" for p in problems])
    return sc


#: top-level tables that :class:`Scenario`'s own validators read together (``coiling.
#: report_tolerance = "5 %"`` is of ``tendril.length / tendril.sections``; the free coil's wire
#: defaults to the tendril's diameter, and ``max_support_diameter = "auto"`` reads the natural
#: radius from ``[coiling]`` or ``[free_coiling]``): when one of them changes,
#: :func:`scenario_from_edit` validates all of them again
READ_TOGETHER: tuple[frozenset[str], ...] = (
    frozenset({"tendril", "coiling"}),
    frozenset({"tendril", "free_coiling", "coiling"}),
)


def _reuse(new: Any, old: Any, validated: Any) -> Any:
    """``validated`` where ``new`` is the very object ``old`` (a table or a list of tables that
    validated as ``validated``), else ``new`` (to validate)."""
    if new is old and (
        isinstance(validated, BaseModel)
        or (isinstance(validated, list) and all(isinstance(v, BaseModel) for v in validated))
    ):
        return validated
    if isinstance(new, list) and isinstance(old, list) and isinstance(validated, list):
        if len(new) == len(old) == len(validated):
            return [_reuse(n, o, v) for n, o, v in zip(new, old, validated, strict=True)]
    return new


def scenario_from_edit(
    data: dict[str, Any], source: str, base_data: dict[str, Any], base: Scenario | None
) -> Scenario:
    """:func:`scenario_from_dict` of ``data``, a copy of ``base_data`` with some values changed.

    The same result, the same errors, for less work when few tables change (a sweep's
    scenarios): ``base`` is ``scenario_from_dict(base_data)``, and every table (or ``[[support]]``
    entry) of ``data`` that is still the very object of ``base_data`` is taken validated from
    it (pydantic takes a model instance as it is); only the others are validated again, with the
    tables in :data:`READ_TOGETHER`. The consistency rules are all checked again. If anything is
    wrong, the full :func:`scenario_from_dict` runs, so the messages are its own.

    Parameters
    ----------
    data : dict
        The scenario as written; containers changed from ``base_data`` are new objects (e.g.
        copies made along the changed path), the rest are ``base_data``'s.
    source : str
        Name used in error messages.
    base_data : dict
        The scenario ``data`` was made from.
    base : Scenario or None
        ``scenario_from_dict(base_data)`` (with ``units_required`` False); None: validate all
        of ``data``.

    Returns
    -------
    Scenario
        Equal to ``scenario_from_dict(data, source)``.

    Raises
    ------
    InputError
        As :func:`scenario_from_dict`.
    """
    if base is None or not isinstance(data, dict):
        return scenario_from_dict(data, source)
    changed = {k for k, v in data.items() if v is not base_data.get(k, _MISSING)}
    for group in READ_TOGETHER:
        if changed & group:
            changed |= group
    fields = Scenario.model_fields
    mixed = {
        k: v if k in changed or k not in fields else _reuse(v, base_data[k], getattr(base, k))
        for k, v in data.items()
    }
    try:
        _refresh_support_kinds()
        sc = Scenario.model_validate(mixed, context={_STRICT: False})
        ok = not consistency_problems(sc)
    except Exception:  # the full validation below says what is wrong
        ok = False
    return sc if ok else scenario_from_dict(data, source)


_MISSING = object()


def _decode(raw: bytes, p: Path) -> str:
    """The text of a scenario file, or an InputError saying what the file is instead."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")) or (
        len(raw) >= 4 and (raw[1::2].count(0) > len(raw) // 4 or raw[0::2].count(0) > len(raw) // 4)
    ):
        raise InputError(
            f"{p}: is UTF-16 encoded text; save it as UTF-8 (a scenario is a UTF-8 TOML file)"
        )
    if b"\x00" in raw:
        raise InputError(
            f"{p}: is a binary file (a zero byte at offset {raw.index(0)}), not a scenario; "
            "a scenario is a UTF-8 TOML text file (see docs/scenario.md)"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(
            f"{p}: line {line}: byte 0x{raw[exc.start]:02x} is not UTF-8; save the file as UTF-8 "
            "(a scenario is a UTF-8 TOML text file)"
        ) from None
    return text.removeprefix("\ufeff")  # a UTF-8 byte-order mark (some editors write one)


def _toml_problem(exc: _toml.TOMLDecodeError, text: str, p: Path) -> str:
    """A TOML syntax error with the line, and the key for duplicate keys and tables."""
    import re

    msg = str(exc)
    m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
    line_no = int(m.group(1)) if m else 0
    lines = text.splitlines()
    line = lines[line_no - 1].strip() if 0 < line_no <= len(lines) else ""
    where = f"line {line_no}" if line_no else "end of file"
    base = re.sub(r"\s*\(at .*\)$", "", msg)
    if base.startswith("Cannot overwrite a value") or base.startswith("Cannot declare"):
        key = re.match(r"\[*\s*([^=\]]+?)\s*(\]|=)", line)
        name = key.group(1).strip() if key else line
        if line.startswith("["):
            return (
                f"{p}: {where}: the table [{name}] is declared twice (give each table once; use "
                "[[support]] for several supports)"
            )
        return f"{p}: {where}: duplicate key {name!r} (each key may be given once per table)"
    odd = [c for c in line.split("=")[0] if ord(c) > 127]
    if odd:
        import unicodedata

        chars = ", ".join(
            f"{c!r} (U+{ord(c):04X} {unicodedata.name(c, 'unnamed character')})"
            for c in dict.fromkeys(odd)
        )
        return (
            f"{p}: {where}: the key in {line!r} contains non-ASCII characters: {chars}; keys are "
            "plain ASCII letters (a look-alike letter from another alphabet?)"
        )
    return f"{p}: {where}: not valid TOML: {base}" + (f" in: {line}" if line else "")


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Dimensional fields require units (``"50 mm"``; a bare number is refused with the fix).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    Scenario
        All quantities in SI.

    Raises
    ------
    InputError
        If the file is missing, too large, not UTF-8 text, not valid TOML, or does not satisfy
        the schema and the consistency rules (one message per problem), or if it is a robot,
        climber or sweep file (naming the loader that reads it).
    """
    data = read_toml(path)
    _only_kind(data, path, "tendril")
    return scenario_from_dict(data, str(path), units_required=True)


#: what reads each kind of file, for the message of a loader given another kind
LOADERS = {
    "tendril": "tendrilsim.load_scenario",
    "robot": "tendrilsim.robot.load_robot_scenario",
    "climber": "tendrilsim.climber.load_climber_scenario",
    "sweep": "tendrilsim.sweep.load_sweep",
}


def file_kind(data: dict[str, Any]) -> str:
    """What a parsed TOML file describes: ``"robot"`` (a ``[robot]`` table), ``"climber"`` (a
    ``[climber]`` table), ``"sweep"`` (a ``scenario`` file name with ``[[axis]]`` or
    ``[derived]``) or ``"tendril"`` (anything else: its loader reports what is wrong)."""
    if "robot" in data:
        return "robot"
    if "climber" in data:
        return "climber"
    if isinstance(data.get("scenario"), str):
        return "sweep"
    return "tendril"


def _only_kind(data: dict[str, Any], path: str | Path, expected: str) -> None:
    """Refuse a file of another kind than ``expected``, naming the loader that reads it."""
    kind = file_kind(data)
    if kind != expected:
        raise InputError(
            f"{path}: a {kind} file, not a {expected} scenario: read it with {LOADERS[kind]}() "
            "(or tendrilsim.load(), which reads every kind)"
        )


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed TOML of a scenario file (tendril or robot).

    Raises
    ------
    InputError
        If the file cannot be read or is not valid TOML.
    """
    p = Path(path)
    try:
        if p.is_dir():
            raise InputError(f"{p}: is a folder, not a scenario file (a .toml file)")
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(
                f"{p}: {size / 1e6:.1f} MB is too large for a scenario (at most "
                f"{MAX_FILE_BYTES / 1e6:g} MB; at most {MAX_SHAPES} supports)"
            )
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(f"{p}: cannot read the scenario file ({exc.strerror})") from None
    text = _decode(raw, p)
    try:
        return _toml.loads(text)
    except _toml.TOMLDecodeError as exc:
        raise InputError(_toml_problem(exc, text, p)) from None
