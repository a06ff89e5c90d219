"""What the command modules need of a loaded robot: `RobotLike`, which `robot.Robot` is.

`simulation`, `trajectories` and `joint_listing` take a `RobotLike`, so they import
nothing from robot.py, which calls them: the imports point one way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import numpy as np

    from robodyn.dynamics.wrench import Wrench
    from robodyn.model import Loads, RobotModel
    from robodyn.values.coerce import Value


class RobotLike(Protocol):
    """A robot ready for calculations (see `robot.Robot`).

    Attributes:
        model: its `RobotModel`; loads: the loads it carries; source: the file or name
            it was loaded from.
    """

    model: RobotModel
    loads: Loads
    source: str

    @property
    def name(self) -> str:
        """The robot's name in its URDF."""
        ...

    @property
    def joints(self) -> list[str]:
        """The joints every vector has one value for, in order (the URDF file's)."""
        ...

    def values(self, value: Value | None, quantity: str, what: str | None = None,
               missing: float = 0.0) -> np.ndarray:
        """One SI value per joint for a quantity ("q", "qd", "qdd", "tau"); joints a
        name=value form leaves out get `missing`."""
        ...

    def inputs(self, state: dict[str, np.ndarray] | None = None,
               applied: Wrench | None = None, friction: bool = True) -> dict[str, object]:
        """The record of what a result was computed for (JSON-ready, SI units)."""
        ...
