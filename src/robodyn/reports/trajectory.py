"""The trajectory section: the summary of τ(t) against the limits, and its plots."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robodyn.render.joint_plots import trajectory_plot
from robodyn.render.layout import cells, headings, info_lines
from robodyn.reports.blocks import Paragraph, Plot, Section, Table

if TYPE_CHECKING:
    from robodyn.dynamics.series import Bands
    from robodyn.reports.record import RobotReport


def trajectory_section(report: RobotReport, plots: bool) -> Section | None:
    """τ(t), q̇(t) and power of the run given with --trajectory, or None without one."""
    summary = report.trajectory
    if summary is None:
        return None
    section = Section("trajectory", "Trajectory: torque, speed and power against the limits")
    titles = headings(summary)
    section.blocks.append(Table(titles, cells(summary), "l" + "r" * (len(titles) - 1),
                                "; ".join(info_lines(summary))))
    for warning in summary.warnings:
        section.blocks.append(Paragraph(f"warning: {warning}", "warning"))
    for note in summary.notes:
        section.blocks.append(Paragraph(note, "note"))
    series = summary.series
    if not plots or series is None:
        return section
    effort, velocity = summary["effort_limit"], summary["velocity_limit"]
    prismatic = [kind.si == "N" for kind in summary.columns[0].kinds]
    how = how_drawn(series)
    for quantity, title, limits in (
            ("tau", "Joint torque τ(t)", effort),
            ("qd", "Joint speed q̇(t)", velocity),
            ("power", "Joint power τ·q̇(t)", effort * velocity)):
        section.blocks.append(Plot(
            f"trajectory-{quantity}", title,
            trajectory_plot(series, quantity, np.asarray(limits, dtype=float), prismatic),
            f"Dashed: the URDF limit (for power, effort × velocity); {how}."))
    return section


def how_drawn(bands: Bands) -> str:
    """How a plot over time shows its run: every sample, or min–max bands of buckets."""
    return ("every sample is drawn" if bands.exact else
            f"{bands.rows} samples are drawn as the min–max band of {len(bands.time)} "
            "buckets, so peaks survive")
