"""runs/echo.py: one YAML document as the echo commands print it, read with PyYAML's safe
loader. The alias bound is held at its exact edge, the node counts against a count of the
constructed document, the floats against Python's `float`, and the errors name the input.
(tests/runs/test_stream.py reads whole echo files, ROS 1's nan/inf words and a billion
laughs through `parse_states`.)"""

from __future__ import annotations

import math

import pytest
import yaml

from robodyn.errors import InputError
from robodyn.runs import echo


def _count(value: object) -> int:
    """Nodes of a constructed document: each mapping, sequence, key and scalar once."""
    if isinstance(value, dict):
        return 1 + sum(_count(k) + _count(v) for k, v in value.items())
    if isinstance(value, list):
        return 1 + sum(_count(item) for item in value)
    return 1


def _node(text: str) -> yaml.Node:
    return yaml.compose(text, Loader=yaml.SafeLoader)


def _aliased(repeats: int, scalar_alias: bool = False) -> str:
    """A list of 9 numbers repeated `repeats` times by alias (each repeat adds 10 nodes),
    and, with `scalar_alias`, one alias of a scalar more (1 node more)."""
    text = "s: &y 1.0\na: &x [1, 2, 3, 4, 5, 6, 7, 8, 9]\nb: [" + ", ".join(
        ["*x"] * repeats) + "]\n"
    return text + ("c: *y\n" if scalar_alias else "")


def test_an_empty_document_is_none():
    """No document (nothing, or only a comment) reads as None, not as an error."""
    assert echo.load("", "in.yaml") is None
    assert echo.load("# nothing here\n", "in.yaml") is None


def test_node_counts_match_the_constructed_document():
    """Without aliases a document's nodes and its expansion are the same count, that of
    the Python value built; with aliases the expansion is the value's count and the own
    nodes fewer (each distinct node counted once)."""
    plain = "name: [a, b]\nposition: [1.0, 2.0]\nheader: {stamp: {sec: 1, nanosec: 2}}\n"
    assert echo._sizes(_node(plain)) == (_count(yaml.safe_load(plain)),) * 2
    text = _aliased(3)
    own, expanded = echo._sizes(_node(text))
    assert expanded == _count(yaml.safe_load(text)) == 7 + 9 + 3 * 10
    assert own == 7 + 9 == expanded - 3 * 10


def test_a_recursive_alias_expands_without_end():
    """An alias inside its own anchor: the expanded count is infinite."""
    own, expanded = echo._sizes(_node("p: &p [1.0, *p]\n"))
    assert expanded == math.inf and own < 10


def test_the_alias_bound_is_exact():
    """Aliases adding exactly MAX_ALIASED values are read; one value more is refused,
    naming the input and saying what to do."""
    assert echo.MAX_ALIASED == 100_000
    value = echo.load(_aliased(10_000), "in.yaml")
    assert isinstance(value, dict) and len(value["b"]) == 10_000
    assert value["b"][-1] == list(range(1, 10))
    with pytest.raises(InputError) as raised:
        echo.load(_aliased(10_000, scalar_alias=True), "in.yaml")
    assert raised.value.message == "in.yaml: its aliases repeat more than 100000 values"
    assert "write it out" in (raised.value.hint or "")


@pytest.mark.parametrize("word", ["1.", "+.5", "-2.5e3", "1E+5", "7e-09", "-Inf", "+inf",
                                  "INF", ".NaN", "NAN", ".inf", "-.inf"])
def test_echo_floats_are_pythons_floats(word):
    """Each float shape the echo commands write reads as Python's float of that word."""
    value = echo.load(f"x: {word}\n", "in.yaml")["x"]
    expected = float(word.replace(".inf", "inf").replace(".NaN", "nan"))
    assert isinstance(value, float)
    assert (math.isnan(value) and math.isnan(expected)) or value == expected


@pytest.mark.parametrize("word, expected", [("infinity", "infinity"), ("nano", "nano"),
                                            ("Nan0", "Nan0"), ("1.2.3", "1.2.3"),
                                            ("0x1F", 0x1F), ("12", 12), ("'inf'", "inf")])
def test_other_words_keep_their_yaml_meaning(word, expected):
    """Words only like a float stay text, and YAML's own integers stay integers."""
    value = echo.load(f"x: {word}\n", "in.yaml")["x"]
    assert value == expected and type(value) is type(expected)


def test_the_float_rule_stays_inside_the_module():
    """Reading with echo leaves PyYAML's own safe loaders as they were: `nan` is text to
    them; the module's loader is made once."""
    echo.load("x: nan\n", "in.yaml")
    assert yaml.safe_load("x: nan\n") == {"x": "nan"}
    assert yaml.load("x: nan\n", Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader)) == {
        "x": "nan"}
    assert echo._loader() is echo._loader()


@pytest.mark.parametrize("text, message", [
    ('{"a": 1', "in.yaml: not YAML: while parsing a flow mapping"),
    ("a: 1\n---\nb: 2\n", "in.yaml: not YAML: expected a single document in the stream"),
    ("x: !!python/object/apply:os.system [ls]\n",
     "in.yaml: not YAML: could not determine a constructor for the tag"),
])
def test_what_is_not_one_safe_document_is_one_line_naming_the_input(text, message):
    """Broken YAML, two documents, and a Python tag (the loader is the safe one) are each
    an InputError whose message is the first line of PyYAML's, after the input's name."""
    with pytest.raises(InputError) as raised:
        echo.load(text, "in.yaml")
    assert str(raised.value).startswith(message) and "\n" not in str(raised.value)


def test_deep_nesting_is_an_input_error_with_a_hint():
    """Lists nested beyond libyaml's depth bound: an InputError saying so, with a hint."""
    assert hasattr(yaml, "CSafeLoader")  # the bound is libyaml's
    with pytest.raises(InputError) as raised:
        echo.load("[" * 5000 + "]" * 5000, "in.yaml")
    assert raised.value.message == "in.yaml: the joint states are nested too deeply"
    assert raised.value.hint == "a joint state is a map of lists of numbers"
