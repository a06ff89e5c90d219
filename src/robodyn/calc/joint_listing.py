"""`robodyn joints`: the order, types, limits and links that every vector follows."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robodyn.results import Result, column, text_column
from robodyn.values import units

if TYPE_CHECKING:
    from robodyn.calc.robot_like import RobotLike


def joint_table(robot: RobotLike) -> Result:
        """The joints every vector follows, in order: type, limits, friction, frames."""
        model = robot.model
        description = model.description
        joints = model.joints
        dof = [units.LENGTH if j.prismatic else units.ANGLE for j in joints]
        effort = [units.FORCE if j.prismatic else units.TORQUE for j in joints]
        speed = [units.VELOCITY if j.prismatic else units.ANGULAR_VELOCITY for j in joints]
        nan = np.nan
        pin_order = sorted(joints, key=lambda j: j.idx_v)
        columns = [
            text_column("type", "type", [j.type for j in joints]),
            column("lower", "lower", [nan if j.lower is None else j.lower for j in joints], dof),
            column("upper", "upper", [nan if j.upper is None else j.upper for j in joints], dof),
            column("effort", "effort", [nan if j.effort is None else j.effort for j in joints],
                   effort),
            column("velocity", "velocity",
                   [nan if j.velocity is None else j.velocity for j in joints], speed),
            text_column("parent", "parent link", [description.joint(j.name).parent
                                                  for j in joints]),
            text_column("child", "child link", [description.joint(j.name).child
                                                for j in joints]),
            column("pinocchio_index", "Pinocchio #", [pin_order.index(j) for j in joints],
                   [units.NUMBER] * len(joints), integer=True),
        ]
        result = Result("joints", robot.name, robot.joints, columns,
                        inputs={"robot": robot.source})
        result.notes.append("every vector takes one value per joint in this order (the URDF "
                            "file's), or name=value pairs")
        if [j.name for j in pin_order] != robot.joints:
            result.notes.append("Pinocchio orders these joints differently (depth first): "
                                "see the Pinocchio # column")
        for mimic in model.mimics:
            driver = joints[mimic.driver or 0].name
            result.notes.append(f"joint '{mimic.name}' follows '{driver}': q = "
                                f"{mimic.multiplier:g}·q_{driver} + {mimic.offset:g}")
        return result
