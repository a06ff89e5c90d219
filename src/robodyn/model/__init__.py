"""Building the Pinocchio model of a description: the only module that does so.

The model is built from the description's exact text (`pin.buildModelFromXML`) with every
joint independent. Mimic joints are coupled here, by the linear map of the user's joint
values to Pinocchio's (q_full = G q + offset, v_full = G v), so every algorithm runs on
the uncoupled model and every result is projected through G: τ = Gᵀ τ_full,
M = Gᵀ M_full G. That is exact, works for every mimic Pinocchio's parser cannot couple,
and makes forward dynamics of coupled robots possible (Pinocchio's ABA refuses mimic
joints). Gravity, a payload and rotor inertia (armature) are applied here.

The user's joints are the moving, non-mimic joints in the order the URDF file lists them
(Pinocchio orders joints depth-first, which differs on branched robots). A floating base
is Pinocchio's free-flyer at the root (or the URDF's own floating root joint): its six
degrees of freedom come first in Pinocchio's vectors and are never one of the user's
joints; its pose is given apart (`configurations(…, base=…)`).
"""

from robodyn.model.build import build_model
from robodyn.model.robot_model import (
    BASES,
    IDENTITY_POSE,
    MAX_JOINTS,
    MOVING_TYPES,
    STANDARD_GRAVITY,
    Loads,
    ModelJoint,
    Payload,
    RobotModel,
    symmetric,
)
from robodyn.model.urdfdom import _urdfdom_words, captured_stderr

__all__ = ["BASES", "IDENTITY_POSE", "MAX_JOINTS", "MOVING_TYPES", "STANDARD_GRAVITY",
           "Loads", "ModelJoint", "Payload", "RobotModel", "_urdfdom_words", "build_model",
           "captured_stderr", "symmetric"]
