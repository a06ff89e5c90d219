"""The simulate-run section: each joint's position against the controller's target."""

from __future__ import annotations

from typing import TYPE_CHECKING

from robodyn.render.joint_plots import targets_plot
from robodyn.reports.blocks import Paragraph, Plot, Section
from robodyn.reports.trajectory import how_drawn

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport


def targets_section(report: RobotReport, plots: bool) -> Section | None:
    """q(t) against qref(t) of a simulate run given with --trajectory (its qref_<joint>
    columns), or None for a run without them."""
    bands = report.targets
    if bands is None:
        return None
    section = Section("targets", "Simulate run: position against the target")
    section.blocks.append(Paragraph(
        "The run's q(t) against the position its controller aimed at (the qref_<joint> "
        "columns that robodyn simulate -o writes); τ(t) against the effort limits is in the "
        "trajectory section."))
    if not plots:
        return section
    description = report.result.description
    prismatic = [description.joint(name).type == "prismatic" for name in bands.names]
    section.blocks.append(Plot(
        "trajectory-targets", "Joint position q(t) against the target q_ref(t)",
        targets_plot(bands, prismatic),
        "Blue: the run's position; orange: the controller's target; revolute joints in "
        f"degrees, prismatic ones in millimetres; {how_drawn(bands)}."))
    return section
