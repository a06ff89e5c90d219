"""Which frame is a robot's end effector (tool flange), for payloads and wrenches.

A frame named like a tool (tcp, tool0, tool, flange, ee, eef, end_effector) wins; else
the end of the longest chain of joints, not counting gripper fingers. A robot with
several end effectors (two arms, legs, fingers of a hand) has no default: the user names
the frame.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from robodyn.description.records import Description, Joint
from robodyn.errors import InputError

_TOOL = ("tcp", "tool0", "tool", "flange", "ee", "eef", "end_effector", "endeffector")
_TOOL_WORD = re.compile(r"(?:^|[_\-.])(" + "|".join(_TOOL) + r")(?:$|[_\-.]|link|frame)",
                        re.IGNORECASE)
_FINGER = re.compile(r"finger|gripper|jaw|thumb|knuckle|claw|grasp|palm", re.IGNORECASE)


class _Tree:
    """Parent joints, carrying joints and depths of a description's links."""

    def __init__(self, description: Description) -> None:
        self.parent: dict[str, Joint] = {j.child: j for j in description.joints}
        self.below: dict[str, list[Joint]] = {}
        for joint in description.joints:
            self.below.setdefault(joint.parent, []).append(joint)

    def drives_arm(self, joint: Joint) -> bool:
        """Whether a non-finger moving joint stands at or below `joint`."""
        stack = [joint]
        while stack:
            current = stack.pop()
            if current.type != "fixed" and not _is_finger(current):
                return True
            stack.extend(self.below.get(current.child, []))
        return False

    def chain(self, link: str, skip_fingers: bool = False) -> list[str]:
        """The moving joints from the root to a link, outermost last."""
        joints = []
        while link in self.parent:
            joint = self.parent[link]
            if joint.type != "fixed" and not (skip_fingers and _is_finger(joint)):
                joints.append(joint.name)
            link = joint.parent
        return joints[::-1]

    def depth(self, link: str) -> int:
        """Joints of any kind from the root to a link."""
        count = 0
        while link in self.parent:
            count += 1
            link = self.parent[link].parent
        return count


def _is_finger(joint: Joint) -> bool:
    return joint.mimic is not None or bool(_FINGER.search(joint.name + " " + joint.child))


def tool_candidates(description: Description) -> list[str]:
    """The links that look like the end of an arm, one per end effector found."""
    tree = _Tree(description)
    named = [link.name for link in description.links if _TOOL_WORD.search(link.name)
             and tree.chain(link.name)]
    if named:
        return _one_per_chain(tree, named, lambda name: tree.chain(name))
    ends = []
    for joint in description.joints:
        if joint.type == "fixed" or _is_finger(joint):
            continue
        if not any(tree.drives_arm(j) for j in tree.below.get(joint.child, [])):
            ends.append(joint.child)
    if not ends:  # every moving joint is a finger (a hand): its fingertips, one per finger
        ends = [j.child for j in description.joints if j.type != "fixed"]
        return _one_per_chain(tree, ends, tree.chain)
    return _one_per_chain(tree, ends, lambda name: tree.chain(name, skip_fingers=True))


def _one_per_chain(tree: _Tree, links: list[str],
                   chain_of: Callable[[str], list[str]]) -> list[str]:
    """The links whose chains are not prefixes of another's: one per end effector.

    Of several links at the end of one chain, the one named most like a tool, then the
    deepest, is kept.
    """
    chains = {name: tuple(chain_of(name)) for name in links}
    ends: dict[tuple[str, ...], str] = {}
    for name, chain in chains.items():
        best = ends.get(chain)
        if best is None or _rank(tree, name) < _rank(tree, best):
            ends[chain] = name
    return [name for chain, name in ends.items()
            if not any(other[:len(chain)] == chain and len(other) > len(chain)
                       for other in ends)]


def _rank(tree: _Tree, name: str) -> tuple[int, int, str]:
    match = _TOOL_WORD.search(name)
    priority = _TOOL.index(match.group(1).lower()) if match else len(_TOOL)
    return priority, -tree.depth(name), name


def end_effector(description: Description, what: str = "--payload-frame") -> str:
    """The robot's one end effector frame.

    Raises:
        InputError: the robot has several end effectors (or none); lists them, so the
            user can name one with `what`.
    """
    candidates = tool_candidates(description)
    if len(candidates) == 1:
        return candidates[0]
    shown = ", ".join(candidates[:12]) + (" …" if len(candidates) > 12 else "")
    raise InputError(f"robot '{description.name}' has {len(candidates)} end effectors "
                     f"({shown}): robodyn cannot choose", f"name the frame with {what}")
