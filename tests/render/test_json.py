"""render.json: the layout walker writes every key and leaf with `json`, so json's text exactly."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.render.json import dumps


def json_dumps(value, indent=""):
    """The indented layout of `dumps`, with every leaf and key written by `json` (a key
    as an object's key, so 1 is "1")."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        items = [f"{inner}{json.dumps({k: 0})[1:-4]}: {json_dumps(v, inner)}"
                 for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{indent}}}"
    if isinstance(value, list) and any(isinstance(v, dict | list) for v in value):
        return "[\n" + ",\n".join(inner + json_dumps(v, inner) for v in value) + f"\n{indent}]"
    return json.dumps(value, ensure_ascii=False)


TEXT = st.text(st.characters(codec=None, exclude_categories=()), max_size=12)
LEAVES = (st.none() | st.booleans() | st.integers(-(10**30), 10**30)
          | st.floats(allow_nan=True, allow_infinity=True) | TEXT)
KEYS = TEXT | st.integers(-5, 5) | st.floats(allow_nan=False) | st.booleans() | st.none()
VALUES = st.recursive(LEAVES, lambda inner: st.lists(inner, max_size=4)
                      | st.tuples(inner, inner) | st.dictionaries(KEYS, inner, max_size=4),
                      max_leaves=25)


# 300 examples: every key and leaf is json's own text (`dumps` calls json for them), so
# what varies is the layout walker's nesting, which values of up to 25 leaves cover
@settings(max_examples=300, deadline=None)
@given(VALUES)
def test_the_text_is_what_json_writes(value):
    assert dumps(value) == json_dumps(value)


@pytest.mark.parametrize("text", [
    "", "plain", 'quote " and \\ backslash', "\n\r\t\b\f\x00\x1f\x7f", "N·m τ ²", "\u2028\u2029",
    "😀 outside the BMP", "\ud800 a lone surrogate", "\x7f"])
def test_strings_keys_and_values_escape_as_json_does(text):
    value = {text: [text, {text: text}], "list": [text, 1.5, None, True]}
    assert dumps(value) == json_dumps(value)
    assert json.loads(dumps(value)) == value


@pytest.mark.parametrize("number", [0.0, -0.0, 1e-320, 5e-324, 1.7976931348623157e308, 0.1,
                                    1 / 3, np.float64(2.5), float("nan"), float("inf"),
                                    -float("inf"), 10**20, -7, True])
def test_numbers_are_written_as_json_writes_them(number):
    assert dumps([number, {"n": number}]) == json_dumps([number, {"n": number}])


@pytest.mark.parametrize("value", [np.int64(3), object(), [(1, {(1, 2): 3})], [(1, {1j: 0})]])
def test_what_json_cannot_write_is_a_type_error(value):
    with pytest.raises(TypeError):
        json_dumps(value)
    with pytest.raises(TypeError):
        dumps(value)


def test_keys_that_are_not_text_are_written_as_json_writes_object_keys():
    assert dumps({1: 2, None: [3], 1.5: True}) == '{\n  "1": 2,\n  "null": [3],\n  "1.5": true\n}'
