"""cli/joints.py: `robodyn joints` against independent readings of the same URDF (the
standard library's XML parser for order, types, limits and links; Pinocchio's velocity
indices) and an inline robot with a mimic joint and a prismatic one, read back from JSON
and CSV."""

from __future__ import annotations

import csv
import io
import json
from xml.etree import ElementTree

import pinocchio as pin
from click.testing import CliRunner

from robodyn.cli import cli

from support import sample

MIMIC = """<robot name="g"><link name="base"/><link name="a"/><link name="b"/><link name="c"/>
<joint name="drive" type="revolute"><parent link="base"/><child link="a"/>
  <axis xyz="0 0 1"/><limit effort="5" velocity="2" lower="-1" upper="1"/></joint>
<joint name="follower" type="revolute"><parent link="a"/><child link="b"/>
  <axis xyz="0 0 1"/><limit effort="5" velocity="2" lower="-2" upper="2"/>
  <mimic joint="drive" multiplier="2" offset="0.1"/></joint>
<joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
  <axis xyz="1 0 0"/><limit effort="50" velocity="0.5" lower="0" upper="0.2"/></joint>
</robot>"""


def _joints(*args: str) -> dict:  # type: ignore[type-arg]
    result = CliRunner().invoke(cli, ["joints", *args, "--format", "json"],
                                catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_the_table_is_the_urdfs_movable_joints_in_file_order():
    """ir6: the movable joints as the XML has them, in the file's order, with their
    types, limits (none for the continuous wrist_3), effort, velocity and links."""
    movable = [j for j in ElementTree.parse(sample("ir6")).getroot().iter("joint")
               if j.get("type") != "fixed"]
    limit = [j.find("limit") for j in movable]
    got = _joints("ir6")
    assert got["joints"] == [j.get("name") for j in movable]
    assert got["type"] == [j.get("type") for j in movable]
    assert got["parent"] == [j.find("parent").get("link") for j in movable]
    assert got["child"] == [j.find("child").get("link") for j in movable]
    assert got["effort"] == [float(x.get("effort")) for x in limit]
    assert got["velocity"] == [float(x.get("velocity")) for x in limit]
    for i, joint in enumerate(movable):
        if joint.get("type") == "continuous":
            assert got["lower"][i] is None and got["upper"][i] is None
        else:
            assert (got["lower"][i], got["upper"][i]) == (float(limit[i].get("lower")),
                                                          float(limit[i].get("upper")))


def test_pinocchio_indices_are_the_velocity_indices():
    """Each joint's Pinocchio # is its index in Pinocchio's velocity vector."""
    model = pin.buildModelFromUrdf(str(sample("ir6")))
    got = _joints("ir6")
    assert got["pinocchio_index"] == [model.joints[model.getJointId(name)].idx_v
                                      for name in got["joints"]]
    # indices are JSON integers (0, not 0.0): a Python user indexes with them
    assert all(type(i) is int for i in got["pinocchio_index"])


def test_mimic_joints_take_no_value_and_prismatic_ones_are_in_metres(tmp_path):
    """The follower is left out of the order (a note says what it follows and how); the
    slide's limits are in m, its effort in N."""
    path = tmp_path / "g.urdf"
    path.write_text(MIMIC)
    got = _joints(str(path))
    assert got["joints"] == ["drive", "slide"]
    assert got["units"]["lower"] == ["rad", "m"] and got["units"]["effort"] == ["N*m", "N"]
    assert (got["lower"], got["upper"]) == ([-1.0, 0.0], [1.0, 0.2])
    assert "joint 'follower' follows 'drive': q = 2·q_drive + 0.1" in got["notes"]


def test_the_output_format_follows_the_suffix(tmp_path):
    """-o joints.csv writes CSV (read by the csv module): one row per joint, in order."""
    path = tmp_path / "g.urdf"
    path.write_text(MIMIC)
    result = CliRunner().invoke(cli, ["joints", str(path), "-o", "joints.csv"])
    assert result.exit_code == 0 and result.stdout == ""
    rows = list(csv.DictReader(io.StringIO((tmp_path / "joints.csv").read_text())))
    assert [(r["joint"], r["type"], r["child"]) for r in rows] == [
        ("drive", "revolute", "a"), ("slide", "prismatic", "c")]
    assert float(rows[1]["upper"]) == 0.2 and rows[1]["upper_unit"] == "m"


def test_an_unknown_robot_is_one_error_line():
    """A name that is neither a file nor a bundled robot: exit 3 listing the robots."""
    result = CliRunner().invoke(cli, ["joints", "nosuch"])
    assert result.exit_code == 3 and result.stderr.strip() == (
        "Error: ROBOT: no file or bundled robot named 'nosuch' (hint: the names are ir6, "
        "pendulum, quadruped, scara, two_link_arm)")


def test_a_broken_urdf_is_one_error_line_naming_it(tmp_path):
    """A file that is not XML: exit 3, one `Error:` line naming the file."""
    path = tmp_path / "broken.urdf"
    path.write_text("<robot")
    result = CliRunner().invoke(cli, ["joints", str(path)])
    assert result.exit_code == 3
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("Error: ") and "broken.urdf" in line


OWN_FLOATING = """<robot name="own"><link name="world"/>
<joint name="free" type="floating"><parent link="world"/><child link="trunk"/></joint>
<link name="trunk"><inertial><mass value="2"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="swing" type="revolute"><parent link="trunk"/><child link="arm"/>
  <axis xyz="0 1 0"/><limit effort="10" velocity="1" lower="-1" upper="1"/></joint>
<link name="arm"><inertial><mass value="1"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"""


def test_a_urdf_rooted_on_a_floating_joint_is_listed_with_base_floating(tmp_path):
    """A URDF whose root joint is floating: `joints --base floating` lists its one user
    joint (Pinocchio's model of the file has it and the floating joint, which is no user
    joint); without --base it is refused, and the hint's --base floating is an option of
    joints (it was not: the hint led nowhere)."""
    path = tmp_path / "own.urdf"
    path.write_text(OWN_FLOATING)
    model = pin.buildModelFromUrdf(str(path))
    assert list(model.names) == ["universe", "free", "swing"]
    got = _joints(str(path), "--base", "floating")
    assert got["joints"] == ["swing"] and got["type"] == ["revolute"]
    refused = CliRunner().invoke(cli, ["joints", str(path)])
    assert refused.exit_code == 3 and "give --base floating" in refused.stderr
