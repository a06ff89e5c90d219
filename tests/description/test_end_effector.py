"""Which frame is the end effector: the tool-named link, else the end of each arm's chain
(fingers aside), one per chain; several (legs, a hand's fingers) refused with the list.
Expected frames are read off the small trees written here and the bundled samples."""

from __future__ import annotations

import pytest

from robodyn.description.end_effector import end_effector, tool_candidates
from robodyn.description.load import load_description, parse_description
from robodyn.errors import InputError

_INERTIAL = ('<inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" '
             'ixy="0" ixz="0" iyz="0"/></inertial>')


def _robot(joints: list[tuple[str, str, str, str]], name: str = "r", extra: str = ""):  # type: ignore[no-untyped-def]
    """A description of the tree (joint, type, parent, child); links as the joints name
    them, each of 0.5 kg; `extra` is added inside each moving joint (a <mimic>)."""
    links = dict.fromkeys(link for _, _, parent, child in joints for link in (parent, child))
    parts = [f'<robot name="{name}">']
    parts += [f'<link name="{link}">{_INERTIAL}</link>' for link in links]
    for joint, kind, parent, child in joints:
        limit = ('<limit lower="-1" upper="1" effort="10" velocity="1"/>'
                 if kind in ("revolute", "prismatic") else "")
        mimic = extra if kind != "fixed" and joint.endswith("_m") else ""
        parts.append(f'<joint name="{joint}" type="{kind}"><parent link="{parent}"/>'
                     f'<child link="{child}"/><axis xyz="0 0 1"/>{limit}{mimic}</joint>')
    return parse_description(("".join(parts) + "</robot>").encode(), f"{name}.urdf")


def _arm(*tail: tuple[str, str, str, str]) -> list[tuple[str, str, str, str]]:
    """A two-joint arm base → l1 → l2, then `tail`."""
    return [("j1", "revolute", "base", "l1"), ("j2", "revolute", "l1", "l2"), *tail]


def test_samples_end_effectors():
    """The pendulum's bob, the two-link arm's link2 (its fixed tip adds no joint), ir6's
    and scara's tool0; the quadruped has one per leg, its four shins."""
    assert tool_candidates(load_description("pendulum")) == ["bob"]
    assert tool_candidates(load_description("two_link_arm")) == ["link2"]
    assert end_effector(load_description("ir6")) == "tool0"
    assert sorted(tool_candidates(load_description("quadruped"))) == [
        "FL_shin", "FR_shin", "HL_shin", "HR_shin"]


def test_a_tool_named_link_wins_over_the_deeper_end():
    """A fixed 'flange' halfway along the arm beats the unnamed last link."""
    description = _robot([("j1", "revolute", "base", "l1"), ("f", "fixed", "l1", "flange"),
                          ("j2", "revolute", "l1", "l2"), ("j3", "revolute", "l2", "l3")])
    assert end_effector(description) == "flange"


def test_of_several_tool_names_on_one_chain_the_most_tool_like_then_deepest():
    """On one chain, 'tcp' beats 'flange' (the order of the tool words); between two
    'ee_*' links the deeper one is kept."""
    description = _robot(_arm(("f1", "fixed", "l2", "flange"), ("f2", "fixed", "flange", "tcp")))
    assert tool_candidates(description) == ["tcp"]
    deeper = _robot(_arm(("f1", "fixed", "l2", "ee_base"), ("f2", "fixed", "ee_base", "ee_tip")))
    assert tool_candidates(deeper) == ["ee_tip"]


def test_tool_words_are_whole_words_and_a_tool_on_the_base_is_no_end():
    """'toolbox' and 'teeth' hold no tool word; a 'tool_stand' welded to the base moves
    with no joint: neither is taken, the arm's end l2 is."""
    description = _robot(_arm(("f1", "fixed", "l2", "toolbox"), ("f2", "fixed", "l2", "teeth"),
                              ("s", "fixed", "base", "tool_stand")))
    assert tool_candidates(description) == ["l2"]


def test_gripper_fingers_are_not_the_end():
    """An arm ending in a hand with a prismatic finger and its mimic twin: the hand is the
    end effector (the last arm link l2), not a finger."""
    mimic = '<mimic joint="finger_joint1"/>'
    description = _robot(_arm(("hand_joint", "fixed", "l2", "hand"),
                              ("finger_joint1", "prismatic", "hand", "left"),
                              ("twin_m", "prismatic", "hand", "right")), extra=mimic)
    assert end_effector(description) == "l2"


def test_two_arms_have_two_ends_and_no_default():
    """Two arms on one torso: both ends listed, and end_effector refuses to choose, naming
    the robot, the count, the frames and the option to use."""
    description = _robot([("a1", "revolute", "torso", "left_1"), ("a2", "revolute", "left_1",
                                                                   "left_2"),
                          ("b1", "revolute", "torso", "right_1"),
                          ("b2", "revolute", "right_1", "right_2")], name="twin")
    assert sorted(tool_candidates(description)) == ["left_2", "right_2"]
    with pytest.raises(InputError) as info:
        end_effector(description, "--frame")
    message = str(info.value)
    assert message.startswith("robot 'twin' has 2 end effectors (")
    assert "left_2" in message and "right_2" in message and "robodyn cannot choose" in message
    assert info.value.hint == "name the frame with --frame"


def test_a_hand_has_one_end_per_fingertip():
    """A hand whose every joint is a finger's: each fingertip is an end effector (the
    module's rule: a hand's fingers give no default), so none is chosen."""
    description = _robot([("finger1_j1", "revolute", "palm", "finger1_prox"),
                          ("finger1_j2", "revolute", "finger1_prox", "finger1_tip"),
                          ("finger2_j1", "revolute", "palm", "finger2_prox"),
                          ("finger2_j2", "revolute", "finger2_prox", "finger2_tip")])
    assert sorted(tool_candidates(description)) == ["finger1_tip", "finger2_tip"]
    with pytest.raises(InputError, match="has 2 end effectors"):
        end_effector(description)


def test_many_ends_are_listed_up_to_twelve():
    """A star of 13 single-joint legs: the message counts 13, shows 12 names and '…'."""
    legs = [(f"j{i:02d}", "revolute", "hub", f"leg{i:02d}") for i in range(13)]
    with pytest.raises(InputError) as info:
        end_effector(_robot(legs))
    message = info.value.message
    assert "has 13 end effectors" in message and message.count("leg") == 12
    assert " …)" in message


def test_a_robot_without_moving_joints_has_no_end_effector():
    """All joints fixed: no candidate, and end_effector says so (0 end effectors)."""
    description = _robot([("f", "fixed", "base", "plate")])
    assert tool_candidates(description) == []
    with pytest.raises(InputError, match=r"robot 'r' has 0 end effectors \(\)"):
        end_effector(description)
