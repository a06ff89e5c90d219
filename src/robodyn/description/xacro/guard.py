"""What a xacro expression may do: the AST guard of `${…}` and `$(eval …)`.

Stock xacro refuses only names starting with `__` in the top code object's `co_names`,
so a lambda or comprehension hides its names, and `$(eval)` runs with every builtin
(`open`, `exec`). Here every node of the parsed expression, nested scopes included, is
checked against an allowlist; names starting with `__`, private and introspection
attributes (`_x`, `f_*`, `gi_*`, `co_*`, …) and `str.format` (which reads attributes
named in its argument) are refused. In `${…}` such an attribute (not a dunder) is
instead looked up when evaluated: on a YAML dict (xacro's dotted access to loaded YAML,
`${params.dynamics.f_c}`) or an include's namespace it is that key, as in stock xacro;
on anything else it is refused with the same message; the attribute itself is never
fetched. The sandboxing subprocess (`description.xacro.expansion`) stays the real
boundary; this layer gives readable errors and closes the known escapes.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from typing import Any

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


_YAML_KEY = "__rd_yaml_key__"  # the lookup `yaml_keys` puts in (no user can name it)


def check_expression(expression: str, yaml_keys: bool = False) -> ast.Expression:
    """The parsed expression, if it uses only what xacro files need.

    Args:
        expression: the text of `${…}` or `$(eval …)`.
        yaml_keys: rewrite a denied attribute that is no dunder (`x.f_c`, `x._offset`,
            `x.format`) into a lookup at evaluation (`yaml_key`) instead of refusing it.

    Raises:
        UnsafeExpression: a syntax error, or a construct that could reach Python internals.
    """
    try:
        tree = ast.parse(expression.strip(), mode="eval")
    except SyntaxError as exc:
        raise UnsafeExpression(f"invalid expression: {exc.msg}") from None
    deferred = False
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise UnsafeExpression(f"'{type(node).__name__}' is not allowed in expressions")
        if isinstance(node, ast.Name) and node.id.startswith("__"):
            raise UnsafeExpression(f"name '{node.id}' is not allowed")
        if isinstance(node, ast.Attribute) and _denied(node.attr):
            if not yaml_keys or node.attr.startswith("__") or not isinstance(node.ctx, ast.Load):
                raise UnsafeExpression(f"attribute '.{node.attr}' is not allowed")
            deferred = True
    return _KeyLookups().visit(tree) if deferred else tree


def _denied(attribute: str) -> bool:
    return attribute in _DENIED_ATTRIBUTES or attribute.startswith(_DENIED_PREFIXES)


class _KeyLookups(ast.NodeTransformer):
    """`value.attr` of a denied attribute → `__rd_yaml_key__(value, 'attr')`."""

    def visit_Attribute(self, node: ast.Attribute) -> ast.AST:
        self.generic_visit(node)
        if not _denied(node.attr):
            return node
        call = ast.Call(ast.Name(_YAML_KEY, ast.Load()), [node.value, ast.Constant(node.attr)], [])
        return ast.copy_location(ast.fix_missing_locations(ast.copy_location(call, node)), node)


def yaml_key(value: object, name: str) -> object:
    """`value.name` for a name the guard denies: the key of a YAML dict (xacro's
    `YamlDictWrapper`) or the property of an include's namespace (`NameSpace`), whose
    dotted access reads keys, else refused. Never fetches an attribute of anything else.

    Raises:
        UnsafeExpression: `value` is neither.
        AttributeError, NameError: no such key or property (stock xacro's own errors).
    """
    from xacro import NameSpace, YamlDictWrapper

    kind: Any = type(value)
    if kind is YamlDictWrapper or kind is NameSpace:
        return kind.__getattr__(value, name)  # a key lookup: xacro's own dotted access
    raise UnsafeExpression(f"attribute '.{name}' is not allowed")


def safe_eval(expression: str, symbols: dict, local: Mapping | None = None) -> object:
    """xacro's `${…}` evaluation, guarded, with no builtins (xacro's own symbols only);
    a denied attribute is a YAML key or refused when evaluated (`yaml_key`)."""
    code = compile(check_expression(expression, yaml_keys=True), "<expression>", "eval")
    symbols.update({"__builtins__": {}, _YAML_KEY: yaml_key})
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
