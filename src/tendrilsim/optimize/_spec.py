"""Optimisation files: a base scenario, design variables, constraints and objectives.

An optimisation file is TOML in the style of a sweep file (``docs/sweeps.md``); its variables
and derived fields are parsed by the sweep's own parser (a sampled sweep design), so dotted
paths, units, log scales, whole-number fields, choices and ``[derived]`` expressions mean
exactly what they mean in a sweep::

    scenario = "robot_pole.toml"
    [[variable]]
    field = "robot.module.lever_arm"
    range = ["4 mm", "30 mm"]              # continuous; logrange = [...] for a log scale;
                                           # values = [...] for a choice; whole-number fields
                                           # (robot.modules) take whole numbers
    [derived]
    "robot.module.actuator.outer_diameter" = "d + 5.25e-3"
    [[constraint]]
    column = "outcome"
    in = ["grasped"]
    [[constraint]]
    column = "peak_spring_stress"
    max = "material"                       # the alloy's rule (allowed_stress); or "172 MPa"
    [[objective]]
    minimize = "energy"
    [scenes]                               # optional: every design is judged in every scene
    [[scenes.axis]]
    field = "support.0.radius"
    values = ["1 mm", "2 mm"]
    [optimizer]
    algorithm = "tpe"                      # Optuna's TPE (default); pymoo's "nsga2", "nsga3"
    population = 16
    generations = 8
    seed = 1
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from tendrilsim.errors import InputError
from tendrilsim.sweep._run import result_columns, result_units
from tendrilsim.sweep._spec import Sweep, _only, _read_toml, sweep_from_dict
from tendrilsim.units import DIMENSIONS, to_si

__all__ = [
    "MAX_EVALUATIONS",
    "Constraint",
    "Objective",
    "OptimizeSpec",
    "is_optimize_file",
    "load_optimize",
]

#: the largest budget (designs x scenes) of one optimisation
MAX_EVALUATIONS = 1_000_000

_TOP = {"scenario", "name", "variable", "derived", "constraint", "objective", "scenes", "optimizer"}
_CONSTRAINT = {"column", "min", "max", "in"}
_OBJECTIVE = {"minimize", "maximize"}
_OPTIMIZER = {"algorithm", "population", "generations", "seed", "initial"}
_SCENES = {"axis", "derived"}
#: columns that are not a run's result (they cannot be constrained or optimised)
_NOT_RESULTS = {"error", "run_time"}
#: what ``max = "material"`` reads, per column: the alloy's own rule, a column of the run
MATERIAL_LIMITS = {"peak_spring_stress": "allowed_stress", "peak_temperature": "temperature_limit"}


@dataclass(frozen=True)
class Constraint:
    """One constraint on a result column.

    Attributes
    ----------
    column : str
        The result column (``outcome``, ``peak_spring_stress``, ...).
    kind : {"min", "max", "in"}
        The value must be at least ``limit``, at most ``limit``, or one of ``allowed``.
    limit : float or None
        The bound in SI (the column's unit), or None where it is read from ``limit_column``.
    limit_column : str or None
        A column holding the bound of each run (``allowed_stress``: the material's rule).
    allowed : tuple of str
        The allowed words (``kind == "in"``).
    unit : str
        The column's SI unit.
    label : str
        How reports name it: ``peak_spring_stress <= 1.72e+08 Pa``.
    """

    column: str
    kind: Literal["min", "max", "in"]
    limit: float | None
    limit_column: str | None
    allowed: tuple[str, ...]
    unit: str
    label: str

    @property
    def scale(self) -> float:
        """The scale of a margin: ``|limit|`` (1 without a fixed nonzero limit)."""
        return abs(self.limit) if self.limit else 1.0


@dataclass(frozen=True)
class Objective:
    """One objective: a result column to minimise or maximise (worst over the scenes)."""

    column: str
    sense: Literal["minimize", "maximize"]
    unit: str

    @property
    def label(self) -> str:
        """``minimize energy (J)``."""
        return f"{self.sense} {self.column}" + (f" ({self.unit})" if self.unit else "")


@dataclass(frozen=True)
class OptimizeSpec:
    """A validated optimisation: design variables (a sampled :class:`Sweep` of them), the scenes,
    constraints, objectives and the optimiser's settings. Build it with :func:`load_optimize`.
    """

    source: str
    text: str
    data: dict[str, Any]
    design: Sweep
    scenes: Sweep | None
    constraints: tuple[Constraint, ...]
    objectives: tuple[Objective, ...]
    algorithm: Literal["nsga2", "nsga3", "tpe"]
    population: int
    generations: int
    seed: int
    initial: Literal["lhs", "sobol", "random"]
    name: str

    @property
    def kind(self) -> str:
        """What the base scenario is: ``tendril``, ``robot`` or ``climber``."""
        return self.design.kind

    @property
    def n_scenes(self) -> int:
        """Scenes each design is evaluated in (1 without ``[scenes]``)."""
        return 1 if self.scenes is None else self.scenes.count

    @property
    def budget(self) -> int:
        """Runs at most: population x generations x scenes."""
        return self.population * self.generations * self.n_scenes

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the parsed file and its base scenario."""
        blob = json.dumps(
            {"optimize": self.data, "scenario": self.design.base}, sort_keys=True, default=str
        ).encode()
        return hashlib.sha256(blob).hexdigest()

    def store_sweep(self) -> Sweep:
        """The sweep whose folder holds the evaluations (its fingerprint is this file's)."""
        return replace(
            self.design, source=self.source, text=self.text, count=self.budget,
            data={"optimize": self.data}, name=self.name,
        )  # fmt: skip

    def describe(self) -> str:
        """One line: the budget and the algorithm."""
        scenes = f" x {self.n_scenes} scenes" if self.scenes is not None else ""
        lib = "Optuna" if self.algorithm == "tpe" else "pymoo"
        return (
            f"{self.algorithm.upper()} ({lib}), population {self.population} x "
            f"{self.generations} generations{scenes} = at most {self.budget:,} runs, seed "
            f"{self.seed}, of {self.design.scenario_source}"
        )


def is_optimize_file(path: str | Path) -> bool:
    """True if ``path`` is a TOML file with ``[[variable]]`` and ``[[objective]]`` tables."""
    from tendrilsim import _toml

    try:
        data = _toml.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, _toml.TOMLDecodeError):
        return False
    return "variable" in data and "objective" in data


def _whole(v: Any, where: str, low: int, high: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high:
        raise InputError(f"{where}: expected a whole number in {low}..{high:,}, got {v!r}")
    return v


def _column_dimension(unit: str) -> str | None:
    for dim, u in DIMENSIONS.items():
        if u == unit and dim != "dimensionless":
            return dim
    return None


def _limit(value: Any, column: str, unit: str, where: str) -> float:
    """A bound as written (``"172 MPa"``, ``"60 degC"``, a plain number) in the column's SI."""
    dim = _column_dimension(unit)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(f"{where}: expected a quantity such as '5 N' or a number, got {value!r}")
    if dim is None:
        if isinstance(value, str):
            raise InputError(
                f"{where}: {column} is a plain number ({unit or 'no unit'}); write a number, "
                f"got {value!r}"
            )
        return float(value)
    example = f"'{value} {unit}'" if not isinstance(value, str) else f"'5 {unit}'"
    if not isinstance(value, str):
        raise InputError(
            f"{where}: {column} is a {dim} ({unit}); write the bound with its unit, e.g. "
            f"{example}, got {value!r}"
        )
    try:
        return to_si(value, dim, where)
    except InputError:
        raise InputError(
            f"{where}: {column} is a {dim} ({unit}); write the bound in a unit of it, e.g. "
            f"{example}, got {value!r}"
        ) from None


def _constraint(i: int, spec: Any, units: dict[str, str], robot: bool, source: str) -> Constraint:
    where = f"{source}: constraint {i + 1}"
    if not isinstance(spec, dict):
        raise InputError(f"{where}: expected a table ([[constraint]]), got {spec!r}")
    _only(spec, _CONSTRAINT, where)
    col = spec.get("column")
    if col not in units:
        raise InputError(
            f"{where}: column {col!r} is not a result of this scenario; one of: "
            f"{', '.join(sorted(units))}"
        )
    where = f"{where} ({col})"
    forms = [k for k in ("min", "max", "in") if k in spec]
    if len(forms) != 1:
        raise InputError(f"{where}: give exactly one of min, max, in (got {forms or 'none'})")
    kind = forms[0]
    unit = units[col]
    if col == "outcome" or kind == "in":
        words = spec[kind]
        if col != "outcome":
            raise InputError(f"{where}: a set of words (in = [...]) is for outcome only")
        if kind != "in":
            raise InputError(
                f"{where}: outcome is a word; give the outcomes allowed, in = ['grasped'], "
                f"not {kind} = {words!r}"
            )
        if not isinstance(words, list) or not words or not all(isinstance(w, str) for w in words):
            raise InputError(f"{where}: in: expected a list of outcomes, got {words!r}")
        from tendrilsim.robot import OUTCOMES as ROBOT_OUTCOMES

        known = _outcomes(robot, ROBOT_OUTCOMES)
        bad = [w for w in words if known and w not in known]
        if bad:
            raise InputError(
                f"{where}: unknown outcome(s) {', '.join(map(repr, bad))}; one of: "
                f"{', '.join(sorted(known))}"
            )
        return Constraint(col, "in", None, None, tuple(words), "", f"outcome in {set(words)}")
    value = spec[kind]
    if value == "material":
        lc = MATERIAL_LIMITS.get(col)
        if kind != "max" or lc is None or lc not in units:
            raise InputError(
                f"{where}: {kind} = 'material' is the alloy's own rule, for a robot's "
                f"{' and '.join(MATERIAL_LIMITS)} (max); give a value with its unit instead"
            )
        return Constraint(col, "max", None, lc, (), unit, f"{col} <= the material's {lc}")
    lim = _limit(value, col, unit, f"{where}: {kind}")
    op = "<=" if kind == "max" else ">="
    bound: Literal["min", "max"] = "max" if kind == "max" else "min"
    return Constraint(col, bound, lim, None, (), unit, f"{col} {op} {lim:.4g} {unit}".rstrip())


def _containers(dst: Any, src: Any, parts: tuple[Any, ...]) -> None:
    """Copy into ``dst`` the containers on ``parts`` that ``src`` has and ``dst`` lacks (a
    field the base leaves at its default, prepared by the scenes' parser)."""
    for p in parts[:-1]:
        if isinstance(dst, dict) and isinstance(src, dict):
            if p not in dst and p in src:
                dst[p] = copy.deepcopy(src[p])
                return
            if p not in dst or p not in src:
                return
        elif not (
            isinstance(dst, list) and isinstance(src, list) and isinstance(p, int)
            and p < len(dst) and p < len(src)
        ):  # fmt: skip
            return
        dst, src = dst[p], src[p]


def _outcomes(robot: bool, robot_outcomes: Any) -> set[str]:
    if robot:
        return set(robot_outcomes)
    return set()  # tendril and climber outcomes are checked by the runs themselves


def optimize_from_dict(
    data: dict[str, Any], source: str, base_dir: Path, text: str = ""
) -> OptimizeSpec:
    """Validate a parsed optimisation file (see :func:`load_optimize`)."""
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a TOML table")
    _only(data, _TOP, source)
    variables = data.get("variable")
    if not isinstance(variables, list) or not variables:
        raise InputError(
            f"{source}: give at least one [[variable]] (field = 'robot.module.lever_arm', "
            "range = ['4 mm', '30 mm'])"
        )
    opt = data.get("optimizer", {})
    if not isinstance(opt, dict):
        raise InputError(f"{source}: optimizer: expected a table [optimizer]")
    _only(opt, _OPTIMIZER, f"{source}: optimizer")
    algorithm = opt.get("algorithm", "tpe")
    if algorithm not in ("nsga2", "nsga3", "tpe"):
        raise InputError(
            f"{source}: optimizer.algorithm: expected 'nsga2', 'nsga3' or 'tpe', got {algorithm!r}"
        )
    population = _whole(opt.get("population", 16), f"{source}: optimizer.population", 2, 100_000)
    generations = _whole(opt.get("generations", 10), f"{source}: optimizer.generations", 1, 100_000)
    seed = _whole(opt.get("seed", 0), f"{source}: optimizer.seed", 0, 2**32 - 1)
    initial = opt.get("initial", "lhs")
    if initial not in ("lhs", "sobol", "random"):
        raise InputError(
            f"{source}: optimizer.initial: the first population's sampling, 'lhs', 'sobol' or "
            f"'random', got {initial!r}"
        )
    # the variables are the axes of a sampled sweep: the sweep's parser checks every field,
    # unit, bound and derived expression (a sampled design takes range/logrange/values)
    design_data = {
        "scenario": data.get("scenario"),
        "axis": variables,
        "design": {"method": "random", "count": 1, "seed": seed},
    }
    if "derived" in data:
        design_data["derived"] = data["derived"]
    try:
        design = sweep_from_dict(design_data, source, base_dir)
    except InputError as exc:
        raise InputError([p.replace(": axis ", ": variable ") for p in exc.problems]) from None
    scenes: Sweep | None = None
    sspec = data.get("scenes")
    if sspec is not None:
        if not isinstance(sspec, dict):
            raise InputError(f"{source}: scenes: expected a table [scenes] with [[scenes.axis]]")
        _only(sspec, _SCENES, f"{source}: scenes")
        scene_data = {"scenario": data.get("scenario"), "axis": sspec.get("axis")}
        if "derived" in sspec:
            scene_data["derived"] = sspec["derived"]
        try:
            scenes = sweep_from_dict(scene_data, f"{source}: scenes", base_dir)
        except InputError as exc:
            raise InputError(exc.problems) from None
        if scenes.count > 10_000:
            raise InputError(f"{source}: scenes: {scenes.count:,} scenes; at most 10,000")
        mine = {a.field for a in design.axes if a.field} | {d.field for d in design.derived}
        theirs = {a.field for a in scenes.axes if a.field} | {d.field for d in scenes.derived}
        both = sorted(".".join(str(p) for p in f) for f in mine & theirs)
        if both:
            raise InputError(f"{source}: scenes set {', '.join(both)}, which the variables set too")
        for parts in theirs:  # the scenes' fields are set on the design's scenario
            _containers(design.prepared, scenes.prepared, parts)
        clash = {a.column for a in design.axes} & {a.column for a in scenes.axes}
        if clash:
            raise InputError(
                f"{source}: scenes: column(s) {', '.join(sorted(clash))} are variables' names too"
            )
    units = {c: u for c, u in result_units(design.prepared).items() if c not in _NOT_RESULTS}
    robot = design.kind == "robot"
    cspec = data.get("constraint", [])
    if not isinstance(cspec, list):
        raise InputError(f"{source}: constraint: expected [[constraint]] tables")
    constraints = tuple(_constraint(i, c, units, robot, source) for i, c in enumerate(cspec))
    ospec = data.get("objective")
    if not isinstance(ospec, list) or not ospec:
        raise InputError(f"{source}: give at least one [[objective]] (minimize = 'energy')")
    objectives = []
    for i, o in enumerate(ospec):
        where = f"{source}: objective {i + 1}"
        if not isinstance(o, dict):
            raise InputError(f"{where}: expected a table ([[objective]]), got {o!r}")
        _only(o, _OBJECTIVE, where)
        if len(o) != 1:
            raise InputError(f"{where}: give one of minimize = 'COLUMN' or maximize = 'COLUMN'")
        sense, col = next(iter(o.items()))
        variables = {a.column: a.unit for a in design.axes if a.kind != "categorical"}
        if col in variables:  # a design variable itself (a length, a count): its own unit
            objectives.append(Objective(col, sense, variables[col]))
            continue
        if col not in units or col == "outcome":
            raise InputError(
                f"{where}: {sense} {col!r}: not a numeric result of this scenario nor a numeric "
                "variable; one of: "
                f"{', '.join([*sorted(c for c in units if c != 'outcome'), *variables])}"
            )
        objectives.append(Objective(col, sense, units[col]))
    if len({o.column for o in objectives}) != len(objectives):
        raise InputError(f"{source}: an objective is listed twice")
    if algorithm == "nsga2" and len(objectives) > 3:
        raise InputError(
            f"{source}: optimizer.algorithm: NSGA-II sorts poorly beyond 3 objectives; use "
            f"'nsga3' for {len(objectives)}"
        )
    budget = population * generations * (1 if scenes is None else scenes.count)
    if budget > MAX_EVALUATIONS:
        raise InputError(
            f"{source}: optimizer: population x generations x scenes = {budget:,} runs; at most "
            f"{MAX_EVALUATIONS:,}"
        )
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise InputError(f"{source}: name: expected a string, got {name!r}")
    return OptimizeSpec(
        source=source, text=text, data=copy.deepcopy(data), design=design, scenes=scenes,
        constraints=constraints, objectives=tuple(objectives), algorithm=algorithm,
        population=population, generations=generations, seed=seed, initial=initial, name=name,
    )  # fmt: skip


def load_optimize(path: str | Path) -> OptimizeSpec:
    """Read and validate an optimisation file.

    Parameters
    ----------
    path : str or Path
        The TOML file; its ``scenario`` is relative to it.

    Returns
    -------
    OptimizeSpec

    Raises
    ------
    InputError
        Naming the table, the field, the value as written and what is allowed.
    """
    p = Path(path)
    text, data = _read_toml(p, str(p), "the optimisation file")
    return optimize_from_dict(data, str(p), p.parent, text)


def result_names(spec: OptimizeSpec) -> tuple[str, ...]:
    """The result columns of its runs."""
    return result_columns(spec.design.prepared)


def finite(v: Any) -> bool:
    """Whether ``v`` is a finite number."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
