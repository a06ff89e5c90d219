"""`joint_table` (calc/joint_listing.py), what `robodyn joints` prints: each column
against the URDF's XML (lxml) and the order against Pinocchio's own parse, the
units of revolute and prismatic joints, and the notes on order and mimic joints."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

from robodyn.calc.joint_listing import joint_table
from robodyn.calc.loading import load

from support import sample

TREE = """<robot name="tree">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><mass value="0.1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="z1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="2" effort="30" velocity="4"/></joint>
  <joint name="a1" type="continuous"><parent link="base"/><child link="l3"/>
    <origin xyz="0 0.5 0"/><axis xyz="0 1 0"/></joint>
  <joint name="z2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" effort="100" velocity="0.5"/></joint>
  <joint name="m" type="revolute"><parent link="l3"/><child link="l4"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="5" velocity="1"/>
    <mimic joint="z1" multiplier="2" offset="0.1"/></joint>
</robot>
"""


@pytest.fixture
def tree(tmp_path):  # type: ignore[no-untyped-def]
    """A branched robot written z1, a1, z2 (Pinocchio: a1, z1, z2), with a continuous
    joint without limits, a prismatic joint and a mimic joint following z1."""
    path = tmp_path / "tree.urdf"
    path.write_text(TREE)
    return load(str(path))


def test_columns_are_the_urdfs_joints_in_file_order():
    """ir6: rows are its moving joints in file order; type, limits, parent and child
    are those its XML gives (read with lxml; a continuous joint's position limits NaN)."""
    result = joint_table(load("ir6"))
    theirs = {j.get("name"): j for j in etree.parse(str(sample("ir6"))).iterfind("joint")
              if j.get("type") != "fixed"}
    names = list(theirs)
    assert result.command == "joints" and result.robot == "ir6"
    assert result.joints == names
    text = {c.key: c.text for c in result.columns if c.text is not None}
    assert list(text["type"]) == [theirs[n].get("type") for n in names]
    assert list(text["parent"]) == [theirs[n].find("parent").get("link") for n in names]
    assert list(text["child"]) == [theirs[n].find("child").get("link") for n in names]
    for key in ("lower", "upper", "effort", "velocity"):
        expected = [float(theirs[n].find("limit").get(key, "nan")) for n in names]
        np.testing.assert_allclose(result[key], expected, rtol=1e-12, err_msg=key)
    assert np.isnan(result["lower"][-1]) and np.isnan(result["upper"][-1])  # wrist_3


def test_units_follow_each_joints_kind():
    """scara's prismatic quill has limits in m, effort in N and speed in m/s; its
    revolute joints rad, N·m and rad/s."""
    result = joint_table(load("scara"))
    prismatic = [t == "prismatic" for t in result.columns[0].text or ()]
    assert prismatic == [False, False, True, False]
    units = result.units
    for key, (moving, turning) in {"lower": ("m", "rad"), "upper": ("m", "rad"),
                                   "effort": ("N", "N*m"),
                                   "velocity": ("m/s", "rad/s")}.items():
        assert units[key] == [moving if p else turning for p in prismatic], key


def test_missing_limits_are_nan_and_mimic_joints_get_no_row(tree):
    """The continuous a1 (no <limit>) has NaN limits, effort and speed; the mimic joint m
    is no row of its own: the rows are z1, a1, z2."""
    result = joint_table(tree)
    assert result.joints == ["z1", "a1", "z2"]
    for key in ("lower", "upper", "effort", "velocity"):
        assert np.isnan(result[key][1]), key
    np.testing.assert_array_equal(result["lower"][[0, 2]], [-1.0, 0.0])
    np.testing.assert_array_equal(result["effort"][[0, 2]], [30.0, 100.0])
    assert result.units["lower"] == ["rad", "rad", "m"]


def test_pinocchio_index_is_pinocchios_own_order(tree):
    """The Pinocchio # column is each joint's place among the user's joints in the
    model Pinocchio's URDF parser builds itself; the order note says they differ."""
    result = joint_table(tree)
    theirs = [n for n in pin.buildModelFromXML(TREE).names[1:] if n != "m"]
    assert theirs != result.joints  # the case the column is for
    np.testing.assert_array_equal(result["pinocchio_index"],
                                  [theirs.index(n) for n in result.joints])
    assert any("Pinocchio orders these joints differently" in n for n in result.notes)


def test_notes_say_how_vectors_are_given_and_who_follows_whom(tree):
    """The first note says vectors follow this order; a mimic joint's note gives its
    law; a robot in Pinocchio's order (ir6) gets no order note and no mimic note."""
    notes = joint_table(tree).notes
    assert notes[0].startswith("every vector takes one value per joint in this order")
    assert "joint 'm' follows 'z1': q = 2·q_z1 + 0.1" in notes
    plain = joint_table(load("ir6"))
    assert len(plain.notes) == 1
    np.testing.assert_array_equal(plain["pinocchio_index"], np.arange(6))
    assert plain.inputs == {"robot": "ir6"}
