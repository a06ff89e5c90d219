"""The rigid-body calculations, each Pinocchio's, in the user's joints.

`terms` (inverse dynamics term by term, M, g, friction), `forward` (q̈ from τ),
`wrench` (Jᵀ F at a frame), `batch` (many states at once), `trajectory` (τ(t) of a
trajectory file and its summary). The names below are imported on first use, so a
calculation loads only the modules it needs.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "InverseTerms": "terms", "friction_torques": "terms", "gravity_torques": "terms",
    "inverse_dynamics": "terms", "mass_matrix": "terms",
    "forward_dynamics": "forward", "solve_forward": "forward",
    "inverse_dynamics_batch": "batch",
    "Wrench": "wrench", "frame_jacobian": "wrench", "wrench_torques": "wrench",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"robodyn.dynamics.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module 'robodyn.dynamics' has no attribute '{name}'")
