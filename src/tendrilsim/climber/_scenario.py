"""Climber scenario files: the ``[climber]`` table, its checks and its SI model.

A climber scenario is a tendril scenario with a ``[climber]`` table: the stem that grows and
carries the tendrils (``docs/climbing.md``). ``[tendril]``, ``[free_coiling]``,
``[circumnutation]``, ``[coiling]`` and ``[output]`` describe every node's tendril (validated by
the tendril scenario's own models, :func:`tendrilsim.scenario.scenario_from_dict`); a
``[[climber.node]]`` table changes them for one node. ``[[support]]`` lists the supports in the
world frame (the stem's base is at ``climber.base``, its axis is ``+z``, up). An optional
``[world]`` gives gravity. Quantities go through :func:`tendrilsim.units.to_si` only.

Every problem is reported at once, each naming the field path, the value as written and what is
allowed in the user's units.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from tendrilsim.errors import InputError
from tendrilsim.scenario import (
    _STRICT,
    STANDARD_GRAVITY,
    Angle,
    Length,
    Point,
    Scenario,
    ShapeSpec,
    Time,
    World,
    _format_errors,
    _only_kind,
    _quantity,
    _refresh_support_kinds,
    read_toml,
    scenario_from_dict,
)

__all__ = [
    "ClimberScenario",
    "ClimberSpec",
    "NodeOverride",
    "StemSpec",
    "TrellisSpec",
    "climber_scenario_from_dict",
    "greenhill_length",
    "is_climber_scenario",
    "load_climber_scenario",
]

#: Greenhill's coefficient: a uniform vertical column clamped at its foot buckles under its own
#: weight beyond ``(GREENHILL * E I / q) ** (1 / 3)`` (Greenhill 1881; Timoshenko & Gere,
#: Theory of Elastic Stability, 2nd ed., sec. 2.10: ``(q l^3 / E I)_cr = 7.837``)
GREENHILL = 7.837

_TENDRIL_TABLES = ("tendril", "free_coiling", "circumnutation", "coiling", "output")

PositiveLength = Annotated[float, _quantity("length", 0.0, 1.0e4, low_open=True)]
StemRadius = Annotated[float, _quantity("length", 0.0, 1.0, low_open=True)]
Density = Annotated[float, _quantity("density", 0.0, 1.0e5)]
Modulus = Annotated[float, _quantity("pressure", 0.0, 1.0e13, low_open=True)]
GrowthRate = Annotated[float, _quantity("velocity", 0.0, 1.0, low_open=True)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class StemSpec(_Model):
    """``[climber.stem]``: the stem's section and material (SI). See ``docs/climbing.md``."""

    radius: StemRadius = Field(default=2.0e-3, description="stem radius r, m")
    density: Density = Field(default=1000.0, description="stem density rho, kg/m^3")
    young_modulus: Modulus = Field(default=1.0e9, description="Young's modulus E, Pa")
    max_free_length: PositiveLength | Literal["auto"] = Field(
        default="auto",
        description="longest stem above the last anchor that holds itself up, m; 'auto': "
        "Greenhill's self-buckling length from E, r, rho and gravity",
    )
    segments: int = Field(
        default=4, ge=1, le=64, description="rod segments per node spacing (the stem's body)"
    )

    @property
    def area(self) -> float:
        """Cross-section ``pi r^2``, m^2."""
        return math.pi * self.radius**2

    @property
    def bending_stiffness(self) -> float:
        """``E I = E pi r^4 / 4``, N m^2."""
        return self.young_modulus * math.pi * self.radius**4 / 4.0

    def weight_per_length(self, g: float) -> float:
        """``q = rho pi r^2 g``, N/m, for a gravity of magnitude ``g`` (m/s^2)."""
        return self.density * self.area * g


class NodeOverride(_Model):
    """``[[climber.node]]``: tables that change the tendril of one node (``index``, from 1)."""

    index: int = Field(ge=1, le=100_000)
    tendril: dict[str, Any] = Field(default_factory=dict)
    free_coiling: dict[str, Any] = Field(default_factory=dict)
    circumnutation: dict[str, Any] = Field(default_factory=dict)
    coiling: dict[str, Any] = Field(default_factory=dict)


class TrellisSpec(_Model):
    """``[[climber.trellis]]``: a trellis of horizontal bars beside the stem (SI).

    ``bars`` cylinders of ``radius`` and ``width``, their axes horizontal in a vertical plane at
    ``distance`` from the stem's axis (the base) toward ``azimuth`` (from +x toward +y); the
    first at height ``first_bar`` above the base, then every ``spacing``. They are added to the
    ``[[support]]`` list (after it), named ``"<name> <i>"``.
    """

    distance: PositiveLength = Field(description="from the stem's axis to the bars' axes, m")
    spacing: PositiveLength = Field(description="vertical distance between bars, m")
    bars: int | None = Field(default=None, ge=1, le=1000, description="number of bars")
    height: PositiveLength | None = Field(
        default=None, description="or: bars up to this height above the base, m"
    )
    first_bar: Length | None = Field(default=None, description="height of bar 1 (spacing)")
    radius: StemRadius = Field(default=1.5e-3, description="bar radius, m")
    width: PositiveLength = Field(default=0.3, description="bar length, m")
    azimuth: Angle = Field(default=0.0, description="direction of the trellis from the stem")
    name: str = "bar"

    @model_validator(mode="after")
    def _count(self) -> TrellisSpec:
        if (self.bars is None) == (self.height is None):
            raise ValueError("give bars (a number of bars) or height (bars up to it), not both")
        if self.count > 1000:
            raise ValueError(f"at most 1000 bars, got {self.count} (height / spacing)")
        return self

    @property
    def count(self) -> int:
        """The number of bars."""
        if self.bars is not None:
            return self.bars
        assert self.height is not None
        return max(1, math.floor((self.height - self.z0) / self.spacing * (1 + 1e-12)) + 1)

    @property
    def z0(self) -> float:
        """Height of bar 1 above the base, m."""
        return self.spacing if self.first_bar is None else self.first_bar

    def cylinders(self, base: list[float]) -> list[dict[str, Any]]:
        """The bars as ``[[support]]`` entries (SI)."""
        c, s = math.cos(self.azimuth), math.sin(self.azimuth)
        z0 = self.z0
        return [
            {
                "kind": "cylinder",
                "name": f"{self.name} {i + 1}",
                "center": [
                    base[0] + self.distance * c,
                    base[1] + self.distance * s,
                    base[2] + z0 + i * self.spacing,
                ],
                "axis": [-s, c, 0.0],
                "radius": self.radius,
                "length": self.width,
            }
            for i in range(self.count)
        ]


class ClimberSpec(_Model):
    """``[climber]``, SI units (every field in ``docs/climbing.md``)."""

    growth_rate: GrowthRate = Field(description="stem growth at its top, m/s")
    node_spacing: PositiveLength = Field(description="stem length between two nodes, m")
    first_node: PositiveLength | None = Field(
        default=None, description="stem length from the base to node 1 (default node_spacing)"
    )
    initial_length: Length = Field(default=0.0, description="stem length at t = 0, m")
    phyllotaxis: Angle = Field(
        default=math.pi, description="azimuth from one node's tendril to the next's, rad"
    )
    base: Point = Field(default_factory=lambda: [0.0, 0.0, 0.0], description="stem base, m")
    target_height: Length | None = Field(
        default=None, description="the climb ends 'reached' when an anchor is this high, m"
    )
    duration: Time = Field(default=3600.0, description="the climb ends 'unfinished' then, s")
    max_nodes: int = Field(default=200, ge=1, le=10_000)
    samples: int = Field(default=150, ge=2, le=5000, description="history samples (views)")
    stem: StemSpec = Field(default_factory=StemSpec)
    node: list[NodeOverride] = Field(default_factory=list)
    trellis: list[TrellisSpec] = Field(default_factory=list)

    @field_validator("node")
    @classmethod
    def _distinct(cls, v: list[NodeOverride]) -> list[NodeOverride]:
        seen = [n.index for n in v]
        dup = sorted({i for i in seen if seen.count(i) > 1})
        if dup:
            raise ValueError(f"node indices must be distinct; repeated: {dup}")
        return v

    @property
    def first(self) -> float:
        """Stem length from the base to node 1, m."""
        return self.node_spacing if self.first_node is None else self.first_node

    def node_arclength(self, k: int) -> float:
        """Stem length from the base to node ``k`` (from 1), m."""
        return self.first + (k - 1) * self.node_spacing


class ClimberScenario(BaseModel):
    """A validated climber scenario (SI).

    ``tendrils[k]`` is the tendril scenario of node ``k + 1`` for the nodes that have a
    ``[[climber.node]]`` table; every other node uses ``tendril`` (the shared tables). Their
    supports are empty: the climber places the world's ``support`` in each node's frame.
    """

    model_config = ConfigDict(frozen=True, arbitrary_types_allowed=True)

    name: str = "climber"
    climber: ClimberSpec
    gravity: tuple[float, float, float] = (0.0, 0.0, -STANDARD_GRAVITY)
    tendril: Scenario
    overrides: dict[int, Scenario] = Field(default_factory=dict)
    support: tuple[Any, ...] = ()
    raw: dict[str, Any] = Field(default_factory=dict, repr=False)

    def tendril_of(self, k: int) -> Scenario:
        """The tendril scenario of node ``k`` (from 1), without supports."""
        return self.overrides.get(k, self.tendril)

    @property
    def gravity_magnitude(self) -> float:
        """``|g|``, m/s^2."""
        return math.sqrt(sum(c * c for c in self.gravity))

    @property
    def free_length_limit(self) -> float:
        """The longest unanchored top that holds itself up, m (inf: no limit)."""
        st = self.climber.stem
        if st.max_free_length != "auto":
            return float(st.max_free_length)
        return greenhill_length(st.bending_stiffness, st.weight_per_length(self.gravity_magnitude))

    def sweep_dump(self) -> dict[str, Any]:
        """The scenario in SI with the file's own shape (``climber``, ``world``, the tendril's
        tables, ``support``): the fields a sweep's axes may set."""
        out = self.tendril.model_dump()
        out.pop("name", None)
        out["name"] = self.name
        out["climber"] = self.climber.model_dump()
        out["world"] = {"gravity": list(self.gravity)}
        written = len(self.raw.get("support", []))  # the trellises' bars come after them
        out["support"] = [s.model_dump() for s in self.support[:written]]
        return out

    def model_dump(self, **kw: Any) -> dict[str, Any]:
        """The scenario in SI (what ``tendrilsim validate --show`` prints)."""
        return {
            "name": self.name,
            "climber": self.climber.model_dump(),
            "world": {"gravity": list(self.gravity)},
            "free_length_limit": (
                self.free_length_limit if math.isfinite(self.free_length_limit) else None
            ),
            "tendril": self.tendril.model_dump(),
            "overrides": {str(k): v.model_dump() for k, v in self.overrides.items()},
            "support": [s.model_dump() for s in self.support],
        }


def greenhill_length(bending_stiffness: float, weight_per_length: float) -> float:
    """Self-buckling length of a vertical column clamped at its foot, m.

    ``l_c = (7.837 E I / q) ** (1 / 3)`` (:data:`GREENHILL`); inf without weight.

    Examples
    --------
    >>> round(greenhill_length(1 / 7.837, 1.0), 12)   # 7.837 E I / q = 1 m^3
    1.0
    >>> greenhill_length(1.0, 0.0)                     # no weight: no limit
    inf
    """
    if weight_per_length <= 0.0:
        return math.inf
    return float((GREENHILL * bending_stiffness / weight_per_length) ** (1.0 / 3.0))


class _Shared(BaseModel):
    model_config = ConfigDict(extra="ignore", frozen=True)
    support: list[ShapeSpec] = []


class _Top(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    name: str = "climber"
    climber: ClimberSpec
    world: dict[str, Any] | None = None
    tendril: Any = None
    free_coiling: Any = None
    circumnutation: Any = None
    coiling: Any = None
    output: Any = None
    support: Any = None


def _world(raw: Any, source: str, strict: bool) -> World:
    """``[world]`` through the shared :class:`tendrilsim.scenario.World` (gravity, table)."""
    try:
        return World.model_validate({} if raw is None else raw, context={_STRICT: strict})
    except ValidationError as err:
        raise InputError(
            [f"{source}: world.{p[len(source) + 2 :]}" for p in _format_errors(err, source)]
        ) from None


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = v
    return out


def climber_scenario_from_dict(
    data: dict[str, Any], source: str = "scenario", *, units_required: bool = False
) -> ClimberScenario:
    """Validate a climber scenario given as a dictionary (the parsed TOML).

    Parameters
    ----------
    data : dict
        The scenario's tables, quantities as strings with units or (unless ``units_required``)
        numbers taken as SI.
    source : str
        Name used in error messages (the file path).
    units_required : bool
        Refuse bare numbers for dimensional quantities, as :func:`load_climber_scenario` does.

    Returns
    -------
    ClimberScenario

    Raises
    ------
    InputError
        One message per problem, each naming the field, the value and what is allowed.
    """
    if not isinstance(data, dict):
        raise InputError(f"{source}: a scenario is a table of tables, got {data!r}")
    problems: list[str] = []
    top = None
    try:
        top = _Top.model_validate(data, context={_STRICT: units_required})
    except ValidationError as err:
        problems += _format_errors(err, source)
    gravity = (0.0, 0.0, -STANDARD_GRAVITY)
    try:
        world = _world(data.get("world"), source, units_required)
        gravity = world.gravity
        if world.table is not None:
            problems.append(
                f"{source}: world.table: a climber stands on its base, not on a table (the "
                "table is the robot's); remove it"
            )
    except InputError as exc:
        problems += exc.problems
    shared_raw = {k: data[k] for k in _TENDRIL_TABLES if k in data}
    shared_raw["name"] = str(data.get("name", "climber"))
    tendril = None
    try:
        tendril = scenario_from_dict(shared_raw, source, units_required=units_required)
    except InputError as exc:
        problems += exc.problems
    supports: list[Any] = []
    try:
        _refresh_support_kinds()
        supports = list(
            _Shared.model_validate(
                {"support": data.get("support", [])}, context={_STRICT: units_required}
            ).support
        )
    except ValidationError as err:
        problems += _format_errors(err, source)
    if top is not None:
        bars = [b for t in top.climber.trellis for b in t.cylinders(top.climber.base)]
        if bars:
            supports += list(_Shared.model_validate({"support": bars}).support)
    if top is not None:
        problems += _through_stem(top.climber, supports, data, source)
    if tendril is not None and supports:
        from tendrilsim.scenario import consistency_problems

        together = tendril.model_copy(update={"support": supports})
        problems += [f"{source}: {p}" for p in consistency_problems(together) if "overlap" in p]
    for i, spec in enumerate(supports):
        if spec.kind not in ("cylinder", "sphere", "plane"):
            problems.append(
                f"{source}: support[{i}].kind: a climber places cylinders, spheres and planes in "
                f"its nodes' frames, got {spec.kind!r}"
            )
    overrides: dict[int, Scenario] = {}
    if top is not None and tendril is not None:
        for i, node in enumerate(top.climber.node):
            raw = copy.deepcopy(shared_raw)
            for table in ("tendril", "free_coiling", "circumnutation", "coiling"):
                part = getattr(node, table)
                if part:
                    raw[table] = _merge(raw.get(table, {}), part)
            try:
                overrides[node.index] = scenario_from_dict(
                    raw, f"{source}: climber.node[{i}] (node {node.index})",
                    units_required=units_required,
                )  # fmt: skip
            except InputError as exc:
                problems += exc.problems
        c = top.climber
        problems += [f"{source}: {p}" for p in stem_problems(c, supports, data)]
        if c.target_height is not None and c.target_height <= c.base[2]:
            problems.append(
                f"{source}: climber.target_height: must be above the base "
                f"({c.base[2] * 1e3:.6g} mm), got {data['climber'].get('target_height')!r}"
            )
    if problems:
        raise InputError(problems)
    assert top is not None and tendril is not None
    out = ClimberScenario(
        name=top.name, climber=top.climber, gravity=gravity, tendril=tendril,
        overrides=overrides, support=tuple(supports), raw=copy.deepcopy(data),
    )  # fmt: skip
    c, lim = top.climber, out.free_length_limit
    if c.initial_length > lim:
        how = (
            "Greenhill's self-buckling length (7.837 E I / q)^(1/3) of this stem"
            if c.stem.max_free_length == "auto"
            else "climber.stem.max_free_length"
        )
        raise InputError(
            f"{source}: climber.initial_length: {data['climber'].get('initial_length')!r} "
            f"({c.initial_length * 1e3:.6g} mm) is longer than the stem can hold up unanchored: "
            f"at most {lim * 1e3:.6g} mm ({how}); a longer initial stem would have sagged"
        )
    return out


def stem_problems(c: ClimberSpec, supports: list[Any], data: dict[str, Any]) -> list[str]:
    """The stem against the scene: a support inside the stem (the straight, upright stem from
    one radius above its base to the longest it grows in ``duration``), and an initial stem
    longer than it can hold up."""
    from tendrilsim.shapes import SHAPES

    out: list[str] = []
    st = c.stem
    top = c.initial_length + c.growth_rate * c.duration
    a = [c.base[0], c.base[1], c.base[2] + min(st.radius, top)]
    b = [c.base[0], c.base[1], c.base[2] + top]
    for i, spec in enumerate(supports):
        if spec.kind not in SHAPES or top <= st.radius:
            continue
        clearance = float(SHAPES[spec.kind].from_spec(spec).clearance([a], [b])[0])
        if clearance < st.radius:
            name = f"support[{i}]" + (f" {spec.name!r}" if spec.name else "")
            out.append(
                f"{name} is inside the stem: it comes {clearance * 1e3:.4g} mm from the stem's "
                f"axis, {(st.radius - clearance) * 1e3:.4g} mm inside its radius "
                f"{st.radius * 1e3:.4g} mm (climber.stem.radius) on the way up from the base "
                f"to the stem's length at the end, {top * 1e3:.4g} mm; move it at least "
                f"{st.radius * 1e3:.4g} mm from the axis"
            )
    return out


def _through_stem(
    c: ClimberSpec, supports: list[Any], data: dict[str, Any], source: str
) -> list[str]:
    """Supports that the straight stem starts inside of: a bar of a trellis nearer the stem's axis
    than the two radii (the stem is thicker than the gap; every bar it grows to is inside it),
    or a ``[[support]]`` cylinder or sphere through the stem at its base (the stem from ``base``
    up ``initial_length``, as a column of the stem's radius)."""
    from tendrilsim.geometry import segment_segment_distance

    out = []
    r = c.stem.radius
    raw = data.get("climber", {})
    raw_trellis = raw.get("trellis", []) if isinstance(raw, dict) else []
    for i, t in enumerate(c.trellis):
        if t.distance <= r + t.radius:
            written = raw_trellis[i].get("distance") if i < len(raw_trellis) else None
            out.append(
                f"{source}: climber.trellis[{i}].distance: the bars (radius "
                f"{t.radius * 1e3:.6g} mm) at {written!r} from the stem's axis go through the stem "
                f"(radius {r * 1e3:.6g} mm): the stem is thicker than the gap; the distance must "
                f"be > {(r + t.radius) * 1e3:.6g} mm (the two radii)"
            )
    base = [float(x) for x in c.base]
    top = [base[0], base[1], base[2] + c.initial_length]
    n_user = len(supports) - sum(t.count for t in c.trellis)
    for i, spec in enumerate(supports[:n_user]):
        if spec.kind == "cylinder":
            n = math.sqrt(sum(x * x for x in spec.axis))
            half = 0.5 * spec.length if spec.length is not None else 1.0e4
            a = [spec.center[k] - half * spec.axis[k] / n for k in range(3)]
            b = [spec.center[k] + half * spec.axis[k] / n for k in range(3)]
        elif spec.kind == "sphere":
            a = b = [float(x) for x in spec.center]
        else:
            continue
        d = segment_segment_distance(base, top, a, b)
        if d < r + spec.radius:
            out.append(
                f"{source}: support[{i}]: the {spec.kind} goes through the stem's base (its "
                f"{'axis' if spec.kind == 'cylinder' else 'centre'} is {d * 1e3:.6g} mm from the "
                f"stem's, less than the stem's radius and its own, {(r + spec.radius) * 1e3:.6g} "
                "mm); move it or the stem (climber.base)"
            )
    return out


def is_climber_scenario(path: str | Path) -> bool:
    """Whether the file is a climber scenario (it has a ``[climber]`` table).

    An unreadable file is not a climber scenario here (the tendril loader reports why).
    """
    try:
        return "climber" in read_toml(path)
    except InputError:
        return False


def load_climber_scenario(path: str | Path) -> ClimberScenario:
    """Read and validate a climber scenario TOML file (all problems at once, :class:`InputError`).

    Dimensional fields require units (``"40 mm"``, ``"1 mm/s"``), as in a tendril scenario.
    """
    data = read_toml(path)
    _only_kind(data, path, "climber")
    return climber_scenario_from_dict(data, str(path), units_required=True)
