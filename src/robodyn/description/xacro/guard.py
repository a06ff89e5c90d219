"""What a xacro expression may do: the AST guard of `${…}` and `$(eval …)`.

Stock xacro refuses only names starting with `__` in the top code object's `co_names`,
so a lambda or comprehension hides its names, and `$(eval)` runs with every builtin
(`open`, `exec`). Here every node of the parsed expression, nested scopes included, is
checked against an allowlist; names starting with `__`, private and introspection
attributes (`_x`, `f_*`, `gi_*`, `co_*`, …) and `str.format` (which reads attributes
named in its argument) are refused. The sandboxing subprocess
(`description.xacro.expansion`) stays the real boundary; this layer gives readable errors
and closes the known escapes.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping

_DENIED_ATTRIBUTES = {"format", "format_map", "mro"}
_DENIED_PREFIXES = ("_", "f_", "gi_", "co_", "cr_", "ag_", "tb_")
_ALLOWED = (
    ast.Expression, ast.Constant, ast.Name, ast.Load, ast.Store, ast.Attribute,
    ast.Subscript, ast.Slice, ast.List, ast.Tuple, ast.Set, ast.Dict, ast.BoolOp,
    ast.And, ast.Or, ast.BinOp, ast.operator, ast.UnaryOp, ast.unaryop, ast.Compare,
    ast.cmpop, ast.IfExp, ast.Call, ast.keyword, ast.Starred, ast.ListComp,
    ast.SetComp, ast.DictComp, ast.GeneratorExp, ast.comprehension, ast.JoinedStr,
    ast.FormattedValue,
)
_EVAL_BUILTINS = {"list": list, "dict": dict, "map": map, "str": str, "float": float,
                  "int": int}


class UnsafeExpression(Exception):
    """An expression the guard refuses."""


def check_expression(expression: str) -> ast.Expression:
    """The parsed expression, if it uses only what xacro files need.

    Raises:
        UnsafeExpression: a syntax error, or a construct that could reach Python internals.
    """
    try:
        tree = ast.parse(expression.strip(), mode="eval")
    except SyntaxError as exc:
        raise UnsafeExpression(f"invalid expression: {exc.msg}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise UnsafeExpression(f"'{type(node).__name__}' is not allowed in expressions")
        if isinstance(node, ast.Name) and node.id.startswith("__"):
            raise UnsafeExpression(f"name '{node.id}' is not allowed")
        if isinstance(node, ast.Attribute) and (
                node.attr in _DENIED_ATTRIBUTES or node.attr.startswith(_DENIED_PREFIXES)):
            raise UnsafeExpression(f"attribute '.{node.attr}' is not allowed")
    return tree


def safe_eval(expression: str, symbols: dict, local: Mapping | None = None) -> object:
    """xacro's `${…}` evaluation, guarded, with no builtins (xacro's own symbols only)."""
    code = compile(check_expression(expression), "<expression>", "eval")
    symbols.update(__builtins__={})
    return eval(code, symbols, local)  # checked by the guard above


def substitution_eval(expression: str, context: dict, functions: Mapping[str, Callable],
                      wrapper: Callable[[dict, dict], Mapping]) -> str:
    """`$(eval …)`: guarded, a few conversion builtins, math, and the sandbox's
    `arg`, `find`, `env` and `optenv` (stock xacro gives it every builtin)."""
    code = compile(check_expression(expression), "<$(eval)>", "eval")
    names = {"true": True, "false": False, "True": True, "False": False, **functions,
             **{k: v for k, v in vars(math).items() if not k.startswith("_")}}
    return str(eval(code, {"__builtins__": dict(_EVAL_BUILTINS)},  # guarded
                    wrapper(context.setdefault("arg", {}), names)))
