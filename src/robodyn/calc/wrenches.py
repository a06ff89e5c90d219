"""A wrench the robot exerts, from the API's values: `Robot.make_wrench`'s body.

Its own module so that a calculation without a wrench (a one-off gravity) loads neither
`dynamics/wrench.py` nor the end-effector search.
"""

from __future__ import annotations

import numpy as np

from robodyn.description.end_effector import end_effector
from robodyn.dynamics.wrench import REFERENCES, Wrench
from robodyn.errors import InputError
from robodyn.model import RobotModel
from robodyn.values import units
from robodyn.values.coerce import Value, as_vector


def wrench_at(robot: RobotModel, frame: str | None, force: Value | None,
              moment: Value | None, reference: str, what: str) -> Wrench:
    """The wrench at a frame (default: the robot's one end effector), force [N] and
    moment [N·m] (zero when not given) in the axes of `reference`.

    Raises:
        InputError: an unknown reference or frame, or values of the wrong kind.
    """
    if reference not in REFERENCES:
        raise InputError(f"unknown reference '{reference}'",
                         f"use one of {', '.join(REFERENCES)}")
    frame = frame or end_effector(robot.description, "--frame")
    robot.frame_id(frame, what)
    zero = np.zeros(3)
    return Wrench(
        frame=frame,
        force=zero if force is None else as_vector(force, units.FORCE, "--force", 3),
        moment=zero if moment is None else as_vector(moment, units.TORQUE, "--moment", 3),
        reference=reference)
