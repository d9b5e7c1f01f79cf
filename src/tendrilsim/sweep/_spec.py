"""Sweep files: a base scenario and axes that override its fields (see ``docs/sweeps.md``).

A sweep file is TOML::

    scenario = "paper_case1.toml"          # relative to the sweep file
    [[axis]]
    field = "support.0.radius"             # a scenario field by its dotted path (list items
                                           # by index)
    linspace = ["0.5 mm", "3 mm", 26]      # or values = [...], logspace = [start, stop, count]
    [[axis]]
    name = "tilt"                          # a named axis: a variable for [derived] expressions
    values = ["0 deg", "30 deg"]
    [derived]
    "support.0.axis.1" = "sin(tilt)"       # fields computed from the named axes (SI values)
    [design]
    method = "grid"                        # or "random" / "lhs" (count, seed; the axes then
                                           # give range = [low, high])

Overrides are applied to the scenario as written (the raw TOML, units as written) before it is
validated, so units work as in scenarios. The table stores each axis in SI (via
:mod:`tendrilsim.units`). Everything that can be checked before a run is checked here; a
scenario that is invalid only for its combination of values becomes a row with its error.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from tendrilsim import _toml
from tendrilsim.errors import InputError
from tendrilsim.limits import SWEEP_ROBOT_WORK_BUDGET
from tendrilsim.sweep._expr import Expression
from tendrilsim.units import DIMENSIONS, dimension_of, to_si

__all__ = [
    "MAX_SAMPLED",
    "MAX_SCENARIOS",
    "MAX_WITHOUT_YES",
    "Axis",
    "Derived",
    "FieldPath",
    "Sweep",
    "is_sweep_file",
    "load_sweep",
    "set_path",
]

#: more scenarios than this need ``yes=True`` (``--yes``)
MAX_WITHOUT_YES = 1_000_000
#: no sweep may have more (the chunk names hold 12 digits)
MAX_SCENARIOS = 10**12
#: the largest count of a random or Latin-hypercube design (the design is held in memory)
MAX_SAMPLED = 10_000_000
#: the largest number of values of one axis
MAX_AXIS_VALUES = 1_000_000

FieldPath = tuple[str | int, ...]
Kind = Literal["numeric", "integer", "categorical"]

_TOP = {"scenario", "name", "axis", "design", "derived"}
_AXIS = {"field", "name", "values", "linspace", "logspace", "range", "logrange"}
_DESIGN = {"method", "count", "seed", "zip"}


@dataclass(frozen=True)
class Axis:
    """One axis of a sweep.

    Attributes
    ----------
    column : str
        Its column in the table: ``name`` if given, else ``field``.
    field : tuple or None
        The scenario field it sets (dict keys and list indices), or None for a named variable.
    name : str or None
        The name by which ``[derived]`` expressions read it.
    kind : {"numeric", "integer", "categorical"}
        From the scenario field's validated value (float, int, or str/bool).
    dimension : str or None
        Its dimension (a key of :data:`tendrilsim.units.DIMENSIONS`), None for plain numbers.
    values : tuple
        Grid values as written (for ``linspace``/``logspace``: the SI value with its SI unit).
    si : tuple
        The same values in SI (floats; ints for integer fields; strings/bools for categorical).
    bounds : tuple of float or None
        ``(low, high)`` in SI for random and Latin-hypercube designs (``range``/``logrange``).
    log : bool
        Sample ``bounds`` log-uniformly (``logrange``).
    label : str
        How messages name it: ``axis 2 (support.0.radius)``.
    """

    column: str
    field: FieldPath | None
    name: str | None
    kind: Kind
    dimension: str | None
    values: tuple[Any, ...]
    si: tuple[Any, ...]
    bounds: tuple[float, float] | None
    log: bool
    label: str

    @property
    def unit(self) -> str:
        """The SI unit of the column ("" for plain numbers and categorical axes)."""
        return DIMENSIONS[self.dimension] if self.dimension else ""

    def written(self, si: float | int) -> Any:
        """An SI value as the scenario file would take it (with its SI unit)."""
        if self.kind == "integer":
            return int(si)
        return _written(float(si), self.dimension)


@dataclass(frozen=True)
class Derived:
    """A scenario field computed from the named axes."""

    field: FieldPath
    expression: Expression
    dimension: str | None
    label: str

    def written(self, si: float) -> Any:
        """The SI value as the scenario file would take it (with its SI unit)."""
        return _written(si, self.dimension)


def _first(axis: Axis) -> float:
    """An SI value of a named axis for the unit check of the expressions (its first value, or
    the low end of its range; 1 for a categorical axis)."""
    if axis.kind != "categorical" and axis.si:
        return float(axis.si[0])
    if axis.bounds is not None:
        return float(axis.bounds[0])
    return 1.0


def _written(si: float, dimension: str | None) -> Any:
    unit = DIMENSIONS[dimension] if dimension else ""
    return f"{si!r} {unit}" if unit else si


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: the base scenario, its axes and the design.

    Build it with :func:`load_sweep`. ``len(sweep)`` is the number of scenarios.
    """

    source: str
    text: str
    data: dict[str, Any]
    scenario_source: str
    scenario_text: str
    base: dict[str, Any]
    prepared: dict[str, Any]
    axes: tuple[Axis, ...]
    derived: tuple[Derived, ...]
    method: Literal["grid", "random", "lhs", "sobol"]
    zip: bool
    count: int
    seed: int | None
    name: str
    #: what the base scenario is: a tendril, a climber ([climber]) or a robot ([robot])
    kind: Literal["tendril", "climber", "robot"] = "tendril"

    def __len__(self) -> int:
        return self.count

    @property
    def shape(self) -> tuple[int, ...]:
        """Values per axis (grid and zip designs; for sampled designs, the count per axis)."""
        if self.method == "grid" and not self.zip:
            return tuple(len(a.values) for a in self.axes)
        return tuple(self.count for _ in self.axes)

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the parsed sweep and base scenario: same sweep, same fingerprint."""
        blob = json.dumps(
            {"sweep": self.data, "scenario": self.base}, sort_keys=True, default=str
        ).encode()
        return hashlib.sha256(blob).hexdigest()

    def describe(self) -> str:
        """One line: the count and the design."""
        n = f"{self.count:,}"
        if self.method == "grid":
            how = (
                "zipped axes"
                if self.zip
                else ("grid " + " x ".join(str(len(a.values)) for a in self.axes))
            )
        else:
            how = f"{self.method} design, seed {self.seed}"
        return f"{n} scenarios ({how}) of {self.scenario_source}"


def is_sweep_file(path: str | Path) -> bool:
    """True if ``path`` is a TOML file with ``[[axis]]`` tables (a sweep, not a scenario)."""
    try:
        data = _toml.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, _toml.TOMLDecodeError):
        return False
    return "axis" in data


def parse_path(text: Any, where: str) -> FieldPath:
    """``"support.0.center.0"`` -> ``("support", 0, "center", 0)``."""
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"{where}: field: expected a dotted path such as 'support.0.radius'")
    parts: list[str | int] = []
    for p in text.strip().split("."):
        if not p:
            raise InputError(f"{where}: field {text!r}: empty part in the dotted path")
        parts.append(int(p) if p.isdigit() else p)
    return tuple(parts)


def _lookup(obj: Any, parts: FieldPath) -> tuple[bool, Any]:
    for p in parts:
        if isinstance(obj, dict) and isinstance(p, str) and p in obj:
            obj = obj[p]
        elif isinstance(obj, list) and isinstance(p, int) and p < len(obj):
            obj = obj[p]
        else:
            return False, None
    return True, obj


def _known_here(dump: dict[str, Any], parts: FieldPath) -> str:
    """What the scenario has where ``parts`` stops resolving (for the error message)."""
    obj: Any = dump
    for i, p in enumerate(parts):
        if isinstance(obj, dict) and isinstance(p, str) and p in obj:
            obj = obj[p]
        elif isinstance(obj, list) and isinstance(p, int) and p < len(obj):
            obj = obj[p]
        else:
            at = ".".join(str(q) for q in parts[:i]) or "the top level"
            if isinstance(obj, dict):
                return f"{at} has: {', '.join(sorted(obj))}"
            if isinstance(obj, list):
                return f"{at} is a list of {len(obj)} item(s) (indices 0..{len(obj) - 1})"
            return f"{at} is a value, not a table or a list"
    return ""


def set_path(base: dict[str, Any], parts: FieldPath, value: Any) -> dict[str, Any]:
    """A copy of ``base`` with ``value`` at ``parts``; only the containers on the path are copied.

    Containers on the path must exist (:func:`load_sweep` prepares them).
    """
    root: Any = dict(base)
    obj = root
    for p in parts[:-1]:
        child = obj[p]
        child = dict(child) if isinstance(child, dict) else list(child)
        obj[p] = child
        obj = child
    obj[parts[-1]] = value
    return root


def _prepare(prepared: dict[str, Any], dump: dict[str, Any], parts: FieldPath) -> None:
    """Create the containers of ``parts`` missing from the raw scenario (tables empty, so their
    defaults apply; lists copied from the validated scenario, e.g. a default ``axis``)."""
    obj: Any = prepared
    dobj: Any = dump
    for p, nxt in itertools.pairwise(parts):
        found, dobj = _lookup(dobj, (p,)) if dobj is not None else (False, None)
        if not found and isinstance(nxt, int):
            return  # a robot field known to its validator only: set_path reports the list
        present = (isinstance(obj, dict) and p in obj) or (
            isinstance(obj, list) and isinstance(p, int) and p < len(obj)
        )
        if not present:
            obj[p] = {} if isinstance(nxt, str) else copy.deepcopy(dobj)
        obj = obj[p]


def _only(table: dict[str, Any], allowed: set[str], where: str) -> None:
    """Refuse keys of ``table`` not in ``allowed`` (typos must not pass silently)."""
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(
            f"{where}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}"
        )


def _leaf_kind(value: Any) -> Kind | None:
    if isinstance(value, bool) or isinstance(value, str):
        return "categorical"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float) or value is None:
        return "numeric"
    return None


def _value_kind(value: Any) -> Kind:
    """The kind of an axis from a value as written (a field only the robot validator knows)."""
    from tendrilsim.units import dimension_of

    if isinstance(value, bool) or isinstance(value, list):
        return "categorical"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, str):
        try:
            dimension_of(value)
        except InputError:
            return "categorical"
    return "numeric"


#: asks the robot validator about a field not in the tree: (path, a value) -> "" if it knows it
Probe = Any


def _field(
    dump: dict[str, Any], text: Any, where: str, probe: Probe = None, value: Any = None
) -> tuple[FieldPath, Kind]:
    parts = parse_path(text, where)
    found, leaf = _lookup(dump, parts)
    if probe is not None and (not found or isinstance(leaf, (list, tuple))):
        # a robot field the tree does not list, or a vector set as a whole (world.gravity =
        # "9.81 m/s^2" or [x, y, z]): the validator decides
        why = probe(parts, value)
        if not why:
            return parts, _value_kind(value)
        if not found:
            raise InputError(f"{where}: field {text!r}: unknown field path ({why})")
    if not found:
        raise InputError(
            f"{where}: field {text!r}: unknown field path ({_known_here(dump, parts)}; "
            "see docs/scenario.md)"
        )
    kind = _leaf_kind(leaf)
    if kind is None:
        hint = f"{text}.0" if isinstance(leaf, list) else f"{text}.<field>"
        raise InputError(
            f"{where}: field {text!r} is a {'list' if isinstance(leaf, list) else 'table'}; "
            f"sweep one value of it, e.g. {hint!r}"
        )
    return parts, kind


def _count(v: Any, where: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= MAX_AXIS_VALUES:
        raise InputError(
            f"{where}: the count must be a whole number in 1..{MAX_AXIS_VALUES:,}, got {v!r}"
        )
    return v


def _dims(values: list[Any], where: str) -> str | None:
    """The one dimension of ``values`` (None if they are plain numbers)."""
    dims = [dimension_of(v, where) for v in values]
    with_unit = {d for d in dims if d is not None}
    if len(with_unit) > 1:
        raise InputError(
            f"{where}: the values mix dimensions ({', '.join(sorted(with_unit))}): {values!r}"
        )
    if with_unit and None in dims:
        bare = values[dims.index(None)]
        raise InputError(
            f"{where}: {bare!r} has no unit while other values have one; write every value "
            f"with its unit (e.g. '{bare} {DIMENSIONS[with_unit.pop()] or '%'}')"
        )
    return with_unit.pop() if with_unit else None


def _check_alone(
    base: dict[str, Any], prepared: dict[str, Any], parts: FieldPath, raw: Any, where: str
) -> None:
    """The base scenario with only this value must accept the value's units."""
    from tendrilsim.sweep._robot import is_robot_data

    robot = is_robot_data(prepared)
    try:
        _validate(set_path(prepared, parts, raw), "scenario")
    except InputError as exc:
        problems = exc.problems
        if robot:
            # only what is said of this field: a value may need another field that the sweep
            # sets too (a wire diameter needs its outer diameter), which rows then check
            dotted = ".".join(str(p) for p in parts)
            bracket = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in parts)[1:]
            problems = [p for p in problems if f"{dotted}:" in p or f"{bracket}:" in p]
            if not problems:
                return
        msg = "; ".join(p.removeprefix("scenario: ") for p in problems)
        raise InputError(f"{where}: value {raw!r} is not accepted by the scenario: {msg}") from None


def _check_units(base: dict[str, Any], parts: FieldPath, raw: Any, where: str) -> None:
    """A bare number where the field takes a quantity is refused, as the scenario file refuses
    it: ``base`` (the file's tables as written) with only this value, validated as a file."""
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        return
    trial: Any = copy.deepcopy(base)
    node = trial
    for p in parts[:-1]:
        if isinstance(p, int):
            if not isinstance(node, list) or p >= len(node):
                return  # a list entry the base lacks: the rows say what is wrong
            node = node[p]
        else:
            if not isinstance(node, dict):
                return
            node = node.setdefault(p, {})
    last = parts[-1]
    if isinstance(last, int):
        if not isinstance(node, list) or last >= len(node):
            return
        node[last] = raw
    elif isinstance(node, dict):
        node[last] = raw
    else:
        return
    try:
        _validate(trial, "scenario", file=True)
    except InputError as exc:
        dotted = ".".join(str(p) for p in parts)
        bracket = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in parts)[1:]
        mine = [
            p.removeprefix("scenario: ")
            for p in exc.problems
            if "has no unit" in p and (f"{dotted}:" in p or f"{bracket}:" in p)
        ]
        if mine:
            raise InputError(
                f"{where}: value {raw!r}: {'; '.join(mine)} (sweep values are written as in "
                "the scenario file)"
            ) from None


def _axis(
    i: int,
    spec: Any,
    dump: dict[str, Any],
    base: dict[str, Any],
    prepared: dict[str, Any],
    sampled: bool,
    probe: Probe = None,
) -> Axis:
    where = f"axis {i + 1}"
    if not isinstance(spec, dict):
        raise InputError(f"{where}: expected a table ([[axis]]), got {spec!r}")
    _only(spec, _AXIS, where)
    field_text = spec.get("field")
    name = spec.get("name")
    if name is not None and (not isinstance(name, str) or not name.isidentifier()):
        raise InputError(f"{where}: name must be an identifier such as 'tilt', got {name!r}")
    if field_text is None and name is None:
        raise InputError(
            f"{where}: give the scenario field it sets (field = 'support.0.radius') "
            "or a name for a [derived] expression"
        )
    parts: FieldPath | None = None
    kind: Kind = "numeric"
    if field_text is not None:
        where = f"axis {i + 1} ({field_text})"
        first = None
        for form_ in ("values", "linspace", "logspace", "range", "logrange"):
            if isinstance(spec.get(form_), list) and spec[form_]:
                first = spec[form_][0]
                break
        parts, kind = _field(dump, field_text, where, probe, first)
        _prepare(prepared, dump, parts)
    elif name is not None:
        where = f"axis {i + 1} ({name})"
    forms = [k for k in ("values", "linspace", "logspace", "range", "logrange") if k in spec]
    if len(forms) != 1:
        raise InputError(
            f"{where}: give exactly one of values, linspace, logspace"
            + (", range, logrange" if sampled else "")
            + (f" (got {', '.join(forms)})" if forms else "")
        )
    form = forms[0]
    arg = spec[form]
    if sampled and form in ("linspace", "logspace"):
        raise InputError(
            f"{where}: a random or lhs design samples each axis: give range = [low, high], "
            f"logrange = [low, high] or values = [...], not {form}"
        )
    if not sampled and form in ("range", "logrange"):
        raise InputError(
            f"{where}: {form} is for random and lhs designs; a grid takes values = [...], "
            "linspace = [start, stop, count] or logspace = [start, stop, count]"
        )
    if not isinstance(arg, list):
        raise InputError(f"{where}: {form} must be a list, got {arg!r}")
    if form == "values":
        if not arg:
            raise InputError(f"{where}: values is empty; give at least one value")
        if len(arg) > MAX_AXIS_VALUES:
            raise InputError(f"{where}: more than {MAX_AXIS_VALUES:,} values")
    elif form in ("linspace", "logspace"):
        if len(arg) != 3:
            raise InputError(f"{where}: {form} = [start, stop, count], got {arg!r}")
        _count(arg[2], f"{where}: {form}")
    elif len(arg) != 2:
        raise InputError(f"{where}: {form} = [low, high], got {arg!r}")

    if kind == "categorical":
        if form != "values":
            raise InputError(f"{where}: the field takes a word or true/false; list them in values")
        found, current = _lookup(dump, parts or ())
        if arg and isinstance(arg[0], list):
            # a vector field set whole (robot world.gravity = ["0 m/s^2", ...]): the column
            # holds each vector as written
            for v in arg:
                if not isinstance(v, list):
                    raise InputError(f"{where}: value {v!r}: expected a list like the others")
                _check_alone(base, prepared, parts or (), v, where)
                _check_units(base, parts or (), v, where)
            labels = tuple("[" + ", ".join(str(x) for x in v) + "]" for v in arg)
            return Axis(
                column=name or str(field_text), field=parts, name=name, kind=kind,
                dimension=None, values=tuple(arg), si=labels, bounds=None, log=False,
                label=where,
            )  # fmt: skip
        want = bool if isinstance(current, bool) or isinstance(arg[0], bool) else str
        for v in arg:
            if not isinstance(v, want):
                raise InputError(f"{where}: value {v!r}: expected a {want.__name__}")
        for v in dict.fromkeys(arg):
            _check_alone(base, prepared, parts or (), v, where)
        return Axis(
            column=name or str(field_text), field=parts, name=name, kind=kind, dimension=None,
            values=tuple(arg), si=tuple(arg), bounds=None, log=False, label=where,
        )  # fmt: skip

    ends = arg if form == "values" else arg[:2]
    for v in ends:
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            raise InputError(
                f"{where}: value {v!r}: expected a number or a quantity such as '5 mm'"
            )
    dim = _dims(list(ends), where)
    if dim is None and parts is not None:
        for v in dict.fromkeys(ends):
            _check_units(base, parts, v, where)
    conv = dim or "dimensionless"
    si_ends = [to_si(v, conv, f"{where}: value") for v in ends]
    if probe is not None and parts is not None:
        _check_alone(base, prepared, parts, ends[0], where)  # a robot field: its units, now
    if parts is not None:
        # the units must be the field's: compare with the base scenario's value as written
        found, written = _lookup(base, parts)
        base_dim = dimension_of(written, where) if found and not isinstance(written, list) else None
        if found and isinstance(written, (int, float, str)) and dim != base_dim:
            _check_alone(base, prepared, parts, ends[0], where)
    log = form in ("logspace", "logrange")
    if log and min(si_ends) <= 0:
        raise InputError(f"{where}: {form} needs positive values, got {arg!r}")
    if kind == "integer":
        bad = [v for v, s in zip(ends, si_ends, strict=True) if s != round(s)]
        if bad or dim not in (None, "dimensionless"):
            raise InputError(f"{where}: the field takes whole numbers, got {bad or ends!r}")
    bounds: tuple[float, float] | None = None
    if form == "values":
        values: tuple[Any, ...] = tuple(arg)
        si: tuple[Any, ...] = tuple(si_ends)
    elif form in ("linspace", "logspace"):
        n = int(arg[2])
        grid = (
            np.linspace(si_ends[0], si_ends[1], n)
            if form == "linspace"
            else np.geomspace(si_ends[0], si_ends[1], n)
        )
        si = tuple(float(x) for x in grid)
        if kind == "integer":
            if any(abs(x - round(x)) > 1e-9 for x in si):
                raise InputError(f"{where}: {form} {arg!r} does not give whole numbers")
            si = tuple(round(x) for x in si)
        values = tuple(int(x) if kind == "integer" else _written(x, dim) for x in si)
    else:
        lo, hi = si_ends
        if not lo < hi:
            raise InputError(f"{where}: {form} = [low, high] needs low < high, got {arg!r}")
        bounds = (lo, hi)
        values, si = (), ()
    if kind == "integer" and form == "values":
        si = tuple(round(x) for x in si)
        values = tuple(round(x) for x in si)
    return Axis(
        column=name or str(field_text), field=parts, name=name, kind=kind, dimension=dim,
        values=values, si=si, bounds=bounds, log=log, label=where,
    )  # fmt: skip


def _validate(raw: dict[str, Any], source: str, *, file: bool = False) -> Any:
    """The scenario ``raw`` validated: a climber one if it has ``[climber]``, a robot one if it
    has ``[robot]`` (plain numbers SI, as every row; ``file``: units required, as a file), else
    a tendril's."""
    if "climber" in raw:
        from tendrilsim.climber import climber_scenario_from_dict

        return climber_scenario_from_dict(raw, source, units_required=file)
    if "robot" in raw:
        from tendrilsim.sweep._robot import robot_validate

        return robot_validate(raw, source, file=file)
    from tendrilsim.scenario import scenario_from_dict

    return scenario_from_dict(raw, source, units_required=file)


def _dump(raw: dict[str, Any], source: str) -> dict[str, Any]:
    """The validated scenario as a table of the file's own shape (its fields, SI): what an
    axis's field path is looked up in."""
    if "robot" in raw:
        from tendrilsim.sweep._robot import robot_field_tree

        return robot_field_tree(raw, source)
    sc = _validate(raw, source)
    if "climber" not in raw:
        out: dict[str, Any] = sc.model_dump()
        return out
    return dict(sc.sweep_dump())


def sweep_from_dict(data: dict[str, Any], source: str, base_dir: Path, text: str = "") -> Sweep:
    """Validate a parsed sweep file (see :func:`load_sweep`)."""
    if not isinstance(data, dict):
        raise InputError(f"{source}: expected a TOML table")
    _only(data, _TOP, source)
    sc = data.get("scenario")
    if not isinstance(sc, str) or not sc.strip():
        raise InputError(
            f"{source}: scenario: give the base scenario file, e.g. "
            "scenario = 'paper_case1.toml' (relative to the sweep file)"
        )
    sc_path = (base_dir / sc).resolve() if not Path(sc).is_absolute() else Path(sc)
    sc_text, base = _read_toml(sc_path, f"{source}: scenario {sc!r}", "the scenario file")
    from tendrilsim.sweep._robot import is_robot_data, robot_prepared, unknown_to_validator

    robot = is_robot_data(base)
    try:
        dump = _dump(base, sc)
    except InputError as exc:
        raise InputError(
            [f"{source}: the base scenario is invalid: {p}" for p in exc.problems]
        ) from None
    design = data.get("design", {})
    if not isinstance(design, dict):
        raise InputError(f"{source}: design: expected a table [design]")
    _only(design, _DESIGN, f"{source}: design")
    method = design.get("method", "grid")
    if method not in ("grid", "random", "lhs", "sobol"):
        raise InputError(
            f"{source}: design.method: expected 'grid', 'random', 'lhs' or 'sobol', got {method!r}"
        )
    zipped = design.get("zip", False)
    if not isinstance(zipped, bool):
        raise InputError(f"{source}: design.zip: expected true or false, got {zipped!r}")
    sampled = method != "grid"
    if sampled and zipped:
        raise InputError(f"{source}: design.zip pairs grid axes; a {method} design has no zip")
    seed = design.get("seed")
    count = design.get("count")
    if sampled:
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_SAMPLED:
            raise InputError(
                f"{source}: design.count: a {method} design needs a count in 1..{MAX_SAMPLED:,}, "
                f"got {count!r}"
            )
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise InputError(
                f"{source}: design.seed: a {method} design needs a seed (a whole number >= 0) so "
                f"that it can be repeated, got {seed!r}"
            )
    elif count is not None or seed is not None:
        raise InputError(f"{source}: design: count and seed are for random and lhs designs")
    axes_spec = data.get("axis")
    if not isinstance(axes_spec, list) or not axes_spec:
        raise InputError(f"{source}: give at least one [[axis]]")
    prepared = robot_prepared(base) if robot else copy.deepcopy(base)

    def probe(parts: FieldPath, value: Any) -> str:
        return unknown_to_validator(prepared, parts, value)

    axes: list[Axis] = []
    for i, spec in enumerate(axes_spec):
        try:
            axes.append(_axis(i, spec, dump, base, prepared, sampled, probe if robot else None))
        except InputError as exc:
            raise InputError([f"{source}: {p}" for p in exc.problems]) from None
    seen: dict[Any, str] = {}
    for a in axes:
        for key in {a.column, a.field} - {None}:
            if key in seen:
                raise InputError(f"{source}: {a.label} repeats {seen[key]}")
            seen[key] = a.label
    derived: list[Derived] = []
    dspec = data.get("derived", {})
    if not isinstance(dspec, dict):
        raise InputError(f"{source}: derived: expected a table of field = 'expression'")
    used: set[str] = set()
    for key, expr_text in dspec.items():
        where = f"{source}: derived {key!r}"
        parts, kind = _field(dump, key, where, probe if robot else None, 0.0)
        if kind != "numeric" and kind != "integer":
            raise InputError(f"{where}: an expression gives a number; this field takes a word")
        if parts in seen:
            raise InputError(f"{where}: the field is also set by {seen[parts]}")
        seen[parts] = f"derived {key!r}"
        _prepare(prepared, dump, parts)
        found, written = _lookup(base, parts)
        dim = dimension_of(written, where) if found and isinstance(written, str) else None
        if found and not isinstance(written, str) and dim is None:
            dim = "dimensionless" if isinstance(written, (int, float)) else None
        expr = Expression.parse(
            expr_text, {a.name: a.dimension for a in axes if a.name}, where,
            target=dim, sample={a.name: _first(a) for a in axes if a.name},
        )  # fmt: skip
        used.update(expr.names)
        derived.append(Derived(field=parts, expression=expr, dimension=dim, label=where))
    for a in axes:
        if a.field is None and a.name not in used:
            raise InputError(
                f"{source}: {a.label} sets no field and no [derived] expression uses it"
            )
    if sampled:
        total = int(count)  # type: ignore[arg-type]
    elif zipped:
        lengths = {len(a.values) for a in axes}
        if len(lengths) != 1:
            raise InputError(
                f"{source}: design.zip pairs the axes value by value, so they need the same "
                "number of values; they have "
                + ", ".join(f"{a.label}: {len(a.values)}" for a in axes)
            )
        total = lengths.pop()
    else:
        total = math.prod(len(a.values) for a in axes)
    if total > MAX_SCENARIOS:
        raise InputError(f"{source}: {total:,} scenarios; at most {MAX_SCENARIOS:,} are supported")
    if robot:
        _robot_sweep_work(source, prepared, total)
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise InputError(f"{source}: name: expected a string, got {name!r}")
    return Sweep(
        source=source, text=text, data=data, scenario_source=sc, scenario_text=sc_text,
        base=base, prepared=prepared, axes=tuple(axes), derived=tuple(derived),
        method=method, zip=zipped, count=total, seed=seed, name=name,
        kind="robot" if robot else ("climber" if "climber" in base else "tendril"),
    )  # fmt: skip


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file.

    Parameters
    ----------
    path : str or Path
        The sweep TOML file; its ``scenario`` is relative to it.

    Returns
    -------
    Sweep

    Raises
    ------
    InputError
        Naming the axis and the field, the value as written and what is allowed.
    """
    p = Path(path)
    text, data = _read_toml(p, str(p), "the sweep file")
    return sweep_from_dict(data, str(p), p.parent, text)


def _read_toml(path: Path, where: str, what: str) -> tuple[str, dict[str, Any]]:
    """(text, parsed table) of a TOML file, or InputError naming ``where``."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{where}: cannot read {what} ({exc.strerror})") from None
    try:
        return text, _toml.loads(text)
    except _toml.TOMLDecodeError as exc:
        raise InputError(f"{where}: not valid TOML: {exc}") from None


def check_size(sweep: Sweep, yes: bool) -> None:
    """Refuse more than :data:`MAX_WITHOUT_YES` scenarios unless ``yes``."""
    if sweep.count > MAX_WITHOUT_YES and not yes:
        raise InputError(
            f"{sweep.source}: {sweep.describe()}: more than {MAX_WITHOUT_YES:,}, each a full "
            "simulation; run a smaller design first to time one (the sweep prints its run "
            "time), then pass --yes (yes=True) to run it anyway"
        )


def _robot_sweep_work(sweep_source: str, prepared: dict[str, Any], count: int) -> None:
    """Refuse a robot sweep whose runs together exceed :data:`SWEEP_ROBOT_WORK_BUDGET` hinge
    updates (the base scenario's estimate,
    :func:`tendrilsim.robot._scenario.estimate_robot_work`, times the number of scenarios),
    before any work and whatever ``--yes`` says."""
    from tendrilsim.robot._scenario import estimate_robot_work

    try:
        sc = _validate(prepared, sweep_source)
    except InputError:
        return  # the rows report what is wrong with them
    rb = sc.robot
    per = estimate_robot_work(len(rb.modules), rb.modules[0].hinges, rb.control_period, rb.duration)
    total = per * count
    if total > SWEEP_ROBOT_WORK_BUDGET:
        raise InputError(
            f"{sweep_source}: {count:,} robot scenarios of about {per:.3g} hinge updates each "
            f"(the base scenario's: {len(rb.modules)} modules, "
            f"{rb.duration / rb.control_period:.3g} control steps) are about {total:.3g}, more "
            f"than the sweep budget of {SWEEP_ROBOT_WORK_BUDGET:.0e} (tendrilsim.limits); "
            "reduce design.count or the axes' values, or lengthen robot.control_period"
        )
