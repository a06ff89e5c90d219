"""One planted defect, one finding: on an arm written in another style than robots/.

tests/data/stranger_arm.urdf has box links with visual shapes only, inertial origins at
the link centres and a prismatic gripper. Each case plants one defect and lists every
finding expected: the defect at its element, and at most the mass matrix's verdict.
"""

from __future__ import annotations

import pytest

from check_support import findings
from support import DATA

ARM = DATA / "stranger_arm.urdf"
L2 = ('<mass value="2.0"/><inertia ixx="0.0214833" ixy="0" ixz="0" iyy="0.0214833" iyz="0" '
      'izz="0.00213333"/>')
L3 = ('<mass value="0.8"/><inertia ixx="0.00174" ixy="0" ixz="0" iyy="0.00174" iyz="0" '
      'izz="0.00048"/>')
FINGER = ('<inertial><origin xyz="0 0 0.03"/><mass value="0.1"/><inertia ixx="3.33333e-05" '
          'ixy="0" ixz="0" iyy="3.33333e-05" iyz="0" izz="6.66667e-06"/></inertial>')

CASES = {
    "negative mass": ('<mass value="2.0"/>', '<mass value="-2.0"/>',
                      {("I001", "error", "l2"), ("D002", "error", "j2")}),
    "massless body": (L2, '<mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" '
                      'iyz="0" izz="0"/>', {("I001", "error", "l2")}),
    "indefinite tensor": (L2, L2.replace('ixy="0"', 'ixy="0.05"'), {("I002", "error", "l2")}),
    "triangle violation": (L2, L2.replace('izz="0.00213333"', 'izz="0.05"'),
                           {("I003", "error", "l2")}),
    "mass in grams": ('<mass value="2.0"/>', '<mass value="2000"/>',
                      {("U002", "warning", "l2")}),
    "inertia in kg·mm²": (L2, '<mass value="2.0"/><inertia ixx="21483.3" ixy="0" ixz="0" '
                          'iyy="21483.3" iyz="0" izz="2133.33"/>', {("U003", "warning", "l2")}),
    "identity placeholder": (L2, '<mass value="2.0"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" '
                             'iyz="0" izz="1"/>', {("U005", "warning", "l2")}),
    "offset in mm": ('<origin xyz="0 0 0.35"/><axis', '<origin xyz="0 0 350"/><axis',
                     {("U004", "warning", "j3")}),
    "massless gripper": (FINGER, "", {("I006", "error", "grip"), ("D002", "error", "grip")}),
    "com outside": ('<inertial><origin xyz="0 0 0.175"/>', '<inertial><origin xyz="0.5 0 '
                    '0.175"/>', {("G001", "warning", "l2")}),
    "swapped axes": (L2, '<mass value="2.0"/><inertia ixx="0.00213333" ixy="0" ixz="0" '
                     'iyy="0.0214833" iyz="0" izz="0.0214833"/>', {("G003", "warning", "l2")}),
    "copied tensor": (L3, '<mass value="0.8"/><inertia ixx="0.0214833" ixy="0" ixz="0" '
                      'iyy="0.0214833" iyz="0" izz="0.00213333"/>', {("U006", "warning", "l3")}),
    "nan": ('<mass value="2.0"/>', '<mass value="nan"/>', {("S005", "error", "l2")}),
    "text number": ('<mass value="2.0"/>', '<mass value="two"/>', {("S005", "error", "l2")}),
    "cycle": ('<child link="finger"/>', '<child link="l1"/>', {("S004", "error", "grip")}),
}


def test_the_arm_is_clean():
    """Unchanged, the arm gets no finding."""
    assert findings(str(ARM)) == []


@pytest.mark.parametrize("case", sorted(CASES))
def test_one_defect_one_finding(tmp_path, case):
    """Exactly the expected findings, each with the line of its element."""
    old, new, expected = CASES[case]
    text = ARM.read_text()
    assert old in text
    path = tmp_path / "arm.urdf"
    path.write_text(text.replace(old, new, 1))
    found = findings(str(path))
    assert {(f.rule, f.severity.label, f.subject) for f in found} == expected
    assert all(f.line is not None for f in found)
