"""What every check module is given: the file, its description, model, and tree facts."""

from __future__ import annotations

import fnmatch
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.description.records import Description, Joint, Link
from robodyn.findings import Finding, Severity
from robodyn.model import RobotModel

if TYPE_CHECKING:
    import pinocchio as pin

_INVALID = {"I001", "I002", "I003"}
_FLAGGING = _INVALID | {"U001", "U002", "U003", "U004", "U005", "U006"}


@dataclass
class Target:
    """One URDF being checked.

    Attributes:
        path: the file as the user named it.
        description: what it says.
        robot: its Pinocchio model, or None when none could be built for dynamics.
        options: the run's settings.
    """

    path: str
    description: Description
    robot: RobotModel | None
    options: CheckOptions
    flagged: set[str] = field(default_factory=set)
    invalid: set[str] = field(default_factory=set)
    evidence: dict[str, Any] = field(default_factory=dict)

    def finding(self, rule: str, subject: str | None, message: str, hint: str = "",
                line: int | None = None, severity: Severity | None = None) -> Finding:
        """A finding of `rule` (its default severity unless given).

        A link with an inertia (I001–I003) or units (U001–U006) finding is marked
        flagged, so that later rules do not report the same defect again; one with an
        I001–I003 finding is also marked invalid (the model is then not physical).
        `line` is a line of the description's text; a xacro file's findings point at
        the xacro source of the element instead, where it is known.
        """
        if subject is not None and rule in _FLAGGING:
            self.flagged.add(subject)
            if rule in _INVALID:
                self.invalid.add(subject)
        where = self.description.locate(line)
        return Finding(self.path, rule, RULES[rule].severity if severity is None else severity,
                       subject, message, hint, where.line, _other_file(where.file, self.path),
                       where.kind, where.calls)

    def wants(self, code: str) -> bool:
        """Whether the run reports rule `code` for this file (--select, --ignore and
        per-file ignores), so that costly work for unwanted rules is skipped."""
        options = self.options
        if (options.select and code not in options.select) or code in options.ignore:
            return False
        return not any(code in codes and fnmatch.fnmatch(self.path, pattern)
                       for pattern, codes in options.per_file_ignores.items())

    @cached_property
    def pin_names(self) -> list[str]:
        """The model's joint names by Pinocchio velocity index (the order of its vectors)."""
        assert self.robot is not None
        base = ["base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"]
        return base[:6 * self.robot.floating] + [
            j.name for j in sorted(self.robot.every_joint, key=lambda j: j.idx_v)]

    @contextmanager
    def gravity_off(self) -> Iterator[tuple[pin.Model, pin.Data]]:
        """The robot's model and data with gravity off, for the block (a second Data
        would cost more than the checks that use it: 35 ms on a 101-joint robot)."""
        assert self.robot is not None
        model = self.robot.model
        gravity = model.gravity.linear.copy()
        model.gravity.linear = np.zeros(3)
        try:
            yield model, self.robot.data
        finally:
            model.gravity.linear = gravity

    @cached_property
    def parent_joint(self) -> dict[str, Joint]:
        """Child link name → the joint above it."""
        return {joint.child: joint for joint in self.description.joints}

    @cached_property
    def welded(self) -> set[str]:
        """Links joined to the root by fixed joints only: they never move (none does when
        the base floats)."""
        welded: set[str] = set()
        if self.options.base == "floating":
            return welded
        for link in self.description.links:
            name = link.name
            while name in self.parent_joint and self.parent_joint[name].type == "fixed":
                name = self.parent_joint[name].parent
            if name == self.description.root:
                welded.add(link.name)
        return welded

    def moves(self, link: Link) -> bool:
        """Whether a link is carried by at least one moving joint."""
        return link.name not in self.welded

    @cached_property
    def children(self) -> dict[str, list[str]]:
        """Link name → the links directly below it."""
        below: dict[str, list[str]] = {}
        for joint in self.description.joints:
            below.setdefault(joint.parent, []).append(joint.child)
        return below

    def subtree(self, link: str) -> Iterator[str]:
        """A link and every link below it."""
        stack = [link]
        while stack:
            name = stack.pop()
            yield name
            stack.extend(self.children.get(name, []))

    @cached_property
    def fixed_below(self) -> dict[str, list[Joint]]:
        """Link name → the fixed joints hanging from it."""
        below: dict[str, list[Joint]] = {}
        for joint in self.description.joints:
            if joint.type == "fixed":
                below.setdefault(joint.parent, []).append(joint)
        return below

    def rigid_body(self, link: str) -> Iterator[str]:
        """A link and the links welded to it by fixed joints below it."""
        stack = [link]
        while stack:
            name = stack.pop()
            yield name
            stack.extend(j.child for j in self.fixed_below.get(name, []))

    def mass(self, link: str) -> float:
        """The mass of one link [kg] (0 without <inertial>)."""
        inertial = self.description.link(link).inertial
        return 0.0 if inertial is None else max(inertial.mass, 0.0)

    def where(self, link: Link) -> str:
        """'moving link' or 'link welded to the world', for messages."""
        return "moving link" if self.moves(link) else "link welded to the world"


def _other_file(file: str, path: str) -> str | None:
    """The file a location is in, or None when it is the checked file itself."""
    return None if file == path else file
