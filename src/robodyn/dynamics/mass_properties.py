"""The robot's mass and centre of mass: of its moving bodies and of the whole robot.

Pinocchio keeps what is welded to the world (a fixed base's root link and the links fixed
to it) as the universe's inertia, which `computeTotalMass` and `centerOfMass` leave out;
the whole robot's figures add it back. `check`'s inventory and `robodyn diff` both report
them from here.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from robodyn.model import RobotModel


class MassProperties(NamedTuple):
    """Masses [kg] and centres of mass [m] (world frame) at one pose.

    Attributes:
        moving_mass, moving_com: the moving bodies' (Pinocchio's sums).
        mass, com: the whole robot's, what is welded to the world included.
    """

    moving_mass: float
    moving_com: np.ndarray
    mass: float
    com: np.ndarray


def mass_properties(robot: RobotModel, positions: np.ndarray) -> MassProperties:
    """The masses and centres of mass at joint positions [rad] or [m]."""
    moving_com = np.array(pin.centerOfMass(robot.model, robot.data,
                                           robot.configuration(positions)))
    moving = float(robot.data.mass[0])
    fixed = robot.model.inertias[0]
    mass = moving + float(fixed.mass)
    if fixed.mass == 0.0:  # nothing welded to the world: the moving bodies' own centre
        return MassProperties(moving, moving_com, mass, moving_com.copy())
    com = (moving * moving_com + float(fixed.mass) * np.array(fixed.lever)) / mass
    return MassProperties(moving, moving_com, mass, com)
