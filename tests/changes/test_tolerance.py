"""Semantic changes' stated tolerance (1e-5 of each quantity's scale): a number rounded
to 6 significant digits is no change, one moved by a few times the tolerance is, and a
change never prints its old and new values alike."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import robodyn
from robodyn.changes.record import DiffResult
from robodyn.changes.semantic import TOLERANCE, compare
from robodyn.description.load import parse_description
from robodyn.description.samples import samples_dir
from robodyn.render.diff_layout import change_rows, distinct

IR6 = (samples_dir() / "ir6.urdf").read_text()
XACRO = str(Path(__file__).parents[1] / "data" / "xacro" / "ir6.urdf.xacro")
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?(?![\w.])")


def described(text: str):  # type: ignore[no-untyped-def]
    """A description of URDF text."""
    return parse_description(text.encode(), "robot.urdf")


def rounded(text: str, digits: int) -> str:
    """The URDF with every number in its attributes rounded to `digits` significant
    digits (the 'ir6.urdf' next to a xacro file that computes them)."""
    def attribute(match: re.Match[str]) -> str:
        value = NUMBER.sub(lambda m: f"{float(m.group(0)):.{digits}g}", match.group(2))
        return f'{match.group(1)}="{value}"'
    return re.sub(r'(\b(?:xyz|rpy|value|i[xyz]{2}|lower|upper|effort|velocity|damping|'
                  r'friction|radius|length|size))="([^"]*)"', attribute, text)


def test_the_xacro_and_its_rounded_urdf_are_the_same_robot():
    """ir6.urdf.xacro (π, 1/12 m r² computed) against ir6.urdf (rounded): no change."""
    assert robodyn.diff(XACRO, "ir6", check=False).changes == []


def test_rounding_to_six_significant_digits_is_no_change():
    """Every number of ir6 rounded to 6 significant digits (π/2 to 1.5708): no change."""
    text = rounded(IR6, 6)
    assert text != IR6 and "1.5708" in text
    assert compare(described(IR6), described(text)).changes == []


@pytest.mark.parametrize("old, new, field", [
    ('<mass value="2.3"/>', '<mass value="2.3001"/>', "mass"),
    ('lower="-3.1416"', 'lower="-3.1417"', "lower"),
    ('effort="150"', 'effort="150.01"', "effort"),
    ('<inertia ixx="0.0303723"', '<inertia ixx="0.0303733"', "inertia"),
])
def test_a_change_beyond_the_tolerance_is_one_and_prints_apart(old, new, field):
    """A number moved by a few times TOLERANCE of its scale is a change, and the table
    prints its old and new values differently."""
    assert old in IR6, old
    found = compare(described(IR6), described(IR6.replace(old, new, 1))).changes
    assert [c.field for c in found][:1] == [field]
    rows = change_rows(DiffResult("a", "b", ("a", "b"), found, {}, {}, [], [], (0.0, 0.0),
                                  ([0.0] * 3, [0.0] * 3), {}, {}, {}, None, [], []))
    assert all(row[3] != row[4] for row in rows)


def test_a_moved_origin_is_relative_to_the_robots_size():
    """A joint origin moved sideways by 3e-5 m (ir6 is ~1 m long) is a change; by 3e-7 m
    it is not, though that is all of that coordinate (0 → 3e-7)."""
    joint = '<origin xyz="0 0 0.1625"'
    assert joint in IR6
    for shift, changed in ((3e-5, True), (3e-7, False)):
        text = IR6.replace(joint, f'<origin xyz="{shift} 0 0.1625"', 1)
        fields = [c.field for c in compare(described(IR6), described(text)).changes]
        assert ("origin" in fields) == changed, (shift, fields)


@pytest.mark.parametrize("old, new", [
    (0.008958333, 0.00895833), (1.0, 1.0 + 2 ** -52), ([0.1, 2.0], [0.1, 2.0000001]),
    ({"xyz": [0.0, 1.0], "rpy": [0.0, 0.0]}, {"xyz": [0.0, 1.00000001], "rpy": [0.0, 0.0]}),
])
def test_distinct_values_never_print_alike(old, new):
    """Two different values are printed with as many digits as tell them apart."""
    before, after = distinct(old, new)
    assert before != after
    assert TOLERANCE == 1e-5
