"""robodyn: a command-line calculator and validator for robot rigid-body dynamics.

The Python API (see `robodyn.api`): `robodyn.load(robot, ...)` gives a `Robot` whose
`inverse`, `forward`, `gravity`, `wrench` and `inverse_trajectory` return `Result`s;
`robodyn.check(paths, ...)` gives a `CheckReport`; `robodyn.diff(old, new, ...)` a
`DiffResult` (what `robodyn diff` renders); `robodyn.fix(robot)` a `FixPlan`;
`robodyn.identify(robot, runs, ...)` an `Identification`;
`robodyn.report(robot, "ir6.html", ...)` writes a robot's report (see
`robodyn.reports.robot_report`).
They are imported on first use, so `import robodyn` (and the command line's start-up)
stays light.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the names' real types, for type checkers; loaded on use below
    from robodyn.api import check, diff, excite, fix, forward_by_hand, identify, load
    from robodyn.reports.robot_report import report

__version__ = "0.1.0"
__all__ = ["check", "diff", "excite", "fix", "forward_by_hand", "identify", "load", "report"]


def __getattr__(name: str) -> object:
    # Dispatch point: the API (numpy, Pinocchio) and the report load on first use.
    if name == "report":
        from robodyn.reports.robot_report import report

        return report
    if name in __all__:
        from robodyn import api

        return getattr(api, name)
    raise AttributeError(f"module 'robodyn' has no attribute {name!r}")
