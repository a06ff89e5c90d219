"""`RobotReport`: everything one robot's report shows, what the sections read.

Made by `robot_report.report` (and `from_check`); apart from it so that the sections,
which read it, and the module that makes it (which writes the pages) import no cycle.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from robodyn.findings import CheckReport

if TYPE_CHECKING:
    from robodyn.checks.options import CheckOptions
    from robodyn.dynamics.series import Bands
    from robodyn.findings import FileResult
    from robodyn.results import Result


@dataclass
class RobotReport:
    """Everything one robot's report shows.

    Attributes:
        result: the check's findings and evidence for the file.
        options: the check settings used.
        fail_on: the severity at which the command exits 1 ("never" for a report).
        command: the command line that produced the report.
        settings: what the report was made with, for people: (name, value) pairs.
        versions: robodyn's and Pinocchio's versions.
        armature: rotor inertia per joint from --rotors [kg·m²] or [kg].
        trajectory: the summary of a trajectory run (with its `series`), or None.
        targets: q(t) and the target qref(t) of a simulate run given as the trajectory,
            decimated like its `series` (`dynamics.series.Bands` of "q" and "qref"), or
            None when the run has no qref_ columns.
    """

    result: FileResult
    options: CheckOptions
    fail_on: str = "never"
    command: str = ""
    settings: list[tuple[str, str]] = field(default_factory=list)
    versions: dict[str, str] = field(default_factory=dict)
    armature: dict[str, float] = field(default_factory=dict)
    trajectory: Result | None = None
    targets: Bands | None = None

    @property
    def title(self) -> str:
        """The robot's name in its URDF, else the file's path."""
        description = self.result.description
        return self.result.path if description is None else description.name

    @property
    def exit_code(self) -> int:
        """What the command exits with for this robot under `fail_on`."""
        return CheckReport(findings=self.result.findings).exit_code(self.fail_on)
