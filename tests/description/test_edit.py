"""Editing attribute values in place: exact bytes back, the right spans, exact numbers."""

from __future__ import annotations

import codecs
import re
from decimal import Decimal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robodyn.description.edit import (
    Document,
    read_source,
    replace_spans,
    shift_decimal,
    significant_digits,
    written,
)
from robodyn.description.structure import NUMBER
from robodyn.errors import InputError

TEXT = """<?xml version="1.0"?>
<!-- a fake <link name="arm"><inertial><mass value="9"/></inertial></link> -->
<robot name='r'>
  <link name="base"/>
  <link
      name="arm">
    <inertial>
      <mass value = ' 2300 '/>
      <inertia ixx="1" ixy="0" ixz="0"
               iyy="2" iyz="0" izz="3"/>
    </inertial>
    <visual><geometry><![CDATA[ <mass value="7"/> ]]><box size="1 1 1"/></geometry></visual>
  </link>
</robot>
"""


@pytest.mark.parametrize("data", [
    TEXT.encode(), codecs.BOM_UTF8 + TEXT.encode(), codecs.BOM_UTF16_LE + TEXT.encode("utf-16-le"),
    codecs.BOM_UTF16_BE + TEXT.encode("utf-16-be"), TEXT.replace("\n", "\r\n").encode(),
    TEXT.replace('version="1.0"', 'version="1.0" encoding="ISO-8859-1"').replace(
        "a fake", "ein falsches Glück").encode("iso-8859-1"),
])
def test_source_gives_back_the_exact_bytes(data):
    """UTF-8, byte-order marks, UTF-16 either way, CRLF and a declared Latin-1 round-trip."""
    source = read_source(data, "x.urdf")
    assert source.encode(source.text) == data


def test_source_refuses_bytes_it_cannot_write_back():
    """Bytes that no encoding gives back exactly are refused, not silently rewritten."""
    with pytest.raises(InputError, match="byte for byte"):
        read_source(b"<robot name='\xff'/>", "x.urdf")


def test_elements_inside_comments_and_cdata_are_not_elements():
    """The scan finds the real <link name="arm">, not the one in a comment or CDATA."""
    document = Document(TEXT)
    robot = document.child(None, "robot")
    arm = document.child(robot, "link", named="arm")
    mass = document.child(document.child(arm, "inertial"), "mass")
    assert document.value(mass, "value") == " 2300 "
    assert [tag.name for tag in document.tags].count("mass") == 1
    assert document.child(robot, "link", named="nothing") is None


def test_attribute_spans_cover_exactly_the_value_across_lines():
    """A value's span is the text between its quotes, on whichever line it stands."""
    document = Document(TEXT)
    inertia = next(i for i, tag in enumerate(document.tags) if tag.name == "inertia")
    start, end = document.tags[inertia].values["iyy"]
    assert TEXT[start - 1:end + 1] == '"2"'
    assert document.value(inertia, "izz") == "3"


def test_replacing_spans_changes_nothing_else():
    """Only the given spans change; overlapping edits are refused."""
    document = Document(TEXT)
    inertia = next(i for i, tag in enumerate(document.tags) if tag.name == "inertia")
    spans = document.tags[inertia].values
    new = replace_spans(TEXT, [(spans["izz"], "0.003"), (spans["ixx"], "0.001")])
    assert new == TEXT.replace('ixx="1"', 'ixx="0.001"').replace('izz="3"', 'izz="0.003"')
    with pytest.raises(ValueError):
        replace_spans(TEXT, [((10, 20), "a"), ((15, 25), "b")])


@pytest.mark.parametrize("number, exponent, expected", [
    ("2300", -3, "2.3"), ("0.05", -3, "0.00005"), ("0.1", -3, "0.0001"),
    ("1.2e-3", -6, "1.2e-09"), ("30.3723", -3, "0.0303723"), ("12705", -6, "0.012705"),
    ("-4.5E+02", -3, "-4.5e-01"), ("0", -6, "0"), (" 7 ", -3, "0.007"),
])
def test_decimal_shift_is_exact(number, exponent, expected):
    """Dividing by 1000 or 10⁶ is exact decimal arithmetic, in the number's notation."""
    assert shift_decimal(number, exponent) == expected


@given(st.decimals(min_value=Decimal("-1e9"), max_value=Decimal("1e9"), allow_nan=False,
                   allow_infinity=False, places=8), st.sampled_from([-3, -6]))
def test_decimal_shift_is_exact_for_any_number(value, exponent):
    """For any written number the shifted text is exactly value · 10^exponent, in URDF's
    number grammar."""
    text = shift_decimal(str(value), exponent)
    assert re.match(NUMBER, text)
    assert Decimal(text) == value.scaleb(exponent)


@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).filter(lambda v: v != 0),
       st.sampled_from(["0.00895833", "4.16666666667e-06", "1", "0.1234567890123"]))
def test_computed_values_keep_the_precision_and_notation_they_replace(value, like):
    """A computed value has the replaced number's significant digits (at least 6) and its
    notation (plain when the exponent is 0), and stays within that rounding of the value."""
    text = written(value, like)
    digits = max(significant_digits(like), 6)
    assert re.match(NUMBER, text)
    assert abs(float(text) - value) <= 0.51 * 10 ** (1 - digits) * abs(value)
    exponent = Decimal(text).adjusted()
    assert ("e" in text) == ("e" in like) or exponent == 0 or not -7 <= exponent < 16


def test_significant_digits_ignore_sign_point_exponent_and_leading_zeros():
    """'0.00895833' has 6 significant digits, '-4.16666666667e-06' has 12."""
    assert significant_digits("0.00895833") == 6
    assert significant_digits("-4.16666666667e-06") == 12
    assert significant_digits("0") == 1


def test_elements_are_found_by_the_name_the_parser_reads():
    """A name written with references (&amp;, &#233;, &apos;) or with a tab, which XML
    reads as a space, names the element the parser reports."""
    document = Document("<robot name='r'><link name=\"fore&amp;arm\"/>"
                        "<link name='caf&#233;&apos;s&#x80;'/><link name=\"a\tb\"/></robot>")
    root = document.child(None, "robot")
    assert document.child(root, "link", named="fore&arm") == 1
    assert document.child(root, "link", named="café's\x80") == 2
    assert document.child(root, "link", named="a b") == 3
    assert document.child(root, "link", named="fore&amp;arm") is None
