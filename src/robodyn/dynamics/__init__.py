"""The rigid-body calculations, each Pinocchio's, in the user's joints.

`terms` (inverse dynamics term by term, M, g, friction), `forward` (q̈ from τ),
`wrench` (Jᵀ F at a frame), `batch` (many states at once), `trajectory` (τ(t) of a
trajectory file and its summary).
"""

from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.dynamics.forward import forward_dynamics, solve_forward
from robodyn.dynamics.terms import (
    InverseTerms,
    friction_torques,
    gravity_torques,
    inverse_dynamics,
    mass_matrix,
)
from robodyn.dynamics.wrench import Wrench, frame_jacobian, wrench_torques

__all__ = ["InverseTerms", "Wrench", "forward_dynamics", "frame_jacobian", "friction_torques",
           "gravity_torques", "inverse_dynamics", "inverse_dynamics_batch", "mass_matrix",
           "solve_forward", "wrench_torques"]
