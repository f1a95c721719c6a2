"""Numbers with units and small arithmetic expressions in config values.

A length may be written `1.5`, `1500mm` or `-half_length + 1.5` (names are the field's dimensions);
an angle `0.52` or `30deg`; a duration `0.3`, `300ms` or `2.5s`. The expression is parsed with
`ast` and only numbers, names from a fixed table, + - * / ** and min/max/abs are evaluated: nothing
is ever passed to `eval`.
"""

from __future__ import annotations

import ast
import math
import operator
import re
from collections.abc import Callable, Mapping
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, ValidationInfo

UNITS: dict[str, dict[str, float]] = {
    "length": {"mm": 1e-3, "cm": 1e-2, "m": 1.0},
    "angle": {"deg": math.pi / 180.0, "rad": 1.0},
    "duration": {"ms": 1e-3, "s": 1.0, "min": 60.0},
    "number": {},
}
SI_UNIT = {"length": "m", "angle": "rad", "duration": "s", "number": ""}

_NUMBER = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_BINOPS: dict[type, Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY: dict[type, Callable[[float], float]] = {ast.UAdd: operator.pos, ast.USub: operator.neg}
_FUNCS: dict[str, Callable[..., float]] = {"min": min, "max": max, "abs": abs}
_MAX_LEN = 200


class ExpressionError(ValueError):
    pass


def _with_units(text: str, kind: str) -> str:
    units = UNITS[kind]
    if not units:
        return text
    alternatives = "|".join(sorted(units, key=len, reverse=True))
    pattern = re.compile(rf"(?<![\w.])({_NUMBER})\s*({alternatives})\b")
    return pattern.sub(lambda m: f"({m.group(1)}*{units[m.group(2)]!r})", text)


def evaluate(text: str, kind: str = "number", names: Mapping[str, float] | None = None) -> float:
    """A config expression as a finite float in SI units; ExpressionError otherwise."""
    names = dict(names or {})
    names.setdefault("pi", math.pi)
    if len(text) > _MAX_LEN:
        raise ExpressionError(f"expression longer than {_MAX_LEN} characters")
    source = _with_units(text.strip(), kind)
    try:
        tree = ast.parse(source, mode="eval")
    except (SyntaxError, ValueError):
        raise ExpressionError(_hint(text, kind)) from None

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
            if isinstance(node.value, bool):
                raise ExpressionError(_hint(text, kind))
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id not in names:
                known = ", ".join(sorted(names))
                raise ExpressionError(f"unknown name '{node.id}' in '{text}'; known names: {known}")
            return float(names[node.id])
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            left, right = ev(node.left), ev(node.right)
            if isinstance(node.op, ast.Pow) and abs(right) > 16:
                raise ExpressionError(f"exponent too large in '{text}'")
            return _BINOPS[type(node.op)](left, right)
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](ev(node.operand))
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id in _FUNCS
            and not node.keywords
            and node.args
        ):
            return float(_FUNCS[node.func.id](*[ev(a) for a in node.args]))
        raise ExpressionError(_hint(text, kind))

    try:
        value = ev(tree)
    except ZeroDivisionError:
        raise ExpressionError(f"division by zero in '{text}'") from None
    except (OverflowError, TypeError):
        raise ExpressionError(f"'{text}' does not give a finite number") from None
    if isinstance(value, complex) or not math.isfinite(value):
        raise ExpressionError(f"'{text}' does not give a finite number")
    return value


def _hint(text: str, kind: str) -> str:
    units = ", ".join(UNITS[kind]) or "none"
    return (
        f"cannot read '{text}' as a {kind}: write a number in {SI_UNIT[kind] or 'plain units'}, "
        f"a number with a unit ({units}) or an expression such as '-half_length + 1.5'"
    )


# no length in a robot-soccer config or world comes near this: a larger one is a unit mistake
# (millimetres, as the 2013 team's tables are written)
MAX_LENGTH = 100.0  # m
MAX_ANGLE = 2 * math.pi + 1e-9  # rad: beyond a full turn, an angle was meant in degrees


def _validator(kind: str) -> BeforeValidator:
    def validate(value: Any, info: ValidationInfo) -> Any:
        if isinstance(value, bool):
            raise ValueError(f"expected a {kind}, got {str(value).lower()}")
        if isinstance(value, str):
            names = (info.context or {}).get("names", {}) if kind == "length" else {}
            value = evaluate(value, kind, names)
        if kind == "length" and isinstance(value, int | float) and abs(value) > MAX_LENGTH:
            raise ValueError(
                f"{value:g} m is no length on an SPL field: write metres ({value / 1000:g}) or "
                f"give the unit ('{value:g}mm')"
            )
        if kind == "angle" and isinstance(value, int | float) and abs(value) > MAX_ANGLE:
            raise ValueError(
                f"{value:g} rad is more than a full turn: write radians "
                f"({math.radians(value):.4g}) or give the unit ('{value:g}deg')"
            )
        return value

    return BeforeValidator(validate, json_schema_input_type=float | str)


Length = Annotated[float, _validator("length")]
Angle = Annotated[float, _validator("angle")]
# a pinhole camera's field of view: more than nothing, less than 180 deg
FieldOfView = Annotated[float, _validator("angle"), Field(gt=0, lt=3.1416)]
Duration = Annotated[float, _validator("duration")]
Number = Annotated[float, _validator("number")]


def described(description: str, unit: str, **kwargs: Any) -> Any:
    """A pydantic Field whose description names its unit, the one place the unit is written."""
    note = {
        "m": "metres; a number, '1500mm', or an expression over field names",
        "rad": "radians; a number or '30deg'",
        "s": "seconds; a number, '300ms' or '2.5s'",
    }.get(unit, unit)
    return Field(description=f"{description} [{note}]" if note else description, **kwargs)
