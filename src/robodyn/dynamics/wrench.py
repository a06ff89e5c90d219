"""Wrenches at frames: the Jacobian of a frame and the joint torques Jᵀ F that balance one.

F_ext is the wrench the robot exerts on its environment at a frame, so it costs the
joints Jᵀ F_ext; every output names the reference (axes and point) it was given in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from robodyn.errors import InputError
from robodyn.model import RobotModel

REFERENCES = ("world", "local", "local-world-aligned")


@dataclass(frozen=True)
class Wrench:
    """A wrench the robot exerts on its environment at a frame.

    Attributes:
        frame: the frame it acts at.
        force: [N]; moment: [N·m]; both in the axes of `reference`.
        reference: "local-world-aligned" (at the frame's origin, world axes), "local"
            (frame axes), or "world" (about the world origin, world axes).
    """

    frame: str
    force: np.ndarray
    moment: np.ndarray
    reference: str = "local-world-aligned"

    @property
    def vector(self) -> np.ndarray:
        """(fx, fy, fz, mx, my, mz): Pinocchio's order, linear first."""
        return np.concatenate([self.force, self.moment])

    def forces(self, robot: RobotModel, q: np.ndarray) -> np.ndarray:
        """J_fullᵀ F: Pinocchio's generalized forces (nv) that balance it (`wrench_forces`;
        what needs a wrench's forces calls this and imports nothing of this module).

        Args:
            q: Pinocchio's configuration (nq,).
        """
        return wrench_forces(robot, q, self)

    def torques(self, robot: RobotModel, positions: np.ndarray,
                base: np.ndarray | None = None) -> np.ndarray:
        """Jᵀ F: the joint torques [N·m] or [N] that balance it (`wrench_torques`)."""
        return wrench_torques(robot, positions, self, base)


def reference_frame(reference: str) -> pin.ReferenceFrame:
    """Pinocchio's ReferenceFrame of a reference's name."""
    frames = {"world": pin.WORLD, "local": pin.LOCAL,
              "local-world-aligned": pin.LOCAL_WORLD_ALIGNED}
    if reference not in frames:
        raise InputError(f"unknown reference '{reference}'", f"use one of {', '.join(REFERENCES)}")
    return frames[reference]


def full_jacobian(robot: RobotModel, q: np.ndarray, frame: str, reference: str) -> np.ndarray:
    """The 6 × nv Jacobian of a frame in Pinocchio's velocity space (linear rows first).

    Args:
        q: Pinocchio's configuration (nq,).
    """
    jacobian = pin.computeFrameJacobian(robot.model, robot.data, q, robot.frame_id(frame),
                                        reference_frame(reference))
    return np.asarray(jacobian).reshape(6, robot.model.nv)  # Pinocchio squeezes nv = 1


def frame_jacobian(robot: RobotModel, positions: np.ndarray, frame: str,
                   reference: str, base: np.ndarray | None = None) -> np.ndarray:
    """The 6 × n Jacobian of a frame in the user's joints, J G, at positions [rad] or [m]
    (and a floating base's pose x y z qx qy qz qw)."""
    full = full_jacobian(robot, robot.configuration(positions, base), frame, reference)
    return robot.reduce(full)


def wrench_forces(robot: RobotModel, q: np.ndarray, wrench: Wrench) -> np.ndarray:
    """J_fullᵀ F: Pinocchio's generalized forces (nv) that balance a wrench at a frame."""
    return wrench.vector @ full_jacobian(robot, q, wrench.frame, wrench.reference)


def wrench_torques(robot: RobotModel, positions: np.ndarray, wrench: Wrench,
                   base: np.ndarray | None = None) -> np.ndarray:
    """Jᵀ F: the joint torques [N·m] or [N] that balance a wrench exerted at a frame."""
    return robot.reduce(wrench_forces(robot, robot.configuration(positions, base), wrench))
