"""The model section: totals, links and joints of the check's inventory, against the
two-link arm's closed forms (masses, centres of mass, box densities) and an inline URDF
with a prismatic and a mimic joint."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_file_result
from robodyn.findings import FileResult, Finding, Severity
from robodyn.reports.blocks import Facts, Paragraph, Table
from robodyn.reports.model import model_section
from robodyn.reports.record import RobotReport

OPTIONS = CheckOptions(collect=True, samples=4, duration=0.05)

SLIDER = """<robot name="slider">
  <link name="base"/>
  <link name="carriage"><inertial><mass value="2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="finger"><inertial><mass value="0.1"/>
    <inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="rail" type="prismatic"><parent link="base"/><child link="carriage"/>
    <axis xyz="1 0 0"/><limit lower="-0.25" upper="0.5" effort="120" velocity="0.75"/>
    <dynamics damping="3" friction="1.5"/></joint>
  <joint name="grip" type="prismatic"><parent link="carriage"/><child link="finger"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="rail" multiplier="0.5" offset="-0.01"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def arm() -> RobotReport:
    """The two-link arm's report (its check with the inventory collected)."""
    return RobotReport(check_file_result("two_link_arm", OPTIONS), OPTIONS)


def _blocks(report: RobotReport) -> tuple[Facts, Table, Table]:
    facts, links, joints, *_ = model_section(report).blocks
    assert isinstance(facts, Facts) and isinstance(links, Table) and isinstance(joints, Table)
    return facts, links, joints


def test_totals_are_the_arms_masses_and_centres(arm):
    """6.5 kg of which 1.5 kg moves (1 kg at 1 m, 0.5 kg at 1.8 m at q = 0): the moving
    mass's centre at 1.9/1.5 m, the whole robot's at 1.9/6.5 m along x."""
    facts = dict(_blocks(arm)[0].items)
    assert facts["links"] == "4 (3 moving, 1 welded to the world)"
    assert facts["joints"] == "3 (2 moving)"
    assert facts["mass"] == "6.5 kg, of which 1.5 kg moves"
    assert facts["centre of the moving mass"] == f"({1.9 / 1.5:.4g} 0 0) m"
    assert facts["centre of mass"].startswith(f"({1.9 / 6.5:.4g} 0 0) m in the world frame")
    assert facts["reference pose"].endswith("q = (0, 0)")


def test_link_rows_give_mass_com_moments_and_box_density(arm):
    """link1: 1 kg at (1, 0, 0), moments 0.001, and the density of the cube with those
    moments (I = m s²/6); the massless tip says it has no <inertial>."""
    rows = {row[0]: row for row in _blocks(arm)[1].rows}
    side = np.sqrt(6 * 0.001 / 1.0)
    assert rows["link1"][1:6] == ["1", "1 0 0", "0.001 0.001 0.001",
                                  f"{1.0 / side**3:.3g}", "moving"]
    assert rows["base"][5] == "welded"
    assert rows["tip"][1:5] == ["—"] * 4 and rows["tip"][6] == "no <inertial>"


def test_joint_rows_in_si_fixed_ones_dashed(arm):
    """A revolute joint's limits in rad, N·m and rad/s; a fixed joint has only its
    type and its parent → child."""
    rows = {row[0]: row for row in _blocks(arm)[2].rows}
    assert rows["shoulder"][1:8] == ["revolute", "0 -1 0", "-3.142 rad", "3.142 rad",
                                     "50 N·m", "3 rad/s", "0"]
    assert rows["tip_joint"][2:10] == ["—"] * 8
    assert rows["tip_joint"][10] == "link2 → tip"


def test_prismatic_units_mimic_and_armature(tmp_path):
    """A prismatic joint in m, N and m/s with its damping and friction; a mimic joint
    names its leader, multiplier and offset; the armature column and note come from
    --rotors values."""
    path = tmp_path / "slider.urdf"
    path.write_text(SLIDER)
    report = RobotReport(check_file_result(str(path), OPTIONS), OPTIONS,
                         armature={"rail": 0.125})
    blocks = model_section(report).blocks
    rows = {row[0]: row for row in blocks[2].rows}  # type: ignore[union-attr]
    assert rows["rail"][1:10] == ["prismatic", "1 0 0", "-0.25 m", "0.5 m", "120 N",
                                  "0.75 m/s", "3", "1.5", "0.125"]
    assert rows["grip"][1] == "prismatic (mimics rail: ×0.5 -0.01)"
    assert rows["grip"][9] == "0"
    assert isinstance(blocks[-1], Paragraph) and blocks[-1].kind == "note"
    assert "--rotors" in blocks[-1].text


def test_findings_flag_their_links_and_joints(arm):
    """A finding's rule codes, each once, appear on its element's row, which is
    flagged; other rows are not."""
    findings = [Finding("a", rule, Severity.WARNING, subject, "m") for rule, subject in
                (("I003", "link1"), ("I001", "link1"), ("I003", "link1"), ("L001", "elbow"))]
    report = replace(arm, result=replace(arm.result, findings=findings))
    _, links, joints = _blocks(report)
    link_rows = {row[0]: (row[6], cls) for row, cls in zip(links.rows, links.row_classes,
                                                           strict=True)}
    assert link_rows["link1"] == ("I003 I001", "flagged") and link_rows["link2"] == ("", "")
    joint_rows = {row[0]: (row[11], cls) for row, cls in zip(joints.rows, joints.row_classes,
                                                             strict=True)}
    assert joint_rows["elbow"] == ("L001", "flagged") and joint_rows["shoulder"] == ("", "")


def test_an_unread_file_has_a_note_only():
    """No inventory (the file did not read as a robot): one note, no tables."""
    (note,) = model_section(RobotReport(FileResult("x.urdf", []), OPTIONS)).blocks
    assert isinstance(note, Paragraph) and note.kind == "note" and "findings" in note.text
