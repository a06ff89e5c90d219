"""The recorded-run section: measured torques against the model's, numbers and plot."""

from __future__ import annotations

from typing import TYPE_CHECKING

from robodyn.render.joint_plots import measured_plot
from robodyn.render.layout import cells, headings
from robodyn.reports.blocks import Paragraph, Plot, Section, Table
from robodyn.reports.trajectory import how_drawn

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport


def measured_section(report: RobotReport, plots: bool) -> Section | None:
    """τ_meas against τ_model of a run with measured torques (tau_<joint> columns, a
    bag's JointState effort): the residual and friction-fit tables, and τ(t) of both;
    None for a run without them."""
    summary = report.trajectory
    if summary is None or not summary.groups:
        return None
    measured = summary.info.get("measured") or []
    section = Section("measured", "Recorded run: measured torque against the model")
    section.blocks.append(Paragraph(
        f"The run's measured torques ({', '.join(measured)}) against the model's τ over "
        "the same q(t): the residual τ_meas − τ_model per joint (RMS and peak, with its "
        "time), the share of τ_meas's variance the model explains, and the friction that "
        "best explains τ_meas − τ_rigid."))
    for group in summary.groups:
        titles = headings(summary, group.columns)
        section.blocks.append(Table(titles, cells(summary, group.columns),
                                    "l" + "r" * (len(titles) - 1), group.title))
    series = summary.series
    if not plots or series is None or "tau_measured" not in series.quantities:
        return section
    prismatic = [kind.si == "N" for kind in summary.columns[0].kinds]
    section.blocks.append(Plot(
        "trajectory-measured", "Measured torque τ_meas(t) against the model's τ(t)",
        measured_plot(series, prismatic),
        "Orange: the measured torque; blue: the model's τ (rigid body with the friction "
        f"that applies); {how_drawn(series)}. Where the model explains the run, orange "
        "covers blue; each panel spans its data (the τ(t) plot shows the effort limits)."))
    return section
