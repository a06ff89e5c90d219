"""The expression guard: its refusals name the construct, name or attribute; what passes
evaluates as Python would, with no builtins in `${…}` and only a few conversions and
math in `$(eval …)`."""

from __future__ import annotations

import ast
import math

import pytest
import xacro.substitution_args as substitution

from robodyn.description.xacro.guard import (
    UnsafeExpression,
    check_expression,
    safe_eval,
    substitution_eval,
)


@pytest.mark.parametrize("expression, said", [
    ("(lambda: 1)()", "'Lambda' is not allowed in expressions"),
    ("(y := 2)", "'NamedExpr' is not allowed in expressions"),
    ("x if (await y) else 1", "'Await' is not allowed in expressions"),
    ("__builtins__", "name '__builtins__' is not allowed"),
    ("[c for c in x.__subclasses__()]", "attribute '.__subclasses__' is not allowed"),
    ("g.gi_code", "attribute '.gi_code' is not allowed"),
    ("t.tb_frame", "attribute '.tb_frame' is not allowed"),
    ("'{}'.format_map(d)", "attribute '.format_map' is not allowed"),
    ("1 +", "invalid expression: invalid syntax"),
])
def test_refusals_name_what_is_refused(expression, said):
    """Each refusal is an UnsafeExpression whose message names the node type, the name or
    the attribute (or the syntax error), on one line."""
    with pytest.raises(UnsafeExpression) as info:
        check_expression(expression)
    assert str(info.value) == said


def test_a_single_underscore_name_is_allowed_but_not_an_attribute():
    """`_x` as a name is a property xacro files may define; `._x` as an attribute is
    private and refused."""
    check_expression("_offset * 2")
    with pytest.raises(UnsafeExpression, match=r"attribute '\._offset'"):
        check_expression("cfg._offset")


def test_the_parsed_expression_evaluates_as_python_does():
    """What the guard returns compiles to Python's own value; blanks around the text
    (xacro writes `${ a + b }`) are dropped."""
    tree = check_expression("  2 ** 3 - 4 / 8  \n")
    assert isinstance(tree, ast.Expression)
    assert eval(compile(tree, "<test>", "eval")) == 2**3 - 4 / 8


def test_safe_eval_sees_the_symbols_and_no_builtins():
    """`${…}` reads xacro's symbols (a local mapping first) and no builtin at all: `len`
    and `open` are undefined names."""
    symbols = {"a": 2.0, "b": 3.0}
    assert safe_eval("a * b + 1", symbols) == 7.0
    assert safe_eval("a * b", symbols, {"a": 10.0}) == 30.0
    for name in ("len('ab')", "open('/etc/passwd')"):
        with pytest.raises(NameError):
            safe_eval(name, {"a": 1})
    with pytest.raises(UnsafeExpression):
        safe_eval("a.__class__", symbols)


def _eval(expression: str, args: dict | None = None, **functions) -> str:  # type: ignore[no-untyped-def]
    context = {} if args is None else {"arg": args}
    return substitution_eval(expression, context, functions, substitution._DictWrapper)


def test_substitution_eval_has_math_conversions_and_booleans():
    """`$(eval …)` knows math's functions and constants, int/float/str/list/dict/map and
    true/false, and returns text."""
    assert _eval("sqrt(16) + pi") == str(math.sqrt(16) + math.pi)
    assert _eval("int('3') * 2") == "6"
    assert _eval("list(map(str, [1, 2]))") == "['1', '2']"
    assert _eval("true and not false") == "True"


def test_substitution_eval_reads_arguments_and_the_given_functions():
    """Xacro arguments are names (converted like xacro does: '0.5' is a number); the
    sandbox's functions are callable; a context without arguments gets an empty table."""
    assert _eval("width * 2", {"width": "0.5"}) == "1.0"
    assert _eval("find('arm') + '/urdf'", find=lambda name: f"/pkgs/{name}") == "/pkgs/arm/urdf"
    context: dict = {}
    substitution_eval("1", context, {}, substitution._DictWrapper)
    assert context == {"arg": {}}


def test_substitution_eval_has_no_other_builtin():
    """open, getattr and __import__ are not there: a NameError, or the guard's refusal."""
    for expression in ("open('/etc/passwd')", "getattr(1, 'real')"):
        with pytest.raises(NameError):
            _eval(expression)
    with pytest.raises(UnsafeExpression, match="name '__import__' is not allowed"):
        _eval("__import__('os')")


def test_a_yaml_key_that_looks_private_is_read_with_dotted_access():
    """xacro reads `${params.link.f_c}` as the YAML key `f_c` (dotted access to loaded
    YAML): keys named like frame, code or generator attributes (`f_c`, `co_x`, `tb_gain`),
    private names (`_offset`) or `format` are data there, and read as stock xacro does
    (they were refused as Python internals)."""
    from xacro import YamlDictWrapper

    params = YamlDictWrapper({"link": {"f_c": 0.3, "co_x": 0.1, "tb_gain": 2,
                                       "_offset": 0.5, "format": "rgb8", "mro": [1]}})
    symbols = {"p": params}
    assert safe_eval("p.link.f_c + p.link.co_x", symbols) == 0.3 + 0.1
    assert safe_eval("p.link.tb_gain * p.link._offset", symbols) == 1.0
    assert safe_eval("p.link.format + str(p.link.mro[0])", {**symbols, "str": str}) == "rgb81"
    with pytest.raises(AttributeError, match="no key 'f_x'"):  # stock xacro's own error
        safe_eval("p.link.f_x", symbols)


@pytest.mark.parametrize("expression, said", [
    ("(x for x in [1]).gi_frame", "attribute '.gi_frame' is not allowed"),
    ("'{0.__class__}'.format(1)", "attribute '.format' is not allowed"),
    ("'{}'.format_map(d)", "attribute '.format_map' is not allowed"),
    ("d.f_c", "attribute '.f_c' is not allowed"),  # a plain dict: no dotted access
    ("s._offset", "attribute '._offset' is not allowed"),
])
def test_such_attributes_of_anything_but_yaml_are_still_refused(expression, said):
    """The same names on a generator, a string, a plain dict or any other object are
    refused when evaluated, with the static refusal's message."""
    symbols = {"d": {"f_c": 1}, "s": "text"}
    with pytest.raises(UnsafeExpression) as info:
        safe_eval(expression, symbols)
    assert str(info.value) == said
