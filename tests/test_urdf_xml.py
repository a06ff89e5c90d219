"""Reading URDF text: hostile XML is refused, structural problems carry file and line."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.errors import URDFError
from robodyn.urdf_xml import parse_xml, structure_problems

LINK = '<link name="{0}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" ' \
       'iyy="1" iyz="0" izz="1"/></inertial></link>'


def robot(body: str, name: str = "r") -> bytes:
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}\n</robot>\n'.encode()


def joint(name: str, parent: str, child: str, kind: str = "revolute", extra: str = "") -> str:
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
            f'{extra}</joint>')


def problems(data: bytes) -> list[str]:
    return [str(p) for p in structure_problems(parse_xml(data, "x.urdf"), "x.urdf")]


def test_external_entity_is_refused_without_reading_the_file(tmp_path):
    """An external entity pointing at a local file is refused; its contents never appear."""
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-CONTENTS")
    data = (f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>'
            '<robot name="r"><link name="&x;"/></robot>').encode()
    with pytest.raises(URDFError) as caught:
        parse_xml(data, "evil.urdf")
    assert "TOP-SECRET" not in str(caught.value)
    assert "evil.urdf" in str(caught.value)


def test_entity_expansion_bomb_is_refused_quickly():
    """A billion-laughs document is refused in well under a second, unexpanded."""
    entities = '<!ENTITY a0 "lol">' + "".join(
        f'<!ENTITY a{i} "{f"&a{i - 1};" * 10}">' for i in range(1, 10))
    data = (f'<?xml version="1.0"?><!DOCTYPE robot [{entities}]>'
            '<robot name="r"><link name="&a9;"/></robot>').encode()
    start = time.perf_counter()
    with pytest.raises(URDFError, match="DTD or entities"):
        parse_xml(data, "bomb.urdf")
    assert time.perf_counter() - start < 1.0


def test_malformed_xml_names_the_line():
    """Broken XML is an error with the file and line lxml reports."""
    mismatch = r"x\.urdf:4: malformed XML: Opening and ending tag mismatch: link line 3"
    with pytest.raises(URDFError, match=mismatch):
        parse_xml(b'<?xml version="1.0"?>\n<robot name="r">\n<link name="a">\n</robot>', "x.urdf")


def test_root_must_be_robot():
    """A document whose root is not <robot> is refused."""
    with pytest.raises(URDFError, match="root element is <sdf>"):
        parse_xml(b"<sdf/>", "x.urdf")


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
    ('<link name="a"><inertial><mass value="nan"/></inertial></link>', "'nan' is not finite"),
    ('<link name="a"><inertial><mass value="1e300"/></inertial></link>',
     "1e300 exceeds 1e+12 in magnitude"),
    ('<link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/>'
     '</inertial></link>', "<inertia> lacks the attribute 'ixy'"),
    ('<link name="a"><inertial><origin xyz="0 0"/><mass value="1"/></inertial></link>',
     "expected 3 numbers"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<axis xyz="1 0 x"/>'),
     "joint 'j': <axis xyz=\"1 0 x\">: 'x' is not a number"),
    (LINK.format("a") + LINK.format("b") + joint("j", "a", "b", extra='<axis xyz="0 0 0"/>'),
     "joint 'j': <axis xyz=\"0 0 0\"> has zero length"),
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
    (problem,) = structure_problems(parse_xml(data, "x.urdf"), "x.urdf")
    assert problem.line == 7 and str(problem).startswith("x.urdf:7:")


def test_valid_robot_has_no_problems():
    """A well-formed two-link robot passes."""
    assert problems(robot(LINK.format("a") + LINK.format("b") + joint("j", "a", "b"))) == []


def test_robot_without_name_is_a_problem():
    """<robot> needs a name (urdfdom, and so Pinocchio, refuse it otherwise)."""
    assert any("no name" in p for p in problems(robot(LINK.format("a"), name="")))


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=400))
def test_arbitrary_bytes_never_raise_anything_but_urdf_error(data):
    """Any bytes at all either parse or raise URDFError: never another exception."""
    try:
        root = parse_xml(data, "fuzz.urdf")
    except URDFError:
        return
    structure_problems(root, "fuzz.urdf")


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=30))
def test_any_attribute_text_gives_a_clear_problem_or_none(value):
    """Whatever text stands in a numeric attribute, the check names it or accepts it."""
    escaped = value.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;")
    data = robot(f'<link name="a"><inertial><mass value="{escaped}"/>'
                 '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>')
    try:
        root = parse_xml(data, "x.urdf")
    except URDFError:
        return
    found = structure_problems(root, "x.urdf")
    try:
        accepted = len(value.split()) == 1 and abs(float(value)) <= 1e12
    except ValueError:
        accepted = False
    assert (found == []) == accepted


def test_huge_robots_are_refused_quickly():
    """More links than any robot has is refused before Pinocchio sees the file."""
    body = "".join(LINK.format(f"l{i}") for i in range(2001))
    start = time.perf_counter()
    (problem,) = structure_problems(parse_xml(robot(body), "x.urdf"), "x.urdf")
    assert "2001 links; robodyn reads at most 2000" in str(problem)
    assert time.perf_counter() - start < 5.0
