"""Structural checks: every problem urdfdom would trip on is named, with file and line."""

from __future__ import annotations

import re
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.description.structure import NUMBER, name_problems, parse_numbers, structure_problems
from robodyn.description.xml import decode, parse_xml
from robodyn.errors import URDFError, inline

LINK = '<link name="{0}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" ' \
       'iyy="1" iyz="0" izz="1"/></inertial></link>'


def robot(body: str, name: str = "r") -> bytes:
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}\n</robot>\n'.encode()


def joint(name: str, parent: str, child: str, kind: str = "revolute", extra: str = "") -> str:
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
            f'{extra}</joint>')


def parse(data: bytes, path: str = "x.urdf"):
    return parse_xml(decode(data, path), path)


def problems(data: bytes) -> list[str]:
    return [str(p) for p in structure_problems(parse(data), "x.urdf")]


@pytest.mark.parametrize("body, message", [
    (LINK.format("a") + LINK.format("a"), "link 'a' is defined twice"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", kind="hinge"),
     "joint 'j' has type 'hinge'"),
    (LINK.format("a") + joint("j", "a", "ghost"), "child link 'ghost' does not exist"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b") + joint("j", "a", "b"),
     "joint 'j' is defined twice"),
    (LINK.format("a") + LINK.format("b") + LINK.format("c") + joint("j1", "a", "b")
     + joint("j2", "c", "b"), "link 'b' already has a parent joint 'j1'"),
    (LINK.format("a") + LINK.format("b"), "more than one root link: a, b"),
    (LINK.format("a") + LINK.format("b") + LINK.format("c") + joint("j1", "b", "c")
     + joint("j2", "c", "b"), "form a cycle"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<mimic joint="k"/>'),
     "mimics 'k', which does not exist"),
    ('<link name="a"><inertial><mass value="abc"/></inertial></link>',
     "link 'a': <mass value=\"abc\">: 'abc' is not a number"),
    ('<link name="a"><inertial><mass value="nan"/></inertial></link>', "'nan' is not a number"),
    ('<link name="a"><inertial><mass value="1e999"/></inertial></link>',
     "'1e999' is not a finite number"),
    ('<link name="a"><inertial><mass value="  "/></inertial></link>', "expected 1 number, got 0"),
    ('<link name="a"><inertial><mass value="1_0"/></inertial></link>', "'1_0' is not a number"),
    ('<link name="a"><inertial><mass value="1 "/></inertial></link>', "a space after the number"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<axis/>'),
     "joint 'j': <axis> without xyz is the zero vector"),
    ('<link name="a"><inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
     '</inertial></link>', "link 'a': <inertial> has no <mass>"),
    ('<link name="a"><inertial><mass value="1"/></inertial></link>',
     "link 'a': <inertial> has no <inertia>"),
    (LINK.format("a") + LINK.format("b") + '<joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/></joint>', "revolute joint 'j' has no <limit>"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<mimic/>'),
     "joint 'j': <mimic> names no joint"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<safety_controller/>'),
     "<safety_controller> lacks the attribute 'k_velocity'"),
    ('<link name="a"><inertial><mass value="1e300"/></inertial></link>',
     "1e+300 exceeds 1e+12 in magnitude"),
    ('<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/>'
     '</inertial></link>', "<inertia> lacks the attribute 'ixy'"),
    ('<link name="a"><inertial><origin xyz="0 0"/><mass value="1"/></inertial></link>',
     "expected 3 numbers"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<axis xyz="1 0 x"/>'),
     "joint 'j': <axis xyz=\"1 0 x\">: 'x' is not a number"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<axis xyz="0 0 0"/>'),
     "joint 'j': <axis xyz=\"0 0 0\"> is the zero vector"),
    (LINK.format("a") + LINK.format("b") + '<joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><limit lower="-1" upper="1" velocity="1"/></joint>',
     "joint 'j': <limit> lacks the attribute 'effort'"),
])
def test_structural_problems_are_named(body, message):
    """Each structural defect gives a message naming the element and value."""
    found = problems(robot(body))
    assert any(message in p for p in found), found


def test_problem_carries_the_line_of_its_element():
    """The line of a problem is the line of the offending element in the file."""
    data = robot("\n\n" + '<link name="a">\n<inertial>\n<mass value="heavy"/>\n</inertial></link>')
    problem = structure_problems(parse(data), "x.urdf")[-1]
    assert problem.line == 7 and str(problem).startswith("x.urdf:7:")


def test_valid_robot_has_no_problems():
    """A well-formed two-link robot passes."""
    assert problems(robot(LINK.format("a") + LINK.format("b") + joint("j", "a", "b"))) == []


def test_robot_without_name_is_a_problem():
    """<robot> needs a name (urdfdom, and so Pinocchio, refuse it otherwise)."""
    assert any("no name" in p for p in problems(robot(LINK.format("a"), name="")))


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=30))
def test_any_attribute_text_gives_a_clear_problem_or_none(value):
    """Whatever text stands in a numeric attribute, the check names it or accepts it."""
    escaped = value.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;")
    data = robot(f'<link name="a"><inertial><mass value="{escaped}"/>'
                 '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>')
    try:
        root = parse(data)
    except URDFError:
        return
    found = structure_problems(root, "x.urdf")
    stored = root.find("link/inertial/mass").get("value")  # as XML normalised it
    # after XML's normalisation only spaces can lead a value (Python's \s would also take
    # U+0085, which urdfdom's stream does not skip)
    plain = re.fullmatch(r" *[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?", stored)
    accepted = plain is not None and abs(float(stored)) <= 1e12
    assert (found == []) == accepted, (value, found)


def test_huge_robots_are_refused_quickly():
    """More links than any robot has is refused before Pinocchio sees the file."""
    body = "".join(LINK.format(f"l{i}") for i in range(2001))
    start = time.perf_counter()
    (problem,) = structure_problems(parse(robot(body)), "x.urdf")
    assert "2001 links; robodyn reads at most 2000" in str(problem)
    assert time.perf_counter() - start < 5.0


def _fields_one_by_one(raw: str) -> list[float] | None:
    """urdfdom's reading, literally: split at spaces, every non-empty field a decimal."""
    values = []
    for field in raw.split(" "):
        if field:
            if re.match(NUMBER, field) is None:
                return None
            values.append(float(field))
    return values


@settings(max_examples=3000, deadline=None)
@given(st.text(st.sampled_from(list("0123456789 .eE+-\t\nx٣_inaf")), max_size=24))
def test_numbers_are_read_as_urdfdom_splits_them(raw):
    """The reading of an attribute by its characters and float() agrees with urdfdom's
    grammar field by field (float() alone would take "inf", "1_0" or "٣")."""
    assert parse_numbers(raw) == _fields_one_by_one(raw)


@pytest.mark.parametrize("raw", ["1" * 200_000 + "x", "1." * 100_000, "1e" * 100_000,
                                 " 1" * 100_000 + " e"])
def test_a_hostile_attribute_is_refused_without_backtracking(raw):
    """A long attribute that is almost numbers is refused (the grammar is matched in
    linear time: a backtracking pattern would not finish)."""
    assert parse_numbers(raw) is None


UNSAFE_NAMES = st.text(st.sampled_from(["a", "é", "τ", " ", "\t", "\n", "\r", "\x85", "\x7f",
                                        "\x9b", "\u2028", "\u202e", "\u2066", "\u200f",
                                        "\u200b", "\ufeff", "\u00ad", "\u2060", "\u200d"]),
                       min_size=1, max_size=8)


@settings(max_examples=80, deadline=None)
@given(UNSAFE_NAMES)
def test_an_unsafe_name_is_one_s016_problem_shown_escaped(name):
    """Any joint name: an S016 problem exactly when it holds a control (XML 1.0 has tab,
    newline and CR of C0), DEL, C1, U+2028, a bidi or an invisible character (a
    zero-width space, BOM, soft hyphen, word joiner; not the joiner U+200D that scripts
    need), naming the joint with the name escaped (one line, nothing raw)."""
    referenced = "".join(f"&#{ord(c)};" for c in name)  # raw tabs, newlines: normalised
    root = parse(robot(LINK.format("a") + LINK.format("b")
                       + joint(referenced, "a", "b")))
    found = name_problems(root, "x.urdf")
    assert root.find("joint").get("name") == name
    if name.strip("aéτ \u200d") == "" and "\t" not in name:
        assert found == []
        return
    (problem,) = found
    assert problem.rule == "S016" and problem.subject == name and not problem.fatal
    assert f"joint '{inline(name)}'" in problem.detail
    assert inline(problem.detail) == problem.detail  # nothing left to escape
