"""`Target`, what every check is given: its findings (severity, flagging, location), the
rule selection, and the tree facts, against a small robot whose answers are read off its
URDF by hand; joint order and gravity against Pinocchio's own model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robodyn.checks.context import Target
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.description.load import parse_description
from robodyn.findings import Severity
from robodyn.model import STANDARD_GRAVITY, build_model

_I = '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>'
#: base ─weld(fixed)→ plate ─z_joint(revolute)→ zarm ─tool_weld(fixed)→ tool ─tip_weld→ tip
#: base ─a_joint(prismatic)→ aleg. Pinocchio orders a_joint before z_joint (depth-first,
#: children by name), the file the other way round.
TREE = f"""<robot name="tree">
  <link name="base"><inertial><mass value="2"/>{_I}</inertial></link>
  <link name="plate"><inertial><mass value="0.5"/>{_I}</inertial></link>
  <link name="zarm"><inertial><origin xyz="0 0 0.2"/><mass value="1"/>{_I}</inertial></link>
  <link name="tool"><inertial><mass value="-0.3"/>{_I}</inertial></link>
  <link name="tip"/>
  <link name="aleg"><inertial><mass value="1"/>{_I}</inertial></link>
  <joint name="weld" type="fixed"><parent link="base"/><child link="plate"/></joint>
  <joint name="z_joint" type="revolute"><parent link="plate"/><child link="zarm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
  <joint name="tool_weld" type="fixed"><parent link="zarm"/><child link="tool"/></joint>
  <joint name="tip_weld" type="fixed"><parent link="tool"/><child link="tip"/></joint>
  <joint name="a_joint" type="prismatic"><parent link="base"/><child link="aleg"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
</robot>"""


def _target(path: str = "tree.urdf", robot: bool = False, **options) -> Target:
    """The tree robot (its description named tree.urdf) as the file `path`."""
    description = parse_description(TREE.encode(), "tree.urdf")
    model = build_model(description, mimic=False, base=options.get("base", "fixed")) \
        if robot else None
    return Target(path, description, model, CheckOptions(**options))


def test_a_finding_takes_the_rules_severity_unless_given():
    """The rule's default severity, or the one passed; path, subject, message, hint and
    line as given; no other file for a line of the checked file itself."""
    target = _target()
    finding = target.finding("D003", "z_joint", "message", "hint", line=8)
    assert finding.severity == RULES["D003"].severity == Severity.WARNING
    assert (finding.path, finding.rule, finding.subject, finding.message, finding.hint,
            finding.line, finding.file, finding.line_kind) == (
        "tree.urdf", "D003", "z_joint", "message", "hint", 8, None, "urdf")
    assert target.finding("D003", None, "m", severity=Severity.INFO).severity == Severity.INFO
    bare = target.finding("I005", None, "m")
    assert (bare.line, bare.line_kind) == (None, "")


def test_a_line_of_a_file_other_than_the_one_named_says_which():
    """When the description was read from another name than the target's path, the
    finding names that file."""
    assert _target("robot/alias.urdf").finding("D003", None, "m", line=3).file == "tree.urdf"


@pytest.mark.parametrize("rule, flagged, invalid", [
    ("I001", True, True), ("I002", True, True), ("I003", True, True),
    ("U001", True, False), ("U006", True, False),
    ("I004", False, False), ("G002", False, False), ("D002", False, False),
])
def test_inertia_and_units_findings_mark_their_link(rule, flagged, invalid):
    """I001–I003 mark a link flagged and invalid, U001–U006 flagged only, other rules
    neither; a finding about no link marks nothing."""
    target = _target()
    target.finding(rule, "zarm", "m")
    target.finding(rule, None, "m")
    assert target.flagged == ({"zarm"} if flagged else set())
    assert target.invalid == ({"zarm"} if invalid else set())


def test_wants_follows_select_ignore_and_per_file_ignores():
    """A rule is wanted unless select leaves it out, ignore names it, or a per-file
    pattern matching the path names it."""
    assert _target().wants("D010")
    assert not _target(select=frozenset({"D001"})).wants("D010")
    assert _target(select=frozenset({"D010"})).wants("D010")
    assert not _target(select=frozenset({"D010"}), ignore=frozenset({"D010"})).wants("D010")
    ignores = {"legacy/*.urdf": frozenset({"D010"})}
    assert not _target("legacy/tree.urdf", per_file_ignores=ignores).wants("D010")
    assert _target("legacy/tree.urdf", per_file_ignores=ignores).wants("D011")
    assert _target("new/tree.urdf", per_file_ignores=ignores).wants("D010")


def test_pin_names_are_in_pinocchios_velocity_order():
    """The joint names by Pinocchio's velocity index: its own joint order, not the
    file's; a floating base adds its six coordinates first."""
    model = pin.buildModelFromXML(TREE)
    fixed = _target(robot=True)
    assert fixed.pin_names == list(model.names)[1:] == ["a_joint", "z_joint"]
    assert fixed.robot is not None and fixed.robot.names == ["z_joint", "a_joint"]
    floating = _target(robot=True, base="floating")
    assert floating.pin_names == ["base_x", "base_y", "base_z", "base_rx", "base_ry",
                                  "base_rz", "a_joint", "z_joint"]


def test_gravity_is_off_inside_the_block_and_restored_after():
    """Inside `gravity_off` Pinocchio's gravity torques vanish; afterwards they are back,
    even when the block raises."""
    target = _target(robot=True)
    assert target.robot is not None
    model, data = target.robot.model, target.robot.data
    q = pin.neutral(model)
    before = pin.computeGeneralizedGravity(model, data, q).copy()
    assert before[0] == pytest.approx(-STANDARD_GRAVITY[2] * 1.0)  # a_joint lifts aleg's 1 kg
    with target.gravity_off() as (inner, inner_data):
        assert inner is model and inner_data is data
        assert np.abs(pin.computeGeneralizedGravity(inner, inner_data, q)).max() == 0.0
    with pytest.raises(RuntimeError), target.gravity_off():
        raise RuntimeError("inside")
    np.testing.assert_array_equal(pin.computeGeneralizedGravity(model, data, q), before)


def test_welded_links_are_those_reached_from_the_root_through_fixed_joints():
    """base and plate never move; zarm, tool, tip (behind z_joint) and aleg do; with a
    floating base nothing is welded."""
    target = _target()
    assert target.welded == {"base", "plate"}
    links = {link.name: link for link in target.description.links}
    assert [name for name, link in links.items() if target.moves(link)] == [
        "zarm", "tool", "tip", "aleg"]
    assert target.where(links["plate"]) == "link welded to the world"
    assert target.where(links["tip"]) == "moving link"
    assert _target(base="floating").welded == set()


def test_tree_maps_read_the_urdf():
    """parent_joint, children, subtree, fixed_below and rigid_body give the tree as
    written."""
    target = _target()
    assert {child: joint.name for child, joint in target.parent_joint.items()} == {
        "plate": "weld", "zarm": "z_joint", "tool": "tool_weld", "tip": "tip_weld",
        "aleg": "a_joint"}
    assert target.children == {"base": ["plate", "aleg"], "plate": ["zarm"],
                               "zarm": ["tool"], "tool": ["tip"]}
    assert sorted(target.subtree("base")) == sorted(link.name for link in
                                                    target.description.links)
    assert sorted(target.subtree("zarm")) == ["tip", "tool", "zarm"]
    assert list(target.subtree("tip")) == ["tip"]
    assert {k: [j.name for j in v] for k, v in target.fixed_below.items()} == {
        "base": ["weld"], "zarm": ["tool_weld"], "tool": ["tip_weld"]}
    assert sorted(target.rigid_body("base")) == ["base", "plate"]  # not aleg: it slides
    assert sorted(target.rigid_body("zarm")) == ["tip", "tool", "zarm"]


def test_mass_is_zero_without_inertial_and_never_negative():
    """A link's mass as written; 0 for a link without <inertial> and for a negative one."""
    target = _target()
    assert target.mass("zarm") == 1.0 and target.mass("plate") == 0.5
    assert target.mass("tip") == 0.0 and target.mass("tool") == 0.0
