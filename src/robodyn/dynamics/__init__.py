"""The rigid-body calculations, each Pinocchio's, in the user's joints.

`terms` (inverse dynamics term by term, M, g, friction), `forward` (q̈ from τ),
`wrench` (Jᵀ F at a frame), `batch` (many states at once), `trajectory` (τ(t) of a
trajectory file and its summary). The names below are imported on first use, so a
calculation loads only the modules it needs.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the names as their modules define them, for type checkers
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

_EXPORTS = {
    "InverseTerms": "terms", "friction_torques": "terms", "gravity_torques": "terms",
    "inverse_dynamics": "terms", "mass_matrix": "terms",
    "forward_dynamics": "forward", "solve_forward": "forward",
    "inverse_dynamics_batch": "batch",
    "Wrench": "wrench", "frame_jacobian": "wrench", "wrench_torques": "wrench",
}
__all__ = [  # _EXPORTS's names, spelled out for linters and type checkers
    "InverseTerms", "Wrench", "forward_dynamics", "frame_jacobian", "friction_torques",
    "gravity_torques", "inverse_dynamics", "inverse_dynamics_batch", "mass_matrix",
    "solve_forward", "wrench_torques",
]


def __getattr__(name: str) -> object:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"robodyn.dynamics.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module 'robodyn.dynamics' has no attribute '{name}'")
