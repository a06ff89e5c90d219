"""The model's inventory for reports: every link's and joint's numbers, and the totals.

Collected only when a report asks (`CheckOptions.collect`), into `Target.evidence`:
"links" (mass, centre of mass, principal moments, box-equivalent density), "joints"
(type, axis, limits, friction, mimic) and "totals" (the whole robot's mass and centre
of mass at the reference pose, by Pinocchio).
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np

from robodyn.checks.context import Target
from robodyn.checks.inertia import principal_moments
from robodyn.checks.plausibility import box_density, box_of
from robodyn.checks.sampling import joint_ranges
from robodyn.description.records import Joint, Link
from robodyn.dynamics.mass_properties import mass_properties


class LinkRow(TypedDict):
    """One link of the inventory (`_link_row`)."""

    name: str
    moving: bool
    mass: float | None
    com: tuple[float, ...] | None
    moments: tuple[float, ...] | None
    density: float | None
    line: int | None


class JointRow(TypedDict):
    """One joint of the inventory (`_joint_row`)."""

    name: str
    type: str
    parent: str
    child: str
    axis: tuple[float, ...]
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    damping: float
    friction: float
    mimic: tuple[str, float, float] | None
    line: int | None


class Totals(TypedDict):
    """The masses and centres of mass at the reference pose (`_totals`)."""

    pose: np.ndarray
    names: list[str]
    moving_mass: float
    moving_com: np.ndarray
    mass: float
    com: np.ndarray


def collect_inventory(target: Target) -> None:
    """Store the links, joints and totals of the target as evidence."""
    target.evidence["links"] = [_link_row(target, link) for link in target.description.links]
    target.evidence["joints"] = [_joint_row(joint) for joint in target.description.joints]
    if target.robot is not None:
        target.evidence["totals"] = _totals(target)


def _link_row(target: Target, link: Link) -> LinkRow:
    """One link: mass [kg], CoM [m] (link frame), principal moments [kg·m²], density
    [kg/m³] of the uniform box with that mass and those moments (None if there is none)."""
    row: LinkRow = {"name": link.name, "moving": target.moves(link), "mass": None,
                           "com": None, "moments": None, "density": None, "line": link.line}
    inertial = link.inertial
    if inertial is None:
        return row
    moments = principal_moments(link)
    row["mass"], row["com"] = inertial.mass, tuple(inertial.origin.xyz)
    row["moments"], row["line"] = tuple(moments), inertial.line or link.line
    if inertial.mass > 0 and moments[0] >= 0:
        box = box_of(inertial.mass, moments)
        if box is not None:
            row["density"] = box_density(inertial.mass, box)
    return row


def _joint_row(joint: Joint) -> JointRow:
    """One joint as the URDF gives it, SI: limits [rad] or [m], effort [N·m] or [N],
    velocity [rad/s] or [m/s], damping, Coulomb friction."""
    mimic = None if joint.mimic is None else (joint.mimic.joint, joint.mimic.multiplier,
                                             joint.mimic.offset)
    return {"name": joint.name, "type": joint.type, "parent": joint.parent,
            "child": joint.child, "axis": tuple(joint.axis), "lower": joint.lower,
            "upper": joint.upper, "effort": joint.effort, "velocity": joint.velocity,
            "damping": joint.damping, "friction": joint.friction, "mimic": mimic,
            "line": joint.line}


def reference_pose(target: Target) -> np.ndarray:
    """Joint positions [rad] or [m] of the reference pose: 0, clipped into each joint's
    limits; a mimic joint follows its driver."""
    robot = target.robot
    assert robot is not None
    lower, upper = joint_ranges(robot)
    values = dict(zip(robot.names, np.clip(0.0, lower, upper), strict=True))
    for joint in target.description.joints:
        mimic = joint.mimic
        if mimic is not None and joint.name in values and mimic.joint in values:
            values[joint.name] = mimic.multiplier * values[mimic.joint] + mimic.offset
    return np.array([values[name] for name in robot.names])


def _totals(target: Target) -> Totals:
    """Masses [kg] and centres of mass [m] (world frame) at the reference pose: of the
    moving bodies and of the whole robot (`dynamics.mass_properties`)."""
    robot = target.robot
    assert robot is not None
    pose = reference_pose(target)
    found = mass_properties(robot, pose)
    return {"pose": pose, "names": list(robot.names), "moving_mass": found.moving_mass,
            "moving_com": found.moving_com, "mass": found.mass, "com": found.com}
