"""Derived fields: small arithmetic expressions of the named axes, checked before they run.

An expression such as ``"cos(tilt)"`` or ``"distance * sin(radians(45))"`` may use numbers, the
names of the sweep's named axes (their values in SI: metres, radians...), ``pi`` and ``e``, the
operators ``+ - * / ** %`` and the functions of :data:`FUNCTIONS`. Anything else (attributes,
subscripts, other names) is refused when the sweep file is read, so an expression can never run
arbitrary code.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import CodeType
from typing import Any

from tendrilsim.errors import InputError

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

    @classmethod
    def parse(cls, text: Any, variables: set[str], where: str) -> Expression:
        """Check ``text`` (a string) against the allowed syntax and ``variables``.

        Raises
        ------
        InputError
            Naming ``where``, the expression and what is wrong.
        """
        if not isinstance(text, str) or not text.strip():
            raise InputError(f"{where}: expected an expression as a string, got {text!r}")
        try:
            tree = ast.parse(text.strip(), mode="eval")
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
                if node.id in _CONSTANTS:
                    continue
                if node.id not in variables:
                    known = ", ".join(sorted(variables)) or "none (give an axis a name)"
                    raise InputError(
                        f"{where}: {text!r}: unknown name {node.id!r}; the named axes are: {known}"
                    )
                if node.id not in names:
                    names.append(node.id)
        code = compile(tree, "<sweep expression>", "eval")
        return cls(text=text, names=tuple(names), code=code)

    def __call__(self, values: Mapping[str, float]) -> float:
        """Evaluate with the axes' SI ``values``; raise ValueError if the result is not finite."""
        env: dict[str, Any] = {**FUNCTIONS, **_CONSTANTS, **values}
        try:
            out = float(eval(self.code, {"__builtins__": {}}, env))
        except (ArithmeticError, ValueError, TypeError) as exc:
            raise ValueError(f"{self.text!r}: {exc}") from None
        if not math.isfinite(out):
            raise ValueError(f"{self.text!r} is not finite ({out})")
        return out
