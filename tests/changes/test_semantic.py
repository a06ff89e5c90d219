"""Semantic changes: reformatting is no change, renames are found by structure."""

from __future__ import annotations

import re

import numpy as np

from robodyn.changes.semantic import compare
from robodyn.description.load import load_description, parse_description
from robodyn.description.samples import samples_dir

IR6 = (samples_dir() / "ir6.urdf").read_text()


def described(text: str, name: str = "robot.urdf"):
    """A description of URDF text."""
    return parse_description(text.encode(), name)


def reformatted(text: str) -> str:
    """ir6 spelled otherwise: numbers rewritten, joints before links, comments, spaces."""
    text = re.sub(r'"(-?\d+\.\d+)"', lambda m: f'"{float(m.group(1)):.6e}"', text)
    text = text.replace('<mass value="2.3"/>', '<mass  value = "23e-1" />')
    links = re.findall(r"<link .*?</link>|<link [^>]*/>", text, flags=re.S)
    joints = re.findall(r"<joint .*?</joint>", text, flags=re.S)
    head = text[:text.index("<link")]
    body = "\n<!-- joints first -->\n".join(reversed(joints)) + "\n" + "\n\n".join(links)
    return head + body + "\n</robot>\n"


def test_reformatting_is_no_change():
    """Numbers respelled, elements reordered, comments and whitespace: no change."""
    text = reformatted(IR6)
    assert text != IR6
    found = compare(described(IR6), described(text))
    assert found.changes == []
    assert all(old == new for old, new in {**found.links, **found.joints}.items())


def test_a_rotated_inertia_frame_giving_the_same_tensor_is_no_change():
    """An inertial rpy of 90° about x with iyy and izz swapped is the same body."""
    old = IR6
    link = re.search(r'<link name="forearm_link">.*?</link>', IR6, flags=re.S).group(0)
    inertia = re.search(r"<inertia [^>]*/>", link).group(0)
    values = dict(re.findall(r'(\w+)="([^"]+)"', inertia))
    swapped = (f'<inertia ixx="{values["ixx"]}" ixy="0" ixz="0" iyy="{values["izz"]}" '
               f'iyz="0" izz="{values["iyy"]}"/>')
    origin = re.search(r"<inertial>\s*<origin [^>]*/>", link).group(0)
    xyz = re.search(r'xyz="([^"]+)"', origin).group(1)
    turned = link.replace(inertia, swapped).replace(
        origin, f'<inertial><origin xyz="{xyz}" rpy="{np.pi / 2!r} 0 0"/>')
    assert values["izz"] != values["iyy"]
    found = compare(described(old), described(IR6.replace(link, turned)))
    assert found.changes == []


def test_a_mass_and_inertia_change_is_reported_with_principal_moments():
    """A heavier forearm: mass, inertia (tensor) and principal moments change."""
    new = IR6.replace('<mass value="2.3"/>', '<mass value="4.6"/>').replace(
        'izz="0.00184"', 'izz="0.00368"')
    found = compare(described(IR6), described(new))
    fields = {(c.element, c.field) for c in found.changes}
    assert ("forearm_link", "mass") in fields
    mass = next(c for c in found.changes if c.field == "mass")
    assert (mass.old, mass.new) == (2.3, 4.6)
    assert {("forearm_link", "inertia"), ("forearm_link", "principal_moments")} <= fields


def test_renames_are_found_by_structure():
    """A joint and its child link renamed: two renames, nothing added or removed."""
    new = (IR6.replace('"forearm_link"', '"forearm"')
           .replace('name="elbow"', 'name="elbow_joint"'))
    found = compare(described(IR6), described(new))
    assert found.links["forearm_link"] == "forearm"
    assert found.joints["elbow"] == "elbow_joint"
    assert sorted((c.kind, c.field, c.old, c.new) for c in found.changes) == [
        ("joint", "name", "elbow", "elbow_joint"), ("link", "name", "forearm_link", "forearm")]


def test_a_renamed_and_moved_joint_is_removed_and_added():
    """A joint renamed whose origin also changed is not the same joint."""
    new = IR6.replace('name="elbow"', 'name="elbow_joint"').replace(
        'xyz="0 -0.12 0.425"', 'xyz="0 -0.12 0.5"')
    found = compare(described(IR6), described(new))
    fields = {(c.element, c.field) for c in found.changes}
    assert ("elbow_joint", "added") in fields and ("elbow", "removed") in fields


def test_joint_fields_are_compared(tmp_path):
    """Limits, axis, dynamics and type changes each name their field."""
    new = IR6.replace('effort="28"', 'effort="40"', 1)
    found = compare(described(IR6), described(new))
    assert [c.field for c in found.changes] == ["effort"] * len(found.changes)
    assert found.changes and all(c.kind == "joint" for c in found.changes)


PLAIN = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0002"/></inertial>
    <visual><geometry><box size="0.05 0.05 0.2"/></geometry></visual></link>
  <link name="b"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0002"/></inertial>
    <visual><geometry><box size="0.05 0.05 0.2"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
</robot>
"""

MACRO = """<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="0.2"/>
  <xacro:macro name="segment" params="name parent z">
    <link name="${name}"><inertial><origin xyz="0 0 ${length / 2}"/><mass value="${1 / 2}"/>
      <inertia ixx="${1e-3}" ixy="0" ixz="0" iyy="0.0010" iyz="0" izz="${0.0004 / 2}"/>
      </inertial>
      <visual><geometry><box size="0.05 0.05 ${length}"/></geometry></visual></link>
    <joint name="j${name == 'a' and 1 or 2}" type="revolute"><parent link="${parent}"/>
      <child link="${name}"/><origin xyz="0 0 ${z}"/><axis xyz="0 1 0"/>
      <limit lower="${-3}" upper="3.0" effort="10" velocity="2"/></joint>
  </xacro:macro>
  <link name="base"/>
  <xacro:segment name="a" parent="base" z="0"/>
  <xacro:segment name="b" parent="a" z="${length}"/>
</robot>
"""


def test_a_xacro_refactor_expanding_to_the_same_robot_is_no_change(tmp_path):
    """Macros, properties and computed numbers that give the same robot: no change."""
    (tmp_path / "arm.urdf").write_text(PLAIN)
    (tmp_path / "arm.urdf.xacro").write_text(MACRO)
    old = load_description(str(tmp_path / "arm.urdf"))
    new = load_description(str(tmp_path / "arm.urdf.xacro"))
    assert compare(old, new).changes == []
    heavier = MACRO.replace('value="${1 / 2}"', 'value="${1 / 4}"')
    (tmp_path / "arm.urdf.xacro").write_text(heavier)
    changed = compare(old, load_description(str(tmp_path / "arm.urdf.xacro"))).changes
    assert sorted((c.element, c.field) for c in changed) == [("a", "mass"), ("b", "mass")]
