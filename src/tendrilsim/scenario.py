"""Scenario files: schema, loading and validation.

A scenario is a TOML file (see ``docs/scenario.md`` for every field). Quantities are given with
units as strings (``"50 mm"``, ``"60 deg"``, ``"30 %"``) or as plain SI numbers; this module is the
only place where a scenario's units are read, through :func:`tendrilsim.units.to_si`. The validated
:class:`Scenario` holds SI floats only.

Invalid input raises :class:`tendrilsim.errors.InputError` with one message per problem, each
naming the field path, the value and what is allowed.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from tendrilsim.errors import InputError
from tendrilsim.units import to_si

__all__ = [
    "Circumnutation",
    "Coiling",
    "CylinderSpec",
    "FreeCoiling",
    "Output",
    "PlaneSpec",
    "Scenario",
    "SphereSpec",
    "Tendril",
    "load_scenario",
    "read_toml",
    "scenario_from_dict",
]


def _quantity(dimension: str) -> BeforeValidator:
    def convert(v: Any) -> Any:
        if isinstance(v, (str, int, float)) and not isinstance(v, bool):
            return to_si(v, dimension, "")
        raise ValueError(f"expected a {dimension} as a number or a string with units, got {v!r}")

    return BeforeValidator(convert)


Length = Annotated[float, _quantity("length")]
Angle = Annotated[float, _quantity("angle")]
Time = Annotated[float, _quantity("time")]
Pressure = Annotated[float, _quantity("pressure")]
AngularVelocity = Annotated[float, _quantity("angular_velocity")]
Velocity = Annotated[float, _quantity("velocity")]
Number = Annotated[float, _quantity("dimensionless")]


def _vector(dimension: str | None) -> BeforeValidator:
    def convert(v: Any) -> Any:
        if not isinstance(v, (list, tuple)) or len(v) != 3:
            raise ValueError(f"expected a list of 3 values, got {v!r}")
        if dimension is None:
            out = []
            for x in v:
                if isinstance(x, bool) or not isinstance(x, (int, float)):
                    raise ValueError(f"expected 3 plain numbers, got {v!r}")
                if not math.isfinite(x):
                    raise ValueError(f"must be finite, got {v!r}")
                out.append(float(x))
            return out
        return [to_si(x, dimension, "") for x in v]

    return BeforeValidator(convert)


Point = Annotated[list[float], _vector("length")]
Direction = Annotated[list[float], _vector(None)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Tendril(_Model):
    """The tendril: its length, sections and the paper's support-size rules (SI)."""

    length: Length = Field(gt=0, description="total length L, m")
    sections: int = Field(ge=1, le=1_000_000, description="number n of equal sections")
    limit_angle: Angle = Field(
        gt=0, le=2 * math.pi, description="largest bending angle of one section, rad"
    )
    min_free_length: Length = Field(
        ge=0, description="l_min, m (a percentage in the file is of the length)"
    )
    max_support_diameter: Length | None = Field(
        default=None, gt=0, description="D_max, m; None: no slip limit"
    )
    radius: Length = Field(default=0.0, ge=0, description="tendril radius used for contact, m")
    slip_ratio: Number = Field(
        default=3.5, gt=0, description="Goriely-Neukirch ratio for max_support_diameter = 'auto'"
    )
    growth_rate: Velocity = Field(
        default=0.0, ge=0, description="growth of the length while it searches, m/s"
    )
    max_length: Length | None = Field(
        default=None, gt=0, description="growth stops at this length, m (default: no limit)"
    )
    friction: Number | None = Field(
        default=None, ge=0, description="friction coefficient with the support (capstan grip)"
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
            if frac is not None:
                data["min_free_length"] = frac * L if L is not None else 0.0
        dmax = data.get("max_support_diameter")
        if isinstance(dmax, str) and dmax.strip() == "auto":
            radius, ratio = si("radius", "length", 0.0), si("slip_ratio", "dimensionless", 3.5)
            if radius is not None and radius <= 0:
                raise ValueError("max_support_diameter = 'auto' needs tendril.radius > 0")
            if radius is not None and ratio is not None:
                data["max_support_diameter"] = 2.0 * ratio * radius
        return data

    @model_validator(mode="after")
    def _max_length_above_length(self) -> Tendril:
        if self.max_length is not None and self.max_length < self.length:
            raise ValueError(
                f"max_length ({self.max_length:g} m) must be >= length ({self.length:g} m)"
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

    wire_diameter: Length = Field(gt=0, description="d_t, m")
    coil_diameter: Length = Field(gt=0, description="mean coil diameter D, m")
    packing: Number = Field(default=1.0, gt=0, description="spring-packing coefficient c1")
    duration: Time = Field(default=20.0, gt=0, description="time the pull takes, s")
    shear_modulus: Pressure | None = Field(
        default=None, gt=0, description="G of the tendril material, Pa (for K and pull force)"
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
    cone_angle: Angle = Field(
        gt=0, lt=math.pi, description="3d: cone half-angle; 2d: sweep amplitude, rad"
    )
    period: Time = Field(gt=0, description="one revolution (3d) or one back-and-forth (2d), s")
    start_azimuth: Angle = Field(default=0.0, description="3d: start azimuth; 2d: start phase")
    max_periods: float = Field(default=3.0, gt=0, le=10_000)
    cone_growth: Angle = Field(
        default=0.0, ge=0, description="added to cone_angle every period (spiral search), rad"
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
    angle_step: Angle = Field(
        default=math.radians(0.1), gt=0, le=math.radians(10), description="stepping: rad"
    )
    rate: AngularVelocity = Field(
        default=math.radians(20.0), gt=0, description="bending speed of a section, rad/s"
    )
    contact_tolerance: Length = Field(
        default=1e-9, ge=0, le=1e-3, description="clearance counted as touching, m"
    )
    report_tolerance: Length | None = Field(
        default=None,
        ge=0,
        description="final chords within this of a support are reported as contact sections, "
        "m; a percentage in the file is of the section length; default 5 % of it",
    )
    law: Literal["geodesic", "tight", "touch"] = Field(
        default="geodesic",
        description="how each coiling section chooses its arc on a cylinder (docs/scenario.md)",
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
    radius: Length = Field(gt=0)
    length: Length | None = Field(default=None, gt=0)
    role: Literal["support", "obstacle"] = "support"
    name: str | None = None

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
    radius: Length = Field(gt=0)
    role: Literal["obstacle"] = "obstacle"
    name: str | None = None


class PlaneSpec(_Model):
    """A plane bounding a half-space solid (the side opposite to the normal): an obstacle."""

    kind: Literal["plane"]
    point: Point
    normal: Direction
    role: Literal["obstacle"] = "obstacle"
    name: str | None = None

    @field_validator("normal")
    @classmethod
    def _nonzero_normal(cls, v: list[float]) -> list[float]:
        if math.hypot(*v) == 0:
            raise ValueError("normal must not be the zero vector")
        return v


ShapeSpec = Annotated[CylinderSpec | SphereSpec | PlaneSpec, Field(discriminator="kind")]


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
            data = {**data, "coiling": {**co, "report_tolerance": frac * ls}}
        return data

    name: str = "scenario"
    tendril: Tendril
    free_coiling: FreeCoiling
    circumnutation: Circumnutation
    coiling: Coiling = Field(default_factory=Coiling)
    support: list[ShapeSpec] = Field(default_factory=list)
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


def _format_errors(err: ValidationError, source: str) -> list[str]:
    problems = []
    for e in err.errors():
        # tagged unions add the tag to the location: support.0.cylinder.radius -> support[0].radius
        parts = [str(p) for p in e["loc"]]
        pretty: list[str] = []
        for i, p in enumerate(parts):
            if p.isdigit() and pretty:
                pretty[-1] += f"[{p}]"
            elif i > 0 and parts[i - 1].isdigit() and p in _support_kinds:
                continue
            else:
                pretty.append(p)
        loc = ".".join(pretty) or "(top level)"
        msg = e["msg"].removeprefix("Value error, ")
        value = e.get("input")
        shown = "" if e["type"] == "missing" or isinstance(value, dict) else f" (got {value!r})"
        if e["type"] == "missing":
            msg = "required field is missing"
        elif e["type"] == "extra_forbidden":
            msg = "unknown field (see docs/scenario.md for the allowed fields)"
        problems.append(f"{source}: {loc}: {msg}{shown}")
    return problems


def scenario_from_dict(data: dict[str, Any], source: str = "scenario") -> Scenario:
    """Validate a scenario given as a dictionary (the parsed TOML).

    Parameters
    ----------
    data : dict
        The scenario's tables and fields, quantities as numbers (SI) or strings with units.
    source : str
        Name used in error messages (the file path).

    Returns
    -------
    Scenario

    Raises
    ------
    InputError
        One message per problem.
    """
    try:
        _refresh_support_kinds()
        return Scenario.model_validate(data)
    except ValidationError as err:
        raise InputError(_format_errors(err, source)) from None


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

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
        If the file is missing, is not valid TOML, or does not satisfy the schema (one message per
        problem).
    """
    return scenario_from_dict(read_toml(path), str(path))


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed TOML of a scenario file (tendril or robot).

    Raises
    ------
    InputError
        If the file cannot be read or is not valid TOML.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{p}: cannot read the scenario file ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{p}: not valid TOML: {exc}") from None
