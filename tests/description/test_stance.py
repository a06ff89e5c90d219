"""Named stances read from SRDF files written here: the values as written, the first
stance by default, the floating base's 7 numbers, and one-line errors naming file, line,
stance and joint."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robodyn.description.stance import read_stance
from robodyn.errors import InputError, NameNotFound

SRDF = """<?xml version="1.0"?>
<robot name="biped">
  <group name="all"/>
  <group_state name="standing" group="all">
    <joint name="root_joint" value="0.1 -0.2 0.85 0 0 0.3826834 0.9238795"/>
    <joint name="knee" value="0.5"/>
    <joint name="slide" value="-0.02"/>
  </group_state>
  <group_state name="crouching" group="all">
    <joint name="knee" value="1.25"/>
  </group_state>
</robot>
"""


def _srdf(tmp_path: Path, text: str = SRDF) -> str:
    path = tmp_path / "biped.srdf"
    path.write_text(text)
    return str(path)


def test_the_first_stance_is_the_default(tmp_path):
    """Without a name the first <group_state> is read: its joint values and the
    floating base's pose x y z qx qy qz qw, exactly as written."""
    stance = read_stance(_srdf(tmp_path))
    assert stance.name == "standing"
    assert stance.joints == {"knee": 0.5, "slide": -0.02}
    np.testing.assert_array_equal(stance.base,
                                  [0.1, -0.2, 0.85, 0, 0, 0.3826834, 0.9238795])


def test_a_named_stance_without_root_joint_has_no_base(tmp_path):
    """'crouching' names no root_joint: its base is None, its knee 1.25 rad."""
    stance = read_stance(_srdf(tmp_path), "crouching")
    assert (stance.name, stance.joints, stance.base) == ("crouching", {"knee": 1.25}, None)


def test_an_unknown_stance_lists_the_stances(tmp_path):
    """A misspelt stance is a NameNotFound naming the file and suggesting the close name."""
    path = _srdf(tmp_path)
    with pytest.raises(NameNotFound) as info:
        read_stance(path, "standng")
    assert info.value.message == f"{path}: --stance: no stance named 'standng'"
    assert info.value.names == ["standing", "crouching"]
    assert "did you mean 'standing'?" in str(info.value)


def test_an_srdf_without_group_state_is_refused(tmp_path):
    """A file naming no <group_state> says so."""
    path = _srdf(tmp_path, '<robot name="r"><group name="all"/></robot>')
    with pytest.raises(InputError, match=r"biped\.srdf: the SRDF names no stance "
                                         r"\(<group_state>\)"):
        read_stance(path)


@pytest.mark.parametrize("value", ["", "half", "0.5 rad"])
def test_a_value_that_is_not_a_number_names_its_line(tmp_path, value):
    """A joint value that is missing or not numbers: the file:line of that <joint>, the
    joint and the stance."""
    text = SRDF.replace('name="slide" value="-0.02"', f'name="slide" value="{value}"')
    path = _srdf(tmp_path, text)
    line = 1 + text.splitlines().index(next(s for s in text.splitlines() if '"slide"' in s))
    with pytest.raises(InputError) as info:
        read_stance(path)
    assert str(info.value) == (f"{path}:{line}: joint 'slide' of stance 'standing' has no "
                               "numeric value")


def test_root_joint_takes_seven_values(tmp_path):
    """A root_joint with 6 numbers (rpy instead of a quaternion) is refused, naming the
    order expected."""
    text = SRDF.replace("0 0 0.3826834 0.9238795", "0 0 0.78")
    with pytest.raises(InputError, match=r"biped\.srdf:5: root_joint takes 7 values "
                                         r"\(x y z qx qy qz qw\)"):
        read_stance(_srdf(tmp_path, text))


def test_unreadable_files_are_input_errors(tmp_path):
    """A missing file and malformed XML are InputErrors naming the file."""
    with pytest.raises(InputError, match=r"nothing\.srdf"):
        read_stance(str(tmp_path / "nothing.srdf"))
    with pytest.raises(InputError, match=r"biped\.srdf"):
        read_stance(_srdf(tmp_path, "<robot><group_state name='a'></robot>"))


def test_the_srdf_floating_virtual_joint_is_the_base_whatever_its_name(tmp_path):
    """An SRDF whose `<virtual_joint type="floating">` is named `floating_base` (not
    Pinocchio's `root_joint`) gives that joint's 7 values as the base pose, read as
    x y z qx qy qz qw, never as a joint of the robot; a planar virtual joint is not a
    floating base, and its entry stays a joint value."""
    text = SRDF.replace('<group name="all"/>', '<group name="all"/><virtual_joint '
                        'name="floating_base" type="floating" parent_frame="world" '
                        'child_link="pelvis"/>').replace('name="root_joint"',
                                                         'name="floating_base"')
    stance = read_stance(_srdf(tmp_path, text))
    np.testing.assert_array_equal(stance.base,
                                  [0.1, -0.2, 0.85, 0, 0, 0.3826834, 0.9238795])
    assert stance.joints == {"knee": 0.5, "slide": -0.02}
    planar = text.replace('type="floating"', 'type="planar"').replace(
        "0.1 -0.2 0.85 0 0 0.3826834 0.9238795", "0.5")
    stance = read_stance(_srdf(tmp_path, planar))
    assert stance.base is None and stance.joints["floating_base"] == 0.5


@pytest.mark.parametrize("quaternion, length", [("0 0 0 0", "0"), ("0 0 0 2", "2")])
def test_a_root_quaternion_far_from_unit_length_names_the_srdf(tmp_path, quaternion, length):
    """A base quaternion of length 0 or 2 is no rotation: the error names the SRDF's
    file:line, the joint and the stance (it named --base-pose, which was not given)."""
    text = SRDF.replace("0 0 0.3826834 0.9238795", quaternion)
    path = _srdf(tmp_path, text)
    with pytest.raises(InputError) as info:
        read_stance(path)
    assert str(info.value).startswith(
        f"{path}:5: root_joint of stance 'standing': the quaternion "
        f"({quaternion.replace(' ', ', ')}) has length {length}, not 1")
