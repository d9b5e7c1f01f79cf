"""Derived fields: small arithmetic expressions of the named axes, checked before they run.

An expression such as ``"cos(tilt)"``, ``"radius + 70 mm"`` or ``"distance * sin(45 deg)"`` may use
numbers, quantities (a number and its unit: ``70 mm``, ``45 deg``, ``9.81 m/s^2``), the names of
the sweep's named axes (quantities of their axis's dimension), ``pi`` and ``e``, the operators
``+ - * / ** %`` and the functions of :data:`FUNCTIONS`. Anything else (attributes, subscripts,
other names) is refused when the sweep file is read, so an expression can never run arbitrary
code.

Units are checked when the file is read, as in every other file: the expression is evaluated
once with pint quantities (the named axes at their first value), so adding a length and a plain
number (``radius + 0.07``) or giving a field a value of another dimension is refused there, with
the expression rewritten as it should be. The rows then evaluate it on SI floats (every quantity
in its SI unit), which gives the same numbers.
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import CodeType
from typing import Any

from tendrilsim.errors import InputError
from tendrilsim.units import DIMENSIONS, dimension_of, to_si

__all__ = ["FUNCTIONS", "Expression"]

#: functions an expression may call
FUNCTIONS: dict[str, Callable[..., float]] = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "asin": math.asin,
    "acos": math.acos,
    "atan": math.atan,
    "atan2": math.atan2,
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "log10": math.log10,
    "hypot": math.hypot,
    "radians": math.radians,
    "degrees": math.degrees,
    "abs": abs,
    "min": min,
    "max": max,
}
_CONSTANTS = {"pi": math.pi, "e": math.e}
_NODES = (
    ast.Expression,
    ast.BinOp,
    ast.UnaryOp,
    ast.Constant,
    ast.Name,
    ast.Load,
    ast.Call,
    ast.Add,
    ast.Sub,
    ast.Mult,
    ast.Div,
    ast.Pow,
    ast.Mod,
    ast.UAdd,
    ast.USub,
)


#: a number that is not part of a name, and a unit's word (with an exponent: ``m^2``, ``s**-1``)
_NUMBER = re.compile(r"(?<![\w.])(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_WORD = re.compile(r"\s*([A-Za-z_\u00b0\u00b5%][\w\u00b0\u00b5]*)(\s*(?:\^|\*\*)\s*-?\d+)?")
_SLASH = re.compile(r"\s*/")


def _quantities(
    text: str, reserved: set[str], where: str
) -> tuple[str, dict[str, tuple[float, str, str]]]:
    """``text`` with each quantity literal (a number followed by unit words: ``70 mm``,
    ``9.81 m/s^2``, ``5 N m``) replaced by a name ``_q0, _q1 ...``; each name's SI value and
    dimension and how it is written. A word that is an axis's, a function's or a constant's
    name is not a unit."""
    out: list[str] = []
    found: dict[str, tuple[float, str, str]] = {}
    i = 0
    while True:
        m = _NUMBER.search(text, i)
        if m is None:
            out.append(text[i:])
            break
        out.append(text[i : m.start()])
        j, unit = m.end(), ""
        while True:
            sep = ""
            k = j
            if unit:
                sl = _SLASH.match(text, j)
                if sl:
                    sep, k = " / ", sl.end()
            w = _WORD.match(text, k)
            if w is None or w.group(1) in reserved:
                break
            if unit and not sep and not w.group(0)[:1].isspace():
                break  # a second word needs a space or a slash before it
            power = (w.group(2) or "").replace(" ", "")
            unit += (sep or (" " if unit else "")) + w.group(1) + power
            j = w.end()
        if not unit:
            out.append(m.group(0))
            i = m.end()
            continue
        quantity = f"{m.group(0)} {unit.replace('^', '**')}"
        dim = dimension_of(quantity, where)
        name = f"_q{len(found)}"
        dim = dim or "dimensionless"
        found[name] = (to_si(quantity, dim, where), dim, f"{m.group(0)} {unit}")
        out.append(f" {name} ")
        i = j
    return "".join(out), found


@dataclass(frozen=True)
class Expression:
    """A checked expression and the axis names it reads.

    Parameters
    ----------
    text : str
        The expression as written.
    names : tuple of str
        The axis names it uses.
    """

    text: str
    names: tuple[str, ...]
    code: CodeType
    literals: Mapping[str, float] = field(default_factory=dict)  #: the quantities' SI values

    @classmethod
    def parse(
        cls,
        text: Any,
        variables: set[str] | Mapping[str, str | None],
        where: str,
        *,
        target: str | None = None,
        sample: Mapping[str, float] | None = None,
    ) -> Expression:
        """Check ``text`` (a string) against the allowed syntax, ``variables`` and units.

        Parameters
        ----------
        text : str
            The expression as written.
        variables : mapping of str to str or None, or set of str
            The named axes and their dimensions (keys of :data:`tendrilsim.units.DIMENSIONS`;
            None: a plain number). A set: names whose dimensions are unknown (no unit check).
        where : str
            How messages name the expression.
        target : str, optional
            The dimension the field takes (as the base scenario writes it); None: any.
        sample : mapping of str to float, optional
            SI values of the named axes for the unit check (default 1 of each SI unit).

        Raises
        ------
        InputError
            Naming ``where``, the expression and what is wrong (for units, the expression as it
            should be written).
        """
        if not isinstance(text, str) or not text.strip():
            raise InputError(f"{where}: expected an expression as a string, got {text!r}")
        reserved = set(variables) | set(FUNCTIONS) | set(_CONSTANTS)
        source, literals = _quantities(text.strip(), reserved, where)
        try:
            tree = ast.parse(source.strip(), mode="eval")
        except SyntaxError:
            raise InputError(f"{where}: {text!r} is not a valid expression") from None
        names: list[str] = []
        for node in ast.walk(tree):
            if not isinstance(node, _NODES):
                raise InputError(
                    f"{where}: {text!r}: only numbers, axis names, + - * / ** % and the "
                    f"functions {', '.join(sorted(FUNCTIONS))} are allowed"
                )
            if isinstance(node, ast.Constant) and (
                isinstance(node.value, bool) or not isinstance(node.value, (int, float))
            ):
                raise InputError(f"{where}: {text!r}: only numbers are allowed as constants")
            if isinstance(node, ast.Call):
                if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                    raise InputError(
                        f"{where}: {text!r}: unknown function; allowed: "
                        f"{', '.join(sorted(FUNCTIONS))}"
                    )
                if node.keywords:
                    raise InputError(f"{where}: {text!r}: keyword arguments are not allowed")
        called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call)}  # type: ignore[attr-defined]
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and node.id not in called:
                if node.id in _CONSTANTS or node.id in literals:
                    continue
                if node.id not in variables:
                    known = ", ".join(sorted(variables)) or "none (give an axis a name)"
                    raise InputError(
                        f"{where}: {text!r}: unknown name {node.id!r}; the named axes are: {known}"
                    )
                if node.id not in names:
                    names.append(node.id)
        code = compile(tree, "<sweep expression>", "eval")
        if isinstance(variables, Mapping):
            _check_units(text, tree, code, dict(variables), literals, target, sample or {}, where)
        si = {k: v for k, (v, _, _) in literals.items()}
        return cls(text=text, names=tuple(names), code=code, literals=si)

    def __call__(self, values: Mapping[str, float]) -> float:
        """Evaluate with the axes' SI ``values``; raise ValueError if the result is not finite."""
        env: dict[str, Any] = {**FUNCTIONS, **_CONSTANTS, **self.literals, **values}
        try:
            out = float(eval(self.code, {"__builtins__": {}}, env))
        except (ArithmeticError, ValueError, TypeError) as exc:
            raise ValueError(f"{self.text!r}: {exc}") from None
        if not math.isfinite(out):
            raise ValueError(f"{self.text!r} is not finite ({out})")
        return out


# -------------------------------------------------------------------------------------------------
# the unit check: one evaluation on pint quantities


def _pint_functions(ureg: Any) -> dict[str, Callable[..., Any]]:
    def plain(f: Callable[..., float]) -> Callable[..., Any]:
        def g(*args: Any) -> Any:
            return f(*(float(_to_number(a, f.__name__)) for a in args))

        return g

    def sqrt(x: Any) -> Any:
        return x**0.5

    def hypot(*xs: Any) -> Any:
        return sum(x * x for x in xs) ** 0.5

    def atan2(y: Any, x: Any) -> Any:
        r = y / x  # the same dimension, or pint says which
        return math.atan2(float(_magnitude(y)), float(_magnitude(x))) if _is_plain(r) else r

    out: dict[str, Callable[..., Any]] = {
        name: plain(f) for name, f in FUNCTIONS.items() if name not in ("abs", "min", "max")
    }

    def compare(f: Callable[..., Any]) -> Callable[..., Any]:
        def g(*xs: Any) -> Any:
            try:
                return f(*xs)
            except ValueError:  # pint: a quantity compared with a plain number
                kinds = sorted({_dimension_name(x) if hasattr(x, "dimensionality")
                                else "a plain number" for x in xs})  # fmt: skip
                raise _UnitError(f"{f.__name__}() compares {' and '.join(kinds)}") from None

        return g

    out.update(sqrt=sqrt, hypot=hypot, atan2=atan2, abs=abs, min=compare(min), max=compare(max))
    return out


def _magnitude(x: Any) -> Any:
    return getattr(x, "magnitude", x)


def _is_plain(x: Any) -> bool:
    return not hasattr(x, "dimensionality") or bool(x.dimensionless)


class _UnitError(Exception):
    pass


def _to_number(x: Any, fn: str) -> float:
    if _is_plain(x):
        return float(x.to("dimensionless").magnitude) if hasattr(x, "to") else float(x)
    raise _UnitError(f"{fn}() takes a plain number or an angle, got a quantity in '{x.units:~}'")


def _dimension_name(q: Any) -> str:
    """``"a length"``, ``"a plain number"``, ``"a quantity in 'm ** 2'"``."""
    if _is_plain(q):
        return "a plain number"
    ureg = q._REGISTRY
    for dim, unit in DIMENSIONS.items():
        if unit and q.dimensionality == ureg.Quantity(1.0, unit).dimensionality:
            return f"a {dim.replace('_', ' ')}"
    return f"a quantity in '{ureg.Quantity(1.0, q.units).to_base_units().units:~}'"


def _check_units(
    text: str, tree: ast.Expression, code: CodeType, variables: dict[str, str | None],
    literals: dict[str, tuple[float, str, str]], target: str | None, sample: Mapping[str, float],
    where: str,
) -> None:  # fmt: skip
    """Evaluate once on pint quantities: a sum of different dimensions, a function of a
    dimensional argument or a result of another dimension than ``target`` is an InputError
    showing the expression as it should be written (a bare number given the SI unit it needs)."""
    from pint.errors import DimensionalityError

    from tendrilsim.units import _registry

    ureg = _registry()

    def q(si: float, dim: str | None) -> Any:
        unit = DIMENSIONS.get(dim or "", "")
        return ureg.Quantity(si, unit) if unit else si

    env: dict[str, Any] = {**_pint_functions(ureg), **_CONSTANTS}
    env.update({k: q(v, d) for k, (v, d, _) in literals.items()})
    env.update({k: q(float(sample.get(k, 1.0)), d) for k, d in variables.items()})
    try:
        out = eval(code, {"__builtins__": {}}, env)
    except (DimensionalityError, _UnitError) as exc:
        fix = _fixed(text, env, set(variables) | set(FUNCTIONS) | set(_CONSTANTS), where)
        hint = f"; write it as {fix!r}" if fix and fix != text else ""
        raise InputError(
            f"{where}: {text!r}: the units do not add up ({_pint_message(exc)}); a number with "
            f"a dimension needs its unit, as everywhere in a scenario file{hint}"
        ) from None
    except (ArithmeticError, ValueError, TypeError, OverflowError):
        return  # the sample row is outside the expression's domain: the rows report it
    if target is None:
        return
    unit = DIMENSIONS.get(target, "")
    ok = _is_plain(out) if not unit else (
        not _is_plain(out) and out.dimensionality == ureg.Quantity(1.0, unit).dimensionality
    )  # fmt: skip
    if target == "angle" and _is_plain(out):
        ok = True  # radians are plain numbers
    if not ok:
        got = _dimension_name(out) if hasattr(out, "dimensionality") else "a plain number"
        need = f"a {target.replace('_', ' ')} (in {unit or 'plain numbers'})"
        fix = f"{text} {unit}" if _is_plain(out) and unit else None
        hint = f"; if {text!r} is in {unit}, write {fix!r}" if fix else ""
        raise InputError(f"{where}: {text!r} gives {got}, the field takes {need}{hint}")


def _pint_message(exc: Exception) -> str:
    """What does not add up, in words: ``it mixes a length and a plain number``."""
    if isinstance(exc, _UnitError):
        return str(exc)
    from tendrilsim.units import _registry

    ureg = _registry()
    try:
        a, b = (_dimension_name(ureg.Quantity(1.0, getattr(exc, k))) for k in ("units1", "units2"))
    except Exception:
        return "it mixes quantities of different dimensions"
    return f"it mixes {a} and {b}"


def _fixed(text: str, env: dict[str, Any], reserved: set[str], where: str) -> str | None:
    """``text`` with each bare number that is added to (or compared by ``min``/``max`` with) a
    quantity written with that quantity's SI unit, until the units add up: ``radius + 0.07`` ->
    ``radius + 0.07 m``; None if that does not make them add up."""
    from pint.errors import DimensionalityError

    current = text
    for _ in range(8):
        source, literals = _quantities(current, reserved, where)
        ureg = _registry_of(env)
        local = dict(env)
        for k, (v, d, _) in literals.items():
            unit = DIMENSIONS.get(d, "")
            local[k] = ureg.Quantity(v, unit) if unit and ureg is not None else v
        try:
            tree = ast.parse(source.strip(), mode="eval")
            eval(compile(tree, "<unit>", "eval"), {"__builtins__": {}}, local)
        except (DimensionalityError, _UnitError):
            pass
        except Exception:
            return None
        else:
            return current
        edits = _edits(source.strip(), tree, local)
        if not edits:
            return None
        fixed = source.strip()
        for end, unit in sorted(set(edits), reverse=True):
            fixed = fixed[:end] + f" {unit}" + fixed[end:]
        for k, (_, _, shown) in sorted(literals.items(), key=lambda kv: -len(kv[0])):
            fixed = fixed.replace(k, shown)
        current = re.sub(r"\(\s+", "(", re.sub(r"\s+([),])", r"\1", " ".join(fixed.split())))
    return None


def _registry_of(env: dict[str, Any]) -> Any:
    for v in env.values():
        if hasattr(v, "_REGISTRY"):
            return v._REGISTRY
    from tendrilsim.units import _registry

    return _registry()


def _edits(source: str, tree: ast.Expression, env: dict[str, Any]) -> list[tuple[int, str]]:
    """(where to insert, the SI unit) for each bare number beside a quantity in a sum or in
    ``min``/``max``."""
    out: list[tuple[int, str]] = []

    def unit_of(node: ast.AST) -> str | None:
        try:
            expr = ast.Expression(node)  # type: ignore[arg-type]
            v = eval(compile(expr, "<unit>", "eval"), {"__builtins__": {}}, env)
        except Exception:
            return None
        if _is_plain(v):
            return None
        return f"{v.to_base_units().units:~}".replace(" ", "")

    for node in ast.walk(tree):
        pairs: list[tuple[ast.AST, ast.AST]] = []
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub)):
            pairs = [(node.left, node.right), (node.right, node.left)]
        elif isinstance(node, ast.Call) and getattr(node.func, "id", "") in ("min", "max"):
            pairs = [(a, b) for a in node.args for b in node.args if a is not b]
        for bare, other in pairs:
            if isinstance(bare, ast.Constant) and isinstance(bare.value, (int, float)):
                unit = unit_of(other)
                end = getattr(bare, "end_col_offset", None)
                if unit and end is not None:
                    out.append((int(end), unit))
    return out
