"""Robot scenario files: the ``[robot]`` section, its checks and its SI model.

A robot scenario is a tendril scenario whose ``[tendril]`` is replaced by ``[robot]`` (a chain of
modules, paper 3.2 last paragraph and 4.2.1); ``[circumnutation]``, ``[[support]]`` and
``[output]`` are the tendril scenario's own (:mod:`tendrilsim.scenario`), validated by the same
models. Every field and its default is in ``docs/robot.md``; the defaults are the paper's module
(Fig. 11). Quantities go through :func:`tendrilsim.units.to_si` only.

Every problem is reported at once, each naming the field path, the value as written and what is
allowed in the user's units (mm, deg, degC, A, s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, ValidationError

from tendrilsim.behaviour.control import CONTROLLERS
from tendrilsim.errors import InputError
from tendrilsim.limits import RANGES, ROBOT_WORK_BUDGET
from tendrilsim.mechanics._friction import DEFAULT_FRICTION
from tendrilsim.mechanics.sma import DEVICES, MAX_CURRENT, SMADevice, SMASpring, SMAWire, get_device
from tendrilsim.scenario import (
    _STRICT,
    Circumnutation,
    Output,
    ShapeSpec,
    World,
    _example_unit,
    _format_errors,
    _lacks_unit,
    _no_unit_message,
    _only_kind,
    read_toml,
)
from tendrilsim.units import format_si, to_si

__all__ = [
    "ActuatorSpec",
    "ModuleSpec",
    "RobotScenario",
    "RobotSpec",
    "SensorSpec",
    "is_robot_scenario",
    "load_robot_scenario",
    "robot_scenario_from_dict",
]

_C0 = 273.15
_REQUIRED = object()

#: the heaviest module a scenario may give, kg: the paper's weighs 0.08 kg; a chain of 100 kg
#: modules is a crane, not a tendril, and the statics of far heavier ones never settle
MAX_MODULE_MASS = 100.0
#: the fastest ideal actuator, rad/s (3600 deg/s): the stop of 90 deg within 25 ms, faster than
#: any control period; a higher rate only makes the hinge's step a jump
MAX_IDEAL_RATE = math.radians(3600.0)
#: the most modules a chain may have, in either form of [robot] (``modules = N`` or a
#: ``[[robot.module]]`` list)
MAX_MODULES = 1000


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, arbitrary_types_allowed=True)


class ActuatorSpec(_Frozen):
    """One hinge's actuator pair: two antagonistic NiTi springs (or an ideal actuator). SI.

    ``model = "sma"``: each spring is an :class:`~tendrilsim.mechanics.sma.SMAWire` heated by
    ``current``; ``"ideal"``: an instantaneous actuator that turns the hinge at ``rate`` while it
    is driven (no thermal lag, no energy).
    """

    model: Literal["sma", "ideal"] = "sma"
    preset: str | None = "section-module"
    wire: SMAWire
    active_length: float
    mounted_length: float
    current: float
    rate: float
    h: float | None = None
    emissivity: float = 0.0

    @property
    def stroke(self) -> float:
        """Full recovered length change of one spring, m (``mounted - active``)."""
        return self.mounted_length - self.active_length

    @property
    def spring(self) -> SMASpring:
        """The spring's force element: close-wound when active (``n = active_length / d`` coils)
        of mean diameter ``wire length / (pi n)``, trained (zero force when hot) at
        ``active_length``."""
        d = self.wire.diameter
        n = self.active_length / d
        D = self.wire.length / (math.pi * n)
        return SMASpring.from_geometry(d, D, n, self.active_length, self.wire.material)


class SensorSpec(_Frozen):
    """The lateral switches: ``span`` is where they sit, ``threshold`` their reach (m)."""

    span: Literal["basal", "body"] = "basal"
    threshold: float = 1.0e-3


class ModuleSpec(_Frozen):
    """One module (paper Fig. 11). SI units.

    The module is a rigid basal element from its base to the hinge (``hinge`` from the base) and a
    rigid upper element from the hinge to its top (``length``); the next module starts at its top.
    """

    length: float
    hinge: float
    width: float
    mass: float
    dof: Literal["2d", "3d"]
    limit_angle: float
    lever_arm: float
    actuator: ActuatorSpec
    sensors: SensorSpec
    mass_center: float = math.nan
    hinge_friction: float = 0.0
    hinge_damping: float = 0.0
    friction: float = DEFAULT_FRICTION
    #: whether the file gave ``hinge_damping``: where it did not, the MuJoCo engine gives the
    #: paper's pin joint its estimated damping (``tendrilsim.export._robot_mjcf.PIN_DAMPING``);
    #: the statics' balances do not depend on damping
    damping_written: bool = True

    @property
    def center(self) -> float:
        """Centre of mass from the module's base (straight), m: ``mass_center`` or the middle."""
        return 0.5 * self.length if math.isnan(self.mass_center) else self.mass_center

    @property
    def element_masses(self) -> tuple[float, float]:
        """Masses lumped at the middles of the basal and the upper element, kg.

        Split so that their centre is :attr:`center`: the upper element's share is
        ``(2 c - h) / l`` (``h`` the hinge, ``l`` the length); at the default centre (the middle)
        each element has the mass in proportion to its length.
        """
        if self.length <= 0.0:
            return (0.0, self.mass)
        f_u = min(max((2.0 * self.center - self.hinge) / self.length, 0.0), 1.0)
        return ((1.0 - f_u) * self.mass, f_u * self.mass)

    @property
    def hinges(self) -> int:
        """Number of hinges: 1 (2d) or 2 orthogonal ones (3d)."""
        return 1 if self.dof == "2d" else 2

    @property
    def radius(self) -> float:
        """Half the width: how far the body reaches from its axis, m (used for contact)."""
        return 0.5 * self.width

    @property
    def free_angle(self) -> float:
        """The hinge angle a fully recovered spring would give, rad (``stroke / lever_arm``)."""
        return self.actuator.stroke / self.lever_arm


class RobotSpec(_Frozen):
    """The ``[robot]`` section, SI units."""

    modules: tuple[ModuleSpec, ...]
    controller: str
    controller_params: dict[str, Any]
    control_period: float
    duration: float
    tail: float
    ambient: float
    min_free_length: float
    max_support_diameter: float | None
    grasp_wrap: float
    supply_current: float | None
    engine: str = "kinematic"
    hinge: str = "statics"
    payload: float = 0.0

    @property
    def length(self) -> float:
        """Length of the straight chain, m."""
        return sum(m.length for m in self.modules)

    @property
    def mass(self) -> float:
        """Mass of the chain, kg."""
        return sum(m.mass for m in self.modules)


class _Shared(BaseModel):
    """The sections a robot scenario shares with the tendril scenario (validated by its models)."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    circumnutation: Circumnutation
    support: list[ShapeSpec] = []
    output: Output = Output()
    world: World = World()


class RobotScenario(_Frozen):
    """A validated robot scenario (SI)."""

    name: str = "robot"
    robot: RobotSpec
    circumnutation: Circumnutation
    support: tuple[Any, ...] = ()
    output: Output = Output()
    world: World = World()
    #: the scenario as given (the parsed TOML, quantities as written): a robot result keeps it so
    #: that its MJCF can be exported again (``tendrilsim export RESULT``). Not part of the
    #: scenario's identity: equal scenarios written differently compare equal.
    source: dict[str, Any] | None = None

    def _identity(self) -> tuple[Any, ...]:
        return tuple(getattr(self, f) for f in type(self).model_fields if f != "source")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RobotScenario):
            return NotImplemented
        return self._identity() == other._identity()

    def __hash__(self) -> int:
        return hash(self._identity())


# -------------------------------------------------------------------------------------------------
@dataclass
class _Reader:
    """Reads quantities from a table, collecting every problem."""

    source: str
    units_required: bool = False
    problems: list[str] = field(default_factory=list)

    def fail(self, path: str, msg: str) -> None:
        self.problems.append(f"{self.source}: {path}: {msg}")

    def quantity(
        self,
        table: dict[str, Any],
        key: str,
        path: str,
        dimension: str,
        show: str,
        default: Any = _REQUIRED,
        *,
        gt: float | None = None,
        ge: float | None = None,
        le: float | None = None,
        lt: float | None = None,
        none_ok: bool = False,
    ) -> Any:
        """The SI value of ``table[key]`` checked against the bounds (shown in ``show`` units)."""
        where = f"{path}.{key}" if path else key
        if key not in table:
            if default is _REQUIRED:
                self.fail(where, "required field is missing")
                return math.nan
            return default
        raw = table[key]
        if none_ok and isinstance(raw, str) and raw.strip().lower() in ("none", "off"):
            return None
        si_unit = {
            "temperature": "K",
            "length": "m",
            "angle": "rad",
            "time": "s",
            "angular_velocity": "rad/s",
        }.get(dimension, "")

        def s(x: float) -> str:
            if not si_unit:
                return format_si(x, _SI_UNITS.get(dimension, ""), digits=6)
            return format_si(x, si_unit, scale=show, digits=6)

        unit = _unit_of_fix(dimension, show)
        if self.units_required and unit and _lacks_unit(raw, dimension):
            self.fail(where, _no_unit_message(raw, dimension, unit, _interval(s, gt, ge, lt, le)))
            return math.nan
        try:
            v = to_si(raw, dimension, "")
        except InputError as exc:
            self.fail(where, str(exc))
            return math.nan
        ok = (
            (gt is None or v > gt)
            and (ge is None or v >= ge)
            and (lt is None or v < lt)
            and (le is None or v <= le)
        )
        if not ok:
            bounds = [
                f"{op} {s(b)}"
                for op, b in ((">", gt), (">=", ge), ("<", lt), ("<=", le))
                if b is not None
            ]
            self.fail(where, f"must be {' and '.join(bounds)}, got {raw!r}")
            return math.nan
        return v

    def choice(
        self, table: dict[str, Any], key: str, path: str, allowed: tuple[str, ...], default: str
    ) -> str:
        raw = table.get(key, default)
        if raw not in allowed:
            self.fail(f"{path}.{key}", f"must be one of {list(allowed)}, got {raw!r}")
            return default
        return str(raw)

    def table(self, parent: dict[str, Any], key: str, path: str) -> dict[str, Any]:
        raw = parent.get(key, {})
        if not isinstance(raw, dict):
            self.fail(f"{path}.{key}" if path else key, f"expected a table, got {raw!r}")
            return {}
        return raw

    def unknown(self, table: dict[str, Any], allowed: set[str], path: str) -> None:
        for k in table:
            if k not in allowed:
                self.fail(
                    f"{path}.{k}" if path else k,
                    f"unknown field (allowed: {sorted(allowed)}; see docs/robot.md)",
                )


_SI_UNITS = {
    "current": "A",
    "mass": "kg",
    "angular_velocity": "rad/s",
    "heat_transfer_coefficient": "W/(m^2*K)",
    "torque": "N*m",
    "rotational_damping": "N*m*s/rad",
    "dimensionless": "",
}

#: the robot's dimensions beyond the tendril's that a file must give with a unit, and the unit a
#: fix suggests where the field's display unit is not a plain one
#: the unit a controller parameter's fix suggests, by dimension
_DISPLAY = {"time": "s", "angle": "deg", "current": "A", "length": "mm", "temperature": "degC"}

_OWN_UNITS = {
    "temperature": "degC",
    "mass": "kg",
    "current": "A",
    "heat_transfer_coefficient": "W/(m^2*K)",
    "torque": "N*m",
    "rotational_damping": "N*m*s/rad",
}


def _unit_of_fix(dimension: str, show: str) -> str:
    """The unit a bare number of ``dimension`` is shown with in the fix ("" : no unit needed).

    The tendril's rule (:func:`tendrilsim.scenario._example_unit`) for its dimensions, and for
    the robot's own (temperature, mass, current, heat transfer): every dimensional quantity.
    The field's display unit ``show`` is suggested (``"50 ms"`` for ``control_period``).
    """
    if not (_example_unit(dimension) or dimension in _OWN_UNITS):
        return ""
    return show or _OWN_UNITS.get(dimension, "") or _example_unit(dimension)


def _interval(
    s: Any, gt: float | None, ge: float | None, lt: float | None, le: float | None
) -> str:
    """``'(0, 10000] mm'``: the bounds in the field's display unit (``s`` formats one value)."""
    lo = gt if gt is not None else ge
    hi = lt if lt is not None else le
    if lo is None and hi is None:
        return ""
    low, _, unit = s(lo if lo is not None else hi).partition(" ")
    low = "-inf" if lo is None else low
    high = "inf" if hi is None else s(hi).partition(" ")[0]
    opening = "(" if gt is not None or lo is None else "["
    closing = ")" if lt is not None or hi is None else "]"
    return f"{opening}{low}, {high}{closing} {unit}".rstrip()


_MODULE_KEYS = {
    "length", "hinge", "width", "mass", "dof", "limit_angle", "lever_arm", "mass_center",
    "hinge_friction", "hinge_damping", "friction",
}  # fmt: skip
_ACTUATOR_KEYS = {
    "model", "preset", "wire_diameter", "outer_diameter", "active_length", "mounted_length",
    "austenite_start", "austenite_finish", "martensite_start", "martensite_finish", "current",
    "rate", "h", "emissivity",
}  # fmt: skip
_ROBOT_KEYS = {
    "modules", "module", "controller", "control_period", "duration", "tail", "ambient",
    "min_free_length", "max_support_diameter", "grasp_wrap", "supply_current", "supply_limit",
    "engine", "hinge", "payload",
}  # fmt: skip


def _actuator(r: _Reader, raw: dict[str, Any], path: str) -> ActuatorSpec | None:
    r.unknown(raw, _ACTUATOR_KEYS, path)
    model = r.choice(raw, "model", path, ("sma", "ideal"), "sma")
    preset = raw.get("preset", "section-module")
    dev: SMADevice | None = None
    if preset is not None:
        try:
            dev = get_device(str(preset))
        except InputError:
            r.fail(f"{path}.preset", f"unknown preset {preset!r}; presets: {sorted(DEVICES)}")
            return None
    explicit = "wire_diameter" in raw or "outer_diameter" in raw
    if dev is None and not explicit:
        r.fail(path, "give a preset (e.g. 'section-module') or wire_diameter and outer_diameter")
        return None
    default_d = dev.wire_diameter if dev is not None else _REQUIRED
    d = r.quantity(raw, "wire_diameter", path, "length", "um", default_d, gt=0.0, le=0.01)
    active = r.quantity(raw, "active_length", path, "length", "mm", 29.0e-3, gt=0.0, le=1.0)
    mounted = r.quantity(raw, "mounted_length", path, "length", "mm", 36.0e-3, gt=0.0, le=1.0)
    if explicit:
        od = r.quantity(raw, "outer_diameter", path, "length", "mm", gt=0.0, le=0.1)
        if math.isfinite(od) and math.isfinite(d) and od <= d:
            r.fail(
                f"{path}.outer_diameter", f"must be > wire_diameter, got {raw['outer_diameter']!r}"
            )
            return None
    if math.isfinite(active) and math.isfinite(mounted) and mounted <= active:
        r.fail(
            f"{path}.mounted_length",
            f"must be > active_length ({format_si(active, 'm', scale='mm')}), got "
            f"{raw.get('mounted_length', '36 mm')!r}",
        )
    temps = {}
    for key in ("austenite_start", "austenite_finish", "martensite_start", "martensite_finish"):
        if key in raw:
            temps[key] = r.quantity(raw, key, path, "temperature", "degC", gt=0.0)
    cur_default = dev.current if dev is not None else 2.0
    current = r.quantity(raw, "current", path, "current", "A", cur_default, gt=0.0, le=MAX_CURRENT)
    rate = r.quantity(
        raw, "rate", path, "angular_velocity", "deg/s", math.radians(20.0), gt=0.0,
        le=MAX_IDEAL_RATE,
    )  # fmt: skip
    h = r.quantity(raw, "h", path, "heat_transfer_coefficient", "", None, ge=0.0)
    eps = r.quantity(raw, "emissivity", path, "dimensionless", "", 0.0, ge=0.0, le=1.0)
    if r.problems:
        return None
    if dev is not None:
        material = dev.material
        length = dev.wire_length
    else:  # pragma: no cover - explicit without preset: Table 3 NiTi
        from tendrilsim.mechanics.materials import nitinol_table3

        material = nitinol_table3()
        length = math.nan
    if explicit:
        # close-wound when active, as the preset: n_c = active / d coils of mean diameter OD - d
        length = active / d * math.pi * (od - d)
    if temps:
        try:
            material = material.with_transformation(**temps)  # re-checks the order
        except InputError as exc:
            for p in exc.problems:
                r.fail(path, p)
            return None
    try:
        wire = SMAWire(d, length, material)
    except InputError as exc:
        for p in exc.problems:
            r.fail(path, p)
        return None
    return ActuatorSpec(
        model=model,  # type: ignore[arg-type]
        preset=None if preset is None else str(preset), wire=wire,
        active_length=active, mounted_length=mounted, current=current, rate=rate, h=h,
        emissivity=eps,
    )  # fmt: skip


def _module(r: _Reader, raw: Any, path: str) -> ModuleSpec | None:
    if not isinstance(raw, dict):
        r.fail(path, f"expected a table of module fields, got {raw!r}")
        return None
    r.unknown(raw, _MODULE_KEYS | {"actuator", "sensors"}, path)
    n0 = len(r.problems)
    length = r.quantity(raw, "length", path, "length", "mm", 78.0e-3, gt=0.0, le=10.0)
    hinge_default = 30.0e-3 if "length" not in raw else min(30.0e-3, length)
    hinge = r.quantity(raw, "hinge", path, "length", "mm", hinge_default, ge=0.0)
    if math.isfinite(hinge) and math.isfinite(length) and hinge > length:
        r.fail(
            f"{path}.hinge",
            f"must be between 0 mm and the module's length ({format_si(length, 'm', scale='mm')})"
            f", got {raw.get('hinge')!r}",
        )
    width = r.quantity(raw, "width", path, "length", "mm", 24.0e-3, gt=0.0, le=1.0)
    mass = r.quantity(raw, "mass", path, "mass", "kg", 0.08, ge=0.0, le=MAX_MODULE_MASS)
    center = r.quantity(raw, "mass_center", path, "length", "mm", math.nan, ge=0.0)
    if math.isfinite(center) and math.isfinite(length) and math.isfinite(hinge):
        lo, hi = 0.5 * hinge, 0.5 * (hinge + length)
        if not lo - 1e-12 <= center <= hi + 1e-12:
            r.fail(
                f"{path}.mass_center",
                f"must lie between the middles of the basal and the upper element "
                f"([{lo * 1e3:.6g}, {hi * 1e3:.6g}] mm from the module's base), got "
                f"{raw.get('mass_center')!r}",
            )
    fric = r.quantity(raw, "hinge_friction", path, "torque", "N*m", 0.0, ge=0.0, le=1e3)
    damp = r.quantity(
        raw, "hinge_damping", path, "rotational_damping", "N*m*s/rad", 0.0, ge=0.0, le=1e3
    )
    lo, hi = RANGES["friction"]
    mu = r.quantity(raw, "friction", path, "dimensionless", "", DEFAULT_FRICTION, ge=lo, le=hi)
    dof = r.choice(raw, "dof", path, ("2d", "3d"), "2d")
    limit = r.quantity(
        raw, "limit_angle", path, "angle", "deg", math.radians(17.0), gt=0.0, le=math.pi / 2
    )
    lever = r.quantity(
        raw, "lever_arm", path, "length", "mm", 0.5 * width if math.isfinite(width) else 0.012,
        gt=0.0, le=1.0,
    )  # fmt: skip
    act = _actuator(r, r.table(raw, "actuator", path), f"{path}.actuator")
    sraw = r.table(raw, "sensors", path)
    r.unknown(sraw, {"span", "threshold"}, f"{path}.sensors")
    span = r.choice(sraw, "span", f"{path}.sensors", ("basal", "body"), "basal")
    thr = r.quantity(sraw, "threshold", f"{path}.sensors", "length", "mm", 1.0e-3, ge=0.0, le=0.1)
    if len(r.problems) > n0 or act is None:
        return None
    return ModuleSpec(
        length=length, hinge=hinge, width=width, mass=mass, dof=dof,  # type: ignore[arg-type]
        limit_angle=limit, lever_arm=lever, actuator=act,
        sensors=SensorSpec(span=span, threshold=thr),  # type: ignore[arg-type]
        mass_center=center, hinge_friction=fric, hinge_damping=damp, friction=mu,
        damping_written="hinge_damping" in raw,
    )  # fmt: skip


def _controller(
    r: _Reader, raw: Any, modules: tuple[ModuleSpec, ...]
) -> tuple[str, dict[str, Any]]:
    from tendrilsim.robot import _controllers  # noqa: F401  (registers timer and angle)

    n0 = len(r.problems)
    if raw is None:
        raw = "timer"
    if isinstance(raw, str):
        raw = {"name": raw}
    if not isinstance(raw, dict):
        r.fail("robot.controller", f"expected a name or a table with name = ..., got {raw!r}")
        return "timer", {}
    name = raw.get("name", "timer")
    if name not in CONTROLLERS.names():
        r.fail(
            "robot.controller.name",
            f"unknown controller {name!r}; registered: {list(CONTROLLERS.names())}",
        )
        return str(name), {}
    cls = CONTROLLERS[name]
    if getattr(cls, "DRIVES", "robot") != "robot":
        robots = [k for k, c in CONTROLLERS.items() if getattr(c, "DRIVES", "robot") == "robot"]
        r.fail(
            "robot.controller.name",
            f"{name!r} drives a tendril's sections (its commands bend them), not a robot's "
            f"modules; a robot's controllers: {robots}",
        )
        return str(name), {}
    units: dict[str, str] = getattr(cls, "UNITS", {})
    fields = set(units) or set(getattr(cls, "__dataclass_fields__", {}))
    params: dict[str, Any] = {}
    for k, v in raw.items():
        if k == "name":
            continue
        if fields and k not in fields:
            r.fail(
                f"robot.controller.{k}",
                f"unknown parameter of controller {name!r} (allowed: {sorted(fields)})",
            )
            continue
        if k in units:
            unit = _unit_of_fix(units[k], _DISPLAY.get(units[k], ""))
            if r.units_required and unit and _lacks_unit(v, units[k]):
                r.fail(f"robot.controller.{k}", _no_unit_message(v, units[k], unit))
                continue
            try:
                params[k] = to_si(v, units[k], "")
            except InputError as exc:
                r.fail(f"robot.controller.{k}", str(exc))
                continue
            if units[k] in ("current", "time") and not params[k] > 0.0:
                r.fail(f"robot.controller.{k}", f"must be > 0 {unit or 's'}, got {v!r}")
        else:
            params[k] = v
    if "current" in fields and "current" not in params and modules:
        params["current"] = modules[0].actuator.current
    cur = params.get("current")
    if isinstance(cur, (int, float)) and not cur <= MAX_CURRENT:
        r.fail(
            "robot.controller.current",
            f"must be <= {MAX_CURRENT:g} A (the limit of tendrilsim design sma: a NiTi actuator "
            f"wire of the paper's sizes takes a few A), got {raw.get('current')!r}",
        )
    if len(r.problems) > n0:
        return str(name), params
    try:
        cls(**params)
    except (InputError, TypeError, ValueError) as exc:
        r.fail("robot.controller", str(exc))
    return str(name), params


def robot_scenario_from_dict(
    data: dict[str, Any], source: str = "scenario", *, units_required: bool = False
) -> RobotScenario:
    """Validate a robot scenario given as a dictionary (the parsed TOML).

    Parameters
    ----------
    data : dict
        The scenario's tables and fields, quantities as strings with units, or (unless
        ``units_required``) numbers taken as SI.
    source : str
        Name used in error messages (the file path).
    units_required : bool
        Refuse bare numbers for dimensional quantities, as :func:`load_robot_scenario` does
        (what a scenario file must follow; zero may stay bare, except a temperature).

    Returns
    -------
    RobotScenario

    Raises
    ------
    InputError
        One message per problem, each naming the field, the value and what is allowed.
    """
    r = _Reader(source, units_required)
    r.unknown(data, {"name", "robot", "circumnutation", "support", "output", "world"}, "")
    rob = r.table(data, "robot", "")
    r.unknown(rob, _ROBOT_KEYS, "robot")
    raw_mod = rob.get("module", {})
    count = rob.get("modules")
    if count is not None and (isinstance(count, bool) or not isinstance(count, int)):
        r.fail("robot.modules", f"must be a whole number of modules (1 to 1000), got {count!r}")
        count = None
    elif count is not None and not 1 <= count <= MAX_MODULES:
        r.fail("robot.modules", f"must be 1 to {MAX_MODULES}, got {count!r}")
        count = None
    modules: list[ModuleSpec | None] = []
    if isinstance(raw_mod, list) and len(raw_mod) > MAX_MODULES:
        r.fail(
            "robot.module",
            f"{len(raw_mod)} [[robot.module]] tables; a chain has 1 to {MAX_MODULES} modules",
        )
        raise InputError(r.problems)  # not one check of 10,000 tables more
    if isinstance(raw_mod, list):
        if not raw_mod:
            r.fail("robot.module", "the list of modules is empty")
        if count is not None and count != len(raw_mod):
            r.fail(
                "robot.modules",
                f"says {count} but {len(raw_mod)} [[robot.module]] tables are given; give one "
                "of the two, or make them agree",
            )
        modules = [_module(r, m, f"robot.module[{i}]") for i, m in enumerate(raw_mod)]
    else:
        if count is None and "modules" not in rob:
            r.fail("robot.modules", "required: the number of modules (or a [[robot.module]] list)")
        one = _module(r, raw_mod, "robot.module")
        modules = [one] * (count or 0)
    mods = tuple(m for m in modules if m is not None)
    if mods and len({m.dof for m in mods}) > 1:
        r.fail("robot.module", "all modules must have the same dof ('2d' or '3d')")
    ctrl, params = _controller(r, rob.get("controller"), mods)
    period = r.quantity(rob, "control_period", "robot", "time", "ms", 0.05, gt=0.0, le=1.0)
    duration = r.quantity(rob, "duration", "robot", "time", "s", 600.0, gt=0.0, le=1.0e5)
    tail = r.quantity(rob, "tail", "robot", "time", "s", 20.0, ge=0.0, le=1.0e4)
    ambient = r.quantity(
        rob, "ambient", "robot", "temperature", "degC", _C0 + 25.0, gt=_C0 - 60.0, lt=_C0 + 200.0
    )
    total = sum(m.length for m in mods)
    mfl_raw = rob.get("min_free_length", 0.0)
    if isinstance(mfl_raw, str) and mfl_raw.strip().endswith("%"):
        frac = r.quantity(rob, "min_free_length", "robot", "dimensionless", "", ge=0.0, lt=1.0)
        mfl = frac * total
    else:
        mfl = r.quantity(rob, "min_free_length", "robot", "length", "mm", 0.0, ge=0.0)
    dmax = r.quantity(
        rob, "max_support_diameter", "robot", "length", "mm", None, gt=0.0, none_ok=True
    )
    wrap = r.quantity(rob, "grasp_wrap", "robot", "angle", "deg", math.pi, gt=0.0, le=4.0 * math.pi)
    # the supply's current: `supply_current` (its first name, `supply_limit`, still read)
    supply_key = (
        "supply_limit"
        if "supply_limit" in rob and "supply_current" not in rob
        else ("supply_current")
    )
    if "supply_limit" in rob and "supply_current" in rob:
        r.fail("robot.supply_limit", "the older name of supply_current: give one of the two")
    supply = r.quantity(
        rob, supply_key, "robot", "current", "A", None, gt=0.0, le=1e4, none_ok=True
    )
    payload = r.quantity(rob, "payload", "robot", "mass", "kg", 0.0, ge=0.0, le=1e4)
    from tendrilsim.robot.engines import ENGINES, HINGES

    engine = r.choice(rob, "engine", "robot", tuple(ENGINES.names()), "kinematic")
    hinge_model = r.choice(rob, "hinge", "robot", tuple(HINGES.names()), "statics")
    if math.isfinite(period) and math.isfinite(duration) and mods:
        work = estimate_robot_work(len(mods), mods[0].hinges, period, duration)
        if work > ROBOT_WORK_BUDGET:
            r.fail(
                "robot.control_period",
                f"{rob.get('control_period', '50 ms')!r} over the duration "
                f"({rob.get('duration', '600 s')!r}) is {duration / period:.3g} control steps; "
                f"with {len(mods)} modules that is about {work:.3g} hinge updates, more than the "
                f"budget of {ROBOT_WORK_BUDGET:.0e}; lengthen control_period or shorten duration",
            )
    for m in mods:
        if m.actuator.model == "sma" and m.actuator.wire.material.austenite_finish <= ambient:
            r.fail(
                "robot.ambient",
                f"{rob.get('ambient', '25 degC')!r} is at or above the springs' austenite_finish "
                f"({format_si(m.actuator.wire.material.austenite_finish, 'K', scale='degC')}): "
                "nothing to actuate",
            )
            break
    shared = None
    try:
        shared = _Shared.model_validate(
            {k: data[k] for k in ("circumnutation", "support", "output", "world") if k in data},
            context={_STRICT: units_required},
        )
    except ValidationError as err:
        r.problems += _format_errors(err, source)
    if mods and not r.problems:
        for where, msg in engine_problems(mods, engine, hinge_model, payload, data):
            r.fail(where, msg)
    if r.problems:
        raise InputError(r.problems)
    spec = RobotSpec(
        modules=mods, controller=ctrl, controller_params=params, control_period=period,
        duration=duration, tail=tail, ambient=ambient, min_free_length=mfl,
        max_support_diameter=dmax, grasp_wrap=wrap, supply_current=supply, engine=engine,
        hinge=hinge_model, payload=payload,
    )  # fmt: skip
    assert shared is not None
    return RobotScenario(
        name=str(data.get("name", "robot")), robot=spec, circumnutation=shared.circumnutation,
        support=tuple(shared.support), output=shared.output, world=shared.world,
        source=data,
    )  # fmt: skip


def _written(data: dict[str, Any] | None, module: int | None, key: str, default: str) -> str:
    """A field of ``[robot]`` (or of module ``module``) as the file wrote it, for messages."""
    rob = (data or {}).get("robot", {})
    table: Any = rob if isinstance(rob, dict) else {}
    if module is not None:
        raw = table.get("module", {})
        table = raw[module] if isinstance(raw, list) and module < len(raw) else raw
    value = table.get(key, default) if isinstance(table, dict) else default
    return repr(value)


def engine_problems(
    modules: tuple[ModuleSpec, ...],
    engine: str,
    hinge: str,
    payload: float,
    data: dict[str, Any] | None = None,
) -> list[tuple[str, str]]:
    """What the chosen engine and hinge model cannot run: ``(field, message)`` pairs.

    The checks a run would otherwise make only once it has started; ``tendrilsim validate`` and
    ``tendrilsim run`` make the same ones, also after ``--engine`` or ``--hinge``:

    - the ``mujoco`` engine needs MuJoCo installed, and it integrates the chain's dynamics: a
      massless module has no inertia for its integrator (the run never settles); an ``ideal``
      actuator it drives through a joint equality, as the kinematic engine turns it;
    - the ``kinematic`` hinge has no forces at all: a payload would be ignored without a word.

    Parameters
    ----------
    modules : tuple of ModuleSpec
    engine, hinge : str
        ``[robot] engine`` and ``[robot] hinge`` (or the flags that override them).
    payload : float
        ``[robot] payload``, kg.
    data : dict, optional
        The parsed file, to quote values as written.
    """
    out: list[tuple[str, str]] = []
    listed = isinstance((data or {}).get("robot", {}).get("module"), list)
    if engine == "mujoco":
        import importlib.util

        if importlib.util.find_spec("mujoco") is None:
            out.append(
                (
                    "robot.engine",
                    "'mujoco' needs MuJoCo, an optional extra: pip install 'tendrilsim[physics]' "
                    "(or choose engine = 'kinematic')",
                )
            )
        massless = [j for j, m in enumerate(modules) if m.mass <= 0.0]
        if massless:
            j = massless[0]
            out.append(
                (
                    f"robot.module[{j}].mass" if listed else "robot.module.mass",
                    f"the mujoco engine integrates the chain's dynamics and needs every module's "
                    f"mass > 0 kg (the paper's is 0.08 kg), got "
                    f"{_written(data, j if listed else None, 'mass', '0 kg')}; or use engine = "
                    "'kinematic'",
                )
            )
    if engine == "kinematic" and hinge == "kinematic" and payload > 0.0:
        out.append(
            (
                "robot.payload",
                f"the kinematic hinge has no forces and would ignore it, got "
                f"{_written(data, None, 'payload', '?')}; use hinge = 'statics' (or engine = "
                "'mujoco') to carry a payload, or leave payload out",
            )
        )
    return out


def estimate_robot_work(modules: int, hinges: int, control_period: float, duration: float) -> float:
    """Hinge updates of a run before it starts: ``modules x hinges x control steps x physics
    steps`` (one physics step per control period for the kinematic engine; its springs' thermal
    sub-steps, at most 50 ms each, counted as one each).

    Compared with :data:`tendrilsim.limits.ROBOT_WORK_BUDGET` at validation.
    """
    steps = duration / control_period + 1.0
    substeps = max(1.0, math.ceil(control_period / 0.05))
    return float(modules * hinges * steps * (1.0 + substeps))


def is_robot_scenario(path: str | Path) -> bool:
    """Whether the file is a robot scenario (it has a ``[robot]`` section).

    An unreadable file is not a robot scenario here (the tendril loader reports why).
    """
    try:
        return "robot" in read_toml(path)
    except InputError:
        return False


def load_robot_scenario(path: str | Path) -> RobotScenario:
    """Read and validate a robot scenario TOML file (all problems at once, :class:`InputError`).

    Dimensional fields require units (``"78 mm"``, ``"25 degC"``; a bare number is refused
    with the fix), as in a tendril scenario file.
    """
    data = read_toml(path)
    _only_kind(data, path, "robot")
    return robot_scenario_from_dict(data, str(path), units_required=True)
